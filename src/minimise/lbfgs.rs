//! Limited-memory BFGS with a strong-Wolfe line search.
//!
//! Lives here: [`lbfgs`], [`LbfgsParams`] and the two-loop recursion.
//!
//! The direction is `d = −H_k g` from the two-loop recursion (Nocedal &
//! Wright 2006, Alg. 7.4) over the last `m` pairs `s = x_{k+1} − x_k`,
//! `y = g_{k+1} − g_k`, with initial matrix `H⁰ = γ I`,
//! `γ = sᵀy / yᵀy` of the newest pair (eq. 7.20); steps come from
//! [`strong_wolfe`] with `c₂ = 0.9`, trying `α = 1` first. A pair is skipped
//! when its curvature is not safely positive, `sᵀy ≤ ε ‖s‖₂‖y‖₂`, so the
//! implicit `H_k` stays positive definite. With an empty memory the step is
//! `−g` scaled to length `initial_step_length`. If a search fails with a
//! non-empty memory, the memory is cleared and the search retried along
//! `−g` before the run stops with [`LineSearchFailed`] (or
//! [`NonFinite`] if every trial was non-finite).
//!
//! [`LineSearchFailed`]: super::StopReason::LineSearchFailed
//! [`NonFinite`]: super::StopReason::NonFinite

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use super::line_search::{strong_wolfe, WolfeParams};
use super::objective::Objective;
use super::observer::{FnObserver, Observer};
use super::report::{HistoryEntry, MinimiseResult, StopCriteria};
use super::run::{axpy, dot, norm, Run, Started};

/// Parameters of [`lbfgs`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct LbfgsParams {
    /// Number of stored `(s, y)` pairs `m`.
    pub memory: usize,
    /// The line search (default `c₂ = 0.9`).
    pub line_search: WolfeParams,
    /// Skip a pair when `sᵀy ≤ curvature_epsilon · ‖s‖₂‖y‖₂`.
    pub curvature_epsilon: f64,
    /// Length `‖α d‖₂` of the first trial step when the memory is empty
    /// (units of `x`).
    pub initial_step_length: f64,
}

impl Default for LbfgsParams {
    fn default() -> Self {
        Self {
            memory: 10,
            line_search: WolfeParams::default(),
            curvature_epsilon: 1e-10,
            initial_step_length: 0.1,
        }
    }
}

/// One stored correction pair with `ρ = 1/sᵀy`.
struct Pair {
    s: Vec<f64>,
    y: Vec<f64>,
    rho: f64,
}

/// The last `m` correction pairs.
struct Memory {
    pairs: VecDeque<Pair>,
    capacity: usize,
    epsilon: f64,
}

impl Memory {
    /// Stores `(s, y)` unless its curvature is too small; returns whether
    /// it was stored.
    fn push(&mut self, s: Vec<f64>, y: Vec<f64>) -> bool {
        let sy = dot(&s, &y);
        let safely_positive = sy > self.epsilon * norm(&s) * norm(&y);
        if !safely_positive || self.capacity == 0 {
            return false;
        }
        if self.pairs.len() == self.capacity {
            self.pairs.pop_front();
        }
        self.pairs.push_back(Pair {
            s,
            y,
            rho: 1.0 / sy,
        });
        true
    }

    /// `d = −H g` by the two-loop recursion (N&W Alg. 7.4).
    fn direction(&self, g: &[f64]) -> Vec<f64> {
        let mut q = g.to_vec();
        let mut a = vec![0.0; self.pairs.len()];
        for (i, p) in self.pairs.iter().enumerate().rev() {
            a[i] = p.rho * dot(&p.s, &q);
            axpy(-a[i], &p.y, &mut q);
        }
        if let Some(p) = self.pairs.back() {
            let gamma = 1.0 / (p.rho * dot(&p.y, &p.y));
            q.iter_mut().for_each(|v| *v *= gamma);
        }
        for (i, p) in self.pairs.iter().enumerate() {
            let b = p.rho * dot(&p.y, &q);
            axpy(a[i] - b, &p.s, &mut q);
        }
        q.iter_mut().for_each(|v| *v = -*v);
        q
    }
}

/// Minimises `obj` from `x0` by L-BFGS.
///
/// * `stop` — the stopping criteria; `observer` is called once per
///   recorded iteration (iteration 0 is the start).
///
/// Returns the final point, its stop reason and the per-iteration history;
/// energies in the history never increase beyond the line search's
/// round-off allowance.
///
/// # Panics
/// If `x0.len() != obj.dim()`.
pub fn lbfgs(
    obj: &dyn Objective,
    x0: Vec<f64>,
    stop: &StopCriteria,
    params: &LbfgsParams,
    observer: &mut dyn FnMut(&HistoryEntry),
) -> MinimiseResult {
    lbfgs_observed(obj, x0, stop, params, &mut FnObserver(observer))
}

/// [`lbfgs`] with a full [`Observer`] (checkpoints, interrupts).
pub fn lbfgs_observed(
    obj: &dyn Objective,
    x0: Vec<f64>,
    stop: &StopCriteria,
    params: &LbfgsParams,
    observer: &mut dyn Observer,
) -> MinimiseResult {
    let started = Run::new(super::Method::Lbfgs, stop, observer)
        .guard_rise(params.line_search.roundoff)
        .start(obj, x0);
    let Started {
        mut run,
        mut x,
        mut g,
        mut energy,
    } = match started {
        Ok(s) => s,
        Err(done) => return done,
    };
    let mut memory = Memory {
        pairs: VecDeque::with_capacity(params.memory),
        capacity: params.memory,
        epsilon: params.curvature_epsilon,
    };
    let mut iteration = 0;
    loop {
        let (mut d, mut step) = search_direction(&memory, &g, params);
        let mut ls = strong_wolfe(obj, &x, energy, &g, &d, step, &params.line_search);
        run.evaluations += ls.evaluations;
        if ls.outcome.is_err() && !memory.pairs.is_empty() {
            memory.pairs.clear();
            (d, step) = search_direction(&memory, &g, params);
            ls = strong_wolfe(obj, &x, energy, &g, &d, step, &params.line_search);
            run.evaluations += ls.evaluations;
        }
        let accepted = match ls.outcome {
            Ok(s) => s,
            Err(why) => return run.finish(x, why.into()),
        };
        iteration += 1;
        let s: Vec<f64> = accepted.x.iter().zip(&x).map(|(a, b)| a - b).collect();
        let y: Vec<f64> = accepted
            .gradient
            .iter()
            .zip(&g)
            .map(|(a, b)| a - b)
            .collect();
        memory.push(s, y);
        x = accepted.x;
        g = accepted.gradient;
        energy = accepted.value;
        if let Some(reason) = run.record(iteration, energy, &g, &x) {
            return run.finish(x, reason);
        }
    }
}

/// The quasi-Newton direction and first trial step; falls back to `−g`
/// (and clears nothing) when the memory is empty or the two-loop direction
/// is not a descent direction.
fn search_direction(memory: &Memory, g: &[f64], params: &LbfgsParams) -> (Vec<f64>, f64) {
    if !memory.pairs.is_empty() {
        let d = memory.direction(g);
        if dot(&d, g) < 0.0 {
            return (d, 1.0);
        }
    }
    let d: Vec<f64> = g.iter().map(|v| -v).collect();
    let step = params.initial_step_length / norm(&d);
    (d, step)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_loop_reproduces_inverse_on_a_quadratic() {
        // For E = ½ xᵀ diag(1, 4) x, exact pairs along both axes give
        // H = A⁻¹ exactly: d = −A⁻¹ g.
        let mut m = Memory {
            pairs: VecDeque::new(),
            capacity: 10,
            epsilon: 1e-10,
        };
        assert!(m.push(vec![1.0, 0.0], vec![1.0, 0.0]));
        assert!(m.push(vec![0.0, 1.0], vec![0.0, 4.0]));
        let d = m.direction(&[2.0, 8.0]);
        assert!(
            (d[0] + 2.0).abs() < 1e-14 && (d[1] + 2.0).abs() < 1e-14,
            "{d:?}"
        );
    }

    #[test]
    fn pairs_with_nonpositive_curvature_are_skipped() {
        let mut m = Memory {
            pairs: VecDeque::new(),
            capacity: 2,
            epsilon: 1e-10,
        };
        assert!(!m.push(vec![1.0, 0.0], vec![-1.0, 0.0]));
        assert!(!m.push(vec![1.0, 0.0], vec![0.0, 1.0]));
        assert!(m.push(vec![1.0, 0.0], vec![1.0, 0.0]));
        assert!(m.push(vec![1.0, 0.0], vec![2.0, 0.0]));
        assert!(m.push(vec![1.0, 0.0], vec![3.0, 0.0]));
        assert_eq!(m.pairs.len(), 2, "capacity respected");
        assert_eq!(m.pairs[0].y[0], 2.0, "oldest pair dropped");
    }
}

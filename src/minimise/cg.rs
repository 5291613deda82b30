//! Nonlinear conjugate gradient, Polak–Ribière+ (the LAMMPS `min_style cg`
//! baseline).
//!
//! Lives here: [`conjugate_gradient`] and [`CgParams`].
//!
//! Directions `d₀ = −g₀`, `d_{k+1} = −g_{k+1} + β_{k+1} d_k` with
//! `β = max(0, g_{k+1}ᵀ(g_{k+1} − g_k) / g_kᵀg_k)` (PR+, Nocedal & Wright
//! 2006, eq. 5.45), steps from the strong-Wolfe search
//! ([`strong_wolfe`], `c₂ = 0.1` as N&W §5.2 advise for CG). The method
//! restarts (`β = 0`) every `restart_every` iterations (default: the
//! dimension `n`) and whenever `d` is not a descent direction. If a line
//! search fails along a conjugate direction it is retried once along `−g`
//! before the run stops with [`LineSearchFailed`] (or
//! [`NonFinite`] if every trial was non-finite).
//!
//! [`LineSearchFailed`]: super::StopReason::LineSearchFailed
//! [`NonFinite`]: super::StopReason::NonFinite

use serde::{Deserialize, Serialize};

use super::line_search::{strong_wolfe, WolfeParams};
use super::objective::Objective;
use super::observer::{FnObserver, Observer};
use super::report::{HistoryEntry, MinimiseResult, StopCriteria};
use super::run::{dot, norm, Run, Started};

/// Parameters of [`conjugate_gradient`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct CgParams {
    /// The line search (default `c₂ = 0.1`).
    pub line_search: WolfeParams,
    /// Restart period in iterations; `None` means the dimension `n`.
    pub restart_every: Option<usize>,
    /// Length `‖α d‖₂` of the first trial step of the run and after a
    /// restart with no better estimate (units of `x`).
    pub initial_step_length: f64,
}

impl Default for CgParams {
    fn default() -> Self {
        Self {
            line_search: WolfeParams {
                c2: 0.1,
                ..WolfeParams::default()
            },
            restart_every: None,
            initial_step_length: 0.1,
        }
    }
}

/// Minimises `obj` from `x0` by PR+ nonlinear CG.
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
pub fn conjugate_gradient(
    obj: &dyn Objective,
    x0: Vec<f64>,
    stop: &StopCriteria,
    params: &CgParams,
    observer: &mut dyn FnMut(&HistoryEntry),
) -> MinimiseResult {
    conjugate_gradient_observed(obj, x0, stop, params, &mut FnObserver(observer))
}

/// [`conjugate_gradient`] with a full [`Observer`] (checkpoints, interrupts).
pub fn conjugate_gradient_observed(
    obj: &dyn Objective,
    x0: Vec<f64>,
    stop: &StopCriteria,
    params: &CgParams,
    observer: &mut dyn Observer,
) -> MinimiseResult {
    let started = Run::new(super::Method::ConjugateGradient, stop, observer)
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
    let restart_every = params.restart_every.unwrap_or(x.len()).max(1);
    let mut d: Vec<f64> = g.iter().map(|v| -v).collect();
    let mut step = params.initial_step_length / norm(&d);
    let mut since_restart = 0;
    let mut iteration = 0;
    loop {
        let mut slope = dot(&g, &d);
        let mut steepest = since_restart == 0;
        if slope.is_nan() || slope >= 0.0 {
            restart(&mut d, &g);
            slope = dot(&g, &d);
            step = params.initial_step_length / norm(&d);
            steepest = true;
            since_restart = 0;
        }
        let mut ls = strong_wolfe(obj, &x, energy, &g, &d, step, &params.line_search);
        run.evaluations += ls.evaluations;
        if ls.outcome.is_err() && !steepest {
            restart(&mut d, &g);
            slope = dot(&g, &d);
            step = params.initial_step_length / norm(&d);
            ls = strong_wolfe(obj, &x, energy, &g, &d, step, &params.line_search);
            run.evaluations += ls.evaluations;
            since_restart = 0;
        }
        let accepted = match ls.outcome {
            Ok(s) => s,
            Err(why) => return run.finish(x, why.into()),
        };
        iteration += 1;
        let g_old = std::mem::replace(&mut g, accepted.gradient);
        x = accepted.x;
        energy = accepted.value;
        if let Some(reason) = run.record(iteration, energy, &g, &x) {
            return run.finish(x, reason);
        }
        since_restart += 1;
        let beta = if since_restart >= restart_every {
            since_restart = 0;
            0.0
        } else {
            polak_ribiere_plus(&g, &g_old)
        };
        d.iter_mut()
            .zip(&g)
            .for_each(|(di, gi)| *di = -gi + beta * *di);
        if beta == 0.0 {
            since_restart = 0;
        }
        // N&W eq. 3.59: assume the first-order change matches the last one.
        let new_slope = dot(&g, &d);
        step = accepted.step * slope / new_slope;
        if !(step.is_finite() && step > 0.0) {
            step = params.initial_step_length / norm(&d);
        }
    }
}

/// `β⁺ = max(0, gᵀ(g − g_old) / g_oldᵀg_old)`.
fn polak_ribiere_plus(g: &[f64], g_old: &[f64]) -> f64 {
    let num: f64 = g.iter().zip(g_old).map(|(a, b)| a * (a - b)).sum();
    let den = dot(g_old, g_old);
    let beta = num / den;
    if beta.is_finite() {
        beta.max(0.0)
    } else {
        0.0
    }
}

/// `d ← −g`.
fn restart(d: &mut [f64], g: &[f64]) {
    d.iter_mut().zip(g).for_each(|(di, gi)| *di = -gi);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::minimise::test_problems::Quadratic;
    use crate::minimise::StopReason;

    #[test]
    fn pr_plus_clamps_negative_beta() {
        assert_eq!(polak_ribiere_plus(&[1.0, 0.0], &[2.0, 0.0]), 0.0);
        assert!((polak_ribiere_plus(&[1.0, 1.0], &[1.0, 0.0]) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn restart_every_iteration_is_steepest_descent() {
        // On an ill-conditioned quadratic, steepest descent (restart every
        // step) needs far more iterations than CG proper.
        let obj = Quadratic::tridiagonal(20);
        let stop = StopCriteria {
            gradient_tolerance: 1e-8,
            ..Default::default()
        };
        let x0 = vec![0.0; 20];
        let cg = conjugate_gradient(&obj, x0.clone(), &stop, &CgParams::default(), &mut |_| {});
        let sd_params = CgParams {
            restart_every: Some(1),
            ..Default::default()
        };
        let sd = conjugate_gradient(&obj, x0, &stop, &sd_params, &mut |_| {});
        assert_eq!(cg.stop, StopReason::ConvergedGradient);
        assert_eq!(sd.stop, StopReason::ConvergedGradient);
        assert!(cg.iterations <= 40, "cg {} iterations", cg.iterations);
        assert!(
            sd.iterations >= 2 * cg.iterations,
            "sd {} vs cg {}",
            sd.iterations,
            cg.iterations
        );
    }
}

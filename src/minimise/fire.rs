//! FIRE, the fast inertial relaxation engine (damped dynamics with unit
//! masses), in its FIRE 2.0 form.
//!
//! Lives here: [`fire`] and [`FireParams`].
//!
//! Bitzek, Koskinen, Gähler, Moseler & Gumbsch, *Structural relaxation made
//! simple*, Phys. Rev. Lett. 97 (2006) 170201; the variant implemented is
//! FIRE 2.0 of Guénolé et al., *Assessment and optimization of the fast
//! inertial relaxation engine (FIRE)*, Comput. Mater. Sci. 175 (2020)
//! 109584, Alg. 2 (semi-implicit Euler, "initial delay", `Δt_min`, and the
//! half-step back-off when the power turns negative). With `F = −∇E`, per
//! step:
//!
//! 1. `P = F·v`. If `P > 0` for more than `n_min` consecutive steps,
//!    `Δt ← min(f_inc Δt, Δt_max)` and `α ← f_α α`. If `P ≤ 0`:
//!    `Δt ← f_dec Δt` (not below `Δt_min`; not during the first `n_min`
//!    steps if `initial_delay`), `α ← α_start`, `x ← x − ½Δt v`, `v ← 0`.
//! 2. `v ← v + Δt F`, then mix `v ← (1 − α) v + α ‖v‖ F/‖F‖`.
//! 3. Displacement cap (stiff problems): if `Δt max_i |v_i| > max_step`,
//!    `v` is scaled so that no coordinate moves more than `max_step` in
//!    this step (LAMMPS `dmax`, ASE `maxstep`). This keeps the very first
//!    steps, taken with a `Δt` far above the stability limit `2/√κ_max`,
//!    from flinging the state away.
//! 4. `x ← x + Δt v`; evaluate `E`, `F` (the force after the back-off of
//!    step 1 is the stale one, as in the paper).
//!
//! One step is one iteration. The energy may rise transiently, and an
//! energy-change stop ([`StopCriteria::energy_tolerance`]) can fire at a
//! turning point of the dynamics: prefer the gradient test with FIRE.
//!
//! If the new state is non-finite the step is rejected: the state stays,
//! `v ← 0`, `Δt ← f_dec Δt` (below `Δt_min` if need be), and the step is
//! redone; once rejections have cut `Δt` below `dt_give_up` the run stops
//! with [`StopReason::NonFinite`] at the last finite state.

use serde::{Deserialize, Serialize};

use super::objective::Objective;
use super::observer::{FnObserver, Observer};
use super::report::{HistoryEntry, MinimiseResult, StopCriteria, StopReason};
use super::run::{all_finite, dot, norm, Run, Started};

/// Parameters of [`fire`]; defaults are those of Guénolé et al. (2020)
/// for FIRE 2.0 (as in ASE's `FIRE2`), with LAMMPS's `dmax = 0.1`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct FireParams {
    /// Initial time step `Δt` (unit masses; time units of `√(x²/E)`).
    pub dt: f64,
    /// Largest time step `Δt_max`.
    pub dt_max: f64,
    /// Smallest time step reached by `P ≤ 0` events, `Δt_min`.
    pub dt_min: f64,
    /// Steps with `P > 0` before `Δt` may grow (`N_min`, `N_delay`).
    pub n_min: usize,
    /// Time-step growth factor `f_inc` (> 1).
    pub f_inc: f64,
    /// Time-step cut factor `f_dec` (< 1).
    pub f_dec: f64,
    /// Mixing parameter after a reset, `α_start`.
    pub alpha_start: f64,
    /// Mixing decay factor `f_α` (< 1).
    pub f_alpha: f64,
    /// Largest move of any coordinate in one step (units of `x`).
    pub max_step: f64,
    /// No `Δt` cuts during the first `n_min` steps.
    pub initial_delay: bool,
    /// Give up (stop with [`StopReason::NonFinite`]) when non-finite steps
    /// have cut `Δt` below this: no finite step of useful length remains.
    pub dt_give_up: f64,
}

impl Default for FireParams {
    fn default() -> Self {
        Self {
            dt: 0.1,
            dt_max: 1.0,
            dt_min: 2e-3,
            n_min: 20,
            f_inc: 1.1,
            f_dec: 0.5,
            alpha_start: 0.25,
            f_alpha: 0.99,
            max_step: 0.1,
            initial_delay: true,
            dt_give_up: 1e-8,
        }
    }
}

impl FireParams {
    /// Defaults with the time step scaled to the objective: `dt_max =
    /// 1/√λ_max` (half the velocity-Verlet stability limit `2/√λ_max`, unit
    /// masses), `dt = dt_max/10`, `dt_min = dt_max/500`, with `λ_max` the
    /// largest Hessian eigenvalue at `x` (50 power iterations; the defaults
    /// are returned if the objective has no Hessian), and the step cap
    /// `max_step` (a length, e.g. a tenth of the lattice spacing).
    pub fn scaled_to(objective: &dyn Objective, x: &[f64], max_step: f64) -> Self {
        let mut p = Self {
            max_step,
            ..Self::default()
        };
        let mut g = vec![0.0; x.len()];
        let Some((_, h)) = objective.value_gradient_hessian(x, &mut g, Default::default()) else {
            return p;
        };
        let mut v: Vec<f64> = (0..x.len())
            .map(|i| (i as f64 * 0.754_877).sin() + 0.1)
            .collect();
        let mut hv = vec![0.0; x.len()];
        let mut lambda: f64 = 0.0;
        for _ in 0..50 {
            let n = v.iter().map(|a| a * a).sum::<f64>().sqrt();
            if n == 0.0 || !n.is_finite() {
                return p;
            }
            v.iter_mut().for_each(|a| *a /= n);
            h.mul_vec(&v, &mut hv);
            lambda = v.iter().zip(&hv).map(|(a, b)| a * b).sum();
            std::mem::swap(&mut v, &mut hv);
        }
        let lambda = lambda.abs().max(1e-300);
        p.dt_max = 1.0 / lambda.sqrt();
        p.dt = 0.1 * p.dt_max;
        p.dt_min = 2e-3 * p.dt_max;
        p
    }
}

/// The adaptive state of a FIRE run.
struct Dynamics {
    v: Vec<f64>,
    dt: f64,
    alpha: f64,
    positive_steps: usize,
}

impl Dynamics {
    /// Step 1 of the module doc: adapts `Δt`, `α` from the power and, on
    /// `P ≤ 0`, backs `x` off by half a step and stops.
    fn adapt(&mut self, step: usize, x: &mut [f64], force: &[f64], p: &FireParams) {
        if dot(force, &self.v) > 0.0 {
            self.positive_steps += 1;
            if self.positive_steps > p.n_min {
                self.dt = (self.dt * p.f_inc).min(p.dt_max);
                self.alpha *= p.f_alpha;
            }
            return;
        }
        self.positive_steps = 0;
        if !(p.initial_delay && step < p.n_min) {
            if self.dt * p.f_dec >= p.dt_min {
                self.dt *= p.f_dec;
            }
            self.alpha = p.alpha_start;
        }
        let half = 0.5 * self.dt;
        x.iter_mut()
            .zip(&self.v)
            .for_each(|(xi, vi)| *xi -= half * vi);
        self.v.iter_mut().for_each(|vi| *vi = 0.0);
    }

    /// Steps 2–3: velocity update, mixing, displacement cap.
    fn accelerate(&mut self, force: &[f64], max_step: f64) {
        let dt = self.dt;
        self.v
            .iter_mut()
            .zip(force)
            .for_each(|(vi, fi)| *vi += dt * fi);
        let (vn, fnorm) = (norm(&self.v), norm(force));
        if fnorm > 0.0 {
            let a = self.alpha;
            self.v
                .iter_mut()
                .zip(force)
                .for_each(|(vi, fi)| *vi = (1.0 - a) * *vi + a * vn * fi / fnorm);
        }
        let vmax = self.v.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if dt * vmax > max_step {
            let s = max_step / (dt * vmax);
            self.v.iter_mut().for_each(|vi| *vi *= s);
        }
    }

    /// After a non-finite step: stop, cut `Δt`, restart the mixing.
    fn reject(&mut self, p: &FireParams) {
        self.v.iter_mut().for_each(|vi| *vi = 0.0);
        self.dt *= p.f_dec;
        self.alpha = p.alpha_start;
        self.positive_steps = 0;
    }
}

/// Minimises `obj` from `x0` by FIRE 2.0.
///
/// * `stop` — the stopping criteria; `observer` is called once per
///   recorded iteration (iteration 0 is the start; one MD step per
///   iteration).
///
/// Returns the final point, its stop reason and the per-iteration history.
/// FIRE never reports [`StopReason::LineSearchFailed`].
///
/// # Panics
/// If `x0.len() != obj.dim()`.
pub fn fire(
    obj: &dyn Objective,
    x0: Vec<f64>,
    stop: &StopCriteria,
    params: &FireParams,
    observer: &mut dyn FnMut(&HistoryEntry),
) -> MinimiseResult {
    fire_observed(obj, x0, stop, params, &mut FnObserver(observer))
}

/// [`fire`] with a full [`Observer`] (checkpoints, interrupts).
pub fn fire_observed(
    obj: &dyn Objective,
    x0: Vec<f64>,
    stop: &StopCriteria,
    params: &FireParams,
    observer: &mut dyn Observer,
) -> MinimiseResult {
    let started = Run::new(super::Method::Fire, stop, observer).start(obj, x0);
    let Started {
        mut run,
        mut x,
        mut g,
        energy: _,
    } = match started {
        Ok(s) => s,
        Err(done) => return done,
    };
    let mut force: Vec<f64> = g.iter().map(|v| -v).collect();
    let mut dynamics = Dynamics {
        v: vec![0.0; x.len()],
        dt: params.dt,
        alpha: params.alpha_start,
        positive_steps: 0,
    };
    let mut iteration = 0;
    let mut rejected = false;
    // x after the back-off of step 1, where the integration starts; `x`
    // itself is always the last evaluated (accepted) state
    let mut base = x.clone();
    loop {
        if !rejected {
            base.copy_from_slice(&x);
            dynamics.adapt(iteration + 1, &mut base, &force, params);
        }
        dynamics.accelerate(&force, params.max_step);
        let trial: Vec<f64> = base
            .iter()
            .zip(&dynamics.v)
            .map(|(xi, vi)| xi + dynamics.dt * vi)
            .collect();
        let energy = obj.value_gradient(&trial, &mut g);
        run.evaluations += 1;
        rejected = !(energy.is_finite() && all_finite(&g));
        if rejected {
            dynamics.reject(params);
            if dynamics.dt < params.dt_give_up {
                return run.finish(x, StopReason::NonFinite);
            }
            continue;
        }
        iteration += 1;
        x = trial;
        force.iter_mut().zip(&g).for_each(|(fi, gi)| *fi = -gi);
        if let Some(reason) = run.record(iteration, energy, &g, &x) {
            return run.finish(x, reason);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    use crate::minimise::test_problems::Quadratic;

    /// Records every evaluated point.
    struct Recording<O> {
        inner: O,
        points: Mutex<Vec<Vec<f64>>>,
    }
    impl<O: Objective> Objective for Recording<O> {
        fn dim(&self) -> usize {
            self.inner.dim()
        }
        fn value(&self, x: &[f64]) -> f64 {
            self.points.lock().unwrap().push(x.to_vec());
            self.inner.value(x)
        }
        fn value_gradient(&self, x: &[f64], g: &mut [f64]) -> f64 {
            self.points.lock().unwrap().push(x.to_vec());
            self.inner.value_gradient(x, g)
        }
    }

    #[test]
    fn stiff_quadratic_converges_with_capped_first_step() {
        // Curvatures 1e4 and 1: the default Δt = 0.1 is 5× the stability
        // limit 2/√1e4 of the stiff direction. Uncapped, the first move
        // would be Δt²·F = 100 x₀ along it.
        let obj = Recording {
            inner: Quadratic::diagonal(&[1e4, 1.0], &[0.0, 0.0]),
            points: Mutex::new(Vec::new()),
        };
        let params = FireParams::default();
        let r = fire(
            &obj,
            vec![1.0, 1.0],
            &StopCriteria::default(),
            &params,
            &mut |_| {},
        );
        assert_eq!(r.stop, StopReason::ConvergedGradient);
        assert!(r.x.iter().all(|v| v.abs() <= 1e-8), "{:?}", r.x);
        let points = obj.points.lock().unwrap();
        let first_move = (0..2)
            .map(|k| (points[1][k] - points[0][k]).abs())
            .fold(0.0, f64::max);
        assert!(
            (first_move - params.max_step).abs() < 1e-15,
            "first move {first_move}"
        );
        drop(points);
        // With Δt_max at half the stability limit the run is
        // heavy-ball-like, O(√κ ln(1/tol)) ≈ 100 · 28 steps; with the
        // default Δt_max (above the limit) it degrades to O(κ).
        let limit = 2.0 / 1e4f64.sqrt();
        let tuned = FireParams {
            dt: 0.2 * limit,
            dt_max: 0.5 * limit,
            dt_min: 0.02 * 0.2 * limit,
            ..Default::default()
        };
        let t = fire(
            &obj,
            vec![1.0, 1.0],
            &StopCriteria::default(),
            &tuned,
            &mut |_| {},
        );
        assert_eq!(t.stop, StopReason::ConvergedGradient);
        assert!(t.iterations < 2800, "tuned: {} iterations", t.iterations);
        eprintln!(
            "stiff quadratic: default {} steps, tuned {} steps",
            r.iterations, t.iterations
        );
    }
}

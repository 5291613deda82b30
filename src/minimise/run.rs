//! Bookkeeping every minimiser shares.
//!
//! Lives here: [`Run`], which owns the clock, the history and the observer,
//! applies the [`StopCriteria`] at every accepted point and builds the
//! [`MinimiseResult`], with the start the gradient methods share
//! ([`Run::start`], [`Started`]); plus the few dense vector helpers the
//! methods use.
//! No algorithm lives here.

use std::time::Instant;

use super::objective::Objective;
use super::observer::Observer;
use super::report::{HistoryEntry, MinimiseResult, StopCriteria, StopReason};
use super::Method;

/// The record of one run in progress.
///
/// A method calls [`Run::record`] once per accepted point, starting with the
/// initial point as iteration 0, and stops when it returns a reason; it adds
/// its evaluation counts to the public counters.
pub(crate) struct Run<'a> {
    method: Method,
    stop: StopCriteria,
    start: Instant,
    history: Vec<HistoryEntry>,
    observer: &'a mut dyn Observer,
    /// Objective evaluations (value, value+gradient, or with Hessian).
    pub evaluations: usize,
    /// Hessian assemblies.
    pub hessian_evaluations: usize,
    /// Numeric factorisations attempted.
    pub factorisations: usize,
    /// Krylov (CG) iterations of Newton's inexact step solves.
    pub krylov_iterations: usize,
    /// Consecutive accepted points without progress (the stall test:
    /// unchanged from the previous point, or, with
    /// [`Run::stall_without_progress`], no new best energy or gradient norm).
    stalled: usize,
    /// The lowest energy and gradient norm recorded so far.
    best_energy: f64,
    best_gradient_norm: f64,
    /// Which points count as stalled ([`Run::stall_without_progress`]).
    stall_without_progress: bool,
    /// The uphill-drift guard ([`Run::guard_rise`]), if on.
    rise: Option<RiseGuard>,
}

/// The best accepted point of a run and how long the energy has stayed
/// above it.
struct RiseGuard {
    /// Relative rise above the best energy that is more than round-off.
    tolerance: f64,
    best: Option<Best>,
    /// Consecutive accepted points more than `tolerance · |E_best|` above
    /// the best energy.
    above: usize,
}

struct Best {
    energy: f64,
    gradient_norm: f64,
    x: Vec<f64>,
}

/// A run whose accepted points make no progress for this many consecutive
/// iterations ends with `LineSearchFailed`: the line search "succeeds"
/// with steps too small to move the state (e.g. at a kink of the energy),
/// or (Newton, [`Run::stall_without_progress`]) the iterates cycle between
/// the same few states (seen at a collapsed edge, a = π, k = 1, alternating
/// between two energies for 2000 iterations).
pub(crate) const STALL_LIMIT: usize = 50;

/// A guarded run whose accepted energies stay above the best seen by more
/// than its round-off tolerance for this many consecutive iterations ends
/// with `EnergyRising`. One accepted step can rise by at most the line
/// search's allowance (`roundoff · |E|`) above its start, so a point more
/// than that above the best is already the sum of several uphill steps;
/// requiring it for a window of points (not one) leaves a single noisy
/// trial that the next step undoes alone.
pub(crate) const RISE_WINDOW: usize = 10;

/// A gradient method's run after its start: the run, the point, its
/// gradient and energy.
pub(crate) struct Started<'a> {
    pub run: Run<'a>,
    pub x: Vec<f64>,
    pub g: Vec<f64>,
    pub energy: f64,
}

impl<'a> Run<'a> {
    /// The start CG, FIRE and L-BFGS share: checks `x0` against `obj`,
    /// evaluates the energy and gradient there (one evaluation) and records
    /// iteration 0. `Err` is the finished result when the start already
    /// ends the run (converged, non-finite, interrupted).
    ///
    /// # Panics
    /// If `x0.len() != obj.dim()`.
    // the `Err` is the run's finished result, returned once per run:
    // boxing it would only add an allocation
    #[allow(clippy::result_large_err)]
    pub fn start(
        mut self,
        obj: &dyn Objective,
        x0: Vec<f64>,
    ) -> Result<Started<'a>, MinimiseResult> {
        assert_eq!(x0.len(), obj.dim(), "x0 has the wrong length");
        let x = x0;
        let mut g = vec![0.0; x.len()];
        let energy = obj.value_gradient(&x, &mut g);
        self.evaluations += 1;
        if let Some(reason) = self.record(0, energy, &g, &x) {
            return Err(self.finish(x, reason));
        }
        Ok(Started {
            run: self,
            x,
            g,
            energy,
        })
    }

    /// Starts the clock for a run of `method` under `stop`.
    pub fn new(method: Method, stop: &StopCriteria, observer: &'a mut dyn Observer) -> Self {
        Self {
            method,
            stop: *stop,
            start: Instant::now(),
            history: Vec::new(),
            observer,
            evaluations: 0,
            hessian_evaluations: 0,
            factorisations: 0,
            krylov_iterations: 0,
            stalled: 0,
            best_energy: f64::INFINITY,
            best_gradient_norm: f64::INFINITY,
            stall_without_progress: false,
            rise: None,
        }
    }

    /// Turns on the uphill-drift guard for a method whose line search
    /// accepts values up to `roundoff · |E|` above its start: the run
    /// tracks its best point and stops with [`StopReason::EnergyRising`],
    /// returning that point, once the accepted energies have stayed more
    /// than `roundoff · |E_best|` above it for [`RISE_WINDOW`] iterations.
    pub fn guard_rise(mut self, roundoff: f64) -> Self {
        self.rise = Some(RiseGuard {
            tolerance: roundoff,
            best: None,
            above: 0,
        });
        self
    }

    /// Counts a point as stalled when it improves neither the best energy
    /// (by more than 4 ulps) nor the best gradient norm, instead of only
    /// when its energy and gradient norm equal the previous point's: for
    /// Newton, whose iterates were seen to 2-cycle (a = π, k = 1: two
    /// alternating states for 2000 iterations, which the default test,
    /// reset at every change, never ended).
    ///
    /// Not for the other methods: their energy or gradient norm is not
    /// monotone while they still make progress below the energy's
    /// resolution. Measured with this test on: FIRE at a = 2π, m = 4,
    /// k = 0.1, `gtol = 0` stopped after 856 iterations at
    /// E = 0.7270555241696208 (run on: 0.7270555241685078 by iteration
    /// 20000); on the default report's 37 paper bands L-BFGS converged on
    /// 17 instead of 21 and CG on 8 instead of 12 (stopped at the energy's
    /// resolution before `|∇E| ≤ 1e-8`).
    pub fn stall_without_progress(mut self) -> Self {
        self.stall_without_progress = true;
        self
    }

    /// Forgets the progress measured so far (the best energy and gradient
    /// norm of the stall test): for a driver whose objective changes
    /// between stages (the homotopy), where the true energy need not fall
    /// while a stage solves its own problem.
    pub fn restart_progress(&mut self) {
        self.stalled = 0;
        self.best_energy = f64::INFINITY;
        self.best_gradient_norm = f64::INFINITY;
    }

    /// Records the accepted point of `iteration` (energy and gradient),
    /// notifies the observer, and returns why to stop, if the run should.
    ///
    /// Tests, in order: non-finite energy or gradient norm; `‖g‖₂ ≤
    /// gradient_tolerance`; `|ΔE| ≤ energy_tolerance · (|E| + |E_prev|)/2`
    /// (if the tolerance is positive and there is a previous point);
    /// with the guard on ([`Run::guard_rise`]), [`RISE_WINDOW`] points
    /// above the best beyond round-off (`EnergyRising`);
    /// `iteration ≥ max_iterations`; [`STALL_LIMIT`] consecutive points
    /// improving neither the best energy nor the best gradient norm
    /// (`LineSearchFailed`: no progress);
    /// an interrupt requested by the observer.
    /// Convergence is thus checked before the iteration limit, and before
    /// any further step is attempted. `x` is the accepted point (offered to
    /// the observer, e.g. for checkpoints).
    pub fn record(
        &mut self,
        iteration: usize,
        energy: f64,
        gradient: &[f64],
        x: &[f64],
    ) -> Option<StopReason> {
        let gradient_norm = norm(gradient);
        let previous = self.history.last().map(|h| h.energy);
        let progress = if self.stall_without_progress {
            energy < self.best_energy - 4.0 * f64::EPSILON * energy.abs()
                || gradient_norm < self.best_gradient_norm
        } else {
            !self.history.last().is_some_and(|h| {
                (h.energy - energy).abs() <= 4.0 * f64::EPSILON * energy.abs()
                    && (h.gradient_norm - gradient_norm).abs() <= 4.0 * f64::EPSILON * gradient_norm
            })
        };
        self.stalled = if progress { 0 } else { self.stalled + 1 };
        self.best_energy = self.best_energy.min(energy);
        self.best_gradient_norm = self.best_gradient_norm.min(gradient_norm);
        let entry = HistoryEntry {
            iteration,
            time: self.start.elapsed().as_secs_f64(),
            energy,
            gradient_norm,
        };
        self.history.push(entry);
        self.observer.entry(&entry);
        self.observer.state(&entry, x);
        let rising = self
            .rise
            .as_mut()
            .is_some_and(|guard| guard.record(energy, gradient_norm, x));
        if !energy.is_finite() || !gradient_norm.is_finite() {
            return Some(StopReason::NonFinite);
        }
        if gradient_norm <= self.stop.gradient_tolerance {
            return Some(StopReason::ConvergedGradient);
        }
        if let Some(previous) = previous {
            let tol = self.stop.energy_tolerance;
            if tol > 0.0 && (energy - previous).abs() <= tol * 0.5 * (energy.abs() + previous.abs())
            {
                return Some(StopReason::ConvergedEnergy);
            }
        }
        if rising {
            return Some(StopReason::EnergyRising);
        }
        if iteration >= self.stop.max_iterations {
            return Some(StopReason::MaxIterations);
        }
        if self.stalled >= STALL_LIMIT {
            return Some(StopReason::LineSearchFailed);
        }
        if self.observer.interrupted() {
            return Some(StopReason::Interrupted);
        }
        None
    }

    /// Ends the run at `x` (the last recorded point) with reason `stop`;
    /// for [`StopReason::EnergyRising`] at the best recorded point instead.
    pub fn finish(self, x: Vec<f64>, stop: StopReason) -> MinimiseResult {
        let x = self.observer.returned_point(stop, x);
        let last = self.history.last().copied().unwrap_or(HistoryEntry {
            iteration: 0,
            time: 0.0,
            energy: f64::NAN,
            gradient_norm: f64::NAN,
        });
        let (x, energy, gradient_norm) = match self.rise.and_then(|g| g.best) {
            Some(best) if stop == StopReason::EnergyRising => {
                (best.x, best.energy, best.gradient_norm)
            }
            _ => (x, last.energy, last.gradient_norm),
        };
        MinimiseResult {
            method: self.method,
            x,
            energy,
            gradient_norm,
            iterations: last.iteration,
            evaluations: self.evaluations,
            hessian_evaluations: self.hessian_evaluations,
            factorisations: self.factorisations,
            krylov_iterations: self.krylov_iterations,
            stop,
            wall_time: self.start.elapsed().as_secs_f64(),
            history: self.history,
            homotopy: Vec::new(),
        }
    }
}

impl RiseGuard {
    /// Records an accepted point; true once the energy has stayed above the
    /// best beyond round-off for [`RISE_WINDOW`] points.
    fn record(&mut self, energy: f64, gradient_norm: f64, x: &[f64]) -> bool {
        if !energy.is_finite() {
            return false;
        }
        match &mut self.best {
            Some(best) if energy >= best.energy => {
                if energy - best.energy > self.tolerance * best.energy.abs() {
                    self.above += 1;
                } else {
                    self.above = 0;
                }
            }
            _ => {
                self.best = Some(Best {
                    energy,
                    gradient_norm,
                    x: x.to_vec(),
                });
                self.above = 0;
            }
        }
        self.above >= RISE_WINDOW
    }
}

/// `aᵀb`.
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(p, q)| p * q).sum()
}

/// `‖a‖₂`.
pub(crate) fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

/// `y ← y + s·x`.
pub(crate) fn axpy(s: f64, x: &[f64], y: &mut [f64]) {
    y.iter_mut().zip(x).for_each(|(yi, xi)| *yi += s * xi);
}

/// `x + s·d` as a new vector.
pub(crate) fn offset(x: &[f64], s: f64, d: &[f64]) -> Vec<f64> {
    x.iter().zip(d).map(|(xi, di)| xi + s * di).collect()
}

/// True if every entry is finite.
pub(crate) fn all_finite(a: &[f64]) -> bool {
    a.iter().all(|v| v.is_finite())
}

/// Removes from `v` its components along the orthonormal `modes`.
pub(crate) fn project_out(modes: &[Vec<f64>], v: &mut [f64]) {
    for m in modes {
        let c = dot(m, v);
        axpy(-c, m, v);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_that_stops_moving_ends_as_line_search_failed() {
        let stop = StopCriteria::default();
        let mut observer = |_: &HistoryEntry| {};
        let mut obs = crate::minimise::FnObserver(&mut observer);
        let mut run = Run::new(Method::Newton, &stop, &mut obs);
        let g = [3.0, 4.0];
        let x = [0.0, 0.0];
        assert_eq!(run.record(0, 1.5, &g, &x), None);
        for i in 1..STALL_LIMIT {
            assert_eq!(run.record(i, 1.5, &g, &x), None, "iteration {i}");
        }
        assert_eq!(
            run.record(STALL_LIMIT, 1.5, &g, &x),
            Some(StopReason::LineSearchFailed)
        );
        // a run that keeps improving (energy or gradient) is never stalled
        let mut run = Run::new(Method::Newton, &stop, &mut obs).stall_without_progress();
        for i in 0..3 * STALL_LIMIT {
            let e = if i % 2 == 0 {
                1.0 - 1e-3 * i as f64
            } else {
                1.0
            };
            let gi = [3.0 / (1.0 + i as f64), 0.0];
            assert_eq!(run.record(i, e, &gi, &x), None, "iteration {i}");
        }
        // a 2-cycle between the same two states (the old rule, "unchanged
        // from the previous point", reset on every step and let it run to
        // the iteration limit) is no progress
        let mut run = Run::new(Method::Newton, &stop, &mut obs).stall_without_progress();
        let (ga, gb) = ([3.0, 4.0], [2.0, 4.0]);
        let mut stopped = None;
        for i in 0..4 * STALL_LIMIT {
            let (e, g) = if i % 2 == 0 {
                (1.5, &ga)
            } else {
                (1.5 + 1e-14, &gb)
            };
            if let Some(r) = run.record(i, e, g, &x) {
                stopped = Some((i, r));
                break;
            }
        }
        assert_eq!(
            stopped,
            Some((STALL_LIMIT + 1, StopReason::LineSearchFailed))
        );
        // by default (FIRE, CG, L-BFGS) the 2-cycle is not a stall, an
        // unchanged point is
        let mut run = Run::new(Method::Newton, &stop, &mut obs);
        for i in 0..4 * STALL_LIMIT {
            let (e, g) = if i % 2 == 0 {
                (1.5, &ga)
            } else {
                (1.5 + 1e-14, &gb)
            };
            assert_eq!(run.record(i, e, g, &x), None, "iteration {i}");
        }
        let mut run = Run::new(Method::Newton, &stop, &mut obs);
        for i in 0..STALL_LIMIT {
            assert_eq!(run.record(i, 1.5, &g, &x), None);
        }
        assert_eq!(
            run.record(STALL_LIMIT, 1.5, &g, &x),
            Some(StopReason::LineSearchFailed)
        );
        // a driver that restarts the progress test (a new homotopy stage)
        // is not stalled by points worse than an earlier stage's best
        let mut run = Run::new(Method::Newton, &stop, &mut obs).stall_without_progress();
        assert_eq!(run.record(0, 1.0, &[1e-3, 0.0], &x), None);
        run.restart_progress();
        for i in 1..2 * STALL_LIMIT {
            let e = 2.0 - 1e-3 * i as f64;
            assert_eq!(run.record(i, e, &g, &x), None, "iteration {i}");
        }
    }

    #[test]
    fn a_guarded_run_drifting_uphill_stops_at_its_best_point() {
        // energies falling to a best at iteration 5, then each accepted
        // point 3e-13 higher (each within a 1e-12 round-off allowance of
        // its predecessor, so a line search takes them all): unguarded this
        // ran on to the iteration limit with E climbing; guarded it stops
        // RISE_WINDOW points after the rise passed 1e-12·|E_best|
        let stop = StopCriteria {
            max_iterations: 1000,
            ..Default::default()
        };
        let mut observer = |_: &HistoryEntry| {};
        let mut obs = crate::minimise::FnObserver(&mut observer);
        let mut run = Run::new(Method::Newton, &stop, &mut obs).guard_rise(1e-12);
        let g = [1.0];
        let energy = |i: usize| {
            if i <= 5 {
                1.0 + 1e-9 * (5 - i) as f64
            } else {
                1.0 + 3e-13 * (i - 5) as f64
            }
        };
        let mut stopped = None;
        for i in 0..1000 {
            if let Some(r) = run.record(i, energy(i), &g, &[i as f64]) {
                stopped = Some((i, r));
                break;
            }
        }
        // E − E_best > 1e-12 from iteration 9 (4 · 3e-13): the 10th such
        // point is iteration 18
        assert_eq!(stopped, Some((18, StopReason::EnergyRising)));
        let r = run.finish(vec![18.0], StopReason::EnergyRising);
        assert_eq!((r.x, r.energy, r.iterations), (vec![5.0], 1.0, 18));
        assert_eq!(r.history.len(), 19);
    }

    #[test]
    fn noise_without_drift_and_unguarded_runs_do_not_stop_rising() {
        // ±4e-13 noise around a flat energy never gets 1e-12 above the
        // best; a rise that comes back down within the window resets the
        // count; and an unguarded run (FIRE, Newton) ignores rises (the
        // gradient norms fall, so the stall test, which would end a run
        // making no progress at all, stays quiet)
        let stop = StopCriteria {
            max_iterations: 2000,
            ..Default::default()
        };
        let mut observer = |_: &HistoryEntry| {};
        let mut obs = crate::minimise::FnObserver(&mut observer);
        let g = |i: usize| [1.0 / (1.0 + i as f64)];
        let mut run = Run::new(Method::Newton, &stop, &mut obs).guard_rise(1e-12);
        for i in 0..1000 {
            let noise = 4e-13 * ((i * 7919) % 13) as f64 / 6.0 - 4e-13;
            assert_eq!(run.record(i, 1.0 + noise, &g(i), &[0.0]), None, "{i}");
        }
        let mut run = Run::new(Method::Newton, &stop, &mut obs).guard_rise(1e-12);
        for i in 0..1000 {
            let bump = if i % 20 < RISE_WINDOW - 1 { 5e-12 } else { 0.0 };
            let e = 1.0 - 1e-15 * i as f64 + if i == 0 { 0.0 } else { bump };
            assert_eq!(run.record(i, e, &g(i), &[0.0]), None, "{i}");
        }
        let mut run = Run::new(Method::Newton, &stop, &mut obs);
        for i in 0..1000 {
            assert_eq!(
                run.record(i, 1.0 + 1e-9 * i as f64, &g(i), &[0.0]),
                None,
                "{i}"
            );
        }
    }
}

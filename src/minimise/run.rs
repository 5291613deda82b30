//! Bookkeeping every minimiser shares.
//!
//! Lives here: [`Run`], which owns the clock, the history and the observer,
//! applies the [`StopCriteria`] at every accepted point and builds the
//! [`MinimiseResult`]; plus the few dense vector helpers the methods use.
//! No algorithm lives here.

use std::time::Instant;

use super::observer::Observer;
use super::report::{HistoryEntry, MinimiseResult, StopCriteria, StopReason};

/// The record of one run in progress.
///
/// A method calls [`Run::record`] once per accepted point, starting with the
/// initial point as iteration 0, and stops when it returns a reason; it adds
/// its evaluation counts to the public counters.
pub(crate) struct Run<'a> {
    method: &'static str,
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
    /// Consecutive accepted points at which neither the energy nor the
    /// gradient norm changed (to a few ulps).
    stalled: usize,
}

/// A run whose accepted points stop changing for this many consecutive
/// iterations ends with `LineSearchFailed` (the line search "succeeds" with
/// steps too small to move the state, e.g. at a kink of the energy).
pub(crate) const STALL_LIMIT: usize = 50;

impl<'a> Run<'a> {
    /// Starts the clock for a run of `method` under `stop`.
    pub fn new(method: &'static str, stop: &StopCriteria, observer: &'a mut dyn Observer) -> Self {
        Self {
            method,
            stop: *stop,
            start: Instant::now(),
            history: Vec::new(),
            observer,
            evaluations: 0,
            hessian_evaluations: 0,
            factorisations: 0,
            stalled: 0,
        }
    }

    /// Records the accepted point of `iteration` (energy and gradient),
    /// notifies the observer, and returns why to stop, if the run should.
    ///
    /// Tests, in order: non-finite energy or gradient norm; `‖g‖₂ ≤
    /// gradient_tolerance`; `|ΔE| ≤ energy_tolerance · (|E| + |E_prev|)/2`
    /// (if the tolerance is positive and there is a previous point);
    /// `iteration ≥ max_iterations`; [`STALL_LIMIT`] consecutive points with
    /// unchanged energy and gradient norm (`LineSearchFailed`: no progress);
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
        let unchanged = self.history.last().is_some_and(|h| {
            (h.energy - energy).abs() <= 4.0 * f64::EPSILON * energy.abs()
                && (h.gradient_norm - gradient_norm).abs() <= 4.0 * f64::EPSILON * gradient_norm
        });
        self.stalled = if unchanged { self.stalled + 1 } else { 0 };
        let entry = HistoryEntry {
            iteration,
            time: self.start.elapsed().as_secs_f64(),
            energy,
            gradient_norm,
        };
        self.history.push(entry);
        self.observer.entry(&entry);
        self.observer.state(&entry, x);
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

    /// Ends the run at `x` (the last recorded point) with reason `stop`.
    pub fn finish(self, x: Vec<f64>, stop: StopReason) -> MinimiseResult {
        let last = self.history.last().copied().unwrap_or(HistoryEntry {
            iteration: 0,
            time: 0.0,
            energy: f64::NAN,
            gradient_norm: f64::NAN,
        });
        MinimiseResult {
            method: self.method.to_string(),
            x,
            energy: last.energy,
            gradient_norm: last.gradient_norm,
            iterations: last.iteration,
            evaluations: self.evaluations,
            hessian_evaluations: self.hessian_evaluations,
            factorisations: self.factorisations,
            stop,
            wall_time: self.start.elapsed().as_secs_f64(),
            history: self.history,
            homotopy: Vec::new(),
        }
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
        let mut run = Run::new("test", &stop, &mut obs);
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
        // any change resets the count
        let mut run = Run::new("test", &stop, &mut obs);
        for i in 0..3 * STALL_LIMIT {
            let e = if i % 40 == 0 { 1.0 + i as f64 } else { 1.0 };
            assert_eq!(run.record(i, e, &g, &x), None, "iteration {i}");
        }
    }
}

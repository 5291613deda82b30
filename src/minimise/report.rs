//! What every minimiser run returns: stop reason, history, final state.
//!
//! Lives here: [`StopReason`], [`HistoryEntry`], [`MinimiseResult`] and the
//! stopping criteria [`StopCriteria`] shared by all methods.

use serde::{Deserialize, Serialize};

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StopReason {
    /// `‖∇E‖₂ ≤ gradient tolerance`.
    ConvergedGradient,
    /// Relative energy change below the energy tolerance.
    ConvergedEnergy,
    /// Iteration limit reached.
    MaxIterations,
    /// No acceptable step was found along a descent direction.
    LineSearchFailed,
    /// The energy or gradient became NaN or infinite.
    NonFinite,
    /// The observer asked the run to stop (e.g. Ctrl-C); the state is the
    /// last accepted point.
    Interrupted,
    /// The method needs a Hessian and the objective provides none
    /// ([`Objective::value_gradient_hessian`](super::Objective::value_gradient_hessian)
    /// returned `None`).
    NoHessian,
    /// A line-search method (CG, L-BFGS) drifted uphill: its line search
    /// accepts a value up to its round-off allowance above the previous
    /// one, and the accepted energies stayed more than that allowance above
    /// the best point seen for `RISE_WINDOW` (10) iterations. The result is
    /// the best point, not the last.
    EnergyRising,
}

impl StopReason {
    /// True for the two converged reasons.
    pub fn converged(self) -> bool {
        matches!(
            self,
            StopReason::ConvergedGradient | StopReason::ConvergedEnergy
        )
    }
    pub fn as_str(self) -> &'static str {
        match self {
            StopReason::ConvergedGradient => "converged-gradient",
            StopReason::ConvergedEnergy => "converged-energy",
            StopReason::MaxIterations => "max-iterations",
            StopReason::LineSearchFailed => "line-search-failed",
            StopReason::NonFinite => "non-finite",
            StopReason::Interrupted => "interrupted",
            StopReason::NoHessian => "no-hessian",
            StopReason::EnergyRising => "energy-rising",
        }
    }
}

impl std::fmt::Display for StopReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One row of a run's history.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HistoryEntry {
    pub iteration: usize,
    /// Seconds since the run started.
    pub time: f64,
    pub energy: f64,
    /// `‖∇E‖₂`.
    pub gradient_norm: f64,
}

/// When to stop.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StopCriteria {
    /// Stop when `‖∇E‖₂ ≤ gradient_tolerance`.
    pub gradient_tolerance: f64,
    /// Stop when `|ΔE| ≤ energy_tolerance · (|E| + |E_prev|)/2` between
    /// iterations (LAMMPS `etol`); `0` disables it.
    pub energy_tolerance: f64,
    pub max_iterations: usize,
}

impl Default for StopCriteria {
    fn default() -> Self {
        Self {
            gradient_tolerance: 1e-8,
            energy_tolerance: 0.0,
            max_iterations: 100_000,
        }
    }
}

/// Final state and record of a run.
///
/// `x`, `energy` and `gradient_norm` are of the returned point: the last
/// accepted one, except for [`StopReason::EnergyRising`], which returns the
/// best point seen (the history still lists every accepted point, and
/// `iterations` counts them all).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct MinimiseResult {
    pub method: super::Method,
    #[serde(skip)]
    pub x: Vec<f64>,
    pub energy: f64,
    pub gradient_norm: f64,
    pub iterations: usize,
    /// Objective evaluations (value or value+gradient).
    pub evaluations: usize,
    /// Hessian assemblies (Newton only).
    pub hessian_evaluations: usize,
    /// Numeric sparse Cholesky factorisations attempted, failed shifts
    /// included (Newton only).
    #[serde(default)]
    pub factorisations: usize,
    /// CG iterations of Newton's Krylov step solves (0 with the direct
    /// solve).
    #[serde(default)]
    pub krylov_iterations: usize,
    pub stop: StopReason,
    /// Wall time in seconds.
    pub wall_time: f64,
    pub history: Vec<HistoryEntry>,
    /// Newton's stiffness homotopy, stage by stage (empty without one):
    /// the run followed these stiffer problems before the true one, which
    /// can change the minimum reached.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub homotopy: Vec<super::newton::HomotopyStage>,
}

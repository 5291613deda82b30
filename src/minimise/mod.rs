//! Minimisers for any [`Objective`]: nonlinear CG, FIRE, L-BFGS, Newton.
//!
//! Lives here: the shared objective trait, result/stop types, the method
//! choice [`Method`] with its options [`MinimiseOptions`], and the one entry
//! point [`minimise`]. The algorithms live one per file: [`cg`] (PR+
//! conjugate gradient), [`fire`](mod@fire) (FIRE 2.0),
//! [`lbfgs`](mod@lbfgs) (L-BFGS), [`newton`](mod@newton) (shifted sparse
//! Newton), with the Hessian analysis of a state in [`stability`]
//! (Cholesky test), [`modes`] (lowest eigenpairs, Morse index),
//! [`continuation`] (branches of equilibria in a parameter, folds and
//! bifurcations) and
//! [`inertia`](mod@inertia) (Sylvester inertia of an `LDLᵀ`), with the line searches in [`line_search`] and the shared
//! bookkeeping (history, stop tests) in `run.rs`.
//!
//! Every run returns a [`StopReason`] and a [`HistoryEntry`] per accepted
//! iteration, iteration 0 (the start) included. Sign convention throughout:
//! the gradient is `∂E/∂x` (minus the force).

pub mod cg;
pub mod continuation;
#[cfg(test)]
mod continuation_tests;
pub mod factor_counts;
pub mod fire;
pub mod inertia;
mod krylov;
mod lanczos;
pub mod lbfgs;
pub mod line_search;
mod linear_solve;
pub mod modes;
#[cfg(test)]
mod modes_tests;
pub mod newton;
mod newton_corrector;
mod newton_homotopy;
mod newton_tr;
pub mod objective;
pub mod observer;
pub mod ordering;
pub mod report;
mod run;
pub mod stability;
#[cfg(test)]
mod test_problems;
#[cfg(test)]
mod tests;

use serde::{Deserialize, Serialize};

pub use cg::{conjugate_gradient, CgParams};
pub use continuation::{
    continue_branch, Branch, BranchEvent, BranchPoint, BranchStop, ContinuationError,
    ContinuationOptions, EventKind, Family, SoftScaled, StepKind,
};
pub use factor_counts::{factor_counts, FactorCounts};
pub use fire::{fire, FireParams};
pub use inertia::{index_by_inertia, MorseIndex, MorseMethod};
pub use krylov::KrylovParams;
pub use lbfgs::{lbfgs, LbfgsParams};
pub use line_search::{ArmijoParams, LineSearchFailure, WolfeParams};
pub use linear_solve::LinearSolver;
pub use modes::{
    lowest_modes, lowest_modes_of, Mode, ModeClass, ModeCounts, ModeThresholds, Modes, ModesError,
    ModesOptions,
};
pub use newton::{
    newton, CorrectorParams, Globalisation, HomotopyParams, HomotopyStage, NewtonParams,
    PsdProjection, TrustRegionParams,
};
pub use objective::Objective;
pub use observer::{FnObserver, Observer};
pub use report::{HistoryEntry, MinimiseResult, StopCriteria, StopReason};
pub use stability::{stability, Stability};

/// A minimisation algorithm.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Polak–Ribière+ nonlinear CG ([`conjugate_gradient`]), `"cg"`.
    #[serde(rename = "cg")]
    ConjugateGradient,
    /// FIRE 2.0 damped dynamics ([`fire()`]), `"fire"`.
    Fire,
    /// L-BFGS ([`lbfgs()`]), `"lbfgs"`; the default, as it needs only
    /// gradients.
    #[default]
    Lbfgs,
    /// Shifted sparse Newton ([`newton()`]), `"newton"`; needs a Hessian.
    Newton,
}

impl Method {
    /// All methods, in a fixed order.
    pub const ALL: [Method; 4] = [
        Method::ConjugateGradient,
        Method::Fire,
        Method::Lbfgs,
        Method::Newton,
    ];

    /// The short name (`"cg"`, `"fire"`, `"lbfgs"`, `"newton"`), as in
    /// serde and [`MinimiseResult::method`].
    pub fn as_str(self) -> &'static str {
        match self {
            Method::ConjugateGradient => "cg",
            Method::Fire => "fire",
            Method::Lbfgs => "lbfgs",
            Method::Newton => "newton",
        }
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A method name [`Method::from_str`](std::str::FromStr) did not know;
/// its message lists [`Method::ALL`]'s names.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownMethod(pub String);

impl std::fmt::Display for UnknownMethod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let names: Vec<&str> = Method::ALL.iter().map(|m| m.as_str()).collect();
        let (last, rest) = names.split_last().expect("at least one method");
        write!(
            f,
            "unknown minimiser {:?} (expected {} or {last})",
            self.0,
            rest.join(", ")
        )
    }
}

impl std::error::Error for UnknownMethod {}

impl std::str::FromStr for Method {
    type Err = UnknownMethod;

    /// Parses the short names of [`Method::as_str`] (ASCII case-insensitive).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Method::ALL
            .into_iter()
            .find(|m| m.as_str().eq_ignore_ascii_case(s))
            .ok_or_else(|| UnknownMethod(s.to_string()))
    }
}

/// Everything a run needs besides the objective and the start.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct MinimiseOptions {
    pub method: Method,
    pub stop: StopCriteria,
    pub cg: CgParams,
    pub fire: FireParams,
    pub lbfgs: LbfgsParams,
    pub newton: NewtonParams,
}

/// Minimises `obj` from `x0` with `options.method`.
///
/// * `x0` — start, `obj.dim()` values.
/// * `observer` — called once per history entry as it is recorded
///   (iteration 0 first), e.g. to drive a progress bar; see
///   [`minimise_observed`] for checkpoints and interrupts.
///
/// Returns the final point, energy and gradient norm, the stop reason,
/// counts and the full history.
///
/// # Panics
/// If `x0.len() != obj.dim()`.
pub fn minimise(
    obj: &dyn Objective,
    x0: Vec<f64>,
    options: &MinimiseOptions,
    observer: &mut dyn FnMut(&HistoryEntry),
) -> MinimiseResult {
    minimise_observed(obj, x0, options, &mut FnObserver(observer))
}

/// [`minimise`] with a full [`Observer`]: it also sees every accepted point
/// (checkpoints) and can stop the run (`StopReason::Interrupted`).
pub fn minimise_observed(
    obj: &dyn Objective,
    x0: Vec<f64>,
    options: &MinimiseOptions,
    observer: &mut dyn Observer,
) -> MinimiseResult {
    let stop = &options.stop;
    match options.method {
        Method::ConjugateGradient => {
            cg::conjugate_gradient_observed(obj, x0, stop, &options.cg, observer)
        }
        Method::Fire => fire::fire_observed(obj, x0, stop, &options.fire, observer),
        Method::Lbfgs => lbfgs::lbfgs_observed(obj, x0, stop, &options.lbfgs, observer),
        Method::Newton => newton::newton_observed(obj, x0, stop, &options.newton, observer),
    }
}

//! The moduli measurement's error: [`ModuliError`], what failed in the
//! constrained fits (clarabel not set up, or not solving the QP), which of
//! the measurement's fits it was, and a `fitted` moduli set that could not
//! be had. Every variant's `Display` is the message the crate has always
//! given; the fit that failed inside a named fit is its `source()`.

use clarabel::solver::{SolverError, SolverStatus};
use latcon_fem::Moduli;

/// What failed in the moduli measurement.
#[derive(Debug, thiserror::Error)]
pub enum ModuliError {
    /// clarabel refused the QP's data or settings.
    #[error("clarabel setup: {0}")]
    Setup(#[source] SolverError),
    /// clarabel ran but did not report `Solved` (or `AlmostSolved`).
    #[error("clarabel did not solve the fit: {0:?}")]
    NotSolved(SolverStatus),
    /// The fit of `(μ, μ̄)/kθ` to the bending probes failed.
    #[error("the bending fit (μ, μ̄) over {probes} probes: {source}")]
    BendingFit {
        probes: usize,
        #[source]
        source: Box<ModuliError>,
    },
    /// The fit of `(λ, μ_sh)/k_l` to the membrane probes failed.
    #[error("the membrane fit (λ, μ_sh) over {probes} probes: {source}")]
    MembraneFit {
        probes: usize,
        #[source]
        source: Box<ModuliError>,
    },
    /// The once-per-process measurement behind the `fitted` set failed
    /// (the error is the one that measurement keeps).
    #[error("the moduli fit: {0}")]
    Fitted(#[source] &'static ModuliError),
    /// A continuum model to probe could not be built.
    #[error("building the continuum model to probe: {0}")]
    ContinuumModel(#[source] latcon_fem::FemError),
    /// The `fitted` set, scaled to the lattice constants, is not finite.
    #[error("the moduli fit returned non-finite values: {0:?}")]
    NonFinite(Moduli),
}

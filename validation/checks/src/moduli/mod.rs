//! The moduli check: the lattice's continuum moduli, measured by
//! `latcon-moduli` (probes of homogeneous deformations of a periodic patch
//! and the constrained fit; its crate docs derive what each probe
//! measures), against the SI's printed values and the true-area
//! derivation (docs/design.md §6.1; SI "Connection between lattice and
//! continuum models").
//!
//! Expected from the true area per lattice point `√3r0²/2`: `μ = 3√3kθ/4`,
//! `μ̄ = −√3kθ/2`, `λ = μ_sh = √3k_l/4` — half the SI's printed bending
//! values, which assign one triangle `√3r0²/4` to each point.
//!
//! The continuum model goes through the same probes (`continuum`): its
//! measured `μ`, `μ̄`, `λ`, `μ_sh` for every registered discretisation ×
//! law against the moduli it was built with, counted as
//! `moduli.continuum.*` rows.
//!
//! Files: this one (the results, the parameters from a check scene), `run`
//! (table, verdicts and series from the measurement), `verdicts`,
//! `continuum` (the continuum model's rows and table), `section`, `tests`.

mod continuum;
mod run;
mod section;
mod verdicts;

use crate::error::CheckError;
use latcon_fem::Moduli;
use serde::Serialize;

pub use self::run::try_run_with;
pub use latcon_moduli::{
    expected_moduli, ModuliParams, Probe, BENDING_POWERS, MEMBRANE_POWERS, MIN_BENDING_RADII,
    MIN_STRAINS,
};
pub use section::{moduli_findings, moduli_section};

use super::fit::ConstrainedFit;
mod params;
use super::{CheckResult, Series};
use crate::registry::{Check, Requirements};
use latcon_lattice::LatticeTerms;
use latcon_report::Section;
use latcon_scene::mutant::Mutant;
use latcon_scene::{MeshKind, Scene};
pub use params::{ModuliKeys, ModuliQuickKeys};

/// One modulus in the comparison table.
#[derive(Debug, Clone, Serialize)]
pub struct ModulusRow {
    pub symbol: String,
    pub name: String,
    /// Measured value (absolute units).
    pub measured: f64,
    /// As printed in the SI (or the source the SI cites), absolute.
    pub si: f64,
    /// The true-area derivation (docs/design.md §6.1), absolute.
    pub lattice_exact: f64,
    pub ratio_to_si: f64,
    /// Where the SI value comes from.
    pub si_source: String,
    /// Relative residual of the fit the value comes from (0 for direct
    /// leading coefficients).
    pub fit_residual: f64,
}

/// Everything the moduli check measured.
#[derive(Debug, Clone, Serialize)]
pub struct ModuliResults {
    pub params: ModuliParams,
    pub bending_probes: Vec<Probe>,
    pub membrane_probes: Vec<Probe>,
    pub triangle_probe: Probe,
    /// `(μ, μ̄)/kθ`.
    pub bending_fit: ConstrainedFit,
    /// `(λ, μ_sh)/k_l`.
    pub membrane_fit: ConstrainedFit,
    pub table: Vec<ModulusRow>,
    /// The `fitted` moduli set (absolute, for `params.k_l`, `k_theta`).
    pub fitted: Moduli,
    /// The continuum model through the same probes, every registered
    /// discretisation × law (`latcon_moduli::continuum`).
    pub continuum: Vec<latcon_moduli::continuum::ContinuumProbes>,
    pub results: Vec<CheckResult>,
    pub series: Vec<Series>,
    /// Seconds.
    pub wall_time: f64,
}

/// Runs the moduli check with the default (`quick = false`) or reduced
/// sizes.
pub fn run(quick: bool) -> ModuliResults {
    run_with(
        &if quick {
            ModuliParams::quick()
        } else {
            ModuliParams::default()
        },
        None,
    )
}

/// Runs the moduli check with explicit parameters.
///
/// # Panics
/// If a fit's QP fails, which it does not for the parameters scene
/// validation accepts (a curvature range too narrow to extrapolate from is
/// refused there); [`try_run_with`] returns the error instead.
pub fn run_with(p: &ModuliParams, mutant: Option<Mutant>) -> ModuliResults {
    try_run_with(p, mutant).unwrap_or_else(|e| panic!("moduli check: {e}"))
}

/// Tolerance on a fitted modulus: the polynomial extrapolation to zero
/// amplitude leaves errors of the order of the first omitted term (`~x⁸`
/// relative to `x²` at `x ≤ 0.1`, i.e. ≲ 1e-7), far below any claim.
pub(crate) const FIT_TOLERANCE: f64 = 1e-6;

#[cfg(test)]
mod tests;

/// The moduli probes and fit.
pub struct ModuliCheck;
impl Check for ModuliCheck {
    type Params = ModuliKeys;
    type Output = ModuliResults;
    const REQUIRES: Requirements = Requirements {
        mesh: &[MeshKind::Periodic],
        terms: &[LatticeTerms::All],
        method: None,
        what: "mesh.kind = periodic, model.terms = all, minimiser.method = none",
    };
    fn run(
        scene: &Scene,
        keys: &ModuliKeys,
        quick: bool,
        mutant: Option<Mutant>,
    ) -> Result<Self::Output, CheckError> {
        try_run_with(&keys.params(scene, quick), mutant)
    }
    fn results(o: &Self::Output) -> &[CheckResult] {
        &o.results
    }
    fn section(o: &Self::Output) -> Section {
        moduli_section(o)
    }
    fn findings(o: &Self::Output) -> Vec<String> {
        moduli_findings(o)
    }
}

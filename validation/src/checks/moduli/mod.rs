//! Moduli probes and fit: the continuum coefficients of the lattice,
//! measured (docs/design.md §6.1; SI "Connection between lattice and continuum
//! models").
//!
//! Lattice energies of prescribed deformations of a periodic patch,
//! evaluated stencil by stencil on the unwrapped reference coordinates (no
//! boundaries; see [`super::probe`]), divided by the reference area:
//!
//! * **bending** (angular springs only): cylinders (the helix embedding,
//!   lattice rotated by `φ`; `H = 1/2r`, `K = 0`), spheres (`H = 1/R`,
//!   `K = 1/R²`), saddles at lattice angle `φ` (`H = 0`, `K = −1/R²`),
//!   compared with `2μH² + μ̄K` (SI eqs. `CH01`, `eq:EBcurv04`,
//!   `eq:moduli01`);
//! * **membrane** (springs only): dilatation `x → (1+e)x`, simple shear
//!   `γ` and uniaxial stretch `e` at lattice angle `φ`, compared with the
//!   area law `2μ_s ε²` (SI eqs. `eq:areDens01`, `k_l_mu_s`) with both
//!   strain measures, `ε = (J − 1)/2` and the SI's `ε = (r − r0)/r0`, and
//!   with small-strain linear elasticity `(λ/2)(tr ε)² + μ_sh ε:ε`
//!   (Seung & Nelson 1988: `λ = μ_sh = √3k_l/4`);
//! * the isolated triangle under dilatation (SI eq. `k_l_mu_s_1`).
//!
//! Every probe is evaluated at several small curvatures `x = r0/R` (or
//! strains) and its density is fit by `c₂x² + c₄x⁴ + c₆x⁶` (bending, even in
//! `1/R`) or `c₂x² + … + c₆x⁶` (membrane, not even in the strain); the leading coefficient
//! `c₂` is the measurement ([`super::fit::leading_coefficients`]). The
//! continuum coefficients are then fit to all leading coefficients at once
//! by constrained least squares (clarabel): `(μ, μ̄)` with `μ > 0`,
//! `−2μ < μ̄ < 0`, and `(λ, μ_sh)` with `μ_sh > 0`, `λ + μ_sh > 0`. The fit is
//! the `fitted` moduli set ([`ModuliResults::fitted`]).
//!
//! Expected from the true area per lattice point `√3r0²/2` (derivation:
//! each point carries three triplets; on a cylinder the turning angles are
//! `r0 cos²ψ/r`, and `Σ cos⁴ = 9/8`, so the density is
//! `(kθ/2)(9/8)(r0/r)² / (√3r0²/2) = (3√3/8)kθ/r² = (3√3/2)kθH²`; on the
//! sphere every triplet turns by `r0/R`: `√3kθ/R²`; on the saddle by
//! `r0 cos2ψ/R`: `(√3/2)kθ/R²`): `μ = 3√3kθ/4`, `μ̄ = −√3kθ/2` — half the
//! SI's printed values, which assign one triangle `√3r0²/4` to each point.

mod section;
pub use section::moduli_section;
mod probes;
mod run;
mod verdicts;

use std::f64::consts::PI;

use latcon_fem::{Moduli, ModuliSet};
use latcon_lattice::LatticeBending;
use serde::Serialize;

pub use self::run::try_run_with;
use super::fit::ConstrainedFit;
use super::keys::CheckKeys;
use super::{CheckResult, Series};
use crate::scene::Scene;

/// Powers of the bending probes' fit `c₂x² + c₄x⁴ + c₆x⁶` (even in `1/R`).
pub(crate) const BENDING_POWERS: [i32; 3] = [2, 4, 6];

/// Powers of the membrane probes' fit `c₂e² + … + c₆e⁶` (not even in `e`).
pub(crate) const MEMBRANE_POWERS: [i32; 5] = [2, 3, 4, 5, 6];

/// Fewest strain magnitudes the membrane fit can take: each magnitude gives
/// two samples (`±e`) and the fit has `MEMBRANE_POWERS.len() = 5` unknowns,
/// so `2 · strains ≥ 5`, i.e. `strains ≥ 3` (with 2 the least-squares
/// system is underdetermined). Scene validation enforces it.
pub const MIN_STRAINS: usize = MEMBRANE_POWERS.len().div_ceil(2);

/// Fewest radii the bending fit can take: one sample per radius,
/// `BENDING_POWERS.len() = 3` unknowns.
pub const MIN_BENDING_RADII: usize = BENDING_POWERS.len();

/// Parameters of the moduli check.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModuliParams {
    /// Periodic patch side `n` (the probes are homogeneous, so any `n ≥ 3`
    /// gives the same densities; default 6).
    pub side: usize,
    /// Lattice spacing `r0` (default 1).
    pub spacing: f64,
    /// `k_l` (default 1).
    pub k_l: f64,
    /// `kθ` (default 1).
    pub k_theta: f64,
    /// Lattice angles `φ ∈ [0, π/3)` for cylinders, saddles, shear and
    /// uniaxial stretch (default 12).
    pub angles: usize,
    /// Radii per bending probe (default 8).
    pub radii: usize,
    /// Curvature range `r0/R` (default 0.02 ..= 0.1).
    pub min_curvature: f64,
    pub max_curvature: f64,
    /// Strain magnitudes per membrane probe, geometric from
    /// `max_strain/10` to `max_strain`, each with both signs (default 4,
    /// `max_strain = 1e-2`; at least [`MIN_STRAINS`]).
    pub strains: usize,
    pub max_strain: f64,
    /// The lattice's bending interaction (default: the paper's angular
    /// springs; scene key `model.lattice_bending`).
    pub bending: LatticeBending,
    /// The deliberately wrong model the check measures ([`crate::mutant`];
    /// `None`: the true model). Not a scene key.
    #[serde(skip)]
    pub mutant: Option<crate::mutant::Mutant>,
}

impl Default for ModuliParams {
    fn default() -> Self {
        Self {
            side: 6,
            spacing: 1.0,
            k_l: 1.0,
            k_theta: 1.0,
            angles: 12,
            radii: 8,
            min_curvature: 0.02,
            max_curvature: 0.1,
            strains: 4,
            max_strain: 1e-2,
            bending: LatticeBending::Angular,
            mutant: None,
        }
    }
}

impl ModuliParams {
    /// Reduced sizes for the quick report.
    pub fn quick() -> Self {
        Self {
            side: 3,
            angles: 6,
            radii: 4,
            ..Self::default()
        }
    }

    /// From a check scene: `mesh.side`, `mesh.spacing`,
    /// `model.spring_stiffness` (`k_l`), `model.stretchability` (`kθ =
    /// k·k_l` in units `w = 1`) and the `[check]` keys.
    pub fn from_scene(scene: &Scene, quick: bool) -> Self {
        let base = if quick {
            Self::quick()
        } else {
            Self::default()
        };
        let k = CheckKeys::new(scene, quick);
        Self {
            side: k.side(base.side),
            spacing: scene.mesh.spacing,
            k_l: scene.model.spring_stiffness,
            k_theta: scene.model.stretchability * scene.model.spring_stiffness,
            angles: k.size(|c| c.angles, |q| q.angles, base.angles),
            radii: k.size(|c| c.radii, |q| q.radii, base.radii),
            min_curvature: k.value(|c| c.min_curvature, base.min_curvature),
            max_curvature: k.value(|c| c.max_curvature, base.max_curvature),
            strains: k.size(|c| c.strains, |q| q.strains, base.strains),
            max_strain: k.value(|c| c.max_strain, base.max_strain),
            bending: scene.model.lattice_bending,
            mutant: None,
        }
    }

    fn lattice_angles(&self) -> Vec<f64> {
        (0..self.angles)
            .map(|i| i as f64 * PI / (3.0 * self.angles as f64))
            .collect()
    }
}

/// One probe: a family of deformations at several amplitudes, its
/// densities and the leading coefficient.
#[derive(Debug, Clone, Serialize)]
pub struct Probe {
    /// `cylinder`, `sphere`, `saddle`, `dilatation`, `shear`, `uniaxial`,
    /// `triangle-dilatation`.
    pub kind: String,
    /// Lattice angle `φ` (radians; 0 where it does not apply).
    pub angle: f64,
    /// Amplitudes: `r0/R` (bending) or strain parameter (membrane).
    pub amplitude: Vec<f64>,
    /// Energy density `E/A_ref`, in units `kθ/r0²` (bending) or `k_l`
    /// (membrane).
    pub density: Vec<f64>,
    /// Leading coefficient `c₂` of the density in the amplitude.
    pub leading: f64,
    /// The next coefficient (`c₄` bending, `c₃` membrane).
    pub next: f64,
    /// Largest relative misfit of the polynomial fit.
    pub fit_misfit: f64,
    /// Row of the continuum fit: density per amplitude² =
    /// `row · (μ, μ̄)/kθ` or `row · (λ, μ_sh)/k_l`.
    pub row: [f64; 2],
    /// `c₂` predicted by the lattice-exact moduli.
    pub predicted: f64,
}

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
    pub results: Vec<CheckResult>,
    pub series: Vec<Series>,
    /// Seconds.
    pub wall_time: f64,
}

/// Runs the moduli check with the default (`quick = false`) or reduced
/// sizes.
pub fn run(quick: bool) -> ModuliResults {
    run_with(&if quick {
        ModuliParams::quick()
    } else {
        ModuliParams::default()
    })
}

/// The moduli the check expects: the membrane constants of the true-area
/// derivation (`lattice-exact`) and the bending moduli of the lattice's
/// bending interaction, derived in its own file (for the angular springs
/// the `lattice-exact` values, `μ = 3√3kθ/4`, `μ̄ = −√3kθ/2`).
pub fn expected_moduli(bending: LatticeBending, k_l: f64, k_theta: f64) -> Moduli {
    let [mu, mubar] = bending.entry().continuum_limit;
    Moduli {
        splay: mu * k_theta,
        saddle_splay: mubar * k_theta,
        ..ModuliSet::LatticeExact.moduli(k_l, k_theta)
    }
}

/// Runs the moduli check with explicit parameters.
///
/// # Panics
/// If a fit's QP fails, which it does not for the parameters scene
/// validation accepts (a curvature range too narrow to extrapolate from is
/// refused there); [`try_run_with`] returns the error instead.
pub fn run_with(p: &ModuliParams) -> ModuliResults {
    try_run_with(p).unwrap_or_else(|e| panic!("moduli check: {e}"))
}

/// Tolerance on a fitted modulus: the polynomial extrapolation to zero
/// amplitude leaves errors of the order of the first omitted term (`~x⁸`
/// relative to `x²` at `x ≤ 0.1`, i.e. ≲ 1e-7), far below any claim.
pub(crate) const FIT_TOLERANCE: f64 = 1e-6;

#[cfg(test)]
mod tests;

//! latcon-moduli: the lattice's continuum moduli, measured.
//!
//! Lattice energies of prescribed deformations of a periodic patch,
//! evaluated stencil by stencil on the unwrapped reference coordinates (no
//! boundaries; [`probe`]), divided by the reference area, fitted in their
//! amplitude ([`fit`]), and the continuum coefficients fitted to all of
//! them at once ([`measure`]); the `fitted` moduli set a continuum scene
//! may name ([`fitted`]); what can fail is one [`ModuliError`] ([`error`]).
//! A measurement, not a verdict: the moduli check
//! (`latcon-checks`) compares it with the SI and the true-area derivation.
//!
//! The probes:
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
//! `c₂` is the measurement ([`fit::leading_coefficients`]). The
//! continuum coefficients are then fit to all leading coefficients at once
//! by constrained least squares (clarabel): `(μ, μ̄)` with `μ > 0`,
//! `−2μ < μ̄ < 0`, and `(λ, μ_sh)` with `μ_sh > 0`, `λ + μ_sh > 0`. The fit is
//! the `fitted` moduli set ([`ModuliMeasurement::fitted`]).
//!
//! Expected from the true area per lattice point `√3r0²/2` (derivation:
//! each point carries three triplets; on a cylinder the turning angles are
//! `r0 cos²ψ/r`, and `Σ cos⁴ = 9/8`, so the density is
//! `(kθ/2)(9/8)(r0/r)² / (√3r0²/2) = (3√3/8)kθ/r² = (3√3/2)kθH²`; on the
//! sphere every triplet turns by `r0/R`: `√3kθ/R²`; on the saddle by
//! `r0 cos2ψ/R`: `(√3/2)kθ/R²`): `μ = 3√3kθ/4`, `μ̄ = −√3kθ/2` — half the
//! SI's printed values, which assign one triangle `√3r0²/4` to each point.

pub mod continuum;
pub mod error;
pub mod fit;
pub mod fitted;
mod measure;
pub mod probe;
mod probes;

use std::f64::consts::PI;

use latcon_fem::{Moduli, ModuliSet};
use latcon_lattice::LatticeBending;
use serde::Serialize;

pub use error::ModuliError;
pub use measure::{measure, ModuliMeasurement};
pub use probes::signed_strains;

/// Powers of the bending probes' fit `c₂x² + c₄x⁴ + c₆x⁶` (even in `1/R`).
pub const BENDING_POWERS: [i32; 3] = [2, 4, 6];

/// Powers of the membrane probes' fit `c₂e² + … + c₆e⁶` (not even in `e`).
pub const MEMBRANE_POWERS: [i32; 5] = [2, 3, 4, 5, 6];

/// Fewest strain magnitudes the membrane fit can take: each magnitude gives
/// two samples (`±e`) and the fit has `MEMBRANE_POWERS.len() = 5` unknowns,
/// so `2 · strains ≥ 5`, i.e. `strains ≥ 3` (with 2 the least-squares
/// system is underdetermined). The check scene's validation enforces it.
pub const MIN_STRAINS: usize = MEMBRANE_POWERS.len().div_ceil(2);

/// Fewest radii the bending fit can take: one sample per radius,
/// `BENDING_POWERS.len() = 3` unknowns.
pub const MIN_BENDING_RADII: usize = BENDING_POWERS.len();

/// Sizes and lattice constants of the moduli measurement.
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

    /// The lattice angles `φ = iπ/(3·angles)`, `i < angles`.
    pub fn lattice_angles(&self) -> Vec<f64> {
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

/// `n` values from `lo` to `hi` spaced evenly in `log` (`lo` alone when
/// `n = 1`).
pub fn geometric(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    if n == 1 {
        return vec![lo];
    }
    (0..n)
        .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
        .collect()
}

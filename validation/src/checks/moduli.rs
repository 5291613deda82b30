//! Moduli probes and fit: the continuum coefficients of the lattice,
//! measured (DESIGN §6.1; SI "Connection between lattice and continuum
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

use std::f64::consts::PI;
use std::time::Instant;

use latcon::mesh::{periodic_patch, single_triangle, LatticeMesh};
use latcon::SQRT3;
use latcon_fem::{Moduli, ModuliSet};
use serde::Serialize;

use super::fit::{constrained_least_squares, leading_coefficients, ConstrainedFit, Inequality};
use super::keys::CheckKeys;
use super::probe::{bending_sum, spring_sum, LocalMap};
use super::{geometric, isotropy, CheckResult, Series, ToleranceKind};
use crate::scene::Scene;
use latcon_lattice::LatticeBending;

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
    /// The true-area derivation (DESIGN §6.1), absolute.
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

impl ModuliResults {
    /// The fit as a named moduli set.
    pub fn fitted_set(&self) -> ModuliSet {
        ModuliSet::Fitted(self.fitted)
    }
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

/// Bending energy density of `map` on `mesh` (for the angular springs
/// `kθ Σ ½(θ−π)² / A_ref`), in units `kθ/r0²` (so that its leading
/// coefficient in `r0/R` is dimensionless).
fn bending_density(mesh: &LatticeMesh, bending: LatticeBending, map: &LocalMap) -> f64 {
    bending_sum(mesh, bending, map) * mesh.spacing * mesh.spacing / mesh.reference_area()
}

/// Spring energy density `Σ ½(r−r0)² / A_ref` in units `k_l`.
fn spring_density(mesh: &LatticeMesh, map: &LocalMap) -> f64 {
    spring_sum(mesh, map) / mesh.reference_area()
}

/// `R(φ)ᵀ G R(φ)` for a 2×2 `G`.
fn rotated(g: [[f64; 2]; 2], phi: f64) -> [[f64; 2]; 2] {
    let (s, c) = phi.sin_cos();
    let r = [[c, -s], [s, c]];
    let mut gr = [[0.0; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            gr[i][j] = (0..2).map(|k| g[i][k] * r[k][j]).sum();
        }
    }
    let mut out = [[0.0; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            out[i][j] = (0..2).map(|k| r[k][i] * gr[k][j]).sum();
        }
    }
    out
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

fn bending_probe(
    mesh: &LatticeMesh,
    bending: LatticeBending,
    kind: &str,
    angle: f64,
    curvatures: &[f64],
    make: impl Fn(f64) -> LocalMap,
    row: [f64; 2],
) -> Probe {
    let r0 = mesh.spacing;
    let density: Vec<f64> = curvatures
        .iter()
        .map(|&x| bending_density(mesh, bending, &make(r0 / x)))
        .collect();
    let fit = leading_coefficients(curvatures, &density, &BENDING_POWERS);
    let exact = expected_moduli(bending, 1.0, 1.0);
    Probe {
        kind: kind.into(),
        angle,
        amplitude: curvatures.to_vec(),
        density,
        leading: fit.coefficient(2),
        next: fit.coefficient(4),
        fit_misfit: fit.max_relative_misfit,
        row,
        predicted: row[0] * exact.splay + row[1] * exact.saddle_splay,
    }
}

fn membrane_probe(
    mesh: &LatticeMesh,
    kind: &str,
    angle: f64,
    strains: &[f64],
    make: impl Fn(f64) -> [[f64; 2]; 2],
    row: [f64; 2],
) -> Probe {
    let density: Vec<f64> = strains
        .iter()
        .map(|&e| spring_density(mesh, &LocalMap::Affine { f: make(e) }))
        .collect();
    let fit = leading_coefficients(strains, &density, &MEMBRANE_POWERS);
    let exact = ModuliSet::LatticeExact.moduli(1.0, 1.0);
    Probe {
        kind: kind.into(),
        angle,
        amplitude: strains.to_vec(),
        density,
        leading: fit.coefficient(2),
        next: fit.coefficient(3),
        fit_misfit: fit.max_relative_misfit,
        row,
        predicted: row[0] * exact.lame_lambda + row[1] * exact.shear,
    }
}

/// Strain magnitudes `max/10 ..= max`, each with both signs.
fn signed_strains(p: &ModuliParams) -> Vec<f64> {
    let mags = geometric(p.max_strain / 10.0, p.max_strain, p.strains);
    mags.iter().flat_map(|&e| [-e, e]).collect()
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

/// [`run_with`], with a failed fit (clarabel not solving the QP) as an
/// error naming the fit.
pub fn try_run_with(p: &ModuliParams) -> Result<ModuliResults, String> {
    let t0 = Instant::now();
    let mesh = periodic_patch(p.side, p.spacing).expect("valid periodic patch");
    let curv = geometric(p.min_curvature, p.max_curvature, p.radii);
    let angles = p.lattice_angles();

    // --- bending probes -------------------------------------------------
    let mut bending = Vec::new();
    for &phi in &angles {
        bending.push(bending_probe(
            &mesh,
            p.bending,
            "cylinder",
            phi,
            &curv,
            |r| LocalMap::Cylinder {
                radius: r,
                angle: phi,
            },
            [0.5, 0.0],
        ));
    }
    bending.push(bending_probe(
        &mesh,
        p.bending,
        "sphere",
        0.0,
        &curv,
        |r| LocalMap::Sphere { radius: r },
        [2.0, 1.0],
    ));
    for &phi in &angles {
        bending.push(bending_probe(
            &mesh,
            p.bending,
            "saddle",
            phi,
            &curv,
            |r| LocalMap::Saddle {
                radius: r,
                angle: phi,
            },
            [0.0, -1.0],
        ));
    }
    let a: Vec<Vec<f64>> = bending.iter().map(|pr| pr.row.to_vec()).collect();
    let b: Vec<f64> = bending.iter().map(|pr| pr.leading).collect();
    let bending_fit = constrained_least_squares(
        &a,
        &b,
        &[
            Inequality::new("μ > 0", vec![1.0, 0.0], 0.0),
            Inequality::new("μ̄ < 0", vec![0.0, -1.0], 0.0),
            Inequality::new("μ̄ > −2μ", vec![2.0, 1.0], 0.0),
        ],
    )
    .map_err(|e| format!("the bending fit (μ, μ̄) over {} probes: {e}", bending.len()))?;

    // --- membrane probes ------------------------------------------------
    let strains = signed_strains(p);
    let mut membrane = vec![membrane_probe(
        &mesh,
        "dilatation",
        0.0,
        &strains,
        |e| [[1.0 + e, 0.0], [0.0, 1.0 + e]],
        [2.0, 2.0],
    )];
    for &phi in &angles {
        membrane.push(membrane_probe(
            &mesh,
            "shear",
            phi,
            &strains,
            |g| rotated([[1.0, g], [0.0, 1.0]], phi),
            [0.0, 0.5],
        ));
    }
    for &phi in &angles {
        membrane.push(membrane_probe(
            &mesh,
            "uniaxial",
            phi,
            &strains,
            |e| rotated([[1.0 + e, 0.0], [0.0, 1.0]], phi),
            [0.5, 1.0],
        ));
    }
    let a: Vec<Vec<f64>> = membrane.iter().map(|pr| pr.row.to_vec()).collect();
    let b: Vec<f64> = membrane.iter().map(|pr| pr.leading).collect();
    let membrane_fit = constrained_least_squares(
        &a,
        &b,
        &[
            Inequality::new("μ_sh > 0", vec![0.0, 1.0], 0.0),
            Inequality::new("λ + μ_sh > 0", vec![1.0, 1.0], 0.0),
        ],
    )
    .map_err(|e| {
        format!(
            "the membrane fit (λ, μ_sh) over {} probes: {e}",
            membrane.len()
        )
    })?;

    // area law, both strain measures, from the dilatation densities:
    // ε_r = (r − r0)/r0 = e, ε_J = (J − 1)/2 = e + e²/2.
    let dil = &membrane[0];
    let eps_j: Vec<f64> = strains.iter().map(|e| e + 0.5 * e * e).collect();
    let area_law_j = leading_coefficients(&eps_j, &dil.density, &MEMBRANE_POWERS);
    let mu_s_j = 0.5 * area_law_j.coefficient(2);
    let mu_s_r = 0.5 * dil.leading;

    // isolated triangle, SI eq. k_l_mu_s_1: density 2μ_s1 e²; its row
    // [4, 4] makes the lattice-exact prediction 4(λ + μ_sh) = 2√3 (twice
    // the periodic lattice's, no spring is shared)
    let tri = single_triangle(p.spacing).expect("valid triangle");
    let triangle_probe = membrane_probe(
        &tri,
        "triangle-dilatation",
        0.0,
        &strains,
        |e| [[1.0 + e, 0.0], [0.0, 1.0 + e]],
        [4.0, 4.0],
    );
    let mu_s1 = 0.5 * triangle_probe.leading;

    let (kt, kl) = (p.k_theta, p.k_l);
    let si = ModuliSet::Si.moduli(kl, kt);
    let exact = expected_moduli(p.bending, kl, kt);
    // the SI's bending values are claims about the paper's angular springs
    let paper = p.bending == LatticeBending::Angular;
    let si_bending = |v: f64| if paper { v } else { f64::NAN };
    let mu = bending_fit.coefficients[0] * kt;
    let mubar = bending_fit.coefficients[1] * kt;
    let lambda = membrane_fit.coefficients[0] * kl;
    let shear = membrane_fit.coefficients[1] * kl;
    let fitted = Moduli {
        splay: mu,
        saddle_splay: mubar,
        area: mu_s_j * kl,
        lame_lambda: lambda,
        shear,
    };

    let row = |symbol: &str, name: &str, measured: f64, si: f64, ex: f64, src: &str, res: f64| {
        ModulusRow {
            symbol: symbol.into(),
            name: name.into(),
            measured,
            si,
            lattice_exact: ex,
            ratio_to_si: measured / si,
            si_source: src.into(),
            fit_residual: res,
        }
    };
    let table = vec![
        row(
            "μ",
            "splay",
            mu,
            si_bending(si.splay),
            exact.splay,
            if paper {
                "SI eq. moduli01: 3√3kθ/2"
            } else {
                "— (the SI's value is for the angular springs)"
            },
            bending_fit.relative_residual,
        ),
        row(
            "μ̄",
            "saddle splay",
            mubar,
            si_bending(si.saddle_splay),
            exact.saddle_splay,
            if paper {
                "SI eq. moduli01: −√3kθ"
            } else {
                "— (the SI's value is for the angular springs)"
            },
            bending_fit.relative_residual,
        ),
        row(
            "μ_s",
            "area modulus (ε = (J−1)/2)",
            mu_s_j * kl,
            si.area,
            exact.area,
            "SI eq. k_l_mu_s: √3k_l/2",
            area_law_j.max_relative_misfit,
        ),
        row(
            "μ_s",
            "area modulus (ε = (r−r0)/r0)",
            mu_s_r * kl,
            si.area,
            exact.area,
            "SI eq. k_l_mu_s: √3k_l/2",
            dil.fit_misfit,
        ),
        row(
            "μ_s1",
            "isolated-triangle area modulus",
            mu_s1 * kl,
            SQRT3 * kl,
            SQRT3 * kl,
            "SI eq. k_l_mu_s_1: √3k_l",
            triangle_probe.fit_misfit,
        ),
        row(
            "λ",
            "Lamé constant",
            lambda,
            si.lame_lambda,
            exact.lame_lambda,
            "Seung & Nelson 1988 (cited at SI eq. k_l_mu_s): √3k_l/4",
            membrane_fit.relative_residual,
        ),
        row(
            "μ_sh",
            "shear modulus",
            shear,
            si.shear,
            exact.shear,
            "Seung & Nelson 1988 (cited at SI eq. k_l_mu_s): √3k_l/4",
            membrane_fit.relative_residual,
        ),
    ];

    let results = results(
        p,
        &bending,
        &membrane,
        &bending_fit,
        &membrane_fit,
        &fitted,
        mu_s_r * kl,
        mu_s1 * kl,
    );
    let mut series = Vec::new();
    for pr in bending.iter().chain(&membrane).chain([&triangle_probe]) {
        let label = if pr.angle != 0.0 || matches!(pr.kind.as_str(), "cylinder" | "saddle") {
            format!("{} φ = {:.4}", pr.kind, pr.angle)
        } else {
            pr.kind.clone()
        };
        // density per amplitude², normalised by the lattice-exact c₂
        let y = pr
            .amplitude
            .iter()
            .zip(&pr.density)
            .map(|(x, d)| d / (x * x) / pr.predicted)
            .collect();
        series.push(Series::new(
            format!("moduli.{}-{:.4}", pr.kind, pr.angle),
            label,
            if matches!(pr.kind.as_str(), "cylinder" | "sphere" | "saddle") {
                "r0/R"
            } else {
                "strain"
            },
            "density / (lattice-exact c₂ · amplitude²)",
            pr.amplitude.clone(),
            y,
        ));
    }
    Ok(ModuliResults {
        params: p.clone(),
        bending_probes: bending,
        membrane_probes: membrane,
        triangle_probe,
        bending_fit,
        membrane_fit,
        table,
        fitted,
        results,
        series,
        wall_time: t0.elapsed().as_secs_f64(),
    })
}

/// `λ + μ_sh` fitted to the membrane probes other than the dilatation
/// (`membrane[0]`), in units `k_l`; NaN if that fit fails.
fn bulk_without_dilatation(membrane: &[Probe]) -> f64 {
    let others = &membrane[1..];
    let a: Vec<Vec<f64>> = others.iter().map(|pr| pr.row.to_vec()).collect();
    let b: Vec<f64> = others.iter().map(|pr| pr.leading).collect();
    constrained_least_squares(
        &a,
        &b,
        &[
            Inequality::new("μ_sh > 0", vec![0.0, 1.0], 0.0),
            Inequality::new("λ + μ_sh > 0", vec![1.0, 1.0], 0.0),
        ],
    )
    .map_or(f64::NAN, |f| f.coefficients[0] + f.coefficients[1])
}

/// Tolerance on a fitted modulus: the polynomial extrapolation to zero
/// amplitude leaves errors of the order of the first omitted term (`~x⁸`
/// relative to `x²` at `x ≤ 0.1`, i.e. ≲ 1e-7), far below any claim.
pub(crate) const FIT_TOLERANCE: f64 = 1e-6;

#[allow(clippy::too_many_arguments)]
fn results(
    p: &ModuliParams,
    bending: &[Probe],
    membrane: &[Probe],
    bending_fit: &ConstrainedFit,
    membrane_fit: &ConstrainedFit,
    fitted: &Moduli,
    mu_s_r: f64,
    mu_s1: f64,
) -> Vec<CheckResult> {
    use ToleranceKind::{Absolute, Relative};
    let (kt, kl) = (p.k_theta, p.k_l);
    let si = ModuliSet::Si.moduli(kl, kt);
    let exact = expected_moduli(p.bending, kl, kt);
    let [mu_limit, mubar_limit] = p.bending.entry().continuum_limit;
    let mut out = vec![
        CheckResult::si_value(
            "moduli.splay-si",
            "Splay modulus μ, SI value",
            "SI eq. moduli01 (and main eq. splaymoduli): μ = 3√3kθ/2",
            si.splay,
            fitted.splay,
            FIT_TOLERANCE,
            Relative,
        )
        .with_note(
            "The SI's Riemann sum (eq. EBcurv03 → EBcurv04) gives each lattice point the area of one \
             triangle, √3r0²/4; a triangular lattice has two triangles per point, √3r0²/2.",
        ),
        CheckResult::compare(
            "moduli.splay",
            "Splay modulus μ, true area per point",
            "eq. moduli01 redone with √3r0²/2 per point (DESIGN §6.1): μ = 3√3kθ/4",
            exact.splay,
            fitted.splay,
            FIT_TOLERANCE,
            Relative,
        ),
        CheckResult::si_value(
            "moduli.saddle-splay-si",
            "Saddle-splay modulus μ̄, SI value",
            "SI eq. moduli01: μ̄ = −√3kθ",
            si.saddle_splay,
            fitted.saddle_splay,
            FIT_TOLERANCE,
            Relative,
        )
        .with_note("Same area factor as μ."),
        CheckResult::si_value(
            "moduli.saddle-splay-main-text",
            "Saddle-splay modulus μ̄, main-text value",
            "main eq. splaymoduli: μ̄ = −2μ/3 = √3kθ (printed with a + sign)",
            SQRT3 * kt,
            fitted.saddle_splay,
            FIT_TOLERANCE,
            Relative,
        )
        .with_note("The main text drops the minus sign and has the SI's factor 2."),
        CheckResult::compare(
            "moduli.saddle-splay",
            "Saddle-splay modulus μ̄, true area per point",
            "eq. moduli01 redone with √3r0²/2 per point: μ̄ = −√3kθ/2",
            exact.saddle_splay,
            fitted.saddle_splay,
            FIT_TOLERANCE,
            Relative,
        ),
        CheckResult::compare(
            "moduli.saddle-splay-ratio",
            "Ratio μ̄/μ",
            "main eq. splaymoduli: μ̄ = −2μ/3 (unaffected by the area factor)",
            mubar_limit / mu_limit,
            fitted.saddle_splay / fitted.splay,
            FIT_TOLERANCE,
            Relative,
        ),
        CheckResult::compare(
            "moduli.bending-poisson",
            "Bending Poisson ratio ν = 1 + μ̄/μ",
            "SI after eq. flex: consistency with D(2H² − (1−ν)K) needs ν = 1/3",
            1.0 + mubar_limit / mu_limit,
            fitted.bending_poisson_ratio(),
            FIT_TOLERANCE,
            Relative,
        ),
        CheckResult::compare(
            "moduli.bending-fit-residual",
            "Relative residual of the (μ, μ̄) fit",
            "2μH² + μ̄K describes every probe (cylinders at all φ, sphere, saddles at all φ)",
            0.0,
            bending_fit.relative_residual,
            FIT_TOLERANCE,
            Absolute,
        )
        .with_note(format!(
            "{} probes; constrained = unconstrained: μ {:.3e}, μ̄ {:.3e}; active constraints: {:?}",
            bending.len(),
            bending_fit.coefficients[0] - bending_fit.unconstrained[0],
            bending_fit.coefficients[1] - bending_fit.unconstrained[1],
            bending_fit.active
        )),
    ];
    let leading = |kind: &str, probes: &[Probe]| -> Vec<f64> {
        probes
            .iter()
            .filter(|p| p.kind == kind)
            .map(|p| p.leading)
            .collect()
    };
    out.push(
        isotropy(
            "moduli.cylinder-isotropy",
            "Spread of the cylinder coefficient over φ",
            "SI after eq. EL: the bending energy does not depend on the lattice orientation",
            &leading("cylinder", bending),
            FIT_TOLERANCE,
        )
        .with_note("(max − min)/mean of the leading coefficient c₂(φ) over the lattice angles."),
    );
    out.push(isotropy(
        "moduli.saddle-isotropy",
        "Spread of the saddle coefficient over φ",
        "isotropy of the K term",
        &leading("saddle", bending),
        FIT_TOLERANCE,
    ));
    let sphere = bending.iter().find(|p| p.kind == "sphere").expect("sphere");
    out.push(CheckResult::compare(
        "moduli.sphere-density",
        "Sphere: density · R²/kθ",
        "2μH² + μ̄K with the true-area moduli at H = 1/R, K = 1/R²: √3",
        2.0 * mu_limit + mubar_limit,
        sphere.leading,
        FIT_TOLERANCE,
        Relative,
    ));

    // membrane
    out.extend([
        CheckResult::compare(
            "moduli.area",
            "Area modulus μ_s, area law ε = (J−1)/2",
            "SI eq. k_l_mu_s: μ_s = √3k_l/2 (periodic lattice)",
            si.area,
            fitted.area,
            FIT_TOLERANCE,
            Relative,
        ),
        CheckResult::compare(
            "moduli.area-si-strain",
            "Area modulus μ_s, SI strain ε = (r−r0)/r0",
            "SI eqs. ESred_02, k_l_mu_s: μ_s = √3k_l/2",
            si.area,
            mu_s_r,
            FIT_TOLERANCE,
            Relative,
        ),
        CheckResult::compare(
            "moduli.area-isolated-triangle",
            "Area modulus μ_s1 of an isolated triangle",
            "SI eq. k_l_mu_s_1: μ_s1 = √3k_l",
            SQRT3 * kl,
            mu_s1,
            FIT_TOLERANCE,
            Relative,
        ),
        CheckResult::compare(
            "moduli.lame-lambda",
            "Lamé constant λ",
            "Seung & Nelson 1988: λ = √3k_l/4",
            si.lame_lambda,
            fitted.lame_lambda,
            FIT_TOLERANCE,
            Relative,
        ),
        CheckResult::compare(
            "moduli.shear",
            "Shear modulus μ_sh",
            "Seung & Nelson 1988: μ_sh = √3k_l/4",
            si.shear,
            fitted.shear,
            FIT_TOLERANCE,
            Relative,
        ),
        CheckResult::compare(
            "moduli.bulk",
            "Bulk modulus λ + μ_sh from shear and uniaxial probes vs dilatation measured directly",
            "linear isotropic elasticity: the dilatation density 2(λ + μ_sh)e² follows from the shear and uniaxial responses (SI eq. k_l_mu_s with Seung & Nelson: μ_s = λ + μ_sh)",
            0.5 * membrane[0].leading * kl,
            bulk_without_dilatation(membrane) * kl,
            FIT_TOLERANCE,
            Relative,
        )
        .with_note(
            "expected: the dilatation probe's own c₂/2; measured: λ + μ_sh fitted to the other membrane probes only \
             (the full fit contains the dilatation row, so comparing it with μ_s would be an identity)",
        ),
        CheckResult::compare(
            "moduli.membrane-poisson",
            "Membrane Poisson ratio λ/(λ + 2μ_sh)",
            "central-force triangular lattice: 1/3",
            1.0 / 3.0,
            fitted.membrane_poisson_ratio(),
            FIT_TOLERANCE,
            Relative,
        ),
        CheckResult::compare(
            "moduli.membrane-fit-residual",
            "Relative residual of the (λ, μ_sh) fit",
            "linear isotropic elasticity describes dilatation, shear and uniaxial stretch at every φ",
            0.0,
            membrane_fit.relative_residual,
            FIT_TOLERANCE,
            Absolute,
        )
        .with_note(format!(
            "{} probes; active constraints: {:?}",
            membrane.len(),
            membrane_fit.active
        )),
        isotropy(
            "moduli.shear-isotropy",
            "Spread of the shear coefficient over φ",
            "in-plane isotropy of the triangular lattice (SI objective II)",
            &leading("shear", membrane),
            FIT_TOLERANCE,
        ),
        isotropy(
            "moduli.uniaxial-isotropy",
            "Spread of the uniaxial coefficient over φ",
            "in-plane isotropy of the triangular lattice",
            &leading("uniaxial", membrane),
            FIT_TOLERANCE,
        ),
    ]);
    if p.bending != LatticeBending::Angular {
        // the SI's printed bending moduli, the ratio −2/3 and ν = 1/3 it
        // quotes are claims about the angular springs: another interaction
        // is compared with its own derived limit (the expected values
        // above), not with them
        out.retain(|r| {
            !matches!(
                r.id.as_str(),
                "moduli.splay-si" | "moduli.saddle-splay-si" | "moduli.saddle-splay-main-text"
            )
        });
        let name = p.bending.name();
        for r in out.iter_mut().filter(|r| {
            matches!(
                r.id.as_str(),
                "moduli.splay"
                    | "moduli.saddle-splay"
                    | "moduli.saddle-splay-ratio"
                    | "moduli.bending-poisson"
                    | "moduli.sphere-density"
            )
        }) {
            r.claim = format!(
                "the {name} interaction's continuum limit derived in its file: μ = {mu_limit:.6}kθ, μ̄ = {mubar_limit:.6}kθ"
            );
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cylinder_probe_reproduces_the_true_area_closed_form() {
        // density = (3√3/2) kθ H² (H = 1/2r) on a periodic patch, to
        // O((r0/r)²): measured relative deviation ≤ 0.06 (r0/r)² at every φ
        let mesh = periodic_patch(4, 0.5).unwrap();
        let r0 = mesh.spacing;
        let mut worst: f64 = 0.0;
        for i in 0..12 {
            let phi = i as f64 * PI / 36.0;
            for &x in &[0.01, 0.03, 0.1] {
                let r = r0 / x;
                let e = bending_sum(
                    &mesh,
                    LatticeBending::Angular,
                    &LocalMap::Cylinder {
                        radius: r,
                        angle: phi,
                    },
                ) / mesh.reference_area();
                let h = 0.5 / r;
                let want = 1.5 * SQRT3 * h * h;
                let rel = (e / want - 1.0).abs();
                worst = worst.max(rel / (x * x));
                assert!(rel <= 0.06 * x * x, "φ = {phi}, r0/r = {x}: {rel:e}");
            }
        }
        // and the deviation really is second order (not smaller)
        assert!(worst > 0.01, "{worst}");
    }

    #[test]
    fn measured_moduli_are_the_true_area_values() {
        let r = run(true);
        let exact = ModuliSet::LatticeExact.moduli(1.0, 1.0);
        let f = &r.fitted;
        assert!((f.splay / exact.splay - 1.0).abs() < 1e-7, "{f:?}");
        assert!(
            (f.saddle_splay / exact.saddle_splay - 1.0).abs() < 1e-7,
            "{f:?}"
        );
        assert!((f.area / (SQRT3 / 2.0) - 1.0).abs() < 1e-9, "{f:?}");
        assert!((f.lame_lambda / (SQRT3 / 4.0) - 1.0).abs() < 1e-7, "{f:?}");
        assert!((f.shear / (SQRT3 / 4.0) - 1.0).abs() < 1e-7, "{f:?}");
        // the SI's bending moduli are twice the measurement
        let si = ModuliSet::Si.moduli(1.0, 1.0);
        assert!((si.splay / f.splay - 2.0).abs() < 1e-6);
        assert!((si.saddle_splay / f.saddle_splay - 2.0).abs() < 1e-6);
        // every non-erratum result holds; the errata are the SI's bending values
        for c in &r.results {
            assert!(!c.is_failure(), "{c:?}");
        }
        let errata: Vec<&str> = r
            .results
            .iter()
            .filter(|c| c.is_erratum)
            .map(|c| c.id.as_str())
            .collect();
        assert_eq!(
            errata,
            [
                "moduli.splay-si",
                "moduli.saddle-splay-si",
                "moduli.saddle-splay-main-text"
            ]
        );
    }

    #[test]
    fn probe_coefficients_are_the_closed_forms() {
        let r = run(true);
        for pr in r.bending_probes.iter().chain(&r.membrane_probes) {
            assert!(
                (pr.leading / pr.predicted - 1.0).abs() < 1e-7,
                "{} φ = {}: {} vs {}",
                pr.kind,
                pr.angle,
                pr.leading,
                pr.predicted
            );
        }
        // dilatation is exactly quadratic in ε = (r − r0)/r0: √3 e², up to
        // the round-off of r − r0 (relative ~ ε_mach/|e|)
        let d = &r.membrane_probes[0];
        for (e, v) in d.amplitude.iter().zip(&d.density) {
            let rel = (v / (SQRT3 * e * e) - 1.0).abs();
            assert!(rel < 1e-15 / e.abs(), "{e}: {v}");
        }
        // isolated triangle: 2√3 e² (SI Fig. numValBulk01(a), Ψ₁ = 2√3ε²)
        let t = &r.triangle_probe;
        for (e, v) in t.amplitude.iter().zip(&t.density) {
            let rel = (v / (2.0 * SQRT3 * e * e) - 1.0).abs();
            assert!(rel < 1e-15 / e.abs(), "{e}: {v}");
        }
    }

    #[test]
    fn too_few_angles_leave_the_isotropy_checks_inconclusive() {
        // one angle made every spread 0 and the four isotropy checks pass
        // with nothing compared
        let ids = [
            "moduli.cylinder-isotropy",
            "moduli.saddle-isotropy",
            "moduli.shear-isotropy",
            "moduli.uniaxial-isotropy",
        ];
        for angles in [1, crate::checks::MIN_ANGLES - 1] {
            let r = run_with(&ModuliParams {
                angles,
                ..ModuliParams::quick()
            });
            for id in ids {
                let c = r.results.iter().find(|c| c.id == id).unwrap();
                assert_eq!(
                    c.verdict,
                    crate::checks::Verdict::Inconclusive,
                    "{angles}: {c:?}"
                );
            }
        }
        let r = run_with(&ModuliParams {
            angles: crate::checks::MIN_ANGLES,
            ..ModuliParams::quick()
        });
        for id in ids {
            assert!(r.results.iter().find(|c| c.id == id).unwrap().pass, "{id}");
        }
    }

    #[test]
    fn the_fewest_strains_scene_validation_allows_still_fit() {
        // MIN_STRAINS magnitudes give 2·MIN_STRAINS ≥ 5 samples for the
        // 5-unknown membrane fit (one fewer panicked in the fit's QR)
        let p = ModuliParams {
            strains: MIN_STRAINS,
            ..ModuliParams::quick()
        };
        let r = run_with(&p);
        assert!(2 * MIN_STRAINS >= MEMBRANE_POWERS.len());
        assert!(r.membrane_fit.coefficients.iter().all(|c| c.is_finite()));
        assert!((r.fitted.shear / (SQRT3 / 4.0) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn moduli_scale_with_the_lattice_constants() {
        let p = ModuliParams {
            k_l: 3.0,
            k_theta: 0.02,
            spacing: 0.25,
            ..ModuliParams::quick()
        };
        let r = run_with(&p);
        let want = ModuliSet::LatticeExact.moduli(3.0, 0.02);
        assert!((r.fitted.splay / want.splay - 1.0).abs() < 1e-7);
        assert!((r.fitted.saddle_splay / want.saddle_splay - 1.0).abs() < 1e-7);
        assert!((r.fitted.shear / want.shear - 1.0).abs() < 1e-7);
        assert!((r.fitted.area / want.area - 1.0).abs() < 1e-9);
    }
}

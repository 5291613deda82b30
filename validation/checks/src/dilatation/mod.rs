//! Dilatation convergence (SI sec. "Numerical validation of the stretching
//! energy", eq. `eq:lammps_mu_s_nd`, Fig. `fig:numValBulk01`).
//!
//! `μ̃_s(n, ε) = E_s / (2ε² A k_l)` (`A = N_UC A0`, the reference area) of
//! finite lattices under pure dilatation `x → (1+e)x`, springs only, with
//! both strain measures `ε = (r − r0)/r0 = e` (the SI's) and
//! `ε = (J − 1)/2 = e + e²/2` (the area law's).
//!
//! Closed forms (uniform dilatation stretches every spring by `e r0`, so
//! `E_s = (k_l/2) N_s e² r0²` with `N_s` springs):
//!
//! * triangle patch of side `n`: `N_s = 3n(n+1)/2`, `A = n²√3r0²/4`, so
//!   `μ̃_s = (√3/2)(1 + 1/n)` — `n = 1` is the isolated triangle, `√3`
//!   (SI eq. `k_l_mu_s_1`);
//! * rhombus `n × n`: `N_s = 3n² + 2n`, `A = n²√3r0²/2`, so
//!   `μ̃_s = (√3/2)(1 + 2/(3n))`;
//! * both tend to the periodic `√3/2` (SI eq. `k_l_mu_s`) like `1/n`: the
//!   boundary springs are not shared, so there are more than 3/2 springs per
//!   triangle;
//! * with `ε = (J − 1)/2` every value is divided by `(1 + e/2)²`.
//!
//! Sizes: `n ∈ {1, 2, 3, 4, 6, 8, 11, 14, 20, 28, 40, 56, 80, 112}` (about
//! `√2` apart, ending at the SI's 112; capped at the scene's largest side);
//! strains `±0.1, ±0.05, ±0.01, ±0.001` (scaled with `max_strain`).
//!
//! Relaxed variant: boundary vertices prescribed at the dilated positions,
//! interior vertices minimised (Newton on a [`FixedDofs`] objective) from a
//! seeded in-plane perturbation. The relaxation is in plane (`z` fixed for
//! every vertex) as in the SI's 2D computation: with `z` free a compressed
//! flat lattice is a saddle of the spring energy (out-of-plane buckling
//! relieves compression). The uniform state must come back.
//!
//! Also SI eq. `ESred_03`, which writes `E_s = (k_l N_UC r0²/12)(A/A0 − 1)²`
//! from eq. `eq:linElast_approx`, `tr(εI) = 3ε`. In two dimensions
//! `tr I = 2`, so `ε = (J − 1)/2` and the coefficient is `3/16`, not `1/12`
//! (a factor 9/4); measured on a periodic patch.

mod section;
pub use section::{dilatation_findings, dilatation_section};
mod relax;
#[cfg(test)]
mod tests;
mod verdicts;

use crate::error::CheckError;
use std::time::Instant;

use latcon::mesh::{periodic_patch, rhombus, triangle_patch, LatticeMesh};
use latcon::SQRT3;
use latcon_lattice::{LatticeModel, LatticeTerms};
use serde::Serialize;

use self::relax::relax;
use self::verdicts::results;
use super::fit::{leading_coefficients, least_squares};
use super::probe::{spring_sum, LocalMap};
mod params;
use super::{CheckResult, Series, ToleranceKind};
use crate::params::{pick, side};
use crate::registry::{Check, Requirements};
use latcon::minimise::Method;
use latcon_report::Section;
use latcon_scene::mutant::Mutant;
use latcon_scene::MeshKind;
use latcon_scene::Scene;
pub use params::{DilatationKeys, DilatationQuickKeys};

/// The SI-like size ladder.
pub const SIZES: [usize; 14] = [1, 2, 3, 4, 6, 8, 11, 14, 20, 28, 40, 56, 80, 112];

/// Parameters of the dilatation check.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DilatationParams {
    /// Largest side `n` (default 112).
    pub max_side: usize,
    /// Largest strain magnitude (default 0.1; the others are 0.5, 0.1 and
    /// 0.01 of it).
    pub max_strain: f64,
    /// Largest side of the relaxed variant (default 112).
    pub relaxed_max_side: usize,
    /// Newton's gradient tolerance in the relaxed variant (units `k_l r0`;
    /// default 1e-11).
    pub gradient_tolerance: f64,
    /// `r0` (default 1).
    pub spacing: f64,
    /// `k_l` (default 1).
    pub k_l: f64,
    /// Which patch shape the scene names first (both are run).
    pub primary: String,
    /// The deliberately wrong model the check measures ([`crate::mutant`];
    /// `None`: the true model). Not a scene key.
    #[serde(skip)]
    pub mutant: Option<latcon_scene::mutant::Mutant>,
}

impl Default for DilatationParams {
    fn default() -> Self {
        Self {
            max_side: 112,
            max_strain: 0.1,
            relaxed_max_side: 112,
            gradient_tolerance: 1e-11,
            spacing: 1.0,
            k_l: 1.0,
            primary: "triangle".into(),
            mutant: None,
        }
    }
}

impl DilatationParams {
    /// Reduced sizes for the quick report: uniform dilatation (an energy
    /// evaluation, milliseconds even at n = 112) keeps every size; only the
    /// relaxed variant (a minimisation per size) is cut.
    pub fn quick() -> Self {
        Self {
            max_side: 112,
            relaxed_max_side: 14,
            ..Self::default()
        }
    }

    /// From a check scene: `mesh.side` is the largest `n`, `mesh.spacing`,
    /// `model.spring_stiffness`, `minimiser.gradient_tolerance`, `[check]`.
    pub fn from_keys(scene: &Scene, keys: &DilatationKeys, quick: bool) -> Self {
        let base = if quick {
            Self::quick()
        } else {
            Self::default()
        };
        let q = &keys.quick;
        Self {
            max_side: side(scene, quick, q.side, base.max_side),
            max_strain: keys.max_strain.unwrap_or(base.max_strain),
            relaxed_max_side: pick(
                quick,
                q.relaxed_max_side,
                keys.relaxed_max_side,
                base.relaxed_max_side,
            ),
            gradient_tolerance: scene.minimiser.gradient_tolerance,
            spacing: scene.mesh.spacing,
            k_l: scene.model.spring_stiffness,
            primary: if scene.mesh.kind == MeshKind::Rhombus {
                "rhombus".into()
            } else {
                "triangle".into()
            },
            mutant: None,
        }
    }

    fn strains(&self) -> Vec<f64> {
        [1.0, 0.5, 0.1, 0.01]
            .iter()
            .flat_map(|f| [-f * self.max_strain, f * self.max_strain])
            .collect()
    }

    fn sizes(&self, max: usize) -> Vec<usize> {
        SIZES.iter().copied().filter(|&n| n <= max).collect()
    }
}

/// `μ̃_s` of one lattice at one strain.
#[derive(Debug, Clone, Serialize)]
pub struct UniformCase {
    /// `triangle` or `rhombus`.
    pub shape: String,
    pub side: usize,
    /// `e = (r − r0)/r0`.
    pub strain: f64,
    pub springs: usize,
    pub reference_area: f64,
    /// `E_s / (k_l A)` (SI eq. `eq:lammps_Psi_nd`).
    pub psi_s: f64,
    /// `μ̃_s` with `ε = (r − r0)/r0`.
    pub mu_tilde: f64,
    /// `μ̃_s` with `ε = (J − 1)/2`.
    pub mu_tilde_area_strain: f64,
    /// Closed forms of the two.
    pub closed_form: f64,
    pub closed_form_area_strain: f64,
}

/// One relaxed run.
#[derive(Debug, Clone, Serialize)]
pub struct RelaxedCase {
    pub shape: String,
    /// `z` held at 0 (in-plane relaxation) or free.
    pub in_plane: bool,
    pub side: usize,
    pub strain: f64,
    pub interior_vertices: usize,
    /// Largest interior displacement from the uniform state, units `r0`.
    pub max_displacement: f64,
    /// Same, at the start (the perturbation).
    pub start_displacement: f64,
    /// `E_relaxed / E_uniform − 1`.
    pub energy_excess: f64,
    pub stop: String,
    pub iterations: usize,
    pub gradient_norm: f64,
    pub wall_time: f64,
}

/// Everything the dilatation check measured.
#[derive(Debug, Clone, Serialize)]
pub struct DilatationResults {
    pub params: DilatationParams,
    pub uniform: Vec<UniformCase>,
    pub relaxed: Vec<RelaxedCase>,
    /// Triangle `n = 8` at `±max_strain` with `z` free (3D relaxation).
    pub out_of_plane: Vec<RelaxedCase>,
    /// Fitted `a + b/n` over `n ≥ 14` for each shape (`[a, b]`).
    pub large_n_fit: Vec<(String, [f64; 2])>,
    /// `E_s / (k_l N_UC r0²)` per `(J − 1)²` on a periodic patch, leading
    /// coefficient.
    pub esred03_coefficient: f64,
    pub results: Vec<CheckResult>,
    pub series: Vec<Series>,
    pub wall_time: f64,
}

/// Runs the dilatation check with the default or reduced sizes.
pub fn run(quick: bool) -> DilatationResults {
    run_with(&if quick {
        DilatationParams::quick()
    } else {
        DilatationParams::default()
    })
}

fn patch(p: &DilatationParams, shape: &str, n: usize) -> LatticeMesh {
    let r0 = p.spacing;
    let mesh = match shape {
        "triangle" => triangle_patch(n, r0),
        _ => rhombus(n, r0),
    }
    .expect("valid patch");
    latcon_scene::mutant::perturbed(p.mutant, mesh)
}

/// `μ̃_s` closed form with `ε = (r − r0)/r0`.
pub fn closed_form(shape: &str, n: usize) -> f64 {
    let n = n as f64;
    match shape {
        "triangle" => 0.5 * SQRT3 * (1.0 + 1.0 / n),
        _ => 0.5 * SQRT3 * (1.0 + 2.0 / (3.0 * n)),
    }
}

fn dilated(mesh: &LatticeMesh, e: f64) -> Vec<f64> {
    mesh.reference
        .iter()
        .flat_map(|p| [(1.0 + e) * p[0], (1.0 + e) * p[1], 0.0])
        .collect()
}

/// Runs the dilatation check with explicit parameters.
pub fn run_with(p: &DilatationParams) -> DilatationResults {
    let t0 = Instant::now();
    let r0 = p.spacing;
    let model = LatticeModel::new(p.k_l, 0.0);
    let shapes = ["triangle", "rhombus"];
    let strains = p.strains();
    let mut uniform = Vec::new();
    for shape in shapes {
        for n in p.sizes(p.max_side) {
            let mesh = patch(p, shape, n);
            let energy = model.energy(&mesh, LatticeTerms::SpringsOnly);
            let area = mesh.reference_area();
            for &e in &strains {
                let es = energy.value(&dilated(&mesh, e));
                let eps_j = e + 0.5 * e * e;
                let cf = closed_form(shape, n);
                uniform.push(UniformCase {
                    shape: shape.into(),
                    side: n,
                    strain: e,
                    springs: mesh.mesh.n_edges(),
                    reference_area: area,
                    psi_s: es / (p.k_l * area),
                    mu_tilde: es / (2.0 * e * e * area * p.k_l),
                    mu_tilde_area_strain: es / (2.0 * eps_j * eps_j * area * p.k_l),
                    closed_form: cf,
                    closed_form_area_strain: cf / (1.0 + 0.5 * e).powi(2),
                });
            }
        }
    }

    let mut relaxed = Vec::new();
    let relaxed_strains = [p.max_strain, -p.max_strain, 0.1 * p.max_strain];
    for shape in shapes {
        for n in p.sizes(p.relaxed_max_side) {
            let mesh = patch(p, shape, n);
            let interior: Vec<usize> = (0..mesh.n_vertices())
                .filter(|&v| !mesh.mesh.is_boundary_vertex(v))
                .collect();
            if interior.is_empty() {
                continue;
            }
            for &e in &relaxed_strains {
                relaxed.push(relax(p, &model, &mesh, shape, n, e, &interior, true));
            }
        }
    }

    // out of plane: the same problem with z free, n = 8 triangle
    let mesh = patch(p, "triangle", 8);
    let interior: Vec<usize> = (0..mesh.n_vertices())
        .filter(|&v| !mesh.mesh.is_boundary_vertex(v))
        .collect();
    let out_of_plane: Vec<RelaxedCase> = [p.max_strain, -p.max_strain]
        .iter()
        .map(|&e| relax(p, &model, &mesh, "triangle", 8, e, &interior, false))
        .collect();

    // large-n limit a + b/n over n ≥ 14
    let mut large_n_fit = Vec::new();
    for shape in shapes {
        let pts: Vec<&UniformCase> = uniform
            .iter()
            .filter(|c| c.shape == shape && c.side >= 14 && c.strain == p.max_strain)
            .collect();
        if pts.len() >= 2 {
            let a: Vec<Vec<f64>> = pts.iter().map(|c| vec![1.0, 1.0 / c.side as f64]).collect();
            let b: Vec<f64> = pts.iter().map(|c| c.mu_tilde).collect();
            let f = least_squares(&a, &b);
            large_n_fit.push((shape.to_string(), [f[0], f[1]]));
        }
    }

    // SI eq. ESred_03 on a periodic patch
    let per = latcon_scene::mutant::perturbed(
        p.mutant,
        periodic_patch(4, r0).expect("valid periodic patch"),
    );
    let n_uc = per.mesh.n_faces() as f64;
    let small: Vec<f64> = [1e-3, 2e-3, 5e-3, 1e-2]
        .iter()
        .flat_map(|e| [-e, *e])
        .collect();
    let jm1: Vec<f64> = small.iter().map(|e| (1.0 + e) * (1.0 + e) - 1.0).collect();
    let es: Vec<f64> = small
        .iter()
        .map(|&e| {
            let f = [[1.0 + e, 0.0], [0.0, 1.0 + e]];
            spring_sum(&per, &LocalMap::Affine { f }) / (n_uc * r0 * r0)
        })
        .collect();
    let esred03_coefficient = leading_coefficients(&jm1, &es, &[2, 3, 4]).coefficient(2);

    let mut results = results(p, &uniform, &relaxed, &large_n_fit, esred03_coefficient);
    for c in &out_of_plane {
        let note = format!(
            "triangle n = 8 from a 0.01 r0 perturbation (z included): stop {}, max displacement \
             from the uniform state {:.3e} r0, E_relaxed/E_uniform − 1 = {:.3e}, |∇E| = {:.1e}",
            c.stop, c.max_displacement, c.energy_excess, c.gradient_norm
        );
        results.push(if c.strain > 0.0 {
            CheckResult::compare(
                "dilatation.out-of-plane-stretched",
                format!("z free, stretched (e = {}): max displacement from the flat uniform state", c.strain),
                "a stretched spring lattice with a prescribed boundary is stable when flat and uniform",
                0.0,
                c.max_displacement,
                1e-8,
                ToleranceKind::Absolute,
            )
            .with_note(note)
        } else {
            CheckResult::informational(
                "dilatation.out-of-plane-compressed",
                format!("z free, compressed (e = {}): E_relaxed/E_uniform − 1", c.strain),
                "the SI's dilatation test is planar; in 3D a compressed spring lattice with a \
                 prescribed boundary buckles out of plane (the flat state is a saddle)",
                0.0,
                c.energy_excess,
            )
            .with_note(note)
        });
    }

    let mut series = Vec::new();
    for shape in shapes {
        for &e in &strains {
            let pts: Vec<&UniformCase> = uniform
                .iter()
                .filter(|c| c.shape == shape && c.strain == e)
                .collect();
            series.push(Series::new(
                format!("dilatation.mu-tilde-{shape}-{e}"),
                format!("{shape}, ε = {e}"),
                "n",
                "μ̃_s (ε = (r−r0)/r0)",
                pts.iter().map(|c| c.side as f64).collect(),
                pts.iter().map(|c| c.mu_tilde).collect(),
            ));
        }
        for n in p.sizes(p.max_side) {
            if ![1, 14, p.max_side].contains(&n) && n != *p.sizes(p.max_side).last().unwrap() {
                continue;
            }
            let mut pts: Vec<&UniformCase> = uniform
                .iter()
                .filter(|c| c.shape == shape && c.side == n)
                .collect();
            pts.sort_by(|a, b| a.strain.total_cmp(&b.strain));
            series.push(Series::new(
                format!("dilatation.psi-{shape}-{n}"),
                format!("{shape}, n = {n}"),
                "ε",
                "Ψ_s",
                pts.iter().map(|c| c.strain).collect(),
                pts.iter().map(|c| c.psi_s).collect(),
            ));
            series.push(Series::new(
                format!("dilatation.mu-tilde-area-strain-{shape}-{n}"),
                format!("{shape}, n = {n}, ε = (J−1)/2"),
                "e = (r−r0)/r0",
                "μ̃_s (ε = (J−1)/2)",
                pts.iter().map(|c| c.strain).collect(),
                pts.iter().map(|c| c.mu_tilde_area_strain).collect(),
            ));
        }
    }
    DilatationResults {
        params: p.clone(),
        uniform,
        relaxed,
        out_of_plane,
        large_n_fit,
        esred03_coefficient,
        results,
        series,
        wall_time: t0.elapsed().as_secs_f64(),
    }
}

/// Dilatation convergence.
pub struct DilatationCheck;
impl Check for DilatationCheck {
    type Params = DilatationKeys;
    type Output = DilatationResults;
    const REQUIRES: Requirements = Requirements {
        mesh: &[MeshKind::Triangle, MeshKind::Rhombus],
        terms: &[LatticeTerms::SpringsOnly],
        method: Some(Method::Newton),
        what: "mesh.kind = triangle or rhombus (side = largest n), model.terms = springs-only, minimiser.method = newton (it relaxes the interior)",
    };
    fn run(
        scene: &Scene,
        keys: &DilatationKeys,
        quick: bool,
        mutant: Option<Mutant>,
    ) -> Result<Self::Output, CheckError> {
        Ok(run_with(&DilatationParams {
            mutant,
            ..DilatationParams::from_keys(scene, keys, quick)
        }))
    }
    fn results(o: &Self::Output) -> &[CheckResult] {
        &o.results
    }
    fn section(o: &Self::Output) -> Section {
        dilatation_section(o)
    }
    fn findings(o: &Self::Output) -> Vec<String> {
        dilatation_findings(o)
    }
}

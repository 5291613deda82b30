//! Helix test (SI eqs. `helix`–`EL`): the lattice bending energy of a
//! sheet wrapped helically on a cylinder of radius `r`, lattice rotated by
//! `φ`.
//!
//! The SI sums `½kθ r0² Σ κ²` over the `N` points with `κ^(j) =
//! cos²(φ + jπ/3)/r` (eq. `nrg`) and, with `Σ cos⁴ = 9/8`, gets
//! `E_B = (9/16) kθ N r0²/r²`, which it writes as `3√3kθA/(4r²)` (eq. `EL`).
//! That identification holds with `A = N √3r0²/4` (one triangle per point);
//! the area of the sheet is `A = N √3r0²/2`, so in terms of the true area
//! `E_B = 3√3kθA/(8r²)` and, with `H² = 1/4r²`, `μ = 3√3kθ/4`.
//!
//! Measured here, without minimising (prescribed embeddings, angular springs
//! only):
//!
//! * on a periodic patch (no edges; stencil-local evaluation, see
//!   [`super::probe`]): the leading coefficient of `E_B` in `(r0/r)²`,
//!   against `EL` with both area conventions;
//! * isotropy: the spread `(max − min)/mean` of the energy over
//!   `φ ∈ [0, π/3)`, at leading order and at each finite `r0/r`, with the
//!   observed order of the finite-`r` spread;
//! * convergence in `r0/r`: relative error of the energy against the
//!   leading-order law, and its observed order (log–log fit);
//! * free edges: annuli (periodic along the length, free long edges) and
//!   plain strips (`latcon::mesh::strip`, globally embedded and assembled by
//!   the lattice model) of `m = 2, 4, …` rows: energy per area against the
//!   periodic value, and how the deviation scales with `1/m`.
//!
//! Free-edge closed form: on a homogeneous embedding every triplet of a
//! direction `d` has the same energy `u_d`, so `E = Σ_d n_d u_d` with the
//! mesh's triplet counts `n_d`. An annulus of `m` row gaps and `N_l` points a
//! row has `n_0 = (m+1)N_l` triplets along the edges' direction and
//! `n_60 = n_120 = (m−1)N_l` (the edge rows have no oblique triplets) on the
//! area `m N_l √3r0²/2`, so `E/A ÷ (E/A)_periodic = 1 + (u_0 − u_60 −
//! u_120)/(m Σu)`; to leading order `u_d ∝ cos⁴ψ_d` and the deviation is
//! `(16cos⁴φ/9 − 1)/m` (`+7/(9m)` at `φ = 0`, edges along the wrap; `−1/m`
//! at `φ = π/2`, edges along the axis; `−1/(3m)` averaged over `φ`).

use std::f64::consts::PI;
use std::time::Instant;

use latcon::embed::{embed, flatten, Cylinder};
use latcon::mesh::{annulus, periodic_patch, strip, LatticeMesh, LineDirection};
use latcon::SQRT3;
use latcon_lattice::{LatticeModel, LatticeTerms};
use serde::Serialize;

use super::fit::{leading_coefficients, least_squares};
use super::keys::CheckKeys;
use super::probe::{bending_sum, triplet_energy, LocalMap};
use super::{geometric, isotropy, log_log_slope, CheckResult, Series, ToleranceKind, MIN_ANGLES};
use crate::scene::Scene;
use latcon_lattice::LatticeBending;

/// Parameters of the helix check.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HelixParams {
    /// Periodic patch side (default 6).
    pub side: usize,
    /// `r0` (default 1).
    pub spacing: f64,
    /// `kθ` (default 1).
    pub k_theta: f64,
    /// Lattice angles over `[0, π/3)` (default 24).
    pub angles: usize,
    /// Radii (default 6), geometric in `r0/r` over the curvature range
    /// (default 0.01 ..= 0.1).
    pub radii: usize,
    pub min_curvature: f64,
    pub max_curvature: f64,
    /// Widest strip (rows `m = 2, 4, …, max_rows`, a power of two ≥ 8;
    /// default 16).
    pub max_rows: usize,
    /// Points per row of the strips (default 512).
    pub per_row: usize,
    /// The lattice's bending interaction (default: the angular springs; the
    /// SI's rows and the free edges' per-triplet closed form are theirs).
    pub bending: LatticeBending,
}

impl Default for HelixParams {
    fn default() -> Self {
        Self {
            side: 6,
            spacing: 1.0,
            k_theta: 1.0,
            angles: 24,
            radii: 6,
            min_curvature: 0.01,
            max_curvature: 0.1,
            max_rows: 16,
            per_row: 512,
            bending: LatticeBending::Angular,
        }
    }
}

impl HelixParams {
    /// Reduced sizes for the quick report.
    pub fn quick() -> Self {
        Self {
            side: 3,
            angles: 12,
            radii: 4,
            max_rows: 16,
            per_row: 128,
            ..Self::default()
        }
    }

    /// From a check scene (`mesh.side`, `mesh.spacing`,
    /// `model.stretchability · model.spring_stiffness` as `kθ`, `[check]`).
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
            k_theta: scene.model.stretchability * scene.model.spring_stiffness,
            angles: k.size(|c| c.angles, |q| q.angles, base.angles),
            radii: k.size(|c| c.radii, |q| q.radii, base.radii),
            min_curvature: k.value(|c| c.min_curvature, base.min_curvature),
            max_curvature: k.value(|c| c.max_curvature, base.max_curvature),
            max_rows: k.size(|c| c.max_rows, |q| q.max_rows, base.max_rows),
            per_row: k.size(|c| c.per_row, |q| q.per_row, base.per_row),
            bending: scene.model.lattice_bending,
        }
    }
}

/// One free-edge measurement.
#[derive(Debug, Clone, Serialize)]
pub struct EdgeCase {
    /// `annulus` or `strip`.
    pub mesh: String,
    pub rows: usize,
    pub per_row: usize,
    pub angle: f64,
    /// `r0/r`.
    pub curvature: f64,
    /// `E_B / A_ref` (units `kθ/r0²·…`: absolute).
    pub density: f64,
    /// `density / periodic density − 1`.
    pub deviation: f64,
    /// `Σ_d n_d u_d / A_ref / periodic density − 1` from the triplet counts.
    pub closed_form_deviation: f64,
}

/// Everything the helix check measured.
#[derive(Debug, Clone, Serialize)]
pub struct HelixResults {
    pub params: HelixParams,
    pub angles: Vec<f64>,
    /// `r0/r`.
    pub curvatures: Vec<f64>,
    /// `E_B / (N kθ)` on the periodic patch: `[angle][radius]`.
    pub energy_per_point: Vec<Vec<f64>>,
    /// Leading coefficient `c₂(φ)` of `E_B/(N kθ)` in `(r0/r)²`.
    pub leading: Vec<f64>,
    /// Spread over `φ` at each radius.
    pub spread: Vec<f64>,
    /// Observed order of the spread in `r0/r`.
    pub spread_order: f64,
    /// Relative error against `(9/16)(r0/r)²` at `φ = 0` and the worst `φ`.
    pub error_phi0: Vec<f64>,
    pub error_worst: Vec<f64>,
    pub convergence_order_phi0: f64,
    pub convergence_order_worst: f64,
    pub edges: Vec<EdgeCase>,
    /// Fitted `a` of `deviation ≈ a/m + b/m² + c` for the strips, per angle
    /// in `edge_angles`.
    pub strip_slope: Vec<f64>,
    /// Exact `m·deviation` of the annuli, per angle.
    pub annulus_slope: Vec<f64>,
    pub edge_angles: Vec<f64>,
    pub results: Vec<CheckResult>,
    pub series: Vec<Series>,
    pub wall_time: f64,
}

/// Runs the helix check with the default or reduced sizes.
pub fn run(quick: bool) -> HelixResults {
    run_with(&if quick {
        HelixParams::quick()
    } else {
        HelixParams::default()
    })
}

fn direction_index(d: LineDirection) -> usize {
    match d {
        LineDirection::D0 => 0,
        LineDirection::D60 => 1,
        LineDirection::D120 => 2,
    }
}

/// Energy `½(θ−π)²` of one triplet of each direction (a homogeneous map
/// gives every triplet of a direction the same value).
fn per_direction(mesh: &LatticeMesh, map: &LocalMap) -> [f64; 3] {
    let mut u = [f64::NAN; 3];
    for (t, d) in mesh.triplet_direction.iter().enumerate() {
        let k = direction_index(*d);
        if u[k].is_nan() {
            u[k] = triplet_energy(&mesh.rest.triplet_reference[t], map);
        }
    }
    u
}

fn counts(mesh: &LatticeMesh) -> [usize; 3] {
    let mut n = [0usize; 3];
    for d in &mesh.triplet_direction {
        n[direction_index(*d)] += 1;
    }
    n
}

/// Runs the helix check with explicit parameters.
pub fn run_with(p: &HelixParams) -> HelixResults {
    let t0 = Instant::now();
    let r0 = p.spacing;
    let kt = p.k_theta;
    let mesh = periodic_patch(p.side, r0).expect("valid periodic patch");
    let n_points = mesh.n_vertices() as f64;
    let angles: Vec<f64> = (0..p.angles)
        .map(|i| i as f64 * PI / (3.0 * p.angles as f64))
        .collect();
    let curv = geometric(p.min_curvature, p.max_curvature, p.radii);

    // E_B/(N kθ) on the periodic patch
    let energy: Vec<Vec<f64>> = angles
        .iter()
        .map(|&phi| {
            curv.iter()
                .map(|&x| {
                    bending_sum(
                        &mesh,
                        p.bending,
                        &LocalMap::Cylinder {
                            radius: r0 / x,
                            angle: phi,
                        },
                    ) / n_points
                })
                .collect()
        })
        .collect();
    let leading: Vec<f64> = energy
        .iter()
        .map(|e| leading_coefficients(&curv, e, &[2, 4, 6]).coefficient(2))
        .collect();
    let c2_mean = leading.iter().sum::<f64>() / leading.len() as f64;
    // spread over φ at each radius (0 where there are too few angles to
    // take one: the isotropy results then say so and compare nothing)
    let spread: Vec<f64> = (0..curv.len())
        .map(|j| super::spread(&energy.iter().map(|e| e[j]).collect::<Vec<_>>()).unwrap_or(0.0))
        .collect();
    let enough_angles = angles.len() >= MIN_ANGLES;
    let spread_order = if enough_angles {
        log_log_slope(&curv, &spread)
    } else {
        f64::NAN
    };
    // E_B/(N kθ) to leading order: μ/(2r²) per area, √3r0²/2 per point,
    // μ/kθ from the interaction's derived limit (9/16 for angular springs)
    let c2_law = p.bending.entry().continuum_limit[0] * SQRT3 / 4.0;
    let law = |x: f64| c2_law * x * x;
    let error_phi0: Vec<f64> = curv
        .iter()
        .enumerate()
        .map(|(j, &x)| energy[0][j] / law(x) - 1.0)
        .collect();
    let error_worst: Vec<f64> = curv
        .iter()
        .enumerate()
        .map(|(j, &x)| {
            energy
                .iter()
                .map(|e| (e[j] / law(x) - 1.0).abs())
                .fold(0.0, f64::max)
        })
        .collect();
    let convergence_order_phi0 = log_log_slope(&curv, &error_phi0);
    let convergence_order_worst = log_log_slope(&curv, &error_worst);

    // free edges at the middle curvature
    let x_edge = (p.min_curvature * p.max_curvature).sqrt();
    let r_edge = r0 / x_edge;
    // (not π/2: there the along-axis lines carry no energy and the slope is
    // −1 whatever the lines' stiffnesses; near it, e.g. 3π/8, a 1 % change
    // of one direction moves the slope by less than the tolerance)
    let edge_angles = if p.bending == LatticeBending::Angular {
        vec![0.0, PI / 4.0]
    } else {
        // the free-edge closed form counts triplets: the angular springs'
        Vec::new()
    };
    let rows: Vec<usize> = std::iter::successors(Some(2usize), |m| Some(m * 2))
        .take_while(|&m| m <= p.max_rows)
        .collect();
    let model = LatticeModel::new(1.0, kt);
    let mut edges = Vec::new();
    let mut strip_slope = Vec::new();
    let mut annulus_slope = Vec::new();
    for &phi in &edge_angles {
        let map = LocalMap::Cylinder {
            radius: r_edge,
            angle: phi,
        };
        let u = per_direction(&mesh, &map);
        let periodic = kt * bending_sum(&mesh, p.bending, &map) / mesh.reference_area();
        for &m in &rows {
            let ann = annulus(m, p.per_row, r0).expect("valid annulus");
            let n = counts(&ann);
            let density = kt * bending_sum(&ann, p.bending, &map) / ann.reference_area();
            let closed: f64 =
                (0..3).map(|k| n[k] as f64 * u[k]).sum::<f64>() * kt / ann.reference_area();
            edges.push(EdgeCase {
                mesh: "annulus".into(),
                rows: m,
                per_row: p.per_row,
                angle: phi,
                curvature: x_edge,
                density,
                deviation: density / periodic - 1.0,
                closed_form_deviation: closed / periodic - 1.0,
            });
            let st = strip(m, p.per_row, r0).expect("valid strip");
            let n = counts(&st);
            let cyl = Cylinder::new(r_edge, phi).expect("valid cylinder");
            let x = flatten(&embed(&st, &cyl));
            let e = model.energy(&st, LatticeTerms::BendingOnly).value(&x);
            let density = e / st.reference_area();
            let closed: f64 =
                (0..3).map(|k| n[k] as f64 * u[k]).sum::<f64>() * kt / st.reference_area();
            edges.push(EdgeCase {
                mesh: "strip".into(),
                rows: m,
                per_row: p.per_row,
                angle: phi,
                curvature: x_edge,
                density,
                deviation: density / periodic - 1.0,
                closed_form_deviation: closed / periodic - 1.0,
            });
        }
        // m · deviation of the annuli (exactly constant in m: see the
        // closed-form check), averaged over m
        let ann: Vec<f64> = edges
            .iter()
            .filter(|c| c.mesh == "annulus" && c.angle == phi)
            .map(|c| c.rows as f64 * c.deviation)
            .collect();
        annulus_slope.push(ann.iter().sum::<f64>() / ann.len() as f64);
        let pts: Vec<&EdgeCase> = edges
            .iter()
            .filter(|c| c.mesh == "strip" && c.angle == phi)
            .collect();
        let a: Vec<Vec<f64>> = pts
            .iter()
            .map(|c| {
                let im = 1.0 / c.rows as f64;
                vec![im, im * im, 1.0]
            })
            .collect();
        let b: Vec<f64> = pts.iter().map(|c| c.deviation).collect();
        // max_rows ≥ 8 (scene validation): at least three widths
        strip_slope.push(least_squares(&a, &b)[0]);
    }

    let mut results = Vec::new();
    let si_area_c2 = 3.0 * SQRT3 / 4.0 * (SQRT3 / 4.0); // E/(N kθ) per (r0/r)², A = N√3r0²/4
    let true_area = SQRT3 / 2.0;
    results.push(
        CheckResult::compare(
            "helix.EL-si-area",
            "E_B = 3√3kθA/(4r²) with the SI's area A = N√3r0²/4",
            "SI eq. EL (from eq. nrg)",
            si_area_c2,
            c2_mean,
            1e-6,
            ToleranceKind::Relative,
        )
        .with_note("Leading coefficient of E_B/(N kθ) in (r0/r)², averaged over φ: 9/16."),
    );
    results.push(
        CheckResult::si_value(
            "helix.EL-true-area-si",
            "E_B = 3√3kθA/(4r²) with the sheet's area A = N√3r0²/2",
            "SI eq. EL read with A the area of the strip (as in the comparison with eq. CH01)",
            3.0 * SQRT3 / 4.0 * true_area,
            c2_mean,
            1e-6,
            ToleranceKind::Relative,
        )
        .with_note("A triangular lattice has two triangles, √3r0²/2, per point."),
    );
    results.push(CheckResult::compare(
        "helix.EL-true-area",
        "E_B = 3√3kθA/(8r²) with the sheet's area",
        "eq. EL corrected for the area per point (DESIGN §6.1)",
        c2_law,
        c2_mean,
        1e-6,
        ToleranceKind::Relative,
    ));
    // μ from E_B = 2μH²A, H² = 1/(4r²): μ/kθ = 2 c₂ / (N-area per point)
    let mu_measured = 2.0 * c2_mean / true_area * kt;
    results.push(
        CheckResult::si_value(
            "helix.splay-si",
            "μ from the helix, SI value",
            "SI after eq. EL: μ = 3√3kθ/2",
            1.5 * SQRT3 * kt,
            mu_measured,
            1e-6,
            ToleranceKind::Relative,
        )
        .with_note("μ = E_B/(2H²A) with H² = 1/(4r²) and the true area."),
    );
    results.push(CheckResult::compare(
        "helix.splay",
        "μ from the helix, true area",
        "μ = 3√3kθ/4 (DESIGN §6.1)",
        p.bending.entry().continuum_limit[0] * kt,
        mu_measured,
        1e-6,
        ToleranceKind::Relative,
    ));
    let mut iso = isotropy(
        "helix.isotropy-leading",
        "Spread of the leading coefficient over φ ∈ [0, π/3)",
        "SI after eq. EL: E_B is independent of φ",
        &leading,
        1e-6,
    );
    if enough_angles {
        iso = iso.with_note(format!("{} angles", angles.len()));
    }
    results.push(iso);
    let j_max = curv.len() - 1;
    results.push(
        CheckResult::informational(
            "helix.isotropy-finite-r",
            "Spread over φ at the largest r0/r",
            "SI after eq. EL: independence of φ (a leading-order statement)",
            0.0,
            spread[j_max],
        )
        .with_note(format!(
            "r0/r = {:.3}: (max − min)/mean = {:.3e}; at r0/r = {:.3}: {:.3e}",
            curv[j_max], spread[j_max], curv[0], spread[0]
        )),
    );
    let (title, claim) = (
        "Observed order of the φ-spread in r0/r",
        "the first φ-dependent term of the turning angles is O((r0/r)³), so the spread is O((r0/r)²) (cos 6φ)",
    );
    results.push(if enough_angles {
        CheckResult::compare(
            "helix.isotropy-order",
            title,
            claim,
            2.0,
            spread_order,
            0.05,
            ToleranceKind::Absolute,
        )
        .with_note("Slope of the least-squares line through (ln r0/r, ln spread).")
    } else {
        CheckResult::informational("helix.isotropy-order", title, claim, 2.0, 0.0).with_note(
            format!(
                "{} lattice angle(s): no spread to take (an isotropy check needs at least {MIN_ANGLES})",
                angles.len()
            ),
        )
    });
    results.push(
        CheckResult::compare(
            "helix.convergence-order",
            "Observed order of the error against the leading order c₂kθN(r0/r)² (worst φ)",
            "chord corrections of the turning angles are O((r0/r)²) relative",
            2.0,
            convergence_order_worst,
            0.05,
            ToleranceKind::Absolute,
        )
        .with_note(format!(
            "φ = 0: order {convergence_order_phi0:.4}; error at r0/r = {:.3}: {:.3e} (φ = 0), {:.3e} (worst)",
            curv[j_max], error_phi0[j_max], error_worst[j_max]
        )),
    );
    // strips only: the annuli's density is the same stencil sum as their
    // closed form (an identity); the strips' is the model's assembled Energy
    let closed_worst = edges
        .iter()
        .filter(|c| c.mesh == "strip")
        .map(|c| ((1.0 + c.deviation) / (1.0 + c.closed_form_deviation) - 1.0).abs())
        .fold(0.0, f64::max);
    if !edges.is_empty() {
        results.push(
            CheckResult::compare(
                "helix.edges-closed-form",
                "Free-edge energies of strips = Σ_d n_d u_d",
                "homogeneous embedding: every triplet of a direction has the same energy",
                0.0,
                closed_worst,
                1e-12,
                ToleranceKind::Absolute,
            )
            .with_note(
                "Strips are embedded globally and assembled by the lattice model (its Energy), against the closed \
                 form from one triplet of each direction (n_d triplets of direction d, u_d the energy of one).",
            ),
        );
    }
    for (i, &phi) in edge_angles.iter().enumerate() {
        let lead = 16.0 * phi.cos().powi(4) / 9.0 - 1.0;
        results.push(
            CheckResult::compare(
                format!("helix.annulus-edge-slope-{i}"),
                format!("Annulus: m·(E/A ÷ periodic − 1) at φ = {phi:.4}"),
                "free long edges: deviation (16cos⁴φ/9 − 1)/m to leading order in r0/r",
                lead,
                annulus_slope[i],
                (x_edge * x_edge).max(1e-12),
                ToleranceKind::Absolute,
            )
            .with_note(format!(
                "measured m·deviation at r0/r = {x_edge:.4} (mean over m; exactly (u₀ − u₆₀ − u₁₂₀)/Σu); \
                 the tolerance is the (r0/r)² of the next order"
            )),
        );
    }

    if p.bending != LatticeBending::Angular {
        // the SI's eq. EL is a claim about the angular springs; another
        // interaction is compared with its own derived limit
        results.retain(|r| {
            !matches!(
                r.id.as_str(),
                "helix.EL-si-area" | "helix.EL-true-area-si" | "helix.splay-si"
            )
        });
        let [mu, _] = p.bending.entry().continuum_limit;
        for r in results
            .iter_mut()
            .filter(|r| matches!(r.id.as_str(), "helix.EL-true-area" | "helix.splay"))
        {
            r.claim = format!(
                "the {} interaction's derived continuum limit: μ = {mu:.6}kθ",
                p.bending.name()
            );
        }
    }

    let mut series = Vec::new();
    for (i, &phi) in angles.iter().enumerate() {
        if i % (angles.len() / 4).max(1) == 0 {
            series.push(Series::new(
                format!("helix.energy-{i}"),
                format!("φ = {phi:.4}"),
                "r0/r",
                "E_B / (kθ N (9/16)(r0/r)²)",
                curv.clone(),
                energy[i]
                    .iter()
                    .zip(&curv)
                    .map(|(e, x)| e / law(*x))
                    .collect(),
            ));
        }
    }
    series.push(Series::new(
        "helix.isotropy-spread",
        "(max − min)/mean over φ",
        "r0/r",
        "spread",
        curv.clone(),
        spread.clone(),
    ));
    series.push(Series::new(
        "helix.error-worst",
        "|error| worst φ",
        "r0/r",
        "relative error",
        curv.clone(),
        error_worst.clone(),
    ));
    series.push(Series::new(
        "helix.leading-vs-phi",
        "c₂(φ) / (9/16)",
        "φ (rad)",
        "c₂ / (9/16)",
        angles.clone(),
        leading.iter().map(|c| c / c2_law).collect(),
    ));
    for (i, &phi) in edge_angles.iter().enumerate() {
        for kind in ["annulus", "strip"] {
            let pts: Vec<&EdgeCase> = edges
                .iter()
                .filter(|c| c.mesh == kind && c.angle == phi)
                .collect();
            series.push(Series::new(
                format!("helix.edges-{kind}-{i}"),
                format!("{kind}, φ = {phi:.4}"),
                "1/m",
                "E/A ÷ periodic − 1",
                pts.iter().map(|c| 1.0 / c.rows as f64).collect(),
                pts.iter().map(|c| c.deviation).collect(),
            ));
        }
    }

    HelixResults {
        params: p.clone(),
        angles,
        curvatures: curv,
        energy_per_point: energy,
        leading,
        spread,
        spread_order,
        error_phi0,
        error_worst,
        convergence_order_phi0,
        convergence_order_worst,
        edges,
        strip_slope,
        annulus_slope,
        edge_angles,
        results,
        series,
        wall_time: t0.elapsed().as_secs_f64(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn helix_numbers() {
        let r = run(true);
        for c in &r.results {
            assert!(!c.is_failure(), "{c:?}");
        }
        // the SI's formula holds with one triangle per point, not with the
        // sheet's area: exactly a factor 2
        let si = r
            .results
            .iter()
            .find(|c| c.id == "helix.EL-true-area-si")
            .unwrap();
        assert!(si.is_erratum && (si.ratio() - 0.5).abs() < 1e-7);
        for c2 in &r.leading {
            assert!((c2 / (9.0 / 16.0) - 1.0).abs() < 1e-8, "{c2}");
        }
    }

    #[test]
    fn too_few_angles_leave_the_isotropy_checks_inconclusive() {
        // one angle: the spread over φ was 0 by construction and the
        // isotropy checks passed with nothing compared; two: one difference
        for angles in [1, MIN_ANGLES - 1] {
            let r = run_with(&HelixParams {
                angles,
                ..HelixParams::quick()
            });
            for id in ["helix.isotropy-leading", "helix.isotropy-order"] {
                let c = r.results.iter().find(|c| c.id == id).unwrap();
                assert_eq!(
                    c.verdict,
                    super::super::Verdict::Inconclusive,
                    "{angles}: {c:?}"
                );
                assert!(c.note.contains("no spread"), "{c:?}");
            }
        }
        // at the minimum they compare again (and hold)
        let r = run_with(&HelixParams {
            angles: MIN_ANGLES,
            ..HelixParams::quick()
        });
        let c = r
            .results
            .iter()
            .find(|c| c.id == "helix.isotropy-leading")
            .unwrap();
        assert!(c.pass, "{c:?}");
    }

    #[test]
    fn annulus_triplet_counts() {
        for m in [2, 4, 6] {
            let a = annulus(m, 20, 1.0).unwrap();
            assert_eq!(counts(&a), [(m + 1) * 20, (m - 1) * 20, (m - 1) * 20]);
            let area = 20.0 * m as f64 * SQRT3 / 2.0;
            assert!((a.reference_area() - area).abs() < 1e-12 * area);
        }
    }

    #[test]
    fn phi_zero_wrap_lines_turn_by_r0_over_r() {
        // φ = 0: D0 lines are circles, turning angle exactly r0/r
        let mesh = periodic_patch(3, 1.0).unwrap();
        let u = per_direction(
            &mesh,
            &LocalMap::Cylinder {
                radius: 10.0,
                angle: 0.0,
            },
        );
        assert!((u[0] - 0.5 * 0.01).abs() < 1e-15);
    }
}

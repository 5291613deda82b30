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

//!
//! Files: this one holds the parameters, the result types and
//! [`run_with`], which runs the named steps in order; `measure` the
//! measurements (the periodic patch over `φ` and `r0/r`, the free edges);
//! `verdicts` the results and chart series; `tests`.

mod section;
pub use section::{helix_findings, helix_section};
mod measure;
#[cfg(test)]
mod tests;
mod verdicts;

use crate::error::CheckError;
use std::time::Instant;

use latcon_lattice::LatticeBending;
use serde::Serialize;

use self::measure::{free_edges, periodic_patch_energies};
use self::verdicts::{edge_results, periodic_results, restrict_to_interaction, series};
mod params;
use super::{CheckResult, Series};
use crate::params::{pick, side};
use crate::registry::{Check, Requirements};
use latcon_lattice::LatticeTerms;
use latcon_report::Section;
use latcon_scene::mutant::Mutant;
use latcon_scene::{MeshKind, Scene};
pub use params::{HelixKeys, HelixQuickKeys};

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
    /// The deliberately wrong model the check measures ([`crate::mutant`];
    /// `None`: the true model). Not a scene key.
    #[serde(skip)]
    pub mutant: Option<latcon_scene::mutant::Mutant>,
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
            mutant: None,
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
    /// `model.stretchability · model.spring_stiffness` as `kθ`) and its
    /// `[check]` keys.
    pub fn from_keys(scene: &Scene, keys: &HelixKeys, quick: bool) -> Self {
        let base = if quick {
            Self::quick()
        } else {
            Self::default()
        };
        let q = &keys.quick;
        Self {
            side: side(scene, quick, q.side, base.side),
            spacing: scene.mesh.spacing,
            k_theta: scene.model.stretchability * scene.model.spring_stiffness,
            angles: pick(quick, q.angles, keys.angles, base.angles),
            radii: pick(quick, q.radii, keys.radii, base.radii),
            min_curvature: keys.min_curvature.unwrap_or(base.min_curvature),
            max_curvature: keys.max_curvature.unwrap_or(base.max_curvature),
            max_rows: pick(quick, q.max_rows, keys.max_rows, base.max_rows),
            per_row: pick(quick, q.per_row, keys.per_row, base.per_row),
            bending: scene.model.lattice_bending,
            mutant: None,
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

/// Runs the helix check with explicit parameters: the periodic patch, the
/// free edges, the verdicts, the chart series.
pub fn run_with(p: &HelixParams) -> HelixResults {
    let t0 = Instant::now();
    let patch = periodic_patch_energies(p);
    let edges = free_edges(p, &patch.mesh);
    let mut results = periodic_results(p, &patch);
    results.extend(edge_results(&edges));
    restrict_to_interaction(p.bending, &mut results);
    let series = series(&patch, &edges);
    let Periodic {
        angles,
        curv,
        energy,
        leading,
        spread,
        spread_order,
        error_phi0,
        error_worst,
        convergence_order_phi0,
        convergence_order_worst,
        ..
    } = patch;
    let FreeEdges {
        edge_angles,
        edges,
        strip_slope,
        annulus_slope,
        ..
    } = edges;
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

/// The periodic patch's bending energies over the lattice angles and
/// curvatures, with what is derived from them (step 1 of [`run_with`]).
pub(crate) struct Periodic {
    pub mesh: latcon::mesh::LatticeMesh,
    pub angles: Vec<f64>,
    /// `r0/r`.
    pub curv: Vec<f64>,
    /// `E_B / (N kθ)`: `[angle][radius]`.
    pub energy: Vec<Vec<f64>>,
    /// `c₂(φ)`.
    pub leading: Vec<f64>,
    /// Mean of `c₂` over `φ`.
    pub c2_mean: f64,
    /// Spread over `φ` at each radius (0 with too few angles).
    pub spread: Vec<f64>,
    /// At least [`super::MIN_ANGLES`] angles.
    pub enough_angles: bool,
    pub spread_order: f64,
    /// `c₂` of the leading-order law `E_B/(N kθ) = c₂ (r0/r)²`.
    pub c2_law: f64,
    pub error_phi0: Vec<f64>,
    pub error_worst: Vec<f64>,
    pub convergence_order_phi0: f64,
    pub convergence_order_worst: f64,
}

/// The free-edge measurements at the middle curvature (step 2 of
/// [`run_with`]).
pub(crate) struct FreeEdges {
    /// `r0/r` of the measurements.
    pub x_edge: f64,
    pub edge_angles: Vec<f64>,
    pub edges: Vec<EdgeCase>,
    pub strip_slope: Vec<f64>,
    pub annulus_slope: Vec<f64>,
}

/// The helix test.
pub struct HelixCheck;
impl Check for HelixCheck {
    type Params = HelixKeys;
    type Output = HelixResults;
    const REQUIRES: Requirements = Requirements {
        mesh: &[MeshKind::Periodic],
        terms: &[LatticeTerms::BendingOnly],
        method: None,
        what: "mesh.kind = periodic, model.terms = bending-only, minimiser.method = none (prescribed embeddings)",
    };
    fn run(
        scene: &Scene,
        keys: &HelixKeys,
        quick: bool,
        mutant: Option<Mutant>,
    ) -> Result<Self::Output, CheckError> {
        Ok(run_with(&HelixParams {
            mutant,
            ..HelixParams::from_keys(scene, keys, quick)
        }))
    }
    fn results(o: &Self::Output) -> &[CheckResult] {
        &o.results
    }
    fn section(o: &Self::Output) -> Section {
        helix_section(o)
    }
    fn findings(o: &Self::Output) -> Vec<String> {
        helix_findings(o)
    }
}

//! The study's case table: one [`CaseRow`] per case of every study sweep.
//!
//! Lives here: [`CaseRow`] (everything an analysis of one case needs),
//! [`CaseRow::from_record`] (built from a sweep's typed [`CaseRecord`]:
//! the case's axes as the sweep recorded them, everything else from its
//! [`RunSummary`](crate::run::RunSummary) and timing — pure, testable on a
//! record of a real run), [`ShapeData`] (the shape quantities the study
//! adds from the final positions `states/<id>.f64`: principal-axes
//! flatness, hole and winding; with them the run's own records of the
//! centreline length and the continuum energies of the final shape with
//! explicit membrane laws, [`crate::run::model::CROSS`]), [`PaperCounts`]
//! (the centreline counts in the paper's convention) and [`load_sweep`].
//!
//! Nothing here parses a case id or an override, or recomputes what the
//! run recorded: the mesh is the run's own (built from the recorded scene
//! by the run's builder), the energies and the centreline are the
//! record's.

use std::path::{Path, PathBuf};

use latcon::mesh::LatticeMesh;
use latcon_fem::{ModuliSet, StretchingLaw};
use serde::{Deserialize, Serialize};

use crate::run::model::{ContinuumEnergies, EnergyReport};
use crate::scene::{MeshSpec, StartShape};
use crate::sweep::grid::{Sweep, SweepModel};
use crate::sweep::record::{self, CaseRecord};
use crate::sweep::runner;

/// Lattice energies of a shape, nondimensional (`Ψ = E/(k_l A)`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Energies {
    pub psi: f64,
    pub psi_s: f64,
    pub psi_b: f64,
}

/// Continuum energies of a shape, bending split into `H²` and `K` parts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct ContinuumParts {
    pub psi: f64,
    pub psi_s: f64,
    pub psi_b: f64,
    pub psi_b_h2: f64,
    pub psi_b_k: f64,
}

/// Centreline counts as the suite measures them (closed-loop rules of
/// `latcon::measure::centreline`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub struct Counts {
    pub curvature_zeros: usize,
    pub curvature_peaks: usize,
    pub torsion_zeros: usize,
    pub torsion_peaks: usize,
    pub switching_points: usize,
}

/// Centreline counts in the paper's convention (main text, Fig.
/// curvatureTwist: "κ has two peaks and one zero, τ two peaks and three
/// zeros"; switching points are where κ and τ vanish together):
///
/// * κ zeros and peaks: as the suite counts them;
/// * **switching points**: zeros of κ at which τ vanishes too — within
///   `±SWITCH_WINDOW` edges of the point `|τ|` drops to at most
///   `SWITCH_TORSION_FRACTION · max|τ|` (where the binormal is undefined the
///   suite sets `τ = 0`), or τ changes sign there;
/// * **τ zeros**: the sign changes of τ around the loop plus the switching
///   points at which τ touches zero without changing sign (on a closed
///   loop sign changes alone are always even, the paper's "three" counts
///   the touching zero at the switching point);
/// * **τ peaks**: peaks of `|τ|` on the dominant side (the sign of the
///   larger of `max τ` and `−min τ`; mirror-invariant), i.e. the peaks of τ
///   the paper's figure shows, not the troughs of the opposite lobe.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub struct PaperCounts {
    pub curvature_zeros: usize,
    pub curvature_peaks: usize,
    pub torsion_zeros: usize,
    pub torsion_peaks: usize,
    pub switching_points: usize,
}

/// Half-width (edges) of the window around a κ zero searched for τ ≈ 0.
pub const SWITCH_WINDOW: usize = 3;
/// `|τ| ≤` this fraction of `max|τ|` counts as τ vanishing.
pub const SWITCH_TORSION_FRACTION: f64 = 0.1;

/// Per-point centreline data (row `m/2`, closed loop of `N_l` points).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Centreline {
    /// `κ(i)` per point.
    pub curvature: Vec<f64>,
    /// `τ(i)` per edge `(i, i+1)`, `0` where undefined.
    pub torsion: Vec<f64>,
    pub curvature_zeros: Vec<usize>,
    pub curvature_peaks: Vec<usize>,
    pub torsion_zeros: Vec<usize>,
    pub torsion_peaks: Vec<usize>,
    /// Lattice spacing `r0` (the angles' divisor).
    pub spacing: f64,
}

/// One minimiser history entry with its time (from the case's `timing`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TracePoint {
    pub iteration: usize,
    /// Seconds since the minimiser started.
    pub time: f64,
    /// The minimised energy `E` (not divided by the area).
    pub energy: f64,
    pub gradient_norm: f64,
}

/// Quantities recomputed from a case's final positions.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct ShapeData {
    /// `max |z'| / R` in the principal-axes frame: `z'` along the
    /// smallest-variance axis, `R` the largest in-plane distance of a
    /// vertex from the centroid.
    pub flatness: f64,
    /// Smallest in-plane distance of a vertex from the centroid over `R`:
    /// `> 0` when the in-plane projection leaves a hole (an annulus).
    pub hole: f64,
    /// Winding number of the projected centreline about the centroid.
    pub winding: i32,
    /// Continuum vertex bending with the SI's printed moduli.
    pub bending_si: ContinuumParts,
    /// Continuum vertex bending with the `lattice-exact` moduli.
    pub bending_exact: ContinuumParts,
    /// The SI's area law `2μ_s ε²`, `μ_s = √3k_l/2`, `Ψ_s`.
    pub psi_s_area: f64,
    /// St Venant–Kirchhoff with `λ = μ_sh = √3k_l/4`, `Ψ_s`.
    pub psi_s_stvk: f64,
    /// Polyline length of the centreline.
    pub centreline_length: f64,
}

/// One case of a study sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct CaseRow {
    /// The study sweep it belongs to (`main`, `convergence`, `speed-cg`, …).
    pub sweep: String,
    pub id: String,
    /// `lattice`, `continuum-lattice-exact`, `continuum-si`.
    pub model: SweepModel,
    /// `sadowsky`, `twisted-annulus`.
    pub start: StartShape,
    /// `newton`, `lbfgs`, `cg`, `fire`.
    pub method: String,
    /// Row gaps.
    pub m: usize,
    /// Points per row `N_l` (0 if the case failed before meshing).
    pub n_l: usize,
    /// Requested `a / π`.
    pub a_pi: u32,
    /// Realised aspect ratio `2N_l/(√3m)`.
    pub a: f64,
    /// Stretchability: the sweep grid's number (compare with `==`).
    pub k: f64,
    /// The case's error (`status: "error"`), else `None`.
    pub error: Option<String>,
    pub stop: Option<String>,
    pub converged: bool,
    pub iterations: usize,
    pub gradient_norm: f64,
    /// Seconds for the whole case (mesh, start, minimiser, measurements).
    pub wall_time: f64,
    /// Seconds in the minimiser.
    pub minimiser_time: f64,
    /// Reference area `A` (the energies' divisor with `k_l = 1`).
    pub area: f64,
    /// Lattice energies of the final shape (whatever model was minimised).
    pub lattice: Option<Energies>,
    /// The minimised continuum energies (continuum models).
    pub continuum: Option<ContinuumParts>,
    pub counts: Option<Counts>,
    pub paper_counts: Option<PaperCounts>,
    pub self_intersections: usize,
    /// Hessian test of a converged state: `Some(false)` is a saddle.
    pub stable: Option<bool>,
    pub max_abs_strain: f64,
    /// Recomputed from the final positions (see [`ShapeData`]).
    pub shape: Option<ShapeData>,
    #[serde(skip)]
    pub centreline: Option<Centreline>,
    #[serde(skip)]
    pub history: Vec<TracePoint>,
    /// Final positions on disk.
    #[serde(skip)]
    pub state: Option<PathBuf>,
    /// The mesh the case ran on, as its scene specified it (`None`: the
    /// case failed before recording a result).
    #[serde(skip)]
    pub mesh: Option<MeshSpec>,
}

/// `a/π` as a label: `π`, `4π`.
pub fn a_label(a_pi: u32) -> String {
    if a_pi == 1 {
        "π".into()
    } else {
        format!("{a_pi}π")
    }
}

/// `k` as a label: `1e-6`, `10^(-2/3)`.
pub fn k_label(k: f64) -> String {
    let e = k.log10();
    if (e - e.round()).abs() < 1e-9 {
        format!("1e{}", e.round() as i32)
    } else if (3.0 * e - (3.0 * e).round()).abs() < 1e-9 {
        format!("10^({}/3)", (3.0 * e).round() as i32)
    } else {
        format!("{k:.3e}")
    }
}

/// The study's parts of a recorded continuum evaluation.
fn parts(c: &ContinuumEnergies) -> ContinuumParts {
    ContinuumParts {
        psi: c.psi,
        psi_s: c.psi_s,
        psi_b: c.psi_b,
        psi_b_h2: c.psi_b_h2,
        psi_b_k: c.psi_b_k,
    }
}

/// The bending parts alone of a recorded evaluation (`Ψ = Ψ_b`, `Ψ_s = 0`).
fn bending_parts(c: &ContinuumEnergies) -> ContinuumParts {
    ContinuumParts {
        psi: c.psi_b,
        psi_s: 0.0,
        ..parts(c)
    }
}

impl CaseRow {
    /// The row of a sweep case record: its axes as the sweep recorded them
    /// ([`crate::sweep::grid::CaseAxes`]), the rest from its result and
    /// timing. [`CaseRow::shape`] and [`CaseRow::state`] are left for
    /// [`load_sweep`] (they need the state file).
    pub fn from_record(sweep: &str, record: &CaseRecord) -> CaseRow {
        let axes = &record.axes;
        let timing = &record.timing;
        let mut row = CaseRow {
            sweep: sweep.to_string(),
            id: record.id.clone(),
            model: axes.model,
            start: axes.start,
            m: axes.m,
            a_pi: axes.a_pi,
            a: axes.a,
            k: axes.k,
            wall_time: timing.wall_time,
            minimiser_time: timing.minimiser_wall_time.unwrap_or(f64::NAN),
            ..Default::default()
        };
        let Some(r) = &record.result else {
            row.error = Some(
                record
                    .error
                    .clone()
                    .unwrap_or_else(|| "error (no message)".to_string()),
            );
            return row;
        };
        row.method = r.method().to_string();
        row.mesh = Some(r.scene.mesh.clone());
        row.n_l = r.mesh.per_row.unwrap_or(0);
        row.area = r.mesh.reference_area;
        row.stop = r.stop_reason.map(|s| s.as_str().to_string());
        row.converged = r.converged;
        row.iterations = r.iterations.unwrap_or(0);
        row.gradient_norm = r.minimiser.as_ref().map_or(f64::NAN, |m| m.gradient_norm);
        let l = &r.energies.lattice;
        row.lattice = Some(Energies {
            psi: l.psi,
            psi_s: l.psi_s,
            psi_b: l.psi_b,
        });
        row.continuum = r.energies.continuum.as_ref().map(parts);
        let meas = &r.measurements;
        row.counts = meas.centreline_counts.map(|c| Counts {
            curvature_zeros: c.curvature_zeros,
            curvature_peaks: c.curvature_peaks,
            torsion_zeros: c.torsion_zeros,
            torsion_peaks: c.torsion_peaks,
            switching_points: c.switching_points,
        });
        row.self_intersections = meas.self_intersections;
        row.stable = meas.stability.map(|s| s.stable);
        row.max_abs_strain = meas.max_abs_strain;
        if let Some(c) = &meas.centreline {
            let cl = Centreline {
                curvature: c.curvature.clone(),
                torsion: c.torsion.clone(),
                curvature_zeros: c.curvature_zeros.clone(),
                curvature_peaks: c.curvature_peaks.clone(),
                torsion_zeros: c.torsion_zeros.clone(),
                torsion_peaks: c.torsion_peaks.clone(),
                spacing: c.spacing,
            };
            row.paper_counts = Some(paper_counts(&cl));
            row.centreline = Some(cl);
        }
        if let Some(h) = r.minimiser.as_ref().and_then(|m| m.history.as_ref()) {
            row.history = h
                .iter()
                .enumerate()
                .map(|(i, e)| TracePoint {
                    iteration: e.iteration,
                    time: timing.history_time.get(i).copied().unwrap_or(f64::NAN),
                    energy: e.energy,
                    gradient_norm: e.gradient_norm,
                })
                .collect();
        }
        row
    }

    /// The case's mesh, built from its recorded scene by the run's own
    /// builder.
    pub fn lattice_mesh(&self) -> Result<LatticeMesh, String> {
        let spec = self
            .mesh
            .as_ref()
            .ok_or_else(|| format!("{}: no recorded mesh", self.id))?;
        Ok(crate::run::mesh::build_mesh(spec)?.lattice)
    }

    /// A result the claims may rest on: finished without error, converged,
    /// shown stable by the Hessian test (a saddle, or a state whose
    /// stability was not tested — no finite Hessian — is not a minimum the
    /// claims can use), with lattice energies. (Self-intersecting shapes
    /// are usable: the paper's model has no self-contact either.)
    pub fn usable(&self) -> bool {
        self.unusable_reason().is_none()
    }

    /// Why the case is not usable (for reasons in verdicts), or `None`.
    pub fn unusable_reason(&self) -> Option<String> {
        if let Some(e) = &self.error {
            return Some(format!("error: {e}"));
        }
        if !self.converged {
            return Some(format!(
                "did not converge ({})",
                self.stop.as_deref().unwrap_or("no stop reason")
            ));
        }
        match self.stable {
            Some(true) => {}
            Some(false) => {
                return Some("converged to a saddle (Hessian not positive definite)".into())
            }
            None => {
                return Some("stability not tested (no finite Hessian at the final state)".into())
            }
        }
        if self.lattice.is_none() {
            return Some("no lattice energies".into());
        }
        None
    }

    /// Lattice `Ψ`, if any.
    pub fn psi(&self) -> Option<f64> {
        self.lattice.map(|e| e.psi)
    }

    /// `(a/π, k)` label, e.g. `a = 4π, k = 1e-3`.
    pub fn label(&self) -> String {
        format!("a = {}, k = {}", a_label(self.a_pi), k_label(self.k))
    }
}

/// The centreline counts in the paper's convention (see [`PaperCounts`]).
pub fn paper_counts(c: &Centreline) -> PaperCounts {
    let n_edges = c.torsion.len();
    let max_abs = c.torsion.iter().fold(0.0f64, |m, t| m.max(t.abs()));
    let max_pos = c.torsion.iter().fold(0.0f64, |m, &t| m.max(t));
    let max_neg = c.torsion.iter().fold(0.0f64, |m, &t| m.max(-t));
    let dominant = if max_pos >= max_neg { 1.0 } else { -1.0 };
    let torsion_peaks = c
        .torsion_peaks
        .iter()
        .filter(|&&e| e < n_edges && c.torsion[e] * dominant > 0.0)
        .count();
    // edge index distance on the loop
    let dist = |a: usize, b: usize| {
        let d = a.abs_diff(b);
        if n_edges == 0 {
            d
        } else {
            d.min(n_edges - d % n_edges)
        }
    };
    let mut switching = 0;
    let mut touching = 0;
    for &i in &c.curvature_zeros {
        let near_sign_change = c.torsion_zeros.iter().any(|&e| dist(e, i) <= SWITCH_WINDOW);
        let vanishes = n_edges > 0
            && (0..=2 * SWITCH_WINDOW).any(|d| {
                let e = (i + n_edges * 2 + d - SWITCH_WINDOW) % n_edges;
                c.torsion[e].abs() <= SWITCH_TORSION_FRACTION * max_abs
            });
        if near_sign_change || vanishes {
            switching += 1;
            if !near_sign_change {
                touching += 1;
            }
        }
    }
    PaperCounts {
        curvature_zeros: c.curvature_zeros.len(),
        curvature_peaks: c.curvature_peaks.len(),
        torsion_zeros: c.torsion_zeros.len() + touching,
        torsion_peaks,
        switching_points: switching,
    }
}

/// Principal axes of a point set: centroid and the axes sorted by
/// decreasing variance (rows of the returned matrix).
pub fn principal_axes(points: &[[f64; 3]]) -> ([f64; 3], [[f64; 3]; 3]) {
    let n = points.len().max(1) as f64;
    let mut c = [0.0; 3];
    for p in points {
        for d in 0..3 {
            c[d] += p[d] / n;
        }
    }
    let mut cov = nalgebra::Matrix3::<f64>::zeros();
    for p in points {
        let v = nalgebra::Vector3::new(p[0] - c[0], p[1] - c[1], p[2] - c[2]);
        cov += v * v.transpose() / n;
    }
    let eig = nalgebra::SymmetricEigen::new(cov);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    let mut axes = [[0.0; 3]; 3];
    for (r, &o) in order.iter().enumerate() {
        for (d, axis) in axes[r].iter_mut().enumerate() {
            *axis = eig.eigenvectors[(d, o)];
        }
    }
    (c, axes)
}

/// `points` in the principal-axes frame (`x'` largest variance, `z'`
/// smallest).
pub fn to_principal_frame(points: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let (c, axes) = principal_axes(points);
    points
        .iter()
        .map(|p| {
            let v = [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
            let dot = |a: &[f64; 3]| a[0] * v[0] + a[1] * v[1] + a[2] * v[2];
            [dot(&axes[0]), dot(&axes[1]), dot(&axes[2])]
        })
        .collect()
}

/// Flatness, hole and winding of a shape (see [`ShapeData`]).
pub fn flatness(points: &[[f64; 3]], centreline: &[usize]) -> (f64, f64, i32) {
    let q = to_principal_frame(points);
    let r_in = |p: &[f64; 3]| (p[0] * p[0] + p[1] * p[1]).sqrt();
    let r_max = q.iter().map(r_in).fold(0.0f64, f64::max);
    let r_min = q.iter().map(r_in).fold(f64::INFINITY, f64::min);
    let z_max = q.iter().map(|p| p[2].abs()).fold(0.0f64, f64::max);
    let mut turn = 0.0;
    for (i, &v) in centreline.iter().enumerate() {
        let w = centreline[(i + 1) % centreline.len()];
        let (p, r) = (q[v], q[w]);
        let d = r[1].atan2(r[0]) - p[1].atan2(p[0]);
        turn += (d + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
            - std::f64::consts::PI;
    }
    let winding = (turn / (2.0 * std::f64::consts::PI)).round() as i32;
    if r_max > 0.0 {
        (z_max / r_max, r_min / r_max, winding)
    } else {
        (f64::NAN, f64::NAN, 0)
    }
}

/// [`ShapeData`] of positions `x` on `mesh`, with the run's own records of
/// the same positions (`energies`: the final energies; `centreline_length`:
/// the recorded centreline's polyline length).
pub fn shape_data(
    mesh: &LatticeMesh,
    x: &[f64],
    energies: &EnergyReport,
    centreline_length: f64,
) -> Result<ShapeData, String> {
    let points: Vec<[f64; 3]> = x.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
    if points.len() != mesh.n_vertices() {
        return Err(format!(
            "state has {} points, the mesh {}",
            points.len(),
            mesh.n_vertices()
        ));
    }
    let grid = mesh.grid.ok_or("not a strip mesh")?;
    let (flat, hole, winding) = flatness(&points, &grid.centreline());
    let cross = |set: ModuliSet, law: StretchingLaw| {
        energies
            .cross_of(set, law)
            .ok_or_else(|| format!("no recorded {} evaluation with the {law:?} law", set.name()))
    };
    let si = cross(ModuliSet::Si, StretchingLaw::Area)?;
    let exact = cross(ModuliSet::LatticeExact, StretchingLaw::Area)?;
    let stvk = cross(ModuliSet::LatticeExact, StretchingLaw::StVenantKirchhoff)?;
    Ok(ShapeData {
        flatness: flat,
        hole,
        winding,
        bending_si: bending_parts(si),
        bending_exact: bending_parts(exact),
        psi_s_area: exact.psi_s,
        psi_s_stvk: stvk.psi_s,
        centreline_length,
    })
}

/// Reads every case of `sweep` from `dir` (its case files and states) into
/// rows tagged `key`, computing [`ShapeData`] where a state exists.
pub fn load_sweep(sweep: &Sweep, dir: &Path, key: &str) -> Result<Vec<CaseRow>, String> {
    use rayon::prelude::*;
    sweep
        .cases
        .par_iter()
        .map(|case| {
            let path = runner::case_path(dir, &case.id);
            let file =
                record::read_case(&path).map_err(|e| format!("reading {}: {e}", path.display()))?;
            let mut row = CaseRow::from_record(key, &file.record);
            let state = runner::state_path(dir, &case.id);
            if let (Some(result), true) = (&file.record.result, state.exists()) {
                let x = runner::read_state(&state)?;
                let mesh = row.lattice_mesh()?;
                let length = result
                    .measurements
                    .centreline
                    .as_ref()
                    .map_or(f64::NAN, |c| c.length);
                row.shape = Some(
                    shape_data(&mesh, &x, &result.energies, length)
                        .map_err(|e| format!("{}: {e}", case.id))?,
                );
                row.state = Some(state);
            }
            Ok(row)
        })
        .collect()
}

/// Final positions of a row, as points.
pub fn read_points(row: &CaseRow) -> Option<Vec<[f64; 3]>> {
    let x = runner::read_state(row.state.as_ref()?).ok()?;
    Some(x.chunks(3).map(|c| [c[0], c[1], c[2]]).collect())
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::sweep::record::fixture;
    use latcon::minimise::StopReason;

    /// A real case record (the quick grid's first case) with its outcome
    /// set: stop reason, convergence and the Hessian test.
    pub fn record(stop: StopReason, converged: bool, stable: Option<bool>) -> CaseRecord {
        let mut r = fixture::record();
        let res = r.result.as_mut().unwrap();
        res.stop_reason = Some(stop);
        res.converged = converged;
        res.measurements.stability = stable.map(|stable| latcon::minimise::Stability {
            stable,
            ..res
                .measurements
                .stability
                .expect("the fixture converged and was tested")
        });
        r
    }

    /// The same case recorded as an error.
    pub fn error_record() -> CaseRecord {
        let mut r = fixture::record();
        r.status = record::Status::Error;
        r.error = Some("boom".into());
        r.result = None;
        r
    }

    /// Catches a row that takes its axes from anywhere but the record's
    /// axes (the id, the overrides), or drops the run's numbers on the way.
    #[test]
    fn parses_a_case_record() {
        let mut rec = record(StopReason::ConvergedGradient, true, Some(true));
        // an id that says something else: the row must not read it
        rec.id = "continuum-si_twisted-annulus_m16_a8pi_k1e+00".into();
        rec.overrides = vec!["m=16".into(), "a=8pi".into(), "k=1".into()];
        let row = CaseRow::from_record("main", &rec);
        assert_eq!(
            (row.model, row.start, row.method.as_str()),
            (SweepModel::Lattice, StartShape::Sadowsky, "newton")
        );
        // the quick grid's first case: m = 4, a = π, k = 1e-3, N_l = 11
        assert_eq!((row.m, row.a_pi, row.k, row.n_l), (4, 1, 1e-3, 11));
        assert!((row.a - 22.0 / (3f64.sqrt() * 4.0)).abs() < 1e-15);
        let res = rec.result.as_ref().unwrap();
        assert_eq!(row.lattice.unwrap().psi_s, res.energies.lattice.psi_s);
        assert_eq!(row.area, res.energies.lattice.reference_area);
        let h = res.minimiser.as_ref().unwrap().history.as_ref().unwrap();
        assert_eq!(row.history.len(), h.len());
        assert_eq!(row.history.len(), row.iterations + 1);
        let last = row.history.last().unwrap();
        assert_eq!(last.time, *rec.timing.history_time.last().unwrap());
        assert_eq!(last.energy, h.last().unwrap().energy);
        assert_eq!(row.wall_time, rec.timing.wall_time);
        let counts = res.measurements.centreline_counts.unwrap();
        assert_eq!(row.counts.unwrap().torsion_peaks, counts.torsion_peaks);
        let c = row.centreline.as_ref().unwrap();
        assert_eq!(c.curvature.len(), 11);
        assert!(row.usable());
        assert!(row.mesh.is_some());
        assert_eq!(row.lattice_mesh().unwrap().n_vertices(), 11 * 5);
        // a saddle and a non-converged run are not usable; an error is kept
        let saddle = CaseRow::from_record(
            "main",
            &record(StopReason::ConvergedGradient, true, Some(false)),
        );
        assert!(!saddle.usable());
        assert!(saddle.unusable_reason().unwrap().contains("saddle"));
        // a converged state whose stability was never tested is not usable
        // either (it counted as usable before: `stable != Some(false)`)
        let untested =
            CaseRow::from_record("main", &record(StopReason::ConvergedGradient, true, None));
        assert!(!untested.usable());
        assert!(untested
            .unusable_reason()
            .unwrap()
            .contains("stability not tested"));
        let stalled = CaseRow::from_record("main", &record(StopReason::MaxIterations, false, None));
        assert!(stalled
            .unusable_reason()
            .unwrap()
            .contains("max-iterations"));
        let err = CaseRow::from_record("main", &error_record());
        assert_eq!(err.error.as_deref(), Some("boom"));
        assert_eq!(
            (err.model, err.start, err.m, err.k),
            (SweepModel::Lattice, StartShape::Sadowsky, 4, 1e-3)
        );
        assert!(!err.usable());
        assert!(err.lattice_mesh().is_err());
    }

    /// Catches shape data that recomputes (or mislabels) what the run
    /// recorded: the continuum parts are the record's cross evaluations
    /// with the named laws, the length the recorded centreline's.
    #[test]
    fn shape_data_takes_the_runs_records() {
        let rec = fixture::record();
        let row = CaseRow::from_record("main", &rec);
        let res = rec.result.as_ref().unwrap();
        let mesh = row.lattice_mesh().unwrap();
        let x: Vec<f64> = latcon::embed::embed(&mesh, &latcon::embed::Flat)
            .into_iter()
            .flatten()
            .collect();
        let s = shape_data(&mesh, &x, &res.energies, 7.5).unwrap();
        assert_eq!(s.centreline_length, 7.5);
        let find = |set: &str, law| {
            res.energies
                .cross
                .iter()
                .find(|c| c.moduli == set && c.stretching == Some(law))
                .unwrap()
        };
        let si = find("si", StretchingLaw::Area);
        let exact = find("lattice-exact", StretchingLaw::Area);
        let stvk = find("lattice-exact", StretchingLaw::StVenantKirchhoff);
        assert_eq!(s.bending_si.psi_b, si.psi_b);
        assert_eq!(s.bending_si.psi, si.psi_b, "bending alone");
        assert_eq!(s.bending_si.psi_s, 0.0);
        assert_eq!(s.bending_exact.psi_b_h2, exact.psi_b_h2);
        assert_eq!(s.psi_s_area, exact.psi_s);
        assert_eq!(s.psi_s_stvk, stvk.psi_s);
        assert_ne!(s.psi_s_area, s.psi_s_stvk, "two laws, two numbers");
        // the SI's bending moduli are twice the exact ones (μ = 3√3kθ/2 vs /4)
        assert!((si.psi_b / exact.psi_b - 2.0).abs() < 1e-12);
        // a flat embedding is flat
        assert!(s.flatness < 1e-12);
        // no recorded evaluation: an error, not a recomputation
        let mut bare = res.energies.clone();
        bare.cross.clear();
        assert!(shape_data(&mesh, &x, &bare, 1.0).is_err());
    }

    #[test]
    fn paper_counts_count_the_touching_zero_at_the_switching_point() {
        // 20 points: κ dips to 0 at 5, τ positive lobe with peaks at 2 and 8,
        // τ = 0 (undefined) at the inflection, a negative lobe 12..18
        let n = 20;
        let mut torsion = vec![0.0; n];
        for (e, t) in torsion.iter_mut().enumerate() {
            *t = match e {
                0..=3 => [0.1, 0.4, 0.5, 0.3][e],
                4..=5 => 0.0,
                6..=10 => [0.3, 0.5, 0.6, 0.4, 0.1][e - 6],
                11..=18 => -0.2,
                _ => 0.05,
            };
        }
        let c = Centreline {
            curvature: vec![1.0; n],
            torsion,
            curvature_zeros: vec![5],
            curvature_peaks: vec![1, 9],
            // sign changes at 11 and 19
            torsion_zeros: vec![11, 19],
            torsion_peaks: vec![2, 8, 15],
            spacing: 0.1,
        };
        let p = paper_counts(&c);
        assert_eq!(p.switching_points, 1);
        assert_eq!(p.torsion_zeros, 3, "two sign changes + the touching zero");
        assert_eq!(p.torsion_peaks, 2, "the negative lobe's peak is a trough");
        assert_eq!((p.curvature_zeros, p.curvature_peaks), (1, 2));
        // mirror image: same counts
        let mut m = c.clone();
        m.torsion.iter_mut().for_each(|t| *t = -*t);
        assert_eq!(paper_counts(&m), p);
        // a κ zero where τ is large and keeps its sign is no switching point
        let mut q = c.clone();
        q.curvature_zeros = vec![15];
        let p = paper_counts(&q);
        assert_eq!((p.switching_points, p.torsion_zeros), (0, 2));
    }

    #[test]
    fn flatness_of_a_ring_and_a_twisted_band() {
        // a flat annulus: points on two circles in a tilted plane
        let (r1, r2) = (1.0, 2.0);
        let n = 40;
        let tilt = |p: [f64; 3]| [p[0], 0.6 * p[1] - 0.8 * p[2], 0.8 * p[1] + 0.6 * p[2]];
        let mut pts = Vec::new();
        for r in [r1, r2] {
            for i in 0..n {
                let t = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
                pts.push(tilt([r * t.cos(), r * t.sin(), 0.0]));
            }
        }
        let centre: Vec<usize> = (0..n).collect();
        let (fl, hole, w) = flatness(&pts, &centre);
        assert!(fl < 1e-12, "{fl}");
        assert!((hole - 0.5).abs() < 1e-12, "{hole}");
        assert_eq!(w.abs(), 1);
        // lift half the points: no longer flat
        for p in pts.iter_mut().take(n / 2) {
            p[2] += 0.5;
        }
        let (fl, _, _) = flatness(&pts, &centre);
        assert!(fl > 0.05, "{fl}");
    }
}

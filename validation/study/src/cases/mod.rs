//! The study's case table: one [`CaseRow`] per case of every study sweep.
//!
//! Lives here: [`CaseRow`] (everything an analysis of one case needs),
//! [`CaseRow::from_record`] (built from a sweep's typed [`CaseRecord`]:
//! the case's axes as the sweep recorded them, everything else from its
//! [`RunSummary`](latcon_scene::run::RunSummary) and timing — pure, testable on a
//! record of a real run), [`ShapeData`] (the shape quantities the study
//! adds from the final positions `states/<id>.f64`: principal-axes
//! flatness, hole and winding; with them the run's own records of the
//! centreline length and the continuum energies of the final shape with
//! explicit membrane laws, [`latcon_scene::run::model::CROSS`]), [`PaperCounts`]
//! (the centreline counts in the paper's convention) and [`load_sweep`].
//!
//! Files: this one holds the row types and [`CaseRow::from_record`];
//! `shape` the shape quantities (paper counts, principal axes, flatness,
//! [`shape_data`]); `load` the reading of a sweep from disk; `tests` the
//! record fixtures the study's other tests share.
//!
//! Nothing here parses a case id or an override, or recomputes what the
//! run recorded: the mesh is the run's own (built from the recorded scene
//! by the run's builder), the energies and the centreline are the
//! record's.

mod load;
mod shape;
#[cfg(test)]
pub(crate) mod tests;

use std::path::PathBuf;

use latcon::mesh::LatticeMesh;
use latcon::minimise::{Method, StopReason};
use serde::{Deserialize, Serialize};

pub use self::load::{load_sweep, read_points};
pub use self::shape::{flatness, paper_counts, principal_axes, shape_data, to_principal_frame};
use crate::sweep::grid::SweepModel;
use crate::sweep::record::CaseRecord;
use crate::StudyError;
use latcon_scene::run::model::ContinuumEnergies;
use latcon_scene::{MeshSpec, StartShape};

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
    /// The minimiser (`None`: the case failed before recording a result,
    /// or minimised nothing).
    pub method: Option<Method>,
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
    pub stop: Option<StopReason>,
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
    /// The final state's lowest Hessian modes (sweeps run with `--modes`):
    /// Morse index and conditioning, for converged and failed runs alike.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modes: Option<latcon_scene::run::modes::ModesDigest>,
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
    /// The deliberately wrong model the case ran under (its sweep's),
    /// which [`CaseRow::lattice_mesh`] rebuilds the mesh under.
    #[serde(skip)]
    pub mutant: Option<latcon_scene::mutant::Mutant>,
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
        row.method = r.method();
        row.mesh = Some(r.scene.mesh.clone());
        row.n_l = r.mesh.per_row.unwrap_or(0);
        row.area = r.mesh.reference_area;
        row.stop = r.stop_reason;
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
        row.modes = meas.modes.clone();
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

    /// The minimiser's scene name (`newton`, `lbfgs`, `cg`, `fire`), empty
    /// without one.
    pub fn method_name(&self) -> &'static str {
        self.method.map_or("", |m| m.as_str())
    }

    /// The case's mesh, built from its recorded scene by the run's own
    /// builder, under the mutant the case ran under.
    pub fn lattice_mesh(&self) -> Result<LatticeMesh, StudyError> {
        let spec = self
            .mesh
            .as_ref()
            .ok_or_else(|| StudyError::NoRecordedMesh {
                id: self.id.clone(),
            })?;
        Ok(latcon_scene::run::mesh::build_mesh(spec, self.mutant)
            .map_err(StudyError::CaseMesh)?
            .lattice)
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
                self.stop.map_or("no stop reason", StopReason::as_str)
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

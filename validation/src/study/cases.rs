//! The study's case table: one [`CaseRow`] per case of every study sweep.
//!
//! Lives here: [`CaseRow`] (everything an analysis of one case needs, read
//! from its sweep case file), [`CaseRow::from_record`] (the parser, pure:
//! testable on hand-built JSON), [`ShapeData`] (quantities recomputed from
//! the final positions `states/<id>.f64`: principal-axes flatness, the
//! continuum energies of the lattice's shape with explicit membrane laws),
//! [`PaperCounts`] (the centreline counts in the paper's convention) and
//! [`load_sweep`].
//!
//! Why recompute from the state and not use `energies.cross`: the cross
//! energies use the continuum model's default membrane law, which is being
//! switched; the study names its laws explicitly (area law and St
//! Venant–Kirchhoff, both with the `lattice-exact` Lamé constants
//! `λ = μ_sh = √3k_l/4`, `μ_s = √3k_l/2`), so its claims do not change
//! meaning with a default.

use std::path::{Path, PathBuf};

use latcon::mesh::LatticeMesh;
use latcon_fem::{ContinuumModel, ContinuumSpec, ModuliSet, StretchingLaw};
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::sweep::grid::Sweep;
use crate::sweep::{record, runner};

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
    pub model: String,
    /// `sadowsky`, `twisted-annulus`.
    pub start: String,
    /// `newton`, `lbfgs`, `cg`, `fire`.
    pub method: String,
    /// Row gaps.
    pub m: usize,
    /// Points per row `N_l` (0 if the case failed before meshing).
    pub n_l: usize,
    /// Requested `a / π`.
    pub a_pi: u32,
    /// Realised aspect ratio (requested if unknown).
    pub a: f64,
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

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

fn indices(v: &Value) -> Vec<usize> {
    v.as_array()
        .map(|a| {
            a.iter()
                .filter_map(|x| x.as_u64())
                .map(|x| x as usize)
                .collect()
        })
        .unwrap_or_default()
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .map(|a| a.iter().map(f).collect())
        .unwrap_or_default()
}

fn continuum_parts(v: &Value) -> Option<ContinuumParts> {
    v.is_object().then(|| ContinuumParts {
        psi: f(&v["psi"]),
        psi_s: f(&v["psi_s"]),
        psi_b: f(&v["psi_b"]),
        psi_b_h2: f(&v["psi_b_h2"]),
        psi_b_k: f(&v["psi_b_k"]),
    })
}

impl CaseRow {
    /// Parses a sweep case file (`latcon-sweep-case/1`; `timing` optional).
    ///
    /// Model and start come from the id (`<model>_<start>_m…`), `m`, `a/π`
    /// and `k` from the overrides.
    pub fn from_record(sweep: &str, record: &Value) -> Result<CaseRow, String> {
        let id = record["id"]
            .as_str()
            .ok_or("case record without an id")?
            .to_string();
        let mut parts = id.split('_');
        let model = parts.next().unwrap_or_default().to_string();
        let start = parts.next().unwrap_or_default().to_string();
        let mut row = CaseRow {
            sweep: sweep.to_string(),
            id: id.clone(),
            model,
            start,
            ..Default::default()
        };
        for o in record["overrides"].as_array().into_iter().flatten() {
            let o = o.as_str().unwrap_or_default();
            if let Some(v) = o.strip_prefix("m=") {
                row.m = v.parse().map_err(|_| format!("{id}: bad override {o}"))?;
            } else if let Some(v) = o.strip_prefix("a=") {
                let v = v
                    .strip_suffix("pi")
                    .ok_or(format!("{id}: bad override {o}"))?;
                row.a_pi = v.parse().map_err(|_| format!("{id}: bad override {o}"))?;
            } else if let Some(v) = o.strip_prefix("k=") {
                row.k = v.parse().map_err(|_| format!("{id}: bad override {o}"))?;
            }
        }
        if row.m == 0 || row.a_pi == 0 || row.k.is_nan() || row.k <= 0.0 {
            return Err(format!("{id}: overrides do not give m, a and k"));
        }
        row.a = row.a_pi as f64 * std::f64::consts::PI;
        let timing = &record["timing"];
        row.wall_time = f(&timing["wall_time"]);
        row.minimiser_time = f(&timing["minimiser_wall_time"]);
        if record["status"] != "ok" {
            row.error = Some(
                record["error"]
                    .as_str()
                    .unwrap_or("error (no message)")
                    .to_string(),
            );
            return Ok(row);
        }
        let r = &record["result"];
        row.method = r["scene"]["minimiser"]["method"]
            .as_str()
            .unwrap_or_default()
            .to_string();
        row.n_l = r["mesh"]["per_row"].as_u64().unwrap_or(0) as usize;
        if let Some(a) = r["mesh"]["aspect_ratio"].as_f64() {
            row.a = a;
        }
        row.area = f(&r["mesh"]["reference_area"]);
        row.stop = r["stop_reason"].as_str().map(String::from);
        row.converged = r["converged"].as_bool().unwrap_or(false);
        row.iterations = r["iterations"].as_u64().unwrap_or(0) as usize;
        row.gradient_norm = f(&r["minimiser"]["gradient_norm"]);
        let l = &r["energies"]["lattice"];
        if l.is_object() {
            row.lattice = Some(Energies {
                psi: f(&l["psi"]),
                psi_s: f(&l["psi_s"]),
                psi_b: f(&l["psi_b"]),
            });
        }
        row.continuum = continuum_parts(&r["energies"]["continuum"]);
        let meas = &r["measurements"];
        if let Ok(c) = serde_json::from_value::<Counts>(meas["centreline_counts"].clone()) {
            row.counts = Some(c);
        }
        row.self_intersections = meas["self_intersections"].as_u64().unwrap_or(0) as usize;
        row.stable = meas["stability"]["stable"].as_bool();
        row.max_abs_strain = f(&meas["max_abs_strain"]);
        let c = &meas["centreline"];
        if c.is_object() {
            let cl = Centreline {
                curvature: floats(&c["curvature"]),
                torsion: floats(&c["torsion"]),
                curvature_zeros: indices(&c["curvature_zeros"]),
                curvature_peaks: indices(&c["curvature_peaks"]),
                torsion_zeros: indices(&c["torsion_zeros"]),
                torsion_peaks: indices(&c["torsion_peaks"]),
                spacing: f(&c["spacing"]),
            };
            row.paper_counts = Some(paper_counts(&cl));
            row.centreline = Some(cl);
        }
        let times = floats(&timing["history_time"]);
        if let Some(h) = r["minimiser"]["history"].as_array() {
            row.history = h
                .iter()
                .enumerate()
                .map(|(i, e)| TracePoint {
                    iteration: e["iteration"].as_u64().unwrap_or(i as u64) as usize,
                    time: times.get(i).copied().unwrap_or(f64::NAN),
                    energy: f(&e["energy"]),
                    gradient_norm: f(&e["gradient_norm"]),
                })
                .collect();
        }
        Ok(row)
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

/// The Möbius mesh of a case (`a = a_pi π`, `m`, `w = 1`), as the scene
/// builds it.
pub fn case_mesh(a_pi: u32, m: usize) -> Result<LatticeMesh, String> {
    let size =
        latcon::mesh::StripSize::from_aspect_ratio(a_pi as f64 * std::f64::consts::PI, m, 1.0)
            .map_err(|e| e.to_string())?;
    latcon::mesh::mobius(m, size.per_row, size.spacing).map_err(|e| e.to_string())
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

fn parts_of(model: &ContinuumModel, x: &[f64], area: f64) -> ContinuumParts {
    let s = model.energy_split(x);
    ContinuumParts {
        psi: s.total / area,
        psi_s: s.stretching / area,
        psi_b: s.bending / area,
        psi_b_h2: s.bending_h2 / area,
        psi_b_k: s.bending_k / area,
    }
}

/// [`ShapeData`] of positions `x` on `mesh` at stretchability `k`.
pub fn shape_data(mesh: &LatticeMesh, x: &[f64], k: f64) -> Result<ShapeData, String> {
    let points: Vec<[f64; 3]> = x.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
    if points.len() != mesh.n_vertices() {
        return Err(format!(
            "state has {} points, the mesh {}",
            points.len(),
            mesh.n_vertices()
        ));
    }
    let grid = mesh.grid.ok_or("not a strip mesh")?;
    let centreline = grid.centreline();
    let (flat, hole, winding) = flatness(&points, &centreline);
    let area = mesh.reference_area();
    let build = |spec: ContinuumSpec| ContinuumModel::build(mesh, &spec).map_err(|e| e.to_string());
    let si = build(ContinuumSpec::new(ModuliSet::Si, 1.0, k).with_stretching(None))?;
    let exact = build(
        ContinuumSpec::new(ModuliSet::LatticeExact, 1.0, k)
            .with_stretching(Some(StretchingLaw::Area)),
    )?;
    let stvk = build(
        ContinuumSpec::new(ModuliSet::LatticeExact, 1.0, k)
            .with_bending(None)
            .with_stretching(Some(StretchingLaw::StVenantKirchhoff)),
    )?;
    let exact_parts = parts_of(&exact, x, area);
    let mut length = 0.0;
    for (i, &v) in centreline.iter().enumerate() {
        let w = centreline[(i + 1) % centreline.len()];
        let d: f64 = (0..3).map(|c| (points[v][c] - points[w][c]).powi(2)).sum();
        length += d.sqrt();
    }
    Ok(ShapeData {
        flatness: flat,
        hole,
        winding,
        bending_si: parts_of(&si, x, area),
        bending_exact: ContinuumParts {
            psi: exact_parts.psi_b,
            psi_s: 0.0,
            ..exact_parts
        },
        psi_s_area: exact_parts.psi_s,
        psi_s_stvk: parts_of(&stvk, x, area).psi_s,
        centreline_length: length,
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
            let mut row = CaseRow::from_record(key, &file.value)?;
            let state = runner::state_path(dir, &case.id);
            if row.error.is_none() && state.exists() {
                let x = runner::read_state(&state)?;
                let mesh = case_mesh(row.a_pi, row.m)?;
                row.shape = Some(shape_data(&mesh, &x, row.k)?);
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
    use serde_json::json;

    /// A case record as the sweep writes it (the fields the study reads).
    pub fn record(id: &str, overrides: &[&str], result: Value) -> Value {
        json!({
            "format": "latcon-sweep-case/1",
            "id": id,
            "overrides": overrides,
            "status": if result.is_null() { "error" } else { "ok" },
            "error": if result.is_null() { json!("boom") } else { Value::Null },
            "result": result,
            "timing": {"wall_time": 1.5, "minimiser_wall_time": 1.25, "history_time": [0.0, 0.5, 1.0]},
        })
    }

    pub fn result(stop: &str, converged: bool, psi: f64, stable: Option<bool>) -> Value {
        json!({
            "scene": {"minimiser": {"method": "newton"}},
            "mesh": {"per_row": 87, "aspect_ratio": 12.557, "reference_area": 12.557},
            "stop_reason": stop,
            "converged": converged,
            "iterations": 2,
            "minimiser": {"gradient_norm": 1e-9, "history": [
                {"iteration": 0, "energy": 3.0, "gradient_norm": 1.0},
                {"iteration": 1, "energy": 2.0, "gradient_norm": 0.1},
                {"iteration": 2, "energy": 1.0, "gradient_norm": 1e-9}]},
            "energies": {"lattice": {"psi": psi, "psi_s": 0.1 * psi, "psi_b": 0.9 * psi}, "continuum": null},
            "measurements": {
                "centreline_counts": {"curvature_zeros": 1, "curvature_peaks": 2, "torsion_zeros": 2, "torsion_peaks": 3, "switching_points": 0},
                "self_intersections": 0,
                "stability": stable.map(|s| json!({"stable": s})).unwrap_or(Value::Null),
                "max_abs_strain": 0.01,
            },
        })
    }

    #[test]
    fn parses_a_case_record() {
        let r = record(
            "lattice_sadowsky_m8_a4pi_k1e-03",
            &["model=lattice", "start=sadowsky", "m=8", "a=4pi", "k=1e-3"],
            result("converged-gradient", true, 0.5, Some(true)),
        );
        let row = CaseRow::from_record("main", &r).unwrap();
        assert_eq!(
            (row.model.as_str(), row.start.as_str(), row.method.as_str()),
            ("lattice", "sadowsky", "newton")
        );
        assert_eq!((row.m, row.a_pi, row.k, row.n_l), (8, 4, 1e-3, 87));
        assert_eq!(row.a, 12.557);
        assert_eq!(row.lattice.unwrap().psi_s, 0.05);
        assert_eq!(row.history.len(), 3);
        assert_eq!(row.history[2].time, 1.0);
        assert_eq!(row.history[1].energy, 2.0);
        assert_eq!(row.counts.unwrap().torsion_peaks, 3);
        assert!(row.usable());
        // a saddle and a non-converged run are not usable; an error is kept
        let saddle = CaseRow::from_record(
            "main",
            &record(
                "lattice_sadowsky_m8_a4pi_k1e-03",
                &["m=8", "a=4pi", "k=1e-3"],
                result("converged-gradient", true, 0.5, Some(false)),
            ),
        )
        .unwrap();
        assert!(!saddle.usable());
        assert!(saddle.unusable_reason().unwrap().contains("saddle"));
        // a converged state whose stability was never tested is not usable
        // either (it counted as usable before: `stable != Some(false)`)
        let untested = CaseRow::from_record(
            "main",
            &record(
                "lattice_sadowsky_m8_a4pi_k1e-03",
                &["m=8", "a=4pi", "k=1e-3"],
                result("converged-gradient", true, 0.5, None),
            ),
        )
        .unwrap();
        assert!(!untested.usable());
        assert!(untested
            .unusable_reason()
            .unwrap()
            .contains("stability not tested"));
        let err = CaseRow::from_record(
            "main",
            &record(
                "continuum-si_twisted-annulus_m8_a1pi_k1e+00",
                &["m=8", "a=1pi", "k=1e0"],
                Value::Null,
            ),
        )
        .unwrap();
        assert_eq!(err.error.as_deref(), Some("boom"));
        assert_eq!(err.model, "continuum-si");
        assert_eq!(err.start, "twisted-annulus");
        assert!(!err.usable());
        // missing axes are an error
        assert!(CaseRow::from_record("main", &record("x_y", &["m=8"], Value::Null)).is_err());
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

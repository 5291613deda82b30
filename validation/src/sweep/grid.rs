//! Sweep definitions: a base scene and an ordered list of cases.
//!
//! Lives here: the axes of a sweep ([`GridChoice`] for the `(k, a)` pairs,
//! [`Resolution`] for `m`, the model table [`MODELS`], the start table
//! [`STARTS`]), [`Sweep::build`] which turns a scene and [`SweepOptions`]
//! into validated [`Case`]s, case ids, continuation chains and the sweep
//! fingerprint.
//!
//! A case is the ordered override list
//! `model overrides ++ start overrides ++ [m=…, a=…, k=…]`, applied after
//! the sweep's own `--set` overrides. Its id is a readable slug
//! `<model>_<start>_m<m>_a<n>pi_k<k>` (e.g.
//! `lattice_sadowsky_m8_a4pi_k1e-03`): file-name safe, unique within the
//! sweep, and a pure function of the overrides.
//!
//! Each case also carries its **typed axes** ([`CaseAxes`]: model, start,
//! `m`, `a` requested and realised, `k` as the grid's number), set here
//! when the case is built, so a reader of its record never parses the id
//! or the overrides back.
//!
//! The fingerprint is FNV-1a (64 bit) of the canonical JSON of the sweep
//! header (base scene as resolved, the sweep's `--set`, grid, axes,
//! continuation, latcon version) and the full case list. Two directories
//! hold results of the same sweep exactly when their fingerprints agree;
//! it does not depend on file paths, the shard or output options.
//!
//! May be touched: a new model is one row of [`MODELS`], a new start one
//! row of [`STARTS`]; a new grid is a [`GridChoice`] variant and its arm in
//! [`GridChoice::pairs`]. Programs that need other axes (the Möbius
//! study's mesh-convergence and speed sweeps) pass [`CustomAxes`].

use std::collections::BTreeSet;

use serde::{Deserialize, Serialize};
use serde_json::json;

use super::SweepError;
use crate::scene::{self, Scene, StartShape};

/// Which `(k, a)` pairs a sweep covers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum GridChoice {
    /// The paper's grid: `k ∈ {1e-6, …, 1e0}` × `a ∈ {π, 2π, 4π, 6π, 8π}`,
    /// plus `k = 10^(-2/3), 10^(-1/3)` at `a = π` (37 pairs).
    Paper,
    /// A subset of the paper's grid that finishes in a few minutes on 2
    /// cores (about a minute at m = 8 with both starts):
    /// `k ∈ {1e-6, 1e-4, 1e-2, 1e0}` × `a ∈ {π, 4π, 8π}` (12 pairs).
    Reduced,
    /// A tiny grid for tests: `k ∈ {1e-3, 1e-2, 1e-1}` × `a ∈ {π, 2π}` on
    /// coarse meshes (`m = 4`, fine `m = 6`).
    Quick,
}

impl GridChoice {
    pub fn as_str(self) -> &'static str {
        match self {
            GridChoice::Paper => "paper",
            GridChoice::Reduced => "reduced",
            GridChoice::Quick => "quick",
        }
    }

    /// The `(k, a/π)` pairs, sorted by `a` then `k` ascending (the order of
    /// a continuation chain).
    pub fn pairs(self) -> Vec<(f64, u32)> {
        const DECADES: [f64; 7] = [1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1, 1e0];
        let mut pairs = Vec::new();
        match self {
            GridChoice::Paper => {
                for a in [1, 2, 4, 6, 8] {
                    pairs.extend(DECADES.iter().map(|&k| (k, a)));
                }
                pairs.push((10f64.powf(-2.0 / 3.0), 1));
                pairs.push((10f64.powf(-1.0 / 3.0), 1));
            }
            GridChoice::Reduced => {
                for a in [1, 4, 8] {
                    pairs.extend([1e-6, 1e-4, 1e-2, 1e0].iter().map(|&k| (k, a)));
                }
            }
            GridChoice::Quick => {
                for a in [1, 2] {
                    pairs.extend([1e-3, 1e-2, 1e-1].iter().map(|&k| (k, a)));
                }
            }
        }
        pairs.sort_by(|p, q| p.1.cmp(&q.1).then(p.0.total_cmp(&q.0)));
        pairs
    }

    /// Row gaps `m` at the paper-like and the fine resolution.
    pub fn rows(self) -> [usize; 2] {
        match self {
            // the paper's a = 6π band has N = 1170 points: about 9 rows
            GridChoice::Paper | GridChoice::Reduced => [8, 16],
            GridChoice::Quick => [4, 6],
        }
    }
}

/// Mesh resolution(s) of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Resolution {
    /// Paper-like: `m = 8` (9 rows of points).
    Paper,
    /// Twice as fine: `m = 16`.
    Fine,
    /// Both.
    Both,
}

impl Resolution {
    pub fn as_str(self) -> &'static str {
        match self {
            Resolution::Paper => "paper",
            Resolution::Fine => "fine",
            Resolution::Both => "both",
        }
    }

    /// The row counts this resolution picks from `grid`.
    pub fn rows(self, grid: GridChoice) -> Vec<usize> {
        let [paper, fine] = grid.rows();
        match self {
            Resolution::Paper => vec![paper],
            Resolution::Fine => vec![fine],
            Resolution::Both => vec![paper, fine],
        }
    }
}

/// The models of the model axis.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default, Serialize, Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum SweepModel {
    /// The spring lattice.
    #[default]
    Lattice,
    /// The continuum model with the `lattice-exact` moduli (StVK membrane).
    ContinuumLatticeExact,
    /// The continuum model with the SI's printed moduli (StVK membrane).
    ContinuumSi,
}

impl SweepModel {
    /// Name on the command line, in case ids and in records.
    pub fn as_str(self) -> &'static str {
        match self {
            SweepModel::Lattice => "lattice",
            SweepModel::ContinuumLatticeExact => "continuum-lattice-exact",
            SweepModel::ContinuumSi => "continuum-si",
        }
    }

    /// A continuum model.
    pub fn is_continuum(self) -> bool {
        self != SweepModel::Lattice
    }
}

/// A typed axis value's name (`[a-z0-9-]+`).
pub trait AxisName: Copy + PartialEq + 'static {
    fn axis_name(self) -> &'static str;
}

impl AxisName for SweepModel {
    fn axis_name(self) -> &'static str {
        self.as_str()
    }
}

impl AxisName for StartShape {
    fn axis_name(self) -> &'static str {
        self.as_str()
    }
}

/// One value of a sweep axis given as overrides (a model or a start).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AxisValue<T: 'static> {
    /// The typed value, recorded in every case's [`CaseAxes`].
    pub value: T,
    /// The `--set` overrides that select it.
    pub overrides: &'static [&'static str],
}

impl<T: AxisName> AxisValue<T> {
    /// Name on the command line and in case ids.
    pub fn name(&self) -> &'static str {
        self.value.axis_name()
    }
}

/// The model axis. The continuum rows name their membrane law explicitly
/// (St Venant–Kirchhoff: the SI's area law alone has zero-energy shear
/// modes and cannot be minimised), so they do not depend on the scene's
/// default.
pub const MODELS: &[ModelChoice] = &[
    AxisValue {
        value: SweepModel::Lattice,
        overrides: &["model=lattice"],
    },
    AxisValue {
        value: SweepModel::ContinuumLatticeExact,
        overrides: &["model=continuum", "moduli=lattice-exact", "stretching=stvk"],
    },
    AxisValue {
        value: SweepModel::ContinuumSi,
        overrides: &["model=continuum", "moduli=si", "stretching=stvk"],
    },
];

/// The start axis.
pub const STARTS: &[StartChoice] = &[
    AxisValue {
        value: StartShape::Sadowsky,
        overrides: &["start=sadowsky"],
    },
    AxisValue {
        value: StartShape::TwistedAnnulus,
        overrides: &["start=twisted-annulus"],
    },
];

/// Finds `name` in an axis table; the error lists the known names.
pub fn axis_value<T: AxisName>(
    table: &'static [AxisValue<T>],
    what: &str,
    name: &str,
) -> Result<AxisValue<T>, String> {
    table
        .iter()
        .find(|v| v.name() == name)
        .copied()
        .ok_or_else(|| {
            format!(
                "unknown {what} `{name}`; known: {}",
                table
                    .iter()
                    .map(|v| v.name())
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        })
}

/// Model names for `--models` (clap value parser).
pub type ModelChoice = AxisValue<SweepModel>;
/// Start names for `--starts` (clap value parser).
pub type StartChoice = AxisValue<StartShape>;

/// Parses one `--models` entry.
pub fn parse_model(name: &str) -> Result<ModelChoice, String> {
    axis_value(MODELS, "model", name)
}

/// Parses one `--starts` entry.
pub fn parse_start(name: &str) -> Result<StartChoice, String> {
    axis_value(STARTS, "start", name)
}

/// A case's place on the sweep's axes, as numbers and enums: what a reader
/// of its record groups and compares by.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CaseAxes {
    pub model: SweepModel,
    pub start: StartShape,
    /// Row gaps `m`.
    pub m: usize,
    /// Requested `a/π`.
    pub a_pi: u32,
    /// Requested aspect ratio (the case scene's `mesh.aspect_ratio`).
    pub a_requested: f64,
    /// Realised aspect ratio `2N_l/(√3m)` of the case's mesh (the
    /// lattice stays equilateral), from the mesh builder's own
    /// [`latcon::mesh::StripSize`].
    pub a: f64,
    /// Stretchability `k`: the grid's number, compared by equality.
    pub k: f64,
}

/// Everything that defines a sweep besides its base scene.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepOptions {
    pub grid: GridChoice,
    pub resolution: Resolution,
    pub models: Vec<ModelChoice>,
    pub starts: Vec<StartChoice>,
    /// Run each `(model, start, m, a)` chain in ascending `k`, every case
    /// but the first starting from the previous case's final shape.
    pub continuation: bool,
    /// `--set` overrides applied to the base scene before every case's own.
    pub base_overrides: Vec<String>,
    /// Explicit `(k, a)` pairs and row counts instead of `grid` and
    /// `resolution` (the Möbius study's own sweeps: mesh convergence,
    /// speed, failure maps). The command line always uses `None`.
    pub custom: Option<CustomAxes>,
}

/// Axes given as lists, for sweeps the named grids do not cover.
#[derive(Debug, Clone, PartialEq)]
pub struct CustomAxes {
    /// Stands in for the grid name in the sweep name and header
    /// (`[a-z0-9-]+`).
    pub name: String,
    /// `(k, a/π)` pairs (sorted by `a` then `k` when the sweep is built).
    pub pairs: Vec<(f64, u32)>,
    /// Row gaps `m` (even for a Möbius band), in this order.
    pub rows: Vec<usize>,
}

impl SweepOptions {
    /// The `(k, a/π)` pairs of the sweep, sorted by `a` then `k`.
    pub fn pairs(&self) -> Vec<(f64, u32)> {
        match &self.custom {
            Some(c) => {
                let mut p = c.pairs.clone();
                p.sort_by(|p, q| p.1.cmp(&q.1).then(p.0.total_cmp(&q.0)));
                p.dedup();
                p
            }
            None => self.grid.pairs(),
        }
    }

    /// The row counts `m` of the sweep.
    pub fn rows(&self) -> Vec<usize> {
        match &self.custom {
            Some(c) => dedup(&c.rows),
            None => self.resolution.rows(self.grid),
        }
    }

    /// The grid's name: the named grid's, or the custom axes'.
    pub fn grid_name(&self) -> &str {
        match &self.custom {
            Some(c) => &c.name,
            None => self.grid.as_str(),
        }
    }
}

impl Default for SweepOptions {
    /// The command line's defaults: reduced grid, paper resolution, the
    /// lattice, both starts, no continuation.
    fn default() -> Self {
        Self {
            grid: GridChoice::Reduced,
            resolution: Resolution::Paper,
            models: vec![MODELS[0]],
            starts: STARTS.to_vec(),
            continuation: false,
            base_overrides: Vec::new(),
            custom: None,
        }
    }
}

/// One case of a sweep.
#[derive(Debug, Clone)]
pub struct Case {
    /// Position in the sweep's case list.
    pub index: usize,
    pub id: String,
    /// The case's own overrides (after the sweep's `--set`).
    pub overrides: Vec<String>,
    /// Its typed axes (recorded in its case file).
    pub axes: CaseAxes,
    /// Its continuation chain (same model, start, `m`, `a`).
    pub chain: usize,
    /// The validated scene the case runs.
    pub scene: Scene,
    /// Vertex count, for scheduling the biggest cases first.
    pub vertices: usize,
}

/// The sweep header stored in every case file and in `results.json`: the
/// definition without the case list. Its canonical JSON (without
/// `fingerprint`) and the case list are what the fingerprint hashes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepHeader {
    /// `<scene name>-<grid>`.
    pub name: String,
    /// The base scene's name.
    pub scene: String,
    /// The base scene after the sweep's `--set` overrides, as resolved.
    pub base_scene: Scene,
    pub base_overrides: Vec<String>,
    /// The named grid, or the custom axes' name.
    pub grid: String,
    /// `paper`, `fine`, `both`, or `custom` (custom axes).
    pub resolution: String,
    /// Row gaps `m`.
    pub rows: Vec<usize>,
    pub models: Vec<ModelHeader>,
    pub starts: Vec<StartShape>,
    pub continuation: bool,
    pub total_cases: usize,
    pub latcon_version: String,
    /// Custom axes: the `(k, a/π)` pairs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pairs: Option<Vec<(f64, u32)>>,
    /// The deliberately wrong model the sweep ran under (`latcon report
    /// --mutants`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mutant: Option<String>,
    /// `fnv1a64:<16 hex digits>` (absent while it is being computed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fingerprint: Option<String>,
}

/// A model of the header: its name and the overrides that select it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelHeader {
    pub name: SweepModel,
    pub overrides: Vec<String>,
}

/// A validated sweep: base scene, cases and work units.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// `<scene name>-<grid>`, for messages and the default output path.
    pub name: String,
    /// Where the base scene came from (messages only; not fingerprinted).
    pub source: String,
    /// The base scene after the sweep's `--set` overrides.
    pub base: Scene,
    pub options: SweepOptions,
    pub cases: Vec<Case>,
    /// Work units in case order: one case each, or with `--continuation`
    /// one chain each (its cases in ascending `k`). Shards partition units.
    pub units: Vec<Vec<usize>>,
    /// FNV-1a of the canonical definition, `fnv1a64:<16 hex digits>`.
    pub fingerprint: String,
}

/// Slug of `a/π`: `a4pi`.
pub fn a_slug(multiple_of_pi: u32) -> String {
    format!("a{multiple_of_pi}pi")
}

/// Slug of `k` with three significant digits and a two-digit exponent:
/// `1e-03`, `2.15e-01`, `1e+00`.
pub fn k_slug(k: f64) -> String {
    let s = format!("{k:.2e}");
    let (mantissa, exponent) = s.split_once('e').expect("LowerExp has an exponent");
    let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
    let exponent: i32 = exponent.parse().expect("LowerExp exponent is an integer");
    let sign = if exponent < 0 { '-' } else { '+' };
    format!("k{mantissa}e{sign}{:02}", exponent.abs())
}

/// FNV-1a, 64 bit: a hash that is the same on every platform and Rust
/// version (unlike `std`'s `DefaultHasher`).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Scene key paths a case sets; the sweep's own `--set` may not set them.
fn case_key_paths(options: &SweepOptions) -> BTreeSet<&'static str> {
    let mut paths = BTreeSet::new();
    let all = options
        .models
        .iter()
        .map(|v| v.overrides)
        .chain(options.starts.iter().map(|v| v.overrides))
        .flat_map(|o| o.iter().copied())
        .chain(["m=", "a=", "k="]);
    for o in all {
        let name = o.split_once('=').map_or(o, |(n, _)| n);
        if let Some(key) = scene::keys::find_key(name) {
            paths.insert(key.path);
        }
    }
    paths
}

fn dedup<T: PartialEq + Copy>(v: &[T]) -> Vec<T> {
    let mut out: Vec<T> = Vec::new();
    for &x in v {
        if !out.contains(&x) {
            out.push(x);
        }
    }
    out
}

impl Sweep {
    /// Loads the base scene `spec` (built-in name or file), applies the
    /// sweep's `--set` overrides and builds and validates every case.
    ///
    /// # Errors
    /// [`SweepError::BadInput`] for an unknown scene, a bad override, a
    /// `--set` of a key the cases set, an empty axis, or a case whose scene
    /// does not validate (the message names the case).
    pub fn build(spec: &str, options: SweepOptions) -> Result<Sweep, SweepError> {
        let bad = SweepError::BadInput;
        let mut options = options;
        options.models = dedup(&options.models);
        options.starts = dedup(&options.starts);
        if options.models.is_empty() || options.starts.is_empty() {
            return Err(bad("a sweep needs at least one model and one start".into()));
        }
        if let Some(c) = &options.custom {
            let name_ok = !c.name.is_empty()
                && c.name
                    .chars()
                    .all(|ch| ch.is_ascii_lowercase() || ch.is_ascii_digit() || ch == '-');
            if !name_ok {
                return Err(bad(format!(
                    "custom grid name `{}`: use [a-z0-9-]+",
                    c.name
                )));
            }
            if c.pairs.is_empty() || c.rows.is_empty() {
                return Err(bad(format!(
                    "custom grid `{}` needs at least one (k, a) pair and one row count",
                    c.name
                )));
            }
        }
        let (text, source) = scene::load_text(spec).map_err(|e| bad(e.to_string()))?;
        let base = scene::parse(&text, &source, &options.base_overrides)
            .map_err(|e| bad(e.to_string()))?;
        let fixed = case_key_paths(&options);
        for o in &options.base_overrides {
            let name = o.split_once('=').map_or(o.as_str(), |(n, _)| n.trim());
            if let Some(key) = scene::keys::find_key(name) {
                if fixed.contains(key.path) {
                    return Err(bad(format!(
                        "--set {o}: every case of the sweep sets {}; remove it (choose the grid with --grid, --resolution, --models, --starts)",
                        scene::keys::describe(key)
                    )));
                }
            }
        }

        let mut cases = Vec::new();
        let mut chains = 0;
        let mut ids = BTreeSet::new();
        for model in &options.models {
            for start in &options.starts {
                for m in options.rows() {
                    let pairs = options.pairs();
                    let mut a_values: Vec<u32> = pairs.iter().map(|p| p.1).collect();
                    a_values.dedup();
                    for a in a_values {
                        for &(k, _) in pairs.iter().filter(|p| p.1 == a) {
                            let mut overrides: Vec<String> =
                                model.overrides.iter().map(|s| s.to_string()).collect();
                            overrides.extend(start.overrides.iter().map(|s| s.to_string()));
                            overrides.push(format!("m={m}"));
                            overrides.push(format!("a={a}pi"));
                            overrides.push(format!("k={k:e}"));
                            let id = format!(
                                "{}_{}_m{m}_{}_{}",
                                model.name(),
                                start.name(),
                                a_slug(a),
                                k_slug(k)
                            );
                            if !ids.insert(id.clone()) {
                                return Err(SweepError::Failure(format!(
                                    "internal error: two cases of the sweep have the id {id}"
                                )));
                            }
                            let mut all = options.base_overrides.clone();
                            all.extend(overrides.iter().cloned());
                            let scene = scene::parse(&text, &source, &all).map_err(|e| {
                                bad(format!(
                                    "case {id} (model {}, overrides {}): {e}",
                                    model.name(),
                                    overrides.join(" ")
                                ))
                            })?;
                            let a_requested = scene.mesh.aspect_ratio.ok_or_else(|| {
                                bad(format!("case {id}: the scene's mesh has no aspect ratio"))
                            })?;
                            let size = latcon::mesh::StripSize::from_aspect_ratio(
                                a_requested,
                                m,
                                scene.mesh.width,
                            )
                            .map_err(|e| bad(format!("case {id}: {e}")))?;
                            let axes = CaseAxes {
                                model: model.value,
                                start: start.value,
                                m,
                                a_pi: a,
                                a_requested,
                                a: size.aspect_ratio,
                                k,
                            };
                            cases.push(Case {
                                index: cases.len(),
                                id,
                                overrides,
                                axes,
                                chain: chains,
                                scene,
                                vertices: size.per_row * (m + 1),
                            });
                        }
                        chains += 1;
                    }
                }
            }
        }
        let units = if options.continuation {
            let mut units = vec![Vec::new(); chains];
            for c in &cases {
                units[c.chain].push(c.index);
            }
            units
        } else {
            (0..cases.len()).map(|i| vec![i]).collect()
        };
        let mut sweep = Sweep {
            name: format!("{}-{}", base.name, options.grid_name()),
            source,
            base,
            options,
            cases,
            units,
            fingerprint: String::new(),
        };
        // (through a JSON value: its keys are sorted, the canonical form)
        let header = serde_json::to_value(sweep.header_unsigned()).expect("headers serialise");
        let canonical = json!({
            "header": header,
            "cases": sweep.cases.iter().map(|c| json!([c.id, c.overrides])).collect::<Vec<_>>(),
        });
        let bytes = serde_json::to_vec(&canonical).expect("JSON values serialise");
        sweep.fingerprint = format!("fnv1a64:{:016x}", fnv1a64(&bytes));
        Ok(sweep)
    }

    fn header_unsigned(&self) -> SweepHeader {
        let o = &self.options;
        let custom = o.custom.is_some();
        SweepHeader {
            name: self.name.clone(),
            scene: self.base.name.clone(),
            base_scene: self.base.clone(),
            base_overrides: o.base_overrides.clone(),
            grid: o.grid_name().to_string(),
            // (named grids keep their header, and so their fingerprint)
            resolution: if custom {
                "custom".into()
            } else {
                o.resolution.as_str().into()
            },
            rows: o.rows(),
            models: o
                .models
                .iter()
                .map(|m| ModelHeader {
                    name: m.value,
                    overrides: m.overrides.iter().map(|s| s.to_string()).collect(),
                })
                .collect(),
            starts: o.starts.iter().map(|s| s.value).collect(),
            continuation: o.continuation,
            total_cases: self.cases.len(),
            latcon_version: env!("CARGO_PKG_VERSION").to_string(),
            pairs: custom.then(|| o.pairs()),
            // a deliberately wrong model's cases never mix with true ones
            mutant: latcon::mutant::active().map(|m| m.name().to_string()),
            fingerprint: None,
        }
    }

    /// The sweep header stored in every case file and in `results.json`
    /// (the definition without the case list, plus the fingerprint).
    pub fn header(&self) -> SweepHeader {
        SweepHeader {
            fingerprint: Some(self.fingerprint.clone()),
            ..self.header_unsigned()
        }
    }

    /// The case with id `id`.
    pub fn case(&self, id: &str) -> Option<&Case> {
        self.cases.iter().find(|c| c.id == id)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn options(grid: GridChoice, resolution: Resolution) -> SweepOptions {
        SweepOptions {
            grid,
            resolution,
            ..Default::default()
        }
    }

    #[test]
    fn paper_grid_has_37_pairs_with_the_extras_at_pi() {
        let pairs = GridChoice::Paper.pairs();
        assert_eq!(pairs.len(), 37);
        assert_eq!(pairs.iter().filter(|p| p.1 == 1).count(), 9);
        for a in [2, 4, 6, 8] {
            assert_eq!(pairs.iter().filter(|p| p.1 == a).count(), 7, "a = {a}π");
        }
        let at_pi: Vec<f64> = pairs.iter().filter(|p| p.1 == 1).map(|p| p.0).collect();
        assert!(at_pi.windows(2).all(|w| w[0] < w[1]), "{at_pi:?}");
        assert!((at_pi[6] - 0.215_443_469).abs() < 1e-9);
        assert!((at_pi[7] - 0.464_158_883).abs() < 1e-9);
        assert_eq!(at_pi[0], 1e-6);
        assert_eq!(at_pi[8], 1.0);
    }

    #[test]
    fn slugs() {
        assert_eq!(k_slug(1e-3), "k1e-03");
        assert_eq!(k_slug(1e-6), "k1e-06");
        assert_eq!(k_slug(1.0), "k1e+00");
        assert_eq!(k_slug(10f64.powf(-2.0 / 3.0)), "k2.15e-01");
        assert_eq!(k_slug(10f64.powf(-1.0 / 3.0)), "k4.64e-01");
        assert_eq!(k_slug(0.5), "k5e-01");
        assert_eq!(a_slug(4), "a4pi");
    }

    #[test]
    fn fnv_matches_reference_values() {
        // published FNV-1a 64 test vectors
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn paper_sweep_cases_are_unique_safe_and_ordered() {
        let mut o = options(GridChoice::Paper, Resolution::Both);
        o.starts = STARTS.to_vec();
        let s = Sweep::build("mobius", o).unwrap();
        assert_eq!(s.cases.len(), 37 * 2 * 2);
        let ids: BTreeSet<&str> = s.cases.iter().map(|c| c.id.as_str()).collect();
        assert_eq!(ids.len(), s.cases.len());
        for c in &s.cases {
            assert!(
                c.id.chars()
                    .all(|ch| ch.is_ascii_alphanumeric() || "-_.+".contains(ch)),
                "{}",
                c.id
            );
        }
        let c = s
            .case("lattice_sadowsky_m8_a4pi_k1e-03")
            .expect("case exists");
        assert_eq!(
            c.overrides,
            ["model=lattice", "start=sadowsky", "m=8", "a=4pi", "k=1e-3"]
        );
        assert_eq!(c.scene.model.stretchability, 1e-3);
        assert_eq!(c.scene.mesh.rows, Some(8));
        assert_eq!(c.scene.mesh.aspect_ratio, Some(4.0 * std::f64::consts::PI));
        // a = 6π, m = 8: N_l = round(6π√3·4) = 131, 9 rows: 1179 points
        // (the paper's band has 1170)
        let c = s.case("lattice_twisted-annulus_m8_a6pi_k1e-06").unwrap();
        assert_eq!(c.vertices, 131 * 9);
        assert_eq!(
            c.scene.start.shape,
            crate::scene::StartShape::TwistedAnnulus
        );
        // the extra k values parse back to the same float
        let c = s.case("lattice_sadowsky_m16_a1pi_k2.15e-01").unwrap();
        assert_eq!(c.scene.model.stretchability, 10f64.powf(-2.0 / 3.0));
        // indices are positions; without continuation every case is a unit
        assert!(s.cases.iter().enumerate().all(|(i, c)| c.index == i));
        assert_eq!(s.units.len(), s.cases.len());
    }

    /// Catches axes recorded apart from what the case runs: a `k`, `m`,
    /// `a` or start of another case, a model row whose name and overrides
    /// disagree, or a realised `a` computed unlike the mesh builder's.
    #[test]
    fn typed_axes_are_what_each_case_runs() {
        let o = SweepOptions {
            grid: GridChoice::Paper,
            resolution: Resolution::Both,
            models: MODELS.to_vec(),
            starts: STARTS.to_vec(),
            ..Default::default()
        };
        let s = Sweep::build("mobius", o).unwrap();
        assert_eq!(s.cases.len(), 37 * 2 * 2 * 3);
        for c in &s.cases {
            let (x, sc) = (&c.axes, &c.scene);
            assert_eq!(x.k.to_bits(), sc.model.stretchability.to_bits(), "{}", c.id);
            assert_eq!(Some(x.m), sc.mesh.rows, "{}", c.id);
            assert_eq!(Some(x.a_requested), sc.mesh.aspect_ratio, "{}", c.id);
            assert_eq!(x.a_requested, x.a_pi as f64 * std::f64::consts::PI);
            assert_eq!(x.start, sc.start.shape, "{}", c.id);
            let moduli = match x.model {
                SweepModel::Lattice => None,
                SweepModel::ContinuumLatticeExact => Some(scene::NamedModuli::LatticeExact),
                SweepModel::ContinuumSi => Some(scene::NamedModuli::Si),
            };
            assert_eq!(
                x.model.is_continuum(),
                sc.model.kind == scene::ModelKind::Continuum
            );
            if let Some(m) = moduli {
                assert_eq!(sc.model.moduli, scene::ModuliChoice::Named(m), "{}", c.id);
            }
            let built = crate::run::mesh::build_mesh(&sc.mesh).unwrap();
            let size = built.strip.unwrap();
            assert_eq!(x.a.to_bits(), size.aspect_ratio.to_bits(), "{}", c.id);
            assert_eq!(c.vertices, built.lattice.n_vertices(), "{}", c.id);
            assert!(c.id.starts_with(&format!(
                "{}_{}_m{}_",
                x.model.as_str(),
                x.start.as_str(),
                x.m
            )));
        }
        // the grid's own numbers, not approximations of them
        let c = s
            .case("continuum-si_twisted-annulus_m16_a1pi_k4.64e-01")
            .unwrap();
        assert_eq!(c.axes.k, 10f64.powf(-1.0 / 3.0));
        for m in MODELS {
            assert_eq!(parse_model(m.name()).unwrap(), *m);
        }
    }

    #[test]
    fn continuation_chains_run_k_ascending() {
        let mut o = options(GridChoice::Paper, Resolution::Paper);
        o.continuation = true;
        o.starts = vec![STARTS[0]];
        let s = Sweep::build("mobius", o).unwrap();
        assert_eq!(s.units.len(), 5, "one chain per a");
        for u in &s.units {
            let ks: Vec<f64> = u
                .iter()
                .map(|&i| s.cases[i].scene.model.stretchability)
                .collect();
            assert!(ks.windows(2).all(|w| w[0] < w[1]), "{ks:?}");
            let a: Vec<_> = u
                .iter()
                .map(|&i| s.cases[i].scene.mesh.aspect_ratio)
                .collect();
            assert!(a.iter().all(|x| *x == a[0]));
        }
        assert_eq!(s.units[0].len(), 9);
    }

    #[test]
    fn fingerprint_is_deterministic_and_tracks_the_definition() {
        let base = options(GridChoice::Quick, Resolution::Paper);
        let f = |o: SweepOptions| Sweep::build("mobius", o).unwrap().fingerprint;
        let f0 = f(base.clone());
        assert_eq!(f0, f(base.clone()));
        assert!(f0.starts_with("fnv1a64:") && f0.len() == 8 + 16, "{f0}");
        let mut o = base.clone();
        o.continuation = true;
        assert_ne!(f(o), f0);
        let mut o = base.clone();
        o.resolution = Resolution::Both;
        assert_ne!(f(o), f0);
        let mut o = base.clone();
        o.starts = vec![STARTS[0]];
        assert_ne!(f(o), f0);
        let mut o = base.clone();
        o.base_overrides = vec!["gtol=1e-10".into()];
        assert_ne!(f(o), f0);
        // listing a start twice is the same sweep
        let mut o = base.clone();
        o.starts = vec![STARTS[0], STARTS[1], STARTS[0]];
        assert_eq!(f(o), f0);
    }

    #[test]
    fn custom_axes_replace_grid_and_resolution() {
        let custom = |pairs: Vec<(f64, u32)>, rows: Vec<usize>| SweepOptions {
            starts: vec![STARTS[0]],
            custom: Some(CustomAxes {
                name: "convergence".into(),
                pairs,
                rows,
            }),
            ..Default::default()
        };
        let s = Sweep::build("mobius", custom(vec![(1e-3, 4), (1e-6, 4)], vec![8, 16, 8])).unwrap();
        let ids: Vec<&str> = s.cases.iter().map(|c| c.id.as_str()).collect();
        assert_eq!(
            ids,
            [
                "lattice_sadowsky_m8_a4pi_k1e-06",
                "lattice_sadowsky_m8_a4pi_k1e-03",
                "lattice_sadowsky_m16_a4pi_k1e-06",
                "lattice_sadowsky_m16_a4pi_k1e-03"
            ]
        );
        assert_eq!(s.name, "mobius-convergence");
        let h = serde_json::to_value(s.header()).unwrap();
        assert_eq!(h["grid"], "convergence");
        assert_eq!(h["resolution"], "custom");
        assert_eq!(h["rows"], json!([8, 16]));
        assert_eq!(h["pairs"], json!([[1e-6, 4], [1e-3, 4]]));
        // the axes are part of the definition
        let other =
            Sweep::build("mobius", custom(vec![(1e-3, 4), (1e-6, 4)], vec![8, 24])).unwrap();
        assert_ne!(other.fingerprint, s.fingerprint);
        // a named grid's header has no custom keys
        let q = Sweep::build("mobius", options(GridChoice::Quick, Resolution::Paper)).unwrap();
        let h = serde_json::to_value(q.header()).unwrap();
        assert!(h.get("pairs").is_none());
        assert_eq!(h["resolution"], "paper");
        for bad in [
            custom(vec![], vec![8]),
            custom(vec![(1e-3, 4)], vec![]),
            SweepOptions {
                custom: Some(CustomAxes {
                    name: "Bad Name".into(),
                    pairs: vec![(1e-3, 4)],
                    rows: vec![8],
                }),
                ..Default::default()
            },
        ] {
            assert_eq!(Sweep::build("mobius", bad).unwrap_err().exit_code(), 2);
        }
        // odd m for a Möbius band is rejected by scene validation
        assert_eq!(
            Sweep::build("mobius", custom(vec![(1e-3, 4)], vec![7]))
                .unwrap_err()
                .exit_code(),
            2
        );
    }

    #[test]
    fn continuum_models_name_their_membrane_law() {
        let o = SweepOptions {
            grid: GridChoice::Quick,
            models: MODELS[1..].to_vec(),
            starts: vec![STARTS[0]],
            ..Default::default()
        };
        let s = Sweep::build("mobius", o).unwrap();
        for c in &s.cases {
            assert_eq!(c.scene.model.kind, crate::scene::ModelKind::Continuum);
            assert_eq!(
                c.scene.model.stretching,
                Some(latcon_fem::StretchingLaw::StVenantKirchhoff),
                "{}",
                c.id
            );
        }
    }

    #[test]
    fn bad_definitions_are_bad_input() {
        let mut o = options(GridChoice::Quick, Resolution::Paper);
        o.base_overrides = vec!["k=1e-2".into()];
        let e = Sweep::build("mobius", o).unwrap_err();
        assert!(
            matches!(&e, SweepError::BadInput(m) if m.contains("model.stretchability")),
            "{e}"
        );
        let mut o = options(GridChoice::Quick, Resolution::Paper);
        o.base_overrides = vec!["gtol=-1".into()];
        assert_eq!(Sweep::build("mobius", o).unwrap_err().exit_code(), 2);
        let o = options(GridChoice::Quick, Resolution::Paper);
        assert_eq!(Sweep::build("no-such-scene", o).unwrap_err().exit_code(), 2);
        let mut o = options(GridChoice::Quick, Resolution::Paper);
        o.starts.clear();
        assert_eq!(Sweep::build("mobius", o).unwrap_err().exit_code(), 2);
        assert!(parse_start("flat").unwrap_err().contains("twisted-annulus"));
    }
}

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

mod axes;
mod build;
mod options;
#[cfg(test)]
mod tests;

use serde::{Deserialize, Serialize};

pub use self::axes::{
    axis_value, converged_rows, parse_model, parse_start, AxisName, AxisValue, GridChoice,
    ModelChoice, Resolution, StartChoice, SweepModel, MODELS, PAPER_N_L, STARTS,
};
pub use self::build::{a_slug, fnv1a64, k_slug};
pub use self::options::{CustomAxes, SweepOptions};
use latcon_scene::{Scene, StartShape};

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

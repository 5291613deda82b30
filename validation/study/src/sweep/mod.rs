//! `latcon sweep` and `latcon merge`: many independent runs of one scene
//! over a grid of overrides (docs/design.md §9, §10 "Beyond one machine").
//!
//! A sweep is a base scene plus an ordered list of **cases**; a case is a
//! list of `--set`-style overrides with a stable, file-name-safe id. Each
//! finished case is written atomically to `DIR/cases/<id>.json`, so a
//! killed sweep loses only the cases that were running, a rerun skips what
//! is done, and `--shard i/n` lets a batch engine (a Slurm job array, GNU
//! parallel) spread the cases over machines; `latcon merge` joins the shard
//! directories.
//!
//! Lives here, one job per file:
//! * [`grid`] — sweep definitions: the paper's grid, the reduced default,
//!   the quick test grid; case ids; the sweep fingerprint;
//! * [`shard`] — `--shard i/n` parsing and the partition;
//! * [`record`] — the case-file format, timing split, results.json;
//! * [`runner`] — runs a shard's cases in parallel with progress, skips
//!   finished ones, writes case files;
//! * [`merge`] — `latcon merge`.
//!
//! Determinism: `results.json` holds no timing, so two runs of the same
//! sweep write byte-identical files (the computation is deterministic:
//! assembly scatters in a fixed order). Wall times live under `timing` in
//! each case file and are collected into `timings.json`.

pub mod grid;
pub mod merge;
pub mod record;
pub mod runner;
pub mod shard;

pub use grid::{CustomAxes, GridChoice, ModelChoice, Resolution, StartChoice, Sweep, SweepOptions};
pub use merge::merge;
pub use runner::{run_sweep, RunnerOptions, SweepReport};
pub use shard::Shard;

//! The study's error: [`StudyError`], everything that can fail in a sweep
//! (its definition, its run, `latcon merge`), in reading a case file or a
//! state back, in the study's own computations from the sweeps (shapes,
//! observed orders, branches, figures), in the scaling series' child
//! processes, and in the study run that drives them.
//!
//! Every variant's `Display` is the message the study has always given,
//! byte for byte (the end-to-end tests match on them); the lower error
//! (I/O, serde, scene, mesh, a wrapped [`StudyError`]) is its `source()`,
//! or, where the message is that error's own, passed through.
//! [`StudyError::exit_code`] splits them into bad input (exit 2: nothing
//! was computed or written) and failures (exit 1).

use std::io;
use std::path::PathBuf;
use std::process::ExitStatus;

use latcon::io::OutputError;
use latcon::mesh::StripError;
use latcon::minimise::continuation::ContinuationError;
use latcon_fem::{FemError, StretchingLaw};
use latcon_scene::SceneError;

use crate::convergence::MAX_ORDER;
use crate::sweep::record::CASE_FORMAT;

/// What failed in the study or one of its sweeps.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    // --- a sweep's definition (bad input) -------------------------------
    /// `--models` or `--starts` is empty.
    #[error("a sweep needs at least one model and one start")]
    NoModelOrStart,
    /// A custom grid's name is not `[a-z0-9-]+`.
    #[error("custom grid name `{name}`: use [a-z0-9-]+")]
    CustomGridName { name: String },
    /// A custom grid without `(k, a)` pairs or row counts.
    #[error("custom grid `{name}` needs at least one (k, a) pair and one row count")]
    CustomGridEmpty { name: String },
    /// The base scene could not be loaded, parsed or validated.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// A sweep-wide `--set` of a key every case sets (`key`: the key as
    /// the scene layer describes it).
    #[error(
        "--set {set}: every case of the sweep sets {key}; remove it (choose the grid with --grid, --resolution, --models, --starts)"
    )]
    CaseKeySet { set: String, key: String },
    /// A case's scene does not validate.
    #[error("case {id} (model {model}, overrides {}): {source}", .overrides.join(" "))]
    CaseScene {
        id: String,
        model: &'static str,
        overrides: Vec<String>,
        #[source]
        source: Box<SceneError>,
    },
    /// A case's scene has no aspect ratio to size its strip by.
    #[error("case {id}: the scene's mesh has no aspect ratio")]
    CaseNoAspectRatio { id: String },
    /// A case's strip cannot be sized.
    #[error("case {id}: {source}")]
    CaseStrip {
        id: String,
        #[source]
        source: StripError,
    },
    /// Two cases of one sweep got the same id (a bug, not an input).
    #[error("internal error: two cases of the sweep have the id {id}")]
    DuplicateCaseId { id: String },
    /// `--shard` is not `i/n` with `1 ≤ i ≤ n` (`why`: which part is wrong).
    #[error("`{input}` is not a shard: {why} (expected i/n with 1 ≤ i ≤ n, e.g. 2/4)")]
    Shard { input: String, why: &'static str },
    /// A `--models` or `--starts` entry that is no axis value (`known`:
    /// the names that are).
    #[error("unknown {axis} `{name}`; known: {known}")]
    UnknownAxisValue {
        axis: &'static str,
        name: String,
        known: String,
    },

    // --- a sweep's output directory ------------------------------------
    /// `--out` names something that is not a directory (bad input).
    #[error("--out {path}: exists and is not a directory")]
    OutNotADirectory { path: PathBuf },
    /// `--out` holds a case file (`file`) of another sweep (`found`; bad
    /// input).
    #[error(
        "{file} belongs to another sweep ({}, fingerprint {}); this sweep is {} (fingerprint {}). One directory holds one sweep: use another --out, or remove {dir}",
        .found.name, .found.fingerprint, .sweep.name, .sweep.fingerprint
    )]
    AnotherSweep {
        file: PathBuf,
        found: Box<SweepId>,
        sweep: Box<SweepId>,
        dir: PathBuf,
    },
    /// `--out` holds a case file of an older format (bad input; the
    /// source is [`StudyError::OldCaseFormat`]).
    #[error("{file}: {source} ({dir})")]
    OldCaseFile {
        file: PathBuf,
        dir: PathBuf,
        #[source]
        source: Box<StudyError>,
    },
    /// A directory could not be created.
    #[error("cannot create {path}: {source}")]
    CreateDir {
        path: PathBuf,
        #[source]
        source: io::Error,
    },
    /// The sweep's worker threads could not start.
    #[error("cannot start worker threads: {0}")]
    ThreadPool(#[source] rayon::ThreadPoolBuildError),
    /// Cases ran but their results could not be written (`failures`: one
    /// `<id>: <why>` per case).
    #[error(
        "could not write the results of {} case(s): {}",
        .failures.len(),
        .failures.join("; ")
    )]
    CaseWrites { failures: Vec<String> },
    /// A finished case file could not be read back for `results.json`.
    #[error("reading back {path}: {source}")]
    ReadBack {
        path: PathBuf,
        #[source]
        source: Box<StudyError>,
    },

    // --- files read and written ------------------------------------------
    /// A file or directory could not be read.
    #[error("reading {path}: {source}")]
    Read {
        path: PathBuf,
        #[source]
        source: io::Error,
    },
    /// A file could not be written.
    #[error("writing {path}: {source}")]
    Write {
        path: PathBuf,
        #[source]
        source: io::Error,
    },
    /// A ParaView collection (`vtk/<chain>.pvd`) could not be written.
    #[error("{path}: {source}")]
    WriteCollection {
        path: PathBuf,
        #[source]
        source: io::Error,
    },
    /// `timings.json` could not be serialised.
    #[error(transparent)]
    Json(serde_json::Error),
    /// A case's `.vtu` or case file could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A state file's length is no whole number of `f64`s.
    #[error("{path}: length is not a multiple of 8")]
    StateLength { path: PathBuf },
    /// A case file could not be read or parsed (`path`: the file).
    #[error("reading {path}: {source}")]
    ReadCase {
        path: PathBuf,
        #[source]
        source: Box<StudyError>,
    },

    // --- case files (what is wrong inside one) ---------------------------
    /// The file could not be read.
    #[error("cannot read: {0}")]
    CaseUnreadable(#[source] io::Error),
    /// The file is not JSON.
    #[error("not JSON: {0}")]
    CaseNotJson(#[source] serde_json::Error),
    /// A case file of an earlier format (its `format`): never misread.
    #[error(
        "a case file of an older format ({0}; this latcon reads \"{fmt}\", which records each case's typed axes and each energy term's role); it is not read: re-run the sweep into a new directory, or remove the old one",
        fmt = CASE_FORMAT
    )]
    OldCaseFormat(String),
    /// The `format` member is missing or names no case-file format.
    #[error("format is {}, expected \"{fmt}\"", quoted_or_missing(.found), fmt = CASE_FORMAT)]
    CaseFormat { found: Option<String> },
    /// The record's fields do not deserialise (the scene layer's lenient
    /// reader's message).
    #[error("{0}")]
    CaseFields(String),
    /// Status `ok` and no result.
    #[error("status \"ok\" without a result")]
    OkWithoutResult,
    /// Status `error` and a result.
    #[error("status \"error\" with a result")]
    ErrorWithResult,
    /// The sweep header has no fingerprint.
    #[error("field `sweep.fingerprint` missing")]
    NoFingerprint,

    // --- merge -----------------------------------------------------------
    /// `latcon merge` without inputs (bad input).
    #[error("merge needs at least one directory")]
    NoMergeInputs,
    /// An input without `cases/` (bad input).
    #[error("{dir} has no cases/ directory: not the output of `latcon sweep`")]
    NotASweepDir { dir: PathBuf },
    /// Inputs without any case file (bad input).
    #[error("no case files in {}", join_paths(.dirs))]
    NoCaseFiles { dirs: Vec<PathBuf> },
    /// Inputs of different sweeps (bad input): `first` in `first_dir`,
    /// `other` in `dir`.
    #[error(
        "{first_dir} and {dir} hold different sweeps ({}, fingerprint {} vs {}, fingerprint {}); merge only shards of one sweep",
        .first.name, .first.fingerprint, .other.name, .other.fingerprint
    )]
    DifferentSweeps {
        first_dir: PathBuf,
        dir: PathBuf,
        first: Box<SweepId>,
        other: Box<SweepId>,
    },
    /// A case file of an input does not parse.
    #[error("{path}: {source}")]
    CaseFile {
        path: PathBuf,
        #[source]
        source: Box<StudyError>,
    },
    /// A case file whose record names another case than its file name.
    #[error("{path} records case `{id}`, not the one its name says")]
    CaseIdMismatch { path: PathBuf, id: String },
    /// Two inputs hold different results for one case (`at`: the JSON
    /// path of the first difference).
    #[error("case {id} differs between {first} and {second} (first at {at}); remove one of them")]
    CaseDiffers {
        id: String,
        first: PathBuf,
        second: PathBuf,
        at: String,
    },

    // --- the study's computations from the sweeps --------------------------
    /// A case row without the mesh it ran on.
    #[error("{id}: no recorded mesh")]
    NoRecordedMesh { id: String },
    /// The scene layer could not rebuild a case's mesh.
    #[error("{0}")]
    CaseMesh(#[source] latcon_scene::run::RunError),
    /// A state of another size than its mesh.
    #[error("state has {points} points, the mesh {vertices}")]
    StatePoints { points: usize, vertices: usize },
    /// Shape data of a mesh that is no strip.
    #[error("not a strip mesh")]
    NotAStrip,
    /// The run recorded no cross-evaluation with these moduli and law.
    #[error("no recorded {set} evaluation with the {law:?} law")]
    NoCrossEvaluation {
        set: &'static str,
        law: StretchingLaw,
    },
    /// A case's shape data could not be computed.
    #[error("{id}: {source}")]
    CaseShape {
        id: String,
        #[source]
        source: Box<StudyError>,
    },
    /// Observed order: `h` is not strictly decreasing and positive.
    #[error("resolutions are not strictly refining")]
    NotRefining,
    /// Observed order: a value is not finite.
    #[error("non-finite value")]
    NonFiniteValue,
    /// Observed order: two successive values are equal.
    #[error("two resolutions give the same value")]
    SameValue,
    /// Observed order: the differences change sign.
    #[error("differences change sign ({d1:.3e}, {d2:.3e}): oscillating, no order")]
    Oscillating { d1: f64, d2: f64 },
    /// Observed order: the differences do not shrink (`p ≤ 0`).
    #[error("differences do not shrink ({d1:.3e} then {d2:.3e}): order ≤ 0")]
    NotShrinking { d1: f64, d2: f64 },
    /// Observed order above [`MAX_ORDER`].
    #[error("order above {}", MAX_ORDER)]
    OrderTooHigh,
    /// The curvature fields of a figure could not be computed.
    #[error(transparent)]
    Fields(#[from] FemError),
    /// A branch segment could not be followed.
    #[error(transparent)]
    Branch(#[from] ContinuationError),

    // --- the scaling series' child processes ------------------------------
    /// The point's scene could not be written as TOML.
    #[error(transparent)]
    SceneToml(#[from] toml::ser::Error),
    /// The point's scene file could not be written (`path`: the file).
    #[error("{source}")]
    WriteScene {
        path: PathBuf,
        #[source]
        source: io::Error,
    },
    /// A file or directory of a point (`path`) could not be made or read.
    #[error("{path}: {source}")]
    PointIo {
        path: PathBuf,
        #[source]
        source: io::Error,
    },
    /// The `latcon` child process could not be started.
    #[error("{source}")]
    Spawn {
        program: PathBuf,
        #[source]
        source: io::Error,
    },
    /// The `latcon run` child failed (`last_line`: its stderr's last line).
    #[error("latcon run exited with {status}: {last_line}")]
    ChildFailed {
        status: ExitStatus,
        last_line: String,
    },
    /// The child's run record (`path`) does not parse.
    #[error("{source}")]
    RunRecord {
        path: PathBuf,
        #[source]
        source: serde_json::Error,
    },
    /// The child's run record (`path`) has no minimiser record.
    #[error("no minimiser record")]
    NoMinimiserRecord { path: PathBuf },

    // --- the study run ----------------------------------------------------
    /// One of the study's sweeps (`key`) could not be built or run.
    #[error("study sweep {key}: {source}")]
    StudySweep {
        key: String,
        #[source]
        source: Box<StudyError>,
    },
    /// Ctrl-C stopped a study sweep; its finished cases are under `dir`.
    #[error(
        "interrupted in study sweep {key}: {cases} case(s) not finished and not recorded; finished cases are kept under {dir}, rerun the same command to resume"
    )]
    Interrupted {
        key: String,
        cases: usize,
        dir: PathBuf,
    },
}

/// A sweep as the messages name it: its name and its fingerprint.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SweepId {
    pub name: String,
    pub fingerprint: String,
}

impl StudyError {
    /// The process exit code for this error: 2 for bad input (nothing was
    /// computed or written), 1 for a failure while computing or writing.
    pub fn exit_code(&self) -> i32 {
        use StudyError::*;
        match self {
            NoModelOrStart
            | CustomGridName { .. }
            | CustomGridEmpty { .. }
            | Scene(_)
            | CaseKeySet { .. }
            | CaseScene { .. }
            | CaseNoAspectRatio { .. }
            | CaseStrip { .. }
            | Shard { .. }
            | UnknownAxisValue { .. }
            | OutNotADirectory { .. }
            | AnotherSweep { .. }
            | OldCaseFile { .. }
            | NoMergeInputs
            | NotASweepDir { .. }
            | NoCaseFiles { .. }
            | DifferentSweeps { .. } => 2,
            StudySweep { source, .. } => source.exit_code(),
            _ => 1,
        }
    }
}

/// `"<found>"`, or `missing`.
fn quoted_or_missing(found: &Option<String>) -> String {
    found
        .as_ref()
        .map_or("missing".to_string(), |f| format!("\"{f}\""))
}

/// The paths, comma-separated.
fn join_paths(dirs: &[PathBuf]) -> String {
    dirs.iter()
        .map(|d| d.display().to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

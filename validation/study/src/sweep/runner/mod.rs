//! Runs the cases of a sweep (or of one shard) in parallel, skipping those
//! already done, and writes one result file per case.
//!
//! Output directory layout:
//!
//! ```text
//! DIR/cases/<id>.json   one record per finished case (see `record`)
//! DIR/vtk/<id>.vtu      final shapes (with --vtk)
//! DIR/vtk/<chain>.pvd    ParaView collection of a chain in k (with --vtk)
//! DIR/states/<id>.f64   final positions, little-endian f64 (with
//!                       --continuation: the next case of the chain starts
//!                       from them, also after a resume; with --states:
//!                       for every finished case)
//! DIR/results.json      all records, no timings (whole-sweep runs only)
//! DIR/timings.json      every record's timing
//! ```
//!
//! Each file is written atomically (`latcon::io::write_atomic`), the case
//! file last, so its existence means the case is complete. On start a case
//! is **skipped** when its file parses, carries this sweep's fingerprint
//! and the case's overrides, and (with `--vtk`, `--states`) its `.vtu`
//! and state file exist. A file
//! that does not parse is re-run, and the run says so. A case that fails
//! with an error (not mere non-convergence, which is a result) is recorded
//! with `status: "error"` and its message, so a deterministic failure is
//! not retried on every rerun; `--retry-failed` reruns those. Case files
//! of a *different* sweep (another fingerprint) in `DIR/cases` are bad
//! input: one directory holds one sweep.
//!
//! Ctrl-C (the `latcon` binary's handler sets
//! `run::checkpoint::INTERRUPTED`): running cases stop at their next
//! accepted point and are **not** recorded (a stopped minimisation is not a
//! result), no new case starts, results.json is not written, and the
//! report counts them in `interrupted` (exit code 130); a rerun runs them.
//!
//! Parallelism: `jobs` worker threads take work units (a case, or a
//! continuation chain) from a queue ordered biggest first. Each worker runs
//! its case inside its own one-thread rayon pool, so the kernels' rayon
//! loops (and faer) run sequentially within a case. This keeps one case per
//! core and avoids a rayon pitfall: a worker waiting inside a nested
//! parallel loop may steal another worker's whole queue loop and stall its
//! own case behind it.
//!
//! Temp files: a process killed while writing leaves `.<name>.tmp.<pid>.<n>`.
//! On start the runner removes such files whose writer is no longer
//! running on this machine (`/proc/<pid>` absent); in a shard run, where
//! other machines may share the directory and their pids mean nothing
//! here, only those older than an hour.
//!
//! This file: the options, the report, the shared types and [`run_sweep`];
//! [`layout`] the directory layout, temp files and state files, [`resume`]
//! what an existing directory holds and which cases run, [`progress`] the
//! progress display, [`execute`] running a case and a unit.

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use super::grid::Sweep;
use super::record::{self, CaseFile, Status};
use super::shard::Shard;
use crate::StudyError;

mod collections;
mod execute;
mod layout;
mod progress;
mod resume;

use self::execute::run_unit;
use self::layout::remove_stale_temps;
use self::progress::Progress;
use self::resume::{plan_unit, scan};
pub use layout::{case_path, cases_dir, read_state, state_path};

/// How to run a sweep.
#[derive(Debug, Clone)]
pub struct RunnerOptions {
    pub out: PathBuf,
    pub shard: Shard,
    /// Rerun cases recorded with `status: "error"`.
    pub retry_failed: bool,
    /// No progress bars and no per-case lines (the summary is still
    /// returned).
    pub quiet: bool,
    /// Write `DIR/vtk/<id>.vtu` for every case.
    pub vtk: bool,
    /// Write `DIR/states/<id>.f64` (final positions) for every finished
    /// case, not only in continuation sweeps (analyses that need the
    /// shapes, e.g. the Möbius study, read them back with [`read_state`]).
    pub states: bool,
    /// Record the lowest `N` Hessian modes of every final state in its case
    /// file (`measurements.modes`: Morse index, conditioning); an
    /// eigensolver failure is recorded there, not as a case error.
    pub modes: Option<usize>,
    /// Worker threads (cases run at once), at least 1.
    pub jobs: usize,
}

/// What a sweep run did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SweepReport {
    /// Cases in the selected shard.
    pub selected: usize,
    /// Cases run now (to a recorded result or error).
    pub ran: usize,
    /// Of those, how many ended with an error.
    pub failed: usize,
    /// Cases skipped because their result exists.
    pub skipped: usize,
    /// Of those, how many are recorded errors (rerun with --retry-failed).
    pub skipped_errors: usize,
    /// Why cases with an existing file were re-run.
    pub notes: Vec<String>,
    /// Stale temp files removed on start.
    pub removed_temps: usize,
    /// Whether results.json was (re)built (whole-sweep runs).
    pub results_written: bool,
    /// Cases that were to run but did not finish because of Ctrl-C: those
    /// running were stopped and not recorded, the rest not started; a rerun
    /// runs them. results.json is not written then.
    pub interrupted: usize,
    /// Seconds.
    pub elapsed: f64,
}

impl SweepReport {
    /// The exit code: 130 if interrupted, 1 if any case of the selection
    /// has status error (now or recorded), else 0.
    pub fn exit_code(&self) -> i32 {
        if self.interrupted > 0 {
            130
        } else if self.failed + self.skipped_errors > 0 {
            1
        } else {
            0
        }
    }

    /// One line for the terminal.
    pub fn summary_text(&self, sweep: &Sweep, options: &RunnerOptions) -> String {
        let scope = if options.shard.is_all() {
            String::new()
        } else {
            format!(" (shard {})", options.shard)
        };
        let mut s = format!(
            "sweep {}{scope}: {} cases, {} ran ({} failed), {} skipped (already done",
            sweep.name, self.selected, self.ran, self.failed, self.skipped
        );
        if self.skipped_errors > 0 {
            s += &format!(
                "; {} recorded as errors, --retry-failed reruns them",
                self.skipped_errors
            );
        }
        s += &format!("), {:.1} s", self.elapsed);
        if self.interrupted > 0 {
            s += &format!(
                "; interrupted: {} case(s) not finished and not recorded, rerun the same command to resume",
                self.interrupted
            );
        } else if self.results_written {
            s += &format!("; wrote {}", options.out.join("results.json").display());
        } else if !options.shard.is_all() {
            s += "; results.json is written by a whole-sweep run or `latcon merge`";
        }
        s
    }
}

/// What to do with one case.
#[derive(Debug, Clone, PartialEq)]
enum Plan {
    Skip(Status),
    Run,
}

/// An existing case file, as found on start.
enum Existing {
    Parsed(Box<CaseFile>),
    Broken(String),
}

/// Shared state of the workers.
struct Ctx<'a> {
    sweep: &'a Sweep,
    options: &'a RunnerOptions,
    progress: Progress,
    failures: Mutex<Vec<String>>,
    errors: AtomicUsize,
    /// Cases finished by Ctrl-C (not recorded).
    interrupted: AtomicUsize,
}

/// Whether Ctrl-C asked everything to stop.
fn interrupt_requested() -> bool {
    latcon_scene::run::checkpoint::INTERRUPTED.load(Ordering::Relaxed)
}

/// Where a case to run starts from.
enum Initial {
    /// The scene's `[start]`.
    Scene,
    /// The previous case's final positions.
    Continue { from: String, x: Vec<f64> },
    /// The previous case has no usable final shape.
    Unavailable { from: String, why: String },
}

/// Runs `sweep` (the shard `options.shard` of it) into `options.out`.
///
/// # Errors
/// Bad input ([`StudyError::exit_code`] 2) if the output directory is
/// unusable or holds another sweep's case files (nothing is written then);
/// a failure (exit code 1) if a result could not be written or the thread
/// pool could not start. Case errors are not errors of the sweep: they are
/// recorded, counted in the report, and give exit code 1 there.
pub fn run_sweep(sweep: &Sweep, options: &RunnerOptions) -> Result<SweepReport, StudyError> {
    let t0 = Instant::now();
    let out = &options.out;
    if out.exists() && !out.is_dir() {
        return Err(StudyError::OutNotADirectory { path: out.clone() });
    }
    let existing = scan(out, sweep)?;

    let mut report = SweepReport::default();
    let mut work: Vec<(usize, Vec<Plan>)> = Vec::new();
    for (u, unit) in sweep.units.iter().enumerate() {
        if !options.shard.contains(u) {
            continue;
        }
        let plans = plan_unit(sweep, unit, &existing, options, &mut report.notes);
        report.selected += unit.len();
        for p in &plans {
            match p {
                Plan::Skip(s) => {
                    report.skipped += 1;
                    if *s == Status::Error {
                        report.skipped_errors += 1;
                    }
                }
                Plan::Run => report.ran += 1,
            }
        }
        if plans.contains(&Plan::Run) {
            work.push((u, plans));
        }
    }
    // biggest first (vertices summed over the cases to run), then in order
    let cost = |(u, plans): &(usize, Vec<Plan>)| -> usize {
        sweep.units[*u]
            .iter()
            .zip(plans)
            .filter(|(_, p)| **p == Plan::Run)
            .map(|(&i, _)| sweep.cases[i].vertices)
            .sum()
    };
    work.sort_by(|a, b| cost(b).cmp(&cost(a)).then(a.0.cmp(&b.0)));

    let mk = |d: PathBuf| {
        std::fs::create_dir_all(&d).map_err(|source| StudyError::CreateDir { path: d, source })
    };
    mk(cases_dir(out))?;
    let mut dirs = vec![cases_dir(out)];
    if options.vtk {
        mk(out.join("vtk"))?;
        dirs.push(out.join("vtk"));
    }
    if sweep.options.continuation || options.states {
        mk(out.join("states"))?;
        dirs.push(out.join("states"));
    }
    dirs.push(out.clone());
    report.removed_temps = remove_stale_temps(&dirs, options.shard.is_all());
    for n in &report.notes {
        eprintln!("note: {n}");
    }

    let jobs = options.jobs.max(1).min(work.len().max(1));
    let ctx = Ctx {
        sweep,
        options,
        progress: Progress::new(options.quiet, &sweep.name, report.ran, jobs),
        failures: Mutex::new(Vec::new()),
        errors: AtomicUsize::new(0),
        interrupted: AtomicUsize::new(0),
    };
    let next = AtomicUsize::new(0);
    let pools = (0..jobs)
        .map(|_| rayon::ThreadPoolBuilder::new().num_threads(1).build())
        .collect::<Result<Vec<_>, _>>()
        .map_err(StudyError::ThreadPool)?;
    std::thread::scope(|s| {
        for (w, pool) in pools.iter().enumerate() {
            let (ctx, next, work) = (&ctx, &next, &work);
            s.spawn(move || {
                loop {
                    let j = next.fetch_add(1, Ordering::Relaxed);
                    let Some((u, plans)) = work.get(j) else { break };
                    run_unit(ctx, pool, w, &sweep.units[*u], plans);
                }
                ctx.progress.idle(w);
            });
        }
    });
    ctx.progress.finish();
    report.failed = ctx.errors.load(Ordering::Relaxed);
    report.interrupted = ctx.interrupted.load(Ordering::Relaxed);
    report.ran -= report.interrupted;
    let failures = ctx.failures.into_inner().expect("no poisoning");
    if !failures.is_empty() {
        return Err(StudyError::CaseWrites { failures });
    }

    if options.vtk {
        collections::write_collections(out, sweep)?;
    }
    if options.shard.is_all() && report.interrupted == 0 {
        let mut records = Vec::with_capacity(sweep.cases.len());
        for c in &sweep.cases {
            let path = case_path(out, &c.id);
            let r = record::read_case(&path).map_err(|e| StudyError::ReadBack {
                path: path.clone(),
                source: Box::new(e),
            })?;
            records.push(r);
        }
        record::write_results(out, &records)?;
        report.results_written = true;
    }
    report.elapsed = t0.elapsed().as_secs_f64();
    Ok(report)
}

//! Runs the cases of a sweep (or of one shard) in parallel, skipping those
//! already done, and writes one result file per case.
//!
//! Output directory layout:
//!
//! ```text
//! DIR/cases/<id>.json   one record per finished case (see `record`)
//! DIR/vtk/<id>.vtu      final shapes (with --vtk)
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

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};

use super::grid::{Case, Sweep};
use super::record::{self, CaseFile, InitialShape, Status};
use super::shard::Shard;
use super::SweepError;
use crate::run::summary::{StartMade, StartRecord};
use crate::run::{self, start::Start};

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

pub fn cases_dir(out: &Path) -> PathBuf {
    out.join("cases")
}

pub fn case_path(out: &Path, id: &str) -> PathBuf {
    cases_dir(out).join(format!("{id}.json"))
}

fn vtk_path(out: &Path, id: &str) -> PathBuf {
    out.join("vtk").join(format!("{id}.vtu"))
}

/// `DIR/states/<id>.f64`: a case's final positions.
pub fn state_path(out: &Path, id: &str) -> PathBuf {
    out.join("states").join(format!("{id}.f64"))
}

/// Whether `name` is a temp file of `latcon::io::write_atomic`; its pid.
fn temp_pid(name: &str) -> Option<u32> {
    if !name.starts_with('.') {
        return None;
    }
    let mut parts = name.rsplitn(4, '.');
    let _n: u64 = parts.next()?.parse().ok()?;
    let pid: u32 = parts.next()?.parse().ok()?;
    (parts.next()? == "tmp").then_some(pid)
}

fn process_alive(pid: u32) -> bool {
    if pid == std::process::id() {
        return true;
    }
    if !Path::new("/proc/self").exists() {
        return true; // cannot tell: assume it is
    }
    Path::new("/proc").join(pid.to_string()).exists()
}

/// Removes temp files of dead writers from `dirs` (see the module docs).
fn remove_stale_temps(dirs: &[PathBuf], whole_sweep: bool) -> usize {
    let mut removed = 0;
    for dir in dirs {
        let Ok(entries) = std::fs::read_dir(dir) else {
            continue;
        };
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            let Some(pid) = temp_pid(&name) else { continue };
            let old = e
                .metadata()
                .and_then(|m| m.modified())
                .ok()
                .and_then(|t| t.elapsed().ok())
                .is_some_and(|age| age > Duration::from_secs(3600));
            if !process_alive(pid) && (whole_sweep || old) && std::fs::remove_file(e.path()).is_ok()
            {
                removed += 1;
            }
        }
    }
    removed
}

/// Reads every case file in `DIR/cases`, by file stem.
fn scan(out: &Path, sweep: &Sweep) -> Result<HashMap<String, Existing>, SweepError> {
    let mut found = HashMap::new();
    let dir = cases_dir(out);
    let Ok(entries) = std::fs::read_dir(&dir) else {
        return Ok(found);
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(stem) = name.strip_suffix(".json") else {
            continue;
        };
        if name.starts_with('.') {
            continue;
        }
        let existing = match record::read_case(&e.path()) {
            Ok(c) if c.fingerprint != sweep.fingerprint => {
                return Err(SweepError::BadInput(format!(
                    "{} belongs to another sweep ({}, fingerprint {}); this sweep is {} (fingerprint {}). \
                     One directory holds one sweep: use another --out, or remove {}",
                    e.path().display(),
                    c.header().name,
                    c.fingerprint,
                    sweep.name,
                    sweep.fingerprint,
                    dir.display()
                )))
            }
            Ok(c) if c.id != stem => {
                Existing::Broken(format!("it records case `{}`", c.id))
            }
            Ok(c) => Existing::Parsed(Box::new(c)),
            Err(old @ record::CaseError::OldFormat(_)) => {
                return Err(SweepError::BadInput(format!(
                    "{}: {old} ({})",
                    e.path().display(),
                    dir.display()
                )))
            }
            Err(why) => Existing::Broken(why.to_string()),
        };
        found.insert(stem.to_string(), existing);
    }
    Ok(found)
}

fn plan_case(
    case: &Case,
    existing: Option<&Existing>,
    options: &RunnerOptions,
    notes: &mut Vec<String>,
) -> Plan {
    match existing {
        None => Plan::Run,
        Some(Existing::Broken(why)) => {
            notes.push(format!(
                "re-running {}: its result file does not parse ({why})",
                case.id
            ));
            Plan::Run
        }
        Some(Existing::Parsed(c)) if c.overrides != case.overrides || c.index != case.index => {
            notes.push(format!(
                "re-running {}: its result file records other overrides ({})",
                case.id,
                c.overrides.join(" ")
            ));
            Plan::Run
        }
        Some(Existing::Parsed(c)) => match c.status {
            Status::Error if options.retry_failed => Plan::Run,
            Status::Ok if options.vtk && !vtk_path(&options.out, &case.id).exists() => {
                notes.push(format!("re-running {}: --vtk and no .vtu yet", case.id));
                Plan::Run
            }
            Status::Ok if options.states && !state_path(&options.out, &case.id).exists() => {
                notes.push(format!(
                    "re-running {}: --states and no state file yet",
                    case.id
                ));
                Plan::Run
            }
            s => Plan::Skip(s),
        },
    }
}

/// Decides for every case of `unit` whether it runs. With continuation a
/// skipped case whose successor runs must have its final state on disk;
/// otherwise it runs again (deterministically, to the same result).
fn plan_unit(
    sweep: &Sweep,
    unit: &[usize],
    existing: &HashMap<String, Existing>,
    options: &RunnerOptions,
    notes: &mut Vec<String>,
) -> Vec<Plan> {
    let mut plans: Vec<Plan> = unit
        .iter()
        .map(|&i| {
            let c = &sweep.cases[i];
            plan_case(c, existing.get(&c.id), options, notes)
        })
        .collect();
    if sweep.options.continuation {
        for j in (1..unit.len()).rev() {
            let prev = &sweep.cases[unit[j - 1]];
            // (a recorded error stays one: its successor records that it
            // could not start)
            if plans[j] == Plan::Run
                && plans[j - 1] == Plan::Skip(Status::Ok)
                && !state_path(&options.out, &prev.id).exists()
            {
                notes.push(format!(
                    "re-running {}: {} continues from its final shape, which is not on disk",
                    prev.id, sweep.cases[unit[j]].id
                ));
                plans[j - 1] = Plan::Run;
            }
        }
    }
    plans
}

/// Progress display: one bar for the cases, one line per busy worker.
struct Progress {
    multi: MultiProgress,
    main: ProgressBar,
    workers: Vec<ProgressBar>,
    quiet: bool,
    done: AtomicUsize,
    total: usize,
}

impl Progress {
    fn new(quiet: bool, name: &str, total: usize, jobs: usize) -> Self {
        let target = if quiet {
            ProgressDrawTarget::hidden()
        } else {
            ProgressDrawTarget::stderr()
        };
        let multi = MultiProgress::with_draw_target(target);
        let main = multi.add(ProgressBar::new(total as u64));
        main.set_style(
            ProgressStyle::with_template(
                "{prefix} [{elapsed_precise}] {wide_bar} {pos}/{len} cases, ETA {eta}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        main.set_prefix(name.to_string());
        let workers = (0..jobs)
            .map(|_| {
                let b = multi.add(ProgressBar::new_spinner());
                b.set_style(
                    ProgressStyle::with_template("  {spinner} {msg} [{elapsed}]")
                        .unwrap_or_else(|_| ProgressStyle::default_spinner()),
                );
                b
            })
            .collect::<Vec<_>>();
        if !multi.is_hidden() {
            main.enable_steady_tick(Duration::from_millis(200));
            for w in &workers {
                w.enable_steady_tick(Duration::from_millis(120));
            }
        }
        Self {
            multi,
            main,
            workers,
            quiet,
            done: AtomicUsize::new(0),
            total,
        }
    }

    fn started(&self, worker: usize, id: &str) {
        let b = &self.workers[worker];
        b.reset_elapsed();
        b.set_message(id.to_string());
    }

    /// Counts a finished case and prints its line (unless quiet).
    fn finished(&self, line: &str) {
        let n = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        self.main.inc(1);
        if !self.quiet {
            let line = format!("[{n}/{}] {line}", self.total);
            self.multi.suspend(|| println!("{line}"));
        }
    }

    fn idle(&self, worker: usize) {
        self.workers[worker].finish_and_clear();
    }

    fn finish(&self) {
        for w in &self.workers {
            w.finish_and_clear();
        }
        self.main.finish_and_clear();
    }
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
    crate::run::checkpoint::INTERRUPTED.load(Ordering::Relaxed)
}

fn write_state(path: &Path, x: &[f64]) -> Result<(), String> {
    let bytes: Vec<u8> = x.iter().flat_map(|v| v.to_le_bytes()).collect();
    latcon::io::write_atomic(path, &bytes).map_err(|e| format!("writing {}: {e}", path.display()))
}

/// Reads a state file (raw little-endian f64) written by the runner.
pub fn read_state(path: &Path) -> Result<Vec<f64>, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("reading {}: {e}", path.display()))?;
    if bytes.len() % 8 != 0 {
        return Err(format!("{}: length is not a multiple of 8", path.display()));
    }
    Ok(bytes
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
        .collect())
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

/// Runs one case; returns its final positions on success.
fn run_case(
    ctx: &Ctx,
    pool: &rayon::ThreadPool,
    case: &Case,
    initial: Initial,
) -> Option<Vec<f64>> {
    let t0 = Instant::now();
    let out = &ctx.options.out;
    let source = format!("{} case {}", ctx.sweep.source, case.id);
    let (initial_shape, start) = match initial {
        Initial::Scene => (
            InitialShape::SceneStart {
                shape: case.scene.start.shape,
            },
            Ok(None),
        ),
        Initial::Continue { from, x } => (
            InitialShape::Continuation { from: from.clone() },
            Ok(Some(Start {
                x,
                info: StartRecord {
                    from: Some(from),
                    ..StartRecord::new(StartMade::Continuation)
                },
            })),
        ),
        Initial::Unavailable { from, why } => (
            InitialShape::Continuation { from: from.clone() },
            Err(format!("continuation from {from}: {why}; not run")),
        ),
    };
    let outcome = start.and_then(|start| {
        crate::panics::catch(|| {
            pool.install(|| run::run_scene_from(&case.scene, &source, start, false))
        })
    });
    // a run stopped by Ctrl-C is not a result: record nothing, so a rerun
    // runs the case again
    let stopped = |o: &run::RunOutcome| {
        o.minimiser
            .as_ref()
            .is_some_and(|r| r.stop == latcon::minimise::StopReason::Interrupted)
    };
    if outcome.as_ref().is_ok_and(stopped) || (outcome.is_err() && interrupt_requested()) {
        ctx.interrupted.fetch_add(1, Ordering::Relaxed);
        ctx.progress.finished(&format!(
            "{}: interrupted, not recorded (a rerun runs it)",
            case.id
        ));
        return None;
    }
    let written = match &outcome {
        Ok(o) => {
            let mut w = Ok(());
            if ctx.options.vtk {
                let fields = run::fields::point_fields(&o.mesh.lattice, &o.model, &o.x);
                let points: Vec<[f64; 3]> = o.x.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
                w = latcon::io::write_vtu(
                    vtk_path(out, &case.id),
                    &points,
                    o.mesh.lattice.mesh.faces(),
                    &fields,
                )
                .map_err(|e| e.to_string());
            }
            if w.is_ok() && (ctx.sweep.options.continuation || ctx.options.states) {
                w = write_state(&state_path(out, &case.id), &o.x);
            }
            w.and_then(|()| {
                let r = record::ok_record(ctx.sweep, case, o, &initial_shape);
                latcon::io::write_json_atomic(case_path(out, &case.id), &r)
                    .map_err(|e| e.to_string())
            })
        }
        Err(e) => {
            let r = record::error_record(
                ctx.sweep,
                case,
                &initial_shape,
                e,
                t0.elapsed().as_secs_f64(),
            );
            latcon::io::write_json_atomic(case_path(out, &case.id), &r).map_err(|e| e.to_string())
        }
    };
    let line = match (&outcome, &written) {
        (_, Err(w)) => {
            ctx.failures
                .lock()
                .expect("no poisoning")
                .push(format!("{}: {w}", case.id));
            format!("{}: could not write its result: {w}", case.id)
        }
        (Ok(o), Ok(())) => {
            let (stop, iterations) = o
                .minimiser
                .as_ref()
                .map_or(("none", 0), |r| (r.stop.as_str(), r.iterations));
            let crossing = match o.measurements.self_intersections {
                0 => String::new(),
                n => format!(", self-intersecting ({n} face pairs)"),
            };
            format!(
                "{}: {stop} after {iterations} iterations, Ψ = {:.6e}{crossing}, {:.2} s",
                case.id, o.final_energies.lattice.psi, o.wall_time
            )
        }
        (Err(e), Ok(())) => format!("{}: error: {e}", case.id),
    };
    if outcome.is_err() {
        ctx.errors.fetch_add(1, Ordering::Relaxed);
    }
    ctx.progress.finished(&line);
    match (outcome, written) {
        (Ok(o), Ok(())) => Some(o.x),
        _ => None,
    }
}

/// Runs the planned cases of one unit in order.
fn run_unit(ctx: &Ctx, pool: &rayon::ThreadPool, worker: usize, unit: &[usize], plans: &[Plan]) {
    let out = &ctx.options.out;
    // previous case of the chain: id, whether it has a result, its
    // positions if they are in memory
    let mut prev: Option<(String, bool, Option<Vec<f64>>)> = None;
    for (&i, plan) in unit.iter().zip(plans) {
        let case = &ctx.sweep.cases[i];
        if let Plan::Skip(status) = plan {
            prev = Some((case.id.clone(), *status == Status::Ok, None));
            continue;
        }
        if interrupt_requested() {
            ctx.interrupted.fetch_add(1, Ordering::Relaxed);
            continue;
        }
        ctx.progress.started(worker, &case.id);
        let initial = match prev.take() {
            Some((from, true, x)) if ctx.sweep.options.continuation => {
                let x = match x {
                    Some(x) => Ok(x),
                    None => read_state(&state_path(out, &from)),
                };
                match x {
                    Ok(x) => Initial::Continue { from, x },
                    Err(why) => Initial::Unavailable { from, why },
                }
            }
            Some((from, false, _)) if ctx.sweep.options.continuation => Initial::Unavailable {
                from,
                why: "that case has no result (it failed)".into(),
            },
            _ => Initial::Scene,
        };
        let x = run_case(ctx, pool, case, initial);
        prev = Some((case.id.clone(), x.is_some(), x));
    }
}

/// Runs `sweep` (the shard `options.shard` of it) into `options.out`.
///
/// # Errors
/// [`SweepError::BadInput`] if the output directory is unusable or holds
/// another sweep's case files (nothing is written then);
/// [`SweepError::Failure`] if a result could not be written or the thread
/// pool could not start. Case errors are not errors of the sweep: they are
/// recorded, counted in the report, and give exit code 1 there.
pub fn run_sweep(sweep: &Sweep, options: &RunnerOptions) -> Result<SweepReport, SweepError> {
    let t0 = Instant::now();
    let out = &options.out;
    if out.exists() && !out.is_dir() {
        return Err(SweepError::BadInput(format!(
            "--out {}: exists and is not a directory",
            out.display()
        )));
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
        std::fs::create_dir_all(&d)
            .map_err(|e| SweepError::Failure(format!("cannot create {}: {e}", d.display())))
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
        .map_err(|e| SweepError::Failure(format!("cannot start worker threads: {e}")))?;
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
        return Err(SweepError::Failure(format!(
            "could not write the results of {} case(s): {}",
            failures.len(),
            failures.join("; ")
        )));
    }

    if options.shard.is_all() && report.interrupted == 0 {
        let mut records = Vec::with_capacity(sweep.cases.len());
        for c in &sweep.cases {
            let path = case_path(out, &c.id);
            let r = record::read_case(&path).map_err(|e| {
                SweepError::Failure(format!("reading back {}: {e}", path.display()))
            })?;
            records.push(r);
        }
        record::write_results(out, &records).map_err(SweepError::Failure)?;
        report.results_written = true;
    }
    report.elapsed = t0.elapsed().as_secs_f64();
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temp_names_are_recognised() {
        assert_eq!(temp_pid(".case.json.tmp.1234.7"), Some(1234));
        assert_eq!(temp_pid(".results.json.tmp.99.0"), Some(99));
        assert_eq!(temp_pid("case.json"), None);
        assert_eq!(temp_pid(".case.json"), None);
        assert_eq!(temp_pid(".case.json.tmp.x.0"), None);
        assert_eq!(temp_pid(".case.json.bak.12.0"), None);
    }

    #[test]
    fn states_round_trip_bitwise() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("s.f64");
        let x = vec![0.1, -2.5e-300, f64::MIN_POSITIVE, 1.0 / 3.0, -0.0];
        write_state(&p, &x).unwrap();
        let y = read_state(&p).unwrap();
        assert_eq!(
            x.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            y.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        );
        std::fs::write(&p, [0u8; 7]).unwrap();
        assert!(read_state(&p).is_err());
    }

    #[test]
    fn stale_temps_of_dead_writers_go_live_ones_stay() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path().to_path_buf();
        // pid 4194304 exceeds Linux's pid_max: never a live process
        let dead = d.join(".x.json.tmp.4194304.0");
        let live = d.join(format!(".x.json.tmp.{}.0", std::process::id()));
        let keep = d.join("x.json");
        for p in [&dead, &live, &keep] {
            std::fs::write(p, b"x").unwrap();
        }
        // a shard run keeps young temp files of unknown writers
        assert_eq!(remove_stale_temps(std::slice::from_ref(&d), false), 0);
        assert_eq!(remove_stale_temps(std::slice::from_ref(&d), true), 1);
        assert!(!dead.exists() && live.exists() && keep.exists());
    }
}

//! Runs the study's sweeps (resumable) and loads their case rows:
//! [`mobius_study`], the study's entry point.

use super::cases::{self, CaseRow};
use super::plan::{self, Role, StudySize};
use super::{branches, scaling};
use super::{sweep_jobs, StudyOutput, SweepRun, WallTime};
use crate::sweep::{run_sweep, RunnerOptions, Shard, Sweep, SweepOptions};
use crate::StudyError;
use latcon_report::Block;
use latcon_scene::mutant::Mutant;

use std::path::Path;
use std::time::Instant;

use super::analyse::analyse;

/// Hessian modes recorded per case of the `main` and `failures-*` sweeps:
/// six rigid, the soft sliding mode, and three more.
const STUDY_MODES: usize = 10;

/// How the study runs.
#[derive(Debug, Clone, Copy)]
pub struct StudyOptions<'a> {
    pub size: StudySize,
    /// Draw the sweeps' progress bars and print a line per stage on stderr.
    pub show_progress: bool,
    /// The `latcon` program the scaling series runs as child processes
    /// (`None`: not measured).
    pub latcon_exe: Option<&'a Path>,
    /// The deliberately wrong model every case and claim is built under
    /// (`None`: the true model).
    pub mutant: Option<Mutant>,
}

impl StudyOptions<'_> {
    /// `size` under the true model, quietly, without the scaling series.
    pub fn quiet(size: StudySize) -> Self {
        StudyOptions {
            size,
            show_progress: false,
            latcon_exe: None,
            mutant: None,
        }
    }
}

/// Runs the Möbius study into `out` (sweeps under
/// `out/sweeps/<size>-<sweep>/`; a rerun resumes) and builds its report
/// sections.
///
/// # Errors
/// A sweep that cannot be built or written ([`StudyError::StudySweep`]),
/// an interrupted sweep, or a case file that cannot be read back. Cases
/// that fail or do not converge are results, not errors.
pub fn mobius_study(out: &Path, options: &StudyOptions) -> Result<StudyOutput, StudyError> {
    let StudyOptions {
        size,
        show_progress,
        latcon_exe,
        mutant,
    } = *options;
    let t0 = Instant::now();
    let plan = plan::plan(size);
    let jobs = sweep_jobs();
    let mut runs = Vec::new();
    let mut rows: Vec<CaseRow> = Vec::new();
    for s in &plan.sweeps {
        let sweep = Sweep::build(
            "mobius",
            SweepOptions {
                mutant,
                ..s.options.clone()
            },
        )
        .map_err(|e| StudyError::StudySweep {
            key: s.key.clone(),
            source: Box::new(e),
        })?;
        let dir = out
            .join("sweeps")
            .join(format!("{}-{}", size.as_str(), s.key));
        if show_progress {
            eprintln!(
                "study ({}): sweep {} — {} cases → {}",
                size.as_str(),
                s.key,
                sweep.cases.len(),
                dir.display()
            );
        }
        let options = RunnerOptions {
            out: dir.clone(),
            shard: Shard::ALL,
            retry_failed: false,
            quiet: !show_progress,
            vtk: true,
            states: true,
            // the failure maps set conditioning and the Morse index
            // against each minimiser's outcome (Newton's map is `main`)
            modes: matches!(s.role, Role::Failures | Role::Main).then_some(STUDY_MODES),
            jobs,
        };
        let report = run_sweep(&sweep, &options).map_err(|e| StudyError::StudySweep {
            key: s.key.clone(),
            source: Box::new(e),
        })?;
        if report.interrupted > 0 {
            return Err(StudyError::Interrupted {
                key: s.key.clone(),
                cases: report.interrupted,
                dir,
            });
        }
        let loaded = cases::load_sweep(&sweep, &dir, &s.key)?;
        runs.push(SweepRun {
            key: s.key.clone(),
            role: s.role,
            method: s.method.clone(),
            budget: s.budget,
            dir: dir.display().to_string(),
            fingerprint: sweep.fingerprint.clone(),
            cases: sweep.cases.len(),
            ran: report.ran,
            skipped: report.skipped,
            failed: report.failed + report.skipped_errors,
            elapsed: report.elapsed,
            case_time: loaded
                .iter()
                .map(|r| r.wall_time)
                .filter(|t| t.is_finite())
                .sum(),
        });
        rows.extend(loaded);
    }
    let sweeps_time = t0.elapsed().as_secs_f64();
    let t_scaling = Instant::now();
    let scaling = scaling_series(size, out, show_progress, latcon_exe, mutant);
    let scaling_time = t_scaling.elapsed().as_secs_f64();
    if show_progress {
        eprintln!(
            "study ({}): sweeps done in {sweeps_time:.1} s, scaling series in {scaling_time:.1} s; analysing",
            size.as_str()
        );
    }
    let t_branches = Instant::now();
    let branches = follow_branches(&rows);
    let branches_time = t_branches.elapsed().as_secs_f64();
    if show_progress {
        eprintln!(
            "study ({}): {} branches in k followed in {branches_time:.1} s",
            size.as_str(),
            branches.len()
        );
    }
    let t1 = Instant::now();
    let mut built = analyse(
        &plan,
        &rows,
        &runs,
        scaling,
        (branches, branches_time),
        mutant,
    );
    let analysis_time = t1.elapsed().as_secs_f64();
    built.data.wall_time = Some(WallTime {
        sweeps: sweeps_time,
        scaling: scaling_time,
        branches: branches_time,
        analysis: analysis_time,
        total: t0.elapsed().as_secs_f64(),
    });
    if let Some(s) = built.sections.first_mut() {
        s.blocks.push(Block::KeyValues(vec![
            ("study size".into(), size.as_str().into()),
            ("cases".into(), rows.len().into()),
            (
                "cases run now".into(),
                runs.iter().map(|r| r.ran).sum::<usize>().into(),
            ),
            ("wall time of the sweeps (s)".into(), sweeps_time.into()),
            (
                "wall time of the scaling series (s)".into(),
                scaling_time.into(),
            ),
            (
                "wall time of the branches in k (s)".into(),
                branches_time.into(),
            ),
            ("wall time of the analysis (s)".into(), analysis_time.into()),
        ]));
    }
    Ok(built)
}

/// The branches in k ([`branches::follow_all`]): from the `main` sweep's
/// states at its first `m`, down branches from C14's lattice rows.
fn follow_branches(rows: &[CaseRow]) -> Vec<branches::BandBranch> {
    let main: Vec<&CaseRow> = rows.iter().filter(|r| r.sweep == "main").collect();
    let m0 = main.iter().map(|r| r.m).min().unwrap_or(0);
    let main_m0: Vec<&CaseRow> = main.iter().copied().filter(|r| r.m == m0).collect();
    let c14: Vec<&CaseRow> = rows
        .iter()
        .filter(|r| r.sweep == "main" || r.sweep == "twisted" || r.sweep.starts_with("failures-"))
        .collect();
    branches::follow_all(&main_m0, &c14)
}

/// The scaling series of `size` (one `latcon run` child per point, into
/// `out/scaling/<size>/m<m>/`); not measured under a mutant (a timing is
/// not a check, and the children would run the true model) or without
/// the `latcon` executable (a library caller).
fn scaling_series(
    size: StudySize,
    out: &Path,
    show_progress: bool,
    latcon_exe: Option<&Path>,
    mutant: Option<Mutant>,
) -> scaling::ScalingSeries {
    let plan = scaling::scaling_plan(size);
    let (exe, not_run) = match mutant {
        Some(m) => (
            None,
            format!("not measured under mutant {m}: a timing, not a check"),
        ),
        None => (
            latcon_exe,
            "not measured: no latcon executable given (library use); `latcon report` measures it"
                .to_string(),
        ),
    };
    scaling::measure(
        exe,
        &out.join("scaling").join(size.as_str()),
        &plan,
        &not_run,
        show_progress,
    )
}

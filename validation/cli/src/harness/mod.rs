//! `latcon report`: runs every check and built-in scene and writes the
//! validation report (docs/design.md §9).
//!
//! Lives here: the orchestration — which checks and studies run, in which
//! order, with a progress bar — and the assembly of their sections into one
//! [`Report`], written by the report kit (`index.html`, `report.md`,
//! `results.json`, `charts/*.svg`) next to the VTK files of every run.
//! `results.json` holds the report's own data (every table, check and chart
//! series) plus, under `data`, the raw results of every check and study.
//!
//! Sizes: `--quick` runs reduced checks and the quick Möbius study (≤ 1
//! minute on 2 cores), the default the full checks and the default study
//! (≤ 10 minutes), `--full` the default checks and the study on the paper's
//! whole grid (hours; resumable: the study's sweeps live under
//! `out/sweeps/` and a rerun into the same `out` skips finished cases).

pub mod headline;
pub mod mutants;
pub mod scenes;

use std::path::Path;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use serde_json::json;

use latcon_checks::registry::CheckKind;
use latcon_report::{write_report_with, Report};
use latcon_scene::mutant::Mutant;
use latcon_study::{mobius_study, StudyOptions, StudySize};

/// How big a report to make, and under which model.
#[derive(Debug, Clone, Default)]
pub struct ReportOptions {
    /// Reduced sizes: finishes in about a minute.
    pub quick: bool,
    /// The Möbius study on the paper's whole grid (ignored with `quick`).
    pub full: bool,
    /// No progress bar.
    pub quiet: bool,
    /// Build the whole report under this deliberately wrong model
    /// ([`crate::mutant`]); `None`: the true model.
    pub mutant: Option<Mutant>,
    /// Also rerun every check under each mutant into `out/mutants/<name>/`
    /// and add the section "Can these checks fail?" ([`mutants`]).
    pub mutants: bool,
    /// The `latcon` executable the study's scaling series runs as child
    /// processes (`latcon run …`); `None` (a library caller such as a
    /// test): the series is reported as not measured.
    pub latcon_exe: Option<std::path::PathBuf>,
}

impl ReportOptions {
    fn size(&self) -> StudySize {
        if self.quick {
            StudySize::Quick
        } else if self.full {
            StudySize::Full
        } else {
            StudySize::Default
        }
    }
}

fn load(name: &str) -> Result<latcon_checks::scene::CheckScene, String> {
    latcon_checks::scene::load_check_scene(name, &[])
        .map(|(s, _)| s)
        .map_err(|e| e.to_string())
}

/// A computed report and the raw data that goes under `data` in
/// `results.json`.
pub struct BuiltReport {
    pub report: Report,
    pub data: serde_json::Map<String, serde_json::Value>,
}

fn to_value<T: serde::Serialize>(t: &T) -> Result<serde_json::Value, String> {
    serde_json::to_value(t).map_err(|e| e.to_string())
}

/// Runs everything and writes the report into `out`; returns a summary line.
///
/// With `options.mutants`, first reruns the report under every mutant
/// (each into `out/mutants/<name>/`, written there), then builds the true
/// model's report with the table of which check catches which mutant.
pub fn run_report(out: &Path, options: &ReportOptions) -> Result<String, String> {
    let t0 = Instant::now();
    let mode = options.size().as_str();
    let runs = if options.mutants {
        mutants::run_mutants(out, options)?
    } else {
        Vec::new()
    };
    let mut built = build_report(out, options)?;
    let table = options
        .mutants
        .then(|| mutants::MutantTable::build(&built.report, &runs));
    if let Some(t) = &table {
        if let Some(h) = built
            .report
            .sections
            .first_mut()
            .filter(|s| s.id == "findings")
        {
            h.intro += &format!(
                "\n- Under {} deliberately wrong models: {} ([Can these checks fail?](#{})).",
                t.mutants.len(),
                t.summary_line(),
                latcon_report::model::section_anchor("mutants")
            );
        }
        built.report.sections.push(mutants::section(t));
        built
            .data
            .insert("mutants".into(), to_value(&t.verdicts())?);
        built.data.insert("mutants_detail".into(), to_value(t)?);
    }
    let files = write_built(
        out,
        &built,
        mode,
        t0.elapsed().as_secs_f64(),
        options.mutant,
    )?;
    let summary = built.report.summary();
    for p in &files.problems {
        eprintln!("report: {p}");
    }
    let mutant_note = options
        .mutant
        .map(|m| format!(" under mutant {m}"))
        .unwrap_or_default();
    Ok(format!(
        "report ({mode}){mutant_note}: {} checks (independent facts) — {} hold, {} fail, {} inconclusive; not counted: {} derived, {} informational; {} errata; {} charts{}; {:.1} s → {}",
        summary.checks,
        summary.holds,
        summary.fails,
        summary.inconclusive,
        summary.derived,
        summary.informational,
        summary.errata,
        files.charts.len(),
        table.as_ref().map(|t| format!("; {}", t.summary_line())).unwrap_or_default(),
        t0.elapsed().as_secs_f64(),
        out.display()
    ))
}

/// Writes `built` into `out` (`results.json` once, complete).
fn write_built(
    out: &Path,
    built: &BuiltReport,
    mode: &str,
    wall_time: f64,
    mutant: Option<Mutant>,
) -> Result<latcon_report::ReportFiles, String> {
    let mut extra = serde_json::Map::new();
    extra.insert("data".into(), serde_json::Value::Object(built.data.clone()));
    extra.insert("mode".into(), json!(mode));
    extra.insert("mutant".into(), json!(mutant.map(|m| m.name())));
    extra.insert("wall_time".into(), json!(wall_time));
    write_report_with(out, &built.report, &extra).map_err(|e| e.to_string())
}

/// Computes every check, scene and study of the report (writing the runs'
/// and sweeps' files under `out`), under whatever model is in effect.
pub fn build_report(out: &Path, options: &ReportOptions) -> Result<BuiltReport, String> {
    let quick = options.quick;
    let size = options.size();
    let mode = size.as_str();
    let mut steps: Vec<&str> = CheckKind::ALL.iter().map(|k| k.entry().name).collect();
    steps.extend(["built-in scenes", "Möbius study"]);
    let bar = if options.quiet {
        ProgressBar::hidden()
    } else {
        let b = ProgressBar::new(steps.len() as u64);
        b.set_style(
            ProgressStyle::with_template("{prefix} [{elapsed_precise}] {bar:30} {pos}/{len} {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b.set_prefix(match size {
            StudySize::Quick => "latcon report --quick",
            StudySize::Default => "latcon report",
            StudySize::Full => "latcon report --full",
        });
        b
    };
    let step = |i: usize| {
        bar.set_position(i as u64);
        bar.set_message(steps[i]);
    };
    let mutant = options.mutant;
    let mutant_note = mutant
        .map(|m| format!(", MUTANT {m}: a deliberately wrong model"))
        .unwrap_or_default();
    let mut report = Report::new(
        "latcon validation report",
        format!(
            "latcon {} ({mode} report{mutant_note})",
            env!("CARGO_PKG_VERSION")
        ),
    );
    let mut data = serde_json::Map::new();
    let mut findings = Vec::new();

    // the registered checks, each from its built-in scene
    for (i, kind) in CheckKind::ALL.into_iter().enumerate() {
        step(i);
        let name = kind.entry().name;
        let (run, _) = latcon_checks::registry::run_check_scene(&load(name)?, quick, mutant)
            .map_err(|e| format!("check {name}: {e}"))?;
        report
            .errata
            .extend(latcon_checks::sections::errata(&run.results));
        report.sections.push(run.section);
        findings.extend(run.findings);
        data.insert(name.into(), run.data);
    }
    let n_checks = CheckKind::ALL.len();

    step(n_checks);
    let outcomes = scenes::run_builtin_scenes(out, false, mutant)?;
    report.sections.push(scenes::scenes_section(&outcomes));
    data.insert(
        "scenes".into(),
        serde_json::to_value(outcomes.iter().map(|o| o.summary()).collect::<Vec<_>>())
            .map_err(|e| e.to_string())?,
    );

    step(n_checks + 1);
    // the study's sweeps draw their own progress bars: hide ours meanwhile
    let study_options = StudyOptions {
        size,
        show_progress: !options.quiet,
        latcon_exe: options.latcon_exe.as_deref(),
        mutant,
    };
    let study = bar
        .suspend(|| mobius_study(out, &study_options))
        .map_err(|e| e.to_string())?;
    report.errata.extend(study.errata);
    report.sections.extend(study.sections);
    data.insert(
        "mobius_study".into(),
        serde_json::to_value(&study.data).map_err(|e| e.to_string())?,
    );

    findings.extend(study.findings);
    let opening = headline::headline(&report, &findings);
    report.sections.insert(0, opening);
    report.lead_sections = 1;

    bar.finish_and_clear();
    Ok(BuiltReport { report, data })
}

//! `latcon report`: runs every check and built-in scene and writes the
//! validation report (DESIGN §9).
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

pub mod checks;
pub mod scenes;
pub mod speed;

use std::path::Path;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use serde_json::json;

use crate::checks::{dilatation, graphene, helix, moduli};
use crate::report::{write_report_with, Report};
use crate::scene;
use crate::study::{mobius_study, StudySize};

/// How big a report to make.
#[derive(Debug, Clone, Copy, Default)]
pub struct ReportOptions {
    /// Reduced sizes: finishes in about a minute.
    pub quick: bool,
    /// The Möbius study on the paper's whole grid (ignored with `quick`).
    pub full: bool,
    /// No progress bar.
    pub quiet: bool,
}

fn load(name: &str) -> Result<scene::Scene, String> {
    scene::load(name, &[])
        .map(|(s, _)| s)
        .map_err(|e| e.to_string())
}

/// Runs everything and writes the report into `out`; returns a summary line.
pub fn run_report(out: &Path, options: &ReportOptions) -> Result<String, String> {
    let t0 = Instant::now();
    let quick = options.quick;
    let size = if quick {
        StudySize::Quick
    } else if options.full {
        StudySize::Full
    } else {
        StudySize::Default
    };
    let mode = size.as_str();
    let steps = [
        "moduli",
        "helix",
        "dilatation",
        "graphene",
        "built-in scenes",
        "speed vs accuracy",
        "Möbius study",
        "writing",
    ];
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
    let mut report = Report::new(
        "latcon validation report",
        format!("latcon {} ({mode} report)", env!("CARGO_PKG_VERSION")),
    );
    let mut data = serde_json::Map::new();

    step(0);
    let m = moduli::run_with(&moduli::ModuliParams::from_scene(&load("moduli")?, quick));
    report.errata.extend(checks::errata(&m.results));
    report.sections.push(checks::moduli_section(&m));
    data.insert(
        "moduli".into(),
        serde_json::to_value(&m).map_err(|e| e.to_string())?,
    );

    step(1);
    let h = helix::run_with(&helix::HelixParams::from_scene(&load("helix")?, quick));
    report.errata.extend(checks::errata(&h.results));
    report.sections.push(checks::helix_section(&h));
    data.insert(
        "helix".into(),
        serde_json::to_value(&h).map_err(|e| e.to_string())?,
    );

    step(2);
    let d = dilatation::run_with(&dilatation::DilatationParams::from_scene(
        &load("dilatation")?,
        quick,
    ));
    report.errata.extend(checks::errata(&d.results));
    report.sections.push(checks::dilatation_section(&d));
    data.insert(
        "dilatation".into(),
        serde_json::to_value(&d).map_err(|e| e.to_string())?,
    );

    step(3);
    let g = graphene::run_with(&graphene::GrapheneParams::from_scene(
        &load("graphene")?,
        quick,
    ));
    report.errata.extend(checks::errata(&g.results));
    report.sections.push(checks::graphene_section(&g));
    data.insert(
        "graphene".into(),
        serde_json::to_value(&g).map_err(|e| e.to_string())?,
    );

    step(4);
    let outcomes = scenes::run_builtin_scenes(out, false)?;
    report.sections.push(scenes::scenes_section(&outcomes));
    data.insert(
        "scenes".into(),
        serde_json::Value::Array(outcomes.iter().map(|o| o.summary_json()).collect()),
    );

    step(5);
    let sp = speed::speed_accuracy(quick, false)?;
    report.sections.push(speed::speed_section(&sp));
    data.insert(
        "speed_accuracy".into(),
        serde_json::to_value(&sp).map_err(|e| e.to_string())?,
    );

    step(6);
    // the study's sweeps draw their own progress bars: hide ours meanwhile
    let study = bar.suspend(|| mobius_study(size, out, !options.quiet))?;
    report.errata.extend(study.errata);
    report.sections.extend(study.sections);
    data.insert("mobius_study".into(), study.data);

    step(7);
    // results.json: the report's data plus the raw results of every check,
    // in one write
    let mut extra = serde_json::Map::new();
    extra.insert("data".into(), serde_json::Value::Object(data));
    extra.insert("mode".into(), json!(mode));
    extra.insert("wall_time".into(), json!(t0.elapsed().as_secs_f64()));
    let files = write_report_with(out, &report, &extra).map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    let summary = report.summary();
    for p in &files.problems {
        eprintln!("report: {p}");
    }
    Ok(format!(
        "report ({mode}): {} checks — {} hold, {} fail, {} inconclusive; {} errata; {} charts; {:.1} s → {}",
        summary.checks,
        summary.holds,
        summary.fails,
        summary.inconclusive,
        summary.errata,
        files.charts.len(),
        t0.elapsed().as_secs_f64(),
        out.display()
    ))
}

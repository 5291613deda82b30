//! Runs the Möbius study into a directory and writes a report of its
//! sections there (index.html, report.md, results.json, charts/), plus
//! the study's own data as `study.json`:
//!
//! ```sh
//! cargo run --release -p latcon-validation --example mobius_study -- DIR [quick|default|full]
//! validation/scripts/render-report.sh DIR      # screenshot DIR/screenshot.png
//! ```
//!
//! A rerun into the same DIR resumes the sweeps (finished cases are
//! skipped) and rebuilds the report.

use std::path::PathBuf;

use latcon_validation::report::{write_report, Report};
use latcon_validation::study::{mobius_study, StudySize};

fn main() {
    let mut args = std::env::args().skip(1);
    let dir = PathBuf::from(args.next().unwrap_or_else(|| "mobius-study".into()));
    let size = match args.next().as_deref() {
        None | Some("default") => StudySize::Default,
        Some("quick") => StudySize::Quick,
        Some("full") => StudySize::Full,
        Some(other) => {
            eprintln!("unknown size `{other}` (quick | default | full)");
            std::process::exit(2);
        }
    };
    let t0 = std::time::Instant::now();
    let out = match mobius_study(size, &dir, true) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    };
    let mut report = Report::new(
        format!("latcon Möbius study ({})", size.as_str()),
        format!("latcon {} examples/mobius_study", env!("CARGO_PKG_VERSION")),
    );
    report.errata = out.errata;
    report.sections = out.sections;
    let files = match write_report(&dir, &report) {
        Ok(f) => f,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    };
    if let Err(e) = latcon::io::write_json_atomic(dir.join("study.json"), &out.data) {
        eprintln!("error: writing study.json: {e}");
        std::process::exit(1);
    }
    for p in &files.problems {
        eprintln!("report problem: {p}");
    }
    let s = report.summary();
    println!(
        "study {}: {} claims hold, {} fail, {} inconclusive; {:.1} s; wrote {}",
        size.as_str(),
        s.holds,
        s.fails,
        s.inconclusive,
        t0.elapsed().as_secs_f64(),
        files.html.display()
    );
}

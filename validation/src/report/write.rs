//! [`write_report`]: a [`Report`] into a report directory.
//!
//! ```text
//! <dir>/index.html      self-contained page (charts inlined)
//! <dir>/report.md       GitHub-flavoured Markdown, links charts/
//! <dir>/results.json    every number, as data
//! <dir>/charts/*.svg    one file per chart block
//! ```
//!
//! Every file is written atomically (`latcon::io::write_atomic`); charts
//! first and `index.html` last, so a complete page implies complete files.
//! Other files in `dir` (e.g. VTK output of the runs) are left alone.

use std::io;
use std::path::{Path, PathBuf};

use super::charts::write_chart;
use super::html::{render_charts, render_html};
use super::json::results_json;
use super::markdown::render_markdown;
use super::model::Report;

/// Paths written by [`write_report`] and the report's [`Report::problems`].
#[derive(Debug, Clone)]
pub struct ReportFiles {
    pub html: PathBuf,
    pub markdown: PathBuf,
    pub json: PathBuf,
    pub charts: Vec<PathBuf>,
    pub problems: Vec<String>,
}

/// A write failure, with the path.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {}: {source}", path.display())]
pub struct ReportError {
    pub path: PathBuf,
    #[source]
    pub source: io::Error,
}

fn at(path: &Path) -> impl FnOnce(io::Error) -> ReportError + '_ {
    move |source| ReportError {
        path: path.to_path_buf(),
        source,
    }
}

/// Writes `index.html`, `report.md`, `results.json` and `charts/*.svg`.
pub fn write_report(dir: &Path, report: &Report) -> Result<ReportFiles, ReportError> {
    write_report_with(dir, report, serde_json::Map::new())
}

/// [`write_report`] with `extra` top-level entries in `results.json` (the
/// producer's raw data), written with the rest in one atomic write.
pub fn write_report_with(
    dir: &Path,
    report: &Report,
    extra: serde_json::Map<String, serde_json::Value>,
) -> Result<ReportFiles, ReportError> {
    std::fs::create_dir_all(dir).map_err(at(dir))?;
    let rendered = render_charts(report);
    let mut charts = Vec::new();
    for c in &rendered {
        let path = dir.join(&c.file);
        let parent = path.parent().unwrap_or(dir).to_path_buf();
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        charts.push(write_chart(&parent, &name, &c.svg).map_err(at(&path))?);
    }
    let json = dir.join("results.json");
    let mut results = results_json(report);
    if let Some(obj) = results.as_object_mut() {
        obj.extend(extra);
    }
    latcon::io::write_json_atomic(&json, &results)
        .map_err(|e| io::Error::other(e.to_string()))
        .map_err(at(&json))?;
    let markdown = dir.join("report.md");
    latcon::io::write_atomic(&markdown, render_markdown(report).as_bytes())
        .map_err(at(&markdown))?;
    let html = dir.join("index.html");
    latcon::io::write_atomic(&html, render_html(report, &rendered, Some(dir)).as_bytes())
        .map_err(at(&html))?;
    Ok(ReportFiles {
        html,
        markdown,
        json,
        charts,
        problems: report.problems(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::sample::sample_report;

    #[test]
    fn writes_all_files() {
        let dir = tempfile::tempdir().unwrap();
        let r = sample_report();
        let files = write_report(dir.path(), &r).unwrap();
        assert_eq!(files.charts.len(), r.charts().count());
        for c in &files.charts {
            let svg = std::fs::read_to_string(c).unwrap();
            assert!(svg.starts_with("<svg"), "{}", c.display());
        }
        let html = std::fs::read_to_string(&files.html).unwrap();
        // Charts are inlined: as many <svg> elements as chart files.
        assert_eq!(html.matches("<svg ").count(), files.charts.len());
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&files.json).unwrap()).unwrap();
        assert_eq!(v["format"], "latcon-report");
        assert!(std::fs::read_to_string(&files.markdown)
            .unwrap()
            .contains("charts/field-points.svg"));
        // The sample's flagged chart data show up as problems.
        assert!(
            files.problems.iter().any(|p| p.contains("log y axis")),
            "{:?}",
            files.problems
        );
    }
}

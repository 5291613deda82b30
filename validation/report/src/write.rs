//! [`write_report`]: a [`Report`] into a report directory.
//!
//! ```text
//! <dir>/index.html      self-contained page (charts inlined)
//! <dir>/report.md       GitHub-flavoured Markdown, links charts/
//! <dir>/results.json    every number, as data
//! <dir>/charts/*.svg    one file per chart block
//! ```
//!
//! Every file is written atomically (`latcon::io::write_atomic`) and once;
//! charts first and `index.html` last, so a complete page implies complete
//! files. Extra `results.json` members (a caller's raw data) go into that
//! one write ([`write_report_with`]), never patched in afterwards.
//! Other files in `dir` (e.g. VTK output of the runs) are left alone.

use std::io;
use std::path::{Path, PathBuf};

use super::charts::write_chart;
use super::html::{render_charts, render_html};
use super::json::results_json_with;
use super::markdown::render_markdown;
use super::model::Report;
use crate::error::ReportError;

/// Paths written by [`write_report`] and the report's [`Report::problems`].
#[derive(Debug, Clone)]
pub struct ReportFiles {
    pub html: PathBuf,
    pub markdown: PathBuf,
    pub json: PathBuf,
    pub charts: Vec<PathBuf>,
    pub problems: Vec<String>,
}

fn at(path: &Path) -> impl FnOnce(io::Error) -> ReportError + '_ {
    move |source| ReportError::Write {
        path: path.to_path_buf(),
        source,
    }
}

/// Writes `index.html`, `report.md`, `results.json` and `charts/*.svg`.
pub fn write_report(dir: &Path, report: &Report) -> Result<ReportFiles, ReportError> {
    write_report_with(dir, report, &serde_json::Map::new())
}

/// [`write_report`], with `extra` top-level members in `results.json`
/// ([`results_json_with`]), written in the same single atomic write.
pub fn write_report_with(
    dir: &Path,
    report: &Report,
    extra: &serde_json::Map<String, serde_json::Value>,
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
    latcon::io::write_json_atomic(&json, &results_json_with(report, extra)).map_err(|source| {
        ReportError::WriteJson {
            path: json.clone(),
            source,
        }
    })?;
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
    use crate::sample::sample_report;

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
        // without extra members results.json is the report's own
        assert!(v.get("data").is_none());
        // The sample's flagged chart data show up as problems.
        assert!(
            files.problems.iter().any(|p| p.contains("log y axis")),
            "{:?}",
            files.problems
        );
    }

    #[test]
    fn extra_members_are_in_the_one_write_of_results_json() {
        // latcon report wrote results.json, read it back and rewrote it with
        // `data` added: in between (or if the rewrite failed) the report
        // directory held a complete index.html beside a results.json
        // without its data. Now the one write has everything: the file the
        // kit writes is exactly the report's value plus the extra members.
        let dir = tempfile::tempdir().unwrap();
        let r = sample_report();
        let mut extra = serde_json::Map::new();
        extra.insert("data".into(), serde_json::json!({"moduli": {"mu": 1.25}}));
        extra.insert("mode".into(), serde_json::json!("quick"));
        let files = write_report_with(dir.path(), &r, &extra).unwrap();
        let v: serde_json::Value =
            serde_json::from_slice(&std::fs::read(&files.json).unwrap()).unwrap();
        assert_eq!(v["data"]["moduli"]["mu"], 1.25);
        assert_eq!(v["mode"], "quick");
        assert_eq!(v, results_json_with(&r, &extra));
        assert_eq!(v["format"], "latcon-report");
        // no temp files left behind
        for e in std::fs::read_dir(dir.path()).unwrap() {
            let name = e.unwrap().file_name().into_string().unwrap();
            assert!(!name.contains(".tmp"), "{name}");
        }
    }

    #[test]
    #[should_panic(expected = "reserved")]
    fn extra_members_cannot_replace_the_reports_own() {
        let mut extra = serde_json::Map::new();
        extra.insert("summary".into(), serde_json::json!(0));
        results_json_with(&sample_report(), &extra);
    }
}

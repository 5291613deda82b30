//! The case-file format, its timing split, and `results.json`.
//!
//! A case file `DIR/cases/<id>.json` is one [`CaseRecord`]:
//!
//! ```text
//! format         "latcon-sweep-case/3"
//! sweep          the sweep header (definition, total_cases, fingerprint)
//! id, index      case id and position in the sweep's case list
//! axes           the case's typed axes (model, start, m, a/π, requested
//!                and realised a, k as the grid's number)
//! overrides      the case's own overrides, in order
//! status         "ok" (the run finished, converged or not) | "error"
//! error          the message (status "error"), else null
//! initial_shape  {"kind": "scene-start", "shape": …} or, with
//!                --continuation, {"kind": "continuation", "from": <id>}
//! result         the run's `RunSummary` without `source`, `latcon_version`
//!                (both in the header), the centreline's `arclength` and
//!                every timing field; null on error
//! timing         {"wall_time", "minimiser_wall_time", "history_time"}
//! ```
//!
//! Case files are read back into the same types (through
//! [`latcon_scene::run::lenient`]: non-finite numbers, written as `null`, read
//! back as `NaN`). A file of an older format (`latcon-sweep-case/1`, whose
//! records had no typed axes; `latcon-sweep-case/2`, whose energy terms had
//! no typed role) is refused with [`StudyError::OldCaseFormat`], never misread:
//! re-run the sweep.
//!
//! Everything but `timing` is a deterministic function of the definition,
//! so [`results_json`] (the records sorted by id, without `format`, `sweep`
//! and `timing`, under the header and counts — cases present/missing, ok,
//! converged, error, self-intersecting, by stop reason) is byte-identical
//! across runs; [`timings_json`] collects the timings separately. Both are built
//! from case files read back from disk, by the sweep and by `merge` alike.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};
use serde_json::{json, Value};

use super::grid::{Case, CaseAxes, Sweep, SweepHeader};
use latcon_scene::run::summary::{RunSummary, Timing};
use latcon_scene::run::{lenient, RunOutcome};
use latcon_scene::StartShape;

use crate::StudyError;

/// `format` of a case file.
pub const CASE_FORMAT: &str = "latcon-sweep-case/3";
/// Earlier `format`s of case files, refused with [`StudyError::OldCaseFormat`]:
/// `/1` had no typed axes, `/2` no typed term roles.
pub const OLD_CASE_FORMATS: &[&str] = &["latcon-sweep-case/1", "latcon-sweep-case/2"];
/// `format` of `results.json`.
pub const RESULTS_FORMAT: &str = "latcon-sweep-results/2";
/// `format` of `timings.json`.
pub const TIMINGS_FORMAT: &str = "latcon-sweep-timings/1";

/// How a case's initial shape was made.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum InitialShape {
    /// The scene's `[start]` (after the case's overrides).
    SceneStart { shape: StartShape },
    /// The final shape of the previous case of the chain.
    Continuation { from: String },
}

/// Status of a recorded case.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    Ok,
    Error,
}

/// A case file's content, fields in the order they are written.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CaseRecord {
    pub format: String,
    pub sweep: SweepHeader,
    pub id: String,
    pub index: usize,
    pub axes: CaseAxes,
    pub overrides: Vec<String>,
    pub status: Status,
    pub error: Option<String>,
    pub initial_shape: InitialShape,
    /// The run's record (`None` with status error).
    pub result: Option<RunSummary>,
    pub timing: Timing,
}

/// One entry of `results.json`: a case record without `format`, `sweep`
/// and `timing`.
#[derive(Debug, Serialize)]
struct ResultEntry<'a> {
    id: &'a str,
    index: usize,
    axes: &'a CaseAxes,
    overrides: &'a [String],
    status: Status,
    error: &'a Option<String>,
    initial_shape: &'a InitialShape,
    result: &'a Option<RunSummary>,
}

#[derive(Debug, Serialize)]
struct Results<'a> {
    format: &'static str,
    sweep: Option<&'a SweepHeader>,
    counts: Value,
    cases: Vec<ResultEntry<'a>>,
}

/// The record of a finished run (converged or not).
pub fn ok_record(
    sweep: &Sweep,
    case: &Case,
    outcome: &RunOutcome,
    initial: &InitialShape,
) -> CaseRecord {
    let mut result = outcome.summary();
    let timing = result.take_timing();
    result.source = None;
    result.latcon_version = None;
    if let Some(c) = &mut result.measurements.centreline {
        c.arclength.clear();
    }
    CaseRecord {
        format: CASE_FORMAT.into(),
        sweep: sweep.header(),
        id: case.id.clone(),
        index: case.index,
        axes: case.axes,
        overrides: case.overrides.clone(),
        status: Status::Ok,
        error: None,
        initial_shape: initial.clone(),
        result: Some(result),
        timing,
    }
}

/// The record of a case that failed with an error (not non-convergence).
pub fn error_record(
    sweep: &Sweep,
    case: &Case,
    initial: &InitialShape,
    message: &str,
    wall_time: f64,
) -> CaseRecord {
    CaseRecord {
        format: CASE_FORMAT.into(),
        sweep: sweep.header(),
        id: case.id.clone(),
        index: case.index,
        axes: case.axes,
        overrides: case.overrides.clone(),
        status: Status::Error,
        error: Some(message.to_string()),
        initial_shape: initial.clone(),
        result: None,
        timing: Timing {
            wall_time,
            ..Default::default()
        },
    }
}

/// A parsed case file.
#[derive(Debug, Clone)]
pub struct CaseFile {
    pub id: String,
    pub index: usize,
    pub fingerprint: String,
    pub overrides: Vec<String>,
    pub status: Status,
    /// The typed record.
    pub record: Box<CaseRecord>,
    /// The whole record as parsed (for comparing two runs of a case).
    pub value: Value,
}

impl CaseFile {
    /// The record without `timing`: what must agree between two runs.
    pub fn comparable(&self) -> Value {
        without_timing(&self.value)
    }

    /// The sweep header stored in the record.
    pub fn header(&self) -> &SweepHeader {
        &self.record.sweep
    }
}

/// `value` without its top-level `timing`.
pub fn without_timing(value: &Value) -> Value {
    let mut v = value.clone();
    if let Some(o) = v.as_object_mut() {
        o.remove("timing");
    }
    v
}

/// Parses and checks a case file's bytes.
pub fn parse_case(bytes: &[u8]) -> Result<CaseFile, StudyError> {
    let value: Value = serde_json::from_slice(bytes).map_err(StudyError::CaseNotJson)?;
    match value.get("format").and_then(Value::as_str) {
        Some(CASE_FORMAT) => {}
        Some(old) if OLD_CASE_FORMATS.contains(&old) => {
            return Err(StudyError::OldCaseFormat(old.to_string()))
        }
        other => {
            return Err(StudyError::CaseFormat {
                found: other.map(str::to_string),
            })
        }
    }
    let record: CaseRecord = lenient::from_value(&value).map_err(StudyError::CaseFields)?;
    match (record.status, &record.result) {
        (Status::Ok, None) => return Err(StudyError::OkWithoutResult),
        (Status::Error, Some(_)) => return Err(StudyError::ErrorWithResult),
        _ => {}
    }
    let fingerprint = record
        .sweep
        .fingerprint
        .clone()
        .ok_or(StudyError::NoFingerprint)?;
    Ok(CaseFile {
        id: record.id.clone(),
        index: record.index,
        fingerprint,
        overrides: record.overrides.clone(),
        status: record.status,
        record: Box::new(record),
        value,
    })
}

/// Reads and parses `path`.
pub fn read_case(path: &Path) -> Result<CaseFile, StudyError> {
    let bytes = std::fs::read(path).map_err(StudyError::CaseUnreadable)?;
    parse_case(&bytes)
}

/// `results.json`: the header, counts, and every record sorted by id
/// (without `format`, `sweep`, `timing`). All records must share one
/// fingerprint; `records` must not be empty.
pub fn results_json(records: &[CaseFile]) -> Vec<u8> {
    let mut sorted: Vec<&CaseRecord> = records.iter().map(|r| &*r.record).collect();
    sorted.sort_by(|a, b| a.id.cmp(&b.id));
    let header = sorted.first().map(|r| &r.sweep);
    let total = header.map_or(0, |h| h.total_cases);
    let mut by_stop: BTreeMap<String, usize> = BTreeMap::new();
    let (mut ok, mut error, mut converged, mut intersecting) = (0, 0, 0, 0);
    let cases: Vec<ResultEntry> = sorted
        .iter()
        .map(|r| {
            match &r.result {
                Some(result) => {
                    ok += 1;
                    if result.converged {
                        converged += 1;
                    }
                    if result.measurements.self_intersections > 0 {
                        intersecting += 1;
                    }
                    let stop = result.stop_reason.map_or("none", |s| s.as_str());
                    *by_stop.entry(stop.to_string()).or_default() += 1;
                }
                None => {
                    error += 1;
                    *by_stop.entry("error".into()).or_default() += 1;
                }
            }
            ResultEntry {
                id: &r.id,
                index: r.index,
                axes: &r.axes,
                overrides: &r.overrides,
                status: r.status,
                error: &r.error,
                initial_shape: &r.initial_shape,
                result: &r.result,
            }
        })
        .collect();
    let results = Results {
        format: RESULTS_FORMAT,
        sweep: header,
        counts: json!({
            "total": total,
            "present": sorted.len(),
            "missing": total.saturating_sub(sorted.len()),
            "ok": ok,
            "converged": converged,
            "error": error,
            "self_intersecting": intersecting,
            "by_stop_reason": by_stop,
        }),
        cases,
    };
    latcon::io::to_json_pretty(&results).expect("results serialise")
}

/// `timings.json`: every record's `timing` by case id, and their sum.
pub fn timings_json(records: &[CaseFile]) -> Value {
    let mut cases = BTreeMap::new();
    let mut total = 0.0;
    for r in records {
        let t = &r.record.timing;
        if t.wall_time.is_finite() {
            total += t.wall_time;
        }
        cases.insert(r.id.clone(), t);
    }
    let fingerprint = records
        .first()
        .map(|r| r.fingerprint.clone())
        .unwrap_or_default();
    json!({
        "format": TIMINGS_FORMAT,
        "fingerprint": fingerprint,
        "total_case_wall_time": total,
        "cases": cases,
    })
}

/// Writes `bytes` to `path` atomically unless the file already holds
/// exactly them (a rerun that changes nothing touches nothing).
pub fn write_if_changed(path: &Path, bytes: &[u8]) -> Result<bool, StudyError> {
    if std::fs::read(path).is_ok_and(|old| old == bytes) {
        return Ok(false);
    }
    latcon::io::write_atomic(path, bytes).map_err(|source| StudyError::Write {
        path: path.to_path_buf(),
        source,
    })?;
    Ok(true)
}

/// Writes `dir/results.json` and `dir/timings.json` from `records`.
pub fn write_results(dir: &Path, records: &[CaseFile]) -> Result<(), StudyError> {
    let results = results_json(records);
    let timings = latcon::io::to_json_pretty(&timings_json(records)).map_err(StudyError::Json)?;
    write_if_changed(&dir.join("results.json"), &results)?;
    write_if_changed(&dir.join("timings.json"), &timings)?;
    Ok(())
}

/// A real case record for tests: the quick grid's first lattice case
/// (`m = 4`, `a = π`, `k = 1e-3`), run with Newton, and the record read
/// back from the bytes the runner would write.
#[cfg(test)]
pub mod fixture {
    use std::sync::OnceLock;

    use super::*;
    use crate::sweep::grid::{GridChoice, Resolution, SweepOptions};

    pub struct Fixture {
        pub sweep: Sweep,
        /// The run's full summary (with its timing and source).
        pub summary: RunSummary,
        /// The case file's bytes, as the runner writes them.
        pub bytes: Vec<u8>,
    }

    pub fn fixture() -> &'static Fixture {
        static F: OnceLock<Fixture> = OnceLock::new();
        F.get_or_init(|| {
            let sweep = Sweep::build(
                "mobius",
                SweepOptions {
                    grid: GridChoice::Quick,
                    resolution: Resolution::Paper,
                    ..Default::default()
                },
            )
            .unwrap();
            let case = &sweep.cases[0];
            assert_eq!(case.id, "lattice_sadowsky_m4_a1pi_k1e-03");
            let outcome = latcon_scene::run::run_scene(&case.scene, "test", false).unwrap();
            let initial = InitialShape::SceneStart {
                shape: StartShape::Sadowsky,
            };
            let record = ok_record(&sweep, case, &outcome, &initial);
            Fixture {
                summary: outcome.summary(),
                bytes: latcon::io::to_json_pretty(&record).unwrap(),
                sweep,
            }
        })
    }

    /// The fixture's case record, parsed from its bytes.
    pub fn record() -> CaseRecord {
        *parse_case(&fixture().bytes).unwrap().record
    }

    /// `record` as a parsed case file (through its bytes).
    pub fn file(record: &CaseRecord) -> CaseFile {
        parse_case(&serde_json::to_vec(record).unwrap()).unwrap()
    }
}

#[cfg(test)]
mod tests {
    use super::fixture::{file, fixture, record};
    use super::*;
    use crate::sweep::grid::SweepModel;
    use latcon::minimise::StopReason;

    /// Catches a record that loses or changes anything between the runner
    /// writing it and a reader reading it back (the typed axes, the run's
    /// numbers), or that keeps a timing in its result.
    #[test]
    fn a_case_file_reads_back_to_what_was_written() {
        let f = fixture();
        let r = record();
        assert_eq!(r.format, CASE_FORMAT);
        assert_eq!(r.id, "lattice_sadowsky_m4_a1pi_k1e-03");
        // the axes are the grid's numbers (quick grid: m = 4, a = π, k = 1e-3)
        assert_eq!(r.axes.model, SweepModel::Lattice);
        assert_eq!(r.axes.start, StartShape::Sadowsky);
        assert_eq!((r.axes.m, r.axes.a_pi, r.axes.k), (4, 1, 1e-3));
        assert_eq!(r.axes.a_requested, std::f64::consts::PI);
        assert_eq!(
            r.sweep.fingerprint.as_deref(),
            Some(f.sweep.fingerprint.as_str())
        );
        let res = r.result.as_ref().unwrap();
        // N_l = round(a √3 m / 2) = round(10.88) = 11; a = 2 N_l/(√3 m)
        assert_eq!(res.mesh.per_row, Some(11));
        assert_eq!(r.axes.a, res.mesh.aspect_ratio.unwrap());
        assert!((r.axes.a - 22.0 / (3f64.sqrt() * 4.0)).abs() < 1e-15);
        assert_eq!(res.energies.lattice, f.summary.energies.lattice);
        assert_eq!(res.stop_reason, f.summary.stop_reason);
        assert!(res.wall_time.is_none() && res.source.is_none());
        let m = res.minimiser.as_ref().unwrap();
        assert!(m.wall_time.is_none());
        let h = m.history.as_ref().unwrap();
        assert!(h.len() >= 2 && h.iter().all(|e| e.time.is_none()));
        assert_eq!(r.timing.history_time.len(), h.len());
        assert_eq!(
            r.timing.minimiser_wall_time,
            f.summary.minimiser.as_ref().unwrap().wall_time
        );
        let c = res.measurements.centreline.as_ref().unwrap();
        assert!(c.arclength.is_empty() && c.length > 0.0 && !c.curvature.is_empty());
        // written again, the same bytes
        assert_eq!(latcon::io::to_json_pretty(&r).unwrap(), f.bytes);
    }

    #[test]
    fn results_are_sorted_counted_and_free_of_timing() {
        let with = |id: &str, stop: StopReason, wall: f64, crossings: usize| {
            let mut r = record();
            r.id = id.into();
            r.timing.wall_time = wall;
            let res = r.result.as_mut().unwrap();
            res.stop_reason = Some(stop);
            res.converged = stop.converged();
            res.measurements.self_intersections = crossings;
            file(&r)
        };
        let a = with("b_case", StopReason::ConvergedGradient, 2.0, 0);
        let b = with("a_case", StopReason::MaxIterations, 3.0, 3);
        let bytes = results_json(&[a.clone(), b.clone()]);
        let text = String::from_utf8(bytes.clone()).unwrap();
        let r: Value = serde_json::from_slice(&bytes).unwrap();
        // header first, cases last; an entry starts with its id
        assert!(text.find("\"format\"").unwrap() < text.find("\"counts\"").unwrap());
        assert!(text.find("\"counts\"").unwrap() < text.find("\"cases\"").unwrap());
        assert!(
            text.contains("\"cases\": [\n    {\n      \"id\": \"a_case\""),
            "{text}"
        );
        assert_eq!(r["format"], RESULTS_FORMAT);
        assert_eq!(r["cases"][0]["id"], "a_case");
        assert_eq!(r["cases"][1]["id"], "b_case");
        assert_eq!(r["cases"][0]["axes"]["k"], 1e-3);
        assert!(r["cases"][0].get("timing").is_none());
        assert!(r["cases"][0].get("sweep").is_none());
        // the quick grid with the default models and starts: 12 cases
        assert_eq!(r["counts"]["total"], 12);
        assert_eq!(r["counts"]["present"], 2);
        assert_eq!(r["counts"]["missing"], 10);
        assert_eq!(r["counts"]["converged"], 1);
        assert_eq!(r["counts"]["self_intersecting"], 1);
        assert_eq!(r["counts"]["by_stop_reason"]["max-iterations"], 1);
        // different timings, same results; timings.json sums them
        let a2 = with("b_case", StopReason::ConvergedGradient, 9.0, 0);
        assert_eq!(results_json(&[a2.clone(), b.clone()]), bytes);
        assert_eq!(timings_json(&[a2, b])["total_case_wall_time"], 12.0);
    }

    #[test]
    fn malformed_case_files_are_rejected() {
        let bad = |v: &Value| match parse_case(&serde_json::to_vec(v).unwrap()) {
            Err(e) if !matches!(e, StudyError::OldCaseFormat(_)) => e.to_string(),
            other => panic!("{other:?}"),
        };
        assert!(matches!(
            parse_case(b"{\"format\": \"latcon-sweep-case/3\""),
            Err(StudyError::CaseNotJson(_))
        ));
        assert!(bad(&json!({})).contains("format"));
        let v: Value = serde_json::from_slice(&fixture().bytes).unwrap();
        let mut ok_without_result = v.clone();
        ok_without_result["result"] = Value::Null;
        assert!(bad(&ok_without_result).contains("without a result"));
        let mut no_axes = v.clone();
        no_axes.as_object_mut().unwrap().remove("axes");
        assert!(bad(&no_axes).contains("axes"));
        let mut error = v.clone();
        error["status"] = json!("error");
        error["result"] = Value::Null;
        error["error"] = json!("boom");
        assert_eq!(
            parse_case(&serde_json::to_vec(&error).unwrap())
                .unwrap()
                .status,
            Status::Error
        );
    }

    /// Catches an old case file (no typed axes) read as if it were one of
    /// this format, or skipped as merely broken.
    #[test]
    fn old_format_case_files_are_refused_with_what_to_do() {
        let mut v: Value = serde_json::from_slice(&fixture().bytes).unwrap();
        v["format"] = json!("latcon-sweep-case/1");
        v.as_object_mut().unwrap().remove("axes");
        let e = parse_case(&serde_json::to_vec(&v).unwrap()).unwrap_err();
        assert!(
            matches!(&e, StudyError::OldCaseFormat(f) if f == "latcon-sweep-case/1"),
            "{e:?}"
        );
        let text = e.to_string();
        assert!(
            text.contains("older format") && text.contains("re-run"),
            "{text}"
        );
        // a /2 file (typed axes, but terms without their role) is old too
        let mut v2: Value = serde_json::from_slice(&fixture().bytes).unwrap();
        v2["format"] = json!("latcon-sweep-case/2");
        assert!(matches!(
            parse_case(&serde_json::to_vec(&v2).unwrap()).unwrap_err(),
            StudyError::OldCaseFormat(f) if f == "latcon-sweep-case/2"
        ));
        // an unknown format is no old one
        v["format"] = json!("something-else/7");
        assert!(matches!(
            parse_case(&serde_json::to_vec(&v).unwrap()),
            Err(StudyError::CaseFormat { .. })
        ));
    }
}

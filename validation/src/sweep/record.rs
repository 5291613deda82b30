//! The case-file format, its timing split, and `results.json`.
//!
//! A case file `DIR/cases/<id>.json` is one JSON object:
//!
//! ```text
//! format         "latcon-sweep-case/1"
//! sweep          the sweep header (definition, total_cases, fingerprint)
//! id, index      case id and position in the sweep's case list
//! overrides      the case's own overrides, in order
//! status         "ok" (the run finished, converged or not) | "error"
//! error          the message (status "error"), else null
//! initial_shape  {"kind": "scene-start", "shape": …} or, with
//!                --continuation, {"kind": "continuation", "from": <id>}
//! result         `RunOutcome::summary_json()` without `source`,
//!                `latcon_version` (both in the header), the centreline's
//!                `arclength` and every timing field; null on error
//! timing         {"wall_time", "minimiser_wall_time", "history_time"}
//! ```
//!
//! Everything but `timing` is a deterministic function of the definition,
//! so [`results_json`] (the records sorted by id, without `format`, `sweep`
//! and `timing`, under the header and counts — cases present/missing, ok,
//! converged, error, self-intersecting, by stop reason) is byte-identical
//! across runs; [`timings_json`] collects the timings separately. Both are built
//! from case files read back from disk, by the sweep and by `merge` alike.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Serialize;
use serde_json::{json, Value};

use super::grid::{Case, Sweep};
use crate::run::RunOutcome;

/// `format` of a case file.
pub const CASE_FORMAT: &str = "latcon-sweep-case/1";
/// `format` of `results.json`.
pub const RESULTS_FORMAT: &str = "latcon-sweep-results/1";
/// `format` of `timings.json`.
pub const TIMINGS_FORMAT: &str = "latcon-sweep-timings/1";

/// How a case's initial shape was made.
#[derive(Debug, Clone, PartialEq)]
pub enum InitialShape {
    /// The scene's `[start]` (after the case's overrides).
    SceneStart { shape: String },
    /// The final shape of the previous case of the chain.
    Continuation { from: String },
}

impl InitialShape {
    pub fn to_json(&self) -> Value {
        match self {
            InitialShape::SceneStart { shape } => json!({"kind": "scene-start", "shape": shape}),
            InitialShape::Continuation { from } => json!({"kind": "continuation", "from": from}),
        }
    }
}

/// A case file's content, fields in the order they are written.
#[derive(Debug, Clone, Serialize)]
pub struct CaseRecord {
    pub format: &'static str,
    pub sweep: Value,
    pub id: String,
    pub index: usize,
    pub overrides: Vec<String>,
    pub status: &'static str,
    pub error: Option<String>,
    pub initial_shape: Value,
    pub result: Value,
    pub timing: Value,
}

/// One entry of `results.json`: a case record without `format`, `sweep`
/// and `timing`.
#[derive(Debug, Serialize)]
struct ResultEntry<'a> {
    id: &'a Value,
    index: &'a Value,
    overrides: &'a Value,
    status: &'a Value,
    error: &'a Value,
    initial_shape: &'a Value,
    result: &'a Value,
}

#[derive(Debug, Serialize)]
struct Results<'a> {
    format: &'static str,
    sweep: Value,
    counts: Value,
    cases: Vec<ResultEntry<'a>>,
}

/// Moves every timing field out of a run summary; returns them.
pub fn split_timing(summary: &mut Value) -> Value {
    let wall_time = summary
        .as_object_mut()
        .and_then(|o| o.remove("wall_time"))
        .unwrap_or(Value::Null);
    let mut minimiser_wall_time = Value::Null;
    let mut history_time = Vec::new();
    if let Some(m) = summary.get_mut("minimiser").and_then(Value::as_object_mut) {
        minimiser_wall_time = m.remove("wall_time").unwrap_or(Value::Null);
        if let Some(h) = m.get_mut("history").and_then(Value::as_array_mut) {
            for entry in h {
                if let Some(t) = entry.as_object_mut().and_then(|e| e.remove("time")) {
                    history_time.push(t);
                }
            }
        }
    }
    json!({
        "wall_time": wall_time,
        "minimiser_wall_time": minimiser_wall_time,
        "history_time": history_time,
    })
}

/// The record of a finished run (converged or not).
pub fn ok_record(
    sweep: &Sweep,
    case: &Case,
    outcome: &RunOutcome,
    initial: &InitialShape,
) -> CaseRecord {
    let mut result = outcome.summary_json();
    let timing = split_timing(&mut result);
    if let Some(o) = result.as_object_mut() {
        o.remove("source");
        o.remove("latcon_version");
    }
    if let Some(c) = result
        .pointer_mut("/measurements/centreline")
        .and_then(Value::as_object_mut)
    {
        c.remove("arclength");
    }
    CaseRecord {
        format: CASE_FORMAT,
        sweep: sweep.header(),
        id: case.id.clone(),
        index: case.index,
        overrides: case.overrides.clone(),
        status: "ok",
        error: None,
        initial_shape: initial.to_json(),
        result,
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
        format: CASE_FORMAT,
        sweep: sweep.header(),
        id: case.id.clone(),
        index: case.index,
        overrides: case.overrides.clone(),
        status: "error",
        error: Some(message.to_string()),
        initial_shape: initial.to_json(),
        result: Value::Null,
        timing: json!({"wall_time": wall_time, "minimiser_wall_time": null, "history_time": []}),
    }
}

/// Status of a recorded case.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Ok,
    Error,
}

/// A parsed case file.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseFile {
    pub id: String,
    pub index: usize,
    pub fingerprint: String,
    pub overrides: Vec<String>,
    pub status: Status,
    /// The whole record.
    pub value: Value,
}

impl CaseFile {
    /// The record without `timing`: what must agree between two runs.
    pub fn comparable(&self) -> Value {
        without_timing(&self.value)
    }

    /// The sweep header stored in the record.
    pub fn header(&self) -> &Value {
        &self.value["sweep"]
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
pub fn parse_case(bytes: &[u8]) -> Result<CaseFile, String> {
    let value: Value = serde_json::from_slice(bytes).map_err(|e| format!("not JSON: {e}"))?;
    if value["format"] != CASE_FORMAT {
        return Err(format!(
            "format is {}, expected \"{CASE_FORMAT}\"",
            value["format"]
        ));
    }
    let field = |name: &str| format!("field `{name}` missing or of the wrong type");
    let id = value["id"].as_str().ok_or_else(|| field("id"))?.to_string();
    let index = value["index"].as_u64().ok_or_else(|| field("index"))? as usize;
    let fingerprint = value["sweep"]["fingerprint"]
        .as_str()
        .ok_or_else(|| field("sweep.fingerprint"))?
        .to_string();
    let overrides = value["overrides"]
        .as_array()
        .and_then(|a| a.iter().map(|v| v.as_str().map(String::from)).collect())
        .ok_or_else(|| field("overrides"))?;
    let status = match value["status"].as_str() {
        Some("ok") if value["result"].is_object() => Status::Ok,
        Some("error") => Status::Error,
        _ => return Err(field("status/result")),
    };
    Ok(CaseFile {
        id,
        index,
        fingerprint,
        overrides,
        status,
        value,
    })
}

/// Reads and parses `path`.
pub fn read_case(path: &Path) -> Result<CaseFile, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read: {e}"))?;
    parse_case(&bytes)
}

/// `results.json`: the header, counts, and every record sorted by id
/// (without `format`, `sweep`, `timing`). All records must share one
/// fingerprint; `records` must not be empty.
pub fn results_json(records: &[CaseFile]) -> Vec<u8> {
    let mut sorted: Vec<&CaseFile> = records.iter().collect();
    sorted.sort_by(|a, b| a.id.cmp(&b.id));
    let header = sorted
        .first()
        .map(|r| r.header().clone())
        .unwrap_or(Value::Null);
    let total = header["total_cases"].as_u64().unwrap_or(0) as usize;
    let mut by_stop: BTreeMap<String, usize> = BTreeMap::new();
    let (mut ok, mut error, mut converged, mut intersecting) = (0, 0, 0, 0);
    let cases: Vec<ResultEntry> = sorted
        .iter()
        .map(|r| {
            match r.status {
                Status::Ok => {
                    ok += 1;
                    if r.value["result"]["converged"] == true {
                        converged += 1;
                    }
                    if r.value["result"]["measurements"]["self_intersections"]
                        .as_u64()
                        .is_some_and(|n| n > 0)
                    {
                        intersecting += 1;
                    }
                    let stop = r.value["result"]["stop_reason"]
                        .as_str()
                        .unwrap_or("none")
                        .to_string();
                    *by_stop.entry(stop).or_default() += 1;
                }
                Status::Error => {
                    error += 1;
                    *by_stop.entry("error".into()).or_default() += 1;
                }
            }
            let v = &r.value;
            ResultEntry {
                id: &v["id"],
                index: &v["index"],
                overrides: &v["overrides"],
                status: &v["status"],
                error: &v["error"],
                initial_shape: &v["initial_shape"],
                result: &v["result"],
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
        total += r.value["timing"]["wall_time"].as_f64().unwrap_or(0.0);
        cases.insert(r.id.clone(), r.value["timing"].clone());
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
pub fn write_if_changed(path: &Path, bytes: &[u8]) -> Result<bool, String> {
    if std::fs::read(path).is_ok_and(|old| old == bytes) {
        return Ok(false);
    }
    latcon::io::write_atomic(path, bytes)
        .map_err(|e| format!("writing {}: {e}", path.display()))?;
    Ok(true)
}

/// Writes `dir/results.json` and `dir/timings.json` from `records`.
pub fn write_results(dir: &Path, records: &[CaseFile]) -> Result<(), String> {
    let results = results_json(records);
    let timings = latcon::io::to_json_pretty(&timings_json(records)).map_err(|e| e.to_string())?;
    write_if_changed(&dir.join("results.json"), &results)?;
    write_if_changed(&dir.join("timings.json"), &timings)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(id: &str, stop: &str, wall: f64) -> CaseFile {
        let v = json!({
            "format": CASE_FORMAT,
            "sweep": {"fingerprint": "fnv1a64:0", "total_cases": 3},
            "id": id, "index": 0, "overrides": ["k=1e-3"],
            "status": "ok", "error": null,
            "initial_shape": {"kind": "scene-start", "shape": "sadowsky"},
            "result": {"stop_reason": stop, "converged": stop.starts_with("converged"),
                       "measurements": {"self_intersections": if stop == "max-iterations" { 3 } else { 0 }}},
            "timing": {"wall_time": wall},
        });
        parse_case(&serde_json::to_vec(&v).unwrap()).unwrap()
    }

    #[test]
    fn timing_moves_out_of_the_summary() {
        let mut s = json!({
            "wall_time": 1.5,
            "energies": {"psi": 0.1},
            "minimiser": {"wall_time": 1.0, "iterations": 2,
                "history": [{"iteration": 0, "time": 0.0, "energy": 1.0},
                            {"iteration": 1, "time": 0.5, "energy": 0.5}]},
        });
        let t = split_timing(&mut s);
        assert_eq!(t["wall_time"], 1.5);
        assert_eq!(t["minimiser_wall_time"], 1.0);
        assert_eq!(t["history_time"], json!([0.0, 0.5]));
        assert_eq!(
            s,
            json!({"energies": {"psi": 0.1}, "minimiser": {"iterations": 2,
                "history": [{"iteration": 0, "energy": 1.0}, {"iteration": 1, "energy": 0.5}]}})
        );
    }

    #[test]
    fn results_are_sorted_counted_and_free_of_timing() {
        let a = record("b_case", "converged-gradient", 2.0);
        let b = record("a_case", "max-iterations", 3.0);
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
        assert_eq!(r["cases"][0]["id"], "a_case");
        assert_eq!(r["cases"][1]["id"], "b_case");
        assert!(r["cases"][0].get("timing").is_none());
        assert!(r["cases"][0].get("sweep").is_none());
        assert_eq!(r["counts"]["present"], 2);
        assert_eq!(r["counts"]["missing"], 1);
        assert_eq!(r["counts"]["converged"], 1);
        assert_eq!(r["counts"]["self_intersecting"], 1);
        assert_eq!(r["counts"]["by_stop_reason"]["max-iterations"], 1);
        // different timings, same results; timings.json sums them
        let a2 = record("b_case", "converged-gradient", 9.0);
        assert_eq!(results_json(&[a2.clone(), b.clone()]), bytes);
        assert_eq!(timings_json(&[a2, b])["total_case_wall_time"], 12.0);
    }

    #[test]
    fn malformed_case_files_are_rejected() {
        assert!(parse_case(b"{\"format\": \"latcon-sweep-case/1\"").is_err());
        assert!(parse_case(b"{}").unwrap_err().contains("format"));
        let mut v = record("x", "converged-gradient", 1.0).value;
        v["status"] = json!("ok");
        v["result"] = Value::Null;
        assert!(parse_case(&serde_json::to_vec(&v).unwrap()).is_err());
        v["status"] = json!("error");
        assert_eq!(
            parse_case(&serde_json::to_vec(&v).unwrap()).unwrap().status,
            Status::Error
        );
    }
}

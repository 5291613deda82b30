//! `results.json`: the machine-readable report.
//!
//! One JSON object:
//!
//! ```text
//! { "format": "latcon-report", "version": 1,
//!   "summary":  { counts…, "rows": [ {section, anchor, check, deviation} … ] },
//!   "charts":   [ { "name", "file", "title", "warnings" } … ],
//!   "problems": [ … ],                       // see Report::problems
//!   "report":   { title, generated_by, errata, sections … } }
//! ```
//!
//! plus any top-level members the caller adds ([`results_json_with`]:
//! `latcon report` adds `data`, `mode` and `wall_time`), in the same write.
//!
//! `report` is the serialised [`Report`] itself, so every number shown in a
//! table, check, key–value list or chart (the chart specs hold their data
//! series) is present as a JSON number; non-finite numbers are the strings
//! `"NaN"`, `"inf"`, `"-inf"`. The computed values the renderers add
//! (deviations, counts) are in `summary`. [`read_report`] reads `report`
//! back.

use serde_json::{json, Value};

use super::model::Report;
use crate::error::ReportError;

/// Format name and version written into `results.json`.
pub const FORMAT: &str = "latcon-report";
pub const VERSION: u32 = 1;

/// The members [`results_json`] writes itself; [`results_json_with`]
/// refuses extra members of these names.
pub const RESERVED: [&str; 6] = [
    "format", "version", "summary", "charts", "problems", "report",
];

/// The `results.json` value of `report` with `extra` top-level members
/// (e.g. `data`: raw results the report's tables were made from).
///
/// # Panics
/// If `extra` has a member of a [`RESERVED`] name (a programming error:
/// it would silently replace the report's own).
pub fn results_json_with(report: &Report, extra: &serde_json::Map<String, Value>) -> Value {
    let mut v = results_json(report);
    let obj = v.as_object_mut().expect("results.json is an object");
    for (k, x) in extra {
        assert!(
            !RESERVED.contains(&k.as_str()),
            "results.json member `{k}` is reserved"
        );
        obj.insert(k.clone(), x.clone());
    }
    v
}

/// The `results.json` value of `report`.
pub fn results_json(report: &Report) -> Value {
    let charts: Vec<Value> = report
        .charts()
        .zip(report.chart_files())
        .map(|(c, file)| {
            json!({
                "name": c.name,
                "file": file,
                "title": c.spec.title(),
                "warnings": c.spec.warnings(),
            })
        })
        .collect();
    json!({
        "format": FORMAT,
        "version": VERSION,
        "summary": report.summary(),
        "charts": charts,
        "problems": report.problems(),
        "report": report,
    })
}

/// Reads the report back from a `results.json` value.
pub fn read_report(v: &Value) -> Result<Report, ReportError> {
    if v.get("format").and_then(Value::as_str) != Some(FORMAT) {
        return Err(ReportError::NotAReport);
    }
    let r = v.get("report").ok_or(ReportError::NoReportMember)?;
    Ok(serde_json::from_value(r.clone())?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::charts::ChartSpec;
    use crate::model::{Block, Datum};
    use crate::sample::sample_report;

    /// Every number in a JSON value (numbers, and the non-finite strings).
    fn numbers(v: &Value, out: &mut Vec<f64>) {
        match v {
            Value::Number(n) => out.push(n.as_f64().unwrap()),
            Value::String(s) if s == "NaN" => out.push(f64::NAN),
            Value::String(s) if s == "inf" => out.push(f64::INFINITY),
            Value::String(s) if s == "-inf" => out.push(f64::NEG_INFINITY),
            Value::Array(a) => a.iter().for_each(|x| numbers(x, out)),
            Value::Object(o) => o.values().for_each(|x| numbers(x, out)),
            _ => {}
        }
    }

    fn has(all: &[f64], x: f64) -> bool {
        all.iter().any(|y| (x.is_nan() && y.is_nan()) || *y == x)
    }

    #[test]
    fn every_number_in_tables_and_charts_is_data() {
        let r = sample_report();
        let v = results_json(&r);
        let mut all = Vec::new();
        numbers(&v, &mut all);
        let mut expected = Vec::new();
        for s in &r.sections {
            for b in &s.blocks {
                match b {
                    Block::Table(t) => {
                        expected.extend(t.rows.iter().flatten().filter_map(Datum::as_f64))
                    }
                    Block::KeyValues(kv) => {
                        expected.extend(kv.iter().filter_map(|(_, d)| d.as_f64()))
                    }
                    Block::CheckTable(rows) => {
                        for c in rows {
                            expected.extend(c.expected.as_f64());
                            expected.extend(c.measured.as_f64());
                            if let Some(d) = c.deviation() {
                                expected.push(d.absolute);
                                expected.extend(d.relative);
                            }
                        }
                    }
                    Block::Chart(c) => match &c.spec {
                        ChartSpec::Line(l) => {
                            for s in &l.series {
                                expected.extend(&s.x);
                                expected.extend(&s.y);
                            }
                            expected.extend(l.ref_lines.iter().map(|r| r.y));
                        }
                        ChartSpec::Scatter(sc) => {
                            expected.extend(sc.points.iter().flat_map(|p| [p.x, p.y]))
                        }
                        ChartSpec::Field(f) => {
                            expected.extend(&f.values);
                            expected.extend(f.points.iter().flatten());
                        }
                        ChartSpec::Heatmap(h) => assert!(!h.cells.is_empty()),
                        ChartSpec::Shape(sh) => {
                            expected.extend(&sh.values);
                            expected.extend(sh.points.iter().flatten());
                        }
                    },
                    _ => {}
                }
            }
        }
        assert!(expected.len() > 100);
        assert!(expected.iter().any(|x| x.is_nan()), "sample has a NaN");
        for x in expected {
            assert!(has(&all, x), "{x} missing from results.json");
        }
        assert_eq!(v["summary"]["checks"], 4);
        assert_eq!(v["charts"][0]["file"], "charts/convergence.svg");
        // Heatmap cell text and categories are data too.
        let s = v.to_string();
        assert!(s.contains("\"self-intersecting\""));
    }

    fn same(a: &Value, b: &Value, at: &str) {
        match (a, b) {
            (Value::Number(x), Value::Number(y)) => {
                let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
                assert!(
                    (x - y).abs() <= 4.0 * f64::EPSILON * x.abs().max(y.abs()),
                    "{at}: {x} vs {y}"
                );
            }
            (Value::Array(x), Value::Array(y)) => {
                assert_eq!(x.len(), y.len(), "{at}");
                for (i, (p, q)) in x.iter().zip(y).enumerate() {
                    same(p, q, &format!("{at}[{i}]"));
                }
            }
            (Value::Object(x), Value::Object(y)) => {
                assert_eq!(x.len(), y.len(), "{at}");
                for (k, p) in x {
                    same(p, &y[k], &format!("{at}.{k}"));
                }
            }
            _ => assert_eq!(a, b, "{at}"),
        }
    }

    #[test]
    fn results_round_trip() {
        let r = sample_report();
        let v: Value = serde_json::from_str(&results_json(&r).to_string()).unwrap();
        let back = read_report(&v).unwrap();
        // Compare as JSON values: NaN != NaN, and serde_json's default float
        // parser may be 1 ulp off (its `float_roundtrip` feature is off).
        same(
            &serde_json::to_value(&back).unwrap(),
            &serde_json::to_value(&r).unwrap(),
            "report",
        );
        assert!(read_report(&json!({"format": "x"})).is_err());
    }
}

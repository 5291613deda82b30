//! Where the minimisers fail (deliverable 6): the outcome of every
//! minimiser on every `(k, a)` of the grid, as a categorical heatmap and a
//! table.
//!
//! Lives here: [`Outcome`] and [`outcome`] (a case row → its category),
//! [`FailureMap`] and [`failure_map`] (rows of several minimiser sweeps →
//! cells, counts), [`heatmap`] and [`table`] (its chart and table).
//!
//! Categories, in order of precedence: a recorded `error`; `non-finite`;
//! the run stopped converged — then `saddle` if the Hessian test says so,
//! else `converged, self-intersecting` if the final shape passes through
//! itself (triangle–triangle test), else `converged`; otherwise the stop
//! reason (`max-iterations`, `line-search-failed`, anything else as
//! `other`). The iteration budget is part of the outcome and is stated
//! with the map.

use latcon::minimise::StopReason;
use serde::{Deserialize, Serialize};

use super::cases::{a_label, k_label, CaseRow};
use latcon_report::charts::{Category, HeatCell, Heatmap};
use latcon_report::{Datum, Table};

/// The outcome of one run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Outcome {
    Converged,
    ConvergedSelfIntersecting,
    Saddle,
    MaxIterations,
    LineSearchFailed,
    NonFinite,
    Error,
    Other,
}

impl Outcome {
    pub const ALL: [Outcome; 8] = [
        Outcome::Converged,
        Outcome::ConvergedSelfIntersecting,
        Outcome::Saddle,
        Outcome::MaxIterations,
        Outcome::LineSearchFailed,
        Outcome::NonFinite,
        Outcome::Error,
        Outcome::Other,
    ];

    pub fn label(self) -> &'static str {
        match self {
            Outcome::Converged => "converged",
            Outcome::ConvergedSelfIntersecting => "converged, self-intersecting",
            Outcome::Saddle => "converged to a saddle",
            Outcome::MaxIterations => "max iterations",
            Outcome::LineSearchFailed => "line search failed",
            Outcome::NonFinite => "non-finite",
            Outcome::Error => "error",
            Outcome::Other => "other stop",
        }
    }

    fn colour(self) -> &'static str {
        match self {
            Outcome::Converged => "#2e7d32",
            Outcome::ConvergedSelfIntersecting => "#9ccc65",
            Outcome::Saddle => "#7e57c2",
            Outcome::MaxIterations => "#ffb300",
            Outcome::LineSearchFailed => "#e53935",
            Outcome::NonFinite => "#000000",
            Outcome::Error => "#6d4c41",
            Outcome::Other => "#90a4ae",
        }
    }
}

/// The category of a case (module docs).
pub fn outcome(row: &CaseRow) -> Outcome {
    if row.error.is_some() {
        return Outcome::Error;
    }
    match row.stop {
        Some(StopReason::NonFinite) => Outcome::NonFinite,
        _ if row.converged => {
            if row.stable == Some(false) {
                Outcome::Saddle
            } else if row.self_intersections > 0 {
                Outcome::ConvergedSelfIntersecting
            } else {
                Outcome::Converged
            }
        }
        Some(StopReason::MaxIterations) => Outcome::MaxIterations,
        Some(StopReason::LineSearchFailed) => Outcome::LineSearchFailed,
        _ => Outcome::Other,
    }
}

/// One cell of the map.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Cell {
    pub method: String,
    pub a_pi: u32,
    pub k: f64,
    pub id: String,
    pub outcome: Outcome,
    pub iterations: usize,
    pub wall_time: f64,
    pub gradient_norm: f64,
    pub psi: Option<f64>,
    pub self_intersections: usize,
    /// Morse index of the final state (sweeps with `--modes`).
    #[serde(default)]
    pub morse_index: Option<usize>,
    /// The Morse index is only a lower bound (the eigensolver's slice did
    /// not pass −tolerance).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub morse_lower_bound: bool,
    /// `λ_max/λ_min` over the stiff modes of the final state (the soft
    /// sliding mode set aside).
    #[serde(default)]
    pub condition: Option<f64>,
}

/// The map over methods × `(a, k)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FailureMap {
    pub m: usize,
    pub methods: Vec<String>,
    /// Iteration budget per method (`None`: the scene's default).
    pub budgets: Vec<Option<usize>>,
    pub cells: Vec<Cell>,
    /// `(method, outcome label, count)`.
    pub counts: Vec<(String, String, usize)>,
}

/// Cells from the rows of each method's sweep (all at one `m`).
pub fn failure_map(m: usize, per_method: &[(String, Option<usize>, Vec<&CaseRow>)]) -> FailureMap {
    let mut cells = Vec::new();
    let mut counts = Vec::new();
    for (method, _, rows) in per_method {
        let mut rows: Vec<&&CaseRow> = rows.iter().filter(|r| r.m == m).collect();
        rows.sort_by(|a, b| a.a_pi.cmp(&b.a_pi).then(a.k.total_cmp(&b.k)));
        for r in &rows {
            cells.push(Cell {
                method: method.clone(),
                a_pi: r.a_pi,
                k: r.k,
                id: r.id.clone(),
                outcome: outcome(r),
                iterations: r.iterations,
                wall_time: r.wall_time,
                gradient_norm: r.gradient_norm,
                psi: r.psi(),
                self_intersections: r.self_intersections,
                morse_index: r.modes.as_ref().and_then(|d| d.morse_index),
                morse_lower_bound: r.modes.as_ref().is_some_and(|d| d.morse_is_lower_bound()),
                condition: r.modes.as_ref().and_then(|d| d.condition_beyond_soft),
            });
        }
        for o in Outcome::ALL {
            let n = cells
                .iter()
                .filter(|c| &c.method == method && c.outcome == o)
                .count();
            if n > 0 {
                counts.push((method.clone(), o.label().to_string(), n));
            }
        }
    }
    FailureMap {
        m,
        methods: per_method.iter().map(|p| p.0.clone()).collect(),
        budgets: per_method.iter().map(|p| p.1).collect(),
        cells,
        counts,
    }
}

impl FailureMap {
    /// Sorted distinct `k` and `a/π` of the cells.
    pub fn axes(&self) -> (Vec<f64>, Vec<u32>) {
        let mut ks: Vec<f64> = self.cells.iter().map(|c| c.k).collect();
        ks.sort_by(f64::total_cmp);
        ks.dedup();
        let mut a: Vec<u32> = self.cells.iter().map(|c| c.a_pi).collect();
        a.sort();
        a.dedup();
        (ks, a)
    }

    /// One line per method: counts by outcome.
    pub fn summary_lines(&self) -> Vec<String> {
        self.methods
            .iter()
            .zip(&self.budgets)
            .map(|(m, b)| {
                let parts: Vec<String> = self
                    .counts
                    .iter()
                    .filter(|c| &c.0 == m)
                    .map(|c| format!("{} {}", c.2, c.1))
                    .collect();
                let budget = b.map_or("scene default".to_string(), |b| b.to_string());
                format!(
                    "{m} (≤ {budget} iterations): {}",
                    if parts.is_empty() {
                        "no cases".to_string()
                    } else {
                        parts.join(", ")
                    }
                )
            })
            .collect()
    }
}

/// A cell's text: iterations, and the final state's Morse index when it
/// is not 0 (`i2`: two unstable directions; a saddle or a stalled run
/// near one).
fn cell_text(c: &Cell) -> String {
    match c.morse_index {
        Some(i) if i > 0 && c.morse_lower_bound => format!("{} i≥{i}", c.iterations),
        Some(i) if i > 0 => format!("{} i{i}", c.iterations),
        _ => c.iterations.to_string(),
    }
}

/// The heatmap: rows `method, a`, columns `k`, cell text the iterations
/// (and the Morse index where it is not 0).
pub fn heatmap(map: &FailureMap) -> Heatmap {
    let (ks, a_values) = map.axes();
    let mut rows = Vec::new();
    let mut cells = Vec::new();
    for method in &map.methods {
        for &a in &a_values {
            rows.push(format!("{method}, a = {}", a_label(a)));
            cells.push(
                ks.iter()
                    .map(|&k| {
                        map.cells
                            .iter()
                            .find(|c| &c.method == method && c.a_pi == a && c.k == k)
                            .map(|c| HeatCell {
                                category: c.outcome.label().to_string(),
                                text: Some(cell_text(c)),
                            })
                    })
                    .collect(),
            );
        }
    }
    let used: Vec<Outcome> = Outcome::ALL
        .into_iter()
        .filter(|o| map.cells.iter().any(|c| c.outcome == *o))
        .collect();
    let height = (120 + 26 * rows.len() as u32).max(300);
    Heatmap {
        title: format!(
            "Outcome of every minimiser on the (k, a) grid (m = {}; cell text: iterations, iN: Morse index N of the final state)",
            map.m
        ),
        row_label: "minimiser, aspect ratio".into(),
        col_label: "stretchability k".into(),
        rows,
        cols: ks.iter().map(|&k| k_label(k)).collect(),
        categories: used
            .iter()
            .map(|o| Category::new(o.label(), Some(o.colour())))
            .collect(),
        cells,
        width: 980,
        height,
    }
}

/// The table: one row per cell.
pub fn table(map: &FailureMap) -> Table {
    Table {
        caption: format!(
            "Every minimiser on every (k, a) at m = {}: outcome, iterations, wall time (s), final |∇E| and Ψ",
            map.m
        ),
        columns: [
            "minimiser",
            "a",
            "k",
            "outcome",
            "iterations",
            "wall time (s)",
            "|∇E|",
            "Ψ",
            "self-intersecting face pairs",
            "Morse index",
            "λ_max/λ_stiff",
        ]
        .map(String::from)
        .to_vec(),
        rows: map
            .cells
            .iter()
            .map(|c| {
                vec![
                    Datum::from(c.method.as_str()),
                    Datum::from(a_label(c.a_pi)),
                    Datum::from(k_label(c.k)),
                    Datum::from(c.outcome.label()),
                    Datum::from(c.iterations),
                    Datum::from(c.wall_time),
                    Datum::from(c.gradient_norm),
                    Datum::from(c.psi),
                    Datum::from(c.self_intersections),
                    Datum::from(c.morse_index),
                    Datum::from(c.condition),
                ]
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cases::tests::{error_record, record};
    use latcon::minimise::StopReason;

    fn row(stop: &str, converged: bool, stable: Option<bool>, crossings: usize) -> CaseRow {
        let stop: StopReason = serde_json::from_value(stop.into()).unwrap();
        let mut r = record(stop, converged, stable);
        // (the map's cells are placed by the recorded axes)
        (r.axes.m, r.axes.k) = (8, 1e-1);
        r.result.as_mut().unwrap().measurements.self_intersections = crossings;
        CaseRow::from_record("failures-cg", &r)
    }

    #[test]
    fn categories_from_case_json() {
        assert_eq!(
            outcome(&row("converged-gradient", true, Some(true), 0)),
            Outcome::Converged
        );
        assert_eq!(
            outcome(&row("converged-gradient", true, Some(true), 12)),
            Outcome::ConvergedSelfIntersecting
        );
        // a saddle outranks self-intersection
        assert_eq!(
            outcome(&row("converged-gradient", true, Some(false), 12)),
            Outcome::Saddle
        );
        // no stability test (e.g. a method without Hessian): not a saddle
        assert_eq!(
            outcome(&row("converged-energy", true, None, 0)),
            Outcome::Converged
        );
        assert_eq!(
            outcome(&row("max-iterations", false, None, 0)),
            Outcome::MaxIterations
        );
        assert_eq!(
            outcome(&row("line-search-failed", false, None, 3)),
            Outcome::LineSearchFailed
        );
        assert_eq!(
            outcome(&row("non-finite", false, None, 0)),
            Outcome::NonFinite
        );
        assert_eq!(outcome(&row("interrupted", false, None, 0)), Outcome::Other);
        let err = CaseRow::from_record("x", &error_record());
        assert_eq!(outcome(&err), Outcome::Error);
    }

    #[test]
    fn map_counts_heatmap_and_table() {
        let mut a = row("converged-gradient", true, Some(true), 0);
        let mut b = row("max-iterations", false, None, 0);
        b.k = 1e-6;
        let mut c = row("converged-gradient", true, Some(true), 5);
        c.a_pi = 2;
        a.iterations = 17;
        let rows = vec![&a, &b, &c];
        let map = failure_map(8, &[("cg".into(), Some(1000), rows)]);
        assert_eq!(map.cells.len(), 3);
        assert_eq!(
            map.counts,
            vec![
                ("cg".to_string(), "converged".to_string(), 1),
                (
                    "cg".to_string(),
                    "converged, self-intersecting".to_string(),
                    1
                ),
                ("cg".to_string(), "max iterations".to_string(), 1)
            ]
        );
        assert_eq!(
            map.summary_lines(),
            ["cg (≤ 1000 iterations): 1 converged, 1 converged, self-intersecting, 1 max iterations"]
        );
        let h = heatmap(&map);
        assert_eq!(h.rows, ["cg, a = π", "cg, a = 2π"]);
        assert_eq!(h.cols, ["1e-6", "1e-1"]);
        assert_eq!(h.cells[0][1].as_ref().unwrap().text.as_deref(), Some("17"));
        assert_eq!(h.cells[0][0].as_ref().unwrap().category, "max iterations");
        assert!(h.cells[1][0].is_none(), "no run at a = 2π, k = 1e-6");
        assert!(h.warnings().is_empty(), "{:?}", h.warnings());
        let t = table(&map);
        assert_eq!(t.rows.len(), 3);
        assert_eq!(t.rows[0][3], Datum::from("max iterations"));
    }
}

//! What every check's report section is made of: its results as check
//! rows and errata, its series as line charts, the observed orders of its
//! residuals in words. Each check's own section lives beside it
//! (`<check>/section.rs`); the checks compute, the sections only choose
//! what to show and how.

use super::prose;
use super::{CheckResult, Series as CheckSeries, ToleranceKind};
use latcon_report::charts::{Axis, ChartSpec, LineChart, Series};
use latcon_report::{Block, ChartRef, CheckRow, Erratum, Tolerance, Verdict};

/// A Markdown link to section `section` of the report (for the opening
/// section's sentences).
pub fn section_link(section: &str, text: &str) -> String {
    format!(
        "[{text}](#{})",
        latcon_report::model::section_anchor(section)
    )
}

/// The verdict of result `id` among a check's own results.
pub fn verdict_of(results: &[CheckResult], id: &str) -> Option<Verdict> {
    results.iter().find(|r| r.id == id).map(|r| r.verdict)
}

/// The verdict of a sentence that states all of `ids` at once: fails if
/// any fails, else inconclusive if any is (or is missing), else holds;
/// `None` if none of them is among the results.
pub fn combined(results: &[CheckResult], ids: &[&str]) -> Option<Verdict> {
    let verdicts: Vec<Option<Verdict>> = ids.iter().map(|id| verdict_of(results, id)).collect();
    if verdicts.iter().all(Option::is_none) {
        return None;
    }
    Some(if verdicts.contains(&Some(Verdict::Fails)) {
        Verdict::Fails
    } else if verdicts.iter().all(|v| *v == Some(Verdict::Holds)) {
        Verdict::Holds
    } else {
        Verdict::Inconclusive
    })
}

/// Check rows of the results that are not errata, each derived row
/// ([`crate::Standing::Derived`]) right under the row it restates when that
/// row is among them.
pub fn check_rows(results: &[CheckResult]) -> Vec<CheckRow> {
    let kept: Vec<&CheckResult> = results.iter().filter(|r| !r.is_erratum).collect();
    let parent = |r: &CheckResult| match &r.standing {
        crate::Standing::Derived { restates, .. } => kept
            .iter()
            .any(|p| &p.id == restates && !matches!(p.standing, crate::Standing::Derived { .. }))
            .then_some(restates.clone()),
        _ => None,
    };
    let mut ordered: Vec<&CheckResult> = Vec::with_capacity(kept.len());
    for r in kept.iter().filter(|r| parent(r).is_none()) {
        ordered.push(r);
        ordered.extend(kept.iter().filter(|d| parent(d).as_deref() == Some(&r.id)));
    }
    ordered
        .into_iter()
        .map(|r| CheckRow {
            id: r.id.clone(),
            title: r.title.clone(),
            expected: r.expected.into(),
            measured: r.measured.into(),
            tolerance: match (r.verdict, r.tolerance_kind) {
                (Verdict::Inconclusive, _) => Tolerance::None,
                (_, ToleranceKind::Relative) => Tolerance::Relative(r.tolerance),
                (_, ToleranceKind::Absolute) => Tolerance::Absolute(r.tolerance),
            },
            pass: r.pass,
            verdict: r.verdict,
            note: if r.claim.is_empty() {
                r.note.clone()
            } else if r.note.is_empty() {
                r.claim.clone()
            } else {
                format!("{} — {}", r.claim, r.note)
            },
            standing: r.standing.clone(),
        })
        .collect()
}

/// Errata: SI values the measurement contradicts.
pub fn errata(results: &[CheckResult]) -> Vec<Erratum> {
    results
        .iter()
        .filter(|r| r.is_erratum)
        .map(|r| Erratum {
            id: r.id.clone(),
            claim: r.title.clone(),
            printed: r.expected.into(),
            measured: r.measured.into(),
            verdict: r.verdict,
            location: r.claim.clone(),
            note: r.note.clone(),
        })
        .collect()
}

pub(crate) fn chart(name: &str, caption: &str, spec: LineChart) -> Block {
    ChartRef::block(name, caption, ChartSpec::Line(spec))
}

pub(crate) fn series_of(s: &CheckSeries) -> Series {
    Series::new(s.label.clone(), s.x.clone(), s.y.clone())
}

/// A chart of the check series whose id starts with `prefix` (and passes
/// `keep`), with the first series' axis labels.
pub(crate) fn series_chart(
    all: &[CheckSeries],
    prefix: &str,
    keep: impl Fn(&CheckSeries) -> bool,
    title: &str,
    x_log: bool,
    y_log: bool,
    map_y: impl Fn(f64) -> f64,
) -> Option<LineChart> {
    let picked: Vec<&CheckSeries> = all
        .iter()
        .filter(|s| s.id.starts_with(prefix) && keep(s))
        .collect();
    let first = picked.first()?;
    let mut c = LineChart::new(title, first.x_label.clone(), first.y_label.clone());
    if x_log {
        c.x = Axis::log(first.x_label.clone());
    }
    if y_log {
        c.y = Axis::log(first.y_label.clone());
    }
    for s in picked {
        let mut s2 = series_of(s);
        s2.y = s2.y.iter().map(|&v| map_y(v)).collect();
        c = c.with_series(s2);
    }
    Some(c)
}

/// Observed order of `|y − 1|` against `|x|` for each series `keep` picks
/// (the residual charts' data).
pub(crate) fn residual_orders(
    all: &[CheckSeries],
    keep: &dyn Fn(&CheckSeries) -> bool,
) -> Vec<f64> {
    all.iter()
        .filter(|x| keep(x))
        .map(|x| {
            let (xs, ys): (Vec<f64>, Vec<f64>) =
                x.x.iter()
                    .zip(&x.y)
                    .map(|(a, b)| (a.abs(), b - 1.0))
                    .unzip();
            prose::observed_order(&xs, &ys)
        })
        .collect()
}

/// "orders a–b, the derived order q" from per-series orders (tolerance
/// 0.25: the fits' next terms bend the log–log lines slightly).
pub(crate) fn orders_sentence(what: &str, orders: &[f64], derived: f64) -> String {
    match prose::range(orders) {
        None => format!("{what}: no order can be measured"),
        Some((lo, hi)) => {
            let tol = 0.25;
            let ok = (lo - derived).abs() <= tol && (hi - derived).abs() <= tol;
            format!(
                "{what} falls at orders {lo:.2} to {hi:.2} over {} series — {}",
                orders.len(),
                if ok {
                    format!("the derived order {derived} (within {tol})")
                } else {
                    format!("NOT the derived order {derived} (tolerance {tol})")
                }
            )
        }
    }
}

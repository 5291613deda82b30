//! Does conditioning explain where the gradient methods fail (issue 12,
//! item 4)?
//!
//! The problem's conditioning at `(k, a)` is that of its equilibrium: the
//! condition estimate `κ = λ_max/λ_stiff` of Newton's converged state
//! (Newton's cells of the failure map; the soft sliding mode, ≈1e-10 of
//! the Hessian scale, set aside — with it every band has κ ≈ 1e10+ and the
//! number says nothing). Every other minimiser's outcome at the same
//! `(k, a)` is set against that κ. Per method:
//!
//! * the median κ of the cells it converged on and of those it failed on
//!   (max iterations, line search, non-finite, other);
//! * how many failures lie above the largest κ it converged at, and how
//!   many convergences lie above the smallest κ it failed at (both 0:
//!   κ separates success from failure);
//! * Spearman's rank correlation of κ with its iterations over the cells
//!   it converged on.
//!
//! The conclusion is computed from these: **explains** when κ separates
//! (every failure above every success) with at least one of each;
//! **partly** when the failures' median κ is above the successes'; else
//! **does not**. A method with no failures or no successes gets no
//! conclusion ("nothing to explain" / "no success to compare").

use serde::Serialize;

use super::failures::{Cell, FailureMap, Outcome};
use latcon_report::charts::ScatterChart;

/// What the numbers say for one method (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Explains {
    Explains,
    Partly,
    DoesNot,
    NothingToExplain,
    NoSuccess,
}

impl Explains {
    pub fn text(self) -> &'static str {
        match self {
            Explains::Explains => "conditioning explains its failures (every failure at larger κ than every success)",
            Explains::Partly => "conditioning partly explains its failures (failures at larger median κ, but the ranges overlap)",
            Explains::DoesNot => "conditioning does not explain its failures (their median κ is not above the successes')",
            Explains::NothingToExplain => "no failures to explain",
            Explains::NoSuccess => "no success to compare with",
        }
    }
}

/// One method's comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MethodConditioning {
    pub method: String,
    /// Cells with a known κ at their `(k, a)`.
    pub cells: usize,
    pub converged: usize,
    pub failed: usize,
    pub converged_median: Option<f64>,
    pub failed_median: Option<f64>,
    /// Failures at κ above the largest κ of a success.
    pub failures_above_successes: usize,
    /// Successes at κ above the smallest κ of a failure.
    pub successes_above_failures: usize,
    /// Spearman ρ(κ, iterations) over the converged cells (≥ 3).
    pub spearman_iterations: Option<f64>,
    pub explains: Explains,
}

/// κ of Newton's equilibrium at `(a/π, k)`, when known.
pub fn problem_condition(map: &FailureMap, a_pi: u32, k: f64) -> Option<f64> {
    map.cells
        .iter()
        .find(|c| c.method == "newton" && c.a_pi == a_pi && c.k == k && succeeded(c))
        .and_then(|c| c.condition)
}

fn succeeded(c: &Cell) -> bool {
    matches!(
        c.outcome,
        Outcome::Converged | Outcome::ConvergedSelfIntersecting
    )
}

fn failed(c: &Cell) -> bool {
    matches!(
        c.outcome,
        Outcome::MaxIterations | Outcome::LineSearchFailed | Outcome::NonFinite | Outcome::Other
    )
}

fn median(mut v: Vec<f64>) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    })
}

/// Ranks with ties averaged (1-based).
fn ranks(v: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut r = vec![0.0; v.len()];
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && v[idx[j + 1]] == v[idx[i]] {
            j += 1;
        }
        let rank = 0.5 * (i + j) as f64 + 1.0;
        for &t in &idx[i..=j] {
            r[t] = rank;
        }
        i = j + 1;
    }
    r
}

/// Spearman's rank correlation (Pearson on the ranks); `None` below 3
/// points or with a constant variable.
pub fn spearman(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.len() < 3 || x.len() != y.len() {
        return None;
    }
    let (rx, ry) = (ranks(x), ranks(y));
    let n = rx.len() as f64;
    let (mx, my) = (rx.iter().sum::<f64>() / n, ry.iter().sum::<f64>() / n);
    let sxy: f64 = rx.iter().zip(&ry).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = rx.iter().map(|a| (a - mx) * (a - mx)).sum();
    let syy: f64 = ry.iter().map(|b| (b - my) * (b - my)).sum();
    (sxx > 0.0 && syy > 0.0).then(|| sxy / (sxx * syy).sqrt())
}

/// Every method's comparison (module docs), Newton included.
pub fn conditioning(map: &FailureMap) -> Vec<MethodConditioning> {
    map.methods
        .iter()
        .map(|method| {
            let with_kappa: Vec<(&Cell, f64)> = map
                .cells
                .iter()
                .filter(|c| &c.method == method)
                .filter_map(|c| problem_condition(map, c.a_pi, c.k).map(|kappa| (c, kappa)))
                .collect();
            let ok: Vec<(&Cell, f64)> = with_kappa
                .iter()
                .copied()
                .filter(|(c, _)| succeeded(c))
                .collect();
            let bad: Vec<f64> = with_kappa
                .iter()
                .filter(|(c, _)| failed(c))
                .map(|p| p.1)
                .collect();
            let ok_kappa: Vec<f64> = ok.iter().map(|p| p.1).collect();
            let max_ok = ok_kappa.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let min_bad = bad.iter().copied().fold(f64::INFINITY, f64::min);
            let failures_above_successes = bad.iter().filter(|&&v| v > max_ok).count();
            let successes_above_failures = ok_kappa.iter().filter(|&&v| v > min_bad).count();
            let (converged_median, failed_median) = (median(ok_kappa.clone()), median(bad.clone()));
            let explains = match (converged_median, failed_median) {
                (_, None) => Explains::NothingToExplain,
                (None, _) => Explains::NoSuccess,
                (Some(_), Some(_)) if failures_above_successes == bad.len() => Explains::Explains,
                (Some(c), Some(f)) if f > c => Explains::Partly,
                _ => Explains::DoesNot,
            };
            let iterations: Vec<f64> = ok.iter().map(|(c, _)| c.iterations as f64).collect();
            MethodConditioning {
                method: method.clone(),
                cells: with_kappa.len(),
                converged: ok.len(),
                failed: bad.len(),
                converged_median,
                failed_median,
                failures_above_successes,
                successes_above_failures,
                spearman_iterations: spearman(&ok_kappa, &iterations),
                explains,
            }
        })
        .collect()
}

/// One line per method, from [`conditioning`]'s numbers.
pub fn sentences(all: &[MethodConditioning]) -> Vec<String> {
    let num = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{v:.2e}"));
    all.iter()
        .map(|m| {
            format!(
                "{}: {} of {} cells converged (median κ {}), {} failed (median κ {}); {} failure(s) above every success's κ, \
                 {} success(es) above the smallest failing κ; Spearman ρ(κ, iterations) over successes {} — {}.",
                m.method,
                m.converged,
                m.cells,
                num(m.converged_median),
                m.failed,
                num(m.failed_median),
                m.failures_above_successes,
                m.successes_above_failures,
                m.spearman_iterations.map_or("—".to_string(), |r| format!("{r:.2}")),
                m.explains.text()
            )
        })
        .collect()
}

/// Iterations against the problem's κ, one group per method and outcome
/// (`converged` / `failed`; failures are drawn at the iterations they
/// spent, i.e. their budget).
pub fn chart(map: &FailureMap) -> ScatterChart {
    let mut c = ScatterChart::new(
        format!(
            "Iterations against the conditioning of the equilibrium (m = {})",
            map.m
        ),
        "κ = λ_max/λ_stiff of Newton's equilibrium at (k, a)",
        "iterations",
    );
    c.pareto = false;
    for cell in &map.cells {
        let Some(kappa) = problem_condition(map, cell.a_pi, cell.k) else {
            continue;
        };
        let what = if succeeded(cell) {
            "converged"
        } else if failed(cell) {
            "failed"
        } else {
            continue;
        };
        c = c.with_point(
            kappa,
            (cell.iterations as f64).max(1.0),
            cell.id.clone(),
            format!("{}, {what}", cell.method),
        );
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cell(
        method: &str,
        k: f64,
        outcome: Outcome,
        iterations: usize,
        condition: Option<f64>,
    ) -> Cell {
        Cell {
            method: method.into(),
            a_pi: 2,
            k,
            id: format!("{method}-{k}"),
            outcome,
            iterations,
            wall_time: 0.0,
            gradient_norm: 0.0,
            psi: None,
            self_intersections: 0,
            morse_index: Some(0),
            morse_lower_bound: false,
            condition,
        }
    }

    fn map(cg: &[(f64, Outcome, usize)]) -> FailureMap {
        let ks = [1e-6, 1e-4, 1e-2, 1e-1];
        let mut cells: Vec<Cell> = ks
            .iter()
            // κ grows as k falls (stiffer stretching against softer bending)
            .map(|&k| cell("newton", k, Outcome::Converged, 20, Some(1.0 / k)))
            .collect();
        cells.extend(cg.iter().map(|&(k, o, it)| cell("cg", k, o, it, None)));
        FailureMap {
            m: 4,
            methods: vec!["newton".into(), "cg".into()],
            budgets: vec![None, Some(1000)],
            cells,
            counts: vec![],
        }
    }

    /// Failures only at the worst-conditioned `k`: explains; the same
    /// outcomes with the failure at the best-conditioned `k` (a failure
    /// conditioning cannot explain): does not; a mixed case: partly.
    #[test]
    fn the_conclusion_follows_the_numbers() {
        use Outcome::*;
        let explained = map(&[
            (1e-6, MaxIterations, 1000),
            (1e-4, Converged, 400),
            (1e-2, Converged, 100),
            (1e-1, Converged, 50),
        ]);
        let cg = &conditioning(&explained)[1];
        assert_eq!(cg.explains, Explains::Explains, "{cg:?}");
        assert_eq!(cg.failed_median, Some(1e6));
        // iterations fall as κ falls: ρ = +1
        assert!((cg.spearman_iterations.unwrap() - 1.0).abs() < 1e-12);

        let unexplained = map(&[
            (1e-6, Converged, 1000),
            (1e-4, Converged, 400),
            (1e-2, Converged, 100),
            (1e-1, LineSearchFailed, 50),
        ]);
        assert_eq!(conditioning(&unexplained)[1].explains, Explains::DoesNot);

        let mixed = map(&[
            (1e-6, MaxIterations, 1000),
            (1e-4, Converged, 400),
            (1e-2, MaxIterations, 1000),
            (1e-1, Converged, 50),
        ]);
        let m = &conditioning(&mixed)[1];
        assert_eq!(m.explains, Explains::Partly, "{m:?}");
        assert_eq!(m.successes_above_failures, 1);

        // Newton never fails here
        assert_eq!(
            conditioning(&explained)[0].explains,
            Explains::NothingToExplain
        );
        // without Newton's κ nothing is compared
        let mut blind = explained.clone();
        blind.cells.iter_mut().for_each(|c| c.condition = None);
        assert_eq!(conditioning(&blind)[1].cells, 0);
    }

    #[test]
    fn spearman_of_known_orders() {
        assert_eq!(spearman(&[1.0, 2.0, 3.0], &[10.0, 20.0, 30.0]), Some(1.0));
        assert_eq!(spearman(&[1.0, 2.0, 3.0], &[3.0, 2.0, 1.0]), Some(-1.0));
        assert_eq!(spearman(&[1.0, 1.0, 1.0], &[3.0, 2.0, 1.0]), None);
        // ties averaged: ranks (1.5, 1.5, 3) against (1, 2, 3)
        let r = spearman(&[1.0, 1.0, 2.0], &[1.0, 2.0, 3.0]).unwrap();
        assert!((r - 0.866_025_403_784_438_6).abs() < 1e-12, "{r}");
    }
}

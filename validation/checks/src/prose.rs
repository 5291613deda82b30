//! Sentences of the report that state a conclusion, computed from the
//! numbers they rest on.
//!
//! Lives here: one small pure function per kind of conclusion (an observed
//! order against a derived one, a check's verdict in words, a ratio's
//! range). Each takes the numbers and returns the sentence, so a changed
//! number changes the sentence; the tests flip every branch.

use crate::{CheckResult, Verdict};

/// Least-squares slope of `(ln x, ln |y|)` over the finite, non-zero
/// points; NaN with fewer than two.
pub fn observed_order(x: &[f64], y: &[f64]) -> f64 {
    let (lx, ly): (Vec<f64>, Vec<f64>) = x
        .iter()
        .zip(y)
        .filter(|(a, b)| a.is_finite() && b.is_finite() && **a > 0.0 && **b != 0.0)
        .map(|(a, b)| (a.ln(), b.abs().ln()))
        .unzip();
    if lx.len() < 2 {
        return f64::NAN;
    }
    let n = lx.len() as f64;
    let mx = lx.iter().sum::<f64>() / n;
    let my = ly.iter().sum::<f64>() / n;
    let sxy: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = lx.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

/// "falls like x^p (the derived order q)" or "… not the derived order q".
pub fn order_sentence(what: &str, observed: f64, derived: f64, tolerance: f64) -> String {
    if !observed.is_finite() {
        format!("{what}: no order can be measured (too few non-zero points)")
    } else if (observed - derived).abs() <= tolerance {
        format!(
            "{what} falls at order {observed:.2}, the derived order {derived} (within {tolerance})"
        )
    } else {
        format!("{what} falls at order {observed:.2}, NOT the derived order {derived} (tolerance {tolerance})")
    }
}

/// A check's verdict in words: `holds` / `fails` / `inconclusive` with
/// the measured deviation against the tolerance.
pub fn verdict_sentence(r: &CheckResult, holds: &str, fails: &str) -> String {
    match r.verdict {
        Verdict::Holds => format!(
            "{holds} ({}: deviation {:.2e} ≤ {:.0e})",
            r.id,
            r.deviation(),
            r.tolerance
        ),
        Verdict::Fails => format!(
            "{fails} ({}: deviation {:.2e} > {:.0e})",
            r.id,
            r.deviation(),
            r.tolerance
        ),
        Verdict::Inconclusive => format!("{} is inconclusive (non-finite numbers)", r.id),
    }
}

/// The verdict sentence of check `id` in `results`, or a note that it is
/// missing.
pub fn verdict_of(results: &[CheckResult], id: &str, holds: &str, fails: &str) -> String {
    match results.iter().find(|r| r.id == id) {
        Some(r) => verdict_sentence(r, holds, fails),
        None => format!("({id} was not computed)"),
    }
}

/// `[min, max]` of the finite values, if any.
pub fn range(values: &[f64]) -> Option<(f64, f64)> {
    let v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return None;
    }
    Some((
        v.iter().copied().fold(f64::INFINITY, f64::min),
        v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    ))
}

/// How a set of ratios compares with a target: "between a and b, within
/// t of target" / "between a and b: not within t of target".
pub fn ratio_sentence(what: &str, ratios: &[f64], target: f64, tolerance: f64) -> String {
    match range(ratios) {
        None => format!("{what}: no finite ratio"),
        Some((lo, hi)) => {
            let within = (lo - target).abs() <= tolerance * target.abs()
                && (hi - target).abs() <= tolerance * target.abs();
            if within {
                format!(
                    "{what} lies between {lo:.3} and {hi:.3}, within {:.0} % of {target}",
                    100.0 * tolerance
                )
            } else {
                format!(
                    "{what} lies between {lo:.3} and {hi:.3}: not within {:.0} % of {target}",
                    100.0 * tolerance
                )
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ToleranceKind;

    #[test]
    fn orders_flip_with_the_data() {
        let x = [0.01, 0.02, 0.04];
        let y2: Vec<f64> = x.iter().map(|v| 3.0 * v * v).collect();
        let y1: Vec<f64> = x.iter().map(|v| 3.0 * v).collect();
        assert!((observed_order(&x, &y2) - 2.0).abs() < 1e-12);
        assert!(
            order_sentence("e", observed_order(&x, &y2), 2.0, 0.1).contains("the derived order 2")
        );
        assert!(order_sentence("e", observed_order(&x, &y1), 2.0, 0.1).contains("NOT the derived"));
        assert!(order_sentence("e", observed_order(&[1.0], &[1.0]), 2.0, 0.1).contains("no order"));
    }

    #[test]
    fn verdicts_and_ratios_flip_with_the_data() {
        let ok = CheckResult::compare(
            "x.y",
            "t",
            "c",
            1.0,
            1.0 + 1e-9,
            1e-6,
            ToleranceKind::Relative,
        );
        let bad = CheckResult::compare("x.y", "t", "c", 1.0, 1.1, 1e-6, ToleranceKind::Relative);
        assert!(verdict_sentence(&ok, "isotropic", "anisotropic").starts_with("isotropic"));
        assert!(verdict_sentence(&bad, "isotropic", "anisotropic").starts_with("anisotropic"));
        assert!(verdict_of(&[ok], "z", "a", "b").contains("not computed"));
        assert!(ratio_sentence("r", &[1.9, 1.95], 2.0, 0.1).contains("within 10 % of 2"));
        assert!(ratio_sentence("r", &[0.77, 1.95], 2.0, 0.1).contains("not within"));
        assert!(ratio_sentence("r", &[f64::NAN], 2.0, 0.1).contains("no finite"));
    }
}

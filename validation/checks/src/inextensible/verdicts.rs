//! What the inextensible-limit numbers say: the fitted exponent, the
//! resolution flag, the verdicts and the conclusion sentence (with the
//! sentences of [`super::summaries`] appended) — pure
//! functions of the measured points, so they are tested on synthetic data.
//!
//! * **Exponent**: `p` of `|1 − ratio| ∝ k^p`, least squares of
//!   `ln|1 − ratio|` on `ln k` over the usable (converged) points of the
//!   `k` series; none with fewer than three.
//! * **Converges** at an `a`: `p ≥` [`CONVERGENCE_EXPONENT`] against the
//!   Wunderlich ribbon; inconclusive when a `k` of the series is missing or
//!   did not converge (the section lists which), when `1 − ratio` changes
//!   sign (no exponent), and when the finer mesh moves the smallest `k`'s
//!   ratio away from 1 (a negative mesh order: the approach to 1 of the
//!   coarse series is not resolved).
//! * **Limited by resolution** at the smallest `k`: refining the mesh
//!   (`m → m_fine`, each against the ribbon at its own realised `a`)
//!   changes the ratio by at least its remaining distance from 1,
//!   `|r_fine − r| ≥ |1 − r_fine|`.
//!
//! Can it fail? Under the `area-one-triangle-per-point` mutant (the SI's
//! one-triangle area per point) the quick report's ratios are ≈ 1.9 at
//! every `k` and `p = −0.11`: `converges-a=4π` fails (measured with
//! `latcon report --quick --mutant area-one-triangle-per-point`); under
//! `spring-rest-length+0.5%` it still holds (`p = 0.56`). The unit tests
//! feed diverging and constant-offset ratios (`tests`).

use super::summaries::{
    continuum_conclusion, published_conclusion, ruling_conclusion, speed_conclusion,
};
use super::{AspectLimit, LimitParams, LimitResults};
use crate::CheckResult;

/// Smallest fitted exponent `p` of `|1 − ratio| ∝ k^p` that counts as
/// "the lattice converges to the ribbon". `1/4` is the slowest power a
/// boundary-layer correction of a plate gives (`k^{1/4} ∝ (h/w)^{1/2}`,
/// `k ~ (h/w)²`); any `p > 0` would be convergence in the limit, but a
/// fit over five decades with `0 < p < 1/4` is not distinguishable from
/// a floor. Set on 2026-12-17 before the grid was first run, after the
/// `a = 4π` values at `m = 8…32` and `k = 1e-5, 1e-7` had been seen (none
/// of the other `a`); declared in the study's rules table.
pub const CONVERGENCE_EXPONENT: f64 = 0.25;

/// The ruling comparison's mask ([`super::rulings`]): centreline points
/// where the ribbon's `|κ|` is below this fraction of its maximum are left
/// out (near an inflection or switching point the ruling is ill-defined:
/// the sheet's principal directions are ill-conditioned there and the
/// ribbon's `η = τ/κ` is regularised). Set on 2026-12-17 before any
/// lattice ruling angle had been computed; not a pass/fail threshold (the
/// comparison is a measurement), declared in the study's rules table.
pub const RULING_MASK_CURVATURE: f64 = 0.1;

/// Richardson extrapolation of `f(h)`, `f(h/2)` with order `p`.
pub fn richardson(coarse: f64, fine: f64, order: f64) -> f64 {
    let r = 2f64.powf(order);
    fine + (fine - coarse) / (r - 1.0)
}

/// Whether `1 − ratio` takes both signs over the finite ratios: the
/// series crosses 1, and `|1 − ratio|` is no power of `k`.
pub fn changes_sign(ratios: &[f64]) -> bool {
    let d = || ratios.iter().filter(|r| r.is_finite()).map(|r| 1.0 - r);
    d().any(|x| x > 0.0) && d().any(|x| x < 0.0)
}

/// Least-squares slope of `ln|1 − ratio|` on `ln k`; `None` with fewer
/// than three finite points with `ratio ≠ 1`, or when `1 − ratio`
/// changes sign ([`changes_sign`]: a fit through the crossing measures
/// nothing).
pub fn fitted_exponent(ks: &[f64], ratios: &[f64]) -> Option<f64> {
    if changes_sign(ratios) {
        return None;
    }
    let (x, y): (Vec<f64>, Vec<f64>) = ks
        .iter()
        .zip(ratios)
        .filter(|(k, r)| k.is_finite() && **k > 0.0 && r.is_finite() && **r != 1.0)
        .map(|(k, r)| (*k, 1.0 - r))
        .unzip();
    (x.len() >= 3).then(|| crate::log_log_slope(&x, &y))
}

/// Order `q` of `|1 − r| ∝ m^−q` from the ratios `r` on two meshes:
/// `q = ln(|1 − r_coarse|/|1 − r_fine|)/ln(m_fine/m_coarse)`; `None` if
/// either difference is 0 or not finite. Two points: an observed order,
/// not a fit; at `k > 0` it mixes the mesh's share with the stretching's.
pub fn mesh_order(coarse: f64, fine: f64, m: usize, m_fine: usize) -> Option<f64> {
    let (dc, df) = ((1.0 - coarse).abs(), (1.0 - fine).abs());
    let ok = dc > 0.0 && df > 0.0 && dc.is_finite() && df.is_finite() && m_fine != m;
    ok.then(|| (dc / df).ln() / (m_fine as f64 / m as f64).ln())
}

/// The resolution flag (module docs); `None` without a fine mesh.
pub fn resolution_limited(coarse: f64, fine: f64) -> Option<bool> {
    (coarse.is_finite() && fine.is_finite()).then(|| (fine - coarse).abs() >= (1.0 - fine).abs())
}

/// Fills in the exponents and flags, the verdicts and the conclusion.
pub fn assemble(params: LimitParams, mut aspects: Vec<AspectLimit>, seconds: f64) -> LimitResults {
    for a in &mut aspects {
        let usable: Vec<_> = a.points.iter().filter(|q| q.converged).collect();
        let ks: Vec<f64> = usable.iter().map(|q| q.stretchability).collect();
        let rw: Vec<f64> = usable.iter().map(|q| q.ratio_wunderlich).collect();
        let rs: Vec<f64> = usable.iter().map(|q| q.ratio_sadowsky).collect();
        a.exponent_wunderlich = fitted_exponent(&ks, &rw);
        a.exponent_sadowsky = fitted_exponent(&ks, &rs);
        let k_min = params.stretchabilities.last().copied();
        let coarse = a
            .points
            .iter()
            .find(|q| Some(q.stretchability) == k_min && q.converged);
        a.resolution_limited = match (coarse, &a.fine) {
            (Some(c), Some((f, _))) if f.converged => {
                resolution_limited(c.ratio_wunderlich, f.ratio_wunderlich)
            }
            _ => None,
        };
        a.mesh_order = match (coarse, &a.fine) {
            (Some(c), Some((f, _))) if f.converged => {
                mesh_order(c.ratio_wunderlich, f.ratio_wunderlich, c.rows, f.rows)
            }
            _ => None,
        };
    }
    let results = aspects.iter().map(verdict).collect();
    let mut conclusion = conclusion(&params, &aspects);
    conclusion += &continuum_conclusion(&aspects);
    conclusion += &speed_conclusion(&params, &aspects);
    conclusion += &ruling_conclusion(&params, &aspects);
    conclusion += &published_conclusion(&aspects);
    LimitResults {
        params,
        aspects,
        conclusion,
        results,
        seconds,
    }
}

fn id(a: &AspectLimit) -> String {
    format!("inextensible-limit.converges-a={}", a.label)
}

/// The verdict at one `a` (module docs).
pub fn verdict(a: &AspectLimit) -> CheckResult {
    let title = format!(
        "The lattice converges to the finite-width ribbon as k → 0 (a = {})",
        a.label
    );
    let claim = format!(
        "|1 − Ψ_b^lat/Ψ_b^Wunderlich| ∝ k^p with fitted p ≥ {CONVERGENCE_EXPONENT} (least squares in log–log over the k shown)"
    );
    let ratios: Vec<f64> = a
        .points
        .iter()
        .filter(|q| q.converged)
        .map(|q| q.ratio_wunderlich)
        .collect();
    match (a.missing.is_empty(), a.exponent_wunderlich) {
        // refining the mesh moves the smallest k's ratio away from 1: the
        // coarse series' approach to 1 is not resolved
        (true, Some(p)) if a.mesh_order.is_some_and(|q| q < 0.0) => {
            CheckResult::undecided(id(a), title, claim, CONVERGENCE_EXPONENT, p).with_note(
                format!(
                    "inconclusive at this resolution: p = {p:.2} on m = {}, but the finer mesh moves the smallest k's ratio away from 1 (mesh order {:.2})",
                    a.points.first().map_or(0, |q| q.rows),
                    a.mesh_order.unwrap_or(f64::NAN)
                ),
            )
        }
        (true, Some(p)) => CheckResult::at_least(id(a), title, claim, CONVERGENCE_EXPONENT, p),
        (complete, _) => {
            let why = if complete && changes_sign(&ratios) {
                "1 − ratio changes sign across k: no power law to fit".to_string()
            } else if complete {
                "fewer than three usable points: no exponent".to_string()
            } else {
                format!("missing or unconverged k = {}", k_list(&a.missing))
            };
            CheckResult::undecided(id(a), title, claim, CONVERGENCE_EXPONENT, 0.0)
                .with_note(format!("inconclusive: {why}"))
        }
    }
}

fn k_list(ks: &[f64]) -> String {
    ks.iter()
        .map(|k| format!("{k:.0e}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn labels(v: &[&AspectLimit], p: impl Fn(&AspectLimit) -> Option<f64>) -> String {
    v.iter()
        .map(|a| match p(a) {
            Some(x) => format!("{} (p = {x:.2})", a.label),
            None => a.label.clone(),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The section's conclusion, computed from the numbers shown.
pub fn conclusion(params: &LimitParams, aspects: &[AspectLimit]) -> String {
    if aspects.is_empty() {
        return "No aspect ratio was measured: nothing to conclude.".into();
    }
    let t = CONVERGENCE_EXPONENT;
    let incomplete: Vec<&AspectLimit> = aspects
        .iter()
        .filter(|a| !a.missing.is_empty() || a.exponent_wunderlich.is_none())
        .collect();
    let decided: Vec<&AspectLimit> = aspects
        .iter()
        .filter(|a| a.missing.is_empty() && a.exponent_wunderlich.is_some())
        .collect();
    let yes: Vec<&AspectLimit> = decided
        .iter()
        .copied()
        .filter(|a| a.exponent_wunderlich.is_some_and(|p| p >= t))
        .collect();
    let no: Vec<&AspectLimit> = decided
        .iter()
        .copied()
        .filter(|a| a.exponent_wunderlich.is_some_and(|p| p < t))
        .collect();
    let pw = |a: &AspectLimit| a.exponent_wunderlich;
    let mut s = if no.is_empty() && incomplete.is_empty() {
        format!(
            "The lattice converges to the finite-width (Wunderlich) ribbon as k → 0 at every a: |1 − ratio| ∝ k^p \
             with p ≥ {t} for {}.",
            labels(&yes, pw)
        )
    } else {
        let mut parts = Vec::new();
        if !yes.is_empty() {
            parts.push(format!("converges (p ≥ {t}) for a = {}", labels(&yes, pw)));
        }
        if !no.is_empty() {
            parts.push(format!(
                "does not converge (p < {t}) for a = {}",
                labels(&no, pw)
            ));
        }
        if !incomplete.is_empty() {
            parts.push(format!(
                "is undecided for a = {} (missing or unconverged cases)",
                labels(&incomplete, |_| None)
            ));
        }
        format!(
            "Against the finite-width (Wunderlich) ribbon the lattice {}.",
            parts.join("; ")
        )
    };
    let sadowsky: Vec<&AspectLimit> = aspects
        .iter()
        .filter(|a| a.exponent_sadowsky.is_some())
        .collect();
    if !sadowsky.is_empty() {
        s += &format!(
            " Against the narrow-strip (Sadowsky) ribbon the fitted exponents are {}.",
            labels(&sadowsky, |a| a.exponent_sadowsky)
        );
    }
    let limited: Vec<&AspectLimit> = aspects
        .iter()
        .filter(|a| a.resolution_limited == Some(true))
        .collect();
    let k_min = params.stretchabilities.last().copied().unwrap_or(f64::NAN);
    if !limited.is_empty() {
        s += &format!(
            " At k = {k_min:.0e} the ratio is limited by resolution for a = {} (m = {} → {} changes it by at least \
             its distance from 1).",
            labels(&limited, |_| None),
            params.rows,
            params.fine_rows
        );
    } else if aspects.iter().any(|a| a.resolution_limited == Some(false)) {
        s += &format!(
            " At k = {k_min:.0e} refining m = {} → {} changes the ratio by less than its distance from 1 at every a \
             measured on both meshes.",
            params.rows, params.fine_rows
        );
    }
    let fw: Vec<(String, f64)> = aspects
        .iter()
        .map(|a| {
            (
                a.label.clone(),
                a.ribbon.wunderlich_limit / a.ribbon.sadowsky_limit,
            )
        })
        .collect();
    if let (Some(first), Some(last)) = (fw.first(), fw.last()) {
        s += &format!(
            " The finite-width correction W/S is {:.4} at a = {} and {:.4} at a = {}{}.",
            first.1,
            first.0,
            last.1,
            last.0,
            if fw.len() > 1 && fw.windows(2).all(|w| w[1].1 < w[0].1) {
                ", decreasing with a at every step"
            } else if fw.len() > 1 {
                ", not monotone in a"
            } else {
                ""
            }
        );
    }
    s
}

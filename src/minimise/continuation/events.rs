//! The events of a branch: a fold (the tangent's parameter component
//! changing sign, located on the cubic Hermite interpolant and refined
//! along pseudo-arclength points) or a bifurcation (a tracked eigenvalue or
//! the Morse index changing sign without a fold).

use super::*;

/// The fold or bifurcation between `cur` (point `i`) and `next`, if any.
pub(super) fn event(cur: &Analysed, next: &Analysed, i: usize, theta: f64) -> Option<BranchEvent> {
    let (a, b) = (&cur.point, &next.point);
    let base = |kind, parameter| BranchEvent {
        kind,
        parameter,
        after: i,
        morse_before: a.morse_index,
        morse_after: b.morse_index,
    };
    if a.tangent_parameter * b.tangent_parameter < 0.0 {
        let h = (distance(&a.x, &b.x, theta).powi(2) + (b.parameter - a.parameter).powi(2)).sqrt();
        let p = hermite_extremum(
            a.parameter,
            a.tangent_parameter,
            b.parameter,
            b.tangent_parameter,
            h,
        );
        return Some(base(EventKind::Fold, p));
    }
    let crossing = a
        .eigenvalues
        .iter()
        .zip(&b.eigenvalues)
        .find(|(u, v)| u.signum() != v.signum() && **u != 0.0 && **v != 0.0);
    let index_changed = matches!((a.morse_index, b.morse_index), (Some(m), Some(n)) if m != n);
    match crossing {
        Some((u, v)) if index_changed || a.morse_index.is_none() || b.morse_index.is_none() => {
            let t = u / (u - v);
            Some(base(
                EventKind::Bifurcation,
                a.parameter + t * (b.parameter - a.parameter),
            ))
        }
        _ if index_changed => Some(base(
            EventKind::Bifurcation,
            0.5 * (a.parameter + b.parameter),
        )),
        _ => None,
    }
}

/// The fold between `cur` and `next` to the corrector's accuracy: the
/// root of the oriented `t_p(s)` of pseudo-arclength points from `cur` at
/// constraint value `s ∈ (0, s_next)`, by the Illinois variant of regula
/// falsi (12 iterations at most); `None` if a step fails (the Hermite
/// estimate stands).
pub(super) fn refine_fold(
    family: &dyn Family,
    cur: &Analysed,
    next: &Analysed,
    o: &ContinuationOptions,
    theta: f64,
) -> Option<f64> {
    let dx: Vec<f64> = next
        .point
        .x
        .iter()
        .zip(&cur.point.x)
        .map(|(a, b)| a - b)
        .collect();
    let s1 = theta * dot(&cur.tangent_x, &dx)
        + cur.point.tangent_parameter * (next.point.parameter - cur.point.parameter);
    if s1.is_nan() || s1 <= 0.0 {
        return None;
    }
    let (mut a, mut fa) = (0.0, cur.point.tangent_parameter);
    let (mut b, mut fb) = (s1, next.point.tangent_parameter);
    let mut best = next.point.parameter;
    let mut side = 0;
    for _ in 0..12 {
        let s = (a * fb - b * fa) / (fb - fa);
        let mut q = arclength_step(family, cur, s, o, theta)?;
        orient(&mut q, Some(cur), 1.0, theta);
        let f = q.point.tangent_parameter;
        best = q.point.parameter;
        if f.abs() < 1e-10 {
            break;
        }
        if f.signum() == fb.signum() {
            (b, fb) = (s, f);
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            (a, fa) = (s, f);
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
    }
    Some(best)
}

/// Extremum of the cubic Hermite `p(s)` on `[0, h]` with `p(0) = p0`,
/// `p'(0) = m0`, `p(h) = p1`, `p'(h) = m1`, `m0 m1 < 0`.
fn hermite_extremum(p0: f64, m0: f64, p1: f64, m1: f64, h: f64) -> f64 {
    let (d0, d1) = (h * m0, h * m1);
    let value = |t: f64| {
        let (t2, t3) = (t * t, t * t * t);
        (2.0 * t3 - 3.0 * t2 + 1.0) * p0
            + (t3 - 2.0 * t2 + t) * d0
            + (-2.0 * t3 + 3.0 * t2) * p1
            + (t3 - t2) * d1
    };
    let slope = |t: f64| {
        (6.0 * t * t - 6.0 * t) * (p0 - p1)
            + (3.0 * t * t - 4.0 * t + 1.0) * d0
            + (3.0 * t * t - 2.0 * t) * d1
    };
    // slope(0) = d0 and slope(1) = d1 have opposite signs: bisect
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if slope(mid).signum() == slope(lo).signum() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    value(0.5 * (lo + hi))
}

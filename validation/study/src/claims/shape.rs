//! Claims on the equilibrium shapes (main §3.1): [`centreline_counts`],
//! [`self_intersecting_at_pi`], [`flat_annulus_at_pi`] (definitions in the
//! parent module's docs).

use super::{combine, groups, same_k, table, usable_note, Claim, FLAT, HOLE};
use crate::cases::{a_label, k_label, CaseRow};
use latcon_report::{Datum, Verdict};

/// `mobius.centreline-counts` (module docs). `rows` as in
/// [`psi_s_fraction`]'s `main`.
pub fn centreline_counts(rows: &[&CaseRow]) -> Claim {
    let at: Vec<&CaseRow> = rows.iter().copied().filter(|r| same_k(r.k, 1e-6)).collect();
    let mut verdicts = Vec::new();
    let mut reasons = Vec::new();
    let mut numbers = Vec::new();
    let mut held = 0;
    for ((m, a), g) in groups(&at, |r| (r.m, r.a_pi)) {
        for r in g {
            let v = match (r.usable(), r.paper_counts) {
                (false, _) => {
                    reasons.push(format!(
                        "m = {m}, a = {}: {}",
                        a_label(a),
                        r.unusable_reason().unwrap_or_default()
                    ));
                    Verdict::Inconclusive
                }
                (true, None) => {
                    reasons.push(format!("m = {m}, a = {}: no centreline", a_label(a)));
                    Verdict::Inconclusive
                }
                (true, Some(p)) => {
                    let ok = p.curvature_peaks == 2
                        && p.curvature_zeros == 1
                        && p.torsion_peaks == 2
                        && p.torsion_zeros == 3
                        && p.switching_points % 2 == 1;
                    if ok {
                        held += 1;
                        Verdict::Holds
                    } else {
                        reasons.push(format!(
                            "m = {m}, a = {}: κ {} peaks / {} zeros, τ {} peaks / {} zeros, {} switching",
                            a_label(a),
                            p.curvature_peaks,
                            p.curvature_zeros,
                            p.torsion_peaks,
                            p.torsion_zeros,
                            p.switching_points
                        ));
                        Verdict::Fails
                    }
                }
            };
            verdicts.push(v);
            let p = r.paper_counts.unwrap_or_default();
            let c = r.counts.unwrap_or_default();
            numbers.push(vec![
                Datum::from(m),
                Datum::from(a_label(a)),
                Datum::from(p.curvature_peaks),
                Datum::from(p.curvature_zeros),
                Datum::from(p.torsion_peaks),
                Datum::from(p.torsion_zeros),
                Datum::from(p.switching_points),
                format!(
                    "κ {}/{}, τ {}/{}, switching {}",
                    c.curvature_peaks,
                    c.curvature_zeros,
                    c.torsion_peaks,
                    c.torsion_zeros,
                    c.switching_points
                )
                .into(),
                usable_note(r),
            ]);
        }
    }
    let verdict = combine(&verdicts);
    Claim {
        id: "mobius.centreline-counts".into(),
        title: "At k = 1e-6: κ two peaks, one zero; τ two peaks, three zeros; odd number of switching points".into(),
        statement: "If k is sufficiently small, the tangent vector to the centerline of each equilibrated band exhibits an odd number of switching points, at which κ and τ vanish simultaneously. While κ has two peaks and one zero, τ has two peaks and three zeroes".into(),
        source: "main text §3.1, Fig. curvatureTwist".into(),
        definition: "paper-convention counts (τ zeros = sign changes + touching zero at a switching point; τ peaks on the dominant side): κ 2 peaks, 1 zero; τ 2 peaks, 3 zeros; switching points odd".into(),
        verdict,
        reason: if verdicts.is_empty() {
            "no equilibria at k = 1e-6".into()
        } else if reasons.is_empty() {
            format!("all {} bands at k = 1e-6 have the predicted counts", verdicts.len())
        } else {
            reasons.join("; ")
        },
        expected: "κ 2/1, τ 2/3, switching odd".into(),
        measured: format!("{held}/{} bands match", verdicts.len()).into(),
        numbers: table(
            "Centreline counts at k = 1e-6 (paper convention; suite's closed-loop counts peaks/zeros for comparison)",
            &["m", "a", "κ peaks", "κ zeros", "τ peaks", "τ zeros", "switching points", "suite counts", "case"],
            numbers,
        ),
    }
}

fn at_pi<'a>(rows: &[&'a CaseRow], k: f64) -> Vec<&'a CaseRow> {
    rows.iter()
        .copied()
        .filter(|r| r.a_pi == 1 && same_k(r.k, k))
        .collect()
}

/// `mobius.self-intersecting-at-pi` (module docs). `rows` as in
/// [`psi_s_fraction`]'s `main`.
pub fn self_intersecting_at_pi(rows: &[&CaseRow]) -> Claim {
    let ks = [1e-1, 10f64.powf(-2.0 / 3.0)];
    let mut verdicts = Vec::new();
    let mut reasons = Vec::new();
    for &k in &ks {
        let found = at_pi(rows, k);
        if found.is_empty() {
            verdicts.push(Verdict::Inconclusive);
            reasons.push(format!("k = {}: not in the grid", k_label(k)));
        }
        for r in found {
            let v = if !r.usable() {
                reasons.push(format!(
                    "m = {}, k = {}: {}",
                    r.m,
                    k_label(k),
                    r.unusable_reason().unwrap_or_default()
                ));
                Verdict::Inconclusive
            } else if r.self_intersections > 0 {
                reasons.push(format!(
                    "m = {}, k = {}: {} intersecting face pairs",
                    r.m,
                    k_label(k),
                    r.self_intersections
                ));
                Verdict::Holds
            } else {
                reasons.push(format!(
                    "m = {}, k = {}: no self-intersection",
                    r.m,
                    k_label(k)
                ));
                Verdict::Fails
            };
            verdicts.push(v);
        }
    }
    let mut numbers = Vec::new();
    let mut all: Vec<&CaseRow> = rows.iter().copied().filter(|r| r.a_pi == 1).collect();
    all.sort_by(|a, b| a.m.cmp(&b.m).then(a.k.total_cmp(&b.k)));
    for r in &all {
        numbers.push(vec![
            Datum::from(r.m),
            Datum::from(k_label(r.k)),
            Datum::from(r.self_intersections),
            Datum::from(r.shape.map(|s| s.flatness)),
            usable_note(r),
        ]);
    }
    Claim {
        id: "mobius.self-intersecting-at-pi".into(),
        title: "At a = π, k = 0.1 and 10^(-2/3) give self-intersecting bands".into(),
        statement: "For a = π, bands made of materials with stretchabilities k = 10⁻¹ and k = 10^(-2/3) exhibit self-intersecting achiral equilibrium shapes".into(),
        source: "main text §3.1, Fig. collapseCurv".into(),
        definition: "triangle–triangle intersection test: at least one pair of faces sharing no vertex intersects, for both k".into(),
        verdict: combine(&verdicts),
        reason: reasons.join("; "),
        expected: "self-intersecting at both k".into(),
        measured: at_pi(rows, ks[0])
            .iter()
            .chain(&at_pi(rows, ks[1]))
            .map(|r| format!("{} pairs", r.self_intersections))
            .collect::<Vec<_>>()
            .join(", ")
            .into(),
        numbers: table(
            "Bands at a = π: self-intersecting face pairs and flatness (max |z'|/R)",
            &["m", "k", "intersecting face pairs", "flatness", "case"],
            numbers,
        ),
    }
}

/// `mobius.flat-annulus-at-pi` (module docs). `rows` as in
/// [`psi_s_fraction`]'s `main`.
pub fn flat_annulus_at_pi(rows: &[&CaseRow]) -> Claim {
    let k = 10f64.powf(-1.0 / 3.0);
    let found = at_pi(rows, k);
    let mut verdicts = Vec::new();
    let mut reasons = Vec::new();
    let mut numbers = Vec::new();
    if found.is_empty() {
        verdicts.push(Verdict::Inconclusive);
        reasons.push("k = 10^(-1/3) at a = π is not in the grid".to_string());
    }
    for r in &found {
        let v = match (r.usable(), r.shape) {
            (false, _) => {
                reasons.push(format!(
                    "m = {}: {}",
                    r.m,
                    r.unusable_reason().unwrap_or_default()
                ));
                Verdict::Inconclusive
            }
            (true, None) => {
                reasons.push(format!("m = {}: no final shape on disk", r.m));
                Verdict::Inconclusive
            }
            (true, Some(s)) => {
                let flat = s.flatness <= FLAT;
                let annulus = s.hole >= HOLE && s.winding != 0;
                reasons.push(format!(
                    "m = {}: max|z'|/R = {:.3} ({}), hole min r/R = {:.3}, winding {} ({}){}",
                    r.m,
                    s.flatness,
                    if flat { "flat" } else { "not flat" },
                    s.hole,
                    s.winding,
                    if annulus { "annulus" } else { "no annulus" },
                    if r.self_intersections > 0 {
                        format!(", {} intersecting face pairs", r.self_intersections)
                    } else {
                        String::new()
                    }
                ));
                if flat && annulus {
                    Verdict::Holds
                } else {
                    Verdict::Fails
                }
            }
        };
        verdicts.push(v);
        let s = r.shape.unwrap_or_default();
        numbers.push(vec![
            Datum::from(r.m),
            Datum::from(r.shape.map(|_| s.flatness)),
            Datum::from(r.shape.map(|_| s.hole)),
            Datum::from(r.shape.map(|_| s.winding as i64)),
            Datum::from(r.self_intersections),
            usable_note(r),
        ]);
    }
    Claim {
        id: "mobius.flat-annulus-at-pi".into(),
        title: "At a = π, k = 10^(-1/3) gives a flat annulus".into(),
        statement: "Additionally, the choice k = 10^(-1/3) yields not a band but a flat annulus".into(),
        source: "main text §3.1".into(),
        definition: format!(
            "principal-axes frame: max|z'| ≤ {FLAT} R (flat), min in-plane r ≥ {HOLE} R and centreline winding ≠ 0 (annulus); R = largest in-plane distance from the centroid"
        ),
        verdict: combine(&verdicts),
        reason: reasons.join("; "),
        expected: format!("max|z'|/R ≤ {FLAT}, hole").into(),
        measured: found
            .iter()
            .filter_map(|r| r.shape.map(|s| format!("{:.3}", s.flatness)))
            .collect::<Vec<_>>()
            .join(", ")
            .into(),
        numbers: table(
            "a = π, k = 10^(-1/3)",
            &["m", "max|z'|/R", "min r/R", "winding", "intersecting face pairs", "case"],
            numbers,
        ),
    }
}

//! Claims on the energies' dependence on the aspect ratio `a` (main §3.2,
//! SI §2): [`psi_s_fraction`], [`psi_decreases_with_a`],
//! [`psi_increases_with_a`] (definitions in the parent module's docs).

use super::{
    combine, groups, monotone, same_k, series, table, usable_note, Claim, K_C, PSI_S_FRACTION_BAND,
};
use crate::cases::{a_label, k_label, CaseRow};
use latcon_report::{Datum, Verdict};
use latcon_scene::mutant::Mutant;

/// `mobius.psi-s-fraction` (module docs). `rows`: every lattice,
/// Sadowsky-start, Newton equilibrium at `k = 1e-6` (main and convergence
/// sweeps); `limit`: the Richardson limit of `Ψ_s/Ψ` from the convergence
/// study, if any, with its `a/π`.
pub fn psi_s_fraction(rows: &[&CaseRow], limit: Option<(u32, f64)>) -> Claim {
    let at: Vec<&CaseRow> = rows.iter().copied().filter(|r| same_k(r.k, 1e-6)).collect();
    let mut verdicts = Vec::new();
    let mut parts = Vec::new();
    let mut numbers = Vec::new();
    let mut finest_values = Vec::new();
    for (a, g) in groups(&at, |r| r.a_pi) {
        let mut g = g;
        g.sort_by_key(|r| r.n_l);
        g.dedup_by(|x, y| x.n_l == y.n_l && x.id == y.id);
        let finest = g.iter().rev().find(|r| r.usable());
        // a finer mesh that did not give a usable equilibrium leaves the
        // group undecided (module rule), unless the finest usable one fails
        let finer_unusable = finest.map_or(0, |f| g.iter().filter(|r| r.n_l > f.n_l).count());
        for r in &g {
            let e = r.lattice.unwrap_or_default();
            numbers.push(vec![
                Datum::from(a_label(a)),
                Datum::from(r.m),
                Datum::from(r.n_l),
                Datum::from(e.psi_s / e.psi),
                Datum::from(finest.is_some_and(|f| f.id == r.id && f.sweep == r.sweep)),
                usable_note(r),
            ]);
        }
        match finest {
            None => {
                verdicts.push(Verdict::Inconclusive);
                parts.push(format!("a = {}: no usable equilibrium", a_label(a)));
            }
            Some(f) => {
                let e = f.lattice.unwrap_or_default();
                let q = e.psi_s / e.psi;
                finest_values.push(q);
                let ok = (PSI_S_FRACTION_BAND[0]..=PSI_S_FRACTION_BAND[1]).contains(&q);
                let v = match (ok, finer_unusable) {
                    (false, _) => Verdict::Fails,
                    (true, 0) => Verdict::Holds,
                    (true, _) => Verdict::Inconclusive,
                };
                verdicts.push(v);
                parts.push(format!(
                    "a = {} (N_l = {}): {:.2} %{}",
                    a_label(a),
                    f.n_l,
                    100.0 * q,
                    match v {
                        Verdict::Fails => " (outside)".to_string(),
                        Verdict::Holds => String::new(),
                        Verdict::Inconclusive =>
                            format!(" (inside, but {finer_unusable} finer mesh(es) not usable)"),
                    }
                ));
            }
        }
    }
    let verdict = combine(&verdicts);
    let mut reason = if parts.is_empty() {
        "no equilibria at k = 1e-6".to_string()
    } else {
        format!("Ψ_s/Ψ at the finest mesh: {}", parts.join(", "))
    };
    // resolution dependence, where there are several meshes of one
    // realised a (N_l/m fixed; meshes of another realised a would mix the
    // resolution with the aspect ratio)
    for (a, g) in groups(&at, |r| r.a_pi) {
        let mut u: Vec<&CaseRow> = g.into_iter().filter(|r| r.usable()).collect();
        u.sort_by_key(|r| r.n_l);
        let finest_a = u.last().map_or(f64::NAN, |f| f.a);
        let other_a = u
            .iter()
            .filter(|r| (r.a / finest_a - 1.0).abs() > 1e-9)
            .count();
        u.retain(|r| (r.a / finest_a - 1.0).abs() <= 1e-9);
        if other_a > 0 {
            reason += &format!(
                "; at a = {} {other_a} mesh(es) of another realised a are not compared with the finest",
                a_label(a)
            );
        }
        if let (Some(c), Some(f)) = (u.first(), u.last()) {
            if c.n_l != f.n_l {
                let q = |r: &CaseRow| r.lattice.map_or(f64::NAN, |e| e.psi_s / e.psi);
                reason += &format!(
                    "; at a = {} it {} with resolution: {:.2} % (N_l = {}) → {:.2} % (N_l = {})",
                    a_label(a),
                    if q(f) >= q(c) { "grows" } else { "falls" },
                    100.0 * q(c),
                    c.n_l,
                    100.0 * q(f),
                    f.n_l
                );
            }
        }
    }
    if let Some((a, l)) = limit {
        reason += &format!(
            ", Richardson limit at a = {}: {:.2} %",
            a_label(a),
            100.0 * l
        );
    }
    let measured = if finest_values.is_empty() {
        Datum::Null
    } else {
        let lo = finest_values.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = finest_values
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        format!("{:.2} % – {:.2} %", 100.0 * lo, 100.0 * hi).into()
    };
    Claim {
        id: "mobius.psi-s-fraction".into(),
        title: "At k = 1e-6, Ψ_s is about 1 % of Ψ".into(),
        statement: "for k = 10⁻⁶, Ψ_s is approximately 1 % of Ψ, indicating that the choice k = 10⁻⁶ provides a very close approximation to unstretchability".into(),
        source: "SI §2 Model validation".into(),
        definition: format!(
            "Ψ_s/Ψ within [{} %, {} %] (a factor 2 of 1 %) at the finest usable mesh of every a",
            100.0 * PSI_S_FRACTION_BAND[0],
            100.0 * PSI_S_FRACTION_BAND[1]
        ),
        verdict,
        reason,
        expected: "≈ 1 %".into(),
        measured,
        numbers: table(
            "Ψ_s/Ψ at k = 1e-6",
            &["a", "m", "N_l", "Ψ_s/Ψ", "finest usable", "case"],
            numbers,
        ),
    }
}

/// `mobius.psi-decreases-with-a` (module docs). `rows` as in
/// [`psi_s_fraction`]'s `main`.
pub fn psi_decreases_with_a(rows: &[&CaseRow], mutant: Option<Mutant>) -> Claim {
    let below: Vec<&CaseRow> = rows.iter().copied().filter(|r| r.k < K_C).collect();
    let mut verdicts = Vec::new();
    let mut reasons = Vec::new();
    let mut numbers = Vec::new();
    let mut held = 0;
    for ((m, kbits), mut g) in groups(&below, |r| (series(r), r.k.to_bits())) {
        let k = f64::from_bits(kbits);
        g.sort_by_key(|r| r.a_pi);
        let seq: Vec<(String, f64, bool)> = g
            .iter()
            .map(|r| (a_label(r.a_pi), r.psi().unwrap_or(f64::NAN), r.usable()))
            .collect();
        if g.len() < 2 {
            continue;
        }
        let (v, viol, missing) = monotone(&seq, true, mutant);
        match v {
            Verdict::Holds => held += 1,
            Verdict::Fails => reasons.push(format!(
                "{m}, k = {}: Ψ does not decrease at {}",
                k_label(k),
                viol.join(", ")
            )),
            Verdict::Inconclusive => reasons.push(format!(
                "{m}, k = {}: {missing} case(s) not usable",
                k_label(k)
            )),
        }
        verdicts.push(v);
        for r in &g {
            numbers.push(vec![
                Datum::from(m.as_str()),
                Datum::from(k_label(k)),
                Datum::from(a_label(r.a_pi)),
                Datum::from(r.psi()),
                usable_note(r),
            ]);
        }
    }
    let verdict = combine(&verdicts);
    Claim {
        id: "mobius.psi-decreases-with-a".into(),
        title: "Below k_c ≈ 1e-2, Ψ decreases monotonically with a".into(),
        statement: "For each k less than k_c, Ψ decreases monotonically with a".into(),
        source: "main text §3.2 Energy measures".into(),
        definition:
            "Ψ strictly decreasing in a along each series (one m, or the paper-resolution sweep) at k < 1e-2, usable equilibria".into(),
        verdict,
        reason: if verdicts.is_empty() {
            "no k below k_c with two or more a".into()
        } else if reasons.is_empty() {
            format!(
                "Ψ decreases strictly with a in all {} series",
                verdicts.len()
            )
        } else {
            reasons.join("; ")
        },
        expected: "Ψ decreasing in a for every k < 1e-2".into(),
        measured: format!("{held}/{} series hold", verdicts.len()).into(),
        numbers: table(
            "Ψ along a for k < k_c",
            &["series", "k", "a", "Ψ", "case"],
            numbers,
        ),
    }
}

/// `mobius.psi-increases-with-a` (module docs). `rows` as in
/// [`psi_s_fraction`]'s `main`.
pub fn psi_increases_with_a(rows: &[&CaseRow]) -> Claim {
    let mut verdicts = Vec::new();
    let mut reasons = Vec::new();
    let mut numbers = Vec::new();
    for (m, g) in groups(rows, series) {
        let mut a_values: Vec<u32> = g.iter().map(|r| r.a_pi).collect();
        a_values.sort();
        a_values.dedup();
        if a_values.len() < 2 {
            continue;
        }
        let (a1, a2) = (a_values[0], a_values[1]);
        let pair = |k: f64| {
            let find = |a: u32| g.iter().find(|r| r.a_pi == a && same_k(r.k, k)).copied();
            find(a1).zip(find(a2))
        };
        let mut ks: Vec<f64> = g.iter().map(|r| r.k).collect();
        ks.sort_by(f64::total_cmp);
        ks.dedup();
        // the contrast: smallest relative decrease below k_c
        let mut contrast = f64::INFINITY;
        for &k in ks.iter().filter(|&&k| k < K_C) {
            if let Some((r1, r2)) = pair(k) {
                if r1.usable() && r2.usable() {
                    let (p1, p2) = (r1.psi().unwrap_or(f64::NAN), r2.psi().unwrap_or(f64::NAN));
                    contrast = contrast.min((p1 - p2) / p1);
                }
            }
        }
        for &k in ks.iter().filter(|&&k| k > K_C) {
            let Some((r1, r2)) = pair(k) else { continue };
            let (p1, p2) = (r1.psi().unwrap_or(f64::NAN), r2.psi().unwrap_or(f64::NAN));
            let rise = (p2 - p1) / p1;
            let v = if !(r1.usable() && r2.usable()) {
                reasons.push(format!(
                    "{m}, k = {}: a case is not usable ({})",
                    k_label(k),
                    r1.unusable_reason()
                        .or(r2.unusable_reason())
                        .unwrap_or_default()
                ));
                Verdict::Inconclusive
            } else if !rise.is_finite() {
                reasons.push(format!("{m}, k = {}: Ψ is not finite", k_label(k)));
                Verdict::Inconclusive
            } else if rise <= 0.0 {
                reasons.push(format!(
                    "{m}, k = {}: Ψ falls from a = {} to {} by {:.1} %",
                    k_label(k),
                    a_label(a1),
                    a_label(a2),
                    -100.0 * rise
                ));
                Verdict::Fails
            } else if !contrast.is_finite() {
                reasons.push(format!(
                    "{m}, k = {}: Ψ rises by {:.1} %, but there is no k < k_c to compare its size with",
                    k_label(k),
                    100.0 * rise
                ));
                Verdict::Inconclusive
            } else if rise >= contrast {
                reasons.push(format!(
                    "{m}, k = {}: Ψ rises by {:.1} %, not weakly (below k_c it falls by at least {:.1} %)",
                    k_label(k),
                    100.0 * rise,
                    100.0 * contrast
                ));
                Verdict::Fails
            } else {
                reasons.push(format!(
                    "{m}, k = {}: Ψ rises by {:.1} % (below k_c it falls by ≥ {:.1} %)",
                    k_label(k),
                    100.0 * rise,
                    100.0 * contrast
                ));
                Verdict::Holds
            };
            verdicts.push(v);
            numbers.push(vec![
                Datum::from(m.as_str()),
                Datum::from(k_label(k)),
                Datum::from(p1),
                Datum::from(p2),
                Datum::from(rise),
                Datum::from(if contrast.is_finite() {
                    Some(contrast)
                } else {
                    None
                }),
                format!(
                    "{}; {}",
                    usable_note(r1).display(),
                    usable_note(r2).display()
                )
                .into(),
            ]);
        }
    }
    let verdict = combine(&verdicts);
    Claim {
        id: "mobius.psi-increases-with-a".into(),
        title: "Above k_c, at small a, Ψ increases weakly with a".into(),
        statement: "for k > k_c and a sufficiently small, Ψ appears to increase, albeit weakly, with increasing a".into(),
        source: "main text §3.2 Energy measures".into(),
        definition: "for every k > 1e-2 with both: Ψ(2π) > Ψ(π), by less (relatively) than the smallest decrease Ψ(π) → Ψ(2π) among k < 1e-2".into(),
        verdict,
        reason: if verdicts.is_empty() {
            "no k above k_c at the two smallest a".into()
        } else {
            reasons.join("; ")
        },
        expected: "0 < ΔΨ/Ψ < (decrease below k_c)".into(),
        measured: numbers
            .iter()
            .filter_map(|r| r[4].as_f64())
            .map(|x| format!("{:+.1} %", 100.0 * x))
            .collect::<Vec<_>>()
            .join(", ")
            .into(),
        numbers: table(
            "Ψ at the two smallest a for k > k_c",
            &["series", "k", "Ψ(π)", "Ψ(2π)", "relative rise", "smallest relative fall below k_c", "cases"],
            numbers,
        ),
    }
}

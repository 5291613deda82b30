//! The paper's claims about Möbius bands, evaluated on the study's results
//! (deliverable 3). Each claim is a hypothesis: an evaluator is a pure
//! function of a table of case rows (or of the mesh-convergence study) that
//! returns a [`Claim`] with the numbers it rests on, a verdict (holds /
//! fails / inconclusive) and the reason.
//!
//! Common rules:
//! * a case counts only if it is *usable* ([`CaseRow::usable`]: finished,
//!   converged, not a saddle); a case that is not makes the claim
//!   **inconclusive** for the group it belongs to (an `a`, a `k`) unless
//!   the usable cases already contradict it — never "holds";
//! * self-intersecting shapes are usable (the paper's lattice has no
//!   self-contact either);
//! * claims over several groups or resolutions: **fails** if any group
//!   fails, else **inconclusive** if any is inconclusive, else **holds**;
//!   no data at all is inconclusive;
//! * every threshold below is a named constant, stated in the claim's
//!   definition and in the declared table of [`super::rules`], which says
//!   when each was set (not all before the first results).
//!
//! Not a claim: main §3.2's "Ψ decreases monotonically as k increases"
//! (read as `Ψ/k`, what Fig. Moebius_energy plots) is an identity for
//! minima on one branch (`d(Ψ/k)/dk = −Ψ_s/k² ≤ 0`, and `Ψ(k₂)/k₂ ≤
//! Ψ(k₁)/k₁` between global minima by minimality); raw `Ψ` cannot decrease
//! (`dΨ/dk = Ψ_b/k ≥ 0`). What can fail is its premise, tested by
//! [`super::minimality`].
//!
//! The claims (ids `mobius.<name>`):
//! * [`psi_s_fraction`] — SI §2: "for k = 10⁻⁶, Ψ_s is approximately 1 %
//!   of Ψ": `Ψ_s/Ψ ∈ [0.5 %, 2 %]` (within a factor 2) at the finest
//!   resolution available for each `a`;
//! * [`psi_decreases_with_a`] — main §3.2: "for each k < k_c ≈ 10⁻², Ψ
//!   decreases monotonically with a";
//! * [`psi_increases_with_a`] — main §3.2: "for k > k_c and a sufficiently
//!   small, Ψ appears to increase, albeit weakly, with increasing a":
//!   `Ψ(2π) > Ψ(π)` for every `k > k_c` with both, and weakly: the relative
//!   increase is below the smallest relative *decrease* from `π` to `2π`
//!   among `k < k_c` (the contrast the paper draws);
//! * [`centreline_counts`] — main §3.1: at `k = 10⁻⁶` "κ has two peaks and
//!   one zero, τ two peaks and three zeros", an odd number of switching
//!   points; counted in the paper's convention ([`PaperCounts`]);
//! * [`mesh_converged`] — SI §2: "N_l in the range 173 < N_l < 347
//!   produces converged results": between the meshes nearest `N_l = 174`
//!   and `348`, `|ΔΨ|/Ψ ≤ 1 %` at every `k` of the study, and at the
//!   smallest `k` `∫κ² ds`, `∫τ² ds` change by `≤ 5 %` and the centreline
//!   moves by an RMS distance `≤ 0.02 w` (best relabelling and rigid
//!   motion);
//! * [`self_intersecting_at_pi`] — main §3.1: at `a = π`, `k = 10⁻¹` and
//!   `10^(-2/3)` self-intersect (triangle–triangle test);
//! * [`flat_annulus_at_pi`] — main §3.1: at `a = π`, `k = 10^(-1/3)` gives
//!   a flat annulus: in the principal-axes frame `max |z'| ≤ 0.05 R`
//!   (flat), the in-plane projection leaves a hole `min r ≥ 0.05 R` and
//!   the centreline winds around it (annulus);
//! * [`bending_agreement`] — SI §3.3: "for k ≲ 10^(-5/3)" the lattice and
//!   the Canham–Helfrich bending energies "coincide" — with the SI's
//!   printed moduli, and with the `lattice-exact` set: on the lattice's
//!   own equilibria `|Ψ_b^cont − Ψ_b^lat|/Ψ_b^lat ≤ 10 %`;
//! * [`area_stretch_below_lattice`] — SI §3.3: the continuum stretching
//!   energy due to dilatation is "consistently of lower magnitude" than the
//!   lattice's: `Ψ_s^area < Ψ_s^lat` on every lattice equilibrium;
//! * [`stvk_closes_gap`] — the study's own question: does a full membrane
//!   law (St Venant–Kirchhoff, Seung–Nelson Lamé constants) account for the
//!   lattice's stretching energy: `|Ψ_s^StVK/Ψ_s^lat − 1| ≤ 10 %` on every
//!   lattice equilibrium.

use serde::{Deserialize, Serialize};

use super::cases::{a_label, k_label, CaseRow};
use super::convergence::ConvergenceStudy;
use crate::report::{CheckRow, Datum, Table, Tolerance, Verdict};

/// `k_c ≈ 10⁻²` (main §3.2).
pub const K_C: f64 = 1e-2;
/// `10^(-5/3)`: below it the SI finds lattice and continuum bending to
/// coincide.
pub fn k_agree() -> f64 {
    10f64.powf(-5.0 / 3.0)
}
/// "Approximately 1 %": within a factor 2.
pub const PSI_S_FRACTION_BAND: [f64; 2] = [0.005, 0.02];
/// Largest `|ΔΨ|/Ψ` between `N_l ≈ 174` and `348` for "converged".
pub const CONVERGED_ENERGY: f64 = 0.01;
/// Largest relative change of `∫κ² ds`, `∫τ² ds` for "unchanged".
pub const CONVERGED_CURVE: f64 = 0.05;
/// Largest centreline RMS displacement (units of `w`) for "unchanged".
pub const CONVERGED_SHAPE: f64 = 0.02;
/// Flat: `max |z'| ≤ FLAT · R`.
pub const FLAT: f64 = 0.05;
/// Annulus: `min r ≥ HOLE · R`.
pub const HOLE: f64 = 0.05;
/// "Coincide": relative bending-energy difference at most this.
pub const AGREE: f64 = 0.10;
/// A membrane law accounts for the lattice's stretching energy within this.
pub const STRETCH_AGREE: f64 = 0.10;

/// One evaluated claim.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Claim {
    /// `mobius.<name>`.
    pub id: String,
    pub title: String,
    /// The paper's statement, quoted or closely paraphrased.
    pub statement: String,
    /// Where in the paper.
    pub source: String,
    /// How the study tests it (thresholds).
    pub definition: String,
    pub verdict: Verdict,
    pub reason: String,
    /// What the claim predicts, as shown in the claims table.
    pub expected: Datum,
    /// The key measurement.
    pub measured: Datum,
    /// The numbers the verdict rests on.
    pub numbers: Table,
}

impl Claim {
    /// The claims table row.
    pub fn check_row(&self) -> CheckRow {
        CheckRow {
            id: self.id.clone(),
            title: self.title.clone(),
            expected: self.expected.clone(),
            measured: self.measured.clone(),
            tolerance: Tolerance::Text(self.definition.clone()),
            pass: self.verdict == Verdict::Holds,
            verdict: self.verdict,
            note: self.reason.clone(),
        }
    }
}

/// Fails if any fails, else inconclusive if any is (or there are none),
/// else holds.
pub fn combine(verdicts: &[Verdict]) -> Verdict {
    if verdicts.contains(&Verdict::Fails) {
        Verdict::Fails
    } else if verdicts.is_empty() || verdicts.contains(&Verdict::Inconclusive) {
        Verdict::Inconclusive
    } else {
        Verdict::Holds
    }
}

fn table(caption: &str, columns: &[&str], rows: Vec<Vec<Datum>>) -> Table {
    Table {
        caption: caption.into(),
        columns: columns.iter().map(|c| c.to_string()).collect(),
        rows,
    }
}

/// `k` values are the sweep grid's numbers, recorded as such: equal or not.
fn same_k(a: f64, b: f64) -> bool {
    a == b
}

/// Groups `rows` by `key`, keys sorted.
fn groups<'a, K: Ord + Clone>(
    rows: &[&'a CaseRow],
    key: impl Fn(&CaseRow) -> K,
) -> Vec<(K, Vec<&'a CaseRow>)> {
    let mut out: Vec<(K, Vec<&CaseRow>)> = Vec::new();
    for r in rows {
        let k = key(r);
        match out.iter_mut().find(|(g, _)| *g == k) {
            Some((_, v)) => v.push(r),
            None => out.push((k, vec![r])),
        }
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}

fn usable_note(r: &CaseRow) -> Datum {
    let by = if r.method.is_empty() || r.method == "newton" {
        String::new()
    } else {
        format!(" ({} stands in)", r.method)
    };
    match r.unusable_reason() {
        None if r.self_intersections > 0 => format!("usable (self-intersecting){by}").into(),
        None => format!("usable{by}").into(),
        Some(why) => why.into(),
    }
}

/// Verdict of "`value` strictly monotone (decreasing if `decreasing`)
/// along `seq`" where `seq` holds `(label, value, usable)` in axis order.
/// Returns the verdict and the violations (label pairs).
fn monotone(seq: &[(String, f64, bool)], decreasing: bool) -> (Verdict, Vec<String>, usize) {
    let mut good: Vec<&(String, f64, bool)> =
        seq.iter().filter(|s| s.2 && s.1.is_finite()).collect();
    if latcon::mutant::is_active(latcon::mutant::Mutant::StudyAxesReversed) {
        good.reverse();
    }
    let violations: Vec<String> = good
        .windows(2)
        .filter(|w| {
            if decreasing {
                w[1].1 >= w[0].1
            } else {
                w[1].1 <= w[0].1
            }
        })
        .map(|w| format!("{} → {}", w[0].0, w[1].0))
        .collect();
    let missing = seq.len() - good.len();
    let v = if !violations.is_empty() {
        Verdict::Fails
    } else if missing > 0 || good.len() < 2 {
        Verdict::Inconclusive
    } else {
        Verdict::Holds
    };
    (v, violations, missing)
}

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
pub fn psi_decreases_with_a(rows: &[&CaseRow]) -> Claim {
    let below: Vec<&CaseRow> = rows.iter().copied().filter(|r| r.k < K_C).collect();
    let mut verdicts = Vec::new();
    let mut reasons = Vec::new();
    let mut numbers = Vec::new();
    let mut held = 0;
    for ((m, kbits), mut g) in groups(&below, |r| (r.m, r.k.to_bits())) {
        let k = f64::from_bits(kbits);
        g.sort_by_key(|r| r.a_pi);
        let seq: Vec<(String, f64, bool)> = g
            .iter()
            .map(|r| (a_label(r.a_pi), r.psi().unwrap_or(f64::NAN), r.usable()))
            .collect();
        if g.len() < 2 {
            continue;
        }
        let (v, viol, missing) = monotone(&seq, true);
        match v {
            Verdict::Holds => held += 1,
            Verdict::Fails => reasons.push(format!(
                "m = {m}, k = {}: Ψ does not decrease at {}",
                k_label(k),
                viol.join(", ")
            )),
            Verdict::Inconclusive => reasons.push(format!(
                "m = {m}, k = {}: {missing} case(s) not usable",
                k_label(k)
            )),
        }
        verdicts.push(v);
        for r in &g {
            numbers.push(vec![
                Datum::from(m),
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
            "Ψ strictly decreasing in a along each (m, k < 1e-2) series of usable equilibria".into(),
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
            &["m", "k", "a", "Ψ", "case"],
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
    for (m, g) in groups(rows, |r| r.m) {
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
                    "m = {m}, k = {}: a case is not usable ({})",
                    k_label(k),
                    r1.unusable_reason()
                        .or(r2.unusable_reason())
                        .unwrap_or_default()
                ));
                Verdict::Inconclusive
            } else if !rise.is_finite() {
                reasons.push(format!("m = {m}, k = {}: Ψ is not finite", k_label(k)));
                Verdict::Inconclusive
            } else if rise <= 0.0 {
                reasons.push(format!(
                    "m = {m}, k = {}: Ψ falls from a = {} to {} by {:.1} %",
                    k_label(k),
                    a_label(a1),
                    a_label(a2),
                    -100.0 * rise
                ));
                Verdict::Fails
            } else if !contrast.is_finite() {
                reasons.push(format!(
                    "m = {m}, k = {}: Ψ rises by {:.1} %, but there is no k < k_c to compare its size with",
                    k_label(k),
                    100.0 * rise
                ));
                Verdict::Inconclusive
            } else if rise >= contrast {
                reasons.push(format!(
                    "m = {m}, k = {}: Ψ rises by {:.1} %, not weakly (below k_c it falls by at least {:.1} %)",
                    k_label(k),
                    100.0 * rise,
                    100.0 * contrast
                ));
                Verdict::Fails
            } else {
                reasons.push(format!(
                    "m = {m}, k = {}: Ψ rises by {:.1} % (below k_c it falls by ≥ {:.1} %)",
                    k_label(k),
                    100.0 * rise,
                    100.0 * contrast
                ));
                Verdict::Holds
            };
            verdicts.push(v);
            numbers.push(vec![
                Datum::from(m),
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
            &["m", "k", "Ψ(π)", "Ψ(2π)", "relative rise", "smallest relative fall below k_c", "cases"],
            numbers,
        ),
    }
}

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

/// `mobius.mesh-converged` (module docs).
pub fn mesh_converged(study: Option<&ConvergenceStudy>) -> Claim {
    let mut claim = Claim {
        id: "mobius.mesh-converged".into(),
        title: "N_l between 173 and 347 gives converged results".into(),
        statement: "the shapes of bands made of effectively unstretchable materials remain unchanged on increasing N_l from 173 to 347, demonstrating that a choice of N_l in the range 173 < N_l < 347 produces converged results".into(),
        source: "SI §2 Model validation, Fig. convergence".into(),
        definition: format!(
            "between N_l ≈ 174 and ≈ 348: |ΔΨ|/Ψ ≤ {} % at every k; at the smallest k also ∫κ² ds and ∫τ² ds within {} % and centreline RMS displacement ≤ {} w",
            100.0 * CONVERGED_ENERGY,
            100.0 * CONVERGED_CURVE,
            CONVERGED_SHAPE
        ),
        verdict: Verdict::Inconclusive,
        reason: String::new(),
        expected: "unchanged from N_l = 173 to 347".into(),
        measured: Datum::Null,
        numbers: Table::default(),
    };
    let Some(study) = study else {
        claim.reason = "no mesh-convergence study".into();
        return claim;
    };
    let mut verdicts = Vec::new();
    let mut reasons = Vec::new();
    let mut numbers = Vec::new();
    let mut energy_changes = Vec::new();
    for (i, at) in study.per_k.iter().enumerate() {
        let (Some(c), Some(f)) = (at.level_near(174), at.level_near(348)) else {
            verdicts.push(Verdict::Inconclusive);
            reasons.push(format!("k = {}: no usable meshes", k_label(at.k)));
            continue;
        };
        if c.n_l.abs_diff(174) > 10 || f.n_l.abs_diff(348) > 10 || c.n_l == f.n_l {
            verdicts.push(Verdict::Inconclusive);
            reasons.push(format!(
                "k = {}: the usable meshes (N_l = {} … {}) do not span 173 → 347",
                k_label(at.k),
                c.n_l,
                f.n_l
            ));
            continue;
        }
        let rel = |x: f64, y: f64| ((y - x) / y).abs();
        let de = rel(c.psi, f.psi);
        energy_changes.push(de);
        let mut row = vec![
            Datum::from(k_label(at.k)),
            Datum::from(c.n_l),
            Datum::from(f.n_l),
            Datum::from(de),
        ];
        let mut ok = de <= CONVERGED_ENERGY;
        if !ok {
            reasons.push(format!(
                "k = {}: Ψ changes by {:.2} %",
                k_label(at.k),
                100.0 * de
            ));
        }
        if i == 0 {
            let dk = rel(c.kappa_l2, f.kappa_l2);
            let dt = rel(c.tau_l2, f.tau_l2);
            let shape = at
                .distances
                .iter()
                .find(|d| d.n_l_a == c.n_l && d.n_l_b == f.n_l)
                .map(|d| d.rms);
            row.push(Datum::from(dk));
            row.push(Datum::from(dt));
            row.push(Datum::from(shape));
            if !(dk.is_finite() && dt.is_finite()) {
                verdicts.push(Verdict::Inconclusive);
                reasons.push(format!("k = {}: no centreline curvature", k_label(at.k)));
            } else if dk > CONVERGED_CURVE || dt > CONVERGED_CURVE {
                ok = false;
                reasons.push(format!(
                    "k = {}: ∫κ² ds changes by {:.1} %, ∫τ² ds by {:.1} %",
                    k_label(at.k),
                    100.0 * dk,
                    100.0 * dt
                ));
            }
            match shape {
                Some(s) if s > CONVERGED_SHAPE => {
                    ok = false;
                    reasons.push(format!(
                        "k = {}: the centreline moves by {s:.3} w (RMS)",
                        k_label(at.k)
                    ));
                }
                Some(_) => {}
                None => {
                    verdicts.push(Verdict::Inconclusive);
                    reasons.push(format!("k = {}: no centreline distance", k_label(at.k)));
                }
            }
        } else {
            row.extend([Datum::Null, Datum::Null, Datum::Null]);
        }
        if let Some(s) = at.sequence("psi") {
            row.push(Datum::from(
                s.error_estimates
                    .iter()
                    .zip(&s.n_l)
                    .find(|(_, n)| **n == c.n_l)
                    .and_then(|(e, _)| *e),
            ));
        } else {
            row.push(Datum::Null);
        }
        verdicts.push(if ok { Verdict::Holds } else { Verdict::Fails });
        numbers.push(row);
    }
    claim.verdict = combine(&verdicts);
    if study.a_spread > 1e-9 {
        reasons.push(format!(
            "note: the realised a varies by {:.1e} between the meshes",
            study.a_spread
        ));
    }
    claim.reason = if reasons.is_empty() {
        format!(
            "at a = {}, every criterion holds between N_l ≈ 174 and 348",
            a_label(study.a_pi)
        )
    } else {
        reasons.join("; ")
    };
    claim.measured = if energy_changes.is_empty() {
        Datum::Null
    } else {
        format!(
            "|ΔΨ|/Ψ ≤ {:.2} %",
            100.0 * energy_changes.iter().copied().fold(0.0, f64::max)
        )
        .into()
    };
    claim.numbers = table(
        &format!(
            "Changes from N_l ≈ 174 to ≈ 348 at a = {} (shape criteria at the smallest k)",
            a_label(study.a_pi)
        ),
        &[
            "k",
            "N_l (coarse)",
            "N_l (fine)",
            "|ΔΨ|/Ψ",
            "|Δ∫κ²|/∫κ²",
            "|Δ∫τ²|/∫τ²",
            "centreline RMS shift (w)",
            "Richardson error estimate of Ψ at the coarse mesh",
        ],
        numbers,
    );
    claim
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

/// Which continuum moduli a bending comparison uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModuliUsed {
    Si,
    LatticeExact,
}

/// `mobius.bending-agreement-<set>` (module docs). `rows`: lattice
/// equilibria with [`ShapeData`](super::cases::ShapeData).
pub fn bending_agreement(rows: &[&CaseRow], set: ModuliUsed) -> Claim {
    let name = match set {
        ModuliUsed::Si => "si",
        ModuliUsed::LatticeExact => "lattice-exact",
    };
    let limit = k_agree();
    let mut worst: Option<(f64, String)> = None;
    let mut above: Option<(f64, String)> = None;
    let mut missing = 0;
    let mut numbers = Vec::new();
    let mut sorted: Vec<&CaseRow> = rows.to_vec();
    sorted.sort_by(|a, b| {
        a.m.cmp(&b.m)
            .then(a.a_pi.cmp(&b.a_pi))
            .then(a.k.total_cmp(&b.k))
    });
    for r in &sorted {
        let (Some(e), Some(s)) = (r.lattice, r.shape) else {
            if r.k <= limit {
                missing += 1;
            }
            continue;
        };
        let b = match set {
            ModuliUsed::Si => s.bending_si,
            ModuliUsed::LatticeExact => s.bending_exact,
        };
        let dev = (b.psi_b - e.psi_b) / e.psi_b;
        numbers.push(vec![
            Datum::from(r.m),
            Datum::from(a_label(r.a_pi)),
            Datum::from(k_label(r.k)),
            Datum::from(e.psi_b),
            Datum::from(b.psi_b),
            Datum::from(b.psi_b_h2),
            Datum::from(b.psi_b_k),
            Datum::from(dev),
            usable_note(r),
        ]);
        // a non-finite deviation (no bending energy) cannot support the claim
        if !r.usable() || !dev.is_finite() {
            if r.k <= limit {
                missing += 1;
            }
            continue;
        }
        let slot = if r.k <= limit { &mut worst } else { &mut above };
        if slot.as_ref().is_none_or(|w| dev.abs() > w.0.abs()) {
            *slot = Some((dev, r.label()));
        }
    }
    let (verdict, reason) = match &worst {
        Some((d, at)) if d.abs() > AGREE => (
            Verdict::Fails,
            format!(
                "largest deviation for k ≤ 10^(-5/3): {:+.1} % at {at}",
                100.0 * d
            ),
        ),
        Some(_) if missing > 0 => (
            Verdict::Inconclusive,
            format!("{missing} case(s) with k ≤ 10^(-5/3) not usable or without a shape"),
        ),
        Some((d, at)) => (
            Verdict::Holds,
            format!(
                "largest deviation for k ≤ 10^(-5/3): {:+.1} % at {at}",
                100.0 * d
            ),
        ),
        None => (
            Verdict::Inconclusive,
            "no usable equilibria with k ≤ 10^(-5/3)".into(),
        ),
    };
    let reason = match &above {
        Some((d, at)) => format!(
            "{reason}; above 10^(-5/3) the largest is {:+.1} % at {at}",
            100.0 * d
        ),
        None => reason,
    };
    Claim {
        id: format!("mobius.bending-agreement-{name}"),
        title: format!(
            "Lattice and continuum Ψ_b coincide for k ≲ 10^(-5/3) ({} moduli)",
            if set == ModuliUsed::Si { "SI's printed" } else { "lattice-exact" }
        ),
        statement: "For k ≲ 10^(-5/3), the dimensionless bending energy Ψ_b computed from the Canham–Helfrich functional (eq. EBcurv03, moduli eq. moduli01) and its counterpart for the discrete lattice (eq. EB) coincide".into(),
        source: "SI §3.3 Numerical results, Fig. Lattice_vs_cont(a–c)".into(),
        definition: format!(
            "continuum vertex bending with the `{name}` moduli on each lattice equilibrium: |Ψ_b^cont − Ψ_b^lat|/Ψ_b^lat ≤ {} % for every usable case with k ≤ 10^(-5/3)",
            100.0 * AGREE
        ),
        verdict,
        reason,
        expected: "Ψ_b^cont/Ψ_b^lat = 1".into(),
        measured: worst
            .map(|(d, _)| Datum::from(1.0 + d))
            .unwrap_or(Datum::Null),
        numbers: table(
            &format!("Bending energy on the lattice's equilibria: lattice vs continuum ({name} moduli)"),
            &["m", "a", "k", "Ψ_b lattice", "Ψ_b continuum", "H² part", "K part", "relative deviation", "case"],
            numbers,
        ),
    }
}

/// `mobius.area-stretch-below-lattice` and `mobius.stvk-closes-gap`
/// share this: the ratio of a membrane law's `Ψ_s` to the lattice's.
fn stretch_ratios(rows: &[&CaseRow], stvk: bool) -> (Vec<Vec<Datum>>, Vec<(f64, String)>, usize) {
    let mut numbers = Vec::new();
    let mut ratios = Vec::new();
    let mut missing = 0;
    let mut sorted: Vec<&CaseRow> = rows.to_vec();
    sorted.sort_by(|a, b| {
        a.m.cmp(&b.m)
            .then(a.a_pi.cmp(&b.a_pi))
            .then(a.k.total_cmp(&b.k))
    });
    for r in sorted {
        let (Some(e), Some(s)) = (r.lattice, r.shape) else {
            missing += 1;
            continue;
        };
        let law = if stvk { s.psi_s_stvk } else { s.psi_s_area };
        let q = law / e.psi_s;
        numbers.push(vec![
            Datum::from(r.m),
            Datum::from(a_label(r.a_pi)),
            Datum::from(k_label(r.k)),
            Datum::from(e.psi_s),
            Datum::from(s.psi_s_area),
            Datum::from(s.psi_s_stvk),
            Datum::from(q),
            usable_note(r),
        ]);
        if r.usable() {
            ratios.push((q, r.label()));
        } else {
            missing += 1;
        }
    }
    (numbers, ratios, missing)
}

const STRETCH_COLUMNS: [&str; 8] = [
    "m",
    "a",
    "k",
    "Ψ_s lattice",
    "Ψ_s area law",
    "Ψ_s StVK",
    "ratio",
    "case",
];

/// `mobius.area-stretch-below-lattice` (module docs).
pub fn area_stretch_below_lattice(rows: &[&CaseRow]) -> Claim {
    let (numbers, ratios, missing) = stretch_ratios(rows, false);
    let above: Vec<&(f64, String)> = ratios
        .iter()
        .filter(|r| r.0.is_nan() || r.0 >= 1.0)
        .collect();
    let hi = ratios.iter().map(|r| r.0).fold(f64::NEG_INFINITY, f64::max);
    let lo = ratios.iter().map(|r| r.0).fold(f64::INFINITY, f64::min);
    let (verdict, reason) = if !above.is_empty() {
        (
            Verdict::Fails,
            format!(
                "Ψ_s^area ≥ Ψ_s^lat at {}",
                above
                    .iter()
                    .map(|r| format!("{} ({:.2})", r.1, r.0))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )
    } else if ratios.is_empty() {
        (
            Verdict::Inconclusive,
            "no usable equilibria with shapes".into(),
        )
    } else if missing > 0 {
        (
            Verdict::Inconclusive,
            format!(
                "below in all {} usable cases (ratio {lo:.3} – {hi:.3}), {missing} not usable",
                ratios.len()
            ),
        )
    } else {
        (
            Verdict::Holds,
            format!(
                "Ψ_s^area/Ψ_s^lat = {lo:.3} – {hi:.3} over {} equilibria",
                ratios.len()
            ),
        )
    };
    Claim {
        id: "mobius.area-stretch-below-lattice".into(),
        title: "The continuum area-stretching energy is below the lattice's stretching energy".into(),
        statement: "the dimensionless stretching energy due to dilatation is consistently of lower magnitude than that of the lattice model, both energy functionals exhibit the same trend".into(),
        source: "SI §3.3 Numerical results, Fig. Lattice_vs_cont(d)".into(),
        definition: "area law 2μ_s ε² (μ_s = √3k_l/2) on each lattice equilibrium: Ψ_s^area/Ψ_s^lat < 1 in every usable case".into(),
        verdict,
        reason,
        expected: "ratio < 1".into(),
        measured: if ratios.is_empty() { Datum::Null } else { format!("{lo:.3} – {hi:.3}").into() },
        numbers: table("Stretching energies on the lattice's equilibria", &STRETCH_COLUMNS, numbers),
    }
}

/// `mobius.stvk-closes-gap` (module docs).
pub fn stvk_closes_gap(rows: &[&CaseRow]) -> Claim {
    let (numbers, ratios, missing) = stretch_ratios(rows, true);
    let off: Vec<&(f64, String)> = ratios
        .iter()
        .filter(|r| r.0.is_nan() || (r.0 - 1.0).abs() > STRETCH_AGREE)
        .collect();
    let hi = ratios.iter().map(|r| r.0).fold(f64::NEG_INFINITY, f64::max);
    let lo = ratios.iter().map(|r| r.0).fold(f64::INFINITY, f64::min);
    let (verdict, reason) = if !off.is_empty() {
        let worst = off
            .iter()
            .max_by(|a, b| (a.0 - 1.0).abs().total_cmp(&(b.0 - 1.0).abs()))
            .expect("non-empty");
        (
            Verdict::Fails,
            format!(
                "ratio {lo:.3} – {hi:.3}; outside ±{} % in {}/{} cases, worst {:.3} at {}",
                100.0 * STRETCH_AGREE,
                off.len(),
                ratios.len(),
                worst.0,
                worst.1
            ),
        )
    } else if ratios.is_empty() {
        (
            Verdict::Inconclusive,
            "no usable equilibria with shapes".into(),
        )
    } else if missing > 0 {
        (
            Verdict::Inconclusive,
            format!(
                "within ±{} % in the {} usable cases, {missing} not usable",
                100.0 * STRETCH_AGREE,
                ratios.len()
            ),
        )
    } else {
        (
            Verdict::Holds,
            format!(
                "Ψ_s^StVK/Ψ_s^lat = {lo:.3} – {hi:.3} over {} equilibria",
                ratios.len()
            ),
        )
    };
    Claim {
        id: "mobius.stvk-closes-gap".into(),
        title: "A full membrane law (St Venant–Kirchhoff) accounts for the lattice's stretching energy".into(),
        statement: "(study question) the area law misses in-plane shear; the SI attributes the gap to shear energy. Does St Venant–Kirchhoff with the Seung–Nelson constants λ = μ_sh = √3k_l/4 close it?".into(),
        source: "SI §3.3 Numerical results (the shear remark); DESIGN §6".into(),
        definition: format!(
            "StVK on each lattice equilibrium: |Ψ_s^StVK/Ψ_s^lat − 1| ≤ {} % in every usable case",
            100.0 * STRETCH_AGREE
        ),
        verdict,
        reason,
        expected: "ratio = 1".into(),
        measured: if ratios.is_empty() { Datum::Null } else { format!("{lo:.3} – {hi:.3}").into() },
        numbers: table("Stretching energies on the lattice's equilibria", &STRETCH_COLUMNS, numbers),
    }
}

/// Every claim, in the report's order. `main`: lattice, Sadowsky-type
/// start, Newton equilibria of the main sweep; `k6`: every such equilibrium
/// at `k = 1e-6` (main and convergence sweeps).
pub fn evaluate_all(
    main: &[&CaseRow],
    k6: &[&CaseRow],
    convergence: Option<&ConvergenceStudy>,
) -> Vec<Claim> {
    let limit = convergence.and_then(|c| {
        c.at(1e-6)
            .and_then(|at| at.sequence("psi_s_fraction"))
            .and_then(|s| s.limit)
            .map(|l| (c.a_pi, l))
    });
    vec![
        psi_s_fraction(k6, limit),
        psi_decreases_with_a(main),
        psi_increases_with_a(main),
        centreline_counts(main),
        mesh_converged(convergence),
        self_intersecting_at_pi(main),
        flat_annulus_at_pi(main),
        bending_agreement(main, ModuliUsed::LatticeExact),
        bending_agreement(main, ModuliUsed::Si),
        area_stretch_below_lattice(main),
        stvk_closes_gap(main),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::cases::{ContinuumParts, Energies, PaperCounts, ShapeData};
    use crate::study::convergence::{AtK, Level, PairDistance, Sequence};

    /// A usable equilibrium at `(a/π, k)` on `m = 8` with `Ψ`.
    fn case(a_pi: u32, k: f64, psi: f64) -> CaseRow {
        CaseRow {
            sweep: "main".into(),
            id: format!("lattice_sadowsky_m8_a{a_pi}pi_k{k:e}"),
            model: crate::sweep::grid::SweepModel::Lattice,
            start: crate::scene::StartShape::Sadowsky,
            method: "newton".into(),
            m: 8,
            n_l: (a_pi as f64 * std::f64::consts::PI * 3f64.sqrt() * 4.0).round() as usize,
            a_pi,
            a: a_pi as f64 * std::f64::consts::PI,
            k,
            stop: Some("converged-gradient".into()),
            converged: true,
            stable: Some(true),
            lattice: Some(Energies {
                psi,
                psi_s: 0.01 * psi,
                psi_b: 0.99 * psi,
            }),
            ..Default::default()
        }
    }

    fn not_converged(mut r: CaseRow) -> CaseRow {
        r.converged = false;
        r.stop = Some("max-iterations".into());
        r
    }

    fn refs(rows: &[CaseRow]) -> Vec<&CaseRow> {
        rows.iter().collect()
    }

    /// Ψ = C(a) k^0.9: Ψ/k decreasing in k, Ψ increasing, Ψ decreasing in a.
    fn grid(exponent: f64) -> Vec<CaseRow> {
        let mut rows = Vec::new();
        for a in [1, 2, 4] {
            for k in [1e-6, 1e-4, 1e-2, 1e-1, 1.0] {
                rows.push(case(a, k, k.powf(exponent) / a as f64));
            }
        }
        rows
    }

    #[test]
    fn psi_s_fraction_holds_fails_inconclusive() {
        let mut rows = grid(0.9); // Ψ_s = 1 % of Ψ everywhere
        let c = psi_s_fraction(&refs(&rows), Some((4, 0.0098)));
        assert_eq!(c.verdict, Verdict::Holds, "{}", c.reason);
        assert!(
            c.reason.contains("Richardson limit at a = 4π: 0.98 %"),
            "{}",
            c.reason
        );
        // a finer mesh at a = π with 0.3 %: the finest decides, and fails
        let mut fine = case(1, 1e-6, 1e-6);
        fine.m = 16;
        fine.n_l = 44;
        fine.id = "fine".into();
        fine.lattice.as_mut().unwrap().psi_s = 3e-9;
        rows.push(fine);
        let c = psi_s_fraction(&refs(&rows), None);
        assert_eq!(c.verdict, Verdict::Fails, "{}", c.reason);
        assert!(
            c.reason.contains("a = π (N_l = 44): 0.30 % (outside)"),
            "{}",
            c.reason
        );
        assert!(
            c.reason
                .contains("falls with resolution: 1.00 % (N_l = 22) → 0.30 % (N_l = 44)"),
            "{}",
            c.reason
        );
        // ...unless it did not converge: the coarser one is inside, but the
        // finer mesh leaves it undecided
        let n = rows.len();
        rows[n - 1] = not_converged(rows[n - 1].clone());
        let c = psi_s_fraction(&refs(&rows), None);
        assert_eq!(c.verdict, Verdict::Inconclusive, "{}", c.reason);
        assert!(
            c.reason.contains("1 finer mesh(es) not usable"),
            "{}",
            c.reason
        );
        // no usable case at one a: inconclusive
        let mut rows = grid(0.9);
        rows[0] = not_converged(rows[0].clone());
        let c = psi_s_fraction(&refs(&rows), None);
        assert_eq!(c.verdict, Verdict::Inconclusive, "{}", c.reason);
        assert!(psi_s_fraction(&[], None).verdict == Verdict::Inconclusive);
    }

    #[test]
    fn psi_against_a_below_and_above_kc() {
        // below k_c Ψ ∝ 1/a (falls 50 % from π to 2π); above: rises 5 %
        let mut rows = grid(0.9);
        for r in rows.iter_mut().filter(|r| r.k > K_C) {
            let base = r.k.powf(0.9);
            r.lattice.as_mut().unwrap().psi = base * (1.0 + 0.05 * (r.a_pi as f64 - 1.0));
        }
        let c = psi_decreases_with_a(&refs(&rows));
        assert_eq!(c.verdict, Verdict::Holds, "{}", c.reason);
        assert_eq!(c.measured, Datum::from("2/2 series hold"), "k = 1e-6, 1e-4");
        let c = psi_increases_with_a(&refs(&rows));
        assert_eq!(c.verdict, Verdict::Holds, "{}", c.reason);
        assert!(
            c.reason
                .contains("k = 1e-1: Ψ rises by 5.0 % (below k_c it falls by ≥ 50.0 %)"),
            "{}",
            c.reason
        );
        // the original grid: Ψ falls with a above k_c too
        let rows2 = grid(0.9);
        let c = psi_increases_with_a(&refs(&rows2));
        assert_eq!(c.verdict, Verdict::Fails);
        assert!(
            c.reason.contains("falls from a = π to 2π by 50.0 %"),
            "{}",
            c.reason
        );
        // a strong rise (60 % > 50 %) is not "weak"
        let mut rows3 = rows.clone();
        for r in rows3.iter_mut().filter(|r| r.k > K_C && r.a_pi == 2) {
            r.lattice.as_mut().unwrap().psi = r.k.powf(0.9) * 1.6;
        }
        let c = psi_increases_with_a(&refs(&rows3));
        assert_eq!(c.verdict, Verdict::Fails);
        assert!(c.reason.contains("not weakly"), "{}", c.reason);
        // a non-converged case: inconclusive
        let i = rows.iter().position(|r| r.k == 1.0 && r.a_pi == 2).unwrap();
        rows[i] = not_converged(rows[i].clone());
        assert_eq!(
            psi_increases_with_a(&refs(&rows)).verdict,
            Verdict::Inconclusive
        );
        let j = rows
            .iter()
            .position(|r| r.k == 1e-4 && r.a_pi == 4)
            .unwrap();
        rows[j] = not_converged(rows[j].clone());
        assert_eq!(
            psi_decreases_with_a(&refs(&rows)).verdict,
            Verdict::Inconclusive
        );
        // Ψ rising with a below k_c fails
        let mut rows4 = grid(0.9);
        rows4[0].lattice.as_mut().unwrap().psi = 1e-9;
        assert_eq!(psi_decreases_with_a(&refs(&rows4)).verdict, Verdict::Fails);
    }

    fn paper(kp: usize, kz: usize, tp: usize, tz: usize, sw: usize) -> PaperCounts {
        PaperCounts {
            curvature_peaks: kp,
            curvature_zeros: kz,
            torsion_peaks: tp,
            torsion_zeros: tz,
            switching_points: sw,
        }
    }

    #[test]
    fn centreline_counts_claim() {
        let mut rows = vec![case(1, 1e-6, 1.0), case(2, 1e-6, 1.0), case(2, 1e-3, 1.0)];
        for r in &mut rows {
            r.paper_counts = Some(paper(2, 1, 2, 3, 1));
        }
        rows[2].paper_counts = Some(paper(0, 0, 0, 0, 0)); // k = 1e-3: not part of the claim
        let c = centreline_counts(&refs(&rows));
        assert_eq!(c.verdict, Verdict::Holds, "{}", c.reason);
        assert_eq!(c.numbers.rows.len(), 2);
        rows[1].paper_counts = Some(paper(2, 1, 3, 2, 0));
        let c = centreline_counts(&refs(&rows));
        assert_eq!(c.verdict, Verdict::Fails);
        assert!(
            c.reason.contains("τ 3 peaks / 2 zeros, 0 switching"),
            "{}",
            c.reason
        );
        rows[1].paper_counts = Some(paper(2, 1, 2, 3, 1));
        rows[0] = not_converged(rows[0].clone());
        assert_eq!(
            centreline_counts(&refs(&rows)).verdict,
            Verdict::Inconclusive
        );
        // an even number of switching points fails
        rows[0] = case(1, 1e-6, 1.0);
        rows[0].paper_counts = Some(paper(2, 1, 2, 3, 2));
        assert_eq!(centreline_counts(&refs(&rows)).verdict, Verdict::Fails);
    }

    fn level(n_l: usize, psi: f64, kl2: f64, tl2: f64) -> Level {
        Level {
            m: n_l * 8 / 87,
            n_l,
            a: 12.557,
            id: format!("m{n_l}"),
            usable: true,
            why_not: None,
            psi,
            psi_s: 0.01 * psi,
            psi_b: 0.99 * psi,
            kappa_max: 1.0,
            kappa_l2: kl2,
            tau_max: 1.0,
            tau_l2: tl2,
            centreline_distance: None,
            iterations: 10,
            wall_time: 1.0,
        }
    }

    fn conv(psi: [f64; 4], kl2: f64, shape: f64) -> ConvergenceStudy {
        let n = [87, 174, 261, 348];
        let levels: Vec<Level> = (0..4)
            .map(|i| level(n[i], psi[i], if i == 3 { kl2 } else { 1.0 }, 1.0))
            .collect();
        let at = |k: f64| AtK {
            k,
            levels: levels.clone(),
            sequences: vec![Sequence {
                quantity: "psi".into(),
                n_l: n.to_vec(),
                values: psi.to_vec(),
                order: None,
                note: String::new(),
                orders: vec![],
                limit: None,
                error_estimates: vec![None; 4],
                last_relative_change: None,
                limit_uncertainty: None,
            }],
            notes: vec![],
            distances: vec![PairDistance {
                n_l_a: 174,
                n_l_b: 348,
                rms: shape,
            }],
        };
        ConvergenceStudy {
            a_pi: 4,
            per_k: vec![at(1e-6), at(1e-3)],
            a_spread: 0.0,
        }
    }

    #[test]
    fn mesh_convergence_claim() {
        let c = mesh_converged(Some(&conv([1.1, 1.01, 1.005, 1.003], 1.01, 0.001)));
        assert_eq!(c.verdict, Verdict::Holds, "{}", c.reason);
        assert_eq!(c.numbers.rows.len(), 2);
        // Ψ changes by 2 %
        let c = mesh_converged(Some(&conv([1.1, 1.02, 1.01, 1.0], 1.01, 0.001)));
        assert_eq!(c.verdict, Verdict::Fails);
        assert!(c.reason.contains("Ψ changes by 2.00 %"), "{}", c.reason);
        // the curvature changes by 10 %
        let c = mesh_converged(Some(&conv([1.1, 1.01, 1.005, 1.003], 1.1, 0.001)));
        assert_eq!(c.verdict, Verdict::Fails);
        // the centreline moves
        let c = mesh_converged(Some(&conv([1.1, 1.01, 1.005, 1.003], 1.01, 0.05)));
        assert_eq!(c.verdict, Verdict::Fails);
        assert!(c.reason.contains("moves by 0.050 w"), "{}", c.reason);
        // the study stops at N_l = 261: inconclusive
        let mut s = conv([1.1, 1.01, 1.005, 1.003], 1.01, 0.001);
        for at in &mut s.per_k {
            at.levels[3].usable = false;
        }
        let c = mesh_converged(Some(&s));
        assert_eq!(c.verdict, Verdict::Inconclusive, "{}", c.reason);
        assert!(c.reason.contains("do not span"), "{}", c.reason);
        assert_eq!(mesh_converged(None).verdict, Verdict::Inconclusive);
    }

    fn shaped(mut r: CaseRow, flatness: f64, hole: f64, crossings: usize) -> CaseRow {
        r.shape = Some(ShapeData {
            flatness,
            hole,
            winding: 1,
            ..Default::default()
        });
        r.self_intersections = crossings;
        r
    }

    #[test]
    fn collapsed_bands_at_pi() {
        let (k1, k2, k3) = (0.1, 10f64.powf(-2.0 / 3.0), 10f64.powf(-1.0 / 3.0));
        let rows = vec![
            shaped(case(1, k1, 1.0), 0.3, 0.0, 40),
            shaped(case(1, k2, 1.0), 0.2, 0.0, 12),
            shaped(case(1, k3, 1.0), 0.01, 0.2, 0),
        ];
        let c = self_intersecting_at_pi(&refs(&rows));
        assert_eq!(c.verdict, Verdict::Holds, "{}", c.reason);
        assert_eq!(c.measured, Datum::from("40 pairs, 12 pairs"));
        let c = flat_annulus_at_pi(&refs(&rows));
        assert_eq!(c.verdict, Verdict::Holds, "{}", c.reason);
        // not self-intersecting at one k: fails; not converged: inconclusive
        let mut r2 = rows.clone();
        r2[1].self_intersections = 0;
        assert_eq!(self_intersecting_at_pi(&refs(&r2)).verdict, Verdict::Fails);
        r2[1] = not_converged(rows[1].clone());
        assert_eq!(
            self_intersecting_at_pi(&refs(&r2)).verdict,
            Verdict::Inconclusive
        );
        // a band that is not flat, or has no hole, is no flat annulus
        let mut r3 = rows.clone();
        r3[2] = shaped(case(1, k3, 1.0), 0.2, 0.2, 0);
        assert_eq!(flat_annulus_at_pi(&refs(&r3)).verdict, Verdict::Fails);
        r3[2] = shaped(case(1, k3, 1.0), 0.01, 0.0, 0);
        assert_eq!(flat_annulus_at_pi(&refs(&r3)).verdict, Verdict::Fails);
        r3[2] = case(1, k3, 1.0); // no shape on disk
        assert_eq!(
            flat_annulus_at_pi(&refs(&r3)).verdict,
            Verdict::Inconclusive
        );
        assert_eq!(flat_annulus_at_pi(&[]).verdict, Verdict::Inconclusive);
    }

    fn with_energies(
        mut r: CaseRow,
        lat_b: f64,
        si_b: f64,
        ex_b: f64,
        lat_s: f64,
        area: f64,
        stvk: f64,
    ) -> CaseRow {
        r.lattice = Some(Energies {
            psi: lat_b + lat_s,
            psi_s: lat_s,
            psi_b: lat_b,
        });
        let parts = |b: f64| ContinuumParts {
            psi: b,
            psi_s: 0.0,
            psi_b: b,
            psi_b_h2: 0.9 * b,
            psi_b_k: 0.1 * b,
        };
        r.shape = Some(ShapeData {
            bending_si: parts(si_b),
            bending_exact: parts(ex_b),
            psi_s_area: area,
            psi_s_stvk: stvk,
            ..Default::default()
        });
        r
    }

    #[test]
    fn continuum_comparisons() {
        let rows = vec![
            with_energies(case(1, 1e-6, 1.0), 1.0, 2.0, 1.03, 0.01, 0.004, 0.0098),
            with_energies(case(2, 1e-2, 1.0), 1.0, 1.96, 0.98, 0.1, 0.05, 0.105),
            // above 10^(-5/3): not part of the bending verdict
            with_energies(case(1, 1e-1, 1.0), 1.0, 5.0, 3.0, 1.0, 0.6, 1.02),
        ];
        let c = bending_agreement(&refs(&rows), ModuliUsed::LatticeExact);
        assert_eq!(c.verdict, Verdict::Holds, "{}", c.reason);
        assert!(
            c.reason.contains("+3.0 % at a = π, k = 1e-6"),
            "{}",
            c.reason
        );
        assert!(
            c.reason.contains("above 10^(-5/3) the largest is +200.0 %"),
            "{}",
            c.reason
        );
        assert_eq!(c.measured, Datum::from(1.03));
        let c = bending_agreement(&refs(&rows), ModuliUsed::Si);
        assert_eq!(c.verdict, Verdict::Fails, "{}", c.reason);
        assert!(c.reason.contains("+100.0 %"), "{}", c.reason);
        // a non-converged small-k case leaves it inconclusive
        let mut r2 = rows.clone();
        r2.push(not_converged(with_energies(
            case(4, 1e-4, 1.0),
            1.0,
            2.0,
            1.0,
            0.1,
            0.05,
            0.1,
        )));
        assert_eq!(
            bending_agreement(&refs(&r2), ModuliUsed::LatticeExact).verdict,
            Verdict::Inconclusive
        );

        let c = area_stretch_below_lattice(&refs(&rows));
        assert_eq!(c.verdict, Verdict::Holds, "{}", c.reason);
        assert_eq!(c.measured, Datum::from("0.400 – 0.600"));
        let c = stvk_closes_gap(&refs(&rows));
        assert_eq!(c.verdict, Verdict::Holds, "{}", c.reason);
        // the area law above the lattice somewhere: fails; StVK 20 % off: fails
        let mut r3 = rows.clone();
        r3[0] = with_energies(case(1, 1e-6, 1.0), 1.0, 2.0, 1.0, 0.01, 0.011, 0.012);
        assert_eq!(
            area_stretch_below_lattice(&refs(&r3)).verdict,
            Verdict::Fails
        );
        let c = stvk_closes_gap(&refs(&r3));
        assert_eq!(c.verdict, Verdict::Fails);
        assert!(c.reason.contains("worst 1.200"), "{}", c.reason);
        assert_eq!(
            area_stretch_below_lattice(&refs(&r2)).verdict,
            Verdict::Inconclusive
        );
        assert_eq!(stvk_closes_gap(&refs(&r2)).verdict, Verdict::Inconclusive);
        assert_eq!(stvk_closes_gap(&[]).verdict, Verdict::Inconclusive);
    }

    #[test]
    fn combine_and_rows() {
        use Verdict::*;
        assert_eq!(combine(&[Holds, Holds]), Holds);
        assert_eq!(combine(&[Holds, Inconclusive]), Inconclusive);
        assert_eq!(combine(&[Inconclusive, Fails]), Fails);
        assert_eq!(combine(&[]), Inconclusive);
        let rows = grid(0.9);
        let all = evaluate_all(&refs(&rows), &refs(&rows), None);
        assert_eq!(all.len(), 11);
        let mut ids: Vec<&str> = all.iter().map(|c| c.id.as_str()).collect();
        ids.sort();
        ids.dedup();
        assert_eq!(ids.len(), 11);
        for c in &all {
            let r = c.check_row();
            assert_eq!(r.pass, c.verdict == Holds);
            assert!(!c.reason.is_empty(), "{}", c.id);
        }
    }
}

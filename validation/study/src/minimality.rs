//! `mobius.minimality-across-k`: is each equilibrium the study uses the
//! lowest-energy shape the study found for its band?
//!
//! The paper's "Ψ (normalised by k) decreases monotonically as k increases"
//! cannot fail for any model (envelope theorem: along a branch of minima
//! `d(Ψ/k)/dk = −Ψ_s/k² ≤ 0`; between global minima `Ψ(k₂)/k₂ ≤
//! Ψ(k₁)/k₁` for `k₁ < k₂` follows from minimality). What *can* fail is the
//! premise — that the minimisers found minima on one branch. This check
//! tests it directly: the lattice energy is `Ψ(k; x) = Ψ_s(x) + k Ψ_b(x)/k`
//! with `Ψ_s` independent of `k` and `Ψ_b ∝ k`, so every equilibrium `x'`
//! found at any `k'` (any start, any minimiser) on the same mesh can be
//! evaluated at `k`: `Ψ(k; x') = Ψ_s(x') + (k/k') Ψ_b(x')`. If some `x'`
//! gives a lower `Ψ(k; ·)` than the equilibrium the claims use at `k`, that
//! equilibrium is not the lowest known: a minimiser or start landed on a
//! higher branch there, and the check names which shape beats it.
//!
//! Threshold: [`MINIMALITY_TOLERANCE`] (relative), the size of the energy
//! error a gradient tolerance of 1e-8 leaves at the softest modes of the
//! study's bands (`|g|²/2λ_min` with `λ_min ≳ 1e-6`, over `k_l A Ψ`).

use super::cases::{a_label, k_label, CaseRow};
use super::claims::Claim;
use crate::sweep::grid::SweepModel;
use latcon_report::{Datum, Table, Verdict};

/// Relative margin by which another shape must beat an equilibrium.
pub const MINIMALITY_TOLERANCE: f64 = 1e-6;

/// `Ψ(k; x)` of a row's shape at another `k`.
fn psi_at(r: &CaseRow, k: f64) -> Option<f64> {
    r.lattice.map(|e| e.psi_s + (k / r.k) * e.psi_b)
}

/// The check on `used` (the equilibria the claims use), against every
/// usable lattice equilibrium in `candidates` on the same mesh.
pub fn minimality_across_k(used: &[&CaseRow], candidates: &[&CaseRow]) -> Claim {
    let mut numbers = Vec::new();
    let mut violations = Vec::new();
    let mut tested = 0;
    for r in used.iter().filter(|r| r.usable()) {
        let Some(own) = r.psi().filter(|p| p.is_finite()) else {
            continue;
        };
        tested += 1;
        let best = candidates
            .iter()
            .filter(|c| {
                c.usable()
                    && c.model == SweepModel::Lattice
                    && c.m == r.m
                    && c.n_l == r.n_l
                    && !(c.sweep == r.sweep && c.id == r.id)
            })
            .filter_map(|c| psi_at(c, r.k).filter(|p| p.is_finite()).map(|p| (c, p)))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        let (beaten, margin) = match best {
            Some((c, p)) => (
                (p < own * (1.0 - MINIMALITY_TOLERANCE)).then_some(c),
                p / own - 1.0,
            ),
            None => (None, f64::NAN),
        };
        if let Some(c) = beaten {
            violations.push(format!(
                "m = {}, {}: the shape of {} ({} start, {}, found at k = {}) is lower by {:.3e} (relative) at this k",
                r.m,
                r.label(),
                c.id,
                c.start.as_str(),
                c.method_name(),
                k_label(c.k),
                -margin
            ));
        }
        numbers.push(vec![
            Datum::from(r.m),
            Datum::from(a_label(r.a_pi)),
            Datum::from(k_label(r.k)),
            Datum::from(own),
            Datum::from(best.map(|(_, p)| p)),
            Datum::from(
                best.map(|(c, _)| format!("{} ({}, {})", c.id, c.start.as_str(), c.method_name())),
            ),
            Datum::from(margin),
        ]);
    }
    let verdict = if !violations.is_empty() {
        Verdict::Fails
    } else if tested == 0 {
        Verdict::Inconclusive
    } else {
        Verdict::Holds
    };
    let reason = match verdict {
        Verdict::Fails => violations.join("; "),
        Verdict::Inconclusive => "no usable equilibrium".into(),
        Verdict::Holds => format!(
            "each of the {tested} equilibria is the lowest of every shape found on its mesh (evaluated at its k)"
        ),
    };
    Claim {
        id: "mobius.minimality-across-k".into(),
        title: "Each equilibrium is the lowest-energy shape found for its band".into(),
        statement: "(the study's own consistency check: the premise of the paper's “Ψ/k decreases with k”, which is an identity for minima on one branch)".into(),
        source: "minimality; Ψ(k; x) = Ψ_s(x) + (k/k′) Ψ_b(x) for a shape x found at k′".into(),
        definition: format!(
            "no equilibrium found on the same mesh (any k, start or minimiser) has Ψ at this k lower by more than {MINIMALITY_TOLERANCE:e} (relative)"
        ),
        verdict,
        reason,
        expected: "lowest known at every (m, a, k)".into(),
        measured: format!("{}/{tested} beaten", violations.len()).into(),
        numbers: Table {
            caption: "Each equilibrium's Ψ against the lowest Ψ at its k of every other shape found on its mesh".into(),
            columns: [
                "m",
                "a",
                "k",
                "Ψ",
                "lowest other Ψ at this k",
                "that shape",
                "relative margin",
            ]
            .iter()
            .map(|s| s.to_string())
            .collect(),
            rows: numbers,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cases::Energies;

    fn row(id: &str, k: f64, psi_s: f64, psi_b: f64) -> CaseRow {
        let mut r = CaseRow {
            sweep: "main".into(),
            id: id.into(),
            model: crate::sweep::grid::SweepModel::Lattice,
            start: latcon_scene::StartShape::Sadowsky,
            method: Some(latcon::minimise::Method::Newton),
            m: 8,
            n_l: 44,
            a_pi: 2,
            a: 6.35,
            k,
            stop: Some(latcon::minimise::StopReason::ConvergedGradient),
            converged: true,
            stable: Some(true),
            ..Default::default()
        };
        r.lattice = Some(Energies {
            psi: psi_s + psi_b,
            psi_s,
            psi_b,
        });
        r
    }

    #[test]
    fn a_lower_branch_found_elsewhere_fails_the_check() {
        // two minima on one branch: the k = 1e-3 shape at k = 1e-6 costs
        // Ψ_s + 1e-3 Ψ_b, more than the k = 1e-6 equilibrium
        let a = row("a", 1e-6, 1e-8, 2e-6);
        let b = row("b", 1e-3, 1e-5, 1.5e-3);
        let used = [&a, &b];
        let c = minimality_across_k(&used, &used);
        assert_eq!(c.verdict, Verdict::Holds, "{}", c.reason);
        // a shape found at k = 1e-3 whose stretching is lower than the
        // k = 1e-6 equilibrium's total: the latter is not a global minimum
        let low = row("low", 1e-3, 1e-9, 1e-3);
        let cands = [&a, &b, &low];
        let c = minimality_across_k(&used, &cands);
        assert_eq!(c.verdict, Verdict::Fails);
        assert!(c.reason.contains("low"), "{}", c.reason);
        // within the tolerance: not beaten
        let close = row("close", 1e-6, 1e-8, 2e-6 * (1.0 - 1e-8));
        let cands = [&a, &b, &close];
        assert_eq!(minimality_across_k(&used, &cands).verdict, Verdict::Holds);
        assert_eq!(
            minimality_across_k(&[], &cands).verdict,
            Verdict::Inconclusive
        );
    }
}

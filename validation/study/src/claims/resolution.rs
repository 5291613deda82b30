//! The resolution rule of the paper's claims. The paper's
//! results are for bands with `173 < N_l < 347` points along the
//! centreline ([`PAPER_N_L`], SI §2), so a claim evaluated on coarser bands
//! is **inconclusive at this resolution**: what the coarse numbers say
//! (holds or fails) stays in the reason, but it is neither a hold nor an
//! erratum of the paper.
//!
//! Exempt: `mobius.mesh-converged` (its subject is the resolution; it asks
//! for the meshes nearest `N_l = 174` and `348` itself) and
//! `mobius.stvk-closes-gap` (the study's own question, not the paper's).
//!
//! Lives here: [`at_paper_resolution`] (the rule) and [`coarsest`],
//! [`coarsest_finest`] (the resolution a claim rests on).

use super::{groups, Claim};
use crate::cases::CaseRow;
pub use crate::sweep::grid::PAPER_N_L;
use latcon_report::Verdict;

/// The coarsest `N_l` among `rows` (`None`: no rows).
pub fn coarsest(rows: &[&CaseRow]) -> Option<usize> {
    rows.iter().map(|r| r.n_l).min()
}

/// For claims that use the finest usable band of each `a`: the coarsest of
/// those finest `N_l` (`None`: no usable row).
pub fn coarsest_finest(rows: &[&CaseRow]) -> Option<usize> {
    let usable: Vec<&CaseRow> = rows.iter().copied().filter(|r| r.usable()).collect();
    groups(&usable, |r| r.a_pi)
        .iter()
        .filter_map(|(_, g)| g.iter().map(|r| r.n_l).max())
        .min()
}

/// `claim` with the resolution rule applied: if it rests on bands with
/// `N_l ≤ 173` (`n_l`, the coarsest), its verdict becomes inconclusive and
/// its reason says so, with the verdict the numbers give at that
/// resolution. A claim with no rows (`n_l = None`) is left as it is.
pub fn at_paper_resolution(mut claim: Claim, n_l: Option<usize>) -> Claim {
    let Some(n_l) = n_l else {
        return claim;
    };
    if n_l > PAPER_N_L[0] {
        return claim;
    }
    let [lo, hi] = PAPER_N_L;
    let said = match claim.verdict {
        Verdict::Holds => "hold",
        Verdict::Fails => "fail",
        Verdict::Inconclusive => "be inconclusive",
    };
    claim.reason = format!(
        "inconclusive at this resolution: it rests on bands with N_l down to {n_l}, below the \
         paper's {lo} < N_l < {hi} (SI §2); at this resolution it would {said}: {}",
        claim.reason
    );
    claim.verdict = Verdict::Inconclusive;
    claim
}

#[cfg(test)]
mod tests {
    use super::*;
    use latcon_report::{Datum, Table};

    fn claim(verdict: Verdict) -> Claim {
        Claim {
            id: "mobius.example".into(),
            title: String::new(),
            statement: String::new(),
            source: String::new(),
            definition: String::new(),
            verdict,
            reason: "the numbers".into(),
            expected: Datum::from("x"),
            measured: Datum::from("y"),
            numbers: Table::default(),
        }
    }

    fn row(a_pi: u32, n_l: usize, usable: bool) -> CaseRow {
        CaseRow {
            a_pi,
            n_l,
            converged: usable,
            stable: Some(true),
            lattice: Some(crate::cases::Energies {
                psi: 1.0,
                psi_s: 0.0,
                psi_b: 1.0,
            }),
            ..Default::default()
        }
    }

    /// Fails without the rule (a coarse "fails" would stand) and for a
    /// boundary on the wrong side (`N_l = 173` is not in `173 < N_l`).
    #[test]
    fn a_claim_on_coarse_bands_is_inconclusive_and_keeps_what_they_say() {
        for (verdict, said) in [(Verdict::Fails, "fail"), (Verdict::Holds, "hold")] {
            for n_l in [11, 22, 173] {
                let c = at_paper_resolution(claim(verdict), Some(n_l));
                assert_eq!(c.verdict, Verdict::Inconclusive, "N_l = {n_l}");
                assert!(c.reason.contains("inconclusive at this resolution"));
                assert!(c.reason.contains(&format!("it would {said}: the numbers")));
                assert!(c.reason.contains(&format!("down to {n_l}")));
            }
            for n_l in [174, 348] {
                assert_eq!(
                    at_paper_resolution(claim(verdict), Some(n_l)).verdict,
                    verdict
                );
            }
            assert_eq!(at_paper_resolution(claim(verdict), None).verdict, verdict);
        }
    }

    /// The finest usable band of each `a`, then the coarsest of those:
    /// fails for the plain minimum (22) and for the finest overall (348).
    #[test]
    fn the_claims_resolution_is_the_coarsest_of_the_finest_usable_bands() {
        let rows = [
            row(1, 22, true),
            row(1, 174, true),
            row(4, 87, true),
            row(4, 261, true),
            row(4, 348, false),
        ];
        let refs: Vec<&CaseRow> = rows.iter().collect();
        assert_eq!(coarsest_finest(&refs), Some(174));
        assert_eq!(coarsest(&refs), Some(22));
        assert_eq!(coarsest_finest(&refs[..0]), None);
    }
}

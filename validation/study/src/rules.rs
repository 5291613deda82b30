//! The declared table of every threshold and selection rule the Möbius
//! claims use (and the inextensible-limit check's, issue 14), with when
//! each was set.
//!
//! Lives here: [`rules`]. The values are read from the constants the
//! evaluators use (one source), the "set" column is the history of the
//! rule in this repository. Honesty about that history is the point: a
//! threshold chosen while looking at the numbers it judges is weaker
//! evidence than one fixed before. Every threshold below was written in
//! the commit that first ran the study (0ce3a39, 2026-12-13), while the
//! study was being developed, so none can be shown to predate every
//! result; the rules marked "after" were added once results had been seen.

use serde::Serialize;

use super::branches::BRANCH_EQUILIBRIUM;
use super::claims::metastable::{K_LARGE, PSI_DISTINCT};
use super::claims::resolution::PAPER_N_L;
use super::claims::{
    k_agree, AGREE, CONVERGED_CURVE, CONVERGED_ENERGY, CONVERGED_SHAPE, FLAT, HOLE, K_C,
    PSI_S_FRACTION_BAND, STRETCH_AGREE,
};
use super::minimality::MINIMALITY_TOLERANCE;
use latcon_checks::inextensible::verdicts::{CONVERGENCE_EXPONENT, RULING_MASK_CURVATURE};
use latcon_checks::soft_mode::{DECAY_EXPONENT, SLIDING_OVERLAP};
use latcon_report::{Datum, Table};

/// One declared threshold or rule.
#[derive(Debug, Clone, Serialize)]
pub struct Rule {
    pub name: &'static str,
    pub value: String,
    /// The claim ids (or "all") that use it.
    pub used_by: &'static str,
    /// Where the value comes from.
    pub origin: &'static str,
    /// When it was set, relative to the results.
    pub set: &'static str,
    /// The same, as a fact a sentence can count on.
    pub timing: Timing,
}

/// When a rule was set relative to the results it judges.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Timing {
    /// A value the paper states.
    Published,
    /// Set before any result it judges had been seen.
    BeforeResults,
    /// Set after some result it judges had been seen (whatever else
    /// came before: "before the grid was run, after two values had been
    /// seen" is after).
    AfterResults,
    /// Written while the study was developed, not shown to predate the
    /// results.
    NotShown,
}

impl Rule {
    /// Set after some of its results had been seen.
    pub fn is_late(&self) -> bool {
        self.timing == Timing::AfterResults
    }
}

/// Issue 10's target for Newton's cost: time per steady iteration
/// `∝ V^p` with `p ≤` this (the scaling series of the speed section,
/// [`super::scaling`]).
pub const SCALING_EXPONENT_MAX: f64 = 1.3;
/// The smallest band the target's fit uses: issue 10's range starts at
/// "3·10³" vertices, its a = 4π, m = 16 band of 2 958.
pub const SCALING_MIN_VERTICES: usize = 2958;
const SET_C14: &str =
    "in the session that added C14 (2bede43, 2026-12-17), before its numbers were seen";

const WITH_STUDY: &str =
    "with the study's first run (0ce3a39, 2026-12-13): not shown to predate the results";

/// Every threshold and rule, in the order the claims use them.
pub fn rules() -> Vec<Rule> {
    vec![
        Rule {
            name: "usable equilibrium",
            value: "finished, converged, and stable by the Hessian test (a saddle or an untested state does not count); self-intersecting shapes count".into(),
            used_by: "all",
            origin: "the paper's model has no self-contact",
            set: WITH_STUDY,
            timing: Timing::NotShown,
        },
        Rule {
            name: "inconclusive, not holds",
            value: "a group with an unusable case is inconclusive unless the usable ones already contradict the claim".into(),
            used_by: "all",
            origin: "the study",
            set: WITH_STUDY,
            timing: Timing::NotShown,
        },
        Rule {
            name: "non-finite values",
            value: "never support a claim".into(),
            used_by: "mobius.bending-agreement-*, mobius.psi-decreases-with-a, mobius.mesh-converged",
            origin: "review of the first results",
            set: "after the first results (a512907, 2026-12-14)",
            timing: Timing::AfterResults,
        },
        Rule {
            name: "stand-in equilibrium",
            value: "where Newton's equilibrium does not count, the lowest-Ψ counting equilibrium of another minimiser on the same band (same start) stands in".into(),
            used_by: "all claims on the main sweep",
            origin: "introduced when Newton stalled at a = π, k = 1; it turned mobius.psi-decreases-with-k from inconclusive into holds",
            set: "after the results were seen (4517b4a, 2026-12-14)",
            timing: Timing::AfterResults,
        },
        Rule {
            name: "paper resolution",
            value: format!(
                "a paper claim on bands with N_l ≤ {} is inconclusive at this resolution (the paper's {} < N_l < {})",
                PAPER_N_L[0], PAPER_N_L[0], PAPER_N_L[1]
            ),
            used_by: "all paper claims but mobius.mesh-converged (mobius.stvk-closes-gap is the study's own)",
            origin: "the range is the paper's (SI §2); the rule came with the paper-resolution sweep",
            set: "after quick's verdicts at N_l = 11 and 22 had been seen (548b016, 2026-12-25)",
            timing: Timing::AfterResults,
        },
        Rule {
            name: "k_c",
            value: format!("{K_C:e}"),
            used_by: "mobius.psi-decreases-with-a, mobius.psi-increases-with-a",
            origin: "the paper (main §3.2)",
            set: "the paper's value",
            timing: Timing::Published,
        },
        Rule {
            name: "k below which bending energies coincide",
            value: format!("10^(-5/3) = {:.4e}", k_agree()),
            used_by: "mobius.bending-agreement-*",
            origin: "the paper (SI §3.3)",
            set: "the paper's value",
            timing: Timing::Published,
        },
        Rule {
            name: "“approximately 1 %”",
            value: format!(
                "Ψ_s/Ψ within [{} %, {} %] (a factor 2)",
                100.0 * PSI_S_FRACTION_BAND[0],
                100.0 * PSI_S_FRACTION_BAND[1]
            ),
            used_by: "mobius.psi-s-fraction",
            origin: "the study's reading of the SI",
            set: WITH_STUDY,
            timing: Timing::NotShown,
        },
        Rule {
            name: "“weakly” increasing",
            value: "relative increase π → 2π below the smallest relative decrease among k < k_c".into(),
            used_by: "mobius.psi-increases-with-a",
            origin: "the contrast the paper draws",
            set: WITH_STUDY,
            timing: Timing::NotShown,
        },
        Rule {
            name: "converged energy",
            value: format!("|ΔΨ|/Ψ ≤ {CONVERGED_ENERGY} between N_l ≈ 174 and ≈ 348"),
            used_by: "mobius.mesh-converged",
            origin: "the study",
            set: WITH_STUDY,
            timing: Timing::NotShown,
        },
        Rule {
            name: "converged curve",
            value: format!("∫κ² ds, ∫τ² ds change ≤ {CONVERGED_CURVE}"),
            used_by: "mobius.mesh-converged",
            origin: "the study",
            set: WITH_STUDY,
            timing: Timing::NotShown,
        },
        Rule {
            name: "converged shape",
            value: format!("centreline RMS distance ≤ {CONVERGED_SHAPE} w"),
            used_by: "mobius.mesh-converged",
            origin: "the study",
            set: WITH_STUDY,
            timing: Timing::NotShown,
        },
        Rule {
            name: "N_l ≈ 348 level",
            value: "the level compared must be near N_l = 348".into(),
            used_by: "mobius.mesh-converged",
            origin: "review of the first results",
            set: "after the first results (a512907, 2026-12-14)",
            timing: Timing::AfterResults,
        },
        Rule {
            name: "flat",
            value: format!("max |z'| ≤ {FLAT} R in the principal-axes frame"),
            used_by: "mobius.flat-annulus-at-pi",
            origin: "the study",
            set: WITH_STUDY,
            timing: Timing::NotShown,
        },
        Rule {
            name: "annulus",
            value: format!("in-plane hole min r ≥ {HOLE} R, centreline winding around it"),
            used_by: "mobius.flat-annulus-at-pi",
            origin: "the study",
            set: WITH_STUDY,
            timing: Timing::NotShown,
        },
        Rule {
            name: "“coincide”",
            value: format!("|Ψ_b^cont/Ψ_b^lat − 1| ≤ {AGREE}"),
            used_by: "mobius.bending-agreement-*",
            origin: "the study",
            set: WITH_STUDY,
            timing: Timing::NotShown,
        },
        Rule {
            name: "a membrane law accounts for the stretching",
            value: format!("|Ψ_s^law/Ψ_s^lat − 1| ≤ {STRETCH_AGREE}"),
            used_by: "mobius.stvk-closes-gap",
            origin: "the study",
            set: WITH_STUDY,
            timing: Timing::NotShown,
        },
        Rule {
            name: "minimality margin",
            value: format!("{MINIMALITY_TOLERANCE:e} (relative)"),
            used_by: "mobius.minimality-across-k",
            origin: "energy error of |∇E| ≤ 1e-8 at the softest modes (module docs of study::minimality)",
            set: "before the check was first run (2026-12-17)",
            timing: Timing::BeforeResults,
        },
        Rule {
            name: "the lattice converges to the ribbon",
            value: format!("fitted p ≥ {CONVERGENCE_EXPONENT} in |1 − Ψ_b^lat/Ψ_b^Wunderlich| ∝ k^p (least squares in log–log, k = 1e-3 … 1e-7)"),
            used_by: "inextensible-limit.converges-a=*",
            origin: "the slowest boundary-layer power k^(1/4) (module docs of checks::inextensible::verdicts)",
            set: "before the grid was first run (2026-12-17), after the a = 4π values at k = 1e-5, 1e-7 had been seen",
            timing: Timing::AfterResults,
        },
        Rule {
            name: "ruling angle defined (mask)",
            value: format!("centreline points with |κ_ribbon| ≥ {RULING_MASK_CURVATURE} max|κ_ribbon| (the rest masked)"),
            used_by: "the inextensible-limit section's ruling-angle table (a measurement, not a claim)",
            origin: "near an inflection κ → 0 the ruling is ill-defined (module docs of checks::inextensible::rulings)",
            set: "before any lattice ruling angle was computed (2026-12-17)",
            timing: Timing::BeforeResults,
        },
        Rule {
            name: "Newton's time per iteration scales well",
            value: format!("fitted p ≤ {SCALING_EXPONENT_MAX} in t_iter ∝ V^p (least squares in log–log over the scaling series' points with V ≥ {SCALING_MIN_VERTICES}, at least {} of them)", super::scaling::VERDICT_MIN_POINTS),
            used_by: "the speed section's scaling verdict (not a claim of the paper)",
            origin: "the speed round's target (\"time per iteration ∝ V^≤1.3 from 3·10³ to 7·10⁵ vertices\", stated before the series existed); the range's start is its m = 16 band",
            set: "with the scaling series (9281061, 2026-12-17), before it was first run in the report, after the speed round's own measurements (p = 1.44) had been seen",
            timing: Timing::AfterResults,
        },
        Rule {
            name: "k sufficiently large (C14)",
            value: format!("k ≥ {K_LARGE}"),
            used_by: "mobius.metastable",
            origin: "the paper's large-k end (its collapsed bands are at k = 10⁻¹ … 1)",
            set: SET_C14,
            timing: Timing::BeforeResults,
        },
        Rule {
            name: "two equilibria are different states (C14)",
            value: format!("|ΔΨ|/Ψ > {PSI_DISTINCT:e}"),
            used_by: "mobius.metastable",
            origin: "Newton's |∇E| ≤ 1e-8 fixes Ψ to ~1e-12 relative; rolled copies of one state agree to 1e-12",
            set: SET_C14,
            timing: Timing::BeforeResults,
        },
        Rule {
            name: "Morse index tolerance (C14)",
            value: "eigenvalues below −1e-9 max|H_ii| (ModeThresholds::negative, the stability test's shift; unchanged)".into(),
            used_by: "mobius.metastable",
            origin: "the modes' classification (0dafb43)",
            set: "with the modes (0dafb43, 2026-12-17), before C14 existed",
            timing: Timing::BeforeResults,
        },
        Rule {
            name: "a branch state is an equilibrium of its band (C14)",
            value: format!("at the band's k (1e-9 relative) with ‖P∇E‖₂ ≤ {BRANCH_EQUILIBRIUM:e} of the lattice energy built afresh at that k (the study's gradient tolerance)"),
            used_by: "mobius.metastable",
            origin: "the study's Newton tolerance ‖∇E‖ ≤ 1e-8; the continuation corrects to 1e-9",
            set: "in the session that added the branches section (5373759, 2026-12-17), before the section was first run",
            timing: Timing::BeforeResults,
        },
        Rule {
            name: "collapsed (C14)",
            value: "self-intersecting (triangle–triangle test > 0); the lattice has no self-contact".into(),
            used_by: "mobius.metastable",
            origin: "the study's self-intersection count",
            set: SET_C14,
            timing: Timing::BeforeResults,
        },
        Rule {
            name: "soft-mode decay statistic",
            value: format!(
                "p = ln(ρ_finest/ρ_coarsest)/ln(N_l,finest/N_l,coarsest) of ρ = λ_soft/λ_next ≤ {DECAY_EXPONENT} (inconclusive when the coarsest ρ is unresolved); sliding read from an overlap ≥ {SLIDING_OVERLAP} (a measurement, no verdict)"
            ),
            used_by: "soft-mode.vanishes-with-resolution, soft-mode.is-sliding",
            origin: "a mode of the band's sliding symmetry, broken only by the discretisation, should soften with resolution",
            set: "the thresholds before the series was first run (0c01136, 2026-12-17); the statistic changed after its first run had been seen (62e154b, 2026-12-17: from a fit over ≥ 3 resolved points, else inconclusive, to the two-point exponent; at --quick the old rule is inconclusive, the new one holds)",
            timing: Timing::AfterResults,
        },
    ]
}

/// The rules as a report table.
pub fn rules_table() -> Table {
    Table {
        caption: "Every threshold and selection rule of the claims, declared in one place, with when it was set. \
                  Rules set after the results were seen are marked so."
            .into(),
        columns: ["rule", "value", "used by", "origin", "set"]
            .iter()
            .map(|s| s.to_string())
            .collect(),
        rows: rules()
            .into_iter()
            .map(|r| {
                vec![
                    Datum::from(r.name),
                    Datum::from(r.value),
                    Datum::from(r.used_by),
                    Datum::from(r.origin),
                    Datum::from(r.set),
                ]
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_carries_the_constants_the_claims_use() {
        let t = rules_table();
        let text = serde_json::to_string(&t).unwrap();
        // the values come from the constants: change one and the table changes
        assert!(text.contains(&format!("{CONVERGED_ENERGY}")));
        assert!(text.contains(&format!("{MINIMALITY_TOLERANCE:e}")));
        assert!(text.contains(&format!("p ≥ {CONVERGENCE_EXPONENT}")));
        assert!(text.contains(&format!("p ≤ {SCALING_EXPONENT_MAX}")));
        assert!(text.contains(&format!("|ΔΨ|/Ψ > {PSI_DISTINCT:e}")));
        // the late rules say so
        let late: Vec<_> = rules()
            .into_iter()
            .filter(Rule::is_late)
            .map(|r| r.name)
            .collect();
        assert!(late.contains(&"stand-in equilibrium"), "{late:?}");
        // a rule set before a run but after some of its results were seen
        // is late (the text-prefix filter missed these two)
        assert!(
            late.contains(&"the lattice converges to the ribbon"),
            "{late:?}"
        );
        assert!(
            late.contains(&"Newton's time per iteration scales well"),
            "{late:?}"
        );
        assert!(late.contains(&"soft-mode decay statistic"), "{late:?}");
        // every rule states its timing in words that agree with the flag
        for r in rules() {
            let says_after =
                r.set.contains("after") && r.set.contains("seen") || r.set.starts_with("after");
            assert_eq!(r.is_late(), says_after, "{}: {}", r.name, r.set);
        }
    }
}

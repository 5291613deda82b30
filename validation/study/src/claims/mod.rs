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
//! * **resolution**: the paper's results are for `173 < N_l < 347` (SI
//!   §2); a paper claim evaluated on coarser bands is inconclusive at this
//!   resolution ([`resolution`]; the default report's `paper-resolution`
//!   sweep is in that range, `quick` is not).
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
//!
//! Lives here: the claim record [`Claim`], the thresholds, the shared
//! helpers and [`evaluate_all`]; the evaluators, one file per family:
//! * [`energy`] — how `Ψ` and its parts depend on `a` (`psi_s_fraction`,
//!   `psi_decreases_with_a`, `psi_increases_with_a`);
//! * [`shape`] — the shapes: centreline counts, self-intersection and the
//!   flat annulus at `a = π`;
//! * [`mesh`] — mesh convergence (`mesh_converged`);
//! * [`metastable`](mod@metastable) — C14, non-collapsed bands at large
//!   `k` at best metastable (`metastable`), over every start and minimiser;
//! * [`models`] — lattice against continuum energies on the same shapes
//!   (`bending_agreement`, `area_stretch_below_lattice`, `stvk_closes_gap`).

use serde::{Deserialize, Serialize};

use super::cases::CaseRow;
use super::convergence::ConvergenceStudy;
use latcon::minimise::Method;
use latcon_report::{CheckRow, Datum, Table, Tolerance, Verdict};
use latcon_scene::mutant::Mutant;

mod energy;
mod mesh;
pub mod metastable;
#[cfg(test)]
mod metastable_tests;
mod models;
pub mod resolution;
mod shape;
#[cfg(test)]
mod tests;

pub use energy::{psi_decreases_with_a, psi_increases_with_a, psi_s_fraction};
pub use mesh::mesh_converged;
pub use metastable::metastable;
pub use models::{
    agreement_id, area_stretch_below_lattice, bending_agreement, stvk_closes_gap, ModuliUsed,
};
pub use shape::{centreline_counts, flat_annulus_at_pi, self_intersecting_at_pi};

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
            standing: Default::default(),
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

/// The series a claim along `a` compares within: one row count `m` of a
/// fixed-resolution sweep (`m = 8`), or the whole paper-resolution sweep,
/// whose `m` varies with `a` and whose `N_l` does not (`N_l > 173`).
fn series(r: &CaseRow) -> String {
    if r.sweep == crate::plan::PAPER_RESOLUTION {
        format!("N_l > {}", resolution::PAPER_N_L[0])
    } else {
        format!("m = {}", r.m)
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
    let by = match r.method {
        None | Some(Method::Newton) => String::new(),
        Some(m) => format!(" ({} stands in)", m.as_str()),
    };
    match r.unusable_reason() {
        None if r.self_intersections > 0 => format!("usable (self-intersecting){by}").into(),
        None => format!("usable{by}").into(),
        Some(why) => why.into(),
    }
}

/// Verdict of "`value` strictly monotone (decreasing if `decreasing`)
/// along `seq`" where `seq` holds `(label, value, usable)` in axis order
/// (read in reverse under [`Mutant::StudyAxesReversed`]).
/// Returns the verdict and the violations (label pairs).
fn monotone(
    seq: &[(String, f64, bool)],
    decreasing: bool,
    mutant: Option<Mutant>,
) -> (Verdict, Vec<String>, usize) {
    let mut good: Vec<&(String, f64, bool)> =
        seq.iter().filter(|s| s.2 && s.1.is_finite()).collect();
    if latcon_scene::mutant::reverses_study_axes(mutant) {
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

/// Every claim, in the report's order. `main`: lattice, Sadowsky-type
/// start, Newton equilibria of the paper-resolution sweep (or, where it
/// does not run, of the main sweep with its stand-ins); `k6`: every such equilibrium
/// at `k = 1e-6` (main and convergence sweeps). `mutant`: the
/// deliberately wrong model the study runs under (`None`: the true one).
pub fn evaluate_all(
    main: &[&CaseRow],
    k6: &[&CaseRow],
    convergence: Option<&ConvergenceStudy>,
    mutant: Option<Mutant>,
) -> Vec<Claim> {
    let limit = convergence.and_then(|c| {
        c.at(1e-6)
            .and_then(|at| at.sequence("psi_s_fraction"))
            .and_then(|s| s.limit)
            .map(|l| (c.a_pi, l))
    });
    use resolution::{at_paper_resolution as at, coarsest, coarsest_finest};
    let all = coarsest(main);
    let of = |keep: fn(&CaseRow) -> bool| {
        let rows: Vec<&CaseRow> = main.iter().copied().filter(|r| keep(r)).collect();
        coarsest(&rows)
    };
    let at_pi = of(|r| r.a_pi == 1);
    let at_k6 = of(|r| same_k(r.k, 1e-6));
    let k6_rows: Vec<&CaseRow> = k6.iter().copied().filter(|r| same_k(r.k, 1e-6)).collect();
    vec![
        at(psi_s_fraction(k6, limit), coarsest_finest(&k6_rows)),
        at(psi_decreases_with_a(main, mutant), all),
        at(psi_increases_with_a(main), all),
        at(centreline_counts(main), at_k6),
        mesh_converged(convergence),
        at(self_intersecting_at_pi(main), at_pi),
        at(flat_annulus_at_pi(main), at_pi),
        at(bending_agreement(main, ModuliUsed::LatticeExact), all),
        at(bending_agreement(main, ModuliUsed::Si), all),
        at(area_stretch_below_lattice(main), all),
        stvk_closes_gap(main),
    ]
}

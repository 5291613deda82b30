//! Claim C14, `mobius.metastable` (main §3.2): "for k sufficiently large,
//! non-collapsed bands are at best metastable". Tested on every band
//! (`m`, `a`, `k ≥ K_LARGE`) with the equilibria the study's starts and
//! minimisers reach on it.
//!
//! Lives here: [`metastable`] and its per-band classification
//! [`BandFinding`]. A state is an equilibrium the run converged to (a
//! failed or unconverged run is not a state); it is *collapsed* where it
//! self-intersects (the lattice has no self-contact, so a collapsed band
//! passes through itself; the flat annulus is double-covered and counts),
//! and *stable* where its Morse index is 0 (the recorded modes' index,
//! eigenvalues below `−1e-9 max|H_ii|`; without modes, the Hessian test at
//! the same shift). Two states differ when their `Ψ` differ by more than
//! [`PSI_DISTINCT`] relative. Per band, with `N` the lowest-`Ψ` stable
//! non-collapsed state:
//! * a stable state lower than `N` → **metastable** (holds);
//! * no stable non-collapsed state but a non-collapsed saddle → the
//!   non-collapsed band is unstable (holds: "at best metastable");
//! * a distinct stable state exists and every one is higher than `N` →
//!   **the non-collapsed is the lower minimum** (fails);
//! * no other distinct stable state, or no non-collapsed state at all →
//!   inconclusive (what was found is said).
//!
//! Over the bands: [`combine`] (fails if any band fails).

use super::{combine, groups, table, Claim};
use crate::branches::BandState;
use crate::cases::{a_label, k_label, CaseRow};
use latcon_report::{Datum, Verdict};

/// "k sufficiently large": the paper's `k ∈ {10⁻¹, …, 1}`.
pub const K_LARGE: f64 = 0.1;
/// Two equilibria are different states when `|ΔΨ|/Ψ` exceeds this.
pub const PSI_DISTINCT: f64 = 1e-6;

/// The Morse index of a state, as recorded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Index {
    Exact(usize),
    /// At least this many unstable directions (the eigensolver's slice
    /// did not reach past −tolerance): not stable when > 0.
    AtLeast(usize),
    /// The Hessian test failed, no modes: a saddle of unknown index.
    Saddle,
    Unknown,
}

struct State {
    /// Start and method, or the continuation it comes from.
    source: String,
    psi: f64,
    index: Index,
    collapsed: bool,
}

impl State {
    fn stable(&self) -> bool {
        self.index == Index::Exact(0)
    }
    fn describe(&self) -> String {
        format!(
            "{} Ψ = {:.6e} ({}, {})",
            if self.collapsed {
                "collapsed"
            } else {
                "non-collapsed"
            },
            self.psi,
            index_label(self.index),
            self.source
        )
    }
}

fn index_label(i: Index) -> String {
    match i {
        Index::Exact(n) => format!("index {n}"),
        Index::AtLeast(n) => format!("index ≥ {n}"),
        Index::Saddle => "saddle".into(),
        Index::Unknown => "index unknown".into(),
    }
}

fn state(r: &CaseRow) -> Option<State> {
    if r.error.is_some() || !r.converged {
        return None;
    }
    let psi = r.psi().filter(|p| p.is_finite())?;
    let lower_bound = r.modes.as_ref().is_some_and(|m| m.morse_is_lower_bound());
    let index = match (r.modes.as_ref().and_then(|m| m.morse_index), r.stable) {
        (Some(n), _) if lower_bound => Index::AtLeast(n),
        (Some(n), _) => Index::Exact(n),
        (None, Some(true)) => Index::Exact(0),
        (None, Some(false)) => Index::Saddle,
        (None, None) => Index::Unknown,
    };
    Some(State {
        source: format!("{} start, {}", r.start.as_str(), r.method_name()),
        psi,
        index,
        collapsed: r.self_intersections > 0,
    })
}

/// What one band shows.
#[derive(Debug, Clone, PartialEq)]
pub enum BandFinding {
    /// A stable state below the lowest stable non-collapsed one.
    Metastable {
        non_collapsed: f64,
        lower: f64,
    },
    /// Non-collapsed states exist, none is stable.
    NonCollapsedUnstable,
    /// Every other distinct stable state is above the non-collapsed one.
    NonCollapsedLowest {
        non_collapsed: f64,
        next: f64,
    },
    /// One stable non-collapsed state, nothing distinct to compare with.
    NoLowerStableState {
        non_collapsed: f64,
    },
    NoNonCollapsedState,
}

impl BandFinding {
    pub fn verdict(&self) -> Verdict {
        match self {
            BandFinding::Metastable { .. } | BandFinding::NonCollapsedUnstable => Verdict::Holds,
            BandFinding::NonCollapsedLowest { .. } => Verdict::Fails,
            BandFinding::NoLowerStableState { .. } | BandFinding::NoNonCollapsedState => {
                Verdict::Inconclusive
            }
        }
    }
    pub fn text(&self) -> String {
        match self {
            BandFinding::Metastable {
                non_collapsed,
                lower,
            } => format!("metastable: Ψ = {non_collapsed:.6e} above a stable Ψ = {lower:.6e}"),
            BandFinding::NonCollapsedUnstable => {
                "non-collapsed states found only as saddles".into()
            }
            BandFinding::NonCollapsedLowest {
                non_collapsed,
                next,
            } => format!(
                "non-collapsed is the lower minimum: Ψ = {non_collapsed:.6e} below the other stable Ψ = {next:.6e}"
            ),
            BandFinding::NoLowerStableState { non_collapsed } => {
                format!("no lower stable state found (non-collapsed Ψ = {non_collapsed:.6e} is the only stable state)")
            }
            BandFinding::NoNonCollapsedState => "no non-collapsed equilibrium found".into(),
        }
    }
}

fn finding(states: &[State]) -> BandFinding {
    let non_collapsed: Vec<&State> = states.iter().filter(|s| !s.collapsed).collect();
    if non_collapsed.is_empty() {
        return BandFinding::NoNonCollapsedState;
    }
    let Some(n) = non_collapsed
        .iter()
        .filter(|s| s.stable())
        .min_by(|a, b| a.psi.total_cmp(&b.psi))
    else {
        return if non_collapsed.iter().any(|s| s.index != Index::Unknown) {
            BandFinding::NonCollapsedUnstable
        } else {
            BandFinding::NoNonCollapsedState
        };
    };
    let distinct = |s: &&State| (s.psi - n.psi).abs() > PSI_DISTINCT * n.psi.abs();
    let others: Vec<&State> = states
        .iter()
        .filter(|s| s.stable())
        .filter(distinct)
        .collect();
    if let Some(lower) = others
        .iter()
        .filter(|s| s.psi < n.psi)
        .min_by(|a, b| a.psi.total_cmp(&b.psi))
    {
        return BandFinding::Metastable {
            non_collapsed: n.psi,
            lower: lower.psi,
        };
    }
    match others.iter().min_by(|a, b| a.psi.total_cmp(&b.psi)) {
        Some(next) => BandFinding::NonCollapsedLowest {
            non_collapsed: n.psi,
            next: next.psi,
        },
        None => BandFinding::NoLowerStableState {
            non_collapsed: n.psi,
        },
    }
}

/// A continuation state, if it is an equilibrium of its band
/// ([`BandState::accepted`]).
fn branch_state(s: &BandState) -> Option<State> {
    if !s.accepted() || !s.psi.is_finite() {
        return None;
    }
    Some(State {
        source: s.source.clone(),
        psi: s.psi,
        index: s.morse_index.map_or(Index::Unknown, Index::Exact),
        collapsed: s.self_intersections > 0,
    })
}

/// `mobius.metastable` (module docs) over `rows`: lattice equilibria of
/// every start and minimiser (the `main`, `twisted` and `failures-*`
/// sweeps), and `branches`: the continuation's states at the bands' `k`
/// (each joins the band of its `m`, `a` and `k` if it is an equilibrium
/// there, [`BandState::accepted`]).
pub fn metastable(rows: &[&CaseRow], branches: &[BandState]) -> Claim {
    let large: Vec<&CaseRow> = rows.iter().copied().filter(|r| r.k >= K_LARGE).collect();
    let mut verdicts = Vec::new();
    let mut reasons = Vec::new();
    let mut numbers = Vec::new();
    let mut metastable = 0;
    for ((m, a, kb), g) in groups(&large, |r| (r.m, r.a_pi, r.k.to_bits())) {
        let k = f64::from_bits(kb);
        let mut states: Vec<State> = g.iter().filter_map(|r| state(r)).collect();
        states.extend(
            branches
                .iter()
                .filter(|s| s.m == m && s.a_pi == a && s.k.to_bits() == kb)
                .filter_map(branch_state),
        );
        let f = finding(&states);
        if matches!(f, BandFinding::Metastable { .. }) {
            metastable += 1;
        }
        verdicts.push(f.verdict());
        reasons.push(format!(
            "m = {m}, a = {}, k = {}: {}",
            a_label(a),
            k_label(k),
            f.text()
        ));
        let mut listed: Vec<&State> = states.iter().collect();
        listed.sort_by(|a, b| a.psi.total_cmp(&b.psi));
        numbers.push(vec![
            Datum::from(m),
            Datum::from(a_label(a)),
            Datum::from(k_label(k)),
            Datum::from(states.len()),
            Datum::from(
                listed
                    .iter()
                    .map(|s| s.describe())
                    .collect::<Vec<_>>()
                    .join("; "),
            ),
            Datum::from(f.text()),
        ]);
    }
    Claim {
        id: "mobius.metastable".into(),
        title: "C14: for large k, non-collapsed bands are at best metastable".into(),
        statement: "for k sufficiently large, non-collapsed bands are at best metastable, since Ψ_s exhibits oscillations at k = 10^0 observed for small values of a".into(),
        source: "main text §3.2".into(),
        definition: format!(
            "per band with k ≥ {K_LARGE}: metastable where a stable (Morse index 0, eigenvalues below −1e-9 max|H_ii|) state of lower Ψ (by > {PSI_DISTINCT:e} relative) than the lowest stable non-collapsed (not self-intersecting) equilibrium is found among the starts, minimisers and the branches in k (their states at the band's k with ‖P∇E‖ ≤ {:e} there)", crate::branches::BRANCH_EQUILIBRIUM
        ),
        verdict: combine(&verdicts),
        reason: if verdicts.is_empty() {
            format!("no bands with k ≥ {K_LARGE}")
        } else {
            reasons.join("; ")
        },
        expected: "a lower stable state on every band".into(),
        measured: format!("{metastable}/{} bands metastable", verdicts.len()).into(),
        numbers: table(
            "Equilibria per band at large k (every start and minimiser, and the branches in k), lowest Ψ first",
            &["m", "a", "k", "states", "states found", "finding"],
            numbers,
        ),
    }
}

//! Branches in k (issue 12 item 5): for each `a` of the study at its
//! paper resolution, the branch of lattice equilibria in `ln k` through a
//! stored case state, followed by [`latcon::minimise::continue_branch`]
//! with Ψ, the lowest non-rigid eigenvalues, the Morse index and the
//! self-intersection count at every point, and its folds and
//! bifurcations. The states the branch reaches at the study's own `k ≥`
//! [`K_LARGE`](crate::claims::metastable::K_LARGE) are handed to
//! C14 as further equilibria of those bands ([`BandState`]).
//!
//! Which branches ([`plan_branches`]): per `a`, **up** from the `main`
//! sweep's stored Newton state at the largest study `k` below `K_LARGE`
//! (a non-collapsed band on the default grid), through every study `k ≥
//! K_LARGE` at that `a` up to `k = 1`; **down** from the lowest-Ψ
//! stable stored state at the largest study `k` (any start or minimiser of
//! C14's sweeps) when it is a different state (Ψ differs by more than
//! `PSI_DISTINCT`) from where the up branch ended there, or when the up
//! branch did not get there, back down through the study's `k` to the up
//! branch's start.
//!
//! Lives here: the records ([`BandBranch`], [`BranchPointRecord`],
//! [`BranchEventRecord`], [`BandState`]) and the plan; [`follow`] runs one
//! branch from a state, [`section`] turns them into the report section
//! and its conclusions; `tests` holds the tests.

pub mod follow;
pub mod section;
#[cfg(test)]
mod tests;

use latcon::minimise::{EventKind, StepKind};
use serde::Serialize;

use super::cases::CaseRow;
use super::claims::metastable::{K_LARGE, PSI_DISTINCT};

/// A continuation state counts as an equilibrium of band `(m, a, k)` when
/// `‖P∇E‖₂` of the lattice energy built afresh at the band's `k` (rigid
/// part projected out) is at most this: the study's own gradient
/// tolerance (its Newton runs stop at `‖∇E‖ ≤ 1e-8`). Set in the session
/// that added the branches section (2026-12-17), before it was first run.
pub const BRANCH_EQUILIBRIUM: f64 = 1e-8;

/// Which way along `k` a branch was followed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Direction {
    Up,
    Down,
}

impl Direction {
    pub fn as_str(self) -> &'static str {
        match self {
            Direction::Up => "up",
            Direction::Down => "down",
        }
    }
}

/// One point of a followed branch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BranchPointRecord {
    pub k: f64,
    pub psi: f64,
    /// The driver's `‖P∇E‖₂` at the point.
    pub gradient_norm: f64,
    /// `None`: the `LDLᵀ` of `H + σI` broke down there.
    pub morse_index: Option<usize>,
    /// The lowest non-rigid eigenvalues, ascending.
    pub eigenvalues: Vec<f64>,
    /// `t_p` of the unit tangent (oriented along the branch).
    pub tangent_parameter: f64,
    pub step: StepKind,
    /// Intersecting face pairs of the shape (the study's collapsed test).
    pub self_intersections: usize,
}

/// A fold or bifurcation the driver reported.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BranchEventRecord {
    pub kind: EventKind,
    /// Located `k`.
    pub k: f64,
    /// Between point `after` and `after + 1` of [`BandBranch::points`].
    pub after: usize,
    pub morse_before: Option<usize>,
    pub morse_after: Option<usize>,
}

/// A state of the branch at one of the study's `k`, checked afresh.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BandState {
    pub m: usize,
    pub a_pi: u32,
    /// The band's `k` (the study grid's number, compare with `==`).
    pub k: f64,
    /// The `k` the continuation put the state at.
    pub point_k: f64,
    /// Ψ of the lattice energy built afresh at `k`.
    pub psi: f64,
    /// `‖P∇E‖₂` of that energy.
    pub gradient_norm: f64,
    pub morse_index: Option<usize>,
    pub self_intersections: usize,
    /// Where it comes from, e.g. `continuation up from newton at k = 1e-2`.
    pub source: String,
}

impl BandState {
    /// An equilibrium of its band: at the band's `k` (to 1e-9 relative)
    /// with `‖P∇E‖₂ ≤` [`BRANCH_EQUILIBRIUM`] there.
    pub fn accepted(&self) -> bool {
        (self.point_k / self.k - 1.0).abs() <= 1e-9 && self.gradient_norm <= BRANCH_EQUILIBRIUM
    }
}

/// One followed branch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BandBranch {
    pub m: usize,
    pub a_pi: u32,
    pub n_l: usize,
    pub direction: Direction,
    /// The case whose stored state started it, and its method and `k`.
    pub start_id: String,
    pub start_method: String,
    pub start_k: f64,
    /// The study's `k` it was to pass, in order.
    pub targets: Vec<f64>,
    pub points: Vec<BranchPointRecord>,
    pub events: Vec<BranchEventRecord>,
    /// States at the targets it reached.
    pub band_states: Vec<BandState>,
    /// Why it ended (`reached k = 1`, or the driver's stop).
    pub stop: String,
    /// Whether it passed every target.
    pub complete: bool,
    pub wall_time: f64,
    /// Why it could not start.
    pub error: Option<String>,
}

/// What to follow for one `a`: the start row and its targets.
#[derive(Debug, Clone)]
pub struct PlannedBranch<'a> {
    pub direction: Direction,
    pub start: &'a CaseRow,
    pub targets: Vec<f64>,
}

fn has_state(r: &CaseRow) -> bool {
    r.state.is_some() && r.usable() && r.psi().is_some_and(f64::is_finite)
}

/// The up branch of one `a` (module docs): `main` rows at `m` and `a_pi`.
pub fn plan_up<'a>(main: &[&'a CaseRow], m: usize, a_pi: u32) -> Option<PlannedBranch<'a>> {
    let at: Vec<&CaseRow> = main
        .iter()
        .copied()
        .filter(|r| r.m == m && r.a_pi == a_pi)
        .collect();
    let start = at
        .iter()
        .copied()
        .filter(|r| r.k < K_LARGE && has_state(r))
        .max_by(|a, b| a.k.total_cmp(&b.k))?;
    let mut targets: Vec<f64> = at.iter().map(|r| r.k).filter(|&k| k >= K_LARGE).collect();
    if !targets.contains(&1.0) {
        targets.push(1.0);
    }
    targets.sort_by(f64::total_cmp);
    targets.dedup();
    Some(PlannedBranch {
        direction: Direction::Up,
        start,
        targets,
    })
}

/// The down branch of one `a` (module docs), given the up branch's states:
/// from the lowest-Ψ stable stored state (`candidates`: C14's rows) at the
/// largest target, if it is not where the up branch got to.
pub fn plan_down<'a>(
    candidates: &[&'a CaseRow],
    up: &PlannedBranch,
    up_states: &[BandState],
) -> Option<PlannedBranch<'a>> {
    let top = *up.targets.last()?;
    let (m, a_pi) = (up.start.m, up.start.a_pi);
    let start = candidates
        .iter()
        .copied()
        .filter(|r| r.m == m && r.a_pi == a_pi && r.k == top && has_state(r))
        .filter(|r| r.model == crate::sweep::grid::SweepModel::Lattice)
        .min_by(|a, b| {
            a.psi()
                .unwrap_or(f64::NAN)
                .total_cmp(&b.psi().unwrap_or(f64::NAN))
        })?;
    let psi = start.psi()?;
    let same = up_states
        .iter()
        .filter(|s| s.k == top && s.accepted())
        .any(|s| (s.psi - psi).abs() <= PSI_DISTINCT * psi.abs());
    if same {
        return None;
    }
    let mut targets: Vec<f64> = up.targets.iter().copied().filter(|&k| k < top).collect();
    targets.push(up.start.k);
    targets.sort_by(|a, b| b.total_cmp(a));
    targets.dedup();
    Some(PlannedBranch {
        direction: Direction::Down,
        start,
        targets,
    })
}

/// Every branch of the study: per `a` of the `main` sweep at its first `m`
/// the up branch, then the down branch where it makes sense; `a` in
/// parallel.
pub fn follow_all(main_m0: &[&CaseRow], c14_rows: &[&CaseRow]) -> Vec<BandBranch> {
    use rayon::prelude::*;
    let Some(m) = main_m0.iter().map(|r| r.m).min() else {
        return Vec::new();
    };
    let mut a_values: Vec<u32> = main_m0.iter().map(|r| r.a_pi).collect();
    a_values.sort_unstable();
    a_values.dedup();
    a_values
        .par_iter()
        .flat_map_iter(|&a_pi| {
            let mut out = Vec::new();
            let Some(up) = plan_up(main_m0, m, a_pi) else {
                return out;
            };
            let b = follow::follow_planned(&up);
            let down = plan_down(c14_rows, &up, &b.band_states);
            out.push(b);
            if let Some(d) = down {
                out.push(follow::follow_planned(&d));
            }
            out
        })
        .collect()
}

/// The accepted states of every branch, for C14.
pub fn band_states(branches: &[BandBranch]) -> Vec<BandState> {
    branches
        .iter()
        .flat_map(|b| b.band_states.iter().filter(|s| s.accepted()).cloned())
        .collect()
}

//! Follows one planned branch from its case's stored state: a chain of
//! [`continue_branch`] segments, one per study `k` it must pass, each
//! with the family [`SoftScaled`] of the lattice energy built at the
//! segment's start `k`, so every segment ends (in natural steps) exactly
//! at the study's `k`. A segment that ends past its target (pseudo-
//! arclength steps do not land on a given `k`) is brought back to the
//! target by a short natural continuation from its last point (which is
//! then dropped from the branch's points); a segment
//! that turns back (a fold), runs out of steps or fails ends the branch.
//!
//! Every state handed to C14 is checked afresh ([`fresh`]): Ψ and
//! `‖P∇E‖₂` of the lattice energy built at the band's own `k`.

use std::time::Instant;

use latcon::measure::{self_intersections, IntersectParams};
use latcon::mesh::LatticeMesh;
use latcon::minimise::{
    continue_branch, Branch, BranchPoint, BranchStop, ContinuationOptions, Objective, SoftScaled,
};
use latcon_lattice::{LatticeModel, LatticeTerms};

use super::{BandBranch, BandState, BranchEventRecord, BranchPointRecord, PlannedBranch};
use crate::cases::k_label;
use crate::sweep::runner::read_state;
use crate::StudyError;

/// The driver's options towards `p_end = ln k_end`: steps of 0.5 in
/// `ln k` growing to 1 (twice the lattice test's, `tests/branches.rs`, to
/// keep the report's added time small), the corrector to `‖P∇E‖₂ ≤`
/// [`super::BRANCH_EQUILIBRIUM`] (the study's tolerance: its stored
/// states need no correction; 1e-9 sat at the round-off floor of the
/// m = 8 bands, measured: a = 2π stalled at ‖P∇E‖ ≈ 9e-10, and from
/// a = π's stored state the corrector wandered off along the soft mode),
/// two tracked eigenvalues; a branch whose step falls below 1e-3 in `ln
/// k` ends there (the default 1e-6 let a = 2π's up branch spend 13 tiny
/// steps, ~12 s, stuck at k = 0.278 before giving up; measured).
pub fn options(p_end: f64) -> ContinuationOptions {
    ContinuationOptions {
        p_end,
        step: 0.5,
        min_step: 1e-3,
        max_step: 1.0,
        gradient_tolerance: super::BRANCH_EQUILIBRIUM,
        eigenvalues: 2,
        max_points: 60,
        ..Default::default()
    }
}

/// The lattice energy of the study's bands (`k_l = 1`, `w = 1`, so `kθ =
/// k`) at `k`.
fn energy_at(mesh: &LatticeMesh, k: f64) -> latcon::energy::Energy {
    LatticeModel::from_stretchability(k).energy(mesh, LatticeTerms::All)
}

/// `(Ψ, ‖P∇E‖₂)` of `x` with the energy built afresh at `k` (`P`: the
/// rigid motions projected out, as the driver's corrector measures it).
pub fn fresh(mesh: &LatticeMesh, x: &[f64], k: f64) -> (f64, f64) {
    let e = energy_at(mesh, k);
    let mut g = vec![0.0; x.len()];
    let value = e.value_gradient(x, &mut g);
    for z in e.zero_modes(x) {
        let c: f64 = z.iter().zip(&g).map(|(a, b)| a * b).sum();
        g.iter_mut().zip(&z).for_each(|(gi, zi)| *gi -= c * zi);
    }
    let norm = g.iter().map(|v| v * v).sum::<f64>().sqrt();
    (value / mesh.reference_area(), norm)
}

fn intersections(mesh: &LatticeMesh, x: &[f64]) -> usize {
    let points: Vec<[f64; 3]> = x.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
    self_intersections(&mesh.mesh, &points, &IntersectParams::default()).count
}

fn record(mesh: &LatticeMesh, q: &BranchPoint) -> BranchPointRecord {
    BranchPointRecord {
        k: q.parameter.exp(),
        psi: q.energy / mesh.reference_area(),
        gradient_norm: q.gradient_norm,
        morse_index: q.morse_index,
        eigenvalues: q.eigenvalues.clone(),
        tangent_parameter: q.tangent_parameter,
        step: q.step,
        self_intersections: intersections(mesh, &q.x),
    }
}

/// One segment from `x` at `k0` towards `k1`.
fn segment(mesh: &LatticeMesh, x: &[f64], k0: f64, k1: f64) -> Result<Branch, StudyError> {
    let energy = energy_at(mesh, k0);
    let family = SoftScaled {
        objective: &energy,
        p0: k0.ln(),
    };
    Ok(continue_branch(&family, x, k0.ln(), &options(k1.ln()))?)
}

/// The state at `target`, checked afresh, as a band state.
pub fn band_state(
    mesh: &LatticeMesh,
    (m, a_pi): (usize, u32),
    q: &BranchPoint,
    target: f64,
    source: &str,
) -> BandState {
    let (psi, gradient_norm) = fresh(mesh, &q.x, target);
    BandState {
        m,
        a_pi,
        k: target,
        point_k: q.parameter.exp(),
        psi,
        gradient_norm,
        morse_index: q.morse_index,
        self_intersections: intersections(mesh, &q.x),
        source: source.into(),
    }
}

fn lands_on(q: &BranchPoint, target: f64) -> bool {
    (q.parameter - target.ln()).abs() <= 1e-12 * (1.0 + target.ln().abs())
}

/// Follows `plan` (module docs).
pub fn follow_planned(plan: &PlannedBranch) -> BandBranch {
    let t0 = Instant::now();
    let start = plan.start;
    let mut b = BandBranch {
        m: start.m,
        a_pi: start.a_pi,
        n_l: start.n_l,
        direction: plan.direction,
        start_id: start.id.clone(),
        start_method: start.method_name().to_string(),
        start_k: start.k,
        targets: plan.targets.clone(),
        points: Vec::new(),
        events: Vec::new(),
        band_states: Vec::new(),
        stop: String::new(),
        complete: false,
        wall_time: 0.0,
        error: None,
    };
    let source = format!(
        "continuation {} from {} at k = {}",
        plan.direction.as_str(),
        start.method_name(),
        k_label(start.k)
    );
    let mesh = match start.lattice_mesh() {
        Ok(m) => m,
        Err(e) => {
            b.error = Some(e.to_string());
            return b;
        }
    };
    let x = match start.state.as_ref().map(|p| read_state(p)) {
        Some(Ok(x)) => x,
        Some(Err(e)) => {
            b.error = Some(e.to_string());
            return b;
        }
        None => {
            b.error = Some("no stored state".into());
            return b;
        }
    };
    // the energy built here is the case's: same Ψ at the stored state
    let (psi, _) = fresh(&mesh, &x, start.k);
    let recorded = start.psi().unwrap_or(f64::NAN);
    let agrees = (psi - recorded).abs() <= 1e-9 * recorded.abs();
    if !agrees {
        b.error = Some(format!(
            "the energy rebuilt at k = {} gives Ψ = {psi:e} at the stored state, the case recorded {recorded:e}",
            start.k
        ));
        return b;
    }
    follow_from(&mut b, &mesh, x, &source);
    b.wall_time = t0.elapsed().as_secs_f64();
    b
}

/// The segments of `b.targets` from `x` at `b.start_k`.
pub(crate) fn follow_from(b: &mut BandBranch, mesh: &LatticeMesh, mut x: Vec<f64>, source: &str) {
    let band = (b.m, b.a_pi);
    let mut k = b.start_k;
    for (i, &target) in b.targets.clone().iter().enumerate() {
        let seg = match segment(mesh, &x, k, target) {
            Ok(s) => s,
            Err(e) => {
                b.stop = format!("segment to k = {}: {e}", k_label(target));
                return;
            }
        };
        // a later segment's start is the previous segment's end
        let skip = usize::from(i > 0);
        let offset = b.points.len() - skip.min(b.points.len());
        for e in &seg.events {
            b.events.push(BranchEventRecord {
                kind: e.kind,
                k: e.parameter.exp(),
                after: offset + e.after,
                morse_before: e.morse_before,
                morse_after: e.morse_after,
            });
        }
        let Some(last) = seg.points.last() else {
            b.stop = "empty segment".into();
            return;
        };
        let landed = match &seg.stop {
            BranchStop::ReachedEnd if lands_on(last, target) => {
                b.points
                    .extend(seg.points.iter().skip(skip).map(|q| record(mesh, q)));
                Some(last.clone())
            }
            BranchStop::ReachedEnd => {
                // past the target by arclength: back to it by natural steps;
                // the point past it is not kept (the branch's points stay
                // monotone in k where the branch is)
                let n = seg.points.len() - 1;
                b.points
                    .extend(seg.points[..n].iter().skip(skip).map(|q| record(mesh, q)));
                let back = match segment(mesh, &last.x, last.parameter.exp(), target) {
                    Ok(back) if back.stop == BranchStop::ReachedEnd => {
                        back.points.last().filter(|q| lands_on(q, target)).cloned()
                    }
                    _ => None,
                };
                if let Some(q) = &back {
                    b.points.push(record(mesh, q));
                }
                back
            }
            other => {
                b.points
                    .extend(seg.points.iter().skip(skip).map(|q| record(mesh, q)));
                b.stop = format!(
                    "towards k = {}: {} at k = {:.4e}",
                    k_label(target),
                    stop_text(other),
                    last.parameter.exp()
                );
                return;
            }
        };
        let Some(q) = landed else {
            b.stop = format!(
                "passed k = {} by arclength and could not be brought back to it",
                k_label(target)
            );
            return;
        };
        b.band_states
            .push(band_state(mesh, band, &q, target, source));
        x = q.x;
        k = target;
    }
    b.complete = true;
    b.stop = format!(
        "reached k = {}",
        b.targets.last().map_or(String::new(), |&k| k_label(k))
    );
}

fn stop_text(s: &BranchStop) -> String {
    match s {
        BranchStop::ReachedEnd => "reached the end".into(),
        BranchStop::LeftRange => "turned back out of the interval (a fold)".into(),
        BranchStop::MaxPoints => "too many points".into(),
        BranchStop::StepTooSmall(d) => format!("step too small ({d})"),
    }
}

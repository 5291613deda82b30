//! Tests of the branches in k: the section's findings on synthetic
//! branches (a fold, an index change, a collapse, and the driver's events
//! taken away — the mutant the findings must catch), the fresh check of a
//! state at the wrong k (derived expected gradient), and C14 with a
//! continuation state.

use latcon::minimise::{EventKind, StepKind};

use super::section::{findings, sentence};
use super::*;
use crate::cases::Energies;
use crate::claims::metastable;
use latcon_report::Verdict;

fn point(k: f64, index: usize, self_intersections: usize) -> BranchPointRecord {
    BranchPointRecord {
        k,
        psi: k,
        gradient_norm: 1e-10,
        morse_index: Some(index),
        eigenvalues: vec![if index == 0 { 1e-3 } else { -1e-3 }, 1e-2],
        tangent_parameter: 1.0,
        step: StepKind::Natural,
        self_intersections,
    }
}

fn branch(points: Vec<BranchPointRecord>, events: Vec<BranchEventRecord>) -> BandBranch {
    BandBranch {
        m: 8,
        a_pi: 1,
        n_l: 22,
        direction: Direction::Up,
        start_id: "lattice_sadowsky_m8_a1pi_k1e-02".into(),
        start_method: "newton".into(),
        start_k: 0.1,
        targets: vec![1.0],
        points,
        events,
        band_states: Vec::new(),
        stop: "reached k = 1e0".into(),
        complete: true,
        wall_time: 0.5,
        error: None,
    }
}

fn event(kind: EventKind, k: f64, after: usize, before: usize, next: usize) -> BranchEventRecord {
    BranchEventRecord {
        kind,
        k,
        after,
        morse_before: Some(before),
        morse_after: Some(next),
    }
}

/// A fold: k = 0.1, 0.2, 0.3 then back 0.25, 0.2 (turn at point 2), the
/// index 0 → 1 past it (the unstable side of a fold has one negative
/// eigenvalue). With the driver's fold event the sentence reports the fold
/// and the index change, and nothing unreported; the mutant driver that
/// reports no event (a natural-parameter driver cannot see a fold) is
/// caught: the turn and the index change are flagged.
#[test]
fn a_fold_is_reported_and_a_missing_fold_event_is_caught() {
    let pts = vec![
        point(0.1, 0, 0),
        point(0.2, 0, 0),
        point(0.3, 0, 0),
        point(0.25, 1, 0),
        point(0.2, 1, 0),
    ];
    let good = branch(pts.clone(), vec![event(EventKind::Fold, 0.31, 2, 0, 1)]);
    let f = findings(&good);
    assert_eq!(f.turns, vec![(2, 0.3)]);
    assert_eq!(f.index_changes, vec![(2, 0.3, 0.25, 0, 1)]);
    assert_eq!((f.unreported_turns, f.unreported_index_changes), (0, 0));
    assert_eq!(f.index_range, Some((0, 1)));
    let s = sentence(&good);
    assert!(s.contains("fold at k = 3.1000e-1"), "{s}");
    assert!(
        s.contains("index 0 → 1 between k = 3.0000e-1 and 2.5000e-1"),
        "{s}"
    );
    assert!(!s.contains("no fold reported"), "{s}");
    // the mutant: same points, no event
    let bad = branch(pts, Vec::new());
    let f = findings(&bad);
    assert_eq!((f.unreported_turns, f.unreported_index_changes), (1, 1));
    let s = sentence(&bad);
    assert!(s.contains("k turns back at 1 point(s)"), "{s}");
    assert!(s.contains("1 index change(s) not reported"), "{s}");
}

/// An index change with k monotone is a bifurcation: no turn; reported
/// with its event, flagged without. And a collapse: the shape starts
/// self-intersecting between the 2nd and 3rd points.
#[test]
fn an_index_change_and_a_collapse_are_located() {
    let pts = vec![
        point(0.1, 0, 0),
        point(0.2, 0, 3),
        point(0.4, 1, 5),
        point(0.8, 1, 5),
    ];
    let b = branch(
        pts.clone(),
        vec![event(EventKind::Bifurcation, 0.3, 1, 0, 1)],
    );
    let f = findings(&b);
    assert!(f.turns.is_empty());
    assert_eq!(f.index_changes, vec![(1, 0.2, 0.4, 0, 1)]);
    assert_eq!(f.unreported_index_changes, 0);
    assert_eq!(f.collapse_changes, vec![(0.1, 0.2, true)]);
    let s = sentence(&b);
    assert!(s.contains("bifurcation at k = 3.0000e-1"), "{s}");
    assert!(
        s.contains("becomes self-intersecting between k = 1.0000e-1 and 2.0000e-1"),
        "{s}"
    );
    // the lowest eigenvalue is the index-1 points' −1e-3
    assert_eq!(f.lowest_eigenvalue, Some((-1e-3, 0.4)));
    let s = sentence(&branch(pts, Vec::new()));
    assert!(s.contains("1 index change(s) not reported"), "{s}");
    // one unchanging branch: nothing to report
    let calm = branch(vec![point(0.1, 0, 0), point(0.2, 0, 0)], Vec::new());
    let s = sentence(&calm);
    assert!(s.contains("Morse index 0 at every point"), "{s}");
    assert!(s.contains("no fold or bifurcation"), "{s}");
    assert!(s.contains("non-collapsed throughout"), "{s}");
}

/// The Newton equilibrium of the band a = π, m = 4 at `k`.
fn equilibrium(k: f64) -> (latcon::mesh::LatticeMesh, Vec<f64>) {
    use latcon::embed::{embed, flatten, SadowskyBand, DEFAULT_RHO};
    use latcon::minimise::{minimise, Method, MinimiseOptions, StopCriteria};
    let size = latcon::mesh::StripSize::from_aspect_ratio(std::f64::consts::PI, 4, 1.0).unwrap();
    let mesh = latcon::mesh::mobius(4, size.per_row, size.spacing).unwrap();
    let x0 = flatten(&embed(
        &mesh,
        &SadowskyBand::for_mesh(&mesh, DEFAULT_RHO).unwrap(),
    ));
    let energy = latcon_lattice::LatticeModel::from_stretchability(k)
        .energy(&mesh, latcon_lattice::LatticeTerms::All);
    let options = MinimiseOptions {
        method: Method::Newton,
        stop: StopCriteria {
            gradient_tolerance: 1e-10,
            energy_tolerance: 0.0,
            max_iterations: 500,
        },
        ..Default::default()
    };
    let r = minimise(&energy, x0, &options, &mut |_| {});
    assert!(r.stop.converged(), "{:?}", r.stop);
    (mesh, r.x)
}

/// A state at the wrong k is not an equilibrium of the band. Expected, in
/// closed form: at an equilibrium of `E_s + k E_b'` (`E_b = k E_b'`),
/// `∇E_s = −k∇E_b'`, so the energy at `k'` has gradient `(k' − k)∇E_b'
/// = (k'/k − 1)∇E_b(k)`: at `k' = 2k` exactly `‖P∇E_b‖` of the bending
/// energy at `k`, computed here from the bending terms alone.
#[test]
fn a_state_at_the_wrong_k_is_not_accepted() {
    let k = 0.1;
    let (mesh, x) = equilibrium(k);
    let (_, at_k) = follow::fresh(&mesh, &x, k);
    assert!(at_k <= 1e-9, "{at_k:e}");
    let (_, at_2k) = follow::fresh(&mesh, &x, 2.0 * k);
    let bending = latcon_lattice::LatticeModel::from_stretchability(k)
        .energy(&mesh, latcon_lattice::LatticeTerms::BendingOnly);
    let mut g = vec![0.0; x.len()];
    latcon::minimise::Objective::value_gradient(&bending, &x, &mut g);
    for z in latcon::minimise::Objective::zero_modes(&bending, &x) {
        let c: f64 = z.iter().zip(&g).map(|(a, b)| a * b).sum();
        g.iter_mut().zip(&z).for_each(|(gi, zi)| *gi -= c * zi);
    }
    let want = g.iter().map(|v| v * v).sum::<f64>().sqrt();
    assert!((at_2k / want - 1.0).abs() < 1e-6, "{at_2k:e} vs {want:e}");
    assert!(want > 1e3 * BRANCH_EQUILIBRIUM, "{want:e}");
    // as a band state: accepted at its own k, not at the wrong one (the
    // mutant that labels a state with the next study k)
    let q = latcon::minimise::BranchPoint {
        parameter: k.ln(),
        energy: 0.0,
        gradient_norm: at_k,
        tangent_parameter: 1.0,
        step: StepKind::Start,
        corrector_iterations: 0,
        morse_index: Some(0),
        eigenvalues: Vec::new(),
        x,
    };
    let right = follow::band_state(&mesh, (4, 1), &q, k, "test");
    assert!(right.accepted(), "{right:?}");
    let mut wrong = follow::band_state(&mesh, (4, 1), &q, 2.0 * k, "test");
    assert!(!wrong.accepted(), "{wrong:?}");
    // a state put at the band's k by label only (its point elsewhere)
    wrong.gradient_norm = at_k;
    assert!(!wrong.accepted(), "{wrong:?}");
}

fn row(psi: f64, self_intersections: usize) -> CaseRow {
    CaseRow {
        sweep: "main".into(),
        method: Some(latcon::minimise::Method::Newton),
        m: 8,
        a_pi: 1,
        k: 1.0,
        converged: true,
        stable: Some(true),
        lattice: Some(Energies {
            psi,
            psi_s: 0.1 * psi,
            psi_b: 0.9 * psi,
        }),
        self_intersections,
        ..Default::default()
    }
}

fn state(psi: f64, index: usize, gradient_norm: f64, self_intersections: usize) -> BandState {
    BandState {
        m: 8,
        a_pi: 1,
        k: 1.0,
        point_k: 1.0,
        psi,
        gradient_norm,
        morse_index: Some(index),
        self_intersections,
        source: "continuation up from newton at k = 1e-2".into(),
    }
}

/// C14 with a continuation state: the study's one non-collapsed stable
/// state Ψ = 1.0 alone is inconclusive; a stable collapsed continuation
/// state Ψ = 0.9 on the same band makes it metastable (holds); the same
/// state as a saddle, not an equilibrium at the band's k, or on another
/// band does not.
#[test]
fn a_lower_stable_continuation_state_makes_the_band_metastable() {
    let rows = [row(1.0, 0)];
    let refs: Vec<&CaseRow> = rows.iter().collect();
    let alone = metastable(&refs, &[]);
    assert_eq!(alone.verdict, Verdict::Inconclusive, "{}", alone.reason);
    let c = metastable(&refs, &[state(0.9, 0, 1e-10, 4)]);
    assert_eq!(c.verdict, Verdict::Holds, "{}", c.reason);
    assert!(
        c.reason
            .contains("metastable: Ψ = 1.000000e0 above a stable Ψ = 9.000000e-1"),
        "{}",
        c.reason
    );
    assert!(
        c.numbers.rows[0][4]
            .display()
            .contains("collapsed Ψ = 9.000000e-1 (index 0, continuation up"),
        "{:?}",
        c.numbers.rows[0]
    );
    let saddle = metastable(&refs, &[state(0.9, 1, 1e-10, 4)]);
    assert_eq!(saddle.verdict, Verdict::Inconclusive, "{}", saddle.reason);
    let off = metastable(&refs, &[state(0.9, 0, 1e-6, 4)]);
    assert_eq!(off.verdict, Verdict::Inconclusive, "{}", off.reason);
    let mut elsewhere = state(0.9, 0, 1e-10, 4);
    elsewhere.a_pi = 2;
    let other = metastable(&refs, &[elsewhere]);
    assert_eq!(other.verdict, Verdict::Inconclusive, "{}", other.reason);
    // a higher stable continuation state: the non-collapsed is the lower
    // minimum (fails)
    let higher = metastable(&refs, &[state(1.1, 0, 1e-10, 4)]);
    assert_eq!(higher.verdict, Verdict::Fails, "{}", higher.reason);
}

/// The plan: up from the largest study k below K_LARGE with a state,
/// through the study's k ≥ K_LARGE and 1; down from the lowest stable
/// state at the top k only where the up branch did not reach it.
#[test]
fn the_plan_starts_below_k_large_and_goes_down_only_from_another_state() {
    let mut rows: Vec<CaseRow> = [1e-3, 1e-2, 0.1, 10f64.powf(-1.0 / 3.0), 1.0]
        .iter()
        .map(|&k| CaseRow {
            k,
            state: Some("s.f64".into()),
            ..row(k, 0)
        })
        .collect();
    rows[4].lattice.as_mut().unwrap().psi = 2.0;
    let refs: Vec<&CaseRow> = rows.iter().collect();
    let up = plan_up(&refs, 8, 1).unwrap();
    assert_eq!(up.start.k, 1e-2);
    assert_eq!(up.targets, vec![0.1, 10f64.powf(-1.0 / 3.0), 1.0]);
    // the up branch reached k = 1 at Ψ = 2.0: the same state, no down
    let reached = BandState {
        psi: 2.0,
        ..state(2.0, 0, 1e-10, 0)
    };
    assert!(plan_down(&refs, &up, std::slice::from_ref(&reached)).is_none());
    // it reached another state (or none): down from the stored one
    let other = BandState {
        psi: 3.0,
        ..reached
    };
    let down = plan_down(&refs, &up, &[other]).unwrap();
    assert_eq!(down.start.k, 1.0);
    assert_eq!(down.targets, vec![10f64.powf(-1.0 / 3.0), 0.1, 1e-2]);
    assert!(plan_down(&refs, &up, &[]).is_some());
}

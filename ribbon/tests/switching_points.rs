//! Where the switching points are put: the linear interpolation of
//! `switching_points` between nodes against hand-computed zeros.
//!
//! Lives here: the exact-zero convention (a zero touched from one side is
//! no switching point, a sign change through zeros is one, at the run's
//! last zero; across a Möbius seam with the flip), and one test on an open chain of three nodes whose `κ` and
//! `|τ| − |κ|` each change sign once, at arclengths the straight line
//! through the two nodes' values puts at 1/4 and 1/2 (issue 25 item 4:
//! the cargo-mutants survivor `ribbon/src/measure.rs:95:76: replace / with *
//! in switching_points` moved them, and no ribbon test read the position).

use latcon_ribbon::{switching_points, Closure, NodeStrains};

fn node(arclength: f64, curvature: f64, torsion: f64) -> NodeStrains {
    NodeStrains {
        arclength,
        curvature,
        torsion,
        geodesic_curvature: 0.0,
        ruling_parameter: 0.0,
    }
}

#[test]
fn switching_points_are_the_zeros_of_the_linear_interpolants() {
    // κ: 1 at s = 0, −3 at s = 1: κ(s) = 1 − 4s, zero at s = 1/4.
    // |τ| − |κ|: 0 − 1 = −1 at s = 0, 4 − 3 = 1 at s = 1: zero at s = 1/2.
    // Node 2 repeats node 1's values: no further change of sign.
    let strains = [
        node(0.0, 1.0, 0.0),
        node(1.0, -3.0, 4.0),
        node(2.0, -3.0, 4.0),
    ];
    let sw = switching_points(&strains, Closure::Open, 2.0);
    assert_eq!(sw.inflections.len(), 1, "{sw:?}");
    assert_eq!(sw.twist_dominance.len(), 1, "{sw:?}");
    assert!((sw.inflections[0] - 0.25).abs() < 1e-12, "{sw:?}");
    assert!((sw.twist_dominance[0] - 0.5).abs() < 1e-12, "{sw:?}");
}

/// `κ` along the nodes (unit spacing), `τ` chosen so that `|τ| − |κ|`
/// never changes sign (`|τ| = |κ| + 1`).
fn kappa(values: &[f64]) -> Vec<NodeStrains> {
    values
        .iter()
        .enumerate()
        .map(|(i, &k)| node(i as f64, k, k.abs() + 1.0))
        .collect()
}

/// Exact zeros, by hand. Fails for the old rule (0 read as positive: a
/// touch from below, `(−, 0, −)`, counted two inflections) and for 0 read
/// as negative (`(+, 0, +)` then counts two: the cargo-mutants survivor
/// `measure.rs:94:47`, `<` → `<=`), and for a seam without the flip.
#[test]
fn an_exact_zero_switches_only_where_the_sign_changes_through_it() {
    let at = |values: &[f64], closure: Closure| {
        let n = values.len() as f64;
        let sw = switching_points(&kappa(values), closure, n);
        assert!(sw.twist_dominance.is_empty(), "{sw:?}");
        sw.inflections
    };
    // touches: no switching point
    assert_eq!(at(&[-1.0, 0.0, -1.0], Closure::Open), Vec::<f64>::new());
    assert_eq!(at(&[1.0, 0.0, 1.0], Closure::Open), Vec::<f64>::new());
    assert_eq!(
        at(&[-1.0, 0.0, 0.0, -2.0], Closure::Open),
        Vec::<f64>::new()
    );
    // through a zero: one, at the (last) zero
    assert_eq!(at(&[-1.0, 0.0, 1.0], Closure::Open), vec![1.0]);
    assert_eq!(at(&[1.0, 0.0, -1.0], Closure::Open), vec![1.0]);
    assert_eq!(at(&[1.0, 0.0, 0.0, -1.0], Closure::Open), vec![2.0]);
    // leading zeros of an open curve switch nothing
    assert_eq!(at(&[0.0, 0.0, 1.0, 2.0], Closure::Open), Vec::<f64>::new());
    // a Möbius loop 0, 1, 2, 1: across the seam κ continues as −0, −1, …,
    // so the sign changes once per lap, through the zero at node 0
    assert_eq!(at(&[0.0, 1.0, 2.0, 1.0], Closure::Mobius), vec![0.0]);
    // the same values on an orientable loop never change sign
    assert_eq!(
        at(&[0.0, 1.0, 2.0, 1.0], Closure::Orientable),
        Vec::<f64>::new()
    );
}

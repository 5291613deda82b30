//! Where the switching points are put: the linear interpolation of
//! `switching_points` between nodes against hand-computed zeros.
//!
//! Lives here: one test on an open chain of three nodes whose `κ` and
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

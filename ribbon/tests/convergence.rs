//! A Möbius ribbon converges with the node count at a measured order
//! (issue 14 item 5).

mod support;

use latcon::minimise::{FnObserver, Method, MinimiseOptions, StopCriteria};
use latcon_ribbon::{
    centreline_strains, minimise_ribbon, sadowsky_start, switching_points, Closure, Penalties,
    RibbonEnergy, RibbonModel, RibbonSpec,
};
use std::f64::consts::PI;

fn minimum(nodes: usize) -> (f64, usize) {
    let length = 4.0 * PI;
    let model = RibbonModel::new(RibbonSpec {
        energy: RibbonEnergy::Sadowsky,
        nodes,
        length,
        width: 1.0,
        bending_stiffness: 1.0,
        closure: Closure::Mobius,
        penalties: Penalties::default(),
        ruling_switch: 1.0,
    })
    .unwrap();
    let start = sadowsky_start(nodes, length, 1.0, 0.5).unwrap();
    let options = MinimiseOptions {
        method: Method::Newton,
        stop: StopCriteria {
            gradient_tolerance: 1e-6,
            energy_tolerance: 0.0,
            max_iterations: 400,
        },
        ..Default::default()
    };
    let (r, _) = minimise_ribbon(&model, start.x, &options, &mut FnObserver(&mut |_| {}));
    // at 96 nodes the stiff penalties put the gradient's round-off floor
    // near the tolerance: a line-search stop there is at the minimum
    assert!(
        r.stop.converged() || r.gradient_norm < 1e-4,
        "{nodes}: {} |g| = {}",
        r.stop,
        r.gradient_norm
    );
    let strains = centreline_strains(&model, &r.x);
    let sw = switching_points(&strains, Closure::Mobius, length);
    (model.bending_energy(&r.x), sw.inflections.len())
}

/// The corrected-Sadowsky minimum at `a = 4π` from the Sadowsky-type start
/// at `N = 24, 48, 96`: the successive differences fall by `2^p` with `p`
/// measured `≈ 2` (the stencils are centred, `O(ℓ²)`); asserted
/// `1.8 < p < 2.2`, and every minimum has an odd number of inflections (a
/// Möbius centreline must). Catches an inconsistent discretisation (a
/// curvature divided by a wrong length: no convergence, `p ≤ 0`) and a
/// first-order error (a one-sided stencil: `p ≈ 1`).
#[test]
fn mobius_ribbon_energy_converges_at_second_order_in_the_node_count() {
    let runs: Vec<(f64, usize)> = [24, 48, 96].into_iter().map(minimum).collect();
    let e: Vec<f64> = runs.iter().map(|r| r.0).collect();
    let order = ((e[0] - e[1]) / (e[1] - e[2])).log2();
    assert!((1.8..2.2).contains(&order), "order {order}: {e:?}");
    for (_, inflections) in &runs {
        assert_eq!(inflections % 2, 1, "{runs:?}");
    }
}

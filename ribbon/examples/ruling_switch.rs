//! The Wunderlich ribbon's `η` regulariser driven to zero (issue 25 item 6):
//! the Möbius ribbon of the built-in scene `mobius-ribbon` (`a = 4π`,
//! `w = 1`, 48 nodes unless given) minimised with the switch `c` of
//! `latcon_ribbon::density::regularised_ruling_parameter` raised step by
//! step, each minimum warm-starting the next, and the energy of the `c = 1`
//! minimum re-evaluated at every `c` (the regulariser's direct effect on
//! that state).
//!
//! `cargo run --release -p latcon-ribbon --example ruling_switch [nodes]`
//!
//! Prints per `c`: `Ψ_b/k` (`D = μ = 3√3kθ/4`, the scene's normalisation),
//! the stop, the nodes beyond `|τ| = c|κ|`, the largest `|η − τ/κ|`, the
//! switches `|τ| = |κ|` and inflections of the minimum, and `Ψ_b/k` of the
//! `c = 1` minimum evaluated with this `c`.

use latcon::minimise::{minimise_observed, FnObserver, Method, MinimiseOptions, StopCriteria};
use latcon_ribbon::{
    centreline_strains, minimise_ribbon, sadowsky_start, switching_points, Closure, Penalties,
    RibbonEnergy, RibbonModel, RibbonSpec,
};
use std::f64::consts::PI;

fn model(nodes: usize, switch: f64) -> RibbonModel {
    RibbonModel::new(RibbonSpec {
        energy: RibbonEnergy::Wunderlich,
        nodes,
        length: 4.0 * PI,
        width: 1.0,
        bending_stiffness: 1.0,
        closure: Closure::Mobius,
        penalties: Penalties::default(),
        ruling_switch: switch,
    })
    .unwrap()
}

fn main() {
    let nodes: usize = std::env::args()
        .nth(1)
        .map_or(48, |s| s.parse().expect("nodes"));
    // Ψ_b/k = E_b/(k L w) with D = μ = (3√3/4) k (w = k_l = 1)
    let psi = |e: f64| e * 0.75 * 3f64.sqrt() / (4.0 * PI);
    let options = MinimiseOptions {
        method: Method::Newton,
        stop: StopCriteria {
            gradient_tolerance: 1e-6,
            energy_tolerance: 0.0,
            max_iterations: 2000,
        },
        ..Default::default()
    };
    let start = sadowsky_start(nodes, 4.0 * PI, 1.0, latcon::embed::sadowsky::DEFAULT_RHO).unwrap();
    let first = model(nodes, 1.0);
    let (r, _) = minimise_ribbon(&first, start.x, &options, &mut FnObserver(&mut |_| {}));
    let x1 = r.x.clone();
    let mut x = r.x;
    let mut newton = options;
    newton.newton.homotopy = false;
    newton.newton.corrector = false;
    println!(
        "| c | Ψ_b/k (minimum) | stop | |∇E/D| | beyond |τ| = c|κ| | max |η − τ/κ| (τ/κ, η) | switches |τ| = |κ| | inflections | Ψ_b/k of the c = 1 minimum at c |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for c in [1.0, 1.25, 1.5, 2.0, 3.0, 4.0, 8.0, 16.0, 64.0, 1e3, 1e4] {
        let m = model(nodes, c);
        if c > 1.0 {
            x = minimise_observed(m.energy(), x, &newton, &mut FnObserver(&mut |_| {})).x;
        }
        let mut g = vec![0.0; x.len()];
        m.energy().value_gradient(&x, &mut g);
        let gnorm = g.iter().map(|v| v * v).sum::<f64>().sqrt();
        let strains = centreline_strains(&m, &x);
        let sw = switching_points(&strains, Closure::Mobius, 4.0 * PI);
        let beyond = strains
            .iter()
            .filter(|s| s.torsion.abs() > c * s.curvature.abs())
            .count();
        let worst = strains
            .iter()
            .map(|s| (s.torsion / s.curvature, s.ruling_parameter))
            .filter(|w| w.0.is_finite())
            .max_by(|a, b| (a.0 - a.1).abs().total_cmp(&(b.0 - b.1).abs()))
            .unwrap();
        println!(
            "| {c} | {:.7} | {} | {gnorm:.1e} | {beyond} of {nodes} | {:.3e} ({:.3}, {:.3}) | {} | {} | {:.7} |",
            psi(m.bending_energy(&x)),
            if gnorm <= 1e-6 { "converged" } else { "not converged" },
            (worst.0 - worst.1).abs(),
            worst.0,
            worst.1,
            sw.twist_dominance.len(),
            sw.inflections.len(),
            psi(m.bending_energy(&x1)),
        );
    }
}

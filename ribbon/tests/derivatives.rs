//! The ribbon's gradient and Hessian against central differences of its
//! value and gradient, and its invariances (issue 14 item 5).

mod support;

use latcon::energy::testing::check_energy;
use latcon_ribbon::{sadowsky_start, Closure, Penalties, RibbonEnergy, RibbonModel, RibbonSpec};
use std::f64::consts::PI;
use support::{rel, D, WIDTH};

const NODES: usize = 16;

fn model(energy: RibbonEnergy, penalties: Penalties, length: f64) -> RibbonModel {
    RibbonModel::new(RibbonSpec {
        energy,
        nodes: NODES,
        length,
        width: WIDTH,
        bending_stiffness: D,
        closure: Closure::Mobius,
        penalties,
        ruling_switch: 1.0,
    })
    .unwrap()
}

/// A deterministic perturbation of amplitude `amp` (no generator needed).
fn perturbed(x: &[f64], amp: f64) -> Vec<f64> {
    x.iter()
        .enumerate()
        .map(|(i, v)| v + amp * ((i as f64 * 1.618_033_988_7).fract() - 0.5))
        .collect()
}

/// Gradient and Hessian of both energies match central differences on a
/// perturbed 16-node Möbius start (seam stencils included), with the
/// penalties tiny (so the bending part dominates the norms: an error there
/// is not hidden by the stiff terms) and at unit weight (the penalties'
/// own derivatives). Catches a dropped seam sign in the chain rule (the
/// stencils across `s = 0` would disagree with the differences) and any
/// hand-made derivative error.
#[test]
fn gradient_and_hessian_match_finite_differences() {
    let length = 4.0 * PI;
    let start = sadowsky_start(NODES, length, WIDTH, 0.5).unwrap();
    let x = perturbed(&start.x, 0.05);
    for energy in RibbonEnergy::ALL {
        for penalties in [
            Penalties {
                geodesic: 1e-6,
                length: 1e-6,
                gauge: 1e-6,
            },
            Penalties {
                geodesic: 1.0,
                length: 1.0,
                gauge: 1.0,
            },
        ] {
            let m = model(energy, penalties, length);
            let r = check_energy(m.energy(), &x, 1.0, 1e-8);
            assert!(
                r.gradient_error < 1e-7
                    && r.hessian_error < 1e-6
                    && r.hessian_asymmetry < 1e-12 * r.hessian_norm,
                "{energy:?} {penalties:?}: {r:?}"
            );
        }
    }
}

fn rotate(x: &[f64], nodes: usize, shift: [f64; 3]) -> Vec<f64> {
    // rotation by 0.7 rad about (1, 2, 2)/3 (Rodrigues), then a shift of the nodes
    let k = [1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0];
    let (s, c) = 0.7f64.sin_cos();
    let mut out = Vec::with_capacity(x.len());
    for (p, v) in x.chunks(3).enumerate() {
        let kv = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
        let kx = [
            k[1] * v[2] - k[2] * v[1],
            k[2] * v[0] - k[0] * v[2],
            k[0] * v[1] - k[1] * v[0],
        ];
        for d in 0..3 {
            let r = v[d] * c + kx[d] * s + k[d] * kv * (1.0 - c);
            out.push(if p < nodes { r + shift[d] } else { r });
        }
    }
    out
}

/// The energy of a rotated and translated state equals the original's
/// (directors rotate, nodes rotate and translate). Catches a director
/// treated as a point (translated) and any absolute-direction dependence.
#[test]
fn energy_is_invariant_under_rigid_motions() {
    let length = 4.0 * PI;
    let x = perturbed(&sadowsky_start(NODES, length, WIDTH, 0.5).unwrap().x, 0.05);
    for energy in RibbonEnergy::ALL {
        let m = model(energy, Penalties::default(), length);
        let y = rotate(&x, NODES, [3.0, -1.0, 0.5]);
        let (a, b) = (m.energy().value(&x), m.energy().value(&y));
        assert!(rel(b, a) < 1e-12, "{energy:?}: {a} vs {b}");
        assert!(rel(m.bending_energy(&y), m.bending_energy(&x)) < 1e-12);
    }
}

/// Relabel the loop to start at node `k`: `x'_i = x_{i+k}`,
/// `d'_j = d_{j+k}`, negated where `j + k` wraps past the seam (the Möbius
/// director returns flipped). The energy is unchanged for every `k`.
/// Catches a seam sign applied to the wrong stencil slot, or twice, and a
/// closure that ignores the flip.
#[test]
fn energy_is_invariant_under_cyclic_relabelling_of_the_nodes() {
    let length = 4.0 * PI;
    let x = perturbed(&sadowsky_start(NODES, length, WIDTH, 0.5).unwrap().x, 0.05);
    let n = NODES;
    for energy in RibbonEnergy::ALL {
        let m = model(energy, Penalties::default(), length);
        let e0 = m.energy().value(&x);
        let b0 = m.bending_energy(&x);
        for k in [1, 5, 11] {
            let mut y = Vec::with_capacity(x.len());
            for i in 0..n {
                y.extend_from_slice(&x[3 * ((i + k) % n)..3 * ((i + k) % n) + 3]);
            }
            for j in 0..n {
                let sign = if j + k >= n { -1.0 } else { 1.0 };
                let p = n + (j + k) % n;
                y.extend(x[3 * p..3 * p + 3].iter().map(|v| sign * v));
            }
            assert!(rel(m.energy().value(&y), e0) < 1e-12, "{energy:?} k = {k}");
            assert!(rel(m.bending_energy(&y), b0) < 1e-12, "{energy:?} k = {k}");
        }
        // without the flip the seam node sees d_{N−1} ≈ −d_0: a twist
        // ψ ≈ π over one node, τ ≈ π/ℓ, |τ| > |κ|, so the seam alone adds
        // about (D w/2) ℓ 4τ² = (D w/2) 4π²/ℓ; at least half of it must show
        let orientable = RibbonModel::new(RibbonSpec {
            closure: Closure::Orientable,
            ..*m.spec()
        })
        .unwrap();
        let l = length / n as f64;
        let kink = 0.5 * D * WIDTH * 4.0 * PI * PI / l;
        assert!(
            orientable.bending_energy(&x) - b0 > 0.5 * kink,
            "{energy:?}"
        );
    }
}

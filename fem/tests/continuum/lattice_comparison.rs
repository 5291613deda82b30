//! Continuum vs lattice bending energy on a lattice wrapped on a cylinder.

use latcon::mesh::{annulus, rhombus, LatticeMesh};
use latcon_fem::{BendingDiscretisation, ContinuumModel, ContinuumSpec, ModuliSet};

use super::support::*;

/// `(kθ/2) (π − θ)²` of triplet `t` at positions `x`, with
/// `π − θ = atan2(|u × v|, −u·v)`.
fn triplet_energy(x: &[f64], t: [usize; 3], k_theta: f64) -> f64 {
    let p = |v: usize| [x[3 * v], x[3 * v + 1], x[3 * v + 2]];
    let (a, b, c) = (p(t[0]), p(t[1]), p(t[2]));
    let u = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let v = [c[0] - b[0], c[1] - b[1], c[2] - b[2]];
    let cr = [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ];
    let s = (cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]).sqrt();
    let c = -(u[0] * v[0] + u[1] * v[1] + u[2] * v[2]);
    let d = s.atan2(c);
    0.5 * k_theta * d * d
}

/// Bending energies summed over the interior vertices of `lm` at `x`:
/// `(lattice, continuum-vertex)`, the continuum with moduli `set`.
/// Interior vertices have all three lattice lines and a closed one-ring.
pub fn interior_bending(lm: &LatticeMesh, x: &[f64], set: ModuliSet, k_theta: f64) -> (f64, f64) {
    let interior: Vec<bool> = (0..lm.n_vertices())
        .map(|v| !lm.mesh.is_boundary_vertex(v))
        .collect();
    let lattice: f64 = lm
        .triplets
        .iter()
        .filter(|t| interior[t[1]])
        .map(|&t| triplet_energy(x, t, k_theta))
        .sum();
    let spec = ContinuumSpec::new(set, 1.0, k_theta).with_stretching(None);
    let model = ContinuumModel::build(lm, &spec).unwrap();
    let fields = model.vertex_energies(x);
    let continuum: f64 = fields
        .iter()
        .filter(|(n, _)| n.starts_with("bending"))
        .map(|(_, f)| (0..f.len()).filter(|&v| interior[v]).map(|v| f[v]).sum::<f64>())
        .sum();
    (lattice, continuum)
}

#[test]
fn explore_lattice_vs_continuum() {
    let k = 1e-2;
    for n in [12usize, 24, 48, 96] {
        let lm = annulus(4, n, 1.0).unwrap();
        let r = n as f64 / (2.0 * std::f64::consts::PI);
        let x = embed(&lm, |x, y| [r * (x / r).cos(), r * (x / r).sin(), y]);
        let (l, c) = interior_bending(&lm, &x, ModuliSet::LatticeExact, k);
        let (_, cs) = interior_bending(&lm, &x, ModuliSet::Si, k);
        println!("annulus n={n} h={:.4e} ratio_exact-1={:.4e} ratio_si={:.8}", 1.0 / r, c / l - 1.0, cs / l);
    }
    for n in [8usize, 16, 32, 64] {
        let r0 = 1.0 / n as f64;
        let lm = rhombus(n, r0).unwrap();
        let r = 0.5;
        let x = embed(&lm, cylinder(r, 0.3));
        let (l, c) = interior_bending(&lm, &x, ModuliSet::LatticeExact, k);
        let (_, cs) = interior_bending(&lm, &x, ModuliSet::Si, k);
        println!("helix n={n} h={:.4e} ratio_exact-1={:.4e} ratio_si={:.8}", r0 / r, c / l - 1.0, cs / l);
    }
    let _ = BendingDiscretisation::Vertex;
}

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

/// Bending energy densities (per reference area) over the interior of
/// `lm` at `x`: `(lattice, continuum)`.
///
/// What is measured: the lattice energy of the triplets centred at interior
/// vertices (each has all three lattice lines) per `√3r0²/2` reference area
/// per vertex, and the continuum energy of the same interior vertices
/// (vertex discretisation: one-ring stencils, all closed) or of the faces
/// whose three vertices are interior (shape operator: all hinges present)
/// per their reference area. Boundary stencils, which differ between the
/// models by construction, are left out.
pub fn interior_densities(
    lm: &LatticeMesh,
    x: &[f64],
    set: ModuliSet,
    bending: BendingDiscretisation,
    k_theta: f64,
) -> (f64, f64) {
    let interior: Vec<bool> = (0..lm.n_vertices())
        .map(|v| !lm.mesh.is_boundary_vertex(v))
        .collect();
    let n_interior = interior.iter().filter(|&&i| i).count() as f64;
    let vertex_area = 3f64.sqrt() / 2.0 * lm.spacing * lm.spacing;
    let lattice: f64 = lm
        .triplets
        .iter()
        .filter(|t| interior[t[1]])
        .map(|&t| triplet_energy(x, t, k_theta))
        .sum::<f64>()
        / (n_interior * vertex_area);
    let spec = ContinuumSpec::new(set, 1.0, k_theta)
        .with_bending(Some(bending))
        .with_stretching(None);
    let model = ContinuumModel::build(lm, &spec).unwrap();
    let mut energy = 0.0;
    let mut area = 0.0;
    for (t, wt) in model.energy().terms().iter().enumerate() {
        for (s, v) in model.energy().stencil_values(t, x).into_iter().enumerate() {
            let st = wt.term.stencil(s);
            let keep = match bending {
                BendingDiscretisation::Vertex => interior[st[0]],
                BendingDiscretisation::ShapeOperator => st[..3].iter().all(|&p| interior[p]),
            };
            if keep {
                energy += wt.weight * v;
                if t == 0 {
                    area += match bending {
                        BendingDiscretisation::Vertex => vertex_area,
                        BendingDiscretisation::ShapeOperator => {
                            latcon::mesh::lattice_mesh::triangle_area_2d(&lm.rest.face_reference[s])
                        }
                    };
                }
            }
        }
    }
    (lattice, energy / area)
}

/// Annulus of `n` points a row wrapped once around a cylinder of radius
/// `r = n r0 / 2π` (φ = 0: one lattice direction along the circumference).
fn wrapped_annulus(n: usize) -> (LatticeMesh, Vec<f64>, f64) {
    let lm = annulus(4, n, 1.0).unwrap();
    let r = n as f64 / (2.0 * std::f64::consts::PI);
    let x = embed(&lm, |x, y| [r * (x / r).cos(), r * (x / r).sin(), y]);
    (lm, x, r)
}

#[test]
fn cylinder_lattice_exact_matches_lattice_at_second_order_and_si_is_twice() {
    let k = 1e-2;
    let mut hs = Vec::new();
    let mut err = Vec::new();
    for n in [12usize, 24, 48, 96] {
        let (lm, x, r) = wrapped_annulus(n);
        let (lat, exact) = interior_densities(
            &lm,
            &x,
            ModuliSet::LatticeExact,
            BendingDiscretisation::Vertex,
            k,
        );
        let (_, si) = interior_densities(&lm, &x, ModuliSet::Si, BendingDiscretisation::Vertex, k);
        // the lattice density itself is (3√3/8) kθ / r² to O((r0/r)²)
        let closed = 3.0 * 3f64.sqrt() / 8.0 * k / (r * r);
        println!(
            "r0/r = {:.4}: lattice/closed = {:.6}, lattice-exact/lattice = {:.8}, si/lattice = {:.8}",
            1.0 / r,
            lat / closed,
            exact / lat,
            si / lat
        );
        assert!((lat / closed - 1.0).abs() < 0.1 / (r * r));
        assert!(
            (si / exact - 2.0).abs() < 1e-12,
            "si / lattice-exact = {}",
            si / exact
        );
        hs.push(1.0 / r);
        err.push((exact / lat - 1.0).abs());
    }
    // measured: ratio − 1 = 3.52e-3, 9.34e-4, 2.37e-4, 5.94e-5 (orders 1.91, 1.98, 1.99)
    let p = orders(&hs, &err);
    println!("lattice-exact/lattice − 1: {}, orders {p:.3?}", sci(&err));
    assert!((err[0] - 3.52e-3).abs() < 1e-5);
    for o in &p {
        assert!(*o > 1.85 && *o < 2.05, "order {o}");
    }
    // so si / lattice = 2 (1 + O((r0/r)²)): 2.00704, 2.00187, 2.00047, 2.00012
    assert!((2.0 * (1.0 + err[3]) - 2.0001188).abs() < 1e-6);
}

#[test]
fn helix_wraps_are_isotropic_and_converge_for_both_discretisations() {
    // rhombus patches rotated by φ before wrapping on r = 0.5: every lattice
    // line a helix. Lattice and continuum are isotropic: the ratio tends to
    // 1 at every φ, at second order.
    let k = 1e-3;
    let r = 0.5;
    for bending in BendingDiscretisation::ALL {
        for phi in [0.0, 0.3, std::f64::consts::FRAC_PI_6, 1.0] {
            let mut hs = Vec::new();
            let mut err = Vec::new();
            for n in [8usize, 16, 32, 64] {
                let r0 = 1.0 / n as f64;
                let lm = rhombus(n, r0).unwrap();
                let x = embed(&lm, cylinder(r, phi));
                let (lat, c) = interior_densities(&lm, &x, ModuliSet::LatticeExact, bending, k);
                hs.push(r0 / r);
                err.push((c / lat - 1.0).abs());
            }
            let p = orders(&hs, &err);
            println!(
                "{} φ = {phi:.3}: ratio − 1 = {}, orders {p:.3?}",
                bending.name(),
                sci(&err)
            );
            assert!(err[3] < 2e-4, "{} φ = {phi}: {}", bending.name(), err[3]);
            // measured: second order everywhere, except the vertex
            // discretisation at φ = π/6 (a lattice line along the axis),
            // where the (r0/r)² terms cancel and the order is 4
            let expect =
                if bending == BendingDiscretisation::Vertex && phi == std::f64::consts::FRAC_PI_6 {
                    4.0
                } else {
                    2.0
                };
            for o in &p {
                assert!(
                    (o - expect).abs() < 0.1,
                    "{} φ = {phi}: order {o}",
                    bending.name()
                );
            }
        }
    }
}

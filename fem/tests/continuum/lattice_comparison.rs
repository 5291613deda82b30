//! Continuum vs lattice bending energy on a lattice wrapped on a cylinder.

use latcon::mesh::{annulus, rhombus, LatticeMesh};
use latcon_fem::{BendingDiscretisation, ContinuumModel, ContinuumSpec, ModuliSet};

use super::cylinder_ring::{self, Along};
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
    // a stencil belongs to its first vertex, or to the face of its first
    // three (the discretisation's own statement, not a list of them here)
    let per_vertex = (bending.entry().build)(&lm.mesh, Default::default())
        .unwrap()
        .per_vertex;
    let mut energy = 0.0;
    let mut area = 0.0;
    for (t, wt) in model.energy().terms().iter().enumerate() {
        for (s, v) in model.energy().stencil_values(t, x).into_iter().enumerate() {
            let st = wt.term.stencil(s);
            let keep = if per_vertex {
                interior[st[0]]
            } else {
                st[..3].iter().all(|&p| interior[p])
            };
            if keep {
                energy += wt.weight * v;
                if t == 0 {
                    area += if per_vertex {
                        vertex_area
                    } else {
                        latcon::geometry::triangle_area_2d(&lm.rest.face_reference[s])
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
    // Expected values from the one-ring's closed forms (cylinder_ring.rs:
    // geometry only, no fem or lattice code) with the moduli written here
    // from their derivations, not read from ModuliSet: lattice-exact μ =
    // 3√3kθ/4 (docs/design.md §6.1: Σcos⁴ = 9/8 over the true area √3r0²/2) and the
    // SI's printed μ = 3√3kθ/2 (SI eq. moduli01). K = 0 on this ring, so μ̄
    // does not enter (the probes of the moduli check test it).
    let k = 1e-2;
    let vertex_area = 3f64.sqrt() / 2.0;
    let mu_exact = 0.75 * 3f64.sqrt() * k;
    let mu_si = 1.5 * 3f64.sqrt() * k;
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
        let ring = cylinder_ring::ring(1.0, r, Along::Circumference);
        println!(
            "r0/r = {:.4}: lattice-exact/lattice = {:.8}, si/lattice = {:.8}",
            1.0 / r,
            exact / lat,
            si / lat
        );
        // the lattice: Σ ½kθψ² of the three triplets per vertex area.
        // Fails for a wrong turning angle (e.g. the chord-free θ = s/r for
        // the oblique lines) or a wrong triplet set.
        let want = k * ring.triplet_sum / vertex_area;
        assert!((lat / want - 1.0).abs() < 1e-12, "lattice {lat} vs {want}");
        // the continuum with each moduli set: μ|L|²/(8A) per vertex area.
        // Fails for a wrong moduli set value (lattice-exact set to the SI's,
        // or the SI set not the printed one), a wrong cotangent weight or
        // an area of the wrong configuration (the rest area √3r0²/2 is
        // shown to differ), or a K term that does not vanish on this ring.
        for (what, got, mu) in [("lattice-exact", exact, mu_exact), ("si", si, mu_si)] {
            let want = ring.vertex_energy(mu) / vertex_area;
            assert!((got / want - 1.0).abs() < 1e-12, "{what}: {got} vs {want}");
            let rest = mu * ring.laplacian.powi(2) / (8.0 * vertex_area) / vertex_area;
            assert!(
                (rest / want - 1.0).abs() > 1e-6,
                "{what}: the rest area passes too"
            );
        }
        hs.push(1.0 / r);
        err.push((exact / lat - 1.0).abs());
    }
    // lattice-exact/lattice − 1 = δ²/72 + O(δ⁴) (cylinder_ring.rs; the
    // exact value at every n is checked above), so the order is 2 and at
    // the finest mesh the error is δ²/72 within its O(δ²) relative
    // remainder: this fails if the continuum's H or the lattice's turning
    // angles lost their second-order accuracy.
    let p = orders(&hs, &err);
    println!("lattice-exact/lattice − 1: {}, orders {p:.3?}", sci(&err));
    for o in &p {
        assert!(*o > 1.85 && *o < 2.05, "order {o}");
    }
    let d = hs[3];
    assert!((err[3] / (d * d / 72.0) - 1.0).abs() < d * d, "{}", err[3]);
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
                // at φ = 0 and π/6 a lattice line runs around / along the
                // cylinder and the one-ring has a closed form
                // (cylinder_ring.rs): both densities must equal it
                let along = if phi == 0.0 {
                    Some(Along::Circumference)
                } else if phi == std::f64::consts::FRAC_PI_6 {
                    Some(Along::Axis)
                } else {
                    None
                };
                if let (BendingDiscretisation::Vertex, Some(along)) = (bending, along) {
                    let ring = cylinder_ring::ring(r0, r, along);
                    let va = 3f64.sqrt() / 2.0 * r0 * r0;
                    let want_lat = k * ring.triplet_sum / va;
                    let want_c = ring.vertex_energy(0.75 * 3f64.sqrt() * k) / va;
                    assert!(
                        (lat / want_lat - 1.0).abs() < 1e-11,
                        "φ = {phi}: {lat} vs {want_lat}"
                    );
                    assert!(
                        (c / want_c - 1.0).abs() < 1e-11,
                        "φ = {phi}: {c} vs {want_c}"
                    );
                }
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
            // second order (both models are consistent at second order;
            // at φ = 0 the vertex discretisation's coefficient is 1/72),
            // except the vertex discretisation at φ = π/6, a lattice line
            // along the axis: there the closed forms (cylinder_ring.rs)
            // give both densities as (3√3/8)kθδ²(1 − δ²/32), the δ² terms
            // cancel and the order is 4 (derived; the closed-form
            // comparison above shows the code has that ring)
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

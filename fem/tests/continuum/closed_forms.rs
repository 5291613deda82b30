//! Closed-form checks: cylinder, sphere, saddle, Gauss–Bonnet, dilatation.
//! Orders of convergence are measured under refinement and asserted.

use std::f64::consts::PI;

use latcon::energy::Energy;
use latcon::mesh::{annulus, mobius, rhombus, triangle_patch, TriMesh};
use latcon_fem::bending::vertex::VertexGaussianCurvatureTerm;
use latcon_fem::fields::{face_shape_operators, vertex_curvatures};
use latcon_fem::geometry::{face_areas, vertex_angle_defects};
use latcon_fem::{ContinuumModel, ContinuumSpec, GaussianBoundary, ModuliSet, StretchingLaw};

use super::cylinder_ring::{self, Along};
use super::inscribed;
use super::support::*;

fn assert_orders(what: &str, h: &[f64], err: &[f64], lo: f64, hi: f64) {
    let p = orders(h, err);
    println!("{what}: errors {}, orders {p:.3?}", sci(err));
    for o in &p {
        assert!(*o > lo && *o < hi, "{what}: order {o} outside ({lo}, {hi})");
    }
}

#[test]
fn cylinder_mean_curvature_converges_at_second_order_and_k_vanishes() {
    // annulus of n points a row wrapped once around a cylinder of radius
    // r = n r0 / 2π (a lattice line along the circumference)
    let mut hs = Vec::new();
    let mut eh = Vec::new();
    for n in [12usize, 24, 48, 96, 192] {
        let lm = annulus(4, n, 1.0).unwrap();
        let r = n as f64 / (2.0 * PI);
        let x = embed(&lm, |x, y| [r * (x / r).cos(), r * (x / r).sin(), y]);
        let c = vertex_curvatures(&lm.mesh, &x, GaussianBoundary::Interior).unwrap();
        // every interior one-ring is the same six congruent isosceles
        // triangles: H = |L|/(4A) in closed form (cylinder_ring.rs), which
        // expands as H r = ½ + δ²/96 + O(δ⁴), δ = r0/r. Fails for a wrong
        // cotangent weight, an area of the wrong configuration (the rest
        // area is shown to differ below) or the boundary rule applied inside.
        let ring = cylinder_ring::ring(1.0, r, Along::Circumference);
        // a plausible wrong area: the rest (flat) vertex area √3r0²/2
        // instead of the current mixed area
        let rest = ring.laplacian / (4.0 * 3f64.sqrt() / 2.0);
        let mut e: f64 = 0.0;
        for v in (0..lm.n_vertices()).filter(|&v| !c.boundary[v]) {
            assert!(
                (c.mean[v] / ring.mean_curvature - 1.0).abs() < 1e-12,
                "n = {n}: H = {} vs closed form {}",
                c.mean[v],
                ring.mean_curvature
            );
            assert!(
                (rest / ring.mean_curvature - 1.0).abs() > 1e-6,
                "n = {n}: the rest area would pass too"
            );
            e = e.max((c.mean[v] * r - 0.5).abs());
            // the angle defect of the inscribed lattice vanishes to rounding
            assert!(
                c.gaussian[v].abs() * r * r < 1e-10,
                "K r² = {:e}",
                c.gaussian[v] * r * r
            );
        }
        hs.push(1.0 / r);
        eh.push(e);
    }
    // second order, as derived: |H r − ½| = δ²/96 + O(δ⁴) with δ = 1/r
    // (the coefficient itself is checked in cylinder_ring.rs); at the
    // finest mesh the δ² term is within its O(δ⁴) remainder of it
    let d = hs[4];
    assert!((eh[4] / (d * d / 96.0) - 1.0).abs() < d * d, "{}", eh[4]);
    assert_orders("cylinder H (vertex)", &hs, &eh, 1.95, 2.05);
}

#[test]
fn helix_wrap_converges_for_both_discretisations() {
    // a rhombus patch rotated by φ = 0.3 before wrapping: lattice lines
    // become helices; interior vertices / faces only
    let r = 0.5;
    let mut hs = Vec::new();
    let (mut vh, mut vk, mut sh, mut sk) = (vec![], vec![], vec![], vec![]);
    for n in [8usize, 16, 32, 64] {
        let r0 = 1.0 / n as f64;
        let lm = rhombus(n, r0).unwrap();
        let x = embed(&lm, cylinder(r, 0.3));
        let c = vertex_curvatures(&lm.mesh, &x, GaussianBoundary::Interior).unwrap();
        let so = face_shape_operators(&lm.mesh, &x);
        let interior = |v: usize| !c.boundary[v];
        let mut e = [0.0f64; 4];
        for v in (0..lm.n_vertices()).filter(|&v| interior(v)) {
            e[0] = e[0].max((c.mean[v] * r - 0.5).abs());
            e[1] = e[1].max(c.gaussian[v].abs() * r * r);
        }
        for (f, tri) in lm.mesh.faces().iter().enumerate() {
            if tri.iter().all(|&v| interior(v)) {
                e[2] = e[2].max((so.mean[f].abs() * r - 0.5).abs());
                e[3] = e[3].max(so.gaussian[f].abs() * r * r);
                // principal curvatures ±1/r and 0 (sign by the face's own
                // normal); the curved direction runs around the axis (y)
                let [k1, k2] = so.principal[f];
                let (big, small, dir) = if k1.abs() > k2.abs() {
                    (k1, k2, so.directions[f][0])
                } else {
                    (k2, k1, so.directions[f][1])
                };
                assert!((big.abs() * r - 1.0).abs() < 0.02, "κ r = {}", big * r);
                assert!(small.abs() * r < 0.02, "κ r = {}", small * r);
                assert!(dir[1].abs() < 0.05, "curved direction {dir:?}");
            }
        }
        hs.push(r0 / r);
        vh.push(e[0]);
        vk.push(e[1]);
        sh.push(e[2]);
        sk.push(e[3]);
    }
    assert_orders("helix H (vertex)", &hs, &vh, 1.95, 2.05);
    assert!(
        vk.iter().all(|&k| k < 1e-10),
        "vertex K on helix wrap: {}",
        sci(&vk)
    );
    assert_orders("helix H (shape operator)", &hs, &sh, 1.95, 2.05);
    assert_orders("helix K (shape operator)", &hs, &sk, 1.95, 2.05);
}

#[test]
fn sphere_curvatures_and_gauss_bonnet() {
    let mut hs = Vec::new();
    let (mut eh, mut eh2, mut sk, mut sh2, mut soh) = (vec![], vec![], vec![], vec![], vec![]);
    let (mut mismatch, mut remainder) = (vec![], vec![]);
    for level in 2..6 {
        let (mesh, x) = icosphere(level, 1.0);
        let c = vertex_curvatures(&mesh, &x, GaussianBoundary::Interior).unwrap();
        // closed surface: Σ A_i K_i = Σ defects = 2πχ = 4π exactly
        let int_k: f64 = c.gaussian.iter().zip(&c.area).map(|(k, a)| k * a).sum();
        assert!(
            (int_k - 4.0 * PI).abs() < 1e-11,
            "Σ A K − 4π = {:e}",
            int_k - 4.0 * PI
        );
        // mixed areas tile the surface
        let area: f64 = face_areas(&mesh, &x).iter().sum();
        assert!((c.area.iter().sum::<f64>() - area).abs() < 1e-12 * area);
        let int_h2: f64 = c.mean.iter().zip(&c.area).map(|(h, a)| h * h * a).sum();
        let so = face_shape_operators(&mesh, &x);
        let so_h2: f64 = so.mean.iter().zip(&so.area).map(|(h, a)| h * h * a).sum();
        let so_k: f64 = so.gaussian.iter().zip(&so.area).map(|(k, a)| k * a).sum();
        let f = mesh.faces()[0];
        hs.push(
            (0..3)
                .map(|k| (x[3 * f[0] + k] - x[3 * f[1] + k]).powi(2))
                .sum::<f64>()
                .sqrt(),
        );
        eh.push(c.mean.iter().map(|h| (h - 1.0).abs()).fold(0.0, f64::max));
        eh2.push((int_h2 - 4.0 * PI).abs());
        sk.push((so_k - 4.0 * PI).abs());
        sh2.push((so_h2 - 4.0 * PI).abs());
        soh.push(
            so.mean
                .iter()
                .map(|h| (h.abs() - 1.0).abs())
                .fold(0.0, f64::max),
        );
        // the hinge shape operator from the geometry alone (inscribed.rs):
        // hinge angles exactly from circumcentres, so the code's H must
        // match to round-off (fails for a wrong hinge angle, edge weight or
        // area in S), and R H − 1 = M + O(h²), M from the faces' angles
        let exact = inscribed::hinge_mean_curvature(mesh.faces(), &x);
        let (mut m_max, mut rem) = (0.0f64, 0.0f64);
        for (f, row) in exact.iter().enumerate() {
            let (h, m) = row.expect("closed mesh");
            assert!(
                (so.mean[f].abs() / h - 1.0).abs() < 1e-9,
                "face {f}: H = {} vs {h} from circumcentres",
                so.mean[f]
            );
            m_max = m_max.max(m.abs());
            rem = rem.max((h - 1.0 - m).abs());
        }
        mismatch.push(m_max);
        remainder.push(rem);
    }
    // measured (levels 2–5): max|H − 1| = 1.39e-4, 3.48e-5, 8.71e-6, 2.18e-6
    assert_orders("sphere H (vertex)", &hs, &eh, 1.95, 2.05);
    // ∫H² dA → 4π (error dominated by the inscribed area deficit)
    assert_orders("sphere ∫H² (vertex)", &hs, &eh2, 1.95, 2.05);
    assert_orders("sphere ∫K (shape operator)", &hs, &sk, 1.9, 2.1);
    // the shape operator's pointwise H on the icosphere: R H − 1 = M_T +
    // O(h²) (inscribed.rs, derived), M_T the angle mismatch across each
    // face's edges, scale-free. The remainder converges at second order;
    // M itself, read off the mesh's angles, does not shrink under this
    // subdivision (neighbouring triangles stay unlike), so max |H − 1|
    // converges at order 0 — it tracks max |M| to O(h²). (The hinge
    // formula is consistent only where M = 0, e.g. on the lattice:
    // Grinspun et al. 2006.) Fails if the code's H differs from the
    // hinge formula, or if the error were a discretisation error that
    // shrinks (order > 0).
    println!(
        "sphere max |H − 1| (shape operator): {}, max |M|: {}, remainder {}",
        sci(&soh),
        sci(&mismatch),
        sci(&remainder)
    );
    assert_orders(
        "sphere H − 1 − M (shape operator)",
        &hs,
        &remainder,
        1.8,
        2.2,
    );
    // no convergence: orders ≤ 0 up to noise (max |M| grows slightly
    // towards its limit ≈ 0.11: measured orders −0.19, −0.05, −0.01), the
    // last pair near 0
    for (what, e) in [
        ("max |M|", &mismatch),
        ("max |H − 1| (shape operator)", &soh),
    ] {
        let p = orders(&hs, e);
        assert!(p.iter().all(|&o| o < 0.1), "sphere {what}: orders {p:?}");
        assert!(p[p.len() - 1].abs() < 0.05, "sphere {what}: orders {p:?}");
    }
    // and max |H − 1| is max |M| up to the remainder (|max|a| − max|b|| ≤
    // max|a − b|)
    for ((e, m), r) in soh.iter().zip(&mismatch).zip(&remainder) {
        assert!(
            (e - m).abs() <= r + 1e-15,
            "max |H − 1| = {e}, max |M| = {m}, remainder {r}"
        );
    }
    // its ∫H² converges, but more slowly (measured orders ≈ 1.6, 1.4, 1.3:
    // the mismatches of neighbouring faces partly cancel in the integral;
    // this band is measured, not derived)
    assert_orders("sphere ∫H² (shape operator)", &hs, &sh2, 1.1, 1.8);
}

#[test]
fn saddle_curvatures_at_the_centre_converge_at_second_order() {
    // z = (x² − y²)/(2R): at the origin H = 0, K = −1/R²
    let rr = 1.0;
    let mut hs = Vec::new();
    let (mut eh, mut ek) = (vec![], vec![]);
    for n in [2usize, 4, 8, 16] {
        let h = 0.4 / n as f64;
        let lm = rhombus(2 * n, h).unwrap();
        let centre = n * (2 * n + 1) + n;
        let c0 = lm.reference[centre];
        let x = embed(&lm, |x, y| {
            let (x, y) = (x - c0[0], y - c0[1]);
            [x, y, (x * x - y * y) / (2.0 * rr)]
        });
        let c = vertex_curvatures(&lm.mesh, &x, GaussianBoundary::Interior).unwrap();
        hs.push(h);
        eh.push(c.mean[centre].abs());
        ek.push((c.gaussian[centre] + 1.0 / (rr * rr)).abs());
        let [k1, k2] = c.principal[centre];
        assert!(
            (k1 - 1.0).abs() < 0.02 && (k2 + 1.0).abs() < 0.02,
            "κ = {k1}, {k2}"
        );
    }
    assert_orders("saddle H", &hs, &eh, 1.95, 2.05);
    assert_orders("saddle K", &hs, &ek, 1.95, 2.05);
}

fn gauss_bonnet_total(mesh: &TriMesh, x: &[f64]) -> f64 {
    vertex_angle_defects(mesh, x).iter().sum()
}

#[test]
fn gauss_bonnet_on_mobius_band_annulus_disk_and_sphere() {
    let m = mobius(8, 40, 1.0).unwrap();
    let w = m.grid.unwrap().width;
    let xm = perturb(&mobius_embedding(&m, 1.5 * w), 0.05, 21);
    let a = annulus(6, 30, 1.0).unwrap();
    let xa = perturb(&embed(&a, cylinder(30.0 / (2.0 * PI), 0.0)), 0.05, 22);
    let d = triangle_patch(10, 1.0).unwrap();
    let xd = perturb(&d.flat_positions().concat(), 0.2, 23);
    let (s, xs) = icosphere(3, 2.0);
    let xs = perturb(&xs, 0.02, 24);
    for (what, mesh, x, chi) in [
        ("mobius", &m.mesh, &xm, 0),
        ("annulus", &a.mesh, &xa, 0),
        ("disk", &d.mesh, &xd, 1),
        ("sphere", &s, &xs, 2),
    ] {
        assert_eq!(mesh.euler_characteristic(), chi);
        let total = gauss_bonnet_total(mesh, x);
        println!(
            "{what}: Σ defects = {total:.3e} (2πχ = {:.6})",
            2.0 * PI * chi as f64
        );
        assert!(
            (total - 2.0 * PI * chi as f64).abs() < 1e-11,
            "{what}: {total}"
        );
        // the K term counts interior defects only: it equals 2πχ minus the
        // boundary turning, and with boundary defects it is exactly 2πχ
        let defects = vertex_angle_defects(mesh, x);
        let boundary: f64 = (0..mesh.n_vertices())
            .filter(|&v| mesh.is_boundary_vertex(v))
            .map(|v| defects[v])
            .sum();
        for (gb, expect) in [
            (GaussianBoundary::Interior, 2.0 * PI * chi as f64 - boundary),
            (GaussianBoundary::WithBoundaryDefect, 2.0 * PI * chi as f64),
        ] {
            let t = VertexGaussianCurvatureTerm::new(mesh, gb).unwrap();
            let e = Energy::new(mesh.n_vertices()).with_term(1.0, Box::new(t));
            let v = e.value(x);
            assert!((v - expect).abs() < 1e-11, "{what} {gb:?}: {v} vs {expect}");
        }
        if chi == 0 {
            // free-boundary bands: ∫K is minus the boundary turning
            println!(
                "{what}: Σ_interior defects = {:.4}, Σ_boundary = {boundary:.4}",
                -boundary
            );
            assert!(
                boundary.abs() > 1e-3,
                "{what}: the boundary term is not trivially zero"
            );
        }
    }
}

#[test]
fn pure_dilatation_gives_the_area_law() {
    // x = (1 + e) X on a triangle patch: J = (1 + e)², and with the area
    // law's own ε = (J − 1)/2 = e + e²/2 the energy is 2μ_s ε² A0 =
    // √3 k_l ε² A0 exactly (μ_s = √3 k_l / 2 in both lattice sets), A0
    // the reference area. St Venant–Kirchhoff (E = εI) gives the same;
    // neo-Hookean agrees to first order in e.
    let k_l = 2.5;
    let lm = triangle_patch(6, 0.7).unwrap();
    let a0 = lm.reference_area();
    for set in [ModuliSet::Si, ModuliSet::LatticeExact] {
        for e in [-0.1, -0.01, -0.001, 0.001, 0.01, 0.1] {
            let x: Vec<f64> = lm
                .flat_positions()
                .concat()
                .iter()
                .map(|c| c * (1.0 + e))
                .collect();
            let eps = ((1.0 + e) * (1.0 + e) - 1.0) / 2.0;
            let expect = 3f64.sqrt() * k_l * eps * eps * a0;
            let value = |law| {
                let spec = ContinuumSpec::new(set, k_l, 1.0)
                    .with_bending(None)
                    .with_stretching(Some(law));
                ContinuumModel::build(&lm, &spec)
                    .unwrap()
                    .energy_split(&x)
                    .stretching
            };
            let area = value(StretchingLaw::Area);
            let stvk = value(StretchingLaw::StVenantKirchhoff);
            let nh = value(StretchingLaw::NeoHookean);
            assert!(
                (area / expect - 1.0).abs() < 1e-12,
                "area law: {area} vs {expect}"
            );
            assert!(
                (stvk / expect - 1.0).abs() < 1e-12,
                "StVK: {stvk} vs {expect}"
            );
            // NH with λ = μ_sh: W = 4μ_sh e² − (8/3)μ_sh e³ + O(e⁴) against
            // 4μ_sh (e² + e³), so the ratio is 1 − (5/3)e + O(e²)
            // (measured: 1.189, 1.0169, 1.00167, 0.99834, 0.98353, 0.85142)
            let dev = nh / expect - 1.0 + 5.0 / 3.0 * e;
            assert!(
                dev.abs() < 3.0 * e * e,
                "NH at e = {e}: ratio {}",
                nh / expect
            );
        }
    }
    // the lattice itself (springs on the same patch, for reference): the
    // spring energy (k_l/2) Σ (e r0)² gives μ̃_s = (√3/2)(1 + 1/n), n = 6
    let n = 6.0;
    let springs = lm.mesh.n_edges() as f64;
    let e: f64 = 0.01;
    let lattice = 0.5 * k_l * springs * (e * lm.spacing).powi(2);
    let mu = lattice / (2.0 * e * e * a0 * k_l);
    assert!((mu - 3f64.sqrt() / 2.0 * (1.0 + 1.0 / n)).abs() < 1e-12);
}

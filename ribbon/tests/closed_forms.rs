//! The ribbon's energy on closed-form shapes equals the formula
//! (issue 14 item 5): a circle band, an untwisted stadium band and uniform
//! helices on both branches of the corrected Sadowsky density; and the
//! surfaces reconstructed on a helix (its cylinder) and on a circle band
//! (its prism side). Expected values are derived here, not taken from the
//! code.

mod support;

use latcon_ribbon::{centreline_strains, Closure, RibbonEnergy, RibbonModel};
use std::f64::consts::PI;
use support::{circle, helix, rel, spec, stadium, D, WIDTH};

/// A circle of radius `R` with the axial director: `κ = 1/R`, `τ = 0`, so
/// `E = (D w/2) ∫ κ² ds = (D w/2)(2πR)/R² = π D w/R` (both energies:
/// `η' = 0`, `F = 1`). Discretely, the `n`-gon's nodes have
/// `κ ℓ = 2 tan(π/n)` with `ℓ = 2R sin(π/n)`, so `E_n = (D w/2) n ℓ κ²`
/// exactly, and `E_n/E − 1 = O(n⁻²)`. Catches a missing factor 2 in the
/// prefactor or in `κb` (factor 2 or 4 off), a curvature divided by the
/// wrong length (O(1) error), and a non-zero penalty on an exact band.
#[test]
fn circle_band_energy_is_pi_d_w_over_r() {
    let r = 1.7;
    let mut errors = Vec::new();
    for n in [32, 64, 128] {
        let (x, length) = circle(n, r);
        for energy in RibbonEnergy::ALL {
            let m = RibbonModel::new(spec(energy, n, length, Closure::Orientable)).unwrap();
            let l = length / n as f64;
            let kappa = 2.0 * (PI / n as f64).tan() / l;
            let discrete = 0.5 * D * WIDTH * n as f64 * l * kappa * kappa;
            let e = m.bending_energy(&x);
            assert!(
                rel(e, discrete) < 1e-12,
                "{energy:?} n = {n}: {e} vs {discrete}"
            );
            assert!(
                m.penalty_energy(&x) < 1e-20,
                "penalty {}",
                m.penalty_energy(&x)
            );
            for s in centreline_strains(&m, &x) {
                assert!((s.curvature.abs() - kappa).abs() < 1e-12 * kappa);
                assert!(s.torsion.abs() < 1e-12 && s.geodesic_curvature.abs() < 1e-12);
            }
            if energy == RibbonEnergy::Sadowsky {
                // E_n = π D w/R · (1 + (5/6)(π/n)² + O(n⁻⁴)): tan²x/sin x = x(1 + 5x²/6 + …)
                let leading = 5.0 / 6.0 * (PI / n as f64).powi(2);
                errors.push(rel(e, PI * D * WIDTH / r));
                assert!(
                    rel(*errors.last().unwrap(), leading) < 0.01,
                    "n = {n}: {errors:?}"
                );
            }
        }
    }
    for w in errors.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!((order - 2.0).abs() < 0.05, "order {order}: {errors:?}");
    }
}

/// An untwisted closed stadium band (two straight sides, two semicircles
/// of radius `R`, axial director): the flat sides carry `κ = τ = 0`, where
/// the corrected density is 0 (the classical `(κ² + τ²)²/κ²` is 0/0: NaN),
/// so `E = π D w/R` whatever the side length. Nodes straddling an
/// arc–side junction see a partial turn, so the error is `O(1/n)`: below
/// 2 % at `n = 400` and falling.
#[test]
fn untwisted_stadium_band_energy_is_that_of_its_two_half_circles() {
    let (r, side) = (1.0, 2.5);
    let exact = PI * D * WIDTH / r;
    let mut last = f64::INFINITY;
    for n in [200, 400, 800] {
        let (x, length) = stadium(n, side, r);
        let m =
            RibbonModel::new(spec(RibbonEnergy::Sadowsky, n, length, Closure::Orientable)).unwrap();
        let e = m.bending_energy(&x);
        assert!(e.is_finite());
        let err = rel(e, exact);
        assert!(err < last, "n = {n}: {err} not below {last}");
        last = err;
    }
    assert!(last < 2e-2, "{last}");
}

/// A uniform helix `(r cos φ, r sin φ, c φ)` with its binormal as
/// director: `κ = r/(r² + c²)`, `τ = c/(r² + c²)` (right-handed: `τ > 0`),
/// `κ_g = 0`. Every interior node carries `(D w/2) ℓ Q̄(κ, τ)`, with
/// `Q̄ = (κ² + τ²)²/κ²` for `r > c` and `4τ²` for `c > r`:
/// `(r, c) = (1, 0.5)`: `κ = 0.8, τ = 0.4`, `Q̄ = 1`;
/// `(r, c) = (0.5, 1)`: `κ = 0.4, τ = 0.8`, `Q̄ = 2.56` (the classical
/// density would give 4: caught). `η` is constant, so Wunderlich's
/// `F(0) = 1` and both energies agree. Discretisation error `O(Δφ²)`.
#[test]
fn uniform_helix_energy_per_length_is_the_corrected_density() {
    for (r, c, q_bar) in [(1.0, 0.5, 1.0), (0.5, 1.0, 2.56)] {
        let (kappa, tau) = (r / (r * r + c * c), c / (r * r + c * c));
        let mut errors = Vec::new();
        for dphi in [0.04, 0.02] {
            let n = 60;
            let (x, length) = helix(n, r, c, dphi);
            for energy in RibbonEnergy::ALL {
                let m = RibbonModel::new(spec(energy, n, length, Closure::Open)).unwrap();
                let l = length / (n - 1) as f64;
                let stencils = m.energy().terms()[0].term.n_stencils();
                let per_node = m.bending_energy(&x) / (stencils as f64 * l);
                let expected = 0.5 * D * WIDTH * q_bar;
                errors.push(rel(per_node, expected));
                // the midpoint binormals leave κ_g = O(Δφ²): a tiny penalty
                assert!(m.penalty_energy(&x) < 1e-6 * m.bending_energy(&x));
                for s in centreline_strains(&m, &x) {
                    assert!(rel(s.curvature.abs(), kappa) < 1e-3, "κ {}", s.curvature);
                    assert!(rel(s.torsion, tau) < 1e-3, "τ {}", s.torsion);
                }
            }
        }
        // both energies equal at each step; error falls 4x when Δφ halves
        assert!((errors[0] - errors[1]).abs() < 1e-12 && (errors[2] - errors[3]).abs() < 1e-12);
        assert!(errors[0] < 2e-3, "{errors:?}");
        let order = (errors[0] / errors[2]).log2();
        assert!((order - 2.0).abs() < 0.1, "order {order}: {errors:?}");
    }
}

/// The reconstructed surface of a helix ribbon is the cylinder the helix
/// lies on: its rulings `d − η t` are the Darboux direction `τ t + κ b`,
/// parallel to the axis `e_z`, and its edge points lie `w/2` along them.
/// Catches the opposite sign `d + η t` (rulings tilted by `2 atan(τ/κ)`
/// from the axis).
#[test]
fn reconstructed_surface_of_a_helix_is_its_cylinder() {
    let (r, c) = (1.0, 0.5);
    let n = 40;
    let (x, length) = helix(n, r, c, 0.02);
    let m = RibbonModel::new(spec(RibbonEnergy::Sadowsky, n, length, Closure::Open)).unwrap();
    let surface = latcon_ribbon::developable_surface(&m, &x);
    assert_eq!(
        surface.points.len(),
        (n - 2) * (latcon_ribbon::surface::ROWS + 1)
    );
    for g in &surface.rulings {
        let off_axis = (g[0] * g[0] + g[1] * g[1]).sqrt();
        assert!(off_axis < 1e-3, "ruling {g:?}");
    }
    for p in &surface.points {
        let radial = (p[0] * p[0] + p[1] * p[1]).sqrt();
        assert!((radial - r).abs() < 1e-3, "point {p:?} off the cylinder");
    }
}

/// The reconstructed surface of a circle band (the regular `n`-gon of
/// circumradius `R`, axial director: `τ = 0`, so `η = 0` and every ruling is
/// `e_z`) is the side of a right prism: `n` planar rectangles `ℓ × w`, so
/// its triangles cover the area `n ℓ w = L w` exactly, and each triangle
/// joins two neighbouring columns `c, c + 1 (mod n)` (one column of
/// `ROWS + 1` points per node). Fails for triangles stitched to any other
/// column, e.g. the cargo-mutants survivor `surface.rs:96:28`
/// (`(c + 1) / n` for `(c + 1) % n`: every column but the last joined to
/// column 0, the last to column 1; measured area 4.9 `L w`).
#[test]
fn reconstructed_surface_of_a_circle_band_is_its_prism_side() {
    use latcon_ribbon::surface::ROWS;
    let (r, n) = (1.7, 24);
    let (x, length) = circle(n, r);
    let m = RibbonModel::new(spec(RibbonEnergy::Sadowsky, n, length, Closure::Orientable)).unwrap();
    let surface = latcon_ribbon::developable_surface(&m, &x);
    assert_eq!(surface.points.len(), n * (ROWS + 1));
    assert_eq!(surface.triangles.len(), 2 * ROWS * n);
    let (mut area, mut strays) = (0.0, Vec::new());
    for t in &surface.triangles {
        let [a, b, c] = t.map(|i| surface.points[i]);
        let (u, v) = (
            [b[0] - a[0], b[1] - a[1], b[2] - a[2]],
            [c[0] - a[0], c[1] - a[1], c[2] - a[2]],
        );
        let normal = [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ];
        area += 0.5 * normal.iter().map(|q| q * q).sum::<f64>().sqrt();
        let mut columns: Vec<usize> = t.iter().map(|i| i / (ROWS + 1)).collect();
        columns.sort_unstable();
        columns.dedup();
        if !matches!(columns[..], [lo, hi] if hi == lo + 1 || (lo == 0 && hi == n - 1)) {
            strays.push((*t, columns));
        }
    }
    assert!(
        rel(area, length * WIDTH) < 1e-12,
        "{area} vs {}",
        length * WIDTH
    );
    assert!(
        strays.is_empty(),
        "not between neighbouring columns: {strays:?}"
    );
}

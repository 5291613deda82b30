//! Tests of [`super`] (`rulings.rs`): the angle's closed form on a strip
//! wound helically on a cylinder (sheet and ribbon side), the ribbon's own
//! reconstructed rulings, and the alignment of a shifted, reversed,
//! rigidly moved copy of a closed curve. Each names the mistake it catches.

use super::*;
use std::f64::consts::{FRAC_PI_2, PI};

/// Helix angle of the cylinder tests (away from π/4, where `tan ψ = η`
/// and `tan ψ = 1/η` agree).
const ALPHA: f64 = 0.3;

/// A strip of `rows × per_row` wound isometrically on the unit cylinder
/// with its centreline a helix at angle `ALPHA` from the circumference:
/// reference `(u, v)` (centreline `v = 0`) rotated by `ALPHA`, then
/// wrapped. The rulings are the axis `e_z`, at `π/2 − ALPHA` from the
/// centreline's tangent `cos α e_θ + sin α e_z`.
fn helical_strip() -> (latcon::mesh::LatticeMesh, Vec<[f64; 3]>) {
    let mesh = latcon::mesh::strip(4, 60, 0.04).unwrap();
    let grid = mesh.grid.unwrap();
    let centre = mesh.reference[grid.centreline()[0]][1];
    let (c, s) = (ALPHA.cos(), ALPHA.sin());
    let x = mesh
        .reference
        .iter()
        .map(|&[u, v]| {
            let v = v - centre;
            let (p, q) = (u * c - v * s, u * s + v * c);
            [p.cos(), p.sin(), q]
        })
        .collect();
    (mesh, x)
}

/// The sheet's angle on the helical strip is `π/2 − α` at every interior
/// centreline vertex. Catches measuring against the bending direction
/// (gives `α`) and `acos(t·r)` without the absolute value (gives
/// `π/2 + α` where the fitted line points the other way).
#[test]
fn a_helical_strip_on_a_cylinder_has_rulings_at_the_complement_of_its_helix_angle() {
    let (mesh, x) = helical_strip();
    let line = mesh.grid.unwrap().centreline();
    let p = sheet_profile(&mesh.mesh, &x, &line, false);
    for i in 2..line.len() - 2 {
        let err = (p.angle[i] - (FRAC_PI_2 - ALPHA)).abs();
        assert!(err < 1e-3, "vertex {i}: ψ = {}, error {err}", p.angle[i]);
    }
    // the fractions run 0 → 1 along an open line
    assert_eq!(p.fraction[0], 0.0);
    assert!((p.fraction[line.len() - 1] - 1.0).abs() < 1e-12);
}

/// The same helix as a ribbon: on a unit cylinder `κ = cos²α`,
/// `τ = sin α cos α` (normal curvature and geodesic torsion of the helix),
/// so `η = tan α` and `ψ = π/2 − α`. Catches `tan ψ = η` (gives `α`).
#[test]
fn the_ribbon_angle_of_the_cylinder_helix_is_the_complement_of_its_angle() {
    let (kappa, tau) = (ALPHA.cos().powi(2), ALPHA.sin() * ALPHA.cos());
    let psi = ribbon_angle(tau / kappa);
    assert!((psi - (FRAC_PI_2 - ALPHA)).abs() < 1e-14, "ψ = {psi}");
    // sign-free: the director flip of the Möbius seam negates η
    assert_eq!(ribbon_angle(-tau / kappa), psi);
    // η → ∞ (κ → 0): the ruling lies along the centreline; η = 0: across it
    assert!(ribbon_angle(1e12) < 1e-11);
    assert_eq!(ribbon_angle(0.0), FRAC_PI_2);
}

/// The angle is the one the ribbon's reconstructed surface draws: between
/// its unit ruling and the mean edge tangent at each node of a Sadowsky
/// start. Catches a derivation that disagrees with the `.vtu` the ribbon
/// writes (e.g. `tan ψ = η`).
#[test]
fn the_ribbon_angle_is_the_angle_of_its_reconstructed_rulings() {
    use latcon_ribbon::{
        centreline_strains, developable_surface, sadowsky_start, Closure, Penalties, RibbonEnergy,
        RibbonModel, RibbonSpec,
    };
    let (n, length) = (32, 4.0 * PI);
    let spec = RibbonSpec {
        energy: RibbonEnergy::Sadowsky,
        nodes: n,
        length,
        width: 1.0,
        bending_stiffness: 1.0,
        closure: Closure::Mobius,
        penalties: Penalties::default(),
        ruling_switch: 1.0,
    };
    let model = RibbonModel::new(spec).unwrap();
    let start = sadowsky_start(n, length, 1.0, latcon::embed::sadowsky::DEFAULT_RHO).unwrap();
    let strains = centreline_strains(&model, &start.x);
    let surface = developable_surface(&model, &start.x);
    let node = |i: usize| {
        let i = i % n;
        [start.x[3 * i], start.x[3 * i + 1], start.x[3 * i + 2]]
    };
    let unit = |a: [f64; 3]| {
        let l = norm(a);
        [a[0] / l, a[1] / l, a[2] / l]
    };
    let rows = latcon_ribbon::surface::ROWS + 1;
    for (i, st) in strains.iter().enumerate() {
        let t0 = unit(sub(node(i), node(i + n - 1)));
        let t1 = unit(sub(node(i + 1), node(i)));
        let t = unit([t0[0] + t1[0], t0[1] + t1[1], t0[2] + t1[2]]);
        let g = surface.rulings[i * rows];
        let drawn = dot(t, g).abs().min(1.0).acos();
        let psi = ribbon_angle(st.ruling_parameter);
        assert!((drawn - psi).abs() < 1e-12, "node {i}: {drawn} vs {psi}");
    }
}

/// A non-symmetric closed curve at parameter `θ`, and an angle field on it.
fn curve(theta: f64) -> [f64; 3] {
    [
        theta.cos() + 0.4 * (2.0 * theta).cos(),
        theta.sin() - 0.3 * (2.0 * theta).sin(),
        0.5 * (3.0 * theta).sin() + 0.2 * theta.cos(),
    ]
}

fn field(theta: f64) -> f64 {
    0.7 + 0.3 * theta.sin() + 0.1 * (2.0 * theta).cos()
}

fn sampled(n: usize, start: f64, sign: f64) -> Profile {
    let thetas: Vec<f64> = (0..n)
        .map(|i| start + sign * 2.0 * PI * i as f64 / n as f64)
        .collect();
    let points: Vec<[f64; 3]> = thetas.iter().map(|&t| curve(t)).collect();
    Profile {
        fraction: fractions(&points, true),
        angle: thetas.iter().map(|&t| field(t)).collect(),
        curvature: vec![1.0; n],
        points,
    }
}

/// A copy of the curve sampled at other points, from another start,
/// backwards, rotated and translated, is laid back on the original: the
/// angles agree to interpolation accuracy and the shift is the original's
/// fraction at the copy's start. Catches an alignment that searches one
/// direction only (shown by `align_over(…, &[false])`), and one that
/// compares the raw sample index instead of arclength.
#[test]
fn a_shifted_reversed_moved_copy_is_aligned_back() {
    let ribbon = sampled(400, 0.0, 1.0);
    let start = 2.0;
    let mut sheet = sampled(150, start, -1.0);
    let (c, s) = (0.6f64.cos(), 0.6f64.sin());
    for p in &mut sheet.points {
        *p = [c * p[0] - s * p[2] + 3.0, p[1] - 1.0, s * p[0] + c * p[2]];
    }
    let r = compare(&ribbon, &sheet, 0.0);
    assert!(r.alignment.reversed);
    assert!(r.alignment.centreline_rms < 1e-3, "{:?}", r.alignment);
    assert!(r.rms < 1e-3, "angle rms {}", r.rms);
    assert_eq!((r.compared, r.masked), (150, 0));
    // the original's arclength fraction at θ = start
    let k = (start / (2.0 * PI) * 400.0).round() as usize;
    let expected = ribbon.fraction[k];
    assert!(
        (r.alignment.shift - expected).abs() < 3e-3,
        "shift {} expected {expected}",
        r.alignment.shift
    );
    // the mutant: one direction only
    let one = align_over(&ribbon, &sheet, &[false]);
    let wrong = compare_aligned(&ribbon, &sheet, one, 0.0);
    assert!(
        wrong.rms > 0.05,
        "one-direction alignment rms {}",
        wrong.rms
    );
}

/// The mask drops exactly the points where the ribbon's `|κ|` is below
/// the threshold × its maximum, and a masked point's error does not count.
#[test]
fn the_mask_drops_the_low_curvature_points_only() {
    let mut ribbon = sampled(400, 0.0, 1.0);
    // |κ| = |cos θ|: below 0.1 within asin(0.1) of θ = ±π/2
    ribbon.curvature = (0..400)
        .map(|i| (2.0 * PI * i as f64 / 400.0).cos().abs())
        .collect();
    let mut sheet = sampled(400, 0.0, 1.0);
    // a large error where the ribbon's κ vanishes (θ = π/2)
    sheet.angle[100] += 1.0;
    let kept = compare(&ribbon, &sheet, 0.1);
    assert!(kept.rms < 1e-6, "masked error leaked: {}", kept.rms);
    let expected = (0..400)
        .filter(|&i| (2.0 * PI * i as f64 / 400.0).cos().abs() < 0.1)
        .count();
    assert_eq!(kept.masked, expected);
    let unmasked = compare(&ribbon, &sheet, 0.0);
    assert!(unmasked.max > 0.99, "the error shows without the mask");
    // and it sits at a local minimum of the ribbon's |κ| (θ = π/2, node
    // 100; the other is at θ = 3π/2, half a loop away)
    assert!(unmasked.worst_from_inflection < 1e-9, "{unmasked:?}");
    assert!(kept.worst_from_inflection > 0.0);
}

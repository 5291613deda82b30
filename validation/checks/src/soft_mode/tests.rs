//! Tests of the soft-mode check that can fail: each names the wrong
//! implementation or model it catches.

use super::*;
use latcon::embed::{embed, flatten, Embedding, TwistedAnnulus};
use latcon::mesh::{mobius, strip};

/// The sliding field of an affine map `X = A p + b` is `A e_s` at every
/// vertex, exactly (each face's `F` is `A`). Catches: the wrong reference
/// direction (`e_t`), a missing division by the summed weights (boundary
/// vertices have fewer faces), a sign error in `D⁻¹`.
#[test]
fn sliding_field_of_an_affine_map_is_exact() {
    let lm = strip(4, 12, 0.7).unwrap();
    let a = [[1.3, -0.4], [0.2, 0.9], [-0.5, 0.6]];
    let b = [0.1, -2.0, 3.0];
    let x: Vec<f64> = lm
        .reference
        .iter()
        .flat_map(|p| (0..3).map(move |d| a[d][0] * p[0] + a[d][1] * p[1] + b[d]))
        .collect();
    let u = sliding_field(&lm, &x);
    for v in 0..lm.n_vertices() {
        for d in 0..3 {
            assert!(
                (u[3 * v + d] - a[d][0]).abs() < 1e-12,
                "vertex {v}: {:?}",
                &u[3 * v..3 * v + 3]
            );
        }
    }
}

/// Largest per-vertex error of the discrete `∂X/∂s` on the twisted
/// annulus against its exact Jacobian column, relative to `max|∂X/∂x|`.
fn annulus_error(per_row: usize, field: impl Fn(&LatticeMesh, &[f64]) -> Vec<f64>) -> f64 {
    let lm = mobius(4, per_row, 1.0).unwrap();
    let e = TwistedAnnulus::for_mesh(&lm).unwrap();
    let x = flatten(&embed(&lm, &e));
    let u = field(&lm, &x);
    let mut worst = 0.0f64;
    let mut scale = 0.0f64;
    for (v, p) in lm.reference.iter().enumerate() {
        let j = e.jacobian(*p);
        for d in 0..3 {
            worst = worst.max((u[3 * v + d] - j[d][0]).abs());
            scale = scale.max(j[d][0].abs());
        }
    }
    worst / scale
}

/// The same field from per-vertex reference coordinates (`lm.reference`)
/// instead of each face's own corners: wrong across the Möbius seam.
fn seam_blind_field(lm: &LatticeMesh, x: &[f64]) -> Vec<f64> {
    let mut moved = lm.clone();
    for (face, r) in moved.rest.face_reference.iter_mut().zip(lm.mesh.faces()) {
        for c in 0..3 {
            face[c] = lm.reference[r[c]];
        }
    }
    sliding_field(&moved, x)
}

/// On the twisted annulus (an exact `∂X/∂x` in closed form) the discrete
/// field converges at first order or better, seam included; reading the
/// reference per vertex instead of per face (the seam-blind mutant) is
/// wrong by O(1) at the seam.
#[test]
fn sliding_field_converges_on_the_twisted_annulus_across_the_seam() {
    let coarse = annulus_error(60, sliding_field);
    let fine = annulus_error(240, sliding_field);
    assert!(fine < 0.02, "{fine}");
    let order = (coarse / fine).ln() / 4f64.ln();
    assert!(order > 0.9, "order {order} ({coarse} → {fine})");
    let mutant = annulus_error(240, seam_blind_field);
    assert!(
        mutant > 0.5,
        "the seam-blind mutant is not caught: {mutant}"
    );
}

fn point(per_row: usize, ratio: f64, overlap: f64, resolved: bool) -> SoftModePoint {
    SoftModePoint {
        rows: per_row / 10,
        per_row,
        vertices: 0,
        stretchability: 1e-3,
        converged: true,
        iterations: 1,
        soft_eigenvalue: ratio,
        soft_residual: 0.0,
        soft_class: ModeClass::Soft,
        next_eigenvalue: 1.0,
        hessian_scale: 1.0,
        ratio,
        error_bound: if resolved { 0.0 } else { ratio },
        resolved,
        ratio_bound: if resolved { ratio } else { 10.0 * ratio },
        sliding_overlap: overlap,
        morse_index: 0,
        seconds: 0.0,
    }
}

/// The verdicts follow their thresholds: a decaying sliding mode holds;
/// a constant ratio (a true mechanism of the lattice) fails
/// `vanishes`; an unresolved coarsest point is inconclusive.
#[test]
fn verdicts_can_fail() {
    let decaying: Vec<SoftModePoint> = [40, 60, 80, 120]
        .iter()
        .map(|&n| point(n, (n as f64).powf(-3.0), 0.99, true))
        .collect();
    let (p, _) = fit(&decaying, |q| q.per_row as f64, true);
    assert!((p + 3.0).abs() < 1e-12, "{p}");
    assert!((decay_exponent(&decaying) + 3.0).abs() < 1e-12);
    let r = verdicts(&decaying);
    // the overlap is a measurement (module docs), the decay a verdict
    assert_eq!(r[0].verdict, latcon_report::Verdict::Inconclusive);
    assert_eq!(r[0].measured, 0.99);
    assert_eq!(r[1].verdict, latcon_report::Verdict::Holds, "{r:?}");

    let constant: Vec<SoftModePoint> = [40, 60, 80]
        .iter()
        .map(|&n| point(n, 1e-3, 0.99, true))
        .collect();
    assert_eq!(
        verdicts(&constant)[1].verdict,
        latcon_report::Verdict::Fails
    );

    // the finest below round-off: its bound (10× the ratio here) is used,
    // and a decay that the bound cannot confirm fails
    let mut bounded = decaying.clone();
    *bounded.last_mut().unwrap() = point(120, 40f64.powf(-3.0) * 0.5, 0.99, false);
    let p_b = decay_exponent(&bounded);
    let expected = (5.0 * 40f64.powf(-3.0) / 40f64.powf(-3.0)).ln() / 3f64.ln();
    assert!((p_b - expected).abs() < 1e-12, "{p_b} vs {expected}");
    assert_eq!(verdicts(&bounded)[1].verdict, latcon_report::Verdict::Fails);

    // the coarsest unresolved: no exponent, inconclusive
    let mut two = decaying.clone();
    two[0].resolved = false;
    two[1].resolved = false;
    let (p2, _) = fit(&two, |q| q.per_row as f64, true);
    assert!(p2.is_nan());
    assert_eq!(
        verdicts(&two)[1].verdict,
        latcon_report::Verdict::Inconclusive
    );
}

/// The measured band (m = 4, a = 2π, k = 1e-2; the numbers:
/// 5e-10 against 7.3e-3): the lowest non-rigid mode is sliding, the next
/// one is not (so `is-sliding` would fail on the wrong mode).
#[test]
fn the_lowest_non_rigid_mode_of_the_band_slides_and_the_next_does_not() {
    let p = SoftModeParams {
        aspect_ratio: 2.0 * std::f64::consts::PI,
        rows: vec![4],
        stretchability: 1e-2,
        rows_for_stretchability: 4,
        stretchabilities: vec![],
        gradient_tolerance: 1e-8,
        mutant: None,
    };
    let (base, source) = latcon_scene::load("mobius", &[]).unwrap();
    let scene = base
        .with_strip(p.aspect_ratio, 4)
        .with_stretchability(1e-2)
        .validated(&source)
        .unwrap();
    let control = latcon_scene::run::RunControl {
        modes: Some(MODES),
        ..Default::default()
    };
    let o = latcon_scene::run::run_scene_with(&scene, &source, &control).unwrap();
    let modes = o.modes.as_ref().unwrap();
    let rigid = o.model.energy().zero_modes(&o.x);
    let u = unit_sliding_field(&o.mesh.lattice, &o.x, &rigid);
    let non_rigid: Vec<_> = modes
        .modes
        .iter()
        .filter(|m| m.class != ModeClass::Rigid)
        .collect();
    let overlap = |v: &[f64]| v.iter().zip(&u).map(|(a, b)| a * b).sum::<f64>().abs();
    assert!(
        overlap(&non_rigid[0].vector) > 0.9,
        "{}",
        overlap(&non_rigid[0].vector)
    );
    assert!(
        overlap(&non_rigid[1].vector) < 0.5,
        "{}",
        overlap(&non_rigid[1].vector)
    );
    let ratio = non_rigid[0].eigenvalue / non_rigid[1].eigenvalue;
    assert!(ratio > 0.0 && ratio < 1e-4, "{ratio}");
    let (q, rendered) = measure(&p, 4, 1e-2, true).unwrap();
    assert!(q.sliding_overlap > 0.9, "{q:?}");
    let m = rendered.unwrap();
    assert_eq!(m.corners.len(), 3 * o.mesh.lattice.mesh.n_faces());
    // largest per-vertex displacement scaled to 1
    let largest = m
        .along
        .iter()
        .zip(&m.across)
        .map(|(a, b)| a.hypot(*b))
        .fold(0.0f64, f64::max);
    assert!((largest - 1.0).abs() < 1e-9, "{largest}");
}

/// The resolution series of the scene: 4, 6, 8, 12, 16, 24, 32.
#[test]
fn row_series_is_geometric_by_half_octaves() {
    assert_eq!(row_series(16), [4, 6, 8, 12, 16]);
    assert_eq!(row_series(8), [4, 6, 8]);
    assert_eq!(row_series(32), [4, 6, 8, 12, 16, 24, 32]);
}

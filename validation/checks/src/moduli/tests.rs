//! Moduli check tests: the probes' closed forms, the measured moduli, the
//! isotropy checks with too few angles, the fewest strains, the scaling.

use std::f64::consts::PI;

use latcon::mesh::periodic_patch;
use latcon::SQRT3;

use super::*;
use crate::probe::{bending_sum, LocalMap};
use latcon_fem::ModuliSet;
use latcon_lattice::LatticeBending;

#[test]
fn cylinder_probe_reproduces_the_true_area_closed_form() {
    // density = (3√3/2) kθ H² (H = 1/2r) on a periodic patch, to
    // O((r0/r)²): measured relative deviation ≤ 0.06 (r0/r)² at every φ
    let mesh = periodic_patch(4, 0.5).unwrap();
    let r0 = mesh.spacing;
    let mut worst: f64 = 0.0;
    for i in 0..12 {
        let phi = i as f64 * PI / 36.0;
        for &x in &[0.01, 0.03, 0.1] {
            let r = r0 / x;
            let e = bending_sum(
                &mesh,
                LatticeBending::Angular,
                &LocalMap::Cylinder {
                    radius: r,
                    angle: phi,
                },
            ) / mesh.reference_area();
            let h = 0.5 / r;
            let want = 1.5 * SQRT3 * h * h;
            let rel = (e / want - 1.0).abs();
            worst = worst.max(rel / (x * x));
            assert!(rel <= 0.06 * x * x, "φ = {phi}, r0/r = {x}: {rel:e}");
        }
    }
    // and the deviation really is second order (not smaller)
    assert!(worst > 0.01, "{worst}");
}

#[test]
fn measured_moduli_are_the_true_area_values() {
    let r = run(true);
    let exact = ModuliSet::LatticeExact.moduli(1.0, 1.0);
    let f = &r.fitted;
    assert!((f.splay / exact.splay - 1.0).abs() < 1e-7, "{f:?}");
    assert!(
        (f.saddle_splay / exact.saddle_splay - 1.0).abs() < 1e-7,
        "{f:?}"
    );
    assert!((f.area / (SQRT3 / 2.0) - 1.0).abs() < 1e-9, "{f:?}");
    assert!((f.lame_lambda / (SQRT3 / 4.0) - 1.0).abs() < 1e-7, "{f:?}");
    assert!((f.shear / (SQRT3 / 4.0) - 1.0).abs() < 1e-7, "{f:?}");
    // the SI's bending moduli are twice the measurement
    let si = ModuliSet::Si.moduli(1.0, 1.0);
    assert!((si.splay / f.splay - 2.0).abs() < 1e-6);
    assert!((si.saddle_splay / f.saddle_splay - 2.0).abs() < 1e-6);
    // every non-erratum result holds; the errata are the SI's bending values
    for c in &r.results {
        assert!(!c.is_failure(), "{c:?}");
    }
    let errata: Vec<&str> = r
        .results
        .iter()
        .filter(|c| c.is_erratum)
        .map(|c| c.id.as_str())
        .collect();
    assert_eq!(
        errata,
        [
            "moduli.splay-si",
            "moduli.saddle-splay-si",
            "moduli.saddle-splay-main-text"
        ]
    );
}

#[test]
fn probe_coefficients_are_the_closed_forms() {
    let r = run(true);
    for pr in r.bending_probes.iter().chain(&r.membrane_probes) {
        assert!(
            (pr.leading / pr.predicted - 1.0).abs() < 1e-7,
            "{} φ = {}: {} vs {}",
            pr.kind,
            pr.angle,
            pr.leading,
            pr.predicted
        );
    }
    // dilatation is exactly quadratic in ε = (r − r0)/r0: √3 e², up to
    // the round-off of r − r0 (relative ~ ε_mach/|e|)
    let d = &r.membrane_probes[0];
    for (e, v) in d.amplitude.iter().zip(&d.density) {
        let rel = (v / (SQRT3 * e * e) - 1.0).abs();
        assert!(rel < 1e-15 / e.abs(), "{e}: {v}");
    }
    // isolated triangle: 2√3 e² (SI Fig. numValBulk01(a), Ψ₁ = 2√3ε²)
    let t = &r.triangle_probe;
    for (e, v) in t.amplitude.iter().zip(&t.density) {
        let rel = (v / (2.0 * SQRT3 * e * e) - 1.0).abs();
        assert!(rel < 1e-15 / e.abs(), "{e}: {v}");
    }
}

#[test]
fn too_few_angles_leave_the_isotropy_checks_inconclusive() {
    // one angle made every spread 0 and the four isotropy checks pass
    // with nothing compared
    let ids = [
        "moduli.cylinder-isotropy",
        "moduli.saddle-isotropy",
        "moduli.shear-isotropy",
        "moduli.uniaxial-isotropy",
    ];
    for angles in [1, crate::MIN_ANGLES - 1] {
        let r = run_with(
            &ModuliParams {
                angles,
                ..ModuliParams::quick()
            },
            None,
        );
        for id in ids {
            let c = r.results.iter().find(|c| c.id == id).unwrap();
            assert_eq!(c.verdict, crate::Verdict::Inconclusive, "{angles}: {c:?}");
        }
    }
    let r = run_with(
        &ModuliParams {
            angles: crate::MIN_ANGLES,
            ..ModuliParams::quick()
        },
        None,
    );
    for id in ids {
        assert!(r.results.iter().find(|c| c.id == id).unwrap().pass, "{id}");
    }
}

#[test]
fn the_fewest_strains_scene_validation_allows_still_fit() {
    // MIN_STRAINS magnitudes give 2·MIN_STRAINS ≥ 5 samples for the
    // 5-unknown membrane fit (one fewer panicked in the fit's QR)
    let p = ModuliParams {
        strains: MIN_STRAINS,
        ..ModuliParams::quick()
    };
    let r = run_with(&p, None);
    assert!(2 * MIN_STRAINS >= MEMBRANE_POWERS.len());
    assert!(r.membrane_fit.coefficients.iter().all(|c| c.is_finite()));
    assert!((r.fitted.shear / (SQRT3 / 4.0) - 1.0).abs() < 1e-6);
}

#[test]
fn moduli_scale_with_the_lattice_constants() {
    let p = ModuliParams {
        k_l: 3.0,
        k_theta: 0.02,
        spacing: 0.25,
        ..ModuliParams::quick()
    };
    let r = run_with(&p, None);
    let want = ModuliSet::LatticeExact.moduli(3.0, 0.02);
    assert!((r.fitted.splay / want.splay - 1.0).abs() < 1e-7);
    assert!((r.fitted.saddle_splay / want.saddle_splay - 1.0).abs() < 1e-7);
    assert!((r.fitted.shear / want.shear - 1.0).abs() < 1e-7);
    assert!((r.fitted.area / want.area - 1.0).abs() < 1e-9);
}

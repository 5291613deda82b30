//! Helix check tests: the SI's numbers, too few angles, the annulus's
//! triplet counts, the turning angles at φ = 0.

use latcon::mesh::{annulus, periodic_patch};
use latcon::SQRT3;

use super::measure::{counts, per_direction};
use super::*;
use crate::probe::LocalMap;
use crate::MIN_ANGLES;

#[test]
fn helix_numbers() {
    let r = run(true);
    for c in &r.results {
        assert!(!c.is_failure(), "{c:?}");
    }
    // the SI's formula holds with one triangle per point, not with the
    // sheet's area: exactly a factor 2
    let si = r
        .results
        .iter()
        .find(|c| c.id == "helix.EL-true-area-si")
        .unwrap();
    assert!(si.is_erratum && (si.ratio() - 0.5).abs() < 1e-7);
    for c2 in &r.leading {
        assert!((c2 / (9.0 / 16.0) - 1.0).abs() < 1e-8, "{c2}");
    }
}

#[test]
fn too_few_angles_leave_the_isotropy_checks_inconclusive() {
    // one angle: the spread over φ was 0 by construction and the
    // isotropy checks passed with nothing compared; two: one difference
    for angles in [1, MIN_ANGLES - 1] {
        let r = run_with(&HelixParams {
            angles,
            ..HelixParams::quick()
        });
        for id in ["helix.isotropy-leading", "helix.isotropy-order"] {
            let c = r.results.iter().find(|c| c.id == id).unwrap();
            assert_eq!(
                c.verdict,
                super::super::Verdict::Inconclusive,
                "{angles}: {c:?}"
            );
            assert!(c.note.contains("no spread"), "{c:?}");
        }
    }
    // at the minimum they compare again (and hold)
    let r = run_with(&HelixParams {
        angles: MIN_ANGLES,
        ..HelixParams::quick()
    });
    let c = r
        .results
        .iter()
        .find(|c| c.id == "helix.isotropy-leading")
        .unwrap();
    assert!(c.pass, "{c:?}");
}

#[test]
fn annulus_triplet_counts() {
    for m in [2, 4, 6] {
        let a = annulus(m, 20, 1.0).unwrap();
        assert_eq!(counts(&a), [(m + 1) * 20, (m - 1) * 20, (m - 1) * 20]);
        let area = 20.0 * m as f64 * SQRT3 / 2.0;
        assert!((a.reference_area() - area).abs() < 1e-12 * area);
    }
}

#[test]
fn phi_zero_wrap_lines_turn_by_r0_over_r() {
    // φ = 0: D0 lines are circles, turning angle exactly r0/r
    let mesh = periodic_patch(3, 1.0).unwrap();
    let u = per_direction(
        &mesh,
        &LocalMap::Cylinder {
            radius: 10.0,
            angle: 0.0,
        },
    );
    assert!((u[0] - 0.5 * 0.01).abs() < 1e-15);
}

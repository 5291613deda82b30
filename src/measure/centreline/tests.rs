//! Tests of [`super`] (`centreline.rs`).

use super::*;
use std::f64::consts::PI;

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

#[test]
fn circle_has_constant_curvature_and_no_torsion() {
    let r = 2.5;
    for n in [12usize, 50, 200] {
        let pts: Vec<[f64; 3]> = (0..n)
            .map(|i| {
                let a = 2.0 * PI * i as f64 / n as f64;
                [r * a.cos() + 1.0, r * a.sin() - 3.0, 0.7]
            })
            .collect();
        let r0 = dist(pts[0], pts[1]);
        let m = centreline_measures(&pts, true, r0, &CurveParams::default()).unwrap();
        let exact_discrete = (2.0 * PI / n as f64) / r0;
        let bound = (r0 / r).powi(2) / 20.0; // (π/N)/sin(π/N) − 1 ≈ (r0/R)²/24
        for &k in &m.curvature {
            assert!((k - exact_discrete).abs() <= 1e-12 * exact_discrete);
            assert!((k * r - 1.0).abs() <= bound, "κR − 1 = {}", k * r - 1.0);
            assert!(k * r > 1.0);
        }
        assert!(m.torsion_defined.iter().all(|&d| d));
        assert!(m.torsion.iter().all(|t| t.abs() < 1e-12));
        assert!(m.binormal_flips.is_empty());
        assert_eq!(
            m.counts(),
            CurveCounts {
                curvature_zeros: 0,
                curvature_peaks: 0,
                torsion_zeros: 0,
                torsion_peaks: 0,
                switching_points: 0
            }
        );
        assert!((m.length - n as f64 * r0).abs() < 1e-12 * m.length);
        assert!((m.arclength[n - 1] - (n - 1) as f64 * r0).abs() < 1e-12 * m.length);
    }
}

/// Helix `(a cos t, a sin t, b t)` sampled at arclength step `h`.
fn helix(a: f64, b: f64, h: f64, n: usize) -> Vec<[f64; 3]> {
    let c = (a * a + b * b).sqrt();
    (0..n)
        .map(|i| {
            let t = i as f64 * h / c;
            [a * t.cos(), a * t.sin(), b * t]
        })
        .collect()
}

/// Max errors of interior κ and τ against the continuous helix.
fn helix_errors(a: f64, b: f64, h: f64) -> (f64, f64) {
    let c2 = a * a + b * b;
    let n = (4.0 * PI * c2.sqrt() / h) as usize; // two turns
    let pts = helix(a, b, h, n);
    let r0 = dist(pts[0], pts[1]);
    let m = centreline_measures(&pts, false, r0, &CurveParams::default()).unwrap();
    let ek = (1..n - 1)
        .map(|i| (m.curvature[i] - a / c2).abs())
        .fold(0.0, f64::max);
    let et = (1..n - 2)
        .map(|i| {
            assert!(m.torsion_defined[i]);
            (m.torsion[i] - b / c2).abs()
        })
        .fold(0.0, f64::max);
    assert!(m.torsion[0].is_nan() && m.torsion[n - 2].is_nan());
    assert!(m.curvature[0].is_nan() && m.curvature[n - 1].is_nan());
    (ek, et)
}

#[test]
fn helix_curvature_and_torsion_converge_at_second_order() {
    for (a, b) in [(1.0, 0.5), (2.0, -0.7)] {
        let c2: f64 = a * a + b * b;
        let mut prev: Option<(f64, f64)> = None;
        for h in [0.2, 0.1, 0.05, 0.025] {
            let (ek, et) = helix_errors(a, b, h);
            assert!(ek < 0.01 * (a / c2), "κ error {ek} at h = {h}");
            assert!(et < 0.01 * (b / c2).abs(), "τ error {et} at h = {h}");
            if let Some((pk, pt)) = prev {
                let (ok, ot) = ((pk / ek).log2(), (pt / et).log2());
                assert!((ok - 2.0).abs() < 0.05, "κ order {ok}");
                assert!((ot - 2.0).abs() < 0.05, "τ order {ot}");
            }
            prev = Some((ek, et));
        }
    }
}

#[test]
fn torsion_sign_follows_handedness_and_not_direction() {
    let (a, b) = (1.0, 0.5);
    let pts = helix(a, b, 0.1, 100);
    let r0 = dist(pts[0], pts[1]);
    let p = CurveParams::default();
    let m = centreline_measures(&pts, false, r0, &p).unwrap();
    assert!(m.torsion[1] > 0.0);
    let rev: Vec<[f64; 3]> = pts.iter().rev().copied().collect();
    let mr = centreline_measures(&rev, false, r0, &p).unwrap();
    // edge i of the reversed curve is edge n − 2 − i of the original
    for i in 1..98 {
        assert!((mr.torsion[i] - m.torsion[98 - i]).abs() < 1e-12);
    }
    let mirrored: Vec<[f64; 3]> = pts.iter().map(|q| [q[0], q[1], -q[2]]).collect();
    let mm = centreline_measures(&mirrored, false, r0, &p).unwrap();
    assert!((mm.torsion[5] + m.torsion[5]).abs() < 1e-12);
}

/// `x(t) = (cos t, sin t, ε sin 3t)`: `τ = −24ε cos 3t / |x′ × x″|²`
/// (6 sign changes, 6 peaks of |τ|), `κ² = (1 + 9ε² + 72ε² sin²3t) /
/// (1 + 9ε² cos²3t)³` (6 peaks, no zeros).
fn wavy_circle(eps: f64, n: usize) -> Vec<[f64; 3]> {
    (0..n)
        .map(|i| {
            let t = 2.0 * PI * i as f64 / n as f64;
            [t.cos(), t.sin(), eps * (3.0 * t).sin()]
        })
        .collect()
}

fn mean_chord(pts: &[[f64; 3]]) -> f64 {
    let n = pts.len();
    (0..n).map(|i| dist(pts[i], pts[(i + 1) % n])).sum::<f64>() / n as f64
}

#[test]
fn wavy_circle_has_six_torsion_zeros_and_six_peaks() {
    for eps in [0.05, 0.1, 0.3] {
        for n in [60usize, 200, 1000] {
            let pts = wavy_circle(eps, n);
            let m =
                centreline_measures(&pts, true, mean_chord(&pts), &CurveParams::default()).unwrap();
            assert_eq!(
                m.counts(),
                CurveCounts {
                    curvature_zeros: 0,
                    curvature_peaks: 6,
                    torsion_zeros: 6,
                    torsion_peaks: 6,
                    switching_points: 0
                },
                "ε = {eps}, n = {n}"
            );
            assert!(m.binormal_flips.is_empty());
        }
    }
}

#[test]
fn wavy_circle_torsion_matches_the_closed_form() {
    let eps: f64 = 0.1;
    let tau = |t: f64| {
        let cross2 = 1.0 + 9.0 * eps * eps * (1.0 + 8.0 * (3.0 * t).sin().powi(2));
        -24.0 * eps * (3.0 * t).cos() / cross2
    };
    let mut prev: Option<f64> = None;
    for n in [400usize, 800, 1600] {
        let pts = wavy_circle(eps, n);
        let h = 2.0 * PI / n as f64;
        // uneven chords: use each edge's own length as r0 for this check
        let m = centreline_measures(&pts, true, 1.0, &CurveParams::default()).unwrap();
        let err = (0..n)
            .map(|i| {
                let chord = dist(pts[i], pts[(i + 1) % n]);
                (m.torsion[i] / chord - tau((i as f64 + 0.5) * h)).abs()
            })
            .fold(0.0, f64::max);
        assert!(err < 0.01 * 24.0 * eps, "n = {n}: error {err}");
        if let Some(e) = prev {
            let order = (e / err).log2();
            assert!((order - 2.0).abs() < 0.05, "observed order {order}");
        }
        prev = Some(err);
    }
}

/// `x(t) = (t, t³, t⁵)`: `κ ≈ 6|t|` and `τ ≈ 20t/3` both vanish at
/// `t = 0`, where the Frenet binormal flips.
#[test]
fn inflection_with_torsion_sign_change_is_a_switching_point() {
    let n = 401;
    let pts: Vec<[f64; 3]> = (0..n)
        .map(|i| {
            let t = (i as f64 - 200.0) / 200.0; // exactly symmetric about 0
            [t, t.powi(3), t.powi(5)]
        })
        .collect();
    let m = centreline_measures(&pts, false, 2.0 / 400.0, &CurveParams::default()).unwrap();
    assert!(m.curvature[200].abs() < 1e-12);
    assert!(!m.binormal_defined[200]);
    assert_eq!(m.binormal_flips, vec![201]);
    assert_eq!(m.switching_points, vec![200]);
    assert_eq!(m.curvature_zeros, vec![200]);
    assert_eq!(m.torsion_zeros, vec![201]);
    assert!(!m.torsion_defined[199] && !m.torsion_defined[200]);
    assert!(m.torsion[198] < 0.0 && m.torsion[201] > 0.0);
    // no spurious π/r0 spike at the flip: |τ| stays near its smooth size
    let tmax = m
        .torsion
        .iter()
        .filter(|t| t.is_finite())
        .fold(0.0f64, |a, t| a.max(t.abs()));
    // smooth values reach ≈ 2.4 here (angle per parameter step); a flip
    // spike would be π/r0 ≈ 628
    assert!(tmax < 3.0, "max |τ| = {tmax}");
}

#[test]
fn noisy_plateau_is_not_counted() {
    // κ constant up to 1e-13 relative wiggles: no peaks, no zeros
    let n = 300;
    let pts: Vec<[f64; 3]> = (0..n)
        .map(|i| {
            let a = 2.0 * PI * i as f64 / n as f64;
            let r = 1.0 + 1e-13 * ((7 * i % 13) as f64 - 6.0);
            [r * a.cos(), r * a.sin(), 0.0]
        })
        .collect();
    let m = centreline_measures(&pts, true, mean_chord(&pts), &CurveParams::default()).unwrap();
    assert_eq!(m.counts().curvature_peaks, 0);
    assert_eq!(m.counts().curvature_zeros, 0);
    assert_eq!(m.counts().torsion_zeros, 0);
}

#[test]
fn straight_line_has_no_features() {
    let pts: Vec<[f64; 3]> = (0..10).map(|i| [i as f64, 2.0 * i as f64, 0.0]).collect();
    let m = centreline_measures(&pts, false, 1.0, &CurveParams::default()).unwrap();
    assert!(m.binormal_defined.iter().all(|&d| !d));
    assert_eq!(
        m.counts(),
        CurveCounts {
            curvature_zeros: 0,
            curvature_peaks: 0,
            torsion_zeros: 0,
            torsion_peaks: 0,
            switching_points: 0
        }
    );
}

#[test]
fn rejects_bad_input() {
    let p = CurveParams::default();
    let two = [[0.0; 3], [1.0, 0.0, 0.0]];
    assert_eq!(
        centreline_measures(&two, false, 1.0, &p),
        Err(CentrelineError::TooFewPoints(2))
    );
    let rep = [[0.0; 3], [0.0; 3], [1.0, 0.0, 0.0]];
    assert_eq!(
        centreline_measures(&rep, false, 1.0, &p),
        Err(CentrelineError::DegenerateSegment(0, 1))
    );
    let ok = [[0.0; 3], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]];
    assert_eq!(
        centreline_measures(&ok, false, 0.0, &p),
        Err(CentrelineError::BadSpacing(0.0))
    );
}

#[test]
fn mobius_centreline_is_a_closed_row() {
    let mesh = crate::mesh::mobius(4, 40, 0.1).unwrap();
    // standard Möbius embedding: the centreline is a circle of radius R
    let l = 40.0 * 0.1;
    let r = l / (2.0 * PI);
    let x: Vec<[f64; 3]> = mesh
        .reference
        .iter()
        .map(|&[u, v]| {
            let a = 2.0 * PI * u / l;
            let rr = r + v * (a / 2.0).cos();
            [rr * a.cos(), rr * a.sin(), v * (a / 2.0).sin()]
        })
        .collect();
    let (pts, closed) = lattice_centreline(&mesh, &x).unwrap();
    assert!(closed);
    assert_eq!(pts.len(), 40);
    let m = centreline_measures(&pts, true, 0.1, &CurveParams::default()).unwrap();
    for &k in &m.curvature {
        assert!((k * r - 1.0).abs() < 0.01);
    }
    let strip = crate::mesh::strip(3, 10, 0.1).unwrap();
    assert_eq!(
        lattice_centreline(&strip, &strip.flat_positions()),
        Err(CentrelineError::OddRows(3))
    );
    let tri = crate::mesh::triangle_patch(3, 1.0).unwrap();
    assert!(matches!(
        lattice_centreline(&tri, &tri.flat_positions()),
        Err(CentrelineError::NotAStrip(_))
    ));
}

//! Optimal rigid alignment of two point sets (Kabsch).
//!
//! Lives here: [`kabsch_align`], which finds the proper rotation `R`
//! (`det R = +1`) and translation `t` minimising `Σ_i |a_i − (R b_i + t)|²`
//! and reports the RMS and maximum distance after alignment, and
//! [`Alignment`], its result.
//!
//! Method (Kabsch 1976, 1978): with centroids `ā`, `b̄`, the covariance
//! `H = Σ_i (b_i − b̄)(a_i − ā)ᵀ = U Σ Vᵀ` gives
//! `R = V diag(1, 1, d) Uᵀ`, `d = sign det(V Uᵀ)`, and `t = ā − R b̄`. The
//! factor `d` keeps `R` a proper rotation: a mirror image is *not* aligned
//! (shape comparison of a chiral Möbius band must see its handedness).
//!
//! The SVD is nalgebra's fixed-size `Matrix3` SVD (eigenvectors of `HᵀH`,
//! then a QR step; McAdams et al. 2011). Every decomposition is verified
//! (`U`, `V` orthogonal and `U Σ Vᵀ = H` to a few ulps of `‖H‖`); if the check
//! fails, faer's SVD is used instead. nalgebra's general (bidiagonal) SVD is
//! avoided: it can return wrong singular values when vectors are requested
//! (dimforge/nalgebra#1172, open; seen here on a rank-2 covariance with a
//! reconstruction error of 2e-2).
//!
//! If the points are collinear the rotation about their line is arbitrary;
//! RMS and max distance are still optimal.

use nalgebra::{Matrix3, Vector3};

/// Errors of [`kabsch_align`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AlignError {
    #[error("point sets differ in size: {a} and {b} points")]
    LengthMismatch { a: usize, b: usize },
    #[error("point sets are empty")]
    Empty,
    #[error("point {0} is not finite")]
    NonFinite(usize),
    #[error("the SVD of the covariance did not converge")]
    SvdFailed,
}

/// Result of aligning `B` onto `A`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Alignment {
    /// `R b_i + t` for every point of `B`.
    pub aligned: Vec<[f64; 3]>,
    /// `R`, row major (`rotation[r][c]`), `det R = +1`.
    pub rotation: [[f64; 3]; 3],
    /// `t`.
    pub translation: [f64; 3],
    /// `sqrt((1/n) Σ_i |a_i − (R b_i + t)|²)`, length units.
    pub rms: f64,
    /// `max_i |a_i − (R b_i + t)|`.
    pub max: f64,
}

/// Aligns point set `b` onto `a` by the optimal proper rigid motion.
///
/// # Arguments
/// * `a` — target points, `n × [x, y, z]`;
/// * `b` — points to move, `n × [x, y, z]`, `b[i]` corresponding to `a[i]`.
///
/// Returns the aligned copy of `b`, the motion and the RMS and maximum
/// point distances (see [`Alignment`]).
pub fn kabsch_align(a: &[[f64; 3]], b: &[[f64; 3]]) -> Result<Alignment, AlignError> {
    if a.len() != b.len() {
        return Err(AlignError::LengthMismatch {
            a: a.len(),
            b: b.len(),
        });
    }
    if a.is_empty() {
        return Err(AlignError::Empty);
    }
    for (i, (p, q)) in a.iter().zip(b).enumerate() {
        if !p.iter().chain(q).all(|c| c.is_finite()) {
            return Err(AlignError::NonFinite(i));
        }
    }
    let n = a.len() as f64;
    let va: Vec<Vector3<f64>> = a.iter().map(|p| Vector3::from(*p)).collect();
    let vb: Vec<Vector3<f64>> = b.iter().map(|p| Vector3::from(*p)).collect();
    let ca = va.iter().sum::<Vector3<f64>>() / n;
    let cb = vb.iter().sum::<Vector3<f64>>() / n;
    let mut h = Matrix3::<f64>::zeros();
    for (p, q) in va.iter().zip(&vb) {
        h += (q - cb) * (p - ca).transpose();
    }

    let (u, v) = svd3(&h)?;
    // singular values come sorted descending: flip the smallest direction
    let d = (v * u.transpose()).determinant().signum();
    let rot = v * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, d)) * u.transpose();
    let t = ca - rot * cb;

    let aligned: Vec<[f64; 3]> = vb.iter().map(|q| (rot * q + t).into()).collect();
    let (mut sum_sq, mut max) = (0.0f64, 0.0f64);
    for (p, q) in va.iter().zip(&aligned) {
        let d2 = (p - Vector3::from(*q)).norm_squared();
        sum_sq += d2;
        max = max.max(d2.sqrt());
    }
    let mut rotation = [[0.0; 3]; 3];
    for (r, row) in rotation.iter_mut().enumerate() {
        for (c, x) in row.iter_mut().enumerate() {
            *x = rot[(r, c)];
        }
    }
    Ok(Alignment {
        aligned,
        rotation,
        translation: t.into(),
        rms: (sum_sq / n).sqrt(),
        max,
    })
}

/// Relative residual accepted when verifying an SVD (`64 ε`).
const SVD_CHECK: f64 = 64.0 * f64::EPSILON;

/// `H = U Σ Vᵀ` with `Σ` descending, verified; returns `(U, V)`.
fn svd3(h: &Matrix3<f64>) -> Result<(Matrix3<f64>, Matrix3<f64>), AlignError> {
    if let Some((u, s, v)) = svd3_nalgebra(h) {
        if svd_is_valid(h, &u, &s, &v) {
            return Ok((u, v));
        }
    }
    match svd3_faer(h) {
        Some((u, s, v)) if svd_is_valid(h, &u, &s, &v) => Ok((u, v)),
        _ => Err(AlignError::SvdFailed),
    }
}

type Svd3 = (Matrix3<f64>, Vector3<f64>, Matrix3<f64>);

fn svd3_nalgebra(h: &Matrix3<f64>) -> Option<Svd3> {
    let svd = h.try_svd(true, true, 5.0 * f64::EPSILON, 10_000)?;
    Some((svd.u?, svd.singular_values, svd.v_t?.transpose()))
}

fn svd3_faer(h: &Matrix3<f64>) -> Option<Svd3> {
    let m = faer::Mat::<f64>::from_fn(3, 3, |i, j| h[(i, j)]);
    let svd = m.svd().ok()?;
    let (u, v, s) = (svd.U(), svd.V(), svd.S().column_vector());
    Some((
        Matrix3::from_fn(|i, j| u[(i, j)]),
        Vector3::from_fn(|i, _| s[i]),
        Matrix3::from_fn(|i, j| v[(i, j)]),
    ))
}

fn svd_is_valid(h: &Matrix3<f64>, u: &Matrix3<f64>, s: &Vector3<f64>, v: &Matrix3<f64>) -> bool {
    let id = Matrix3::identity();
    let scale = h.norm();
    let residual = (u * Matrix3::from_diagonal(s) * v.transpose() - h).norm();
    s[0] >= s[1]
        && s[1] >= s[2]
        && s[2] >= 0.0
        && (u.transpose() * u - id).norm() <= SVD_CHECK
        && (v.transpose() * v - id).norm() <= SVD_CHECK
        && residual <= SVD_CHECK * scale
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Quaternion, UnitQuaternion};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random_cloud(rng: &mut ChaCha8Rng, n: usize) -> Vec<[f64; 3]> {
        (0..n)
            .map(|_| [0.0; 3].map(|_| rng.gen_range(-1.0..1.0)))
            .collect()
    }

    fn random_rotation(rng: &mut ChaCha8Rng) -> UnitQuaternion<f64> {
        let q = Quaternion::new(
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
        );
        UnitQuaternion::from_quaternion(q)
    }

    fn moved(pts: &[[f64; 3]], q: &UnitQuaternion<f64>, t: Vector3<f64>) -> Vec<[f64; 3]> {
        pts.iter()
            .map(|p| (q * Vector3::from(*p) + t).into())
            .collect()
    }

    /// Standard normal by Box–Muller.
    fn gauss(rng: &mut ChaCha8Rng) -> f64 {
        let u1: f64 = 1.0 - rng.gen::<f64>();
        let u2: f64 = rng.gen();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }

    fn det(r: &[[f64; 3]; 3]) -> f64 {
        Matrix3::from_fn(|i, j| r[i][j]).determinant()
    }

    #[test]
    fn recovers_a_random_rigid_motion() {
        let mut rng = ChaCha8Rng::seed_from_u64(42);
        for n in [3usize, 10, 1000] {
            for _ in 0..20 {
                let a = random_cloud(&mut rng, n);
                let q = random_rotation(&mut rng);
                let t = Vector3::new(3.0, -7.0, 0.5) * rng.gen_range(0.0..10.0);
                let b = moved(&a, &q, t);
                let al = kabsch_align(&a, &b).unwrap();
                assert!(al.rms < 1e-12, "n = {n}: rms {}", al.rms);
                assert!(al.max < 1e-12);
                assert!((det(&al.rotation) - 1.0).abs() < 1e-12);
                // R is the inverse of q
                let qinv = q.inverse().to_rotation_matrix();
                for r in 0..3 {
                    for c in 0..3 {
                        assert!((al.rotation[r][c] - qinv[(r, c)]).abs() < 1e-10);
                    }
                }
            }
        }
    }

    #[test]
    fn planar_and_collinear_sets_align() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let planar: Vec<[f64; 3]> = (0..50)
            .map(|_| [rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0), 0.0])
            .collect();
        let line: Vec<[f64; 3]> = (0..20).map(|i| [i as f64, 2.0 * i as f64, -1.0]).collect();
        for a in [planar, line] {
            let q = random_rotation(&mut rng);
            let b = moved(&a, &q, Vector3::new(1.0, 2.0, 3.0));
            let al = kabsch_align(&a, &b).unwrap();
            assert!(al.rms < 1e-12, "rms {}", al.rms);
            assert!((det(&al.rotation) - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn a_mirror_image_is_not_aligned() {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let a = random_cloud(&mut rng, 500);
        let mirror: Vec<[f64; 3]> = a.iter().map(|p| [-p[0], p[1], p[2]]).collect();
        let q = random_rotation(&mut rng);
        let b = moved(&mirror, &q, Vector3::new(0.3, 0.1, -2.0));
        let al = kabsch_align(&a, &b).unwrap();
        assert!((det(&al.rotation) - 1.0).abs() < 1e-12);
        // best proper fit of a mirrored cube cloud: residual ~ its thinnest
        // extent, far from zero (cloud RMS radius is 1)
        assert!(al.rms > 0.5, "rms {}", al.rms);
    }

    #[test]
    fn noise_level_is_recovered() {
        let mut rng = ChaCha8Rng::seed_from_u64(1234);
        let n = 5000;
        let sigma = 1e-3;
        let a = random_cloud(&mut rng, n);
        let q = random_rotation(&mut rng);
        let mut b = moved(&a, &q, Vector3::new(-1.0, 4.0, 2.0));
        for p in &mut b {
            for c in p.iter_mut() {
                *c += sigma * gauss(&mut rng);
            }
        }
        let al = kabsch_align(&a, &b).unwrap();
        // E|noise|² = 3σ² per point (6 of 3n degrees of freedom fitted away)
        let expected = sigma * (3.0f64 * (1.0 - 2.0 / n as f64)).sqrt();
        assert!(
            (al.rms / expected - 1.0).abs() < 0.02,
            "rms {} vs {}",
            al.rms,
            expected
        );
        assert!(al.max > al.rms && al.max < 8.0 * sigma);
    }

    #[test]
    fn both_svd_paths_agree_and_verify() {
        let mut rng = ChaCha8Rng::seed_from_u64(77);
        // includes the rank-2 covariance nalgebra's general SVD gets wrong
        let mut cases = vec![Matrix3::new(
            0.3, -0.2, 0.1, 0.25, 0.4, -0.3, 0.55, 0.2, -0.2,
        )];
        for _ in 0..200 {
            cases.push(Matrix3::from_fn(|_, _| rng.gen_range(-1.0..1.0)));
            let a = random_cloud(&mut rng, 3);
            let mut h = Matrix3::zeros();
            for p in &a {
                let q = Vector3::from(*p);
                h += q * (q + Vector3::new(0.1, 0.0, 0.0)).transpose();
            }
            cases.push(h);
        }
        for h in cases {
            let (u, s, v) = svd3_nalgebra(&h).unwrap();
            assert!(svd_is_valid(&h, &u, &s, &v), "nalgebra Matrix3 SVD of {h}");
            let (uf, sf, vf) = svd3_faer(&h).unwrap();
            assert!(svd_is_valid(&h, &uf, &sf, &vf), "faer SVD of {h}");
            assert!((s - sf).norm() <= 1e-13 * h.norm());
        }
    }

    #[test]
    fn many_random_motions_at_machine_precision() {
        // isotropic clouds (near-equal singular values) and thin slabs
        let mut rng = ChaCha8Rng::seed_from_u64(2024);
        let mut worst = 0.0f64;
        for k in 0..500 {
            let n = 3 + k % 40;
            let thin = if k % 3 == 0 { 1e-6 } else { 1.0 };
            let a: Vec<[f64; 3]> = random_cloud(&mut rng, n)
                .into_iter()
                .map(|p| [p[0], p[1], thin * p[2]])
                .collect();
            let q = random_rotation(&mut rng);
            let b = moved(&a, &q, Vector3::new(1.0, -1.0, 2.0));
            worst = worst.max(kabsch_align(&a, &b).unwrap().rms);
        }
        assert!(worst < 1e-12, "worst rms {worst}");
    }

    #[test]
    fn rejects_bad_input() {
        let a = [[0.0; 3]; 2];
        assert_eq!(
            kabsch_align(&a, &a[..1]),
            Err(AlignError::LengthMismatch { a: 2, b: 1 })
        );
        assert_eq!(kabsch_align(&[], &[]), Err(AlignError::Empty));
        let bad = [[0.0, f64::NAN, 0.0], [1.0; 3]];
        assert_eq!(kabsch_align(&a, &bad), Err(AlignError::NonFinite(0)));
    }
}

//! Projection of a flat patch onto a sphere: the inverse azimuthal-equidistant
//! map (docs/design.md §3, "embeddings of a flat patch").
//!
//! Lives here: [`Sphere`]. Not an isometry (a sphere has no flat piece):
//! lengths along rays from the tangent point are kept, lengths across them
//! shrink by `sin(ρ/R)/(ρ/R)`.

use super::{EmbedError, Embedding};

/// Inverse azimuthal-equidistant projection onto a sphere of radius `R`.
///
/// The sphere touches the plane `z = 0` at the tangent point
/// `c = (c_x, c_y, 0)` (the image of the flat point `centre`), its centre is
/// `(c_x, c_y, R)`. A flat point `p` at distance `ρ = |p − centre|` goes to
/// the point at geodesic distance `ρ` from the tangent point along the great
/// circle in direction `p̂ = (p − centre)/ρ`:
///
/// `X(p) = (c + R sin(ρ/R) p̂, R (1 − cos(ρ/R)))`.
///
/// Metric: `JᵀJ = p̂p̂ᵀ + (sin k / k)² (I − p̂p̂ᵀ)`, `k = ρ/R` — radial
/// lengths exact, tangential ones compressed.
///
/// * `radius` `R` (length, > 0);
/// * `centre` (flat coordinates, lengths): the point mapped to the tangent
///   point.
///
/// Domain: injective for `ρ < π R` (the disc of flat radius `πR` covers the
/// sphere once; `ρ = πR` is the antipode, where `J` is singular).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    radius: f64,
    centre: [f64; 2],
}

/// Below these `k` the series replace the direct formulas.
const SINC_SERIES_BELOW: f64 = 1e-3;
const RADIAL_SERIES_BELOW: f64 = 0.1;

/// `sin k / k`, with its series near 0.
fn sinc(k: f64) -> f64 {
    if k.abs() < SINC_SERIES_BELOW {
        sinc_series(k)
    } else {
        k.sin() / k
    }
}

/// `1 − k²/6 + k⁴/120`; truncation `k⁶/5040` ≈ 2e-22 at the switch.
fn sinc_series(k: f64) -> f64 {
    let k2 = k * k;
    1.0 - k2 / 6.0 + k2 * k2 / 120.0
}

/// `(cos k − sin k / k)/k²`, with its series near 0 (limit −1/3).
fn radial_correction(k: f64) -> f64 {
    if k.abs() < RADIAL_SERIES_BELOW {
        radial_correction_series(k)
    } else {
        (k.cos() - k.sin() / k) / (k * k)
    }
}

/// `Σ_{n≥1} (−1)ⁿ 2n k^{2n−2}/(2n+1)!` to `n = 5`; truncation ≈ 2e-19 at
/// the switch `k = 0.1`, where the direct formula loses about `ε/k²`.
fn radial_correction_series(k: f64) -> f64 {
    let k2 = k * k;
    -1.0 / 3.0 + k2 * (1.0 / 30.0 + k2 * (-1.0 / 840.0 + k2 * (1.0 / 45360.0 - k2 / 3991680.0)))
}

impl Sphere {
    /// Sphere of radius `radius` (length, > 0) touching the plane at the
    /// image of flat point `centre`.
    pub fn new(radius: f64, centre: [f64; 2]) -> Result<Self, EmbedError> {
        let radius = EmbedError::check_length("sphere radius R", radius)?;
        let centre = EmbedError::check_finite("projection centre", centre)?;
        Ok(Self { radius, centre })
    }

    /// Radius `R`.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Flat point mapped to the tangent point.
    pub fn centre(&self) -> [f64; 2] {
        self.centre
    }

    /// Centre of the sphere in ℝ³, `(c_x, c_y, R)`.
    pub fn sphere_centre(&self) -> [f64; 3] {
        [self.centre[0], self.centre[1], self.radius]
    }

    /// Largest flat distance from `centre` the map is injective below, `πR`.
    pub fn max_flat_radius(&self) -> f64 {
        std::f64::consts::PI * self.radius
    }
}

impl Embedding for Sphere {
    fn map(&self, p: [f64; 2]) -> [f64; 3] {
        let (dx, dy) = (p[0] - self.centre[0], p[1] - self.centre[1]);
        let r = self.radius;
        let k = dx.hypot(dy) / r;
        // R sin(k) p̂ = sinc(k) (p − centre); R(1 − cos k) = 2R sin²(k/2)
        let s = sinc(k);
        let h = (0.5 * k).sin();
        [
            self.centre[0] + s * dx,
            self.centre[1] + s * dy,
            2.0 * r * h * h,
        ]
    }

    fn jacobian(&self, p: [f64; 2]) -> [[f64; 2]; 3] {
        let d = [p[0] - self.centre[0], p[1] - self.centre[1]];
        let r = self.radius;
        let k = d[0].hypot(d[1]) / r;
        let s = sinc(k);
        // top: sinc I + (cos k − sinc) p̂p̂ᵀ; bottom: sin k p̂ᵀ = (sinc/R) dᵀ
        let c = radial_correction(k) / (r * r);
        [
            [s + c * d[0] * d[0], c * d[0] * d[1]],
            [c * d[1] * d[0], s + c * d[1] * d[1]],
            [s * d[0] / r, s * d[1] / r],
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::embed::test_util::{dist, fd_jacobian, max_diff};
    use crate::embed::{embed, metric};
    use crate::mesh::rhombus;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn points_lie_on_the_sphere() {
        let lm = rhombus(16, 0.1).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut worst = 0.0f64;
        for &r in &[0.5, 1.0, 10.0] {
            let sph = Sphere::new(r, [0.8, 0.7]).unwrap();
            let c = sph.sphere_centre();
            for x in embed(&lm, &sph) {
                worst = worst.max((dist(x, c) - r).abs() / r);
            }
            for _ in 0..5000 {
                let p = [
                    rng.gen_range(-3.0..3.0) * r + 0.8,
                    rng.gen_range(-3.0..3.0) * r + 0.7,
                ];
                worst = worst.max((dist(sph.map(p), c) - r).abs() / r);
            }
        }
        assert!(worst < 1e-15, "|X − c| − R = {worst:e} R");
        // the tangent point
        let sph = Sphere::new(2.0, [0.8, 0.7]).unwrap();
        assert_eq!(sph.map([0.8, 0.7]), [0.8, 0.7, 0.0]);
    }

    #[test]
    fn geodesic_distance_from_tangent_point_is_flat_distance() {
        let sph = Sphere::new(1.5, [0.0, 0.0]).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let c = sph.sphere_centre();
        for _ in 0..2000 {
            let p: [f64; 2] = [rng.gen_range(-4.0..4.0), rng.gen_range(-4.0..4.0)];
            let rho = p[0].hypot(p[1]);
            if rho >= sph.max_flat_radius() {
                continue;
            }
            let x = sph.map(p);
            let (a, b) = ([0.0, 0.0, -1.5], [x[0] - c[0], x[1] - c[1], x[2] - c[2]]);
            let cos = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / (1.5 * 1.5);
            let sin = (a[1] * b[2] - a[2] * b[1])
                .hypot(a[2] * b[0] - a[0] * b[2])
                .hypot(a[0] * b[1] - a[1] * b[0])
                / (1.5 * 1.5);
            let geodesic = 1.5 * sin.atan2(cos);
            assert!((geodesic - rho).abs() < 1e-13, "{geodesic} vs {rho}");
        }
    }

    #[test]
    fn jacobian_matches_fd_and_metric_formula() {
        let sph = Sphere::new(0.7, [0.1, -0.2]).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let (mut worst_fd, mut worst_g) = (0.0f64, 0.0f64);
        for i in 0..4000 {
            // include points very near the tangent point (series branch)
            let scale = if i % 4 == 0 { 1e-4 } else { 1.5 };
            let p = [
                0.1 + rng.gen_range(-scale..scale),
                -0.2 + rng.gen_range(-scale..scale),
            ];
            let j = sph.jacobian(p);
            worst_fd = worst_fd.max(max_diff(&j, &fd_jacobian(&sph, p, 1e-6)));
            let d = [p[0] - 0.1, p[1] + 0.2];
            let rho = d[0].hypot(d[1]);
            let s = sinc(rho / 0.7);
            let g = metric(&j);
            for a in 0..2 {
                for b in 0..2 {
                    let pp = d[a] * d[b] / (rho * rho);
                    let id = if a == b { 1.0 } else { 0.0 };
                    let expect = pp + s * s * (id - pp);
                    worst_g = worst_g.max((g[a][b] - expect).abs());
                }
            }
        }
        // truncation h²/(6R²) ≈ 3e-13, round-off ~ 1e-16/1e-6
        assert!(worst_fd < 1e-9, "FD Jacobian error {worst_fd:e}");
        assert!(worst_g < 1e-14, "metric error {worst_g:e}");
    }

    #[test]
    fn series_branches_are_continuous() {
        // at each switch the series equals the direct formula (to the
        // direct formula's round-off, ~ε and ~ε/k² respectively)
        let k = SINC_SERIES_BELOW;
        assert!((sinc_series(k) - k.sin() / k).abs() < 1e-15);
        let k = RADIAL_SERIES_BELOW;
        let direct = (k.cos() - k.sin() / k) / (k * k);
        assert!((radial_correction_series(k) - direct).abs() < 1e-13);
        assert_eq!(sinc(0.0), 1.0);
        assert_eq!(radial_correction(0.0), -1.0 / 3.0);
    }

    #[test]
    fn bad_parameters_rejected() {
        assert!(Sphere::new(0.0, [0.0, 0.0]).is_err());
        assert!(Sphere::new(f64::NAN, [0.0, 0.0]).is_err());
        assert!(Sphere::new(1.0, [f64::INFINITY, 0.0]).is_err());
    }
}

//! The helix embedding: the flat lattice rotated by `φ` and wrapped on a
//! circular cylinder of radius `r` (docs/design.md §3, "embeddings of a flat patch").
//!
//! Lives here: [`Cylinder`]. Every lattice line (reference direction `α`)
//! becomes a helix of pitch angle `α + φ` against the circumferential
//! direction, with normal curvature `cos²(α + φ)/r`. The map is an isometry:
//! all springs keep their length up to the chord shortening of the helix,
//! `|ΔX|² = 4r² sin²(Δu/2r) + Δv²`.

use super::{EmbedError, Embedding};

/// Helix embedding: rotate by `φ`, then wrap on a cylinder of radius `r`.
///
/// Development coordinates `(u, v) = R(φ)(x, y) = (x cos φ − y sin φ,
/// x sin φ + y cos φ)`, then
///
/// `X(u, v) = (r sin(u/r), v, r (1 − cos(u/r)))`.
///
/// The cylinder axis is the line `{(0, s, r) : s ∈ ℝ}`, parallel to `e_y`;
/// the surface touches the plane `z = 0` along the generator `u = 0` through
/// the origin, where the circumferential direction is `e_x`. So at `φ = 0` the
/// reference `x`-lines (lattice direction `D0`) become circles and the
/// `y`-direction stays straight.
///
/// * `radius` `r` (length, > 0);
/// * `angle` `φ` (radians): angle from the circumferential direction to the
///   reference `x`-axis.
///
/// Domain: injective while the patch spans `|u| < π r` (less than one full
/// turn); beyond that layers coincide (a periodic patch can be closed exactly
/// by choosing `2π r` equal to its period along `u`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cylinder {
    radius: f64,
    angle: f64,
}

impl Cylinder {
    /// Cylinder of radius `radius` (length, > 0) with the lattice rotated by
    /// `angle` (radians, finite).
    pub fn new(radius: f64, angle: f64) -> Result<Self, EmbedError> {
        let radius = EmbedError::check_length("cylinder radius r", radius)?;
        let [angle] = EmbedError::check_finite("lattice angle φ", [angle])?;
        Ok(Self { radius, angle })
    }

    /// Radius `r`.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Lattice angle `φ` (radians).
    pub fn angle(&self) -> f64 {
        self.angle
    }

    /// Development coordinates `(u, v) = R(φ) p`.
    pub fn development(&self, p: [f64; 2]) -> [f64; 2] {
        let (s, c) = self.angle.sin_cos();
        [c * p[0] - s * p[1], s * p[0] + c * p[1]]
    }

    /// Normal curvature `cos²ψ / r` of a line at angle `ψ` (radians) from the
    /// circumferential direction (`ψ = α + φ` for reference direction `α`).
    pub fn normal_curvature(&self, psi: f64) -> f64 {
        psi.cos().powi(2) / self.radius
    }
}

impl Embedding for Cylinder {
    fn map(&self, p: [f64; 2]) -> [f64; 3] {
        let [u, v] = self.development(p);
        let r = self.radius;
        // r (1 − cos θ) = 2 r sin²(θ/2), without cancellation at small θ
        let h = (0.5 * u / r).sin();
        [r * (u / r).sin(), v, 2.0 * r * h * h]
    }

    fn jacobian(&self, p: [f64; 2]) -> [[f64; 2]; 3] {
        let [u, _] = self.development(p);
        let (sp, cp) = self.angle.sin_cos();
        let (s, c) = (u / self.radius).sin_cos();
        // ∂X/∂u = (cos, 0, sin), ∂X/∂v = e_y; ∂(u,v)/∂(x,y) = R(φ)
        [[c * cp, -c * sp], [sp, cp], [s * cp, -s * sp]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::embed::test_util::{dist, fd_jacobian, isometry_defect, max_diff};
    use crate::embed::{embed, metric};
    use crate::mesh::{triangle_patch, LineDirection};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use std::f64::consts::PI;

    fn turning_angle(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> f64 {
        let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let v = [c[0] - b[0], c[1] - b[1], c[2] - b[2]];
        let cr = [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ];
        let n = (cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]).sqrt();
        n.atan2(u[0] * v[0] + u[1] * v[1] + u[2] * v[2])
    }

    /// Exact turning angle between consecutive chords of a helix sampled at
    /// development spacing `h`, pitch angle `ψ`, radius `r`.
    fn helix_turn(h: f64, psi: f64, r: f64) -> f64 {
        let beta = h * psi.cos() / r;
        let a = (r * beta.sin()).powi(2) + (h * psi.sin()).powi(2);
        let c = (r * (1.0 - beta.cos())).powi(2);
        ((a - c) / (a + c)).acos()
    }

    fn direction_angle(d: LineDirection) -> f64 {
        match d {
            LineDirection::D0 => 0.0,
            LineDirection::D60 => PI / 3.0,
            LineDirection::D120 => 2.0 * PI / 3.0,
        }
    }

    #[test]
    fn isometric_and_jacobian_matches_fd() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut worst_iso = 0.0f64;
        let mut worst_fd = 0.0f64;
        for &(r, phi) in &[(1.0, 0.0), (0.3, 0.4), (5.0, -1.1), (2.0, PI / 6.0)] {
            let cyl = Cylinder::new(r, phi).unwrap();
            for _ in 0..2000 {
                let p = [rng.gen_range(-2.0..2.0) * r, rng.gen_range(-3.0..3.0)];
                let j = cyl.jacobian(p);
                worst_iso = worst_iso.max(isometry_defect(&j));
                let h = 1e-5 * r;
                worst_fd = worst_fd.max(max_diff(&j, &fd_jacobian(&cyl, p, h)));
            }
        }
        assert!(worst_iso < 1e-14, "JᵀJ − I = {worst_iso:e}");
        // truncation h²/(6r²) ≤ 1.7e-11, round-off ~ 1e-16·6/(3e-6)
        assert!(worst_fd < 1e-9, "FD Jacobian error {worst_fd:e}");
    }

    #[test]
    fn edges_are_exact_helix_chords() {
        let r0 = 0.1;
        let lm = triangle_patch(12, r0).unwrap();
        for &(r, phi) in &[(0.5, 0.0), (0.5, 0.37), (0.25, -0.9)] {
            let cyl = Cylinder::new(r, phi).unwrap();
            let x = embed(&lm, &cyl);
            let mut worst = 0.0f64;
            for (e, &[a, b]) in lm.mesh.edges().iter().enumerate() {
                let [pa, pb] = lm.rest.edge_reference[e];
                let (ua, ub) = (cyl.development(pa), cyl.development(pb));
                let (du, dv) = (ub[0] - ua[0], ub[1] - ua[1]);
                let chord = (4.0 * r * r * (du / (2.0 * r)).sin().powi(2) + dv * dv).sqrt();
                let l = dist(x[a], x[b]);
                worst = worst.max((l - chord).abs());
                assert!(l <= r0 + 1e-15);
                // chord shortening bounded by the circle's: (r0/r)²/24 relative
                assert!(l >= r0 * (1.0 - (r0 / r).powi(2) / 24.0) - 1e-15);
            }
            assert!(worst < 1e-15, "edge vs chord {worst:e}");
        }
    }

    #[test]
    fn wrap_direction_triplets_turn_by_r0_over_r() {
        // φ = 0: D0 lines are circles sampled at arc length r0, so the
        // turning angle π − θ is the central angle r0/r exactly.
        let r0 = 0.05;
        let lm = triangle_patch(20, r0).unwrap();
        for &r in &[0.2, 0.5, 2.0] {
            let cyl = Cylinder::new(r, 0.0).unwrap();
            let x = embed(&lm, &cyl);
            let mut n = 0;
            for (t, &[a, b, c]) in lm.triplets.iter().enumerate() {
                let turn = turning_angle(x[a], x[b], x[c]);
                let psi = direction_angle(lm.triplet_direction[t]);
                if lm.triplet_direction[t] == LineDirection::D0 {
                    assert!((turn - r0 / r).abs() < 1e-12, "{turn} vs {}", r0 / r);
                    n += 1;
                }
                // every line: exact helix value; asymptotically κ h to O(h³)
                assert!((turn - helix_turn(r0, psi, r)).abs() < 1e-12);
                let kh = cyl.normal_curvature(psi) * r0;
                // measured coefficient: max over ψ of |turn − κh|/(h/r)³ ≈ 0.0124
                assert!((turn - kh).abs() <= (r0 / r).powi(3) / 64.0, "{turn} {kh}");
            }
            assert!(n > 0);
        }
    }

    #[test]
    fn rotated_lattice_lines_are_helices() {
        // φ ≠ 0: every line has the exact helix turning angle of pitch α + φ,
        // and all three directions bend (none is a straight generator).
        let r0 = 0.05;
        let lm = triangle_patch(10, r0).unwrap();
        let (r, phi) = (0.3, 0.2);
        let cyl = Cylinder::new(r, phi).unwrap();
        let x = embed(&lm, &cyl);
        for (t, &[a, b, c]) in lm.triplets.iter().enumerate() {
            let psi = direction_angle(lm.triplet_direction[t]) + phi;
            let turn = turning_angle(x[a], x[b], x[c]);
            assert!((turn - helix_turn(r0, psi, r)).abs() < 1e-12);
            assert!(turn > 1e-3);
        }
        // metric is the identity on the whole patch
        for p in &lm.reference {
            let g = metric(&cyl.jacobian(*p));
            assert!((g[0][0] - 1.0).abs() < 1e-15 && g[0][1].abs() < 1e-15);
        }
    }

    #[test]
    fn bad_parameters_rejected() {
        assert!(Cylinder::new(0.0, 0.0).is_err());
        assert!(Cylinder::new(-1.0, 0.0).is_err());
        assert!(Cylinder::new(f64::INFINITY, 0.0).is_err());
        assert!(Cylinder::new(1.0, f64::NAN).is_err());
    }
}

//! The saddle embedding: the graph `z = ((x − c_x)² − (y − c_y)²)/(2R)`
//! (docs/design.md §3, "embeddings of a flat patch").
//!
//! Lives here: [`Saddle`]. Principal curvatures `±1/R` at the centre
//! (Gaussian curvature `−1/R²` there); not an isometry.

use super::{EmbedError, Embedding};

/// Saddle graph `X(x, y) = (x, y, ((x − c_x)² − (y − c_y)²)/(2R))`.
///
/// At the centre `c` the principal directions are `e_x` (curvature `+1/R`,
/// with normal `+e_z`) and `e_y` (`−1/R`); elsewhere the Gaussian curvature
/// is `K = −R⁻²/(1 + |p − c|²/R²)²`. Metric `JᵀJ = I + ∇z ∇zᵀ`.
///
/// * `radius` `R` (length, > 0);
/// * `centre` `c` (flat coordinates, lengths).
///
/// Domain: all of ℝ² (a graph, always injective).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Saddle {
    radius: f64,
    centre: [f64; 2],
}

impl Saddle {
    /// Saddle of principal radii `±radius` (length, > 0) at flat point `centre`.
    pub fn new(radius: f64, centre: [f64; 2]) -> Result<Self, EmbedError> {
        let radius = EmbedError::check_length("saddle radius R", radius)?;
        let centre = EmbedError::check_finite("saddle centre", centre)?;
        Ok(Self { radius, centre })
    }

    /// Radius `R` (principal curvatures `±1/R` at the centre).
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Centre `c` (flat coordinates).
    pub fn centre(&self) -> [f64; 2] {
        self.centre
    }

    /// Gaussian curvature of the surface at flat point `p` (1/length²).
    pub fn gaussian_curvature(&self, p: [f64; 2]) -> f64 {
        let (dx, dy) = (p[0] - self.centre[0], p[1] - self.centre[1]);
        let r2 = self.radius * self.radius;
        -1.0 / (r2 * (1.0 + (dx * dx + dy * dy) / r2).powi(2))
    }
}

impl Embedding for Saddle {
    fn map(&self, p: [f64; 2]) -> [f64; 3] {
        let (dx, dy) = (p[0] - self.centre[0], p[1] - self.centre[1]);
        [p[0], p[1], (dx * dx - dy * dy) / (2.0 * self.radius)]
    }

    fn jacobian(&self, p: [f64; 2]) -> [[f64; 2]; 3] {
        let (dx, dy) = (p[0] - self.centre[0], p[1] - self.centre[1]);
        [
            [1.0, 0.0],
            [0.0, 1.0],
            [dx / self.radius, -dy / self.radius],
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::embed::embed;
    use crate::embed::test_util::{fd_jacobian, max_diff};
    use crate::mesh::triangle_patch;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn points_lie_on_the_graph() {
        let lm = triangle_patch(15, 0.1).unwrap();
        let sad = Saddle::new(0.8, [0.75, 0.4]).unwrap();
        for (x, p) in embed(&lm, &sad).iter().zip(&lm.reference) {
            assert_eq!([x[0], x[1]], *p);
            let (dx, dy) = (p[0] - 0.75, p[1] - 0.4);
            assert_eq!(x[2], (dx * dx - dy * dy) / (2.0 * 0.8));
        }
        assert_eq!(sad.map([0.75, 0.4]), [0.75, 0.4, 0.0]);
    }

    /// Gaussian curvature from the Jacobian (first fundamental form) and
    /// central differences of it (second fundamental form).
    fn curvature_from_jacobian(e: &Saddle, p: [f64; 2], h: f64) -> f64 {
        let j = e.jacobian(p);
        let (xu, xv) = ([j[0][0], j[1][0], j[2][0]], [j[0][1], j[1][1], j[2][1]]);
        let n = [
            xu[1] * xv[2] - xu[2] * xv[1],
            xu[2] * xv[0] - xu[0] * xv[2],
            xu[0] * xv[1] - xu[1] * xv[0],
        ];
        let nn = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let col = |p: [f64; 2], c: usize| {
            let j = e.jacobian(p);
            [j[0][c], j[1][c], j[2][c]]
        };
        let d2 = |a: usize, b: usize| {
            let (mut pp, mut pm) = (p, p);
            pp[b] += h;
            pm[b] -= h;
            let (cp, cm) = (col(pp, a), col(pm, a));
            dot([cp[0] - cm[0], cp[1] - cm[1], cp[2] - cm[2]], n) / (2.0 * h * nn)
        };
        let (l, m, nq) = (d2(0, 0), d2(0, 1), d2(1, 1));
        let (ee, ff, gg) = (dot(xu, xu), dot(xu, xv), dot(xv, xv));
        (l * nq - m * m) / (ee * gg - ff * ff)
    }

    #[test]
    fn jacobian_and_curvature() {
        let sad = Saddle::new(0.5, [0.2, -0.1]).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(13);
        let (mut worst_fd, mut worst_k) = (0.0f64, 0.0f64);
        for _ in 0..2000 {
            let p = [rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0)];
            worst_fd = worst_fd.max(max_diff(&sad.jacobian(p), &fd_jacobian(&sad, p, 1e-5)));
            let k = curvature_from_jacobian(&sad, p, 1e-5);
            let rel = (k - sad.gaussian_curvature(p)).abs() * 0.25;
            worst_k = worst_k.max(rel);
        }
        // the map is quadratic: central differences are exact up to round-off
        assert!(worst_fd < 1e-10, "FD Jacobian error {worst_fd:e}");
        assert!(worst_k < 1e-9, "K error {worst_k:e} R⁻²");
        // at the centre: K = −1/R² exactly
        let k0 = curvature_from_jacobian(&sad, [0.2, -0.1], 1e-3);
        assert!((k0 + 4.0).abs() < 1e-12, "K(c) = {k0}");
    }

    #[test]
    fn bad_parameters_rejected() {
        assert!(Saddle::new(0.0, [0.0, 0.0]).is_err());
        assert!(Saddle::new(1.0, [0.0, f64::NAN]).is_err());
    }
}

//! The standard twisted annulus: a smooth but stretched Möbius band, the
//! second start shape of `reference/sadowsky.md` ("What to expect").
//!
//! Lives here: [`TwistedAnnulus`]. Unlike [`super::SadowskyBand`] it is not
//! an isometry, so springs start strained (by up to about `w/(2R)`).

use super::{EmbedError, Embedding};
use crate::mesh::{LatticeKind, LatticeMesh};
use std::f64::consts::PI;

/// Twisted annulus with a half twist (a Möbius band):
///
/// `X = ((R + v cos(u/2)) cos u, (R + v cos(u/2)) sin u, v sin(u/2))`,
/// `u = 2π x / L`, `v = y`.
///
/// The centreline `y = 0` is the circle of radius `R` in the plane `z = 0`;
/// the ruling `∂X/∂y = (cos(u/2) cos u, cos(u/2) sin u, sin(u/2))` is a unit
/// vector turning by `π` along it. Closure: `X(x + L, y) = X(x, −y)`.
///
/// Metric (orthogonal): `|∂X/∂x|² = (2π/L)² ((R + y cos(u/2))² + y²/4)`,
/// `∂X/∂x · ∂X/∂y = 0`, `|∂X/∂y| = 1`. With `R = L/2π` the centreline keeps
/// its length and the edges `y = ±w/2` are stretched by up to
/// `√((1 + w/2R)² + (w/4R)²)`, i.e. about `π/a` at aspect ratio `a`.
///
/// * `length` `L` (length, > 0): period in `x`;
/// * `radius` `R` (length, > 0): centreline radius.
///
/// Domain: `x ∈ ℝ` (periodic up to the glide), `|y| < R` (at `|y| = R` the
/// band reaches the axis).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwistedAnnulus {
    length: f64,
    radius: f64,
}

impl TwistedAnnulus {
    /// Twisted annulus of period `length` (> 0) and centreline radius
    /// `radius` (> 0).
    pub fn new(length: f64, radius: f64) -> Result<Self, EmbedError> {
        let length = EmbedError::check_length("strip length L", length)?;
        let radius = EmbedError::check_length("centreline radius R", radius)?;
        Ok(Self { length, radius })
    }

    /// The standard start: `R = L/2π`, so the centreline is at rest length.
    pub fn with_unstretched_centreline(length: f64) -> Result<Self, EmbedError> {
        Self::new(length, length / (2.0 * PI))
    }

    /// Standard twisted annulus (`R = L/2π`) for a Möbius lattice mesh,
    /// `L` = `grid.length`.
    pub fn for_mesh(mesh: &LatticeMesh) -> Result<Self, EmbedError> {
        match (mesh.kind, mesh.grid) {
            (LatticeKind::Mobius { .. }, Some(g)) => Self::with_unstretched_centreline(g.length),
            _ => Err(EmbedError::NotMobius(mesh.kind.name())),
        }
    }

    /// Period `L`.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Centreline radius `R`.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Stretch `|∂X/∂x|` at flat point `p` (1 on the centreline when
    /// `R = L/2π`).
    pub fn stretch(&self, p: [f64; 2]) -> f64 {
        let u = 2.0 * PI * p[0] / self.length;
        let v = p[1];
        2.0 * PI / self.length * (self.radius + v * (0.5 * u).cos()).hypot(0.5 * v)
    }
}

impl Embedding for TwistedAnnulus {
    fn map(&self, p: [f64; 2]) -> [f64; 3] {
        let u = 2.0 * PI * p[0] / self.length;
        let v = p[1];
        let (su, cu) = u.sin_cos();
        let (sh, ch) = (0.5 * u).sin_cos();
        let rho = self.radius + v * ch;
        [rho * cu, rho * su, v * sh]
    }

    fn jacobian(&self, p: [f64; 2]) -> [[f64; 2]; 3] {
        let k = 2.0 * PI / self.length;
        let u = k * p[0];
        let v = p[1];
        let (su, cu) = u.sin_cos();
        let (sh, ch) = (0.5 * u).sin_cos();
        let rho = self.radius + v * ch;
        // ∂X/∂u, then ∂X/∂x = k ∂X/∂u
        let xu = [
            -0.5 * v * sh * cu - rho * su,
            -0.5 * v * sh * su + rho * cu,
            0.5 * v * ch,
        ];
        let xv = [ch * cu, ch * su, sh];
        [[k * xu[0], xv[0]], [k * xu[1], xv[1]], [k * xu[2], xv[2]]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::embed::test_util::{fd_jacobian, max_abs3, max_diff};
    use crate::embed::{embed, metric};
    use crate::mesh::{annulus, mobius, StripSize};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn col(j: &[[f64; 2]; 3], c: usize) -> [f64; 3] {
        [j[0][c], j[1][c], j[2][c]]
    }

    #[test]
    fn closure_is_the_mobius_glide() {
        for &(l, r) in &[(2.0 * PI * 4.0, 4.0), (10.0, 1.3), (3.0, 3.0 / (2.0 * PI))] {
            let ta = TwistedAnnulus::new(l, r).unwrap();
            let (mut wx, mut wj) = (0.0f64, 0.0f64);
            for i in 0..=200 {
                let t = -0.5 + i as f64 / 200.0;
                wx = wx.max(max_abs3(ta.map([l, t]), ta.map([0.0, -t])));
                let (ja, jb) = (ta.jacobian([l, t]), ta.jacobian([0.0, -t]));
                let (a0, b0, a1, b1) = (col(&ja, 0), col(&jb, 0), col(&ja, 1), col(&jb, 1));
                wj = wj.max(max_abs3(a0, b0));
                wj = wj.max(max_abs3(a1, [-b1[0], -b1[1], -b1[2]]));
            }
            assert!(wx < 1e-14 * l, "closure {wx:e}");
            assert!(wj < 1e-14, "seam Jacobian {wj:e}");
        }
    }

    #[test]
    fn metric_is_the_stretched_formula() {
        let mut rng = ChaCha8Rng::seed_from_u64(17);
        let (mut worst_g, mut worst_fd) = (0.0f64, 0.0f64);
        for &(l, r) in &[(4.0 * PI, 2.0), (10.0, 10.0 / (2.0 * PI))] {
            let ta = TwistedAnnulus::new(l, r).unwrap();
            for _ in 0..4000 {
                let p = [rng.gen_range(0.0..l), rng.gen_range(-0.5..0.5)];
                let j = ta.jacobian(p);
                let g = metric(&j);
                let k = 2.0 * PI / l;
                let u = k * p[0];
                let gxx = k * k * ((r + p[1] * (0.5 * u).cos()).powi(2) + 0.25 * p[1] * p[1]);
                worst_g = worst_g.max((g[0][0] - gxx).abs());
                worst_g = worst_g.max(g[0][1].abs()).max((g[1][1] - 1.0).abs());
                worst_g = worst_g.max((g[0][0].sqrt() - ta.stretch(p)).abs());
                worst_fd = worst_fd.max(max_diff(&j, &fd_jacobian(&ta, p, 1e-5)));
            }
        }
        assert!(worst_g < 1e-14, "metric {worst_g:e}");
        assert!(worst_fd < 1e-9, "FD Jacobian {worst_fd:e}");
    }

    #[test]
    fn centreline_stretch_is_2pi_r_over_l() {
        // |∂X/∂x| at v = 0 is 2πR/L for any u: 1 for the standard start
        let l = 4.0 * PI;
        for &r in &[1.0, 2.0, 3.5] {
            let ta = TwistedAnnulus::new(l, r).unwrap();
            for i in 0..50 {
                let x = l * i as f64 / 50.0;
                let s = metric(&ta.jacobian([x, 0.0]))[0][0].sqrt();
                assert!((s - 2.0 * PI * r / l).abs() < 1e-15);
            }
        }
        let ta = TwistedAnnulus::with_unstretched_centreline(l).unwrap();
        assert!((ta.radius() - 2.0).abs() < 1e-15);
        assert!((metric(&ta.jacobian([1.234, 0.0]))[0][0] - 1.0).abs() < 1e-15);
        // the edge at u = 0 is stretched by √((1 + w/2R)² + (w/4R)²)
        let edge = ta.stretch([0.0, 0.5]);
        assert!((edge - (1.25f64.powi(2) + 0.125f64.powi(2)).sqrt()).abs() < 1e-15);
    }

    #[test]
    fn mobius_lattice_seam_edges_match_interior_strain() {
        // On the Möbius lattice a seam edge's two vertices are embedded from
        // opposite ends of the strip; the closure makes its length equal to
        // that of the unwrapped edge.
        let s = StripSize::from_aspect_ratio(4.0 * PI, 8, 1.0).unwrap();
        let lm = mobius(s.rows, s.per_row, s.spacing).unwrap();
        let ta = TwistedAnnulus::for_mesh(&lm).unwrap();
        let x = embed(&lm, &ta);
        let mut worst = 0.0f64;
        let mut max_strain = 0.0f64;
        for (e, &[a, b]) in lm.mesh.edges().iter().enumerate() {
            let [pa, pb] = lm.rest.edge_reference[e];
            let unwrapped = crate::embed::test_util::dist(ta.map(pa), ta.map(pb));
            let l = crate::embed::test_util::dist(x[a], x[b]);
            worst = worst.max((l - unwrapped).abs());
            max_strain = max_strain.max(l / s.spacing - 1.0);
        }
        assert!(worst < 1e-13, "seam vs unwrapped {worst:e}");
        // tensile strains are O(π/a) = 0.25, bounded by the largest stretch
        // (a chord is no longer than its arc)
        let bound = ta.stretch([0.0, 0.5]) - 1.0;
        assert!(
            max_strain > 0.1 && max_strain <= bound + 1e-12,
            "{max_strain}"
        );
        assert!(TwistedAnnulus::for_mesh(&annulus(4, 10, 1.0).unwrap()).is_err());
    }

    #[test]
    fn bad_parameters_rejected() {
        assert!(TwistedAnnulus::new(0.0, 1.0).is_err());
        assert!(TwistedAnnulus::new(1.0, -1.0).is_err());
        assert!(TwistedAnnulus::new(f64::NAN, 1.0).is_err());
    }
}

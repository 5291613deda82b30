//! Embeddings (initial shapes) of a flat lattice: closed-form maps from the
//! reference plane to ℝ³ (docs/design.md §4).
//!
//! Lives here: the [`Embedding`] trait (a map `X(p)` and its Jacobian
//! `∂X/∂p`), [`embed`] (apply one to a mesh's reference coordinates),
//! [`flatten`] (to the `x[3v + d]` DOF layout) and one embedding per file:
//!
//! * [`Flat`] — `z = 0`;
//! * [`Cylinder`] — the helix embedding (lattice rotated by `φ`, wrapped on a
//!   cylinder; isometric);
//! * [`Sphere`] — inverse azimuthal-equidistant projection onto a sphere;
//! * [`Saddle`] — the graph `z = (x² − y²)/(2R)`;
//! * [`SadowskyBand`] — the smoothed triangular (Sadowsky-type) developable
//!   Möbius band of `reference/sadowsky.md` (isometric, the stress-free start
//!   of every Möbius minimisation);
//! * [`TwistedAnnulus`] — the standard smooth, stretched Möbius band.
//!
//! Maps act on a mesh's per-vertex `reference` coordinates. For periodic
//! kinds the reference copy is the one inside the fundamental domain; a
//! stencil crossing a seam is still embedded correctly as long as the map
//! respects the identification (closure `X(x + L, y) = X(x, −y)` for the two
//! Möbius maps). An embedding is geometry only: it never assumes or returns
//! an orientation.
//!
//! May be touched: add embeddings (one file each); keep the trait small.

pub mod cylinder;
pub mod flat;
pub mod saddle;
pub mod sadowsky;
pub mod sphere;
pub mod twisted_annulus;

pub use cylinder::Cylinder;
pub use flat::Flat;
pub use saddle::Saddle;
pub use sadowsky::{BendZone, Region, SadowskyBand, SadowskyMargins, DEFAULT_RHO};
pub use sphere::Sphere;
pub use twisted_annulus::TwistedAnnulus;

use crate::mesh::LatticeMesh;

/// A map from flat reference coordinates to ℝ³.
///
/// Coordinates are in the units of the mesh (lengths, same as `r0`).
pub trait Embedding {
    /// Position `X(p)` of reference point `p = (x, y)`.
    fn map(&self, p: [f64; 2]) -> [f64; 3];

    /// Jacobian `J = ∂X/∂p` at `p`, row major 3×2: `J[d][c] = ∂X_d/∂p_c`
    /// (column 0 is `∂X/∂x`, column 1 is `∂X/∂y`). For an isometry
    /// `JᵀJ = I`.
    fn jacobian(&self, p: [f64; 2]) -> [[f64; 2]; 3];
}

/// Errors from constructing an embedding.
#[derive(Debug, Clone, thiserror::Error, PartialEq)]
pub enum EmbedError {
    /// A length parameter (radius, width, length) is not finite and positive.
    #[error("{name} = {value} must be finite and > 0")]
    BadLength { name: &'static str, value: f64 },
    /// An angle or ratio parameter is not finite.
    #[error("{name} = {value} must be finite")]
    NotFinite { name: &'static str, value: f64 },
    /// The Sadowsky-type band needs `a = L/w > √3`.
    #[error("the smoothed triangular band needs aspect ratio a = L/w > √3 ≈ 1.732 (got a = {aspect_ratio})")]
    AspectRatioTooSmall { aspect_ratio: f64 },
    /// The Sadowsky-type band's bend radius must satisfy `0 < r < r_max`.
    #[error("bend radius r = {r} outside (0, r_max = {r_max}): the bend zones would overlap")]
    RadiusOutOfRange { r: f64, r_max: f64 },
    /// The Sadowsky-type band's closure system could not be solved.
    #[error("the closure system for the zone entries is singular")]
    SingularClosure,
    /// A mesh-driven constructor was given a mesh of the wrong kind.
    #[error("expected a Möbius strip lattice (with a grid), got {0}")]
    NotMobius(&'static str),
}

impl EmbedError {
    /// `value` as a length: finite and positive, else [`EmbedError::BadLength`].
    pub(crate) fn check_length(name: &'static str, value: f64) -> Result<f64, Self> {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(EmbedError::BadLength { name, value })
        }
    }

    /// Every component finite, else [`EmbedError::NotFinite`] naming the
    /// first that is not.
    pub(crate) fn check_finite<const N: usize>(
        name: &'static str,
        value: [f64; N],
    ) -> Result<[f64; N], Self> {
        match value.iter().find(|v| !v.is_finite()) {
            None => Ok(value),
            Some(&v) => Err(EmbedError::NotFinite { name, value: v }),
        }
    }
}

/// Embeds every vertex of `mesh`: `X(reference[v])`, one `[x, y, z]` per vertex.
pub fn embed(mesh: &LatticeMesh, e: &dyn Embedding) -> Vec<[f64; 3]> {
    mesh.reference.iter().map(|&p| e.map(p)).collect()
}

/// Flattens positions to the DOF layout `x[3v + d]`.
pub fn flatten(positions: &[[f64; 3]]) -> Vec<f64> {
    positions.iter().flat_map(|p| p.iter().copied()).collect()
}

/// `JᵀJ` of a 3×2 Jacobian (the pulled-back metric), row major 2×2.
pub fn metric(j: &[[f64; 2]; 3]) -> [[f64; 2]; 2] {
    let mut g = [[0.0; 2]; 2];
    for (a, ga) in g.iter_mut().enumerate() {
        for (b, gab) in ga.iter_mut().enumerate() {
            *gab = (0..3).map(|d| j[d][a] * j[d][b]).sum();
        }
    }
    g
}

#[cfg(test)]
pub(crate) mod test_util {
    use super::Embedding;

    /// Central-difference Jacobian of `e` at `p` with step `h`.
    pub fn fd_jacobian(e: &dyn Embedding, p: [f64; 2], h: f64) -> [[f64; 2]; 3] {
        let mut j = [[0.0; 2]; 3];
        for c in 0..2 {
            let mut pp = p;
            let mut pm = p;
            pp[c] += h;
            pm[c] -= h;
            let (xp, xm) = (e.map(pp), e.map(pm));
            for d in 0..3 {
                j[d][c] = (xp[d] - xm[d]) / (2.0 * h);
            }
        }
        j
    }

    /// Max-norm of `a − b` over a 3×2 matrix.
    pub fn max_diff(a: &[[f64; 2]; 3], b: &[[f64; 2]; 3]) -> f64 {
        (0..3)
            .flat_map(|d| (0..2).map(move |c| (d, c)))
            .map(|(d, c)| (a[d][c] - b[d][c]).abs())
            .fold(0.0, f64::max)
    }

    /// `max |JᵀJ − I|` entrywise.
    pub fn isometry_defect(j: &[[f64; 2]; 3]) -> f64 {
        let g = super::metric(j);
        let mut m = 0.0f64;
        for (a, ga) in g.iter().enumerate() {
            for (b, &gab) in ga.iter().enumerate() {
                let id = if a == b { 1.0 } else { 0.0 };
                m = m.max((gab - id).abs());
            }
        }
        m
    }

    pub fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    }

    pub fn max_abs3(a: [f64; 3], b: [f64; 3]) -> f64 {
        (0..3).map(|d| (a[d] - b[d]).abs()).fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::triangle_patch;

    #[test]
    fn embed_and_flatten_layout() {
        let lm = triangle_patch(3, 0.5).unwrap();
        let x = embed(&lm, &Flat);
        assert_eq!(x.len(), lm.n_vertices());
        let f = flatten(&x);
        assert_eq!(f.len(), 3 * lm.n_vertices());
        for (v, p) in lm.reference.iter().enumerate() {
            assert_eq!(f[3 * v], p[0]);
            assert_eq!(f[3 * v + 1], p[1]);
            assert_eq!(f[3 * v + 2], 0.0);
        }
    }
}

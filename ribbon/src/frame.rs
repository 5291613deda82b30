//! The discrete material frame at a centreline node and its curvatures.
//!
//! Lives here: [`VertexStrains`] and [`vertex_strains`], the one place the
//! ribbon's discrete geometry is defined (docs/design.md §11.2). Node `i`
//! sits between edges `i − 1` and `i`; its stencil is the five points
//! `x_{i−1}, x_i, x_{i+1}, d_{i−1}, d_i` (edge directors already carried
//! into one consistent frame across a Möbius seam by the caller):
//!
//! * edge tangents `t_j = e_j/|e_j|`; the director of edge `j` is its
//!   unknown `d_j` projected normal to `t_j` and normalised,
//!   `d̂_j = (d_j − (d_j·t_j)t_j)/|…|` (so the energy does not depend on
//!   `|d_j|` or `d_j·t_j`: a gauge, fixed by a penalty in `crate::terms`);
//!   the surface normal `n_j = t_j × d̂_j`;
//! * curvature binormal `κb = 2 t_{i−1} × t_i/(1 + t_{i−1}·t_i)` (Bergou et
//!   al. 2008; magnitude `2 tan(φ/2)`, `φ` the turning angle);
//! * normal curvature `κ = −κb·d̄/ℓ`, geodesic curvature `κ_g = κb·n̄/ℓ`
//!   (`d̄, n̄` the averages over the two edges, `ℓ` the rest length per
//!   node): for a smooth frame `t' = κ n + κ_g d̂` and `κb ≈ ℓ t × t'`;
//! * geodesic torsion `τ = ψ/ℓ`, `ψ` the angle about `t_i` from `d̂_{i−1}`
//!   parallel-transported to edge `i` (rotation taking `t_{i−1}` to `t_i`
//!   about `t_{i−1} × t_i`) to `d̂_i`.
//!
//! With `κ_g = 0` the centreline is a geodesic of the ribbon, `d̂` its
//! binormal up to sign, and `κ, τ` its Frenet curvature and torsion up to
//! sign (the twist of the frame is `τ`: `d̂' = τ n − κ_g t`).

use latcon::dual::{add, atan2, cross, dot, normalise, point, scale, sub, Scalar, V3};

/// The strains of the frame at one node.
#[derive(Debug, Clone, Copy)]
pub struct VertexStrains<D> {
    /// Normal curvature `κ` (bending out of the ribbon's plane).
    pub curvature: D,
    /// Geodesic torsion `τ` (twist rate of the frame about the tangent).
    pub torsion: D,
    /// Geodesic (in-plane) curvature `κ_g`, held at zero by a penalty.
    pub geodesic_curvature: D,
}

/// `d` projected normal to the unit `t` and normalised.
pub fn orthonormal_director<D: Scalar>(d: V3<D>, t: V3<D>) -> V3<D> {
    normalise(sub(d, scale(t, dot(d, t))))
}

/// `v` parallel-transported from unit tangent `t0` to unit tangent `t1`:
/// `P v = c v + b × v + (b·v) b/(1 + c)`, `b = t0 × t1`, `c = t0·t1`
/// (Rodrigues' rotation about `b` by the angle between the tangents).
pub fn transport<D: Scalar>(v: V3<D>, t0: V3<D>, t1: V3<D>) -> V3<D> {
    let b = cross(t0, t1);
    let c = dot(t0, t1);
    let bv = dot(b, v);
    add(add(scale(v, c), cross(b, v)), scale(b, bv / (c + 1.0)))
}

/// The strains at the node of the five-point stencil `local` (`15` values:
/// `x_{i−1}, x_i, x_{i+1}, d_{i−1}, d_i`), rest length per node `length`.
pub fn vertex_strains<D: Scalar>(local: &[D], length: f64) -> VertexStrains<D> {
    let (p0, p1, p2) = (point(local, 0), point(local, 1), point(local, 2));
    let t0 = normalise(sub(p1, p0));
    let t1 = normalise(sub(p2, p1));
    let d0 = orthonormal_director(point(local, 3), t0);
    let d1 = orthonormal_director(point(local, 4), t1);
    let n0 = cross(t0, d0);
    let n1 = cross(t1, d1);
    let kb = scale(cross(t0, t1), (dot(t0, t1) + 1.0).recip() * 2.0);
    let inv = 0.5 / length;
    let curvature = -dot(kb, add(d0, d1)) * inv;
    let geodesic_curvature = dot(kb, add(n0, n1)) * inv;
    let moved = transport(d0, t0, t1);
    let psi = atan2(dot(cross(moved, d1), t1), dot(moved, d1));
    VertexStrains {
        curvature,
        torsion: psi / length,
        geodesic_curvature,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Transport takes `t0` to `t1`, preserves lengths and fixes `t0 × t1`.
    #[test]
    fn transport_rotates_t0_onto_t1() {
        let t0 = normalise([1.0, 0.2, -0.3]);
        let t1 = normalise([0.4, 1.0, 0.5]);
        let moved = transport(t0, t0, t1);
        assert!(sub(moved, t1).iter().all(|v: &f64| v.abs() < 1e-14));
        let b = cross(t0, t1);
        assert!(sub(transport(b, t0, t1), b)
            .iter()
            .all(|v: &f64| v.abs() < 1e-14));
        let v = [0.3, -0.7, 0.2];
        assert!((dot(transport(v, t0, t1), transport(v, t0, t1)) - dot(v, v)).abs() < 1e-14);
    }
}

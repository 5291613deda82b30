//! Dihedral bending springs (Seung & Nelson 1988): `E = Σ_hinges
//! (1 − n₁·n₂)` over the interior edges, `n₁, n₂` the unit normals of the
//! two triangles of the hinge (the weight `k_b` is applied by the energy
//! sum). A lattice interaction that can replace the angular springs as the
//! lattice's bending term.
//!
//! Lives here: the four-point kernel [`hinge_kernel`] and the
//! [`DihedralSprings`] term over a list of hinges `[a, b, c, d]` (edge
//! `a–b`, opposite vertices `c` and `d`).
//!
//! Orientation: the normals are `N₁ = (b − a) × (c − a)` and
//! `N₂ = (d − a) × (b − a)`, oriented by the hinge's own edge, so flat is
//! `n₁·n₂ = 1` whatever the mesh's orientation — also across the Möbius
//! seam, where no global orientation exists. `1 − n₁·n₂ = 1 − cos φ` with
//! `φ` the angle between the normals: smooth in the positions wherever both
//! triangles are non-degenerate.
//!
//! Derivatives: `num-dual` second-order duals in the 9 relative
//! coordinates `b − a, c − a, d − a` (the energy is translation invariant),
//! mapped to the 12 local coordinates.
//!
//! Continuum limit on the equilateral lattice (derived here, measured by
//! the moduli probes): lay the lattice on `z = ½ xᵀSx` (second fundamental
//! form `S`). A flat triangle's normal is `(−g, 1)` with `g` the gradient of
//! the linear interpolant of the vertex heights, and for a quadratic height
//! `g·(p_j − p_i) = (p_j − p_i)ᵀ S (p_i + p_j)/2` exactly. In the frame of
//! a hinge (edge `a = 0 → b = (r0, 0)`, `c, d = (r0/2, ±h)`, `h = √3r0/2`)
//! the two triangles' gradients agree along the edge and jump across it by
//! `δ = (r0/(2√3))(3S_⊥⊥ − S_∥∥)` (`∥` along the edge, `⊥` across), so
//! `1 − n₁·n₂ ≈ δ²/2`. (Not the normal curvature across the edge times the
//! centroid distance: that holds on a sphere only.) With three edge
//! directions per point and the area `√3r0²/2` per point:
//! * sphere (`S = I/R`): `δ = r0/(√3R)`, density `k_b/(√3R²) = (2μ + μ̄)/R²`;
//! * cylinder (`S = t tᵀ/R`, edge at angle `ψ` to the axis): `δ =
//!   (r0/(2√3R))(4cos²ψ − 1)`, `Σ_ψ (4cos²ψ − 1)² = 9`, density
//!   `√3k_b/(4R²) = μ/(2R²)`:
//!
//! `μ = √3k_b/2`, `μ̄ = k_b/√3 − 2μ = −2k_b/√3`, so `μ̄/μ = −4/3` (bending
//! Poisson ratio `−1/3`; the angular springs have `−2/3` and `1/3`). The
//! `μ` agrees with the value usually quoted for the Seung–Nelson model,
//! `κ = √3k_b/2`; published limits of dihedral models depend on the
//! triangulation and the test shape (Schmidt & Fraternali, *J. Mech. Phys.
//! Solids* 60 (2012) 172), so the probes compare with this derivation.

use latcon::energy::{Order, Term, TermRole};
use num_dual::{Dual2SVec64, DualNum, DualSVec64};

/// Dihedral springs on a list of hinges `[a, b, c, d]`.
#[derive(Debug, Clone)]
pub struct DihedralSprings {
    hinges: Vec<[usize; 4]>,
}

impl DihedralSprings {
    pub fn new(hinges: Vec<[usize; 4]>) -> Self {
        Self { hinges }
    }
    pub fn hinges(&self) -> &[[usize; 4]] {
        &self.hinges
    }
}

impl Term for DihedralSprings {
    fn name(&self) -> &str {
        "dihedral-springs"
    }
    fn role(&self) -> TermRole {
        TermRole::LatticeBending
    }
    fn n_stencils(&self) -> usize {
        self.hinges.len()
    }
    fn stencil(&self, s: usize) -> &[usize] {
        &self.hinges[s]
    }
    fn max_stencil_size(&self) -> usize {
        4
    }
    fn local(
        &self,
        _s: usize,
        x: &[f64],
        order: Order,
        gradient: &mut [f64],
        hessian: &mut [f64],
    ) -> f64 {
        hinge_kernel(x, order, gradient, hessian)
    }
}

/// Hinges `[a, b, c, d]` of every interior edge of `mesh` (edge `a–b`,
/// `c` opposite in the first face, `d` in the second).
pub fn hinges(mesh: &latcon::mesh::TriMesh) -> Vec<[usize; 4]> {
    (0..mesh.n_edges())
        .filter_map(|e| {
            let [a, b] = mesh.edges()[e];
            match mesh.edge_opposite_vertices(e)[..] {
                [c, d] => Some([a, b, c, d]),
                _ => None,
            }
        })
        .collect()
}

/// Unwrapped flat reference of each hinge of [`hinges`]: the first face's
/// reference positions of `a, b, c`, and `d` placed from the second face's
/// reference by its coordinates along and across the edge, on the side
/// away from `c` (the two faces' references may differ by a periodic shift
/// or, across a Möbius seam, a glide reflection).
pub fn hinge_references(mesh: &latcon::mesh::LatticeMesh) -> Vec<[[f64; 2]; 4]> {
    let m = &mesh.mesh;
    let at = |f: usize, v: usize| {
        let k = m.faces()[f]
            .iter()
            .position(|&u| u == v)
            .expect("vertex of face");
        mesh.rest.face_reference[f][k]
    };
    let sub = |p: [f64; 2], q: [f64; 2]| [p[0] - q[0], p[1] - q[1]];
    let cross = |p: [f64; 2], q: [f64; 2]| p[0] * q[1] - p[1] * q[0];
    (0..m.n_edges())
        .filter_map(|e| {
            let [a, b] = m.edges()[e];
            let opposite = m.edge_opposite_vertices(e);
            let (&[f1, f2], &[c, d]) = (m.edge_faces(e), opposite.as_slice()) else {
                return None;
            };
            let (pa, pb, pc) = (at(f1, a), at(f1, b), at(f1, c));
            let (qa, qb, qd) = (at(f2, a), at(f2, b), at(f2, d));
            let (e1, e2, w) = (sub(pb, pa), sub(qb, qa), sub(qd, qa));
            let l2 = e2[0] * e2[0] + e2[1] * e2[1];
            let along = (w[0] * e2[0] + w[1] * e2[1]) / l2;
            let across = cross(e2, w).abs() / l2;
            let side = if cross(e1, sub(pc, pa)) > 0.0 {
                -1.0
            } else {
                1.0
            };
            let pd = [
                pa[0] + along * e1[0] - side * across * e1[1],
                pa[1] + along * e1[1] + side * across * e1[0],
            ];
            Some([pa, pb, pc, pd])
        })
        .collect()
}

/// The dihedral springs as a registered bending interaction
/// ([`crate::bending`]); continuum limit derived in the module docs.
pub fn entry() -> crate::bending::BendingEntry {
    use crate::bending::{BendingEntry, ProbeStencil};
    BendingEntry {
        name: "dihedral",
        term_name: "dihedral-springs",
        terms: |mesh| {
            vec![(
                1.0,
                Box::new(DihedralSprings::new(hinges(&mesh.mesh))) as Box<dyn Term>,
            )]
        },
        probe_stencils: |mesh| {
            hinge_references(mesh)
                .into_iter()
                .map(|r| ProbeStencil {
                    reference: r.to_vec(),
                    weight: 1.0,
                })
                .collect()
        },
        kernel: |x| hinge_kernel(x, Order::Value, &mut [], &mut []),
        continuum_limit: [0.5 * latcon::SQRT3, -2.0 / latcon::SQRT3],
    }
}

/// `1 − n₁·n₂` of the relative coordinates `r = [b − a, c − a, d − a]`.
fn energy<D: DualNum<Primitive = f64> + Copy>(r: &[D; 9]) -> D {
    let e = [r[0], r[1], r[2]];
    let u = [r[3], r[4], r[5]];
    let w = [r[6], r[7], r[8]];
    let cross = |p: [D; 3], q: [D; 3]| {
        [
            p[1] * q[2] - p[2] * q[1],
            p[2] * q[0] - p[0] * q[2],
            p[0] * q[1] - p[1] * q[0],
        ]
    };
    let dot = |p: [D; 3], q: [D; 3]| p[0] * q[0] + p[1] * q[1] + p[2] * q[2];
    let n1 = cross(e, u);
    let n2 = cross(w, e);
    -(dot(n1, n2) / (dot(n1, n1) * dot(n2, n2)).sqrt()) + 1.0
}

/// `E = 1 − n₁·n₂` of one hinge at local positions `x` (12 values: `a, b,
/// c, d`). Adds `∂E/∂x` into `gradient` (12) and `∂²E/∂x²` into `hessian`
/// (144, row major) as `order` asks. Returns `E`.
pub fn hinge_kernel(x: &[f64], order: Order, gradient: &mut [f64], hessian: &mut [f64]) -> f64 {
    let rel: [f64; 9] = std::array::from_fn(|k| x[3 + k] - x[k % 3]);
    // local coordinate i = 3·vertex + d; relative variable k = 3·(vertex − 1) + d
    let scatter_gradient = |g: &[f64; 9], out: &mut [f64]| {
        for k in 0..9 {
            out[3 + k] += g[k];
            out[k % 3] -= g[k];
        }
    };
    match order {
        Order::Value => energy(&rel),
        Order::Gradient => {
            let d: [DualSVec64<9>; 9] =
                std::array::from_fn(|k| DualSVec64::from_re(rel[k]).derivative(k));
            let e = energy(&d);
            let g: [f64; 9] = e.eps.0.map_or([0.0; 9], |m| std::array::from_fn(|k| m[k]));
            scatter_gradient(&g, gradient);
            e.re
        }
        Order::Hessian => {
            let d: [Dual2SVec64<9>; 9] =
                std::array::from_fn(|k| Dual2SVec64::from_re(rel[k]).derivative(k));
            let e = energy(&d);
            let g: [f64; 9] = e.v1.0.map_or([0.0; 9], |m| std::array::from_fn(|k| m[k]));
            scatter_gradient(&g, gradient);
            if let Some(h) = e.v2.0 {
                // x_i = a + r_k: ∂/∂a = −Σ_k ∂/∂r_k (per coordinate)
                let idx = |k: usize| 3 + k;
                for k in 0..9 {
                    for l in 0..9 {
                        let v = h[(k, l)];
                        let (i, j) = (idx(k), idx(l));
                        let (ia, ja) = (k % 3, l % 3);
                        hessian[i * 12 + j] += v;
                        hessian[ia * 12 + j] -= v;
                        hessian[i * 12 + ja] -= v;
                        hessian[ia * 12 + ja] += v;
                    }
                }
            }
            e.re
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use latcon::energy::testing::check_stencil;

    fn hinge(fold: f64) -> [f64; 12] {
        // edge a–b on the x axis, c above, d below, d folded up by `fold`
        let s3 = 3f64.sqrt() / 2.0;
        [
            0.0,
            0.0,
            0.0,
            1.0,
            0.0,
            0.0,
            0.5,
            s3,
            0.0,
            0.5,
            -s3 * fold.cos(),
            s3 * fold.sin(),
        ]
    }

    #[test]
    fn value_is_one_minus_cos_of_the_fold() {
        for fold in [0.0, 0.1, 1.0, 2.5] {
            let x = hinge(fold);
            let e = hinge_kernel(&x, Order::Value, &mut [], &mut []);
            approx::assert_abs_diff_eq!(e, 1.0 - fold.cos(), epsilon = 1e-14);
        }
    }

    #[test]
    fn derivatives_match_finite_differences_flat_and_folded() {
        let term = DihedralSprings::new(vec![[0, 1, 2, 3]]);
        for fold in [0.0, 1e-4, 0.3, 2.0] {
            let mut x = hinge(fold);
            // a generic, non-symmetric state
            for (k, v) in x.iter_mut().enumerate() {
                *v += 0.01 * ((k * 7 % 5) as f64 - 2.0);
            }
            let r = check_stencil(&term, 0, &x, 1.0, 1e-8);
            assert!(r.gradient_error < 1e-7, "fold {fold}: {r:?}");
            assert!(r.hessian_error < 1e-6, "fold {fold}: {r:?}");
            assert!(r.hessian_asymmetry < 1e-12);
        }
        // exactly flat: zero gradient, and the Hessian still FD-correct
        let r = check_stencil(&term, 0, &hinge(0.0), 1.0, 1e-8);
        assert!(r.gradient_norm < 1e-15 && r.hessian_error < 1e-6, "{r:?}");
    }

    #[test]
    fn the_value_does_not_depend_on_the_hinge_orientation() {
        // reversing the edge (a ↔ b) and swapping c ↔ d is the same hinge
        // seen from the other face: same energy, as on a non-orientable mesh
        let x = hinge(0.7);
        let mut y = [0.0; 12];
        for (to, from) in [(0, 1), (1, 0), (2, 3), (3, 2)] {
            y[3 * to..3 * to + 3].copy_from_slice(&x[3 * from..3 * from + 3]);
        }
        let ex = hinge_kernel(&x, Order::Value, &mut [], &mut []);
        let ey = hinge_kernel(&y, Order::Value, &mut [], &mut []);
        approx::assert_abs_diff_eq!(ex, ey, epsilon = 1e-15);
        // reversing only the edge flips both normals: same energy too
        let mut z = x;
        z[..3].copy_from_slice(&x[3..6]);
        z[3..6].copy_from_slice(&x[..3]);
        let ez = hinge_kernel(&z, Order::Value, &mut [], &mut []);
        approx::assert_abs_diff_eq!(ex, ez, epsilon = 1e-15);
    }
}

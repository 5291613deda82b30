//! Triangle-based bending from a discrete shape operator built on hinge
//! angles: `Σ_T A_T H_T²` (`"bending-H2"`) and `Σ_T A_T K_T`
//! (`"bending-K"`).
//!
//! Lives here: [`HingeStencils`] (a triangle and the vertices across its
//! edges), the signed dihedral angle, and the two terms
//! [`ShapeOperatorMeanTerm`], [`ShapeOperatorGaussianTerm`].
//!
//! # Formulas
//!
//! For triangle `T = (p0, p1, p2)` with area `A`, edge `k` opposite `p_k`
//! of length `l_k`, in-plane unit edge normal `t_k` and dihedral angle
//! `θ_k` across it, the discrete shape operator (Grinspun, Hirani, Desbrun
//! & Schröder 2003, *Discrete shells*; Grinspun, Gingold, Reisman & Zorin
//! 2006, *Computing discrete shape operators on general meshes*) is
//!
//! `S = Σ_k (l_k θ_k / 2A) t_k ⊗ t_k`,
//!
//! so with `c_k = l_k θ_k / 2A` and the corner angle `γ` between edges `i`
//! and `j` (`(t_i·t_j)² = cos²γ`, `1 − cos²γ = 4A²/(l_i² l_j²)`):
//!
//! * `A H² = A (tr S / 2)² = (Σ_k l_k θ_k)² / (16 A)`,
//! * `A K = A det S = A Σ_{i<j} c_i c_j sin²γ = A Σ_{i<j} θ_i θ_j / (l_i l_j)`,
//!
//! and `2μH² + μ̄K = (μ/2)(tr S)² + μ̄ det S` per unit area. All lengths,
//! areas and angles are of the current (deformed) triangle, like the vertex
//! discretisation, so both evaluate `∫(2μH² + μ̄K) dA` over the current
//! surface.
//!
//! Consistency: on equilateral meshes (the lattice) `S` converges to the
//! smooth shape operator, deviatoric part included (each hinge angle of the
//! P1 interpolant of `½xᵀSx` is `(l/√3)(2 t·St − ½ tr S)`, and the three
//! edge directions then sum back to `S`). On general meshes it does not
//! (Grinspun et al. 2006 §3); the vertex discretisation is the
//! reference there.
//!
//! # Signed dihedral angle and orientation
//!
//! The stencil orients itself: `n = (p1 − p0) × (p2 − p0)` by the face's own
//! vertex order, and the neighbour `(p_{k+2}, p_{k+1}, o_k)` across edge `k`
//! is taken in the order that runs the edge the other way, i.e.
//! consistently with `T`. With `e = p_{k+2} − p_{k+1}`,
//! `a = p_k − p_{k+1}`, `b = o_k − p_{k+1}`:
//!
//! `θ_k = atan2(−|e| det[e, a, b], (e·a)(e·b) − |e|² (a·b))`,
//!
//! the angle between `n = e × a` and `n' = b × e` about `e`; zero when flat,
//! smooth there (no `acos`), positive or negative by the side the hinge
//! folds to. Reversing the face's vertex order flips every `θ_k` of the
//! stencil together, hence `S → −S`; both energies are even in `S`.
//!
//! # Boundary edges
//!
//! A boundary edge has no neighbour and contributes no hinge (`θ_k = 0`):
//! the shape operator of a boundary triangle has no curvature across its
//! free edge. This underestimates the curvature of boundary triangles (an
//! `O(h)`-wide strip); interior triangles are unaffected.

use latcon::energy::{Order, Term, TermRole};
use latcon::mesh::TriMesh;

use nalgebra::{SMatrix, SVector};
use num_dual::{Dual2SVec64, DualSVec64};

use crate::ad::{atan2, compose, values, Jets, Outer, Scalar, Want};
use crate::geometry::{cross3, dot3, triangle_area};
use crate::gram::{gram_block, GramFunction};

/// The shape-operator discretisation as a registered entry
/// ([`super::BendingDiscretisation::entry`]); it has no boundary option.
pub fn entry() -> super::BendingEntry {
    super::BendingEntry {
        name: "shape-operator",
        build: |mesh, _boundary| {
            Ok(super::BendingTerms {
                mean: Box::new(ShapeOperatorMeanTerm::new(mesh)),
                gaussian: Box::new(ShapeOperatorGaussianTerm::new(mesh)),
                per_vertex: false,
            })
        },
    }
}

/// Shape-operator stencils: `[p0, p1, p2, o_k…]` per face, with `o_k` the
/// vertex across edge `k` (opposite `p_k`) where that edge is interior.
#[derive(Debug, Clone)]
pub struct HingeStencils {
    verts: Vec<usize>,
    offsets: Vec<usize>,
    /// Local index of `o_k` in the stencil, per face and edge.
    hinge: Vec<[Option<usize>; 3]>,
}

impl HingeStencils {
    /// One stencil per face of `mesh`, in face order.
    pub fn new(mesh: &TriMesh) -> Self {
        let mut verts = Vec::with_capacity(6 * mesh.n_faces());
        let mut offsets = vec![0];
        let mut hinge = Vec::with_capacity(mesh.n_faces());
        for (f, tri) in mesh.faces().iter().enumerate() {
            verts.extend_from_slice(tri);
            let mut slot = [None; 3];
            let mut next = 3;
            for (k, s) in slot.iter_mut().enumerate() {
                let e = mesh.face_edges()[f][k];
                if let Some(&g) = mesh.edge_faces(e).iter().find(|&&g| g != f) {
                    let kg = mesh.face_edges()[g].iter().position(|&x| x == e).unwrap();
                    verts.push(mesh.faces()[g][kg]);
                    *s = Some(next);
                    next += 1;
                }
            }
            offsets.push(verts.len());
            hinge.push(slot);
        }
        Self {
            verts,
            offsets,
            hinge,
        }
    }
    pub fn len(&self) -> usize {
        self.hinge.len()
    }
    pub fn is_empty(&self) -> bool {
        self.hinge.is_empty()
    }
    pub fn stencil(&self, s: usize) -> &[usize] {
        &self.verts[self.offsets[s]..self.offsets[s + 1]]
    }
    /// Local index of the vertex across edge `k` of stencil `s`, if any.
    pub fn hinge(&self, s: usize) -> [Option<usize>; 3] {
        self.hinge[s]
    }
}

/// `θ = atan2(−|e| det[e, a, b], (e·a)(e·b) − |e|²(a·b))` (the reference
/// formula; kernels use [`hinge_angle_derivatives`]).
#[cfg(test)]
pub(crate) fn hinge_angle<D: Scalar>(e: &[D; 3], a: &[D; 3], b: &[D; 3]) -> D {
    let ee = dot3(e, e);
    let det = dot3(&cross3(e, a), b);
    angle_of_invariants(&[ee, det, dot3(e, a), dot3(e, b), dot3(a, b)])
}

/// `θ` from the invariants `P = (e·e, det[e, a, b], e·a, e·b, a·b)`.
fn angle_of_invariants<D: Scalar>(p: &[D; 5]) -> D {
    let s = -(p[0].sqrt() * p[1]);
    let c = p[2] * p[3] - p[0] * p[4];
    atan2(s, c)
}

/// `θ`, `∂θ/∂r` and (with `hessian`) `∂²θ/∂r²` in the relative coordinates
/// `r = (e, a, b)`, by the chain rule through the invariants `P`:
/// `∇θ = Σ F_i ∇P_i`, `∇²θ = Σ F_ij ∇P_i ∇P_jᵀ + Σ F_i ∇²P_i`, with
/// `F = θ(P)` differentiated by `num-dual` in 5 variables and the
/// polynomials `P` differentiated by hand (`∇²P` constant, except the
/// triple product's, which is linear). Five times cheaper than
/// differentiating `θ` in 9 variables directly.
pub(crate) fn hinge_angle_derivatives(
    r: &[f64; 9],
    hessian: bool,
) -> (f64, SVector<f64, 9>, Option<SMatrix<f64, 9, 9>>) {
    let e = [r[0], r[1], r[2]];
    let a = [r[3], r[4], r[5]];
    let b = [r[6], r[7], r[8]];
    let p = [
        dot3(&e, &e),
        dot3(&cross3(&e, &a), &b),
        dot3(&e, &a),
        dot3(&e, &b),
        dot3(&a, &b),
    ];
    // ∇P_i, rows of a 5 × 9 Jacobian
    let axb = cross3(&a, &b);
    let bxe = cross3(&b, &e);
    let exa = cross3(&e, &a);
    let mut jac = SMatrix::<f64, 5, 9>::zeros();
    for d in 0..3 {
        jac[(0, d)] = 2.0 * e[d];
        jac[(1, d)] = axb[d];
        jac[(1, 3 + d)] = bxe[d];
        jac[(1, 6 + d)] = exa[d];
        jac[(2, d)] = a[d];
        jac[(2, 3 + d)] = e[d];
        jac[(3, d)] = b[d];
        jac[(3, 6 + d)] = e[d];
        jac[(4, 3 + d)] = b[d];
        jac[(4, 6 + d)] = a[d];
    }
    if !hessian {
        let d: [DualSVec64<5>; 5] =
            std::array::from_fn(|i| DualSVec64::from_re(p[i]).derivative(i));
        let t = angle_of_invariants(&d);
        let f = t.eps.0.unwrap_or_else(SVector::zeros);
        return (t.re, jac.transpose() * f, None);
    }
    let d: [Dual2SVec64<5>; 5] = std::array::from_fn(|i| Dual2SVec64::from_re(p[i]).derivative(i));
    let t = angle_of_invariants(&d);
    let f = t.v1.0.map(|m| m.transpose()).unwrap_or_else(SVector::zeros);
    let ff = t.v2.0.unwrap_or_else(SMatrix::zeros);
    let mut h = jac.transpose() * ff * jac;
    // Σ F_i ∇²P_i
    for d in 0..3 {
        h[(d, d)] += 2.0 * f[0];
        h[(d, 3 + d)] += f[2];
        h[(3 + d, d)] += f[2];
        h[(d, 6 + d)] += f[3];
        h[(6 + d, d)] += f[3];
        h[(3 + d, 6 + d)] += f[4];
        h[(6 + d, 3 + d)] += f[4];
    }
    // det = ε_ijk e_i a_j b_k: ∂²/∂e_i∂a_j = ε_ijk b_k, ∂²/∂e_i∂b_k = ε_ijk a_j,
    // ∂²/∂a_j∂b_k = ε_ijk e_i
    let eps = |i: usize, j: usize, k: usize| -> f64 {
        match (i, j, k) {
            (0, 1, 2) | (1, 2, 0) | (2, 0, 1) => 1.0,
            (0, 2, 1) | (2, 1, 0) | (1, 0, 2) => -1.0,
            _ => 0.0,
        }
    };
    for i in 0..3 {
        for j in 0..3 {
            let mut ea = 0.0;
            let mut eb = 0.0;
            let mut ab = 0.0;
            for k in 0..3 {
                ea += eps(i, j, k) * b[k];
                eb += eps(i, k, j) * a[k];
                ab += eps(k, i, j) * e[k];
            }
            h[(i, 3 + j)] += f[1] * ea;
            h[(3 + j, i)] += f[1] * ea;
            h[(i, 6 + j)] += f[1] * eb;
            h[(6 + j, i)] += f[1] * eb;
            h[(3 + i, 6 + j)] += f[1] * ab;
            h[(6 + j, 3 + i)] += f[1] * ab;
        }
    }
    (t.re, jac.transpose() * f, Some(h))
}

/// Squared edge lengths `[q0, q1, q2]` of the triangle on `(u, v) = (p1 − p0,
/// p2 − p0)`, linear in its Gram invariants: `q0 = |v − u|² = u·u + v·v −
/// 2u·v`, `q1 = v·v`, `q2 = u·u` ([`crate::gram`]).
struct FaceSqLengths;
impl GramFunction<3> for FaceSqLengths {
    fn eval<D: Scalar>(&self, p: &[D; 3]) -> [D; 3] {
        [p[0] + p[1] - p[2] * 2.0, p[1], p[0]]
    }
}

/// `A H² = (Σ l_k θ_k)² / (16 A)` from `(θ0, θ1, θ2, q0, q1, q2)`.
struct MeanPart;
impl Outer<6> for MeanPart {
    fn eval<D: Scalar>(&self, y: &[D; 6]) -> D {
        let s = y[0] * y[3].sqrt() + y[1] * y[4].sqrt() + y[2] * y[5].sqrt();
        s * s / (triangle_area(y[3], y[4], y[5]) * 16.0)
    }
}

/// `A K = A Σ_{i<j} θ_i θ_j / (l_i l_j)` from `(θ0, θ1, θ2, q0, q1, q2)`.
struct GaussPart;
impl Outer<6> for GaussPart {
    fn eval<D: Scalar>(&self, y: &[D; 6]) -> D {
        let a = triangle_area(y[3], y[4], y[5]);
        let s = y[0] * y[1] / (y[3] * y[4]).sqrt()
            + y[1] * y[2] / (y[4] * y[5]).sqrt()
            + y[2] * y[0] / (y[5] * y[3]).sqrt();
        a * s
    }
}

/// Adds the blocks of `(θ0, θ1, θ2, q0, q1, q2)` for stencil `s`.
fn hinge_blocks(st: &HingeStencils, s: usize, x: &[f64], j: &mut Jets<6>) {
    for (k, o) in st.hinge(s).iter().enumerate() {
        if let Some(o) = *o {
            let f = |r: &[f64; 9], want: Want<'_, 1>| {
                let w = want.weights();
                let (v, g, h) = hinge_angle_derivatives(r, w.is_some());
                ([v], g.transpose(), h.map(|h| h * w.map_or(0.0, |w| w[0])))
            };
            j.add_explicit(f, &[(k + 1) % 3, (k + 2) % 3, k, o], x, [k]);
        }
    }
    j.add_explicit(
        |r, w| gram_block(&FaceSqLengths, r, w),
        &[0, 1, 2],
        x,
        [3, 4, 5],
    );
}

/// Per-face shape-operator data `(θ, q)` from global positions (fields).
pub(crate) fn face_hinge_data(st: &HingeStencils, s: usize, x: &[f64]) -> ([f64; 3], [f64; 3]) {
    let local: Vec<f64> = st
        .stencil(s)
        .iter()
        .flat_map(|&v| [x[3 * v], x[3 * v + 1], x[3 * v + 2]])
        .collect();
    let y = values::<6>(st.stencil(s).len(), |j| hinge_blocks(st, s, &local, j));
    ([y[0], y[1], y[2]], [y[3], y[4], y[5]])
}

/// `∫H² dA` per triangle from the discrete shape operator, the
/// `"bending-H2"` term (weight `2μ`).
#[derive(Debug, Clone)]
pub struct ShapeOperatorMeanTerm {
    stencils: HingeStencils,
}

impl ShapeOperatorMeanTerm {
    pub fn new(mesh: &TriMesh) -> Self {
        Self {
            stencils: HingeStencils::new(mesh),
        }
    }
}

/// `∫K dA` per triangle as `A det S`, the `"bending-K"` term (weight `μ̄`).
/// Not a topological invariant (unlike the angle-defect sum).
#[derive(Debug, Clone)]
pub struct ShapeOperatorGaussianTerm {
    stencils: HingeStencils,
}

impl ShapeOperatorGaussianTerm {
    pub fn new(mesh: &TriMesh) -> Self {
        Self {
            stencils: HingeStencils::new(mesh),
        }
    }
}

macro_rules! hinge_term {
    ($ty:ty, $name:literal, $role:expr, $outer:expr) => {
        impl Term for $ty {
            fn name(&self) -> &str {
                $name
            }
            fn role(&self) -> TermRole {
                $role
            }
            fn n_stencils(&self) -> usize {
                self.stencils.len()
            }
            fn stencil(&self, s: usize) -> &[usize] {
                self.stencils.stencil(s)
            }
            fn max_stencil_size(&self) -> usize {
                6
            }
            fn local(
                &self,
                s: usize,
                x: &[f64],
                order: Order,
                g: &mut [f64],
                h: &mut [f64],
            ) -> f64 {
                let n = self.stencils.stencil(s).len();
                compose(&$outer, order, n, g, h, |j: &mut Jets<6>| {
                    hinge_blocks(&self.stencils, s, x, j)
                })
            }
        }
    };
}

hinge_term!(
    ShapeOperatorMeanTerm,
    "bending-H2",
    TermRole::BendingMeanCurvature,
    MeanPart
);
hinge_term!(
    ShapeOperatorGaussianTerm,
    "bending-K",
    TermRole::BendingGaussian,
    GaussPart
);

/// The 3×3 shape operator `S = Σ_k c_k t_k ⊗ t_k` of a face from its
/// positions `p` and hinge angles `theta` (in the face's own orientation).
pub(crate) fn shape_operator_matrix(p: &[[f64; 3]; 3], theta: &[f64; 3]) -> [[f64; 3]; 3] {
    let u = [p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]];
    let v = [p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]];
    let n = cross3(&u, &v);
    let two_a = dot3(&n, &n).sqrt();
    let nh = n.map(|c| c / two_a);
    let mut s = [[0.0; 3]; 3];
    for k in 0..3 {
        let a = p[(k + 1) % 3];
        let b = p[(k + 2) % 3];
        let e = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let l = dot3(&e, &e).sqrt();
        let t = cross3(&e, &nh).map(|c| c / l);
        let c = l * theta[k] / two_a;
        for i in 0..3 {
            for j in 0..3 {
                s[i][j] += c * t[i] * t[j];
            }
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The hand-composed hinge derivatives equal `num-dual` in 9 variables
    /// on the plain formula, at folded, flat and nearly folded-back hinges.
    #[test]
    fn explicit_hinge_derivatives_match_direct_differentiation() {
        let cases = [
            [1.0, 0.1, -0.2, 0.4, 1.0, 0.3, 0.6, -0.9, 0.5],
            [1.0, 0.0, 0.0, 0.5, 1.0, 0.0, 0.5, -1.0, 0.0],
            [0.8, 0.2, 0.1, 0.3, 0.9, -0.2, 0.2, 0.8, 0.3],
        ];
        for r in cases {
            let d: [Dual2SVec64<9>; 9] =
                std::array::from_fn(|i| Dual2SVec64::from_re(r[i]).derivative(i));
            let t = hinge_angle(
                &[d[0], d[1], d[2]],
                &[d[3], d[4], d[5]],
                &[d[6], d[7], d[8]],
            );
            let g = t.v1.0.unwrap().transpose();
            let h = t.v2.0.unwrap();
            let (v, g2, h2) = hinge_angle_derivatives(&r, true);
            let h2 = h2.unwrap();
            assert!((v - t.re).abs() < 1e-15);
            assert!((g - g2).amax() < 1e-13, "{g} vs {g2}");
            assert!((h - h2).amax() < 1e-12, "{h} vs {h2}");
            let (_, g3, none) = hinge_angle_derivatives(&r, false);
            assert!(none.is_none() && (g3 - g2).amax() < 1e-15);
        }
    }
}

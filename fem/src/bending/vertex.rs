//! Vertex-based (DDG) bending: `Σ_i A_i H_i²` and `Σ_i A_i K_i` over
//! one-ring stencils.
//!
//! Lives here: [`OneRings`] (the stencils: each vertex followed by its
//! ordered link), [`VertexMeanCurvatureTerm`] (`"bending-H2"`) and
//! [`VertexGaussianCurvatureTerm`] (`"bending-K"`).
//!
//! # Formulas (Meyer, Desbrun, Schröder & Barr 2003)
//!
//! With `L_i = Σ_j (cot α_ij + cot β_ij)(x_j − x_i)` and the mixed Voronoi
//! area `A_i`, the mean-curvature normal is `Δx_i = L_i / (2A_i)`, and
//!
//! * interior vertex: `H_i = |Δx_i| / 2`, so `A_i H_i² = |L_i|² / (16 A_i)`;
//! * boundary vertex: only the normal part, `H_i = (Δx_i · n_i)/2`, so
//!   `A_i H_i² = (L_i · N_i)² / (16 A_i |N_i|²)`. The in-plane part of
//!   `Δx_i` at a boundary is the boundary's curvature, not mean curvature.
//!   `N_i = Σ_k (x_{r_k} − x_i) × (x_{r_{k+1}} − x_i)` is summed along the
//!   ordered link, so its faces are oriented consistently with each other;
//!   the energy is even in `N_i`, so the link's direction does not matter.
//! * `A_i K_i = 2π − Σθ` (interior) and, by [`GaussianBoundary`], `0` or
//!   `π − Σθ` at boundary vertices.
//!
//! Each `H_i²` depends on the whole one-ring through `L_i` and `A_i`, so a
//! stencil is the vertex plus its link (7 vertices, 21 degrees of freedom on
//! the lattice). Derivatives: per-face blocks (`L_f`, `A_f`, `N_f` of face
//! `(i, r_k, r_{k+1})`) composed with the outer function by the chain rule
//! ([`crate::ad::compose`]). A face's `L_f = α u + β v`, `A_f = γ` with
//! `α, β, γ` functions of the invariants `(u·u, v·v, u·v)` only: those
//! are differentiated by `num-dual` in 3 variables and composed with the
//! (bilinear) invariants by hand, which is about three times faster than
//! `num-dual` in the face's 6 variables (both are tested to agree).
//!
//! Domain: non-degenerate faces. The mixed area switches formula at right
//! angles (continuous value, jumping derivative).

use std::f64::consts::PI;

use latcon::energy::{Order, Term, TermRole};
use latcon::mesh::TriMesh;

use super::GaussianBoundary;
use nalgebra::SMatrix;

use crate::ad::{compose, values, Block, ExplicitBlock, Jets, Outer, Scalar, Want};
use crate::geometry::{angle_opposite, corner_cotangents, cross3, dot3};
use crate::gram::{gram_block, gram_values, GramFunction, GramJet};
use crate::FemError;

/// The vertex discretisation as a registered entry
/// ([`super::BendingDiscretisation::entry`]).
pub fn entry() -> super::BendingEntry {
    super::BendingEntry {
        name: "vertex",
        build: |mesh, boundary| {
            Ok(super::BendingTerms {
                mean: Box::new(VertexMeanCurvatureTerm::new(mesh)?),
                gaussian: Box::new(VertexGaussianCurvatureTerm::new(mesh, boundary)?),
                per_vertex: true,
            })
        },
    }
}

/// One-ring stencils: for each listed vertex, `[v, r_0, …, r_{d−1}]` with
/// the link in cyclic order (interior) or path order from one boundary
/// neighbour to the other (boundary), as [`TriMesh::vertex_link`] gives it.
#[derive(Debug, Clone)]
pub struct OneRings {
    verts: Vec<usize>,
    offsets: Vec<usize>,
    closed: Vec<bool>,
    max_size: usize,
}

impl OneRings {
    /// Stencils of every vertex of `mesh` that has a face, or only the
    /// interior ones when `interior_only`.
    ///
    /// Fails on a vertex whose faces do not form a single fan (a
    /// non-manifold "bow-tie" vertex).
    pub fn new(mesh: &TriMesh, interior_only: bool) -> Result<Self, FemError> {
        let mut verts = Vec::new();
        let mut offsets = vec![0];
        let mut closed = Vec::new();
        let mut max_size = 0;
        for v in 0..mesh.n_vertices() {
            if mesh.vertex_faces(v).is_empty() {
                continue;
            }
            let (ring, is_closed) = mesh.vertex_link(v);
            if interior_only && !is_closed {
                continue;
            }
            let n_faces = if is_closed {
                ring.len()
            } else {
                ring.len() - 1
            };
            if n_faces != mesh.vertex_faces(v).len() {
                return Err(FemError::NonManifoldVertex(v));
            }
            verts.push(v);
            verts.extend_from_slice(&ring);
            offsets.push(verts.len());
            closed.push(is_closed);
            max_size = max_size.max(ring.len() + 1);
        }
        Ok(Self {
            verts,
            offsets,
            closed,
            max_size,
        })
    }

    pub fn len(&self) -> usize {
        self.closed.len()
    }
    pub fn is_empty(&self) -> bool {
        self.closed.is_empty()
    }
    /// `[v, r_0, …]` of stencil `s`.
    pub fn stencil(&self, s: usize) -> &[usize] {
        &self.verts[self.offsets[s]..self.offsets[s + 1]]
    }
    /// Centre vertex of stencil `s`.
    pub fn centre(&self, s: usize) -> usize {
        self.verts[self.offsets[s]]
    }
    /// Whether stencil `s` is an interior vertex (closed link).
    pub fn is_closed(&self, s: usize) -> bool {
        self.closed[s]
    }
    /// Local faces `[0, 1 + k, 1 + (k + 1) mod d]` of stencil `s`.
    pub fn faces(&self, s: usize) -> impl Iterator<Item = [usize; 3]> {
        let d = self.offsets[s + 1] - self.offsets[s] - 1;
        let n = if self.closed[s] { d } else { d - 1 };
        (0..n).map(move |k| [0, 1 + k, 1 + (k + 1) % d])
    }
    fn max_size(&self) -> usize {
        self.max_size
    }
}

/// Per-face quantities of face `(i, a, b)` at the centre `i` on
/// `(u, v) = (x_a − x_i, x_b − x_i)`: the face's contribution
/// `L_f = cot∠b · u + cot∠a · v` to the cotangent Laplacian, its mixed
/// area `A_f` at `i`, and, with `NORMAL`, its normal `N_f = u × v`.
struct RingFace<const NORMAL: bool>;

fn ring_face<D: Scalar>(r: &[D; 6]) -> ([D; 3], D, [D; 3]) {
    let u = [r[0], r[1], r[2]];
    let v = [r[3], r[4], r[5]];
    let w = [v[0] - u[0], v[1] - u[1], v[2] - u[2]];
    let (qu, qv, qw) = (dot3(&u, &u), dot3(&v, &v), dot3(&w, &w));
    let [cot_b, cot_a, mixed] = corner_cotangents(qu, qv, qw);
    let l = std::array::from_fn(|c| cot_b * u[c] + cot_a * v[c]);
    (l, mixed, cross3(&u, &v))
}

impl Block<6, 4> for RingFace<false> {
    fn eval<D: Scalar>(&self, r: &[D; 6]) -> [D; 4] {
        let (l, a, _) = ring_face(r);
        [l[0], l[1], l[2], a]
    }
}

impl Block<6, 7> for RingFace<true> {
    fn eval<D: Scalar>(&self, r: &[D; 6]) -> [D; 7] {
        let (l, a, n) = ring_face(r);
        [l[0], l[1], l[2], a, n[0], n[1], n[2]]
    }
}

/// The cotangents `(cot∠b, cot∠a)` and the mixed area at `i` of face
/// `(i, a, b)` from the invariants `(u·u, v·v, u·v)`.
struct RingFaceScalars;
impl GramFunction<3> for RingFaceScalars {
    fn eval<D: Scalar>(&self, p: &[D; 3]) -> [D; 3] {
        let (qu, qv) = (p[0], p[1]);
        corner_cotangents(qu, qv, qu + qv - p[2] * 2.0)
    }
}

/// [`RingFace`] with explicit derivatives: `L_f = α u + β v`, `A_f = γ`,
/// `N_f = u × v`, where `α, β, γ` are functions of the invariants
/// `P = (u·u, v·v, u·v)` differentiated by `num-dual` in 3 variables and
/// composed by hand with `∇P` (constant `∇²P`). `P = 4` drops `N_f`.
fn ring_face_explicit<const P: usize>(r: &[f64; 6], want: Want<'_, P>) -> ExplicitBlock<6, P> {
    let u = [r[0], r[1], r[2]];
    let v = [r[3], r[4], r[5]];
    let n = cross3(&u, &v);
    // (L_f, A_f[, N_f]) from f = (α, β, γ)
    let outputs = |f: &[f64; 3]| -> [f64; P] {
        let mut values = [0.0; P];
        for c in 0..3 {
            values[c] = f[0] * u[c] + f[1] * v[c];
        }
        values[3] = f[2];
        if P == 7 {
            values[4..7].copy_from_slice(&n);
        }
        values
    };
    if let Want::Value = want {
        return (
            outputs(&gram_values(&RingFaceScalars, r)),
            SMatrix::zeros(),
            None,
        );
    }
    let w = want.weights();
    let jet = GramJet::new(&RingFaceScalars, r, w.is_some());
    let f = jet.values;
    let values = outputs(&f);
    // ∇α, ∇β, ∇γ over (u, v)
    let grads = jet.jacobian();
    let mut jac = SMatrix::<f64, P, 6>::zeros();
    let eps = |i: usize, j: usize, k: usize| -> f64 {
        match (i, j, k) {
            (0, 1, 2) | (1, 2, 0) | (2, 0, 1) => 1.0,
            (0, 2, 1) | (2, 1, 0) | (1, 0, 2) => -1.0,
            _ => 0.0,
        }
    };
    for c in 0..3 {
        for k in 0..6 {
            jac[(c, k)] = u[c] * grads[(0, k)] + v[c] * grads[(1, k)];
        }
        jac[(c, c)] += f[0];
        jac[(c, 3 + c)] += f[1];
    }
    for k in 0..6 {
        jac[(3, k)] = grads[(2, k)];
    }
    if P == 7 {
        for c in 0..3 {
            for j in 0..3 {
                for k in 0..3 {
                    jac[(4 + c, j)] += eps(c, j, k) * v[k];
                    jac[(4 + c, 3 + k)] += eps(c, j, k) * u[j];
                }
            }
        }
    }
    let Some(w) = w else {
        return (values, jac, None);
    };
    // Σ_c w_c ∇²L_c + w_A ∇²γ + Σ_c w_N,c ∇²N_c
    let wl = [w[0], w[1], w[2]];
    let k = [dot3(&wl, &u), dot3(&wl, &v), w[3]];
    let mut h = jet.weighted_hessian(&k);
    // E ∇αᵀ + ∇α Eᵀ with E = (w_L, 0); F ∇βᵀ + ∇β Fᵀ with F = (0, w_L)
    for c in 0..3 {
        for m in 0..6 {
            h[(c, m)] += wl[c] * grads[(0, m)];
            h[(m, c)] += wl[c] * grads[(0, m)];
            h[(3 + c, m)] += wl[c] * grads[(1, m)];
            h[(m, 3 + c)] += wl[c] * grads[(1, m)];
        }
    }
    if P == 7 {
        for c in 0..3 {
            let wn = w[4 + c];
            for j in 0..3 {
                for kk in 0..3 {
                    let e = wn * eps(c, j, kk);
                    h[(j, 3 + kk)] += e;
                    h[(3 + kk, j)] += e;
                }
            }
        }
    }
    (values, jac, Some(h))
}

/// `A H² = |L|² / (16 A)` from `(L, A)`.
struct InteriorH2;
impl Outer<4> for InteriorH2 {
    fn eval<D: Scalar>(&self, y: &[D; 4]) -> D {
        (y[0] * y[0] + y[1] * y[1] + y[2] * y[2]) / (y[3] * 16.0)
    }
}

/// `A H² = (L·N)² / (16 A |N|²)` from `(L, A, N)`.
struct BoundaryH2;
impl Outer<7> for BoundaryH2 {
    fn eval<D: Scalar>(&self, y: &[D; 7]) -> D {
        let ln = y[0] * y[4] + y[1] * y[5] + y[2] * y[6];
        let nn = y[4] * y[4] + y[5] * y[5] + y[6] * y[6];
        ln * ln / (y[3] * nn * 16.0)
    }
}

/// `∫H² dA` per vertex, the `"bending-H2"` term (weight `2μ`).
///
/// Value of stencil `s`: `A_i H_i²` (length⁰: `H²` is 1/length², `A` is
/// length²). Gradient sign: `∂E/∂x` (minus the force).
#[derive(Debug, Clone)]
pub struct VertexMeanCurvatureTerm {
    rings: OneRings,
}

impl VertexMeanCurvatureTerm {
    /// One stencil per vertex of `mesh` (boundary vertices included, with
    /// the normal part of `Δx`).
    pub fn new(mesh: &TriMesh) -> Result<Self, FemError> {
        Ok(Self {
            rings: OneRings::new(mesh, false)?,
        })
    }
    pub fn rings(&self) -> &OneRings {
        &self.rings
    }
}

impl Term for VertexMeanCurvatureTerm {
    fn name(&self) -> &str {
        "bending-H2"
    }
    fn role(&self) -> TermRole {
        TermRole::BendingMeanCurvature
    }
    fn n_stencils(&self) -> usize {
        self.rings.len()
    }
    fn stencil(&self, s: usize) -> &[usize] {
        self.rings.stencil(s)
    }
    fn max_stencil_size(&self) -> usize {
        self.rings.max_size()
    }
    fn local(&self, s: usize, x: &[f64], order: Order, g: &mut [f64], h: &mut [f64]) -> f64 {
        let n = self.rings.stencil(s).len();
        if self.rings.is_closed(s) {
            compose(&InteriorH2, order, n, g, h, |j: &mut Jets<4>| {
                for f in self.rings.faces(s) {
                    j.add_explicit(ring_face_explicit::<4>, &f, x, [0, 1, 2, 3]);
                }
            })
        } else {
            compose(&BoundaryH2, order, n, g, h, |j: &mut Jets<7>| {
                for f in self.rings.faces(s) {
                    j.add_explicit(ring_face_explicit::<7>, &f, x, [0, 1, 2, 3, 4, 5, 6]);
                }
            })
        }
    }
}

/// The corner angle at the centre of face `(i, a, b)`, from the
/// invariants `(u·u, v·v, u·v)`.
struct CentreAngle;
impl GramFunction<1> for CentreAngle {
    fn eval<D: Scalar>(&self, p: &[D; 3]) -> [D; 1] {
        let (qu, qv) = (p[0], p[1]);
        [angle_opposite(qu, qv, qu + qv - p[2] * 2.0)]
    }
}

/// [`CentreAngle`] as an explicit block.
fn centre_angle(r: &[f64; 6], want: Want<'_, 1>) -> ExplicitBlock<6, 1> {
    gram_block(&CentreAngle, r, want)
}

/// `full − Σθ`.
struct Defect(f64);
impl Outer<1> for Defect {
    fn eval<D: Scalar>(&self, y: &[D; 1]) -> D {
        D::from(self.0) - y[0]
    }
}

/// `∫K dA` per vertex as the angle defect, the `"bending-K"` term (weight
/// `μ̄`), with the boundary treatment of [`GaussianBoundary`].
///
/// Value of stencil `s`: `2π − Σθ` (interior) or `π − Σθ` (boundary, only
/// with [`GaussianBoundary::WithBoundaryDefect`]), dimensionless.
#[derive(Debug, Clone)]
pub struct VertexGaussianCurvatureTerm {
    rings: OneRings,
    boundary: GaussianBoundary,
}

impl VertexGaussianCurvatureTerm {
    pub fn new(mesh: &TriMesh, boundary: GaussianBoundary) -> Result<Self, FemError> {
        let interior_only = boundary == GaussianBoundary::Interior;
        Ok(Self {
            rings: OneRings::new(mesh, interior_only)?,
            boundary,
        })
    }
    pub fn boundary(&self) -> GaussianBoundary {
        self.boundary
    }
    pub fn rings(&self) -> &OneRings {
        &self.rings
    }
}

impl Term for VertexGaussianCurvatureTerm {
    fn name(&self) -> &str {
        "bending-K"
    }
    fn role(&self) -> TermRole {
        TermRole::BendingGaussian
    }
    fn n_stencils(&self) -> usize {
        self.rings.len()
    }
    fn stencil(&self, s: usize) -> &[usize] {
        self.rings.stencil(s)
    }
    fn max_stencil_size(&self) -> usize {
        self.rings.max_size()
    }
    fn local(&self, s: usize, x: &[f64], order: Order, g: &mut [f64], h: &mut [f64]) -> f64 {
        let n = self.rings.stencil(s).len();
        let full = if self.rings.is_closed(s) {
            2.0 * PI
        } else {
            PI
        };
        compose(&Defect(full), order, n, g, h, |j: &mut Jets<1>| {
            for f in self.rings.faces(s) {
                j.add_explicit(centre_angle, &f, x, [0]);
            }
        })
    }
}

/// Per-vertex DDG curvature data from positions: `(A_i, L_i, N_i, Σθ_i)`
/// for stencil `s` (used by [`crate::fields`]).
pub(crate) fn ring_quantities(rings: &OneRings, s: usize, x: &[f64]) -> RingQuantities {
    let st = rings.stencil(s);
    let local: Vec<f64> = st
        .iter()
        .flat_map(|&v| [x[3 * v], x[3 * v + 1], x[3 * v + 2]])
        .collect();
    let y = values::<7>(st.len(), |j| {
        for f in rings.faces(s) {
            j.add(&RingFace::<true>, &f, &local, [0, 1, 2, 3, 4, 5, 6]);
        }
    });
    let angle_sum = values::<1>(st.len(), |j| {
        for f in rings.faces(s) {
            j.add_explicit(centre_angle, &f, &local, [0]);
        }
    })[0];
    RingQuantities {
        laplacian: [y[0], y[1], y[2]],
        area: y[3],
        normal: [y[4], y[5], y[6]],
        angle_sum,
        closed: rings.is_closed(s),
    }
}

pub(crate) struct RingQuantities {
    pub laplacian: [f64; 3],
    pub area: f64,
    pub normal: [f64; 3],
    pub angle_sum: f64,
    pub closed: bool,
}

impl RingQuantities {
    /// `H_i` (interior: `|Δx|/2 ≥ 0`; boundary: `(Δx·n)/2`, signed w.r.t.
    /// the ring's own normal).
    pub fn mean_curvature(&self) -> f64 {
        let l = self.laplacian;
        if self.closed {
            (l[0] * l[0] + l[1] * l[1] + l[2] * l[2]).sqrt() / (4.0 * self.area)
        } else {
            let n = self.normal;
            let nn = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            (l[0] * n[0] + l[1] * n[1] + l[2] * n[2]) / (4.0 * self.area * nn)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::Dual2SVec64;

    /// The corner angle written on the six coordinates (squared edge
    /// lengths formed from them, as before the Gram form).
    struct CentreAngleDirect;
    impl Block<6, 1> for CentreAngleDirect {
        fn eval<D: Scalar>(&self, r: &[D; 6]) -> [D; 1] {
            let u = [r[0], r[1], r[2]];
            let v = [r[3], r[4], r[5]];
            let w = [v[0] - u[0], v[1] - u[1], v[2] - u[2]];
            [angle_opposite(dot3(&u, &u), dot3(&v, &v), dot3(&w, &w))]
        }
    }

    /// The corner angle through the Gram invariants equals `num-dual` in
    /// 6 variables, at acute, right, obtuse and nearly straight (179.4°)
    /// corners.
    /// Fails with the third squared length formed as `u·u + v·v − u·v`.
    #[test]
    fn centre_angle_through_the_gram_invariants_equals_direct_differentiation() {
        for r in [
            [1.0, 0.1, -0.2, 0.4, 1.0, 0.3],
            [1.0, 0.0, 0.0, 0.0, 0.7, 0.0],
            [1.0, 0.2, 0.1, -0.9, 0.3, 0.2],
            [1.0, 0.0, 0.0, -1.0, 0.3, 0.1],
            [1.0, 0.0, 0.0, -1.0, 1e-2, 0.0],
        ] {
            let (v, jac, h) = centre_angle(&r, Want::Hessian(&[0.8]));
            let d: [Dual2SVec64<6>; 6] =
                std::array::from_fn(|i| Dual2SVec64::from_re(r[i]).derivative(i));
            let [o] = CentreAngleDirect.eval(&d);
            assert!((v[0] - o.re).abs() < 1e-14, "{} vs {}", v[0], o.re);
            let g = o.v1.0.unwrap();
            let hd: SMatrix<f64, 6, 6> = o.v2.0.unwrap() * 0.8;
            let scale = hd.amax().max(1.0);
            for k in 0..6 {
                assert!((jac[(0, k)] - g[k]).abs() < 1e-12 * scale, "{k}");
            }
            let err = (h.unwrap() - hd).amax();
            assert!(
                err < 1e-11 * scale,
                "{err:e} at scale {scale:e}: {} vs {hd}",
                h.unwrap()
            );
        }
    }

    /// The hand-composed ring-face derivatives equal `num-dual` in 6
    /// variables on the plain formulas (values, Jacobian, weighted
    /// Hessian), for acute and obtuse faces.
    #[test]
    fn explicit_ring_face_matches_direct_differentiation() {
        let cases = [
            [1.0, 0.1, -0.2, 0.4, 1.0, 0.3],
            [1.0, 0.0, 0.0, 0.5, 0.866, 0.0],
            [1.0, 0.2, 0.1, -0.4, 0.3, 0.2],
            [1.0, 0.0, 0.1, 1.6, 0.3, -0.1],
        ];
        let w = [0.3, -0.7, 1.1, 0.5, -0.2, 0.9, 0.4];
        for r in cases {
            let d: [Dual2SVec64<6>; 6] =
                std::array::from_fn(|i| Dual2SVec64::from_re(r[i]).derivative(i));
            let o = RingFace::<true>.eval(&d);
            let (v, jac, h) = ring_face_explicit::<7>(&r, Want::Hessian(&w));
            let mut hd = SMatrix::<f64, 6, 6>::zeros();
            for p in 0..7 {
                assert!((v[p] - o[p].re).abs() < 1e-14);
                let g = o[p].v1.0.unwrap_or_else(SMatrix::zeros);
                for k in 0..6 {
                    assert!((jac[(p, k)] - g[k]).abs() < 1e-13, "output {p}, {k}");
                }
                hd += o[p].v2.0.unwrap_or_else(SMatrix::zeros) * w[p];
            }
            assert!((h.unwrap() - hd).amax() < 1e-12, "{} vs {hd}", h.unwrap());
            let (v4, jac4, none) = ring_face_explicit::<4>(&r, Want::Jacobian);
            assert!(none.is_none());
            for p in 0..4 {
                assert!((v4[p] - v[p]).abs() < 1e-15);
                for k in 0..6 {
                    assert!((jac4[(p, k)] - jac[(p, k)]).abs() < 1e-14);
                }
            }
        }
    }
}

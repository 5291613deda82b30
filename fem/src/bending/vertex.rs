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
//! `(i, r_k, r_{k+1})`, differentiated with `num-dual` in 6 variables) and
//! the chain rule through the outer function, see [`crate::ad`].
//!
//! Domain: non-degenerate faces. The mixed area switches formula at right
//! angles (continuous value, jumping derivative).

use std::f64::consts::PI;

use latcon::energy::{Order, Term};
use latcon::mesh::TriMesh;

use super::GaussianBoundary;
use crate::ad::{compose, values, Block, Jets, Outer, Scalar};
use crate::geometry::{angle_opposite, cot_opposite, cross3, dot3, mixed_area_corner};
use crate::FemError;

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
    let cot_b = cot_opposite(qv, qw, qu);
    let cot_a = cot_opposite(qu, qw, qv);
    let l = std::array::from_fn(|c| cot_b * u[c] + cot_a * v[c]);
    (l, mixed_area_corner(qu, qv, qw), cross3(&u, &v))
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
                    j.add(&RingFace::<false>, &f, x, [0, 1, 2, 3]);
                }
            })
        } else {
            compose(&BoundaryH2, order, n, g, h, |j: &mut Jets<7>| {
                for f in self.rings.faces(s) {
                    j.add(&RingFace::<true>, &f, x, [0, 1, 2, 3, 4, 5, 6]);
                }
            })
        }
    }
}

/// The corner angle at the centre of face `(i, a, b)`.
struct CentreAngle;
impl Block<6, 1> for CentreAngle {
    fn eval<D: Scalar>(&self, r: &[D; 6]) -> [D; 1] {
        let u = [r[0], r[1], r[2]];
        let v = [r[3], r[4], r[5]];
        let w = [v[0] - u[0], v[1] - u[1], v[2] - u[2]];
        [angle_opposite(dot3(&u, &u), dot3(&v, &v), dot3(&w, &w))]
    }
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
                j.add(&CentreAngle, &f, x, [0]);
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
            j.add(&CentreAngle, &f, &local, [0]);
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

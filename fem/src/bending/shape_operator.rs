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

use latcon::energy::{Order, Term};
use latcon::mesh::TriMesh;

use crate::ad::{atan2, compose, values, Block, Jets, Outer, Scalar};
use crate::geometry::{cross3, dot3, triangle_area};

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

/// Signed dihedral angle of the hinge `(p_{k+1}, p_{k+2}; p_k, o_k)` on the
/// relative coordinates `(e, a, b)` (see the module doc).
struct HingeAngle;
impl Block<9, 1> for HingeAngle {
    fn eval<D: Scalar>(&self, r: &[D; 9]) -> [D; 1] {
        [hinge_angle(
            &[r[0], r[1], r[2]],
            &[r[3], r[4], r[5]],
            &[r[6], r[7], r[8]],
        )]
    }
}

/// `θ = atan2(−|e| det[e, a, b], (e·a)(e·b) − |e|²(a·b))`.
pub(crate) fn hinge_angle<D: Scalar>(e: &[D; 3], a: &[D; 3], b: &[D; 3]) -> D {
    let ee = dot3(e, e);
    let det = dot3(&cross3(e, a), b);
    let s = -(ee.sqrt() * det);
    let c = dot3(e, a) * dot3(e, b) - ee * dot3(a, b);
    atan2(s, c)
}

/// Squared edge lengths `[q0, q1, q2]` of the triangle on `(p1 − p0, p2 − p0)`.
struct FaceSqLengths;
impl Block<6, 3> for FaceSqLengths {
    fn eval<D: Scalar>(&self, r: &[D; 6]) -> [D; 3] {
        let u = [r[0], r[1], r[2]];
        let v = [r[3], r[4], r[5]];
        let w = [v[0] - u[0], v[1] - u[1], v[2] - u[2]];
        [dot3(&w, &w), dot3(&v, &v), dot3(&u, &u)]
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
            j.add(&HingeAngle, &[(k + 1) % 3, (k + 2) % 3, k, o], x, [k]);
        }
    }
    j.add(&FaceSqLengths, &[0, 1, 2], x, [3, 4, 5]);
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
    ($ty:ty, $name:literal, $outer:expr) => {
        impl Term for $ty {
            fn name(&self) -> &str {
                $name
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

hinge_term!(ShapeOperatorMeanTerm, "bending-H2", MeanPart);
hinge_term!(ShapeOperatorGaussianTerm, "bending-K", GaussPart);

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

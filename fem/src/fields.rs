//! Per-vertex and per-face fields computed from positions: curvatures,
//! principal curvatures and directions. (Energy densities come from the
//! model, [`crate::ContinuumModel::vertex_energy_densities`]; area strains
//! and face-to-vertex averages, shared with the lattice, from
//! `latcon::measure`; writing `.vtu` files is done elsewhere.)
//!
//! Lives here: [`vertex_curvatures`] (DDG, the quantities the vertex
//! bending energy uses), [`face_shape_operators`] (the shape-operator
//! discretisation's quantities).
//!
//! Sign conventions: a non-orientable surface has no global normal, so mean
//! curvature is unsigned at interior vertices (`H = |Δx|/2 ≥ 0`) and
//! principal curvatures are given as `κ1 ≥ κ2` with `κ1 + κ2 = 2H`, i.e.
//! relative to the local normal that makes `H ≥ 0`.

use latcon::mesh::TriMesh;

use crate::bending::shape_operator::{face_hinge_data, shape_operator_matrix, HingeStencils};
use crate::bending::vertex::{ring_quantities, OneRings};
use crate::bending::GaussianBoundary;
use crate::geometry::{cross3, dot3, triangle_area};
use crate::FemError;

/// DDG curvatures per vertex (Meyer et al. 2003).
#[derive(Debug, Clone, serde::Serialize)]
pub struct VertexCurvatures {
    /// Mixed Voronoi area `A_i`.
    pub area: Vec<f64>,
    /// `H_i`: `|Δx_i|/2` at interior vertices, the normal part
    /// `(Δx_i·n_i)/2` at boundary vertices (signed w.r.t. the one-ring's
    /// own normal there).
    pub mean: Vec<f64>,
    /// `K_i = defect_i / A_i` at interior vertices; at boundary vertices
    /// `0` with [`GaussianBoundary::Interior`] (consistent with the energy)
    /// or `(π − Σθ)/A_i` with [`GaussianBoundary::WithBoundaryDefect`].
    pub gaussian: Vec<f64>,
    /// Angle defect: `2π − Σθ` (interior), `π − Σθ` (boundary).
    pub angle_defect: Vec<f64>,
    /// `κ1,2 = H ± √max(H² − K, 0)`.
    pub principal: Vec<[f64; 2]>,
    pub boundary: Vec<bool>,
}

impl VertexCurvatures {
    /// `H_i²`.
    pub fn mean_squared(&self) -> Vec<f64> {
        self.mean.iter().map(|h| h * h).collect()
    }
    /// Bending energy density `2μH² + μ̄K` per vertex (per current area).
    pub fn bending_density(&self, splay: f64, saddle_splay: f64) -> Vec<f64> {
        self.mean
            .iter()
            .zip(&self.gaussian)
            .map(|(h, k)| 2.0 * splay * h * h + saddle_splay * k)
            .collect()
    }
}

/// DDG curvatures of every vertex of `mesh` at positions `x` (`3 #V`).
/// Vertices without faces get zeros.
pub fn vertex_curvatures(
    mesh: &TriMesh,
    x: &[f64],
    boundary: GaussianBoundary,
) -> Result<VertexCurvatures, FemError> {
    use std::f64::consts::PI;
    let rings = OneRings::new(mesh, false)?;
    let n = mesh.n_vertices();
    let mut out = VertexCurvatures {
        area: vec![0.0; n],
        mean: vec![0.0; n],
        gaussian: vec![0.0; n],
        angle_defect: vec![0.0; n],
        principal: vec![[0.0; 2]; n],
        boundary: (0..n).map(|v| mesh.is_boundary_vertex(v)).collect(),
    };
    for s in 0..rings.len() {
        let v = rings.centre(s);
        let q = ring_quantities(&rings, s, x);
        let h = q.mean_curvature();
        let defect = if q.closed { 2.0 * PI } else { PI } - q.angle_sum;
        let k = if q.closed || boundary == GaussianBoundary::WithBoundaryDefect {
            defect / q.area
        } else {
            0.0
        };
        let disc = (h * h - k).max(0.0).sqrt();
        out.area[v] = q.area;
        out.mean[v] = h;
        out.gaussian[v] = k;
        out.angle_defect[v] = defect;
        out.principal[v] = [h + disc, h - disc];
    }
    Ok(out)
}

/// Shape-operator quantities per face.
#[derive(Debug, Clone, serde::Serialize)]
pub struct FaceShapeOperators {
    pub area: Vec<f64>,
    /// `H_T = tr S / 2` relative to the face's own normal (sign is
    /// meaningless globally; `H²` is not).
    pub mean: Vec<f64>,
    /// `K_T = det S`.
    pub gaussian: Vec<f64>,
    /// Principal curvatures `κ1 ≥ κ2` (relative to the face's own normal).
    pub principal: Vec<[f64; 2]>,
    /// Unit principal directions (lines: defined up to sign), in 3D.
    pub directions: Vec<[[f64; 3]; 2]>,
}

/// Discrete shape operator of every face of `mesh` at `x` (see
/// [`crate::bending::shape_operator`]).
pub fn face_shape_operators(mesh: &TriMesh, x: &[f64]) -> FaceShapeOperators {
    let st = HingeStencils::new(mesh);
    let nf = mesh.n_faces();
    let mut out = FaceShapeOperators {
        area: Vec::with_capacity(nf),
        mean: Vec::with_capacity(nf),
        gaussian: Vec::with_capacity(nf),
        principal: Vec::with_capacity(nf),
        directions: Vec::with_capacity(nf),
    };
    for (s, f) in mesh.faces().iter().enumerate() {
        let (theta, q) = face_hinge_data(&st, s, x);
        let p = f.map(|v| [x[3 * v], x[3 * v + 1], x[3 * v + 2]]);
        let sm = shape_operator_matrix(&p, &theta);
        // orthonormal tangent basis
        let u = [p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]];
        let v = [p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]];
        let n = cross3(&u, &v);
        let nn = dot3(&n, &n).sqrt();
        let lu = dot3(&u, &u).sqrt();
        let e1 = u.map(|c| c / lu);
        let e2 = cross3(&n.map(|c| c / nn), &e1);
        let proj = |a: &[f64; 3], b: &[f64; 3]| {
            let mut s = 0.0;
            for i in 0..3 {
                for j in 0..3 {
                    s += a[i] * sm[i][j] * b[j];
                }
            }
            s
        };
        let (s11, s12, s22) = (proj(&e1, &e1), proj(&e1, &e2), proj(&e2, &e2));
        let mean = 0.5 * (s11 + s22);
        let disc = (0.25 * (s11 - s22).powi(2) + s12 * s12).sqrt();
        // eigenvector of the larger eigenvalue: angle φ with tan 2φ = 2 s12 / (s11 − s22)
        let phi = 0.5 * (2.0 * s12).atan2(s11 - s22);
        let (c, sn) = (phi.cos(), phi.sin());
        let d1 = std::array::from_fn(|i| c * e1[i] + sn * e2[i]);
        let d2 = std::array::from_fn(|i| -sn * e1[i] + c * e2[i]);
        out.area.push(triangle_area(q[0], q[1], q[2]));
        out.mean.push(mean);
        out.gaussian.push(s11 * s22 - s12 * s12);
        out.principal.push([mean + disc, mean - disc]);
        out.directions.push([d1, d2]);
    }
    out
}

//! Intrinsic triangle geometry: areas, corner angles, cotangents and mixed
//! Voronoi areas from squared edge lengths alone, and the mesh-level
//! quantities built from them.
//!
//! Lives here (STYLE #2, #3): per-triangle kernels generic over the
//! [`Scalar`] type, so the energy kernels differentiate exactly the
//! functions the fields and tests evaluate, and free functions named after
//! the math ([`face_areas`], [`corner_angles`], [`vertex_angle_defects`],
//! [`mixed_voronoi_areas`], [`mean_curvature_normals`]) that loop over one
//! per-element kernel each.
//!
//! Conventions for a triangle `(i, a, b)`: `q_ab` etc. are squared edge
//! lengths; the angle *opposite* the edge of squared length `q_c` between
//! edges `q_a`, `q_b` has `cos γ = (q_a + q_b − q_c) / (2 √(q_a q_b))`.
//! Positions are flat `x[3v + d]`, as everywhere in `latcon`.
//!
//! Reference: M. Meyer, M. Desbrun, P. Schröder, A. H. Barr, *Discrete
//! differential-geometry operators for triangulated 2-manifolds*,
//! Visualization and Mathematics III (2003), §3.3–3.5 and Fig. 4 (mixed
//! area).

use latcon::mesh::TriMesh;

use crate::ad::{atan2, Scalar};

/// `16 A²` of a triangle with squared edge lengths `qa, qb, qc` (Heron's
/// formula in its symmetric form). Negative for lengths violating the
/// triangle inequality.
#[inline]
pub fn area_sq16<D: Scalar>(qa: D, qb: D, qc: D) -> D {
    (qa * qb + qb * qc + qc * qa) * 2.0 - (qa * qa + qb * qb + qc * qc)
}

/// Area of a triangle from its squared edge lengths.
#[inline]
pub fn triangle_area<D: Scalar>(qa: D, qb: D, qc: D) -> D {
    area_sq16(qa, qb, qc).sqrt() * 0.25
}

/// Cotangent of the angle opposite the edge of squared length `qc`
/// (between the edges `qa`, `qb`): `(qa + qb − qc) / (4A)`.
#[inline]
pub fn cot_opposite<D: Scalar>(qa: D, qb: D, qc: D) -> D {
    (qa + qb - qc) / (triangle_area(qa, qb, qc) * 4.0)
}

/// Angle opposite the edge of squared length `qc`: `atan2(4A, qa + qb − qc)`,
/// in `[0, π]`, smooth for non-degenerate triangles (no `acos`).
#[inline]
pub fn angle_opposite<D: Scalar>(qa: D, qb: D, qc: D) -> D {
    atan2(area_sq16(qa, qb, qc).sqrt(), qa + qb - qc)
}

/// Mixed Voronoi area of corner `i` of triangle `(i, a, b)` (Meyer et al.
/// 2003, Fig. 4), from `q_ia`, `q_ib`, `q_ab`:
///
/// * non-obtuse triangle: the Voronoi area `(q_ia cot∠b + q_ib cot∠a) / 8`;
/// * obtuse at `i`: `A/2`; obtuse elsewhere: `A/4`.
///
/// The three cases agree at right angles, so the area is continuous; its
/// derivative jumps there (the case is chosen on the real part).
pub fn mixed_area_corner<D: Scalar>(q_ia: D, q_ib: D, q_ab: D) -> D {
    corner_cotangents(q_ia, q_ib, q_ab)[2]
}

/// `[cot∠b, cot∠a, mixed area at i]` of triangle `(i, a, b)` from `q_ia`,
/// `q_ib`, `q_ab`: [`cot_opposite`] of the two angles facing the edges at
/// `i` and [`mixed_area_corner`], with the area evaluated once (the
/// cotangent Laplacian's per-face data).
pub fn corner_cotangents<D: Scalar>(q_ia: D, q_ib: D, q_ab: D) -> [D; 3] {
    let area = triangle_area(q_ia, q_ib, q_ab);
    let inv_4a = (area * 4.0).recip();
    // angle at b is opposite edge ia; angle at a is opposite edge ib
    let cot_b = (q_ib + q_ab - q_ia) * inv_4a;
    let cot_a = (q_ia + q_ab - q_ib) * inv_4a;
    let (a, b, c) = (q_ia.re(), q_ib.re(), q_ab.re());
    let mixed = if a + b < c {
        area * 0.5
    } else if a + c < b || b + c < a {
        area * 0.25
    } else {
        (q_ia * cot_b + q_ib * cot_a) * 0.125
    };
    [cot_b, cot_a, mixed]
}

#[inline]
pub(crate) fn sub3<D: Scalar>(a: &[D], b: &[D]) -> [D; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
#[inline]
pub(crate) fn dot3<D: Scalar>(a: &[D; 3], b: &[D; 3]) -> D {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
#[inline]
pub(crate) fn cross3<D: Scalar>(a: &[D; 3], b: &[D; 3]) -> [D; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn position(x: &[f64], v: usize) -> [f64; 3] {
    [x[3 * v], x[3 * v + 1], x[3 * v + 2]]
}

/// Squared edge lengths of face `(p0, p1, p2)` as `[q0, q1, q2]`, `q_k` the
/// edge opposite corner `k` (the `face_edges` convention of `TriMesh`).
pub fn face_sq_lengths(x: &[f64], face: [usize; 3]) -> [f64; 3] {
    let p = face.map(|v| position(x, v));
    std::array::from_fn(|k| {
        let d = sub3(&p[(k + 2) % 3], &p[(k + 1) % 3]);
        dot3(&d, &d)
    })
}

/// Area of every face.
///
/// * `mesh`: connectivity; `x`: positions (`3 · n_vertices`).
/// * returns `#F` areas, in the units of `x` squared.
pub fn face_areas(mesh: &TriMesh, x: &[f64]) -> Vec<f64> {
    mesh.faces()
        .iter()
        .map(|&f| {
            let q = face_sq_lengths(x, f);
            triangle_area(q[0], q[1], q[2])
        })
        .collect()
}

/// Corner angles of every face: `angles[f][k]` is the angle at corner `k`
/// (vertex `faces[f][k]`), in radians. The three sum to `π`.
pub fn corner_angles(mesh: &TriMesh, x: &[f64]) -> Vec<[f64; 3]> {
    mesh.faces()
        .iter()
        .map(|&f| {
            let q = face_sq_lengths(x, f);
            std::array::from_fn(|k| angle_opposite(q[(k + 1) % 3], q[(k + 2) % 3], q[k]))
        })
        .collect()
}

/// Angle defect of every vertex: `2π − Σθ` at interior vertices and
/// `π − Σθ` at boundary vertices (the turning angle of the boundary, i.e.
/// the discrete geodesic curvature `∫κ_g ds` there).
///
/// Discrete Gauss–Bonnet: the sum over all vertices is exactly `2πχ`,
/// because each face's angles sum to `π` and `V − E + F = χ`
/// (`2E = 3F + E_b`, `V_b = E_b` on a manifold mesh). The interior sum alone,
/// the discrete `∫K dA`, is therefore `2πχ − Σ_boundary(π − Σθ)`: on a free
/// boundary sheet the Gaussian-curvature energy is a boundary effect.
pub fn vertex_angle_defects(mesh: &TriMesh, x: &[f64]) -> Vec<f64> {
    use std::f64::consts::PI;
    let mut sum = vec![0.0; mesh.n_vertices()];
    for (f, ang) in mesh.faces().iter().zip(corner_angles(mesh, x)) {
        for k in 0..3 {
            sum[f[k]] += ang[k];
        }
    }
    (0..mesh.n_vertices())
        .map(|v| {
            let full = if mesh.is_boundary_vertex(v) {
                PI
            } else {
                2.0 * PI
            };
            full - sum[v]
        })
        .collect()
}

/// Mixed Voronoi area `A_i` of every vertex (Meyer et al. 2003, Fig. 4).
/// The areas tile the surface: `Σ_i A_i = Σ_f A_f`.
pub fn mixed_voronoi_areas(mesh: &TriMesh, x: &[f64]) -> Vec<f64> {
    let mut area = vec![0.0; mesh.n_vertices()];
    for &f in mesh.faces() {
        let q = face_sq_lengths(x, f);
        for k in 0..3 {
            // corner k: edges to k+1 (opposite k+2) and to k+2 (opposite k+1)
            area[f[k]] += mixed_area_corner(q[(k + 2) % 3], q[(k + 1) % 3], q[k]);
        }
    }
    area
}

/// Cotangent Laplacian of the positions, unnormalised:
/// `L_i = Σ_j (cot α_ij + cot β_ij)(x_j − x_i)` (one cotangent on boundary
/// edges). `Δx_i = L_i / (2 A_i)` is the mean-curvature normal `2 H_i n_i`
/// of Meyer et al. 2003, eq. (8) (sign: pointing to the centre of
/// curvature).
///
/// Returns `#V` vectors in units of length.
pub fn cotan_laplacian(mesh: &TriMesh, x: &[f64]) -> Vec<[f64; 3]> {
    let mut out = vec![[0.0; 3]; mesh.n_vertices()];
    for &f in mesh.faces() {
        let q = face_sq_lengths(x, f);
        for k in 0..3 {
            let (a, b) = (f[(k + 1) % 3], f[(k + 2) % 3]);
            // edge (a, b) is opposite corner k
            let w = cot_opposite(q[(k + 1) % 3], q[(k + 2) % 3], q[k]);
            let d = sub3(&position(x, b), &position(x, a));
            for c in 0..3 {
                out[a][c] += w * d[c];
                out[b][c] -= w * d[c];
            }
        }
    }
    out
}

/// Mean-curvature normals `Δx_i = L_i / (2 A_i)` (see [`cotan_laplacian`]),
/// `|Δx_i| = 2H_i` at interior vertices.
pub fn mean_curvature_normals(mesh: &TriMesh, x: &[f64]) -> Vec<[f64; 3]> {
    let l = cotan_laplacian(mesh, x);
    let a = mixed_voronoi_areas(mesh, x);
    l.iter()
        .zip(&a)
        .map(|(l, &a)| l.map(|c| c / (2.0 * a)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn right_triangle_closed_forms() {
        // legs 3 and 4, hypotenuse 5: area 6, angle opposite 3 is atan(3/4)
        let (a, b, c) = (9.0, 16.0, 25.0);
        assert!((triangle_area(a, b, c) - 6.0f64).abs() < 1e-14);
        assert!((angle_opposite(b, c, a) - (0.75f64).atan()).abs() < 1e-15);
        assert!((angle_opposite(a, b, c) - PI / 2.0).abs() < 1e-15);
        assert!((cot_opposite(b, c, a) - 4.0 / 3.0).abs() < 1e-14);
        // right angle at i: mixed area is A/2 from every branch
        assert!((mixed_area_corner(a, b, c) - 3.0).abs() < 1e-14);
        // right angle at a (corner i has legs q_ia = 16 ... )
        assert!((mixed_area_corner(16.0f64, 25.0, 9.0) - 1.5).abs() < 1e-14);
    }

    /// `i = (0, 0)`, `a = (2, 0)`, `b = (0.5, 1.5)`: cot∠b = 1/2, cot∠a = 1
    /// (from the corners' dot and cross products), all acute, so the mixed
    /// area is the Voronoi area `(4 · ½ + 2.5 · 1)/8`. Then the 3-4-5
    /// triangle with its right angle at `a`. Fails with the two cotangents'
    /// numerators swapped.
    #[test]
    fn corner_cotangents_closed_forms() {
        let [cot_b, cot_a, mixed] = corner_cotangents(4.0f64, 2.5, 4.5);
        assert!((cot_b - 0.5).abs() < 1e-15, "{cot_b}");
        assert!((cot_a - 1.0).abs() < 1e-15, "{cot_a}");
        assert!((mixed - 0.5625).abs() < 1e-15, "{mixed}");
        let [cot_b, cot_a, mixed] = corner_cotangents(16.0f64, 25.0, 9.0);
        assert!((cot_b - 0.75).abs() < 1e-15 && cot_a.abs() < 1e-15);
        assert!((mixed - 1.5).abs() < 1e-14);
    }

    #[test]
    fn equilateral_voronoi_area_is_a_third() {
        let a = mixed_area_corner(1.0, 1.0, 1.0);
        assert!((a - 3f64.sqrt() / 12.0).abs() < 1e-15);
    }
}

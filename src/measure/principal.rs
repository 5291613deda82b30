//! Principal curvature directions per vertex, orientation-free (issue 14
//! item 3: lines of curvature and rulings on the sheets).
//!
//! Lives here: [`principal_directions`] and its result
//! [`PrincipalDirections`]. At each vertex a Monge patch
//! `h = d u + e w + ½ a u² + b u w + ½ c w²` is fitted by least squares to
//! the neighbours (the 1-ring, with the 2-ring added where the 1-ring has
//! fewer than six points, as on the boundary), in a frame whose normal is
//! the area-weighted mean of the incident face normals, each flipped to
//! agree with the first's. The shape operator `S = I⁻¹ II` of the patch
//! at the vertex (`I`, `II` its first and second fundamental forms) gives
//! the principal curvatures and directions.
//!
//! **No orientation is assumed.** A vertex's neighbourhood is orientable
//! even on the Möbius band, and the local normal's sign is arbitrary: it
//! flips both curvatures' signs and leaves the directions. So the result
//! orders the two by `|κ|` — the *bending* direction (largest `|κ|`) and
//! the *ruling* direction (smallest; the straight line of a developable
//! surface) — and gives directions as line fields (unit vectors whose sign
//! is arbitrary) with unsigned curvatures. Where the fit is singular (too
//! few or collinear neighbours, a degenerate normal) the vertex gets NaN.

use nalgebra::{Matrix5, Vector5};

use crate::mesh::TriMesh;
use crate::vec3::{cross, dot, scale, sub};

/// Per-vertex principal directions and `|κ|` (module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct PrincipalDirections {
    /// Unit direction of largest `|κ|` (sign arbitrary).
    pub bending: Vec<[f64; 3]>,
    /// Unit direction of smallest `|κ|` (sign arbitrary).
    pub ruling: Vec<[f64; 3]>,
    /// Largest `|κ|`.
    pub bending_curvature: Vec<f64>,
    /// Smallest `|κ|`.
    pub ruling_curvature: Vec<f64>,
}

fn normalised(a: [f64; 3]) -> Option<[f64; 3]> {
    let n = dot(a, a).sqrt();
    (n > 0.0 && n.is_finite()).then(|| scale(a, 1.0 / n))
}

/// The principal directions of the shape `x` (one position per vertex of
/// `mesh`), module doc.
///
/// # Panics
/// If `x.len() != mesh.n_vertices()`.
pub fn principal_directions(mesh: &TriMesh, x: &[[f64; 3]]) -> PrincipalDirections {
    assert_eq!(x.len(), mesh.n_vertices(), "one position per vertex");
    let nan = [f64::NAN; 3];
    let mut out = PrincipalDirections {
        bending: vec![nan; x.len()],
        ruling: vec![nan; x.len()],
        bending_curvature: vec![f64::NAN; x.len()],
        ruling_curvature: vec![f64::NAN; x.len()],
    };
    for v in 0..x.len() {
        if let Some((kb, db, kr, dr)) = at_vertex(mesh, x, v) {
            out.bending[v] = db;
            out.ruling[v] = dr;
            out.bending_curvature[v] = kb;
            out.ruling_curvature[v] = kr;
        }
    }
    out
}

/// The vertex normal: area-weighted face normals, each flipped to agree
/// with the first incident face's.
fn local_normal(mesh: &TriMesh, x: &[[f64; 3]], v: usize) -> Option<[f64; 3]> {
    let mut reference: Option<[f64; 3]> = None;
    let mut sum = [0.0; 3];
    for &f in mesh.vertex_faces(v) {
        let [a, b, c] = mesh.faces()[f];
        let n = cross(sub(x[b], x[a]), sub(x[c], x[a]));
        let r = *reference.get_or_insert(n);
        let s = if dot(n, r) < 0.0 { -1.0 } else { 1.0 };
        sum = [sum[0] + s * n[0], sum[1] + s * n[1], sum[2] + s * n[2]];
    }
    normalised(sum)
}

/// The neighbours fitted at `v`: the 1-ring, plus the 2-ring if the
/// 1-ring has fewer than six points.
fn fit_points(mesh: &TriMesh, v: usize) -> Vec<usize> {
    let mut points: Vec<usize> = mesh.vertex_neighbours(v).to_vec();
    if points.len() < 6 {
        let ring: Vec<usize> = points.clone();
        for u in ring {
            points.extend(
                mesh.vertex_neighbours(u)
                    .iter()
                    .copied()
                    .filter(|&w| w != v),
            );
        }
        points.sort_unstable();
        points.dedup();
    }
    points
}

/// `(|κ|_bending, bending direction, |κ|_ruling, ruling direction)` at `v`.
fn at_vertex(mesh: &TriMesh, x: &[[f64; 3]], v: usize) -> Option<(f64, [f64; 3], f64, [f64; 3])> {
    let n = local_normal(mesh, x, v)?;
    let helper = if n[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let t1 = normalised(cross(n, helper))?;
    let t2 = cross(n, t1);
    let points = fit_points(mesh, v);
    if points.len() < 5 {
        return None;
    }
    // least squares h = d u + e w + ½ a u² + b u w + ½ c w², scaled by the
    // mean neighbour distance so the normal equations are well balanced
    let spread = points
        .iter()
        .map(|&p| dot(sub(x[p], x[v]), sub(x[p], x[v])).sqrt())
        .sum::<f64>()
        / points.len() as f64;
    if spread.is_nan() || spread <= 0.0 {
        return None;
    }
    let mut ata = Matrix5::<f64>::zeros();
    let mut atb = Vector5::<f64>::zeros();
    for &p in &points {
        let q = scale(sub(x[p], x[v]), 1.0 / spread);
        let (u, w, h) = (dot(q, t1), dot(q, t2), dot(q, n));
        let row = Vector5::new(u, w, 0.5 * u * u, u * w, 0.5 * w * w);
        ata += row * row.transpose();
        atb += row * h;
    }
    let coef = ata.cholesky()?.solve(&atb);
    let (d, e) = (coef[0], coef[1]);
    let (a, b, c) = (coef[2] / spread, coef[3] / spread, coef[4] / spread);
    // Monge patch r(u, w) = u t1 + w t2 + h n at the vertex
    let ru = [t1[0] + d * n[0], t1[1] + d * n[1], t1[2] + d * n[2]];
    let rw = [t2[0] + e * n[0], t2[1] + e * n[1], t2[2] + e * n[2]];
    let (g11, g12, g22) = (1.0 + d * d, d * e, 1.0 + e * e);
    let root = (1.0 + d * d + e * e).sqrt();
    let (h11, h12, h22) = (a / root, b / root, c / root);
    // S = I⁻¹ II (2×2)
    let det = g11 * g22 - g12 * g12;
    let s = [
        [(g22 * h11 - g12 * h12) / det, (g22 * h12 - g12 * h22) / det],
        [(g11 * h12 - g12 * h11) / det, (g11 * h22 - g12 * h12) / det],
    ];
    let half_trace = 0.5 * (s[0][0] + s[1][1]);
    let disc = (half_trace * half_trace - (s[0][0] * s[1][1] - s[0][1] * s[1][0])).max(0.0);
    let (k1, k2) = (half_trace + disc.sqrt(), half_trace - disc.sqrt());
    let direction = |k: f64| -> [f64; 3] {
        // (S − k I) y = 0: y from the row of larger norm
        let r0 = [s[0][1], k - s[0][0]];
        let r1 = [k - s[1][1], s[1][0]];
        let y = if r0[0].hypot(r0[1]) >= r1[0].hypot(r1[1]) {
            r0
        } else {
            r1
        };
        let t = [
            y[0] * ru[0] + y[1] * rw[0],
            y[0] * ru[1] + y[1] * rw[1],
            y[0] * ru[2] + y[1] * rw[2],
        ];
        normalised(t).unwrap_or(t1)
    };
    let (kb, kr) = if k1.abs() >= k2.abs() {
        (k1, k2)
    } else {
        (k2, k1)
    };
    let db = direction(kb);
    // the ruling direction: perpendicular to the bending one in the
    // patch's tangent plane (principal directions are orthogonal; this
    // also covers umbilics, where any pair is principal)
    let normal = normalised(cross(ru, rw))?;
    let dr = normalised(cross(normal, db))?;
    Some((kb.abs(), db, kr.abs(), dr))
}

#[cfg(test)]
mod tests;

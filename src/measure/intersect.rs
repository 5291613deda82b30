//! Self-intersection detection of a triangle mesh.
//!
//! Lives here: [`self_intersections`] (count the intersecting pairs of faces
//! that share no vertex) and [`triangles_intersect`] (the triangle–triangle
//! predicate it uses).
//!
//! Broad phase: a uniform grid of cubic cells (edge `h` = the mean of the
//! faces' largest bounding-box extents, enlarged if faces would occupy more
//! than 64 cells each on average). Each face is binned into every cell its
//! bounding box touches; a pair is tested once, in the lowest cell the two
//! boxes share, and only if the boxes overlap. Cost is about linear in the
//! number of faces for a mesh of evenly sized faces.
//!
//! Narrow phase: the interval test of Möller (1997), "A fast triangle-triangle
//! intersection test", J. Graphics Tools 2(2): signed distances of each
//! triangle's vertices to the other's plane reject separated pairs; otherwise
//! each triangle cuts the other's plane in a segment on the common line, and
//! the triangles meet iff the two segments overlap. Coplanar pairs are tested
//! in 2D (edge–edge crossings and vertex containment). Distances within
//! `tolerance · ℓ` (`ℓ` the pair's longest edge) count as zero, so touching
//! counts as intersecting.
//!
//! Orientation-free: plane normals are used only through the signs of
//! distances *within one pair*, and flipping a face's vertex order flips its
//! normal and every sign together, so the answer is the same (the Möbius
//! band has no consistent orientation).
//!
//! Not counted: pairs sharing a vertex (or an edge). A fold through a shared
//! vertex is therefore missed; on a lattice it always shows up in
//! vertex-disjoint faces nearby as well. Zero-area faces (area below
//! `tolerance · ℓ²`) have no plane and are skipped; they are counted in
//! [`IntersectionReport::degenerate_faces`].

use std::collections::HashMap;

use nalgebra::{Vector2, Vector3};

use crate::mesh::TriMesh;

/// Tolerances and reporting options of [`self_intersections`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct IntersectParams {
    /// Relative tolerance: distances below `tolerance · ℓ` are zero.
    /// Default `1e-10`.
    pub tolerance: f64,
    /// How many intersecting pairs to list (the count is always complete).
    /// Default `16`.
    pub max_reported: usize,
}

impl Default for IntersectParams {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_reported: 16,
        }
    }
}

/// Result of [`self_intersections`].
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct IntersectionReport {
    /// Number of intersecting face pairs sharing no vertex.
    pub count: usize,
    /// The first `max_reported` of them, `[f, g]` with `f < g`, in
    /// lexicographic order.
    pub pairs: Vec<[usize; 2]>,
    /// Vertex-disjoint pairs whose bounding boxes overlap (narrow-phase
    /// tests run).
    pub tested_pairs: usize,
    /// Faces skipped for having (numerically) zero area.
    pub degenerate_faces: usize,
}

/// Counts the pairs of vertex-disjoint faces of `mesh` that intersect at
/// positions `x`.
///
/// # Arguments
/// * `mesh` — connectivity (any orientation, orientable or not);
/// * `x` — one `[x, y, z]` per vertex;
/// * `params` — tolerance and how many pairs to list.
///
/// # Panics
/// If `x.len() != mesh.n_vertices()`.
pub fn self_intersections(
    mesh: &TriMesh,
    x: &[[f64; 3]],
    params: &IntersectParams,
) -> IntersectionReport {
    assert_eq!(x.len(), mesh.n_vertices(), "one position per vertex");
    let faces = mesh.faces();
    let nf = faces.len();
    let tri = |f: usize| faces[f].map(|v| x[v]);

    // Bounding boxes, inflated by the tolerance; degenerate faces.
    let mut lo = vec![[0.0; 3]; nf];
    let mut hi = vec![[0.0; 3]; nf];
    let mut skip = vec![false; nf];
    let mut extent_sum = 0.0;
    for f in 0..nf {
        let t = tri(f);
        let ell = longest_edge(&t);
        let n = normal(&t);
        let has_area = n.norm() > params.tolerance * ell * ell; // false on NaN
        skip[f] = !has_area || !ell.is_finite();
        let pad = params.tolerance * ell;
        let mut ext = 0.0f64;
        for d in 0..3 {
            let mn = t.iter().map(|p| p[d]).fold(f64::INFINITY, f64::min);
            let mx = t.iter().map(|p| p[d]).fold(f64::NEG_INFINITY, f64::max);
            lo[f][d] = mn - pad;
            hi[f][d] = mx + pad;
            ext = ext.max(mx - mn);
        }
        if !skip[f] {
            extent_sum += ext;
        }
    }
    let degenerate_faces = skip.iter().filter(|&&s| s).count();
    let live: Vec<usize> = (0..nf).filter(|&f| !skip[f]).collect();
    if live.len() < 2 {
        return IntersectionReport {
            count: 0,
            pairs: Vec::new(),
            tested_pairs: 0,
            degenerate_faces,
        };
    }
    let mut origin = [f64::INFINITY; 3];
    for &f in &live {
        for d in 0..3 {
            origin[d] = origin[d].min(lo[f][d]);
        }
    }
    let mut h = extent_sum / live.len() as f64;
    if h.is_nan() || h <= 0.0 {
        h = 1.0;
    }
    let cell_range = |f: usize, h: f64| -> ([i64; 3], [i64; 3]) {
        let a = [0, 1, 2].map(|d| ((lo[f][d] - origin[d]) / h).floor() as i64);
        let b = [0, 1, 2].map(|d| ((hi[f][d] - origin[d]) / h).floor() as i64);
        (a, b)
    };
    // Enlarge cells until faces occupy at most 64 cells each on average.
    loop {
        let cells: f64 = live
            .iter()
            .map(|&f| {
                let (a, b) = cell_range(f, h);
                (0..3).map(|d| (b[d] - a[d] + 1) as f64).product::<f64>()
            })
            .sum();
        if cells <= 64.0 * live.len() as f64 {
            break;
        }
        h *= 2.0;
    }

    let mut grid: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
    let ranges: Vec<([i64; 3], [i64; 3])> = (0..nf).map(|f| cell_range(f, h)).collect();
    for &f in &live {
        let (a, b) = ranges[f];
        for i in a[0]..=b[0] {
            for j in a[1]..=b[1] {
                for k in a[2]..=b[2] {
                    grid.entry([i, j, k]).or_default().push(f);
                }
            }
        }
    }

    let mut hits: Vec<[usize; 2]> = Vec::new();
    let mut tested_pairs = 0;
    for (cell, members) in &grid {
        for (ia, &f) in members.iter().enumerate() {
            for &g in &members[ia + 1..] {
                // test each pair once: in the lowest cell both boxes touch
                let owner = [0, 1, 2].map(|d| ranges[f].0[d].max(ranges[g].0[d]));
                if owner != *cell {
                    continue;
                }
                if (0..3).any(|d| lo[f][d] > hi[g][d] || lo[g][d] > hi[f][d]) {
                    continue;
                }
                if faces[f].iter().any(|v| faces[g].contains(v)) {
                    continue;
                }
                tested_pairs += 1;
                if triangles_intersect(&tri(f), &tri(g), params.tolerance) {
                    hits.push([f.min(g), f.max(g)]);
                }
            }
        }
    }
    hits.sort_unstable();
    let count = hits.len();
    hits.truncate(params.max_reported);
    IntersectionReport {
        count,
        pairs: hits,
        tested_pairs,
        degenerate_faces,
    }
}

/// Whether two triangles intersect (touching within tolerance counts).
///
/// # Arguments
/// * `p`, `q` — the triangles' vertices, `[[x, y, z]; 3]` each, in any order;
/// * `tolerance` — relative: distances below `tolerance · ℓ` (`ℓ` the
///   longest edge of the two) count as zero.
///
/// Purely geometric: shared vertices are not special here (a pair sharing a
/// vertex always "intersects"). A zero-area triangle never intersects.
pub fn triangles_intersect(p: &[[f64; 3]; 3], q: &[[f64; 3]; 3], tolerance: f64) -> bool {
    let ell = longest_edge(p).max(longest_edge(q));
    if !(ell > 0.0 && ell.is_finite()) {
        return false;
    }
    let eps = tolerance * ell;
    let np = normal(p);
    let nq = normal(q);
    if !(np.norm() > tolerance * ell * ell && nq.norm() > tolerance * ell * ell) {
        return false;
    }
    let pv = p.map(Vector3::from);
    let qv = q.map(Vector3::from);

    // Signed distances of p's vertices to q's plane, and vice versa.
    let dp = plane_distances(&pv, &qv[0], &nq.normalize(), eps);
    if dp.iter().all(|&d| d > 0.0) || dp.iter().all(|&d| d < 0.0) {
        return false;
    }
    if dp.iter().all(|&d| d == 0.0) {
        return coplanar_intersect(&pv, &qv, &np, eps);
    }
    let dq = plane_distances(&qv, &pv[0], &np.normalize(), eps);
    if dq.iter().all(|&d| d > 0.0) || dq.iter().all(|&d| d < 0.0) {
        return false;
    }
    if dq.iter().all(|&d| d == 0.0) {
        return coplanar_intersect(&pv, &qv, &np, eps);
    }

    // Each triangle cuts the other's plane in a segment on the common line.
    let sp = plane_cut(&pv, &dp);
    let sq = plane_cut(&qv, &dq);
    let (a, b) = (sp[1] - sp[0], sq[1] - sq[0]);
    let dir = if a.norm() >= b.norm() { a } else { b };
    let len = dir.norm();
    if len <= eps {
        // both segments are (nearly) points
        return (sp[0] - sq[0]).norm() <= eps;
    }
    let dir = dir / len;
    let (p0, p1) = minmax(sp[0].dot(&dir), sp[1].dot(&dir));
    let (q0, q1) = minmax(sq[0].dot(&dir), sq[1].dot(&dir));
    p1 >= q0 - eps && q1 >= p0 - eps
}

fn longest_edge(t: &[[f64; 3]; 3]) -> f64 {
    let v = t.map(Vector3::from);
    (v[1] - v[0])
        .norm()
        .max((v[2] - v[1]).norm())
        .max((v[0] - v[2]).norm())
}

/// `(t₁ − t₀) × (t₂ − t₀)`: twice the area times the face's own normal.
fn normal(t: &[[f64; 3]; 3]) -> Vector3<f64> {
    let v = t.map(Vector3::from);
    (v[1] - v[0]).cross(&(v[2] - v[0]))
}

/// Signed distances to the plane through `origin` with unit normal `n`,
/// snapped to zero within `eps`.
fn plane_distances(
    v: &[Vector3<f64>; 3],
    origin: &Vector3<f64>,
    n: &Vector3<f64>,
    eps: f64,
) -> [f64; 3] {
    v.map(|p| {
        let d = n.dot(&(p - origin));
        if d.abs() <= eps {
            0.0
        } else {
            d
        }
    })
}

/// The segment in which triangle `v` meets the plane it has signed
/// distances `d` to (not all zero, not all of one strict sign). Returns its
/// two end points (equal if the triangle only touches the plane).
fn plane_cut(v: &[Vector3<f64>; 3], d: &[f64; 3]) -> [Vector3<f64>; 2] {
    let mut pts: Vec<Vector3<f64>> = Vec::with_capacity(2);
    for i in 0..3 {
        if d[i] == 0.0 {
            pts.push(v[i]);
        }
    }
    for (i, j) in [(0, 1), (1, 2), (2, 0)] {
        if d[i] * d[j] < 0.0 {
            let s = d[i] / (d[i] - d[j]);
            pts.push(v[i] + (v[j] - v[i]) * s);
        }
    }
    match pts.len() {
        1 => [pts[0], pts[0]],
        _ => [pts[0], pts[1]],
    }
}

fn minmax(a: f64, b: f64) -> (f64, f64) {
    if a <= b {
        (a, b)
    } else {
        (b, a)
    }
}

/// 2D test of two coplanar triangles: drop the largest component of `n`.
fn coplanar_intersect(
    p: &[Vector3<f64>; 3],
    q: &[Vector3<f64>; 3],
    n: &Vector3<f64>,
    eps: f64,
) -> bool {
    let k = n.iamax();
    let (i, j) = ((k + 1) % 3, (k + 2) % 3);
    let p2 = p.map(|v| Vector2::new(v[i], v[j]));
    let q2 = q.map(|v| Vector2::new(v[i], v[j]));
    // orientation values are areas: compare with eps · ℓ
    let ell = p2
        .iter()
        .chain(&q2)
        .flat_map(|a| p2.iter().chain(&q2).map(move |b| (a - b).norm()))
        .fold(0.0f64, f64::max);
    let tol = eps * ell;
    for a in 0..3 {
        for b in 0..3 {
            if segments_meet(&p2[a], &p2[(a + 1) % 3], &q2[b], &q2[(b + 1) % 3], tol) {
                return true;
            }
        }
    }
    inside(&p2[0], &q2, tol) || inside(&q2[0], &p2, tol)
}

/// Orientation `(b − a) × (c − a)`, snapped to zero within `tol`.
fn orient(a: &Vector2<f64>, b: &Vector2<f64>, c: &Vector2<f64>, tol: f64) -> f64 {
    let u = b - a;
    let v = c - a;
    let o = u.x * v.y - u.y * v.x;
    if o.abs() <= tol {
        0.0
    } else {
        o
    }
}

fn segments_meet(
    a: &Vector2<f64>,
    b: &Vector2<f64>,
    c: &Vector2<f64>,
    d: &Vector2<f64>,
    tol: f64,
) -> bool {
    let o1 = orient(a, b, c, tol);
    let o2 = orient(a, b, d, tol);
    let o3 = orient(c, d, a, tol);
    let o4 = orient(c, d, b, tol);
    if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
        return true;
    }
    let on = |p: &Vector2<f64>, q: &Vector2<f64>, r: &Vector2<f64>| {
        // r collinear with p–q: inside its bounding box?
        let slack = tol / (q - p).norm().max(f64::MIN_POSITIVE);
        r.x >= p.x.min(q.x) - slack
            && r.x <= p.x.max(q.x) + slack
            && r.y >= p.y.min(q.y) - slack
            && r.y <= p.y.max(q.y) + slack
    };
    (o1 == 0.0 && on(a, b, c))
        || (o2 == 0.0 && on(a, b, d))
        || (o3 == 0.0 && on(c, d, a))
        || (o4 == 0.0 && on(c, d, b))
}

/// Whether `p` lies in the triangle `t` (boundary included).
fn inside(p: &Vector2<f64>, t: &[Vector2<f64>; 3], tol: f64) -> bool {
    let o = [0, 1, 2].map(|k| orient(&t[k], &t[(k + 1) % 3], p, tol));
    o.iter().all(|&v| v >= 0.0) || o.iter().all(|&v| v <= 0.0)
}

#[cfg(test)]
mod tests;

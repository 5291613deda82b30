//! The hinge shape operator on a mesh inscribed in a sphere, from the
//! geometry alone: exact hinge angles from circumcentres, and the
//! leading-order error of `H` as a function of the triangles' angles.
//!
//! # Derivation
//!
//! A triangle `T` with its vertices on the sphere `|p| = R` lies in a plane
//! whose closest point to the centre is its circumcentre `c_T` (the foot
//! of the perpendicular is equidistant from the three vertices), so its
//! unit normal is `c_T/|c_T|` and the hinge angle across the edge shared
//! with `T'` is exactly `θ = ±∠(c_T, c_T')` (negative at a reflex edge,
//! where `T'`'s far vertex lies above `T`'s plane). The shape operator's mean
//! curvature is `H_T = Σ_k l_k θ_k / (4 A_T)` (`tr S / 2`,
//! `fem/src/bending/shape_operator.rs`).
//!
//! To leading order `θ_k = d_k / R (1 + O(h²))` with `d_k = |c_T − c_T'|`
//! (`|c_T| = R(1 − O(h²))`, chord against angle), and both circumcentres
//! lie on the perpendicular bisector of the shared edge, at signed
//! distances `(l_k/2) cot α_k`, `(l_k/2) cot α'_k` from its midpoint on
//! either side (`α_k`, `α'_k` the angles opposite the edge in `T`, `T'`):
//! `d_k = (l_k/2)(cot α_k + cot α'_k)` up to the fold, `O(h³)`. With the
//! cotangent identity `Σ_k l_k² cot α_k = 4A_T`,
//!
//! `R H_T − 1 = M_T + O(h²)`,  `M_T = Σ_k l_k² (cot α'_k − cot α_k) / (8 A_T)`.
//!
//! `M_T` depends only on the shapes of `T` and its three neighbours, not on
//! their size: it vanishes where every edge sees equal angles on both sides
//! (equilateral or any translation-invariant mesh, the lattice), and
//! otherwise stays as the mesh is refined, unless the refinement makes
//! neighbours ever more alike. So the pointwise error converges at order 0
//! (not at all) exactly when `max |M_T|` does not shrink with `h`.

/// Per face of a mesh inscribed in a sphere: `(exact H_T from
/// circumcentres, M_T)` (see the module doc), or `None` for a face with a
/// boundary edge. Faces must be consistently oriented (each interior edge
/// is run in opposite directions by its two faces).
pub fn hinge_mean_curvature(faces: &[[usize; 3]], x: &[f64]) -> Vec<Option<(f64, f64)>> {
    let p = |v: usize| [x[3 * v], x[3 * v + 1], x[3 * v + 2]];
    let centres: Vec<[f64; 3]> = faces
        .iter()
        .map(|f| circumcentre(p(f[0]), p(f[1]), p(f[2])))
        .collect();
    // the face across each directed edge
    let mut across = std::collections::HashMap::new();
    for (t, f) in faces.iter().enumerate() {
        for k in 0..3 {
            across.insert((f[(k + 1) % 3], f[(k + 2) % 3]), (t, f[k]));
        }
    }
    faces
        .iter()
        .enumerate()
        .map(|(t, f)| {
            let q = f.map(p);
            let area = 0.5 * norm(cross(sub(q[1], q[0]), sub(q[2], q[0])));
            let (mut sum_theta, mut sum_mismatch) = (0.0, 0.0);
            for k in 0..3 {
                let (a, b) = (f[(k + 1) % 3], f[(k + 2) % 3]);
                let &(t2, opposite) = across.get(&(b, a))?;
                let l2 = dot(sub(p(a), p(b)), sub(p(a), p(b)));
                // signed: positive (convex) when T's neighbour folds away
                // from the outward normal c_T, negative at a reflex
                // (non-Delaunay) edge
                let convex = dot(centres[t], sub(p(opposite), p(a))) < 0.0;
                let theta = angle(centres[t], centres[t2]) * if convex { 1.0 } else { -1.0 };
                sum_theta += l2.sqrt() * theta;
                let cot_here = cot_at(q[k], p(a), p(b));
                let cot_there = cot_at(p(opposite), p(a), p(b));
                sum_mismatch += l2 * (cot_there - cot_here);
            }
            Some((sum_theta / (4.0 * area), sum_mismatch / (8.0 * area)))
        })
        .collect()
}

/// Circumcentre of a triangle in 3D.
fn circumcentre(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> [f64; 3] {
    let (u, v) = (sub(b, a), sub(c, a));
    let n = cross(u, v);
    let w = add(scale(cross(n, u), dot(v, v)), scale(cross(v, n), dot(u, u)));
    add(a, scale(w, 0.5 / dot(n, n)))
}

/// `cot` of the angle at `apex` in the triangle `(apex, a, b)`.
fn cot_at(apex: [f64; 3], a: [f64; 3], b: [f64; 3]) -> f64 {
    let (u, v) = (sub(a, apex), sub(b, apex));
    dot(u, v) / norm(cross(u, v))
}

fn angle(a: [f64; 3], b: [f64; 3]) -> f64 {
    norm(cross(a, b)).atan2(dot(a, b))
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn scale(a: [f64; 3], s: f64) -> [f64; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circumcentre_is_equidistant() {
        let (a, b, c) = ([1.0, 0.2, -0.3], [0.1, 1.4, 0.5], [-0.7, 0.3, 1.1]);
        let o = circumcentre(a, b, c);
        let d = |p| norm(sub(p, o));
        assert!((d(a) - d(b)).abs() < 1e-14 && (d(a) - d(c)).abs() < 1e-14);
        // and lies in the plane
        let n = cross(sub(b, a), sub(c, a));
        assert!(dot(sub(o, a), n).abs() < 1e-14);
    }

    /// An `n × n` sheared lattice patch lifted onto a sphere of radius
    /// `r` around its centre; `alternate` flips the diagonal of every other
    /// cell (a mesh that is not translation invariant).
    fn lifted_patch(n: usize, r: f64, alternate: bool) -> (Vec<[usize; 3]>, Vec<f64>) {
        let c = n as f64 / 2.0;
        let mut x = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                let (u, v) = (i as f64 - c, j as f64 - c);
                let (px, py) = (u - 0.3 * v, 0.8 * v);
                x.extend([px, py, (r * r - px * px - py * py).sqrt()]);
            }
        }
        let id = |i: usize, j: usize| j * (n + 1) + i;
        let mut faces = Vec::new();
        for j in 0..n {
            for i in 0..n {
                let (a, b, cc, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
                if alternate && (i + j) % 2 == 1 {
                    faces.extend([[a, b, d], [b, cc, d]]);
                } else {
                    faces.extend([[a, b, cc], [a, cc, d]]);
                }
            }
        }
        (faces, x)
    }

    #[test]
    fn the_mismatch_vanishes_on_a_translation_invariant_mesh_only() {
        // every edge of an affine lattice sees equal angles on both sides:
        // M_T = 0 (to the projection's slow distortion) and R H_T = 1;
        // flipping every other diagonal makes M_T = O(1), and H follows it
        let r = 1e3;
        let (faces, x) = lifted_patch(8, r, false);
        for (h, m) in hinge_mean_curvature(&faces, &x).into_iter().flatten() {
            assert!(m.abs() < 1e-4, "M = {m}");
            assert!((h * r - 1.0).abs() < 1e-4, "R H = {}", h * r);
        }
        let (faces, x) = lifted_patch(8, r, true);
        let rows: Vec<(f64, f64)> = hinge_mean_curvature(&faces, &x)
            .into_iter()
            .flatten()
            .collect();
        let worst = rows.iter().map(|(_, m)| m.abs()).fold(0.0, f64::max);
        assert!(worst > 0.05, "M = {worst}");
        for (h, m) in rows {
            assert!(
                (h * r - 1.0 - m).abs() < 1e-4,
                "R H − 1 = {} vs M = {m}",
                h * r - 1.0
            );
        }
    }
}

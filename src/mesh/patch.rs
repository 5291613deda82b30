//! Flat-patch generators: triangle patch of side `n`, rhombus `n×n`,
//! periodic patch (torus), single triangle.
//!
//! Lives here: the axial lattice `X(i, j) = r0 (i e₁ + j e₂)`,
//! `e₁ = (1, 0)`, `e₂ = (½, √3/2)`, and the patch shapes cut from it.
//! Up triangles `(i,j), (i+1,j), (i,j+1)`; down triangles
//! `(i+1,j), (i+1,j+1), (i,j+1)`; lattice lines along `e₁`, `e₂`, `e₂ − e₁`.

use std::collections::HashMap;

use super::lattice_mesh::{rest_state, LatticeKind, LatticeMesh, LineDirection};
use super::topology::TriMesh;

/// Errors from the patch generators.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum PatchError {
    #[error("patch side n = {0} must be at least {1}")]
    TooSmall(usize, usize),
    #[error("lattice spacing r0 = {0} must be finite and > 0")]
    BadSpacing(f64),
}

fn axial(i: i64, j: i64, r0: f64) -> [f64; 2] {
    [
        r0 * (i as f64 + 0.5 * j as f64),
        r0 * (3f64.sqrt() / 2.0 * j as f64),
    ]
}

/// Triangle-shaped patch: sites `i, j ≥ 0`, `i + j ≤ n`.
pub fn triangle_patch(side: usize, spacing: f64) -> Result<LatticeMesh, PatchError> {
    if side < 1 {
        return Err(PatchError::TooSmall(side, 1));
    }
    let n = side as i64;
    let kind = if side == 1 {
        LatticeKind::SingleTriangle
    } else {
        LatticeKind::TrianglePatch { side }
    };
    cut_patch(kind, spacing, |i, j| i >= 0 && j >= 0 && i + j <= n, n)
}

/// A single isolated triangle (side-1 triangle patch).
pub fn single_triangle(spacing: f64) -> Result<LatticeMesh, PatchError> {
    triangle_patch(1, spacing)
}

/// Rhombus of `n × n` lattice spacings (angles 60° and 120°).
pub fn rhombus(side: usize, spacing: f64) -> Result<LatticeMesh, PatchError> {
    if side < 1 {
        return Err(PatchError::TooSmall(side, 1));
    }
    let n = side as i64;
    cut_patch(
        LatticeKind::Rhombus { side },
        spacing,
        |i, j| (0..=n).contains(&i) && (0..=n).contains(&j),
        n,
    )
}

fn cut_patch(
    kind: LatticeKind,
    spacing: f64,
    inside: impl Fn(i64, i64) -> bool,
    n: i64,
) -> Result<LatticeMesh, PatchError> {
    if !(spacing.is_finite() && spacing > 0.0) {
        return Err(PatchError::BadSpacing(spacing));
    }
    let mut index: HashMap<(i64, i64), usize> = HashMap::new();
    let mut reference = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            if inside(i, j) {
                index.insert((i, j), reference.len());
                reference.push(axial(i, j, spacing));
            }
        }
    }
    let id = |i: i64, j: i64| index.get(&(i, j)).copied();
    let mut faces = Vec::new();
    let mut face_reference = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let up = [(i, j), (i + 1, j), (i, j + 1)];
            let down = [(i + 1, j), (i + 1, j + 1), (i, j + 1)];
            for tri in [up, down] {
                let ids: Option<Vec<usize>> = tri.iter().map(|&(a, b)| id(a, b)).collect();
                if let Some(ids) = ids {
                    faces.push([ids[0], ids[1], ids[2]]);
                    face_reference.push(tri.map(|(a, b)| axial(a, b, spacing)));
                }
            }
        }
    }
    let mut triplets = Vec::new();
    let mut triplet_reference = Vec::new();
    let mut triplet_direction = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let Some(c) = id(i, j) else { continue };
            for (da, db, dir) in [
                ((-1, 0), (1, 0), LineDirection::D0),
                ((0, -1), (0, 1), LineDirection::D60),
                ((1, -1), (-1, 1), LineDirection::D120),
            ] {
                let a = (i + da.0, j + da.1);
                let b = (i + db.0, j + db.1);
                if let (Some(ia), Some(ib)) = (id(a.0, a.1), id(b.0, b.1)) {
                    triplets.push([ia, c, ib]);
                    triplet_reference.push([
                        axial(a.0, a.1, spacing),
                        axial(i, j, spacing),
                        axial(b.0, b.1, spacing),
                    ]);
                    triplet_direction.push(dir);
                }
            }
        }
    }
    let mesh =
        TriMesh::new(reference.len(), faces).expect("patch generator produced an invalid mesh");
    let rest = rest_state(&mesh, face_reference, triplet_reference);
    Ok(LatticeMesh {
        kind,
        mesh,
        spacing,
        reference,
        reference_3d: None,
        rest,
        triplets,
        triplet_direction,
        grid: None,
    })
}

/// Periodic `n × n` rhombus (a flat torus): sites `(i mod n, j mod n)`.
///
/// Needs `n ≥ 3` so that no two edges join the same pair of vertices.
/// Stencils crossing the period keep their unwrapped rest shapes, so any map
/// of the plane (affine strain, cylinder wrap) can be evaluated on them
/// stencil by stencil without boundary effects.
pub fn periodic_patch(side: usize, spacing: f64) -> Result<LatticeMesh, PatchError> {
    if side < 3 {
        return Err(PatchError::TooSmall(side, 3));
    }
    if !(spacing.is_finite() && spacing > 0.0) {
        return Err(PatchError::BadSpacing(spacing));
    }
    let n = side as i64;
    let id = |i: i64, j: i64| (j.rem_euclid(n) * n + i.rem_euclid(n)) as usize;
    let mut reference = Vec::new();
    for j in 0..n {
        for i in 0..n {
            reference.push(axial(i, j, spacing));
        }
    }
    let mut faces = Vec::new();
    let mut face_reference = Vec::new();
    for j in 0..n {
        for i in 0..n {
            for tri in [
                [(i, j), (i + 1, j), (i, j + 1)],
                [(i + 1, j), (i + 1, j + 1), (i, j + 1)],
            ] {
                faces.push(tri.map(|(a, b)| id(a, b)));
                face_reference.push(tri.map(|(a, b)| axial(a, b, spacing)));
            }
        }
    }
    let mut triplets = Vec::new();
    let mut triplet_reference = Vec::new();
    let mut triplet_direction = Vec::new();
    for j in 0..n {
        for i in 0..n {
            for (da, db, dir) in [
                ((-1, 0), (1, 0), LineDirection::D0),
                ((0, -1), (0, 1), LineDirection::D60),
                ((1, -1), (-1, 1), LineDirection::D120),
            ] {
                let a = (i + da.0, j + da.1);
                let b = (i + db.0, j + db.1);
                triplets.push([id(a.0, a.1), id(i, j), id(b.0, b.1)]);
                triplet_reference.push([
                    axial(a.0, a.1, spacing),
                    axial(i, j, spacing),
                    axial(b.0, b.1, spacing),
                ]);
                triplet_direction.push(dir);
            }
        }
    }
    let mesh =
        TriMesh::new(reference.len(), faces).expect("periodic generator produced an invalid mesh");
    let rest = rest_state(&mesh, face_reference, triplet_reference);
    Ok(LatticeMesh {
        kind: LatticeKind::PeriodicPatch { side },
        mesh,
        spacing,
        reference,
        reference_3d: None,
        rest,
        triplets,
        triplet_direction,
        grid: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::lattice_mesh::canonical_triplet;
    use std::collections::BTreeSet;

    fn set(t: &[[usize; 3]]) -> BTreeSet<[usize; 3]> {
        t.iter().map(|&x| canonical_triplet(x)).collect()
    }

    #[test]
    fn triangle_patch_counts() {
        for n in 1..12usize {
            let p = triangle_patch(n, 1.0).unwrap();
            assert_eq!(p.n_vertices(), (n + 1) * (n + 2) / 2);
            assert_eq!(p.mesh.n_faces(), n * n);
            assert_eq!(p.mesh.n_edges(), 3 * n * (n + 1) / 2);
            assert_eq!(p.mesh.euler_characteristic(), 1);
            assert_eq!(p.mesh.boundary_loops().len(), 1);
            // lines: along each direction, rows of length l contribute l - 2
            let per_dir: usize = (1..=n + 1).map(|l| l.saturating_sub(2)).sum();
            assert_eq!(p.triplets.len(), 3 * per_dir, "n = {n}");
            assert_eq!(set(&p.topological_triplets()), set(&p.triplets), "n = {n}");
            let area = 3f64.sqrt() / 4.0 * (n * n) as f64;
            assert!((p.reference_area() - area).abs() < 1e-12 * area);
        }
        assert_eq!(
            single_triangle(1.0).unwrap().kind,
            LatticeKind::SingleTriangle
        );
    }

    #[test]
    fn rhombus_counts() {
        for n in 1..10usize {
            let p = rhombus(n, 1.0).unwrap();
            assert_eq!(p.n_vertices(), (n + 1) * (n + 1));
            assert_eq!(p.mesh.n_faces(), 2 * n * n);
            assert_eq!(p.mesh.n_edges(), 3 * n * n + 2 * n);
            assert_eq!(p.mesh.euler_characteristic(), 1);
            // e1 and e2 lines: (n+1)(n-1) each; e2-e1 diagonals: lines of length l
            let straight = (n + 1) * (n - 1);
            let diag: usize = (1..=n + 1).map(|l| l.saturating_sub(2)).sum::<usize>() * 2
                - (n + 1).saturating_sub(2);
            assert_eq!(p.triplets.len(), 2 * straight + diag, "n = {n}");
            assert_eq!(set(&p.topological_triplets()), set(&p.triplets), "n = {n}");
        }
    }

    #[test]
    fn periodic_patch_is_a_torus() {
        for n in 3..8usize {
            let p = periodic_patch(n, 0.7).unwrap();
            assert_eq!(p.n_vertices(), n * n);
            assert_eq!(p.mesh.n_faces(), 2 * n * n);
            assert_eq!(p.mesh.n_edges(), 3 * n * n);
            assert_eq!(p.mesh.euler_characteristic(), 0);
            assert!(p.mesh.boundary_loops().is_empty());
            assert!(p.mesh.is_orientable());
            assert_eq!(p.triplets.len(), 3 * n * n);
            assert_eq!(set(&p.topological_triplets()), set(&p.triplets));
            for &l in &p.rest.edge_lengths {
                assert!((l - 0.7).abs() < 1e-12);
            }
        }
        assert!(periodic_patch(2, 1.0).is_err());
    }
}

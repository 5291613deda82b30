//! A [`LatticeMesh`] from an arbitrary triangle list and per-vertex
//! reference coordinates (meshes read from files, `mesh.kind = file`).
//!
//! Lives here: [`mesh_from_reference`] and its checks, each a
//! [`FileMeshError`] naming the vertex, edge or triangle: non-finite reference coordinates, vertices
//! in no triangle, repeated or out-of-range corners, edges of more than two
//! triangles and vertices whose triangles form more than one fan
//! (non-manifold), triangles of (near) zero reference area, and a flat
//! reference that folds over an edge. What the models take from the
//! reference:
//!
//! * **rest shapes** per face (`rest.face_reference`): the triangle in the
//!   reference plane (flat references) or in its own plane (a 3-D reference,
//!   e.g. an isometric embedding; this is how a non-orientable sheet, whose
//!   flat reference is no single chart, is given);
//! * **straight triplets** for the lattice model: at each vertex, the
//!   neighbours `a`, `b` whose edges are opposite — the reference corner
//!   angles between them add up to `π` (within [`STRAIGHT_TOLERANCE`]), an
//!   intrinsic test that works for flat and 3-D references alike. Where a
//!   straight continuation falls inside a triangle (an interior vertex that
//!   is no lattice point, a cone point) the lattice lines are ill-defined:
//!   the mesh is still built (the continuum model needs no triplets) and the
//!   first such vertex is returned as [`FileMesh::triplet_problem`], which
//!   the lattice model refuses.

use std::collections::BTreeSet;

use super::lattice_mesh::{canonical_triplet, rest_state, LatticeKind, LatticeMesh, LineDirection};
use super::topology::{MeshError, TriMesh};
use crate::vec3::{cross, dist, dot, norm, sub};

/// Largest deviation from `π` (radians) of the summed reference corner
/// angles for two edges to count as opposite (a straight triplet). latcon's
/// own files are exact to rounding; ascii files with 6–7 digits are within
/// ~1e-6.
pub const STRAIGHT_TOLERANCE: f64 = 1e-6;

/// Smallest reference area of a triangle relative to its longest edge
/// squared (an equilateral triangle has 0.43).
pub const MIN_AREA_RATIO: f64 = 1e-10;

/// Why a triangle list and reference make no mesh; each variant names the
/// vertex, edge or triangle (the caller adds the file).
#[derive(Debug, PartialEq, thiserror::Error)]
pub enum FileMeshError {
    #[error("vertex {vertex}: reference coordinates {coordinates:?} are not finite")]
    NonFiniteReference {
        vertex: usize,
        coordinates: [f64; 3],
    },
    #[error("the mesh has no triangles")]
    NoTriangles,
    #[error("triangle {triangle} uses vertex {vertex}, but there are {vertices} vertices")]
    VertexOutOfRange {
        triangle: usize,
        vertex: usize,
        vertices: usize,
    },
    #[error("vertex {vertex} is in no triangle")]
    UnusedVertex { vertex: usize },
    #[error("triangle {triangle} repeats a vertex: {vertices:?}")]
    RepeatedVertex {
        triangle: usize,
        vertices: [usize; 3],
    },
    #[error("edge ({0}, {1}) is shared by more than two triangles (non-manifold)")]
    NonManifoldEdge(usize, usize),
    #[error("triangles {0} and {1} have the same three vertices")]
    DuplicateTriangle(usize, usize),
    /// Any other refusal of the connectivity (its own message).
    #[error(transparent)]
    Topology(MeshError),
    #[error("vertex {vertex} is non-manifold: its {triangles} triangles do not form one fan")]
    NonManifoldVertex { vertex: usize, triangles: usize },
    #[error(
        "triangle {triangle} (vertices {vertices:?}) has zero reference area ({area:e}, longest edge {longest:e})"
    )]
    ZeroArea {
        triangle: usize,
        vertices: [usize; 3],
        area: f64,
        longest: f64,
    },
    #[error(
        "the flat reference folds over edge ({}, {}): triangles {} and {} lie on the same side of it (a sheet that is no single flat chart, e.g. a Möbius band, needs its reference in 3-D)",
        .edge[0], .edge[1], .triangles[0], .triangles[1]
    )]
    Folds {
        edge: [usize; 2],
        triangles: [usize; 2],
    },
}

/// A mesh built from a file, with what the lattice model needs to know.
#[derive(Debug, Clone)]
pub struct FileMesh {
    pub lattice: LatticeMesh,
    /// Whether the reference is flat (one chart in a plane `z = const`).
    pub flat_reference: bool,
    /// Why the lattice's straight triplets are ill-defined, naming the
    /// first vertex where they are (`None`: every vertex has its lines).
    pub triplet_problem: Option<String>,
}

/// Builds the mesh of `triangles` over `reference.len()` vertices with
/// rest state from `reference` (flat when every `z` is the same).
pub fn mesh_from_reference(
    triangles: Vec<[usize; 3]>,
    reference: &[[f64; 3]],
) -> Result<FileMesh, FileMeshError> {
    let n = reference.len();
    if let Some((v, p)) = reference
        .iter()
        .enumerate()
        .find(|(_, p)| !p.iter().all(|c| c.is_finite()))
    {
        return Err(FileMeshError::NonFiniteReference {
            vertex: v,
            coordinates: *p,
        });
    }
    if triangles.is_empty() {
        return Err(FileMeshError::NoTriangles);
    }
    let mut used = vec![false; n];
    for (t, tri) in triangles.iter().enumerate() {
        for &v in tri {
            if v >= n {
                return Err(FileMeshError::VertexOutOfRange {
                    triangle: t,
                    vertex: v,
                    vertices: n,
                });
            }
            used[v] = true;
        }
    }
    if let Some(v) = used.iter().position(|u| !u) {
        return Err(FileMeshError::UnusedVertex { vertex: v });
    }
    let mesh = TriMesh::new(n, triangles).map_err(|e| match e {
        MeshError::DegenerateFace { face, vertices } => FileMeshError::RepeatedVertex {
            triangle: face,
            vertices,
        },
        MeshError::NonManifoldEdge(a, b) => FileMeshError::NonManifoldEdge(a, b),
        MeshError::DuplicateFace(f, g) => FileMeshError::DuplicateTriangle(f, g),
        e => FileMeshError::Topology(e),
    })?;
    let links: Vec<(Vec<usize>, bool)> = (0..n).map(|v| mesh.vertex_link(v)).collect();
    for (v, (ring, closed)) in links.iter().enumerate() {
        let faces = mesh.vertex_faces(v).len();
        let fan = if *closed {
            ring.len()
        } else {
            ring.len().saturating_sub(1)
        };
        if fan != faces {
            return Err(FileMeshError::NonManifoldVertex {
                vertex: v,
                triangles: faces,
            });
        }
    }

    let z0 = reference[0][2];
    let size = reference
        .iter()
        .flat_map(|p| p.iter())
        .fold(0.0f64, |m, c| m.max(c.abs()))
        .max(f64::MIN_POSITIVE);
    let flat = reference.iter().all(|p| (p[2] - z0).abs() <= 1e-12 * size);
    let face_reference = face_charts(&mesh, reference, flat)?;
    if flat {
        check_no_fold(&mesh, reference)?;
    }

    let (triplets, triplet_problem) = straight_triplets(&mesh, &links, reference);
    let mut triplet_reference = Vec::with_capacity(triplets.len());
    let mut triplet_direction = Vec::with_capacity(triplets.len());
    for &[a, c, b] in &triplets {
        let (pa, pc, pb) = (reference[a], reference[c], reference[b]);
        if flat {
            triplet_reference.push([[pa[0], pa[1]], [pc[0], pc[1]], [pb[0], pb[1]]]);
            let angle = (pb[1] - pa[1])
                .atan2(pb[0] - pa[0])
                .rem_euclid(std::f64::consts::PI);
            let sector = (angle / (std::f64::consts::PI / 3.0)).round() as usize % 3;
            triplet_direction
                .push([LineDirection::D0, LineDirection::D60, LineDirection::D120][sector]);
        } else {
            // developed into a straight line through the centre
            let (la, lb) = (dist(pa, pc), dist(pb, pc));
            triplet_reference.push([[-la, 0.0], [0.0, 0.0], [lb, 0.0]]);
            triplet_direction.push(LineDirection::D0);
        }
    }
    let rest = rest_state(&mesh, face_reference, triplet_reference);
    let spacing = rest.edge_lengths.iter().sum::<f64>() / rest.edge_lengths.len() as f64;
    let lattice = LatticeMesh {
        kind: LatticeKind::File {
            vertices: n,
            faces: mesh.n_faces(),
        },
        spacing,
        reference: reference.iter().map(|p| [p[0], p[1]]).collect(),
        reference_3d: (!flat).then(|| reference.to_vec()),
        rest,
        triplets,
        triplet_direction,
        grid: None,
        mesh,
    };
    Ok(FileMesh {
        lattice,
        flat_reference: flat,
        triplet_problem,
    })
}

/// Angle in `[0, π]` between `u` and `w`.
fn angle(u: [f64; 3], w: [f64; 3]) -> f64 {
    norm(cross(u, w)).atan2(dot(u, w))
}

/// Each face's rest triangle: its reference `(x, y)` on a flat reference,
/// otherwise an isometric chart of the triangle in its own plane. Rejects
/// triangles of (near) zero area.
fn face_charts(
    mesh: &TriMesh,
    reference: &[[f64; 3]],
    flat: bool,
) -> Result<Vec<[[f64; 2]; 3]>, FileMeshError> {
    let mut out = Vec::with_capacity(mesh.n_faces());
    for (f, tri) in mesh.faces().iter().enumerate() {
        let [p0, p1, p2] = tri.map(|v| reference[v]);
        let (e1, e2) = (sub(p1, p0), sub(p2, p0));
        let area = 0.5 * norm(cross(e1, e2));
        let longest = norm(e1).max(norm(e2)).max(dist(p2, p1));
        if area.is_nan() || area <= MIN_AREA_RATIO * longest * longest {
            return Err(FileMeshError::ZeroArea {
                triangle: f,
                vertices: *tri,
                area,
                longest,
            });
        }
        out.push(if flat {
            [[p0[0], p0[1]], [p1[0], p1[1]], [p2[0], p2[1]]]
        } else {
            let l1 = norm(e1);
            let x = dot(e2, e1) / l1;
            let y = norm(cross(e1, e2)) / l1;
            [[0.0, 0.0], [l1, 0.0], [x, y]]
        });
    }
    Ok(out)
}

/// A flat reference must not fold: across every interior edge the two
/// opposite vertices lie on opposite sides. (A non-orientable mesh always
/// folds somewhere in a flat chart: give its reference in 3-D.)
fn check_no_fold(mesh: &TriMesh, reference: &[[f64; 3]]) -> Result<(), FileMeshError> {
    for e in 0..mesh.n_edges() {
        let faces = mesh.edge_faces(e);
        if faces.len() != 2 {
            continue;
        }
        let [a, b] = mesh.edges()[e];
        let opp = mesh.edge_opposite_vertices(e);
        let side = |c: usize| {
            let (pa, pb, pc) = (reference[a], reference[b], reference[c]);
            (pb[0] - pa[0]) * (pc[1] - pa[1]) - (pb[1] - pa[1]) * (pc[0] - pa[0])
        };
        if side(opp[0]) * side(opp[1]) >= 0.0 {
            return Err(FileMeshError::Folds {
                edge: [a, b],
                triangles: [faces[0], faces[1]],
            });
        }
    }
    Ok(())
}

/// Straight triplets `[a, v, b]` (canonical, sorted) where the reference
/// corner angles between the edges `va` and `vb` add up to `π`, and the
/// first vertex where a straight continuation falls inside a triangle.
fn straight_triplets(
    mesh: &TriMesh,
    links: &[(Vec<usize>, bool)],
    reference: &[[f64; 3]],
) -> (Vec<[usize; 3]>, Option<String>) {
    use std::f64::consts::PI;
    let mut set = BTreeSet::new();
    let mut problem = None;
    for (v, (ring, closed)) in links.iter().enumerate() {
        let d = ring.len();
        let pv = reference[v];
        let corner =
            |i: usize, j: usize| angle(sub(reference[ring[i]], pv), sub(reference[ring[j]], pv));
        // angles[i]: between ring[i] and ring[i + 1] (cyclically when closed)
        let gaps = if *closed { d } else { d.saturating_sub(1) };
        let angles: Vec<f64> = (0..gaps).map(|i| corner(i, (i + 1) % d)).collect();
        if *closed {
            let total: f64 = angles.iter().sum();
            if (total - 2.0 * PI).abs() > STRAIGHT_TOLERANCE && problem.is_none() {
                problem = Some(format!(
                    "vertex {v}: the reference angles around it add up to {total:.9} rad, not 2π (a cone point): no straight lattice lines pass through it"
                ));
            }
        }
        for i in 0..d {
            for forward in [true, false] {
                if *closed && !forward {
                    continue; // closed: one direction finds the same pairs
                }
                let mut sum = 0.0;
                let mut k = i;
                let mut steps = 0;
                loop {
                    let (gap, next) = if forward {
                        if !*closed && k + 1 >= d {
                            break;
                        }
                        (k, (k + 1) % d)
                    } else {
                        if k == 0 {
                            break;
                        }
                        (k - 1, k - 1)
                    };
                    sum += angles[gap];
                    k = next;
                    steps += 1;
                    if (sum - PI).abs() <= STRAIGHT_TOLERANCE {
                        set.insert(canonical_triplet([ring[i], v, ring[k]]));
                        break;
                    }
                    if sum > PI || steps >= d {
                        if problem.is_none() {
                            problem = Some(format!(
                                "vertex {v}: no edge is opposite the edge to vertex {} in the reference (the straight continuation falls inside a triangle, {:.3e} rad from the nearest edge)",
                                ring[i],
                                (sum - PI).abs().min((sum - angles[gap] - PI).abs())
                            ));
                        }
                        break;
                    }
                }
            }
        }
    }
    let _ = mesh;
    (set.into_iter().collect(), problem)
}

#[cfg(test)]
mod tests;

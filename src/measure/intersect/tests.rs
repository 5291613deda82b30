//! Tests of [`super`] (`intersect.rs`).

use super::*;
use crate::mesh::{annulus, mobius, strip, LatticeMesh};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

fn all_pairs() -> IntersectParams {
    IntersectParams {
        max_reported: usize::MAX,
        ..Default::default()
    }
}

#[test]
fn flat_strip_has_no_self_intersections() {
    let mesh = strip(6, 40, 1.0).unwrap();
    let r = self_intersections(&mesh.mesh, &mesh.flat_positions(), &all_pairs());
    assert_eq!(r.count, 0);
    assert_eq!(r.degenerate_faces, 0);
    assert!(
        r.tested_pairs > 0,
        "coplanar neighbours reached the narrow phase"
    );
}

fn mobius_embedding(mesh: &LatticeMesh) -> Vec<[f64; 3]> {
    crate::embed::embed(mesh, &crate::embed::TwistedAnnulus::for_mesh(mesh).unwrap())
}

#[test]
fn embedded_mobius_band_of_ten_thousand_faces_has_none() {
    let mesh = mobius(8, 600, 0.1).unwrap();
    assert_eq!(mesh.mesh.n_faces(), 9600);
    let x = mobius_embedding(&mesh);
    let t = std::time::Instant::now();
    let r = self_intersections(&mesh.mesh, &x, &all_pairs());
    eprintln!(
        "Möbius, {} faces: {} pairs tested in {:?}",
        mesh.mesh.n_faces(),
        r.tested_pairs,
        t.elapsed()
    );
    assert_eq!(r.count, 0);
    assert!(r.tested_pairs < 30 * mesh.mesh.n_faces());
}

/// An annulus as a vertical ribbon over the figure eight
/// `(A sin θ, A sin θ cos θ)`: the sheets near `θ = 0` and `θ = π` cross
/// at right angles along the `z` axis.
fn figure_eight_ribbon(mesh: &LatticeMesh) -> Vec<[f64; 3]> {
    let l = mesh.grid.unwrap().length;
    let a = l / 6.0;
    mesh.reference
        .iter()
        .map(|&[u, v]| {
            let t = 2.0 * PI * u / l;
            [a * t.sin(), a * t.sin() * t.cos(), v]
        })
        .collect()
}

#[test]
fn annulus_folded_through_itself_intersects_along_the_fold() {
    let mesh = annulus(4, 61, 1.0).unwrap();
    assert!(mesh.mesh.is_orientable());
    let x = figure_eight_ribbon(&mesh);
    let r = self_intersections(&mesh.mesh, &x, &all_pairs());
    eprintln!("folded annulus: {} intersecting pairs", r.count);
    assert!(r.count > 0);
    // every hit is a pair of faces at the crossing line (the z axis)
    let near_axis = |f: usize| {
        mesh.mesh.faces()[f]
            .iter()
            .any(|&v| x[v][0].hypot(x[v][1]) < 1.5)
    };
    for &[f, g] in &r.pairs {
        assert!(
            near_axis(f) && near_axis(g),
            "pair {f}, {g} away from the fold"
        );
    }
    // the same ribbon over a circle (an embedding) has none
    let l = mesh.grid.unwrap().length;
    let circle: Vec<[f64; 3]> = mesh
        .reference
        .iter()
        .map(|&[u, v]| {
            let t = 2.0 * PI * u / l;
            [l / (2.0 * PI) * t.cos(), l / (2.0 * PI) * t.sin(), v]
        })
        .collect();
    assert_eq!(
        self_intersections(&mesh.mesh, &circle, &all_pairs()).count,
        0
    );
}

/// All vertex-disjoint intersecting pairs by testing every pair.
fn brute_force(mesh: &TriMesh, x: &[[f64; 3]], tol: f64) -> Vec<[usize; 2]> {
    let faces = mesh.faces();
    let mut out = Vec::new();
    for f in 0..faces.len() {
        for g in f + 1..faces.len() {
            if faces[f].iter().any(|v| faces[g].contains(v)) {
                continue;
            }
            if triangles_intersect(&faces[f].map(|v| x[v]), &faces[g].map(|v| x[v]), tol) {
                out.push([f, g]);
            }
        }
    }
    out
}

#[test]
fn grid_broad_phase_matches_brute_force() {
    let fold = annulus(4, 61, 1.0).unwrap();
    let xf = figure_eight_ribbon(&fold);
    let r = self_intersections(&fold.mesh, &xf, &all_pairs());
    assert_eq!(r.pairs, brute_force(&fold.mesh, &xf, 1e-10));
    // a crumpled Möbius band: many intersections everywhere
    let mesh = mobius(4, 40, 1.0).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let x: Vec<[f64; 3]> = mobius_embedding(&mesh)
        .into_iter()
        .map(|p| p.map(|c| c + rng.gen_range(-1.5..1.5)))
        .collect();
    let r = self_intersections(&mesh.mesh, &x, &all_pairs());
    let bf = brute_force(&mesh.mesh, &x, 1e-10);
    eprintln!("crumpled Möbius: {} intersecting pairs", bf.len());
    assert!(bf.len() > 50, "{} intersecting pairs", bf.len());
    assert_eq!(r.count, bf.len());
    assert_eq!(r.pairs, bf);
    // truncated listing keeps the first pairs and the full count
    let few = self_intersections(&mesh.mesh, &x, &IntersectParams::default());
    assert_eq!(few.count, bf.len());
    assert_eq!(few.pairs, bf[..16].to_vec());
}

#[test]
fn face_orientation_does_not_matter() {
    let mesh = annulus(4, 61, 1.0).unwrap();
    let x = figure_eight_ribbon(&mesh);
    let reference = self_intersections(&mesh.mesh, &x, &all_pairs());
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let flipped: Vec<[usize; 3]> = mesh
        .mesh
        .faces()
        .iter()
        .map(|&[a, b, c]| {
            if rng.gen_bool(0.5) {
                [a, c, b]
            } else {
                [a, b, c]
            }
        })
        .collect();
    let m2 = TriMesh::new(mesh.n_vertices(), flipped).unwrap();
    let r2 = self_intersections(&m2, &x, &all_pairs());
    assert_eq!(r2.count, reference.count);
    assert_eq!(r2.pairs, reference.pairs);
}

fn two(p: [[f64; 3]; 3], q: [[f64; 3]; 3], faces: Vec<[usize; 3]>) -> IntersectionReport {
    let mut x: Vec<[f64; 3]> = p.to_vec();
    x.extend(q);
    let n = faces.iter().flatten().max().unwrap() + 1;
    let m = TriMesh::new(n, faces).unwrap();
    self_intersections(&m, &x[..n], &all_pairs())
}

#[test]
fn two_crossing_triangles_give_one_pair() {
    let p = [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0]];
    let q = [[0.5, 0.5, -1.0], [0.5, 0.5, 1.0], [1.5, -1.0, 0.3]];
    let r = two(p, q, vec![[0, 1, 2], [3, 4, 5]]);
    assert_eq!(r.count, 1);
    assert_eq!(r.pairs, vec![[0, 1]]);
    // lifted clear of the plane: none
    let q_up = q.map(|v| [v[0], v[1], v[2] + 2.5]);
    assert_eq!(two(p, q_up, vec![[0, 1, 2], [3, 4, 5]]).count, 0);
    // vertex order (orientation) of either face is irrelevant
    assert_eq!(two(p, q, vec![[0, 2, 1], [5, 4, 3]]).count, 1);
}

#[test]
fn a_shared_vertex_is_not_counted() {
    // q shares vertex 0 with p and cuts p along (0,0,0)–(1,1,0)
    let p = [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0]];
    let q = [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [1.0, 1.0, -1.0]];
    assert!(
        triangles_intersect(&p, &q, 1e-10),
        "they do meet geometrically"
    );
    let mut x: Vec<[f64; 3]> = p.to_vec();
    x.extend(&q[1..]);
    let m = TriMesh::new(5, vec![[0, 1, 2], [0, 3, 4]]).unwrap();
    let r = self_intersections(&m, &x, &all_pairs());
    assert_eq!(r.count, 0);
    assert_eq!(r.tested_pairs, 0);
}

#[test]
fn predicate_cases() {
    let tol = 1e-10;
    let p = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    // coplanar overlapping, coplanar disjoint, coplanar nested
    assert!(triangles_intersect(
        &p,
        &[[0.2, 0.2, 0.0], [1.2, 0.2, 0.0], [0.2, 1.2, 0.0]],
        tol
    ));
    assert!(!triangles_intersect(
        &p,
        &[[1.0, 1.0, 0.0], [2.0, 1.0, 0.0], [1.0, 2.0, 0.0]],
        tol
    ));
    assert!(triangles_intersect(
        &p,
        &[[0.1, 0.1, 0.0], [0.3, 0.1, 0.0], [0.1, 0.3, 0.0]],
        tol
    ));
    // parallel planes
    assert!(!triangles_intersect(
        &p,
        &[[0.0, 0.0, 0.1], [1.0, 0.0, 0.1], [0.0, 1.0, 0.1]],
        tol
    ));
    // q's plane crosses p's plane, but beside p
    assert!(!triangles_intersect(
        &p,
        &[[2.0, 2.0, -1.0], [2.0, 2.0, 1.0], [3.0, 2.0, 0.0]],
        tol
    ));
    // vertex of q touching p's interior
    assert!(triangles_intersect(
        &p,
        &[[0.2, 0.2, 0.0], [0.2, 0.2, 1.0], [0.5, 0.2, 1.0]],
        tol
    ));
    // same but 1e-6 above: no
    assert!(!triangles_intersect(
        &p,
        &[[0.2, 0.2, 1e-6], [0.2, 0.2, 1.0], [0.5, 0.2, 1.0]],
        tol
    ));
    // degenerate triangle never intersects
    assert!(!triangles_intersect(
        &p,
        &[[0.2, 0.2, -1.0], [0.2, 0.2, 1.0], [0.2, 0.2, 0.5]],
        tol
    ));
    // symmetric in its arguments
    let q = [[0.5, 0.5, -1.0], [0.5, 0.5, 1.0], [1.5, -1.0, 0.3]];
    assert!(triangles_intersect(&p, &q, tol) && triangles_intersect(&q, &p, tol));
}

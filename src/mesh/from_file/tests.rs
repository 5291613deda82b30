//! Tests of [`super::mesh_from_reference`]: the generators' meshes rebuilt
//! from their triangles and reference coordinates give the generators'
//! lattice lines and rest lengths (expected values: the generators, which
//! build their lines from lattice indices, not angles), and each bad input
//! is refused naming its element — each test fails if its check is removed.

use super::*;
use crate::embed::{embed, SadowskyBand, DEFAULT_RHO};
use crate::mesh::{mobius, strip, triangle_patch};

fn flat_reference(lm: &LatticeMesh) -> Vec<[f64; 3]> {
    lm.flat_positions()
}

fn canonical_set(t: &[[usize; 3]]) -> BTreeSet<[usize; 3]> {
    t.iter().map(|&t| canonical_triplet(t)).collect()
}

#[test]
fn a_flat_strip_gives_the_generators_triplets_and_rest_lengths() {
    let lm = strip(4, 9, 0.7).unwrap();
    let fm = mesh_from_reference(lm.mesh.faces().to_vec(), &flat_reference(&lm)).unwrap();
    assert!(fm.flat_reference);
    assert_eq!(fm.triplet_problem, None);
    assert_eq!(
        canonical_set(&fm.lattice.triplets),
        canonical_set(&lm.triplets)
    );
    assert_eq!(fm.lattice.triplets.len(), lm.triplets.len());
    assert!((fm.lattice.spacing - 0.7).abs() < 1e-12);
    assert!((fm.lattice.reference_area() - lm.reference_area()).abs() < 1e-12);
    // directions: as many along x as the generator has
    let along = |m: &LatticeMesh| {
        m.triplet_direction
            .iter()
            .filter(|d| **d == LineDirection::D0)
            .count()
    };
    assert_eq!(along(&fm.lattice), along(&lm));
}

#[test]
fn a_strip_folded_along_a_lattice_line_keeps_every_triplet() {
    // an exact piecewise isometry: rows above the centre line rotated by
    // 90° about it; corner angles are unchanged, so the intrinsic test
    // finds the flat strip's lines, including those across the fold
    let lm = strip(4, 9, 1.0).unwrap();
    let x: Vec<[f64; 3]> = lm
        .reference
        .iter()
        .map(|p| {
            if p[1] > 0.0 {
                [p[0], 0.0, p[1]]
            } else {
                [p[0], p[1], 0.0]
            }
        })
        .collect();
    let fm = mesh_from_reference(lm.mesh.faces().to_vec(), &x).unwrap();
    assert!(!fm.flat_reference);
    assert_eq!(fm.triplet_problem, None);
    assert_eq!(
        canonical_set(&fm.lattice.triplets),
        canonical_set(&lm.triplets)
    );
    for (a, b) in fm
        .lattice
        .rest
        .edge_lengths
        .iter()
        .zip(&lm.rest.edge_lengths)
    {
        assert!((a - b).abs() < 1e-12, "{a} {b}");
    }
}

#[test]
fn a_mobius_band_with_a_curved_3d_reference_builds_but_has_no_lattice_lines() {
    // the Sadowsky-type band's chord triangles are not exactly flat at
    // every vertex (angle sums ≠ 2π): the continuum model can use the mesh
    // (non-orientable, rest lengths the chords), the lattice cannot
    let lm = mobius(4, 30, 1.0).unwrap();
    let band = SadowskyBand::for_mesh(&lm, DEFAULT_RHO).unwrap();
    let x = embed(&lm, &band);
    let fm = mesh_from_reference(lm.mesh.faces().to_vec(), &x).unwrap();
    assert!(!fm.flat_reference);
    assert!(!fm.lattice.mesh.is_orientable());
    assert!(fm.triplet_problem.is_some());
    let e = fm.lattice.mesh.edges()[0];
    let chord = dist(x[e[0]], x[e[1]]);
    assert!((fm.lattice.rest.edge_lengths[0] - chord).abs() < 1e-14);
}

#[test]
fn the_flat_fundamental_domain_of_a_mobius_band_is_refused_as_folded() {
    // latcon's .vtu `reference` of a Möbius band is its flat fundamental
    // domain: seam triangles span the strip and the chart folds
    let lm = mobius(4, 12, 1.0).unwrap();
    let e = mesh_from_reference(lm.mesh.faces().to_vec(), &flat_reference(&lm))
        .unwrap_err()
        .to_string();
    assert!(e.contains("folds over edge"), "{e}");
}

#[test]
fn a_moved_interior_vertex_makes_the_lattice_lines_ill_defined_there() {
    let lm = triangle_patch(4, 1.0).unwrap();
    let mut r = flat_reference(&lm);
    let v = (0..lm.n_vertices())
        .find(|&v| !lm.mesh.is_boundary_vertex(v))
        .unwrap();
    r[v][0] += 0.05;
    let fm = mesh_from_reference(lm.mesh.faces().to_vec(), &r).unwrap();
    let p = fm
        .triplet_problem
        .expect("ill-defined triplets are reported");
    assert!(p.starts_with(&format!("vertex {v}:")), "{p}");
}

#[test]
fn bad_meshes_are_refused_naming_the_element() {
    let lm = triangle_patch(2, 1.0).unwrap();
    let faces = lm.mesh.faces().to_vec();
    let r = flat_reference(&lm);
    // NaN reference coordinate (fails without the finiteness check)
    let mut nan = r.clone();
    nan[2][1] = f64::NAN;
    assert!(mesh_from_reference(faces.clone(), &nan)
        .unwrap_err()
        .to_string()
        .starts_with("vertex 2:"));
    // zero-area triangle: collapse one triangle's corner onto another
    let mut flat = r.clone();
    let [a, b, _] = faces[0];
    flat[b] = flat[a];
    flat[b][0] += 1e-14;
    let e = mesh_from_reference(faces.clone(), &flat)
        .unwrap_err()
        .to_string();
    assert!(e.contains("zero reference area"), "{e}");
    // a vertex in no triangle
    let mut extra = r.clone();
    extra.push([9.0, 9.0, 0.0]);
    let e = mesh_from_reference(faces.clone(), &extra)
        .unwrap_err()
        .to_string();
    assert_eq!(e, format!("vertex {} is in no triangle", r.len()));
    // an edge of three triangles (an interior edge gets a third)
    let mut three = faces.clone();
    let e = (0..lm.mesh.n_edges())
        .find(|&e| !lm.mesh.is_boundary_edge(e))
        .unwrap();
    let [p, q] = lm.mesh.edges()[e];
    three.push([p, q, r.len()]);
    let mut r3 = r.clone();
    r3.push([0.3, -2.0, 0.0]);
    let e = mesh_from_reference(three, &r3).unwrap_err().to_string();
    assert!(e.contains("non-manifold"), "{e}");
    // two fans at one vertex (a bowtie): vertex-manifoldness
    let bow = vec![[0, 1, 2], [0, 3, 4]];
    let rb = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [-1.0, 0.0, 0.0],
        [-1.0, -1.0, 0.0],
    ];
    let e = mesh_from_reference(bow, &rb).unwrap_err().to_string();
    assert!(e.starts_with("vertex 0 is non-manifold"), "{e}");
}

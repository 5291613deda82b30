//! Tests of [`super`] (`principal.rs`): closed-form surfaces (a quadric
//! saddle with known directions, a cylinder with `κ = 1/R` at second
//! order in the spacing), orientation-independence, the Möbius band.

use super::*;
use crate::mesh::TriMesh;

/// A `(2n+1)²`-point grid of spacing `h` centred at the origin, lifted by
/// `lift(x, y)`; two triangles per square. Returns the mesh, the positions
/// and the centre vertex.
fn grid(n: usize, h: f64, lift: impl Fn(f64, f64) -> [f64; 3]) -> (TriMesh, Vec<[f64; 3]>, usize) {
    let side = 2 * n + 1;
    let id = |i: usize, j: usize| i * side + j;
    let mut x = Vec::new();
    for i in 0..side {
        for j in 0..side {
            x.push(lift((j as f64 - n as f64) * h, (i as f64 - n as f64) * h));
        }
    }
    let mut faces = Vec::new();
    for i in 0..side - 1 {
        for j in 0..side - 1 {
            faces.push([id(i, j), id(i, j + 1), id(i + 1, j + 1)]);
            faces.push([id(i, j), id(i + 1, j + 1), id(i + 1, j)]);
        }
    }
    (TriMesh::new(x.len(), faces).unwrap(), x, id(n, n))
}

fn parallel(a: [f64; 3], b: [f64; 3]) -> f64 {
    // |cos| of the angle between two line directions
    dot(a, b).abs() / (dot(a, a) * dot(b, b)).sqrt()
}

#[test]
fn quadric_saddle_has_its_closed_form_directions_and_curvatures() {
    // z = x y + 0.2 (x² + y²): at the origin II = [[0.4, 1], [1, 0.4]],
    // κ = 1.4 along (1, 1)/√2 and −0.6 along (1, −1)/√2. A fit that
    // mixes up the u w coefficient's sign swaps the two diagonals.
    let (mesh, x, c) = grid(3, 1e-3, |x, y| [x, y, x * y + 0.2 * (x * x + y * y)]);
    let p = principal_directions(&mesh, &x);
    assert!(
        (p.bending_curvature[c] - 1.4).abs() < 1e-5,
        "{}",
        p.bending_curvature[c]
    );
    assert!(
        (p.ruling_curvature[c] - 0.6).abs() < 1e-5,
        "{}",
        p.ruling_curvature[c]
    );
    let d = std::f64::consts::FRAC_1_SQRT_2;
    assert!(parallel(p.bending[c], [d, d, 0.0]) > 1.0 - 1e-8);
    assert!(parallel(p.ruling[c], [d, -d, 0.0]) > 1.0 - 1e-8);
}

#[test]
fn cylinder_bends_around_and_rules_along_its_axis_at_second_order() {
    // a cylinder of radius R = 2 with axis y: |κ| = 1/R around, 0 along;
    // the fit's error falls as h² (ratio ≈ 4 when h halves).
    let r = 2.0;
    let error = |h: f64| {
        let (mesh, x, c) = grid(3, h, |s, y| {
            [r * (s / r).sin(), y, r * (1.0 - (s / r).cos())]
        });
        let p = principal_directions(&mesh, &x);
        assert!(parallel(p.bending[c], [1.0, 0.0, 0.0]) > 1.0 - 1e-10);
        assert!(parallel(p.ruling[c], [0.0, 1.0, 0.0]) > 1.0 - 1e-10);
        assert!(p.ruling_curvature[c] < 1e-9);
        // an off-centre vertex, where the frame is tilted
        let v = c + 1;
        let normal_angle = x[v][0] / r; // the surface normal turns by s/R
        let around = [normal_angle.cos(), 0.0, normal_angle.sin()];
        assert!(
            parallel(p.bending[v], around) > 1.0 - 1e-4,
            "{:?}",
            p.bending[v]
        );
        (p.bending_curvature[c] - 1.0 / r).abs()
    };
    let (coarse, fine) = (error(0.1), error(0.05));
    assert!(coarse < 1e-3, "{coarse:e}");
    let order = (coarse / fine).log2();
    assert!(order > 1.7, "observed order {order}");
}

#[test]
fn winding_of_the_faces_does_not_matter() {
    // flip every other face: a mesh with no consistent orientation
    let (mesh, x, _) = grid(3, 0.05, |x, y| [x, y, 0.3 * x * x - 0.7 * y * y + x * y]);
    let flipped: Vec<[usize; 3]> = mesh
        .faces()
        .iter()
        .enumerate()
        .map(|(i, &[a, b, c])| if i % 2 == 0 { [a, c, b] } else { [a, b, c] })
        .collect();
    let other = TriMesh::new(x.len(), flipped).unwrap();
    let (p, q) = (
        principal_directions(&mesh, &x),
        principal_directions(&other, &x),
    );
    for v in 0..x.len() {
        assert!((p.bending_curvature[v] - q.bending_curvature[v]).abs() < 1e-12);
        assert!((p.ruling_curvature[v] - q.ruling_curvature[v]).abs() < 1e-12);
        assert!(parallel(p.bending[v], q.bending[v]) > 1.0 - 1e-12);
    }
}

#[test]
fn every_vertex_of_a_twisted_mobius_band_gets_a_direction() {
    use crate::embed::{embed, SadowskyBand, DEFAULT_RHO};
    use crate::mesh::{mobius, StripSize};
    let size = StripSize::from_aspect_ratio(4.0 * std::f64::consts::PI, 4, 1.0).unwrap();
    let mesh = mobius(4, size.per_row, size.spacing).unwrap();
    let band = SadowskyBand::for_mesh(&mesh, DEFAULT_RHO).unwrap();
    let x = embed(&mesh, &band);
    let p = principal_directions(&mesh.mesh, &x);
    for v in 0..x.len() {
        assert!(p.bending_curvature[v].is_finite(), "vertex {v}");
        assert!(p.bending_curvature[v] >= p.ruling_curvature[v]);
        let (b, r) = (p.bending[v], p.ruling[v]);
        assert!(dot(b, r).abs() < 1e-9, "orthogonal at {v}");
    }
}

#[test]
fn a_flat_sheet_has_zero_curvature_and_too_few_points_give_nan() {
    let (mesh, x, c) = grid(2, 0.1, |x, y| [x, y, 0.0]);
    let p = principal_directions(&mesh, &x);
    assert!(p.bending_curvature[c].abs() < 1e-12);
    let single = TriMesh::new(3, vec![[0, 1, 2]]).unwrap();
    let q = principal_directions(&single, &[[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
    assert!(q.bending_curvature.iter().all(|k| k.is_nan()));
}

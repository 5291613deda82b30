//! Shared test meshes and embeddings: icosphere, cylinder wraps, the
//! twisted-annulus Möbius embedding, random perturbations, face flips.

use latcon::mesh::{LatticeMesh, TriMesh};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::HashMap;

pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// Icosphere of radius `radius`: the icosahedron subdivided `level` times
/// (each triangle into four), vertices projected onto the sphere.
/// Returns the mesh and flat positions.
pub fn icosphere(level: usize, radius: f64) -> (TriMesh, Vec<f64>) {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut p: Vec<[f64; 3]> = vec![
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ];
    let mut faces: Vec<[usize; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    let normalise = |q: [f64; 3]| {
        let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt();
        q.map(|c| c / n)
    };
    for q in p.iter_mut() {
        *q = normalise(*q);
    }
    for _ in 0..level {
        let mut mid: HashMap<(usize, usize), usize> = HashMap::new();
        let mut next = Vec::with_capacity(faces.len() * 4);
        let mut midpoint = |a: usize, b: usize, p: &mut Vec<[f64; 3]>| {
            let key = (a.min(b), a.max(b));
            *mid.entry(key).or_insert_with(|| {
                let m = normalise([p[a][0] + p[b][0], p[a][1] + p[b][1], p[a][2] + p[b][2]]);
                p.push(m);
                p.len() - 1
            })
        };
        for &[a, b, c] in &faces {
            let ab = midpoint(a, b, &mut p);
            let bc = midpoint(b, c, &mut p);
            let ca = midpoint(c, a, &mut p);
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        faces = next;
    }
    let x = p.iter().flat_map(|q| q.map(|c| c * radius)).collect();
    (TriMesh::new(p.len(), faces).unwrap(), x)
}

/// Flat positions of the lattice's reference coordinates mapped by `f`.
pub fn embed(lm: &LatticeMesh, f: impl Fn(f64, f64) -> [f64; 3]) -> Vec<f64> {
    lm.reference.iter().flat_map(|p| f(p[0], p[1])).collect()
}

/// Isometric wrap of the plane on a cylinder of radius `r` (axis along
/// the rotated `y'`), after rotating the lattice by `phi`: every lattice
/// line becomes a helix.
pub fn cylinder(r: f64, phi: f64) -> impl Fn(f64, f64) -> [f64; 3] {
    move |x, y| {
        let (c, s) = (phi.cos(), phi.sin());
        let xr = c * x - s * y;
        let yr = s * x + c * y;
        [r * (xr / r).sin(), yr, r * (1.0 - (xr / r).cos())]
    }
}

/// The twisted annulus ([`latcon::embed::TwistedAnnulus`]) of centreline
/// radius `radius`: a smooth embedding of the Möbius identification
/// `(x + L, y) ≡ (x, −y)`, flat positions.
pub fn mobius_embedding(lm: &LatticeMesh, radius: f64) -> Vec<f64> {
    let annulus = latcon::embed::TwistedAnnulus::new(lm.grid.unwrap().length, radius).unwrap();
    latcon::embed::flatten(&latcon::embed::embed(lm, &annulus))
}

/// Adds uniform noise in `[−amp, amp]` to every coordinate.
pub fn perturb(x: &[f64], amp: f64, seed: u64) -> Vec<f64> {
    let mut r = rng(seed);
    x.iter().map(|v| v + amp * r.gen_range(-1.0..1.0)).collect()
}

/// The lattice mesh with the vertex order of faces `flip` reversed
/// (`[a, b, c] → [c, b, a]`), rest shapes reversed with them.
pub fn flip_faces(lm: &LatticeMesh, flip: &[bool]) -> LatticeMesh {
    let mut faces = lm.mesh.faces().to_vec();
    let mut face_reference = lm.rest.face_reference.clone();
    for f in 0..faces.len() {
        if flip[f] {
            faces[f].reverse();
            face_reference[f].reverse();
        }
    }
    let mesh = TriMesh::new(lm.n_vertices(), faces).unwrap();
    // edge data follow the new edge numbering
    let rest = latcon::mesh::lattice_mesh::rest_state(
        &mesh,
        face_reference,
        lm.rest.triplet_reference.clone(),
    );
    LatticeMesh {
        mesh,
        rest,
        ..lm.clone()
    }
}

/// Log-log slope between successive (h, error) pairs.
pub fn orders(h: &[f64], err: &[f64]) -> Vec<f64> {
    h.windows(2)
        .zip(err.windows(2))
        .map(|(h, e)| (e[0] / e[1]).ln() / (h[0] / h[1]).ln())
        .collect()
}

pub fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |a, b| a.max(b.abs()))
}

/// `[1.23e-4, …]` for messages.
pub fn sci(v: &[f64]) -> String {
    let s: Vec<String> = v.iter().map(|x| format!("{x:.3e}")).collect();
    format!("[{}]", s.join(", "))
}

//! Strains and per-vertex fields: edge strains, area ratios, densities.
//!
//! Lives here: per-edge strain `(r − r0)/r0` and its per-vertex mean and
//! mean square; per-face area ratio `J = A/A₀` and area strain
//! `ε = (J − 1)/2`; per-vertex reference areas and area-weighted averages of
//! face quantities; and the one routine that turns per-stencil values (an
//! energy term's stencil energies) into a per-vertex density.
//!
//! Conventions:
//! * Areas are unsigned (`½ |(b − a) × (c − a)|`): no face orientation is
//!   used, so every function works on the non-orientable Möbius band.
//! * Reference areas come from the rest state's flat, unwrapped per-face
//!   coordinates (`RestState::face_reference`), so faces across a periodic or
//!   Möbius seam have their true rest area.
//! * The vertex reference area is the barycentric dual area: one third of
//!   the reference area of every incident face. These areas sum to the
//!   reference area of the mesh, so a density `ρ_v = (share of v)/A_v`
//!   integrates back to the total: `Σ_v ρ_v A_v = Σ_s value_s`.
//! * `ε = (J − 1)/2` is the small-strain area measure of the continuum
//!   stretching energy `∫ 2μ_s ε² dA` (docs/design.md §1): `J = 1 + 2ε + O(ε²)`
//!   for a uniform dilatation by `1 + ε`.

use crate::energy::Energy;
use crate::geometry::{triangle_area_2d, triangle_area_3d};
use crate::mesh::TriMesh;

/// Length of every edge at positions `x`.
///
/// # Arguments
/// * `mesh` — connectivity; `x` — one `[x, y, z]` per vertex.
///
/// Returns one length per edge, in `mesh.edges()` order.
pub fn edge_lengths(mesh: &TriMesh, x: &[[f64; 3]]) -> Vec<f64> {
    assert_eq!(x.len(), mesh.n_vertices(), "one position per vertex");
    mesh.edges()
        .iter()
        .map(|&[a, b]| dist(x[a], x[b]))
        .collect()
}

/// Engineering strain `(r − r0)/r0` of every edge.
///
/// # Arguments
/// * `mesh` — connectivity;
/// * `rest_lengths` — `r0` per edge (`RestState::edge_lengths`), `> 0`;
/// * `x` — one position per vertex.
///
/// # Panics
/// If the array lengths do not match the mesh.
pub fn edge_strains(mesh: &TriMesh, rest_lengths: &[f64], x: &[[f64; 3]]) -> Vec<f64> {
    assert_eq!(
        rest_lengths.len(),
        mesh.n_edges(),
        "one rest length per edge"
    );
    edge_lengths(mesh, x)
        .iter()
        .zip(rest_lengths)
        .map(|(r, r0)| (r - r0) / r0)
        .collect()
}

/// Per-vertex mean and mean square of an edge quantity over incident edges.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct VertexEdgeStrain {
    /// `(1/d_v) Σ_{e ∋ v} s_e`, `d_v` the number of edges at `v`.
    pub mean: Vec<f64>,
    /// `(1/d_v) Σ_{e ∋ v} s_e²`.
    pub mean_square: Vec<f64>,
}

/// Mean and mean square of `edge_values` (e.g. edge strains) over the edges
/// incident to each vertex. Vertices without edges get `0`.
///
/// # Panics
/// If `edge_values.len() != mesh.n_edges()`.
pub fn vertex_edge_strain(mesh: &TriMesh, edge_values: &[f64]) -> VertexEdgeStrain {
    assert_eq!(edge_values.len(), mesh.n_edges(), "one value per edge");
    let n = mesh.n_vertices();
    let mut sum = vec![0.0; n];
    let mut sum_sq = vec![0.0; n];
    let mut count = vec![0usize; n];
    for (&[a, b], &s) in mesh.edges().iter().zip(edge_values) {
        for v in [a, b] {
            sum[v] += s;
            sum_sq[v] += s * s;
            count[v] += 1;
        }
    }
    let div = |s: Vec<f64>| -> Vec<f64> {
        s.iter()
            .zip(&count)
            .map(|(s, &c)| if c == 0 { 0.0 } else { s / c as f64 })
            .collect()
    };
    VertexEdgeStrain {
        mean: div(sum),
        mean_square: div(sum_sq),
    }
}

/// Unsigned area of every face at positions `x`, `½ |(b − a) × (c − a)|`.
pub fn face_areas(mesh: &TriMesh, x: &[[f64; 3]]) -> Vec<f64> {
    assert_eq!(x.len(), mesh.n_vertices(), "one position per vertex");
    mesh.faces()
        .iter()
        .map(|&[a, b, c]| triangle_area_3d(x[a], x[b], x[c]))
        .collect()
}

/// Reference area `A₀` of every face from its flat rest coordinates
/// (`RestState::face_reference`, one `[[x, y]; 3]` per face).
pub fn reference_face_areas(face_reference: &[[[f64; 2]; 3]]) -> Vec<f64> {
    face_reference.iter().map(triangle_area_2d).collect()
}

/// Area ratio `J = A/A₀` of every face.
///
/// # Arguments
/// * `mesh` — connectivity;
/// * `face_reference` — flat rest coordinates per face
///   (`RestState::face_reference`);
/// * `x` — one position per vertex.
///
/// `J` is unsigned (no orientation): a face turned inside out still has
/// `J > 0`.
pub fn face_area_ratios(
    mesh: &TriMesh,
    face_reference: &[[[f64; 2]; 3]],
    x: &[[f64; 3]],
) -> Vec<f64> {
    assert_eq!(
        face_reference.len(),
        mesh.n_faces(),
        "one reference per face"
    );
    face_areas(mesh, x)
        .iter()
        .zip(reference_face_areas(face_reference))
        .map(|(a, a0)| a / a0)
        .collect()
}

/// Area strain `ε = (J − 1)/2` from area ratios `J` (one per face).
pub fn face_area_strains(area_ratios: &[f64]) -> Vec<f64> {
    area_ratios.iter().map(|j| 0.5 * (j - 1.0)).collect()
}

/// Barycentric vertex areas: `A_v = (1/3) Σ_{f ∋ v} A_f`.
///
/// # Arguments
/// * `mesh` — connectivity;
/// * `face_areas` — one area per face (usually the reference areas from
///   [`reference_face_areas`]).
///
/// `Σ_v A_v = Σ_f A_f`. A vertex in no face gets `0`.
pub fn vertex_reference_areas(mesh: &TriMesh, face_areas: &[f64]) -> Vec<f64> {
    assert_eq!(face_areas.len(), mesh.n_faces(), "one area per face");
    let mut out = vec![0.0; mesh.n_vertices()];
    for (tri, &a) in mesh.faces().iter().zip(face_areas) {
        for &v in tri {
            out[v] += a / 3.0;
        }
    }
    out
}

/// Weighted average of a face quantity over the faces incident to each
/// vertex: `q_v = Σ_{f ∋ v} w_f q_f / Σ_{f ∋ v} w_f`.
///
/// # Arguments
/// * `mesh` — connectivity;
/// * `face_weights` — one weight per face, `≥ 0` (the reference areas for
///   an area-weighted average in the rest configuration);
/// * `face_values` — one value per face.
///
/// A vertex whose incident weights sum to zero gets `0`.
pub fn vertex_face_average(mesh: &TriMesh, face_weights: &[f64], face_values: &[f64]) -> Vec<f64> {
    assert_eq!(face_weights.len(), mesh.n_faces(), "one weight per face");
    assert_eq!(face_values.len(), mesh.n_faces(), "one value per face");
    let n = mesh.n_vertices();
    let mut num = vec![0.0; n];
    let mut den = vec![0.0; n];
    for ((tri, &w), &q) in mesh.faces().iter().zip(face_weights).zip(face_values) {
        for &v in tri {
            num[v] += w * q;
            den[v] += w;
        }
    }
    num.iter()
        .zip(&den)
        .map(|(n, &d)| if d > 0.0 { n / d } else { 0.0 })
        .collect()
}

pub use crate::energy::StencilShare;

/// Per-vertex amounts from per-stencil values: each stencil's value split
/// among its vertices by `share`.
///
/// # Arguments
/// * `n_vertices` — length of the output;
/// * `stencils` — `(vertex ids, value)` per stencil;
/// * `share` — the split rule.
///
/// `Σ_v out_v = Σ_s value_s` (up to rounding).
///
/// # Panics
/// If a stencil is empty, has a vertex `≥ n_vertices`, or is shorter than a
/// `Centre` position.
pub fn distribute_to_vertices<'a>(
    n_vertices: usize,
    stencils: impl IntoIterator<Item = (&'a [usize], f64)>,
    share: StencilShare,
) -> Vec<f64> {
    let mut out = vec![0.0; n_vertices];
    for (stencil, value) in stencils {
        assert!(!stencil.is_empty(), "empty stencil");
        match share {
            StencilShare::Equal => {
                let part = value / stencil.len() as f64;
                for &v in stencil {
                    out[v] += part;
                }
            }
            StencilShare::Centre(k) => {
                assert!(k < stencil.len(), "centre position {k} outside the stencil");
                out[stencil[k]] += value;
            }
        }
    }
    out
}

/// Per-vertex density (value per reference area) from per-stencil values.
///
/// # Arguments
/// * `stencils` — `(vertex ids, value)` per stencil (e.g. one energy term's
///   stencils and [`Energy::stencil_values`]);
/// * `share` — how a value is split among its stencil's vertices;
/// * `vertex_areas` — `A_v` per vertex, from [`vertex_reference_areas`]
///   (one third of the incident reference faces' area); its length is the
///   number of vertices.
///
/// Returns `ρ_v = (share of v) / A_v`, so `Σ_v ρ_v A_v = Σ_s value_s`.
/// A vertex with `A_v = 0` (in no face) gets `0` if it received nothing and
/// `NaN` otherwise.
pub fn stencil_vertex_density<'a>(
    stencils: impl IntoIterator<Item = (&'a [usize], f64)>,
    share: StencilShare,
    vertex_areas: &[f64],
) -> Vec<f64> {
    distribute_to_vertices(vertex_areas.len(), stencils, share)
        .iter()
        .zip(vertex_areas)
        .map(|(&q, &a)| {
            if a > 0.0 {
                q / a
            } else if q == 0.0 {
                0.0
            } else {
                f64::NAN
            }
        })
        .collect()
}

/// Per-vertex density of term `t` of `energy`, *weighted* by the term's
/// weight: `Σ_v ρ_v A_v = weight · Σ_s E_s` (the term's entry in
/// [`Energy::term_values`]).
///
/// # Arguments
/// * `energy`, `t` — the energy and the index of the term in it;
/// * `x` — positions, `3n` values (`x[3v + d]`), as the energy takes them;
/// * `share` — split rule (`Centre(1)` for angular springs on triplets);
/// * `vertex_areas` — from [`vertex_reference_areas`].
pub fn term_vertex_density(
    energy: &Energy,
    t: usize,
    x: &[f64],
    share: StencilShare,
    vertex_areas: &[f64],
) -> Vec<f64> {
    assert_eq!(
        vertex_areas.len(),
        energy.n_vertices(),
        "one area per vertex"
    );
    let wt = &energy.terms()[t];
    let values = energy.stencil_values(t, x);
    stencil_vertex_density(
        values
            .iter()
            .enumerate()
            .map(|(s, &v)| (wt.term.stencil(s), wt.weight * v)),
        share,
        vertex_areas,
    )
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::energy::{Order, Term};
    use crate::mesh::{mobius, strip, triangle_patch, LatticeMesh};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn assert_close(a: f64, b: f64, tol: f64) {
        assert!((a - b).abs() <= tol, "{a} vs {b} (tol {tol})");
    }

    /// The standard twisted annulus (non-isometric) of a Möbius lattice;
    /// consistent with `(x + L, y) ≡ (x, −y)`.
    fn mobius_embedding(mesh: &LatticeMesh) -> Vec<[f64; 3]> {
        crate::embed::embed(mesh, &crate::embed::TwistedAnnulus::for_mesh(mesh).unwrap())
    }

    #[test]
    fn uniform_dilatation_of_flat_patches() {
        for mesh in [strip(4, 9, 0.3).unwrap(), triangle_patch(6, 1.7).unwrap()] {
            for e in [-0.1, 0.02, 0.1] {
                // dilate, then a rigid motion: rotate in plane by atan(4/3),
                // lay the plane onto xz and translate
                let x: Vec<[f64; 3]> = mesh
                    .reference
                    .iter()
                    .map(|&[u, v]| {
                        let (u, v) = ((1.0 + e) * u, (1.0 + e) * v);
                        let (c, s) = (0.6, 0.8);
                        [c * u - s * v + 1.0, -2.0, s * u + c * v + 0.5]
                    })
                    .collect();
                let strains = edge_strains(&mesh.mesh, &mesh.rest.edge_lengths, &x);
                for s in &strains {
                    assert_close(*s, e, 1e-13);
                }
                let vs = vertex_edge_strain(&mesh.mesh, &strains);
                for v in 0..mesh.n_vertices() {
                    assert_close(vs.mean[v], e, 1e-13);
                    assert_close(vs.mean_square[v], e * e, 1e-13);
                }
                let j = face_area_ratios(&mesh.mesh, &mesh.rest.face_reference, &x);
                for &jf in &j {
                    assert_close(jf, (1.0 + e) * (1.0 + e), 1e-13);
                }
                let eps = face_area_strains(&j);
                let a0 = reference_face_areas(&mesh.rest.face_reference);
                let ev = vertex_face_average(&mesh.mesh, &a0, &eps);
                for &q in &ev {
                    assert_close(q, e + 0.5 * e * e, 1e-13);
                }
            }
        }
    }

    #[test]
    fn dilating_a_mobius_embedding_scales_strains_and_areas() {
        let mesh = mobius(6, 45, 0.2).unwrap();
        let x = mobius_embedding(&mesh);
        let e = 0.07;
        let y: Vec<[f64; 3]> = x.iter().map(|p| p.map(|c| (1.0 + e) * c)).collect();
        // rest = the undilated embedding's own lengths
        let r0 = edge_lengths(&mesh.mesh, &x);
        for s in edge_strains(&mesh.mesh, &r0, &y) {
            assert_close(s, e, 1e-13);
        }
        let j_x = face_area_ratios(&mesh.mesh, &mesh.rest.face_reference, &x);
        let j_y = face_area_ratios(&mesh.mesh, &mesh.rest.face_reference, &y);
        for (a, b) in j_x.iter().zip(&j_y) {
            assert_close(b / a, (1.0 + e) * (1.0 + e), 1e-13);
        }
    }

    #[test]
    fn vertex_areas_sum_to_the_reference_area() {
        for mesh in [
            mobius(4, 30, 0.1).unwrap(),
            strip(3, 8, 1.0).unwrap(),
            triangle_patch(5, 2.0).unwrap(),
        ] {
            let a0 = reference_face_areas(&mesh.rest.face_reference);
            let av = vertex_reference_areas(&mesh.mesh, &a0);
            let total: f64 = av.iter().sum();
            assert_close(total, mesh.reference_area(), 1e-12 * total);
            assert!(av.iter().all(|&a| a > 0.0));
        }
    }

    /// Test term: `E = |x_a − x_b|²` on the mesh edges.
    struct SquaredEdges(Vec<[usize; 2]>);
    impl Term for SquaredEdges {
        fn name(&self) -> &str {
            "squared-edges"
        }
        fn role(&self) -> crate::energy::TermRole {
            crate::energy::TermRole::Stretching
        }
        fn n_stencils(&self) -> usize {
            self.0.len()
        }
        fn stencil(&self, s: usize) -> &[usize] {
            &self.0[s]
        }
        fn max_stencil_size(&self) -> usize {
            2
        }
        fn local(&self, _s: usize, x: &[f64], order: Order, _g: &mut [f64], _h: &mut [f64]) -> f64 {
            assert_eq!(order, Order::Value, "test term: values only");
            (0..3).map(|k| (x[k] - x[3 + k]).powi(2)).sum()
        }
    }

    #[test]
    fn densities_integrate_back_to_the_total_on_a_mobius_band() {
        let mesh = mobius(6, 40, 0.25).unwrap();
        let a0 = reference_face_areas(&mesh.rest.face_reference);
        let av = vertex_reference_areas(&mesh.mesh, &a0);
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let integral = |rho: &[f64]| rho.iter().zip(&av).map(|(r, a)| r * a).sum::<f64>();

        // triplets, all to the centre
        let tv: Vec<f64> = (0..mesh.triplets.len())
            .map(|_| rng.gen_range(0.0..2.0))
            .collect();
        let rho = stencil_vertex_density(
            mesh.triplets.iter().map(|t| &t[..]).zip(tv.iter().copied()),
            StencilShare::Centre(1),
            &av,
        );
        let total: f64 = tv.iter().sum();
        assert_close(integral(&rho), total, 1e-12 * total);
        // a vertex's share is exactly the sum over triplets centred there
        let v = mesh.triplets[10][1];
        let direct: f64 = mesh
            .triplets
            .iter()
            .zip(&tv)
            .filter(|(t, _)| t[1] == v)
            .map(|(_, x)| x)
            .sum();
        assert_close(rho[v] * av[v], direct, 1e-13);

        // faces and edges, equal shares
        let fv: Vec<f64> = (0..mesh.mesh.n_faces())
            .map(|_| rng.gen_range(-1.0..1.0))
            .collect();
        let rho = stencil_vertex_density(
            mesh.mesh
                .faces()
                .iter()
                .map(|f| &f[..])
                .zip(fv.iter().copied()),
            StencilShare::Equal,
            &av,
        );
        let total: f64 = fv.iter().sum();
        assert_close(
            integral(&rho),
            total,
            1e-12 * fv.iter().map(|v| v.abs()).sum::<f64>(),
        );

        // through an Energy, weighted
        let x = mobius_embedding(&mesh);
        let flat: Vec<f64> = x.iter().flatten().copied().collect();
        let energy = crate::energy::Energy::new(mesh.n_vertices())
            .with_term(3.5, Box::new(SquaredEdges(mesh.mesh.edges().to_vec())));
        let rho = term_vertex_density(&energy, 0, &flat, StencilShare::Equal, &av);
        let total = energy.term_values(&flat)[0].value;
        assert_close(integral(&rho), total, 1e-12 * total);
    }

    #[test]
    fn distribute_splits_equally() {
        let out = distribute_to_vertices(
            4,
            [(&[0usize, 1, 2][..], 3.0), (&[2usize, 3][..], 1.0)],
            StencilShare::Equal,
        );
        assert_eq!(out, vec![1.0, 1.0, 1.5, 0.5]);
        let rho = stencil_vertex_density(
            [(&[0usize, 1][..], 1.0)],
            StencilShare::Centre(0),
            &[0.5, 0.0, 0.0],
        );
        assert_eq!(rho, vec![2.0, 0.0, 0.0]);
    }
}

//! The generated triangular-lattice mesh shared by both models.
//!
//! Lives here: [`LatticeMesh`] (connectivity + reference coordinates + rest
//! state + lattice lines) and [`LatticeKind`]. Generators live in
//! `strip.rs` and `patch.rs`; this file only holds the result type and the
//! checks every generator's output satisfies.
//!
//! The per-stencil data of [`RestState`] — rest lengths, the triplets'
//! relative stiffness, the reference area — are plain values a caller may
//! edit after generation (an inhomogeneous or defective lattice; the
//! validation layer's deliberately wrong models perturb them there):
//! nothing here reads global state.
//!
//! Reference data is stored per stencil in *unwrapped* flat coordinates, so a
//! stencil that crosses a periodic or Möbius seam still sees its true rest
//! shape: `edge_reference[e]`, `face_reference[f]` (in the face's own vertex
//! order) and `triplet_reference[t]`.

use super::topology::TriMesh;
use crate::geometry::triangle_area_2d;

/// Which generator produced a lattice mesh, with its parameters.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum LatticeKind {
    /// Plain strip: rows `0..=rows`, `per_row` points a row, free ends.
    Strip { rows: usize, per_row: usize },
    /// Periodic strip (`(x + L, y) ≡ (x, y)`): orientable, two boundary loops.
    Annulus { rows: usize, per_row: usize },
    /// Möbius strip (`(x + L, y) ≡ (x, −y)`), `rows` even.
    Mobius { rows: usize, per_row: usize },
    /// Triangle-shaped patch of side `side` (in lattice spacings).
    TrianglePatch { side: usize },
    /// Rhombus of `side × side` lattice spacings (60° corners).
    Rhombus { side: usize },
    /// Rhombus with periodic identification of opposite sides (a torus).
    PeriodicPatch { side: usize },
    /// A single isolated triangle.
    SingleTriangle,
    /// A mesh read from a file (`mesh::from_file`).
    File { vertices: usize, faces: usize },
}

impl LatticeKind {
    /// Short name used in scenes and outputs.
    pub fn name(&self) -> &'static str {
        match self {
            LatticeKind::Strip { .. } => "strip",
            LatticeKind::Annulus { .. } => "annulus",
            LatticeKind::Mobius { .. } => "mobius",
            LatticeKind::TrianglePatch { .. } => "triangle",
            LatticeKind::Rhombus { .. } => "rhombus",
            LatticeKind::PeriodicPatch { .. } => "periodic",
            LatticeKind::SingleTriangle => "single-triangle",
            LatticeKind::File { .. } => "file",
        }
    }
}

/// Direction of a lattice line in the reference frame of its centre vertex.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum LineDirection {
    /// Along `x` (0°).
    D0,
    /// At +60°.
    D60,
    /// At +120° (equivalently −60°).
    D120,
}

/// Rest (reference) state of every stencil, in unwrapped flat coordinates,
/// and the per-stencil material data.
#[derive(Debug, Clone)]
pub struct RestState {
    /// Rest length of each edge (`r0` on an undeformed lattice).
    pub edge_lengths: Vec<f64>,
    /// Flat reference positions of each face's vertices, in face order.
    pub face_reference: Vec<[[f64; 2]; 3]>,
    /// Flat reference positions of each edge's two vertices (`edges()[e]` order).
    pub edge_reference: Vec<[[f64; 2]; 2]>,
    /// Flat reference positions of each triplet's three points.
    pub triplet_reference: Vec<[[f64; 2]; 3]>,
    /// Relative stiffness of each triplet's angular spring (it multiplies
    /// `kθ`): 1 on the paper's homogeneous lattice.
    pub triplet_stiffness: Vec<f64>,
    /// Relative stiffness of each edge's linear spring (it multiplies
    /// `k_l`), `edges()` order: 1 on the paper's homogeneous lattice.
    pub edge_stiffness: Vec<f64>,
    /// The area energies are normalised by (`Ψ = E/(k_l A)`): the sum of
    /// the reference face areas as generated.
    pub reference_area: f64,
}

/// A triangular-lattice mesh with everything both models need.
#[derive(Debug, Clone)]
pub struct LatticeMesh {
    pub kind: LatticeKind,
    pub mesh: TriMesh,
    /// Lattice spacing `r0`.
    pub spacing: f64,
    /// Flat reference coordinates of each vertex (the representative copy
    /// inside the fundamental domain for periodic kinds).
    pub reference: Vec<[f64; 2]>,
    /// The reference in 3-D, when it is not flat (file meshes whose rest
    /// shape is given as a 3-D surface; `reference` then holds its `(x, y)`
    /// and the rest shapes are in `rest`). `None` for flat references.
    pub reference_3d: Option<Vec<[f64; 3]>>,
    pub rest: RestState,
    /// Straight triplets `[i−1, i, i+1]` along the three lattice directions,
    /// centre vertex in the middle; across seams too.
    pub triplets: Vec<[usize; 3]>,
    /// Direction of each triplet in its centre vertex's reference frame.
    pub triplet_direction: Vec<LineDirection>,
    /// For strip kinds: vertex index of `(column i, row j)` is `j * per_row + i`.
    pub grid: Option<StripGrid>,
}

/// Row/column layout of strip-family meshes (docs/design.md §3).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct StripGrid {
    /// Number of row gaps `m` (rows are `0..=m`).
    pub rows: usize,
    /// Points per row `N_l`.
    pub per_row: usize,
    /// Nominal length `L = N_l r0` (periodic kinds) or `(N_l − 1) r0` (strip).
    pub length: f64,
    /// Width `w = m (√3/2) r0`.
    pub width: f64,
}

impl StripGrid {
    /// Vertex index of column `i`, row `j`.
    pub fn vertex(&self, i: usize, j: usize) -> usize {
        j * self.per_row + i
    }
    /// Realised aspect ratio `a = L / w`.
    pub fn aspect_ratio(&self) -> f64 {
        self.length / self.width
    }
    /// Centreline (row `m/2`) vertex indices in column order (needs even `m`).
    pub fn centreline(&self) -> Vec<usize> {
        let j = self.rows / 2;
        (0..self.per_row).map(|i| self.vertex(i, j)).collect()
    }
}

impl LatticeMesh {
    pub fn n_vertices(&self) -> usize {
        self.mesh.n_vertices()
    }

    /// Reference (flat) area of the mesh, [`RestState::reference_area`]:
    /// the sum of the reference face areas as generated.
    pub fn reference_area(&self) -> f64 {
        self.rest.reference_area
    }

    /// Removes triplet `t` (its angular spring) with its reference,
    /// direction and stiffness; the other triplets keep their order.
    pub fn remove_triplet(&mut self, t: usize) {
        self.triplets.remove(t);
        self.triplet_direction.remove(t);
        self.rest.triplet_reference.remove(t);
        self.rest.triplet_stiffness.remove(t);
    }

    /// Flat reference positions lifted to 3D (`z = 0`), one per vertex.
    pub fn flat_positions(&self) -> Vec<[f64; 3]> {
        self.reference.iter().map(|p| [p[0], p[1], 0.0]).collect()
    }

    /// The reference positions in 3-D: [`LatticeMesh::reference_3d`] when
    /// the reference is not flat, else [`LatticeMesh::flat_positions`].
    pub fn reference_positions(&self) -> Vec<[f64; 3]> {
        match &self.reference_3d {
            Some(r) => r.clone(),
            None => self.flat_positions(),
        }
    }

    /// Lattice lines found topologically (docs/design.md §3): in each vertex's
    /// ordered link, neighbours three faces apart form a straight triplet.
    /// Used to cross-check the generator's own `triplets`.
    pub fn topological_triplets(&self) -> Vec<[usize; 3]> {
        let mut out = Vec::new();
        for v in 0..self.mesh.n_vertices() {
            let (ring, closed) = self.mesh.vertex_link(v);
            let d = ring.len();
            if closed {
                if d == 6 {
                    for k in 0..3 {
                        out.push([ring[k], v, ring[k + 3]]);
                    }
                }
            } else {
                for k in 0..d.saturating_sub(3) {
                    out.push([ring[k], v, ring[k + 3]]);
                }
            }
        }
        out
    }
}

/// Canonical form of a triplet for set comparison (ends sorted).
pub fn canonical_triplet(t: [usize; 3]) -> [usize; 3] {
    if t[0] <= t[2] {
        t
    } else {
        [t[2], t[1], t[0]]
    }
}

/// Builds rest-state data from unwrapped per-face / per-triplet positions:
/// edge references and rest lengths follow `mesh`'s edge numbering (for
/// generators, and for tests that rebuild a mesh with reordered faces).
///
/// Rest lengths are the reference edge lengths, every triplet's stiffness
/// is 1, and the reference area is the sum of the face areas: the paper's
/// homogeneous, stress-free lattice.
pub fn rest_state(
    mesh: &TriMesh,
    face_reference: Vec<[[f64; 2]; 3]>,
    triplet_reference: Vec<[[f64; 2]; 3]>,
) -> RestState {
    let mut edge_reference = vec![[[f64::NAN; 2]; 2]; mesh.n_edges()];
    for (f, tri) in mesh.faces().iter().enumerate() {
        for k in 0..3 {
            let e = mesh.face_edges()[f][k];
            let (p, q) = ((k + 1) % 3, (k + 2) % 3);
            let [a, _b] = mesh.edges()[e];
            let (pa, pb) = if tri[p] == a {
                (face_reference[f][p], face_reference[f][q])
            } else {
                (face_reference[f][q], face_reference[f][p])
            };
            edge_reference[e] = [pa, pb];
        }
    }
    let edge_lengths: Vec<f64> = edge_reference.iter().map(edge_length).collect();
    let reference_area = face_reference.iter().map(triangle_area_2d).sum();
    RestState {
        edge_stiffness: vec![1.0; edge_lengths.len()],
        edge_lengths,
        face_reference,
        edge_reference,
        triplet_stiffness: vec![1.0; triplet_reference.len()],
        triplet_reference,
        reference_area,
    }
}

/// Length of a reference edge `[a, b]`.
pub fn edge_length([a, b]: &[[f64; 2]; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    (dx * dx + dy * dy).sqrt()
}

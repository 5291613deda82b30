//! Measurements on a deformed sheet (docs/design.md §8).
//!
//! Lives here, one job per file:
//! * [`centreline`] — discrete curvature `κ(i)` and torsion `τ(i)` of a
//!   polyline (SI eq. disCurv), arclength, switching points, zero and peak
//!   counts;
//! * [`strain`] — edge strains, face area ratios `J = A/A₀`, per-vertex
//!   averages and the per-stencil → per-vertex density routine;
//! * [`kabsch`] — optimal rigid alignment of two point sets, RMS and max
//!   distance;
//! * [`intersect`] — self-intersection count of a triangle mesh;
//! * [`principal`] — principal curvature directions per vertex (bending
//!   and ruling line fields).
//!
//! Positions are one `&[[f64; 3]]` buffer per shape (vertex `v` at `x[v]`),
//! beside the connectivity. Nothing here assumes a globally oriented mesh:
//! areas are unsigned, the intersection test never looks at a face's
//! orientation, and curve frames are built from the curve alone.

pub mod centreline;
pub mod intersect;
pub mod kabsch;
pub mod principal;
pub mod strain;

pub use centreline::{
    centreline_measures, lattice_centreline, CentrelineError, CurveCounts, CurveMeasures,
    CurveParams,
};
pub use intersect::{self_intersections, triangles_intersect, IntersectParams, IntersectionReport};
pub use kabsch::{kabsch_align, AlignError, Alignment};
pub use strain::{
    distribute_to_vertices, edge_lengths, edge_strains, face_area_ratios, face_area_strains,
    face_areas, reference_face_areas, stencil_vertex_density, term_vertex_density,
    vertex_edge_strain, vertex_face_average, vertex_reference_areas, StencilShare,
    VertexEdgeStrain,
};

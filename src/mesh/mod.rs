//! Meshes shared by both models: connectivity, lattice generators.
//!
//! Lives here: [`TriMesh`] (orientation-free connectivity), [`LatticeMesh`]
//! (a generated lattice with rest state and lattice lines) and the
//! generators of docs/design.md §3, and [`mesh_from_reference`] (meshes read
//! from files). Geometry (positions) is not stored in a mesh; it
//! is one `&[[f64; 3]]` buffer beside it.

pub mod from_file;
pub mod lattice_mesh;
pub mod patch;
pub mod strip;
pub mod topology;

pub use from_file::{mesh_from_reference, FileMesh, FileMeshError};
pub use lattice_mesh::{LatticeKind, LatticeMesh, LineDirection, RestState, StripGrid};
pub use patch::{periodic_patch, rhombus, single_triangle, triangle_patch, PatchError};
pub use strip::{annulus, mobius, strip, StripError, StripIdentification, StripSize};
pub use topology::{MeshError, TriMesh};

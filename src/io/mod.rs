//! Output writers (atomic file writes, VTK `.vtu` meshes, JSON reports) and
//! the mesh-file readers.
//!
//! Lives here, one job per file:
//! * [`atomic`] — [`write_atomic`]: a file appears complete or not at all
//!   (temp file in the target's directory, fsync, rename), so a sweep split
//!   into shards can write each case's result independently (docs/design.md §9);
//! * [`vtk`] — [`write_vtu`]: a triangle mesh with named point and cell data
//!   as a VTK XML UnstructuredGrid, through vtkio, written atomically;
//! * [`json`] — [`write_json_atomic`]: any `Serialize` value, pretty-printed;
//! * [`read`] — [`read_mesh_file`]: triangle meshes from `.vtu`, `.vtk`,
//!   `.obj` files (the scene keys `mesh.kind = file`, `start.shape = file`),
//!   and [`read_dump`]: positions from a LAMMPS dump ([`DumpError`]).
//!
//! Every writer serialises into memory first and then calls
//! [`write_atomic`]; errors are [`OutputError`], naming the path.

pub mod atomic;
pub mod json;
pub mod matrix_market;
pub mod read;
pub mod vtk;

use std::path::PathBuf;

pub use atomic::write_atomic;
pub use json::{to_json_pretty, write_json_atomic};
pub use matrix_market::{symmetric_matrix_market, vector_matrix_market};
pub use read::dump::{read_dump, DumpError};
pub use read::{parse_mesh_bytes, read_mesh_file, FileFormat, MeshFile, PointField, ReadError};
pub use vtk::{vtu_bytes, write_vtu, FieldData, VtuFields};

/// Errors of the output writers.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    #[error("writing {path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("serialising JSON: {0}")]
    Json(#[from] serde_json::Error),
    #[error("serialising VTK: {0}")]
    Vtk(String),
    #[error("{location} field {name:?} has {got} entries, expected {expected}")]
    FieldLength {
        location: &'static str,
        name: String,
        got: usize,
        expected: usize,
    },
    #[error("{location} field {name:?} appears twice")]
    DuplicateField {
        location: &'static str,
        name: String,
    },
    #[error("cell {cell} uses vertex {vertex}, but there are {n_points} points")]
    VertexOutOfRange {
        cell: usize,
        vertex: usize,
        n_points: usize,
    },
}

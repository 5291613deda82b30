//! Readers of triangle meshes from files: VTK (`.vtu` XML as latcon writes
//! it, legacy `.vtk`) and Wavefront OBJ.
//!
//! Lives here: [`MeshFile`] (points, triangles and named point fields, as
//! read — nothing checked beyond what the format itself says), [`FileFormat`]
//! (the registry of readable formats, chosen by file extension),
//! [`read_mesh_file`] / [`parse_mesh_bytes`] and [`ReadError`], whose every
//! message names the file and, where there is one, the element (point,
//! triangle, field) that is wrong. The geometric checks (manifold, NaN,
//! zero-area, lattice lines) are the mesh builder's (`mesh::from_file`).
//!
//! No reader panics on any input: indices are checked before use and
//! vtkio's parsers run under `catch_unwind` (a panic inside the third-party
//! parser becomes a [`ReadError`]; the fuzz test `tests/fuzz.rs` counts
//! them separately).

pub mod dump;
pub mod obj;
pub mod vtk;

use std::path::Path;

/// A readable mesh-file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileFormat {
    /// VTK XML UnstructuredGrid (`.vtu`), as latcon writes it (uncompressed,
    /// ascii, binary or raw-appended arrays).
    Vtu,
    /// Legacy VTK (`.vtk`, ascii or binary): `UNSTRUCTURED_GRID` of
    /// triangles or `POLYDATA` with triangle `POLYGONS`.
    Vtk,
    /// Wavefront OBJ (`.obj`): `v` and triangular `f` lines.
    Obj,
}

impl FileFormat {
    /// Every readable format, in a fixed order.
    pub const ALL: [FileFormat; 3] = [Self::Vtu, Self::Vtk, Self::Obj];

    /// The file extension (without the dot).
    pub fn extension(self) -> &'static str {
        match self {
            FileFormat::Vtu => "vtu",
            FileFormat::Vtk => "vtk",
            FileFormat::Obj => "obj",
        }
    }

    /// The format of `path`, by its extension (case-insensitive).
    pub fn of_path(path: &Path) -> Option<FileFormat> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        Self::ALL.into_iter().find(|f| f.extension() == ext)
    }

    /// `.vtu | .vtk | .obj`, for messages.
    pub fn list() -> String {
        Self::ALL
            .iter()
            .map(|f| format!(".{}", f.extension()))
            .collect::<Vec<_>>()
            .join(" | ")
    }
}

/// A named per-point field: `components` values per point, point-major.
#[derive(Debug, Clone, PartialEq)]
pub struct PointField {
    pub name: String,
    pub components: usize,
    pub values: Vec<f64>,
}

/// A triangle mesh as read from a file.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MeshFile {
    /// Point coordinates in file order.
    pub points: Vec<[f64; 3]>,
    /// Triangles as point indices (each `< points.len()`), in file order.
    pub triangles: Vec<[usize; 3]>,
    /// Point fields (VTK point data; none for OBJ).
    pub point_fields: Vec<PointField>,
}

impl MeshFile {
    /// The point field `name`, if the file has one.
    pub fn point_field(&self, name: &str) -> Option<&PointField> {
        self.point_fields.iter().find(|f| f.name == name)
    }
}

/// Why a mesh file could not be read. The `Display` names the file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("file `{file}`: {problem}")]
pub struct ReadError {
    pub file: String,
    pub problem: String,
}

impl ReadError {
    pub fn new(file: &str, problem: impl Into<String>) -> Self {
        Self {
            file: file.to_string(),
            problem: problem.into(),
        }
    }
}

/// Reads the mesh file at `path`, its format chosen by extension.
pub fn read_mesh_file(path: &Path) -> Result<MeshFile, ReadError> {
    let name = path.display().to_string();
    let format = FileFormat::of_path(path).ok_or_else(|| {
        ReadError::new(
            &name,
            format!(
                "unknown mesh format (extension); readable: {}",
                FileFormat::list()
            ),
        )
    })?;
    let bytes = std::fs::read(path).map_err(|e| ReadError::new(&name, e.to_string()))?;
    parse_mesh_bytes(&bytes, format, &name)
}

/// Parses the bytes of a mesh file of `format`; `name` is used in
/// messages.
pub fn parse_mesh_bytes(
    bytes: &[u8],
    format: FileFormat,
    name: &str,
) -> Result<MeshFile, ReadError> {
    let mesh = match format {
        FileFormat::Vtu => vtk::parse_vtu(bytes, name)?,
        FileFormat::Vtk => vtk::parse_legacy(bytes, name)?,
        FileFormat::Obj => obj::parse_obj(bytes, name)?,
    };
    check_indices(&mesh, name)?;
    Ok(mesh)
}

/// Every triangle's indices are points of the file, every field has one
/// entry per point.
fn check_indices(mesh: &MeshFile, name: &str) -> Result<(), ReadError> {
    let n = mesh.points.len();
    for (t, tri) in mesh.triangles.iter().enumerate() {
        if let Some(&v) = tri.iter().find(|&&v| v >= n) {
            return Err(ReadError::new(
                name,
                format!(
                    "triangle {t} uses point {v}, but the file has {n} points (0 ..= {})",
                    n.saturating_sub(1)
                ),
            ));
        }
    }
    for f in &mesh.point_fields {
        if f.components == 0 || Some(f.values.len()) != n.checked_mul(f.components) {
            return Err(ReadError::new(
                name,
                format!(
                    "point field `{}` has {} values, expected {} points × {} components = {}",
                    f.name,
                    f.values.len(),
                    n,
                    f.components,
                    n.saturating_mul(f.components)
                ),
            ));
        }
    }
    Ok(())
}

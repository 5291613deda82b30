//! Start shapes read from files (`start.shape = file`).
//!
//! Lives here: [`read_start`]. The file's points are the start positions of
//! the mesh's vertices in order: their number must equal the mesh's vertex
//! count, every coordinate must be finite, and a file with triangles must
//! have the mesh's triangles (as vertex sets, in any order) — otherwise its
//! vertices are numbered differently and the shape would be scrambled.
//! Formats: `.vtu`, `.vtk`, `.obj` (latcon's mesh readers) and LAMMPS
//! `custom` dumps `.dump` with columns `id x y z` (the last snapshot; atom
//! `id` is vertex `id − 1`, as `latcon export lammps` numbers them).

use std::collections::HashSet;
use std::path::Path;

use latcon::io::{parse_mesh_bytes, FileFormat};
use latcon::mesh::LatticeMesh;

/// Start positions for `mesh` from the file at `path`; errors name the file
/// and the vertex or triangle.
pub fn read_start(path: &Path, mesh: &LatticeMesh) -> Result<Vec<[f64; 3]>, String> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| format!("file `{name}`: {e}"))?;
    parse_start(&bytes, path, mesh)
}

/// [`read_start`] on the file's bytes (`path` gives the format and the name
/// in messages).
pub fn parse_start(bytes: &[u8], path: &Path, mesh: &LatticeMesh) -> Result<Vec<[f64; 3]>, String> {
    let name = path.display().to_string();
    let n = mesh.n_vertices();
    let is_dump = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("dump"));
    let (points, triangles) = if is_dump {
        let text = std::str::from_utf8(bytes)
            .map_err(|e| format!("file `{name}`: not UTF-8 text (byte {})", e.valid_up_to()))?;
        let p = latcon::io::read_dump(text, n).map_err(|e| format!("file `{name}`: {e}"))?;
        (p, Vec::new())
    } else {
        let format = FileFormat::of_path(path).ok_or_else(|| {
            format!(
                "file `{name}`: unknown start format (extension); readable: {} | .dump",
                FileFormat::list()
            )
        })?;
        let f = parse_mesh_bytes(bytes, format, &name).map_err(|e| e.to_string())?;
        (f.points, f.triangles)
    };
    if points.len() != n {
        return Err(format!(
            "file `{name}` has {} points, the mesh has {n} vertices (one start position per vertex)",
            points.len()
        ));
    }
    if let Some((v, p)) = points
        .iter()
        .enumerate()
        .find(|(_, p)| !p.iter().all(|c| c.is_finite()))
    {
        return Err(format!(
            "file `{name}`: vertex {v} has non-finite coordinates {p:?}"
        ));
    }
    if !triangles.is_empty() {
        let sorted = |t: [usize; 3]| {
            let mut t = t;
            t.sort_unstable();
            t
        };
        let faces: HashSet<[usize; 3]> = mesh.mesh.faces().iter().map(|&t| sorted(t)).collect();
        if triangles.len() != faces.len() {
            return Err(format!(
                "file `{name}` has {} triangles, the mesh {} (its vertices would not be the mesh's)",
                triangles.len(),
                faces.len()
            ));
        }
        let mut seen = HashSet::new();
        for (t, &tri) in triangles.iter().enumerate() {
            let key = sorted(tri);
            if !faces.contains(&key) || !seen.insert(key) {
                return Err(format!(
                    "file `{name}`: triangle {t} {tri:?} is not a triangle of the mesh (or repeats one): the file's vertices are numbered differently"
                ));
            }
        }
    }
    Ok(points)
}

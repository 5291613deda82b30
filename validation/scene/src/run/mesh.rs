//! Builds the mesh a scene names: a generator's lattice, or a mesh file
//! (`mesh.kind = file`, `latcon::mesh::from_file`) with its reference
//! coordinates from the point field `mesh.reference_field`.

use crate::run::error::RunError;
use std::path::Path;

use latcon::io::{read_mesh_file, MeshFile};
use latcon::mesh::{self, mesh_from_reference, LatticeMesh, StripSize};

use crate::mutant::{perturb_mesh, Mutant};
use crate::{MeshKind, MeshSpec, ModelKind, Scene};

/// The mesh plus, for strip kinds, how its size was chosen, and for file
/// meshes where it came from.
pub struct BuiltMesh {
    pub lattice: LatticeMesh,
    pub strip: Option<StripSize>,
    pub file: Option<FileMeshInfo>,
}

/// What a file mesh was read from and what the lattice model may use.
#[derive(Debug, Clone)]
pub struct FileMeshInfo {
    pub path: String,
    /// `points`, or the point field the reference coordinates came from.
    pub reference: String,
    pub flat_reference: bool,
    /// Why the straight triplets are ill-defined (the lattice model
    /// refuses the mesh then), naming the vertex.
    pub triplet_problem: Option<String>,
}

/// Generates the lattice mesh of a validated [`MeshSpec`], or reads it,
/// with `mutant`'s defect of the mesh, if any ([`crate::mutant`]).
pub fn build_mesh(spec: &MeshSpec, mutant: Option<Mutant>) -> Result<BuiltMesh, RunError> {
    build_mesh_inner(spec, mutant).map_err(RunError::Mesh)
}

fn build_mesh_inner(spec: &MeshSpec, mutant: Option<Mutant>) -> Result<BuiltMesh, String> {
    let mut built = build_true_mesh(spec)?;
    perturb_mesh(mutant, &mut built.lattice);
    Ok(built)
}

fn build_true_mesh(spec: &MeshSpec) -> Result<BuiltMesh, String> {
    if spec.kind == MeshKind::File {
        return read_file_mesh(spec);
    }
    if spec.kind.is_strip() {
        let a = spec.aspect_ratio.expect("validated");
        let rows = spec.rows.expect("validated");
        let size = StripSize::from_aspect_ratio(a, rows, spec.width).map_err(|e| e.to_string())?;
        let lattice = match spec.kind {
            MeshKind::Strip => mesh::strip(rows, size.per_row, size.spacing),
            MeshKind::Annulus => mesh::annulus(rows, size.per_row, size.spacing),
            MeshKind::Mobius => mesh::mobius(rows, size.per_row, size.spacing),
            _ => unreachable!(),
        }
        .map_err(|e| e.to_string())?;
        Ok(BuiltMesh {
            lattice,
            strip: Some(size),
            file: None,
        })
    } else {
        let side = spec.side.unwrap_or(1);
        let lattice = match spec.kind {
            MeshKind::Triangle => mesh::triangle_patch(side, spec.spacing),
            MeshKind::Rhombus => mesh::rhombus(side, spec.spacing),
            MeshKind::Periodic => mesh::periodic_patch(side, spec.spacing),
            MeshKind::SingleTriangle => mesh::single_triangle(spec.spacing),
            _ => unreachable!(),
        }
        .map_err(|e| e.to_string())?;
        Ok(BuiltMesh {
            lattice,
            strip: None,
            file: None,
        })
    }
}

/// The mesh of `mesh.path`, reference from `mesh.reference_field`.
fn read_file_mesh(spec: &MeshSpec) -> Result<BuiltMesh, String> {
    let path = spec.path.as_deref().expect("validated");
    let file = read_mesh_file(Path::new(path)).map_err(|e| format!("mesh.path: {e}"))?;
    let (name, reference) = reference_of(&file, spec.reference_field.as_deref())
        .map_err(|e| format!("mesh.path: file `{path}`: {e}"))?;
    let built = mesh_from_reference(file.triangles, &reference)
        .map_err(|e| format!("mesh.path: file `{path}` (reference `{name}`): {e}"))?;
    Ok(BuiltMesh {
        lattice: built.lattice,
        strip: None,
        file: Some(FileMeshInfo {
            path: path.to_string(),
            reference: name,
            flat_reference: built.flat_reference,
            triplet_problem: built.triplet_problem,
        }),
    })
}

/// The reference coordinates: the named point field (2 or 3 components;
/// `points`: the point coordinates); by default `reference` if the file
/// has it, else the points.
fn reference_of(file: &MeshFile, field: Option<&str>) -> Result<(String, Vec<[f64; 3]>), String> {
    let name = match field {
        Some(f) => f,
        None if file.point_field("reference").is_some() => "reference",
        None => "points",
    };
    if name == "points" {
        return Ok((name.to_string(), file.points.clone()));
    }
    let Some(f) = file.point_field(name) else {
        let have: Vec<&str> = file.point_fields.iter().map(|f| f.name.as_str()).collect();
        return Err(format!(
            "mesh.reference_field = {name}: no such point field (the file has: {}; or `points`)",
            if have.is_empty() {
                "none".to_string()
            } else {
                have.join(", ")
            }
        ));
    };
    let values = match f.components {
        2 => f
            .values
            .chunks_exact(2)
            .map(|c| [c[0], c[1], 0.0])
            .collect(),
        3 => f
            .values
            .chunks_exact(3)
            .map(|c| [c[0], c[1], c[2]])
            .collect(),
        n => {
            return Err(format!(
            "mesh.reference_field = {name}: the field has {n} components; a reference needs 2 or 3"
        ))
        }
    };
    Ok((name.to_string(), values))
}

/// Refuses a file mesh the scene's model cannot use: the lattice model
/// needs its straight triplets.
pub fn check_model(built: &BuiltMesh, scene: &Scene) -> Result<(), RunError> {
    check_model_inner(built, scene).map_err(RunError::Mesh)
}

fn check_model_inner(built: &BuiltMesh, scene: &Scene) -> Result<(), String> {
    if scene.model.kind != ModelKind::Lattice {
        return Ok(());
    }
    match &built.file {
        Some(FileMeshInfo {
            path,
            triplet_problem: Some(p),
            ..
        }) => Err(format!(
            "mesh.path: file `{path}`: the lattice model takes its straight triplets from the reference geometry, and they are ill-defined at {p}; use model.kind = continuum, or a triangular-lattice mesh"
        )),
        _ => Ok(()),
    }
}

//! Builds the mesh a scene names.

use latcon::mesh::{self, LatticeMesh, StripSize};

use crate::scene::{MeshKind, MeshSpec};

/// The mesh plus, for strip kinds, how its size was chosen.
pub struct BuiltMesh {
    pub lattice: LatticeMesh,
    pub strip: Option<StripSize>,
}

/// Generates the lattice mesh of a validated [`MeshSpec`].
pub fn build_mesh(spec: &MeshSpec) -> Result<BuiltMesh, String> {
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
        })
    }
}

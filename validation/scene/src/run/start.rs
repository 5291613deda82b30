//! Builds the initial shape a scene names (docs/design.md §4), or reads it
//! (`start.shape = file`: the points of a `.vtu`, `.vtk`, `.obj`, or the
//! atoms of a LAMMPS `.dump`, one per mesh vertex in vertex order).

use crate::run::error::RunError;
use latcon::embed::{
    self, Cylinder, Embedding, Flat, Saddle, SadowskyBand, Sphere, TwistedAnnulus, DEFAULT_RHO,
};
use latcon::mesh::LatticeMesh;
use std::path::Path;

use rand::{Rng, SeedableRng};

use super::summary::{StartMade, StartRecord};
use crate::{StartShape, StartSpec};

/// Initial positions (`x[3v + d]`) and a record of how they were made.
#[derive(Debug, Clone)]
pub struct Start {
    pub x: Vec<f64>,
    pub info: StartRecord,
}

fn centroid(mesh: &LatticeMesh) -> [f64; 2] {
    let n = mesh.reference.len() as f64;
    let s = mesh
        .reference
        .iter()
        .fold([0.0, 0.0], |a, p| [a[0] + p[0] / n, a[1] + p[1] / n]);
    s
}

/// Embeds `mesh` as `spec` says, then adds the optional seeded perturbation.
pub fn build_start(mesh: &LatticeMesh, spec: &StartSpec) -> Result<Start, RunError> {
    build_start_inner(mesh, spec).map_err(RunError::Start)
}

fn build_start_inner(mesh: &LatticeMesh, spec: &StartSpec) -> Result<Start, String> {
    let err = |e: embed::EmbedError| e.to_string();
    let mut info = StartRecord::new(StartMade::Scene(spec.shape));
    if mesh.reference_3d.is_some() && spec.shape != StartShape::File {
        return Err(format!(
            "start.shape = {} embeds the flat reference, but the mesh's reference is not flat; use start.shape = file",
            spec.shape.as_str()
        ));
    }
    let positions: Vec<[f64; 3]> = match spec.shape {
        StartShape::File => {
            let path = spec.path.as_deref().expect("validated");
            super::start_file::read_start(Path::new(path), mesh)
                .map_err(|e| format!("start.path: {e}"))?
        }
        StartShape::Flat => embed::embed(mesh, &Flat),
        StartShape::Cylinder => {
            let r = spec.radius.expect("validated");
            let c = Cylinder::new(r, spec.lattice_angle).map_err(err)?;
            info.radius = Some(r);
            info.lattice_angle = Some(spec.lattice_angle);
            embed::embed(mesh, &c)
        }
        StartShape::Sphere => {
            let r = spec.radius.expect("validated");
            let s = Sphere::new(r, centroid(mesh)).map_err(err)?;
            info.radius = Some(r);
            embed::embed(mesh, &s)
        }
        StartShape::Saddle => {
            let r = spec.radius.expect("validated");
            let s = Saddle::new(r, centroid(mesh)).map_err(err)?;
            info.radius = Some(r);
            embed::embed(mesh, &s)
        }
        StartShape::Sadowsky => {
            let band = match spec.bend_radius {
                Some(r) => {
                    let g = mesh.grid.expect("Möbius mesh has a grid");
                    SadowskyBand::new(g.length, g.width, r)
                }
                None => SadowskyBand::for_mesh(mesh, spec.rho.unwrap_or(DEFAULT_RHO)),
            }
            .map_err(err)?;
            info.construction = Some("smoothed triangular (Sadowsky-type) developable band".into());
            info.bend_radius = Some(band.radius());
            info.bend_radius_max = Some(band.r_max());
            info.rho = Some(band.rho());
            info.zone_entries = Some(band.entries());
            embed::embed(mesh, &band as &dyn Embedding)
        }
        StartShape::TwistedAnnulus => {
            let t = TwistedAnnulus::for_mesh(mesh).map_err(err)?;
            info.centreline_radius = Some(t.length() / (2.0 * std::f64::consts::PI));
            embed::embed(mesh, &t)
        }
    };
    let mut x = embed::flatten(&positions);
    if spec.scale != 1.0 {
        let n = positions.len().max(1) as f64;
        let c = positions.iter().fold([0.0; 3], |a, p| {
            [a[0] + p[0] / n, a[1] + p[1] / n, a[2] + p[2] / n]
        });
        for (i, v) in x.iter_mut().enumerate() {
            *v = c[i % 3] + spec.scale * (*v - c[i % 3]);
        }
        info.scale = Some(spec.scale);
    }
    if spec.perturbation > 0.0 {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(spec.seed);
        for v in &mut x {
            *v += spec.perturbation * rng.gen_range(-1.0..1.0);
        }
        info.perturbation = Some(spec.perturbation);
        info.seed = Some(spec.seed);
    }
    Ok(Start { x, info })
}

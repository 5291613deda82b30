//! Builds the initial shape a scene names (DESIGN §4).

use latcon::embed::{
    self, Cylinder, Embedding, Flat, Saddle, SadowskyBand, Sphere, TwistedAnnulus, DEFAULT_RHO,
};
use latcon::mesh::LatticeMesh;
use rand::{Rng, SeedableRng};
use serde_json::json;

use crate::scene::{StartShape, StartSpec};

/// Initial positions (`x[3v + d]`) and a record of how they were made.
#[derive(Debug, Clone)]
pub struct Start {
    pub x: Vec<f64>,
    pub info: serde_json::Value,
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
pub fn build_start(mesh: &LatticeMesh, spec: &StartSpec) -> Result<Start, String> {
    let err = |e: embed::EmbedError| e.to_string();
    let (positions, mut info): (Vec<[f64; 3]>, serde_json::Value) = match spec.shape {
        StartShape::Flat => (embed::embed(mesh, &Flat), json!({"shape": "flat"})),
        StartShape::Cylinder => {
            let r = spec.radius.expect("validated");
            let c = Cylinder::new(r, spec.lattice_angle).map_err(err)?;
            (
                embed::embed(mesh, &c),
                json!({"shape": "cylinder", "radius": r, "lattice_angle": spec.lattice_angle}),
            )
        }
        StartShape::Sphere => {
            let r = spec.radius.expect("validated");
            let s = Sphere::new(r, centroid(mesh)).map_err(err)?;
            (
                embed::embed(mesh, &s),
                json!({"shape": "sphere", "radius": r}),
            )
        }
        StartShape::Saddle => {
            let r = spec.radius.expect("validated");
            let s = Saddle::new(r, centroid(mesh)).map_err(err)?;
            (
                embed::embed(mesh, &s),
                json!({"shape": "saddle", "radius": r}),
            )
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
            let info = json!({
                "shape": "sadowsky",
                "construction": "smoothed triangular (Sadowsky-type) developable band",
                "bend_radius": band.radius(),
                "bend_radius_max": band.r_max(),
                "rho": band.rho(),
                "zone_entries": band.entries(),
            });
            (embed::embed(mesh, &band as &dyn Embedding), info)
        }
        StartShape::TwistedAnnulus => {
            let t = TwistedAnnulus::for_mesh(mesh).map_err(err)?;
            (
                embed::embed(mesh, &t),
                json!({"shape": "twisted-annulus", "centreline_radius": t.length() / (2.0 * std::f64::consts::PI)}),
            )
        }
    };
    let mut x = embed::flatten(&positions);
    if spec.perturbation > 0.0 {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(spec.seed);
        for v in &mut x {
            *v += spec.perturbation * rng.gen_range(-1.0..1.0);
        }
        info["perturbation"] = json!(spec.perturbation);
        info["seed"] = json!(spec.seed);
    }
    Ok(Start { x, info })
}

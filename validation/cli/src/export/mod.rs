//! `latcon export`: a scene written for another tool.
//!
//! Lives here: [`lammps_export`] (scene → [`lammps::LammpsExport`], with
//! the refusals for what LAMMPS's harmonic styles cannot express) and the
//! command's driver [`cmd_export_lammps`]. The file formats are in
//! `lammps.rs`.

pub mod lammps;

use std::path::Path;

use latcon_checks::scene::Loaded;
use latcon_scene::run::{mesh::build_mesh, model::SceneModel, start::build_start};
use latcon_scene::{ModelKind, Scene};

/// The LAMMPS form of a lattice `scene` (its start shape, its moduli, its
/// gradient tolerance as LAMMPS's force tolerance); an error naming the
/// key for anything else.
pub fn lammps_export(scene: &Scene) -> Result<lammps::LammpsExport, String> {
    if scene.model.kind != ModelKind::Lattice {
        return Err(
            "model.kind: LAMMPS export needs `lattice` (bonds and angles); the continuum model has no LAMMPS form"
                .to_string(),
        );
    }
    if scene.model.lattice_bending != latcon_lattice::LatticeBending::Angular {
        return Err(
            "model.lattice_bending: LAMMPS export needs `angular` (angle_style harmonic); dihedral springs are not exported"
                .to_string(),
        );
    }
    if scene.model.terms != latcon_lattice::LatticeTerms::All {
        return Err(
            "model.terms: LAMMPS export needs `all` (springs and angular springs)".to_string(),
        );
    }
    let built = build_mesh(&scene.mesh, None)?;
    latcon_scene::run::mesh::check_model(&built, scene)?;
    let start = build_start(&built.lattice, &scene.start)?;
    let model = SceneModel::new(scene, &built.lattice, None)?;
    let mut export = lammps::LammpsExport::new(
        &scene.name,
        &built.lattice,
        &start.x,
        model.lattice.spring_stiffness,
        model.lattice.bending_stiffness,
    );
    export.force_tolerance = scene.minimiser.gradient_tolerance;
    if let Some(n) = scene.minimiser.max_iterations {
        export.max_iterations = n;
    }
    Ok(export)
}

/// `latcon export lammps SCENE [--set …] --out DIR`; returns the exit code
/// (2: bad scene or directory, nothing written; 1: a write failed).
pub fn cmd_export_lammps(spec: &str, set: &[String], out: &Path) -> i32 {
    let (scene, source) = match latcon_checks::scene::load_any(spec, set) {
        Ok((Loaded::Scene(s), source)) => (s, source),
        Ok((Loaded::Check(c), source)) => {
            eprintln!(
                "error: {source}: scene `{}` is a check scene; only minimisation scenes are exported",
                c.scene.name
            );
            return 2;
        }
        Err(e) => {
            eprintln!("error: {e}");
            return 2;
        }
    };
    if out.exists() && !out.is_dir() {
        eprintln!(
            "error: --out {}: exists and is not a directory",
            out.display()
        );
        return 2;
    }
    let export = match lammps_export(&scene) {
        Ok(e) => e,
        Err(e) => {
            eprintln!("error: {source}: {e}");
            return 2;
        }
    };
    if let Err(e) = lammps::write(&export, out) {
        eprintln!("error: writing {}: {e}", out.display());
        return 1;
    }
    println!(
        "wrote {dir}/{{{}, {}, {}}}: {} atoms, {} bonds, {} angles\n\
         energy of the start: (cd {dir} && lmp -in {})   minimise with CG: (cd {dir} && lmp -in {})",
        export.data_name(),
        export.energy_script_name(),
        export.minimise_script_name(),
        export.positions.len(),
        export.bonds.len(),
        export.angles.len(),
        export.energy_script_name(),
        export.minimise_script_name(),
        dir = out.display(),
    );
    0
}

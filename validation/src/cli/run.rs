//! `latcon run SCENE`: loads and checks the scene, then runs it as a
//! minimisation (lattice, continuum), a ribbon or a check scene, writes
//! its outputs (and `--modes`, `--export-hessian` extras) and maps the
//! outcome to the exit code.

use std::path::PathBuf;

use crate::scene;

/// A check scene (moduli, helix, dilatation, graphene): computes its checks
/// and writes `<out>/<name>.json`.
fn cmd_run_check(scene: &scene::Scene, source: &str, out: &std::path::Path) -> i32 {
    let value = match crate::checks::run_check_scene(scene, false) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("error: {source}: {e}");
            return 1;
        }
    };
    let path = out.join(format!("{}.json", scene.name));
    if let Err(e) = std::fs::create_dir_all(out)
        .map_err(|e| e.to_string())
        .and_then(|_| latcon::io::write_json_atomic(&path, &value).map_err(|e| e.to_string()))
    {
        eprintln!("error: writing {}: {e}", path.display());
        return 1;
    }
    let s = &value["summary"];
    println!(
        "check scene {} ({source}): {} hold, {} fail, {} inconclusive, {} errata (SI values the measurement contradicts)",
        scene.name, s["holds"], s["failures"], s["inconclusive"], s["errata"]
    );
    if let Some(results) = value["results"]["results"].as_array() {
        for r in results {
            let mark = match (r["is_erratum"].as_bool(), r["verdict"].as_str()) {
                (Some(true), _) => "ERRATUM",
                (_, Some("inconclusive")) => "inconclusive",
                _ if r["pass"].as_bool() == Some(true) => "pass",
                _ => "FAIL",
            };
            println!(
                "  [{mark:>12}] {}: expected {}, measured {}",
                r["title"].as_str().unwrap_or(""),
                r["expected"],
                r["measured"]
            );
        }
    }
    println!("wrote {}", path.display());
    if s["failures"].as_u64().unwrap_or(0) > 0 {
        1
    } else {
        0
    }
}

/// A ribbon scene (`model.kind = ribbon`): runs, writes `<out>/<name>.json`
/// and `.vtu`; exit 0 converged, 3 not converged, 1 failure, 2 for the
/// sheet-only flags.
fn cmd_run_ribbon(
    scene: &scene::Scene,
    source: &str,
    out: &std::path::Path,
    quiet: bool,
    modes: Option<usize>,
    export_hessian: bool,
) -> i32 {
    for (given, flag) in [
        (modes.is_some(), "--modes"),
        (export_hessian, "--export-hessian"),
    ] {
        if given {
            eprintln!("error: {flag}: {source} has model.kind = ribbon; {flag} applies to the sheet models (lattice, continuum)");
            return 2;
        }
    }
    let outcome = match crate::run::ribbon::run_ribbon(scene, source, !quiet, None) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("error: {source}: {e}");
            return 1;
        }
    };
    if let Err(e) = crate::run::ribbon::write_ribbon_outputs(&outcome, out) {
        eprintln!("error: writing results to {}: {e}", out.display());
        return 1;
    }
    println!("{}", outcome.summary_text());
    println!("wrote {}", out.display());
    if outcome.converged() {
        0
    } else {
        3
    }
}

/// `--modes n` against the scene: a minimisation scene with at least `n`
/// degrees of freedom.
fn check_modes(scene: &scene::Scene, source: &str, n: usize) -> Result<(), String> {
    if scene.check.is_some() {
        return Err(format!(
            "--modes {n}: {source} is a check scene; --modes applies to scenes that compute a shape"
        ));
    }
    let vertices = crate::run::mesh::build_mesh(&scene.mesh, None)
        .map_err(|e| format!("{source}: {e}"))?
        .lattice
        .n_vertices();
    let dof = 3 * vertices;
    if n > dof {
        return Err(format!(
            "--modes {n}: allowed 1 ..= {dof} (the degrees of freedom of {source}: 3 × {vertices} vertices)"
        ));
    }
    Ok(())
}

pub(super) fn cmd_run(
    spec: &str,
    set: &[String],
    out: Option<PathBuf>,
    quiet: bool,
    resume: bool,
    modes: Option<usize>,
    export_hessian: bool,
) -> i32 {
    let (scene, source) = match scene::load(spec, set) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return 2;
        }
    };
    let out = out.unwrap_or_else(|| PathBuf::from("runs").join(&scene.name));
    if out.exists() && !out.is_dir() {
        eprintln!(
            "error: --out {}: exists and is not a directory",
            out.display()
        );
        return 2;
    }
    if scene.model.kind == scene::ModelKind::Ribbon {
        return cmd_run_ribbon(&scene, &source, &out, quiet, modes, export_hessian);
    }
    if let Some(n) = modes {
        if let Err(e) = check_modes(&scene, &source, n) {
            eprintln!("error: {e}");
            return 2;
        }
    }
    if scene.check.is_none() {
        // mesh and start files are input: a bad one exits 2, nothing written
        if let Err(e) = crate::run::check_inputs(&scene) {
            eprintln!("error: {source}: {e}");
            return 2;
        }
    }
    if scene.check.is_some() {
        if export_hessian {
            eprintln!(
                "error: --export-hessian: {source} is a check scene; it applies to scenes that compute a shape"
            );
            return 2;
        }
        return cmd_run_check(&scene, &source, &out);
    }
    let control = crate::run::RunControl {
        show_progress: !quiet,
        checkpoint_dir: Some(out.clone()),
        resume,
        initial: None,
        modes,
        modes_lenient: false,
        mutant: None,
    };
    let outcome = match crate::run::run_scene_with(&scene, &source, &control) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("error: {source}: {e}");
            return 1;
        }
    };
    if let Err(e) = crate::run::write_outputs(&outcome, &out) {
        eprintln!("error: writing results to {}: {e}", out.display());
        return 1;
    }
    if export_hessian {
        match crate::run::hessian_export::write_hessian(&outcome, &out) {
            Ok((h, g)) => println!("Hessian: {}, gradient: {}", h.display(), g.display()),
            Err(e) => {
                eprintln!("error: --export-hessian: {e}");
                return 1;
            }
        }
    }
    println!("{}", outcome.summary_text());
    println!("wrote {}", out.display());
    let checkpoint = crate::run::checkpoint::checkpoint_path(&out, &scene.name);
    let interrupted = outcome
        .minimiser
        .as_ref()
        .is_some_and(|r| r.stop == latcon::minimise::StopReason::Interrupted);
    if interrupted {
        println!(
            "interrupted: checkpoint {} (continue with the same command plus --resume)",
            checkpoint.display()
        );
        return 130;
    }
    let _ = std::fs::remove_file(&checkpoint);
    if outcome.converged() {
        0
    } else {
        3
    }
}

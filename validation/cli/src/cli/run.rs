//! `latcon run SCENE`: loads and checks the scene, then runs it as a
//! minimisation (lattice, continuum), a ribbon or a check scene, writes
//! its outputs (and `--modes`, `--export-hessian` extras) and maps the
//! outcome to the exit code.

use std::path::PathBuf;

use latcon_checks::scene::{load_any, CheckScene, Loaded};
use latcon_checks::Summary;
use latcon_report::Verdict;
use latcon_scene as scene;

/// A check scene: computes its checks and writes `<out>/<name>.json`.
fn cmd_run_check(c: &CheckScene, source: &str, out: &std::path::Path) -> i32 {
    let (run, value) = match latcon_checks::registry::run_check_scene(c, false, None) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("error: {source}: {e}");
            return 1;
        }
    };
    let name = &c.scene.name;
    let path = out.join(format!("{name}.json"));
    if let Err(e) = std::fs::create_dir_all(out)
        .map_err(|e| e.to_string())
        .and_then(|_| latcon::io::write_json_atomic(&path, &value).map_err(|e| e.to_string()))
    {
        eprintln!("error: writing {}: {e}", path.display());
        return 1;
    }
    let s = Summary::of(&run.results);
    println!(
        "check scene {name} ({source}): {} hold, {} fail, {} inconclusive, {} errata (SI values the measurement contradicts); not counted: {} derived, {} informational",
        s.holds, s.failures, s.inconclusive, s.errata, s.derived, s.informational
    );
    for r in &run.results {
        let mark = match r.verdict {
            _ if r.is_erratum => "ERRATUM",
            Verdict::Inconclusive => "inconclusive",
            Verdict::Holds => "pass",
            Verdict::Fails => "FAIL",
        };
        println!(
            "  [{mark:>12}] {}: expected {}, measured {}",
            r.title,
            json_number(r.expected),
            json_number(r.measured)
        );
    }
    println!("wrote {}", path.display());
    if s.failures > 0 {
        1
    } else {
        0
    }
}

/// A number as its JSON record shows it (`NaN` and `±inf` as strings, the
/// records' convention).
fn json_number(v: f64) -> serde_json::Value {
    if v.is_finite() {
        serde_json::json!(v)
    } else {
        serde_json::json!(v.to_string())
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
    let outcome = match latcon_scene::run::ribbon::run_ribbon(scene, source, !quiet, None) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("error: {source}: {e}");
            return 1;
        }
    };
    if let Err(e) = latcon_scene::run::ribbon::write_ribbon_outputs(&outcome, out) {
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

/// `--modes n` against the scene's mesh: at least `n` degrees of freedom.
fn check_modes(vertices: usize, source: &str, n: usize) -> Result<(), String> {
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
    let (loaded, source) = match load_any(spec, set) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return 2;
        }
    };
    let name = match &loaded {
        Loaded::Scene(s) => &s.name,
        Loaded::Check(c) => &c.scene.name,
    };
    let out = out.unwrap_or_else(|| PathBuf::from("runs").join(name));
    if out.exists() && !out.is_dir() {
        eprintln!(
            "error: --out {}: exists and is not a directory",
            out.display()
        );
        return 2;
    }
    let scene = match loaded {
        Loaded::Scene(s) => s,
        Loaded::Check(c) => {
            let flag = match (modes, export_hessian) {
                (Some(n), _) => Some(format!("--modes {n}")),
                (None, true) => Some("--export-hessian".to_string()),
                (None, false) => None,
            };
            if let Some(flag) = flag {
                eprintln!(
                    "error: {flag}: {source} is a check scene; it applies to scenes that compute a shape"
                );
                return 2;
            }
            return cmd_run_check(&c, &source, &out);
        }
    };
    if scene.model.kind == scene::ModelKind::Ribbon {
        return cmd_run_ribbon(&scene, &source, &out, quiet, modes, export_hessian);
    }
    // the mesh and start (their files are input: a bad one exits 2,
    // nothing written), built once for the checks and the run
    let prepared = match latcon_scene::run::prepare(&scene, None, true) {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: {source}: {e}");
            return 2;
        }
    };
    if let Some(n) = modes {
        if let Err(e) = check_modes(prepared.mesh.lattice.n_vertices(), &source, n) {
            eprintln!("error: {e}");
            return 2;
        }
    }
    let control = latcon_scene::run::RunControl {
        show_progress: !quiet,
        checkpoint_dir: Some(out.clone()),
        resume,
        initial: None,
        modes,
        modes_lenient: false,
        mutant: None,
    };
    let outcome = match latcon_scene::run::run_prepared(&scene, &source, prepared, &control) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("error: {source}: {e}");
            return 1;
        }
    };
    if let Err(e) = latcon_scene::run::write_outputs(&outcome, &out) {
        eprintln!("error: writing results to {}: {e}", out.display());
        return 1;
    }
    if export_hessian {
        match latcon_scene::run::hessian_export::write_hessian(&outcome, &out) {
            Ok((h, g)) => println!("Hessian: {}, gradient: {}", h.display(), g.display()),
            Err(e) => {
                eprintln!("error: --export-hessian: {e}");
                return 1;
            }
        }
    }
    println!("{}", outcome.summary_text());
    println!("wrote {}", out.display());
    let checkpoint = latcon_scene::run::checkpoint::checkpoint_path(&out, &scene.name);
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

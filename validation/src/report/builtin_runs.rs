//! `latcon report` (current form): runs the built-in scenes and writes an index.
//!
//! For now (foundation issue) the report runs every built-in scene, writes
//! each one's `.vtu` and JSON into `<out>/scenes/<name>/`, and an index
//! (`index.md`, `index.json`) listing them with their energies and stop
//! reasons. The validation-harness issue grows it into the full report.

use std::path::Path;

use serde_json::json;

use crate::run::{run_scene, write_outputs};
use crate::scene;

/// Runs all built-in scenes into `out`; returns a printable summary.
pub fn run_report(out: &Path, quiet: bool) -> Result<String, String> {
    let mut rows = Vec::new();
    let mut md = String::from("# latcon report\n\n| scene | description | Ψ | Ψ_s | Ψ_b | stop | iterations | wall time (s) |\n|---|---|---|---|---|---|---|---|\n");
    for b in scene::builtin_scenes() {
        let (sc, source) = scene::load(b.name, &[]).map_err(|e| e.to_string())?;
        // check scenes (moduli, helix, …) are not minimisations; the full
        // report runs them through `checks::run_check_scene`
        if sc.check.is_some() {
            continue;
        }
        let outcome = run_scene(&sc, &source, !quiet).map_err(|e| format!("{}: {e}", b.name))?;
        let dir = out.join("scenes").join(&sc.name);
        write_outputs(&outcome, &dir)?;
        let e = &outcome.final_energies.lattice;
        let stop = outcome
            .minimiser
            .as_ref()
            .map(|r| r.stop.as_str())
            .unwrap_or("none");
        let iterations = outcome
            .minimiser
            .as_ref()
            .map(|r| r.iterations)
            .unwrap_or(0);
        md += &format!(
            "| [{}](scenes/{}/{}.json) | {} | {:.10e} | {:.10e} | {:.10e} | {} | {} | {:.3} |\n",
            sc.name,
            sc.name,
            sc.name,
            sc.description,
            e.psi,
            e.psi_s,
            e.psi_b,
            stop,
            iterations,
            outcome.wall_time
        );
        rows.push(json!({
            "scene": sc.name,
            "description": sc.description,
            "psi": e.psi, "psi_s": e.psi_s, "psi_b": e.psi_b,
            "stop_reason": stop,
            "converged": outcome.converged(),
            "iterations": iterations,
            "wall_time": outcome.wall_time,
            "summary": format!("scenes/{}/{}.json", sc.name, sc.name),
        }));
    }
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    latcon::io::write_atomic(out.join("index.md"), md.as_bytes()).map_err(|e| e.to_string())?;
    latcon::io::write_json_atomic(out.join("index.json"), &json!({ "scenes": rows }))
        .map_err(|e| e.to_string())?;
    Ok(format!("report: {} scenes → {}", rows.len(), out.display()))
}

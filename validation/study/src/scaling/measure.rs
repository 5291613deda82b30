//! Measuring the series: one `latcon run` child process per point, each
//! running the point's scene from a file, its record read back.

use std::path::Path;
use std::process::Command;

use latcon_scene::run::summary::RunSummary;

use super::{planned_vertices, ScalingPlan, ScalingPoint, ScalingSeries, SCALING_A_PI, SCALING_K};
use crate::StudyError;

/// Runs one point as `exe run <its scene file>` into `dir` and reads its
/// `mobius.json` back.
pub fn measure_point(exe: &Path, dir: &Path, m: usize, plan: &ScalingPlan) -> ScalingPoint {
    match run_point(exe, dir, m, plan) {
        Ok(p) => p,
        Err(e) => ScalingPoint::missing(m, format!("failed: {e}")),
    }
}

/// The scene of the point at `m`: the built-in `mobius` band at `a = 4π`,
/// `k = 1e-3`, cut after the plan's iterations (`gtol = 1e-12`, which none
/// reaches first), with its history and no `.vtu`.
pub fn point_scene(m: usize, plan: &ScalingPlan) -> Result<latcon_scene::Scene, StudyError> {
    let (base, source) = latcon_scene::load("mobius", &[])?;
    let mut scene = base
        .with_strip(SCALING_A_PI as f64 * std::f64::consts::PI, m)
        .with_stretchability(SCALING_K)
        .with_gradient_tolerance(1e-12);
    scene.minimiser.max_iterations = Some(plan.iterations);
    scene.minimiser.linear_solver = plan.linear_solver;
    scene.output.history = true;
    scene.output.vtu = false;
    Ok(scene.validated(&source)?)
}

fn run_point(
    exe: &Path,
    dir: &Path,
    m: usize,
    plan: &ScalingPlan,
) -> Result<ScalingPoint, StudyError> {
    std::fs::create_dir_all(dir).map_err(|source| StudyError::PointIo {
        path: dir.to_path_buf(),
        source,
    })?;
    // the child runs the scene as a file: what it computes is this value
    let file = dir.join("scene.toml");
    let text = toml::to_string(&point_scene(m, plan)?)?;
    latcon::io::write_atomic(&file, text.as_bytes()).map_err(|source| StudyError::WriteScene {
        path: file.clone(),
        source,
    })?;
    let out = Command::new(exe)
        .args(["run", "--quiet"])
        .arg(&file)
        .arg("--out")
        .arg(dir)
        .output()
        .map_err(|source| StudyError::Spawn {
            program: exe.to_path_buf(),
            source,
        })?;
    // exit 3: not converged, as a run cut after a few iterations is
    if !out.status.success() && out.status.code() != Some(3) {
        let err = String::from_utf8_lossy(&out.stderr);
        return Err(StudyError::ChildFailed {
            status: out.status,
            last_line: err.trim().lines().last().unwrap_or("").to_string(),
        });
    }
    let path = dir.join("mobius.json");
    let text = std::fs::read_to_string(&path).map_err(|source| StudyError::PointIo {
        path: path.clone(),
        source,
    })?;
    let summary: RunSummary =
        serde_json::from_str(&text).map_err(|source| StudyError::RunRecord {
            path: path.clone(),
            source,
        })?;
    let minimiser = summary
        .minimiser
        .ok_or(StudyError::NoMinimiserRecord { path })?;
    let times: Vec<f64> = minimiser
        .history
        .unwrap_or_default()
        .iter()
        .filter_map(|h| h.time)
        .collect();
    let (first, steady) = iteration_times(&times);
    let memory = summary.memory;
    Ok(ScalingPoint {
        m,
        vertices: summary.mesh.vertices,
        iterations: Some(minimiser.iterations),
        first,
        steady,
        krylov_iterations: Some(minimiser.krylov_iterations),
        peak_bytes: memory.map(|m| m.peak_resident_bytes),
        bytes_per_vertex: memory.map(|m| m.bytes_per_vertex),
        failure: match (first, steady, memory) {
            (None, _, _) => Some("no iteration recorded".into()),
            (_, None, _) => Some("one iteration only: no steady time".into()),
            (_, _, None) => Some("no peak memory (not Linux?)".into()),
            _ => None,
        },
    })
}

/// First iteration and median later iteration from the accepted points'
/// times since the minimiser started (the first is the start itself).
pub fn iteration_times(times: &[f64]) -> (Option<f64>, Option<f64>) {
    let mut steps: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    if steps.is_empty() {
        return (None, None);
    }
    let first = steps.remove(0);
    steps.sort_by(f64::total_cmp);
    (Some(first), steps.get(steps.len() / 2).copied())
}

/// Measures every point of `plan` with `exe` (one child process each, in
/// turn) into `out/m<m>/`; without `exe`, every point is missing with the
/// reason `not_run`.
pub fn measure(
    exe: Option<&Path>,
    out: &Path,
    plan: &ScalingPlan,
    not_run: &str,
    show_progress: bool,
) -> ScalingSeries {
    let points = plan
        .rows
        .iter()
        .map(|&m| match exe {
            Some(exe) => {
                if show_progress {
                    eprintln!(
                        "scaling series: m = {m} ({} points), {} iterations",
                        planned_vertices(m).unwrap_or(0),
                        plan.iterations
                    );
                }
                measure_point(exe, &out.join(format!("m{m}")), m, plan)
            }
            None => ScalingPoint::missing(m, not_run),
        })
        .collect();
    ScalingSeries::new(plan.clone(), points)
}

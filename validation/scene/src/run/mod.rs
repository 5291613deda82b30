//! One scene, start to finish: mesh → start shape → energy → minimiser →
//! measurements → `.vtu` + JSON summary.
//!
//! Lives here: [`run_scene`] (computes, writes nothing), [`write_outputs`]
//! (writes atomically) and [`RunOutcome`] (everything a run produced, with
//! its record [`RunOutcome::summary`], a [`summary::RunSummary`]).
//! Errors in the scene are caught before this (scene validation); what can
//! still fail here is reported as a message, and nothing is written.

pub use error::RunError;
pub mod checkpoint;
pub mod error;
pub mod fields;
pub mod hessian_export;
pub mod lenient;
pub mod memory;
pub mod mesh;
pub mod model;
pub mod modes;
pub mod progress;
pub mod ribbon;
pub mod start;
pub mod start_file;
pub mod summary;

use std::path::Path;
use std::time::Instant;

use latcon::measure::{
    centreline_measures, lattice_centreline, self_intersections, CurveCounts, CurveParams,
    IntersectParams,
};
use latcon::minimise::{
    minimise_observed, FireParams, Method, MinimiseOptions, MinimiseResult, Objective,
    StopCriteria, StopReason,
};
use serde::{Deserialize, Serialize};

use crate::mutant::{MinimiserObserver, Mutant};
use crate::Scene;
use mesh::{build_mesh, BuiltMesh};
use model::{EnergyReport, SceneModel};
pub use summary::RunSummary;
use summary::{ResumedFrom, StartRecord};

/// Everything one run produced.
pub struct RunOutcome {
    pub scene: Scene,
    pub source: String,
    pub mesh: BuiltMesh,
    pub model: SceneModel,
    pub start_info: StartRecord,
    pub x0: Vec<f64>,
    pub x: Vec<f64>,
    pub start_energies: EnergyReport,
    pub final_energies: EnergyReport,
    pub minimiser: Option<MinimiseResult>,
    /// The options the minimiser ran with (FIRE's time step is derived).
    pub minimiser_options: Option<MinimiseOptions>,
    pub measurements: Measurements,
    /// The lowest Hessian eigenpairs of the final state (`--modes N`).
    pub modes: Option<latcon::minimise::Modes>,
    /// Seconds for the whole run (mesh, start, minimisation, measurements).
    pub wall_time: f64,
}

/// Shape measurements of the final state.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Measurements {
    /// Centreline (row m/2) curvature and torsion, for strip kinds.
    pub centreline: Option<latcon::measure::CurveMeasures>,
    pub centreline_counts: Option<CurveCounts>,
    /// Number of intersecting face pairs (faces sharing no vertex).
    pub self_intersections: usize,
    /// Largest |edge strain| `(r − r0)/r0`.
    pub max_abs_strain: f64,
    /// Hessian test of the final state (converged runs only): a stable
    /// minimum or a saddle (docs/design.md §7).
    pub stability: Option<latcon::minimise::Stability>,
    /// The lowest Hessian modes of the final state, digested (runs asked
    /// for modes: `latcon run --modes`, `latcon sweep --modes`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modes: Option<modes::ModesDigest>,
}

impl RunOutcome {
    pub fn converged(&self) -> bool {
        self.minimiser.as_ref().is_none_or(|r| r.stop.converged())
    }

    /// The lines `latcon run` prints.
    pub fn summary_text(&self) -> String {
        let e = &self.final_energies.lattice;
        let mut s = format!(
            "scene {} ({}): {} vertices",
            self.scene.name,
            self.source,
            self.mesh.lattice.n_vertices()
        );
        if let Some(sz) = &self.mesh.strip {
            s += &format!(
                ", m = {}, N_l = {}, a = {:.6} (requested {:.6}, rel. error {:+.2e})",
                sz.rows,
                sz.per_row,
                sz.aspect_ratio,
                sz.requested_aspect_ratio,
                sz.aspect_ratio_error()
            );
        }
        s += &format!(
            "\nk = {:e}, model: {}",
            self.scene.model.stretchability,
            self.scene.model.kind.as_str()
        );
        if let Some(c) = &self.final_energies.continuum {
            s += &format!(
                " (bending {}, stretching {}, moduli {})",
                c.bending,
                self.scene.model.stretching.map_or("none", |l| l.name()),
                c.moduli
            );
            s += &format!(
                "\ncontinuum: Ψ = {:.12e}   Ψ_s = {:.12e}   Ψ_b = {:.12e} (H² part {:.12e}, K part {:.12e})",
                c.psi, c.psi_s, c.psi_b, c.psi_b_h2, c.psi_b_k
            );
            s += "\nlattice energies of the same shape:";
        }
        s += &format!(
            "\nΨ = {:.12e}   Ψ_s = {:.12e}   Ψ_b = {:.12e}",
            e.psi, e.psi_s, e.psi_b
        );
        match &self.minimiser {
            Some(r) => {
                s += &format!(
                    "\nstop: {} after {} iterations ({} evaluations), |∇E| = {:.3e}, {:.3} s",
                    r.stop, r.iterations, r.evaluations, r.gradient_norm, r.wall_time
                )
            }
            None => s += "\nstop: none (no minimisation; energies of the start)",
        }
        if let Some(c) = &self.measurements.centreline_counts {
            s += &format!(
                "\ncentreline: κ {} zeros, {} peaks; τ {} zeros, {} peaks; {} switching points",
                c.curvature_zeros,
                c.curvature_peaks,
                c.torsion_zeros,
                c.torsion_peaks,
                c.switching_points
            );
        }
        if let Some(st) = &self.measurements.stability {
            if st.stable {
                s += "\nHessian: stable minimum (H + σI positive definite, σ = 1e-9 max|H_ii|)";
            } else {
                s += &format!(
                    "\nHessian: NOT a minimum — a saddle with λ_min ≥ −{:.3e}",
                    st.negative_eigenvalue_bound.unwrap_or(f64::NAN)
                );
            }
        }
        if let Some(m) = &self.modes {
            s += "\n";
            s += &modes::summary_line(m);
        }
        if self.measurements.self_intersections > 0 {
            s += &format!(
                "\nwarning: the final shape self-intersects ({} face pairs); the model has no self-contact",
                self.measurements.self_intersections
            );
        }
        s
    }

    /// The run's record (every parameter, energies, stop reason, history).
    pub fn summary(&self) -> RunSummary {
        RunSummary::new(self)
    }
}

/// Minimiser options of a scene. FIRE's time step is set from the largest
/// Hessian eigenvalue at the start (`dt_max = 1/√λ_max`, half the
/// velocity-Verlet stability limit) and its step cap to `r0/10`.
pub fn minimiser_options(
    scene: &Scene,
    objective: &dyn Objective,
    x0: &[f64],
    spacing: f64,
) -> MinimiseOptions {
    let spec = &scene.minimiser;
    // without a minimiser (`method = "none"`) the options are Newton's
    let method = spec.method.unwrap_or(Method::Newton);
    let max_iterations = spec.max_iterations.unwrap_or(if method == Method::Newton {
        2000
    } else {
        200_000
    });
    let mut options = MinimiseOptions {
        method,
        stop: StopCriteria {
            gradient_tolerance: spec.gradient_tolerance,
            energy_tolerance: spec.energy_tolerance,
            max_iterations,
        },
        ..Default::default()
    };
    options.newton.globalisation = spec.globalisation;
    options.newton.corrector = spec.corrector;
    options.newton.homotopy = spec.homotopy;
    options.newton.shift_decrease = spec.shift_decrease;
    options.newton.linear_solver = spec.linear_solver;
    if method == Method::Fire {
        options.fire = FireParams::scaled_to(objective, x0, 0.1 * spacing);
    }
    options
}

/// How a run is driven: progress display, checkpoints, resume.
#[derive(Debug, Clone, Default)]
pub struct RunControl {
    pub show_progress: bool,
    /// Write periodic and on-interrupt checkpoints into this directory.
    pub checkpoint_dir: Option<std::path::PathBuf>,
    /// Start from the checkpoint in `checkpoint_dir`, if there is one.
    pub resume: bool,
    /// Start from these positions instead of the scene's `[start]`.
    pub initial: Option<start::Start>,
    /// Compute the lowest `N` Hessian eigenpairs of the final state
    /// (`--modes N`; validated by the caller to lie in `1 ..= dim`).
    pub modes: Option<usize>,
    /// A failure of the eigensolver is recorded in
    /// `measurements.modes.error` instead of failing the run (sweeps: a
    /// stalled or non-finite case keeps its record).
    pub modes_lenient: bool,
    /// Build the mesh, the model and the minimiser under this deliberately
    /// wrong model ([`crate::mutant`]); `None`: the true model.
    pub mutant: Option<Mutant>,
}

/// A scene's mesh and start, built and checked once: what a run needs
/// before its model.
pub struct Prepared {
    pub mesh: BuiltMesh,
    /// The scene's `[start]` (`None`: not built, the run starts from given
    /// positions).
    pub start: Option<start::Start>,
    /// Seconds it took (counted in the run's wall time).
    pub seconds: f64,
}

/// Builds a scene's mesh (under `mutant`) and, with `with_start`, its
/// start, without computing anything else: reads and checks the mesh and
/// start files (`mesh.kind = file`, `start.shape = file`) and the mesh
/// against the model. Its error is bad input (the CLI exits 2 before
/// writing anything).
pub fn prepare(
    scene: &Scene,
    mutant: Option<Mutant>,
    with_start: bool,
) -> Result<Prepared, RunError> {
    let t0 = Instant::now();
    let mesh = build_mesh(&scene.mesh, mutant)?;
    mesh::check_model(&mesh, scene)?;
    let start = if with_start {
        Some(start::build_start(&mesh.lattice, &scene.start)?)
    } else {
        None
    };
    Ok(Prepared {
        mesh,
        start,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

/// Runs a validated scene. `show_progress` draws a progress spinner.
pub fn run_scene(scene: &Scene, source: &str, show_progress: bool) -> Result<RunOutcome, RunError> {
    run_scene_with(
        scene,
        source,
        &RunControl {
            show_progress,
            ..Default::default()
        },
    )
}

/// [`run_scene`], optionally from given initial positions instead of the
/// scene's `[start]` (a sweep's continuation in `k` starts each case from
/// the previous case's final shape). `initial.info` is recorded as the
/// summary's `start`; `initial.x` must have `3 ×` the mesh's vertex count.
pub fn run_scene_from(
    scene: &Scene,
    source: &str,
    initial: Option<start::Start>,
    show_progress: bool,
) -> Result<RunOutcome, RunError> {
    run_scene_with(
        scene,
        source,
        &RunControl {
            show_progress,
            initial,
            ..Default::default()
        },
    )
}

/// Runs a validated scene under `control` (checkpoints, resume).
pub fn run_scene_with(
    scene: &Scene,
    source: &str,
    control: &RunControl,
) -> Result<RunOutcome, RunError> {
    let prepared = prepare(scene, control.mutant, control.initial.is_none())?;
    run_prepared(scene, source, prepared, control)
}

/// [`run_scene_with`] on the mesh and start already built by [`prepare`]
/// (with `control.mutant`).
pub fn run_prepared(
    scene: &Scene,
    source: &str,
    prepared: Prepared,
    control: &RunControl,
) -> Result<RunOutcome, RunError> {
    if scene.model.kind == crate::ModelKind::Ribbon {
        return Err(RunError::Model(format!(
            "scene `{}` has model.kind = ribbon; it is run by `run::ribbon::run_ribbon` (`latcon run`), not by the sheet models' run (sweeps, --modes, --export-hessian)",
            scene.name
        )));
    }
    let t0 = Instant::now();
    let Prepared {
        mesh: mut built,
        start: scene_start,
        seconds: prepared_seconds,
    } = prepared;
    let mut start = match &control.initial {
        Some(s) if s.x.len() != 3 * built.lattice.n_vertices() => {
            return Err(RunError::Start(format!(
                "the given initial shape has {} coordinates, the mesh needs {}",
                s.x.len(),
                3 * built.lattice.n_vertices()
            )))
        }
        Some(s) => s.clone(),
        None => match scene_start {
            Some(s) => s,
            None => start::build_start(&built.lattice, &scene.start)?,
        },
    };
    // a mutant's defect of the rest state relative to the start, if any
    crate::mutant::perturb_from_start(control.mutant, &mut built.lattice, &start.x);
    let lm = &built.lattice;
    // what positions mean: mesh, start and model (not the minimiser's
    // settings, so a run may resume with another method or tolerance)
    let scene_json = checkpoint::checkpoint_scene(scene).map_err(RunError::Checkpoint)?;
    let checkpoint = control.checkpoint_dir.as_ref().map(|d| {
        (
            checkpoint::checkpoint_path(d, &scene.name),
            scene_json.clone(),
        )
    });
    let mut resumed_from = None;
    let mut resumed = None;
    if control.resume {
        if let Some((path, _)) = &checkpoint {
            if let Some(mut c) = checkpoint::read_checkpoint(path, &scene_json, start.x.len())
                .map_err(RunError::Checkpoint)?
            {
                start.info.resumed_from = Some(ResumedFrom {
                    checkpoint: path.display().to_string(),
                    iteration: c.iteration,
                    energy: c.energy,
                });
                resumed_from = Some(c.iteration);
                start.x = std::mem::take(&mut c.x);
                resumed = Some(c);
            }
        }
    }
    let model = SceneModel::new(scene, lm, control.mutant)?;
    let start_energies = model.report(lm, &start.x);
    let (x, minimiser, minimiser_options) = if scene.minimiser.method.is_none() {
        (start.x.clone(), None, None)
    } else {
        let mut options = minimiser_options(scene, model.energy(), &start.x, lm.spacing);
        crate::mutant::perturb_options(control.mutant, &mut options);
        if let Some(c) = &resumed {
            // the budget is the whole run's (checkpoint module docs)
            options.stop.max_iterations = checkpoint::remaining_iterations(
                c,
                options.method.as_str(),
                options.stop.max_iterations,
            );
        }
        let mut bar = progress::RunProgress::new(
            control.show_progress,
            &scene.name,
            options.method.as_str(),
            options.stop.gradient_tolerance,
        );
        let mut observer = checkpoint::RunObserver::new(&mut bar, checkpoint.clone());
        observer.iteration_offset = resumed_from.unwrap_or(0);
        observer.method = Some(options.method.as_str().to_string());
        let r = minimise_observed(
            &crate::mutant::MinimisedObjective::new(control.mutant, model.energy()),
            start.x.clone(),
            &options,
            &mut MinimiserObserver::new(control.mutant, &mut observer),
        );
        if let Some(e) = observer.error.take() {
            return Err(RunError::Checkpoint(format!("checkpoint: {e}")));
        }
        bar.finish(&r);
        if r.stop == StopReason::Interrupted {
            if let Some((path, scene_json)) = &checkpoint {
                checkpoint::write_checkpoint(
                    path,
                    &checkpoint::Checkpoint {
                        scene: scene_json.clone(),
                        iteration: resumed_from.unwrap_or(0) + r.iterations,
                        energy: r.energy,
                        method: Some(options.method.as_str().to_string()),
                        x: r.x.clone(),
                    },
                )
                .map_err(RunError::Checkpoint)?;
            }
        }
        (r.x.clone(), Some(r), Some(options))
    };
    if minimiser
        .as_ref()
        .is_some_and(|r| r.stop == StopReason::NonFinite)
        && !x.iter().all(|v| v.is_finite())
    {
        return Err(RunError::Compute(
            "the minimiser reached a non-finite state; nothing written".to_string(),
        ));
    }
    let final_energies = model.report(lm, &x);
    let mut measurements = measure(&built, &x);
    // the Hessian test: converged runs, and any run asked for its modes
    if control.modes.is_some() || minimiser.as_ref().is_some_and(|r| r.stop.converged()) {
        measurements.stability = latcon::minimise::stability(model.energy(), &x, 1e-9);
    }
    let modes = match control.modes {
        Some(n) => match modes::compute_modes(model.energy(), &x, n) {
            Ok(m) => {
                if let Some(st) = &mut measurements.stability {
                    // the inertia count, or the spectrum's if the inertia failed
                    if st.morse_index.is_none() {
                        st.morse_index = Some(m.morse_index);
                    }
                }
                measurements.modes = Some(modes::ModesDigest::of(&m));
                Some(m)
            }
            Err(e) if control.modes_lenient => {
                measurements.modes = Some(modes::ModesDigest::failed(n, e.to_string()));
                None
            }
            Err(e) => return Err(e),
        },
        None => None,
    };
    Ok(RunOutcome {
        scene: scene.clone(),
        source: source.to_string(),
        start_info: start.info,
        x0: start.x,
        x,
        start_energies,
        final_energies,
        minimiser,
        minimiser_options,
        measurements,
        modes,
        wall_time: prepared_seconds + t0.elapsed().as_secs_f64(),
        mesh: built,
        model,
    })
}

fn measure(built: &BuiltMesh, x: &[f64]) -> Measurements {
    let lm = &built.lattice;
    let points: Vec<[f64; 3]> = x.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
    let centreline = lattice_centreline(lm, &points)
        .ok()
        .and_then(|(pts, closed)| {
            centreline_measures(&pts, closed, lm.spacing, &CurveParams::default()).ok()
        });
    let centreline_counts = centreline.as_ref().map(|c| c.counts());
    let report = self_intersections(&lm.mesh, &points, &IntersectParams::default());
    let strains = latcon::measure::strain::edge_strains(&lm.mesh, &lm.rest.edge_lengths, &points);
    Measurements {
        centreline,
        centreline_counts,
        self_intersections: report.count,
        max_abs_strain: strains.iter().fold(0.0, |a, s| a.max(s.abs())),
        stability: None,
        modes: None,
    }
}

/// Writes `<name>.vtu` (if the scene asks; with `mode_1 … mode_N` when
/// modes were computed), `<name>.modes.json` (when they were) and
/// `<name>.json` into `out`, each atomically (temp file + rename).
pub fn write_outputs(outcome: &RunOutcome, out: &Path) -> Result<(), RunError> {
    write_outputs_inner(outcome, out).map_err(RunError::Output)
}

fn write_outputs_inner(outcome: &RunOutcome, out: &Path) -> Result<(), String> {
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let name = &outcome.scene.name;
    if outcome.scene.output.vtu {
        let points: Vec<[f64; 3]> = outcome.x.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
        let mut fields = fields::point_fields(&outcome.mesh.lattice, &outcome.model, &outcome.x);
        if let Some(m) = &outcome.modes {
            modes::add_mode_fields(m, &mut fields);
        }
        latcon::io::write_vtu(
            out.join(format!("{name}.vtu")),
            &points,
            outcome.mesh.lattice.mesh.faces(),
            &fields,
        )
        .map_err(|e| e.to_string())?;
    }
    if let Some(m) = &outcome.modes {
        let file = modes::ModesFile {
            scene: name.clone(),
            source: outcome.source.clone(),
            model: outcome.scene.model.kind.as_str().to_string(),
            state: "final".to_string(),
            vtu_field_normalisation: modes::FIELD_NORMALISATION.to_string(),
            vtu_fields: modes::field_names(m),
            modes: m.clone(),
        };
        latcon::io::write_json_atomic(out.join(format!("{name}.modes.json")), &file)
            .map_err(|e| e.to_string())?;
    }
    latcon::io::write_json_atomic(out.join(format!("{name}.json")), &outcome.summary())
        .map_err(|e| e.to_string())?;
    Ok(())
}

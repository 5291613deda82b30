//! Running one case (its start, the run, its record, state and `.vtu`)
//! and one work unit (a case, or a continuation chain).

use std::sync::atomic::Ordering;
use std::time::Instant;

use super::layout::{case_path, read_state, state_path, vtk_path, write_state};
use super::{interrupt_requested, Ctx, Initial, Plan};
use crate::sweep::grid::Case;
use crate::sweep::record::{self, InitialShape, Status};
use crate::StudyError;
use latcon_scene::run;
use latcon_scene::run::start::Start;
use latcon_scene::run::summary::{StartMade, StartRecord};

/// Runs one case; returns its final positions on success.
pub(super) fn run_case(
    ctx: &Ctx,
    pool: &rayon::ThreadPool,
    case: &Case,
    initial: Initial,
) -> Option<Vec<f64>> {
    let t0 = Instant::now();
    let out = &ctx.options.out;
    let source = format!("{} case {}", ctx.sweep.source, case.id);
    let (initial_shape, start) = match initial {
        Initial::Scene => (
            InitialShape::SceneStart {
                shape: case.scene.start.shape,
            },
            Ok(None),
        ),
        Initial::Continue { from, x } => (
            InitialShape::Continuation { from: from.clone() },
            Ok(Some(Start {
                x,
                info: StartRecord {
                    from: Some(from),
                    ..StartRecord::new(StartMade::Continuation)
                },
            })),
        ),
        Initial::Unavailable { from, why } => (
            InitialShape::Continuation { from: from.clone() },
            Err(format!("continuation from {from}: {why}; not run")),
        ),
    };
    let outcome = start.and_then(|start| {
        latcon_scene::panics::catch(|| {
            let control = run::RunControl {
                initial: start,
                modes: ctx.options.modes,
                modes_lenient: true,
                mutant: ctx.sweep.options.mutant,
                ..Default::default()
            };
            pool.install(|| run::run_scene_with(&case.scene, &source, &control))
                .map_err(String::from)
        })
    });
    // a run stopped by Ctrl-C is not a result: record nothing, so a rerun
    // runs the case again
    let stopped = |o: &run::RunOutcome| {
        o.minimiser
            .as_ref()
            .is_some_and(|r| r.stop == latcon::minimise::StopReason::Interrupted)
    };
    if outcome.as_ref().is_ok_and(stopped) || (outcome.is_err() && interrupt_requested()) {
        ctx.interrupted.fetch_add(1, Ordering::Relaxed);
        ctx.progress.finished(&format!(
            "{}: interrupted, not recorded (a rerun runs it)",
            case.id
        ));
        return None;
    }
    let written = match &outcome {
        Ok(o) => {
            let mut w = Ok(());
            if ctx.options.vtk {
                let fields = run::fields::point_fields(&o.mesh.lattice, &o.model, &o.x);
                let points: Vec<[f64; 3]> = o.x.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
                w = latcon::io::write_vtu(
                    vtk_path(out, &case.id),
                    &points,
                    o.mesh.lattice.mesh.faces(),
                    &fields,
                )
                .map_err(StudyError::from);
            }
            if w.is_ok() && (ctx.sweep.options.continuation || ctx.options.states) {
                w = write_state(&state_path(out, &case.id), &o.x);
            }
            w.and_then(|()| {
                let r = record::ok_record(ctx.sweep, case, o, &initial_shape);
                latcon::io::write_json_atomic(case_path(out, &case.id), &r)
                    .map_err(StudyError::from)
            })
        }
        Err(e) => {
            let r = record::error_record(
                ctx.sweep,
                case,
                &initial_shape,
                e,
                t0.elapsed().as_secs_f64(),
            );
            latcon::io::write_json_atomic(case_path(out, &case.id), &r).map_err(StudyError::from)
        }
    };
    let line = match (&outcome, &written) {
        (_, Err(w)) => {
            ctx.failures
                .lock()
                .expect("no poisoning")
                .push(format!("{}: {w}", case.id));
            format!("{}: could not write its result: {w}", case.id)
        }
        (Ok(o), Ok(())) => {
            let (stop, iterations) = o
                .minimiser
                .as_ref()
                .map_or(("none", 0), |r| (r.stop.as_str(), r.iterations));
            let crossing = match o.measurements.self_intersections {
                0 => String::new(),
                n => format!(", self-intersecting ({n} face pairs)"),
            };
            format!(
                "{}: {stop} after {iterations} iterations, Ψ = {:.6e}{crossing}, {:.2} s",
                case.id, o.final_energies.lattice.psi, o.wall_time
            )
        }
        (Err(e), Ok(())) => format!("{}: error: {e}", case.id),
    };
    if outcome.is_err() {
        ctx.errors.fetch_add(1, Ordering::Relaxed);
    }
    ctx.progress.finished(&line);
    match (outcome, written) {
        (Ok(o), Ok(())) => Some(o.x),
        _ => None,
    }
}

/// Runs the planned cases of one unit in order.
pub(super) fn run_unit(
    ctx: &Ctx,
    pool: &rayon::ThreadPool,
    worker: usize,
    unit: &[usize],
    plans: &[Plan],
) {
    let out = &ctx.options.out;
    // previous case of the chain: id, whether it has a result, its
    // positions if they are in memory
    let mut prev: Option<(String, bool, Option<Vec<f64>>)> = None;
    for (&i, plan) in unit.iter().zip(plans) {
        let case = &ctx.sweep.cases[i];
        if let Plan::Skip(status) = plan {
            prev = Some((case.id.clone(), *status == Status::Ok, None));
            continue;
        }
        if interrupt_requested() {
            ctx.interrupted.fetch_add(1, Ordering::Relaxed);
            continue;
        }
        ctx.progress.started(worker, &case.id);
        let initial = match prev.take() {
            Some((from, true, x)) if ctx.sweep.options.continuation => {
                let x = match x {
                    Some(x) => Ok(x),
                    None => read_state(&state_path(out, &from)),
                };
                match x {
                    Ok(x) => Initial::Continue { from, x },
                    Err(why) => Initial::Unavailable {
                        from,
                        why: why.to_string(),
                    },
                }
            }
            Some((from, false, _)) if ctx.sweep.options.continuation => Initial::Unavailable {
                from,
                why: "that case has no result (it failed)".into(),
            },
            _ => Initial::Scene,
        };
        let x = run_case(ctx, pool, case, initial);
        prev = Some((case.id.clone(), x.is_some(), x));
    }
}

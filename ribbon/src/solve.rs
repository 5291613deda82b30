//! Minimising a ribbon: a continuation in the penalty stiffness.
//!
//! Lives here: [`PenaltyStage`] and [`minimise_ribbon`]. The start (the
//! Sadowsky-type band sampled at the nodes) meets the constraints only to
//! `O(ℓ²)` (chords of the bend cylinders are short, the sampled director
//! leaves a small `κ_g`), which the stiff penalties turn into a start
//! energy hundreds of times the bending energy. So the ribbon is first
//! minimised with the penalties `10⁻⁴` and `10⁻²` times their final
//! stiffness (each stage to a relative gradient `10⁻³` of its start),
//! then with the final ones to the scene's tolerance, each stage warm
//! started from the last. Newton's own stiffness homotopy and corrector
//! are switched off (measured: its homotopy first drove the energy to
//! `10⁵` times the minimum, 40 wasted iterations).
//!
//! Wunderlich's energy is minimised from the corrected Sadowsky minimum
//! (the same stages with the Sadowsky energy first): on the start, `η`
//! jumps where a bend zone meets a flat piece, the width factor sits in
//! its capped branch there, and Newton from the start was measured to
//! stretch the band and fail (line search, penalty energy `10⁻¹`).

use latcon::minimise::{minimise_observed, MinimiseOptions, MinimiseResult, Observer};
use serde::{Deserialize, Serialize};

use crate::model::{RibbonModel, RibbonSpec};
use crate::RibbonEnergy;

/// One stage of the continuation.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
pub struct PenaltyStage {
    /// The energy minimised in this stage.
    pub energy: RibbonEnergy,
    /// Penalty stiffnesses relative to the final ones.
    pub scale: f64,
    pub iterations: usize,
    pub evaluations: usize,
    pub gradient_norm: f64,
}

/// Scales of the stages before the final one.
pub const STAGE_SCALES: [f64; 2] = [1e-4, 1e-2];

/// Minimises `model` from `x0` (`options` for the last stage), through
/// the penalty stages. Returns the last stage's result (its iterations,
/// evaluations and wall time summed over all stages) and the stages.
pub fn minimise_ribbon(
    model: &RibbonModel,
    x0: Vec<f64>,
    options: &MinimiseOptions,
    observer: &mut dyn Observer,
) -> (MinimiseResult, Vec<PenaltyStage>) {
    let t0 = std::time::Instant::now();
    let mut options = *options;
    options.newton.homotopy = false;
    options.newton.corrector = false;
    let mut x = x0;
    let mut stages = Vec::new();
    let (mut iterations, mut evaluations) = (0, 0);
    let mut plan: Vec<(RibbonEnergy, f64)> = Vec::new();
    if model.spec().energy == RibbonEnergy::Wunderlich {
        plan.extend(STAGE_SCALES.map(|s| (RibbonEnergy::Sadowsky, s)));
        plan.push((RibbonEnergy::Sadowsky, 1.0));
    }
    plan.extend(STAGE_SCALES.map(|s| (model.spec().energy, s)));
    for (energy, scale) in plan {
        let p = model.spec().penalties;
        let spec = RibbonSpec {
            energy,
            penalties: crate::Penalties {
                geodesic: p.geodesic * scale,
                length: p.length * scale,
                gauge: p.gauge,
            },
            ..*model.spec()
        };
        let Ok(stage_model) = RibbonModel::new(spec) else {
            break;
        };
        let mut g = vec![0.0; x.len()];
        let g0 = {
            stage_model.energy().value_gradient(&x, &mut g);
            g.iter().map(|v| v * v).sum::<f64>().sqrt()
        };
        let mut stage_options = options;
        stage_options.stop.gradient_tolerance = (1e-3 * g0).max(options.stop.gradient_tolerance);
        let r = minimise_observed(stage_model.energy(), x, &stage_options, observer);
        iterations += r.iterations;
        evaluations += r.evaluations;
        stages.push(PenaltyStage {
            energy,
            scale,
            iterations: r.iterations,
            evaluations: r.evaluations,
            gradient_norm: r.gradient_norm,
        });
        x = r.x;
        if r.stop == latcon::minimise::StopReason::Interrupted {
            break;
        }
    }
    let mut r = minimise_observed(model.energy(), x, &options, observer);
    stages.push(PenaltyStage {
        energy: model.spec().energy,
        scale: 1.0,
        iterations: r.iterations,
        evaluations: r.evaluations,
        gradient_norm: r.gradient_norm,
    });
    r.iterations += iterations;
    r.evaluations += evaluations;
    r.wall_time = t0.elapsed().as_secs_f64();
    (r, stages)
}

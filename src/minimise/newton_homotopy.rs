//! Newton with an internal stiffness homotopy: for an objective that
//! splits as `E = E_stiff + E_soft` ([`Objective::splits`]), minimise
//! `E_stiff + s E_soft` for a decreasing sequence of scales `s₀ > s₁ > … >
//! 1`, each stage warm-started from the last, and finish on `E` itself.
//!
//! Lives here: [`HomotopyParams`], [`HomotopyStage`] (what the result
//! records of each stage) and the driver. For the lattice `s` multiplies
//! the bending stiffness: the stages solve the same band at `k s`, where
//! the soft modes are `s` times stiffer and full Newton steps are taken.
//!
//! The first scale comes from the start: with `r = max_i |H_soft,ii| /
//! max_i |H_stiff,ii|` (diagonals of the two parts' Hessians at `x₀`),
//! `s₀ = start_ratio / r` if that exceeds 1 (else there is no stiffer
//! stage); each stage divides `s` by `factor` (the last is `s = 1`). A
//! stage ends once its gradient norm is at most `stage_tolerance` times
//! its norm at the stage's start (or the true tolerance), or after
//! `max_stage_iterations`.
//!
//! **This can change which minimum is reached** (a continuation follows a
//! branch of minima, which may end elsewhere than a descent from `x₀`):
//! every stage is recorded in [`MinimiseResult::homotopy`]. The history
//! records the true objective at every accepted point, so the stopping
//! tests and iteration counts are those of `E`.

use serde::{Deserialize, Serialize};

use super::newton::{assemble, NewtonParams, Stepper};
use super::objective::Objective;
use super::observer::Observer;
use super::report::{MinimiseResult, StopCriteria, StopReason};
use super::run::{all_finite, norm, Run};
use crate::energy::{HessianOptions, SymmetricCsc};

/// Parameters of the homotopy.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct HomotopyParams {
    /// Soft/stiff Hessian diagonal ratio of the first stage.
    pub start_ratio: f64,
    /// Scale reduction per stage (> 1).
    pub factor: f64,
    /// A stage ends at this fraction of its starting gradient norm.
    pub stage_tolerance: f64,
    /// Iterations per stage at most (the last stage: unlimited).
    pub max_stage_iterations: usize,
}

impl Default for HomotopyParams {
    fn default() -> Self {
        Self {
            start_ratio: 1.0,
            factor: 10.0,
            stage_tolerance: 0.1,
            max_stage_iterations: 50,
        }
    }
}

/// One stage of a homotopy run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HomotopyStage {
    /// The scale `s` of the soft part.
    pub soft_scale: f64,
    /// The last iteration of the stage.
    pub last_iteration: usize,
    /// `‖∇(E_stiff + s E_soft)‖₂` at the stage's end.
    pub gradient_norm: f64,
}

/// `E_stiff + scale · E_soft` of `inner` as an objective.
pub(super) struct SoftScaled<'a> {
    pub inner: &'a dyn Objective,
    pub scale: f64,
}

impl Objective for SoftScaled<'_> {
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    fn value(&self, x: &[f64]) -> f64 {
        self.inner.value_scaled(x, self.scale).unwrap_or(f64::NAN)
    }
    fn value_gradient(&self, x: &[f64], g: &mut [f64]) -> f64 {
        self.inner
            .value_gradient_scaled(x, g, self.scale)
            .unwrap_or(f64::NAN)
    }
    fn value_gradient_hessian(
        &self,
        x: &[f64],
        g: &mut [f64],
        options: HessianOptions,
    ) -> Option<(f64, SymmetricCsc)> {
        self.inner
            .value_gradient_hessian_scaled(x, g, options, self.scale)
    }
    fn zero_modes(&self, x: &[f64]) -> Vec<Vec<f64>> {
        self.inner.zero_modes(x)
    }
    fn splits(&self) -> bool {
        self.inner.splits()
    }
    fn value_scaled(&self, x: &[f64], s: f64) -> Option<f64> {
        self.inner.value_scaled(x, s * self.scale)
    }
    fn value_gradient_scaled(&self, x: &[f64], g: &mut [f64], s: f64) -> Option<f64> {
        self.inner.value_gradient_scaled(x, g, s * self.scale)
    }
    fn value_gradient_hessian_scaled(
        &self,
        x: &[f64],
        g: &mut [f64],
        options: HessianOptions,
        s: f64,
    ) -> Option<(f64, SymmetricCsc)> {
        self.inner
            .value_gradient_hessian_scaled(x, g, options, s * self.scale)
    }
}

/// The first scale `s₀` (module doc), `1` if the start is stiff enough.
fn first_scale(obj: &dyn Objective, x: &[f64], params: &HomotopyParams) -> Option<f64> {
    let mut g = vec![0.0; x.len()];
    let (_, full) = obj.value_gradient_hessian(x, &mut g, HessianOptions::default())?;
    let (_, stiff) =
        obj.value_gradient_hessian_scaled(x, &mut g, HessianOptions::default(), 0.0)?;
    let (mut soft, mut hard) = (0.0f64, 0.0f64);
    for (&df, &ds) in full.diag.iter().zip(stiff.diag.iter()) {
        soft = soft.max((full.values[df] - stiff.values[ds]).abs());
        hard = hard.max(stiff.values[ds].abs());
    }
    let ratio = soft / hard;
    Some(if ratio > 0.0 && ratio.is_finite() {
        (params.start_ratio / ratio).max(1.0)
    } else {
        1.0
    })
}

/// Homotopy Newton (module doc); the inner steps are `params`' with the
/// homotopy off.
pub(super) fn newton_homotopy(
    obj: &dyn Objective,
    x0: Vec<f64>,
    stop: &StopCriteria,
    params: &NewtonParams,
    observer: &mut dyn Observer,
) -> MinimiseResult {
    let hp = params.homotopy_params;
    let inner = NewtonParams {
        homotopy: false,
        ..*params
    };
    let mut run = Run::new(super::Method::Newton, stop, observer).stall_without_progress();
    let mut x = x0;
    let n = x.len();
    let mut g = vec![0.0; n];
    let energy = obj.value_gradient(&x, &mut g);
    run.evaluations += 1;
    if let Some(reason) = run.record(0, energy, &g, &x) {
        return run.finish(x, reason);
    }
    let Some(mut scale) = first_scale(obj, &x, &hp) else {
        return run.finish(x, StopReason::NoHessian);
    };
    run.evaluations += 2;
    run.hessian_evaluations += 2;
    let mut stages = Vec::new();
    let mut stepper: Option<Stepper<'_>> = None;
    let mut iteration = 0;
    let mut gs = vec![0.0; n];
    let finish = |run: Run<'_>, x: Vec<f64>, reason, stages: Vec<HomotopyStage>| {
        let mut r = run.finish(x, reason);
        r.homotopy = stages;
        r
    };
    loop {
        let last = scale <= 1.0;
        let sobj = SoftScaled {
            inner: obj,
            scale: scale.max(1.0),
        };
        let Some((mut es, mut h)) = assemble(
            &sobj,
            &x,
            &mut gs,
            params.psd_projection,
            norm(&g),
            &mut run,
        ) else {
            return finish(run, x, StopReason::NoHessian, stages);
        };
        let stage_start = norm(&gs);
        run.restart_progress();
        let target = (hp.stage_tolerance * stage_start).max(stop.gradient_tolerance);
        let st = stepper.get_or_insert_with(|| Stepper::new(&h, &inner));
        st.radius = f64::INFINITY;
        let mut stage_iterations = 0;
        loop {
            if !all_finite(&h.values) {
                return finish(run, x, StopReason::NonFinite, stages);
            }
            if !last && (norm(&gs) <= target || stage_iterations >= hp.max_stage_iterations) {
                break;
            }
            let accepted = match st.step(&sobj, &x, es, &gs, h, &mut run) {
                Ok(step) => step,
                Err(reason) => {
                    stages.push(HomotopyStage {
                        soft_scale: sobj.scale,
                        last_iteration: iteration,
                        gradient_norm: norm(&gs),
                    });
                    return finish(run, x, reason, stages);
                }
            };
            iteration += 1;
            stage_iterations += 1;
            x = accepted.x;
            let hint = norm(&gs);
            match assemble(&sobj, &x, &mut gs, params.psd_projection, hint, &mut run) {
                Some((e, hess)) => (es, h) = (e, hess),
                None => return finish(run, x, StopReason::NoHessian, stages),
            }
            let reason = if last {
                run.record(iteration, es, &gs, &x)
            } else {
                let e = obj.value_gradient(&x, &mut g);
                run.evaluations += 1;
                run.record(iteration, e, &g, &x)
            };
            if let Some(reason) = reason {
                stages.push(HomotopyStage {
                    soft_scale: sobj.scale,
                    last_iteration: iteration,
                    gradient_norm: norm(&gs),
                });
                return finish(run, x, reason, stages);
            }
        }
        stages.push(HomotopyStage {
            soft_scale: sobj.scale,
            last_iteration: iteration,
            gradient_norm: norm(&gs),
        });
        scale = if scale / hp.factor < 1.0 + 1e-12 {
            1.0
        } else {
            scale / hp.factor
        };
        if last {
            unreachable!("the last stage returns");
        }
    }
}

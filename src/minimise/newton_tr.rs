//! Newton's trust-region globalisation ([`Globalisation::TrustRegion`]).
//!
//! Lives here: [`TrustRegionParams`] and the trust-region step of the
//! Newton stepper. The step is `d(λ) = −P (H + λI)⁻¹ P g` on the exact
//! Hessian, as for the line search, but `λ` is fitted so that `d` lies in
//! the trust region `‖d‖_V ≤ Δ`, where `‖d‖_V = max_v |d_v|` is the largest
//! displacement of one vertex (3 coordinates; per coordinate if the
//! dimension is not a multiple of 3). In that norm a step along a soft,
//! near-isometric mode is limited in length however small its eigenvalue.
//!
//! The fit is Moré–Sorensen's Newton iteration on `1/‖d(λ)‖ − 1/Δ`,
//! `λ ← λ + (‖d‖₂² / dᵀ(H+λI)⁻¹d) (‖d‖_V/Δ − 1)` (one extra triangular
//! solve, one factorisation per update), stopped once `‖d‖_V ≤ fit_high·Δ`;
//! a step still too long after `max_fits` updates is scaled back to `Δ`.
//! The radius follows Nocedal & Wright Alg. 4.1 on `ρ = (E(x) − E(x+d)) /
//! (−gᵀd − ½dᵀHd)`: `Δ ← shrink·‖d‖_V` if `ρ < 1/4`, `Δ ← expand·Δ` if
//! `ρ > 3/4` on the boundary; the step is taken if `ρ > eta`. Δ starts at
//! `∞` (the first step is a full Newton step), so nothing needs the
//! problem's length scale. With the corrector on, a step with `ρ < 1/4` is
//! first retried with the stretching correction added (`newton_corrector.rs`).
//!
//! [`Globalisation::TrustRegion`]: super::Globalisation::TrustRegion

use serde::{Deserialize, Serialize};

use super::line_search::ArmijoStep;
use super::newton::Stepper;
use super::objective::Objective;
use super::report::StopReason;
use super::run::{all_finite, dot, offset, project_out, Run};
use crate::energy::SymmetricCsc;

/// Parameters of the trust region.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct TrustRegionParams {
    /// Accept a step when `ρ > eta`.
    pub eta: f64,
    /// `Δ ← shrink · ‖d‖_V` after a poor step (`ρ < 1/4`).
    pub shrink: f64,
    /// `Δ ← expand · Δ` after a good step on the boundary.
    pub expand: f64,
    /// Moré–Sorensen shift updates per trial.
    pub max_fits: usize,
    /// A step is inside the region if `‖d‖_V ≤ fit_high · Δ`.
    pub fit_high: f64,
    /// Trials (rejected steps) per iteration before giving up.
    pub max_trials: usize,
}

impl Default for TrustRegionParams {
    fn default() -> Self {
        Self {
            eta: 1e-4,
            shrink: 0.25,
            expand: 2.0,
            max_fits: 3,
            fit_high: 1.25,
            max_trials: 40,
        }
    }
}

/// `max_v |d_v|` over 3-vectors (or `max_i |d_i|` if `d.len()` is not a
/// multiple of 3).
pub(crate) fn vertex_max_norm(d: &[f64]) -> f64 {
    if d.len() % 3 == 0 {
        d.chunks_exact(3)
            .map(|c| (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt())
            .fold(0.0, f64::max)
    } else {
        d.iter().fold(0.0, |a, v| a.max(v.abs()))
    }
}

impl Stepper<'_> {
    /// One trust-region step (module doc). Fails with
    /// [`StopReason::LineSearchFailed`] after `max_trials` rejected steps
    /// or if no descent direction exists.
    pub(super) fn step_trust_region(
        &mut self,
        obj: &dyn Objective,
        x: &[f64],
        energy: f64,
        g: &[f64],
        h: &SymmetricCsc,
        run: &mut Run<'_>,
    ) -> Result<ArmijoStep, StopReason> {
        let params = self.params;
        let tr = params.trust_region;
        let corrector = params.corrector && obj.splits();
        let modes = obj.zero_modes(x);
        let max_diag = h.max_abs_diagonal();
        let floor = params.shift_floor * if max_diag > 0.0 { max_diag } else { 1.0 };
        self.shift = self.shift.max(floor);
        self.solver.load(h);
        let mut pg = g.to_vec();
        project_out(&modes, &mut pg);
        let noise = params.line_search.roundoff * energy.abs();
        let mut hd = vec![0.0; x.len()];
        for _ in 0..tr.max_trials {
            let (mut d, mut slope) = self
                .direction(&pg, &modes, run)
                .ok_or(StopReason::LineSearchFailed)?;
            let mut nd = vertex_max_norm(&d);
            let mut fits = 0;
            while nd > tr.fit_high * self.radius && fits < tr.max_fits {
                let mut w = d.clone();
                if !self.solver.solve(&mut w, &modes, run) {
                    break;
                }
                project_out(&modes, &mut w);
                let (dd, dw) = (dot(&d, &d), dot(&d, &w));
                let raise = dd / dw * (nd / self.radius - 1.0);
                if !(raise.is_finite() && raise > 0.0) {
                    break;
                }
                self.shift += raise;
                fits += 1;
                (d, slope) = self
                    .direction(&pg, &modes, run)
                    .ok_or(StopReason::LineSearchFailed)?;
                nd = vertex_max_norm(&d);
            }
            if nd > self.radius {
                let s = self.radius / nd;
                d.iter_mut().for_each(|v| *v *= s);
                slope *= s;
                nd = self.radius;
            }
            h.mul_vec(&d, &mut hd);
            let pred = -(slope + 0.5 * dot(&d, &hd));
            let xt = offset(x, 1.0, &d);
            let et = obj.value(&xt);
            run.evaluations += 1;
            let mut rho = ratio(energy, et, pred, noise);
            let mut accepted = (xt, et);
            if corrector && rho < 0.25 && all_finite(&d) {
                if let Some(c) = self.correction(obj, x, &d, &modes, run) {
                    let xc: Vec<f64> = accepted.0.iter().zip(&c).map(|(a, b)| a + b).collect();
                    let ec = obj.value(&xc);
                    run.evaluations += 1;
                    let rc = ratio(energy, ec, pred, noise);
                    if rc > rho {
                        rho = rc;
                        accepted = (xc, ec);
                        self.corrections_accepted += 1;
                    }
                }
            }
            if rho < 0.25 {
                self.radius = tr.shrink * nd;
            } else if rho > 0.75 && nd >= 0.8 * self.radius {
                self.radius *= tr.expand;
            }
            if rho > tr.eta {
                if rho > 0.75 {
                    self.shift = (self.shift / params.shift_decrease).max(floor);
                }
                return Ok(ArmijoStep {
                    step: 1.0,
                    x: accepted.0,
                    value: accepted.1,
                });
            }
        }
        Err(StopReason::LineSearchFailed)
    }
}

/// Actual over predicted reduction, `−∞` for a non-finite trial; a trial
/// within round-off of `E` whose prediction is also below round-off counts
/// as exact (`1`).
fn ratio(energy: f64, trial: f64, predicted: f64, noise: f64) -> f64 {
    if !trial.is_finite() {
        return f64::NEG_INFINITY;
    }
    if predicted <= noise && trial <= energy + noise {
        return 1.0;
    }
    if predicted <= 0.0 {
        return f64::NEG_INFINITY;
    }
    (energy - trial) / predicted
}

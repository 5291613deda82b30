//! Newton's stretching corrector: a second-order correction that removes
//! the stretching a Newton step makes at second order, and the arc search
//! (with extrapolation) that uses it.
//!
//! Lives here: [`CorrectorParams`], the correction of the Newton stepper
//! and its arc search (the line-search globalisation with
//! [`NewtonParams::corrector`](super::NewtonParams::corrector) on).
//!
//! Why: at small bending stiffness the smallest Hessian eigenvalues are
//! `~k` and belong to near-isometric modes. A Newton step `d` moves far
//! along them; infinitesimal isometries stretch at second order, so
//! `E(x + d)` exceeds the quadratic model and the step is rejected (the
//! Maratos effect of constrained optimisation, with stretching as the
//! constraint). Measured on the a = 4π, m = 16 band at k = 1e-6: of a
//! rejected full step's energy rise of 2.1e-6, 2.9e-6 is stretching.
//!
//! For an objective that splits as `E = E_stiff + E_soft`
//! ([`Objective::splits`]), the correction at the trial point `y = x + d`
//! is
//!
//! `c = −P (H_stiff(y) + σI)⁻¹ P [g_stiff(y) − g_stiff(x) − H_stiff(x) d]`:
//!
//! one Gauss–Newton step that brings the stiff gradient at `y + c` back
//! to its linear prediction, with the stretching Hessian **at `y`** (whose
//! range holds the residual: the stretching gradient at `y` is orthogonal
//! to `y`'s own isometries; the Hessian at `x` amplified the part along
//! `x`'s isometries by `1/σ` and made the step worse, measured) and the
//! shift `σ = shift · max_i |H_stiff,ii|` for the near-isometric null
//! space. `H_stiff` is assembled on the full Hessian's pattern, so its
//! factorisation reuses the symbolic analysis. Near the minimum `c =
//! O(|d|²)` and steps are Newton steps: quadratic convergence is kept.
//! (Iterating the correction to convergence diverged: the residual has a
//! part along near-self-stresses that no stiff motion removes.)
//!
//! **Arc search.** The plain step `x + d` is tried first (Armijo); if it
//! fails, `c` is computed and the points `x + α d + α² c` are searched
//! (Armijo on the arc, whose slope at 0 is that of `d`), the corrected
//! full step first. After an accepted full step the search extrapolates
//! while the arc still descends there: the secant minimiser of the slopes,
//! clamped to `[1.5α, 4α]`, up to `extrapolations` times, each kept only
//! if it lowers `E`. Along a soft mode whose energy is dominated by the
//! quartic stretching term the Newton step is about a third of the way to
//! the minimum, which extrapolation recovers.

use serde::{Deserialize, Serialize};

use super::line_search::{ArmijoStep, LineSearchFailure, LineSearchResult, NON_FINITE_SHRINK};
use super::linear_solve::StepSolver;
use super::newton::Stepper;
use super::objective::Objective;
use super::run::{all_finite, dot, offset, project_out, Run};
use crate::energy::HessianOptions;

/// Parameters of the stretching corrector and its arc search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct CorrectorParams {
    /// `σ / max_i |H_stiff,ii|` (raised ×10 while the factorisation fails).
    pub shift: f64,
    /// Extrapolations after an accepted full step (0: none).
    pub extrapolations: usize,
}

impl Default for CorrectorParams {
    fn default() -> Self {
        Self {
            shift: 1e-3,
            extrapolations: 3,
        }
    }
}

impl Stepper<'_> {
    /// The correction `c` of the module doc for the step `d` from `x`;
    /// `None` if the objective has no split, a value is not finite or no
    /// shift makes `H_stiff(y) + σI` factorisable.
    pub(super) fn correction(
        &mut self,
        obj: &dyn Objective,
        x: &[f64],
        d: &[f64],
        modes: &[Vec<f64>],
        run: &mut Run<'_>,
    ) -> Option<Vec<f64>> {
        let n = x.len();
        let options = HessianOptions::default();
        let mut gx = vec![0.0; n];
        // H_stiff(x) d, its matrix freed before H_stiff(y) is assembled
        // (one stiff Hessian alive at a time: the corrector is the run's
        // memory peak). A matrix-free product was measured to change the
        // round-off enough to stop the continuation test of
        // lattice/tests/branches.rs short of its end; the assembled one stays.
        let mut hd = vec![0.0; n];
        let (_, hx) = obj.value_gradient_hessian_scaled(x, &mut gx, options, 0.0)?;
        hx.mul_vec(d, &mut hd);
        drop(hx);
        let y = offset(x, 1.0, d);
        let mut gy = vec![0.0; n];
        let (_, hy) = obj.value_gradient_hessian_scaled(&y, &mut gy, options, 0.0)?;
        run.evaluations += 2;
        run.hessian_evaluations += 2;
        let mut r: Vec<f64> = (0..n).map(|i| gy[i] - gx[i] - hd[i]).collect();
        project_out(modes, &mut r);
        if !all_finite(&r) || !all_finite(&hy.values) {
            return None;
        }
        let max_diag = hy.max_abs_diagonal();
        let floor =
            self.params.corrector_params.shift * if max_diag > 0.0 { max_diag } else { 1.0 };
        self.stiff_shift = self.stiff_shift.max(floor);
        match &mut self.stiff {
            Some(s) => s.load(&hy),
            None => self.stiff = Some(self.solver.sibling(&hy)),
        }
        // the solver holds its own copy
        drop(hy);
        let stiff: &mut StepSolver = self.stiff.as_mut()?;
        let mut correction = None;
        for _ in 0..=self.params.max_shift_increases {
            run.factorisations += 1;
            if stiff.factor(self.stiff_shift) {
                let mut c: Vec<f64> = r.iter().map(|v| -v).collect();
                if !stiff.solve(&mut c, modes, run) {
                    self.stiff_shift *= self.params.shift_increase;
                    continue;
                }
                project_out(modes, &mut c);
                self.corrections += 1;
                // a raised shift is relaxed (halved) on later corrections
                self.stiff_shift = (self.stiff_shift / 2.0).max(floor);
                correction = all_finite(&c).then_some(c);
                break;
            }
            self.stiff_shift *= self.params.shift_increase;
        }
        // dead until the next correction loads H_stiff again
        stiff.release();
        correction
    }

    /// The arc search of the module doc from `x` (energy `value`, slope
    /// `slope < 0` of `d`). Trials backtrack by quadratic interpolation,
    /// clamped as in [`super::armijo_backtracking`]; a non-finite trial
    /// shrinks by [`NON_FINITE_SHRINK`].
    #[allow(clippy::too_many_arguments)]
    pub(super) fn arc_search(
        &mut self,
        obj: &dyn Objective,
        x: &[f64],
        value: f64,
        slope: f64,
        d: &[f64],
        modes: &[Vec<f64>],
        run: &mut Run<'_>,
    ) -> LineSearchResult<ArmijoStep> {
        let params = self.params.line_search;
        let noise = params.roundoff * value.abs();
        let y = offset(x, 1.0, d);
        let vy = obj.value(&y);
        let mut evaluations = 1;
        if vy.is_finite() && (vy <= value + params.c1 * slope || vy <= value + noise) {
            let step = ArmijoStep {
                step: 1.0,
                x: y,
                value: vy,
            };
            let step = self.extrapolate(obj, x, slope, d, None, step, &mut evaluations);
            return LineSearchResult {
                outcome: Ok(step),
                evaluations,
            };
        }
        let c = self.correction(obj, x, d, modes, run);
        let mut step = 1.0;
        let mut any_finite = vy.is_finite();
        let mut last = vy;
        // with a correction, the corrected full step comes before any shrink
        let mut full = c.is_some();
        while evaluations < params.max_evaluations {
            if !std::mem::take(&mut full) {
                step *= if last.is_finite() {
                    let curv = last - value - slope * step;
                    (-slope * step / (2.0 * curv)).clamp(params.shrink_min, params.shrink_max)
                } else {
                    NON_FINITE_SHRINK
                };
            }
            let xt = arc_point(x, d, c.as_deref(), step);
            let vt = obj.value(&xt);
            evaluations += 1;
            any_finite |= vt.is_finite();
            if vt.is_finite() && vt <= value + params.c1 * step * slope && vt < value {
                if c.is_some() {
                    self.corrections_accepted += 1;
                }
                let mut accepted = ArmijoStep {
                    step,
                    x: xt,
                    value: vt,
                };
                if step == 1.0 {
                    accepted = self.extrapolate(
                        obj,
                        x,
                        slope,
                        d,
                        c.as_deref(),
                        accepted,
                        &mut evaluations,
                    );
                }
                return LineSearchResult {
                    outcome: Ok(accepted),
                    evaluations,
                };
            }
            last = vt;
        }
        LineSearchResult {
            outcome: Err(if any_finite {
                LineSearchFailure::MaxEvaluations
            } else {
                LineSearchFailure::NonFinite
            }),
            evaluations,
        }
    }

    /// Extrapolation past the accepted step `best` along the arc (module
    /// doc); returns the lowest point found.
    #[allow(clippy::too_many_arguments)]
    fn extrapolate(
        &self,
        obj: &dyn Objective,
        x: &[f64],
        slope0: f64,
        d: &[f64],
        c: Option<&[f64]>,
        mut best: ArmijoStep,
        evaluations: &mut usize,
    ) -> ArmijoStep {
        let max = self.params.corrector_params.extrapolations;
        if max == 0 {
            return best;
        }
        let n = x.len();
        // slope of α ↦ E(x + α d + α² c) from the gradient at α
        let arc_slope = |g: &[f64], a: f64| -> f64 {
            match c {
                Some(c) => (0..n).map(|i| g[i] * (d[i] + 2.0 * a * c[i])).sum(),
                None => dot(g, d),
            }
        };
        let mut g = vec![0.0; n];
        obj.value_gradient(&best.x, &mut g);
        *evaluations += 1;
        let (mut a_prev, mut s_prev) = (0.0, slope0);
        let mut s_best = arc_slope(&g, best.step);
        for _ in 0..max {
            if s_best >= 0.0 || !s_best.is_finite() {
                break;
            }
            let a = best.step;
            let secant = a - s_best * (a - a_prev) / (s_best - s_prev);
            let trial = if secant.is_finite() {
                secant.clamp(1.5 * a, 4.0 * a)
            } else {
                2.0 * a
            };
            let xt = arc_point(x, d, c, trial);
            let vt = obj.value_gradient(&xt, &mut g);
            *evaluations += 1;
            if !(vt.is_finite() && vt < best.value) {
                break;
            }
            (a_prev, s_prev) = (a, s_best);
            s_best = arc_slope(&g, trial);
            best = ArmijoStep {
                step: trial,
                x: xt,
                value: vt,
            };
        }
        best
    }
}

/// `x + α d + α² c` (`x + α d` without a correction).
fn arc_point(x: &[f64], d: &[f64], c: Option<&[f64]>, a: f64) -> Vec<f64> {
    match c {
        Some(c) => (0..x.len())
            .map(|i| x[i] + a * d[i] + a * a * c[i])
            .collect(),
        None => offset(x, a, d),
    }
}

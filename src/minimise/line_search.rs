//! Line searches along a descent direction.
//!
//! Lives here: [`strong_wolfe`], the search CG and L-BFGS share (Nocedal &
//! Wright, *Numerical Optimization*, 2nd ed. 2006, Alg. 3.5 bracketing and
//! Alg. 3.6 zoom, with the safeguarded cubic/quadratic interpolation of
//! §3.5), and [`armijo_backtracking`] for Newton (N&W Alg. 3.1 with
//! quadratic interpolation); their parameter structs and typed results.
//!
//! Notation: `φ(α) = E(x + α d)` and `φ'(α) = ∇E(x + α d)·d`; `d` must be
//! a descent direction, `φ'(0) < 0`.
//!
//! Non-finite trials (NaN or infinite value or gradient, e.g. an inverted
//! element) are treated as "step too long": the step shrinks by
//! [`NON_FINITE_SHRINK`] towards the last good point. No non-finite point is
//! ever accepted.
//!
//! Round-off: near a minimum the predicted decrease `c₁ α φ'(0)` falls below
//! the rounding noise of `E` (about `ε |E|` times a small factor), and a
//! strict Armijo test then rejects good steps at random. Both searches
//! therefore tolerate a value up to `roundoff · |φ(0)|` above `φ(0)`, but
//! only where the step is otherwise certified: the Wolfe search accepts
//! such a point only if it meets the curvature condition
//! `|φ'(α)| ≤ c₂ |φ'(0)|` (the slope, unlike the value, is still accurate;
//! cf. the approximate Wolfe conditions of Hager & Zhang, SIAM J. Optim. 16
//! (2005) 170), and Armijo only for the first trial (the full Newton step
//! near the minimum); backtracked steps must pass the strict test. An
//! inconsistent gradient therefore still fails instead of creeping uphill.
//! Set `roundoff = 0` for the textbook tests.

use serde::{Deserialize, Serialize};

use super::objective::Objective;
use super::report::StopReason;
use super::run::{all_finite, dot, offset};

/// Factor by which a step is shrunk after a non-finite trial.
pub const NON_FINITE_SHRINK: f64 = 0.25;

/// Parameters of [`strong_wolfe`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct WolfeParams {
    /// Sufficient-decrease constant `c₁` (`0 < c₁ < c₂ < 1`).
    pub c1: f64,
    /// Curvature constant `c₂`: accept when `|φ'(α)| ≤ c₂ |φ'(0)|`. N&W
    /// recommend 0.9 for quasi-Newton and 0.1 for CG.
    pub c2: f64,
    /// Growth factor of the trial step while bracketing (> 1).
    pub expansion: f64,
    /// Largest step `α` tried.
    pub max_step: f64,
    /// Evaluation budget per search.
    pub max_evaluations: usize,
    /// Relative round-off allowance on the value (see the module doc).
    pub roundoff: f64,
}

impl Default for WolfeParams {
    fn default() -> Self {
        Self {
            c1: 1e-4,
            c2: 0.9,
            expansion: 4.0,
            max_step: 1e20,
            max_evaluations: 40,
            roundoff: 1e-12,
        }
    }
}

/// Parameters of [`armijo_backtracking`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ArmijoParams {
    /// Sufficient-decrease constant `c₁`.
    pub c1: f64,
    /// Each backtrack shrinks the step by a factor in `[shrink_min,
    /// shrink_max]`, chosen by quadratic interpolation.
    pub shrink_min: f64,
    pub shrink_max: f64,
    /// Evaluation budget per search.
    pub max_evaluations: usize,
    /// Relative round-off allowance on the value (see the module doc).
    pub roundoff: f64,
}

impl Default for ArmijoParams {
    fn default() -> Self {
        Self {
            c1: 1e-4,
            shrink_min: 0.1,
            shrink_max: 0.5,
            max_evaluations: 50,
            roundoff: 1e-12,
        }
    }
}

/// Why a line search found no acceptable step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LineSearchFailure {
    /// `φ'(0) ≥ 0` (or not finite): `d` is not a descent direction.
    NotDescent,
    /// The evaluation budget ran out before any step decreased `E`
    /// sufficiently.
    MaxEvaluations,
    /// The bracket shrank to round-off without a sufficient decrease.
    IntervalCollapsed,
    /// Every trial point was non-finite (value or gradient NaN/infinite).
    NonFinite,
}

impl std::fmt::Display for LineSearchFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            LineSearchFailure::NotDescent => "not a descent direction",
            LineSearchFailure::MaxEvaluations => "evaluation budget exhausted",
            LineSearchFailure::IntervalCollapsed => "bracket collapsed",
            LineSearchFailure::NonFinite => "every trial was non-finite",
        })
    }
}

impl std::error::Error for LineSearchFailure {}

impl From<LineSearchFailure> for StopReason {
    /// [`StopReason::NonFinite`] if every trial was non-finite, else
    /// [`StopReason::LineSearchFailed`].
    fn from(why: LineSearchFailure) -> Self {
        match why {
            LineSearchFailure::NonFinite => StopReason::NonFinite,
            _ => StopReason::LineSearchFailed,
        }
    }
}

/// A step accepted by [`strong_wolfe`].
#[derive(Debug, Clone)]
pub struct WolfeStep {
    /// `α`.
    pub step: f64,
    /// `x + α d`.
    pub x: Vec<f64>,
    /// `E(x + α d)`.
    pub value: f64,
    /// `∇E(x + α d)`.
    pub gradient: Vec<f64>,
    /// True if the strong Wolfe conditions hold (or their round-off form,
    /// module doc); false if the budget or the bracket ran out and the best
    /// point with sufficient decrease was returned instead (curvature
    /// condition not guaranteed).
    pub strong_wolfe: bool,
}

/// A step accepted by [`armijo_backtracking`].
#[derive(Debug, Clone)]
pub struct ArmijoStep {
    /// `α`.
    pub step: f64,
    /// `x + α d`.
    pub x: Vec<f64>,
    /// `E(x + α d)`.
    pub value: f64,
}

/// Outcome of a line search and its cost.
#[derive(Debug, Clone)]
pub struct LineSearchResult<T> {
    pub outcome: Result<T, LineSearchFailure>,
    /// Objective evaluations spent.
    pub evaluations: usize,
}

/// One evaluated point on the line.
#[derive(Debug, Clone)]
struct Trial {
    step: f64,
    value: f64,
    /// `φ'(α)`; NaN if the gradient is not finite.
    slope: f64,
    x: Vec<f64>,
    gradient: Vec<f64>,
}

impl Trial {
    fn finite(&self) -> bool {
        self.value.is_finite() && self.slope.is_finite()
    }
    fn accept(self, strong_wolfe: bool) -> WolfeStep {
        WolfeStep {
            step: self.step,
            x: self.x,
            value: self.value,
            gradient: self.gradient,
            strong_wolfe,
        }
    }
}

/// The line `α ↦ x + α d` with an evaluation counter.
struct Line<'a> {
    obj: &'a dyn Objective,
    x: &'a [f64],
    d: &'a [f64],
    evaluations: usize,
    /// Trials with finite value and slope.
    finite_trials: usize,
}

impl Line<'_> {
    fn eval(&mut self, step: f64) -> Trial {
        let x = offset(self.x, step, self.d);
        let mut gradient = vec![0.0; x.len()];
        let value = self.obj.value_gradient(&x, &mut gradient);
        self.evaluations += 1;
        let slope = if all_finite(&gradient) {
            dot(&gradient, self.d)
        } else {
            f64::NAN
        };
        let t = Trial {
            step,
            value,
            slope,
            x,
            gradient,
        };
        if t.finite() {
            self.finite_trials += 1;
        }
        t
    }
}

/// The acceptance tests of one Wolfe search.
struct Conditions {
    value0: f64,
    slope0: f64,
    c1: f64,
    c2: f64,
    /// Absolute value noise, `roundoff · |φ(0)|`.
    noise: f64,
}

impl Conditions {
    /// Armijo: `φ(α) ≤ φ(0) + c₁ α φ'(0)` (finite).
    fn sufficient_decrease(&self, t: &Trial) -> bool {
        t.finite() && t.value <= self.value0 + self.c1 * t.step * self.slope0
    }
    /// `|φ'(α)| ≤ c₂ |φ'(0)|`.
    fn curvature(&self, t: &Trial) -> bool {
        t.slope.abs() <= self.c2 * self.slope0.abs()
    }
    /// Strong Wolfe, or curvature with the value within the noise of
    /// `φ(0)` (module doc).
    fn acceptable(&self, t: &Trial) -> bool {
        t.finite()
            && self.curvature(t)
            && (self.sufficient_decrease(t) || t.value <= self.value0 + self.noise)
    }
    /// `φ(a) > φ(b)` beyond the noise.
    fn higher(&self, a: &Trial, b: &Trial) -> bool {
        a.value > b.value + self.noise
    }
    /// `|φ(α) − φ(0)| ≤ noise`: the value carries no information, only the
    /// slope does.
    fn within_noise(&self, t: &Trial) -> bool {
        self.noise > 0.0 && t.finite() && (t.value - self.value0).abs() <= self.noise
    }
    /// The point to return when the budget or the bracket runs out: `t` if
    /// it is past the origin with a strict, sufficient decrease.
    fn fallback(&self, t: Trial, why: LineSearchFailure) -> Result<WolfeStep, LineSearchFailure> {
        if t.step > 0.0 && t.value < self.value0 && self.sufficient_decrease(&t) {
            Ok(t.accept(false))
        } else {
            Err(why)
        }
    }
}

/// True for a finite negative slope `φ'(0)`.
fn is_descent(slope: f64) -> bool {
    slope.is_finite() && slope < 0.0
}

/// Finds a step satisfying the strong Wolfe conditions along `direction`.
///
/// * `obj` — the objective; `x`, `value`, `gradient` — the current point,
///   `E(x)` and `∇E(x)` (finite).
/// * `direction` — `d`, a descent direction (`∇E·d < 0`).
/// * `initial_step` — first trial `α` (non-positive or non-finite means 1).
///
/// Returns the accepted point, which satisfies
/// `|φ'(α)| ≤ c₂ |φ'(0)|` and `φ(α) ≤ φ(0) + c₁ α φ'(0)` (or, in the
/// round-off form, `φ(α) ≤ φ(0) + roundoff·|φ(0)|`), or, when the budget or bracket runs out, the
/// best sufficient-decrease point found (flagged `strong_wolfe: false`).
/// Fails only if no trial decreased `E` sufficiently
/// ([`LineSearchFailure::NonFinite`] if no trial was even finite).
///
/// Nocedal & Wright (2006), Alg. 3.5 and 3.6.
pub fn strong_wolfe(
    obj: &dyn Objective,
    x: &[f64],
    value: f64,
    gradient: &[f64],
    direction: &[f64],
    initial_step: f64,
    params: &WolfeParams,
) -> LineSearchResult<WolfeStep> {
    let slope0 = dot(gradient, direction);
    if !is_descent(slope0) {
        return LineSearchResult {
            outcome: Err(LineSearchFailure::NotDescent),
            evaluations: 0,
        };
    }
    let cond = Conditions {
        value0: value,
        slope0,
        c1: params.c1,
        c2: params.c2,
        noise: params.roundoff * value.abs(),
    };
    let mut line = Line {
        obj,
        x,
        d: direction,
        evaluations: 0,
        finite_trials: 0,
    };
    let mut prev = Trial {
        step: 0.0,
        value,
        slope: slope0,
        x: Vec::new(),
        gradient: Vec::new(),
    };
    let mut step = if initial_step.is_finite() && initial_step > 0.0 {
        initial_step.min(params.max_step)
    } else {
        1.0
    };
    let outcome = loop {
        let cur = line.eval(step);
        if cond.acceptable(&cur) {
            break Ok(cur.accept(true));
        }
        if cond.within_noise(&cur) {
            // bracket by the slope alone
            if cur.slope >= 0.0 {
                break zoom(&mut line, &cond, prev, cur, params);
            }
        } else if !cond.sufficient_decrease(&cur) || (prev.step > 0.0 && cond.higher(&cur, &prev)) {
            break zoom(&mut line, &cond, prev, cur, params);
        } else if cur.slope >= 0.0 {
            break zoom(&mut line, &cond, cur, prev, params);
        }
        if step >= params.max_step || line.evaluations >= params.max_evaluations {
            break cond.fallback(cur, LineSearchFailure::MaxEvaluations);
        }
        step = (step * params.expansion).min(params.max_step);
        prev = cur;
    };
    let outcome = match outcome {
        Err(_) if line.finite_trials == 0 => Err(LineSearchFailure::NonFinite),
        other => other,
    };
    LineSearchResult {
        outcome,
        evaluations: line.evaluations,
    }
}

/// N&W Alg. 3.6: shrinks the bracket `[lo, hi]` (either order; `lo` has
/// sufficient decrease and the lowest value so far, `φ'(lo)` points
/// towards `hi`) until a trial satisfies the strong Wolfe conditions.
/// Trials whose value is within the noise of `φ(0)` update the bracket by
/// the sign of their slope alone.
fn zoom(
    line: &mut Line<'_>,
    cond: &Conditions,
    mut lo: Trial,
    mut hi: Trial,
    params: &WolfeParams,
) -> Result<WolfeStep, LineSearchFailure> {
    loop {
        if line.evaluations >= params.max_evaluations {
            return cond.fallback(lo, LineSearchFailure::MaxEvaluations);
        }
        let width = (hi.step - lo.step).abs();
        if width <= 4.0 * f64::EPSILON * lo.step.abs().max(hi.step.abs()) {
            return cond.fallback(lo, LineSearchFailure::IntervalCollapsed);
        }
        let t = line.eval(interpolate(&lo, &hi, cond.noise));
        if cond.acceptable(&t) {
            return Ok(t.accept(true));
        }
        if cond.within_noise(&t) {
            if t.slope * (hi.step - lo.step) < 0.0 {
                lo = t;
            } else {
                hi = t;
            }
        } else if !cond.sufficient_decrease(&t) || cond.higher(&t, &lo) {
            hi = t;
        } else {
            if t.slope * (hi.step - lo.step) >= 0.0 {
                hi = lo;
            }
            lo = t;
        }
    }
}

/// Trial step inside the bracket: the cubic (N&W eq. 3.59) or quadratic
/// interpolant's minimiser (or, when the two values differ by less than
/// `noise`, the secant root of the slope) if it lies in the middle 80% of
/// the bracket, otherwise bisection; a non-finite `hi` shrinks towards `lo`
/// instead.
fn interpolate(lo: &Trial, hi: &Trial, noise: f64) -> f64 {
    let (a, b) = (lo.step, hi.step);
    if !hi.finite() {
        return a + NON_FINITE_SHRINK * (b - a);
    }
    let (left, right) = (a.min(b), a.max(b));
    let margin = 0.1 * (right - left);
    let inside = |t: f64| t.is_finite() && t >= left + margin && t <= right - margin;
    if (hi.value - lo.value).abs() <= noise {
        let t = a - lo.slope * (b - a) / (hi.slope - lo.slope);
        return if inside(t) { t } else { 0.5 * (a + b) };
    }
    if let Some(t) = cubic_minimiser(lo, hi).filter(|&t| inside(t)) {
        return t;
    }
    if let Some(t) = quadratic_minimiser(lo, hi).filter(|&t| inside(t)) {
        return t;
    }
    0.5 * (a + b)
}

/// Minimiser of the cubic matching value and slope at both ends.
fn cubic_minimiser(p: &Trial, q: &Trial) -> Option<f64> {
    let (a, b) = (p.step, q.step);
    let d1 = p.slope + q.slope - 3.0 * (p.value - q.value) / (a - b);
    let disc = d1 * d1 - p.slope * q.slope;
    if disc.is_nan() || disc < 0.0 {
        return None;
    }
    let d2 = (b - a).signum() * disc.sqrt();
    let t = b - (b - a) * (q.slope + d2 - d1) / (q.slope - p.slope + 2.0 * d2);
    t.is_finite().then_some(t)
}

/// Minimiser of the parabola matching value and slope at `p`, value at `q`.
fn quadratic_minimiser(p: &Trial, q: &Trial) -> Option<f64> {
    let h = q.step - p.step;
    let curv = q.value - p.value - p.slope * h;
    if curv.is_nan() || curv <= 0.0 {
        return None;
    }
    let t = p.step - p.slope * h * h / (2.0 * curv);
    t.is_finite().then_some(t)
}

/// Backtracks from `initial_step` until `φ(α) ≤ φ(0) + c₁ α φ'(0)` (for
/// the first trial, or `φ(α) ≤ φ(0) + roundoff·|φ(0)|`, module doc; for
/// later trials also `φ(α) < φ(0)` strictly).
///
/// * `x`, `value` — the current point and `E(x)` (finite).
/// * `slope` — `φ'(0) = ∇E(x)·d` (must be negative).
/// * `direction` — `d`; `initial_step` — first `α` (1 for Newton).
///
/// Uses value evaluations only. Each rejected finite trial shrinks `α` by
/// the quadratic-interpolation factor clamped to `[shrink_min,
/// shrink_max]`; a non-finite trial shrinks it by [`NON_FINITE_SHRINK`].
///
/// Nocedal & Wright (2006), Alg. 3.1 and §3.5.
pub fn armijo_backtracking(
    obj: &dyn Objective,
    x: &[f64],
    value: f64,
    slope: f64,
    direction: &[f64],
    initial_step: f64,
    params: &ArmijoParams,
) -> LineSearchResult<ArmijoStep> {
    if !is_descent(slope) {
        return LineSearchResult {
            outcome: Err(LineSearchFailure::NotDescent),
            evaluations: 0,
        };
    }
    let noise = params.roundoff * value.abs();
    let mut step = initial_step;
    let mut any_finite = false;
    for evaluations in 1..=params.max_evaluations {
        let xt = offset(x, step, direction);
        let vt = obj.value(&xt);
        any_finite |= vt.is_finite();
        let armijo = vt <= value + params.c1 * step * slope;
        let accept = if evaluations == 1 {
            armijo || vt <= value + noise
        } else {
            // strict decrease: a step too small to change E is no step
            armijo && vt < value
        };
        if vt.is_finite() && accept {
            return LineSearchResult {
                outcome: Ok(ArmijoStep {
                    step,
                    x: xt,
                    value: vt,
                }),
                evaluations,
            };
        }
        step *= if vt.is_finite() {
            // minimiser of the parabola through φ(0), φ'(0), φ(α), over α
            let curv = vt - value - slope * step;
            (-slope * step / (2.0 * curv)).clamp(params.shrink_min, params.shrink_max)
        } else {
            NON_FINITE_SHRINK
        };
    }
    LineSearchResult {
        outcome: Err(if any_finite {
            LineSearchFailure::MaxEvaluations
        } else {
            LineSearchFailure::NonFinite
        }),
        evaluations: params.max_evaluations,
    }
}

#[cfg(test)]
mod tests;

//! Tests of [`super`] (`line_search.rs`).

use super::*;
use crate::minimise::test_problems::{Quadratic, Rosenbrock, WithNanRegion};

/// Checks the strong Wolfe conditions at `step` independently.
fn assert_strong_wolfe(obj: &dyn Objective, x: &[f64], d: &[f64], s: &WolfeStep, p: &WolfeParams) {
    let mut g0 = vec![0.0; x.len()];
    let f0 = obj.value_gradient(x, &mut g0);
    let slope0 = dot(&g0, d);
    let xt = offset(x, s.step, d);
    let mut gt = vec![0.0; x.len()];
    let ft = obj.value_gradient(&xt, &mut gt);
    assert!(s.strong_wolfe);
    assert!(ft <= f0 + p.c1 * s.step * slope0, "Armijo: {ft} vs {f0}");
    assert!(dot(&gt, d).abs() <= p.c2 * slope0.abs(), "curvature");
    assert_eq!(ft, s.value);
}

#[test]
fn wolfe_step_on_rosenbrock_satisfies_both_conditions() {
    let obj = Rosenbrock::new(2);
    let x = vec![-1.2, 1.0];
    let mut g = vec![0.0; 2];
    let f = obj.value_gradient(&x, &mut g);
    let d: Vec<f64> = g.iter().map(|v| -v).collect();
    for (c2, init) in [(0.9, 1e-4), (0.1, 1e-4), (0.9, 1.0), (0.1, 10.0)] {
        let p = WolfeParams {
            c2,
            roundoff: 0.0,
            ..Default::default()
        };
        let r = strong_wolfe(&obj, &x, f, &g, &d, init, &p);
        let s = r.outcome.expect("accepted");
        assert_strong_wolfe(&obj, &x, &d, &s, &p);
        assert!(r.evaluations <= 12, "{} evaluations", r.evaluations);
    }
}

#[test]
fn wolfe_shrinks_on_non_finite_trials() {
    // (x - 1)² with NaN for x > 1.5; from 0 along +1 the first trial
    // (α = 100) is deep in the NaN region.
    let obj = WithNanRegion::new(Quadratic::diagonal(&[2.0], &[1.0]), |x| x[0] > 1.5);
    let x = vec![0.0];
    let mut g = vec![0.0];
    let f = obj.value_gradient(&x, &mut g);
    let p = WolfeParams {
        roundoff: 0.0,
        ..Default::default()
    };
    let r = strong_wolfe(&obj, &x, f, &g, &[1.0], 100.0, &p);
    let s = r.outcome.expect("accepted");
    assert!(obj.nan_evaluations() >= 1);
    assert!(s.value.is_finite() && s.step <= 1.5);
    assert_strong_wolfe(&obj, &x, &[1.0], &s, &p);
}

/// `E = 1 + ½ s (x − 1)²` with `s = 1e-14`, plus value noise of
/// amplitude 1e-13 (the gradient `s (x − 1)` is exact): every decrease
/// along the line is below the noise, as near a minimum with `E ≠ 0`.
struct NoisyParabola;
impl Objective for NoisyParabola {
    fn dim(&self) -> usize {
        1
    }
    fn value(&self, x: &[f64]) -> f64 {
        1.0 + 0.5e-14 * (x[0] - 1.0).powi(2) + 1e-13 * (1e6 * x[0]).sin()
    }
    fn value_gradient(&self, x: &[f64], g: &mut [f64]) -> f64 {
        g[0] = 1e-14 * (x[0] - 1.0);
        self.value(x)
    }
}

#[test]
fn wolfe_brackets_by_slope_when_values_are_noise() {
    let obj = NoisyParabola;
    let mut g = [0.0];
    let f = obj.value_gradient(&[0.0], &mut g);
    let p = WolfeParams {
        c2: 0.1,
        ..Default::default()
    };
    // expands 0.01 → 2.56 (slope turns positive), then the secant on
    // the (linear) slope lands on the line minimum α = 1
    let r = strong_wolfe(&obj, &[0.0], f, &g, &[1.0], 0.01, &p);
    let s = r.outcome.expect("accepted");
    assert!(s.strong_wolfe);
    assert!((s.step - 1.0).abs() < 1e-9, "step {}", s.step);
    assert_eq!(r.evaluations, 6);
}

#[test]
fn ascent_direction_is_rejected_without_evaluating() {
    let obj = Rosenbrock::new(2);
    let x = vec![-1.2, 1.0];
    let mut g = vec![0.0; 2];
    let f = obj.value_gradient(&x, &mut g);
    let r = strong_wolfe(&obj, &x, f, &g, &g, 1.0, &WolfeParams::default());
    assert_eq!(r.outcome.unwrap_err(), LineSearchFailure::NotDescent);
    assert_eq!(r.evaluations, 0);
    let slope = dot(&g, &g);
    let r = armijo_backtracking(&obj, &x, f, slope, &g, 1.0, &ArmijoParams::default());
    assert_eq!(r.outcome.unwrap_err(), LineSearchFailure::NotDescent);
}

#[test]
fn armijo_backtracks_through_nan_region_to_sufficient_decrease() {
    // E = (x-1)², NaN for x > 8, from 0 with a 100× too long step.
    let obj = WithNanRegion::new(Quadratic::diagonal(&[2.0], &[1.0]), |x| x[0] > 8.0);
    let p = ArmijoParams {
        roundoff: 0.0,
        ..Default::default()
    };
    let (f0, slope) = (1.0, -2.0);
    let r = armijo_backtracking(&obj, &[0.0], f0, slope, &[1.0], 100.0, &p);
    let s = r.outcome.expect("accepted");
    assert!(obj.nan_evaluations() >= 2, "100 and 25 are both NaN");
    assert!(s.value <= f0 + p.c1 * s.step * slope);
    // 100 and 25 are NaN, 6.25 is finite (value 27.56); the parabola
    // through φ(0), φ'(0), φ(6.25) is exact, so the fourth trial is the
    // minimiser α = 1 (factor 0.16, inside [0.1, 0.5]).
    assert_eq!(r.evaluations, 4);
    assert!((s.step - 1.0).abs() < 1e-12, "step {}", s.step);
    assert!(s.value.abs() < 1e-24);
}

//! Tests of [`super::continuation`] on toy families with closed-form folds
//! and bifurcations. Each names the mutant it catches; the expected
//! parameters are derived in the comments, not read from the driver.

use super::continuation::*;
use super::test_problems::banded_csc;
use crate::energy::SymmetricCsc;

/// `E(x; k) = x⁴/4 − 3x²/2 − kx`: `∇E = x³ − 3x − k`, `H = 3x² − 3`,
/// `∂ₖ∇E = −1`. Equilibria `k = x³ − 3x`; folds where also `H = 0`:
/// `x = ∓1`, `k = ±2`. From `x = −2.1` (`k = −2.961`) upwards the branch
/// turns at `k = 2` (`x = −1`), runs back on the unstable middle part
/// (`|x| < 1`, `H < 0`: Morse index 1) to the fold at `k = −2` (`x = 1`)
/// and up again on `x > 1`.
struct Cubic;

impl Family for Cubic {
    fn dim(&self) -> usize {
        1
    }
    fn value_gradient_hessian(
        &self,
        x: &[f64],
        k: f64,
        g: &mut [f64],
    ) -> Option<(f64, SymmetricCsc)> {
        let x = x[0];
        g[0] = x * x * x - 3.0 * x - k;
        let e = x.powi(4) / 4.0 - 1.5 * x * x - k * x;
        Some((e, banded_csc(1, 0, |_, _| 3.0 * x * x - 3.0)))
    }
    fn gradient_parameter_derivative(&self, _x: &[f64], _k: f64, gp: &mut [f64]) {
        gp[0] = -1.0;
    }
}

/// `E(x, y; p) = x⁴/4 + (1 − p²) x²/2 + (y − p)²/2`: the branch `x = 0,
/// y = p` has `H = diag(1 − p², 1)`, so at `p = 1` an eigenvalue crosses
/// zero while `p` keeps increasing along the branch (tangent `(0, 1, 1)`):
/// a pitchfork (`x² = p² − 1` branches off), no fold.
struct Pitchfork;

impl Family for Pitchfork {
    fn dim(&self) -> usize {
        2
    }
    fn value_gradient_hessian(
        &self,
        v: &[f64],
        p: f64,
        g: &mut [f64],
    ) -> Option<(f64, SymmetricCsc)> {
        let (x, y) = (v[0], v[1]);
        let c = 1.0 - p * p;
        g[0] = x * x * x + c * x;
        g[1] = y - p;
        let e = x.powi(4) / 4.0 + c * x * x / 2.0 + (y - p) * (y - p) / 2.0;
        let h = banded_csc(2, 0, |r, _| if r == 0 { 3.0 * x * x + c } else { 1.0 });
        Some((e, h))
    }
    fn gradient_parameter_derivative(&self, v: &[f64], p: f64, gp: &mut [f64]) {
        gp[0] = -2.0 * p * v[0];
        gp[1] = -1.0;
    }
}

fn cubic_options() -> ContinuationOptions {
    ContinuationOptions {
        p_end: 3.0,
        step: 0.1,
        max_step: 0.2,
        gradient_tolerance: 1e-12,
        eigenvalues: 1,
        ..Default::default()
    }
}

/// What is wrong with a branch of [`Cubic`] from `x = −2.1` to `k = 3`.
fn cubic_failures(b: &Branch) -> Vec<String> {
    let mut out = Vec::new();
    let folds: Vec<f64> = b.folds().map(|e| e.parameter).collect();
    if folds.len() != 2 || (folds[0] - 2.0).abs() > 1e-6 || (folds[1] + 2.0).abs() > 1e-6 {
        out.push(format!("folds at {folds:?}, expected [2, −2]"));
    }
    if b.bifurcations().count() != 0 {
        out.push("a fold reported as a bifurcation".into());
    }
    let middle: Vec<&BranchPoint> = b.points.iter().filter(|q| q.x[0].abs() < 0.95).collect();
    if middle.is_empty() || middle.iter().any(|q| q.morse_index != Some(1)) {
        out.push("the middle branch (|x| < 1, index 1) was not followed".into());
    }
    if b.stop != BranchStop::ReachedEnd {
        out.push(format!("stopped: {:?}", b.stop));
    }
    // every point is an equilibrium: x³ − 3x = k
    for q in &b.points {
        let x = q.x[0];
        if (x * x * x - 3.0 * x - q.parameter).abs() > 1e-10 {
            out.push(format!("not on the branch: x = {x}, k = {}", q.parameter));
        }
    }
    out
}

/// Mutants: `Variant::NaturalOnly` (below) and `Variant::HermiteOnly`
/// (the unrefined estimate, 1e-3 off at these steps; below).
#[test]
fn follows_the_cubic_around_both_folds() {
    let b = continue_branch(&Cubic, &[-2.1], -2.961, &cubic_options()).unwrap();
    let failures = cubic_failures(&b);
    assert!(failures.is_empty(), "{failures:?}");
    assert!(b.switched_at.is_some(), "pseudo-arclength never used");
    let last = b.points.last().unwrap();
    // on x > 1 at k = 3 (x³ − 3x − 3 = 0 has its one real root ≈ 2.10)
    assert!(last.x[0] > 2.0 && last.parameter >= 3.0 - 1e-9);
}

/// The unrefined Hermite estimate misses the 1e-6 tolerance.
#[test]
fn an_unrefined_fold_fails_the_fold_check() {
    let b = continue_variant(
        &Cubic,
        &[-2.1],
        -2.961,
        &cubic_options(),
        Variant::HermiteOnly,
    )
    .unwrap();
    assert_eq!(b.folds().count(), 2);
    assert!(!cubic_failures(&b).is_empty());
}

/// The natural-parameter-only driver cannot pass the fold: the check above
/// fails for it.
#[test]
fn a_natural_parameter_driver_fails_the_fold_check() {
    let b = continue_variant(
        &Cubic,
        &[-2.1],
        -2.961,
        &cubic_options(),
        Variant::NaturalOnly,
    )
    .unwrap();
    assert!(b.folds().count() == 0, "{:?}", b.events);
    assert!(!cubic_failures(&b).is_empty());
}

/// Mutants seen failing (by hand-editing `event`): the bifurcation located
/// at the interval's start (reported 0.93), and a fold reported on every
/// step (`t_p` sign test always true: 23 folds, no bifurcation).
#[test]
fn reports_the_pitchfork_at_p_equal_one() {
    let o = ContinuationOptions {
        p_end: 2.0,
        step: 0.1,
        max_step: 0.1,
        gradient_tolerance: 1e-12,
        eigenvalues: 2,
        ..Default::default()
    };
    let b = continue_branch(&Pitchfork, &[0.0, 0.03], 0.03, &o).unwrap();
    assert_eq!(b.folds().count(), 0, "{:?}", b.events);
    let bif: Vec<&BranchEvent> = b.bifurcations().collect();
    assert_eq!(bif.len(), 1, "{:?}", b.events);
    // linear interpolation of λ = 1 − p² over a step h ≤ 0.1: error ≤ h²/8
    assert!(
        (bif[0].parameter - 1.0).abs() < 3e-3,
        "{}",
        bif[0].parameter
    );
    assert_eq!(
        (bif[0].morse_before, bif[0].morse_after),
        (Some(0), Some(1))
    );
    assert_eq!(b.stop, BranchStop::ReachedEnd);
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let o = cubic_options();
    for (x, p, what) in [
        (vec![0.0, 1.0], 0.0, "values"),
        (vec![f64::NAN], 0.0, "finite"),
        (vec![-2.1], 3.0, "different"),
    ] {
        match continue_branch(&Cubic, &x, p, &o) {
            Err(ContinuationError::BadInput(m)) => assert!(m.contains(what), "{m}"),
            other => panic!("{what}: {other:?}"),
        }
    }
    let bad = ContinuationOptions {
        step: -1.0,
        ..cubic_options()
    };
    assert!(matches!(
        continue_branch(&Cubic, &[-2.1], -2.961, &bad),
        Err(ContinuationError::BadInput(_))
    ));
    // a start far from equilibrium that Newton cannot fix in 0 iterations
    let strict = ContinuationOptions {
        max_corrector_iterations: 0,
        ..cubic_options()
    };
    assert!(matches!(
        continue_branch(&Cubic, &[-2.0], -2.961, &strict),
        Err(ContinuationError::StartNotConverged { .. })
    ));
}

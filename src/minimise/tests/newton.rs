//! Newton's method: the quadratic convergence rate on a spring network,
//! PSD projection far from the minimum, the missing-Hessian stop, the
//! trust-region variant and the corrector/homotopy options.

use super::super::test_problems::{spring_network, PseudoHuber, Quadratic, Rosenbrock};
use super::*;
use crate::energy::HessianOptions;

#[test]
fn newton_converges_quadratically_on_a_spring_network() {
    let (energy, x0) = spring_network(10, 7);
    let stop = StopCriteria {
        gradient_tolerance: 1e-10,
        ..Default::default()
    };
    let centroid = |x: &[f64]| -> [f64; 3] {
        let n = x.len() / 3;
        std::array::from_fn(|d| (0..n).map(|v| x[3 * v + d]).sum::<f64>() / n as f64)
    };
    let r = run(Method::Newton, &energy, x0.clone(), stop);
    report("springs n=10", &r);
    assert_eq!(r.stop, StopReason::ConvergedGradient);
    check_history(&r);
    // The start is indefinite (see test_problems), so the shift had to rise
    // above its floor: more factorisations than iterations.
    assert!(r.factorisations > r.iterations);
    let g = gradient_norms(&r);
    eprintln!(
        "newton |g|: {:?}",
        g.iter().map(|v| format!("{v:.1e}")).collect::<Vec<_>>()
    );
    // Quadratic: g_{k+1} ≤ C g_k² over the last three steps (C of order
    // ‖H⁻¹‖‖∇³E‖; linear convergence would make the ratio blow up as g_k → 0).
    // Steps ending below 1e-12 hit the round-off floor of the gradient
    // (|g| ≈ 1e-14 for E ≈ 0.3) and are left out.
    let asymptotic: Vec<&[f64]> = g
        .windows(2)
        .filter(|w| w[0] < 1e-1 && w[1] > 1e-12)
        .collect();
    assert!(
        asymptotic.len() >= 3,
        "{} steps in the asymptotic regime",
        asymptotic.len()
    );
    for w in asymptotic {
        assert!(w[1] <= 10.0 * w[0] * w[0], "g {} -> {}", w[0], w[1]);
    }
    // ... and the last step reduces |g| by more than 1e2.
    let k = g.len() - 1;
    assert!(g[k] < 1e-2 * g[k - 1]);
    // Rigid modes are projected out of every step: the centroid stays put
    // (an unprojected step with λ_min = 1e-12 max|H_ii| would move it by
    // the rounding error of the translation component over λ_min).
    let (c0, c1) = (centroid(&x0), centroid(&r.x));
    for d in 0..3 {
        assert!(
            (c0[d] - c1[d]).abs() < 1e-12,
            "centroid moved: {c0:?} -> {c1:?}"
        );
    }
    // The first-order methods reach the same energy, in many more steps.
    for method in [Method::ConjugateGradient, Method::Lbfgs] {
        let q = run(method, &energy, x0.clone(), stop);
        report("springs n=10", &q);
        assert_eq!(q.stop, StopReason::ConvergedGradient);
        assert!((q.energy - r.energy).abs() < 1e-10 * r.energy.abs().max(1.0));
        assert!(
            q.iterations >= 3 * r.iterations,
            "{method}: {} vs newton {}",
            q.iterations,
            r.iterations
        );
    }
}
#[test]
fn newton_psd_projection_far_from_minimum_only_keeps_quadratic_rate() {
    // docs/design.md §7: projection alone converges linearly near the minimum (the
    // projected Hessian is not the Hessian where springs are compressed);
    // projecting only far from it keeps the exact Hessian's quadratic tail.
    let (energy, x0) = spring_network(10, 7);
    let stop = StopCriteria {
        gradient_tolerance: 1e-10,
        ..Default::default()
    };
    let with = |psd_projection| MinimiseOptions {
        stop,
        newton: NewtonParams {
            psd_projection,
            ..Default::default()
        },
        ..Default::default()
    };
    let exact = run(Method::Newton, &energy, x0.clone(), stop);
    let far = run_with(
        Method::Newton,
        &energy,
        x0.clone(),
        with(PsdProjection::FarFromMinimum {
            until_gradient_norm: 1e-2,
        }),
    );
    let always = run_with(
        Method::Newton,
        &energy,
        x0.clone(),
        with(PsdProjection::Always),
    );
    report("springs psd far", &far);
    report("springs psd always", &always);
    eprintln!(
        "always |g|: {:?}",
        gradient_norms(&always)
            .iter()
            .map(|v| format!("{v:.1e}"))
            .collect::<Vec<_>>()
    );
    for r in [&far, &always] {
        assert_eq!(r.stop, StopReason::ConvergedGradient);
        assert!((r.energy - exact.energy).abs() < 1e-10, "same minimum");
        check_history(r);
    }
    let g = gradient_norms(&far);
    let k = g.len() - 1;
    assert!(
        g[k] <= 10.0 * g[k - 1] * g[k - 1] || g[k] < 1e-12,
        "far: quadratic last step"
    );
    let g = gradient_norms(&always);
    let k = g.len() - 1;
    assert!(
        always.iterations >= 2 * exact.iterations,
        "always {} vs exact {}",
        always.iterations,
        exact.iterations
    );
    // linear tail: every one of the last five steps cuts |g| by less than 10×
    for w in g[k - 5..].windows(2) {
        assert!(
            w[1] > 0.1 * w[0],
            "always: linear tail, {} -> {}",
            w[0],
            w[1]
        );
    }
}
/// An objective with value and gradient only.
struct NoHessian(Rosenbrock);

impl Objective for NoHessian {
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn value(&self, x: &[f64]) -> f64 {
        self.0.value(x)
    }
    fn value_gradient(&self, x: &[f64], g: &mut [f64]) -> f64 {
        self.0.value_gradient(x, g)
    }
}

#[test]
fn newton_without_hessian_says_so() {
    let obj = NoHessian(Rosenbrock::new(2));
    let r = run(Method::Newton, &obj, obj.0.start(), StopCriteria::default());
    assert_eq!(r.stop, StopReason::NoHessian);
    assert_eq!((r.iterations, r.history.len()), (0, 1));
    assert!(obj
        .value_gradient_hessian(&[0.0; 2], &mut [0.0; 2], HessianOptions::default())
        .is_none());
}
fn trust_region() -> MinimiseOptions {
    MinimiseOptions {
        newton: NewtonParams {
            globalisation: Globalisation::TrustRegion,
            ..Default::default()
        },
        ..Default::default()
    }
}

#[test]
fn trust_region_newton_minimises_the_test_problems() {
    // Rosenbrock (curved valley: the radius must shrink and grow), the
    // convex quadratic (one full step: an interior step is never cut), the
    // indefinite spring network (the shift must be fitted), the nonconvex
    // pseudo-Huber; catches a trust region that rejects good steps, never
    // leaves the boundary, or accepts increases
    let rosen = Rosenbrock::new(2);
    let r = run_with(Method::Newton, &rosen, vec![-1.2, 1.0], trust_region());
    report("tr rosenbrock n=2", &r);
    assert_eq!(r.stop, StopReason::ConvergedGradient);
    assert!(max_dev_from_one(&r.x) < 1e-7);
    check_history(&r);
    let quad = Quadratic::tridiagonal(20);
    let r = run_with(Method::Newton, &quad, vec![0.0; 20], trust_region());
    assert_eq!(r.stop, StopReason::ConvergedGradient);
    assert_eq!(r.iterations, 1, "a convex quadratic takes one full step");
    let (energy, x0) = spring_network(10, 7);
    let mut options = trust_region();
    options.stop.gradient_tolerance = 1e-10;
    let r = run_with(Method::Newton, &energy, x0, options);
    report("tr springs n=10", &r);
    assert_eq!(r.stop, StopReason::ConvergedGradient);
    check_history(&r);
    // quadratic at the end (a trust region that kept cutting interior
    // steps converges linearly)
    let g = gradient_norms(&r);
    let k = g.len() - 1;
    assert!(
        g[k] <= 10.0 * g[k - 1] * g[k - 1] || g[k] < 1e-12,
        "tr springs: quadratic last step, {g:?}"
    );
    // a full Newton step from |x| = 3 overshoots to −27: the radius must cut it
    let obj = PseudoHuber { n: 3 };
    let r = run_with(Method::Newton, &obj, vec![3.0, -2.0, 1.5], trust_region());
    assert_eq!(r.stop, StopReason::ConvergedGradient);
    check_history(&r);
}

#[test]
fn corrector_and_homotopy_are_ignored_without_a_split() {
    // the test problems do not split (Objective::splits is false): the
    // default Newton (corrector and homotopy on) must be the plain shifted
    // Newton there, step for step (catches a homotopy or corrector that
    // runs on an objective that cannot scale its parts)
    let plain = MinimiseOptions {
        newton: NewtonParams {
            corrector: false,
            homotopy: false,
            ..Default::default()
        },
        ..Default::default()
    };
    let (energy, x0) = spring_network(10, 7);
    assert!(!energy.splits());
    let a = run_with(
        Method::Newton,
        &energy,
        x0.clone(),
        MinimiseOptions::default(),
    );
    let b = run_with(Method::Newton, &energy, x0, plain);
    assert_eq!(a.iterations, b.iterations);
    assert_eq!(a.x, b.x);
    assert!(a.homotopy.is_empty());
}

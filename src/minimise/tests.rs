//! Cross-method tests: every minimiser on the shared test problems
//! ([`super::test_problems`]), stop reasons, history and the Newton
//! convergence rate.

use super::test_problems::{
    spring_network, NoisyQuadratic, PseudoHuber, Quadratic, Rosenbrock, WithNanRegion,
};
use super::*;
use crate::energy::HessianOptions;

/// Runs `method` with default parameters under `stop`, checking that the
/// observer saw exactly the history.
fn run_with(
    method: Method,
    obj: &dyn Objective,
    x0: Vec<f64>,
    options: MinimiseOptions,
) -> MinimiseResult {
    let options = MinimiseOptions { method, ..options };
    let mut seen = Vec::new();
    let r = minimise(obj, x0, &options, &mut |h| seen.push(*h));
    // compare bitwise: a NaN start is recorded too
    let bits = |h: &[HistoryEntry]| -> Vec<[u64; 4]> {
        h.iter()
            .map(|e| {
                [
                    e.iteration as u64,
                    e.time.to_bits(),
                    e.energy.to_bits(),
                    e.gradient_norm.to_bits(),
                ]
            })
            .collect()
    };
    assert_eq!(
        bits(&seen),
        bits(&r.history),
        "{method}: observer saw the history"
    );
    assert_eq!(r.method, method.as_str());
    r
}

fn run(method: Method, obj: &dyn Objective, x0: Vec<f64>, stop: StopCriteria) -> MinimiseResult {
    run_with(
        method,
        obj,
        x0,
        MinimiseOptions {
            stop,
            ..Default::default()
        },
    )
}

fn report(name: &str, r: &MinimiseResult) {
    eprintln!(
        "{name:>24} {:>6}: {:>6} it {:>7} ev {:>5} hess {:>5} fact |g| {:.2e} E {:.3e} {:>18} {:.2} ms",
        r.method,
        r.iterations,
        r.evaluations,
        r.hessian_evaluations,
        r.factorisations,
        r.gradient_norm,
        r.energy,
        r.stop.as_str(),
        1e3 * r.wall_time
    );
}

fn max_dev_from_one(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max((v - 1.0).abs()))
}

/// History invariants: iterations 0, 1, 2, …; times non-decreasing;
/// energies non-increasing (up to the line searches' round-off allowance
/// `1e-12 |E|`) except for FIRE.
fn check_history(r: &MinimiseResult) {
    assert_eq!(r.history[0].iteration, 0);
    assert_eq!(r.history.len(), r.iterations + 1);
    for (k, w) in r.history.windows(2).enumerate() {
        assert_eq!(w[1].iteration, k + 1);
        assert!(w[1].time >= w[0].time);
        if r.method != "fire" {
            let allowance = 1e-12 * w[0].energy.abs();
            assert!(
                w[1].energy <= w[0].energy + allowance,
                "{}: energy rose at iteration {}: {} -> {}",
                r.method,
                k + 1,
                w[0].energy,
                w[1].energy
            );
        }
    }
    let last = r.history.last().unwrap();
    assert_eq!(
        (last.energy, last.gradient_norm),
        (r.energy, r.gradient_norm)
    );
}

#[test]
fn all_methods_minimise_rosenbrock() {
    // n = 10 starts from x = −1.2 everywhere: from the alternating start
    // (−1.2, 1, −1.2, …) Newton (correctly) lands in the chained function's
    // local minimum near x₀ ≈ −0.99 (E ≈ 3.99).
    for (n, x0) in [(2, vec![-1.2, 1.0]), (10, vec![-1.2; 10])] {
        let obj = Rosenbrock::new(n);
        for method in Method::ALL {
            let r = run(method, &obj, x0.clone(), StopCriteria::default());
            report(&format!("rosenbrock n={n}"), &r);
            assert_eq!(r.stop, StopReason::ConvergedGradient, "{method} n={n}");
            assert!(r.gradient_norm <= 1e-8);
            // |x − 1| ≤ ‖g‖/μ_min with μ_min ≈ 0.4 (n = 2) / 0.1 (n = 10)
            assert!(
                max_dev_from_one(&r.x) < 1e-7,
                "{method} n={n}: |x-1| = {}",
                max_dev_from_one(&r.x)
            );
            check_history(&r);
        }
    }
}

#[test]
fn all_methods_minimise_a_convex_quadratic_newton_in_one_step() {
    let obj = Quadratic::tridiagonal(20);
    for method in Method::ALL {
        let r = run(method, &obj, vec![0.0; 20], StopCriteria::default());
        report("quadratic n=20", &r);
        assert_eq!(r.stop, StopReason::ConvergedGradient, "{method}");
        // ‖x − c‖ ≤ ‖g‖/μ_min, μ_min ≥ 1 − ... ≈ 0.6 here
        let err =
            r.x.iter()
                .zip(&obj.minimiser)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        assert!(err < 2e-8, "{method}: error {err}");
        check_history(&r);
        if method == Method::Newton {
            assert_eq!(r.iterations, 1);
        }
    }
}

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

/// Gradient norms of a run's history.
fn gradient_norms(r: &MinimiseResult) -> Vec<f64> {
    r.history.iter().map(|h| h.gradient_norm).collect()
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

#[test]
fn non_finite_region_is_backed_out_of() {
    // Pseudo-Huber bowl, NaN where x₀ < −0.3 (just past the minimum at 0).
    // Newton's first full step goes to −x³ (deep in the region); the
    // first-order methods start with a long step, FIRE with large Δt.
    let obj = WithNanRegion::new(PseudoHuber { n: 3 }, |x| x[0] < -0.3);
    let x0 = vec![2.5, -2.0, 1.5];
    for method in Method::ALL {
        let before = obj.nan_evaluations();
        let options = MinimiseOptions {
            stop: StopCriteria::default(),
            cg: CgParams {
                initial_step_length: 20.0,
                ..Default::default()
            },
            lbfgs: LbfgsParams {
                initial_step_length: 20.0,
                ..Default::default()
            },
            fire: FireParams {
                dt: 5.0,
                dt_max: 10.0,
                max_step: 10.0,
                ..Default::default()
            },
            ..Default::default()
        };
        let r = run_with(method, &obj, x0.clone(), options);
        report("nan region", &r);
        let hits = obj.nan_evaluations() - before;
        assert!(hits > 0, "{method}: a trial entered the NaN region");
        assert_eq!(r.stop, StopReason::ConvergedGradient, "{method}: recovered");
        assert!(r.x.iter().all(|v| v.abs() < 1e-8), "{method}: {:?}", r.x);
        assert!(r.history.iter().all(|h| h.energy.is_finite()));
        check_history(&r);
    }
}

#[test]
fn unreachable_minimum_behind_a_nan_wall_stops_cleanly() {
    // The minimum (origin) lies inside the NaN region x₀ < 0.5: no method
    // can reach it. Each must stop by itself (no max-iterations), never
    // record a non-finite state, and end outside the region.
    let obj = WithNanRegion::new(PseudoHuber { n: 2 }, |x| x[0] < 0.5);
    let stop = StopCriteria {
        max_iterations: 20_000,
        ..Default::default()
    };
    for method in Method::ALL {
        let r = run(method, &obj, vec![2.0, 1.0], stop);
        report("nan wall", &r);
        assert!(
            matches!(r.stop, StopReason::NonFinite | StopReason::LineSearchFailed),
            "{method}: {}",
            r.stop
        );
        assert!(r.history.iter().all(|h| h.energy.is_finite()));
        assert!(
            r.x[0] >= 0.5 && r.x[0] < 0.5 + 1e-6,
            "{method}: x = {:?}",
            r.x
        );
        check_history(&r);
    }
}

#[test]
fn non_finite_start_stops_at_once() {
    let obj = WithNanRegion::new(PseudoHuber { n: 3 }, |x| x[0] < -0.3);
    for method in Method::ALL {
        let r = run(method, &obj, vec![-1.0, 0.0, 0.0], StopCriteria::default());
        assert_eq!(r.stop, StopReason::NonFinite, "{method}");
        assert_eq!(r.iterations, 0);
        assert_eq!(r.history.len(), 1);
        assert!(r.history[0].energy.is_nan());
        assert_eq!(r.evaluations, 1, "{method}");
    }
}

#[test]
fn max_iterations_stops_after_three() {
    let obj = Rosenbrock::new(2);
    let stop = StopCriteria {
        max_iterations: 3,
        ..Default::default()
    };
    for method in Method::ALL {
        let r = run(method, &obj, obj.start(), stop);
        assert_eq!(r.stop, StopReason::MaxIterations, "{method}");
        assert_eq!(r.iterations, 3);
        assert_eq!(r.history.len(), 4);
        check_history(&r);
    }
}

#[test]
fn converged_start_stops_at_iteration_zero() {
    let obj = Rosenbrock::new(10);
    for method in Method::ALL {
        let r = run(method, &obj, vec![1.0; 10], StopCriteria::default());
        assert_eq!(r.stop, StopReason::ConvergedGradient, "{method}");
        assert_eq!(
            (r.iterations, r.evaluations, r.history.len()),
            (0, 1, 1),
            "{method}"
        );
        assert_eq!(r.energy, 0.0);
    }
}

#[test]
fn energy_tolerance_stops_with_converged_energy() {
    // The spring network's minimum has E ≈ 0.31 > 0, so a relative energy
    // test is meaningful (on Rosenbrock, E → 0 and |ΔE|/E never gets small).
    let (energy, x0) = spring_network(10, 7);
    let stop = StopCriteria {
        gradient_tolerance: 0.0,
        energy_tolerance: 1e-6,
        max_iterations: 100_000,
    };
    for method in Method::ALL {
        let r = run(method, &energy, x0.clone(), stop);
        assert_eq!(r.stop, StopReason::ConvergedEnergy, "{method}");
        let w = &r.history[r.history.len() - 2..];
        let mean = 0.5 * (w[0].energy.abs() + w[1].energy.abs());
        assert!((w[1].energy - w[0].energy).abs() <= 1e-6 * mean);
        assert!(r.iterations >= 1);
    }
}

/// `E = ½‖x‖²` whose "gradient" has the wrong sign: every direction the
/// methods build from it goes uphill.
struct WrongGradient;

impl Objective for WrongGradient {
    fn dim(&self) -> usize {
        2
    }
    fn value(&self, x: &[f64]) -> f64 {
        0.5 * (x[0] * x[0] + x[1] * x[1])
    }
    fn value_gradient(&self, x: &[f64], g: &mut [f64]) -> f64 {
        g[0] = -x[0];
        g[1] = -x[1];
        self.value(x)
    }
    fn value_gradient_hessian(
        &self,
        x: &[f64],
        g: &mut [f64],
        _options: HessianOptions,
    ) -> Option<(f64, crate::energy::SymmetricCsc)> {
        let e = self.value_gradient(x, g);
        Some((e, super::test_problems::banded_csc(2, 0, |_, _| 1.0)))
    }
}

#[test]
fn inconsistent_gradient_stops_with_line_search_failed() {
    for method in [Method::ConjugateGradient, Method::Lbfgs, Method::Newton] {
        let r = run(
            method,
            &WrongGradient,
            vec![1.0, -2.0],
            StopCriteria::default(),
        );
        assert_eq!(r.stop, StopReason::LineSearchFailed, "{method}");
        assert_eq!(r.iterations, 0, "{method}: no step accepted");
        assert_eq!(r.x, vec![1.0, -2.0]);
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

#[test]
fn method_names_round_trip() {
    for (m, s) in Method::ALL
        .into_iter()
        .zip(["cg", "fire", "lbfgs", "newton"])
    {
        assert_eq!(m.as_str(), s);
        assert_eq!(s.parse::<Method>().unwrap(), m);
        assert_eq!(serde_json::to_string(&m).unwrap(), format!("\"{s}\""));
        assert_eq!(
            serde_json::from_str::<Method>(&format!("\"{s}\"")).unwrap(),
            m
        );
    }
    assert_eq!("Newton".parse::<Method>().unwrap(), Method::Newton);
    assert!("bfgs".parse::<Method>().is_err());
    let options = MinimiseOptions {
        method: Method::Newton,
        newton: NewtonParams {
            psd_projection: PsdProjection::FarFromMinimum {
                until_gradient_norm: 1e-3,
            },
            ..Default::default()
        },
        ..Default::default()
    };
    let json = serde_json::to_string(&options).unwrap();
    assert_eq!(
        serde_json::from_str::<MinimiseOptions>(&json).unwrap(),
        options
    );
    let partial: MinimiseOptions =
        serde_json::from_str(r#"{"method": "fire", "fire": {"dt": 0.05}}"#).unwrap();
    assert_eq!(partial.method, Method::Fire);
    assert_eq!(partial.fire.dt, 0.05);
    assert_eq!(partial.fire.dt_max, FireParams::default().dt_max);
}

#[test]
fn line_search_methods_stop_when_the_energy_drifts_uphill() {
    // each evaluation reads 2e-13 higher than the last: near the minimum
    // the genuine decrease per step falls below the drift, every step is
    // accepted as round-off (≤ 1e-12 |E| above its start) and the energy
    // climbs. Unguarded, L-BFGS climbed for 628 iterations to 1.3e-10
    // above its best and CG for 100 to 2.9e-11, then both stopped as
    // line-search-failed at the last (higher) point; now they stop
    // RISE_WINDOW iterations after the rise passes round-off and return
    // the best point.
    let stop = StopCriteria {
        gradient_tolerance: 0.0,
        max_iterations: 2000,
        ..Default::default()
    };
    for method in [Method::Lbfgs, Method::ConjugateGradient] {
        let obj = NoisyQuadratic::new(20, 2e-13, 0.0);
        let r = run(method, &obj, vec![0.01; 20], stop);
        report("drifting quadratic", &r);
        assert_eq!(r.stop, StopReason::EnergyRising, "{method}");
        let best = r
            .history
            .iter()
            .map(|h| h.energy)
            .fold(f64::INFINITY, f64::min);
        assert_eq!(r.energy, best, "{method}: the best point is returned");
        let last = r.history.last().unwrap().energy;
        assert!(last > best * (1.0 + 1e-12), "{method}: {last} vs {best}");
        assert!(r.iterations < 2000, "{method}");
        // the best point is the one recorded with the best energy: its
        // gradient norm is that entry's
        let at = r.history.iter().find(|h| h.energy == best).unwrap();
        assert_eq!(r.gradient_norm, at.gradient_norm, "{method}");
        assert_eq!(r.x.len(), 20);
    }
}

#[test]
fn noise_that_does_not_drift_is_not_energy_rising() {
    // the same quadratic with state-dependent noise of 4e-13 (no drift):
    // the energy wanders within ±4e-13 of the minimum, never 1e-12 above
    // the best, so no run stops as energy-rising
    let stop = StopCriteria {
        gradient_tolerance: 0.0,
        max_iterations: 500,
        ..Default::default()
    };
    for method in [Method::ConjugateGradient, Method::Lbfgs] {
        let obj = NoisyQuadratic::new(20, 0.0, 4e-13);
        let r = run(method, &obj, vec![0.01; 20], stop);
        report("rough quadratic", &r);
        assert_ne!(r.stop, StopReason::EnergyRising, "{method}");
        check_history(&r);
    }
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

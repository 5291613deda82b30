//! Cross-method tests: every minimiser on the shared test problems
//! ([`super::test_problems`]), the method names, and the helpers the
//! other test files share (`run_with`, `check_history`, …).
//!
//! Files: `newton.rs` Newton's convergence rate, PSD projection, trust
//! region and the corrector/homotopy options; `stops.rs` stop reasons
//! (non-finite regions and starts, iteration and energy limits,
//! inconsistent gradients, uphill drift).

mod newton;
mod stops;

use super::test_problems::{PseudoHuber, Quadratic, Rosenbrock};
use super::*;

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
    assert_eq!(r.method, method);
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
        if r.method != Method::Fire {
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

/// Gradient norms of a run's history.
fn gradient_norms(r: &MinimiseResult) -> Vec<f64> {
    r.history.iter().map(|h| h.gradient_norm).collect()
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
    // the names above are the expectation for every method: a method
    // added to ALL without its name here fails (zip would skip it)
    assert_eq!(Method::ALL.len(), 4);
    assert_eq!(
        "bfgs".parse::<Method>().unwrap_err().to_string(),
        "unknown minimiser \"bfgs\" (expected cg, fire, lbfgs or newton)"
    );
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

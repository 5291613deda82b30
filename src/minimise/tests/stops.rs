//! Stop reasons shared by the minimisers: backing out of non-finite
//! regions, non-finite starts, iteration and energy-tolerance limits, an
//! inconsistent gradient, and energy drifting uphill versus mere noise.

use super::super::test_problems::{spring_network, NoisyQuadratic, Rosenbrock, WithNanRegion};
use super::*;
use crate::energy::HessianOptions;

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

//! Tests of [`super`] (`newton.rs`).

use super::*;
use crate::minimise::test_problems::{banded_csc, Quadratic};

#[test]
fn shifted_cholesky_solves_and_keeps_its_symbolic_factorisation() {
    // A = tridiag(−1, 2, −1) (n = 5) has eigenvalues in (0, 4); with
    // shift 1 the solve of (A + I) x = b is checked by multiplication.
    let a = banded_csc(5, 1, |r, c| if r == c { 2.0 } else { -1.0 });
    let mut chol = ShiftedCholesky::new(&a);
    let b: Vec<f64> = (0..5).map(|i| i as f64 - 1.5).collect();
    for shift in [1.0, 1e-3] {
        chol.load(&a);
        assert!(chol.factor(shift), "positive definite");
        let mut x = b.clone();
        chol.solve_in_place(&mut x);
        let mut ax = vec![0.0; 5];
        a.mul_vec(&x, &mut ax);
        for i in 0..5 {
            assert!((ax[i] + shift * x[i] - b[i]).abs() < 1e-12);
        }
    }
    assert_eq!(chol.symbolic_factorisations, 1);
    // indefinite: −A + 0.5 I has a negative pivot
    let neg = banded_csc(5, 1, |r, c| if r == c { -2.0 } else { 1.0 });
    chol.load(&neg);
    assert!(!chol.factor(0.5));
    assert!(chol.factor(4.5), "−A + 4.5 I is definite");
    assert_eq!(chol.symbolic_factorisations, 1);
    // a different pattern forces a new analysis
    chol.load(&banded_csc(5, 2, |r, c| if r == c { 4.0 } else { -1.0 }));
    assert_eq!(chol.symbolic_factorisations, 2);
    assert!(chol.factor(0.0));
}

#[test]
fn psd_projection_policy() {
    let far = PsdProjection::FarFromMinimum {
        until_gradient_norm: 1e-3,
    };
    assert!(far.wanted(1e-2) && !far.wanted(1e-3));
    assert!(PsdProjection::Always.wanted(0.0) && !PsdProjection::Never.wanted(1e9));
}

#[test]
fn quadratic_takes_one_newton_step() {
    let obj = Quadratic::tridiagonal(12);
    let stop = StopCriteria {
        gradient_tolerance: 1e-10,
        ..Default::default()
    };
    let r = newton(
        &obj,
        vec![0.0; 12],
        &stop,
        &NewtonParams::default(),
        &mut |_| {},
    );
    assert_eq!(r.stop, StopReason::ConvergedGradient);
    assert_eq!(r.iterations, 1);
    assert_eq!(r.factorisations, 1);
    // one step lands within λ_min·|A⁻¹(x₀ − c)| ≈ 13e-12 · 2.5 of c
    for (a, b) in r.x.iter().zip(&obj.minimiser) {
        assert!((a - b).abs() < 1e-10, "{a} vs {b}");
    }
}

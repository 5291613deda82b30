//! Stability of an equilibrium (DESIGN §7): is the Hessian positive
//! semi-definite beyond its exact zero modes?
//!
//! Lives here: [`stability`]. Test: the sparse Cholesky of `H + σI` with a
//! small relative shift `σ = relative_shift · max|H_ii|` succeeds iff every
//! eigenvalue of `H` exceeds `−σ`. Rigid-body modes (eigenvalue 0) and the
//! near-zero soft modes of a Möbius band pass; a saddle, with a negative
//! eigenvalue below `−σ`, fails. When it fails, the shift at which the
//! factorisation first succeeds (doubling) bounds the most negative
//! eigenvalue from below: `λ_min ≥ −shift`.

use serde::Serialize;

use super::newton::ShiftedCholesky;
use super::objective::Objective;

/// The verdict on a state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stability {
    /// `H + σI` is positive definite: a (numerically) stable minimum.
    pub stable: bool,
    /// `σ` used for the test.
    pub test_shift: f64,
    /// If unstable: the smallest shift `s` (by doubling from `σ`) with
    /// `H + sI` positive definite, so `λ_min ∈ [−s, −s/2)`.
    pub negative_eigenvalue_bound: Option<f64>,
}

/// Tests the state `x` of `objective`; `None` if it has no Hessian or the
/// Hessian is not finite.
pub fn stability(objective: &dyn Objective, x: &[f64], relative_shift: f64) -> Option<Stability> {
    let mut g = vec![0.0; x.len()];
    let (_, h) = objective.value_gradient_hessian(x, &mut g, Default::default())?;
    if !h.values.iter().all(|v| v.is_finite()) {
        return None;
    }
    let scale = h.max_abs_diagonal().max(f64::MIN_POSITIVE);
    let sigma = relative_shift * scale;
    let mut chol = ShiftedCholesky::new(&h);
    if chol.factor(sigma) {
        return Some(Stability {
            stable: true,
            test_shift: sigma,
            negative_eigenvalue_bound: None,
        });
    }
    let mut s = 2.0 * sigma;
    while s < 1e6 * scale {
        if chol.factor(s) {
            break;
        }
        s *= 2.0;
    }
    Some(Stability {
        stable: false,
        test_shift: sigma,
        negative_eigenvalue_bound: Some(s),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::minimise::test_problems::Rosenbrock;

    #[test]
    fn minimum_is_stable_and_a_saddle_is_not() {
        let r = Rosenbrock::new(2);
        let at_min = stability(&r, &[1.0, 1.0], 1e-10).unwrap();
        assert!(at_min.stable);
        // Rosenbrock's Hessian at (0, 1): [[2 − 400(y − 3x²), −400x], [−400x, 200]]
        // = [[−398, 0], [0, 200]]: one eigenvalue −398
        let s = stability(&r, &[0.0, 1.0], 1e-10).unwrap();
        assert!(!s.stable);
        let bound = s.negative_eigenvalue_bound.unwrap();
        assert!((398.0..2.0 * 398.0).contains(&bound), "{bound}");
    }
}

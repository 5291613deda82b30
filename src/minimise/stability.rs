//! Stability of an equilibrium (docs/design.md §7): is the Hessian positive
//! semi-definite beyond its exact zero modes?
//!
//! Lives here: [`stability`]. Test: the sparse Cholesky of `H + σI` with a
//! small relative shift `σ = relative_shift · max|H_ii|` succeeds iff every
//! eigenvalue of `H` exceeds `−σ`. Rigid-body modes (eigenvalue 0) and the
//! near-zero soft modes of a Möbius band pass; a saddle, with a negative
//! eigenvalue below `−σ`, fails. When it fails, the shift at which the
//! factorisation first succeeds (doubling) bounds the most negative
//! eigenvalue from below: `λ_min ≥ −shift`. The doubling stops past the
//! Gershgorin bound `g = max_i Σ_j |H_ij| ≥ |λ|` (beyond which `H + sI` is
//! positive definite); if even that does not factorise (round-off), there
//! is no bound to report.
//!
//! The Morse index (eigenvalues below `−σ`, so `stable` ⇔ index 0) is
//! counted by the inertia of an `LDLᵀ` of `H + σI`
//! ([`super::inertia::index_by_inertia`]); `None` when that
//! factorisation broke down (then [`super::modes::lowest_modes`] counts
//! it from the spectrum).

use serde::{Deserialize, Serialize};

use super::inertia::{gershgorin, index_by_inertia, MorseIndex};
use super::newton::ShiftedCholesky;
use super::objective::Objective;

/// The verdict on a state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Stability {
    /// `H + σI` is positive definite: a (numerically) stable minimum.
    pub stable: bool,
    /// `σ` used for the test.
    pub test_shift: f64,
    /// If unstable: the smallest shift `s` (by doubling from `σ`) with
    /// `H + sI` positive definite, so `λ_min ∈ [−s, −s/2)`; `None` when no
    /// shift up to twice the Gershgorin bound factorised (never the last
    /// shift tried: that one failed, so it bounds nothing).
    pub negative_eigenvalue_bound: Option<f64>,
    /// Eigenvalues below `−σ` and how they were counted; absent in
    /// records written before it existed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub morse_index: Option<MorseIndex>,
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
    let morse_index = index_by_inertia(&h, sigma).ok();
    let mut chol = ShiftedCholesky::new(&h);
    if chol.factor(sigma) {
        return Some(Stability {
            stable: true,
            test_shift: sigma,
            negative_eigenvalue_bound: None,
            morse_index,
        });
    }
    // every eigenvalue lies in [−g, g]: H + sI is positive definite for
    // s > g, so doubling past 2g without success means round-off
    let limit = 2.0 * gershgorin(&h).max(sigma);
    let mut s = 2.0 * sigma;
    let mut bound = None;
    while s <= limit {
        if chol.factor(s) {
            bound = Some(s);
            break;
        }
        s *= 2.0;
    }
    Some(Stability {
        stable: false,
        test_shift: sigma,
        negative_eigenvalue_bound: bound,
        morse_index,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::minimise::test_problems::{banded_csc, Quadratic, Rosenbrock};

    #[test]
    fn minimum_is_stable_and_a_saddle_is_not() {
        let r = Rosenbrock::new(2);
        let at_min = stability(&r, &[1.0, 1.0], 1e-10).unwrap();
        assert!(at_min.stable);
        // Rosenbrock's Hessian at (0, 1): [[2 − 400(y − 3x²), −400x], [−400x, 200]]
        // = [[−398, 0], [0, 200]]: one eigenvalue −398
        let s = stability(&r, &[0.0, 1.0], 1e-10).unwrap();
        assert!(!s.stable);
        assert_eq!(s.morse_index.map(|m| m.count), Some(1));
        assert_eq!(at_min.morse_index.map(|m| m.count), Some(0));
        let bound = s.negative_eigenvalue_bound.unwrap();
        assert!((398.0..2.0 * 398.0).contains(&bound), "{bound}");
    }

    #[test]
    fn the_bound_is_a_shift_that_factorised() {
        // H = [[0, 1], [1, 0]]: eigenvalues ±1, but max|H_ii| = 0, so the
        // test shift is tiny and doubling from it up to 1e6·max|H_ii| never
        // factorised; the last shift tried (≈ 2e-302) was reported as the
        // bound, claiming λ_min ≥ −2e-302. The bound must be a shift s
        // with H + sI positive definite: s > 1, and s ≤ 2 by doubling.
        let q = Quadratic {
            a: banded_csc(2, 1, |r, c| if r == c { 0.0 } else { 1.0 }),
            minimiser: vec![0.0, 0.0],
        };
        let s = stability(&q, &[0.0, 0.0], 1e-9).unwrap();
        assert!(!s.stable);
        let bound = s
            .negative_eigenvalue_bound
            .expect("a shift past 1 factorises");
        assert!(bound > 1.0 && bound <= 2.0, "{bound}");
    }
}

//! Compressible neo-Hookean membrane — the worked example of adding a
//! constitutive law (see the crate documentation, "Adding a constitutive
//! law"): this file plus one line in [`super::StretchingLaw::entry`].
//!
//! `W = (μ_sh/2)(tr C − 2 − 2 ln J) + (λ/2)(ln J)²`, `J = √det C`
//! (e.g. Bonet & Wood, *Nonlinear continuum mechanics for finite element
//! analysis*, §6.4.3, in 2D). It agrees with St Venant–Kirchhoff to second
//! order in the strain (same `λ`, `μ_sh`), so small-strain moduli are the
//! same; it stiffens under compression and `W → ∞` as `J → 0`.
//!
//! # Derivation of the small-strain limit
//!
//! With `C = I + 2E`: `tr C − 2 = 2 tr E` and
//! `ln det(I + 2E) = tr(2E) − ½ tr((2E)²) + O(E³)`, so
//! `ln J = tr E − tr(E²) + O(E³)` and
//! `W = μ_sh (tr E − tr E + tr(E²)) + (λ/2)(tr E)² + O(E³)
//!    = μ_sh tr(E²) + (λ/2)(tr E)² + O(E³)`,
//! to second order: the St Venant–Kirchhoff density.
//!
//! Domain: `J > 0`. A collapsed face (`J = 0`) has infinite energy; the
//! kernel then returns a non-finite value and minimisers stop on it.

use super::stvk::LameParams;
use super::{det_c, MembraneLaw};
use crate::ad::Scalar;
use crate::moduli::Moduli;

/// `W = (μ_sh/2)(tr C − 2 − 2 ln J) + (λ/2)(ln J)²`.
#[derive(Debug, Clone, Copy, Default)]
pub struct NeoHookean;

impl MembraneLaw for NeoHookean {
    type Params = LameParams;
    const NAME: &'static str = "neo-hookean";

    fn params(moduli: &Moduli) -> LameParams {
        LameParams::from_moduli(moduli)
    }

    fn energy_density<D: Scalar>(p: &LameParams, c: &[D; 3]) -> D {
        let ln_j = det_c(c).ln() * 0.5;
        (c[0] + c[2] - 2.0 - ln_j * 2.0) * (0.5 * p.shear) + ln_j * ln_j * (0.5 * p.lambda)
    }

    /// St Venant–Kirchhoff's to second order (module docs): `λ`, `μ_sh`.
    fn small_strain_lame(moduli: &Moduli) -> [f64; 2] {
        [moduli.lame_lambda, moduli.shear]
    }
}

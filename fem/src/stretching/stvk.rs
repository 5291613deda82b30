//! St Venant–Kirchhoff membrane: `W = (λ/2)(tr E)² + μ_sh tr(E²)`,
//! `E = (C − I)/2` the 2×2 Green strain in the face's rest frame.
//!
//! With the Seung–Nelson constants of the spring lattice,
//! `λ = μ_sh = √3k_l/4` (Poisson ratio 1/3), its small-strain limit is the
//! lattice's linear elasticity. Under pure dilatation `E = εI` with
//! `ε = (J − 1)/2` and `W = 2(λ + μ_sh) ε²`: exactly the area law with
//! `μ_s = λ + μ_sh`. Unlike the area law it charges shear.
//!
//! Domain: all `C`; not polyconvex (softens and loses stability under
//! strong compression, as St Venant–Kirchhoff does).

use super::MembraneLaw;
use crate::ad::Scalar;
use crate::moduli::Moduli;

/// Lamé parameters `(λ, μ_sh)` of the isotropic membrane laws.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LameParams {
    /// First Lamé constant `λ`, energy per area.
    pub lambda: f64,
    /// Shear modulus `μ_sh`, energy per area.
    pub shear: f64,
}

impl LameParams {
    pub fn from_moduli(m: &Moduli) -> Self {
        Self {
            lambda: m.lame_lambda,
            shear: m.shear,
        }
    }
}

/// `W = (λ/2)(tr E)² + μ_sh tr(E²)`.
#[derive(Debug, Clone, Copy, Default)]
pub struct StVenantKirchhoff;

impl MembraneLaw for StVenantKirchhoff {
    type Params = LameParams;
    const NAME: &'static str = "stvk";

    fn params(moduli: &Moduli) -> LameParams {
        LameParams::from_moduli(moduli)
    }

    fn energy_density<D: Scalar>(p: &LameParams, c: &[D; 3]) -> D {
        let e11 = (c[0] - 1.0) * 0.5;
        let e12 = c[1] * 0.5;
        let e22 = (c[2] - 1.0) * 0.5;
        let tr = e11 + e22;
        let tr_e2 = e11 * e11 + e12 * e12 * 2.0 + e22 * e22;
        tr * tr * (0.5 * p.lambda) + tr_e2 * p.shear
    }

    /// Exactly quadratic in `E`: its own `λ`, `μ_sh`.
    fn small_strain_lame(moduli: &Moduli) -> [f64; 2] {
        [moduli.lame_lambda, moduli.shear]
    }
}

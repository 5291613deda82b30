//! The SI's area law: `W = 2μ_s ε²`, `ε = (J − 1)/2`, `J = A/A0`
//! (SI eqs. areFunc01–areDens01, after Deserno).
//!
//! Energy of a face: `A0 · 2μ_s ε²`, per *reference* area `A0` (the SI's
//! linearised `∫ … dA`). Only area changes cost energy: shear is free,
//! which is why the SI finds this law softer than the lattice on a
//! twisted band. Under pure dilatation by `1 + e` (`J = (1 + e)²`,
//! `ε = e + e²/2`), with `μ_s = √3k_l/2`, `W = √3 k_l ε²`: the lattice's
//! `√3 k_l e²` to leading order in `e`.
//!
//! Small-strain limit: with `C = I + 2E`, `J = √det(I + 2E) = 1 + tr E +
//! O(E²)`, so `ε = tr E/2 + O(E²)` and `W = (μ_s/2)(tr E)² + O(E³)`: the
//! linear density `(λ/2)(tr E)² + μ_sh tr(E²)` with `λ = μ_s`, `μ_sh = 0`
//! (shear free).
//!
//! Domain: any `J ≥ 0`; the energy is finite even for a collapsed face.

use super::{det_c, MembraneLaw};
use crate::ad::Scalar;
use crate::moduli::Moduli;

/// Parameters of [`AreaLaw`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct AreaParams {
    /// Area (2D bulk) modulus `μ_s`, energy per area.
    pub area_modulus: f64,
}

/// `W = 2μ_s ((J − 1)/2)²`.
#[derive(Debug, Clone, Copy, Default)]
pub struct AreaLaw;

impl MembraneLaw for AreaLaw {
    type Params = AreaParams;
    const NAME: &'static str = "area";

    fn params(moduli: &Moduli) -> AreaParams {
        AreaParams {
            area_modulus: moduli.area,
        }
    }

    fn energy_density<D: Scalar>(p: &AreaParams, c: &[D; 3]) -> D {
        let eps = (det_c(c).sqrt() - 1.0) * 0.5;
        eps * eps * (2.0 * p.area_modulus)
    }

    /// `λ = μ_s`, `μ_sh = 0` (module docs).
    fn small_strain_lame(moduli: &Moduli) -> [f64; 2] {
        [moduli.area, 0.0]
    }
}

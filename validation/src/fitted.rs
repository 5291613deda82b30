//! The `fitted` moduli set: continuum moduli fitted to lattice probes.
//!
//! Filled by the validation harness's moduli fit (`checks::moduli`).

use latcon_fem::Moduli;

/// Fitted moduli for lattice constants `k_l`, `kθ`.
pub fn fitted_moduli(_k_l: f64, _k_theta: f64) -> Result<Moduli, String> {
    Err("moduli = fitted: the fitted set comes from the validation harness's moduli fit, which this build does not contain yet; use si, lattice-exact or explicit values".to_string())
}

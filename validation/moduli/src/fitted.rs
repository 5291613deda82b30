//! The `fitted` moduli set: continuum moduli fitted to lattice probes.
//!
//! Lives here: [`fitted_moduli`], which measures the moduli once per
//! process ([`crate::measure`]: the default probe set, unit lattice
//! constants, the lattice as generated) and scales the fitted coefficients
//! to the requested `k_l`, `kθ`: bending moduli are proportional to `kθ`,
//! membrane moduli to `k_l`.

use std::sync::OnceLock;

use latcon_fem::Moduli;

use crate::{measure, ModuliError, ModuliParams};

/// Fitted moduli per unit `kθ` (bending) and per unit `k_l` (membrane), or
/// why the fit failed.
fn unit_fit() -> &'static Result<Moduli, ModuliError> {
    static FIT: OnceLock<Result<Moduli, ModuliError>> = OnceLock::new();
    FIT.get_or_init(|| {
        let params = ModuliParams {
            k_l: 1.0,
            k_theta: 1.0,
            ..ModuliParams::default()
        };
        measure(&params, &|_| {}).map(|m| m.fitted)
    })
}

/// The `fitted` set for lattice constants `k_l` (springs) and `k_theta`
/// (angular springs).
pub fn fitted_moduli(k_l: f64, k_theta: f64) -> Result<Moduli, ModuliError> {
    let u = unit_fit().as_ref().map_err(ModuliError::Fitted)?;
    let m = Moduli {
        splay: u.splay * k_theta,
        saddle_splay: u.saddle_splay * k_theta,
        area: u.area * k_l,
        lame_lambda: u.lame_lambda * k_l,
        shear: u.shear * k_l,
    };
    if [m.splay, m.saddle_splay, m.area, m.lame_lambda, m.shear]
        .iter()
        .all(|v| v.is_finite())
    {
        Ok(m)
    } else {
        Err(ModuliError::NonFinite(m))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fitted_set_is_the_true_area_set_and_scales_with_the_lattice_constants() {
        let m = fitted_moduli(2.0, 0.01).unwrap();
        let s3 = 3f64.sqrt();
        // measured by the probes: μ = 3√3kθ/4, μ̄ = −√3kθ/2, λ = μ_sh = √3k_l/4
        assert!(
            (m.splay / (3.0 * s3 / 4.0 * 0.01) - 1.0).abs() < 1e-6,
            "{m:?}"
        );
        assert!(
            (m.saddle_splay / (-s3 / 2.0 * 0.01) - 1.0).abs() < 1e-6,
            "{m:?}"
        );
        assert!(
            (m.lame_lambda / (s3 / 4.0 * 2.0) - 1.0).abs() < 1e-6,
            "{m:?}"
        );
        assert!((m.shear / (s3 / 4.0 * 2.0) - 1.0).abs() < 1e-6, "{m:?}");
        assert!((m.area / (s3 / 2.0 * 2.0) - 1.0).abs() < 1e-6, "{m:?}");
    }
}

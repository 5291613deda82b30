//! The Skalak law with an area-dilation parameter `c = (K/G − 1)/2 ≠ 1`.
//!
//! Lives here: one closed-form test at finite isotropic stretch with
//! `K/G = 2` (`c = 1/2`). The crate's own Skalak tests use `K = 3G`, where
//! `c = 1` (issue 25 item 4: the cargo-mutants survivor
//! `fem/src/stretching/skalak.rs:49:9: replace
//! SkalakParams::dilation_parameter -> f64 with 1.0` was invisible there).
//!
//! Derivation: at isotropic stretch `s`, `I₁ = λ₁² + λ₂² − 2 = 2(s² − 1)`
//! and `I₂ = λ₁²λ₂² − 1 = s⁴ − 1`, so `I₁² + 2I₁ − 2I₂ = 2(s² − 1)²` and
//! `W = (G/4)(I₁² + 2I₁ − 2I₂ + c I₂²) = (G/4)(2(s² − 1)² + c(s⁴ − 1)²)`.

use latcon_fem::stretching::skalak::SkalakParams;
use latcon_fem::stretching::{MembraneLaw, Skalak};

#[test]
fn isotropic_stretch_with_area_modulus_twice_the_shear_modulus() {
    let (g, k) = (2.0, 4.0);
    let p = SkalakParams { shear: g, area: k };
    let c = 0.5 * (k / g - 1.0);
    assert_eq!(c, 0.5);
    assert_eq!(p.dilation_parameter(), c);
    for s in [0.8_f64, 1.05, 1.3] {
        let w: f64 = Skalak::energy_density(&p, &[s * s, 0.0, s * s]);
        let want = 0.25 * g * (2.0 * (s * s - 1.0).powi(2) + c * (s.powi(4) - 1.0).powi(2));
        assert!(
            (w / want - 1.0).abs() < 1e-12,
            "s = {s}: W = {w}, closed form {want}"
        );
    }
}

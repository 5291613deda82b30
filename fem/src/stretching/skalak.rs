//! Skalak membrane (the red-blood-cell law of Skalak, Tozeren, Zarda &
//! Chien 1973, *Biophys. J.* 13:245): this file plus one line in
//! [`super::StretchingLaw::entry`].
//!
//! With the strain invariants `I₁ = λ₁² + λ₂² − 2 = tr C − 2` and
//! `I₂ = λ₁²λ₂² − 1 = det C − 1`,
//!
//! `W = (G/4)(I₁² + 2I₁ − 2I₂ + c I₂²)`,
//!
//! with shear modulus `G` and area-dilation parameter `c`; the area
//! (bulk) modulus is `K = G(1 + 2c)` (e.g. Barthès-Biesel, Diaz & Dhenin
//! 2002, *J. Fluid Mech.* 460:211, eq. 2.6). The parameters are the two
//! moduli a user names: `G = μ_sh`, `K = λ + μ_sh`, so `c = (K/G − 1)/2`.
//!
//! # Derivation of the small-strain limit
//!
//! With `C = I + 2E`, exactly: `I₁ = 2 tr E` and `I₂ = det(I + 2E) − 1 =
//! 2 tr E + 4 det E`, so `I₁² + 2I₁ − 2I₂ = 4(tr E)² − 8 det E =
//! 4 tr(E²)` (in 2D, `(tr E)² − 2 det E = tr(E²)`) and
//! `W = G tr(E²) + (Gc/4)(2 tr E + 4 det E)²` — the form evaluated here (no
//! cancellation near the rest state). Since `c I₂² = 4c (tr E)² + O(E³)`:
//!
//! `W = G tr(E²) + G c (tr E)² + O(E³)`,
//!
//! the St Venant–Kirchhoff density with `μ_sh = G` and `λ = 2Gc = K − G`.
//! Unlike St Venant–Kirchhoff it stiffens under large area changes (the
//! `c I₂²` term) and, for `c > 0`, `W → ∞` as `det C → ∞`; it does not
//! bar `J → 0` (finite energy at a collapsed face).
//!
//! Domain: all `C`.

use super::MembraneLaw;
use crate::ad::Scalar;
use crate::moduli::Moduli;

/// Skalak parameters: shear modulus `G` and area modulus `K` (energies
/// per area).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SkalakParams {
    /// Shear modulus `G` (`μ_sh`).
    pub shear: f64,
    /// Area (bulk) modulus `K = G(1 + 2c)` (`λ + μ_sh`).
    pub area: f64,
}

impl SkalakParams {
    /// The area-dilation parameter `c = (K/G − 1)/2`.
    pub fn dilation_parameter(&self) -> f64 {
        0.5 * (self.area / self.shear - 1.0)
    }
}

/// `W = (G/4)(I₁² + 2I₁ − 2I₂ + c I₂²)`.
#[derive(Debug, Clone, Copy, Default)]
pub struct Skalak;

impl MembraneLaw for Skalak {
    type Params = SkalakParams;
    const NAME: &'static str = "skalak";

    fn params(moduli: &Moduli) -> SkalakParams {
        SkalakParams {
            shear: moduli.shear,
            area: moduli.bulk(),
        }
    }

    fn energy_density<D: Scalar>(p: &SkalakParams, c: &[D; 3]) -> D {
        // through the Green strain, exactly (module docs): I₁² + 2I₁ − 2I₂
        // = 4 tr(E²) and I₂ = 2 tr E + 4 det E, without the cancellation of
        // the invariants' form near the rest state
        let e11 = (c[0] - 1.0) * 0.5;
        let e12 = c[1] * 0.5;
        let e22 = (c[2] - 1.0) * 0.5;
        let tr_e2 = e11 * e11 + e12 * e12 * 2.0 + e22 * e22;
        let i2 = (e11 + e22) * 2.0 + (e11 * e22 - e12 * e12) * 4.0;
        tr_e2 * p.shear + i2 * i2 * (0.25 * p.shear * p.dilation_parameter())
    }

    /// `μ_sh = G`, `λ = 2Gc = K − G` (module docs), with `G = μ_sh` and
    /// `K = λ + μ_sh` of the moduli.
    fn small_strain_lame(moduli: &Moduli) -> [f64; 2] {
        let (g, k) = (moduli.shear, moduli.bulk());
        [k - g, g]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stretching::second_piola_kirchhoff;
    use crate::stretching::stvk::{LameParams, StVenantKirchhoff};

    /// `C = I + 2E` of the Green strain `E = ε·[e11, e12, e22]`.
    fn c_of(eps: f64, e: [f64; 3]) -> [f64; 3] {
        [
            1.0 + 2.0 * eps * e[0],
            2.0 * eps * e[1],
            1.0 + 2.0 * eps * e[2],
        ]
    }

    #[test]
    fn small_strain_limit_is_st_venant_kirchhoff_with_its_lame_constants() {
        // moduli with λ ≠ μ_sh, so a swap of the two would show
        let m = Moduli {
            splay: 1.0,
            saddle_splay: -0.5,
            area: 3.0,
            lame_lambda: 2.0,
            shear: 1.0,
        };
        let sk = Skalak::params(&m);
        assert_eq!((sk.shear, sk.area), (1.0, 3.0));
        assert!((sk.dilation_parameter() - 1.0).abs() < 1e-15);
        let lame = LameParams::from_moduli(&m);
        for e in [
            [1.0, 0.0, 0.0],
            [0.3, 0.7, -0.2],
            [1.0, 0.0, 1.0],
            [0.0, 1.0, 0.0],
        ] {
            // the densities agree to O(ε³): their ratio − 1 falls like ε
            let dev = |eps: f64| {
                let c = c_of(eps, e);
                let w: f64 = Skalak::energy_density(&sk, &c);
                let v: f64 = StVenantKirchhoff::energy_density(&lame, &c);
                (w / v - 1.0).abs()
            };
            let (d1, d2) = (dev(1e-3), dev(5e-4));
            assert!(d1 < 1e-2, "{e:?}: {d1}");
            if e[1] == 0.0 && e[2] == 0.0 {
                // uniaxial Green strain: I₁ = I₂ = 2ε, both laws are exactly
                // ε²(G + Gc) (no cubic term): equal to round-off
                assert!(d1 < 1e-12 && d2 < 1e-12, "{e:?}: {d1} {d2}");
            } else {
                // the difference is (Gc/4)(16 tr E det E + 16 det² E): cubic,
                // relative order 1 — unless tr E = 0 (pure shear), quartic
                let derived = if e[0] + e[2] == 0.0 { 2.0 } else { 1.0 };
                let order = (d1 / d2).ln() / 2f64.ln();
                assert!((order - derived).abs() < 0.05, "{e:?}: order {order}");
            }
            // and the stresses agree to first order
            let c = c_of(1e-6, e);
            let s_sk = second_piola_kirchhoff::<Skalak>(&sk, c);
            let s_sv = second_piola_kirchhoff::<StVenantKirchhoff>(&lame, c);
            for k in 0..3 {
                assert!(
                    (s_sk[k] - s_sv[k]).abs() < 1e-10,
                    "{e:?} {k}: {s_sk:?} {s_sv:?}"
                );
            }
        }
    }

    #[test]
    fn closed_forms_at_finite_strain() {
        let p = SkalakParams {
            shear: 2.0,
            area: 6.0,
        };
        // isotropic stretch λ₁ = λ₂ = s: I₁ = 2(s² − 1), I₂ = s⁴ − 1,
        // W = (G/4)(I₁² + 2I₁ − 2I₂ + c I₂²) = (G/4)(2(s² − 1)² + c (s⁴ − 1)²)
        let s: f64 = 1.3;
        let w: f64 = Skalak::energy_density(&p, &[s * s, 0.0, s * s]);
        let want = 0.5 * (2.0 * (s * s - 1.0).powi(2) + 1.0 * (s.powi(4) - 1.0).powi(2));
        approx::assert_relative_eq!(w, want, max_relative = 1e-13);
        // area-preserving stretch λ₁ = 1/λ₂ = s: I₂ = 0, W = (G/4)(I₁² + 2I₁)
        let w: f64 = Skalak::energy_density(&p, &[s * s, 0.0, 1.0 / (s * s)]);
        let i1 = s * s + 1.0 / (s * s) - 2.0;
        approx::assert_relative_eq!(w, 0.5 * (i1 * i1 + 2.0 * i1), max_relative = 1e-13);
        // rest state: no energy
        let w0: f64 = Skalak::energy_density(&p, &[1.0, 0.0, 1.0]);
        assert_eq!(w0, 0.0);
    }
}

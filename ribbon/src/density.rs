//! The ribbon's energy densities per unit length, as functions of the
//! centreline's normal curvature `κ`, geodesic torsion `τ` and ruling
//! parameter `η` (docs/design.md §11, the manual (docs/) "The inextensible ribbon").
//!
//! Lives here: the corrected Sadowsky density [`corrected_sadowsky`]
//! (Freddi, Hornung, Mora & Paroni 2016), the classical one
//! [`classical_sadowsky`] (kept for the tests that show why it is not used),
//! the regularised ruling parameter [`ruling_parameter`] and Wunderlich's
//! width factor [`width_factor`] with its regularisation.
//!
//! Energies: `E_S = (D w/2) ∫ Q̄(κ, τ) ds` and
//! `E_W = (D w/2) ∫ Q̄(κ, τ) F(w η'/2) ds`, `F(x) = atanh(x)/x`.

use latcon::dual::Scalar;

/// The corrected (well-posed) Sadowsky density
/// `Q̄(κ, τ) = (κ² + τ²)²/κ²` where `|κ| ≥ |τ|`, `4τ²` where `|τ| > |κ|`.
///
/// Where `|κ| ≥ |τ|` it is the classical density `κ²(1 + η²)²`, `η = τ/κ`;
/// where the twist dominates it stays finite as `κ → 0` (the classical one
/// diverges like `τ⁴/κ²`). Both branches equal `4κ²` on `|κ| = |τ|` and
/// their `κ`-derivatives vanish there, so `Q̄` is C¹ (its Hessian jumps
/// across the switching lines). Homogeneous of degree 2, `Q̄(0, 0) = 0`.
pub fn corrected_sadowsky<D: Scalar>(kappa: D, tau: D) -> D {
    if kappa.re().abs() >= tau.re().abs() && kappa.re() != 0.0 {
        let s = kappa * kappa + tau * tau;
        s * s / (kappa * kappa)
    } else {
        tau * tau * 4.0
    }
}

/// The classical Sadowsky density `(κ² + τ²)²/κ²` (infinite at `κ = 0`,
/// `τ ≠ 0`). Not used by the model; the tests show a Möbius centreline's
/// inflection makes it blow up, which the corrected one does not.
pub fn classical_sadowsky(kappa: f64, tau: f64) -> f64 {
    let s = kappa * kappa + tau * tau;
    s * s / (kappa * kappa)
}

/// The ruling parameter `η` (the rulings are `d − η t`; `η = τ/κ` on a
/// rectifying developable), regularised where the twist dominates: the
/// default switch `c = 1` ([`DEFAULT_RULING_SWITCH`]) of
/// [`regularised_ruling_parameter`], where the corrected density switches
/// to its twist branch.
pub fn ruling_parameter<D: Scalar>(kappa: D, tau: D) -> D {
    regularised_ruling_parameter(kappa, tau, DEFAULT_RULING_SWITCH)
}

/// The default `c` of [`regularised_ruling_parameter`] (scene key
/// `ribbon.ruling_switch`): `|τ| = |κ|`, the corrected density's switch.
pub const DEFAULT_RULING_SWITCH: f64 = 1.0;

/// The ruling parameter regularised beyond `|τ| = c|κ|` (`c > 0`).
///
/// `η = τ/κ` where `|τ| ≤ c|κ|`; beyond, `η = 2c² r − c⁴ r³` with
/// `r = κ/τ ∈ (−1/c, 1/c)`: the odd cubic that meets `1/r` with equal value
/// (`±c`) and slope (`−c²`) at `r = ±1/c`, so `η` is C¹ in `(κ, τ)` away
/// from the origin, bounded (`|η| ≤ (4√6/9) c ≈ 1.089 c` there) and passes
/// through 0 where `κ` changes sign (a Möbius centreline must: its normal
/// flips). At `κ = τ = 0` (a flat piece) `η = 0`. As `c → ∞` it tends to
/// `τ/κ` wherever `κ ≠ 0` (docs: "The inextensible ribbon" measures the
/// energy along that limit).
pub fn regularised_ruling_parameter<D: Scalar>(kappa: D, tau: D, switch: f64) -> D {
    let (k, t) = (kappa.re().abs(), tau.re().abs());
    if t <= switch * k && k != 0.0 {
        tau / kappa
    } else if t != 0.0 {
        let r = kappa / tau;
        let c2 = switch * switch;
        r * (2.0 * c2) - r * r * r * (c2 * c2)
    } else {
        D::from(0.0)
    }
}

/// Where [`width_factor`] stops being `atanh(x)/x` and continues by its
/// second-order Taylor polynomial.
pub const WIDTH_FACTOR_CAP: f64 = 0.9;

/// Below this `|x|` the width factor is evaluated from its series.
const SERIES_BELOW: f64 = 0.05;

/// Wunderlich's width factor `F(x) = atanh(x)/x = (1/2x) ln((1 + x)/(1 − x))`,
/// `x = w η'/2`, regularised:
///
/// * `|x| < 0.05`: the series `Σ_{n≤5} x^{2n}/(2n + 1)` (the removable
///   singularity at `x = 0`, where `F → 1`; truncation `< 2e-17`);
/// * `|x| > 0.9`: `F(x_c) + F'(x_c) u + F''(x_c) u²/2`, `u = |x| − x_c`:
///   at `|x| = 1` the edge of regression reaches the strip's edge and
///   `F → ∞`; the C² quadratic continuation keeps the energy finite and
///   convex in `x` there (a documented cap, not Wunderlich's functional).
///
/// Even in `x`, `F ≥ 1`, so `E_W ≥ E_S`.
pub fn width_factor<D: Scalar>(x: D) -> D {
    let ax = if x.re() < 0.0 { -x } else { x };
    let a = ax.re();
    if a < SERIES_BELOW {
        let x2 = x * x;
        // 1 + x²/3 + x⁴/5 + x⁶/7 + x⁸/9 + x¹⁰/11, Horner
        let mut f = D::from(1.0 / 11.0);
        for c in [1.0 / 9.0, 1.0 / 7.0, 1.0 / 5.0, 1.0 / 3.0, 1.0] {
            f = f * x2 + c;
        }
        f
    } else if a <= WIDTH_FACTOR_CAP {
        ((ax + 1.0) / (-ax + 1.0)).ln() / (ax * 2.0)
    } else {
        let (f, f1, f2) = width_factor_derivatives(WIDTH_FACTOR_CAP);
        let u = ax - WIDTH_FACTOR_CAP;
        u * u * (0.5 * f2) + u * f1 + f
    }
}

/// `F`, `F'`, `F''` of `F(x) = atanh(x)/x` at `0 < x < 1`, in closed form:
/// with `A = atanh x`, `A' = 1/(1 − x²)`, `A'' = 2x/(1 − x²)²`:
/// `F' = A'/x − A/x²`, `F'' = A''/x − 2A'/x² + 2A/x³`.
pub fn width_factor_derivatives(x: f64) -> (f64, f64, f64) {
    let a = x.atanh();
    let a1 = 1.0 / (1.0 - x * x);
    let a2 = 2.0 * x * a1 * a1;
    (
        a / x,
        a1 / x - a / (x * x),
        a2 / x - 2.0 * a1 / (x * x) + 2.0 * a / (x * x * x),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::Dual2_64;

    fn second(f: impl Fn(Dual2_64) -> Dual2_64, x: f64) -> (f64, f64, f64) {
        let r = f(Dual2_64::from_re(x).derivative());
        (r.re, r.v1, r.v2)
    }

    /// On the switching line `|κ| = |τ|` both branches give `4κ²` and the
    /// `κ`-derivative of the classical branch, `4(κ²+τ²)/κ − 2(κ²+τ²)²/κ³`,
    /// is `8τ − 8τ = 0` there, equal to the twist branch's (which has no
    /// κ): the density is C¹. Catches a corrected branch `2τ²` (or any
    /// factor other than 4), which would jump.
    #[test]
    fn corrected_density_is_continuous_and_c1_across_the_switch() {
        for tau in [0.3f64, -1.7] {
            let k = tau.abs();
            let (below, d_below, _) = second(
                |kk| corrected_sadowsky(kk, Dual2_64::from(tau)),
                k * (1.0 - 1e-12),
            );
            let (above, d_above, _) = second(
                |kk| corrected_sadowsky(kk, Dual2_64::from(tau)),
                k * (1.0 + 1e-12),
            );
            assert!((below - 4.0 * tau * tau).abs() < 1e-10);
            assert!((above - 4.0 * tau * tau).abs() < 1e-10);
            assert!(
                d_below.abs() < 1e-9 && d_above.abs() < 1e-9,
                "{d_below} {d_above}"
            );
        }
        // classical where the curvature dominates; finite at an inflection
        assert_eq!(corrected_sadowsky(2.0, 1.0), classical_sadowsky(2.0, 1.0));
        assert_eq!(corrected_sadowsky(0.0, 0.5), 1.0);
        assert!(classical_sadowsky(0.0, 0.5).is_infinite());
    }

    /// The ruling parameter is C¹ across `|κ| = |τ|` (value ±1, slope in κ
    /// `−1/τ` on both sides) and zero at an inflection with twist.
    #[test]
    fn ruling_parameter_is_c1_across_the_switch() {
        let tau = 0.8;
        for k in [tau, -tau] {
            let (a, da, _) = second(
                |kk| ruling_parameter(kk, Dual2_64::from(tau)),
                k * (1.0 + 1e-10),
            );
            let (b, db, _) = second(
                |kk| ruling_parameter(kk, Dual2_64::from(tau)),
                k * (1.0 - 1e-10),
            );
            assert!((a - b).abs() < 1e-9 && (a - tau / k).abs() < 1e-9);
            assert!(
                (da - db).abs() < 1e-8 && (da + 1.0 / tau).abs() < 1e-8,
                "{da} {db}"
            );
        }
        assert_eq!(ruling_parameter(0.0, 0.8), 0.0);
        assert_eq!(ruling_parameter(0.0, 0.0), 0.0);
    }

    /// With switch `c`, `η = τ/κ` up to `|τ/κ| = c` and the cubic meets it
    /// there with equal value `±c` and slope in κ `−c²/τ`, bounded by
    /// `(4√6/9) c`. Catches a cubic not rescaled with `c` (`2r − r³`: a jump
    /// from `c` to `2/c − 1/c³`).
    #[test]
    fn regularised_ruling_parameter_is_c1_at_any_switch() {
        let tau = 0.8;
        for c in [2.0, 7.5] {
            for k in [tau / c, -tau / c] {
                let f = |kk| regularised_ruling_parameter(kk, Dual2_64::from(tau), c);
                let (a, da, _) = second(f, k * (1.0 + 1e-10));
                let (b, db, _) = second(f, k * (1.0 - 1e-10));
                assert!((a - b).abs() < 1e-8 * c && (a - tau / k).abs() < 1e-8 * c);
                assert!(
                    (da - db).abs() < 1e-7 * c * c && (da + c * c / tau).abs() < 1e-7 * c * c,
                    "c = {c}: {da} {db}"
                );
            }
            let peak = (0..=1000)
                .map(|i| {
                    let kk = tau / c * i as f64 / 1000.0;
                    regularised_ruling_parameter(kk, tau, c).abs()
                })
                .fold(0.0, f64::max);
            assert!((peak / c - 4.0 * 6f64.sqrt() / 9.0).abs() < 1e-5, "{peak}");
            assert_eq!(regularised_ruling_parameter(0.3, 0.5, c), 0.5 / 0.3);
        }
    }

    /// `F` equals `atanh(x)/x` (closed form) on both sides of the series
    /// switch, tends to 1 at 0 with `F'' (0) = 2/3` (series `1 + x²/3`), and
    /// is C² at the cap. Catches a series missing its `x²/3` term and a cap
    /// that jumps.
    #[test]
    fn width_factor_matches_atanh_over_x_and_is_c2_at_the_cap() {
        for x in [1e-3, 0.0499, 0.0501, 0.3, -0.6, 0.89] {
            let f: f64 = width_factor(x);
            let exact = f64::atanh(x) / x;
            assert!((f - exact).abs() < 1e-14 * exact, "x = {x}: {f} vs {exact}");
        }
        let (f0, d0, dd0) = second(width_factor, 0.0);
        assert_eq!((f0, d0), (1.0, 0.0));
        assert!((dd0 - 2.0 / 3.0).abs() < 1e-15);
        let c = WIDTH_FACTOR_CAP;
        let (fa, da, dda) = second(width_factor, c * (1.0 - 1e-12));
        let (fb, db, ddb) = second(width_factor, c * (1.0 + 1e-12));
        assert!((fa - fb).abs() < 1e-9 && (da - db).abs() < 1e-8 && (dda - ddb).abs() < 1e-6);
        let (fe, de, dde) = width_factor_derivatives(c);
        assert!((fa - fe).abs() < 1e-9 && (da - de).abs() < 1e-8 && (dda - dde).abs() < 1e-6);
        assert!(width_factor(5.0f64).is_finite());
    }
}

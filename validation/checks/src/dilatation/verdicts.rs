//! The dilatation check's verdicts: the measured `μ̃_s(n, ε)` against the
//! closed forms, the large-`n` limit and the SI's printed values.

use latcon::SQRT3;

use super::{DilatationParams, RelaxedCase, UniformCase};
use crate::{CheckResult, ToleranceKind};

pub(super) fn results(
    p: &DilatationParams,
    uniform: &[UniformCase],
    relaxed: &[RelaxedCase],
    large_n_fit: &[(String, [f64; 2])],
    esred03: f64,
) -> Vec<CheckResult> {
    use ToleranceKind::{Absolute, Relative};
    let mut out = Vec::new();
    for shape in ["triangle", "rhombus"] {
        let cases: Vec<&UniformCase> = uniform.iter().filter(|c| c.shape == shape).collect();
        let worst =
            |f: &dyn Fn(&UniformCase) -> f64| cases.iter().map(|c| f(c)).fold(0.0, f64::max);
        let (formula, springs) = if shape == "triangle" {
            ("(√3/2)(1 + 1/n)", "3n(n+1)/2 springs on n²√3r0²/4")
        } else {
            ("(√3/2)(1 + 2/(3n))", "3n² + 2n springs on n²√3r0²/2")
        };
        out.push(
            CheckResult::compare(
                format!("dilatation.{shape}-closed-form"),
                format!("{shape} patches: μ̃_s(n, ε) = {formula}, ε = (r−r0)/r0"),
                format!("uniform dilatation, {springs} (SI eq. lammps_mu_s_nd)"),
                0.0,
                worst(&|c| (c.mu_tilde / c.closed_form - 1.0).abs()),
                1e-12,
                Absolute,
            )
            .with_note(format!(
                "largest relative deviation over n ≤ {} and ε ∈ ±{{1, 0.5, 0.1, 0.01}}·{}",
                p.max_side, p.max_strain
            )),
        );
        out.push(CheckResult::compare(
            format!("dilatation.{shape}-closed-form-area-strain"),
            format!("{shape} patches: μ̃_s = {formula}/(1 + e/2)², ε = (J−1)/2"),
            "same energies, area-law strain ε = (J−1)/2 = e + e²/2 (SI eq. areFunc01)",
            0.0,
            worst(&|c| (c.mu_tilde_area_strain / c.closed_form_area_strain - 1.0).abs()),
            1e-12,
            Absolute,
        )
        .restating(
            format!("dilatation.{shape}-closed-form"),
            "μ̃_A/closed_A = μ̃/closed: the same energies over closed forms that differ by the same factor (1 + e/2)², so the same ratio",
        ));
        if let Some((_, [a, b])) = large_n_fit.iter().find(|(s, _)| s == shape) {
            out.push(
                CheckResult::compare(
                    format!("dilatation.{shape}-large-n"),
                    format!("{shape} patches: large-n limit of μ̃_s"),
                    "SI eq. k_l_mu_s and Fig. numValBulk01(b): μ̃_s → √3/2",
                    0.5 * SQRT3,
                    *a,
                    1e-12,
                    Relative,
                )
                .restating(
                    format!("dilatation.{shape}-closed-form"),
                    "the n → ∞ limit of the closed form that row verifies at every n",
                )
                .with_note(format!(
                    "fit a + b/n over n ≥ 14: b = {b:.12} (closed form {:.12})",
                    if shape == "triangle" {
                        0.5 * SQRT3
                    } else {
                        SQRT3 / 3.0
                    }
                )),
            );
        }
        let at = |n: usize| {
            cases
                .iter()
                .find(|c| c.side == n && c.strain == p.max_strain)
                .map(|c| c.mu_tilde)
        };
        if let (Some(m14), Some(mmax)) =
            (at(14), at(p.sizes(p.max_side).last().copied().unwrap_or(1)))
        {
            out.push(
                CheckResult::informational(
                    format!("dilatation.{shape}-14-vs-largest"),
                    format!("{shape}: μ̃_s(14) / μ̃_s(n_max) − 1"),
                    "SI sec. numVal: \"little difference between results obtained for the 14×14 lattice and for the 112×112 lattice\"",
                    0.0,
                    m14 / mmax - 1.0,
                )
                .with_note(format!(
                    "μ̃_s(14) = {m14:.6}, μ̃_s({}) = {mmax:.6}; μ̃_s(14) is {:.2}% above √3/2",
                    p.sizes(p.max_side).last().unwrap(),
                    100.0 * (m14 / (0.5 * SQRT3) - 1.0)
                )),
            );
        }
    }
    if let Some(c) = uniform
        .iter()
        .find(|c| c.shape == "triangle" && c.side == 1 && c.strain == p.max_strain)
    {
        out.push(
            CheckResult::compare(
                "dilatation.isolated-triangle",
                "n = 1 (isolated triangle): μ̃_s",
                "SI eq. k_l_mu_s_1 and Fig. numValBulk01(b): μ̃_s1 = √3",
                SQRT3,
                c.mu_tilde,
                1e-12,
                Relative,
            )
            .restating(
                "moduli.area-isolated-triangle",
                "the same isolated triangle under the same dilatation (there by the moduli probe)",
            ),
        );
    }
    if !relaxed.is_empty() {
        let worst = relaxed
            .iter()
            .map(|c| c.max_displacement)
            .fold(0.0, f64::max);
        let converged = relaxed
            .iter()
            .filter(|c| c.stop.starts_with("converged"))
            .count();
        out.push(
            CheckResult::compare(
                "dilatation.relaxed-is-uniform",
                "Relaxed interior: max displacement from the uniform state (units r0)",
                "uniform dilatation is the equilibrium of the prescribed-boundary problem",
                0.0,
                worst,
                1e-8,
                Absolute,
            )
            .with_note(format!(
                "{} runs (triangles and rhombi, n ≤ {}, e ∈ {{±{}, {:.4}}}), in-plane, from a 0.01 r0 \
                 perturbation; {converged} converged on |∇E| ≤ {:e}",
                relaxed.len(),
                p.relaxed_max_side,
                p.max_strain,
                0.1 * p.max_strain,
                p.gradient_tolerance
            )),
        );
        // (|E_relaxed/E_uniform − 1| is in the runs' data: an energy excess
        // is second order in the displacement, so it adds no check)
    }
    out.push(
        CheckResult::si_value(
            "dilatation.esred03-si",
            "E_s / (k_l N_UC r0² (A/A0 − 1)²), SI value",
            "SI eq. ESred_03: E_s = (k_l N_UC r0²/12)(A/A0 − 1)², from eq. linElast_approx tr(εI) = 3ε",
            1.0 / 12.0,
            esred03,
            1e-6,
            Relative,
        )
        .with_note("In 2D tr I = 2: tr(εI) = 2ε ≈ J − 1, so ε = (J − 1)/2 (as in eq. areFunc01)."),
    );
    out.push(CheckResult::compare(
        "dilatation.esred03",
        "E_s / (k_l N_UC r0² (A/A0 − 1)²), 2D trace",
        "eq. ESred_02 with ε = (J − 1)/2: E_s = (3k_l N_UC r0²/16)(A/A0 − 1)²",
        3.0 / 16.0,
        esred03,
        1e-6,
        Relative,
    ));
    out
}

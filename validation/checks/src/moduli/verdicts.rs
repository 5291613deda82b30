//! The verdicts: the measured moduli against the SI's printed values and
//! the true-area expectations, and the isotropy checks.

use latcon::SQRT3;
use latcon_fem::{Moduli, ModuliSet};
use latcon_lattice::LatticeBending;

use super::{expected_moduli, ModuliParams, Probe, FIT_TOLERANCE};
use crate::fit::{constrained_least_squares, ConstrainedFit, Inequality};
use crate::{isotropy, CheckResult, ToleranceKind};

/// `λ + μ_sh` fitted to the membrane probes other than the dilatation
/// (`membrane[0]`), in units `k_l`; NaN if that fit fails.
fn bulk_without_dilatation(membrane: &[Probe]) -> f64 {
    let others = &membrane[1..];
    let a: Vec<Vec<f64>> = others.iter().map(|pr| pr.row.to_vec()).collect();
    let b: Vec<f64> = others.iter().map(|pr| pr.leading).collect();
    constrained_least_squares(
        &a,
        &b,
        &[
            Inequality::new("μ_sh > 0", vec![0.0, 1.0], 0.0),
            Inequality::new("λ + μ_sh > 0", vec![1.0, 1.0], 0.0),
        ],
    )
    .map_or(f64::NAN, |f| f.coefficients[0] + f.coefficients[1])
}

#[allow(clippy::too_many_arguments)]
pub(super) fn results(
    p: &ModuliParams,
    bending: &[Probe],
    membrane: &[Probe],
    bending_fit: &ConstrainedFit,
    membrane_fit: &ConstrainedFit,
    fitted: &Moduli,
    mu_s_r: f64,
    mu_s1: f64,
) -> Vec<CheckResult> {
    use ToleranceKind::{Absolute, Relative};
    let (kt, kl) = (p.k_theta, p.k_l);
    let si = ModuliSet::Si.moduli(kl, kt);
    let exact = expected_moduli(p.bending, kl, kt);
    let [mu_limit, mubar_limit] = p.bending.entry().continuum_limit;
    let mut out = vec![
        CheckResult::si_value(
            "moduli.splay-si",
            "Splay modulus μ, SI value",
            "SI eq. moduli01 (and main eq. splaymoduli): μ = 3√3kθ/2",
            si.splay,
            fitted.splay,
            FIT_TOLERANCE,
            Relative,
        )
        .with_note(
            "The SI's Riemann sum (eq. EBcurv03 → EBcurv04) gives each lattice point the area of one \
             triangle, √3r0²/4; a triangular lattice has two triangles per point, √3r0²/2.",
        ),
        CheckResult::compare(
            "moduli.splay",
            "Splay modulus μ, true area per point",
            "eq. moduli01 redone with √3r0²/2 per point (docs/design.md §6.1): μ = 3√3kθ/4",
            exact.splay,
            fitted.splay,
            FIT_TOLERANCE,
            Relative,
        ),
        CheckResult::si_value(
            "moduli.saddle-splay-si",
            "Saddle-splay modulus μ̄, SI value",
            "SI eq. moduli01: μ̄ = −√3kθ",
            si.saddle_splay,
            fitted.saddle_splay,
            FIT_TOLERANCE,
            Relative,
        )
        .with_note("Same area factor as μ."),
        CheckResult::si_value(
            "moduli.saddle-splay-main-text",
            "Saddle-splay modulus μ̄, main-text value",
            "main eq. splaymoduli: μ̄ = −2μ/3 = √3kθ (printed with a + sign)",
            SQRT3 * kt,
            fitted.saddle_splay,
            FIT_TOLERANCE,
            Relative,
        )
        .with_note("The main text drops the minus sign and has the SI's factor 2."),
        CheckResult::compare(
            "moduli.saddle-splay",
            "Saddle-splay modulus μ̄, true area per point",
            "eq. moduli01 redone with √3r0²/2 per point: μ̄ = −√3kθ/2",
            exact.saddle_splay,
            fitted.saddle_splay,
            FIT_TOLERANCE,
            Relative,
        ),
        CheckResult::compare(
            "moduli.saddle-splay-ratio",
            "Ratio μ̄/μ",
            "main eq. splaymoduli: μ̄ = −2μ/3 (unaffected by the area factor)",
            mubar_limit / mu_limit,
            fitted.saddle_splay / fitted.splay,
            FIT_TOLERANCE,
            Relative,
        )
        .restating(
            "moduli.saddle-splay",
            "μ̄/μ of moduli.saddle-splay's and moduli.splay's fitted values",
        ),
        CheckResult::compare(
            "moduli.bending-poisson",
            "Bending Poisson ratio ν = 1 + μ̄/μ",
            "SI after eq. flex: consistency with D(2H² − (1−ν)K) needs ν = 1/3",
            1.0 + mubar_limit / mu_limit,
            fitted.bending_poisson_ratio(),
            FIT_TOLERANCE,
            Relative,
        )
        .restating(
            "moduli.saddle-splay",
            "ν = 1 + μ̄/μ of moduli.saddle-splay's and moduli.splay's fitted values",
        ),
        CheckResult::compare(
            "moduli.bending-fit-residual",
            "Relative residual of the (μ, μ̄) fit",
            "2μH² + μ̄K describes every probe (cylinders at all φ, sphere, saddles at all φ)",
            0.0,
            bending_fit.relative_residual,
            FIT_TOLERANCE,
            Absolute,
        )
        .with_note(format!(
            "{} probes; constrained = unconstrained: μ {:.3e}, μ̄ {:.3e}; active constraints: {:?}",
            bending.len(),
            bending_fit.coefficients[0] - bending_fit.unconstrained[0],
            bending_fit.coefficients[1] - bending_fit.unconstrained[1],
            bending_fit.active
        )),
    ];
    let leading = |kind: &str, probes: &[Probe]| -> Vec<f64> {
        probes
            .iter()
            .filter(|p| p.kind == kind)
            .map(|p| p.leading)
            .collect()
    };
    out.push(
        isotropy(
            "moduli.cylinder-isotropy",
            "Spread of the cylinder coefficient over φ",
            "SI after eq. EL: the bending energy does not depend on the lattice orientation",
            &leading("cylinder", bending),
            FIT_TOLERANCE,
        )
        .with_note("(max − min)/mean of the leading coefficient c₂(φ) over the lattice angles."),
    );
    out.push(isotropy(
        "moduli.saddle-isotropy",
        "Spread of the saddle coefficient over φ",
        "isotropy of the K term",
        &leading("saddle", bending),
        FIT_TOLERANCE,
    ));
    let sphere = bending.iter().find(|p| p.kind == "sphere").expect("sphere");
    out.push(CheckResult::compare(
        "moduli.sphere-density",
        "Sphere: density · R²/kθ",
        "2μH² + μ̄K with the true-area moduli at H = 1/R, K = 1/R²: √3",
        2.0 * mu_limit + mubar_limit,
        sphere.leading,
        FIT_TOLERANCE,
        Relative,
    ));

    // membrane
    out.extend([
        CheckResult::compare(
            "moduli.area",
            "Area modulus μ_s, area law ε = (J−1)/2",
            "SI eq. k_l_mu_s: μ_s = √3k_l/2 (periodic lattice)",
            si.area,
            fitted.area,
            FIT_TOLERANCE,
            Relative,
        ),
        CheckResult::compare(
            "moduli.area-si-strain",
            "Area modulus μ_s, SI strain ε = (r−r0)/r0",
            "SI eqs. ESred_02, k_l_mu_s: μ_s = √3k_l/2",
            si.area,
            mu_s_r,
            FIT_TOLERANCE,
            Relative,
        ),
        CheckResult::compare(
            "moduli.area-isolated-triangle",
            "Area modulus μ_s1 of an isolated triangle",
            "SI eq. k_l_mu_s_1: μ_s1 = √3k_l",
            SQRT3 * kl,
            mu_s1,
            FIT_TOLERANCE,
            Relative,
        ),
        CheckResult::compare(
            "moduli.lame-lambda",
            "Lamé constant λ",
            "Seung & Nelson 1988: λ = √3k_l/4",
            si.lame_lambda,
            fitted.lame_lambda,
            FIT_TOLERANCE,
            Relative,
        ),
        CheckResult::compare(
            "moduli.shear",
            "Shear modulus μ_sh",
            "Seung & Nelson 1988: μ_sh = √3k_l/4",
            si.shear,
            fitted.shear,
            FIT_TOLERANCE,
            Relative,
        ),
        CheckResult::compare(
            "moduli.bulk",
            "Bulk modulus λ + μ_sh from shear and uniaxial probes vs dilatation measured directly",
            "linear isotropic elasticity: the dilatation density 2(λ + μ_sh)e² follows from the shear and uniaxial responses (SI eq. k_l_mu_s with Seung & Nelson: μ_s = λ + μ_sh)",
            0.5 * membrane[0].leading * kl,
            bulk_without_dilatation(membrane) * kl,
            FIT_TOLERANCE,
            Relative,
        )
        .with_note(
            "expected: the dilatation probe's own c₂/2; measured: λ + μ_sh fitted to the other membrane probes only \
             (the full fit contains the dilatation row, so comparing it with μ_s would be an identity)",
        ),
        CheckResult::compare(
            "moduli.membrane-poisson",
            "Membrane Poisson ratio λ/(λ + 2μ_sh)",
            "central-force triangular lattice: 1/3",
            1.0 / 3.0,
            fitted.membrane_poisson_ratio(),
            FIT_TOLERANCE,
            Relative,
        )
        .restating(
            "moduli.lame-lambda",
            "λ/(λ + 2μ_sh) of moduli.lame-lambda's and moduli.shear's fitted values",
        ),
        CheckResult::compare(
            "moduli.membrane-fit-residual",
            "Relative residual of the (λ, μ_sh) fit",
            "linear isotropic elasticity describes dilatation, shear and uniaxial stretch at every φ",
            0.0,
            membrane_fit.relative_residual,
            FIT_TOLERANCE,
            Absolute,
        )
        .with_note(format!(
            "{} probes; active constraints: {:?}",
            membrane.len(),
            membrane_fit.active
        )),
        isotropy(
            "moduli.shear-isotropy",
            "Spread of the shear coefficient over φ",
            "in-plane isotropy of the triangular lattice (SI objective II)",
            &leading("shear", membrane),
            FIT_TOLERANCE,
        ),
        isotropy(
            "moduli.uniaxial-isotropy",
            "Spread of the uniaxial coefficient over φ",
            "in-plane isotropy of the triangular lattice",
            &leading("uniaxial", membrane),
            FIT_TOLERANCE,
        ),
    ]);
    if p.bending != LatticeBending::Angular {
        // the SI's printed bending moduli, the ratio −2/3 and ν = 1/3 it
        // quotes are claims about the angular springs: another interaction
        // is compared with its own derived limit (the expected values
        // above), not with them
        out.retain(|r| {
            !matches!(
                r.id.as_str(),
                "moduli.splay-si" | "moduli.saddle-splay-si" | "moduli.saddle-splay-main-text"
            )
        });
        let name = p.bending.name();
        for r in out.iter_mut().filter(|r| {
            matches!(
                r.id.as_str(),
                "moduli.splay"
                    | "moduli.saddle-splay"
                    | "moduli.saddle-splay-ratio"
                    | "moduli.bending-poisson"
                    | "moduli.sphere-density"
            )
        }) {
            r.claim = format!(
                "the {name} interaction's continuum limit derived in its file: μ = {mu_limit:.6}kθ, μ̄ = {mubar_limit:.6}kθ"
            );
        }
    }
    out
}

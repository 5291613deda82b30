//! The measurement: every probe, the constrained fits of `(μ, μ̄)` and
//! `(λ, μ_sh)`, the moduli table and the chart series.

use std::time::Instant;

use latcon::mesh::{periodic_patch, single_triangle};
use latcon::SQRT3;

use crate::mutant::perturbed;
use latcon_fem::{Moduli, ModuliSet};
use latcon_lattice::LatticeBending;

use super::probes::{bending_probe, membrane_probe, rotated, signed_strains};
use super::verdicts::results;
use super::{expected_moduli, ModuliParams, ModuliResults, ModulusRow, MEMBRANE_POWERS};
use crate::checks::fit::{constrained_least_squares, leading_coefficients, Inequality};
use crate::checks::probe::LocalMap;
use crate::checks::{geometric, Series};

/// [`run_with`], with a failed fit (clarabel not solving the QP) as an
/// error naming the fit.
pub fn try_run_with(p: &ModuliParams) -> Result<ModuliResults, String> {
    let t0 = Instant::now();
    let mesh = perturbed(
        p.mutant,
        periodic_patch(p.side, p.spacing).expect("valid periodic patch"),
    );
    let curv = geometric(p.min_curvature, p.max_curvature, p.radii);
    let angles = p.lattice_angles();

    // --- bending probes -------------------------------------------------
    let mut bending = Vec::new();
    for &phi in &angles {
        bending.push(bending_probe(
            &mesh,
            p.bending,
            "cylinder",
            phi,
            &curv,
            |r| LocalMap::Cylinder {
                radius: r,
                angle: phi,
            },
            [0.5, 0.0],
        ));
    }
    bending.push(bending_probe(
        &mesh,
        p.bending,
        "sphere",
        0.0,
        &curv,
        |r| LocalMap::Sphere { radius: r },
        [2.0, 1.0],
    ));
    for &phi in &angles {
        bending.push(bending_probe(
            &mesh,
            p.bending,
            "saddle",
            phi,
            &curv,
            |r| LocalMap::Saddle {
                radius: r,
                angle: phi,
            },
            [0.0, -1.0],
        ));
    }
    let a: Vec<Vec<f64>> = bending.iter().map(|pr| pr.row.to_vec()).collect();
    let b: Vec<f64> = bending.iter().map(|pr| pr.leading).collect();
    let bending_fit = constrained_least_squares(
        &a,
        &b,
        &[
            Inequality::new("μ > 0", vec![1.0, 0.0], 0.0),
            Inequality::new("μ̄ < 0", vec![0.0, -1.0], 0.0),
            Inequality::new("μ̄ > −2μ", vec![2.0, 1.0], 0.0),
        ],
    )
    .map_err(|e| format!("the bending fit (μ, μ̄) over {} probes: {e}", bending.len()))?;

    // --- membrane probes ------------------------------------------------
    let strains = signed_strains(p);
    let mut membrane = vec![membrane_probe(
        &mesh,
        "dilatation",
        0.0,
        &strains,
        |e| [[1.0 + e, 0.0], [0.0, 1.0 + e]],
        [2.0, 2.0],
    )];
    for &phi in &angles {
        membrane.push(membrane_probe(
            &mesh,
            "shear",
            phi,
            &strains,
            |g| rotated([[1.0, g], [0.0, 1.0]], phi),
            [0.0, 0.5],
        ));
    }
    for &phi in &angles {
        membrane.push(membrane_probe(
            &mesh,
            "uniaxial",
            phi,
            &strains,
            |e| rotated([[1.0 + e, 0.0], [0.0, 1.0]], phi),
            [0.5, 1.0],
        ));
    }
    let a: Vec<Vec<f64>> = membrane.iter().map(|pr| pr.row.to_vec()).collect();
    let b: Vec<f64> = membrane.iter().map(|pr| pr.leading).collect();
    let membrane_fit = constrained_least_squares(
        &a,
        &b,
        &[
            Inequality::new("μ_sh > 0", vec![0.0, 1.0], 0.0),
            Inequality::new("λ + μ_sh > 0", vec![1.0, 1.0], 0.0),
        ],
    )
    .map_err(|e| {
        format!(
            "the membrane fit (λ, μ_sh) over {} probes: {e}",
            membrane.len()
        )
    })?;

    // area law, both strain measures, from the dilatation densities:
    // ε_r = (r − r0)/r0 = e, ε_J = (J − 1)/2 = e + e²/2.
    let dil = &membrane[0];
    let eps_j: Vec<f64> = strains.iter().map(|e| e + 0.5 * e * e).collect();
    let area_law_j = leading_coefficients(&eps_j, &dil.density, &MEMBRANE_POWERS);
    let mu_s_j = 0.5 * area_law_j.coefficient(2);
    let mu_s_r = 0.5 * dil.leading;

    // isolated triangle, SI eq. k_l_mu_s_1: density 2μ_s1 e²; its row
    // [4, 4] makes the lattice-exact prediction 4(λ + μ_sh) = 2√3 (twice
    // the periodic lattice's, no spring is shared)
    let tri = perturbed(
        p.mutant,
        single_triangle(p.spacing).expect("valid triangle"),
    );
    let triangle_probe = membrane_probe(
        &tri,
        "triangle-dilatation",
        0.0,
        &strains,
        |e| [[1.0 + e, 0.0], [0.0, 1.0 + e]],
        [4.0, 4.0],
    );
    let mu_s1 = 0.5 * triangle_probe.leading;

    let (kt, kl) = (p.k_theta, p.k_l);
    let si = ModuliSet::Si.moduli(kl, kt);
    let exact = expected_moduli(p.bending, kl, kt);
    // the SI's bending values are claims about the paper's angular springs
    let paper = p.bending == LatticeBending::Angular;
    let si_bending = |v: f64| if paper { v } else { f64::NAN };
    let mu = bending_fit.coefficients[0] * kt;
    let mubar = bending_fit.coefficients[1] * kt;
    let lambda = membrane_fit.coefficients[0] * kl;
    let shear = membrane_fit.coefficients[1] * kl;
    let fitted = Moduli {
        splay: mu,
        saddle_splay: mubar,
        area: mu_s_j * kl,
        lame_lambda: lambda,
        shear,
    };

    let row = |symbol: &str, name: &str, measured: f64, si: f64, ex: f64, src: &str, res: f64| {
        ModulusRow {
            symbol: symbol.into(),
            name: name.into(),
            measured,
            si,
            lattice_exact: ex,
            ratio_to_si: measured / si,
            si_source: src.into(),
            fit_residual: res,
        }
    };
    let table = vec![
        row(
            "μ",
            "splay",
            mu,
            si_bending(si.splay),
            exact.splay,
            if paper {
                "SI eq. moduli01: 3√3kθ/2"
            } else {
                "— (the SI's value is for the angular springs)"
            },
            bending_fit.relative_residual,
        ),
        row(
            "μ̄",
            "saddle splay",
            mubar,
            si_bending(si.saddle_splay),
            exact.saddle_splay,
            if paper {
                "SI eq. moduli01: −√3kθ"
            } else {
                "— (the SI's value is for the angular springs)"
            },
            bending_fit.relative_residual,
        ),
        row(
            "μ_s",
            "area modulus (ε = (J−1)/2)",
            mu_s_j * kl,
            si.area,
            exact.area,
            "SI eq. k_l_mu_s: √3k_l/2",
            area_law_j.max_relative_misfit,
        ),
        row(
            "μ_s",
            "area modulus (ε = (r−r0)/r0)",
            mu_s_r * kl,
            si.area,
            exact.area,
            "SI eq. k_l_mu_s: √3k_l/2",
            dil.fit_misfit,
        ),
        row(
            "μ_s1",
            "isolated-triangle area modulus",
            mu_s1 * kl,
            SQRT3 * kl,
            SQRT3 * kl,
            "SI eq. k_l_mu_s_1: √3k_l",
            triangle_probe.fit_misfit,
        ),
        row(
            "λ",
            "Lamé constant",
            lambda,
            si.lame_lambda,
            exact.lame_lambda,
            "Seung & Nelson 1988 (cited at SI eq. k_l_mu_s): √3k_l/4",
            membrane_fit.relative_residual,
        ),
        row(
            "μ_sh",
            "shear modulus",
            shear,
            si.shear,
            exact.shear,
            "Seung & Nelson 1988 (cited at SI eq. k_l_mu_s): √3k_l/4",
            membrane_fit.relative_residual,
        ),
    ];

    let results = results(
        p,
        &bending,
        &membrane,
        &bending_fit,
        &membrane_fit,
        &fitted,
        mu_s_r * kl,
        mu_s1 * kl,
    );
    let mut series = Vec::new();
    for pr in bending.iter().chain(&membrane).chain([&triangle_probe]) {
        let label = if pr.angle != 0.0 || matches!(pr.kind.as_str(), "cylinder" | "saddle") {
            format!("{} φ = {:.4}", pr.kind, pr.angle)
        } else {
            pr.kind.clone()
        };
        // density per amplitude², normalised by the lattice-exact c₂
        let y = pr
            .amplitude
            .iter()
            .zip(&pr.density)
            .map(|(x, d)| d / (x * x) / pr.predicted)
            .collect();
        series.push(Series::new(
            format!("moduli.{}-{:.4}", pr.kind, pr.angle),
            label,
            if matches!(pr.kind.as_str(), "cylinder" | "sphere" | "saddle") {
                "r0/R"
            } else {
                "strain"
            },
            "density / (lattice-exact c₂ · amplitude²)",
            pr.amplitude.clone(),
            y,
        ));
    }
    Ok(ModuliResults {
        params: p.clone(),
        bending_probes: bending,
        membrane_probes: membrane,
        triangle_probe,
        bending_fit,
        membrane_fit,
        table,
        fitted,
        results,
        series,
        wall_time: t0.elapsed().as_secs_f64(),
    })
}

//! The moduli check from the measurement (`latcon_moduli::measure`, and
//! `latcon_moduli::continuum` for the continuum model): the moduli table,
//! the verdicts and the chart series.

use crate::error::CheckError;
use std::time::Instant;

use latcon::SQRT3;
use latcon_fem::ModuliSet;
use latcon_lattice::LatticeBending;

use super::verdicts::results;
use super::{expected_moduli, ModuliParams, ModuliResults, ModulusRow};
use crate::Series;
use latcon_scene::mutant::{perturb_mesh, Mutant};

/// [`run_with`](super::run_with), with a failed fit (clarabel not solving
/// the QP) as an error naming the fit. `mutant`: the deliberately wrong
/// lattice to measure (`None`: the lattice as generated).
pub fn try_run_with(p: &ModuliParams, mutant: Option<Mutant>) -> Result<ModuliResults, CheckError> {
    let t0 = Instant::now();
    let m =
        latcon_moduli::measure(p, &|mesh| perturb_mesh(mutant, mesh)).map_err(|e| e.to_string())?;
    let latcon_moduli::ModuliMeasurement {
        bending_probes: bending,
        membrane_probes: membrane,
        triangle_probe,
        bending_fit,
        membrane_fit,
        area_law: area_law_j,
        area_modulus_bond_strain: mu_s_r,
        triangle_area_modulus: mu_s1,
        fitted,
    } = m;
    let (kt, kl) = (p.k_theta, p.k_l);
    let si = ModuliSet::Si.moduli(kl, kt);
    let exact = expected_moduli(p.bending, kl, kt);
    // the SI's bending values are claims about the paper's angular springs
    let paper = p.bending == LatticeBending::Angular;
    let si_bending = |v: f64| if paper { v } else { f64::NAN };
    let (mu, mubar, lambda, shear) = (
        fitted.splay,
        fitted.saddle_splay,
        fitted.lame_lambda,
        fitted.shear,
    );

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
            fitted.area,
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
            membrane[0].fit_misfit,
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

    let continuum = super::continuum::measure(p, mutant)?;
    let mut results = results(
        p,
        &bending,
        &membrane,
        &bending_fit,
        &membrane_fit,
        &fitted,
        mu_s_r * kl,
        mu_s1 * kl,
    );
    results.extend(super::continuum::results(&continuum));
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
        continuum,
        results,
        series,
        wall_time: t0.elapsed().as_secs_f64(),
    })
}

//! The measurement: every probe, the area law in both strain measures,
//! the constrained fits of `(μ, μ̄)` and `(λ, μ_sh)`, the `fitted` set.

use latcon::mesh::{periodic_patch, single_triangle, LatticeMesh};
use latcon_fem::Moduli;
use serde::Serialize;

use crate::error::ModuliError;
use crate::fit::{
    constrained_least_squares, leading_coefficients, ConstrainedFit, Inequality, PolynomialFit,
};
use crate::probe::LocalMap;
use crate::probes::{bending_probe, membrane_probe, rotated, signed_strains};
use crate::{geometric, ModuliParams, Probe, MEMBRANE_POWERS};

/// Everything the probes and fits measured.
#[derive(Debug, Clone, Serialize)]
pub struct ModuliMeasurement {
    pub bending_probes: Vec<Probe>,
    pub membrane_probes: Vec<Probe>,
    pub triangle_probe: Probe,
    /// `(μ, μ̄)/kθ`.
    pub bending_fit: ConstrainedFit,
    /// `(λ, μ_sh)/k_l`.
    pub membrane_fit: ConstrainedFit,
    /// The dilatation densities fitted in `ε = (J − 1)/2`: the area law
    /// `2μ_s ε²` with the area strain.
    pub area_law: PolynomialFit,
    /// `μ_s/k_l` of the area law with the SI's strain `ε = (r − r0)/r0`.
    pub area_modulus_bond_strain: f64,
    /// `μ_s1/k_l` of the isolated triangle (SI eq. `k_l_mu_s_1`).
    pub triangle_area_modulus: f64,
    /// The `fitted` moduli set (absolute, for `params.k_l`, `k_theta`):
    /// `μ, μ̄, λ, μ_sh` from the fits, `μ_s` from the area law with
    /// `ε = (J − 1)/2`.
    pub fitted: Moduli,
}

/// Measures the moduli with `p`'s sizes on the meshes it generates, each
/// passed through `perturb` first (the identity for the lattice as
/// generated; a caller measuring a deliberately changed lattice changes it
/// there). A fit clarabel does not solve is an error naming the fit.
pub fn measure(
    p: &ModuliParams,
    perturb: &dyn Fn(&mut LatticeMesh),
) -> Result<ModuliMeasurement, ModuliError> {
    let mut mesh = periodic_patch(p.side, p.spacing).expect("valid periodic patch");
    perturb(&mut mesh);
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
    .map_err(|e| ModuliError::BendingFit {
        probes: bending.len(),
        source: Box::new(e),
    })?;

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
    .map_err(|e| ModuliError::MembraneFit {
        probes: membrane.len(),
        source: Box::new(e),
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
    let mut tri = single_triangle(p.spacing).expect("valid triangle");
    perturb(&mut tri);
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
    let fitted = Moduli {
        splay: bending_fit.coefficients[0] * kt,
        saddle_splay: bending_fit.coefficients[1] * kt,
        area: mu_s_j * kl,
        lame_lambda: membrane_fit.coefficients[0] * kl,
        shear: membrane_fit.coefficients[1] * kl,
    };
    Ok(ModuliMeasurement {
        bending_probes: bending,
        membrane_probes: membrane,
        triangle_probe,
        bending_fit,
        membrane_fit,
        area_law: area_law_j,
        area_modulus_bond_strain: mu_s_r,
        triangle_area_modulus: mu_s1,
        fitted,
    })
}

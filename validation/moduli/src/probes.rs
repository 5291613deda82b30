//! The probes: lattice energy densities of prescribed deformations of a
//! periodic patch, and their leading coefficients in the amplitude.

use latcon::mesh::LatticeMesh;
use latcon_fem::ModuliSet;
use latcon_lattice::LatticeBending;

use crate::fit::leading_coefficients;
use crate::probe::{bending_sum, spring_sum, LocalMap};
use crate::{expected_moduli, geometric, ModuliParams, Probe, BENDING_POWERS, MEMBRANE_POWERS};

/// Bending energy density of `map` on `mesh` (for the angular springs
/// `kθ Σ ½(θ−π)² / A_ref`), in units `kθ/r0²` (so that its leading
/// coefficient in `r0/R` is dimensionless).
pub(crate) fn bending_density(mesh: &LatticeMesh, bending: LatticeBending, map: &LocalMap) -> f64 {
    bending_sum(mesh, bending, map) * mesh.spacing * mesh.spacing / mesh.reference_area()
}

/// Spring energy density `Σ ½(r−r0)² / A_ref` in units `k_l`.
pub(crate) fn spring_density(mesh: &LatticeMesh, map: &LocalMap) -> f64 {
    spring_sum(mesh, map) / mesh.reference_area()
}

/// `R(φ)ᵀ G R(φ)` for a 2×2 `G`.
pub(crate) fn rotated(g: [[f64; 2]; 2], phi: f64) -> [[f64; 2]; 2] {
    let (s, c) = phi.sin_cos();
    let r = [[c, -s], [s, c]];
    let mut gr = [[0.0; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            gr[i][j] = (0..2).map(|k| g[i][k] * r[k][j]).sum();
        }
    }
    let mut out = [[0.0; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            out[i][j] = (0..2).map(|k| r[k][i] * gr[k][j]).sum();
        }
    }
    out
}

pub(crate) fn bending_probe(
    mesh: &LatticeMesh,
    bending: LatticeBending,
    kind: &str,
    angle: f64,
    curvatures: &[f64],
    make: impl Fn(f64) -> LocalMap,
    row: [f64; 2],
) -> Probe {
    let r0 = mesh.spacing;
    let density: Vec<f64> = curvatures
        .iter()
        .map(|&x| bending_density(mesh, bending, &make(r0 / x)))
        .collect();
    let fit = leading_coefficients(curvatures, &density, &BENDING_POWERS);
    let exact = expected_moduli(bending, 1.0, 1.0);
    Probe {
        kind: kind.into(),
        angle,
        amplitude: curvatures.to_vec(),
        density,
        leading: fit.coefficient(2),
        next: fit.coefficient(4),
        fit_misfit: fit.max_relative_misfit,
        row,
        predicted: row[0] * exact.splay + row[1] * exact.saddle_splay,
    }
}

pub(crate) fn membrane_probe(
    mesh: &LatticeMesh,
    kind: &str,
    angle: f64,
    strains: &[f64],
    make: impl Fn(f64) -> [[f64; 2]; 2],
    row: [f64; 2],
) -> Probe {
    let density: Vec<f64> = strains
        .iter()
        .map(|&e| spring_density(mesh, &LocalMap::Affine { f: make(e) }))
        .collect();
    let fit = leading_coefficients(strains, &density, &MEMBRANE_POWERS);
    let exact = ModuliSet::LatticeExact.moduli(1.0, 1.0);
    Probe {
        kind: kind.into(),
        angle,
        amplitude: strains.to_vec(),
        density,
        leading: fit.coefficient(2),
        next: fit.coefficient(3),
        fit_misfit: fit.max_relative_misfit,
        row,
        predicted: row[0] * exact.lame_lambda + row[1] * exact.shear,
    }
}

/// Strain magnitudes `max/10 ..= max`, each with both signs.
pub fn signed_strains(p: &ModuliParams) -> Vec<f64> {
    let mags = geometric(p.max_strain / 10.0, p.max_strain, p.strains);
    mags.iter().flat_map(|&e| [-e, e]).collect()
}

//! The continuum model through the lattice's probes: the same prescribed
//! deformations ([`LocalMap`]: cylinders and saddles at lattice angle `φ`,
//! spheres; dilatation, simple shear and uniaxial stretch at `φ`) applied
//! to the continuum energy (`latcon-fem`) of every registered bending
//! discretisation × every registered membrane law, the same polynomial
//! fits in the amplitude, and `(μ, μ̄)`, `(λ, μ_sh)` fitted from the
//! leading coefficients — to be compared with the moduli the model was
//! built with ([`ContinuumProbes::expected`]).
//!
//! Lives here: [`measure_continuum`] (every discretisation × law),
//! [`measure_model`] (one model), [`model_sum`] (a model's energy with
//! every stencil mapped from its own reference points), [`probe_moduli`]
//! (the moduli the probed models are built with), [`PATCH_SIDES`] and
//! [`CONTINUUM_TOLERANCE`] (with where it comes from).
//!
//! # Which mesh, and why the bulk density is exact
//!
//! The continuum terms are built on a mesh (`ContinuumModel::build`); the
//! lattice's periodic patch would need every stencil unwrapped across the
//! seam, and a shape-operator stencil (a face and the three vertices
//! across its edges) reaches `√3 r0` from its first vertex, more than half
//! the period of a side-3 patch. The probes therefore use open rhombi of
//! sides `n − 1, n, n + 1` ([`PATCH_SIDES`]) and the *second difference*
//! of their energies. Every stencil of every term is evaluated at its own
//! reference points mapped by the probe's map centred at the stencil's
//! centroid ([`model_sum`], as `crate::probe::bending_sum` does for the
//! lattice), so under a homogeneous map (cylinder, affine) or a recentred
//! one (sphere, saddle) a stencil's energy depends only on its shape: its
//! *type* (interior; along one of the four edges; at one of the four
//! corners, however far into the patch the term's stencils reach). The
//! number of interior stencils of a side-`n` rhombus is quadratic in `n`,
//! of each edge type linear, of each corner type constant, once `n` is
//! larger than the stencils' reach; so `E(n) = a n² + b n + c` exactly, and
//! `E(n+1) − 2E(n) + E(n−1) = 2a` is the energy of the interior stencils
//! alone per `2 ×` the area of a rhombus cell (the rest areas' second
//! difference, `√3 r0²`). Boundary stencils, the `K` term's boundary
//! treatment and the free edges' missing hinges cancel, whatever the
//! discretisation: no stencil is classified by hand, so a newly
//! registered discretisation is probed without a line here. That the third
//! difference vanishes (the construction's test) is checked in `tests`.
//!
//! Uniform membrane strain is exact per face (`C` is the same on every
//! face), so the membrane densities are the law's `W(C)`; the bending
//! probes' maps strain the faces only at `O((r0/R)²)`, which enters the
//! density at `O((r0/R)⁴)` and is absorbed by the fit's `x⁴` term.
//!
//! # Units
//!
//! Densities are absolute: bending probes store `(E/A) r0²` (an energy, so
//! that `c₂ = row · (μ, μ̄)`), membrane probes `E/A` (`c₂ = row · (λ,
//! μ_sh)`); the rows are the lattice probes' rows.

use latcon::energy::Order;
use latcon::geometry::triangle_area_2d;
use latcon::mesh::{rhombus, LatticeMesh};
use latcon::SQRT3;
use latcon_fem::{
    BendingDiscretisation, ContinuumModel, ContinuumSpec, FemError, Moduli, ModuliSet,
    StretchingLaw,
};
use serde::Serialize;

use crate::error::ModuliError;
use crate::fit::{leading_coefficients, least_squares, residual_norm};
use crate::probe::LocalMap;
use crate::probes::{rotated, signed_strains};
use crate::{geometric, ModuliParams, Probe, BENDING_POWERS, MEMBRANE_POWERS};

/// Sides `n − 1, n, n + 1` of the three rhombi whose second difference is
/// the bulk density. The third difference of every probe map's energy
/// vanishes to round-off from side 2 on for both registered
/// discretisations (measured: `tests`, which fail for a discretisation
/// whose stencils reach further); side 3 leaves one of margin.
pub const PATCH_SIDES: [usize; 3] = [3, 4, 5];

/// Relative tolerance on every continuum modulus, and where it comes from.
///
/// * **Membrane.** Uniform strain is exact per face, so the density is the
///   law's `W(C)`, a function of the strain whose Taylor series the fit
///   `c₂e² + … + c₆e⁶` truncates after `e⁶`: at `|e| ≤ 10⁻²` the first
///   omitted term moves `c₂` by `~(10⁻²)⁵` relative — for St Venant–
///   Kirchhoff (a polynomial of degree 4 in `e`) not at all. What is left
///   is round-off: the vertex discretisation's angle defects `2π − Σθ` are
///   `~1e-16 · 2π` per vertex on the flat state, `~1e-10` of the smallest
///   membrane densities. Measured (`tests`): ≤ 1e-9 (vertex), ≤ 2e-11
///   (shape operator).
/// * **Bending.** Both discretisations are consistent on the equilateral
///   lattice at leading order (`fem/src/bending/shape_operator.rs`,
///   "Consistency"; the cotangent Laplacian and the angle defect on
///   valence-6 stencils), so their density is `(2μH² + μ̄K)(1 + O(x²))`
///   with `x = r0/R`: the discretisation error is second order in the mesh
///   size over the radius (measured order 2 in `tests`), and the fit
///   `c₂x² + c₄x⁴ + c₆x⁶` over `x ∈ [0.02, 0.1]` extrapolates it away; what
///   is left is the first omitted term, `~x⁶` relative to `c₂` at `x ≤ 0.1`
///   (`≲ 1e-6` for coefficients of order one), and the round-off of the
///   second difference amplified by the extrapolation
///   (`crate::fit::extrapolation_gain`). Measured (`tests`): `μ̄` of the
///   shape operator 2.6e-9 (quick sizes) and 9.1e-9 (default), everything
///   else ≤ 4.2e-9; the order of the discretisation error in `x` is 2.
///
/// The lattice check's fit tolerance is the same number for the same
/// reason (`latcon-checks`' `FIT_TOLERANCE`); a wrong modulus is off by
/// percent (the mutants: 5 %, a sign, a swap).
pub const CONTINUUM_TOLERANCE: f64 = 1e-6;

/// The moduli the probed models are built with (a `user` set), for lattice
/// constants `k_l`, `kθ`: the true-area bending moduli `μ = 3√3kθ/4`,
/// `μ̄ = −√3kθ/2` and area modulus `μ_s = √3k_l/2`, with Lamé constants
/// `λ = √3k_l/4`, `μ_sh = 3√3k_l/8` chosen so that no two membrane values
/// coincide: `λ ≠ μ_sh` (a law swapping them is seen), `μ_sh ≠ μ_s` and
/// `λ + μ_sh = 5√3k_l/8 ≠ μ_s` (a law reading the area modulus for the
/// shear or bulk modulus is seen). The lattice-exact set has `λ = μ_sh`
/// and `μ_s = λ + μ_sh`, which would hide those.
pub fn probe_moduli(k_l: f64, k_theta: f64) -> Moduli {
    Moduli {
        splay: 0.75 * SQRT3 * k_theta,
        saddle_splay: -0.5 * SQRT3 * k_theta,
        area: 0.5 * SQRT3 * k_l,
        lame_lambda: 0.25 * SQRT3 * k_l,
        shear: 0.375 * SQRT3 * k_l,
    }
}

/// `(μ, μ̄)` and the small-strain `(λ, μ_sh)` of a continuum model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ProbedModuli {
    pub splay: f64,
    pub saddle_splay: f64,
    pub lame_lambda: f64,
    pub shear: f64,
}

/// The probes of one continuum model (one discretisation, one law).
#[derive(Debug, Clone, Serialize)]
pub struct ContinuumProbes {
    pub bending: BendingDiscretisation,
    pub stretching: StretchingLaw,
    /// The moduli the model declares (its spec's set).
    pub declared: Moduli,
    /// What the probes must measure: `μ`, `μ̄` of `declared`, and the law's
    /// small-strain `[λ, μ_sh]` of `declared`
    /// (`StretchingLaw::small_strain_lame`).
    pub expected: ProbedModuli,
    /// The least-squares fits of the leading coefficients.
    pub measured: ProbedModuli,
    pub bending_probes: Vec<Probe>,
    pub membrane_probes: Vec<Probe>,
    /// `‖A c − b‖/‖b‖` of the `(μ, μ̄)` and `(λ, μ_sh)` fits.
    pub bending_fit_residual: f64,
    pub membrane_fit_residual: f64,
}

/// Builds the model probed on a mesh from a spec: the true model is
/// `ContinuumModel::build`; a caller probing a deliberately wrong one
/// (`ContinuumModel::build_with_weights` with other weights) passes it here.
pub type ModelBuilder<'a> =
    dyn Fn(&LatticeMesh, &ContinuumSpec) -> Result<ContinuumModel, FemError> + 'a;

/// The spec of the probed model of `bending` × `law`: [`probe_moduli`] as
/// a `user` set, the default boundary treatment.
pub fn probe_spec(
    p: &ModuliParams,
    bending: BendingDiscretisation,
    law: StretchingLaw,
) -> ContinuumSpec {
    ContinuumSpec::new(
        ModuliSet::User(probe_moduli(p.k_l, p.k_theta)),
        p.k_l,
        p.k_theta,
    )
    .with_bending(Some(bending))
    .with_stretching(Some(law))
}

/// [`measure_model`] for every registered discretisation × every
/// registered law (registry order, discretisation major).
pub fn measure_continuum(
    p: &ModuliParams,
    build: &ModelBuilder,
) -> Result<Vec<ContinuumProbes>, ModuliError> {
    let mut out = Vec::new();
    for b in BendingDiscretisation::ALL {
        for law in StretchingLaw::ALL {
            out.push(measure_model(p, &probe_spec(p, b, law), build)?);
        }
    }
    Ok(out)
}

/// `Σ_terms w_t Σ_s e_s` of `model` (built on `mesh`): every stencil's
/// reference points mapped by `map` centred at their centroid, `e_s` the
/// term's kernel there (`Term::local`), `w_t` the term's weight.
pub fn model_sum(model: &ContinuumModel, mesh: &LatticeMesh, map: &LocalMap) -> f64 {
    let mut x = Vec::new();
    let mut total = 0.0;
    for wt in model.energy().terms() {
        let term = wt.term.as_ref();
        let mut sum = 0.0;
        for s in 0..term.n_stencils() {
            let st = term.stencil(s);
            let n = st.len() as f64;
            let c = st.iter().fold([0.0, 0.0], |a, &v| {
                let p = mesh.reference[v];
                [a[0] + p[0] / n, a[1] + p[1] / n]
            });
            x.clear();
            x.extend(st.iter().flat_map(|&v| map.map(c, mesh.reference[v])));
            sum += term.local(s, &x, Order::Value, &mut [], &mut []);
        }
        total += wt.weight * sum;
    }
    total
}

/// The three rhombi of [`PATCH_SIDES`] with the model built on each.
struct Patches {
    meshes: Vec<LatticeMesh>,
    models: Vec<ContinuumModel>,
    /// Second difference of the rest areas.
    area: f64,
}

impl Patches {
    fn new(p: &ModuliParams, spec: &ContinuumSpec, build: &ModelBuilder) -> Result<Self, FemError> {
        let meshes: Vec<LatticeMesh> = PATCH_SIDES
            .iter()
            .map(|&n| rhombus(n, p.spacing).expect("valid rhombus"))
            .collect();
        let models = meshes
            .iter()
            .map(|m| build(m, spec))
            .collect::<Result<Vec<_>, _>>()?;
        let a: Vec<f64> = meshes
            .iter()
            .map(|m| m.rest.face_reference.iter().map(triangle_area_2d).sum())
            .collect();
        Ok(Self {
            meshes,
            models,
            area: a[0] - 2.0 * a[1] + a[2],
        })
    }

    /// The bulk energy density of `map`: second difference of the energies
    /// over that of the areas.
    fn density(&self, map: &LocalMap) -> f64 {
        let e: Vec<f64> = self
            .models
            .iter()
            .zip(&self.meshes)
            .map(|(model, mesh)| model_sum(model, mesh, map))
            .collect();
        (e[0] - 2.0 * e[1] + e[2]) / self.area
    }
}

fn probe(
    kind: &str,
    angle: f64,
    amplitude: &[f64],
    density: Vec<f64>,
    powers: &[i32],
    row: [f64; 2],
    expected: [f64; 2],
) -> Probe {
    let fit = leading_coefficients(amplitude, &density, powers);
    Probe {
        kind: kind.into(),
        angle,
        amplitude: amplitude.to_vec(),
        density,
        leading: fit.coefficient(2),
        next: fit.coefficient(powers[1]),
        fit_misfit: fit.max_relative_misfit,
        row,
        predicted: row[0] * expected[0] + row[1] * expected[1],
    }
}

/// `(coefficients, ‖A c − b‖/‖b‖)` of the unconstrained fit of the probes'
/// leading coefficients to their rows (no sign constraints: a wrong model
/// is measured as it is).
fn fit_rows(probes: &[Probe]) -> ([f64; 2], f64) {
    let a: Vec<Vec<f64>> = probes.iter().map(|pr| pr.row.to_vec()).collect();
    let b: Vec<f64> = probes.iter().map(|pr| pr.leading).collect();
    let c = least_squares(&a, &b);
    let norm = b.iter().map(|v| v * v).sum::<f64>().sqrt();
    ([c[0], c[1]], residual_norm(&a, &b, &c) / norm)
}

/// The probes of the model `build` makes of `spec` (which names one
/// discretisation and one law), with `p`'s angles, radii and strains.
pub fn measure_model(
    p: &ModuliParams,
    spec: &ContinuumSpec,
    build: &ModelBuilder,
) -> Result<ContinuumProbes, ModuliError> {
    let (Some(bending), Some(law)) = (spec.bending, spec.stretching) else {
        panic!("the continuum probes need a model with bending and stretching");
    };
    let patches = Patches::new(p, spec, build).map_err(ModuliError::ContinuumModel)?;
    let declared = spec.moduli.moduli(spec.k_l, spec.k_theta);
    let [lambda, shear] = law.small_strain_lame(&declared);
    let expected = ProbedModuli {
        splay: declared.splay,
        saddle_splay: declared.saddle_splay,
        lame_lambda: lambda,
        shear,
    };
    let r0 = p.spacing;
    let angles = p.lattice_angles();
    let curv = geometric(p.min_curvature, p.max_curvature, p.radii);
    let bending_expected = [expected.splay, expected.saddle_splay];
    let bend = |kind: &str, phi: f64, make: &dyn Fn(f64) -> LocalMap, row| {
        let d = curv
            .iter()
            .map(|&x| patches.density(&make(r0 / x)) * r0 * r0)
            .collect();
        probe(kind, phi, &curv, d, &BENDING_POWERS, row, bending_expected)
    };
    let mut bending_probes = Vec::new();
    for &phi in &angles {
        let make = |radius| LocalMap::Cylinder { radius, angle: phi };
        bending_probes.push(bend("cylinder", phi, &make, [0.5, 0.0]));
    }
    let sphere = |radius| LocalMap::Sphere { radius };
    bending_probes.push(bend("sphere", 0.0, &sphere, [2.0, 1.0]));
    for &phi in &angles {
        let make = |radius| LocalMap::Saddle { radius, angle: phi };
        bending_probes.push(bend("saddle", phi, &make, [0.0, -1.0]));
    }

    let strains = signed_strains(p);
    let membrane_expected = [expected.lame_lambda, expected.shear];
    let stretch = |kind: &str, phi: f64, make: &dyn Fn(f64) -> [[f64; 2]; 2], row| {
        let d = strains
            .iter()
            .map(|&e| patches.density(&LocalMap::Affine { f: make(e) }))
            .collect();
        probe(
            kind,
            phi,
            &strains,
            d,
            &MEMBRANE_POWERS,
            row,
            membrane_expected,
        )
    };
    let mut membrane_probes = vec![stretch(
        "dilatation",
        0.0,
        &|e| [[1.0 + e, 0.0], [0.0, 1.0 + e]],
        [2.0, 2.0],
    )];
    for &phi in &angles {
        let make = |g| rotated([[1.0, g], [0.0, 1.0]], phi);
        membrane_probes.push(stretch("shear", phi, &make, [0.0, 0.5]));
    }
    for &phi in &angles {
        let make = |e| rotated([[1.0 + e, 0.0], [0.0, 1.0]], phi);
        membrane_probes.push(stretch("uniaxial", phi, &make, [0.5, 1.0]));
    }

    let ([mu, mubar], bending_fit_residual) = fit_rows(&bending_probes);
    let ([lambda, shear], membrane_fit_residual) = fit_rows(&membrane_probes);
    Ok(ContinuumProbes {
        bending,
        stretching: law,
        declared,
        expected,
        measured: ProbedModuli {
            splay: mu,
            saddle_splay: mubar,
            lame_lambda: lambda,
            shear,
        },
        bending_probes,
        membrane_probes,
        bending_fit_residual,
        membrane_fit_residual,
    })
}

#[cfg(test)]
mod tests;

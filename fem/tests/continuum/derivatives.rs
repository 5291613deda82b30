//! Finite-difference checks of every kernel (value → gradient,
//! gradient → Hessian) with the shared `latcon::energy::testing` helpers,
//! at random states, the flat state, across the Möbius seam, on random
//! meshes and on meshes scaled by 1e-3 and 1e3.

use latcon::energy::testing::{check_energy, check_stencil};
use latcon::energy::Term;
use latcon::mesh::{mobius, rhombus, triangle_patch, LatticeMesh, TriMesh};
use latcon_fem::bending::shape_operator::{ShapeOperatorGaussianTerm, ShapeOperatorMeanTerm};
use latcon_fem::bending::vertex::{VertexGaussianCurvatureTerm, VertexMeanCurvatureTerm};
use latcon_fem::{
    BendingDiscretisation, ContinuumModel, ContinuumSpec, GaussianBoundary, ModuliSet,
    StretchingLaw,
};

use super::support::*;

/// Relative tolerance on finite-difference errors: central differences at
/// the best of six steps agree to ~1e-9 on these kernels; 1e-6 still
/// catches any wrong term (a missing factor or sign is an O(1) error).
const TOL: f64 = 1e-6;

/// Every bending term on `mesh` (both discretisations, both K boundary
/// treatments).
fn bending_terms(mesh: &TriMesh) -> Vec<Box<dyn Term>> {
    vec![
        Box::new(VertexMeanCurvatureTerm::new(mesh).unwrap()),
        Box::new(VertexGaussianCurvatureTerm::new(mesh, GaussianBoundary::Interior).unwrap()),
        Box::new(
            VertexGaussianCurvatureTerm::new(mesh, GaussianBoundary::WithBoundaryDefect).unwrap(),
        ),
        Box::new(ShapeOperatorMeanTerm::new(mesh)),
        Box::new(ShapeOperatorGaussianTerm::new(mesh)),
    ]
}

/// Every registered membrane law on `lm`, with lattice-exact moduli.
fn membrane_terms(lm: &LatticeMesh) -> Vec<Box<dyn Term>> {
    let m = ModuliSet::LatticeExact.moduli(1.0, 1.0);
    StretchingLaw::ALL
        .iter()
        .map(|law| law.build(&lm.mesh, &lm.rest.face_reference, &m).unwrap())
        .collect()
}

/// Worst finite-difference errors of `term` over all its stencils at `x`.
///
/// Each stencil's error is relative to its own derivative norm, or to
/// 1e-3 of the largest norm over the term's stencils where its own is
/// smaller (stencils whose derivatives vanish by symmetry, e.g. `H = 0` at
/// the boundary of a symmetric embedding, would otherwise compare rounding
/// noise with zero). `floor` is added to every norm (flat states, where a
/// term's gradient vanishes identically).
fn check_term(term: &dyn Term, x: &[f64], scale: f64, floor: f64) -> (f64, f64) {
    let reports: Vec<_> = (0..term.n_stencils())
        .map(|s| {
            let local: Vec<f64> = term
                .stencil(s)
                .iter()
                .flat_map(|&v| [x[3 * v], x[3 * v + 1], x[3 * v + 2]])
                .collect();
            check_stencil(term, s, &local, scale, 1e-300)
        })
        .collect();
    let gmax = reports.iter().map(|r| r.gradient_norm).fold(0.0, f64::max);
    let hmax = reports.iter().map(|r| r.hessian_norm).fold(0.0, f64::max);
    let mut worst = (0.0f64, 0.0f64);
    for (s, r) in reports.iter().enumerate() {
        // value only, with gradient, with Hessian: the same value to
        // round-off (a wrong value-only path is an O(1) difference)
        assert!(
            r.value_spread <= 1e-13 * r.value.abs() + 1e-30,
            "{} stencil {s}: the value depends on the order asked: {:e} of {:e}",
            term.name(),
            r.value_spread,
            r.value
        );
        assert!(
            r.hessian_asymmetry <= 1e-12 * hmax,
            "{} stencil {s}: asymmetric Hessian {:e}",
            term.name(),
            r.hessian_asymmetry
        );
        let eg = r.gradient_error * r.gradient_norm / (r.gradient_norm.max(1e-3 * gmax) + floor);
        let eh = r.hessian_error * r.hessian_norm / (r.hessian_norm.max(1e-3 * hmax) + floor);
        worst.0 = worst.0.max(eg);
        worst.1 = worst.1.max(eh);
    }
    worst
}

fn assert_terms(terms: &[Box<dyn Term>], x: &[f64], scale: f64, floor: f64, what: &str) {
    for t in terms {
        let (eg, eh) = check_term(t.as_ref(), x, scale, floor);
        println!(
            "{what}: {:<24} gradient {eg:.2e} hessian {eh:.2e}",
            t.name()
        );
        assert!(eg < TOL, "{what}: {} gradient error {eg:e}", t.name());
        assert!(eh < TOL, "{what}: {} Hessian error {eh:e}", t.name());
    }
}

#[test]
fn kernels_at_random_states_of_a_mobius_band() {
    let lm = mobius(4, 9, 1.0).unwrap();
    let w = lm.grid.unwrap().width;
    let x = perturb(&mobius_embedding(&lm, 2.0 * w), 0.15, 1);
    assert_terms(&bending_terms(&lm.mesh), &x, 1.0, 1e-8, "random mobius");
    assert_terms(&membrane_terms(&lm), &x, 1.0, 1e-8, "random mobius");
}

#[test]
fn kernels_across_the_mobius_seam_on_a_smooth_embedding() {
    // mobius(4, 9): every stencil within two columns of the seam mixes
    // vertices of rows j and m − j; all stencils are checked.
    let lm = mobius(4, 9, 0.3).unwrap();
    let w = lm.grid.unwrap().width;
    let x = mobius_embedding(&lm, 2.0 * w);
    assert_terms(&bending_terms(&lm.mesh), &x, 0.3, 1e-8, "mobius seam");
    assert_terms(&membrane_terms(&lm), &x, 0.3, 1e-8, "mobius seam");
}

#[test]
fn kernels_at_the_flat_state() {
    // hinges flat (dihedral 0), every H = 0; in-plane perturbation so the
    // membrane is strained and the angles are not all 60°.
    let lm = rhombus(4, 1.0).unwrap();
    let flat: Vec<f64> = lm.flat_positions().concat();
    let mut x = perturb(&flat, 0.1, 2);
    for v in 0..lm.n_vertices() {
        x[3 * v + 2] = 0.0;
    }
    for state in [&flat, &x] {
        // floor: the gradient of H², K terms vanishes identically when flat
        assert_terms(&bending_terms(&lm.mesh), state, 1.0, 1e-3, "flat");
        assert_terms(&membrane_terms(&lm), state, 1.0, 1e-3, "flat");
    }
}

#[test]
fn kernels_on_random_meshes() {
    // a closed irregular mesh (perturbed icosphere: valences 5 and 6,
    // obtuse triangles) and a crumpled triangle patch with random heights
    let (mesh, x) = icosphere(1, 1.0);
    let x = perturb(&x, 0.08, 3);
    assert_terms(&bending_terms(&mesh), &x, 0.5, 1e-8, "random icosphere");
    let lm = triangle_patch(5, 1.0).unwrap();
    let x = perturb(&lm.flat_positions().concat(), 0.3, 4);
    assert_terms(&bending_terms(&lm.mesh), &x, 1.0, 1e-8, "random patch");
    assert_terms(&membrane_terms(&lm), &x, 1.0, 1e-8, "random patch");
}

#[test]
fn kernels_on_scaled_meshes() {
    for scale in [1e-3, 1e3] {
        let lm = mobius(4, 9, scale).unwrap();
        let w = lm.grid.unwrap().width;
        let x = perturb(&mobius_embedding(&lm, 2.0 * w), 0.1 * scale, 5);
        let what = format!("scale {scale:e}");
        // H² and K are scale-invariant, membrane energies scale as area:
        // the relative errors must be as good as at scale 1
        assert_terms(&bending_terms(&lm.mesh), &x, scale, 1e-8, &what);
        assert_terms(&membrane_terms(&lm), &x, scale, 1e-8 * scale * scale, &what);
    }
}

#[test]
fn assembled_models_match_finite_differences() {
    let lm = mobius(4, 9, 1.0).unwrap();
    let w = lm.grid.unwrap().width;
    let x = perturb(&mobius_embedding(&lm, 2.0 * w), 0.1, 6);
    for bending in BendingDiscretisation::ALL {
        for law in StretchingLaw::ALL {
            let spec = ContinuumSpec::new(ModuliSet::Si, 1.0, 0.1)
                .with_bending(Some(bending))
                .with_stretching(Some(law));
            let model = ContinuumModel::build(&lm, &spec).unwrap();
            let r = check_energy(model.energy(), &x, 1.0, 1e-8);
            println!(
                "assembled {} + {}: gradient {:.2e} hessian {:.2e}",
                bending.name(),
                law.name(),
                r.gradient_error,
                r.hessian_error
            );
            assert!(r.gradient_error < TOL && r.hessian_error < TOL);
            assert!(r.hessian_asymmetry <= 1e-12 * r.hessian_norm);
        }
    }
}

#[test]
fn gauss_bonnet_term_with_boundary_defects_is_constant() {
    // with boundary defects the K term is 2πχ = 0 on a Möbius band, for
    // any embedding, with zero gradient
    let lm = mobius(4, 9, 1.0).unwrap();
    let w = lm.grid.unwrap().width;
    let x = perturb(&mobius_embedding(&lm, 2.0 * w), 0.2, 7);
    let term =
        VertexGaussianCurvatureTerm::new(&lm.mesh, GaussianBoundary::WithBoundaryDefect).unwrap();
    let e = latcon::energy::Energy::new(lm.n_vertices()).with_term(1.0, Box::new(term));
    let mut g = vec![0.0; x.len()];
    let v = e.value_gradient(&x, &mut g);
    assert!(v.abs() < 1e-12, "Σ defects = {v:e}");
    assert!(max_abs(&g) < 1e-12, "gradient {:e}", max_abs(&g));
}

//! Orientation invariance: reversing the vertex order of random faces of a
//! Möbius band changes no energy, gradient or Hessian entry beyond
//! rounding (1e-13 relative to the largest entry).

use latcon::energy::HessianOptions;
use latcon::mesh::mobius;
use latcon_fem::{
    BendingDiscretisation, ContinuumModel, ContinuumSpec, GaussianBoundary, ModuliSet,
    StretchingLaw,
};
use rand::Rng;

use super::support::*;

#[test]
fn energies_are_invariant_under_flipping_faces_of_a_mobius_band() {
    let lm = mobius(6, 15, 1.0).unwrap();
    let w = lm.grid.unwrap().width;
    let x = perturb(&mobius_embedding(&lm, 2.0 * w), 0.1, 11);
    let mut r = rng(12);
    let flip: Vec<bool> = (0..lm.mesh.n_faces()).map(|_| r.gen_bool(0.5)).collect();
    assert!(flip.iter().filter(|&&f| f).count() > lm.mesh.n_faces() / 4);
    let flipped = flip_faces(&lm, &flip);
    assert_eq!(flipped.mesh.n_edges(), lm.mesh.n_edges());
    for bending in BendingDiscretisation::ALL {
        for law in StretchingLaw::ALL {
            for gb in [
                GaussianBoundary::Interior,
                GaussianBoundary::WithBoundaryDefect,
            ] {
                let spec = ContinuumSpec::new(ModuliSet::LatticeExact, 1.0, 0.05)
                    .with_bending(Some(bending))
                    .with_stretching(Some(law))
                    .with_gaussian_boundary(gb);
                let a = ContinuumModel::build(&lm, &spec).unwrap();
                let b = ContinuumModel::build(&flipped, &spec).unwrap();
                let mut ga = vec![0.0; x.len()];
                let mut gb_ = vec![0.0; x.len()];
                let (ea, ha) =
                    a.energy()
                        .value_gradient_hessian(&x, &mut ga, HessianOptions::default());
                let (eb, hb) =
                    b.energy()
                        .value_gradient_hessian(&x, &mut gb_, HessianOptions::default());
                let what = format!("{} + {} ({gb:?})", bending.name(), law.name());
                // per term too: the H² and K parts separately
                for (ta, tb) in a
                    .energy()
                    .term_values(&x)
                    .iter()
                    .zip(b.energy().term_values(&x))
                {
                    assert_eq!(ta.name, tb.name);
                    let scale = ta.value.abs().max(1e-300);
                    assert!(
                        (ta.value - tb.value).abs() <= 1e-13 * scale.max(ea.abs()),
                        "{what}: term {} {} vs {}",
                        ta.name,
                        ta.value,
                        tb.value
                    );
                }
                assert!(
                    (ea - eb).abs() <= 1e-13 * ea.abs(),
                    "{what}: energy {ea} vs {eb}"
                );
                let gmax = max_abs(&ga);
                let dg = ga
                    .iter()
                    .zip(&gb_)
                    .map(|(p, q)| (p - q).abs())
                    .fold(0.0, f64::max);
                assert!(
                    dg <= 1e-13 * gmax,
                    "{what}: gradient differs by {dg:e} (max {gmax:e})"
                );
                let hmax = max_abs(&ha.values);
                let n = x.len();
                let mut dh: f64 = 0.0;
                for c in 0..n {
                    for p in ha.col_ptr[c]..ha.col_ptr[c + 1] {
                        dh = dh.max((ha.values[p] - hb.get(ha.row(p), c)).abs());
                    }
                    for p in hb.col_ptr[c]..hb.col_ptr[c + 1] {
                        dh = dh.max((hb.values[p] - ha.get(hb.row(p), c)).abs());
                    }
                }
                assert!(
                    dh <= 1e-13 * hmax,
                    "{what}: Hessian differs by {dh:e} (max {hmax:e})"
                );
                println!(
                    "{what}: |ΔE|/E = {:.1e}, |Δg|/|g| = {:.1e}, |ΔH|/|H| = {:.1e}",
                    (ea - eb).abs() / ea.abs(),
                    dg / gmax,
                    dh / hmax
                );
            }
        }
    }
}

//! Newton's globalisations at small stretchability (issue 10) on a small
//! Möbius band (m = 4, a = 4π, k = 1e-6) from the Sadowsky-type start, and
//! the stretching/bending split of the lattice energy they rely on.
//!
//! The counts below are iteration counts, not times: each asserted bound
//! sits between the measured counts of the old and the new method, so a
//! globalisation that stopped helping (or a split that stopped splitting)
//! fails here.

use latcon::embed::{embed, flatten, SadowskyBand, DEFAULT_RHO};
use latcon::mesh::{mobius, LatticeMesh, StripSize};
use latcon::minimise::{
    minimise, Globalisation, Method, MinimiseOptions, MinimiseResult, NewtonParams, Objective,
    StopCriteria, StopReason,
};
use latcon_lattice::{LatticeModel, LatticeTerms};

fn band(k: f64) -> (LatticeMesh, LatticeModel, Vec<f64>) {
    let size = StripSize::from_aspect_ratio(4.0 * std::f64::consts::PI, 4, 1.0).unwrap();
    let mesh = mobius(4, size.per_row, size.spacing).unwrap();
    let start = SadowskyBand::for_mesh(&mesh, DEFAULT_RHO).unwrap();
    let x0 = flatten(&embed(&mesh, &start));
    (mesh, LatticeModel::from_stretchability(k), x0)
}

/// The Newton of latcon before issue 10: shifted Newton, Armijo line
/// search, shift ÷10 after a full step.
fn classic() -> NewtonParams {
    NewtonParams {
        corrector: false,
        homotopy: false,
        shift_decrease: 10.0,
        ..Default::default()
    }
}

fn run(
    mesh: &LatticeMesh,
    model: &LatticeModel,
    x0: &[f64],
    newton: NewtonParams,
) -> MinimiseResult {
    let energy = model.energy(mesh, LatticeTerms::All);
    let options = MinimiseOptions {
        method: Method::Newton,
        stop: StopCriteria {
            gradient_tolerance: 1e-10,
            energy_tolerance: 0.0,
            max_iterations: 2000,
        },
        newton,
        ..Default::default()
    };
    minimise(&energy, x0.to_vec(), &options, &mut |_| {})
}

/// Radius of gyration of the vertex positions.
fn gyration(x: &[f64]) -> f64 {
    let n = x.len() / 3;
    let c: Vec<f64> = (0..3)
        .map(|d| (0..n).map(|v| x[3 * v + d]).sum::<f64>() / n as f64)
        .collect();
    ((0..n)
        .map(|v| (0..3).map(|d| (x[3 * v + d] - c[d]).powi(2)).sum::<f64>())
        .sum::<f64>()
        / n as f64)
        .sqrt()
}

#[test]
fn every_globalisation_beats_the_classic_newton_at_small_k_and_finds_its_minimum() {
    let (mesh, model, x0) = band(1e-6);
    let old = run(&mesh, &model, &x0, classic());
    assert_eq!(old.stop, StopReason::ConvergedGradient);
    let psi_old = model.energies(&mesh, &old.x).psi;
    let variants = [
        ("default (homotopy + corrector)", NewtonParams::default()),
        (
            "corrector",
            NewtonParams {
                homotopy: false,
                ..Default::default()
            },
        ),
        (
            "homotopy",
            NewtonParams {
                corrector: false,
                ..Default::default()
            },
        ),
        (
            "trust region",
            NewtonParams {
                globalisation: Globalisation::TrustRegion,
                corrector: false,
                homotopy: false,
                ..Default::default()
            },
        ),
    ];
    let mut counts = Vec::new();
    for (name, params) in variants {
        let r = run(&mesh, &model, &x0, params);
        assert_eq!(r.stop, StopReason::ConvergedGradient, "{name}");
        let psi = model.energies(&mesh, &r.x).psi;
        // the same minimum: Ψ to 1e-10 and the shape after a rigid motion
        // (catches a globalisation that lands in another equilibrium)
        assert!(
            ((psi - psi_old) / psi_old).abs() < 1e-10,
            "{name}: Ψ {psi:e} vs {psi_old:e}"
        );
        // the same shape up to a rigid motion and the band's rolling
        // symmetry: runs may end rolled against each other (material moved
        // along the band, same Ψ; measured: rms 0.14 after Kabsch between the
        // corrector's and the classic minimum, Ψ equal to 1e-12), so the
        // vertex-wise distance is no test; the split of Ψ and the radius of
        // gyration are (another minimum changes them at O(1e-2)). The
        // bound is 1e-4 (100× below another minimum's change): at k = 1e-6
        // Ψ_s is ~5e-4 of Ψ and moves along the soft sliding mode with the
        // round-off of the factorisation (measured after the fill-reducing
        // ordering changed: Ψ_s 2.20660e-10 vs 2.20660e-10, rel. 1.7e-6)
        let (e, e_old) = (model.energies(&mesh, &r.x), model.energies(&mesh, &old.x));
        for (a, b, what) in [
            (e.psi_s, e_old.psi_s, "Ψ_s"),
            (e.psi_b, e_old.psi_b, "Ψ_b"),
            (gyration(&r.x), gyration(&old.x), "R_g"),
        ] {
            assert!(((a - b) / b).abs() < 1e-4, "{name}: {what} {a:e} vs {b:e}");
        }
        counts.push((name, r.iterations, r.homotopy.len()));
    }
    eprintln!("classic: {} iterations; {counts:?}", old.iterations);
    // measured (m = 4, a = 4π, k = 1e-6, gtol 1e-10): classic 199; default
    // 42, corrector 66, homotopy 74, trust region 158. Each bound lies
    // between the variant's count and the classic one, so a change that
    // loses most of the gain fails
    let bounds = [80, 120, 120, 185];
    for ((name, its, _), bound) in counts.iter().zip(bounds) {
        assert!(
            *its <= bound && bound < old.iterations,
            "{name}: {its} iterations (classic {})",
            old.iterations
        );
    }
    // the homotopy is recorded, stage by stage, ending at scale 1
    let default = run(&mesh, &model, &x0, NewtonParams::default());
    assert!(default.homotopy.len() >= 2, "{:?}", default.homotopy);
    assert_eq!(default.homotopy.last().unwrap().soft_scale, 1.0);
    assert!(default
        .homotopy
        .windows(2)
        .all(|w| w[0].soft_scale > w[1].soft_scale && w[0].last_iteration <= w[1].last_iteration));
}

#[test]
fn no_homotopy_where_the_band_is_stiff_enough() {
    // at k = 0.1 the bending part is not small: the first scale is 1 and
    // the run is a plain (corrected) Newton run (catches a homotopy that
    // always starts stiffer, which would change the minimum for nothing)
    let (mesh, model, x0) = band(0.1);
    let r = run(&mesh, &model, &x0, NewtonParams::default());
    assert_eq!(r.stop, StopReason::ConvergedGradient);
    assert_eq!(r.homotopy.len(), 1, "{:?}", r.homotopy);
    assert_eq!(r.homotopy[0].soft_scale, 1.0);
    let old = run(&mesh, &model, &x0, classic());
    let (p, q) = (
        model.energies(&mesh, &r.x).psi,
        model.energies(&mesh, &old.x).psi,
    );
    assert!(((p - q) / q).abs() < 1e-10, "{p:e} vs {q:e}");
}

#[test]
fn the_lattice_energy_splits_into_springs_and_angular_springs() {
    // E_stiff + s E_soft equals the separately built terms for s = 0, 1, 7,
    // on the full energy's Hessian pattern (catches a split that scales the
    // wrong term, or a pattern that changes with s and would force a new
    // symbolic factorisation)
    let (mesh, model, x0) = band(1e-3);
    let full = model.energy(&mesh, LatticeTerms::All);
    let springs = model.energy(&mesh, LatticeTerms::SpringsOnly);
    let angular = model.energy(&mesh, LatticeTerms::BendingOnly);
    assert!(full.splits() && !springs.splits() && !angular.splits());
    let x: Vec<f64> = x0
        .iter()
        .enumerate()
        .map(|(i, v)| v + 1e-3 * (i as f64).sin())
        .collect();
    let n = x.len();
    let (mut g, mut gs, mut gb) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (_, h1) = full.value_gradient_hessian(&x, &mut g, Default::default());
    let es = springs.value_gradient(&x, &mut gs);
    let eb = angular.value_gradient(&x, &mut gb);
    for s in [0.0, 1.0, 7.0] {
        let mut gsc = vec![0.0; n];
        let (e, h) =
            Objective::value_gradient_hessian_scaled(&full, &x, &mut gsc, Default::default(), s)
                .unwrap();
        assert!((e - (es + s * eb)).abs() <= 1e-13 * e.abs(), "s = {s}");
        assert_eq!(Objective::value_scaled(&full, &x, s), Some(e));
        for i in 0..n {
            assert!(
                (gsc[i] - (gs[i] + s * gb[i])).abs() <= 1e-12,
                "s = {s}, {i}"
            );
        }
        assert_eq!(h.col_ptr, h1.col_ptr);
        assert_eq!(h.row_idx, h1.row_idx);
        if s == 1.0 {
            // bitwise the unscaled energy
            assert_eq!(h.values, h1.values);
            assert_eq!(gsc, g);
        }
    }
}

//! All four minimisers on a small Möbius band (m = 4, a = 2π, k = 1e-2)
//! from the Sadowsky-type start: same minimum, same shape, Newton quadratic
//! at the end.

use latcon::embed::{embed, flatten, SadowskyBand, DEFAULT_RHO};
use latcon::measure::kabsch_align;
use latcon::mesh::{mobius, StripSize};
use latcon::minimise::{
    minimise, Method, MinimiseOptions, MinimiseResult, StopCriteria, StopReason,
};
use latcon_lattice::{LatticeModel, LatticeTerms};

fn points(x: &[f64]) -> Vec<[f64; 3]> {
    x.chunks(3).map(|c| [c[0], c[1], c[2]]).collect()
}

#[test]
fn four_minimisers_agree_on_a_small_mobius_band() {
    let size = StripSize::from_aspect_ratio(2.0 * std::f64::consts::PI, 4, 1.0).unwrap();
    let mesh = mobius(4, size.per_row, size.spacing).unwrap();
    let band = SadowskyBand::for_mesh(&mesh, DEFAULT_RHO).unwrap();
    let x0 = flatten(&embed(&mesh, &band));
    let model = LatticeModel::from_stretchability(1e-2);
    let energy = model.energy(&mesh, LatticeTerms::All);
    let mut results: Vec<(Method, MinimiseResult)> = Vec::new();
    for method in Method::ALL {
        let mut options = MinimiseOptions {
            method,
            stop: StopCriteria {
                gradient_tolerance: 1e-8,
                energy_tolerance: 0.0,
                max_iterations: 200_000,
            },
            ..Default::default()
        };
        // FIRE: time step below the stability limit of the spring network
        // (max curvature ≈ 12 k_l) and a step cap of a tenth of a spacing
        options.fire.dt_max = 0.2;
        options.fire.max_step = 0.1 * mesh.spacing;
        let r = minimise(&energy, x0.clone(), &options, &mut |_| {});
        results.push((method, r));
    }
    for (m, r) in &results {
        assert_eq!(r.stop, StopReason::ConvergedGradient, "{m}");
        assert!(r.gradient_norm <= 1e-8, "{m}: {}", r.gradient_norm);
    }
    // same Ψ to 1e-9 and the same shape up to a rigid motion
    let reference = &results[3].1; // Newton
    let psi_ref = model.energies(&mesh, &reference.x).psi;
    let mut g = vec![0.0; reference.x.len()];
    let (_, hessian) = energy.value_gradient_hessian(&reference.x, &mut g, Default::default());
    // spectrum at the minimum: 6 rigid modes, then ONE near-zero "soft" mode
    // (material rolling through the band; periodic on the lattice, with a
    // tiny barrier), then the first stiff mode
    let dense = hessian.to_dense();
    let n = dense.len();
    let eig = nalgebra::SymmetricEigen::new(nalgebra::DMatrix::from_fn(n, n, |i, j| dense[i][j]));
    let mut spectrum: Vec<f64> = eig.eigenvalues.iter().copied().collect();
    spectrum.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let (soft, stiff) = (spectrum[6], spectrum[7]);
    assert!(
        spectrum[..6].iter().all(|l| l.abs() < 1e-8),
        "{:?}",
        &spectrum[..8]
    );
    assert!(soft.abs() < 1e-6 * stiff, "soft {soft:e}, stiff {stiff:e}");
    for (m, r) in &results {
        let psi = model.energies(&mesh, &r.x).psi;
        assert!(
            ((psi - psi_ref) / psi_ref).abs() < 1e-9,
            "{m}: Ψ = {psi} vs {psi_ref}"
        );
        let align = kabsch_align(&points(&reference.x), &points(&r.x)).unwrap();
        let d: Vec<f64> = align
            .aligned
            .iter()
            .flatten()
            .zip(&reference.x)
            .map(|(a, b)| a - b)
            .collect();
        let dd: f64 = d.iter().map(|v| v * v).sum();
        let mut hd = vec![0.0; d.len()];
        hessian.mul_vec(&d, &mut hd);
        let rayleigh = if dd > 0.0 {
            d.iter().zip(&hd).map(|(a, b)| a * b).sum::<f64>() / dd
        } else {
            0.0
        };
        eprintln!(
            "{m}: Ψ = {psi:.15e}, shape difference max {:.2e} rms {:.2e}, stiffness along it {rayleigh:.2e} (first stiff mode {stiff:.2e})",
            align.max, align.rms
        );
        // the minimisers may stop at different points along the soft mode
        // (|g| ≤ 1e-8 allows a drift of |g|/λ_soft), never along a stiff one
        assert!(
            align.rms < 1e-10 || rayleigh < 1e-2 * stiff,
            "{m}: shapes differ along a stiff direction ({rayleigh:e})"
        );
    }
    // Newton ends quadratically: the last step squares the gradient norm
    // (up to a constant), far beyond a linear rate
    let h = &reference.history;
    let n = h.len();
    assert!(n >= 4);
    let (g2, g1, g0) = (
        h[n - 3].gradient_norm,
        h[n - 2].gradient_norm,
        h[n - 1].gradient_norm,
    );
    assert!(
        g1 / g2 < 1e-1 && g0 / g1 < 1e-2,
        "Newton tail {g2:e} → {g1:e} → {g0:e}"
    );
    assert!(
        g0 <= 10.0 * g1 * g1 / g2.min(1.0),
        "Newton tail not quadratic: {g2:e} → {g1:e} → {g0:e}"
    );
    // the gradient methods need far more iterations than Newton
    for (m, r) in &results[..3] {
        assert!(
            r.iterations > 10 * reference.iterations,
            "{m}: {} iterations",
            r.iterations
        );
    }
}

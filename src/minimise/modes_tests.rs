//! Tests of [`super::modes`] that can fail: each names the wrong
//! implementation it catches.

use super::modes::{lowest_modes, lowest_modes_variant, ModeClass, ModesOptions, Variant};
use super::test_problems::{spring_network, Quadratic, Rosenbrock, Springs};
use super::{minimise, Method, MinimiseOptions, MorseMethod, Objective, StopCriteria};
use crate::energy::{Energy, SymmetricCsc};

/// Eigenvalues of a small symmetric matrix, ascending (nalgebra).
fn dense_eigenvalues(h: &SymmetricCsc) -> Vec<f64> {
    let d = h.to_dense();
    let m = nalgebra::DMatrix::from_fn(h.n, h.n, |r, c| d[r][c]);
    let mut e: Vec<f64> = nalgebra::SymmetricEigen::new(m)
        .eigenvalues
        .iter()
        .copied()
        .collect();
    e.sort_by(f64::total_cmp);
    e
}

fn hessian(obj: &dyn Objective, x: &[f64]) -> SymmetricCsc {
    let mut g = vec![0.0; x.len()];
    obj.value_gradient_hessian(x, &mut g, Default::default())
        .unwrap()
        .1
}

/// A frustrated spring network (12 points, all pairs) at its minimum.
fn network_at_equilibrium() -> (Energy, Vec<f64>) {
    let (energy, x0) = spring_network(12, 3);
    let options = MinimiseOptions {
        method: Method::Newton,
        stop: StopCriteria {
            gradient_tolerance: 1e-12,
            ..Default::default()
        },
        ..Default::default()
    };
    let r = minimise(&energy, x0, &options, &mut |_| {});
    assert!(r.stop.converged(), "{:?}", r.stop);
    (energy, r.x)
}

/// Catches: wrong Ritz values (a shift not undone, `1/θ` instead of
/// `1/θ − σ`), missed copies of a multiple eigenvalue, unconverged pairs.
#[test]
fn eigenvalues_match_a_dense_solver() {
    let (energy, x) = network_at_equilibrium();
    let h = hessian(&energy, &x);
    let dense = dense_eigenvalues(&h);
    let max = dense.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    for n in [1, 10, 20, h.n] {
        let modes = lowest_modes(&energy, &x, n, &ModesOptions::default()).unwrap();
        assert_eq!(modes.modes.len(), n);
        for (m, d) in modes.modes.iter().zip(&dense) {
            assert!(
                (m.eigenvalue - d).abs() <= 1e-10 * max,
                "n = {n}: {} vs dense {d}",
                m.eigenvalue
            );
            assert!(m.residual <= 1e-8 * modes.hessian_scale, "{}", m.residual);
        }
    }
    // a diagonal quadratic with a triple eigenvalue
    let a: Vec<f64> = [3.0, 1.0, 1.0, 1.0, 2.0, 5.0, 4.0, 9.0].to_vec();
    let q = Quadratic::diagonal(&a, &[0.0; 8]);
    let modes = lowest_modes(&q, &[0.0; 8], 5, &ModesOptions::default()).unwrap();
    let got: Vec<f64> = modes.modes.iter().map(|m| m.eigenvalue).collect();
    for (g, e) in got.iter().zip([1.0, 1.0, 1.0, 2.0, 3.0]) {
        assert!((g - e).abs() < 1e-12, "{got:?}");
    }
}

/// Catches: an implementation that forgets to deflate the rigid motions
/// (they come back from Lanczos a second time: 12 "rigid" modes), and a
/// rigid span built about the origin instead of the centroid (rotations
/// are then not zero modes: their Rayleigh quotients are not ~0).
#[test]
fn six_rigid_zero_modes_at_an_equilibrium() {
    let (energy, x) = network_at_equilibrium();
    let options = ModesOptions::default();
    let modes = lowest_modes(&energy, &x, 14, &options).unwrap();
    assert_eq!(modes.counts.rigid, 6, "{:?}", modes.counts);
    assert_eq!(modes.rigid_span, 6);
    for m in modes.modes.iter().filter(|m| m.class == ModeClass::Rigid) {
        assert!(
            m.eigenvalue.abs() <= 1e-9 * modes.hessian_scale,
            "{}",
            m.eigenvalue
        );
        assert!(m.rigid_overlap > 1.0 - 1e-12);
    }
    assert_eq!(modes.morse_index.count, 0);
    assert_eq!(modes.morse_index.method, MorseMethod::LdltInertia);
    assert!(modes.condition.condition.unwrap() > 1.0);

    // the mutant: no deflation
    let h = hessian(&energy, &x);
    let rigid = energy.zero_modes(&x);
    let wrong = lowest_modes_variant(&h, &rigid, 14, &options, Variant::NoDeflation).unwrap();
    assert_ne!(wrong.counts.rigid, 6, "the six-rigid test must catch it");
}

/// Catches: counting negative pivots of `H` instead of `H + tol·I`, a
/// spectrum count that misses the most negative eigenvalues, and (the
/// mutant) a shift of the wrong sign, `H − σI`, which never factorises
/// at a saddle.
#[test]
fn morse_index_of_known_saddles_is_exact() {
    // E = ½ Σ a_i x_i²: index = number of negative a_i
    let a = [-3.0, 1.0, -0.5, 2.0, 4.0, -1e-3, 7.0, 1e-12];
    let q = Quadratic::diagonal(&a, &[0.0; 8]);
    let modes = lowest_modes(&q, &[0.0; 8], 4, &ModesOptions::default()).unwrap();
    assert_eq!(modes.morse_index.count, 3);
    assert_eq!(modes.counts.unstable, 3);
    let lowest: Vec<f64> = modes.modes.iter().map(|m| m.eigenvalue).collect();
    assert!((lowest[0] + 3.0).abs() < 1e-12 && (lowest[2] + 1e-3).abs() < 1e-12);
    // Rosenbrock at (0, 1): Hessian diag(−398, 200), index 1
    let r = Rosenbrock::new(2);
    let modes = lowest_modes(&r, &[0.0, 1.0], 2, &ModesOptions::default()).unwrap();
    assert_eq!(modes.morse_index.count, 1);
    assert!((modes.modes[0].eigenvalue + 398.0).abs() < 1e-9);
    assert!(modes.shift > 398.0, "the shift must lie below the spectrum");
    // the mutant: the wrong shift sign finds no factorisation
    let h = hessian(&r, &[0.0, 1.0]);
    let wrong = lowest_modes_variant(
        &h,
        &[],
        2,
        &ModesOptions::default(),
        Variant::WrongShiftSign,
    );
    assert!(wrong.is_err(), "the saddle test must catch it");
}

/// A flat triangular patch of unit springs (rest length `r0`) scaled by
/// `s < 1`: every spring compressed by `ε' = 1/s − 1`. The state is flat,
/// so `E(x, y, −z) = E(x, y, z)` and the Hessian splits into an in-plane
/// and an out-of-plane block. Out of plane each spring contributes
/// `(1 − r0/ℓ)(z_a − z_b)² = −ε'(z_a − z_b)²`: the block is `−ε' L`, `L`
/// the graph Laplacian of the (connected) edge graph, with exactly
/// `V − 1` negative eigenvalues and one zero (z-translation). In plane the
/// block is `(1 + ε')A − ε'(L ⊗ I₂)`, `A` the axial stiffness, positive
/// semi-definite with kernel the three planar rigid motions of the rigid
/// triangulated patch; for small `ε'` the nonzero spectrum of `A` stays
/// positive, the two translations stay exactly zero and the rotation
/// becomes negative (`−ε' rᵀ(L ⊗ I₂) r < 0`). Morse index: exactly `V`.
///
/// Catches: an index counted after rigid deflation (it misses the
/// rotation and the two tilts: `V − 3`), or from the lowest `N` modes only.
#[test]
fn compressed_spring_patch_has_index_equal_to_its_vertex_count() {
    let mesh = crate::mesh::triangle_patch(6, 1.0).unwrap();
    let v = mesh.n_vertices();
    let edges = mesh.mesh.edges().to_vec();
    let edges_of = edges.clone();
    let rest = vec![1.0; edges.len()];
    let energy = Energy::new(v).with_term(1.0, Box::new(Springs { pairs: edges, rest }));
    for s in [0.999, 0.99] {
        let x: Vec<f64> = mesh
            .reference
            .iter()
            .flat_map(|p| [s * p[0], s * p[1], 0.0])
            .collect();
        let h = hessian(&energy, &x);
        let dense = dense_eigenvalues(&h);
        let tol = 1e-9 * h.max_abs_diagonal();
        assert_eq!(
            dense.iter().filter(|&&l| l < -tol).count(),
            v,
            "dense, s = {s}"
        );
        let modes = lowest_modes(&energy, &x, 5, &ModesOptions::default()).unwrap();
        assert_eq!(modes.morse_index.count, v, "s = {s}");
        assert_eq!(modes.morse_index.method, MorseMethod::LdltInertia);
        assert!(modes.modes.iter().all(|m| m.eigenvalue < 0.0));
        // not an equilibrium: the rigid span is not deflated, and the
        // lowest eigenvalue is the out-of-plane −ε' μ_max(L)
        assert_eq!(modes.rigid_span, 0);
        let laplacian = nalgebra::DMatrix::from_fn(v, v, |a, b| {
            let degree = edges_of.iter().filter(|e| e.contains(&a)).count() as f64;
            let joined = edges_of.iter().any(|e| *e == [a, b] || *e == [b, a]);
            if a == b {
                degree
            } else if joined {
                -1.0
            } else {
                0.0
            }
        });
        let mu_max = nalgebra::SymmetricEigen::new(laplacian).eigenvalues.max();
        let expected = -(1.0 / s - 1.0) * mu_max;
        let lowest = &modes.modes[0];
        assert!(
            (lowest.eigenvalue - expected).abs() < 1e-10,
            "{} vs {expected}",
            lowest.eigenvalue
        );
        assert!(lowest.residual < 1e-9, "{}", lowest.residual);
    }
}

/// The modes of `H = diag(d)` with the rigid span `{e_rigid}`, `n` modes
/// requested, tolerance `τ = negative · s` with `negative = 1.00005e-9`.
fn diagonal_modes(d: &[f64], rigid: usize, n: usize) -> super::modes::Modes {
    let h = super::test_problems::banded_csc(d.len(), 0, |r, _| d[r]);
    let mut z = vec![0.0; d.len()];
    z[rigid] = 1.0;
    let options = ModesOptions {
        thresholds: super::modes::ModeThresholds {
            negative: 1.00005e-9,
            ..Default::default()
        },
        ..Default::default()
    };
    super::modes::lowest_modes_of(&h, &[z], n, &options).unwrap()
}

/// The Morse index when the `LDLᵀ` inertia fails (referee's example,
/// issue "Morse index fallback"): `H = diag(10, 0, −2, −3, −1e-8)`, the
/// zero direction `e₁` the rigid span (`He₁ = 0`: invariant, deflated).
/// `s = 10`, `τ = 1.00005e-9 · s = 1.00005e-8`: `−1e-8` lies in `[−τ, 0)`,
/// so the index is 2 (`−2`, `−3`). The `LDLᵀ` of `H + τI` meets the pivot
/// `τ − 1e-8 = 5e-13 < 1e-13 · s` and fails, so the index is counted from
/// the computed spectrum: exact only once a computed non-rigid eigenvalue
/// reaches `−τ`, a lower bound before.
///
/// Catches: a fallback whose completeness counts the rigid mode (1 mode
/// requested: the slice `{−3}` and the rigid `0` read "index 1,
/// spectrum-slice"; true 2), and one that leaves out rigid-classified
/// modes of a whole-space slice (rigid span not invariant: they are
/// eigenpairs of `H`, here `−5`, and count: index 3, not 2).
#[test]
fn morse_fallback_is_exact_only_once_the_slice_passes_minus_tolerance() {
    let tau = 1.00005e-9 * 10.0;
    let truth = |d: &[f64]| d.iter().filter(|&&l| l < -tau).count();
    // deflated: computed non-rigid slices {−3}, {−3, −2}, {−3, −2, −1e-8}, …
    let d = [10.0, 0.0, -2.0, -3.0, -1e-8];
    assert_eq!(truth(&d), 2);
    for (n, count, method) in [
        (1, 1, MorseMethod::SpectrumSliceLowerBound),
        (2, 2, MorseMethod::SpectrumSliceLowerBound),
        (3, 2, MorseMethod::SpectrumSlice),
        (4, 2, MorseMethod::SpectrumSlice),
        (5, 2, MorseMethod::SpectrumSlice),
    ] {
        let m = diagonal_modes(&d, 1, n);
        assert_eq!(m.rigid_span, 1, "n = {n}");
        assert!(
            m.morse_inertia_failure.is_some(),
            "n = {n}: the inertia must fail"
        );
        assert!((m.morse_index.tolerance - tau).abs() < 1e-20);
        assert_eq!(
            (m.morse_index.count, m.morse_index.method),
            (count, method),
            "n = {n}: {:?}",
            m.modes
                .iter()
                .map(|m| (m.eigenvalue, m.class))
                .collect::<Vec<_>>()
        );
    }
    // not deflated (He₁ = −5e₁ ≠ 0): the whole-space slice includes the
    // rigid-classified −5, which is an eigenvalue of H
    let d = [10.0, -5.0, -2.0, -3.0, -1e-8];
    assert_eq!(truth(&d), 3);
    for (n, count, method) in [
        (1, 1, MorseMethod::SpectrumSliceLowerBound),
        (3, 3, MorseMethod::SpectrumSliceLowerBound),
        (4, 3, MorseMethod::SpectrumSlice),
        (5, 3, MorseMethod::SpectrumSlice),
    ] {
        let m = diagonal_modes(&d, 1, n);
        assert_eq!(m.rigid_span, 0, "n = {n}");
        assert_eq!(m.modes[0].class, ModeClass::Rigid);
        assert!(
            m.morse_inertia_failure.is_some(),
            "n = {n}: the inertia must fail"
        );
        assert_eq!(
            (m.morse_index.count, m.morse_index.method),
            (count, method),
            "n = {n}: {:?}",
            m.modes
                .iter()
                .map(|m| (m.eigenvalue, m.class))
                .collect::<Vec<_>>()
        );
    }
}

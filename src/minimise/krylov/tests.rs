//! Tests of [`super`] (`krylov.rs`): IC(0) against exact factors, PCG
//! residuals checked by an independent multiplication, breakdown and
//! indefiniteness, and Newton with the Krylov solve against the direct one.

use super::*;
use crate::minimise::test_problems::{banded_csc, spring_network};
use crate::minimise::{newton, LinearSolver, NewtonParams, StopCriteria, StopReason};

/// 5-point Laplacian on an `m × m` grid (Dirichlet), full symmetric CSC.
fn grid_laplacian(m: usize) -> SymmetricCsc {
    let n = m * m;
    let (mut col_ptr, mut row_idx, mut values, mut diag) = (vec![0], vec![], vec![], vec![]);
    for c in 0..n {
        let (i, j) = (c / m, c % m);
        let mut entries = vec![(c, 4.0)];
        if i > 0 {
            entries.push((c - m, -1.0));
        }
        if j > 0 {
            entries.push((c - 1, -1.0));
        }
        if j + 1 < m {
            entries.push((c + 1, -1.0));
        }
        if i + 1 < m {
            entries.push((c + m, -1.0));
        }
        entries.sort_by_key(|e| e.0);
        for (r, v) in entries {
            if r == c {
                diag.push(row_idx.len());
            }
            row_idx.push(r);
            values.push(v);
        }
        col_ptr.push(row_idx.len());
    }
    SymmetricCsc {
        n,
        col_ptr: col_ptr.into(),
        row_idx: SymmetricCsc::row_indices(row_idx),
        values,
        diag: diag.into(),
    }
}

fn residual(a: &SymmetricCsc, shift: f64, x: &[f64], b: &[f64]) -> f64 {
    let mut ax = vec![0.0; a.n];
    a.mul_vec(x, &mut ax);
    (0..a.n)
        .map(|i| (ax[i] + shift * x[i] - b[i]).powi(2))
        .sum::<f64>()
        .sqrt()
}

fn exact(forcing: f64) -> KrylovParams {
    KrylovParams {
        forcing_max: forcing,
        forcing_min: forcing,
        max_iterations: 10_000,
    }
}

#[test]
fn ic0_of_a_tridiagonal_matrix_is_its_cholesky_factor() {
    // A tridiagonal matrix's Cholesky factor has no fill, so IC(0) is exact
    // and PCG converges in one iteration; a wrong update (e.g. a missing
    // `A[i,k] -= L[i,j] L[k,j]`) leaves an inexact preconditioner and more
    // iterations.
    let a = banded_csc(40, 1, |r, c| if r == c { 2.0 } else { -1.0 });
    let mut pcg = ShiftedPcg::new(&a, exact(1e-13));
    assert!(pcg.factor(1e-3));
    assert_eq!(pcg.alpha, 0.0);
    let b: Vec<f64> = (0..40).map(|i| ((i * 7) % 5) as f64 - 2.0).collect();
    let mut x = b.clone();
    assert!(pcg.solve_in_place(&mut x, &[]));
    assert_eq!(pcg.iterations, 1);
    assert!(residual(&a, 1e-3, &x, &b) < 1e-11 * 40f64.sqrt());
}

#[test]
fn pcg_meets_its_forcing_term_on_a_grid_laplacian() {
    // IC(0) is inexact here (fill is dropped); the residual is checked by
    // the matrix's own multiplication, independent of the solver's.
    let a = grid_laplacian(30);
    let b: Vec<f64> = (0..a.n).map(|i| ((i * 13) % 11) as f64 - 5.0).collect();
    let b_norm = b.iter().map(|v| v * v).sum::<f64>().sqrt();
    for eta in [1e-2, 1e-8] {
        let mut pcg = ShiftedPcg::new(&a, exact(eta));
        assert!(pcg.factor(0.0));
        let mut x = b.clone();
        assert!(pcg.solve_in_place(&mut x, &[]));
        let rel = residual(&a, 0.0, &x, &b) / b_norm;
        assert!(rel <= eta * (1.0 + 1e-6), "η = {eta}: residual {rel:e}");
        assert!(
            pcg.iterations > 1 && pcg.iterations < 200,
            "{}",
            pcg.iterations
        );
    }
}

#[test]
fn forcing_term_tightens_as_the_right_hand_side_falls() {
    // η = √(‖b‖/‖b₀‖) clamped: a right-hand side 10⁻⁶ of the first is
    // solved to ≤ 10⁻³ relative, the first only to forcing_max.
    let a = grid_laplacian(20);
    let b: Vec<f64> = (0..a.n).map(|i| ((i * 13) % 11) as f64 - 5.0).collect();
    let mut pcg = ShiftedPcg::new(&a, KrylovParams::default());
    assert!(pcg.factor(0.0));
    let mut x = b.clone();
    assert!(pcg.solve_in_place(&mut x, &[]));
    let b_norm = b.iter().map(|v| v * v).sum::<f64>().sqrt();
    let first = residual(&a, 0.0, &x, &b) / b_norm;
    assert!(first <= 0.5 && first > 1e-3, "{first:e}");
    let small: Vec<f64> = b.iter().map(|v| v * 1e-6).collect();
    let mut x = small.clone();
    assert!(pcg.solve_in_place(&mut x, &[]));
    let second = residual(&a, 0.0, &x, &small) / (1e-6 * b_norm);
    assert!(second <= 1e-3, "{second:e}");
}

/// Kershaw's matrix on its nonzero pattern: symmetric positive definite,
/// but IC(0) meets a negative pivot (Kershaw 1978; the dropped fill at
/// (3, 1) is what breaks it).
fn kershaw() -> SymmetricCsc {
    let d = [
        [3.0, -2.0, 0.0, 2.0],
        [-2.0, 3.0, -2.0, 0.0],
        [0.0, -2.0, 3.0, -2.0],
        [2.0, 0.0, -2.0, 3.0],
    ];
    let (mut col_ptr, mut row_idx, mut values, mut diag) = (vec![0], vec![], vec![], vec![]);
    for c in 0..4 {
        for (r, row) in d.iter().enumerate() {
            if r == c {
                diag.push(row_idx.len());
            }
            if r == c || row[c] != 0.0 {
                row_idx.push(r);
                values.push(row[c]);
            }
        }
        col_ptr.push(row_idx.len());
    }
    SymmetricCsc {
        n: 4,
        col_ptr: col_ptr.into(),
        row_idx: SymmetricCsc::row_indices(row_idx),
        values,
        diag: diag.into(),
    }
}

#[test]
fn breakdown_is_repaired_by_a_preconditioner_shift_only() {
    let a = kershaw();
    let m = nalgebra::DMatrix::from_fn(4, 4, |r, c| a.get(r, c));
    assert!(nalgebra::SymmetricEigen::new(m).eigenvalues.min() > 0.0);
    let mut pcg = ShiftedPcg::new(&a, exact(1e-12));
    assert!(
        !pcg.incomplete_cholesky(0.0),
        "Kershaw's matrix breaks IC(0)"
    );
    assert!(pcg.factor(0.0));
    assert!(pcg.alpha > 0.0);
    // the system solved is still A x = b, not the shifted one
    let b = [1.0, -2.0, 0.5, 3.0];
    let mut x = b.to_vec();
    assert!(pcg.solve_in_place(&mut x, &[]));
    assert!(residual(&a, 0.0, &x, &b) < 1e-10);
}

#[test]
fn indefinite_matrix_is_reported() {
    // −tridiag(−1, 2, −1) + 0.5 I is negative definite: the first CG
    // direction has negative curvature. Its IC(0) breaks at every α, so
    // the preconditioner is refused too.
    let neg = banded_csc(8, 1, |r, c| if r == c { -2.0 } else { 1.0 });
    let mut pcg = ShiftedPcg::new(&neg, exact(1e-10));
    let b = vec![1.0; 8];
    let mut x = b.clone();
    if pcg.factor(0.5) {
        assert!(!pcg.solve_in_place(&mut x, &[]));
    }
    // the same matrix shifted to definiteness (eigenvalues of −A in
    // (−4, 0)): the solve succeeds
    assert!(pcg.factor(4.5));
    let mut x = b.clone();
    assert!(pcg.solve_in_place(&mut x, &[]));
    assert!(residual(&neg, 4.5, &x, &b) < 1e-9);
}

#[test]
fn iterates_stay_off_the_projected_modes() {
    // Singular Neumann-type matrix tridiag(−1, 2, −1) with corner entries 1:
    // the constant vector spans its kernel. With it projected out, PCG on
    // a consistent right-hand side converges to the minimum-norm solution
    // (zero mean).
    let n = 20;
    let a = banded_csc(n, 1, |r, c| {
        if r != c {
            -1.0
        } else if r == 0 || r == n - 1 {
            1.0
        } else {
            2.0
        }
    });
    let constant = vec![1.0 / (n as f64).sqrt(); n];
    let mut b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin()).collect();
    project_out(std::slice::from_ref(&constant), &mut b);
    let mut pcg = ShiftedPcg::new(&a, exact(1e-12));
    assert!(pcg.factor(1e-12));
    let mut x = b.clone();
    assert!(pcg.solve_in_place(&mut x, std::slice::from_ref(&constant)));
    let mean: f64 = x.iter().sum::<f64>() / n as f64;
    assert!(mean.abs() < 1e-9, "mean {mean:e}");
    assert!(residual(&a, 0.0, &x, &b) < 1e-9);
}

#[test]
fn newton_with_the_krylov_solve_reaches_the_direct_minimum() {
    // A frustrated spring network (nonconvex, rigid modes): the inexact
    // Newton run must land on the same stationary point, to the tolerance,
    // as the exact one, and count its CG iterations.
    let (energy, start) = spring_network(12, 3);
    let stop = StopCriteria {
        gradient_tolerance: 1e-10,
        max_iterations: 500,
        ..Default::default()
    };
    let run = |linear_solver| {
        let params = NewtonParams {
            linear_solver,
            ..Default::default()
        };
        newton(&energy, start.clone(), &stop, &params, &mut |_| {})
    };
    let direct = run(LinearSolver::Direct);
    let krylov = run(LinearSolver::Krylov);
    assert_eq!(direct.stop, StopReason::ConvergedGradient);
    assert_eq!(krylov.stop, StopReason::ConvergedGradient);
    assert_eq!(direct.krylov_iterations, 0);
    assert!(krylov.krylov_iterations > krylov.iterations);
    let rel = (krylov.energy - direct.energy).abs() / direct.energy.abs();
    assert!(rel < 1e-9, "{} vs {}", krylov.energy, direct.energy);
}

#[test]
fn auto_chooses_by_vertex_count() {
    let params = NewtonParams {
        krylov_above_vertices: 100,
        ..Default::default()
    };
    assert!(!LinearSolver::Auto.is_krylov_for(3 * 99, &params));
    assert!(LinearSolver::Auto.is_krylov_for(3 * 100, &params));
    assert!(LinearSolver::Krylov.is_krylov_for(3, &params));
    assert!(!LinearSolver::Direct.is_krylov_for(3 * 10_000, &params));
}

#[test]
fn a_matrix_on_the_same_pattern_is_loaded_in_place_and_solved_as_a_fresh_one() {
    // the in-place load (shared pattern) and a sibling must solve with the
    // new values: a load that kept the old ones, or a sibling that copied
    // them from the source solver, gives the old matrix's solution
    let a = grid_laplacian(20);
    // another SPD matrix on the same pattern: 2A + I
    let mut b_mat = a.clone();
    b_mat.values.iter_mut().for_each(|v| *v *= 2.0);
    for &d in b_mat.diag.iter() {
        b_mat.values[d] += 1.0;
    }
    let n = a.n;
    assert!(Arc::ptr_eq(&a.row_idx, &b_mat.row_idx));
    let rhs: Vec<f64> = (0..n).map(|i| ((i * 13) % 11) as f64 - 5.0).collect();
    let solve = |pcg: &mut ShiftedPcg| {
        assert!(pcg.factor(0.0));
        let mut x = rhs.clone();
        assert!(pcg.solve_in_place(&mut x, &[]));
        x
    };
    let mut fresh = ShiftedPcg::new(&b_mat, exact(1e-12));
    let want = solve(&mut fresh);
    assert!(residual(&b_mat, 0.0, &want, &rhs) < 1e-9);
    let mut loaded = ShiftedPcg::new(&a, exact(1e-12));
    loaded.load(&b_mat);
    assert_eq!(solve(&mut loaded), want);
    let source = ShiftedPcg::new(&a, exact(1e-12));
    let mut sibling = source.sibling(&b_mat);
    assert!(Arc::ptr_eq(&sibling.rows, &source.rows));
    assert_eq!(solve(&mut sibling), want);
}

#[test]
fn a_released_solver_is_rebuilt_bit_for_bit() {
    // release_factor / release free memory only: the next factor (after a
    // load, for `release`) must solve exactly as before, bit for bit (a
    // factor rebuilt from stale or zeroed values, or a lost Manteuffel
    // shift or forcing reference, changes the iterates); the held bytes
    // must be 0 after each release (a no-op release keeps them).
    let a = kershaw();
    let rhs: Vec<f64> = (0..a.n).map(|i| ((i * 7) % 5) as f64 - 2.0).collect();
    let solve = |pcg: &mut ShiftedPcg| {
        assert!(pcg.factor(0.0));
        let mut x = rhs.clone();
        assert!(pcg.solve_in_place(&mut x, &[]));
        x
    };
    let mut pcg = ShiftedPcg::new(&a, exact(1e-8));
    assert_eq!(pcg.held_bytes().1, 0, "no factor before the first factor()");
    let want = solve(&mut pcg);
    let alpha = pcg.alpha;
    assert!(alpha > 0.0, "the test matrix needs a Manteuffel shift");
    let lower_bytes = pcg.held_bytes().0;
    assert_eq!(pcg.held_bytes().1, lower_bytes);
    pcg.release_factor();
    assert_eq!(pcg.held_bytes(), (lower_bytes, 0));
    assert_eq!(solve(&mut pcg).to_bits_vec(), want.to_bits_vec());
    pcg.release();
    assert_eq!(pcg.held_bytes(), (0, 0));
    pcg.load(&a);
    assert_eq!(pcg.held_bytes(), (lower_bytes, 0));
    assert_eq!(solve(&mut pcg).to_bits_vec(), want.to_bits_vec());
}

#[test]
#[should_panic(expected = "without a preconditioner")]
fn a_solve_after_a_release_is_refused() {
    // a caller that solves with a released factor would read freed
    // (empty) values: refused loudly
    let a = grid_laplacian(4);
    let mut pcg = ShiftedPcg::new(&a, exact(1e-8));
    assert!(pcg.factor(0.0));
    pcg.release_factor();
    let mut b = vec![1.0; a.n];
    pcg.solve_in_place(&mut b, &[]);
}

trait ToBits {
    fn to_bits_vec(&self) -> Vec<u64>;
}
impl ToBits for Vec<f64> {
    fn to_bits_vec(&self) -> Vec<u64> {
        self.iter().map(|v| v.to_bits()).collect()
    }
}

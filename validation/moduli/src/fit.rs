//! Least-squares fits: the constrained moduli fit (a QP solved by
//! clarabel) and small dense unconstrained fits (Householder QR).
//!
//! Lives here: [`constrained_least_squares`] (minimise `‖A c − b‖²` subject
//! to `G c ≥ h`), [`least_squares`] (unconstrained, column-scaled QR) and
//! [`leading_coefficients`] (fit `y = Σ c_p xᵖ` over given powers, used to
//! extract the leading-order coefficient of an energy density from several
//! radii or strains).
//!
//! The QP: `‖A c − b‖² = cᵀAᵀAc − 2bᵀAc + bᵀb`, so clarabel's
//! `min ½ cᵀPc + qᵀc` with `P = AᵀA`, `q = −Aᵀb` has the same minimiser.
//! A constraint `g·c ≥ h` is clarabel's `−g·c + s = −h`, `s ≥ 0` (the
//! nonnegative cone). Strict bounds (`μ > 0`) are imposed as `≥ 0`: a fit
//! that lands on the bound says the data want the bound violated.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus};
use serde::{Deserialize, Serialize};

use crate::error::ModuliError;

/// One linear inequality `coefficients · c ≥ bound`, with a name for the
/// report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Inequality {
    pub name: String,
    pub coefficients: Vec<f64>,
    pub bound: f64,
}

impl Inequality {
    pub fn new(name: impl Into<String>, coefficients: Vec<f64>, bound: f64) -> Self {
        Self {
            name: name.into(),
            coefficients,
            bound,
        }
    }
    /// `coefficients · c − bound` (≥ 0 when satisfied).
    pub fn slack(&self, c: &[f64]) -> f64 {
        dot(&self.coefficients, c) - self.bound
    }
}

/// Result of a constrained fit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConstrainedFit {
    /// The constrained minimiser.
    pub coefficients: Vec<f64>,
    /// `‖A c − b‖₂` at the constrained minimiser.
    pub residual: f64,
    /// `‖A c − b‖₂ / ‖b‖₂`.
    pub relative_residual: f64,
    /// The unconstrained least-squares solution, for comparison.
    pub unconstrained: Vec<f64>,
    /// Names of the constraints active at the solution (slack below
    /// `1e-7 · max(1, |c|)`).
    pub active: Vec<String>,
    /// Clarabel's status.
    pub status: String,
    pub iterations: u32,
}

/// Minimises `‖A c − b‖²` subject to every `constraints[i]` (`g·c ≥ h`).
///
/// * `a` — rows of `A` (`m × n`, `m ≥ n`), `b` — `m` values.
///
/// Errors ([`ModuliError::Setup`], [`ModuliError::NotSolved`]) when
/// clarabel refuses the data or does not report `Solved` (or
/// `AlmostSolved`).
pub fn constrained_least_squares(
    a: &[Vec<f64>],
    b: &[f64],
    constraints: &[Inequality],
) -> Result<ConstrainedFit, ModuliError> {
    let m = a.len();
    assert_eq!(b.len(), m, "one right-hand side per row");
    let n = a.first().map_or(0, Vec::len);
    assert!(
        n > 0 && a.iter().all(|r| r.len() == n),
        "rows of equal length"
    );
    let mut p = vec![vec![0.0; n]; n];
    let mut q = vec![0.0; n];
    for (row, &bi) in a.iter().zip(b) {
        for i in 0..n {
            q[i] -= row[i] * bi;
            for j in 0..n {
                p[i][j] += row[i] * row[j];
            }
        }
    }
    // upper triangle of P, column by column
    let (mut colptr, mut rowval, mut nzval) = (vec![0usize], Vec::new(), Vec::new());
    for (j, _) in p.iter().enumerate() {
        for (i, pi) in p.iter().enumerate().take(j + 1) {
            rowval.push(i);
            nzval.push(pi[j]);
        }
        colptr.push(rowval.len());
    }
    let p_csc = CscMatrix::new(n, n, colptr, rowval, nzval);
    let k = constraints.len();
    let (mut colptr, mut rowval, mut nzval) = (vec![0usize], Vec::new(), Vec::new());
    for j in 0..n {
        for (i, c) in constraints.iter().enumerate() {
            assert_eq!(c.coefficients.len(), n, "constraint `{}` length", c.name);
            if c.coefficients[j] != 0.0 {
                rowval.push(i);
                nzval.push(-c.coefficients[j]);
            }
        }
        colptr.push(rowval.len());
    }
    let a_csc = CscMatrix::new(k, n, colptr, rowval, nzval);
    let h: Vec<f64> = constraints.iter().map(|c| -c.bound).collect();
    let cones = [NonnegativeConeT(k)];
    let settings = DefaultSettings {
        verbose: false,
        tol_gap_abs: 1e-12,
        tol_gap_rel: 1e-12,
        tol_feas: 1e-12,
        ..DefaultSettings::default()
    };
    let mut solver =
        DefaultSolver::new(&p_csc, &q, &a_csc, &h, &cones, settings).map_err(ModuliError::Setup)?;
    solver.solve();
    let status = solver.solution.status;
    if !matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved) {
        return Err(ModuliError::NotSolved(status));
    }
    let c = solver.solution.x.clone();
    let residual = residual_norm(a, b, &c);
    let bnorm = dot(b, b).sqrt();
    let scale = c.iter().fold(1.0f64, |s, v| s.max(v.abs()));
    let active = constraints
        .iter()
        .filter(|g| g.slack(&c).abs() <= 1e-7 * scale)
        .map(|g| g.name.clone())
        .collect();
    Ok(ConstrainedFit {
        unconstrained: least_squares(a, b),
        coefficients: c,
        residual,
        relative_residual: if bnorm > 0.0 {
            residual / bnorm
        } else {
            residual
        },
        active,
        status: format!("{status:?}"),
        iterations: solver.solution.iterations,
    })
}

/// `‖A c − b‖₂`.
pub fn residual_norm(a: &[Vec<f64>], b: &[f64], c: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(row, bi)| (dot(row, c) - bi).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Unconstrained least squares `argmin ‖A c − b‖₂` by Householder QR on
/// the column-normalised matrix (so that columns of very different scale,
/// e.g. `κ²` and `κ⁶`, do not lose digits). `A` must have full column rank.
#[allow(clippy::needless_range_loop)] // textbook index form of Householder QR
pub fn least_squares(a: &[Vec<f64>], b: &[f64]) -> Vec<f64> {
    let m = a.len();
    let n = a[0].len();
    assert!(m >= n, "need at least as many rows as unknowns");
    let scale: Vec<f64> = (0..n)
        .map(|j| {
            let s = a.iter().map(|r| r[j] * r[j]).sum::<f64>().sqrt();
            if s > 0.0 {
                s
            } else {
                1.0
            }
        })
        .collect();
    let mut r: Vec<Vec<f64>> = a
        .iter()
        .map(|row| row.iter().zip(&scale).map(|(v, s)| v / s).collect())
        .collect();
    let mut y = b.to_vec();
    for k in 0..n {
        let norm = (k..m).map(|i| r[i][k] * r[i][k]).sum::<f64>().sqrt();
        if norm == 0.0 {
            continue;
        }
        let alpha = if r[k][k] > 0.0 { -norm } else { norm };
        let mut v: Vec<f64> = (k..m).map(|i| r[i][k]).collect();
        v[0] -= alpha;
        let vnorm2: f64 = v.iter().map(|x| x * x).sum();
        if vnorm2 == 0.0 {
            continue;
        }
        for j in k..n {
            let d: f64 = (k..m).map(|i| v[i - k] * r[i][j]).sum::<f64>() * 2.0 / vnorm2;
            for i in k..m {
                r[i][j] -= d * v[i - k];
            }
        }
        let d: f64 = (k..m).map(|i| v[i - k] * y[i]).sum::<f64>() * 2.0 / vnorm2;
        for i in k..m {
            y[i] -= d * v[i - k];
        }
    }
    let mut c = vec![0.0; n];
    for k in (0..n).rev() {
        let s: f64 = (k + 1..n).map(|j| r[k][j] * c[j]).sum();
        c[k] = (y[k] - s) / r[k][k];
    }
    c.iter().zip(&scale).map(|(v, s)| v / s).collect()
}

/// Relative round-off of a sampled probe density, as [`extrapolation_gain`]
/// assumes it: a density is a sum of positive stencil energies, each good
/// to a few ulps, so a sum of `n` of them is good to `≲ n ε` (worst case)
/// and typically `√n ε`; `1e-13 ≈ 450 ε` covers the worst case of the
/// default patches (`3n²` triplets, `n ≤ 6`: ≤ 108 terms) and the typical
/// case of any patch scene validation allows.
pub const SAMPLE_NOISE: f64 = 1e-13;

/// How much [`leading_coefficients`] over the bending powers `x², x⁴, …,
/// x^(2d+2)` can amplify a relative error of its samples `x ∈ [lo, hi]`
/// when it extrapolates to `x → 0`.
///
/// The fit is a polynomial of degree `d` in `u = x²` for `y/x²`, and
/// `c₂` is its value at `u = 0`. For every polynomial `p` of degree `d`,
/// `|p(0)| ≤ T_d(t) · max_[u_lo, u_hi] |p|` with `t = (u_hi + u_lo)/(u_hi −
/// u_lo)` (the extremal property of the Chebyshev polynomial `T_d`), so a
/// relative error `δ` of the samples moves `c₂` by up to about `T_d(t) δ`.
/// `T_d(t) = cosh(d · acosh t)`; infinite for `lo = hi`.
pub fn extrapolation_gain(lo: f64, hi: f64, degree: u32) -> f64 {
    let (ul, uh) = (lo * lo, hi * hi);
    let t = (uh + ul) / (uh - ul).abs();
    (f64::from(degree) * t.acosh()).cosh()
}

/// The smallest `hi/lo` with [`extrapolation_gain`]`(lo, hi, degree) ≤
/// gain`: `T_d(t) = gain` at `t = cosh(acosh(gain)/d)`, and `t = (1 +
/// ρ)/(1 − ρ)` with `ρ = (lo/hi)²`.
pub fn min_range_ratio(gain: f64, degree: u32) -> f64 {
    let t = (gain.acosh() / f64::from(degree)).cosh();
    ((t + 1.0) / (t - 1.0)).sqrt()
}

/// A polynomial fit `y ≈ Σ_p c_p xᵖ` over the given `powers`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PolynomialFit {
    pub powers: Vec<i32>,
    pub coefficients: Vec<f64>,
    /// Largest `|fit − y| / |y|` over the samples.
    pub max_relative_misfit: f64,
}

impl PolynomialFit {
    /// The coefficient of `x^power`.
    pub fn coefficient(&self, power: i32) -> f64 {
        let i = self
            .powers
            .iter()
            .position(|&p| p == power)
            .expect("power in the fit");
        self.coefficients[i]
    }
}

/// Fits `y ≈ Σ_p c_p xᵖ` (no other terms) by least squares.
///
/// This is how every leading-order coefficient in the checks is taken: an
/// energy density sampled at several small curvatures (strains) `x` is fit
/// by `c₂x² + c₄x⁴ + c₆x⁶` (or with odd powers where the density is not
/// even), and `c₂` is the modulus; the higher terms absorb the finite-`x`
/// corrections instead of biasing `c₂`.
pub fn leading_coefficients(x: &[f64], y: &[f64], powers: &[i32]) -> PolynomialFit {
    let a: Vec<Vec<f64>> = x
        .iter()
        .map(|&xi| powers.iter().map(|&p| xi.powi(p)).collect())
        .collect();
    let c = least_squares(&a, y);
    let max_relative_misfit = a
        .iter()
        .zip(y)
        .map(|(row, yi)| ((dot(row, &c) - yi) / yi).abs())
        .fold(0.0, f64::max);
    PolynomialFit {
        powers: powers.to_vec(),
        coefficients: c,
        max_relative_misfit,
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn extrapolation_gain_bounds_the_error_of_the_leading_coefficient() {
        // noise of relative size δ on y = x²(1 + x² + x⁴) sampled on a
        // narrow range moves c₂ by at most ≈ gain · δ, and by more than
        // δ (the bound is not vacuous): the alternating noise ±δ·y is the
        // worst case for an interpolating fit
        for (lo, hi) in [(0.09, 0.1), (0.0999, 0.1), (0.02, 0.1)] {
            let x = crate::geometric(lo, hi, 3);
            let delta = 1e-10;
            let y: Vec<f64> = x
                .iter()
                .enumerate()
                .map(|(i, v)| {
                    let exact = v * v * (1.0 + v * v + v.powi(4));
                    exact * (1.0 + if i % 2 == 0 { delta } else { -delta })
                })
                .collect();
            let c2 = leading_coefficients(&x, &y, &[2, 4, 6]).coefficient(2);
            let gain = extrapolation_gain(lo, hi, 2);
            let err = (c2 - 1.0).abs();
            assert!(
                err <= 2.0 * gain * delta,
                "[{lo}, {hi}]: {err:e} vs gain {gain:e}"
            );
            assert!(err >= delta, "[{lo}, {hi}]: {err:e}");
        }
        // the inverse: at the ratio min_range_ratio gives, the gain is the target
        let r = min_range_ratio(1e7, 2);
        assert!((extrapolation_gain(0.1, 0.1 * r, 2) / 1e7 - 1.0).abs() < 1e-6);
        assert!(extrapolation_gain(0.1, 0.1, 2).is_infinite());
    }

    #[test]
    fn qr_solves_an_overdetermined_consistent_system() {
        let a = vec![
            vec![1.0, 2.0],
            vec![3.0, -1.0],
            vec![0.5, 0.25],
            vec![-2.0, 1.0],
        ];
        let c0 = [0.7, -1.3];
        let b: Vec<f64> = a.iter().map(|r| dot(r, &c0)).collect();
        let c = least_squares(&a, &b);
        assert!((c[0] - c0[0]).abs() < 1e-14 && (c[1] - c0[1]).abs() < 1e-14);
    }

    #[test]
    fn leading_coefficient_of_a_polynomial_with_badly_scaled_columns() {
        // y = 2x² − 5x⁴ + 40x⁶ on x ∈ [0.02, 0.1]: columns span 8 decades
        let x = crate::geometric(0.02, 0.1, 6);
        let y: Vec<f64> = x
            .iter()
            .map(|v| 2.0 * v * v - 5.0 * v.powi(4) + 40.0 * v.powi(6))
            .collect();
        let f = leading_coefficients(&x, &y, &[2, 4, 6]);
        assert!((f.coefficient(2) - 2.0).abs() < 1e-12, "{f:?}");
        assert!((f.coefficient(4) + 5.0).abs() < 1e-8, "{f:?}");
        assert!(f.max_relative_misfit < 1e-13);
    }

    /// Bending rows: cylinder `[½, 0]`, sphere `[2, 1]`, saddle `[0, −1]`
    /// (density per `κ²` = `2μH² + μ̄K` per `κ²`).
    fn bending_rows() -> Vec<Vec<f64>> {
        vec![
            vec![0.5, 0.0],
            vec![0.5, 0.0],
            vec![2.0, 1.0],
            vec![0.0, -1.0],
            vec![0.0, -1.0],
        ]
    }

    fn bending_constraints() -> Vec<Inequality> {
        vec![
            Inequality::new("μ > 0", vec![1.0, 0.0], 0.0),
            Inequality::new("μ̄ < 0", vec![0.0, -1.0], 0.0),
            Inequality::new("μ̄ > −2μ", vec![2.0, 1.0], 0.0),
        ]
    }

    #[test]
    fn fit_recovers_known_moduli_from_exact_data() {
        let a = bending_rows();
        let truth = [0.75 * latcon::SQRT3, -0.5 * latcon::SQRT3];
        let b: Vec<f64> = a.iter().map(|r| dot(r, &truth)).collect();
        let f = constrained_least_squares(&a, &b, &bending_constraints()).unwrap();
        assert!((f.coefficients[0] - truth[0]).abs() < 1e-8, "{f:?}");
        assert!((f.coefficients[1] - truth[1]).abs() < 1e-8, "{f:?}");
        assert!(f.relative_residual < 1e-8);
        assert!(f.active.is_empty(), "{f:?}");
        assert!((f.unconstrained[0] - truth[0]).abs() < 1e-14);
    }

    #[test]
    fn fit_with_noise_matches_the_unconstrained_optimum_inside_the_feasible_set() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let a = bending_rows();
        let truth = [1.3, -0.9];
        let b: Vec<f64> = a
            .iter()
            .map(|r| dot(r, &truth) * (1.0 + 1e-3 * rng.gen_range(-1.0..1.0)))
            .collect();
        let f = constrained_least_squares(&a, &b, &bending_constraints()).unwrap();
        // interior optimum: constrained = unconstrained (to the solver's tolerance)
        for ((c, u), t) in f.coefficients.iter().zip(&f.unconstrained).zip(truth) {
            assert!((c - u).abs() < 1e-8, "{f:?}");
            assert!((c - t).abs() < 5e-3 * t.abs());
        }
        // the residual is the least-squares one
        let r_ls = residual_norm(&a, &b, &f.unconstrained);
        assert!((f.residual - r_ls).abs() < 1e-9);
    }

    #[test]
    fn fit_honours_constraints_when_the_unconstrained_optimum_violates_them() {
        // data generated with μ̄ = +0.4 > 0 (unstable sign): the fit must
        // stop at μ̄ = 0 and the constraint must be active.
        let a = bending_rows();
        let truth = [1.0, 0.4];
        let b: Vec<f64> = a.iter().map(|r| dot(r, &truth)).collect();
        let f = constrained_least_squares(&a, &b, &bending_constraints()).unwrap();
        assert!((f.unconstrained[1] - 0.4).abs() < 1e-12);
        assert!(f.coefficients[1] <= 1e-9, "{f:?}");
        assert!(f.coefficients[1].abs() < 1e-7, "{f:?}");
        assert_eq!(f.active, vec!["μ̄ < 0".to_string()]);
        // KKT: on the face μ̄ = 0 the fit is the 1-D least squares in μ
        let rows: Vec<f64> = a.iter().map(|r| r[0]).collect();
        let mu = rows.iter().zip(&b).map(|(x, y)| x * y).sum::<f64>()
            / rows.iter().map(|x| x * x).sum::<f64>();
        assert!(
            (f.coefficients[0] - mu).abs() < 1e-7,
            "{} vs {mu}",
            f.coefficients[0]
        );
        // and μ̄ < −2μ is cut off the other way
        let truth = [0.5, -3.0];
        let b: Vec<f64> = a.iter().map(|r| dot(r, &truth)).collect();
        let f = constrained_least_squares(&a, &b, &bending_constraints()).unwrap();
        assert!(
            f.coefficients[1] >= -2.0 * f.coefficients[0] - 1e-8,
            "{f:?}"
        );
        assert_eq!(f.active, vec!["μ̄ > −2μ".to_string()]);
    }
}

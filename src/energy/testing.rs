//! Shared finite-difference checks for energy kernels (feature `testing`).
//!
//! Lives here: central-difference comparisons value→gradient and
//! gradient→Hessian over several step sizes, for one stencil of a [`Term`]
//! or for a whole [`Energy`]. Every kernel in every crate is checked through
//! these, so a kernel test is a few lines: choose states, call, assert.
//!
//! Errors are reported relative to the analytic quantity's max-norm plus a
//! caller-chosen floor (needed where the analytic value is exactly zero,
//! e.g. the gradient at a straight triplet). The smallest error over the step
//! sizes `1e-2 … 1e-7 × scale` is reported: truncation error falls and
//! round-off error rises with the step, and the best step shows whether the
//! derivative is right.

use super::assembly::{Energy, HessianOptions};
use super::term::{Order, Term};

/// Result of one finite-difference comparison.
#[derive(Debug, Clone, Copy)]
pub struct FdReport {
    /// `max |g_fd − g| / (max |g| + floor)` at the best step.
    pub gradient_error: f64,
    /// `max |H_fd − H| / (max |H| + floor)` at the best step.
    pub hessian_error: f64,
    /// Largest asymmetry `|H_ij − H_ji|` of the analytic Hessian.
    pub hessian_asymmetry: f64,
    /// Max-norms of the analytic gradient and Hessian.
    pub gradient_norm: f64,
    pub hessian_norm: f64,
    /// The value (with the Hessian) and the largest difference between
    /// the values returned for the orders value, gradient and Hessian: a
    /// line search compares energies from different orders, so they must
    /// agree to round-off (not bitwise: `num-dual` divides by multiplying
    /// with the reciprocal, plain `f64` code divides).
    pub value: f64,
    pub value_spread: f64,
}

const STEPS: [f64; 6] = [1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7];

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |a, b| a.max(b.abs()))
}

/// Checks stencil `s` of `term` at local positions `x` (`3n`).
///
/// `scale` is the length scale of the stencil (steps are `h · scale`);
/// `floor` is added to the norms in the relative errors.
pub fn check_stencil(term: &dyn Term, s: usize, x: &[f64], scale: f64, floor: f64) -> FdReport {
    let m = x.len();
    let eval = |y: &[f64], order: Order| {
        let mut g = vec![0.0; m];
        let mut h = vec![0.0; m * m];
        let v = term.local(s, y, order, &mut g, &mut h);
        (v, g, h)
    };
    let (v_hessian, g, h) = eval(x, Order::Hessian);
    let (v_gradient, g_only, _) = eval(x, Order::Gradient);
    let (v_value, _, _) = eval(x, Order::Value);
    let value = v_hessian;
    let value_spread = (v_hessian - v_gradient)
        .abs()
        .max((v_hessian - v_value).abs());
    let gradient_norm = max_abs(&g);
    let hessian_norm = max_abs(&h);
    // the gradient must not depend on whether the Hessian was requested
    let consistency = g
        .iter()
        .zip(&g_only)
        .fold(0.0f64, |a, (p, q)| a.max((p - q).abs()));
    let mut best_g = f64::INFINITY;
    let mut best_h = f64::INFINITY;
    for &step in &STEPS {
        let hstep = step * scale;
        let mut err_g: f64 = 0.0;
        let mut err_h: f64 = 0.0;
        for i in 0..m {
            let mut xp = x.to_vec();
            let mut xm = x.to_vec();
            xp[i] += hstep;
            xm[i] -= hstep;
            let (vp, gp, _) = eval(&xp, Order::Gradient);
            let (vm, gm, _) = eval(&xm, Order::Gradient);
            let fd = (vp - vm) / (2.0 * hstep);
            err_g = err_g.max((fd - g[i]).abs());
            for j in 0..m {
                let fdh = (gp[j] - gm[j]) / (2.0 * hstep);
                // column i of the Hessian is d g / d x_i
                err_h = err_h.max((fdh - h[j * m + i]).abs());
            }
        }
        best_g = best_g.min(err_g);
        best_h = best_h.min(err_h);
    }
    let mut asym: f64 = 0.0;
    for i in 0..m {
        for j in 0..m {
            asym = asym.max((h[i * m + j] - h[j * m + i]).abs());
        }
    }
    FdReport {
        gradient_error: best_g.max(consistency) / (gradient_norm + floor),
        hessian_error: best_h / (hessian_norm + floor),
        hessian_asymmetry: asym,
        gradient_norm,
        hessian_norm,
        value,
        value_spread,
    }
}

/// Checks the assembled gradient and Hessian of `energy` at `x` against
/// central differences of its value and gradient (small problems only:
/// `O(n)` gradient evaluations per step).
pub fn check_energy(energy: &Energy, x: &[f64], scale: f64, floor: f64) -> FdReport {
    let m = x.len();
    let mut g = vec![0.0; m];
    let (value, h) = energy.value_gradient_hessian(x, &mut g, HessianOptions::default());
    let value_spread = (value - energy.value(x))
        .abs()
        .max((value - energy.value_gradient(x, &mut vec![0.0; m])).abs());
    let dense = h.to_dense();
    let gradient_norm = max_abs(&g);
    let hessian_norm = dense.iter().map(|r| max_abs(r)).fold(0.0, f64::max);
    let mut best_g = f64::INFINITY;
    let mut best_h = f64::INFINITY;
    for &step in &STEPS {
        let hstep = step * scale;
        let mut err_g: f64 = 0.0;
        let mut err_h: f64 = 0.0;
        for i in 0..m {
            let mut xp = x.to_vec();
            let mut xm = x.to_vec();
            xp[i] += hstep;
            xm[i] -= hstep;
            let mut gp = vec![0.0; m];
            let mut gm = vec![0.0; m];
            let vp = energy.value_gradient(&xp, &mut gp);
            let vm = energy.value_gradient(&xm, &mut gm);
            err_g = err_g.max(((vp - vm) / (2.0 * hstep) - g[i]).abs());
            for j in 0..m {
                err_h = err_h.max(((gp[j] - gm[j]) / (2.0 * hstep) - dense[j][i]).abs());
            }
        }
        best_g = best_g.min(err_g);
        best_h = best_h.min(err_h);
    }
    FdReport {
        gradient_error: best_g / (gradient_norm + floor),
        hessian_error: best_h / (hessian_norm + floor),
        hessian_asymmetry: h.asymmetry(),
        gradient_norm,
        hessian_norm,
        value,
        value_spread,
    }
}

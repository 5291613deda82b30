//! Value, gradient and Hessian of a fixed-size stencil kernel by
//! forward-mode automatic differentiation, with the Möbius seam's sign
//! flips applied on the way in and out.
//!
//! Lives here: [`Kernel`] (a function of `N` local coordinates written once
//! on [`Scalar`]) and [`evaluate`], which every ribbon term's
//! `Term::local` calls. A stencil's points are node positions and edge
//! directors; a director reached across the Möbius seam enters the kernel
//! as `−d` (`signs[k] = −1` for that point), so the chain rule multiplies
//! its gradient entries by the sign and its Hessian entries by the product
//! of the two signs.

use latcon::energy::Order;
use num_dual::{Dual2SVec64, DualSVec64};

use latcon::dual::Scalar;

/// A scalar function of `N` local coordinates (`N = 3 ×` stencil points).
pub trait Kernel<const N: usize> {
    fn eval<D: Scalar>(&self, x: &[D; N]) -> D;
}

/// Evaluates `kernel` at local coordinates `x` (`N` values, point major)
/// with per-point `signs`, adding the gradient into `gradient` (`N`) and
/// the Hessian into `hessian` (`N × N`, row major) as `order` requires.
pub fn evaluate<K: Kernel<N>, const N: usize>(
    kernel: &K,
    signs: &[f64],
    x: &[f64],
    order: Order,
    gradient: &mut [f64],
    hessian: &mut [f64],
) -> f64 {
    let sign = |i: usize| signs[i / 3];
    let xs: [f64; N] = std::array::from_fn(|i| x[i] * sign(i));
    match order {
        Order::Value => kernel.eval(&xs),
        Order::Gradient => {
            let xd: [DualSVec64<N>; N] =
                std::array::from_fn(|i| DualSVec64::<N>::from_re(xs[i]).derivative(i));
            let e = kernel.eval(&xd);
            if let Some(g) = e.eps.0.as_ref() {
                for i in 0..N {
                    gradient[i] += g[i] * sign(i);
                }
            }
            e.re
        }
        Order::Hessian => {
            let xd: [Dual2SVec64<N>; N] =
                std::array::from_fn(|i| Dual2SVec64::<N>::from_re(xs[i]).derivative(i));
            let e = kernel.eval(&xd);
            if let Some(g) = e.v1.0.as_ref() {
                for i in 0..N {
                    gradient[i] += g[i] * sign(i);
                }
            }
            if let Some(h) = e.v2.0.as_ref() {
                for i in 0..N {
                    for j in 0..N {
                        hessian[i * N + j] += h[(i, j)] * sign(i) * sign(j);
                    }
                }
            }
            e.re
        }
    }
}

//! Per-stencil automatic differentiation: value, gradient and Hessian of a
//! stencil energy written once, generically over the scalar type.
//!
//! Lives here: the [`Scalar`] bound every generic kernel is written against,
//! a branch-free [`atan2`] for dual numbers, and the two-level composition
//! the larger kernels use:
//!
//! 1. **Blocks** ([`Block`]): small translation-invariant functions of a few
//!    vertices (a triangle's corner quantities, a hinge's dihedral angle),
//!    differentiated with `num-dual` on the relative positions
//!    `x_a − x_0` (`R = 3(k − 1)` variables for `k` vertices), then mapped
//!    back to the stencil's local degrees of freedom and summed into
//!    intermediate quantities `y_1 … y_M` ([`Jets`]).
//! 2. An **outer** function ([`Outer`]) `E = g(y_1 … y_M)` with `M ≤ 7`,
//!    differentiated with `num-dual` in `M` variables, and the chain rule
//!    `∇E = Σ_a g_a ∇y_a`, `∇²E = Σ_ab g_ab ∇y_a ∇y_bᵀ + Σ_a g_a ∇²y_a`.
//!
//! A one-ring stencil of 7 vertices has 21 degrees of freedom; forward-mode
//! second derivatives directly in 21 variables cost `O(21²)` per operation,
//! the composition costs `O(6²)` per block operation plus one `M × n × n`
//! contraction. Order [`Order::Value`] runs the same generic code on plain
//! `f64`, order [`Order::Gradient`] on first-order duals only.

use latcon::energy::Order;
use nalgebra::{SMatrix, SVector};
use num_dual::{Dual2SVec64, DualNum, DualSVec64, DualStruct};

/// The scalar types kernels are generic over: `f64` and `num-dual`'s
/// first- and second-order vector duals.
pub trait Scalar: DualNum<Primitive = f64> + DualStruct<Real = f64> + Copy {}
impl<T: DualNum<Primitive = f64> + DualStruct<Real = f64> + Copy> Scalar for T {}

/// `atan2(y, x)` with derivatives of every order, valid wherever
/// `(x, y) ≠ (0, 0)`.
///
/// `num-dual`'s own `atan2` differentiates `atan(y/x)` and is not finite at
/// `x = 0`. Here the point is first rotated by its own angle `θ₀`:
/// `atan2(y, x) = θ₀ + atan((x₀ y − y₀ x) / (x₀ x + y₀ y))`, whose argument is
/// zero at the evaluation point and whose denominator is `x₀² + y₀² > 0`.
pub fn atan2<D: Scalar>(y: D, x: D) -> D {
    let (y0, x0) = (y.re(), x.re());
    let t0 = y0.atan2(x0);
    D::from(t0) + ((y * x0 - x * y0) / (x * x0 + y * y0)).atan()
}

/// A smooth, translation-invariant function of `k` vertex positions with
/// `P` outputs, written on the `R = 3(k − 1)` relative coordinates
/// `rel[3(a − 1) + d] = x_a[d] − x_0[d]`, `a = 1 … k − 1`.
pub trait Block<const R: usize, const P: usize> {
    fn eval<D: Scalar>(&self, rel: &[D; R]) -> [D; P];
}

/// The outer function `E = g(y)` of `M` intermediate quantities.
pub trait Outer<const M: usize> {
    fn eval<D: Scalar>(&self, y: &[D; M]) -> D;
}

/// `M` intermediate quantities with their gradients and Hessians with
/// respect to the `n = 3 · (stencil size)` local degrees of freedom.
pub struct Jets<const M: usize> {
    order: Order,
    n: usize,
    value: [f64; M],
    /// `grad[a][i] = ∂y_a/∂x_i` (empty below [`Order::Gradient`]).
    grad: Vec<f64>,
    /// `hess[a][i n + j]` (empty below [`Order::Hessian`]).
    hess: Vec<f64>,
}

impl<const M: usize> Jets<M> {
    /// Zero quantities over a stencil of `n_vertices` vertices.
    pub fn new(order: Order, n_vertices: usize) -> Self {
        let n = 3 * n_vertices;
        Self {
            order,
            n,
            value: [0.0; M],
            grad: if order >= Order::Gradient {
                vec![0.0; M * n]
            } else {
                Vec::new()
            },
            hess: if order == Order::Hessian {
                vec![0.0; M * n * n]
            } else {
                Vec::new()
            },
        }
    }

    /// Current values of the quantities.
    pub fn values(&self) -> [f64; M] {
        self.value
    }

    /// Evaluates `block` on the stencil vertices `verts` (local indices,
    /// `verts[0]` the translation base, `verts.len() = R/3 + 1`) and adds
    /// output `p` into quantity `target[p]`.
    pub fn add<B: Block<R, P>, const R: usize, const P: usize>(
        &mut self,
        block: &B,
        verts: &[usize],
        x: &[f64],
        target: [usize; P],
    ) {
        debug_assert_eq!(verts.len() * 3, R + 3);
        let rel: [f64; R] =
            std::array::from_fn(|r| x[3 * verts[r / 3 + 1] + r % 3] - x[3 * verts[0] + r % 3]);
        match self.order {
            Order::Value => {
                let out = block.eval(&rel);
                for p in 0..P {
                    self.value[target[p]] += out[p];
                }
            }
            Order::Gradient => {
                let d: [DualSVec64<R>; R] =
                    std::array::from_fn(|r| DualSVec64::<R>::from_re(rel[r]).derivative(r));
                let out = block.eval(&d);
                for p in 0..P {
                    let a = target[p];
                    self.value[a] += out[p].re;
                    if let Some(g) = out[p].eps.0.as_ref() {
                        let ga = &mut self.grad[a * self.n..(a + 1) * self.n];
                        scatter_gradient(g.as_slice(), verts, ga);
                    }
                }
            }
            Order::Hessian => {
                let d: [Dual2SVec64<R>; R] =
                    std::array::from_fn(|r| Dual2SVec64::<R>::from_re(rel[r]).derivative(r));
                let out = block.eval(&d);
                let n = self.n;
                for p in 0..P {
                    let a = target[p];
                    self.value[a] += out[p].re;
                    if let Some(g) = out[p].v1.0.as_ref() {
                        scatter_gradient(g.as_slice(), verts, &mut self.grad[a * n..(a + 1) * n]);
                    }
                    if let Some(h) = out[p].v2.0.as_ref() {
                        // column-major R × R, symmetric
                        let hs = h.as_slice();
                        let ha = &mut self.hess[a * n * n..(a + 1) * n * n];
                        scatter_hessian::<R>(hs, verts, n, ha);
                    }
                }
            }
        }
    }

    /// Applies the outer function and the chain rule; writes `∂E/∂x` into
    /// `gradient` and `∂²E/∂x²` into `hessian` (row major) as `order`
    /// requires, and returns `E`.
    pub fn finish<O: Outer<M>>(&self, outer: &O, gradient: &mut [f64], hessian: &mut [f64]) -> f64 {
        let n = self.n;
        match self.order {
            Order::Value => outer.eval(&self.value),
            Order::Gradient => {
                let y: [DualSVec64<M>; M] =
                    std::array::from_fn(|a| DualSVec64::<M>::from_re(self.value[a]).derivative(a));
                let e = outer.eval(&y);
                if let Some(g) = e.eps.0.as_ref() {
                    for a in 0..M {
                        let ga = g[a];
                        if ga != 0.0 {
                            let ja = &self.grad[a * n..(a + 1) * n];
                            for i in 0..n {
                                gradient[i] += ga * ja[i];
                            }
                        }
                    }
                }
                e.re
            }
            Order::Hessian => {
                let y: [Dual2SVec64<M>; M] =
                    std::array::from_fn(|a| Dual2SVec64::<M>::from_re(self.value[a]).derivative(a));
                let e = outer.eval(&y);
                let g = e.v1.0.map(|m| m.transpose()).unwrap_or_else(SVector::zeros);
                let gg = e.v2.0.unwrap_or_else(SMatrix::zeros);
                for a in 0..M {
                    let ga = g[a];
                    if ga == 0.0 {
                        continue;
                    }
                    let ja = &self.grad[a * n..(a + 1) * n];
                    for i in 0..n {
                        gradient[i] += ga * ja[i];
                    }
                    let ha = &self.hess[a * n * n..(a + 1) * n * n];
                    for (h, &v) in hessian.iter_mut().zip(ha) {
                        *h += ga * v;
                    }
                }
                // Σ_ab g_ab J_a J_bᵀ = Σ_a J_a W_aᵀ with W_a = Σ_b g_ab J_b
                let mut w = vec![0.0; n];
                for a in 0..M {
                    w.iter_mut().for_each(|v| *v = 0.0);
                    let mut any = false;
                    for b in 0..M {
                        let gab = gg[(a, b)];
                        if gab != 0.0 {
                            any = true;
                            let jb = &self.grad[b * n..(b + 1) * n];
                            for j in 0..n {
                                w[j] += gab * jb[j];
                            }
                        }
                    }
                    if !any {
                        continue;
                    }
                    let ja = &self.grad[a * n..(a + 1) * n];
                    for i in 0..n {
                        let jai = ja[i];
                        if jai != 0.0 {
                            let row = &mut hessian[i * n..(i + 1) * n];
                            for j in 0..n {
                                row[j] += jai * w[j];
                            }
                        }
                    }
                }
                e.re
            }
        }
    }
}

/// Adds the gradient `g` (`R` relative coordinates) of a block on `verts`
/// into the stencil gradient `out` (`3 · stencil size`).
fn scatter_gradient(g: &[f64], verts: &[usize], out: &mut [f64]) {
    let b = 3 * verts[0];
    for (a, &v) in verts.iter().enumerate().skip(1) {
        for d in 0..3 {
            let gv = g[3 * (a - 1) + d];
            out[3 * v + d] += gv;
            out[b + d] -= gv;
        }
    }
}

/// Adds the Hessian `h` (`R × R`, symmetric) of a block on `verts` into the
/// stencil Hessian `out` (`n × n`, row major). The base vertex's rows and
/// columns are minus the sums over the other vertices (translation
/// invariance).
fn scatter_hessian<const R: usize>(h: &[f64], verts: &[usize], n: usize, out: &mut [f64]) {
    let k = verts.len();
    // expand to the block's own 3k × 3k Hessian first
    let m = 3 * k;
    let mut full = [0.0f64; 27 * 27];
    debug_assert!(m <= 27);
    for r in 0..R {
        for c in 0..R {
            full[(r + 3) * m + c + 3] = h[c * R + r];
        }
    }
    for d1 in 0..3 {
        for c in 3..m {
            let mut s = 0.0;
            for a in 1..k {
                s += full[(3 * a + d1) * m + c];
            }
            full[d1 * m + c] = -s;
            full[c * m + d1] = -s;
        }
    }
    for d1 in 0..3 {
        for d2 in 0..3 {
            let mut s = 0.0;
            for c in 3..m {
                if c % 3 == d2 {
                    s += full[d1 * m + c];
                }
            }
            full[d1 * m + d2] = -s;
        }
    }
    for a in 0..k {
        for b in 0..k {
            let (va, vb) = (verts[a], verts[b]);
            for d1 in 0..3 {
                let row = (3 * va + d1) * n + 3 * vb;
                let src = (3 * a + d1) * m + 3 * b;
                for d2 in 0..3 {
                    out[row + d2] += full[src + d2];
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// |x_1 − x_0|² · |x_2 − x_0|, and its x_1·x_2 coupling, as a block.
    struct Test;
    impl Block<6, 2> for Test {
        fn eval<D: Scalar>(&self, r: &[D; 6]) -> [D; 2] {
            let a = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
            let b = (r[3] * r[3] + r[4] * r[4] + r[5] * r[5]).sqrt();
            [a * b, r[0] * r[3] + r[1].sin() * r[5]]
        }
    }
    struct Product;
    impl Outer<2> for Product {
        fn eval<D: Scalar>(&self, y: &[D; 2]) -> D {
            y[0] * y[1] + y[1].exp()
        }
    }

    fn direct(x: &[f64]) -> f64 {
        let r: Vec<f64> = (0..6).map(|i| x[3 + i] - x[i % 3]).collect();
        let a = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        let b = (r[3] * r[3] + r[4] * r[4] + r[5] * r[5]).sqrt();
        let y0 = a * b;
        let y1 = r[0] * r[3] + r[1].sin() * r[5];
        y0 * y1 + y1.exp()
    }

    #[test]
    fn composition_matches_finite_differences() {
        let x = [0.1, -0.2, 0.3, 1.1, 0.4, -0.3, 0.2, 0.9, 0.5];
        let eval = |x: &[f64], order| {
            let mut j = Jets::<2>::new(order, 3);
            j.add(&Test, &[0, 1, 2], x, [0, 1]);
            let mut g = vec![0.0; 9];
            let mut h = vec![0.0; 81];
            let v = j.finish(&Product, &mut g, &mut h);
            (v, g, h)
        };
        let (v, g, h) = eval(&x, Order::Hessian);
        assert!((v - direct(&x)).abs() < 1e-14);
        let (v1, g1, _) = eval(&x, Order::Gradient);
        assert_eq!(v, v1);
        let step = 1e-6;
        for i in 0..9 {
            let mut xp = x;
            let mut xm = x;
            xp[i] += step;
            xm[i] -= step;
            let fd = (direct(&xp) - direct(&xm)) / (2.0 * step);
            assert!((fd - g[i]).abs() < 1e-8, "gradient {i}: {fd} vs {}", g[i]);
            assert!((g1[i] - g[i]).abs() < 1e-14);
            let (_, gp, _) = eval(&xp, Order::Gradient);
            let (_, gm, _) = eval(&xm, Order::Gradient);
            for j in 0..9 {
                let fdh = (gp[j] - gm[j]) / (2.0 * step);
                assert!((fdh - h[j * 9 + i]).abs() < 1e-7, "hessian {j},{i}");
            }
        }
    }

    #[test]
    fn atan2_is_smooth_through_the_axes() {
        // derivative of atan2(y, x) is (x dy − y dx)/(x² + y²), also at x = 0
        for &(y, x) in &[
            (1.0, 0.0),
            (0.0, 1.0),
            (0.0, -1.0),
            (-1.0, 0.0),
            (0.3, -0.7),
        ] {
            let dy = DualSVec64::<2>::from_re(y).derivative(0);
            let dx = DualSVec64::<2>::from_re(x).derivative(1);
            let t = atan2(dy, dx);
            let r2 = x * x + y * y;
            let g = t.eps.0.unwrap();
            assert_eq!(t.re, f64::atan2(y, x));
            assert!((g[0] - x / r2).abs() < 1e-15);
            assert!((g[1] + y / r2).abs() < 1e-15);
        }
    }
}

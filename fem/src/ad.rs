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
//!    `∇E = Σ_a g_a ∇y_a`, `∇²E = Σ_ab g_ab ∇y_a ∇y_bᵀ + Σ_a g_a ∇²y_a`
//!    ([`compose`]).
//!
//! Blocks with many outputs or variables may instead supply their
//! derivatives explicitly ([`Jets::add_explicit`]): the hinge angle and the
//! one-ring faces do, composing `num-dual` in their 3–5 invariants with
//! hand-written derivatives of the invariants (checked against `num-dual` in
//! all variables by unit tests).
//!
//! A one-ring stencil of 7 vertices has 21 degrees of freedom; forward-mode
//! second derivatives directly in 21 variables cost `O(21²)` per operation,
//! the composition costs `O(6²)` per block operation plus one `M × n × n`
//! contraction. Order [`Order::Value`] runs the same generic code on plain
//! `f64`, order [`Order::Gradient`] on first-order duals only.

use latcon::energy::Order;
use nalgebra::{SMatrix, SVector};
use num_dual::{Dual2SVec64, DualSVec64};

/// The dual-number scalars and the smooth `atan2` are the core's, shared
/// with the ribbon.
pub use latcon::dual::{atan2, Scalar};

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

/// Evaluates `E = outer(y)` where the intermediate quantities `y_1 … y_M`
/// are sums of block outputs, and writes its derivatives as `order`
/// requires (`gradient`: `3n`, `hessian`: `3n × 3n` row major, both zeroed
/// on entry; `n = n_vertices`). `blocks` adds every block into the
/// [`Jets`] it is given, and is called once (value, gradient) or twice
/// (Hessian: first for the values of `y`, which fix the outer derivatives
/// `g_a`, then to accumulate `∇y_a` and `Σ_a g_a ∇²y_a` block by block, so
/// that no `M × 3n × 3n` storage is needed).
pub fn compose<const M: usize, O: Outer<M>>(
    outer: &O,
    order: Order,
    n_vertices: usize,
    gradient: &mut [f64],
    hessian: &mut [f64],
    blocks: impl Fn(&mut Jets<M>),
) -> f64 {
    let n = 3 * n_vertices;
    match order {
        Order::Value => {
            let mut j = Jets::new(Mode::Value, n);
            blocks(&mut j);
            outer.eval(&j.value)
        }
        Order::Gradient => {
            let mut j = Jets::new(Mode::Gradient, n);
            blocks(&mut j);
            let y: [DualSVec64<M>; M] =
                std::array::from_fn(|a| DualSVec64::<M>::from_re(j.value[a]).derivative(a));
            let e = outer.eval(&y);
            if let Some(g) = e.eps.0.as_ref() {
                for a in 0..M {
                    add_scaled(gradient, g[a], &j.grad[a * n..(a + 1) * n]);
                }
            }
            e.re
        }
        Order::Hessian => {
            let mut pass1 = Jets::new(Mode::Value, n);
            blocks(&mut pass1);
            let y: [Dual2SVec64<M>; M] =
                std::array::from_fn(|a| Dual2SVec64::<M>::from_re(pass1.value[a]).derivative(a));
            let e = outer.eval(&y);
            let g = e.v1.0.map(|m| m.transpose()).unwrap_or_else(SVector::zeros);
            let gg = e.v2.0.unwrap_or_else(SMatrix::zeros);
            let weights: [f64; M] = std::array::from_fn(|a| g[a]);
            // the blocks' weighted Hessians go straight into the (zeroed) output
            let mut j = Jets::new(Mode::Hessian(weights), n);
            j.hess = &mut hessian[..n * n];
            blocks(&mut j);
            let grad = j.grad;
            for a in 0..M {
                add_scaled(gradient, g[a], &grad[a * n..(a + 1) * n]);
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
                        add_scaled(&mut w, gab, &grad[b * n..(b + 1) * n]);
                    }
                }
                if !any {
                    continue;
                }
                let ja = &grad[a * n..(a + 1) * n];
                for i in 0..n {
                    if ja[i] != 0.0 {
                        add_scaled(&mut hessian[i * n..(i + 1) * n], ja[i], &w);
                    }
                }
            }
            e.re
        }
    }
}

/// The values of the `M` quantities `blocks` accumulates (no derivatives).
pub fn values<const M: usize>(n_vertices: usize, blocks: impl Fn(&mut Jets<M>)) -> [f64; M] {
    let mut j = Jets::new(Mode::Value, 3 * n_vertices);
    blocks(&mut j);
    j.value
}

fn add_scaled(out: &mut [f64], s: f64, v: &[f64]) {
    if s != 0.0 {
        for (o, x) in out.iter_mut().zip(v) {
            *o += s * x;
        }
    }
}

#[derive(Clone, Copy)]
enum Mode<const M: usize> {
    Value,
    Gradient,
    /// Accumulate gradients of every quantity and the Hessian of
    /// `Σ_a w_a y_a`.
    Hessian([f64; M]),
}

/// Accumulator of `M` intermediate quantities over a stencil's `n` local
/// degrees of freedom, filled by [`Jets::add`] inside [`compose`].
pub struct Jets<'h, const M: usize> {
    mode: Mode<M>,
    n: usize,
    value: [f64; M],
    /// `grad[a n + i] = ∂y_a/∂x_i` (gradient and Hessian modes).
    grad: Vec<f64>,
    /// `Σ_a w_a ∂²y_a/∂x_i∂x_j` at `[i n + j]` (Hessian mode; the
    /// caller's zeroed output).
    hess: &'h mut [f64],
}

impl<const M: usize> Jets<'_, M> {
    fn new(mode: Mode<M>, n: usize) -> Self {
        let grad = match mode {
            Mode::Value => Vec::new(),
            _ => vec![0.0; M * n],
        };
        Self {
            mode,
            n,
            value: [0.0; M],
            grad,
            hess: &mut [],
        }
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
        let rel = relative::<R>(verts, x);
        let n = self.n;
        match self.mode {
            Mode::Value => {
                let out = block.eval(&rel);
                for p in 0..P {
                    self.value[target[p]] += out[p];
                }
            }
            Mode::Gradient => {
                let d: [DualSVec64<R>; R] =
                    std::array::from_fn(|r| DualSVec64::<R>::from_re(rel[r]).derivative(r));
                let out = block.eval(&d);
                for p in 0..P {
                    let a = target[p];
                    self.value[a] += out[p].re;
                    if let Some(g) = out[p].eps.0.as_ref() {
                        scatter_gradient(g.as_slice(), verts, &mut self.grad[a * n..(a + 1) * n]);
                    }
                }
            }
            Mode::Hessian(w) => {
                let d: [Dual2SVec64<R>; R] =
                    std::array::from_fn(|r| Dual2SVec64::<R>::from_re(rel[r]).derivative(r));
                let out = block.eval(&d);
                let mut h = SMatrix::<f64, R, R>::zeros();
                let mut any = false;
                for p in 0..P {
                    let a = target[p];
                    self.value[a] += out[p].re;
                    if let Some(g) = out[p].v1.0.as_ref() {
                        scatter_gradient(g.as_slice(), verts, &mut self.grad[a * n..(a + 1) * n]);
                    }
                    if let Some(hp) = out[p].v2.0.as_ref() {
                        if w[a] != 0.0 {
                            h += hp * w[a];
                            any = true;
                        }
                    }
                }
                if any {
                    scatter_hessian::<R>(h.as_slice(), verts, n, self.hess);
                }
            }
        }
    }
}

impl<const M: usize> Jets<'_, M> {
    /// Like [`Jets::add`] for a block whose derivatives are given
    /// explicitly: `f(rel, want)` returns the `P` values, their Jacobian
    /// (`P × R`, in the relative coordinates; ignored for [`Want::Value`])
    /// and, for [`Want::Hessian`] (the outer derivatives of the outputs'
    /// targets as weights), the weighted Hessian `Σ_p w_p ∇²y_p` (`R × R`).
    pub fn add_explicit<const R: usize, const P: usize>(
        &mut self,
        f: impl Fn(&[f64; R], Want<'_, P>) -> ExplicitBlock<R, P>,
        verts: &[usize],
        x: &[f64],
        target: [usize; P],
    ) {
        let rel = relative::<R>(verts, x);
        let n = self.n;
        let weights: [f64; P] = match self.mode {
            Mode::Hessian(w) => std::array::from_fn(|p| w[target[p]]),
            _ => [0.0; P],
        };
        let want = match self.mode {
            Mode::Value => Want::Value,
            Mode::Gradient => Want::Jacobian,
            Mode::Hessian(_) => Want::Hessian(&weights),
        };
        let (v, jac, h) = f(&rel, want);
        for p in 0..P {
            self.value[target[p]] += v[p];
        }
        if matches!(self.mode, Mode::Value) {
            return;
        }
        for p in 0..P {
            let a = target[p];
            let g: [f64; R] = std::array::from_fn(|r| jac[(p, r)]);
            scatter_gradient(&g, verts, &mut self.grad[a * n..(a + 1) * n]);
        }
        if let Some(h) = h {
            scatter_hessian::<R>(h.as_slice(), verts, n, self.hess);
        }
    }
}

/// What [`Jets::add_explicit`] asks of an explicit block.
#[derive(Debug, Clone, Copy)]
pub enum Want<'a, const P: usize> {
    /// The values only (a Jacobian returned is ignored: zeros will do).
    Value,
    /// Values and Jacobian.
    Jacobian,
    /// Values, Jacobian and `Σ_p w_p ∇²y_p` for these weights.
    Hessian(&'a [f64; P]),
}

impl<'a, const P: usize> Want<'a, P> {
    /// The Hessian's weights, if a Hessian is wanted.
    pub fn weights(self) -> Option<&'a [f64; P]> {
        match self {
            Want::Hessian(w) => Some(w),
            _ => None,
        }
    }
}

/// What an explicit block returns: values, Jacobian, weighted Hessian.
pub type ExplicitBlock<const R: usize, const P: usize> =
    ([f64; P], SMatrix<f64, P, R>, Option<SMatrix<f64, R, R>>);

/// The relative coordinates `x_a − x_0` of `verts` (`verts.len() = R/3 + 1`).
fn relative<const R: usize>(verts: &[usize], x: &[f64]) -> [f64; R] {
    debug_assert_eq!(verts.len() * 3, R + 3);
    std::array::from_fn(|r| x[3 * verts[r / 3 + 1] + r % 3] - x[3 * verts[0] + r % 3])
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

/// Adds the Hessian `h` (`R × R` in the relative coordinates, symmetric,
/// column major) of a block on `verts` into the stencil Hessian `out`
/// (`n × n`, row major). With `rel = x_a − x_0`, the base vertex's rows
/// and columns are minus the sums over the other vertices:
/// `H[0d, ·] = −Σ_a h[(a, d), ·]`, `H[0d₁, 0d₂] = Σ_ab h[(a, d₁), (b, d₂)]`.
fn scatter_hessian<const R: usize>(h: &[f64], verts: &[usize], n: usize, out: &mut [f64]) {
    let k = R / 3 + 1;
    debug_assert_eq!(verts.len(), k);
    let r = R;
    let h = &h[..R * R];
    let v0 = 3 * verts[0];
    // column sums over the non-base vertices: cs[d][c] = Σ_a h[(a, d), c]
    let mut cs = [[0.0f64; R]; 3];
    for c in 0..r {
        for a in 0..k - 1 {
            for (d, row) in cs.iter_mut().enumerate() {
                row[c] += h[c * r + 3 * a + d];
            }
        }
    }
    let mut tt = [[0.0f64; 3]; 3];
    for d1 in 0..3 {
        for b in 0..k - 1 {
            for d2 in 0..3 {
                tt[d1][d2] += cs[d1][3 * b + d2];
            }
        }
    }
    for a in 1..k {
        let va = 3 * verts[a];
        for d1 in 0..3 {
            let ra = 3 * (a - 1) + d1;
            let row = &mut out[(va + d1) * n..(va + d1 + 1) * n];
            for b in 1..k {
                let vb = 3 * verts[b];
                for d2 in 0..3 {
                    row[vb + d2] += h[(3 * (b - 1) + d2) * r + ra];
                }
            }
            for d2 in 0..3 {
                row[v0 + d2] -= cs[d2][ra];
            }
        }
    }
    for d1 in 0..3 {
        let row = &mut out[(v0 + d1) * n..(v0 + d1 + 1) * n];
        for b in 1..k {
            let vb = 3 * verts[b];
            for d2 in 0..3 {
                row[vb + d2] -= cs[d1][3 * (b - 1) + d2];
            }
        }
        for d2 in 0..3 {
            row[v0 + d2] += tt[d1][d2];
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
            let mut g = vec![0.0; 9];
            let mut h = vec![0.0; 81];
            let v = compose(&Product, order, 3, &mut g, &mut h, |j: &mut Jets<2>| {
                j.add(&Test, &[0, 1, 2], x, [0, 1])
            });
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
}

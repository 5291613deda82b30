//! Functions of a triangle corner's Gram invariants, differentiated in the
//! corner's two edge vectors by hand-composed chain rule.
//!
//! Lives here: [`GramFunction`] (a function of `P = (u·u, v·v, u·v)`,
//! generic over the scalar type), [`GramJet`] (its values and first and
//! second derivatives in `P` by `num-dual` in 3 variables, with `∇P` over
//! the edge vectors), [`gram_block`] (the explicit block
//! [`crate::ad::Jets::add_explicit`] takes) and [`gram_values`].
//!
//! Every intrinsic quantity of a face seen from a corner — its angles,
//! cotangents, area, mixed area, right Cauchy–Green tensor — is a function
//! of the Gram matrix of `u = x_a − x_i`, `v = x_b − x_i`. `P` is bilinear
//! in `(u, v)`: `∇P` is linear and `∇²P` constant (`∇²(u·u) = 2I` on the `u`
//! block, `∇²(v·v) = 2I` on the `v` block, `∇²(u·v)` the identity coupling
//! `u` and `v`). So, with `F = f(P)`,
//!
//! `∇f = F_P ∇P`, `Σ_k w_k ∇²f_k = ∇Pᵀ (Σ_k w_k F_PP,k) ∇P + Σ_m s_m ∇²P_m`,
//! `s = Σ_k w_k F_P,k`,
//!
//! and `num-dual` works on 3 variables (13 numbers per second-order dual)
//! instead of the face's 6 (43 numbers): the Hessian assembly measured
//! 2.4× faster for the vertex bending terms and 3.4× for a membrane law
//! (docs/, Newton section). Tests compare every kernel built on it with
//! `num-dual` in the 6 variables directly.

use nalgebra::SMatrix;
use num_dual::{Dual2SVec64, DualSVec64};

use crate::ad::{ExplicitBlock, Scalar, Want};
use crate::geometry::dot3;

/// A function of the Gram invariants `p = [u·u, v·v, u·v]` of a corner's
/// edge vectors, with `P` outputs.
pub trait GramFunction<const P: usize> {
    fn eval<D: Scalar>(&self, p: &[D; 3]) -> [D; P];
}

/// Values and derivatives of a [`GramFunction`] at one corner.
pub struct GramJet<const P: usize> {
    /// `f_k(P)`.
    pub values: [f64; P],
    /// `∂f_k/∂P_m` (row `k`).
    pub fp: SMatrix<f64, P, 3>,
    /// `∂²f_k/∂P²` per output (second order only, zero otherwise).
    pub fpp: [SMatrix<f64, 3, 3>; P],
    /// `∇P` over `(u, v)`: rows `u·u, v·v, u·v`.
    pub jp: SMatrix<f64, 3, 6>,
}

impl<const P: usize> GramJet<P> {
    /// Evaluates `f` at the edge vectors `r = (u, v)`, with second
    /// derivatives when `second`.
    pub fn new<F: GramFunction<P>>(f: &F, r: &[f64; 6], second: bool) -> Self {
        let u = [r[0], r[1], r[2]];
        let v = [r[3], r[4], r[5]];
        let inv = [dot3(&u, &u), dot3(&v, &v), dot3(&u, &v)];
        let mut jp = SMatrix::<f64, 3, 6>::zeros();
        for d in 0..3 {
            jp[(0, d)] = 2.0 * u[d];
            jp[(1, 3 + d)] = 2.0 * v[d];
            jp[(2, d)] = v[d];
            jp[(2, 3 + d)] = u[d];
        }
        let mut fp = SMatrix::<f64, P, 3>::zeros();
        let mut fpp = [SMatrix::<f64, 3, 3>::zeros(); P];
        let values = if second {
            let d: [Dual2SVec64<3>; 3] =
                std::array::from_fn(|i| Dual2SVec64::from_re(inv[i]).derivative(i));
            let o = f.eval(&d);
            for (k, ok) in o.iter().enumerate() {
                if let Some(g) = ok.v1.0 {
                    fp.set_row(k, &g);
                }
                if let Some(h) = ok.v2.0 {
                    fpp[k] = h;
                }
            }
            std::array::from_fn(|k| o[k].re)
        } else {
            let d: [DualSVec64<3>; 3] =
                std::array::from_fn(|i| DualSVec64::from_re(inv[i]).derivative(i));
            let o = f.eval(&d);
            for (k, ok) in o.iter().enumerate() {
                if let Some(g) = ok.eps.0 {
                    fp.set_row(k, &g.transpose());
                }
            }
            std::array::from_fn(|k| o[k].re)
        };
        Self {
            values,
            fp,
            fpp,
            jp,
        }
    }

    /// `∂f_k/∂(u, v)`, `P × 6`.
    pub fn jacobian(&self) -> SMatrix<f64, P, 6> {
        self.fp * self.jp
    }

    /// `Σ_k w_k ∇²f_k` over `(u, v)` (needs a jet built with `second`).
    pub fn weighted_hessian(&self, w: &[f64; P]) -> SMatrix<f64, 6, 6> {
        let mut spp = SMatrix::<f64, 3, 3>::zeros();
        let mut sp = [0.0; 3];
        for (k, (wk, fpp)) in w.iter().zip(&self.fpp).enumerate() {
            spp += fpp * *wk;
            for (m, s) in sp.iter_mut().enumerate() {
                *s += wk * self.fp[(k, m)];
            }
        }
        let mut h = self.jp.transpose() * spp * self.jp;
        for d in 0..3 {
            h[(d, d)] += 2.0 * sp[0];
            h[(3 + d, 3 + d)] += 2.0 * sp[1];
            h[(d, 3 + d)] += sp[2];
            h[(3 + d, d)] += sp[2];
        }
        h
    }
}

/// `f` at the corner `r = (u, v)` as an explicit block: values, and the
/// Jacobian and weighted Hessian as `want` asks (values alone on `f64`).
pub fn gram_block<F: GramFunction<P>, const P: usize>(
    f: &F,
    r: &[f64; 6],
    want: Want<'_, P>,
) -> ExplicitBlock<6, P> {
    if let Want::Value = want {
        return (gram_values(f, r), SMatrix::zeros(), None);
    }
    let w = want.weights();
    let jet = GramJet::new(f, r, w.is_some());
    let h = w.map(|w| jet.weighted_hessian(w));
    (jet.values, jet.jacobian(), h)
}

/// The values of `f` at the corner `r = (u, v)`, no derivatives.
pub fn gram_values<F: GramFunction<P>, const P: usize>(f: &F, r: &[f64; 6]) -> [f64; P] {
    let u = [r[0], r[1], r[2]];
    let v = [r[3], r[4], r[5]];
    f.eval(&[dot3(&u, &u), dot3(&v, &v), dot3(&u, &v)])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ad::Block;

    /// An arbitrary smooth function of all three invariants, with two
    /// outputs, and the same written on the six coordinates.
    struct Mixed;
    impl GramFunction<2> for Mixed {
        fn eval<D: Scalar>(&self, p: &[D; 3]) -> [D; 2] {
            [
                (p[0] * p[1] - p[2] * p[2]).sqrt() / (p[0] + p[1]),
                p[2].sin() * p[0].ln() + p[1] * p[1],
            ]
        }
    }
    struct MixedDirect;
    impl Block<6, 2> for MixedDirect {
        fn eval<D: Scalar>(&self, r: &[D; 6]) -> [D; 2] {
            let u = [r[0], r[1], r[2]];
            let v = [r[3], r[4], r[5]];
            Mixed.eval(&[dot3(&u, &u), dot3(&v, &v), dot3(&u, &v)])
        }
    }

    /// The composed derivatives equal `num-dual` in the 6 coordinates.
    /// Fails with any `∇²P` term dropped or mis-scaled (e.g. `2 sp₀` →
    /// `sp₀`), or a transposed `∇P`.
    #[test]
    fn composed_derivatives_equal_direct_differentiation() {
        let w = [0.7, -1.3];
        for r in [
            [1.0, 0.1, -0.2, 0.4, 1.0, 0.3],
            [0.3, -0.8, 0.5, 1.2, 0.2, -0.4],
        ] {
            let (v, jac, h) = gram_block(&Mixed, &r, Want::Hessian(&w));
            let d: [Dual2SVec64<6>; 6] =
                std::array::from_fn(|i| Dual2SVec64::from_re(r[i]).derivative(i));
            let o = MixedDirect.eval(&d);
            let mut hd = SMatrix::<f64, 6, 6>::zeros();
            for k in 0..2 {
                assert!((v[k] - o[k].re).abs() < 1e-14);
                let g = o[k].v1.0.unwrap();
                for c in 0..6 {
                    assert!((jac[(k, c)] - g[c]).abs() < 1e-13, "output {k}, {c}");
                }
                hd += o[k].v2.0.unwrap() * w[k];
            }
            assert!((h.unwrap() - hd).amax() < 1e-12, "{} vs {hd}", h.unwrap());
            let (v1, jac1, none) = gram_block(&Mixed, &r, Want::Jacobian);
            assert!(none.is_none());
            assert_eq!(v1, v);
            assert!((jac1 - jac).amax() < 1e-15);
            let (v0, _, none) = gram_block(&Mixed, &r, Want::Value);
            assert!(none.is_none());
            assert!((v0[0] - v[0]).abs() < 1e-15 && (v0[1] - v[1]).abs() < 1e-14);
        }
    }
}

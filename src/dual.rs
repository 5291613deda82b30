//! Scalars the model crates' stencil kernels are generic over, and 3-vector
//! helpers on them: one definition for the continuum shell (`latcon-fem`)
//! and the ribbon (`latcon-ribbon`).
//!
//! Lives here: the [`Scalar`] bound (`f64` and `num-dual`'s first- and
//! second-order vector duals), a branch-free [`atan2`] valid for duals, and
//! small `[D; 3]` vector operations. A kernel is written once on these and
//! evaluated on plain `f64` (value), first-order duals (gradient) or
//! second-order duals (Hessian).

use num_dual::{DualNum, DualStruct};

/// `f64` or a `num-dual` vector dual with `f64` entries.
pub trait Scalar: DualNum<Primitive = f64> + DualStruct<Real = f64> + Copy {}
impl<T: DualNum<Primitive = f64> + DualStruct<Real = f64> + Copy> Scalar for T {}

/// A 3-vector of scalars.
pub type V3<D> = [D; 3];

/// `atan2(y, x)` with derivatives of every order wherever `(x, y) ≠ 0`:
/// the point is first rotated by its own angle `θ₀`, so the `atan`
/// argument vanishes at the evaluation point and its denominator is
/// `x₀² + y₀² > 0` (num-dual's `atan2` differentiates `atan(y/x)`, not
/// finite at `x = 0`).
pub fn atan2<D: Scalar>(y: D, x: D) -> D {
    let (y0, x0) = (y.re(), x.re());
    let t0 = y0.atan2(x0);
    D::from(t0) + ((y * x0 - x * y0) / (x * x0 + y * y0)).atan()
}

pub fn sub<D: Scalar>(a: V3<D>, b: V3<D>) -> V3<D> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub fn add<D: Scalar>(a: V3<D>, b: V3<D>) -> V3<D> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

pub fn scale<D: Scalar>(a: V3<D>, s: D) -> V3<D> {
    [a[0] * s, a[1] * s, a[2] * s]
}

pub fn dot<D: Scalar>(a: V3<D>, b: V3<D>) -> D {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub fn cross<D: Scalar>(a: V3<D>, b: V3<D>) -> V3<D> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub fn norm<D: Scalar>(a: V3<D>) -> D {
    dot(a, a).sqrt()
}

pub fn normalise<D: Scalar>(a: V3<D>) -> V3<D> {
    scale(a, norm(a).recip())
}

/// Point `k` of a flat local coordinate list (`x[3k..3k + 3]`).
pub fn point<D: Scalar>(x: &[D], k: usize) -> V3<D> {
    [x[3 * k], x[3 * k + 1], x[3 * k + 2]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::DualSVec64;

    /// The rotated `atan2` equals `f64::atan2` in every quadrant and its
    /// derivative is `(x dy − y dx)/(x² + y²)`, also at `x = 0` where
    /// `atan(y/x)` is not finite.
    #[test]
    fn atan2_value_and_derivative_in_every_quadrant() {
        for (y, x) in [
            (0.3, 1.0),
            (1.0, 0.0),
            (0.0, 1.0),
            (0.0, -1.0),
            (-1.0, 0.0),
            (0.3, -0.7),
            (0.5, -2.0),
            (-1.0, -0.1),
            (-2.0, 0.7),
        ] {
            let yd = DualSVec64::<2>::from_re(y).derivative(0);
            let xd = DualSVec64::<2>::from_re(x).derivative(1);
            let a = atan2(yd, xd);
            assert!((a.re - f64::atan2(y, x)).abs() < 1e-15);
            let g = a.eps.0.unwrap();
            let r2 = x * x + y * y;
            assert!((g[0] - x / r2).abs() < 1e-14, "d/dy at ({y}, {x})");
            assert!((g[1] + y / r2).abs() < 1e-14, "d/dx at ({y}, {x})");
        }
    }
}

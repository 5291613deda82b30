//! The objective minimisers see, and its implementation for [`Energy`].
//!
//! Lives here: [`Objective`] (value, gradient, optional sparse Hessian,
//! exact zero modes) and the impl for an assembled energy. Minimisers know
//! nothing else about the physics.

use crate::energy::{Energy, HessianOptions, SymmetricCsc};

/// A smooth function of `dim()` variables.
pub trait Objective: Sync {
    fn dim(&self) -> usize;

    /// Value at `x`.
    fn value(&self, x: &[f64]) -> f64;

    /// Value at `x`; writes the gradient into `g`.
    fn value_gradient(&self, x: &[f64], g: &mut [f64]) -> f64;

    /// Value, gradient (into `g`) and sparse Hessian, if available.
    fn value_gradient_hessian(
        &self,
        _x: &[f64],
        _g: &mut [f64],
        _options: HessianOptions,
    ) -> Option<(f64, SymmetricCsc)> {
        None
    }

    /// Orthonormal basis of exact zero modes at `x` (rigid motions of a
    /// free sheet). Newton removes them from its steps. Default: none.
    fn zero_modes(&self, _x: &[f64]) -> Vec<Vec<f64>> {
        Vec::new()
    }

    /// True if the objective splits as `E = E_stiff + E_soft` (for a thin
    /// sheet: stretching + bending) and implements the `*_scaled` methods
    /// below. Newton's stretching corrector and stiffness homotopy need
    /// it. Default: no split.
    fn splits(&self) -> bool {
        false
    }

    /// `E_stiff + soft_scale · E_soft` at `x`; `None` without a split.
    fn value_scaled(&self, _x: &[f64], _soft_scale: f64) -> Option<f64> {
        None
    }

    /// [`Objective::value_scaled`] with its gradient (into `g`).
    fn value_gradient_scaled(&self, _x: &[f64], _g: &mut [f64], _soft_scale: f64) -> Option<f64> {
        None
    }

    /// [`Objective::value_scaled`] with gradient and sparse Hessian, on
    /// the same sparsity pattern as
    /// [`Objective::value_gradient_hessian`] for every `soft_scale`.
    fn value_gradient_hessian_scaled(
        &self,
        _x: &[f64],
        _g: &mut [f64],
        _options: HessianOptions,
        _soft_scale: f64,
    ) -> Option<(f64, SymmetricCsc)> {
        None
    }
}

impl Objective for Energy {
    fn dim(&self) -> usize {
        Energy::dim(self)
    }
    fn value(&self, x: &[f64]) -> f64 {
        Energy::value(self, x)
    }
    fn value_gradient(&self, x: &[f64], g: &mut [f64]) -> f64 {
        Energy::value_gradient(self, x, g)
    }
    fn value_gradient_hessian(
        &self,
        x: &[f64],
        g: &mut [f64],
        options: HessianOptions,
    ) -> Option<(f64, SymmetricCsc)> {
        Some(Energy::value_gradient_hessian(self, x, g, options))
    }
    fn zero_modes(&self, x: &[f64]) -> Vec<Vec<f64>> {
        self.rigid_modes(x)
    }
    /// Stiff part: the stretching terms ([`crate::energy::Term::role`]).
    fn splits(&self) -> bool {
        self.has_stretching_split()
    }
    fn value_scaled(&self, x: &[f64], soft_scale: f64) -> Option<f64> {
        self.splits()
            .then(|| Energy::value_scaled(self, x, soft_scale))
    }
    fn value_gradient_scaled(&self, x: &[f64], g: &mut [f64], soft_scale: f64) -> Option<f64> {
        self.splits()
            .then(|| Energy::value_gradient_scaled(self, x, g, soft_scale))
    }
    fn value_gradient_hessian_scaled(
        &self,
        x: &[f64],
        g: &mut [f64],
        options: HessianOptions,
        soft_scale: f64,
    ) -> Option<(f64, SymmetricCsc)> {
        self.splits()
            .then(|| Energy::value_gradient_hessian_scaled(self, x, g, options, soft_scale))
    }
}

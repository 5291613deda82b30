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
}

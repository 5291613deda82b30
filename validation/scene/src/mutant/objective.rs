//! The objective a minimiser is handed under a mutant: the model's energy
//! itself, or under [`Mutant::NewtonHessianWithoutBending`] a wrapper
//! whose Hessians omit the bending-role terms (a term missing from the
//! Hessian assembly) while its values and gradients stay right.
//!
//! Lives here: [`MinimisedObjective`].

use latcon::energy::{Energy, HessianOptions, SymmetricCsc};
use latcon::minimise::Objective;

use super::Mutant;

/// What a run minimises: `energy`, with the Hessian defect of `mutant` if
/// it has one.
pub struct MinimisedObjective<'a> {
    energy: &'a Energy,
    /// Hessians from the stretching terms only (the energy must split;
    /// one that does not is left as it is).
    hessian_without_bending: bool,
}

impl<'a> MinimisedObjective<'a> {
    pub fn new(mutant: Option<Mutant>, energy: &'a Energy) -> Self {
        Self {
            energy,
            hessian_without_bending: mutant == Some(Mutant::NewtonHessianWithoutBending)
                && energy.has_stretching_split(),
        }
    }

    /// The stretching terms' Hessian at `x` (bending scaled by 0; the
    /// gradient it comes with is discarded).
    fn stretching_hessian(&self, x: &[f64], options: HessianOptions) -> SymmetricCsc {
        let mut scratch = vec![0.0; x.len()];
        self.energy
            .value_gradient_hessian_scaled(x, &mut scratch, options, 0.0)
            .1
    }
}

impl Objective for MinimisedObjective<'_> {
    fn dim(&self) -> usize {
        Objective::dim(self.energy)
    }
    fn value(&self, x: &[f64]) -> f64 {
        Objective::value(self.energy, x)
    }
    fn value_gradient(&self, x: &[f64], g: &mut [f64]) -> f64 {
        Objective::value_gradient(self.energy, x, g)
    }
    fn value_gradient_hessian(
        &self,
        x: &[f64],
        g: &mut [f64],
        options: HessianOptions,
    ) -> Option<(f64, SymmetricCsc)> {
        if !self.hessian_without_bending {
            return Objective::value_gradient_hessian(self.energy, x, g, options);
        }
        let value = Objective::value_gradient(self.energy, x, g);
        Some((value, self.stretching_hessian(x, options)))
    }
    fn zero_modes(&self, x: &[f64]) -> Vec<Vec<f64>> {
        Objective::zero_modes(self.energy, x)
    }
    fn splits(&self) -> bool {
        Objective::splits(self.energy)
    }
    fn value_scaled(&self, x: &[f64], soft_scale: f64) -> Option<f64> {
        Objective::value_scaled(self.energy, x, soft_scale)
    }
    fn value_gradient_scaled(&self, x: &[f64], g: &mut [f64], soft_scale: f64) -> Option<f64> {
        Objective::value_gradient_scaled(self.energy, x, g, soft_scale)
    }
    fn value_gradient_hessian_scaled(
        &self,
        x: &[f64],
        g: &mut [f64],
        options: HessianOptions,
        soft_scale: f64,
    ) -> Option<(f64, SymmetricCsc)> {
        if !self.hessian_without_bending {
            return Objective::value_gradient_hessian_scaled(
                self.energy,
                x,
                g,
                options,
                soft_scale,
            );
        }
        let value = Objective::value_gradient_scaled(self.energy, x, g, soft_scale)?;
        Some((value, self.stretching_hessian(x, options)))
    }
}

//! Newton's linear solve, direct or Krylov, behind one interface.
//!
//! Lives here: the choice [`LinearSolver`] (a scene's
//! `minimiser.linear_solver`) and `StepSolver`, which Newton's stepper,
//! corrector and trust region use to solve `(H + λI) d = b`: the sparse
//! Cholesky factorisation of `newton.rs` (exact; memory grows as the
//! factor's fill, 10.8 KB/vertex at 1.8·10⁵ vertices) or the IC(0)-
//! preconditioned conjugate gradients of `krylov.rs` (inexact; ~1.3
//! KB/vertex). `auto` takes the Krylov solve from
//! [`NewtonParams::krylov_above_vertices`] vertices on (docs/, Newton
//! section, for the measurement that set it).

use serde::{Deserialize, Serialize};

use super::krylov::ShiftedPcg;
use super::newton::{NewtonParams, ShiftedCholesky};
use super::run::Run;
use crate::energy::SymmetricCsc;

/// How Newton solves for its step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LinearSolver {
    /// Direct below [`NewtonParams::krylov_above_vertices`], Krylov from it.
    #[default]
    Auto,
    /// Sparse Cholesky of `H + λI` (exact steps).
    Direct,
    /// PCG with an IC(0) preconditioner (inexact steps, little memory).
    Krylov,
}

impl LinearSolver {
    /// Every choice, in a fixed order.
    pub const ALL: [LinearSolver; 3] = [Self::Auto, Self::Direct, Self::Krylov];

    pub fn as_str(self) -> &'static str {
        match self {
            LinearSolver::Auto => "auto",
            LinearSolver::Direct => "direct",
            LinearSolver::Krylov => "krylov",
        }
    }

    /// Whether a problem of `dim` unknowns (3 per vertex) gets the Krylov
    /// solve under `params`.
    pub fn is_krylov_for(self, dim: usize, params: &NewtonParams) -> bool {
        match self {
            LinearSolver::Auto => dim / 3 >= params.krylov_above_vertices,
            LinearSolver::Direct => false,
            LinearSolver::Krylov => true,
        }
    }
}

/// The solver of a Newton run (module doc).
pub(crate) enum StepSolver {
    Direct(ShiftedCholesky),
    Krylov(ShiftedPcg),
}

impl StepSolver {
    /// The solver `params` choose for `h` (values loaded).
    pub fn new(h: &SymmetricCsc, params: &NewtonParams) -> Self {
        if params.linear_solver.is_krylov_for(h.n, params) {
            StepSolver::Krylov(ShiftedPcg::new(h, params.krylov))
        } else {
            StepSolver::Direct(ShiftedCholesky::new(h))
        }
    }

    /// Loads the values of `h`.
    pub fn load(&mut self, h: &SymmetricCsc) {
        match self {
            StepSolver::Direct(s) => s.load(h),
            StepSolver::Krylov(s) => s.load(h),
        }
    }

    /// A solver of the same kind for another matrix of the same pattern.
    pub fn sibling(&self, h: &SymmetricCsc) -> Self {
        match self {
            StepSolver::Direct(s) => StepSolver::Direct(s.sibling(h)),
            StepSolver::Krylov(s) => StepSolver::Krylov(s.sibling(h)),
        }
    }

    /// Prepares solves with `H + shift·I`; `false` if the direct
    /// factorisation finds it not positive definite (or the Krylov
    /// preconditioner cannot be built).
    pub fn factor(&mut self, shift: f64) -> bool {
        match self {
            StepSolver::Direct(s) => s.factor(shift),
            StepSolver::Krylov(s) => s.factor(shift),
        }
    }

    /// Frees what the last [`StepSolver::factor`] built, once its solves
    /// are done (the next `factor` rebuilds it from the loaded matrix,
    /// bit for bit): the Krylov preconditioner. The direct factor is kept:
    /// its storage is the numeric workspace every factorisation reuses.
    pub fn release_factor(&mut self) {
        if let StepSolver::Krylov(s) = self {
            s.release_factor();
        }
    }

    /// Frees the loaded matrix as well (Krylov: its lower triangle),
    /// until the next [`StepSolver::load`]: the corrector's solver between
    /// corrections. A no-op on the direct solver (its values live in the
    /// factorisation's workspace).
    pub fn release(&mut self) {
        if let StepSolver::Krylov(s) = self {
            s.release();
        }
    }

    /// Bytes of values the Krylov solver holds now, `(matrix, factor)`;
    /// `None` for the direct one (its memory is its factor's, in the run's
    /// peak).
    #[cfg(test)]
    pub fn krylov_held_bytes(&self) -> Option<(usize, usize)> {
        match self {
            StepSolver::Krylov(s) => Some(s.held_bytes()),
            StepSolver::Direct(_) => None,
        }
    }

    /// Solves `(H + shift·I) d = b` in place (exactly, or inexactly with
    /// iterates off `modes`), counting Krylov iterations in `run`; `false`
    /// if the Krylov solve met non-positive curvature.
    pub fn solve(&mut self, b: &mut [f64], modes: &[Vec<f64>], run: &mut Run<'_>) -> bool {
        match self {
            StepSolver::Direct(s) => {
                s.solve_in_place(b);
                true
            }
            StepSolver::Krylov(s) => {
                let before = s.iterations;
                let ok = s.solve_in_place(b, modes);
                run.krylov_iterations += s.iterations - before;
                ok
            }
        }
    }
}

/// Default of [`NewtonParams::krylov_above_vertices`] (docs/, Newton
/// section: where the direct factor stops fitting).
pub const KRYLOV_ABOVE_VERTICES: usize = 750_000;

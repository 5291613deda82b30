//! latcon-ribbon: the inextensible developable ribbon, the third model of
//! latcon (issue 14; docs/design.md §11).
//!
//! A discrete closed centreline `x_0 … x_{N−1}` with one director `d_j` per
//! edge (the ribbon's in-surface width direction), flipped once round the
//! loop for a Möbius band. Energy per length from developable-ribbon
//! theory with bending stiffness `D`:
//!
//! * [`RibbonEnergy::Sadowsky`]: the corrected narrow-strip density
//!   (Freddi, Hornung, Mora & Paroni 2016), `(D w/2) ∫ Q̄(κ, τ) ds`;
//! * [`RibbonEnergy::Wunderlich`]: the finite-width functional
//!   `(D w/2) ∫ Q̄ F(w η'/2) ds`, `F(x) = atanh(x)/x`, regularised
//!   ([`density`]);
//!
//! with the geodesic curvature held at zero and the edge lengths fixed by
//! stiff penalties ([`Penalties`]).
//!
//! Modules: [`dual`] (AD scalars), [`density`] (the densities), [`frame`]
//! (discrete frame and strains), [`kernel`] (stencil AD), [`terms`] (core
//! energy terms), [`model`] (spec, assembly, objective), [`start`]
//! (starts from the Sadowsky-type band), [`measure`] (κ, τ, η along the
//! centreline, switching points), [`surface`] (the reconstructed
//! developable surface). Depends on the core `latcon` only.

pub mod density;
pub mod frame;
pub mod kernel;
pub mod measure;
pub mod model;
pub mod solve;
pub mod start;
pub mod surface;
pub mod terms;

use serde::{Deserialize, Serialize};

pub use measure::{centreline_strains, switching_points, NodeStrains, SwitchingPoints};
pub use model::{Closure, Penalties, RibbonError, RibbonModel, RibbonSpec, MAX_NODES, MIN_NODES};
pub use solve::{minimise_ribbon, PenaltyStage};
pub use start::{sadowsky_start, RibbonStart};
pub use surface::{developable_surface, RibbonSurface};

/// Which ribbon energy (scene key `ribbon.energy`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RibbonEnergy {
    /// Corrected Sadowsky (narrow strip), the default.
    #[default]
    Sadowsky,
    /// Wunderlich (finite width), regularised.
    Wunderlich,
}

impl RibbonEnergy {
    /// Every ribbon energy, in a fixed order.
    pub const ALL: [RibbonEnergy; 2] = [RibbonEnergy::Sadowsky, RibbonEnergy::Wunderlich];

    pub fn name(self) -> &'static str {
        match self {
            RibbonEnergy::Sadowsky => "sadowsky",
            RibbonEnergy::Wunderlich => "wunderlich",
        }
    }
}

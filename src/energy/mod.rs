//! Energies as sums of local kernels over stencils, and their assembly.
//!
//! Lives here: the [`Term`] trait (one kernel over a stencil list), the
//! [`Energy`] sum with its shared assembly routine, and the sparse symmetric
//! matrix type Hessians come in. Physics lives in the model crates
//! (`latcon-lattice`, `latcon-fem`); a new constitutive law is one `Term`
//! implementation there plus one registration.

pub mod assembly;
pub mod sparse;
pub mod term;
#[cfg(any(test, feature = "testing"))]
pub mod testing;

pub use assembly::{rigid_modes, rigid_modes_of, Energy, HessianOptions, TermValue, WeightedTerm};
pub use sparse::SymmetricCsc;
pub use term::{EnergyPart, Order, PartSums, StencilShare, Term, TermRole};

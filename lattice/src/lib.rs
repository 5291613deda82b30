//! latcon-lattice: the spring-lattice model of the paper (eq. E_01):
//! `E = (k_l/2) Σ_springs (r − r0)² + (kθ/2) Σ_triplets (θ − π)²`.
//!
//! * [`springs`] — linear springs on edges, exact gradient and Hessian;
//! * [`angular_springs`] — angular springs on straight triplets, exact and
//!   smooth at `θ = π` (no `acos`, docs/design.md §5);
//! * [`dihedral_springs`] — Seung–Nelson dihedral bending springs on
//!   hinges, an alternative lattice bending term;
//! * [`bending`] — the registry of bending interactions (angular,
//!   dihedral);
//! * [`model`] — the model on a mesh: terms, moduli, `Ψ, Ψ_s, Ψ_b`.
//!
//! Every kernel (springs, angular springs, dihedral springs) is a
//! [`latcon::energy::Term`], assembled by the core's one
//! shared routine.

pub mod angular_springs;
pub mod bending;
pub mod dihedral_springs;
pub mod model;
pub mod springs;

pub use angular_springs::{bend_angle, AngularSprings};
pub use bending::LatticeBending;
pub use model::{LatticeEnergies, LatticeModel, LatticeTerms};
pub use springs::Springs;

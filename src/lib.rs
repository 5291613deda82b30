//! latcon core: the pieces both models share.
//!
//! * [`geometry`] — triangle areas, flat and in space.
//! * [`mesh`] — orientation-free triangle meshes and the lattice generators
//!   (strip, annulus, Möbius band, patches), docs/design.md §3.
//! * [`embed`] — closed-form initial shapes (flat, helix, sphere, saddle,
//!   the Sadowsky-type developable Möbius band, twisted annulus), docs/design.md §4.
//! * [`energy`] — the local-kernel trait and the one assembly routine for
//!   value, gradient and sparse Hessian.
//! * [`minimise`] — CG, FIRE, L-BFGS and Newton on any objective.
//! * [`measure`] — centreline curvature and torsion, strains and per-vertex
//!   densities, Kabsch alignment, self-intersection tests (docs/design.md §8).
//! * [`io`] — atomic file writes, VTK `.vtu` and JSON output.
//!
//! Dependencies point down: the model crates (`latcon-lattice`,
//! `latcon-fem`, `latcon-ribbon`) build on this one, the validation layer
//! on all of them. The core holds no global state: what a caller perturbs
//! (rest lengths, triplet stiffness, the reference area of a mesh; the
//! point a minimiser hands back, through its observer) is passed in.

pub mod dual;
pub mod embed;
pub mod energy;
pub mod geometry;
pub mod io;
pub mod measure;
pub mod mesh;
pub mod minimise;
pub mod vec3;

/// `√3`, which appears in every lattice formula.
pub const SQRT3: f64 = 1.732_050_807_568_877_2;

//! Integration tests of latcon-fem, one binary with modules by test kind:
//! finite-difference checks of every kernel, orientation invariance,
//! closed forms (cylinder, sphere, saddle, Gauss–Bonnet, dilatation), and
//! the lattice-vs-continuum comparison on a cylinder, and the hand-derived
//! closed forms of the wrapped lattice's one-ring and of the hinge shape
//! operator on inscribed meshes that those tests compare with.

mod closed_forms;
mod cylinder_ring;
mod derivatives;
mod inscribed;
mod lattice_comparison;
mod model;
mod orientation;
mod support;

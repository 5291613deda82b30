//! Integration tests of latcon-fem, one binary with modules by test kind:
//! finite-difference checks of every kernel, orientation invariance,
//! closed forms (cylinder, sphere, saddle, Gauss–Bonnet, dilatation), and
//! the lattice-vs-continuum comparison on a cylinder.

mod closed_forms;
mod derivatives;
mod lattice_comparison;
mod model;
mod orientation;
mod support;

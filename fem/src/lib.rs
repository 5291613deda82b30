//! latcon-fem: the continuum model (discrete-shell Canham–Helfrich bending
//! plus membrane laws) evaluated on the lattice's own meshes.
//!
//! Skeleton until the continuum issue: the crate exists so the workspace
//! layout of DESIGN §10 is in place; it defines no energy yet.

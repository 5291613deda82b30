//! latcon-validation: scenes, checks, reports, and the `latcon` binary.
//!
//! * [`checks`] — numerical checks of the SI's lattice → continuum claims
//!   (moduli, helix, dilatation, graphene);
//! * [`scene`] — the TOML scene schema, built-in scenes, overrides, validation;
//! * [`run`] — one scene from mesh to written results;
//! * [`sweep`] — `latcon sweep` (many cases, resumable, shardable) and
//!   `latcon merge`;
//! * [`study`] — the Möbius study: the paper's claims, mesh convergence,
//!   speed against accuracy, failure maps, paper-like figures;
//! * [`cli`] — the command line;
//! * [`panics`] — panics inside a check or case reported as errors.

pub mod checks;
pub mod cli;
pub mod export;
pub mod harness;
pub mod mutant;
pub mod panics;
pub mod run;
pub mod scene;
pub mod study;
pub mod sweep;

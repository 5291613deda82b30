//! latcon-cli: the `latcon` command line, the report driver and the
//! LAMMPS export — the top of the validation layer.
//!
//! * [`cli`] — the command line (`run`, `scenes`, `sweep`, `merge`,
//!   `report`, `export-lammps`);
//! * [`harness`] — `latcon report`: every check, the built-in scenes and the
//!   Möbius study into one report, and the rerun under each mutant;
//! * [`export`] — a lattice scene as LAMMPS data and input files.
//!
//! The layers below: latcon-study (the Möbius study and sweeps),
//! latcon-checks (the numerical checks), latcon-scene (scenes and runs),
//! latcon-moduli (the lattice's moduli measured), latcon-report (the report
//! kit); then the model crates and the core.

pub mod cli;
pub mod export;
pub mod harness;

//! latcon-validation: scenes, checks, reports, and the `latcon` binary.

pub mod cli;

//! latcon-validation: scenes, checks, reports, and the `latcon` binary.
//!
//! * [`scene`] — the TOML scene schema, built-in scenes, overrides, validation;
//! * [`run`] — one scene from mesh to written results;
//! * [`sweep`] — `latcon sweep` (many cases, resumable, shardable) and
//!   `latcon merge`;
//! * [`report`] — `latcon report`;
//! * [`cli`] — the command line.

pub mod cli;
pub mod report;
pub mod run;
pub mod scene;
pub mod sweep;

//! Minimisers for any [`Objective`]: nonlinear CG, FIRE, L-BFGS, Newton.
//!
//! Lives here: the shared objective trait, result/stop types, and (one file
//! each) the algorithms.

pub mod objective;
pub mod report;

pub use objective::Objective;
pub use report::{HistoryEntry, MinimiseResult, StopCriteria, StopReason};

//! The Möbius study: the paper's Möbius-band results re-run with both
//! models on identical meshes, its claims evaluated, mesh convergence,
//! speed against accuracy, failure maps and paper-like figures
//! (Kleiman, Hinz & Fried, main §3, §5; SI §2, §3.3).
//!
//! Entry point: [`mobius_study`] runs the study's sweeps (resumable: a
//! rerun into the same directory skips finished cases) and returns report
//! [`Section`]s (claims table, Möbius energies, failure map, speed vs
//! accuracy, mesh convergence, figures), [`Erratum`]s for the claims the
//! measurements contradict, and every number as JSON.
//!
//! Lives here, one job per file:
//! * [`plan`] — the sweeps of each [`StudySize`];
//! * [`cases`] — the case table read from the sweeps (and quantities
//!   recomputed from the final states);
//! * [`claims`] — the claim evaluators (pure);
//! * [`minimality`] — the study's consistency check across `k` (the
//!   premise of an identity the paper states as a finding);
//! * [`rules`] — the declared thresholds and rules, with when each was set;
//! * [`convergence`] — observed order, Richardson extrapolation;
//! * [`speed`] — speed against accuracy, Pareto front, recommendations;
//! * [`scaling`] — Newton's time per iteration and peak memory against
//!   mesh size (one `latcon run` process per point, after the sweeps);
//! * [`failures`] — outcome categories, the failure map;
//! * [`pairs`] — lattice vs continuum and start vs start shape distances;
//! * [`figures`] — the paper-like charts;
//! * [`branches`] — branches of equilibria in k from stored case states
//!   (their states join C14);
//! * [`error`] — [`StudyError`], the one error type of the study and its
//!   sweeps.
//!
//! Output layout under `out`: `sweeps/<size>-<sweep>/` holds each sweep
//! (its `cases/`, `results.json`, `timings.json`, `states/*.f64` final
//! positions and `vtk/*.vtu` final shapes with point fields).
//!
//! This file: the study's output types ([`StudyOutput`], [`StudyData`]);
//! [`run`] runs the sweeps ([`mobius_study`]), [`analyse`] turns the rows
//! into every analysis, [`sections`] into the report's sections.

pub mod branches;
pub mod cases;
pub mod claims;
pub mod conditioning;
pub mod convergence;
pub mod error;
pub mod failures;
pub mod figures;
pub mod findings;
pub mod minimality;
pub mod pairs;
pub mod plan;
pub mod rules;
pub mod scaling;
pub mod speed;
pub mod sweep;

mod analyse;
mod run;
mod sections;

pub use error::StudyError;
pub use run::{mobius_study, StudyOptions};

use serde::Serialize;

pub use plan::StudySize;

use cases::{a_label, k_label, CaseRow};
use latcon_report::charts::{Axis, ChartSpec, LineChart, ScatterChart, Series, SeriesStyle};
use latcon_report::{Block, Datum, Section, Table};
use plan::Role;

/// What the study hands to the report.
#[derive(Debug, Clone)]
pub struct StudyOutput {
    /// In order: claims table, Möbius energies, failure map, branches in
    /// k, speed vs accuracy, mesh convergence, figures.
    pub sections: Vec<Section>,
    /// Claims the measurements contradict.
    pub errata: Vec<latcon_report::Erratum>,
    /// Speed against accuracy at each `k` (also in `data`).
    pub speed: Vec<speed::SpeedAtK>,
    /// Its sentences for the report's opening section, computed from its
    /// claims and speed results ([`findings::study_findings`]).
    pub findings: Vec<String>,
    /// Every case and every analysis (serialised into the report's
    /// `results.json`).
    pub data: StudyData,
}

/// Every case and every analysis of the study, as the report records them.
#[derive(Debug, Clone, Serialize)]
pub struct StudyData {
    pub size: &'static str,
    /// Seconds spent (absent until the study has run).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wall_time: Option<WallTime>,
    pub sweeps: Vec<SweepRun>,
    pub performance: Performance,
    pub cases: Vec<CaseRow>,
    pub claims: Vec<claims::Claim>,
    pub consistency: [claims::Claim; 1],
    pub rules: Vec<rules::Rule>,
    pub convergence: convergence::ConvergenceStudy,
    pub speed: Vec<speed::SpeedAtK>,
    /// Newton's cost against mesh size.
    pub scaling: scaling::ScalingSeries,
    pub failures: failures::FailureMap,
    pub pairs: Pairs,
    /// The branches in k (issue 12 item 5).
    pub branches: Vec<branches::BandBranch>,
}

/// The study's wall times (s).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct WallTime {
    pub sweeps: f64,
    /// The scaling series' child runs.
    pub scaling: f64,
    /// The branches in k.
    pub branches: f64,
    pub analysis: f64,
    pub total: f64,
}

/// Shape pairs: lattice against continuum, start against start.
#[derive(Debug, Clone, Serialize)]
pub struct Pairs {
    pub lattice_vs_continuum: Vec<pairs::ModelPair>,
    pub starts: Vec<pairs::StartPair>,
}

/// The paper-resolution lattice sweep's timing (deliverable 9).
#[derive(Debug, Clone, Serialize)]
pub struct Performance {
    /// The paper-resolution `m`.
    pub m: Option<usize>,
    pub bands: usize,
    /// Bands whose `k` is a power of ten.
    pub decade_bands: usize,
    pub decade_bands_case_time: f64,
    pub all_bands_case_time: f64,
    /// This run's wall time of the sweep (`None`: no case ran now).
    pub sweep_wall_time: Option<f64>,
    pub sweep_ran_cases: Option<usize>,
    pub converged: usize,
}

/// One sweep as it ran.
#[derive(Debug, Clone, Serialize)]
pub struct SweepRun {
    pub key: String,
    pub role: Role,
    pub method: String,
    pub budget: Option<usize>,
    pub dir: String,
    pub fingerprint: String,
    pub cases: usize,
    pub ran: usize,
    pub skipped: usize,
    pub failed: usize,
    /// Wall time of this run of the sweep (s): skipped cases cost nothing.
    pub elapsed: f64,
    /// Sum of the cases' own wall times (s), whenever they ran.
    pub case_time: f64,
}

/// Cases run at once: one per core (each single-threaded).
pub(crate) fn sweep_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

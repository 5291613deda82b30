//! Reports: the document model and its renderers, plus `latcon report`.
//!
//! * [`model`] — the serialisable report document (sections, blocks,
//!   checks, errata, summary);
//! * [`charts`] — SVG charts from plain data (plotters, SVG backend);
//! * [`html`] — one self-contained, offline `index.html`;
//! * [`markdown`] — `report.md` (GitHub-flavoured);
//! * [`json`] — `results.json` (every number in the report, as data);
//! * [`write`] — all of the above into a report directory;
//! * [`format`] — number formatting and escaping helpers;
//! * [`error`] — [`ReportError`], the kit's one error type;
//!
//! The kit is content-independent: checks and sweeps build a [`Report`]
//! and call [`write_report`]; nothing here knows what is being validated.

pub mod charts;
pub mod error;
pub mod format;
pub mod html;
pub mod json;
pub mod markdown;
pub mod model;
pub mod sample;
pub mod serde_num;
#[cfg(test)]
mod testutil;
pub mod write;

pub use error::ReportError;
pub use format::{fmt_num, fmt_num_sig};
pub use model::{
    Block, ChartRef, CheckRow, Datum, Erratum, Report, Section, Standing, Summary, Table,
    Tolerance, Verdict,
};
pub use write::{write_report, write_report_with, ReportFiles};

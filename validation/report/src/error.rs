//! The report kit's error: [`ReportError`], what failed while drawing a
//! chart, writing a report directory, or reading a `results.json` value
//! back. Every variant's `Display` is the message the kit has always
//! given; the lower error (I/O, plotters, serde) is its `source()` or,
//! where the message is that error's own, passed through.

use std::io;
use std::path::PathBuf;

use plotters::drawing::DrawingAreaErrorKind;

use crate::json::FORMAT;

/// What failed in the report kit.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A file or directory of the report could not be written.
    #[error("cannot write {}: {source}", path.display())]
    Write {
        path: PathBuf,
        #[source]
        source: io::Error,
    },
    /// `results.json` could not be serialised or written.
    #[error("cannot write {}: {source}", path.display())]
    WriteJson {
        path: PathBuf,
        #[source]
        source: latcon::io::OutputError,
    },
    /// plotters could not draw a chart (an error of its SVG backend, or
    /// of a layout); the chart becomes an SVG that states it.
    #[error(transparent)]
    Draw(#[from] DrawingAreaErrorKind<io::Error>),
    /// The value read back has no `format` member equal to [`FORMAT`].
    #[error("not a {} document", FORMAT)]
    NotAReport,
    /// The value read back is a report document without its `report`.
    #[error("no `report` member")]
    NoReportMember,
    /// The `report` member does not deserialise into a `Report`.
    #[error(transparent)]
    Parse(#[from] serde_json::Error),
}

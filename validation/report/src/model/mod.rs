//! The report document model: what a validation report says, independent of
//! how it is rendered.
//!
//! A [`Report`] is a title, a list of [`Erratum`] entries and a list of
//! [`Section`]s made of [`Block`]s (paragraphs, tables, charts, images,
//! check tables, key–value lists). Producers (checks, sweeps) build these
//! values; `html`, `markdown` and `json` render them. The whole model is
//! `Serialize + Deserialize`, and every number a renderer shows is a number
//! in the model ([`Datum::Number`], chart data in [`ChartSpec`]), so
//! `results.json` carries data, not only rendered text.
//!
//! The [`Summary`] (counts of pass/fail and verdicts, the table of all
//! checks) is derived from the [`CheckRow`]s of every section by
//! [`Report::summary`]; renderers put it first.
//!
//! Identifiers (`Section::id`, `CheckRow::id`, `Erratum::id`, `ChartRef::name`)
//! become HTML anchors and file names after [`slug`]; [`Report::problems`]
//! lists duplicates. The kit knows no physics: ids, titles and numbers are
//! whatever the producer puts in.

use serde::{Deserialize, Serialize};

use super::charts::ChartSpec;
use super::format::{fmt_num, slug};
use super::serde_num::f64_or_str;

/// A whole report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Report {
    pub title: String,
    /// Who/what produced it, e.g. `"latcon 0.1.0 (git abc123), 2025-01-01"`.
    pub generated_by: String,
    /// Discrepancies between a source (paper) and what was measured; rendered
    /// as its own section right after the summary.
    #[serde(default)]
    pub errata: Vec<Erratum>,
    pub sections: Vec<Section>,
    /// The first `lead_sections` sections (a headline) are rendered before
    /// the summary; the rest after the errata.
    #[serde(default)]
    pub lead_sections: usize,
}

/// One section: a heading, an introduction and content blocks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Section {
    /// Stable identifier (anchor `sec-<id>` in HTML).
    pub id: String,
    pub title: String,
    /// Markdown-ish plain text: paragraphs separated by blank lines, lines
    /// starting with `- ` are list items, `` `code` `` spans. No other markup.
    #[serde(default)]
    pub intro: String,
    #[serde(default)]
    pub blocks: Vec<Block>,
}

/// A piece of section content.
///
/// (Chart blocks are large; a report holds tens of blocks, so they are not
/// boxed, keeping `Block::Chart(ChartRef { .. })` simple to write.)
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", content = "data", rename_all = "snake_case")]
pub enum Block {
    /// Markdown-ish plain text, as [`Section::intro`].
    Paragraph(String),
    Table(Table),
    Chart(ChartRef),
    /// An existing image file: path relative to the report directory, caption.
    /// SVG files are inlined into `index.html`, raster images embedded as
    /// `data:` URIs, so the page stays a single offline file.
    Image(String, String),
    CheckTable(Vec<CheckRow>),
    KeyValues(Vec<(String, Datum)>),
}

/// A plain table of data.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Table {
    #[serde(default)]
    pub caption: String,
    pub columns: Vec<String>,
    /// Row-major; a row shorter than `columns` is padded with [`Datum::Null`].
    pub rows: Vec<Vec<Datum>>,
}

/// A chart in the report: `charts/<name>.svg`, drawn from `spec` (which is
/// also the chart's data in `results.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChartRef {
    /// File stem (sanitised with [`slug`]; duplicates get `-2`, `-3`, … suffixes).
    pub name: String,
    #[serde(default)]
    pub caption: String,
    pub spec: ChartSpec,
}

impl ChartRef {
    pub fn new(name: impl Into<String>, caption: impl Into<String>, spec: ChartSpec) -> Self {
        ChartRef {
            name: name.into(),
            caption: caption.into(),
            spec,
        }
    }

    /// The chart as a report block.
    pub fn block(name: impl Into<String>, caption: impl Into<String>, spec: ChartSpec) -> Block {
        Block::Chart(ChartRef::new(name, caption, spec))
    }
}

/// A value in a table cell, key–value list, check or erratum.
///
/// JSON form is untagged: `null`, `true`, `3`, `0.5`, `"NaN"`, `"text"`.
/// (The strings `"NaN"`, `"inf"`, `"-inf"` read back as numbers.)
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(untagged)]
pub enum Datum {
    #[default]
    Null,
    Bool(bool),
    Int(i64),
    Number(#[serde(with = "f64_or_str")] f64),
    Text(String),
}

impl Datum {
    /// The number, if this is one (`Int` converted).
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Datum::Number(x) => Some(*x),
            Datum::Int(i) => Some(*i as f64),
            _ => None,
        }
    }

    /// Display text: numbers via [`fmt_num`], `Null` as `—`.
    pub fn display(&self) -> String {
        match self {
            Datum::Null => "—".into(),
            Datum::Bool(true) => "yes".into(),
            Datum::Bool(false) => "no".into(),
            Datum::Int(i) => i.to_string(),
            Datum::Number(x) => fmt_num(*x),
            Datum::Text(s) => s.clone(),
        }
    }
}

impl From<f64> for Datum {
    fn from(x: f64) -> Self {
        Datum::Number(x)
    }
}
impl From<i64> for Datum {
    fn from(x: i64) -> Self {
        Datum::Int(x)
    }
}
impl From<usize> for Datum {
    fn from(x: usize) -> Self {
        i64::try_from(x).map_or(Datum::Number(x as f64), Datum::Int)
    }
}
impl From<bool> for Datum {
    fn from(x: bool) -> Self {
        Datum::Bool(x)
    }
}
impl From<&str> for Datum {
    fn from(x: &str) -> Self {
        Datum::Text(x.into())
    }
}
impl From<String> for Datum {
    fn from(x: String) -> Self {
        Datum::Text(x)
    }
}
impl<T: Into<Datum>> From<Option<T>> for Datum {
    fn from(x: Option<T>) -> Self {
        x.map_or(Datum::Null, Into::into)
    }
}

/// How a claim came out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    Holds,
    Fails,
    Inconclusive,
}

impl Verdict {
    pub fn label(self) -> &'static str {
        match self {
            Verdict::Holds => "holds",
            Verdict::Fails => "fails",
            Verdict::Inconclusive => "inconclusive",
        }
    }
}

/// The acceptance band of a check.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Tolerance {
    /// `|measured − expected| ≤ t`.
    Absolute(#[serde(with = "f64_or_str")] f64),
    /// `|measured − expected| ≤ t·|expected|`.
    Relative(#[serde(with = "f64_or_str")] f64),
    /// Anything else, described in words (e.g. `"observed order ≥ 1.8"`).
    Text(String),
    /// No tolerance (a qualitative check).
    None,
}

impl Tolerance {
    /// Display text (`abs. 1e-6`, `rel. 0.001`, the text, or `—`).
    pub fn display(&self) -> String {
        match self {
            Tolerance::Absolute(t) => format!("abs. {}", fmt_num(*t)),
            Tolerance::Relative(t) => format!("rel. {}", fmt_num(*t)),
            Tolerance::Text(s) => s.clone(),
            Tolerance::None => "—".into(),
        }
    }

    /// Whether `measured` is within this tolerance of `expected`; `None` for
    /// text/no tolerance or non-numeric data. Non-finite values never pass.
    pub fn accepts(&self, expected: &Datum, measured: &Datum) -> Option<bool> {
        let (e, m) = (expected.as_f64()?, measured.as_f64()?);
        let d = (m - e).abs();
        match self {
            Tolerance::Absolute(t) => Some(d <= *t),
            Tolerance::Relative(t) => Some(d <= *t * e.abs()),
            Tolerance::Text(_) | Tolerance::None => None,
        }
    }
}

/// One check: a claim with its expected and measured values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CheckRow {
    /// Stable identifier, unique in the report (anchor `check-<id>`).
    pub id: String,
    pub title: String,
    pub expected: Datum,
    pub measured: Datum,
    pub tolerance: Tolerance,
    /// Measured within tolerance of expected.
    pub pass: bool,
    /// Whether the claim behind the check holds.
    pub verdict: Verdict,
    #[serde(default)]
    pub note: String,
    /// Whether the row counts as an independent fact ([`Standing`]).
    #[serde(default)]
    pub standing: Standing,
}

/// Whether a check row counts as an independent fact of the report.
///
/// A report is worth the number of independent facts it can get wrong:
/// [`Summary`] counts the [`Standing::Counted`] rows only; a row that is
/// an algebraic function of counted rows is shown (under the row it
/// restates, with the algebra) but not counted, and a number reported for
/// reading, on which no pass/fail statement is possible, is its own
/// category.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Standing {
    /// A fact no other counted row measures.
    #[default]
    Counted,
    /// A number for reading, with no verdict (a qualitative claim, a
    /// measurement the report shows but cannot judge): never counted.
    Informational,
    /// An algebraic function of counted rows' quantities (`restates`, the
    /// row it is shown under): not counted.
    Derived {
        /// The counted row it is shown under.
        restates: String,
        /// The algebra that makes it a restatement.
        algebra: String,
    },
}

impl Standing {
    /// Whether the row is counted among the independent facts.
    pub fn is_counted(&self) -> bool {
        matches!(self, Standing::Counted)
    }

    /// What the report says about a row that is not counted; empty for a
    /// counted row.
    pub fn note(&self) -> String {
        match self {
            Standing::Counted => String::new(),
            Standing::Informational => {
                "informational (not counted): a number for reading, no verdict".into()
            }
            Standing::Derived { restates, algebra } => {
                format!("derived from {restates} (not counted): {algebra}")
            }
        }
    }
}

/// `|measured − expected|` and, for non-zero expected, that over `|expected|`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Deviation {
    #[serde(with = "f64_or_str")]
    pub absolute: f64,
    pub relative: Option<f64>,
}

impl CheckRow {
    /// The note as the tables show it: what its standing says (for a row
    /// that is not counted), then the note.
    pub fn shown_note(&self) -> String {
        match (self.standing.note(), self.note.is_empty()) {
            (s, _) if s.is_empty() => self.note.clone(),
            (s, true) => s,
            (s, false) => format!("{s} — {}", self.note),
        }
    }

    /// The verdict as the summary table shows it: the label, marked for a
    /// row that is not counted.
    pub fn verdict_shown(&self) -> String {
        match self.standing {
            Standing::Counted => self.verdict.label().into(),
            Standing::Informational => "informational".into(),
            Standing::Derived { .. } => format!("{} (derived)", self.verdict.label()),
        }
    }

    /// The deviation, when expected and measured are both numbers.
    pub fn deviation(&self) -> Option<Deviation> {
        let (e, m) = (self.expected.as_f64()?, self.measured.as_f64()?);
        let absolute = (m - e).abs();
        let relative = (e != 0.0 && absolute.is_finite()).then(|| absolute / e.abs());
        Some(Deviation { absolute, relative })
    }

    /// Display text of the deviation that matches the tolerance kind
    /// (relative for [`Tolerance::Relative`], absolute otherwise), or `—`.
    pub fn deviation_display(&self) -> String {
        match (self.deviation(), &self.tolerance) {
            (None, _) => "—".into(),
            (Some(d), Tolerance::Relative(_)) => match d.relative {
                Some(r) => format!("rel. {}", fmt_num(r)),
                None => format!("abs. {}", fmt_num(d.absolute)),
            },
            (Some(d), _) => format!("abs. {}", fmt_num(d.absolute)),
        }
    }
}

/// A discrepancy between a printed value and a measured one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Erratum {
    /// Stable identifier (anchor `erratum-<id>`); may equal a check's id.
    pub id: String,
    /// The claim as stated in the source.
    pub claim: String,
    /// The value as printed in the source.
    pub printed: Datum,
    /// What was measured instead.
    pub measured: Datum,
    pub verdict: Verdict,
    /// Where in the source, e.g. `"Table 1, row 3"` or `"eq. (12)"`.
    pub location: String,
    #[serde(default)]
    pub note: String,
}

/// Counts and the table of all checks, built by [`Report::summary`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Counted rows ([`Standing::Counted`]): the independent facts; the
    /// pass/fail and verdict counts are over these.
    pub checks: usize,
    /// Rows derived from counted ones (restatements, shown, not counted).
    #[serde(default)]
    pub derived: usize,
    /// Numbers for reading, with no verdict (not counted).
    #[serde(default)]
    pub informational: usize,
    pub passed: usize,
    pub failed: usize,
    pub holds: usize,
    pub fails: usize,
    pub inconclusive: usize,
    pub errata: usize,
    pub rows: Vec<SummaryRow>,
}

/// One check in the summary, with where it lives.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SummaryRow {
    pub section_id: String,
    pub section_title: String,
    /// HTML anchor of the check (`check-<id>`).
    pub anchor: String,
    pub check: CheckRow,
    /// Computed from expected/measured (also shown in the tables).
    pub deviation: Option<Deviation>,
}

impl Report {
    pub fn new(title: impl Into<String>, generated_by: impl Into<String>) -> Self {
        Report {
            title: title.into(),
            generated_by: generated_by.into(),
            errata: Vec::new(),
            sections: Vec::new(),
            lead_sections: 0,
        }
    }

    /// Every check row with its section, in document order.
    pub fn checks(&self) -> impl Iterator<Item = (&Section, &CheckRow)> {
        self.sections.iter().flat_map(|s| {
            s.blocks
                .iter()
                .flat_map(move |b| match b {
                    Block::CheckTable(rows) => rows.as_slice(),
                    _ => &[],
                })
                .map(move |r| (s, r))
        })
    }

    /// Every chart in document order.
    pub fn charts(&self) -> impl Iterator<Item = &ChartRef> {
        self.sections
            .iter()
            .flat_map(|s| s.blocks.iter())
            .filter_map(|b| match b {
                Block::Chart(c) => Some(c),
                _ => None,
            })
    }

    /// Chart file paths relative to the report directory (`charts/<name>.svg`),
    /// one per [`Report::charts`] entry, in the same order, made unique.
    pub fn chart_files(&self) -> Vec<String> {
        let mut seen = std::collections::HashSet::new();
        self.charts()
            .map(|c| {
                let stem = slug(&c.name, "chart");
                let mut name = stem.clone();
                let mut k = 2;
                while !seen.insert(name.clone()) {
                    name = format!("{stem}-{k}");
                    k += 1;
                }
                format!("charts/{name}.svg")
            })
            .collect()
    }

    /// The summary: counts and all checks.
    pub fn summary(&self) -> Summary {
        let mut s = Summary {
            checks: 0,
            derived: 0,
            informational: 0,
            passed: 0,
            failed: 0,
            holds: 0,
            fails: 0,
            inconclusive: 0,
            errata: self.errata.len(),
            rows: Vec::new(),
        };
        for (sec, row) in self.checks() {
            match row.standing {
                Standing::Counted => {
                    s.checks += 1;
                    // an inconclusive check neither passes nor fails
                    if row.pass {
                        s.passed += 1;
                    } else if row.verdict != Verdict::Inconclusive {
                        s.failed += 1;
                    }
                    match row.verdict {
                        Verdict::Holds => s.holds += 1,
                        Verdict::Fails => s.fails += 1,
                        Verdict::Inconclusive => s.inconclusive += 1,
                    }
                }
                Standing::Derived { .. } => s.derived += 1,
                Standing::Informational => s.informational += 1,
            }
            s.rows.push(SummaryRow {
                section_id: sec.id.clone(),
                section_title: sec.title.clone(),
                anchor: check_anchor(&row.id),
                check: row.clone(),
                deviation: row.deviation(),
            });
        }
        s
    }

    /// Things a producer should fix (duplicate or empty ids, chart names that
    /// collide); rendering still works, with de-duplicated file names.
    pub fn problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        let mut dup = |kind: &str, ids: Vec<String>| {
            let mut seen = std::collections::HashSet::new();
            for id in ids {
                if id.trim().is_empty() {
                    out.push(format!("empty {kind} id"));
                } else if !seen.insert(id.clone()) {
                    out.push(format!("duplicate {kind} id `{id}`"));
                }
            }
        };
        dup(
            "section",
            self.sections.iter().map(|s| slug(&s.id, "s")).collect(),
        );
        dup(
            "check",
            self.checks().map(|(_, r)| slug(&r.id, "c")).collect(),
        );
        dup(
            "erratum",
            self.errata.iter().map(|e| slug(&e.id, "e")).collect(),
        );
        dup(
            "chart",
            self.charts().map(|c| slug(&c.name, "chart")).collect(),
        );
        for c in self.charts() {
            for w in c.spec.warnings() {
                out.push(format!("chart `{}`: {w}", c.name));
            }
        }
        out
    }
}

impl Section {
    pub fn new(id: impl Into<String>, title: impl Into<String>) -> Self {
        Section {
            id: id.into(),
            title: title.into(),
            intro: String::new(),
            blocks: Vec::new(),
        }
    }

    pub fn with_intro(mut self, intro: impl Into<String>) -> Self {
        self.intro = intro.into();
        self
    }

    pub fn with_block(mut self, block: Block) -> Self {
        self.blocks.push(block);
        self
    }
}

/// HTML anchor of a section.
pub fn section_anchor(id: &str) -> String {
    format!("sec-{}", slug(id, "s"))
}

/// HTML anchor of a check.
pub fn check_anchor(id: &str) -> String {
    format!("check-{}", slug(id, "c"))
}

/// HTML anchor of an erratum.
pub fn erratum_anchor(id: &str) -> String {
    format!("erratum-{}", slug(id, "e"))
}

#[cfg(test)]
mod tests;

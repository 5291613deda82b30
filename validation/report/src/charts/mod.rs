//! SVG charts from plain data, drawn with plotters' SVG backend.
//!
//! Four kinds, each a serialisable spec plus a function returning SVG text:
//!
//! * [`line_chart`] — named series on linear or log axes, horizontal
//!   reference lines, legend ([`LineChart`]);
//! * [`scatter_chart`] — grouped points, optionally highlighting the Pareto
//!   front (both coordinates minimised) with a step line: the
//!   speed-vs-accuracy chart ([`ScatterChart`], [`pareto_front`]);
//! * [`heatmap`] — a rows × columns grid of categorical outcomes with a
//!   colour legend and optional per-cell text: the failure heatmap
//!   ([`Heatmap`]);
//! * [`field_heatmap`] — a scalar field on scattered 2D points, drawn as
//!   coloured triangles or dots with a colour bar, linear or log colour
//!   scale ([`FieldHeatmap`]);
//! * [`shape_view`] — a triangle mesh in 3-D from two (or more) viewing
//!   directions, depth-sorted, shaded and coloured by a scalar field with
//!   a colour bar ([`ShapeView`]).
//!
//! [`ChartSpec`] wraps any of them (it is what a report's chart block holds);
//! [`write_chart`] writes an SVG file atomically.
//!
//! Conventions: sizes are fixed pixel sizes in the spec; fonts are CSS
//! pixels of `sans-serif` emitted as SVG `<text>` (no font files, no
//! fontconfig: plotters' `ttf` feature is off). Data that cannot be drawn —
//! non-finite values, non-positive values on a log axis or log colour scale,
//! mismatched lengths, bad indices — is left out and *flagged*: it is listed
//! by the spec's `warnings()` and printed as a red footer line in the chart
//! itself. Nothing here panics on bad data.

mod axis;
mod colour;
mod colour_bar;
mod draw;
mod field;
mod heatmap;
mod line;
mod scatter;
mod shape;

use std::io;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

pub use field::field_heatmap;
pub use heatmap::heatmap;
pub use line::line_chart;
pub use scatter::{pareto_front, scatter_chart};
pub use shape::{shape_view, PanelFit, ShapeView, ViewDir};

use super::format::slug;
use super::serde_num::{f64_or_str, opt_pair, vec_f64, vec_pair};

/// Axis scale.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Scale {
    #[default]
    Linear,
    /// Base-10 logarithmic; needs positive data.
    Log,
}

/// One axis of a chart.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Axis {
    pub label: String,
    #[serde(default)]
    pub scale: Scale,
    /// Fixed `[lo, hi]`; `None` fits the data (with a small margin).
    #[serde(default, with = "opt_pair")]
    pub range: Option<[f64; 2]>,
}

impl Axis {
    pub fn linear(label: impl Into<String>) -> Self {
        Axis {
            label: label.into(),
            scale: Scale::Linear,
            range: None,
        }
    }

    pub fn log(label: impl Into<String>) -> Self {
        Axis {
            label: label.into(),
            scale: Scale::Log,
            range: None,
        }
    }

    pub fn with_range(mut self, lo: f64, hi: f64) -> Self {
        self.range = Some([lo, hi]);
        self
    }
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum SeriesStyle {
    Line,
    Markers,
    #[default]
    LineAndMarkers,
}

/// One named data series (`x[i]`, `y[i]` pairs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Series {
    pub name: String,
    #[serde(with = "vec_f64")]
    pub x: Vec<f64>,
    #[serde(with = "vec_f64")]
    pub y: Vec<f64>,
    #[serde(default)]
    pub style: SeriesStyle,
}

impl Series {
    pub fn new(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            name: name.into(),
            x,
            y,
            style: SeriesStyle::default(),
        }
    }

    pub fn with_style(mut self, style: SeriesStyle) -> Self {
        self.style = style;
        self
    }
}

/// A labelled horizontal reference line at `y`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RefLine {
    #[serde(with = "f64_or_str")]
    pub y: f64,
    pub label: String,
}

fn default_width() -> u32 {
    820
}
fn default_height() -> u32 {
    500
}

/// A line chart.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LineChart {
    pub title: String,
    pub x: Axis,
    pub y: Axis,
    pub series: Vec<Series>,
    #[serde(default)]
    pub ref_lines: Vec<RefLine>,
    #[serde(default = "default_width")]
    pub width: u32,
    #[serde(default = "default_height")]
    pub height: u32,
}

impl LineChart {
    /// An empty chart with linear axes, 820 × 500 px.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        LineChart {
            title: title.into(),
            x: Axis::linear(x_label),
            y: Axis::linear(y_label),
            series: Vec::new(),
            ref_lines: Vec::new(),
            width: default_width(),
            height: default_height(),
        }
    }

    pub fn with_series(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }

    pub fn with_ref_line(mut self, y: f64, label: impl Into<String>) -> Self {
        self.ref_lines.push(RefLine {
            y,
            label: label.into(),
        });
        self
    }

    /// What will be left out of the drawing, and why.
    pub fn warnings(&self) -> Vec<String> {
        line::warnings(self)
    }
}

/// Which scatter points get a text label.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum PointLabels {
    None,
    /// Only the points on the Pareto front.
    #[default]
    Pareto,
    All,
}

/// One scatter point: coordinates, a label (e.g. the configuration) and a
/// group (colour/marker; e.g. the method).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScatterPoint {
    #[serde(with = "f64_or_str")]
    pub x: f64,
    #[serde(with = "f64_or_str")]
    pub y: f64,
    #[serde(default)]
    pub label: String,
    #[serde(default)]
    pub group: String,
}

/// A scatter chart, by default log–log with the Pareto front highlighted.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScatterChart {
    pub title: String,
    pub x: Axis,
    pub y: Axis,
    pub points: Vec<ScatterPoint>,
    /// Highlight the Pareto-optimal points (minimising x and y).
    #[serde(default)]
    pub pareto: bool,
    #[serde(default)]
    pub labels: PointLabels,
    #[serde(default = "default_width")]
    pub width: u32,
    #[serde(default = "default_height")]
    pub height: u32,
}

impl ScatterChart {
    /// An empty log–log chart with the Pareto front on, 820 × 500 px.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        ScatterChart {
            title: title.into(),
            x: Axis::log(x_label),
            y: Axis::log(y_label),
            points: Vec::new(),
            pareto: true,
            labels: PointLabels::default(),
            width: default_width(),
            height: default_height(),
        }
    }

    pub fn with_point(
        mut self,
        x: f64,
        y: f64,
        label: impl Into<String>,
        group: impl Into<String>,
    ) -> Self {
        self.points.push(ScatterPoint {
            x,
            y,
            label: label.into(),
            group: group.into(),
        });
        self
    }

    /// Indices into `points` of the Pareto front among the drawable points,
    /// sorted by x (see [`pareto_front`]).
    pub fn front(&self) -> Vec<usize> {
        scatter::front_of(self)
    }

    pub fn warnings(&self) -> Vec<String> {
        scatter::warnings(self)
    }
}

/// A category of a categorical heatmap; `color` is `#rrggbb` (palette if `None`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Category {
    pub name: String,
    #[serde(default)]
    pub color: Option<String>,
}

impl Category {
    pub fn new(name: impl Into<String>, color: Option<&str>) -> Self {
        Category {
            name: name.into(),
            color: color.map(str::to_string),
        }
    }
}

/// One heatmap cell: its category (by name) and optional text.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HeatCell {
    pub category: String,
    #[serde(default)]
    pub text: Option<String>,
}

/// A categorical heatmap: `cells[r][c]` for row `rows[r]`, column `cols[c]`
/// (`None`: no outcome, drawn grey). Every category is listed once in the
/// legend: the declared ones in order, then undeclared names found in cells
/// (flagged), then "no data" if a cell is `None`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Heatmap {
    pub title: String,
    pub row_label: String,
    pub col_label: String,
    pub rows: Vec<String>,
    pub cols: Vec<String>,
    pub categories: Vec<Category>,
    pub cells: Vec<Vec<Option<HeatCell>>>,
    #[serde(default = "default_width")]
    pub width: u32,
    #[serde(default = "default_height")]
    pub height: u32,
}

impl Heatmap {
    pub fn warnings(&self) -> Vec<String> {
        heatmap::warnings(self)
    }
}

/// Whether field values sit on the points or on the triangles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ValuesAt {
    /// `values[i]` belongs to `points[i]`; a triangle gets the mean of its
    /// corners in colour-scale space.
    #[default]
    Points,
    /// `values[t]` belongs to `triangles[t]`.
    Triangles,
}

/// A scalar field on scattered 2D points (e.g. a quantity on a flattened
/// strip), drawn as coloured triangles (if `triangles` is non-empty) or dots.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FieldHeatmap {
    pub title: String,
    pub x: Axis,
    pub y: Axis,
    #[serde(with = "vec_pair")]
    pub points: Vec<[f64; 2]>,
    #[serde(with = "vec_f64")]
    pub values: Vec<f64>,
    #[serde(default)]
    pub triangles: Vec<[usize; 3]>,
    #[serde(default)]
    pub values_at: ValuesAt,
    /// Label of the colour bar.
    pub value_label: String,
    #[serde(default)]
    pub color_scale: Scale,
    /// Fixed colour range; `None` fits the data.
    #[serde(default, with = "opt_pair")]
    pub value_range: Option<[f64; 2]>,
    /// Same data units per pixel on x and y (ranges are widened to fit).
    #[serde(default)]
    pub equal_aspect: bool,
    /// Dot radius when drawing points (no triangles).
    #[serde(default = "default_radius")]
    pub point_radius: u32,
    #[serde(default = "default_width")]
    pub width: u32,
    #[serde(default = "default_height")]
    pub height: u32,
}

fn default_radius() -> u32 {
    3
}

impl FieldHeatmap {
    /// A point field with linear x/y axes and colour scale, 820 × 500 px.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        value_label: impl Into<String>,
        points: Vec<[f64; 2]>,
        values: Vec<f64>,
    ) -> Self {
        FieldHeatmap {
            title: title.into(),
            x: Axis::linear(x_label),
            y: Axis::linear(y_label),
            points,
            values,
            triangles: Vec::new(),
            values_at: ValuesAt::Points,
            value_label: value_label.into(),
            color_scale: Scale::Linear,
            value_range: None,
            equal_aspect: false,
            point_radius: default_radius(),
            width: default_width(),
            height: default_height(),
        }
    }

    pub fn with_triangles(mut self, triangles: Vec<[usize; 3]>, values_at: ValuesAt) -> Self {
        self.triangles = triangles;
        self.values_at = values_at;
        self
    }

    /// Sets `equal_aspect` and a height at which the data fills the width
    /// at equal units per pixel (at least 160 px).
    pub fn fit_height(mut self) -> Self {
        self.equal_aspect = true;
        self.height = field::fitted_height(&self);
        self
    }

    pub fn warnings(&self) -> Vec<String> {
        field::warnings(self)
    }
}

/// Any chart, as held by a report's chart block (`"type"` tag in JSON).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum ChartSpec {
    Line(LineChart),
    Scatter(ScatterChart),
    Heatmap(Heatmap),
    Field(FieldHeatmap),
    Shape(ShapeView),
}

impl ChartSpec {
    /// The SVG text.
    pub fn render(&self) -> String {
        match self {
            ChartSpec::Line(c) => line_chart(c),
            ChartSpec::Scatter(c) => scatter_chart(c),
            ChartSpec::Heatmap(c) => heatmap(c),
            ChartSpec::Field(c) => field_heatmap(c),
            ChartSpec::Shape(c) => shape_view(c),
        }
    }

    /// Data left out of the drawing, and why.
    pub fn warnings(&self) -> Vec<String> {
        match self {
            ChartSpec::Line(c) => c.warnings(),
            ChartSpec::Scatter(c) => c.warnings(),
            ChartSpec::Heatmap(c) => c.warnings(),
            ChartSpec::Field(c) => c.warnings(),
            ChartSpec::Shape(c) => c.warnings(),
        }
    }

    pub fn title(&self) -> &str {
        match self {
            ChartSpec::Line(c) => &c.title,
            ChartSpec::Scatter(c) => &c.title,
            ChartSpec::Heatmap(c) => &c.title,
            ChartSpec::Field(c) => &c.title,
            ChartSpec::Shape(c) => &c.title,
        }
    }
}

/// Writes `svg` to `dir/<name>.svg` atomically (creating `dir`); `name` is
/// sanitised with [`slug`] and may already end in `.svg`. Returns the path.
pub fn write_chart(dir: &Path, name: &str, svg: &str) -> io::Result<PathBuf> {
    let stem = name.strip_suffix(".svg").unwrap_or(name);
    let path = dir.join(format!("{}.svg", slug(stem, "chart")));
    std::fs::create_dir_all(dir)?;
    latcon::io::write_atomic(&path, svg.as_bytes())?;
    Ok(path)
}

/// Counts for a "n points left out" warning.
fn plural(n: usize, one: &str, many: &str) -> String {
    if n == 1 {
        format!("1 {one}")
    } else {
        format!("{n} {many}")
    }
}

#[cfg(test)]
mod tests;

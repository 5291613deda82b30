//! [`field_heatmap`]: a scalar field on scattered 2D points, drawn as
//! coloured triangles (given a triangle list) or coloured dots, with a
//! viridis colour bar on a linear or log scale.
//!
//! Values that the colour scale cannot show (NaN, non-positive on a log
//! scale) are drawn grey and counted in the warnings; so are points with
//! non-finite coordinates, bad triangle indices and length mismatches.
//! Adjacent triangles get a hairline stroke of their own fill colour so
//! anti-aliasing leaves no visible seams.

use plotters::prelude::*;

use super::axis::{build_axis, colour_scale, AxisCoord};
use super::colour::{viridis, NO_VALUE};
use super::colour_bar::{self, Ticks};
use super::draw::{footer, footer_height, mesh, no_data, render_svg, title, xy_chart, TITLE_H};
use super::{plural, FieldHeatmap, Scale, ValuesAt};

/// Width of the colour bar band on the right (vertical bar).
const BAR_BAND_W: u32 = 120;
/// Height of the colour bar band at the bottom (horizontal bar).
const BAR_BAND_H: u32 = 58;
/// Right margin when the bar is at the bottom.
const RIGHT_PAD: u32 = 16;
/// Pixels taken around the plotting area by `xy_chart` (margins + label areas).
const FRAME_W: f64 = 10.0 * 2.0 + 74.0;
const FRAME_H: f64 = 10.0 * 2.0 + 48.0;
/// Plot heights below this put the colour bar under the plot (wide strips).
const MIN_VERTICAL_BAR_H: f64 = 216.0;

/// Where the colour bar goes and the plotting area size that leaves.
#[derive(Debug, Clone, Copy)]
struct Layout {
    horizontal: bool,
    pw: f64,
    ph: f64,
}

fn layout(width: u32, height: u32, n_warnings: usize) -> Layout {
    let avail = height as f64 - TITLE_H as f64 - footer_height(n_warnings) as f64 - FRAME_H;
    let horizontal = avail < MIN_VERTICAL_BAR_H;
    let (band_w, band_h) = if horizontal {
        (RIGHT_PAD, BAR_BAND_H)
    } else {
        (BAR_BAND_W, 0)
    };
    Layout {
        horizontal,
        pw: (width as f64 - band_w as f64 - FRAME_W).max(10.0),
        ph: (avail - band_h as f64).max(10.0),
    }
}

enum Item {
    /// Triangle corners and colour-scale position (NaN: no value).
    Tri([usize; 3], f64),
    Dot(usize, f64),
}

struct Prepared {
    x: AxisCoord,
    y: AxisCoord,
    scale: AxisCoord,
    items: Vec<Item>,
    warnings: Vec<String>,
}

fn prepare(c: &FieldHeatmap) -> Prepared {
    let mut warnings = Vec::new();
    let (xlog, ylog) = (c.x.scale == Scale::Log, c.y.scale == Scale::Log);
    let clog = c.color_scale == Scale::Log;
    let point_ok: Vec<bool> = c
        .points
        .iter()
        .map(|&[x, y]| x.is_finite() && y.is_finite() && (!xlog || x > 0.0) && (!ylog || y > 0.0))
        .collect();
    let bad_points = point_ok.iter().filter(|ok| !**ok).count();
    if bad_points > 0 {
        warnings.push(format!(
            "{} omitted (non-finite, or ≤ 0 on a log axis)",
            plural(bad_points, "point", "points")
        ));
    }
    let expected_values = match c.values_at {
        ValuesAt::Points => c.points.len(),
        ValuesAt::Triangles if c.triangles.is_empty() => c.points.len(),
        ValuesAt::Triangles => c.triangles.len(),
    };
    if c.values.len() != expected_values {
        warnings.push(format!(
            "{} values for {expected_values} {}; missing values drawn grey",
            c.values.len(),
            match c.values_at {
                ValuesAt::Triangles if !c.triangles.is_empty() => "triangles",
                _ => "points",
            }
        ));
    }
    let value_ok = |v: f64| v.is_finite() && (!clog || v > 0.0);
    let used: Vec<f64> = c.values.iter().copied().take(expected_values).collect();
    let nan = used.iter().filter(|v| v.is_nan()).count();
    let unshowable = used
        .iter()
        .filter(|v| !v.is_nan() && !value_ok(**v))
        .count();
    if nan > 0 {
        warnings.push(format!(
            "{} drawn grey",
            plural(nan, "NaN value", "NaN values")
        ));
    }
    if unshowable > 0 {
        warnings.push(format!(
            "{} drawn grey{}",
            plural(unshowable, "value", "values"),
            if clog {
                " (non-positive or infinite on a log colour scale)"
            } else {
                " (infinite)"
            }
        ));
    }
    let scale = colour_scale(&used, clog, c.value_range, &mut warnings);
    let t = |v: Option<&f64>| match v {
        Some(&v) if value_ok(v) => scale.frac(v).clamp(0.0, 1.0),
        _ => f64::NAN,
    };
    let mut items = Vec::new();
    if c.triangles.is_empty() {
        for (i, ok) in point_ok.iter().enumerate() {
            if *ok {
                items.push(Item::Dot(i, t(c.values.get(i))));
            }
        }
    } else {
        let (mut bad_index, mut skipped) = (0, 0);
        for (k, tri) in c.triangles.iter().enumerate() {
            if tri.iter().any(|&i| i >= c.points.len()) {
                bad_index += 1;
                continue;
            }
            if tri.iter().any(|&i| !point_ok[i]) {
                skipped += 1;
                continue;
            }
            let tv = match c.values_at {
                ValuesAt::Triangles => t(c.values.get(k)),
                ValuesAt::Points => tri.iter().map(|&i| t(c.values.get(i))).sum::<f64>() / 3.0,
            };
            items.push(Item::Tri(*tri, tv));
        }
        if bad_index > 0 {
            warnings.push(format!(
                "{} with a point index out of range omitted",
                plural(bad_index, "triangle", "triangles")
            ));
        }
        if skipped > 0 {
            warnings.push(format!(
                "{} on omitted points not drawn",
                plural(skipped, "triangle", "triangles")
            ));
        }
    }
    let good = || {
        c.points
            .iter()
            .zip(&point_ok)
            .filter(|(_, ok)| **ok)
            .map(|(p, _)| p)
    };
    let mut x = build_axis(&c.x, good().map(|p| p[0]), "x", &mut warnings);
    let mut y = build_axis(&c.y, good().map(|p| p[1]), "y", &mut warnings);
    if c.equal_aspect {
        if xlog || ylog {
            warnings.push("equal_aspect ignored on log axes".into());
        } else {
            let Layout { pw, ph, .. } = layout(c.width, c.height, warnings.len());
            let (ux, uy) = ((x.hi - x.lo) / pw, (y.hi - y.lo) / ph);
            if ux > uy {
                let half = ux * ph / 2.0;
                let m = (y.lo + y.hi) / 2.0;
                (y.lo, y.hi) = (m - half, m + half);
            } else {
                let half = uy * pw / 2.0;
                let m = (x.lo + x.hi) / 2.0;
                (x.lo, x.hi) = (m - half, m + half);
            }
        }
    }
    Prepared {
        x,
        y,
        scale,
        items,
        warnings,
    }
}

pub(super) fn warnings(c: &FieldHeatmap) -> Vec<String> {
    prepare(c).warnings
}

/// Height at which the data fills the chart width at equal units per pixel
/// (the colour bar goes under wide, flat plots; at least 160 px).
pub(super) fn fitted_height(c: &FieldHeatmap) -> u32 {
    let mut probe = c.clone();
    probe.equal_aspect = false;
    let p = prepare(&probe);
    let n = p.warnings.len();
    let aspect = (p.y.hi - p.y.lo) / (p.x.hi - p.x.lo);
    let frame = FRAME_H + TITLE_H as f64 + footer_height(n) as f64;
    // Horizontal bar: plot as wide as possible.
    let pw = c.width as f64 - RIGHT_PAD as f64 - FRAME_W;
    let ph = pw * aspect;
    let h = if ph + (BAR_BAND_H as f64) < MIN_VERTICAL_BAR_H {
        ph + BAR_BAND_H as f64 + frame
    } else {
        let pw = c.width as f64 - BAR_BAND_W as f64 - FRAME_W;
        (pw * aspect).max(MIN_VERTICAL_BAR_H) + frame
    };
    h.clamp(160.0, 4000.0).round() as u32
}

fn colour_of(t: f64) -> RGBColor {
    if t.is_nan() {
        NO_VALUE
    } else {
        viridis(t)
    }
}

/// The SVG text of a field heatmap.
pub fn field_heatmap(c: &FieldHeatmap) -> String {
    let p = prepare(c);
    let svg = render_svg(c.width, c.height, |root| {
        let (w, _) = root.dim_in_pixel();
        let fh = footer(root, &p.warnings)?;
        title(root, &c.title)?;
        let lay = layout(c.width, c.height, p.warnings.len());
        let body = if lay.horizontal {
            root.margin(TITLE_H, fh + BAR_BAND_H, 0, RIGHT_PAD)
        } else {
            root.margin(TITLE_H, fh, 0, BAR_BAND_W)
        };
        let mut chart = xy_chart(&body, p.x, p.y)?;
        mesh(&mut chart, &c.x.label, &c.y.label)?;
        let r = c.point_radius.clamp(1, 50) as i32;
        for item in &p.items {
            match item {
                Item::Tri(tri, t) => {
                    let pts: Vec<(i32, i32)> = tri
                        .iter()
                        .map(|&i| chart.backend_coord(&(c.points[i][0], c.points[i][1])))
                        .collect();
                    root.draw(&Polygon::new(pts, colour_of(*t).filled()))?;
                }
                Item::Dot(i, t) => {
                    let at = chart.backend_coord(&(c.points[*i][0], c.points[*i][1]));
                    root.draw(&Circle::new(at, r, colour_of(*t).filled()))?;
                }
            }
        }
        if p.items.is_empty() {
            no_data(root, &chart)?;
        }
        let (xr, yr) = chart.plotting_area().get_pixel_range();
        if lay.horizontal {
            let (_, h) = root.dim_in_pixel();
            let y0 = h as i32 - (fh + BAR_BAND_H) as i32 + 6;
            colour_bar::horizontal(root, &p.scale, &c.value_label, (xr.start, xr.end), y0)
        } else {
            colour_bar::vertical(
                root,
                &p.scale,
                &c.value_label,
                Ticks::Axis,
                w as i32 - BAR_BAND_W as i32,
                (yr.start, yr.end),
            )
        }
    });
    seal_seams(&svg)
}

/// Adds a hairline stroke in the fill colour to every filled polygon.
pub(super) fn seal_seams(svg: &str) -> String {
    let mut out = String::with_capacity(svg.len() + svg.len() / 4);
    for line in svg.split_inclusive('\n') {
        let fill = line
            .strip_prefix("<polygon ")
            .and_then(|rest| rest.split_once(" fill=\""))
            .and_then(|(_, after)| after.split_once('"'))
            .map(|(colour, _)| colour);
        match (fill, line.trim_end().strip_suffix("/>")) {
            (Some(colour), Some(body)) => {
                out.push_str(body);
                out.push_str(&format!(" stroke=\"{colour}\" stroke-width=\"0.6\"/>\n"));
            }
            _ => out.push_str(line),
        }
    }
    out
}

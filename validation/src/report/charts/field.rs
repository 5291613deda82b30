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
use plotters::style::text_anchor::{HPos, VPos};

use super::axis::{build_axis, pad_range, AxisCoord};
use super::colour::{viridis, NO_VALUE};
use super::draw::{
    fit_text, font_at, footer, mesh, no_data, render_svg, text, title, xy_chart, BLACKISH, GREY,
    LABEL_PX, TICK_PX, TITLE_H,
};
use super::{plural, FieldHeatmap, Scale, ValuesAt};
use crate::report::format::fmt_num;

/// Width of the colour bar band on the right.
const BAR_BAND_W: u32 = 120;
/// Pixels taken around the plotting area by `xy_chart` (margins + label areas).
const FRAME_W: f64 = 10.0 * 2.0 + 74.0;
const FRAME_H: f64 = 10.0 * 2.0 + 48.0;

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
    let fitted = || {
        let (lo, hi) = used
            .iter()
            .copied()
            .filter(|v| value_ok(*v))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        let [lo, hi] = if lo > hi {
            if clog {
                [1.0, 10.0]
            } else {
                [0.0, 1.0]
            }
        } else {
            // The data range itself; widened only when degenerate.
            pad_range([lo, hi], clog, 0.0)
        };
        AxisCoord { lo, hi, log: clog }
    };
    let scale = match c.value_range {
        Some([lo, hi]) if lo.is_finite() && hi.is_finite() && lo < hi && (!clog || lo > 0.0) => {
            AxisCoord { lo, hi, log: clog }
        }
        Some([lo, hi]) => {
            warnings.push(format!(
                "colour range [{}, {}] is not usable{}; fitted to the data",
                fmt_num(lo),
                fmt_num(hi),
                if clog { " on a log scale" } else { "" }
            ));
            fitted()
        }
        None => fitted(),
    };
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
            let fh = (warnings.len() as f64) * 17.0 + if warnings.is_empty() { 0.0 } else { 6.0 };
            let pw = (c.width as f64 - BAR_BAND_W as f64 - FRAME_W).max(10.0);
            let ph = (c.height as f64 - TITLE_H as f64 - fh - FRAME_H).max(10.0);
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

/// Height at which the data fills the chart width at equal units per pixel.
pub(super) fn fitted_height(c: &FieldHeatmap) -> u32 {
    let mut probe = c.clone();
    probe.equal_aspect = false;
    let p = prepare(&probe);
    let pw = (c.width as f64 - BAR_BAND_W as f64 - FRAME_W).max(10.0);
    let ph = pw * (p.y.hi - p.y.lo) / (p.x.hi - p.x.lo);
    let fh = p.warnings.len() as f64 * 17.0 + if p.warnings.is_empty() { 0.0 } else { 6.0 };
    (ph + FRAME_H + TITLE_H as f64 + fh)
        .clamp(160.0, 4000.0)
        .round() as u32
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
        let body = root.margin(TITLE_H, fh, 0, BAR_BAND_W);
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
                    root.draw(&Polygon::new(pts, colour_of(*t).filled()))
                        .map_err(|e| e.to_string())?;
                }
                Item::Dot(i, t) => {
                    let at = chart.backend_coord(&(c.points[*i][0], c.points[*i][1]));
                    root.draw(&Circle::new(at, r, colour_of(*t).filled()))
                        .map_err(|e| e.to_string())?;
                }
            }
        }
        if p.items.is_empty() {
            no_data(root, &chart)?;
        }
        // Colour bar.
        let (_, yr) = chart.plotting_area().get_pixel_range();
        let bx0 = (w - BAR_BAND_W) as i32 + 16;
        let bx1 = bx0 + 18;
        let (top, bottom) = (yr.start, yr.end);
        let steps = 64;
        for k in 0..steps {
            let ya = bottom - (bottom - top) * k / steps;
            let yb = bottom - (bottom - top) * (k + 1) / steps;
            let t = (k as f64 + 0.5) / steps as f64;
            root.draw(&Rectangle::new([(bx0, yb), (bx1, ya)], viridis(t).filled()))
                .map_err(|e| e.to_string())?;
        }
        root.draw(&Rectangle::new(
            [(bx0, top), (bx1, bottom)],
            GREY.stroke_width(1),
        ))
        .map_err(|e| e.to_string())?;
        let st = font_at(TICK_PX, BLACKISH, HPos::Left, VPos::Center);
        let mut ticks = p.scale.major_ticks(6);
        if ticks.len() < 2 {
            ticks = vec![p.scale.lo, p.scale.hi];
        }
        for v in ticks {
            let f = p.scale.frac(v);
            if !(-1e-9..=1.0 + 1e-9).contains(&f) {
                continue;
            }
            let y = bottom - ((bottom - top) as f64 * f).round() as i32;
            root.draw(&PathElement::new(
                vec![(bx1, y), (bx1 + 4, y)],
                BLACKISH.stroke_width(1),
            ))
            .map_err(|e| e.to_string())?;
            let label = if p.scale.log {
                p.scale.tick_label(v)
            } else {
                fmt_num(v)
            };
            text(root, &label, (bx1 + 7, y), &st)?;
        }
        let st = font_at(LABEL_PX, BLACKISH, HPos::Center, VPos::Center)
            .transform(FontTransform::Rotate270);
        let label = fit_text(&c.value_label, LABEL_PX, (bottom - top) as f64);
        text(root, &label, (w as i32 - 12, (top + bottom) / 2), &st)
    });
    seal_seams(&svg)
}

/// Adds a hairline stroke in the fill colour to every filled polygon.
fn seal_seams(svg: &str) -> String {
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

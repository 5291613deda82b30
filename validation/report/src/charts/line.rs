//! [`line_chart`]: named series on linear/log axes with reference lines and
//! a legend outside the plotting area (so it never hides data).
//!
//! A point that cannot be drawn (non-finite, non-positive on a log axis,
//! outside a fixed range) is dropped and breaks the series' line there; the
//! drop is counted in the warnings.

use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::axis::{build_axis, AxisCoord};
use super::colour::palette;
use super::draw::{
    fit_text, font_at, footer, legend, legend_width, marker, mesh, no_data, render_svg, text,
    title, xy_chart, LegendEntry, GREY, NOTE_PX, SHAPES, TITLE_H,
};
use super::{plural, LineChart, Scale, SeriesStyle};
use crate::format::fmt_num;

/// What of a line chart gets drawn.
struct Prepared {
    x: AxisCoord,
    y: AxisCoord,
    /// Per series: maximal runs of consecutive drawable points.
    runs: Vec<Vec<Vec<(f64, f64)>>>,
    /// Reference lines that can be drawn: (y, label).
    refs: Vec<(f64, String)>,
    warnings: Vec<String>,
    drawable: usize,
}

fn prepare(c: &LineChart) -> Prepared {
    let (xlog, ylog) = (c.x.scale == Scale::Log, c.y.scale == Scale::Log);
    let mut warnings = Vec::new();
    let mut pts: Vec<Vec<Option<(f64, f64)>>> = Vec::new();
    for s in &c.series {
        let n = s.x.len().min(s.y.len());
        if s.x.len() != s.y.len() {
            warnings.push(format!(
                "series `{}`: x has {} values, y has {}; the extra values are ignored",
                s.name,
                s.x.len(),
                s.y.len()
            ));
        }
        let (mut nonfinite, mut xneg, mut yneg) = (0, 0, 0);
        let v = (0..n)
            .map(|i| {
                let (x, y) = (s.x[i], s.y[i]);
                if !x.is_finite() || !y.is_finite() {
                    nonfinite += 1;
                    None
                } else if xlog && x <= 0.0 {
                    xneg += 1;
                    None
                } else if ylog && y <= 0.0 {
                    yneg += 1;
                    None
                } else {
                    Some((x, y))
                }
            })
            .collect();
        if nonfinite > 0 {
            warnings.push(format!(
                "series `{}`: {} omitted",
                s.name,
                plural(nonfinite, "non-finite point", "non-finite points")
            ));
        }
        if xneg > 0 {
            warnings.push(format!(
                "series `{}`: {} omitted (log x axis)",
                s.name,
                plural(xneg, "point with x ≤ 0", "points with x ≤ 0")
            ));
        }
        if yneg > 0 {
            warnings.push(format!(
                "series `{}`: {} omitted (log y axis)",
                s.name,
                plural(yneg, "point with y ≤ 0", "points with y ≤ 0")
            ));
        }
        pts.push(v);
    }
    let mut refs = Vec::new();
    for r in &c.ref_lines {
        if !r.y.is_finite() || (ylog && r.y <= 0.0) {
            warnings.push(format!(
                "reference line `{}` at y = {} omitted{}",
                r.label,
                fmt_num(r.y),
                if ylog { " (log y axis)" } else { "" }
            ));
        } else {
            refs.push((r.y, r.label.clone()));
        }
    }
    let valid = || pts.iter().flatten().flatten();
    let x = build_axis(&c.x, valid().map(|p| p.0), "x", &mut warnings);
    let y = build_axis(
        &c.y,
        valid().map(|p| p.1).chain(refs.iter().map(|r| r.0)),
        "y",
        &mut warnings,
    );
    // Fixed ranges: drop what lies outside.
    for (s, v) in c.series.iter().zip(pts.iter_mut()) {
        let mut out = 0;
        for p in v.iter_mut() {
            if let Some((px, py)) = *p {
                if !x.contains(px) || !y.contains(py) {
                    *p = None;
                    out += 1;
                }
            }
        }
        if out > 0 {
            warnings.push(format!(
                "series `{}`: {} outside the axis range omitted",
                s.name,
                plural(out, "point", "points")
            ));
        }
    }
    refs.retain(|(ry, label)| {
        let keep = y.contains(*ry);
        if !keep {
            warnings.push(format!(
                "reference line `{label}` at y = {} is outside the y range",
                fmt_num(*ry)
            ));
        }
        keep
    });
    let drawable = pts.iter().flatten().flatten().count();
    let runs = pts
        .iter()
        .map(|v| {
            v.split(Option::is_none)
                .filter(|r| !r.is_empty())
                .map(|r| r.iter().flatten().copied().collect())
                .collect()
        })
        .collect();
    Prepared {
        x,
        y,
        runs,
        refs,
        warnings,
        drawable,
    }
}

pub(super) fn warnings(c: &LineChart) -> Vec<String> {
    prepare(c).warnings
}

/// The SVG text of a line chart.
///
/// Series get palette colours and marker shapes by index; reference lines
/// are dashed grey with their label at the right end; the legend (series
/// names) sits right of the plotting area; warnings (see
/// [`LineChart::warnings`]) are printed under the chart.
pub fn line_chart(c: &LineChart) -> String {
    let p = prepare(c);
    render_svg(c.width, c.height, |root| {
        let (w, _) = root.dim_in_pixel();
        let fh = footer(root, &p.warnings)?;
        title(root, &c.title)?;
        let lw = if c.series.is_empty() {
            0
        } else {
            legend_width(c.series.iter().map(|s| &s.name), 110.0, w as f64 * 0.35)
        };
        let body = root.margin(TITLE_H, fh, 0, lw);
        let mut chart = xy_chart(&body, p.x, p.y)?;
        mesh(&mut chart, &c.x.label, &c.y.label)?;
        let (xr, _) = chart.plotting_area().get_pixel_range();
        for (ry, label) in &p.refs {
            chart.draw_series(std::iter::once(DashedPathElement::new(
                vec![(p.x.lo, *ry), (p.x.hi, *ry)],
                8,
                5,
                GREY.stroke_width(2),
            )))?;
            let (_, py) = chart.backend_coord(&(p.x.hi, *ry));
            let st = font_at(NOTE_PX, GREY, HPos::Right, VPos::Bottom);
            let label = fit_text(label, NOTE_PX, (xr.end - xr.start) as f64 - 12.0);
            text(root, &label, (xr.end - 6, py - 3), &st)?;
        }
        let mut entries = Vec::new();
        for (i, (s, runs)) in c.series.iter().zip(&p.runs).enumerate() {
            let color = palette(i);
            let shape = SHAPES[i % SHAPES.len()];
            let lines = s.style != SeriesStyle::Markers;
            let markers = s.style != SeriesStyle::Line;
            for run in runs {
                if lines && run.len() >= 2 {
                    chart
                        .draw_series(LineSeries::new(run.iter().copied(), color.stroke_width(2)))?;
                }
                if markers || run.len() == 1 {
                    for pt in run {
                        marker(root, chart.backend_coord(pt), shape, 4, color)?;
                    }
                }
            }
            let mut e = LegendEntry::new(s.name.clone(), color);
            e.line = lines.then_some(false);
            e.marker = markers.then_some(shape);
            entries.push(e);
        }
        if p.drawable == 0 {
            no_data(root, &chart)?;
        }
        let (_, yr) = chart.plotting_area().get_pixel_range();
        legend(
            root,
            (w as i32 - lw as i32 + 2, yr.start),
            lw.saturating_sub(10),
            &entries,
        )
    })
}

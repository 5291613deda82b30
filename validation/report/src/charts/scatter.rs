//! [`scatter_chart`] and [`pareto_front`]: grouped points (colour and marker
//! by group), with the Pareto-optimal subset — no other point is at least
//! as good in both coordinates and better in one, both minimised — ringed
//! and joined by a step line. This is the speed-vs-accuracy chart (x: cost,
//! y: error, log–log).

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::axis::{build_axis, AxisCoord};
use super::colour::palette;
use super::draw::{
    font_at, footer, legend, legend_width, marker, mesh, no_data, render_svg, text, title,
    xy_chart, LegendEntry, BLACKISH, NOTE_PX, SHAPES, TITLE_H,
};
use super::{plural, PointLabels, Scale, ScatterChart};

/// Indices of the Pareto-optimal points of `points` when minimising both
/// coordinates, sorted by x (then y, then index).
///
/// A point is on the front unless another point is `≤` in both
/// coordinates and `<` in at least one; equal points are all kept.
/// Non-finite points are ignored. O(n log n).
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..points.len())
        .filter(|&i| points[i].0.is_finite() && points[i].1.is_finite())
        .collect();
    idx.sort_by(|&a, &b| {
        let (pa, pb) = (points[a], points[b]);
        pa.0.total_cmp(&pb.0)
            .then(pa.1.total_cmp(&pb.1))
            .then(a.cmp(&b))
    });
    let mut front: Vec<usize> = Vec::new();
    let mut best_y = f64::INFINITY;
    for i in idx {
        let (x, y) = points[i];
        let duplicate = front
            .last()
            .is_some_and(|&j| points[j].0 == x && points[j].1 == y);
        if y < best_y || duplicate {
            front.push(i);
            best_y = best_y.min(y);
        }
    }
    front
}

struct Prepared {
    x: AxisCoord,
    y: AxisCoord,
    /// Indices of drawable points.
    drawable: Vec<usize>,
    /// Indices (into `points`) of the front among drawable points.
    front: Vec<usize>,
    warnings: Vec<String>,
}

fn prepare(c: &ScatterChart) -> Prepared {
    let (xlog, ylog) = (c.x.scale == Scale::Log, c.y.scale == Scale::Log);
    let mut warnings = Vec::new();
    let (mut nonfinite, mut xneg, mut yneg) = (0, 0, 0);
    let mut ok: Vec<usize> = Vec::new();
    for (i, p) in c.points.iter().enumerate() {
        if !p.x.is_finite() || !p.y.is_finite() {
            nonfinite += 1;
        } else if xlog && p.x <= 0.0 {
            xneg += 1;
        } else if ylog && p.y <= 0.0 {
            yneg += 1;
        } else {
            ok.push(i);
        }
    }
    if nonfinite > 0 {
        warnings.push(format!(
            "{} omitted",
            plural(nonfinite, "non-finite point", "non-finite points")
        ));
    }
    if xneg > 0 {
        warnings.push(format!(
            "{} omitted (log x axis)",
            plural(xneg, "point with x ≤ 0", "points with x ≤ 0")
        ));
    }
    if yneg > 0 {
        warnings.push(format!(
            "{} omitted (log y axis)",
            plural(yneg, "point with y ≤ 0", "points with y ≤ 0")
        ));
    }
    let x = build_axis(&c.x, ok.iter().map(|&i| c.points[i].x), "x", &mut warnings);
    let y = build_axis(&c.y, ok.iter().map(|&i| c.points[i].y), "y", &mut warnings);
    let before = ok.len();
    ok.retain(|&i| x.contains(c.points[i].x) && y.contains(c.points[i].y));
    if ok.len() < before {
        warnings.push(format!(
            "{} outside the axis range omitted",
            plural(before - ok.len(), "point", "points")
        ));
    }
    let front = if c.pareto {
        let xy: Vec<(f64, f64)> = ok.iter().map(|&i| (c.points[i].x, c.points[i].y)).collect();
        pareto_front(&xy).into_iter().map(|k| ok[k]).collect()
    } else {
        Vec::new()
    };
    Prepared {
        x,
        y,
        drawable: ok,
        front,
        warnings,
    }
}

pub(super) fn front_of(c: &ScatterChart) -> Vec<usize> {
    let mut c = c.clone();
    c.pareto = true;
    prepare(&c).front
}

pub(super) fn warnings(c: &ScatterChart) -> Vec<String> {
    prepare(c).warnings
}

/// The SVG text of a scatter chart.
///
/// Groups (in order of first appearance) get palette colours and marker
/// shapes and a legend entry; with `pareto` the front is ringed, joined by a
/// staircase (right then down, from the cheapest point to the most
/// accurate) and listed in the legend as "Pareto front (n)". Point labels
/// follow `labels`.
pub fn scatter_chart(c: &ScatterChart) -> String {
    let p = prepare(c);
    let mut groups: Vec<&str> = Vec::new();
    for pt in &c.points {
        if !groups.contains(&pt.group.as_str()) {
            groups.push(&pt.group);
        }
    }
    let group_of = |g: &str| groups.iter().position(|x| *x == g).unwrap_or(0);
    let group_name = |g: &str| if g.is_empty() { "(no group)" } else { g }.to_string();
    render_svg(c.width, c.height, |root| {
        let (w, _) = root.dim_in_pixel();
        let fh = footer(root, &p.warnings)?;
        title(root, &c.title)?;
        let mut labels: Vec<String> = groups.iter().map(|g| group_name(g)).collect();
        if c.pareto {
            labels.push(format!("Pareto front ({})", p.front.len()));
        }
        let lw = if labels.is_empty() {
            0
        } else {
            legend_width(&labels, 110.0, w as f64 * 0.35)
        };
        let body = root.margin(TITLE_H, fh, 0, lw);
        let mut chart = xy_chart(&body, p.x, p.y)?;
        mesh(&mut chart, &c.x.label, &c.y.label)?;
        if p.front.len() >= 2 {
            let mut step = Vec::new();
            for (k, &i) in p.front.iter().enumerate() {
                let (x, y) = (c.points[i].x, c.points[i].y);
                if k > 0 {
                    let prev_y = c.points[p.front[k - 1]].y;
                    step.push((x, prev_y));
                }
                step.push((x, y));
            }
            chart.draw_series(std::iter::once(PathElement::new(
                step,
                BLACKISH.stroke_width(2),
            )))?;
        }
        for &i in &p.drawable {
            let pt = &c.points[i];
            let g = group_of(&pt.group);
            let at = chart.backend_coord(&(pt.x, pt.y));
            marker(root, at, SHAPES[g % SHAPES.len()], 5, palette(g))?;
        }
        let label_style = font_at(NOTE_PX, BLACKISH, HPos::Left, VPos::Bottom);
        for &i in &p.front {
            let at = chart.backend_coord(&(c.points[i].x, c.points[i].y));
            root.draw(&Circle::new(at, 9, BLACKISH.stroke_width(2)))?;
        }
        let labelled: Vec<usize> = match c.labels {
            PointLabels::None => Vec::new(),
            PointLabels::Pareto => p.front.clone(),
            PointLabels::All => p.drawable.clone(),
        };
        for i in labelled {
            let pt = &c.points[i];
            if !pt.label.is_empty() {
                let (x, y) = chart.backend_coord(&(pt.x, pt.y));
                text(root, &pt.label, (x + 10, y - 8), &label_style)?;
            }
        }
        if p.drawable.is_empty() {
            no_data(root, &chart)?;
        }
        let mut entries: Vec<LegendEntry> = groups
            .iter()
            .enumerate()
            .map(|(g, name)| {
                let mut e = LegendEntry::new(group_name(name), palette(g));
                e.marker = Some(SHAPES[g % SHAPES.len()]);
                e
            })
            .collect();
        if c.pareto {
            let mut e = LegendEntry::new(format!("Pareto front ({})", p.front.len()), BLACKISH);
            e.line = Some(false);
            e.ring = true;
            entries.push(e);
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

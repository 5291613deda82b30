//! The colour bar of the field charts (heat maps on triangles or points,
//! shaded shapes): viridis in 64 steps, framed, with ticks and the value's
//! label, drawn vertically beside a plot or horizontally under it.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::axis::AxisCoord;
use super::colour::viridis;
use super::draw::{
    fit_text, font_at, text, text_w, Area, Drawn, BLACKISH, GREY, LABEL_PX, TICK_PX,
};
use crate::format::fmt_num;

/// Which values the bar labels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Ticks {
    /// The colour axis' major ticks (or its ends when it has fewer than two).
    Axis,
    /// The colour range's ends only.
    Ends,
}

/// Colour-bar tick values: the axis' major ticks (or its ends).
fn axis_ticks(scale: &AxisCoord, max: usize) -> Vec<(f64, String)> {
    let mut ticks = scale.major_ticks(max);
    if ticks.len() < 2 {
        ticks = vec![scale.lo, scale.hi];
    }
    ticks
        .into_iter()
        .filter(|v| (-1e-9..=1.0 + 1e-9).contains(&scale.frac(*v)))
        .map(|v| {
            let label = if scale.log {
                scale.tick_label(v)
            } else {
                fmt_num(v)
            };
            (v, label)
        })
        .collect()
}

const BAR_STEPS: i32 = 64;

/// A vertical bar in the band starting at `x_band`, spanning `top..bottom`
/// (the maximum on top), its label rotated on the right.
pub(super) fn vertical(
    root: &Area<'_>,
    scale: &AxisCoord,
    label: &str,
    ticks: Ticks,
    x_band: i32,
    (top, bottom): (i32, i32),
) -> Drawn {
    let (w, _) = root.dim_in_pixel();
    let (bx0, bx1) = (x_band + 16, x_band + 34);
    for k in 0..BAR_STEPS {
        let ya = bottom - (bottom - top) * k / BAR_STEPS;
        let yb = bottom - (bottom - top) * (k + 1) / BAR_STEPS;
        let t = (k as f64 + 0.5) / BAR_STEPS as f64;
        root.draw(&Rectangle::new([(bx0, yb), (bx1, ya)], viridis(t).filled()))?;
    }
    root.draw(&Rectangle::new(
        [(bx0, top), (bx1, bottom)],
        GREY.stroke_width(1),
    ))?;
    let st = font_at(TICK_PX, BLACKISH, HPos::Left, VPos::Center);
    let ticks = match ticks {
        Ticks::Axis => axis_ticks(scale, ((bottom - top) / 28).clamp(2, 8) as usize),
        Ticks::Ends => vec![(scale.hi, fmt_num(scale.hi)), (scale.lo, fmt_num(scale.lo))],
    };
    for (v, tick) in ticks {
        let y = bottom - ((bottom - top) as f64 * scale.frac(v)).round() as i32;
        root.draw(&PathElement::new(
            vec![(bx1, y), (bx1 + 4, y)],
            BLACKISH.stroke_width(1),
        ))?;
        text(root, &tick, (bx1 + 7, y), &st)?;
    }
    let st =
        font_at(LABEL_PX, BLACKISH, HPos::Center, VPos::Center).transform(FontTransform::Rotate270);
    let label = fit_text(label, LABEL_PX, (bottom - top) as f64);
    text(root, &label, (w as i32 - 12, (top + bottom) / 2), &st)
}

/// A horizontal bar under the plot, `left..right`, top edge at `y0`; the
/// label sits right of the bar.
pub(super) fn horizontal(
    root: &Area<'_>,
    scale: &AxisCoord,
    label: &str,
    (left, right): (i32, i32),
    y0: i32,
) -> Drawn {
    let label_w = text_w(label, LABEL_PX).min(220.0).ceil() as i32 + 14;
    let (bx0, bx1) = (left, (right - label_w).max(left + 40));
    let (by0, by1) = (y0, y0 + 16);
    for k in 0..BAR_STEPS {
        let xa = bx0 + (bx1 - bx0) * k / BAR_STEPS;
        let xb = bx0 + (bx1 - bx0) * (k + 1) / BAR_STEPS;
        let t = (k as f64 + 0.5) / BAR_STEPS as f64;
        root.draw(&Rectangle::new([(xa, by0), (xb, by1)], viridis(t).filled()))?;
    }
    root.draw(&Rectangle::new(
        [(bx0, by0), (bx1, by1)],
        GREY.stroke_width(1),
    ))?;
    let st = font_at(TICK_PX, BLACKISH, HPos::Center, VPos::Top);
    let max = ((bx1 - bx0) / 80).clamp(2, 10) as usize;
    for (v, tick) in axis_ticks(scale, max) {
        let x = bx0 + ((bx1 - bx0) as f64 * scale.frac(v)).round() as i32;
        root.draw(&PathElement::new(
            vec![(x, by1), (x, by1 + 4)],
            BLACKISH.stroke_width(1),
        ))?;
        text(root, &tick, (x, by1 + 6), &st)?;
    }
    let st = font_at(LABEL_PX, BLACKISH, HPos::Left, VPos::Center);
    let label = fit_text(label, LABEL_PX, (label_w - 12) as f64);
    text(root, &label, (bx1 + 10, (by0 + by1) / 2), &st)
}

//! Drawing helpers shared by the chart kinds: the SVG-string scaffold,
//! fonts, titles, warning footers, legends and point markers.
//!
//! All text goes through plotters' SVG backend as `<text>` elements with
//! `font-family="sans-serif"`, so the browser picks the font; with the
//! `ttf` feature off plotters only estimates text widths (no font files are
//! read, no fontconfig is involved). Widths here are estimated the same way.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axis::AxisCoord;
use crate::error::ReportError;
use crate::format::escape_html;

/// The root drawing area of one chart.
pub type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// Drawing result (the error: [`ReportError::Draw`]).
pub type Drawn = Result<(), ReportError>;

/// plotters' SVG backend writes `font-size` as size / 1.24; multiplying by
/// this makes our sizes CSS pixels.
const FONT_SCALE: f64 = 1.24;

pub const TITLE_PX: f64 = 18.0;
pub const LABEL_PX: f64 = 15.0;
pub const TICK_PX: f64 = 13.0;
pub const LEGEND_PX: f64 = 13.0;
pub const NOTE_PX: f64 = 12.0;

/// Height of the title band.
pub const TITLE_H: u32 = 34;
/// Height of one warning line in the footer.
const FOOTER_LINE_H: u32 = 17;

pub const BLACKISH: RGBColor = RGBColor(0x22, 0x22, 0x22);
pub const GREY: RGBColor = RGBColor(0x55, 0x55, 0x55);
const WARN: RGBColor = RGBColor(0xB0, 0x00, 0x20);

/// Draws with `draw` into a `w × h` SVG string. A drawing error yields an
/// SVG that shows the error instead of a broken chart.
pub fn render_svg(w: u32, h: u32, draw: impl FnOnce(&Area<'_>) -> Drawn) -> String {
    let (w, h) = (w.clamp(80, 20_000), h.clamp(60, 20_000));
    let mut svg = String::new();
    let result = {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        root.fill(&WHITE)
            .map_err(ReportError::from)
            .and_then(|()| draw(&root))
            .and_then(|()| root.present().map_err(ReportError::from))
    };
    match result {
        Ok(()) => svg,
        Err(e) => error_svg(w, h, &e.to_string()),
    }
}

/// A minimal SVG that states why the chart is missing.
pub fn error_svg(w: u32, h: u32, msg: &str) -> String {
    format!(
        "<svg width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" xmlns=\"http://www.w3.org/2000/svg\">\n\
         <rect x=\"0\" y=\"0\" width=\"{w}\" height=\"{h}\" fill=\"#FFFFFF\"/>\n\
         <text x=\"10\" y=\"24\" font-family=\"sans-serif\" font-size=\"14\" fill=\"#B00020\">chart could not be drawn: {}</text>\n</svg>\n",
        escape_html(msg)
    )
}

/// A text style of `px` CSS pixels.
pub fn font(px: f64, color: RGBColor) -> TextStyle<'static> {
    let mut st = TextStyle::from(("sans-serif", px * FONT_SCALE).into_font());
    st.color = color.to_backend_color();
    st
}

/// A text style with an anchor.
pub fn font_at(px: f64, color: RGBColor, h: HPos, v: VPos) -> TextStyle<'static> {
    font(px, color).pos(Pos::new(h, v))
}

/// Estimated width in pixels of `s` at `px` (sans-serif average advance).
pub fn text_w(s: &str, px: f64) -> f64 {
    s.chars().count() as f64 * px * 0.58
}

/// `s` shortened with `…` to fit `max_w` pixels at `px`.
pub fn fit_text(s: &str, px: f64, max_w: f64) -> String {
    if text_w(s, px) <= max_w {
        return s.to_string();
    }
    let n = ((max_w / (px * 0.58)).floor() as usize).saturating_sub(1);
    let mut t: String = s.chars().take(n).collect();
    t.push('…');
    t
}

pub fn text(area: &Area<'_>, s: &str, at: (i32, i32), style: &TextStyle<'_>) -> Drawn {
    area.draw(&Text::new(s.to_string(), at, style.clone()))
        .map_err(ReportError::from)
}

/// Draws the title centred in the top band.
pub fn title(area: &Area<'_>, s: &str) -> Drawn {
    let (w, _) = area.dim_in_pixel();
    let st = font_at(TITLE_PX, BLACKISH, HPos::Center, VPos::Top);
    let s = fit_text(s, TITLE_PX, w as f64 - 20.0);
    text(area, &s, (w as i32 / 2, 8), &st)
}

/// Height of a footer with `n` warning lines.
pub fn footer_height(n: usize) -> u32 {
    if n == 0 {
        0
    } else {
        n as u32 * FOOTER_LINE_H + 6
    }
}

/// Writes `warnings` at the bottom of `root`, returns the height they take.
pub fn footer(root: &Area<'_>, warnings: &[String]) -> Result<u32, ReportError> {
    let (w, h) = root.dim_in_pixel();
    if warnings.is_empty() {
        return Ok(0);
    }
    let fh = footer_height(warnings.len());
    let st = font_at(NOTE_PX, WARN, HPos::Left, VPos::Top);
    for (i, wmsg) in warnings.iter().enumerate() {
        let s = fit_text(&format!("⚠ {wmsg}"), NOTE_PX, w as f64 - 16.0);
        let y = h as i32 - fh as i32 + 3 + (i as u32 * FOOTER_LINE_H) as i32;
        text(root, &s, (8, y), &st)?;
    }
    Ok(fh)
}

/// A point marker shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    Circle,
    Square,
    Triangle,
    Diamond,
    Cross,
}

/// Marker shapes, cycled by series/group index (together with the palette).
pub const SHAPES: [Shape; 5] = [
    Shape::Circle,
    Shape::Square,
    Shape::Triangle,
    Shape::Diamond,
    Shape::Cross,
];

/// Draws a marker of half-size `s` pixels centred on `(x, y)`.
pub fn marker(area: &Area<'_>, (x, y): (i32, i32), shape: Shape, s: i32, c: RGBColor) -> Drawn {
    let fill = c.filled();
    let r = match shape {
        Shape::Circle => area.draw(&Circle::new((x, y), s, fill)),
        Shape::Square => area.draw(&Rectangle::new([(x - s, y - s), (x + s, y + s)], fill)),
        Shape::Triangle => area.draw(&Polygon::new(
            vec![(x, y - s - 1), (x - s - 1, y + s), (x + s + 1, y + s)],
            fill,
        )),
        Shape::Diamond => area.draw(&Polygon::new(
            vec![
                (x, y - s - 1),
                (x + s + 1, y),
                (x, y + s + 1),
                (x - s - 1, y),
            ],
            fill,
        )),
        Shape::Cross => {
            let st = c.stroke_width(2);
            area.draw(&PathElement::new(vec![(x - s, y - s), (x + s, y + s)], st))
                .and_then(|()| {
                    area.draw(&PathElement::new(vec![(x - s, y + s), (x + s, y - s)], st))
                })
        }
    };
    r.map_err(ReportError::from)
}

/// One legend line.
#[derive(Debug, Clone)]
pub struct LegendEntry {
    pub label: String,
    pub color: RGBColor,
    /// Line sample: `Some(false)` solid, `Some(true)` dashed.
    pub line: Option<bool>,
    pub marker: Option<Shape>,
    /// A hollow ring (used for "highlighted" points).
    pub ring: bool,
    /// A filled square swatch (categorical colours).
    pub swatch: bool,
}

impl LegendEntry {
    pub fn new(label: impl Into<String>, color: RGBColor) -> Self {
        LegendEntry {
            label: label.into(),
            color,
            line: None,
            marker: None,
            ring: false,
            swatch: false,
        }
    }
}

/// Height of one legend line.
pub const LEGEND_LINE_H: i32 = 21;

/// Width a legend needs for `labels`, within `[min, max]`.
pub fn legend_width(labels: impl IntoIterator<Item = impl AsRef<str>>, min: f64, max: f64) -> u32 {
    let w = labels
        .into_iter()
        .map(|l| text_w(l.as_ref(), LEGEND_PX))
        .fold(0.0, f64::max)
        + 62.0;
    // `max` wins over `min` on narrow charts.
    w.max(min).min(max).max(0.0) as u32
}

/// Draws a legend with its top-left corner at `(x, y)`, `w` pixels wide.
pub fn legend(area: &Area<'_>, (x, y): (i32, i32), w: u32, entries: &[LegendEntry]) -> Drawn {
    if entries.is_empty() {
        return Ok(());
    }
    let h = entries.len() as i32 * LEGEND_LINE_H + 8;
    area.draw(&Rectangle::new(
        [(x, y), (x + w as i32, y + h)],
        RGBColor(0xCC, 0xCC, 0xCC).stroke_width(1),
    ))?;
    let st = font_at(LEGEND_PX, BLACKISH, HPos::Left, VPos::Center);
    for (i, e) in entries.iter().enumerate() {
        let cy = y + 4 + LEGEND_LINE_H / 2 + i as i32 * LEGEND_LINE_H;
        let (x0, x1) = (x + 8, x + 32);
        if e.swatch {
            area.draw(&Rectangle::new(
                [(x0 + 4, cy - 7), (x1 - 4, cy + 7)],
                e.color.filled(),
            ))?;
            area.draw(&Rectangle::new(
                [(x0 + 4, cy - 7), (x1 - 4, cy + 7)],
                GREY.stroke_width(1),
            ))?;
        }
        match e.line {
            Some(false) => area.draw(&PathElement::new(
                vec![(x0, cy), (x1, cy)],
                e.color.stroke_width(2),
            ))?,
            Some(true) => area.draw(&DashedPathElement::new(
                vec![(x0, cy), (x1, cy)],
                6,
                4,
                e.color.stroke_width(2),
            ))?,
            None => {}
        }
        if let Some(m) = e.marker {
            marker(area, ((x0 + x1) / 2, cy), m, 4, e.color)?;
        }
        if e.ring {
            area.draw(&Circle::new(
                ((x0 + x1) / 2, cy),
                7,
                e.color.stroke_width(2),
            ))?;
        }
        let label = fit_text(&e.label, LEGEND_PX, w as f64 - 44.0);
        text(area, &label, (x1 + 6, cy), &st)?;
    }
    Ok(())
}

/// The chart context every x–y chart uses.
pub type XyChart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<AxisCoord, AxisCoord>>;

/// Builds the x–y chart on `body` (margins and label areas included).
pub fn xy_chart<'a, 'b>(
    body: &'a Area<'b>,
    x: AxisCoord,
    y: AxisCoord,
) -> Result<XyChart<'a, 'b>, ReportError> {
    ChartBuilder::on(body)
        .margin(10)
        .x_label_area_size(48)
        .y_label_area_size(74)
        .build_cartesian_2d(x, y)
        .map_err(ReportError::from)
}

/// Grid, axes, tick labels and axis titles.
pub fn mesh(chart: &mut XyChart<'_, '_>, x_label: &str, y_label: &str) -> Drawn {
    // Label counts from the plotting area, so short or narrow charts stay legible.
    let (pw, ph) = chart.plotting_area().dim_in_pixel();
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .x_labels((pw as usize / 90).clamp(2, 10))
        .y_labels((ph as usize / 34).clamp(2, 8))
        .label_style(font(TICK_PX, BLACKISH))
        .axis_desc_style(font(LABEL_PX, BLACKISH))
        .bold_line_style(RGBColor(0xD6, 0xD6, 0xD6).stroke_width(1))
        .light_line_style(RGBColor(0xF0, 0xF0, 0xF0).stroke_width(1))
        .axis_style(BLACKISH.stroke_width(1))
        .draw()
        .map_err(ReportError::from)
}

/// "no data" in the middle of the plotting area.
pub fn no_data(root: &Area<'_>, chart: &XyChart<'_, '_>) -> Drawn {
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    let st = font_at(LABEL_PX, GREY, HPos::Center, VPos::Center);
    text(
        root,
        "no data",
        ((xr.start + xr.end) / 2, (yr.start + yr.end) / 2),
        &st,
    )
}

//! [`heatmap`]: a rows × columns grid of categorical outcomes (e.g. method ×
//! case → which way a run ended) with a colour legend and optional text per
//! cell (e.g. an iteration count).
//!
//! Laid out by hand on the drawing area (a categorical grid needs no
//! numeric axes): row labels left, column labels below (vertical when they
//! do not fit the cell width), legend right. Cell text is shrunk to fit and
//! left out if it cannot be read; it stays in the data either way.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::colour::{palette, parse_hex, text_on, NO_VALUE};
use super::draw::{
    fit_text, font_at, footer, legend, legend_width, render_svg, text, text_w, title, LegendEntry,
    BLACKISH, GREY, LABEL_PX, TICK_PX, TITLE_H,
};
use super::Heatmap;

/// Label of the legend entry for cells without an outcome.
pub const NO_DATA: &str = "no data";

/// A resolved cell: category index and text (`None`: no outcome).
type Cell = Option<(usize, Option<String>)>;

struct Resolved {
    /// Legend categories: name and colour, each once.
    cats: Vec<(String, RGBColor)>,
    /// `grid[r][c]`: category index and text.
    grid: Vec<Vec<Cell>>,
    missing: bool,
    warnings: Vec<String>,
}

fn resolve(c: &Heatmap) -> Resolved {
    let mut warnings = Vec::new();
    let mut cats: Vec<(String, RGBColor)> = Vec::new();
    for cat in &c.categories {
        if cats.iter().any(|(n, _)| *n == cat.name) {
            warnings.push(format!("category `{}` declared twice", cat.name));
            continue;
        }
        let color = match &cat.color {
            None => palette(cats.len()),
            Some(s) => parse_hex(s).unwrap_or_else(|| {
                warnings.push(format!(
                    "category `{}`: colour `{s}` is not #rrggbb; using the palette",
                    cat.name
                ));
                palette(cats.len())
            }),
        };
        cats.push((cat.name.clone(), color));
    }
    let mut missing = false;
    let mut undeclared = Vec::new();
    let mut grid = Vec::new();
    for r in 0..c.rows.len() {
        let row = c.cells.get(r);
        let mut out = Vec::new();
        for col in 0..c.cols.len() {
            match row.and_then(|v| v.get(col)).and_then(Option::as_ref) {
                None => {
                    missing = true;
                    out.push(None);
                }
                Some(cell) => {
                    let k = match cats.iter().position(|(n, _)| *n == cell.category) {
                        Some(k) => k,
                        None => {
                            undeclared.push(cell.category.clone());
                            cats.push((cell.category.clone(), palette(cats.len())));
                            cats.len() - 1
                        }
                    };
                    out.push(Some((k, cell.text.clone())));
                }
            }
        }
        grid.push(out);
    }
    for name in undeclared {
        warnings.push(format!("category `{name}` is used but not declared"));
    }
    let extra_rows = c.cells.len() > c.rows.len();
    let extra_cols = c.cells.iter().any(|r| r.len() > c.cols.len());
    if extra_rows || extra_cols {
        warnings.push("cells beyond the declared rows/columns are ignored".into());
    }
    Resolved {
        cats,
        grid,
        missing,
        warnings,
    }
}

pub(super) fn warnings(c: &Heatmap) -> Vec<String> {
    resolve(c).warnings
}

/// The SVG text of a categorical heatmap. The legend lists every category
/// exactly once (see [`Heatmap`]).
pub fn heatmap(c: &Heatmap) -> String {
    let res = resolve(c);
    render_svg(c.width, c.height, |root| {
        let (w, h) = root.dim_in_pixel();
        let (w, h) = (w as f64, h as f64);
        let fh = footer(root, &res.warnings)? as f64;
        title(root, &c.title)?;
        let mut entries: Vec<LegendEntry> = res
            .cats
            .iter()
            .map(|(n, col)| {
                let mut e = LegendEntry::new(n.clone(), *col);
                e.swatch = true;
                e
            })
            .collect();
        if res.missing {
            let mut e = LegendEntry::new(NO_DATA, NO_VALUE);
            e.swatch = true;
            entries.push(e);
        }
        let lw = legend_width(entries.iter().map(|e| &e.label), 120.0, w * 0.3) as f64;
        let row_title_w = if c.row_label.is_empty() { 0.0 } else { 24.0 };
        let rw = (c
            .rows
            .iter()
            .map(|r| text_w(r, TICK_PX))
            .fold(0.0, f64::max)
            + 12.0)
            .clamp(30.0, (w * 0.3).max(30.0));
        let x0 = 8.0 + row_title_w + rw;
        let x1 = (w - lw - 16.0).max(x0 + 10.0);
        let (nr, nc) = (c.rows.len(), c.cols.len());
        let cw = (x1 - x0) / nc.max(1) as f64;
        let max_col_w = c
            .cols
            .iter()
            .map(|s| text_w(s, TICK_PX))
            .fold(0.0, f64::max);
        let rotated = max_col_w > cw - 6.0;
        let ch = if rotated {
            (max_col_w + 12.0).clamp(24.0, (h * 0.35).max(24.0))
        } else {
            24.0
        };
        let col_title_h = if c.col_label.is_empty() { 0.0 } else { 26.0 };
        let y0 = TITLE_H as f64 + 6.0;
        let y1 = (h - fh - ch - col_title_h - 4.0).max(y0 + 10.0);
        let rh = (y1 - y0) / nr.max(1) as f64;
        let px = |v: f64| v.round() as i32;
        for (r, row) in res.grid.iter().enumerate() {
            for (k, cell) in row.iter().enumerate() {
                let (cx0, cy0) = (x0 + k as f64 * cw, y0 + r as f64 * rh);
                let rect = [(px(cx0), px(cy0)), (px(cx0 + cw), px(cy0 + rh))];
                let fill = cell.as_ref().map_or(NO_VALUE, |(i, _)| res.cats[*i].1);
                root.draw(&Rectangle::new(rect, fill.filled()))?;
                root.draw(&Rectangle::new(rect, WHITE.stroke_width(1)))?;
                let label = cell.as_ref().and_then(|(_, t)| t.as_deref()).unwrap_or("");
                if !label.is_empty() {
                    let mut size = 12.0_f64.min(rh * 0.5);
                    while size >= 7.0 && text_w(label, size) > cw - 4.0 {
                        size -= 1.0;
                    }
                    if size >= 7.0 {
                        let st = font_at(size, text_on(fill), HPos::Center, VPos::Center);
                        text(root, label, (px(cx0 + cw / 2.0), px(cy0 + rh / 2.0)), &st)?;
                    }
                }
            }
        }
        let st = font_at(TICK_PX, BLACKISH, HPos::Right, VPos::Center);
        for (r, name) in c.rows.iter().enumerate() {
            let s = fit_text(name, TICK_PX, rw - 8.0);
            text(
                root,
                &s,
                (px(x0 - 6.0), px(y0 + (r as f64 + 0.5) * rh)),
                &st,
            )?;
        }
        for (k, name) in c.cols.iter().enumerate() {
            let cx = px(x0 + (k as f64 + 0.5) * cw);
            if rotated {
                let st = font_at(TICK_PX, BLACKISH, HPos::Right, VPos::Center)
                    .transform(FontTransform::Rotate270);
                let s = fit_text(name, TICK_PX, ch - 10.0);
                text(root, &s, (cx, px(y1 + 6.0)), &st)?;
            } else {
                let st = font_at(TICK_PX, BLACKISH, HPos::Center, VPos::Top);
                text(root, name, (cx, px(y1 + 6.0)), &st)?;
            }
        }
        if !c.row_label.is_empty() {
            let st = font_at(LABEL_PX, BLACKISH, HPos::Center, VPos::Center)
                .transform(FontTransform::Rotate270);
            let s = fit_text(&c.row_label, LABEL_PX, y1 - y0);
            text(root, &s, (14, px((y0 + y1) / 2.0)), &st)?;
        }
        if !c.col_label.is_empty() {
            let st = font_at(LABEL_PX, BLACKISH, HPos::Center, VPos::Top);
            let s = fit_text(&c.col_label, LABEL_PX, x1 - x0);
            text(root, &s, (px((x0 + x1) / 2.0), px(y1 + ch + 4.0)), &st)?;
        }
        if nr == 0 || nc == 0 {
            let st = font_at(LABEL_PX, GREY, HPos::Center, VPos::Center);
            text(
                root,
                "no data",
                (px((x0 + x1) / 2.0), px((y0 + y1) / 2.0)),
                &st,
            )?;
        }
        legend(root, (px(w - lw - 4.0), px(y0)), lw as u32, &entries)
    })
}

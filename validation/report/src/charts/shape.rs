//! [`shape_view`]: a triangle mesh in 3-D (a band's final shape), drawn
//! from one or more viewing directions side by side, each face coloured by
//! a scalar field (viridis, linear or log scale, the same map as
//! [`super::field_heatmap`]) and shaded by `|n·l|` so the surface reads,
//! with one colour bar labelled with the ends of the colour range.
//!
//! Method: orthographic projection onto each view's screen plane (fitted
//! to its panel at equal units per pixel), flat shading, and the painter's
//! algorithm — faces sorted by the view depth of their centroid and drawn
//! far first, so nearer faces cover farther ones. No depth buffer: faces
//! that pierce each other are drawn whole in centroid order (fine for the
//! bands' smooth sheets at the mesh sizes of the report).
//!
//! Bad data is left out and flagged, as in the other charts: faces with an
//! index out of range or a non-finite corner are omitted, values the colour
//! scale cannot show are drawn grey.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};
use serde::{Deserialize, Serialize};

use super::axis::{colour_scale, AxisCoord};
use super::colour::{viridis, NO_VALUE};
use super::colour_bar::{self, Ticks};
use super::draw::{fit_text, font_at, footer, render_svg, text, title, GREY, LABEL_PX, TITLE_H};
use super::field::seal_seams;
use super::{plural, Scale, ValuesAt};
use crate::serde_num::{opt_pair, vec_f64, vec_triple};

/// A viewing direction: the viewer sits at azimuth `azimuth_deg` about +z
/// (measured from +x towards +y) and `elevation_deg` above the xy plane,
/// looking at the shape (orthographic, +z up on screen unless looking
/// straight down).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ViewDir {
    pub label: String,
    pub azimuth_deg: f64,
    pub elevation_deg: f64,
}

impl ViewDir {
    pub fn new(label: impl Into<String>, azimuth_deg: f64, elevation_deg: f64) -> Self {
        ViewDir {
            label: label.into(),
            azimuth_deg,
            elevation_deg,
        }
    }

    /// Screen right, screen up and towards-the-viewer unit vectors (a
    /// right-handed frame: right × up = towards).
    pub fn basis(&self) -> [[f64; 3]; 3] {
        let (sp, cp) = self.azimuth_deg.to_radians().sin_cos();
        let (st, ct) = self.elevation_deg.to_radians().sin_cos();
        [
            [-sp, cp, 0.0],
            [-st * cp, -st * sp, ct],
            [ct * cp, ct * sp, st],
        ]
    }

    /// `(screen x, screen y, depth)` of `p`; larger depth is nearer the
    /// viewer.
    pub fn project(&self, p: [f64; 3]) -> [f64; 3] {
        let [r, u, e] = self.basis();
        [dot(r, p), dot(u, p), dot(e, p)]
    }
}

/// A triangle mesh in 3-D coloured by a scalar field.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShapeView {
    pub title: String,
    #[serde(with = "vec_triple")]
    pub points: Vec<[f64; 3]>,
    pub triangles: Vec<[usize; 3]>,
    #[serde(with = "vec_f64")]
    pub values: Vec<f64>,
    #[serde(default)]
    pub values_at: ValuesAt,
    /// Label of the colour bar.
    pub value_label: String,
    #[serde(default)]
    pub color_scale: Scale,
    /// Fixed colour range; `None` fits the data (min and max).
    #[serde(default, with = "opt_pair")]
    pub value_range: Option<[f64; 2]>,
    /// One panel per view, left to right.
    pub views: Vec<ViewDir>,
    #[serde(default = "default_width")]
    pub width: u32,
    #[serde(default = "default_height")]
    pub height: u32,
}

fn default_width() -> u32 {
    900
}
fn default_height() -> u32 {
    420
}

impl ShapeView {
    /// A mesh with per-point values, linear colour scale, the two default
    /// views ([`ShapeView::default_views`]), 900 × 420 px.
    pub fn new(
        title: impl Into<String>,
        value_label: impl Into<String>,
        points: Vec<[f64; 3]>,
        triangles: Vec<[usize; 3]>,
        values: Vec<f64>,
    ) -> Self {
        ShapeView {
            title: title.into(),
            points,
            triangles,
            values,
            values_at: ValuesAt::Points,
            value_label: value_label.into(),
            color_scale: Scale::Linear,
            value_range: None,
            views: Self::default_views(),
            width: default_width(),
            height: default_height(),
        }
    }

    /// Oblique from above (azimuth −60°, elevation 35°) and from the side
    /// (along +y: x across, z up) — for a shape in its principal-axes
    /// frame, the second shows its out-of-plane profile.
    pub fn default_views() -> Vec<ViewDir> {
        vec![
            ViewDir::new("oblique, from above", -60.0, 35.0),
            ViewDir::new("side (along y)", -90.0, 0.0),
        ]
    }

    /// The colour range drawn: `value_range` if usable, else the data's
    /// min and max (widened only if they are equal).
    pub fn colour_range(&self) -> [f64; 2] {
        let s = prepare(self).scale;
        [s.lo, s.hi]
    }

    /// Face indices in drawing order for view `v` (far first).
    pub fn draw_order(&self, v: usize) -> Vec<usize> {
        let p = prepare(self);
        match self.views.get(v) {
            Some(view) => painter_order(&self.points, &p.faces, view)
                .into_iter()
                .map(|i| p.faces[i].index)
                .collect(),
            None => Vec::new(),
        }
    }

    pub fn warnings(&self) -> Vec<String> {
        prepare(self).warnings
    }
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// A drawable face: its index in `triangles`, corners and colour-scale
/// position (NaN: no value).
struct Face {
    index: usize,
    corners: [usize; 3],
    t: f64,
}

struct Prepared {
    scale: AxisCoord,
    faces: Vec<Face>,
    warnings: Vec<String>,
}

fn prepare(c: &ShapeView) -> Prepared {
    let mut warnings = Vec::new();
    let clog = c.color_scale == Scale::Log;
    let finite = |p: &[f64; 3]| p.iter().all(|x| x.is_finite());
    let expected = match c.values_at {
        ValuesAt::Points => c.points.len(),
        ValuesAt::Triangles => c.triangles.len(),
    };
    if c.values.len() != expected {
        warnings.push(format!(
            "{} values for {expected} {}; missing values drawn grey",
            c.values.len(),
            match c.values_at {
                ValuesAt::Points => "points",
                ValuesAt::Triangles => "triangles",
            }
        ));
    }
    let value_ok = |v: f64| v.is_finite() && (!clog || v > 0.0);
    let used = &c.values[..c.values.len().min(expected)];
    let unshowable = used.iter().filter(|v| !value_ok(**v)).count();
    if unshowable > 0 {
        warnings.push(format!(
            "{} drawn grey (NaN, infinite{})",
            plural(unshowable, "value", "values"),
            if clog {
                " or non-positive on a log scale"
            } else {
                ""
            }
        ));
    }
    let scale = colour_scale(used, clog, c.value_range, &mut warnings);
    let t = |v: Option<&f64>| match v {
        Some(&v) if value_ok(v) => scale.frac(v).clamp(0.0, 1.0),
        _ => f64::NAN,
    };
    let (mut bad_index, mut bad_point) = (0, 0);
    let mut faces = Vec::with_capacity(c.triangles.len());
    for (k, tri) in c.triangles.iter().enumerate() {
        if tri.iter().any(|&i| i >= c.points.len()) {
            bad_index += 1;
            continue;
        }
        if tri.iter().any(|&i| !finite(&c.points[i])) {
            bad_point += 1;
            continue;
        }
        let tv = match c.values_at {
            ValuesAt::Triangles => t(c.values.get(k)),
            ValuesAt::Points => tri.iter().map(|&i| t(c.values.get(i))).sum::<f64>() / 3.0,
        };
        faces.push(Face {
            index: k,
            corners: *tri,
            t: tv,
        });
    }
    if bad_index > 0 {
        warnings.push(format!(
            "{} with a point index out of range omitted",
            plural(bad_index, "triangle", "triangles")
        ));
    }
    if bad_point > 0 {
        warnings.push(format!(
            "{} with a non-finite corner omitted",
            plural(bad_point, "triangle", "triangles")
        ));
    }
    Prepared {
        scale,
        faces,
        warnings,
    }
}

/// Positions in `faces` sorted by the view depth of the face centroids,
/// farthest first (ties keep the input order).
fn painter_order(points: &[[f64; 3]], faces: &[Face], view: &ViewDir) -> Vec<usize> {
    let [_, _, e] = view.basis();
    let depth: Vec<f64> = faces
        .iter()
        .map(|f| f.corners.iter().map(|&i| dot(e, points[i])).sum::<f64>() / 3.0)
        .collect();
    let mut order: Vec<usize> = (0..faces.len()).collect();
    order.sort_by(|&a, &b| depth[a].total_cmp(&depth[b]));
    order
}

/// Maps screen coordinates of one view into its panel: equal units per
/// pixel, the projected bounding box centred with `PANEL_PAD` pixels free
/// on every side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PanelFit {
    /// Pixels per data unit.
    pub scale: f64,
    /// Screen-space centre of the projected bounding box.
    pub centre: [f64; 2],
    /// Pixel centre of the panel.
    pub pixel_centre: [f64; 2],
}

/// Free pixels around the shape inside its panel.
pub const PANEL_PAD: f64 = 12.0;

impl PanelFit {
    /// Fits the projections `(x, y)` into the panel `[x0, x1] × [y0, y1]`
    /// (pixels, y down).
    pub fn new(projected: &[[f64; 2]], [x0, y0, x1, y1]: [f64; 4]) -> Self {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in projected {
            for d in 0..2 {
                lo[d] = lo[d].min(p[d]);
                hi[d] = hi[d].max(p[d]);
            }
        }
        if lo[0] > hi[0] {
            (lo, hi) = ([-1.0; 2], [1.0; 2]);
        }
        let span = |d: usize| (hi[d] - lo[d]).max(1e-300);
        let (pw, ph) = (
            (x1 - x0 - 2.0 * PANEL_PAD).max(1.0),
            (y1 - y0 - 2.0 * PANEL_PAD).max(1.0),
        );
        PanelFit {
            scale: (pw / span(0)).min(ph / span(1)),
            centre: [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0],
            pixel_centre: [(x0 + x1) / 2.0, (y0 + y1) / 2.0],
        }
    }

    /// Pixel `(x, y)` of screen point `(sx, sy)` (y grows downwards).
    pub fn pixel(&self, [sx, sy]: [f64; 2]) -> [f64; 2] {
        [
            self.pixel_centre[0] + self.scale * (sx - self.centre[0]),
            self.pixel_centre[1] - self.scale * (sy - self.centre[1]),
        ]
    }
}

/// Width of the colour-bar band on the right.
const BAR_BAND_W: u32 = 120;
/// Height of a panel's view label.
const VIEW_LABEL_H: u32 = 22;
/// Darkest shading (faces seen edge-on to the light).
const AMBIENT: f64 = 0.35;

/// The light, in view coordinates (right, up, towards the viewer): from
/// the viewer, a little up and to the left.
fn light(view: &ViewDir) -> [f64; 3] {
    let [r, u, e] = view.basis();
    let (a, b, c) = (-0.3, 0.5, 1.0);
    let l = [
        a * r[0] + b * u[0] + c * e[0],
        a * r[1] + b * u[1] + c * e[1],
        a * r[2] + b * u[2] + c * e[2],
    ];
    let n = dot(l, l).sqrt();
    [l[0] / n, l[1] / n, l[2] / n]
}

/// Face colour: the field colour times `AMBIENT + (1 − AMBIENT)|n·l|`
/// (two-sided: the bands are non-orientable).
fn shaded(points: &[[f64; 3]], f: &Face, l: [f64; 3]) -> RGBColor {
    let [a, b, c] = f.corners.map(|i| points[i]);
    let n = cross(sub(b, a), sub(c, a));
    let len = dot(n, n).sqrt();
    let lambert = if len > 0.0 {
        dot(n, l).abs() / len
    } else {
        0.0
    };
    let k = AMBIENT + (1.0 - AMBIENT) * lambert.min(1.0);
    let base = if f.t.is_nan() { NO_VALUE } else { viridis(f.t) };
    let m = |x: u8| (x as f64 * k).round().clamp(0.0, 255.0) as u8;
    RGBColor(m(base.0), m(base.1), m(base.2))
}

/// The SVG text of a shape view.
pub fn shape_view(c: &ShapeView) -> String {
    let p = prepare(c);
    let svg = render_svg(c.width, c.height, |root| {
        let (w, h) = root.dim_in_pixel();
        let fh = footer(root, &p.warnings)?;
        title(root, &c.title)?;
        let n = c.views.len().max(1) as f64;
        let panels_w = (w as f64 - BAR_BAND_W as f64).max(n);
        let top = (TITLE_H + VIEW_LABEL_H) as f64;
        let bottom = (h as f64 - fh as f64 - 8.0).max(top + 1.0);
        let label_st = font_at(LABEL_PX, GREY, HPos::Center, VPos::Top);
        for (k, view) in c.views.iter().enumerate() {
            let x0 = k as f64 * panels_w / n;
            let x1 = x0 + panels_w / n;
            let label = fit_text(&view.label, LABEL_PX, x1 - x0 - 8.0);
            text(
                root,
                &label,
                (((x0 + x1) / 2.0) as i32, TITLE_H as i32),
                &label_st,
            )?;
            let projected: Vec<[f64; 3]> = c.points.iter().map(|&q| view.project(q)).collect();
            let used: Vec<[f64; 2]> = p
                .faces
                .iter()
                .flat_map(|f| f.corners)
                .map(|i| [projected[i][0], projected[i][1]])
                .collect();
            let fit = PanelFit::new(&used, [x0, top, x1, bottom]);
            let l = light(view);
            for i in painter_order(&c.points, &p.faces, view) {
                let f = &p.faces[i];
                let pts: Vec<(i32, i32)> = f
                    .corners
                    .iter()
                    .map(|&v| {
                        let [px, py] = fit.pixel([projected[v][0], projected[v][1]]);
                        (px.round() as i32, py.round() as i32)
                    })
                    .collect();
                root.draw(&Polygon::new(pts, shaded(&c.points, f, l).filled()))?;
            }
        }
        if p.faces.is_empty() {
            let st = font_at(LABEL_PX, GREY, HPos::Center, VPos::Center);
            text(
                root,
                "no data",
                ((panels_w / 2.0) as i32, ((top + bottom) / 2.0) as i32),
                &st,
            )?;
        }
        let (top, bottom) = (top as i32 + 10, bottom as i32 - 10);
        colour_bar::vertical(
            root,
            &p.scale,
            &c.value_label,
            Ticks::Ends,
            w as i32 - BAR_BAND_W as i32,
            (top, bottom.max(top + 20)),
        )
    });
    seal_seams(&svg)
}

#[cfg(test)]
mod tests;

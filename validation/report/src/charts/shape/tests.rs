//! Tests of the 3-D shape view: painter's order (near faces drawn last),
//! the projection and panel fit in closed form, the colour bar's ends,
//! well-formed SVG on a real surface, and bad data flagged.

use super::*;
use crate::format::fmt_num;
use crate::sample::strip_mesh;
use crate::testutil::parse_svg;

/// `(fill, points)` of every `<polygon>` in document order.
fn polygons(svg: &str) -> Vec<(String, String)> {
    let attr = |line: &str, name: &str| {
        line.split_once(&format!(" {name}=\""))
            .and_then(|(_, rest)| rest.split_once('"'))
            .map(|(v, _)| v.to_string())
            .unwrap_or_default()
    };
    svg.lines()
        .filter(|l| l.starts_with("<polygon "))
        .map(|l| (attr(l, "fill"), attr(l, "points")))
        .collect()
}

fn green(hex: &str) -> u8 {
    u8::from_str_radix(&hex.trim_start_matches('#')[2..4], 16).unwrap()
}

/// Two overlapping triangles facing ±x, the near one (x = 1, for a viewer
/// on +x) listed first, valued 1 (yellow); the far one (x = 0) valued 0
/// (dark purple).
fn two_layers(azimuth_deg: f64) -> ShapeView {
    let points = vec![
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [1.0, 0.0, 1.0],
        [0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
    ];
    let mut c = ShapeView::new(
        "layers",
        "v",
        points,
        vec![[0, 1, 2], [3, 4, 5]],
        vec![1.0, 0.0],
    );
    c.values_at = ValuesAt::Triangles;
    c.views = vec![ViewDir::new("front", azimuth_deg, 0.0)];
    c
}

#[test]
fn the_nearer_of_two_overlapping_faces_is_drawn_last() {
    // viewer on +x: the x = 1 face (index 0) is nearer
    let c = two_layers(0.0);
    assert_eq!(c.draw_order(0), vec![1, 0]);
    let p = polygons(&shape_view(&c));
    assert_eq!(p.len(), 2);
    assert!(green(&p[0].0) < 60, "far purple face first: {p:?}");
    assert!(green(&p[1].0) > 150, "near yellow face last: {p:?}");
    // viewer on −x: now the x = 0 face is nearer and comes last
    let c = two_layers(180.0);
    assert_eq!(c.draw_order(0), vec![0, 1]);
    let p = polygons(&shape_view(&c));
    assert!(green(&p[0].0) > 150 && green(&p[1].0) < 60, "{p:?}");
}

#[test]
fn projection_and_panel_fit_in_closed_form() {
    // azimuth 90°, elevation 30°: right = −x, up = (0, −1/2, √3/2),
    // towards the viewer = (0, √3/2, 1/2)
    let v = ViewDir::new("v", 90.0, 30.0);
    let s3 = 3f64.sqrt() / 2.0;
    let close = |a: [f64; 3], b: [f64; 3]| a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-12);
    assert!(close(v.project([1.0, 0.0, 0.0]), [-1.0, 0.0, 0.0]));
    assert!(close(v.project([0.0, 1.0, 0.0]), [0.0, -0.5, s3]));
    assert!(close(v.project([0.0, 0.0, 1.0]), [0.0, s3, 0.5]));
    let p = [0.3, -1.2, 2.0];
    assert!(close(v.project(p), [-0.3, 0.6 + 2.0 * s3, -1.2 * s3 + 1.0]));
    // box [−1, 1] × [−½, ½] into a 224 × 124 panel at (0, 56): 12 px pad,
    // 100 px per unit, centre (112, 118); the corner (1, ½) at (212, 68)
    let fit = PanelFit::new(
        &[[-1.0, -0.5], [1.0, 0.5]],
        [0.0, 56.0, 224.0, 56.0 + 124.0],
    );
    assert_eq!(fit.scale, 100.0);
    assert_eq!(fit.pixel([1.0, 0.5]), [212.0, 68.0]);
    assert_eq!(fit.pixel([-1.0, -0.5]), [12.0, 168.0]);
    // the same through the SVG: a triangle seen from +x (screen = (y, z)),
    // one panel 224 px wide, 124 px high under the title and view label
    let mut c = ShapeView::new(
        "t",
        "v",
        vec![[0.0, -1.0, -0.5], [0.0, 1.0, -0.5], [0.0, 1.0, 0.5]],
        vec![[0, 1, 2]],
        vec![1.0, 2.0, 3.0],
    );
    c.views = vec![ViewDir::new("front", 0.0, 0.0)];
    c.width = BAR_BAND_W + 224;
    c.height = TITLE_H + VIEW_LABEL_H + 124 + 8;
    let p = polygons(&shape_view(&c));
    assert_eq!(p.len(), 1);
    assert_eq!(p[0].1.trim(), "12,168 212,168 212,68", "{p:?}");
}

#[test]
fn colour_bar_ends_are_the_field_min_and_max() {
    let mut c = ShapeView::new(
        "bar",
        "H²",
        vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.3]],
        vec![[0, 1, 2]],
        vec![0.25, 3.5, 1.0],
    );
    assert_eq!(c.colour_range(), [0.25, 3.5]);
    let info = parse_svg(&shape_view(&c));
    assert_eq!(info.text_count("0.25"), 1, "{:?}", info.texts);
    assert_eq!(info.text_count("3.5"), 1, "{:?}", info.texts);
    assert!(info.has_text("H²") && info.has_text("bar"));
    // log scale with a fixed range: the range's ends
    c.color_scale = Scale::Log;
    c.value_range = Some([1e-5, 10.0]);
    assert_eq!(c.colour_range(), [1e-5, 10.0]);
    let info = parse_svg(&shape_view(&c));
    assert_eq!(info.text_count(&fmt_num(1e-5)), 1, "{:?}", info.texts);
    assert_eq!(info.text_count("10"), 1, "{:?}", info.texts);
    // a NaN is drawn grey, flagged, and not part of the range
    c.value_range = None;
    c.values = vec![0.5, f64::NAN, 2.0];
    assert_eq!(c.colour_range(), [0.5, 2.0]);
    assert!(c.warnings().iter().any(|w| w.contains("grey")));
}

/// A strip of length 6 and width 1 rolled around the z axis with a half
/// twist (a Möbius-like band), per-point value the height.
fn twisted_band() -> ShapeView {
    let (flat, tris) = strip_mesh(2.0 * std::f64::consts::PI, 1.0, 40, 5);
    let points: Vec<[f64; 3]> = flat
        .iter()
        .map(|&[s, w]| {
            let (r, h) = (2.0 + w * (s / 2.0).cos(), w * (s / 2.0).sin());
            [r * s.cos(), r * s.sin(), h]
        })
        .collect();
    let values = points.iter().map(|p| p[2] * p[2]).collect();
    ShapeView::new("band <3-D> & shading", "z²", points, tris, values)
}

#[test]
fn a_band_renders_as_well_formed_svg_with_every_face_in_every_view() {
    let c = twisted_band();
    let svg = shape_view(&c);
    let info = parse_svg(&svg);
    assert_eq!(info.count("polygon"), 2 * c.triangles.len());
    for s in [
        "band <3-D> & shading",
        "z²",
        "oblique, from above",
        "side (along y)",
    ] {
        assert!(info.has_text(s), "{s} missing: {:?}", info.texts);
    }
    assert!(c.warnings().is_empty(), "{:?}", c.warnings());
    // shading varies over the faces (the surface reads as curved)
    let fills: std::collections::BTreeSet<String> =
        polygons(&svg).into_iter().map(|(f, _)| f).collect();
    assert!(fills.len() > 50, "{} fills", fills.len());
    // the spec survives JSON (the report's results.json holds it)
    let spec = super::super::ChartSpec::Shape(c);
    let back: super::super::ChartSpec =
        serde_json::from_str(&serde_json::to_string(&spec).unwrap()).unwrap();
    assert_eq!(back, spec);
}

#[test]
fn bad_faces_are_left_out_and_flagged() {
    let mut c = twisted_band();
    let n = c.triangles.len();
    c.triangles.push([0, 1, 100_000]);
    c.points[0] = [f64::NAN, 0.0, 0.0];
    let faces_on_0 = c.triangles.iter().filter(|t| t.contains(&0)).count();
    let w = c.warnings();
    assert!(w.iter().any(|m| m.contains("out of range")), "{w:?}");
    assert!(w.iter().any(|m| m.contains("non-finite")), "{w:?}");
    let info = parse_svg(&shape_view(&c));
    assert_eq!(info.count("polygon"), 2 * (n + 1 - faces_on_0));
    for (w, h) in [(1, 1), (80, 60), (5000, 3000)] {
        let mut c = c.clone();
        (c.width, c.height) = (w, h);
        parse_svg(&shape_view(&c));
    }
    let mut empty = c.clone();
    empty.triangles.clear();
    empty.views.clear();
    assert!(parse_svg(&shape_view(&empty)).has_text("no data"));
}

/// The first of the usual Chromium names on `PATH`.
fn chromium() -> Option<std::path::PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .flat_map(|d| ["chromium", "chromium-browser", "google-chrome"].map(|b| d.join(b)))
        .find(|p| p.is_file())
}

/// PNG bytes of a headless-browser screenshot of `svg`.
fn screenshot(browser: &std::path::Path, dir: &std::path::Path, name: &str, svg: &str) -> u64 {
    let (svg_path, png) = (
        dir.join(format!("{name}.svg")),
        dir.join(format!("{name}.png")),
    );
    std::fs::write(&svg_path, svg).unwrap();
    let status = std::process::Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--window-size=920,440",
        ])
        .arg(format!("--screenshot={}", png.display()))
        .arg(format!("file://{}", svg_path.display()))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .unwrap();
    assert!(status.success(), "{} failed on {name}", browser.display());
    std::fs::metadata(&png).map(|m| m.len()).unwrap_or(0)
}

/// Optional (needs Chromium on `PATH`; skipped, saying so, without): a
/// browser draws the band — its screenshot holds far more than that of the
/// same chart with no faces (title, labels and colour bar only).
#[test]
fn a_headless_browser_draws_the_band() {
    let Some(browser) = chromium() else {
        eprintln!("skipped: no chromium on PATH (the manual's manual screenshot check)");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let band = twisted_band();
    let mut bare = band.clone();
    bare.triangles.clear();
    let drawn = screenshot(&browser, dir.path(), "band", &shape_view(&band));
    let empty = screenshot(&browser, dir.path(), "empty", &shape_view(&bare));
    assert!(empty > 0 && drawn > 3 * empty, "{drawn} vs {empty} bytes");
}

//! Chart tests: every kind yields XML with its labels as `<text>`, bad data
//! is dropped and flagged, the Pareto front and heatmap legend are exact.

use super::*;
use crate::sample::strip_mesh;
use crate::testutil::parse_svg;

fn line_spec() -> LineChart {
    LineChart::new("Convergence <test>", "lattice size n", "relative error")
        .with_series(Series::new(
            "alpha & beta",
            vec![1.0, 2.0, 4.0],
            vec![1.0, 0.5, 0.25],
        ))
        .with_series(
            Series::new("gamma", vec![1.0, 2.0, 4.0], vec![0.9, 0.3, 0.1])
                .with_style(SeriesStyle::Line),
        )
        .with_ref_line(0.75, "SI: √3/2")
}

#[test]
fn line_chart_is_xml_with_names_labels_and_text_elements() {
    let svg = line_chart(&line_spec());
    assert!(svg.contains("font-family=\"sans-serif\""));
    let info = parse_svg(&svg);
    assert!(info.count("text") > 10, "ticks, labels, legend are <text>");
    for s in [
        "Convergence <test>",
        "lattice size n",
        "relative error",
        "alpha & beta",
        "gamma",
        "SI: √3/2",
    ] {
        assert!(info.has_text(s), "{s} missing in {:?}", info.texts);
    }
    assert!(info.count("polyline") >= 2, "one line per series");
    assert!(line_spec().warnings().is_empty());
}

#[test]
fn log_axes_drop_and_flag_non_positive_points() {
    let mut c = LineChart::new("t", "x", "y")
        .with_series(Series::new(
            "s",
            vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0],
            vec![1e-3, 0.0, -1.0, 1e-5, f64::NAN, 1e-7],
        ))
        .with_ref_line(-2.0, "negative");
    c.y = Axis::log("y");
    let w = c.warnings();
    assert!(
        w.contains(&"series `s`: 2 points with y ≤ 0 omitted (log y axis)".to_string()),
        "{w:?}"
    );
    assert!(
        w.contains(&"series `s`: 1 non-finite point omitted".to_string()),
        "{w:?}"
    );
    assert!(
        w.iter().any(|m| m.starts_with("reference line `negative`")),
        "{w:?}"
    );
    let svg = line_chart(&c);
    let info = parse_svg(&svg);
    // Series 0 is drawn with circles: 3 drawable points + 1 legend marker.
    assert_eq!(info.count("circle"), 4);
    assert!(info.has_text("2 points with y ≤ 0 omitted (log y axis)"));
    // Decade labels on the log axis.
    assert!(info.has_text("10⁻⁵"), "{:?}", info.texts);

    // Same on x, and a fixed log range that cannot work is reported.
    let mut c = LineChart::new("t", "x", "y").with_series(Series::new(
        "s",
        vec![-1.0, 1.0, 10.0],
        vec![1.0, 2.0, 3.0],
    ));
    c.x = Axis::log("x").with_range(0.0, 10.0);
    let w = c.warnings();
    assert!(
        w.iter().any(|m| m.contains("x ≤ 0 omitted (log x axis)")),
        "{w:?}"
    );
    assert!(
        w.iter()
            .any(|m| m.contains("x axis range [0, 10] is not usable")),
        "{w:?}"
    );
    parse_svg(&line_chart(&c));
}

#[test]
fn fixed_ranges_and_length_mismatch_are_flagged() {
    let mut c = LineChart::new("t", "x", "y").with_series(Series::new(
        "s",
        vec![0.0, 1.0, 2.0, 3.0],
        vec![0.0, 1.0, 2.0],
    ));
    c.x = Axis::linear("x").with_range(0.0, 1.5);
    let w = c.warnings();
    assert!(
        w.iter().any(|m| m.contains("x has 4 values, y has 3")),
        "{w:?}"
    );
    assert!(
        w.iter()
            .any(|m| m.contains("1 point outside the axis range")),
        "{w:?}"
    );
    parse_svg(&line_chart(&c));
}

#[test]
fn empty_charts_say_no_data() {
    let info = parse_svg(&line_chart(&LineChart::new("empty", "x", "y")));
    assert!(info.has_text("no data"));
    let info = parse_svg(&scatter_chart(&ScatterChart::new("empty", "t", "e")));
    assert!(info.has_text("no data"));
    let h = Heatmap {
        title: "empty".into(),
        row_label: String::new(),
        col_label: String::new(),
        rows: vec![],
        cols: vec![],
        categories: vec![],
        cells: vec![],
        width: 400,
        height: 300,
    };
    assert!(parse_svg(&heatmap(&h)).has_text("no data"));
    let f = FieldHeatmap::new("empty", "x", "y", "v", vec![], vec![]);
    assert!(parse_svg(&field_heatmap(&f)).has_text("no data"));
}

#[test]
fn pareto_front_of_a_known_set() {
    let pts = [
        (1.0, 5.0),      // 0: front
        (2.0, 3.0),      // 1: front
        (3.0, 4.0),      // 2: dominated by 1
        (4.0, 1.0),      // 3: front
        (2.0, 3.0),      // 4: duplicate of 1: front
        (5.0, 1.0),      // 5: dominated by 3 (same y, larger x)
        (0.5, 10.0),     // 6: front (cheapest)
        (f64::NAN, 0.0), // 7: ignored
        (2.0, 3.5),      // 8: dominated by 1 (same x, larger y)
        (10.0, 0.5),     // 9: front (most accurate)
    ];
    assert_eq!(pareto_front(&pts), vec![6, 0, 1, 4, 3, 9]);
    assert_eq!(pareto_front(&[]), Vec::<usize>::new());
    assert_eq!(pareto_front(&[(1.0, 1.0)]), vec![0]);
}

#[test]
fn scatter_front_ignores_points_the_log_axes_drop() {
    let c = ScatterChart::new("Speed vs accuracy", "wall time (s)", "error")
        .with_point(1.0, 1e-3, "a", "newton")
        .with_point(0.1, 1e-2, "b", "lbfgs")
        .with_point(10.0, 1e-6, "c", "newton")
        .with_point(0.0, 1e-9, "zero time", "fire")
        .with_point(5.0, 1e-2, "d", "lbfgs");
    // (0, 1e-9) would dominate everything on linear axes; log x drops it.
    assert_eq!(c.front(), vec![1, 0, 2]);
    let w = c.warnings();
    assert_eq!(w, ["1 point with x ≤ 0 omitted (log x axis)"]);
    let info = parse_svg(&scatter_chart(&c));
    for s in [
        "newton",
        "lbfgs",
        "fire",
        "Pareto front (3)",
        "wall time (s)",
        "error",
        "a",
        "b",
        "c",
    ] {
        assert!(info.has_text(s), "{s} missing in {:?}", info.texts);
    }
    // Labels only on the front by default.
    assert!(!info.has_text("zero time") && info.text_count("d") == 0);
    // Ring per front point + legend ring; one step line.
    let mut lin = c.clone();
    lin.x = Axis::linear("t");
    assert_eq!(lin.front(), vec![3]);
}

fn heat_spec() -> Heatmap {
    let cell = |c: &str, t: &str| {
        Some(HeatCell {
            category: c.into(),
            text: Some(t.into()),
        })
    };
    Heatmap {
        title: "Outcomes".into(),
        row_label: "minimiser".into(),
        col_label: "case".into(),
        rows: vec!["newton".into(), "fire".into()],
        cols: vec!["case one".into(), "case two".into(), "case three".into()],
        categories: vec![
            Category::new("converged", Some("#4daf4a")),
            Category::new("max-iterations", None),
            Category::new("never-used", Some("#123456")),
        ],
        cells: vec![
            vec![
                cell("converged", "12"),
                cell("converged", "17"),
                cell("max-iterations", "500"),
            ],
            vec![cell("non-finite", "3"), None, cell("converged", "41")],
        ],
        width: 700,
        height: 360,
    }
}

#[test]
fn heatmap_legend_lists_each_category_once() {
    let h = heat_spec();
    assert_eq!(
        h.warnings(),
        ["category `non-finite` is used but not declared"]
    );
    let info = parse_svg(&heatmap(&h));
    for cat in [
        "converged",
        "max-iterations",
        "never-used",
        "non-finite",
        "no data",
    ] {
        assert_eq!(info.text_count(cat), 1, "{cat} in {:?}", info.texts);
    }
    for s in [
        "12",
        "17",
        "500",
        "3",
        "41",
        "newton",
        "fire",
        "case one",
        "minimiser",
        "case",
        "Outcomes",
    ] {
        assert!(
            info.texts.iter().any(|t| t == s),
            "{s} missing in {:?}",
            info.texts
        );
    }
    // 6 cells (filled + outline) + legend swatches (filled + outline) + legend box.
    assert_eq!(info.count("rect"), 1 + 6 * 2 + 5 * 2 + 1);
    // Long column labels turn vertical.
    let mut narrow = h.clone();
    narrow.cols = vec!["a very long column label".into(); 3];
    narrow.width = 420;
    let svg = heatmap(&narrow);
    assert!(svg.contains("rotate(270"));
    parse_svg(&svg);
}

#[test]
fn heatmap_flags_bad_colours_and_duplicates() {
    let mut h = heat_spec();
    h.categories.push(Category::new("converged", None));
    h.categories[1].color = Some("orange".into());
    let w = h.warnings();
    assert!(
        w.contains(&"category `converged` declared twice".to_string()),
        "{w:?}"
    );
    assert!(
        w.iter().any(|m| m.contains("`orange` is not #rrggbb")),
        "{w:?}"
    );
    let info = parse_svg(&heatmap(&h));
    assert_eq!(info.text_count("converged"), 1);
}

#[test]
fn field_heatmap_draws_triangles_with_colour_bar() {
    let (pts, tris) = strip_mesh(12.0, 1.0, 13, 3);
    let vals: Vec<f64> = pts.iter().map(|p| p[0] * p[0] + p[1]).collect();
    let ntri = tris.len();
    let f = FieldHeatmap::new(
        "H² on the strip",
        "x (length)",
        "y (width)",
        "H²",
        pts,
        vals,
    )
    .with_triangles(tris, ValuesAt::Points)
    .fit_height();
    assert!(
        f.height < 500 && f.height >= 160,
        "fitted height {}",
        f.height
    );
    assert!(f.warnings().is_empty(), "{:?}", f.warnings());
    let svg = field_heatmap(&f);
    let info = parse_svg(&svg);
    assert_eq!(info.count("polygon"), ntri);
    assert!(svg.contains("stroke-width=\"0.6\""), "seams sealed");
    for s in ["H² on the strip", "x (length)", "y (width)", "H²"] {
        assert!(
            info.texts.iter().any(|t| t == s),
            "{s} missing in {:?}",
            info.texts
        );
    }
    // 64 colour-bar steps + frame.
    assert!(info.count("rect") >= 65);
}

#[test]
fn field_heatmap_log_scale_flags_non_positive_values() {
    let pts = vec![
        [0.0, 0.0],
        [1.0, 0.0],
        [0.0, 1.0],
        [1.0, 1.0],
        [f64::NAN, 0.5],
    ];
    let mut f = FieldHeatmap::new(
        "points",
        "x",
        "y",
        "|K|",
        pts,
        vec![1e-6, 0.0, -1.0, 1e-2, 1.0],
    );
    f.color_scale = Scale::Log;
    let w = f.warnings();
    assert!(
        w.iter()
            .any(|m| m.starts_with("2 values drawn grey (non-positive")),
        "{w:?}"
    );
    assert!(w.iter().any(|m| m.starts_with("1 point omitted")), "{w:?}");
    let info = parse_svg(&field_heatmap(&f));
    assert_eq!(info.count("circle"), 4);
    assert!(
        info.has_text("10⁻⁶") && info.has_text("10⁻²"),
        "{:?}",
        info.texts
    );

    // Per-triangle values and bad indices.
    let f = FieldHeatmap::new(
        "t",
        "x",
        "y",
        "v",
        vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
        vec![1.0, 2.0],
    )
    .with_triangles(vec![[0, 1, 2], [0, 1, 7]], ValuesAt::Triangles);
    let w = f.warnings();
    assert!(
        w.iter()
            .any(|m| m.contains("1 triangle with a point index out of range")),
        "{w:?}"
    );
    assert_eq!(parse_svg(&field_heatmap(&f)).count("polygon"), 1);
}

#[test]
fn chart_specs_round_trip_and_write_atomically() {
    let spec = ChartSpec::Line(line_spec());
    let json = serde_json::to_string(&spec).unwrap();
    assert!(json.starts_with("{\"type\":\"line\""), "{json}");
    let back: ChartSpec = serde_json::from_str(&json).unwrap();
    assert_eq!(back, spec);
    let dir = tempfile::tempdir().unwrap();
    let svg = spec.render();
    let p = write_chart(&dir.path().join("charts"), "conv/ergence.svg", &svg).unwrap();
    assert_eq!(p, dir.path().join("charts").join("conv_ergence.svg"));
    assert_eq!(std::fs::read_to_string(&p).unwrap(), svg);
    let names: Vec<_> = std::fs::read_dir(dir.path().join("charts"))
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 1, "no temporary files left: {names:?}");
}

#[test]
fn sample_charts_are_all_valid_xml() {
    let r = crate::sample::sample_report();
    let mut kinds = std::collections::HashSet::new();
    for c in r.charts() {
        kinds.insert(std::mem::discriminant(&c.spec));
        let info = parse_svg(&c.spec.render());
        assert!(info.has_text(c.spec.title()), "{}", c.name);
    }
    assert_eq!(kinds.len(), 4, "the sample has every chart kind");
}

/// Whether the `<text>` element holding exactly `label` is rotated.
fn label_rotated(svg: &str, label: &str) -> bool {
    let end = svg
        .find(&format!(">\n{label}\n</text>"))
        .unwrap_or_else(|| panic!("no <text> {label}"));
    let start = svg[..end].rfind("<text").unwrap();
    svg[start..end].contains("rotate(")
}

#[test]
fn colour_bar_goes_under_wide_flat_fields() {
    let (pts, tris) = strip_mesh(12.0, 1.0, 13, 3);
    let vals: Vec<f64> = pts.iter().map(|p| p[0]).collect();
    let strip = FieldHeatmap::new("strip", "x", "y", "ε²", pts, vals)
        .with_triangles(tris, ValuesAt::Points)
        .fit_height();
    assert!(
        !label_rotated(&field_heatmap(&strip), "ε²"),
        "horizontal bar, label beside it"
    );
    let (pts, tris) = strip_mesh(1.0, 1.0, 4, 4);
    let vals: Vec<f64> = pts.iter().map(|p| p[1]).collect();
    let square = FieldHeatmap::new("square", "x", "y", "ε²", pts, vals)
        .with_triangles(tris, ValuesAt::Points)
        .fit_height();
    assert!(square.height > strip.height);
    assert!(
        label_rotated(&field_heatmap(&square), "ε²"),
        "vertical bar, label along it"
    );
}

#[test]
fn extreme_sizes_and_values_do_not_panic() {
    let mut specs = vec![
        ChartSpec::Line(line_spec()),
        ChartSpec::Scatter(
            ScatterChart::new("s", "x", "y")
                .with_point(1.0, 1.0, "a", "g")
                .with_point(f64::MAX, f64::MIN_POSITIVE, "b", "g"),
        ),
        ChartSpec::Heatmap(heat_spec()),
        ChartSpec::Field(FieldHeatmap::new(
            "f",
            "x",
            "y",
            "v",
            vec![[0.0, 0.0], [1e300, -1e300]],
            vec![f64::INFINITY, 1.0],
        )),
    ];
    let mut constant = LineChart::new("c", "x", "y").with_series(Series::new(
        "flat",
        vec![2.0, 2.0],
        vec![5.0, 5.0],
    ));
    constant.y = Axis::log("y");
    specs.push(ChartSpec::Line(constant));
    for (w, h) in [(1, 1), (80, 60), (5000, 3000)] {
        for s in &specs {
            let mut s = s.clone();
            match &mut s {
                ChartSpec::Line(c) => (c.width, c.height) = (w, h),
                ChartSpec::Scatter(c) => (c.width, c.height) = (w, h),
                ChartSpec::Heatmap(c) => (c.width, c.height) = (w, h),
                ChartSpec::Field(c) => (c.width, c.height) = (w, h),
                ChartSpec::Shape(c) => (c.width, c.height) = (w, h),
            }
            parse_svg(&s.render());
        }
    }
}

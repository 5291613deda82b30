//! A synthetic sample report that uses every block and chart kind: the
//! fixture of the renderer tests and of `examples/sample_report.rs`
//! (which `scripts/render-report.sh` screenshots). Its data are made-up
//! curves, not results.

use super::charts::{
    Axis, Category, ChartSpec, FieldHeatmap, HeatCell, Heatmap, LineChart, PointLabels,
    ScatterChart, Series, SeriesStyle, ValuesAt,
};
use super::model::{
    Block, ChartRef, CheckRow, Datum, Erratum, Report, Section, Table, Tolerance, Verdict,
};

/// A triangulated rectangle `[0, len] × [−wid/2, wid/2]` with `nx × ny`
/// vertices: (points, triangles).
pub fn strip_mesh(len: f64, wid: f64, nx: usize, ny: usize) -> (Vec<[f64; 2]>, Vec<[usize; 3]>) {
    let (nx, ny) = (nx.max(2), ny.max(2));
    let mut pts = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            pts.push([
                len * i as f64 / (nx - 1) as f64,
                wid * (j as f64 / (ny - 1) as f64 - 0.5),
            ]);
        }
    }
    let mut tris = Vec::with_capacity(2 * (nx - 1) * (ny - 1));
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let a = j * nx + i;
            tris.push([a, a + 1, a + nx + 1]);
            tris.push([a, a + nx + 1, a + nx]);
        }
    }
    (pts, tris)
}

fn chart(name: &str, caption: &str, spec: ChartSpec) -> Block {
    ChartRef::block(name, caption, spec)
}

/// The sample report.
pub fn sample_report() -> Report {
    let mut r = Report::new(
        "Sample report <all block kinds>",
        "latcon report kit (sample data)",
    );
    r.errata = vec![
        Erratum {
            id: "E1".into(),
            claim: "constant c equals 0.5".into(),
            printed: 0.5.into(),
            measured: 0.433013.into(),
            verdict: Verdict::Fails,
            location: "Table 1, row 2".into(),
            note: "printed value is off by a factor √3/2".into(),
        },
        Erratum {
            id: "E2".into(),
            claim: "error decays like n⁻²".into(),
            printed: "order 2".into(),
            measured: 1.02.into(),
            verdict: Verdict::Inconclusive,
            location: "§4, eq. (12)".into(),
            note: String::new(),
        },
    ];

    // Line chart: convergence of two methods on log–log axes.
    let n: Vec<f64> = (1..=7).map(|k| 2f64.powi(k)).collect();
    let a: Vec<f64> = n.iter().map(|n| 0.5 / (n * n)).collect();
    let b: Vec<f64> = n.iter().map(|n| 0.8 / n).collect();
    let mut with_zero = b.clone();
    with_zero[3] = 0.0;
    let mut conv = LineChart::new("Error against resolution", "resolution n", "error")
        .with_series(Series::new("method A (order 2)", n.clone(), a.clone()))
        .with_series(Series::new("method B (order 1)", n.clone(), b.clone()))
        .with_series(
            Series::new(
                "method C (one zero)",
                n.clone(),
                with_zero.iter().map(|v| v * 0.3).collect(),
            )
            .with_style(SeriesStyle::Markers),
        )
        .with_ref_line(1e-3, "tolerance: 1e-3");
    conv.x = Axis::log("resolution n");
    conv.y = Axis::log("error");
    let lin = LineChart::new("Value against parameter", "parameter t", "value")
        .with_series(Series::new(
            "f(t)",
            (0..=40).map(|i| i as f64 / 10.0).collect(),
            (0..=40)
                .map(|i| 0.866 + 0.1 * (i as f64 / 4.0).sin())
                .collect(),
        ))
        .with_series(
            Series::new(
                "samples",
                vec![0.5, 1.5, 2.5, 3.5],
                vec![0.9, 0.95, 0.8, 0.85],
            )
            .with_style(SeriesStyle::Markers),
        )
        .with_ref_line(3f64.sqrt() / 2.0, "reference: √3/2");
    let checks = vec![
        CheckRow {
            id: "C1".into(),
            title: "constant matches reference".into(),
            expected: (3f64.sqrt() / 2.0).into(),
            measured: 0.8660255.into(),
            tolerance: Tolerance::Relative(1e-6),
            pass: true,
            verdict: Verdict::Holds,
            note: "".into(),
            standing: Default::default(),
        },
        CheckRow {
            id: "C2".into(),
            title: "order of convergence ≥ 2 (a < b & c)".into(),
            expected: 2.0.into(),
            measured: 1.02.into(),
            tolerance: Tolerance::Absolute(0.1),
            pass: false,
            verdict: Verdict::Fails,
            note: "method B is first order".into(),
            standing: Default::default(),
        },
        CheckRow {
            id: "C3".into(),
            title: "minimum is stable".into(),
            expected: "no unstable modes".into(),
            measured: Datum::Null,
            tolerance: Tolerance::None,
            pass: false,
            verdict: Verdict::Inconclusive,
            note: "eigen-solver did not converge".into(),
            standing: Default::default(),
        },
        CheckRow {
            id: "C4".into(),
            title: "energy is finite".into(),
            expected: 1.25e-7.into(),
            measured: f64::NAN.into(),
            tolerance: Tolerance::Relative(1e-3),
            pass: false,
            verdict: Verdict::Fails,
            note: "".into(),
            standing: Default::default(),
        },
    ];
    r.sections.push(
        Section::new("curves", "Curves and checks")
            .with_intro(
                "Synthetic convergence curves.\n\nThe checks below are made up; \
                 `code spans` and <angle brackets> & ampersands are escaped.\n\
                 - one list item\n- another item",
            )
            .with_block(chart(
                "convergence",
                "Error against resolution (log–log); method C has a zero that the log axis cannot show.",
                ChartSpec::Line(conv),
            ))
            .with_block(chart("linear", "A linear chart with a reference line.", ChartSpec::Line(lin)))
            .with_block(Block::CheckTable(checks))
            .with_block(Block::KeyValues(vec![
                ("lattice size".into(), 112usize.into()),
                ("strain".into(), 0.1.into()),
                ("converged".into(), true.into()),
                ("minimiser".into(), "newton".into()),
            ]))
            .with_block(Block::Table(Table {
                caption: "Raw data of the convergence chart".into(),
                columns: vec!["n".into(), "error A".into(), "error B".into()],
                rows: n
                    .iter()
                    .zip(a.iter().zip(&b))
                    .map(|(n, (a, b))| vec![(*n).into(), (*a).into(), (*b).into()])
                    .collect(),
            })),
    );

    // Scatter: cost vs error with a Pareto front.
    let mut sc = ScatterChart::new("Speed against accuracy", "wall time (s)", "relative error");
    let groups = ["newton", "lbfgs", "fire"];
    for (g, name) in groups.iter().enumerate() {
        for k in 0..5 {
            let t = 0.05 * (g as f64 + 1.0) * 2f64.powi(k);
            let e =
                1e-2 / (1.0 + g as f64).powi(2) * 10f64.powi(-k) * (1.0 + 0.3 * (k as f64).sin());
            sc = sc.with_point(t, e, format!("{name} tol {k}"), *name);
        }
    }
    sc.labels = PointLabels::Pareto;
    r.sections.push(
        Section::new("speed", "Speed against accuracy")
            .with_intro("Each point is one run; the ringed points are Pareto-optimal.")
            .with_block(chart(
                "speed-accuracy",
                "Pareto front: no other run is both faster and more accurate.",
                ChartSpec::Scatter(sc),
            )),
    );

    // Categorical heatmap.
    let cats = [
        ("converged", "#4daf4a"),
        ("max-iterations", "#ffbf00"),
        ("line-search-failed", "#ff7f00"),
        ("non-finite", "#e41a1c"),
        ("self-intersecting", "#984ea3"),
    ];
    let rows: Vec<String> = ["newton", "lbfgs", "cg", "fire"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let cols: Vec<String> = (0..6)
        .map(|j| {
            format!(
                "k = 1e-{}, a = {}",
                3 + j % 3,
                if j < 3 { "2π" } else { "4π" }
            )
        })
        .collect();
    let cells = (0..rows.len())
        .map(|i| {
            (0..cols.len())
                .map(|j| {
                    if i == 2 && j == 5 {
                        return None;
                    }
                    let c = (i * 7 + j * 3) % 9;
                    let cat = if c < 5 { 0 } else { c - 4 };
                    Some(HeatCell {
                        category: cats[cat.min(4)].0.into(),
                        text: Some(format!("{}", 10 + 37 * c)),
                    })
                })
                .collect()
        })
        .collect();
    let hm = Heatmap {
        title: "Outcome per minimiser and case".into(),
        row_label: "minimiser".into(),
        col_label: "case (k, a)".into(),
        rows,
        cols,
        categories: cats
            .iter()
            .map(|(n, c)| Category::new(*n, Some(c)))
            .collect(),
        cells,
        width: 820,
        height: 420,
    };
    r.sections.push(
        Section::new("failures", "Failures")
            .with_intro("Outcome of every run; cell text is the iteration count.")
            .with_block(chart(
                "failure-heatmap",
                "How each run ended.",
                ChartSpec::Heatmap(hm),
            )),
    );

    // Field heatmaps on a strip.
    let (len, wid) = (4.0 * std::f64::consts::PI, 1.0);
    let (pts, tris) = strip_mesh(len, wid, 61, 9);
    let vals: Vec<f64> = pts
        .iter()
        .map(|p| (1.0 + (p[0] / 2.0).cos()) * (1.0 + p[1]).powi(2) * 1e-3)
        .collect();
    let f1 = FieldHeatmap::new(
        "Field on the flattened strip",
        "x",
        "y",
        "value",
        pts.clone(),
        vals.clone(),
    )
    .with_triangles(tris.clone(), ValuesAt::Points)
    .fit_height();
    let mut f2 = FieldHeatmap::new(
        "Same field, log colour scale, as points",
        "x",
        "y",
        "value (log)",
        pts.clone(),
        vals,
    );
    f2.color_scale = super::charts::Scale::Log;
    f2.point_radius = 4;
    let f2 = f2.fit_height();
    r.sections.push(
        Section::new("fields", "Fields")
            .with_intro("A scalar field drawn on triangles and on points.")
            .with_block(chart(
                "field-triangles",
                "Triangles coloured by the mean of their corners.",
                ChartSpec::Field(f1),
            ))
            .with_block(chart(
                "field-points",
                "The same values at the points, log colour scale; zeros are grey and flagged.",
                ChartSpec::Field(f2),
            ))
            .with_block(Block::Paragraph("End of the sample.".into())),
    );
    r
}

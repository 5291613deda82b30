//! Scaling-series tests: the plan, the fit, the verdict, the charts, the
//! point's scene file, the iteration times.

use std::path::Path;

use super::*;
use latcon_report::charts::line_chart;

fn point(m: usize, v: usize, steady: f64, first: f64) -> ScalingPoint {
    ScalingPoint {
        m,
        vertices: v,
        iterations: Some(4),
        first: Some(first),
        steady: Some(steady),
        krylov_iterations: Some(0),
        peak_bytes: Some(v as u64 * 20_000),
        bytes_per_vertex: Some(20_000.0),
        failure: None,
    }
}

fn series_with_exponent(p: f64) -> ScalingSeries {
    let pts = [(16, 2958), (24, 6525), (32, 11484), (64, 45240)]
        .iter()
        .map(|&(m, v)| point(m, v, 1e-5 * (v as f64).powf(p), 6e-5 * (v as f64).powf(p)))
        .collect();
    ScalingSeries::new(scaling_plan(StudySize::Default), pts)
}

/// Mutants: a fit of ln t against V (not ln V), or the slope's sign
/// flipped, give another exponent.
#[test]
fn the_fitted_exponent_of_a_power_law_is_its_power() {
    for p in [0.7, 1.0, 1.3, 1.44, 2.0] {
        let pts: Vec<(f64, f64)> = [220.0, 783.0, 2958.0, 11484.0, 179_697.0]
            .iter()
            .map(|&v: &f64| (v, 3.7e-6 * v.powf(p)))
            .collect();
        let f = fit_power_law(&pts).unwrap();
        assert!((f.exponent - p).abs() < 1e-12, "{p}: {f:?}");
        assert!((f.prefactor / 3.7e-6 - 1.0).abs() < 1e-9, "{f:?}");
        assert_eq!(f.points, 5);
        assert_eq!((f.v_min, f.v_max), (220.0, 179_697.0));
    }
    // a decreasing law has a negative exponent
    let pts = [(10.0, 1.0), (100.0, 0.1), (1000.0, 0.01)];
    assert!((fit_power_law(&pts).unwrap().exponent + 1.0).abs() < 1e-12);
    // what cannot be fitted is not
    assert_eq!(fit_power_law(&[(10.0, 1.0)]), None);
    assert_eq!(fit_power_law(&[(10.0, 1.0), (10.0, 2.0)]), None);
    assert_eq!(fit_power_law(&[(10.0, 1.0), (100.0, 0.0)]), None);
}

/// Mutants: a verdict with ≥ for ≤, or from another threshold than
/// the declared one, flips on one side of it.
#[test]
fn the_verdict_flips_where_the_exponent_crosses_the_threshold() {
    assert_eq!(SCALING_EXPONENT_MAX, 1.3);
    let below = series_with_exponent(SCALING_EXPONENT_MAX - 0.01);
    assert_eq!(below.verdict, Verdict::Holds, "{}", below.reason);
    let above = series_with_exponent(SCALING_EXPONENT_MAX + 0.01);
    assert_eq!(above.verdict, Verdict::Fails, "{}", above.reason);
    assert!(above.reason.contains("p = 1.310 > 1.3"), "{}", above.reason);
    // too few points in the target's range: inconclusive, either way
    let mut few = series_with_exponent(2.0);
    few.points.truncate(2);
    let few = ScalingSeries::new(few.plan, few.points);
    assert_eq!(few.verdict, Verdict::Inconclusive, "{}", few.reason);
    assert!(few.reason.contains("only 2"), "{}", few.reason);
    // points below the range do not count for the verdict, but for the
    // fit drawn
    let mut small = series_with_exponent(1.0);
    small.points.insert(0, point(4, 220, 1e3, 1e3));
    let small = ScalingSeries::new(small.plan, small.points);
    assert!((small.target_fit.unwrap().exponent - 1.0).abs() < 1e-9);
    assert_eq!(small.steady_fit.unwrap().points, 5);
    assert!(small.steady_fit.unwrap().exponent < 0.0);
}

/// Mutant: linear axes (or a log x with linear y) put decades at
/// unequal pixel distances.
#[test]
fn the_time_chart_is_log_log() {
    let pts = [(1000, 1e-2), (10_000, 1e-1), (100_000, 1.0)]
        .iter()
        .enumerate()
        .map(|(i, &(v, t))| point(i, v, t, t))
        .collect();
    let s = ScalingSeries::new(scaling_plan(StudySize::Default), pts);
    let svg = line_chart(&s.time_chart());
    // the first series' markers are the first circles drawn
    let circles = circle_centres(&svg);
    assert!(circles.len() >= 3, "{svg}");
    let (a, b, c) = (circles[0], circles[1], circles[2]);
    assert!(b.0 > a.0 && c.0 > b.0, "V grows to the right: {circles:?}");
    assert!(b.1 < a.1 && c.1 < b.1, "t grows upwards: {circles:?}");
    let dx = ((b.0 - a.0) - (c.0 - b.0)).abs();
    let dy = ((b.1 - a.1) - (c.1 - b.1)).abs();
    assert!(
        dx <= 1.0 && dy <= 1.0,
        "decades equally spaced: {circles:?}"
    );
    let sc = s.time_chart();
    assert!(
        sc.series[0].name.contains("p = 1.00"),
        "{}",
        sc.series[0].name
    );
}

fn circle_centres(svg: &str) -> Vec<(f64, f64)> {
    let attr = |tag: &str, name: &str| -> f64 {
        let key = format!("{name}=\"");
        let i = tag.find(&key).unwrap() + key.len();
        tag[i..].split('"').next().unwrap().parse().unwrap()
    };
    svg.split("<circle")
        .skip(1)
        .map(|t| {
            let tag = &t[..t.find('>').unwrap()];
            (attr(tag, "cx"), attr(tag, "cy"))
        })
        .collect()
}

/// Mutant: dropping failed points from the series (instead of keeping
/// them as missing) hides them from the table, the footer and the
/// summary.
#[test]
fn missing_points_are_shown_as_missing() {
    let mut s = series_with_exponent(1.2);
    s.points
        .push(ScalingPoint::missing(128, "failed: out of memory"));
    let s = ScalingSeries::new(s.plan, s.points);
    assert_eq!(s.points.len(), 5);
    assert_eq!(s.points[4].vertices, 1393 * 129, "planned V");
    assert_eq!(s.steady_fit.unwrap().points, 4);
    let t = s.table();
    assert_eq!(t.rows.len(), 5);
    let last = serde_json::to_string(&t.rows[4]).unwrap();
    assert!(last.contains("missing: failed: out of memory"), "{last}");
    for c in [s.time_chart(), s.memory_chart()] {
        let w = c.warnings();
        assert!(
            w.iter().any(|w| w.contains("1 non-finite point omitted")),
            "{w:?}"
        );
    }
    assert!(
        s.summary().contains("m = 128: failed: out of memory"),
        "{}",
        s.summary()
    );
    // a series measured nowhere says so per point
    let none = measure(
        None,
        Path::new("/nonexistent"),
        &scaling_plan(StudySize::Quick),
        "not run here",
        false,
    );
    assert_eq!(none.points.len(), 2);
    assert!(none
        .points
        .iter()
        .all(|p| p.failure.as_deref() == Some("not run here")));
    assert_eq!(none.verdict, Verdict::Inconclusive);
}

#[test]
fn iteration_times_from_the_history() {
    // start at 0.01, first iteration 0.5 s, then 0.1, 0.3, 0.1
    let t = [0.01, 0.51, 0.61, 0.91, 1.01];
    let (first, steady) = iteration_times(&t);
    assert!((first.unwrap() - 0.5).abs() < 1e-12);
    assert!((steady.unwrap() - 0.1).abs() < 1e-12);
    assert_eq!(iteration_times(&[0.0]), (None, None));
    assert_eq!(iteration_times(&[0.0, 1.0]).1, None);
    assert_eq!(planned_vertices(16), Some(2958));
}

/// What the child runs is the point's scene: its TOML file parses back
/// (through the loader a user's file takes) to the same value, with the
/// series' size, stretchability, budget and solver. A field lost in the
/// file (a serialisation skipping it) or set on the wrong key fails.
#[test]
fn the_point_scene_file_is_the_point_scene() {
    let plan = ScalingPlan {
        rows: vec![8],
        iterations: 3,
        linear_solver: LinearSolver::Krylov,
    };
    let scene = point_scene(8, &plan).unwrap();
    let text = toml::to_string(&scene).unwrap();
    let back = latcon_scene::parse(&text, "file", &[]).unwrap();
    assert_eq!(back, scene);
    assert_eq!(back.mesh.rows, Some(8));
    assert_eq!(back.mesh.aspect_ratio, Some(4.0 * std::f64::consts::PI));
    assert_eq!(back.model.stretchability, 1e-3);
    assert_eq!(back.minimiser.max_iterations, Some(3));
    assert_eq!(back.minimiser.linear_solver, LinearSolver::Krylov);
    assert!(back.output.history && !back.output.vtu);
}

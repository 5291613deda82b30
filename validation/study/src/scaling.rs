//! Newton's cost against mesh size (issue 10 item 4): the scaling series
//! of the report's speed section.
//!
//! Lives here: [`ScalingPlan`] and [`scaling_plan`] (the meshes of each
//! [`StudySize`]), [`measure`] (one `latcon run` child process per point,
//! so that each point's peak memory, the child's `VmHWM`, is its own),
//! [`ScalingSeries::new`] (fits and verdict from the points, pure),
//! [`fit_power_law`], [`verdict`], and the charts and table.
//!
//! Definitions:
//! * **case**: the lattice Möbius band at `a = 4π`, `k = 1e-3`, the
//!   Sadowsky-type start, `m` rows, Newton with the default step solve
//!   (`linear_solver = auto`), cut after [`ScalingPlan::iterations`]
//!   iterations (`gtol = 1e-12` so that none converges first);
//! * **first iteration**: the time from the minimiser's start to its first
//!   accepted point (the symbolic analysis of the factorisation included);
//! * **steady iteration**: the median time between later accepted points;
//! * **peak memory per vertex**: the child process's `VmHWM` over `V`
//!   (at small `V` the process's own baseline of a few MB dominates);
//! * **fitted exponent** `p`: least squares of `ln t` against `ln V` over
//!   the plotted points (finite, positive), the same points the chart
//!   draws; the verdict against issue 10's target uses the fit over the
//!   plotted points with `V ≥` [`SCALING_MIN_VERTICES`] and needs at least
//!   [`VERDICT_MIN_POINTS`] of them.
//!
//! A point that failed or was not measured stays in the series with its
//! reason: the table says so and the chart's footer counts it as omitted.

use std::path::Path;
use std::process::Command;

use latcon::minimise::LinearSolver;
use serde::{Deserialize, Serialize};

use super::plan::StudySize;
use super::rules::{SCALING_EXPONENT_MAX, SCALING_MIN_VERTICES};
use latcon_report::charts::{Axis, LineChart, Series, SeriesStyle};
use latcon_report::{Datum, Table, Verdict};
use latcon_scene::run::summary::RunSummary;

/// `a/π` of the scaling series.
pub const SCALING_A_PI: u32 = 4;
/// `k` of the scaling series.
pub const SCALING_K: f64 = 1e-3;
/// Points in the target range the verdict needs.
pub const VERDICT_MIN_POINTS: usize = 3;

/// The meshes and iterations of the series.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScalingPlan {
    /// `m` of each point.
    pub rows: Vec<usize>,
    /// Newton iterations per point.
    pub iterations: usize,
    /// `minimiser.linear_solver`.
    pub linear_solver: LinearSolver,
}

/// The series at each size: quick `m = 4, 8`; default `m = 4, 8, 16, 24,
/// 32` (≈ 10 s); full adds `m = 64, 128` (1.8·10⁵ points, minutes).
pub fn scaling_plan(size: StudySize) -> ScalingPlan {
    let (rows, iterations) = match size {
        StudySize::Quick => (vec![4, 8], 3),
        StudySize::Default => (vec![4, 8, 16, 24, 32], 4),
        StudySize::Full => (vec![4, 8, 16, 24, 32, 64, 128], 4),
    };
    ScalingPlan {
        rows,
        iterations,
        linear_solver: LinearSolver::Auto,
    }
}

/// The band's vertex count `V = N_l (m + 1)` for `m` rows at the series'
/// `a` (known without running it).
pub fn planned_vertices(m: usize) -> Option<usize> {
    latcon::mesh::StripSize::from_aspect_ratio(SCALING_A_PI as f64 * std::f64::consts::PI, m, 1.0)
        .ok()
        .map(|s| s.per_row * (m + 1))
}

/// One point of the series.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScalingPoint {
    pub m: usize,
    /// Mesh vertices (from the run, else planned).
    pub vertices: usize,
    /// Newton iterations run.
    pub iterations: Option<usize>,
    /// First iteration (s).
    pub first: Option<f64>,
    /// Median later iteration (s).
    pub steady: Option<f64>,
    /// CG iterations of Krylov step solves (0: direct).
    pub krylov_iterations: Option<usize>,
    /// The child process's peak resident memory (bytes).
    pub peak_bytes: Option<u64>,
    pub bytes_per_vertex: Option<f64>,
    /// Why there is no measurement (or only part of one).
    pub failure: Option<String>,
}

impl ScalingPoint {
    /// A point that was not measured, and why.
    pub fn missing(m: usize, why: impl Into<String>) -> Self {
        Self {
            m,
            vertices: planned_vertices(m).unwrap_or(0),
            iterations: None,
            first: None,
            steady: None,
            krylov_iterations: None,
            peak_bytes: None,
            bytes_per_vertex: None,
            failure: Some(why.into()),
        }
    }
}

/// `t ≈ c V^p` fitted by least squares in log–log.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Fit {
    pub exponent: f64,
    pub prefactor: f64,
    /// Points fitted.
    pub points: usize,
    pub v_min: f64,
    pub v_max: f64,
}

impl Fit {
    pub fn at(&self, v: f64) -> f64 {
        self.prefactor * v.powf(self.exponent)
    }
}

/// Least squares of `ln y` against `ln x` over the finite positive points;
/// `None` with fewer than two distinct `x`.
pub fn fit_power_law(points: &[(f64, f64)]) -> Option<Fit> {
    let raw: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|(x, y)| x.is_finite() && y.is_finite() && *x > 0.0 && *y > 0.0)
        .collect();
    if raw.len() < 2 {
        return None;
    }
    let pts: Vec<(f64, f64)> = raw.iter().map(|(x, y)| (x.ln(), y.ln())).collect();
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let exponent = sxy / sxx;
    Some(Fit {
        exponent,
        prefactor: (my - exponent * mx).exp(),
        points: pts.len(),
        v_min: raw.iter().map(|p| p.0).fold(f64::INFINITY, f64::min),
        v_max: raw.iter().map(|p| p.0).fold(0.0, f64::max),
    })
}

/// Issue 10's target `t_iter ∝ V^≤p` against `fit`, the fit over the
/// `in_range` plotted points of its range (module docs): holds at `p ≤`
/// [`SCALING_EXPONENT_MAX`], fails above, inconclusive with fewer than
/// [`VERDICT_MIN_POINTS`] points.
pub fn verdict(fit: Option<&Fit>, in_range: usize) -> (Verdict, String) {
    match fit {
        Some(f) if in_range >= VERDICT_MIN_POINTS && f.exponent.is_finite() => {
            let holds = f.exponent <= SCALING_EXPONENT_MAX;
            (
                if holds { Verdict::Holds } else { Verdict::Fails },
                format!(
                    "fitted p = {:.3} {} {SCALING_EXPONENT_MAX} over {} points, V = {:.0} … {:.0}",
                    f.exponent,
                    if holds { "≤" } else { ">" },
                    f.points,
                    f.v_min,
                    f.v_max
                ),
            )
        }
        _ => (
            Verdict::Inconclusive,
            format!(
                "only {in_range} measured point(s) with V ≥ {SCALING_MIN_VERTICES} (needs {VERDICT_MIN_POINTS}; `latcon report --full` runs more)"
            ),
        ),
    }
}

/// The series with its fits and verdict.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScalingSeries {
    pub plan: ScalingPlan,
    pub points: Vec<ScalingPoint>,
    /// Steady iteration time over every plotted point.
    pub steady_fit: Option<Fit>,
    /// First iteration time over every plotted point.
    pub first_fit: Option<Fit>,
    /// Steady iteration time over the plotted points with `V ≥`
    /// [`SCALING_MIN_VERTICES`]: the verdict's.
    pub target_fit: Option<Fit>,
    pub verdict: Verdict,
    pub reason: String,
}

/// `(V, value)` of the points that have the value (finite, positive): what
/// the charts draw and the fits use.
pub fn plotted(
    points: &[ScalingPoint],
    value: fn(&ScalingPoint) -> Option<f64>,
) -> Vec<(f64, f64)> {
    points
        .iter()
        .filter_map(|p| value(p).map(|v| (p.vertices as f64, v)))
        .filter(|(x, y)| x.is_finite() && y.is_finite() && *x > 0.0 && *y > 0.0)
        .collect()
}

impl ScalingSeries {
    /// Fits and verdict of `points` (pure).
    pub fn new(plan: ScalingPlan, points: Vec<ScalingPoint>) -> Self {
        let steady = plotted(&points, |p| p.steady);
        let in_range: Vec<(f64, f64)> = steady
            .iter()
            .copied()
            .filter(|(v, _)| *v >= SCALING_MIN_VERTICES as f64)
            .collect();
        let target_fit = fit_power_law(&in_range);
        let (verdict, reason) = verdict(target_fit.as_ref(), in_range.len());
        Self {
            steady_fit: fit_power_law(&steady),
            first_fit: fit_power_law(&plotted(&points, |p| p.first)),
            target_fit,
            verdict,
            reason,
            plan,
            points,
        }
    }

    fn missing(&self) -> Vec<String> {
        self.points
            .iter()
            .filter_map(|p| p.failure.as_ref().map(|f| format!("m = {}: {f}", p.m)))
            .collect()
    }

    /// Seconds per iteration against `V`, log–log, with the fit and issue
    /// 10's target slope. Every planned point is in the series (a missing
    /// one as NaN, which the chart counts as omitted).
    pub fn time_chart(&self) -> LineChart {
        let mut c = LineChart::new(
            format!(
                "Newton's time per iteration against mesh size (a = {}π, k = {:.0e}, lattice)",
                SCALING_A_PI, SCALING_K
            ),
            "vertices V",
            "seconds per iteration",
        );
        c.x = Axis::log("vertices V");
        c.y = Axis::log("seconds per iteration");
        let xs: Vec<f64> = self.points.iter().map(|p| p.vertices as f64).collect();
        let ys = |f: fn(&ScalingPoint) -> Option<f64>| -> Vec<f64> {
            self.points
                .iter()
                .map(|p| f(p).unwrap_or(f64::NAN))
                .collect()
        };
        let p_of =
            |f: &Option<Fit>| f.map_or("no fit".into(), |f| format!("p = {:.2}", f.exponent));
        c.series.push(
            Series::new(
                format!("steady, {}", p_of(&self.steady_fit)),
                xs.clone(),
                ys(|p| p.steady),
            )
            .with_style(SeriesStyle::LineAndMarkers),
        );
        c.series.push(
            Series::new(
                format!("first, {}", p_of(&self.first_fit)),
                xs,
                ys(|p| p.first),
            )
            .with_style(SeriesStyle::LineAndMarkers),
        );
        if let Some(f) = self.steady_fit {
            c.series.push(
                Series::new(
                    format!("fit c·V^{:.2}", f.exponent),
                    vec![f.v_min, f.v_max],
                    vec![f.at(f.v_min), f.at(f.v_max)],
                )
                .with_style(SeriesStyle::Line),
            );
        }
        // the target's slope through the first steady point of its range
        let steady = plotted(&self.points, |p| p.steady);
        if let Some(&(v0, t0)) = steady
            .iter()
            .find(|(v, _)| *v >= SCALING_MIN_VERTICES as f64)
        {
            let v1 = steady.last().map_or(v0, |p| p.0).max(v0 * 10.0);
            c.series.push(
                Series::new(
                    format!("target V^{SCALING_EXPONENT_MAX}"),
                    vec![v0, v1],
                    vec![t0, t0 * (v1 / v0).powf(SCALING_EXPONENT_MAX)],
                )
                .with_style(SeriesStyle::Line),
            );
        }
        c
    }

    /// Peak memory per vertex against `V` (log–log), with issue 10's 5
    /// KB/vertex target as a reference line.
    pub fn memory_chart(&self) -> LineChart {
        let mut c = LineChart::new(
            "Peak resident memory per vertex against mesh size (one process per point)",
            "vertices V",
            "peak resident memory per vertex (KB)",
        )
        .with_ref_line(5.0, "target: 5 KB/vertex");
        c.x = Axis::log("vertices V");
        c.y = Axis::log("peak resident memory per vertex (KB)");
        c.series.push(Series::new(
            "VmHWM / V",
            self.points.iter().map(|p| p.vertices as f64).collect(),
            self.points
                .iter()
                .map(|p| p.bytes_per_vertex.map_or(f64::NAN, |b| b / 1024.0))
                .collect(),
        ));
        c
    }

    /// One row per planned point, missing ones with their reason.
    pub fn table(&self) -> Table {
        Table {
            caption: format!(
                "Scaling series: a = {}π, k = {:.0e}, lattice, Sadowsky-type start, {} Newton iterations per point, linear_solver = {}, one `latcon run` process per point",
                SCALING_A_PI, SCALING_K, self.plan.iterations, self.plan.linear_solver.as_str()
            ),
            columns: [
                "m",
                "V",
                "iterations",
                "first iteration (s)",
                "steady iteration (s)",
                "CG iterations",
                "peak memory (MB)",
                "KB/vertex",
                "status",
            ]
            .map(String::from)
            .to_vec(),
            rows: self
                .points
                .iter()
                .map(|p| {
                    vec![
                        p.m.into(),
                        p.vertices.into(),
                        p.iterations.into(),
                        p.first.into(),
                        p.steady.into(),
                        p.krylov_iterations.into(),
                        p.peak_bytes.map(|b| b as f64 / (1024.0 * 1024.0)).into(),
                        p.bytes_per_vertex.map(|b| b / 1024.0).into(),
                        match &p.failure {
                            Some(f) => Datum::from(format!("missing: {f}")),
                            None => Datum::from("measured"),
                        },
                    ]
                })
                .collect(),
        }
    }

    /// The paragraph beside the charts: fits, verdict, missing points.
    pub fn summary(&self) -> String {
        let fit = |f: &Option<Fit>| {
            f.map_or("no fit (fewer than two plotted points)".to_string(), |f| {
                format!(
                    "p = {:.3} over {} plotted points (V = {:.0} … {:.0})",
                    f.exponent, f.points, f.v_min, f.v_max
                )
            })
        };
        let missing = self.missing();
        format!(
            "Fitted exponents (least squares of ln t against ln V over the plotted points): steady iteration {}; first iteration {}; steady iteration for V ≥ {SCALING_MIN_VERTICES}: {}. The target, time per iteration ∝ V^≤{SCALING_EXPONENT_MAX} (stated before this measurement, for V = 3·10³ … 7·10⁵): **{}** — {}.{}",
            fit(&self.steady_fit),
            fit(&self.first_fit),
            fit(&self.target_fit),
            self.verdict.label(),
            self.reason,
            if missing.is_empty() {
                String::new()
            } else {
                format!(
                    " Missing points (in the table, omitted from the charts and fits): {}.",
                    missing.join("; ")
                )
            }
        )
    }
}

/// Runs one point as `exe run mobius …` into `dir` and reads its
/// `mobius.json` back.
pub fn measure_point(exe: &Path, dir: &Path, m: usize, plan: &ScalingPlan) -> ScalingPoint {
    match run_point(exe, dir, m, plan) {
        Ok(p) => p,
        Err(e) => ScalingPoint::missing(m, format!("failed: {e}")),
    }
}

/// The scene of the point at `m`: the built-in `mobius` band at `a = 4π`,
/// `k = 1e-3`, cut after the plan's iterations (`gtol = 1e-12`, which none
/// reaches first), with its history and no `.vtu`.
pub fn point_scene(m: usize, plan: &ScalingPlan) -> Result<latcon_scene::Scene, String> {
    let (base, source) = latcon_scene::load("mobius", &[]).map_err(|e| e.to_string())?;
    let mut scene = base
        .with_strip(SCALING_A_PI as f64 * std::f64::consts::PI, m)
        .with_stretchability(SCALING_K)
        .with_gradient_tolerance(1e-12);
    scene.minimiser.max_iterations = Some(plan.iterations);
    scene.minimiser.linear_solver = plan.linear_solver;
    scene.output.history = true;
    scene.output.vtu = false;
    scene.validated(&source).map_err(|e| e.to_string())
}

fn run_point(exe: &Path, dir: &Path, m: usize, plan: &ScalingPlan) -> Result<ScalingPoint, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    // the child runs the scene as a file: what it computes is this value
    let file = dir.join("scene.toml");
    let text = toml::to_string(&point_scene(m, plan)?).map_err(|e| e.to_string())?;
    latcon::io::write_atomic(&file, text.as_bytes()).map_err(|e| e.to_string())?;
    let out = Command::new(exe)
        .args(["run", "--quiet"])
        .arg(&file)
        .arg("--out")
        .arg(dir)
        .output()
        .map_err(|e| e.to_string())?;
    // exit 3: not converged, as a run cut after a few iterations is
    if !out.status.success() && out.status.code() != Some(3) {
        let err = String::from_utf8_lossy(&out.stderr);
        return Err(format!(
            "latcon run exited with {}: {}",
            out.status,
            err.trim().lines().last().unwrap_or("")
        ));
    }
    let path = dir.join("mobius.json");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let summary: RunSummary = serde_json::from_str(&text).map_err(|e| e.to_string())?;
    let minimiser = summary.minimiser.ok_or("no minimiser record")?;
    let times: Vec<f64> = minimiser
        .history
        .unwrap_or_default()
        .iter()
        .filter_map(|h| h.time)
        .collect();
    let (first, steady) = iteration_times(&times);
    let memory = summary.memory;
    Ok(ScalingPoint {
        m,
        vertices: summary.mesh.vertices,
        iterations: Some(minimiser.iterations),
        first,
        steady,
        krylov_iterations: Some(minimiser.krylov_iterations),
        peak_bytes: memory.map(|m| m.peak_resident_bytes),
        bytes_per_vertex: memory.map(|m| m.bytes_per_vertex),
        failure: match (first, steady, memory) {
            (None, _, _) => Some("no iteration recorded".into()),
            (_, None, _) => Some("one iteration only: no steady time".into()),
            (_, _, None) => Some("no peak memory (not Linux?)".into()),
            _ => None,
        },
    })
}

/// First iteration and median later iteration from the accepted points'
/// times since the minimiser started (the first is the start itself).
pub fn iteration_times(times: &[f64]) -> (Option<f64>, Option<f64>) {
    let mut steps: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    if steps.is_empty() {
        return (None, None);
    }
    let first = steps.remove(0);
    steps.sort_by(f64::total_cmp);
    (Some(first), steps.get(steps.len() / 2).copied())
}

/// Measures every point of `plan` with `exe` (one child process each, in
/// turn) into `out/m<m>/`; without `exe`, every point is missing with the
/// reason `not_run`.
pub fn measure(
    exe: Option<&Path>,
    out: &Path,
    plan: &ScalingPlan,
    not_run: &str,
    show_progress: bool,
) -> ScalingSeries {
    let points = plan
        .rows
        .iter()
        .map(|&m| match exe {
            Some(exe) => {
                if show_progress {
                    eprintln!(
                        "scaling series: m = {m} ({} points), {} iterations",
                        planned_vertices(m).unwrap_or(0),
                        plan.iterations
                    );
                }
                measure_point(exe, &out.join(format!("m{m}")), m, plan)
            }
            None => ScalingPoint::missing(m, not_run),
        })
        .collect();
    ScalingSeries::new(plan.clone(), points)
}

#[cfg(test)]
mod tests {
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
}

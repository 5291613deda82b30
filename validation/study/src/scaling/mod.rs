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

use latcon::minimise::LinearSolver;
use serde::{Deserialize, Serialize};

use super::plan::StudySize;
use super::rules::{SCALING_EXPONENT_MAX, SCALING_MIN_VERTICES};
use latcon_report::charts::{Axis, LineChart, Series, SeriesStyle};
use latcon_report::{Datum, Table, Verdict};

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

mod measure;
#[cfg(test)]
mod tests;

pub use measure::{iteration_times, measure, measure_point, point_scene};

//! The first speed-against-accuracy chart: one scene over resolutions and
//! minimisers.
//!
//! Lives here: [`speed_accuracy`]. Scene `mobius` (a = 2π, k = 1e-3,
//! Sadowsky-type start) at several row counts m with every minimiser; the
//! error of each run is `|Ψ − Ψ_ref|/Ψ_ref` against Newton at the finest
//! resolution, so it contains both the discretisation error (coarser m) and
//! the solver's own error (stopping at |∇E| ≤ 1e-8); the cost is the
//! minimiser's wall time. The Pareto front marks the runs no other run beats
//! on both.

use serde::Serialize;

use crate::report::charts::{ChartSpec, ScatterChart};
use crate::report::{Block, ChartRef, Datum, Section, Table};
use crate::run::run_scene;
use crate::scene;

/// One run of the study.
#[derive(Debug, Clone, Serialize)]
pub struct SpeedPoint {
    pub rows: usize,
    pub per_row: usize,
    pub vertices: usize,
    pub method: String,
    pub stop: String,
    pub iterations: usize,
    pub wall_time: f64,
    pub psi: f64,
    pub relative_error: f64,
}

/// The study's data.
#[derive(Debug, Clone, Serialize)]
pub struct SpeedStudy {
    pub scene: String,
    pub reference_rows: usize,
    pub reference_psi: f64,
    pub points: Vec<SpeedPoint>,
}

/// Runs the study (`quick`: fewer and smaller resolutions).
pub fn speed_accuracy(quick: bool, show_progress: bool) -> Result<SpeedStudy, String> {
    let (rows, reference_rows): (&[usize], usize) = if quick {
        (&[4, 6], 8)
    } else {
        (&[4, 6, 8, 12], 20)
    };
    let run = |m: usize, method: &str| -> Result<crate::run::RunOutcome, String> {
        let (sc, source) = scene::load("mobius", &[format!("m={m}"), format!("method={method}")])
            .map_err(|e| e.to_string())?;
        run_scene(&sc, &source, show_progress)
    };
    let reference = run(reference_rows, "newton")?;
    let reference_psi = reference.final_energies.lattice.psi;
    let mut points = Vec::new();
    for &m in rows {
        for method in ["newton", "lbfgs", "cg", "fire"] {
            let o = run(m, method)?;
            let r = o.minimiser.as_ref().expect("a minimisation");
            let psi = o.final_energies.lattice.psi;
            points.push(SpeedPoint {
                rows: m,
                per_row: o.mesh.strip.map(|s| s.per_row).unwrap_or(0),
                vertices: o.mesh.lattice.n_vertices(),
                method: method.into(),
                stop: r.stop.as_str().into(),
                iterations: r.iterations,
                wall_time: r.wall_time,
                psi,
                relative_error: ((psi - reference_psi) / reference_psi).abs(),
            });
        }
    }
    Ok(SpeedStudy {
        scene: "mobius (a = 2π, k = 1e-3, Sadowsky-type start)".into(),
        reference_rows,
        reference_psi,
        points,
    })
}

/// The report section of the study.
pub fn speed_section(s: &SpeedStudy) -> Section {
    let mut chart = ScatterChart::new(
        "Speed against accuracy: mobius, a = 2π, k = 1e-3",
        "minimiser wall time (s)",
        "|Ψ − Ψ_ref| / Ψ_ref",
    );
    for p in &s.points {
        chart = chart.with_point(
            p.wall_time,
            p.relative_error,
            format!("{} m={}", p.method, p.rows),
            p.method.clone(),
        );
    }
    let front = chart.front();
    let table = Table {
        caption: format!(
            "Every run of the chart. Reference: Newton at m = {} (Ψ_ref = {:.10e}).",
            s.reference_rows, s.reference_psi
        ),
        columns: vec![
            "m".into(),
            "N_l".into(),
            "vertices".into(),
            "method".into(),
            "stop".into(),
            "iterations".into(),
            "wall time (s)".into(),
            "Ψ".into(),
            "relative error".into(),
            "Pareto-optimal".into(),
        ],
        rows: s
            .points
            .iter()
            .enumerate()
            .map(|(i, p)| {
                vec![
                    (p.rows as i64).into(),
                    (p.per_row as i64).into(),
                    (p.vertices as i64).into(),
                    Datum::Text(p.method.clone()),
                    Datum::Text(p.stop.clone()),
                    (p.iterations as i64).into(),
                    p.wall_time.into(),
                    p.psi.into(),
                    p.relative_error.into(),
                    front.contains(&i).into(),
                ]
            })
            .collect(),
    };
    // measured, per resolution: the fastest converged method
    let mut fastest = Vec::new();
    let mut ms: Vec<usize> = s.points.iter().map(|p| p.rows).collect();
    ms.dedup();
    for m in ms {
        if let Some(p) = s
            .points
            .iter()
            .filter(|p| p.rows == m && p.stop.starts_with("converged"))
            .min_by(|a, b| a.wall_time.total_cmp(&b.wall_time))
        {
            fastest.push(format!(
                "m = {m}: {} ({:.3} s, error {:.1e})",
                p.method, p.wall_time, p.relative_error
            ));
        }
    }
    Section::new("speed-accuracy", "Speed against accuracy (one scene)")
        .with_intro(format!(
            "Error against cost over resolutions and minimisers for the built-in `mobius` scene (log–log). \
             All runs stop at |∇E| ≤ 1e-8, so the error is mostly the resolution's; at one resolution the \
             methods differ in cost. Fastest converged method per resolution (measured in this run): {}.",
            fastest.join("; ")
        ))
        .with_block(Block::Chart(ChartRef {
            name: "speed-accuracy-mobius".into(),
            caption: "Each point is one run; ringed points form the Pareto front (no other run both faster and \
                      more accurate)."
                .into(),
            spec: ChartSpec::Scatter(chart),
        }))
        .with_block(Block::Table(table))
}

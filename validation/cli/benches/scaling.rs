//! Newton's cost against mesh size, direct and Krylov step solves (issue
//! 10 item 4): the a = 4π Möbius band, lattice, k = 1e-3, Sadowsky-type
//! start, `m` rows for each `m` of `LATCON_BENCH_SCALING_M` (default
//! `16,32,64`; `128` is 1.8·10⁵ points, `512` ≈ 2.9·10⁶), each case a
//! separate `latcon run` process so that its peak memory (`VmHWM`, the
//! run's `memory` record) is its own.
//!
//! Run: `cargo bench -p latcon-cli --bench scaling` (minutes).
//! Prints per case: points, Newton iterations run (`LATCON_BENCH_ITERATIONS`,
//! default 3), the first iteration's time (symbolic analysis included), the
//! median later iteration, CG iterations (Krylov), peak bytes per vertex;
//! then, per solver, the least-squares exponent `p` of steady time ∝ V^p.
//! No criterion: one run of each case is minutes at the large sizes.
//! The runs and fits are the report's (`study::scaling`, whose short
//! series is the speed section's chart).

use std::path::Path;

use latcon::minimise::LinearSolver;

use latcon_study::scaling::{fit_power_law, measure_point, ScalingPlan};

fn main() {
    let ms: Vec<usize> = std::env::var("LATCON_BENCH_SCALING_M")
        .unwrap_or_else(|_| "16,32,64".into())
        .split(',')
        .filter_map(|s| s.trim().parse().ok())
        .collect();
    let iterations: usize = std::env::var("LATCON_BENCH_ITERATIONS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(3);
    let exe = Path::new(env!("CARGO_BIN_EXE_latcon"));
    println!("a = 4π, k = 1e-3, lattice, {iterations} Newton iterations per case");
    println!("solver  m     points   first(s)  steady(s)  CG its   KB/vertex");
    for solver in [LinearSolver::Direct, LinearSolver::Krylov] {
        let plan = ScalingPlan {
            rows: ms.clone(),
            iterations,
            linear_solver: solver,
        };
        let solver = solver.as_str();
        let mut series = Vec::new();
        for &m in &ms {
            let dir = tempfile::tempdir().expect("a temporary directory");
            let c = measure_point(exe, dir.path(), m, &plan);
            let show = |v: Option<f64>| v.map_or("-".into(), |v| format!("{v:.3}"));
            println!(
                "{solver:7} {m:<5} {:>8} {:>9} {:>10} {:>7} {:>10}{}",
                c.vertices,
                show(c.first),
                show(c.steady),
                c.krylov_iterations.map_or("-".into(), |k| k.to_string()),
                c.bytes_per_vertex
                    .map_or("-".into(), |b| format!("{:.1}", b / 1024.0)),
                c.failure.map(|f| format!("  ({f})")).unwrap_or_default()
            );
            if let Some(t) = c.steady {
                series.push((c.vertices as f64, t));
            }
        }
        if let Some(f) = fit_power_law(&series) {
            println!(
                "{solver}: steady iteration time ∝ V^{:.2} over {} sizes",
                f.exponent, f.points
            );
        }
    }
}

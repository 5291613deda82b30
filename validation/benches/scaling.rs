//! Newton's cost against mesh size, direct and Krylov step solves (issue
//! 10 item 4): the a = 4π Möbius band, lattice, k = 1e-3, Sadowsky-type
//! start, `m` rows for each `m` of `LATCON_BENCH_SCALING_M` (default
//! `16,32,64`; `128` is 1.8·10⁵ points, `512` ≈ 2.9·10⁶), each case a
//! separate `latcon run` process so that its peak memory (`VmHWM`, the
//! run's `memory` record) is its own.
//!
//! Run: `cargo bench -p latcon-validation --bench scaling` (minutes).
//! Prints per case: points, Newton iterations run (`LATCON_BENCH_ITERATIONS`,
//! default 3), the first iteration's time (symbolic analysis included), the
//! median later iteration, CG iterations (Krylov), peak bytes per vertex;
//! then, per solver, the least-squares exponent `p` of steady time ∝ V^p.
//! No criterion: one run of each case is minutes at the large sizes.

use std::process::Command;

use latcon_validation::run::summary::RunSummary;

struct Case {
    points: usize,
    first: f64,
    steady: f64,
    krylov: usize,
    bytes_per_vertex: Option<f64>,
}

fn run(m: usize, solver: &str, iterations: usize) -> Result<Case, String> {
    let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
    let out = Command::new(env!("CARGO_BIN_EXE_latcon"))
        .args(["run", "mobius", "--quiet"])
        .args(["--set", "a=4pi", "--set", &format!("m={m}")])
        .args(["--set", "k=1e-3", "--set", "gtol=1e-12"])
        .args(["--set", &format!("max_iterations={iterations}")])
        .args(["--set", &format!("linear_solver={solver}")])
        .args(["--set", "output.history=true", "--set", "output.vtu=false"])
        .arg("--out")
        .arg(dir.path())
        .output()
        .map_err(|e| e.to_string())?;
    // exit 3: not converged, as a case cut at a few iterations is
    if !out.status.success() && out.status.code() != Some(3) {
        return Err(String::from_utf8_lossy(&out.stderr).into_owned());
    }
    let text =
        std::fs::read_to_string(dir.path().join("mobius.json")).map_err(|e| e.to_string())?;
    let summary: RunSummary = serde_json::from_str(&text).map_err(|e| e.to_string())?;
    let minimiser = summary.minimiser.ok_or("no minimiser record")?;
    let times: Vec<f64> = minimiser
        .history
        .unwrap_or_default()
        .iter()
        .filter_map(|h| h.time)
        .collect();
    let mut steps: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    if steps.is_empty() {
        return Err("fewer than one iteration recorded".into());
    }
    let first = steps.remove(0);
    steps.sort_by(f64::total_cmp);
    let steady = steps.get(steps.len() / 2).copied().unwrap_or(f64::NAN);
    Ok(Case {
        points: summary.mesh.vertices,
        first,
        steady,
        krylov: minimiser.krylov_iterations,
        bytes_per_vertex: summary.memory.map(|m| m.bytes_per_vertex),
    })
}

/// Least-squares slope of `ln y` against `ln x`.
fn exponent(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (lx, ly): (Vec<f64>, Vec<f64>) = points.iter().map(|(x, y)| (x.ln(), y.ln())).unzip();
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let sxy: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = lx.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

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
    println!("a = 4π, k = 1e-3, lattice, {iterations} Newton iterations per case");
    println!("solver  m     points   first(s)  steady(s)  CG its   KB/vertex");
    for solver in ["direct", "krylov"] {
        let mut series = Vec::new();
        for &m in &ms {
            match run(m, solver, iterations) {
                Ok(c) => {
                    println!(
                        "{solver:7} {m:<5} {:>8} {:>9.3} {:>10.3} {:>7} {:>10}",
                        c.points,
                        c.first,
                        c.steady,
                        c.krylov,
                        c.bytes_per_vertex
                            .map_or("-".into(), |b| format!("{:.1}", b / 1024.0))
                    );
                    if c.steady.is_finite() && c.steady > 0.0 {
                        series.push((c.points as f64, c.steady));
                    }
                }
                Err(e) => println!("{solver:7} {m:<5} failed: {e}"),
            }
        }
        if series.len() >= 2 {
            println!(
                "{solver}: steady iteration time ∝ V^{:.2} over {} sizes",
                exponent(&series),
                series.len()
            );
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn exponent_of_a_power_law() {
        let pts: Vec<(f64, f64)> = [1e3, 1e4, 1e5]
            .iter()
            .map(|&x| (x, 3.0 * x.powf(1.4)))
            .collect();
        assert!((super::exponent(&pts) - 1.4).abs() < 1e-12);
    }
}

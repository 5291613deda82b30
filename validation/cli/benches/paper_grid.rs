//! The paper grid (issue 10 item 4): the 37 lattice Möbius bands of the
//! paper's `(k, a)` grid from the Sadowsky-type start, Newton at the
//! scene's defaults (gtol 1e-8), at `m = 8` (and `16`), one case after
//! another in this process, single-threaded as in a sweep.
//!
//! Run: `cargo bench -p latcon-cli --bench paper_grid` (minutes:
//! criterion's minimum of 10 samples of the whole grid, ~20 s each at
//! `m = 8`). `LATCON_BENCH_PAPER_M=8,16` adds the `m = 16` grid (much
//! longer); `LATCON_BENCH_QUICK=1` prints the table and skips the
//! criterion timing. Before timing, every band is run once with the
//! default Newton and once with the classic one (`corrector=false
//! homotopy=false minimiser.shift_decrease=10`: the Newton before issue
//! 10), and per grid it prints the bands converged, the iterations and
//! minimiser time summed over the bands, the ratios classic/default, and
//! the bands whose Ψ differs by more than 1e-8 relative.

use criterion::{criterion_group, criterion_main, Criterion};
use latcon_scene::run::run_scene;
use latcon_study::sweep::grid::{MODELS, STARTS};
use latcon_study::sweep::{GridChoice, Resolution, Sweep, SweepOptions};

const CLASSIC: [&str; 3] = [
    "corrector=false",
    "homotopy=false",
    "minimiser.shift_decrease=10",
];

fn grid(m: usize, overrides: &[&str]) -> Sweep {
    let resolution = match m {
        8 => Resolution::Paper,
        16 => Resolution::Fine,
        _ => panic!("the paper grid has m = 8 (paper) or 16 (fine), not {m}"),
    };
    Sweep::build(
        "mobius",
        SweepOptions {
            grid: GridChoice::Paper,
            resolution,
            models: MODELS[..1].to_vec(),
            starts: STARTS[..1].to_vec(),
            continuation: false,
            base_overrides: overrides.iter().map(|s| s.to_string()).collect(),
            custom: None,
            mutant: None,
        },
    )
    .expect("the paper grid builds")
}

/// One band: (id, converged, iterations, minimiser seconds, Ψ).
type Band = (String, bool, usize, f64, f64);

fn run_grid(sweep: &Sweep) -> Vec<Band> {
    sweep
        .cases
        .iter()
        .map(|c| {
            let o = run_scene(&c.scene, "bench", false).expect("the band runs");
            let r = o.minimiser.as_ref().expect("a minimisation");
            let psi = o.final_energies.lattice.psi;
            (
                c.id.clone(),
                r.stop.converged(),
                r.iterations,
                r.wall_time,
                psi,
            )
        })
        .collect()
}

fn totals(b: &[Band]) -> (usize, usize, f64) {
    (
        b.iter().filter(|b| b.1).count(),
        b.iter().map(|b| b.2).sum(),
        b.iter().map(|b| b.3).sum(),
    )
}

fn bench(c: &mut Criterion) {
    let ms: Vec<usize> = std::env::var("LATCON_BENCH_PAPER_M")
        .unwrap_or_else(|_| "8".into())
        .split(',')
        .filter_map(|s| s.trim().parse().ok())
        .collect();
    let quick = std::env::var_os("LATCON_BENCH_QUICK").is_some();
    let mut group = c.benchmark_group("paper-grid");
    group.sample_size(10);
    for m in ms {
        let default = grid(m, &[]);
        let classic = grid(m, &CLASSIC);
        let d = run_grid(&default);
        let k = run_grid(&classic);
        let (dc, di, dt) = totals(&d);
        let (kc, ki, kt) = totals(&k);
        eprintln!(
            "paper grid m = {m}: {} bands; default Newton: {dc} converged, {di} iterations, {dt:.2} s minimiser time; classic: {kc} converged, {ki} iterations, {kt:.2} s (classic/default: {:.2}× iterations, {:.2}× time)",
            d.len(),
            ki as f64 / di.max(1) as f64,
            kt / dt
        );
        for (a, b) in d.iter().zip(&k) {
            let rel = ((a.4 - b.4) / b.4).abs();
            if rel > 1e-8 || a.1 != b.1 {
                eprintln!(
                    "  {}: default {} its Ψ = {:.12e} ({}), classic {} its Ψ = {:.12e} ({}), |ΔΨ|/Ψ = {rel:.1e}",
                    a.0,
                    a.2,
                    a.4,
                    if a.1 { "converged" } else { "not converged" },
                    b.2,
                    b.4,
                    if b.1 { "converged" } else { "not converged" },
                );
            }
        }
        if quick {
            continue;
        }
        group.bench_function(format!("m{m}-default"), |b| b.iter(|| run_grid(&default)));
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

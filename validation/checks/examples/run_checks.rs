//! Runs the four numerical checks and prints every result and the timings.
//!
//! `cargo run --release -p latcon-checks --example run_checks [-- --quick] [--json FILE]`

use std::time::Instant;

use latcon_checks::{dilatation, graphene, helix, moduli, CheckResult, Summary};

fn print(name: &str, results: &[CheckResult], seconds: f64) {
    println!("== {name}: {:?}, {seconds:.3} s", Summary::of(results));
    for r in results {
        println!(
            "  [{:?}{}] {}: expected {:.12e}, measured {:.12e} (tol {:e} {:?}) {}",
            r.verdict,
            if r.is_erratum { ", erratum" } else { "" },
            r.id,
            r.expected,
            r.measured,
            r.tolerance,
            r.tolerance_kind,
            r.note
        );
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let quick = args.iter().any(|a| a == "--quick");
    let json = args
        .iter()
        .position(|a| a == "--json")
        .and_then(|i| args.get(i + 1).cloned());
    let t = Instant::now();
    let m = moduli::run(quick);
    print("moduli", &m.results, m.wall_time);
    for row in &m.table {
        println!(
            "  {:5} {:32} measured {:.12} SI {:.12} exact {:.12} ratio {:.9} residual {:.2e}",
            row.symbol,
            row.name,
            row.measured,
            row.si,
            row.lattice_exact,
            row.ratio_to_si,
            row.fit_residual
        );
    }
    let h = helix::run(quick);
    print("helix", &h.results, h.wall_time);
    let d = dilatation::run(quick);
    print("dilatation", &d.results, d.wall_time);
    let g = graphene::run(quick);
    print("graphene", &g.results, g.wall_time);
    for row in &g.table {
        println!(
            "  {:50} [{}] printed {:.4e} recomputed {:.4e} measured-moduli {:.4e} — {}",
            row.quantity, row.unit, row.printed, row.recomputed, row.measured_moduli, row.verdict
        );
    }
    println!("total {:.3} s (quick = {quick})", t.elapsed().as_secs_f64());
    if let Some(path) = json {
        let v = serde_json::json!({"moduli": m, "helix": h, "dilatation": d, "graphene": g});
        std::fs::write(&path, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    }
}

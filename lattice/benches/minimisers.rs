//! Each minimiser on the a = 4π, m = 16 Möbius band (2958 points) at
//! k = 1e-3 from the Sadowsky-type start to |∇E| ≤ 1e-8.
//!
//! Run: `cargo bench -p latcon-lattice --bench minimisers` (about 10 min:
//! criterion's minimum of 10 samples per method). Before timing, every
//! method is run once and the benchmark panics unless all four reach the
//! same Ψ to 1e-9 relative; iterations and Ψ are printed.

use criterion::{criterion_group, criterion_main, Criterion};
use latcon::embed::{embed, flatten, SadowskyBand, DEFAULT_RHO};
use latcon::mesh::{mobius, StripSize};
use latcon::minimise::{minimise, FireParams, Method, MinimiseOptions, StopCriteria};
use latcon_lattice::{LatticeModel, LatticeTerms};

fn options(method: Method, fire: &FireParams) -> MinimiseOptions {
    MinimiseOptions {
        method,
        stop: StopCriteria {
            gradient_tolerance: 1e-8,
            energy_tolerance: 0.0,
            max_iterations: 1_000_000,
        },
        fire: *fire,
        ..Default::default()
    }
}

fn bench(c: &mut Criterion) {
    let size = StripSize::from_aspect_ratio(4.0 * std::f64::consts::PI, 16, 1.0).unwrap();
    let mesh = mobius(16, size.per_row, size.spacing).unwrap();
    let band = SadowskyBand::for_mesh(&mesh, DEFAULT_RHO).unwrap();
    let x0 = flatten(&embed(&mesh, &band));
    let model = LatticeModel::from_stretchability(1e-3);
    let energy = model.energy(&mesh, LatticeTerms::All);

    // as `latcon run` sets FIRE: time step from λ_max at the start, step cap r0/10
    let fire = FireParams::scaled_to(&energy, &x0, 0.1 * mesh.spacing);
    let mut psi = Vec::new();
    for method in Method::ALL {
        let r = minimise(&energy, x0.clone(), &options(method, &fire), &mut |_| {});
        let p = model.energies(&mesh, &r.x).psi;
        eprintln!(
            "{method:>6}: {} after {} iterations ({} evaluations, {} Hessians), Ψ = {p:.15e}, {:.3} s",
            r.stop, r.iterations, r.evaluations, r.hessian_evaluations, r.wall_time
        );
        assert!(r.stop.converged(), "{method}: {}", r.stop);
        psi.push(p);
    }
    let spread =
        psi.iter().fold(f64::MIN, |a, &b| a.max(b)) - psi.iter().fold(f64::MAX, |a, &b| a.min(b));
    eprintln!(
        "Ψ spread over the four methods: {:.3e} relative",
        spread / psi[0]
    );
    assert!(spread / psi[0] < 1e-9);

    let mut group = c.benchmark_group("minimise-mobius-4pi-m16-k1e-3");
    group.sample_size(10);
    for method in Method::ALL {
        group.bench_function(method.as_str(), |b| {
            b.iter(|| minimise(&energy, x0.clone(), &options(method, &fire), &mut |_| {}))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

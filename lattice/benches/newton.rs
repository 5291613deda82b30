//! Newton's globalisations (issue 10) on the a = 4π, m = 16 Möbius band
//! (2958 points) from the Sadowsky-type start to |∇E| ≤ 1e-10, at
//! k ∈ {1e-6, 1e-3, 1e-1}, for the lattice and the continuum model
//! (vertex bending + St Venant–Kirchhoff, lattice-exact moduli: the
//! `mobius-continuum` scene) on the same mesh.
//!
//! Run: `cargo bench -p latcon-lattice --bench newton` (long: the classic
//! Newton takes ~8 s (lattice) and ~40 s (continuum) at k = 1e-6; criterion's
//! minimum of 10 samples each). Before timing, every configuration is run
//! once and its stop reason, iterations, factorisations, minimiser time and
//! Ψ are printed, with the ratio to the classic Newton of the same run
//! (`classic`: line search, no corrector, no homotopy, shift ÷10 — the
//! Newton before issue 10), and the benchmark panics unless each converges
//! to the classic Ψ within 1e-10 relative. `LATCON_BENCH_QUICK=1` prints
//! the table and skips the criterion timing.

use criterion::{criterion_group, criterion_main, Criterion};
use latcon::embed::{embed, flatten, SadowskyBand, DEFAULT_RHO};
use latcon::energy::Energy;
use latcon::mesh::{mobius, StripSize};
use latcon::minimise::{
    minimise, Globalisation, Method, MinimiseOptions, MinimiseResult, NewtonParams, StopCriteria,
};
use latcon_fem::{ContinuumModel, ContinuumSpec, ModuliSet, StretchingLaw};
use latcon_lattice::{LatticeModel, LatticeTerms};

fn configurations() -> Vec<(&'static str, NewtonParams)> {
    let classic = NewtonParams {
        corrector: false,
        homotopy: false,
        shift_decrease: 10.0,
        ..Default::default()
    };
    vec![
        ("classic", classic),
        ("default", NewtonParams::default()),
        (
            "corrector",
            NewtonParams {
                homotopy: false,
                ..Default::default()
            },
        ),
        (
            "homotopy",
            NewtonParams {
                corrector: false,
                ..Default::default()
            },
        ),
        (
            "trust-region",
            NewtonParams {
                globalisation: Globalisation::TrustRegion,
                corrector: false,
                homotopy: false,
                ..Default::default()
            },
        ),
    ]
}

fn options(newton: NewtonParams) -> MinimiseOptions {
    MinimiseOptions {
        method: Method::Newton,
        stop: StopCriteria {
            gradient_tolerance: 1e-10,
            energy_tolerance: 0.0,
            max_iterations: 2000,
        },
        newton,
        ..Default::default()
    }
}

fn bench(c: &mut Criterion) {
    let size = StripSize::from_aspect_ratio(4.0 * std::f64::consts::PI, 16, 1.0).unwrap();
    let mesh = mobius(16, size.per_row, size.spacing).unwrap();
    let band = SadowskyBand::for_mesh(&mesh, DEFAULT_RHO).unwrap();
    let x0 = flatten(&embed(&mesh, &band));
    let quick = std::env::var_os("LATCON_BENCH_QUICK").is_some();
    let mut group = c.benchmark_group("newton-mobius-4pi-m16");
    group.sample_size(10);
    for k in [1e-6, 1e-3, 1e-1] {
        let lattice = LatticeModel::from_stretchability(k);
        let continuum = ContinuumModel::build(
            &mesh,
            &ContinuumSpec::new(
                ModuliSet::LatticeExact,
                lattice.spring_stiffness,
                lattice.bending_stiffness,
            )
            .with_stretching(Some(StretchingLaw::StVenantKirchhoff)),
        )
        .unwrap();
        let models: [(&str, Energy); 2] = [
            ("lattice", lattice.energy(&mesh, LatticeTerms::All)),
            ("continuum", continuum.into_energy()),
        ];
        for (model, energy) in &models {
            let area = mesh.reference_area();
            let mut classic: Option<MinimiseResult> = None;
            for (name, params) in configurations() {
                let r = minimise(energy, x0.clone(), &options(params), &mut |_| {});
                let psi = r.energy / (lattice.spring_stiffness * area);
                let (ratio_its, ratio_time, rel) = match &classic {
                    Some(c) => (
                        c.iterations as f64 / r.iterations.max(1) as f64,
                        c.wall_time / r.wall_time,
                        ((r.energy - c.energy) / c.energy).abs(),
                    ),
                    None => (1.0, 1.0, 0.0),
                };
                eprintln!(
                    "{model:>9} k = {k:.0e} {name:>12}: {} after {:>4} iterations, {:>4} factorisations, {:>7.3} s, Ψ = {psi:.12e} (classic/this: {ratio_its:.1}× iterations, {ratio_time:.1}× time; |ΔΨ|/Ψ = {rel:.1e}), {} homotopy stages",
                    r.stop,
                    r.iterations,
                    r.factorisations,
                    r.wall_time,
                    r.homotopy.len()
                );
                // where the classic Newton (the reference, first) converges,
                // every variant must, to its Ψ (the continuum StVK band at
                // k = 0.1 fails with every variant, the classic included:
                // the law, docs/)
                if classic.as_ref().is_some_and(|c| c.stop.converged()) {
                    assert!(r.stop.converged(), "{model} k = {k} {name}: {}", r.stop);
                    assert!(rel < 1e-10, "{model} k = {k} {name}: Ψ differs by {rel:e}");
                }
                if classic.is_none() {
                    classic = Some(r);
                }
            }
            if quick {
                continue;
            }
            for (name, params) in configurations() {
                if name != "classic" && name != "default" {
                    continue;
                }
                group.bench_function(format!("{model}-k{k:.0e}-{name}"), |b| {
                    b.iter(|| minimise(energy, x0.clone(), &options(params), &mut |_| {}))
                });
            }
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

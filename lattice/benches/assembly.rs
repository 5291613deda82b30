//! Lattice energy+gradient and Hessian assembly on the a = 4π, m = 16
//! Möbius band (2958 points), from the twisted-annulus start.
//!
//! Run: `cargo bench -p latcon-lattice --bench assembly`.

use criterion::{criterion_group, criterion_main, Criterion};
use latcon::energy::HessianOptions;
use latcon::mesh::{mobius, StripSize};
use latcon_lattice::{LatticeModel, LatticeTerms};

fn twisted_annulus(mesh: &latcon::mesh::LatticeMesh) -> Vec<f64> {
    let t = latcon::embed::TwistedAnnulus::for_mesh(mesh).unwrap();
    latcon::embed::flatten(&latcon::embed::embed(mesh, &t))
}

fn bench(c: &mut Criterion) {
    let size = StripSize::from_aspect_ratio(4.0 * std::f64::consts::PI, 16, 1.0).unwrap();
    let mesh = mobius(16, size.per_row, size.spacing).unwrap();
    assert_eq!(mesh.n_vertices(), 2958);
    let energy = LatticeModel::from_stretchability(1e-3).energy(&mesh, LatticeTerms::All);
    let x = twisted_annulus(&mesh);
    let mut g = vec![0.0; x.len()];
    let mut group = c.benchmark_group("lattice-mobius-4pi-m16");
    group.bench_function("value", |b| b.iter(|| energy.value(&x)));
    group.bench_function("value+gradient", |b| {
        b.iter(|| energy.value_gradient(&x, &mut g))
    });
    group.bench_function("value+gradient+hessian", |b| {
        b.iter(|| energy.value_gradient_hessian(&x, &mut g, HessianOptions::default()))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

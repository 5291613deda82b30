//! Continuum energy + gradient and Hessian assembly on the a = 4π, m = 16
//! Möbius band (N_l = 174, 2958 points), every bending discretisation with
//! the area law, plus the membrane laws alone.
//!
//! Run: `cargo bench -p latcon-fem --bench assembly`.

use criterion::{criterion_group, criterion_main, Criterion};
use latcon::energy::HessianOptions;
use latcon::mesh::{mobius, LatticeMesh, StripSize};
use latcon_fem::{BendingDiscretisation, ContinuumModel, ContinuumSpec, ModuliSet, StretchingLaw};

/// The twisted annulus ((R + v cos(u/2)) cos u, (R + v cos(u/2)) sin u,
/// v sin(u/2)), R = L/2π, u = 2πx/L, v = y: a smooth embedding of the band.
fn twisted_annulus(lm: &LatticeMesh) -> Vec<f64> {
    let l = lm.grid.unwrap().length;
    let r = l / (2.0 * std::f64::consts::PI);
    lm.reference
        .iter()
        .flat_map(|p| {
            let u = 2.0 * std::f64::consts::PI * p[0] / l;
            let v = p[1];
            let rr = r + v * (u / 2.0).cos();
            [rr * u.cos(), rr * u.sin(), v * (u / 2.0).sin()]
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let size = StripSize::from_aspect_ratio(4.0 * std::f64::consts::PI, 16, 1.0).unwrap();
    let lm = mobius(size.rows, size.per_row, size.spacing).unwrap();
    assert_eq!(lm.n_vertices(), 2958);
    let x = twisted_annulus(&lm);
    let mut g = vec![0.0; x.len()];
    let mut group = c.benchmark_group("mobius-a4pi-m16");
    group.sample_size(20);
    let cases = [
        (
            Some(BendingDiscretisation::Vertex),
            Some(StretchingLaw::Area),
        ),
        (
            Some(BendingDiscretisation::ShapeOperator),
            Some(StretchingLaw::Area),
        ),
        (Some(BendingDiscretisation::Vertex), None),
        (Some(BendingDiscretisation::ShapeOperator), None),
        (None, Some(StretchingLaw::Area)),
        (None, Some(StretchingLaw::StVenantKirchhoff)),
        (None, Some(StretchingLaw::NeoHookean)),
    ];
    for (bending, stretching) in cases {
        let spec = ContinuumSpec::new(ModuliSet::LatticeExact, 1.0, 1e-3)
            .with_bending(bending)
            .with_stretching(stretching);
        let model = ContinuumModel::build(&lm, &spec).unwrap();
        let e = model.energy();
        let name = format!(
            "{}+{}",
            bending.map_or("none", |b| b.name()),
            stretching.map_or("none", |s| s.name())
        );
        group.bench_function(format!("{name}/value-gradient"), |b| {
            b.iter(|| e.value_gradient(&x, &mut g))
        });
        // first call builds the sparsity pattern; time the steady state
        e.value_gradient_hessian(&x, &mut g, HessianOptions::default());
        group.bench_function(format!("{name}/hessian"), |b| {
            b.iter(|| e.value_gradient_hessian(&x, &mut g, HessianOptions::default()))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! Lattice energy+gradient and Hessian assembly on the a = 4π, m = 16
//! Möbius band (2958 points), from the twisted-annulus start.
//!
//! Run: `cargo bench -p latcon-lattice --bench assembly`.
//!
//! `hessian-sprs` is the same assembly through `sprs` (issue 11, item 6):
//! every stencil's kernel (sequential), its 3n × 3n block pushed into a
//! `TriMat`, converted with `to_csc` (which sorts and sums duplicates)
//! — against `kernels-only` (the same kernel calls, nothing assembled) and
//! latcon's assembly into the pattern it computes once (a scatter map per
//! stencil, no sorting). Run with `RAYON_NUM_THREADS=1` for a like-for-like
//! comparison (latcon's kernels run in parallel on large terms). Before
//! timing, the sprs matrix is checked entry by entry against latcon's.

use criterion::{criterion_group, criterion_main, Criterion};
use latcon::energy::{Energy, HessianOptions, Order, SymmetricCsc};
use latcon::mesh::{mobius, StripSize};
use latcon_lattice::{LatticeModel, LatticeTerms};

fn twisted_annulus(mesh: &latcon::mesh::LatticeMesh) -> Vec<f64> {
    let t = latcon::embed::TwistedAnnulus::for_mesh(mesh).unwrap();
    latcon::embed::flatten(&latcon::embed::embed(mesh, &t))
}

/// Calls every stencil's kernel at `x` to second order and, if `triplets`
/// is given, pushes each weighted 3n × 3n block into it.
fn kernels(energy: &Energy, x: &[f64], mut triplets: Option<&mut sprs::TriMat<f64>>) -> f64 {
    let mut total = 0.0;
    let (mut xl, mut gl, mut hl) = (Vec::new(), Vec::new(), Vec::new());
    for wt in energy.terms() {
        let term = wt.term.as_ref();
        for s in 0..term.n_stencils() {
            let st = term.stencil(s);
            let m = 3 * st.len();
            xl.clear();
            for &v in st {
                xl.extend_from_slice(&x[3 * v..3 * v + 3]);
            }
            gl.clear();
            gl.resize(m, 0.0);
            hl.clear();
            hl.resize(m * m, 0.0);
            total += wt.weight * term.local(s, &xl, Order::Hessian, &mut gl, &mut hl);
            if let Some(t) = triplets.as_deref_mut() {
                for (a, &va) in st.iter().enumerate() {
                    for (b, &vb) in st.iter().enumerate() {
                        for d1 in 0..3 {
                            for d2 in 0..3 {
                                let h = hl[(3 * a + d1) * m + 3 * b + d2];
                                t.add_triplet(3 * va + d1, 3 * vb + d2, wt.weight * h);
                            }
                        }
                    }
                }
            }
        }
    }
    total
}

/// The Hessian through `sprs`: triplets, then `to_csc`.
fn hessian_sprs(energy: &Energy, x: &[f64]) -> sprs::CsMat<f64> {
    let n = energy.dim();
    let mut t = sprs::TriMat::new((n, n));
    kernels(energy, x, Some(&mut t));
    t.to_csc()
}

/// Panics unless `a` (sprs) holds exactly `h`'s entries (to round-off).
fn assert_same(a: &sprs::CsMat<f64>, h: &SymmetricCsc) {
    let scale = h.max_abs_diagonal();
    let mut count = 0;
    for (v, (r, c)) in a.iter() {
        assert!((v - h.get(r, c)).abs() <= 1e-12 * scale, "({r}, {c})");
        count += 1;
    }
    let stored = h.values.iter().filter(|v| **v != 0.0).count();
    assert!(
        count >= stored,
        "sprs holds {count} entries, latcon {stored} nonzeros"
    );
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
    let (_, h) = energy.value_gradient_hessian(&x, &mut g, HessianOptions::default());
    assert_same(&hessian_sprs(&energy, &x), &h);
    group.bench_function("kernels-only", |b| b.iter(|| kernels(&energy, &x, None)));
    group.bench_function("hessian-sprs", |b| b.iter(|| hessian_sprs(&energy, &x)));
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

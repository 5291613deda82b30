//! Fill-reducing orderings for Newton's sparse Cholesky (issue 10, item 2),
//! measured on the Hessian of the a = 4π, m = 16 Möbius band (2958
//! points, 8874 unknowns, lattice model, k = 1e-3, Sadowsky-type start).
//!
//! Run: `cargo bench -p latcon-lattice --bench ordering` (seconds; no
//! criterion: it prints a table). Per ordering: nnz(L) (column counts of
//! the factor as faer computes it, relaxed supernodes' explicit zeros
//! included), the values faer stores (`len_val`, the upper parts of
//! supernodes' diagonal blocks included) and their memory, the
//! factorisation's flops `Σ c_j²` (`latcon::minimise::factor_counts`), the
//! time of the ordering + symbolic analysis, the median of 7 numeric
//! factorisations (sequential, workspace allocated once) and the flop
//! rate:
//!
//! * `amd-scalar` — faer's default, AMD on the 8874×8874 scalar pattern
//!   (what `ShiftedCholesky` does today);
//! * `amd-vertex` — AMD on the 2958-vertex graph (the 3×3 blocks), each
//!   vertex expanded to its 3 unknowns;
//! * `nd-vertex` — nested dissection on the vertex graph
//!   (`latcon::minimise::ordering`), expanded the same way.
//!
//! `LATCON_BENCH_M=<m>` measures the a = 4π band with m rows instead of 16
//! (m = 64: 45 240 points; m = 128: 179 697).
//!
//! (faer 0.24's `SymmetricOrdering::Identity` panics in the numeric
//! factorisation here, so the natural order is not measured.)
//!
//! Panics unless every ordering factors the same matrix (the solve of a
//! fixed right-hand side agrees to 1e-8 relative), so an ordering that
//! corrupts the factor fails.

use std::time::Instant;

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::amd;
use faer::sparse::linalg::cholesky::{factorize_symbolic_cholesky, SymmetricOrdering};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, MatMut, Par, Side};
use latcon::embed::{embed, flatten, SadowskyBand, DEFAULT_RHO};
use latcon::mesh::{mobius, StripSize};
use latcon::minimise::factor_counts;
use latcon_lattice::{LatticeModel, LatticeTerms};

fn main() {
    let m: usize = std::env::var("LATCON_BENCH_M")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(16);
    let size = StripSize::from_aspect_ratio(4.0 * std::f64::consts::PI, m, 1.0).unwrap();
    let mesh = mobius(m, size.per_row, size.spacing).unwrap();
    println!("a = 4π, m = {m}: {} points", mesh.reference.len());
    let band = SadowskyBand::for_mesh(&mesh, DEFAULT_RHO).unwrap();
    let x0 = flatten(&embed(&mesh, &band));
    let energy = LatticeModel::from_stretchability(1e-3).energy(&mesh, LatticeTerms::All);
    let mut g = vec![0.0; x0.len()];
    let (_, h) = energy.value_gradient_hessian(&x0, &mut g, Default::default());
    let n = h.n;
    let nv = n / 3;
    // lower triangle, shifted to be safely definite (the values do not
    // matter for the fill; the shift makes every ordering factorisable)
    let shift = 1e-3 * h.max_abs_diagonal();
    let (mut col_ptr, mut rows, mut vals) = (vec![0usize], Vec::new(), Vec::new());
    for c in 0..n {
        for p in h.col_ptr[c]..h.col_ptr[c + 1] {
            let r = h.row(p);
            if r >= c {
                rows.push(r);
                vals.push(h.values[p] + if r == c { shift } else { 0.0 });
            }
        }
        col_ptr.push(rows.len());
    }
    let pattern = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, rows);
    let a = SparseColMatRef::new(pattern.as_ref(), &vals);
    // vertex graph: the pattern of the 3×3 blocks (lower triangle)
    let (mut vcol, mut vrows) = (vec![0usize], Vec::new());
    for cv in 0..nv {
        let c = 3 * cv;
        let mut rs: Vec<usize> = h.row_idx[h.col_ptr[c]..h.col_ptr[c + 1]]
            .iter()
            .map(|&r| r as usize / 3)
            .filter(|&rv| rv >= cv)
            .collect();
        rs.dedup();
        vrows.extend(rs);
        vcol.push(vrows.len());
    }
    let vpattern = SymbolicSparseColMat::new_checked(nv, nv, vcol, None, vrows);
    // today's path in ShiftedCholesky: faer's Llt with its global
    // parallelism, allocating the factor and workspace per factorisation
    {
        use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
        let symbolic = SymbolicLlt::try_new(pattern.as_ref(), Side::Lower).unwrap();
        let mut times = Vec::new();
        for _ in 0..7 {
            let t = Instant::now();
            let llt = Llt::try_new_with_symbolic(symbolic.clone(), a, Side::Lower).unwrap();
            times.push(t.elapsed().as_secs_f64());
            drop(llt);
        }
        times.sort_by(|p, q| p.partial_cmp(q).unwrap());
        println!(
            "Llt::try_new_with_symbolic (global parallelism {:?}, allocating): median {:.1} ms, min {:.1} ms",
            faer::get_global_parallelism(),
            1e3 * times[3],
            1e3 * times[0]
        );
    }
    let rhs: Vec<f64> = (0..n)
        .map(|i| ((i * 7919) % 101) as f64 / 101.0 - 0.5)
        .collect();
    let mut reference: Option<Vec<f64>> = None;
    println!(
        "{:>11} {:>12} {:>12} {:>10} {:>10} {:>14} {:>14} {:>9}",
        "ordering",
        "nnz(L)",
        "stored",
        "L (MB)",
        "GFlop",
        "symbolic (ms)",
        "numeric (ms)",
        "GFlop/s"
    );
    for name in ["amd-scalar", "amd-vertex", "nd-vertex"] {
        let t0 = Instant::now();
        let (fwd, inv): (Vec<usize>, Vec<usize>) = if name == "nd-vertex" {
            let graph = latcon::minimise::ordering::vertex_graph(&h, 3);
            let order = latcon::minimise::ordering::nested_dissection(&graph);
            latcon::minimise::ordering::expand_blocks(&order, 3)
        } else if name == "amd-vertex" {
            let (mut pv, mut pvi) = (vec![0usize; nv], vec![0usize; nv]);
            let nnz = vpattern.compute_nnz();
            let mut buf = MemBuffer::new(amd::order_scratch::<usize>(nv, nnz));
            amd::order(
                &mut pv,
                &mut pvi,
                vpattern.as_ref(),
                amd::Control::default(),
                MemStack::new(&mut buf),
            )
            .unwrap();
            let fwd: Vec<usize> = (0..n).map(|i| 3 * pv[i / 3] + i % 3).collect();
            let mut inv = vec![0usize; n];
            for (i, &f) in fwd.iter().enumerate() {
                inv[f] = i;
            }
            (fwd, inv)
        } else {
            ((0..n).collect(), (0..n).collect())
        };
        let perm = faer::perm::PermRef::new_checked(&fwd, &inv, n);
        let ord = match name {
            "amd-scalar" => SymmetricOrdering::Amd,
            _ => SymmetricOrdering::Custom(perm),
        };
        let symbolic =
            factorize_symbolic_cholesky(pattern.as_ref(), Side::Lower, ord, Default::default())
                .unwrap();
        let t_symbolic = t0.elapsed().as_secs_f64();
        let mut l = vec![0.0; symbolic.len_val()];
        let mut buf = MemBuffer::new(
            symbolic.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default()),
        );
        let mut times = Vec::new();
        let mut x = rhs.clone();
        for _ in 0..7 {
            let t = Instant::now();
            let llt = symbolic
                .factorize_numeric_llt::<f64>(
                    &mut l,
                    a,
                    Side::Lower,
                    LltRegularization::default(),
                    Par::Seq,
                    MemStack::new(&mut buf),
                    Default::default(),
                )
                .unwrap();
            times.push(t.elapsed().as_secs_f64());
            x.copy_from_slice(&rhs);
            let mut sbuf = MemBuffer::new(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq));
            llt.solve_in_place_with_conj(
                Conj::No,
                MatMut::from_column_major_slice_mut(&mut x, n, 1),
                Par::Seq,
                MemStack::new(&mut sbuf),
            );
        }
        times.sort_by(|p, q| p.partial_cmp(q).unwrap());
        match &reference {
            None => reference = Some(x.clone()),
            Some(r) => {
                let err = r
                    .iter()
                    .zip(&x)
                    .map(|(p, q)| (p - q).abs())
                    .fold(0.0, f64::max);
                let scale = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                assert!(err <= 1e-8 * scale, "{name}: solution differs by {err:e}");
            }
        }
        let counts = factor_counts(&symbolic);
        println!(
            "{name:>11} {:>12} {:>12} {:>10.1} {:>10.3} {:>14.1} {:>14.1} {:>9.2}",
            counts.nonzeros,
            counts.stored_values,
            counts.stored_values as f64 * 8.0 / 1e6,
            counts.flops as f64 / 1e9,
            1e3 * t_symbolic,
            1e3 * times[3],
            counts.flops as f64 / 1e9 / times[3]
        );
    }
}

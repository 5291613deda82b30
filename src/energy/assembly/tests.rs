//! Tests of [`super`] (`assembly.rs`).

use super::*;

/// Test term: E = ½ |x_a − x_b − c|² on given pairs (quadratic, exact
/// Hessian known), used to check the scatter.
struct Pairs {
    pairs: Vec<[usize; 2]>,
}
impl Term for Pairs {
    fn name(&self) -> &str {
        "pairs"
    }
    fn role(&self) -> TermRole {
        TermRole::Stretching
    }
    fn n_stencils(&self) -> usize {
        self.pairs.len()
    }
    fn stencil(&self, s: usize) -> &[usize] {
        &self.pairs[s]
    }
    fn max_stencil_size(&self) -> usize {
        2
    }
    fn local(&self, _s: usize, x: &[f64], order: Order, g: &mut [f64], h: &mut [f64]) -> f64 {
        let c = [0.3, -0.2, 0.1];
        let d: Vec<f64> = (0..3).map(|k| x[k] - x[3 + k] - c[k]).collect();
        if order >= Order::Gradient {
            for k in 0..3 {
                g[k] += d[k];
                g[3 + k] -= d[k];
            }
        }
        if order == Order::Hessian {
            for k in 0..3 {
                h[k * 6 + k] += 1.0;
                h[(3 + k) * 6 + 3 + k] += 1.0;
                h[k * 6 + 3 + k] -= 1.0;
                h[(3 + k) * 6 + k] -= 1.0;
            }
        }
        0.5 * d.iter().map(|v| v * v).sum::<f64>()
    }
}

#[test]
fn scatter_matches_dense_assembly() {
    let pairs = vec![[0, 1], [1, 2], [2, 0], [3, 1], [1, 3]];
    let e = Energy::new(4).with_term(
        2.5,
        Box::new(Pairs {
            pairs: pairs.clone(),
        }),
    );
    let x: Vec<f64> = (0..12).map(|i| (i as f64 * 0.37).sin()).collect();
    let mut g = vec![0.0; 12];
    let (v, h) = e.value_gradient_hessian(&x, &mut g, HessianOptions::default());
    let mut g2 = vec![0.0; 12];
    let v2 = e.value_gradient(&x, &mut g2);
    assert_eq!(v, v2);
    assert_eq!(g, g2);
    // dense reference
    let mut dense = vec![vec![0.0; 12]; 12];
    for p in &pairs {
        for k in 0..3 {
            let (i, j) = (3 * p[0] + k, 3 * p[1] + k);
            dense[i][i] += 2.5;
            dense[j][j] += 2.5;
            dense[i][j] -= 2.5;
            dense[j][i] -= 2.5;
        }
    }
    assert_eq!(h.to_dense(), dense);
    assert_eq!(h.asymmetry(), 0.0);
}

#[test]
fn parallel_path_matches_a_direct_sum() {
    // enough stencils to take the parallel path (> PARALLEL_THRESHOLD)
    let nv = 400;
    let pairs: Vec<[usize; 2]> = (0..5000)
        .map(|i| [(i * 7) % nv, (i * 13 + 1 + i / nv) % nv])
        .filter(|p| p[0] != p[1])
        .collect();
    assert!(pairs.len() > PARALLEL_THRESHOLD);
    let term = Pairs {
        pairs: pairs.clone(),
    };
    let x: Vec<f64> = (0..3 * nv).map(|i| (i as f64 * 0.61).sin()).collect();
    let mut value = 0.0;
    let mut grad = vec![0.0; 3 * nv];
    for (s, p) in pairs.iter().enumerate() {
        let xl: Vec<f64> = [&x[3 * p[0]..3 * p[0] + 3], &x[3 * p[1]..3 * p[1] + 3]].concat();
        let mut g = [0.0; 6];
        value += term.local(s, &xl, Order::Gradient, &mut g, &mut []);
        for k in 0..3 {
            grad[3 * p[0] + k] += g[k];
            grad[3 * p[1] + k] += g[3 + k];
        }
    }
    let e = Energy::new(nv).with_term(
        1.0,
        Box::new(Pairs {
            pairs: pairs.clone(),
        }),
    );
    assert!((e.value(&x) - value).abs() < 1e-12 * value);
    let mut g = vec![0.0; 3 * nv];
    let v = e.value_gradient(&x, &mut g);
    assert!((v - value).abs() < 1e-12 * value);
    for i in 0..3 * nv {
        assert!((g[i] - grad[i]).abs() < 1e-12, "{i}");
    }
    let (_, h) = e.value_gradient_hessian(&x, &mut g, HessianOptions::default());
    // diagonal of the pair Laplacian = vertex degree
    let mut degree = vec![0.0; nv];
    for p in &pairs {
        degree[p[0]] += 1.0;
        degree[p[1]] += 1.0;
    }
    for (v, &d) in degree.iter().enumerate() {
        assert_eq!(h.get(3 * v + 1, 3 * v + 1), d);
    }
    assert_eq!(e.stencil_values(0, &x).len(), pairs.len());
}

#[test]
fn batched_assembly_matches_a_direct_sum() {
    // more stencils than two batches, the last batch partial: a wrong
    // stencil offset inside a batch, or a dropped batch, changes the matrix
    let nv = 3000;
    let pairs: Vec<[usize; 2]> = (0..2 * BATCH + 1234)
        .map(|i| [(i * 7) % nv, (i * 13 + 1 + i / nv) % nv])
        .filter(|p| p[0] != p[1])
        .collect();
    assert!(pairs.len() > 2 * BATCH && pairs.len() % BATCH != 0);
    let x: Vec<f64> = (0..3 * nv).map(|i| (i as f64 * 0.61).sin()).collect();
    let e = Energy::new(nv).with_term(
        1.5,
        Box::new(Pairs {
            pairs: pairs.clone(),
        }),
    );
    let mut g = vec![0.0; 3 * nv];
    let (v, h) = e.value_gradient_hessian(&x, &mut g, HessianOptions::default());
    // direct sums: the pair Laplacian (times 1.5 in every component) and
    // the gradient of ½|x_a − x_b − c|²
    let c = [0.3, -0.2, 0.1];
    let mut value = 0.0;
    let mut grad = vec![0.0; 3 * nv];
    let mut lap = std::collections::HashMap::new();
    for p in &pairs {
        for k in 0..3 {
            let d = x[3 * p[0] + k] - x[3 * p[1] + k] - c[k];
            value += 0.75 * d * d;
            grad[3 * p[0] + k] += 1.5 * d;
            grad[3 * p[1] + k] -= 1.5 * d;
        }
        for (a, b, w) in [
            (p[0], p[0], 1.5),
            (p[1], p[1], 1.5),
            (p[0], p[1], -1.5),
            (p[1], p[0], -1.5),
        ] {
            *lap.entry((a, b)).or_insert(0.0) += w;
        }
    }
    assert!((v - value).abs() < 1e-12 * value);
    let mut g2 = vec![0.0; 3 * nv];
    let v2 = e.value_gradient(&x, &mut g2);
    assert!((v2 - value).abs() < 1e-12 * value);
    for i in 0..3 * nv {
        assert!((g[i] - grad[i]).abs() < 1e-10, "{i}");
        assert!((g2[i] - grad[i]).abs() < 1e-10, "{i}");
    }
    let dense_entries: usize = lap.len() * 3;
    let mut nonzero = 0;
    for (&(a, b), &w) in &lap {
        for k in 0..3 {
            assert!((h.get(3 * a + k, 3 * b + k) - w).abs() < 1e-12, "({a},{b})");
            nonzero += 1;
        }
    }
    assert_eq!(nonzero, dense_entries);
    // and nothing else: the entries' total equals the reference's
    let sum_h: f64 = h.values.iter().map(|v| v.abs()).sum();
    let sum_ref: f64 = lap.values().map(|v| v.abs()).sum::<f64>() * 3.0;
    assert!((sum_h - sum_ref).abs() < 1e-9, "{sum_h} vs {sum_ref}");
}

#[test]
fn rigid_modes_are_orthonormal() {
    let x: Vec<f64> = (0..30).map(|i| (i as f64 * 1.3).cos()).collect();
    let m = rigid_modes(&x);
    assert_eq!(m.len(), 6);
    for a in 0..6 {
        for b in 0..6 {
            let d: f64 = m[a].iter().zip(&m[b]).map(|(p, q)| p * q).sum();
            assert!((d - if a == b { 1.0 } else { 0.0 }).abs() < 1e-12);
        }
    }
}

/// Points and directors (a ribbon's nodes and edge vectors): every mode
/// is tangent to a rigid motion of the whole — translations leave the
/// directors alone, rotations turn the points about their centroid and the
/// directors about the origin — checked against the motion applied to
/// `x` by finite differences. A builder that translated the directors, or
/// rotated them about the points' centroid, fails here.
#[test]
fn rigid_modes_turn_directors_without_translating_them() {
    let points = 6;
    let x: Vec<f64> = (0..30)
        .map(|i| (i as f64 * 1.3).cos() + 0.1 * i as f64)
        .collect();
    let modes = rigid_modes_of(&x, points);
    assert_eq!(modes.len(), 6);
    let n = x.len() / 3;
    let c: Vec<f64> = (0..3)
        .map(|d| (0..points).map(|v| x[3 * v + d]).sum::<f64>() / points as f64)
        .collect();
    // the rigid motions' tangents, each applied to x
    let mut motions: Vec<Vec<f64>> = Vec::new();
    for d in 0..3 {
        motions.push(
            (0..3 * n)
                .map(|i| {
                    if i / 3 < points && i % 3 == d {
                        1.0
                    } else {
                        0.0
                    }
                })
                .collect(),
        );
    }
    for axis in 0..3 {
        let h: f64 = 1e-6;
        let (s, co) = h.sin_cos();
        let mut moved = x.clone();
        for v in 0..n {
            let base = if v < points {
                [c[0], c[1], c[2]]
            } else {
                [0.0; 3]
            };
            let p = [
                x[3 * v] - base[0],
                x[3 * v + 1] - base[1],
                x[3 * v + 2] - base[2],
            ];
            let (i, j) = ((axis + 1) % 3, (axis + 2) % 3);
            let mut q = p;
            q[i] = co * p[i] - s * p[j];
            q[j] = s * p[i] + co * p[j];
            for d in 0..3 {
                moved[3 * v + d] = q[d] + base[d];
            }
        }
        motions.push(moved.iter().zip(&x).map(|(a, b)| (a - b) / h).collect());
    }
    // each mode lies in the span of the motions and each motion in theirs
    let project = |v: &[f64], basis: &[Vec<f64>]| -> f64 {
        let mut r = v.to_vec();
        for b in basis {
            let d: f64 = r.iter().zip(b).map(|(p, q)| p * q).sum();
            r.iter_mut().zip(b).for_each(|(p, q)| *p -= d * q);
        }
        r.iter().map(|p| p * p).sum::<f64>().sqrt() / v.iter().map(|p| p * p).sum::<f64>().sqrt()
    };
    for m in &motions {
        assert!(
            project(m, &modes) < 1e-6,
            "a rigid motion outside the modes"
        );
    }
    // and the all-points modes are not these (the directors differ)
    let all_points = rigid_modes(&x);
    assert!(motions.iter().any(|m| project(m, &all_points) > 1e-3));
}

#[test]
fn sequential_and_batched_gradients_agree_bit_for_bit() {
    // the buffer-free sequential path (small terms, one-thread pools)
    // must add the same numbers in the same order as the batched parallel
    // one: a sweep's case (one thread) and a single run (two) give
    // bitwise the same minimiser trajectory. A sequential path that
    // forgets the weight, misses a stencil, or does not clear its
    // per-stencil gradient before a kernel that accumulates fails here.
    let nv = 3000;
    let pairs: Vec<[usize; 2]> = (0..BATCH + 777)
        .map(|i| [(i * 7) % nv, (i * 13 + 1 + i / nv) % nv])
        .filter(|p| p[0] != p[1])
        .collect();
    assert!(pairs.len() > BATCH);
    let term = Pairs { pairs };
    let x: Vec<f64> = (0..3 * nv).map(|i| (i as f64 * 0.61).sin()).collect();
    let bits = |g: &[f64]| g.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    let (mut gs, mut gb) = (vec![0.25; 3 * nv], vec![0.25; 3 * nv]);
    let vs = value_gradient_sequential(&term, &x, 1.5, &mut gs);
    let vb = value_gradient_batched(&term, &x, 1.5, &mut gb);
    assert_eq!(vs.to_bits(), vb.to_bits());
    assert_eq!(bits(&gs), bits(&gb));
    let energy = Energy::new(nv).with_term(1.5, Box::new(term));
    let in_pool = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut g = vec![0.0; 3 * nv];
            let v = energy.value_gradient(&x, &mut g);
            let t = term_value(energy.terms()[0].term.as_ref(), &x);
            (
                energy.value(&x).to_bits(),
                v.to_bits(),
                t.to_bits(),
                bits(&g),
            )
        })
    };
    assert_eq!(in_pool(1), in_pool(2));
}

/// `project_psd` clamps the eigenvalues and rebuilds `V Λ Vᵀ`: a rotated
/// `diag(2, −1)` projects to the same rotation of `diag(2, 0)` (and, for a
/// negative-weight term, of `diag(0, −1)`), a PSD block is left alone. The
/// expected matrices are written from the rotation by hand. Fails for a
/// rebuild that is not `V Λ Vᵀ` (the cargo-mutants survivor
/// `assembly.rs:680:69`, `V·Λ + Vᵀ`) or a clamp on the wrong side.
#[test]
fn psd_projection_clamps_the_eigenvalues_of_a_rotated_block() {
    let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
    // R diag(a, b) Rᵀ with R = [[c, −s], [s, c]]
    let rotated = |a: f64, b: f64| {
        [
            a * c * c + b * s * s,
            (a - b) * c * s,
            (a - b) * c * s,
            a * s * s + b * c * c,
        ]
    };
    for (sign, expected) in [(1.0, rotated(2.0, 0.0)), (-1.0, rotated(0.0, -1.0))] {
        let mut h = rotated(2.0, -1.0);
        super::project_psd(&mut h, 2, sign);
        for (got, want) in h.iter().zip(&expected) {
            assert!(
                (got - want).abs() < 1e-14,
                "sign {sign}: {h:?} vs {expected:?}"
            );
        }
    }
    let mut psd = rotated(3.0, 0.5);
    super::project_psd(&mut psd, 2, 1.0);
    for (got, want) in psd.iter().zip(&rotated(3.0, 0.5)) {
        assert!((got - want).abs() < 1e-14);
    }
}

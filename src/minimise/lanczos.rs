//! Block Lanczos with full reorthogonalisation: the largest eigenpairs of
//! a symmetric operator on the orthogonal complement of a given
//! orthonormal set.
//!
//! Lives here: [`largest_eigenpairs`] and its result [`RitzPairs`], the
//! engine behind [`super::modes`] (shift-invert, where the largest
//! eigenvalues of `(H + σI)⁻¹` are the lowest of `H`, and plain, for
//! `λ_max` of `H`).
//!
//! Method: block Krylov space `K = span{X₀, A X₀, A² X₀, …}` (block size
//! `b`, deterministic pseudo-random start), every new block orthogonalised
//! twice (classical Gram–Schmidt) against the kept-out set and the whole
//! basis `Q` (full reorthogonalisation, so no spurious copies), and
//! Rayleigh–Ritz on the whole basis with the explicitly computed
//! `T = Qᵀ (A Q)` (symmetrised; its eigenproblem goes through nalgebra's
//! `SymmetricEigen`). Computing `T` explicitly instead of from the
//! three-term recurrence costs `m² n` per check but makes the Ritz values
//! exact Rayleigh quotients of `A` on the basis, whatever the round-off in
//! `A` (a sparse solve). A block of size `b` finds eigenvalues of
//! multiplicity up to `b`; a Krylov space that closes early (an invariant
//! subspace) is continued with a fresh pseudo-random vector.

use nalgebra::{DMatrix, SymmetricEigen};

use super::run::{axpy, dot, norm};

/// Eigenpairs `(θ, y)` of the Rayleigh–Ritz problem, largest `θ` first,
/// `y` unit vectors orthogonal to the kept-out set.
pub(crate) struct RitzPairs {
    pub values: Vec<f64>,
    pub vectors: Vec<Vec<f64>>,
    /// Basis vectors built (= operator applications).
    pub basis_size: usize,
    /// Whether `accept` accepted the pairs (else the basis limit was hit).
    pub accepted: bool,
}

/// Called with the current Ritz values and vectors; `true` stops.
pub(crate) type Accept<'a> = dyn FnMut(&[f64], &[Vec<f64>]) -> bool + 'a;

/// The `wanted` largest eigenpairs of the symmetric operator `apply`
/// (`apply(v, out)` writes `A v`) on the complement of `kept_out`
/// (orthonormal), by block Lanczos (module docs).
///
/// After each block the current Ritz pairs are passed to `accept`; the
/// iteration stops when it returns `true`, when the basis reaches
/// `max_basis` vectors, or when it spans the whole complement (then the
/// pairs are exact up to round-off). `apply` must map the complement into
/// itself (the caller projects).
pub(crate) fn largest_eigenpairs(
    dim: usize,
    apply: &mut dyn FnMut(&[f64], &mut [f64]),
    kept_out: &[Vec<f64>],
    wanted: usize,
    block: usize,
    max_basis: usize,
    accept: &mut Accept,
) -> RitzPairs {
    let space = dim.saturating_sub(kept_out.len());
    let wanted = wanted.min(space);
    let max_basis = max_basis.clamp(wanted.min(space), space.max(1)).min(space);
    let mut rng = SplitMix(0x5eed_1a7c_0de5);
    let mut basis: Vec<Vec<f64>> = Vec::new();
    let mut images: Vec<Vec<f64>> = Vec::new();
    let mut t: Vec<Vec<f64>> = Vec::new();
    let mut next: Vec<Vec<f64>> = (0..block.max(1)).map(|_| rng.vector(dim)).collect();
    let mut last = RitzPairs {
        values: Vec::new(),
        vectors: Vec::new(),
        basis_size: 0,
        accepted: false,
    };
    if wanted == 0 {
        return last;
    }
    while basis.len() < max_basis {
        // orthonormalise the candidate block against everything kept
        let mut added = 0;
        for mut v in std::mem::take(&mut next) {
            if basis.len() >= max_basis {
                break;
            }
            if !orthonormalise(&mut v, kept_out, &basis) {
                // the Krylov space closed along this direction: continue
                // with a fresh direction (two tries)
                let mut ok = false;
                for _ in 0..2 {
                    v = rng.vector(dim);
                    if orthonormalise(&mut v, kept_out, &basis) {
                        ok = true;
                        break;
                    }
                }
                if !ok {
                    continue;
                }
            }
            let mut w = vec![0.0; dim];
            apply(&v, &mut w);
            // T row/column of the new vector
            let row: Vec<f64> = images.iter().map(|aq| dot(aq, &v)).collect();
            let col: Vec<f64> = basis.iter().map(|q| dot(q, &w)).collect();
            for (i, ti) in t.iter_mut().enumerate() {
                ti.push(0.5 * (row[i] + col[i]));
            }
            let mut new_row: Vec<f64> = row.iter().zip(&col).map(|(a, b)| 0.5 * (a + b)).collect();
            new_row.push(dot(&v, &w));
            t.push(new_row);
            basis.push(v);
            next.push(w.clone());
            images.push(w);
            added += 1;
        }
        if added == 0 {
            break;
        }
        if basis.len() < wanted {
            continue;
        }
        let (values, vectors) = ritz(&t, &basis, wanted);
        let full = basis.len() >= space;
        let accepted = accept(&values, &vectors);
        last = RitzPairs {
            values,
            vectors,
            basis_size: basis.len(),
            accepted,
        };
        if accepted || full {
            break;
        }
    }
    if last.vectors.is_empty() && !basis.is_empty() {
        let (values, vectors) = ritz(&t, &basis, wanted.min(basis.len()));
        let accepted = accept(&values, &vectors);
        last = RitzPairs {
            values,
            vectors,
            basis_size: basis.len(),
            accepted,
        };
    }
    last
}

/// Rayleigh–Ritz: the `wanted` largest eigenpairs of `T`, lifted by `Q`.
fn ritz(t: &[Vec<f64>], basis: &[Vec<f64>], wanted: usize) -> (Vec<f64>, Vec<Vec<f64>>) {
    let m = basis.len();
    let dim = basis[0].len();
    let eig = SymmetricEigen::new(DMatrix::from_fn(m, m, |r, c| t[r][c]));
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    let mut values = Vec::with_capacity(wanted);
    let mut vectors = Vec::with_capacity(wanted);
    for &k in order.iter().take(wanted) {
        values.push(eig.eigenvalues[k]);
        let mut y = vec![0.0; dim];
        for (j, q) in basis.iter().enumerate() {
            axpy(eig.eigenvectors[(j, k)], q, &mut y);
        }
        let n = norm(&y);
        if n > 0.0 {
            y.iter_mut().for_each(|v| *v /= n);
        }
        vectors.push(y);
    }
    (values, vectors)
}

/// Orthogonalises `v` twice against `kept_out` and `basis` and normalises
/// it; `false` if nothing independent is left (norm below `1e-10` of the
/// norm before).
fn orthonormalise(v: &mut [f64], kept_out: &[Vec<f64>], basis: &[Vec<f64>]) -> bool {
    let before = norm(v);
    if before == 0.0 || !before.is_finite() {
        return false;
    }
    for _ in 0..2 {
        for q in kept_out.iter().chain(basis) {
            let c = dot(q, v);
            axpy(-c, q, v);
        }
    }
    let after = norm(v);
    if after <= 1e-10 * before {
        return false;
    }
    v.iter_mut().for_each(|x| *x /= after);
    true
}

/// A small deterministic generator (SplitMix64) for start vectors, so a
/// mode computation is reproducible run to run.
pub(crate) struct SplitMix(pub u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `[−1, 1)`.
    pub fn uniform(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }

    pub fn vector(&mut self, n: usize) -> Vec<f64> {
        (0..n).map(|_| self.uniform()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Diagonal operator with eigenvalues `1..=n`, one of them doubled.
    #[test]
    fn finds_the_largest_eigenvalues_with_a_double_one() {
        let n = 40;
        let d: Vec<f64> = (0..n)
            .map(|i| if i == n - 2 { n as f64 } else { (i + 1) as f64 })
            .collect();
        let mut apply = |v: &[f64], out: &mut [f64]| {
            out.iter_mut()
                .zip(v.iter().zip(&d))
                .for_each(|(o, (x, a))| *o = a * x)
        };
        let r = largest_eigenpairs(n, &mut apply, &[], 3, 2, n, &mut |_, _| false);
        // a single-vector Lanczos sees only one copy of the double eigenvalue
        assert!((r.values[0] - 40.0).abs() < 1e-10, "{:?}", r.values);
        assert!((r.values[1] - 40.0).abs() < 1e-10, "{:?}", r.values);
        assert!((r.values[2] - 38.0).abs() < 1e-10, "{:?}", r.values);
    }

    #[test]
    fn keeps_out_the_given_directions() {
        let n = 10;
        let mut e0 = vec![0.0; n];
        e0[n - 1] = 1.0;
        let mut apply = |v: &[f64], out: &mut [f64]| {
            for i in 0..n {
                out[i] = (i + 1) as f64 * v[i];
            }
            // the caller projects: keep the image out of e0
            out[n - 1] = 0.0;
        };
        let r = largest_eigenpairs(n, &mut apply, &[e0], 1, 1, n, &mut |_, _| false);
        assert!((r.values[0] - 9.0).abs() < 1e-12, "{:?}", r.values);
        assert!(r.vectors[0][n - 1].abs() < 1e-14);
    }
}

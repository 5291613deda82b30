//! The size and cost of a sparse Cholesky factor from its symbolic
//! analysis (issue 10, item 2: "measure fill, flops, time and memory per
//! ordering").
//!
//! Lives here: [`FactorCounts`] and [`factor_counts`].
//!
//! With `c_j` the number of nonzeros of column `j` of `L` (diagonal
//! included), `nnz(L) = Σ c_j` and the numeric factorisation's flops are
//! `Σ c_j²`: column `j` costs a square root, `c_j − 1` divisions and the
//! `(c_j − 1)c_j / 2` multiply–subtract pairs of its update, in all
//! `1 + (c_j − 1) + (c_j − 1)c_j = c_j²` (for a dense `n × n` matrix
//! `n(n+1)(2n+1)/6 ≈ n³/3`, the textbook count). faer stores a
//! supernode's columns as one dense block, upper part of its diagonal
//! block included, so its
//! `len_val()` (the storage, reported as `stored_values`) exceeds `nnz(L)`
//! on a supernodal factor; column `j` of a supernode with columns
//! `[begin, end)` and `p` rows below it has `c_j = end − j + p`. faer
//! amalgamates neighbouring supernodes by default ("relaxed" supernodes,
//! which store and compute some explicit zeros to run larger dense
//! blocks): the counts of such a factor are the entries and operations
//! faer actually stores and performs, at least the structural ones, and
//! equal to them with fundamental supernodes (tested both ways).

use faer::sparse::linalg::cholesky::{SymbolicCholesky, SymbolicCholeskyRaw};

/// Nonzeros, flops and storage of a factor (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FactorCounts {
    /// `nnz(L) = Σ c_j`, the diagonal included.
    pub nonzeros: u64,
    /// Floating-point operations of the numeric factorisation, `Σ c_j²`.
    pub flops: u64,
    /// Values faer stores for the factor (`len_val`).
    pub stored_values: u64,
}

/// The counts of the factor whose symbolic analysis is `symbolic`.
pub fn factor_counts(symbolic: &SymbolicCholesky<usize>) -> FactorCounts {
    let (mut nonzeros, mut flops) = (0u64, 0u64);
    let mut column = |c: u64| {
        nonzeros += c;
        flops += c * c;
    };
    match symbolic.raw() {
        SymbolicCholeskyRaw::Simplicial(s) => {
            for w in s.col_ptr().windows(2) {
                column((w[1] - w[0]) as u64);
            }
        }
        SymbolicCholeskyRaw::Supernodal(s) => {
            let rows = s.col_ptr_for_row_idx();
            for (k, (&begin, &end)) in s
                .supernode_begin()
                .iter()
                .zip(s.supernode_end())
                .enumerate()
            {
                let below = (rows[k + 1] - rows[k]) as u64;
                for j in begin..end {
                    column((end - j) as u64 + below);
                }
            }
        }
    }
    FactorCounts {
        nonzeros,
        flops,
        stored_values: symbolic.len_val() as u64,
    }
}

/// `(Σ c_j, Σ c_j²)` of the factor of a graph's matrix by symbolic
/// elimination, vertex `v` eliminated at `position[v]` (quadratic: small
/// graphs in tests), independent of faer's structures.
#[cfg(test)]
pub(crate) fn counts_by_elimination(
    n: usize,
    edges: impl IntoIterator<Item = (usize, usize)>,
    position: &[usize],
) -> (u64, u64) {
    let mut higher: Vec<std::collections::BTreeSet<usize>> = vec![Default::default(); n];
    for (a, b) in edges {
        let (pa, pb) = (position[a], position[b]);
        if pa != pb {
            higher[pa.min(pb)].insert(pa.max(pb));
        }
    }
    let (mut nonzeros, mut flops) = (0u64, 0u64);
    for i in 0..n {
        let rest: Vec<usize> = higher[i].iter().copied().collect();
        let c = 1 + rest.len() as u64;
        nonzeros += c;
        flops += c * c;
        if let Some((&first, others)) = rest.split_first() {
            higher[first].extend(others.iter().copied());
        }
    }
    (nonzeros, flops)
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::perm::PermRef;
    use faer::sparse::linalg::cholesky::{
        factorize_symbolic_cholesky, CholeskySymbolicParams, SymmetricOrdering,
    };
    use faer::sparse::linalg::{SupernodalThreshold, SymbolicSupernodalParams};
    use faer::sparse::SymbolicSparseColMat;
    use faer::Side;

    /// Lower-triangle pattern (diagonal included) from the strictly lower
    /// edges `(row, col)`, `row > col`.
    fn lower_pattern(n: usize, edges: &[(usize, usize)]) -> SymbolicSparseColMat<usize> {
        let mut cols: Vec<Vec<usize>> = (0..n).map(|c| vec![c]).collect();
        for &(r, c) in edges {
            cols[c].push(r);
        }
        let (mut col_ptr, mut rows) = (vec![0], Vec::new());
        for mut col in cols {
            col.sort_unstable();
            col.dedup();
            rows.extend(col);
            col_ptr.push(rows.len());
        }
        SymbolicSparseColMat::new_checked(n, n, col_ptr, None, rows)
    }

    /// faer's symbolic analysis, simplicial or supernodal as `threshold`
    /// forces, supernodes relaxed (faer's default) or fundamental.
    fn analyse(
        pattern: &SymbolicSparseColMat<usize>,
        ordering: SymmetricOrdering<'_, usize>,
        threshold: SupernodalThreshold,
        relaxed: bool,
    ) -> SymbolicCholesky<usize> {
        let params = CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: threshold,
            supernodal_params: if relaxed {
                SymbolicSupernodalParams::default()
            } else {
                SymbolicSupernodalParams { relax: None }
            },
            ..Default::default()
        };
        factorize_symbolic_cholesky(pattern.as_ref(), Side::Lower, ordering, params).unwrap()
    }

    const BOTH: [SupernodalThreshold; 2] = [
        SupernodalThreshold::FORCE_SIMPLICIAL,
        SupernodalThreshold::FORCE_SUPERNODAL,
    ];

    #[test]
    fn dense_and_tridiagonal_closed_forms() {
        let n = 23;
        let dense: Vec<(usize, usize)> = (0..n)
            .flat_map(|c| (c + 1..n).map(move |r| (r, c)))
            .collect();
        let tridiagonal: Vec<(usize, usize)> = (1..n).map(|r| (r, r - 1)).collect();
        let (n64, dense_pattern) = (n as u64, lower_pattern(n, &dense));
        let tri_pattern = lower_pattern(n, &tridiagonal);
        // the natural order as a custom permutation (faer 0.24's
        // `SymmetricOrdering::Identity` reads a lower pattern as diagonal)
        let natural: Vec<usize> = (0..n).collect();
        for threshold in BOTH {
            // a dense factor: c_j = n − j, whatever the ordering
            let d = factor_counts(&analyse(
                &dense_pattern,
                SymmetricOrdering::Amd,
                threshold,
                true,
            ));
            assert_eq!(d.nonzeros, n64 * (n64 + 1) / 2, "{threshold:?}");
            assert_eq!(
                d.flops,
                n64 * (n64 + 1) * (2 * n64 + 1) / 6,
                "{threshold:?}"
            );
            // a chain in its natural order has no fill: c_j = 2, the last 1
            let t = factor_counts(&analyse(
                &tri_pattern,
                SymmetricOrdering::Custom(PermRef::new_checked(&natural, &natural, n)),
                threshold,
                false,
            ));
            assert_eq!(t.nonzeros, 2 * n64 - 1, "{threshold:?}");
            assert_eq!(t.flops, 4 * (n64 - 1) + 1, "{threshold:?}");
            assert!(t.stored_values >= t.nonzeros && d.stored_values >= d.nonzeros);
        }
    }

    #[test]
    fn a_grid_with_fill_agrees_with_symbolic_elimination_in_both_layouts() {
        // 9 × 7 grid with diagonals (a triangulated sheet's vertex graph)
        let (nx, ny) = (9, 7);
        let id = |i: usize, j: usize| i + nx * j;
        let mut edges = Vec::new();
        for j in 0..ny {
            for i in 0..nx {
                if i + 1 < nx {
                    edges.push((id(i + 1, j), id(i, j)));
                }
                if j + 1 < ny {
                    edges.push((id(i, j + 1), id(i, j)));
                    if i + 1 < nx {
                        edges.push((id(i + 1, j + 1), id(i, j)));
                    }
                }
            }
        }
        let n = nx * ny;
        let pattern = lower_pattern(n, &edges);
        let mut counts = Vec::new();
        for threshold in BOTH {
            for relaxed in [false, true] {
                let symbolic = analyse(&pattern, SymmetricOrdering::Amd, threshold, relaxed);
                // faer's permutation: new index of old vertex v
                let (_, inverse) = symbolic.perm().expect("AMD permutes").arrays();
                let (nonzeros, flops) = counts_by_elimination(n, edges.iter().copied(), inverse);
                let got = factor_counts(&symbolic);
                assert!(nonzeros > (n + edges.len()) as u64, "no fill: not a test");
                if relaxed && threshold == SupernodalThreshold::FORCE_SUPERNODAL {
                    // amalgamated supernodes store and compute explicit zeros
                    assert!(got.nonzeros >= nonzeros && got.flops >= flops, "{got:?}");
                } else {
                    assert_eq!(
                        (got.nonzeros, got.flops),
                        (nonzeros, flops),
                        "{threshold:?}"
                    );
                    counts.push(got);
                }
            }
        }
        // simplicial (relaxed or not: no supernodes) and fundamental supernodal
        assert_eq!(counts.len(), 3);
        assert!(counts.iter().all(|c| c.nonzeros == counts[0].nonzeros));
        assert!(counts.iter().all(|c| c.flops == counts[0].flops));
    }
}

//! Symmetric sparse matrices in compressed-column form, with the full
//! pattern (both triangles) stored.
//!
//! Lives here: [`SymmetricCsc`], the Hessian type assembly produces and
//! Newton factorises, and its conversions (faer, dense for tests).

use std::sync::Arc;

use faer::sparse::{SparseColMat, SymbolicSparseColMat};

/// Symmetric matrix in CSC with both triangles stored; row indices sorted
/// within each column; every diagonal entry present.
///
/// Row indices are 32-bit ([`SymmetricCsc::row_indices`]): half the
/// pattern's memory (issue 10 item 3: 0.46 KB/vertex on the lattice), for
/// fewer than 2³² rows (the CLI's largest mesh has 6·10⁶).
///
/// The pattern (`col_ptr`, `row_idx`, `diag`) is shared (`Arc`): every
/// Hessian an energy assembles points at the energy's one pattern, so a
/// Newton run holding several Hessians (current, next, the corrector's
/// stiff ones) stores the row indices once (issue 10: 0.9 KB/vertex per
/// Hessian on the lattice).
#[derive(Debug, Clone)]
pub struct SymmetricCsc {
    pub n: usize,
    pub col_ptr: Arc<[usize]>,
    pub row_idx: Arc<[u32]>,
    pub values: Vec<f64>,
    /// Position in `values` of diagonal entry `i`.
    pub diag: Arc<[usize]>,
}

impl SymmetricCsc {
    /// Row indices for a pattern, from `usize`s.
    ///
    /// # Panics
    /// If an index is `2³²` or more (a matrix no mesh the suite accepts
    /// produces: a caller's bug, not an input's).
    pub fn row_indices(rows: impl IntoIterator<Item = usize>) -> Arc<[u32]> {
        rows.into_iter()
            .map(|r| u32::try_from(r).expect("sparse pattern: row index beyond 32 bits"))
            .collect()
    }

    /// Row of stored entry `p`.
    #[inline]
    pub fn row(&self, p: usize) -> usize {
        self.row_idx[p] as usize
    }

    /// `y = A x`.
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        y.iter_mut().for_each(|v| *v = 0.0);
        for (c, &xc) in x.iter().enumerate().take(self.n) {
            for p in self.col_ptr[c]..self.col_ptr[c + 1] {
                y[self.row(p)] += self.values[p] * xc;
            }
        }
    }

    /// The values of [`SymmetricCsc::lower_triangle`] only, into `out`
    /// (cleared first): the same entries in the same order.
    pub fn lower_values_into(&self, out: &mut Vec<f64>) {
        out.clear();
        out.reserve_exact(self.lower_len());
        for c in 0..self.n {
            for p in self.col_ptr[c]..self.col_ptr[c + 1] {
                if self.row(p) >= c {
                    out.push(self.values[p]);
                }
            }
        }
    }

    /// Entries on or below the diagonal.
    fn lower_len(&self) -> usize {
        (0..self.n)
            .map(|c| {
                self.row_idx[self.col_ptr[c]..self.col_ptr[c + 1]]
                    .iter()
                    .filter(|&&r| r as usize >= c)
                    .count()
            })
            .sum()
    }

    /// The lower triangle in compressed columns (diagonal first in each
    /// column), row indices converted by `index`: `(col_ptr, rows, values)`.
    pub fn lower_triangle<I>(&self, index: impl Fn(usize) -> I) -> (Vec<usize>, Vec<I>, Vec<f64>) {
        // exact capacities: at 10⁶ vertices a doubling Vec's slack is a
        // Hessian's worth of memory
        let len = self.lower_len();
        let mut col_ptr = Vec::with_capacity(self.n + 1);
        let mut rows = Vec::with_capacity(len);
        let mut vals = Vec::with_capacity(len);
        col_ptr.push(0);
        for c in 0..self.n {
            for p in self.col_ptr[c]..self.col_ptr[c + 1] {
                if self.row(p) >= c {
                    rows.push(index(self.row(p)));
                    vals.push(self.values[p]);
                }
            }
            col_ptr.push(rows.len());
        }
        (col_ptr, rows, vals)
    }

    /// Adds `shift` to every diagonal entry.
    pub fn add_diagonal(&mut self, shift: f64) {
        for &p in self.diag.iter() {
            self.values[p] += shift;
        }
    }

    /// Largest absolute diagonal entry.
    pub fn max_abs_diagonal(&self) -> f64 {
        self.diag
            .iter()
            .map(|&p| self.values[p].abs())
            .fold(0.0, f64::max)
    }

    /// Dense copy (tests and small problems only).
    pub fn to_dense(&self) -> Vec<Vec<f64>> {
        let mut d = vec![vec![0.0; self.n]; self.n];
        for (c, window) in self.col_ptr.windows(2).enumerate() {
            for p in window[0]..window[1] {
                d[self.row(p)][c] += self.values[p];
            }
        }
        d
    }

    /// Entry `(r, c)` (zero outside the pattern).
    pub fn get(&self, r: usize, c: usize) -> f64 {
        let rows = &self.row_idx[self.col_ptr[c]..self.col_ptr[c + 1]];
        let Ok(r) = u32::try_from(r) else {
            return 0.0;
        };
        match rows.binary_search(&r) {
            Ok(k) => self.values[self.col_ptr[c] + k],
            Err(_) => 0.0,
        }
    }

    /// Lower triangle (including the diagonal) as a faer matrix, the input
    /// faer's sparse Cholesky/LDLᵀ read with `Side::Lower`.
    pub fn to_faer_lower(&self) -> SparseColMat<usize, f64> {
        let mut col_ptr = Vec::with_capacity(self.n + 1);
        let mut rows = Vec::new();
        let mut vals = Vec::new();
        col_ptr.push(0);
        for c in 0..self.n {
            for p in self.col_ptr[c]..self.col_ptr[c + 1] {
                let r = self.row(p);
                if r >= c {
                    rows.push(r);
                    vals.push(self.values[p]);
                }
            }
            col_ptr.push(rows.len());
        }
        let symbolic = SymbolicSparseColMat::new_checked(self.n, self.n, col_ptr, None, rows);
        SparseColMat::new(symbolic, vals)
    }

    /// Largest `|A − Aᵀ|` entry (should be ~0 for assembled Hessians).
    pub fn asymmetry(&self) -> f64 {
        let mut worst: f64 = 0.0;
        for c in 0..self.n {
            for p in self.col_ptr[c]..self.col_ptr[c + 1] {
                let r = self.row(p);
                worst = worst.max((self.values[p] - self.get(c, r)).abs());
            }
        }
        worst
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn row_indices_refuse_what_32_bits_cannot_hold() {
        // a truncating conversion (`r as u32`) would turn row 2³² into
        // row 0 and assemble into the wrong entry silently
        let fits = SymmetricCsc::row_indices([0, 7, u32::MAX as usize]);
        assert_eq!(&fits[..], &[0, 7, u32::MAX]);
        let beyond = std::panic::catch_unwind(|| SymmetricCsc::row_indices([1usize << 32]));
        assert!(beyond.is_err());
    }

    #[test]
    fn get_beyond_32_bits_is_outside_the_pattern() {
        // row 2³² + 1 truncated would read row 1's entry (value 5)
        let h = SymmetricCsc {
            n: 2,
            col_ptr: vec![0, 2, 4].into(),
            row_idx: SymmetricCsc::row_indices([0, 1, 0, 1]),
            values: vec![1.0, 5.0, 5.0, 2.0],
            diag: vec![0, 3].into(),
        };
        assert_eq!(h.get(1, 0), 5.0);
        assert_eq!(h.get((1usize << 32) + 1, 0), 0.0);
    }

    /// `asymmetry` is `max |a_rc − a_cr|` over the pattern: 0 for a
    /// symmetric matrix, 3 for a 2 × 2 one with off-diagonals 5 and 2, and a
    /// one-sided entry counts against the missing zero. Fails for a loop
    /// that visits no entries (the cargo-mutants survivor
    /// `sparse.rs:172:54`, `c + 1 → c * 1`: always 0; shown: 0 for 3).
    #[test]
    fn asymmetry_is_the_largest_difference_of_transposed_entries() {
        let matrix = |values: Vec<f64>| SymmetricCsc {
            n: 2,
            col_ptr: vec![0, 2, 4].into(),
            row_idx: SymmetricCsc::row_indices([0, 1, 0, 1]),
            values,
            diag: vec![0, 3].into(),
        };
        assert_eq!(matrix(vec![1.0, 5.0, 5.0, 2.0]).asymmetry(), 0.0);
        assert_eq!(matrix(vec![1.0, 5.0, 2.0, 2.0]).asymmetry(), 3.0);
        let one_sided = SymmetricCsc {
            n: 2,
            col_ptr: vec![0, 2, 3].into(),
            row_idx: SymmetricCsc::row_indices([0, 1, 1]),
            values: vec![1.0, -4.0, 2.0],
            diag: vec![0, 2].into(),
        };
        assert_eq!(one_sided.asymmetry(), 4.0);
    }
}

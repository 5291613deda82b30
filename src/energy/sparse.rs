//! Symmetric sparse matrices in compressed-column form, with the full
//! pattern (both triangles) stored.
//!
//! Lives here: [`SymmetricCsc`], the Hessian type assembly produces and
//! Newton factorises (converted to faer there), and a dense copy for tests.

/// Symmetric matrix in CSC with both triangles stored; row indices sorted
/// within each column; every diagonal entry present.
#[derive(Debug, Clone)]
pub struct SymmetricCsc {
    pub n: usize,
    pub col_ptr: Vec<usize>,
    pub row_idx: Vec<usize>,
    pub values: Vec<f64>,
    /// Position in `values` of diagonal entry `i`.
    pub diag: Vec<usize>,
}

impl SymmetricCsc {
    /// `y = A x`.
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        y.iter_mut().for_each(|v| *v = 0.0);
        for (c, &xc) in x.iter().enumerate().take(self.n) {
            for p in self.col_ptr[c]..self.col_ptr[c + 1] {
                y[self.row_idx[p]] += self.values[p] * xc;
            }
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
                d[self.row_idx[p]][c] += self.values[p];
            }
        }
        d
    }

    /// Entry `(r, c)` (zero outside the pattern).
    pub fn get(&self, r: usize, c: usize) -> f64 {
        let rows = &self.row_idx[self.col_ptr[c]..self.col_ptr[c + 1]];
        match rows.binary_search(&r) {
            Ok(k) => self.values[self.col_ptr[c] + k],
            Err(_) => 0.0,
        }
    }

    /// Largest `|A − Aᵀ|` entry (should be ~0 for assembled Hessians).
    pub fn asymmetry(&self) -> f64 {
        let mut worst: f64 = 0.0;
        for c in 0..self.n {
            for p in self.col_ptr[c]..self.col_ptr[c + 1] {
                let r = self.row_idx[p];
                worst = worst.max((self.values[p] - self.get(c, r)).abs());
            }
        }
        worst
    }
}

//! The Morse index of a Hessian by Sylvester's law of inertia.
//!
//! Lives here: [`MorseIndex`] (a count of eigenvalues below `−tolerance`
//! and the method that produced it, [`MorseMethod`]) and
//! [`index_by_inertia`].
//!
//! Method: faer's sparse `LDLᵀ` (AMD ordering, no pivoting) of
//! `H + tolerance·I = P L D Lᵀ Pᵀ`. That is a congruence, so `H +
//! tolerance·I` and `D` have the same inertia (Sylvester): the number of
//! negative pivots `d_i` is the number of eigenvalues of `H` below
//! `−tolerance`. Without pivoting the factorisation can break down (a zero
//! pivot) or lose accuracy (a tiny pivot and large growth in `L`); both are
//! detected — a zero, non-finite or tiny (`|d_i| < 1e-13 · max|H_ii|`)
//! pivot, or a solve with the factor whose relative residual exceeds
//! `1e-8` — and reported as [`InertiaFailure`], so the caller can fall
//! back to counting a computed spectrum ([`MorseMethod::SpectrumSlice`]).

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::ldlt::factor::LdltRegularization;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, simplicial::SimplicialLdltRef, supernodal::SupernodalLdltRef,
    LdltRef, SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::SparseColMatRef;
use faer::{Conj, MatMut, Par, Side};
use serde::{Deserialize, Serialize};

use super::lanczos::SplitMix;
use crate::energy::SymmetricCsc;

/// How a Morse index was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MorseMethod {
    /// Negative pivots of the sparse `LDLᵀ` of `H + tolerance·I`
    /// (Sylvester's law of inertia): exact.
    LdltInertia,
    /// Eigenvalues below `−tolerance` among the lowest eigenvalues the
    /// eigensolver computed (its Lanczos slice: not the rigid modes added
    /// from the rigid block, which are zero by construction), when the
    /// slice is complete (one of its eigenvalues is `≥ −tolerance`):
    /// exact up to the eigensolver's accuracy.
    SpectrumSlice,
    /// As [`MorseMethod::SpectrumSlice`], but every eigenvalue of the
    /// slice is below `−tolerance`: the count is only a lower bound (at
    /// least `count`).
    SpectrumSliceLowerBound,
}

impl MorseMethod {
    pub fn as_str(self) -> &'static str {
        match self {
            MorseMethod::LdltInertia => "ldlt-inertia",
            MorseMethod::SpectrumSlice => "spectrum-slice",
            MorseMethod::SpectrumSliceLowerBound => "spectrum-slice-lower-bound",
        }
    }
}

/// The number of eigenvalues of `H` below `−tolerance`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MorseIndex {
    pub count: usize,
    /// Absolute tolerance: eigenvalues in `[−tolerance, 0)` are not counted.
    pub tolerance: f64,
    pub method: MorseMethod,
}

/// Why the inertia could not be trusted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InertiaFailure {
    #[error("the LDLᵀ factorisation met a zero pivot at {index}")]
    ZeroPivot { index: usize },
    #[error("the LDLᵀ factorisation has a non-finite or tiny pivot ({pivot:e})")]
    TinyPivot { pivot: f64 },
    #[error("a solve with the LDLᵀ factor has relative residual {residual:e} (> 1e-8)")]
    Inaccurate { residual: f64 },
    #[error("the Hessian is not finite")]
    NonFinite,
}

/// The Morse index of `h` (eigenvalues below `−tolerance`) from the
/// inertia of the `LDLᵀ` factorisation of `h + tolerance·I` (module docs).
pub fn index_by_inertia(h: &SymmetricCsc, tolerance: f64) -> Result<MorseIndex, InertiaFailure> {
    let f = ShiftedLdlt::factor(h, tolerance)?;
    Ok(MorseIndex {
        count: f.negative_pivots,
        tolerance,
        method: MorseMethod::LdltInertia,
    })
}

/// A checked sparse `LDLᵀ` of `H + shift·I` (module docs): its solves and
/// its inertia. Used by [`index_by_inertia`] and by the continuation's
/// bordered solves, which need an indefinite factorisation.
pub(crate) struct ShiftedLdlt {
    symbolic: faer::sparse::linalg::cholesky::SymbolicCholesky<usize>,
    values: Vec<f64>,
    /// Negative pivots: eigenvalues of `H` below `−shift`.
    pub negative_pivots: usize,
}

impl ShiftedLdlt {
    /// Factorises `h + shift·I`; fails on a zero, tiny or non-finite pivot
    /// or an inaccurate solve (module docs).
    pub fn factor(h: &SymmetricCsc, shift: f64) -> Result<Self, InertiaFailure> {
        if !h.values.iter().all(|v| v.is_finite()) || !shift.is_finite() {
            return Err(InertiaFailure::NonFinite);
        }
        let scale = h.max_abs_diagonal().max(f64::MIN_POSITIVE);
        let mut shifted = h.clone();
        shifted.add_diagonal(shift);
        let lower = shifted.to_faer_lower();
        let symbolic = factorize_symbolic_cholesky(
            lower.symbolic(),
            Side::Lower,
            SymmetricOrdering::Amd,
            Default::default(),
        )
        .expect("symbolic Cholesky: out of memory or index overflow");
        let par = Par::Seq;
        let mut values = vec![0.0; symbolic.len_val()];
        let mut work =
            MemBuffer::new(symbolic.factorize_numeric_ldlt_scratch::<f64>(par, Default::default()));
        symbolic
            .factorize_numeric_ldlt::<f64>(
                &mut values,
                lower.as_ref(),
                Side::Lower,
                LdltRegularization::default(),
                par,
                MemStack::new(&mut work),
                Default::default(),
            )
            .map_err(|e| match e {
                faer::linalg::cholesky::ldlt::factor::LdltError::ZeroPivot { index } => {
                    InertiaFailure::ZeroPivot { index }
                }
            })?;
        let mut count = 0;
        for d in pivots(&symbolic, &values) {
            if !d.is_finite() || d.abs() < 1e-13 * scale {
                return Err(InertiaFailure::TinyPivot { pivot: d });
            }
            if d < 0.0 {
                count += 1;
            }
        }
        let f = Self {
            symbolic,
            values,
            negative_pivots: count,
        };
        // accuracy: solve (H + shift·I) y = b and check the residual
        let n = h.n;
        let b = SplitMix(0x001e_271a).vector(n);
        let mut y = b.clone();
        f.solve_in_place(&mut y);
        let mut r = vec![0.0; n];
        shifted.mul_vec(&y, &mut r);
        let residual = r
            .iter()
            .zip(&b)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            .sqrt();
        let norm = |v: &[f64]| v.iter().map(|a| a * a).sum::<f64>().sqrt();
        let relative = residual / (norm(&b) + gershgorin(&shifted) * norm(&y));
        // NaN fails too
        if relative.is_nan() || relative > 1e-8 {
            return Err(InertiaFailure::Inaccurate { residual: relative });
        }
        Ok(f)
    }

    /// `b ← (H + shift·I)⁻¹ b`.
    pub fn solve_in_place(&self, b: &mut [f64]) {
        let n = b.len();
        let par = Par::Seq;
        let mut solve_work = MemBuffer::new(self.symbolic.solve_in_place_scratch::<f64>(1, par));
        LdltRef::new(&self.symbolic, &self.values).solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(b, n, 1),
            par,
            MemStack::new(&mut solve_work),
        );
    }
}

/// The diagonal `D` of a numeric `LDLᵀ` factor (in the permuted order,
/// which does not matter for counting signs).
fn pivots(
    symbolic: &faer::sparse::linalg::cholesky::SymbolicCholesky<usize>,
    values: &[f64],
) -> Vec<f64> {
    match symbolic.raw() {
        SymbolicCholeskyRaw::Simplicial(s) => {
            // unit lower triangular L in CSC, D stored on its diagonal: the
            // first entry of every column
            let f = SimplicialLdltRef::new(s, values);
            let factor = SparseColMatRef::new(s.factor(), f.values());
            (0..s.nrows()).map(|c| factor.val_of_col(c)[0]).collect()
        }
        SymbolicCholeskyRaw::Supernodal(s) => {
            let f = SupernodalLdltRef::new(s, values);
            let mut d = Vec::with_capacity(s.nrows());
            for k in 0..s.n_supernodes() {
                let block = f.supernode(k).val();
                for i in 0..block.ncols() {
                    d.push(block[(i, i)]);
                }
            }
            d
        }
    }
}

/// `max_i Σ_j |A_ij|` (≥ ‖A‖₂).
pub(crate) fn gershgorin(h: &SymmetricCsc) -> f64 {
    let mut rows = vec![0.0f64; h.n];
    for c in 0..h.n {
        for p in h.col_ptr[c]..h.col_ptr[c + 1] {
            rows[h.row(p)] += h.values[p].abs();
        }
    }
    rows.into_iter().fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::minimise::test_problems::banded_csc;

    /// Tridiagonal `[−1 2 −1]` shifted by `−c`: eigenvalues
    /// `2 − 2cos(kπ/(n+1)) − c`, so the index is their count below 0.
    fn shifted_laplacian(n: usize, c: f64) -> (SymmetricCsc, usize) {
        let h = banded_csc(n, 1, |r, k| if r == k { 2.0 - c } else { -1.0 });
        let negative = (1..=n)
            .filter(|&k| {
                2.0 - 2.0 * (k as f64 * std::f64::consts::PI / (n as f64 + 1.0)).cos() - c < 0.0
            })
            .count();
        (h, negative)
    }

    #[test]
    fn counts_negative_eigenvalues_of_indefinite_matrices() {
        for (n, c) in [(5, 0.5), (40, 1.3), (300, 2.9), (300, -0.1)] {
            let (h, expected) = shifted_laplacian(n, c);
            let m = index_by_inertia(&h, 1e-12).unwrap();
            assert_eq!(m.count, expected, "n = {n}, c = {c}");
            assert_eq!(m.method, MorseMethod::LdltInertia);
        }
    }

    #[test]
    fn a_zero_pivot_is_reported_not_counted() {
        // [[0, 1], [1, 0]] has no LDLᵀ without pivoting
        let h = banded_csc(2, 1, |r, c| if r == c { 0.0 } else { 1.0 });
        assert!(index_by_inertia(&h, 0.0).is_err());
    }
}

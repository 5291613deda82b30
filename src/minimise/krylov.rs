//! Newton's Krylov linear solve, for meshes whose sparse Cholesky factor
//! does not fit in memory (issue 10 item 3).
//!
//! Lives here: [`KrylovParams`] and `ShiftedPcg`, which solves
//! `(H + λI) d = b` inexactly by preconditioned conjugate gradients with an
//! incomplete Cholesky factor IC(0) of `H + λI` (no fill: the factor has
//! the lower triangle's pattern) as the preconditioner.
//!
//! * **Memory.** Only the lower triangle of `H` (32-bit row indices) and
//!   the factor's values are kept, plus four vectors: about 1.3 KB per
//!   vertex on the lattice's 13-block Hessian, against 10.8 KB/vertex for
//!   the nested-dissection Cholesky factor at 1.8·10⁵ vertices (docs/,
//!   Newton section). The factor is allocated at the first
//!   factorisation and freed by `release_factor` once Newton's solves
//!   with it are done (the corrector's solver frees its matrix as well).
//! * **Breakdown.** IC(0) of a positive definite matrix that is not an
//!   M-matrix can meet a non-positive pivot; the factor is then recomputed
//!   for `H + λI + α diag(H + λI)` (Manteuffel's shift), `α` raised ×4
//!   from `10⁻⁴` and remembered for the next factorisation (lowered ×4
//!   when the first attempt succeeds). The shift changes the
//!   preconditioner only, never the system solved.
//! * **Inexact solve.** The relative residual target is the forcing term
//!   `η = clamp(√(‖b‖/‖b₀‖), forcing_min, forcing_max)` (`b₀` the first
//!   right-hand side this solver saw; Eisenstat–Walker-type: superlinear
//!   convergence of the outer Newton iteration), and at most
//!   `max_iterations` CG steps are taken. Started from `0`, every CG
//!   iterate on a positive definite system has `bᵀd > 0`, so a truncated
//!   solve is still a descent direction.
//! * **Indefiniteness.** Where CG meets a direction with `pᵀ(H + λI)p ≤ 0`
//!   the matrix is not positive definite: the solve reports failure and
//!   Newton raises `λ`, as it does when a Cholesky factorisation fails.
//! * **Zero modes.** The preconditioned residual is projected off the
//!   rigid modes (projected PCG), so iterates stay in their complement.

use serde::{Deserialize, Serialize};
use std::sync::Arc;

use super::run::{dot, project_out};
use crate::energy::SymmetricCsc;

/// Parameters of the Krylov solve (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct KrylovParams {
    /// Largest relative residual accepted (far from the minimum).
    pub forcing_max: f64,
    /// Smallest relative residual asked for (near the minimum).
    pub forcing_min: f64,
    /// CG iterations per solve.
    pub max_iterations: usize,
}

impl Default for KrylovParams {
    fn default() -> Self {
        Self {
            forcing_max: 0.5,
            forcing_min: 1e-10,
            max_iterations: 5000,
        }
    }
}

/// PCG with an IC(0) preconditioner for `(H + λI) d = b` (module doc).
pub(crate) struct ShiftedPcg {
    n: usize,
    /// The lower triangle's pattern, shared with siblings on the same
    /// matrix pattern ([`ShiftedPcg::sibling`]).
    col_ptr: Arc<[usize]>,
    rows: Arc<[u32]>,
    /// The full pattern it was extracted from (`SymmetricCsc::row_idx`):
    /// a matrix on the same pattern is loaded in place.
    source: Arc<[u32]>,
    /// Lower-triangle values of `H` (diagonal first in each column).
    lower: Vec<f64>,
    /// IC(0) factor values on the same pattern; empty until the first
    /// [`ShiftedPcg::factor`] and after [`ShiftedPcg::release_factor`]
    /// (allocated where it is needed: a fresh solver's Hessian is still
    /// alive when it is built, and the corrector is the run's peak).
    factor: Vec<f64>,
    shift: f64,
    /// Manteuffel shift `α` of the last factorisation (0: none needed).
    alpha: f64,
    params: KrylovParams,
    /// `‖b₀‖`, the first right-hand side's norm.
    reference: Option<f64>,
    /// CG iterations over all solves.
    pub iterations: usize,
    /// Solves done.
    pub solves: usize,
}

impl ShiftedPcg {
    /// A solver for `h` (values loaded).
    ///
    /// # Panics
    /// If `h` has `2³²` rows or more.
    pub fn new(h: &SymmetricCsc, params: KrylovParams) -> Self {
        assert!(h.n < u32::MAX as usize, "Krylov solve: 32-bit row indices");
        let (col_ptr, rows, lower) = h.lower_triangle(|r| r as u32);
        Self {
            n: h.n,
            factor: Vec::new(),
            col_ptr: col_ptr.into(),
            rows: rows.into(),
            source: h.row_idx.clone(),
            lower,
            shift: 0.0,
            alpha: 0.0,
            params,
            reference: None,
            iterations: 0,
            solves: 0,
        }
    }

    /// Loads the values of `h` (its pattern may differ from the last).
    pub fn load(&mut self, h: &SymmetricCsc) {
        if h.n == self.n && Arc::ptr_eq(&h.row_idx, &self.source) {
            // same pattern: refill the values (allocating only after a
            // release)
            h.lower_values_into(&mut self.lower);
            return;
        }
        let (col_ptr, rows, lower) = h.lower_triangle(|r| r as u32);
        self.factor = Vec::new();
        (self.n, self.col_ptr, self.rows, self.lower) = (h.n, col_ptr.into(), rows.into(), lower);
        self.source = h.row_idx.clone();
    }

    /// A solver for another matrix, with this one's parameters (and its
    /// pattern, shared, where `h` has the same one).
    pub fn sibling(&self, h: &SymmetricCsc) -> Self {
        if h.n != self.n || !Arc::ptr_eq(&h.row_idx, &self.source) {
            return Self::new(h, self.params);
        }
        let mut lower = Vec::new();
        h.lower_values_into(&mut lower);
        Self {
            n: h.n,
            factor: Vec::new(),
            col_ptr: self.col_ptr.clone(),
            rows: self.rows.clone(),
            source: self.source.clone(),
            lower,
            shift: 0.0,
            alpha: 0.0,
            params: self.params,
            reference: None,
            iterations: 0,
            solves: 0,
        }
    }

    /// Prepares solves with `H + shift·I`: the IC(0) preconditioner, with
    /// a Manteuffel shift where needed. `false` only if no shift up to
    /// `α = 10⁴` gives a factor (a non-finite matrix).
    pub fn factor(&mut self, shift: f64) -> bool {
        self.shift = shift;
        let mut alpha = if self.alpha > 0.0 {
            self.alpha / 4.0
        } else {
            0.0
        };
        if alpha < 1e-4 {
            alpha = 0.0;
        }
        loop {
            if self.incomplete_cholesky(alpha) {
                self.alpha = alpha;
                return true;
            }
            alpha = if alpha == 0.0 { 1e-4 } else { 4.0 * alpha };
            if alpha > 1e4 {
                return false;
            }
        }
    }

    /// Frees the preconditioner (the factor's values, half the solver's
    /// memory) until the next [`ShiftedPcg::factor`]: Newton's step is
    /// computed once the corrector runs, and a rejected step raises the
    /// shift and refactors anyway (issue 10 item 3: 0.47 KB/vertex off
    /// the corrector's peak).
    pub fn release_factor(&mut self) {
        self.factor = Vec::new();
    }

    /// Frees the matrix's values too, until the next
    /// [`ShiftedPcg::load`]: the corrector's solver between corrections
    /// (its pattern, shift history and forcing reference stay).
    pub fn release(&mut self) {
        self.release_factor();
        self.lower = Vec::new();
    }

    /// Bytes of values held now: `(matrix, factor)`, each 0 when released.
    #[cfg(test)]
    pub fn held_bytes(&self) -> (usize, usize) {
        let bytes = |v: &Vec<f64>| v.capacity() * std::mem::size_of::<f64>();
        (bytes(&self.lower), bytes(&self.factor))
    }

    /// IC(0) of `A = H + shift·I + α diag(H + shift·I)` into `factor`;
    /// `false` on a non-positive (or NaN) pivot.
    fn incomplete_cholesky(&mut self, alpha: f64) -> bool {
        let (cp, rows, f) = (&self.col_ptr, &self.rows, &mut self.factor);
        // exact capacity on the first factorisation after a release
        f.clear();
        f.extend_from_slice(&self.lower);
        for j in 0..self.n {
            f[cp[j]] = (f[cp[j]] + self.shift) * (1.0 + alpha);
        }
        for j in 0..self.n {
            let pivot = f[cp[j]];
            if pivot.is_nan() || pivot <= 0.0 || pivot.is_infinite() {
                return false;
            }
            let d = pivot.sqrt();
            f[cp[j]] = d;
            let (start, end) = (cp[j] + 1, cp[j + 1]);
            for v in &mut f[start..end] {
                *v /= d;
            }
            // right-looking update restricted to the pattern:
            // A[i, k] -= L[i, j] L[k, j] for i ≥ k > j
            for a in start..end {
                let k = rows[a] as usize;
                let lkj = f[a];
                let (mut q, qend) = (cp[k], cp[k + 1]);
                for b in a..end {
                    let i = rows[b];
                    while q < qend && rows[q] < i {
                        q += 1;
                    }
                    if q == qend {
                        break;
                    }
                    if rows[q] == i {
                        f[q] -= f[b] * lkj;
                    }
                }
            }
        }
        true
    }

    /// `y = (H + shift·I) x` from the lower triangle.
    fn apply(&self, x: &[f64], y: &mut [f64]) {
        let (cp, rows, v) = (&self.col_ptr, &self.rows, &self.lower);
        y.iter_mut().for_each(|y| *y = 0.0);
        for c in 0..self.n {
            let xc = x[c];
            let mut yc = (v[cp[c]] + self.shift) * xc;
            for p in cp[c] + 1..cp[c + 1] {
                let r = rows[p] as usize;
                y[r] += v[p] * xc;
                yc += v[p] * x[r];
            }
            y[c] += yc;
        }
    }

    /// `z = (L Lᵀ)⁻¹ r` with the IC(0) factor, in place.
    fn precondition(&self, z: &mut [f64]) {
        let (cp, rows, l) = (&self.col_ptr, &self.rows, &self.factor);
        for j in 0..self.n {
            let yj = z[j] / l[cp[j]];
            z[j] = yj;
            for p in cp[j] + 1..cp[j + 1] {
                z[rows[p] as usize] -= l[p] * yj;
            }
        }
        for j in (0..self.n).rev() {
            let mut s = z[j];
            for p in cp[j] + 1..cp[j + 1] {
                s -= l[p] * z[rows[p] as usize];
            }
            z[j] = s / l[cp[j]];
        }
    }

    /// Solves `(H + shift·I) d = b` inexactly (module doc), `b` replaced by
    /// `d`, with iterates kept off `modes`. `false` if a direction of
    /// non-positive curvature was met or a value is not finite.
    ///
    /// # Panics
    /// If no factor is held ([`ShiftedPcg::factor`] not called since the
    /// last load or release): a caller's bug, never an input's.
    pub fn solve_in_place(&mut self, b: &mut [f64], modes: &[Vec<f64>]) -> bool {
        assert!(
            self.factor.len() == self.lower.len() && self.lower.len() >= self.n,
            "Krylov solve without a preconditioner (released, or not factored since the load)"
        );
        self.solves += 1;
        let b_norm = dot(b, b).sqrt();
        if b_norm == 0.0 {
            return true;
        }
        let reference = *self.reference.get_or_insert(b_norm);
        let eta = (b_norm / reference)
            .sqrt()
            .clamp(self.params.forcing_min, self.params.forcing_max);
        let n = b.len();
        let mut r = b.to_vec();
        let mut x = vec![0.0; n];
        let mut z = r.clone();
        self.precondition(&mut z);
        project_out(modes, &mut z);
        let mut p = z.clone();
        let mut q = vec![0.0; n];
        let mut rz = dot(&r, &z);
        let mut ok = true;
        for _ in 0..self.params.max_iterations {
            self.iterations += 1;
            self.apply(&p, &mut q);
            let curvature = dot(&p, &q);
            if curvature.is_nan() || curvature <= 0.0 {
                ok = false;
                break;
            }
            let step = rz / curvature;
            for i in 0..n {
                x[i] += step * p[i];
                r[i] -= step * q[i];
            }
            if dot(&r, &r).sqrt() <= eta * b_norm {
                break;
            }
            z.copy_from_slice(&r);
            self.precondition(&mut z);
            project_out(modes, &mut z);
            let rz_next = dot(&r, &z);
            let beta = rz_next / rz;
            rz = rz_next;
            for i in 0..n {
                p[i] = z[i] + beta * p[i];
            }
        }
        b.copy_from_slice(&x);
        ok && x.iter().all(|v| v.is_finite())
    }
}

#[cfg(test)]
mod tests;

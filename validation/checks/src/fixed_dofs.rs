//! An [`Objective`] adapter that holds some degrees of freedom fixed.
//!
//! Lives here: [`FixedDofs`]. The minimiser sees only the free DOFs; the
//! fixed ones keep the values of a template vector. Value, gradient (the
//! free rows of the full gradient) and the sparse Hessian (the free–free
//! block of the full one) come from the wrapped objective. With enough DOFs
//! fixed the rigid motions are gone, so no zero modes are reported.
//!
//! Used by the relaxed dilatation check (prescribed boundary, interior
//! minimised). A candidate for the core's `minimise` module if other users
//! appear.

use latcon::energy::{HessianOptions, SymmetricCsc};
use latcon::minimise::Objective;

/// `inner` restricted to the DOFs not marked fixed.
pub struct FixedDofs<'a> {
    inner: &'a dyn Objective,
    template: Vec<f64>,
    free: Vec<usize>,
    /// Reduced index of each full DOF (`None` when fixed).
    reduced: Vec<Option<usize>>,
}

impl<'a> FixedDofs<'a> {
    /// `template` (`inner.dim()` values) supplies the fixed values;
    /// `fixed[i]` marks DOF `i` as fixed.
    pub fn new(inner: &'a dyn Objective, template: Vec<f64>, fixed: &[bool]) -> Self {
        assert_eq!(template.len(), inner.dim(), "template has the wrong length");
        assert_eq!(fixed.len(), inner.dim(), "one flag per DOF");
        let free: Vec<usize> = (0..fixed.len()).filter(|&i| !fixed[i]).collect();
        let mut reduced = vec![None; fixed.len()];
        for (k, &i) in free.iter().enumerate() {
            reduced[i] = Some(k);
        }
        Self {
            inner,
            template,
            free,
            reduced,
        }
    }

    /// The free DOFs of a full vector.
    pub fn reduce(&self, full: &[f64]) -> Vec<f64> {
        self.free.iter().map(|&i| full[i]).collect()
    }

    /// The full vector: template values with the free DOFs set from `x`.
    pub fn expand(&self, x: &[f64]) -> Vec<f64> {
        let mut full = self.template.clone();
        for (k, &i) in self.free.iter().enumerate() {
            full[i] = x[k];
        }
        full
    }

    /// Full index of each free DOF.
    pub fn free(&self) -> &[usize] {
        &self.free
    }
}

impl Objective for FixedDofs<'_> {
    fn dim(&self) -> usize {
        self.free.len()
    }

    fn value(&self, x: &[f64]) -> f64 {
        self.inner.value(&self.expand(x))
    }

    fn value_gradient(&self, x: &[f64], g: &mut [f64]) -> f64 {
        let mut full_g = vec![0.0; self.template.len()];
        let v = self.inner.value_gradient(&self.expand(x), &mut full_g);
        for (k, &i) in self.free.iter().enumerate() {
            g[k] = full_g[i];
        }
        v
    }

    fn value_gradient_hessian(
        &self,
        x: &[f64],
        g: &mut [f64],
        options: HessianOptions,
    ) -> Option<(f64, SymmetricCsc)> {
        let mut full_g = vec![0.0; self.template.len()];
        let (v, h) = self
            .inner
            .value_gradient_hessian(&self.expand(x), &mut full_g, options)?;
        for (k, &i) in self.free.iter().enumerate() {
            g[k] = full_g[i];
        }
        Some((v, self.restrict(&h)))
    }
}

impl FixedDofs<'_> {
    /// The free–free block of a full symmetric CSC matrix. The reduced
    /// index map is increasing, so sorted rows stay sorted, and every
    /// diagonal entry of the full matrix survives.
    fn restrict(&self, h: &SymmetricCsc) -> SymmetricCsc {
        let n = self.free.len();
        let mut col_ptr = Vec::with_capacity(n + 1);
        let mut row_idx = Vec::new();
        let mut values = Vec::new();
        let mut diag = vec![usize::MAX; n];
        col_ptr.push(0);
        for (k, &c) in self.free.iter().enumerate() {
            for p in h.col_ptr[c]..h.col_ptr[c + 1] {
                if let Some(r) = self.reduced[h.row(p)] {
                    if r == k {
                        diag[k] = row_idx.len();
                    }
                    row_idx.push(r);
                    values.push(h.values[p]);
                }
            }
            col_ptr.push(row_idx.len());
        }
        debug_assert!(diag.iter().all(|&d| d != usize::MAX));
        SymmetricCsc {
            n,
            col_ptr: col_ptr.into(),
            row_idx: SymmetricCsc::row_indices(row_idx),
            values,
            diag: diag.into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use latcon::mesh::triangle_patch;
    use latcon_lattice::{LatticeModel, LatticeTerms};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn gradient_and_hessian_are_the_free_blocks() {
        let lm = triangle_patch(4, 1.0).unwrap();
        let model = LatticeModel::new(1.0, 0.1);
        let e = model.energy(&lm, LatticeTerms::All);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let x: Vec<f64> = latcon::embed::flatten(&lm.flat_positions())
            .iter()
            .map(|v| v + 0.05 * rng.gen_range(-1.0..1.0))
            .collect();
        let fixed: Vec<bool> = (0..x.len()).map(|i| i % 5 == 0 || i % 3 == 2).collect();
        let fd = FixedDofs::new(&e, x.clone(), &fixed);
        let xr = fd.reduce(&x);
        assert_eq!(fd.expand(&xr), x);
        let mut g_full = vec![0.0; x.len()];
        let (_, h_full) =
            Objective::value_gradient_hessian(&e, &x, &mut g_full, HessianOptions::default())
                .unwrap();
        let mut g = vec![0.0; fd.dim()];
        let (v, h) = fd
            .value_gradient_hessian(&xr, &mut g, HessianOptions::default())
            .unwrap();
        assert_eq!(v, e.value(&x));
        for (k, &i) in fd.free().iter().enumerate() {
            assert_eq!(g[k], g_full[i]);
            for (l, &j) in fd.free().iter().enumerate() {
                assert_eq!(h.get(k, l), h_full.get(i, j));
            }
            assert_eq!(h.values[h.diag[k]], h_full.get(i, i));
        }
        // central differences of the reduced value reproduce the gradient
        let step = 1e-6;
        for k in [0, 3, fd.dim() - 1] {
            let (mut xp, mut xm) = (xr.clone(), xr.clone());
            xp[k] += step;
            xm[k] -= step;
            let d = (fd.value(&xp) - fd.value(&xm)) / (2.0 * step);
            assert!((d - g[k]).abs() < 1e-8, "{d} vs {}", g[k]);
        }
    }
}

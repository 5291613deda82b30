//! Test objectives for the minimiser tests (compiled for tests only).
//!
//! Lives here: the chained Rosenbrock function with its tridiagonal
//! Hessian, a convex quadratic with known minimiser, a pseudo-Huber bowl,
//! a NaN-region wrapper that counts its NaN evaluations, a quadratic whose
//! reported values carry noise (drifting or not), and a frustrated
//! spring network written as a local [`Term`] (nonconvex, exact Hessian,
//! six rigid zero modes through [`Energy`]).

use std::sync::atomic::{AtomicUsize, Ordering};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::objective::Objective;
use crate::energy::{Energy, HessianOptions, Order, SymmetricCsc, Term, TermRole};

/// Symmetric `n × n` CSC with the band `|r − c| ≤ bandwidth` as pattern and
/// entries `entry(r, c)` (which must be symmetric).
pub fn banded_csc(n: usize, bandwidth: usize, entry: impl Fn(usize, usize) -> f64) -> SymmetricCsc {
    let mut col_ptr = vec![0];
    let mut row_idx = Vec::new();
    let mut values = Vec::new();
    let mut diag = Vec::with_capacity(n);
    for c in 0..n {
        for r in c.saturating_sub(bandwidth)..(c + bandwidth + 1).min(n) {
            if r == c {
                diag.push(row_idx.len());
            }
            row_idx.push(r);
            values.push(entry(r, c));
        }
        col_ptr.push(row_idx.len());
    }
    SymmetricCsc {
        n,
        col_ptr: col_ptr.into(),
        row_idx: SymmetricCsc::row_indices(row_idx),
        values,
        diag: diag.into(),
    }
}

/// Chained Rosenbrock function,
/// `E = Σ_{i<n−1} 100 (x_{i+1} − x_i²)² + (1 − x_i)²`; `n = 2` is the
/// classic one. Minimum `E = 0` at `x = 1`.
pub struct Rosenbrock {
    pub n: usize,
}

impl Rosenbrock {
    pub fn new(n: usize) -> Self {
        assert!(n >= 2);
        Self { n }
    }

    /// The classic start `(−1.2, 1, −1.2, 1, …)`.
    pub fn start(&self) -> Vec<f64> {
        (0..self.n)
            .map(|i| if i % 2 == 0 { -1.2 } else { 1.0 })
            .collect()
    }

    fn eval(&self, x: &[f64], mut g: Option<&mut [f64]>) -> f64 {
        if let Some(g) = g.as_deref_mut() {
            g.iter_mut().for_each(|v| *v = 0.0);
        }
        let mut e = 0.0;
        for i in 0..self.n - 1 {
            let r = x[i + 1] - x[i] * x[i];
            e += 100.0 * r * r + (1.0 - x[i]) * (1.0 - x[i]);
            if let Some(g) = g.as_deref_mut() {
                g[i] += -400.0 * x[i] * r - 2.0 * (1.0 - x[i]);
                g[i + 1] += 200.0 * r;
            }
        }
        e
    }
}

impl Objective for Rosenbrock {
    fn dim(&self) -> usize {
        self.n
    }
    fn value(&self, x: &[f64]) -> f64 {
        self.eval(x, None)
    }
    fn value_gradient(&self, x: &[f64], g: &mut [f64]) -> f64 {
        self.eval(x, Some(g))
    }
    fn value_gradient_hessian(
        &self,
        x: &[f64],
        g: &mut [f64],
        _options: HessianOptions,
    ) -> Option<(f64, SymmetricCsc)> {
        let e = self.eval(x, Some(g));
        let n = self.n;
        let h = banded_csc(n, 1, |r, c| {
            if r == c {
                let mut v = 0.0;
                if r + 1 < n {
                    v += 1200.0 * x[r] * x[r] - 400.0 * x[r + 1] + 2.0;
                }
                if r > 0 {
                    v += 200.0;
                }
                v
            } else {
                -400.0 * x[r.min(c)]
            }
        });
        Some((e, h))
    }
}

/// Convex quadratic `E = ½ (x − c)ᵀ A (x − c)` with `A` symmetric positive
/// definite and banded; minimiser `c`.
pub struct Quadratic {
    pub a: SymmetricCsc,
    pub minimiser: Vec<f64>,
}

impl Quadratic {
    /// `A = diag(a)`.
    pub fn diagonal(a: &[f64], minimiser: &[f64]) -> Self {
        Self {
            a: banded_csc(a.len(), 0, |r, _| a[r]),
            minimiser: minimiser.to_vec(),
        }
    }

    /// `n`-dimensional, `A` tridiagonal with `A_ii = 2 + i`, `A_{i,i±1} =
    /// −1` (eigenvalues in about `[1, n + 3]`), `c_i = sin(i + 1)`.
    pub fn tridiagonal(n: usize) -> Self {
        Self {
            a: banded_csc(n, 1, |r, c| if r == c { 2.0 + r as f64 } else { -1.0 }),
            minimiser: (0..n).map(|i| ((i + 1) as f64).sin()).collect(),
        }
    }
}

impl Objective for Quadratic {
    fn dim(&self) -> usize {
        self.a.n
    }
    fn value(&self, x: &[f64]) -> f64 {
        let mut g = vec![0.0; x.len()];
        self.value_gradient(x, &mut g)
    }
    fn value_gradient(&self, x: &[f64], g: &mut [f64]) -> f64 {
        let r: Vec<f64> = x.iter().zip(&self.minimiser).map(|(a, b)| a - b).collect();
        self.a.mul_vec(&r, g);
        0.5 * r.iter().zip(g.iter()).map(|(p, q)| p * q).sum::<f64>()
    }
    fn value_gradient_hessian(
        &self,
        x: &[f64],
        g: &mut [f64],
        _options: HessianOptions,
    ) -> Option<(f64, SymmetricCsc)> {
        Some((self.value_gradient(x, g), self.a.clone()))
    }
}

/// Pseudo-Huber bowl `E = Σ_i √(1 + x_i²) − 1`: convex, minimum 0 at the
/// origin, but its curvature `(1 + x²)^{−3/2}` decays so fast that a full
/// Newton step from `|x| > 1` overshoots to `−x³`.
pub struct PseudoHuber {
    pub n: usize,
}

impl Objective for PseudoHuber {
    fn dim(&self) -> usize {
        self.n
    }
    fn value(&self, x: &[f64]) -> f64 {
        x.iter().map(|v| (1.0 + v * v).sqrt() - 1.0).sum()
    }
    fn value_gradient(&self, x: &[f64], g: &mut [f64]) -> f64 {
        for (gi, v) in g.iter_mut().zip(x) {
            *gi = v / (1.0 + v * v).sqrt();
        }
        self.value(x)
    }
    fn value_gradient_hessian(
        &self,
        x: &[f64],
        g: &mut [f64],
        _options: HessianOptions,
    ) -> Option<(f64, SymmetricCsc)> {
        let e = self.value_gradient(x, g);
        Some((
            e,
            banded_csc(self.n, 0, |r, _| (1.0 + x[r] * x[r]).powf(-1.5)),
        ))
    }
}

/// Wraps an objective so that it is NaN (value and gradient) wherever
/// `region(x)` holds, counting those evaluations.
pub struct WithNanRegion<O> {
    pub inner: O,
    region: fn(&[f64]) -> bool,
    nan_evaluations: AtomicUsize,
}

impl<O: Objective> WithNanRegion<O> {
    pub fn new(inner: O, region: fn(&[f64]) -> bool) -> Self {
        Self {
            inner,
            region,
            nan_evaluations: AtomicUsize::new(0),
        }
    }
    /// Evaluations that fell in the NaN region.
    pub fn nan_evaluations(&self) -> usize {
        self.nan_evaluations.load(Ordering::Relaxed)
    }
    fn hit(&self, x: &[f64]) -> bool {
        let hit = (self.region)(x);
        if hit {
            self.nan_evaluations.fetch_add(1, Ordering::Relaxed);
        }
        hit
    }
}

impl<O: Objective> Objective for WithNanRegion<O> {
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    fn value(&self, x: &[f64]) -> f64 {
        if self.hit(x) {
            return f64::NAN;
        }
        self.inner.value(x)
    }
    fn value_gradient(&self, x: &[f64], g: &mut [f64]) -> f64 {
        if self.hit(x) {
            g.iter_mut().for_each(|v| *v = f64::NAN);
            return f64::NAN;
        }
        self.inner.value_gradient(x, g)
    }
    fn value_gradient_hessian(
        &self,
        x: &[f64],
        g: &mut [f64],
        options: HessianOptions,
    ) -> Option<(f64, SymmetricCsc)> {
        if self.hit(x) {
            g.iter_mut().for_each(|v| *v = f64::NAN);
            let (_, mut h) = self.inner.value_gradient_hessian(x, g, options)?;
            h.values.iter_mut().for_each(|v| *v = f64::NAN);
            g.iter_mut().for_each(|v| *v = f64::NAN);
            return Some((f64::NAN, h));
        }
        self.inner.value_gradient_hessian(x, g, options)
    }
}

/// Harmonic springs `E_s = ½ (|x_a − x_b| − r_s)²` on vertex pairs.
///
/// Gradient `(ℓ − r) u` on `a` (minus on `b`), `u = (x_a − x_b)/ℓ`;
/// Hessian blocks `±K`, `K = u uᵀ + (1 − r/ℓ)(I − u uᵀ)`: indefinite where a
/// spring is compressed (`ℓ < r`).
pub struct Springs {
    pub pairs: Vec<[usize; 2]>,
    pub rest: Vec<f64>,
}

impl Term for Springs {
    fn name(&self) -> &str {
        "test-springs"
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
    fn local(&self, s: usize, x: &[f64], order: Order, g: &mut [f64], h: &mut [f64]) -> f64 {
        let d = [x[0] - x[3], x[1] - x[4], x[2] - x[5]];
        let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let r = self.rest[s];
        let u = d.map(|v| v / len);
        if order >= Order::Gradient {
            for k in 0..3 {
                g[k] += (len - r) * u[k];
                g[3 + k] -= (len - r) * u[k];
            }
        }
        if order == Order::Hessian {
            let t = 1.0 - r / len;
            for i in 0..3 {
                for j in 0..3 {
                    let id = if i == j { 1.0 } else { 0.0 };
                    let k = u[i] * u[j] + t * (id - u[i] * u[j]);
                    h[i * 6 + j] += k;
                    h[(3 + i) * 6 + 3 + j] += k;
                    h[i * 6 + 3 + j] -= k;
                    h[(3 + i) * 6 + j] -= k;
                }
            }
        }
        0.5 * (len - r) * (len - r)
    }
}

/// A frustrated, nonconvex spring network: `n` random points in a cube of
/// side 2, every pair joined (generically rigid in 3D), rest lengths the
/// pair distances times `1 ± 20%`; the start is the reference configuration
/// moved by up to ±0.5 per coordinate. Returns the energy and the start.
pub fn spring_network(n: usize, seed: u64) -> (Energy, Vec<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let reference: Vec<f64> = (0..3 * n).map(|_| rng.gen_range(-1.0..1.0)).collect();
    let mut pairs = Vec::new();
    let mut rest = Vec::new();
    for a in 0..n {
        for b in a + 1..n {
            let l = (0..3)
                .map(|k| (reference[3 * a + k] - reference[3 * b + k]).powi(2))
                .sum::<f64>()
                .sqrt();
            pairs.push([a, b]);
            rest.push(l * (1.0 + rng.gen_range(-0.2..0.2)));
        }
    }
    let start = reference
        .iter()
        .map(|v| v + rng.gen_range(-0.5..0.5))
        .collect();
    (
        Energy::new(n).with_term(1.0, Box::new(Springs { pairs, rest })),
        start,
    )
}

/// Smallest eigenvalue of a (small) sparse symmetric matrix.
pub fn min_eigenvalue(h: &SymmetricCsc) -> f64 {
    let d = h.to_dense();
    let m = nalgebra::DMatrix::from_fn(h.n, h.n, |r, c| d[r][c]);
    nalgebra::SymmetricEigen::new(m).eigenvalues.min()
}

/// `E = 1 + ½ Σ a_i x_i²` (`a_i` from 1 to 100, minimum 1 at the origin)
/// with the exact gradient, whose reported value carries noise: `drift · k`
/// on the `k`-th evaluation (every evaluation reads higher than the one
/// before, like an accumulating error: a run that keeps evaluating drifts
/// uphill) plus `rough · sin(1e7 Σ x_i)` (state-dependent noise that does
/// not accumulate). Both stay below the line searches' round-off
/// allowance `1e-12 |E|` per step for the amplitudes the tests use.
pub struct NoisyQuadratic {
    pub a: Vec<f64>,
    pub drift: f64,
    pub rough: f64,
    calls: AtomicUsize,
}

impl NoisyQuadratic {
    pub fn new(n: usize, drift: f64, rough: f64) -> Self {
        Self {
            a: (0..n)
                .map(|i| 1.0 + 99.0 * i as f64 / (n - 1).max(1) as f64)
                .collect(),
            drift,
            rough,
            calls: AtomicUsize::new(0),
        }
    }
}

impl Objective for NoisyQuadratic {
    fn dim(&self) -> usize {
        self.a.len()
    }
    fn value(&self, x: &[f64]) -> f64 {
        let mut g = vec![0.0; x.len()];
        self.value_gradient(x, &mut g)
    }
    fn value_gradient(&self, x: &[f64], g: &mut [f64]) -> f64 {
        let k = self.calls.fetch_add(1, Ordering::Relaxed) as f64;
        let mut e = 0.0;
        for ((gi, xi), ai) in g.iter_mut().zip(x).zip(&self.a) {
            *gi = ai * xi;
            e += 0.5 * ai * xi * xi;
        }
        let sum: f64 = x.iter().sum();
        1.0 + e + self.drift * k + self.rough * (1e7 * sum).sin()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::energy::testing::check_stencil;

    /// Central-difference check of an objective's gradient and Hessian.
    fn fd_check(obj: &dyn Objective, x: &[f64]) -> (f64, f64) {
        let n = x.len();
        let mut g = vec![0.0; n];
        let (_, h) = obj
            .value_gradient_hessian(x, &mut g, HessianOptions::default())
            .unwrap();
        let (mut eg, mut eh) = (0.0f64, 0.0f64);
        let step = 1e-6;
        for i in 0..n {
            let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
            xp[i] += step;
            xm[i] -= step;
            let (mut gp, mut gm) = (vec![0.0; n], vec![0.0; n]);
            let fp = obj.value_gradient(&xp, &mut gp);
            let fm = obj.value_gradient(&xm, &mut gm);
            eg = eg.max(((fp - fm) / (2.0 * step) - g[i]).abs());
            for j in 0..n {
                eh = eh.max(((gp[j] - gm[j]) / (2.0 * step) - h.get(j, i)).abs());
            }
        }
        (eg, eh)
    }

    #[test]
    fn analytic_derivatives_match_finite_differences() {
        let x: Vec<f64> = (0..10).map(|i| (i as f64 * 0.7).sin()).collect();
        let (eg, eh) = fd_check(&Rosenbrock::new(10), &x);
        assert!(eg < 1e-6 && eh < 1e-5, "rosenbrock {eg} {eh}");
        let (eg, eh) = fd_check(&Quadratic::tridiagonal(6), &x[..6]);
        assert!(eg < 1e-8 && eh < 1e-8, "quadratic {eg} {eh}");
        let (eg, eh) = fd_check(&PseudoHuber { n: 3 }, &x[..3]);
        assert!(eg < 1e-8 && eh < 1e-8, "pseudo-huber {eg} {eh}");
        let (e, x0) = spring_network(6, 3);
        let (eg, eh) = fd_check(&e, &x0);
        assert!(eg < 1e-7 && eh < 1e-7, "springs {eg} {eh}");
        let springs = Springs {
            pairs: vec![[0, 1]],
            rest: vec![1.3],
        };
        let r = check_stencil(&springs, 0, &[0.1, 0.2, -0.3, 0.9, -0.4, 0.5], 1.0, 1e-12);
        assert!(r.gradient_error < 1e-8 && r.hessian_error < 1e-7, "{r:?}");
    }

    #[test]
    fn spring_network_start_is_nonconvex() {
        let (e, x0) = spring_network(10, 7);
        let mut g = vec![0.0; x0.len()];
        let (_, h) = e.value_gradient_hessian(&x0, &mut g, HessianOptions::default());
        assert!(min_eigenvalue(&h) < -1e-2, "λ_min = {}", min_eigenvalue(&h));
    }
}

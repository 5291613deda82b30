//! Linear springs on edges: `E = ½ (r − r₀)²` per spring (paper eq. E_01;
//! the weight `k_l` is applied by the energy sum).
//!
//! Lives here: the two-point kernel with exact gradient and Hessian, and the
//! [`Springs`] term over an edge list with per-edge rest lengths.
//!
//! With `d = x₁ − x₀`, `r = |d|`, `n = d/r`: `∂E/∂x₁ = (r − r₀) n`,
//! `∂²E/∂x₁² = (1 − r₀/r)(I − n nᵀ) + n nᵀ`, and the `x₀` blocks follow by
//! `d → −d`. Domain: `r = 0` (coincident points) gives a non-finite Hessian.

use latcon::energy::{Order, Term, TermRole};

/// Linear springs on `edges` with rest lengths `rest_lengths`.
#[derive(Debug, Clone)]
pub struct Springs {
    edges: Vec<[usize; 2]>,
    rest_lengths: Vec<f64>,
}

impl Springs {
    /// Panics if the two lists differ in length.
    pub fn new(edges: Vec<[usize; 2]>, rest_lengths: Vec<f64>) -> Self {
        assert_eq!(
            edges.len(),
            rest_lengths.len(),
            "one rest length per spring"
        );
        Self {
            edges,
            rest_lengths,
        }
    }
    pub fn edges(&self) -> &[[usize; 2]] {
        &self.edges
    }
    pub fn rest_lengths(&self) -> &[f64] {
        &self.rest_lengths
    }
}

impl Term for Springs {
    fn role(&self) -> TermRole {
        TermRole::Stretching
    }
    fn name(&self) -> &str {
        "springs"
    }
    fn n_stencils(&self) -> usize {
        self.edges.len()
    }
    fn stencil(&self, s: usize) -> &[usize] {
        &self.edges[s]
    }
    fn max_stencil_size(&self) -> usize {
        2
    }
    fn local(
        &self,
        s: usize,
        x: &[f64],
        order: Order,
        gradient: &mut [f64],
        hessian: &mut [f64],
    ) -> f64 {
        spring_kernel(x, self.rest_lengths[s], order, gradient, hessian)
    }
}

/// `E = ½ (|x₁ − x₀| − r₀)²` at local positions `x` (6 values). Adds the
/// gradient (6) and Hessian (36, row major) as `order` asks.
pub fn spring_kernel(
    x: &[f64],
    rest_length: f64,
    order: Order,
    gradient: &mut [f64],
    hessian: &mut [f64],
) -> f64 {
    let d = [x[3] - x[0], x[4] - x[1], x[5] - x[2]];
    let r = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    let stretch = r - rest_length;
    let value = 0.5 * stretch * stretch;
    if order == Order::Value {
        return value;
    }
    let n = [d[0] / r, d[1] / r, d[2] / r];
    for k in 0..3 {
        gradient[k] -= stretch * n[k];
        gradient[3 + k] += stretch * n[k];
    }
    if order != Order::Hessian {
        return value;
    }
    let a = 1.0 - rest_length / r;
    for i in 0..3 {
        for j in 0..3 {
            let delta = if i == j { 1.0 } else { 0.0 };
            let k = a * (delta - n[i] * n[j]) + n[i] * n[j];
            hessian[i * 6 + j] += k;
            hessian[(3 + i) * 6 + 3 + j] += k;
            hessian[i * 6 + 3 + j] -= k;
            hessian[(3 + i) * 6 + j] -= k;
        }
    }
    value
}

#[cfg(test)]
mod tests {
    use super::*;
    use latcon::energy::testing::check_stencil;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn value_at_known_lengths() {
        let x = [0.0, 0.0, 0.0, 3.0, 4.0, 0.0];
        assert_eq!(spring_kernel(&x, 5.0, Order::Value, &mut [], &mut []), 0.0);
        assert!((spring_kernel(&x, 4.0, Order::Value, &mut [], &mut []) - 0.5).abs() < 1e-15);
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for &scale in &[1e-3, 1.0, 1e3] {
            for _ in 0..50 {
                let x: Vec<f64> = (0..6).map(|_| scale * rng.gen_range(-1.0..1.0)).collect();
                let rest = scale * rng.gen_range(0.2..2.0);
                let term = Springs::new(vec![[0, 1]], vec![rest]);
                let r = check_stencil(&term, 0, &x, scale, 1e-10 * scale);
                assert!(r.gradient_error < 1e-7, "{r:?}");
                assert!(r.hessian_error < 1e-6, "{r:?}");
                assert!(r.hessian_asymmetry == 0.0);
            }
        }
    }

    #[test]
    fn at_rest_the_hessian_is_the_axial_projector() {
        let x = [0.1, 0.2, 0.3, 0.1, 1.2, 0.3];
        let mut g = [0.0; 6];
        let mut h = [0.0; 36];
        let e = spring_kernel(&x, 1.0, Order::Hessian, &mut g, &mut h);
        assert!(e.abs() < 1e-30 && g.iter().all(|v| v.abs() < 1e-15));
        // only the y-y entries are non-zero
        for i in 0..6 {
            for j in 0..6 {
                let want = match (i, j) {
                    (1, 1) | (4, 4) => 1.0,
                    (1, 4) | (4, 1) => -1.0,
                    _ => 0.0,
                };
                assert!((h[i * 6 + j] - want).abs() < 1e-15, "({i},{j})");
            }
        }
    }
}

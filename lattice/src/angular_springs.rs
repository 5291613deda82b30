//! Angular springs on straight triplets: `E = ½ (θ − π)²` per triplet
//! (paper eq. E_01, SI eq. EB; the weight `kθ` is applied by the energy sum).
//!
//! Lives here: the triplet kernel with exact gradient and Hessian, and the
//! [`AngularSprings`] term over a triplet list.
//!
//! Numerics (docs/design.md §5): the rest state is exactly straight, `θ = π`, where
//! `acos` has a singular derivative. We write `φ = π − θ = atan2(s, c)` with
//! `s = |u × v|`, `c = −u·v` (`u = x₀ − x₁`, `v = x₂ − x₁`, `x₁` the centre)
//! and treat `F(q, c) = ½ atan2(√q, c)²` as a function of `q = s² = |u×v|²`
//! and `c`. `F` is smooth in `(q, c)` at `q = 0, c > 0`; every derivative is
//! expressed through `g = φ/s` (limit `1/c`), and the one derivative that
//! cancels catastrophically near straight, `∂g/∂q`, switches to its Taylor
//! series in `t = q/c²`. `q` and its gradient are formed from cross products
//! (`∇_u q = 2 v × w`, `∇_v q = 2 w × u`, `w = u × v`), which keeps them
//! accurate to relative round-off even at `φ ~ 1e-8`.
//!
//! Domain: the fully folded state (`u ∥ v`, same direction, `φ = π`) is a
//! cone point of `φ²`; coincident points give a non-finite value.

use latcon::energy::{Order, StencilShare, Term, TermRole};
use latcon::vec3::{cross, dot, norm, scale, sub};

/// Switch to the series for `∂g/∂q` below this `t = q/c²`.
const SERIES_BELOW: f64 = 1e-2;

/// Angular springs on a list of straight triplets `[a, centre, b]`.
#[derive(Debug, Clone)]
pub struct AngularSprings {
    triplets: Vec<[usize; 3]>,
}

impl AngularSprings {
    pub fn new(triplets: Vec<[usize; 3]>) -> Self {
        Self { triplets }
    }
    pub fn triplets(&self) -> &[[usize; 3]] {
        &self.triplets
    }
}

impl Term for AngularSprings {
    fn name(&self) -> &str {
        "angular-springs"
    }
    fn role(&self) -> TermRole {
        TermRole::LatticeBending
    }
    /// A triplet `[i−1, i, i+1]`'s energy belongs to its apex.
    fn vertex_share(&self) -> StencilShare {
        StencilShare::Centre(1)
    }
    fn n_stencils(&self) -> usize {
        self.triplets.len()
    }
    fn stencil(&self, s: usize) -> &[usize] {
        &self.triplets[s]
    }
    fn max_stencil_size(&self) -> usize {
        3
    }
    fn local(
        &self,
        _s: usize,
        x: &[f64],
        order: Order,
        gradient: &mut [f64],
        hessian: &mut [f64],
    ) -> f64 {
        triplet_kernel(x, order, gradient, hessian)
    }
}

/// The angular springs as a registered bending interaction
/// ([`crate::bending`]). Continuum limit (derived in `crate::model`'s and
/// the moduli check's docs: three triplets per point turning by
/// `r0 cos²ψ/r` on a cylinder, `Σ cos⁴ = 9/8`, true area `√3r0²/2` per
/// point): `μ = 3√3kθ/4`, `μ̄ = −√3kθ/2`.
pub fn entry() -> crate::bending::BendingEntry {
    use crate::bending::{BendingEntry, ProbeStencil};
    fn terms(mesh: &latcon::mesh::LatticeMesh) -> Vec<(f64, Box<dyn Term>)> {
        let mut groups: Vec<(f64, Vec<[usize; 3]>)> = Vec::new();
        for (t, &w) in mesh.triplets.iter().zip(&mesh.rest.triplet_stiffness) {
            match groups.iter_mut().find(|(gw, _)| *gw == w) {
                Some((_, g)) => g.push(*t),
                None => groups.push((w, vec![*t])),
            }
        }
        groups
            .into_iter()
            .map(|(w, mut g)| {
                // kept for the run: no doubling slack (issue 10 item 3)
                g.shrink_to_fit();
                (w, Box::new(AngularSprings::new(g)) as Box<dyn Term>)
            })
            .collect()
    }
    fn probe_stencils(mesh: &latcon::mesh::LatticeMesh) -> Vec<ProbeStencil> {
        mesh.rest
            .triplet_reference
            .iter()
            .zip(&mesh.rest.triplet_stiffness)
            .map(|(t, &weight)| ProbeStencil {
                reference: t.to_vec(),
                weight,
            })
            .collect()
    }
    BendingEntry {
        name: "angular",
        term_name: "angular-springs",
        terms,
        probe_stencils,
        kernel: |x| triplet_kernel(x, Order::Value, &mut [], &mut []),
        continuum_limit: [0.75 * latcon::SQRT3, -0.5 * latcon::SQRT3],
    }
}

/// Bend angle `φ = π − θ ∈ [0, π]` of the triplet `x₀, x₁ (centre), x₂`.
pub fn bend_angle(x0: [f64; 3], x1: [f64; 3], x2: [f64; 3]) -> f64 {
    let u = sub(x0, x1);
    let v = sub(x2, x1);
    norm(cross(u, v)).atan2(-dot(u, v))
}

/// `E = ½ φ²` of one triplet at local positions `x` (9 values:
/// `x₀, x₁ = centre, x₂`). Adds `∂E/∂x` into `gradient` (9) and `∂²E/∂x²`
/// into `hessian` (81, row major) as `order` asks. Returns `E`.
pub fn triplet_kernel(x: &[f64], order: Order, gradient: &mut [f64], hessian: &mut [f64]) -> f64 {
    let x0 = [x[0], x[1], x[2]];
    let x1 = [x[3], x[4], x[5]];
    let x2 = [x[6], x[7], x[8]];
    let u = sub(x0, x1);
    let v = sub(x2, x1);
    let w = cross(u, v);
    let q = dot(w, w);
    let s = q.sqrt();
    let c = -dot(u, v);
    let phi = s.atan2(c);
    let value = 0.5 * phi * phi;
    if order == Order::Value {
        return value;
    }
    let rho2 = q + c * c;
    // g = φ / s, smooth in (q, c) for c > 0
    let g = if s > 0.0 { phi / s } else { 1.0 / c };
    let f_q = g * c / (2.0 * rho2);
    let f_c = -q * g / rho2;

    // gradients of q and c with respect to u and v
    let gq_u = scale(cross(v, w), 2.0);
    let gq_v = scale(cross(w, u), 2.0);
    let gc_u = scale(v, -1.0);
    let gc_v = scale(u, -1.0);
    let mut grad_uv = [0.0; 6];
    for d in 0..3 {
        grad_uv[d] = f_q * gq_u[d] + f_c * gc_u[d];
        grad_uv[3 + d] = f_q * gq_v[d] + f_c * gc_v[d];
    }
    for d in 0..3 {
        gradient[d] += grad_uv[d];
        gradient[6 + d] += grad_uv[3 + d];
        gradient[3 + d] -= grad_uv[d] + grad_uv[3 + d];
    }
    if order != Order::Hessian {
        return value;
    }

    let t = if c > 0.0 { q / (c * c) } else { f64::INFINITY };
    let g_q = if t < SERIES_BELOW {
        // g_q = c⁻³ Σ_{n≥1} (−1)ⁿ n tⁿ⁻¹ / (2n + 1)
        let mut sum = 0.0;
        let mut tp = 1.0;
        for n in 1..=10 {
            let sign = if n % 2 == 1 { -1.0 } else { 1.0 };
            sum += sign * n as f64 * tp / (2 * n + 1) as f64;
            tp *= t;
        }
        sum / (c * c * c)
    } else {
        (c / rho2 - g) / (2.0 * q)
    };
    let f_qq = g_q * c / (2.0 * rho2) - g * c / (2.0 * rho2 * rho2);
    let f_qc = (g - c / rho2) / (2.0 * rho2) - g * c * c / (rho2 * rho2);
    let f_cc = (q + 2.0 * c * q * g) / (rho2 * rho2);

    // 6×6 Hessian in (u, v)
    let gq = [gq_u[0], gq_u[1], gq_u[2], gq_v[0], gq_v[1], gq_v[2]];
    let gc = [gc_u[0], gc_u[1], gc_u[2], gc_v[0], gc_v[1], gc_v[2]];
    let mut h = [[0.0; 6]; 6];
    for i in 0..6 {
        for j in 0..6 {
            h[i][j] = f_qq * gq[i] * gq[j]
                + f_qc * (gq[i] * gc[j] + gc[i] * gq[j])
                + f_cc * gc[i] * gc[j];
        }
    }
    // + F_q ∇²q
    let uu = dot(u, u);
    let vv = dot(v, v);
    let uv = dot(u, v);
    for i in 0..3 {
        for j in 0..3 {
            let delta = if i == j { 1.0 } else { 0.0 };
            let q_uu = 2.0 * (vv * delta - v[i] * v[j]);
            let q_vv = 2.0 * (uu * delta - u[i] * u[j]);
            // ∂²q/∂u_i∂v_j
            let q_uv = 2.0 * (2.0 * u[i] * v[j] - v[i] * u[j] - uv * delta);
            h[i][j] += f_q * q_uu;
            h[3 + i][3 + j] += f_q * q_vv;
            h[i][3 + j] += f_q * q_uv + f_c * (-delta);
            h[3 + j][i] += f_q * q_uv + f_c * (-delta);
        }
    }
    // map (u, v) → (x₀, x₁, x₂): x₀ ↦ (1, 0), x₁ ↦ (−1, −1), x₂ ↦ (0, 1)
    const B: [[f64; 2]; 3] = [[1.0, 0.0], [-1.0, -1.0], [0.0, 1.0]];
    for a in 0..3 {
        for b in 0..3 {
            for i in 0..3 {
                for j in 0..3 {
                    let mut acc = 0.0;
                    for p in 0..2 {
                        for r in 0..2 {
                            let coef = B[a][p] * B[b][r];
                            if coef != 0.0 {
                                acc += coef * h[3 * p + i][3 * r + j];
                            }
                        }
                    }
                    hessian[(3 * a + i) * 9 + 3 * b + j] += acc;
                }
            }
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

    fn random_rotation(rng: &mut ChaCha8Rng) -> [[f64; 3]; 3] {
        // QR of a random matrix via Gram–Schmidt
        let mut cols: Vec<[f64; 3]> = (0..3)
            .map(|_| {
                [
                    rng.gen_range(-1.0..1.0),
                    rng.gen_range(-1.0..1.0),
                    rng.gen_range(-1.0..1.0),
                ]
            })
            .collect();
        for i in 0..3 {
            for j in 0..i {
                let d = dot(cols[i], cols[j]);
                cols[i] = sub(cols[i], scale(cols[j], d));
            }
            let n = norm(cols[i]);
            cols[i] = scale(cols[i], 1.0 / n);
        }
        [cols[0], cols[1], cols[2]]
    }

    fn rotate(r: &[[f64; 3]; 3], p: [f64; 3]) -> [f64; 3] {
        [
            r[0][0] * p[0] + r[1][0] * p[1] + r[2][0] * p[2],
            r[0][1] * p[0] + r[1][1] * p[1] + r[2][1] * p[2],
            r[0][2] * p[0] + r[1][2] * p[1] + r[2][2] * p[2],
        ]
    }

    /// A triplet with arms of lengths `la`, `lb`, bent by `phi` from straight,
    /// randomly rotated and translated.
    fn bent_triplet(phi: f64, la: f64, lb: f64, rng: &mut ChaCha8Rng) -> Vec<f64> {
        let r = random_rotation(rng);
        let t = [
            rng.gen_range(-2.0..2.0),
            rng.gen_range(-2.0..2.0),
            rng.gen_range(-2.0..2.0),
        ];
        let x0 = [-la, 0.0, 0.0];
        let x1 = [0.0, 0.0, 0.0];
        let x2 = [lb * phi.cos(), lb * phi.sin(), 0.0];
        let mut out = Vec::new();
        for p in [x0, x1, x2] {
            let q = rotate(&r, p);
            out.extend_from_slice(&[q[0] + t[0], q[1] + t[1], q[2] + t[2]]);
        }
        out
    }

    fn value(x: &[f64]) -> f64 {
        triplet_kernel(x, Order::Value, &mut [], &mut [])
    }

    #[test]
    fn value_is_half_bend_angle_squared() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for &phi in &[0.0, 1e-8, 1e-6, 1e-3, 0.3, 1.0, 2.5] {
            let x = bent_triplet(phi, 0.7, 1.3, &mut rng);
            // the angle is recovered to absolute round-off of the inputs
            // (an acos-based angle would be off by ~1e-8 near straight)
            let e = value(&x);
            let measured = (2.0 * e).sqrt();
            assert!((measured - phi).abs() < 1e-14, "phi = {phi}: {measured}");
        }
    }

    #[test]
    fn derivatives_match_finite_differences_near_and_far_from_straight() {
        let term = AngularSprings::new(vec![[0, 1, 2]]);
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for &phi in &[0.0, 1e-6, 1e-3, 1e-1, 1.0, 2.0] {
            for _ in 0..5 {
                let x = bent_triplet(
                    phi,
                    rng.gen_range(0.5..1.5),
                    rng.gen_range(0.5..1.5),
                    &mut rng,
                );
                // floor 1e-6: the gradient vanishes at straight, compare absolutely there
                let r = check_stencil(&term, 0, &x, 1.0, 1e-6);
                assert!(r.gradient_error < 1e-6, "phi = {phi}: gradient {r:?}");
                assert!(r.hessian_error < 1e-6, "phi = {phi}: hessian {r:?}");
                assert!(r.hessian_asymmetry < 1e-12 * (1.0 + r.hessian_norm));
            }
        }
    }

    #[test]
    fn exactly_straight_has_zero_gradient_and_the_chain_hessian() {
        // u = (−1,0,0), v = (1,0,0): E ≈ ½ φ², φ ≈ transverse offset of x₂
        let x = [-1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0];
        let mut g = [0.0; 9];
        let mut h = [0.0; 81];
        let e = triplet_kernel(&x, Order::Hessian, &mut g, &mut h);
        assert_eq!(e, 0.0);
        assert!(g.iter().all(|v| v.abs() < 1e-15));
        assert!(h.iter().all(|v| v.is_finite()));
        // ∂²E/∂(x₂_y)² = 1 (moving the end by δ bends by δ); the centre
        // entry is 4 (moving the centre by δ bends by 2δ); ends couple by +1
        assert!((h[7 * 9 + 7] - 1.0).abs() < 1e-14);
        assert!((h[4 * 9 + 4] - 4.0).abs() < 1e-14);
        assert!((h[9 + 7] - 1.0).abs() < 1e-14);
        assert!((h[9 + 4] + 2.0).abs() < 1e-14);
        // no stiffness along the line at straight (springs carry that)
        assert!(h[0].abs() < 1e-15 && h[6 * 9 + 6].abs() < 1e-15);
    }

    #[test]
    fn random_triplets() {
        let term = AngularSprings::new(vec![[0, 1, 2]]);
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for _ in 0..200 {
            let x: Vec<f64> = (0..9).map(|_| rng.gen_range(-1.0..1.0)).collect();
            if bend_angle([x[0], x[1], x[2]], [x[3], x[4], x[5]], [x[6], x[7], x[8]]) > 3.0 {
                continue; // near the folded cone point
            }
            let r = check_stencil(&term, 0, &x, 1.0, 1e-8);
            assert!(r.gradient_error < 1e-6, "{r:?} at {x:?}");
            assert!(r.hessian_error < 1e-5, "{r:?} at {x:?}");
        }
    }

    #[test]
    fn series_and_closed_form_agree_at_the_switch() {
        // evaluate the Hessian on both sides of t = SERIES_BELOW
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let phi_switch = SERIES_BELOW.sqrt().atan();
        let xa = bent_triplet(phi_switch * (1.0 - 1e-9), 1.0, 1.0, &mut rng);
        let mut ha = [0.0; 81];
        let mut g = [0.0; 9];
        triplet_kernel(&xa, Order::Hessian, &mut g, &mut ha);
        // same geometry slightly on the other side
        let mut rng2 = ChaCha8Rng::seed_from_u64(3);
        let xb = bent_triplet(phi_switch * (1.0 + 1e-9), 1.0, 1.0, &mut rng2);
        let mut hb = [0.0; 81];
        triplet_kernel(&xb, Order::Hessian, &mut g, &mut hb);
        let scale = ha.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        for k in 0..81 {
            assert!(
                (ha[k] - hb[k]).abs() < 1e-7 * scale,
                "entry {k}: {} vs {}",
                ha[k],
                hb[k]
            );
        }
    }
}

//! Wunderlich's energy with `η′ ≠ 0` against an independent 2-D quadrature
//! of `(D/2) ∫∫ κ₁² dA` over an explicitly built developable surface (issue
//! 25 item 6).
//!
//! The curve `r(u) = (ρ cos u, ρ sin u, b sin 2u + c cos u)`,
//! `ρ = 1 + a cos 2u + e cos u` (`a = 0.02`, `b = 0.1`, `c = 0.3`,
//! `e = 0.1`; length ≈ 6.50, no rigid symmetry that reverses its direction)
//! has Frenet curvature `κ ∈ [0.75, 1.25]`, torsion `τ ∈ [−0.65, 0.67]`
//! changing sign four times, `|τ/κ| ≤ 0.89` (so the corrected density is on
//! its bending branch and `η` is not regularised anywhere) and, at width
//! `w = 0.8`, `|w η′/2| ≤ 0.69` (below the width factor's cap 0.9; both
//! bounds asserted): Wunderlich's functional itself, with `η′` far from 0.
//!
//! Reference (nothing of the crate is called): the rectifying developable
//! `X(u, v) = r + v (b̂ + (τ/κ) t̂)`, `|v| ≤ w/2`, its rulings the Darboux
//! direction `τ t̂ + κ b̂` scaled so that `v` is the distance across the
//! flattened strip, with `t̂, b̂, κ, τ` from `r′, r″, r‴` in the curve's own
//! parameter `u`. The partial derivatives `X_u, X_v, X_uu, X_uv, X_vv` are
//! taken by hyper-dual numbers through that construction (exact to
//! round-off), then the first and second fundamental forms, `H`, `K`, the
//! principal curvature of larger magnitude `κ₁ = H ± √(H² − K)` and
//! `dA = √(EG − F²) du dv`; the integral is the trapezoidal rule in the
//! periodic `u` and Gauss–Legendre in `v`, both converged to ~1e-13 (checked
//! below by doubling). `K ≈ 0` is asserted: the surface is developable, so
//! the ruling is right.
//!
//! The crate's side: `N` nodes at equal arclength on the same curve, each
//! edge's director the binormal at its arclength midpoint, a closed
//! orientable ribbon; its discrete energy converges as `N⁻²` (measured),
//! and two Richardson steps over `N = 1000, 2000, 4000` give the limit.
//!
//! Measured: quadrature 1.374912222745954, the crate's limit agrees to
//! 2e-15 relative (the tolerance is 1e-6).
//!
//! Wrong models this fails on (each shown failing once by hand on
//! `terms.rs`, then restored): the width factor dropped (`F ≡ 1`, i.e.
//! `η′` dropped from the density: the corrected Sadowsky energy, 4.7 %
//! low; also asserted below as a built-in mutant); `F(w η′)` for
//! `F(w η′/2)` (the width taken for the half-width, or `η′` differenced
//! over `ℓ` for `2ℓ`: 78 % high, the doubled slope reaching the cap); `η′`
//! by the one-sided difference `(η_{i+1} − η_i)/ℓ` (first order: measured
//! order 1.1, not 2; on a curve with a direction-reversing symmetry its
//! `O(ℓ)` error cancels, which is why this curve has none).

use latcon_ribbon::{Closure, Penalties, RibbonEnergy, RibbonModel, RibbonSpec};
use num_dual::{DualNum, HyperDual64 as H};
use std::f64::consts::{FRAC_PI_2, PI};

const A: f64 = 0.02;
const B: f64 = 0.1;
const C: f64 = 0.3;
const E: f64 = 0.1;
const WIDTH: f64 = 0.8;
const STIFFNESS: f64 = 0.37;

/// Each coordinate of `r` as a sum of `amplitude · cos(k u + phase)`.
fn fourier() -> [Vec<(f64, f64, f64)>; 3] {
    [
        vec![
            (1.0 + A / 2.0, 1.0, 0.0),
            (A / 2.0, 3.0, 0.0),
            (E / 2.0, 0.0, 0.0),
            (E / 2.0, 2.0, 0.0),
        ],
        vec![
            (1.0 - A / 2.0, 1.0, -FRAC_PI_2),
            (A / 2.0, 3.0, -FRAC_PI_2),
            (E / 2.0, 2.0, -FRAC_PI_2),
        ],
        vec![(B, 2.0, -FRAC_PI_2), (C, 1.0, 0.0)],
    ]
}

/// The `m`-th derivative of `r` at `u`.
fn derivative(m: i32, u: H) -> [H; 3] {
    fourier().map(|terms| {
        terms
            .iter()
            .map(|&(amp, k, phase)| {
                (u * k + phase + m as f64 * FRAC_PI_2).cos() * (amp * k.powi(m))
            })
            .fold(H::from(0.0), |acc, t| acc + t)
    })
}

fn cross(a: [H; 3], b: [H; 3]) -> [H; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: [H; 3], b: [H; 3]) -> H {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn scale(a: [H; 3], s: H) -> [H; 3] {
    a.map(|c| c * s)
}

/// Frenet `t̂, b̂` and `η = τ/κ` at `u`, from `r′, r″, r‴`:
/// `κ = |r′ × r″|/|r′|³`, `τ = (r′ × r″)·r‴/|r′ × r″|²`.
fn frenet(u: H) -> ([H; 3], [H; 3], H) {
    let (r1, r2, r3) = (derivative(1, u), derivative(2, u), derivative(3, u));
    let c = cross(r1, r2);
    let speed = dot(r1, r1).sqrt();
    let area = dot(c, c).sqrt();
    let kappa = area / (speed * speed * speed);
    let tau = dot(c, r3) / (area * area);
    (
        scale(r1, speed.recip()),
        scale(c, area.recip()),
        tau / kappa,
    )
}

/// The rectifying developable `X(u, v) = r + v (b̂ + η t̂)`.
fn surface(u: H, v: H) -> [H; 3] {
    let r = derivative(0, u);
    let (t, b, eta) = frenet(u);
    std::array::from_fn(|c| r[c] + v * (b[c] + eta * t[c]))
}

/// `κ₁² √(EG − F²)` and `K/κ₁²` at `(u, v)`, from the embedding alone.
fn integrand(u: f64, v: f64) -> (f64, f64) {
    let mixed = surface(H::new(u, 1.0, 0.0, 0.0), H::new(v, 0.0, 1.0, 0.0));
    let uu = surface(H::new(u, 1.0, 1.0, 0.0), H::from(v));
    let vv = surface(H::from(u), H::new(v, 1.0, 1.0, 0.0));
    let xu = mixed.map(|c| c.eps1);
    let xv = mixed.map(|c| c.eps2);
    let xuv = mixed.map(|c| c.eps1eps2);
    let xuu = uu.map(|c| c.eps1eps2);
    let xvv = vv.map(|c| c.eps1eps2);
    let d = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let n = [
        xu[1] * xv[2] - xu[2] * xv[1],
        xu[2] * xv[0] - xu[0] * xv[2],
        xu[0] * xv[1] - xu[1] * xv[0],
    ];
    let jac = d(n, n).sqrt();
    let n = n.map(|c| c / jac);
    let (e, f, g) = (d(xu, xu), d(xu, xv), d(xv, xv));
    let (l, m, nn) = (d(xuu, n), d(xuv, n), d(xvv, n));
    let det = e * g - f * f;
    let mean = (e * nn - 2.0 * f * m + g * l) / (2.0 * det);
    let gauss = (l * nn - m * m) / det;
    let root = (mean * mean - gauss).max(0.0).sqrt();
    let k1 = if mean >= 0.0 {
        mean + root
    } else {
        mean - root
    };
    (k1 * k1 * jac, gauss / (k1 * k1))
}

/// Gauss–Legendre nodes and weights on `[−1, 1]` (Newton on `P_n`).
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (1..=n)
        .map(|i| {
            let mut x = (PI * (i as f64 - 0.25) / (n as f64 + 0.5)).cos();
            let mut dp = 0.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let step = p1 / dp;
                x -= step;
                if step.abs() < 1e-16 {
                    break;
                }
            }
            (x, 2.0 / ((1.0 - x * x) * dp * dp))
        })
        .collect()
}

/// `(D/2) ∫₀^{2π} ∫_{−w/2}^{w/2} κ₁² dA` and the largest `|K|/κ₁²`.
fn reference_energy(m: usize, n: usize) -> (f64, f64) {
    let rule = gauss_legendre(n);
    let (mut sum, mut worst) = (0.0, 0.0f64);
    for i in 0..m {
        let u = 2.0 * PI * i as f64 / m as f64;
        for &(x, wt) in &rule {
            let (value, k_ratio) = integrand(u, 0.5 * WIDTH * x);
            sum += wt * value;
            worst = worst.max(k_ratio.abs());
        }
    }
    let du = 2.0 * PI / m as f64;
    (0.5 * STIFFNESS * sum * du * 0.5 * WIDTH, worst)
}

/// The largest `|η| = |τ/κ|` and `|w η′/2|` (`η′ = (dη/du)/|r′|`) on `m`
/// points.
fn ruling_bounds(m: usize) -> (f64, f64) {
    (0..m).fold((0.0f64, 0.0f64), |(e, x), i| {
        let u = 2.0 * PI * i as f64 / m as f64;
        let (_, _, eta) = frenet(H::new(u, 1.0, 0.0, 0.0));
        let slope = 0.5 * WIDTH * eta.eps1 / speed(u);
        (e.max(eta.re.abs()), x.max(slope.abs()))
    })
}

/// `|r′(u)|`.
fn speed(u: f64) -> f64 {
    let r1 = derivative(1, H::from(u)).map(|c| c.re);
    (r1[0] * r1[0] + r1[1] * r1[1] + r1[2] * r1[2]).sqrt()
}

/// Arclength `s(u)` by 10-point Gauss–Legendre on 2048 panels, inverted by
/// Newton.
struct Arclength {
    rule: Vec<(f64, f64)>,
    panel: f64,
    cumulative: Vec<f64>,
}

impl Arclength {
    fn new() -> Self {
        let rule = gauss_legendre(10);
        let panels = 2048;
        let panel = 2.0 * PI / panels as f64;
        let mut cumulative = vec![0.0];
        for j in 0..panels {
            let s = *cumulative.last().unwrap();
            cumulative.push(s + Self::integral(&rule, j as f64 * panel, panel));
        }
        Self {
            rule,
            panel,
            cumulative,
        }
    }

    fn integral(rule: &[(f64, f64)], from: f64, width: f64) -> f64 {
        rule.iter()
            .map(|&(x, w)| w * speed(from + 0.5 * width * (x + 1.0)))
            .sum::<f64>()
            * 0.5
            * width
    }

    fn total(&self) -> f64 {
        *self.cumulative.last().unwrap()
    }

    fn s(&self, u: f64) -> f64 {
        let j = ((u / self.panel) as usize).min(self.cumulative.len() - 2);
        let from = j as f64 * self.panel;
        self.cumulative[j] + Self::integral(&self.rule, from, u - from)
    }

    fn parameter(&self, s: f64) -> f64 {
        let mut u = 2.0 * PI * s / self.total();
        for _ in 0..50 {
            let step = (self.s(u) - s) / speed(u);
            u -= step;
            if step.abs() < 1e-15 {
                break;
            }
        }
        u
    }
}

/// The crate's Wunderlich and Sadowsky energies of the curve at `nodes`
/// equally spaced nodes (binormal directors at the edge midpoints).
fn crate_energies(arc: &Arclength, nodes: usize) -> (f64, f64) {
    let length = arc.total();
    let h = length / nodes as f64;
    let mut x = Vec::with_capacity(6 * nodes);
    for i in 0..nodes {
        let r = derivative(0, H::from(arc.parameter(i as f64 * h)));
        x.extend(r.map(|c| c.re));
    }
    for j in 0..nodes {
        let (_, b, _) = frenet(H::from(arc.parameter((j as f64 + 0.5) * h)));
        x.extend(b.map(|c| c.re));
    }
    let energy = |energy| {
        let model = RibbonModel::new(RibbonSpec {
            energy,
            nodes,
            length,
            width: WIDTH,
            bending_stiffness: STIFFNESS,
            closure: Closure::Orientable,
            penalties: Penalties::default(),
            ruling_switch: 1.0,
        })
        .unwrap();
        model.bending_energy(&x)
    };
    (
        energy(RibbonEnergy::Wunderlich),
        energy(RibbonEnergy::Sadowsky),
    )
}

#[test]
fn wunderlich_energy_equals_the_quadrature_over_its_developable_surface() {
    let (reference, worst_k) = reference_energy(1024, 24);
    let (finer, _) = reference_energy(2048, 32);
    assert!(
        (reference - finer).abs() < 1e-12 * finer,
        "quadrature not converged: {reference} vs {finer}"
    );
    assert!(worst_k < 1e-9, "K/κ₁² = {worst_k}: not developable");
    let (eta, slope) = ruling_bounds(4096);
    assert!(
        eta < 0.9 && slope < 0.7 && slope > 0.5,
        "|η| ≤ {eta}, |w η′/2| ≤ {slope}: not the unregularised functional with η′ ≠ 0"
    );

    let arc = Arclength::new();
    let levels: Vec<(f64, f64)> = [1000, 2000, 4000]
        .into_iter()
        .map(|n| crate_energies(&arc, n))
        .collect();
    let w: Vec<f64> = levels.iter().map(|l| l.0).collect();
    // measured order of the discretisation: 2
    let order = ((w[0] - w[1]) / (w[1] - w[2])).log2();
    assert!((order - 2.0).abs() < 0.05, "order {order}: {w:?}");
    let r1 = [(4.0 * w[1] - w[0]) / 3.0, (4.0 * w[2] - w[1]) / 3.0];
    let limit = (16.0 * r1[1] - r1[0]) / 15.0;
    let err = (limit - reference).abs() / reference;
    eprintln!(
        "reference {reference:.15}, crate {w:?} → {limit:.15}, relative {err:.2e}; \
         Sadowsky {:.15}",
        levels[2].1
    );
    assert!(
        err < 1e-6,
        "Wunderlich {limit} vs quadrature {reference}: {err:.2e}"
    );

    // the η′-dropped model (F ≡ 1) is the corrected Sadowsky energy: it
    // misses the quadrature by far more than the tolerance
    let s = levels[2].1;
    assert!(
        (s - reference).abs() / reference > 1e-2,
        "Sadowsky {s} is as close as Wunderlich: the test cannot see η′"
    );
}

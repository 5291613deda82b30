//! Mesh convergence of the Möbius band: observed order and Richardson
//! extrapolation (deliverable 4; SI "Model validation", Fig. convergence).
//!
//! Lives here: [`observed_order`] and [`richardson`] (pure, on three or
//! two resolutions), [`Sequence`] (one quantity against `N_l` with its
//! order, limit and error estimates), and [`study`] (the convergence sweep's
//! rows → per-`k` tables of `Ψ, Ψ_s, Ψ_b, Ψ_s/Ψ` and the centreline
//! functionals `max κ`, `∫κ² ds`, `max |τ|`, `∫τ² ds`, plus the
//! centreline's distance to the finest shape).
//!
//! Model: `f(h) = f* + C hᵖ` with `h = 1/N_l` (at fixed `a`, `h ∝ r0`).
//! With three resolutions `h1 > h2 > h3` the order solves
//! `(f1 − f2)/(f2 − f3) = (h1ᵖ − h2ᵖ)/(h2ᵖ − h3ᵖ)` (bisection; the right
//! side increases with `p`), which for a constant ratio `r = h1/h2 = h2/h3`
//! is the textbook `p = ln((f1 − f2)/(f2 − f3))/ln r`. The limit is
//! `f* = f3 − (f2 − f3) h3ᵖ/(h2ᵖ − h3ᵖ)`. Differences that change sign
//! (oscillating convergence) or shrink too slowly give no order — reported,
//! never forced. The study's meshes keep the realised `a` fixed
//! (`m = 8, 16, 24, 32, 40` at `a = 4π` all have `N_l/m = 87/8`), which
//! [`study`] verifies: Richardson is meaningless if `a` changes with `m`.

use serde::{Deserialize, Serialize};

use super::cases::CaseRow;
use super::pairs;
use crate::StudyError;

/// Largest order the solver looks for.
pub const MAX_ORDER: f64 = 20.0;

/// Observed order `p` from values `f` at `h` (coarse to fine, `h`
/// strictly decreasing and positive).
///
/// # Errors
/// Why there is none ([`StudyError::Oscillating`], [`StudyError::SameValue`],
/// [`StudyError::NotShrinking`] …) when the differences change sign, vanish,
/// or do not shrink (`p ≤ 0`), or the order exceeds [`MAX_ORDER`].
pub fn observed_order(h: [f64; 3], f: [f64; 3]) -> Result<f64, StudyError> {
    let [h1, h2, h3] = h;
    if !(h1 > h2 && h2 > h3 && h3 > 0.0) {
        return Err(StudyError::NotRefining);
    }
    if !f.iter().all(|v| v.is_finite()) {
        return Err(StudyError::NonFiniteValue);
    }
    let (d1, d2) = (f[0] - f[1], f[1] - f[2]);
    if d1 == 0.0 || d2 == 0.0 {
        return Err(StudyError::SameValue);
    }
    let rho = d1 / d2;
    if rho < 0.0 {
        return Err(StudyError::Oscillating { d1, d2 });
    }
    let g = |p: f64| (h1.powf(p) - h2.powf(p)) / (h2.powf(p) - h3.powf(p));
    let g0 = (h1 / h2).ln() / (h2 / h3).ln();
    if rho <= g0 {
        return Err(StudyError::NotShrinking { d1, d2 });
    }
    if rho >= g(MAX_ORDER) {
        return Err(StudyError::OrderTooHigh);
    }
    let (mut lo, mut hi) = (1e-9, MAX_ORDER);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid) < rho {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// Richardson limit from the two finest resolutions and order `p`.
pub fn richardson(h: [f64; 2], f: [f64; 2], p: f64) -> f64 {
    let (a, b) = (h[0].powf(p), h[1].powf(p));
    f[1] - (f[0] - f[1]) * b / (a - b)
}

/// One quantity against resolution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sequence {
    pub quantity: String,
    pub n_l: Vec<usize>,
    pub values: Vec<f64>,
    /// Order from the three finest resolutions.
    pub order: Option<f64>,
    /// Why there is no order, or notes on it.
    pub note: String,
    /// Order from every consecutive triple (coarse to fine).
    pub orders: Vec<Option<f64>>,
    /// Richardson limit from the two finest and `order`.
    pub limit: Option<f64>,
    /// `|f − f*|/|f*|` per resolution (when there is a limit).
    pub error_estimates: Vec<Option<f64>>,
    /// `|f_n − f_{n−1}|/|f_n|` between the two finest resolutions.
    pub last_relative_change: Option<f64>,
    /// How well the limit itself is known: `|f* − f*'|/|f*|` with `f*'` the
    /// Richardson limit one level coarser (order and limit from the triple
    /// and pair ending at the second finest resolution); needs four.
    #[serde(default)]
    pub limit_uncertainty: Option<f64>,
}

/// Order, limit and error estimates of `values` at `n_l` (increasing).
pub fn sequence(quantity: &str, n_l: &[usize], values: &[f64]) -> Sequence {
    let h: Vec<f64> = n_l.iter().map(|&n| 1.0 / n as f64).collect();
    let n = values.len();
    let orders: Vec<Option<f64>> = (0..n.saturating_sub(2))
        .map(|i| {
            observed_order(
                [h[i], h[i + 1], h[i + 2]],
                [values[i], values[i + 1], values[i + 2]],
            )
            .ok()
        })
        .collect();
    let (order, note) = if n >= 3 {
        match observed_order(
            [h[n - 3], h[n - 2], h[n - 1]],
            [values[n - 3], values[n - 2], values[n - 1]],
        ) {
            Ok(p) => (Some(p), String::new()),
            Err(e) => (None, e.to_string()),
        }
    } else {
        (None, format!("{n} resolution(s): an order needs three"))
    };
    let limit = order.map(|p| richardson([h[n - 2], h[n - 1]], [values[n - 2], values[n - 1]], p));
    let error_estimates = values
        .iter()
        .map(|v| limit.map(|l| ((v - l) / l).abs()))
        .collect();
    let last_relative_change =
        (n >= 2).then(|| ((values[n - 1] - values[n - 2]) / values[n - 1]).abs());
    let coarser_limit = (n >= 4)
        .then(|| orders[n - 4])
        .flatten()
        .map(|p| richardson([h[n - 3], h[n - 2]], [values[n - 3], values[n - 2]], p));
    let limit_uncertainty = match (limit, coarser_limit) {
        (Some(l), Some(c)) => Some(((l - c) / l).abs()),
        _ => None,
    };
    Sequence {
        quantity: quantity.to_string(),
        n_l: n_l.to_vec(),
        values: values.to_vec(),
        order,
        note,
        orders,
        limit,
        error_estimates,
        last_relative_change,
        limit_uncertainty,
    }
}

/// One resolution of the convergence study at one `k`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Level {
    pub m: usize,
    pub n_l: usize,
    pub a: f64,
    pub id: String,
    pub usable: bool,
    pub why_not: Option<String>,
    pub psi: f64,
    pub psi_s: f64,
    pub psi_b: f64,
    pub kappa_max: f64,
    pub kappa_l2: f64,
    pub tau_max: f64,
    pub tau_l2: f64,
    /// RMS distance (units of `w`) of the centreline to the finest one,
    /// after the best cyclic shift, direction and proper rigid motion.
    pub centreline_distance: Option<f64>,
    pub iterations: usize,
    pub wall_time: f64,
}

/// Everything at one `k`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AtK {
    pub k: f64,
    pub levels: Vec<Level>,
    /// Over the usable levels: `psi`, `psi_s`, `psi_b`, `psi_s_fraction`,
    /// `kappa_max`, `kappa_l2`, `tau_max`, `tau_l2`.
    pub sequences: Vec<Sequence>,
    pub notes: Vec<String>,
    /// Centreline distances between usable levels whose `N_l` divide.
    pub distances: Vec<PairDistance>,
}

/// RMS distance between the centrelines of two resolutions (the finer one
/// sampled at the coarser one's points), after the best cyclic shift,
/// direction and proper rigid motion; units of `w`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PairDistance {
    pub n_l_a: usize,
    pub n_l_b: usize,
    pub rms: f64,
}

impl AtK {
    pub fn sequence(&self, quantity: &str) -> Option<&Sequence> {
        self.sequences.iter().find(|s| s.quantity == quantity)
    }

    /// The usable level with `N_l` nearest to `n_l`.
    pub fn level_near(&self, n_l: usize) -> Option<&Level> {
        self.levels
            .iter()
            .filter(|l| l.usable)
            .min_by_key(|l| l.n_l.abs_diff(n_l))
    }
}

/// The mesh-convergence study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConvergenceStudy {
    pub a_pi: u32,
    pub per_k: Vec<AtK>,
    /// Largest relative spread of the realised `a` over the resolutions.
    pub a_spread: f64,
}

impl ConvergenceStudy {
    pub fn at(&self, k: f64) -> Option<&AtK> {
        self.per_k.iter().find(|c| c.k == k)
    }
}

fn l2(values: &[f64], spacing: f64) -> f64 {
    values.iter().map(|v| v * v).sum::<f64>() * spacing
}

/// Builds the study from the convergence sweep's rows (one start, one
/// model, one `a`, several `k` and `m`).
pub fn study(rows: &[&CaseRow], a_pi: u32) -> ConvergenceStudy {
    let mut ks: Vec<f64> = rows.iter().map(|r| r.k).collect();
    ks.sort_by(f64::total_cmp);
    ks.dedup();
    let mut per_k = Vec::new();
    let mut a_values = Vec::new();
    for k in ks {
        let mut these: Vec<&&CaseRow> = rows.iter().filter(|r| r.k == k).collect();
        these.sort_by_key(|r| r.m);
        let curves: Vec<Option<Vec<[f64; 3]>>> = these
            .iter()
            .map(|r| {
                if r.usable() {
                    centreline_points(r)
                } else {
                    None
                }
            })
            .collect();
        let finest_curve = curves.iter().rev().flatten().next().cloned();
        let mut distances = Vec::new();
        for (i, ci) in curves.iter().enumerate() {
            for (j, cj) in curves.iter().enumerate().skip(i + 1) {
                if let (Some(a), Some(b)) = (ci, cj) {
                    if let Some(d) = pairs::curve_distance(a, b) {
                        distances.push(PairDistance {
                            n_l_a: these[i].n_l,
                            n_l_b: these[j].n_l,
                            rms: d.rms,
                        });
                    }
                }
            }
        }
        let mut levels = Vec::new();
        let mut notes = Vec::new();
        for (r, curve) in these.iter().zip(&curves) {
            let e = r.lattice.unwrap_or_default();
            let (mut kmax, mut kl2, mut tmax, mut tl2) = (f64::NAN, f64::NAN, f64::NAN, f64::NAN);
            if let Some(c) = &r.centreline {
                kmax = c.curvature.iter().fold(0.0, |m, v| m.max(v.abs()));
                tmax = c.torsion.iter().fold(0.0, |m, v| m.max(v.abs()));
                kl2 = l2(&c.curvature, c.spacing);
                tl2 = l2(&c.torsion, c.spacing);
            }
            let distance = match (&finest_curve, curve) {
                (Some(f), Some(c)) => pairs::curve_distance(c, f).map(|d| d.rms),
                _ => None,
            };
            if r.usable() {
                a_values.push(r.a);
            }
            levels.push(Level {
                m: r.m,
                n_l: r.n_l,
                a: r.a,
                id: r.id.clone(),
                usable: r.usable(),
                why_not: r.unusable_reason(),
                psi: e.psi,
                psi_s: e.psi_s,
                psi_b: e.psi_b,
                kappa_max: kmax,
                kappa_l2: kl2,
                tau_max: tmax,
                tau_l2: tl2,
                centreline_distance: distance,
                iterations: r.iterations,
                wall_time: r.wall_time,
            });
        }
        let good: Vec<&Level> = levels.iter().filter(|l| l.usable).collect();
        for l in levels.iter().filter(|l| !l.usable) {
            notes.push(format!(
                "N_l = {} left out: {}",
                l.n_l,
                l.why_not.as_deref().unwrap_or("?")
            ));
        }
        let n_l: Vec<usize> = good.iter().map(|l| l.n_l).collect();
        let seq = |name: &str, get: &dyn Fn(&Level) -> f64| {
            let v: Vec<f64> = good.iter().map(|l| get(l)).collect();
            sequence(name, &n_l, &v)
        };
        let sequences = vec![
            seq("psi", &|l| l.psi),
            seq("psi_s", &|l| l.psi_s),
            seq("psi_b", &|l| l.psi_b),
            seq("psi_s_fraction", &|l| l.psi_s / l.psi),
            seq("kappa_max", &|l| l.kappa_max),
            seq("kappa_l2", &|l| l.kappa_l2),
            seq("tau_max", &|l| l.tau_max),
            seq("tau_l2", &|l| l.tau_l2),
        ];
        per_k.push(AtK {
            k,
            levels,
            sequences,
            notes,
            distances,
        });
    }
    let (lo, hi) = a_values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &a| {
            (l.min(a), h.max(a))
        });
    ConvergenceStudy {
        a_pi,
        per_k,
        a_spread: if a_values.is_empty() {
            0.0
        } else {
            (hi - lo) / lo
        },
    }
}

/// The centreline of a row's final shape (row `m/2`), from its state.
pub fn centreline_points(row: &CaseRow) -> Option<Vec<[f64; 3]>> {
    let points = super::cases::read_points(row)?;
    let size = latcon::mesh::StripSize::from_aspect_ratio(
        row.a_pi as f64 * std::f64::consts::PI,
        row.m,
        1.0,
    )
    .ok()?;
    let per_row = size.per_row;
    let j = row.m / 2;
    (points.len() == per_row * (row.m + 1))
        .then(|| (0..per_row).map(|i| points[j * per_row + i]).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_and_limit_of_a_power_law() {
        // Ψ(h) = Ψ* + C h^p on N_l = 87, 174, 261, 348
        let (fstar, c, p) = (0.25, 3.0, 2.0);
        let n = [87usize, 174, 261, 348];
        let v: Vec<f64> = n
            .iter()
            .map(|&n| fstar + c * (1.0 / n as f64).powf(p))
            .collect();
        let s = sequence("psi", &n, &v);
        assert!((s.order.unwrap() - p).abs() < 1e-9, "{:?}", s.order);
        for o in &s.orders {
            assert!((o.unwrap() - p).abs() < 1e-9);
        }
        assert!((s.limit.unwrap() - fstar).abs() < 1e-14);
        // an exact power law: the coarser limit agrees
        assert!(
            s.limit_uncertainty.unwrap() < 1e-12,
            "{:?}",
            s.limit_uncertainty
        );
        let e = s.error_estimates[0].unwrap();
        assert!((e - c / 87f64.powi(2) / fstar).abs() < 1e-12, "{e}");
        // first order, decreasing towards the limit from above and below
        for c in [5.0, -5.0] {
            let v: Vec<f64> = n.iter().map(|&n| 1.0 + c / n as f64).collect();
            let s = sequence("x", &n, &v);
            assert!((s.order.unwrap() - 1.0).abs() < 1e-9);
            assert!((s.limit.unwrap() - 1.0).abs() < 1e-12);
        }
        // geometric ratio: the textbook formula
        let h = [0.4, 0.2, 0.1];
        let f = h.map(|h: f64| 2.0 + 0.7 * h.powf(1.5));
        let p = observed_order(h, f).unwrap();
        let textbook = ((f[0] - f[1]) / (f[1] - f[2])).ln() / 2f64.ln();
        assert!((p - textbook).abs() < 1e-9 && (p - 1.5).abs() < 1e-9);
        assert!((richardson([0.2, 0.1], [f[1], f[2]], p) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn limit_uncertainty_bounds_the_limit_error_within_a_factor_3() {
        // not a pure power law: f = 1 + 5h + D h² on N_l = 87 … 435; the
        // speed study trusts a limit to 3× its uncertainty
        let n = [87usize, 174, 261, 348, 435];
        for d in [100.0, 300.0] {
            let v: Vec<f64> = n
                .iter()
                .map(|&n| {
                    let h = 1.0 / n as f64;
                    1.0 + 5.0 * h + d * h * h
                })
                .collect();
            let s = sequence("x", &n, &v);
            let (l, u) = (s.limit.unwrap(), s.limit_uncertainty.unwrap());
            assert!(u > 1e-5, "{u}");
            assert!(
                (l - 1.0).abs() <= 3.0 * u,
                "D = {d}: error {} vs uncertainty {u}",
                l - 1.0
            );
        }
    }

    #[test]
    fn no_order_for_oscillating_or_stalling_sequences() {
        let h = [0.3, 0.2, 0.1];
        let e = observed_order(h, [1.0, 0.9, 0.95]).unwrap_err().to_string();
        assert!(e.contains("change sign"), "{e}");
        // differences growing: order ≤ 0
        let e = observed_order(h, [1.0, 0.99, 0.9]).unwrap_err().to_string();
        assert!(e.contains("do not shrink"), "{e}");
        let e = observed_order(h, [1.0, 1.0, 0.9]).unwrap_err().to_string();
        assert!(e.contains("same value"), "{e}");
        assert!(observed_order([0.1, 0.2, 0.3], [1.0, 2.0, 3.0]).is_err());
        let s = sequence("x", &[10, 20], &[1.0, 1.1]);
        assert!(s.order.is_none() && s.limit.is_none());
        assert!(s.note.contains("three"));
        assert!((s.last_relative_change.unwrap() - 0.1 / 1.1).abs() < 1e-15);
        let s = sequence("x", &[10, 20, 40], &[1.0, 0.9, 0.95]);
        assert!(s.order.is_none() && s.error_estimates.iter().all(Option::is_none));
    }
}

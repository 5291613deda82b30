//! The inextensible limit (issue 14, item 4): does the lattice Möbius band
//! converge to the inextensible developable ribbon as `k → 0`, and how
//! fast?
//!
//! Measured, for each aspect ratio `a` of the check (`4π, 6π, 8π, 30`; quick
//! `4π`) on the built-in scenes:
//!
//! * the lattice (`mobius`: Sadowsky-type start, Newton, `m = mesh.rows`)
//!   at each `k` of the decades `1e-3 … model.stretchability` (quick
//!   `1e-3 … 1e-5`): `Ψ_b/k`;
//! * at the smallest `k` also on the finer mesh `m_fine` (default 12,
//!   quick 8): the mesh's share of the difference;
//! * the ribbon (`mobius-ribbon`, `D = μ` the lattice-exact splay modulus,
//!   so `Ψ_b/k` does not depend on `k`) **at the realised `a` of each
//!   lattice mesh** (the lattice is never stretched to hit `a`, and `Ψ_b/k`
//!   changes with `a` about as fast as with the mesh): corrected Sadowsky
//!   at `N` and `2N` nodes, extrapolated with the measured order 2 (README,
//!   "The inextensible ribbon"), and Wunderlich (finite width) at `N`
//!   nodes on the coarse mesh's `a`, extrapolated by the Sadowsky factor:
//!   `W∞ = W_N · S∞/S_N` (measured at `a = 4π`: `W/S` is `1.02977` at 48
//!   nodes, `1.02939` at 96 — the factor converges ten times faster than
//!   either energy — and the same factor is used on the fine mesh's `a`,
//!   `< 0.5 %` away);
//! * the ratios `Ψ_b/k` lattice / ribbon against `k`, and the fitted
//!   exponent `p` of `|1 − ratio| ∝ k^p` (least squares in log–log over the
//!   `k` shown; [`verdicts`]).
//!
//! The lattice has width `w = 1` at every `a`: its `k → 0` limit is the
//! finite-width ribbon (Wunderlich); Sadowsky is that ribbon's narrow
//! (`w/L → 0`) limit, shown beside it, and `W∞/S∞` against `a` is the
//! finite-width correction. The verdicts use Wunderlich.
//!
//! Files: this one (parameters, runs); [`verdicts`] (the fit, the
//! resolution flag, the verdicts and the computed conclusion, pure);
//! `tests`.

pub mod verdicts;

#[cfg(test)]
mod tests;

use std::time::Instant;

use serde::Serialize;

use super::CheckResult;
use crate::scene::Scene;

/// Nominal aspect ratios: `(label, a)`.
pub fn aspect_ratios(quick: bool) -> Vec<(String, f64)> {
    let pi = std::f64::consts::PI;
    let all = vec![
        ("4π".to_string(), 4.0 * pi),
        ("6π".to_string(), 6.0 * pi),
        ("8π".to_string(), 8.0 * pi),
        ("30".to_string(), 30.0),
    ];
    if quick {
        all[..1].to_vec()
    } else {
        all
    }
}

/// Parameters of the check.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LimitParams {
    /// `(label, nominal a)`.
    pub aspect_ratios: Vec<(String, f64)>,
    /// Decades `1e-3 … k_min`, largest first.
    pub stretchabilities: Vec<f64>,
    /// Lattice rows `m` of the `k` series (`mesh.rows`; quick 4).
    pub rows: usize,
    /// Rows of the finer mesh at the smallest `k`.
    pub fine_rows: usize,
    /// Ribbon nodes `N` (Sadowsky also at `2N`).
    pub nodes: usize,
    /// Newton's gradient tolerance of the lattice runs.
    pub gradient_tolerance: f64,
}

/// Decades from `1e-3` down to `k_min` (at least `1e-3` itself).
pub fn decades(k_min: f64) -> Vec<f64> {
    let last = (-k_min.log10()).round().max(3.0) as i32;
    (3..=last).map(|e| 10f64.powi(-e)).collect()
}

impl LimitParams {
    pub fn from_scene(scene: &Scene, quick: bool) -> Self {
        let k_min = if quick {
            1e-5
        } else {
            scene.model.stretchability
        };
        LimitParams {
            aspect_ratios: aspect_ratios(quick),
            stretchabilities: decades(k_min),
            rows: if quick {
                4
            } else {
                scene.mesh.rows.unwrap_or(8)
            },
            fine_rows: if quick { 8 } else { 12 },
            nodes: if quick { 32 } else { 48 },
            gradient_tolerance: scene.minimiser.gradient_tolerance,
        }
    }
}

/// The ribbon at one aspect ratio.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RibbonPoint {
    /// The realised `a` of the lattice mesh it is compared with.
    pub aspect_ratio: f64,
    pub nodes: usize,
    /// Corrected Sadowsky `Ψ_b/k` at `N`, `2N` nodes and extrapolated.
    pub sadowsky: f64,
    pub sadowsky_fine: f64,
    pub sadowsky_limit: f64,
    /// Wunderlich `Ψ_b/k` at `N` nodes (only where it was run) and its
    /// extrapolation `W_N · S∞/S_N`.
    pub wunderlich: Option<f64>,
    pub wunderlich_limit: f64,
    pub converged: bool,
    pub seconds: f64,
}

/// One lattice equilibrium.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LatticePoint {
    pub rows: usize,
    pub per_row: usize,
    pub aspect_ratio: f64,
    pub stretchability: f64,
    pub psi_b_over_k: f64,
    /// `Ψ_s/Ψ_b`: how far from inextensible.
    pub stretch_fraction: f64,
    pub converged: bool,
    pub iterations: usize,
    /// Lattice / ribbon `Ψ_b/k` (extrapolated ribbons).
    pub ratio_wunderlich: f64,
    pub ratio_sadowsky: f64,
    pub seconds: f64,
}

/// Everything measured at one aspect ratio.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AspectLimit {
    pub label: String,
    pub nominal: f64,
    /// The ribbon at the `k` series' mesh's `a`.
    pub ribbon: RibbonPoint,
    /// The lattice at each `k` (a case that failed to run is missing).
    pub points: Vec<LatticePoint>,
    /// The `k` values asked for but not usable (not run or not converged).
    pub missing: Vec<f64>,
    /// The finer mesh at the smallest `k`, and the ribbon at its `a`.
    pub fine: Option<(LatticePoint, RibbonPoint)>,
    /// Fitted `p` of `|1 − ratio| ∝ k^p` against Wunderlich / Sadowsky
    /// (`None`: fewer than three usable points).
    pub exponent_wunderlich: Option<f64>,
    pub exponent_sadowsky: Option<f64>,
    /// The ratio at the smallest `k` is limited by resolution ([`verdicts`]).
    pub resolution_limited: Option<bool>,
}

/// Everything the check computed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LimitResults {
    pub params: LimitParams,
    pub aspects: Vec<AspectLimit>,
    /// The section's conclusion, computed from the numbers shown.
    pub conclusion: String,
    pub results: Vec<CheckResult>,
    pub seconds: f64,
}

/// Runs the check.
pub fn run_with(p: &LimitParams) -> Result<LimitResults, String> {
    let t0 = Instant::now();
    let mut aspects = Vec::new();
    for (label, a) in &p.aspect_ratios {
        aspects.push(measure_aspect(p, label, *a)?);
    }
    Ok(verdicts::assemble(
        p.clone(),
        aspects,
        t0.elapsed().as_secs_f64(),
    ))
}

fn measure_aspect(p: &LimitParams, label: &str, a: f64) -> Result<AspectLimit, String> {
    let realised = |m: usize| {
        latcon::mesh::StripSize::from_aspect_ratio(a, m, 1.0)
            .map(|s| s.aspect_ratio)
            .map_err(|e| e.to_string())
    };
    let ribbon = ribbon_at(realised(p.rows)?, p.nodes, None)?;
    let factor = ribbon.wunderlich_limit / ribbon.sadowsky_limit;
    let mut points = Vec::new();
    let mut missing = Vec::new();
    for &k in &p.stretchabilities {
        match lattice_at(p, a, p.rows, k, &ribbon) {
            Ok(q) if q.converged => points.push(q),
            Ok(q) => {
                points.push(q);
                missing.push(k);
            }
            Err(_) => missing.push(k),
        }
    }
    let k_min = p.stretchabilities.last().copied();
    let fine = match k_min {
        Some(k) if p.fine_rows != p.rows => {
            let r = ribbon_at(realised(p.fine_rows)?, p.nodes, Some(factor))?;
            lattice_at(p, a, p.fine_rows, k, &r).ok().map(|q| (q, r))
        }
        _ => None,
    };
    Ok(AspectLimit {
        label: label.to_string(),
        nominal: a,
        ribbon,
        points,
        missing,
        fine,
        exponent_wunderlich: None,
        exponent_sadowsky: None,
        resolution_limited: None,
    })
}

/// The built-in `mobius` scene at `(a, m, k)`, compared with `ribbon`.
fn lattice_at(
    p: &LimitParams,
    a: f64,
    rows: usize,
    k: f64,
    ribbon: &RibbonPoint,
) -> Result<LatticePoint, String> {
    let t0 = Instant::now();
    let set = vec![
        format!("a={a}"),
        format!("m={rows}"),
        format!("k={k}"),
        format!("minimiser.gradient_tolerance={}", p.gradient_tolerance),
    ];
    let (scene, source) = crate::scene::load("mobius", &set).map_err(|e| e.to_string())?;
    let o = crate::run::run_scene_with(&scene, &source, &Default::default())?;
    let grid = o
        .mesh
        .lattice
        .grid
        .ok_or("the Möbius mesh has no strip grid")?;
    let e = &o.final_energies.lattice;
    let psi_b_over_k = e.psi_b / k;
    Ok(LatticePoint {
        rows,
        per_row: grid.per_row,
        aspect_ratio: grid.aspect_ratio(),
        stretchability: k,
        psi_b_over_k,
        stretch_fraction: e.psi_s / e.psi_b,
        converged: o.converged(),
        iterations: o.minimiser.as_ref().map_or(0, |r| r.iterations),
        ratio_wunderlich: psi_b_over_k / ribbon.wunderlich_limit,
        ratio_sadowsky: psi_b_over_k / ribbon.sadowsky_limit,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

/// `Ψ_b/k` of the built-in `mobius-ribbon` scene at `a`.
fn ribbon_energy(a: f64, nodes: usize, energy: &str) -> Result<(f64, bool), String> {
    let set = vec![
        format!("a={a}"),
        format!("nodes={nodes}"),
        format!("ribbon_energy={energy}"),
        // the penalties' round-off floor (README): energy converged to 12 digits
        "minimiser.gradient_tolerance=1e-4".to_string(),
    ];
    let (scene, source) = crate::scene::load("mobius-ribbon", &set).map_err(|e| e.to_string())?;
    let o = crate::run::ribbon::run_ribbon(&scene, &source, false)?;
    Ok((o.summary.energies.psi_b_over_k, o.converged()))
}

/// The ribbon at `a` (module docs): Wunderlich is run unless its
/// extrapolation factor `W∞/S∞` is given.
fn ribbon_at(a: f64, nodes: usize, factor: Option<f64>) -> Result<RibbonPoint, String> {
    let t0 = Instant::now();
    let (s, c1) = ribbon_energy(a, nodes, "sadowsky")?;
    let (s2, c2) = ribbon_energy(a, 2 * nodes, "sadowsky")?;
    let limit = verdicts::richardson(s, s2, 2.0);
    let (wunderlich, c3, factor) = match factor {
        Some(f) => (None, true, f),
        None => {
            let (w, c) = ribbon_energy(a, nodes, "wunderlich")?;
            (Some(w), c, w / s)
        }
    };
    Ok(RibbonPoint {
        aspect_ratio: a,
        nodes,
        sadowsky: s,
        sadowsky_fine: s2,
        sadowsky_limit: limit,
        wunderlich,
        wunderlich_limit: limit * factor,
        converged: c1 && c2 && c3,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

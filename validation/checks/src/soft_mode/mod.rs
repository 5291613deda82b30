//! What the soft mode of the lattice Möbius band is (issue 12, item 3).
//!
//! At its minimum the lattice Möbius band has, besides the six rigid
//! motions, one near-zero mode (≈1e-10 of the Hessian scale, the next
//! ≈1e-4). The hypothesis measured here: it is **material sliding along
//! the band**. For a homogeneous sheet on a closed (Möbius-identified)
//! reference strip, `X(s, t) ↦ X(s + δ, t)` maps an equilibrium to an
//! equilibrium of the same energy — the identification `(s, t) ~ (s + L,
//! −t)` commutes with the shift — so the continuum has an exact zero mode
//! `∂X/∂s`; the lattice allows only shifts by whole lattice spacings, so it
//! breaks that symmetry by a discretisation effect that should vanish as
//! the resolution `N_l` grows.
//!
//! Measured, on the built-in `mobius` scene with the check's `a`, each `m`
//! and `k` set (Sadowsky-type start, Newton to the scene's tolerance):
//!
//! * the lowest non-rigid eigenpair `(λ_soft, v)` and the next one
//!   `λ_next` (the core's [`latcon::minimise::lowest_modes`], rigid span
//!   deflated), and the dimensionless ratio `λ_soft/λ_next`;
//! * the overlap `|v·û|` of `v` with the discrete sliding field `û =
//!   ∂X/∂s` (per vertex the embedded image `F e_s` of the reference length
//!   direction, `F` the deformation gradient of each incident face from its
//!   own reference corners — so faces across the seam need no special
//!   case — averaged with reference-area weights; rigid motions projected
//!   out; unit norm);
//! * against resolution (`m = 4, 6, 8, 12, 16, …` up to `max_rows`, so
//!   `N_l ∝ m` at fixed `a`) and against `k` at fixed `m`.
//!
//! An eigenvalue is *resolved* when it exceeds ten times its error bound
//! `max(r, r²/(λ_next − λ_soft))` (`r = ‖Hv − λv‖` the computed residual —
//! the Bauer–Fike bound, which also carries the round-off of applying `H`
//! — and the Kato–Temple bound); an unresolved one is known only as
//! `|λ_soft| ≤ 10 r`, and that upper bound stands in for it. Measured: at
//! `‖g‖ ≤ 1e-8` the soft eigenvalue reflects where Newton stopped along
//! the nearly flat sliding coordinate (`m = 8`: 1.8e-10 at 1e-8, 3.7e-15 at
//! 1e-11), so the check's scene converges to `1e-11`.
//!
//! Verdicts (thresholds in [`SLIDING_OVERLAP`] and [`DECAY_EXPONENT`],
//! set on 2026-12-17 before this series was first run, knowing only the
//! two values quoted above):
//!
//! * `soft-mode.is-sliding` (informational, no verdict): `|v·û|` at the
//!   finest resolution, read as sliding from 0.9 up (a soft mode that were,
//!   say, a bending of the free edge, or the next mode taken by mistake,
//!   has overlap ≈ 0 — the tests show it on the band). It is no counted
//!   check because no wrong model of the suite changes which mode is
//!   lowest: under all twelve mutants the overlap stays above 0.99, so a
//!   pass/fail verdict could not fail;
//! * `soft-mode.vanishes-with-resolution`: the decay exponent `p =
//!   ln(ρ_finest/ρ_coarsest) / ln(N_l,finest/N_l,coarsest)` of `ρ =
//!   λ_soft/λ_next` is `≤ −1`, with the finest `ρ` replaced by its upper
//!   bound when unresolved (so `p` is then an upper bound too: the claim
//!   can only be made harder); inconclusive when the coarsest is
//!   unresolved. A sheet whose material varies along the band (the
//!   `spring-rest-length-modulated-along-x` mutant) keeps a finite sliding
//!   stiffness and gives `p ≈ 0`. Power-law and exponential fits over the
//!   resolved points are reported beside it.
//!
//! Files: this one (parameters, measurement, verdicts); `tests`.

mod section;
#[cfg(test)]
mod tests;

pub use section::soft_mode_section;

use crate::error::CheckError;
use std::time::Instant;

use latcon::mesh::LatticeMesh;
use latcon::minimise::{ModeClass, Modes, Objective};
use serde::Serialize;

mod params;
use super::{CheckResult, Series};
use crate::params::pick;
use crate::registry::{Check, Requirements};
use latcon::minimise::Method;
use latcon_lattice::LatticeTerms;
use latcon_report::Section;
use latcon_scene::mutant::Mutant;
use latcon_scene::{MeshKind, Scene};
pub use params::{SoftModeKeys, SoftModeQuickKeys};

/// Overlap `|v·û|` from which the soft mode reads as sliding.
pub const SLIDING_OVERLAP: f64 = 0.9;
/// Largest fitted exponent of `λ_soft/λ_next` in `N_l` for "vanishes".
pub const DECAY_EXPONENT: f64 = -1.0;
/// Modes requested per state: 6 rigid + the soft one + 3 more.
const MODES: usize = 10;

/// Parameters of the soft-mode check.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SoftModeParams {
    /// Aspect ratio `a` (the check scene's `mesh.aspect_ratio`).
    pub aspect_ratio: f64,
    /// Row counts of the resolution series (`4, 6, 8, 12, 16, …` up to
    /// `[check] max_rows`, default 16; quick 8).
    pub rows: Vec<usize>,
    /// `k` of the resolution series (`model.stretchability`).
    pub stretchability: f64,
    /// Row count of the `k` series (`mesh.rows`; quick 4).
    pub rows_for_stretchability: usize,
    /// `k` values of the `k` series (quick: the three largest).
    pub stretchabilities: Vec<f64>,
    /// Newton's gradient tolerance (`minimiser.gradient_tolerance`).
    pub gradient_tolerance: f64,
    /// The deliberately wrong model the check measures ([`crate::mutant`];
    /// `None`: the true model). Not a scene key.
    #[serde(skip)]
    pub mutant: Option<latcon_scene::mutant::Mutant>,
}

/// `4, 6, 8, 12, 16, 24, …` up to `max_rows`.
fn row_series(max_rows: usize) -> Vec<usize> {
    let mut v = Vec::new();
    let mut m = 4;
    while m <= max_rows {
        v.push(m);
        if 3 * m / 2 <= max_rows {
            v.push(3 * m / 2);
        }
        m *= 2;
    }
    v.sort_unstable();
    v.dedup();
    v
}

impl SoftModeParams {
    pub fn from_keys(scene: &Scene, keys: &SoftModeKeys, quick: bool) -> Self {
        let default_rows = if quick { 8 } else { 16 };
        let max_rows = pick(quick, keys.quick.max_rows, keys.max_rows, default_rows);
        let all_k = vec![1e-4, 1e-3, 1e-2, 1e-1];
        SoftModeParams {
            aspect_ratio: scene
                .mesh
                .aspect_ratio
                .unwrap_or(2.0 * std::f64::consts::PI),
            rows: row_series(max_rows),
            stretchability: scene.model.stretchability,
            rows_for_stretchability: if quick {
                4
            } else {
                scene.mesh.rows.unwrap_or(8)
            },
            stretchabilities: if quick { all_k[1..].to_vec() } else { all_k },
            gradient_tolerance: scene.minimiser.gradient_tolerance,
            mutant: None,
        }
    }
}

/// One measured equilibrium.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SoftModePoint {
    pub rows: usize,
    /// Points per row `N_l`.
    pub per_row: usize,
    pub vertices: usize,
    pub stretchability: f64,
    pub converged: bool,
    pub iterations: usize,
    /// Lowest non-rigid eigenvalue and its residual `‖Hv − λv‖`.
    pub soft_eigenvalue: f64,
    pub soft_residual: f64,
    pub soft_class: ModeClass,
    /// The next non-rigid eigenvalue.
    pub next_eigenvalue: f64,
    /// `max_i |H_ii|`.
    pub hessian_scale: f64,
    /// `λ_soft / λ_next`.
    pub ratio: f64,
    /// `max(r, r²/(λ_next − λ_soft))`: Bauer–Fike and Kato–Temple.
    pub error_bound: f64,
    /// `λ_soft > 10 · error_bound`.
    pub resolved: bool,
    /// `ratio` if resolved, else the bound `10 r / λ_next` on `|ratio|`.
    pub ratio_bound: f64,
    /// `|v·û|`, `û` the unit sliding field (module docs).
    pub sliding_overlap: f64,
    /// Morse index of the state.
    pub morse_index: usize,
    pub seconds: f64,
}

/// The soft mode's displacement on the flattened strip (finest run of the
/// resolution series): per face corner, reference coordinates and the
/// mode's components along and across the sliding direction.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RenderedMode {
    pub rows: usize,
    pub per_row: usize,
    /// Width `w` (reference coordinates are in units of `w`).
    pub width: f64,
    pub corners: Vec<[f64; 2]>,
    /// `v_i · û_i / |û_i|` at each corner's vertex, scaled so the largest
    /// per-vertex displacement is 1.
    pub along: Vec<f64>,
    /// `|v_i − (v_i · ŝ_i) ŝ_i|`, same scale.
    pub across: Vec<f64>,
}

/// Everything the check computed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SoftModeResults {
    pub params: SoftModeParams,
    pub by_resolution: Vec<SoftModePoint>,
    pub by_stretchability: Vec<SoftModePoint>,
    /// Decay exponent between the coarsest and finest mesh (module docs).
    pub decay_exponent: f64,
    /// Fitted `p` in `λ_soft/λ_next ∝ N_l^p` (resolved points).
    pub resolution_exponent: f64,
    /// Fitted `c` in `λ_soft/λ_next ∝ exp(−c N_l)` (resolved points).
    pub resolution_rate: f64,
    /// Which of the two fits has the smaller residual.
    pub better_fit: String,
    /// Fitted `q` in `λ_soft/λ_next ∝ k^q` (resolved points).
    pub stretchability_exponent: f64,
    pub rendered: Option<RenderedMode>,
    pub results: Vec<CheckResult>,
    pub series: Vec<Series>,
    pub seconds: f64,
}

/// Runs the check.
pub fn run_with(p: &SoftModeParams) -> Result<SoftModeResults, CheckError> {
    let t0 = Instant::now();
    let mut rendered = None;
    let mut by_resolution = Vec::new();
    for (i, &m) in p.rows.iter().enumerate() {
        let last = i + 1 == p.rows.len();
        let (point, render) = measure(p, m, p.stretchability, last)?;
        by_resolution.push(point);
        if render.is_some() {
            rendered = render;
        }
    }
    let by_stretchability = p
        .stretchabilities
        .iter()
        .map(|&k| measure(p, p.rows_for_stretchability, k, false).map(|r| r.0))
        .collect::<Result<Vec<_>, _>>()?;
    let (resolution_exponent, power_residual) = fit(&by_resolution, |q| q.per_row as f64, true);
    let (resolution_rate, exp_residual) = fit(&by_resolution, |q| q.per_row as f64, false);
    let better_fit = if !(power_residual.is_finite() && exp_residual.is_finite()) {
        "neither (fewer than three resolved points)".to_string()
    } else if exp_residual < power_residual {
        format!("exponential (rms log-residual {exp_residual:.2} vs power law {power_residual:.2})")
    } else {
        format!("power law (rms log-residual {power_residual:.2} vs exponential {exp_residual:.2})")
    };
    let (stretchability_exponent, _) = fit(&by_stretchability, |q| q.stretchability, true);
    let results = verdicts(&by_resolution);
    let series = series(&by_resolution, &by_stretchability);
    Ok(SoftModeResults {
        params: p.clone(),
        decay_exponent: decay_exponent(&by_resolution),
        by_resolution,
        by_stretchability,
        resolution_exponent,
        resolution_rate: -resolution_rate,
        better_fit,
        stretchability_exponent,
        rendered,
        results,
        series,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

/// Minimises the `mobius` scene at `(a, m, k)` and measures its soft mode.
fn measure(
    p: &SoftModeParams,
    rows: usize,
    k: f64,
    render: bool,
) -> Result<(SoftModePoint, Option<RenderedMode>), CheckError> {
    let t0 = Instant::now();
    let (base, source) = latcon_scene::load("mobius", &[]).map_err(|e| e.to_string())?;
    let scene = base
        .with_strip(p.aspect_ratio, rows)
        .with_stretchability(k)
        .with_gradient_tolerance(p.gradient_tolerance)
        .validated(&source)
        .map_err(|e| e.to_string())?;
    let control = latcon_scene::run::RunControl {
        modes: Some(MODES),
        mutant: p.mutant,
        ..Default::default()
    };
    let o = latcon_scene::run::run_scene_with(&scene, &source, &control)?;
    let modes = o.modes.as_ref().ok_or("no modes computed")?;
    let lm = &o.mesh.lattice;
    let grid = lm.grid.ok_or("the Möbius mesh has no strip grid")?;
    let rigid = o.model.energy().zero_modes(&o.x);
    let sliding = unit_sliding_field(lm, &o.x, &rigid);
    let point = point_of(modes, &sliding, rows, grid.per_row, k, &o, t0)?;
    let rendered = render
        .then(|| soft_vector(modes).map(|v| render_mode(lm, &o.x, v, grid.width)))
        .flatten();
    Ok((point, rendered))
}

fn soft_vector(modes: &Modes) -> Option<&[f64]> {
    modes
        .modes
        .iter()
        .find(|m| m.class != ModeClass::Rigid)
        .map(|m| m.vector.as_slice())
}

fn point_of(
    modes: &Modes,
    sliding: &[f64],
    rows: usize,
    per_row: usize,
    k: f64,
    o: &latcon_scene::run::RunOutcome,
    t0: Instant,
) -> Result<SoftModePoint, CheckError> {
    let mut non_rigid = modes.modes.iter().filter(|m| m.class != ModeClass::Rigid);
    let soft = non_rigid
        .next()
        .ok_or("no non-rigid mode among the lowest")?;
    let next = non_rigid.next().ok_or("only one non-rigid mode found")?;
    let gap = next.eigenvalue - soft.eigenvalue;
    let kato_temple = if gap > 0.0 {
        soft.residual * soft.residual / gap
    } else {
        f64::INFINITY
    };
    let error_bound = soft.residual.max(kato_temple);
    let resolved = soft.eigenvalue > 10.0 * error_bound;
    let ratio = soft.eigenvalue / next.eigenvalue;
    let overlap: f64 = soft.vector.iter().zip(sliding).map(|(a, b)| a * b).sum();
    Ok(SoftModePoint {
        rows,
        per_row,
        vertices: o.x.len() / 3,
        stretchability: k,
        converged: o.converged(),
        iterations: o.minimiser.as_ref().map_or(0, |r| r.iterations),
        soft_eigenvalue: soft.eigenvalue,
        soft_residual: soft.residual,
        soft_class: soft.class,
        next_eigenvalue: next.eigenvalue,
        hessian_scale: modes.hessian_scale,
        ratio,
        error_bound,
        resolved,
        ratio_bound: if resolved {
            ratio
        } else {
            10.0 * error_bound / next.eigenvalue
        },
        sliding_overlap: overlap.abs(),
        morse_index: modes.morse_index.count,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

/// Per vertex `∂X/∂s` (module docs), unnormalised.
pub fn sliding_field(lm: &LatticeMesh, x: &[f64]) -> Vec<f64> {
    let n = x.len() / 3;
    let mut u = vec![0.0; 3 * n];
    let mut weight = vec![0.0; n];
    for (face, p) in lm.mesh.faces().iter().zip(&lm.rest.face_reference) {
        let (d0, d1) = (
            [p[1][0] - p[0][0], p[1][1] - p[0][1]],
            [p[2][0] - p[0][0], p[2][1] - p[0][1]],
        );
        let det = d0[0] * d1[1] - d1[0] * d0[1];
        if det == 0.0 {
            continue;
        }
        // F e_s = E D⁻¹ e_s with D = [d0 d1]: D⁻¹ e_s = (d1_y, −d0_y)/det
        let c = [d1[1] / det, -d0[1] / det];
        let area = 0.5 * det.abs();
        let [a, b, cc] = *face;
        let fe: [f64; 3] = std::array::from_fn(|k| {
            c[0] * (x[3 * b + k] - x[3 * a + k]) + c[1] * (x[3 * cc + k] - x[3 * a + k])
        });
        for &v in face {
            weight[v] += area;
            for k in 0..3 {
                u[3 * v + k] += area * fe[k];
            }
        }
    }
    for (v, w) in weight.iter().enumerate() {
        if *w > 0.0 {
            for k in 0..3 {
                u[3 * v + k] /= w;
            }
        }
    }
    u
}

/// [`sliding_field`] with the orthonormal rigid span `rigid` projected
/// out, unit 2-norm.
pub fn unit_sliding_field(lm: &LatticeMesh, x: &[f64], rigid: &[Vec<f64>]) -> Vec<f64> {
    let mut u = sliding_field(lm, x);
    for z in rigid {
        let c: f64 = z.iter().zip(&u).map(|(a, b)| a * b).sum();
        u.iter_mut().zip(z).for_each(|(a, b)| *a -= c * b);
    }
    let norm = u.iter().map(|a| a * a).sum::<f64>().sqrt();
    if norm > 0.0 {
        u.iter_mut().for_each(|a| *a /= norm);
    }
    u
}

fn render_mode(lm: &LatticeMesh, x: &[f64], v: &[f64], width: f64) -> RenderedMode {
    let s = sliding_field(lm, x);
    let n = x.len() / 3;
    let mut along = vec![0.0; n];
    let mut across = vec![0.0; n];
    let mut largest = 0.0f64;
    for i in 0..n {
        let vi = [v[3 * i], v[3 * i + 1], v[3 * i + 2]];
        let si = [s[3 * i], s[3 * i + 1], s[3 * i + 2]];
        let sn = (si[0] * si[0] + si[1] * si[1] + si[2] * si[2]).sqrt();
        let a = if sn > 0.0 {
            (vi[0] * si[0] + vi[1] * si[1] + vi[2] * si[2]) / sn
        } else {
            0.0
        };
        let v2 = vi[0] * vi[0] + vi[1] * vi[1] + vi[2] * vi[2];
        along[i] = a;
        across[i] = (v2 - a * a).max(0.0).sqrt();
        largest = largest.max(v2.sqrt());
    }
    let scale = if largest > 0.0 { 1.0 / largest } else { 1.0 };
    let mut out = RenderedMode {
        rows: lm.grid.map_or(0, |g| g.rows),
        per_row: lm.grid.map_or(0, |g| g.per_row),
        width,
        corners: Vec::new(),
        along: Vec::new(),
        across: Vec::new(),
    };
    for (face, p) in lm.mesh.faces().iter().zip(&lm.rest.face_reference) {
        for c in 0..3 {
            out.corners.push([p[c][0] / width, p[c][1] / width]);
            out.along.push(along[face[c]] * scale);
            out.across.push(across[face[c]] * scale);
        }
    }
    out
}

/// Least-squares fit of `ln(ratio)` against `ln(x)` (`power`) or `x`, over
/// resolved points: `(slope, rms residual)`; NaN with fewer than three.
fn fit(points: &[SoftModePoint], x: impl Fn(&SoftModePoint) -> f64, power: bool) -> (f64, f64) {
    let used: Vec<&SoftModePoint> = points.iter().filter(|q| q.resolved).collect();
    if used.len() < 3 {
        return (f64::NAN, f64::NAN);
    }
    let xs: Vec<f64> = used
        .iter()
        .map(|q| if power { x(q).ln() } else { x(q) })
        .collect();
    let ys: Vec<f64> = used.iter().map(|q| q.ratio.ln()).collect();
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxx: f64 = xs.iter().map(|a| (a - mx) * (a - mx)).sum();
    let sxy: f64 = xs.iter().zip(&ys).map(|(a, b)| (a - mx) * (b - my)).sum();
    let slope = sxy / sxx;
    let rms = (xs
        .iter()
        .zip(&ys)
        .map(|(a, b)| (b - my - slope * (a - mx)).powi(2))
        .sum::<f64>()
        / n)
        .sqrt();
    (slope, rms)
}

/// The decay exponent (module docs): NaN when the coarsest point is
/// unresolved or there is a single point.
pub fn decay_exponent(by_resolution: &[SoftModePoint]) -> f64 {
    match (by_resolution.first(), by_resolution.last()) {
        (Some(c), Some(f)) if c.resolved && f.per_row > c.per_row => {
            (f.ratio_bound / c.ratio).ln() / (f.per_row as f64 / c.per_row as f64).ln()
        }
        _ => f64::NAN,
    }
}

/// The two verdicts (module docs).
pub fn verdicts(by_resolution: &[SoftModePoint]) -> Vec<CheckResult> {
    let finest = by_resolution.last();
    let overlap = finest.map_or(f64::NAN, |q| q.sliding_overlap);
    // a measurement, not a verdict: no wrong model of the suite's mutants
    // changes which mode is lowest (measured: the overlap stays ≥ 0.99
    // under all twelve, docs/mutants.md), so a pass/fail here could not
    // fail; the unit tests show the overlap tells the modes apart
    let sliding = CheckResult::informational(
        "soft-mode.is-sliding",
        "Overlap of the lowest non-rigid mode with material sliding along the band",
        format!(
            "|v·û| at the finest resolution, û = ∂X/∂s with rigid motions projected out (the continuum's exact \
             sliding symmetry); a measurement: {SLIDING_OVERLAP} or more reads as sliding"
        ),
        SLIDING_OVERLAP,
        overlap,
    );
    let exponent = decay_exponent(by_resolution);
    let bounded = finest.is_some_and(|q| !q.resolved);
    let mut vanishes = CheckResult::at_most(
        "soft-mode.vanishes-with-resolution",
        "The soft mode's eigenvalue vanishes as the resolution grows",
        format!(
            "decay exponent p of λ_soft/λ_next between the coarsest and finest N_l ≤ {DECAY_EXPONENT}{}",
            if bounded {
                " (finest eigenvalue below its error bound: its upper bound used, p is an upper bound)"
            } else {
                ""
            }
        ),
        DECAY_EXPONENT,
        exponent,
    );
    if exponent.is_nan() {
        vanishes = vanishes
            .with_note("the coarsest eigenvalue is not resolved: no exponent, inconclusive");
    }
    vec![sliding, vanishes]
}

fn series(by_resolution: &[SoftModePoint], by_k: &[SoftModePoint]) -> Vec<Series> {
    let pick = |pts: &[SoftModePoint],
                x: &dyn Fn(&SoftModePoint) -> f64,
                y: &dyn Fn(&SoftModePoint) -> f64| {
        let used: Vec<&SoftModePoint> = pts.iter().filter(|q| q.resolved).collect();
        (
            used.iter().map(|q| x(q)).collect::<Vec<_>>(),
            used.iter().map(|q| y(q)).collect::<Vec<_>>(),
        )
    };
    let per_row = |q: &SoftModePoint| q.per_row as f64;
    let k = |q: &SoftModePoint| q.stretchability;
    let ratio = |q: &SoftModePoint| q.ratio;
    let (x1, y1) = pick(by_resolution, &per_row, &ratio);
    let (x2, y2) = pick(by_k, &k, &ratio);
    let (x3, y3) = (
        by_resolution.iter().map(per_row).collect(),
        by_resolution.iter().map(|q| q.sliding_overlap).collect(),
    );
    vec![
        Series::new(
            "soft-mode.ratio-vs-resolution",
            "λ_soft/λ_next",
            "N_l",
            "λ_soft/λ_next",
            x1,
            y1,
        ),
        Series::new(
            "soft-mode.ratio-vs-stretchability",
            "λ_soft/λ_next",
            "k",
            "λ_soft/λ_next",
            x2,
            y2,
        ),
        Series::new(
            "soft-mode.overlap-vs-resolution",
            "|v·û|",
            "N_l",
            "overlap with sliding",
            x3,
            y3,
        ),
    ]
}

/// The Möbius band's soft mode.
pub struct SoftModeCheck;
impl Check for SoftModeCheck {
    type Params = SoftModeKeys;
    type Output = SoftModeResults;
    const REQUIRES: Requirements = Requirements {
        mesh: &[MeshKind::Mobius],
        terms: &[LatticeTerms::All],
        method: Some(Method::Newton),
        what: "mesh.kind = mobius, model.terms = all, minimiser.method = newton (it minimises the `mobius` scene)",
    };
    fn run(
        scene: &Scene,
        keys: &SoftModeKeys,
        quick: bool,
        mutant: Option<Mutant>,
    ) -> Result<Self::Output, CheckError> {
        run_with(&SoftModeParams {
            mutant,
            ..SoftModeParams::from_keys(scene, keys, quick)
        })
    }
    fn results(o: &Self::Output) -> &[CheckResult] {
        &o.results
    }
    fn section(o: &Self::Output) -> Section {
        soft_mode_section(o)
    }
}

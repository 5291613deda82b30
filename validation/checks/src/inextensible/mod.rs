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
//!   at `N` and `2N` nodes, extrapolated with the measured order 2 (docs/,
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
//! * the continuum sheet (`mobius-continuum`: vertex bending + StVK,
//!   lattice-exact moduli, so its `D = μ` is the lattice's) at the smallest
//!   `k` on `m = mesh.rows` for the first `continuum_aspects` of the `a`
//!   (every one; measured 3.3 s at `a = 4π`, `m = 8`, `k = 1e-7`, the
//!   section gives each run's time);
//! * the ruling angle along the centreline of every lattice equilibrium
//!   against the ribbons' (Wunderlich and Sadowsky at `N` nodes, the
//!   coarse mesh's `a`), after aligning arclength ([`rulings`]; issue 14
//!   item 3).
//!
//! Files: this one (parameters, runs); [`verdicts`] (the fit, the
//! resolution flag, the verdicts and the computed conclusion, pure);
//! [`rulings`] (the ruling angles, the alignment, the masked rms);
//! [`summaries`] (the rulings', continuum's, speed and published-energy
//! sentences and the speed points); `tests`.

mod section;
pub use section::inextensible_section;
pub mod rulings;
pub mod summaries;
pub mod verdicts;

#[cfg(test)]
mod tests;

use crate::error::CheckError;
use std::time::Instant;

use serde::Serialize;

use self::rulings::{Profile, RulingComparison};
use super::CheckResult;
use crate::params::NoKeys;
use crate::registry::{Check, Requirements};
use latcon::minimise::Method;
use latcon_lattice::LatticeTerms;
use latcon_report::Section;
use latcon_ribbon::RibbonEnergy;
use latcon_scene::mutant::Mutant;
use latcon_scene::MeshKind;
use latcon_scene::{MeshSpec, RibbonSceneSpec, Scene};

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
    /// The continuum sheet is run at the first this many `a` (all four:
    /// a run costs about what the lattice's does).
    pub continuum_aspects: usize,
    /// The deliberately wrong model the check measures ([`crate::mutant`];
    /// `None`: the true model). Not a scene key.
    #[serde(skip)]
    pub mutant: Option<latcon_scene::mutant::Mutant>,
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
            continuum_aspects: 4,
            mutant: None,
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
    /// Wall time of each ribbon run: Sadowsky at `N`, `2N`, Wunderlich at
    /// `N` (where run).
    pub seconds_sadowsky: f64,
    pub seconds_sadowsky_fine: f64,
    pub seconds_wunderlich: Option<f64>,
    /// The centreline ruling profiles of the Wunderlich and Sadowsky runs
    /// at `N` nodes (where run; [`rulings`]).
    #[serde(skip)]
    pub profile_wunderlich: Option<Profile>,
    #[serde(skip)]
    pub profile_sadowsky: Option<Profile>,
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
    /// The ruling angle against the Wunderlich / Sadowsky ribbon's
    /// ([`rulings`]; `None` where the ribbon's profile is missing).
    pub rulings_wunderlich: Option<RulingComparison>,
    pub rulings_sadowsky: Option<RulingComparison>,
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
    /// The continuum sheet at the smallest `k`, `m = rows` (where run).
    pub continuum: Option<LatticePoint>,
    /// Order `q` of `|1 − ratio| ∝ m^−q` from `m → m_fine` at the smallest
    /// `k` ([`verdicts::mesh_order`]).
    pub mesh_order: Option<f64>,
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
pub fn run_with(p: &LimitParams) -> Result<LimitResults, CheckError> {
    let t0 = Instant::now();
    let mut aspects = Vec::new();
    for (i, (label, a)) in p.aspect_ratios.iter().enumerate() {
        aspects.push(measure_aspect(p, label, *a, i < p.continuum_aspects)?);
    }
    Ok(verdicts::assemble(
        p.clone(),
        aspects,
        t0.elapsed().as_secs_f64(),
    ))
}

fn measure_aspect(
    p: &LimitParams,
    label: &str,
    a: f64,
    continuum: bool,
) -> Result<AspectLimit, CheckError> {
    let realised = |m: usize| {
        latcon::mesh::StripSize::from_aspect_ratio(a, m, 1.0)
            .map(|s| s.aspect_ratio)
            .map_err(|e| e.to_string())
    };
    let ribbon = ribbon_at(p, realised(p.rows)?, p.nodes, None)?;
    let factor = ribbon.wunderlich_limit / ribbon.sadowsky_limit;
    let mut points = Vec::new();
    let mut missing = Vec::new();
    for &k in &p.stretchabilities {
        match lattice_at(p, LATTICE, a, p.rows, k, &ribbon) {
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
            let mut r = ribbon_at(p, realised(p.fine_rows)?, p.nodes, Some(factor))?;
            // the ruling profiles of the coarse mesh's a (< 0.5 % away)
            r.profile_wunderlich = ribbon.profile_wunderlich.clone();
            lattice_at(p, LATTICE, a, p.fine_rows, k, &r)
                .ok()
                .map(|q| (q, r))
        }
        _ => None,
    };
    let continuum = match k_min {
        Some(k) if continuum => lattice_at(p, CONTINUUM, a, p.rows, k, &ribbon).ok(),
        _ => None,
    };
    Ok(AspectLimit {
        label: label.to_string(),
        nominal: a,
        ribbon,
        points,
        missing,
        fine,
        continuum,
        mesh_order: None,
        exponent_wunderlich: None,
        exponent_sadowsky: None,
        resolution_limited: None,
    })
}

/// The built-in sheet scenes: the lattice and the continuum shell.
const LATTICE: &str = "mobius";
const CONTINUUM: &str = "mobius-continuum";

/// The built-in sheet scene `name` at `(a, m, k)`, compared with `ribbon`.
fn lattice_at(
    p: &LimitParams,
    name: &str,
    a: f64,
    rows: usize,
    k: f64,
    ribbon: &RibbonPoint,
) -> Result<LatticePoint, CheckError> {
    let t0 = Instant::now();
    let (base, source) = latcon_scene::load(name, &[]).map_err(|e| e.to_string())?;
    let scene = base
        .with_strip(a, rows)
        .with_stretchability(k)
        .with_gradient_tolerance(p.gradient_tolerance)
        .validated(&source)
        .map_err(|e| e.to_string())?;
    let control = latcon_scene::run::RunControl {
        mutant: p.mutant,
        ..Default::default()
    };
    let o = latcon_scene::run::run_scene_with(&scene, &source, &control)?;
    let grid = o
        .mesh
        .lattice
        .grid
        .ok_or("the Möbius mesh has no strip grid")?;
    let (psi_b, psi_s) = match &o.final_energies.continuum {
        Some(c) if name == CONTINUUM => (c.psi_b, c.psi_s),
        _ => (
            o.final_energies.lattice.psi_b,
            o.final_energies.lattice.psi_s,
        ),
    };
    let psi_b_over_k = psi_b / k;
    let x: Vec<[f64; 3]> = o.x.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
    let sheet = rulings::sheet_profile(&o.mesh.lattice.mesh, &x, &grid.centreline(), true);
    let mask = verdicts::RULING_MASK_CURVATURE;
    let against = |r: &Option<Profile>| r.as_ref().map(|r| rulings::compare(r, &sheet, mask));
    Ok(LatticePoint {
        rows,
        per_row: grid.per_row,
        aspect_ratio: grid.aspect_ratio(),
        stretchability: k,
        psi_b_over_k,
        stretch_fraction: psi_s / psi_b,
        converged: o.converged(),
        iterations: o.minimiser.as_ref().map_or(0, |r| r.iterations),
        ratio_wunderlich: psi_b_over_k / ribbon.wunderlich_limit,
        ratio_sadowsky: psi_b_over_k / ribbon.sadowsky_limit,
        rulings_wunderlich: against(&ribbon.profile_wunderlich),
        rulings_sadowsky: against(&ribbon.profile_sadowsky),
        seconds: t0.elapsed().as_secs_f64(),
    })
}

/// `Ψ_b/k` of the built-in `mobius-ribbon` scene at `a`, whether it
/// converged, and its ruling profile.
fn ribbon_energy(
    p: &LimitParams,
    a: f64,
    nodes: usize,
    energy: RibbonEnergy,
) -> Result<(f64, bool, Profile), CheckError> {
    let (base, source) = latcon_scene::load("mobius-ribbon", &[]).map_err(|e| e.to_string())?;
    let scene = Scene {
        mesh: MeshSpec {
            aspect_ratio: Some(a),
            ..base.mesh.clone()
        },
        ribbon: Some(RibbonSceneSpec {
            energy,
            nodes,
            ..base.ribbon.unwrap_or_default()
        }),
        ..base
    }
    // the penalties' round-off floor (docs/): energy converged to 12 digits
    .with_gradient_tolerance(1e-4)
    .validated(&source)
    .map_err(|e| e.to_string())?;
    let o = latcon_scene::run::ribbon::run_ribbon(&scene, &source, false, p.mutant)?;
    let nodes = &o.summary.centreline.nodes;
    let n = o.model.spec().nodes;
    let profile = rulings::ribbon_profile(
        o.x[..3 * n].chunks(3).map(|c| [c[0], c[1], c[2]]).collect(),
        &nodes.iter().map(|s| s.ruling_parameter).collect::<Vec<_>>(),
        &nodes.iter().map(|s| s.curvature).collect::<Vec<_>>(),
    );
    Ok((o.summary.energies.psi_b_over_k, o.converged(), profile))
}

/// The ribbon at `a` (module docs): Wunderlich is run unless its
/// extrapolation factor `W∞/S∞` is given.
fn ribbon_at(
    p: &LimitParams,
    a: f64,
    nodes: usize,
    factor: Option<f64>,
) -> Result<RibbonPoint, CheckError> {
    let t0 = Instant::now();
    let (s, c1, profile_sadowsky) = ribbon_energy(p, a, nodes, RibbonEnergy::Sadowsky)?;
    let t1 = t0.elapsed().as_secs_f64();
    let (s2, c2, _) = ribbon_energy(p, a, 2 * nodes, RibbonEnergy::Sadowsky)?;
    let t2 = t0.elapsed().as_secs_f64();
    let limit = verdicts::richardson(s, s2, 2.0);
    let (wunderlich, c3, factor, profile_wunderlich) = match factor {
        Some(f) => (None, true, f, None),
        None => {
            let (w, c, profile) = ribbon_energy(p, a, nodes, RibbonEnergy::Wunderlich)?;
            (Some(w), c, w / s, Some(profile))
        }
    };
    let t3 = t0.elapsed().as_secs_f64();
    Ok(RibbonPoint {
        aspect_ratio: a,
        nodes,
        sadowsky: s,
        sadowsky_fine: s2,
        sadowsky_limit: limit,
        wunderlich,
        wunderlich_limit: limit * factor,
        converged: c1 && c2 && c3,
        seconds: t3,
        seconds_sadowsky: t1,
        seconds_sadowsky_fine: t2 - t1,
        seconds_wunderlich: wunderlich.map(|_| t3 - t2),
        profile_wunderlich,
        profile_sadowsky: Some(profile_sadowsky),
    })
}

/// The lattice against the inextensible ribbon as `k → 0`.
pub struct InextensibleCheck;
impl Check for InextensibleCheck {
    type Params = NoKeys;
    type Output = LimitResults;
    const REQUIRES: Requirements = Requirements {
        mesh: &[MeshKind::Mobius],
        terms: &[LatticeTerms::All],
        method: Some(Method::Newton),
        what: "mesh.kind = mobius, model.terms = all, minimiser.method = newton (it minimises the `mobius` and `mobius-ribbon` scenes)",
    };
    fn run(
        scene: &Scene,
        _keys: &NoKeys,
        quick: bool,
        mutant: Option<Mutant>,
    ) -> Result<Self::Output, CheckError> {
        run_with(&LimitParams {
            mutant,
            ..LimitParams::from_scene(scene, quick)
        })
    }
    fn results(o: &Self::Output) -> &[CheckResult] {
        &o.results
    }
    fn section(o: &Self::Output) -> Section {
        inextensible_section(o)
    }
}

//! Continuation of equilibria in a parameter: follows a
//! branch of `∇ₓE(x; p) = 0` from a converged state, tracking the energy,
//! the Morse index and the lowest non-rigid eigenvalues, and reports folds
//! and bifurcations as typed [`BranchEvent`]s.
//!
//! Lives here: the parametric objective [`Family`], [`SoftScaled`] (the
//! family `E_stiff + e^{p − p₀} E_soft` of a splitting [`Objective`]: for
//! the lattice `E_b ∝ kθ = k`, so `p = ln k`), the options
//! [`ContinuationOptions`], the result [`Branch`] and [`continue_branch`].
//!
//! **Steps.** Natural-parameter steps first: `p ← p + Δp` with the tangent
//! predictor `x − Δp·b` (`H b = ∂ₚ∇E`) and Newton at fixed `p`. The driver
//! switches (for the rest of the branch) to pseudo-arclength where the
//! natural parameter stops being one: the tangent's parameter component
//! `|t_p|` falls below `switch_tangent`, the Morse index changes across a
//! natural step, or a natural step fails twice. A pseudo-arclength step
//! predicts `(x, p) + Δs·t` and corrects on the augmented system
//! `∇ₓE = 0`, `⟨t, (x, p) − (x₀, p₀)⟩ = Δs`, by Keller's bordered
//! elimination: two solves with one factorisation, `A a = −∇E`, `A b =
//! ∂ₚ∇E`, `δp = (−n − ⟨t_x, a⟩)/(t_p − ⟨t_x, b⟩)`, `δx = a − b δp`. The
//! inner product is `⟨u, v⟩ = θ u_x·v_x + u_p v_p`, `θ = 1/dim` (an
//! rms-displacement norm, so `t_p` does not shrink with the mesh size).
//!
//! **Solves.** `A = H + σI`, `σ = negative · max|H_ii|` (the Morse
//! tolerance of [`super::modes::ModeThresholds`]), factorised by a checked
//! sparse `LDLᵀ` (indefinite states occur past a fold); the rigid motions
//! ([`Family::zero_modes`]) are projected out of every right-hand side and
//! solution, so the system is the one on their complement, and a
//! near-zero soft mode (the Möbius band's sliding mode) is regularised by
//! `σ`. The same factorisation's negative pivots are the Morse index
//! (eigenvalues below `−σ`, Sylvester). Where the `LDLᵀ` breaks down the
//! shift is raised tenfold (up to three times) for the solve, and the
//! index is not reported for that point.
//!
//! **Events.** A *fold*: the oriented tangent's `t_p` changes sign between
//! two points; located at the extremum of the cubic Hermite interpolant of
//! `p(s)` through both points and their `t_p`, then refined to the root of
//! `t_p(s)` along pseudo-arclength points from the first (regula falsi). A *bifurcation*: a tracked
//! eigenvalue (or the Morse index) changes sign without a fold; located
//! where the linear interpolant of that eigenvalue in `p` vanishes.

mod events;

use events::{event, refine_fold};

use nalgebra::{DMatrix, SymmetricEigen};
use serde::{Deserialize, Serialize};

use super::inertia::{gershgorin, ShiftedLdlt};
use super::modes::{lowest_modes_of, ModeClass, ModesOptions};
use super::objective::Objective;
use super::run::{dot, norm, project_out};
use crate::energy::SymmetricCsc;

/// `E(x; p)`: an objective with a scalar parameter.
pub trait Family: Sync {
    fn dim(&self) -> usize;
    /// Value at `(x, p)`, the gradient `∇ₓE` into `g`, and the sparse
    /// Hessian `∇ₓ²E`; `None` without a Hessian.
    fn value_gradient_hessian(
        &self,
        x: &[f64],
        p: f64,
        g: &mut [f64],
    ) -> Option<(f64, SymmetricCsc)>;
    /// `∂ₚ∇ₓE` at `(x, p)` into `gp`.
    fn gradient_parameter_derivative(&self, x: &[f64], p: f64, gp: &mut [f64]);
    /// Orthonormal exact zero modes at `x` (rigid motions). Default none.
    fn zero_modes(&self, _x: &[f64]) -> Vec<Vec<f64>> {
        Vec::new()
    }
}

/// `E_stiff + e^{p − p₀} E_soft` of an objective that
/// [`splits`](Objective::splits), built at `p₀`: for a sheet whose soft
/// (bending) part is proportional to `k`, the energy at `k = e^p`.
pub struct SoftScaled<'a> {
    pub objective: &'a dyn Objective,
    /// The parameter at which `objective` is the energy.
    pub p0: f64,
}

impl SoftScaled<'_> {
    fn scale(&self, p: f64) -> f64 {
        (p - self.p0).exp()
    }
}

impl Family for SoftScaled<'_> {
    fn dim(&self) -> usize {
        self.objective.dim()
    }
    fn value_gradient_hessian(
        &self,
        x: &[f64],
        p: f64,
        g: &mut [f64],
    ) -> Option<(f64, SymmetricCsc)> {
        self.objective
            .value_gradient_hessian_scaled(x, g, Default::default(), self.scale(p))
    }
    fn gradient_parameter_derivative(&self, x: &[f64], p: f64, gp: &mut [f64]) {
        // ∂ₚ(E_stiff + s E_soft) = s ∇E_soft, ∇E_soft = ∇E(1) − ∇E(0)
        let s = self.scale(p);
        let mut g0 = vec![0.0; x.len()];
        let one = self.objective.value_gradient_scaled(x, gp, 1.0);
        let zero = self.objective.value_gradient_scaled(x, &mut g0, 0.0);
        if one.is_none() || zero.is_none() {
            gp.iter_mut().for_each(|v| *v = f64::NAN);
            return;
        }
        gp.iter_mut().zip(&g0).for_each(|(a, b)| *a = s * (*a - b));
    }
    fn zero_modes(&self, x: &[f64]) -> Vec<Vec<f64>> {
        self.objective.zero_modes(x)
    }
}

/// Options of [`continue_branch`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContinuationOptions {
    /// Where the branch should end; it also stops on leaving the interval
    /// between the start and this.
    pub p_end: f64,
    /// First step (in `p`, or arclength once switched).
    pub step: f64,
    pub min_step: f64,
    pub max_step: f64,
    pub max_points: usize,
    /// Corrector: `‖P∇ₓE‖₂ ≤ gradient_tolerance`.
    pub gradient_tolerance: f64,
    pub max_corrector_iterations: usize,
    /// Switch to pseudo-arclength below this `|t_p|`.
    pub switch_tangent: f64,
    /// Lowest non-rigid eigenvalues tracked at every point.
    pub eigenvalues: usize,
    /// `σ / max|H_ii|` of the solves and the Morse index.
    pub negative: f64,
}

impl Default for ContinuationOptions {
    fn default() -> Self {
        Self {
            p_end: 0.0,
            step: 0.1,
            min_step: 1e-6,
            max_step: 0.5,
            max_points: 200,
            gradient_tolerance: 1e-8,
            max_corrector_iterations: 15,
            switch_tangent: 0.5,
            eigenvalues: 3,
            negative: 1e-9,
        }
    }
}

/// How a point was reached.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StepKind {
    Start,
    Natural,
    Arclength,
}

/// One equilibrium on the branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BranchPoint {
    pub parameter: f64,
    pub energy: f64,
    pub gradient_norm: f64,
    /// `t_p` of the unit tangent, oriented along the branch.
    pub tangent_parameter: f64,
    pub step: StepKind,
    pub corrector_iterations: usize,
    /// Eigenvalues of `H` below `−σ` (`None`: the `LDLᵀ` broke down).
    pub morse_index: Option<usize>,
    /// The lowest non-rigid eigenvalues, ascending.
    pub eigenvalues: Vec<f64>,
    #[serde(skip)]
    pub x: Vec<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EventKind {
    /// The parameter turns back (`t_p` changes sign).
    Fold,
    /// An eigenvalue crosses zero without a fold.
    Bifurcation,
}

/// A fold or bifurcation between points `after` and `after + 1`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BranchEvent {
    pub kind: EventKind,
    /// Located parameter (module docs).
    pub parameter: f64,
    pub after: usize,
    pub morse_before: Option<usize>,
    pub morse_after: Option<usize>,
}

/// Why the branch ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "kind", content = "detail")]
pub enum BranchStop {
    ReachedEnd,
    /// The parameter left the interval between start and end.
    LeftRange,
    MaxPoints,
    /// The step fell below `min_step` (`detail`: the last failure).
    StepTooSmall(String),
}

/// A followed branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Branch {
    pub points: Vec<BranchPoint>,
    pub events: Vec<BranchEvent>,
    pub stop: BranchStop,
    /// First point reached by pseudo-arclength, if any.
    pub switched_at: Option<usize>,
}

impl Branch {
    pub fn folds(&self) -> impl Iterator<Item = &BranchEvent> {
        self.events.iter().filter(|e| e.kind == EventKind::Fold)
    }
    pub fn bifurcations(&self) -> impl Iterator<Item = &BranchEvent> {
        self.events
            .iter()
            .filter(|e| e.kind == EventKind::Bifurcation)
    }
}

/// Why no branch could be followed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ContinuationError {
    #[error("bad continuation input: {0}")]
    BadInput(String),
    #[error("the objective has no Hessian")]
    NoHessian,
    #[error("the start is not an equilibrium at p = {parameter}: {why}")]
    StartNotConverged { parameter: f64, why: String },
}

/// Deliberately wrong drivers, for the tests that must catch them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Variant {
    Correct,
    /// Natural-parameter steps only: cannot pass a fold.
    NaturalOnly,
    /// Folds located by the Hermite interpolant alone (no refinement).
    HermiteOnly,
}

/// Follows the branch through the equilibrium near `x0` at `p0` towards
/// `options.p_end` (module docs). The start is first corrected at `p0`.
///
/// # Errors
/// Bad options or start (dimension, non-finite), no Hessian, or a start
/// the corrector cannot bring to an equilibrium.
pub fn continue_branch(
    family: &dyn Family,
    x0: &[f64],
    p0: f64,
    options: &ContinuationOptions,
) -> Result<Branch, ContinuationError> {
    continue_variant(family, x0, p0, options, Variant::Correct)
}

pub(crate) fn continue_variant(
    family: &dyn Family,
    x0: &[f64],
    p0: f64,
    o: &ContinuationOptions,
    variant: Variant,
) -> Result<Branch, ContinuationError> {
    validate(family, x0, p0, o)?;
    let theta = 1.0 / family.dim().max(1) as f64;
    let direction = (o.p_end - p0).signum();
    let (lo, hi) = (p0.min(o.p_end), p0.max(o.p_end));
    let start = natural_corrector(family, x0.to_vec(), p0, o)
        .map_err(|why| ContinuationError::StartNotConverged { parameter: p0, why })?;
    let mut cur = analyse(family, start.0, p0, o, StepKind::Start, start.1)
        .ok_or(ContinuationError::NoHessian)?;
    orient(&mut cur, None, direction, theta);
    let mut branch = Branch {
        points: vec![cur.point.clone()],
        events: Vec::new(),
        stop: BranchStop::MaxPoints,
        switched_at: None,
    };
    let mut arclength = false;
    let mut ds = o.step;
    let mut natural_failures = 0;
    loop {
        if branch.points.len() >= o.max_points {
            branch.stop = BranchStop::MaxPoints;
            break;
        }
        let p = cur.point.parameter;
        if !arclength && (p - o.p_end).abs() <= 1e-14 * (1.0 + o.p_end.abs()) {
            branch.stop = BranchStop::ReachedEnd;
            break;
        }
        if ds < o.min_step {
            branch.stop = BranchStop::StepTooSmall(format!("at p = {p:e}"));
            break;
        }
        let attempt = if arclength {
            arclength_step(family, &cur, ds, o, theta)
        } else {
            let dp = direction * ds.min((o.p_end - p).abs());
            natural_step(family, &cur, dp, o)
        };
        let Some(mut next) = attempt else {
            ds *= 0.5;
            if !arclength {
                natural_failures += 1;
                if natural_failures >= 2 && variant != Variant::NaturalOnly {
                    arclength = true;
                }
            }
            continue;
        };
        orient(&mut next, Some(&cur), direction, theta);
        if !arclength && variant != Variant::NaturalOnly {
            let index_changed = next.point.morse_index != cur.point.morse_index;
            let turned = next.point.tangent_parameter * direction <= 0.0;
            if index_changed || turned {
                // redo this step by arclength: it may hide a fold
                arclength = true;
                continue;
            }
        }
        if arclength && branch.switched_at.is_none() {
            branch.switched_at = Some(branch.points.len());
        }
        let i = branch.points.len() - 1;
        if let Some(mut e) = event(&cur, &next, i, theta) {
            if e.kind == EventKind::Fold && variant != Variant::HermiteOnly {
                if let Some(p) = refine_fold(family, &cur, &next, o, theta) {
                    e.parameter = p;
                }
            }
            branch.events.push(e);
        }
        let iterations = next.point.corrector_iterations;
        let leaving = next.point.parameter < lo || next.point.parameter > hi;
        if !arclength
            && variant != Variant::NaturalOnly
            && next.point.tangent_parameter.abs() < o.switch_tangent
        {
            arclength = true;
        }
        branch.points.push(next.point.clone());
        cur = next;
        if leaving {
            let past_end = (cur.point.parameter - o.p_end) * direction >= 0.0;
            branch.stop = if past_end {
                BranchStop::ReachedEnd
            } else {
                BranchStop::LeftRange
            };
            break;
        }
        natural_failures = 0;
        if iterations <= 3 {
            ds = (ds * 1.5).min(o.max_step);
        }
    }
    Ok(branch)
}

fn validate(
    family: &dyn Family,
    x0: &[f64],
    p0: f64,
    o: &ContinuationOptions,
) -> Result<(), ContinuationError> {
    let bad = |s: String| Err(ContinuationError::BadInput(s));
    if x0.len() != family.dim() {
        return bad(format!(
            "start has {} values, the objective {}",
            x0.len(),
            family.dim()
        ));
    }
    if !x0.iter().all(|v| v.is_finite()) {
        return bad("start is not finite".into());
    }
    if !p0.is_finite() || !o.p_end.is_finite() || p0 == o.p_end {
        return bad(format!(
            "parameters p0 = {p0}, p_end = {} must be finite and different",
            o.p_end
        ));
    }
    let steps = [o.step, o.min_step, o.max_step, o.gradient_tolerance];
    if !steps.iter().all(|v| v.is_finite() && *v > 0.0) || o.min_step > o.max_step {
        return bad("steps and tolerance must be finite, > 0, min_step ≤ max_step".into());
    }
    if !(o.switch_tangent.is_finite() && (0.0..1.0).contains(&o.switch_tangent)) {
        return bad(format!(
            "switch_tangent = {} not in [0, 1)",
            o.switch_tangent
        ));
    }
    if !(o.negative.is_finite() && o.negative > 0.0) || o.max_points < 2 {
        return bad("negative must be > 0 and max_points ≥ 2".into());
    }
    Ok(())
}

/// A point with what the next step needs.
struct Analysed {
    point: BranchPoint,
    /// Unit tangent, `x` part (`t_p` is in the point).
    tangent_x: Vec<f64>,
}

/// Assembled state at `(x, p)`: gradient (rigid part removed), Hessian,
/// rigid span, and the factor of `A = H + σI`.
struct Linearised {
    energy: f64,
    gradient: Vec<f64>,
    hessian: SymmetricCsc,
    rigid: Vec<Vec<f64>>,
    factor: ShiftedLdlt,
    /// Morse index, if the factor is of the nominal shift.
    morse: Option<usize>,
}

fn linearise(
    family: &dyn Family,
    x: &[f64],
    p: f64,
    o: &ContinuationOptions,
) -> Option<Linearised> {
    let mut g = vec![0.0; x.len()];
    let (energy, hessian) = family.value_gradient_hessian(x, p, &mut g)?;
    if !energy.is_finite() || !g.iter().all(|v| v.is_finite()) {
        return None;
    }
    let rigid = family.zero_modes(x);
    project_out(&rigid, &mut g);
    let sigma = o.negative * hessian.max_abs_diagonal().max(f64::MIN_POSITIVE);
    let mut shift = sigma;
    for attempt in 0..4 {
        if let Ok(factor) = ShiftedLdlt::factor(&hessian, shift) {
            let morse = (attempt == 0).then_some(factor.negative_pivots);
            return Some(Linearised {
                energy,
                gradient: g,
                hessian,
                rigid,
                factor,
                morse,
            });
        }
        shift *= 10.0;
    }
    None
}

impl Linearised {
    /// `A⁻¹ v` on the complement of the rigid span.
    fn solve(&self, v: &mut [f64]) {
        project_out(&self.rigid, v);
        self.factor.solve_in_place(v);
        project_out(&self.rigid, v);
    }
    fn parameter_solve(&self, family: &dyn Family, x: &[f64], p: f64) -> Vec<f64> {
        let mut b = vec![0.0; x.len()];
        family.gradient_parameter_derivative(x, p, &mut b);
        self.solve(&mut b);
        b
    }
}

/// Newton at fixed `p`: the equilibrium and its iteration count.
fn natural_corrector(
    family: &dyn Family,
    mut x: Vec<f64>,
    p: f64,
    o: &ContinuationOptions,
) -> Result<(Vec<f64>, usize), String> {
    for it in 0..=o.max_corrector_iterations {
        let lin = linearise(family, &x, p, o).ok_or("no finite Hessian or no factorisation")?;
        let gn = norm(&lin.gradient);
        if gn <= o.gradient_tolerance {
            return Ok((x, it));
        }
        let mut d = lin.gradient.clone();
        lin.solve(&mut d);
        x.iter_mut().zip(&d).for_each(|(xi, di)| *xi -= di);
        if !x.iter().all(|v| v.is_finite()) {
            return Err("the corrector diverged".into());
        }
        if it == o.max_corrector_iterations {
            return Err(format!("|∇E| = {gn:e} after {it} Newton iterations"));
        }
    }
    Err("unreachable".into())
}

/// The point record at a converged `(x, p)`, with the unit tangent
/// `(−b, 1)/‖·‖` (orientation fixed later by [`orient`]).
fn analyse(
    family: &dyn Family,
    x: Vec<f64>,
    p: f64,
    o: &ContinuationOptions,
    step: StepKind,
    iterations: usize,
) -> Option<Analysed> {
    let lin = linearise(family, &x, p, o)?;
    let theta = 1.0 / x.len().max(1) as f64;
    let b = lin.parameter_solve(family, &x, p);
    let scale = (theta * dot(&b, &b) + 1.0).sqrt();
    let tangent_x: Vec<f64> = b.iter().map(|v| -v / scale).collect();
    let eigenvalues = lowest_non_rigid(&lin.hessian, &lin.rigid, o.eigenvalues);
    Some(Analysed {
        point: BranchPoint {
            parameter: p,
            energy: lin.energy,
            gradient_norm: norm(&lin.gradient),
            tangent_parameter: 1.0 / scale,
            step,
            corrector_iterations: iterations,
            morse_index: lin.morse,
            eigenvalues,
            x,
        },
        tangent_x,
    })
}

/// Orients `next`'s tangent along the branch: continuous with `prev`'s
/// (positive inner product), or along `direction` at the start.
fn orient(next: &mut Analysed, prev: Option<&Analysed>, direction: f64, theta: f64) {
    let along = match prev {
        Some(c) => {
            theta * dot(&c.tangent_x, &next.tangent_x)
                + c.point.tangent_parameter * next.point.tangent_parameter
        }
        None => direction * next.point.tangent_parameter,
    };
    if along < 0.0 {
        next.tangent_x.iter_mut().for_each(|v| *v = -*v);
        next.point.tangent_parameter = -next.point.tangent_parameter;
    }
}

/// The largest accepted correction, relative to the step: larger means the
/// corrector left for another branch.
const MAX_CORRECTION: f64 = 1.0;

fn natural_step(
    family: &dyn Family,
    cur: &Analysed,
    dp: f64,
    o: &ContinuationOptions,
) -> Option<Analysed> {
    let tp = cur.point.tangent_parameter;
    let p = cur.point.parameter + dp;
    // tangent predictor: dx/dp = t_x / t_p
    let pred: Vec<f64> = cur
        .point
        .x
        .iter()
        .zip(&cur.tangent_x)
        .map(|(x, t)| x + dp * t / tp)
        .collect();
    let (x, it) = natural_corrector(family, pred.clone(), p, o).ok()?;
    let theta = 1.0 / x.len().max(1) as f64;
    let moved = distance(&x, &pred, theta);
    let step = (theta * dot(&cur.tangent_x, &cur.tangent_x) / (tp * tp) + 1.0).sqrt() * dp.abs();
    if moved > MAX_CORRECTION * step {
        return None;
    }
    analyse(family, x, p, o, StepKind::Natural, it)
}

fn arclength_step(
    family: &dyn Family,
    cur: &Analysed,
    ds: f64,
    o: &ContinuationOptions,
    theta: f64,
) -> Option<Analysed> {
    let (x0, p0) = (&cur.point.x, cur.point.parameter);
    let (tx, tp) = (&cur.tangent_x, cur.point.tangent_parameter);
    let mut x: Vec<f64> = x0.iter().zip(tx).map(|(x, t)| x + ds * t).collect();
    let mut p = p0 + ds * tp;
    let pred = (x.clone(), p);
    for it in 0..=o.max_corrector_iterations {
        let lin = linearise(family, &x, p, o)?;
        let dx0: Vec<f64> = x.iter().zip(x0).map(|(a, b)| a - b).collect();
        let n = theta * dot(tx, &dx0) + tp * (p - p0) - ds;
        if norm(&lin.gradient) <= o.gradient_tolerance && n.abs() <= 1e-12 * (1.0 + ds) {
            let moved = (distance(&x, &pred.0, theta).powi(2) + (p - pred.1).powi(2)).sqrt();
            if moved > MAX_CORRECTION * ds {
                return None;
            }
            return analyse(family, x, p, o, StepKind::Arclength, it);
        }
        if it == o.max_corrector_iterations {
            return None;
        }
        let mut a = lin.gradient.clone();
        lin.solve(&mut a);
        a.iter_mut().for_each(|v| *v = -*v);
        let b = lin.parameter_solve(family, &x, p);
        let denominator = tp - theta * dot(tx, &b);
        if denominator == 0.0 || !denominator.is_finite() {
            return None;
        }
        let dp = (-n - theta * dot(tx, &a)) / denominator;
        x.iter_mut()
            .zip(a.iter().zip(&b))
            .for_each(|(xi, (ai, bi))| *xi += ai - bi * dp);
        p += dp;
        if !p.is_finite() || !x.iter().all(|v| v.is_finite()) {
            return None;
        }
    }
    None
}

/// `√θ ‖a − b‖₂`.
fn distance(a: &[f64], b: &[f64], theta: f64) -> f64 {
    (theta * a.iter().zip(b).map(|(p, q)| (p - q) * (p - q)).sum::<f64>()).sqrt()
}

/// The `n` lowest eigenvalues of `h` off the rigid span: dense (nalgebra)
/// for small problems, shift-invert Lanczos ([`lowest_modes_of`]) beyond.
fn lowest_non_rigid(h: &SymmetricCsc, rigid: &[Vec<f64>], n: usize) -> Vec<f64> {
    if n == 0 {
        return Vec::new();
    }
    let dim = h.n;
    if dim <= 64 {
        // push the rigid span above the spectrum: H + c ZZᵀ, c > λ_max
        let c = 2.0 * gershgorin(h) + 1.0;
        let mut m = DMatrix::from_fn(dim, dim, |r, k| h.get(r, k));
        for z in rigid {
            for r in 0..dim {
                for k in 0..dim {
                    m[(r, k)] += c * z[r] * z[k];
                }
            }
        }
        let mut e: Vec<f64> = SymmetricEigen::new(m).eigenvalues.iter().copied().collect();
        e.sort_by(f64::total_cmp);
        e.truncate(n.min(dim - rigid.len()));
        return e;
    }
    let want = (n + rigid.len()).min(dim);
    match lowest_modes_of(h, rigid, want, &ModesOptions::default()) {
        Ok(m) => m
            .modes
            .iter()
            .filter(|m| m.class != ModeClass::Rigid)
            .map(|m| m.eigenvalue)
            .take(n)
            .collect(),
        Err(_) => Vec::new(),
    }
}

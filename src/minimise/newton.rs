//! Newton's method with a sparse Cholesky factorisation, made robust for
//! nonconvex energies by an adaptive Levenberg shift.
//!
//! Lives here: [`newton`], [`NewtonParams`], [`PsdProjection`], and the
//! shifted sparse Cholesky solver that reuses one symbolic factorisation.
//!
//! Each iteration solves `(H + λI) d = −P g` with the exact sparse Hessian
//! `H` (faer's supernodal/simplicial `LLᵀ`; the symbolic analysis, with
//! whichever of AMD and nested dissection (`ordering.rs`) factors in
//! fewer flops, is done once, since the pattern is fixed, and redone only
//! if the pattern changes), then backtracks along `d` (Armijo,
//! [`armijo_backtracking`], starting at `α = 1`). The shift `λ` adapts:
//!
//! * it never falls below `λ_min = shift_floor · max_i |H_ii|`;
//! * while the factorisation fails (`H + λI` not positive definite) or `d`
//!   is not a descent direction (`(Pg)ᵀd ≥ 0`), `λ ← shift_increase · λ`
//!   — the smallest such rung of the ladder `λ·q^j` is found by a search
//!   that guesses the rung of the last raised shift, gallops up and
//!   bisects down ([`smallest_rung`]): the same shift as the walk up one
//!   rung at a time, in fewer factorisations;
//! * after a full step (`α = 1` accepted), `λ ← max(λ / shift_decrease,
//!   λ_min)`; after a cut step it is kept.
//!
//! Near a nondegenerate minimum `λ` thus falls to `λ_min` (or a decade or
//! two above it, if round-off along the zero modes makes `H + λ_min I` fail
//! to factor) and the steps are
//! Newton steps to relative accuracy `λ_min / μ_min` (`μ_min` the smallest
//! nonzero Hessian eigenvalue), which gives quadratic convergence. This is
//! the fix docs/design.md §7 records: per-stencil PSD projection alone converged
//! only linearly near the minimum (a projected Hessian is not the
//! Hessian), the exact Hessian with an adaptive shift quadratically.
//! Projection is still offered as a globaliser far from the minimum
//! ([`PsdProjection`]), default off.
//!
//! **Rigid-body zero modes.** Nothing is pinned; rigid modes are projected
//! out of the step and the shift keeps the factorisation definite. With `Z`
//! the orthonormal basis from [`Objective::zero_modes`] and
//! `P = I − Z Zᵀ`, the right-hand side is `−P g` and the solution is
//! projected again, `d ← P d`, so a step never moves the body rigidly (for
//! a free sheet the centroid stays where it started) and the rounding
//! error that `(H + λ_min I)⁻¹` amplifies by `1/λ_min` along the null space
//! is removed. The descent test uses `P g`. The stopping test uses the full
//! `‖g‖₂` (for an invariant energy `Z ᵀg = 0` anyway).
//!
//! **Globalisation at small bending stiffness** (issue 10). Where the
//! smallest Hessian eigenvalues are `~k` (near-isometric modes of a thin
//! sheet), full steps along them stretch at second order and the plain
//! line search cuts them: 171 iterations at k = 1e-6 on the a = 4π,
//! m = 16 Möbius band. Three remedies, combinable, for objectives that
//! split into stretching and the rest ([`Objective::splits`]):
//!
//! * the **stretching corrector** ([`NewtonParams::corrector`], default
//!   on; `newton_corrector.rs`): a rejected step is corrected by a
//!   Gauss–Newton step on the stretching gradient at the trial point and
//!   searched along the arc `x + α d + α² c`, with extrapolation past
//!   accepted full steps;
//! * the **stiffness homotopy** ([`NewtonParams::homotopy`], default on;
//!   `newton_homotopy.rs`): stages with the bending part scaled up by
//!   decades, warm-started, recorded in [`MinimiseResult::homotopy`];
//! * the **trust region** ([`Globalisation::TrustRegion`]; `newton_tr.rs`)
//!   in the per-vertex max-displacement norm, instead of the line search.
//!
//! The shift falls by `shift_decrease = 1000` after a full step (it was
//! 10: after a homotopy stage change or an indefinite start the shift then
//! took up to 8 iterations to return to `λ_min`). The manual's Newton
//! section records the measurements that chose these defaults. Objectives
//! without the split get the plain shifted Newton with either
//! globalisation.
//!
//! If the search fails, the step is recomputed with `λ` raised to at least
//! `max_i |H_ii|` (a short, gradient-like step), up to `line_search_retries`
//! times, before the run stops with [`StopReason::LineSearchFailed`] (or
//! [`StopReason::NonFinite`] if every trial of the last search was
//! non-finite).

use std::sync::Arc;

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::{LltRef, SymbolicCholesky};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, MatMut, Par, Side};
use serde::{Deserialize, Serialize};

use super::krylov::KrylovParams;
use super::line_search::{armijo_backtracking, ArmijoParams, ArmijoStep};
use super::linear_solve::{LinearSolver, StepSolver, KRYLOV_ABOVE_VERTICES};
pub use super::newton_corrector::CorrectorParams;
pub use super::newton_homotopy::{HomotopyParams, HomotopyStage};
pub use super::newton_tr::TrustRegionParams;
use super::objective::Objective;
use super::observer::{FnObserver, Observer};
use super::report::{HistoryEntry, MinimiseResult, StopCriteria, StopReason};
use super::run::{all_finite, dot, norm, project_out, Run};
use crate::energy::{HessianOptions, SymmetricCsc};

/// When to replace the exact Hessian by its per-stencil PSD projection
/// ([`HessianOptions::project_psd`]).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PsdProjection {
    /// Always the exact Hessian (quadratic convergence near the minimum).
    #[default]
    Never,
    /// Projected while `‖g‖₂ > until_gradient_norm`, exact afterwards.
    FarFromMinimum { until_gradient_norm: f64 },
    /// Always projected (converges only linearly near a minimum whose
    /// Hessian has negative local contributions).
    Always,
}

impl PsdProjection {
    /// Whether to project at a point with gradient norm `gradient_norm`.
    pub fn wanted(self, gradient_norm: f64) -> bool {
        match self {
            PsdProjection::Never => false,
            PsdProjection::FarFromMinimum {
                until_gradient_norm,
            } => gradient_norm > until_gradient_norm,
            PsdProjection::Always => true,
        }
    }
}

/// Parameters of [`newton`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct NewtonParams {
    /// Hessian model (default: exact).
    pub psd_projection: PsdProjection,
    /// `λ_min / max_i |H_ii|` (> 0).
    pub shift_floor: f64,
    /// Factor raising `λ` after a failed factorisation or non-descent step.
    pub shift_increase: f64,
    /// Factor lowering `λ` after a full step.
    pub shift_decrease: f64,
    /// Shift increases allowed in one iteration before giving up.
    pub max_shift_increases: usize,
    /// Recomputations with a large shift after a failed line search.
    pub line_search_retries: usize,
    /// The backtracking search.
    pub line_search: ArmijoParams,
    /// How a step is made acceptable far from the minimum.
    pub globalisation: Globalisation,
    /// Apply the stretching corrector to a rejected step (objectives with a
    /// stiff/soft split, [`Objective::splits`]; ignored otherwise).
    pub corrector: bool,
    /// Parameters of the corrector.
    pub corrector_params: CorrectorParams,
    /// Parameters of the trust region.
    pub trust_region: TrustRegionParams,
    /// Solve a sequence of stiffer problems first (objectives with a split).
    pub homotopy: bool,
    /// Parameters of the homotopy.
    pub homotopy_params: HomotopyParams,
    /// Direct (Cholesky) or Krylov (PCG) step solve.
    pub linear_solver: LinearSolver,
    /// `auto` solves by Krylov from this many vertices on.
    pub krylov_above_vertices: usize,
    /// Parameters of the Krylov solve.
    pub krylov: KrylovParams,
}

/// How Newton's step is globalised.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Globalisation {
    /// Shifted Newton direction, Armijo backtracking along it.
    #[default]
    LineSearch,
    /// Trust region in the per-vertex maximum-displacement norm, the shift
    /// `λ` fitted to the radius (Moré–Sorensen), see `newton_tr.rs`.
    TrustRegion,
}

impl Globalisation {
    /// Every globalisation, in a fixed order.
    pub const ALL: [Globalisation; 2] = [Self::LineSearch, Self::TrustRegion];

    pub fn as_str(self) -> &'static str {
        match self {
            Globalisation::LineSearch => "line-search",
            Globalisation::TrustRegion => "trust-region",
        }
    }
}

impl Default for NewtonParams {
    fn default() -> Self {
        Self {
            psd_projection: PsdProjection::Never,
            shift_floor: 1e-12,
            shift_increase: 10.0,
            shift_decrease: 1e3,
            max_shift_increases: 60,
            line_search_retries: 2,
            line_search: ArmijoParams::default(),
            globalisation: Globalisation::LineSearch,
            corrector: true,
            corrector_params: CorrectorParams::default(),
            trust_region: TrustRegionParams::default(),
            homotopy: true,
            homotopy_params: HomotopyParams::default(),
            linear_solver: LinearSolver::Auto,
            krylov_above_vertices: KRYLOV_ABOVE_VERTICES,
            krylov: KrylovParams::default(),
        }
    }
}

/// Sparse Cholesky of `H + λI` for a fixed pattern: the lower triangle's
/// pattern and symbolic factorisation are kept, only values change; the
/// factor's storage and the workspaces are allocated once and reused by
/// every factorisation (measured on the a = 4π, m = 16 band: 21 ms per
/// sequential factorisation into reused storage against 40–60 ms for
/// faer's allocating `Llt` with its 2-thread global parallelism,
/// `cargo bench -p latcon-lattice --bench ordering`).
pub(crate) struct ShiftedCholesky {
    pattern: SymbolicSparseColMat<usize>,
    symbolic: Arc<SymbolicCholesky<usize>>,
    /// Lower-triangle values of `H`.
    lower: Vec<f64>,
    /// Scratch for `H + λI`.
    shifted: Vec<f64>,
    /// Values of the factor `L` of the last factorisation.
    factor: Vec<f64>,
    /// Whether `factor` holds a successful factorisation.
    factored: bool,
    /// Workspace of the numeric factorisation.
    work: MemBuffer,
    /// Workspace of the triangular solves.
    solve_work: MemBuffer,
    /// Symbolic factorisations done so far.
    pub symbolic_factorisations: usize,
    /// The fill-reducing ordering of the symbolic factorisation.
    pub ordering: super::ordering::Ordering,
}

/// The factorisations run on one thread: sweeps run cases in parallel, and
/// on 2 shared cores faer's parallel factorisation was slower (above).
const PAR: Par = Par::Seq;

impl ShiftedCholesky {
    /// Symbolic analysis of `h`'s pattern (values loaded too).
    pub fn new(h: &SymmetricCsc) -> Self {
        let (col_ptr, rows, lower) = h.lower_triangle(|r| r);
        let pattern = SymbolicSparseColMat::new_checked(h.n, h.n, col_ptr, None, rows);
        let (symbolic, ordering) = super::ordering::symbolic_cholesky(pattern.as_ref(), h)
            .expect("symbolic Cholesky: out of memory or index overflow");
        let mut this = Self::with_symbolic(pattern, Arc::new(symbolic), lower, 1);
        this.ordering = ordering;
        this
    }

    fn with_symbolic(
        pattern: SymbolicSparseColMat<usize>,
        symbolic: Arc<SymbolicCholesky<usize>>,
        lower: Vec<f64>,
        symbolic_factorisations: usize,
    ) -> Self {
        let work =
            MemBuffer::new(symbolic.factorize_numeric_llt_scratch::<f64>(PAR, Default::default()));
        let solve_work = MemBuffer::new(symbolic.solve_in_place_scratch::<f64>(1, PAR));
        Self {
            pattern,
            factor: vec![0.0; symbolic.len_val()],
            factored: false,
            symbolic,
            shifted: lower.clone(),
            lower,
            work,
            solve_work,
            symbolic_factorisations,
            ordering: super::ordering::Ordering::AmdScalar,
        }
    }

    /// Loads the values of `h`; redoes the symbolic analysis only if the
    /// pattern differs from the stored one.
    pub fn load(&mut self, h: &SymmetricCsc) {
        let (col_ptr, rows, lower) = h.lower_triangle(|r| r);
        if col_ptr != self.pattern.col_ptr() || rows != self.pattern.row_idx() {
            let count = self.symbolic_factorisations;
            *self = Self::new(h);
            self.symbolic_factorisations += count;
        } else {
            self.lower = lower;
            self.factored = false;
        }
    }

    /// A solver for another matrix with the same pattern, sharing this
    /// one's symbolic analysis (values of `h` loaded).
    pub fn sibling(&self, h: &SymmetricCsc) -> Self {
        let (_, _, lower) = h.lower_triangle(|r| r);
        debug_assert_eq!(lower.len(), self.lower.len());
        let mut sibling =
            Self::with_symbolic(self.pattern.clone(), self.symbolic.clone(), lower, 0);
        sibling.ordering = self.ordering;
        sibling
    }

    /// Numeric factorisation of `H + shift·I` into the stored factor;
    /// `false` if not positive definite (a pivot ≤ 0 or NaN).
    pub fn factor(&mut self, shift: f64) -> bool {
        self.shifted.copy_from_slice(&self.lower);
        let col_ptr = self.pattern.col_ptr();
        for c in 0..col_ptr.len() - 1 {
            // rows are sorted and the diagonal is present: it comes first
            self.shifted[col_ptr[c]] += shift;
        }
        let mat = SparseColMatRef::new(self.pattern.as_ref(), &self.shifted);
        self.factored = self
            .symbolic
            .factorize_numeric_llt::<f64>(
                &mut self.factor,
                mat,
                Side::Lower,
                LltRegularization::default(),
                PAR,
                MemStack::new(&mut self.work),
                Default::default(),
            )
            .is_ok();
        self.factored
    }

    /// Solves `(H + shift·I) x = b` in place with the last successful
    /// factorisation.
    ///
    /// # Panics
    /// If the last [`ShiftedCholesky::factor`] failed or none was made.
    pub fn solve_in_place(&mut self, b: &mut [f64]) {
        assert!(self.factored, "solve without a successful factorisation");
        let n = b.len();
        LltRef::new(&self.symbolic, &self.factor).solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(b, n, 1),
            PAR,
            MemStack::new(&mut self.solve_work),
        );
    }
}

/// Minimises `obj` from `x0` by shifted Newton with Armijo backtracking.
///
/// * `obj` must provide a sparse Hessian with a fixed pattern; without one
///   the run stops at iteration 0 with [`StopReason::NoHessian`] (unless
///   `x0` already converged).
/// * `stop` — the stopping criteria; `observer` is called once per
///   recorded iteration (iteration 0 is the start).
///
/// Returns the final point, its stop reason and the per-iteration history;
/// energies never increase beyond the line search's round-off allowance.
/// `hessian_evaluations` counts assemblies, `factorisations` numeric
/// Cholesky attempts (failed shifts included).
///
/// # Panics
/// If `x0.len() != obj.dim()`.
pub fn newton(
    obj: &dyn Objective,
    x0: Vec<f64>,
    stop: &StopCriteria,
    params: &NewtonParams,
    observer: &mut dyn FnMut(&HistoryEntry),
) -> MinimiseResult {
    newton_observed(obj, x0, stop, params, &mut FnObserver(observer))
}

/// [`newton`] with a full [`Observer`] (checkpoints, interrupts).
pub fn newton_observed(
    obj: &dyn Objective,
    x0: Vec<f64>,
    stop: &StopCriteria,
    params: &NewtonParams,
    observer: &mut dyn Observer,
) -> MinimiseResult {
    assert_eq!(x0.len(), obj.dim(), "x0 has the wrong length");
    if params.homotopy && obj.splits() {
        return super::newton_homotopy::newton_homotopy(obj, x0, stop, params, observer);
    }
    let mut run = Run::new(super::Method::Newton, stop, observer).stall_without_progress();
    let mut x = x0;
    let mut g = vec![0.0; x.len()];
    let Some((mut energy, mut h)) = assemble(
        obj,
        &x,
        &mut g,
        params.psd_projection,
        f64::INFINITY,
        &mut run,
    ) else {
        let energy = obj.value_gradient(&x, &mut g);
        run.evaluations += 1;
        let reason = run
            .record(0, energy, &g, &x)
            .unwrap_or(StopReason::NoHessian);
        return run.finish(x, reason);
    };
    if let Some(reason) = run.record(0, energy, &g, &x) {
        return run.finish(x, reason);
    }
    if !all_finite(&h.values) {
        return run.finish(x, StopReason::NonFinite);
    }
    let mut stepper = Stepper::new(&h, params);
    let mut iteration = 0;
    loop {
        let accepted = match stepper.step(obj, &x, energy, &g, h, &mut run) {
            Ok(step) => step,
            Err(reason) => return run.finish(x, reason),
        };
        iteration += 1;
        x = accepted.x;
        let hint = norm(&g);
        match assemble(obj, &x, &mut g, params.psd_projection, hint, &mut run) {
            Some((e, hess)) => (energy, h) = (e, hess),
            None => return run.finish(x, StopReason::NoHessian),
        }
        if let Some(reason) = run.record(iteration, energy, &g, &x) {
            return run.finish(x, reason);
        }
        if !all_finite(&h.values) {
            return run.finish(x, StopReason::NonFinite);
        }
    }
}

/// What a Newton run carries from one iteration to the next: the
/// factorisation (with its symbolic analysis), the shift `λ`, the trust
/// radius and the corrector's solver.
pub(super) struct Stepper<'p> {
    pub(super) solver: StepSolver,
    pub(super) shift: f64,
    pub(super) params: &'p NewtonParams,
    /// Trust radius (per-vertex max norm); `∞` until a step fails.
    pub(super) radius: f64,
    /// The corrector's factorisation of `H_stiff + σI` (same pattern).
    pub(super) stiff: Option<StepSolver>,
    /// The corrector's shift `σ`.
    pub(super) stiff_shift: f64,
    /// Corrections computed and corrected steps accepted.
    pub(super) corrections: usize,
    pub(super) corrections_accepted: usize,
    /// The last shift that had to be raised from the ladder's first rung
    /// (the guess of the next search, [`Stepper::direction`]).
    pub(super) recovery_shift: f64,
}

impl<'p> Stepper<'p> {
    pub(super) fn new(h: &SymmetricCsc, params: &'p NewtonParams) -> Self {
        Self {
            solver: StepSolver::new(h, params),
            shift: 0.0,
            params,
            radius: f64::INFINITY,
            stiff: None,
            stiff_shift: 0.0,
            corrections: 0,
            corrections_accepted: 0,
            recovery_shift: 0.0,
        }
    }

    /// One globalised step, as [`NewtonParams::globalisation`] and
    /// [`NewtonParams::corrector`] say. It takes the Hessian: the line
    /// search frees it once the solver holds it (at 10⁶ vertices a Hessian
    /// is ~0.9 KB/vertex, and the corrector's step is the run's peak).
    pub(super) fn step(
        &mut self,
        obj: &dyn Objective,
        x: &[f64],
        energy: f64,
        g: &[f64],
        h: SymmetricCsc,
        run: &mut Run<'_>,
    ) -> Result<ArmijoStep, StopReason> {
        match self.params.globalisation {
            Globalisation::LineSearch => self.step_line_search(obj, x, energy, g, h, run),
            Globalisation::TrustRegion => self.step_trust_region(obj, x, energy, g, &h, run),
        }
    }

    /// One globalised step from `x` (energy, gradient `g`, Hessian `h`):
    /// the shifted, projected Newton direction, Armijo backtracking, the
    /// shift update of the module doc. Fails with
    /// [`StopReason::LineSearchFailed`] if no acceptable step was found after
    /// `line_search_retries` recomputations (or no descent direction), with
    /// [`StopReason::NonFinite`] if the last search saw only non-finite
    /// trials.
    fn step_line_search(
        &mut self,
        obj: &dyn Objective,
        x: &[f64],
        energy: f64,
        g: &[f64],
        h: SymmetricCsc,
        run: &mut Run<'_>,
    ) -> Result<ArmijoStep, StopReason> {
        let params = self.params;
        let corrector = params.corrector && obj.splits();
        let modes = obj.zero_modes(x);
        let max_diag = h.max_abs_diagonal();
        let floor = params.shift_floor * if max_diag > 0.0 { max_diag } else { 1.0 };
        self.shift = self.shift.max(floor);
        self.solver.load(&h);
        drop(h);
        let mut pg = g.to_vec();
        project_out(&modes, &mut pg);
        let mut failure = StopReason::LineSearchFailed;
        for _ in 0..=params.line_search_retries {
            let (d, slope) = self
                .direction(&pg, &modes, run)
                .ok_or(StopReason::LineSearchFailed)?;
            // the line search solves nothing more with this shift: a
            // retry refactors at a raised one, an accepted step loads the
            // next Hessian (the Krylov preconditioner off the corrector's
            // and the next assembly's peak)
            self.solver.release_factor();
            let ls = if corrector {
                self.arc_search(obj, x, energy, slope, &d, &modes, run)
            } else {
                armijo_backtracking(obj, x, energy, slope, &d, 1.0, &params.line_search)
            };
            run.evaluations += ls.evaluations;
            match ls.outcome {
                Ok(step) => {
                    if step.step >= 1.0 {
                        self.shift = (self.shift / params.shift_decrease).max(floor);
                    }
                    return Ok(step);
                }
                Err(why) => failure = why.into(),
            }
            self.shift = self.shift.max(max_diag) * params.shift_increase;
        }
        Err(failure)
    }

    /// The shifted Newton direction `d = −P (H + λI)⁻¹ P g` and its slope
    /// `(Pg)ᵀd < 0` for the smallest shift on the ladder `λ, λ·q, λ·q², …`
    /// (`q = shift_increase`, at most `max_shift_increases` rungs up) at
    /// which the factorisation succeeds and `d` descends; `None` if no rung
    /// does. The rung is found by [`smallest_rung`] from a guess (the rung
    /// of the shift that last had to be raised): the same shift, and so the
    /// same step, as walking up the ladder one rung at a time, in
    /// logarithmically many factorisations (a failed factorisation of an
    /// indefinite Hessian costs as much as a successful one; walking up
    /// from the floor took 10 after each homotopy stage change).
    pub(super) fn direction(
        &mut self,
        pg: &[f64],
        modes: &[Vec<f64>],
        run: &mut Run<'_>,
    ) -> Option<(Vec<f64>, f64)> {
        let q = self.params.shift_increase;
        // the rungs, by repeated multiplication as the walk computed them
        let mut ladder = Vec::with_capacity(self.params.max_shift_increases + 2);
        let mut l = self.shift;
        for _ in 0..=self.params.max_shift_increases {
            ladder.push(l);
            l = if l > 0.0 { l * q } else { f64::EPSILON };
        }
        let top = ladder.len() - 1;
        let guess = ladder
            .iter()
            .position(|&l| l >= self.recovery_shift * (1.0 - 1e-12))
            .unwrap_or(top);
        let mut found: Option<(usize, Vec<f64>, f64)> = None;
        let mut held = None;
        let rung = smallest_rung(top, guess, |j| {
            run.factorisations += 1;
            held = None;
            if !self.solver.factor(ladder[j]) {
                return false;
            }
            held = Some(j);
            let mut d: Vec<f64> = pg.iter().map(|v| -v).collect();
            if !self.solver.solve(&mut d, modes, run) {
                return false;
            }
            project_out(modes, &mut d);
            let slope = dot(pg, &d);
            let ok = all_finite(&d) && slope < 0.0;
            if ok {
                found = Some((j, d, slope));
            }
            ok
        });
        let Some(j) = rung else {
            self.shift = l;
            return None;
        };
        let (fj, d, slope) = found.filter(|f| f.0 == j)?;
        debug_assert_eq!(fj, j);
        if held != Some(j) {
            // the solver must hold the factor of the shift returned
            run.factorisations += 1;
            if !self.solver.factor(ladder[j]) {
                return None;
            }
        }
        if j > 0 {
            self.recovery_shift = ladder[j];
        }
        self.shift = ladder[j];
        Some((d, slope))
    }
}

/// The smallest rung `j ≤ top` at which `works(j)` holds, for a predicate
/// that is monotone in `j` (false below some rung, true from it on), by
/// probing `0`, then `guess − 1` and `guess`, then galloping up (distance
/// doubling) or bisecting down. With a right guess that is three probes;
/// the walk `0, 1, 2, …` needed `j + 1`. `None` if even `top` fails.
pub(super) fn smallest_rung(
    top: usize,
    guess: usize,
    mut works: impl FnMut(usize) -> bool,
) -> Option<usize> {
    if works(0) {
        return Some(0);
    }
    let (mut lo, mut hi) = (0usize, None::<usize>);
    let guess = guess.clamp(1, top.max(1));
    let mut next = if guess > 1 { guess - 1 } else { 1 };
    let mut stride = 1;
    loop {
        if next > top || next <= lo {
            break;
        }
        if works(next) {
            hi = Some(next);
        } else {
            lo = next;
        }
        next = match hi {
            Some(h) if h == lo + 1 => return Some(h),
            Some(h) => lo + (h - lo) / 2,
            None if lo == guess - 1 && guess > 1 => guess,
            None => {
                let n = lo + stride;
                stride *= 2;
                n.min(top)
            }
        };
        if hi.is_none() && lo == top {
            return None;
        }
    }
    hi
}

/// Value, gradient (into `g`) and Hessian at `x`, projected as `policy`
/// says for the gradient norm found there. The projection flag is first
/// guessed from `hint` (the previous gradient norm) and the Hessian
/// reassembled only if the guess was wrong.
pub(super) fn assemble(
    obj: &dyn Objective,
    x: &[f64],
    g: &mut [f64],
    policy: PsdProjection,
    hint: f64,
    run: &mut Run<'_>,
) -> Option<(f64, SymmetricCsc)> {
    let guess = policy.wanted(hint);
    let (e, h) = obj.value_gradient_hessian(x, g, HessianOptions { project_psd: guess })?;
    run.evaluations += 1;
    run.hessian_evaluations += 1;
    let wanted = policy.wanted(norm(g));
    if wanted == guess {
        return Some((e, h));
    }
    run.evaluations += 1;
    run.hessian_evaluations += 1;
    obj.value_gradient_hessian(
        x,
        g,
        HessianOptions {
            project_psd: wanted,
        },
    )
}

#[cfg(test)]
mod tests;

//! The lowest eigenpairs of an objective's Hessian at any state, with the
//! rigid motions separated, every mode classified, the Morse index and a
//! condition estimate (docs/design.md §7).
//!
//! Lives here: [`lowest_modes`] (from an [`Objective`] and a state) and
//! [`lowest_modes_of`] (from an assembled Hessian), their options
//! [`ModesOptions`] with the classification thresholds [`ModeThresholds`]
//! (declared once, relative to `s = max_i |H_ii|`), and the result
//! [`Modes`] (serde). The Krylov engine is `lanczos.rs`, the inertia count
//! `inertia.rs`.
//!
//! **Shift-invert.** `H + σI` is factorised by the sparse Cholesky of
//! Newton ([`ShiftedCholesky`], one symbolic analysis) with `σ =
//! options.shift · s`, raised tenfold until the factorisation succeeds,
//! i.e. until `−σ` lies below the whole spectrum (for an indefinite `H`,
//! `σ > −λ_min`; the shift is always positive, the target `−σ` always
//! below the spectrum). The largest eigenvalues `θ = 1/(λ + σ)` of
//! `(H + σI)⁻¹` are then exactly the lowest `λ` of `H`, in order. Block
//! Lanczos (block 4, full reorthogonalisation, Rayleigh–Ritz on the whole
//! basis) finds them; each returned eigenvalue is the Rayleigh quotient
//! `vᵀHv` of its vector and its residual `‖Hv − λv‖₂` is computed with `H`
//! itself.
//!
//! **Rigid motions.** The span `Z` of the rigid motions at `x` (3
//! translations and 3 infinitesimal rotations about the centroid,
//! [`Objective::zero_modes`], orthonormal) is known exactly. Lanczos runs
//! on its orthogonal complement (`P = I − ZZᵀ` before and after every
//! solve), so it never spends its basis on them; the rigid modes are the
//! eigenvectors of the `6 × 6` block `ZᵀHZ` and are reported with their
//! Rayleigh quotients. At an equilibrium of an invariant energy `HZ = 0`
//! and the split is exact; away from one (a rigid rotation of a
//! pre-stressed state changes the energy at second order,
//! `uᵀHu = −gᵀΩ²x`) the rigid block and the complement couple, and the
//! projected shift-inverted operator would no longer be that of `H`: the
//! span is therefore deflated only where it is invariant, `max_i ‖H z_i‖
//! ≤ rigid_invariance · s` (recorded as `rigid_coupling`); elsewhere
//! Lanczos runs on the whole space and rigid modes are recognised by
//! their overlap. Convergence is tested on the deflated residual
//! `‖P(Hv − λv)‖ ≤ residual_tolerance · s`; the reported residual is the
//! full one.
//!
//! **Classification** ([`ModeClass`], thresholds in [`ModeThresholds`]):
//! *rigid* if `‖Zᵀv‖² ≥ rigid_overlap`; otherwise *unstable* if
//! `λ < −negative · s`, *soft* if `λ ≤ soft · s`, *stiff* above.
//!
//! **Morse index**: eigenvalues below `−negative · s`, by the inertia of
//! an `LDLᵀ` of `H + negative · s · I` ([`index_by_inertia`]); if that
//! factorisation breaks down, counted from the eigenvalues Lanczos
//! computed — on the complement of the deflated rigid span (the rigid
//! block's modes, zero by construction, are not part of it), or on the
//! whole space where the span is not deflated — as
//! [`MorseMethod::SpectrumSlice`] when the largest of them is `≥ −negative
//! · s` (the slice then holds every eigenvalue below), else
//! [`MorseMethod::SpectrumSliceLowerBound`], a lower bound. The method is
//! recorded.
//!
//! **Condition estimate** `λ_max / λ_min`, `λ_min` the lowest non-rigid
//! eigenvalue (when positive) and `λ_max` the largest Ritz value of `PHP`
//! after 40 Lanczos vectors (a lower bound that converges fast at the edge
//! of the spectrum); the Gershgorin bound `max_i Σ_j |H_ij| ≥ λ_max` is
//! recorded too.

use serde::{Deserialize, Serialize};

use super::inertia::{gershgorin, index_by_inertia, MorseIndex, MorseMethod};
use super::lanczos::largest_eigenpairs;
use super::newton::ShiftedCholesky;
use super::objective::Objective;
use super::run::{dot, norm, project_out};
use crate::energy::SymmetricCsc;

/// Thresholds of the classification, relative to `s = max_i |H_ii|`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ModeThresholds {
    /// `λ < −negative · s`: unstable (and counted by the Morse index).
    pub negative: f64,
    /// `|λ| ≤ soft · s` (and not rigid): a soft mode.
    pub soft: f64,
    /// `‖Zᵀv‖² ≥ rigid_overlap`: a rigid mode.
    pub rigid_overlap: f64,
}

impl Default for ModeThresholds {
    /// `negative = 1e-9` (the stability test's shift), `soft = 1e-6`
    /// (measured on the lattice Möbius band: the sliding mode at ~1e-10 s,
    /// the next at ≥ 1e-4 s), `rigid_overlap = 0.5`.
    fn default() -> Self {
        Self {
            negative: 1e-9,
            soft: 1e-6,
            rigid_overlap: 0.5,
        }
    }
}

/// Options of [`lowest_modes`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ModesOptions {
    /// Convergence: deflated residual `≤ residual_tolerance · s`.
    pub residual_tolerance: f64,
    /// First shift `σ / s` tried (raised tenfold until `H + σI` factorises).
    pub shift: f64,
    /// Lanczos block size (finds multiplicities up to this).
    pub block: usize,
    /// Largest Lanczos basis before giving up.
    pub max_basis: usize,
    /// Lanczos vectors for the `λ_max` estimate.
    pub largest_eigenvalue_vectors: usize,
    /// The rigid span is deflated only if it is invariant,
    /// `max_i ‖H z_i‖ ≤ rigid_invariance · s` (module docs).
    pub rigid_invariance: f64,
    pub thresholds: ModeThresholds,
}

impl Default for ModesOptions {
    fn default() -> Self {
        Self {
            residual_tolerance: 1e-10,
            shift: 1e-6,
            block: 4,
            max_basis: 400,
            largest_eigenvalue_vectors: 40,
            rigid_invariance: 1e-6,
            thresholds: ModeThresholds::default(),
        }
    }
}

/// What a mode is (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModeClass {
    Rigid,
    Unstable,
    Soft,
    Stiff,
}

/// One eigenpair.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Mode {
    /// Rayleigh quotient `vᵀHv`.
    pub eigenvalue: f64,
    /// `‖Hv − λv‖₂` (`‖v‖₂ = 1`).
    pub residual: f64,
    /// `‖Zᵀv‖²`: the part of the mode that is a rigid motion.
    pub rigid_overlap: f64,
    pub class: ModeClass,
    /// The eigenvector, unit 2-norm, sign fixed so that its largest
    /// component is positive (not serialised; `x[3v + d]` layout).
    #[serde(skip)]
    pub vector: Vec<f64>,
}

/// Counts per class among the returned modes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct ModeCounts {
    pub rigid: usize,
    pub unstable: usize,
    pub soft: usize,
    pub stiff: usize,
}

/// `λ_max / λ_min` over the non-rigid modes (module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConditionEstimate {
    /// Largest Ritz value of `PHP` (a lower bound on `λ_max`).
    pub largest_eigenvalue: f64,
    /// How [`ConditionEstimate::largest_eigenvalue`] was computed.
    pub largest_eigenvalue_method: String,
    /// `max_i Σ_j |H_ij|`, an upper bound on `λ_max`.
    pub gershgorin_bound: f64,
    /// Lowest non-rigid eigenvalue found.
    pub smallest_non_rigid: Option<f64>,
    /// `largest / smallest_non_rigid`, when that is positive.
    pub condition: Option<f64>,
    /// `largest / (lowest stiff eigenvalue found)`: the conditioning
    /// once the soft modes are set aside.
    pub condition_beyond_soft: Option<f64>,
}

/// The lowest eigenpairs of a Hessian and what they say (module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Modes {
    /// Number of variables.
    pub dimension: usize,
    pub requested: usize,
    /// `s = max_i |H_ii|`, the scale of every relative threshold.
    pub hessian_scale: f64,
    pub thresholds: ModeThresholds,
    /// Residual bound the Lanczos iteration aimed for (absolute).
    pub residual_target: f64,
    /// Whether every returned non-rigid mode met it (deflated residual).
    pub converged: bool,
    /// How the modes were computed.
    pub method: String,
    /// `σ` of the factorised `H + σI`.
    pub shift: f64,
    /// Lanczos basis size (= sparse solves).
    pub basis_size: usize,
    /// Rigid motions deflated (6 for a free sheet not on a line at an
    /// equilibrium; 0 where the rigid span is not invariant).
    pub rigid_span: usize,
    /// `max_i ‖H z_i‖` over the rigid basis: 0 at an equilibrium of an
    /// invariant energy.
    pub rigid_coupling: f64,
    /// The lowest `requested` modes, ascending eigenvalue.
    pub modes: Vec<Mode>,
    pub counts: ModeCounts,
    pub morse_index: MorseIndex,
    /// Why the inertia was not used, if it was not.
    pub morse_inertia_failure: Option<String>,
    pub condition: ConditionEstimate,
}

/// Why no modes could be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModesError {
    #[error("the objective has no Hessian")]
    NoHessian,
    #[error("the Hessian is not finite at this state")]
    NonFinite,
    #[error("{requested} modes requested; allowed 1 ..= {dimension} (the number of variables)")]
    BadCount { requested: usize, dimension: usize },
    #[error("H + σI did not factorise for any shift up to {largest_shift:e}")]
    NoFactorisation { largest_shift: f64 },
}

/// Deliberately wrong implementations, for the tests that must catch them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Variant {
    Correct,
    /// Lanczos on the whole space: the rigid motions come back twice.
    NoDeflation,
    /// Factorises `H − σI`: never positive definite below a zero mode.
    WrongShiftSign,
}

/// The `n` lowest eigenpairs of `objective`'s Hessian at `x` (module docs).
///
/// # Errors
/// [`ModesError`]: no or non-finite Hessian, `n` outside `1 ..= dim`, or no
/// factorisable shift (round-off).
pub fn lowest_modes(
    objective: &dyn Objective,
    x: &[f64],
    n: usize,
    options: &ModesOptions,
) -> Result<Modes, ModesError> {
    let mut g = vec![0.0; x.len()];
    let (_, h) = objective
        .value_gradient_hessian(x, &mut g, Default::default())
        .ok_or(ModesError::NoHessian)?;
    lowest_modes_of(&h, &objective.zero_modes(x), n, options)
}

/// [`lowest_modes`] from an assembled Hessian `h` and the orthonormal
/// rigid span `rigid` at the state.
pub fn lowest_modes_of(
    h: &SymmetricCsc,
    rigid: &[Vec<f64>],
    n: usize,
    options: &ModesOptions,
) -> Result<Modes, ModesError> {
    lowest_modes_variant(h, rigid, n, options, Variant::Correct)
}

pub(crate) fn lowest_modes_variant(
    h: &SymmetricCsc,
    rigid: &[Vec<f64>],
    n: usize,
    options: &ModesOptions,
    variant: Variant,
) -> Result<Modes, ModesError> {
    let dim = h.n;
    if n == 0 || n > dim {
        return Err(ModesError::BadCount {
            requested: n,
            dimension: dim,
        });
    }
    if !h.values.iter().all(|v| v.is_finite()) {
        return Err(ModesError::NonFinite);
    }
    let scale = h.max_abs_diagonal().max(f64::MIN_POSITIVE);
    let bound = gershgorin(h);
    let t = options.thresholds;
    // shift-invert: the smallest σ (tenfold steps) with H + σI definite
    let sign = if variant == Variant::WrongShiftSign {
        -1.0
    } else {
        1.0
    };
    let mut chol = ShiftedCholesky::new(h);
    let mut sigma = options.shift * scale;
    while !chol.factor(sign * sigma) {
        sigma *= 10.0;
        if sigma > 20.0 * bound.max(scale) {
            return Err(ModesError::NoFactorisation {
                largest_shift: sigma,
            });
        }
    }
    // deflate the rigid span only where it is invariant (an equilibrium)
    let rigid_coupling = rigid
        .iter()
        .map(|z| {
            let mut hz = vec![0.0; z.len()];
            h.mul_vec(z, &mut hz);
            norm(&hz)
        })
        .fold(0.0, f64::max);
    let invariant = rigid_coupling <= options.rigid_invariance * scale;
    let deflated: &[Vec<f64>] = if variant == Variant::NoDeflation || !invariant {
        &[]
    } else {
        rigid
    };
    let target = options.residual_tolerance * scale;
    let wanted = n.min(dim - deflated.len());
    let mut invert = |v: &[f64], out: &mut [f64]| {
        out.copy_from_slice(v);
        project_out(deflated, out);
        chol.solve_in_place(out);
        project_out(deflated, out);
    };
    let mut converged = false;
    let mut accept = |_: &[f64], vectors: &[Vec<f64>]| {
        converged = vectors.iter().all(|v| {
            let mut r = residual_vector(h, v).1;
            project_out(deflated, &mut r);
            norm(&r) <= target
        });
        converged
    };
    let ritz = largest_eigenpairs(
        dim,
        &mut invert,
        deflated,
        wanted,
        options.block.max(1),
        options.max_basis,
        &mut accept,
    );
    let converged = ritz.accepted || converged;
    // the rigid block ZᵀHZ, diagonalised (when not deflated, the rigid
    // motions are among the Lanczos vectors, found by their overlap)
    let mut modes: Vec<Mode> = if invariant {
        rigid_block_modes(h, rigid)
            .into_iter()
            .map(|v| mode(h, rigid, v, scale, &t))
            .collect()
    } else {
        Vec::new()
    };
    let slice: Vec<Mode> = ritz
        .vectors
        .into_iter()
        .map(|v| mode(h, rigid, v, scale, &t))
        .collect();
    // Morse index: inertia, else the Lanczos slice (not the rigid block)
    let tolerance = t.negative * scale;
    let (morse_index, morse_inertia_failure) = match index_by_inertia(h, tolerance) {
        Ok(m) => (m, None),
        Err(e) => {
            let eigenvalues: Vec<f64> = slice.iter().map(|m| m.eigenvalue).collect();
            (
                index_from_spectrum(&eigenvalues, tolerance),
                Some(e.to_string()),
            )
        }
    };
    modes.extend(slice);
    modes.sort_by(|a, b| a.eigenvalue.total_cmp(&b.eigenvalue));
    modes.truncate(n);
    let condition = condition_estimate(h, rigid, &modes, bound, options);
    let mut counts = ModeCounts::default();
    for m in &modes {
        match m.class {
            ModeClass::Rigid => counts.rigid += 1,
            ModeClass::Unstable => counts.unstable += 1,
            ModeClass::Soft => counts.soft += 1,
            ModeClass::Stiff => counts.stiff += 1,
        }
    }
    Ok(Modes {
        dimension: dim,
        requested: n,
        hessian_scale: scale,
        thresholds: t,
        residual_target: target,
        converged,
        method: if invariant {
            format!(
                "shift-invert block Lanczos (block {}, full reorthogonalisation) on (H + σI)⁻¹ \
                 restricted to the complement of the {} rigid motions; rigid modes from the \
                 {}×{} block ZᵀHZ",
                options.block.max(1),
                deflated.len(),
                rigid.len(),
                rigid.len()
            )
        } else {
            format!(
                "shift-invert block Lanczos (block {}, full reorthogonalisation) on (H + σI)⁻¹, \
                 whole space: the rigid span is not invariant here (max ‖Hz‖ = {rigid_coupling:.3e}, \
                 not an equilibrium), rigid modes found by their overlap",
                options.block.max(1)
            )
        },
        rigid_coupling,
        shift: sigma,
        basis_size: ritz.basis_size,
        rigid_span: deflated.len(),
        modes,
        counts,
        morse_index,
        morse_inertia_failure,
        condition,
    })
}

/// The Morse index counted from the Lanczos eigenvalues `slice` (module
/// docs): the lowest eigenvalues of the complement of the deflated rigid
/// span, or of the whole space where the span is not deflated (rigid modes
/// found there by their overlap are eigenpairs of `H` and count). Never
/// the rigid block's: zero modes by construction, they say nothing of the
/// complement's spectrum. The count is of `λ < −tolerance`; exact
/// ([`MorseMethod::SpectrumSlice`]) only when the slice reaches past
/// `−tolerance` (its largest eigenvalue is `≥ −tolerance`, so every
/// eigenvalue below it was computed), otherwise a lower bound
/// ([`MorseMethod::SpectrumSliceLowerBound`]).
fn index_from_spectrum(slice: &[f64], tolerance: f64) -> MorseIndex {
    let count = slice.iter().filter(|&&l| l < -tolerance).count();
    let complete = slice.iter().any(|&l| l >= -tolerance);
    MorseIndex {
        count,
        tolerance,
        method: if complete {
            MorseMethod::SpectrumSlice
        } else {
            MorseMethod::SpectrumSliceLowerBound
        },
    }
}

/// `(Hv, Hv − (vᵀHv) v)`.
fn residual_vector(h: &SymmetricCsc, v: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut hv = vec![0.0; v.len()];
    h.mul_vec(v, &mut hv);
    let rho = dot(v, &hv);
    let r = hv.iter().zip(v).map(|(a, b)| a - rho * b).collect();
    (hv, r)
}

/// Unit eigenvectors of `ZᵀHZ` lifted to `Z c`.
fn rigid_block_modes(h: &SymmetricCsc, rigid: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let k = rigid.len();
    if k == 0 {
        return Vec::new();
    }
    let hz: Vec<Vec<f64>> = rigid
        .iter()
        .map(|z| {
            let mut out = vec![0.0; z.len()];
            h.mul_vec(z, &mut out);
            out
        })
        .collect();
    let block = nalgebra::DMatrix::from_fn(k, k, |r, c| {
        0.5 * (dot(&rigid[r], &hz[c]) + dot(&rigid[c], &hz[r]))
    });
    let eig = nalgebra::SymmetricEigen::new(block);
    (0..k)
        .map(|j| {
            let mut v = vec![0.0; rigid[0].len()];
            for (i, z) in rigid.iter().enumerate() {
                super::run::axpy(eig.eigenvectors[(i, j)], z, &mut v);
            }
            v
        })
        .collect()
}

/// A [`Mode`] from a vector: normalised, sign fixed, measured, classified.
fn mode(
    h: &SymmetricCsc,
    rigid: &[Vec<f64>],
    mut v: Vec<f64>,
    scale: f64,
    t: &ModeThresholds,
) -> Mode {
    let nv = norm(&v);
    if nv > 0.0 {
        v.iter_mut().for_each(|a| *a /= nv);
    }
    let largest = v
        .iter()
        .copied()
        .fold(0.0f64, |a, b| if b.abs() > a.abs() { b } else { a });
    if largest < 0.0 {
        v.iter_mut().for_each(|a| *a = -*a);
    }
    let (hv, r) = residual_vector(h, &v);
    let eigenvalue = dot(&v, &hv);
    let rigid_overlap: f64 = rigid.iter().map(|z| dot(z, &v).powi(2)).sum();
    let class = if rigid_overlap >= t.rigid_overlap {
        ModeClass::Rigid
    } else if eigenvalue < -t.negative * scale {
        ModeClass::Unstable
    } else if eigenvalue <= t.soft * scale {
        ModeClass::Soft
    } else {
        ModeClass::Stiff
    };
    Mode {
        eigenvalue,
        residual: norm(&r),
        rigid_overlap,
        class,
        vector: v,
    }
}

/// λ_max by Lanczos on `PHP`, λ_min from the non-rigid modes.
fn condition_estimate(
    h: &SymmetricCsc,
    rigid: &[Vec<f64>],
    modes: &[Mode],
    bound: f64,
    options: &ModesOptions,
) -> ConditionEstimate {
    let vectors = options.largest_eigenvalue_vectors.max(1);
    let mut apply = |v: &[f64], out: &mut [f64]| {
        let mut p = v.to_vec();
        project_out(rigid, &mut p);
        h.mul_vec(&p, out);
        project_out(rigid, out);
    };
    let top = largest_eigenpairs(h.n, &mut apply, rigid, 1, 1, vectors, &mut |_, _| false);
    let largest = top.values.first().copied().unwrap_or(f64::NAN);
    let non_rigid = |m: &&Mode| m.class != ModeClass::Rigid;
    let smallest_non_rigid = modes.iter().find(non_rigid).map(|m| m.eigenvalue);
    let smallest_stiff = modes
        .iter()
        .find(|m| m.class == ModeClass::Stiff)
        .map(|m| m.eigenvalue);
    let ratio = |l: Option<f64>| l.filter(|&l| l > 0.0).map(|l| largest / l);
    ConditionEstimate {
        largest_eigenvalue: largest,
        largest_eigenvalue_method: format!(
            "largest Ritz value of PHP after {} Lanczos vectors (a lower bound on λ_max)",
            top.basis_size
        ),
        gershgorin_bound: bound,
        smallest_non_rigid,
        condition: ratio(smallest_non_rigid),
        condition_beyond_soft: ratio(smallest_stiff),
    }
}

//! `latcon run SCENE --modes N`: the lowest Hessian eigenpairs of the
//! final state, as `DIR/<name>.modes.json` and `mode_1 … mode_N` point
//! vector fields of the run's `.vtu`.
//!
//! Lives here: [`ModesFile`] (the typed `.modes.json`), [`compute_modes`]
//! (the core's [`latcon::minimise::lowest_modes`] on the scene's energy),
//! [`ModesDigest`] (what the run record and a sweep's case file keep of
//! them), [`add_mode_fields`] (the `.vtu` fields) and [`summary_line`].
//!
//! Field normalisation: each eigenvector (unit 2-norm, sign fixed by the
//! core: largest component positive) is rescaled so that its largest
//! per-vertex displacement `max_v |u_v|` is 1, in the mesh's length
//! units; ParaView's Warp By Vector with scale factor `δ` then shows the
//! shape displaced by at most `δ`.

use crate::run::error::RunError;
use latcon::io::VtuFields;
use latcon::minimise::{lowest_modes, ModeClass, Modes, ModesOptions, Objective};
use serde::{Deserialize, Serialize};

/// How the `.vtu` mode fields are scaled (module docs).
pub const FIELD_NORMALISATION: &str =
    "eigenvector rescaled to max per-vertex displacement 1 (mesh length units); sign: largest component positive";

/// The `.modes.json` of a run.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ModesFile {
    /// The scene's name.
    pub scene: String,
    /// Where the scene came from.
    pub source: String,
    /// The model whose Hessian this is (`lattice` or `continuum`).
    pub model: String,
    /// The state analysed: the run's final state.
    pub state: String,
    /// How `mode_1 … mode_N` in the `.vtu` are scaled.
    pub vtu_field_normalisation: String,
    /// Field name in the `.vtu` of each mode, in the order of `modes.modes`.
    pub vtu_fields: Vec<String>,
    pub modes: Modes,
}

/// What a run record keeps of the modes (in `measurements.modes`): the
/// Morse index, class counts and the conditioning, or why they could not
/// be computed. Sweeps with `--modes N` record it for every case, so the
/// study can set conditioning against the minimisers' failures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModesDigest {
    /// Modes requested.
    pub requested: usize,
    /// Number of eigenvalues below `−tolerance` (`None` if not computed).
    pub morse_index: Option<usize>,
    /// How the index was obtained (`ldlt-inertia`, `spectrum-slice`:
    /// exact; `spectrum-slice-lower-bound`: at least `morse_index`).
    pub morse_method: Option<latcon::minimise::MorseMethod>,
    pub rigid: usize,
    pub soft: usize,
    pub unstable: usize,
    /// Lowest non-rigid eigenvalue found.
    pub lowest_non_rigid: Option<f64>,
    /// Largest eigenvalue estimate (a Ritz value of the deflated `H`).
    pub largest_eigenvalue: Option<f64>,
    /// `λ_max / λ_min` over the non-rigid modes (when `λ_min > 0`).
    pub condition: Option<f64>,
    /// `λ_max / (lowest stiff eigenvalue)`: soft modes set aside.
    pub condition_beyond_soft: Option<f64>,
    /// Why no modes: the error of the eigensolver.
    pub error: Option<String>,
}

impl ModesDigest {
    /// Whether the recorded Morse index is only a lower bound.
    pub fn morse_is_lower_bound(&self) -> bool {
        self.morse_method == Some(latcon::minimise::MorseMethod::SpectrumSliceLowerBound)
    }

    pub fn of(modes: &Modes) -> Self {
        let c = &modes.counts;
        Self {
            requested: modes.requested,
            morse_index: Some(modes.morse_index.count),
            morse_method: Some(modes.morse_index.method),
            rigid: c.rigid,
            soft: c.soft,
            unstable: c.unstable,
            lowest_non_rigid: modes.condition.smallest_non_rigid,
            largest_eigenvalue: Some(modes.condition.largest_eigenvalue),
            condition: modes.condition.condition,
            condition_beyond_soft: modes.condition.condition_beyond_soft,
            error: None,
        }
    }

    pub fn failed(requested: usize, error: String) -> Self {
        Self {
            requested,
            morse_index: None,
            morse_method: None,
            rigid: 0,
            soft: 0,
            unstable: 0,
            lowest_non_rigid: None,
            largest_eigenvalue: None,
            condition: None,
            condition_beyond_soft: None,
            error: Some(error),
        }
    }
}

/// The `n` lowest modes of `energy` at `x` (default options).
pub fn compute_modes(energy: &dyn Objective, x: &[f64], n: usize) -> Result<Modes, RunError> {
    compute_modes_inner(energy, x, n).map_err(RunError::Compute)
}

fn compute_modes_inner(energy: &dyn Objective, x: &[f64], n: usize) -> Result<Modes, String> {
    lowest_modes(energy, x, n, &ModesOptions::default()).map_err(|e| format!("--modes {n}: {e}"))
}

/// The `.vtu` field names, `mode_1 … mode_N`.
pub fn field_names(modes: &Modes) -> Vec<String> {
    (1..=modes.modes.len())
        .map(|i| format!("mode_{i}"))
        .collect()
}

/// Adds `mode_1 … mode_N` (module docs) to `fields`.
pub fn add_mode_fields(modes: &Modes, fields: &mut VtuFields) {
    for (name, m) in field_names(modes).into_iter().zip(&modes.modes) {
        let per_vertex: Vec<[f64; 3]> = m.vector.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
        let largest = per_vertex
            .iter()
            .map(|u| (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt())
            .fold(0.0f64, f64::max);
        let scale = if largest > 0.0 { 1.0 / largest } else { 1.0 };
        fields.add_point_vector(
            name,
            per_vertex
                .into_iter()
                .map(|u| u.map(|a| a * scale))
                .collect(),
        );
    }
}

/// The lines `latcon run` prints about the modes.
pub fn summary_line(modes: &Modes) -> String {
    let c = &modes.counts;
    let mut s = format!(
        "modes: {} lowest eigenvalues of H (max|H_ii| = {:.3e}): {} rigid, {} unstable, {} soft, {} stiff; \
         Morse index {} ({}, eigenvalues below −{:.1e}); max residual {:.2e}{}",
        modes.modes.len(),
        modes.hessian_scale,
        c.rigid,
        c.unstable,
        c.soft,
        c.stiff,
        modes.morse_index.count,
        modes.morse_index.method.as_str(),
        modes.morse_index.tolerance,
        modes.modes.iter().map(|m| m.residual).fold(0.0, f64::max),
        if modes.converged { "" } else { " (NOT converged)" }
    );
    let first_non_rigid = modes.modes.iter().find(|m| m.class != ModeClass::Rigid);
    if let Some(m) = first_non_rigid {
        s += &format!(
            "\nlowest non-rigid mode: λ = {:.6e} ({}); condition λ_max/λ_min = {}",
            m.eigenvalue,
            class_name(m.class),
            modes
                .condition
                .condition
                .map_or("n/a (λ_min ≤ 0)".to_string(), |c| format!("{c:.3e}"))
        );
    }
    s
}

fn class_name(c: ModeClass) -> &'static str {
    match c {
        ModeClass::Rigid => "rigid",
        ModeClass::Unstable => "unstable",
        ModeClass::Soft => "soft",
        ModeClass::Stiff => "stiff",
    }
}

#[cfg(test)]
mod tests;

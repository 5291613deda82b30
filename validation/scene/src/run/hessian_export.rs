//! `latcon run … --export-hessian`: the Hessian and gradient of the final
//! state as Matrix Market files (issue 13, item 3), for SciPy
//! (`scipy.io.mmread`), MATLAB, Julia.
//!
//! Lives here: [`write_hessian`] and the file names. Layout: unknown
//! `3v + d` (0-based) is coordinate `d ∈ {x, y, z}` of vertex `v`, the
//! vertex numbering of the `.vtu`; Matrix Market indices are 1-based, so
//! row `3v + d + 1`. The energy is the scene's (lattice or continuum), in
//! the run's units (`k_l = 1`, `w = 1`: `E`, not `Ψ`). `<name>.hessian.mtx`
//! is `coordinate real symmetric` (lower triangle), `<name>.gradient.mtx`
//! an `array` of `3V` rows.

use crate::run::error::RunError;
use std::path::{Path, PathBuf};

use super::RunOutcome;

/// `DIR/<name>.hessian.mtx` and `DIR/<name>.gradient.mtx`.
pub fn hessian_paths(out: &Path, name: &str) -> (PathBuf, PathBuf) {
    (
        out.join(format!("{name}.hessian.mtx")),
        out.join(format!("{name}.gradient.mtx")),
    )
}

/// Writes the Hessian and gradient of the outcome's final state (each
/// file atomically).
pub fn write_hessian(outcome: &RunOutcome, out: &Path) -> Result<(PathBuf, PathBuf), RunError> {
    write_hessian_inner(outcome, out).map_err(RunError::Output)
}

fn write_hessian_inner(outcome: &RunOutcome, out: &Path) -> Result<(PathBuf, PathBuf), String> {
    let energy = outcome.model.energy();
    let mut g = vec![0.0; outcome.x.len()];
    let (e, h) = energy.value_gradient_hessian(&outcome.x, &mut g, Default::default());
    if !(e.is_finite() && g.iter().chain(&h.values).all(|v| v.is_finite())) {
        return Err("the final state's Hessian is not finite; nothing exported".to_string());
    }
    let comment = format!(
        "latcon {}: Hessian of E at the final state of scene `{}` ({}), E = {e:.16e}\n\
         unknown 3v+d (0-based) = coordinate d (x, y, z) of vertex v; 1-based here",
        env!("CARGO_PKG_VERSION"),
        outcome.scene.name,
        outcome.scene.model.kind.as_str(),
    );
    let (hp, gp) = hessian_paths(out, &outcome.scene.name);
    latcon::io::write_atomic(
        &hp,
        latcon::io::symmetric_matrix_market(&h, &comment).as_bytes(),
    )
    .map_err(|e| format!("{}: {e}", hp.display()))?;
    let comment = comment.replacen("Hessian", "gradient", 1);
    latcon::io::write_atomic(
        &gp,
        latcon::io::vector_matrix_market(&g, &comment).as_bytes(),
    )
    .map_err(|e| format!("{}: {e}", gp.display()))?;
    Ok((hp, gp))
}

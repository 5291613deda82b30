//! A check scene's validation: the `[check]` keys' ranges, the curvature
//! range the bending fits can extrapolate from, and the mesh, model and
//! minimiser the check kind needs (a check scene models no more than it
//! needs, docs/design.md §9). Every error names the source, the key and its
//! allowed range ([`super::scene::CHECK_KEYS`]).

use super::scene::CHECK_KEYS;
use super::spec::CheckSpec;
use super::{fit, moduli, probe, MIN_ANGLES};
use latcon_scene::keys::out_of_range;
use latcon_scene::validate::{inconsistent, int_in_table};
use latcon_scene::{MeshKind, ModelKind, Scene, SceneError};

fn bad(source: &str, path: &str, value: impl std::fmt::Display) -> SceneError {
    out_of_range(CHECK_KEYS, source, path, value)
}

fn positive(source: &str, path: &str, v: f64) -> Result<(), SceneError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(bad(source, path, v))
    }
}

fn int_in(
    source: &str,
    path: &str,
    v: Option<usize>,
    range: std::ops::RangeInclusive<usize>,
) -> Result<(), SceneError> {
    int_in_table(CHECK_KEYS, source, path, v, range)
}

/// Fewest strain magnitudes: the moduli check's membrane fit needs
/// `2 · strains ≥` its unknown count ([`moduli::MIN_STRAINS`]).
const MIN_STRAINS: usize = moduli::MIN_STRAINS;

/// Fewest radii: the bending fits (moduli and helix) have
/// [`moduli::MIN_BENDING_RADII`] unknowns; one more sample than unknowns
/// leaves the fit a residual (its misfit is reported).
const MIN_RADII: usize = moduli::MIN_BENDING_RADII + 1;

/// The curvature range `[lo, hi]` (`r0/r`) a moduli or helix check will
/// use (its defaults where the scene sets none), if it uses one.
fn effective_curvatures(c: &CheckSpec) -> Option<(f64, f64)> {
    let (lo, hi) = (c.kind.entry().requires.curvatures)()?;
    Some((c.min_curvature.unwrap_or(lo), c.max_curvature.unwrap_or(hi)))
}

/// The curvature range the bending fits can extrapolate from: the
/// leading coefficient is fit by `c₂x² + c₄x⁴ + c₆x⁶` over `x ∈ [lo, hi]`
/// and read at `x → 0` (moduli and helix, tolerance
/// [`moduli::FIT_TOLERANCE`] = 1e-6 in both). `lo` must be resolved by the
/// probes ([`probe::smallest_curvature`]) and the range wide enough that
/// the samples' round-off ([`fit::SAMPLE_NOISE`]), amplified by the
/// extrapolation ([`fit::extrapolation_gain`]), stays below the tolerance:
/// `hi/lo ≥` [`min_curvature_ratio`]. Narrower ranges made the fit
/// meaningless (the QP then failed, or `μ` came out wrong by 50 %).
fn curvature_range(c: &CheckSpec, source: &str) -> Result<(), SceneError> {
    let Some((lo, hi)) = effective_curvatures(c) else {
        return Ok(());
    };
    let floor = probe::smallest_curvature();
    if lo < floor {
        return Err(bad(
            source,
            "check.min_curvature",
            format!(
                "{lo:e} (below {floor:.1e}, where round-off swamps the probes' turning angles)"
            ),
        ));
    }
    if lo >= hi {
        return Err(bad(
            source,
            "check.min_curvature",
            format!("{lo:e} (not below max_curvature = {hi:e})"),
        ));
    }
    let ratio = min_curvature_ratio();
    if hi / lo < ratio {
        return Err(bad(
            source,
            "check.min_curvature",
            format!(
                "{lo:e} (max_curvature = {hi:e}: the range is too narrow to extrapolate the fit to r0/r → 0; need max/min ≥ {ratio:.6})"
            ),
        ));
    }
    Ok(())
}

/// The smallest `max_curvature/min_curvature` with the bending fit's
/// extrapolation gain times [`fit::SAMPLE_NOISE`] at most
/// [`moduli::FIT_TOLERANCE`].
pub fn min_curvature_ratio() -> f64 {
    let degree = moduli::BENDING_POWERS.len() as u32 - 1;
    fit::min_range_ratio(moduli::FIT_TOLERANCE / fit::SAMPLE_NOISE, degree)
}

fn power_of_two_rows(source: &str, path: &str, v: Option<usize>) -> Result<(), SceneError> {
    match v {
        Some(v) if !((8..=256).contains(&v) && v.is_power_of_two()) => Err(bad(source, path, v)),
        _ => Ok(()),
    }
}

/// A `[check]` section: parameter ranges, and the mesh and model the check
/// kind needs (a check scene models no more than it needs, docs/design.md §9).
pub fn validate_check(
    scene: &Scene,
    c: &CheckSpec,
    has_start: bool,
    source: &str,
) -> Result<(), SceneError> {
    if has_start {
        return Err(inconsistent(
            source,
            "a check scene builds its own configurations; remove the [start] section".into(),
        ));
    }
    int_in(source, "check.angles", c.angles, MIN_ANGLES..=360)?;
    int_in(source, "check.radii", c.radii, MIN_RADII..=64)?;
    int_in(source, "check.strains", c.strains, MIN_STRAINS..=64)?;
    power_of_two_rows(source, "check.max_rows", c.max_rows)?;
    int_in(source, "check.per_row", c.per_row, 8..=4096)?;
    int_in(
        source,
        "check.relaxed_max_side",
        c.relaxed_max_side,
        3..=2048,
    )?;
    let q = &c.quick;
    let min_side = if scene.mesh.kind == MeshKind::Periodic {
        3
    } else {
        1
    };
    int_in(source, "check.quick.side", q.side, min_side..=2048)?;
    int_in(source, "check.quick.angles", q.angles, MIN_ANGLES..=360)?;
    int_in(source, "check.quick.radii", q.radii, MIN_RADII..=64)?;
    int_in(source, "check.quick.strains", q.strains, MIN_STRAINS..=64)?;
    power_of_two_rows(source, "check.quick.max_rows", q.max_rows)?;
    int_in(source, "check.quick.per_row", q.per_row, 8..=4096)?;
    int_in(
        source,
        "check.quick.relaxed_max_side",
        q.relaxed_max_side,
        3..=2048,
    )?;
    let lo = c.min_curvature.unwrap_or(f64::MIN_POSITIVE);
    let hi = c.max_curvature.unwrap_or(0.5);
    if let Some(v) = c.min_curvature {
        positive(source, "check.min_curvature", v)?;
    }
    if let Some(v) = c.max_curvature {
        if !(v.is_finite() && v > 0.0 && v <= 0.5) {
            return Err(bad(source, "check.max_curvature", v));
        }
    }
    if lo >= hi {
        return Err(bad(
            source,
            "check.min_curvature",
            format!("{lo} (not below max_curvature = {hi})"),
        ));
    }
    curvature_range(c, source)?;
    if let Some(v) = c.max_strain {
        if !(v.is_finite() && v > 0.0 && v <= 0.5) {
            return Err(bad(source, "check.max_strain", v));
        }
    }
    for (path, v) in [
        ("check.young_modulus", c.young_modulus),
        ("check.bending_modulus", c.bending_modulus),
        ("check.area_modulus_bound", c.area_modulus_bound),
    ] {
        if let Some(v) = v {
            positive(source, path, v)?;
        }
    }
    if let Some(nu) = c.poisson_ratio {
        if !(nu > -1.0 && nu < 1.0) {
            return Err(bad(source, "check.poisson_ratio", nu));
        }
    }
    if scene.model.kind == ModelKind::Ribbon {
        return Err(inconsistent(
            source,
            "model.kind = ribbon computes a shape; it takes no [check]".to_string(),
        ));
    }
    // the registered check's own requirements (the registry)
    let req = c.kind.entry().requires;
    if !req.mesh.contains(&scene.mesh.kind)
        || !req.terms.contains(&scene.model.terms)
        || scene.minimiser.method != req.method
    {
        return Err(inconsistent(
            source,
            format!(
                "check.kind = {} needs {} (got mesh.kind = {}, model.terms = {:?}, minimiser.method = {})",
                c.kind.as_str(),
                req.what,
                scene.mesh.kind.as_str(),
                scene.model.terms,
                scene.minimiser.method_name()
            ),
        ));
    }
    Ok(())
}

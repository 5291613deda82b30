//! A check's `[check]` keys as its own type ([`CheckParams`]): each
//! registered check declares a `Deserialize + Default` struct of its keys
//! (every key optional, unknown keys refused), the table of its keys and
//! ranges (listed by `latcon scenes --keys`, used by `--set`), and its
//! validation against the scene. The keys several checks share (the
//! bending fit's sizes and curvature range, the strain sizes, the quick
//! side) and their validators live here once.

use serde::de::DeserializeOwned;
use serde::Serialize;

use super::{fit, moduli, probe, MIN_ANGLES};
use latcon_scene::keys::{out_of_range, KeyInfo};
use latcon_scene::validate::int_in_table;
use latcon_scene::{key, MeshKind, Scene, SceneError};

/// A check's `[check]` keys (without `kind`, which names the check).
pub trait CheckParams:
    DeserializeOwned + Serialize + Default + Clone + std::fmt::Debug + PartialEq
{
    /// Its keys with their allowed values (`check.<key>`,
    /// `check.quick.<key>`).
    const KEYS: &'static [KeyInfo];
    /// Its values' ranges, in the context of the scene (errors name the
    /// source, the key and its allowed range).
    fn validate(&self, scene: &Scene, source: &str) -> Result<(), SceneError>;
}

/// A size with a quick variant: quick mode takes `[check.quick]`, then
/// `[check]`; full mode `[check]`; else `default`.
pub fn pick<T>(quick: bool, quick_value: Option<T>, full: Option<T>, default: T) -> T {
    let from_quick = if quick { quick_value } else { None };
    from_quick.or(full).unwrap_or(default)
}

/// The patch side: `[check.quick].side` in quick mode, `mesh.side`
/// otherwise; else `default`.
pub fn side(scene: &Scene, quick: bool, quick_side: Option<usize>, default: usize) -> usize {
    if quick {
        quick_side.unwrap_or(default)
    } else {
        scene.mesh.side.unwrap_or(default)
    }
}

pub const ANGLES: KeyInfo = key!(
    "check.angles",
    Some("angles"),
    Int,
    "integer 3 ..= 360 (lattice angles φ; an isotropy spread needs at least 3)"
);
pub const RADII: KeyInfo = key!(
    "check.radii",
    Some("radii"),
    Int,
    "integer 4 ..= 64 (radii per probe)"
);
pub const MIN_CURVATURE: KeyInfo = key!(
    "check.min_curvature",
    None,
    Float,
    "9.9e-10 ≤ min_curvature, max_curvature/min_curvature ≥ 1.00045 (r0/r; the bending fit extrapolates to r0/r → 0)"
);
pub const MAX_CURVATURE: KeyInfo = key!(
    "check.max_curvature",
    None,
    Float,
    "min_curvature < max_curvature ≤ 0.5 (r0/r)"
);
pub const STRAINS: KeyInfo = key!(
    "check.strains",
    Some("strains"),
    Int,
    "integer 3 ..= 64 (strain magnitudes, each ±; the membrane fit has 5 unknowns)"
);
pub const MAX_STRAIN: KeyInfo = key!("check.max_strain", None, Float, "0 < max_strain ≤ 0.5");
pub const QUICK_SIDE: KeyInfo = key!(
    "check.quick.side",
    None,
    Int,
    "integer 1 ..= 2048 (≥ 3 for periodic)"
);
pub const QUICK_ANGLES: KeyInfo = key!("check.quick.angles", None, Int, "integer 3 ..= 360");
pub const QUICK_RADII: KeyInfo = key!("check.quick.radii", None, Int, "integer 4 ..= 64");
pub const QUICK_STRAINS: KeyInfo = key!("check.quick.strains", None, Int, "integer 3 ..= 64");

/// Fewest strain magnitudes: the moduli check's membrane fit needs
/// `2 · strains ≥` its unknown count ([`moduli::MIN_STRAINS`]).
pub const MIN_STRAINS: usize = moduli::MIN_STRAINS;

/// Fewest radii: the bending fits (moduli and helix) have
/// [`moduli::MIN_BENDING_RADII`] unknowns; one more sample than unknowns
/// leaves the fit a residual (its misfit is reported).
pub const MIN_RADII: usize = moduli::MIN_BENDING_RADII + 1;

/// The error for key `path` of `keys` set to `value`.
pub fn bad(
    keys: &[KeyInfo],
    source: &str,
    path: &str,
    value: impl std::fmt::Display,
) -> SceneError {
    out_of_range(keys, source, path, value)
}

/// An integer key in `range` (unset is fine).
pub fn int_in(
    keys: &[KeyInfo],
    source: &str,
    path: &str,
    v: Option<usize>,
    range: std::ops::RangeInclusive<usize>,
) -> Result<(), SceneError> {
    int_in_table(keys, source, path, v, range)
}

/// A float key that must be finite and positive (unset is fine).
pub fn positive(
    keys: &[KeyInfo],
    source: &str,
    path: &str,
    v: Option<f64>,
) -> Result<(), SceneError> {
    match v {
        Some(v) if !(v.is_finite() && v > 0.0) => Err(bad(keys, source, path, v)),
        _ => Ok(()),
    }
}

/// A float key in `(0, max]` (unset is fine).
pub fn positive_at_most(
    keys: &[KeyInfo],
    source: &str,
    path: &str,
    v: Option<f64>,
    max: f64,
) -> Result<(), SceneError> {
    match v {
        Some(v) if !(v.is_finite() && v > 0.0 && v <= max) => Err(bad(keys, source, path, v)),
        _ => Ok(()),
    }
}

/// A row count that is a power of two in `8 ..= 256` (unset is fine).
pub fn power_of_two_rows(
    keys: &[KeyInfo],
    source: &str,
    path: &str,
    v: Option<usize>,
) -> Result<(), SceneError> {
    match v {
        Some(v) if !((8..=256).contains(&v) && v.is_power_of_two()) => {
            Err(bad(keys, source, path, v))
        }
        _ => Ok(()),
    }
}

/// `[check.quick].side`: at least 3 on a periodic patch.
pub fn quick_side(
    keys: &[KeyInfo],
    scene: &Scene,
    source: &str,
    v: Option<usize>,
) -> Result<(), SceneError> {
    let min_side = if scene.mesh.kind == MeshKind::Periodic {
        3
    } else {
        1
    };
    int_in(keys, source, "check.quick.side", v, min_side..=2048)
}

/// The bending fit's sizes: `angles` and `radii`, full and quick.
pub fn bending_sizes(
    keys: &[KeyInfo],
    source: &str,
    angles: Option<usize>,
    radii: Option<usize>,
    quick_angles: Option<usize>,
    quick_radii: Option<usize>,
) -> Result<(), SceneError> {
    int_in(keys, source, "check.angles", angles, MIN_ANGLES..=360)?;
    int_in(keys, source, "check.radii", radii, MIN_RADII..=64)?;
    int_in(
        keys,
        source,
        "check.quick.angles",
        quick_angles,
        MIN_ANGLES..=360,
    )?;
    int_in(
        keys,
        source,
        "check.quick.radii",
        quick_radii,
        MIN_RADII..=64,
    )
}

/// The curvature range the bending fits can extrapolate from, given the
/// check's default range `(lo, hi)` for the bounds the scene leaves unset.
///
/// The leading coefficient is fit by `c₂x² + c₄x⁴ + c₆x⁶` over `x ∈ [lo,
/// hi]` and read at `x → 0` (moduli and helix, tolerance
/// [`moduli::FIT_TOLERANCE`] = 1e-6 in both). `lo` must be resolved by the
/// probes ([`probe::smallest_curvature`]) and the range wide enough that
/// the samples' round-off ([`fit::SAMPLE_NOISE`]), amplified by the
/// extrapolation ([`fit::extrapolation_gain`]), stays below the tolerance:
/// `hi/lo ≥` [`min_curvature_ratio`]. Narrower ranges made the fit
/// meaningless (the QP then failed, or `μ` came out wrong by 50 %).
pub fn curvature_range(
    keys: &[KeyInfo],
    source: &str,
    min_curvature: Option<f64>,
    max_curvature: Option<f64>,
    defaults: (f64, f64),
) -> Result<(), SceneError> {
    positive(keys, source, "check.min_curvature", min_curvature)?;
    positive_at_most(keys, source, "check.max_curvature", max_curvature, 0.5)?;
    let lo = min_curvature.unwrap_or(f64::MIN_POSITIVE);
    let hi = max_curvature.unwrap_or(0.5);
    if lo >= hi {
        return Err(bad(
            keys,
            source,
            "check.min_curvature",
            format!("{lo} (not below max_curvature = {hi})"),
        ));
    }
    let (lo, hi) = (
        min_curvature.unwrap_or(defaults.0),
        max_curvature.unwrap_or(defaults.1),
    );
    let floor = probe::smallest_curvature();
    if lo < floor {
        return Err(bad(
            keys,
            source,
            "check.min_curvature",
            format!(
                "{lo:e} (below {floor:.1e}, where round-off swamps the probes' turning angles)"
            ),
        ));
    }
    if lo >= hi {
        return Err(bad(
            keys,
            source,
            "check.min_curvature",
            format!("{lo:e} (not below max_curvature = {hi:e})"),
        ));
    }
    let ratio = min_curvature_ratio();
    if hi / lo < ratio {
        return Err(bad(
            keys,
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

/// A check with no keys of its own (its sizes come from the scene).
#[derive(Debug, Clone, PartialEq, Default, Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoKeys {}

impl CheckParams for NoKeys {
    const KEYS: &'static [KeyInfo] = &[];
    fn validate(&self, _scene: &Scene, _source: &str) -> Result<(), SceneError> {
        Ok(())
    }
}

//! Scene validation: every key's range and the combinations that make no
//! sense, each rejected with a message naming the source, key and range.

use super::keys::{describe, find_key};
use super::schema::*;
use crate::checks::{fit, moduli, probe, MIN_ANGLES};

/// Everything that can be wrong with a scene. `source` names the file (or
/// built-in) and, for overrides, the `--set` that caused it.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SceneError {
    #[error("cannot read scene file `{path}`: {message}")]
    Io { path: String, message: String },
    #[error("no built-in scene or file named `{name}`; built-in scenes: {available}")]
    UnknownScene { name: String, available: String },
    #[error("{origin}: {message}")]
    Parse { origin: String, message: String },
    #[error("{origin}: unknown key `{key}`; known keys: {known}")]
    UnknownKey {
        origin: String,
        key: String,
        known: String,
    },
    #[error("{origin}: `{spec}` is not a valid override: {message}")]
    BadOverride {
        origin: String,
        spec: String,
        message: String,
    },
    #[error("{origin}: key {key} = {value} is out of range; allowed: {allowed}")]
    BadValue {
        origin: String,
        key: String,
        value: String,
        allowed: String,
    },
    #[error("{origin}: {message}")]
    Inconsistent { origin: String, message: String },
}

fn bad(source: &str, path: &str, value: impl std::fmt::Display) -> SceneError {
    let key = find_key(path).expect("validated key is in KEYS");
    SceneError::BadValue {
        origin: source.to_string(),
        key: describe(key),
        value: value.to_string(),
        allowed: key.allowed.to_string(),
    }
}

fn positive(source: &str, path: &str, v: f64) -> Result<(), SceneError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(bad(source, path, v))
    }
}

fn non_negative(source: &str, path: &str, v: f64) -> Result<(), SceneError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(bad(source, path, v))
    }
}

fn missing(source: &str, path: &str, why: &str) -> SceneError {
    let key = find_key(path).expect("key in KEYS");
    SceneError::Inconsistent {
        origin: source.to_string(),
        message: format!(
            "key {} is required {why}; allowed: {}",
            describe(key),
            key.allowed
        ),
    }
}

/// Checks ranges and combinations.
pub fn validate(scene: &Scene, source: &str) -> Result<(), SceneError> {
    if scene.name.is_empty()
        || !scene
            .name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
    {
        return Err(bad(source, "name", format!("{:?}", scene.name)));
    }
    let m = &scene.mesh;
    positive(source, "mesh.width", m.width)?;
    positive(source, "mesh.spacing", m.spacing)?;
    if m.kind.is_strip() {
        let a = m
            .aspect_ratio
            .ok_or_else(|| missing(source, "mesh.aspect_ratio", "for strip kinds"))?;
        positive(source, "mesh.aspect_ratio", a)?;
        let ribbon = scene.model.kind == ModelKind::Ribbon;
        let rows = match (m.rows, ribbon) {
            (Some(rows), _) => rows,
            // the ribbon has no lattice: `mesh.rows` is not needed
            (None, true) => 2,
            (None, false) => return Err(missing(source, "mesh.rows", "for strip kinds")),
        };
        if !(1..=512).contains(&rows) {
            return Err(bad(source, "mesh.rows", rows));
        }
        if m.kind == MeshKind::Mobius && rows % 2 == 1 {
            return Err(bad(
                source,
                "mesh.rows",
                format!("{rows} (odd, but a Möbius band needs even m)"),
            ));
        }
        let per_row = (a * latcon::SQRT3 * rows as f64 / 2.0).round();
        if per_row < 3.0 {
            return Err(SceneError::Inconsistent {
                origin: source.to_string(),
                message: format!(
                    "a = {a} with m = {rows} gives N_l = round(a√3m/2) = {per_row} points a row; need at least 3 (raise `a` or `m`)"
                ),
            });
        }
        if per_row * (rows as f64 + 1.0) > 2e6 {
            return Err(SceneError::Inconsistent {
                origin: source.to_string(),
                message: format!(
                    "a = {a}, m = {rows} gives {} vertices; the limit is 2e6",
                    per_row * (rows as f64 + 1.0)
                ),
            });
        }
    } else {
        match m.kind {
            MeshKind::SingleTriangle => {}
            MeshKind::File => {
                match &m.path {
                    None => return Err(missing(source, "mesh.path", "for mesh.kind = file")),
                    Some(p) if p.is_empty() => return Err(bad(source, "mesh.path", "\"\"")),
                    Some(_) => {}
                }
                // strip and patch keys are ignored, as for the other kinds
            }
            _ => {
                let side = m
                    .side
                    .ok_or_else(|| missing(source, "mesh.side", "for patch kinds"))?;
                let min = if m.kind == MeshKind::Periodic { 3 } else { 1 };
                if !(min..=2048).contains(&side) {
                    return Err(bad(source, "mesh.side", side));
                }
            }
        }
    }

    if m.kind != MeshKind::File {
        for (key, set) in [
            ("mesh.path", m.path.is_some()),
            ("mesh.reference_field", m.reference_field.is_some()),
        ] {
            if set {
                return Err(inconsistent(
                    source,
                    format!(
                        "key `{key}` is used only with mesh.kind = file (mesh.kind = {})",
                        m.kind.as_str()
                    ),
                ));
            }
        }
    }
    if m.reference_field.as_deref() == Some("") {
        return Err(bad(source, "mesh.reference_field", "\"\""));
    }

    match &scene.check {
        Some(check) => validate_check(scene, check, source)?,
        None => validate_start(scene, source)?,
    }

    let md = &scene.model;
    positive(source, "model.stretchability", md.stretchability)?;
    positive(source, "model.spring_stiffness", md.spring_stiffness)?;
    validate_ribbon(scene, source)?;

    let mn = &scene.minimiser;
    non_negative(
        source,
        "minimiser.gradient_tolerance",
        mn.gradient_tolerance,
    )?;
    non_negative(source, "minimiser.energy_tolerance", mn.energy_tolerance)?;
    if let Some(0) = mn.max_iterations {
        return Err(bad(source, "minimiser.max_iterations", 0));
    }
    if !(mn.shift_decrease.is_finite() && mn.shift_decrease > 1.0) {
        return Err(bad(source, "minimiser.shift_decrease", mn.shift_decrease));
    }
    Ok(())
}

/// The `[start]` section and its combination with the mesh.
fn validate_start(scene: &Scene, source: &str) -> Result<(), SceneError> {
    let m = &scene.mesh;
    let s = &scene.start;
    non_negative(source, "start.perturbation", s.perturbation)?;
    positive(source, "start.scale", s.scale)?;
    if !s.lattice_angle.is_finite() {
        return Err(bad(source, "start.lattice_angle", s.lattice_angle));
    }
    if let Some(rho) = s.rho {
        if !(rho > 0.0 && rho < 1.0) {
            return Err(bad(source, "start.rho", rho));
        }
    }
    if let Some(r) = s.radius {
        positive(source, "start.radius", r)?;
    }
    if let Some(r) = s.bend_radius {
        positive(source, "start.bend_radius", r)?;
    }
    let shape_needs = |ok: bool, what: &str| -> Result<(), SceneError> {
        if ok {
            Ok(())
        } else {
            Err(SceneError::Inconsistent {
                origin: source.to_string(),
                message: format!(
                    "start.shape = {} needs {what}, but mesh.kind = {}",
                    s.shape.as_str(),
                    m.kind.as_str()
                ),
            })
        }
    };
    if s.shape != StartShape::File && s.path.is_some() {
        return Err(inconsistent(
            source,
            format!(
                "key `start.path` is used only with start.shape = file (start.shape = {})",
                s.shape.as_str()
            ),
        ));
    }
    match s.shape {
        StartShape::File => {
            match &s.path {
                None if m.kind != MeshKind::File => return Err(missing(
                    source,
                    "start.path",
                    "for start.shape = file (unless mesh.kind = file, whose file is the default)",
                )),
                Some(p) if p.is_empty() => return Err(bad(source, "start.path", "\"\"")),
                _ => {}
            }
        }
        StartShape::Sadowsky => {
            shape_needs(m.kind == MeshKind::Mobius, "mesh.kind = mobius")?;
            let a = m.aspect_ratio.unwrap_or(0.0);
            if a <= latcon::SQRT3 {
                return Err(bad(
                    source,
                    "mesh.aspect_ratio",
                    format!("{a} (the Sadowsky-type start needs a > √3)"),
                ));
            }
        }
        StartShape::TwistedAnnulus => {
            shape_needs(m.kind == MeshKind::Mobius, "mesh.kind = mobius")?
        }
        StartShape::Flat => shape_needs(
            !matches!(
                m.kind,
                MeshKind::Mobius | MeshKind::Annulus | MeshKind::Periodic
            ),
            "a mesh that lies flat (strip or a non-periodic patch)",
        )?,
        StartShape::Cylinder | StartShape::Sphere | StartShape::Saddle => {
            shape_needs(
                !matches!(
                    m.kind,
                    MeshKind::Mobius | MeshKind::Annulus | MeshKind::Periodic
                ),
                "a non-periodic mesh (strip or patch)",
            )?;
            if s.radius.is_none() {
                return Err(missing(
                    source,
                    "start.radius",
                    "for cylinder, sphere and saddle starts",
                ));
            }
        }
    }

    Ok(())
}

/// `model.kind = ribbon` and `[ribbon]`: a Möbius band from the
/// Sadowsky-type start, the node count and `D` in range; `[ribbon]` keys
/// only with the ribbon model.
fn validate_ribbon(scene: &Scene, source: &str) -> Result<(), SceneError> {
    if scene.model.kind != ModelKind::Ribbon {
        if scene.ribbon.is_some() {
            return Err(inconsistent(
                source,
                format!(
                    "the [ribbon] keys apply to model.kind = ribbon, but model.kind = {}",
                    scene.model.kind.as_str()
                ),
            ));
        }
        return Ok(());
    }
    if scene.check.is_some() {
        return Err(inconsistent(
            source,
            "model.kind = ribbon computes a shape; it takes no [check]".to_string(),
        ));
    }
    if scene.mesh.kind != MeshKind::Mobius || scene.start.shape != StartShape::Sadowsky {
        return Err(inconsistent(
            source,
            format!(
                "model.kind = ribbon needs mesh.kind = mobius and start.shape = sadowsky (the ribbon starts from the Sadowsky-type band's centreline), got mesh.kind = {}, start.shape = {}",
                scene.mesh.kind.as_str(),
                scene.start.shape.as_str()
            ),
        ));
    }
    let spec = scene.ribbon.unwrap_or_default();
    int_in(
        source,
        "ribbon.nodes",
        Some(spec.nodes),
        latcon_ribbon::MIN_NODES..=latcon_ribbon::MAX_NODES,
    )?;
    if let Some(d) = spec.bending_stiffness {
        positive(source, "ribbon.bending_stiffness", d)?;
    }
    Ok(())
}

fn inconsistent(source: &str, message: String) -> SceneError {
    SceneError::Inconsistent {
        origin: source.to_string(),
        message,
    }
}

fn int_in(
    source: &str,
    path: &str,
    v: Option<usize>,
    range: std::ops::RangeInclusive<usize>,
) -> Result<(), SceneError> {
    match v {
        Some(v) if !range.contains(&v) => Err(bad(source, path, v)),
        _ => Ok(()),
    }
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
fn validate_check(scene: &Scene, c: &CheckSpec, source: &str) -> Result<(), SceneError> {
    if scene.start != StartSpec::default() {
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
    // the registered check's own requirements (harness::registry)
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

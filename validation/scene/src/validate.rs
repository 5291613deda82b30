//! Scene validation: every key's range and the combinations that make no
//! sense, each rejected with a message naming the source, key and range.

use super::keys::{describe, find_key};
use super::schema::*;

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
    super::keys::out_of_range(super::KEYS, source, path, value)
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
    validate_sections(scene, source, true)
}

/// [`validate`] but for `[start]` (a scene whose configurations its user
/// builds itself).
pub fn validate_without_start(scene: &Scene, source: &str) -> Result<(), SceneError> {
    validate_sections(scene, source, false)
}

fn validate_sections(scene: &Scene, source: &str, with_start: bool) -> Result<(), SceneError> {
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

    if with_start {
        validate_start(scene, source)?;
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
    if let Some(c) = spec.ruling_switch {
        positive(source, "ribbon.ruling_switch", c)?;
    }
    Ok(())
}

/// An inconsistent combination of keys, in words.
pub fn inconsistent(source: &str, message: String) -> SceneError {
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
    int_in_table(super::KEYS, source, path, v, range)
}

/// `v`, if set, in `range`; else the out-of-range error of key `path` of
/// `keys` (a scene's or a check scene's table).
pub fn int_in_table(
    keys: &[super::KeyInfo],
    source: &str,
    path: &str,
    v: Option<usize>,
    range: std::ops::RangeInclusive<usize>,
) -> Result<(), SceneError> {
    match v {
        Some(v) if !range.contains(&v) => Err(super::keys::out_of_range(keys, source, path, v)),
        _ => Ok(()),
    }
}

//! Check scenes: a scene file with a `[check]` section. The scene part
//! (`[mesh]`, `[model]`, `[minimiser]`) is the scene layer's, parsed and
//! validated there; the `[check]` section is this layer's ([`CheckSpec`]),
//! with its keys ([`CHECK_KEYS`]) and validation (`validate.rs`).
//!
//! Lives here: [`CheckScene`], [`CHECK_KEYS`], the built-in check scenes
//! ([`builtin_check_scenes`]), and the loaders: [`load_check_scene`] for a
//! check scene, [`load_any`] for whatever a name or file holds (what
//! `latcon run` and the report take).

use super::spec::{CheckKind, CheckSpec};
use super::validate::validate_check;
use latcon_scene::keys::{apply_overrides_in, check_names_in, names_of, KeyInfo, KEYS};
use latcon_scene::{self as scene, BuiltinScene, Scene, SceneError};
use latcon_scene::{key, names_key};

/// A check scene: the scene its check reads its sizes and lattice from,
/// and its `[check]` section.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckScene {
    pub scene: Scene,
    pub check: CheckSpec,
}

/// The keys of a `[check]` section, as the scene layer's [`KEYS`] are the
/// scene's.
pub const CHECK_KEYS: &[KeyInfo] = &[
    names_key!(
        "check.kind",
        Some("check"),
        || names_of(CheckKind::ALL, CheckKind::as_str),
        ""
    ),
    key!(
        "check.angles",
        Some("angles"),
        Int,
        "integer 3 ..= 360 (lattice angles φ; an isotropy spread needs at least 3)"
    ),
    key!(
        "check.radii",
        Some("radii"),
        Int,
        "integer 4 ..= 64 (radii per probe)"
    ),
    key!(
        "check.min_curvature",
        None,
        Float,
        "9.9e-10 ≤ min_curvature, max_curvature/min_curvature ≥ 1.00045 (r0/r; the bending fit extrapolates to r0/r → 0)"
    ),
    key!(
        "check.max_curvature",
        None,
        Float,
        "min_curvature < max_curvature ≤ 0.5 (r0/r)"
    ),
    key!(
        "check.strains",
        Some("strains"),
        Int,
        "integer 3 ..= 64 (strain magnitudes, each ±; the membrane fit has 5 unknowns)"
    ),
    key!("check.max_strain", None, Float, "0 < max_strain ≤ 0.5"),
    key!(
        "check.max_rows",
        None,
        Int,
        "power of two 8 ..= 256 (helix strips m = 2, 4, …)"
    ),
    key!(
        "check.per_row",
        None,
        Int,
        "integer 8 ..= 4096 (helix strips N_l)"
    ),
    key!(
        "check.relaxed_max_side",
        None,
        Int,
        "integer 3 ..= 2048 (dilatation, relaxed variant)"
    ),
    key!(
        "check.young_modulus",
        None,
        Float,
        "finite, > 0 (N/m; graphene)"
    ),
    key!("check.poisson_ratio", None, Float, "-1 < ν < 1 (graphene)"),
    key!(
        "check.bending_modulus",
        None,
        Float,
        "finite, > 0 (N m; graphene)"
    ),
    key!(
        "check.area_modulus_bound",
        None,
        Float,
        "finite, > 0 (N/m; graphene)"
    ),
    key!(
        "check.quick.side",
        None,
        Int,
        "integer 1 ..= 2048 (≥ 3 for periodic)"
    ),
    key!("check.quick.angles", None, Int, "integer 3 ..= 360"),
    key!("check.quick.radii", None, Int, "integer 4 ..= 64"),
    key!("check.quick.strains", None, Int, "integer 3 ..= 64"),
    key!("check.quick.max_rows", None, Int, "power of two 8 ..= 256"),
    key!("check.quick.per_row", None, Int, "integer 8 ..= 4096"),
    key!(
        "check.quick.relaxed_max_side",
        None,
        Int,
        "integer 3 ..= 2048"
    ),
];

/// The built-in check scenes, embedded in the binary from
/// `validation/checks/scenes/*.toml`.
const BUILTIN: &[BuiltinScene] = &[
    BuiltinScene {
        name: "moduli",
        toml: include_str!("../scenes/moduli.toml"),
    },
    BuiltinScene {
        name: "helix",
        toml: include_str!("../scenes/helix.toml"),
    },
    BuiltinScene {
        name: "dilatation",
        toml: include_str!("../scenes/dilatation.toml"),
    },
    BuiltinScene {
        name: "graphene",
        toml: include_str!("../scenes/graphene.toml"),
    },
    BuiltinScene {
        name: "soft-mode",
        toml: include_str!("../scenes/soft-mode.toml"),
    },
    BuiltinScene {
        name: "inextensible-limit",
        toml: include_str!("../scenes/inextensible-limit.toml"),
    },
];

/// All built-in check scenes, in the registry's order.
pub fn builtin_check_scenes() -> &'static [BuiltinScene] {
    BUILTIN
}

/// The built-in check scene called `name`, if any.
pub fn builtin_check_scene(name: &str) -> Option<&'static BuiltinScene> {
    BUILTIN.iter().find(|b| b.name == name)
}

/// Every key a check scene may set: the scene's and its `[check]`'s.
pub fn check_scene_keys() -> Vec<KeyInfo> {
    KEYS.iter().chain(CHECK_KEYS).copied().collect()
}

/// Parses a check scene's text: overrides applied (scene and `[check]`
/// keys), the scene part through the scene layer, the `[check]` section
/// deserialised and validated against the scene.
pub fn parse_check_scene(
    text: &str,
    source: &str,
    overrides: &[String],
    base: Option<&std::path::Path>,
) -> Result<CheckScene, SceneError> {
    let mut value = scene::parse_value(text, source, base)?;
    apply_overrides_in(&check_scene_keys(), &mut value, overrides, source)?;
    check_names_in(CHECK_KEYS, &value, source)?;
    let table = value.as_table_mut().expect("a TOML document is a table");
    let has_start = table.contains_key("start");
    let check_value = table
        .remove("check")
        .ok_or_else(|| SceneError::Inconsistent {
            origin: source.to_string(),
            message: "a check scene needs a [check] section".to_string(),
        })?;
    let scene = scene::from_value_without_start(value, source)?;
    let check: CheckSpec =
        check_value
            .try_into()
            .map_err(|e: toml::de::Error| SceneError::Parse {
                origin: source.to_string(),
                message: format!("[check]: {e}"),
            })?;
    validate_check(&scene, &check, has_start, source)?;
    Ok(CheckScene { scene, check })
}

/// What a scene name or file holds: a scene or a check scene.
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)] // one value per command, moved once
pub enum Loaded {
    Scene(Scene),
    Check(CheckScene),
}

/// Loads a built-in scene, built-in check scene or scene file by name,
/// with `overrides`; a file with a `[check]` section is a check scene.
/// Returns it and where it came from (for messages).
pub fn load_any(spec: &str, overrides: &[String]) -> Result<(Loaded, String), SceneError> {
    if let Some(b) = builtin_check_scene(spec) {
        let source = format!("built-in scene `{}`", b.name);
        let c = parse_check_scene(b.toml, &source, overrides, None)?;
        return Ok((Loaded::Check(c), source));
    }
    let (text, source) = scene::load_text(spec).map_err(|e| match e {
        SceneError::UnknownScene { name, available } => SceneError::UnknownScene {
            name,
            available: names_of_all(&available),
        },
        e => e,
    })?;
    if scene::builtin_scene(spec).is_some() {
        return Ok((
            Loaded::Scene(scene::parse(&text, &source, overrides)?),
            source,
        ));
    }
    let base = std::path::Path::new(spec).parent();
    let is_check = toml::from_str::<toml::Value>(&text)
        .ok()
        .is_some_and(|v| v.get("check").is_some());
    Ok(if is_check {
        (
            Loaded::Check(parse_check_scene(&text, &source, overrides, base)?),
            source,
        )
    } else {
        (
            Loaded::Scene(scene::parse_in(&text, &source, overrides, base)?),
            source,
        )
    })
}

/// The built-in scenes' names followed by the check scenes'.
fn names_of_all(scenes: &str) -> String {
    let checks: Vec<&str> = BUILTIN.iter().map(|b| b.name).collect();
    format!("{scenes}, {}", checks.join(", "))
}

/// Loads a check scene by built-in name or file.
pub fn load_check_scene(
    spec: &str,
    overrides: &[String],
) -> Result<(CheckScene, String), SceneError> {
    match load_any(spec, overrides)? {
        (Loaded::Check(c), source) => Ok((c, source)),
        (Loaded::Scene(s), source) => Err(SceneError::Inconsistent {
            origin: source,
            message: format!("scene `{}` has no [check] section", s.name),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_check_scene_parses_and_validates() {
        for b in builtin_check_scenes() {
            let source = format!("built-in scene `{}`", b.name);
            let c = parse_check_scene(b.toml, &source, &[], None).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(c.scene.name, b.name, "file name and `name` key agree");
            assert!(!b.description().is_empty());
        }
        // one scene per registered check, in the registry's order
        let kinds: Vec<CheckKind> = builtin_check_scenes()
            .iter()
            .map(|b| {
                parse_check_scene(b.toml, "t", &[], None)
                    .unwrap()
                    .check
                    .kind
            })
            .collect();
        assert_eq!(kinds, CheckKind::ALL);
    }
}

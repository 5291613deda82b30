//! Check scenes: a scene file with a `[check]` section. The scene part
//! (`[mesh]`, `[model]`, `[minimiser]`) is the scene layer's, parsed and
//! validated there; the `[check]` section is this layer's: `kind` names a
//! registered check ([`CheckKind`]), the rest are that check's own keys
//! ([`CheckSpec`], each check's [`crate::params::CheckParams`] type).
//!
//! Lives here: [`CheckScene`], the built-in check scenes (one per registered
//! check, listed by the registry)
//! ([`builtin_check_scenes`]), and the loaders: [`load_check_scene`] for a
//! check scene, [`load_any`] for whatever a name or file holds (what
//! `latcon run` and the report take).

use serde::Deserialize;

use super::registry::{
    all_check_keys, check_requirements, CheckKind, CheckSpec, CHECK_SCENES, KIND_KEY,
};
use latcon_scene::keys::{apply_overrides_in, check_names_in, KeyInfo, KEYS};
use latcon_scene::{self as scene, BuiltinScene, Scene, SceneError};

/// A check scene: the scene its check reads its sizes and lattice from,
/// and its `[check]` section.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckScene {
    pub scene: Scene,
    pub check: CheckSpec,
}

/// All built-in check scenes, in the registry's order.
pub fn builtin_check_scenes() -> &'static [BuiltinScene] {
    &CHECK_SCENES
}

/// The built-in check scene called `name`, if any.
pub fn builtin_check_scene(name: &str) -> Option<&'static BuiltinScene> {
    CHECK_SCENES.iter().find(|b| b.name == name)
}

/// Every key a check scene may set: the scene's and every registered
/// check's `[check]` keys (a check refuses the keys of others when its
/// section is deserialised).
pub fn check_scene_keys() -> Vec<KeyInfo> {
    KEYS.iter().copied().chain(all_check_keys()).collect()
}

/// `check.kind` alone (the rest of the section is the check's).
#[derive(Deserialize)]
struct KindOnly {
    kind: CheckKind,
}

fn parse_error(source: &str, e: toml::de::Error) -> SceneError {
    SceneError::Parse {
        origin: source.to_string(),
        message: format!("[check]: {e}"),
    }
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
    check_names_in(&[KIND_KEY], &value, source)?;
    let table = value.as_table_mut().expect("a TOML document is a table");
    let has_start = table.contains_key("start");
    let mut check_value = table
        .remove("check")
        .ok_or_else(|| SceneError::Inconsistent {
            origin: source.to_string(),
            message: "a check scene needs a [check] section".to_string(),
        })?;
    let scene = scene::from_value_without_start(value, source)?;
    let kind = KindOnly::deserialize(check_value.clone())
        .map_err(|e| parse_error(source, e))?
        .kind;
    check_requirements(&scene, kind, has_start, source)?;
    if let Some(t) = check_value.as_table_mut() {
        t.remove("kind");
    }
    let check = kind
        .parse_params(check_value)
        .map_err(|e| parse_error(source, e))?;
    check.validate(&scene, source)?;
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
    let checks: Vec<&str> = CHECK_SCENES.iter().map(|b| b.name).collect();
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
                    .kind()
            })
            .collect();
        assert_eq!(kinds, CheckKind::ALL);
    }
}

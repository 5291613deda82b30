//! latcon-scene: scenes — small declarative TOML files saying what to
//! compute (docs/design.md §9) — and running them.
//!
//! Lives here: the scene schema ([`Scene`] and its sections, made of the
//! model crates' own types), loading from a file or a built-in name,
//! `--set key=value` overrides ([`keys`]), validation with errors that name
//! the source, the key and the allowed range ([`validate`]); [`run`], one
//! scene from mesh to written results; [`mutant`], the deliberately wrong
//! models a run can be built under; [`panics`], a panic inside a run
//! reported as an error. It knows no checks: check scenes are
//! latcon-checks'.
//!
//! May be touched: add keys (schema struct + [`keys::KEYS`] row + a range
//! check in `validate.rs`); keep `deny_unknown_fields` everywhere.

pub mod builtin;
pub mod keys;
pub mod mutant;
pub mod panics;
pub mod run;
pub mod schema;
pub mod validate;

pub use builtin::{builtin_scene, builtin_scenes, BuiltinScene};
pub use keys::{apply_overrides, KeyInfo, KEYS};
pub use schema::*;
pub use validate::SceneError;

/// Loads a scene by built-in name or file path, applies `overrides`
/// (`key=value` strings) and validates it. (Check scenes, which hold a
/// `[check]` section, are loaded by the checks layer.)
///
/// File paths in a scene *file* (`mesh.path`, `start.path`) are relative
/// to that file's directory, so a scene and its meshes move together;
/// paths in `--set` overrides and in built-in scenes are relative to the
/// current directory, like every other command-line path.
pub fn load(spec: &str, overrides: &[String]) -> Result<(Scene, String), SceneError> {
    let (text, source) = load_text(spec)?;
    let base = builtin_scene(spec)
        .is_none()
        .then(|| std::path::Path::new(spec).parent().map(|p| p.to_path_buf()))
        .flatten();
    let scene = parse_in(&text, &source, overrides, base.as_deref())?;
    Ok((scene, source))
}

impl Scene {
    /// The scene validated as a loaded one is, for a scene built as a
    /// value (`Scene { model: …, ..base }`): an error names `source` and
    /// the key.
    pub fn validated(self, source: &str) -> Result<Scene, SceneError> {
        validate::validate(&self, source)?;
        Ok(self)
    }

    /// The strip mesh of aspect ratio `aspect_ratio` with `rows` row gaps,
    /// the rest of the mesh section kept.
    pub fn with_strip(self, aspect_ratio: f64, rows: usize) -> Scene {
        Scene {
            mesh: MeshSpec {
                aspect_ratio: Some(aspect_ratio),
                rows: Some(rows),
                ..self.mesh
            },
            ..self
        }
    }

    /// The same model at stretchability `k`.
    pub fn with_stretchability(self, k: f64) -> Scene {
        Scene {
            model: ModelSpec {
                stretchability: k,
                ..self.model
            },
            ..self
        }
    }

    /// The same minimiser stopping at `‖∇E‖₂ ≤ gradient_tolerance`.
    pub fn with_gradient_tolerance(self, gradient_tolerance: f64) -> Scene {
        Scene {
            minimiser: MinimiserSpec {
                gradient_tolerance,
                ..self.minimiser
            },
            ..self
        }
    }
}

/// Scene keys holding file paths.
pub const PATH_KEYS: [(&str, &str); 2] = [("mesh", "path"), ("start", "path")];

/// The TOML text of a scene given by built-in name or file path, and a
/// description of where it came from (for messages).
pub fn load_text(spec: &str) -> Result<(String, String), SceneError> {
    Ok(if let Some(b) = builtin_scene(spec) {
        (b.toml.to_string(), format!("built-in scene `{}`", b.name))
    } else {
        let path = std::path::Path::new(spec);
        if path.exists() {
            let text = std::fs::read_to_string(path).map_err(|e| SceneError::Io {
                path: spec.to_string(),
                message: e.to_string(),
            })?;
            (text, format!("scene file `{spec}`"))
        } else {
            return Err(SceneError::UnknownScene {
                name: spec.to_string(),
                available: builtin_scenes()
                    .iter()
                    .map(|b| b.name)
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        }
    })
}

/// Parses scene text, applies overrides, deserialises and validates.
pub fn parse(text: &str, source: &str, overrides: &[String]) -> Result<Scene, SceneError> {
    parse_in(text, source, overrides, None)
}

/// [`parse`], with the relative file paths of the text (not of the
/// overrides) resolved against `base`.
pub fn parse_in(
    text: &str,
    source: &str,
    overrides: &[String],
    base: Option<&std::path::Path>,
) -> Result<Scene, SceneError> {
    let mut value = parse_value(text, source, base)?;
    apply_overrides(&mut value, overrides, source)?;
    from_value(value, source)
}

/// Scene text as a TOML value, its relative file paths resolved against
/// `base` (the first step of [`parse_in`], for a document that holds a
/// scene among other sections).
pub fn parse_value(
    text: &str,
    source: &str,
    base: Option<&std::path::Path>,
) -> Result<toml::Value, SceneError> {
    let mut value: toml::Value = toml::from_str(text).map_err(|e| SceneError::Parse {
        origin: source.to_string(),
        message: e.to_string(),
    })?;
    if let Some(base) = base {
        for (section, key) in PATH_KEYS {
            let slot = value
                .get_mut(section)
                .and_then(|t| t.as_table_mut())
                .and_then(|t| t.get_mut(key));
            if let Some(toml::Value::String(p)) = slot {
                if std::path::Path::new(p.as_str()).is_relative() && !p.is_empty() {
                    *p = base.join(p.as_str()).display().to_string();
                }
            }
        }
    }
    Ok(value)
}

/// A scene from its TOML value (overrides applied): registry names
/// checked, deserialised, file defaults filled in, validated.
pub fn from_value(value: toml::Value, source: &str) -> Result<Scene, SceneError> {
    let scene = deserialise(value, source)?;
    validate::validate(&scene, source)?;
    Ok(scene)
}

/// [`from_value`] for a scene whose configurations its user builds itself
/// (a check scene's): every section validated but `[start]`, which it
/// does not use.
pub fn from_value_without_start(value: toml::Value, source: &str) -> Result<Scene, SceneError> {
    let scene = deserialise(value, source)?;
    validate::validate_without_start(&scene, source)?;
    Ok(scene)
}

fn deserialise(value: toml::Value, source: &str) -> Result<Scene, SceneError> {
    keys::check_names(&value, source)?;
    let scene: Scene = value
        .try_into()
        .map_err(|e: toml::de::Error| SceneError::Parse {
            origin: source.to_string(),
            message: e.to_string(),
        })?;
    let mut scene = scene;
    // `start.shape = file` on a file mesh defaults to the mesh file
    if scene.start.shape == StartShape::File
        && scene.start.path.is_none()
        && scene.mesh.kind == MeshKind::File
    {
        scene.start.path = scene.mesh.path.clone();
    }
    Ok(scene)
}

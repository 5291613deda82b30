//! Built-in scenes, embedded in the binary from `validation/scene/scenes/*.toml`
//! (the check scenes are latcon-checks': `latcon_checks::scene`).
//!
//! May be touched: add a scene file and one line to [`BUILTIN`].

/// A scene shipped with the binary.
#[derive(Debug, Clone, Copy)]
pub struct BuiltinScene {
    pub name: &'static str,
    pub toml: &'static str,
}

const BUILTIN: &[BuiltinScene] = &[
    BuiltinScene {
        name: "mobius",
        toml: include_str!("../scenes/mobius.toml"),
    },
    BuiltinScene {
        name: "mobius-continuum",
        toml: include_str!("../scenes/mobius-continuum.toml"),
    },
    BuiltinScene {
        name: "mobius-ribbon",
        toml: include_str!("../scenes/mobius-ribbon.toml"),
    },
    BuiltinScene {
        name: "cylinder-continuum",
        toml: include_str!("../scenes/cylinder-continuum.toml"),
    },
];

/// All built-in scenes, in listing order.
pub fn builtin_scenes() -> &'static [BuiltinScene] {
    BUILTIN
}

/// The built-in scene called `name`, if any.
pub fn builtin_scene(name: &str) -> Option<&'static BuiltinScene> {
    BUILTIN.iter().find(|b| b.name == name)
}

impl BuiltinScene {
    /// The scene's one-line description (from its `description` key).
    pub fn description(&self) -> String {
        toml::from_str::<toml::Value>(self.toml)
            .ok()
            .and_then(|v| {
                v.get("description")
                    .and_then(|d| d.as_str().map(String::from))
            })
            .unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_parses_and_validates() {
        for b in builtin_scenes() {
            let source = format!("built-in scene `{}`", b.name);
            let scene = crate::parse(b.toml, &source, &[]).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(scene.name, b.name, "file name and `name` key agree");
            assert!(!b.description().is_empty());
        }
    }
}

//! The registry of numerical checks: the [`Check`] trait a check
//! implements, and the one list a check is registered in (the
//! `register_checks!` call at the bottom: one line per check).
//!
//! Lives here: [`Check`] (a check's `[check]` keys as its own
//! [`CheckParams`] type, its requirements on the scene, its computation
//! returning [`CheckResult`]s and its report section), [`CheckKind`] (the
//! registered checks' names: `ALL`, `as_str`, `entry`), [`CheckSpec`] (a
//! check scene's `[check]` section: which check, with its keys, typed),
//! [`CheckEntry`] and [`CheckRun`] (the type-erased forms the report,
//! `latcon run <check scene>` and scene validation use), and the keys of
//! every check ([`all_check_keys`], [`KIND_KEY`]).
//!
//! Adding a check: its folder (`checks/<name>/`: the computation, an
//! `impl Check`, its keys' type in `params.rs`, its section; `pub mod` in
//! `lib.rs`), its built-in scene `scenes/<name>.toml`, and one line in
//! `register_checks!` below. The report, `latcon run`, `latcon scenes`
//! (`--keys`) and scene validation then pick it up.

use crate::error::CheckError;
use serde::{Deserialize, Serialize};

use super::params::CheckParams;
use crate::CheckResult;
use latcon::minimise::Method;
use latcon_lattice::LatticeTerms;
use latcon_report::Section;
use latcon_scene::keys::{names_of, KeyInfo};
use latcon_scene::mutant::Mutant;
use latcon_scene::{names_key, BuiltinScene, MeshKind, Scene, SceneError};

/// A numerical check.
pub trait Check {
    /// Its `[check]` keys (without `kind`).
    type Params: CheckParams;
    /// Everything it computed (serialised under `data.<name>` in the
    /// report's `results.json` and by `latcon run`).
    type Output: Serialize;
    /// The mesh, model and minimiser its scene must have.
    const REQUIRES: Requirements;
    /// Runs it with the sizes of `scene` and `params` (`quick`: their
    /// quick variants) on the model `mutant` makes wrong (`None`: the true
    /// model).
    fn run(
        scene: &Scene,
        params: &Self::Params,
        quick: bool,
        mutant: Option<Mutant>,
    ) -> Result<Self::Output, CheckError>;
    /// Its compared numbers.
    fn results(output: &Self::Output) -> &[CheckResult];
    /// Its report section.
    fn section(output: &Self::Output) -> Section;
    /// What the report's opening section says of it: sentences computed
    /// from its output, each linking to its section (none by default).
    fn findings(_output: &Self::Output) -> Vec<String> {
        Vec::new()
    }
}

/// What a check scene must be, for scene validation.
#[derive(Debug, Clone, Copy)]
pub struct Requirements {
    pub mesh: &'static [MeshKind],
    pub terms: &'static [LatticeTerms],
    /// The minimiser it needs (`None`: it evaluates without minimising).
    pub method: Option<Method>,
    /// The same in words, for the error message.
    pub what: &'static str,
}

/// One run of a check, type-erased.
pub struct CheckRun {
    pub results: Vec<CheckResult>,
    pub section: Section,
    /// Its sentences for the report's opening section ([`Check::findings`]).
    pub findings: Vec<String>,
    pub data: serde_json::Value,
}

/// A registered check, type-erased.
pub struct CheckEntry {
    pub name: &'static str,
    pub requires: Requirements,
    /// Its `[check]` keys.
    pub keys: &'static [KeyInfo],
}

fn entry<C: Check>(name: &'static str) -> CheckEntry {
    CheckEntry {
        name,
        requires: C::REQUIRES,
        keys: <C::Params as CheckParams>::KEYS,
    }
}

fn run_erased<C: Check>(
    scene: &Scene,
    params: &C::Params,
    quick: bool,
    mutant: Option<Mutant>,
) -> Result<CheckRun, CheckError> {
    let out = C::run(scene, params, quick, mutant)?;
    Ok(CheckRun {
        results: C::results(&out).to_vec(),
        section: C::section(&out),
        findings: C::findings(&out),
        data: serde_json::to_value(&out).map_err(|e| e.to_string())?,
    })
}

/// `check.kind`: the registered checks' names.
pub const KIND_KEY: KeyInfo = names_key!(
    "check.kind",
    Some("check"),
    || names_of(CheckKind::ALL, CheckKind::as_str),
    ""
);

/// Every `[check]` key of every registered check (`check.kind` first),
/// each once, with the checks that take it.
pub fn check_keys_with_owners() -> Vec<(KeyInfo, Vec<&'static str>)> {
    let mut out: Vec<(KeyInfo, Vec<&'static str>)> = vec![(KIND_KEY, Vec::new())];
    for kind in CheckKind::ALL {
        let e = kind.entry();
        for key in e.keys {
            match out.iter_mut().find(|(k, _)| k.path == key.path) {
                Some((_, owners)) => owners.push(e.name),
                None => out.push((*key, vec![e.name])),
            }
        }
    }
    out
}

/// Every `[check]` key of every registered check, each once (the first
/// check's wording where two share a path).
pub fn all_check_keys() -> Vec<KeyInfo> {
    check_keys_with_owners()
        .into_iter()
        .map(|(k, _)| k)
        .collect()
}

/// The scene a check kind runs on must have what its check requires, and
/// no `[start]` (a check builds its own configurations).
pub(crate) fn check_requirements(
    scene: &Scene,
    kind: CheckKind,
    has_start: bool,
    source: &str,
) -> Result<(), SceneError> {
    use latcon_scene::validate::inconsistent;
    if has_start {
        return Err(inconsistent(
            source,
            "a check scene builds its own configurations; remove the [start] section".into(),
        ));
    }
    if scene.model.kind == latcon_scene::ModelKind::Ribbon {
        return Err(inconsistent(
            source,
            "model.kind = ribbon computes a shape; it takes no [check]".to_string(),
        ));
    }
    let req = kind.entry().requires;
    if !req.mesh.contains(&scene.mesh.kind)
        || !req.terms.contains(&scene.model.terms)
        || scene.minimiser.method != req.method
    {
        return Err(inconsistent(
            source,
            format!(
                "check.kind = {} needs {} (got mesh.kind = {}, model.terms = {:?}, minimiser.method = {})",
                kind.as_str(),
                req.what,
                scene.mesh.kind.as_str(),
                scene.model.terms,
                scene.minimiser.method_name()
            ),
        ));
    }
    Ok(())
}

/// The leaf paths of a JSON object (`prefix.key`, nested objects joined
/// with dots).
#[cfg(test)]
fn paths_of(value: &serde_json::Value, prefix: &str, out: &mut Vec<String>) {
    if let Some(map) = value.as_object() {
        for (k, v) in map {
            let path = format!("{prefix}.{k}");
            if v.is_object() {
                paths_of(v, &path, out);
            } else {
                out.push(path);
            }
        }
    }
}

/// Declares the registered checks: `Variant = "scene name" => CheckType`.
/// Generates [`CheckKind`] (with `ALL`, `as_str`, `entry`) and
/// [`CheckSpec`] (one variant per check holding its typed keys).
macro_rules! register_checks {
    ($($variant:ident = $name:literal => $check:ty,)*) => {
        /// Which numerical check a check scene runs (`check.kind`).
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
        pub enum CheckKind {
            $(#[serde(rename = $name)] $variant,)*
        }

        /// A check scene's `[check]` section: which check, and its keys as
        /// that check's own type.
        #[derive(Debug, Clone, PartialEq)]
        pub enum CheckSpec {
            $($variant(<$check as Check>::Params),)*
        }

        /// The built-in check scenes, one per registered check, in the
        /// registry's order: `validation/checks/scenes/<name>.toml`.
        pub(crate) const CHECK_SCENES: [BuiltinScene; [$($name),*].len()] = [$(BuiltinScene {
            name: $name,
            toml: include_str!(concat!("../scenes/", $name, ".toml")),
        },)*];

        impl CheckKind {
            /// Every registered check, in the report's order.
            pub const ALL: [CheckKind; [$($name),*].len()] = [$(CheckKind::$variant,)*];

            /// Its scene name (`check.kind`).
            pub fn as_str(self) -> &'static str {
                match self {
                    $(CheckKind::$variant => $name,)*
                }
            }

            /// The registered check, type-erased.
            pub fn entry(self) -> CheckEntry {
                match self {
                    $(CheckKind::$variant => entry::<$check>($name),)*
                }
            }

            /// The dotted paths of its keys type's fields (`check.<field>`,
            /// `check.quick.<field>`), read off the type by serialising its
            /// default: what the key table must list.
            #[cfg(test)]
            pub(crate) fn fields_of_keys(self) -> Vec<String> {
                let value = match self {
                    $(CheckKind::$variant => serde_json::to_value(
                        <<$check as Check>::Params as Default>::default(),
                    ),)*
                }
                .expect("keys serialise");
                let mut out = Vec::new();
                paths_of(&value, "check", &mut out);
                out
            }

            /// Its keys from a `[check]` table without `kind`.
            pub(crate) fn parse_params(
                self,
                table: toml::Value,
            ) -> Result<CheckSpec, toml::de::Error> {
                Ok(match self {
                    $(CheckKind::$variant => CheckSpec::$variant(table.try_into()?),)*
                })
            }
        }

        impl CheckSpec {
            /// Which check.
            pub fn kind(&self) -> CheckKind {
                match self {
                    $(CheckSpec::$variant(_) => CheckKind::$variant,)*
                }
            }

            /// Its keys' ranges against the scene.
            pub(crate) fn validate(&self, scene: &Scene, source: &str) -> Result<(), SceneError> {
                match self {
                    $(CheckSpec::$variant(p) => p.validate(scene, source),)*
                }
            }

            /// Runs it on `scene`.
            pub(crate) fn run(
                &self,
                scene: &Scene,
                quick: bool,
                mutant: Option<Mutant>,
            ) -> Result<CheckRun, CheckError> {
                match self {
                    $(CheckSpec::$variant(p) => run_erased::<$check>(scene, p, quick, mutant),)*
                }
            }
        }
    };
}

register_checks! {
    Moduli = "moduli" => crate::moduli::ModuliCheck,
    Helix = "helix" => crate::helix::HelixCheck,
    Dilatation = "dilatation" => crate::dilatation::DilatationCheck,
    Graphene = "graphene" => crate::graphene::GrapheneCheck,
    SoftMode = "soft-mode" => crate::soft_mode::SoftModeCheck,
    InextensibleLimit = "inextensible-limit" => crate::inextensible::InextensibleCheck,
}

/// Runs the check a scene names and returns its results as JSON (the
/// check's output plus `summary`); a panic inside is an error.
pub fn run_check_scene(
    scene: &super::scene::CheckScene,
    quick: bool,
    mutant: Option<Mutant>,
) -> Result<(CheckRun, serde_json::Value), CheckError> {
    let run = latcon_scene::panics::catch(|| scene.check.run(&scene.scene, quick, mutant))?;
    let json = serde_json::json!({
        "scene": scene.scene.name,
        "kind": scene.check.kind().as_str(),
        "quick": quick,
        "summary": crate::Summary::of(&run.results),
        "results": run.data,
    });
    Ok((run, json))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_checks_key_table_is_its_keys_type() {
        // the table `scenes --keys` prints and `--set` uses, against the
        // fields of the check's own keys type: a key listed that the type
        // lacks would be refused when set, a field not listed could not be
        // set with --set nor found in the docs
        for kind in CheckKind::ALL {
            let mut fields = kind.fields_of_keys();
            let mut listed: Vec<String> = kind
                .entry()
                .keys
                .iter()
                .map(|k| k.path.to_string())
                .collect();
            fields.sort();
            listed.sort();
            assert_eq!(fields, listed, "{}", kind.as_str());
        }
    }

    #[test]
    fn a_check_refuses_the_keys_of_other_checks() {
        // `angles` is the moduli and helix checks' key; the dilatation
        // check has no lattice angles, and a scene setting them is refused
        // (before each check owned its keys it was accepted and ignored)
        for (scene, set) in [
            ("dilatation", "angles=5"),
            ("graphene", "check.max_strain=0.1"),
            ("inextensible-limit", "check.max_rows=16"),
            ("soft-mode", "check.quick.side=3"),
        ] {
            let e = match crate::scene::load_check_scene(scene, &[set.to_string()]) {
                Ok(_) => panic!("{scene} accepted {set}"),
                Err(e) => e.to_string(),
            };
            let key = set.split('=').next().unwrap().rsplit('.').next().unwrap();
            assert!(e.contains(&format!("`{key}`")), "{scene} {set}: {e}");
        }
        // and accepts its own
        assert!(crate::scene::load_check_scene("helix", &["angles=5".into()]).is_ok());
    }

    #[test]
    fn every_registered_check_has_a_builtin_scene_that_satisfies_its_requirements() {
        for kind in CheckKind::ALL {
            let e = kind.entry();
            assert_eq!(e.name, kind.as_str());
            let (c, _) = crate::scene::load_check_scene(e.name, &[]).unwrap();
            assert_eq!(c.check.kind(), kind);
            let scene = &c.scene;
            assert!(e.requires.mesh.contains(&scene.mesh.kind), "{}", e.name);
            assert!(e.requires.terms.contains(&scene.model.terms), "{}", e.name);
            assert_eq!(e.requires.method, scene.minimiser.method, "{}", e.name);
        }
    }
}

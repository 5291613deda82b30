//! Scene keys, their short aliases, and `--set key=value` overrides.
//!
//! Lives here: [`KEYS`] (every settable key: dotted path, alias, type,
//! allowed values — the one table the CLI, the validator's messages and the
//! the manual (docs/)'s key list come from) and [`apply_overrides`].

use super::schema::{MeshKind, ModelKind, StartShape};
use super::validate::SceneError;
use latcon::minimise::{Globalisation, LinearSolver, Method};
use latcon_fem::{BendingDiscretisation, GaussianBoundary, StretchingLaw};
use latcon_lattice::{LatticeBending, LatticeTerms};

/// Value type of a key.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValueKind {
    Float,
    Int,
    Str,
    Bool,
}

/// The allowed values of a key, as shown in errors and docs.
#[derive(Debug, Clone, Copy)]
pub enum Allowed {
    /// A range or rule in words.
    Text(&'static str),
    /// The names of a registry (its `ALL`), with a note: a new variant is
    /// listed without editing this table.
    Names {
        names: fn() -> Vec<&'static str>,
        note: &'static str,
        /// Also accepted, not listed (serde aliases).
        also: &'static [&'static str],
    },
}

impl Allowed {
    /// The text shown: the rule, or `a | b | c (note)`.
    pub fn text(&self) -> String {
        match self {
            Allowed::Text(t) => t.to_string(),
            Allowed::Names { names, note, .. } => {
                let list = names().join(" | ");
                if note.is_empty() {
                    list
                } else {
                    format!("{list} ({note})")
                }
            }
        }
    }
}

impl Allowed {
    /// Whether a string value is one of the names (always true for a rule
    /// in words: the schema and the validator check those).
    pub fn admits(&self, value: &str) -> bool {
        match self {
            Allowed::Text(_) => true,
            Allowed::Names { names, also, .. } => names().contains(&value) || also.contains(&value),
        }
    }
}

impl std::fmt::Display for Allowed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text())
    }
}

/// One settable scene key.
#[derive(Debug, Clone, Copy)]
pub struct KeyInfo {
    /// Dotted path in the TOML (`model.stretchability`).
    pub path: &'static str,
    /// Short alias for `--set` (`k`).
    pub alias: Option<&'static str>,
    pub kind: ValueKind,
    /// Allowed values, as shown in errors and docs.
    pub allowed: Allowed,
}

#[macro_export]
macro_rules! key {
    ($path:literal, $alias:expr, $kind:ident, $allowed:literal) => {
        $crate::keys::KeyInfo {
            path: $path,
            alias: $alias,
            kind: $crate::keys::ValueKind::$kind,
            allowed: $crate::keys::Allowed::Text($allowed),
        }
    };
}

/// A key whose values are a registry's names.
#[macro_export]
macro_rules! names_key {
    ($path:literal, $alias:expr, $names:expr, $note:literal) => {
        names_key!($path, $alias, $names, $note, &[])
    };
    ($path:literal, $alias:expr, $names:expr, $note:literal, $also:expr) => {
        $crate::keys::KeyInfo {
            path: $path,
            alias: $alias,
            kind: $crate::keys::ValueKind::Str,
            allowed: $crate::keys::Allowed::Names {
                names: $names,
                note: $note,
                also: $also,
            },
        }
    };
}

/// The names of a registry's `ALL`, in its order.
pub fn names_of<T, const N: usize>(
    all: [T; N],
    name: impl Fn(T) -> &'static str,
) -> Vec<&'static str> {
    all.into_iter().map(name).collect()
}

/// The same followed by `none` (an optional choice, `none_or` in the
/// schema).
fn or_none<T, const N: usize>(all: [T; N], name: impl Fn(T) -> &'static str) -> Vec<&'static str> {
    let mut v = names_of(all, name);
    v.push("none");
    v
}

/// Every key a scene may set.
pub const KEYS: &[KeyInfo] = &[
    key!(
        "name",
        None,
        Str,
        "a file-name-safe identifier ([A-Za-z0-9_-]+)"
    ),
    key!("description", None, Str, "one line of text"),
    names_key!(
        "mesh.kind",
        None,
        || names_of(MeshKind::ALL, MeshKind::as_str),
        ""
    ),
    key!(
        "mesh.aspect_ratio",
        Some("a"),
        Float,
        "finite, > 0 (> √3 with the Sadowsky start); strip kinds; accepts `4pi`"
    ),
    key!(
        "mesh.rows",
        Some("m"),
        Int,
        "integer 1 ..= 512 (even for mobius); strip kinds"
    ),
    key!("mesh.width", Some("w"), Float, "finite, > 0"),
    key!(
        "mesh.side",
        Some("n"),
        Int,
        "integer 1 ..= 2048 (≥ 3 for periodic); patch kinds"
    ),
    key!(
        "mesh.spacing",
        Some("r0"),
        Float,
        "finite, > 0; patch kinds"
    ),
    key!(
        "mesh.path",
        None,
        Str,
        "a .vtu, .vtk or .obj file of triangles (mesh.kind = file; relative to the scene file's directory)"
    ),
    key!(
        "mesh.reference_field",
        None,
        Str,
        "a point field of the mesh file with 2 or 3 components, or `points` (mesh.kind = file; default `reference` if present, else the points)"
    ),
    names_key!(
        "start.shape",
        Some("start"),
        || names_of(StartShape::ALL, StartShape::as_str),
        ""
    ),
    key!(
        "start.rho",
        Some("rho"),
        Float,
        "0 < rho < 1 (Sadowsky-type band: r = rho · r_max)"
    ),
    key!(
        "start.bend_radius",
        None,
        Float,
        "0 < r < r_max (Sadowsky-type band, units of w)"
    ),
    key!(
        "start.radius",
        Some("radius"),
        Float,
        "finite, > 0 (cylinder, sphere, saddle)"
    ),
    key!(
        "start.lattice_angle",
        Some("phi"),
        Float,
        "finite (radians; cylinder)"
    ),
    key!("start.perturbation", None, Float, "finite, ≥ 0"),
    key!(
        "start.scale",
        Some("scale"),
        Float,
        "finite, > 0 (uniform scaling about the centroid; < 1 compresses every spring)"
    ),
    key!("start.seed", None, Int, "integer ≥ 0"),
    key!(
        "start.path",
        None,
        Str,
        "a .vtu, .vtk, .obj or LAMMPS .dump file with one point per mesh vertex (start.shape = file; relative to the scene file's directory; default with mesh.kind = file: the mesh file)"
    ),
    names_key!(
        "model.kind",
        Some("model"),
        || names_of(ModelKind::ALL, ModelKind::as_str),
        ""
    ),
    key!(
        "model.stretchability",
        Some("k"),
        Float,
        "finite, > 0 (k = kθ/(w² k_l); the paper uses 1e-6 ..= 1)"
    ),
    key!("model.spring_stiffness", Some("k_l"), Float, "finite, > 0"),
    names_key!(
        "model.terms",
        Some("terms"),
        || names_of(LatticeTerms::ALL, LatticeTerms::name),
        "angular-only accepted; lattice model",
        &["angular-only"]
    ),
    names_key!(
        "model.lattice_bending",
        Some("lattice_bending"),
        || names_of(LatticeBending::ALL, LatticeBending::name),
        "lattice model; default angular, the paper's"
    ),
    names_key!(
        "model.bending",
        Some("bending"),
        || or_none(BendingDiscretisation::ALL, |b| b.name()),
        "continuum model; default vertex"
    ),
    names_key!(
        "model.stretching",
        Some("stretching"),
        || or_none(StretchingLaw::ALL, StretchingLaw::name),
        "continuum model; default stvk"
    ),
    key!(
        "model.moduli",
        Some("moduli"),
        Str,
        "si | lattice-exact | fitted, or in a scene file a table {splay, saddle_splay, area, lame_lambda, shear} (continuum model)"
    ),
    names_key!(
        "model.gaussian_boundary",
        None,
        || names_of(GaussianBoundary::ALL, GaussianBoundary::name),
        "continuum vertex bending"
    ),
    names_key!(
        "ribbon.energy",
        Some("ribbon_energy"),
        || names_of(latcon_ribbon::RibbonEnergy::ALL, latcon_ribbon::RibbonEnergy::name),
        "ribbon model; default sadowsky (corrected)"
    ),
    key!(
        "ribbon.nodes",
        Some("nodes"),
        Int,
        "integer 8 ..= 100000 (ribbon model; centreline nodes, default 64)"
    ),
    key!(
        "ribbon.bending_stiffness",
        Some("D"),
        Float,
        "finite, > 0 (ribbon model; default the splay modulus μ of model.moduli)"
    ),
    key!(
        "ribbon.ruling_switch",
        None,
        Float,
        "finite, > 0 (ribbon model, wunderlich: η = τ/κ up to |τ| = c|κ|, regularised beyond; default 1)"
    ),
    names_key!(
        "minimiser.method",
        Some("method"),
        || {
            let mut v = vec!["none"];
            v.extend(names_of(Method::ALL, Method::as_str));
            v
        },
        "none evaluates the start; default newton"
    ),
    key!(
        "minimiser.gradient_tolerance",
        Some("gtol"),
        Float,
        "finite, ≥ 0"
    ),
    key!(
        "minimiser.energy_tolerance",
        Some("etol"),
        Float,
        "finite, ≥ 0"
    ),
    key!(
        "minimiser.max_iterations",
        Some("max_iterations"),
        Int,
        "integer ≥ 1"
    ),
    names_key!(
        "minimiser.globalisation",
        Some("globalisation"),
        || names_of(Globalisation::ALL, Globalisation::as_str),
        "Newton"
    ),
    key!(
        "minimiser.corrector",
        Some("corrector"),
        Bool,
        "true | false (Newton's stretching corrector)"
    ),
    key!(
        "minimiser.homotopy",
        Some("homotopy"),
        Bool,
        "true | false (Newton's stiffness homotopy)"
    ),
    key!(
        "minimiser.shift_decrease",
        None,
        Float,
        "finite, > 1 (Newton's shift reduction after a full step)"
    ),
    names_key!(
        "minimiser.linear_solver",
        Some("linear_solver"),
        || names_of(LinearSolver::ALL, LinearSolver::as_str),
        "Newton"
    ),
    key!("output.vtu", None, Bool, "true | false"),
    key!("output.history", None, Bool, "true | false"),
];

/// Finds a scene key by dotted path or alias.
pub fn find_key(name: &str) -> Option<&'static KeyInfo> {
    find_key_in(KEYS, name)
}

/// Finds a key of `keys` by dotted path or alias.
pub fn find_key_in<'k>(keys: &'k [KeyInfo], name: &str) -> Option<&'k KeyInfo> {
    keys.iter()
        .find(|k| k.path == name || k.alias == Some(name))
}

/// The error for key `path` of `keys` set to `value`, out of its range.
///
/// # Panics
/// If `path` is not in `keys` (a validator naming a key it does not own).
pub fn out_of_range(
    keys: &[KeyInfo],
    source: &str,
    path: &str,
    value: impl std::fmt::Display,
) -> SceneError {
    let key = find_key_in(keys, path).expect("validated key is in its table");
    SceneError::BadValue {
        origin: source.to_string(),
        key: describe(key),
        value: value.to_string(),
        allowed: key.allowed.to_string(),
    }
}

/// The `--set` argument that sets scene key `path` to `value`, by its
/// alias where it has one (`set_argument("model.stretchability", 1e-3)` is
/// `k=0.001`): how a record states a value set as a typed field, so the
/// case can be reproduced from the command line.
///
/// # Panics
/// If `path` is not a scene key.
pub fn set_argument(path: &str, value: impl std::fmt::Display) -> String {
    let key = find_key(path).expect("a scene key");
    format!("{}={value}", key.alias.unwrap_or(key.path))
}

/// Display name of a key: `model.stretchability (k)`.
pub fn describe(key: &KeyInfo) -> String {
    match key.alias {
        Some(a) => format!("`{a}` (scene key `{}`)", key.path),
        None => format!("`{}`", key.path),
    }
}

/// Parses a float that may be written as a multiple of π (`4pi`, `2π`, `pi`).
pub fn parse_float(text: &str) -> Option<f64> {
    let t = text.trim();
    for suffix in ["pi", "π"] {
        if let Some(head) = t.strip_suffix(suffix) {
            let head = head.trim().trim_end_matches('*');
            let factor = if head.is_empty() {
                1.0
            } else {
                head.parse::<f64>().ok()?
            };
            return Some(factor * std::f64::consts::PI);
        }
    }
    t.parse::<f64>().ok()
}

/// Applies `key=value` overrides to a parsed scene table.
///
/// Unknown keys and values of the wrong type are errors naming the key and
/// its allowed values. Floats accept multiples of π.
pub fn apply_overrides(
    value: &mut toml::Value,
    overrides: &[String],
    source: &str,
) -> Result<(), SceneError> {
    apply_overrides_in(KEYS, value, overrides, source)
}

/// [`apply_overrides`] with the keys of `keys` (a table of another
/// document kind, such as a check scene's).
pub fn apply_overrides_in(
    keys: &[KeyInfo],
    value: &mut toml::Value,
    overrides: &[String],
    source: &str,
) -> Result<(), SceneError> {
    for spec in overrides {
        let Some((name, raw)) = spec.split_once('=') else {
            return Err(SceneError::BadOverride {
                origin: source.to_string(),
                spec: spec.clone(),
                message: "expected key=value".to_string(),
            });
        };
        let (name, raw) = (name.trim(), raw.trim());
        let Some(key) = find_key_in(keys, name) else {
            return Err(SceneError::UnknownKey {
                origin: format!("--set {spec} ({source})"),
                key: name.to_string(),
                known: keys
                    .iter()
                    .map(|k| match k.alias {
                        Some(a) => format!("{a} ({})", k.path),
                        None => k.path.to_string(),
                    })
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        };
        let wrong_type = || SceneError::BadValue {
            origin: format!("--set {spec} ({source})"),
            key: describe(key),
            value: raw.to_string(),
            allowed: key.allowed.to_string(),
        };
        let new = match key.kind {
            ValueKind::Float => toml::Value::Float(parse_float(raw).ok_or_else(wrong_type)?),
            ValueKind::Int => {
                let v: i64 = raw.parse().map_err(|_| wrong_type())?;
                toml::Value::Integer(v)
            }
            ValueKind::Bool => toml::Value::Boolean(raw.parse().map_err(|_| wrong_type())?),
            ValueKind::Str => {
                let text = raw.trim_matches('"');
                if !key.allowed.admits(text) {
                    return Err(wrong_type());
                }
                toml::Value::String(text.to_string())
            }
        };
        let mut table = value.as_table_mut().expect("scene root is a table");
        let parts: Vec<&str> = key.path.split('.').collect();
        for part in &parts[..parts.len() - 1] {
            table = table
                .entry(part.to_string())
                .or_insert_with(|| toml::Value::Table(Default::default()))
                .as_table_mut()
                .ok_or_else(wrong_type)?;
        }
        table.insert(parts[parts.len() - 1].to_string(), new);
    }
    Ok(())
}

/// Checks that every registry-valued key present in a scene table names a
/// registered variant, so a bad value is reported with its key and the
/// allowed names (serde's message names neither the dotted key nor
/// `none`).
pub fn check_names(value: &toml::Value, source: &str) -> Result<(), SceneError> {
    check_names_in(KEYS, value, source)
}

/// [`check_names`] with the keys of `keys`.
pub fn check_names_in(
    keys: &[KeyInfo],
    value: &toml::Value,
    source: &str,
) -> Result<(), SceneError> {
    for key in keys {
        let mut at = Some(value);
        for part in key.path.split('.') {
            at = at.and_then(|v| v.get(part));
        }
        if let Some(text) = at.and_then(toml::Value::as_str) {
            if !key.allowed.admits(text) {
                return Err(SceneError::BadValue {
                    origin: source.to_string(),
                    key: describe(key),
                    value: text.to_string(),
                    allowed: key.allowed.to_string(),
                });
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;

//! [`Sweep::build`]: the cases of a sweep from its scene and options, with
//! the case-id slugs, continuation chains and the FNV-1a fingerprint.

use std::collections::BTreeSet;

use serde_json::json;

use super::{Case, CaseAxes, ModelHeader, Sweep, SweepHeader, SweepModel, SweepOptions};
use crate::StudyError;
use latcon_scene as scene;
use latcon_scene::StartShape;

/// Slug of `a/π`: `a4pi`.
pub fn a_slug(multiple_of_pi: u32) -> String {
    format!("a{multiple_of_pi}pi")
}

/// Slug of `k` with three significant digits and a two-digit exponent:
/// `1e-03`, `2.15e-01`, `1e+00`.
pub fn k_slug(k: f64) -> String {
    let s = format!("{k:.2e}");
    let (mantissa, exponent) = s.split_once('e').expect("LowerExp has an exponent");
    let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
    let exponent: i32 = exponent.parse().expect("LowerExp exponent is an integer");
    let sign = if exponent < 0 { '-' } else { '+' };
    format!("k{mantissa}e{sign}{:02}", exponent.abs())
}

/// FNV-1a, 64 bit: a hash that is the same on every platform and Rust
/// version (unlike `std`'s `DefaultHasher`).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// The scene keys of a case's numeric axes: `m`, `a`, `k`.
const CASE_AXIS_KEYS: [&str; 3] = ["mesh.rows", "mesh.aspect_ratio", "model.stretchability"];

/// The scene of one case: `base` with the model and start axis values
/// applied and the strip `(a = a_pi·π, m)` at stretchability `k`,
/// validated (as a typed value; its overrides only describe it).
fn case_scene(
    base: &scene::Scene,
    model: SweepModel,
    start: StartShape,
    (m, a_pi, k): (usize, u32, f64),
    source: &str,
) -> Result<scene::Scene, scene::SceneError> {
    let mut s = base
        .clone()
        .with_strip(a_pi as f64 * std::f64::consts::PI, m)
        .with_stretchability(k);
    model.apply(&mut s.model);
    s.start.shape = start;
    s.validated(source)
}

/// Scene key paths a case sets; the sweep's own `--set` may not set them.
fn case_key_paths(options: &SweepOptions) -> BTreeSet<&'static str> {
    let mut paths = BTreeSet::new();
    let all = options
        .models
        .iter()
        .map(|v| v.overrides)
        .chain(options.starts.iter().map(|v| v.overrides))
        .flat_map(|o| o.iter().copied())
        .map(|o| o.split_once('=').map_or(o, |(n, _)| n));
    for name in all.chain(CASE_AXIS_KEYS) {
        if let Some(key) = scene::keys::find_key(name) {
            paths.insert(key.path);
        }
    }
    paths
}

pub(super) fn dedup<T: PartialEq + Copy>(v: &[T]) -> Vec<T> {
    let mut out: Vec<T> = Vec::new();
    for &x in v {
        if !out.contains(&x) {
            out.push(x);
        }
    }
    out
}

impl Sweep {
    /// Loads the base scene `spec` (built-in name or file), applies the
    /// sweep's `--set` overrides and builds and validates every case.
    ///
    /// # Errors
    /// Bad input ([`StudyError::exit_code`] 2) for an unknown scene, a bad
    /// override, a `--set` of a key the cases set, an empty axis, or a case
    /// whose scene does not validate (the message names the case).
    pub fn build(spec: &str, options: SweepOptions) -> Result<Sweep, StudyError> {
        let mut options = options;
        options.models = dedup(&options.models);
        options.starts = dedup(&options.starts);
        if options.models.is_empty() || options.starts.is_empty() {
            return Err(StudyError::NoModelOrStart);
        }
        if let Some(c) = &options.custom {
            let name_ok = !c.name.is_empty()
                && c.name
                    .chars()
                    .all(|ch| ch.is_ascii_lowercase() || ch.is_ascii_digit() || ch == '-');
            if !name_ok {
                return Err(StudyError::CustomGridName {
                    name: c.name.clone(),
                });
            }
            if c.pairs.is_empty() || c.rows.is_empty() {
                return Err(StudyError::CustomGridEmpty {
                    name: c.name.clone(),
                });
            }
        }
        let (text, source) = scene::load_text(spec)?;
        let base = scene::parse(&text, &source, &options.base_overrides)?;
        let fixed = case_key_paths(&options);
        for o in &options.base_overrides {
            let name = o.split_once('=').map_or(o.as_str(), |(n, _)| n.trim());
            if let Some(key) = scene::keys::find_key(name) {
                if fixed.contains(key.path) {
                    return Err(StudyError::CaseKeySet {
                        set: o.clone(),
                        key: scene::keys::describe(key),
                    });
                }
            }
        }

        let mut cases = Vec::new();
        let mut chains = 0;
        let mut ids = BTreeSet::new();
        for model in &options.models {
            for start in &options.starts {
                for m in options.rows() {
                    let pairs = options.pairs();
                    let mut a_values: Vec<u32> = pairs.iter().map(|p| p.1).collect();
                    a_values.dedup();
                    for a in a_values {
                        if !options.rows_at(a).contains(&m) {
                            continue;
                        }
                        for &(k, _) in pairs.iter().filter(|p| p.1 == a) {
                            // the case as `--set` arguments (recorded and
                            // fingerprinted; the scene is built as a value)
                            let mut overrides: Vec<String> =
                                model.overrides.iter().map(|s| s.to_string()).collect();
                            overrides.extend(start.overrides.iter().map(|s| s.to_string()));
                            let [rows, aspect, stretch] = CASE_AXIS_KEYS;
                            overrides.push(scene::keys::set_argument(rows, m));
                            overrides.push(scene::keys::set_argument(aspect, format!("{a}pi")));
                            overrides.push(scene::keys::set_argument(stretch, format!("{k:e}")));
                            let id = format!(
                                "{}_{}_m{m}_{}_{}",
                                model.name(),
                                start.name(),
                                a_slug(a),
                                k_slug(k)
                            );
                            if !ids.insert(id.clone()) {
                                return Err(StudyError::DuplicateCaseId { id });
                            }
                            let scene =
                                case_scene(&base, model.value, start.value, (m, a, k), &source)
                                    .map_err(|source| StudyError::CaseScene {
                                        id: id.clone(),
                                        model: model.name(),
                                        overrides: overrides.clone(),
                                        source: Box::new(source),
                                    })?;
                            let a_requested = scene
                                .mesh
                                .aspect_ratio
                                .ok_or_else(|| StudyError::CaseNoAspectRatio { id: id.clone() })?;
                            let size = latcon::mesh::StripSize::from_aspect_ratio(
                                a_requested,
                                m,
                                scene.mesh.width,
                            )
                            .map_err(|source| {
                                StudyError::CaseStrip {
                                    id: id.clone(),
                                    source,
                                }
                            })?;
                            let axes = CaseAxes {
                                model: model.value,
                                start: start.value,
                                m,
                                a_pi: a,
                                a_requested,
                                a: size.aspect_ratio,
                                k,
                            };
                            cases.push(Case {
                                index: cases.len(),
                                id,
                                overrides,
                                axes,
                                chain: chains,
                                scene,
                                vertices: size.per_row * (m + 1),
                            });
                        }
                        chains += 1;
                    }
                }
            }
        }
        let units = if options.continuation {
            let mut units = vec![Vec::new(); chains];
            for c in &cases {
                units[c.chain].push(c.index);
            }
            units
        } else {
            (0..cases.len()).map(|i| vec![i]).collect()
        };
        let mut sweep = Sweep {
            name: format!("{}-{}", base.name, options.grid_name()),
            source,
            base,
            options,
            cases,
            units,
            fingerprint: String::new(),
        };
        // (through a JSON value: its keys are sorted, the canonical form)
        let header = serde_json::to_value(sweep.header_unsigned()).expect("headers serialise");
        let canonical = json!({
            "header": header,
            "cases": sweep.cases.iter().map(|c| json!([c.id, c.overrides])).collect::<Vec<_>>(),
        });
        let bytes = serde_json::to_vec(&canonical).expect("JSON values serialise");
        sweep.fingerprint = format!("fnv1a64:{:016x}", fnv1a64(&bytes));
        Ok(sweep)
    }

    fn header_unsigned(&self) -> SweepHeader {
        let o = &self.options;
        let custom = o.custom.is_some();
        SweepHeader {
            name: self.name.clone(),
            scene: self.base.name.clone(),
            base_scene: self.base.clone(),
            base_overrides: o.base_overrides.clone(),
            grid: o.grid_name().to_string(),
            // (named grids keep their header, and so their fingerprint)
            resolution: if custom {
                "custom".into()
            } else {
                o.resolution.as_str().into()
            },
            rows: o.rows(),
            models: o
                .models
                .iter()
                .map(|m| ModelHeader {
                    name: m.value,
                    overrides: m.overrides.iter().map(|s| s.to_string()).collect(),
                })
                .collect(),
            starts: o.starts.iter().map(|s| s.value).collect(),
            continuation: o.continuation,
            total_cases: self.cases.len(),
            latcon_version: env!("CARGO_PKG_VERSION").to_string(),
            pairs: custom.then(|| o.pairs()),
            // a deliberately wrong model's cases never mix with true ones
            mutant: o.mutant.map(|m| m.name().to_string()),
            fingerprint: None,
        }
    }

    /// The sweep header stored in every case file and in `results.json`
    /// (the definition without the case list, plus the fingerprint).
    pub fn header(&self) -> SweepHeader {
        SweepHeader {
            fingerprint: Some(self.fingerprint.clone()),
            ..self.header_unsigned()
        }
    }

    /// The case with id `id`.
    pub fn case(&self, id: &str) -> Option<&Case> {
        self.cases.iter().find(|c| c.id == id)
    }
}

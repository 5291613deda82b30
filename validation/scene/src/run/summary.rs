//! The run record: [`RunSummary`], everything one run reports, typed.
//!
//! One type, three uses: `latcon run` writes it as `DIR/<name>.json`, the
//! report puts every built-in scene's into `data.scenes`, and a sweep case
//! file holds it (without its timing, see [`RunSummary::take_timing`]) as
//! its `result`, which the Möbius study reads back into the same type
//! (through [`super::lenient`], so non-finite numbers, written as `null`,
//! read back as `NaN`).
//!
//! Lives here: [`RunSummary`] and its parts that are records of the run
//! rather than core results ([`MeshRecord`], [`ModelRecord`],
//! [`StartRecord`], [`MinimiserRecord`], [`Timing`]). Core results are
//! recorded as their own types (energies, centreline measures, the Hessian
//! test, the minimiser's options). [`MinimiserRecord`] is the minimiser's
//! [`MinimiseResult`] without the state and with its times optional; it is
//! built by destructuring every field, so a field added to
//! `MinimiseResult` does not compile here until it is recorded.
//!
//! The JSON keys are those the the manual (docs/) documents for `latcon run`
//! (`scene`, `mesh`, `model`, `start`, `energies_start`, `energies`,
//! `converged`, `stop_reason`, `iterations`, `minimiser`,
//! `minimiser_options`, `measurements`, `wall_time`, `source`,
//! `latcon_version`).

use latcon::minimise::{HomotopyStage, MinimiseOptions, MinimiseResult, StopReason};
use latcon_lattice::LatticeTerms;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::memory::PeakMemory;
use super::model::EnergyReport;
use super::{Measurements, RunOutcome};
use crate::{ModelKind, Scene, StartShape};

/// Everything one run reports (module docs).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RunSummary {
    /// The latcon that ran it (a sweep case file has it in its header).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub latcon_version: Option<String>,
    /// The fully resolved scene.
    pub scene: Scene,
    /// Where the scene came from (a sweep case file has it in its header).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    pub mesh: MeshRecord,
    pub model: ModelRecord,
    pub start: StartRecord,
    pub energies_start: EnergyReport,
    pub energies: EnergyReport,
    /// Converged (or no minimisation).
    pub converged: bool,
    /// `None` without a minimisation.
    pub stop_reason: Option<StopReason>,
    pub iterations: Option<usize>,
    pub minimiser: Option<MinimiserRecord>,
    /// The options the minimiser ran with (FIRE's time step is derived).
    pub minimiser_options: Option<MinimiseOptions>,
    pub measurements: Measurements,
    /// Seconds for the whole run (in a sweep case file: under `timing`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_time: Option<f64>,
    /// Peak resident memory of the run's process (Linux; in a sweep case
    /// file: under `timing`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub memory: Option<PeakMemory>,
}

/// Mesh counts and, for strip kinds, how the size was chosen.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeshRecord {
    /// `strip`, `annulus`, `mobius`, `triangle`, … (the lattice's kind).
    pub kind: String,
    pub vertices: usize,
    pub edges: usize,
    pub faces: usize,
    /// Straight triplets (angular springs).
    pub triplets: usize,
    /// Lattice spacing `r0`.
    pub spacing: f64,
    /// Reference area `A` (the energies' divisor with `k_l = 1`).
    pub reference_area: f64,
    /// Row gaps `m` (strip kinds, as the other fields below).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rows: Option<usize>,
    /// Points per row `N_l`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub per_row: Option<usize>,
    /// The realised aspect ratio `2 N_l/(√3 m)`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aspect_ratio: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub requested_aspect_ratio: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aspect_ratio_relative_error: Option<f64>,
    /// Strip width `w`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width: Option<f64>,
}

/// The model as built: constants and, for continuum scenes, the
/// continuum model's record (moduli with values, choices, terms).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelRecord {
    pub kind: ModelKind,
    /// `k = kθ/(w² k_l)`.
    pub stretchability: f64,
    /// `k_l`.
    pub spring_stiffness: f64,
    /// `kθ`.
    pub bending_stiffness: f64,
    /// The lattice terms assembled (lattice scenes).
    pub lattice_terms: Option<LatticeTerms>,
    pub continuum: Option<latcon_fem::ContinuumRecord>,
}

/// Where a run's initial positions came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StartMade {
    /// The scene's `[start]`.
    Scene(StartShape),
    /// Another run's final shape (a sweep's continuation in `k`).
    Continuation,
}

impl StartMade {
    pub fn as_str(self) -> &'static str {
        match self {
            StartMade::Scene(s) => s.as_str(),
            StartMade::Continuation => "continuation",
        }
    }
}

impl Serialize for StartMade {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

impl<'de> Deserialize<'de> for StartMade {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::IntoDeserializer;
        let s = String::deserialize(d)?;
        if s == "continuation" {
            return Ok(StartMade::Continuation);
        }
        StartShape::deserialize(s.as_str().into_deserializer()).map(StartMade::Scene)
    }
}

/// How the initial positions were made: the shape and its parameters
/// (which are present depends on the shape).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StartRecord {
    pub shape: StartMade,
    /// Continuation: the case whose final shape this run starts from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from: Option<String>,
    /// Sadowsky-type band: how it is built.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub construction: Option<String>,
    /// Cylinder, sphere, saddle radius.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// Cylinder: lattice angle `φ`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lattice_angle: Option<f64>,
    /// Sadowsky-type band: bend radius `r`, its maximum, `ρ = r/r_max`
    /// and the zone entries.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bend_radius: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bend_radius_max: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rho: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub zone_entries: Option<[f64; 3]>,
    /// Twisted annulus: radius of its centreline circle.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub centreline_radius: Option<f64>,
    /// Uniform scaling about the centroid, if not 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale: Option<f64>,
    /// The seeded random perturbation, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub perturbation: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// The checkpoint a resumed run continued from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub resumed_from: Option<ResumedFrom>,
}

impl StartRecord {
    /// A record of `shape` with no parameters.
    pub fn new(shape: StartMade) -> Self {
        Self {
            shape,
            from: None,
            construction: None,
            radius: None,
            lattice_angle: None,
            bend_radius: None,
            bend_radius_max: None,
            rho: None,
            zone_entries: None,
            centreline_radius: None,
            scale: None,
            perturbation: None,
            seed: None,
            resumed_from: None,
        }
    }
}

/// The checkpoint a run resumed from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ResumedFrom {
    pub checkpoint: String,
    pub iteration: usize,
    #[serde(with = "latcon_report::serde_num::f64_or_str")]
    pub energy: f64,
}

/// The minimiser's result without the state; times are optional (a sweep
/// case file moves them to its `timing`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MinimiserRecord {
    pub method: latcon::minimise::Method,
    pub energy: f64,
    pub gradient_norm: f64,
    pub iterations: usize,
    pub evaluations: usize,
    pub hessian_evaluations: usize,
    #[serde(default)]
    pub factorisations: usize,
    /// CG iterations of Newton's Krylov step solves (absent: direct).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub krylov_iterations: usize,
    pub stop: StopReason,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_time: Option<f64>,
    /// Every accepted point (absent when the scene's `output.history` is
    /// off).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub history: Option<Vec<HistoryRecord>>,
    /// Newton's stiffness homotopy, stage by stage (empty without one).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub homotopy: Vec<HomotopyStage>,
}

/// One history row.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HistoryRecord {
    pub iteration: usize,
    /// Seconds since the minimiser started.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time: Option<f64>,
    /// The minimised energy `E`.
    pub energy: f64,
    /// `‖∇E‖₂`.
    pub gradient_norm: f64,
}

impl MinimiserRecord {
    /// The record of `r`; its history only if `history`.
    pub fn new(r: &MinimiseResult, history: bool) -> Self {
        let MinimiseResult {
            method,
            x: _,
            energy,
            gradient_norm,
            iterations,
            evaluations,
            hessian_evaluations,
            factorisations,
            krylov_iterations,
            stop,
            wall_time,
            history: rows,
            homotopy,
        } = r;
        Self {
            method: *method,
            energy: *energy,
            gradient_norm: *gradient_norm,
            iterations: *iterations,
            evaluations: *evaluations,
            hessian_evaluations: *hessian_evaluations,
            factorisations: *factorisations,
            krylov_iterations: *krylov_iterations,
            stop: *stop,
            wall_time: Some(*wall_time),
            history: history.then(|| {
                rows.iter()
                    .map(|h| HistoryRecord {
                        iteration: h.iteration,
                        time: Some(h.time),
                        energy: h.energy,
                        gradient_norm: h.gradient_norm,
                    })
                    .collect()
            }),
            homotopy: homotopy.clone(),
        }
    }
}

/// A run's wall times, kept apart from its results in a sweep case file
/// (so `results.json` holds none).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Timing {
    /// Seconds for the whole case.
    #[serde(with = "latcon_report::serde_num::f64_or_str")]
    pub wall_time: f64,
    /// Seconds in the minimiser (`None`: no minimisation, or an error).
    pub minimiser_wall_time: Option<f64>,
    /// Each history row's time since the minimiser started.
    pub history_time: Vec<f64>,
    /// Peak resident memory (of the process, which a sweep's cases share).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub memory: Option<PeakMemory>,
}

impl RunSummary {
    /// The summary of `outcome`.
    pub fn new(o: &RunOutcome) -> Self {
        let lm = &o.mesh.lattice;
        let strip = o.mesh.strip.as_ref();
        RunSummary {
            latcon_version: Some(env!("CARGO_PKG_VERSION").to_string()),
            scene: o.scene.clone(),
            source: Some(o.source.clone()),
            mesh: MeshRecord {
                kind: lm.kind.name().to_string(),
                vertices: lm.n_vertices(),
                edges: lm.mesh.n_edges(),
                faces: lm.mesh.n_faces(),
                triplets: lm.triplets.len(),
                spacing: lm.spacing,
                reference_area: lm.reference_area(),
                rows: strip.map(|s| s.rows),
                per_row: strip.map(|s| s.per_row),
                aspect_ratio: strip.map(|s| s.aspect_ratio),
                requested_aspect_ratio: strip.map(|s| s.requested_aspect_ratio),
                aspect_ratio_relative_error: strip.map(|s| s.aspect_ratio_error()),
                width: strip.map(|_| o.scene.mesh.width),
            },
            model: ModelRecord {
                kind: o.scene.model.kind,
                stretchability: o.scene.model.stretchability,
                spring_stiffness: o.model.lattice.spring_stiffness,
                bending_stiffness: o.model.lattice.bending_stiffness,
                lattice_terms: (o.model.kind == ModelKind::Lattice).then_some(o.scene.model.terms),
                continuum: o.model.continuum_record().cloned(),
            },
            start: o.start_info.clone(),
            energies_start: o.start_energies.clone(),
            energies: o.final_energies.clone(),
            converged: o.converged(),
            stop_reason: o.minimiser.as_ref().map(|r| r.stop),
            iterations: o.minimiser.as_ref().map(|r| r.iterations),
            minimiser: o
                .minimiser
                .as_ref()
                .map(|r| MinimiserRecord::new(r, o.scene.output.history)),
            minimiser_options: o.minimiser_options,
            measurements: o.measurements.clone(),
            wall_time: Some(o.wall_time),
            memory: PeakMemory::now(lm.n_vertices()),
        }
    }

    /// Moves every wall time out of the summary (for a sweep case file,
    /// whose results must be the same on every run) and returns them.
    pub fn take_timing(&mut self) -> Timing {
        let mut timing = Timing {
            wall_time: self.wall_time.take().unwrap_or(f64::NAN),
            memory: self.memory.take(),
            ..Default::default()
        };
        if let Some(m) = &mut self.minimiser {
            timing.minimiser_wall_time = m.wall_time.take();
            for h in m.history.iter_mut().flatten() {
                timing.history_time.extend(h.time.take());
            }
        }
        timing
    }

    /// The minimiser's method; `None` for a scene that minimises nothing.
    pub fn method(&self) -> Option<latcon::minimise::Method> {
        self.scene.minimiser.method
    }
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A real run's summary: the `mobius` scene at m = 4, a = π, k = 1e-3
    /// (a sweep case's size).
    fn summary() -> RunSummary {
        let set = ["m=4".to_string(), "a=pi".into(), "k=1e-3".into()];
        let (scene, source) = crate::load("mobius", &set).unwrap();
        crate::run::run_scene(&scene, &source, false)
            .unwrap()
            .summary()
    }

    /// Catches a record that does not read back (a non-finite number
    /// written as `null` into an `f64`), or reads back changed: the
    /// summary serialises, reads back through the lenient reader with its
    /// NaNs, and serialises to the same bytes.
    #[test]
    fn a_run_summary_round_trips_with_a_nan() {
        let mut s = summary();
        assert!(s.wall_time.is_some() && s.source.is_some());
        s.measurements.max_abs_strain = f64::NAN;
        s.energies.cross[0].psi_b_k = f64::NAN;
        s.energies.lattice.psi = f64::INFINITY;
        let bytes = latcon::io::to_json_pretty(&s).unwrap();
        assert!(
            serde_json::from_slice::<RunSummary>(&bytes).is_err(),
            "plain serde_json reads no null into an f64"
        );
        let back: RunSummary = super::super::lenient::from_slice(&bytes).unwrap();
        assert!(back.measurements.max_abs_strain.is_nan());
        assert!(back.energies.cross[0].psi_b_k.is_nan());
        // (JSON has no inf: it is written as null and reads back as NaN)
        assert!(back.energies.lattice.psi.is_nan());
        assert_eq!(back.energies.lattice.psi_b, s.energies.lattice.psi_b);
        assert_eq!(back.mesh, s.mesh);
        assert_eq!(back.start, s.start);
        assert_eq!(back.minimiser, s.minimiser);
        assert_eq!(back.scene, s.scene);
        assert_eq!(latcon::io::to_json_pretty(&back).unwrap(), bytes);
    }
}

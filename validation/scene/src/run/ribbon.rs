//! One ribbon scene (`model.kind = ribbon`), start to finish: the
//! Sadowsky-type band's centreline → the ribbon energy → minimiser →
//! centreline measurements → `.json` + `.vtu`.
//!
//! Lives here: [`run_ribbon`] (computes, writes nothing), [`RibbonOutcome`]
//! with its record [`RibbonSummary`] and printed lines, and
//! [`write_ribbon_outputs`] (atomic writes). The sheet models' run
//! (`super::run_scene_with`) needs a lattice mesh; the ribbon has none, so
//! it runs here, with the same scene sections, minimiser options, stop
//! reasons and exit codes.
//!
//! Units: the ribbon's shape does not depend on `D` (its energy is
//! `∝ D`), so the minimiser works on the model with `D = 1`
//! (`minimiser.gradient_tolerance` is in units of `D`) and every energy is
//! reported times the scene's `D`. Normalisation as the lattice's:
//! `Ψ_b = E_b/(k_l A)`, `A = L w` (docs/, "The inextensible ribbon").

use crate::run::error::RunError;
use std::path::Path;
use std::time::Instant;

use latcon::measure::{centreline_measures, CurveCounts, CurveMeasures, CurveParams};
use latcon::minimise::{HistoryEntry, MinimiseOptions, StopReason};
use latcon_lattice::LatticeModel;
use latcon_ribbon::{
    centreline_strains, developable_surface, minimise_ribbon, sadowsky_start, switching_points,
    Closure, NodeStrains, Penalties, PenaltyStage, RibbonModel, RibbonSpec, SwitchingPoints,
};
use serde::{Deserialize, Serialize};

use crate::Scene;

/// The ribbon's energies of one state (the scene's `D`).
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
pub struct RibbonEnergies {
    /// Bending energy `E_b` (Sadowsky or Wunderlich).
    pub bending: f64,
    /// Penalty energy (constraint residual: `κ_g`, edge lengths, gauge).
    pub penalty: f64,
    /// `Ψ_b = E_b/(k_l L w)`.
    pub psi_b: f64,
    /// `Ψ_b/k`.
    pub psi_b_over_k: f64,
    /// `E_penalty/(k_l L w)`, the ribbon's `Ψ_s`.
    pub psi_s: f64,
}

/// The minimiser's record without the state.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RibbonMinimiser {
    pub method: latcon::minimise::Method,
    pub stop: StopReason,
    pub iterations: usize,
    pub evaluations: usize,
    pub gradient_norm: f64,
    pub wall_time: f64,
    /// The penalty continuation (`latcon_ribbon::solve`); the counts
    /// above are summed over its stages, the history is the last stage's.
    pub penalty_stages: Vec<PenaltyStage>,
    pub history: Vec<HistoryEntry>,
}

/// Centreline measurements of the final state.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RibbonCentreline {
    /// Per node: arclength, `κ`, `τ`, `κ_g`, `η` (in the frame of the
    /// node's directors; `κ`, `η` flip sign at the Möbius seam `s = 0`).
    pub nodes: Vec<NodeStrains>,
    /// Inflections and switches between `|κ| > |τ|` and `|τ| > |κ|`.
    pub switching: SwitchingPoints,
    /// The node polyline measured as the lattice's centreline row (core
    /// `centreline_measures`, same counting rules), for comparison.
    pub polyline: Option<CurveMeasures>,
    pub polyline_counts: Option<CurveCounts>,
    /// Largest `|κ_g|` and largest `|edge strain|` (constraint residuals).
    pub max_abs_geodesic_curvature: f64,
    pub max_abs_edge_strain: f64,
}

/// Everything one ribbon run reports (`DIR/<name>.json`).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RibbonSummary {
    pub latcon_version: String,
    pub scene: Scene,
    pub source: String,
    /// The ribbon as built (with the scene's `D`).
    pub model: RibbonSpec,
    /// Where `D` came from.
    pub bending_stiffness_source: String,
    /// Start: the Sadowsky-type band's bend radius and `ρ`.
    pub start: latcon_ribbon::RibbonStart,
    pub energies_start: RibbonEnergies,
    pub energies: RibbonEnergies,
    pub converged: bool,
    pub stop_reason: Option<StopReason>,
    pub iterations: Option<usize>,
    pub minimiser: Option<RibbonMinimiser>,
    pub minimiser_options: Option<MinimiseOptions>,
    pub centreline: RibbonCentreline,
    pub wall_time: f64,
}

/// Everything a ribbon run produced.
pub struct RibbonOutcome {
    pub summary: RibbonSummary,
    /// The model minimised (`D = 1`).
    pub model: RibbonModel,
    pub x: Vec<f64>,
}

/// `D` of a scene: `ribbon.bending_stiffness`, else the splay modulus of
/// `model.moduli` at `kθ = k w² k_l`.
fn bending_stiffness(scene: &Scene) -> Result<(f64, String), String> {
    if let Some(d) = scene.ribbon.and_then(|r| r.bending_stiffness) {
        return Ok((d, "ribbon.bending_stiffness".to_string()));
    }
    let md = &scene.model;
    let w = scene.mesh.width;
    let lattice = LatticeModel::new(
        md.spring_stiffness,
        md.stretchability * w * w * md.spring_stiffness,
    );
    let set = super::model::moduli_set(&md.moduli, &lattice)?;
    let splay = set
        .moduli(lattice.spring_stiffness, lattice.bending_stiffness)
        .splay;
    Ok((
        splay,
        format!("splay modulus μ of model.moduli = {}", md.moduli.name()),
    ))
}

fn energies(model: &RibbonModel, x: &[f64], d: f64, scene: &Scene) -> RibbonEnergies {
    let k_l = scene.model.spring_stiffness;
    let bending = d * model.bending_energy(x);
    let penalty = d * model.penalty_energy(x);
    let psi_b = model.normalise(bending, k_l);
    RibbonEnergies {
        bending,
        penalty,
        psi_b,
        psi_b_over_k: psi_b / scene.model.stretchability,
        psi_s: model.normalise(penalty, k_l),
    }
}

/// Runs a validated ribbon scene.
pub fn run_ribbon(
    scene: &Scene,
    source: &str,
    show_progress: bool,
    mutant: Option<crate::mutant::Mutant>,
) -> Result<RibbonOutcome, RunError> {
    let t0 = Instant::now();
    let ribbon = scene.ribbon.unwrap_or_default();
    let width = scene.mesh.width;
    let length = scene
        .mesh
        .aspect_ratio
        .ok_or_else(|| RunError::Mesh("mesh.aspect_ratio is required".into()))?
        * width;
    let (d, d_source) = bending_stiffness(scene).map_err(RunError::Model)?;
    let spec = RibbonSpec {
        energy: ribbon.energy,
        nodes: ribbon.nodes,
        length,
        width,
        bending_stiffness: 1.0,
        closure: Closure::Mobius,
        penalties: Penalties::default(),
        ruling_switch: ribbon
            .ruling_switch
            .unwrap_or(latcon_ribbon::density::DEFAULT_RULING_SWITCH),
    };
    let model = RibbonModel::new(spec).map_err(|e| RunError::Model(e.to_string()))?;
    let rho = scene
        .start
        .rho
        .unwrap_or(latcon::embed::sadowsky::DEFAULT_RHO);
    let start = sadowsky_start(ribbon.nodes, length, width, rho)
        .map_err(|e| RunError::Start(e.to_string()))?;
    let energies_start = energies(&model, &start.x, d, scene);
    let (x, minimiser, options) = match scene.minimiser.method {
        None => (start.x.clone(), None, None),
        Some(_) => {
            let mut options =
                super::minimiser_options(scene, model.energy(), &start.x, spec.edge_length());
            crate::mutant::perturb_options(mutant, &mut options);
            let mut bar = super::progress::RunProgress::new(
                show_progress,
                &scene.name,
                options.method.as_str(),
                options.stop.gradient_tolerance,
            );
            let mut observer = super::checkpoint::RunObserver::new(&mut bar, None);
            let mut observer = crate::mutant::MinimiserObserver::new(mutant, &mut observer);
            let (r, stages) = minimise_ribbon(&model, start.x.clone(), &options, &mut observer);
            bar.finish(&r);
            let record = RibbonMinimiser {
                method: r.method,
                stop: r.stop,
                iterations: r.iterations,
                evaluations: r.evaluations,
                gradient_norm: r.gradient_norm,
                wall_time: r.wall_time,
                penalty_stages: stages,
                history: if scene.output.history {
                    r.history.clone()
                } else {
                    Vec::new()
                },
            };
            (r.x, Some(record), Some(options))
        }
    };
    if !x.iter().all(|v| v.is_finite()) {
        return Err(RunError::Compute(
            "the minimiser reached a non-finite state; nothing written".to_string(),
        ));
    }
    let centreline = measure(&model, &x);
    let summary = RibbonSummary {
        latcon_version: env!("CARGO_PKG_VERSION").to_string(),
        scene: scene.clone(),
        source: source.to_string(),
        model: RibbonSpec {
            bending_stiffness: d,
            ..spec
        },
        bending_stiffness_source: d_source,
        start,
        energies_start,
        energies: energies(&model, &x, d, scene),
        converged: minimiser.as_ref().is_none_or(|m| m.stop.converged()),
        stop_reason: minimiser.as_ref().map(|m| m.stop),
        iterations: minimiser.as_ref().map(|m| m.iterations),
        minimiser,
        minimiser_options: options,
        centreline,
        wall_time: t0.elapsed().as_secs_f64(),
    };
    Ok(RibbonOutcome { summary, model, x })
}

fn measure(model: &RibbonModel, x: &[f64]) -> RibbonCentreline {
    let spec = model.spec();
    let nodes = centreline_strains(model, x);
    let switching = switching_points(&nodes, spec.closure, spec.length);
    let points: Vec<[f64; 3]> = x[..3 * spec.nodes]
        .chunks(3)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    let l = spec.edge_length();
    let polyline = centreline_measures(&points, true, l, &CurveParams::default()).ok();
    let max_abs_edge_strain = (0..spec.nodes)
        .map(|i| {
            let (a, b) = (points[i], points[(i + 1) % spec.nodes]);
            let len =
                ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
            ((len - l) / l).abs()
        })
        .fold(0.0, f64::max);
    RibbonCentreline {
        max_abs_geodesic_curvature: nodes
            .iter()
            .fold(0.0, |a, s| a.max(s.geodesic_curvature.abs())),
        max_abs_edge_strain,
        polyline_counts: polyline.as_ref().map(|c| c.counts()),
        polyline,
        nodes,
        switching,
    }
}

impl RibbonOutcome {
    pub fn converged(&self) -> bool {
        self.summary.converged
    }

    /// The lines `latcon run` prints.
    pub fn summary_text(&self) -> String {
        let s = &self.summary;
        let e = &s.energies;
        let mut out = format!(
            "scene {} ({}): ribbon, {} nodes, a = {:.6}, w = {}\nk = {:e}, model: ribbon (energy {}, D = {:.6e}: {})",
            s.scene.name,
            s.source,
            s.model.nodes,
            s.model.length / s.model.width,
            s.model.width,
            s.scene.model.stretchability,
            s.model.energy.name(),
            s.model.bending_stiffness,
            s.bending_stiffness_source
        );
        out += &format!(
            "\nΨ_b = {:.12e}   Ψ_b/k = {:.12e}   (penalty Ψ_s = {:.3e}; start Ψ_b = {:.6e})",
            e.psi_b, e.psi_b_over_k, e.psi_s, s.energies_start.psi_b
        );
        match &s.minimiser {
            Some(r) => {
                out += &format!(
                    "\nstop: {} after {} iterations ({} evaluations), |∇E/D| = {:.3e}, {:.3} s",
                    r.stop, r.iterations, r.evaluations, r.gradient_norm, r.wall_time
                )
            }
            None => out += "\nstop: none (no minimisation; energies of the start)",
        }
        let c = &s.centreline;
        out += &format!(
            "\ncentreline: {} inflections, {} switches |τ| = |κ|; max |κ_g| = {:.2e}, max |edge strain| = {:.2e}",
            c.switching.inflections.len(),
            c.switching.twist_dominance.len(),
            c.max_abs_geodesic_curvature,
            c.max_abs_edge_strain
        );
        if s.model.energy == latcon_ribbon::RibbonEnergy::Wunderlich {
            out += &ruling_departure_line(&c.nodes, s.model.ruling_switch);
        }
        if let Some(k) = &c.polyline_counts {
            out += &format!(
                "\ncentreline (lattice rules): κ {} zeros, {} peaks; τ {} zeros, {} peaks; {} switching points",
                k.curvature_zeros, k.curvature_peaks, k.torsion_zeros, k.torsion_peaks, k.switching_points
            );
        }
        out
    }
}

/// Where Wunderlich's regularised `η` leaves `τ/κ`: the nodes beyond the
/// switch `|τ| = c|κ|` and the largest `|η − τ/κ|` (its node, `τ/κ`, `η`).
fn ruling_departure_line(nodes: &[latcon_ribbon::NodeStrains], switch: f64) -> String {
    let beyond = nodes
        .iter()
        .filter(|n| n.torsion.abs() > switch * n.curvature.abs())
        .count();
    let worst = nodes
        .iter()
        .enumerate()
        .map(|(i, n)| (i, n.torsion / n.curvature, n.ruling_parameter))
        .filter(|(_, raw, _)| raw.is_finite())
        .max_by(|a, b| (a.1 - a.2).abs().total_cmp(&(b.1 - b.2).abs()));
    let mut out = format!(
        "\nruling parameter: η = τ/κ up to |τ| = {switch}|κ| (ribbon.ruling_switch), regularised at {beyond} of {} nodes",
        nodes.len()
    );
    if let Some((i, raw, eta)) = worst.filter(|w| w.1 != w.2) {
        out += &format!("; largest |η − τ/κ| at node {i}: τ/κ = {raw:.4}, η = {eta:.4}");
    }
    out
}

/// Writes `<name>.vtu` (the reconstructed developable surface, if the
/// scene asks) and `<name>.json` into `out`, each atomically.
pub fn write_ribbon_outputs(outcome: &RibbonOutcome, out: &Path) -> Result<(), RunError> {
    write_ribbon_outputs_inner(outcome, out).map_err(RunError::Output)
}

fn write_ribbon_outputs_inner(outcome: &RibbonOutcome, out: &Path) -> Result<(), String> {
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let name = &outcome.summary.scene.name;
    if outcome.summary.scene.output.vtu {
        let surface = developable_surface(&outcome.model, &outcome.x);
        let mut fields = latcon::io::VtuFields::new();
        for (field, values) in &surface.scalars {
            fields.add_point_scalar(field.clone(), values.clone());
        }
        fields.add_point_vector("ruling", surface.rulings.clone());
        latcon::io::write_vtu(
            out.join(format!("{name}.vtu")),
            &surface.points,
            &surface.triangles,
            &fields,
        )
        .map_err(|e| e.to_string())?;
    }
    latcon::io::write_json_atomic(out.join(format!("{name}.json")), &outcome.summary)
        .map_err(|e| e.to_string())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(set: &[&str]) -> RibbonOutcome {
        let mut set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
        set.push("nodes=16".to_string());
        let (sc, source) = crate::load("mobius-ribbon", &set).unwrap();
        run_ribbon(&sc, &source, false, None).unwrap()
    }

    /// `D` defaults to the lattice-exact splay modulus `μ = 3√3kθ/4`
    /// (`kθ = k w² k_l = 1e-3`), `Ψ_b = E_b/(k_l L w)` with `L = a w`, and
    /// since the shape does not depend on `D`, doubling `D` doubles `Ψ_b`
    /// exactly. Catches the SI's `μ` (twice as large), a normalisation by
    /// `L` alone or by `L w²`, and a minimiser that sees `D`.
    #[test]
    fn psi_b_is_the_lattice_normalisation_with_d_equal_mu() {
        let o = run(&[]);
        assert!(o.converged(), "{}", o.summary_text());
        let s = &o.summary;
        let mu = 3.0 * latcon::SQRT3 / 4.0 * 1e-3;
        assert!((s.model.bending_stiffness - mu).abs() < 1e-15);
        let area = 4.0 * std::f64::consts::PI;
        assert!(
            (s.energies.psi_b - s.energies.bending / area).abs() < 1e-15 * s.energies.psi_b.abs()
        );
        let twice = run(&[&format!("D={}", 2.0 * mu)]);
        let ratio = twice.summary.energies.psi_b / s.energies.psi_b;
        assert!((ratio - 2.0).abs() < 1e-12, "{ratio}");
    }

    /// The range `latcon scenes --keys` shows for `ribbon.nodes` is the
    /// crate's.
    #[test]
    fn listed_node_range_is_the_crates() {
        let key = crate::keys::find_key("ribbon.nodes").unwrap();
        let range = format!(
            "{} ..= {}",
            latcon_ribbon::MIN_NODES,
            latcon_ribbon::MAX_NODES
        );
        assert!(key.allowed.text().contains(&range));
    }

    /// The run writes `<name>.json` with `Ψ_b`, `κ`, `τ` and `<name>.vtu`.
    #[test]
    fn writes_json_and_vtu() {
        let o = run(&[]);
        let dir = tempfile::tempdir().unwrap();
        write_ribbon_outputs(&o, dir.path()).unwrap();
        let json: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.path().join("mobius-ribbon.json")).unwrap(),
        )
        .unwrap();
        assert!(json["energies"]["psi_b"].as_f64().unwrap() > 0.0);
        let node = &json["centreline"]["nodes"][3];
        assert!(node["curvature"].is_f64() && node["torsion"].is_f64());
        let vtu = std::fs::read_to_string(dir.path().join("mobius-ribbon.vtu")).unwrap();
        assert!(vtu.contains("ruling") && vtu.contains("UnstructuredGrid"));
    }
}

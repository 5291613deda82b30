//! Report section of the built-in minimisation scenes: each run's energies,
//! stop reason and files, and the cross-evaluation of both models on every
//! final shape.

use std::path::Path;

use latcon_fem::{ModuliSet, StretchingLaw};

use latcon_report::{Block, Datum, Section, Table};
use latcon_scene as scene;
use latcon_scene::mutant::Mutant;
use latcon_scene::run::{run_scene_with, write_outputs, RunControl, RunOutcome};

/// Runs every built-in scene that is not a check scene into
/// `out/scenes/<name>/`; returns the outcomes.
pub fn run_builtin_scenes(
    out: &Path,
    show_progress: bool,
    mutant: Option<Mutant>,
) -> Result<Vec<RunOutcome>, String> {
    let mut outcomes = Vec::new();
    for b in scene::builtin_scenes() {
        let (sc, source) = scene::load(b.name, &[]).map_err(|e| e.to_string())?;
        if sc.model.kind == scene::ModelKind::Ribbon {
            // no lattice mesh: its files only (the report's section on the
            // inextensible limit is issue 14 item 4)
            let r = latcon_scene::run::ribbon::run_ribbon(&sc, &source, show_progress, mutant)
                .map_err(|e| format!("{}: {e}", b.name))?;
            latcon_scene::run::ribbon::write_ribbon_outputs(
                &r,
                &out.join("scenes").join(&sc.name),
            )?;
            continue;
        }
        let control = RunControl {
            show_progress,
            mutant,
            ..Default::default()
        };
        let outcome =
            run_scene_with(&sc, &source, &control).map_err(|e| format!("{}: {e}", b.name))?;
        write_outputs(&outcome, &out.join("scenes").join(&sc.name))?;
        outcomes.push(outcome);
    }
    Ok(outcomes)
}

/// The section listing the runs.
pub fn scenes_section(outcomes: &[RunOutcome]) -> Section {
    let mut runs = Table {
        caption: "Built-in scenes: final energies of the minimised model (Ψ = E/(k_l A)), stop reason and cost. \
                  Files: scenes/<name>/<name>.vtu (open in ParaView) and .json."
            .into(),
        columns: vec![
            "scene".into(),
            "model".into(),
            "vertices".into(),
            "Ψ".into(),
            "Ψ_s".into(),
            "Ψ_b".into(),
            "stop".into(),
            "iterations".into(),
            "wall time (s)".into(),
            "stable".into(),
            "self-intersections".into(),
            "files".into(),
        ],
        rows: Vec::new(),
    };
    let mut cross = Table {
        caption: "Both models on the same shapes: lattice Ψ_b against the continuum bending energy \
                  (vertex discretisation) with the SI's moduli and the true-area (lattice-exact) moduli, split \
                  into the H² and K parts, at the start and at the end of each run."
            .into(),
        columns: vec![
            "scene".into(),
            "state".into(),
            "lattice Ψ_b".into(),
            "continuum Ψ_b (si)".into(),
            "ratio si/lattice".into(),
            "continuum Ψ_b (lattice-exact)".into(),
            "ratio exact/lattice".into(),
            "H² part (exact)".into(),
            "K part (exact)".into(),
            "lattice Ψ_s".into(),
            "area-law Ψ_s".into(),
        ],
        rows: Vec::new(),
    };
    let (mut si_ratios, mut exact_ratios) = (Vec::new(), Vec::new());
    for o in outcomes {
        let name = &o.scene.name;
        let (psi, psi_s, psi_b) = match &o.final_energies.continuum {
            Some(c) => (c.psi, c.psi_s, c.psi_b),
            None => {
                let l = &o.final_energies.lattice;
                (l.psi, l.psi_s, l.psi_b)
            }
        };
        let model = match &o.final_energies.continuum {
            Some(c) => format!(
                "continuum ({}, {}, {})",
                c.bending,
                o.scene.model.stretching.map_or("none", |l| l.name()),
                c.moduli
            )
            .to_lowercase(),
            None => "lattice".to_string(),
        };
        runs.rows.push(vec![
            Datum::Text(name.clone()),
            Datum::Text(model),
            (o.mesh.lattice.n_vertices() as i64).into(),
            psi.into(),
            psi_s.into(),
            psi_b.into(),
            Datum::Text(
                o.minimiser
                    .as_ref()
                    .map(|r| r.stop.as_str())
                    .unwrap_or("none (evaluated)")
                    .into(),
            ),
            o.minimiser.as_ref().map(|r| r.iterations as i64).into(),
            o.minimiser.as_ref().map(|r| r.wall_time).into(),
            o.measurements.stability.map(|s| s.stable).into(),
            (o.measurements.self_intersections as i64).into(),
            Datum::Text(format!(
                "scenes/{name}/{name}.vtu, scenes/{name}/{name}.json"
            )),
        ]);
        for (state, e) in [("start", &o.start_energies), ("final", &o.final_energies)] {
            let si = e.cross_of(ModuliSet::Si, StretchingLaw::Area);
            let ex = e.cross_of(ModuliSet::LatticeExact, StretchingLaw::Area);
            let (Some(si), Some(ex)) = (si, ex) else {
                continue;
            };
            let lb = e.lattice.psi_b;
            si_ratios.push(si.psi_b / lb);
            exact_ratios.push(ex.psi_b / lb);
            cross.rows.push(vec![
                Datum::Text(name.clone()),
                Datum::Text(state.into()),
                lb.into(),
                si.psi_b.into(),
                (si.psi_b / lb).into(),
                ex.psi_b.into(),
                (ex.psi_b / lb).into(),
                ex.psi_b_h2.into(),
                ex.psi_b_k.into(),
                e.lattice.psi_s.into(),
                ex.psi_s.into(),
            ]);
        }
    }
    let checks: Vec<latcon_checks::CheckResult> = outcomes
        .iter()
        .flat_map(latcon_checks::scene_checks::scene_checks)
        .collect();
    Section::new("scenes", "Built-in scenes and both models on each shape")
        .with_intro(cross_sentence(&si_ratios, &exact_ratios))
        .with_block(Block::CheckTable(latcon_checks::sections::check_rows(
            &checks,
        )))
        .with_block(Block::Table(runs))
        .with_block(Block::Table(cross))
}

/// The section's conclusion, from the cross-evaluation ratios (continuum
/// Ψ_b over lattice Ψ_b on every start and final shape).
fn cross_sentence(si: &[f64], exact: &[f64]) -> String {
    format!(
        "Each built-in scene is run as `latcon run <scene>` would run it, and every shape is also evaluated with \
         the other model. Over the {} shapes, {}; {}. A ratio near 2 for the SI's moduli with the true-area \
         moduli near 1 is the factor 2 of the SI's Riemann sum (one triangle per lattice point instead of two).",
        si.len(),
        latcon_checks::prose::ratio_sentence(
            "the continuum bending energy with the SI's printed moduli over the lattice's",
            si,
            2.0,
            0.1
        ),
        latcon_checks::prose::ratio_sentence("with the true-area (lattice-exact) moduli", exact, 1.0, 0.1),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_conclusion_follows_the_ratios() {
        let t = cross_sentence(&[1.9, 1.94], &[0.95, 0.97]);
        assert!(
            t.contains("within 10 % of 2") && t.contains("within 10 % of 1"),
            "{t}"
        );
        // a continuum model that disagrees with the lattice says so
        let t = cross_sentence(&[1.9, 1.94], &[0.77, 0.97]);
        assert!(
            t.contains("moduli lies between 0.770 and 0.970: not within 10 % of 1"),
            "{t}"
        );
    }
}

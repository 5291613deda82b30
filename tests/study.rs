//! End-to-end test of the Möbius study at its quick size: every sweep runs
//! (m = 4 bands), the report sections come in the integrator's order,
//! every claim has a verdict and a reason, the data has its keys, and a
//! rerun into the same directory resumes (runs nothing) and gives the same
//! verdicts.

use latcon_validation::report::{Block, Report, Verdict};
use latcon_validation::study::{mobius_study, StudySize};

#[test]
fn quick_study_end_to_end() {
    let dir = tempfile::tempdir().unwrap();
    let out = mobius_study(StudySize::Quick, dir.path(), false).unwrap();
    let ids: Vec<&str> = out.sections.iter().map(|s| s.id.as_str()).collect();
    assert_eq!(
        ids,
        [
            "mobius-claims",
            "mobius-energies",
            "mobius-failures",
            "mobius-speed",
            "mobius-convergence",
            "mobius-figures"
        ]
    );
    // the claims table: one row per claim, each with a verdict and a reason
    let rows = out.sections[0]
        .blocks
        .iter()
        .find_map(|b| match b {
            Block::CheckTable(r) => Some(r.clone()),
            _ => None,
        })
        .expect("a claims table");
    assert_eq!(rows.len(), 11);
    for r in &rows {
        assert!(r.id.starts_with("mobius."), "{}", r.id);
        assert!(!r.note.is_empty(), "{}: no reason", r.id);
    }
    // the quick grid has no k = 10^(-1/3): that claim cannot be decided
    let flat = rows
        .iter()
        .find(|r| r.id == "mobius.flat-annulus-at-pi")
        .unwrap();
    assert_eq!(flat.verdict, Verdict::Inconclusive);
    // failing claims are errata
    let fails = rows.iter().filter(|r| r.verdict == Verdict::Fails).count();
    assert_eq!(out.errata.len(), fails);
    // charts: the failure heatmap, speed scatter, figures
    let report = Report {
        title: "t".into(),
        generated_by: "t".into(),
        errata: out.errata.clone(),
        sections: out.sections.clone(),
        lead_sections: 0,
    };
    let names: Vec<&str> = report.charts().map(|c| c.name.as_str()).collect();
    for n in [
        "mobius-failure-map",
        "mobius-speed-k1e-3",
        "mobius-kappa",
        "mobius-energy-psi",
    ] {
        assert!(names.contains(&n), "{n} missing from {names:?}");
    }
    assert!(
        names.iter().any(|n| n.starts_with("mobius-field-h2-")),
        "{names:?}"
    );
    assert!(
        report
            .problems()
            .iter()
            .all(|p| !p.starts_with("duplicate")),
        "{:?}",
        report.problems()
    );

    let d = &out.data;
    for key in [
        "size",
        "wall_time",
        "sweeps",
        "performance",
        "cases",
        "claims",
        "convergence",
        "speed",
        "failures",
        "pairs",
    ] {
        assert!(!d[key].is_null(), "data.{key} missing");
    }
    assert_eq!(d["size"], "quick");
    assert_eq!(d["sweeps"].as_array().unwrap().len(), 10);
    // 6 main + 2 twisted + 12 continuum + 3 convergence + 3×2 speed + 3×6 failures
    let cases = d["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 6 + 2 + 12 + 3 + 6 + 18);
    let lattice_main: Vec<&serde_json::Value> =
        cases.iter().filter(|c| c["sweep"] == "main").collect();
    assert_eq!(lattice_main.len(), 6);
    for c in &lattice_main {
        assert!(c["lattice"]["psi"].as_f64().unwrap() > 0.0, "{}", c["id"]);
        // recomputed from the final state on disk: the SI's printed bending
        // moduli are exactly twice the lattice-exact ones (μ and μ̄)
        let si = c["shape"]["bending_si"]["psi_b"].as_f64().unwrap();
        let exact = c["shape"]["bending_exact"]["psi_b"].as_f64().unwrap();
        assert!(
            exact > 0.0 && (si / exact - 2.0).abs() < 1e-12,
            "{}: {si} / {exact}",
            c["id"]
        );
    }
    // the convergence study at a = π, k = 1e-3 on N_l = 11, 22, 33
    let conv = &d["convergence"]["per_k"][0];
    let n_l: Vec<u64> = conv["levels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["n_l"].as_u64().unwrap())
        .collect();
    assert_eq!(n_l, [11, 22, 33]);
    assert_eq!(
        d["failures"]["methods"],
        serde_json::json!(["newton", "lbfgs", "fire", "cg"])
    );
    assert_eq!(d["failures"]["cells"].as_array().unwrap().len(), 4 * 6);
    // states and vtk files are on disk
    let main_dir = dir.path().join("sweeps/quick-main");
    assert!(main_dir
        .join("states/lattice_sadowsky_m4_a1pi_k1e-03.f64")
        .exists());
    assert!(main_dir
        .join("vtk/lattice_sadowsky_m4_a1pi_k1e-03.vtu")
        .exists());
    assert!(main_dir.join("results.json").exists());

    // a rerun resumes: nothing runs, the verdicts are the same
    let again = mobius_study(StudySize::Quick, dir.path(), false).unwrap();
    let ran: u64 = again.data["sweeps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["ran"].as_u64().unwrap())
        .sum();
    assert_eq!(ran, 0);
    assert_eq!(again.data["claims"], out.data["claims"]);
}

//! End-to-end test of the Möbius study at its quick size: every sweep runs
//! (m = 4 bands), the report sections come in the integrator's order,
//! every claim has a verdict and a reason, the data has its keys, and a
//! rerun into the same directory resumes (runs nothing) and gives the same
//! verdicts.

use latcon_report::{Block, Report, Verdict};
use latcon_study::{mobius_study, StudyOptions, StudySize};

#[test]
fn quick_study_end_to_end() {
    let dir = tempfile::tempdir().unwrap();
    let out = mobius_study(dir.path(), &StudyOptions::quiet(StudySize::Quick)).unwrap();
    let ids: Vec<&str> = out.sections.iter().map(|s| s.id.as_str()).collect();
    assert_eq!(
        ids,
        [
            "mobius-claims",
            "mobius-energies",
            "mobius-failures",
            "mobius-branches",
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
    assert_eq!(rows.len(), 12);
    // C14 is computed from the quick bands at k = 0.1 (not a fixed string)
    let c14 = rows.iter().find(|r| r.id == "mobius.metastable").unwrap();
    assert!(c14.note.contains("k = 1e-1"), "{}", c14.note);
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
        "mobius-scaling-time",
        "mobius-scaling-memory",
        "mobius-kappa",
        "mobius-energy-psi",
    ] {
        assert!(names.contains(&n), "{n} missing from {names:?}");
    }
    assert!(
        names.iter().any(|n| n.starts_with("mobius-field-h2-")),
        "{names:?}"
    );
    // every band with flattened fields has its 3-D picture just before them
    for (i, n) in names.iter().enumerate() {
        if let Some(band) = n.strip_prefix("mobius-field-h2-") {
            assert_eq!(names[i - 1], format!("mobius-shape-h2-{band}"), "{names:?}");
        }
    }
    assert!(
        report
            .problems()
            .iter()
            .all(|p| !p.starts_with("duplicate")),
        "{:?}",
        report.problems()
    );

    let data = serde_json::to_value(&out.data).unwrap();
    let d = &data;
    for key in [
        "size",
        "wall_time",
        "sweeps",
        "performance",
        "cases",
        "claims",
        "convergence",
        "speed",
        "scaling",
        "failures",
        "pairs",
        "branches",
    ] {
        assert!(!d[key].is_null(), "data.{key} missing");
    }
    // the scaling series needs the latcon binary (this is a test binary):
    // its points are there, each marked as not measured
    let scaling = d["scaling"]["points"].as_array().unwrap();
    assert_eq!(scaling.len(), 2);
    for p in scaling {
        assert!(
            p["failure"].as_str().unwrap().starts_with("not measured"),
            "{p}"
        );
    }
    assert_eq!(d["scaling"]["verdict"], "inconclusive");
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
        check_bending_moduli(dir.path(), c);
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
    // the branches in k: one up branch per quick a (π, 2π), from Newton's
    // stored state at k = 1e-3 (the largest quick k below K_LARGE = 0.1)
    let ups: Vec<&serde_json::Value> = d["branches"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|b| b["direction"] == "up")
        .collect();
    assert_eq!(ups.len(), 2, "{}", d["branches"]);
    for b in &ups {
        assert_eq!(b["start_k"].as_f64(), Some(1e-3), "{b}");
        assert!(b["error"].is_null(), "{b}");
        assert!(b["points"].as_array().unwrap().len() >= 2, "{b}");
    }
    assert!(names.contains(&"mobius-branches-psi"), "{names:?}");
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
    let again = mobius_study(dir.path(), &StudyOptions::quiet(StudySize::Quick)).unwrap();
    let again_data = serde_json::to_value(&again.data).unwrap();
    let ran: u64 = again_data["sweeps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["ran"].as_u64().unwrap())
        .sum();
    assert_eq!(ran, 0);
    assert_eq!(again_data["claims"], data["claims"]);
}

/// The study's continuum bending of a case (`shape.bending_si`,
/// `shape.bending_exact`, the run's own cross evaluation of the final state, from its record) against
/// an independent evaluation: the vertex curvatures of the same state
/// (`latcon_fem::fields`, not the energy terms) with each set's moduli
/// written from their sources, not read from `ModuliSet` — the SI's printed
/// `μ = 3√3kθ/2`, `μ̄ = −√3kθ` (SI eq. moduli01) and the true-area
/// `μ = 3√3kθ/4`, `μ̄ = −√3kθ/2` (docs/design.md §6.1) — so `Ψ_b,H² = 2μ Σ A_i H_i²
/// / A` and `Ψ_b,K = μ̄ Σ A_i K_i / A`.
///
/// Fails if the study evaluates a set with the wrong moduli (the two sets
/// swapped or equal, `kθ` not the case's `k`), on another shape or mesh, or
/// if the energy terms and the curvature fields disagree. (It replaces
/// `si / exact = 2`, which held by the sets' definitions whatever the
/// study computed.)
fn check_bending_moduli(dir: &std::path::Path, c: &serde_json::Value) {
    use latcon_fem::fields::vertex_curvatures;
    let id = c["id"].as_str().unwrap();
    let (a_pi, m) = (
        c["a_pi"].as_u64().unwrap() as u32,
        c["m"].as_u64().unwrap() as usize,
    );
    let k = c["k"].as_f64().unwrap();
    // the band as the mobius scene builds it (w = 1), built here directly
    let size =
        latcon::mesh::StripSize::from_aspect_ratio(a_pi as f64 * std::f64::consts::PI, m, 1.0)
            .unwrap();
    let mesh = latcon::mesh::mobius(m, size.per_row, size.spacing).unwrap();
    let state = latcon_study::sweep::runner::state_path(&dir.join("sweeps/quick-main"), id);
    let x = latcon_study::sweep::runner::read_state(&state).unwrap();
    let curv = vertex_curvatures(&mesh.mesh, &x, Default::default()).unwrap();
    let int_h2: f64 = curv
        .area
        .iter()
        .zip(&curv.mean)
        .map(|(a, h)| a * h * h)
        .sum();
    let int_k: f64 = curv
        .area
        .iter()
        .zip(&curv.gaussian)
        .map(|(a, g)| a * g)
        .sum();
    let area = mesh.reference_area();
    let s3 = 3f64.sqrt();
    for (set, mu, mubar) in [
        ("bending_exact", 0.75 * s3 * k, -0.5 * s3 * k),
        ("bending_si", 1.5 * s3 * k, -s3 * k),
    ] {
        let parts = &c["shape"][set];
        let h2 = parts["psi_b_h2"].as_f64().unwrap();
        let kk = parts["psi_b_k"].as_f64().unwrap();
        let psi_b = parts["psi_b"].as_f64().unwrap();
        let (want_h2, want_k) = (2.0 * mu * int_h2 / area, mubar * int_k / area);
        let tol = 1e-10 * psi_b.abs();
        assert!(
            (h2 - want_h2).abs() <= tol,
            "{id} {set}: Ψ_b,H² = {h2} vs {want_h2}"
        );
        assert!(
            (kk - want_k).abs() <= tol,
            "{id} {set}: Ψ_b,K = {kk} vs {want_k}"
        );
        assert!(
            (psi_b - h2 - kk).abs() <= tol,
            "{id} {set}: parts do not add up"
        );
        // the other set's moduli do not pass (the comparison can tell them
        // apart: they differ by a factor 2)
        let other = if set == "bending_si" { 0.5 } else { 2.0 };
        assert!((h2 - other * want_h2).abs() > tol, "{id} {set}");
    }
}

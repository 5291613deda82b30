//! End-to-end tests of the `latcon` command line: the foundation's
//! acceptance commands, run against the real binary.

use std::path::Path;
use std::process::{Command, Output};

fn latcon(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_latcon"))
        .args(args)
        .output()
        .expect("run latcon")
}

fn text(o: &[u8]) -> String {
    String::from_utf8_lossy(o).into_owned()
}

#[test]
fn run_mobius_writes_vtu_and_json() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = latcon(&["run", "mobius", "--out", out.to_str().unwrap(), "--quiet"]);
    let stdout = text(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{stdout}\n{}", text(&o.stderr));
    assert!(
        stdout.contains("Ψ = ") && stdout.contains("Ψ_s = ") && stdout.contains("Ψ_b = "),
        "{stdout}"
    );
    assert!(stdout.contains("stop: converged-gradient"), "{stdout}");

    // JSON summary: parameters, energies, stop reason, history
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("mobius.json")).unwrap()).unwrap();
    assert_eq!(summary["stop_reason"], "converged-gradient");
    assert_eq!(summary["mesh"]["rows"], 8);
    assert_eq!(summary["mesh"]["per_row"], 44);
    assert_eq!(summary["scene"]["model"]["stretchability"], 1e-3);
    let psi = summary["energies"]["lattice"]["psi"].as_f64().unwrap();
    let psi_s = summary["energies"]["lattice"]["psi_s"].as_f64().unwrap();
    let psi_b = summary["energies"]["lattice"]["psi_b"].as_f64().unwrap();
    assert!((psi - psi_s - psi_b).abs() < 1e-15 * psi);
    // the minimum lies below the start
    let psi0 = summary["energies_start"]["lattice"]["psi"]
        .as_f64()
        .unwrap();
    assert!(psi < psi0, "{psi} vs start {psi0}");
    let history = summary["minimiser"]["history"].as_array().unwrap();
    assert!(history.len() >= 2);
    assert!(history.last().unwrap()["gradient_norm"].as_f64().unwrap() <= 1e-8);
    let realised = summary["mesh"]["aspect_ratio"].as_f64().unwrap();
    assert!((realised - 2.0 * 44.0 / (3f64.sqrt() * 8.0)).abs() < 1e-12);

    // the .vtu reads back with vtkio: 396 points, 704 triangles, fields
    let vtk = vtkio::Vtk::import(out.join("mobius.vtu")).expect("vtkio reads the .vtu");
    let vtkio::model::DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
        panic!("not an unstructured grid")
    };
    let piece = match &pieces[0] {
        vtkio::model::Piece::Inline(p) => p.clone(),
        _ => panic!("expected an inline piece"),
    };
    assert_eq!(piece.points.len(), 3 * 396);
    assert_eq!(piece.cells.types.len(), 2 * 44 * 8);
    let names: Vec<String> = piece
        .data
        .point
        .iter()
        .map(|a| a.name().to_string())
        .collect();
    for want in [
        "reference",
        "displacement",
        "stretching_energy_density",
        "bending_energy_density",
        "strain",
        "epsilon2",
        "H2",
        "K",
    ] {
        assert!(
            names.iter().any(|n| n == want),
            "missing point field {want}: {names:?}"
        );
    }
    // no temp files left behind
    for entry in std::fs::read_dir(&out).unwrap() {
        let name = entry.unwrap().file_name().into_string().unwrap();
        assert!(!name.contains(".tmp"), "{name}");
    }
}

fn assert_rejected(args: &[&str], must_mention: &[&str], out: &Path) {
    let o = latcon(args);
    let stderr = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {stderr}");
    for m in must_mention {
        assert!(stderr.contains(m), "{args:?}: stderr lacks {m:?}: {stderr}");
    }
    assert!(!out.exists(), "{args:?} wrote {}", out.display());
}

#[test]
fn bad_input_exits_2_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("untouched");
    let o = out.to_str().unwrap();
    assert_rejected(
        &["run", "mobius", "--set", "k=-1", "--out", o],
        &["`k`", "model.stretchability", "> 0", "mobius"],
        &out,
    );
    assert_rejected(
        &["run", "mobius", "--set", "k=nan", "--out", o],
        &["`k`", "finite"],
        &out,
    );
    assert_rejected(
        &["run", "mobius", "--set", "m=7", "--out", o],
        &["`m`", "even"],
        &out,
    );
    assert_rejected(
        &["run", "mobius", "--set", "a=1.5", "--out", o],
        &["`a`", "√3"],
        &out,
    );
    assert_rejected(
        &["run", "mobius", "--set", "colour=red", "--out", o],
        &["unknown key `colour`"],
        &out,
    );
    assert_rejected(
        &["run", "mobius", "--set", "m=eight", "--out", o],
        &["`m`", "integer"],
        &out,
    );
    assert_rejected(
        &["run", "mobius", "--set", "method=bfgs", "--out", o],
        &["bfgs"],
        &out,
    );
    assert_rejected(
        &["run", "no-such-scene", "--out", o],
        &["no-such-scene", "mobius"],
        &out,
    );
    assert_rejected(
        &["report", "--quick", "--full", "--out", o],
        &["--quick", "--full"],
        &out,
    );
    // a check scene below the fit's minimum sample count (the membrane fit
    // has 5 unknowns c₂…c₆ and each strain magnitude gives 2 samples, ±e):
    // rejected before the fit, not a panic in it (exit 101 before the fix)
    assert_rejected(
        &["run", "moduli", "--set", "strains=2", "--out", o],
        &["`strains`", "check.strains", "3 ..= 64", "moduli"],
        &out,
    );
    // a scene file with an unknown key names the file and the key
    let file = dir.path().join("bad.toml");
    std::fs::write(
        &file,
        "name = \"bad\"\n[mesh]\nkind = \"mobius\"\naspect_ratio = 6.0\nrows = 4\nwobble = 1\n[model]\nstretchability = 1e-3\n",
    )
    .unwrap();
    assert_rejected(
        &["run", file.to_str().unwrap(), "--out", o],
        &["bad.toml", "wobble"],
        &out,
    );
}

#[test]
fn scenes_lists_builtins_and_keys() {
    let o = latcon(&["scenes"]);
    assert_eq!(o.status.code(), Some(0));
    assert!(text(&o.stdout).contains("mobius"));
    let o = latcon(&["scenes", "--keys"]);
    let s = text(&o.stdout);
    assert!(
        s.contains("model.stretchability (k)") && s.contains("mesh.rows (m)"),
        "{s}"
    );
    let o = latcon(&["--help"]);
    assert_eq!(o.status.code(), Some(0));
    let o = latcon(&["run", "--help"]);
    assert!(text(&o.stdout).contains("--set"));
}

#[test]
fn continuum_scene_runs_with_both_moduli_sets() {
    let dir = tempfile::tempdir().unwrap();
    let mut psi_b = Vec::new();
    for (moduli, sub) in [("lattice-exact", "exact"), ("si", "si")] {
        let out = dir.path().join(sub);
        let set = format!("moduli={moduli}");
        let o = latcon(&[
            "run",
            "mobius-continuum",
            "--set",
            &set,
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ]);
        let stdout = text(&o.stdout);
        assert_eq!(o.status.code(), Some(0), "{stdout}\n{}", text(&o.stderr));
        assert!(stdout.contains("stop: converged-gradient"), "{stdout}");
        let summary: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("mobius-continuum.json")).unwrap())
                .unwrap();
        assert_eq!(summary["model"]["kind"], "continuum");
        assert_eq!(summary["model"]["continuum"]["moduli"]["set"], moduli);
        let c = &summary["energies"]["continuum"];
        assert_eq!(c["moduli"], moduli);
        let (b, h2, k) = (
            c["psi_b"].as_f64().unwrap(),
            c["psi_b_h2"].as_f64().unwrap(),
            c["psi_b_k"].as_f64().unwrap(),
        );
        assert!(
            (b - h2 - k).abs() < 1e-14,
            "bending split {b} vs {h2} + {k}"
        );
        psi_b.push(b);
        let vtk = vtkio::Vtk::import(out.join("mobius-continuum.vtu")).unwrap();
        let vtkio::model::DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
            panic!()
        };
        let vtkio::model::Piece::Inline(piece) = &pieces[0] else {
            panic!()
        };
        let names: Vec<String> = piece
            .data
            .point
            .iter()
            .map(|a| a.name().to_string())
            .collect();
        for want in ["H2", "K", "epsilon2", "kappa1", "kappa2"] {
            assert!(names.iter().any(|n| n == want), "missing {want}: {names:?}");
        }
    }
    // the SI's moduli are twice the true-area ones: a stiffer sheet bends less
    // but its bending energy is still clearly larger
    assert!(psi_b[1] > 1.5 * psi_b[0], "{psi_b:?}");
}

#[test]
fn an_interrupted_run_writes_a_checkpoint_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let o = out.to_str().unwrap();
    // a long CG run (tight tolerance), interrupted with SIGINT
    let child = Command::new(env!("CARGO_BIN_EXE_latcon"))
        .args([
            "run",
            "mobius",
            "--set",
            "method=cg",
            "--set",
            "gtol=1e-13",
            "--set",
            "a=4pi",
            "--set",
            "m=12",
            "--quiet",
            "--out",
            o,
        ])
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_secs(3));
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let output = child.wait_with_output().unwrap();
    assert_eq!(output.status.code(), Some(130), "{}", text(&output.stdout));
    let checkpoint = out.join("mobius.checkpoint.json");
    assert!(checkpoint.exists());
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("mobius.json")).unwrap()).unwrap();
    assert_eq!(summary["stop_reason"], "interrupted");
    let saved: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&checkpoint).unwrap()).unwrap();
    let saved_energy = saved["energy"].as_f64().unwrap();

    // resume with another method: starts where the checkpoint left off
    let o2 = latcon(&[
        "run",
        "mobius",
        "--set",
        "method=newton",
        "--set",
        "a=4pi",
        "--set",
        "m=12",
        "--quiet",
        "--out",
        o,
        "--resume",
    ]);
    assert_eq!(
        o2.status.code(),
        Some(0),
        "{}{}",
        text(&o2.stdout),
        text(&o2.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("mobius.json")).unwrap()).unwrap();
    assert_eq!(summary["stop_reason"], "converged-gradient");
    assert!(
        summary["start"]["resumed_from"]["iteration"]
            .as_u64()
            .unwrap()
            > 0
    );
    let start_energy = summary["minimiser"]["history"][0]["energy"]
        .as_f64()
        .unwrap();
    assert!(
        (start_energy - saved_energy).abs() <= 1e-12 * saved_energy.abs(),
        "{start_energy} vs {saved_energy}"
    );
    assert!(
        !checkpoint.exists(),
        "checkpoint removed after a completed run"
    );

    // a checkpoint of another model is refused
    std::fs::write(
        &checkpoint,
        std::fs::read_to_string(dir.path().join("run/mobius.json")).unwrap(),
    )
    .unwrap();
    let o3 = latcon(&[
        "run", "mobius", "--set", "a=4pi", "--set", "m=12", "--quiet", "--out", o, "--resume",
    ]);
    assert_ne!(o3.status.code(), Some(0));
}

/// `latcon run mobius-ribbon` (issue 14's acceptance): converges, writes
/// `.json` with `Ψ_b`, `κ`, `τ` and the `.vtu` surface; a node count out
/// of range exits 2 naming the key and its range, and writes nothing.
#[test]
fn ribbon_scene_runs_and_rejects_a_bad_node_count() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ribbon");
    let o = latcon(&[
        "run",
        "mobius-ribbon",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    let stdout = text(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{stdout}\n{}", text(&o.stderr));
    assert!(stdout.contains("stop: converged-gradient"), "{stdout}");
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("mobius-ribbon.json")).unwrap()).unwrap();
    assert!(summary["energies"]["psi_b"].as_f64().unwrap() > 0.0);
    assert!(summary["centreline"]["nodes"][0]["torsion"].is_f64());
    assert!(out.join("mobius-ribbon.vtu").exists());
    let bad = dir.path().join("bad");
    let o = latcon(&[
        "run",
        "mobius-ribbon",
        "--set",
        "nodes=3",
        "--out",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let stderr = text(&o.stderr);
    assert!(
        stderr.contains("ribbon.nodes") && stderr.contains("8 ..= 100000"),
        "{stderr}"
    );
    assert!(!bad.exists());
}

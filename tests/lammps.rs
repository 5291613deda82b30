//! LAMMPS export (issue 13, item 1), checked against the real LAMMPS: the
//! exported start's bond and angle energies from `lmp -in in.<name>`
//! (`run 0`) equal latcon's stretching and bending energies to 1e-10
//! relative, on Möbius bands (the seam included) and a stretched strip.
//! The comparison is shown able to fail: exports with the spring constant
//! not halved, or with the angle's centre atom not in LAMMPS's second
//! place, disagree. Without `lmp` on PATH (Debian: `apt-get install
//! lammps`; `.ci/run` installs it) these tests print `SKIPPED` and pass.
//!
//! The refusals (continuum model, dihedral springs) and the CLI's exit
//! codes do not need LAMMPS.

use std::path::Path;
use std::process::Command;

use latcon_cli::export::{lammps, lammps_export};
use latcon_scene as scene;

fn lmp_available() -> bool {
    Command::new("lmp")
        .arg("-h")
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

/// Runs `lmp -in script` in `dir`; the `LATCON <tag>` numbers.
fn run_lmp(dir: &Path, script: &str, tag: &str) -> std::collections::BTreeMap<String, f64> {
    let o = Command::new("lmp")
        .args(["-in", script, "-log", "none"])
        .current_dir(dir)
        .output()
        .expect("run lmp");
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "lmp failed:\n{out}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    lammps::parse_energies(&out, tag).unwrap_or_else(|| panic!("no LATCON line in\n{out}"))
}

/// latcon's `(E_s, E_b)` of the exported start.
fn latcon_energies(export: &lammps::LammpsExport) -> (f64, f64) {
    let bonds: f64 = export
        .bonds
        .iter()
        .map(|&([i, j], r0)| {
            let (p, q) = (export.positions[i], export.positions[j]);
            let r = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt();
            0.5 * export.spring_stiffness * (r - r0).powi(2)
        })
        .sum();
    // independent of the lattice crate's atan2 kernel: the bend angle from
    // the cross and dot products of the two arms
    let angles: f64 = export
        .angles
        .iter()
        .map(|&[i, c, j]| {
            let (a, o, b) = (
                export.positions[i],
                export.positions[c],
                export.positions[j],
            );
            let u = [a[0] - o[0], a[1] - o[1], a[2] - o[2]];
            let v = [b[0] - o[0], b[1] - o[1], b[2] - o[2]];
            let dot = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
            let cross = [
                u[1] * v[2] - u[2] * v[1],
                u[2] * v[0] - u[0] * v[2],
                u[0] * v[1] - u[1] * v[0],
            ];
            let theta = (cross[0].hypot(cross[1]).hypot(cross[2])).atan2(dot);
            0.5 * export.bending_stiffness * (theta - std::f64::consts::PI).powi(2)
        })
        .sum();
    (bonds, angles)
}

fn export_of(spec: &str, set: &[&str]) -> lammps::LammpsExport {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    let (scene, _) = scene::load(spec, &set).unwrap();
    lammps_export(&scene).unwrap()
}

fn lammps_energies(export: &lammps::LammpsExport) -> (f64, f64) {
    let dir = tempfile::tempdir().unwrap();
    lammps::write(export, dir.path()).unwrap();
    let e = run_lmp(dir.path(), &export.energy_script_name(), "");
    (e["ebond"], e["eangle"])
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

#[test]
fn lammps_run_0_reproduces_latcon_energies() {
    if !lmp_available() {
        eprintln!("SKIPPED: `lmp` (LAMMPS) is not on PATH; apt-get install lammps");
        return;
    }
    for (spec, set) in [
        ("mobius", vec!["m=4", "a=2pi"]),
        ("mobius", vec!["m=8", "a=4pi", "k=1e-5"]),
        ("mobius", vec!["m=6", "a=2pi", "start=twisted-annulus"]),
    ] {
        let export = export_of(spec, &set);
        let (es, eb) = latcon_energies(&export);
        assert!(es > 0.0 && eb > 0.0, "{set:?}: a start with both energies");
        let (ls, lb) = lammps_energies(&export);
        assert!(
            relative(ls, es) < 1e-10,
            "{set:?}: ebond {ls} vs latcon {es}"
        );
        assert!(
            relative(lb, eb) < 1e-10,
            "{set:?}: eangle {lb} vs latcon {eb}"
        );
    }
}

/// The same comparison catches a wrong export: `K = k_l` instead of
/// `k_l/2` (LAMMPS's harmonic bond has no ½) doubles `ebond`; listing a
/// triplet's end first instead of its centre (LAMMPS's atom 2 is the
/// vertex) measures the angle at the wrong atom.
#[test]
fn the_comparison_fails_for_wrong_exports() {
    if !lmp_available() {
        eprintln!("SKIPPED: `lmp` (LAMMPS) is not on PATH; apt-get install lammps");
        return;
    }
    let export = export_of("mobius", &["m=4", "a=2pi"]);
    let (es, eb) = latcon_energies(&export);
    let mut no_half = export.clone();
    no_half.spring_stiffness *= 2.0;
    let (ls, _) = lammps_energies(&no_half);
    assert!(
        relative(ls, es) > 0.5,
        "spring constant not halved: ebond {ls} vs {es}"
    );
    let mut wrong_centre = export.clone();
    for t in &mut wrong_centre.angles {
        *t = [t[1], t[0], t[2]];
    }
    let (_, lb) = lammps_energies(&wrong_centre);
    assert!(
        relative(lb, eb) > 1e-3,
        "centre atom misplaced: eangle {lb} vs {eb}"
    );
}

#[test]
fn only_the_paper_lattice_is_exported() {
    for (set, key) in [
        (vec!["model=continuum"], "model.kind"),
        (vec!["lattice_bending=dihedral"], "model.lattice_bending"),
    ] {
        let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
        let (scene, _) = scene::load("mobius", &set).unwrap();
        let e = lammps_export(&scene).unwrap_err();
        assert!(e.starts_with(key), "{set:?}: {e}");
    }
}

#[test]
fn export_cli_writes_the_files_or_exits_2_writing_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_latcon"))
            .args(args)
            .output()
            .unwrap()
    };
    let out = dir.path().join("lmp");
    let o = run(&[
        "export",
        "lammps",
        "mobius",
        "--set",
        "m=4",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    // the acceptance names: `cd D && lmp -in in.mobius`
    for f in ["mobius.data", "in.mobius", "in.mobius.cg"] {
        assert!(out.join(f).is_file(), "{f} written");
    }
    let bad = dir.path().join("bad");
    for args in [
        vec!["export", "lammps", "mobius", "--set", "model=continuum"],
        vec!["export", "lammps", "mobius", "--set", "k=-1"],
        vec!["export", "lammps", "no-such-scene"],
    ] {
        let mut a = args.clone();
        a.extend(["--out", bad.to_str().unwrap()]);
        let o = run(&a);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(!bad.exists(), "{args:?}: nothing written");
    }
}

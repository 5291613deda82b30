//! End-to-end tests of `latcon run SCENE --modes N`: the acceptance run,
//! the manual's saddle scene, and bad `--modes` values.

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

fn read_json(path: std::path::PathBuf) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap()
}

/// The acceptance run: 12 modes of the built-in Möbius band.
/// Catches: undeflated rigid modes (≠ 6 rigid), residuals above
/// 1e-8·max|H_ii|, a missing soft mode, missing `.vtu` fields.
#[test]
fn mobius_with_12_modes() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("D");
    let o = latcon(&[
        "run",
        "mobius",
        "--modes",
        "12",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let file = read_json(out.join("mobius.modes.json"));
    let modes = &file["modes"];
    let scale = modes["hessian_scale"].as_f64().unwrap();
    let list = modes["modes"].as_array().unwrap();
    assert_eq!(list.len(), 12);
    for m in list {
        assert!(m["residual"].as_f64().unwrap() <= 1e-8 * scale, "{m}");
    }
    assert_eq!(modes["morse_index"]["count"], 0);
    assert_eq!(modes["morse_index"]["method"], "ldlt-inertia");
    assert_eq!(modes["counts"]["rigid"], 6);
    assert!(
        modes["counts"]["soft"].as_u64().unwrap() >= 1,
        "{}",
        modes["counts"]
    );
    let summary = read_json(out.join("mobius.json"));
    assert_eq!(
        summary["measurements"]["stability"]["morse_index"]["count"],
        0
    );
    let vtu = std::fs::read_to_string(out.join("mobius.vtu")).unwrap();
    for i in 1..=12 {
        assert!(vtu.contains(&format!("Name=\"mode_{i}\"")), "mode_{i}");
    }
}

/// The manual's saddle scene: a flat strip of springs only, every spring
/// compressed by 1/0.99 − 1. Expected Morse index = the vertex count
/// (derived in the docs/: V − 1 out-of-plane modes of −ε'L plus the
/// in-plane rotation). Catches: an index counted after deflating the
/// rigid span (V − 3), the wrong sign of the spring's geometric stiffness
/// (index 1), a shift of the wrong sign (no factorisation: exit 1).
#[test]
fn the_compressed_strip_is_a_saddle_of_index_v() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("S");
    let o = latcon(&[
        "run",
        "mobius",
        "--set",
        "name=strip-compressed",
        "--set",
        "mesh.kind=strip",
        "--set",
        "m=4",
        "--set",
        "a=2",
        "--set",
        "start=flat",
        "--set",
        "scale=0.99",
        "--set",
        "terms=springs-only",
        "--set",
        "method=none",
        "--modes",
        "6",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let summary = read_json(out.join("strip-compressed.json"));
    let vertices = summary["mesh"]["vertices"].as_u64().unwrap();
    assert_eq!(vertices, 35);
    let modes = &read_json(out.join("strip-compressed.modes.json"))["modes"];
    assert_eq!(modes["morse_index"]["count"].as_u64(), Some(vertices));
    assert_eq!(modes["counts"]["unstable"], 6);
    let stability = &summary["measurements"]["stability"];
    assert_eq!(stability["stable"], false);
    assert_eq!(stability["morse_index"]["count"].as_u64(), Some(vertices));
}

/// Bad `--modes`: exit 2, the flag and the allowed range named, nothing
/// written.
#[test]
fn bad_modes_values_exit_2_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("untouched");
    let o = out.to_str().unwrap();
    for (value, mention) in [
        ("0", "1 ..="),
        ("-3", "1 ..="),
        ("twelve", "whole number"),
        ("1.5", "whole number"),
        ("1189", "1 ..= 1188"),
    ] {
        let r = latcon(&["run", "mobius", "--modes", value, "--out", o]);
        let stderr = text(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{value}: {stderr}");
        assert!(stderr.contains("--modes"), "{value}: {stderr}");
        assert!(stderr.contains(mention), "{value}: {stderr}");
        assert!(!out.exists(), "--modes {value} wrote {o}");
    }
}

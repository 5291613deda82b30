//! Helpers the `sweep` test binary shares: running `latcon`, the quick
//! sweep, summary counts, directory snapshots, case files, results.json,
//! and the checks for temp files and timing keys.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::SystemTime;

use serde_json::Value;

pub fn latcon(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_latcon"))
        .args(args)
        .output()
        .expect("run latcon")
}

pub fn text(o: &[u8]) -> String {
    String::from_utf8_lossy(o).into_owned()
}

/// Runs `latcon sweep mobius --grid quick --quiet --out DIR EXTRA…` and
/// returns the output, asserting the exit code.
pub fn sweep(dir: &Path, extra: &[&str], code: i32) -> Output {
    let mut args = vec![
        "sweep",
        "mobius",
        "--grid",
        "quick",
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = latcon(&args);
    assert_eq!(
        o.status.code(),
        Some(code),
        "{args:?}\nstdout: {}\nstderr: {}",
        text(&o.stdout),
        text(&o.stderr)
    );
    o
}

/// `(ran, skipped)` from the summary line.
pub fn counts(o: &Output) -> (usize, usize) {
    let s = text(&o.stdout);
    let line = s
        .lines()
        .find(|l| l.starts_with("sweep "))
        .unwrap_or_else(|| panic!("no summary line: {s}"));
    let num_before = |word: &str| -> usize {
        let head = &line[..line.find(word).unwrap_or_else(|| panic!("{word}: {line}"))];
        head.split_whitespace().last().unwrap().parse().unwrap()
    };
    (num_before(" ran"), num_before(" skipped"))
}

/// Every file under `dir`, relative path → (mtime, bytes).
pub fn snapshot(dir: &Path) -> BTreeMap<PathBuf, (SystemTime, Vec<u8>)> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let e = e.unwrap();
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let m = e.metadata().unwrap().modified().unwrap();
                out.insert(
                    p.strip_prefix(dir).unwrap().to_path_buf(),
                    (m, std::fs::read(&p).unwrap()),
                );
            }
        }
    }
    out
}

pub fn case_files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir.join("cases"))
        .map(|r| {
            r.map(|e| e.unwrap().file_name().into_string().unwrap())
                .filter(|n| n.ends_with(".json") && !n.starts_with('.'))
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

pub fn read_json(p: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display())))
        .unwrap()
}

pub fn results(dir: &Path) -> Vec<u8> {
    std::fs::read(dir.join("results.json")).unwrap()
}

/// No temp files of the atomic writer anywhere under `dir`.
pub fn assert_no_temp_files(dir: &Path) {
    for p in snapshot(dir).keys() {
        let name = p.file_name().unwrap().to_string_lossy();
        assert!(
            !name.starts_with('.') && !name.contains(".tmp."),
            "{}",
            p.display()
        );
    }
}

/// Whether any object key under `v` is a timing field.
pub fn has_timing_key(v: &Value) -> bool {
    match v {
        Value::Object(m) => m
            .iter()
            .any(|(k, v)| k == "wall_time" || k == "time" || k == "timing" || has_timing_key(v)),
        Value::Array(a) => a.iter().any(has_timing_key),
        _ => false,
    }
}

pub const QUICK_IDS: usize = 12; // 3 k × 2 a × 2 starts at m = 4

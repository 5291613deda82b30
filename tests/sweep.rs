//! End-to-end tests of `latcon sweep` and `latcon merge` on the `quick`
//! grid (Möbius bands with m = 4, k ∈ {1e-3, 1e-2, 1e-1}, a ∈ {π, 2π}):
//! every case file and results.json written, reruns skip everything and
//! touch nothing, resume after a shard or a SIGKILL gives the same
//! results.json as an uninterrupted run, shards merge to the unsharded
//! result, bad input exits 2, recorded errors are not retried unless asked,
//! and continuation chains resume from their saved states.
//!
//! "Same results.json" is byte equality: results.json holds no timing.
//!
//! Files: `sweep/common.rs` the shared helpers, `sweep/interrupt.rs` the
//! SIGKILL and Ctrl-C resume tests; this file the rest.

#[path = "sweep/common.rs"]
mod common;
#[path = "sweep/interrupt.rs"]
mod interrupt;

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use serde_json::Value;

use common::*;

#[test]
fn sweep_writes_every_case_file_and_results() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s");
    let o = sweep(&out, &["--vtk"], 0);
    assert_eq!(counts(&o), (QUICK_IDS, 0));

    let files = case_files(&out);
    assert_eq!(files.len(), QUICK_IDS, "{files:?}");
    for start in ["sadowsky", "twisted-annulus"] {
        for a in ["a1pi", "a2pi"] {
            for k in ["k1e-03", "k1e-02", "k1e-01"] {
                let id = format!("lattice_{start}_m4_{a}_{k}");
                assert!(files.contains(&format!("{id}.json")), "{id}: {files:?}");
                assert!(out.join("vtk").join(format!("{id}.vtu")).is_file(), "{id}");
            }
            // one ParaView collection per chain, its files in increasing k
            // with timestep = k (fails if unsorted, missing or misnamed)
            let pvd = std::fs::read_to_string(
                out.join("vtk").join(format!("lattice_{start}_m4_{a}.pvd")),
            )
            .unwrap();
            let listed: Vec<&str> = pvd
                .split("file=\"")
                .skip(1)
                .map(|s| s.split('"').next().unwrap())
                .collect();
            let expected: Vec<String> = ["k1e-03", "k1e-02", "k1e-01"]
                .iter()
                .map(|k| format!("lattice_{start}_m4_{a}_{k}.vtu"))
                .collect();
            assert_eq!(listed, expected, "{pvd}");
            for k in ["1e-3", "1e-2", "1e-1"] {
                assert!(pvd.contains(&format!("timestep=\"{k}\"")), "{pvd}");
            }
        }
    }
    let timings = read_json(&out.join("timings.json"));
    for f in &files {
        let c = read_json(&out.join("cases").join(f));
        let id = c["id"].as_str().unwrap();
        assert_eq!(format!("{id}.json"), *f);
        assert_eq!(c["format"], "latcon-sweep-case/3");
        assert_eq!(c["status"], "ok", "{id}");
        assert!(c["error"].is_null());
        // the overrides say what the id says, and the run used them
        let ov: Vec<&str> = c["overrides"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap())
            .collect();
        let start = if id.contains("twisted-annulus") {
            "twisted-annulus"
        } else {
            "sadowsky"
        };
        assert_eq!(ov[..3], ["model=lattice", &format!("start={start}"), "m=4"]);
        let r = &c["result"];
        assert_eq!(r["scene"]["start"]["shape"], start);
        assert_eq!(c["initial_shape"]["shape"], start);
        assert_eq!(c["initial_shape"]["kind"], "scene-start");
        assert_eq!(r["mesh"]["rows"], 4);
        let k: f64 = ov[4].strip_prefix("k=").unwrap().parse().unwrap();
        assert_eq!(r["scene"]["model"]["stretchability"].as_f64(), Some(k));
        assert_eq!(r["stop_reason"], "converged-gradient", "{id}");
        let e = &r["energies"]["lattice"];
        let (psi, s, b) = (
            e["psi"].as_f64().unwrap(),
            e["psi_s"].as_f64().unwrap(),
            e["psi_b"].as_f64().unwrap(),
        );
        assert!(psi > 0.0 && (psi - s - b).abs() <= 1e-14 * psi, "{id}");
        assert!(
            psi < r["energies_start"]["lattice"]["psi"].as_f64().unwrap(),
            "{id}"
        );
        // history kept (without times), κ/τ arrays kept
        let h = r["minimiser"]["history"].as_array().unwrap();
        assert!(h.len() >= 2 && h[0].get("time").is_none() && h[0]["energy"].is_f64());
        assert!(r["measurements"]["centreline"]["curvature"].is_array());
        assert!(r["measurements"]["centreline_counts"].is_object());
        // timings live beside: one per history entry, in timings.json too
        assert_eq!(
            c["timing"]["history_time"].as_array().unwrap().len(),
            h.len()
        );
        assert!(c["timing"]["wall_time"].as_f64().unwrap() > 0.0);
        assert_eq!(timings["cases"][id], c["timing"]);
    }

    let res = read_json(&out.join("results.json"));
    assert_eq!(res["format"], "latcon-sweep-results/2");
    assert_eq!(res["sweep"]["grid"], "quick");
    assert_eq!(res["sweep"]["total_cases"], QUICK_IDS);
    assert_eq!(res["counts"]["present"], QUICK_IDS);
    assert_eq!(res["counts"]["missing"], 0);
    assert_eq!(
        res["counts"]["by_stop_reason"]["converged-gradient"],
        QUICK_IDS
    );
    let ids: Vec<&str> = res["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["id"].as_str().unwrap())
        .collect();
    let mut sorted = ids.clone();
    sorted.sort();
    assert_eq!(ids, sorted);
    assert_eq!(ids.len(), QUICK_IDS);
    assert!(!has_timing_key(&res), "results.json must hold no timing");
    assert_no_temp_files(&out);
}

#[test]
fn rerun_skips_every_case_and_touches_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s");
    sweep(&out, &[], 0);
    let before = snapshot(&out);
    std::thread::sleep(Duration::from_millis(50));
    let t0 = Instant::now();
    let o = sweep(&out, &[], 0);
    assert_eq!(counts(&o), (0, QUICK_IDS));
    assert!(t0.elapsed() < Duration::from_secs(5), "{:?}", t0.elapsed());
    let after = snapshot(&out);
    assert_eq!(
        before.keys().collect::<Vec<_>>(),
        after.keys().collect::<Vec<_>>()
    );
    for (p, (m, bytes)) in &before {
        assert_eq!(&after[p].1, bytes, "{} changed", p.display());
        assert_eq!(after[p].0, *m, "{} was rewritten", p.display());
    }
}

#[test]
fn shard_then_whole_sweep_runs_only_the_rest_and_matches_an_uninterrupted_run() {
    let dir = tempfile::tempdir().unwrap();
    let resumed = dir.path().join("resumed");
    let o = sweep(&resumed, &["--shard", "1/2"], 0);
    assert_eq!(counts(&o), (QUICK_IDS / 2, 0));
    assert!(
        !resumed.join("results.json").exists(),
        "a shard writes no results.json"
    );
    // shard 1/2 holds the even case indices
    let first = case_files(&resumed);
    assert_eq!(first.len(), QUICK_IDS / 2);
    for f in &first {
        let c = read_json(&resumed.join("cases").join(f));
        assert_eq!(c["index"].as_u64().unwrap() % 2, 0, "{f}");
    }
    let shard_files = snapshot(&resumed);

    let o = sweep(&resumed, &[], 0);
    assert_eq!(counts(&o), (QUICK_IDS / 2, QUICK_IDS / 2));
    let after = snapshot(&resumed);
    for (p, v) in &shard_files {
        assert_eq!(&after[p], v, "{} was rerun", p.display());
    }

    let fresh = dir.path().join("fresh");
    sweep(&fresh, &[], 0);
    assert_eq!(results(&resumed), results(&fresh));
    assert_eq!(case_files(&resumed), case_files(&fresh));
}

#[test]
fn shards_merge_to_the_unsharded_results() {
    let dir = tempfile::tempdir().unwrap();
    let whole = dir.path().join("whole");
    sweep(&whole, &[], 0);
    let shards: Vec<PathBuf> = (1..=3)
        .map(|i| dir.path().join(format!("shard{i}")))
        .collect();
    let mut total = 0;
    for (i, d) in shards.iter().enumerate() {
        let spec = format!("{}/3", i + 1);
        let o = sweep(d, &["--shard", &spec], 0);
        total += counts(&o).0;
    }
    assert_eq!(total, QUICK_IDS, "the shards cover every case once");

    let merged = dir.path().join("merged");
    let s: Vec<&str> = shards.iter().map(|d| d.to_str().unwrap()).collect();
    let mut args = vec!["merge"];
    args.extend(&s);
    args.extend(["--out", merged.to_str().unwrap()]);
    let o = latcon(&args);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert_eq!(results(&merged), results(&whole));
    assert_eq!(case_files(&merged), case_files(&whole));
    assert!(merged.join("timings.json").is_file());

    // overlapping inputs: identical cases (timings aside) are de-duplicated
    let again = dir.path().join("again");
    let o = latcon(&[
        "merge",
        s[0],
        whole.to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(
        text(&o.stdout).contains("duplicates dropped"),
        "{}",
        text(&o.stdout)
    );
    assert_eq!(results(&again), results(&whole));

    // an incomplete merge still writes, says what is missing, exits 1
    let part = dir.path().join("part");
    let o = latcon(&["merge", s[0], s[1], "--out", part.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let missing = read_json(&part.join("results.json"))["counts"]["missing"]
        .as_u64()
        .unwrap();
    assert_eq!(missing as usize, case_files(&shards[2]).len());
    assert!(text(&o.stdout).contains("missing"), "{}", text(&o.stdout));

    // a case that differs (not only in timing) between inputs is an error
    let f = &case_files(&shards[0])[0];
    let p = shards[0].join("cases").join(f);
    let mut c = read_json(&p);
    c["result"]["iterations"] = Value::from(999_999);
    std::fs::write(&p, serde_json::to_vec(&c).unwrap()).unwrap();
    let o = latcon(&[
        "merge",
        s[0],
        whole.to_str().unwrap(),
        "--out",
        dir.path().join("conflict").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let e = text(&o.stderr);
    assert!(
        e.contains("differs") && e.contains("/result/iterations"),
        "{e}"
    );
}

#[test]
fn bad_input_exits_2_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("untouched");
    let o_str = out.to_str().unwrap();
    for shard in ["0/3", "4/3", "x", "1/0", "2"] {
        let o = latcon(&[
            "sweep", "mobius", "--grid", "quick", "--shard", shard, "--out", o_str,
        ]);
        assert_eq!(o.status.code(), Some(2), "--shard {shard}");
        assert!(text(&o.stderr).contains("1 ≤ i ≤ n"), "{}", text(&o.stderr));
    }
    let o = latcon(&["sweep", "mobius", "--set", "k=1", "--out", o_str]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("every case"),
        "{}",
        text(&o.stderr)
    );
    let o = latcon(&["sweep", "mobius", "--starts", "flat", "--out", o_str]);
    assert_eq!(o.status.code(), Some(2));
    let o = latcon(&["sweep", "no-such-scene", "--out", o_str]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!out.exists());

    // merging two different sweeps, or sweeping into another sweep's
    // directory, is bad input
    let a = dir.path().join("a");
    let b = dir.path().join("b");
    sweep(&a, &["--starts", "sadowsky", "--shard", "1/4"], 0);
    sweep(&b, &["--shard", "1/4"], 0);
    let merged = dir.path().join("merged");
    let o = latcon(&[
        "merge",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("different sweeps"),
        "{}",
        text(&o.stderr)
    );
    assert!(!merged.exists());
    let before = snapshot(&b);
    let o = sweep(&b, &["--starts", "sadowsky"], 2);
    assert!(
        text(&o.stderr).contains("another sweep"),
        "{}",
        text(&o.stderr)
    );
    assert_eq!(snapshot(&b), before);
    let o = latcon(&[
        "merge",
        out.to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
}

/// Catches a sweep directory of the old case-file format being misread,
/// or silently re-run over: the sweep refuses it (exit 2), names the file
/// and says to re-run, and touches nothing.
#[test]
fn an_old_format_sweep_directory_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s");
    sweep(&out, &["--shard", "1/12"], 0);
    let f = &case_files(&out)[0];
    let p = out.join("cases").join(f);
    // what a case file of format 1 looked like: no typed axes
    let mut c = read_json(&p);
    c["format"] = Value::from("latcon-sweep-case/1");
    c.as_object_mut().unwrap().remove("axes");
    std::fs::write(&p, serde_json::to_vec(&c).unwrap()).unwrap();
    let before = snapshot(&out);
    let o = sweep(&out, &[], 2);
    let e = text(&o.stderr);
    assert!(e.contains(p.to_str().unwrap()), "{e}");
    assert!(
        e.contains("latcon-sweep-case/1") && e.contains("re-run"),
        "{e}"
    );
    assert_eq!(snapshot(&out), before);
    // merging it is refused too, naming the file
    let o = latcon(&[
        "merge",
        out.to_str().unwrap(),
        "--out",
        dir.path().join("merged").to_str().unwrap(),
    ]);
    assert_ne!(o.status.code(), Some(0));
    let e = text(&o.stderr);
    assert!(
        e.contains(p.to_str().unwrap()) && e.contains("re-run"),
        "{e}"
    );
}

#[test]
fn failed_cases_are_recorded_and_rerun_only_with_retry_failed() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s");
    // a bend radius beyond r_max passes validation but fails in the run
    // for the Sadowsky-type start; the twisted annulus ignores it
    let bad = ["--set", "start.bend_radius=100"];
    let o = sweep(&out, &bad, 1);
    assert_eq!(counts(&o), (QUICK_IDS, 0));
    let res = read_json(&out.join("results.json"));
    assert_eq!(res["counts"]["error"], QUICK_IDS / 2);
    assert_eq!(res["counts"]["ok"], QUICK_IDS / 2);
    for c in res["cases"].as_array().unwrap() {
        let sadowsky = c["id"].as_str().unwrap().contains("_sadowsky_");
        assert_eq!(c["status"], if sadowsky { "error" } else { "ok" });
        if sadowsky {
            assert!(c["error"].as_str().unwrap().contains("r_max"), "{c}");
            assert!(c["result"].is_null());
        }
    }
    let o = sweep(&out, &bad, 1);
    assert_eq!(counts(&o), (0, QUICK_IDS));
    assert!(text(&o.stdout).contains("--retry-failed"));
    let mut retry = bad.to_vec();
    retry.push("--retry-failed");
    let o = sweep(&out, &retry, 1);
    assert_eq!(counts(&o), (QUICK_IDS / 2, QUICK_IDS / 2));

    // in a continuation chain, the cases after a failed one record why
    // they did not run
    let chain = dir.path().join("chain");
    let args = ["--continuation", "--starts", "sadowsky", bad[0], bad[1]];
    sweep(&chain, &args, 1);
    let res = read_json(&chain.join("results.json"));
    assert_eq!(res["counts"]["error"], 6);
    let c = res["cases"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["id"] == "lattice_sadowsky_m4_a1pi_k1e-02")
        .unwrap();
    let e = c["error"].as_str().unwrap();
    assert!(
        e.contains("continuation from lattice_sadowsky_m4_a1pi_k1e-03"),
        "{e}"
    );
    let o = sweep(&chain, &args, 1);
    assert_eq!(counts(&o), (0, 6));
}

#[test]
fn continuation_chains_start_from_the_previous_shape_and_resume() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("c");
    let args = ["--continuation", "--starts", "sadowsky"];
    let o = sweep(&out, &args, 0);
    assert_eq!(counts(&o), (6, 0));
    let res = read_json(&out.join("results.json"));
    assert_eq!(res["sweep"]["continuation"], true);
    let by_id: BTreeMap<String, Value> = res["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| (c["id"].as_str().unwrap().to_string(), c.clone()))
        .collect();
    for a in ["a1pi", "a2pi"] {
        let id = |k: &str| format!("lattice_sadowsky_m4_{a}_{k}");
        let c = &by_id[&id("k1e-03")];
        assert_eq!(c["initial_shape"]["kind"], "scene-start");
        for (k, prev) in [("k1e-02", "k1e-03"), ("k1e-01", "k1e-02")] {
            let c = &by_id[&id(k)];
            assert_eq!(c["initial_shape"]["kind"], "continuation", "{}", id(k));
            assert_eq!(c["initial_shape"]["from"], id(prev));
            assert_eq!(c["result"]["start"]["shape"], "continuation");
            assert_eq!(c["result"]["stop_reason"], "converged-gradient");
            assert!(out.join("states").join(format!("{}.f64", id(k))).is_file());
        }
    }
    let full = results(&out);

    // lose the last case of a chain: only it runs, from the saved state
    let last = "lattice_sadowsky_m4_a2pi_k1e-01";
    std::fs::remove_file(out.join("cases").join(format!("{last}.json"))).unwrap();
    let o = sweep(&out, &args, 0);
    assert_eq!(counts(&o), (1, 5));
    assert_eq!(results(&out), full);

    // lose it and its predecessor's state: the predecessor reruns first
    std::fs::remove_file(out.join("cases").join(format!("{last}.json"))).unwrap();
    std::fs::remove_file(
        out.join("states")
            .join("lattice_sadowsky_m4_a2pi_k1e-02.f64"),
    )
    .unwrap();
    let o = sweep(&out, &args, 0);
    assert_eq!(counts(&o), (2, 4));
    assert_eq!(results(&out), full);

    // shards split whole chains
    let shard = dir.path().join("shard");
    let o = sweep(
        &shard,
        &["--continuation", "--starts", "sadowsky", "--shard", "2/2"],
        0,
    );
    assert_eq!(counts(&o), (3, 0));
    let names = case_files(&shard);
    assert!(names.iter().all(|n| n.contains("_a2pi_")), "{names:?}");
}

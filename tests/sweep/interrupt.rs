//! Stopping a running sweep and resuming it: a SIGKILL and a Ctrl-C
//! (SIGINT) part-way through a slow quick sweep, then a rerun that runs
//! exactly the rest and gives the results.json of an uninterrupted run.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::common::*;

/// A configuration that takes a few seconds: one case at a time, each a
/// fixed 20000 FIRE iterations.
const SLOW: &[&str] = &[
    "--jobs",
    "1",
    "--set",
    "method=fire",
    "--set",
    "gtol=0",
    "--set",
    "max_iterations=20000",
    "--set",
    "output.history=false",
];

/// Starts the `SLOW` quick sweep into `out` in the background and returns
/// once its first case is recorded (the sweep still running).
fn slow_sweep_with_one_case_done(out: &Path) -> std::process::Child {
    let mut args = vec![
        "sweep",
        "mobius",
        "--grid",
        "quick",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(SLOW);
    let mut child = Command::new(env!("CARGO_BIN_EXE_latcon"))
        .args(&args)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while case_files(out).is_empty() {
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "no case finished in 2 minutes"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "the sweep ended before it could be stopped"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    child
}

/// Reruns the stopped sweep in `out` (`done` cases recorded): it runs
/// exactly the rest, and results.json equals an uninterrupted run's.
fn resume_matches_an_uninterrupted_run(dir: &Path, out: &Path, done: usize) {
    assert!(
        (1..QUICK_IDS).contains(&done),
        "stopped mid-way: {done} of {QUICK_IDS} recorded"
    );
    assert!(!out.join("results.json").exists());
    let o = sweep(out, SLOW, 0);
    assert_eq!(counts(&o), (QUICK_IDS - done, done));
    assert_no_temp_files(out);
    let fresh = dir.join("fresh");
    sweep(&fresh, SLOW, 0);
    assert_eq!(results(out), results(&fresh));
    let r = read_json(&out.join("results.json"));
    assert_eq!(r["counts"]["by_stop_reason"]["max-iterations"], QUICK_IDS);
}

#[test]
fn killed_sweep_resumes_to_the_results_of_an_uninterrupted_run() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("killed");
    let mut child = slow_sweep_with_one_case_done(&out);
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let done = case_files(&out).len();
    resume_matches_an_uninterrupted_run(dir.path(), &out, done);
}

#[test]
fn ctrl_c_records_no_stopped_case_and_the_rerun_completes_it() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("interrupted");
    let child = slow_sweep_with_one_case_done(&out);
    // SIGINT, as Ctrl-C: the running case stops at its next accepted point
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{}", text(&o.stdout));
    assert!(
        text(&o.stdout).contains("interrupted"),
        "{}",
        text(&o.stdout)
    );
    // every recorded case ran to its end (none is a stopped run)
    for id in case_files(&out) {
        let c = read_json(&out.join("cases").join(&id));
        assert_eq!(c["result"]["stop_reason"], "max-iterations", "{id}");
    }
    resume_matches_an_uninterrupted_run(dir.path(), &out, case_files(&out).len());
}

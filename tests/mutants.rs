//! Can the report's checks fail? `latcon report --quick --mutants` reruns
//! the whole quick report under every deliberately wrong model
//! (`latcon_scene::mutant`) and this test asserts what that must show:
//!
//! * every check of the summary has an entry under `data.mutants`, with
//!   its verdict under the true model (`none`) and under each mutant;
//! * every check that holds under the true model fails under at least one
//!   mutant (otherwise it is an identity and must not be a check);
//! * no declared identity is among the counted checks;
//! * every physics mutant is caught by at least one check (no blind
//!   spot), but those defined before their first run
//!   (`Mutant::DEFINED_BEFORE_RUN`), whose catches are measured, not
//!   required (measurement mutants: reported, not required);
//! * the claims section states the Ψ/k identity and the rules table, and
//!   `mobius.psi-decreases-with-k` is not a claim.
//!
//! It runs the binary, as a user would. (A mutant is a value passed to
//! where models are built, `latcon_scene::mutant`: nothing of it
//! outlives the run it was given to.)

use std::collections::BTreeSet;
use std::process::Command;

#[test]
fn every_counted_check_fails_under_some_mutant() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("report");
    let o = Command::new(env!("CARGO_BIN_EXE_latcon"))
        .args(["report", "--quick", "--mutants", "--quiet", "--out"])
        .arg(&out)
        .output()
        .expect("run latcon");
    let stdout = String::from_utf8_lossy(&o.stdout);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{stdout}\n{stderr}");
    let results: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("results.json")).unwrap()).unwrap();
    let table = &results["data"]["mutants"];
    let detail = &results["data"]["mutants_detail"];
    let mutants: Vec<String> = detail["mutants"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["name"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(mutants.len(), latcon_scene::mutant::Mutant::ALL.len());

    // the counted checks: neither derived nor informational
    let ids: Vec<String> = results["summary"]["rows"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| r["check"]["standing"]["kind"] == "counted")
        .map(|r| r["check"]["id"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(
        ids.len() as u64,
        results["summary"]["checks"].as_u64().unwrap()
    );
    assert!(ids.len() > 40, "{} checks", ids.len());
    let physics: Vec<String> = detail["mutants"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|m| m["target"] != "measurement")
        .map(|m| m["name"].as_str().unwrap().to_string())
        .collect();
    let doc = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/mutants.md"
    ))
    .unwrap();
    let mut not_caught = Vec::new();
    for id in &ids {
        let row = &table[id.as_str()];
        assert!(row.is_object(), "no mutant entry for {id}");
        for m in &mutants {
            assert!(row[m.as_str()].is_string(), "{id}: no verdict under {m}");
        }
        let truth = row["none"].as_str().unwrap();
        if truth == "holds" && !physics.iter().any(|m| row[m.as_str()] == "fails") {
            not_caught.push(id.clone());
        }
    }
    // what no physics mutant makes fail, as docs/mutants.md states it (a
    // paper claim caught only by a measurement mutant is listed there, not
    // hidden); anything else not caught is an identity, not a check
    let doc_not_caught = doc_list(&doc, "Not caught by any physics mutant:");
    assert_eq!(
        not_caught, doc_not_caught,
        "counted checks that hold under the true model and under every physics mutant, against docs/mutants.md"
    );

    // item 1 of issue 25: every counted check has a deviation under every
    // model, and no two counted checks measure the same number (their
    // deviations agree to 1e-6 relative, or both are below 1e-10, under
    // the true model and every mutant)
    let rows = detail["rows"].as_array().unwrap();
    let fingerprint = |id: &str| {
        let r = rows.iter().find(|r| r["id"] == id).unwrap();
        assert_eq!(r["counted"], true, "{id}");
        let d = r["deviations"].as_object().unwrap();
        assert_eq!(d.len(), mutants.len() + 1, "{id}: deviations {d:?}");
        d.clone()
    };
    let same = |a: &serde_json::Value, b: &serde_json::Value| match (a.as_f64(), b.as_f64()) {
        (None, None) => true,
        (Some(a), Some(b)) => {
            (a.abs() <= 1e-10 && b.abs() <= 1e-10) || (a - b).abs() <= 1e-6 * a.abs().max(b.abs())
        }
        _ => false,
    };
    let prints: Vec<(&String, serde_json::Map<String, serde_json::Value>)> =
        ids.iter().map(|id| (id, fingerprint(id))).collect();
    let mut restated = Vec::new();
    for (i, (a, fa)) in prints.iter().enumerate() {
        if fa["none"].is_null() {
            continue; // no number: a claim stated in text
        }
        for (b, fb) in &prints[i + 1..] {
            if fa.keys().all(|k| same(&fa[k], &fb[k])) {
                restated.push(format!("{a} = {b}"));
            }
        }
    }
    assert!(
        restated.is_empty(),
        "counted checks that measure the same number (make one a derived row): {restated:?}"
    );

    let counted: BTreeSet<&str> = ids.iter().map(String::as_str).collect();
    for i in detail["identities"].as_array().unwrap() {
        for id in i["ids"].as_array().unwrap() {
            let id = id.as_str().unwrap();
            assert!(!counted.contains(id), "identity {id} is counted as a check");
        }
    }
    // the mutants the checks were built with in view must each be caught;
    // the physics mutants written down before their first run
    // (docs/mutants.md) are measured, not required: whatever the report
    // shows for them is its finding
    let defined_before_run: Vec<&str> = latcon_scene::mutant::Mutant::DEFINED_BEFORE_RUN
        .iter()
        .map(|m| m.name())
        .collect();
    // (measurement mutants are in their own table, not counted toward
    // "every check can fail", issue 25 item 3: whether a check reads the
    // measurement is reported, not required — at --quick the claims that
    // read the study's series order are inconclusive at that resolution)
    for m in detail["mutants"].as_array().unwrap() {
        let name = m["name"].as_str().unwrap();
        if defined_before_run.contains(&name) || m["target"] == "measurement" {
            continue;
        }
        assert!(
            !m["caught_by"].as_array().unwrap().is_empty(),
            "mutant {name} is caught by no check"
        );
    }

    // docs/mutants.md's measured table states these counts: each row
    // `| \`name\` | N ...` against this run's catches
    let measured = &doc[doc.find("## Measured").expect("a measured section")..];
    for m in detail["mutants"].as_array().unwrap() {
        let name = m["name"].as_str().unwrap();
        let row = format!("| `{name}` | ");
        let line = measured
            .lines()
            .find(|l| l.starts_with(&row))
            .unwrap_or_else(|| panic!("docs/mutants.md: no measured row for {name}"));
        let n: usize = line[row.len()..]
            .split(|c: char| !c.is_ascii_digit())
            .next()
            .and_then(|d| d.parse().ok())
            .unwrap_or_else(|| panic!("docs/mutants.md: no count in {line}"));
        assert_eq!(
            n,
            m["caught_by"].as_array().unwrap().len(),
            "docs/mutants.md's count for {name}"
        );
    }

    // each mutant's whole report is kept, and says which model it is
    for m in &mutants {
        let r: serde_json::Value = serde_json::from_slice(
            &std::fs::read(out.join("mutants").join(m).join("results.json")).unwrap(),
        )
        .unwrap();
        assert_eq!(r["mutant"], m.as_str());
    }
    assert!(results["mutant"].is_null());

    // the claims: the identity is stated, the rules are declared
    assert!(!counted.contains("mobius.psi-decreases-with-k"));
    assert!(counted.contains("mobius.minimality-across-k"));
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        md.contains("Not a claim but an identity"),
        "no identity text"
    );
    assert!(md.contains("after the results were seen"), "no rules table");
    assert!(md.contains("Can these checks fail?"));
}

/// The backquoted ids on the line of `doc`'s measured section that starts
/// with `label` (none: an empty list).
fn doc_list(doc: &str, label: &str) -> Vec<String> {
    let measured = &doc[doc.find("## Measured").expect("a measured section")..];
    let line = measured
        .lines()
        .find(|l| l.starts_with(label))
        .unwrap_or_else(|| panic!("docs/mutants.md: no line `{label}`"));
    line.split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect()
}

//! End-to-end test of `latcon report --quick`: the files, the checks in
//! results.json, and the measured numbers against their tolerances.

use std::process::Command;

#[test]
fn quick_report_writes_every_file_and_its_numbers_hold() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("report");
    // a renamed copy of the binary (an installed `latcon-0.2`, say): the
    // scaling series below must still run (it once required the file to
    // be called `latcon`, and a renamed report silently had no series)
    let exe = dir.path().join("latcon-renamed");
    std::fs::copy(env!("CARGO_BIN_EXE_latcon"), &exe).unwrap();
    let o = Command::new(&exe)
        .args([
            "report",
            "--quick",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    for f in ["index.html", "report.md", "results.json"] {
        assert!(out.join(f).is_file(), "missing {f}");
    }
    let charts: Vec<_> = std::fs::read_dir(out.join("charts")).unwrap().collect();
    assert!(charts.len() >= 6, "{} charts", charts.len());
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(html.contains("<svg") && !html.contains("http://") && !html.contains("https://"));
    assert!(out.join("scenes/mobius/mobius.vtu").is_file());

    let results: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("results.json")).unwrap()).unwrap();
    // every check has an id, a verdict and a pass flag; none fails
    let rows = results["summary"]["rows"].as_array().unwrap();
    assert!(rows.len() > 20);
    for section in ["moduli", "helix", "dilatation"] {
        assert!(
            rows.iter().any(|r| r["section_id"] == section),
            "no {section} checks"
        );
    }
    // no check of the suite fails; the Möbius study's rows are the paper's
    // claims, whose verdicts (some fail) are findings, listed as errata
    for r in rows {
        let c = &r["check"];
        assert!(c["pass"].is_boolean() && c["verdict"].is_string(), "{c}");
        if r["section_id"] != "mobius-claims" {
            assert_ne!(c["verdict"], "fails", "a check fails: {c}");
        }
    }
    let claims = rows
        .iter()
        .filter(|r| r["section_id"] == "mobius-claims")
        .count();
    assert_eq!(
        claims, 13,
        "the Möbius claims table, mobius.metastable (C14) included"
    );
    assert!(results["summary"]["errata"].as_u64().unwrap() >= 3);

    // the scaling series ran as child `latcon run`s: both quick points
    // measured, with times and their own peak memory
    let scaling = &results["data"]["mobius_study"]["scaling"];
    let points = scaling["points"].as_array().unwrap();
    assert_eq!(points.len(), 2, "{scaling}");
    for p in points {
        assert!(p["failure"].is_null(), "{p}");
        assert!(p["steady"].as_f64().unwrap() > 0.0, "{p}");
        assert!(p["first"].as_f64().unwrap() > 0.0, "{p}");
        assert!(p["bytes_per_vertex"].as_f64().unwrap() > 0.0, "{p}");
    }
    assert!(scaling["steady_fit"]["exponent"]
        .as_f64()
        .unwrap()
        .is_finite());
    assert!(out.join("charts/mobius-scaling-time.svg").is_file());

    // the moduli, measured: μ = 3√3kθ/4 (half the SI's), μ̄ = −√3kθ/2,
    // μ_s = √3k_l/2, μ_s1 = √3k_l, λ = μ_sh = √3k_l/4
    let s3 = 3f64.sqrt();
    let data = &results["data"];
    let table = data["moduli"]["table"].as_array().unwrap();
    let get = |sym: &str| {
        table
            .iter()
            .find(|r| r["symbol"] == sym)
            .unwrap_or_else(|| panic!("{sym}"))
    };
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-6 * b.abs();
    assert!(close(
        get("μ")["measured"].as_f64().unwrap(),
        3.0 * s3 / 4.0
    ));
    assert!(close(get("μ")["ratio_to_si"].as_f64().unwrap(), 0.5));
    assert!(close(get("μ̄")["measured"].as_f64().unwrap(), -s3 / 2.0));
    assert!(close(get("μ_s")["measured"].as_f64().unwrap(), s3 / 2.0));
    assert!(close(get("μ_s1")["measured"].as_f64().unwrap(), s3));
    assert!(close(get("λ")["measured"].as_f64().unwrap(), s3 / 4.0));
    assert!(close(get("μ_sh")["measured"].as_f64().unwrap(), s3 / 4.0));
    // helix isotropy: the spread over φ falls with r0/r (order ≈ 2)
    let order = data["helix"]["spread_order"].as_f64().unwrap();
    assert!((order - 2.0).abs() < 0.05, "{order}");
    // μ̃_s(n) up to n = 112, equal to the closed forms
    let uniform = data["dilatation"]["uniform"].as_array().unwrap();
    assert_eq!(
        uniform.iter().map(|u| u["side"].as_u64().unwrap()).max(),
        Some(112)
    );
    for u in uniform {
        let (m, c) = (
            u["mu_tilde"].as_f64().unwrap(),
            u["closed_form"].as_f64().unwrap(),
        );
        assert!((m - c).abs() <= 1e-10 * c, "{u}");
    }
    let n112 = uniform
        .iter()
        .find(|u| u["side"] == 112 && u["shape"] == "triangle")
        .unwrap();
    assert!(close(
        n112["closed_form"].as_f64().unwrap(),
        s3 / 2.0 * (1.0 + 1.0 / 112.0)
    ));
}

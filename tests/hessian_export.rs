//! `latcon run … --export-hessian` (issue 13, item 3): the Matrix Market
//! files read back with sprs's reader (an implementation independent of
//! latcon's writer) equal the Hessian and gradient latcon computes at the
//! same final state, entry by entry, with the documented layout (unknown
//! `3v + d`, 1-based in the file). Fails for a writer that shifts the
//! indices, writes the wrong triangle, drops digits or exports the start
//! instead of the final state; and the gradient file's norm must equal the
//! minimiser's recorded `|∇E|`.

use std::process::Command;

use latcon_scene as scene;
use latcon_scene::run::run_scene;

#[test]
fn exported_hessian_and_gradient_read_back_equal() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("h");
    for model in ["lattice", "continuum"] {
        let set = vec!["m=4".to_string(), format!("model={model}")];
        let mut args = vec!["run", "mobius", "--quiet", "--export-hessian", "--out"];
        args.push(out.to_str().unwrap());
        for s in &set {
            args.extend(["--set", s]);
        }
        let o = Command::new(env!("CARGO_BIN_EXE_latcon"))
            .args(&args)
            .output()
            .unwrap();
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );

        let (sc, source) = scene::load("mobius", &set).unwrap();
        let outcome = run_scene(&sc, &source, false).unwrap();
        let mut g = vec![0.0; outcome.x.len()];
        let (_, h) =
            outcome
                .model
                .energy()
                .value_gradient_hessian(&outcome.x, &mut g, Default::default());

        let tri: sprs::TriMat<f64> =
            sprs::io::read_matrix_market(out.join("mobius.hessian.mtx")).unwrap();
        assert_eq!((tri.rows(), tri.cols()), (h.n, h.n));
        let read: sprs::CsMat<f64> = tri.to_csc();
        let mut checked = 0;
        for (v, (r, c)) in read.iter() {
            assert!(
                (v - h.get(r, c)).abs() <= 1e-15 * h.max_abs_diagonal(),
                "{model}: H[{r},{c}] file {v} vs latcon {}",
                h.get(r, c)
            );
            checked += 1;
        }
        // every stored entry of latcon's matrix appears (sprs expands the
        // symmetric file to both triangles)
        assert_eq!(checked, h.values.len(), "{model}: entries read");

        let text = std::fs::read_to_string(out.join("mobius.gradient.mtx")).unwrap();
        let values: Vec<f64> = text
            .lines()
            .filter(|l| !l.starts_with('%'))
            .skip(1)
            .map(|l| l.trim().parse().unwrap())
            .collect();
        assert_eq!(values, g, "{model}: gradient");
        let norm = values.iter().map(|v| v * v).sum::<f64>().sqrt();
        let recorded = outcome.minimiser.as_ref().unwrap().gradient_norm;
        assert!(
            (norm - recorded).abs() <= 1e-12 * recorded.max(1e-300),
            "{model}: |g| file {norm:e} vs minimiser {recorded:e}"
        );
    }
}

#[test]
fn export_hessian_on_a_check_scene_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x");
    let o = Command::new(env!("CARGO_BIN_EXE_latcon"))
        .args([
            "run",
            "moduli",
            "--export-hessian",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(!out.exists(), "nothing written");
}

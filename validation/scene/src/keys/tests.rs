//! Tests of the scene-key table: registry names, bad values, the
//! the manual (docs/)'s scene comments, aliases.

use super::*;

#[test]
fn pi_multiples() {
    assert_eq!(parse_float("4pi"), Some(4.0 * std::f64::consts::PI));
    assert_eq!(parse_float("pi"), Some(std::f64::consts::PI));
    assert_eq!(parse_float("2π"), Some(2.0 * std::f64::consts::PI));
    assert_eq!(parse_float("1e-3"), Some(1e-3));
    assert_eq!(parse_float("abc"), None);
}

/// Every registered variant of every registry is listed by `latcon
/// scenes --keys`, selectable from a scene, and runs there. (Their
/// derivatives and orientation invariance are tested in their crates,
/// over the same `ALL`: `latcon-fem`'s `tests/continuum/derivatives.rs`
/// and `orientation.rs`, `latcon-lattice`'s `bending` tests.)
#[test]
fn every_registered_variant_is_listed_and_selectable() {
    let listed = |path: &str| find_key(path).unwrap().allowed.text();
    let run = |scene: &str, set: &[String]| {
        let mut set = set.to_vec();
        set.extend(["m=4".to_string(), "method=none".to_string()]);
        let (sc, source) = crate::load(scene, &set).unwrap();
        let o = crate::run::run_scene(&sc, &source, false).unwrap();
        assert!(o.final_energies.total.is_finite(), "{set:?}");
        sc
    };
    for law in latcon_fem::StretchingLaw::ALL {
        assert!(listed("model.stretching").contains(law.name()));
        let sc = run("mobius-continuum", &[format!("stretching={}", law.name())]);
        assert_eq!(sc.model.stretching, Some(law));
    }
    for b in latcon_fem::BendingDiscretisation::ALL {
        assert!(listed("model.bending").contains(b.name()));
        let sc = run("mobius-continuum", &[format!("bending={}", b.name())]);
        assert_eq!(sc.model.bending, Some(b));
    }
    for b in latcon_lattice::LatticeBending::ALL {
        assert!(listed("model.lattice_bending").contains(b.name()));
        let sc = run("mobius", &[format!("lattice_bending={}", b.name())]);
        assert_eq!(sc.model.lattice_bending, b);
    }
    // "none" switches a continuum term off
    let sc = run("mobius-continuum", &["stretching=none".to_string()]);
    assert_eq!(sc.model.stretching, None);
}

/// The names listed for a key are exactly the serde names of its
/// enum's `ALL` (plus `none` where the choice is optional), so what
/// `scenes --keys` lists is what a scene accepts.
#[test]
fn listed_names_are_the_serde_names_of_all() {
    fn serde_names<T: serde::Serialize>(all: impl IntoIterator<Item = T>) -> Vec<String> {
        all.into_iter()
            .map(|v| {
                serde_json::to_value(v)
                    .unwrap()
                    .as_str()
                    .unwrap()
                    .to_string()
            })
            .collect()
    }
    let listed = |path: &str| match find_key(path).unwrap().allowed {
        Allowed::Names { names, .. } => names(),
        Allowed::Text(t) => panic!("{path} is a rule in words: {t}"),
    };
    let cases: Vec<(&str, Vec<String>)> = vec![
        ("mesh.kind", serde_names(MeshKind::ALL)),
        ("start.shape", serde_names(StartShape::ALL)),
        ("model.kind", serde_names(ModelKind::ALL)),
        ("model.terms", serde_names(LatticeTerms::ALL)),
        ("model.lattice_bending", serde_names(LatticeBending::ALL)),
        ("model.bending", serde_names(BendingDiscretisation::ALL)),
        ("model.stretching", serde_names(StretchingLaw::ALL)),
        (
            "model.gaussian_boundary",
            serde_names(GaussianBoundary::ALL),
        ),
        ("minimiser.method", serde_names(Method::ALL)),
        ("minimiser.globalisation", serde_names(Globalisation::ALL)),
        ("minimiser.linear_solver", serde_names(LinearSolver::ALL)),
    ];
    for (path, mut expected) in cases {
        if matches!(path, "model.bending" | "model.stretching") {
            expected.push("none".to_string());
        }
        if path == "minimiser.method" {
            expected.insert(0, "none".to_string());
        }
        assert_eq!(listed(path), expected, "{path}");
    }
}

/// A bad registry value, from `--set` or from a file, names the key and
/// every allowed value (exit 2 in the CLI); `none` and the serde
/// aliases still parse.
#[test]
fn bad_names_are_rejected_with_key_and_allowed_values() {
    let expect_bad = |e: SceneError, key: &str, allowed: &str| match e {
        SceneError::BadValue {
            key: k, allowed: a, ..
        } => {
            assert!(k.contains(key), "{k}");
            assert!(a.contains(allowed), "{a}");
        }
        other => panic!("{other:?}"),
    };
    let e = crate::load("mobius", &["method=bfgs".to_string()]).unwrap_err();
    expect_bad(e, "minimiser.method", "none | cg | fire | lbfgs | newton");
    let (text, _) = crate::load_text("mobius").unwrap();
    let text = text.replace("method = \"newton\"", "method = \"bfgs\"");
    assert!(text.contains("bfgs"));
    let e = crate::parse(&text, "file", &[]).unwrap_err();
    expect_bad(e, "minimiser.method", "none | cg | fire | lbfgs | newton");
    let e = crate::load("mobius-continuum", &["stretching=stvl".to_string()]).unwrap_err();
    expect_bad(e, "model.stretching", "stvk");
    let (sc, _) = crate::load("mobius", &["method=none".to_string()]).unwrap();
    assert_eq!(sc.minimiser.method, None);
    assert_eq!(sc.minimiser.method_name(), "none");
    let (sc, _) = crate::load("mobius", &["method=cg".to_string()]).unwrap();
    assert_eq!(sc.minimiser.method, Some(Method::ConjugateGradient));
    let (sc, _) = crate::load("mobius", &["terms=angular-only".to_string()]).unwrap();
    assert_eq!(sc.model.terms, LatticeTerms::BendingOnly);
}

/// The manual's scene example (docs/running.md) lists, in its comments,
/// the allowed values of `KEYS`.
#[test]
fn the_manual_scene_comments_list_the_allowed_names() {
    let readme = include_str!("../../../../docs/running.md");
    for (path, line_start) in [
        ("mesh.kind", "kind = \"mobius\""),
        ("start.shape", "shape = \"sadowsky\""),
        ("minimiser.method", "method = \"newton\""),
    ] {
        let Allowed::Names { names, .. } = find_key(path).unwrap().allowed else {
            panic!("{path}");
        };
        let line = readme
            .lines()
            .find(|l| l.starts_with(line_start))
            .unwrap_or_else(|| panic!("docs/running.md has no line `{line_start}`"));
        let comment = line.split_once('#').map(|(_, c)| c.trim()).unwrap_or("");
        assert_eq!(
            comment,
            names().join(" | "),
            "docs/running.md line `{line}`"
        );
    }
}

#[test]
fn every_alias_is_unique() {
    for (i, a) in KEYS.iter().enumerate() {
        for b in &KEYS[i + 1..] {
            assert_ne!(a.path, b.path);
            if a.alias.is_some() {
                assert_ne!(a.alias, b.alias, "{}", a.path);
            }
        }
    }
}

//! Check tests: verdicts of a comparison, the built-in check scenes against
//! the defaults, a panic inside a check, check-scene validation, the
//! observed order of a power law.

use super::registry::{all_check_keys, CheckKind, CheckSpec};
use super::scene::{
    builtin_check_scene, builtin_check_scenes, load_check_scene, parse_check_scene,
};
use super::*;

#[test]
fn compare_sets_verdicts() {
    let r = CheckResult::compare(
        "a",
        "t",
        "c",
        2.0,
        2.0 + 1e-9,
        1e-8,
        ToleranceKind::Relative,
    );
    assert!(r.pass && r.verdict == Verdict::Holds && !r.is_erratum);
    let r = CheckResult::compare("a", "t", "c", 2.0, 2.1, 1e-8, ToleranceKind::Relative);
    assert!(!r.pass && r.verdict == Verdict::Fails && r.is_failure());
    let r = CheckResult::compare("a", "t", "c", 0.0, 1e-9, 1e-8, ToleranceKind::Absolute);
    assert!(r.pass);
    let r = CheckResult::compare("a", "t", "c", 1.0, f64::NAN, 1e-8, ToleranceKind::Absolute);
    assert_eq!(r.verdict, Verdict::Inconclusive);
    // an SI value the measurement contradicts is an erratum, not a failure
    let r = CheckResult::si_value("a", "t", "c", 2.0, 1.0, 1e-6, ToleranceKind::Relative);
    assert!(r.is_erratum && !r.is_failure() && (r.ratio() - 0.5).abs() < 1e-15);
    let r = CheckResult::si_value("a", "t", "c", 2.0, 2.0, 1e-6, ToleranceKind::Relative);
    assert!(!r.is_erratum && r.pass);
    // counted results only: a derived row's hold and an informational
    // row are counted apart (they are no independent facts)
    let s = Summary::of(&[
        CheckResult::si_value("a", "t", "c", 2.0, 1.0, 1e-6, ToleranceKind::Relative),
        CheckResult::compare("b", "t", "c", 1.0, 1.0, 1e-6, ToleranceKind::Relative),
        CheckResult::informational("c", "t", "c", 0.0, 3.0),
        CheckResult::compare("d", "t", "c", 2.0, 2.0, 1e-6, ToleranceKind::Relative)
            .restating("b", "d = 2b"),
        CheckResult::compare("e", "t", "c", 1.0, f64::NAN, 1e-6, ToleranceKind::Relative),
        // restating a row this list does not have: a fact of its own here
        CheckResult::compare("f", "t", "c", 2.0, 2.0, 1e-6, ToleranceKind::Relative)
            .restating("moduli.splay", "f = 2 splay"),
        // undecided on this data, but a fact of its own
        CheckResult::undecided("g", "t", "c", 0.25, 0.5),
    ]);
    assert_eq!(
        s,
        Summary {
            holds: 2,
            failures: 0,
            errata: 1,
            inconclusive: 2,
            derived: 1,
            informational: 1,
        }
    );
}

#[test]
fn builtin_check_scenes_run_and_match_the_defaults() {
    let mut kinds = Vec::new();
    for b in builtin_check_scenes() {
        let (scene, _) = load_check_scene(b.name, &[]).unwrap();
        let check = &scene.check;
        kinds.push(check.kind());
        // the scene files state the checks' default parameters
        let sc = &scene.scene;
        match check {
            CheckSpec::Moduli(k) => {
                assert_eq!(k.params(sc, false), moduli::ModuliParams::default());
                assert_eq!(k.params(sc, true), moduli::ModuliParams::quick());
            }
            CheckSpec::Helix(k) => {
                assert_eq!(
                    helix::HelixParams::from_keys(sc, k, false),
                    helix::HelixParams::default()
                );
                assert_eq!(
                    helix::HelixParams::from_keys(sc, k, true),
                    helix::HelixParams::quick()
                );
            }
            CheckSpec::Dilatation(k) => {
                assert_eq!(
                    dilatation::DilatationParams::from_keys(sc, k, false),
                    dilatation::DilatationParams::default()
                );
                assert_eq!(
                    dilatation::DilatationParams::from_keys(sc, k, true),
                    dilatation::DilatationParams::quick()
                );
            }
            CheckSpec::Graphene(k) => {
                assert_eq!(
                    graphene::GrapheneParams::from_keys(sc, k),
                    graphene::GrapheneParams::default()
                );
            }
            CheckSpec::SoftMode(k) => {
                // the series its scene file's comment promises
                let full = soft_mode::SoftModeParams::from_keys(sc, k, false);
                assert_eq!(full.rows, [4, 6, 8, 12, 16]);
                assert_eq!(full.stretchabilities, [1e-4, 1e-3, 1e-2, 1e-1]);
                assert_eq!(full.rows_for_stretchability, 8);
                let quick = soft_mode::SoftModeParams::from_keys(sc, k, true);
                assert_eq!(quick.rows, [4, 6, 8]);
                assert_eq!(quick.stretchabilities, [1e-3, 1e-2, 1e-1]);
            }
            CheckSpec::InextensibleLimit(_) => {
                // the grid its scene file's comment promises
                let full = inextensible::LimitParams::from_scene(sc, false);
                assert_eq!(full.stretchabilities, [1e-3, 1e-4, 1e-5, 1e-6, 1e-7]);
                assert_eq!((full.rows, full.fine_rows, full.nodes), (8, 12, 48));
                assert_eq!(full.aspect_ratios.len(), 4);
                let quick = inextensible::LimitParams::from_scene(sc, true);
                assert_eq!(quick.stretchabilities, [1e-3, 1e-4, 1e-5]);
                assert_eq!((quick.rows, quick.fine_rows, quick.nodes), (4, 8, 32));
            }
        }
        let v = run_check_scene(&scene, true).unwrap();
        let s: Summary = serde_json::from_value(v["summary"].clone()).unwrap();
        assert_eq!(s.failures, 0, "{}: {s:?}", scene.scene.name);
        // the SI checks report the SI's errata; the soft mode is no SI claim
        let si_claims = !matches!(
            check.kind(),
            CheckKind::SoftMode | CheckKind::InextensibleLimit
        );
        assert_eq!(s.errata > 0, si_claims, "{}: {s:?}", scene.scene.name);
        if check.kind() == CheckKind::InextensibleLimit {
            // at the quick sizes (m = 4 → 8) the finer mesh moves the
            // smallest k's ratio away from 1: the verdict is inconclusive
            // at this resolution (verdicts.rs), and says so
            let notes = v["results"]["results"].to_string();
            assert!(
                s.holds + s.inconclusive > 0 && notes.contains("at this resolution"),
                "{s:?}: {notes}"
            );
        } else {
            assert!(s.holds > 0, "{}: {s:?}", scene.scene.name);
        }
        // every result survives a JSON round trip (no NaN → null)
        let rs: Vec<CheckResult> = serde_json::from_value(v["results"]["results"].clone()).unwrap();
        assert!(!rs.is_empty());
        assert_eq!(Summary::of(&rs), s);
    }
    assert_eq!(
        kinds,
        [
            CheckKind::Moduli,
            CheckKind::Helix,
            CheckKind::Dilatation,
            CheckKind::Graphene,
            CheckKind::SoftMode,
            CheckKind::InextensibleLimit
        ]
    );
    // a scene without [check] is no check scene
    assert!(load_check_scene("mobius", &[]).is_err());
}

#[test]
fn a_panic_inside_a_check_is_an_error() {
    // parameters scene validation refuses (2 strain magnitudes: an
    // underdetermined membrane fit, which asserts in its QR), set
    // behind the validator's back: the check panics, and
    // run_check_scene reports it instead of unwinding into `latcon run`
    // (exit 101 before)
    let (mut scene, _) = load_check_scene("moduli", &[]).unwrap();
    let CheckSpec::Moduli(keys) = &mut scene.check else {
        unreachable!("the moduli scene is a moduli check")
    };
    keys.quick.strains = Some(2);
    let e = run_check_scene(&scene, true).unwrap_err();
    assert!(e.starts_with("panic: ") && e.contains("unknowns"), "{e}");
}

#[test]
fn check_scene_validation() {
    let base = builtin_check_scene("helix").unwrap().toml;
    let bad = |set: &[&str]| {
        let o: Vec<String> = set.iter().map(|s| s.to_string()).collect();
        parse_check_scene(base, "test", &o, None)
            .unwrap_err()
            .to_string()
    };
    assert!(bad(&["angles=0"]).contains("check.angles"));
    assert!(bad(&["radii=2"]).contains("check.radii"));
    assert!(bad(&["check.max_rows=12"]).contains("check.max_rows"));
    assert!(bad(&["check.min_curvature=0.2", "check.max_curvature=0.1"]).contains("min_curvature"));
    assert!(bad(&["method=newton"]).contains("minimiser.method = none"));
    assert!(bad(&["terms=all"]).contains("bending-only"));
    assert!(bad(&["start=cylinder"]).contains("[start]"));
    assert!(bad(&["check=dilatation"]).contains("triangle or rhombus"));
    // fewer strain magnitudes than the membrane fit has unknowns
    // (moduli::MIN_STRAINS, from MEMBRANE_POWERS) is rejected, the
    // minimum itself accepted; the key table states the same minimum
    let m = builtin_check_scene("moduli").unwrap().toml;
    let below = format!("strains={}", moduli::MIN_STRAINS - 1);
    let e = parse_check_scene(m, "test", &[below], None).unwrap_err();
    assert!(e.to_string().contains("check.strains"), "{e}");
    let at = format!("strains={}", moduli::MIN_STRAINS);
    assert!(parse_check_scene(m, "test", &[at], None).is_ok());
    for (path, min) in [
        ("check.strains", moduli::MIN_STRAINS),
        ("check.quick.strains", moduli::MIN_STRAINS),
        ("check.angles", MIN_ANGLES),
        ("check.quick.angles", MIN_ANGLES),
    ] {
        let allowed = latcon_scene::keys::find_key_in(&all_check_keys(), path)
            .unwrap()
            .allowed
            .text();
        let want = format!("integer {min} ..=");
        assert!(allowed.starts_with(&want), "{path}: {allowed}");
    }
    // isotropy needs a spread: fewer angles than MIN_ANGLES are refused
    // (one angle used to pass every isotropy check with nothing compared)
    for set in ["angles=1", "angles=2", "check.quick.angles=2"] {
        assert!(bad(&[set]).contains("angles"), "{set}");
    }
    assert!(parse_check_scene(base, "test", &["angles=3".into()], None).is_ok());
    // curvature ranges the bending fit cannot extrapolate from (the
    // moduli QP failed on them, or μ came out 50 % off): equal bounds,
    // a range narrower than the derived minimum ratio, a lower bound
    // below the fit's underflow floor, and a bound that crosses the
    // check's default other bound
    let ratio = super::params::min_curvature_ratio();
    let floor = probe::smallest_curvature();
    for scene in ["moduli", "helix"] {
        let toml = builtin_check_scene(scene).unwrap().toml;
        let parse = |set: &[String]| parse_check_scene(toml, "test", set, None);
        let narrow = format!("check.max_curvature={}", 0.1 * ratio * (1.0 - 1e-9));
        let wide = format!("check.max_curvature={}", 0.1 * ratio * (1.0 + 1e-9));
        for set in [
            vec![
                "check.min_curvature=0.1".into(),
                "check.max_curvature=0.1".into(),
            ],
            vec![
                "check.min_curvature=0.1".into(),
                "check.max_curvature=0.1000000001".into(),
            ],
            vec!["check.min_curvature=0.1".into(), narrow],
            vec![
                "check.min_curvature=1e-300".into(),
                "check.max_curvature=2e-300".into(),
            ],
            vec![
                format!("check.min_curvature={}", floor * 0.99),
                "check.max_curvature=0.1".into(),
            ],
            vec!["check.min_curvature=0.2".into()],
        ] {
            let e = parse(&set).unwrap_err().to_string();
            assert!(e.contains("min_curvature"), "{scene} {set:?}: {e}");
        }
        // at the limits the checks run (and do not panic in the fit)
        for set in [
            vec!["check.min_curvature=0.1".into(), wide],
            vec![
                format!("check.min_curvature={}", floor * 1.01),
                format!("check.max_curvature={}", floor * 10.0),
            ],
        ] {
            let s = parse(&set).unwrap_or_else(|e| panic!("{scene} {set:?}: {e}"));
            run_check_scene(&s, true).unwrap_or_else(|e| panic!("{scene} {set:?}: {e}"));
        }
    }
    // the key table states the derived limits
    let allowed = latcon_scene::keys::find_key_in(&all_check_keys(), "check.min_curvature")
        .unwrap()
        .allowed
        .text();
    assert!(allowed.contains(&format!("{floor:.1e}")), "{allowed}");
    assert!(allowed.contains(&format!("{ratio:.5}")), "{allowed}");
    let g = builtin_check_scene("graphene").unwrap().toml;
    let e = parse_check_scene(g, "test", &["check.poisson_ratio=1.5".into()], None).unwrap_err();
    assert!(e.to_string().contains("check.poisson_ratio"));
    // overrides reach the parameters
    let s = parse_check_scene(
        base,
        "test",
        &["angles=7".into(), "check.quick.angles=5".into()],
        None,
    )
    .unwrap();
    let CheckSpec::Helix(k) = &s.check else {
        panic!("a helix scene")
    };
    assert_eq!(helix::HelixParams::from_keys(&s.scene, k, false).angles, 7);
    assert_eq!(helix::HelixParams::from_keys(&s.scene, k, true).angles, 5);
}

#[test]
fn observed_order_of_a_power_law() {
    let x = geometric(0.01, 0.1, 5);
    assert!((x[4] - 0.1).abs() < 1e-15 && (x[0] - 0.01).abs() < 1e-17);
    let y: Vec<f64> = x.iter().map(|v| 3.0 * v * v).collect();
    assert!((log_log_slope(&x, &y) - 2.0).abs() < 1e-12);
}

#[test]
fn each_checks_findings_flip_with_its_verdicts() {
    // the opening section's sentences are computed from the check's own
    // results: failing the result a sentence rests on flips the sentence
    fn fail(results: &mut [CheckResult], id: &str) {
        let r = results.iter_mut().find(|r| r.id == id).expect(id);
        r.verdict = Verdict::Fails;
        r.pass = false;
    }
    let mut m = moduli::run(true);
    let holds = moduli::moduli_findings(&m).join(" ");
    assert!(
        holds.contains(" hold (") && holds.contains("0.5000 (μ)"),
        "{holds}"
    );
    // the sentence states μ and μ̄: failing either flips it (it was
    // decided by μ alone)
    let mut m_bar = m.clone();
    fail(&mut m.results, "moduli.splay");
    let fails = moduli::moduli_findings(&m).join(" ");
    assert!(fails.contains("do NOT hold"), "{fails}");
    fail(&mut m_bar.results, "moduli.saddle-splay");
    let fails = moduli::moduli_findings(&m_bar).join(" ");
    assert!(fails.contains("do NOT hold"), "{fails}");

    let mut h = helix::run(true);
    let holds = helix::helix_findings(&h).join(" ");
    assert!(holds.contains("converges to the continuum law"), "{holds}");
    // an undecided order is said to be undecided, not to fail
    let mut h_open = h.clone();
    fail(&mut h.results, "helix.convergence-order");
    assert!(helix::helix_findings(&h)[0].contains("NOT the derived 2"));
    let r = h_open
        .results
        .iter_mut()
        .find(|r| r.id == "helix.convergence-order");
    r.unwrap().verdict = Verdict::Inconclusive;
    let s = &helix::helix_findings(&h_open)[0];
    assert!(s.contains("inconclusive") && !s.contains("NOT"), "{s}");

    let mut d = dilatation::run(true);
    assert!(dilatation::dilatation_findings(&d)[0].contains("matches its closed form"));
    fail(&mut d.results, "dilatation.rhombus-closed-form");
    assert!(dilatation::dilatation_findings(&d)[0].contains("does NOT match"));
}

/// A derived row is listed right under the counted row it restates and no
/// row is lost or duplicated, whatever the order the check produced them
/// in (also a derived row whose parent is absent or itself derived keeps
/// its place). Fails for an ordering that drops a row whose parent is not
/// a top-level row, or lists a derived row twice.
#[test]
fn derived_rows_sit_under_the_row_they_restate() {
    let row =
        |id: &str| CheckResult::compare(id, "t", "c", 1.0, 1.0, 1e-6, ToleranceKind::Relative);
    let results = vec![
        row("b-derived").restating("a", "b = 2a"),
        row("a"),
        row("c"),
        row("d-orphan").restating("absent", "d = a − c"),
        row("e-chain").restating("b-derived", "e = b + 1"),
        CheckResult::informational("f", "t", "c", 0.0, 3.0),
    ];
    let ids: Vec<String> = crate::sections::check_rows(&results)
        .into_iter()
        .map(|r| r.id)
        .collect();
    assert_eq!(ids, ["a", "b-derived", "c", "d-orphan", "e-chain", "f"]);
    let rows = crate::sections::check_rows(&results);
    assert!(rows[0].standing.is_counted() && !rows[1].standing.is_counted());
    assert_eq!(rows[5].standing, Standing::Informational);
}

//! Sweep definition tests: the paper grid, slugs, FNV reference values,
//! case ids and order, typed axes, continuation chains, the fingerprint,
//! custom axes, continuum models, bad definitions.

use std::collections::BTreeSet;

use serde_json::json;

use super::*;
use latcon_scene as scene;

fn options(grid: GridChoice, resolution: Resolution) -> SweepOptions {
    SweepOptions {
        grid,
        resolution,
        ..Default::default()
    }
}

#[test]
fn paper_grid_has_37_pairs_with_the_extras_at_pi() {
    let pairs = GridChoice::Paper.pairs();
    assert_eq!(pairs.len(), 37);
    assert_eq!(pairs.iter().filter(|p| p.1 == 1).count(), 9);
    for a in [2, 4, 6, 8] {
        assert_eq!(pairs.iter().filter(|p| p.1 == a).count(), 7, "a = {a}π");
    }
    let at_pi: Vec<f64> = pairs.iter().filter(|p| p.1 == 1).map(|p| p.0).collect();
    assert!(at_pi.windows(2).all(|w| w[0] < w[1]), "{at_pi:?}");
    assert!((at_pi[6] - 0.215_443_469).abs() < 1e-9);
    assert!((at_pi[7] - 0.464_158_883).abs() < 1e-9);
    assert_eq!(at_pi[0], 1e-6);
    assert_eq!(at_pi[8], 1.0);
}

#[test]
fn slugs() {
    assert_eq!(k_slug(1e-3), "k1e-03");
    assert_eq!(k_slug(1e-6), "k1e-06");
    assert_eq!(k_slug(1.0), "k1e+00");
    assert_eq!(k_slug(10f64.powf(-2.0 / 3.0)), "k2.15e-01");
    assert_eq!(k_slug(10f64.powf(-1.0 / 3.0)), "k4.64e-01");
    assert_eq!(k_slug(0.5), "k5e-01");
    assert_eq!(a_slug(4), "a4pi");
}

#[test]
fn fnv_matches_reference_values() {
    // published FNV-1a 64 test vectors
    assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
    assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
    assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
}

#[test]
fn paper_sweep_cases_are_unique_safe_and_ordered() {
    let mut o = options(GridChoice::Paper, Resolution::Both);
    o.starts = STARTS.to_vec();
    let s = Sweep::build("mobius", o).unwrap();
    assert_eq!(s.cases.len(), 37 * 2 * 2);
    let ids: BTreeSet<&str> = s.cases.iter().map(|c| c.id.as_str()).collect();
    assert_eq!(ids.len(), s.cases.len());
    for c in &s.cases {
        assert!(
            c.id.chars()
                .all(|ch| ch.is_ascii_alphanumeric() || "-_.+".contains(ch)),
            "{}",
            c.id
        );
    }
    let c = s
        .case("lattice_sadowsky_m8_a4pi_k1e-03")
        .expect("case exists");
    assert_eq!(
        c.overrides,
        ["model=lattice", "start=sadowsky", "m=8", "a=4pi", "k=1e-3"]
    );
    assert_eq!(c.scene.model.stretchability, 1e-3);
    assert_eq!(c.scene.mesh.rows, Some(8));
    assert_eq!(c.scene.mesh.aspect_ratio, Some(4.0 * std::f64::consts::PI));
    // a = 6π, m = 8: N_l = round(6π√3·4) = 131, 9 rows: 1179 points
    // (the paper's band has 1170)
    let c = s.case("lattice_twisted-annulus_m8_a6pi_k1e-06").unwrap();
    assert_eq!(c.vertices, 131 * 9);
    assert_eq!(
        c.scene.start.shape,
        latcon_scene::StartShape::TwistedAnnulus
    );
    // the extra k values parse back to the same float
    let c = s.case("lattice_sadowsky_m16_a1pi_k2.15e-01").unwrap();
    assert_eq!(c.scene.model.stretchability, 10f64.powf(-2.0 / 3.0));
    // indices are positions; without continuation every case is a unit
    assert!(s.cases.iter().enumerate().all(|(i, c)| c.index == i));
    assert_eq!(s.units.len(), s.cases.len());
}

/// Catches axes recorded apart from what the case runs: a `k`, `m`,
/// `a` or start of another case, a model row whose name and overrides
/// disagree, or a realised `a` computed unlike the mesh builder's.
#[test]
fn typed_axes_are_what_each_case_runs() {
    let o = SweepOptions {
        grid: GridChoice::Paper,
        resolution: Resolution::Both,
        models: MODELS.to_vec(),
        starts: STARTS.to_vec(),
        ..Default::default()
    };
    let s = Sweep::build("mobius", o).unwrap();
    assert_eq!(s.cases.len(), 37 * 2 * 2 * 3);
    for c in &s.cases {
        let (x, sc) = (&c.axes, &c.scene);
        assert_eq!(x.k.to_bits(), sc.model.stretchability.to_bits(), "{}", c.id);
        assert_eq!(Some(x.m), sc.mesh.rows, "{}", c.id);
        assert_eq!(Some(x.a_requested), sc.mesh.aspect_ratio, "{}", c.id);
        assert_eq!(x.a_requested, x.a_pi as f64 * std::f64::consts::PI);
        assert_eq!(x.start, sc.start.shape, "{}", c.id);
        let moduli = match x.model {
            SweepModel::Lattice => None,
            SweepModel::ContinuumLatticeExact => Some(scene::NamedModuli::LatticeExact),
            SweepModel::ContinuumSi => Some(scene::NamedModuli::Si),
        };
        assert_eq!(
            x.model.is_continuum(),
            sc.model.kind == scene::ModelKind::Continuum
        );
        if let Some(m) = moduli {
            assert_eq!(sc.model.moduli, scene::ModuliChoice::Named(m), "{}", c.id);
        }
        let built = latcon_scene::run::mesh::build_mesh(&sc.mesh, None).unwrap();
        let size = built.strip.unwrap();
        assert_eq!(x.a.to_bits(), size.aspect_ratio.to_bits(), "{}", c.id);
        assert_eq!(c.vertices, built.lattice.n_vertices(), "{}", c.id);
        assert!(c.id.starts_with(&format!(
            "{}_{}_m{}_",
            x.model.as_str(),
            x.start.as_str(),
            x.m
        )));
    }
    // the grid's own numbers, not approximations of them
    let c = s
        .case("continuum-si_twisted-annulus_m16_a1pi_k4.64e-01")
        .unwrap();
    assert_eq!(c.axes.k, 10f64.powf(-1.0 / 3.0));
    for m in MODELS {
        assert_eq!(parse_model(m.name()).unwrap(), *m);
    }
}

#[test]
fn continuation_chains_run_k_ascending() {
    let mut o = options(GridChoice::Paper, Resolution::Paper);
    o.continuation = true;
    o.starts = vec![STARTS[0]];
    let s = Sweep::build("mobius", o).unwrap();
    assert_eq!(s.units.len(), 5, "one chain per a");
    for u in &s.units {
        let ks: Vec<f64> = u
            .iter()
            .map(|&i| s.cases[i].scene.model.stretchability)
            .collect();
        assert!(ks.windows(2).all(|w| w[0] < w[1]), "{ks:?}");
        let a: Vec<_> = u
            .iter()
            .map(|&i| s.cases[i].scene.mesh.aspect_ratio)
            .collect();
        assert!(a.iter().all(|x| *x == a[0]));
    }
    assert_eq!(s.units[0].len(), 9);
}

#[test]
fn fingerprint_is_deterministic_and_tracks_the_definition() {
    let base = options(GridChoice::Quick, Resolution::Paper);
    let f = |o: SweepOptions| Sweep::build("mobius", o).unwrap().fingerprint;
    let f0 = f(base.clone());
    assert_eq!(f0, f(base.clone()));
    assert!(f0.starts_with("fnv1a64:") && f0.len() == 8 + 16, "{f0}");
    let mut o = base.clone();
    o.continuation = true;
    assert_ne!(f(o), f0);
    let mut o = base.clone();
    o.resolution = Resolution::Both;
    assert_ne!(f(o), f0);
    let mut o = base.clone();
    o.starts = vec![STARTS[0]];
    assert_ne!(f(o), f0);
    let mut o = base.clone();
    o.base_overrides = vec!["gtol=1e-10".into()];
    assert_ne!(f(o), f0);
    // listing a start twice is the same sweep
    let mut o = base.clone();
    o.starts = vec![STARTS[0], STARTS[1], STARTS[0]];
    assert_eq!(f(o), f0);
}

#[test]
fn custom_axes_replace_grid_and_resolution() {
    let custom = |pairs: Vec<(f64, u32)>, rows: Vec<usize>| SweepOptions {
        starts: vec![STARTS[0]],
        custom: Some(CustomAxes {
            name: "convergence".into(),
            pairs,
            rows,
        }),
        ..Default::default()
    };
    let s = Sweep::build("mobius", custom(vec![(1e-3, 4), (1e-6, 4)], vec![8, 16, 8])).unwrap();
    let ids: Vec<&str> = s.cases.iter().map(|c| c.id.as_str()).collect();
    assert_eq!(
        ids,
        [
            "lattice_sadowsky_m8_a4pi_k1e-06",
            "lattice_sadowsky_m8_a4pi_k1e-03",
            "lattice_sadowsky_m16_a4pi_k1e-06",
            "lattice_sadowsky_m16_a4pi_k1e-03"
        ]
    );
    assert_eq!(s.name, "mobius-convergence");
    let h = serde_json::to_value(s.header()).unwrap();
    assert_eq!(h["grid"], "convergence");
    assert_eq!(h["resolution"], "custom");
    assert_eq!(h["rows"], json!([8, 16]));
    assert_eq!(h["pairs"], json!([[1e-6, 4], [1e-3, 4]]));
    // the axes are part of the definition
    let other = Sweep::build("mobius", custom(vec![(1e-3, 4), (1e-6, 4)], vec![8, 24])).unwrap();
    assert_ne!(other.fingerprint, s.fingerprint);
    // a named grid's header has no custom keys
    let q = Sweep::build("mobius", options(GridChoice::Quick, Resolution::Paper)).unwrap();
    let h = serde_json::to_value(q.header()).unwrap();
    assert!(h.get("pairs").is_none());
    assert_eq!(h["resolution"], "paper");
    for bad in [
        custom(vec![], vec![8]),
        custom(vec![(1e-3, 4)], vec![]),
        SweepOptions {
            custom: Some(CustomAxes {
                name: "Bad Name".into(),
                pairs: vec![(1e-3, 4)],
                rows: vec![8],
            }),
            ..Default::default()
        },
    ] {
        assert_eq!(Sweep::build("mobius", bad).unwrap_err().exit_code(), 2);
    }
    // odd m for a Möbius band is rejected by scene validation
    assert_eq!(
        Sweep::build("mobius", custom(vec![(1e-3, 4)], vec![7]))
            .unwrap_err()
            .exit_code(),
        2
    );
}

#[test]
fn continuum_models_name_their_membrane_law() {
    let o = SweepOptions {
        grid: GridChoice::Quick,
        models: MODELS[1..].to_vec(),
        starts: vec![STARTS[0]],
        ..Default::default()
    };
    let s = Sweep::build("mobius", o).unwrap();
    for c in &s.cases {
        assert_eq!(c.scene.model.kind, latcon_scene::ModelKind::Continuum);
        assert_eq!(
            c.scene.model.stretching,
            Some(latcon_fem::StretchingLaw::StVenantKirchhoff),
            "{}",
            c.id
        );
    }
}

#[test]
fn bad_definitions_are_bad_input() {
    let mut o = options(GridChoice::Quick, Resolution::Paper);
    o.base_overrides = vec!["k=1e-2".into()];
    let e = Sweep::build("mobius", o).unwrap_err();
    assert!(
        e.exit_code() == 2 && e.to_string().contains("model.stretchability"),
        "{e}"
    );
    let mut o = options(GridChoice::Quick, Resolution::Paper);
    o.base_overrides = vec!["gtol=-1".into()];
    assert_eq!(Sweep::build("mobius", o).unwrap_err().exit_code(), 2);
    let o = options(GridChoice::Quick, Resolution::Paper);
    assert_eq!(Sweep::build("no-such-scene", o).unwrap_err().exit_code(), 2);
    let mut o = options(GridChoice::Quick, Resolution::Paper);
    o.starts.clear();
    assert_eq!(Sweep::build("mobius", o).unwrap_err().exit_code(), 2);
    assert!(parse_start("flat")
        .unwrap_err()
        .to_string()
        .contains("twisted-annulus"));
}

/// Every case's scene, built as a typed value, equals the scene its
/// recorded overrides give through the `--set` path a user would take
/// (base scene text + the sweep's `--set` + the case's overrides): a model
/// or start axis whose typed form drifted from its overrides, or an axis
/// value set on the wrong field, fails here.
#[test]
fn typed_case_scenes_equal_their_recorded_overrides() {
    let sweep = Sweep::build(
        "mobius",
        SweepOptions {
            models: MODELS.to_vec(),
            starts: STARTS.to_vec(),
            base_overrides: vec!["gtol=1e-9".into()],
            ..options(GridChoice::Quick, Resolution::Paper)
        },
    )
    .unwrap();
    let (text, source) = scene::load_text("mobius").unwrap();
    assert!(sweep.cases.len() >= 2 * MODELS.len() * STARTS.len());
    for case in &sweep.cases {
        let mut all = sweep.options.base_overrides.clone();
        all.extend(case.overrides.iter().cloned());
        let by_set = scene::parse(&text, &source, &all).unwrap();
        assert_eq!(case.scene, by_set, "{}", case.id);
    }
}

//! Each perturbation against its definition, on freshly generated meshes
//! (the expected values are the mutant's written definition, not this
//! file's output), and `None` leaving everything as generated.

use super::*;
use latcon::mesh::{mobius, periodic_patch, strip};
use latcon::minimise::{minimise_observed, Method, MinimiseOptions};

#[test]
fn names_round_trip_and_are_unique() {
    let mut names: Vec<&str> = Mutant::ALL.iter().map(|m| m.name()).collect();
    for m in Mutant::ALL {
        assert_eq!(Mutant::from_name(m.name()), Some(m));
    }
    names.sort();
    names.dedup();
    assert_eq!(names.len(), Mutant::ALL.len());
    assert_eq!(Mutant::from_name("no-such-mutant"), None);
}

fn rest_lengths(mutant: Option<Mutant>) -> (LatticeMesh, Vec<f64>) {
    let generated = periodic_patch(4, 0.7).unwrap();
    let mesh = perturbed(mutant, generated.clone());
    (generated, mesh.rest.edge_lengths)
}

#[test]
fn spring_mutants_set_the_rest_lengths_they_define() {
    let (g, all) = rest_lengths(Some(Mutant::SpringRestLength));
    for (a, b) in all.iter().zip(&g.rest.edge_lengths) {
        assert!((a / b - 1.005).abs() < 1e-14, "{a} {b}");
    }
    let (g, along) = rest_lengths(Some(Mutant::SpringRestLengthAlongX));
    let mut changed = 0;
    for ((a, b), [p, q]) in along
        .iter()
        .zip(&g.rest.edge_lengths)
        .zip(&g.rest.edge_reference)
    {
        let horizontal = (q[1] - p[1]).abs() < 1e-12;
        let want = if horizontal { 1.005 * b } else { *b };
        changed += usize::from(horizontal);
        assert!((a - want).abs() < 1e-14 * want);
    }
    // a periodic patch of side 4: 3 directions × 16 edges, a third along x
    assert_eq!(changed, g.rest.edge_lengths.len() / 3);
    let (g, modulated) = rest_lengths(Some(Mutant::SpringRestLengthModulated));
    for ((a, b), [p, q]) in modulated
        .iter()
        .zip(&g.rest.edge_lengths)
        .zip(&g.rest.edge_reference)
    {
        let x_mid = 0.5 * (p[0] + q[0]);
        let want = 0.7 * (1.0 + 0.01 * (2.0 * std::f64::consts::PI * x_mid / (16.0 * 0.7)).cos());
        assert!((a - want).abs() < 1e-12, "{a} {want} (generated {b})");
    }
}

#[test]
fn angular_mutants_stiffen_the_triplets_they_name() {
    let g = periodic_patch(3, 1.0).unwrap();
    let all = perturbed(Some(Mutant::AngularStiffness), g.clone());
    assert!(all.rest.triplet_stiffness.iter().all(|&s| s == 1.01));
    let along = perturbed(Some(Mutant::AngularStiffnessAlongX), g.clone());
    for (s, d) in along
        .rest
        .triplet_stiffness
        .iter()
        .zip(&g.triplet_direction)
    {
        assert_eq!(*s, if *d == LineDirection::D0 { 1.01 } else { 1.0 });
    }
    // the lattice energy of a bent patch scales with it: kθ × 1.01
    let model = LatticeModel::new(1.0, 0.3);
    let x: Vec<f64> = g
        .reference
        .iter()
        .flat_map(|p| [p[0], p[1], 0.1 * p[0] * p[0]])
        .collect();
    let e = |m: &LatticeMesh| {
        model
            .energy(m, latcon_lattice::LatticeTerms::BendingOnly)
            .value(&x)
    };
    assert!((e(&all) / e(&g) - 1.01).abs() < 1e-12);
}

#[test]
fn the_seam_triplet_of_a_mobius_band_is_dropped_and_only_there() {
    let g = mobius(4, 11, 1.0).unwrap();
    let m = perturbed(Some(Mutant::MobiusSeamTripletDropped), g.clone());
    assert_eq!(m.triplets.len(), g.triplets.len() - 1);
    let dropped: Vec<usize> = (0..g.triplets.len())
        .filter(|&t| !m.triplets.contains(&g.triplets[t]))
        .collect();
    assert_eq!(dropped.len(), 1);
    let t = dropped[0];
    // centred at column 0, row 0, along x: it reaches across the seam
    // (its left end unwraps to x < 0)
    assert_eq!(g.triplets[t][1], g.grid.unwrap().vertex(0, 0));
    assert_eq!(g.triplet_direction[t], LineDirection::D0);
    assert!(g.rest.triplet_reference[t][0][0] < g.rest.triplet_reference[t][1][0]);
    assert!(g.rest.triplet_reference[t][1][0] <= 0.5);
    // the parallel arrays stay aligned
    assert_eq!(m.rest.triplet_reference.len(), m.triplets.len());
    assert_eq!(m.rest.triplet_stiffness.len(), m.triplets.len());
    assert_eq!(m.triplet_direction.len(), m.triplets.len());
    // a strip has no seam: nothing is dropped
    let s = strip(4, 11, 1.0).unwrap();
    let ps = perturbed(Some(Mutant::MobiusSeamTripletDropped), s.clone());
    assert_eq!(ps.triplets, s.triplets);
}

#[test]
fn the_area_mutant_halves_the_reference_area() {
    let g = periodic_patch(3, 1.0).unwrap();
    let m = perturbed(Some(Mutant::AreaOneTrianglePerPoint), g.clone());
    // one triangle (√3/4) per lattice point instead of two
    let points = g.n_vertices() as f64;
    assert!((m.reference_area() - points * 3f64.sqrt() / 4.0).abs() < 1e-12);
    assert!((g.reference_area() - points * 3f64.sqrt() / 2.0).abs() < 1e-12);
}

#[test]
fn continuum_weights_are_the_declared_moduli_but_under_the_continuum_mutants() {
    let declared = Moduli {
        splay: 1.0,
        saddle_splay: -0.5,
        area: 2.0,
        lame_lambda: 0.7,
        shear: 0.3,
    };
    let up = continuum_weights(Some(Mutant::ContinuumModuli), declared);
    for (a, b) in [
        (up.splay, 1.0),
        (up.saddle_splay, -0.5),
        (up.area, 2.0),
        (up.lame_lambda, 0.7),
        (up.shear, 0.3),
    ] {
        assert!((a / b - 1.05).abs() < 1e-15);
    }
    let flipped = continuum_weights(Some(Mutant::GaussianSignFlipped), declared);
    assert_eq!(
        flipped,
        Moduli {
            saddle_splay: 0.5,
            ..declared
        }
    );
    for m in Mutant::ALL {
        if !matches!(
            m,
            Mutant::ContinuumModuli
                | Mutant::GaussianSignFlipped
                | Mutant::ContinuumBendingModuliSwapped
                | Mutant::ContinuumShearAsAreaModulus
        ) {
            assert_eq!(continuum_weights(Some(m), declared), declared, "{m}");
        }
    }
}

#[test]
fn the_misclassified_split_books_bending_as_stretching() {
    let mesh = strip(2, 6, 1.0).unwrap();
    let model = LatticeModel::new(1.0, 0.2);
    let x: Vec<f64> = mesh
        .reference
        .iter()
        .flat_map(|p| [1.01 * p[0], p[1], 0.05 * p[0] * p[0]])
        .collect();
    let true_split = model.energies(&mesh, &x);
    assert!(true_split.bending > 0.0 && true_split.stretching > 0.0);
    let wrong = lattice_split(
        Some(Mutant::BendingTermMisclassified),
        &model,
        &mesh,
        true_split,
    );
    assert_eq!(wrong.psi_b, 0.0);
    assert_eq!(wrong.psi_s, true_split.psi);
    assert_eq!(lattice_split(None, &model, &mesh, true_split), true_split);
}

/// A small springs-only patch relaxed from a non-uniform stretch; the
/// states every run records are seen by `seen`.
fn run_patch(mutant: Option<Mutant>, method: Method) -> (Vec<f64>, Vec<Vec<f64>>) {
    let mesh = latcon::mesh::triangle_patch(3, 1.0).unwrap();
    let energy =
        LatticeModel::new(1.0, 0.0).energy(&mesh, latcon_lattice::LatticeTerms::SpringsOnly);
    let x0: Vec<f64> = mesh
        .reference
        .iter()
        .flat_map(|p| [p[0] * (1.0 + 0.02 * p[1]), p[1], 0.0])
        .collect();
    struct Seen(Vec<Vec<f64>>);
    impl Observer for Seen {
        fn state(&mut self, _: &HistoryEntry, x: &[f64]) {
            self.0.push(x.to_vec());
        }
    }
    let mut seen = Seen(Vec::new());
    let options = MinimiseOptions {
        method,
        ..Default::default()
    };
    let r = minimise_observed(
        &energy,
        x0,
        &options,
        &mut MinimiserObserver::new(mutant, &mut seen),
    );
    assert!(r.stop.converged(), "{method}: {:?}", r.stop);
    (r.x, seen.0)
}

#[test]
fn the_early_stopping_mutant_hands_back_the_point_before_the_converged_one() {
    for method in Method::ALL {
        let (x, seen) = run_patch(None, method);
        assert_eq!(&x, seen.last().unwrap(), "{method}");
        let (x, seen) = run_patch(Some(Mutant::StopsOneIterationEarly), method);
        assert!(seen.len() >= 2, "{method}");
        assert_eq!(&x, &seen[seen.len() - 2], "{method}");
        // any other mutant leaves the minimiser alone
        let (x, seen) = run_patch(Some(Mutant::AngularStiffness), method);
        assert_eq!(&x, seen.last().unwrap(), "{method}");
    }
}

#[test]
fn no_mutant_changes_nothing() {
    let g = mobius(4, 11, 1.0).unwrap();
    let m = perturbed(None, g.clone());
    assert_eq!(m.rest.edge_lengths, g.rest.edge_lengths);
    assert_eq!(m.rest.triplet_stiffness, g.rest.triplet_stiffness);
    assert_eq!(m.triplets, g.triplets);
    assert_eq!(m.reference_area(), g.reference_area());
    assert!(!reverses_study_axes(None));
    assert!(reverses_study_axes(Some(Mutant::StudyAxesReversed)));
}

/// The minimised energy at the start of built-in scene `name` (small,
/// not minimised) under `mutant`.
fn start_energy(name: &str, mutant: Option<Mutant>) -> f64 {
    let (scene, source) = crate::load(name, &["m=4".into(), "method=none".into()]).unwrap();
    let control = crate::run::RunControl {
        mutant,
        ..Default::default()
    };
    crate::run::run_scene_with(&scene, &source, &control)
        .unwrap()
        .start_energies
        .total
}

#[test]
fn the_start_dependent_mutants_are_their_definitions() {
    // rest lengths from the start: the start's own edge lengths; the
    // continuum's rest shapes from the start: each face's start triangle,
    // same side lengths, same orientation as the reference frame
    let mut mesh = mobius(4, 24, 1.0).unwrap();
    let x: Vec<f64> = (0..mesh.n_vertices())
        .flat_map(|v| {
            let [a, b] = mesh.reference[v];
            [1.1 * a, b + 0.05 * a.sin(), 0.2 * b * b]
        })
        .collect();
    let p = |v: usize| [x[3 * v], x[3 * v + 1], x[3 * v + 2]];
    let d = |a: [f64; 3], b: [f64; 3]| {
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    };
    let reference = mesh.rest.face_reference.clone();
    perturb_from_start(Some(Mutant::SpringRestLengthsFromStart), &mut mesh, &x);
    for (l, &[a, b]) in mesh.rest.edge_lengths.iter().zip(mesh.mesh.edges()) {
        assert!((l - d(p(a), p(b))).abs() < 1e-12);
    }
    perturb_from_start(Some(Mutant::ContinuumReferenceFromStart), &mut mesh, &x);
    let side = |r: [f64; 2], s: [f64; 2]| ((r[0] - s[0]).powi(2) + (r[1] - s[1]).powi(2)).sqrt();
    let turn = |r: &[[f64; 2]; 3]| {
        (r[1][0] - r[0][0]) * (r[2][1] - r[0][1]) - (r[1][1] - r[0][1]) * (r[2][0] - r[0][0])
    };
    for ((r, old), &[a, b, c]) in mesh
        .rest
        .face_reference
        .iter()
        .zip(&reference)
        .zip(mesh.mesh.faces())
    {
        assert!((side(r[0], r[1]) - d(p(a), p(b))).abs() < 1e-12);
        assert!((side(r[0], r[2]) - d(p(a), p(c))).abs() < 1e-12);
        assert!((side(r[1], r[2]) - d(p(b), p(c))).abs() < 1e-12);
        assert_eq!(turn(r).signum(), turn(old).signum());
    }
    // the true model leaves the mesh as it is
    let before = (
        mesh.rest.edge_lengths.clone(),
        mesh.rest.face_reference.clone(),
    );
    perturb_from_start(None, &mut mesh, &x);
    assert_eq!(
        (
            mesh.rest.edge_lengths.clone(),
            mesh.rest.face_reference.clone()
        ),
        before
    );
}

#[test]
fn boundary_triplets_dropped_removes_exactly_the_boundary_centred_triplets() {
    let generated = strip(4, 12, 1.0).unwrap();
    let on_boundary = |m: &LatticeMesh, t: &[usize; 3]| m.mesh.is_boundary_vertex(t[1]);
    let interior = generated
        .triplets
        .iter()
        .filter(|t| !on_boundary(&generated, t))
        .count();
    assert!(interior < generated.triplets.len());
    let m = perturbed(Some(Mutant::BoundaryTripletsDropped), generated.clone());
    assert_eq!(m.triplets.len(), interior);
    assert!(m.triplets.iter().all(|t| !on_boundary(&m, t)));
    assert_eq!(m.rest.triplet_stiffness.len(), interior);
}

#[test]
fn the_swapped_continuum_moduli_are_their_definitions() {
    let d = Moduli {
        splay: 1.0,
        saddle_splay: -0.5,
        area: 0.8,
        lame_lambda: 0.4,
        shear: 0.4,
    };
    let s = continuum_weights(Some(Mutant::ContinuumBendingModuliSwapped), d);
    assert_eq!((s.splay, s.saddle_splay), (-0.5, 1.0));
    assert_eq!((s.area, s.lame_lambda, s.shear), (0.8, 0.4, 0.4));
    let s = continuum_weights(Some(Mutant::ContinuumShearAsAreaModulus), d);
    assert_eq!((s.shear, s.area, s.lame_lambda), (0.8, 0.8, 0.4));
    let mut o = MinimiseOptions::default();
    perturb_options(Some(Mutant::LineSearchAcceptsFirstTrial), &mut o);
    assert_eq!(o.newton.line_search.c1, f64::NEG_INFINITY);
    let mut o = MinimiseOptions::default();
    perturb_options(None, &mut o);
    assert_eq!(o, MinimiseOptions::default());
}

#[test]
fn spring_stiffness_mutants_set_the_factors_they_define() {
    // boundary edges (one face) at 0.5, the others at 1
    let g = strip(4, 12, 1.0).unwrap();
    let m = perturbed(Some(Mutant::BoundarySpringsHalfStiffness), g.clone());
    let faces_of = |e: usize| {
        let [a, b] = g.mesh.edges()[e];
        g.mesh
            .faces()
            .iter()
            .filter(|f| f.contains(&a) && f.contains(&b))
            .count()
    };
    for (e, &s) in m.rest.edge_stiffness.iter().enumerate() {
        assert_eq!(s, if faces_of(e) == 1 { 0.5 } else { 1.0 }, "edge {e}");
    }
    assert!(m.rest.edge_stiffness.contains(&0.5));
    let m = perturbed(Some(Mutant::SpringEnergyFactorTwo), g.clone());
    assert!(m.rest.edge_stiffness.iter().all(|&s| s == 2.0));
    // the seam: the edges joining the band's first and last columns
    let g = mobius(4, 9, 0.4).unwrap();
    let grid = g.grid.unwrap();
    let column = |v: usize| {
        (0..=grid.rows)
            .flat_map(|j| (0..grid.per_row).map(move |i| (i, j)))
            .find(|&(i, j)| grid.vertex(i, j) == v)
            .unwrap()
            .0
    };
    let m = perturbed(Some(Mutant::MobiusSeamSpringDuplicated), g.clone());
    let mut across = 0;
    for (e, &s) in m.rest.edge_stiffness.iter().enumerate() {
        let [a, b] = g.mesh.edges()[e];
        let mut cols = [column(a), column(b)];
        cols.sort();
        let crosses = cols == [0, grid.per_row - 1];
        across += usize::from(crosses);
        assert_eq!(s, if crosses { 2.0 } else { 1.0 }, "edge {e} {cols:?}");
    }
    assert!(across >= grid.rows, "{across} seam edges");
    // not a Möbius band: unchanged
    let g = strip(4, 12, 1.0).unwrap();
    let m = perturbed(Some(Mutant::MobiusSeamSpringDuplicated), g.clone());
    assert_eq!(m.rest.edge_stiffness, g.rest.edge_stiffness);
}

/// The minimised energy of built-in scene `name` (small) under `mutant`,
/// at its start moved by a seeded random displacement of `1e-2 r0`.
fn near_start_energy(name: &str, mutant: Option<Mutant>) -> f64 {
    use rand::{Rng, SeedableRng};
    let (scene, _) = crate::load(name, &["m=4".into(), "method=none".into()]).unwrap();
    let prepared = crate::run::prepare(&scene, mutant, true).unwrap();
    let mut lattice = prepared.mesh.lattice;
    let start = prepared.start.unwrap();
    perturb_from_start(mutant, &mut lattice, &start.x);
    let model = crate::run::model::SceneModel::new(&scene, &lattice, mutant).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let x: Vec<f64> = start
        .x
        .iter()
        .map(|v| v + 1e-2 * lattice.spacing * rng.gen_range(-1.0..1.0))
        .collect();
    model.energy().value(&x)
}

/// Every mutant of the minimised energy changes the start-state energy of
/// the built-in scene it is aimed at (the continuum's on
/// `mobius-continuum`, the others on the lattice band `mobius`), or, where
/// the defect is inert at that one state, the energy next to it: a mutant
/// that did neither would be no defect of the energy at all. Fails for an
/// energy mutant whose perturbation is never applied where the model is
/// built, or that is a no-op on its scene. Three are inert at the start,
/// measured (the stencils they change are at rest there): the Sadowsky
/// start leaves the seam triplet `mobius-seam-triplet-dropped` drops
/// exactly straight (`θ = π`: the start is symmetric about the seam) and
/// the seam springs `mobius-seam-spring-duplicated` doubles at their rest
/// lengths, and it is developable, so the Gaussian term
/// `gaussian-sign-flipped` flips is 0; only the energy around the start
/// (and its Hessian) changes.
#[test]
fn every_energy_mutant_changes_the_start_energy_of_its_scene() {
    let mut inert_at_start = Vec::new();
    for m in Mutant::ALL {
        if m.target() != MutantTarget::Energy {
            continue;
        }
        let scene = if m.description().starts_with("continuum:") {
            "mobius-continuum"
        } else {
            "mobius"
        };
        let (truth, mutated) = (start_energy(scene, None), start_energy(scene, Some(m)));
        if (mutated - truth).abs() > 1e-9 * truth.abs() {
            continue;
        }
        inert_at_start.push(m);
        let (truth, mutated) = (
            near_start_energy(scene, None),
            near_start_energy(scene, Some(m)),
        );
        assert!(
            (mutated - truth).abs() > 1e-9 * truth.abs(),
            "{m} on {scene}: the energy at and next to the start is the true one ({mutated}, {truth})"
        );
    }
    assert_eq!(
        inert_at_start,
        [
            Mutant::MobiusSeamTripletDropped,
            Mutant::GaussianSignFlipped,
            Mutant::MobiusSeamSpringDuplicated
        ]
    );
}

/// [`MinimisedObjective`] against its definition on a Möbius band (seam
/// included) in a bent state: under `newton-hessian-without-bending` its
/// Hessians are the springs-only energy's (built separately), its values
/// and gradients the whole energy's; otherwise everything is the whole
/// energy's. Fails for a no-op wrapper (the two Hessians differ here, as
/// asserted), for one that drops bending from the gradient too, and for
/// one that keeps the bending Hessian in the scaled (homotopy) solve.
#[test]
fn the_hessian_mutant_solves_with_the_stretching_hessian_only() {
    use latcon::energy::HessianOptions;
    use latcon::minimise::Objective;
    let mesh = mobius(4, 14, 1.0).unwrap();
    let model = LatticeModel::new(1.0, 0.3);
    let all = model.energy(&mesh, latcon_lattice::LatticeTerms::All);
    let springs = model.energy(&mesh, latcon_lattice::LatticeTerms::SpringsOnly);
    let x: Vec<f64> = mesh
        .reference
        .iter()
        .flat_map(|p| [p[0], p[1], 0.2 * (0.7 * p[0]).sin() + 0.05 * p[1] * p[1]])
        .collect();
    let n = x.len();
    let options = HessianOptions::default();
    let dense = |h: &latcon::energy::SymmetricCsc| h.to_dense();
    let close = |a: &[Vec<f64>], b: &[Vec<f64>]| {
        let scale = a.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
        a.iter()
            .flatten()
            .zip(b.iter().flatten())
            .all(|(p, q)| (p - q).abs() <= 1e-12 * scale)
    };
    let (mut g_all, mut g_springs, mut g) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (e_all, h_all) = Objective::value_gradient_hessian(&all, &x, &mut g_all, options).unwrap();
    let (_, h_springs) =
        Objective::value_gradient_hessian(&springs, &x, &mut g_springs, options).unwrap();
    assert!(!close(&dense(&h_all), &dense(&h_springs)));

    let wrong = MinimisedObjective::new(Some(Mutant::NewtonHessianWithoutBending), &all);
    let (e, h) = wrong.value_gradient_hessian(&x, &mut g, options).unwrap();
    assert_eq!(e, e_all);
    assert_eq!(g, g_all);
    assert!(close(&dense(&h), &dense(&h_springs)));
    // the homotopy's scaled solve: the scaled value and gradient, the
    // stretching Hessian
    let mut g_scaled = vec![0.0; n];
    let e_scaled = all.value_gradient_scaled(&x, &mut g_scaled, 0.5);
    let (e, h) = wrong
        .value_gradient_hessian_scaled(&x, &mut g, options, 0.5)
        .unwrap();
    assert_eq!((e, &g), (e_scaled, &g_scaled));
    assert!(close(&dense(&h), &dense(&h_springs)));

    for mutant in [None, Some(Mutant::LineSearchAcceptsFirstTrial)] {
        let right = MinimisedObjective::new(mutant, &all);
        let (e, h) = right.value_gradient_hessian(&x, &mut g, options).unwrap();
        assert_eq!((e, &g), (e_all, &g_all));
        assert!(close(&dense(&h), &dense(&h_all)));
    }
}

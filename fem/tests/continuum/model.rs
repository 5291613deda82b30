//! The model builder, moduli sets, records, fields and laws' stresses.

use latcon::mesh::{mobius, triangle_patch};
use latcon::SQRT3;
use latcon_fem::fields::vertex_curvatures;
use latcon_fem::stretching::stvk::LameParams;
use latcon_fem::stretching::{second_piola_kirchhoff, StVenantKirchhoff};
use latcon_fem::{
    BendingDiscretisation, ContinuumModel, ContinuumSpec, GaussianBoundary, Moduli, ModuliSet,
    StretchingLaw, BENDING_H2, BENDING_K,
};

use super::support::*;

#[test]
fn moduli_sets_have_the_documented_values() {
    let (kl, kt) = (2.0, 0.01);
    let si = ModuliSet::Si.moduli(kl, kt);
    let ex = ModuliSet::LatticeExact.moduli(kl, kt);
    assert!((si.splay - 1.5 * SQRT3 * kt).abs() < 1e-15);
    assert!((si.saddle_splay + SQRT3 * kt).abs() < 1e-15);
    assert!((si.area - 0.5 * SQRT3 * kl).abs() < 1e-15);
    assert!((ex.splay - 0.75 * SQRT3 * kt).abs() < 1e-15);
    assert!((ex.saddle_splay + 0.5 * SQRT3 * kt).abs() < 1e-15);
    assert!((ex.lame_lambda - 0.25 * SQRT3 * kl).abs() < 1e-15);
    assert_eq!(ex.lame_lambda, ex.shear);
    for m in [si, ex] {
        // bulk = μ_s, Poisson ratios 1/3 in bending and stretching
        assert!((m.bulk() - m.area).abs() < 1e-15);
        assert!((m.membrane_poisson_ratio() - 1.0 / 3.0).abs() < 1e-15);
        assert!((m.bending_poisson_ratio() - 1.0 / 3.0).abs() < 1e-15);
    }
    let user = Moduli {
        splay: 1.0,
        saddle_splay: -0.5,
        area: 3.0,
        lame_lambda: 1.0,
        shear: 2.0,
    };
    assert_eq!(ModuliSet::User(user).moduli(kl, kt), user);
    assert_eq!(ModuliSet::Fitted(user).name(), "fitted");
    assert_eq!(
        "lattice-exact".parse::<ModuliSet>(),
        Ok(ModuliSet::LatticeExact)
    );
    assert!("fitted".parse::<ModuliSet>().is_err());
}

#[test]
fn records_serialise_with_every_value() {
    let lm = mobius(4, 9, 1.0).unwrap();
    let user = Moduli {
        splay: 1.0,
        saddle_splay: -0.5,
        area: 3.0,
        lame_lambda: 1.0,
        shear: 2.0,
    };
    let spec = ContinuumSpec::new(ModuliSet::Fitted(user), 1.0, 0.1)
        .with_bending(Some(BendingDiscretisation::ShapeOperator))
        .with_stretching(Some(StretchingLaw::NeoHookean));
    let model = ContinuumModel::build(&lm, &spec).unwrap();
    let json = serde_json::to_value(model.record()).unwrap();
    assert_eq!(json["moduli"]["set"], "fitted");
    assert_eq!(json["moduli"]["splay"], 1.0);
    assert_eq!(json["moduli"]["shear"], 2.0);
    assert_eq!(json["bending"], "shape-operator");
    assert_eq!(json["stretching"], "neo-hookean");
    assert_eq!(json["gaussian_boundary"], "interior");
    let names: Vec<_> = model
        .record()
        .terms
        .iter()
        .map(|t| t.name.as_str())
        .collect();
    assert_eq!(names, [BENDING_H2, BENDING_K, "stretching-neo-hookean"]);
    assert_eq!(model.record().terms[0].weight, 2.0);
    assert_eq!(model.record().terms[1].weight, -0.5);
    // the spec round-trips (scenes carry it)
    let s = serde_json::to_string(&spec).unwrap();
    let back: ContinuumSpec = serde_json::from_str(&s).unwrap();
    assert_eq!(back, spec);
    let si: ContinuumSpec = serde_json::from_str(
        r#"{"moduli": {"set": "si"}, "k-l": 1.0, "k-theta": 0.001,
            "bending": "vertex", "stretching": "stvk"}"#,
    )
    .unwrap();
    assert_eq!(si.moduli, ModuliSet::Si);
    assert_eq!(si.stretching, Some(StretchingLaw::StVenantKirchhoff));
    assert_eq!(si.gaussian_boundary, GaussianBoundary::Interior);
    assert!("hookean".parse::<StretchingLaw>().is_err());
    assert_eq!(
        "shape-operator".parse::<BendingDiscretisation>(),
        Ok(BendingDiscretisation::ShapeOperator)
    );
}

#[test]
fn split_and_vertex_fields_add_up() {
    let lm = mobius(6, 20, 0.5).unwrap();
    let w = lm.grid.unwrap().width;
    let x = perturb(&mobius_embedding(&lm, 1.5 * w), 0.03, 31);
    let spec = ContinuumSpec::new(ModuliSet::Si, 1.0, 0.01);
    let model = ContinuumModel::build(&lm, &spec).unwrap();
    let split = model.energy_split(&x);
    let total = model.energy().value(&x);
    assert!((split.total - total).abs() < 1e-12 * total);
    assert!((split.bending_h2 + split.bending_k + split.stretching - total).abs() < 1e-12 * total);
    assert!(split.bending_h2 > 0.0 && split.stretching > 0.0);
    // the K part is μ̄ Σ_interior defects
    let c = vertex_curvatures(&lm.mesh, &x, GaussianBoundary::Interior).unwrap();
    let int_k: f64 = c.gaussian.iter().zip(&c.area).map(|(k, a)| k * a).sum();
    assert!((split.bending_k - model.moduli().saddle_splay * int_k).abs() < 1e-12);
    // and the H² part is 2μ Σ A H²
    let int_h2: f64 = c.mean.iter().zip(&c.area).map(|(h, a)| h * h * a).sum();
    assert!(
        (split.bending_h2 - 2.0 * model.moduli().splay * int_h2).abs() < 1e-12 * split.bending_h2
    );
    for (name, field) in model.vertex_energies(&x) {
        let tv = model
            .energy()
            .term_values(&x)
            .into_iter()
            .find(|t| t.name == name)
            .unwrap();
        let s: f64 = field.iter().sum();
        assert!(
            (s - tv.value).abs() < 1e-12 * tv.value.abs().max(1e-12),
            "{name}"
        );
    }
    let dens = model.vertex_energy_densities(&x);
    let tot = &dens.iter().find(|(n, _)| n == "total").unwrap().1;
    let e: f64 = tot
        .iter()
        .zip(model.vertex_rest_areas())
        .map(|(d, a)| d * a)
        .sum();
    assert!((e - total).abs() < 1e-12 * total);
}

#[test]
fn stvk_stress_from_automatic_differentiation_matches_closed_form() {
    // S = λ tr(E) I + 2 μ_sh E
    let p = LameParams {
        lambda: 0.7,
        shear: 0.3,
    };
    let c = [1.2, 0.1, 0.9];
    let e = [(c[0] - 1.0) / 2.0, c[1] / 2.0, (c[2] - 1.0) / 2.0];
    let tr = e[0] + e[2];
    let s = second_piola_kirchhoff::<StVenantKirchhoff>(&p, c);
    let expect = [
        p.lambda * tr + 2.0 * p.shear * e[0],
        2.0 * p.shear * e[1],
        p.lambda * tr + 2.0 * p.shear * e[2],
    ];
    for k in 0..3 {
        assert!((s[k] - expect[k]).abs() < 1e-14, "{s:?} vs {expect:?}");
    }
}

#[test]
fn mesh_level_geometry_agrees_with_the_kernels() {
    use latcon_fem::geometry::{
        corner_angles, cotan_laplacian, mean_curvature_normals, mixed_voronoi_areas,
    };
    let lm = mobius(6, 20, 0.5).unwrap();
    let w = lm.grid.unwrap().width;
    let x = perturb(&mobius_embedding(&lm, 1.5 * w), 0.05, 41);
    let c = vertex_curvatures(&lm.mesh, &x, GaussianBoundary::Interior).unwrap();
    let areas = mixed_voronoi_areas(&lm.mesh, &x);
    let hn = mean_curvature_normals(&lm.mesh, &x);
    for v in 0..lm.n_vertices() {
        assert!((areas[v] - c.area[v]).abs() < 1e-14 * areas[v].max(1.0));
        if !c.boundary[v] {
            let n = (hn[v][0].powi(2) + hn[v][1].powi(2) + hn[v][2].powi(2)).sqrt();
            assert!((0.5 * n - c.mean[v]).abs() < 1e-12 * c.mean[v].max(1.0));
        }
    }
    for a in corner_angles(&lm.mesh, &x) {
        assert!((a[0] + a[1] + a[2] - std::f64::consts::PI).abs() < 1e-14);
    }
    // linear precision: on a flat mesh L_i = 0 at every interior vertex
    let flat = triangle_patch(5, 1.0).unwrap();
    let xf = perturb(&flat.flat_positions().concat(), 0.0, 0);
    let l = cotan_laplacian(&flat.mesh, &xf);
    for v in (0..flat.n_vertices()).filter(|&v| !flat.mesh.is_boundary_vertex(v)) {
        assert!(l[v].iter().all(|c| c.abs() < 1e-13), "{:?}", l[v]);
    }
}

/// Every term of every registered bending discretisation and membrane law
/// declares a role, and the split goes by it: `stretching` is the energy of
/// the model without bending, `bending` the energy of the model without
/// stretching, `bending = H² part + K part` and `stretching + bending` the
/// whole energy, each evaluated without the split (a term the split lost,
/// as a term looked up by a misspelt name once could be, fails here).
#[test]
fn every_term_lands_in_exactly_one_part_and_the_split_adds_up() {
    use approx::assert_relative_eq;
    use latcon::energy::{EnergyPart, TermRole};
    let lm = mobius(4, 12, 0.5).unwrap();
    let w = lm.grid.unwrap().width;
    let x = perturb(&mobius_embedding(&lm, 1.5 * w), 0.03, 7);
    for bending in BendingDiscretisation::ALL {
        for law in StretchingLaw::ALL {
            let spec = ContinuumSpec::new(ModuliSet::LatticeExact, 1.0, 0.01)
                .with_bending(Some(bending))
                .with_stretching(Some(law));
            let what = format!("{} + {}", bending.name(), law.name());
            let model = ContinuumModel::build(&lm, &spec).unwrap();
            let roles: Vec<TermRole> = model
                .energy()
                .terms()
                .iter()
                .map(|t| t.term.role())
                .collect();
            assert_eq!(
                roles,
                [
                    TermRole::BendingMeanCurvature,
                    TermRole::BendingGaussian,
                    TermRole::Stretching
                ],
                "{what}"
            );
            let value_without = |s: ContinuumSpec| {
                let m = ContinuumModel::build(&lm, &s).unwrap();
                let parts: Vec<EnergyPart> = m
                    .energy()
                    .terms()
                    .iter()
                    .map(|t| t.term.role().part())
                    .collect();
                (m.energy().value(&x), parts)
            };
            let (stretching, s_parts) = value_without(spec.clone().with_bending(None));
            let (bending_only, b_parts) = value_without(spec.clone().with_stretching(None));
            assert_eq!(s_parts, [EnergyPart::Stretching], "{what}");
            assert_eq!(b_parts, [EnergyPart::Bending; 2], "{what}");
            let split = model.energy_split(&x);
            assert!(
                split.stretching > 0.0 && split.bending_h2 > 0.0,
                "{what}: {split:?}"
            );
            assert_relative_eq!(split.stretching, stretching, max_relative = 1e-12);
            assert_relative_eq!(split.bending, bending_only, max_relative = 1e-12);
            assert_relative_eq!(
                split.bending_h2 + split.bending_k,
                split.bending,
                max_relative = 1e-14
            );
            assert_relative_eq!(split.total, model.energy().value(&x), max_relative = 1e-12);
            assert_relative_eq!(
                split.stretching + split.bending,
                split.total,
                max_relative = 1e-14
            );
        }
    }
}

/// `build_with_weights`: each term carries the weight given (the split's
/// parts scale with their own modulus), the record's moduli keep the
/// declaration (its term list shows the weights used). A build that
/// ignored the weights, or a moduli record that followed them, fails here.
#[test]
fn weights_given_weight_the_terms_and_the_record_keeps_the_declaration() {
    let lm = mobius(6, 20, 0.5).unwrap();
    let w = lm.grid.unwrap().width;
    let x = perturb(&mobius_embedding(&lm, 1.5 * w), 0.03, 31);
    let spec = ContinuumSpec::new(ModuliSet::LatticeExact, 1.0, 0.01);
    let declared = ModuliSet::LatticeExact.moduli(1.0, 0.01);
    let plain = ContinuumModel::build(&lm, &spec).unwrap();
    let weights = latcon_fem::Moduli {
        splay: 2.0 * declared.splay,
        saddle_splay: -declared.saddle_splay,
        area: 3.0 * declared.area,
        lame_lambda: 3.0 * declared.lame_lambda,
        shear: 3.0 * declared.shear,
    };
    let weighted = ContinuumModel::build_with_weights(&lm, &spec, weights).unwrap();
    let (a, b) = (plain.energy_split(&x), weighted.energy_split(&x));
    assert!((b.bending_h2 - 2.0 * a.bending_h2).abs() < 1e-12 * a.bending_h2);
    assert!((b.bending_k + a.bending_k).abs() < 1e-12 * a.bending_k.abs());
    // the membrane laws are linear in (λ, μ_sh)
    assert!((b.stretching - 3.0 * a.stretching).abs() < 1e-12 * a.stretching);
    assert_eq!(weighted.record().moduli, plain.record().moduli);
    assert_eq!(weighted.record().moduli.moduli, declared);
}

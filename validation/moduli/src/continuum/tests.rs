//! Tests of the continuum probes: the second-difference construction, the
//! measured moduli against the built ones (the numbers behind
//! [`CONTINUUM_TOLERANCE`]), the order of the discretisation error.

use super::*;

fn true_model() -> &'static ModelBuilder<'static> {
    &|m, s| ContinuumModel::build(m, s)
}

/// Every map a probe uses, at one moderate amplitude.
fn maps() -> Vec<LocalMap> {
    vec![
        LocalMap::Cylinder {
            radius: 10.0,
            angle: 0.3,
        },
        LocalMap::Sphere { radius: 10.0 },
        LocalMap::Saddle {
            radius: 10.0,
            angle: 0.3,
        },
        LocalMap::Affine {
            f: rotated([[1.01, 0.0], [0.0, 1.0]], 0.3),
        },
        LocalMap::Affine {
            f: rotated([[1.0, 0.01], [0.0, 1.0]], 0.3),
        },
    ]
}

/// The construction: a side-`n` rhombus's energy under every probe map is
/// `a n² + b n + c` from the smallest side used on (its third difference
/// vanishes to the round-off of the energies), for every registered discretisation × law, so
/// the second difference is the interior stencils' energy. Fails for a
/// discretisation whose stencils reach further than `PATCH_SIDES[0]`
/// allows (measured: it holds from side 2 for both registered ones).
#[test]
fn third_difference_of_the_patch_energies_vanishes() {
    let p = ModuliParams::quick();
    for b in BendingDiscretisation::ALL {
        for law in StretchingLaw::ALL {
            let spec = probe_spec(&p, b, law);
            let n0 = PATCH_SIDES[0];
            let sides: Vec<usize> = (n0..n0 + 4).collect();
            let meshes: Vec<LatticeMesh> =
                sides.iter().map(|&n| rhombus(n, 1.0).unwrap()).collect();
            let models: Vec<ContinuumModel> = meshes
                .iter()
                .map(|m| ContinuumModel::build(m, &spec).unwrap())
                .collect();
            for map in maps() {
                let e: Vec<f64> = models
                    .iter()
                    .zip(&meshes)
                    .map(|(model, mesh)| model_sum(model, mesh, &map))
                    .collect();
                let d2 = e[2] - 2.0 * e[1] + e[0];
                let d3 = e[3] - 3.0 * e[2] + 3.0 * e[1] - e[0];
                // round-off: a few ulps of each stencil's value, and of
                // 2π per vertex for an angle defect (2π − Σθ)
                let n_v = meshes[3].n_vertices() as f64;
                let mubar = spec.moduli.moduli(p.k_l, p.k_theta).saddle_splay;
                let noise =
                    16.0 * f64::EPSILON * (e[3].abs() + std::f64::consts::TAU * mubar.abs() * n_v);
                // (the area law's energy of a shear is zero: d2 = 0)
                assert!(d2 > -noise, "{} {}: {map:?}", b.name(), law.name());
                assert!(
                    d3.abs() < noise,
                    "{} {} {map:?}: third difference {:e} of {d2:e}",
                    b.name(),
                    law.name(),
                    d3
                );
            }
        }
    }
}

/// `|measured/built − 1|` of every modulus (absolute for a built zero).
fn deviations(c: &ContinuumProbes) -> [f64; 4] {
    let (m, e) = (c.measured, c.expected);
    let rel = |m: f64, e: f64| {
        if e == 0.0 {
            m.abs()
        } else {
            (m / e - 1.0).abs()
        }
    };
    [
        rel(m.splay, e.splay),
        rel(m.saddle_splay, e.saddle_splay),
        rel(m.lame_lambda, e.lame_lambda),
        rel(m.shear, e.shear),
    ]
}

/// Every discretisation × law measures the moduli it was built with, at
/// the quick and the default sizes: bending to 2e-8, a fiftieth of
/// [`CONTINUUM_TOLERANCE`] (measured: the shape operator's μ̄ 2.6e-9 quick,
/// 9.1e-9 default; ≤ 4.2e-9 otherwise), membrane to 1e-9 (measured ≤ 5.1e-10,
/// the vertex discretisation's angle-defect round-off); the area
/// law's small-strain limit is `λ = μ_s`, `μ_sh = 0`; every probe's
/// leading coefficient is its row's prediction.
#[test]
fn every_model_measures_the_moduli_it_was_built_with() {
    for p in [ModuliParams::quick(), ModuliParams::default()] {
        let all = measure_continuum(&p, true_model()).unwrap();
        assert_eq!(
            all.len(),
            BendingDiscretisation::ALL.len() * StretchingLaw::ALL.len()
        );
        for c in &all {
            let what = format!(
                "{} × {} (angles {})",
                c.bending.name(),
                c.stretching.name(),
                p.angles
            );
            let d = deviations(c);
            for (k, dk) in d.iter().enumerate() {
                let bound = if k < 2 { 2e-8 } else { 1e-9 };
                assert!(*dk < bound, "{what}: modulus {k}: {d:?}");
            }
            for pr in c.bending_probes.iter().chain(&c.membrane_probes) {
                // relative to |row|·|built pair| (the area law's shear
                // probe predicts 0)
                let scale = pr.row[0].hypot(pr.row[1])
                    * if pr.kind == "cylinder" || pr.kind == "sphere" || pr.kind == "saddle" {
                        c.expected.splay.hypot(c.expected.saddle_splay)
                    } else {
                        c.expected.lame_lambda.hypot(c.expected.shear)
                    };
                let rel = (pr.leading - pr.predicted).abs() / scale;
                assert!(rel < 2e-8, "{what}: {} φ = {}: {rel:e}", pr.kind, pr.angle);
            }
            assert!(c.bending_fit_residual < 2e-8, "{what}");
            assert!(c.membrane_fit_residual < 1e-9, "{what}");
        }
        let area = all
            .iter()
            .find(|c| c.stretching == StretchingLaw::Area)
            .unwrap();
        let m = probe_moduli(p.k_l, p.k_theta);
        assert_eq!(
            (area.expected.lame_lambda, area.expected.shear),
            (m.area, 0.0)
        );
    }
}

/// Convergence with the mesh size: the discretisation error of a probe's
/// density, `density/(c₂x²) − 1` at `x = r0/R`, falls like `x²` for both
/// discretisations on cylinders, spheres and saddles (the measured order
/// between `x = 0.1` and `0.05`: 2 to 0.05) — the error the fit
/// extrapolates away, not a tolerance.
#[test]
fn bending_discretisation_error_is_second_order_in_the_mesh_size() {
    let p = ModuliParams::quick();
    for b in BendingDiscretisation::ALL {
        let spec = probe_spec(&p, b, StretchingLaw::StVenantKirchhoff);
        let patches = Patches::new(&p, &spec, true_model()).unwrap();
        let m = probe_moduli(p.k_l, p.k_theta);
        for (kind, map, c2) in [
            (
                "cylinder",
                (|r| LocalMap::Cylinder {
                    radius: r,
                    angle: 0.0,
                }) as fn(f64) -> LocalMap,
                0.5 * m.splay,
            ),
            (
                "sphere",
                |r| LocalMap::Sphere { radius: r },
                2.0 * m.splay + m.saddle_splay,
            ),
            (
                "saddle",
                |r| LocalMap::Saddle {
                    radius: r,
                    angle: 0.0,
                },
                -m.saddle_splay,
            ),
        ] {
            let err = |x: f64| (patches.density(&map(1.0 / x)) / (c2 * x * x) - 1.0).abs();
            let order = (err(0.1) / err(0.05)).ln() / 2f64.ln();
            assert!(
                (order - 2.0).abs() < 0.05,
                "{} {kind}: order {order}",
                b.name()
            );
        }
    }
}

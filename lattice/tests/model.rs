//! Whole-model checks of the lattice energy: derivatives of the assembled
//! energy across the Möbius seam, rest states, and the cylinder wrap against
//! an independent chord-geometry computation; and the model's own values
//! (stretchability, the terms' scene names, `with_bending`).

use latcon::energy::testing::check_energy;
use latcon::energy::HessianOptions;
use latcon::mesh::{mobius, periodic_patch, rhombus};
use latcon_lattice::{LatticeModel, LatticeTerms};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Twisted-annulus embedding of a Möbius strip (smooth, closes across the
/// seam: X(L, y) = X(0, −y)).
fn twisted(mesh: &latcon::mesh::LatticeMesh) -> Vec<f64> {
    let t = latcon::embed::TwistedAnnulus::for_mesh(mesh).unwrap();
    latcon::embed::flatten(&latcon::embed::embed(mesh, &t))
}

#[test]
fn assembled_derivatives_across_the_mobius_seam() {
    let mesh = mobius(4, 9, 0.4).unwrap();
    let model = LatticeModel::new(1.3, 0.02);
    let energy = model.energy(&mesh, LatticeTerms::All);
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let base = twisted(&mesh);
    for amplitude in [0.0, 1e-3, 5e-2] {
        let x: Vec<f64> = base
            .iter()
            .map(|v| v + amplitude * rng.gen_range(-1.0..1.0))
            .collect();
        let r = check_energy(&energy, &x, 1.0, 1e-6);
        assert!(r.gradient_error < 1e-6, "amplitude {amplitude}: {r:?}");
        assert!(r.hessian_error < 1e-6, "amplitude {amplitude}: {r:?}");
        assert!(r.hessian_asymmetry < 1e-13 * r.hessian_norm);
    }
}

#[test]
fn assembled_derivatives_near_flat() {
    // exactly flat has every triplet at θ = π; perturb by 1e-6 and 1e-3
    let mesh = rhombus(4, 1.0).unwrap();
    let model = LatticeModel::new(1.0, 0.5);
    let energy = model.energy(&mesh, LatticeTerms::All);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for amplitude in [0.0, 1e-6, 1e-3] {
        let x: Vec<f64> = mesh
            .flat_positions()
            .iter()
            .flatten()
            .map(|v| v + amplitude * rng.gen_range(-1.0..1.0))
            .collect();
        let r = check_energy(&energy, &x, 1.0, 1e-6);
        assert!(r.gradient_error < 1e-6, "amplitude {amplitude}: {r:?}");
        assert!(r.hessian_error < 1e-6, "amplitude {amplitude}: {r:?}");
    }
}

#[test]
fn flat_lattice_is_at_rest() {
    for mesh in [mobius(8, 30, 0.1).unwrap(), rhombus(6, 2.0).unwrap()] {
        let x: Vec<f64> = mesh.flat_positions().into_iter().flatten().collect();
        let model = LatticeModel::from_stretchability(1e-3);
        let energy = model.energy(&mesh, LatticeTerms::All);
        let mut g = vec![0.0; x.len()];
        // the Möbius band laid flat is NOT at rest: its seam springs are
        // stretched across the strip; only the patch is.
        let e = energy.value_gradient(&x, &mut g);
        if matches!(mesh.kind, latcon::mesh::LatticeKind::Rhombus { .. }) {
            assert!(e.abs() < 1e-28, "{e}");
            assert!(g.iter().all(|v| v.abs() < 1e-14));
        } else {
            assert!(e > 1.0);
        }
    }
    // a periodic patch evaluated stencil-by-stencil on its unwrapped rest
    // shape has zero energy in every stencil
    let p = periodic_patch(5, 1.0).unwrap();
    for t in &p.rest.triplet_reference {
        let x: Vec<f64> = t.iter().flat_map(|q| [q[0], q[1], 0.0]).collect();
        let e = latcon_lattice::angular_springs::triplet_kernel(
            &x,
            latcon::energy::Order::Value,
            &mut [],
            &mut [],
        );
        assert!(e < 1e-30, "{e}");
    }
}

/// π − θ of a straight lattice line at angle ψ to the wrap direction, from
/// the chord geometry of a helix on a cylinder of radius r (spacing r0).
fn chord_bend_angle(psi: f64, r0: f64, r: f64) -> f64 {
    let du = r0 * psi.cos();
    let dv = r0 * psi.sin();
    let alpha = du / r;
    let len2 = 2.0 * r * r * (1.0 - alpha.cos()) + dv * dv;
    let minus_uv = r * r * alpha.sin().powi(2) + dv * dv - r * r * (1.0 - alpha.cos()).powi(2);
    (minus_uv / len2).clamp(-1.0, 1.0).acos()
}

#[test]
fn cylinder_wrap_matches_chord_geometry() {
    let r0 = 1.0;
    let mesh = rhombus(10, r0).unwrap();
    let k_theta = 0.7;
    let model = LatticeModel::new(1.0, k_theta);
    let energy = model.energy(&mesh, LatticeTerms::BendingOnly);
    for &radius in &[3.0, 7.5] {
        for &phi in &[0.0, 0.1, 0.4, 0.7, 1.0, 1.3] {
            let (c, s) = (f64::cos(phi), f64::sin(phi));
            let x: Vec<f64> = mesh
                .reference
                .iter()
                .flat_map(|p| {
                    let u = c * p[0] - s * p[1];
                    let v = s * p[0] + c * p[1];
                    [
                        radius * (u / radius).sin(),
                        v,
                        radius * (1.0 - (u / radius).cos()),
                    ]
                })
                .collect();
            let kernel_total = energy.value(&x);
            // independent sum: each triplet's direction ψ = line angle + φ
            let mut chord_total = 0.0;
            for dir in &mesh.triplet_direction {
                let line = match dir {
                    latcon::mesh::LineDirection::D0 => 0.0,
                    latcon::mesh::LineDirection::D60 => std::f64::consts::FRAC_PI_3,
                    latcon::mesh::LineDirection::D120 => 2.0 * std::f64::consts::FRAC_PI_3,
                };
                let b = chord_bend_angle(line + phi, r0, radius);
                chord_total += 0.5 * k_theta * b * b;
            }
            let rel = (kernel_total - chord_total).abs() / chord_total;
            assert!(
                rel < 1e-11,
                "r = {radius}, φ = {phi}: {kernel_total} vs {chord_total}"
            );
        }
    }
}

#[test]
fn psd_projection_keeps_gradient_and_makes_blocks_convex() {
    let mesh = mobius(4, 9, 0.4).unwrap();
    let model = LatticeModel::from_stretchability(0.05);
    let energy = model.energy(&mesh, LatticeTerms::All);
    let x = twisted(&mesh);
    let mut g1 = vec![0.0; x.len()];
    let mut g2 = vec![0.0; x.len()];
    let (_, h) = energy.value_gradient_hessian(&x, &mut g1, HessianOptions::default());
    let (_, hp) = energy.value_gradient_hessian(&x, &mut g2, HessianOptions { project_psd: true });
    assert_eq!(g1, g2);
    // the projected Hessian is PSD: vᵀ H v ≥ 0 for random v
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    for _ in 0..200 {
        let v: Vec<f64> = (0..x.len()).map(|_| rng.gen_range(-1.0..1.0)).collect();
        let mut hv = vec![0.0; x.len()];
        hp.mul_vec(&v, &mut hv);
        let q: f64 = v.iter().zip(&hv).map(|(a, b)| a * b).sum();
        assert!(q >= -1e-10, "{q}");
    }
    // and it differs from the exact Hessian (the start is not convex)
    let diff = h
        .values
        .iter()
        .zip(&hp.values)
        .fold(0.0f64, |a, (p, q)| a.max((p - q).abs()));
    assert!(diff > 1e-6, "{diff}");
}

/// Every term of every registered bending interaction declares a role, the
/// springs-only energy holds exactly the stretching-part terms and the
/// bending-only energy exactly the bending-part ones, and the split adds
/// up: `Ψ_s` is the springs-only energy, `Ψ_b` the bending-only energy,
/// `Ψ_s + Ψ_b = Ψ` the whole energy, each evaluated without the split. A
/// term the split lost (as a term looked up by a misspelt name once could
/// be) fails here.
#[test]
fn every_term_lands_in_exactly_one_part_and_the_split_adds_up() {
    use approx::assert_relative_eq;
    use latcon::energy::EnergyPart;
    use latcon_lattice::LatticeBending;
    let mesh = mobius(4, 9, 0.4).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let x: Vec<f64> = twisted(&mesh)
        .iter()
        .map(|v| v + 0.02 * rng.gen_range(-1.0..1.0))
        .collect();
    for b in LatticeBending::ALL {
        let model = LatticeModel::new(1.3, 0.02).with_bending(b);
        let parts_of = |terms| -> Vec<EnergyPart> {
            let e = model.energy(&mesh, terms);
            e.terms().iter().map(|t| t.term.role().part()).collect()
        };
        assert_eq!(
            parts_of(LatticeTerms::SpringsOnly),
            [EnergyPart::Stretching]
        );
        let bending_parts = parts_of(LatticeTerms::BendingOnly);
        assert!(!bending_parts.is_empty(), "{}", b.name());
        assert!(bending_parts.iter().all(|p| *p == EnergyPart::Bending));
        assert_eq!(
            parts_of(LatticeTerms::All).len(),
            1 + bending_parts.len(),
            "{}",
            b.name()
        );
        let scale = model.spring_stiffness * mesh.reference_area();
        let value = |terms| model.energy(&mesh, terms).value(&x) / scale;
        let e = model.energies(&mesh, &x);
        assert!(e.psi_s > 0.0 && e.psi_b > 0.0, "{}: {e:?}", b.name());
        assert_relative_eq!(
            e.psi_s,
            value(LatticeTerms::SpringsOnly),
            max_relative = 1e-12
        );
        assert_relative_eq!(
            e.psi_b,
            value(LatticeTerms::BendingOnly),
            max_relative = 1e-12
        );
        assert_relative_eq!(e.psi, value(LatticeTerms::All), max_relative = 1e-12);
        assert_relative_eq!(e.psi_s + e.psi_b, e.psi, max_relative = 1e-14);
    }
}

/// Each spring weighted by its relative stiffness (`rest.edge_stiffness`,
/// an inhomogeneous sheet): the assembled value against the direct sum
/// `Σ_e s_e k_l ½(|x_b − x_a| − l_e)²` over the mesh's edges, and the
/// assembled derivatives against finite differences, across the Möbius
/// seam. Fails if the stiffness is ignored (the homogeneous energy: the
/// direct sum differs by the factors), applied twice, or applied to the
/// wrong edge (the edges are grouped by stiffness, so a grouping that lost
/// the rest length's pairing with its edge shows here).
#[test]
fn each_spring_is_weighted_by_its_relative_stiffness() {
    let mut mesh = mobius(4, 9, 0.4).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    // three distinct factors, and rest lengths off the reference
    for (s, l) in mesh
        .rest
        .edge_stiffness
        .iter_mut()
        .zip(mesh.rest.edge_lengths.iter_mut())
    {
        *s = [0.5, 1.0, 2.0][rng.gen_range(0..3)];
        *l *= 1.0 + 0.05 * rng.gen_range(-1.0..1.0);
    }
    let (k_l, k_theta) = (1.3, 0.02);
    let model = LatticeModel::new(k_l, k_theta);
    let energy = model.energy(&mesh, LatticeTerms::SpringsOnly);
    let x: Vec<f64> = twisted(&mesh)
        .iter()
        .map(|v| v + 1e-2 * rng.gen_range(-1.0..1.0))
        .collect();
    let p = |v: usize| [x[3 * v], x[3 * v + 1], x[3 * v + 2]];
    let direct: f64 = mesh
        .mesh
        .edges()
        .iter()
        .zip(&mesh.rest.edge_lengths)
        .zip(&mesh.rest.edge_stiffness)
        .map(|((&[a, b], &l), &s)| {
            let (pa, pb) = (p(a), p(b));
            let r = ((pb[0] - pa[0]).powi(2) + (pb[1] - pa[1]).powi(2) + (pb[2] - pa[2]).powi(2))
                .sqrt();
            s * k_l * 0.5 * (r - l).powi(2)
        })
        .sum();
    let assembled = energy.value(&x);
    assert!(
        (assembled - direct).abs() <= 1e-12 * direct,
        "assembled {assembled}, direct {direct}"
    );
    let r = check_energy(&energy, &x, 1.0, 1e-6);
    assert!(r.gradient_error < 1e-6, "{r:?}");
    assert!(r.hessian_error < 1e-6, "{r:?}");
}

/// Stretchability `k = kθ/(w²k_l)` (paper eq. nondimParam_01) at values
/// where it is none of 0, ±1: `0.3/(0.5² · 2) = 0.6`, and the paper's
/// units (`w = 1`, `k_l = 1`) give back `k`. Fails for a formula with
/// `w` to the first power (1.2), `k_l` in the numerator (2.4), or a
/// constant (the cargo-mutants survivor `model.rs:80:9`).
#[test]
fn stretchability_is_k_theta_over_width_squared_times_k_l() {
    let k = LatticeModel::new(2.0, 0.3).stretchability(0.5);
    assert!((k - 0.6).abs() < 1e-15, "{k}");
    let paper = LatticeModel::from_stretchability(1e-3).stretchability(1.0);
    assert!((paper - 1e-3).abs() < 1e-18, "{paper}");
}

/// `LatticeTerms::name` is the scene name, as serde spells it (kebab-case):
/// `all`, `springs-only`, `bending-only` — each name read back by serde's
/// own deserialiser is its variant. Fails for a name that is not serde's
/// (e.g. `springs_only`, or the empty string of the cargo-mutants survivor
/// `model.rs:47:9`: not a variant) or two variants under one name.
#[test]
fn terms_names_are_the_scene_names_serde_reads() {
    use serde::de::value::{Error, StrDeserializer};
    use serde::Deserialize;
    let expected = ["all", "springs-only", "bending-only"];
    for (terms, name) in LatticeTerms::ALL.into_iter().zip(expected) {
        assert_eq!(terms.name(), name, "{terms:?}");
        let read = LatticeTerms::deserialize(StrDeserializer::<Error>::new(terms.name()));
        assert_eq!(read, Ok(terms), "{terms:?}");
    }
}

/// `with_bending` keeps both stiffnesses and swaps the interaction: from
/// the paper's angular springs to the dihedral ones and back. Fails for a
/// `with_bending` that ignores its argument (the unsampled cargo-mutants
/// survivor `model.rs:94:16`, the `bending` field deleted: `Self { ..self }`).
#[test]
fn with_bending_swaps_only_the_interaction() {
    use latcon_lattice::LatticeBending;
    let angular = LatticeModel::new(2.0, 0.3);
    assert_eq!(angular.bending, LatticeBending::Angular);
    let dihedral = angular.with_bending(LatticeBending::Dihedral);
    let expected = LatticeModel {
        spring_stiffness: 2.0,
        bending_stiffness: 0.3,
        bending: LatticeBending::Dihedral,
    };
    assert_eq!(dihedral, expected);
    assert_eq!(dihedral.with_bending(LatticeBending::Angular), angular);
}

/// Every hinge's unwrapped reference is the flat rhombus of two
/// equilateral triangles of side `r0` on either side of its edge, at any
/// spacing and across the Möbius seam: `|d − a| = |d − b| = r0` and `d`
/// on the other side of `ab` from `c` (signed areas of opposite sign).
/// Fails for a fourth point placed with `across` not scaled by the edge
/// length squared (the cargo-mutants survivor `/ → %`, equal to the true
/// value only at `r0 = 1`, where every earlier test ran).
#[test]
fn hinge_references_are_flat_rhombi_of_side_r0() {
    use latcon_lattice::dihedral_springs::hinge_references;
    for spacing in [0.5, 1.0, 1.7] {
        let mesh = mobius(4, 12, spacing).unwrap();
        let refs = hinge_references(&mesh);
        assert!(!refs.is_empty());
        let dist =
            |p: [f64; 2], q: [f64; 2]| ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
        let signed = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
            (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
        };
        for [a, b, c, d] in refs {
            for (p, q) in [(a, b), (a, c), (b, c), (a, d), (b, d)] {
                assert!(
                    (dist(p, q) / spacing - 1.0).abs() < 1e-12,
                    "spacing {spacing}"
                );
            }
            assert!(signed(a, b, c) * signed(a, b, d) < 0.0, "spacing {spacing}");
        }
    }
}

//! Tests of [`super`] (`sadowsky.rs`).

use super::*;
use crate::embed::embed;
use crate::embed::test_util::{dist, fd_jacobian, isometry_defect, max_abs3, max_diff};
use crate::mesh::{annulus, mobius, StripSize};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeMap;

const ASPECTS: [f64; 4] = [PI, 2.0 * PI, 4.0 * PI, 8.0 * PI];

fn band(a: f64) -> SadowskyBand {
    SadowskyBand::with_default_radius(a, 1.0).unwrap()
}

fn col(j: &[[f64; 2]; 3], c: usize) -> [f64; 3] {
    [j[0][c], j[1][c], j[2][c]]
}

fn mobius_band(a: f64, m: usize) -> (LatticeMesh, SadowskyBand) {
    let s = StripSize::from_aspect_ratio(a, m, 1.0).unwrap();
    let lm = mobius(s.rows, s.per_row, s.spacing).unwrap();
    let b = SadowskyBand::for_mesh(&lm, DEFAULT_RHO).unwrap();
    (lm, b)
}

#[test]
fn zone_entries_match_reference_values() {
    // sadowsky.md, w = 1, default r
    let cases = [
        (PI, [0.40614, 1.45333, 2.42222]),
        (8.0 * PI, [2.23873, 10.61631, 17.69386]),
    ];
    for (a, expect) in cases {
        let s = band(a).entries();
        for k in 0..3 {
            assert!((s[k] - expect[k]).abs() < 1e-5, "a={a}: {s:?}");
        }
    }
    // full precision from sadowsky.py (NumPy), a = 4π, w = 1, ρ = 0.5
    let s = band(4.0 * PI).entries();
    let py = [1.1915351184940022, 5.3803253232803945, 8.967208872133996];
    for k in 0..3 {
        assert!((s[k] - py[k]).abs() < 1e-12, "{s:?}");
    }
    // entries scale with the strip
    let s2 = SadowskyBand::with_default_radius(8.0 * PI * 2.5, 2.5)
        .unwrap()
        .entries();
    let s1 = band(8.0 * PI).entries();
    for k in 0..3 {
        assert!((s2[k] - 2.5 * s1[k]).abs() < 1e-12);
    }
}

#[test]
fn agrees_with_numpy_reference() {
    // (s, t, sadowsky.py region code, X) from reference/sadowsky.py,
    // w = 1, ρ = 0.5: one point per flat piece / zone
    type Sample = (f64, f64, i32, [f64; 3]);
    let cases: [(f64, &[Sample]); 2] = [
        (
            PI,
            &[
                (0.05, 0.3, 0, [0.05, 0.3, 0.08634679433527812]),
                (
                    0.5001064114979498,
                    -0.1,
                    10,
                    [
                        0.39000555161203315,
                        -0.03643323890685677,
                        0.00020934022324238521,
                    ],
                ),
                (
                    0.9297357306948546,
                    0.2,
                    1,
                    [0.4350044685560365, 0.48563322737236986, 0.0],
                ),
                (
                    1.5316423866276487,
                    0.35,
                    2,
                    [0.26395495115730516, 0.7318996821171089, -0.0863467943352781],
                ),
                (
                    1.9377793417242053,
                    -0.4,
                    2,
                    [-0.588632579229302, 0.755174761587831, -0.0863467943352781],
                ),
                (
                    2.516193633556651,
                    0.1,
                    12,
                    [
                        -0.4442327656336759,
                        0.0045963857456085295,
                        -0.08070726607628702,
                    ],
                ),
                (
                    3.0915926535897933,
                    -0.3,
                    3,
                    [
                        -0.05000000000000204,
                        0.29999999999999943,
                        0.08634679433527805,
                    ],
                ),
            ],
        ),
        (
            8.0 * PI,
            &[
                (0.05, 0.3, 0, [0.05, 0.3, 1.4334974224444037]),
                (
                    3.7987786977672275,
                    -0.1,
                    10,
                    [3.1609793612235184, 0.26823361864247525, 0.4482856148459726],
                ),
                (
                    6.427522874476994,
                    0.2,
                    1,
                    [2.2676001831500745, 2.6017324856456288, 0.0],
                ),
                (
                    11.916351435993914,
                    0.35,
                    11,
                    [-0.3469102870407195, 6.824822011841784, -0.8900151687803572],
                ),
                (
                    14.155084105684518,
                    -0.4,
                    2,
                    [-2.1157956747243505, 5.51639809270266, -1.4334974224444035],
                ),
                (
                    19.253901160182277,
                    0.1,
                    12,
                    [-4.08375093114247, 0.9363951966935847, -0.8825187994967092],
                ),
                (
                    25.082741228718344,
                    -0.3,
                    3,
                    [
                        -0.050000000000018474,
                        0.3000000000000093,
                        1.4334974224444026,
                    ],
                ),
            ],
        ),
    ];
    for (a, points) in cases {
        let b = band(a);
        for &(s, t, code, x) in points {
            let reg = match b.region([s, t]) {
                Region::Flat(j) => j as i32,
                Region::Zone(k) => 10 + k as i32,
            };
            assert_eq!(reg, code, "a={a} at ({s}, {t})");
            let err = max_abs3(b.map([s, t]), x);
            assert!(err < 1e-12, "a={a} at ({s}, {t}): {err:e}");
        }
    }
}

#[test]
fn default_radius_values() {
    let doc = [0.043, 0.139, 0.332, 0.717];
    let py = [
        0.04317339716763906,
        0.13939844203257645,
        0.3318485317624516,
        0.7167487112222019,
    ];
    for (i, &a) in ASPECTS.iter().enumerate() {
        let b = band(a);
        let r_max = (a - SQRT3) / (3.0 * SQRT3 * PI);
        assert!((b.r_max() - r_max).abs() < 1e-15);
        assert!((b.radius() - 0.5 * r_max).abs() < 1e-15);
        assert!((b.rho() - 0.5).abs() < 1e-15);
        assert!(
            (b.radius() - doc[i]).abs() < 5e-4,
            "a={a}: r={}",
            b.radius()
        );
        assert!((b.radius() - py[i]).abs() < 1e-14);
        let rk: Vec<f64> = b.zones().iter().map(|z| z.radius).collect();
        assert_eq!(rk, vec![b.radius(), b.radius(), 2.0 * b.radius()]);
    }
}

#[test]
fn short_strips_and_bad_radii_rejected() {
    assert_eq!(
        SadowskyBand::with_default_radius(SQRT3, 1.0).unwrap_err(),
        EmbedError::AspectRatioTooSmall {
            aspect_ratio: SQRT3
        }
    );
    assert!(matches!(
        SadowskyBand::with_default_radius(1.5, 1.0),
        Err(EmbedError::AspectRatioTooSmall { .. })
    ));
    assert!(matches!(
        SadowskyBand::new(1.0, 2.0, 0.01),
        Err(EmbedError::AspectRatioTooSmall { .. })
    ));
    let r_max = SadowskyBand::max_radius(PI, 1.0).unwrap();
    for r in [0.0, -0.01, r_max, 1.0001 * r_max, f64::NAN, f64::INFINITY] {
        assert!(
            matches!(
                SadowskyBand::new(PI, 1.0, r),
                Err(EmbedError::RadiusOutOfRange { .. })
            ),
            "r = {r}"
        );
    }
    for rho in [0.0, 1.0, 1.5, -0.5] {
        assert!(SadowskyBand::with_rho(PI, 1.0, rho).is_err(), "ρ = {rho}");
    }
    assert!(SadowskyBand::new(PI, 1.0, 0.9999 * r_max).is_ok());
    assert!(SadowskyBand::new(PI, 1.0, 1e-6).is_ok());
    assert!(matches!(
        SadowskyBand::new(0.0, 1.0, 0.01),
        Err(EmbedError::BadLength { .. })
    ));
    assert!(matches!(
        SadowskyBand::new(PI, f64::NAN, 0.01),
        Err(EmbedError::BadLength { .. })
    ));
    assert!(matches!(
        SadowskyBand::for_mesh(&annulus(4, 30, 0.1).unwrap(), 0.5),
        Err(EmbedError::NotMobius("annulus"))
    ));
}

#[test]
fn isometry_at_random_points() {
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    for &a in &ASPECTS {
        let b = band(a);
        let mut worst = 0.0f64;
        let mut hits: BTreeMap<Region, usize> = BTreeMap::new();
        for _ in 0..10_000 {
            let p = [rng.gen_range(0.0..a), rng.gen_range(-0.5..0.5)];
            *hits.entry(b.region(p)).or_default() += 1;
            worst = worst.max(isometry_defect(&b.jacobian(p)));
        }
        // every flat piece and zone was sampled
        assert_eq!(hits.len(), 7, "a={a}: {hits:?}");
        assert!(worst < 1e-12, "a={a}: max |JᵀJ − I| = {worst:e}");
    }
}

#[test]
fn jacobian_matches_central_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    let h = 1e-5;
    for &a in &ASPECTS {
        let b = band(a);
        let mut worst = 0.0f64;
        let mut n = 0;
        while n < 4000 {
            let p = [rng.gen_range(0.0..a), rng.gen_range(-0.5..0.5)];
            // central differences straddling a zone boundary see the jump
            // in curvature; stay 10 h away from them
            let near = b.zones().iter().any(|z| {
                let (d, _) = z.local(p);
                d.abs() < 10.0 * h || (d - z.extent()).abs() < 10.0 * h
            });
            if near {
                continue;
            }
            n += 1;
            worst = worst.max(max_diff(&b.jacobian(p), &fd_jacobian(&b, p, h)));
        }
        // truncation |X'''| h²/6 ≤ h²/(6r²); round-off ~ ε |X| / h
        let tol = h * h / (6.0 * b.radius().powi(2)) + 64.0 * f64::EPSILON * a / h;
        assert!(worst < tol, "a={a}: FD error {worst:e} (tol {tol:e})");
    }
}

#[test]
fn closes_as_a_mobius_band() {
    for &a in &ASPECTS {
        let b = band(a);
        let (mut wx, mut wj) = (0.0f64, 0.0f64);
        for i in 0..=1000 {
            let t = -0.5 + i as f64 / 1000.0;
            wx = wx.max(max_abs3(b.map([a, t]), b.map([0.0, -t])));
            let (jl, j0) = (b.jacobian([a, t]), b.jacobian([0.0, -t]));
            wj = wj.max(max_abs3(col(&jl, 0), col(&j0, 0)));
            let (u, v) = (col(&jl, 1), col(&j0, 1));
            wj = wj.max(max_abs3(u, [-v[0], -v[1], -v[2]]));
        }
        assert!(wx < 1e-12, "a={a}: closure {wx:e}");
        assert!(wj < 1e-12, "a={a}: seam Jacobian {wj:e}");
    }
}

#[test]
fn c1_across_zone_boundaries() {
    // zone k's formula meets piece k at d = 0 and piece k + 1 at d = π r_k
    for &a in &ASPECTS {
        let b = band(a);
        let mut worst = 0.0f64;
        for (k, z) in b.zones().iter().enumerate() {
            for (d, j) in [(0.0, k), (z.extent(), k + 1)] {
                for i in 0..=40 {
                    let q = -1.0 + i as f64 / 20.0;
                    let p = [
                        z.entry + d * z.normal[0] + q * z.generator[0],
                        d * z.normal[1] + q * z.generator[1],
                    ];
                    worst = worst.max(max_abs3(b.zone_map(k, p), b.piece_map(j, p)));
                    worst = worst.max(max_diff(&b.zone_jacobian(k, p), &b.piece_jacobian(j)));
                }
            }
        }
        assert!(worst < 1e-12, "a={a}: boundary mismatch {worst:e}");
    }
}

#[test]
fn flat_pieces_are_stacked_horizontal_layers() {
    for &a in &ASPECTS {
        let b = band(a);
        let r = b.radius();
        let heights = [2.0 * r, 0.0, -2.0 * r, 2.0 * r];
        for (j, &hz) in heights.iter().enumerate() {
            let (m, bj) = b.piece(j);
            assert!(m[2][0].abs() < 1e-15 && m[2][1].abs() < 1e-15, "piece {j}");
            assert!((bj[2] - hz).abs() < 1e-12, "piece {j}: z = {}", bj[2]);
        }
        let (m0, b0) = b.piece(0);
        let (m3, b3) = b.piece(3);
        assert_eq!(m0, [[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]);
        let flip = [[1.0, 0.0], [0.0, -1.0], [0.0, 0.0]];
        assert!(max_diff(&m3, &flip) < 1e-15, "M_3 = {m3:?}");
        assert!(max_abs3([b3[0] + a, b3[1], b3[2]], b0) < 1e-12);
        for z in b.zones() {
            let n = z.layer_normal;
            assert!(n[0].abs() < 1e-15 && n[1].abs() < 1e-15 && (n[2].abs() - 1.0).abs() < 1e-15);
        }
    }
}

#[test]
fn margins_match_closed_forms() {
    for &a in &ASPECTS {
        let b = band(a);
        let r = b.radius();
        let g = b.margins();
        let base = (a - SQRT3) / 3.0;
        assert!((g.seam_start - g.seam_end).abs() < 1e-12);
        assert!((g.seam_start + g.seam_end - (base - SQRT3 * PI * r)).abs() < 1e-12);
        assert!((g.gap_ab - (base - 2.0 * PI / SQRT3 * r)).abs() < 1e-12);
        assert!((g.gap_bc - (base - SQRT3 * PI * r)).abs() < 1e-12);
        assert!(g.z_closure.abs() < 1e-12);
        assert!(g.seam_start > 0.0 && g.gap_ab > 0.0 && g.gap_bc > 0.0);
        // at r = r_max pieces A and C lose their straight edges, B does not
        let edge = SadowskyBand::unchecked(a, 1.0, b.r_max(), b.r_max()).unwrap();
        let e = edge.margins();
        assert!((e.seam_start + e.seam_end).abs() < 1e-12 && e.gap_bc.abs() < 1e-12);
        assert!(e.gap_ab > 0.0);
    }
}

#[test]
fn lattice_springs_in_flat_pieces_at_rest() {
    for &(a, m) in &[(PI, 8), (2.0 * PI, 8), (4.0 * PI, 16), (8.0 * PI, 8)] {
        let (lm, b) = mobius_band(a, m);
        let r0 = lm.spacing;
        let x = embed(&lm, &b);
        let (mut worst, mut n_flat, mut n_seam) = (0.0f64, 0, 0);
        for (e, &[va, vb]) in lm.mesh.edges().iter().enumerate() {
            let [pa, pb] = lm.rest.edge_reference[e];
            let mid = [0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1])];
            let reg = b.region(pa);
            let seam = lm.reference[va] != pa || lm.reference[vb] != pb;
            if seam {
                n_seam += 1;
                // the seam lies in the middle of piece A
                assert!(matches!(reg, Region::Flat(0) | Region::Flat(3)));
            }
            if !matches!(reg, Region::Flat(_)) || b.region(pb) != reg || b.region(mid) != reg {
                continue;
            }
            n_flat += 1;
            worst = worst.max((dist(x[va], x[vb]) - r0).abs());
        }
        // one E–W seam edge per row, one diagonal per row gap
        assert_eq!(n_seam, 2 * m + 1, "a={a}: seam edges");
        assert!(n_flat > lm.mesh.n_edges() / 2);
        assert!(worst < 1e-12, "a={a}: flat spring error {worst:e}");
    }
}

#[test]
fn lattice_springs_in_bend_zones_are_helix_chords() {
    let (lm, b) = mobius_band(4.0 * PI, 16);
    let r0 = lm.spacing;
    let x = embed(&lm, &b);
    let (mut worst_chord, mut longest, mut worst_short) = (0.0f64, 0.0f64, 0.0f64);
    let mut n_zone = 0;
    for (e, &[va, vb]) in lm.mesh.edges().iter().enumerate() {
        let [pa, pb] = lm.rest.edge_reference[e];
        let l = dist(x[va], x[vb]);
        longest = longest.max(l - r0);
        let mid = [0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1])];
        let Region::Zone(k) = b.region(pa) else {
            continue;
        };
        if b.region(pb) != Region::Zone(k) || b.region(mid) != Region::Zone(k) {
            continue;
        }
        n_zone += 1;
        // exact chord of the cylinder: |ΔX|² = Δq² + (2 r_k sin(Δd/2r_k))²
        let z = &b.zones()[k];
        let ((da, qa), (db, qb)) = (z.local(pa), z.local(pb));
        let chord = (qb - qa).hypot(2.0 * z.radius * ((db - da) / (2.0 * z.radius)).sin());
        worst_chord = worst_chord.max((l - chord).abs());
        if k < 2 {
            worst_short = worst_short.max(1.0 - l / r0);
        }
    }
    assert!(n_zone > 100);
    assert!(worst_chord < 1e-12, "chord formula {worst_chord:e}");
    assert!(longest < 1e-12, "a spring longer than r0 by {longest:e}");
    let estimate = (r0 / b.radius()).powi(2) / 24.0;
    let ratio = worst_short / estimate;
    // lattice edges meet ν_k at 30° or 90°: cos⁴30° = 0.5625
    assert!(
        (0.5..2.0).contains(&ratio),
        "shortening {worst_short:e} vs {estimate:e}"
    );
}

/// Over all vertex pairs: (shortest spring, closest non-neighbours,
/// closest pair at intrinsic distance ≥ π r), all in 3D.
fn closest_pairs(lm: &LatticeMesh, b: &SadowskyBand) -> (f64, f64, f64) {
    let x = embed(lm, b);
    let (l, far) = (b.length(), PI * b.radius());
    let (mut edge, mut other, mut distant) = (f64::INFINITY, f64::INFINITY, f64::INFINITY);
    for i in 0..lm.n_vertices() {
        let nb = lm.mesh.vertex_neighbours(i);
        let p = lm.reference[i];
        for j in (i + 1)..lm.n_vertices() {
            let d = dist(x[i], x[j]);
            if nb.contains(&j) {
                edge = edge.min(d);
                continue;
            }
            other = other.min(d);
            // intrinsic distance on the band: nearest copy under the glide
            let q = lm.reference[j];
            let intrinsic = [(q[0], q[1]), (q[0] + l, -q[1]), (q[0] - l, -q[1])]
                .iter()
                .map(|&(u, v)| (p[0] - u).hypot(p[1] - v))
                .fold(f64::INFINITY, f64::min);
            if intrinsic >= far {
                distant = distant.min(d);
            }
        }
    }
    (edge, other, distant)
}

#[test]
fn lattice_layers_stay_apart() {
    // a = 4π, m = 16: r ≈ 4.6 r0, layers 2r ≈ 9.2 r0 apart
    let (lm, b) = mobius_band(4.0 * PI, 16);
    let r0 = lm.spacing;
    let (edge, other, distant) = closest_pairs(&lm, &b);
    // no two vertices closer than r0/2 unless neighbours (measured: the
    // closest non-neighbours are second neighbours, 1.72 r0 ≈ √3 r0)
    assert!(other > 0.5 * r0, "non-neighbours {other} apart (r0 = {r0})");
    assert!(edge > 0.99 * r0, "shortest spring {edge}");
    // points at intrinsic distance ≥ πr (across a half-cylinder or
    // between layers) are at least the layer gap 2r apart
    assert!(
        distant >= 2.0 * b.radius() - 1e-12,
        "{distant} < 2r = {}",
        2.0 * b.radius()
    );
}

#[test]
fn tight_band_at_a_pi_is_not_stress_free() {
    // sadowsky.md, "What to expect": at a = π the default bend radius is
    // below the lattice spacing, so bent-zone springs are far from rest
    // and the layers are less than a spacing apart
    let (lm, b) = mobius_band(PI, 8);
    let r0 = lm.spacing;
    assert!(
        PI * b.radius() < r0,
        "zone width π r = {} vs r0 = {r0}",
        PI * b.radius()
    );
    assert!(2.0 * b.radius() < r0);
    let (edge, other, distant) = closest_pairs(&lm, &b);
    // measured: shortest spring 0.788 r0, closest non-neighbours 0.779 r0
    assert!(
        edge < 0.9 * r0 && edge > 0.5 * r0,
        "shortest spring {} r0",
        edge / r0
    );
    assert!(other > 0.5 * r0, "non-neighbours {} r0 apart", other / r0);
    // still no layer passes through another at the start
    assert!(distant >= 2.0 * b.radius() - 1e-12);
}

//! Tests of the claim evaluators, on hand-built case rows.

use super::*;
use crate::cases::{ContinuumParts, Energies, PaperCounts, ShapeData};
use crate::convergence::{AtK, Level, PairDistance, Sequence};

/// A usable equilibrium at `(a/π, k)` on `m = 8` with `Ψ`.
fn case(a_pi: u32, k: f64, psi: f64) -> CaseRow {
    CaseRow {
        sweep: "main".into(),
        id: format!("lattice_sadowsky_m8_a{a_pi}pi_k{k:e}"),
        model: crate::sweep::grid::SweepModel::Lattice,
        start: latcon_scene::StartShape::Sadowsky,
        method: Some(latcon::minimise::Method::Newton),
        m: 8,
        n_l: (a_pi as f64 * std::f64::consts::PI * 3f64.sqrt() * 4.0).round() as usize,
        a_pi,
        a: a_pi as f64 * std::f64::consts::PI,
        k,
        stop: Some(latcon::minimise::StopReason::ConvergedGradient),
        converged: true,
        stable: Some(true),
        lattice: Some(Energies {
            psi,
            psi_s: 0.01 * psi,
            psi_b: 0.99 * psi,
        }),
        ..Default::default()
    }
}

fn not_converged(mut r: CaseRow) -> CaseRow {
    r.converged = false;
    r.stop = Some(latcon::minimise::StopReason::MaxIterations);
    r
}

fn refs(rows: &[CaseRow]) -> Vec<&CaseRow> {
    rows.iter().collect()
}

/// Ψ = C(a) k^0.9: Ψ/k decreasing in k, Ψ increasing, Ψ decreasing in a.
fn grid(exponent: f64) -> Vec<CaseRow> {
    let mut rows = Vec::new();
    for a in [1, 2, 4] {
        for k in [1e-6, 1e-4, 1e-2, 1e-1, 1.0] {
            rows.push(case(a, k, k.powf(exponent) / a as f64));
        }
    }
    rows
}

#[test]
fn psi_s_fraction_holds_fails_inconclusive() {
    let mut rows = grid(0.9); // Ψ_s = 1 % of Ψ everywhere
    let c = psi_s_fraction(&refs(&rows), Some((4, 0.0098)));
    assert_eq!(c.verdict, Verdict::Holds, "{}", c.reason);
    assert!(
        c.reason.contains("Richardson limit at a = 4π: 0.98 %"),
        "{}",
        c.reason
    );
    // a finer mesh at a = π with 0.3 %: the finest decides, and fails
    let mut fine = case(1, 1e-6, 1e-6);
    fine.m = 16;
    fine.n_l = 44;
    fine.id = "fine".into();
    fine.lattice.as_mut().unwrap().psi_s = 3e-9;
    rows.push(fine);
    let c = psi_s_fraction(&refs(&rows), None);
    assert_eq!(c.verdict, Verdict::Fails, "{}", c.reason);
    assert!(
        c.reason.contains("a = π (N_l = 44): 0.30 % (outside)"),
        "{}",
        c.reason
    );
    assert!(
        c.reason
            .contains("falls with resolution: 1.00 % (N_l = 22) → 0.30 % (N_l = 44)"),
        "{}",
        c.reason
    );
    // ...unless it did not converge: the coarser one is inside, but the
    // finer mesh leaves it undecided
    let n = rows.len();
    rows[n - 1] = not_converged(rows[n - 1].clone());
    let c = psi_s_fraction(&refs(&rows), None);
    assert_eq!(c.verdict, Verdict::Inconclusive, "{}", c.reason);
    assert!(
        c.reason.contains("1 finer mesh(es) not usable"),
        "{}",
        c.reason
    );
    // no usable case at one a: inconclusive
    let mut rows = grid(0.9);
    rows[0] = not_converged(rows[0].clone());
    let c = psi_s_fraction(&refs(&rows), None);
    assert_eq!(c.verdict, Verdict::Inconclusive, "{}", c.reason);
    assert!(psi_s_fraction(&[], None).verdict == Verdict::Inconclusive);
}

#[test]
fn psi_against_a_below_and_above_kc() {
    // below k_c Ψ ∝ 1/a (falls 50 % from π to 2π); above: rises 5 %
    let mut rows = grid(0.9);
    for r in rows.iter_mut().filter(|r| r.k > K_C) {
        let base = r.k.powf(0.9);
        r.lattice.as_mut().unwrap().psi = base * (1.0 + 0.05 * (r.a_pi as f64 - 1.0));
    }
    let c = psi_decreases_with_a(&refs(&rows), None);
    assert_eq!(c.verdict, Verdict::Holds, "{}", c.reason);
    assert_eq!(c.measured, Datum::from("2/2 series hold"), "k = 1e-6, 1e-4");
    let c = psi_increases_with_a(&refs(&rows));
    assert_eq!(c.verdict, Verdict::Holds, "{}", c.reason);
    assert!(
        c.reason
            .contains("k = 1e-1: Ψ rises by 5.0 % (below k_c it falls by ≥ 50.0 %)"),
        "{}",
        c.reason
    );
    // the original grid: Ψ falls with a above k_c too
    let rows2 = grid(0.9);
    let c = psi_increases_with_a(&refs(&rows2));
    assert_eq!(c.verdict, Verdict::Fails);
    assert!(
        c.reason.contains("falls from a = π to 2π by 50.0 %"),
        "{}",
        c.reason
    );
    // a strong rise (60 % > 50 %) is not "weak"
    let mut rows3 = rows.clone();
    for r in rows3.iter_mut().filter(|r| r.k > K_C && r.a_pi == 2) {
        r.lattice.as_mut().unwrap().psi = r.k.powf(0.9) * 1.6;
    }
    let c = psi_increases_with_a(&refs(&rows3));
    assert_eq!(c.verdict, Verdict::Fails);
    assert!(c.reason.contains("not weakly"), "{}", c.reason);
    // a non-converged case: inconclusive
    let i = rows.iter().position(|r| r.k == 1.0 && r.a_pi == 2).unwrap();
    rows[i] = not_converged(rows[i].clone());
    assert_eq!(
        psi_increases_with_a(&refs(&rows)).verdict,
        Verdict::Inconclusive
    );
    let j = rows
        .iter()
        .position(|r| r.k == 1e-4 && r.a_pi == 4)
        .unwrap();
    rows[j] = not_converged(rows[j].clone());
    assert_eq!(
        psi_decreases_with_a(&refs(&rows), None).verdict,
        Verdict::Inconclusive
    );
    // Ψ rising with a below k_c fails
    let mut rows4 = grid(0.9);
    rows4[0].lattice.as_mut().unwrap().psi = 1e-9;
    assert_eq!(
        psi_decreases_with_a(&refs(&rows4), None).verdict,
        Verdict::Fails
    );
}

/// The paper-resolution sweep's bands have one `N_l` and an `m` that
/// varies with `a` (64, 32, 16 at π, 2π, 4π): the claims along `a` compare
/// them as one series. Fails for a grouping by `m` (every `m` then has one
/// `a`: "no k below k_c with two or more a", inconclusive), and for one
/// that mixes the sweeps (the `m = 8` series of `main` is its own).
#[test]
fn claims_along_a_read_the_paper_resolution_sweep_as_one_series() {
    let mut rows = grid(0.9);
    for r in rows.iter_mut() {
        r.sweep = crate::plan::PAPER_RESOLUTION.into();
        r.m = 64 / r.a_pi as usize;
        r.n_l = 174;
        if r.k > K_C {
            r.lattice.as_mut().unwrap().psi = r.k.powf(0.9) * (1.0 + 0.05 * (r.a_pi as f64 - 1.0));
        }
    }
    let c = psi_decreases_with_a(&refs(&rows), None);
    assert_eq!(c.verdict, Verdict::Holds, "{}", c.reason);
    assert_eq!(c.measured, Datum::from("2/2 series hold"), "k = 1e-6, 1e-4");
    let c = psi_increases_with_a(&refs(&rows));
    assert_eq!(c.verdict, Verdict::Holds, "{}", c.reason);
    assert!(c.reason.contains("N_l > 173, k = 1e-1"), "{}", c.reason);
    // with main's m = 8 series beside it: two series per k
    let mut both = rows.clone();
    both.extend(grid(0.9).into_iter().filter(|r| r.k < K_C));
    let c = psi_decreases_with_a(&refs(&both), None);
    assert_eq!(c.measured, Datum::from("4/4 series hold"), "{}", c.reason);
}

fn paper(kp: usize, kz: usize, tp: usize, tz: usize, sw: usize) -> PaperCounts {
    PaperCounts {
        curvature_peaks: kp,
        curvature_zeros: kz,
        torsion_peaks: tp,
        torsion_zeros: tz,
        switching_points: sw,
    }
}

#[test]
fn centreline_counts_claim() {
    let mut rows = vec![case(1, 1e-6, 1.0), case(2, 1e-6, 1.0), case(2, 1e-3, 1.0)];
    for r in &mut rows {
        r.paper_counts = Some(paper(2, 1, 2, 3, 1));
    }
    rows[2].paper_counts = Some(paper(0, 0, 0, 0, 0)); // k = 1e-3: not part of the claim
    let c = centreline_counts(&refs(&rows));
    assert_eq!(c.verdict, Verdict::Holds, "{}", c.reason);
    assert_eq!(c.numbers.rows.len(), 2);
    rows[1].paper_counts = Some(paper(2, 1, 3, 2, 0));
    let c = centreline_counts(&refs(&rows));
    assert_eq!(c.verdict, Verdict::Fails);
    assert!(
        c.reason.contains("τ 3 peaks / 2 zeros, 0 switching"),
        "{}",
        c.reason
    );
    rows[1].paper_counts = Some(paper(2, 1, 2, 3, 1));
    rows[0] = not_converged(rows[0].clone());
    assert_eq!(
        centreline_counts(&refs(&rows)).verdict,
        Verdict::Inconclusive
    );
    // an even number of switching points fails
    rows[0] = case(1, 1e-6, 1.0);
    rows[0].paper_counts = Some(paper(2, 1, 2, 3, 2));
    assert_eq!(centreline_counts(&refs(&rows)).verdict, Verdict::Fails);
}

fn level(n_l: usize, psi: f64, kl2: f64, tl2: f64) -> Level {
    Level {
        m: n_l * 8 / 87,
        n_l,
        a: 12.557,
        id: format!("m{n_l}"),
        usable: true,
        why_not: None,
        psi,
        psi_s: 0.01 * psi,
        psi_b: 0.99 * psi,
        kappa_max: 1.0,
        kappa_l2: kl2,
        tau_max: 1.0,
        tau_l2: tl2,
        centreline_distance: None,
        iterations: 10,
        wall_time: 1.0,
    }
}

fn conv(psi: [f64; 4], kl2: f64, shape: f64) -> ConvergenceStudy {
    let n = [87, 174, 261, 348];
    let levels: Vec<Level> = (0..4)
        .map(|i| level(n[i], psi[i], if i == 3 { kl2 } else { 1.0 }, 1.0))
        .collect();
    let at = |k: f64| AtK {
        k,
        levels: levels.clone(),
        sequences: vec![Sequence {
            quantity: "psi".into(),
            n_l: n.to_vec(),
            values: psi.to_vec(),
            order: None,
            note: String::new(),
            orders: vec![],
            limit: None,
            error_estimates: vec![None; 4],
            last_relative_change: None,
            limit_uncertainty: None,
        }],
        notes: vec![],
        distances: vec![PairDistance {
            n_l_a: 174,
            n_l_b: 348,
            rms: shape,
        }],
    };
    ConvergenceStudy {
        a_pi: 4,
        per_k: vec![at(1e-6), at(1e-3)],
        a_spread: 0.0,
    }
}

#[test]
fn mesh_convergence_claim() {
    let c = mesh_converged(Some(&conv([1.1, 1.01, 1.005, 1.003], 1.01, 0.001)));
    assert_eq!(c.verdict, Verdict::Holds, "{}", c.reason);
    assert_eq!(c.numbers.rows.len(), 2);
    // Ψ changes by 2 %
    let c = mesh_converged(Some(&conv([1.1, 1.02, 1.01, 1.0], 1.01, 0.001)));
    assert_eq!(c.verdict, Verdict::Fails);
    assert!(c.reason.contains("Ψ changes by 2.00 %"), "{}", c.reason);
    // the curvature changes by 10 %
    let c = mesh_converged(Some(&conv([1.1, 1.01, 1.005, 1.003], 1.1, 0.001)));
    assert_eq!(c.verdict, Verdict::Fails);
    // the centreline moves
    let c = mesh_converged(Some(&conv([1.1, 1.01, 1.005, 1.003], 1.01, 0.05)));
    assert_eq!(c.verdict, Verdict::Fails);
    assert!(c.reason.contains("moves by 0.050 w"), "{}", c.reason);
    // the study stops at N_l = 261: inconclusive
    let mut s = conv([1.1, 1.01, 1.005, 1.003], 1.01, 0.001);
    for at in &mut s.per_k {
        at.levels[3].usable = false;
    }
    let c = mesh_converged(Some(&s));
    assert_eq!(c.verdict, Verdict::Inconclusive, "{}", c.reason);
    assert!(c.reason.contains("do not span"), "{}", c.reason);
    assert_eq!(mesh_converged(None).verdict, Verdict::Inconclusive);
}

fn shaped(mut r: CaseRow, flatness: f64, hole: f64, crossings: usize) -> CaseRow {
    r.shape = Some(ShapeData {
        flatness,
        hole,
        winding: 1,
        ..Default::default()
    });
    r.self_intersections = crossings;
    r
}

#[test]
fn collapsed_bands_at_pi() {
    let (k1, k2, k3) = (0.1, 10f64.powf(-2.0 / 3.0), 10f64.powf(-1.0 / 3.0));
    let rows = vec![
        shaped(case(1, k1, 1.0), 0.3, 0.0, 40),
        shaped(case(1, k2, 1.0), 0.2, 0.0, 12),
        shaped(case(1, k3, 1.0), 0.01, 0.2, 0),
    ];
    let c = self_intersecting_at_pi(&refs(&rows));
    assert_eq!(c.verdict, Verdict::Holds, "{}", c.reason);
    assert_eq!(c.measured, Datum::from("40 pairs, 12 pairs"));
    let c = flat_annulus_at_pi(&refs(&rows));
    assert_eq!(c.verdict, Verdict::Holds, "{}", c.reason);
    // not self-intersecting at one k: fails; not converged: inconclusive
    let mut r2 = rows.clone();
    r2[1].self_intersections = 0;
    assert_eq!(self_intersecting_at_pi(&refs(&r2)).verdict, Verdict::Fails);
    r2[1] = not_converged(rows[1].clone());
    assert_eq!(
        self_intersecting_at_pi(&refs(&r2)).verdict,
        Verdict::Inconclusive
    );
    // a band that is not flat, or has no hole, is no flat annulus
    let mut r3 = rows.clone();
    r3[2] = shaped(case(1, k3, 1.0), 0.2, 0.2, 0);
    assert_eq!(flat_annulus_at_pi(&refs(&r3)).verdict, Verdict::Fails);
    r3[2] = shaped(case(1, k3, 1.0), 0.01, 0.0, 0);
    assert_eq!(flat_annulus_at_pi(&refs(&r3)).verdict, Verdict::Fails);
    r3[2] = case(1, k3, 1.0); // no shape on disk
    assert_eq!(
        flat_annulus_at_pi(&refs(&r3)).verdict,
        Verdict::Inconclusive
    );
    assert_eq!(flat_annulus_at_pi(&[]).verdict, Verdict::Inconclusive);
}

fn with_energies(
    mut r: CaseRow,
    lat_b: f64,
    si_b: f64,
    ex_b: f64,
    lat_s: f64,
    area: f64,
    stvk: f64,
) -> CaseRow {
    r.lattice = Some(Energies {
        psi: lat_b + lat_s,
        psi_s: lat_s,
        psi_b: lat_b,
    });
    let parts = |b: f64| ContinuumParts {
        psi: b,
        psi_s: 0.0,
        psi_b: b,
        psi_b_h2: 0.9 * b,
        psi_b_k: 0.1 * b,
    };
    r.shape = Some(ShapeData {
        bending_si: parts(si_b),
        bending_exact: parts(ex_b),
        psi_s_area: area,
        psi_s_stvk: stvk,
        ..Default::default()
    });
    r
}

#[test]
fn continuum_comparisons() {
    let rows = vec![
        with_energies(case(1, 1e-6, 1.0), 1.0, 2.0, 1.03, 0.01, 0.004, 0.0098),
        with_energies(case(2, 1e-2, 1.0), 1.0, 1.96, 0.98, 0.1, 0.05, 0.105),
        // above 10^(-5/3): not part of the bending verdict
        with_energies(case(1, 1e-1, 1.0), 1.0, 5.0, 3.0, 1.0, 0.6, 1.02),
    ];
    let c = bending_agreement(&refs(&rows), ModuliUsed::LatticeExact);
    assert_eq!(c.verdict, Verdict::Holds, "{}", c.reason);
    assert!(
        c.reason.contains("+3.0 % at a = π, k = 1e-6"),
        "{}",
        c.reason
    );
    assert!(
        c.reason.contains("above 10^(-5/3) the largest is +200.0 %"),
        "{}",
        c.reason
    );
    assert_eq!(c.measured, Datum::from(1.03));
    let c = bending_agreement(&refs(&rows), ModuliUsed::Si);
    assert_eq!(c.verdict, Verdict::Fails, "{}", c.reason);
    assert!(c.reason.contains("+100.0 %"), "{}", c.reason);
    // a non-converged small-k case leaves it inconclusive
    let mut r2 = rows.clone();
    r2.push(not_converged(with_energies(
        case(4, 1e-4, 1.0),
        1.0,
        2.0,
        1.0,
        0.1,
        0.05,
        0.1,
    )));
    assert_eq!(
        bending_agreement(&refs(&r2), ModuliUsed::LatticeExact).verdict,
        Verdict::Inconclusive
    );

    let c = area_stretch_below_lattice(&refs(&rows));
    assert_eq!(c.verdict, Verdict::Holds, "{}", c.reason);
    assert_eq!(c.measured, Datum::from("0.400 – 0.600"));
    let c = stvk_closes_gap(&refs(&rows));
    assert_eq!(c.verdict, Verdict::Holds, "{}", c.reason);
    // the area law above the lattice somewhere: fails; StVK 20 % off: fails
    let mut r3 = rows.clone();
    r3[0] = with_energies(case(1, 1e-6, 1.0), 1.0, 2.0, 1.0, 0.01, 0.011, 0.012);
    assert_eq!(
        area_stretch_below_lattice(&refs(&r3)).verdict,
        Verdict::Fails
    );
    let c = stvk_closes_gap(&refs(&r3));
    assert_eq!(c.verdict, Verdict::Fails);
    assert!(c.reason.contains("worst 1.200"), "{}", c.reason);
    assert_eq!(
        area_stretch_below_lattice(&refs(&r2)).verdict,
        Verdict::Inconclusive
    );
    assert_eq!(stvk_closes_gap(&refs(&r2)).verdict, Verdict::Inconclusive);
    assert_eq!(stvk_closes_gap(&[]).verdict, Verdict::Inconclusive);
}

#[test]
fn combine_and_rows() {
    use Verdict::*;
    assert_eq!(combine(&[Holds, Holds]), Holds);
    assert_eq!(combine(&[Holds, Inconclusive]), Inconclusive);
    assert_eq!(combine(&[Inconclusive, Fails]), Fails);
    assert_eq!(combine(&[]), Inconclusive);
    let rows = grid(0.9);
    let all = evaluate_all(&refs(&rows), &refs(&rows), None, None);
    assert_eq!(all.len(), 11);
    let mut ids: Vec<&str> = all.iter().map(|c| c.id.as_str()).collect();
    ids.sort();
    ids.dedup();
    assert_eq!(ids.len(), 11);
    for c in &all {
        let r = c.check_row();
        assert_eq!(r.pass, c.verdict == Holds);
        assert!(!c.reason.is_empty(), "{}", c.id);
    }
}

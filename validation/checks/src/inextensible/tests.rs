//! Tests of the inextensible-limit verdicts that can fail, on synthetic
//! points with known exponents (no minimisation): each names the wrong
//! input or implementation it catches.

use super::summaries::*;
use super::verdicts::*;
use super::*;

fn ribbon(a: f64, w_over_s: f64) -> RibbonPoint {
    RibbonPoint {
        aspect_ratio: a,
        nodes: 48,
        sadowsky: 0.48,
        sadowsky_fine: 0.475,
        sadowsky_limit: 0.47,
        wunderlich: Some(0.48 * w_over_s),
        wunderlich_limit: 0.47 * w_over_s,
        converged: true,
        seconds: 0.0,
        seconds_sadowsky: 0.0,
        seconds_sadowsky_fine: 0.0,
        seconds_wunderlich: None,
        profile_wunderlich: None,
        profile_sadowsky: None,
    }
}

fn point(k: f64, ratio: f64) -> LatticePoint {
    LatticePoint {
        rows: 8,
        per_row: 87,
        aspect_ratio: 12.5,
        stretchability: k,
        psi_b_over_k: 0.47 * ratio,
        stretch_fraction: k,
        converged: true,
        iterations: 10,
        ratio_wunderlich: ratio,
        ratio_sadowsky: ratio * 1.03,
        seconds: 0.0,
        rulings_wunderlich: None,
        rulings_sadowsky: None,
    }
}

fn params() -> LimitParams {
    LimitParams {
        aspect_ratios: aspect_ratios(false),
        stretchabilities: decades(1e-7),
        rows: 8,
        fine_rows: 12,
        nodes: 48,
        gradient_tolerance: 1e-8,
        continuum_aspects: 1,
        mutant: None,
    }
}

/// An `a` whose ratios are `1 − c k^p` (or `1 + c k^p`).
fn aspect(label: &str, ratio: impl Fn(f64) -> f64, w_over_s: f64) -> AspectLimit {
    let points = decades(1e-7)
        .into_iter()
        .map(|k| point(k, ratio(k)))
        .collect();
    AspectLimit {
        label: label.into(),
        nominal: 12.5,
        ribbon: ribbon(12.5, w_over_s),
        points,
        missing: Vec::new(),
        fine: None,
        continuum: None,
        mesh_order: None,
        exponent_wunderlich: None,
        exponent_sadowsky: None,
        resolution_limited: None,
    }
}

/// `|1 − ratio| = c k^p` exactly, from either side of 1: the fit returns
/// `p`. Catches fitting `ln ratio` instead of `ln|1 − ratio|`, a slope
/// in `log10` against `ln`, and a fit of `1/k`.
#[test]
fn the_fitted_exponent_recovers_a_known_power() {
    let ks = decades(1e-7);
    for (p, c, sign) in [(0.5, 3.0, 1.0), (1.0, 40.0, -1.0), (0.3, 0.8, 1.0)] {
        let r: Vec<f64> = ks.iter().map(|k| 1.0 - sign * c * k.powf(p)).collect();
        let fit = fitted_exponent(&ks, &r).unwrap();
        // `1 − ratio` loses digits to cancellation: ~1e-16 / (c k^p)
        assert!((fit - p).abs() < 1e-8, "p = {p}: fitted {fit}");
    }
    // fewer than three points: no exponent
    assert!(fitted_exponent(&ks[..2], &[0.9, 0.99]).is_none());
    // a series that crosses 1 has no exponent (the quick report's
    // Sadowsky ratios 0.974 → 1.0225 gave "p = 0.45")
    assert!(changes_sign(&[0.8182, 0.9744, 1.0225]));
    assert!(!changes_sign(&[0.7874, 0.9377, 0.984]));
    assert!(fitted_exponent(&ks[..3], &[0.8182, 0.9744, 1.0225]).is_none());
}

/// A negative mesh order (the finer mesh moves the smallest k's ratio
/// away from 1, as in the quick report: 0.984 at m = 4, order −0.56)
/// makes a converging coarse series inconclusive, not a pass; a positive
/// one leaves the verdict to the exponent.
#[test]
fn a_negative_mesh_order_makes_the_verdict_inconclusive() {
    let mut a = aspect("4π", |k| 1.0 - 30.0 * k.powf(0.7), 1.029);
    a.exponent_wunderlich = Some(0.7);
    a.mesh_order = Some(-0.56);
    let v = verdict(&a);
    assert_eq!(v.verdict, Verdict::Inconclusive, "{v:?}");
    assert!(v.note.contains("mesh order -0.56"), "{}", v.note);
    a.mesh_order = Some(0.9);
    assert_eq!(verdict(&a).verdict, Verdict::Holds);
    // and a series crossing 1 says why it has no exponent
    let mut crossing = aspect("4π", |k| 1.0 - 2.0 * (k.log10() + 4.0), 1.029);
    crossing.exponent_wunderlich = None;
    let v = verdict(&crossing);
    assert!(v.note.contains("changes sign"), "{}", v.note);
}

/// Richardson with order 2 recovers `f0` from `f0 + c h²` exactly.
#[test]
fn richardson_is_exact_on_a_pure_second_order_error() {
    let (f0, c, h) = (0.4726, 3.1, 0.25);
    let got = richardson(f0 + c * h * h, f0 + c * h * h / 4.0, 2.0);
    assert!((got - f0).abs() < 1e-15, "{got}");
}

/// Converging ratios hold at every `a` and the conclusion says so with
/// the fitted numbers; the same section fed ratios that move away from 1
/// as `k` falls (the mutant input: `|1 − ratio| ∝ k^{-0.3}`), or that stay
/// at 0.5 (the SI's μ, twice the true-area one, as `D`), flips: the
/// verdict fails and the sentence names that `a`. Catches a fixed
/// conclusion string and a verdict that ignores the exponent's sign.
#[test]
fn the_conclusion_flips_when_the_ratios_diverge() {
    let good = vec![
        aspect("4π", |k| 1.0 - 30.0 * k.powf(0.7), 1.029),
        aspect("30", |k| 1.0 + 5.0 * k.powf(0.5), 1.0095),
    ];
    let r = assemble(params(), good, 0.0);
    assert!(
        r.results.iter().all(|c| c.verdict == Verdict::Holds),
        "{:?}",
        r.results
    );
    assert!(
        r.conclusion.contains("converges to the finite-width"),
        "{}",
        r.conclusion
    );
    assert!(r.conclusion.contains("4π (p = 0.70)"), "{}", r.conclusion);
    assert!(
        r.conclusion.contains("decreasing with a"),
        "{}",
        r.conclusion
    );

    for bad in [
        aspect("30", |k| 1.0 - 0.01 * k.powf(-0.3), 1.0095),
        aspect("30", |k| 0.5 - 0.2 * k.powf(0.5), 1.0095),
    ] {
        let mixed = vec![aspect("4π", |k| 1.0 - 30.0 * k.powf(0.7), 1.029), bad];
        let r = assemble(params(), mixed, 0.0);
        assert_eq!(r.results[0].verdict, Verdict::Holds);
        assert_eq!(r.results[1].verdict, Verdict::Fails, "{:?}", r.results[1]);
        assert!(
            r.conclusion.contains("does not converge") && r.conclusion.contains("a = 30 (p = "),
            "{}",
            r.conclusion
        );
    }
}

/// A missing or unconverged `k` makes that `a` inconclusive (never
/// holds), the conclusion names it undecided, and the verdict's note
/// lists the `k`. Catches a fit that silently skips a failed case.
#[test]
fn missing_cases_are_flagged_not_passed() {
    let mut a = aspect("6π", |k| 1.0 - 30.0 * k.powf(0.7), 1.02);
    a.points.retain(|q| q.stretchability != 1e-6);
    a.missing.push(1e-6);
    let mut b = aspect("8π", |k| 1.0 - 30.0 * k.powf(0.7), 1.015);
    b.points[4].converged = false;
    b.missing.push(1e-7);
    let r = assemble(params(), vec![a, b], 0.0);
    for c in &r.results {
        assert_eq!(c.verdict, Verdict::Inconclusive, "{c:?}");
        assert!(
            c.note.contains("missing or unconverged k = 1e-"),
            "{}",
            c.note
        );
    }
    assert!(
        r.conclusion.contains("undecided for a = 6π, 8π"),
        "{}",
        r.conclusion
    );
    // too few points: no exponent, inconclusive too
    let mut c = aspect("4π", |k| 1.0 - k, 1.03);
    c.points.truncate(2);
    let r = assemble(params(), vec![c], 0.0);
    assert_eq!(r.results[0].verdict, Verdict::Inconclusive);
}

/// The resolution flag: a mesh change as large as the remaining gap
/// flags the smallest-`k` ratio; a small one does not; it goes into the
/// conclusion with the two meshes.
#[test]
fn the_smallest_k_is_flagged_when_the_mesh_moves_it_as_much_as_its_gap() {
    assert_eq!(resolution_limited(1.016, 1.004), Some(true));
    assert_eq!(resolution_limited(1.016, 1.010), Some(false));
    assert_eq!(resolution_limited(0.95, 0.951), Some(false));
    assert_eq!(resolution_limited(f64::NAN, 1.0), None);
    let mut a = aspect("4π", |k| 1.0 - 30.0 * k.powf(0.7), 1.029);
    let coarse = a.points.last().unwrap().ratio_wunderlich;
    let mut f = point(1e-7, coarse + 2.0 * (1.0 - coarse));
    f.rows = 12;
    a.fine = Some((f, ribbon(12.5, 1.029)));
    let r = assemble(params(), vec![a], 0.0);
    assert_eq!(r.aspects[0].resolution_limited, Some(true));
    assert!(
        r.conclusion
            .contains("limited by resolution for a = 4π (m = 8 → 12"),
        "{}",
        r.conclusion
    );
}

/// The `k` decades of the default scene and the quick sizes.
#[test]
fn the_series_are_the_issues() {
    assert_eq!(decades(1e-7), [1e-3, 1e-4, 1e-5, 1e-6, 1e-7]);
    assert_eq!(decades(1e-3), [1e-3]);
    let labels: Vec<String> = aspect_ratios(false).into_iter().map(|a| a.0).collect();
    assert_eq!(labels, ["4π", "6π", "8π", "30"]);
    assert_eq!(aspect_ratios(true).len(), 1);
}

use latcon_report::Verdict;

/// The conversion to Starostin & van der Heijden's `U` on a closed form:
/// an untwisted ring of length `a w` has `∫κ² ds = 4π²/(a w)`, so
/// `Ψ_b/k = (3√3 w/8a) ∫κ² ds = 3√3π²/(2a²)` and `U = 2π` at every `a`.
/// Catches a conversion without the rescaling to length `2π` (it would
/// depend on `a`) or with `w` for their half-width.
#[test]
fn the_published_normalisation_gives_a_ring_its_closed_form() {
    let pi = std::f64::consts::PI;
    for a in [4.0 * pi, 30.0] {
        let psi = 3.0 * 3f64.sqrt() * pi * pi / (2.0 * a * a);
        let u = as_published_u(a, psi);
        assert!((u - 2.0 * pi).abs() < 1e-12, "a = {a}: U = {u}");
    }
}

/// The published row's verdict follows the numbers in it: a published
/// value below the bound `2π` of the assumed normalisation is not
/// comparable, one above it is judged by the ratio, and our own value below
/// the bound is flagged as our bug. Catches the old verdict, decided by
/// `PUBLISHED_U < 2π` alone (two constants: it would say "not comparable"
/// for every synthetic row here whatever our number).
#[test]
fn the_published_verdict_is_computed_from_the_numbers_beside_it() {
    use super::summaries::{PublishedComparison, PublishedVerdict, PUBLISHED_U};
    let pi = std::f64::consts::PI;
    let real = PublishedComparison::new(30.0222, 0.083585);
    assert!((real.ours - 18.46).abs() < 0.01, "U = {}", real.ours);
    assert_eq!(real.published, PUBLISHED_U);
    assert!(
        matches!(real.verdict(), PublishedVerdict::NotComparable(ref w) if w.contains("published"))
    );
    let with = |published: f64| PublishedComparison { published, ..real };
    assert_eq!(with(real.ours).verdict(), PublishedVerdict::Agrees(1.0));
    assert!(matches!(
        with(1.01 * real.ours).verdict(),
        PublishedVerdict::Agrees(_)
    ));
    assert!(matches!(
        with(1.1 * real.ours).verdict(),
        PublishedVerdict::Disagrees(_)
    ));
    assert!(matches!(
        with(0.9 * 2.0 * pi).verdict(),
        PublishedVerdict::NotComparable(_)
    ));
    // our number below the bound: our conversion, not theirs
    let broken = PublishedComparison {
        ours: 5.0,
        published: 7.0,
        ..real
    };
    assert!(
        matches!(broken.verdict(), PublishedVerdict::NotComparable(ref w) if w.contains("our U"))
    );
}

/// Two meshes with `|1 − r| ∝ m^−2` give order 2 from either side of 1;
/// catches `ln(r_c/r_f)` in place of `ln(|1 − r_c|/|1 − r_f|)` and a
/// swapped mesh ratio (order −2).
#[test]
fn the_mesh_order_recovers_a_known_power() {
    let r = |m: f64, sign: f64| 1.0 + sign * 0.3 / (m * m);
    for sign in [1.0, -1.0] {
        let q = mesh_order(r(8.0, sign), r(12.0, sign), 8, 12).unwrap();
        assert!((q - 2.0).abs() < 1e-12, "q = {q}");
    }
    assert_eq!(mesh_order(1.0, 1.01, 8, 12), None);
}

/// The speed points' errors are against the fine lattice and the ribbon's
/// costs add up the runs each value needs; without a converged fine
/// lattice there is no point. Catches an error taken against the ribbon
/// (the ribbon's own error would be 0).
#[test]
fn speed_points_are_measured_against_the_fine_lattice() {
    let mut a = aspect("4π", |_| 1.0, 1.03);
    let mut fine = point(1e-7, 1.0);
    fine.rows = 12;
    fine.psi_b_over_k = 0.5;
    fine.seconds = 9.0;
    let mut r = ribbon(12.5, 1.03);
    r.seconds_sadowsky = 0.1;
    r.seconds_sadowsky_fine = 0.3;
    a.ribbon.seconds_wunderlich = Some(5.0);
    a.fine = Some((fine.clone(), r.clone()));
    let pts = speed_points(&a, 1e-7);
    let w = pts.iter().find(|p| p.label == "Wunderlich W∞").unwrap();
    assert!((w.error - (r.wunderlich_limit / 0.5 - 1.0).abs()).abs() < 1e-15);
    assert!((w.seconds - 5.4).abs() < 1e-12);
    let l = pts.iter().find(|p| p.group == "lattice").unwrap();
    assert!((l.error - (0.47f64 / 0.5 - 1.0).abs()).abs() < 1e-12);
    a.fine.as_mut().unwrap().0.converged = false;
    assert!(speed_points(&a, 1e-7).is_empty());
}

fn rulings(rms: f64, worst_curvature: f64) -> rulings::RulingComparison {
    rulings::RulingComparison {
        alignment: rulings::Alignment {
            shift: 0.0,
            reversed: false,
            centreline_rms: 0.01,
        },
        rms,
        max: 2.0 * rms,
        ribbon_rms: 1.0,
        worst_fraction: 0.3,
        worst_curvature,
        worst_from_inflection: 0.02,
        compared: 80,
        masked: 7,
        mask: RULING_MASK_CURVATURE,
    }
}

/// The ruling sentence follows the numbers: falling rms → "smaller … at
/// every a", rising → "not smaller … at any a"; the worst point beside
/// the mask is named; the closer ribbon is the one with the smaller rms.
/// Catches a fixed sentence and a comparison the wrong way round.
#[test]
fn the_ruling_sentence_is_computed_from_the_comparisons() {
    let with = |falling: bool| {
        let mut a = aspect("4π", |_| 1.0, 1.03);
        let n = a.points.len();
        for (i, q) in a.points.iter_mut().enumerate() {
            let step = if falling { n - i } else { i + 1 };
            q.rulings_wunderlich = Some(rulings(0.01 * step as f64, 0.15));
            q.rulings_sadowsky = Some(rulings(0.02 * step as f64, 0.5));
        }
        a
    };
    let p = params();
    let s = ruling_conclusion(&p, &[with(true)]);
    assert!(s.contains("smaller than at k = 1e-3 at every a"), "{s}");
    assert!(
        s.contains("sit 0.020–0.020 L from the ribbon's nearest inflection"),
        "{s}"
    );
    assert!(s.contains("0.15 × its maximum"), "{s}");
    // falling all the way: smallest at the smallest k, so no exception named
    assert!(!s.contains("not smallest"), "{s}");
    assert!(
        s.contains("Wunderlich ribbon's rulings are the closer"),
        "{s}"
    );
    assert!(s.contains("7 of 87"), "{s}");
    let s = ruling_conclusion(&p, &[with(false)]);
    assert!(s.contains("not smaller than at k = 1e-3 at any a"), "{s}");
    assert!(
        s.contains("not smallest at the smallest k for a = 4π (0.57° at k = 1e-3)"),
        "{s}"
    );
    // no comparisons: no sentence
    assert!(ruling_conclusion(&p, &[aspect("4π", |_| 1.0, 1.03)]).is_empty());
}

//! Tests of [`super::metastable`] on hand-built bands. Mutants seen failing
//! (by hand): the comparison `s.psi < n.psi` swapped to `>` (band `a = π`
//! reads "non-collapsed is the lower minimum", `a = 2π` "metastable"), and
//! a fixed verdict `Verdict::Holds` for every band.

use super::metastable::*;
use super::*;
use crate::cases::Energies;
use latcon_scene::run::modes::ModesDigest;

/// A converged equilibrium on band `(a/π, k)` with `Ψ`, Morse index
/// `index` (recorded modes) and `self_intersections`.
fn eq(a_pi: u32, k: f64, psi: f64, index: usize, self_intersections: usize) -> CaseRow {
    CaseRow {
        sweep: "main".into(),
        method: Some(latcon::minimise::Method::Newton),
        m: 8,
        a_pi,
        k,
        converged: true,
        stop: Some(latcon::minimise::StopReason::ConvergedGradient),
        stable: Some(index == 0),
        lattice: Some(Energies {
            psi,
            psi_s: 0.1 * psi,
            psi_b: 0.9 * psi,
        }),
        modes: Some(ModesDigest {
            requested: 10,
            morse_index: Some(index),
            morse_method: Some(latcon::minimise::MorseMethod::LdltInertia),
            rigid: 6,
            soft: 0,
            unstable: index,
            lowest_non_rigid: None,
            largest_eigenvalue: None,
            condition: None,
            condition_beyond_soft: None,
            error: None,
        }),
        self_intersections,
        ..Default::default()
    }
}

fn reason_of<'a>(c: &'a Claim, band: &str) -> &'a str {
    c.reason
        .split("; m = ")
        .find(|r| r.contains(band))
        .unwrap_or_else(|| panic!("no {band} in {}", c.reason))
}

#[test]
fn the_verdict_follows_the_numbers() {
    let rows = [
        // a = π, k = 1: non-collapsed 1.0 above a collapsed stable 0.9
        eq(1, 1.0, 1.0, 0, 0),
        eq(1, 1.0, 0.9, 0, 3),
        // a lower saddle does not make anything metastable
        eq(2, 1.0, 0.5, 1, 2),
        // a = 2π, k = 1: non-collapsed 0.9 below a collapsed stable 1.0
        eq(2, 1.0, 0.9, 0, 0),
        eq(2, 1.0, 1.0, 0, 4),
        // a = 4π, k = 0.1: one state, reached twice (equal Ψ within 1e-6)
        eq(4, 0.1, 2.0, 0, 0),
        eq(4, 0.1, 2.0 * (1.0 + 1e-9), 0, 0),
        // k below K_LARGE is not a band of this claim
        eq(8, 1e-2, 1.0, 0, 0),
    ];
    let refs: Vec<&CaseRow> = rows.iter().collect();
    let c = metastable(&refs, &[]);
    assert!(
        reason_of(&c, "a = π, k = 1e0").contains("metastable"),
        "{}",
        c.reason
    );
    assert!(
        reason_of(&c, "a = 2π, k = 1e0").contains("non-collapsed is the lower minimum"),
        "{}",
        c.reason
    );
    assert!(
        reason_of(&c, "a = 4π, k = 1e-1").contains("no lower stable state found"),
        "{}",
        c.reason
    );
    assert!(!c.reason.contains("8π"), "{}", c.reason);
    assert_eq!(c.verdict, Verdict::Fails);
    assert_eq!(c.measured, Datum::from("1/3 bands metastable"));
    // only the metastable band: holds
    let c = metastable(&refs[..2], &[]);
    assert_eq!(c.verdict, Verdict::Holds, "{}", c.reason);
    // only a non-collapsed saddle on the band: unstable, holds
    let saddle = [eq(1, 1.0, 1.0, 2, 0)];
    let c = metastable(&saddle.iter().collect::<Vec<_>>(), &[]);
    assert_eq!(c.verdict, Verdict::Holds, "{}", c.reason);
    assert!(c.reason.contains("only as saddles"), "{}", c.reason);
    // the single-state band alone: inconclusive
    let c = metastable(&refs[5..7], &[]);
    assert_eq!(c.verdict, Verdict::Inconclusive, "{}", c.reason);
}

#[test]
fn unconverged_runs_are_not_states() {
    let mut lost = eq(1, 1.0, 0.5, 0, 3);
    lost.converged = false;
    let rows = [eq(1, 1.0, 1.0, 0, 0), lost];
    let c = metastable(&rows.iter().collect::<Vec<_>>(), &[]);
    assert_eq!(c.verdict, Verdict::Inconclusive, "{}", c.reason);
}

#[test]
fn a_lower_bound_index_is_said_to_be_one() {
    // a saddle whose eigensolver slice did not pass −tolerance records
    // "at least 2": the claim's numbers say "index ≥ 2", not "index 2"
    let mut saddle = eq(1, 1.0, 1.0, 2, 0);
    if let Some(m) = saddle.modes.as_mut() {
        m.morse_method = Some(latcon::minimise::MorseMethod::SpectrumSliceLowerBound);
    }
    let rows = [saddle];
    let c = metastable(&rows.iter().collect::<Vec<_>>(), &[]);
    let text = serde_json::to_string(&c.numbers).unwrap();
    assert!(text.contains("index ≥ 2"), "{text}");
    let exact = [eq(1, 1.0, 1.0, 2, 0)];
    let c = metastable(&exact.iter().collect::<Vec<_>>(), &[]);
    let text = serde_json::to_string(&c.numbers).unwrap();
    assert!(text.contains("index 2") && !text.contains('≥'), "{text}");
}

//! The penalty continuation of `minimise_ribbon` (`ribbon/src/solve.rs`):
//! how far each stage before the last is minimised.
//!
//! Lives here: the stages' stopping rule — "each stage to a relative
//! gradient `10⁻³` of its start" (the module's documentation) — at two
//! scales of the whole energy, and which energy each stage minimises (the
//! first stage's first point against the energy built here; Wunderlich's
//! stages that minimise the corrected Sadowsky energy against a Sadowsky
//! run). Issue 25 item 4: the cargo-mutants survivor
//! `ribbon/src/solve.rs:81:32: replace * with / in minimise_ribbon` took
//! the start gradient's norm as `√(Σ v/v) = √dim`, and the unsampled
//! `solve.rs:67:13`, `68:13` (the stage's `energy`, `penalties` fields
//! deleted: the model's own taken) were missed too; no test read a
//! stage.

mod support;

use latcon::minimise::{FnObserver, HistoryEntry, Method, MinimiseOptions, StopCriteria};
use latcon_ribbon::solve::STAGE_SCALES;
use latcon_ribbon::{
    minimise_ribbon, sadowsky_start, Closure, Penalties, PenaltyStage, RibbonEnergy, RibbonModel,
    RibbonSpec,
};
use std::f64::consts::PI;
use support::spec;

const NODES: usize = 24;

/// A deterministic perturbation of amplitude `amp` (a generic start: no
/// gradient entry is zero by symmetry).
fn perturbed(x: &[f64], amp: f64) -> Vec<f64> {
    x.iter()
        .enumerate()
        .map(|(i, v)| v + amp * ((i as f64 * 1.618_033_988_7).fract() - 0.5))
        .collect()
}

/// `E` and `|∇E|` of `spec` at `x`.
fn energy_and_gradient_norm(spec: RibbonSpec, x: &[f64]) -> (f64, f64) {
    let model = RibbonModel::new(spec).unwrap();
    let mut g = vec![0.0; x.len()];
    let e = model.energy().value_gradient(x, &mut g);
    (e, g.iter().map(|v| v * v).sum::<f64>().sqrt())
}

/// `spec` with the constraint penalties (`geodesic`, `length`) at `scale`
/// of their stiffness; the gauge term, zero at every minimum whatever its
/// weight, is not continued.
fn stage(spec: RibbonSpec, energy: RibbonEnergy, scale: f64) -> RibbonSpec {
    let p = spec.penalties;
    RibbonSpec {
        energy,
        penalties: Penalties {
            geodesic: p.geodesic * scale,
            length: p.length * scale,
            gauge: p.gauge,
        },
        ..spec
    }
}

fn newton(tolerance: f64) -> MinimiseOptions {
    MinimiseOptions {
        method: Method::Newton,
        stop: StopCriteria {
            gradient_tolerance: tolerance,
            energy_tolerance: 0.0,
            max_iterations: 400,
        },
        ..Default::default()
    }
}

/// Every history entry of a run, the stages' in order.
fn run(
    spec: RibbonSpec,
    x0: &[f64],
    options: &MinimiseOptions,
) -> (Vec<PenaltyStage>, Vec<HistoryEntry>) {
    let model = RibbonModel::new(spec).unwrap();
    let mut history = Vec::new();
    let (_, stages) = minimise_ribbon(
        &model,
        x0.to_vec(),
        options,
        &mut FnObserver(&mut |h| history.push(*h)),
    );
    (stages, history)
}

fn mobius(energy: RibbonEnergy, d: f64) -> RibbonSpec {
    RibbonSpec {
        bending_stiffness: d,
        ..spec(energy, NODES, 4.0 * PI, Closure::Mobius)
    }
}

fn start() -> Vec<f64> {
    let s = sadowsky_start(NODES, 4.0 * PI, support::WIDTH, 0.5).unwrap();
    perturbed(&s.x, 1e-3)
}

/// The first stage minimises the energy with the constraint penalties at
/// `10⁻⁴` of their stiffness: its first history entry is that energy and
/// gradient norm at the start (computed here). It runs until its gradient
/// is at most `10⁻³` of that start gradient. The energy is proportional to
/// `D` (the penalties are relative to `D w/2`), so the rule reads the same
/// at `D = 1` and at `D = 2⁻²⁰`, where every gradient is `2⁻²⁰` times
/// smaller (the final tolerance scaled with it). Fails for a stopping rule
/// that is not relative to the stage's own start: an absolute tolerance,
/// or the start norm replaced by anything independent of the energy's
/// scale, as in the cargo-mutants survivor `solve.rs:81:32` (`√dim ≈ 12`:
/// at `D = 2⁻²⁰` the first stage stops at once, its gradient its start's);
/// and for a first stage with the final penalties (`solve.rs:68:13`, the
/// stage's `penalties` field deleted).
#[test]
fn each_penalty_stage_reduces_its_start_gradient_a_thousandfold_at_any_energy_scale() {
    let x0 = start();
    for d in [1.0, 0.5f64.powi(20)] {
        let spec = mobius(RibbonEnergy::Sadowsky, d);
        let (e0, g0) =
            energy_and_gradient_norm(stage(spec, RibbonEnergy::Sadowsky, STAGE_SCALES[0]), &x0);
        let tolerance = 1e-9 * d;
        assert!(1e-3 * g0 > 1e3 * tolerance, "D = {d}: |g0| = {g0}");
        let (stages, history) = run(spec, &x0, &newton(tolerance));
        assert_eq!(stages.len(), STAGE_SCALES.len() + 1, "{stages:?}");
        let first = &history[0];
        assert_eq!(first.iteration, 0);
        assert!(
            (first.energy - e0).abs() <= 1e-12 * e0,
            "D = {d}: {first:?}, E0 = {e0}"
        );
        assert!(
            (first.gradient_norm - g0).abs() <= 1e-12 * g0,
            "D = {d}: {first:?}, |g0| = {g0}"
        );
        let s = &stages[0];
        assert_eq!(s.scale, STAGE_SCALES[0]);
        assert!(s.iterations >= 1, "D = {d}: {s:?}");
        assert!(
            s.gradient_norm <= 1e-3 * g0,
            "D = {d}: |g| = {} after the first stage, its start |g0| = {g0}",
            s.gradient_norm
        );
    }
}

/// Wunderlich's energy is minimised from the corrected Sadowsky minimum:
/// its first stages minimise the corrected Sadowsky energy, so from the
/// same start they are the stages of a Sadowsky run (the same
/// deterministic minimisations: equal iterations and gradient norms) and
/// are recorded as Sadowsky's. Fails for Wunderlich stages throughout
/// (`solve.rs:67:13`, the stage's `energy` field deleted: the first stage
/// starts from the Wunderlich energy).
#[test]
fn wunderlich_is_continued_from_the_sadowsky_stages() {
    let x0 = start();
    let options = newton(1e-9);
    let (sadowsky, _) = run(mobius(RibbonEnergy::Sadowsky, 1.0), &x0, &options);
    let (wunderlich, _) = run(mobius(RibbonEnergy::Wunderlich, 1.0), &x0, &options);
    assert_eq!(
        wunderlich.len(),
        2 * STAGE_SCALES.len() + 2,
        "{wunderlich:?}"
    );
    for (w, s) in wunderlich.iter().zip(&sadowsky).take(STAGE_SCALES.len()) {
        assert_eq!(w.energy, RibbonEnergy::Sadowsky, "{w:?}");
        assert_eq!(
            (w.scale, w.iterations),
            (s.scale, s.iterations),
            "{w:?} vs {s:?}"
        );
        assert!(
            (w.gradient_norm - s.gradient_norm).abs() <= 1e-12 * s.gradient_norm,
            "{w:?} vs {s:?}"
        );
    }
    assert_eq!(
        wunderlich[STAGE_SCALES.len()].energy,
        RibbonEnergy::Sadowsky
    );
    assert!(wunderlich[STAGE_SCALES.len() + 1..]
        .iter()
        .all(|w| w.energy == RibbonEnergy::Wunderlich));
}

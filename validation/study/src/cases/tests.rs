//! Case-table tests and fixtures: a real case record with its outcome set
//! ([`record`], [`error_record`], used by the study's other tests), the
//! row built from it, the shape data, the paper's counts, flatness.

use latcon::minimise::StopReason;
use latcon_fem::StretchingLaw;

use super::*;
use crate::sweep::record::{self, fixture};

/// A real case record (the quick grid's first case) with its outcome
/// set: stop reason, convergence and the Hessian test.
pub fn record(stop: StopReason, converged: bool, stable: Option<bool>) -> CaseRecord {
    let mut r = fixture::record();
    let res = r.result.as_mut().unwrap();
    res.stop_reason = Some(stop);
    res.converged = converged;
    res.measurements.stability = stable.map(|stable| latcon::minimise::Stability {
        stable,
        ..res
            .measurements
            .stability
            .expect("the fixture converged and was tested")
    });
    r
}

/// The same case recorded as an error.
pub fn error_record() -> CaseRecord {
    let mut r = fixture::record();
    r.status = record::Status::Error;
    r.error = Some("boom".into());
    r.result = None;
    r
}

/// Catches a row that takes its axes from anywhere but the record's
/// axes (the id, the overrides), or drops the run's numbers on the way.
#[test]
fn parses_a_case_record() {
    let mut rec = record(StopReason::ConvergedGradient, true, Some(true));
    // an id that says something else: the row must not read it
    rec.id = "continuum-si_twisted-annulus_m16_a8pi_k1e+00".into();
    rec.overrides = vec!["m=16".into(), "a=8pi".into(), "k=1".into()];
    let row = CaseRow::from_record("main", &rec);
    assert_eq!(
        (row.model, row.start, row.method_name()),
        (SweepModel::Lattice, StartShape::Sadowsky, "newton")
    );
    // the quick grid's first case: m = 4, a = π, k = 1e-3, N_l = 11
    assert_eq!((row.m, row.a_pi, row.k, row.n_l), (4, 1, 1e-3, 11));
    assert!((row.a - 22.0 / (3f64.sqrt() * 4.0)).abs() < 1e-15);
    let res = rec.result.as_ref().unwrap();
    assert_eq!(row.lattice.unwrap().psi_s, res.energies.lattice.psi_s);
    assert_eq!(row.area, res.energies.lattice.reference_area);
    let h = res.minimiser.as_ref().unwrap().history.as_ref().unwrap();
    assert_eq!(row.history.len(), h.len());
    assert_eq!(row.history.len(), row.iterations + 1);
    let last = row.history.last().unwrap();
    assert_eq!(last.time, *rec.timing.history_time.last().unwrap());
    assert_eq!(last.energy, h.last().unwrap().energy);
    assert_eq!(row.wall_time, rec.timing.wall_time);
    let counts = res.measurements.centreline_counts.unwrap();
    assert_eq!(row.counts.unwrap().torsion_peaks, counts.torsion_peaks);
    let c = row.centreline.as_ref().unwrap();
    assert_eq!(c.curvature.len(), 11);
    assert!(row.usable());
    assert!(row.mesh.is_some());
    assert_eq!(row.lattice_mesh().unwrap().n_vertices(), 11 * 5);
    // a saddle and a non-converged run are not usable; an error is kept
    let saddle = CaseRow::from_record(
        "main",
        &record(StopReason::ConvergedGradient, true, Some(false)),
    );
    assert!(!saddle.usable());
    assert!(saddle.unusable_reason().unwrap().contains("saddle"));
    // a converged state whose stability was never tested is not usable
    // either (it counted as usable before: `stable != Some(false)`)
    let untested = CaseRow::from_record("main", &record(StopReason::ConvergedGradient, true, None));
    assert!(!untested.usable());
    assert!(untested
        .unusable_reason()
        .unwrap()
        .contains("stability not tested"));
    let stalled = CaseRow::from_record("main", &record(StopReason::MaxIterations, false, None));
    assert!(stalled
        .unusable_reason()
        .unwrap()
        .contains("max-iterations"));
    let err = CaseRow::from_record("main", &error_record());
    assert_eq!(err.error.as_deref(), Some("boom"));
    assert_eq!(
        (err.model, err.start, err.m, err.k),
        (SweepModel::Lattice, StartShape::Sadowsky, 4, 1e-3)
    );
    assert!(!err.usable());
    assert!(err.lattice_mesh().is_err());
}

/// Catches shape data that recomputes (or mislabels) what the run
/// recorded: the continuum parts are the record's cross evaluations
/// with the named laws, the length the recorded centreline's.
#[test]
fn shape_data_takes_the_runs_records() {
    let rec = fixture::record();
    let row = CaseRow::from_record("main", &rec);
    let res = rec.result.as_ref().unwrap();
    let mesh = row.lattice_mesh().unwrap();
    let x: Vec<f64> = latcon::embed::embed(&mesh, &latcon::embed::Flat)
        .into_iter()
        .flatten()
        .collect();
    let s = shape_data(&mesh, &x, &res.energies, 7.5).unwrap();
    assert_eq!(s.centreline_length, 7.5);
    let find = |set: &str, law| {
        res.energies
            .cross
            .iter()
            .find(|c| c.moduli == set && c.stretching == Some(law))
            .unwrap()
    };
    let si = find("si", StretchingLaw::Area);
    let exact = find("lattice-exact", StretchingLaw::Area);
    let stvk = find("lattice-exact", StretchingLaw::StVenantKirchhoff);
    assert_eq!(s.bending_si.psi_b, si.psi_b);
    assert_eq!(s.bending_si.psi, si.psi_b, "bending alone");
    assert_eq!(s.bending_si.psi_s, 0.0);
    assert_eq!(s.bending_exact.psi_b_h2, exact.psi_b_h2);
    assert_eq!(s.psi_s_area, exact.psi_s);
    assert_eq!(s.psi_s_stvk, stvk.psi_s);
    assert_ne!(s.psi_s_area, s.psi_s_stvk, "two laws, two numbers");
    // the SI's bending moduli are twice the exact ones (μ = 3√3kθ/2 vs /4)
    assert!((si.psi_b / exact.psi_b - 2.0).abs() < 1e-12);
    // a flat embedding is flat
    assert!(s.flatness < 1e-12);
    // no recorded evaluation: an error, not a recomputation
    let mut bare = res.energies.clone();
    bare.cross.clear();
    assert!(shape_data(&mesh, &x, &bare, 1.0).is_err());
}

#[test]
fn paper_counts_count_the_touching_zero_at_the_switching_point() {
    // 20 points: κ dips to 0 at 5, τ positive lobe with peaks at 2 and 8,
    // τ = 0 (undefined) at the inflection, a negative lobe 12..18
    let n = 20;
    let mut torsion = vec![0.0; n];
    for (e, t) in torsion.iter_mut().enumerate() {
        *t = match e {
            0..=3 => [0.1, 0.4, 0.5, 0.3][e],
            4..=5 => 0.0,
            6..=10 => [0.3, 0.5, 0.6, 0.4, 0.1][e - 6],
            11..=18 => -0.2,
            _ => 0.05,
        };
    }
    let c = Centreline {
        curvature: vec![1.0; n],
        torsion,
        curvature_zeros: vec![5],
        curvature_peaks: vec![1, 9],
        // sign changes at 11 and 19
        torsion_zeros: vec![11, 19],
        torsion_peaks: vec![2, 8, 15],
        spacing: 0.1,
    };
    let p = paper_counts(&c);
    assert_eq!(p.switching_points, 1);
    assert_eq!(p.torsion_zeros, 3, "two sign changes + the touching zero");
    assert_eq!(p.torsion_peaks, 2, "the negative lobe's peak is a trough");
    assert_eq!((p.curvature_zeros, p.curvature_peaks), (1, 2));
    // mirror image: same counts
    let mut m = c.clone();
    m.torsion.iter_mut().for_each(|t| *t = -*t);
    assert_eq!(paper_counts(&m), p);
    // a κ zero where τ is large and keeps its sign is no switching point
    let mut q = c.clone();
    q.curvature_zeros = vec![15];
    let p = paper_counts(&q);
    assert_eq!((p.switching_points, p.torsion_zeros), (0, 2));
}

#[test]
fn flatness_of_a_ring_and_a_twisted_band() {
    // a flat annulus: points on two circles in a tilted plane
    let (r1, r2) = (1.0, 2.0);
    let n = 40;
    let tilt = |p: [f64; 3]| [p[0], 0.6 * p[1] - 0.8 * p[2], 0.8 * p[1] + 0.6 * p[2]];
    let mut pts = Vec::new();
    for r in [r1, r2] {
        for i in 0..n {
            let t = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
            pts.push(tilt([r * t.cos(), r * t.sin(), 0.0]));
        }
    }
    let centre: Vec<usize> = (0..n).collect();
    let (fl, hole, w) = flatness(&pts, &centre);
    assert!(fl < 1e-12, "{fl}");
    assert!((hole - 0.5).abs() < 1e-12, "{hole}");
    assert_eq!(w.abs(), 1);
    // lift half the points: no longer flat
    for p in pts.iter_mut().take(n / 2) {
        p[2] += 0.5;
    }
    let (fl, _, _) = flatness(&pts, &centre);
    assert!(fl > 0.05, "{fl}");
}

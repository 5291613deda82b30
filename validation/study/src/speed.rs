//! Speed against accuracy (deliverable 5): every minimiser at several
//! resolutions, each run's error against the finest converged reference
//! versus its wall time, the Pareto front, solver traces, and which
//! configuration to pick for a target accuracy.
//!
//! Lives here: [`SpeedRun`], [`Reference`], [`speed_at`] (rows at one `k`
//! → runs with errors and thinned traces), [`recommend`] (fastest
//! configuration per target, pure) and [`solver_times`] (time for each
//! method to get within a target of its own mesh's minimum).
//!
//! Definitions:
//! * **reference** at a `k`: the Richardson limit `Ψ*` (`N_l → ∞`) of the
//!   mesh-convergence sweep's Newton runs when it has one with a known
//!   uncertainty (the change of the limit from one level coarser, see
//!   [`super::convergence::Sequence::limit_uncertainty`]); otherwise the
//!   usable Newton run with the largest `N_l` (its own error estimated as
//!   `|Ψ_ref − Ψ*|/Ψ*` when there is a limit, else unknown). With the limit
//!   every Newton run of the convergence sweep is a point; with the finest
//!   run, all but it;
//! * **error** of a run: `|Ψ − Ψ_ref|/Ψ_ref` with the lattice `Ψ` where it
//!   stopped (converged or not): discretisation plus solver error;
//! * **time**: the minimiser's wall time (cases run single-threaded, two
//!   at a time on a 2-core machine, so times carry that load);
//! * **trace**: `|Ψ(t) − Ψ_ref|/Ψ_ref` along the run's history, thinned to
//!   at most [`TRACE_POINTS`] log-spaced times;
//! * **recommendation** for a target `ε` ([`TARGETS`]): the fastest run with
//!   error `≤ ε`; none when the reference's uncertainty exceeds `ε/3` (the
//!   target cannot be verified against it; the factor 3 is the safety the
//!   convergence tests show the uncertainty estimate needs) or no run
//!   reaches it — then, with an observed order `p`, the mesh that would:
//!   `N_l ≈ N_l,finest (e/ε)^(1/p)` from the finest converged run's error `e`.

use serde::{Deserialize, Serialize};

use super::cases::CaseRow;
use latcon_report::charts::pareto_front;

/// Targets of the recommendation table (relative accuracy of `Ψ` against
/// the reference).
pub const TARGETS: [f64; 4] = [5e-2, 2e-2, 1e-2, 1e-3];
/// Targets of the solver-only table (relative distance of `Ψ(t)` from its
/// own mesh's minimum).
pub const SOLVER_TARGETS: [f64; 3] = [1e-2, 1e-4, 1e-6];
/// A reference is trusted to this many times its uncertainty.
pub const UNCERTAINTY_SAFETY: f64 = 3.0;
/// Points kept per solver trace.
pub const TRACE_POINTS: usize = 160;

/// One run of the speed study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpeedRun {
    pub id: String,
    pub method: String,
    pub m: usize,
    pub n_l: usize,
    pub k: f64,
    pub converged: bool,
    pub stop: String,
    pub iterations: usize,
    /// Minimiser wall time (s).
    pub time: f64,
    pub psi: f64,
    /// `|Ψ − Ψ_ref|/Ψ_ref`.
    pub error: f64,
    /// `(time, |Ψ(t) − Ψ_ref|/Ψ_ref)`, thinned.
    pub trace: Vec<[f64; 2]>,
    /// Seconds until `|Ψ(t) − Ψ_m|/Ψ_m` ≤ each of [`SOLVER_TARGETS`], with
    /// `Ψ_m` this mesh's lowest converged Ψ (solver error alone), from the
    /// full history; `None`: never.
    pub solver_times_to: Vec<Option<f64>>,
}

impl SpeedRun {
    pub fn label(&self) -> String {
        format!("{} N_l={}", self.method, self.n_l)
    }
}

/// What the reference of one `k` is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ReferenceKind {
    /// The Richardson limit `N_l → ∞` of the convergence sweep.
    RichardsonLimit,
    /// The finest converged Newton run.
    FinestMesh,
}

/// The reference of one `k`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Reference {
    pub kind: ReferenceKind,
    /// The finest converged Newton run (the reference itself for
    /// `FinestMesh`, the finest level extrapolated from for the limit):
    /// its sweep and case id (case ids do not name the method).
    pub sweep: String,
    pub id: String,
    pub m: usize,
    pub n_l: usize,
    /// Realised aspect ratio of the reference mesh: only runs of the same
    /// realised `a` are compared with it.
    pub a: f64,
    pub psi: f64,
    /// Relative uncertainty of `psi` as a value of `Ψ(N_l → ∞)`: the
    /// limit's [`super::convergence::Sequence::limit_uncertainty`], or for
    /// the finest mesh `|Ψ_ref − Ψ*|/Ψ*` when there is a limit.
    pub uncertainty: Option<f64>,
    /// Observed order of the convergence of `Ψ` in `1/N_l`.
    pub order: Option<f64>,
}

impl Reference {
    pub fn describe(&self) -> String {
        let u = self
            .uncertainty
            .map_or("unknown".into(), |e| format!("{e:.1e}"));
        match self.kind {
            ReferenceKind::RichardsonLimit => format!(
                "Richardson limit Ψ* = {:.10e} (N_l → ∞, from Newton up to N_l = {}, order {}), uncertainty {u}",
                self.psi,
                self.n_l,
                self.order.map_or("?".into(), |p| format!("{p:.2}"))
            ),
            ReferenceKind::FinestMesh => format!(
                "Newton at N_l = {}, Ψ = {:.10e}, estimated error {u}",
                self.n_l, self.psi
            ),
        }
    }
}

/// A recommendation for one target.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Recommendation {
    pub target: f64,
    /// The fastest run that reaches the target: its index in the runs.
    pub choice: Option<usize>,
    pub label: Option<String>,
    pub time: Option<f64>,
    pub error: Option<f64>,
    pub note: String,
}

/// The study at one `k`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpeedAtK {
    pub k: f64,
    pub reference: Option<Reference>,
    pub runs: Vec<SpeedRun>,
    /// Indices of the Pareto-optimal runs (time and error minimised).
    pub front: Vec<usize>,
    pub recommendations: Vec<Recommendation>,
    /// `(m, target, method → seconds to reach the target on its own mesh)`.
    pub solver_times: Vec<SolverTimes>,
    /// Runs left out because their mesh has another realised aspect ratio
    /// than the reference (`N_l = round(a√3m/2)` moves `a` with `m`): their
    /// error would mix resolution with the change of `a`.
    #[serde(default)]
    pub excluded_other_a: usize,
}

/// Time each method needs to get within `target` of its mesh's minimum.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SolverTimes {
    pub n_l: usize,
    pub target: f64,
    /// `(method, seconds)`; `None` when the run never got there.
    pub times: Vec<(String, Option<f64>)>,
    pub fastest: Option<String>,
}

/// Keeps at most `n` points, log-spaced in time (first and last kept).
pub fn thin(points: &[[f64; 2]], n: usize) -> Vec<[f64; 2]> {
    if points.len() <= n || n < 2 {
        return points.to_vec();
    }
    let t0 = points
        .iter()
        .map(|p| p[0])
        .find(|t| *t > 0.0)
        .unwrap_or(1e-6);
    let t1 = points.last().map_or(1.0, |p| p[0]).max(t0 * (1.0 + 1e-12));
    let mut out = vec![points[0]];
    let mut next = 1;
    for (i, p) in points.iter().enumerate().skip(1) {
        let want = t0 * (t1 / t0).powf(next as f64 / (n - 1) as f64);
        if p[0] >= want || i + 1 == points.len() {
            out.push(*p);
            while next < n && t0 * (t1 / t0).powf(next as f64 / (n - 1) as f64) <= p[0] {
                next += 1;
            }
        }
    }
    out
}

/// The fastest run with error at most each target (module docs).
pub fn recommend(
    runs: &[SpeedRun],
    reference: Option<&Reference>,
    targets: &[f64],
) -> Vec<Recommendation> {
    targets
        .iter()
        .map(|&target| {
            let floor = reference.and_then(|r| r.uncertainty);
            if let Some(f) = floor {
                if UNCERTAINTY_SAFETY * f > target {
                    return Recommendation {
                        target,
                        choice: None,
                        label: None,
                        time: None,
                        error: None,
                        note: format!(
                            "not verifiable: the reference is itself only known to ≈ {f:.1e} (×{UNCERTAINTY_SAFETY} > target)"
                        ),
                    };
                }
            }
            let best = runs
                .iter()
                .enumerate()
                .filter(|(_, r)| r.error.is_finite() && r.error <= target && r.time.is_finite())
                .min_by(|a, b| a.1.time.total_cmp(&b.1.time));
            match best {
                Some((i, r)) => Recommendation {
                    target,
                    choice: Some(i),
                    label: Some(r.label()),
                    time: Some(r.time),
                    error: Some(r.error),
                    note: if floor.is_none() {
                        "the reference's own discretisation error is not known (no Richardson limit)".into()
                    } else {
                        String::new()
                    },
                },
                None => Recommendation {
                    target,
                    choice: None,
                    label: None,
                    time: None,
                    error: None,
                    note: needed_mesh(runs, reference, target),
                },
            }
        })
        .collect()
}

/// "No tested configuration reaches it", and the mesh that would (module
/// docs) when the order is known.
fn needed_mesh(runs: &[SpeedRun], reference: Option<&Reference>, target: f64) -> String {
    let none = "no tested configuration reaches it".to_string();
    let ok = |r: &&SpeedRun| r.converged && r.error.is_finite() && r.error > 0.0;
    let n_max = runs.iter().filter(ok).map(|r| r.n_l).max();
    let finest = runs
        .iter()
        .filter(ok)
        .filter(|r| Some(r.n_l) == n_max)
        .min_by(|a, b| a.error.total_cmp(&b.error));
    match (finest, reference.and_then(|r| r.order)) {
        (Some(f), Some(p)) if p > 0.0 => {
            let n = f.n_l as f64 * (f.error / target).powf(1.0 / p);
            format!(
                "{none}; at order {p:.2} from {} (error {:.1e}) a mesh of N_l ≈ {:.0} would",
                f.label(),
                f.error,
                n
            )
        }
        _ => none,
    }
}

/// First time a trace gets to `≤ target`.
pub fn time_to(trace: &[[f64; 2]], target: f64) -> Option<f64> {
    trace.iter().find(|p| p[1] <= target).map(|p| p[0])
}

/// For each mesh and target: every method's time to get within the target
/// of that mesh's minimum.
pub fn solver_times(runs: &[SpeedRun]) -> Vec<SolverTimes> {
    let mut n_ls: Vec<usize> = runs.iter().map(|r| r.n_l).collect();
    n_ls.sort();
    n_ls.dedup();
    let mut out = Vec::new();
    for n_l in n_ls {
        for (i, &target) in SOLVER_TARGETS.iter().enumerate() {
            let times: Vec<(String, Option<f64>)> = runs
                .iter()
                .filter(|r| r.n_l == n_l)
                .map(|r| {
                    (
                        r.method.clone(),
                        r.solver_times_to.get(i).copied().flatten(),
                    )
                })
                .collect();
            let fastest = times
                .iter()
                .filter_map(|(m, t)| t.map(|t| (m, t)))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(m, _)| m.clone());
            out.push(SolverTimes {
                n_l,
                target,
                times,
                fastest,
            });
        }
    }
    out
}

/// `(time, |Ψ(t) − Ψ_ref|/Ψ_ref)` along the run's whole history.
fn error_trace(row: &CaseRow, psi_ref: f64) -> Vec<[f64; 2]> {
    row.history
        .iter()
        .filter(|h| h.time.is_finite() && h.energy.is_finite())
        .map(|h| [h.time, ((h.energy / row.area - psi_ref) / psi_ref).abs()])
        .collect()
}

/// The runs at one `k`: every row of the speed sweeps (all methods and
/// meshes) against `reference`.
pub fn speed_at(k: f64, rows: &[&CaseRow], reference: Option<Reference>) -> SpeedAtK {
    let mut runs = Vec::new();
    let is_reference = |r: &CaseRow| {
        reference.as_ref().is_some_and(|rf| {
            rf.kind == ReferenceKind::FinestMesh && rf.sweep == r.sweep && rf.id == r.id
        })
    };
    let same_a = |r: &CaseRow| {
        reference
            .as_ref()
            .is_none_or(|rf| (r.a / rf.a - 1.0).abs() <= 1e-9)
    };
    let candidates: Vec<&&CaseRow> = rows
        .iter()
        .filter(|r| r.k == k && r.error.is_none() && !is_reference(r))
        .collect();
    let excluded_other_a = candidates.iter().filter(|r| !same_a(r)).count();
    for r in candidates.into_iter().filter(|r| same_a(r)) {
        let Some(psi) = r.psi() else { continue };
        // this mesh's minimum: lowest Ψ among converged runs on it
        let own = rows
            .iter()
            .filter(|o| o.k == k && o.n_l == r.n_l && o.usable())
            .filter_map(|o| o.psi())
            .fold(f64::INFINITY, f64::min);
        let (error, trace) = match &reference {
            Some(rf) => (
                ((psi - rf.psi) / rf.psi).abs(),
                thin(&error_trace(r, rf.psi), TRACE_POINTS),
            ),
            None => (f64::NAN, Vec::new()),
        };
        runs.push(SpeedRun {
            id: r.id.clone(),
            method: r.method_name().to_string(),
            m: r.m,
            n_l: r.n_l,
            k,
            converged: r.converged,
            stop: r.stop.map(|s| s.as_str().to_string()).unwrap_or_default(),
            iterations: r.iterations,
            time: r.minimiser_time,
            psi,
            error,
            trace,
            solver_times_to: {
                let full = if own.is_finite() {
                    error_trace(r, own)
                } else {
                    Vec::new()
                };
                SOLVER_TARGETS.iter().map(|&t| time_to(&full, t)).collect()
            },
        });
    }
    runs.sort_by(|a, b| a.n_l.cmp(&b.n_l).then(a.method.cmp(&b.method)));
    let pts: Vec<(f64, f64)> = runs.iter().map(|r| (r.time, r.error)).collect();
    let front = pareto_front(&pts);
    let recommendations = recommend(&runs, reference.as_ref(), &TARGETS);
    let solver_times = solver_times(&runs);
    SpeedAtK {
        k,
        reference,
        runs,
        front,
        recommendations,
        solver_times,
        excluded_other_a,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn meshes_of_another_realised_aspect_ratio_are_left_out() {
        // m = 8 and 12 at a = 2π: N_l = 44 and 65, realised a 6.3509 and
        // 6.2546: comparing them would mix resolution with a change of a
        let row = |id: &str, m: usize, n_l: usize, psi: f64| CaseRow {
            sweep: "speed-newton".into(),
            id: id.into(),
            model: crate::sweep::grid::SweepModel::Lattice,
            method: Some(latcon::minimise::Method::Newton),
            m,
            n_l,
            a: 2.0 * n_l as f64 / (3f64.sqrt() * m as f64),
            k: 1e-3,
            converged: true,
            stable: Some(true),
            lattice: Some(crate::cases::Energies {
                psi,
                psi_s: 0.0,
                psi_b: psi,
            }),
            ..Default::default()
        };
        let rows = [
            row("a", 8, 44, 1.01),
            row("b", 12, 65, 1.02),
            row("c", 16, 88, 1.001),
        ];
        let refs: Vec<&CaseRow> = rows.iter().collect();
        let reference = Reference {
            kind: ReferenceKind::RichardsonLimit,
            sweep: "convergence".into(),
            id: "ref".into(),
            m: 16,
            n_l: 88,
            a: rows[2].a,
            psi: 1.0,
            uncertainty: None,
            order: None,
        };
        let at = speed_at(1e-3, &refs, Some(reference));
        assert_eq!(at.excluded_other_a, 1);
        let ids: Vec<&str> = at.runs.iter().map(|r| r.id.as_str()).collect();
        assert_eq!(ids, ["a", "c"]);
    }

    fn run(method: &str, n_l: usize, time: f64, error: f64) -> SpeedRun {
        SpeedRun {
            id: format!("{method}-{n_l}"),
            method: method.into(),
            m: n_l / 11,
            n_l,
            k: 1e-3,
            converged: true,
            stop: "converged-gradient".into(),
            iterations: 1,
            time,
            psi: 1.0,
            error,
            trace: Vec::new(),
            solver_times_to: SOLVER_TARGETS
                .iter()
                .map(|&t| time_to(&[[0.1, 1.0], [time / 2.0, 1e-3], [time, 1e-9]], t))
                .collect(),
        }
    }

    #[test]
    fn pareto_and_recommendations_on_a_known_set() {
        let runs = vec![
            run("newton", 87, 0.4, 3e-2),
            run("lbfgs", 87, 0.9, 3e-2),
            run("newton", 174, 1.4, 8e-3),
            run("cg", 174, 9.0, 8e-3),
            run("newton", 261, 4.0, 2e-3),
            run("fire", 261, 3.0, 5e-5),
        ];
        let pts: Vec<(f64, f64)> = runs.iter().map(|r| (r.time, r.error)).collect();
        assert_eq!(pareto_front(&pts), vec![0, 2, 5]);
        let mut reference = Reference {
            kind: ReferenceKind::RichardsonLimit,
            sweep: "convergence".into(),
            id: "ref".into(),
            m: 32,
            n_l: 348,
            a: 12.557,
            psi: 1.0,
            uncertainty: Some(1e-5),
            order: Some(2.0),
        };
        assert_eq!(TARGETS, [5e-2, 2e-2, 1e-2, 1e-3]);
        let rec = recommend(&runs, Some(&reference), &TARGETS);
        assert_eq!(rec[0].choice, Some(0), "5e-2: newton at 87 is fastest");
        assert_eq!(rec[1].choice, Some(2), "2e-2: newton at 174 is fastest");
        assert_eq!(rec[1].label.as_deref(), Some("newton N_l=174"));
        assert_eq!(rec[2].choice, Some(2));
        assert_eq!(rec[3].choice, Some(5), "1e-3: only fire at 261 gets there");
        // a reference known to 4e-4 cannot verify 1e-3 (safety 3), but 1e-2
        reference.uncertainty = Some(4e-4);
        let rec = recommend(&runs, Some(&reference), &TARGETS);
        assert_eq!(rec[2].choice, Some(2));
        assert_eq!(rec[3].choice, None);
        assert!(rec[3].note.contains("not verifiable"), "{}", rec[3].note);
        // an unreached target names the mesh that would reach it at the
        // observed order: from fire at N_l = 261 (5e-5), 261·√5 ≈ 584
        reference.uncertainty = Some(1e-7);
        let rec = recommend(&runs, Some(&reference), &[1e-5]);
        assert_eq!(rec[0].choice, None);
        assert!(rec[0].note.contains("N_l ≈ 584"), "{}", rec[0].note);
        // without an order it is simply unreached
        let rec = recommend(&runs, None, &[1e-6]);
        assert_eq!(rec[0].note, "no tested configuration reaches it");
    }

    #[test]
    fn solver_times_and_thinning() {
        let runs = vec![run("newton", 87, 0.4, 0.0), run("cg", 87, 2.0, 0.0)];
        // SOLVER_TARGETS = 1e-2, 1e-4, 1e-6 on traces reaching 1e-3 at t/2
        let st = solver_times(&runs);
        assert_eq!(st.len(), 3);
        assert_eq!(
            st[0].times,
            vec![("newton".into(), Some(0.2)), ("cg".into(), Some(1.0))]
        );
        assert_eq!(st[0].fastest.as_deref(), Some("newton"));
        assert_eq!(st[1].times[1], ("cg".into(), Some(2.0)));
        assert_eq!(st[2].times[0], ("newton".into(), Some(0.4)));
        assert_eq!(time_to(&[[0.1, 1.0], [0.2, 1e-3]], 1e-12), None);
        // thinning keeps first and last, at most n points, in order
        let pts: Vec<[f64; 2]> = (0..10_000)
            .map(|i| [i as f64 * 1e-3, 1.0 / (1.0 + i as f64)])
            .collect();
        let t = thin(&pts, 50);
        assert!(t.len() <= 50 && t.len() > 20, "{}", t.len());
        assert_eq!(t[0], pts[0]);
        assert_eq!(t.last(), pts.last());
        assert!(t.windows(2).all(|w| w[0][0] < w[1][0]));
        assert_eq!(thin(&pts[..10], 50).len(), 10);
    }
}

//! Every analysis from the loaded rows (and the branches in k, followed
//! before): claims, consistency, speed, failures, shape pairs and
//! performance ([`analyse`]), and the claims'
//! stand-in equilibria ([`with_stand_ins`]).

use super::cases::CaseRow;
use super::plan::{self, Role};
use super::{
    branches, claims, convergence, failures, findings, minimality, pairs, rules, scaling, speed,
    Pairs, Performance, StudyData, StudyOutput, SweepRun,
};
use crate::sweep::grid::SweepModel;
use latcon_report::{Erratum, Verdict};
use latcon_scene::mutant::Mutant;

use super::sections::*;

pub(crate) fn of<'a>(rows: &'a [CaseRow], key: &str) -> Vec<&'a CaseRow> {
    rows.iter().filter(|r| r.sweep == key).collect()
}

/// All analyses and sections from the loaded rows.
pub(crate) fn analyse(
    plan: &plan::Plan,
    rows: &[CaseRow],
    runs: &[SweepRun],
    scaling: scaling::ScalingSeries,
    branches: (Vec<branches::BandBranch>, f64),
    mutant: Option<Mutant>,
) -> StudyOutput {
    let (branches, branches_time) = branches;
    let main = of(rows, "main");
    let m0 = main.iter().map(|r| r.m).min().unwrap_or(0);
    let main_m0: Vec<&CaseRow> = main.iter().copied().filter(|r| r.m == m0).collect();
    let main_fine: Vec<&CaseRow> = main.iter().copied().filter(|r| r.m != m0).collect();
    let conv_rows = of(rows, "convergence");
    let failure_rows: Vec<&CaseRow> = rows
        .iter()
        .filter(|r| r.sweep.starts_with("failures-"))
        .collect();
    let (main_claims, stand_ins) = with_stand_ins(&main, &failure_rows);
    // the paper's claims rest on the paper-resolution sweep where there is
    // one (its bands have no stand-ins: no other minimiser runs on them)
    let resolved = of(rows, plan::PAPER_RESOLUTION);
    let on_paper_resolution = !resolved.is_empty();
    let claim_rows = if resolved.is_empty() {
        main_claims.clone()
    } else {
        resolved
    };
    let mut k6: Vec<&CaseRow> = claim_rows.clone();
    k6.extend(conv_rows.iter().copied());
    let conv = convergence::study(&conv_rows, plan.convergence_a);
    let mut claims = claims::evaluate_all(&claim_rows, &k6, Some(&conv), mutant);
    // C14: every lattice equilibrium of every start and minimiser
    let c14_rows: Vec<&CaseRow> = rows
        .iter()
        .filter(|r| r.model == SweepModel::Lattice)
        .filter(|r| r.sweep == "main" || r.sweep == "twisted" || r.sweep.starts_with("failures-"))
        .collect();
    let c14_bands: Vec<&CaseRow> = c14_rows
        .iter()
        .copied()
        .filter(|r| r.k >= claims::metastable::K_LARGE)
        .collect();
    claims.push(claims::resolution::at_paper_resolution(
        claims::metastable(&c14_rows, &branches::band_states(&branches)),
        claims::resolution::coarsest(&c14_bands),
    ));
    let lattice_rows: Vec<&CaseRow> = rows
        .iter()
        .filter(|r| r.model == SweepModel::Lattice)
        .collect();
    let minimality = minimality::minimality_across_k(&main_claims, &lattice_rows);

    // speed: the gradient sweeps plus Newton's convergence runs (the
    // reference: the Richardson limit, else the finest run, which then is
    // not a point of its own chart)
    let mut speed_rows: Vec<&CaseRow> = rows
        .iter()
        .filter(|r| r.sweep.starts_with("speed-"))
        .collect();
    speed_rows.extend(conv_rows.iter().copied());
    let speed: Vec<speed::SpeedAtK> = plan
        .speed_k
        .iter()
        .map(|&k| {
            let at = conv.at(k);
            let finest = conv_rows
                .iter()
                .filter(|r| r.k == k && r.usable())
                .max_by_key(|r| r.n_l);
            let seq = at.and_then(|a| a.sequence("psi"));
            let reference = finest.map(|r| {
                let limit = seq.and_then(|s| match (s.limit, s.limit_uncertainty) {
                    (Some(l), Some(u)) if s.n_l.last() == Some(&r.n_l) => Some((l, u)),
                    _ => None,
                });
                let (kind, psi, uncertainty) = match limit {
                    Some((l, u)) => (speed::ReferenceKind::RichardsonLimit, l, Some(u)),
                    None => (
                        speed::ReferenceKind::FinestMesh,
                        r.psi().unwrap_or(f64::NAN),
                        seq.and_then(|s| {
                            s.n_l
                                .iter()
                                .position(|&n| n == r.n_l)
                                .and_then(|i| s.error_estimates[i])
                        }),
                    ),
                };
                speed::Reference {
                    kind,
                    sweep: r.sweep.clone(),
                    id: r.id.clone(),
                    m: r.m,
                    n_l: r.n_l,
                    a: r.a,
                    psi,
                    uncertainty,
                    order: seq.and_then(|s| s.order),
                }
            });
            speed::speed_at(k, &speed_rows, reference)
        })
        .collect();

    // failures: Newton from the main sweep, the others from their sweeps
    let mut per_method = vec![("newton".to_string(), None, main_m0.clone())];
    for s in plan.sweeps.iter().filter(|s| s.role == Role::Failures) {
        per_method.push((s.method.clone(), s.budget, of(rows, &s.key)));
    }
    let fmap = failures::failure_map(m0, &per_method);

    // pairs
    let mut lattice_newton = main.clone();
    lattice_newton.extend(of(rows, "twisted"));
    let continuum = of(rows, "continuum");
    let model_pairs = pairs::model_pairs(&lattice_newton, &continuum);
    let mut all_newton = lattice_newton.clone();
    all_newton.extend(continuum.iter().copied());
    let start_pairs = pairs::start_pairs(&all_newton);

    let main_run = runs.iter().find(|r| r.role == Role::Main);
    let performance = performance(&main_m0, main_run);

    let sections = vec![
        claims_section(&claims, &minimality, &stand_ins, on_paper_resolution),
        energies_section(
            &main_m0,
            &main_fine,
            rows,
            &model_pairs,
            &start_pairs,
            &performance,
        ),
        failures_section(&fmap),
        branches::section::branches_section(&branches, branches_time),
        speed_section(&speed, plan, &scaling),
        convergence_section(&conv),
        figures_section(&main_m0, plan.size),
    ];
    let errata = claims
        .iter()
        .filter(|c| c.verdict == Verdict::Fails)
        .map(|c| Erratum {
            id: c.id.clone(),
            claim: c.statement.clone(),
            printed: c.expected.clone(),
            measured: c.measured.clone(),
            verdict: Verdict::Fails,
            location: c.source.clone(),
            note: c.reason.clone(),
        })
        .collect();
    let findings = findings::study_findings(&claims, &speed);
    let data = StudyData {
        size: plan.size.as_str(),
        wall_time: None,
        sweeps: runs.to_vec(),
        performance,
        cases: rows.to_vec(),
        claims,
        consistency: [minimality],
        rules: rules::rules(),
        convergence: conv,
        speed: speed.clone(),
        scaling,
        failures: fmap,
        pairs: Pairs {
            lattice_vs_continuum: model_pairs,
            starts: start_pairs,
        },
        branches,
    };
    StudyOutput {
        sections,
        errata,
        findings,
        speed,
        data,
    }
}

/// The paper-resolution lattice sweep's timing (deliverable 9).
fn performance(main_m0: &[&CaseRow], run: Option<&SweepRun>) -> Performance {
    let decades: Vec<&&CaseRow> = main_m0
        .iter()
        .filter(|r| (r.k.log10() - r.k.log10().round()).abs() < 1e-9)
        .collect();
    Performance {
        m: main_m0.first().map(|r| r.m),
        bands: main_m0.len(),
        decade_bands: decades.len(),
        decade_bands_case_time: decades.iter().map(|r| r.wall_time).sum::<f64>(),
        all_bands_case_time: main_m0.iter().map(|r| r.wall_time).sum::<f64>(),
        sweep_wall_time: run.filter(|r| r.ran > 0).map(|r| r.elapsed),
        sweep_ran_cases: run.map(|r| r.ran),
        converged: main_m0.iter().filter(|r| r.converged).count(),
    }
}

/// The claims' equilibria: each Newton row of `main`, or where it is not
/// usable, the lowest-Ψ usable equilibrium another minimiser found for the
/// same band (`others`: the failure sweeps, same start and mesh). Returns
/// the rows and one line per stand-in.
fn with_stand_ins<'a>(
    main: &[&'a CaseRow],
    others: &[&'a CaseRow],
) -> (Vec<&'a CaseRow>, Vec<String>) {
    let mut notes = Vec::new();
    let rows = main
        .iter()
        .map(|&r| {
            if r.usable() {
                return r;
            }
            let best = others
                .iter()
                .copied()
                .filter(|o| {
                    o.usable() && o.m == r.m && o.a_pi == r.a_pi && o.k == r.k && o.start == r.start
                })
                .filter(|o| o.psi().is_some_and(f64::is_finite))
                .min_by(|a, b| {
                    a.psi()
                        .unwrap_or(f64::NAN)
                        .total_cmp(&b.psi().unwrap_or(f64::NAN))
                });
            match best {
                Some(b) => {
                    notes.push(format!(
                        "{} (m = {}): Newton {}; {} stands in (Ψ = {:.6e})",
                        r.label(),
                        r.m,
                        r.unusable_reason().unwrap_or_default(),
                        b.method_name(),
                        b.psi().unwrap_or(f64::NAN)
                    ));
                    b
                }
                None => r,
            }
        })
        .collect();
    (rows, notes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cases::Energies;

    fn row(method: &str, k: f64, psi: f64, converged: bool) -> CaseRow {
        CaseRow {
            sweep: if method == "newton" {
                "main".into()
            } else {
                format!("failures-{method}")
            },
            id: format!("lattice_sadowsky_m8_a1pi_k{k:e}"),
            model: crate::sweep::grid::SweepModel::Lattice,
            start: latcon_scene::StartShape::Sadowsky,
            method: Some(method.parse().unwrap()),
            m: 8,
            a_pi: 1,
            k,
            converged,
            // converged rows passed the Hessian test (untested rows do not
            // count, see CaseRow::usable)
            stable: converged.then_some(true),
            lattice: Some(Energies {
                psi,
                psi_s: 0.0,
                psi_b: psi,
            }),
            ..Default::default()
        }
    }

    #[test]
    fn a_failed_newton_row_gets_the_lowest_counting_stand_in() {
        let main = [
            row("newton", 1.0, 3.2, false),
            row("newton", 0.1, 0.4, true),
        ];
        let others = [
            row("cg", 1.0, 2.8, true),
            row("lbfgs", 1.0, 2.7, true),
            row("fire", 1.0, 1.0, false), // lower, but did not converge
            row("lbfgs", 0.1, 0.3, true), // Newton counts here: no stand-in
        ];
        let main_refs: Vec<&CaseRow> = main.iter().collect();
        let other_refs: Vec<&CaseRow> = others.iter().collect();
        let (rows, notes) = with_stand_ins(&main_refs, &other_refs);
        assert_eq!(rows[0].method_name(), "lbfgs");
        assert_eq!(rows[0].psi(), Some(2.7));
        assert_eq!(rows[1].method_name(), "newton");
        assert_eq!(notes.len(), 1);
        assert!(notes[0].contains("lbfgs stands in"), "{}", notes[0]);
        // nothing counts: the Newton row stays (and keeps the claim undecided)
        let (rows, notes) = with_stand_ins(&main_refs[..1], &other_refs[2..3]);
        assert_eq!(rows[0].method_name(), "newton");
        assert!(notes.is_empty());
    }
}

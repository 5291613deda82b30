//! The Möbius study: the paper's Möbius-band results re-run with both
//! models on identical meshes, its claims evaluated, mesh convergence,
//! speed against accuracy, failure maps and paper-like figures
//! (Kleiman, Hinz & Fried, main §3, §5; SI §2, §3.3).
//!
//! Entry point: [`mobius_study`] runs the study's sweeps (resumable: a
//! rerun into the same directory skips finished cases) and returns report
//! [`Section`]s (claims table, Möbius energies, failure map, speed vs
//! accuracy, mesh convergence, figures), [`Erratum`]s for the claims the
//! measurements contradict, and every number as JSON.
//!
//! Lives here, one job per file:
//! * [`plan`] — the sweeps of each [`StudySize`];
//! * [`cases`] — the case table read from the sweeps (and quantities
//!   recomputed from the final states);
//! * [`claims`] — the claim evaluators (pure);
//! * [`minimality`] — the study's consistency check across `k` (the
//!   premise of an identity the paper states as a finding);
//! * [`rules`] — the declared thresholds and rules, with when each was set;
//! * [`convergence`] — observed order, Richardson extrapolation;
//! * [`speed`] — speed against accuracy, Pareto front, recommendations;
//! * [`failures`] — outcome categories, the failure map;
//! * [`pairs`] — lattice vs continuum and start vs start shape distances;
//! * [`figures`] — the paper-like charts.
//!
//! Output layout under `out`: `sweeps/<size>-<sweep>/` holds each sweep
//! (its `cases/`, `results.json`, `timings.json`, `states/*.f64` final
//! positions and `vtk/*.vtu` final shapes with point fields).

pub mod cases;
pub mod claims;
pub mod convergence;
pub mod failures;
pub mod figures;
pub mod minimality;
pub mod pairs;
pub mod plan;
pub mod rules;
pub mod speed;

use std::path::Path;
use std::time::Instant;

use serde::Serialize;

pub use plan::StudySize;

use crate::report::charts::{Axis, ChartSpec, LineChart, ScatterChart, Series, SeriesStyle};
use crate::report::{Block, ChartRef, Datum, Erratum, Section, Table, Verdict};
use crate::sweep::grid::SweepModel;
use crate::sweep::{run_sweep, RunnerOptions, Shard, Sweep};
use cases::{a_label, k_label, CaseRow};
use plan::Role;

/// What the study hands to the report.
#[derive(Debug, Clone)]
pub struct StudyOutput {
    /// In order: claims table, Möbius energies, failure map, speed vs
    /// accuracy, mesh convergence, figures.
    pub sections: Vec<Section>,
    /// Claims the measurements contradict.
    pub errata: Vec<crate::report::Erratum>,
    /// Speed against accuracy at each `k` (also in `data`), for the
    /// report's headline.
    pub speed: Vec<speed::SpeedAtK>,
    /// Every case and every analysis (serialised into the report's
    /// `results.json`).
    pub data: StudyData,
}

/// Every case and every analysis of the study, as the report records them.
#[derive(Debug, Clone, Serialize)]
pub struct StudyData {
    pub size: &'static str,
    /// Seconds spent (absent until the study has run).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wall_time: Option<WallTime>,
    pub sweeps: Vec<SweepRun>,
    pub performance: Performance,
    pub cases: Vec<CaseRow>,
    pub claims: Vec<claims::Claim>,
    pub consistency: [claims::Claim; 1],
    pub rules: Vec<rules::Rule>,
    pub convergence: convergence::ConvergenceStudy,
    pub speed: Vec<speed::SpeedAtK>,
    pub failures: failures::FailureMap,
    pub pairs: Pairs,
}

/// The study's wall times (s).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct WallTime {
    pub sweeps: f64,
    pub analysis: f64,
    pub total: f64,
}

/// Shape pairs: lattice against continuum, start against start.
#[derive(Debug, Clone, Serialize)]
pub struct Pairs {
    pub lattice_vs_continuum: Vec<pairs::ModelPair>,
    pub starts: Vec<pairs::StartPair>,
}

/// The paper-resolution lattice sweep's timing (deliverable 9).
#[derive(Debug, Clone, Serialize)]
pub struct Performance {
    /// The paper-resolution `m`.
    pub m: Option<usize>,
    pub bands: usize,
    /// Bands whose `k` is a power of ten.
    pub decade_bands: usize,
    pub decade_bands_case_time: f64,
    pub all_bands_case_time: f64,
    /// This run's wall time of the sweep (`None`: no case ran now).
    pub sweep_wall_time: Option<f64>,
    pub sweep_ran_cases: Option<usize>,
    pub converged: usize,
}

/// One sweep as it ran.
#[derive(Debug, Clone, Serialize)]
pub struct SweepRun {
    pub key: String,
    pub role: Role,
    pub method: String,
    pub budget: Option<usize>,
    pub dir: String,
    pub fingerprint: String,
    pub cases: usize,
    pub ran: usize,
    pub skipped: usize,
    pub failed: usize,
    /// Wall time of this run of the sweep (s): skipped cases cost nothing.
    pub elapsed: f64,
    /// Sum of the cases' own wall times (s), whenever they ran.
    pub case_time: f64,
}

/// Cases run at once: one per core (each single-threaded).
fn sweep_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// The `(a/π, k)` of the field heatmaps at each size.
fn field_selection(size: StudySize) -> Vec<(u32, f64)> {
    let collapsed = [
        (1, 1e-1),
        (1, 10f64.powf(-2.0 / 3.0)),
        (1, 10f64.powf(-1.0 / 3.0)),
    ];
    let mut v: Vec<(u32, f64)> = match size {
        StudySize::Quick => vec![(1, 1e-6), (2, 1e-3)],
        StudySize::Default => [1, 4]
            .iter()
            .flat_map(|&a| [(a, 1e-6), (a, 1e-2)])
            .collect(),
        StudySize::Full => [1, 2, 4, 6, 8]
            .iter()
            .flat_map(|&a| [(a, 1e-6), (a, 1e-4), (a, 1e-2)])
            .collect(),
    };
    if size != StudySize::Quick {
        v.extend(collapsed);
    }
    v
}

/// Runs the Möbius study at `size` into `out` (sweeps under
/// `out/sweeps/<size>-<sweep>/`; a rerun resumes) and builds its report
/// sections. `show_progress` draws the sweeps' progress bars and prints a
/// line per stage on stderr.
///
/// # Errors
/// A sweep that cannot be built or written, or a case file that cannot be
/// read back. Cases that fail or do not converge are results, not errors.
pub fn mobius_study(
    size: StudySize,
    out: &Path,
    show_progress: bool,
) -> Result<StudyOutput, String> {
    let t0 = Instant::now();
    let plan = plan::plan(size);
    let jobs = sweep_jobs();
    let mut runs = Vec::new();
    let mut rows: Vec<CaseRow> = Vec::new();
    for s in &plan.sweeps {
        let sweep = Sweep::build("mobius", s.options.clone())
            .map_err(|e| format!("study sweep {}: {e}", s.key))?;
        let dir = out
            .join("sweeps")
            .join(format!("{}-{}", size.as_str(), s.key));
        if show_progress {
            eprintln!(
                "study ({}): sweep {} — {} cases → {}",
                size.as_str(),
                s.key,
                sweep.cases.len(),
                dir.display()
            );
        }
        let options = RunnerOptions {
            out: dir.clone(),
            shard: Shard::ALL,
            retry_failed: false,
            quiet: !show_progress,
            vtk: true,
            states: true,
            jobs,
        };
        let report =
            run_sweep(&sweep, &options).map_err(|e| format!("study sweep {}: {e}", s.key))?;
        if report.interrupted > 0 {
            return Err(format!(
                "interrupted in study sweep {}: {} case(s) not finished and not recorded; finished cases are kept under {}, rerun the same command to resume",
                s.key,
                report.interrupted,
                dir.display()
            ));
        }
        let loaded = cases::load_sweep(&sweep, &dir, &s.key)?;
        runs.push(SweepRun {
            key: s.key.clone(),
            role: s.role,
            method: s.method.clone(),
            budget: s.budget,
            dir: dir.display().to_string(),
            fingerprint: sweep.fingerprint.clone(),
            cases: sweep.cases.len(),
            ran: report.ran,
            skipped: report.skipped,
            failed: report.failed + report.skipped_errors,
            elapsed: report.elapsed,
            case_time: loaded
                .iter()
                .map(|r| r.wall_time)
                .filter(|t| t.is_finite())
                .sum(),
        });
        rows.extend(loaded);
    }
    let sweeps_time = t0.elapsed().as_secs_f64();
    if show_progress {
        eprintln!(
            "study ({}): sweeps done in {sweeps_time:.1} s; analysing",
            size.as_str()
        );
    }
    let t1 = Instant::now();
    let mut built = analyse(&plan, &rows, &runs);
    let analysis_time = t1.elapsed().as_secs_f64();
    built.data.wall_time = Some(WallTime {
        sweeps: sweeps_time,
        analysis: analysis_time,
        total: t0.elapsed().as_secs_f64(),
    });
    if let Some(s) = built.sections.first_mut() {
        s.blocks.push(Block::KeyValues(vec![
            ("study size".into(), size.as_str().into()),
            ("cases".into(), rows.len().into()),
            (
                "cases run now".into(),
                runs.iter().map(|r| r.ran).sum::<usize>().into(),
            ),
            ("wall time of the sweeps (s)".into(), sweeps_time.into()),
            ("wall time of the analysis (s)".into(), analysis_time.into()),
        ]));
    }
    Ok(built)
}

fn of<'a>(rows: &'a [CaseRow], key: &str) -> Vec<&'a CaseRow> {
    rows.iter().filter(|r| r.sweep == key).collect()
}

fn chart(name: &str, caption: &str, spec: ChartSpec) -> Block {
    ChartRef::block(name, caption, spec)
}

/// All analyses and sections from the loaded rows.
fn analyse(plan: &plan::Plan, rows: &[CaseRow], runs: &[SweepRun]) -> StudyOutput {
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
    let mut k6: Vec<&CaseRow> = main_claims.clone();
    k6.extend(conv_rows.iter().copied());
    let conv = convergence::study(&conv_rows, plan.convergence_a);
    let claims = claims::evaluate_all(&main_claims, &k6, Some(&conv));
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
        claims_section(&claims, &minimality, &stand_ins),
        energies_section(
            &main_m0,
            &main_fine,
            rows,
            &model_pairs,
            &start_pairs,
            &performance,
        ),
        failures_section(&fmap),
        speed_section(&speed, plan),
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
        failures: fmap,
        pairs: Pairs {
            lattice_vs_continuum: model_pairs,
            starts: start_pairs,
        },
    };
    StudyOutput {
        sections,
        errata,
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
                        b.method,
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

fn claims_section(
    claims: &[claims::Claim],
    minimality: &claims::Claim,
    stand_ins: &[String],
) -> Section {
    let count = |v: Verdict| claims.iter().filter(|c| c.verdict == v).count();
    let stand_ins = if stand_ins.is_empty() {
        String::new()
    } else {
        format!(
            "\n\nWhere Newton's equilibrium does not count, the lowest-Ψ counting equilibrium of another minimiser on the same band stands in (a rule introduced after the results were seen, see the rules table):\n\n{}",
            stand_ins.iter().map(|l| format!("- {l}")).collect::<Vec<_>>().join("\n")
        )
    };
    let mut s = Section::new("mobius-claims", "Möbius bands: the paper's claims").with_intro(format!(
        "Each claim of the paper about Möbius bands is tested as a hypothesis on the study's equilibria (lattice model, Sadowsky-type start, Newton, unless the claim says otherwise). A case counts only if it converged and is not a saddle (self-intersecting shapes count: the paper's model has no self-contact either); a case that does not count makes the claim inconclusive for its group unless the others already contradict it. Thresholds are stated in each row (tolerance column) and declared, with when each was set, in the rules table below: they were written while the study was developed, and {} came after results had been seen.{stand_ins}\n\n{} hold, {} fail, {} inconclusive. The numbers behind each verdict follow the table.",
        {
            let late: Vec<&str> = rules::rules()
                .into_iter()
                .filter(|r| r.set.starts_with("after"))
                .map(|r| r.name)
                .collect();
            format!("{} ({})", late.len(), late.join(", "))
        },
        count(Verdict::Holds),
        count(Verdict::Fails),
        count(Verdict::Inconclusive)
    ));
    s.blocks.push(Block::CheckTable(
        claims.iter().map(|c| c.check_row()).collect(),
    ));
    s.blocks.push(Block::Paragraph(
        "Not a claim but an identity: the paper's “Ψ (normalised by k) decreases monotonically as k increases” \
         holds for every model whose minimiser finds minima on one branch. Proof: with Ψ(k; x) = Ψ_s(x) + Ψ_b(x) \
         and Ψ_b ∝ k, the envelope theorem gives d(Ψ/k)/dk = −Ψ_s/k² ≤ 0 along a branch of minima; between \
         global minima at k₁ < k₂, Ψ(k₂)/k₂ ≤ Ψ(k₂; x₁)/k₂ = Ψ_s(x₁)/k₂ + Ψ_b(x₁)/k₁ ≤ Ψ(k₁)/k₁. \
         (Raw Ψ cannot decrease: dΨ/dk = Ψ_b/k ≥ 0.) What can fail is the premise, and this consistency check \
         of the study tests it:"
            .into(),
    ));
    s.blocks
        .push(Block::CheckTable(vec![minimality.check_row()]));
    s.blocks.push(Block::Paragraph(format!(
        "`{}` — {}. Verdict: {} — {}",
        minimality.id,
        minimality.title,
        minimality.verdict.label(),
        minimality.reason
    )));
    s.blocks.push(Block::Table(minimality.numbers.clone()));
    s.blocks.push(Block::Table(rules::rules_table()));
    let mut previous: Option<&Table> = None;
    for c in claims {
        s.blocks.push(Block::Paragraph(format!(
            "`{}` — {}. Paper ({}): “{}”. Verdict: {} — {}",
            c.id,
            c.title,
            c.source,
            c.statement,
            c.verdict.label(),
            c.reason
        )));
        // (claims that rest on the same numbers show them once)
        if !c.numbers.rows.is_empty() && previous != Some(&c.numbers) {
            s.blocks.push(Block::Table(c.numbers.clone()));
        }
        previous = Some(&c.numbers);
    }
    s
}

fn case_table(rows: &[&CaseRow], caption: &str) -> Table {
    let mut sorted = rows.to_vec();
    sorted.sort_by(|a, b| {
        (a.model.as_str(), a.start.as_str(), a.m, a.a_pi)
            .cmp(&(b.model.as_str(), b.start.as_str(), b.m, b.a_pi))
            .then(a.k.total_cmp(&b.k))
    });
    Table {
        caption: caption.into(),
        columns: [
            "model",
            "start",
            "m",
            "N_l",
            "a",
            "k",
            "Ψ",
            "Ψ_s",
            "Ψ_b",
            "Ψ/k",
            "Ψ_s/k",
            "Ψ_b/k",
            "continuum Ψ (own)",
            "H² part",
            "K part",
            "κ peaks/zeros",
            "τ peaks/zeros",
            "switching",
            "self-int. pairs",
            "Hessian",
            "stop",
            "iterations",
            "wall time (s)",
        ]
        .map(String::from)
        .to_vec(),
        rows: sorted
            .iter()
            .map(|r| {
                let e = r.lattice;
                let b = r.continuum.or(r.shape.map(|s| s.bending_exact));
                let p = r.paper_counts;
                vec![
                    r.model.as_str().into(),
                    r.start.as_str().into(),
                    r.m.into(),
                    r.n_l.into(),
                    a_label(r.a_pi).into(),
                    k_label(r.k).into(),
                    e.map(|e| e.psi).into(),
                    e.map(|e| e.psi_s).into(),
                    e.map(|e| e.psi_b).into(),
                    e.map(|e| e.psi / r.k).into(),
                    e.map(|e| e.psi_s / r.k).into(),
                    e.map(|e| e.psi_b / r.k).into(),
                    r.continuum.map(|c| c.psi).into(),
                    b.map(|b| b.psi_b_h2).into(),
                    b.map(|b| b.psi_b_k).into(),
                    p.map(|p| format!("{}/{}", p.curvature_peaks, p.curvature_zeros))
                        .into(),
                    p.map(|p| format!("{}/{}", p.torsion_peaks, p.torsion_zeros))
                        .into(),
                    p.map(|p| p.switching_points).into(),
                    r.self_intersections.into(),
                    match r.stable {
                        Some(true) => "stable".into(),
                        Some(false) => "saddle".into(),
                        None => Datum::Null,
                    },
                    match &r.error {
                        Some(e) => format!("error: {e}").into(),
                        None => r.stop.clone().into(),
                    },
                    r.iterations.into(),
                    r.wall_time.into(),
                ]
            })
            .collect(),
    }
}

fn energies_section(
    main_m0: &[&CaseRow],
    main_fine: &[&CaseRow],
    rows: &[CaseRow],
    model_pairs: &[pairs::ModelPair],
    start_pairs: &[pairs::StartPair],
    performance: &Performance,
) -> Section {
    let perf = performance;
    let shown = |v: Option<usize>| v.map_or("null".to_string(), |v| v.to_string());
    let timing = match perf.sweep_wall_time {
        Some(t) => format!(
            "this run of the sweep took {t:.1} s wall ({} bands, {} at a time)",
            shown(perf.sweep_ran_cases),
            sweep_jobs()
        ),
        None => {
            "this run resumed the sweep (no case ran), so its wall time was not measured now".into()
        }
    };
    let mut s = Section::new("mobius-energies", "Möbius bands: energies").with_intro(format!(
        "Energies of the equilibria (SI nondimensionalisation Ψ = E/(k_l A), w = 1), normalised by k as in the paper. The H² and K parts are the continuum vertex bending energy (lattice-exact moduli) of the same shape for lattice runs, and the continuum model's own for continuum runs. Centreline counts are in the paper's convention (see the claims). Final shapes with point fields (H², K, ε², energy densities) are under sweeps/*/vtk/.\n\nPerformance (m = {}, lattice, Newton, single-threaded cases, {} at a time): the {} bands with k a power of ten (the paper's 35 on the full grid) took {:.1} s of case time, all {} bands {:.1} s; {timing}.",
        shown(perf.m),
        sweep_jobs(),
        perf.decade_bands,
        perf.decade_bands_case_time,
        perf.bands,
        perf.all_bands_case_time,
    ));
    for c in figures::energy_charts(main_m0, main_fine) {
        s.blocks.push(Block::Chart(c));
    }
    for c in figures::continuum_charts(main_m0) {
        s.blocks.push(Block::Chart(c));
    }
    let all: Vec<&CaseRow> = rows
        .iter()
        .filter(|r| matches!(r.sweep.as_str(), "main" | "twisted" | "continuum"))
        .collect();
    s.blocks.push(Block::Table(case_table(
        &all,
        "Every equilibrium of the main, twisted-annulus and continuum sweeps (Newton)",
    )));
    if !model_pairs.is_empty() {
        s.blocks.push(Block::Table(Table {
            caption: "Lattice vs continuum equilibria on the same mesh and start: bending energies and shape distance (RMS over vertices, units of w, after the best glide relabelling and proper rigid motion; mirror: distance to the mirror image)".into(),
            columns: ["continuum model", "start", "m", "a", "k", "Ψ_b lattice", "Ψ_b continuum", "Ψ (lattice energy) of lattice shape", "… of continuum shape", "RMS distance", "mirror RMS", "max distance", "both usable"]
                .map(String::from)
                .to_vec(),
            rows: model_pairs
                .iter()
                .map(|p| {
                    vec![
                        p.continuum_model.as_str().into(),
                        p.start.as_str().into(),
                        p.m.into(),
                        a_label(p.a_pi).into(),
                        k_label(p.k).into(),
                        p.lattice_psi_b.into(),
                        p.continuum_psi_b.into(),
                        p.lattice_psi.into(),
                        p.lattice_psi_of_continuum_shape.into(),
                        p.rms.into(),
                        p.mirror_rms.into(),
                        p.max.into(),
                        p.both_usable.into(),
                    ]
                })
                .collect(),
        }));
    }
    if !start_pairs.is_empty() {
        let lower = start_pairs
            .iter()
            .filter(|p| p.both_usable && p.relative_difference < -1e-6)
            .count();
        let same = start_pairs
            .iter()
            .filter(|p| p.both_usable && p.relative_difference.abs() <= 1e-6)
            .count();
        s.blocks.push(Block::Paragraph(format!(
            "Sadowsky-type vs twisted-annulus start: of {} pairs with both equilibria usable, {same} reach the same Ψ (within 1e-6 relative) and in {lower} the twisted-annulus start finds a lower Ψ.",
            start_pairs.iter().filter(|p| p.both_usable).count()
        )));
        s.blocks.push(Block::Table(Table {
            caption: "The two starts' equilibria compared: ΔΨ = (Ψ_twisted − Ψ_Sadowsky)/Ψ_Sadowsky (the minimised model's Ψ) and shape distance".into(),
            columns: ["model", "m", "a", "k", "Ψ Sadowsky", "Ψ twisted", "ΔΨ (rel.)", "RMS distance", "mirror RMS", "self-int. (S/T)", "both usable"]
                .map(String::from)
                .to_vec(),
            rows: start_pairs
                .iter()
                .map(|p| {
                    vec![
                        p.model.as_str().into(),
                        p.m.into(),
                        a_label(p.a_pi).into(),
                        k_label(p.k).into(),
                        p.psi_sadowsky.into(),
                        p.psi_twisted.into(),
                        p.relative_difference.into(),
                        p.rms.into(),
                        p.mirror_rms.into(),
                        format!("{}/{}", p.sadowsky_self_intersecting, p.twisted_self_intersecting).into(),
                        p.both_usable.into(),
                    ]
                })
                .collect(),
        }));
    }
    s
}

fn failures_section(map: &failures::FailureMap) -> Section {
    let mut s = Section::new("mobius-failures", "Möbius bands: where the minimisers fail").with_intro(format!(
        "Every minimiser from the Sadowsky-type start on every (k, a) of the grid at m = {}, gradient tolerance 1e-8. Outcomes: converged; converged to a self-intersecting shape (triangle–triangle test); converged to a saddle (Hessian test); max iterations (the budget in parentheses); line search failed (including a stalled run); non-finite; error.\n\n{}",
        map.m,
        map.summary_lines().iter().map(|l| format!("- {l}")).collect::<Vec<_>>().join("\n")
    ));
    s.blocks.push(chart(
        "mobius-failure-map",
        "Outcome per minimiser and (k, a); cell text: iterations",
        ChartSpec::Heatmap(failures::heatmap(map)),
    ));
    s.blocks.push(Block::Table(failures::table(map)));
    s
}

/// Which realised aspect ratio the speed charts compare, from their runs.
fn same_a_sentence(speed: &[speed::SpeedAtK]) -> String {
    let a: Vec<f64> = speed
        .iter()
        .filter_map(|s| s.reference.as_ref().map(|r| r.a))
        .collect();
    let excluded: usize = speed.iter().map(|s| s.excluded_other_a).sum();
    match crate::harness::prose::range(&a) {
        None => " No reference: no error can be computed.".into(),
        Some((lo, hi)) => format!(
            " Every mesh compared has the reference's realised aspect ratio a = {lo:.6}{} (m chosen with N_l/m fixed), so the error mixes no change of a with the resolution{}.",
            if hi > lo { format!(" to {hi:.6}") } else { String::new() },
            if excluded > 0 {
                format!("; {excluded} run(s) of another realised a are left out")
            } else {
                String::new()
            }
        ),
    }
}

fn speed_section(speed: &[speed::SpeedAtK], plan: &plan::Plan) -> Section {
    let mut s = Section::new("mobius-speed", "Möbius bands: speed against accuracy").with_intro(format!(
        "Lattice model at a = {}, Sadowsky-type start: every minimiser (Newton with adaptive shift, L-BFGS, FIRE, CG) on the meshes m ∈ {:?} (gradient methods with at most {} iterations), and Newton on every mesh of the convergence study. Error: |Ψ − Ψ_ref|/Ψ_ref against the Richardson limit Ψ* (N_l → ∞) of the mesh-convergence study's Newton runs (all of which are points here), or where it has none against the finest converged Newton run; the reference's own uncertainty is stated, and targets below 3× it cannot be verified. The error is discretisation plus solver error: a run's plateau in the traces is its mesh's discretisation error. Time: the minimiser's wall time, cases single-threaded and {} at a time (one per core). The Pareto front (no run both faster and more accurate) is marked.",
        a_label(plan.convergence_a),
        plan.speed_rows,
        plan.size.gradient_budget(),
        sweep_jobs()
    ) + &same_a_sentence(speed));
    let mut advice = Vec::new();
    for at in speed {
        let kl = k_label(at.k);
        let mut sc = ScatterChart::new(
            format!("Speed against accuracy at k = {kl}"),
            "minimiser wall time (s)",
            "relative error of Ψ against the reference",
        );
        for r in &at.runs {
            sc = sc.with_point(r.time, r.error, r.label(), r.method.clone());
        }
        s.blocks.push(chart(
            &format!("mobius-speed-k{}", kl.replace(['^', '(', ')', '/'], "")),
            &format!(
                "Error against wall time at k = {kl}, Pareto front marked; reference: {}",
                at.reference
                    .as_ref()
                    .map_or("none".to_string(), |r| r.describe())
            ),
            ChartSpec::Scatter(sc),
        ));
        let mut tr = LineChart::new(
            format!("Solver traces at k = {kl}: error of Ψ(t) against the reference"),
            "wall time (s)",
            "relative error of Ψ(t)",
        );
        tr.x = Axis::log("wall time (s)");
        tr.y = Axis::log("relative error of Ψ(t)");
        for r in &at.runs {
            let pts: Vec<&[f64; 2]> = r
                .trace
                .iter()
                .filter(|p| p[0] > 0.0 && p[1] > 0.0)
                .collect();
            if pts.len() >= 2 {
                tr.series.push(
                    Series::new(
                        r.label(),
                        pts.iter().map(|p| p[0]).collect(),
                        pts.iter().map(|p| p[1]).collect(),
                    )
                    .with_style(SeriesStyle::Line),
                );
            }
        }
        s.blocks.push(chart(
            &format!("mobius-traces-k{}", kl.replace(['^', '(', ')', '/'], "")),
            &format!("Energy error against time along each run at k = {kl} (plateaus: the mesh's own discretisation error)"),
            ChartSpec::Line(tr),
        ));
        s.blocks.push(Block::Table(Table {
            caption: format!("Runs at k = {kl}"),
            columns: [
                "method",
                "m",
                "N_l",
                "stop",
                "iterations",
                "time (s)",
                "Ψ",
                "error vs reference",
                "Pareto",
            ]
            .map(String::from)
            .to_vec(),
            rows: at
                .runs
                .iter()
                .enumerate()
                .map(|(i, r)| {
                    vec![
                        r.method.as_str().into(),
                        r.m.into(),
                        r.n_l.into(),
                        r.stop.as_str().into(),
                        r.iterations.into(),
                        r.time.into(),
                        r.psi.into(),
                        r.error.into(),
                        at.front.contains(&i).into(),
                    ]
                })
                .collect(),
        }));
        s.blocks.push(Block::Table(Table {
            caption: format!("Recommendation at k = {kl}: the fastest configuration reaching each target accuracy of Ψ"),
            columns: ["target", "configuration", "time (s)", "error", "note"].map(String::from).to_vec(),
            rows: at
                .recommendations
                .iter()
                .map(|r| {
                    vec![
                        r.target.into(),
                        r.label.clone().unwrap_or_else(|| "none".into()).into(),
                        r.time.into(),
                        r.error.into(),
                        r.note.as_str().into(),
                    ]
                })
                .collect(),
        }));
        s.blocks.push(Block::Table(Table {
            caption: format!("Solver only at k = {kl}: seconds for each method to get within the target of its own mesh's minimum (— : never)"),
            columns: std::iter::once("N_l".to_string())
                .chain(std::iter::once("target".to_string()))
                .chain(plan.gradient_methods.iter().cloned().chain(std::iter::once("newton".to_string())))
                .chain(std::iter::once("fastest".to_string()))
                .collect(),
            rows: at
                .solver_times
                .iter()
                .map(|t| {
                    let mut row: Vec<Datum> = vec![t.n_l.into(), t.target.into()];
                    for m in plan.gradient_methods.iter().map(String::as_str).chain(["newton"]) {
                        row.push(t.times.iter().find(|x| x.0 == m).and_then(|x| x.1).into());
                    }
                    row.push(t.fastest.clone().into());
                    row
                })
                .collect(),
        }));
        for r in &at.recommendations {
            advice.push(format!(
                "k = {kl}, target {:.0e}: {}",
                r.target,
                match (&r.label, r.time) {
                    (Some(l), Some(t)) => format!("{l} ({t:.2} s)"),
                    _ => format!("none — {}", r.note),
                }
            ));
        }
    }
    s.blocks.insert(
        0,
        Block::Paragraph(format!(
            "Which to pick (fastest tested configuration reaching the target, from the tables below):\n\n{}",
            advice.iter().map(|a| format!("- {a}")).collect::<Vec<_>>().join("\n")
        )),
    );
    s
}

fn convergence_section(conv: &convergence::ConvergenceStudy) -> Section {
    let mut s = Section::new("mobius-convergence", "Möbius bands: mesh convergence").with_intro(format!(
        "Lattice model, Sadowsky-type start, Newton, a = {} (realised a identical on every mesh to {:.1e}), N_l = round(a√3m/2). Observed order p from the three finest meshes with h = 1/N_l (f = f* + C hᵖ; none when the differences change sign or do not shrink), Richardson limit f* from the two finest. Centreline functionals: max κ, ∫κ² ds, max |τ|, ∫τ² ds; the centreline distance is the RMS distance to the finest mesh's centreline after the best cyclic shift, direction and proper rigid motion (units of w).",
        a_label(conv.a_pi),
        conv.a_spread
    ));
    let mut psi_chart = LineChart::new(
        "Ψ against N_l, relative to the finest mesh",
        "N_l",
        "Ψ / Ψ(finest)",
    )
    .with_ref_line(1.0, "finest");
    let mut err_chart = LineChart::new(
        "Estimated discretisation error |Ψ − Ψ*|/Ψ* (Richardson)",
        "N_l",
        "|Ψ − Ψ*|/Ψ*",
    );
    err_chart.x = Axis::log("N_l");
    err_chart.y = Axis::log("|Ψ − Ψ*|/Ψ*");
    let mut curve_chart = LineChart::new(
        "Centreline functionals against N_l, relative to the finest mesh",
        "N_l",
        "value / value(finest)",
    )
    .with_ref_line(1.0, "finest");
    for at in &conv.per_k {
        let kl = k_label(at.k);
        if let Some(q) = at.sequence("psi") {
            if let Some(&last) = q.values.last() {
                psi_chart.series.push(Series::new(
                    format!("k = {kl}"),
                    q.n_l.iter().map(|&n| n as f64).collect(),
                    q.values.iter().map(|v| v / last).collect(),
                ));
            }
            let pts: Vec<(f64, f64)> = q
                .n_l
                .iter()
                .zip(&q.error_estimates)
                .filter_map(|(&n, e)| e.filter(|e| *e > 0.0).map(|e| (n as f64, e)))
                .collect();
            if !pts.is_empty() {
                err_chart.series.push(Series::new(
                    format!("k = {kl}, p = {:.2}", q.order.unwrap_or(f64::NAN)),
                    pts.iter().map(|p| p.0).collect(),
                    pts.iter().map(|p| p.1).collect(),
                ));
            }
        }
        for (name, label) in [
            ("kappa_l2", "∫κ² ds"),
            ("tau_l2", "∫τ² ds"),
            ("kappa_max", "max κ"),
        ] {
            if let Some(q) = at.sequence(name) {
                if let Some(&last) = q.values.last() {
                    curve_chart.series.push(Series::new(
                        format!("{label}, k = {kl}"),
                        q.n_l.iter().map(|&n| n as f64).collect(),
                        q.values.iter().map(|v| v / last).collect(),
                    ));
                }
            }
        }
    }
    s.blocks.push(chart(
        "mobius-convergence-psi",
        "Ψ against N_l at each k, relative to the finest mesh",
        ChartSpec::Line(psi_chart),
    ));
    s.blocks.push(chart(
        "mobius-convergence-error",
        "Richardson estimate of the discretisation error of Ψ",
        ChartSpec::Line(err_chart),
    ));
    s.blocks.push(chart("mobius-convergence-centreline", "Centreline curvature and torsion functionals against N_l (paper: κ, τ at N_l = 173 and 347)", ChartSpec::Line(curve_chart)));
    let mut seq_rows = Vec::new();
    for at in &conv.per_k {
        let kl = k_label(at.k);
        s.blocks.push(Block::Table(Table {
            caption: format!(
                "Meshes at k = {kl}{}",
                if at.notes.is_empty() {
                    String::new()
                } else {
                    format!(" ({})", at.notes.join("; "))
                }
            ),
            columns: [
                "m",
                "N_l",
                "Ψ",
                "Ψ_s",
                "Ψ_b",
                "Ψ_s/Ψ",
                "max κ",
                "∫κ² ds",
                "max |τ|",
                "∫τ² ds",
                "centreline distance to finest (w)",
                "iterations",
                "wall time (s)",
                "usable",
            ]
            .map(String::from)
            .to_vec(),
            rows: at
                .levels
                .iter()
                .map(|l| {
                    vec![
                        l.m.into(),
                        l.n_l.into(),
                        l.psi.into(),
                        l.psi_s.into(),
                        l.psi_b.into(),
                        (l.psi_s / l.psi).into(),
                        l.kappa_max.into(),
                        l.kappa_l2.into(),
                        l.tau_max.into(),
                        l.tau_l2.into(),
                        l.centreline_distance.into(),
                        l.iterations.into(),
                        l.wall_time.into(),
                        match &l.why_not {
                            None => Datum::from(true),
                            Some(w) => w.as_str().into(),
                        },
                    ]
                })
                .collect(),
        }));
        for q in &at.sequences {
            seq_rows.push(vec![
                Datum::from(kl.clone()),
                q.quantity.as_str().into(),
                q.n_l
                    .iter()
                    .map(|n| n.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
                    .into(),
                q.order.into(),
                q.orders
                    .iter()
                    .map(|o| o.map_or("—".into(), |o| format!("{o:.2}")))
                    .collect::<Vec<_>>()
                    .join(", ")
                    .into(),
                q.values.last().copied().into(),
                q.limit.into(),
                q.error_estimates.first().copied().flatten().into(),
                q.error_estimates.last().copied().flatten().into(),
                q.last_relative_change.into(),
                q.note.as_str().into(),
            ]);
        }
    }
    s.blocks.push(Block::Table(Table {
        caption: "Observed order and Richardson limit of every quantity".into(),
        columns: [
            "k",
            "quantity",
            "N_l",
            "order p (finest three)",
            "orders (each triple)",
            "finest value",
            "Richardson limit",
            "error est. coarsest",
            "error est. finest",
            "last relative change",
            "note",
        ]
        .map(String::from)
        .to_vec(),
        rows: seq_rows,
    }));
    s
}

fn figures_section(main_m0: &[&CaseRow], size: StudySize) -> Section {
    let mut s = Section::new("mobius-figures", "Möbius bands: figures").with_intro(
        "Paper-like figures of the lattice equilibria (Sadowsky-type start, Newton, the main sweep's paper resolution). Curvature profiles are shifted to put the zero of κ at s/L = 1/2; centrelines are drawn in each band's principal-axes frame, scaled by L/2π; fields are on the flattened (reference) strip in material coordinates, log colour scales over five decades below each maximum.",
    );
    for c in figures::curvature_charts(main_m0) {
        s.blocks.push(Block::Chart(c));
    }
    for c in figures::centreline_charts(main_m0) {
        s.blocks.push(Block::Chart(c));
    }
    for c in figures::field_charts(main_m0, &field_selection(size)) {
        s.blocks.push(Block::Chart(c));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use cases::Energies;

    fn row(method: &str, k: f64, psi: f64, converged: bool) -> CaseRow {
        CaseRow {
            sweep: if method == "newton" {
                "main".into()
            } else {
                format!("failures-{method}")
            },
            id: format!("lattice_sadowsky_m8_a1pi_k{k:e}"),
            model: crate::sweep::grid::SweepModel::Lattice,
            start: crate::scene::StartShape::Sadowsky,
            method: method.into(),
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
        assert_eq!(rows[0].method, "lbfgs");
        assert_eq!(rows[0].psi(), Some(2.7));
        assert_eq!(rows[1].method, "newton");
        assert_eq!(notes.len(), 1);
        assert!(notes[0].contains("lbfgs stands in"), "{}", notes[0]);
        // nothing counts: the Newton row stays (and keeps the claim undecided)
        let (rows, notes) = with_stand_ins(&main_refs[..1], &other_refs[2..3]);
        assert_eq!(rows[0].method, "newton");
        assert!(notes.is_empty());
    }
}

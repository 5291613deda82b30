//! "Can these checks fail?": the report rerun under every deliberately wrong
//! model ([`crate::mutant`]) and the table of which check catches which.
//!
//! Lives here: [`run_mutants`] (one report per mutant, each written into
//! `out/mutants/<name>/`), [`MutantTable`] (per check id: the verdict under
//! the true model and under each mutant, and what that says about the
//! check), the declared [`IDENTITIES`] (statements the report shows but
//! does not count, because no model could make them come out otherwise),
//! and the report [`section`].
//!
//! What a row's status means:
//! * **caught** — holds under the true model and fails under at least one
//!   mutant: the check can fail;
//! * **not caught** — holds under the true model and under every mutant: no
//!   evidence that it can fail (a defect of the suite: the mutant test in
//!   `tests/mutants.rs` fails on it);
//! * **fails under the true model** — a finding (an SI value or a paper
//!   claim the measurement contradicts): it evidently can fail; the row
//!   lists the mutants that change its verdict, if any;
//! * **inconclusive under the true model** — the data at this size cannot
//!   decide it (e.g. the mesh-convergence claim needs meshes the quick
//!   study does not run); nothing is shown about its fallibility.

use std::collections::BTreeMap;
use std::path::Path;

use latcon_scene::mutant::{Mutant, MutantTarget};
use serde::Serialize;

use super::{build_report, write_built, ReportOptions};
use latcon_report::{Block, Datum, Report, Section, Table, Verdict};

/// A statement the report makes that no model can fail: shown in its own
/// table with what it restates, never counted among the checks.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Identity {
    /// What the report used to show (display).
    pub id: &'static str,
    /// The check ids that therefore must not be counted (none where only
    /// part of a check was an identity).
    pub ids: &'static [&'static str],
    /// `identity` (cannot come out otherwise), `corollary` (implied by
    /// another check), `paper arithmetic` (no model enters).
    pub kind: &'static str,
    /// What the comparison amounts to.
    pub restates: &'static str,
    /// What the report shows instead.
    pub instead: &'static str,
}

/// Every identity found in the report's checks (issue 9), with what
/// replaced it.
pub const IDENTITIES: &[Identity] = &[
    Identity {
        id: "graphene.area-formula",
        ids: &["graphene.area-formula"],
        kind: "identity",
        restates: "λ + μ_sh of the membrane fit against μ_s of the dilatation probe: the dilatation probe is a row of that fit ([2, 2]), so the two agree whenever the fit does",
        instead: "moduli.bulk: λ + μ_sh fitted without the dilatation probe (shear and uniaxial probes only) against the dilatation probe",
    },
    Identity {
        id: "graphene.area-formula-si",
        ids: &["graphene.area-formula-si"],
        kind: "identity",
        restates: "Y/2(1 + ν) with Y, ν computed from the lattice's λ, μ_sh is μ_sh, algebraically",
        instead: "the graphene table states that Y/2(1 + ν) is the shear modulus; moduli.shear measures μ_sh",
    },
    Identity {
        id: "graphene.width-direction",
        ids: &["graphene.width-direction"],
        kind: "identity",
        restates: "the exponent of k in w, computed from k = kθ/(w²k_l) itself: −2 by construction",
        instead: "the erratum graphene.width-direction-si keeps the finding (the paper's upper bound needs k to grow with w)",
    },
    Identity {
        id: "graphene.area-modulus-bound, graphene.k-l, graphene.width-from-printed",
        ids: &["graphene.area-modulus-bound", "graphene.k-l", "graphene.width-from-printed"],
        kind: "paper arithmetic",
        restates: "the paper's own arithmetic on its own inputs (Y, ν, the printed k_l, kθ): no model enters, so no model mutant can reach them",
        instead: "rows of the graphene table with verdicts computed from their numbers (a misprint shows as “does not follow”, as for kθ: the erratum graphene.k-theta-si)",
    },
    Identity {
        id: "helix.edges-closed-form (annulus half)",
        ids: &[],
        kind: "identity",
        restates: "the annulus energy summed stencil by stencil against the per-direction energies times the direction counts of the same stencils: the same sum",
        instead: "helix.edges-closed-form compares the assembled strip energy (the model's Energy) with the per-direction closed form",
    },
    Identity {
        id: "helix.strip-edge-slope-0, -1, -2",
        ids: &["helix.strip-edge-slope-0", "helix.strip-edge-slope-1", "helix.strip-edge-slope-2"],
        kind: "corollary",
        restates: "given helix.edges-closed-form (a strip's energy is Σ_d n_d u_d exactly), a strip's free-edge slope is fixed by its triplet counts; its difference from the annulus slope measures the strip's end columns, not the model",
        instead: "the strip slopes stay in results.json (data.helix.strip_slope) and in the free-edge chart, for reading",
    },
    Identity {
        id: "dilatation.relaxed-energy",
        ids: &["dilatation.relaxed-energy"],
        kind: "corollary",
        restates: "|E_relaxed/E_uniform − 1| is second order in the relaxed state's displacement from the uniform one",
        instead: "dilatation.relaxed-is-uniform (the displacement itself, at 1e-8)",
    },
    Identity {
        id: "mobius.psi-decreases-with-k",
        ids: &["mobius.psi-decreases-with-k"],
        kind: "identity",
        restates: "Ψ/k decreasing in k along a branch of minima is the envelope theorem, d(Ψ/k)/dk = −Ψ_s/k² ≤ 0 (and for global minima Ψ(k₂)/k₂ ≤ Ψ(k₁)/k₁ follows from minimality): true for every model",
        instead: "mobius.minimality-across-k: each equilibrium's Ψ against every other shape found on its mesh, evaluated at its k (fails when a minimiser or start landed on a higher branch)",
    },
];

/// One mutant, as the table lists it.
#[derive(Debug, Clone, Serialize)]
pub struct MutantInfo {
    pub name: String,
    pub description: String,
    /// What it breaks: the energy or the minimiser (physics, counted), or a
    /// measurement or evaluator (its own table, not counted).
    pub target: MutantTarget,
    /// Check ids whose verdict holds under the true model and fails here.
    pub caught_by: Vec<String>,
}

/// What the mutants say about one check id.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    Caught,
    NotCaught,
    FailsUnderTrueModel,
    InconclusiveUnderTrueModel,
}

impl Status {
    pub fn label(self) -> &'static str {
        match self {
            Status::Caught => "caught",
            Status::NotCaught => "NOT CAUGHT",
            Status::FailsUnderTrueModel => "fails under the true model",
            Status::InconclusiveUnderTrueModel => "inconclusive under the true model",
        }
    }
}

/// One check id across the models.
#[derive(Debug, Clone, Serialize)]
pub struct MutantRow {
    pub id: String,
    /// Under the true model.
    pub truth: Verdict,
    /// Whether the true model's report counts it among the independent
    /// facts (a check row that is neither derived nor informational; not
    /// an erratum).
    pub counted: bool,
    /// By mutant name; a mutant under which the id did not appear is absent.
    pub verdicts: BTreeMap<String, Verdict>,
    /// Relative deviation of measured from expected (absolute where the
    /// expected value is 0; `null` where either is not a number), by
    /// mutant name and `"none"` (the true model): the row's fingerprint. Two
    /// counted rows whose fingerprints agree everywhere measure the same
    /// number ([`MutantTable::restatements`]).
    pub deviations: BTreeMap<String, Option<f64>>,
    pub status: Status,
    /// Mutants under which the verdict differs from the true model's.
    pub changed_by: Vec<String>,
}

/// The whole table.
#[derive(Debug, Clone, Serialize)]
pub struct MutantTable {
    pub mutants: Vec<MutantInfo>,
    pub rows: Vec<MutantRow>,
    pub identities: Vec<Identity>,
}

/// What one report says about one check id or erratum.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Outcome {
    pub verdict: Verdict,
    /// Relative deviation (absolute where the expected value is 0).
    pub deviation: Option<f64>,
    /// A counted check row (not an erratum, not derived, not informational).
    pub counted: bool,
}

/// The relative deviation of `measured` from `expected`, absolute where
/// `expected` is 0; `None` unless both are finite numbers.
fn deviation(expected: &Datum, measured: &Datum) -> Option<f64> {
    let (e, m) = (expected.as_f64()?, measured.as_f64()?);
    let d = (m - e).abs();
    (e.is_finite() && m.is_finite()).then(|| if e != 0.0 { d / e.abs() } else { d })
}

/// Outcome of every check id and erratum of a report (a check row wins
/// where an id is both).
pub fn outcomes_of(report: &Report) -> BTreeMap<String, Outcome> {
    let mut out: BTreeMap<String, Outcome> = report
        .errata
        .iter()
        .map(|e| {
            let o = Outcome {
                verdict: e.verdict,
                deviation: deviation(&e.printed, &e.measured),
                counted: false,
            };
            (e.id.clone(), o)
        })
        .collect();
    for (_, row) in report.checks() {
        let o = Outcome {
            verdict: row.verdict,
            deviation: deviation(&row.expected, &row.measured),
            counted: row.standing.is_counted(),
        };
        out.insert(row.id.clone(), o);
    }
    out
}

/// Verdict of every check id and erratum of a report.
pub fn verdicts_of(report: &Report) -> BTreeMap<String, Verdict> {
    outcomes_of(report)
        .into_iter()
        .map(|(id, o)| (id, o.verdict))
        .collect()
}

/// One mutant's outcomes, by check id.
pub type MutantRun = (Mutant, BTreeMap<String, Outcome>);

/// Two fingerprints agree when every entry of either is in both and equal
/// to `RESTATEMENT` relative (both `null`, both within it, or both at most
/// [`EXACT`]).
pub const RESTATEMENT: f64 = 1e-6;

/// Deviations at most this are rounding (a check that holds to the last
/// digits): two of them are the same "exact" entry, whatever their digits.
pub const EXACT: f64 = 1e-10;

fn same_number(a: Option<f64>, b: Option<f64>) -> bool {
    match (a, b) {
        (None, None) => true,
        (Some(a), Some(b)) => {
            (a.abs() <= EXACT && b.abs() <= EXACT)
                || (a - b).abs() <= RESTATEMENT * a.abs().max(b.abs())
        }
        _ => false,
    }
}

/// Builds the report under each mutant in [`Mutant::ALL`], writing each into
/// `out/mutants/<name>/`; returns each mutant's verdicts.
pub fn run_mutants(out: &Path, options: &ReportOptions) -> Result<Vec<MutantRun>, String> {
    let mut runs = Vec::new();
    for (i, m) in Mutant::ALL.into_iter().enumerate() {
        if !options.quiet {
            eprintln!(
                "mutants: {}/{} {m} — {}",
                i + 1,
                Mutant::ALL.len(),
                m.description()
            );
        }
        let dir = out.join("mutants").join(m.name());
        let t0 = std::time::Instant::now();
        let one = ReportOptions {
            mutant: Some(m),
            mutants: false,
            quiet: true,
            ..options.clone()
        };
        let built = build_report(&dir, &one).map_err(|e| format!("under mutant {m}: {e}"))?;
        write_built(
            &dir,
            &built,
            options.size().as_str(),
            t0.elapsed().as_secs_f64(),
            Some(m),
        )?;
        runs.push((m, outcomes_of(&built.report)));
    }
    Ok(runs)
}

impl MutantTable {
    /// The table from the true model's report and each mutant's outcomes.
    /// A row's status and a mutant's catches count the physics mutants
    /// ([`MutantTarget::is_physics`]) for the rows; a measurement mutant's
    /// catches are listed in its own table.
    pub fn build(truth: &Report, runs: &[MutantRun]) -> Self {
        let truth_outcomes = outcomes_of(truth);
        let physics = |m: &Mutant| m.target().is_physics();
        let mut rows = Vec::new();
        for (id, t) in &truth_outcomes {
            let verdicts: BTreeMap<String, Verdict> = runs
                .iter()
                .filter_map(|(m, v)| v.get(id).map(|x| (m.name().to_string(), x.verdict)))
                .collect();
            let mut deviations: BTreeMap<String, Option<f64>> = runs
                .iter()
                .map(|(m, v)| (m.name().to_string(), v.get(id).and_then(|x| x.deviation)))
                .collect();
            deviations.insert("none".into(), t.deviation);
            let changed_by: Vec<String> = runs
                .iter()
                .filter(|(_, v)| v.get(id).map(|x| x.verdict) != Some(t.verdict))
                .map(|(m, _)| m.name().to_string())
                .collect();
            let caught = runs
                .iter()
                .any(|(m, v)| physics(m) && v.get(id).map(|x| x.verdict) == Some(Verdict::Fails));
            let status = match t.verdict {
                Verdict::Holds if caught => Status::Caught,
                Verdict::Holds => Status::NotCaught,
                Verdict::Fails => Status::FailsUnderTrueModel,
                Verdict::Inconclusive => Status::InconclusiveUnderTrueModel,
            };
            rows.push(MutantRow {
                id: id.clone(),
                truth: t.verdict,
                counted: t.counted,
                verdicts,
                deviations,
                status,
                changed_by,
            });
        }
        let mutants = runs
            .iter()
            .map(|(m, v)| MutantInfo {
                name: m.name().into(),
                description: m.description().into(),
                target: m.target(),
                caught_by: truth_outcomes
                    .iter()
                    .filter(|(id, t)| {
                        t.counted
                            && t.verdict == Verdict::Holds
                            && v.get(*id).map(|x| x.verdict) == Some(Verdict::Fails)
                    })
                    .map(|(id, _)| id.clone())
                    .collect(),
            })
            .collect();
        Self {
            mutants,
            rows,
            identities: IDENTITIES.to_vec(),
        }
    }

    /// Pairs of counted rows whose fingerprints ([`MutantRow::deviations`])
    /// agree to [`RESTATEMENT`] under the true model and every mutant: the
    /// same number reached twice (one of each pair is a restatement and
    /// must be a derived row). A row with no numeric deviation under the
    /// true model has no fingerprint and is never paired.
    pub fn restatements(&self) -> Vec<(String, String)> {
        let counted: Vec<&MutantRow> = self
            .rows
            .iter()
            .filter(|r| r.counted && r.deviations.get("none").copied().flatten().is_some())
            .collect();
        let mut out = Vec::new();
        for (i, a) in counted.iter().enumerate() {
            for b in &counted[i + 1..] {
                let keys = a.deviations.keys().chain(b.deviations.keys());
                let agree = keys.into_iter().all(|k| {
                    same_number(
                        a.deviations.get(k).copied().flatten(),
                        b.deviations.get(k).copied().flatten(),
                    )
                });
                if agree {
                    out.push((a.id.clone(), b.id.clone()));
                }
            }
        }
        out
    }

    /// `{check_id: {"none" | mutant: "holds" | "fails" | "inconclusive"}}`
    /// (`"none"`: the true model).
    pub fn verdicts(&self) -> BTreeMap<String, BTreeMap<String, &'static str>> {
        self.rows
            .iter()
            .map(|r| {
                let mut m: BTreeMap<String, &'static str> = r
                    .verdicts
                    .iter()
                    .map(|(k, v)| (k.clone(), v.label()))
                    .collect();
                m.insert("none".into(), r.truth.label());
                (r.id.clone(), m)
            })
            .collect()
    }

    fn caught_mutants(&self, physics: bool) -> (usize, usize) {
        let of: Vec<&MutantInfo> = self
            .mutants
            .iter()
            .filter(|m| m.target.is_physics() == physics)
            .collect();
        let caught = of.iter().filter(|m| !m.caught_by.is_empty()).count();
        (caught, of.len())
    }

    /// One line for the command's summary.
    pub fn summary_line(&self) -> String {
        let (physics, n_physics) = self.caught_mutants(true);
        let (measurement, n_measurement) = self.caught_mutants(false);
        format!(
            "mutants: {} checks caught, {} not caught, {} fail and {} are inconclusive under the true model; {} of {} physics mutants caught by some check ({} of {} measurement mutants, not counted)",
            self.count(Status::Caught),
            self.count(Status::NotCaught),
            self.count(Status::FailsUnderTrueModel),
            self.count(Status::InconclusiveUnderTrueModel),
            physics,
            n_physics,
            measurement,
            n_measurement
        )
    }

    fn count(&self, s: Status) -> usize {
        self.rows
            .iter()
            .filter(|r| r.counted && r.status == s)
            .count()
    }
}

/// The table of the mutants of one kind and the checks that catch each.
fn mutant_table(t: &MutantTable, physics: bool, caption: &str) -> Table {
    Table {
        caption: caption.into(),
        columns: vec![
            "mutant".into(),
            "breaks".into(),
            "what is wrong".into(),
            "caught by".into(),
        ],
        rows: t
            .mutants
            .iter()
            .filter(|m| m.target.is_physics() == physics)
            .map(|m| {
                vec![
                    Datum::Text(m.name.clone()),
                    Datum::Text(m.target.label().into()),
                    Datum::Text(m.description.clone()),
                    Datum::Text(if m.caught_by.is_empty() {
                        "no check: a blind spot".into()
                    } else {
                        format!("{} checks: {}", m.caught_by.len(), m.caught_by.join(", "))
                    }),
                ]
            })
            .collect(),
    }
}

/// The report section "Can these checks fail?".
pub fn section(t: &MutantTable) -> Section {
    let mut columns = vec!["check".to_string(), "true model".to_string()];
    columns.extend(t.mutants.iter().map(|m| {
        if m.target.is_physics() {
            m.name.clone()
        } else {
            format!("{} (measurement)", m.name)
        }
    }));
    columns.push("status".into());
    let rows = t
        .rows
        .iter()
        .map(|r| {
            let mut row = vec![Datum::Text(r.id.clone()), r.truth.label().into()];
            for m in &t.mutants {
                row.push(match r.verdicts.get(&m.name) {
                    Some(v) if *v == r.truth => v.label().into(),
                    Some(v) => Datum::Text(format!("{} ◀", v.label())),
                    None => Datum::Text("absent".into()),
                });
            }
            row.push(if r.counted {
                r.status.label().into()
            } else {
                "not counted".into()
            });
            row
        })
        .collect();
    let verdict_table = Table {
        caption: "Verdict of every check and erratum under the true model and under each mutant \
                  (◀: differs from the true model). Each mutant's whole report is in mutants/<name>/."
            .into(),
        columns,
        rows,
    };
    let physics_table = mutant_table(
        t,
        true,
        "Physics mutants (a defect of the minimised energy or of the minimiser), and the counted checks that \
         catch each (hold under the true model, fail under the mutant).",
    );
    let measurement_table = mutant_table(
        t,
        false,
        "Measurement and evaluator mutants (the energy and the minimiser are the true ones; a record, a \
         normalising area or a claim's reading is wrong): what catches them shows that a measurement is read, \
         not that the model is tested. Not counted toward “every check can fail”.",
    );
    let identity_table = Table {
        caption: "Identities: comparisons that no model could make come out otherwise. They are not checks \
                  and are not counted; what replaced each is named."
            .into(),
        columns: vec![
            "id".into(),
            "kind".into(),
            "restates".into(),
            "instead".into(),
        ],
        rows: t
            .identities
            .iter()
            .map(|i| vec![i.id.into(), i.kind.into(), i.restates.into(), i.instead.into()])
            .collect(),
    };
    let (physics, n_physics) = t.caught_mutants(true);
    let (measurement, n_measurement) = t.caught_mutants(false);
    let intro = format!(
        "A check that no wrong model can fail tells the reader nothing. The whole report was rerun under each of \
         {} deliberately wrong models (mutants): {} physics mutants (of the energy that is minimised, or of the \
         minimiser) and {} of a measurement or an evaluator, tabulated apart and not counted. Of the counted \
         checks that hold under the true model, {} fail under at least one physics mutant and {} under none. {} \
         counted checks fail under the true model (findings: they evidently can fail), {} are inconclusive at this \
         size. {} of the {} physics mutants are caught by at least one check ({} of {} measurement mutants). Each \
         row's deviation under every model is in results.json (data.mutants_detail.rows[i].deviations); {} pairs \
         of counted checks measure the same number (their deviations agree to {:e} under every model).",
        t.mutants.len(),
        n_physics,
        n_measurement,
        t.count(Status::Caught),
        t.count(Status::NotCaught),
        t.count(Status::FailsUnderTrueModel),
        t.count(Status::InconclusiveUnderTrueModel),
        physics,
        n_physics,
        measurement,
        n_measurement,
        t.restatements().len(),
        RESTATEMENT,
    );
    Section::new("mutants", "Can these checks fail?")
        .with_intro(intro)
        .with_block(Block::Table(physics_table))
        .with_block(Block::Table(measurement_table))
        .with_block(Block::Table(verdict_table))
        .with_block(Block::Table(identity_table))
}

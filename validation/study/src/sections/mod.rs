//! The study's report sections: claims, Möbius energies, failure map and
//! figures here; speed against accuracy and mesh convergence in
//! [`numerics`].

use super::cases::{a_label, k_label, CaseRow};
use super::plan::StudySize;
use super::{claims, conditioning, failures, figures, pairs, rules, sweep_jobs, Performance};
use latcon_report::charts::ChartSpec;
use latcon_report::{Block, ChartRef, Datum, Section, Table, Verdict};

mod numerics;

pub(crate) use numerics::{convergence_section, speed_section};

fn chart(name: &str, caption: &str, spec: ChartSpec) -> Block {
    ChartRef::block(name, caption, spec)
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

pub(crate) fn claims_section(
    claims: &[claims::Claim],
    minimality: &claims::Claim,
    stand_ins: &[String],
    on_paper_resolution: bool,
) -> Section {
    let count = |v: Verdict| claims.iter().filter(|c| c.verdict == v).count();
    let [lo, hi] = claims::resolution::PAPER_N_L;
    let resolution = if on_paper_resolution {
        format!(" The paper's claims rest on the paper-resolution sweep (at each a the fewest rows with N_l > {lo}: the paper's {lo} < N_l < {hi}, SI §2); C14 and the minimality check rest on the m = 8 sweeps (C14 is therefore inconclusive at this resolution), and a claim on bands with N_l ≤ {lo} is inconclusive at this resolution.")
    } else {
        format!(" This run has no paper-resolution sweep: the claims rest on the main sweep, and a claim on bands with N_l ≤ {lo} (the paper's results are for {lo} < N_l < {hi}, SI §2) is inconclusive at this resolution, with what its numbers say in the reason.")
    };
    let stand_ins = if stand_ins.is_empty() {
        String::new()
    } else {
        format!(
            "\n\nOn the main sweep, where Newton's equilibrium does not count, the lowest-Ψ counting equilibrium of another minimiser on the same band stands in (a rule introduced after the results were seen, see the rules table):\n\n{}",
            stand_ins.iter().map(|l| format!("- {l}")).collect::<Vec<_>>().join("\n")
        )
    };
    let mut s = Section::new("mobius-claims", "Möbius bands: the paper's claims").with_intro(format!(
        "Each claim of the paper about Möbius bands is tested as a hypothesis on the study's equilibria (lattice model, Sadowsky-type start, Newton, unless the claim says otherwise). A case counts only if it converged and is not a saddle (self-intersecting shapes count: the paper's model has no self-contact either); a case that does not count makes the claim inconclusive for its group unless the others already contradict it. Thresholds are stated in each row (tolerance column) and declared, with when each was set, in the rules table below: they were written while the study was developed, and {} came after results had been seen.{resolution}{stand_ins}\n\n{} hold, {} fail, {} inconclusive. The numbers behind each verdict follow the table.",
        {
            let late: Vec<&str> = rules::rules()
                .into_iter()
                .filter(rules::Rule::is_late)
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

pub(crate) fn case_table(rows: &[&CaseRow], caption: &str) -> Table {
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
                        None => r.stop.map(latcon::minimise::StopReason::as_str).into(),
                    },
                    r.iterations.into(),
                    r.wall_time.into(),
                ]
            })
            .collect(),
    }
}

pub(crate) fn energies_section(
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

pub(crate) fn failures_section(map: &failures::FailureMap) -> Section {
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
    let per_method = conditioning::conditioning(map);
    if per_method.iter().any(|m| m.cells > 0) {
        s.blocks.push(chart(
            "mobius-conditioning",
            "Does conditioning explain the failures? Each minimiser's iterations at (k, a) against the condition \
             estimate κ = λ_max/λ_stiff of the equilibrium there (Newton's converged state, the soft sliding mode \
             set aside; failures drawn at the iterations they spent).",
            ChartSpec::Scatter(conditioning::chart(map)),
        ));
        s.blocks.push(Block::Paragraph(
            conditioning::sentences(&per_method)
                .iter()
                .map(|l| format!("- {l}"))
                .collect::<Vec<_>>()
                .join("\n"),
        ));
    } else {
        s.blocks.push(Block::Paragraph(
            "No condition estimates: the sweeps were run without `--modes` (a study directory from before they were recorded); rerun into a fresh directory for the conditioning chart."
                .into(),
        ));
    }
    s
}

pub(crate) fn figures_section(main_m0: &[&CaseRow], size: StudySize) -> Section {
    let mut s = Section::new("mobius-figures", "Möbius bands: figures").with_intro(
        "Paper-like figures of the lattice equilibria (Sadowsky-type start, Newton, the main sweep's paper resolution). Curvature profiles are shifted to put the zero of κ at s/L = 1/2; centrelines are drawn in each band's principal-axes frame, scaled by L/2π; fields are on the flattened (reference) strip in material coordinates, log colour scales over five decades below each maximum; each band's fields follow a 3-D picture of its shape coloured by H² (two views, principal-axes frame).",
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

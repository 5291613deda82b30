//! The speed-against-accuracy and mesh-convergence sections.

use super::super::*;
use super::chart;

/// Which realised aspect ratio the speed charts compare, from their runs.
pub(crate) fn same_a_sentence(speed: &[speed::SpeedAtK]) -> String {
    let a: Vec<f64> = speed
        .iter()
        .filter_map(|s| s.reference.as_ref().map(|r| r.a))
        .collect();
    let excluded: usize = speed.iter().map(|s| s.excluded_other_a).sum();
    match latcon_checks::prose::range(&a) {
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

pub(crate) fn speed_section(
    speed: &[speed::SpeedAtK],
    plan: &plan::Plan,
    scaling: &scaling::ScalingSeries,
) -> Section {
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
    scaling_blocks(&mut s, scaling);
    s
}

/// Newton's cost against mesh size: the scaling series' charts, fits,
/// verdict and table.
fn scaling_blocks(s: &mut Section, scaling: &scaling::ScalingSeries) {
    s.blocks.push(Block::Paragraph(format!(
        "Newton's cost against mesh size: the lattice band at a = {}π, k = {:.0e}, Sadowsky-type start, m ∈ {:?}, each cut after {} Newton iterations, each run as its own `latcon run` process after the sweeps (one at a time, so its peak memory is its own and it shares the machine only with whatever else runs on it). First iteration: the minimiser's start to its first accepted point (symbolic analysis included); steady: the median of the later iterations; peak memory: the process's VmHWM over V (at small V the process's baseline of a few MB dominates). The long series (to m = 128, 1.8·10⁵ points) is `latcon report --full`.\n\n{}",
        scaling::SCALING_A_PI,
        scaling::SCALING_K,
        scaling.plan.rows,
        scaling.plan.iterations,
        scaling.summary()
    )));
    s.blocks.push(chart(
        "mobius-scaling-time",
        &format!(
            "Seconds per Newton iteration against V (log–log): steady and first iteration, the least-squares fit of the steady points and the target slope V^{} (stated before the series was measured) through the first point with V ≥ {}",
            rules::SCALING_EXPONENT_MAX,
            rules::SCALING_MIN_VERTICES
        ),
        ChartSpec::Line(scaling.time_chart()),
    ));
    s.blocks.push(chart(
        "mobius-scaling-memory",
        "Peak resident memory per vertex against V (log–log), one process per point; the target 5 KB/vertex dashed",
        ChartSpec::Line(scaling.memory_chart()),
    ));
    s.blocks.push(Block::Table(scaling.table()));
}

pub(crate) fn convergence_section(conv: &convergence::ConvergenceStudy) -> Section {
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

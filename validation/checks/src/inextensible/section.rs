//! Report section "The inextensible limit" (issue 14): the lattice's
//! `Ψ_b/k` against the ribbon's at each `a` and `k`, the ratios against
//! `k`, the fitted exponents, the mesh's share at the smallest `k`, the
//! finite-width correction against `a`, the ruling angles along the
//! centreline (lattice against ribbon, after alignment), the published
//! energy beside ours (one row, its verdict computed from the row's
//! numbers in [`crate::inextensible::summaries`]), and the conclusion
//! computed in [`crate::inextensible::verdicts`].

use crate::inextensible::rulings::RulingComparison;
use crate::inextensible::summaries::{published_comparison, speed_points};
use crate::inextensible::verdicts::{CONVERGENCE_EXPONENT, RULING_MASK_CURVATURE};
use crate::inextensible::{LatticePoint, LimitResults};
use crate::sections::check_rows;
use latcon_report::charts::{Axis, ChartSpec, LineChart, ScatterChart, Series};
use latcon_report::{Block, ChartRef, Datum, Section, Table};

fn opt(x: Option<f64>) -> Datum {
    x.map_or(Datum::from("—"), Datum::from)
}

fn ribbon_table(r: &LimitResults) -> Table {
    Table {
        caption: format!(
            "The ribbon (D = μ, lattice-exact) at the realised a of the m = {} meshes: corrected Sadowsky at N and \
             2N nodes and its Richardson limit (order 2), Wunderlich at N nodes and its limit W_N·S∞/S_N; W∞/S∞ is \
             the finite-width correction.",
            r.params.rows
        ),
        columns: [
            "a",
            "realised a",
            "N",
            "Sadowsky N",
            "Sadowsky 2N",
            "Sadowsky S∞",
            "Wunderlich N",
            "Wunderlich W∞",
            "W∞/S∞",
            "converged",
            "s",
        ]
        .map(String::from)
        .to_vec(),
        rows: r
            .aspects
            .iter()
            .map(|a| {
                let b = &a.ribbon;
                vec![
                    a.label.clone().into(),
                    b.aspect_ratio.into(),
                    b.nodes.into(),
                    b.sadowsky.into(),
                    b.sadowsky_fine.into(),
                    b.sadowsky_limit.into(),
                    opt(b.wunderlich),
                    b.wunderlich_limit.into(),
                    (b.wunderlich_limit / b.sadowsky_limit).into(),
                    b.converged.into(),
                    b.seconds.into(),
                ]
            })
            .collect(),
    }
}

fn lattice_table(r: &LimitResults) -> Table {
    let mut rows = Vec::new();
    for a in &r.aspects {
        let fine = a.fine.iter().map(|(q, _)| q);
        for q in a.points.iter().chain(fine) {
            rows.push(vec![
                a.label.clone().into(),
                q.rows.into(),
                q.per_row.into(),
                q.aspect_ratio.into(),
                q.stretchability.into(),
                q.psi_b_over_k.into(),
                q.stretch_fraction.into(),
                q.ratio_wunderlich.into(),
                q.ratio_sadowsky.into(),
                q.converged.into(),
                q.iterations.into(),
                q.seconds.into(),
            ]);
        }
    }
    Table {
        caption: format!(
            "The lattice (built-in `mobius` scene, Newton) at m = {} for every k and at m = {} for the smallest; \
             each ratio is against the ribbon at that mesh's realised a.",
            r.params.rows, r.params.fine_rows
        ),
        columns: [
            "a",
            "m",
            "N_l",
            "realised a",
            "k",
            "Ψ_b/k lattice",
            "Ψ_s/Ψ_b",
            "ratio to W∞",
            "ratio to S∞",
            "converged",
            "Newton its",
            "s",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    }
}

fn exponent_table(r: &LimitResults) -> Table {
    Table {
        caption: format!(
            "Fitted exponent p of |1 − ratio| ∝ k^p (least squares in log–log over the converged k of the m = {} \
             series); converges when p ≥ {CONVERGENCE_EXPONENT} against Wunderlich. Resolution-limited: refining \
             m = {} → {} at the smallest k moves the ratio by at least its distance from 1. Mesh order: \
             q = ln(|1 − r_m|/|1 − r_fine|)/ln(m_fine/m) at the smallest k (two meshes, an observed order; it mixes \
             the mesh's share of the difference with the stretching's).",
            r.params.rows, r.params.rows, r.params.fine_rows
        ),
        columns: [
            "a",
            "p (Wunderlich)",
            "p (Sadowsky)",
            "missing k",
            "smallest-k ratio resolution-limited",
            "mesh order q (m → m_fine)",
        ]
        .map(String::from)
        .to_vec(),
        rows: r
            .aspects
            .iter()
            .map(|a| {
                vec![
                    a.label.clone().into(),
                    opt(a.exponent_wunderlich),
                    opt(a.exponent_sadowsky),
                    a.missing
                        .iter()
                        .map(|k| format!("{k:.0e}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                        .into(),
                    a.resolution_limited
                        .map_or(Datum::from("—"), Datum::from),
                    opt(a.mesh_order),
                ]
            })
            .collect(),
    }
}

fn ratio_chart(r: &LimitResults) -> LineChart {
    let mut c = LineChart::new(
        "Lattice / finite-width ribbon against k",
        "k",
        "Ψ_b/k lattice ÷ Wunderlich",
    );
    c.x = Axis::log("k");
    for a in &r.aspects {
        let pts: Vec<_> = a.points.iter().filter(|q| q.converged).collect();
        if !pts.is_empty() {
            c = c.with_series(Series::new(
                format!("a = {}", a.label),
                pts.iter().map(|q| q.stretchability).collect(),
                pts.iter().map(|q| q.ratio_wunderlich).collect(),
            ));
        }
    }
    c.with_ref_line(1.0, "inextensible ribbon")
}

const DEG: f64 = 180.0 / std::f64::consts::PI;

fn deg(r: Option<&RulingComparison>, f: impl Fn(&RulingComparison) -> f64) -> Datum {
    r.map_or(Datum::from("—"), |r| Datum::from(f(r) * DEG))
}

fn ruling_row(label: &str, q: &LatticePoint) -> Vec<Datum> {
    let w = q.rulings_wunderlich.as_ref();
    let s = q.rulings_sadowsky.as_ref();
    vec![
        label.into(),
        q.rows.into(),
        q.stretchability.into(),
        deg(w, |r| r.rms),
        deg(w, |r| r.max),
        w.map_or(Datum::from("—"), |r| Datum::from(r.worst_fraction)),
        w.map_or(Datum::from("—"), |r| Datum::from(r.worst_curvature)),
        w.map_or(Datum::from("—"), |r| Datum::from(r.worst_from_inflection)),
        deg(w, |r| r.ribbon_rms),
        deg(s, |r| r.rms),
        w.map_or(Datum::from("—"), |r| {
            Datum::from(format!("{}/{}", r.masked, r.masked + r.compared))
        }),
        w.map_or(Datum::from("—"), |r| Datum::from(r.alignment.shift)),
        w.map_or(Datum::from("—"), |r| Datum::from(r.alignment.reversed)),
        w.map_or(Datum::from("—"), |r| {
            Datum::from(r.alignment.centreline_rms)
        }),
    ]
}

fn ruling_table(r: &LimitResults) -> Table {
    let k_min = r.params.stretchabilities.last().copied();
    let mut rows = Vec::new();
    for a in &r.aspects {
        let fine = a.fine.iter().map(|(q, _)| q);
        for q in a
            .points
            .iter()
            .filter(|q| Some(q.stretchability) == k_min)
            .chain(fine)
        {
            rows.push(ruling_row(&a.label, q));
        }
    }
    Table {
        caption: format!(
            "Ruling angle ψ along the centreline at the smallest k (tan ψ = 1/|η| on the ribbon, η = τ/κ, from its \
             ruling d̂ − η t; on the lattice the angle between the centreline tangent and the ruling principal \
             direction), lattice against the ribbons at N = {} nodes on the m = {} mesh's a, after aligning the \
             centrelines (shift σ₀ of the ribbon's s/L at lattice point 0, direction, rms distance of the rigidly \
             aligned centrelines). Points where the ribbon's |κ| < {RULING_MASK_CURVATURE} max|κ| are masked. \
             \"worst at\": the ribbon's s/L and |κ|/max|κ| at the largest difference, and its distance along the loop \
             from the nearest local minimum of the ribbon's |κ| (an inflection). Degrees.",
            r.params.nodes, r.params.rows
        ),
        columns: [
            "a",
            "m",
            "k",
            "ψ rms diff (W)",
            "ψ max diff (W)",
            "worst at s/L",
            "worst at |κ|/max",
            "worst from inflection (s/L)",
            "ψ rms (ribbon W)",
            "ψ rms diff (S)",
            "masked",
            "shift σ₀",
            "reversed",
            "centreline rms",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    }
}

fn ruling_chart(r: &LimitResults) -> LineChart {
    let mut c = LineChart::new(
        "Ruling angle: lattice against the finite-width ribbon",
        "k",
        "rms |ψ_lattice − ψ_Wunderlich| (degrees)",
    );
    c.x = Axis::log("k");
    for a in &r.aspects {
        let pts: Vec<(f64, f64)> = a
            .points
            .iter()
            .filter(|q| q.converged)
            .filter_map(|q| Some((q.stretchability, q.rulings_wunderlich.as_ref()?.rms * DEG)))
            .collect();
        if !pts.is_empty() {
            c = c.with_series(Series::new(
                format!("a = {}", a.label),
                pts.iter().map(|p| p.0).collect(),
                pts.iter().map(|p| p.1).collect(),
            ));
        }
    }
    c
}

fn continuum_table(r: &LimitResults) -> Option<Table> {
    let rows: Vec<Vec<Datum>> = r
        .aspects
        .iter()
        .filter_map(|a| {
            let q = a.continuum.as_ref()?;
            let w = q.rulings_wunderlich.as_ref();
            Some(vec![
                a.label.clone().into(),
                q.rows.into(),
                q.stretchability.into(),
                q.psi_b_over_k.into(),
                q.stretch_fraction.into(),
                q.ratio_wunderlich.into(),
                q.ratio_sadowsky.into(),
                deg(w, |r| r.rms),
                q.converged.into(),
                q.iterations.into(),
                q.seconds.into(),
            ])
        })
        .collect();
    (!rows.is_empty()).then(|| Table {
        caption: "The continuum shell (built-in `mobius-continuum`: vertex bending + St Venant–Kirchhoff, \
                  lattice-exact moduli, so D = μ as for the lattice; Newton) at the smallest k on the coarse mesh, \
                  against the same ribbons; ψ as in the ruling table; its cost is the time column."
            .to_string(),
        columns: [
            "a",
            "m",
            "k",
            "Ψ_b/k continuum",
            "Ψ_s/Ψ_b",
            "ratio to W∞",
            "ratio to S∞",
            "ψ rms diff (W), °",
            "converged",
            "Newton its",
            "s",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    })
}

fn speed_table_and_chart(r: &LimitResults) -> (Table, ScatterChart) {
    let k_min = r
        .params
        .stretchabilities
        .last()
        .copied()
        .unwrap_or(f64::NAN);
    let mut chart = ScatterChart::new(
        format!("Speed against accuracy at k = {k_min:.0e}"),
        "wall time (s)",
        "|Ψ_b/k ÷ finest lattice − 1|",
    );
    let mut rows = Vec::new();
    for a in &r.aspects {
        for p in speed_points(a, k_min) {
            rows.push(vec![
                a.label.clone().into(),
                p.label.clone().into(),
                p.seconds.into(),
                p.psi_b_over_k.into(),
                p.error.into(),
            ]);
            chart = chart.with_point(
                p.seconds,
                p.error,
                format!("{} (a = {})", p.label, a.label),
                p.group,
            );
        }
    }
    let table = Table {
        caption: format!(
            "Cost and error at k = {k_min:.0e}: each model's Ψ_b/k against the converged lattice at m = {} (the \
             finest run here; its own mesh error is not known — the m = {} → {} change is in the lattice table). \
             Ribbon values at the fine mesh's realised a; W∞'s time includes the Wunderlich run whose factor it \
             uses. Times are wall times on a shared 2-core machine.",
            r.params.fine_rows, r.params.rows, r.params.fine_rows
        ),
        columns: ["a", "model", "s", "Ψ_b/k", "error"]
            .map(String::from)
            .to_vec(),
        rows,
    };
    (table, chart)
}

/// The published energy beside ours (only when the published `a` was
/// run): the numbers and the verdict computed from them.
fn published_table(r: &LimitResults) -> Option<Table> {
    let c = published_comparison(&r.aspects)?;
    Some(Table {
        caption: "A published energy: Starostin & van der Heijden (Nature Materials 2007, supplement §3), \
                  U = V/(Dw) at w = π/30 (a = 30). Ours converted assuming V = (D/2)∫∫κ₁² dA on width 2w and \
                  length 2π (U = 4a²/(3√3π)·Ψ_b/k); under that normalisation every closed band has U ≥ 2π. \
                  The verdict is computed from the numbers in the row."
            .to_string(),
        columns: [
            "realised a",
            "W∞ (Ψ_b/k)",
            "U ours (assumed normalisation)",
            "U published",
            "bound 2π",
            "ratio ours/published",
            "verdict",
        ]
        .map(String::from)
        .to_vec(),
        rows: vec![vec![
            c.aspect_ratio.into(),
            c.psi_b_over_k.into(),
            c.ours.into(),
            c.published.into(),
            c.bound.into(),
            c.ratio().into(),
            c.verdict_text().into(),
        ]],
    })
}

pub fn inextensible_section(r: &LimitResults) -> Section {
    let k_min = r
        .params
        .stretchabilities
        .last()
        .copied()
        .unwrap_or(f64::NAN);
    let s = Section::new("inextensible-limit", "The inextensible limit")
        .with_intro(format!(
            "Does the lattice Möbius band converge to the inextensible developable ribbon as k → 0? The lattice's \
             Ψ_b/k against the ribbon's with D = μ = 3√3kθ/4 (the true-area splay modulus; with the SI's printed μ, \
             twice as large, every ratio would be about 0.5), for a ∈ {{{}}} and k = {} … {k_min:.0e}. Mesh: m = {} \
             rows for every k (N_l = round(a√3m/2)) and m = {} at k = {k_min:.0e}; the lattice's width is w = 1 at \
             every a, so its limit is the finite-width (Wunderlich) ribbon, with the narrow-strip (Sadowsky) one \
             beside it. The threshold p ≥ {CONVERGENCE_EXPONENT} is declared with the study's rules (set on \
             2026-12-17 before this grid was run, after the a = 4π values at k = 1e-5, 1e-7 had been seen). \
             **Conclusion:** {}",
            r.aspects
                .iter()
                .map(|a| a.label.clone())
                .collect::<Vec<_>>()
                .join(", "),
            r.params
                .stretchabilities
                .first()
                .map_or("—".to_string(), |k| format!("{k:.0e}")),
            r.params.rows,
            r.params.fine_rows,
            r.conclusion
        ))
        .with_block(Block::CheckTable(check_rows(&r.results)))
        .with_block(Block::Table(exponent_table(r)))
        .with_block(ChartRef::block(
            "inextensible-limit-ratio",
            format!(
                "Ψ_b/k of the lattice (m = {}) over the finite-width ribbon's, against k (log). {}",
                r.params.rows, r.conclusion
            ),
            ChartSpec::Line(ratio_chart(r)),
        ))
        .with_block(Block::Table(ruling_table(r)))
        .with_block(ChartRef::block(
            "inextensible-limit-rulings",
            format!(
                "Rms difference of the ruling angle ψ along the centreline, lattice (m = {}) against the Wunderlich \
                 ribbon, against k (log), masked where |κ| < {RULING_MASK_CURVATURE} max|κ|.",
                r.params.rows
            ),
            ChartSpec::Line(ruling_chart(r)),
        ))
        .with_block(Block::Table(lattice_table(r)))
        .with_block(Block::Table(ribbon_table(r)));
    let s = match continuum_table(r) {
        Some(t) => s.with_block(Block::Table(t)),
        None => s,
    };
    let s = match published_table(r) {
        Some(t) => s.with_block(Block::Table(t)),
        None => s,
    };
    let (table, chart) = speed_table_and_chart(r);
    s.with_block(Block::Table(table))
        .with_block(ChartRef::block(
            "inextensible-limit-speed",
            "Wall time against the error of Ψ_b/k at the smallest k, every model against the finest lattice run \
             (log–log, Pareto front marked)."
                .to_string(),
            ChartSpec::Scatter(chart),
        ))
        .with_block(Block::KeyValues(vec![(
            "time (s)".into(),
            Datum::from(r.seconds),
        )]))
}

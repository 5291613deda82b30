//! Report section "The inextensible limit" (issue 14): the lattice's
//! `Ψ_b/k` against the ribbon's at each `a` and `k`, the ratios against
//! `k`, the fitted exponents, the mesh's share at the smallest `k`, the
//! finite-width correction against `a`, and the conclusion computed in
//! [`crate::checks::inextensible::verdicts`].

use super::checks::check_rows;
use crate::checks::inextensible::verdicts::CONVERGENCE_EXPONENT;
use crate::checks::inextensible::LimitResults;
use crate::report::charts::{Axis, ChartSpec, LineChart, Series};
use crate::report::{Block, ChartRef, Datum, Section, Table};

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
             m = {} → {} at the smallest k moves the ratio by at least its distance from 1.",
            r.params.rows, r.params.rows, r.params.fine_rows
        ),
        columns: [
            "a",
            "p (Wunderlich)",
            "p (Sadowsky)",
            "missing k",
            "smallest-k ratio resolution-limited",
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

pub fn inextensible_section(r: &LimitResults) -> Section {
    let k_min = r
        .params
        .stretchabilities
        .last()
        .copied()
        .unwrap_or(f64::NAN);
    Section::new("inextensible-limit", "The inextensible limit (issue 14)")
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
        .with_block(Block::Table(lattice_table(r)))
        .with_block(Block::Table(ribbon_table(r)))
        .with_block(Block::KeyValues(vec![(
            "time (s)".into(),
            Datum::from(r.seconds),
        )]))
}

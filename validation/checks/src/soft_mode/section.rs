//! Report section of the soft-mode check: the measured table, the
//! eigenvalue ratio against `N_l` and `k`, and the mode drawn on the
//! flattened strip. Every sentence is computed from the numbers shown.

use crate::sections::check_rows;
use crate::soft_mode::{RenderedMode, SoftModePoint, SoftModeResults};
use latcon_report::charts::{Axis, ChartSpec, FieldHeatmap, LineChart, Series, ValuesAt};
use latcon_report::{Block, ChartRef, Datum, Section, Table};

fn table(caption: &str, points: &[SoftModePoint]) -> Table {
    Table {
        caption: caption.into(),
        columns: [
            "m",
            "N_l",
            "V",
            "k",
            "Newton its",
            "λ_soft",
            "residual",
            "λ_next",
            "λ_soft/λ_next",
            "error bound",
            "resolved",
            "λ_soft/λ_next or its bound",
            "|v·û| (sliding)",
            "Morse index",
            "s",
        ]
        .map(String::from)
        .to_vec(),
        rows: points
            .iter()
            .map(|q| {
                vec![
                    q.rows.into(),
                    q.per_row.into(),
                    q.vertices.into(),
                    q.stretchability.into(),
                    q.iterations.into(),
                    q.soft_eigenvalue.into(),
                    q.soft_residual.into(),
                    q.next_eigenvalue.into(),
                    q.ratio.into(),
                    q.error_bound.into(),
                    q.resolved.into(),
                    q.ratio_bound.into(),
                    q.sliding_overlap.into(),
                    q.morse_index.into(),
                    q.seconds.into(),
                ]
            })
            .collect(),
    }
}

/// Resolved ratios and, as a second series, the upper bounds of the
/// unresolved ones.
fn log_chart(
    title: &str,
    x: &str,
    pts: &[SoftModePoint],
    fx: fn(&SoftModePoint) -> f64,
) -> LineChart {
    let mut c = LineChart::new(title, x, "λ_soft/λ_next");
    c.x = Axis::log(x);
    c.y = Axis::log("λ_soft/λ_next");
    for (name, resolved) in [
        ("λ_soft/λ_next (resolved)", true),
        ("upper bound (below round-off)", false),
    ] {
        let used: Vec<&SoftModePoint> = pts.iter().filter(|q| q.resolved == resolved).collect();
        if !used.is_empty() {
            c = c.with_series(Series::new(
                name,
                used.iter().map(|q| fx(q)).collect(),
                used.iter().map(|q| q.ratio_bound).collect(),
            ));
        }
    }
    c
}

fn field(r: &RenderedMode, values: &[f64], title: String, label: &str) -> FieldHeatmap {
    let tris = (0..values.len() / 3)
        .map(|t| [3 * t, 3 * t + 1, 3 * t + 2])
        .collect();
    FieldHeatmap::new(
        title,
        "x (reference, units of w)",
        "y",
        label,
        r.corners.clone(),
        values.to_vec(),
    )
    .with_triangles(tris, ValuesAt::Points)
    .fit_height()
}

/// What the resolution series says, from its numbers.
fn resolution_sentence(r: &SoftModeResults) -> String {
    let pts = &r.by_resolution;
    let (Some(first), Some(last)) = (pts.first(), pts.last()) else {
        return "No points.".into();
    };
    let unresolved = pts.iter().filter(|q| !q.resolved).count();
    let monotone = pts.windows(2).all(|w| w[1].ratio_bound < w[0].ratio_bound);
    format!(
        "From N_l = {} to {} the ratio λ_soft/λ_next goes from {:.2e} to {}{:.2e} ({}), decay exponent {:.2}; \
         {} of {} eigenvalues are below their error bound (round-off). Over the resolved points the fitted power \
         law has exponent {:.2}, the exponential rate is {:.3} per point of a row; the better fit is {}.",
        first.per_row,
        last.per_row,
        first.ratio_bound,
        if last.resolved { "" } else { "at most " },
        last.ratio_bound,
        if monotone {
            "decreasing at every step"
        } else {
            "not monotone"
        },
        r.decay_exponent,
        unresolved,
        pts.len(),
        r.resolution_exponent,
        r.resolution_rate,
        r.better_fit
    )
}

pub fn soft_mode_section(r: &SoftModeResults) -> Section {
    let mut s = Section::new(
        "soft-mode",
        "The Möbius band's soft mode: material sliding?",
    )
    .with_intro(format!(
        "At its minimum the lattice Möbius band has one near-zero non-rigid Hessian mode. Hypothesis: it is material \
         sliding along the band, X(s,t) → X(s+δ,t), an exact symmetry of the continuum sheet on the closed Möbius strip \
         that the lattice breaks because it only allows shifts by whole lattice spacings — so its eigenvalue should \
         vanish as the resolution grows. Measured on the `mobius` scene with a = {:.4}, Newton to ‖g‖ ≤ {:.0e}; \
         λ_next is the next non-rigid eigenvalue; an eigenvalue counts as resolved when it exceeds ten times its \
         error bound max(r, r²/(λ_next − λ_soft)) (Bauer–Fike, Kato–Temple; r the residual), else only its upper \
         bound 10r is known and is drawn. Thresholds (0.9 overlap, exponent ≤ −1) were set on 2026-12-17 \
         before the series was first run.",
        r.params.aspect_ratio, r.params.gradient_tolerance
    ))
    .with_block(Block::CheckTable(check_rows(&r.results)))
    .with_block(Block::Table(table(
        &format!("Against resolution, k = {:.0e}.", r.params.stretchability),
        &r.by_resolution,
    )))
    .with_block(Block::Table(table(
        &format!("Against k, m = {}.", r.params.rows_for_stretchability),
        &r.by_stretchability,
    )));
    s = s.with_block(ChartRef::block(
        "soft-mode-vs-resolution",
        format!(
            "λ_soft/λ_next against N_l (log–log; upper bounds where below round-off). {}",
            resolution_sentence(r)
        ),
        ChartSpec::Line(log_chart(
            "Soft mode against resolution",
            "N_l",
            &r.by_resolution,
            |q| q.per_row as f64,
        )),
    ));
    s = s.with_block(ChartRef::block(
        "soft-mode-vs-stretchability",
        format!(
            "λ_soft/λ_next against k at m = {} (log–log; upper bounds where below round-off); fitted exponent over the resolved points {:.2}.",
            r.params.rows_for_stretchability, r.stretchability_exponent
        ),
        ChartSpec::Line(log_chart(
            "Soft mode against stretchability",
            "k",
            &r.by_stretchability,
            |q| q.stretchability,
        )),
    ));
    if let Some(m) = &r.rendered {
        let largest_across = m.across.iter().copied().fold(0.0f64, f64::max);
        let (lo, hi) = m
            .along
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        s = s.with_block(ChartRef::block(
            "soft-mode-along",
            format!(
                "The soft mode at m = {}, N_l = {} on the flattened strip: its displacement along the sliding \
                 direction ∂X/∂s (scaled to largest displacement 1) ranges over [{lo:.3}, {hi:.3}]; a pure \
                 sliding mode is one sign everywhere.",
                m.rows, m.per_row
            ),
            ChartSpec::Field(field(m, &m.along, "Soft mode: displacement along ∂X/∂s".into(), "v·ŝ")),
        ));
        s = s.with_block(ChartRef::block(
            "soft-mode-across",
            format!(
                "The part of the soft mode not along ∂X/∂s (same scale): at most {largest_across:.3}."
            ),
            ChartSpec::Field(field(m, &m.across, "Soft mode: displacement off the sliding direction".into(), "|v − (v·ŝ)ŝ|")),
        ));
    }
    s.with_block(Block::KeyValues(vec![(
        "time (s)".into(),
        Datum::from(r.seconds),
    )]))
}

//! Report sections of the four numerical checks (moduli, helix,
//! dilatation, graphene): check tables, errata, tables and charts.
//!
//! Lives here: the translation of `checks::*Results` into report blocks.
//! The checks compute; this file only chooses what to show and how.

use super::prose;
use crate::checks::{self, CheckResult, Series as CheckSeries, ToleranceKind};
use latcon_report::charts::{Axis, ChartSpec, LineChart, Series, SeriesStyle};
use latcon_report::{
    Block, ChartRef, CheckRow, Datum, Erratum, Section, Table, Tolerance, Verdict,
};

/// Check rows of the results that are not errata.
pub fn check_rows(results: &[CheckResult]) -> Vec<CheckRow> {
    results
        .iter()
        .filter(|r| !r.is_erratum)
        .map(|r| CheckRow {
            id: r.id.clone(),
            title: r.title.clone(),
            expected: r.expected.into(),
            measured: r.measured.into(),
            tolerance: match (r.verdict, r.tolerance_kind) {
                (Verdict::Inconclusive, _) => Tolerance::None,
                (_, ToleranceKind::Relative) => Tolerance::Relative(r.tolerance),
                (_, ToleranceKind::Absolute) => Tolerance::Absolute(r.tolerance),
            },
            pass: r.pass,
            verdict: r.verdict,
            note: if r.claim.is_empty() {
                r.note.clone()
            } else if r.note.is_empty() {
                r.claim.clone()
            } else {
                format!("{} — {}", r.claim, r.note)
            },
        })
        .collect()
}

/// Errata: SI values the measurement contradicts.
pub fn errata(results: &[CheckResult]) -> Vec<Erratum> {
    results
        .iter()
        .filter(|r| r.is_erratum)
        .map(|r| Erratum {
            id: r.id.clone(),
            claim: r.title.clone(),
            printed: r.expected.into(),
            measured: r.measured.into(),
            verdict: r.verdict,
            location: r.claim.clone(),
            note: r.note.clone(),
        })
        .collect()
}

fn chart(name: &str, caption: &str, spec: LineChart) -> Block {
    ChartRef::block(name, caption, ChartSpec::Line(spec))
}

fn series_of(s: &CheckSeries) -> Series {
    Series::new(s.label.clone(), s.x.clone(), s.y.clone())
}

/// A chart of the check series whose id starts with `prefix` (and passes
/// `keep`), with the first series' axis labels.
fn series_chart(
    all: &[CheckSeries],
    prefix: &str,
    keep: impl Fn(&CheckSeries) -> bool,
    title: &str,
    x_log: bool,
    y_log: bool,
    map_y: impl Fn(f64) -> f64,
) -> Option<LineChart> {
    let picked: Vec<&CheckSeries> = all
        .iter()
        .filter(|s| s.id.starts_with(prefix) && keep(s))
        .collect();
    let first = picked.first()?;
    let mut c = LineChart::new(title, first.x_label.clone(), first.y_label.clone());
    if x_log {
        c.x = Axis::log(first.x_label.clone());
    }
    if y_log {
        c.y = Axis::log(first.y_label.clone());
    }
    for s in picked {
        let mut s2 = series_of(s);
        s2.y = s2.y.iter().map(|&v| map_y(v)).collect();
        c = c.with_series(s2);
    }
    Some(c)
}

/// Observed order of `|y − 1|` against `|x|` for each series `keep` picks
/// (the residual charts' data).
fn residual_orders(all: &[CheckSeries], keep: &dyn Fn(&CheckSeries) -> bool) -> Vec<f64> {
    all.iter()
        .filter(|x| keep(x))
        .map(|x| {
            let (xs, ys): (Vec<f64>, Vec<f64>) =
                x.x.iter()
                    .zip(&x.y)
                    .map(|(a, b)| (a.abs(), b - 1.0))
                    .unzip();
            prose::observed_order(&xs, &ys)
        })
        .collect()
}

/// "orders a–b, the derived order q" from per-series orders (tolerance
/// 0.25: the fits' next terms bend the log–log lines slightly).
fn orders_sentence(what: &str, orders: &[f64], derived: f64) -> String {
    match prose::range(orders) {
        None => format!("{what}: no order can be measured"),
        Some((lo, hi)) => {
            let tol = 0.25;
            let ok = (lo - derived).abs() <= tol && (hi - derived).abs() <= tol;
            format!(
                "{what} falls at orders {lo:.2} to {hi:.2} over {} series — {}",
                orders.len(),
                if ok {
                    format!("the derived order {derived} (within {tol})")
                } else {
                    format!("NOT the derived order {derived} (tolerance {tol})")
                }
            )
        }
    }
}

/// The moduli section: probes, constrained fit, measured vs SI.
pub fn moduli_section(r: &checks::moduli::ModuliResults) -> Section {
    let table = Table {
        caption: "Continuum moduli measured from the lattice (probes on a periodic patch, no boundaries) \
                  against the SI's printed values and the true-area derivation (docs/design.md §6.1)."
            .into(),
        columns: vec![
            "modulus".into(),
            "measured".into(),
            "SI printed".into(),
            "true-area (lattice-exact)".into(),
            "measured / SI".into(),
            "fit residual".into(),
            "SI source".into(),
        ],
        rows: r
            .table
            .iter()
            .map(|m| {
                vec![
                    Datum::Text(format!("{} ({})", m.symbol, m.name)),
                    m.measured.into(),
                    m.si.into(),
                    m.lattice_exact.into(),
                    m.ratio_to_si.into(),
                    m.fit_residual.into(),
                    Datum::Text(m.si_source.clone()),
                ]
            })
            .collect(),
    };
    let mut s = Section::new("moduli", "Moduli: measured against the SI").with_intro(
        "Each modulus is the leading coefficient of the lattice energy density under a prescribed \
         deformation: cylinders at several lattice angles and radii, sphere caps and saddles (bending: μ, μ̄), \
         dilatation, simple shear and uniaxial stretch of a periodic patch (membrane: λ, μ_sh, μ_s) and the \
         isolated triangle (μ_s1). The continuum coefficients are fitted by constrained least squares \
         (clarabel; μ > 0, μ_sh > 0, λ + μ_sh > 0, −2μ < μ̄ < 0); the fit is the `fitted` moduli set. \
         Where the SI's printed value disagrees with the measurement it is listed under errata, and the \
         check that passes is the corrected one.",
    );
    s = s.with_block(Block::Table(table));
    s = s.with_block(Block::CheckTable(check_rows(&r.results)));
    // fit residuals: |density / (c₂ · amplitude²) − 1| against |amplitude|
    let residual_chart = |keep: &dyn Fn(&CheckSeries) -> bool, title: &str, x_label: &str| {
        let mut c = LineChart::new(title, x_label, "|density / (c₂ · amplitude²) − 1|");
        c.x = Axis::log(x_label);
        c.y = Axis::log("|density / (c₂ · amplitude²) − 1|");
        for x in r.series.iter().filter(|x| keep(x)) {
            let (xs, ys): (Vec<f64>, Vec<f64>) =
                x.x.iter()
                    .zip(&x.y)
                    .filter(|(a, _)| **a != 0.0)
                    .map(|(a, b)| (a.abs(), (b - 1.0).abs()))
                    .unzip();
            c = c.with_series(
                Series::new(x.label.clone(), xs, ys).with_style(SeriesStyle::LineAndMarkers),
            );
        }
        c
    };
    let bending = |x: &CheckSeries| {
        x.id == "moduli.cylinder-0.0000"
            || x.id == "moduli.cylinder-0.5236"
            || x.id.starts_with("moduli.sphere")
            || x.id == "moduli.saddle-0.0000"
    };
    let membrane = |x: &CheckSeries| {
        [
            "moduli.dilatation-",
            "moduli.shear-0.0000",
            "moduli.uniaxial-0.0000",
            "moduli.triangle-dilatation-",
        ]
        .iter()
        .any(|p| x.id.starts_with(p))
    };
    let bending_orders = residual_orders(&r.series, &bending);
    s = s.with_block(chart(
        "moduli-fit-residuals-bending",
        &format!(
            "Fit residuals of the bending probes: relative deviation of each probe's energy density from the \
             fitted leading-order law, against r0/R. Derived: the next term of the expansion in (r0/R)² makes \
             it O((r0/R)²). Measured: {}.",
            orders_sentence("the deviation", &bending_orders, 2.0)
        ),
        residual_chart(&bending, "Bending probes: deviation from the fitted leading order", "r0/R"),
    ));
    let uniaxial = |x: &CheckSeries| x.id.starts_with("moduli.uniaxial-0.0000");
    let shear = |x: &CheckSeries| x.id.starts_with("moduli.shear-0.0000");
    s = s.with_block(chart(
        "moduli-fit-residuals-membrane",
        &format!(
            "Fit residuals of the membrane probes against the imposed strain |e|: the deviation is the \
             geometric nonlinearity of the springs. Derived: O(e) under uniaxial stretch (the density has an e³ \
             term), O(e²) under simple shear (even in γ). Measured: uniaxial — {}; shear — {}.",
            orders_sentence("the deviation", &residual_orders(&r.series, &uniaxial), 1.0),
            orders_sentence("the deviation", &residual_orders(&r.series, &shear), 2.0)
        ),
        residual_chart(&membrane, "Membrane probes: deviation from the fitted leading order", "|strain|"),
    ));
    s
}

/// The helix section (SI eqs. nrg–EL).
pub fn helix_section(r: &checks::helix::HelixResults) -> Section {
    let mut s = Section::new("helix", "Helix test (SI eqs. nrg–EL)").with_intro(
        "A lattice wrapped helically on a cylinder of radius r with the lattice rotated by φ. The SI's \
         formula E_B = 3√3kθA/(4r²) is tested with the SI's area convention (one triangle per point) and \
         with the true area; isotropy is the spread of the energy over φ ∈ [0, π/3); convergence is in r0/r; \
         free edges are measured on strips of several widths.",
    );
    s = s.with_block(Block::CheckTable(check_rows(&r.results)));
    if let Some(c) = series_chart(
        &r.series,
        "helix.leading-vs-phi",
        |_| true,
        "Helix energy against the lattice angle φ (leading coefficient / SI's 9/16)",
        false,
        false,
        |v| v,
    ) {
        s = s.with_block(chart(
            "helix-vs-phi",
            &format!(
                "Leading-order helix energy against φ: {}.",
                prose::verdict_of(
                    &r.results,
                    "helix.isotropy-leading",
                    "flat, i.e. the lattice is isotropic in bending (the SI's claim holds)",
                    "NOT flat: the bending energy depends on the lattice orientation (the SI's claim fails)"
                )
            ),
            c.with_ref_line(1.0, "SI with its area convention"),
        ));
    }
    let mut conv = LineChart::new(
        "Helix: convergence in r0/r",
        "r0/r",
        "relative error / spread",
    );
    conv.x = Axis::log("r0/r");
    conv.y = Axis::log("relative error / spread");
    for id in ["helix.error-worst", "helix.isotropy-spread"] {
        if let Some(x) = r.series.iter().find(|x| x.id == id) {
            conv = conv.with_series(series_of(x));
        }
    }
    s = s.with_block(chart(
        "helix-convergence",
        &format!(
            "Error of the finite-radius energy against the leading order, and the spread over φ, against r0/r \
             (log–log). Observed order {:.3} (worst φ), spread order {:.3}.",
            r.convergence_order_worst, r.spread_order
        ),
        conv,
    ));
    if let Some(c) = series_chart(
        &r.series,
        "helix.edges-",
        |_| true,
        "Free edges: energy per area relative to the periodic value",
        false,
        false,
        |v| v,
    ) {
        s = s.with_block(chart(
            "helix-free-edges",
            &format!(
                "Energy per area of finite strips (and annuli) divided by the periodic value, minus 1, against \
                 1/m (m row gaps). {}",
                free_edge_sentence(r)
            ),
            c,
        ));
    }
    s
}

/// What the annuli say about the free-edge correction: is `m·deviation`
/// constant in `m` (linear in 1/width), and do the slopes depend on `φ`?
fn free_edge_sentence(r: &checks::helix::HelixResults) -> String {
    let mut spread = 0.0f64;
    for (i, &phi) in r.edge_angles.iter().enumerate() {
        for c in r
            .edges
            .iter()
            .filter(|c| c.mesh == "annulus" && c.angle == phi)
        {
            let md = c.rows as f64 * c.deviation;
            spread =
                spread.max((md - r.annulus_slope[i]).abs() / r.annulus_slope[i].abs().max(1e-300));
        }
    }
    let linear = if spread <= 1e-6 {
        format!("On the annuli m·deviation is constant in m to {spread:.1e} (relative): the free-edge correction is linear in 1/width")
    } else {
        format!("On the annuli m·deviation varies with m by {spread:.1e} (relative): the correction is not linear in 1/width")
    };
    let slopes: Vec<String> = r
        .edge_angles
        .iter()
        .zip(&r.annulus_slope)
        .map(|(phi, s)| format!("{s:.4} at φ = {phi:.4}"))
        .collect();
    let depends = match prose::range(&r.annulus_slope) {
        Some((lo, hi)) if hi - lo > 1e-6 * hi.abs().max(lo.abs()) => "depends on φ",
        Some(_) => "does not depend on φ",
        None => "cannot be measured",
    };
    format!("{linear}; its slope {depends} ({}).", slopes.join(", "))
}

/// The dilatation section (SI Fig. numValBulk01).
pub fn dilatation_section(r: &checks::dilatation::DilatationResults) -> Section {
    let mut s = Section::new("dilatation", "Dilatation convergence (SI Fig. numValBulk01)").with_intro(format!(
        "μ̃_s(n, ε) = E_s/(2ε² N_UC A0 k_l) (SI eq. lammps_mu_s_nd) for triangle patches of side n \
         (n = 1 is the isolated triangle) and n×n rhombi, strains −0.1 … 0.1, with both strain measures. \
         Uniform dilatation stretches every spring by the same factor, so μ̃_s has a closed form: \
         (√3/2)(1 + 1/n) for triangle patches and (√3/2)(1 + 2/(3n)) for rhombi with ε = (r − r0)/r0, \
         divided by (1 + e/2)² with ε = (J − 1)/2. Measured: {}; {}. A relaxed variant prescribes the \
         boundary and minimises the interior: {}.",
        prose::verdict_of(
            &r.results,
            "dilatation.triangle-closed-form",
            "triangle patches match it to round-off",
            "triangle patches do NOT match it"
        ),
        prose::verdict_of(
            &r.results,
            "dilatation.rhombus-closed-form",
            "rhombi match it to round-off",
            "rhombi do NOT match it"
        ),
        prose::verdict_of(
            &r.results,
            "dilatation.relaxed-is-uniform",
            "the relaxed interior stays uniform",
            "the relaxed interior does NOT stay uniform"
        ),
    ));
    s = s.with_block(Block::CheckTable(check_rows(&r.results)));
    let s3 = 3f64.sqrt();
    for shape in ["triangle", "rhombus"] {
        if let Some(c) = series_chart(
            &r.series,
            &format!("dilatation.mu-tilde-{shape}-"),
            |x| x.id.ends_with("-0.1") || x.id.ends_with("-0.001"),
            &format!("μ̃_s against lattice size n ({shape} patches)"),
            true,
            false,
            |v| v,
        ) {
            let mut c = c
                .with_ref_line(s3 / 2.0, "SI: √3/2 (periodic)")
                .with_ref_line(s3, "SI: √3 (isolated triangle)");
            // the closed form as a line
            let ns: Vec<f64> = c.series.first().map(|x| x.x.clone()).unwrap_or_default();
            let closed: Vec<f64> = ns
                .iter()
                .map(|n| {
                    if shape == "triangle" {
                        s3 / 2.0 * (1.0 + 1.0 / n)
                    } else {
                        s3 / 2.0 * (1.0 + 2.0 / (3.0 * n))
                    }
                })
                .collect();
            c = c.with_series(Series::new("closed form", ns, closed).with_style(SeriesStyle::Line));
            s = s.with_block(chart(
                &format!("dilatation-n-{shape}"),
                &format!("μ̃_s(n) for {shape} patches (log n) at ε = ±0.1 and ±0.001, with the closed form."),
                c,
            ));
        }
    }
    if let Some(c) = series_chart(
        &r.series,
        "dilatation.mu-tilde-area-strain-triangle-",
        |_| true,
        "μ̃_s against strain with ε = (J − 1)/2 (triangle patches)",
        false,
        false,
        |v| v,
    ) {
        s = s.with_block(chart(
            "dilatation-strain",
            "μ̃_s against the imposed strain e = (r − r0)/r0 when μ̃_s is defined with the area strain \
             ε = (J − 1)/2: by the derivation the two differ by the factor (1 + e/2)², i.e. at O(e).",
            c.with_ref_line(s3 / 2.0, "√3/2"),
        ));
    }
    s
}

/// The graphene section (main text "Graphene").
pub fn graphene_section(r: &checks::graphene::GrapheneResults) -> Section {
    let table = Table {
        caption: "Graphene: the paper's printed numbers, the same formulas recomputed, and the numbers that follow \
                  from the measured moduli."
            .into(),
        columns: vec![
            "quantity".into(),
            "unit".into(),
            "printed".into(),
            "recomputed (paper's formulas)".into(),
            "from measured moduli".into(),
            "verdict".into(),
        ],
        rows: r
            .table
            .iter()
            .map(|g| {
                vec![
                    Datum::Text(g.quantity.clone()),
                    Datum::Text(g.unit.clone()),
                    g.printed.into(),
                    g.recomputed.into(),
                    g.measured_moduli.into(),
                    Datum::Text(g.verdict.clone()),
                ]
            })
            .collect(),
    };
    Section::new("graphene", "Graphene mapping (main text, “Graphene”)")
        .with_intro(
            "The lattice constants and the width bound for k ≤ 1e-2 from the SI's formulas and from the \
             measured moduli, side by side (inputs: Y = 340 N/m, ν = 0.17, bending modulus 22·10⁻²⁰ N m).",
        )
        .with_block(Block::Table(table))
        .with_block(Block::CheckTable(check_rows(&r.results)))
}

//! The moduli check's report section: the moduli table, the fits and the probe charts.

use super::*;
use crate::sections::*;
use crate::Series as CheckSeries;
use crate::Verdict;
use latcon_report::charts::{Axis, LineChart, Series, SeriesStyle};
use latcon_report::{Block, Datum, Section, Table};

/// The moduli section: probes, constrained fit, measured vs SI.
pub fn moduli_section(r: &ModuliResults) -> Section {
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
         check that passes is the corrected one. The continuum model goes through the same probes, for every \
         registered bending discretisation × membrane law (second table): its measured μ, μ̄ and small-strain \
         λ, μ_sh against the moduli it was built with (`moduli.continuum.*`).",
    );
    s = s.with_block(Block::Table(table));
    s = s.with_block(Block::Table(super::continuum::table(&r.continuum)));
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

/// The report's opening sentence on the moduli: the measured bending
/// moduli against the SI's printed values, and whether the true-area
/// values hold (computed from this check's results).
pub fn moduli_findings(o: &ModuliResults) -> Vec<String> {
    let ratio = |id: &str| {
        o.results
            .iter()
            .find(|r| r.id == id)
            .map_or(f64::NAN, |r| r.measured / r.expected)
    };
    let (mu, mubar) = (ratio("moduli.splay-si"), ratio("moduli.saddle-splay-si"));
    let link = section_link("moduli", "moduli");
    vec![format!(
        "The lattice's bending moduli are {mu:.4} (μ) and {mubar:.4} (μ̄) times the SI's printed values{}. {}",
        if (mu - 0.5).abs() < 1e-3 && (mubar - 0.5).abs() < 1e-3 {
            ": half, the SI's Riemann sum counting one triangle per lattice point instead of two"
        } else {
            ""
        },
        // decided by both true-area rows it states
        match combined(&o.results, &["moduli.splay", "moduli.saddle-splay"]) {
            Some(Verdict::Holds) => {
                format!("The true-area values μ = 3√3kθ/4, μ̄ = −√3kθ/2 hold ({link}).")
            }
            Some(Verdict::Fails) => {
                format!("The true-area values μ = 3√3kθ/4, μ̄ = −√3kθ/2 do NOT hold ({link}).")
            }
            Some(Verdict::Inconclusive) => format!(
                "Whether the true-area values μ = 3√3kθ/4, μ̄ = −√3kθ/2 hold is inconclusive ({link})."
            ),
            None => String::new(),
        }
    )]
}

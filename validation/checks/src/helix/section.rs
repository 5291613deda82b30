//! The helix check's report section: isotropy, convergence in r0/r and the free edges.

use super::*;
use crate::prose;
use crate::sections::*;
use crate::Verdict;
use latcon_report::charts::{Axis, LineChart};
use latcon_report::{Block, Section};

/// The helix section (SI eqs. nrg–EL).
pub fn helix_section(r: &HelixResults) -> Section {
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
fn free_edge_sentence(r: &HelixResults) -> String {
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

/// The report's opening sentence on the helix: the observed order of the
/// bending energy's error against the derived 2.
pub fn helix_findings(o: &HelixResults) -> Vec<String> {
    let order = o.convergence_order_worst;
    let link = section_link("helix", "helix");
    vec![match verdict_of(&o.results, "helix.convergence-order") {
        Some(Verdict::Holds) => format!(
            "On homogeneous deformations the helix energy converges to the continuum law at order {order:.3} in r0/r (derived: 2) ({link})."
        ),
        Some(Verdict::Fails) => format!(
            "On homogeneous deformations the helix energy converges at order {order:.3} in r0/r, NOT the derived 2 ({link})."
        ),
        _ => format!(
            "On homogeneous deformations the helix energy's order in r0/r ({order:.3}; derived: 2) is inconclusive ({link})."
        ),
    }]
}

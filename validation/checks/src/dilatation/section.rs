//! The dilatation check's report section: μ̃_s(n) against its closed forms, uniform and relaxed.

use super::*;
use crate::prose;
use crate::sections::*;
use crate::Verdict;
use latcon_report::charts::{Series, SeriesStyle};
use latcon_report::{Block, Section};

/// The dilatation section (SI Fig. numValBulk01).
pub fn dilatation_section(r: &DilatationResults) -> Section {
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

/// The report's opening sentence on dilatation: the closed forms on every
/// patch shape.
pub fn dilatation_findings(o: &DilatationResults) -> Vec<String> {
    let verdict = combined(
        &o.results,
        &[
            "dilatation.triangle-closed-form",
            "dilatation.rhombus-closed-form",
        ],
    );
    let link = section_link("dilatation", "dilatation");
    vec![match verdict {
        Some(Verdict::Holds) => format!(
            "Uniform dilatation matches its closed form on every patch to round-off ({link})."
        ),
        Some(Verdict::Fails) => {
            format!("Uniform dilatation does NOT match its closed form on every patch ({link}).")
        }
        _ => format!(
            "Whether uniform dilatation matches its closed form on every patch is inconclusive ({link})."
        ),
    }]
}

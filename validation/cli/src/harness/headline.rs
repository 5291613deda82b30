//! "What this report found": the report's opening section, a handful of
//! sentences each generated from a verdict and its numbers, each linking
//! to its section, and the charts that carry the story.
//!
//! Lives here: [`headline`]. Every sentence is computed (see
//! [`latcon_checks::prose`]): a flipped verdict flips its sentence.

use latcon_report::model::section_anchor;
use latcon_report::{Block, CheckRow, Datum, Report, Section, Verdict};
use latcon_study::speed::SpeedAtK;

fn link(section: &str, text: &str) -> String {
    format!("[{text}](#{})", section_anchor(section))
}

fn row<'a>(report: &'a Report, id: &str) -> Option<&'a CheckRow> {
    report.checks().map(|(_, r)| r).find(|r| r.id == id)
}

/// `(expected or printed, measured)` of check or erratum `id`.
fn pair(report: &Report, id: &str) -> Option<(f64, f64)> {
    match row(report, id) {
        Some(r) => Some((r.expected.as_f64()?, r.measured.as_f64()?)),
        None => {
            let e = report.errata.iter().find(|e| e.id == id)?;
            Some((e.printed.as_f64()?, e.measured.as_f64()?))
        }
    }
}

fn number(d: &Datum) -> String {
    match d.as_f64() {
        Some(x) => format!("{x:.4}"),
        None => d.display(),
    }
}

/// The moduli sentence: the measured bending moduli against the SI's.
fn moduli_sentence(report: &Report) -> String {
    let ratio = |id: &str| pair(report, id).map_or(f64::NAN, |(si, m)| m / si);
    let (mu, mubar) = (ratio("moduli.splay-si"), ratio("moduli.saddle-splay-si"));
    let exact = row(report, "moduli.splay").map(|r| r.verdict);
    format!(
        "The lattice's bending moduli are {mu:.4} (μ) and {mubar:.4} (μ̄) times the SI's printed values{}. {}",
        if (mu - 0.5).abs() < 1e-3 && (mubar - 0.5).abs() < 1e-3 {
            ": half, the SI's Riemann sum counting one triangle per lattice point instead of two"
        } else {
            ""
        },
        match exact {
            Some(Verdict::Holds) => format!(
                "The true-area values μ = 3√3kθ/4, μ̄ = −√3kθ/2 hold ({}).",
                link("moduli", "moduli")
            ),
            Some(_) => format!(
                "The true-area values μ = 3√3kθ/4, μ̄ = −√3kθ/2 do NOT hold ({}).",
                link("moduli", "moduli")
            ),
            None => String::new(),
        }
    )
}

/// The helix and dilatation sentence: observed orders against derived.
fn convergence_sentence(report: &Report) -> String {
    let verdict = |id: &str| row(report, id).map(|r| r.verdict);
    let order = pair(report, "helix.convergence-order").map_or(f64::NAN, |(_, m)| m);
    let helix = match verdict("helix.convergence-order") {
        Some(Verdict::Holds) => format!(
            "the helix energy converges to the continuum law at order {order:.3} in r0/r (derived: 2)"
        ),
        _ => format!("the helix energy converges at order {order:.3} in r0/r, NOT the derived 2"),
    };
    let dil = match (
        verdict("dilatation.triangle-closed-form"),
        verdict("dilatation.rhombus-closed-form"),
    ) {
        (Some(Verdict::Holds), Some(Verdict::Holds)) => {
            "uniform dilatation matches its closed form on every patch to round-off".to_string()
        }
        _ => "uniform dilatation does NOT match its closed form on every patch".to_string(),
    };
    format!(
        "On homogeneous deformations {helix} ({}), and {dil} ({}).",
        link("helix", "helix"),
        link("dilatation", "dilatation")
    )
}

/// The paper's claims: which fail, with the measured value.
fn claims_sentence(report: &Report) -> Option<String> {
    let claims: Vec<&CheckRow> = report
        .sections
        .iter()
        .filter(|s| s.id == "mobius-claims")
        .flat_map(|s| s.blocks.iter())
        .filter_map(|b| match b {
            Block::CheckTable(rows) => Some(rows),
            _ => None,
        })
        .flatten()
        .filter(|r| r.id != "mobius.minimality-across-k")
        .collect();
    if claims.is_empty() {
        return None;
    }
    let n = |v: Verdict| claims.iter().filter(|r| r.verdict == v).count();
    let failing: Vec<String> = claims
        .iter()
        .filter(|r| r.verdict == Verdict::Fails)
        .map(|r| {
            format!(
                "{} (expected {}, measured {})",
                r.id,
                number(&r.expected),
                number(&r.measured)
            )
        })
        .collect();
    Some(format!(
        "Of the paper's {} Möbius-band claims tested, {} hold, {} fail and {} are inconclusive at this size ({}){}",
        claims.len(),
        n(Verdict::Holds),
        n(Verdict::Fails),
        n(Verdict::Inconclusive),
        link("mobius-claims", "claims"),
        if failing.is_empty() {
            ".".to_string()
        } else {
            format!(". Failing: {}.", failing.join("; "))
        }
    ))
}

/// Where lattice and continuum agree: the bending-agreement claims.
fn agreement_sentence(report: &Report) -> Option<String> {
    let parts: Vec<String> = [
        "mobius.bending-agreement-lattice-exact",
        "mobius.bending-agreement-si",
    ]
    .iter()
    .filter_map(|id| row(report, id))
    .map(|r| {
        format!(
            "{} moduli: continuum/lattice Ψ_b {} — {}",
            if r.id.ends_with("si") {
                "SI"
            } else {
                "true-area"
            },
            number(&r.measured),
            match r.verdict {
                Verdict::Holds => "they agree",
                Verdict::Fails => "they do NOT agree",
                Verdict::Inconclusive => "undecided",
            }
        )
    })
    .collect();
    (!parts.is_empty()).then(|| {
        format!(
            "Lattice against continuum bending on the lattice's own Möbius equilibria at small k: {} ({}).",
            parts.join("; "),
            link("mobius-claims", "claims")
        )
    })
}

/// The fastest configuration per accuracy target.
fn speed_sentence(speed: &[SpeedAtK]) -> Option<String> {
    let parts: Vec<String> = speed
        .iter()
        .map(|at| {
            let targets: Vec<String> = at
                .recommendations
                .iter()
                .map(|r| match (&r.label, r.time) {
                    (Some(l), Some(t)) => format!("{:.0e}: {l} ({t:.2} s)", r.target),
                    _ => format!("{:.0e}: none verifiable", r.target),
                })
                .collect();
            format!("at k = {:e}, {}", at.k, targets.join(", "))
        })
        .collect();
    (!parts.is_empty()).then(|| {
        format!(
            "Fastest configuration per accuracy target (relative error of Ψ against the reference): {} ({}).",
            parts.join("; "),
            link("mobius-speed", "speed")
        )
    })
}

/// The headline section (id `findings`) of `report`, computed from its
/// check rows and errata and the study's speed results.
pub fn headline(report: &Report, speed: &[SpeedAtK]) -> Section {
    let mut items = vec![moduli_sentence(report), convergence_sentence(report)];
    items.extend(claims_sentence(report));
    items.extend(agreement_sentence(report));
    items.extend(speed_sentence(speed));
    let intro = items
        .iter()
        .map(|s| format!("- {s}"))
        .collect::<Vec<_>>()
        .join("\n");
    let mut s = Section::new("findings", "What this report found").with_intro(intro);
    // the charts that carry the story, where this report drew them
    let files = report.chart_files();
    for (name, caption) in [
        (
            "helix-convergence",
            "The lattice converges to the continuum bending law (helix).",
        ),
        (
            "mobius-energy-psi",
            "Möbius-band energies against stretchability.",
        ),
        (
            "mobius-bending-ratio",
            "Continuum over lattice bending energy on the lattice's equilibria.",
        ),
        ("mobius-speed-k1e-3", "Speed against accuracy at k = 1e-3."),
    ] {
        if let Some((_, file)) = report.charts().zip(&files).find(|(c, _)| c.name == name) {
            s = s.with_block(Block::Image(file.clone(), caption.into()));
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use latcon_report::Tolerance;

    fn claim(id: &str, verdict: Verdict, measured: f64) -> CheckRow {
        CheckRow {
            id: id.into(),
            title: id.into(),
            expected: 1.0.into(),
            measured: measured.into(),
            tolerance: Tolerance::Relative(0.1),
            pass: verdict == Verdict::Holds,
            verdict,
            note: String::new(),
        }
    }

    fn report_with(rows: Vec<CheckRow>) -> Report {
        let mut r = Report::new("t", "t");
        r.sections
            .push(Section::new("mobius-claims", "claims").with_block(Block::CheckTable(rows)));
        r
    }

    #[test]
    fn a_flipped_verdict_flips_its_sentence() {
        let holds = report_with(vec![claim(
            "mobius.bending-agreement-lattice-exact",
            Verdict::Holds,
            0.97,
        )]);
        let fails = report_with(vec![claim(
            "mobius.bending-agreement-lattice-exact",
            Verdict::Fails,
            0.77,
        )]);
        let a = agreement_sentence(&holds).unwrap();
        let b = agreement_sentence(&fails).unwrap();
        assert!(a.contains("they agree") && a.contains("0.9700"), "{a}");
        assert!(
            b.contains("they do NOT agree") && b.contains("0.7700"),
            "{b}"
        );
        let c = claims_sentence(&fails).unwrap();
        assert!(
            c.contains("0 hold, 1 fail")
                && c.contains("Failing: mobius.bending-agreement-lattice-exact"),
            "{c}"
        );
        let c = claims_sentence(&holds).unwrap();
        assert!(
            c.contains("1 hold, 0 fail") && !c.contains("Failing"),
            "{c}"
        );
        assert!(claims_sentence(&Report::new("t", "t")).is_none());
    }
}

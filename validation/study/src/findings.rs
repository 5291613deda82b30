//! The study's sentences for the report's opening section ("What this
//! report found"): the paper's claims (how many hold, which fail, with the
//! measured value), where lattice and continuum bending agree, and the
//! fastest configuration per accuracy target. Each is computed from the
//! typed claims and speed results beside it: a flipped verdict flips its
//! sentence.

use latcon_report::model::section_anchor;
use latcon_report::{Datum, Verdict};

use crate::claims::{agreement_id, Claim, ModuliUsed};
use crate::speed::SpeedAtK;

fn link(section: &str, text: &str) -> String {
    format!("[{text}](#{})", section_anchor(section))
}

fn number(d: &Datum) -> String {
    match d.as_f64() {
        Some(x) => format!("{x:.4}"),
        None => d.display(),
    }
}

/// Every sentence of the study, in the report's order.
pub fn study_findings(claims: &[Claim], speed: &[SpeedAtK]) -> Vec<String> {
    [
        claims_sentence(claims),
        agreement_sentence(claims),
        speed_sentence(speed),
    ]
    .into_iter()
    .flatten()
    .collect()
}

/// The paper's claims: which fail, with the measured value.
fn claims_sentence(claims: &[Claim]) -> Option<String> {
    if claims.is_empty() {
        return None;
    }
    let n = |v: Verdict| claims.iter().filter(|c| c.verdict == v).count();
    let failing: Vec<String> = claims
        .iter()
        .filter(|c| c.verdict == Verdict::Fails)
        .map(|c| {
            format!(
                "{} (expected {}, measured {})",
                c.id,
                number(&c.expected),
                number(&c.measured)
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
fn agreement_sentence(claims: &[Claim]) -> Option<String> {
    let parts: Vec<String> = [
        (ModuliUsed::LatticeExact, "true-area"),
        (ModuliUsed::Si, "SI"),
    ]
    .into_iter()
    .filter_map(|(set, label)| {
        let id = agreement_id(set);
        let c = claims.iter().find(|c| c.id == id)?;
        Some(format!(
            "{label} moduli: continuum/lattice Ψ_b {} — {}",
            number(&c.measured),
            match c.verdict {
                Verdict::Holds => "they agree",
                Verdict::Fails => "they do NOT agree",
                Verdict::Inconclusive => "undecided",
            }
        ))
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

#[cfg(test)]
mod tests {
    use super::*;
    use latcon_report::Table;

    fn claim(id: String, verdict: Verdict, measured: f64) -> Claim {
        Claim {
            id,
            title: String::new(),
            statement: String::new(),
            source: String::new(),
            definition: String::new(),
            verdict,
            reason: String::new(),
            expected: 1.0.into(),
            measured: measured.into(),
            numbers: Table::default(),
        }
    }

    #[test]
    fn a_flipped_verdict_flips_its_sentence() {
        let id = agreement_id(ModuliUsed::LatticeExact);
        let holds = [claim(id.clone(), Verdict::Holds, 0.97)];
        let fails = [claim(id, Verdict::Fails, 0.77)];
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
        assert!(claims_sentence(&[]).is_none());
        assert_eq!(study_findings(&[], &[]), Vec::<String>::new());
    }
}

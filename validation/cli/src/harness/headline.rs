//! "What this report found": the report's opening section, a handful of
//! sentences each generated from a verdict and its numbers, each linking
//! to its section, and the charts that carry the story.
//!
//! Lives here: [`headline`], which lays out what the checks
//! (`Check::findings`) and the study (`latcon_study::findings`) computed
//! from their own typed results: a flipped verdict flips its sentence
//! there (tested beside each), nothing here reads a result by its id.

use latcon_report::{Block, Report, Section};

/// The headline section (id `findings`) of `report`: the sentences the
/// checks and the study computed from their typed results (`findings`, in
/// the report's order), and the charts that carry the story.
pub fn headline(report: &Report, findings: &[String]) -> Section {
    let intro = findings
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

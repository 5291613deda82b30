//! Claims comparing the lattice with the continuum model on the lattice's
//! own equilibria (SI §3.3): [`bending_agreement`],
//! [`area_stretch_below_lattice`], [`stvk_closes_gap`] (definitions in the
//! parent module's docs).

use super::{k_agree, table, usable_note, Claim, AGREE, STRETCH_AGREE};
use crate::cases::{a_label, k_label, CaseRow};
use latcon_report::{Datum, Verdict};

/// Which continuum moduli a bending comparison uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModuliUsed {
    Si,
    LatticeExact,
}

impl ModuliUsed {
    /// The set's scene name.
    pub fn name(self) -> &'static str {
        match self {
            ModuliUsed::Si => "si",
            ModuliUsed::LatticeExact => "lattice-exact",
        }
    }
}

/// The id of [`bending_agreement`]'s claim for `set`.
pub fn agreement_id(set: ModuliUsed) -> String {
    format!("mobius.bending-agreement-{}", set.name())
}

/// `mobius.bending-agreement-<set>` (module docs). `rows`: lattice
/// equilibria with [`ShapeData`](super::cases::ShapeData).
pub fn bending_agreement(rows: &[&CaseRow], set: ModuliUsed) -> Claim {
    let name = set.name();
    let limit = k_agree();
    let mut worst: Option<(f64, String)> = None;
    let mut above: Option<(f64, String)> = None;
    let mut missing = 0;
    let mut numbers = Vec::new();
    let mut sorted: Vec<&CaseRow> = rows.to_vec();
    sorted.sort_by(|a, b| {
        a.m.cmp(&b.m)
            .then(a.a_pi.cmp(&b.a_pi))
            .then(a.k.total_cmp(&b.k))
    });
    for r in &sorted {
        let (Some(e), Some(s)) = (r.lattice, r.shape) else {
            if r.k <= limit {
                missing += 1;
            }
            continue;
        };
        let b = match set {
            ModuliUsed::Si => s.bending_si,
            ModuliUsed::LatticeExact => s.bending_exact,
        };
        let dev = (b.psi_b - e.psi_b) / e.psi_b;
        numbers.push(vec![
            Datum::from(r.m),
            Datum::from(a_label(r.a_pi)),
            Datum::from(k_label(r.k)),
            Datum::from(e.psi_b),
            Datum::from(b.psi_b),
            Datum::from(b.psi_b_h2),
            Datum::from(b.psi_b_k),
            Datum::from(dev),
            usable_note(r),
        ]);
        // a non-finite deviation (no bending energy) cannot support the claim
        if !r.usable() || !dev.is_finite() {
            if r.k <= limit {
                missing += 1;
            }
            continue;
        }
        let slot = if r.k <= limit { &mut worst } else { &mut above };
        if slot.as_ref().is_none_or(|w| dev.abs() > w.0.abs()) {
            *slot = Some((dev, r.label()));
        }
    }
    let (verdict, reason) = match &worst {
        Some((d, at)) if d.abs() > AGREE => (
            Verdict::Fails,
            format!(
                "largest deviation for k ≤ 10^(-5/3): {:+.1} % at {at}",
                100.0 * d
            ),
        ),
        Some(_) if missing > 0 => (
            Verdict::Inconclusive,
            format!("{missing} case(s) with k ≤ 10^(-5/3) not usable or without a shape"),
        ),
        Some((d, at)) => (
            Verdict::Holds,
            format!(
                "largest deviation for k ≤ 10^(-5/3): {:+.1} % at {at}",
                100.0 * d
            ),
        ),
        None => (
            Verdict::Inconclusive,
            "no usable equilibria with k ≤ 10^(-5/3)".into(),
        ),
    };
    let reason = match &above {
        Some((d, at)) => format!(
            "{reason}; above 10^(-5/3) the largest is {:+.1} % at {at}",
            100.0 * d
        ),
        None => reason,
    };
    Claim {
        id: agreement_id(set),
        title: format!(
            "Lattice and continuum Ψ_b coincide for k ≲ 10^(-5/3) ({} moduli)",
            if set == ModuliUsed::Si { "SI's printed" } else { "lattice-exact" }
        ),
        statement: "For k ≲ 10^(-5/3), the dimensionless bending energy Ψ_b computed from the Canham–Helfrich functional (eq. EBcurv03, moduli eq. moduli01) and its counterpart for the discrete lattice (eq. EB) coincide".into(),
        source: "SI §3.3 Numerical results, Fig. Lattice_vs_cont(a–c)".into(),
        definition: format!(
            "continuum vertex bending with the `{name}` moduli on each lattice equilibrium: |Ψ_b^cont − Ψ_b^lat|/Ψ_b^lat ≤ {} % for every usable case with k ≤ 10^(-5/3)",
            100.0 * AGREE
        ),
        verdict,
        reason,
        expected: "Ψ_b^cont/Ψ_b^lat = 1".into(),
        measured: worst
            .map(|(d, _)| Datum::from(1.0 + d))
            .unwrap_or(Datum::Null),
        numbers: table(
            &format!("Bending energy on the lattice's equilibria: lattice vs continuum ({name} moduli)"),
            &["m", "a", "k", "Ψ_b lattice", "Ψ_b continuum", "H² part", "K part", "relative deviation", "case"],
            numbers,
        ),
    }
}

/// `mobius.area-stretch-below-lattice` and `mobius.stvk-closes-gap`
/// share this: the ratio of a membrane law's `Ψ_s` to the lattice's.
fn stretch_ratios(rows: &[&CaseRow], stvk: bool) -> (Vec<Vec<Datum>>, Vec<(f64, String)>, usize) {
    let mut numbers = Vec::new();
    let mut ratios = Vec::new();
    let mut missing = 0;
    let mut sorted: Vec<&CaseRow> = rows.to_vec();
    sorted.sort_by(|a, b| {
        a.m.cmp(&b.m)
            .then(a.a_pi.cmp(&b.a_pi))
            .then(a.k.total_cmp(&b.k))
    });
    for r in sorted {
        let (Some(e), Some(s)) = (r.lattice, r.shape) else {
            missing += 1;
            continue;
        };
        let law = if stvk { s.psi_s_stvk } else { s.psi_s_area };
        let q = law / e.psi_s;
        numbers.push(vec![
            Datum::from(r.m),
            Datum::from(a_label(r.a_pi)),
            Datum::from(k_label(r.k)),
            Datum::from(e.psi_s),
            Datum::from(s.psi_s_area),
            Datum::from(s.psi_s_stvk),
            Datum::from(q),
            usable_note(r),
        ]);
        if r.usable() {
            ratios.push((q, r.label()));
        } else {
            missing += 1;
        }
    }
    (numbers, ratios, missing)
}

const STRETCH_COLUMNS: [&str; 8] = [
    "m",
    "a",
    "k",
    "Ψ_s lattice",
    "Ψ_s area law",
    "Ψ_s StVK",
    "ratio",
    "case",
];

/// `mobius.area-stretch-below-lattice` (module docs).
pub fn area_stretch_below_lattice(rows: &[&CaseRow]) -> Claim {
    let (numbers, ratios, missing) = stretch_ratios(rows, false);
    let above: Vec<&(f64, String)> = ratios
        .iter()
        .filter(|r| r.0.is_nan() || r.0 >= 1.0)
        .collect();
    let hi = ratios.iter().map(|r| r.0).fold(f64::NEG_INFINITY, f64::max);
    let lo = ratios.iter().map(|r| r.0).fold(f64::INFINITY, f64::min);
    let (verdict, reason) = if !above.is_empty() {
        (
            Verdict::Fails,
            format!(
                "Ψ_s^area ≥ Ψ_s^lat at {}",
                above
                    .iter()
                    .map(|r| format!("{} ({:.2})", r.1, r.0))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )
    } else if ratios.is_empty() {
        (
            Verdict::Inconclusive,
            "no usable equilibria with shapes".into(),
        )
    } else if missing > 0 {
        (
            Verdict::Inconclusive,
            format!(
                "below in all {} usable cases (ratio {lo:.3} – {hi:.3}), {missing} not usable",
                ratios.len()
            ),
        )
    } else {
        (
            Verdict::Holds,
            format!(
                "Ψ_s^area/Ψ_s^lat = {lo:.3} – {hi:.3} over {} equilibria",
                ratios.len()
            ),
        )
    };
    Claim {
        id: "mobius.area-stretch-below-lattice".into(),
        title: "The continuum area-stretching energy is below the lattice's stretching energy".into(),
        statement: "the dimensionless stretching energy due to dilatation is consistently of lower magnitude than that of the lattice model, both energy functionals exhibit the same trend".into(),
        source: "SI §3.3 Numerical results, Fig. Lattice_vs_cont(d)".into(),
        definition: "area law 2μ_s ε² (μ_s = √3k_l/2) on each lattice equilibrium: Ψ_s^area/Ψ_s^lat < 1 in every usable case".into(),
        verdict,
        reason,
        expected: "ratio < 1".into(),
        measured: if ratios.is_empty() { Datum::Null } else { format!("{lo:.3} – {hi:.3}").into() },
        numbers: table("Stretching energies on the lattice's equilibria", &STRETCH_COLUMNS, numbers),
    }
}

/// `mobius.stvk-closes-gap` (module docs).
pub fn stvk_closes_gap(rows: &[&CaseRow]) -> Claim {
    let (numbers, ratios, missing) = stretch_ratios(rows, true);
    let off: Vec<&(f64, String)> = ratios
        .iter()
        .filter(|r| r.0.is_nan() || (r.0 - 1.0).abs() > STRETCH_AGREE)
        .collect();
    let hi = ratios.iter().map(|r| r.0).fold(f64::NEG_INFINITY, f64::max);
    let lo = ratios.iter().map(|r| r.0).fold(f64::INFINITY, f64::min);
    let (verdict, reason) = if !off.is_empty() {
        let worst = off
            .iter()
            .max_by(|a, b| (a.0 - 1.0).abs().total_cmp(&(b.0 - 1.0).abs()))
            .expect("non-empty");
        (
            Verdict::Fails,
            format!(
                "ratio {lo:.3} – {hi:.3}; outside ±{} % in {}/{} cases, worst {:.3} at {}",
                100.0 * STRETCH_AGREE,
                off.len(),
                ratios.len(),
                worst.0,
                worst.1
            ),
        )
    } else if ratios.is_empty() {
        (
            Verdict::Inconclusive,
            "no usable equilibria with shapes".into(),
        )
    } else if missing > 0 {
        (
            Verdict::Inconclusive,
            format!(
                "within ±{} % in the {} usable cases, {missing} not usable",
                100.0 * STRETCH_AGREE,
                ratios.len()
            ),
        )
    } else {
        (
            Verdict::Holds,
            format!(
                "Ψ_s^StVK/Ψ_s^lat = {lo:.3} – {hi:.3} over {} equilibria",
                ratios.len()
            ),
        )
    };
    Claim {
        id: "mobius.stvk-closes-gap".into(),
        title: "A full membrane law (St Venant–Kirchhoff) accounts for the lattice's stretching energy".into(),
        statement: "(study question) the area law misses in-plane shear; the SI attributes the gap to shear energy. Does St Venant–Kirchhoff with the Seung–Nelson constants λ = μ_sh = √3k_l/4 close it?".into(),
        source: "SI §3.3 Numerical results (the shear remark); docs/design.md §6".into(),
        definition: format!(
            "StVK on each lattice equilibrium: |Ψ_s^StVK/Ψ_s^lat − 1| ≤ {} % in every usable case",
            100.0 * STRETCH_AGREE
        ),
        verdict,
        reason,
        expected: "ratio = 1".into(),
        measured: if ratios.is_empty() { Datum::Null } else { format!("{lo:.3} – {hi:.3}").into() },
        numbers: table("Stretching energies on the lattice's equilibria", &STRETCH_COLUMNS, numbers),
    }
}

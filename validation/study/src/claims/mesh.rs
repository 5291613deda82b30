//! The mesh-convergence claim (SI §2): [`mesh_converged`], evaluated on
//! the convergence study (definition in the parent module's docs).

use super::{combine, table, Claim, CONVERGED_CURVE, CONVERGED_ENERGY, CONVERGED_SHAPE};
use crate::cases::{a_label, k_label};
use crate::convergence::ConvergenceStudy;
use latcon_report::{Datum, Table, Verdict};

/// `mobius.mesh-converged` (module docs).
pub fn mesh_converged(study: Option<&ConvergenceStudy>) -> Claim {
    let mut claim = Claim {
        id: "mobius.mesh-converged".into(),
        title: "N_l between 173 and 347 gives converged results".into(),
        statement: "the shapes of bands made of effectively unstretchable materials remain unchanged on increasing N_l from 173 to 347, demonstrating that a choice of N_l in the range 173 < N_l < 347 produces converged results".into(),
        source: "SI §2 Model validation, Fig. convergence".into(),
        definition: format!(
            "between N_l ≈ 174 and ≈ 348: |ΔΨ|/Ψ ≤ {} % at every k; at the smallest k also ∫κ² ds and ∫τ² ds within {} % and centreline RMS displacement ≤ {} w",
            100.0 * CONVERGED_ENERGY,
            100.0 * CONVERGED_CURVE,
            CONVERGED_SHAPE
        ),
        verdict: Verdict::Inconclusive,
        reason: String::new(),
        expected: "unchanged from N_l = 173 to 347".into(),
        measured: Datum::Null,
        numbers: Table::default(),
    };
    let Some(study) = study else {
        claim.reason = "no mesh-convergence study".into();
        return claim;
    };
    let mut verdicts = Vec::new();
    let mut reasons = Vec::new();
    let mut numbers = Vec::new();
    let mut energy_changes = Vec::new();
    for (i, at) in study.per_k.iter().enumerate() {
        let (Some(c), Some(f)) = (at.level_near(174), at.level_near(348)) else {
            verdicts.push(Verdict::Inconclusive);
            reasons.push(format!("k = {}: no usable meshes", k_label(at.k)));
            continue;
        };
        if c.n_l.abs_diff(174) > 10 || f.n_l.abs_diff(348) > 10 || c.n_l == f.n_l {
            verdicts.push(Verdict::Inconclusive);
            reasons.push(format!(
                "k = {}: the usable meshes (N_l = {} … {}) do not span 173 → 347",
                k_label(at.k),
                c.n_l,
                f.n_l
            ));
            continue;
        }
        let rel = |x: f64, y: f64| ((y - x) / y).abs();
        let de = rel(c.psi, f.psi);
        energy_changes.push(de);
        let mut row = vec![
            Datum::from(k_label(at.k)),
            Datum::from(c.n_l),
            Datum::from(f.n_l),
            Datum::from(de),
        ];
        let mut ok = de <= CONVERGED_ENERGY;
        if !ok {
            reasons.push(format!(
                "k = {}: Ψ changes by {:.2} %",
                k_label(at.k),
                100.0 * de
            ));
        }
        if i == 0 {
            let dk = rel(c.kappa_l2, f.kappa_l2);
            let dt = rel(c.tau_l2, f.tau_l2);
            let shape = at
                .distances
                .iter()
                .find(|d| d.n_l_a == c.n_l && d.n_l_b == f.n_l)
                .map(|d| d.rms);
            row.push(Datum::from(dk));
            row.push(Datum::from(dt));
            row.push(Datum::from(shape));
            if !(dk.is_finite() && dt.is_finite()) {
                verdicts.push(Verdict::Inconclusive);
                reasons.push(format!("k = {}: no centreline curvature", k_label(at.k)));
            } else if dk > CONVERGED_CURVE || dt > CONVERGED_CURVE {
                ok = false;
                reasons.push(format!(
                    "k = {}: ∫κ² ds changes by {:.1} %, ∫τ² ds by {:.1} %",
                    k_label(at.k),
                    100.0 * dk,
                    100.0 * dt
                ));
            }
            match shape {
                Some(s) if s > CONVERGED_SHAPE => {
                    ok = false;
                    reasons.push(format!(
                        "k = {}: the centreline moves by {s:.3} w (RMS)",
                        k_label(at.k)
                    ));
                }
                Some(_) => {}
                None => {
                    verdicts.push(Verdict::Inconclusive);
                    reasons.push(format!("k = {}: no centreline distance", k_label(at.k)));
                }
            }
        } else {
            row.extend([Datum::Null, Datum::Null, Datum::Null]);
        }
        if let Some(s) = at.sequence("psi") {
            row.push(Datum::from(
                s.error_estimates
                    .iter()
                    .zip(&s.n_l)
                    .find(|(_, n)| **n == c.n_l)
                    .and_then(|(e, _)| *e),
            ));
        } else {
            row.push(Datum::Null);
        }
        verdicts.push(if ok { Verdict::Holds } else { Verdict::Fails });
        numbers.push(row);
    }
    claim.verdict = combine(&verdicts);
    if study.a_spread > 1e-9 {
        reasons.push(format!(
            "note: the realised a varies by {:.1e} between the meshes",
            study.a_spread
        ));
    }
    claim.reason = if reasons.is_empty() {
        format!(
            "at a = {}, every criterion holds between N_l ≈ 174 and 348",
            a_label(study.a_pi)
        )
    } else {
        reasons.join("; ")
    };
    claim.measured = if energy_changes.is_empty() {
        Datum::Null
    } else {
        format!(
            "|ΔΨ|/Ψ ≤ {:.2} %",
            100.0 * energy_changes.iter().copied().fold(0.0, f64::max)
        )
        .into()
    };
    claim.numbers = table(
        &format!(
            "Changes from N_l ≈ 174 to ≈ 348 at a = {} (shape criteria at the smallest k)",
            a_label(study.a_pi)
        ),
        &[
            "k",
            "N_l (coarse)",
            "N_l (fine)",
            "|ΔΨ|/Ψ",
            "|Δ∫κ²|/∫κ²",
            "|Δ∫τ²|/∫τ²",
            "centreline RMS shift (w)",
            "Richardson error estimate of Ψ at the coarse mesh",
        ],
        numbers,
    );
    claim
}

//! The helix check's verdicts (the SI's eq. `EL` with both area
//! conventions, the splay modulus, isotropy, convergence, the free edges)
//! and its chart series.

use latcon::SQRT3;
use latcon_lattice::LatticeBending;

use super::{EdgeCase, FreeEdges, HelixParams, Periodic};
use crate::{isotropy, CheckResult, Series, ToleranceKind, MIN_ANGLES};

/// Step 3: the periodic patch's results — eq. `EL`, `μ`, isotropy and
/// convergence.
pub(super) fn periodic_results(p: &HelixParams, patch: &Periodic) -> Vec<CheckResult> {
    let kt = p.k_theta;
    let Periodic {
        angles,
        curv,
        leading,
        spread,
        error_phi0,
        error_worst,
        ..
    } = patch;
    let (c2_mean, c2_law, enough_angles, spread_order) = (
        patch.c2_mean,
        patch.c2_law,
        patch.enough_angles,
        patch.spread_order,
    );
    let (convergence_order_phi0, convergence_order_worst) =
        (patch.convergence_order_phi0, patch.convergence_order_worst);
    let mut results = Vec::new();
    let si_area_c2 = 3.0 * SQRT3 / 4.0 * (SQRT3 / 4.0); // E/(N kθ) per (r0/r)², A = N√3r0²/4
    let true_area = SQRT3 / 2.0;
    results.push(
        CheckResult::compare(
            "helix.EL-si-area",
            "E_B = 3√3kθA/(4r²) with the SI's area A = N√3r0²/4",
            "SI eq. EL (from eq. nrg)",
            si_area_c2,
            c2_mean,
            1e-6,
            ToleranceKind::Relative,
        )
        .with_note("Leading coefficient of E_B/(N kθ) in (r0/r)², averaged over φ: 9/16.")
        .restating(
            "helix.splay",
            "μ = 2c₂kθ/(√3r0²/2): c₂ against 9/16 is μ against 3√3kθ/4, rescaled",
        ),
    );
    results.push(
        CheckResult::si_value(
            "helix.EL-true-area-si",
            "E_B = 3√3kθA/(4r²) with the sheet's area A = N√3r0²/2",
            "SI eq. EL read with A the area of the strip (as in the comparison with eq. CH01)",
            3.0 * SQRT3 / 4.0 * true_area,
            c2_mean,
            1e-6,
            ToleranceKind::Relative,
        )
        .with_note("A triangular lattice has two triangles, √3r0²/2, per point."),
    );
    results.push(
        CheckResult::compare(
            "helix.EL-true-area",
            "E_B = 3√3kθA/(8r²) with the sheet's area",
            "eq. EL corrected for the area per point (docs/design.md §6.1)",
            c2_law,
            c2_mean,
            1e-6,
            ToleranceKind::Relative,
        )
        .restating(
            "helix.splay",
            "μ = 2c₂kθ/(√3r0²/2): the same c₂ as helix.EL-si-area against the same 9/16 (the SI's area with its factor and the true area with the corrected law give one number)",
        ),
    );
    // μ from E_B = 2μH²A, H² = 1/(4r²): μ/kθ = 2 c₂ / (N-area per point)
    let mu_measured = 2.0 * c2_mean / true_area * kt;
    results.push(
        CheckResult::si_value(
            "helix.splay-si",
            "μ from the helix, SI value",
            "SI after eq. EL: μ = 3√3kθ/2",
            1.5 * SQRT3 * kt,
            mu_measured,
            1e-6,
            ToleranceKind::Relative,
        )
        .with_note("μ = E_B/(2H²A) with H² = 1/(4r²) and the true area."),
    );
    results.push(CheckResult::compare(
        "helix.splay",
        "μ from the helix, true area",
        "μ = 3√3kθ/4 (docs/design.md §6.1)",
        p.bending.entry().continuum_limit[0] * kt,
        mu_measured,
        1e-6,
        ToleranceKind::Relative,
    ));
    let mut iso = isotropy(
        "helix.isotropy-leading",
        "Spread of the leading coefficient over φ ∈ [0, π/3)",
        "SI after eq. EL: E_B is independent of φ",
        leading,
        1e-6,
    );
    if enough_angles {
        iso = iso.with_note(format!("{} angles", angles.len()));
    }
    results.push(iso);
    let j_max = curv.len() - 1;
    results.push(
        CheckResult::informational(
            "helix.isotropy-finite-r",
            "Spread over φ at the largest r0/r",
            "SI after eq. EL: independence of φ (a leading-order statement)",
            0.0,
            spread[j_max],
        )
        .with_note(format!(
            "r0/r = {:.3}: (max − min)/mean = {:.3e}; at r0/r = {:.3}: {:.3e}",
            curv[j_max], spread[j_max], curv[0], spread[0]
        )),
    );
    let (title, claim) = (
        "Observed order of the φ-spread in r0/r",
        "the first φ-dependent term of the turning angles is O((r0/r)³), so the spread is O((r0/r)²) (cos 6φ)",
    );
    results.push(if enough_angles {
        CheckResult::compare(
            "helix.isotropy-order",
            title,
            claim,
            2.0,
            spread_order,
            0.05,
            ToleranceKind::Absolute,
        )
        .with_note("Slope of the least-squares line through (ln r0/r, ln spread).")
    } else {
        CheckResult::informational("helix.isotropy-order", title, claim, 2.0, 0.0).with_note(
            format!(
                "{} lattice angle(s): no spread to take (an isotropy check needs at least {MIN_ANGLES})",
                angles.len()
            ),
        )
    });
    results.push(
        CheckResult::compare(
            "helix.convergence-order",
            "Observed order of the error against the leading order c₂kθN(r0/r)² (worst φ)",
            "chord corrections of the turning angles are O((r0/r)²) relative",
            2.0,
            convergence_order_worst,
            0.05,
            ToleranceKind::Absolute,
        )
        .with_note(format!(
            "φ = 0: order {convergence_order_phi0:.4}; error at r0/r = {:.3}: {:.3e} (φ = 0), {:.3e} (worst)",
            curv[j_max], error_phi0[j_max], error_worst[j_max]
        )),
    );
    results
}

/// Step 4: the free edges' results — the strips' closed form, the annuli's
/// slope in `1/m`.
pub(super) fn edge_results(free: &FreeEdges) -> Vec<CheckResult> {
    let FreeEdges {
        edge_angles,
        edges,
        annulus_slope,
        ..
    } = free;
    let x_edge = free.x_edge;
    let mut results = Vec::new();
    // strips only: the annuli's density is the same stencil sum as their
    // closed form (an identity); the strips' is the model's assembled Energy
    let closed_worst = edges
        .iter()
        .filter(|c| c.mesh == "strip")
        .map(|c| ((1.0 + c.deviation) / (1.0 + c.closed_form_deviation) - 1.0).abs())
        .fold(0.0, f64::max);
    if !edges.is_empty() {
        results.push(
            CheckResult::compare(
                "helix.edges-closed-form",
                "Free-edge energies of strips = Σ_d n_d u_d",
                "homogeneous embedding: every triplet of a direction has the same energy",
                0.0,
                closed_worst,
                1e-12,
                ToleranceKind::Absolute,
            )
            .with_note(
                "Strips are embedded globally and assembled by the lattice model (its Energy), against the closed \
                 form from one triplet of each direction (n_d triplets of direction d, u_d the energy of one).",
            ),
        );
    }
    for (i, &phi) in edge_angles.iter().enumerate() {
        let lead = 16.0 * phi.cos().powi(4) / 9.0 - 1.0;
        results.push(
            CheckResult::compare(
                format!("helix.annulus-edge-slope-{i}"),
                format!("Annulus: m·(E/A ÷ periodic − 1) at φ = {phi:.4}"),
                "free long edges: deviation (16cos⁴φ/9 − 1)/m to leading order in r0/r",
                lead,
                annulus_slope[i],
                (x_edge * x_edge).max(1e-12),
                ToleranceKind::Absolute,
            )
            .with_note(format!(
                "measured m·deviation at r0/r = {x_edge:.4} (mean over m; exactly (u₀ − u₆₀ − u₁₂₀)/Σu); \
                 the tolerance is the (r0/r)² of the next order"
            )),
        );
    }
    results
}

/// Step 5: for a bending interaction other than the angular springs, drop
/// the SI's claims (they are about the angular springs) and compare with
/// the interaction's own derived limit.
pub(super) fn restrict_to_interaction(bending: LatticeBending, results: &mut Vec<CheckResult>) {
    if bending != LatticeBending::Angular {
        // the SI's eq. EL is a claim about the angular springs; another
        // interaction is compared with its own derived limit
        results.retain(|r| {
            !matches!(
                r.id.as_str(),
                "helix.EL-si-area" | "helix.EL-true-area-si" | "helix.splay-si"
            )
        });
        let [mu, _] = bending.entry().continuum_limit;
        for r in results
            .iter_mut()
            .filter(|r| matches!(r.id.as_str(), "helix.EL-true-area" | "helix.splay"))
        {
            r.claim = format!(
                "the {} interaction's derived continuum limit: μ = {mu:.6}kθ",
                bending.name()
            );
        }
    }
}

/// Step 6: the chart series — energy over `r0/r` at a few angles, the
/// spread, the worst error, `c₂(φ)`, the free edges over `1/m`.
pub(super) fn series(patch: &Periodic, free: &FreeEdges) -> Vec<Series> {
    let Periodic {
        angles,
        curv,
        energy,
        leading,
        spread,
        error_worst,
        ..
    } = patch;
    let c2_law = patch.c2_law;
    let law = |x: f64| c2_law * x * x;
    let FreeEdges {
        edge_angles, edges, ..
    } = free;
    let mut series = Vec::new();
    for (i, &phi) in angles.iter().enumerate() {
        if i % (angles.len() / 4).max(1) == 0 {
            series.push(Series::new(
                format!("helix.energy-{i}"),
                format!("φ = {phi:.4}"),
                "r0/r",
                "E_B / (kθ N (9/16)(r0/r)²)",
                curv.clone(),
                energy[i]
                    .iter()
                    .zip(curv)
                    .map(|(e, x)| e / law(*x))
                    .collect(),
            ));
        }
    }
    series.push(Series::new(
        "helix.isotropy-spread",
        "(max − min)/mean over φ",
        "r0/r",
        "spread",
        curv.clone(),
        spread.clone(),
    ));
    series.push(Series::new(
        "helix.error-worst",
        "|error| worst φ",
        "r0/r",
        "relative error",
        curv.clone(),
        error_worst.clone(),
    ));
    series.push(Series::new(
        "helix.leading-vs-phi",
        "c₂(φ) / (9/16)",
        "φ (rad)",
        "c₂ / (9/16)",
        angles.clone(),
        leading.iter().map(|c| c / c2_law).collect(),
    ));
    for (i, &phi) in edge_angles.iter().enumerate() {
        for kind in ["annulus", "strip"] {
            let pts: Vec<&EdgeCase> = edges
                .iter()
                .filter(|c| c.mesh == kind && c.angle == phi)
                .collect();
            series.push(Series::new(
                format!("helix.edges-{kind}-{i}"),
                format!("{kind}, φ = {phi:.4}"),
                "1/m",
                "E/A ÷ periodic − 1",
                pts.iter().map(|c| 1.0 / c.rows as f64).collect(),
                pts.iter().map(|c| c.deviation).collect(),
            ));
        }
    }
    series
}

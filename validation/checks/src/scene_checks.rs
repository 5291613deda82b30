//! Checks on the built-in scenes' runs: what a correct model and minimiser
//! must satisfy on every shape they produce.
//!
//! Lives here: [`scene_checks`], one list per run, ids
//! `scenes.<scene>.<check>`:
//!
//! * `converged` (scenes with a minimiser) — the gradient of the scene's own
//!   energy, *re-evaluated* at the returned positions, is at most the
//!   gradient tolerance. Fails for a minimiser that reports convergence at
//!   another point than the one it returns.
//! * `lattice-lines` (lattice meshes of the strip family) — the straight
//!   triplets: their number against the closed form (annulus and Möbius
//!   band `N_l(3m − 1)`: each of the `m + 1` closed rows carries `N_l`
//!   along-row triplets, each point of the `m − 1` interior rows two more),
//!   and every triplet's unwrapped reference straight with
//!   both arms `r0`. Fails for a generator that drops or mis-unwraps a
//!   stencil (e.g. across the Möbius seam).
//! * `gaussian-weight` (strip-family meshes; the scene's continuum model
//!   where it has vertex bending with `K` at interior vertices)
//!   — the weight the Gaussian term was built with, `E_K / Σ_interior (2π
//!   − Σθ)`, the angle defects from discrete Gauss–Bonnet (`2πχ −
//!   Σ_boundary (π − Σθ)`, exact for any positions), against the declared
//!   `μ̄`. That is all Gauss–Bonnet can detect: a Gaussian term with the
//!   wrong sign or modulus (it replaced five `gauss-bonnet` rows, issue 25:
//!   the same identity per moduli set). Skipped where the interior `∫K`
//!   vanishes (a cylinder): the weight is not measurable there.
//! * `cylinder-closed-form` (continuum scenes evaluated on a cylinder of
//!   radius `r`) — `Ψ_b = 2μH²/k_l = μ/(2r²k_l)` with the declared `μ`, to
//!   the vertex discretisation's `O((r0/r)²)` (tolerance `(r0/r)²`).
//!   Fails for a wrong modulus or area normalisation.

use std::f64::consts::PI;

use latcon::mesh::{LatticeKind, LatticeMesh};
use latcon_fem::GaussianBoundary;

use crate::CheckResult;
use latcon_scene::run::RunOutcome;
use latcon_scene::{ModelKind, StartShape};

/// The checks of one run.
pub fn scene_checks(o: &RunOutcome) -> Vec<CheckResult> {
    let name = &o.scene.name;
    let id = |c: &str| format!("scenes.{name}.{c}");
    let mut out = Vec::new();
    if o.scene.minimiser.method.is_some() {
        let mut g = vec![0.0; o.x.len()];
        o.model.energy().value_gradient(&o.x, &mut g);
        let norm = g.iter().map(|v| v * v).sum::<f64>().sqrt();
        out.push(
            CheckResult::at_most(
                id("converged"),
                "|∇E| re-evaluated at the returned positions",
                "the minimiser's own stopping test: ‖∇E‖₂ ≤ gradient_tolerance at the state it returns",
                o.scene.minimiser.gradient_tolerance,
                norm,
            )
            .with_note(format!(
                "the minimiser reported |∇E| = {:.3e} ({})",
                o.minimiser.as_ref().map_or(f64::NAN, |r| r.gradient_norm),
                o.minimiser.as_ref().map_or("no run", |r| r.stop.as_str())
            )),
        );
    }
    let lm = &o.mesh.lattice;
    if o.scene.model.kind == ModelKind::Lattice {
        if let Some(expected) = closed_form_triplets(lm) {
            let good = straight_triplets(lm);
            out.push(
                CheckResult::compare(
                    id("lattice-lines"),
                    "Straight triplets with straight unit-arm references",
                    "closed form for a periodic strip or Möbius band: N_l(3m − 1)",
                    expected as f64,
                    good as f64,
                    0.0,
                    crate::ToleranceKind::Absolute,
                )
                .with_note(format!("{} triplets in the mesh", lm.triplets.len())),
            );
        }
    }
    let euler = lm.mesh.euler_characteristic() as f64;
    // the scene's own continuum model where it has the vertex Gaussian
    // term at interior vertices (the weight is the model's, not the
    // shape's: a cross-evaluation on a lattice scene, or another moduli
    // set, would measure the same built weight again — their deviations
    // agreed under every mutant)
    let own = o.final_energies.continuum.as_ref();
    let own_interior = o.scene.model.gaussian_boundary == GaussianBoundary::Interior;
    let evaluated = own.filter(|c| c.bending == "vertex" && own_interior);
    if let (Some(_), Some(c)) = (lm.grid, evaluated) {
        let turning = boundary_turning(lm, &o.x);
        // Σ_interior (2π − Σθ) by discrete Gauss–Bonnet, from the boundary
        let angle_defects = 2.0 * PI * euler - turning;
        let declared = o
            .model
            .continuum_record()
            .map(|r| r.moduli.moduli.saddle_splay)
            .filter(|m| *m != 0.0);
        // skipped where the interior ∫K vanishes (a cylinder): the weight
        // is then not measurable from this shape
        if let Some(mu_bar) = declared.filter(|_| angle_defects.abs() >= 1e-6 * 2.0 * PI) {
            out.push(
                CheckResult::compare(
                    id("gaussian-weight"),
                    format!(
                        "Weight of the built Gaussian term, E_K / Σ_interior angle defects (the scene's model, {} moduli)",
                        c.moduli
                    ),
                    "the declared μ̄: E_K = μ̄ Σ_interior (2π − Σθ), the angle defects from discrete Gauss–Bonnet, 2πχ − Σ_boundary (π − Σθ)",
                    mu_bar,
                    c.split.bending_k / angle_defects,
                    1e-9,
                    crate::ToleranceKind::Relative,
                )
                .with_note(format!(
                    "χ = {euler}; E_K = {:.6e}, boundary turning {turning:.6e}; what Gauss–Bonnet can detect: a Gaussian term built with another weight than the declared μ̄ (the angle-defect sum itself is 2πχ − turning for any positions)",
                    c.split.bending_k
                )),
            );
        }
    }
    if let (Some(c), StartShape::Cylinder, None) =
        (own, o.scene.start.shape, o.scene.minimiser.method)
    {
        let radius = o.scene.start.radius.unwrap_or(f64::NAN);
        let mu = declared_splay(o);
        let r0 = lm.spacing;
        let expected = mu / (2.0 * radius * radius * o.model.lattice.spring_stiffness);
        out.push(
            CheckResult::compare(
                id("cylinder-closed-form"),
                "Continuum Ψ_b on the cylinder",
                "2μH²/k_l with H = 1/(2r), K = 0 and the declared μ: μ/(2r²k_l)",
                expected,
                c.psi_b,
                (r0 / radius).powi(2),
                crate::ToleranceKind::Relative,
            )
            .with_note(format!(
                "r = {radius}, r0 = {r0:.4}: tolerance (r0/r)², the vertex discretisation's order"
            )),
        );
    }
    out
}

fn declared_splay(o: &RunOutcome) -> f64 {
    o.model
        .continuum_record()
        .map_or(f64::NAN, |r| r.moduli.moduli.splay)
}

/// `Σ_boundary (π − Σθ)` at positions `x`.
fn boundary_turning(lm: &LatticeMesh, x: &[f64]) -> f64 {
    match latcon_fem::fields::vertex_curvatures(&lm.mesh, x, GaussianBoundary::Interior) {
        Ok(c) => c
            .angle_defect
            .iter()
            .zip(&c.boundary)
            .filter(|(_, &b)| b)
            .map(|(d, _)| d)
            .sum(),
        Err(_) => f64::NAN,
    }
}

/// The number of straight triplets a strip-family lattice has.
fn closed_form_triplets(lm: &LatticeMesh) -> Option<usize> {
    match lm.kind {
        LatticeKind::Annulus { rows, per_row } | LatticeKind::Mobius { rows, per_row } => {
            Some(per_row * (3 * rows - 1))
        }
        _ => None,
    }
}

/// Triplets whose unwrapped reference is straight with both arms `r0`.
fn straight_triplets(lm: &LatticeMesh) -> usize {
    let r0 = lm.spacing;
    lm.rest
        .triplet_reference
        .iter()
        .filter(|[a, c, b]| {
            let u = [a[0] - c[0], a[1] - c[1]];
            let v = [b[0] - c[0], b[1] - c[1]];
            let len = |w: [f64; 2]| (w[0] * w[0] + w[1] * w[1]).sqrt();
            let tol = 1e-9 * r0;
            (len(u) - r0).abs() < tol
                && (len(v) - r0).abs() < tol
                && len([u[0] + v[0], u[1] + v[1]]) < tol
        })
        .count()
}

#[cfg(test)]
mod tests {
    use super::*;
    use latcon::mesh::{annulus, mobius, strip};

    #[test]
    fn triplet_closed_forms_match_the_generators() {
        // the closed form is derived from the lattice lines, not read from
        // the generator: it must agree with what the generator builds
        for (m, n) in [(2usize, 5usize), (4, 9), (8, 27)] {
            let st = strip(m, n, 1.0).unwrap();
            assert_eq!(closed_form_triplets(&st), None);
            assert_eq!(straight_triplets(&st), st.triplets.len());
            let an = annulus(m, n, 1.0).unwrap();
            assert_eq!(closed_form_triplets(&an), Some(an.triplets.len()));
            let mo = mobius(m, n, 0.5).unwrap();
            assert_eq!(closed_form_triplets(&mo), Some(mo.triplets.len()));
            assert_eq!(straight_triplets(&mo), mo.triplets.len());
        }
    }

    #[test]
    fn a_bent_or_dropped_triplet_is_counted_out() {
        let mut mo = mobius(4, 9, 1.0).unwrap();
        let want = closed_form_triplets(&mo).unwrap();
        mo.rest.triplet_reference[3][2][1] += 0.1;
        assert_eq!(straight_triplets(&mo), want - 1);
        mo.rest.triplet_reference.pop();
        assert_eq!(straight_triplets(&mo), want - 2);
    }
}

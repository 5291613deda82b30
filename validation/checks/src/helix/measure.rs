//! The helix check's measurements: the periodic patch's bending energy
//! over the lattice angles and `r0/r` (leading coefficients, spreads,
//! errors against the leading-order law), and the free edges of annuli and
//! strips at the middle curvature.

use std::f64::consts::PI;

use latcon::embed::{embed, flatten, Cylinder};
use latcon::mesh::{annulus, periodic_patch, strip, LatticeMesh, LineDirection};
use latcon::SQRT3;

use latcon_lattice::{LatticeBending, LatticeModel, LatticeTerms};
use latcon_scene::mutant::perturbed;

use super::{EdgeCase, FreeEdges, HelixParams, Periodic};
use crate::fit::{leading_coefficients, least_squares};
use crate::probe::{bending_sum, triplet_energy, LocalMap};
use crate::{geometric, log_log_slope, spread, MIN_ANGLES};

fn direction_index(d: LineDirection) -> usize {
    match d {
        LineDirection::D0 => 0,
        LineDirection::D60 => 1,
        LineDirection::D120 => 2,
    }
}

/// Energy `½(θ−π)²` of one triplet of each direction (a homogeneous map
/// gives every triplet of a direction the same value).
pub(super) fn per_direction(mesh: &LatticeMesh, map: &LocalMap) -> [f64; 3] {
    let mut u = [f64::NAN; 3];
    for (t, d) in mesh.triplet_direction.iter().enumerate() {
        let k = direction_index(*d);
        if u[k].is_nan() {
            u[k] = triplet_energy(&mesh.rest.triplet_reference[t], map);
        }
    }
    u
}

pub(super) fn counts(mesh: &LatticeMesh) -> [usize; 3] {
    let mut n = [0usize; 3];
    for d in &mesh.triplet_direction {
        n[direction_index(*d)] += 1;
    }
    n
}

/// Step 1: `E_B/(N kθ)` on the periodic patch at every lattice angle and
/// curvature, its leading coefficients, the spread over `φ` and the error
/// against the leading-order law.
pub(super) fn periodic_patch_energies(p: &HelixParams) -> Periodic {
    let r0 = p.spacing;
    let mesh = perturbed(
        p.mutant,
        periodic_patch(p.side, r0).expect("valid periodic patch"),
    );
    let n_points = mesh.n_vertices() as f64;
    let angles: Vec<f64> = (0..p.angles)
        .map(|i| i as f64 * PI / (3.0 * p.angles as f64))
        .collect();
    let curv = geometric(p.min_curvature, p.max_curvature, p.radii);

    // E_B/(N kθ) on the periodic patch
    let energy: Vec<Vec<f64>> = angles
        .iter()
        .map(|&phi| {
            curv.iter()
                .map(|&x| {
                    bending_sum(
                        &mesh,
                        p.bending,
                        &LocalMap::Cylinder {
                            radius: r0 / x,
                            angle: phi,
                        },
                    ) / n_points
                })
                .collect()
        })
        .collect();
    let leading: Vec<f64> = energy
        .iter()
        .map(|e| leading_coefficients(&curv, e, &[2, 4, 6]).coefficient(2))
        .collect();
    let c2_mean = leading.iter().sum::<f64>() / leading.len() as f64;
    // spread over φ at each radius (0 where there are too few angles to
    // take one: the isotropy results then say so and compare nothing)
    let spread: Vec<f64> = (0..curv.len())
        .map(|j| spread(&energy.iter().map(|e| e[j]).collect::<Vec<_>>()).unwrap_or(0.0))
        .collect();
    let enough_angles = angles.len() >= MIN_ANGLES;
    let spread_order = if enough_angles {
        log_log_slope(&curv, &spread)
    } else {
        f64::NAN
    };
    // E_B/(N kθ) to leading order: μ/(2r²) per area, √3r0²/2 per point,
    // μ/kθ from the interaction's derived limit (9/16 for angular springs)
    let c2_law = p.bending.entry().continuum_limit[0] * SQRT3 / 4.0;
    let law = |x: f64| c2_law * x * x;
    let error_phi0: Vec<f64> = curv
        .iter()
        .enumerate()
        .map(|(j, &x)| energy[0][j] / law(x) - 1.0)
        .collect();
    let error_worst: Vec<f64> = curv
        .iter()
        .enumerate()
        .map(|(j, &x)| {
            energy
                .iter()
                .map(|e| (e[j] / law(x) - 1.0).abs())
                .fold(0.0, f64::max)
        })
        .collect();
    let convergence_order_phi0 = log_log_slope(&curv, &error_phi0);
    let convergence_order_worst = log_log_slope(&curv, &error_worst);

    Periodic {
        mesh,
        angles,
        curv,
        energy,
        leading,
        c2_mean,
        spread,
        enough_angles,
        spread_order,
        c2_law,
        error_phi0,
        error_worst,
        convergence_order_phi0,
        convergence_order_worst,
    }
}

/// Step 2: annuli and strips of `m = 2, 4, …` rows at the middle curvature
/// (angular springs only: the closed form counts their triplets), against
/// the periodic patch `mesh`.
pub(super) fn free_edges(p: &HelixParams, mesh: &LatticeMesh) -> FreeEdges {
    let r0 = p.spacing;
    let kt = p.k_theta;
    // free edges at the middle curvature
    let x_edge = (p.min_curvature * p.max_curvature).sqrt();
    let r_edge = r0 / x_edge;
    // (not π/2: there the along-axis lines carry no energy and the slope is
    // −1 whatever the lines' stiffnesses; near it, e.g. 3π/8, a 1 % change
    // of one direction moves the slope by less than the tolerance)
    let edge_angles = if p.bending == LatticeBending::Angular {
        vec![0.0, PI / 4.0]
    } else {
        // the free-edge closed form counts triplets: the angular springs'
        Vec::new()
    };
    let rows: Vec<usize> = std::iter::successors(Some(2usize), |m| Some(m * 2))
        .take_while(|&m| m <= p.max_rows)
        .collect();
    let model = LatticeModel::new(1.0, kt);
    let mut edges = Vec::new();
    let mut strip_slope = Vec::new();
    let mut annulus_slope = Vec::new();
    for &phi in &edge_angles {
        let map = LocalMap::Cylinder {
            radius: r_edge,
            angle: phi,
        };
        let u = per_direction(mesh, &map);
        let periodic = kt * bending_sum(mesh, p.bending, &map) / mesh.reference_area();
        for &m in &rows {
            let ann = perturbed(p.mutant, annulus(m, p.per_row, r0).expect("valid annulus"));
            let n = counts(&ann);
            let density = kt * bending_sum(&ann, p.bending, &map) / ann.reference_area();
            let closed: f64 =
                (0..3).map(|k| n[k] as f64 * u[k]).sum::<f64>() * kt / ann.reference_area();
            edges.push(EdgeCase {
                mesh: "annulus".into(),
                rows: m,
                per_row: p.per_row,
                angle: phi,
                curvature: x_edge,
                density,
                deviation: density / periodic - 1.0,
                closed_form_deviation: closed / periodic - 1.0,
            });
            let st = perturbed(p.mutant, strip(m, p.per_row, r0).expect("valid strip"));
            let n = counts(&st);
            let cyl = Cylinder::new(r_edge, phi).expect("valid cylinder");
            let x = flatten(&embed(&st, &cyl));
            let e = model.energy(&st, LatticeTerms::BendingOnly).value(&x);
            let density = e / st.reference_area();
            let closed: f64 =
                (0..3).map(|k| n[k] as f64 * u[k]).sum::<f64>() * kt / st.reference_area();
            edges.push(EdgeCase {
                mesh: "strip".into(),
                rows: m,
                per_row: p.per_row,
                angle: phi,
                curvature: x_edge,
                density,
                deviation: density / periodic - 1.0,
                closed_form_deviation: closed / periodic - 1.0,
            });
        }
        // m · deviation of the annuli (exactly constant in m: see the
        // closed-form check), averaged over m
        let ann: Vec<f64> = edges
            .iter()
            .filter(|c| c.mesh == "annulus" && c.angle == phi)
            .map(|c| c.rows as f64 * c.deviation)
            .collect();
        annulus_slope.push(ann.iter().sum::<f64>() / ann.len() as f64);
        let pts: Vec<&EdgeCase> = edges
            .iter()
            .filter(|c| c.mesh == "strip" && c.angle == phi)
            .collect();
        let a: Vec<Vec<f64>> = pts
            .iter()
            .map(|c| {
                let im = 1.0 / c.rows as f64;
                vec![im, im * im, 1.0]
            })
            .collect();
        let b: Vec<f64> = pts.iter().map(|c| c.deviation).collect();
        // max_rows ≥ 8 (scene validation): at least three widths
        strip_slope.push(least_squares(&a, &b)[0]);
    }

    FreeEdges {
        x_edge,
        edge_angles,
        edges,
        strip_slope,
        annulus_slope,
    }
}

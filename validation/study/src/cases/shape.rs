//! Shape quantities from a case's final positions: the paper's centreline
//! counts, principal axes and flatness, and [`ShapeData`] ([`shape_data`]).

use latcon::mesh::LatticeMesh;
use latcon_fem::{ModuliSet, StretchingLaw};

use super::{
    bending_parts, Centreline, PaperCounts, ShapeData, SWITCH_TORSION_FRACTION, SWITCH_WINDOW,
};
use latcon_scene::run::model::EnergyReport;

use crate::StudyError;

/// The centreline counts in the paper's convention (see [`PaperCounts`]).
pub fn paper_counts(c: &Centreline) -> PaperCounts {
    let n_edges = c.torsion.len();
    let max_abs = c.torsion.iter().fold(0.0f64, |m, t| m.max(t.abs()));
    let max_pos = c.torsion.iter().fold(0.0f64, |m, &t| m.max(t));
    let max_neg = c.torsion.iter().fold(0.0f64, |m, &t| m.max(-t));
    let dominant = if max_pos >= max_neg { 1.0 } else { -1.0 };
    let torsion_peaks = c
        .torsion_peaks
        .iter()
        .filter(|&&e| e < n_edges && c.torsion[e] * dominant > 0.0)
        .count();
    // edge index distance on the loop
    let dist = |a: usize, b: usize| {
        let d = a.abs_diff(b);
        if n_edges == 0 {
            d
        } else {
            d.min(n_edges - d % n_edges)
        }
    };
    let mut switching = 0;
    let mut touching = 0;
    for &i in &c.curvature_zeros {
        let near_sign_change = c.torsion_zeros.iter().any(|&e| dist(e, i) <= SWITCH_WINDOW);
        let vanishes = n_edges > 0
            && (0..=2 * SWITCH_WINDOW).any(|d| {
                let e = (i + n_edges * 2 + d - SWITCH_WINDOW) % n_edges;
                c.torsion[e].abs() <= SWITCH_TORSION_FRACTION * max_abs
            });
        if near_sign_change || vanishes {
            switching += 1;
            if !near_sign_change {
                touching += 1;
            }
        }
    }
    PaperCounts {
        curvature_zeros: c.curvature_zeros.len(),
        curvature_peaks: c.curvature_peaks.len(),
        torsion_zeros: c.torsion_zeros.len() + touching,
        torsion_peaks,
        switching_points: switching,
    }
}

/// Principal axes of a point set: centroid and the axes sorted by
/// decreasing variance (rows of the returned matrix).
pub fn principal_axes(points: &[[f64; 3]]) -> ([f64; 3], [[f64; 3]; 3]) {
    let n = points.len().max(1) as f64;
    let mut c = [0.0; 3];
    for p in points {
        for d in 0..3 {
            c[d] += p[d] / n;
        }
    }
    let mut cov = nalgebra::Matrix3::<f64>::zeros();
    for p in points {
        let v = nalgebra::Vector3::new(p[0] - c[0], p[1] - c[1], p[2] - c[2]);
        cov += v * v.transpose() / n;
    }
    let eig = nalgebra::SymmetricEigen::new(cov);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    let mut axes = [[0.0; 3]; 3];
    for (r, &o) in order.iter().enumerate() {
        for (d, axis) in axes[r].iter_mut().enumerate() {
            *axis = eig.eigenvectors[(d, o)];
        }
    }
    (c, axes)
}

/// `points` in the principal-axes frame (`x'` largest variance, `z'`
/// smallest).
pub fn to_principal_frame(points: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let (c, axes) = principal_axes(points);
    points
        .iter()
        .map(|p| {
            let v = [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
            let dot = |a: &[f64; 3]| a[0] * v[0] + a[1] * v[1] + a[2] * v[2];
            [dot(&axes[0]), dot(&axes[1]), dot(&axes[2])]
        })
        .collect()
}

/// Flatness, hole and winding of a shape (see [`ShapeData`]).
pub fn flatness(points: &[[f64; 3]], centreline: &[usize]) -> (f64, f64, i32) {
    let q = to_principal_frame(points);
    let r_in = |p: &[f64; 3]| (p[0] * p[0] + p[1] * p[1]).sqrt();
    let r_max = q.iter().map(r_in).fold(0.0f64, f64::max);
    let r_min = q.iter().map(r_in).fold(f64::INFINITY, f64::min);
    let z_max = q.iter().map(|p| p[2].abs()).fold(0.0f64, f64::max);
    let mut turn = 0.0;
    for (i, &v) in centreline.iter().enumerate() {
        let w = centreline[(i + 1) % centreline.len()];
        let (p, r) = (q[v], q[w]);
        let d = r[1].atan2(r[0]) - p[1].atan2(p[0]);
        turn += (d + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
            - std::f64::consts::PI;
    }
    let winding = (turn / (2.0 * std::f64::consts::PI)).round() as i32;
    if r_max > 0.0 {
        (z_max / r_max, r_min / r_max, winding)
    } else {
        (f64::NAN, f64::NAN, 0)
    }
}

/// [`ShapeData`] of positions `x` on `mesh`, with the run's own records of
/// the same positions (`energies`: the final energies; `centreline_length`:
/// the recorded centreline's polyline length).
pub fn shape_data(
    mesh: &LatticeMesh,
    x: &[f64],
    energies: &EnergyReport,
    centreline_length: f64,
) -> Result<ShapeData, StudyError> {
    let points: Vec<[f64; 3]> = x.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
    if points.len() != mesh.n_vertices() {
        return Err(StudyError::StatePoints {
            points: points.len(),
            vertices: mesh.n_vertices(),
        });
    }
    let grid = mesh.grid.ok_or(StudyError::NotAStrip)?;
    let (flat, hole, winding) = flatness(&points, &grid.centreline());
    let cross = |set: ModuliSet, law: StretchingLaw| {
        energies
            .cross_of(set, law)
            .ok_or(StudyError::NoCrossEvaluation {
                set: set.name(),
                law,
            })
    };
    let si = cross(ModuliSet::Si, StretchingLaw::Area)?;
    let exact = cross(ModuliSet::LatticeExact, StretchingLaw::Area)?;
    let stvk = cross(ModuliSet::LatticeExact, StretchingLaw::StVenantKirchhoff)?;
    Ok(ShapeData {
        flatness: flat,
        hole,
        winding,
        bending_si: bending_parts(si),
        bending_exact: bending_parts(exact),
        psi_s_area: exact.psi_s,
        psi_s_stvk: stvk.psi_s,
        centreline_length,
    })
}

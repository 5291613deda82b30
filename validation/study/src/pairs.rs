//! Pairs of equilibria on the same mesh: lattice vs continuum (same `a, k,
//! m`, start) and Sadowsky-type vs twisted-annulus start (same model).
//!
//! Lives here: shape distances invariant under the band's relabelling
//! symmetries ([`curve_distance`] for centrelines, [`mesh_distance`] for
//! whole bands), and the pair tables [`model_pairs`], [`start_pairs`].
//!
//! Why relabelling: a Möbius band has a near-zero mode in which material
//! rolls through the band (docs/, "A soft mode"): two minimisers may stop
//! at the same *shape* with the material shifted along it. The lattice is
//! invariant under the glide `(i, j) → (i + s, j)` (through the seam
//! `(N_l + i, j) ≡ (i, m − j)`) and the reflection `x → −x` of the strip,
//! so a distance between two states is the minimum over those relabellings
//! (all `2N_l` shifts, both directions) of the RMS point distance after the
//! optimal **proper** rigid motion (Kabsch; a mirror image is not aligned —
//! its distance is reported separately, `mirror_rms`). Units: the width
//! `w = 1`. The search ranks relabellings by the centreline alone
//! (`O(N_l²)`) and evaluates the whole mesh for the best few (the
//! centreline row is fixed by the flip `j → m − j`, so each candidate is
//! tried with and without it).

use latcon::measure::kabsch_align;
use latcon::mesh::StripGrid;
use serde::{Deserialize, Serialize};

use super::cases::{read_points, CaseRow};
use crate::sweep::grid::SweepModel;
use latcon_scene::StartShape;

/// A distance after the best relabelling and rigid motion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Distance {
    /// RMS point distance (units of `w`).
    pub rms: f64,
    /// Largest point distance.
    pub max: f64,
    /// The relabelling: shift and whether the direction was reversed.
    pub shift: usize,
    pub reversed: bool,
}

/// RMS distance between two closed curves after the best cyclic shift,
/// direction and proper rigid motion. `b` may be finer: its point count
/// must be a multiple `q` of `a`'s, and every `q`-th point is used.
pub fn curve_distance(a: &[[f64; 3]], b: &[[f64; 3]]) -> Option<Distance> {
    let (na, nb) = (a.len(), b.len());
    if na < 3 || nb % na != 0 {
        return None;
    }
    let q = nb / na;
    let mut best: Option<Distance> = None;
    let mut sample = vec![[0.0; 3]; na];
    for reversed in [false, true] {
        for shift in 0..nb {
            for (i, p) in sample.iter_mut().enumerate() {
                let step = (q * i) % nb;
                let j = if reversed {
                    (shift + nb - step) % nb
                } else {
                    (shift + step) % nb
                };
                *p = b[j];
            }
            if let Ok(al) = kabsch_align(a, &sample) {
                if best.is_none_or(|d| al.rms < d.rms) {
                    best = Some(Distance {
                        rms: al.rms,
                        max: al.max,
                        shift,
                        reversed,
                    });
                }
            }
        }
    }
    best
}

/// The vertex relabelling of a Möbius lattice by glide shift `s` and
/// optional reversal `x → −x`: `out[v(i, j)]` is the vertex that takes
/// the place of `(i, j)`.
pub fn glide_permutation(grid: &StripGrid, shift: usize, reversed: bool) -> Vec<usize> {
    let (n, m) = (grid.per_row as i64, grid.rows);
    let mut out = vec![0; grid.per_row * (m + 1)];
    for j in 0..=m {
        for i in 0..grid.per_row {
            let c = if reversed {
                -(i as i64) - (j % 2) as i64
            } else {
                i as i64
            } + shift as i64;
            let wraps = c.div_euclid(n);
            let col = c.rem_euclid(n) as usize;
            let row = if wraps.rem_euclid(2) == 1 { m - j } else { j };
            out[grid.vertex(i, j)] = grid.vertex(col, row);
        }
    }
    out
}

/// Distance between two states of the same Möbius mesh, minimised over the
/// lattice's relabellings (module docs); `mirror` aligns the mirror image
/// of `b` instead.
pub fn mesh_distance(
    grid: &StripGrid,
    a: &[[f64; 3]],
    b: &[[f64; 3]],
    mirror: bool,
) -> Option<Distance> {
    let nv = grid.per_row * (grid.rows + 1);
    if a.len() != nv || b.len() != nv {
        return None;
    }
    let b: Vec<[f64; 3]> = if mirror {
        b.iter().map(|p| [-p[0], p[1], p[2]]).collect()
    } else {
        b.to_vec()
    };
    let centre: Vec<usize> = grid.centreline();
    let ca: Vec<[f64; 3]> = centre.iter().map(|&v| a[v]).collect();
    let mut ranked: Vec<(f64, usize, bool)> = Vec::new();
    for reversed in [false, true] {
        for shift in 0..grid.per_row {
            let perm = glide_permutation(grid, shift, reversed);
            let cb: Vec<[f64; 3]> = centre.iter().map(|&v| b[perm[v]]).collect();
            if let Ok(al) = kabsch_align(&ca, &cb) {
                ranked.push((al.rms, shift, reversed));
            }
        }
    }
    ranked.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut best: Option<Distance> = None;
    for &(_, shift, reversed) in ranked.iter().take(3) {
        for s in [shift, shift + grid.per_row] {
            let perm = glide_permutation(grid, s, reversed);
            let pb: Vec<[f64; 3]> = perm.iter().map(|&v| b[v]).collect();
            if let Ok(al) = kabsch_align(a, &pb) {
                if best.is_none_or(|d| al.rms < d.rms) {
                    best = Some(Distance {
                        rms: al.rms,
                        max: al.max,
                        shift: s,
                        reversed,
                    });
                }
            }
        }
    }
    best
}

/// Distances between two rows' final shapes (same mesh): proper, mirror.
pub fn row_distance(a: &CaseRow, b: &CaseRow) -> (Option<Distance>, Option<Distance>) {
    if a.mesh.is_none() || a.mesh != b.mesh {
        return (None, None);
    }
    let (Some(pa), Some(pb)) = (read_points(a), read_points(b)) else {
        return (None, None);
    };
    let Ok(mesh) = a.lattice_mesh() else {
        return (None, None);
    };
    let Some(grid) = mesh.grid else {
        return (None, None);
    };
    (
        mesh_distance(&grid, &pa, &pb, false),
        mesh_distance(&grid, &pa, &pb, true),
    )
}

/// A lattice equilibrium and a continuum one on the same mesh and start.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelPair {
    pub continuum_model: SweepModel,
    pub start: StartShape,
    pub m: usize,
    pub a_pi: u32,
    pub k: f64,
    pub lattice_id: String,
    pub continuum_id: String,
    pub both_usable: bool,
    /// Lattice `Ψ_b` of the lattice equilibrium.
    pub lattice_psi_b: f64,
    /// Continuum `Ψ_b` of the continuum equilibrium.
    pub continuum_psi_b: f64,
    /// Lattice `Ψ` of each equilibrium.
    pub lattice_psi: f64,
    pub lattice_psi_of_continuum_shape: f64,
    /// Proper and mirror shape distances (units of `w`).
    pub rms: Option<f64>,
    pub mirror_rms: Option<f64>,
    pub max: Option<f64>,
}

fn key(r: &CaseRow) -> (StartShape, usize, u32, u64) {
    (r.start, r.m, r.a_pi, r.k.to_bits())
}

/// Lattice (Newton) vs every continuum model, where both exist.
pub fn model_pairs(lattice: &[&CaseRow], continuum: &[&CaseRow]) -> Vec<ModelPair> {
    use rayon::prelude::*;
    let mut todo = Vec::new();
    for c in continuum {
        if let Some(l) = lattice.iter().find(|l| key(l) == key(c)) {
            todo.push((*l, *c));
        }
    }
    todo.par_iter()
        .map(|(l, c)| {
            let both = l.usable() && c.usable();
            let (d, md) = if both {
                row_distance(l, c)
            } else {
                (None, None)
            };
            ModelPair {
                continuum_model: c.model,
                start: c.start,
                m: c.m,
                a_pi: c.a_pi,
                k: c.k,
                lattice_id: l.id.clone(),
                continuum_id: c.id.clone(),
                both_usable: both,
                lattice_psi_b: l.lattice.map_or(f64::NAN, |e| e.psi_b),
                continuum_psi_b: c.continuum.map_or(f64::NAN, |e| e.psi_b),
                lattice_psi: l.psi().unwrap_or(f64::NAN),
                lattice_psi_of_continuum_shape: c.psi().unwrap_or(f64::NAN),
                rms: d.map(|d| d.rms),
                mirror_rms: md.map(|d| d.rms),
                max: d.map(|d| d.max),
            }
        })
        .collect()
}

/// The two starts' equilibria of one model on one mesh.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StartPair {
    pub model: SweepModel,
    pub m: usize,
    pub a_pi: u32,
    pub k: f64,
    pub sadowsky_id: String,
    pub twisted_id: String,
    pub both_usable: bool,
    /// The minimised model's `Ψ` (lattice `Ψ`, or the continuum's own).
    pub psi_sadowsky: f64,
    pub psi_twisted: f64,
    /// `(Ψ_twisted − Ψ_sadowsky)/Ψ_sadowsky`.
    pub relative_difference: f64,
    pub rms: Option<f64>,
    pub mirror_rms: Option<f64>,
    pub sadowsky_self_intersecting: bool,
    pub twisted_self_intersecting: bool,
}

/// The minimised energy `Ψ` of a row (continuum model: its own).
pub fn own_psi(r: &CaseRow) -> f64 {
    match r.continuum {
        Some(c) => c.psi,
        None => r.psi().unwrap_or(f64::NAN),
    }
}

/// Sadowsky-type vs twisted-annulus start, for every model and mesh that
/// has both.
pub fn start_pairs(rows: &[&CaseRow]) -> Vec<StartPair> {
    use rayon::prelude::*;
    let mut todo = Vec::new();
    for s in rows.iter().filter(|r| r.start == StartShape::Sadowsky) {
        if let Some(t) = rows.iter().find(|t| {
            t.start == StartShape::TwistedAnnulus
                && t.model == s.model
                && t.method == s.method
                && (t.m, t.a_pi, t.k.to_bits()) == (s.m, s.a_pi, s.k.to_bits())
        }) {
            todo.push((*s, *t));
        }
    }
    todo.par_iter()
        .map(|(s, t)| {
            let both = s.usable() && t.usable();
            let (d, md) = if both {
                row_distance(s, t)
            } else {
                (None, None)
            };
            let (ps, pt) = (own_psi(s), own_psi(t));
            StartPair {
                model: s.model,
                m: s.m,
                a_pi: s.a_pi,
                k: s.k,
                sadowsky_id: s.id.clone(),
                twisted_id: t.id.clone(),
                both_usable: both,
                psi_sadowsky: ps,
                psi_twisted: pt,
                relative_difference: (pt - ps) / ps,
                rms: d.map(|d| d.rms),
                mirror_rms: md.map(|d| d.rms),
                sadowsky_self_intersecting: s.self_intersections > 0,
                twisted_self_intersecting: t.self_intersections > 0,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn helix_loop(n: usize, phase: f64) -> Vec<[f64; 3]> {
        (0..n)
            .map(|i| {
                let t = 2.0 * std::f64::consts::PI * i as f64 / n as f64 + phase;
                [
                    t.cos() * (2.0 + 0.3 * (3.0 * t).cos()),
                    t.sin(),
                    0.4 * (2.0 * t).sin(),
                ]
            })
            .collect()
    }

    fn rotate(p: &[[f64; 3]]) -> Vec<[f64; 3]> {
        let (c, s) = (0.6f64, 0.8f64);
        p.iter()
            .map(|q| {
                [
                    c * q[0] - s * q[1] + 1.0,
                    s * q[0] + c * q[1] - 2.0,
                    q[2] + 0.5,
                ]
            })
            .collect()
    }

    #[test]
    fn curve_distance_finds_shift_direction_and_subsampling() {
        let a = helix_loop(20, 0.0);
        // the same curve, rotated, twice as fine, starting elsewhere, reversed
        let mut b = rotate(&helix_loop(40, 0.0));
        b.rotate_left(7);
        b.reverse();
        let d = curve_distance(&a, &b).unwrap();
        assert!(d.rms < 1e-12, "{d:?}");
        assert!(d.reversed);
        // a different curve is far
        let c: Vec<[f64; 3]> = helix_loop(40, 0.0)
            .iter()
            .map(|p| [p[0], p[1], 3.0 * p[2]])
            .collect();
        assert!(curve_distance(&a, &c).unwrap().rms > 0.1);
        // counts that do not divide
        assert!(curve_distance(&a, &helix_loop(30, 0.0)).is_none());
    }

    #[test]
    fn mesh_distance_sees_through_glide_relabelling_but_not_mirrors() {
        let mesh = latcon::mesh::mobius(4, 11, 1.0 / (2.0 * 3f64.sqrt() / 2.0)).unwrap();
        let grid = mesh.grid.unwrap();
        // a generic (chiral) embedding: a twisted, lumpy band
        let x: Vec<[f64; 3]> = mesh
            .reference
            .iter()
            .map(|p| {
                let t = 2.0 * std::f64::consts::PI * p[0] / grid.length;
                let (r, y) = (2.0 + p[1] * (t / 2.0).cos(), p[1] * (t / 2.0).sin());
                [
                    r * t.cos() + 0.1 * (3.0 * t).sin(),
                    r * t.sin(),
                    y + 0.2 * t.cos(),
                ]
            })
            .collect();
        // every glide permutation is a permutation
        for (s, rev) in [(0, false), (3, false), (13, true), (21, true)] {
            let mut p = glide_permutation(&grid, s, rev);
            p.sort();
            assert_eq!(p, (0..x.len()).collect::<Vec<_>>());
        }
        // relabel by a glide through the seam, move rigidly: distance 0
        let perm = glide_permutation(&grid, 14, false);
        let mut y = vec![[0.0; 3]; x.len()];
        for (v, &w) in perm.iter().enumerate() {
            y[w] = x[v];
        }
        let y = rotate(&y);
        let d = mesh_distance(&grid, &x, &y, false).unwrap();
        assert!(d.rms < 1e-9, "{d:?}");
        // and by a reversed glide (the lattice's reflection symmetry)
        let perm = glide_permutation(&grid, 13, true);
        let mut y = vec![[0.0; 3]; x.len()];
        for (v, &w) in perm.iter().enumerate() {
            y[w] = x[v];
        }
        let d = mesh_distance(&grid, &x, &rotate(&y), false).unwrap();
        assert!(d.rms < 1e-9, "{d:?}");
        // the mirror image is not a rigid motion away
        let mirrored: Vec<[f64; 3]> = x.iter().map(|p| [p[0], -p[1], p[2]]).collect();
        let d = mesh_distance(&grid, &x, &mirrored, false).unwrap();
        assert!(d.rms > 1e-2, "{d:?}");
        let d = mesh_distance(&grid, &x, &mirrored, true).unwrap();
        assert!(d.rms < 1e-9, "{d:?}");
    }
}

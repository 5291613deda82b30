//! Strip-family generators: plain strip, annulus (periodic strip), Möbius band.
//!
//! Lives here: the offset-row lattice of docs/design.md §3 and its three
//! identifications. Rows `j = 0..=m` at `y_j = (j − m/2)(√3/2) r0`, `N_l`
//! points a row at `x = (i + (j mod 2)/2) r0`. Möbius: column `N_l` of row `j`
//! is column 0 of row `m − j` (needs even `m`).
//!
//! Each triangle and edge is kept once per orbit of the identification: the
//! copy whose centroid (midpoint), in the unwrapped strip, has `0 ≤ x < L`.
//! (Building from "forward" neighbours double-counts seam edges on a Möbius
//! band, because the glide flips up and down.)

use super::lattice_mesh::{rest_state, LatticeKind, LatticeMesh, LineDirection, StripGrid};
use super::topology::TriMesh;

/// How the two short ends of the strip are identified.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StripIdentification {
    None,
    Periodic,
    Mobius,
}

/// Errors from the strip generators.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum StripError {
    #[error("rows (m) = {0} must be at least 1")]
    TooFewRows(usize),
    #[error("a Möbius band needs an even number of rows m (got m = {0}): rows j and m − j must have the same offset parity")]
    OddMobiusRows(usize),
    #[error("points per row (N_l) = {0} is too small: need at least {1}")]
    TooFewColumns(usize, usize),
    #[error("lattice spacing r0 = {0} must be finite and > 0")]
    BadSpacing(f64),
    #[error("aspect ratio a = {0} must be finite and > 0")]
    BadAspectRatio(f64),
}

/// Strip parameters derived from an aspect ratio (docs/design.md §3).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct StripSize {
    /// Row gaps `m`.
    pub rows: usize,
    /// Points a row `N_l = round(a √3 m / 2)`.
    pub per_row: usize,
    /// Spacing `r0 = w / (m √3/2)`.
    pub spacing: f64,
    /// Requested aspect ratio.
    pub requested_aspect_ratio: f64,
    /// Realised aspect ratio `2 N_l / (√3 m)`.
    pub aspect_ratio: f64,
}

impl StripSize {
    /// Chooses `N_l = round(a√3m/2)` for width `w`; the lattice stays
    /// equilateral, so the realised `a` differs slightly from the request.
    pub fn from_aspect_ratio(
        aspect_ratio: f64,
        rows: usize,
        width: f64,
    ) -> Result<Self, StripError> {
        if !(aspect_ratio.is_finite() && aspect_ratio > 0.0) {
            return Err(StripError::BadAspectRatio(aspect_ratio));
        }
        if rows == 0 {
            return Err(StripError::TooFewRows(rows));
        }
        let s3 = 3f64.sqrt();
        let per_row = (aspect_ratio * s3 * rows as f64 / 2.0).round() as usize;
        let spacing = width / (rows as f64 * s3 / 2.0);
        Ok(Self {
            rows,
            per_row,
            spacing,
            requested_aspect_ratio: aspect_ratio,
            aspect_ratio: 2.0 * per_row as f64 / (s3 * rows as f64),
        })
    }

    /// Relative error of the realised aspect ratio.
    pub fn aspect_ratio_error(&self) -> f64 {
        (self.aspect_ratio - self.requested_aspect_ratio) / self.requested_aspect_ratio
    }
}

/// Plain strip with free ends.
pub fn strip(rows: usize, per_row: usize, spacing: f64) -> Result<LatticeMesh, StripError> {
    offset_lattice(rows, per_row, spacing, StripIdentification::None)
}

/// Periodic strip (annulus): orientable, χ = 0, two boundary loops.
pub fn annulus(rows: usize, per_row: usize, spacing: f64) -> Result<LatticeMesh, StripError> {
    offset_lattice(rows, per_row, spacing, StripIdentification::Periodic)
}

/// Möbius band: non-orientable, χ = 0, one boundary loop. `rows` must be even.
pub fn mobius(rows: usize, per_row: usize, spacing: f64) -> Result<LatticeMesh, StripError> {
    offset_lattice(rows, per_row, spacing, StripIdentification::Mobius)
}

struct Layout {
    m: i64,
    n: i64,
    r0: f64,
    ident: StripIdentification,
}

impl Layout {
    fn offset(j: i64) -> f64 {
        0.5 * (j.rem_euclid(2) as f64)
    }
    /// Unwrapped flat position of lattice site (i, j).
    fn pos(&self, i: i64, j: i64) -> [f64; 2] {
        let s3 = 3f64.sqrt();
        [
            (i as f64 + Self::offset(j)) * self.r0,
            (j as f64 - self.m as f64 / 2.0) * s3 / 2.0 * self.r0,
        ]
    }
    /// Vertex index of unwrapped site (i, j), if it exists.
    fn canon(&self, i: i64, j: i64) -> Option<usize> {
        if j < 0 || j > self.m {
            return None;
        }
        let (i2, j2) = match self.ident {
            StripIdentification::None => {
                if i < 0 || i >= self.n {
                    return None;
                }
                (i, j)
            }
            StripIdentification::Periodic => (i.rem_euclid(self.n), j),
            StripIdentification::Mobius => {
                let q = i.div_euclid(self.n);
                let j2 = if q.rem_euclid(2) == 1 { self.m - j } else { j };
                (i.rem_euclid(self.n), j2)
            }
        };
        Some((j2 * self.n + i2) as usize)
    }
    fn ne(i: i64, j: i64) -> (i64, i64) {
        if j.rem_euclid(2) == 0 {
            (i, j + 1)
        } else {
            (i + 1, j + 1)
        }
    }
    fn nw(i: i64, j: i64) -> (i64, i64) {
        if j.rem_euclid(2) == 0 {
            (i - 1, j + 1)
        } else {
            (i, j + 1)
        }
    }
    fn se(i: i64, j: i64) -> (i64, i64) {
        if j.rem_euclid(2) == 0 {
            (i, j - 1)
        } else {
            (i + 1, j - 1)
        }
    }
    fn sw(i: i64, j: i64) -> (i64, i64) {
        if j.rem_euclid(2) == 0 {
            (i - 1, j - 1)
        } else {
            (i, j - 1)
        }
    }
}

fn offset_lattice(
    rows: usize,
    per_row: usize,
    spacing: f64,
    ident: StripIdentification,
) -> Result<LatticeMesh, StripError> {
    if rows == 0 {
        return Err(StripError::TooFewRows(rows));
    }
    if ident == StripIdentification::Mobius && rows % 2 == 1 {
        return Err(StripError::OddMobiusRows(rows));
    }
    let min_cols = if ident == StripIdentification::None {
        2
    } else {
        3
    };
    if per_row < min_cols {
        return Err(StripError::TooFewColumns(per_row, min_cols));
    }
    if !(spacing.is_finite() && spacing > 0.0) {
        return Err(StripError::BadSpacing(spacing));
    }
    let lay = Layout {
        m: rows as i64,
        n: per_row as i64,
        r0: spacing,
        ident,
    };
    let periodic = ident != StripIdentification::None;
    let length = per_row as f64 * spacing;
    let n_vertices = (rows + 1) * per_row;
    let reference: Vec<[f64; 2]> = (0..=lay.m)
        .flat_map(|j| (0..lay.n).map(move |i| (i, j)))
        .map(|(i, j)| lay.pos(i, j))
        .collect();

    // Triangles, one representative per orbit.
    let mut faces = Vec::new();
    let mut face_reference = Vec::new();
    let lo = if periodic { -2 } else { 0 };
    let hi = if periodic { lay.n + 2 } else { lay.n };
    for j in 0..lay.m {
        for i in lo..hi {
            let base = (i, j);
            let ne = Layout::ne(i, j);
            let nw = Layout::nw(i, j);
            let up = [base, (i + 1, j), ne];
            let down = [base, ne, nw];
            for tri in [up, down] {
                let ids: Option<Vec<usize>> = tri.iter().map(|&(a, b)| lay.canon(a, b)).collect();
                let Some(ids) = ids else { continue };
                let p: Vec<[f64; 2]> = tri.iter().map(|&(a, b)| lay.pos(a, b)).collect();
                let cx = (p[0][0] + p[1][0] + p[2][0]) / 3.0;
                if periodic && !(cx >= -1e-9 * spacing && cx < length - 1e-9 * spacing) {
                    continue;
                }
                faces.push([ids[0], ids[1], ids[2]]);
                face_reference.push([p[0], p[1], p[2]]);
            }
        }
    }

    // Lattice lines centred at each vertex.
    let mut triplets = Vec::new();
    let mut triplet_reference = Vec::new();
    let mut triplet_direction = Vec::new();
    for j in 0..=lay.m {
        for i in 0..lay.n {
            let lines = [
                ((i - 1, j), (i + 1, j), LineDirection::D0),
                (Layout::sw(i, j), Layout::ne(i, j), LineDirection::D60),
                (Layout::se(i, j), Layout::nw(i, j), LineDirection::D120),
            ];
            for (a, b, dir) in lines {
                let (Some(ia), Some(ib)) = (lay.canon(a.0, a.1), lay.canon(b.0, b.1)) else {
                    continue;
                };
                let ic = lay.canon(i, j).unwrap();
                triplets.push([ia, ic, ib]);
                triplet_reference.push([lay.pos(a.0, a.1), lay.pos(i, j), lay.pos(b.0, b.1)]);
                triplet_direction.push(dir);
            }
        }
    }

    // grown by doubling: up to twice their size, kept for the whole run
    // (issue 10 item 3: 0.25 KB/vertex of slack at 4.5·10⁴ points)
    faces.shrink_to_fit();
    face_reference.shrink_to_fit();
    triplet_reference.shrink_to_fit();
    triplets.shrink_to_fit();
    triplet_direction.shrink_to_fit();
    let mesh = TriMesh::new(n_vertices, faces).expect("strip generator produced an invalid mesh");
    let rest = rest_state(&mesh, face_reference, triplet_reference);
    let kind = match ident {
        StripIdentification::None => LatticeKind::Strip { rows, per_row },
        StripIdentification::Periodic => LatticeKind::Annulus { rows, per_row },
        StripIdentification::Mobius => LatticeKind::Mobius { rows, per_row },
    };
    let s3 = 3f64.sqrt();
    Ok(LatticeMesh {
        kind,
        mesh,
        spacing,
        reference,
        reference_3d: None,
        rest,
        triplets,
        triplet_direction,
        grid: Some(StripGrid {
            rows,
            per_row,
            length: if periodic {
                length
            } else {
                (per_row - 1) as f64 * spacing
            },
            width: rows as f64 * s3 / 2.0 * spacing,
        }),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::lattice_mesh::canonical_triplet;
    use std::collections::BTreeSet;

    fn triplet_set(t: &[[usize; 3]]) -> BTreeSet<[usize; 3]> {
        t.iter().map(|&x| canonical_triplet(x)).collect()
    }

    #[test]
    fn mobius_counts_match_closed_forms() {
        for &(m, n) in &[(2usize, 5usize), (4, 7), (8, 27), (16, 109)] {
            let lm = mobius(m, n, 1.0).unwrap();
            let v = n * (m + 1);
            let f = 2 * n * m;
            assert_eq!(lm.mesh.n_vertices(), v);
            assert_eq!(lm.mesh.n_faces(), f, "faces m={m} n={n}");
            assert_eq!(lm.mesh.n_edges(), v + f, "edges m={m} n={n}");
            assert_eq!(lm.mesh.euler_characteristic(), 0);
            assert_eq!(lm.mesh.boundary_edges().len(), 2 * n);
            let loops = lm.mesh.boundary_loops();
            assert_eq!(loops.len(), 1);
            assert_eq!(loops[0].len(), 2 * n);
            assert!(!lm.mesh.is_orientable());
            assert_eq!(lm.triplets.len(), 3 * n * (m - 1) + 2 * n);
            // every edge at rest length r0, every face equilateral
            for &l in &lm.rest.edge_lengths {
                assert!((l - 1.0).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn annulus_counts_and_orientability() {
        let (m, n) = (4, 9);
        let lm = annulus(m, n, 0.5).unwrap();
        assert_eq!(lm.mesh.n_vertices(), n * (m + 1));
        assert_eq!(lm.mesh.n_faces(), 2 * n * m);
        assert_eq!(lm.mesh.euler_characteristic(), 0);
        let loops = lm.mesh.boundary_loops();
        assert_eq!(loops.len(), 2);
        assert!(loops.iter().all(|l| l.len() == n));
        assert!(lm.mesh.is_orientable());
        assert_eq!(lm.triplets.len(), 3 * n * (m - 1) + 2 * n);
        // odd rows are fine for an annulus
        assert!(annulus(3, 9, 1.0).is_ok());
    }

    #[test]
    fn plain_strip_counts() {
        let (m, n) = (4usize, 10usize);
        let lm = strip(m, n, 1.0).unwrap();
        assert_eq!(lm.mesh.n_vertices(), n * (m + 1));
        // each band between two offset rows of n points is a zigzag of 2n - 2 triangles
        assert_eq!(lm.mesh.n_faces(), m * (2 * n - 2));
        // χ = 1 for a disk
        assert_eq!(lm.mesh.euler_characteristic(), 1);
        assert_eq!(lm.mesh.boundary_loops().len(), 1);
        assert!(lm.mesh.is_orientable());
        // E-W lines: n - 2 a row; each interior row has n - 1 lines in each
        // diagonal direction (the half-offset loses one end per direction)
        let ew = (m + 1) * (n - 2);
        let diag = (m - 1) * 2 * (n - 1);
        assert_eq!(lm.triplets.len(), ew + diag);
    }

    #[test]
    fn odd_rows_rejected_for_mobius() {
        assert_eq!(
            mobius(7, 20, 1.0).unwrap_err(),
            StripError::OddMobiusRows(7)
        );
        assert!(mobius(8, 2, 1.0).is_err());
    }

    #[test]
    fn topological_rule_reproduces_triplets() {
        for lm in [
            mobius(4, 11, 1.0).unwrap(),
            mobius(8, 22, 0.3).unwrap(),
            annulus(5, 9, 1.0).unwrap(),
            strip(6, 12, 1.0).unwrap(),
        ] {
            assert_eq!(
                triplet_set(&lm.topological_triplets()),
                triplet_set(&lm.triplets),
                "{:?}",
                lm.kind
            );
        }
    }

    #[test]
    fn interior_vertices_have_three_triplets_boundary_one() {
        let lm = mobius(6, 15, 1.0).unwrap();
        let mut count = vec![0usize; lm.n_vertices()];
        for t in &lm.triplets {
            count[t[1]] += 1;
        }
        for (v, &c) in count.iter().enumerate() {
            let expect = if lm.mesh.is_boundary_vertex(v) { 1 } else { 3 };
            assert_eq!(c, expect, "vertex {v}");
        }
    }

    #[test]
    fn seam_triplets_are_straight_in_reference() {
        let lm = mobius(4, 9, 1.0).unwrap();
        for r in &lm.rest.triplet_reference {
            let u = [r[0][0] - r[1][0], r[0][1] - r[1][1]];
            let v = [r[2][0] - r[1][0], r[2][1] - r[1][1]];
            assert!((u[0] + v[0]).abs() < 1e-12 && (u[1] + v[1]).abs() < 1e-12);
            assert!(((u[0] * u[0] + u[1] * u[1]).sqrt() - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn aspect_ratio_rounding() {
        let s = StripSize::from_aspect_ratio(4.0 * std::f64::consts::PI, 16, 1.0).unwrap();
        assert_eq!(s.per_row, 174);
        assert!(s.aspect_ratio_error().abs() < 1e-2);
        let lm = mobius(s.rows, s.per_row, s.spacing).unwrap();
        assert_eq!(lm.n_vertices(), 2958);
        let g = lm.grid.unwrap();
        assert!((g.width - 1.0).abs() < 1e-14);
        assert!((g.aspect_ratio() - s.aspect_ratio).abs() < 1e-12);
    }
}

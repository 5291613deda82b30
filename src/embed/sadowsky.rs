//! The smoothed triangular (Sadowsky-type) developable Möbius band: the
//! stress-free start shape of every Möbius minimisation (docs/design.md §4).
//!
//! Lives here: [`SadowskyBand`], its bend zones ([`BendZone`]), the
//! [`Region`] query and the zone-ordering [`SadowskyMargins`]. The
//! construction is the one of `reference/sadowsky.md` (NumPy reference
//! `reference/sadowsky.py`): the flat-folded triangular Möbius band (a strip
//! folded three times along creases at ±60° to its axis) with each sharp
//! crease replaced by a half-cylinder. It is of the kind the paper attributes
//! to Sadowsky (1930), but it is **not** Sadowsky's own figure.
//!
//! Strip coordinates `P = (s, t)`, `s ∈ [0, L]`, `t ∈ [−w/2, w/2]` — the
//! lattice reference coordinates `(x, y)` of a Möbius strip mesh. The map is
//! an isometry (`JᵀJ = I`), C¹, and closes as a Möbius band:
//! `X(L, t) = X(0, −t)`, `∂X/∂s(L, t) = ∂X/∂s(0, −t)`,
//! `∂X/∂t(L, t) = −∂X/∂t(0, −t)`. On a lattice, springs in the flat pieces sit
//! exactly at rest; a spring inside a bend zone is a chord of a helix and is
//! shorter by about `(h cos ψ / r_k)²/24` relative (`ψ` its angle to `ν_k`).

use super::{EmbedError, Embedding};
use crate::mesh::{LatticeKind, LatticeMesh};
use crate::SQRT3;
use nalgebra::{Matrix3, Matrix3x2, Vector2, Vector3};
use std::f64::consts::PI;

/// Default `ρ = r / r_max` (`sadowsky.md`).
pub const DEFAULT_RHO: f64 = 0.5;

/// Generators `γ_k` (crease directions): +60°, −60°, +60°.
const GAMMA: [[f64; 2]; 3] = [[0.5, SQRT3 / 2.0], [0.5, -SQRT3 / 2.0], [0.5, SQRT3 / 2.0]];
/// Forward normals `ν_k ⟂ γ_k`.
const NU: [[f64; 2]; 3] = [[SQRT3 / 2.0, -0.5], [SQRT3 / 2.0, 0.5], [SQRT3 / 2.0, -0.5]];
/// Sides `σ_k` (which way the zone bends relative to the layer normal).
const SIDE: [f64; 3] = [-1.0, 1.0, 1.0];
/// `r_k / r`.
const RADIUS_FACTOR: [f64; 3] = [1.0, 1.0, 2.0];

/// One bend zone: a half-cylinder (180° wrap) of radius `r_k` joining flat
/// piece `k` to flat piece `k + 1`.
///
/// In strip coordinates the zone is the slanted band `0 ≤ d ≤ π r_k`,
/// `d = (P − P_k)·ν_k`, `q = (P − P_k)·γ_k`, `P_k = (entry, 0)`; there
/// `X = X_k + q g + r_k sin(d/r_k) m + σ_k r_k (1 − cos(d/r_k)) n`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BendZone {
    /// Zone entry `s_k` on the centreline (length).
    pub entry: f64,
    /// Bend radius `r_k` (`r, r, 2r`).
    pub radius: f64,
    /// Side `σ_k ∈ {−1, +1}`.
    pub side: f64,
    /// Generator direction `γ_k` in the strip (unit).
    pub generator: [f64; 2],
    /// Forward normal `ν_k` in the strip (unit, `⟂ γ_k`).
    pub normal: [f64; 2],
    /// `X_k`: image of `P_k` (length).
    pub origin: [f64; 3],
    /// `g = M_k γ_k`: cylinder axis direction in ℝ³.
    pub axis: [f64; 3],
    /// `m = M_k ν_k`: direction of travel entering the zone.
    pub forward: [f64; 3],
    /// `n`: unit normal of flat piece `k`, `(M_k e₁) × (M_k e₂)`.
    pub layer_normal: [f64; 3],
}

impl BendZone {
    /// Zone-local coordinates `(d, q)` of strip point `p`.
    pub fn local(&self, p: [f64; 2]) -> (f64, f64) {
        let (ds, dt) = (p[0] - self.entry, p[1]);
        (
            ds * self.normal[0] + dt * self.normal[1],
            ds * self.generator[0] + dt * self.generator[1],
        )
    }

    /// Extent `π r_k` of the zone across its generators (length).
    pub fn extent(&self) -> f64 {
        PI * self.radius
    }
}

/// Where a strip point lies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Region {
    /// Flat piece `0..=3`: 0 and 3 are the two halves of piece A (which holds
    /// the seam `s = 0 ≡ L`, at height `+2r`), 1 is B (height 0), 2 is C
    /// (height `−2r`).
    Flat(usize),
    /// Bend zone `0..=2` (A→B, B→C, C→A); boundaries belong to the zone.
    Zone(usize),
}

/// Straight-edge margins of the flat pieces (all `> 0` iff the zones do not
/// overlap inside the strip), as in `sadowsky.py::check`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SadowskyMargins {
    /// `s_0 − w/(2√3)`: piece A before zone 0.
    pub seam_start: f64,
    /// `s_1 − s_0 − 2πr/√3 − w/√3`: piece B.
    pub gap_ab: f64,
    /// `s_2 − s_1 − 2πr/√3 − w/√3`: piece C.
    pub gap_bc: f64,
    /// `L − s_2 − 4πr/√3 − w/(2√3)`: piece A after zone 2.
    pub seam_end: f64,
    /// Height mismatch of the closure `(b_3 + L e_x − b_0)·e_z` (not imposed;
    /// zero by symmetry).
    pub z_closure: f64,
}

/// The smoothed triangular (Sadowsky-type) developable Möbius band of
/// `reference/sadowsky.md`.
///
/// Three horizontal flat pieces A, B, C at heights `+2r, 0, −2r` (A split by
/// the seam into pieces 0 and 3), joined by half-cylinders of radius `r`
/// (A→B, B→C) and `2r` (C→A, wrapping round the free edge of B). Flat piece
/// `j` is `X = M_j P + b_j`, `M_0 = [e_x, e_y]`, `b_0 = (0, 0, 2r)`; crossing
/// zone `k`: `M_{k+1} = g γ_kᵀ − m ν_kᵀ`,
/// `b_{k+1} = X_k + 2σ_k r_k n + π r_k m − M_{k+1} P_k`. The zone entries
/// `(s_0, s_1, s_2)` solve the affine 3×3 system "plan closure
/// `b_3 + L e_x = b_0` (x, y)" + "seam in the middle of A,
/// `s_0 = L − s_2 − π r_2/ν_{2,x}`".
///
/// Jacobian: `M_j` on flat piece `j`, `g γ_kᵀ + (cos(d/r_k) m +
/// σ_k sin(d/r_k) n) ν_kᵀ` in zone `k`; so `JᵀJ = I` exactly.
///
/// Parameters: length `L` and width `w` (lengths), aspect ratio
/// `a = L/w > √3`; bend radius `0 < r < r_max = (a − √3) w/(3√3π)` (default
/// `r = r_max/2`). Domain: `t ∈ [−w/2, w/2]`, `s` in `[0, L]` or a little
/// beyond (points with `s < 0` are on piece 0's affine extension, `s > L`
/// on piece 3's, so unwrapped seam stencils embed consistently).
///
/// At small `a` the band is tight: at `a = π` the default `r ≈ 0.043 w` is
/// below a typical lattice spacing and the layers are only `2r` apart
/// (`sadowsky.md`, "What to expect").
#[derive(Debug, Clone, PartialEq)]
pub struct SadowskyBand {
    length: f64,
    width: f64,
    r: f64,
    r_max: f64,
    zones: [BendZone; 3],
    /// `(M_j, b_j)` of the four flat pieces.
    pieces: [Affine; 4],
}

/// Affine isometry `(M, b)` of a flat piece: `X = M P + b`.
type Affine = (Matrix3x2<f64>, Vector3<f64>);

/// Affine maps and zones built for given zone entries (no checks).
fn build(r: f64, entries: [f64; 3]) -> ([Affine; 4], [BendZone; 3]) {
    let mut pieces = [(Matrix3x2::zeros(), Vector3::zeros()); 4];
    pieces[0] = (
        Matrix3x2::new(1.0, 0.0, 0.0, 1.0, 0.0, 0.0),
        Vector3::new(0.0, 0.0, 2.0 * r),
    );
    let mut zones = [BendZone {
        entry: 0.0,
        radius: 0.0,
        side: 0.0,
        generator: [0.0; 2],
        normal: [0.0; 2],
        origin: [0.0; 3],
        axis: [0.0; 3],
        forward: [0.0; 3],
        layer_normal: [0.0; 3],
    }; 3];
    for k in 0..3 {
        let (mk, bk) = pieces[k];
        let gam = Vector2::from(GAMMA[k]);
        let nu = Vector2::from(NU[k]);
        let pk = Vector2::new(entries[k], 0.0);
        let g = mk * gam;
        let m = mk * nu;
        let n = mk.column(0).cross(&mk.column(1));
        let xk = mk * pk + bk;
        let rk = RADIUS_FACTOR[k] * r;
        let sg = SIDE[k];
        let mn = g * gam.transpose() - m * nu.transpose();
        let bn = xk + 2.0 * sg * rk * n + PI * rk * m - mn * pk;
        pieces[k + 1] = (mn, bn);
        zones[k] = BendZone {
            entry: entries[k],
            radius: rk,
            side: sg,
            generator: GAMMA[k],
            normal: NU[k],
            origin: xk.into(),
            axis: g.into(),
            forward: m.into(),
            layer_normal: n.into(),
        };
    }
    (pieces, zones)
}

/// Residual of the closure system at zone entries `entries`: (plan closure
/// x, plan closure y, seam-in-the-middle), and the height mismatch.
fn residual(length: f64, r: f64, entries: [f64; 3]) -> (Vector3<f64>, f64) {
    let (pieces, _) = build(r, entries);
    let clo = pieces[3].1 + Vector3::new(length, 0.0, 0.0) - pieces[0].1;
    let zone2 = PI * RADIUS_FACTOR[2] * r / NU[2][0];
    let seam = entries[0] - (length - entries[2] - zone2);
    (Vector3::new(clo.x, clo.y, seam), clo.z)
}

/// Solves the affine closure system for the zone entries exactly: residual
/// at `x0` and `x0 + e_i` give the matrix, one 3×3 solve gives the root.
fn solve_entries(length: f64, r: f64) -> Result<[f64; 3], EmbedError> {
    let x0 = [length / 6.0, length / 2.0, 5.0 * length / 6.0];
    let (f0, _) = residual(length, r, x0);
    let mut a = Matrix3::zeros();
    for i in 0..3 {
        let mut xi = x0;
        xi[i] += 1.0;
        a.set_column(i, &(residual(length, r, xi).0 - f0));
    }
    let step = a.lu().solve(&f0).ok_or(EmbedError::SingularClosure)?;
    Ok([x0[0] - step[0], x0[1] - step[1], x0[2] - step[2]])
}

impl SadowskyBand {
    /// Band for a strip of length `length` and width `width` (lengths) with
    /// bend radius `r` (length, `0 < r < r_max`).
    ///
    /// Errors: [`EmbedError::BadLength`] for non-positive or non-finite
    /// `L`, `w`; [`EmbedError::AspectRatioTooSmall`] for `L/w ≤ √3`;
    /// [`EmbedError::RadiusOutOfRange`] for `r ∉ (0, r_max)`.
    pub fn new(length: f64, width: f64, r: f64) -> Result<Self, EmbedError> {
        let r_max = Self::max_radius(length, width)?;
        if !(r.is_finite() && r > 0.0 && r < r_max) {
            return Err(EmbedError::RadiusOutOfRange { r, r_max });
        }
        Self::unchecked(length, width, r, r_max)
    }

    /// Band with `r = ρ r_max`, `0 < ρ < 1` (same errors as [`Self::new`]).
    pub fn with_rho(length: f64, width: f64, rho: f64) -> Result<Self, EmbedError> {
        let r_max = Self::max_radius(length, width)?;
        Self::new(length, width, rho * r_max)
    }

    /// Band with the default radius `r = r_max/2`.
    pub fn with_default_radius(length: f64, width: f64) -> Result<Self, EmbedError> {
        Self::with_rho(length, width, DEFAULT_RHO)
    }

    /// Band for a Möbius lattice mesh (`L` = `grid.length`, `w` =
    /// `grid.width`) with `r = ρ r_max`. Errors: [`EmbedError::NotMobius`]
    /// for other kinds, else as [`Self::new`].
    pub fn for_mesh(mesh: &LatticeMesh, rho: f64) -> Result<Self, EmbedError> {
        match (mesh.kind, mesh.grid) {
            (LatticeKind::Mobius { .. }, Some(g)) => Self::with_rho(g.length, g.width, rho),
            _ => Err(EmbedError::NotMobius(mesh.kind.name())),
        }
    }

    /// `r_max = (a − √3) w/(3√3π)`, `a = L/w`: the radius at which the
    /// straight edges of pieces A and C shrink to zero (B keeps
    /// `(L − √3w)/3 − (2π/√3) r > 0` there). Errors as [`Self::new`].
    pub fn max_radius(length: f64, width: f64) -> Result<f64, EmbedError> {
        let length = EmbedError::check_length("strip length L", length)?;
        let width = EmbedError::check_length("strip width w", width)?;
        let a = length / width;
        if a <= SQRT3 {
            return Err(EmbedError::AspectRatioTooSmall { aspect_ratio: a });
        }
        Ok((length - SQRT3 * width) / (3.0 * SQRT3 * PI))
    }

    fn unchecked(length: f64, width: f64, r: f64, r_max: f64) -> Result<Self, EmbedError> {
        let entries = solve_entries(length, r)?;
        let (pieces, zones) = build(r, entries);
        Ok(Self {
            length,
            width,
            r,
            r_max,
            zones,
            pieces,
        })
    }

    /// Strip length `L`.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Strip width `w`.
    pub fn width(&self) -> f64 {
        self.width
    }

    /// Bend radius `r` (zones 0, 1; zone 2 has `2r`).
    pub fn radius(&self) -> f64 {
        self.r
    }

    /// Largest admissible radius `r_max`.
    pub fn r_max(&self) -> f64 {
        self.r_max
    }

    /// `ρ = r / r_max`.
    pub fn rho(&self) -> f64 {
        self.r / self.r_max
    }

    /// Zone entries `(s_0, s_1, s_2)`.
    pub fn entries(&self) -> [f64; 3] {
        [
            self.zones[0].entry,
            self.zones[1].entry,
            self.zones[2].entry,
        ]
    }

    /// The three bend zones.
    pub fn zones(&self) -> &[BendZone; 3] {
        &self.zones
    }

    /// Affine map `(M_j, b_j)` of flat piece `j ∈ 0..4`: `X = M_j P + b_j`
    /// (`M_j` row major 3×2).
    pub fn piece(&self, j: usize) -> ([[f64; 2]; 3], [f64; 3]) {
        let (m, b) = &self.pieces[j];
        (
            [
                [m[(0, 0)], m[(0, 1)]],
                [m[(1, 0)], m[(1, 1)]],
                [m[(2, 0)], m[(2, 1)]],
            ],
            [b.x, b.y, b.z],
        )
    }

    /// Region of strip point `p`: bend zone `k` if `0 ≤ d_k ≤ π r_k`, else
    /// flat piece "number of zones passed" (`d_k > π r_k`), as in
    /// `sadowsky.py::region`.
    pub fn region(&self, p: [f64; 2]) -> Region {
        let mut passed = 0;
        let mut zone = None;
        for (k, z) in self.zones.iter().enumerate() {
            let (d, _) = z.local(p);
            if d > z.extent() {
                passed += 1;
            }
            if (0.0..=z.extent()).contains(&d) {
                zone = Some(k);
            }
        }
        match zone {
            Some(k) => Region::Zone(k),
            None => Region::Flat(passed),
        }
    }

    /// Margins of the zone ordering (all `> 0` for `0 < r < r_max`).
    pub fn margins(&self) -> SadowskyMargins {
        let [s0, s1, s2] = self.entries();
        let (w, r) = (self.width, self.r);
        SadowskyMargins {
            seam_start: s0 - w / (2.0 * SQRT3),
            gap_ab: s1 - s0 - 2.0 * PI * r / SQRT3 - w / SQRT3,
            gap_bc: s2 - s1 - 2.0 * PI * r / SQRT3 - w / SQRT3,
            seam_end: self.length - s2 - 4.0 * PI * r / SQRT3 - w / (2.0 * SQRT3),
            z_closure: residual(self.length, r, self.entries()).1,
        }
    }

    fn piece_map(&self, j: usize, p: [f64; 2]) -> [f64; 3] {
        let (m, b) = &self.pieces[j];
        (m * Vector2::from(p) + b).into()
    }

    fn piece_jacobian(&self, j: usize) -> [[f64; 2]; 3] {
        self.piece(j).0
    }

    fn zone_map(&self, k: usize, p: [f64; 2]) -> [f64; 3] {
        let z = &self.zones[k];
        let (d, q) = z.local(p);
        // r(1 − cos θ) = 2r sin²(θ/2), without cancellation at small θ
        let h = (0.5 * d / z.radius).sin();
        let a = z.radius * (d / z.radius).sin();
        let b = z.side * 2.0 * z.radius * h * h;
        std::array::from_fn(|i| {
            z.origin[i] + q * z.axis[i] + a * z.forward[i] + b * z.layer_normal[i]
        })
    }

    fn zone_jacobian(&self, k: usize, p: [f64; 2]) -> [[f64; 2]; 3] {
        let z = &self.zones[k];
        let (d, _) = z.local(p);
        let (s, c) = (d / z.radius).sin_cos();
        std::array::from_fn(|i| {
            let t = c * z.forward[i] + z.side * s * z.layer_normal[i];
            std::array::from_fn(|col| z.axis[i] * z.generator[col] + t * z.normal[col])
        })
    }
}

impl Embedding for SadowskyBand {
    fn map(&self, p: [f64; 2]) -> [f64; 3] {
        match self.region(p) {
            Region::Flat(j) => self.piece_map(j, p),
            Region::Zone(k) => self.zone_map(k, p),
        }
    }

    fn jacobian(&self, p: [f64; 2]) -> [[f64; 2]; 3] {
        match self.region(p) {
            Region::Flat(j) => self.piece_jacobian(j),
            Region::Zone(k) => self.zone_jacobian(k, p),
        }
    }
}

#[cfg(test)]
mod tests;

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
mod tests {
    use super::*;
    use crate::embed::embed;
    use crate::embed::test_util::{dist, fd_jacobian, isometry_defect, max_abs3, max_diff};
    use crate::mesh::{annulus, mobius, StripSize};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use std::collections::BTreeMap;

    const ASPECTS: [f64; 4] = [PI, 2.0 * PI, 4.0 * PI, 8.0 * PI];

    fn band(a: f64) -> SadowskyBand {
        SadowskyBand::with_default_radius(a, 1.0).unwrap()
    }

    fn col(j: &[[f64; 2]; 3], c: usize) -> [f64; 3] {
        [j[0][c], j[1][c], j[2][c]]
    }

    fn mobius_band(a: f64, m: usize) -> (LatticeMesh, SadowskyBand) {
        let s = StripSize::from_aspect_ratio(a, m, 1.0).unwrap();
        let lm = mobius(s.rows, s.per_row, s.spacing).unwrap();
        let b = SadowskyBand::for_mesh(&lm, DEFAULT_RHO).unwrap();
        (lm, b)
    }

    #[test]
    fn zone_entries_match_reference_values() {
        // sadowsky.md, w = 1, default r
        let cases = [
            (PI, [0.40614, 1.45333, 2.42222]),
            (8.0 * PI, [2.23873, 10.61631, 17.69386]),
        ];
        for (a, expect) in cases {
            let s = band(a).entries();
            for k in 0..3 {
                assert!((s[k] - expect[k]).abs() < 1e-5, "a={a}: {s:?}");
            }
        }
        // full precision from sadowsky.py (NumPy), a = 4π, w = 1, ρ = 0.5
        let s = band(4.0 * PI).entries();
        let py = [1.1915351184940022, 5.3803253232803945, 8.967208872133996];
        for k in 0..3 {
            assert!((s[k] - py[k]).abs() < 1e-12, "{s:?}");
        }
        // entries scale with the strip
        let s2 = SadowskyBand::with_default_radius(8.0 * PI * 2.5, 2.5)
            .unwrap()
            .entries();
        let s1 = band(8.0 * PI).entries();
        for k in 0..3 {
            assert!((s2[k] - 2.5 * s1[k]).abs() < 1e-12);
        }
    }

    #[test]
    fn agrees_with_numpy_reference() {
        // (s, t, sadowsky.py region code, X) from reference/sadowsky.py,
        // w = 1, ρ = 0.5: one point per flat piece / zone
        type Sample = (f64, f64, i32, [f64; 3]);
        let cases: [(f64, &[Sample]); 2] = [
            (
                PI,
                &[
                    (0.05, 0.3, 0, [0.05, 0.3, 0.08634679433527812]),
                    (
                        0.5001064114979498,
                        -0.1,
                        10,
                        [
                            0.39000555161203315,
                            -0.03643323890685677,
                            0.00020934022324238521,
                        ],
                    ),
                    (
                        0.9297357306948546,
                        0.2,
                        1,
                        [0.4350044685560365, 0.48563322737236986, 0.0],
                    ),
                    (
                        1.5316423866276487,
                        0.35,
                        2,
                        [0.26395495115730516, 0.7318996821171089, -0.0863467943352781],
                    ),
                    (
                        1.9377793417242053,
                        -0.4,
                        2,
                        [-0.588632579229302, 0.755174761587831, -0.0863467943352781],
                    ),
                    (
                        2.516193633556651,
                        0.1,
                        12,
                        [
                            -0.4442327656336759,
                            0.0045963857456085295,
                            -0.08070726607628702,
                        ],
                    ),
                    (
                        3.0915926535897933,
                        -0.3,
                        3,
                        [
                            -0.05000000000000204,
                            0.29999999999999943,
                            0.08634679433527805,
                        ],
                    ),
                ],
            ),
            (
                8.0 * PI,
                &[
                    (0.05, 0.3, 0, [0.05, 0.3, 1.4334974224444037]),
                    (
                        3.7987786977672275,
                        -0.1,
                        10,
                        [3.1609793612235184, 0.26823361864247525, 0.4482856148459726],
                    ),
                    (
                        6.427522874476994,
                        0.2,
                        1,
                        [2.2676001831500745, 2.6017324856456288, 0.0],
                    ),
                    (
                        11.916351435993914,
                        0.35,
                        11,
                        [-0.3469102870407195, 6.824822011841784, -0.8900151687803572],
                    ),
                    (
                        14.155084105684518,
                        -0.4,
                        2,
                        [-2.1157956747243505, 5.51639809270266, -1.4334974224444035],
                    ),
                    (
                        19.253901160182277,
                        0.1,
                        12,
                        [-4.08375093114247, 0.9363951966935847, -0.8825187994967092],
                    ),
                    (
                        25.082741228718344,
                        -0.3,
                        3,
                        [
                            -0.050000000000018474,
                            0.3000000000000093,
                            1.4334974224444026,
                        ],
                    ),
                ],
            ),
        ];
        for (a, points) in cases {
            let b = band(a);
            for &(s, t, code, x) in points {
                let reg = match b.region([s, t]) {
                    Region::Flat(j) => j as i32,
                    Region::Zone(k) => 10 + k as i32,
                };
                assert_eq!(reg, code, "a={a} at ({s}, {t})");
                let err = max_abs3(b.map([s, t]), x);
                assert!(err < 1e-12, "a={a} at ({s}, {t}): {err:e}");
            }
        }
    }

    #[test]
    fn default_radius_values() {
        let doc = [0.043, 0.139, 0.332, 0.717];
        let py = [
            0.04317339716763906,
            0.13939844203257645,
            0.3318485317624516,
            0.7167487112222019,
        ];
        for (i, &a) in ASPECTS.iter().enumerate() {
            let b = band(a);
            let r_max = (a - SQRT3) / (3.0 * SQRT3 * PI);
            assert!((b.r_max() - r_max).abs() < 1e-15);
            assert!((b.radius() - 0.5 * r_max).abs() < 1e-15);
            assert!((b.rho() - 0.5).abs() < 1e-15);
            assert!(
                (b.radius() - doc[i]).abs() < 5e-4,
                "a={a}: r={}",
                b.radius()
            );
            assert!((b.radius() - py[i]).abs() < 1e-14);
            let rk: Vec<f64> = b.zones().iter().map(|z| z.radius).collect();
            assert_eq!(rk, vec![b.radius(), b.radius(), 2.0 * b.radius()]);
        }
    }

    #[test]
    fn short_strips_and_bad_radii_rejected() {
        assert_eq!(
            SadowskyBand::with_default_radius(SQRT3, 1.0).unwrap_err(),
            EmbedError::AspectRatioTooSmall {
                aspect_ratio: SQRT3
            }
        );
        assert!(matches!(
            SadowskyBand::with_default_radius(1.5, 1.0),
            Err(EmbedError::AspectRatioTooSmall { .. })
        ));
        assert!(matches!(
            SadowskyBand::new(1.0, 2.0, 0.01),
            Err(EmbedError::AspectRatioTooSmall { .. })
        ));
        let r_max = SadowskyBand::max_radius(PI, 1.0).unwrap();
        for r in [0.0, -0.01, r_max, 1.0001 * r_max, f64::NAN, f64::INFINITY] {
            assert!(
                matches!(
                    SadowskyBand::new(PI, 1.0, r),
                    Err(EmbedError::RadiusOutOfRange { .. })
                ),
                "r = {r}"
            );
        }
        for rho in [0.0, 1.0, 1.5, -0.5] {
            assert!(SadowskyBand::with_rho(PI, 1.0, rho).is_err(), "ρ = {rho}");
        }
        assert!(SadowskyBand::new(PI, 1.0, 0.9999 * r_max).is_ok());
        assert!(SadowskyBand::new(PI, 1.0, 1e-6).is_ok());
        assert!(matches!(
            SadowskyBand::new(0.0, 1.0, 0.01),
            Err(EmbedError::BadLength { .. })
        ));
        assert!(matches!(
            SadowskyBand::new(PI, f64::NAN, 0.01),
            Err(EmbedError::BadLength { .. })
        ));
        assert!(matches!(
            SadowskyBand::for_mesh(&annulus(4, 30, 0.1).unwrap(), 0.5),
            Err(EmbedError::NotMobius("annulus"))
        ));
    }

    #[test]
    fn isometry_at_random_points() {
        let mut rng = ChaCha8Rng::seed_from_u64(2024);
        for &a in &ASPECTS {
            let b = band(a);
            let mut worst = 0.0f64;
            let mut hits: BTreeMap<Region, usize> = BTreeMap::new();
            for _ in 0..10_000 {
                let p = [rng.gen_range(0.0..a), rng.gen_range(-0.5..0.5)];
                *hits.entry(b.region(p)).or_default() += 1;
                worst = worst.max(isometry_defect(&b.jacobian(p)));
            }
            // every flat piece and zone was sampled
            assert_eq!(hits.len(), 7, "a={a}: {hits:?}");
            assert!(worst < 1e-12, "a={a}: max |JᵀJ − I| = {worst:e}");
        }
    }

    #[test]
    fn jacobian_matches_central_differences() {
        let mut rng = ChaCha8Rng::seed_from_u64(99);
        let h = 1e-5;
        for &a in &ASPECTS {
            let b = band(a);
            let mut worst = 0.0f64;
            let mut n = 0;
            while n < 4000 {
                let p = [rng.gen_range(0.0..a), rng.gen_range(-0.5..0.5)];
                // central differences straddling a zone boundary see the jump
                // in curvature; stay 10 h away from them
                let near = b.zones().iter().any(|z| {
                    let (d, _) = z.local(p);
                    d.abs() < 10.0 * h || (d - z.extent()).abs() < 10.0 * h
                });
                if near {
                    continue;
                }
                n += 1;
                worst = worst.max(max_diff(&b.jacobian(p), &fd_jacobian(&b, p, h)));
            }
            // truncation |X'''| h²/6 ≤ h²/(6r²); round-off ~ ε |X| / h
            let tol = h * h / (6.0 * b.radius().powi(2)) + 64.0 * f64::EPSILON * a / h;
            assert!(worst < tol, "a={a}: FD error {worst:e} (tol {tol:e})");
        }
    }

    #[test]
    fn closes_as_a_mobius_band() {
        for &a in &ASPECTS {
            let b = band(a);
            let (mut wx, mut wj) = (0.0f64, 0.0f64);
            for i in 0..=1000 {
                let t = -0.5 + i as f64 / 1000.0;
                wx = wx.max(max_abs3(b.map([a, t]), b.map([0.0, -t])));
                let (jl, j0) = (b.jacobian([a, t]), b.jacobian([0.0, -t]));
                wj = wj.max(max_abs3(col(&jl, 0), col(&j0, 0)));
                let (u, v) = (col(&jl, 1), col(&j0, 1));
                wj = wj.max(max_abs3(u, [-v[0], -v[1], -v[2]]));
            }
            assert!(wx < 1e-12, "a={a}: closure {wx:e}");
            assert!(wj < 1e-12, "a={a}: seam Jacobian {wj:e}");
        }
    }

    #[test]
    fn c1_across_zone_boundaries() {
        // zone k's formula meets piece k at d = 0 and piece k + 1 at d = π r_k
        for &a in &ASPECTS {
            let b = band(a);
            let mut worst = 0.0f64;
            for (k, z) in b.zones().iter().enumerate() {
                for (d, j) in [(0.0, k), (z.extent(), k + 1)] {
                    for i in 0..=40 {
                        let q = -1.0 + i as f64 / 20.0;
                        let p = [
                            z.entry + d * z.normal[0] + q * z.generator[0],
                            d * z.normal[1] + q * z.generator[1],
                        ];
                        worst = worst.max(max_abs3(b.zone_map(k, p), b.piece_map(j, p)));
                        worst = worst.max(max_diff(&b.zone_jacobian(k, p), &b.piece_jacobian(j)));
                    }
                }
            }
            assert!(worst < 1e-12, "a={a}: boundary mismatch {worst:e}");
        }
    }

    #[test]
    fn flat_pieces_are_stacked_horizontal_layers() {
        for &a in &ASPECTS {
            let b = band(a);
            let r = b.radius();
            let heights = [2.0 * r, 0.0, -2.0 * r, 2.0 * r];
            for (j, &hz) in heights.iter().enumerate() {
                let (m, bj) = b.piece(j);
                assert!(m[2][0].abs() < 1e-15 && m[2][1].abs() < 1e-15, "piece {j}");
                assert!((bj[2] - hz).abs() < 1e-12, "piece {j}: z = {}", bj[2]);
            }
            let (m0, b0) = b.piece(0);
            let (m3, b3) = b.piece(3);
            assert_eq!(m0, [[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]);
            let flip = [[1.0, 0.0], [0.0, -1.0], [0.0, 0.0]];
            assert!(max_diff(&m3, &flip) < 1e-15, "M_3 = {m3:?}");
            assert!(max_abs3([b3[0] + a, b3[1], b3[2]], b0) < 1e-12);
            for z in b.zones() {
                let n = z.layer_normal;
                assert!(
                    n[0].abs() < 1e-15 && n[1].abs() < 1e-15 && (n[2].abs() - 1.0).abs() < 1e-15
                );
            }
        }
    }

    #[test]
    fn margins_match_closed_forms() {
        for &a in &ASPECTS {
            let b = band(a);
            let r = b.radius();
            let g = b.margins();
            let base = (a - SQRT3) / 3.0;
            assert!((g.seam_start - g.seam_end).abs() < 1e-12);
            assert!((g.seam_start + g.seam_end - (base - SQRT3 * PI * r)).abs() < 1e-12);
            assert!((g.gap_ab - (base - 2.0 * PI / SQRT3 * r)).abs() < 1e-12);
            assert!((g.gap_bc - (base - SQRT3 * PI * r)).abs() < 1e-12);
            assert!(g.z_closure.abs() < 1e-12);
            assert!(g.seam_start > 0.0 && g.gap_ab > 0.0 && g.gap_bc > 0.0);
            // at r = r_max pieces A and C lose their straight edges, B does not
            let edge = SadowskyBand::unchecked(a, 1.0, b.r_max(), b.r_max()).unwrap();
            let e = edge.margins();
            assert!((e.seam_start + e.seam_end).abs() < 1e-12 && e.gap_bc.abs() < 1e-12);
            assert!(e.gap_ab > 0.0);
        }
    }

    #[test]
    fn lattice_springs_in_flat_pieces_at_rest() {
        for &(a, m) in &[(PI, 8), (2.0 * PI, 8), (4.0 * PI, 16), (8.0 * PI, 8)] {
            let (lm, b) = mobius_band(a, m);
            let r0 = lm.spacing;
            let x = embed(&lm, &b);
            let (mut worst, mut n_flat, mut n_seam) = (0.0f64, 0, 0);
            for (e, &[va, vb]) in lm.mesh.edges().iter().enumerate() {
                let [pa, pb] = lm.rest.edge_reference[e];
                let mid = [0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1])];
                let reg = b.region(pa);
                let seam = lm.reference[va] != pa || lm.reference[vb] != pb;
                if seam {
                    n_seam += 1;
                    // the seam lies in the middle of piece A
                    assert!(matches!(reg, Region::Flat(0) | Region::Flat(3)));
                }
                if !matches!(reg, Region::Flat(_)) || b.region(pb) != reg || b.region(mid) != reg {
                    continue;
                }
                n_flat += 1;
                worst = worst.max((dist(x[va], x[vb]) - r0).abs());
            }
            // one E–W seam edge per row, one diagonal per row gap
            assert_eq!(n_seam, 2 * m + 1, "a={a}: seam edges");
            assert!(n_flat > lm.mesh.n_edges() / 2);
            assert!(worst < 1e-12, "a={a}: flat spring error {worst:e}");
        }
    }

    #[test]
    fn lattice_springs_in_bend_zones_are_helix_chords() {
        let (lm, b) = mobius_band(4.0 * PI, 16);
        let r0 = lm.spacing;
        let x = embed(&lm, &b);
        let (mut worst_chord, mut longest, mut worst_short) = (0.0f64, 0.0f64, 0.0f64);
        let mut n_zone = 0;
        for (e, &[va, vb]) in lm.mesh.edges().iter().enumerate() {
            let [pa, pb] = lm.rest.edge_reference[e];
            let l = dist(x[va], x[vb]);
            longest = longest.max(l - r0);
            let mid = [0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1])];
            let Region::Zone(k) = b.region(pa) else {
                continue;
            };
            if b.region(pb) != Region::Zone(k) || b.region(mid) != Region::Zone(k) {
                continue;
            }
            n_zone += 1;
            // exact chord of the cylinder: |ΔX|² = Δq² + (2 r_k sin(Δd/2r_k))²
            let z = &b.zones()[k];
            let ((da, qa), (db, qb)) = (z.local(pa), z.local(pb));
            let chord = (qb - qa).hypot(2.0 * z.radius * ((db - da) / (2.0 * z.radius)).sin());
            worst_chord = worst_chord.max((l - chord).abs());
            if k < 2 {
                worst_short = worst_short.max(1.0 - l / r0);
            }
        }
        assert!(n_zone > 100);
        assert!(worst_chord < 1e-12, "chord formula {worst_chord:e}");
        assert!(longest < 1e-12, "a spring longer than r0 by {longest:e}");
        let estimate = (r0 / b.radius()).powi(2) / 24.0;
        let ratio = worst_short / estimate;
        // lattice edges meet ν_k at 30° or 90°: cos⁴30° = 0.5625
        assert!(
            (0.5..2.0).contains(&ratio),
            "shortening {worst_short:e} vs {estimate:e}"
        );
    }

    /// Over all vertex pairs: (shortest spring, closest non-neighbours,
    /// closest pair at intrinsic distance ≥ π r), all in 3D.
    fn closest_pairs(lm: &LatticeMesh, b: &SadowskyBand) -> (f64, f64, f64) {
        let x = embed(lm, b);
        let (l, far) = (b.length(), PI * b.radius());
        let (mut edge, mut other, mut distant) = (f64::INFINITY, f64::INFINITY, f64::INFINITY);
        for i in 0..lm.n_vertices() {
            let nb = lm.mesh.vertex_neighbours(i);
            let p = lm.reference[i];
            for j in (i + 1)..lm.n_vertices() {
                let d = dist(x[i], x[j]);
                if nb.contains(&j) {
                    edge = edge.min(d);
                    continue;
                }
                other = other.min(d);
                // intrinsic distance on the band: nearest copy under the glide
                let q = lm.reference[j];
                let intrinsic = [(q[0], q[1]), (q[0] + l, -q[1]), (q[0] - l, -q[1])]
                    .iter()
                    .map(|&(u, v)| (p[0] - u).hypot(p[1] - v))
                    .fold(f64::INFINITY, f64::min);
                if intrinsic >= far {
                    distant = distant.min(d);
                }
            }
        }
        (edge, other, distant)
    }

    #[test]
    fn lattice_layers_stay_apart() {
        // a = 4π, m = 16: r ≈ 4.6 r0, layers 2r ≈ 9.2 r0 apart
        let (lm, b) = mobius_band(4.0 * PI, 16);
        let r0 = lm.spacing;
        let (edge, other, distant) = closest_pairs(&lm, &b);
        // no two vertices closer than r0/2 unless neighbours (measured: the
        // closest non-neighbours are second neighbours, 1.72 r0 ≈ √3 r0)
        assert!(other > 0.5 * r0, "non-neighbours {other} apart (r0 = {r0})");
        assert!(edge > 0.99 * r0, "shortest spring {edge}");
        // points at intrinsic distance ≥ πr (across a half-cylinder or
        // between layers) are at least the layer gap 2r apart
        assert!(
            distant >= 2.0 * b.radius() - 1e-12,
            "{distant} < 2r = {}",
            2.0 * b.radius()
        );
    }

    #[test]
    fn tight_band_at_a_pi_is_not_stress_free() {
        // sadowsky.md, "What to expect": at a = π the default bend radius is
        // below the lattice spacing, so bent-zone springs are far from rest
        // and the layers are less than a spacing apart
        let (lm, b) = mobius_band(PI, 8);
        let r0 = lm.spacing;
        assert!(
            PI * b.radius() < r0,
            "zone width π r = {} vs r0 = {r0}",
            PI * b.radius()
        );
        assert!(2.0 * b.radius() < r0);
        let (edge, other, distant) = closest_pairs(&lm, &b);
        // measured: shortest spring 0.788 r0, closest non-neighbours 0.779 r0
        assert!(
            edge < 0.9 * r0 && edge > 0.5 * r0,
            "shortest spring {} r0",
            edge / r0
        );
        assert!(other > 0.5 * r0, "non-neighbours {} r0 apart", other / r0);
        // still no layer passes through another at the start
        assert!(distant >= 2.0 * b.radius() - 1e-12);
    }
}

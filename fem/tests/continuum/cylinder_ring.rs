//! Closed forms for the triangular lattice wrapped on a cylinder with one
//! lattice direction along the circumference or along the axis: the vertex
//! discretisation's one-ring (cotangent Laplacian, mixed area, `H`) and the
//! lattice's triplet energies, written from the geometry alone (no fem or
//! lattice code), with their small-curvature expansions derived by hand.
//!
//! # Geometry
//!
//! Spacing `r0`, cylinder radius `r`, `P(s, t) = (r cos(s/r), r sin(s/r),
//! t)` for arclength `s` around and `t` along the axis. A vertex's six
//! neighbours sit at `±(s_b, t_b)` (the "base" direction) and `±(s_l, ±t_l)`
//! (the two other directions):
//!
//! * [`Along::Circumference`] (φ = 0): base `(r0, 0)`, legs `(r0/2, √3r0/2)`;
//! * [`Along::Axis`] (φ = π/6 ≡ π/2): base `(0, r0)`, legs `(√3r0/2, r0/2)`.
//!
//! A chord of offset `(s, t)` has `|Δ|² = 4r² sin²(s/2r) + t²`. In both
//! cases the six triangles of the one-ring are congruent isosceles
//! triangles with base `ℓ = |Δ(s_b, t_b)|` and legs `b = |Δ(s_l, t_l)|`
//! (each triangle has one base-direction edge and two leg-direction edges),
//! so with base angle `β` (`cos β = ℓ/2b`, `cot β = ℓ/√(4b² − ℓ²)`) and apex
//! `γ = π − 2β` (`cot γ = (1 − cot²β)/(2 cot β)`):
//!
//! * the base edges are opposite `γ` in both their triangles, the leg edges
//!   opposite `β`: weights `2 cot γ` (2 neighbours) and `2 cot β` (4);
//! * `L_i = Σ w_j (x_j − x_i)`: the tangential and axial parts cancel in
//!   pairs, the radial part of `x_j − x_i` is `−2r sin²(θ_j/2)`, `θ = s/r`:
//!   `|L| = 8r [cot γ sin²(θ_b/2) + 2 cot β sin²(θ_l/2)]`;
//! * mixed area (all angles acute): `A = ⅛ Σ w_j |x_j − x_i|² = ½ [cot γ ℓ²
//!   + 2 cot β b²]` (here equal to the barycentric area: each triangle
//!   gives the vertex its apex or a base share, and apex + 2 base shares
//!   = the triangle, so the two area rules cannot be told apart on this
//!   ring); `H = |L|/(4A)`; the angle defect `2π − (4β + 2γ)`
//!   vanishes, so `K = 0` and the bending energy is `2μ A H² = μ|L|²/(8A)`;
//! * a triplet with ends at `±(s, t)` turns by `ψ = 2 asin(2r sin²(θ/2) /
//!   |Δ(s, t)|)` (`ψ = θ` for `t = 0`, `0` for `s = 0`): lattice energy
//!   `½kθ (ψ_b² + 2ψ_l²)` per vertex.
//!
//! # Expansions (δ = r0/r, r0 = 1)
//!
//! Circumference: `cot β = (1 − 5δ²/96)/√3`, `cot γ = (1 + 5δ²/48)/√3`,
//! `|L| = √3 δ (1 − δ²/96)`, `A = (√3/2)(1 − δ²/32)`, so
//! `H r = ½ (1 + δ²/48)`, i.e. **`H r − ½ = δ²/96`**; `ψ_b = δ`, `ψ_l = δ/4 −
//! δ³/256`, lattice density `(3√3/8)kθδ² (1 − δ²/288)`, continuum density
//! with `μ = 3√3kθ/4`: `(3√3/8)kθδ² (1 + δ²/96)`, so **continuum/lattice −
//! 1 = δ²/72**.
//!
//! Axis: `cot β = (1 + δ²/32)/√3`, `cot γ = (1 − δ²/16)/√3`, `|L| = √3 δ (1 −
//! δ²/32)`, `A = (√3/2)(1 − δ²/32)`, so **`H r − ½ = O(δ⁴)`**; `ψ_b = 0`,
//! `ψ_l = (3δ/4)(1 − δ²/64)`, and both densities are `(3√3/8)kθδ² (1 −
//! δ²/32)`: **continuum/lattice − 1 = O(δ⁴)**, the δ² terms cancel.

/// Which lattice direction runs along which cylinder direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Along {
    /// One lattice direction around the cylinder (φ = 0).
    Circumference,
    /// One lattice direction along the axis (φ = π/6).
    Axis,
}

/// The one-ring and triplet closed forms at one `(r0, r)`.
#[derive(Debug, Clone, Copy)]
pub struct Ring {
    /// `|L_i|` (cotangent Laplacian of the positions, undivided).
    pub laplacian: f64,
    /// Mixed Voronoi area `A_i`.
    pub mixed_area: f64,
    /// `H_i = |L|/(4A)`.
    pub mean_curvature: f64,
    /// `Σ ½ψ²` of the three triplets centred at the vertex (times `kθ` is
    /// the lattice energy).
    pub triplet_sum: f64,
}

impl Ring {
    /// Vertex bending energy `2μ A H² = μ|L|²/(8A)` (`K = 0`) for splay
    /// modulus `mu`.
    pub fn vertex_energy(&self, mu: f64) -> f64 {
        mu * self.laplacian * self.laplacian / (8.0 * self.mixed_area)
    }
}

/// The closed forms for spacing `r0` on a cylinder of radius `r`.
pub fn ring(r0: f64, r: f64, along: Along) -> Ring {
    let h = 3f64.sqrt() / 2.0 * r0;
    let ((sb, tb), (sl, tl)) = match along {
        Along::Circumference => ((r0, 0.0), (0.5 * r0, h)),
        Along::Axis => ((0.0, r0), (h, 0.5 * r0)),
    };
    let half_sin2 = |s: f64| (0.5 * s / r).sin().powi(2);
    let chord2 = |s: f64, t: f64| 4.0 * r * r * half_sin2(s) + t * t;
    let (l2, b2) = (chord2(sb, tb), chord2(sl, tl));
    let cot_b = l2.sqrt() / (4.0 * b2 - l2).sqrt();
    let cot_g = (1.0 - cot_b * cot_b) / (2.0 * cot_b);
    let laplacian = 8.0 * r * (cot_g * half_sin2(sb) + 2.0 * cot_b * half_sin2(sl));
    let mixed_area = 0.5 * (cot_g * l2 + 2.0 * cot_b * b2);
    let turn = |s: f64, t: f64| 2.0 * (2.0 * r * half_sin2(s) / chord2(s, t).sqrt()).asin();
    let (psi_b, psi_l) = (turn(sb, tb), turn(sl, tl));
    Ring {
        laplacian,
        mixed_area,
        mean_curvature: laplacian / (4.0 * mixed_area),
        triplet_sum: 0.5 * (psi_b * psi_b + 2.0 * psi_l * psi_l),
    }
}

/// `(4 q(δ/2) − q(δ))/3` for `q = f/δ²` at `δ` and `δ/2`: removes the
/// `δ²` term of `q`, leaving `lim q + O(δ⁴)`.
pub fn richardson(f: impl Fn(f64) -> f64, delta: f64) -> f64 {
    let q = |d: f64| f(d) / (d * d);
    (4.0 * q(0.5 * delta) - q(delta)) / 3.0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Continuum (lattice-exact `μ = 3√3kθ/4`) over lattice, minus 1.
    fn ratio_minus_one(delta: f64, along: Along) -> f64 {
        let g = ring(1.0, 1.0 / delta, along);
        g.vertex_energy(0.75 * 3f64.sqrt()) / g.triplet_sum - 1.0
    }

    #[test]
    fn the_closed_forms_expand_as_derived() {
        // the hand expansions in the module doc against the exact trig
        // forms: Richardson from δ = 0.02 leaves O(δ⁴) ≈ 1.6e-7 relative
        let d = 0.02;
        let c = |f: &dyn Fn(f64) -> f64| richardson(f, d);
        let hr = |along| move |x: f64| ring(1.0, 1.0 / x, along).mean_curvature / x - 0.5;
        let circ = c(&hr(Along::Circumference));
        assert!(
            (circ * 96.0 - 1.0).abs() < 1e-5,
            "H r − ½ ≈ {circ} δ², derived 1/96"
        );
        let axis = c(&hr(Along::Axis));
        assert!(axis.abs() < 1e-7, "H r − ½ ≈ {axis} δ², derived 0");
        let circ = c(&|x| ratio_minus_one(x, Along::Circumference));
        assert!(
            (circ * 72.0 - 1.0).abs() < 1e-5,
            "ratio − 1 ≈ {circ} δ², derived 1/72"
        );
        let axis = c(&|x| ratio_minus_one(x, Along::Axis));
        assert!(axis.abs() < 1e-7, "ratio − 1 ≈ {axis} δ², derived 0");
        // the lattice alone: (3√3/8)δ²(1 − δ²/288) per √3/2, i.e. Σ½ψ² =
        // (9/16)δ²(1 − δ²/288); axis: (9/16)δ²(1 − δ²/32)
        let lat = |along| {
            move |x: f64| ring(1.0, 1.0 / x, along).triplet_sum / (9.0 / 16.0 * x * x) - 1.0
        };
        let circ = c(&lat(Along::Circumference));
        assert!((circ * 288.0 + 1.0).abs() < 1e-5, "{circ}");
        let axis = c(&lat(Along::Axis));
        assert!((axis * 32.0 + 1.0).abs() < 1e-5, "{axis}");
    }

    #[test]
    fn flat_limit_is_the_equilateral_one_ring() {
        // r → ∞: cot 60° = 1/√3 weights, vertex area √3r0²/2, H → 0
        for along in [Along::Circumference, Along::Axis] {
            let g = ring(0.5, 1e7, along);
            let area = 3f64.sqrt() / 2.0 * 0.25;
            assert!((g.mixed_area / area - 1.0).abs() < 1e-12, "{along:?}");
            assert!((g.mean_curvature * 1e7 - 0.5).abs() < 1e-12, "{along:?}");
        }
    }
}

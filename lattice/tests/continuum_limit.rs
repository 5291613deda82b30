//! The angular springs' declared continuum limit against their kernel.
//!
//! Lives here: one test that puts the three straight triplets through one
//! lattice point (directions 0°, 60°, 120°, spacing `h`) on the graph
//! `z = ½ xᵀKx` of a curvature tensor `K`, sums the kernel's `½φ²` and
//! divides by the area per point `√3h²/2`; as `h → 0` that is the
//! continuum density `(μ/2)(tr K)² + μ̄ det K` per `kθ`.
//!
//! Derivation of the expected moduli: a triplet along the unit vector `e`
//! bends by `φ = 2 atan(hκ_n/2) ≈ hκ_n` with `κ_n = eᵀKe`; with
//! `eᵀKe = m + p cos 2α + q sin 2α` (`m = tr K/2`, `p² + q² = m² − det K`),
//! the three directions give `Σ κ_n² = 3m² + (3/2)(p² + q²) =
//! (9/8)(tr K)² − (3/2) det K`, so the density is
//! `(9/(8√3))(tr K)² − (√3/2) det K`: `μ = 3√3/4`, `μ̄ = −√3/2`.
//! (Issue 25 item 4: the cargo-mutants survivor
//! `lattice/src/angular_springs.rs:115:54: replace * with / in entry`
//! changed the declared `μ̄`, and no lattice test read it.)

use latcon_lattice::LatticeBending;

/// Bending energy per area per `kθ` of the three triplets through one point
/// at spacing `h` on the graph of `K = [[a, b], [b, c]]`, from the kernel.
fn kernel_density(kernel: fn(&[f64]) -> f64, k: [f64; 3], h: f64) -> f64 {
    let [a, b, c] = k;
    let z = |x: f64, y: f64| 0.5 * (a * x * x + 2.0 * b * x * y + c * y * y);
    let mut energy = 0.0;
    for i in 0..3 {
        let alpha = i as f64 * std::f64::consts::PI / 3.0;
        let (ex, ey) = (h * alpha.cos(), h * alpha.sin());
        let x = [-ex, -ey, z(-ex, -ey), 0.0, 0.0, 0.0, ex, ey, z(ex, ey)];
        energy += kernel(&x);
    }
    energy / (3f64.sqrt() / 2.0 * h * h)
}

#[test]
fn angular_continuum_limit_matches_the_kernel_and_the_derivation() {
    let entry = LatticeBending::Angular.entry();
    let [mu, mubar] = entry.continuum_limit;
    let sqrt3 = 3f64.sqrt();
    // the derivation in the header
    let (mu_derived, mubar_derived) = (0.75 * sqrt3, -0.5 * sqrt3);
    assert!((mu - mu_derived).abs() < 1e-12, "μ/kθ = {mu}");
    assert!((mubar - mubar_derived).abs() < 1e-12, "μ̄/kθ = {mubar}");
    // cylinder, saddle, sphere and a general tensor: μ and μ̄ both enter
    for k in [
        [1.0, 0.0, 0.0],
        [1.0, 0.0, -1.0],
        [0.8, 0.0, 0.8],
        [0.7, 0.3, -0.2],
    ] {
        let tr = k[0] + k[2];
        let det = k[0] * k[2] - k[1] * k[1];
        let declared = 0.5 * mu * tr * tr + mubar * det;
        // the discretisation error is O(h²): at h = 1e-3 it is ~1e-7 relative
        let measured = kernel_density(entry.kernel, k, 1e-3);
        let scale = tr * tr + det.abs();
        assert!(
            (measured - declared).abs() < 1e-5 * scale,
            "K = {k:?}: kernel density {measured}, declared continuum limit {declared}"
        );
    }
}

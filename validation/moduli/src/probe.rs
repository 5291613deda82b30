//! Stencil-local lattice energies of prescribed maps of the plane.
//!
//! Lives here: [`bending_sum`] and [`spring_sum`] (a bending interaction's
//! kernel and `spring_kernel` summed over a mesh's stencils, each
//! stencil mapped from its own *unwrapped* reference coordinates,
//! `rest.triplet_reference` / `rest.edge_reference`), and the local maps the
//! probes use ([`LocalMap`]).
//!
//! Why stencil by stencil: a periodic patch (a flat torus) cannot be
//! embedded as a cylinder of arbitrary radius, a sphere or a saddle. But
//! every stencil of it keeps its unwrapped rest shape, so a map of the plane
//! can be applied to each stencil separately. For a map that is homogeneous
//! (the same local geometry everywhere: cylinders, affine strains) this is
//! exactly the energy of the infinite lattice per period. For the sphere
//! and the saddle, which no lattice covers homogeneously, each stencil is
//! mapped by the local map *centred at its own centre point* (inverse
//! azimuthal-equidistant projection for the sphere, the graph
//! `z = (x² − y²)/2R` for the saddle), so every stencil sees the same local
//! geometry: the energy per point of an infinite lattice laid on the surface
//! with every lattice line a normal section through its point, correct to
//! the leading order in `r0/R` that the moduli are defined at (the higher
//! orders depend on how a real lattice would be laid and are not claimed).

use latcon::embed::{Cylinder, Embedding, Saddle, Sphere};
use latcon::energy::Order;
use latcon::mesh::LatticeMesh;
use latcon_lattice::angular_springs::triplet_kernel;
use latcon_lattice::springs::spring_kernel;
use latcon_lattice::LatticeBending;

/// The smallest curvature `r0/R` a bending probe resolves to
/// [`SAMPLE_NOISE`](super::fit::SAMPLE_NOISE): the triplet kernel takes
/// the turning angle `≈ r0/R` from `|u × v|` of chords of length `r0`,
/// whose round-off (`~ε r0²`, orthogonal to the exact cross product) adds
/// in quadrature, so the density `∝ angle²` is off by about `2(ε/x)²`
/// relative at `x = r0/R`. `2(ε/x)² ≤ SAMPLE_NOISE` gives `x ≥
/// ε √(2/SAMPLE_NOISE)` ≈ 9.9e-10.
pub fn smallest_curvature() -> f64 {
    f64::EPSILON * (2.0 / super::fit::SAMPLE_NOISE).sqrt()
}

/// A map of the plane, possibly recentred on each stencil.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LocalMap {
    /// Helix embedding (global, homogeneous): lattice rotated by `angle`,
    /// wrapped on a cylinder of `radius` ([`Cylinder`]).
    Cylinder { radius: f64, angle: f64 },
    /// Sphere of `radius`, centred on each stencil's centre point.
    Sphere { radius: f64 },
    /// Saddle of principal radii `±radius`, centred on each stencil's centre
    /// point, lattice rotated by `angle` about it.
    Saddle { radius: f64, angle: f64 },
    /// Affine map `x → F x` (2×2, row major), lifted to `z = 0`.
    Affine { f: [[f64; 2]; 2] },
}

impl LocalMap {
    /// Image of reference point `p` for a stencil centred at `c`.
    pub fn map(&self, c: [f64; 2], p: [f64; 2]) -> [f64; 3] {
        match *self {
            LocalMap::Cylinder { radius, angle } => {
                Cylinder::new(radius, angle).expect("valid cylinder").map(p)
            }
            LocalMap::Sphere { radius } => Sphere::new(radius, c).expect("valid sphere").map(p),
            LocalMap::Saddle { radius, angle } => {
                let (s, co) = angle.sin_cos();
                let d = [p[0] - c[0], p[1] - c[1]];
                let q = [c[0] + co * d[0] - s * d[1], c[1] + s * d[0] + co * d[1]];
                Saddle::new(radius, c).expect("valid saddle").map(q)
            }
            LocalMap::Affine { f } => [
                f[0][0] * p[0] + f[0][1] * p[1],
                f[1][0] * p[0] + f[1][1] * p[1],
                0.0,
            ],
        }
    }
}

/// `Σ_stencils (w_s/kθ) e_s` of the bending interaction `bending`: each
/// stencil's unwrapped reference points mapped by `map` centred at the
/// stencil's centroid (a straight triplet's centre point, a hinge's edge
/// midpoint), `e_s` the interaction's kernel, `w_s` its weight per `kθ`
/// ([`latcon_lattice::bending::BendingEntry`]: 1 for the true model). For
/// the angular springs this is SI eq. `eq:EB` without the factor `kθ`. The
/// probes thus measure the registered model, mutants included.
pub fn bending_sum(mesh: &LatticeMesh, bending: LatticeBending, map: &LocalMap) -> f64 {
    let entry = bending.entry();
    (entry.probe_stencils)(mesh)
        .iter()
        .map(|st| {
            let n = st.reference.len() as f64;
            let c = st
                .reference
                .iter()
                .fold([0.0, 0.0], |a, p| [a[0] + p[0] / n, a[1] + p[1] / n]);
            let x: Vec<f64> = st.reference.iter().flat_map(|p| map.map(c, *p)).collect();
            st.weight * (entry.kernel)(&x)
        })
        .sum()
}

/// `½ (θ − π)²` of one triplet with unwrapped reference points `t`
/// (centre `t[1]`), mapped by `map` centred at `t[1]`.
pub fn triplet_energy(t: &[[f64; 2]; 3], map: &LocalMap) -> f64 {
    let c = t[1];
    let mut x = [0.0; 9];
    for (a, p) in t.iter().enumerate() {
        x[3 * a..3 * a + 3].copy_from_slice(&map.map(c, *p));
    }
    triplet_kernel(&x, Order::Value, &mut [], &mut [])
}

/// `Σ_springs s ½ (r − r0)²` with each edge's unwrapped reference points
/// mapped by `map` centred at the edge midpoint, `s` the spring's relative
/// stiffness (SI eq. `ELs` without the factor `k_l`).
pub fn spring_sum(mesh: &LatticeMesh, map: &LocalMap) -> f64 {
    mesh.rest
        .edge_reference
        .iter()
        .zip(&mesh.rest.edge_lengths)
        .zip(&mesh.rest.edge_stiffness)
        .map(|(([a, b], &r0), &s)| {
            let c = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
            let mut x = [0.0; 6];
            x[..3].copy_from_slice(&map.map(c, *a));
            x[3..].copy_from_slice(&map.map(c, *b));
            s * spring_kernel(&x, r0, Order::Value, &mut [], &mut [])
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use latcon::embed::embed;
    use latcon::mesh::{periodic_patch, triangle_patch};
    use latcon_lattice::LatticeTerms;

    #[test]
    fn stencil_sums_equal_the_assembled_energy_for_a_global_map() {
        // On a non-periodic patch a homogeneous map applied per stencil is
        // the same as embedding the mesh and assembling the model's energy.
        let lm = triangle_patch(9, 0.3).unwrap();
        let cyl = Cylinder::new(1.7, 0.41).unwrap();
        let x = latcon::embed::flatten(&embed(&lm, &cyl));
        let model = latcon_lattice::LatticeModel::new(1.0, 1.0);
        // every registered bending interaction: its probe stencils are its
        // term's stencils with their reference positions
        for b in LatticeBending::ALL {
            let assembled = model
                .with_bending(b)
                .energy(&lm, LatticeTerms::BendingOnly)
                .value(&x);
            let local = bending_sum(
                &lm,
                b,
                &LocalMap::Cylinder {
                    radius: 1.7,
                    angle: 0.41,
                },
            );
            assert!(assembled > 0.0);
            assert!(
                (assembled - local).abs() < 1e-13 * assembled,
                "{}: {assembled} {local}",
                b.name()
            );
        }
        let f = [[1.01, 0.02], [-0.01, 0.98]];
        let xa: Vec<f64> = lm
            .reference
            .iter()
            .flat_map(|p| {
                [
                    f[0][0] * p[0] + f[0][1] * p[1],
                    f[1][0] * p[0] + f[1][1] * p[1],
                    0.0,
                ]
            })
            .collect();
        let assembled = model.energy(&lm, LatticeTerms::SpringsOnly).value(&xa);
        let local = spring_sum(&lm, &LocalMap::Affine { f });
        assert!(
            (assembled - local).abs() < 1e-13 * assembled,
            "{assembled} {local}"
        );
    }

    #[test]
    fn homogeneous_maps_give_the_same_energy_on_every_stencil_of_a_periodic_patch() {
        // translation invariance: the per-point energy does not depend on
        // the patch size
        let map = LocalMap::Cylinder {
            radius: 10.0,
            angle: 0.3,
        };
        let e3 = bending_sum(
            &periodic_patch(3, 1.0).unwrap(),
            LatticeBending::Angular,
            &map,
        ) / 9.0;
        let e7 = bending_sum(
            &periodic_patch(7, 1.0).unwrap(),
            LatticeBending::Angular,
            &map,
        ) / 49.0;
        assert!((e3 - e7).abs() < 1e-15 * e3);
        let sphere = LocalMap::Sphere { radius: 10.0 };
        let s3 = bending_sum(
            &periodic_patch(3, 1.0).unwrap(),
            LatticeBending::Angular,
            &sphere,
        ) / 9.0;
        let s7 = bending_sum(
            &periodic_patch(7, 1.0).unwrap(),
            LatticeBending::Angular,
            &sphere,
        ) / 49.0;
        assert!((s3 - s7).abs() < 1e-14 * s3);
    }

    #[test]
    fn sphere_density_is_resolved_down_to_the_smallest_curvature() {
        // on the sphere every triplet turns by r0/R exactly, so density/x²
        // is 3N·½/N = 3/2 per point up to O(x²) — at x ≤ 1e-8 only the
        // round-off of the turning angle is left: within SAMPLE_NOISE at
        // smallest_curvature(), far outside it a factor 100 below
        let lm = periodic_patch(3, 1.0).unwrap();
        let rel = |x: f64| {
            let s = bending_sum(
                &lm,
                LatticeBending::Angular,
                &LocalMap::Sphere { radius: 1.0 / x },
            );
            (s / (1.5 * 9.0 * x * x) - 1.0).abs()
        };
        let floor = smallest_curvature();
        assert!(
            rel(floor) <= super::super::fit::SAMPLE_NOISE,
            "{:e}",
            rel(floor)
        );
        assert!(
            rel(floor / 100.0) > super::super::fit::SAMPLE_NOISE,
            "{:e}",
            rel(floor / 100.0)
        );
    }

    #[test]
    fn sphere_triplets_lie_on_great_circles() {
        // each triplet: centre at the tangent point, ends at geodesic
        // distance r0 in opposite directions, so θ − π = r0/R exactly and
        // Σ ½(θ − π)² = 3N · ½ (r0/R)².
        let lm = periodic_patch(4, 0.5).unwrap();
        let r = 3.0;
        let s = bending_sum(
            &lm,
            LatticeBending::Angular,
            &LocalMap::Sphere { radius: r },
        );
        let want = 3.0 * 16.0 * 0.5 * (0.5f64 / r).powi(2);
        assert!((s - want).abs() < 1e-14 * want, "{s} {want}");
    }
}

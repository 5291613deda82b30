//! The ribbon's energy terms, as core [`Term`]s over stencils of node
//! positions and edge directors.
//!
//! Lives here: [`BendingTerm`] (corrected Sadowsky or Wunderlich, one
//! stencil per node), [`GeodesicTerm`] (the stiff penalty holding the
//! in-plane curvature at zero, one stencil per node) and [`EdgeTerm`] (edge
//! length and director gauge, one stencil per edge), and [`Stencil`] with
//! its seam signs. Point indices: nodes `0..N`, then directors `N..N + E`
//! (the core's assembly sums kernels over 3-vectors and knows no physics).

use latcon::energy::{Order, StencilShare, Term, TermRole};

use crate::density::{corrected_sadowsky, regularised_ruling_parameter, width_factor};
use crate::frame::{vertex_strains, VertexStrains};
use crate::kernel::{evaluate, Kernel};
use crate::RibbonEnergy;
use latcon::dual::{dot, normalise, point, sub, Scalar};

/// One stencil: global point indices and the sign each point enters with
/// (`−1` for a director reached across the Möbius seam).
#[derive(Debug, Clone)]
pub struct Stencil {
    pub points: Vec<usize>,
    pub signs: Vec<f64>,
}

/// The five-point strain stencil of node `i` as a 15-array.
fn gather<D: Scalar>(x: &[D], nodes: [usize; 3], directors: [usize; 2]) -> [D; 15] {
    let mut out = [D::from(0.0); 15];
    for (slot, k) in nodes.into_iter().chain(directors).enumerate() {
        out[3 * slot..3 * slot + 3].copy_from_slice(&x[3 * k..3 * k + 3]);
    }
    out
}

/// The corrected Sadowsky density at one node: `ℓ Q̄(κ, τ)`. Local points
/// `x_{i−1}, x_i, x_{i+1}, d_{i−1}, d_i`.
struct SadowskyKernel {
    length: f64,
}

impl Kernel<15> for SadowskyKernel {
    fn eval<D: Scalar>(&self, x: &[D; 15]) -> D {
        let s = vertex_strains(x, self.length);
        corrected_sadowsky(s.curvature, s.torsion) * self.length
    }
}

/// Wunderlich's density at node `i`: `ℓ Q̄(κ_i, τ_i) F(w η'_i/2)`,
/// `η'_i = (η_{i+1} − η_{i−1})/(2ℓ)`. Local points `x_{i−2} … x_{i+2}`
/// (slots 0–4), `d_{i−2} … d_{i+1}` (slots 5–8); `η` regularised beyond
/// `|τ| = switch · |κ|`.
struct WunderlichKernel {
    length: f64,
    width: f64,
    switch: f64,
}

impl Kernel<27> for WunderlichKernel {
    fn eval<D: Scalar>(&self, x: &[D; 27]) -> D {
        let at =
            |a: usize| vertex_strains(&gather(x, [a - 1, a, a + 1], [a + 4, a + 5]), self.length);
        let (before, centre, after) = (at(1), at(2), at(3));
        let eta =
            |s: VertexStrains<D>| regularised_ruling_parameter(s.curvature, s.torsion, self.switch);
        let (eta_before, eta_after) = (eta(before), eta(after));
        let slope = (eta_after - eta_before) / (2.0 * self.length);
        corrected_sadowsky(centre.curvature, centre.torsion)
            * width_factor(slope * (0.5 * self.width))
            * self.length
    }
}

/// `ℓ κ_g²` at one node (same stencil as [`SadowskyKernel`]).
struct GeodesicKernel {
    length: f64,
}

impl Kernel<15> for GeodesicKernel {
    fn eval<D: Scalar>(&self, x: &[D; 15]) -> D {
        let kg = vertex_strains(x, self.length).geodesic_curvature;
        kg * kg * self.length
    }
}

/// Edge length and director gauge: `a_ℓ ℓ ε² + a_g [(|d|² − 1)² + (d·t)²]`,
/// `ε = (|e| − ℓ)/ℓ`. Local points `x_j, x_{j+1}, d_j`.
struct EdgeKernel {
    length: f64,
    length_coefficient: f64,
    gauge_coefficient: f64,
}

impl Kernel<9> for EdgeKernel {
    fn eval<D: Scalar>(&self, x: &[D; 9]) -> D {
        let e = sub(point(x, 1), point(x, 0));
        let d = point(x, 2);
        let t = normalise(e);
        let strain = (dot(e, e).sqrt() - self.length) / self.length;
        let unit = dot(d, d) - 1.0;
        let along = dot(d, t);
        strain * strain * (self.length_coefficient * self.length)
            + (unit * unit + along * along) * self.gauge_coefficient
    }
}

/// The bending energy `(D w/2) Σ_i ℓ Q̄ (× F for Wunderlich)`; the weight
/// `D w/2` is applied by the core's assembly.
pub struct BendingTerm {
    pub energy: RibbonEnergy,
    pub stencils: Vec<Stencil>,
    pub length: f64,
    pub width: f64,
    /// `c` of `crate::density::regularised_ruling_parameter` (Wunderlich).
    pub ruling_switch: f64,
}

/// `(C_g D w/2) Σ_i ℓ κ_g²`: the in-plane curvature held at zero by a
/// stiff penalty.
pub struct GeodesicTerm {
    pub stencils: Vec<Stencil>,
    pub length: f64,
}

/// Inextensibility and director gauge per edge (weight 1; coefficients
/// inside).
pub struct EdgeTerm {
    pub stencils: Vec<Stencil>,
    pub length: f64,
    pub length_coefficient: f64,
    pub gauge_coefficient: f64,
}

macro_rules! stencil_accessors {
    () => {
        fn n_stencils(&self) -> usize {
            self.stencils.len()
        }
        fn stencil(&self, s: usize) -> &[usize] {
            &self.stencils[s].points
        }
        fn max_stencil_size(&self) -> usize {
            self.stencils
                .iter()
                .map(|s| s.points.len())
                .max()
                .unwrap_or(0)
        }
    };
}

impl Term for BendingTerm {
    fn name(&self) -> &str {
        match self.energy {
            RibbonEnergy::Sadowsky => "ribbon-sadowsky",
            RibbonEnergy::Wunderlich => "ribbon-wunderlich",
        }
    }
    /// `(D/2)∫(2H)² dA` of the developable ribbon: the mean-curvature
    /// bending of the sheet models with `D = μ`.
    fn role(&self) -> TermRole {
        TermRole::BendingMeanCurvature
    }
    fn vertex_share(&self) -> StencilShare {
        match self.energy {
            RibbonEnergy::Sadowsky => StencilShare::Centre(1),
            RibbonEnergy::Wunderlich => StencilShare::Centre(2),
        }
    }
    stencil_accessors!();
    fn local(&self, s: usize, x: &[f64], order: Order, g: &mut [f64], h: &mut [f64]) -> f64 {
        let signs = &self.stencils[s].signs;
        match self.energy {
            RibbonEnergy::Sadowsky => {
                let k = SadowskyKernel {
                    length: self.length,
                };
                evaluate(&k, signs, x, order, g, h)
            }
            RibbonEnergy::Wunderlich => {
                let k = WunderlichKernel {
                    length: self.length,
                    width: self.width,
                    switch: self.ruling_switch,
                };
                evaluate(&k, signs, x, order, g, h)
            }
        }
    }
}

impl Term for GeodesicTerm {
    fn name(&self) -> &str {
        "ribbon-geodesic-curvature-penalty"
    }
    /// A constraint penalty, not bending: kept out of `Ψ_b` (reported as
    /// the ribbon's `Ψ_s`, the constraint residual).
    fn role(&self) -> TermRole {
        TermRole::Stretching
    }
    fn vertex_share(&self) -> StencilShare {
        StencilShare::Centre(1)
    }
    stencil_accessors!();
    fn local(&self, s: usize, x: &[f64], order: Order, g: &mut [f64], h: &mut [f64]) -> f64 {
        let k = GeodesicKernel {
            length: self.length,
        };
        evaluate(&k, &self.stencils[s].signs, x, order, g, h)
    }
}

impl Term for EdgeTerm {
    fn name(&self) -> &str {
        "ribbon-inextensibility-penalty"
    }
    fn role(&self) -> TermRole {
        TermRole::Stretching
    }
    stencil_accessors!();
    fn local(&self, s: usize, x: &[f64], order: Order, g: &mut [f64], h: &mut [f64]) -> f64 {
        let k = EdgeKernel {
            length: self.length,
            length_coefficient: self.length_coefficient,
            gauge_coefficient: self.gauge_coefficient,
        };
        evaluate(&k, &self.stencils[s].signs, x, order, g, h)
    }
}

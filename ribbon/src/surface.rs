//! The developable surface reconstructed from a ribbon state, for ParaView.
//!
//! Lives here: [`RibbonSurface`] and [`developable_surface`]. At node `i`
//! the ruling is `g_i = d̄_i − η_i t̄_i` (`t̄` the mean of the two edge
//! tangents, `d̄` the mean of the two projected directors made normal to
//! `t̄`, `η` the regularised ruling parameter of `crate::density`): the
//! direction of zero normal curvature of a developable surface whose
//! second fundamental form in the frame `(t, d̂)` has `II(t,t) = κ`,
//! `II(t,d̂) = τ` (`crate::frame`), since `κ α² + 2τ αβ + (τ²/κ) β² = 0`
//! gives `α/β = −τ/κ`. Its `d̂`-component is 1, so the points
//! `x_i + v g_i`, `v ∈ [−w/2, w/2]`, span the ribbon's width. A Möbius loop
//! is stitched with row `k` of the last node joined to row `K − k` of
//! node 0 (the director flips there).

use crate::frame::orthonormal_director;
use crate::measure::centreline_strains;
use crate::model::{Closure, RibbonModel};
use latcon::dual::{add, dot, normalise, scale, sub};

/// Rows of points across the width (`K + 1` per node).
pub const ROWS: usize = 4;

/// A triangulated surface with per-point fields.
#[derive(Debug, Clone)]
pub struct RibbonSurface {
    pub points: Vec<[f64; 3]>,
    pub triangles: Vec<[usize; 3]>,
    /// Per-point scalar fields (`arclength`, `transverse`, `curvature`,
    /// `torsion`, `ruling_parameter`).
    pub scalars: Vec<(String, Vec<f64>)>,
    /// Per-point unit ruling direction.
    pub rulings: Vec<[f64; 3]>,
}

fn node(x: &[f64], p: usize) -> [f64; 3] {
    [x[3 * p], x[3 * p + 1], x[3 * p + 2]]
}

/// The surface of `x` (every node with a full stencil).
pub fn developable_surface(model: &RibbonModel, x: &[f64]) -> RibbonSurface {
    let spec = model.spec();
    let n = spec.nodes;
    let strains = centreline_strains(model, x);
    let first = if spec.closure == Closure::Open { 1 } else { 0 };
    let mut out = RibbonSurface {
        points: Vec::new(),
        triangles: Vec::new(),
        scalars: [
            "arclength",
            "transverse",
            "curvature",
            "torsion",
            "ruling_parameter",
        ]
        .iter()
        .map(|s| (s.to_string(), Vec::new()))
        .collect(),
        rulings: Vec::new(),
    };
    for (c, st) in strains.iter().enumerate() {
        let i = c + first;
        let stencil = spec.node_stencil(i, 1);
        let get = |slot: usize| scale(node(x, stencil.points[slot]), stencil.signs[slot]);
        let t0 = normalise(sub(get(1), get(0)));
        let t1 = normalise(sub(get(2), get(1)));
        let t = normalise(add(t0, t1));
        let d = add(
            orthonormal_director(get(3), t0),
            orthonormal_director(get(4), t1),
        );
        let d = orthonormal_director(d, t);
        let g = sub(d, scale(t, st.ruling_parameter));
        let unit = normalise(g);
        for k in 0..=ROWS {
            let v = spec.width * (k as f64 / ROWS as f64 - 0.5);
            out.points.push(add(node(x, i), scale(g, v)));
            out.rulings.push(unit);
            let values = [
                st.arclength,
                v,
                st.curvature,
                st.torsion,
                st.ruling_parameter,
            ];
            for (field, value) in out.scalars.iter_mut().zip(values) {
                field.1.push(value);
            }
        }
        debug_assert!(dot(d, t).abs() < 1e-12);
    }
    let columns = strains.len();
    let id = |c: usize, k: usize| c * (ROWS + 1) + k;
    let closed = spec.closure != Closure::Open && columns == n;
    let spans = if closed { columns } else { columns - 1 };
    for c in 0..spans {
        let next = (c + 1) % columns;
        let flip = closed && next == 0 && spec.closure == Closure::Mobius;
        let row = |k: usize| if flip { ROWS - k } else { k };
        for k in 0..ROWS {
            let (a, b) = (id(c, k), id(c, k + 1));
            let (p, q) = (id(next, row(k)), id(next, row(k + 1)));
            out.triangles.push([a, p, b]);
            out.triangles.push([b, p, q]);
        }
    }
    out
}

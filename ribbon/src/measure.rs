//! Centreline measurements of a ribbon state: the frame strains per node
//! and the switching points.
//!
//! Lives here: [`NodeStrains`], [`centreline_strains`] and
//! [`SwitchingPoints`] / [`switching_points`]. Node `i`'s values are in
//! the frame of its two edges' directors; on a Möbius loop node 0 is
//! measured with `−d_{N−1}`, so `κ` and `η` (odd in the director) change
//! sign at the seam by convention, and comparisons across the seam undo
//! it. `τ` is even in the director and has no seam jump.

use serde::{Deserialize, Serialize};

use crate::density::regularised_ruling_parameter;
use crate::frame::vertex_strains;
use crate::model::{Closure, RibbonModel};

/// The strains at one node.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NodeStrains {
    /// Arclength `s_i = i ℓ` (rest lengths).
    pub arclength: f64,
    /// Normal curvature `κ`.
    pub curvature: f64,
    /// Geodesic torsion `τ`.
    pub torsion: f64,
    /// Geodesic curvature `κ_g` (zero up to the penalty's residual).
    pub geodesic_curvature: f64,
    /// Ruling parameter `η` (`τ/κ` regularised beyond the spec's
    /// `ruling_switch`, `crate::density`).
    pub ruling_parameter: f64,
}

/// The strains at every node that has a full stencil (every node on a
/// closed loop; `1 ..= N − 2` on an open chain).
pub fn centreline_strains(model: &RibbonModel, x: &[f64]) -> Vec<NodeStrains> {
    let spec = model.spec();
    let l = spec.edge_length();
    let range = match spec.closure {
        Closure::Open => 1..spec.nodes - 1,
        _ => 0..spec.nodes,
    };
    range
        .map(|i| {
            let st = spec.node_stencil(i, 1);
            let mut local = [0.0; 15];
            for (slot, (&p, &sign)) in st.points.iter().zip(&st.signs).enumerate() {
                for c in 0..3 {
                    local[3 * slot + c] = sign * x[3 * p + c];
                }
            }
            let s = vertex_strains(&local, l);
            NodeStrains {
                arclength: i as f64 * l,
                curvature: s.curvature,
                torsion: s.torsion,
                geodesic_curvature: s.geodesic_curvature,
                ruling_parameter: regularised_ruling_parameter(
                    s.curvature,
                    s.torsion,
                    spec.ruling_switch,
                ),
            }
        })
        .collect()
}

/// Where the centreline's character changes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SwitchingPoints {
    /// Arclengths where `κ` changes sign (inflections; the Möbius seam's
    /// conventional flip excluded), linearly interpolated.
    pub inflections: Vec<f64>,
    /// Arclengths where `|τ| − |κ|` changes sign: the corrected Sadowsky
    /// density switches between its bending and twist branches.
    pub twist_dominance: Vec<f64>,
}

/// The switching points of `strains` (consecutive nodes, closed loop if
/// `closure` is not open; `σ = −1` across a Möbius seam).
pub fn switching_points(strains: &[NodeStrains], closure: Closure, length: f64) -> SwitchingPoints {
    let n = strains.len();
    let pairs = match closure {
        Closure::Open => n.saturating_sub(1),
        _ => n,
    };
    let mut out = SwitchingPoints {
        inflections: Vec::new(),
        twist_dominance: Vec::new(),
    };
    for i in 0..pairs {
        let (a, b) = (&strains[i], &strains[(i + 1) % n]);
        let wraps = i + 1 == n;
        let sign = if wraps && closure == Closure::Mobius {
            -1.0
        } else {
            1.0
        };
        let s_b = if wraps { length } else { b.arclength };
        let crossing = |fa: f64, fb: f64| (fa < 0.0) != (fb < 0.0) && fa != fb;
        let at = |fa: f64, fb: f64| a.arclength + (s_b - a.arclength) * fa / (fa - fb);
        let (ka, kb) = (a.curvature, sign * b.curvature);
        if crossing(ka, kb) {
            out.inflections.push(at(ka, kb) % length);
        }
        let (da, db) = (
            a.torsion.abs() - a.curvature.abs(),
            b.torsion.abs() - b.curvature.abs(),
        );
        if crossing(da, db) {
            out.twist_dominance.push(at(da, db) % length);
        }
    }
    out
}

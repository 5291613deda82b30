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
///
/// Exact zeros: a node whose value is exactly 0 takes the sign of the
/// last nonzero value before it along the curve (across the seam with
/// `σ`), so a zero touched from one side is no switching point and a sign
/// change through zeros is one, at the last zero of the run. (Reading 0 as positive
/// instead counted a touch from below, `(−, 0, −)`, as two.) Leading zeros
/// of an open curve have no sign yet and switch nothing.
pub fn switching_points(strains: &[NodeStrains], closure: Closure, length: f64) -> SwitchingPoints {
    let curvature: Vec<f64> = strains.iter().map(|q| q.curvature).collect();
    let dominance: Vec<f64> = strains
        .iter()
        .map(|q| q.torsion.abs() - q.curvature.abs())
        .collect();
    // κ's sign flips with the director across a Möbius seam
    let seam_sign = if closure == Closure::Mobius {
        -1.0
    } else {
        1.0
    };
    SwitchingPoints {
        inflections: sign_changes(strains, &curvature, closure, length, seam_sign),
        // |τ| − |κ| is the same on both sides of the seam
        twist_dominance: sign_changes(strains, &dominance, closure, length, 1.0),
    }
}

/// The arclengths where `values` (one per node of `strains`) change sign,
/// under [`switching_points`]' rules; `seam` multiplies the values seen
/// across the closing pair of a closed loop.
fn sign_changes(
    strains: &[NodeStrains],
    values: &[f64],
    closure: Closure,
    length: f64,
    seam: f64,
) -> Vec<f64> {
    let n = values.len();
    let closed = closure != Closure::Open;
    let pairs = if closed { n } else { n.saturating_sub(1) };
    // the sign (negative?) node i counts with: its own, or the last
    // nonzero value's before it (None: no nonzero value before it)
    let negative_at = |i: usize| -> Option<bool> {
        let mut factor = 1.0;
        let mut j = i;
        for _ in 0..n {
            let v = factor * values[j];
            if v != 0.0 {
                return Some(v < 0.0);
            }
            if j == 0 {
                if !closed {
                    return None;
                }
                j = n - 1;
                factor *= seam;
            } else {
                j -= 1;
            }
        }
        None
    };
    let mut out = Vec::new();
    for i in 0..pairs {
        let wraps = i + 1 == n;
        let (a, b) = (&strains[i], &strains[(i + 1) % n]);
        let (fa, fb) = (
            values[i],
            if wraps { seam } else { 1.0 } * values[(i + 1) % n],
        );
        let Some(negative_a) = negative_at(i) else {
            continue;
        };
        // an exact zero at b takes a's sign: no change here
        let negative_b = if fb != 0.0 { fb < 0.0 } else { negative_a };
        if negative_a != negative_b {
            let s_b = if wraps { length } else { b.arclength };
            // fa = 0 puts it at a (the last zero of a run)
            out.push((a.arclength + (s_b - a.arclength) * fa / (fa - fb)) % length);
        }
    }
    out
}

//! The ribbon's start: the centreline and width direction of the
//! smoothed triangular (Sadowsky-type) developable band of the core
//! (`latcon::embed::SadowskyBand`, docs/design.md §4), the start of every
//! lattice and continuum Möbius run.
//!
//! Lives here: [`RibbonStart`] and [`sadowsky_start`]. Node `i` is the
//! band's centreline point `X(s_i, 0)`, `s_i = i L/N`; the director of edge
//! `j` is the band's width direction `∂X/∂t` at the edge midpoint
//! `s = (j + ½) L/N`. The band is an isometry whose centreline is a
//! geodesic (straight in the flat pieces, a helix on each bend cylinder),
//! so the start satisfies the ribbon's constraints up to discretisation.
//! Its width direction returns flipped (`∂X/∂t(L) = −∂X/∂t(0)`), matching
//! the Möbius closure of the model.

use latcon::embed::{EmbedError, Embedding, SadowskyBand};
use serde::{Deserialize, Serialize};

/// A start state and what it was built from.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RibbonStart {
    /// Unknowns (`3(N + E)` values: nodes, then directors); not recorded.
    #[serde(skip)]
    pub x: Vec<f64>,
    /// Bend radius `r` of the band (units of length).
    pub bend_radius: f64,
    /// `ρ = r/r_max`.
    pub rho: f64,
}

/// The start of a closed Möbius ribbon of `nodes` nodes on the band of
/// length `length`, width `width` and `r = ρ r_max`. Errors: those of
/// [`SadowskyBand::with_rho`] (`a = L/w ≤ √3`, `ρ ∉ (0, 1)`, bad lengths).
pub fn sadowsky_start(
    nodes: usize,
    length: f64,
    width: f64,
    rho: f64,
) -> Result<RibbonStart, EmbedError> {
    let band = SadowskyBand::with_rho(length, width, rho)?;
    let h = length / nodes as f64;
    let mut x = Vec::with_capacity(6 * nodes);
    for i in 0..nodes {
        x.extend(band.map([i as f64 * h, 0.0]));
    }
    for j in 0..nodes {
        let jac = band.jacobian([(j as f64 + 0.5) * h, 0.0]);
        x.extend([jac[0][1], jac[1][1], jac[2][1]]);
    }
    Ok(RibbonStart {
        x,
        bend_radius: band.radius(),
        rho: band.rho(),
    })
}

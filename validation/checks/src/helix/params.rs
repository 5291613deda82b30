//! The helix check's `[check]` keys: the isotropy sweep's and the
//! curvature fit's sizes, the free-edge strips (`max_rows`, `per_row`),
//! and their quick sizes (`[check.quick]`).

use serde::{Deserialize, Serialize};

use super::HelixParams;
use crate::params::{self as p, CheckParams};
use latcon_scene::keys::KeyInfo;
use latcon_scene::{key, Scene, SceneError};

/// `[check]` of a helix check scene (unset keys take
/// [`HelixParams::default`] / [`HelixParams::quick`]).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HelixKeys {
    /// Number of lattice angles `φ` over `[0, π/3)`.
    pub angles: Option<usize>,
    /// Number of radii (geometric between the curvature bounds).
    pub radii: Option<usize>,
    /// Smallest `r0/r`.
    pub min_curvature: Option<f64>,
    /// Largest `r0/r`.
    pub max_curvature: Option<f64>,
    /// Widest strip in rows `m` (strips of `m = 2, 4, …, max_rows`).
    pub max_rows: Option<usize>,
    /// Points per row `N_l` of the finite strips.
    pub per_row: Option<usize>,
    #[serde(default)]
    pub quick: HelixQuickKeys,
}

/// `[check.quick]` of a helix check scene.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HelixQuickKeys {
    /// Periodic patch side, replacing `mesh.side`.
    pub side: Option<usize>,
    pub angles: Option<usize>,
    pub radii: Option<usize>,
    pub max_rows: Option<usize>,
    pub per_row: Option<usize>,
}

const MAX_ROWS: KeyInfo = key!(
    "check.max_rows",
    None,
    Int,
    "power of two 8 ..= 256 (helix strips m = 2, 4, …)"
);
const PER_ROW: KeyInfo = key!(
    "check.per_row",
    None,
    Int,
    "integer 8 ..= 4096 (helix strips N_l)"
);
const QUICK_MAX_ROWS: KeyInfo = key!("check.quick.max_rows", None, Int, "power of two 8 ..= 256");
const QUICK_PER_ROW: KeyInfo = key!("check.quick.per_row", None, Int, "integer 8 ..= 4096");

impl CheckParams for HelixKeys {
    const KEYS: &'static [KeyInfo] = &[
        p::ANGLES,
        p::RADII,
        p::MIN_CURVATURE,
        p::MAX_CURVATURE,
        MAX_ROWS,
        PER_ROW,
        p::QUICK_SIDE,
        p::QUICK_ANGLES,
        p::QUICK_RADII,
        QUICK_MAX_ROWS,
        QUICK_PER_ROW,
    ];

    fn validate(&self, scene: &Scene, source: &str) -> Result<(), SceneError> {
        let keys = Self::KEYS;
        let q = &self.quick;
        p::bending_sizes(keys, source, self.angles, self.radii, q.angles, q.radii)?;
        p::power_of_two_rows(keys, source, "check.max_rows", self.max_rows)?;
        p::int_in(keys, source, "check.per_row", self.per_row, 8..=4096)?;
        p::power_of_two_rows(keys, source, "check.quick.max_rows", q.max_rows)?;
        p::int_in(keys, source, "check.quick.per_row", q.per_row, 8..=4096)?;
        p::quick_side(keys, scene, source, q.side)?;
        let d = HelixParams::default();
        p::curvature_range(
            keys,
            source,
            self.min_curvature,
            self.max_curvature,
            (d.min_curvature, d.max_curvature),
        )
    }
}

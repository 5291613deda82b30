//! The dilatation check's `[check]` keys: the strain magnitude, the
//! relaxed variant's largest side, and their quick sizes
//! (`[check.quick]`).

use serde::{Deserialize, Serialize};

use crate::params::{self as p, CheckParams};
use latcon_scene::keys::KeyInfo;
use latcon_scene::{key, Scene, SceneError};

/// `[check]` of a dilatation check scene (unset keys take
/// [`super::DilatationParams::default`] / `quick`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DilatationKeys {
    /// Largest strain magnitude.
    pub max_strain: Option<f64>,
    /// Largest patch side of the relaxed variant.
    pub relaxed_max_side: Option<usize>,
    #[serde(default)]
    pub quick: DilatationQuickKeys,
}

/// `[check.quick]` of a dilatation check scene.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DilatationQuickKeys {
    /// Largest patch side, replacing `mesh.side`.
    pub side: Option<usize>,
    pub relaxed_max_side: Option<usize>,
}

const RELAXED_MAX_SIDE: KeyInfo = key!(
    "check.relaxed_max_side",
    None,
    Int,
    "integer 3 ..= 2048 (dilatation, relaxed variant)"
);
const QUICK_RELAXED_MAX_SIDE: KeyInfo = key!(
    "check.quick.relaxed_max_side",
    None,
    Int,
    "integer 3 ..= 2048"
);

impl CheckParams for DilatationKeys {
    const KEYS: &'static [KeyInfo] = &[
        p::MAX_STRAIN,
        RELAXED_MAX_SIDE,
        p::QUICK_SIDE,
        QUICK_RELAXED_MAX_SIDE,
    ];

    fn validate(&self, scene: &Scene, source: &str) -> Result<(), SceneError> {
        let keys = Self::KEYS;
        let q = &self.quick;
        let (full, quick) = (self.relaxed_max_side, q.relaxed_max_side);
        p::int_in(keys, source, "check.relaxed_max_side", full, 3..=2048)?;
        p::int_in(
            keys,
            source,
            "check.quick.relaxed_max_side",
            quick,
            3..=2048,
        )?;
        p::quick_side(keys, scene, source, q.side)?;
        p::positive_at_most(keys, source, "check.max_strain", self.max_strain, 0.5)
    }
}

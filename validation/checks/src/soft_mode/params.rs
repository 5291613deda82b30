//! The soft-mode check's `[check]` keys: the resolution series' widest
//! band (`max_rows`), full and quick.

use serde::{Deserialize, Serialize};

use crate::params::{self as p, CheckParams};
use latcon_scene::keys::KeyInfo;
use latcon_scene::{key, Scene, SceneError};

/// `[check]` of a soft-mode check scene (unset: 16, quick 8).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SoftModeKeys {
    /// Widest band of the resolution series `m = 4, 6, 8, 12, 16, …`.
    pub max_rows: Option<usize>,
    #[serde(default)]
    pub quick: SoftModeQuickKeys,
}

/// `[check.quick]` of a soft-mode check scene.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SoftModeQuickKeys {
    pub max_rows: Option<usize>,
}

impl CheckParams for SoftModeKeys {
    const KEYS: &'static [KeyInfo] = &[
        key!(
            "check.max_rows",
            None,
            Int,
            "power of two 8 ..= 256 (the resolution series m = 4, 6, 8, 12, 16, …)"
        ),
        key!("check.quick.max_rows", None, Int, "power of two 8 ..= 256"),
    ];

    fn validate(&self, _scene: &Scene, source: &str) -> Result<(), SceneError> {
        let keys = Self::KEYS;
        p::power_of_two_rows(keys, source, "check.max_rows", self.max_rows)?;
        p::power_of_two_rows(keys, source, "check.quick.max_rows", self.quick.max_rows)
    }
}

//! The graphene check's `[check]` keys: the material's measured 2D
//! constants the mapping starts from (no quick variant: the arithmetic is
//! instant).

use serde::{Deserialize, Serialize};

use crate::params::{self as p, CheckParams};
use latcon_scene::keys::KeyInfo;
use latcon_scene::{key, Scene, SceneError};

/// `[check]` of a graphene check scene (unset keys take the cited values,
/// [`super::GrapheneParams::default`]).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GrapheneKeys {
    /// 2D Young's modulus `Y` (N/m).
    pub young_modulus: Option<f64>,
    /// 2D Poisson ratio `ν`.
    pub poisson_ratio: Option<f64>,
    /// Bending modulus `D` (N m).
    pub bending_modulus: Option<f64>,
    /// The paper's lower bound on the area modulus `μ_a` (N/m).
    pub area_modulus_bound: Option<f64>,
}

impl CheckParams for GrapheneKeys {
    const KEYS: &'static [KeyInfo] = &[
        key!(
            "check.young_modulus",
            None,
            Float,
            "finite, > 0 (N/m; graphene)"
        ),
        key!("check.poisson_ratio", None, Float, "-1 < ν < 1 (graphene)"),
        key!(
            "check.bending_modulus",
            None,
            Float,
            "finite, > 0 (N m; graphene)"
        ),
        key!(
            "check.area_modulus_bound",
            None,
            Float,
            "finite, > 0 (N/m; graphene)"
        ),
    ];

    fn validate(&self, _scene: &Scene, source: &str) -> Result<(), SceneError> {
        let keys = Self::KEYS;
        p::positive(keys, source, "check.young_modulus", self.young_modulus)?;
        p::positive(keys, source, "check.bending_modulus", self.bending_modulus)?;
        let bound = self.area_modulus_bound;
        p::positive(keys, source, "check.area_modulus_bound", bound)?;
        match self.poisson_ratio {
            Some(nu) if !(nu > -1.0 && nu < 1.0) => {
                Err(p::bad(keys, source, "check.poisson_ratio", nu))
            }
            _ => Ok(()),
        }
    }
}

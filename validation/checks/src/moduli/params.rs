//! The moduli check's `[check]` keys: the probes' sizes (`angles`,
//! `radii`, `strains`), the curvature and strain ranges, and their quick
//! sizes (`[check.quick]`).

use serde::{Deserialize, Serialize};

use crate::params::{self as p, CheckParams};
use latcon_moduli::ModuliParams;
use latcon_scene::keys::KeyInfo;
use latcon_scene::{Scene, SceneError};

/// `[check]` of a moduli check scene (unset keys take
/// [`ModuliParams::default`] / [`ModuliParams::quick`]).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModuliKeys {
    /// Number of lattice angles `φ` (cylinders and saddles).
    pub angles: Option<usize>,
    /// Number of radii per probe (geometric between the curvature bounds).
    pub radii: Option<usize>,
    /// Smallest `r0/r` (dimensionless curvature).
    pub min_curvature: Option<f64>,
    /// Largest `r0/r`.
    pub max_curvature: Option<f64>,
    /// Number of strain magnitudes (each used with both signs).
    pub strains: Option<usize>,
    /// Largest strain magnitude.
    pub max_strain: Option<f64>,
    #[serde(default)]
    pub quick: ModuliQuickKeys,
}

/// `[check.quick]` of a moduli check scene.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModuliQuickKeys {
    /// Periodic patch side, replacing `mesh.side`.
    pub side: Option<usize>,
    pub angles: Option<usize>,
    pub radii: Option<usize>,
    pub strains: Option<usize>,
}

impl CheckParams for ModuliKeys {
    const KEYS: &'static [KeyInfo] = &[
        p::ANGLES,
        p::RADII,
        p::MIN_CURVATURE,
        p::MAX_CURVATURE,
        p::STRAINS,
        p::MAX_STRAIN,
        p::QUICK_SIDE,
        p::QUICK_ANGLES,
        p::QUICK_RADII,
        p::QUICK_STRAINS,
    ];

    fn validate(&self, scene: &Scene, source: &str) -> Result<(), SceneError> {
        let keys = Self::KEYS;
        let q = &self.quick;
        p::bending_sizes(keys, source, self.angles, self.radii, q.angles, q.radii)?;
        p::int_in(
            keys,
            source,
            "check.strains",
            self.strains,
            p::MIN_STRAINS..=64,
        )?;
        p::int_in(
            keys,
            source,
            "check.quick.strains",
            q.strains,
            p::MIN_STRAINS..=64,
        )?;
        p::quick_side(keys, scene, source, q.side)?;
        let d = ModuliParams::default();
        p::curvature_range(
            keys,
            source,
            self.min_curvature,
            self.max_curvature,
            (d.min_curvature, d.max_curvature),
        )?;
        p::positive_at_most(keys, source, "check.max_strain", self.max_strain, 0.5)
    }
}

impl ModuliKeys {
    /// The measurement's parameters from the scene (`mesh.side`,
    /// `mesh.spacing`, `model.spring_stiffness` (`k_l`),
    /// `model.stretchability` (`kθ = k·k_l` in units `w = 1`)) and these
    /// keys.
    pub fn params(&self, scene: &Scene, quick: bool) -> ModuliParams {
        let base = if quick {
            ModuliParams::quick()
        } else {
            ModuliParams::default()
        };
        let q = &self.quick;
        ModuliParams {
            side: p::side(scene, quick, q.side, base.side),
            spacing: scene.mesh.spacing,
            k_l: scene.model.spring_stiffness,
            k_theta: scene.model.stretchability * scene.model.spring_stiffness,
            angles: p::pick(quick, q.angles, self.angles, base.angles),
            radii: p::pick(quick, q.radii, self.radii, base.radii),
            min_curvature: self.min_curvature.unwrap_or(base.min_curvature),
            max_curvature: self.max_curvature.unwrap_or(base.max_curvature),
            strains: p::pick(quick, q.strains, self.strains, base.strains),
            max_strain: self.max_strain.unwrap_or(base.max_strain),
            bending: scene.model.lattice_bending,
        }
    }
}

//! Builds the energy a scene names and reports its parts.
//!
//! Lives here: [`SceneModel`], the one place that maps `[model]` keys to
//! terms. A scene assembles only the terms it names (`terms = springs-only`
//! for the dilatation probes, `angular-only` for bending probes).

use latcon::energy::Energy;
use latcon::mesh::LatticeMesh;
use latcon_lattice::{LatticeEnergies, LatticeModel};
use serde::Serialize;

use crate::scene::{ModelKind, ModelSpec, Scene};

/// The model of a scene, ready to evaluate.
pub struct SceneModel {
    pub kind: ModelKind,
    pub lattice: LatticeModel,
    pub energy: Energy,
}

/// Energies of one configuration, for the summary.
#[derive(Debug, Clone, Serialize)]
pub struct EnergyReport {
    /// Lattice energies of the configuration (always reported, whatever
    /// model was minimised).
    pub lattice: LatticeEnergies,
    /// Every assembled term's weighted value.
    pub terms: Vec<latcon::energy::TermValue>,
    /// Value of the minimised energy.
    pub total: f64,
}

impl SceneModel {
    pub fn new(scene: &Scene, mesh: &LatticeMesh) -> Self {
        let spec: &ModelSpec = &scene.model;
        // k = kθ/(w² k_l)  ⇒  kθ = k w² k_l
        let width = mesh.grid.map(|g| g.width).unwrap_or(scene.mesh.width);
        let lattice = LatticeModel {
            spring_stiffness: spec.spring_stiffness,
            bending_stiffness: spec.stretchability * width * width * spec.spring_stiffness,
        };
        let energy = match spec.kind {
            ModelKind::Lattice => lattice.energy(mesh, spec.terms),
        };
        Self {
            kind: spec.kind,
            lattice,
            energy,
        }
    }

    /// Energies of positions `x`.
    pub fn report(&self, mesh: &LatticeMesh, x: &[f64]) -> EnergyReport {
        let terms = self.energy.term_values(x);
        EnergyReport {
            lattice: self.lattice.energies(mesh, x),
            total: terms.iter().map(|t| t.value).sum(),
            terms,
        }
    }
}

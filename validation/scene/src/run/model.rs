//! Builds the energy a scene names and reports its parts.
//!
//! Lives here: [`SceneModel`], the one place that maps `[model]` keys to
//! terms, and [`EnergyReport`]. A scene assembles only the terms it names
//! (`terms = springs-only` for dilatation probes, `angular-only` for bending
//! probes, `bending = none` / `stretching = none` for the continuum).
//!
//! Every report also evaluates the *other* model on the same positions
//! (lattice energies always; continuum vertex bending with both the `si` and
//! `lattice-exact` moduli on strip kinds), so each run is a cross-validation
//! of the two models on one shape.

use crate::run::error::RunError;
use latcon::energy::Energy;
use latcon::mesh::LatticeMesh;
use latcon_fem::{
    BendingDiscretisation, ContinuumModel, ContinuumRecord, ContinuumSpec, EnergySplit, ModuliSet,
    StretchingLaw,
};
use latcon_lattice::{LatticeEnergies, LatticeModel};
use serde::{Deserialize, Serialize};

use crate::mutant::{continuum_weights, lattice_split, Mutant};
use crate::{ModelKind, ModuliChoice, NamedModuli, Scene};

/// The model of a scene, ready to evaluate.
pub struct SceneModel {
    pub kind: ModelKind,
    /// Lattice constants (`k_l`, `kθ = k w² k_l`), used by both models.
    pub lattice: LatticeModel,
    /// The continuum model, when `model.kind = continuum`.
    pub continuum: Option<ContinuumModel>,
    /// The lattice energy, when `model.kind = lattice`.
    lattice_energy: Option<Energy>,
    /// The deliberately wrong model it was built under ([`crate::mutant`]).
    mutant: Option<Mutant>,
}

/// Continuum energies of a configuration, nondimensional like the paper's
/// (`Ψ = E/(k_l A)`), bending split into its `H²` and `K` parts.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ContinuumEnergies {
    /// Moduli set name (`si`, `lattice-exact`, `fitted`, `user`).
    pub moduli: String,
    pub bending: String,
    /// The membrane law of `psi_s` (`None`: no stretching term).
    pub stretching: Option<StretchingLaw>,
    pub split: EnergySplit,
    pub psi: f64,
    pub psi_s: f64,
    pub psi_b: f64,
    pub psi_b_h2: f64,
    pub psi_b_k: f64,
}

/// Energies of one configuration, for the summary.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct EnergyReport {
    /// Lattice energies of the configuration (whatever model was minimised).
    pub lattice: LatticeEnergies,
    /// The minimised continuum model's energies (continuum scenes).
    pub continuum: Option<ContinuumEnergies>,
    /// The continuum energies of the same positions, one per entry of
    /// [`CROSS`] in its order (strip kinds; vertex bending, named membrane
    /// laws, not the fem defaults).
    pub cross: Vec<ContinuumEnergies>,
    /// Every assembled term's weighted value.
    pub terms: Vec<latcon::energy::TermValue>,
    /// Value of the minimised energy.
    pub total: f64,
}

/// The continuum models every strip configuration is also evaluated with
/// ([`EnergyReport::cross`]): vertex bending with the SI's printed moduli
/// and the area law, with the `lattice-exact` moduli and the area law, and
/// with the `lattice-exact` moduli and St Venant–Kirchhoff
/// (`λ = μ_sh = √3k_l/4`).
pub const CROSS: [(ModuliSet, StretchingLaw); 3] = [
    (ModuliSet::Si, StretchingLaw::Area),
    (ModuliSet::LatticeExact, StretchingLaw::Area),
    (ModuliSet::LatticeExact, StretchingLaw::StVenantKirchhoff),
];

impl EnergyReport {
    /// The [`EnergyReport::cross`] entry of moduli `set` with membrane law
    /// `law` (one of [`CROSS`]), if it was evaluated.
    pub fn cross_of(&self, set: ModuliSet, law: StretchingLaw) -> Option<&ContinuumEnergies> {
        self.cross
            .iter()
            .find(|c| c.moduli == set.name() && c.stretching == Some(law))
    }
}

/// The fem moduli set a scene names.
pub fn moduli_set(choice: &ModuliChoice, lattice: &LatticeModel) -> Result<ModuliSet, RunError> {
    moduli_set_inner(choice, lattice).map_err(RunError::Model)
}

fn moduli_set_inner(choice: &ModuliChoice, lattice: &LatticeModel) -> Result<ModuliSet, String> {
    Ok(match choice {
        ModuliChoice::Named(NamedModuli::Si) => ModuliSet::Si,
        ModuliChoice::Named(NamedModuli::LatticeExact) => ModuliSet::LatticeExact,
        ModuliChoice::Named(NamedModuli::Fitted) => ModuliSet::Fitted(
            latcon_moduli::fitted::fitted_moduli(
                lattice.spring_stiffness,
                lattice.bending_stiffness,
            )
            .map_err(|e| e.to_string())?,
        ),
        ModuliChoice::Values(v) => ModuliSet::User(*v),
    })
}

/// The continuum model of `spec` on `mesh`, its terms weighted as `mutant`
/// makes them (the declared moduli when `None`).
fn build_continuum(
    mesh: &LatticeMesh,
    spec: &ContinuumSpec,
    mutant: Option<Mutant>,
) -> Result<ContinuumModel, String> {
    let declared = spec.moduli.moduli(spec.k_l, spec.k_theta);
    ContinuumModel::build_with_weights(mesh, spec, continuum_weights(mutant, declared))
        .map_err(|e| e.to_string())
}

impl SceneModel {
    /// The model `scene` names on `mesh`, built under `mutant` (`None`: the
    /// true model).
    pub fn new(
        scene: &Scene,
        mesh: &LatticeMesh,
        mutant: Option<Mutant>,
    ) -> Result<Self, RunError> {
        Self::build(scene, mesh, mutant).map_err(RunError::Model)
    }

    fn build(scene: &Scene, mesh: &LatticeMesh, mutant: Option<Mutant>) -> Result<Self, String> {
        let spec = &scene.model;
        // k = kθ/(w² k_l)  ⇒  kθ = k w² k_l
        let width = mesh.grid.map(|g| g.width).unwrap_or(scene.mesh.width);
        let lattice = LatticeModel::new(
            spec.spring_stiffness,
            spec.stretchability * width * width * spec.spring_stiffness,
        )
        .with_bending(spec.lattice_bending);
        let (lattice_energy, continuum) = match spec.kind {
            ModelKind::Lattice => (Some(lattice.energy(mesh, spec.terms)), None),
            ModelKind::Continuum => {
                let fem_spec = ContinuumSpec::new(
                    moduli_set(&spec.moduli, &lattice)?,
                    lattice.spring_stiffness,
                    lattice.bending_stiffness,
                )
                .with_bending(spec.bending)
                .with_stretching(spec.stretching)
                .with_gaussian_boundary(spec.gaussian_boundary);
                (None, Some(build_continuum(mesh, &fem_spec, mutant)?))
            }
            ModelKind::Ribbon => {
                return Err(
                    "model.kind = ribbon has no sheet energy; it runs through run::ribbon"
                        .to_string(),
                )
            }
        };
        Ok(Self {
            kind: spec.kind,
            lattice,
            continuum,
            lattice_energy,
            mutant,
        })
    }

    /// The minimised energy (lattice or continuum).
    pub fn energy(&self) -> &Energy {
        match (&self.lattice_energy, &self.continuum) {
            (Some(e), _) => e,
            (None, Some(c)) => c.energy(),
            (None, None) => unreachable!("a scene model has one energy"),
        }
    }

    /// The continuum model's record (moduli set with values, choices, terms).
    pub fn continuum_record(&self) -> Option<&ContinuumRecord> {
        self.continuum.as_ref().map(|c| c.record())
    }

    /// Energies of positions `x`.
    pub fn report(&self, mesh: &LatticeMesh, x: &[f64]) -> EnergyReport {
        let terms = self.energy().term_values(x);
        let scale = self.lattice.spring_stiffness * mesh.reference_area();
        let continuum = self
            .continuum
            .as_ref()
            .map(|c| continuum_energies(c, x, scale));
        let mut cross = Vec::new();
        if mesh.grid.is_some() {
            for (set, law) in CROSS {
                let spec = ContinuumSpec::new(
                    set,
                    self.lattice.spring_stiffness,
                    self.lattice.bending_stiffness,
                )
                .with_bending(Some(BendingDiscretisation::Vertex))
                .with_stretching(Some(law));
                if let Ok(c) = build_continuum(mesh, &spec, self.mutant) {
                    cross.push(continuum_energies(&c, x, scale));
                }
            }
        }
        EnergyReport {
            lattice: lattice_split(
                self.mutant,
                &self.lattice,
                mesh,
                self.lattice.energies(mesh, x),
            ),
            continuum,
            cross,
            total: terms.iter().map(|t| t.value).sum(),
            terms,
        }
    }
}

fn continuum_energies(c: &ContinuumModel, x: &[f64], scale: f64) -> ContinuumEnergies {
    let split = c.energy_split(x);
    let record = c.record();
    ContinuumEnergies {
        moduli: record.moduli.set.clone(),
        bending: record.bending.map_or("none", |b| b.name()).into(),
        stretching: record.stretching,
        psi: split.total / scale,
        psi_s: split.stretching / scale,
        psi_b: split.bending / scale,
        psi_b_h2: split.bending_h2 / scale,
        psi_b_k: split.bending_k / scale,
        split,
    }
}

//! The lattice model on a [`LatticeMesh`]: which terms, which moduli, and
//! the paper's nondimensional energies.
//!
//! Lives here: [`LatticeModel`] (`k_l`, `kθ`), [`LatticeTerms`] (a scene
//! builds only the terms it names) and [`LatticeEnergies`] (`E_s`, `E_b`,
//! `Ψ = E/(k_l A)`, `Ψ_s`, `Ψ_b`, DESIGN §2).

use latcon::energy::Energy;
use latcon::mesh::lattice_mesh::LineDirection;
use latcon::mesh::LatticeMesh;
use latcon::mutant::{self, Mutant};

use crate::angular_springs::AngularSprings;
use crate::springs::Springs;

/// Name of the springs term.
pub const SPRINGS: &str = "springs";
/// Name of the angular-springs term.
pub const ANGULAR_SPRINGS: &str = "angular-springs";

/// [`LatticeModel::angular_weight`] under an explicit `mutant`.
pub fn angular_weight_with(
    bending_stiffness: f64,
    direction: LineDirection,
    mutant: Option<Mutant>,
) -> f64 {
    match mutant {
        Some(Mutant::AngularStiffness) => 1.01 * bending_stiffness,
        Some(Mutant::AngularStiffnessAlongX) if direction == LineDirection::D0 => {
            1.01 * bending_stiffness
        }
        _ => bending_stiffness,
    }
}

/// Lattice moduli: linear spring stiffness `k_l` and angular `kθ`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LatticeModel {
    /// `k_l` (energy / length²).
    pub spring_stiffness: f64,
    /// `kθ` (energy / rad²).
    pub bending_stiffness: f64,
}

/// Which lattice terms an energy contains.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LatticeTerms {
    /// Linear and angular springs (the paper's model).
    All,
    /// Linear springs only (dilatation and shear probes).
    SpringsOnly,
    /// Angular springs only (bending probes on prescribed embeddings).
    AngularOnly,
}

/// Energies of a lattice configuration, raw and nondimensional.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LatticeEnergies {
    /// `E_s = (k_l/2) Σ (r − r0)²`.
    pub stretching: f64,
    /// `E_b = (kθ/2) Σ (θ − π)²`.
    pub bending: f64,
    /// Reference area `A` (= `L w` on a strip).
    pub reference_area: f64,
    /// `Ψ = (E_s + E_b)/(k_l A)`.
    pub psi: f64,
    /// `Ψ_s = E_s/(k_l A)`.
    pub psi_s: f64,
    /// `Ψ_b = E_b/(k_l A)`.
    pub psi_b: f64,
}

impl LatticeModel {
    /// The paper's units: `w = 1`, `k_l = 1`, `kθ = k` (stretchability).
    pub fn from_stretchability(stretchability: f64) -> Self {
        Self {
            spring_stiffness: 1.0,
            bending_stiffness: stretchability,
        }
    }

    /// Stretchability `k = kθ / (w² k_l)` (paper eq. nondimParam_01).
    pub fn stretchability(&self, width: f64) -> f64 {
        self.bending_stiffness / (width * width * self.spring_stiffness)
    }

    /// Weight of the springs term: `k_l`.
    pub fn spring_weight(&self) -> f64 {
        self.spring_stiffness
    }

    /// Weight of an angular spring along lattice direction `direction`:
    /// `kθ` (unless a stiffness mutant is in effect, [`latcon::mutant`]).
    pub fn angular_weight(&self, direction: LineDirection) -> f64 {
        angular_weight_with(self.bending_stiffness, direction, mutant::active())
    }

    /// The lattice energy on `mesh` with the named terms. Term names are
    /// `"springs"` (weight `k_l`) and `"angular-springs"` (weight `kθ`; one
    /// term per distinct weight, so an anisotropic mutant adds a second).
    pub fn energy(&self, mesh: &LatticeMesh, terms: LatticeTerms) -> Energy {
        let mut e = Energy::new(mesh.n_vertices());
        if terms != LatticeTerms::AngularOnly {
            e.add_term(
                self.spring_weight(),
                Box::new(Springs::new(
                    mesh.mesh.edges().to_vec(),
                    mesh.rest.edge_lengths.clone(),
                )),
            );
        }
        if terms != LatticeTerms::SpringsOnly {
            let mut groups: Vec<(f64, Vec<[usize; 3]>)> = Vec::new();
            for (t, &d) in mesh.triplets.iter().zip(&mesh.triplet_direction) {
                let w = self.angular_weight(d);
                match groups.iter_mut().find(|(gw, _)| *gw == w) {
                    Some((_, g)) => g.push(*t),
                    None => groups.push((w, vec![*t])),
                }
            }
            for (w, g) in groups {
                e.add_term(w, Box::new(AngularSprings::new(g)));
            }
        }
        e
    }

    /// Stretching and bending energies of positions `x` (`3V`) on `mesh`.
    pub fn energies(&self, mesh: &LatticeMesh, x: &[f64]) -> LatticeEnergies {
        let values = self.energy(mesh, LatticeTerms::All).term_values(x);
        let sum = |name: &str| -> f64 {
            values
                .iter()
                .filter(|t| t.name == name)
                .map(|t| t.value)
                .sum()
        };
        let bending = if mutant::is_active(Mutant::BendingTermMisnamed) {
            "angular-spring"
        } else {
            ANGULAR_SPRINGS
        };
        self.nondimensionalise(mesh, sum(SPRINGS), sum(bending))
    }

    /// Nondimensional energies from raw `E_s`, `E_b` on `mesh`.
    pub fn nondimensionalise(
        &self,
        mesh: &LatticeMesh,
        stretching: f64,
        bending: f64,
    ) -> LatticeEnergies {
        let area = mesh.reference_area();
        let scale = self.spring_stiffness * area;
        LatticeEnergies {
            stretching,
            bending,
            reference_area: area,
            psi: (stretching + bending) / scale,
            psi_s: stretching / scale,
            psi_b: bending / scale,
        }
    }
}

//! The lattice model on a [`LatticeMesh`]: which terms, which moduli, and
//! the paper's nondimensional energies.
//!
//! Lives here: [`LatticeModel`] (`k_l`, `kθ`), [`LatticeTerms`] (a scene
//! builds only the terms it names) and [`LatticeEnergies`] (`E_s`, `E_b`,
//! `Ψ = E/(k_l A)`, `Ψ_s`, `Ψ_b`, docs/design.md §2).

use latcon::energy::{Energy, PartSums};
use latcon::mesh::LatticeMesh;

use crate::bending::LatticeBending;
use crate::springs::Springs;

/// Lattice moduli: linear spring stiffness `k_l` and bending `kθ`, and the
/// bending interaction they weight.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LatticeModel {
    /// `k_l` (energy / length²).
    pub spring_stiffness: f64,
    /// `kθ` (energy / rad² for the angular springs).
    pub bending_stiffness: f64,
    /// The bending interaction (default: the paper's angular springs).
    #[serde(default)]
    pub bending: LatticeBending,
}

/// Which lattice terms an energy contains.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LatticeTerms {
    /// Linear and angular springs (the paper's model).
    All,
    /// Linear springs only (dilatation and shear probes).
    SpringsOnly,
    /// The bending interaction only (bending probes on prescribed
    /// embeddings); `angular-only` is accepted for it.
    #[serde(alias = "angular-only")]
    BendingOnly,
}

impl LatticeTerms {
    /// Every choice, in a fixed order.
    pub const ALL: [LatticeTerms; 3] = [Self::All, Self::SpringsOnly, Self::BendingOnly];

    /// The scene name (as in serde): `all`, `springs-only`, `bending-only`.
    pub fn name(self) -> &'static str {
        match self {
            LatticeTerms::All => "all",
            LatticeTerms::SpringsOnly => "springs-only",
            LatticeTerms::BendingOnly => "bending-only",
        }
    }
}

/// Energies of a lattice configuration, raw and nondimensional.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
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
        Self::new(1.0, stretchability)
    }

    /// Stretchability `k = kθ / (w² k_l)` (paper eq. nondimParam_01).
    pub fn stretchability(&self, width: f64) -> f64 {
        self.bending_stiffness / (width * width * self.spring_stiffness)
    }

    /// The paper's angular-spring lattice with `k_l`, `kθ`.
    pub fn new(spring_stiffness: f64, bending_stiffness: f64) -> Self {
        Self {
            spring_stiffness,
            bending_stiffness,
            bending: LatticeBending::Angular,
        }
    }

    /// The same stiffnesses with another bending interaction.
    pub fn with_bending(self, bending: LatticeBending) -> Self {
        Self { bending, ..self }
    }

    /// The lattice energy on `mesh` with the named terms: `"springs"`
    /// (weight `k_l`) and the bending interaction's term (weight `kθ`
    /// times its per-stencil factor; one term per distinct factor).
    pub fn energy(&self, mesh: &LatticeMesh, terms: LatticeTerms) -> Energy {
        let mut e = Energy::new(mesh.n_vertices());
        if terms != LatticeTerms::BendingOnly {
            for (w, springs) in springs_by_stiffness(mesh) {
                e.add_term(w * self.spring_stiffness, Box::new(springs));
            }
        }
        if terms != LatticeTerms::SpringsOnly {
            for (w, term) in (self.bending.entry().terms)(mesh) {
                e.add_term(w * self.bending_stiffness, term);
            }
        }
        e
    }

    /// Stretching and bending energies of positions `x` (`3V`) on `mesh`.
    /// Every term lands in `E_s` or `E_b` by its role ([`TermRole::part`]),
    /// so `E_s + E_b` is the whole energy.
    pub fn energies(&self, mesh: &LatticeMesh, x: &[f64]) -> LatticeEnergies {
        let values = self.energy(mesh, LatticeTerms::All).term_values(x);
        let parts = PartSums::of(values.iter().map(|t| (t.role, t.value)));
        self.nondimensionalise(mesh, parts.stretching, parts.bending)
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

/// The linear springs of `mesh`, one [`Springs`] term per distinct relative
/// stiffness (`rest.edge_stiffness`; one term on the homogeneous lattice),
/// each with that stiffness as its weight factor.
fn springs_by_stiffness(mesh: &LatticeMesh) -> Vec<(f64, Springs)> {
    let mut groups: Vec<(f64, Vec<[usize; 2]>, Vec<f64>)> = Vec::new();
    let edges = mesh.mesh.edges();
    for ((e, &l), &w) in edges
        .iter()
        .zip(&mesh.rest.edge_lengths)
        .zip(&mesh.rest.edge_stiffness)
    {
        match groups.iter_mut().find(|(gw, _, _)| *gw == w) {
            Some((_, g, r)) => {
                g.push(*e);
                r.push(l);
            }
            None => groups.push((w, vec![*e], vec![l])),
        }
    }
    groups
        .into_iter()
        .map(|(w, g, r)| (w, Springs::new(g, r)))
        .collect()
}

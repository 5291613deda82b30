//! The continuum model assembled on a lattice mesh: which bending
//! discretisation, which membrane law, which moduli.
//!
//! Lives here: [`ContinuumSpec`] (the choices; serde, so scenes can carry
//! it), [`ContinuumModel`] (the resulting [`Energy`] plus a record of what
//! was used) and the per-vertex energy bookkeeping for fields.
//!
//! Terms and weights (names are what [`Energy::term_values`] reports):
//!
//! | term | kernel value | weight |
//! | --- | --- | --- |
//! | `bending-H2` | `∫H² dA` per vertex or triangle | `2μ` |
//! | `bending-K` | `∫K dA` per vertex or triangle | `μ̄` |
//! | `stretching-<law>` | `A0 W(C)` per triangle | `1` (moduli inside) |

use latcon::energy::{Energy, EnergyPart, PartSums, TermRole, TermValue};
use latcon::geometry::triangle_area_2d;
use latcon::mesh::LatticeMesh;

use crate::bending::{BendingDiscretisation, GaussianBoundary};
use crate::moduli::{Moduli, ModuliRecord, ModuliSet};
use crate::stretching::StretchingLaw;
use crate::FemError;

/// Name of the mean-curvature bending term.
pub const BENDING_H2: &str = "bending-H2";
/// Name of the Gaussian-curvature bending term.
pub const BENDING_K: &str = "bending-K";

/// What a continuum model is made of.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub struct ContinuumSpec {
    /// Where the moduli come from.
    pub moduli: ModuliSet,
    /// Lattice spring stiffness `k_l` (energy/length²; 1 in the SI units).
    pub k_l: f64,
    /// Lattice angular stiffness `kθ` (energy; `k` in the SI units).
    pub k_theta: f64,
    /// Bending discretisation, or none (a stretching-only model).
    pub bending: Option<BendingDiscretisation>,
    /// Membrane law, or none (a bending-only model).
    pub stretching: Option<StretchingLaw>,
    /// Boundary treatment of the vertex-based `K` term (ignored by the
    /// shape-operator discretisation).
    #[serde(default)]
    pub gaussian_boundary: GaussianBoundary,
}

impl ContinuumSpec {
    /// Vertex bending and the area law with `moduli` for `(k_l, kθ)`: the
    /// SI's continuum model.
    pub fn new(moduli: ModuliSet, k_l: f64, k_theta: f64) -> Self {
        Self {
            moduli,
            k_l,
            k_theta,
            bending: Some(BendingDiscretisation::Vertex),
            stretching: Some(StretchingLaw::Area),
            gaussian_boundary: GaussianBoundary::default(),
        }
    }
    pub fn with_bending(mut self, bending: Option<BendingDiscretisation>) -> Self {
        self.bending = bending;
        self
    }
    pub fn with_stretching(mut self, stretching: Option<StretchingLaw>) -> Self {
        self.stretching = stretching;
        self
    }
    pub fn with_gaussian_boundary(mut self, b: GaussianBoundary) -> Self {
        self.gaussian_boundary = b;
        self
    }
}

/// One term of a built model: its name and weight.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TermRecord {
    pub name: String,
    pub weight: f64,
}

/// What a model was built from (for reports): the spec's choices, the
/// moduli set with every value, and the terms with their weights.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ContinuumRecord {
    pub moduli: ModuliRecord,
    pub bending: Option<BendingDiscretisation>,
    pub stretching: Option<StretchingLaw>,
    pub gaussian_boundary: GaussianBoundary,
    pub terms: Vec<TermRecord>,
}

/// Energies of a state, split as the reports need them (weighted values):
/// `stretching + bending = total` up to rounding, whatever terms a model
/// has ([`split`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EnergySplit {
    /// `2μ ∫H² dA`.
    pub bending_h2: f64,
    /// `μ̄ ∫K dA`.
    pub bending_k: f64,
    /// Sum of the two.
    pub bending: f64,
    /// Membrane energy.
    pub stretching: f64,
    pub total: f64,
}

/// How a term's stencil values are attributed to vertices (fields).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Attribution {
    /// Stencil `[v, ring…]`: all to `v`.
    Centre,
    /// Stencil `[p0, p1, p2, …]`: a third to each of the face's vertices.
    Face,
}

/// A continuum energy on a lattice mesh, with its record.
pub struct ContinuumModel {
    energy: Energy,
    record: ContinuumRecord,
    moduli: Moduli,
    attribution: Vec<Attribution>,
    /// Reference (barycentric) area per vertex: a third of each incident
    /// face's rest area.
    vertex_rest_area: Vec<f64>,
}

impl ContinuumModel {
    /// Builds the terms `spec` asks for on `lattice` (its connectivity and
    /// its per-face rest shapes `rest.face_reference`).
    pub fn build(lattice: &LatticeMesh, spec: &ContinuumSpec) -> Result<Self, FemError> {
        Self::build_with_weights(lattice, spec, spec.moduli.moduli(spec.k_l, spec.k_theta))
    }

    /// [`ContinuumModel::build`] with the terms weighted by `moduli`
    /// instead of the values of `spec`'s set; the record's moduli still
    /// declare `spec`'s set and values (its term list shows the weights
    /// used). For a caller that builds a model
    /// differing from its declaration on purpose — the validation layer's
    /// deliberately wrong models, which a check must catch by measuring
    /// the energy, not by reading the record.
    pub fn build_with_weights(
        lattice: &LatticeMesh,
        spec: &ContinuumSpec,
        moduli: Moduli,
    ) -> Result<Self, FemError> {
        let mesh = &lattice.mesh;
        let mut energy = Energy::new(mesh.n_vertices());
        let mut attribution = Vec::new();
        if let Some(b) = spec.bending {
            let terms = b.build(mesh, spec.gaussian_boundary)?;
            energy.add_term(2.0 * moduli.splay, terms.mean);
            energy.add_term(moduli.saddle_splay, terms.gaussian);
            let a = if terms.per_vertex {
                Attribution::Centre
            } else {
                Attribution::Face
            };
            attribution.extend([a, a]);
        }
        if let Some(law) = spec.stretching {
            energy.add_term(1.0, law.build(mesh, &lattice.rest.face_reference, &moduli)?);
            attribution.push(Attribution::Face);
        }
        let mut vertex_rest_area = vec![0.0; mesh.n_vertices()];
        for (f, r) in mesh.faces().iter().zip(&lattice.rest.face_reference) {
            let a = triangle_area_2d(r) / 3.0;
            for &v in f {
                vertex_rest_area[v] += a;
            }
        }
        let record = ContinuumRecord {
            moduli: spec.moduli.record(spec.k_l, spec.k_theta),
            bending: spec.bending,
            stretching: spec.stretching,
            gaussian_boundary: spec.gaussian_boundary,
            terms: energy
                .terms()
                .iter()
                .map(|t| TermRecord {
                    name: t.term.name().to_string(),
                    weight: t.weight,
                })
                .collect(),
        };
        Ok(Self {
            energy,
            record,
            moduli,
            attribution,
            vertex_rest_area,
        })
    }

    pub fn energy(&self) -> &Energy {
        &self.energy
    }
    pub fn into_energy(self) -> Energy {
        self.energy
    }
    pub fn record(&self) -> &ContinuumRecord {
        &self.record
    }
    pub fn moduli(&self) -> &Moduli {
        &self.moduli
    }

    /// Weighted energies at `x`, split into bending (`H²`, `K`) and
    /// stretching.
    pub fn energy_split(&self, x: &[f64]) -> EnergySplit {
        split(&self.energy.term_values(x))
    }

    /// Per-vertex energy of every term at `x` (weighted), in term order:
    /// vertex stencils go to their centre, triangle stencils a third to each
    /// corner. Each field sums to the term's value.
    pub fn vertex_energies(&self, x: &[f64]) -> Vec<(String, Vec<f64>)> {
        let n = self.energy.n_vertices();
        self.energy
            .terms()
            .iter()
            .enumerate()
            .map(|(t, wt)| {
                let mut field = vec![0.0; n];
                for (s, v) in self.energy.stencil_values(t, x).into_iter().enumerate() {
                    let st = wt.term.stencil(s);
                    match self.attribution[t] {
                        Attribution::Centre => field[st[0]] += wt.weight * v,
                        Attribution::Face => {
                            for &p in &st[..3] {
                                field[p] += wt.weight * v / 3.0;
                            }
                        }
                    }
                }
                (wt.term.name().to_string(), field)
            })
            .collect()
    }

    /// Per-vertex energy densities (energy per unit *reference* area, the
    /// vertex's barycentric share of the rest area), per term, plus
    /// `"bending"` (the two bending terms) and `"total"`.
    pub fn vertex_energy_densities(&self, x: &[f64]) -> Vec<(String, Vec<f64>)> {
        let per_term = self.vertex_energies(x);
        let n = self.energy.n_vertices();
        let mut bending = vec![0.0; n];
        let mut total = vec![0.0; n];
        let mut out = Vec::new();
        for ((name, field), term) in per_term.into_iter().zip(self.energy.terms()) {
            let dens: Vec<f64> = field
                .iter()
                .zip(&self.vertex_rest_area)
                .map(|(e, a)| e / a)
                .collect();
            for v in 0..n {
                if term.term.role().part() == EnergyPart::Bending {
                    bending[v] += dens[v];
                }
                total[v] += dens[v];
            }
            out.push((name, dens));
        }
        out.push(("bending".to_string(), bending));
        out.push(("total".to_string(), total));
        out
    }

    /// Barycentric rest area of every vertex.
    pub fn vertex_rest_areas(&self) -> &[f64] {
        &self.vertex_rest_area
    }
}

/// Splits weighted term values by role into [`EnergySplit`]: every term
/// lands in `stretching` or `bending` by [`TermRole::part`] (names play no
/// part), the bending part further into its `H²` and `K` roles.
pub fn split(values: &[TermValue]) -> EnergySplit {
    let of_role = |role: TermRole| -> f64 {
        values
            .iter()
            .filter(|t| t.role == role)
            .map(|t| t.value)
            .sum()
    };
    let parts = PartSums::of(values.iter().map(|t| (t.role, t.value)));
    EnergySplit {
        bending_h2: of_role(TermRole::BendingMeanCurvature),
        bending_k: of_role(TermRole::BendingGaussian),
        bending: parts.bending,
        stretching: parts.stretching,
        total: values.iter().map(|t| t.value).sum(),
    }
}

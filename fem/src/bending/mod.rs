//! Bending energies `∫ (2μH² + μ̄K) dA`: two discretisations of the same
//! functional, each split into an `H²` term and a `K` term so the two parts
//! can be weighted (`2μ`, `μ̄`) and reported separately.
//!
//! * [`vertex`] — DDG, per vertex: cotangent Laplacian and mixed Voronoi
//!   areas (Meyer et al. 2003), angle defects. Stencil: a vertex and its
//!   ordered one-ring.
//! * [`shape_operator`] — per triangle: a discrete shape operator from the
//!   hinge angles on the triangle's three edges (Grinspun et al. 2003,
//!   2006). Stencil: a triangle and the up-to-three vertices across its
//!   edges.
//!
//! The second exists to separate discretisation error from model error:
//! where both agree with each other but not with the lattice, the model
//! (the moduli) is wrong, not the discretisation.
//!
//! Every kernel orients its stencil locally (ring order, face order); the
//! energies are even in that orientation, so no global orientation is
//! needed and the Möbius band is handled like any other mesh.

pub mod shape_operator;
pub mod vertex;

use latcon::energy::Term;
use latcon::mesh::TriMesh;

use crate::FemError;

/// Which bending discretisation a continuum model uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BendingDiscretisation {
    /// Vertex-based DDG ([`vertex`]).
    Vertex,
    /// Triangle-based discrete shape operator ([`shape_operator`]).
    ShapeOperator,
}

/// A discretisation's two terms on a mesh.
pub struct BendingTerms {
    /// `∫H² dA` (weighted `2μ` by the model).
    pub mean: Box<dyn Term>,
    /// `∫K dA` (weighted `μ̄`).
    pub gaussian: Box<dyn Term>,
    /// Whether a stencil's value belongs to its first vertex (`true`:
    /// vertex stencils) or is shared by the first three (a face).
    pub per_vertex: bool,
}

/// What a discretisation supplies: its scene name and its terms.
pub struct BendingEntry {
    pub name: &'static str,
    pub build: fn(&TriMesh, GaussianBoundary) -> Result<BendingTerms, FemError>,
}

impl BendingDiscretisation {
    pub const ALL: [BendingDiscretisation; 2] = [Self::Vertex, Self::ShapeOperator];

    /// The registration: one line per discretisation. Adding one: its file
    /// (two [`Term`]s), a variant here, its line below.
    pub fn entry(self) -> BendingEntry {
        match self {
            Self::Vertex => vertex::entry(),
            Self::ShapeOperator => shape_operator::entry(),
        }
    }

    /// `vertex` or `shape-operator`.
    pub fn name(&self) -> &'static str {
        self.entry().name
    }

    /// The two terms on `mesh` (`boundary`: what the vertex `K` term does
    /// at boundary vertices; ignored by triangle-based discretisations).
    pub fn build(
        self,
        mesh: &TriMesh,
        boundary: GaussianBoundary,
    ) -> Result<BendingTerms, FemError> {
        (self.entry().build)(mesh, boundary)
    }
}

impl std::str::FromStr for BendingDiscretisation {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|b| b.name() == s)
            .ok_or_else(|| {
                format!(
                    "unknown bending discretisation '{s}' (expected 'vertex' or 'shape-operator')"
                )
            })
    }
}

/// What the vertex-based Gaussian-curvature term does at boundary vertices.
///
/// The discrete `∫K dA` is the sum of angle defects. At an interior vertex
/// the defect is `2π − Σθ`; at a boundary vertex `π − Σθ` is the turning
/// angle of the boundary (geodesic curvature), not Gaussian curvature. By
/// discrete Gauss–Bonnet the sum of all defects is `2πχ`, a constant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GaussianBoundary {
    /// Only interior vertices carry `K` (the default): `∫K dA ≈ Σ_interior
    /// (2π − Σθ) = 2πχ − Σ_boundary (π − Σθ)`. On a free-boundary sheet
    /// this energy is a boundary effect; it has forces on boundary
    /// vertices and their neighbours only.
    #[default]
    Interior,
    /// Boundary vertices also carry `π − Σθ`: the term is then exactly
    /// `2πχ` (`μ̄ · 2πχ` weighted), constant, with zero gradient and
    /// Hessian — the continuum statement `∫K dA + ∮κ_g ds = 2πχ`.
    WithBoundaryDefect,
}

impl GaussianBoundary {
    /// Every choice, in a fixed order.
    pub const ALL: [GaussianBoundary; 2] = [Self::Interior, Self::WithBoundaryDefect];

    /// The scene name (as in serde): `interior`, `with-boundary-defect`.
    pub fn name(self) -> &'static str {
        match self {
            GaussianBoundary::Interior => "interior",
            GaussianBoundary::WithBoundaryDefect => "with-boundary-defect",
        }
    }
}

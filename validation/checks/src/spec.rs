//! A check scene's `[check]` section: which check, its parameters, the
//! quick report's sizes ([`CheckSpec`], [`QuickCheckSpec`], [`CheckKind`]).
//! The keys and their ranges are [`super::scene::CHECK_KEYS`].

use serde::{Deserialize, Serialize};

/// Which numerical check a check scene runs, and its parameters.
///
/// Every parameter is optional; the check's own defaults (documented on its
/// `…Params` struct) fill the rest. `[check.quick]` overrides sizes for the
/// quick report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CheckSpec {
    pub kind: CheckKind,
    /// Number of lattice angles `φ` (moduli: cylinders and saddles; helix:
    /// the isotropy sweep over `[0, π/3)`).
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
    /// Helix: widest strip in rows `m` (strips of `m = 2, 4, …, max_rows`).
    pub max_rows: Option<usize>,
    /// Helix: points per row `N_l` of the finite strips.
    pub per_row: Option<usize>,
    /// Dilatation: largest patch side of the relaxed variant.
    pub relaxed_max_side: Option<usize>,
    /// Graphene: 2D Young's modulus `Y` (N/m).
    pub young_modulus: Option<f64>,
    /// Graphene: 2D Poisson ratio `ν`.
    pub poisson_ratio: Option<f64>,
    /// Graphene: bending modulus `D` (N m).
    pub bending_modulus: Option<f64>,
    /// Graphene: the paper's lower bound on the area modulus `μ_a` (N/m).
    pub area_modulus_bound: Option<f64>,
    #[serde(default)]
    pub quick: QuickCheckSpec,
}

/// Sizes of the quick variant of a check (`[check.quick]`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QuickCheckSpec {
    /// Periodic patch side (moduli, helix) or largest patch side
    /// (dilatation), replacing `mesh.side`.
    pub side: Option<usize>,
    pub angles: Option<usize>,
    pub radii: Option<usize>,
    pub strains: Option<usize>,
    pub max_rows: Option<usize>,
    pub per_row: Option<usize>,
    pub relaxed_max_side: Option<usize>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CheckKind {
    Moduli,
    Helix,
    Dilatation,
    Graphene,
    SoftMode,
    InextensibleLimit,
}

impl CheckKind {
    pub fn as_str(self) -> &'static str {
        match self {
            CheckKind::Moduli => "moduli",
            CheckKind::Helix => "helix",
            CheckKind::Dilatation => "dilatation",
            CheckKind::Graphene => "graphene",
            CheckKind::SoftMode => "soft-mode",
            CheckKind::InextensibleLimit => "inextensible-limit",
        }
    }
}

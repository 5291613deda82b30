//! The scene schema: one struct per TOML section, unknown keys rejected.
//!
//! Defaults are the values a computational-mechanics user expects (w = 1,
//! k_l = 1, gradient tolerance 1e-8); every default is written in the
//! the manual (docs/)'s scene-key table (generated from [`super::keys::KEYS`]).

use latcon::minimise::{Globalisation, LinearSolver, Method};
use latcon_fem::{BendingDiscretisation, Moduli, StretchingLaw};
use serde::{Deserialize, Serialize};

/// A whole scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Identifier used for output file names.
    pub name: String,
    /// One line for `latcon scenes`.
    #[serde(default)]
    pub description: String,
    pub mesh: MeshSpec,
    #[serde(default)]
    pub start: StartSpec,
    pub model: ModelSpec,
    #[serde(default)]
    pub minimiser: MinimiserSpec,
    #[serde(default)]
    pub output: OutputSpec,
    /// The ribbon model's parameters (`model.kind = ribbon`); not written
    /// when absent, so records of the sheet models are unchanged.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ribbon: Option<RibbonSceneSpec>,
}

/// `[ribbon]`: the inextensible ribbon (`latcon-ribbon`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RibbonSceneSpec {
    /// `sadowsky` (corrected narrow strip, default) or `wunderlich`.
    #[serde(default)]
    pub energy: latcon_ribbon::RibbonEnergy,
    /// Centreline nodes `N` (default 64).
    #[serde(default = "ribbon_nodes")]
    pub nodes: usize,
    /// Bending stiffness `D`; default the splay modulus `μ` of
    /// `model.moduli` (lattice-exact: `3√3kθ/4`).
    pub bending_stiffness: Option<f64>,
    /// Where Wunderlich's ruling parameter leaves `τ/κ`: `|τ| = c|κ|`
    /// (default 1, `latcon_ribbon::density::regularised_ruling_parameter`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ruling_switch: Option<f64>,
}

impl Default for RibbonSceneSpec {
    fn default() -> Self {
        Self {
            energy: latcon_ribbon::RibbonEnergy::default(),
            nodes: ribbon_nodes(),
            bending_stiffness: None,
            ruling_switch: None,
        }
    }
}

fn ribbon_nodes() -> usize {
    64
}

/// Mesh generator and its size.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshSpec {
    pub kind: MeshKind,
    /// Aspect ratio `a = L/w` (strip kinds). `N_l = round(a√3m/2)`.
    pub aspect_ratio: Option<f64>,
    /// Row gaps `m` (strip kinds; even for a Möbius band).
    pub rows: Option<usize>,
    /// Strip width `w` (strip kinds).
    #[serde(default = "one")]
    pub width: f64,
    /// Side `n` in lattice spacings (patch kinds).
    pub side: Option<usize>,
    /// Lattice spacing `r0` (patch kinds; strips derive it from `w` and `m`).
    #[serde(default = "one")]
    pub spacing: f64,
    /// The mesh file (`kind = file`): `.vtu`, `.vtk` or `.obj`; relative to
    /// the scene file's directory (resolved when the scene is loaded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path: Option<String>,
    /// The point field holding the reference (flat, or 3-D) coordinates
    /// (`kind = file`); `points` names the file's point coordinates.
    /// Default: the field `reference` if the file has it (latcon's own
    /// `.vtu`), else the points.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference_field: Option<String>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MeshKind {
    Strip,
    Annulus,
    Mobius,
    Triangle,
    Rhombus,
    Periodic,
    SingleTriangle,
    /// Read from `mesh.path`.
    File,
}

impl MeshKind {
    /// Every mesh generator, in a fixed order.
    pub const ALL: [MeshKind; 8] = [
        Self::Strip,
        Self::Annulus,
        Self::Mobius,
        Self::Triangle,
        Self::Rhombus,
        Self::Periodic,
        Self::SingleTriangle,
        Self::File,
    ];
    pub fn is_strip(self) -> bool {
        matches!(self, MeshKind::Strip | MeshKind::Annulus | MeshKind::Mobius)
    }
    pub fn as_str(self) -> &'static str {
        match self {
            MeshKind::Strip => "strip",
            MeshKind::Annulus => "annulus",
            MeshKind::Mobius => "mobius",
            MeshKind::Triangle => "triangle",
            MeshKind::Rhombus => "rhombus",
            MeshKind::Periodic => "periodic",
            MeshKind::SingleTriangle => "single-triangle",
            MeshKind::File => "file",
        }
    }
}

/// Initial shape.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartSpec {
    #[serde(default)]
    pub shape: StartShape,
    /// Sadowsky-type band: bend radius as a fraction of its maximum,
    /// `r = ρ r_max` (default 0.5).
    pub rho: Option<f64>,
    /// Sadowsky-type band: bend radius `r` in units of `w` (overrides `rho`).
    pub bend_radius: Option<f64>,
    /// Cylinder / sphere / saddle radius.
    pub radius: Option<f64>,
    /// Cylinder: lattice angle `φ` (radians) between the lattice and the
    /// wrap direction.
    #[serde(default)]
    pub lattice_angle: f64,
    /// Random perturbation amplitude added to every coordinate (units of `w`).
    #[serde(default)]
    pub perturbation: f64,
    /// Seed of the perturbation.
    #[serde(default)]
    pub seed: u64,
    /// Uniform scaling of the start about its centroid (before the
    /// perturbation): `< 1` compresses every spring of a stress-free
    /// start by `1/scale − 1` (the saddle scene in the docs/). Default 1,
    /// not written when 1 (scene records and sweep fingerprints of
    /// unscaled scenes are unchanged).
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub scale: f64,
    /// The start file (`shape = file`): `.vtu`, `.vtk`, `.obj` (its
    /// points) or a LAMMPS `.dump` (`id x y z`); relative to the scene
    /// file's directory. Default with `mesh.kind = file`: the mesh file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path: Option<String>,
}

impl Default for StartSpec {
    fn default() -> Self {
        Self {
            shape: StartShape::Flat,
            rho: None,
            bend_radius: None,
            radius: None,
            lattice_angle: 0.0,
            perturbation: 0.0,
            seed: 0,
            scale: 1.0,
            path: None,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum StartShape {
    #[default]
    Flat,
    Cylinder,
    Sphere,
    Saddle,
    Sadowsky,
    TwistedAnnulus,
    /// Positions read from `start.path`.
    File,
}

impl StartShape {
    /// Every initial shape, in a fixed order.
    pub const ALL: [StartShape; 7] = [
        Self::Flat,
        Self::Cylinder,
        Self::Sphere,
        Self::Saddle,
        Self::Sadowsky,
        Self::TwistedAnnulus,
        Self::File,
    ];
    pub fn as_str(self) -> &'static str {
        match self {
            StartShape::Flat => "flat",
            StartShape::Cylinder => "cylinder",
            StartShape::Sphere => "sphere",
            StartShape::Saddle => "saddle",
            StartShape::Sadowsky => "sadowsky",
            StartShape::TwistedAnnulus => "twisted-annulus",
            StartShape::File => "file",
        }
    }
}

/// Which model and its parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSpec {
    #[serde(default)]
    pub kind: ModelKind,
    /// Stretchability `k = kθ/(w² k_l)`.
    pub stretchability: f64,
    /// Linear spring stiffness `k_l` (default 1).
    #[serde(default = "one")]
    pub spring_stiffness: f64,
    /// Lattice terms to assemble: `all`, `springs-only`, `bending-only`
    /// (`angular-only` accepted).
    #[serde(default = "all_terms")]
    pub terms: latcon_lattice::LatticeTerms,
    /// The lattice's bending interaction (`angular`: the paper's angular
    /// springs; `dihedral`: Seung–Nelson dihedral springs).
    #[serde(default)]
    pub lattice_bending: latcon_lattice::LatticeBending,
    /// Continuum bending discretisation, or none (continuum model only;
    /// the registry's names, [`BendingDiscretisation::ALL`]).
    #[serde(default = "vertex_bending", with = "none_or")]
    pub bending: Option<BendingDiscretisation>,
    /// Continuum membrane law, or none (continuum model only; the
    /// registry's names, [`StretchingLaw::ALL`]). The default is St
    /// Venant–Kirchhoff: the SI's area law penalises only area change, so a
    /// sheet minimised with it alone has zero-energy shear modes (docs/,
    /// "Choices").
    #[serde(default = "stvk_stretching", with = "none_or")]
    pub stretching: Option<StretchingLaw>,
    /// Continuum moduli: `si`, `lattice-exact`, `fitted`, or a table of
    /// values (continuum model only).
    #[serde(default)]
    pub moduli: ModuliChoice,
    /// Boundary treatment of the Gaussian-curvature term (vertex bending).
    #[serde(default)]
    pub gaussian_boundary: latcon_fem::GaussianBoundary,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ModelKind {
    /// The spring lattice (paper eq. E_01).
    #[default]
    Lattice,
    /// The discrete-shell continuum model (`latcon-fem`).
    Continuum,
    /// The inextensible developable ribbon (`latcon-ribbon`), a 1-D model
    /// of the band's centreline (`[ribbon]`).
    Ribbon,
}

impl ModelKind {
    /// Every model.
    pub const ALL: [ModelKind; 3] = [Self::Lattice, Self::Continuum, Self::Ribbon];
    pub fn as_str(self) -> &'static str {
        match self {
            ModelKind::Lattice => "lattice",
            ModelKind::Continuum => "continuum",
            ModelKind::Ribbon => "ribbon",
        }
    }
}

/// Serde of an optional registry choice: `"none"` is `None`, anything
/// else the registered name.
mod none_or {
    use serde::de::IntoDeserializer;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<T: Serialize, S: Serializer>(v: &Option<T>, s: S) -> Result<S::Ok, S::Error> {
        match v {
            None => s.serialize_str("none"),
            Some(t) => t.serialize(s),
        }
    }

    pub fn deserialize<'de, T, D>(d: D) -> Result<Option<T>, D::Error>
    where
        T: Deserialize<'de>,
        D: Deserializer<'de>,
    {
        let name = String::deserialize(d)?;
        if name == "none" {
            return Ok(None);
        }
        T::deserialize(name.into_deserializer()).map(Some)
    }
}

fn vertex_bending() -> Option<BendingDiscretisation> {
    Some(BendingDiscretisation::Vertex)
}

fn stvk_stretching() -> Option<StretchingLaw> {
    Some(StretchingLaw::StVenantKirchhoff)
}

/// Moduli of the continuum model: a named set or explicit values.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ModuliChoice {
    Named(NamedModuli),
    /// Explicit values (absolute): the continuum model's own `Moduli`.
    Values(Moduli),
}

impl Default for ModuliChoice {
    fn default() -> Self {
        ModuliChoice::Named(NamedModuli::LatticeExact)
    }
}

impl ModuliChoice {
    pub fn name(&self) -> &'static str {
        match self {
            ModuliChoice::Named(NamedModuli::Si) => "si",
            ModuliChoice::Named(NamedModuli::LatticeExact) => "lattice-exact",
            ModuliChoice::Named(NamedModuli::Fitted) => "fitted",
            ModuliChoice::Values(_) => "user",
        }
    }
}

/// The named moduli sets (docs/design.md §6.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum NamedModuli {
    /// As printed in the SI: `μ = 3√3kθ/2`, `μ̄ = −√3kθ`, `μ_s = √3k_l/2`.
    Si,
    /// True-area derivation: `μ = 3√3kθ/4`, `μ̄ = −√3kθ/2`, `λ = μ_sh = √3k_l/4`.
    LatticeExact,
    /// Fitted to lattice probes by the validation harness.
    Fitted,
}

/// Minimiser choice and stopping criteria.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MinimiserSpec {
    /// The minimiser, or none: `none` evaluates the start without
    /// minimising (the core's names, [`Method::ALL`]).
    #[serde(default = "newton", with = "none_or")]
    pub method: Option<Method>,
    /// Stop when `‖∇E‖₂ ≤ gradient_tolerance` (units `k_l w`).
    #[serde(default = "gtol")]
    pub gradient_tolerance: f64,
    /// Stop on relative energy change (LAMMPS `etol`); 0 disables.
    #[serde(default)]
    pub energy_tolerance: f64,
    /// Iteration limit (default: 2000 for Newton, 200000 otherwise).
    pub max_iterations: Option<usize>,
    /// Newton's globalisation: `line-search` (default) or `trust-region`.
    #[serde(default)]
    pub globalisation: Globalisation,
    /// Newton's stretching corrector with arc search and extrapolation
    /// (models with a stretching part; default on).
    #[serde(default = "yes")]
    pub corrector: bool,
    /// Newton's internal stiffness homotopy (models with a stretching part;
    /// default on; recorded in the result's `minimiser.homotopy`).
    #[serde(default = "yes")]
    pub homotopy: bool,
    /// Factor by which Newton's shift falls after a full step (default
    /// 1000; 10 is the Newton of latcon ≤ the corrector's introduction).
    #[serde(default = "shift_decrease")]
    pub shift_decrease: f64,
    /// Newton's step solve: `auto` (default: direct below 7.5·10⁵ vertices,
    /// Krylov from there), `direct` (sparse Cholesky) or `krylov` (PCG with
    /// IC(0), inexact, little memory).
    #[serde(default)]
    pub linear_solver: LinearSolver,
}

impl Default for MinimiserSpec {
    fn default() -> Self {
        Self {
            method: newton(),
            gradient_tolerance: gtol(),
            energy_tolerance: 0.0,
            max_iterations: None,
            globalisation: Globalisation::default(),
            corrector: true,
            homotopy: true,
            shift_decrease: shift_decrease(),
            linear_solver: LinearSolver::default(),
        }
    }
}

impl MinimiserSpec {
    /// The method's name as in a scene: `none`, `cg`, `fire`, `lbfgs`,
    /// `newton`.
    pub fn method_name(&self) -> &'static str {
        self.method.map_or("none", Method::as_str)
    }
}

/// What to write.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Write the final shape as `.vtu`.
    #[serde(default = "yes")]
    pub vtu: bool,
    /// Keep the full per-iteration history in the JSON summary.
    #[serde(default = "yes")]
    pub history: bool,
}

impl Default for OutputSpec {
    fn default() -> Self {
        Self {
            vtu: true,
            history: true,
        }
    }
}

fn is_one(v: &f64) -> bool {
    *v == 1.0
}

fn one() -> f64 {
    1.0
}
fn yes() -> bool {
    true
}
fn shift_decrease() -> f64 {
    latcon::minimise::NewtonParams::default().shift_decrease
}
fn gtol() -> f64 {
    1e-8
}
fn newton() -> Option<Method> {
    Some(Method::Newton)
}
fn all_terms() -> latcon_lattice::LatticeTerms {
    latcon_lattice::LatticeTerms::All
}

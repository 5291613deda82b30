//! The ribbon model: its parameters, stencils and assembled energy.
//!
//! Lives here: [`RibbonSpec`] (energy, node count, length, width, bending
//! stiffness `D`, closure, penalty stiffnesses), [`Closure`],
//! [`RibbonModel`] (the core [`Energy`] over nodes and directors — the
//! objective minimisers see, its rigid modes turning the directors without
//! translating them) and
//! [`RibbonError`]. Unknowns (`x[3p + c]`): node `i` is point `i`
//! (`0 ≤ i < N`), the director of edge `j` (from node `j` to `j + 1`) is
//! point `N + j`.

use latcon::energy::Energy;
use serde::{Deserialize, Serialize};

use crate::terms::{BendingTerm, EdgeTerm, GeodesicTerm, Stencil};
use crate::RibbonEnergy;

/// How the centreline closes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Closure {
    /// A closed loop whose director returns flipped (`d_N ≡ −d_0`): a
    /// Möbius band.
    Mobius,
    /// A closed loop whose director returns to itself: an untwisted band.
    Orientable,
    /// An open chain (tests: closed-form shapes that do not close); only
    /// nodes with a full stencil carry energy.
    Open,
}

/// Stiffnesses of the penalties that hold the constraints, relative to the
/// bending scale `D w/2` (per unit `κ² ℓ` at `κ = 1/w`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Penalties {
    /// Geodesic curvature: `(C_g D w/2) Σ ℓ κ_g²`.
    pub geodesic: f64,
    /// Edge length: `(C_ℓ D w/2) Σ ℓ ε²/w²`.
    pub length: f64,
    /// Director gauge `(|d|² − 1)² + (d·t)²`, weight `(D w/2) ℓ/w²` per
    /// edge. The energy depends only on the projected unit director, so
    /// this term is zero at every minimum whatever its weight.
    pub gauge: f64,
}

impl Default for Penalties {
    fn default() -> Self {
        Self {
            geodesic: 1e6,
            length: 1e6,
            gauge: 1.0,
        }
    }
}

/// Everything that defines a ribbon.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RibbonSpec {
    pub energy: RibbonEnergy,
    /// Centreline nodes `N`.
    pub nodes: usize,
    /// Centreline length `L`.
    pub length: f64,
    /// Width `w`.
    pub width: f64,
    /// Bending stiffness `D` (per unit width; `D = μ` for the sheets).
    pub bending_stiffness: f64,
    pub closure: Closure,
    pub penalties: Penalties,
    /// Where Wunderlich's `η` leaves `τ/κ`: `|τ| = c|κ|`
    /// (`crate::density::regularised_ruling_parameter`; default 1, the
    /// corrected density's switch; scene key `ribbon.ruling_switch`).
    #[serde(default = "default_ruling_switch")]
    pub ruling_switch: f64,
}

fn default_ruling_switch() -> f64 {
    crate::density::DEFAULT_RULING_SWITCH
}

/// Smallest node count: Wunderlich's stencil spans five nodes, and a
/// closed loop needs them distinct.
pub const MIN_NODES: usize = 8;
/// Largest node count accepted (far beyond any converged run; bounds the
/// memory a scene can ask for).
pub const MAX_NODES: usize = 100_000;

/// A ribbon parameter out of range.
#[derive(Debug, Clone, PartialEq)]
pub enum RibbonError {
    NodesOutOfRange(usize),
    BadParameter { name: &'static str, value: f64 },
}

impl std::fmt::Display for RibbonError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RibbonError::NodesOutOfRange(n) => write!(
                f,
                "ribbon nodes = {n} is out of range; allowed: {MIN_NODES} ..= {MAX_NODES}"
            ),
            RibbonError::BadParameter { name, value } => {
                write!(f, "ribbon {name} = {value}; allowed: finite, > 0")
            }
        }
    }
}

impl std::error::Error for RibbonError {}

/// The assembled ribbon.
pub struct RibbonModel {
    spec: RibbonSpec,
    energy: Energy,
}

impl RibbonSpec {
    /// Number of edges (`N` closed, `N − 1` open).
    pub fn edges(&self) -> usize {
        match self.closure {
            Closure::Open => self.nodes - 1,
            _ => self.nodes,
        }
    }

    /// Rest length per edge (and per node) `ℓ = L/E`.
    pub fn edge_length(&self) -> f64 {
        self.length / self.edges() as f64
    }

    /// `D w/2`, the prefactor of the bending energy.
    pub fn bending_scale(&self) -> f64 {
        0.5 * self.bending_stiffness * self.width
    }

    fn check(&self) -> Result<(), RibbonError> {
        if !(MIN_NODES..=MAX_NODES).contains(&self.nodes) {
            return Err(RibbonError::NodesOutOfRange(self.nodes));
        }
        for (name, value) in [
            ("length", self.length),
            ("width", self.width),
            ("bending_stiffness", self.bending_stiffness),
            ("penalties.geodesic", self.penalties.geodesic),
            ("penalties.length", self.penalties.length),
            ("penalties.gauge", self.penalties.gauge),
            ("ruling_switch", self.ruling_switch),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(RibbonError::BadParameter { name, value });
            }
        }
        Ok(())
    }

    /// The director of unwrapped edge index `j` (may be `< 0` or `≥ E` on a
    /// closed loop): its point index and the sign it enters with.
    fn director(&self, j: isize) -> (usize, f64) {
        let e = self.edges() as isize;
        let wraps = j.div_euclid(e);
        let sign = match self.closure {
            Closure::Mobius if wraps % 2 != 0 => -1.0,
            _ => 1.0,
        };
        (self.nodes + j.rem_euclid(e) as usize, sign)
    }

    fn node(&self, i: isize) -> usize {
        i.rem_euclid(self.nodes as isize) as usize
    }

    /// Centres `i` whose stencil reaching `back` nodes before and `ahead`
    /// after exists.
    fn centres(&self, back: usize, ahead: usize) -> std::ops::Range<usize> {
        match self.closure {
            Closure::Open => back..self.nodes.saturating_sub(ahead),
            _ => 0..self.nodes,
        }
    }

    /// Stencil of nodes `i − r ..= i + r` and directors `i − r ..= i + r − 1`.
    pub(crate) fn node_stencil(&self, i: usize, r: isize) -> Stencil {
        let i = i as isize;
        let mut points = Vec::new();
        let mut signs = Vec::new();
        for k in -r..=r {
            points.push(self.node(i + k));
            signs.push(1.0);
        }
        for k in -r..r {
            let (p, s) = self.director(i + k);
            points.push(p);
            signs.push(s);
        }
        Stencil { points, signs }
    }
}

impl RibbonModel {
    /// Builds the energy. Errors: node count outside
    /// `MIN_NODES ..= MAX_NODES`, a non-positive or non-finite parameter.
    pub fn new(spec: RibbonSpec) -> Result<Self, RibbonError> {
        spec.check()?;
        let l = spec.edge_length();
        let w = spec.width;
        let scale = spec.bending_scale();
        let radius = match spec.energy {
            RibbonEnergy::Sadowsky => 1,
            RibbonEnergy::Wunderlich => 2,
        };
        let bending = BendingTerm {
            energy: spec.energy,
            stencils: spec
                .centres(radius as usize, radius as usize)
                .map(|i| spec.node_stencil(i, radius))
                .collect(),
            length: l,
            width: w,
            ruling_switch: spec.ruling_switch,
        };
        let geodesic = GeodesicTerm {
            stencils: spec
                .centres(1, 1)
                .map(|i| spec.node_stencil(i, 1))
                .collect(),
            length: l,
        };
        let edges = EdgeTerm {
            stencils: (0..spec.edges())
                .map(|j| {
                    let (d, s) = spec.director(j as isize);
                    Stencil {
                        points: vec![j, spec.node(j as isize + 1), d],
                        signs: vec![1.0, 1.0, s],
                    }
                })
                .collect(),
            length: l,
            length_coefficient: spec.penalties.length * scale / (w * w),
            gauge_coefficient: spec.penalties.gauge * scale * l / (w * w),
        };
        // the directors turn with a rigid rotation but do not translate
        let mut energy = Energy::new(spec.nodes + spec.edges()).with_directors(spec.nodes);
        energy.add_term(scale, Box::new(bending));
        energy.add_term(spec.penalties.geodesic * scale, Box::new(geodesic));
        energy.add_term(1.0, Box::new(edges));
        Ok(Self { spec, energy })
    }

    pub fn spec(&self) -> &RibbonSpec {
        &self.spec
    }

    /// The assembled core energy (bending first, then the penalties).
    pub fn energy(&self) -> &Energy {
        &self.energy
    }

    /// The bending energy `E_b` at `x` (the first term, weighted).
    pub fn bending_energy(&self, x: &[f64]) -> f64 {
        self.energy.term_values(x)[0].value
    }

    /// The penalty energy at `x` (constraint residual; zero for an exact
    /// inextensible ribbon with `κ_g = 0`).
    pub fn penalty_energy(&self, x: &[f64]) -> f64 {
        self.energy.term_values(x)[1..]
            .iter()
            .map(|t| t.value)
            .sum()
    }

    /// `E/(k_l A)` with `A = L w`: the normalisation of the lattice's `Ψ`
    /// (docs/design.md §2), so `Ψ_b = E_b/(k_l L w)`.
    pub fn normalise(&self, energy: f64, spring_stiffness: f64) -> f64 {
        energy / (spring_stiffness * self.spec.length * self.spec.width)
    }
}

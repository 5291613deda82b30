//! The axes of a sweep: the `(k, a)` grids, the resolutions, the model
//! table [`MODELS`] and the start table [`STARTS`], and their parsers.

use serde::{Deserialize, Serialize};

use latcon_fem::StretchingLaw;
use latcon_scene::{ModelKind, ModelSpec, ModuliChoice, NamedModuli, StartShape};

use crate::StudyError;

/// Which `(k, a)` pairs a sweep covers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum GridChoice {
    /// The paper's grid: `k ∈ {1e-6, …, 1e0}` × `a ∈ {π, 2π, 4π, 6π, 8π}`,
    /// plus `k = 10^(-2/3), 10^(-1/3)` at `a = π` (37 pairs).
    Paper,
    /// A subset of the paper's grid that finishes in a few minutes on 2
    /// cores (about a minute at m = 8 with both starts):
    /// `k ∈ {1e-6, 1e-4, 1e-2, 1e0}` × `a ∈ {π, 4π, 8π}` (12 pairs).
    Reduced,
    /// A tiny grid for tests: `k ∈ {1e-3, 1e-2, 1e-1}` × `a ∈ {π, 2π}` on
    /// coarse meshes (`m = 4`, fine `m = 6`).
    Quick,
}

impl GridChoice {
    pub fn as_str(self) -> &'static str {
        match self {
            GridChoice::Paper => "paper",
            GridChoice::Reduced => "reduced",
            GridChoice::Quick => "quick",
        }
    }

    /// The `(k, a/π)` pairs, sorted by `a` then `k` ascending (the order of
    /// a continuation chain).
    pub fn pairs(self) -> Vec<(f64, u32)> {
        const DECADES: [f64; 7] = [1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1, 1e0];
        let mut pairs = Vec::new();
        match self {
            GridChoice::Paper => {
                for a in [1, 2, 4, 6, 8] {
                    pairs.extend(DECADES.iter().map(|&k| (k, a)));
                }
                pairs.push((10f64.powf(-2.0 / 3.0), 1));
                pairs.push((10f64.powf(-1.0 / 3.0), 1));
            }
            GridChoice::Reduced => {
                for a in [1, 4, 8] {
                    pairs.extend([1e-6, 1e-4, 1e-2, 1e0].iter().map(|&k| (k, a)));
                }
            }
            GridChoice::Quick => {
                for a in [1, 2] {
                    pairs.extend([1e-3, 1e-2, 1e-1].iter().map(|&k| (k, a)));
                }
            }
        }
        pairs.sort_by(|p, q| p.1.cmp(&q.1).then(p.0.total_cmp(&q.0)));
        pairs
    }

    /// Row gaps `m` at the paper-like and the fine resolution.
    pub fn rows(self) -> [usize; 2] {
        match self {
            // the paper's a = 6π band has N = 1170 points: about 9 rows
            GridChoice::Paper | GridChoice::Reduced => [8, 16],
            GridChoice::Quick => [4, 6],
        }
    }
}

/// Mesh resolution(s) of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Resolution {
    /// Paper-like: `m = 8` (9 rows of points).
    Paper,
    /// Twice as fine: `m = 16`.
    Fine,
    /// Both.
    Both,
    /// The paper's converged range: at each `a` the fewest rows (even,
    /// for the Möbius band) whose centreline has `N_l > 173` points
    /// ([`PAPER_N_L`], SI §2): `m = 64, 32, 16, 12, 8` at `a = π, 2π, 4π,
    /// 6π, 8π`. The grid's own row counts are not used.
    Converged,
}

/// The paper's range of centreline points, `173 < N_l < 347` (SI §2:
/// "a choice of N_l in the range 173 < N_l < 347 produces converged
/// results"); its claims are about bands in this range.
pub const PAPER_N_L: [usize; 2] = [173, 347];

/// The fewest even rows `m` whose strip of aspect ratio `a_pi·π` has
/// `N_l > PAPER_N_L[0]`, `N_l` as the mesh generator chooses it
/// ([`latcon::mesh::StripSize`]; the [`Resolution::Converged`] rows).
/// `a_pi ≥ 1` (every named grid's).
pub fn converged_rows(a_pi: u32) -> usize {
    let a = a_pi as f64 * std::f64::consts::PI;
    let n_l =
        |m: usize| latcon::mesh::StripSize::from_aspect_ratio(a, m, 1.0).map_or(0, |s| s.per_row);
    (1..=100_000)
        .map(|h| 2 * h)
        .find(|&m| n_l(m) > PAPER_N_L[0])
        .expect("a_pi ≥ 1: N_l grows with m")
}

impl Resolution {
    pub fn as_str(self) -> &'static str {
        match self {
            Resolution::Paper => "paper",
            Resolution::Fine => "fine",
            Resolution::Both => "both",
            Resolution::Converged => "converged",
        }
    }

    /// The row counts this resolution picks from `grid` at aspect ratio
    /// `a_pi·π`.
    pub fn rows_at(self, grid: GridChoice, a_pi: u32) -> Vec<usize> {
        let [paper, fine] = grid.rows();
        match self {
            Resolution::Paper => vec![paper],
            Resolution::Fine => vec![fine],
            Resolution::Both => vec![paper, fine],
            Resolution::Converged => vec![converged_rows(a_pi)],
        }
    }
}

/// The models of the model axis.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default, Serialize, Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum SweepModel {
    /// The spring lattice.
    #[default]
    Lattice,
    /// The continuum model with the `lattice-exact` moduli (StVK membrane).
    ContinuumLatticeExact,
    /// The continuum model with the SI's printed moduli (StVK membrane).
    ContinuumSi,
}

impl SweepModel {
    /// Makes `model` this model (what its axis value's overrides say).
    pub fn apply(self, model: &mut ModelSpec) {
        let continuum = |moduli| ModelSpec {
            kind: ModelKind::Continuum,
            moduli: ModuliChoice::Named(moduli),
            stretching: Some(StretchingLaw::StVenantKirchhoff),
            ..model.clone()
        };
        *model = match self {
            SweepModel::Lattice => ModelSpec {
                kind: ModelKind::Lattice,
                ..model.clone()
            },
            SweepModel::ContinuumLatticeExact => continuum(NamedModuli::LatticeExact),
            SweepModel::ContinuumSi => continuum(NamedModuli::Si),
        };
    }

    /// Name on the command line, in case ids and in records.
    pub fn as_str(self) -> &'static str {
        match self {
            SweepModel::Lattice => "lattice",
            SweepModel::ContinuumLatticeExact => "continuum-lattice-exact",
            SweepModel::ContinuumSi => "continuum-si",
        }
    }

    /// A continuum model.
    pub fn is_continuum(self) -> bool {
        self != SweepModel::Lattice
    }
}

/// A typed axis value's name (`[a-z0-9-]+`).
pub trait AxisName: Copy + PartialEq + 'static {
    fn axis_name(self) -> &'static str;
}

impl AxisName for SweepModel {
    fn axis_name(self) -> &'static str {
        self.as_str()
    }
}

impl AxisName for StartShape {
    fn axis_name(self) -> &'static str {
        self.as_str()
    }
}

/// One value of a sweep axis given as overrides (a model or a start).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AxisValue<T: 'static> {
    /// The typed value, recorded in every case's [`CaseAxes`].
    pub value: T,
    /// The `--set` overrides that select it.
    pub overrides: &'static [&'static str],
}

impl<T: AxisName> AxisValue<T> {
    /// Name on the command line and in case ids.
    pub fn name(&self) -> &'static str {
        self.value.axis_name()
    }
}

/// The model axis. The continuum rows name their membrane law explicitly
/// (St Venant–Kirchhoff: the SI's area law alone has zero-energy shear
/// modes and cannot be minimised), so they do not depend on the scene's
/// default.
pub const MODELS: &[ModelChoice] = &[
    AxisValue {
        value: SweepModel::Lattice,
        overrides: &["model=lattice"],
    },
    AxisValue {
        value: SweepModel::ContinuumLatticeExact,
        overrides: &["model=continuum", "moduli=lattice-exact", "stretching=stvk"],
    },
    AxisValue {
        value: SweepModel::ContinuumSi,
        overrides: &["model=continuum", "moduli=si", "stretching=stvk"],
    },
];

/// The start axis.
pub const STARTS: &[StartChoice] = &[
    AxisValue {
        value: StartShape::Sadowsky,
        overrides: &["start=sadowsky"],
    },
    AxisValue {
        value: StartShape::TwistedAnnulus,
        overrides: &["start=twisted-annulus"],
    },
];

/// Finds `name` in an axis table; the error lists the known names.
pub fn axis_value<T: AxisName>(
    table: &'static [AxisValue<T>],
    what: &'static str,
    name: &str,
) -> Result<AxisValue<T>, StudyError> {
    table
        .iter()
        .find(|v| v.name() == name)
        .copied()
        .ok_or_else(|| StudyError::UnknownAxisValue {
            axis: what,
            name: name.to_string(),
            known: table
                .iter()
                .map(|v| v.name())
                .collect::<Vec<_>>()
                .join(", "),
        })
}

/// Model names for `--models` (clap value parser).
pub type ModelChoice = AxisValue<SweepModel>;
/// Start names for `--starts` (clap value parser).
pub type StartChoice = AxisValue<StartShape>;

/// Parses one `--models` entry.
pub fn parse_model(name: &str) -> Result<ModelChoice, StudyError> {
    axis_value(MODELS, "model", name)
}

/// Parses one `--starts` entry.
pub fn parse_start(name: &str) -> Result<StartChoice, StudyError> {
    axis_value(STARTS, "start", name)
}

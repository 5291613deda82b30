//! [`SweepOptions`]: everything that defines a sweep besides its base
//! scene, with the custom axes of the Möbius study's own sweeps.

use super::build::dedup;
use super::{GridChoice, ModelChoice, Resolution, StartChoice, MODELS, STARTS};
use latcon_scene::mutant::Mutant;

/// Everything that defines a sweep besides its base scene.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepOptions {
    pub grid: GridChoice,
    pub resolution: Resolution,
    pub models: Vec<ModelChoice>,
    pub starts: Vec<StartChoice>,
    /// Run each `(model, start, m, a)` chain in ascending `k`, every case
    /// but the first starting from the previous case's final shape.
    pub continuation: bool,
    /// `--set` overrides applied to the base scene before every case's own.
    pub base_overrides: Vec<String>,
    /// Explicit `(k, a)` pairs and row counts instead of `grid` and
    /// `resolution` (the Möbius study's own sweeps: mesh convergence,
    /// speed, failure maps). The command line always uses `None`.
    pub custom: Option<CustomAxes>,
    /// The deliberately wrong model every case is built under (`latcon
    /// report --mutants`); the command line always uses `None`.
    pub mutant: Option<Mutant>,
}

/// Axes given as lists, for sweeps the named grids do not cover.
#[derive(Debug, Clone, PartialEq)]
pub struct CustomAxes {
    /// Stands in for the grid name in the sweep name and header
    /// (`[a-z0-9-]+`).
    pub name: String,
    /// `(k, a/π)` pairs (sorted by `a` then `k` when the sweep is built).
    pub pairs: Vec<(f64, u32)>,
    /// Row gaps `m` (even for a Möbius band), in this order.
    pub rows: Vec<usize>,
}

impl SweepOptions {
    /// The `(k, a/π)` pairs of the sweep, sorted by `a` then `k`.
    pub fn pairs(&self) -> Vec<(f64, u32)> {
        match &self.custom {
            Some(c) => {
                let mut p = c.pairs.clone();
                p.sort_by(|p, q| p.1.cmp(&q.1).then(p.0.total_cmp(&q.0)));
                p.dedup();
                p
            }
            None => self.grid.pairs(),
        }
    }

    /// The row counts `m` of the sweep at aspect ratio `a_pi·π`.
    pub fn rows_at(&self, a_pi: u32) -> Vec<usize> {
        match &self.custom {
            Some(c) => dedup(&c.rows),
            None => self.resolution.rows_at(self.grid, a_pi),
        }
    }

    /// Every row count `m` of the sweep, in the order of the first `a`
    /// that uses each.
    pub fn rows(&self) -> Vec<usize> {
        let all: Vec<usize> = self
            .pairs()
            .iter()
            .flat_map(|p| self.rows_at(p.1))
            .collect();
        dedup(&all)
    }

    /// The grid's name: the named grid's, or the custom axes'.
    pub fn grid_name(&self) -> &str {
        match &self.custom {
            Some(c) => &c.name,
            None => self.grid.as_str(),
        }
    }
}

impl Default for SweepOptions {
    /// The command line's defaults: reduced grid, paper resolution, the
    /// lattice, both starts, no continuation.
    fn default() -> Self {
        Self {
            grid: GridChoice::Reduced,
            resolution: Resolution::Paper,
            models: vec![MODELS[0]],
            starts: STARTS.to_vec(),
            continuation: false,
            base_overrides: Vec::new(),
            custom: None,
            mutant: None,
        }
    }
}

//! The `latcon` command line's arguments (clap derive): the subcommands,
//! their flags and help text, and the value parsers (`--shard`, `--modes`,
//! `--mutant`). No work happens here; `cli/mod.rs` dispatches.

use std::path::PathBuf;

use clap::{Parser, Subcommand};

use latcon_study::sweep;

fn parse_shard(s: &str) -> Result<sweep::Shard, String> {
    s.parse()
        .map_err(|e: latcon_study::StudyError| e.to_string())
}

#[derive(Parser, Debug)]
#[command(
    name = "latcon",
    version,
    about = "Cross-validates a spring-lattice sheet model against a discrete-shell continuum model on identical meshes",
    long_about = "latcon minimises thin sheets (Möbius bands, strips, patches) with two models on the same \
                  triangular-lattice meshes: the spring lattice of Kleiman, Hinz & Fried and a discrete \
                  Canham-Helfrich shell, and writes validation reports comparing them."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

/// Formats `latcon export` writes.
#[derive(Subcommand, Debug)]
pub enum ExportFormat {
    /// A LAMMPS data file (atoms, bonds, angles; harmonic styles) and input
    /// scripts: `in.<name>` (the start's bond and angle energies, `run 0`)
    /// and `in.<name>.cg` (CG, dumping the final positions). Lattice scenes
    /// with angular springs only.
    Lammps {
        /// Built-in scene name or scene TOML file.
        scene: String,
        /// Override a scene key (repeatable), as for `latcon run`.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Output directory.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
    },
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Run one scene (a built-in name or a TOML file) and write its results.
    Run {
        /// Built-in scene name (see `latcon scenes`) or path to a scene TOML file.
        scene: String,
        /// Override a scene key, e.g. `--set k=1e-4 --set a=4pi` (repeatable;
        /// `latcon scenes --keys` lists keys and ranges).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Output directory (default: runs/<scene name>).
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
        /// Continue from the checkpoint a previous, interrupted run of the
        /// same scene left in the output directory (with the same minimiser,
        /// the checkpoint's iterations count against max_iterations).
        #[arg(long)]
        resume: bool,
        /// Also compute the N lowest Hessian eigenpairs of the final state
        /// (rigid/unstable/soft/stiff, Morse index, condition estimate):
        /// DIR/<name>.modes.json and mode_1 … mode_N in the .vtu. N is a
        /// whole number, 1 ..= the degrees of freedom (3 × vertices).
        #[arg(long, value_name = "N", allow_hyphen_values = true, value_parser = parse_modes)]
        modes: Option<usize>,
        /// Also write the Hessian and gradient of the final state as Matrix
        /// Market files, DIR/<name>.hessian.mtx (symmetric, lower
        /// triangle) and DIR/<name>.gradient.mtx; unknown 3v+d is
        /// coordinate d of vertex v (docs/: "Hessian export").
        #[arg(long)]
        export_hessian: bool,
    },
    /// List the built-in scenes (or, with --keys, every scene key).
    Scenes {
        /// List every scene key with its alias and allowed values.
        #[arg(long)]
        keys: bool,
    },
    /// Run a scene over a grid of (k, a, m, model, start) cases, in
    /// parallel; finished cases are skipped on a rerun. See the manual's
    /// "Sweeps" section.
    #[command(
        long_about = "Runs a scene over a grid of cases (k, a, resolution m, model, start), in parallel, \
                      writing each finished case atomically to DIR/cases/<case-id>.json. A rerun skips \
                      finished cases, so a killed sweep resumes where it stopped. `--shard i/n` runs every \
                      n-th case (for a Slurm job array or GNU parallel); `latcon merge` joins the shard \
                      directories. A whole-sweep run writes DIR/results.json (no timings; identical across \
                      runs) and DIR/timings.json. Exit codes: 0 all cases have results, 1 some case failed \
                      with an error (recorded; --retry-failed reruns it) or a write failed, 2 bad input."
    )]
    Sweep {
        /// Built-in scene name or scene TOML file: the base every case overrides.
        scene: String,
        /// Output directory (default: sweeps/<scene>-<grid>).
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Run only shard i of n (1-based), e.g. `--shard 2/4`.
        #[arg(long, value_name = "I/N", value_parser = parse_shard)]
        shard: Option<sweep::Shard>,
        /// (k, a) pairs: the paper's 37, a reduced subset (12 pairs, a few
        /// minutes on 2 cores) or a tiny one for tests.
        #[arg(long, value_enum, default_value_t = sweep::GridChoice::Reduced)]
        grid: sweep::GridChoice,
        /// Mesh resolution: paper-like (m = 8), fine (m = 16), both, or
        /// converged (at each a the fewest rows with N_l > 173, the paper's
        /// converged range).
        #[arg(long, value_enum, default_value_t = sweep::Resolution::Paper)]
        resolution: sweep::Resolution,
        /// Models, comma-separated: lattice, continuum-lattice-exact, continuum-si.
        #[arg(long, value_name = "LIST", value_delimiter = ',', default_value = "lattice", value_parser = sweep::grid::parse_model)]
        models: Vec<sweep::ModelChoice>,
        /// Start shapes, comma-separated: sadowsky, twisted-annulus.
        #[arg(long, value_name = "LIST", value_delimiter = ',', default_value = "sadowsky,twisted-annulus", value_parser = sweep::grid::parse_start)]
        starts: Vec<sweep::StartChoice>,
        /// Continuation in k: run each (model, start, m, a) chain in ascending
        /// k, every case after the first starting from the previous final shape.
        #[arg(long)]
        continuation: bool,
        /// Override a base-scene key for every case, e.g. `--set gtol=1e-10`
        /// (repeatable; keys the grid sets are rejected).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Cases run at once (default: the number of cores).
        #[arg(long, value_name = "N")]
        jobs: Option<usize>,
        /// Rerun cases recorded with status "error".
        #[arg(long)]
        retry_failed: bool,
        /// Write DIR/vtk/<case-id>.vtu for every case.
        #[arg(long)]
        vtk: bool,
        /// Write DIR/states/<case-id>.f64 (final positions, little-endian f64) for every case.
        #[arg(long)]
        states: bool,
        /// Record the N lowest Hessian modes of every case's final state
        /// (Morse index, conditioning) in its case file (N ≥ 7: six rigid
        /// motions and the lowest non-rigid mode; at most 200).
        #[arg(long, value_name = "N")]
        modes: Option<usize>,
        /// No progress bars and no per-case lines.
        #[arg(long)]
        quiet: bool,
        /// Print the cases (index, shard-relevant unit, id, overrides) and exit.
        #[arg(long)]
        list: bool,
    },
    /// Write a scene for another tool (see the manual's "Interoperation").
    Export {
        #[command(subcommand)]
        format: ExportFormat,
    },
    /// Merge sweep directories (e.g. the shards of one sweep) into one.
    Merge {
        /// Sweep output directories (each with a cases/ subdirectory).
        #[arg(required = true, value_name = "DIR")]
        dirs: Vec<PathBuf>,
        /// Where to write cases/, results.json and timings.json.
        #[arg(long, value_name = "OUT")]
        out: PathBuf,
    },
    /// Run the built-in scenes and write a report (index.html, report.md,
    /// results.json, charts, VTK files).
    Report {
        /// Output directory (default: report).
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Reduced sizes: finishes in about a minute on 2 cores.
        #[arg(long, conflicts_with = "full")]
        quick: bool,
        /// The Möbius study on the paper's whole grid (m = 8 and 16, three
        /// models, two starts, N_l up to 435): hours on 2 cores; resumable
        /// (rerun into the same --out to continue).
        #[arg(long)]
        full: bool,
        /// No progress bars.
        #[arg(long)]
        quiet: bool,
        /// Build the whole report under one deliberately wrong model (a
        /// mutant, see docs/mutants.md), to see what the checks say about it.
        #[arg(long, value_name = "NAME", value_parser = parse_mutant, conflicts_with = "mutants")]
        mutant: Option<latcon_scene::mutant::Mutant>,
        /// Also rerun the report under every mutant (into DIR/mutants/<name>/)
        /// and add the section "Can these checks fail?" (data.mutants in
        /// results.json).
        #[arg(long)]
        mutants: bool,
    },
}

/// `--modes`: a whole number ≥ 1 (the upper bound, the scene's degrees of
/// freedom, is checked once the scene is loaded).
fn parse_modes(s: &str) -> Result<usize, String> {
    let allowed = "allowed: a whole number of modes, 1 ..= the degrees of freedom (3 × vertices)";
    match s.trim().parse::<i64>() {
        Ok(n) if n >= 1 => Ok(n as usize),
        Ok(n) => Err(format!("--modes {n}: {allowed}")),
        Err(_) => Err(format!("--modes {s:?} is not a whole number; {allowed}")),
    }
}

fn parse_mutant(s: &str) -> Result<latcon_scene::mutant::Mutant, String> {
    latcon_scene::mutant::Mutant::from_name(s).ok_or_else(|| {
        let names: Vec<&str> = latcon_scene::mutant::Mutant::ALL
            .iter()
            .map(|m| m.name())
            .collect();
        format!("unknown mutant `{s}`; allowed: {}", names.join(", "))
    })
}

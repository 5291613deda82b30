//! The `latcon` command line (clap): `run`, `scenes`, `sweep`, `merge`,
//! `report`.
//!
//! Lives here: argument parsing and exit codes only; the work is in
//! `run/`, `sweep/` and `report/`. Exit codes: 0 success, 2 bad input
//! (nothing written), 1 failure while computing or writing (for `sweep`: a
//! case recorded with status error; for `merge`: cases missing), 3 a run
//! that finished without converging (its results are still written), 130
//! interrupted by Ctrl-C (results and a checkpoint written; `--resume`
//! continues).

use std::path::PathBuf;

use clap::{Parser, Subcommand};

use crate::scene;
use crate::sweep;

/// `latcon sweep --modes N`: the allowed range (six rigid motions plus at
/// least the lowest non-rigid mode; an upper bound that keeps the
/// Lanczos basis small on every mesh the sweeps build).
const SWEEP_MODES_MIN: usize = 7;
const SWEEP_MODES_MAX: usize = 200;

fn parse_shard(s: &str) -> Result<sweep::Shard, String> {
    s.parse()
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
        /// same scene left in the output directory.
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
        /// coordinate d of vertex v (README: "Hessian export").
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
    /// parallel; finished cases are skipped on a rerun. See the README's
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
        /// Mesh resolution: paper-like (m = 8), fine (m = 16) or both.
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
    /// Write a scene for another tool (see the README's "Interoperation").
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
        mutant: Option<latcon::mutant::Mutant>,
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

fn parse_mutant(s: &str) -> Result<latcon::mutant::Mutant, String> {
    latcon::mutant::Mutant::from_name(s).ok_or_else(|| {
        let names: Vec<&str> = latcon::mutant::Mutant::ALL
            .iter()
            .map(|m| m.name())
            .collect();
        format!("unknown mutant `{s}`; allowed: {}", names.join(", "))
    })
}

/// Entry point used by `main.rs`; returns the process exit code.
pub fn main() -> i32 {
    // Ctrl-C: the first asks running minimisers to stop at their next
    // accepted point (results and a checkpoint are written); the second exits.
    let _ = ctrlc::set_handler(|| {
        use std::sync::atomic::Ordering;
        if crate::run::checkpoint::INTERRUPTED.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
        eprintln!(
            "\ninterrupt: stopping at the next accepted point (Ctrl-C again to quit at once)"
        );
    });
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return code;
        }
    };
    run_command(cli.command)
}

/// Runs one parsed command; returns the exit code.
pub fn run_command(command: Command) -> i32 {
    match command {
        Command::Run {
            scene,
            set,
            out,
            quiet,
            resume,
            modes,
            export_hessian,
        } => cmd_run(&scene, &set, out, quiet, resume, modes, export_hessian),
        Command::Scenes { keys } => {
            if keys {
                for k in scene::KEYS {
                    let alias = k.alias.map(|a| format!(" ({a})")).unwrap_or_default();
                    println!("{}{alias}: {}", k.path, k.allowed);
                }
            } else {
                for b in scene::builtin_scenes() {
                    println!("{:<24} {}", b.name, b.description());
                }
            }
            0
        }
        Command::Sweep {
            scene,
            out,
            shard,
            grid,
            resolution,
            models,
            starts,
            continuation,
            set,
            jobs,
            retry_failed,
            vtk,
            states,
            modes,
            quiet,
            list,
        } => {
            let options = sweep::SweepOptions {
                grid,
                resolution,
                models,
                starts,
                continuation,
                base_overrides: set,
                custom: None,
            };
            let def = match sweep::Sweep::build(&scene, options) {
                Ok(s) => s,
                Err(e) => {
                    eprintln!("error: {e}");
                    return e.exit_code();
                }
            };
            let shard = shard.unwrap_or(sweep::Shard::ALL);
            if list {
                for (u, unit) in def.units.iter().enumerate() {
                    for &i in unit {
                        let c = &def.cases[i];
                        let mark = if shard.contains(u) {
                            ""
                        } else {
                            " (other shard)"
                        };
                        println!(
                            "{:>4} unit {u:<4} {}  {}{mark}",
                            c.index,
                            c.id,
                            c.overrides.join(" ")
                        );
                    }
                }
                println!(
                    "{} cases in {} units; fingerprint {}",
                    def.cases.len(),
                    def.units.len(),
                    def.fingerprint
                );
                return 0;
            }
            if jobs == Some(0) {
                eprintln!("error: --jobs must be at least 1");
                return 2;
            }
            if let Some(n) = modes.filter(|n| !(SWEEP_MODES_MIN..=SWEEP_MODES_MAX).contains(n)) {
                eprintln!(
                    "error: --modes {n}: allowed {SWEEP_MODES_MIN} ..= {SWEEP_MODES_MAX} (six rigid motions and at least the lowest non-rigid mode)"
                );
                return 2;
            }
            let options = sweep::RunnerOptions {
                out: out.unwrap_or_else(|| PathBuf::from("sweeps").join(&def.name)),
                shard,
                retry_failed,
                quiet,
                vtk,
                states,
                modes,
                jobs: jobs
                    .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get())),
            };
            match sweep::run_sweep(&def, &options) {
                Ok(report) => {
                    println!("{}", report.summary_text(&def, &options));
                    report.exit_code()
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    e.exit_code()
                }
            }
        }
        Command::Export {
            format: ExportFormat::Lammps { scene, set, out },
        } => crate::export::cmd_export_lammps(&scene, &set, &out),
        Command::Merge { dirs, out } => match sweep::merge(&dirs, &out) {
            Ok(report) => {
                println!("{}", report.summary_text(&out));
                report.exit_code()
            }
            Err(e) => {
                eprintln!("error: {e}");
                e.exit_code()
            }
        },
        Command::Report {
            out,
            quick,
            full,
            quiet,
            mutant,
            mutants,
        } => {
            let out = out.unwrap_or_else(|| PathBuf::from("report"));
            if out.exists() && !out.is_dir() {
                eprintln!(
                    "error: --out {}: exists and is not a directory",
                    out.display()
                );
                return 2;
            }
            let options = crate::harness::ReportOptions {
                quick,
                full,
                quiet,
                mutant,
                mutants,
            };
            match crate::harness::run_report(&out, &options) {
                Ok(summary) => {
                    println!("{summary}");
                    0
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    if crate::run::checkpoint::INTERRUPTED.load(std::sync::atomic::Ordering::SeqCst)
                    {
                        130
                    } else {
                        1
                    }
                }
            }
        }
    }
}

/// A check scene (moduli, helix, dilatation, graphene): computes its checks
/// and writes `<out>/<name>.json`.
fn cmd_run_check(scene: &scene::Scene, source: &str, out: &std::path::Path) -> i32 {
    let value = match crate::checks::run_check_scene(scene, false) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("error: {source}: {e}");
            return 1;
        }
    };
    let path = out.join(format!("{}.json", scene.name));
    if let Err(e) = std::fs::create_dir_all(out)
        .map_err(|e| e.to_string())
        .and_then(|_| latcon::io::write_json_atomic(&path, &value).map_err(|e| e.to_string()))
    {
        eprintln!("error: writing {}: {e}", path.display());
        return 1;
    }
    let s = &value["summary"];
    println!(
        "check scene {} ({source}): {} hold, {} fail, {} inconclusive, {} errata (SI values the measurement contradicts)",
        scene.name, s["holds"], s["failures"], s["inconclusive"], s["errata"]
    );
    if let Some(results) = value["results"]["results"].as_array() {
        for r in results {
            let mark = match (r["is_erratum"].as_bool(), r["verdict"].as_str()) {
                (Some(true), _) => "ERRATUM",
                (_, Some("inconclusive")) => "inconclusive",
                _ if r["pass"].as_bool() == Some(true) => "pass",
                _ => "FAIL",
            };
            println!(
                "  [{mark:>12}] {}: expected {}, measured {}",
                r["title"].as_str().unwrap_or(""),
                r["expected"],
                r["measured"]
            );
        }
    }
    println!("wrote {}", path.display());
    if s["failures"].as_u64().unwrap_or(0) > 0 {
        1
    } else {
        0
    }
}

/// A ribbon scene (`model.kind = ribbon`): runs, writes `<out>/<name>.json`
/// and `.vtu`; exit 0 converged, 3 not converged, 1 failure, 2 for the
/// sheet-only flags.
fn cmd_run_ribbon(
    scene: &scene::Scene,
    source: &str,
    out: &std::path::Path,
    quiet: bool,
    modes: Option<usize>,
    export_hessian: bool,
) -> i32 {
    for (given, flag) in [
        (modes.is_some(), "--modes"),
        (export_hessian, "--export-hessian"),
    ] {
        if given {
            eprintln!("error: {flag}: {source} has model.kind = ribbon; {flag} applies to the sheet models (lattice, continuum)");
            return 2;
        }
    }
    let outcome = match crate::run::ribbon::run_ribbon(scene, source, !quiet) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("error: {source}: {e}");
            return 1;
        }
    };
    if let Err(e) = crate::run::ribbon::write_ribbon_outputs(&outcome, out) {
        eprintln!("error: writing results to {}: {e}", out.display());
        return 1;
    }
    println!("{}", outcome.summary_text());
    println!("wrote {}", out.display());
    if outcome.converged() {
        0
    } else {
        3
    }
}

/// `--modes n` against the scene: a minimisation scene with at least `n`
/// degrees of freedom.
fn check_modes(scene: &scene::Scene, source: &str, n: usize) -> Result<(), String> {
    if scene.check.is_some() {
        return Err(format!(
            "--modes {n}: {source} is a check scene; --modes applies to scenes that compute a shape"
        ));
    }
    let vertices = crate::run::mesh::build_mesh(&scene.mesh)
        .map_err(|e| format!("{source}: {e}"))?
        .lattice
        .n_vertices();
    let dof = 3 * vertices;
    if n > dof {
        return Err(format!(
            "--modes {n}: allowed 1 ..= {dof} (the degrees of freedom of {source}: 3 × {vertices} vertices)"
        ));
    }
    Ok(())
}

fn cmd_run(
    spec: &str,
    set: &[String],
    out: Option<PathBuf>,
    quiet: bool,
    resume: bool,
    modes: Option<usize>,
    export_hessian: bool,
) -> i32 {
    let (scene, source) = match scene::load(spec, set) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return 2;
        }
    };
    let out = out.unwrap_or_else(|| PathBuf::from("runs").join(&scene.name));
    if out.exists() && !out.is_dir() {
        eprintln!(
            "error: --out {}: exists and is not a directory",
            out.display()
        );
        return 2;
    }
    if scene.model.kind == scene::ModelKind::Ribbon {
        return cmd_run_ribbon(&scene, &source, &out, quiet, modes, export_hessian);
    }
    if let Some(n) = modes {
        if let Err(e) = check_modes(&scene, &source, n) {
            eprintln!("error: {e}");
            return 2;
        }
    }
    if scene.check.is_none() {
        // mesh and start files are input: a bad one exits 2, nothing written
        if let Err(e) = crate::run::check_inputs(&scene) {
            eprintln!("error: {source}: {e}");
            return 2;
        }
    }
    if scene.check.is_some() {
        if export_hessian {
            eprintln!(
                "error: --export-hessian: {source} is a check scene; it applies to scenes that compute a shape"
            );
            return 2;
        }
        return cmd_run_check(&scene, &source, &out);
    }
    let control = crate::run::RunControl {
        show_progress: !quiet,
        checkpoint_dir: Some(out.clone()),
        resume,
        initial: None,
        modes,
        modes_lenient: false,
    };
    let outcome = match crate::run::run_scene_with(&scene, &source, &control) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("error: {source}: {e}");
            return 1;
        }
    };
    if let Err(e) = crate::run::write_outputs(&outcome, &out) {
        eprintln!("error: writing results to {}: {e}", out.display());
        return 1;
    }
    if export_hessian {
        match crate::run::hessian_export::write_hessian(&outcome, &out) {
            Ok((h, g)) => println!("Hessian: {}, gradient: {}", h.display(), g.display()),
            Err(e) => {
                eprintln!("error: --export-hessian: {e}");
                return 1;
            }
        }
    }
    println!("{}", outcome.summary_text());
    println!("wrote {}", out.display());
    let checkpoint = crate::run::checkpoint::checkpoint_path(&out, &scene.name);
    let interrupted = outcome
        .minimiser
        .as_ref()
        .is_some_and(|r| r.stop == latcon::minimise::StopReason::Interrupted);
    if interrupted {
        println!(
            "interrupted: checkpoint {} (continue with the same command plus --resume)",
            checkpoint.display()
        );
        return 130;
    }
    let _ = std::fs::remove_file(&checkpoint);
    if outcome.converged() {
        0
    } else {
        3
    }
}

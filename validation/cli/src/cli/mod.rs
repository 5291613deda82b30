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
//!
//! Files: `args.rs` the clap definitions, `run.rs` the `run` subcommand;
//! this file the entry point and the other subcommands (`scenes`,
//! `sweep`, `export`, `merge`, `report`).

mod args;
mod run;

use std::path::PathBuf;

use clap::Parser;

pub use args::{Cli, Command, ExportFormat};

use latcon_scene as scene;
use latcon_study::sweep;

/// `latcon sweep --modes N`: the allowed range (six rigid motions plus at
/// least the lowest non-rigid mode; an upper bound that keeps the
/// Lanczos basis small on every mesh the sweeps build).
const SWEEP_MODES_MIN: usize = 7;
const SWEEP_MODES_MAX: usize = 200;

/// Entry point used by `main.rs`; returns the process exit code.
pub fn main() -> i32 {
    // Ctrl-C: the first asks running minimisers to stop at their next
    // accepted point (results and a checkpoint are written); the second exits.
    let _ = ctrlc::set_handler(|| {
        use std::sync::atomic::Ordering;
        if latcon_scene::run::checkpoint::INTERRUPTED.swap(true, Ordering::SeqCst) {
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
        } => run::cmd_run(&scene, &set, out, quiet, resume, modes, export_hessian),
        Command::Scenes { keys } => {
            use latcon_checks::registry::check_keys_with_owners;
            use latcon_checks::scene::builtin_check_scenes;
            if keys {
                let checks = check_keys_with_owners();
                let rows = scene::KEYS.iter().map(|k| (k, String::new()));
                let rows = rows.chain(checks.iter().map(|(k, owners)| {
                    let of = if owners.is_empty() {
                        String::new()
                    } else {
                        format!(" [check: {}]", owners.join(", "))
                    };
                    (k, of)
                }));
                for (k, of) in rows {
                    let alias = k.alias.map(|a| format!(" ({a})")).unwrap_or_default();
                    println!("{}{alias}: {}{of}", k.path, k.allowed);
                }
            } else {
                for b in scene::builtin_scenes().iter().chain(builtin_check_scenes()) {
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
                mutant: None,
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
                // the scaling series re-runs this very program, whatever
                // its file is called
                latcon_exe: std::env::current_exe().ok(),
            };
            match crate::harness::run_report(&out, &options) {
                Ok(summary) => {
                    println!("{summary}");
                    0
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    if latcon_scene::run::checkpoint::INTERRUPTED
                        .load(std::sync::atomic::Ordering::SeqCst)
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

//! The `latcon` command line (clap): `run`, `scenes`, `report`.
//!
//! Lives here: argument parsing and exit codes only; the work is in
//! `run/` and `report/`. Exit codes: 0 success, 2 bad input (nothing
//! written), 1 failure while computing or writing, 3 a run that finished
//! without converging (its results are still written), 130 interrupted by
//! Ctrl-C (results and a checkpoint written; `--resume` continues).

use std::path::PathBuf;

use clap::{Parser, Subcommand};

use crate::scene;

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
    },
    /// List the built-in scenes (or, with --keys, every scene key).
    Scenes {
        /// List every scene key with its alias and allowed values.
        #[arg(long)]
        keys: bool,
    },
    /// Run the built-in scenes and write a report (index.html, report.md,
    /// results.json, charts, VTK files).
    Report {
        /// Output directory (default: report).
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// No progress bars.
        #[arg(long)]
        quiet: bool,
    },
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
        } => cmd_run(&scene, &set, out, quiet, resume),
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
        Command::Report { out, quiet } => {
            let out = out.unwrap_or_else(|| PathBuf::from("report"));
            match crate::report::run_report(&out, quiet) {
                Ok(summary) => {
                    println!("{summary}");
                    0
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    1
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

fn cmd_run(spec: &str, set: &[String], out: Option<PathBuf>, quiet: bool, resume: bool) -> i32 {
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
    if scene.check.is_some() {
        return cmd_run_check(&scene, &source, &out);
    }
    let control = crate::run::RunControl {
        show_progress: !quiet,
        checkpoint_dir: Some(out.clone()),
        resume,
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

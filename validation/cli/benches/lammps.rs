//! latcon's default Newton against LAMMPS's CG (the paper's minimiser) on
//! the same lattice band, in one run (issue 13, item 1): the a = 4π,
//! m = 16 Möbius band at k = 1e-3 from the Sadowsky-type start, both to
//! ‖∇E‖₂ ≤ 1e-8 (LAMMPS's `ftol` is the same 2-norm of the force vector).
//!
//! Run: `cargo bench -p latcon-cli --bench lammps` (minutes: LAMMPS
//! needs tens of thousands of CG iterations). Prints per tool: iterations,
//! wall time, final energy, and the ratio of times; then the shape
//! difference after Kabsch alignment. Skips (prints why) without `lmp`.
//! `LATCON_BENCH_M` and `LATCON_BENCH_K` change m and k.

use std::process::Command;
use std::time::Instant;

use latcon::measure::kabsch_align;
use latcon_cli::export::{lammps, lammps_export};
use latcon_scene as scene;
use latcon_scene::run::run_scene;

fn main() {
    if Command::new("lmp").arg("-h").output().is_err() {
        println!("SKIPPED: `lmp` (LAMMPS) is not on PATH; apt-get install lammps");
        return;
    }
    let env = |name: &str, default: &str| std::env::var(name).unwrap_or_else(|_| default.into());
    let m: usize = env("LATCON_BENCH_M", "16")
        .parse()
        .expect("LATCON_BENCH_M: an integer");
    let k: f64 = env("LATCON_BENCH_K", "1e-3")
        .parse()
        .expect("LATCON_BENCH_K: a number");
    let (base, source) = scene::load("mobius", &[]).unwrap();
    let scene = base
        .with_strip(4.0 * std::f64::consts::PI, m)
        .with_stretchability(k)
        .with_gradient_tolerance(1e-8)
        .validated(&source)
        .unwrap();
    let export = lammps_export(&scene).unwrap();
    let dir = tempfile::tempdir().unwrap();
    lammps::write(&export, dir.path()).unwrap();

    let t = Instant::now();
    let o = Command::new("lmp")
        .args(["-in", &export.minimise_script_name(), "-log", "none"])
        .current_dir(dir.path())
        .output()
        .expect("run lmp");
    let lammps_time = t.elapsed().as_secs_f64();
    let out = String::from_utf8_lossy(&o.stdout);
    let e = lammps::parse_energies(&out, "final").expect("LATCON final line");
    let lammps_energy = e["ebond"] + e["eangle"];
    let dump = std::fs::read_to_string(dir.path().join(export.dump_name())).unwrap();
    let lammps_x = latcon::io::read_dump(&dump, export.positions.len()).unwrap();

    let t = Instant::now();
    let outcome = run_scene(&scene, &source, false).unwrap();
    let latcon_time = t.elapsed().as_secs_f64();
    let r = outcome.minimiser.as_ref().unwrap();
    let latcon_x: Vec<[f64; 3]> = outcome
        .x
        .chunks_exact(3)
        .map(|p| [p[0], p[1], p[2]])
        .collect();
    println!(
        "a = 4π, m = {m}, k = {k}: {} atoms, {} bonds, {} angles, gtol = ftol = 1e-8",
        export.positions.len(),
        export.bonds.len(),
        export.angles.len()
    );
    println!(
        "{:>22} {:>11} {:>10} {:>24} {:>12}",
        "", "iterations", "time (s)", "energy E", "|grad E|"
    );
    println!(
        "{:>22} {:>11} {:>10.2} {:>24.16e} {:>12.3e}",
        "LAMMPS CG", e["iterations"], lammps_time, lammps_energy, e["fnorm"]
    );
    println!(
        "{:>22} {:>11} {:>10.2} {:>24.16e} {:>12.3e}",
        "latcon Newton", r.iterations, latcon_time, r.energy, r.gradient_norm
    );
    let alignment = kabsch_align(&lammps_x, &latcon_x).unwrap();
    println!(
        "time ratio LAMMPS / latcon: {:.1}; energy difference (LAMMPS − latcon)/latcon: {:.2e}; \
         point-to-point distance after Kabsch: RMS {:.2e}, max {:.2e} (band width 1; the band's \
         soft sliding mode makes this larger than the shapes' difference)",
        lammps_time / latcon_time,
        (lammps_energy - r.energy) / r.energy,
        alignment.rms,
        alignment.max
    );
}

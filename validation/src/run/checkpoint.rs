//! Interrupt and resume for single runs.
//!
//! Lives here: the process-wide interrupt flag (set by Ctrl-C, see
//! `cli.rs`), periodic checkpoints of the accepted state, and reading them
//! back. A checkpoint `<out>/<name>.checkpoint.json` holds the resolved
//! scene's mesh, start and model (a resumed run must agree on them; the
//! minimiser and its tolerances may change), the iteration and
//! energy it was taken at, and the positions; it is written atomically every
//! [`CHECKPOINT_EVERY`] and when a run is interrupted, and removed once the
//! run's results are written. `latcon run … --resume` restarts the minimiser
//! from it (the minimiser's internal state — L-BFGS memory, FIRE velocities,
//! Newton's shift — restarts; the point does not).

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use latcon::minimise::{HistoryEntry, Observer};
use serde::{Deserialize, Serialize};

use super::progress::RunProgress;

/// Set by the Ctrl-C handler; polled by running minimisers.
pub static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Interval between periodic checkpoints.
pub const CHECKPOINT_EVERY: Duration = Duration::from_secs(10);

/// A saved state.
///
/// Positions are finite (a state with non-finite positions is never
/// written: there is nothing to resume from); the energy may not be (a
/// finite state can have an infinite energy, e.g. a collapsed triangle
/// under a barrier law) and is written as `"NaN"`/`"inf"` then, since JSON
/// has no such numbers and `null` would not read back as `f64`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Checkpoint {
    pub scene: serde_json::Value,
    pub iteration: usize,
    #[serde(with = "crate::report::serde_num::f64_or_str")]
    pub energy: f64,
    pub x: Vec<f64>,
}

/// Path of the checkpoint of scene `name` in `out`.
pub fn checkpoint_path(out: &Path, name: &str) -> PathBuf {
    out.join(format!("{name}.checkpoint.json"))
}

/// Reads a checkpoint for `scene` (as JSON); `Ok(None)` if there is none,
/// an error if it belongs to a different scene or does not parse.
pub fn read_checkpoint(
    path: &Path,
    scene: &serde_json::Value,
    dim: usize,
) -> Result<Option<Checkpoint>, String> {
    if !path.exists() {
        return Ok(None);
    }
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    parse_checkpoint(&bytes, scene, dim)
        .map(Some)
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// Parses and checks a checkpoint's bytes against `scene` and `dim`
/// coordinates (the reader behind [`read_checkpoint`], fuzzed in
/// `tests/fuzz.rs`).
pub fn parse_checkpoint(
    bytes: &[u8],
    scene: &serde_json::Value,
    dim: usize,
) -> Result<Checkpoint, String> {
    let c: Checkpoint =
        serde_json::from_slice(bytes).map_err(|e| format!("not a latcon checkpoint: {e}"))?;
    if &c.scene != scene {
        return Err(
            "the checkpoint belongs to a different scene (keys differ); remove it or run without --resume"
                .to_string(),
        );
    }
    if c.x.len() != dim || !c.x.iter().all(|v| v.is_finite()) {
        return Err("checkpoint positions do not fit this mesh".to_string());
    }
    Ok(c)
}

/// Writes a checkpoint atomically; a state with non-finite positions is
/// not written (an earlier checkpoint, if any, stays).
pub fn write_checkpoint(path: &Path, c: &Checkpoint) -> Result<(), String> {
    if !c.x.iter().all(|v| v.is_finite()) {
        return Ok(());
    }
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    latcon::io::write_json_atomic(path, c).map_err(|e| e.to_string())
}

/// The observer of a `latcon run`: progress, periodic checkpoints, Ctrl-C.
pub struct RunObserver<'a> {
    pub progress: &'a mut RunProgress,
    pub checkpoint: Option<(PathBuf, serde_json::Value)>,
    pub iteration_offset: usize,
    last: Instant,
    pub error: Option<String>,
}

impl<'a> RunObserver<'a> {
    pub fn new(
        progress: &'a mut RunProgress,
        checkpoint: Option<(PathBuf, serde_json::Value)>,
    ) -> Self {
        Self {
            progress,
            checkpoint,
            iteration_offset: 0,
            last: Instant::now(),
            error: None,
        }
    }
}

impl Observer for RunObserver<'_> {
    fn entry(&mut self, entry: &HistoryEntry) {
        self.progress.update(entry);
    }
    fn state(&mut self, entry: &HistoryEntry, x: &[f64]) {
        let due = self.last.elapsed() >= CHECKPOINT_EVERY || INTERRUPTED.load(Ordering::Relaxed);
        if let (true, Some((path, scene))) = (due, &self.checkpoint) {
            let c = Checkpoint {
                scene: scene.clone(),
                iteration: self.iteration_offset + entry.iteration,
                energy: entry.energy,
                x: x.to_vec(),
            };
            if let Err(e) = write_checkpoint(path, &c) {
                self.error = Some(e);
            }
            self.last = Instant::now();
        }
    }
    fn interrupted(&mut self) -> bool {
        INTERRUPTED.load(Ordering::Relaxed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn checkpoint(energy: f64, x: Vec<f64>) -> Checkpoint {
        Checkpoint {
            scene: serde_json::json!({"name": "t"}),
            iteration: 7,
            energy,
            x,
        }
    }

    #[test]
    fn a_checkpoint_at_a_non_finite_energy_reads_back() {
        // JSON has no NaN: serde_json wrote the energy as null, and reading
        // the checkpoint back failed ("not a latcon checkpoint")
        let dir = tempfile::tempdir().unwrap();
        let path = checkpoint_path(dir.path(), "t");
        for energy in [f64::NAN, f64::INFINITY, 1.5] {
            write_checkpoint(&path, &checkpoint(energy, vec![0.0, 1.0, 2.0])).unwrap();
            let c = read_checkpoint(&path, &serde_json::json!({"name": "t"}), 3)
                .unwrap()
                .expect("a checkpoint");
            assert_eq!((c.iteration, c.x.clone()), (7, vec![0.0, 1.0, 2.0]));
            assert!(
                c.energy == energy || (c.energy.is_nan() && energy.is_nan()),
                "{energy} → {}",
                c.energy
            );
        }
    }

    #[test]
    fn a_state_with_non_finite_positions_is_not_written() {
        // it wrote x with nulls, which did not read back; a NaN state is
        // nothing to resume from, so the previous checkpoint stays
        let dir = tempfile::tempdir().unwrap();
        let path = checkpoint_path(dir.path(), "t");
        write_checkpoint(&path, &checkpoint(f64::NAN, vec![f64::NAN, 0.0, 0.0])).unwrap();
        assert!(!path.exists());
        write_checkpoint(&path, &checkpoint(2.0, vec![0.0; 3])).unwrap();
        write_checkpoint(&path, &checkpoint(3.0, vec![0.0, f64::INFINITY, 0.0])).unwrap();
        let c = read_checkpoint(&path, &serde_json::json!({"name": "t"}), 3)
            .unwrap()
            .unwrap();
        assert_eq!(c.energy, 2.0);
    }
}

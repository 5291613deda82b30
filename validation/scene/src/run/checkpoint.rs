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
//!
//! The iteration budget is the run's, not the resumed part's: a checkpoint
//! records the minimiser that wrote it, and a resumed run of the same
//! minimiser gets `max_iterations − iteration` more iterations (none when
//! the checkpoint is at or past the limit: the run only measures and
//! writes the checkpoint's state), so the same command with `--resume`
//! stops where the uninterrupted run would have. Another minimiser (its
//! iterations are not comparable) or a checkpoint without a method (written
//! before it was recorded) gets its full `max_iterations`.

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
    #[serde(with = "latcon_report::serde_num::f64_or_str")]
    pub energy: f64,
    /// The minimiser that took the state (`newton`, `lbfgs`, …; absent in
    /// checkpoints written before it was recorded): a resumed run of the
    /// same minimiser counts `iteration` against its budget
    /// ([`remaining_iterations`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub method: Option<String>,
    pub x: Vec<f64>,
}

/// What a run's positions mean, the key a checkpoint must match: the
/// resolved scene as JSON without its minimiser, output and description
/// (so a run may resume with another method or tolerance).
pub fn checkpoint_scene(scene: &crate::Scene) -> Result<serde_json::Value, String> {
    let mut scene_json = serde_json::to_value(scene).map_err(|e| e.to_string())?;
    if let Some(o) = scene_json.as_object_mut() {
        for volatile in ["minimiser", "output", "description"] {
            o.remove(volatile);
        }
    }
    Ok(scene_json)
}

/// The iterations left to a run of `method` with budget `max_iterations`
/// resumed from `checkpoint` (module docs): `max_iterations − iteration`
/// (at least 0) if the checkpoint was written by the same method, else
/// `max_iterations`.
pub fn remaining_iterations(checkpoint: &Checkpoint, method: &str, max_iterations: usize) -> usize {
    if checkpoint.method.as_deref() == Some(method) {
        max_iterations.saturating_sub(checkpoint.iteration)
    } else {
        max_iterations
    }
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
    /// The minimiser's name, recorded in every checkpoint.
    pub method: Option<String>,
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
            method: None,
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
                method: self.method.clone(),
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
            method: None,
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

    /// The m = 2 Möbius band run by `method` for at most `max_iterations`
    /// (a gradient tolerance it cannot reach, so every run ends on its
    /// budget), resumed from the checkpoint in `dir` if there is one.
    fn band(method: &str, max_iterations: usize, dir: &Path) -> super::super::RunOutcome {
        let set = [
            "m=2".to_string(),
            "a=2pi".to_string(),
            "gtol=1e-300".to_string(),
            format!("method={method}"),
            format!("max_iterations={max_iterations}"),
        ];
        let (scene, source) = crate::load("mobius", &set).unwrap();
        let control = super::super::RunControl {
            checkpoint_dir: Some(dir.to_path_buf()),
            resume: true,
            ..Default::default()
        };
        super::super::run_scene_with(&scene, &source, &control).unwrap()
    }

    /// Catches a resumed run that gets its whole `max_iterations` again
    /// (the mutant: `remaining_iterations` returning `max_iterations`):
    /// the 982 782-vertex band resumed at iteration 3 with
    /// `max_iterations = 5` ran on past iteration 5, which was taken for
    /// slow post-processing. A checkpoint of Newton at iteration 3 leaves
    /// a Newton run of budget 5 two iterations, one at iteration 5 none
    /// (the checkpoint's state is measured as it is), and an L-BFGS run or
    /// a checkpoint without a method the full 5.
    #[test]
    fn a_resumed_run_counts_the_checkpoints_iterations_against_its_budget() {
        let dir = tempfile::tempdir().unwrap();
        let first = band("newton", 3, dir.path());
        assert_eq!(first.minimiser.as_ref().unwrap().iterations, 3);
        let (scene, _) = crate::load("mobius", &["m=2".into(), "a=2pi".into()]).unwrap();
        let path = checkpoint_path(dir.path(), &scene.name);
        let write = |iteration: usize, method: Option<&str>| {
            let c = Checkpoint {
                scene: checkpoint_scene(&scene).unwrap(),
                iteration,
                energy: first.minimiser.as_ref().unwrap().energy,
                method: method.map(String::from),
                x: first.x.clone(),
            };
            write_checkpoint(&path, &c).unwrap();
        };
        for (iteration, method, run_by, want) in [
            (3, Some("newton"), "newton", 2),
            (5, Some("newton"), "newton", 0),
            (9, Some("newton"), "newton", 0),
            (3, Some("newton"), "lbfgs", 5),
            (3, None, "newton", 5),
        ] {
            write(iteration, method);
            let o = band(run_by, 5, dir.path());
            let r = o.minimiser.as_ref().unwrap();
            assert_eq!(
                (r.iterations, r.stop),
                (want, latcon::minimise::StopReason::MaxIterations),
                "checkpoint at {iteration} by {method:?}, resumed by {run_by}"
            );
            let resumed = o.start_info.resumed_from.as_ref().expect("resumed");
            assert_eq!(resumed.iteration, iteration);
            if want == 0 {
                assert_eq!(o.x, first.x, "no iteration: the checkpoint's state");
            }
        }
    }
}

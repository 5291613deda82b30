//! The output directory's layout (case files, `.vtu`, state files), the
//! state files' format, and stale temp files of dead writers.

use std::path::{Path, PathBuf};
use std::time::Duration;

use crate::StudyError;

pub fn cases_dir(out: &Path) -> PathBuf {
    out.join("cases")
}

pub fn case_path(out: &Path, id: &str) -> PathBuf {
    cases_dir(out).join(format!("{id}.json"))
}

pub(super) fn vtk_path(out: &Path, id: &str) -> PathBuf {
    out.join("vtk").join(format!("{id}.vtu"))
}

/// `DIR/states/<id>.f64`: a case's final positions.
pub fn state_path(out: &Path, id: &str) -> PathBuf {
    out.join("states").join(format!("{id}.f64"))
}

/// Whether `name` is a temp file of `latcon::io::write_atomic`; its pid.
pub(super) fn temp_pid(name: &str) -> Option<u32> {
    if !name.starts_with('.') {
        return None;
    }
    let mut parts = name.rsplitn(4, '.');
    let _n: u64 = parts.next()?.parse().ok()?;
    let pid: u32 = parts.next()?.parse().ok()?;
    (parts.next()? == "tmp").then_some(pid)
}

pub(super) fn process_alive(pid: u32) -> bool {
    if pid == std::process::id() {
        return true;
    }
    if !Path::new("/proc/self").exists() {
        return true; // cannot tell: assume it is
    }
    Path::new("/proc").join(pid.to_string()).exists()
}

/// Removes temp files of dead writers from `dirs` (see the module docs).
pub(super) fn remove_stale_temps(dirs: &[PathBuf], whole_sweep: bool) -> usize {
    let mut removed = 0;
    for dir in dirs {
        let Ok(entries) = std::fs::read_dir(dir) else {
            continue;
        };
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            let Some(pid) = temp_pid(&name) else { continue };
            let old = e
                .metadata()
                .and_then(|m| m.modified())
                .ok()
                .and_then(|t| t.elapsed().ok())
                .is_some_and(|age| age > Duration::from_secs(3600));
            if !process_alive(pid) && (whole_sweep || old) && std::fs::remove_file(e.path()).is_ok()
            {
                removed += 1;
            }
        }
    }
    removed
}

pub(super) fn write_state(path: &Path, x: &[f64]) -> Result<(), StudyError> {
    let bytes: Vec<u8> = x.iter().flat_map(|v| v.to_le_bytes()).collect();
    latcon::io::write_atomic(path, &bytes).map_err(|source| StudyError::Write {
        path: path.to_path_buf(),
        source,
    })
}

/// Reads a state file (raw little-endian f64) written by the runner.
pub fn read_state(path: &Path) -> Result<Vec<f64>, StudyError> {
    let bytes = std::fs::read(path).map_err(|source| StudyError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    if bytes.len() % 8 != 0 {
        return Err(StudyError::StateLength {
            path: path.to_path_buf(),
        });
    }
    Ok(bytes
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temp_names_are_recognised() {
        assert_eq!(temp_pid(".case.json.tmp.1234.7"), Some(1234));
        assert_eq!(temp_pid(".results.json.tmp.99.0"), Some(99));
        assert_eq!(temp_pid("case.json"), None);
        assert_eq!(temp_pid(".case.json"), None);
        assert_eq!(temp_pid(".case.json.tmp.x.0"), None);
        assert_eq!(temp_pid(".case.json.bak.12.0"), None);
    }

    #[test]
    fn states_round_trip_bitwise() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("s.f64");
        let x = vec![0.1, -2.5e-300, f64::MIN_POSITIVE, 1.0 / 3.0, -0.0];
        write_state(&p, &x).unwrap();
        let y = read_state(&p).unwrap();
        assert_eq!(
            x.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            y.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        );
        std::fs::write(&p, [0u8; 7]).unwrap();
        assert!(read_state(&p).is_err());
    }

    #[test]
    fn stale_temps_of_dead_writers_go_live_ones_stay() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path().to_path_buf();
        // pid 4194304 exceeds Linux's pid_max: never a live process
        let dead = d.join(".x.json.tmp.4194304.0");
        let live = d.join(format!(".x.json.tmp.{}.0", std::process::id()));
        let keep = d.join("x.json");
        for p in [&dead, &live, &keep] {
            std::fs::write(p, b"x").unwrap();
        }
        // a shard run keeps young temp files of unknown writers
        assert_eq!(remove_stale_temps(std::slice::from_ref(&d), false), 0);
        assert_eq!(remove_stale_temps(std::slice::from_ref(&d), true), 1);
        assert!(!dead.exists() && live.exists() && keep.exists());
    }
}

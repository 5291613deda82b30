//! Atomic file replacement: write to a temp file, fsync, rename.
//!
//! Lives here: [`write_atomic`]. Readers (and a crashed or killed writer)
//! see either the old file or the complete new one, never a partial file,
//! because `rename` within one directory is atomic on POSIX file systems.
//! The temp file sits in the target's own directory (a rename across file
//! systems would not be atomic) and is named `.<name>.tmp.<pid>.<n>`, `n` a
//! per-process counter, so concurrent writers — threads or processes of a
//! sharded sweep — never share one.

use std::ffi::OsString;
use std::fs::{self, File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// Writes `bytes` to `path` atomically, replacing any existing file.
///
/// Steps: create `.<name>.tmp.<pid>.<n>` next to `path` (never an existing
/// file), write, `fsync` the file, rename it over `path`, then `fsync` the
/// directory (best effort: some file systems refuse it; the rename has
/// happened by then). On any error before the rename the temp file is
/// removed and `path` is untouched. The new file gets default permissions
/// (`0o666` minus the umask), not those of the file it replaces.
///
/// # Errors
/// The I/O error, e.g. a missing directory or a `path` that is a directory;
/// `InvalidInput` if `path` has no file name.
pub fn write_atomic(path: impl AsRef<Path>, bytes: &[u8]) -> io::Result<()> {
    let path = path.as_ref();
    let (tmp, mut file) = create_temp(path)?;
    let written = file
        .write_all(bytes)
        .and_then(|()| file.sync_all())
        .and_then(|()| {
            drop(file);
            fs::rename(&tmp, path)
        });
    if let Err(e) = written {
        let _ = fs::remove_file(&tmp);
        return Err(e);
    }
    if let Ok(dir) = File::open(directory_of(path)) {
        let _ = dir.sync_all();
    }
    Ok(())
}

/// The directory `path` lives in (`.` for a bare file name).
fn directory_of(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Creates a fresh temp file for `path`; a name left over by a dead process
/// that had the same pid is skipped (up to 64 tries).
fn create_temp(path: &Path) -> io::Result<(PathBuf, File)> {
    let mut tries = 0;
    loop {
        let tmp = temp_path(path)?;
        match OpenOptions::new().write(true).create_new(true).open(&tmp) {
            Ok(file) => return Ok((tmp, file)),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists && tries < 64 => tries += 1,
            Err(e) => return Err(e),
        }
    }
}

/// `.<name>.tmp.<pid>.<n>` in the directory of `path`.
fn temp_path(path: &Path) -> io::Result<PathBuf> {
    let name = path.file_name().ok_or_else(|| {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("{} has no file name", path.display()),
        )
    })?;
    let mut tmp = OsString::from(".");
    tmp.push(name);
    tmp.push(format!(
        ".tmp.{}.{}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    Ok(directory_of(path).join(tmp))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entries(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn writes_and_replaces_content() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("result.json");
        write_atomic(&path, b"first").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"first");
        write_atomic(&path, b"second, longer").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"second, longer");
        write_atomic(&path, b"").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"");
        assert_eq!(entries(dir.path()), vec!["result.json".to_string()]);
    }

    #[test]
    fn missing_directory_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("no-such-dir").join("out.vtu");
        let err = write_atomic(&path, b"data").unwrap_err();
        assert_eq!(err.kind(), io::ErrorKind::NotFound);
        assert!(entries(dir.path()).is_empty());
    }

    #[test]
    fn failed_rename_removes_the_temp_file() {
        // the target is a non-empty directory: create and write succeed,
        // the rename fails
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out.json");
        fs::create_dir(&target).unwrap();
        fs::write(target.join("keep"), b"x").unwrap();
        assert!(write_atomic(&target, b"data").is_err());
        assert_eq!(entries(dir.path()), vec!["out.json".to_string()]);
        assert!(target.is_dir());
        assert_eq!(entries(&target), vec!["keep".to_string()]);
    }

    #[test]
    fn temp_names_are_hidden_unique_and_beside_the_target() {
        let a = temp_path(Path::new("out/run.json")).unwrap();
        let b = temp_path(Path::new("out/run.json")).unwrap();
        assert_ne!(a, b);
        assert_eq!(a.parent(), Some(Path::new("out")));
        let name = a.file_name().unwrap().to_string_lossy().into_owned();
        let prefix = format!(".run.json.tmp.{}.", std::process::id());
        assert!(name.starts_with(&prefix), "{name}");
        assert!(name[prefix.len()..].parse::<u64>().is_ok());
        assert_eq!(
            temp_path(Path::new("bare.vtu")).unwrap().parent(),
            Some(Path::new("."))
        );
    }

    #[test]
    fn leftover_temp_file_is_skipped() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("x.json");
        // occupy the next 16 names the counter will hand out (other test
        // threads may take some of them first; the write must succeed anyway)
        let next = COUNTER.load(Ordering::Relaxed);
        let stale: Vec<PathBuf> = (next..next + 16)
            .map(|n| {
                let p = dir
                    .path()
                    .join(format!(".x.json.tmp.{}.{}", std::process::id(), n));
                fs::write(&p, b"stale").unwrap();
                p
            })
            .collect();
        write_atomic(&path, b"fresh").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"fresh");
        for p in &stale {
            assert_eq!(fs::read(p).unwrap(), b"stale");
        }
    }

    #[test]
    fn path_without_file_name_is_rejected() {
        let err = write_atomic(Path::new("/"), b"x").unwrap_err();
        assert_eq!(err.kind(), io::ErrorKind::InvalidInput);
    }

    #[test]
    fn concurrent_writers_never_leave_a_mixed_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("shared.txt");
        std::thread::scope(|s| {
            for t in 0..4u8 {
                let path = &path;
                s.spawn(move || {
                    for _ in 0..25 {
                        write_atomic(path, &vec![b'a' + t; 4096]).unwrap();
                    }
                });
            }
        });
        let content = fs::read(&path).unwrap();
        assert_eq!(content.len(), 4096);
        assert!(content.iter().all(|&c| c == content[0]));
        assert_eq!(entries(dir.path()), vec!["shared.txt".to_string()]);
    }
}

//! JSON output: pretty-printed, newline-terminated, written atomically.
//!
//! Lives here: [`to_json_pretty`] and [`write_json_atomic`], used for
//! `results.json` and the per-case result files of a sweep. serde_json
//! writes non-finite floats (`NaN`, `±∞`) as `null`.

use std::path::Path;

use serde::Serialize;

use super::atomic::write_atomic;
use super::OutputError;

/// `value` as pretty-printed JSON (two-space indent) with a trailing newline.
pub fn to_json_pretty<T: Serialize + ?Sized>(value: &T) -> Result<Vec<u8>, serde_json::Error> {
    let mut bytes = serde_json::to_vec_pretty(value)?;
    bytes.push(b'\n');
    Ok(bytes)
}

/// Writes `value` to `path` as pretty-printed JSON, atomically
/// ([`write_atomic`]): readers see the old file or the complete new one.
///
/// # Errors
/// [`OutputError::Json`] if serialisation fails (nothing is written),
/// [`OutputError::Io`] if the write fails.
pub fn write_json_atomic<T: Serialize + ?Sized>(
    path: impl AsRef<Path>,
    value: &T,
) -> Result<(), OutputError> {
    let path = path.as_ref();
    let bytes = to_json_pretty(value)?;
    write_atomic(path, &bytes).map_err(|source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    #[derive(Serialize, serde::Deserialize, PartialEq, Debug)]
    struct Case {
        name: String,
        energy: f64,
        counts: Vec<usize>,
    }

    #[test]
    fn round_trips_pretty_with_trailing_newline() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("case.json");
        let case = Case {
            name: "mobius-k1e-3".into(),
            energy: 0.123_456_789_012_345_6,
            counts: vec![3, 0, 6],
        };
        write_json_atomic(&path, &case).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.ends_with("}\n"));
        assert!(text.contains("\n  \"name\": \"mobius-k1e-3\""));
        let back: Case = serde_json::from_str(&text).unwrap();
        assert_eq!(back, case); // f64 round-trips exactly
    }

    #[test]
    fn non_finite_numbers_become_null() {
        let v = to_json_pretty(&[1.0, f64::NAN, f64::INFINITY]).unwrap();
        assert_eq!(
            String::from_utf8(v).unwrap(),
            "[\n  1.0,\n  null,\n  null\n]\n"
        );
    }

    #[test]
    fn serialisation_errors_write_nothing() {
        // maps with non-string keys cannot be JSON
        let mut bad = BTreeMap::new();
        bad.insert(vec![1u8], 2);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.json");
        assert!(matches!(
            write_json_atomic(&path, &bad),
            Err(OutputError::Json(_))
        ));
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
        let missing = dir.path().join("nope").join("x.json");
        assert!(matches!(
            write_json_atomic(&missing, &1),
            Err(OutputError::Io { .. })
        ));
    }
}

//! `latcon merge DIR… --out OUT`: joins sweep directories (typically the
//! shards of one sweep, run on different machines) into one.
//!
//! Reads `DIR/cases/*.json` of every input, checks that all carry one
//! sweep fingerprint (merging different sweeps is bad input, exit 2),
//! de-duplicates case ids — identical apart from `timing`: keep the first
//! (inputs in command-line order, files by name); one `ok` and one `error`:
//! keep the `ok` one (a shard rerun elsewhere fixed it); otherwise an
//! error naming the case and the first differing field — then copies the
//! chosen case files into `OUT/cases/` and writes `OUT/results.json` and
//! `OUT/timings.json` exactly as a whole-sweep run does. `OUT` may be one
//! of the inputs. A merge that lacks cases still writes its results (with
//! `counts.missing > 0`) and reports the gap. Continuation states and
//! `.vtu` files are not copied.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde_json::Value;

use super::record::{self, CaseFile, Status};
use super::runner::{case_path, cases_dir};
use crate::error::{StudyError, SweepId};

/// What a merge did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MergeReport {
    /// Case files read.
    pub files: usize,
    /// Distinct cases written.
    pub cases: usize,
    /// Duplicate case files dropped (identical apart from timing).
    pub duplicates: usize,
    /// Cases whose recorded error was replaced by a result from another input.
    pub replaced_errors: Vec<String>,
    /// Cases of the sweep in no input.
    pub missing: usize,
    /// Cases of the sweep.
    pub total: usize,
    /// The sweep's name.
    pub sweep: String,
}

impl MergeReport {
    /// 0 if every case of the sweep is present, else 1.
    pub fn exit_code(&self) -> i32 {
        if self.missing > 0 {
            1
        } else {
            0
        }
    }

    pub fn summary_text(&self, out: &Path) -> String {
        let mut s = format!(
            "merged sweep {}: {} case files → {} of {} cases ({} duplicates dropped)",
            self.sweep, self.files, self.cases, self.total, self.duplicates
        );
        if !self.replaced_errors.is_empty() {
            s += &format!(
                "; kept results over recorded errors for {}",
                self.replaced_errors.join(", ")
            );
        }
        if self.missing > 0 {
            s += &format!(
                "; {} cases missing (run the remaining shards)",
                self.missing
            );
        }
        s += &format!("; wrote {}", out.join("results.json").display());
        s
    }
}

/// The JSON-pointer path of the first difference between `a` and `b`.
pub fn first_difference(a: &Value, b: &Value, path: &str) -> Option<String> {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            for (k, v) in x {
                let p = format!("{path}/{k}");
                match y.get(k) {
                    Some(w) => {
                        if let Some(d) = first_difference(v, w, &p) {
                            return Some(d);
                        }
                    }
                    None => return Some(p),
                }
            }
            y.keys()
                .find(|k| !x.contains_key(*k))
                .map(|k| format!("{path}/{k}"))
        }
        (Value::Array(x), Value::Array(y)) => {
            for (i, (v, w)) in x.iter().zip(y).enumerate() {
                if let Some(d) = first_difference(v, w, &format!("{path}/{i}")) {
                    return Some(d);
                }
            }
            (x.len() != y.len()).then(|| format!("{path} (length {} vs {})", x.len(), y.len()))
        }
        _ => (a != b).then(|| {
            if path.is_empty() {
                "/".into()
            } else {
                path.into()
            }
        }),
    }
}

struct Found {
    record: CaseFile,
    bytes: Vec<u8>,
    path: PathBuf,
}

fn read_dir_cases(dir: &Path) -> Result<Vec<Found>, StudyError> {
    let cases = cases_dir(dir);
    if !cases.is_dir() {
        return Err(StudyError::NotASweepDir {
            dir: dir.to_path_buf(),
        });
    }
    let mut names: Vec<(String, PathBuf)> = std::fs::read_dir(&cases)
        .map_err(|source| StudyError::Read {
            path: cases.clone(),
            source,
        })?
        .flatten()
        .map(|e| (e.file_name().to_string_lossy().into_owned(), e.path()))
        .filter(|(n, _)| n.ends_with(".json") && !n.starts_with('.'))
        .collect();
    names.sort();
    let mut found = Vec::new();
    for (name, path) in names {
        let bytes = std::fs::read(&path).map_err(|source| StudyError::Read {
            path: path.clone(),
            source,
        })?;
        let record = record::parse_case(&bytes).map_err(|e| StudyError::CaseFile {
            path: path.clone(),
            source: Box::new(e),
        })?;
        if format!("{}.json", record.id) != name {
            return Err(StudyError::CaseIdMismatch {
                path,
                id: record.id,
            });
        }
        found.push(Found {
            record,
            bytes,
            path,
        });
    }
    Ok(found)
}

/// Merges the sweep directories `dirs` into `out`.
///
/// # Errors
/// Bad input ([`StudyError::exit_code`] 2) for no inputs, an input that
/// is not a sweep directory, or inputs of different sweeps; a failure
/// (exit code 1) for an unreadable or malformed case file, two different
/// results for one case, or a write error.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<MergeReport, StudyError> {
    if dirs.is_empty() {
        return Err(StudyError::NoMergeInputs);
    }
    let mut all = Vec::new();
    for d in dirs {
        all.push((d, read_dir_cases(d)?));
    }
    let Some(first) = all.iter().find_map(|(d, f)| f.first().map(|f| (*d, f))) else {
        return Err(StudyError::NoCaseFiles {
            dirs: dirs.to_vec(),
        });
    };
    let (first_dir, first) = (first.0.clone(), &first.1.record);
    for (d, found) in &all {
        if let Some(f) = found
            .iter()
            .find(|f| f.record.fingerprint != first.fingerprint)
        {
            return Err(StudyError::DifferentSweeps {
                first_dir: first_dir.to_path_buf(),
                dir: d.to_path_buf(),
                first: Box::new(SweepId {
                    name: first.header().name.clone(),
                    fingerprint: first.fingerprint.clone(),
                }),
                other: Box::new(SweepId {
                    name: f.record.header().name.clone(),
                    fingerprint: f.record.fingerprint.clone(),
                }),
            });
        }
    }
    let mut report = MergeReport {
        total: first.header().total_cases,
        sweep: first.header().name.clone(),
        ..Default::default()
    };

    let mut chosen: BTreeMap<String, Found> = BTreeMap::new();
    for (_, found) in all {
        for f in found {
            report.files += 1;
            let Some(kept) = chosen.get(&f.record.id) else {
                chosen.insert(f.record.id.clone(), f);
                continue;
            };
            let (a, b) = (kept.record.comparable(), f.record.comparable());
            if a == b {
                report.duplicates += 1;
                continue;
            }
            match (kept.record.status, f.record.status) {
                (Status::Ok, Status::Error) => {
                    report.duplicates += 1;
                    report.replaced_errors.push(f.record.id.clone());
                }
                (Status::Error, Status::Ok) => {
                    report.duplicates += 1;
                    report.replaced_errors.push(f.record.id.clone());
                    chosen.insert(f.record.id.clone(), f);
                }
                _ => {
                    return Err(StudyError::CaseDiffers {
                        at: first_difference(&a, &b, "").unwrap_or_default(),
                        id: f.record.id,
                        first: kept.path.clone(),
                        second: f.path,
                    })
                }
            }
        }
    }

    let dir = cases_dir(out);
    std::fs::create_dir_all(&dir).map_err(|source| StudyError::CreateDir {
        path: dir.clone(),
        source,
    })?;
    for (id, f) in &chosen {
        record::write_if_changed(&case_path(out, id), &f.bytes)?;
    }
    let records: Vec<CaseFile> = chosen.into_values().map(|f| f.record).collect();
    record::write_results(out, &records)?;
    report.cases = records.len();
    report.missing = report.total.saturating_sub(report.cases);
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn first_difference_names_the_path() {
        let a = json!({"x": 1, "y": {"z": [1, 2, 3]}});
        assert_eq!(first_difference(&a, &a, ""), None);
        let b = json!({"x": 1, "y": {"z": [1, 5, 3]}});
        assert_eq!(first_difference(&a, &b, "").as_deref(), Some("/y/z/1"));
        let c = json!({"x": 1, "y": {"z": [1, 2]}});
        assert_eq!(
            first_difference(&a, &c, "").as_deref(),
            Some("/y/z (length 3 vs 2)")
        );
        let d = json!({"x": 1, "y": {"z": [1, 2, 3]}, "w": 0});
        assert_eq!(first_difference(&a, &d, "").as_deref(), Some("/w"));
    }
}

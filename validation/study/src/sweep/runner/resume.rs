//! Resuming: what an existing directory holds ([`scan`]) and which cases
//! of a unit run again ([`plan_unit`]).

use std::collections::HashMap;
use std::path::Path;

use super::layout::{cases_dir, state_path, vtk_path};
use super::{Existing, Plan, RunnerOptions};
use crate::error::{StudyError, SweepId};
use crate::sweep::grid::{Case, Sweep};
use crate::sweep::record::{self, Status};

/// Reads every case file in `DIR/cases`, by file stem.
pub(super) fn scan(out: &Path, sweep: &Sweep) -> Result<HashMap<String, Existing>, StudyError> {
    let mut found = HashMap::new();
    let dir = cases_dir(out);
    let Ok(entries) = std::fs::read_dir(&dir) else {
        return Ok(found);
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(stem) = name.strip_suffix(".json") else {
            continue;
        };
        if name.starts_with('.') {
            continue;
        }
        let existing = match record::read_case(&e.path()) {
            Ok(c) if c.fingerprint != sweep.fingerprint => {
                return Err(StudyError::AnotherSweep {
                    file: e.path(),
                    found: Box::new(SweepId {
                        name: c.header().name.clone(),
                        fingerprint: c.fingerprint.clone(),
                    }),
                    sweep: Box::new(SweepId {
                        name: sweep.name.clone(),
                        fingerprint: sweep.fingerprint.clone(),
                    }),
                    dir,
                })
            }
            Ok(c) if c.id != stem => Existing::Broken(format!("it records case `{}`", c.id)),
            Ok(c) => Existing::Parsed(Box::new(c)),
            Err(old @ StudyError::OldCaseFormat(_)) => {
                return Err(StudyError::OldCaseFile {
                    file: e.path(),
                    dir,
                    source: Box::new(old),
                })
            }
            Err(why) => Existing::Broken(why.to_string()),
        };
        found.insert(stem.to_string(), existing);
    }
    Ok(found)
}

pub(super) fn plan_case(
    case: &Case,
    existing: Option<&Existing>,
    options: &RunnerOptions,
    notes: &mut Vec<String>,
) -> Plan {
    match existing {
        None => Plan::Run,
        Some(Existing::Broken(why)) => {
            notes.push(format!(
                "re-running {}: its result file does not parse ({why})",
                case.id
            ));
            Plan::Run
        }
        Some(Existing::Parsed(c)) if c.overrides != case.overrides || c.index != case.index => {
            notes.push(format!(
                "re-running {}: its result file records other overrides ({})",
                case.id,
                c.overrides.join(" ")
            ));
            Plan::Run
        }
        Some(Existing::Parsed(c)) => match c.status {
            Status::Error if options.retry_failed => Plan::Run,
            Status::Ok if options.vtk && !vtk_path(&options.out, &case.id).exists() => {
                notes.push(format!("re-running {}: --vtk and no .vtu yet", case.id));
                Plan::Run
            }
            Status::Ok if options.states && !state_path(&options.out, &case.id).exists() => {
                notes.push(format!(
                    "re-running {}: --states and no state file yet",
                    case.id
                ));
                Plan::Run
            }
            s => Plan::Skip(s),
        },
    }
}

/// Decides for every case of `unit` whether it runs. With continuation a
/// skipped case whose successor runs must have its final state on disk;
/// otherwise it runs again (deterministically, to the same result).
pub(super) fn plan_unit(
    sweep: &Sweep,
    unit: &[usize],
    existing: &HashMap<String, Existing>,
    options: &RunnerOptions,
    notes: &mut Vec<String>,
) -> Vec<Plan> {
    let mut plans: Vec<Plan> = unit
        .iter()
        .map(|&i| {
            let c = &sweep.cases[i];
            plan_case(c, existing.get(&c.id), options, notes)
        })
        .collect();
    if sweep.options.continuation {
        for j in (1..unit.len()).rev() {
            let prev = &sweep.cases[unit[j - 1]];
            // (a recorded error stays one: its successor records that it
            // could not start)
            if plans[j] == Plan::Run
                && plans[j - 1] == Plan::Skip(Status::Ok)
                && !state_path(&options.out, &prev.id).exists()
            {
                notes.push(format!(
                    "re-running {}: {} continues from its final shape, which is not on disk",
                    prev.id, sweep.cases[unit[j]].id
                ));
                plans[j - 1] = Plan::Run;
            }
        }
    }
    plans
}

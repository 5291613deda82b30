//! Reading a study sweep from disk: its case files and final states into
//! [`CaseRow`]s ([`load_sweep`], [`read_points`]).

use std::path::Path;

use super::{shape_data, CaseRow};
use crate::sweep::grid::Sweep;
use crate::sweep::record;
use crate::sweep::runner;
use crate::StudyError;

/// Reads every case of `sweep` from `dir` (its case files and states) into
/// rows tagged `key`, computing [`ShapeData`] where a state exists.
pub fn load_sweep(sweep: &Sweep, dir: &Path, key: &str) -> Result<Vec<CaseRow>, StudyError> {
    use rayon::prelude::*;
    sweep
        .cases
        .par_iter()
        .map(|case| {
            let path = runner::case_path(dir, &case.id);
            let file = record::read_case(&path).map_err(|e| StudyError::ReadCase {
                path: path.clone(),
                source: Box::new(e),
            })?;
            let mut row = CaseRow::from_record(key, &file.record);
            row.mutant = sweep.options.mutant;
            let state = runner::state_path(dir, &case.id);
            if let (Some(result), true) = (&file.record.result, state.exists()) {
                let x = runner::read_state(&state)?;
                let mesh = row.lattice_mesh()?;
                let length = result
                    .measurements
                    .centreline
                    .as_ref()
                    .map_or(f64::NAN, |c| c.length);
                row.shape = Some(
                    shape_data(&mesh, &x, &result.energies, length).map_err(|e| {
                        StudyError::CaseShape {
                            id: case.id.clone(),
                            source: Box::new(e),
                        }
                    })?,
                );
                row.state = Some(state);
            }
            Ok(row)
        })
        .collect()
}

/// Final positions of a row, as points.
pub fn read_points(row: &CaseRow) -> Option<Vec<[f64; 3]>> {
    let x = runner::read_state(row.state.as_ref()?).ok()?;
    Some(x.chunks(3).map(|c| [c[0], c[1], c[2]]).collect())
}

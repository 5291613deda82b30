//! ParaView collections of a sweep's shapes (issue 13, item 4): with
//! `--vtk`, one `DIR/vtk/<chain>.pvd` per continuation chain (same model,
//! start, `m`, `a`) listing its cases' `.vtu` files in increasing `k`, with
//! `timestep = k`, so ParaView's time slider scrubs through the sweep in k.
//!
//! Lives here: [`chain_name`], [`pvd_text`], [`write_collections`].
//! Written atomically after the cases ran; only cases whose `.vtu` exists
//! are listed (a shard or an interrupted sweep lists what it has).

use std::collections::BTreeMap;
use std::path::Path;

use super::layout::vtk_path;
use crate::sweep::grid::{a_slug, Case};
use crate::sweep::Sweep;
use crate::StudyError;

/// The chain's file stem, from its typed axes: `lattice_sadowsky_m8_a4pi`.
pub fn chain_name(case: &Case) -> String {
    let a = &case.axes;
    format!(
        "{}_{}_m{}_{}",
        a.model.as_str(),
        a.start.as_str(),
        a.m,
        a_slug(a.a_pi)
    )
}

/// A VTK `Collection` of `(timestep, file)` in the given order.
pub fn pvd_text(entries: &[(f64, String)]) -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
    );
    for (t, file) in entries {
        s.push_str(&format!(
            "    <DataSet timestep=\"{t:e}\" group=\"\" part=\"0\" file=\"{file}\"/>\n"
        ));
    }
    s.push_str("  </Collection>\n</VTKFile>\n");
    s
}

/// Writes the chains' `.pvd` files into `out/vtk`; returns how many.
pub fn write_collections(out: &Path, sweep: &Sweep) -> Result<usize, StudyError> {
    let mut chains: BTreeMap<String, Vec<(f64, String)>> = BTreeMap::new();
    for case in &sweep.cases {
        if vtk_path(out, &case.id).is_file() {
            chains
                .entry(chain_name(case))
                .or_default()
                .push((case.axes.k, format!("{}.vtu", case.id)));
        }
    }
    for (name, entries) in &mut chains {
        entries.sort_by(|p, q| p.0.total_cmp(&q.0));
        let path = out.join("vtk").join(format!("{name}.pvd"));
        latcon::io::write_atomic(&path, pvd_text(entries).as_bytes())
            .map_err(|source| StudyError::WriteCollection { path, source })?;
    }
    Ok(chains.len())
}

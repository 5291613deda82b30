//! Tests of `--modes` on real meshes, both models: each names the wrong
//! implementation it catches.

use latcon::minimise::{ModeClass, Objective};

use crate::run::{run_scene_with, RunControl, RunOutcome};

/// A small Möbius band (m = 2, a = 2π: 33 vertices, 99 variables; the
/// continuum model needs m = 4, 110 vertices, to converge) of `scene`,
/// minimised by Newton, with its `n` lowest modes.
fn small_band(scene: &str, n: usize) -> RunOutcome {
    let rows = if scene.contains("continuum") {
        "m=4"
    } else {
        "m=2"
    };
    let overrides: Vec<String> = [rows, "gtol=1e-10"].map(String::from).to_vec();
    let (scene, source) = crate::load(scene, &overrides).unwrap();
    let control = RunControl {
        modes: Some(n),
        ..Default::default()
    };
    let outcome = run_scene_with(&scene, &source, &control).unwrap();
    assert!(outcome.converged(), "{}", outcome.summary_text());
    outcome
}

fn dense_eigenvalues(energy: &dyn Objective, x: &[f64]) -> Vec<f64> {
    let mut g = vec![0.0; x.len()];
    let (_, h) = energy
        .value_gradient_hessian(x, &mut g, Default::default())
        .unwrap();
    let d = h.to_dense();
    let m = nalgebra::DMatrix::from_fn(h.n, h.n, |r, c| d[r][c]);
    let mut e: Vec<f64> = nalgebra::SymmetricEigen::new(m)
        .eigenvalues
        .iter()
        .copied()
        .collect();
    e.sort_by(f64::total_cmp);
    e
}

/// Catches: Ritz values not converted back from the shift-inverted
/// spectrum, unconverged or missing eigenpairs, a wrong rigid block — on
/// the lattice and on the continuum Hessian; and an implementation that
/// forgets to deflate (more than six rigid) or builds the rotations
/// about the wrong point (no six near-zero rigid modes).
#[test]
fn both_models_match_a_dense_eigensolver_with_six_rigid_modes() {
    for scene in ["mobius", "mobius-continuum"] {
        let o = small_band(scene, 20);
        let modes = o.modes.as_ref().unwrap();
        let dense = dense_eigenvalues(o.model.energy(), &o.x);
        let max = dense.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        assert_eq!(modes.modes.len(), 20);
        for (m, d) in modes.modes.iter().zip(&dense) {
            assert!(
                (m.eigenvalue - d).abs() <= 1e-10 * max,
                "{scene}: {} vs dense {d} (max |λ| {max})",
                m.eigenvalue
            );
            assert!(
                m.residual <= 1e-8 * modes.hessian_scale,
                "{scene}: {}",
                m.residual
            );
        }
        assert_eq!(modes.counts.rigid, 6, "{scene}: {:?}", modes.counts);
        assert_eq!(modes.rigid_span, 6, "{scene}");
        assert_eq!(modes.morse_index.count, 0, "{scene}");
        let stability = o.measurements.stability.unwrap();
        assert_eq!(stability.morse_index.map(|m| m.count), Some(0));
        assert!(modes.modes[..6].iter().all(|m| m.class == ModeClass::Rigid));
    }
}

/// Catches: fields written in another order or scaling than documented,
/// a per-vertex reshape with the wrong stride, lost precision.
#[test]
fn mode_fields_round_trip_through_the_vtu() {
    let o = small_band("mobius", 8);
    let dir = tempfile::tempdir().unwrap();
    crate::run::write_outputs(&o, dir.path()).unwrap();
    let modes = o.modes.as_ref().unwrap();
    let vtk = vtkio::Vtk::import(dir.path().join("mobius.vtu")).unwrap();
    let vtkio::model::DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
        panic!("not an unstructured grid")
    };
    let vtkio::model::Piece::Inline(piece) = &pieces[0] else {
        panic!("expected an inline piece")
    };
    for (i, m) in modes.modes.iter().enumerate() {
        let name = format!("mode_{}", i + 1);
        let attr = piece
            .data
            .point
            .iter()
            .find(|a| a.name() == name)
            .unwrap_or_else(|| panic!("missing {name}"));
        let vtkio::model::Attribute::DataArray(array) = attr else {
            panic!("{name} is not a data array")
        };
        assert!(
            matches!(
                array.elem,
                vtkio::model::ElementType::Vectors | vtkio::model::ElementType::Generic(3)
            ),
            "{name}: {:?}",
            array.elem
        );
        let vtkio::model::IOBuffer::F64(read) = &array.data else {
            panic!("{name} is not Float64")
        };
        let largest = m
            .vector
            .chunks(3)
            .map(|c| (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt())
            .fold(0.0f64, f64::max);
        assert_eq!(read.len(), m.vector.len());
        for (r, v) in read.iter().zip(&m.vector) {
            assert!(
                (r - v / largest).abs() <= 1e-15,
                "{name}: {r} vs {}",
                v / largest
            );
        }
    }
    // the modes file is typed and names the fields
    let file: super::ModesFile =
        serde_json::from_slice(&std::fs::read(dir.path().join("mobius.modes.json")).unwrap())
            .unwrap();
    assert_eq!(file.vtu_fields.len(), 8);
    assert_eq!(file.modes.modes.len(), 8);
}

/// Catches: a summary reader that requires the new `morse_index` (old
/// run records, written before it existed, must still read).
#[test]
fn old_stability_records_still_read() {
    let old = br#"{"stable": true, "test_shift": 1e-9, "negative_eigenvalue_bound": null}"#;
    let s: latcon::minimise::Stability = crate::run::lenient::from_slice(old).unwrap();
    assert!(s.stable && s.morse_index.is_none());
}

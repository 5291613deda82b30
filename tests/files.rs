//! End-to-end tests of meshes and start shapes read from files
//! (`mesh.kind = file`, `start.shape = file`; issue 13 item 2), against the
//! real `latcon` binary.
//!
//! The acceptance: a latcon `.vtu` read back as the start of a
//! `method = none` scene reproduces the run's Ψ to 1e-12 (the positions are
//! stored as binary Float64, so the same positions give the same energy;
//! the expected value is the run's own report, an independent code path
//! from the reader). The same for legacy `.vtk`, `.obj` and LAMMPS `.dump`
//! copies of the shape written here by the test, and for a strip whose
//! *mesh* is read back. Each bad-file test names the check it catches: it
//! fails if that validation is removed (the message it asserts is printed
//! only by that check).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn latcon(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_latcon"))
        .args(args)
        .output()
        .expect("run latcon")
}

fn text(o: &[u8]) -> String {
    String::from_utf8_lossy(o).into_owned()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Runs `latcon run` with `args`; asserts exit 0; returns the summary.
fn run_ok(args: &[&str], out: &Path, name: &str) -> serde_json::Value {
    let mut all = vec!["run"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--out", s(out), "--quiet"]);
    let o = latcon(&all);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}\n{}",
        text(&o.stdout),
        text(&o.stderr)
    );
    serde_json::from_slice(&std::fs::read(out.join(format!("{name}.json"))).unwrap()).unwrap()
}

fn psi(summary: &serde_json::Value) -> [f64; 3] {
    let l = &summary["energies"]["lattice"];
    ["psi", "psi_s", "psi_b"].map(|k| l[k].as_f64().unwrap())
}

/// The points and triangles of a latcon `.vtu` (read with vtkio, not
/// latcon's reader).
fn vtu_points(path: &Path) -> (Vec<[f64; 3]>, Vec<[usize; 3]>) {
    let vtk = vtkio::Vtk::import(path).unwrap();
    let vtkio::model::DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
        panic!("not an unstructured grid")
    };
    let vtkio::model::Piece::Inline(p) = &pieces[0] else {
        panic!("not inline")
    };
    let pts: Vec<f64> = p.points.clone().cast_into().unwrap();
    let vtkio::model::VertexNumbers::XML { connectivity, .. } = &p.cells.cell_verts else {
        panic!("not XML cells")
    };
    (
        pts.chunks(3).map(|c| [c[0], c[1], c[2]]).collect(),
        connectivity
            .chunks(3)
            .map(|c| [c[0] as usize, c[1] as usize, c[2] as usize])
            .collect(),
    )
}

fn write_obj(path: &Path, points: &[[f64; 3]], tris: &[[usize; 3]]) {
    let mut t = String::from("# written by tests/files.rs\n");
    for p in points {
        t += &format!("v {:e} {:e} {:e}\n", p[0], p[1], p[2]);
    }
    for f in tris {
        t += &format!("f {} {} {}\n", f[0] + 1, f[1] + 1, f[2] + 1);
    }
    std::fs::write(path, t).unwrap();
}

fn write_legacy_vtk(path: &Path, points: &[[f64; 3]], tris: &[[usize; 3]]) {
    let mut t = format!(
        "# vtk DataFile Version 2.0\nlatcon test\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS {} double\n",
        points.len()
    );
    for p in points {
        t += &format!("{:e} {:e} {:e}\n", p[0], p[1], p[2]);
    }
    t += &format!("CELLS {} {}\n", tris.len(), 4 * tris.len());
    for f in tris {
        t += &format!("3 {} {} {}\n", f[0], f[1], f[2]);
    }
    t += &format!("CELL_TYPES {}\n", tris.len());
    for _ in tris {
        t += "5\n";
    }
    std::fs::write(path, t).unwrap();
}

fn write_dump(path: &Path, points: &[[f64; 3]]) {
    let mut t = format!(
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS ss ss ss\n-9 9\n-9 9\n-9 9\nITEM: ATOMS id x y z\n",
        points.len()
    );
    // reversed order: the reader orders atoms by id
    for (i, p) in points.iter().enumerate().rev() {
        t += &format!("{} {:e} {:e} {:e}\n", i + 1, p[0], p[1], p[2]);
    }
    std::fs::write(path, t).unwrap();
}

#[test]
fn a_latcon_vtu_read_back_as_the_start_reproduces_the_runs_psi() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("A");
    let run = run_ok(&["mobius"], &a, "mobius");
    let want = psi(&run);
    // a scene file beside A/, with a path relative to the scene file
    // (the test runs latcon from another working directory)
    let scene = dir.path().join("readback.toml");
    std::fs::write(
        &scene,
        r#"name = "readback"
[mesh]
kind = "mobius"
aspect_ratio = 6.283185307179586
rows = 8
[start]
shape = "file"
path = "A/mobius.vtu"
[model]
stretchability = 1e-3
[minimiser]
method = "none"
"#,
    )
    .unwrap();
    let back = run_ok(&[s(&scene)], &dir.path().join("B"), "readback");
    let got = psi(&back);
    println!(
        "run: Ψ = {:.15e}; read back: Ψ = {:.15e}; difference {:.3e}",
        want[0],
        got[0],
        got[0] - want[0]
    );
    for (w, g) in want.iter().zip(&got) {
        assert!((w - g).abs() <= 1e-12, "{w} vs {g}");
    }
    assert_eq!(back["start"]["shape"], "file");

    // the same shape through the other readers (files written here)
    let (points, tris) = vtu_points(&a.join("mobius.vtu"));
    let obj = dir.path().join("mobius.obj");
    let vtk = dir.path().join("mobius.vtk");
    let dump = dir.path().join("mobius.final.dump");
    write_obj(&obj, &points, &tris);
    write_legacy_vtk(&vtk, &points, &tris);
    write_dump(&dump, &points);
    for (k, file) in [obj, vtk, dump].iter().enumerate() {
        let out = dir.path().join(format!("C{k}"));
        let start_path = format!("start.path={}", s(file));
        let back = run_ok(
            &[
                "mobius",
                "--set",
                "start=file",
                "--set",
                &start_path,
                "--set",
                "method=none",
            ],
            &out,
            "mobius",
        );
        let got = psi(&back);
        for (w, g) in want.iter().zip(&got) {
            assert!((w - g).abs() <= 1e-12, "{}: {w} vs {g}", file.display());
        }
    }
}

#[test]
fn a_continuum_vtu_read_back_reproduces_the_continuum_psi() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("A");
    let run = run_ok(&["mobius-continuum"], &a, "mobius-continuum");
    let path = format!("start.path={}", s(&a.join("mobius-continuum.vtu")));
    let back = run_ok(
        &[
            "mobius-continuum",
            "--set",
            "start=file",
            "--set",
            &path,
            "--set",
            "method=none",
        ],
        &dir.path().join("B"),
        "mobius-continuum",
    );
    let (w, g) = (
        run["energies"]["continuum"]["psi"].as_f64().unwrap(),
        back["energies"]["continuum"]["psi"].as_f64().unwrap(),
    );
    println!("continuum: run Ψ = {w:.15e}, read back {g:.15e}");
    assert!((w - g).abs() <= 1e-12, "{w} vs {g}");
}

/// A bent strip run (`method = none`), for the mesh tests.
fn strip_run(dir: &Path) -> (PathBuf, [f64; 3]) {
    let out = dir.join("strip");
    let run = run_ok(
        &[
            "mobius",
            "--set",
            "name=strip",
            "--set",
            "mesh.kind=strip",
            "--set",
            "m=4",
            "--set",
            "a=3",
            "--set",
            "start=cylinder",
            "--set",
            "radius=2",
            "--set",
            "phi=0.3",
            "--set",
            "method=none",
        ],
        &out,
        "strip",
    );
    (out.join("strip.vtu"), psi(&run))
}

#[test]
fn a_strip_mesh_read_from_its_vtu_gives_the_generated_strips_energies() {
    // mesh from the file's `reference` field, start from the same file:
    // rest lengths, triplets and positions are the generator's, so Ψ is
    // the generated strip's (to rounding of a different summation order)
    let dir = tempfile::tempdir().unwrap();
    let (vtu, want) = strip_run(dir.path());
    let mesh = format!("mesh.path={}", s(&vtu));
    let back = run_ok(
        &[
            "mobius",
            "--set",
            "name=strip",
            "--set",
            "mesh.kind=file",
            "--set",
            &mesh,
            "--set",
            "start=file",
            "--set",
            "method=none",
        ],
        &dir.path().join("B"),
        "strip",
    );
    let got = psi(&back);
    println!(
        "strip: generated Ψ = {:.15e}, from file {:.15e}",
        want[0], got[0]
    );
    for (w, g) in want.iter().zip(&got) {
        assert!((w - g).abs() <= 1e-12 * w.abs().max(1e-300), "{w} vs {g}");
    }
    // and it minimises (file meshes are ordinary meshes)
    let min = run_ok(
        &[
            "mobius",
            "--set",
            "name=strip",
            "--set",
            "mesh.kind=file",
            "--set",
            &mesh,
            "--set",
            "start=file",
        ],
        &dir.path().join("C"),
        "strip",
    );
    assert_eq!(min["stop_reason"], "converged-gradient");
}

#[test]
fn the_continuum_model_runs_on_a_non_orientable_mesh_with_a_3d_reference() {
    // the Möbius band's Sadowsky-type start as the mesh *and* its
    // reference (`points`): the chord triangles are not flat at every
    // vertex, so the lattice refuses the mesh (no straight triplets), and
    // the continuum model's stretching energy at the reference is 0
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("A");
    run_ok(&["mobius", "--set", "method=none"], &a, "mobius");
    let mesh = format!("mesh.path={}", s(&a.join("mobius.vtu")));
    let common = [
        "--set",
        "mesh.kind=file",
        "--set",
        &mesh,
        "--set",
        "mesh.reference_field=points",
        "--set",
        "start=file",
        "--set",
        "method=none",
    ];
    let mut args = vec!["mobius-continuum"];
    args.extend_from_slice(&common);
    let c = run_ok(&args, &dir.path().join("B"), "mobius-continuum");
    let psi_s = c["energies"]["continuum"]["psi_s"].as_f64().unwrap();
    assert!(psi_s.abs() < 1e-20, "stretching at the reference: {psi_s}");
    assert!(c["energies"]["continuum"]["psi_b"].as_f64().unwrap() > 0.0);

    let mut args = vec!["run", "mobius"];
    args.extend_from_slice(&common);
    let out = dir.path().join("L");
    args.extend_from_slice(&["--out", s(&out)]);
    let o = latcon(&args);
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("ill-defined at vertex") && err.contains("mobius.vtu"),
        "{err}"
    );
    assert!(!out.exists());
}

/// `latcon run ARGS` must exit 2, name `file` and mention every one of
/// `words`, and write nothing.
fn assert_bad(args: &[&str], file: &Path, words: &[&str]) {
    let out = tempfile::tempdir().unwrap().path().join("never");
    let mut all = vec!["run"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--out", s(&out), "--quiet"]);
    let o = latcon(&all);
    let err = text(&o.stderr);
    assert_eq!(
        o.status.code(),
        Some(2),
        "{args:?}: {err}{}",
        text(&o.stdout)
    );
    let name = file.display().to_string();
    assert!(err.contains(&name), "message does not name {name}: {err}");
    for w in words {
        assert!(err.contains(w), "message lacks `{w}`: {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
    assert!(!out.exists(), "{} was written", out.display());
}

fn mesh_args(path: &Path, model: &str) -> Vec<String> {
    [
        "name=f".to_string(),
        "mesh.kind=file".into(),
        format!("mesh.path={}", s(path)),
        "start=file".into(),
        "method=none".into(),
        format!("model={model}"),
    ]
    .into_iter()
    .flat_map(|a| ["--set".to_string(), a])
    .collect()
}

fn run_mesh_file(path: &Path, model: &str, words: &[&str]) {
    let mut args = vec!["mobius".to_string()];
    args.extend(mesh_args(path, model));
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    assert_bad(&refs, path, words);
}

fn run_start_file(path: &Path, words: &[&str]) {
    let p = format!("start.path={}", s(path));
    assert_bad(
        &[
            "mobius",
            "--set",
            "start=file",
            "--set",
            &p,
            "--set",
            "method=none",
        ],
        path,
        words,
    );
}

const SQUARE: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";

#[test]
fn bad_mesh_files_exit_2_naming_the_file_and_the_element() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let write = |name: &str, body: &str| {
        let p = d.join(name);
        std::fs::write(&p, body).unwrap();
        p
    };
    // truncated .vtu (half of a real one): vtkio's parse error, named
    let (vtu, _) = strip_run(d);
    let bytes = std::fs::read(&vtu).unwrap();
    let cut = write("cut.vtu", "");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    run_mesh_file(&cut, "continuum", &["not a readable XML file"]);
    run_start_file(&cut, &["not a readable XML file"]);
    // non-manifold: edge (0, 1) in three triangles (TriMesh's edge check)
    let nm = write(
        "nm.obj",
        &format!("{SQUARE}v 0.5 -1 0\nv 0.5 -2 1\nf 1 2 3\nf 1 3 4\nf 1 2 5\nf 2 1 6\n"),
    );
    run_mesh_file(&nm, "continuum", &["edge (0, 1)", "non-manifold"]);
    // NaN reference coordinate (the reference finiteness check)
    let nan = write("nan.obj", "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n");
    run_mesh_file(&nan, "continuum", &["vertex 2", "not finite"]);
    // zero-area triangle (the area check): vertex 3 on the segment 0–1
    let flat = write(
        "zero.obj",
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0.5 0 0\nf 1 2 3\nf 1 4 2\n",
    );
    run_mesh_file(&flat, "continuum", &["triangle 1", "zero reference area"]);
    // index out of range: OBJ (the reader's index check) and legacy VTK
    // (latcon's check of every cell index against the point count)
    let oob = write("oob.obj", &format!("{SQUARE}f 1 2 9\n"));
    run_mesh_file(
        &oob,
        "continuum",
        &["line 5", "triangle 0", "vertex 9 is not defined"],
    );
    let oobv = write(
        "oob.vtk",
        "# vtk DataFile Version 2.0\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 3 double\n0 0 0\n1 0 0\n0 1 0\nCELLS 1 4\n3 0 1 7\nCELL_TYPES 1\n5\n",
    );
    run_mesh_file(&oobv, "continuum", &["triangle 0 uses point 7", "3 points"]);
    // a cell that is not a triangle (the cell-type check)
    let quad = write(
        "quad.vtk",
        "# vtk DataFile Version 2.0\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n0 0 0\n1 0 0\n1 1 0\n0 1 0\nCELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n9\n",
    );
    run_mesh_file(&quad, "continuum", &["cell 0 has 4 points"]);
    // wrong field size: a 3-point mesh whose `reference` has 2 tuples
    // (vtkio drops such an array silently; latcon's check that every
    // declared point field arrived catches it)
    let field = write(
        "field.vtu",
        r#"<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt64">
<UnstructuredGrid><Piece NumberOfPoints="3" NumberOfCells="1">
<PointData><DataArray type="Float64" Name="reference" NumberOfComponents="3" format="ascii">0 0 0 1 0 0</DataArray></PointData>
<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">0 0 0 1 0 0 0 1 0</DataArray></Points>
<Cells><DataArray type="UInt64" Name="connectivity" format="ascii">0 1 2</DataArray>
<DataArray type="UInt64" Name="offsets" format="ascii">3</DataArray>
<DataArray type="UInt8" Name="types" format="ascii">5</DataArray></Cells>
</Piece></UnstructuredGrid></VTKFile>
"#,
    );
    run_mesh_file(
        &field,
        "continuum",
        &["point field `reference` could not be read", "3 points"],
    );
    // a reference field that does not exist (the field lookup)
    let mut args = vec!["mobius".to_string()];
    args.extend(mesh_args(&vtu, "continuum"));
    args.extend(["--set".into(), "mesh.reference_field=nope".into()]);
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    assert_bad(
        &refs,
        &vtu,
        &["mesh.reference_field = nope", "reference, displacement"],
    );
    // the flat fundamental domain of a Möbius band folds (the fold check)
    let a = d.join("A");
    run_ok(
        &["mobius", "--set", "m=4", "--set", "method=none"],
        &a,
        "mobius",
    );
    run_mesh_file(
        &a.join("mobius.vtu"),
        "continuum",
        &["folds over edge", "triangles"],
    );
    // the lattice refuses a mesh whose lines are ill-defined (a moved
    // interior vertex of a flat hexagon), naming the vertex; the continuum
    // model runs on it
    let hex = write(
        "hex.obj",
        "v 0.1 0 0\nv 1 0 0\nv 0.5 0.8660254 0\nv -0.5 0.8660254 0\nv -1 0 0\nv -0.5 -0.8660254 0\nv 0.5 -0.8660254 0\nf 1 2 3\nf 1 3 4\nf 1 4 5\nf 1 5 6\nf 1 6 7\nf 1 7 2\n",
    );
    run_mesh_file(&hex, "lattice", &["ill-defined at vertex 0"]);
    let mut args = vec!["run".to_string(), "mobius".to_string()];
    args.extend(mesh_args(&hex, "continuum"));
    let out = d.join("hex-out");
    args.extend(["--out".into(), s(&out).to_string(), "--quiet".into()]);
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = latcon(&refs);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
}

#[test]
fn bad_start_files_exit_2_naming_the_file_and_the_element() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let a = d.join("A");
    run_ok(&["mobius", "--set", "method=none"], &a, "mobius");
    let (points, tris) = vtu_points(&a.join("mobius.vtu"));
    // vertex count mismatch: a strip's file as the Möbius band's start
    let (strip_vtu, _) = strip_run(d);
    run_start_file(&strip_vtu, &["points, the mesh has 396 vertices"]);
    // NaN coordinate at vertex 7 (the start's finiteness check)
    let mut nan = points.clone();
    nan[7][2] = f64::NAN;
    let p = d.join("nan.obj");
    write_obj(&p, &nan, &tris);
    run_start_file(&p, &["vertex 7 has non-finite coordinates"]);
    // renumbered vertices: two vertices swapped in the triangles (the
    // start's triangle check; same count, different numbering)
    let swapped: Vec<[usize; 3]> = tris
        .iter()
        .map(|t| {
            t.map(|v| match v {
                0 => 200,
                200 => 0,
                v => v,
            })
        })
        .collect();
    let p = d.join("swapped.obj");
    write_obj(&p, &points, &swapped);
    run_start_file(&p, &["is not a triangle of the mesh"]);
    // a LAMMPS dump with an atom id outside 1..=396 (read_dump's check)
    let p = d.join("bad.dump");
    let mut dump = points.clone();
    dump.truncate(395);
    write_dump(&p, &dump);
    let t = std::fs::read_to_string(&p).unwrap() + "400 0 0 0\n";
    std::fs::write(&p, t).unwrap();
    run_start_file(&p, &["id 400 outside 1..=396"]);
    // an unknown extension
    let p = d.join("shape.xyz");
    std::fs::write(&p, "1 2 3\n").unwrap();
    run_start_file(&p, &["unknown start format", ".vtu | .vtk | .obj | .dump"]);
}

//! Fuzzing latcon's readers on the stable toolchain (issue 13 item 5): the
//! scene parser (TOML text and `--set` overrides → validated scene), the
//! mesh readers (`.vtu`, `.vtk`, `.obj` bytes → `MeshFile` → the mesh
//! builder), the start-file reader (incl. LAMMPS `.dump`), the checkpoint
//! reader and the sweep case-file reader.
//!
//! Inputs are valid files mutated by a seeded ChaCha8 generator (byte
//! flips, random bytes, truncation, deleted and duplicated ranges, number
//! substitution — NaN, ±inf, huge, negative, overflowing integers — and
//! format keywords inserted), plus purely random bytes, so most inputs get
//! past the first parse. Every input runs under `catch_unwind`; any panic
//! fails the test. A panic hook counts every panic, including any that
//! vtkio's parser raises and latcon's reader contains (reported apart as
//! `contained`; they also fail the test, since no panic should be
//! reachable from input).
//!
//! Bounded run (part of `cargo test`, deterministic, a few seconds):
//! 20 000 inputs in all (about a second). Long run:
//! `LATCON_FUZZ_CASES=1000000 cargo test -p latcon-cli --test fuzz -- --nocapture`
//! (the test profile is optimised; `--release` works too, after a release
//! build). vtkio's legacy parser prints nom's parse errors to stdout; the
//! lines that matter start with `fuzz`.
//! (the count is the total, split evenly over the seven targets;
//! `LATCON_FUZZ_SEED` changes the seed). It prints, per target, the inputs,
//! how many were accepted and rejected, and the panics.

use std::cell::Cell;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;

use latcon::io::{parse_mesh_bytes, FileFormat, VtuFields};
use latcon::mesh::{mesh_from_reference, strip, LatticeMesh};
use latcon_checks::registry::all_check_keys;
use latcon_checks::scene::{builtin_check_scenes, parse_check_scene};
use latcon_scene::run::checkpoint::{parse_checkpoint, Checkpoint};
use latcon_scene::run::start_file::parse_start;
use latcon_scene::{self as scene, builtin_scenes, KEYS};
use latcon_study::sweep::record::{ok_record, parse_case, InitialShape};
use latcon_study::sweep::{GridChoice, Resolution, Sweep, SweepOptions};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

thread_local! {
    /// Panics on this thread (the hook runs on the panicking thread, so
    /// another test's panics are not counted).
    static PANICS: Cell<usize> = const { Cell::new(0) };
}

const NUMBERS: [&str; 18] = [
    "NaN",
    "nan",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e999",
    "-1",
    "-0",
    "0",
    "4294967296",
    "18446744073709551616",
    "-9223372036854775809",
    "1e-320",
    "3.5",
    "2",
    "99999999",
    "-7",
];

/// A reader under test: Ok accepted, Err rejected with a message.
type Reader<'a> = Box<dyn Fn(&[u8]) -> Result<(), String> + 'a>;

/// One fuzz target: a name, its valid seed inputs, format keywords to
/// insert, and the reader (Ok: accepted, Err: rejected with a message).
struct Target<'a> {
    name: &'static str,
    seeds: Vec<Vec<u8>>,
    words: Vec<&'static str>,
    read: Reader<'a>,
}

#[derive(Default, Debug)]
struct Stats {
    inputs: usize,
    accepted: usize,
    rejected: usize,
    escaped_panics: usize,
    contained_panics: usize,
    empty_messages: usize,
}

/// A number-like token's byte range near `at`, if any.
fn number_at(b: &[u8], at: usize) -> Option<(usize, usize)> {
    let is_num = |c: u8| c.is_ascii_digit() || matches!(c, b'.' | b'-' | b'+' | b'e' | b'E');
    let start = (at..b.len()).find(|&i| b[i].is_ascii_digit())?;
    let mut lo = start;
    while lo > 0 && is_num(b[lo - 1]) {
        lo -= 1;
    }
    let mut hi = start;
    while hi < b.len() && is_num(b[hi]) {
        hi += 1;
    }
    Some((lo, hi))
}

fn mutate(rng: &mut ChaCha8Rng, seed: &[u8], words: &[&str]) -> Vec<u8> {
    if rng.gen_range(0..10) == 0 {
        let n = rng.gen_range(0..256);
        return (0..n).map(|_| rng.gen()).collect();
    }
    let mut b = seed.to_vec();
    for _ in 0..rng.gen_range(1..=4) {
        let len = b.len();
        match rng.gen_range(0..8) {
            0 if len > 0 => {
                let i = rng.gen_range(0..len);
                b[i] ^= 1 << rng.gen_range(0..8);
            }
            1 if len > 0 => {
                let i = rng.gen_range(0..len);
                b[i] = rng.gen();
            }
            2 => b.truncate(rng.gen_range(0..=len)),
            3 if len > 0 => {
                let i = rng.gen_range(0..len);
                let j = (i + rng.gen_range(1..64)).min(len);
                b.drain(i..j);
            }
            4 if len > 0 => {
                let i = rng.gen_range(0..len);
                let j = (i + rng.gen_range(1..128)).min(len);
                let copy: Vec<u8> = b[i..j].to_vec();
                let at = rng.gen_range(0..=b.len());
                b.splice(at..at, copy);
            }
            5 | 6 if len > 0 => {
                // number substitution (twice as likely: it gets past parsers)
                if let Some((lo, hi)) = number_at(&b, rng.gen_range(0..len)) {
                    let n = NUMBERS[rng.gen_range(0..NUMBERS.len())];
                    b.splice(lo..hi, n.bytes());
                }
            }
            _ if !words.is_empty() => {
                let w = words[rng.gen_range(0..words.len())];
                let at = rng.gen_range(0..=len);
                b.splice(at..at, w.bytes());
            }
            _ => {}
        }
    }
    b
}

fn run_target(t: &Target, cases: usize, seed: u64) -> Stats {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut st = Stats::default();
    for k in 0..cases {
        // every seed once unmutated first: the readers must accept them
        let input = if k < t.seeds.len() {
            t.seeds[k].clone()
        } else {
            let s = &t.seeds[rng.gen_range(0..t.seeds.len())];
            mutate(&mut rng, s, &t.words)
        };
        let before = PANICS.with(Cell::get);
        let r = catch_unwind(AssertUnwindSafe(|| (t.read)(&input)));
        let contained = PANICS.with(Cell::get) - before;
        st.inputs += 1;
        match &r {
            Ok(Ok(())) => st.accepted += 1,
            Ok(Err(m)) => {
                st.rejected += 1;
                if m.trim().is_empty() {
                    st.empty_messages += 1;
                }
            }
            Err(_) => {
                st.escaped_panics += 1;
                eprintln!(
                    "{}: PANIC on input {k} ({} bytes): {:?}",
                    t.name,
                    input.len(),
                    String::from_utf8_lossy(&input[..input.len().min(400)])
                );
                continue;
            }
        }
        if contained > 0 {
            st.contained_panics += contained;
            eprintln!(
                "{}: contained panic on input {k}: {:?}",
                t.name,
                String::from_utf8_lossy(&input[..input.len().min(400)])
            );
        }
        if k < t.seeds.len() {
            assert!(
                matches!(r, Ok(Ok(()))),
                "{}: seed {k} rejected: {r:?}",
                t.name
            );
        }
    }
    st
}

fn small_mesh() -> LatticeMesh {
    strip(2, 5, 1.0).unwrap()
}

fn positions(lm: &LatticeMesh) -> Vec<[f64; 3]> {
    lm.reference
        .iter()
        .map(|p| [p[0], p[1], 0.1 * p[0].sin()])
        .collect()
}

fn vtu_seed(lm: &LatticeMesh) -> Vec<u8> {
    let mut f = VtuFields::new();
    f.add_point_vector("reference", lm.flat_positions());
    f.add_point_scalar("h2", vec![0.5; lm.n_vertices()]);
    latcon::io::vtu_bytes(&positions(lm), lm.mesh.faces(), &f).unwrap()
}

fn legacy_seed(points: &[[f64; 3]], tris: &[[usize; 3]]) -> Vec<u8> {
    let mut t = format!(
        "# vtk DataFile Version 2.0\nfuzz\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS {} double\n",
        points.len()
    );
    for p in points {
        t += &format!("{} {} {}\n", p[0], p[1], p[2]);
    }
    t += &format!("CELLS {} {}\n", tris.len(), 4 * tris.len());
    for f in tris {
        t += &format!("3 {} {} {}\n", f[0], f[1], f[2]);
    }
    t += &format!("CELL_TYPES {}\n", tris.len());
    t += &"5\n".repeat(tris.len());
    t += &format!("POINT_DATA {}\nVECTORS reference double\n", points.len());
    for p in points {
        t += &format!("{} {} 0\n", p[0], p[1]);
    }
    t.into_bytes()
}

fn obj_seed(points: &[[f64; 3]], tris: &[[usize; 3]]) -> Vec<u8> {
    let mut t = String::from("# fuzz\no sheet\n");
    for p in points {
        t += &format!("v {} {} {}\n", p[0], p[1], p[2]);
    }
    for f in tris {
        t += &format!(
            "f {}/1 {}//1 -{}\n",
            f[0] + 1,
            f[1] + 1,
            points.len() - f[2]
        );
    }
    t.into_bytes()
}

fn dump_seed(points: &[[f64; 3]]) -> Vec<u8> {
    let mut t = format!(
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS ss ss ss\n-9 9\n-9 9\n-9 9\nITEM: ATOMS id x y z\n",
        points.len()
    );
    for (i, p) in points.iter().enumerate() {
        t += &format!("{} {} {} {}\n", i + 1, p[0], p[1], p[2]);
    }
    t.into_bytes()
}

/// A mesh file through the reader and then the mesh builder.
fn read_mesh(bytes: &[u8], format: FileFormat) -> Result<(), String> {
    let f = parse_mesh_bytes(bytes, format, "fuzz").map_err(|e| e.to_string())?;
    let reference = match f.point_field("reference") {
        Some(r) if r.components == 3 => r.values.chunks(3).map(|c| [c[0], c[1], c[2]]).collect(),
        _ => f.points.clone(),
    };
    mesh_from_reference(f.triangles, &reference)
        .map(|_| ())
        .map_err(|e| e.to_string())
}

fn case_seed() -> Vec<u8> {
    let sweep = Sweep::build(
        "mobius",
        SweepOptions {
            grid: GridChoice::Quick,
            resolution: Resolution::Paper,
            ..Default::default()
        },
    )
    .unwrap();
    let case = &sweep.cases[0];
    let outcome = latcon_scene::run::run_scene(&case.scene, "fuzz", false).unwrap();
    let initial = InitialShape::SceneStart {
        shape: latcon_scene::StartShape::Sadowsky,
    };
    let record = ok_record(&sweep, case, &outcome, &initial);
    latcon::io::to_json_pretty(&record).unwrap()
}

#[test]
fn readers_never_panic_on_mutated_input() {
    let total: usize = std::env::var("LATCON_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(20_000);
    let seed: u64 = std::env::var("LATCON_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0x1a7c_0013);
    std::panic::set_hook(Box::new(|info| {
        PANICS.with(|c| c.set(c.get() + 1));
        eprintln!("panic: {info}");
    }));

    let lm = small_mesh();
    let pts = positions(&lm);
    let tris = lm.mesh.faces().to_vec();
    let mut scene_seeds: Vec<Vec<u8>> = builtin_scenes()
        .iter()
        .chain(builtin_check_scenes())
        .map(|b| b.toml.as_bytes().to_vec())
        .collect();
    scene_seeds.push(
        b"name = \"f\"\n[mesh]\nkind = \"file\"\npath = \"m.vtu\"\nreference_field = \"reference\"\n[start]\nshape = \"file\"\n[model]\nkind = \"continuum\"\nstretchability = 1e-3\n[minimiser]\nmethod = \"none\"\n"
            .to_vec(),
    );
    let check_keys = all_check_keys();
    let key_words: Vec<&'static str> = KEYS.iter().chain(&check_keys).map(|k| k.path).collect();
    let mut scene_words = vec![
        "[mesh]",
        "[start]",
        "[model]",
        "[check]",
        "[check.quick]",
        " = ",
        "\"",
        "{",
        "[",
        "]",
        "\n",
        "=",
        "true",
        "1e-3",
        "\"file\"",
        "\"mobius\"",
    ];
    scene_words.extend(key_words.iter().copied());
    let checkpoint_scene =
        serde_json::json!({"name": "mobius", "mesh": {"kind": "mobius", "rows": 2}});
    let checkpoint = serde_json::to_vec_pretty(&Checkpoint {
        scene: checkpoint_scene.clone(),
        iteration: 3,
        energy: 1.25e-3,
        method: Some("newton".to_string()),
        x: vec![0.5; 9],
    })
    .unwrap();
    let case = case_seed();

    let targets = [
        Target {
            name: "scene (TOML + --set)",
            seeds: scene_seeds,
            words: scene_words,
            read: Box::new(|b: &[u8]| {
                let text = String::from_utf8_lossy(b);
                // the last line, when it looks like key=value, is an override
                let (body, over) = match text.rsplit_once('\n') {
                    Some((head, tail)) if tail.contains('=') && !tail.contains(' ') => {
                        (head.to_string(), vec![tail.to_string()])
                    }
                    _ => (text.to_string(), vec![]),
                };
                // a `[check]` section makes it a check scene (as `latcon
                // run` reads files)
                if body.contains("[check") {
                    parse_check_scene(&body, "fuzz", &over, None)
                        .map(|_| ())
                        .map_err(|e| e.to_string())
                } else {
                    scene::parse(&body, "fuzz", &over)
                        .map(|_| ())
                        .map_err(|e| e.to_string())
                }
            }),
        },
        Target {
            name: "mesh .vtu",
            seeds: vec![
                vtu_seed(&lm),
                include_str!("fuzz_seed.vtu").as_bytes().to_vec(),
            ],
            words: vec![
                "<DataArray",
                "</DataArray>",
                "format=\"ascii\"",
                "NumberOfPoints=\"",
                "type=\"Float32\"",
                "Name=\"reference\"",
                "\"",
                ">",
                "<",
                "offsets",
                "types",
            ],
            read: Box::new(|b: &[u8]| read_mesh(b, FileFormat::Vtu)),
        },
        Target {
            name: "mesh .vtk",
            seeds: vec![legacy_seed(&pts, &tris)],
            words: vec![
                "POINTS ",
                "CELLS ",
                "CELL_TYPES ",
                "POINT_DATA ",
                "SCALARS s double 1\nLOOKUP_TABLE default\n",
                "FIELD f 1\n",
                "POLYGONS ",
                "float",
                "\n",
                " ",
            ],
            read: Box::new(|b: &[u8]| read_mesh(b, FileFormat::Vtk)),
        },
        Target {
            name: "mesh .obj",
            seeds: vec![obj_seed(&pts, &tris)],
            words: vec![
                "v ", "f ", "/", "//", "-", "\n", "vt 0 0\n", "l 1 2\n", "# c\n", " ",
            ],
            read: Box::new(|b: &[u8]| read_mesh(b, FileFormat::Obj)),
        },
        Target {
            name: "start (.dump, .obj)",
            seeds: vec![dump_seed(&pts), obj_seed(&pts, &tris)],
            words: vec!["ITEM: ATOMS id x y z\n", "ITEM: ", "\n", " ", "v ", "f "],
            read: Box::new(|b: &[u8]| {
                let ext = if b.starts_with(b"ITEM") {
                    "s.dump"
                } else {
                    "s.obj"
                };
                parse_start(b, Path::new(ext), &lm).map(|_| ())
            }),
        },
        Target {
            name: "checkpoint",
            seeds: vec![checkpoint],
            words: vec![
                "\"x\": [",
                "\"NaN\"",
                "\"inf\"",
                "null",
                ",",
                "]",
                "}",
                "\"energy\": ",
            ],
            read: Box::new(|b: &[u8]| parse_checkpoint(b, &checkpoint_scene, 9).map(|_| ())),
        },
        Target {
            name: "sweep case file",
            seeds: vec![case],
            words: vec![
                "\"status\": \"ok\"",
                "\"status\": \"error\"",
                "\"NaN\"",
                "null",
                "\"format\": ",
                ",",
                "]",
                "}",
                "\"result\": null",
            ],
            read: Box::new(|b: &[u8]| parse_case(b).map(|_| ()).map_err(|e| e.to_string())),
        },
    ];
    // the total split evenly, the remainder to the first targets
    let share = |i: usize| (total / targets.len() + usize::from(i < total % targets.len())).max(3);
    let t0 = std::time::Instant::now();
    let mut sum = Stats::default();
    for (i, t) in targets.iter().enumerate() {
        let t1 = std::time::Instant::now();
        let st = run_target(t, share(i), seed + i as u64);
        println!(
            "fuzz {:<22} {:>8} inputs: {:>8} accepted, {:>8} rejected, {} panics ({} contained in the parser), {:.1} s",
            t.name,
            st.inputs,
            st.accepted,
            st.rejected,
            st.escaped_panics,
            st.contained_panics,
            t1.elapsed().as_secs_f64()
        );
        assert_eq!(
            st.empty_messages, 0,
            "{}: a rejection without a message",
            t.name
        );
        sum.inputs += st.inputs;
        sum.accepted += st.accepted;
        sum.rejected += st.rejected;
        sum.escaped_panics += st.escaped_panics;
        sum.contained_panics += st.contained_panics;
    }
    let _ = std::panic::take_hook();
    println!(
        "fuzz total: {} inputs, {} accepted, {} rejected, {} panics, {} contained parser panics, seed {seed:#x}, {:.1} s",
        sum.inputs,
        sum.accepted,
        sum.rejected,
        sum.escaped_panics,
        sum.contained_panics,
        t0.elapsed().as_secs_f64()
    );
    assert_eq!(sum.escaped_panics, 0, "panics reached the caller");
    assert_eq!(
        sum.contained_panics, 0,
        "the vtkio parser panicked (contained by the reader)"
    );
}

#[test]
fn the_harness_catches_a_reader_that_panics() {
    // a deliberately wrong reader (indexes past the input; the seed itself
    // is fine) must be counted as an escaped panic once mutations truncate
    // it: the fuzz test above can fail
    let t = Target {
        name: "panicking-later",
        seeds: vec![b"abcd".to_vec()],
        words: vec![],
        read: Box::new(|b: &[u8]| {
            let _ = b[3];
            Ok(())
        }),
    };
    let st = run_target(&t, 200, 1);
    assert!(
        st.escaped_panics > 0,
        "truncations must reach the panic: {st:?}"
    );
}

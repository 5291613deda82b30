//! Wavefront OBJ reader: `v` and triangular `f` statements.
//!
//! Lives here: [`parse_obj`]. A small hand parser, not a crate: latcon needs
//! the file's own vertex numbering (vertex `v` of a start file is vertex `v`
//! of the mesh) and one connected sheet, and `tobj` (the well-kept OBJ
//! crate, checked at 4.0.5) renumbers vertices in order of first use within
//! each object or material group and drops unused ones, so a start shape
//! read through it would be permuted. The subset read: `v x y z [w]` (a
//! trailing weight or colour is ignored), `f a b c` with `i`, `i/t`,
//! `i//n`, `i/t/n` and negative (relative) indices; `vt`, `vn`, `vp`, `o`,
//! `g`, `s`, `usemtl`, `mtllib` and comments are skipped; polygons with more
//! than three corners and other statements (`l`, `p`, free-form geometry)
//! are errors naming the line.

use super::{MeshFile, ReadError};

const SKIPPED: [&str; 8] = ["vt", "vn", "vp", "o", "g", "s", "usemtl", "mtllib"];

/// Parses an OBJ file's bytes.
pub fn parse_obj(bytes: &[u8], name: &str) -> Result<MeshFile, ReadError> {
    let text = std::str::from_utf8(bytes)
        .map_err(|e| ReadError::new(name, format!("not UTF-8 text (byte {})", e.valid_up_to())))?;
    let mut mesh = MeshFile::default();
    for (k, raw) in text.lines().enumerate() {
        let line_no = k + 1;
        let at = |m: String| ReadError::new(name, format!("line {line_no}: {m}"));
        let line = raw.split('#').next().unwrap_or("");
        let mut words = line.split_whitespace();
        let Some(keyword) = words.next() else {
            continue;
        };
        match keyword {
            "v" => {
                let numbers: Vec<&str> = words.collect();
                if !(3..=7).contains(&numbers.len()) {
                    return Err(at(format!(
                        "vertex {} has {} numbers, expected x y z",
                        mesh.points.len(),
                        numbers.len()
                    )));
                }
                let mut p = [0.0; 3];
                for (d, w) in numbers[..3].iter().enumerate() {
                    p[d] = w.parse().map_err(|_| {
                        at(format!(
                            "vertex {}: `{w}` is not a number",
                            mesh.points.len()
                        ))
                    })?;
                }
                mesh.points.push(p);
            }
            "f" => {
                let corners: Vec<&str> = words.collect();
                let t = mesh.triangles.len();
                if corners.len() != 3 {
                    return Err(at(format!(
                        "triangle {t} has {} corners; only triangles are read",
                        corners.len()
                    )));
                }
                let mut tri = [0usize; 3];
                for (c, word) in corners.iter().enumerate() {
                    tri[c] = vertex_index(word, mesh.points.len())
                        .map_err(|m| at(format!("triangle {t}, corner {c} (`{word}`): {m}")))?;
                }
                mesh.triangles.push(tri);
            }
            k if SKIPPED.contains(&k) => {}
            other => {
                return Err(at(format!(
                    "`{other}` statements are not read (only v and triangular f)"
                )))
            }
        }
    }
    Ok(mesh)
}

/// Why an `f` corner names no vertex (the reader's [`ReadError`] adds the
/// file, line, triangle and corner).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
enum CornerError {
    #[error("not a vertex index")]
    NotAnIndex,
    #[error("index 0 (OBJ indices start at 1)")]
    Zero,
    #[error("vertex {index} is not defined ({defined} vertices so far)")]
    Undefined { index: i64, defined: usize },
}

/// The 0-based vertex of an `f` corner: 1-based, or negative relative to
/// the `defined` vertices so far.
fn vertex_index(word: &str, defined: usize) -> Result<usize, CornerError> {
    let head = word.split('/').next().unwrap_or("");
    let i: i64 = head.parse().map_err(|_| CornerError::NotAnIndex)?;
    let n = defined as i64;
    let v = if i > 0 {
        i - 1
    } else if i < 0 {
        n + i
    } else {
        return Err(CornerError::Zero);
    };
    if v < 0 || v >= n {
        return Err(CornerError::Undefined { index: i, defined });
    }
    Ok(v as usize)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_vertices_faces_and_relative_indices_in_file_order() {
        let text = "# square\nv 0 0 0\nv 1 0 0\nv 1 1 0 1.0\nv 0 1 0\nvt 0 0\ng a\nf 1 2 3\nf 1/1 3//2 -1/1/1\n";
        let m = parse_obj(text.as_bytes(), "sq.obj").unwrap();
        assert_eq!(m.points.len(), 4);
        assert_eq!(m.points[2], [1.0, 1.0, 0.0]);
        assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3]]);
    }

    #[test]
    fn quads_zero_and_undefined_indices_are_errors_naming_the_line() {
        // each would be accepted if the corresponding check were removed
        let quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
        let e = parse_obj(quad.as_bytes(), "q.obj").unwrap_err();
        assert!(
            e.to_string().contains("line 5") && e.to_string().contains("4 corners"),
            "{e}"
        );
        let zero = "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 0 1 2\n";
        assert!(parse_obj(zero.as_bytes(), "z.obj")
            .unwrap_err()
            .to_string()
            .contains("index 0"));
        let ahead = "v 0 0 0\nv 1 0 0\nf 1 2 3\nv 1 1 0\n";
        assert!(parse_obj(ahead.as_bytes(), "a.obj")
            .unwrap_err()
            .to_string()
            .contains("not defined"));
    }
}

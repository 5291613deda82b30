//! VTK readers through vtkio: XML UnstructuredGrid (`.vtu`) and legacy
//! `.vtk` (`UNSTRUCTURED_GRID` or `POLYDATA`), triangles only.
//!
//! Lives here: [`parse_vtu`], [`parse_legacy`] and the conversion of
//! vtkio's data model into a [`MeshFile`]: points of any numeric type as
//! `f64`, every cell checked to be a triangle (its index and VTK type named
//! otherwise), point data (XML `DataArray`s, legacy `SCALARS`, `VECTORS`,
//! `NORMALS`, `TEXTURE_COORDINATES`, `FIELD` arrays) as named point fields.
//! Legacy binary files are read big-endian, as the VTK format specifies.

use std::panic::{catch_unwind, AssertUnwindSafe};

use vtkio::model::{Attribute, CellType, DataSet, IOBuffer, Piece, VertexNumbers};
use vtkio::Vtk;

use super::{MeshFile, PointField, ReadError};

/// Parses a `.vtu` file's bytes.
pub fn parse_vtu(bytes: &[u8], name: &str) -> Result<MeshFile, ReadError> {
    counts_fit(bytes, name, true)?;
    points_declared(bytes, name)?;
    let vtk = guarded(name, "XML", || {
        Vtk::parse_xml(std::io::BufReader::new(bytes))
    })?;
    let mesh = convert(vtk, name)?;
    // vtkio drops a point array whose size does not fit the points
    // silently; a declared field that did not arrive is an error
    for declared in declared_point_fields(bytes) {
        if mesh.point_field(&declared).is_none() {
            return Err(ReadError::new(
                name,
                format!(
                    "point field `{declared}` could not be read (its size or type does not fit {} points)",
                    mesh.points.len()
                ),
            ));
        }
    }
    Ok(mesh)
}

/// The counts a file declares are at most its size in bytes (every element
/// takes at least a byte): vtkio allocates what a header declares before
/// reading it, and an allocation failure aborts the process (found by
/// `tests/fuzz.rs`: `CELL_TYPES 2000805986721`). Legacy files: every
/// integer on a line that starts with a letter, but the title (`POINTS n`, `CELLS n m`,
/// `POINT_DATA n`, field-array lines, …); XML: `NumberOfPoints` and
/// `NumberOfCells`.
fn counts_fit(bytes: &[u8], name: &str, xml: bool) -> Result<(), ReadError> {
    let text = String::from_utf8_lossy(bytes);
    let limit = bytes.len() as u128;
    let too_big = |line: usize, count: &str| {
        ReadError::new(
            name,
            format!(
                "{}declared count {count} exceeds what a file of {} bytes can hold",
                if line > 0 {
                    format!("line {line}: ")
                } else {
                    String::new()
                },
                bytes.len()
            ),
        )
    };
    if !xml {
        // a keyword's counts may follow on the next lines (vtkio skips
        // whitespace and newlines there, and matches keywords in any case)
        const KEYWORDS: [&str; 13] = [
            "POINTS",
            "CELLS",
            "CELL_TYPES",
            "POLYGONS",
            "VERTICES",
            "LINES",
            "TRIANGLE_STRIPS",
            "POINT_DATA",
            "CELL_DATA",
            "LOOKUP_TABLE",
            "FIELD",
            "SCALARS",
            "COLOR_SCALARS",
        ];
        // substrings, not words: vtkio also reads `6CELL_TYPES7`
        let lower = text.to_ascii_lowercase();
        let b = lower.as_bytes();
        for key in KEYWORDS {
            for (at, _) in lower.match_indices(&key.to_ascii_lowercase()) {
                let mut i = at + key.len();
                for _ in 0..3 {
                    while i < b.len() && b[i].is_ascii_whitespace() {
                        i += 1;
                    }
                    let start = i;
                    while i < b.len() && b[i].is_ascii_digit() {
                        i += 1;
                    }
                    if start == i {
                        break;
                    }
                    let digits = &lower[start..i];
                    if digits.parse::<u128>().map_or(true, |v| v > limit) {
                        return Err(too_big(0, digits));
                    }
                }
            }
        }
    }
    for (k, line) in text.lines().enumerate() {
        if xml {
            for key in ["NumberOfPoints=\"", "NumberOfCells=\""] {
                for (at, _) in line.match_indices(key) {
                    let rest = &line[at + key.len()..];
                    let digits: String = rest.chars().take_while(|c| c.is_ascii_digit()).collect();
                    if digits
                        .parse::<u128>()
                        .map_or(!digits.is_empty(), |v| v > limit)
                    {
                        return Err(too_big(k + 1, &digits));
                    }
                }
            }
        } else if k != 1 // line 2 is the free-text title
            && line
                .trim_start()
                .starts_with(|c: char| c.is_ascii_alphabetic())
        {
            for w in line.split_whitespace() {
                if w.bytes().all(|b| b.is_ascii_digit())
                    && w.parse::<u128>().map_or(true, |v| v > limit)
                {
                    return Err(too_big(k + 1, w));
                }
            }
        }
    }
    Ok(())
}

/// Every `<Piece>` has a `<Points>` element (vtkio 0.6.3 unwraps it, and
/// panics without one: found by `tests/fuzz.rs`).
fn points_declared(bytes: &[u8], name: &str) -> Result<(), ReadError> {
    let text = String::from_utf8_lossy(bytes);
    for (k, piece) in text.split("<Piece").skip(1).enumerate() {
        let Some(end) = piece.find("</Piece") else {
            // a cut-off file: say so rather than name a missing element
            return Err(ReadError::new(
                name,
                format!("not a readable XML file: piece {k} is not closed (truncated?)"),
            ));
        };
        let piece = &piece[..end];
        if !piece.contains("<Points") {
            return Err(ReadError::new(
                name,
                format!("piece {k} has no <Points> element"),
            ));
        }
    }
    Ok(())
}

/// The `Name`s of the `DataArray`s inside `<PointData>` of a `.vtu` text.
fn declared_point_fields(bytes: &[u8]) -> Vec<String> {
    let text = String::from_utf8_lossy(bytes);
    let Some(start) = text.find("<PointData") else {
        return Vec::new();
    };
    let rest = &text[start..];
    let end = rest.find("</PointData>").unwrap_or(rest.len());
    rest[..end]
        .split("<DataArray")
        .skip(1)
        .filter_map(|tag| {
            let tag = &tag[..tag.find('>').unwrap_or(tag.len())];
            let at = tag.find("Name=\"")? + 6;
            let len = tag[at..].find('"')?;
            Some(tag[at..at + len].to_string())
        })
        .collect()
}

/// Parses a legacy `.vtk` file's bytes (ascii, or big-endian binary).
pub fn parse_legacy(bytes: &[u8], name: &str) -> Result<MeshFile, ReadError> {
    counts_fit(bytes, name, false)?;
    let vtk = guarded(name, "legacy VTK", || Vtk::parse_legacy_be(bytes))?;
    convert(vtk, name)
}

/// Runs a vtkio parser; its errors and any panic inside it become a
/// [`ReadError`] naming the file.
fn guarded(
    name: &str,
    what: &str,
    parse: impl FnOnce() -> Result<Vtk, vtkio::Error>,
) -> Result<Vtk, ReadError> {
    match catch_unwind(AssertUnwindSafe(parse)) {
        Ok(Ok(vtk)) => Ok(vtk),
        Ok(Err(e)) => Err(ReadError::new(
            name,
            format!("not a readable {what} file: {e}"),
        )),
        Err(_) => Err(ReadError::new(
            name,
            format!("not a readable {what} file (the vtkio parser failed on it)"),
        )),
    }
}

fn convert(vtk: Vtk, name: &str) -> Result<MeshFile, ReadError> {
    let err = |m: String| ReadError::new(name, m);
    match vtk.data {
        DataSet::UnstructuredGrid { pieces, .. } => {
            let p = single_piece(pieces, name)?;
            let points = points(p.points, name)?;
            let triangles = match p.cells.cell_verts {
                VertexNumbers::XML {
                    connectivity,
                    offsets,
                } => xml_cells(&connectivity, &offsets, name)?,
                VertexNumbers::Legacy {
                    num_cells,
                    vertices,
                } => legacy_cells(num_cells, &vertices, name, "cell")?,
            };
            if p.cells.types.len() != triangles.len() {
                return Err(err(format!(
                    "{} cell types for {} cells",
                    p.cells.types.len(),
                    triangles.len()
                )));
            }
            if let Some((c, t)) = p
                .cells
                .types
                .iter()
                .enumerate()
                .find(|(_, t)| **t != CellType::Triangle)
            {
                return Err(err(format!(
                    "cell {c} is a {t:?} (VTK type {}); only triangles (type 5) are read",
                    *t as u8
                )));
            }
            let point_fields = fields(p.data.point, points.len(), name)?;
            Ok(MeshFile {
                points,
                triangles,
                point_fields,
            })
        }
        DataSet::PolyData { pieces, .. } => {
            let p = single_piece(pieces, name)?;
            let points = points(p.points, name)?;
            for (what, cells) in [
                ("VERTICES", &p.verts),
                ("LINES", &p.lines),
                ("TRIANGLE_STRIPS", &p.strips),
            ] {
                if cells.as_ref().is_some_and(|c| c.num_cells() > 0) {
                    return Err(err(format!(
                        "the POLYDATA has {what}; only triangle POLYGONS are read"
                    )));
                }
            }
            let triangles = match p.polys {
                None => Vec::new(),
                Some(VertexNumbers::Legacy {
                    num_cells,
                    vertices,
                }) => legacy_cells(num_cells, &vertices, name, "polygon")?,
                Some(VertexNumbers::XML {
                    connectivity,
                    offsets,
                }) => xml_cells(&connectivity, &offsets, name)?,
            };
            let point_fields = fields(p.data.point, points.len(), name)?;
            Ok(MeshFile {
                points,
                triangles,
                point_fields,
            })
        }
        _ => Err(err(
            "not an unstructured grid or poly data; only triangle meshes are read".to_string(),
        )),
    }
}

fn single_piece<P>(pieces: Vec<Piece<P>>, name: &str) -> Result<P, ReadError> {
    let n = pieces.len();
    let mut it = pieces.into_iter();
    match (it.next(), n) {
        (Some(Piece::Inline(p)), 1) => Ok(*p),
        (Some(Piece::Loaded(_)) | Some(Piece::Source(..)), 1) => Err(ReadError::new(
            name,
            "the piece refers to another file; only inline data is read",
        )),
        _ => Err(ReadError::new(
            name,
            format!("{n} pieces; exactly one is read"),
        )),
    }
}

fn points(buffer: IOBuffer, name: &str) -> Result<Vec<[f64; 3]>, ReadError> {
    let values: Vec<f64> = buffer
        .cast_into::<f64>()
        .ok_or_else(|| ReadError::new(name, "points are not numbers"))?;
    if values.len() % 3 != 0 {
        return Err(ReadError::new(
            name,
            format!("{} point coordinates, not a multiple of 3", values.len()),
        ));
    }
    Ok(values.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect())
}

fn index(v: u64) -> usize {
    usize::try_from(v).unwrap_or(usize::MAX)
}

/// XML cells: `offsets[c]` is the end of cell `c` in `connectivity`.
fn xml_cells(
    connectivity: &[u64],
    offsets: &[u64],
    name: &str,
) -> Result<Vec<[usize; 3]>, ReadError> {
    let mut out = Vec::with_capacity(offsets.len());
    let mut begin = 0usize;
    for (c, &end) in offsets.iter().enumerate() {
        let end = index(end);
        if end < begin || end > connectivity.len() {
            return Err(ReadError::new(
                name,
                format!(
                    "cell {c}: offset {end} outside {begin} ..= {} (connectivity has {} entries)",
                    connectivity.len(),
                    connectivity.len()
                ),
            ));
        }
        let verts = &connectivity[begin..end];
        if verts.len() != 3 {
            return Err(ReadError::new(
                name,
                format!(
                    "cell {c} has {} points; only triangles are read",
                    verts.len()
                ),
            ));
        }
        out.push([index(verts[0]), index(verts[1]), index(verts[2])]);
        begin = end;
    }
    if begin != connectivity.len() {
        return Err(ReadError::new(
            name,
            format!(
                "connectivity has {} entries, the cells use {begin}",
                connectivity.len()
            ),
        ));
    }
    Ok(out)
}

/// Legacy cells: `n i_1 … i_n` per cell.
fn legacy_cells(
    num_cells: u32,
    vertices: &[u32],
    name: &str,
    what: &str,
) -> Result<Vec<[usize; 3]>, ReadError> {
    let mut out = Vec::new();
    let mut at = 0usize;
    for c in 0..num_cells as usize {
        let Some(&n) = vertices.get(at) else {
            return Err(ReadError::new(
                name,
                format!("{what} {c}: the cell list ends early ({num_cells} {what}s declared)"),
            ));
        };
        if n != 3 {
            return Err(ReadError::new(
                name,
                format!("{what} {c} has {n} points; only triangles are read"),
            ));
        }
        let Some(v) = vertices.get(at + 1..at + 4) else {
            return Err(ReadError::new(
                name,
                format!("{what} {c}: the cell list ends early"),
            ));
        };
        out.push([v[0] as usize, v[1] as usize, v[2] as usize]);
        at += 4;
    }
    if at != vertices.len() {
        return Err(ReadError::new(
            name,
            format!(
                "the cell list has {} numbers, {num_cells} triangles use {at}",
                vertices.len()
            ),
        ));
    }
    Ok(out)
}

fn fields(
    attrs: Vec<Attribute>,
    n_points: usize,
    name: &str,
) -> Result<Vec<PointField>, ReadError> {
    let mut out = Vec::new();
    let mut push = |field: String, components: usize, data: IOBuffer| -> Result<(), ReadError> {
        let values = data
            .cast_into::<f64>()
            .ok_or_else(|| ReadError::new(name, format!("point field `{field}` is not numeric")))?;
        // a field whose size does not fit is reported where it is used
        // (`check_indices` rejects it); keep it so the message can name it
        let _ = n_points;
        out.push(PointField {
            name: field,
            components,
            values,
        });
        Ok(())
    };
    for a in attrs {
        match a {
            Attribute::DataArray(d) => push(d.name, d.elem.num_comp() as usize, d.data)?,
            Attribute::Field { data_array, .. } => {
                for f in data_array {
                    push(f.name, f.elem as usize, f.data)?;
                }
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEAD: &str = "# vtk DataFile Version 2.0\ntitle 99999999999\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 3 double\n0 0 0\n1 0 0\n0 1 0\nCELLS 1 4\n3 0 1 2\n";

    #[test]
    fn a_legacy_count_larger_than_the_file_is_refused_before_vtkio_allocates_it() {
        // without `counts_fit` vtkio would try to allocate 2e12 cell types
        // and abort the process (the title's number is not a count)
        let ok = format!("{HEAD}CELL_TYPES 1\n5\n");
        assert_eq!(
            parse_legacy(ok.as_bytes(), "ok.vtk").unwrap().triangles,
            vec![[0, 1, 2]]
        );
        let bad = format!("{HEAD}cell_types\n2000805986721\n5\n");
        let e = parse_legacy(bad.as_bytes(), "bad.vtk").unwrap_err();
        assert!(
            e.to_string().contains("declared count 2000805986721"),
            "{e}"
        );
    }

    #[test]
    fn an_xml_piece_without_points_is_refused_before_vtkio_unwraps_it() {
        let xml = r#"<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt64"><UnstructuredGrid><Piece NumberOfPoints="0" NumberOfCells="0"></Piece></UnstructuredGrid></VTKFile>"#;
        let e = parse_vtu(xml.as_bytes(), "nopoints.vtu").unwrap_err();
        assert!(e.to_string().contains("piece 0 has no <Points>"), "{e}");
    }
}

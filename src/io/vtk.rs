//! VTK XML UnstructuredGrid (`.vtu`) output of a triangle mesh with fields.
//!
//! Lives here: [`VtuFields`] (named per-point and per-cell scalars and
//! 3-vectors), [`vtu_bytes`] (the file in memory, via vtkio 0.6.3) and
//! [`write_vtu`] (the same, written with [`write_atomic`]).
//!
//! Format: VTK XML file version 1.0, little endian, `UInt64` headers,
//! uncompressed base64 `binary` arrays (vtkio's XML default), `Float64`
//! points and fields, `UInt64` connectivity and offsets, one `VTK_TRIANGLE`
//! (type 5) cell per face in the face's stored vertex order. That order
//! carries no global orientation (a Möbius band has none); viewers that
//! shade by normal may show the seam. ParaView, VisIt and meshio read it.

use std::path::Path;

use vtkio::model::{
    Attribute, Attributes, ByteOrder, CellType, Cells, DataSet, IOBuffer, UnstructuredGridPiece,
    Version, VertexNumbers, Vtk,
};

use super::atomic::write_atomic;
use super::OutputError;

/// Values of one field: one scalar or one 3-vector per point (or cell).
#[derive(Debug, Clone, PartialEq)]
pub enum FieldData {
    Scalar(Vec<f64>),
    Vector(Vec<[f64; 3]>),
}

impl FieldData {
    fn len(&self) -> usize {
        match self {
            FieldData::Scalar(v) => v.len(),
            FieldData::Vector(v) => v.len(),
        }
    }
}

/// Named point-data and cell-data fields of a `.vtu` file, in the order
/// added.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct VtuFields {
    point: Vec<(String, FieldData)>,
    cell: Vec<(String, FieldData)>,
}

impl VtuFields {
    /// No fields.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a scalar per point (`values[v]` for vertex `v`).
    pub fn add_point_scalar(&mut self, name: impl Into<String>, values: Vec<f64>) -> &mut Self {
        self.point.push((name.into(), FieldData::Scalar(values)));
        self
    }

    /// Adds a 3-vector per point.
    pub fn add_point_vector(
        &mut self,
        name: impl Into<String>,
        values: Vec<[f64; 3]>,
    ) -> &mut Self {
        self.point.push((name.into(), FieldData::Vector(values)));
        self
    }

    /// Adds a scalar per cell (`values[f]` for face `f`).
    pub fn add_cell_scalar(&mut self, name: impl Into<String>, values: Vec<f64>) -> &mut Self {
        self.cell.push((name.into(), FieldData::Scalar(values)));
        self
    }

    /// Adds a 3-vector per cell.
    pub fn add_cell_vector(&mut self, name: impl Into<String>, values: Vec<[f64; 3]>) -> &mut Self {
        self.cell.push((name.into(), FieldData::Vector(values)));
        self
    }

    /// Point fields, `(name, values)`, in the order added.
    pub fn point_fields(&self) -> &[(String, FieldData)] {
        &self.point
    }
}

/// The `.vtu` file of a triangle mesh with fields, in memory.
///
/// # Arguments
/// * `points` — `n` positions `[x, y, z]`;
/// * `triangles` — vertex ids per face, each `< n`;
/// * `fields` — point fields with `n` entries, cell fields with one entry
///   per triangle; names unique within point data and within cell data.
///
/// # Errors
/// [`OutputError::FieldLength`], [`OutputError::DuplicateField`],
/// [`OutputError::VertexOutOfRange`] on inconsistent input;
/// [`OutputError::Vtk`] if vtkio fails.
pub fn vtu_bytes(
    points: &[[f64; 3]],
    triangles: &[[usize; 3]],
    fields: &VtuFields,
) -> Result<Vec<u8>, OutputError> {
    let n_points = points.len();
    for (cell, tri) in triangles.iter().enumerate() {
        if let Some(&vertex) = tri.iter().find(|&&v| v >= n_points) {
            return Err(OutputError::VertexOutOfRange {
                cell,
                vertex,
                n_points,
            });
        }
    }
    let point = attributes("point", &fields.point, n_points)?;
    let cell = attributes("cell", &fields.cell, triangles.len())?;

    let vtk = Vtk {
        version: Version::new((1, 0)),
        title: String::new(),
        byte_order: ByteOrder::LittleEndian,
        file_path: None,
        data: DataSet::inline(UnstructuredGridPiece {
            points: IOBuffer::F64(points.iter().flatten().copied().collect()),
            cells: Cells {
                cell_verts: VertexNumbers::XML {
                    connectivity: triangles.iter().flatten().map(|&v| v as u64).collect(),
                    offsets: (1..=triangles.len() as u64).map(|k| 3 * k).collect(),
                },
                types: vec![CellType::Triangle; triangles.len()],
            },
            data: Attributes { point, cell },
        }),
    };
    let mut bytes = Vec::new();
    vtk.write_xml(&mut bytes)
        .map_err(|e| OutputError::Vtk(e.to_string()))?;
    bytes.push(b'\n');
    Ok(bytes)
}

/// Writes a triangle mesh with fields to `path` as a `.vtu` file, atomically
/// (see [`vtu_bytes`] for the arguments and [`write_atomic`] for the write).
pub fn write_vtu(
    path: impl AsRef<Path>,
    points: &[[f64; 3]],
    triangles: &[[usize; 3]],
    fields: &VtuFields,
) -> Result<(), OutputError> {
    let path = path.as_ref();
    let bytes = vtu_bytes(points, triangles, fields)?;
    write_atomic(path, &bytes).map_err(|source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// vtkio attributes of one location, checked for length and unique names.
fn attributes(
    location: &'static str,
    fields: &[(String, FieldData)],
    expected: usize,
) -> Result<Vec<Attribute>, OutputError> {
    let mut out = Vec::with_capacity(fields.len());
    for (k, (name, data)) in fields.iter().enumerate() {
        if fields[..k].iter().any(|(n, _)| n == name) {
            return Err(OutputError::DuplicateField {
                location,
                name: name.clone(),
            });
        }
        if data.len() != expected {
            return Err(OutputError::FieldLength {
                location,
                name: name.clone(),
                got: data.len(),
                expected,
            });
        }
        out.push(match data {
            FieldData::Scalar(v) => Attribute::scalars(name.as_str(), 1).with_data(v.clone()),
            FieldData::Vector(v) => Attribute::vectors(name.as_str())
                .with_data(v.iter().flatten().copied().collect::<Vec<f64>>()),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::mobius;
    use vtkio::model::Piece;

    fn small_mesh() -> (Vec<[f64; 3]>, Vec<[usize; 3]>) {
        let points = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.1],
            [0.0, 1.0, -0.2],
            [1.0, 1.0, 0.3],
        ];
        (points, vec![[0, 1, 2], [2, 1, 3]])
    }

    /// Imports `path` and returns its single inline piece.
    fn read_back(path: &Path) -> UnstructuredGridPiece {
        let vtk = Vtk::import(path).expect("vtkio reads the file back");
        match vtk.data {
            DataSet::UnstructuredGrid { pieces, .. } => {
                assert_eq!(pieces.len(), 1);
                match pieces.into_iter().next().unwrap() {
                    Piece::Inline(p) => *p,
                    other => panic!("unexpected piece {other:?}"),
                }
            }
            other => panic!("unexpected data set {other:?}"),
        }
    }

    fn field<'a>(attrs: &'a [Attribute], name: &str) -> &'a IOBuffer {
        attrs
            .iter()
            .find_map(|a| match a {
                Attribute::DataArray(d) if d.name == name => Some(&d.data),
                _ => None,
            })
            .unwrap_or_else(|| panic!("no field {name}"))
    }

    #[test]
    fn writes_and_reads_back_points_cells_and_fields() {
        let (points, tris) = small_mesh();
        let mut fields = VtuFields::new();
        fields
            .add_point_scalar("H2", vec![0.5, -1.25, 1e-300, f64::NAN])
            .add_point_vector("normal", vec![[0.0, 0.0, 1.0]; 4])
            .add_cell_scalar("J", vec![1.0, 0.987_654_321_012_345_6]);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("small.vtu");
        write_vtu(&path, &points, &tris, &fields).unwrap();

        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.starts_with("<?xml") || text.starts_with("<VTKFile"));
        assert!(text.contains("type=\"UnstructuredGrid\""));

        let piece = read_back(&path);
        assert_eq!(
            piece.points,
            IOBuffer::F64(points.iter().flatten().copied().collect())
        );
        match &piece.cells.cell_verts {
            VertexNumbers::XML {
                connectivity,
                offsets,
            } => {
                assert_eq!(connectivity, &vec![0, 1, 2, 2, 1, 3]);
                assert_eq!(offsets, &vec![3, 6]);
            }
            other => panic!("unexpected cells {other:?}"),
        }
        assert_eq!(piece.cells.types, vec![CellType::Triangle; 2]);
        match field(&piece.data.point, "H2") {
            IOBuffer::F64(v) => {
                assert_eq!(&v[..3], &[0.5, -1.25, 1e-300]);
                assert!(v[3].is_nan());
            }
            other => panic!("H2 read back as {other:?}"),
        }
        assert_eq!(
            field(&piece.data.point, "normal"),
            &IOBuffer::F64([0.0, 0.0, 1.0].repeat(4))
        );
        assert_eq!(
            field(&piece.data.cell, "J"),
            &IOBuffer::F64(vec![1.0, 0.987_654_321_012_345_6])
        );
    }

    #[test]
    fn mobius_band_round_trips() {
        let mesh = mobius(4, 30, 0.1).unwrap();
        let x = mesh.flat_positions();
        let ids: Vec<f64> = (0..mesh.n_vertices()).map(|v| v as f64).collect();
        let mut fields = VtuFields::new();
        fields.add_point_scalar("id", ids.clone());
        let bytes = vtu_bytes(&x, mesh.mesh.faces(), &fields).unwrap();
        let vtk = Vtk::parse_xml(std::io::BufReader::new(&bytes[..])).unwrap();
        let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
            panic!("not an unstructured grid")
        };
        let Piece::Inline(p) = &pieces[0] else {
            panic!("not inline")
        };
        let VertexNumbers::XML { connectivity, .. } = &p.cells.cell_verts else {
            panic!("not XML cells")
        };
        let expect: Vec<u64> = mesh
            .mesh
            .faces()
            .iter()
            .flatten()
            .map(|&v| v as u64)
            .collect();
        assert_eq!(connectivity, &expect);
        assert_eq!(field(&p.data.point, "id"), &IOBuffer::F64(ids));
    }

    #[test]
    fn inconsistent_input_is_rejected_and_nothing_written() {
        let (points, tris) = small_mesh();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.vtu");
        let mut short = VtuFields::new();
        short.add_point_scalar("a", vec![1.0; 3]);
        assert!(matches!(
            write_vtu(&path, &points, &tris, &short),
            Err(OutputError::FieldLength {
                location: "point",
                got: 3,
                expected: 4,
                ..
            })
        ));
        let mut dup = VtuFields::new();
        dup.add_cell_scalar("a", vec![1.0; 2])
            .add_cell_vector("a", vec![[0.0; 3]; 2]);
        assert!(matches!(
            write_vtu(&path, &points, &tris, &dup),
            Err(OutputError::DuplicateField {
                location: "cell",
                ..
            })
        ));
        assert!(matches!(
            write_vtu(&path, &points, &[[0, 1, 4]], &VtuFields::new()),
            Err(OutputError::VertexOutOfRange {
                cell: 0,
                vertex: 4,
                ..
            })
        ));
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}

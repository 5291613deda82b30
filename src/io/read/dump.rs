//! Positions from a LAMMPS `custom` dump (`dump … custom … id x y z`):
//! the reader LAMMPS's minimised bands come back through (`start.shape =
//! file` with a `.dump`).
//!
//! Lives here: [`read_dump`] and [`DumpError`], each variant naming the
//! atom line or column that is wrong (the caller adds the file's name).

/// Why a dump's positions could not be read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum DumpError {
    /// No `ITEM: ATOMS` header at all.
    #[error("no `ITEM: ATOMS` section")]
    NoAtoms,
    /// The last `ITEM: ATOMS` header lacks one of `id x y z`.
    #[error("the dump has no `{column}` column")]
    NoColumn { column: &'static str },
    /// A number that is missing or does not parse (1-based line within
    /// the section, 1-based column).
    #[error("atom line {line}: bad or missing column {column}")]
    BadField { line: usize, column: usize },
    /// An atom id that is no integer (`1.9` is not atom 1).
    #[error("atom line {line}: id `{text}` is not an integer")]
    BadId { line: usize, text: String },
    /// An atom id outside `1..=atoms`.
    #[error("atom line {line}: id {id} outside 1..={atoms}")]
    IdOutOfRange {
        line: usize,
        id: usize,
        atoms: usize,
    },
    /// Not every atom of the mesh got a finite position (`found`: how many
    /// lines were read).
    #[error("the dump has {found} atoms with positions, the mesh {atoms}")]
    AtomCount { found: usize, atoms: usize },
}

/// Positions from a LAMMPS `custom` dump with columns `id x y z` (the
/// last snapshot), ordered by id; `n` atoms expected.
pub fn read_dump(text: &str, n: usize) -> Result<Vec<[f64; 3]>, DumpError> {
    let start = text.rfind("ITEM: ATOMS").ok_or(DumpError::NoAtoms)?;
    let mut lines = text[start..].lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split_whitespace().collect();
    let col = |name: &'static str| {
        header[2..]
            .iter()
            .position(|h| *h == name)
            .ok_or(DumpError::NoColumn { column: name })
    };
    let (ci, cx, cy, cz) = (col("id")?, col("x")?, col("y")?, col("z")?);
    let mut positions = vec![[f64::NAN; 3]; n];
    let mut seen = 0;
    for (k, line) in lines
        .enumerate()
        .take_while(|(_, l)| !l.starts_with("ITEM:"))
    {
        let w: Vec<&str> = line.split_whitespace().collect();
        let field = |c: usize| -> Result<f64, DumpError> {
            w.get(c)
                .and_then(|s| s.parse().ok())
                .ok_or(DumpError::BadField {
                    line: k + 1,
                    column: c + 1,
                })
        };
        let text = w.get(ci).copied().unwrap_or("");
        let id: usize = text.parse().map_err(|_| match text.parse::<f64>() {
            Ok(_) => DumpError::BadId {
                line: k + 1,
                text: text.to_string(),
            },
            Err(_) => DumpError::BadField {
                line: k + 1,
                column: ci + 1,
            },
        })?;
        if id == 0 || id > n {
            return Err(DumpError::IdOutOfRange {
                line: k + 1,
                id,
                atoms: n,
            });
        }
        positions[id - 1] = [field(cx)?, field(cy)?, field(cz)?];
        seen += 1;
    }
    if seen != n || positions.iter().any(|p| p.iter().any(|v| !v.is_finite())) {
        return Err(DumpError::AtomCount {
            found: seen,
            atoms: n,
        });
    }
    Ok(positions)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_last_snapshot_is_read_in_id_order() {
        let dump = "ITEM: TIMESTEP\n0\nITEM: ATOMS id x y z\n2 1 2 3\n1 4 5 6\n";
        assert_eq!(
            read_dump(dump, 2).unwrap(),
            vec![[4.0, 5.0, 6.0], [1.0, 2.0, 3.0]]
        );
        // a missing atom, an id out of range and a bad number are errors
        assert!(read_dump(dump, 3).is_err());
        assert!(read_dump("ITEM: ATOMS id x y z\n3 1 2 3\n", 2).is_err());
        assert!(read_dump("ITEM: ATOMS id x y z\n1 1 nan 3\n", 1).is_err());
        // a non-integer id is no atom (it was read as atom 1); a negative
        // one neither; an id that is no number is a bad field
        assert_eq!(
            read_dump("ITEM: ATOMS id x y z\n1.9 1 2 3\n", 1),
            Err(DumpError::BadId {
                line: 1,
                text: "1.9".into()
            })
        );
        assert!(matches!(
            read_dump("ITEM: ATOMS id x y z\n-1 1 2 3\n", 1),
            Err(DumpError::BadId { .. })
        ));
        assert_eq!(
            read_dump("ITEM: ATOMS id x y z\nx 1 2 3\n", 1),
            Err(DumpError::BadField { line: 1, column: 1 })
        );
    }
}

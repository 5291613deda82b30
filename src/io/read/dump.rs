//! Positions from a LAMMPS `custom` dump (`dump … custom … id x y z`):
//! the reader LAMMPS's minimised bands come back through (`start.shape =
//! file` with a `.dump`).

/// Positions from a LAMMPS `custom` dump with columns `id x y z` (the
/// last snapshot), ordered by id; `n` atoms expected.
pub fn read_dump(text: &str, n: usize) -> Result<Vec<[f64; 3]>, String> {
    let start = text
        .rfind("ITEM: ATOMS")
        .ok_or("no `ITEM: ATOMS` section")?;
    let mut lines = text[start..].lines();
    let header: Vec<&str> = lines.next().unwrap_or("").split_whitespace().collect();
    let col = |name: &str| {
        header[2..]
            .iter()
            .position(|h| *h == name)
            .ok_or(format!("the dump has no `{name}` column"))
    };
    let (ci, cx, cy, cz) = (col("id")?, col("x")?, col("y")?, col("z")?);
    let mut positions = vec![[f64::NAN; 3]; n];
    let mut seen = 0;
    for (k, line) in lines
        .enumerate()
        .take_while(|(_, l)| !l.starts_with("ITEM:"))
    {
        let w: Vec<&str> = line.split_whitespace().collect();
        let field = |c: usize| -> Result<f64, String> {
            w.get(c).and_then(|s| s.parse().ok()).ok_or(format!(
                "atom line {}: bad or missing column {}",
                k + 1,
                c + 1
            ))
        };
        let id = field(ci)? as usize;
        if id == 0 || id > n {
            return Err(format!("atom line {}: id {id} outside 1..={n}", k + 1));
        }
        positions[id - 1] = [field(cx)?, field(cy)?, field(cz)?];
        seen += 1;
    }
    if seen != n || positions.iter().any(|p| p.iter().any(|v| !v.is_finite())) {
        return Err(format!(
            "the dump has {seen} atoms with positions, the mesh {n}"
        ));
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
    }
}

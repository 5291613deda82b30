//! Matrix Market text for a symmetric sparse matrix and a vector (issue 13,
//! item 3: the Hessian and gradient of a state, for SciPy, MATLAB, Julia).
//!
//! Lives here: [`symmetric_matrix_market`] (`coordinate real symmetric`,
//! the lower triangle `i ≥ j` as the format's specification asks, 1-based)
//! and [`vector_matrix_market`] (`array real general`, `n × 1`). Values
//! are written with 17 significant digits, so they read back bit for bit.
//! Files go through [`super::write_atomic`] like every output.
//!
//! latcon writes the text itself rather than through `sprs::io`: the
//! writer must be atomic (sprs writes the destination in place), and the
//! test reads the file back with sprs's independent reader, which is a
//! stronger check than writing and reading with one library.

use std::fmt::Write as _;

use crate::energy::SymmetricCsc;

/// `h` as a symmetric coordinate Matrix Market file; `comment` lines are
/// prefixed with `%`.
pub fn symmetric_matrix_market(h: &SymmetricCsc, comment: &str) -> String {
    let mut entries = Vec::new();
    for c in 0..h.n {
        for p in h.col_ptr[c]..h.col_ptr[c + 1] {
            let r = h.row(p);
            if r >= c {
                entries.push((r, c, h.values[p]));
            }
        }
    }
    let mut s = String::from("%%MatrixMarket matrix coordinate real symmetric\n");
    for line in comment.lines() {
        let _ = writeln!(s, "% {line}");
    }
    let _ = writeln!(s, "{} {} {}", h.n, h.n, entries.len());
    for (r, c, v) in entries {
        let _ = writeln!(s, "{} {} {:.16e}", r + 1, c + 1, v);
    }
    s
}

/// `v` as an `n × 1` dense Matrix Market array.
pub fn vector_matrix_market(v: &[f64], comment: &str) -> String {
    let mut s = String::from("%%MatrixMarket matrix array real general\n");
    for line in comment.lines() {
        let _ = writeln!(s, "% {line}");
    }
    let _ = writeln!(s, "{} 1", v.len());
    for x in v {
        let _ = writeln!(s, "{x:.16e}");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lower_triangle_one_based_and_exact_digits() {
        // [[2, -1/3], [-1/3, 1e-300]]
        let h = SymmetricCsc {
            n: 2,
            col_ptr: vec![0, 2, 4].into(),
            row_idx: vec![0, 1, 0, 1].into(),
            values: vec![2.0, -1.0 / 3.0, -1.0 / 3.0, 1e-300],
            diag: vec![0, 3].into(),
        };
        let text = symmetric_matrix_market(&h, "a\nb");
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "%%MatrixMarket matrix coordinate real symmetric");
        assert_eq!(&lines[1..3], ["% a", "% b"]);
        assert_eq!(lines[3], "2 2 3");
        let entries: Vec<(usize, usize, f64)> = lines[4..]
            .iter()
            .map(|l| {
                let w: Vec<&str> = l.split_whitespace().collect();
                (
                    w[0].parse().unwrap(),
                    w[1].parse().unwrap(),
                    w[2].parse().unwrap(),
                )
            })
            .collect();
        assert_eq!(
            entries,
            vec![(1, 1, 2.0), (2, 1, -1.0 / 3.0), (2, 2, 1e-300)]
        );
        let v = vector_matrix_market(&[0.1, -3.0], "");
        assert_eq!(v, "%%MatrixMarket matrix array real general\n2 1\n1.0000000000000001e-1\n-3.0000000000000000e0\n");
    }
}

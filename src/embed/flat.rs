//! The flat embedding `X(x, y) = (x, y, 0)`.
//!
//! Lives here: [`Flat`], the identity lift of the reference plane (same as
//! `LatticeMesh::flat_positions`, as an [`Embedding`]).

use super::Embedding;

/// Flat embedding: `X(x, y) = (x, y, 0)`, `J = [e_x, e_y]`. Isometric.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Flat;

impl Embedding for Flat {
    fn map(&self, p: [f64; 2]) -> [f64; 3] {
        [p[0], p[1], 0.0]
    }

    fn jacobian(&self, _p: [f64; 2]) -> [[f64; 2]; 3] {
        [[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::embed::embed;
    use crate::mesh::mobius;

    #[test]
    fn flat_matches_flat_positions() {
        let lm = mobius(4, 11, 0.7).unwrap();
        assert_eq!(embed(&lm, &Flat), lm.flat_positions());
        assert_eq!(
            Flat.jacobian([0.3, -2.0]),
            [[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]
        );
    }
}

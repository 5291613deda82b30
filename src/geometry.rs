//! Triangle geometry shared by every crate.
//!
//! Lives here: the unsigned area of a flat (reference) triangle,
//! [`triangle_area_2d`], and of a triangle in space, [`triangle_area_3d`].
//! (The continuum kernels' area from squared edge lengths, generic over
//! dual numbers, is `latcon_fem::geometry::triangle_area`.)

/// Unsigned area of a flat triangle, `½ |(b − a) × (c − a)|`.
pub fn triangle_area_2d(t: &[[f64; 2]; 3]) -> f64 {
    let (a, b, c) = (t[0], t[1], t[2]);
    0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])).abs()
}

/// Unsigned area of a triangle in space, `½ |(b − a) × (c − a)|`.
pub fn triangle_area_3d(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> f64 {
    let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
    let w = [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ];
    0.5 * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn areas_of_a_right_triangle_flat_and_in_space() {
        let flat = [[1.0, 1.0], [4.0, 1.0], [1.0, 5.0]];
        assert_eq!(triangle_area_2d(&flat), 6.0);
        // orientation-free: reversed order, same area
        assert_eq!(triangle_area_2d(&[flat[2], flat[1], flat[0]]), 6.0);
        // the same triangle laid into the plane x = 2
        let lift = |p: [f64; 2]| [2.0, p[0], p[1]];
        assert_eq!(
            triangle_area_3d(lift(flat[0]), lift(flat[1]), lift(flat[2])),
            6.0
        );
    }
}

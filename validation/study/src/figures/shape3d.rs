//! The 3-D pictures of the bands (issue 13 item 6): a band's final shape
//! in its principal-axes frame (largest extent along x, the mean plane's
//! normal along z), seen oblique from above and from the side, coloured by
//! a per-vertex field on the same log colour scale as its flattened-strip
//! heatmap (five decades below the maximum). The drawing is
//! [`latcon_report::charts::shape_view`].

use latcon::mesh::LatticeMesh;

use super::super::cases::to_principal_frame;
use super::log_floor;
use latcon_report::charts::{Scale, ShapeView};

/// `values` (one per vertex) on the shape `points` of `mesh`.
pub fn band_view(
    mesh: &LatticeMesh,
    points: &[[f64; 3]],
    values: &[f64],
    title: String,
    label: &str,
) -> ShapeView {
    let (floor, max) = log_floor(values);
    let vals = values
        .iter()
        .map(|&v| if v.is_finite() { v.max(floor) } else { v })
        .collect();
    let mut c = ShapeView::new(
        title,
        label,
        to_principal_frame(points),
        mesh.mesh.faces().to_vec(),
        vals,
    );
    c.color_scale = Scale::Log;
    c.value_range = (max > 0.0).then_some([floor, max]);
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bent_strip_is_one_face_per_triangle_with_the_strip_fields_range() {
        let m = 4;
        let size = latcon::mesh::StripSize::from_aspect_ratio(6.0, m, 1.0).unwrap();
        let mesh = latcon::mesh::strip(m, size.per_row, size.spacing).unwrap();
        let r = 2.0;
        let points: Vec<[f64; 3]> = mesh
            .reference
            .iter()
            .map(|p| [r * (p[0] / r).sin(), p[1], r * (1.0 - (p[0] / r).cos())])
            .collect();
        let x: Vec<f64> = points.iter().flatten().copied().collect();
        let f = super::super::vertex_fields(&mesh, &x).unwrap();
        let c = band_view(&mesh, &points, &f.h2, "H²".into(), "H²");
        assert_eq!(c.triangles.len(), mesh.mesh.n_faces());
        assert_eq!(c.points.len(), mesh.n_vertices());
        let flat = super::super::strip_field(&mesh, &f.h2, "H²".into(), "H²");
        assert_eq!(Some(c.colour_range()), flat.value_range);
        assert!(c.warnings().is_empty(), "{:?}", c.warnings());
    }
}

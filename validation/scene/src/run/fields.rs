//! Per-vertex fields written to the `.vtu` of a run.

use latcon::energy::EnergyPart;
use latcon::io::VtuFields;
use latcon::measure::principal::principal_directions;
use latcon::measure::strain::{
    edge_strains, face_area_ratios, face_area_strains, reference_face_areas, term_vertex_density,
    vertex_edge_strain, vertex_face_average, vertex_reference_areas,
};
use latcon::mesh::LatticeMesh;

use super::model::SceneModel;

/// Point data: reference coordinates, displacement from the flat
/// reference, energy densities of every term, edge strain and its square,
/// area strain `ε = (J − 1)/2` (face average) and `ε²`, and the DDG
/// curvatures `H²`, `K`, `|K|`, `κ1`, `κ2` (fem's vertex discretisation,
/// whichever model produced the shape), and the principal directions as
/// line fields (`bending_direction`, largest `|κ|`; `ruling_direction`,
/// smallest: a developable surface's rulings) with their `|κ|`
/// (`latcon::measure::principal`, orientation-free).
pub fn point_fields(mesh: &LatticeMesh, model: &SceneModel, x: &[f64]) -> VtuFields {
    let points: Vec<[f64; 3]> = x.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
    let mut f = VtuFields::new();
    let reference: Vec<[f64; 3]> = mesh.reference_positions();
    let displacement: Vec<[f64; 3]> = points
        .iter()
        .zip(&reference)
        .map(|(p, r)| [p[0] - r[0], p[1] - r[1], p[2] - r[2]])
        .collect();
    f.add_point_vector("reference", reference);
    f.add_point_vector("displacement", displacement);
    let ref_face_areas = reference_face_areas(&mesh.rest.face_reference);
    let vertex_areas = vertex_reference_areas(&mesh.mesh, &ref_face_areas);
    if let Some(c) = &model.continuum {
        // continuum: vertex stencils to their centre, faces a third per corner
        for (name, field) in c.vertex_energy_densities(x) {
            f.add_point_scalar(format!("{}_energy_density", name.replace('-', "_")), field);
        }
    } else {
        let energy = model.energy();
        // one field per part of the energy, by each term's role: terms of
        // one part (e.g. angular springs split by weight) add up
        let mut fields: Vec<(&str, Vec<f64>)> = Vec::new();
        for (t, wt) in energy.terms().iter().enumerate() {
            let name = match wt.term.role().part() {
                EnergyPart::Stretching => "stretching_energy_density",
                EnergyPart::Bending => "bending_energy_density",
            };
            let share = wt.term.vertex_share();
            let density = term_vertex_density(energy, t, x, share, &vertex_areas);
            match fields.iter_mut().find(|(n, _)| *n == name) {
                Some((_, acc)) => acc.iter_mut().zip(&density).for_each(|(a, d)| *a += d),
                None => fields.push((name, density)),
            }
        }
        for (name, field) in fields {
            f.add_point_scalar(name, field);
        }
    }
    let strains = edge_strains(&mesh.mesh, &mesh.rest.edge_lengths, &points);
    let vs = vertex_edge_strain(&mesh.mesh, &strains);
    f.add_point_scalar("strain", vs.mean);
    f.add_point_scalar("strain_squared", vs.mean_square);
    let j = face_area_ratios(&mesh.mesh, &mesh.rest.face_reference, &points);
    let eps = face_area_strains(&j);
    let eps2: Vec<f64> = eps.iter().map(|e| e * e).collect();
    f.add_point_scalar(
        "area_strain",
        vertex_face_average(&mesh.mesh, &ref_face_areas, &eps),
    );
    // ε² = (J − 1)²/4, rest-area-weighted over incident faces (paper Fig. 5c)
    f.add_point_scalar(
        "epsilon2",
        vertex_face_average(&mesh.mesh, &ref_face_areas, &eps2),
    );
    // DDG curvatures of the shape (either model): H², K, |K|, principal curvatures
    let boundary = model
        .continuum_record()
        .map(|r| r.gaussian_boundary)
        .unwrap_or_default();
    if let Ok(c) = latcon_fem::fields::vertex_curvatures(&mesh.mesh, x, boundary) {
        f.add_point_scalar("H2", c.mean_squared());
        f.add_point_scalar("abs_K", c.gaussian.iter().map(|k| k.abs()).collect());
        f.add_point_scalar("K", c.gaussian);
        f.add_point_scalar("kappa1", c.principal.iter().map(|p| p[0]).collect());
        f.add_point_scalar("kappa2", c.principal.iter().map(|p| p[1]).collect());
    }
    let directions = principal_directions(&mesh.mesh, &points);
    f.add_point_vector("bending_direction", directions.bending);
    f.add_point_vector("ruling_direction", directions.ruling);
    f.add_point_scalar("bending_curvature", directions.bending_curvature);
    f.add_point_scalar("ruling_curvature", directions.ruling_curvature);
    f
}

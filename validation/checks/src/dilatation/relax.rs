//! The relaxed variant: boundary vertices prescribed at the dilated
//! positions, interior vertices minimised in plane from a seeded
//! perturbation.

use latcon::mesh::LatticeMesh;
use latcon::minimise::{
    minimise_observed, FnObserver, Method, MinimiseOptions, Objective, StopCriteria,
};
use latcon_lattice::{LatticeModel, LatticeTerms};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{dilated, DilatationParams, RelaxedCase};
use crate::fixed_dofs::FixedDofs;
use latcon_scene::mutant::MinimiserObserver;

#[allow(clippy::too_many_arguments)]
pub(super) fn relax(
    p: &DilatationParams,
    model: &LatticeModel,
    mesh: &LatticeMesh,
    shape: &str,
    n: usize,
    e: f64,
    interior: &[usize],
    in_plane: bool,
) -> RelaxedCase {
    let energy = model.energy(mesh, LatticeTerms::SpringsOnly);
    let uniform = dilated(mesh, e);
    let mut fixed = vec![true; uniform.len()];
    for &v in interior {
        fixed[3 * v] = false;
        fixed[3 * v + 1] = false;
        fixed[3 * v + 2] = in_plane;
    }
    let obj = FixedDofs::new(&energy, uniform.clone(), &fixed);
    let mut rng = ChaCha8Rng::seed_from_u64(7 + n as u64);
    let x_uniform = obj.reduce(&uniform);
    let x0: Vec<f64> = x_uniform
        .iter()
        .map(|v| v + 0.01 * p.spacing * rng.gen_range(-1.0..1.0))
        .collect();
    let displacement = |x: &[f64]| {
        x.iter()
            .zip(&x_uniform)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
            / p.spacing
    };
    let start_displacement = displacement(&x0);
    let mut options = MinimiseOptions {
        method: Method::Newton,
        stop: StopCriteria {
            gradient_tolerance: p.gradient_tolerance,
            energy_tolerance: 0.0,
            max_iterations: 200,
        },
        ..MinimiseOptions::default()
    };
    latcon_scene::mutant::perturb_options(p.mutant, &mut options);
    let r = minimise_observed(
        &obj,
        x0,
        &options,
        &mut MinimiserObserver::new(p.mutant, &mut FnObserver(&mut |_| {})),
    );
    let e_uniform = obj.value(&x_uniform);
    RelaxedCase {
        shape: shape.into(),
        in_plane,
        side: n,
        strain: e,
        interior_vertices: interior.len(),
        max_displacement: displacement(&r.x),
        start_displacement,
        energy_excess: r.energy / e_uniform - 1.0,
        stop: r.stop.as_str().into(),
        iterations: r.iterations,
        gradient_norm: r.gradient_norm,
        wall_time: r.wall_time,
    }
}

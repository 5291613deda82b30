//! Temporary: homotopy parameter scan (not committed).
use latcon::embed::{embed, flatten, SadowskyBand, DEFAULT_RHO};
use latcon::energy::Energy;
use latcon::mesh::{mobius, StripSize};
use latcon::minimise::{
    minimise, HomotopyParams, Method, MinimiseOptions, NewtonParams, StopCriteria,
};
use latcon_fem::{ContinuumModel, ContinuumSpec, ModuliSet, StretchingLaw};
use latcon_lattice::{LatticeModel, LatticeTerms};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let model = args[1].clone();
    let k: f64 = args[2].parse().unwrap();
    let size = StripSize::from_aspect_ratio(4.0 * std::f64::consts::PI, 16, 1.0).unwrap();
    let mesh = mobius(16, size.per_row, size.spacing).unwrap();
    let band = SadowskyBand::for_mesh(&mesh, DEFAULT_RHO).unwrap();
    let x0 = flatten(&embed(&mesh, &band));
    let lattice = LatticeModel::from_stretchability(k);
    let energy: Energy = if model == "lattice" {
        lattice.energy(&mesh, LatticeTerms::All)
    } else {
        ContinuumModel::build(
            &mesh,
            &ContinuumSpec::new(
                ModuliSet::LatticeExact,
                lattice.spring_stiffness,
                lattice.bending_stiffness,
            )
            .with_stretching(Some(StretchingLaw::StVenantKirchhoff)),
        )
        .unwrap()
        .into_energy()
    };
    for spec in &args[3..] {
        let v: Vec<f64> = spec.split(',').map(|s| s.parse().unwrap()).collect();
        let hp = HomotopyParams {
            start_ratio: v[0],
            factor: v[1],
            stage_tolerance: v[2],
            max_stage_iterations: v[3] as usize,
        };
        let mut newton = NewtonParams {
            homotopy_params: hp,
            ..Default::default()
        };
        if v.len() > 4 {
            newton.shift_decrease = v[4];
        }
        if v.len() > 5 {
            newton.corrector = v[5] != 0.0;
        }
        let o = MinimiseOptions {
            method: Method::Newton,
            stop: StopCriteria {
                gradient_tolerance: 1e-10,
                energy_tolerance: 0.0,
                max_iterations: 2000,
            },
            newton,
            ..Default::default()
        };
        let r = minimise(&energy, x0.clone(), &o, &mut |_| {});
        println!(
            "{model} k={k:e} {spec}: {} its {} fact {:.2}s E={:.15e} stages {}",
            r.iterations,
            r.factorisations,
            r.wall_time,
            r.energy,
            r.homotopy.len()
        );
    }
}

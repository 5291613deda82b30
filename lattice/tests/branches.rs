//! Continuation in ln k on the lattice Möbius band (issue 12 item 5):
//! [`SoftScaled`] turns the energy built at one `k` into the family
//! `E_s + (k/k₀) E_b`, and every point the driver returns must be an
//! equilibrium of the energy built *afresh* at its own `k` — an
//! independent check of the family, the corrector and the parameter map.

use latcon::embed::{embed, flatten, SadowskyBand, DEFAULT_RHO};
use latcon::mesh::{mobius, LatticeMesh, StripSize};
use latcon::minimise::{
    continue_branch, minimise, Branch, ContinuationError, ContinuationOptions, Method,
    MinimiseOptions, Objective, SoftScaled, StopCriteria,
};
use latcon_lattice::{LatticeModel, LatticeTerms};

/// The Newton equilibrium of the band `(a, m)` at `k`.
fn equilibrium(a: f64, m: usize, k: f64) -> (LatticeMesh, Vec<f64>) {
    let size = StripSize::from_aspect_ratio(a, m, 1.0).unwrap();
    let mesh = mobius(m, size.per_row, size.spacing).unwrap();
    let start = SadowskyBand::for_mesh(&mesh, DEFAULT_RHO).unwrap();
    let x0 = flatten(&embed(&mesh, &start));
    let energy = LatticeModel::from_stretchability(k).energy(&mesh, LatticeTerms::All);
    let options = MinimiseOptions {
        method: Method::Newton,
        stop: StopCriteria {
            gradient_tolerance: 1e-10,
            energy_tolerance: 0.0,
            max_iterations: 2000,
        },
        ..Default::default()
    };
    let r = minimise(&energy, x0, &options, &mut |_| {});
    assert!(r.stop.converged(), "{:?}", r.stop);
    (mesh, r.x)
}

/// Continues from `k0` to `k1` with the family built at `k0` and
/// parameter origin `p0` (`ln k0` is right).
fn branch(
    mesh: &LatticeMesh,
    x: &[f64],
    k0: f64,
    k1: f64,
    p0: f64,
) -> Result<Branch, ContinuationError> {
    let energy = LatticeModel::from_stretchability(k0).energy(mesh, LatticeTerms::All);
    let family = SoftScaled {
        objective: &energy,
        p0,
    };
    let options = ContinuationOptions {
        p_end: k1.ln(),
        step: 0.25,
        max_step: 0.5,
        gradient_tolerance: 1e-9,
        eigenvalues: 3,
        ..Default::default()
    };
    continue_branch(&family, x, k0.ln(), &options)
}

/// Largest `|∇E|` over the points, each with the energy built at its own k.
fn worst_fresh_gradient(mesh: &LatticeMesh, b: &Branch) -> f64 {
    b.points
        .iter()
        .map(|q| {
            let e = LatticeModel::from_stretchability(q.parameter.exp())
                .energy(mesh, LatticeTerms::All);
            let mut g = vec![0.0; q.x.len()];
            e.value_gradient(&q.x, &mut g);
            let rigid = e.zero_modes(&q.x);
            for z in &rigid {
                let c: f64 = z.iter().zip(&g).map(|(a, b)| a * b).sum();
                g.iter_mut().zip(z).for_each(|(gi, zi)| *gi -= c * zi);
            }
            g.iter().map(|v| v * v).sum::<f64>().sqrt()
        })
        .fold(0.0, f64::max)
}

/// What any branch of equilibria in k must satisfy: it reached its end,
/// every point is an equilibrium of the energy built at its own k
/// (`|∇E| ≤ 1e-8`), and E rises with k (envelope theorem: dE/d ln k = E_b
/// > 0).
fn assert_a_branch_of_equilibria(mesh: &LatticeMesh, b: &Branch) {
    assert_eq!(b.stop, latcon::minimise::BranchStop::ReachedEnd);
    let worst = worst_fresh_gradient(mesh, b);
    assert!(worst <= 1e-8, "worst |∇E| at its own k: {worst:e}");
    for w in b.points.windows(2) {
        assert!(
            w[1].energy > w[0].energy,
            "{} → {}",
            w[0].energy,
            w[1].energy
        );
    }
}

/// Mutant: the family's parameter origin off by `ln 2` (the branch is
/// that of `k/2`): its points are not equilibria at their own k.
#[test]
fn every_point_is_an_equilibrium_at_its_own_k() {
    let (k0, k1) = (1e-2, 1e-1);
    let (mesh, x) = equilibrium(2.0 * std::f64::consts::PI, 4, k0);
    let b = branch(&mesh, &x, k0, k1, k0.ln()).unwrap();
    assert!(b.points.len() >= 4, "{}", b.points.len());
    assert_a_branch_of_equilibria(&mesh, &b);
    // a minimum throughout (a = 2π, m = 4 does not collapse below k = 0.1)
    assert!(b.points.iter().all(|q| q.morse_index == Some(0)));
    assert!(b.events.is_empty(), "{:?}", b.events);
    // the mutant either cannot start (x is no equilibrium of its family at
    // k₀, measured: its corrector stalls at |∇E| ≈ 2e-7) or its points fail
    match branch(&mesh, &x, k0, k1, k0.ln() + 2f64.ln()) {
        Err(ContinuationError::StartNotConverged { .. }) => {}
        Err(e) => panic!("{e}"),
        Ok(wrong) => {
            let worst = worst_fresh_gradient(&mesh, &wrong);
            assert!(worst > 1e-6, "the mutant's worst |∇E| {worst:e}");
        }
    }
}

/// The manual's measurement of the band a = π, m = 8 from its Newton
/// equilibrium at k = 0.1 to k = 1 (`cargo test --release -p
/// latcon-lattice --test branches -- --nocapture` prints the branch), held
/// to what any branch of equilibria must satisfy: it reaches k = 1, every
/// point is an equilibrium of the energy built at its own k, and Ψ rises
/// with k (envelope theorem, dE/d ln k = E_b > 0). The second assertion
/// is the one the ln 2 origin mutant fails in the test above (there it is
/// run; here it is not repeated).
#[test]
fn the_short_band_at_large_k() {
    let (k0, k1) = (0.1, 1.0);
    let (mesh, x) = equilibrium(std::f64::consts::PI, 8, k0);
    let t = std::time::Instant::now();
    let b = branch(&mesh, &x, k0, k1, k0.ln()).unwrap();
    let area = mesh.reference_area();
    for q in &b.points {
        println!(
            "k = {:.4e}  Ψ = {:.6e}  index {:?}  λ {:?}  t_p {:+.3}  {:?}",
            q.parameter.exp(),
            q.energy / area,
            q.morse_index,
            q.eigenvalues,
            q.tangent_parameter,
            q.step
        );
    }
    println!(
        "events {:?}\nstop {:?}, {:.1} s",
        b.events,
        b.stop,
        t.elapsed().as_secs_f64()
    );
    assert_a_branch_of_equilibria(&mesh, &b);
}

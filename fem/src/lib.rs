//! latcon-fem: the continuum model — discrete Canham–Helfrich bending plus
//! membrane laws — evaluated on the lattice's own meshes.
//!
//! The continuum energy (docs/design.md §6, the paper's SI §3)
//!
//! `E = ∫ (2μH² + μ̄K) dA + ∫ W_membrane dA0`
//!
//! is built as a [`latcon::energy::Energy`] of named terms, on exactly the
//! mesh the spring lattice uses, so both models are compared stencil by
//! stencil and minimised with the same minimisers.
//!
//! * [`bending`] — two discretisations of `∫(2μH² + μ̄K) dA`:
//!   vertex-based DDG ([`bending::vertex`], Meyer et al. 2003) and a
//!   triangle-based discrete shape operator from hinge angles
//!   ([`bending::shape_operator`], Grinspun et al. 2003, 2006). Each is a
//!   `"bending-H2"` term (weight `2μ`) and a `"bending-K"` term (weight
//!   `μ̄`), so the two parts are reported separately.
//! * [`stretching`] — pluggable isotropic membrane laws on the 2×2
//!   deformation of each triangle: the SI's area law, St Venant–Kirchhoff,
//!   neo-Hookean, Skalak.
//! * [`moduli`] — the moduli sets `si`, `lattice-exact`, `fitted`, `user`,
//!   and the record of which was used.
//! * [`model`] — [`ContinuumSpec`] → [`ContinuumModel`] (the energy plus its
//!   record).
//! * [`fields`] — per-vertex `H`, `K`, principal curvatures, `ε²`; energy
//!   densities come from [`ContinuumModel::vertex_energy_densities`].
//! * [`geometry`] — intrinsic per-triangle quantities (areas, angles,
//!   cotangents, mixed Voronoi areas) from edge lengths.
//! * [`ad`] — the per-stencil automatic differentiation (`num-dual`) every
//!   kernel's gradient and Hessian come from.
//! * [`gram`] — per-corner functions of the Gram invariants `(u·u, v·v,
//!   u·v)` (angles, cotangents, areas, `C`), differentiated in those three
//!   and composed by hand: what the corner-based kernels use.
//!
//! Nothing here assumes a globally oriented mesh: each stencil orients
//! itself, and every energy is even in that orientation (tested by
//! reversing random faces of a Möbius band).
//!
//! # Example
//!
//! ```
//! use latcon::mesh::strip;
//! use latcon_fem::{ContinuumModel, ContinuumSpec, ModuliSet};
//!
//! let lattice = strip(4, 12, 0.5).unwrap();
//! let spec = ContinuumSpec::new(ModuliSet::LatticeExact, 1.0, 1e-3);
//! let model = ContinuumModel::build(&lattice, &spec).unwrap();
//! let x: Vec<f64> = lattice.flat_positions().concat();
//! let split = model.energy_split(&x);
//! assert_eq!(split.total, 0.0); // flat and unstretched
//! assert_eq!(model.record().moduli.set, "lattice-exact");
//! ```
//!
//! # Adding a constitutive law
//!
//! A membrane law is one file and one registration line. The neo-Hookean
//! law ([`stretching::neo_hookean`]) was added exactly this way:
//!
//! 1. **The kernel.** Create `src/stretching/neo_hookean.rs` with a unit
//!    struct implementing [`stretching::MembraneLaw`]: its parameter type,
//!    its name, how the parameters come from a [`Moduli`] set, and its
//!    energy density per reference area as a function of the right
//!    Cauchy–Green tensor `C = [C11, C12, C22]`, generic over the scalar
//!    type so that automatic differentiation gives the stress and the
//!    tangent:
//!
//!    ```
//!    use latcon_fem::ad::Scalar;
//!    use latcon_fem::stretching::stvk::LameParams;
//!    use latcon_fem::stretching::{det_c, MembraneLaw};
//!    use latcon_fem::Moduli;
//!
//!    pub struct NeoHookean;
//!    impl MembraneLaw for NeoHookean {
//!        type Params = LameParams;
//!        const NAME: &'static str = "neo-hookean";
//!        fn params(moduli: &Moduli) -> LameParams {
//!            LameParams::from_moduli(moduli)
//!        }
//!        fn energy_density<D: Scalar>(p: &LameParams, c: &[D; 3]) -> D {
//!            let ln_j = det_c(c).ln() * 0.5;
//!            (c[0] + c[2] - 2.0 - ln_j * 2.0) * (0.5 * p.shear)
//!                + ln_j * ln_j * (0.5 * p.lambda)
//!        }
//!        // St Venant–Kirchhoff's to second order in E
//!        fn small_strain_lame(moduli: &Moduli) -> [f64; 2] {
//!            [moduli.lame_lambda, moduli.shear]
//!        }
//!    }
//!    # use latcon::energy::{Order, Term};
//!    # use latcon_fem::stretching::MembraneTerm;
//!    # let lattice = latcon::mesh::single_triangle(1.0).unwrap();
//!    # let p = NeoHookean::params(&latcon_fem::ModuliSet::Si.moduli(1.0, 1.0));
//!    # let mine = MembraneTerm::<NeoHookean>::new(&lattice.mesh, &lattice.rest.face_reference, p).unwrap();
//!    # let builtin = MembraneTerm::<latcon_fem::stretching::NeoHookean>::new(&lattice.mesh, &lattice.rest.face_reference, p).unwrap();
//!    # let x = [0.0, 0.0, 0.0, 1.1, 0.0, 0.1, 0.5, 0.8, 0.0];
//!    # let v = |t: &dyn Term| t.local(0, &x, Order::Value, &mut [], &mut []);
//!    # assert_eq!(v(&mine), v(&builtin));
//!    ```
//!
//!    The density must be isotropic (depend on `tr C` and `det C` only):
//!    the rest frame of a face is arbitrary. Document the formula, its
//!    small-strain limit (derived in the file, and stated as
//!    `small_strain_lame`: the Lamé constants the moduli probes of
//!    `latcon-moduli` measure the law against) and its domain (here:
//!    `J > 0`).
//! 2. **The registration.** Declare the module in `src/stretching/mod.rs`
//!    (`pub mod neo_hookean;`), add a variant to
//!    [`stretching::StretchingLaw`] and its one line in
//!    [`StretchingLaw::entry`](stretching::StretchingLaw::entry):
//!    `Self::NeoHookean => LawEntry::of::<NeoHookean>(),`. The scene name
//!    (`"neo-hookean"`), parsing, serde, the term name
//!    (`"stretching-neo-hookean"`) and construction in [`ContinuumModel`]
//!    follow from it.
//! 3. **The test.** Add the law to the finite-difference and orientation
//!    checks in `tests/continuum/derivatives.rs` (one line each: they loop
//!    over [`stretching::StretchingLaw::ALL`], so a registered law is
//!    checked automatically) and assert one closed form (here: pure
//!    dilatation agrees with St Venant–Kirchhoff to leading order).
//!
//! No assembly, model or field code changes: the generic
//! [`stretching::MembraneTerm`] evaluates any law on every face, with the
//! rest frame from the mesh's `rest.face_reference`.

pub mod ad;
pub mod bending;
pub mod fields;
pub mod geometry;
pub mod gram;
pub mod model;
pub mod moduli;
pub mod stretching;

pub use bending::{BendingDiscretisation, GaussianBoundary};
pub use model::{
    ContinuumModel, ContinuumRecord, ContinuumSpec, EnergySplit, BENDING_H2, BENDING_K,
};
pub use moduli::{Moduli, ModuliRecord, ModuliSet};
pub use stretching::StretchingLaw;

/// Errors building continuum terms.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FemError {
    #[error("vertex {0} is not manifold: its faces do not form a single fan")]
    NonManifoldVertex(usize),
    #[error("rest face {0} is degenerate (zero area)")]
    DegenerateRestFace(usize),
    #[error("mesh has {faces} faces but the rest state has {rest}")]
    RestStateMismatch { faces: usize, rest: usize },
}

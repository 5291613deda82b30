//! Deliberately wrong models ("mutants") that test the validation layer.
//!
//! A check that no wrong model can fail tells the user nothing. Each
//! [`Mutant`] is one small, named defect of the kind a real implementation
//! could have (a stiffness off by 1 %, a dropped stencil, a wrong area
//! convention, a flipped sign, a minimiser that stops early).
//! `latcon report --mutants` reruns every check under each of them and
//! tabulates which checks catch which mutant (`docs/mutants.md`).
//!
//! Mechanism: a mutant is a value passed to where a model is built — the
//! run's [`crate::run::RunControl`], a check's run, the study and its
//! sweeps — and applied there, by the functions of this file, to values
//! the core and model crates expose: a generated mesh's per-stencil data
//! ([`perturb_mesh`]), the weights a continuum model is built with
//! ([`continuum_weights`]), the lattice energies' split ([`lattice_split`]),
//! the point a minimiser hands back ([`MinimiserObserver`], through the
//! core's `Observer::returned_point`), the Hessians Newton solves with
//! ([`MinimisedObjective`], a wrapper around the model's energy), the study's series order
//! ([`reverses_study_axes`]). The core and the model crates hold no mutant
//! state and know no mutant; `None` everywhere is the true model.

use latcon::mesh::lattice_mesh::{edge_length, LineDirection};
use latcon::mesh::{LatticeKind, LatticeMesh};
use latcon::minimise::{HistoryEntry, Observer, StopReason};
use latcon_fem::Moduli;
use latcon_lattice::{LatticeEnergies, LatticeModel};

/// One deliberately wrong model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Mutant {
    /// Angular springs 1 % too stiff (`kθ → 1.01 kθ` in the lattice model).
    AngularStiffness,
    /// Angular springs along the reference `x` lattice lines 1 % too stiff
    /// (an anisotropic lattice).
    AngularStiffnessAlongX,
    /// Every spring's rest length 0.5 % longer than its reference edge (a
    /// prestressed lattice).
    SpringRestLength,
    /// Springs along the reference `x` lattice lines 0.5 % longer at rest
    /// than their reference edge (anisotropic prestress).
    SpringRestLengthAlongX,
    /// Reference area of one triangle per lattice point, `√3r0²/4`, instead
    /// of two (the SI's Riemann sum): every energy density doubles.
    AreaOneTrianglePerPoint,
    /// One angular spring across the Möbius seam missing.
    MobiusSeamTripletDropped,
    /// Continuum moduli 5 % too large (every term's modulus, as built).
    ContinuumModuli,
    /// Gaussian-curvature term with the wrong sign (`μ̄ → −μ̄`).
    GaussianSignFlipped,
    /// Minimisers return the point one iteration before the converged one,
    /// still reporting convergence and the converged point's numbers.
    StopsOneIterationEarly,
    /// The lattice energies' split books the bending interaction under the
    /// stretching role, so `Ψ_b = 0` and `Ψ_s = Ψ` in every record (the
    /// defect a term with the wrong `TermRole` would have; a term dropped
    /// from the split by a misspelt name, this mutant's earlier form, can
    /// no longer be written: the split goes by role).
    BendingTermMisclassified,
    /// The study's claim evaluators see each series (along `k` or `a`) in
    /// descending order (a sorting bug in the analysis).
    StudyAxesReversed,
    /// Spring rest lengths modulated along the reference `x`, `× (1 + 0.01
    /// cos(2π x_mid / 16 r0))` (`x_mid` the edge's reference midpoint): an
    /// inhomogeneous sheet, as a per-edge parameter indexed by position
    /// would give. It breaks the sliding symmetry of the band at every
    /// resolution.
    SpringRestLengthModulated,
    /// No angular spring centred on a boundary vertex (the generator loops
    /// over interior vertices only).
    BoundaryTripletsDropped,
    /// Spring rest lengths measured on the start embedding instead of the
    /// reference lattice.
    SpringRestLengthsFromStart,
    /// The continuum model's rest metric (its faces' rest shapes) taken
    /// from the start state: deformed instead of rest area.
    ContinuumReferenceFromStart,
    /// The continuum's `H²` term weighted with `μ̄` and its `K` term with
    /// `μ` (two moduli passed in the wrong order).
    ContinuumBendingModuliSwapped,
    /// The continuum's membrane law built with the area modulus `μ_s` as
    /// its shear modulus.
    ContinuumShearAsAreaModulus,
    /// Newton's Armijo backtracking accepts its first trial step whatever
    /// the decrease.
    LineSearchAcceptsFirstTrial,
    /// Springs assembled per triangle with every edge's stiffness halved:
    /// an interior edge is visited twice (right), a boundary edge once
    /// (half as stiff).
    BoundarySpringsHalfStiffness,
    /// `E = k_l(l − l0)²` for `(k_l/2)(l − l0)²`: every spring twice as
    /// stiff.
    SpringEnergyFactorTwo,
    /// The springs across the Möbius seam emitted twice by the generator
    /// that identifies the seam.
    MobiusSeamSpringDuplicated,
    /// Newton's step solve uses the Hessian of the stretching terms only
    /// (a term missing from the Hessian assembly; the energy and gradient
    /// stay right): [`MinimisedObjective`].
    NewtonHessianWithoutBending,
}

/// What a mutant breaks. Only the first two are physics: a check that
/// catches a measurement or evaluator mutant shows that the measurement
/// is read, not that the model is tested.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MutantTarget {
    /// The minimised energy (a stencil, a stiffness, a rest state, a
    /// modulus the model is built with).
    Energy,
    /// The minimiser (the point it returns, its line search).
    Minimiser,
    /// A measurement or an evaluator (a record's split, a normalising
    /// area, the order a claim sees a series in): the minimised energy and
    /// the minimiser are the true ones.
    Measurement,
}

impl MutantTarget {
    /// Whether a mutant of this target changes the physics (the energy that
    /// is minimised or the minimiser).
    pub fn is_physics(self) -> bool {
        !matches!(self, MutantTarget::Measurement)
    }

    pub fn label(self) -> &'static str {
        match self {
            MutantTarget::Energy => "energy",
            MutantTarget::Minimiser => "minimiser",
            MutantTarget::Measurement => "measurement",
        }
    }
}

impl Mutant {
    /// Every mutant, in the order reports list them.
    pub const ALL: [Mutant; 22] = [
        Mutant::AngularStiffness,
        Mutant::AngularStiffnessAlongX,
        Mutant::SpringRestLength,
        Mutant::SpringRestLengthAlongX,
        Mutant::AreaOneTrianglePerPoint,
        Mutant::MobiusSeamTripletDropped,
        Mutant::ContinuumModuli,
        Mutant::GaussianSignFlipped,
        Mutant::StopsOneIterationEarly,
        Mutant::BendingTermMisclassified,
        Mutant::StudyAxesReversed,
        Mutant::SpringRestLengthModulated,
        Mutant::BoundaryTripletsDropped,
        Mutant::SpringRestLengthsFromStart,
        Mutant::ContinuumReferenceFromStart,
        Mutant::ContinuumBendingModuliSwapped,
        Mutant::ContinuumShearAsAreaModulus,
        Mutant::LineSearchAcceptsFirstTrial,
        Mutant::BoundarySpringsHalfStiffness,
        Mutant::SpringEnergyFactorTwo,
        Mutant::MobiusSeamSpringDuplicated,
        Mutant::NewtonHessianWithoutBending,
    ];

    /// The physics mutants written down (docs/mutants.md, "Physics
    /// mutants, defined before their first run") before any was run: the
    /// report counts which checks catch them, and none of them is required
    /// to be caught.
    pub const DEFINED_BEFORE_RUN: [Mutant; 10] = [
        Mutant::BoundaryTripletsDropped,
        Mutant::SpringRestLengthsFromStart,
        Mutant::ContinuumReferenceFromStart,
        Mutant::ContinuumBendingModuliSwapped,
        Mutant::ContinuumShearAsAreaModulus,
        Mutant::LineSearchAcceptsFirstTrial,
        Mutant::BoundarySpringsHalfStiffness,
        Mutant::SpringEnergyFactorTwo,
        Mutant::MobiusSeamSpringDuplicated,
        Mutant::NewtonHessianWithoutBending,
    ];

    /// What the mutant breaks. `area-one-triangle-per-point` halves the
    /// area the probes and the records divide by (`rest.reference_area`),
    /// which no energy term reads; `bending-term-misclassified` relabels a
    /// record's split; `study-axes-reversed` reorders what a claim sees.
    pub fn target(self) -> MutantTarget {
        match self {
            Mutant::AreaOneTrianglePerPoint
            | Mutant::BendingTermMisclassified
            | Mutant::StudyAxesReversed => MutantTarget::Measurement,
            Mutant::StopsOneIterationEarly
            | Mutant::LineSearchAcceptsFirstTrial
            | Mutant::NewtonHessianWithoutBending => MutantTarget::Minimiser,
            Mutant::AngularStiffness
            | Mutant::AngularStiffnessAlongX
            | Mutant::SpringRestLength
            | Mutant::SpringRestLengthAlongX
            | Mutant::MobiusSeamTripletDropped
            | Mutant::ContinuumModuli
            | Mutant::GaussianSignFlipped
            | Mutant::SpringRestLengthModulated
            | Mutant::BoundaryTripletsDropped
            | Mutant::SpringRestLengthsFromStart
            | Mutant::ContinuumReferenceFromStart
            | Mutant::ContinuumBendingModuliSwapped
            | Mutant::ContinuumShearAsAreaModulus
            | Mutant::BoundarySpringsHalfStiffness
            | Mutant::SpringEnergyFactorTwo
            | Mutant::MobiusSeamSpringDuplicated => MutantTarget::Energy,
        }
    }

    /// Stable name (reports, `--mutant`).
    pub fn name(self) -> &'static str {
        match self {
            Mutant::AngularStiffness => "angular-stiffness-x1.01",
            Mutant::AngularStiffnessAlongX => "angular-stiffness-along-x-x1.01",
            Mutant::SpringRestLength => "spring-rest-length+0.5%",
            Mutant::SpringRestLengthAlongX => "spring-rest-length-along-x+0.5%",
            Mutant::AreaOneTrianglePerPoint => "area-one-triangle-per-point",
            Mutant::MobiusSeamTripletDropped => "mobius-seam-triplet-dropped",
            Mutant::ContinuumModuli => "continuum-moduli-x1.05",
            Mutant::GaussianSignFlipped => "gaussian-sign-flipped",
            Mutant::StopsOneIterationEarly => "minimiser-stops-one-iteration-early",
            Mutant::BendingTermMisclassified => "bending-term-misclassified",
            Mutant::StudyAxesReversed => "study-axes-reversed",
            Mutant::SpringRestLengthModulated => "spring-rest-length-modulated-along-x",
            Mutant::BoundaryTripletsDropped => "boundary-triplets-dropped",
            Mutant::SpringRestLengthsFromStart => "spring-rest-lengths-from-start",
            Mutant::ContinuumReferenceFromStart => "continuum-reference-from-start",
            Mutant::ContinuumBendingModuliSwapped => "continuum-bending-moduli-swapped",
            Mutant::ContinuumShearAsAreaModulus => "continuum-shear-modulus-as-area-modulus",
            Mutant::LineSearchAcceptsFirstTrial => "newton-line-search-accepts-first-trial",
            Mutant::BoundarySpringsHalfStiffness => "boundary-springs-half-stiffness",
            Mutant::SpringEnergyFactorTwo => "spring-energy-factor-two",
            Mutant::MobiusSeamSpringDuplicated => "mobius-seam-spring-duplicated",
            Mutant::NewtonHessianWithoutBending => "newton-hessian-without-bending",
        }
    }

    /// One sentence: what is wrong.
    pub fn description(self) -> &'static str {
        match self {
            Mutant::AngularStiffness => "lattice: angular-spring stiffness kθ × 1.01",
            Mutant::AngularStiffnessAlongX => {
                "lattice: angular springs along the reference x lines × 1.01 (anisotropic)"
            }
            Mutant::SpringRestLength => "lattice: every spring's rest length × 1.005 (prestress)",
            Mutant::SpringRestLengthAlongX => {
                "lattice: rest length of springs along the reference x lines × 1.005 (anisotropic prestress)"
            }
            Mutant::AreaOneTrianglePerPoint => {
                "both models: reference area halved — one triangle per lattice point, as in the SI's Riemann sum"
            }
            Mutant::MobiusSeamTripletDropped => {
                "mesh: the angular spring centred at column 0, row 0 of a Möbius band (across the seam) is missing"
            }
            Mutant::ContinuumModuli => "continuum: every modulus × 1.05 as the model is built",
            Mutant::GaussianSignFlipped => "continuum: Gaussian term weight −μ̄ instead of μ̄",
            Mutant::StopsOneIterationEarly => {
                "minimisers: return the point before the converged one, reporting the converged numbers"
            }
            Mutant::BendingTermMisclassified => {
                "records: the lattice Ψ split books the bending interaction as stretching (Ψ_b = 0, Ψ_s = Ψ)"
            }
            Mutant::StudyAxesReversed => {
                "analysis: the claims see every series along k or a in descending order"
            }
            Mutant::SpringRestLengthModulated => {
                "lattice: rest lengths × (1 + 0.01 cos(2π x/16r0)) along the reference x (an inhomogeneous sheet)"
            }
            Mutant::BoundaryTripletsDropped => {
                "mesh: no angular spring centred on a boundary vertex"
            }
            Mutant::SpringRestLengthsFromStart => {
                "lattice: spring rest lengths measured on the start shape, not the reference"
            }
            Mutant::ContinuumReferenceFromStart => {
                "continuum: the faces' rest shapes taken from the start state (deformed for rest area)"
            }
            Mutant::ContinuumBendingModuliSwapped => {
                "continuum: H² weighted with μ̄ and K with μ"
            }
            Mutant::ContinuumShearAsAreaModulus => {
                "continuum: membrane shear modulus μ_sh = μ_s (the area modulus)"
            }
            Mutant::LineSearchAcceptsFirstTrial => {
                "minimiser: Newton's line search accepts its first trial step whatever the decrease"
            }
            Mutant::BoundarySpringsHalfStiffness => {
                "lattice: springs on boundary edges half as stiff (assembled per triangle, each edge's stiffness halved)"
            }
            Mutant::SpringEnergyFactorTwo => {
                "lattice: every spring k_l(l − l0)² instead of (k_l/2)(l − l0)²"
            }
            Mutant::MobiusSeamSpringDuplicated => {
                "mesh: the springs across the Möbius seam emitted twice"
            }
            Mutant::NewtonHessianWithoutBending => {
                "minimiser: Newton's steps solve with the stretching terms' Hessian only (bending missing from the assembly)"
            }
        }
    }

    /// The mutant of `name`, if any.
    pub fn from_name(name: &str) -> Option<Mutant> {
        Mutant::ALL.into_iter().find(|m| m.name() == name)
    }
}

impl std::fmt::Display for Mutant {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Applies `mutant`'s defect of the mesh, if it has one, to a freshly
/// generated `mesh`: spring rest lengths (from the edges' reference
/// positions), the angular springs' relative stiffness, the seam triplet
/// of a Möbius band, the reference area.
pub fn perturb_mesh(mutant: Option<Mutant>, mesh: &mut LatticeMesh) {
    let Some(mutant) = mutant else { return };
    let rest = &mut mesh.rest;
    match mutant {
        Mutant::SpringRestLength => {
            for (l, e) in rest.edge_lengths.iter_mut().zip(&rest.edge_reference) {
                *l = 1.005 * edge_length(e);
            }
        }
        Mutant::SpringRestLengthAlongX => {
            for (l, e @ [a, b]) in rest.edge_lengths.iter_mut().zip(&rest.edge_reference) {
                let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
                if dy.abs() <= 1e-9 * dx.abs() {
                    *l = 1.005 * edge_length(e);
                }
            }
        }
        Mutant::SpringRestLengthModulated => {
            for (l, e @ [a, b]) in rest.edge_lengths.iter_mut().zip(&rest.edge_reference) {
                // every edge of a lattice has length r0
                let r = edge_length(e);
                let x_mid = 0.5 * (a[0] + b[0]);
                *l = r * (1.0 + 0.01 * (2.0 * std::f64::consts::PI * x_mid / (16.0 * r)).cos());
            }
        }
        Mutant::AngularStiffness => rest.triplet_stiffness.iter_mut().for_each(|s| *s *= 1.01),
        Mutant::AngularStiffnessAlongX => {
            for (s, d) in rest
                .triplet_stiffness
                .iter_mut()
                .zip(&mesh.triplet_direction)
            {
                if *d == LineDirection::D0 {
                    *s *= 1.01;
                }
            }
        }
        Mutant::AreaOneTrianglePerPoint => rest.reference_area *= 0.5,
        Mutant::MobiusSeamTripletDropped => {
            if let (LatticeKind::Mobius { .. }, Some(grid)) = (mesh.kind, mesh.grid) {
                let centre = grid.vertex(0, 0);
                let seam = mesh
                    .triplets
                    .iter()
                    .zip(&mesh.triplet_direction)
                    .position(|(t, &d)| t[1] == centre && d == LineDirection::D0);
                if let Some(t) = seam {
                    mesh.remove_triplet(t);
                }
            }
        }
        Mutant::BoundaryTripletsDropped => {
            let boundary: Vec<bool> = (0..mesh.n_vertices())
                .map(|v| mesh.mesh.is_boundary_vertex(v))
                .collect();
            // from the last, so the indices still to visit stay valid
            for t in (0..mesh.triplets.len()).rev() {
                if boundary[mesh.triplets[t][1]] {
                    mesh.remove_triplet(t);
                }
            }
        }
        Mutant::BoundarySpringsHalfStiffness => {
            for (e, s) in rest.edge_stiffness.iter_mut().enumerate() {
                if mesh.mesh.is_boundary_edge(e) {
                    *s *= 0.5;
                }
            }
        }
        Mutant::SpringEnergyFactorTwo => rest.edge_stiffness.iter_mut().for_each(|s| *s *= 2.0),
        Mutant::MobiusSeamSpringDuplicated => {
            if let LatticeKind::Mobius { .. } = mesh.kind {
                // an edge across the seam: its unwrapped reference end is
                // not its vertex's representative position
                let edges = mesh.mesh.edges();
                for (e, s) in rest.edge_stiffness.iter_mut().enumerate() {
                    let [a, b] = edges[e];
                    let [ra, rb] = rest.edge_reference[e];
                    let off = |p: [f64; 2], q: [f64; 2]| {
                        (p[0] - q[0]).abs() + (p[1] - q[1]).abs() > 1e-9 * mesh.spacing
                    };
                    if off(ra, mesh.reference[a]) || off(rb, mesh.reference[b]) {
                        *s *= 2.0;
                    }
                }
            }
        }
        Mutant::ContinuumModuli
        | Mutant::SpringRestLengthsFromStart
        | Mutant::ContinuumReferenceFromStart
        | Mutant::ContinuumBendingModuliSwapped
        | Mutant::ContinuumShearAsAreaModulus
        | Mutant::LineSearchAcceptsFirstTrial
        | Mutant::NewtonHessianWithoutBending
        | Mutant::GaussianSignFlipped
        | Mutant::StopsOneIterationEarly
        | Mutant::BendingTermMisclassified
        | Mutant::StudyAxesReversed => {}
    }
}

/// Applies `mutant`'s defect of the rest state that depends on the start
/// positions `x` (`3 ×` vertices), if it has one, to the mesh a run is
/// about to build its model on: the springs' rest lengths, or the faces'
/// rest shapes (each face's start triangle laid flat in its own frame).
pub fn perturb_from_start(mutant: Option<Mutant>, mesh: &mut LatticeMesh, x: &[f64]) {
    let p = |v: usize| [x[3 * v], x[3 * v + 1], x[3 * v + 2]];
    let dist = |a: [f64; 3], b: [f64; 3]| {
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    };
    match mutant {
        Some(Mutant::SpringRestLengthsFromStart) => {
            let edges = mesh.mesh.edges().to_vec();
            for (l, [a, b]) in mesh.rest.edge_lengths.iter_mut().zip(edges) {
                *l = dist(p(a), p(b));
            }
        }
        Some(Mutant::ContinuumReferenceFromStart) => {
            let faces = mesh.mesh.faces().to_vec();
            for (r, [a, b, c]) in mesh.rest.face_reference.iter_mut().zip(faces) {
                // |ab| along the frame's first axis, c by its two distances
                let (ab, ac, bc) = (dist(p(a), p(b)), dist(p(a), p(c)), dist(p(b), p(c)));
                let cx = (ab * ab + ac * ac - bc * bc) / (2.0 * ab);
                let cy = (ac * ac - cx * cx).max(0.0).sqrt();
                // keep the reference frame's orientation
                let [r0, r1, r2] = *r;
                let turn = (r1[0] - r0[0]) * (r2[1] - r0[1]) - (r1[1] - r0[1]) * (r2[0] - r0[0]);
                *r = [[0.0, 0.0], [ab, 0.0], [cx, cy.copysign(turn)]];
            }
        }
        _ => {}
    }
}

/// `mutant`'s defect of the minimiser's options, if it has one.
pub fn perturb_options(mutant: Option<Mutant>, options: &mut latcon::minimise::MinimiseOptions) {
    if mutant == Some(Mutant::LineSearchAcceptsFirstTrial) {
        options.newton.line_search.c1 = f64::NEG_INFINITY;
    }
}

/// `mesh` with `mutant`'s defect of the mesh, if any ([`perturb_mesh`]).
pub fn perturbed(mutant: Option<Mutant>, mut mesh: LatticeMesh) -> LatticeMesh {
    perturb_mesh(mutant, &mut mesh);
    mesh
}

/// The moduli a continuum model's terms are weighted with when its
/// declaration says `declared` (`ContinuumModel::build_with_weights`).
pub fn continuum_weights(mutant: Option<Mutant>, declared: Moduli) -> Moduli {
    match mutant {
        Some(Mutant::ContinuumModuli) => Moduli {
            splay: 1.05 * declared.splay,
            saddle_splay: 1.05 * declared.saddle_splay,
            area: 1.05 * declared.area,
            lame_lambda: 1.05 * declared.lame_lambda,
            shear: 1.05 * declared.shear,
        },
        Some(Mutant::GaussianSignFlipped) => Moduli {
            saddle_splay: -declared.saddle_splay,
            ..declared
        },
        Some(Mutant::ContinuumBendingModuliSwapped) => Moduli {
            splay: declared.saddle_splay,
            saddle_splay: declared.splay,
            ..declared
        },
        Some(Mutant::ContinuumShearAsAreaModulus) => Moduli {
            shear: declared.area,
            ..declared
        },
        _ => declared,
    }
}

/// The lattice energies a record shows for the split `energies` of
/// `model` on `mesh`: the split itself, or under
/// [`Mutant::BendingTermMisclassified`] the bending booked as stretching.
pub fn lattice_split(
    mutant: Option<Mutant>,
    model: &LatticeModel,
    mesh: &LatticeMesh,
    energies: LatticeEnergies,
) -> LatticeEnergies {
    match mutant {
        Some(Mutant::BendingTermMisclassified) => {
            model.nondimensionalise(mesh, energies.stretching + energies.bending, 0.0)
        }
        _ => energies,
    }
}

/// Whether the study's claims see every series in descending order.
pub fn reverses_study_axes(mutant: Option<Mutant>) -> bool {
    mutant == Some(Mutant::StudyAxesReversed)
}

/// An observer that forwards everything to `inner` and, under
/// [`Mutant::StopsOneIterationEarly`], hands back the point before the
/// converged one as each run ends (every run it observes: a driver that
/// runs several minimisations through one observer, such as the ribbon's
/// penalty stages, sees the defect in each).
pub struct MinimiserObserver<'a> {
    inner: &'a mut dyn Observer,
    /// The previous and the latest accepted point of the current run
    /// (kept only under the mutant).
    last_two: Option<LastTwo>,
}

/// The previous and the latest accepted point.
type LastTwo = (Option<Vec<f64>>, Option<Vec<f64>>);

impl<'a> MinimiserObserver<'a> {
    pub fn new(mutant: Option<Mutant>, inner: &'a mut dyn Observer) -> Self {
        Self {
            inner,
            last_two: (mutant == Some(Mutant::StopsOneIterationEarly)).then_some((None, None)),
        }
    }
}

impl Observer for MinimiserObserver<'_> {
    fn entry(&mut self, entry: &HistoryEntry) {
        self.inner.entry(entry)
    }
    fn state(&mut self, entry: &HistoryEntry, x: &[f64]) {
        if let Some((previous, latest)) = &mut self.last_two {
            *previous = latest.take();
            *latest = Some(x.to_vec());
        }
        self.inner.state(entry, x)
    }
    fn interrupted(&mut self) -> bool {
        self.inner.interrupted()
    }
    fn returned_point(&mut self, stop: StopReason, x: Vec<f64>) -> Vec<f64> {
        let x = self.inner.returned_point(stop, x);
        match &mut self.last_two {
            Some(last_two) => match std::mem::take(last_two) {
                (Some(previous), _) if stop.converged() => previous,
                _ => x,
            },
            None => x,
        }
    }
}

mod objective;
pub use objective::MinimisedObjective;

#[cfg(test)]
mod tests;

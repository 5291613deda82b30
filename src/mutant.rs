//! Deliberately wrong models ("mutants") that test the validation harness.
//!
//! A check that no wrong model can fail tells the user nothing. Each
//! [`Mutant`] is one small, named defect of the kind a real implementation
//! could have (a stiffness off by 1 %, a dropped stencil, a wrong area
//! convention, a flipped sign, a minimiser that stops early).
//! `latcon report --mutants` reruns every check under each of them and
//! tabulates which checks catch which mutant (`docs/mutants.md`).
//!
//! Mechanism: one process-wide setting, `None` unless [`scoped`] sets it,
//! read only where models are *built* — the mesh generators' stencil lists
//! and rest state, the lattice model's term weights, the continuum model's
//! moduli, the minimisers' run record, the study's series order — never
//! inside an energy kernel, so
//! the true model pays one relaxed atomic load per model built.
//! [`scoped`] holds a lock, so two mutant runs never overlap; code that runs
//! concurrently with a scoped mutant *in the same process* sees it, which
//! is why only the report's mutant runner and the dedicated end-to-end test
//! call it. Functions with a mutant effect also have an explicit form that
//! takes the mutant as an argument, for unit tests.

use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::Mutex;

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
    /// defect a term with the wrong [`crate::energy::TermRole`] would have;
    /// a term dropped from the split by a misspelt name, this mutant's
    /// earlier form, can no longer be written: the split goes by role).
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
}

impl Mutant {
    /// Every mutant, in the order reports list them.
    pub const ALL: [Mutant; 12] = [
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
    ];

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
        }
    }

    /// The mutant of `name`, if any.
    pub fn from_name(name: &str) -> Option<Mutant> {
        Mutant::ALL.into_iter().find(|m| m.name() == name)
    }

    fn code(self) -> u8 {
        Mutant::ALL
            .iter()
            .position(|&m| m == self)
            .expect("listed in ALL") as u8
            + 1
    }
}

impl std::fmt::Display for Mutant {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// 0: none; `i + 1`: `Mutant::ALL[i]`.
static ACTIVE: AtomicU8 = AtomicU8::new(0);
static LOCK: Mutex<()> = Mutex::new(());

/// The mutant in effect in this process, if any.
pub fn active() -> Option<Mutant> {
    match ACTIVE.load(Ordering::Relaxed) {
        0 => None,
        c => Mutant::ALL.get(c as usize - 1).copied(),
    }
}

/// Whether `m` is in effect.
pub fn is_active(m: Mutant) -> bool {
    active() == Some(m)
}

/// Runs `f` with `mutant` in effect for the whole process (`None`: the true
/// model), then restores the true model — also if `f` panics. Calls are
/// serialised by a lock.
pub fn scoped<T>(mutant: Option<Mutant>, f: impl FnOnce() -> T) -> T {
    let _guard = LOCK.lock().unwrap_or_else(|e| e.into_inner());
    struct Reset;
    impl Drop for Reset {
        fn drop(&mut self) {
            ACTIVE.store(0, Ordering::Relaxed);
        }
    }
    let _reset = Reset;
    ACTIVE.store(mutant.map_or(0, Mutant::code), Ordering::Relaxed);
    f()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_are_unique() {
        let mut names: Vec<&str> = Mutant::ALL.iter().map(|m| m.name()).collect();
        for m in Mutant::ALL {
            assert_eq!(Mutant::from_name(m.name()), Some(m));
            assert_eq!(Mutant::ALL[m.code() as usize - 1], m);
        }
        names.sort();
        names.dedup();
        assert_eq!(names.len(), Mutant::ALL.len());
        assert_eq!(Mutant::from_name("no-such-mutant"), None);
    }

    #[test]
    fn nothing_is_mutated_outside_a_scope() {
        // No unit test may call `scoped` (other tests run concurrently in
        // this process); the true model is what every other test sees.
        assert_eq!(active(), None);
    }
}

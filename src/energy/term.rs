//! The local-kernel trait every energy term implements.
//!
//! Lives here: [`Term`], [`Order`], and [`TermRole`] (what a term is
//! physically, hence which part of `Ψ = Ψ_s + Ψ_b` it belongs to:
//! [`EnergyPart`], summed by [`PartSums`]) and [`StencilShare`] (how a
//! stencil's energy is attributed to its vertices in fields). A term is a sum of one kernel over a
//! list of stencils (small vertex lists: a spring's 2 vertices, a triplet's
//! 3, a triangle's 3, a hinge's 4, a one-ring). The kernel sees only the
//! stencil's own positions, so it can orient the stencil locally and never
//! needs a global orientation. Assembly (value, gradient, sparse Hessian,
//! parallel) lives in `assembly.rs` and knows no physics.
//!
//! May be touched: add provided methods; keep `local`'s contract.

/// How many derivatives a kernel call must produce.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Order {
    Value,
    Gradient,
    Hessian,
}

/// What an energy term is, physically. Every term declares one
/// ([`Term::role`]); the split `Ψ = Ψ_s + Ψ_b`, Newton's stiff part and
/// the per-vertex fields follow from it, never from the term's name, so a
/// term cannot fall out of the split (its part is an exhaustive `match`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TermRole {
    /// Membrane energy: the lattice's linear springs, a continuum membrane
    /// law.
    Stretching,
    /// A lattice bending interaction (angular or dihedral springs).
    LatticeBending,
    /// Continuum mean-curvature bending `∫H² dA` (weighted `2μ`).
    BendingMeanCurvature,
    /// Continuum Gaussian-curvature bending `∫K dA` (weighted `μ̄`).
    BendingGaussian,
}

/// The two parts of a thin-sheet energy: stretching `Ψ_s` and bending `Ψ_b`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum EnergyPart {
    Stretching,
    Bending,
}

impl TermRole {
    /// Every role, in a fixed order.
    pub const ALL: [TermRole; 4] = [
        Self::Stretching,
        Self::LatticeBending,
        Self::BendingMeanCurvature,
        Self::BendingGaussian,
    ];

    /// The part of `Ψ = Ψ_s + Ψ_b` a term of this role belongs to.
    pub fn part(self) -> EnergyPart {
        match self {
            TermRole::Stretching => EnergyPart::Stretching,
            TermRole::LatticeBending
            | TermRole::BendingMeanCurvature
            | TermRole::BendingGaussian => EnergyPart::Bending,
        }
    }

    /// Its name in outputs (as in serde).
    pub fn name(self) -> &'static str {
        match self {
            TermRole::Stretching => "stretching",
            TermRole::LatticeBending => "lattice-bending",
            TermRole::BendingMeanCurvature => "bending-mean-curvature",
            TermRole::BendingGaussian => "bending-gaussian",
        }
    }
}

/// Weighted term values summed by part; `total` is their sum, so no value
/// is left out of the split.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PartSums {
    pub stretching: f64,
    pub bending: f64,
}

impl PartSums {
    /// Sums `(role, weighted value)` pairs by [`TermRole::part`].
    pub fn of(values: impl IntoIterator<Item = (TermRole, f64)>) -> Self {
        let mut sums = Self::default();
        for (role, value) in values {
            match role.part() {
                EnergyPart::Stretching => sums.stretching += value,
                EnergyPart::Bending => sums.bending += value,
            }
        }
        sums
    }

    /// `stretching + bending`.
    pub fn total(&self) -> f64 {
        self.stretching + self.bending
    }
}

/// How a stencil's value is split among its vertices.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum StencilShare {
    /// Each of the stencil's `n` vertices gets `value / n` (springs, faces,
    /// hinges).
    Equal,
    /// The vertex at this position *within the stencil* gets the whole value
    /// (`Centre(1)` for a triplet `[i−1, i, i+1]`: the angular spring's
    /// energy belongs to its apex).
    Centre(usize),
}

/// One energy term: a kernel summed over stencils.
///
/// Sign convention: the gradient is `∂E/∂x` (minus the force).
pub trait Term: Send + Sync {
    /// Name used in outputs (e.g. `"springs"`, `"angular-springs"`); a
    /// label only, nothing is looked up by it.
    fn name(&self) -> &str;

    /// What the term is physically; which part of the energy it belongs
    /// to follows ([`TermRole::part`]).
    ///
    /// The stretching part is the stiff part of a thin-sheet energy, whose
    /// Hessian is well conditioned away from the near-isometric modes;
    /// Newton's stretching corrector and its stiffness homotopy
    /// (`minimise::newton`) use the split into stretching and the rest.
    fn role(&self) -> TermRole;

    /// How a stencil's energy is attributed to its vertices in per-vertex
    /// fields (default: equally).
    fn vertex_share(&self) -> StencilShare {
        StencilShare::Equal
    }

    /// Number of stencils.
    fn n_stencils(&self) -> usize;

    /// Vertex indices of stencil `s`.
    fn stencil(&self, s: usize) -> &[usize];

    /// Largest stencil size (for scratch buffers).
    fn max_stencil_size(&self) -> usize;

    /// Evaluates stencil `s` at local positions `x` (`3n` values, vertex
    /// major: `x[3a + d]` is coordinate `d` of the stencil's vertex `a`).
    ///
    /// Returns the energy. For `order ≥ Gradient` adds `∂E/∂x` into
    /// `gradient` (`3n`); for `order = Hessian` adds `∂²E/∂x²` into
    /// `hessian` (`3n × 3n`, row major). Both buffers arrive zeroed and sized
    /// for this stencil. A kernel may return a non-finite value on a
    /// degenerate stencil; minimisers stop on it.
    fn local(
        &self,
        s: usize,
        x: &[f64],
        order: Order,
        gradient: &mut [f64],
        hessian: &mut [f64],
    ) -> f64;
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each role's name is its serde name, and the part sums hold every
    /// value whatever the roles: nothing falls out of `Ψ_s + Ψ_b`.
    #[test]
    fn roles_are_named_and_every_value_lands_in_a_part() {
        for role in TermRole::ALL {
            let json = serde_json::to_value(role).unwrap();
            assert_eq!(json.as_str(), Some(role.name()));
        }
        let values: Vec<(TermRole, f64)> = TermRole::ALL
            .iter()
            .zip([1.0, 10.0, 100.0, 1000.0])
            .map(|(r, v)| (*r, v))
            .collect();
        let sums = PartSums::of(values.iter().copied());
        assert_eq!(sums.stretching, 1.0);
        assert_eq!(sums.bending, 1110.0);
        assert_eq!(sums.total(), values.iter().map(|(_, v)| v).sum::<f64>());
    }
}

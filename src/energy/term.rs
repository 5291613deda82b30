//! The local-kernel trait every energy term implements.
//!
//! Lives here: [`Term`] and [`Order`]. A term is a sum of one kernel over a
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

/// One energy term: a kernel summed over stencils.
///
/// Sign convention: the gradient is `∂E/∂x` (minus the force).
pub trait Term: Send + Sync {
    /// Name used in outputs (e.g. `"springs"`, `"angular-springs"`).
    fn name(&self) -> &str;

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

    /// True for a stretching (membrane, spring) term: the stiff part of a
    /// thin-sheet energy, whose Hessian is well conditioned away from the
    /// near-isometric modes. Newton's stretching corrector and its
    /// stiffness homotopy (`minimise::newton`) use the split into
    /// stretching and the rest; default `false` (the soft, bending part).
    fn is_stretching(&self) -> bool {
        false
    }
}

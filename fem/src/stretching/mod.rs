//! Membrane (stretching) energies: pluggable isotropic constitutive laws on
//! the triangles' 2×2 deformation.
//!
//! Lives here: the [`MembraneLaw`] trait (a law is an energy density of the
//! right Cauchy–Green tensor), the one generic term [`MembraneTerm`] that
//! evaluates any law on every face, the per-face rest frame
//! [`RestFrame`], and the registry [`StretchingLaw`] (the single place a law
//! is registered). The laws: [`area`] (the SI's area law), [`stvk`]
//! (St Venant–Kirchhoff), [`neo_hookean`] (the worked example of adding a
//! law, see the crate documentation), [`skalak`] (red-blood-cell membranes).
//!
//! # Kinematics
//!
//! Face `(p0, p1, p2)` has rest positions `X_k` (`rest.face_reference`, flat
//! unwrapped coordinates, so faces across a periodic or Möbius seam keep
//! their true rest shape) and current positions `x_k` in 3D. With
//! `D_m = [X1 − X0, X2 − X0]` (2×2) and `D_s = [x1 − x0, x2 − x0]` (3×2), the
//! deformation gradient is `F = D_s D_m⁻¹` (3×2) and
//!
//! `C = FᵀF = D_m⁻ᵀ (D_sᵀ D_s) D_m⁻¹`,
//!
//! which depends on the current edge lengths only (`D_sᵀD_s` is the Gram
//! matrix of the edge vectors). `J = √det C = A/A0`, the Green strain is
//! `E = (C − I)/2`. The face energy is `A0 · W(C)` (energy per reference
//! area). `C` is expressed in the rest frame of `face_reference`, whose
//! orientation is arbitrary; laws must therefore be isotropic (functions of
//! `tr C` and `det C`), which also makes them invariant under reversing a
//! face's vertex order.

pub mod area;
pub mod neo_hookean;
pub mod skalak;
pub mod stvk;

use latcon::energy::{Order, Term, TermRole};
use latcon::mesh::TriMesh;

use crate::ad::{compose, Jets, Outer, Scalar};
use crate::gram::{gram_block, GramFunction};
use crate::moduli::Moduli;
use crate::FemError;

pub use area::AreaLaw;
pub use neo_hookean::NeoHookean;
pub use skalak::Skalak;
pub use stvk::StVenantKirchhoff;

/// An isotropic hyperelastic membrane law (fenris-style: a unit struct with
/// per-call parameters).
pub trait MembraneLaw: Send + Sync + 'static {
    /// The law's parameters (moduli), per call.
    type Params: Copy + std::fmt::Debug + Send + Sync + serde::Serialize + 'static;

    /// Name of the term in outputs: `"stretching-" + NAME`; also the name
    /// scenes use for the law.
    const NAME: &'static str;

    /// The parameters from a moduli set.
    fn params(moduli: &Moduli) -> Self::Params;

    /// Energy per unit reference area as a function of the right
    /// Cauchy–Green tensor `C = [C11, C12, C22]` (symmetric 2×2, in the
    /// face's rest frame). Must be isotropic (depend on `C` through
    /// `tr C`, `det C` only) and generic over [`Scalar`] so that `num-dual`
    /// differentiates it.
    fn energy_density<D: Scalar>(params: &Self::Params, c: &[D; 3]) -> D;

    /// The law's small-strain limit as a closed form of the moduli it is
    /// built from: the 2D Lamé constants `[λ, μ_sh]` of the linear
    /// isotropic density `(λ/2)(tr E)² + μ_sh tr(E²)` that
    /// [`energy_density`](Self::energy_density) reduces to as `E → 0`
    /// (derived in the law's file). What the moduli probes
    /// (`latcon-moduli`'s `continuum`) compare a built model with; it
    /// takes the [`Moduli`], not [`Self::Params`], so that a law reading
    /// the wrong modulus in [`params`](Self::params) is seen.
    fn small_strain_lame(moduli: &Moduli) -> [f64; 2];
}

/// Second Piola–Kirchhoff stress `S = 2 ∂W/∂C` of `law` at `C` (by
/// automatic differentiation of [`MembraneLaw::energy_density`]), as
/// `[S11, S12, S22]`.
pub fn second_piola_kirchhoff<L: MembraneLaw>(params: &L::Params, c: [f64; 3]) -> [f64; 3] {
    use num_dual::DualSVec64;
    let d: [DualSVec64<3>; 3] = std::array::from_fn(|k| DualSVec64::from_re(c[k]).derivative(k));
    let w = L::energy_density(params, &d);
    let g = w.eps.0.map(|m| [m[0], m[1], m[2]]).unwrap_or([0.0; 3]);
    // ∂W/∂C12 counts both off-diagonal entries of the symmetric C
    [2.0 * g[0], g[1], 2.0 * g[2]]
}

/// Rest frame of one face: `D_m⁻¹` (row major) and the rest area `A0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RestFrame {
    pub dm_inv: [[f64; 2]; 2],
    pub area: f64,
}

impl RestFrame {
    /// From the face's flat rest positions (in face order). Fails on a
    /// degenerate rest triangle.
    pub fn new(face: usize, rest: &[[f64; 2]; 3]) -> Result<Self, FemError> {
        let a = [rest[1][0] - rest[0][0], rest[1][1] - rest[0][1]];
        let b = [rest[2][0] - rest[0][0], rest[2][1] - rest[0][1]];
        let det = a[0] * b[1] - a[1] * b[0];
        let scale = (a[0] * a[0] + a[1] * a[1]).max(b[0] * b[0] + b[1] * b[1]);
        if det.is_nan() || det.abs() <= 1e-14 * scale {
            return Err(FemError::DegenerateRestFace(face));
        }
        // D_m = [[a0, b0], [a1, b1]]
        Ok(Self {
            dm_inv: [[b[1] / det, -b[0] / det], [-a[1] / det, a[0] / det]],
            area: 0.5 * det.abs(),
        })
    }

    /// `C = D_m⁻ᵀ G D_m⁻¹` from the Gram matrix `G = [g11, g12, g22]` of the
    /// current edge vectors.
    pub fn cauchy_green<D: Scalar>(&self, g: [D; 3]) -> [D; 3] {
        let m = self.dm_inv;
        // (G M)_{ij} then Mᵀ (G M)
        let gm = [
            [
                g[0] * m[0][0] + g[1] * m[1][0],
                g[0] * m[0][1] + g[1] * m[1][1],
            ],
            [
                g[1] * m[0][0] + g[2] * m[1][0],
                g[1] * m[0][1] + g[2] * m[1][1],
            ],
        ];
        let c11 = gm[0][0] * m[0][0] + gm[1][0] * m[1][0];
        let c12 = gm[0][1] * m[0][0] + gm[1][1] * m[1][0];
        let c22 = gm[0][1] * m[0][1] + gm[1][1] * m[1][1];
        [c11, c12, c22]
    }
}

/// `A0 · W(C)` of one face on `(u, v) = (x1 − x0, x2 − x0)`, a function of
/// their Gram invariants `(u·u, v·v, u·v)` ([`crate::gram`]).
struct FaceEnergy<'a, L: MembraneLaw> {
    frame: &'a RestFrame,
    params: &'a L::Params,
}

impl<L: MembraneLaw> GramFunction<1> for FaceEnergy<'_, L> {
    fn eval<D: Scalar>(&self, p: &[D; 3]) -> [D; 1] {
        let c = self.frame.cauchy_green([p[0], p[2], p[1]]);
        [L::energy_density(self.params, &c) * self.frame.area]
    }
}

struct Identity;
impl Outer<1> for Identity {
    fn eval<D: Scalar>(&self, y: &[D; 1]) -> D {
        y[0]
    }
}

/// Any [`MembraneLaw`] summed over the faces of a mesh: the
/// `"stretching-<law>"` term (weight 1; the moduli are in the parameters).
#[derive(Debug, Clone)]
pub struct MembraneTerm<L: MembraneLaw> {
    name: String,
    faces: Vec<[usize; 3]>,
    frames: Vec<RestFrame>,
    params: L::Params,
}

impl<L: MembraneLaw> MembraneTerm<L> {
    /// One stencil per face of `mesh`; `face_reference[f]` are the flat
    /// rest positions of face `f`'s vertices in face order.
    pub fn new(
        mesh: &TriMesh,
        face_reference: &[[[f64; 2]; 3]],
        params: L::Params,
    ) -> Result<Self, FemError> {
        if face_reference.len() != mesh.n_faces() {
            return Err(FemError::RestStateMismatch {
                faces: mesh.n_faces(),
                rest: face_reference.len(),
            });
        }
        let frames = face_reference
            .iter()
            .enumerate()
            .map(|(f, r)| RestFrame::new(f, r))
            .collect::<Result<_, _>>()?;
        Ok(Self {
            name: format!("stretching-{}", L::NAME),
            faces: mesh.faces().to_vec(),
            frames,
            params,
        })
    }
    pub fn params(&self) -> &L::Params {
        &self.params
    }
    pub fn frames(&self) -> &[RestFrame] {
        &self.frames
    }
}

impl<L: MembraneLaw> Term for MembraneTerm<L> {
    fn role(&self) -> TermRole {
        TermRole::Stretching
    }
    fn name(&self) -> &str {
        &self.name
    }
    fn n_stencils(&self) -> usize {
        self.faces.len()
    }
    fn stencil(&self, s: usize) -> &[usize] {
        &self.faces[s]
    }
    fn max_stencil_size(&self) -> usize {
        3
    }
    fn local(&self, s: usize, x: &[f64], order: Order, g: &mut [f64], h: &mut [f64]) -> f64 {
        let block = FaceEnergy::<L> {
            frame: &self.frames[s],
            params: &self.params,
        };
        compose(&Identity, order, 3, g, h, |j: &mut Jets<1>| {
            j.add_explicit(|r, w| gram_block(&block, r, w), &[0, 1, 2], x, [0])
        })
    }
}

/// The registered membrane laws. Adding a law: write its file (a unit
/// struct implementing [`MembraneLaw`]) and add one variant here with its
/// one line in [`StretchingLaw::entry`]; names, parsing and construction
/// follow from it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StretchingLaw {
    /// [`AreaLaw`], `2μ_s ε²` with `ε = (J − 1)/2` (SI eq. areDens01).
    Area,
    /// [`StVenantKirchhoff`], `(λ/2)(tr E)² + μ_sh tr E²`.
    StVenantKirchhoff,
    /// [`NeoHookean`], `(μ_sh/2)(tr C − 2 − 2 ln J) + (λ/2)(ln J)²`.
    NeoHookean,
    /// [`Skalak`], `(G/4)(I₁² + 2I₁ − 2I₂ + c I₂²)` (red-blood-cell membranes).
    Skalak,
}

/// Constructor of a law's term: mesh, per-face rest positions, moduli.
pub type LawBuilder = fn(&TriMesh, &[[[f64; 2]; 3]], &Moduli) -> Result<Box<dyn Term>, FemError>;

/// A law's name, constructor and small-strain limit, produced by
/// [`StretchingLaw::entry`].
pub struct LawEntry {
    pub name: &'static str,
    pub build: LawBuilder,
    /// [`MembraneLaw::small_strain_lame`]: `[λ, μ_sh]` of the moduli.
    pub small_strain_lame: fn(&Moduli) -> [f64; 2],
}

impl LawEntry {
    fn of<L: MembraneLaw>() -> Self {
        fn build<L: MembraneLaw>(
            mesh: &TriMesh,
            rest: &[[[f64; 2]; 3]],
            moduli: &Moduli,
        ) -> Result<Box<dyn Term>, FemError> {
            Ok(Box::new(MembraneTerm::<L>::new(
                mesh,
                rest,
                L::params(moduli),
            )?))
        }
        Self {
            name: L::NAME,
            build: build::<L>,
            small_strain_lame: L::small_strain_lame,
        }
    }
}

impl StretchingLaw {
    /// Every registered law.
    pub const ALL: [StretchingLaw; 4] = [
        Self::Area,
        Self::StVenantKirchhoff,
        Self::NeoHookean,
        Self::Skalak,
    ];

    /// The registration: one line per law.
    pub fn entry(self) -> LawEntry {
        match self {
            Self::Area => LawEntry::of::<AreaLaw>(),
            Self::StVenantKirchhoff => LawEntry::of::<StVenantKirchhoff>(),
            Self::NeoHookean => LawEntry::of::<NeoHookean>(),
            Self::Skalak => LawEntry::of::<Skalak>(),
        }
    }

    /// Scene name of the law (`area`, `stvk`, `neo-hookean`, `skalak`).
    pub fn name(self) -> &'static str {
        self.entry().name
    }

    /// The law's term on `mesh` with rest shapes `face_reference`, its
    /// parameters taken from `moduli`.
    pub fn build(
        self,
        mesh: &TriMesh,
        face_reference: &[[[f64; 2]; 3]],
        moduli: &Moduli,
    ) -> Result<Box<dyn Term>, FemError> {
        (self.entry().build)(mesh, face_reference, moduli)
    }

    /// The law's small-strain Lamé constants `[λ, μ_sh]` for `moduli`
    /// ([`MembraneLaw::small_strain_lame`]).
    pub fn small_strain_lame(self, moduli: &Moduli) -> [f64; 2] {
        (self.entry().small_strain_lame)(moduli)
    }
}

impl std::str::FromStr for StretchingLaw {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|l| l.name() == s)
            .ok_or_else(|| {
                let names: Vec<_> = Self::ALL.iter().map(|l| l.name()).collect();
                format!("unknown stretching law '{s}' (expected one of {names:?})")
            })
    }
}

impl serde::Serialize for StretchingLaw {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> serde::Deserialize<'de> for StretchingLaw {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

/// `J = √det C` and `ln J = ½ ln det C` helpers for laws.
pub fn det_c<D: Scalar>(c: &[D; 3]) -> D {
    c[0] * c[2] - c[1] * c[1]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ad::Block;
    use nalgebra::SMatrix;
    use num_dual::Dual2SVec64;

    /// The face energy written on the six edge-vector coordinates (the
    /// Gram matrix formed from them), differentiated by `num-dual` directly.
    struct Direct<'f, 'a, L: MembraneLaw>(&'f FaceEnergy<'a, L>);
    impl<L: MembraneLaw> Block<6, 1> for Direct<'_, '_, L> {
        fn eval<D: Scalar>(&self, r: &[D; 6]) -> [D; 1] {
            let g = [
                r[0] * r[0] + r[1] * r[1] + r[2] * r[2],
                r[0] * r[3] + r[1] * r[4] + r[2] * r[5],
                r[3] * r[3] + r[4] * r[4] + r[5] * r[5],
            ];
            let c = self.0.frame.cauchy_green(g);
            [L::energy_density(self.0.params, &c) * self.0.frame.area]
        }
    }

    fn check_law<L: MembraneLaw>() {
        let moduli = crate::ModuliSet::LatticeExact.moduli(1.0, 1e-3);
        let params = L::params(&moduli);
        // a sheared, non-symmetric rest triangle, so that C12 and C22 differ
        let frame = RestFrame::new(0, &[[0.0, 0.0], [1.0, 0.1], [0.3, 0.8]]).unwrap();
        let face = FaceEnergy::<L> {
            frame: &frame,
            params: &params,
        };
        for r in [
            [1.1, 0.1, -0.2, 0.4, 0.9, 0.3],
            [0.8, -0.3, 0.2, 0.5, 0.6, -0.4],
        ] {
            let (v, jac, h) = gram_block(&face, &r, crate::ad::Want::Hessian(&[1.0]));
            let d: [Dual2SVec64<6>; 6] =
                std::array::from_fn(|i| Dual2SVec64::from_re(r[i]).derivative(i));
            let [o] = Direct(&face).eval(&d);
            let scale = o.re.abs().max(1e-3);
            assert!((v[0] - o.re).abs() < 1e-14 * scale, "{}: value", L::NAME);
            let g = o.v1.0.unwrap();
            for c in 0..6 {
                assert!(
                    (jac[(0, c)] - g[c]).abs() < 1e-12,
                    "{}: gradient {c}",
                    L::NAME
                );
            }
            let hd: SMatrix<f64, 6, 6> = o.v2.0.unwrap();
            assert!((h.unwrap() - hd).amax() < 1e-11, "{}: Hessian", L::NAME);
        }
    }

    /// Every law's face energy through the Gram invariants equals the
    /// same energy differentiated in the six coordinates. Fails with the
    /// invariants passed to `cauchy_green` in their own order
    /// (`[u·u, v·v, u·v]` for `[G11, G12, G22]`).
    #[test]
    fn face_energy_through_the_gram_invariants_equals_direct_differentiation() {
        check_law::<AreaLaw>();
        check_law::<StVenantKirchhoff>();
        check_law::<NeoHookean>();
        check_law::<Skalak>();
    }
}

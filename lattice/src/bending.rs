//! The lattice's bending interactions, registered in one place.
//!
//! Lives here: [`LatticeBending`] (the registry: one variant and one line
//! in [`LatticeBending::entry`] per interaction), [`BendingEntry`] (what an
//! interaction supplies: its term on a mesh, its stencils with unwrapped
//! reference positions for the moduli probes, its value kernel, and its
//! continuum limit as derived in its own file) and [`ProbeStencil`].
//!
//! Adding an interaction: write its file (a kernel and a [`latcon::energy::Term`])
//! with a `pub fn entry() -> BendingEntry`, add a variant here and its line
//! in `entry`. Scene keys, allowed values, the model, the moduli probes and
//! the derivative/orientation tests follow from [`LatticeBending::ALL`].
//!
//! Weights: every interaction's term is weighted by the lattice's bending
//! stiffness `kθ` (times a per-stencil factor: the angular springs take
//! the mesh's `rest.triplet_stiffness`, 1 on the paper's lattice), so
//! `k = kθ/(w²k_l)` keeps its meaning as the bending-to-stretching ratio;
//! the continuum moduli per `kθ` differ between interactions.

use latcon::energy::Term;
use latcon::mesh::LatticeMesh;

use crate::{angular_springs, dihedral_springs};

/// A registered lattice bending interaction.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum LatticeBending {
    /// Angular springs on straight triplets, `(kθ/2)(θ − π)²` (the paper's).
    #[default]
    Angular,
    /// Dihedral springs on hinges, `kθ(1 − n₁·n₂)` (Seung & Nelson 1988).
    Dihedral,
}

/// One stencil of an interaction as the moduli probes see it: its unwrapped
/// reference positions (in the kernel's vertex order) and its weight per
/// `kθ`.
#[derive(Debug, Clone, PartialEq)]
pub struct ProbeStencil {
    pub reference: Vec<[f64; 2]>,
    pub weight: f64,
}

/// A term with its weight per `kθ`.
pub type WeightedTerm = (f64, Box<dyn Term>);

/// What an interaction supplies.
pub struct BendingEntry {
    /// Scene name (`angular`, `dihedral`).
    pub name: &'static str,
    /// Name of its term in outputs.
    pub term_name: &'static str,
    /// Its terms on a mesh, each with its weight per `kθ` (one term per
    /// distinct weight).
    pub terms: fn(&LatticeMesh) -> Vec<WeightedTerm>,
    /// Its stencils for the probes.
    pub probe_stencils: fn(&LatticeMesh) -> Vec<ProbeStencil>,
    /// Value of one stencil at local positions (`3n`), per unit weight.
    pub kernel: fn(&[f64]) -> f64,
    /// The continuum limit on the equilateral lattice, derived in the
    /// interaction's file: `(μ/kθ, μ̄/kθ)` with the true area per point.
    pub continuum_limit: [f64; 2],
}

impl LatticeBending {
    /// Every registered interaction.
    pub const ALL: [LatticeBending; 2] = [LatticeBending::Angular, LatticeBending::Dihedral];

    /// The registration: one line per interaction.
    pub fn entry(self) -> BendingEntry {
        match self {
            LatticeBending::Angular => angular_springs::entry(),
            LatticeBending::Dihedral => dihedral_springs::entry(),
        }
    }

    /// Scene name.
    pub fn name(self) -> &'static str {
        self.entry().name
    }
}

impl std::str::FromStr for LatticeBending {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL
            .into_iter()
            .find(|b| b.name() == s)
            .ok_or_else(|| {
                let names: Vec<&str> = Self::ALL.iter().map(|b| b.name()).collect();
                format!(
                    "unknown lattice bending `{s}` (one of {})",
                    names.join(", ")
                )
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use latcon::energy::testing::check_stencil;
    use latcon::mesh::{mobius, periodic_patch};

    #[test]
    fn names_round_trip() {
        for b in LatticeBending::ALL {
            assert_eq!(b.name().parse::<LatticeBending>(), Ok(b));
        }
        assert!("bogus".parse::<LatticeBending>().is_err());
        // the message lists the registry's names, not a copy of them
        let e = "bogus".parse::<LatticeBending>().unwrap_err();
        for b in LatticeBending::ALL {
            assert!(e.contains(b.name()), "{e}");
        }
    }

    #[test]
    fn every_interaction_is_zero_flat_and_fd_correct_bent_on_the_mobius_band() {
        let mesh = mobius(4, 9, 0.5).unwrap();
        let t = latcon::embed::TwistedAnnulus::for_mesh(&mesh).unwrap();
        let x = latcon::embed::flatten(&latcon::embed::embed(&mesh, &t));
        for b in LatticeBending::ALL {
            let e = b.entry();
            let terms = (e.terms)(&mesh);
            assert!(!terms.is_empty(), "{}", e.name);
            for (_, term) in &terms {
                assert_eq!(term.name(), e.term_name);
                assert_eq!(term.role(), latcon::energy::TermRole::LatticeBending);
                for s in (0..term.n_stencils()).step_by(7) {
                    let local: Vec<f64> = term
                        .stencil(s)
                        .iter()
                        .flat_map(|&v| x[3 * v..3 * v + 3].to_vec())
                        .collect();
                    let r = check_stencil(term.as_ref(), s, &local, 0.5, 1e-8);
                    assert!(
                        r.gradient_error < 1e-6 && r.hessian_error < 1e-5,
                        "{}: {r:?}",
                        e.name
                    );
                }
            }
            // the probes' stencils, mapped by the identity, are at rest
            let probes = (e.probe_stencils)(&mesh);
            for p in &probes {
                let local: Vec<f64> = p.reference.iter().flat_map(|q| [q[0], q[1], 0.0]).collect();
                assert!((e.kernel)(&local).abs() < 1e-14, "{}", e.name);
            }
        }
    }

    #[test]
    fn every_interaction_is_invariant_under_flipping_faces_of_a_mobius_band() {
        // reverse the vertex order of every other face: a differently
        // oriented description of the same non-orientable surface
        let lm = mobius(4, 11, 0.5).unwrap();
        let mut faces = lm.mesh.faces().to_vec();
        let mut face_reference = lm.rest.face_reference.clone();
        for f in (0..faces.len()).step_by(2) {
            faces[f].reverse();
            face_reference[f].reverse();
        }
        let mesh = latcon::mesh::TriMesh::new(lm.n_vertices(), faces).unwrap();
        let rest = latcon::mesh::lattice_mesh::rest_state(
            &mesh,
            face_reference,
            lm.rest.triplet_reference.clone(),
        );
        let flipped = LatticeMesh {
            mesh,
            rest,
            ..lm.clone()
        };
        let t = latcon::embed::TwistedAnnulus::for_mesh(&lm).unwrap();
        let x = latcon::embed::flatten(&latcon::embed::embed(&lm, &t));
        for b in LatticeBending::ALL {
            let model = crate::LatticeModel::new(1.0, 0.3).with_bending(b);
            let ea = model.energy(&lm, crate::LatticeTerms::All);
            let eb = model.energy(&flipped, crate::LatticeTerms::All);
            let (mut ga, mut gb) = (vec![0.0; x.len()], vec![0.0; x.len()]);
            let va = ea.value_gradient(&x, &mut ga);
            let vb = eb.value_gradient(&x, &mut gb);
            assert!(
                va > 0.0 && (va - vb).abs() < 1e-13 * va,
                "{}: {va} {vb}",
                b.name()
            );
            let gmax = ga.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for (p, q) in ga.iter().zip(&gb) {
                assert!((p - q).abs() < 1e-12 * gmax, "{}", b.name());
            }
            // and the probes see the same stencils
            let pa = (b.entry().probe_stencils)(&lm).len();
            assert_eq!(pa, (b.entry().probe_stencils)(&flipped).len());
        }
    }

    #[test]
    fn probe_stencils_cover_every_term_stencil_on_a_periodic_patch() {
        let mesh = periodic_patch(4, 1.0).unwrap();
        for b in LatticeBending::ALL {
            let e = b.entry();
            let n: usize = (e.terms)(&mesh).iter().map(|(_, t)| t.n_stencils()).sum();
            assert_eq!((e.probe_stencils)(&mesh).len(), n, "{}", e.name);
        }
    }
}

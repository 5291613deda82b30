//! The registry of numerical checks: the single place a check is
//! registered, and the [`Check`] trait a check implements.
//!
//! Lives here: [`Check`] (from a check scene to results, check rows and a
//! report section), [`CheckEntry`] (the type-erased form the report, `latcon
//! run <check scene>` and scene validation use), [`CheckKind::ALL`] and
//! [`CheckKind::entry`], and the registered checks' `impl`s (their
//! computations live in `checks/`, their report sections in
//! [`super::checks`]).
//!
//! Adding a check: one file with its parameters (from the scene's `[check]`
//! keys), its computation returning [`CheckResult`]s, its section and an
//! `impl Check`; a `CheckKind` variant (scene name) and its line in
//! [`CheckKind::entry`]; and its built-in scene file. The report, `latcon
//! run`, `scenes` and scene validation then pick it up.

use serde::Serialize;

use super::dilatation::dilatation_section;
use super::graphene::graphene_section;
use super::helix::helix_section;
use super::inextensible::inextensible_section;
use super::moduli::moduli_section;
use super::scene::CheckScene;
use super::soft_mode::soft_mode_section;
use super::spec::CheckKind;
use crate::{dilatation, graphene, helix, inextensible, moduli, soft_mode, CheckResult, Summary};
use latcon::minimise::Method;
use latcon_lattice::LatticeTerms;
use latcon_report::Section;
use latcon_scene::mutant::Mutant;
use latcon_scene::MeshKind;

/// A numerical check.
pub trait Check {
    /// Everything it computed (serialised under `data.<name>` in the
    /// report's `results.json` and by `latcon run`).
    type Output: Serialize;
    /// Runs it with the sizes of `scene` (`quick`: its `[check.quick]`)
    /// on the model `mutant` makes wrong (`None`: the true model).
    fn run(scene: &CheckScene, quick: bool, mutant: Option<Mutant>)
        -> Result<Self::Output, String>;
    /// Its compared numbers.
    fn results(output: &Self::Output) -> &[CheckResult];
    /// Its report section.
    fn section(output: &Self::Output) -> Section;
}

/// What a check scene must be, for scene validation.
#[derive(Debug, Clone, Copy)]
pub struct Requirements {
    pub mesh: &'static [MeshKind],
    pub terms: &'static [LatticeTerms],
    /// The minimiser it needs (`None`: it evaluates without minimising).
    pub method: Option<Method>,
    /// The same in words, for the error message.
    pub what: &'static str,
    /// The `(min, max)` curvature range `r0/r` the check uses by default
    /// (its parameters' defaults), if it fits in curvature (validated
    /// against the fit's limits).
    pub curvatures: fn() -> Option<(f64, f64)>,
}

/// One run of a check, type-erased.
pub struct CheckRun {
    pub results: Vec<CheckResult>,
    pub section: Section,
    pub data: serde_json::Value,
}

/// A registered check.
pub struct CheckEntry {
    pub name: &'static str,
    pub run: fn(&CheckScene, bool, Option<Mutant>) -> Result<CheckRun, String>,
    pub requires: Requirements,
}

fn run_erased<C: Check>(
    scene: &CheckScene,
    quick: bool,
    mutant: Option<Mutant>,
) -> Result<CheckRun, String> {
    let out = C::run(scene, quick, mutant)?;
    Ok(CheckRun {
        results: C::results(&out).to_vec(),
        section: C::section(&out),
        data: serde_json::to_value(&out).map_err(|e| e.to_string())?,
    })
}

impl CheckKind {
    /// Every registered check, in the report's order.
    pub const ALL: [CheckKind; 6] = [
        CheckKind::Moduli,
        CheckKind::Helix,
        CheckKind::Dilatation,
        CheckKind::Graphene,
        CheckKind::SoftMode,
        CheckKind::InextensibleLimit,
    ];

    /// The registration: one line per check.
    pub fn entry(self) -> CheckEntry {
        match self {
            CheckKind::Moduli => entry::<ModuliCheck>("moduli", ModuliCheck::REQUIRES),
            CheckKind::Helix => entry::<HelixCheck>("helix", HelixCheck::REQUIRES),
            CheckKind::Dilatation => {
                entry::<DilatationCheck>("dilatation", DilatationCheck::REQUIRES)
            }
            CheckKind::Graphene => entry::<GrapheneCheck>("graphene", GrapheneCheck::REQUIRES),
            CheckKind::SoftMode => entry::<SoftModeCheck>("soft-mode", SoftModeCheck::REQUIRES),
            CheckKind::InextensibleLimit => {
                entry::<InextensibleCheck>("inextensible-limit", InextensibleCheck::REQUIRES)
            }
        }
    }
}

fn entry<C: Check>(name: &'static str, requires: Requirements) -> CheckEntry {
    CheckEntry {
        name,
        run: run_erased::<C>,
        requires,
    }
}

/// Runs the check a scene names and returns its results as JSON (the
/// check's output plus `summary`); a panic inside is an error.
pub fn run_check_scene(
    scene: &CheckScene,
    quick: bool,
    mutant: Option<Mutant>,
) -> Result<(CheckRun, serde_json::Value), String> {
    let entry = scene.check.kind.entry();
    let run = latcon_scene::panics::catch(|| (entry.run)(scene, quick, mutant))?;
    let json = serde_json::json!({
        "scene": scene.scene.name,
        "kind": entry.name,
        "quick": quick,
        "summary": Summary::of(&run.results),
        "results": run.data,
    });
    Ok((run, json))
}

/// The moduli probes and fit.
pub struct ModuliCheck;
impl ModuliCheck {
    const REQUIRES: Requirements = Requirements {
        mesh: &[MeshKind::Periodic],
        terms: &[LatticeTerms::All],
        method: None,
        what: "mesh.kind = periodic, model.terms = all, minimiser.method = none",
        curvatures: || {
            let d = moduli::ModuliParams::default();
            Some((d.min_curvature, d.max_curvature))
        },
    };
}
impl Check for ModuliCheck {
    type Output = moduli::ModuliResults;
    fn run(
        scene: &CheckScene,
        quick: bool,
        mutant: Option<Mutant>,
    ) -> Result<Self::Output, String> {
        moduli::try_run_with(&moduli::params(scene, quick), mutant)
    }
    fn results(o: &Self::Output) -> &[CheckResult] {
        &o.results
    }
    fn section(o: &Self::Output) -> Section {
        moduli_section(o)
    }
}

/// The helix test.
pub struct HelixCheck;
impl HelixCheck {
    const REQUIRES: Requirements = Requirements {
        mesh: &[MeshKind::Periodic],
        terms: &[LatticeTerms::BendingOnly],
        method: None,
        what: "mesh.kind = periodic, model.terms = bending-only, minimiser.method = none (prescribed embeddings)",
        curvatures: || {
            let d = helix::HelixParams::default();
            Some((d.min_curvature, d.max_curvature))
        },
    };
}
impl Check for HelixCheck {
    type Output = helix::HelixResults;
    fn run(
        scene: &CheckScene,
        quick: bool,
        mutant: Option<Mutant>,
    ) -> Result<Self::Output, String> {
        Ok(helix::run_with(&helix::HelixParams {
            mutant,
            ..helix::HelixParams::from_scene(scene, quick)
        }))
    }
    fn results(o: &Self::Output) -> &[CheckResult] {
        &o.results
    }
    fn section(o: &Self::Output) -> Section {
        helix_section(o)
    }
}

/// Dilatation convergence.
pub struct DilatationCheck;
impl DilatationCheck {
    const REQUIRES: Requirements = Requirements {
        mesh: &[MeshKind::Triangle, MeshKind::Rhombus],
        terms: &[LatticeTerms::SpringsOnly],
        method: Some(Method::Newton),
        what: "mesh.kind = triangle or rhombus (side = largest n), model.terms = springs-only, minimiser.method = newton (it relaxes the interior)",
        curvatures: || None,
    };
}
impl Check for DilatationCheck {
    type Output = dilatation::DilatationResults;
    fn run(
        scene: &CheckScene,
        quick: bool,
        mutant: Option<Mutant>,
    ) -> Result<Self::Output, String> {
        Ok(dilatation::run_with(&dilatation::DilatationParams {
            mutant,
            ..dilatation::DilatationParams::from_scene(scene, quick)
        }))
    }
    fn results(o: &Self::Output) -> &[CheckResult] {
        &o.results
    }
    fn section(o: &Self::Output) -> Section {
        dilatation_section(o)
    }
}

/// The graphene mapping.
pub struct GrapheneCheck;
impl GrapheneCheck {
    const REQUIRES: Requirements = Requirements {
        mesh: &[MeshKind::Periodic],
        terms: &[LatticeTerms::All],
        method: None,
        what: "mesh.kind = periodic, model.terms = all, minimiser.method = none",
        curvatures: || None,
    };
}
impl Check for GrapheneCheck {
    type Output = graphene::GrapheneResults;
    fn run(
        scene: &CheckScene,
        quick: bool,
        mutant: Option<Mutant>,
    ) -> Result<Self::Output, String> {
        Ok(graphene::run_with(
            &graphene::GrapheneParams::from_scene(scene, quick),
            mutant,
        ))
    }
    fn results(o: &Self::Output) -> &[CheckResult] {
        &o.results
    }
    fn section(o: &Self::Output) -> Section {
        graphene_section(o)
    }
}

/// The Möbius band's soft mode.
pub struct SoftModeCheck;
impl SoftModeCheck {
    const REQUIRES: Requirements = Requirements {
        mesh: &[MeshKind::Mobius],
        terms: &[LatticeTerms::All],
        method: Some(Method::Newton),
        what: "mesh.kind = mobius, model.terms = all, minimiser.method = newton (it minimises the `mobius` scene)",
        curvatures: || None,
    };
}
impl Check for SoftModeCheck {
    type Output = soft_mode::SoftModeResults;
    fn run(
        scene: &CheckScene,
        quick: bool,
        mutant: Option<Mutant>,
    ) -> Result<Self::Output, String> {
        soft_mode::run_with(&soft_mode::SoftModeParams {
            mutant,
            ..soft_mode::SoftModeParams::from_scene(scene, quick)
        })
    }
    fn results(o: &Self::Output) -> &[CheckResult] {
        &o.results
    }
    fn section(o: &Self::Output) -> Section {
        soft_mode_section(o)
    }
}

/// The lattice against the inextensible ribbon as `k → 0`.
pub struct InextensibleCheck;
impl InextensibleCheck {
    const REQUIRES: Requirements = Requirements {
        mesh: &[MeshKind::Mobius],
        terms: &[LatticeTerms::All],
        method: Some(Method::Newton),
        what: "mesh.kind = mobius, model.terms = all, minimiser.method = newton (it minimises the `mobius` and `mobius-ribbon` scenes)",
        curvatures: || None,
    };
}
impl Check for InextensibleCheck {
    type Output = inextensible::LimitResults;
    fn run(
        scene: &CheckScene,
        quick: bool,
        mutant: Option<Mutant>,
    ) -> Result<Self::Output, String> {
        inextensible::run_with(&inextensible::LimitParams {
            mutant,
            ..inextensible::LimitParams::from_scene(scene, quick)
        })
    }
    fn results(o: &Self::Output) -> &[CheckResult] {
        &o.results
    }
    fn section(o: &Self::Output) -> Section {
        inextensible_section(o)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_registered_check_has_a_builtin_scene_that_satisfies_its_requirements() {
        for kind in CheckKind::ALL {
            let e = kind.entry();
            assert_eq!(e.name, kind.as_str());
            let (c, _) = crate::scene::load_check_scene(e.name, &[]).unwrap();
            assert_eq!(c.check.kind, kind);
            let scene = &c.scene;
            assert!(e.requires.mesh.contains(&scene.mesh.kind), "{}", e.name);
            assert!(e.requires.terms.contains(&scene.model.terms), "{}", e.name);
            assert_eq!(e.requires.method, scene.minimiser.method, "{}", e.name);
        }
    }
}

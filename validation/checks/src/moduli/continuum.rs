//! The moduli check's continuum rows: the continuum model measured by the
//! lattice's probes (`latcon_moduli::continuum`: cylinders, sphere, saddles,
//! dilatation, shear, uniaxial stretch) for every registered bending
//! discretisation × every registered membrane law, against the moduli the
//! model was built with.
//!
//! Lives here: [`measure`] (the probes, on the model the check's mutant
//! makes: its weights through `latcon_scene::mutant::continuum_weights`,
//! as a scene run builds its continuum model), [`results`] (the counted
//! rows) and [`table`] (every model's measured moduli, for the section).
//!
//! The counted rows are the independent facts, not the pairs: the bending
//! terms and the membrane term of a model are separate terms of one
//! energy, so `μ` measured with the vertex discretisation is one fact
//! whatever law sits beside it. Hence `moduli.continuum.<discretisation>
//! .splay` / `.saddle-splay` (measured on that discretisation's model with
//! every law; the row shows the one farthest from the built value) and
//! `moduli.continuum.<law>.lambda` / `.shear` (the law's small-strain
//! Lamé constants, `MembraneLaw::small_strain_lame`, measured with every
//! discretisation, likewise the farthest). The table lists all pairs. A
//! law whose small-strain shear modulus is zero (the area law: `λ = μ_s`,
//! `μ_sh = 0`) has no counted shear row — no model it can be built as
//! changes that zero, so no mutant could fail it — its measured `μ_sh` is
//! in the table against 0. Tolerance: [`CONTINUUM_TOLERANCE`] (derived
//! where it is defined).

use latcon_fem::{BendingDiscretisation, ContinuumModel, StretchingLaw};
use latcon_moduli::continuum::{
    measure_continuum, ContinuumProbes, ModelBuilder, CONTINUUM_TOLERANCE,
};
use latcon_moduli::ModuliParams;
use latcon_report::{Datum, Table};
use latcon_scene::mutant::{continuum_weights, Mutant};

use crate::error::CheckError;
use crate::{CheckResult, ToleranceKind};

/// The probes of every discretisation × law, on the model `mutant` makes
/// (`None`: the model as declared).
pub(super) fn measure(
    p: &ModuliParams,
    mutant: Option<Mutant>,
) -> Result<Vec<ContinuumProbes>, CheckError> {
    let build: &ModelBuilder = &|mesh, spec| {
        let declared = spec.moduli.moduli(spec.k_l, spec.k_theta);
        ContinuumModel::build_with_weights(mesh, spec, continuum_weights(mutant, declared))
    };
    measure_with(p, build)
}

/// [`measure`] on the models `build` makes (tests pass wrong ones).
pub(super) fn measure_with(
    p: &ModuliParams,
    build: &ModelBuilder,
) -> Result<Vec<ContinuumProbes>, CheckError> {
    measure_continuum(p, build).map_err(|e| e.to_string().into())
}

/// `(measured, expected)` of one modulus of a probed model.
type Pick = fn(&ContinuumProbes) -> (f64, f64);

/// Of `models`, the one whose `pick` is farthest (relatively) from its
/// expectation: the row's measured value, expected value and model.
fn farthest<'a>(
    models: impl Iterator<Item = &'a ContinuumProbes>,
    pick: Pick,
) -> Option<(f64, f64, &'a ContinuumProbes)> {
    let dev = |(m, e): (f64, f64)| {
        let d = ((m - e) / e).abs();
        if d.is_nan() {
            f64::INFINITY
        } else {
            d
        }
    };
    models
        .map(|c| (pick(c), c))
        .max_by(|a, b| dev(a.0).total_cmp(&dev(b.0)))
        .map(|((m, e), c)| (m, e, c))
}

fn row(
    id: String,
    title: String,
    claim: String,
    worst: Option<(f64, f64, &ContinuumProbes)>,
    over: &str,
) -> Option<CheckResult> {
    let (measured, expected, c) = worst?;
    Some(
        CheckResult::compare(
            id,
            title,
            claim,
            expected,
            measured,
            CONTINUUM_TOLERANCE,
            ToleranceKind::Relative,
        )
        .with_note(format!(
            "the value farthest from the built one over {over} (this one: {} × {}); every pair is in the continuum table",
            c.bending.name(),
            c.stretching.name()
        )),
    )
}

/// The counted rows (module docs).
pub(super) fn results(models: &[ContinuumProbes]) -> Vec<CheckResult> {
    let mut out = Vec::new();
    for b in BendingDiscretisation::ALL {
        let name = b.name();
        let of = || models.iter().filter(move |c| c.bending == b);
        let over = "the membrane laws";
        out.extend(row(
            format!("moduli.continuum.{name}.splay"),
            format!("Continuum splay modulus μ, {name} discretisation, probed"),
            "the μ the model was built with (its H² term's weight 2μ), measured by the lattice's bending probes (cylinders, sphere, saddles)".into(),
            farthest(of(), |c| (c.measured.splay, c.expected.splay)),
            over,
        ));
        out.extend(row(
            format!("moduli.continuum.{name}.saddle-splay"),
            format!("Continuum saddle-splay modulus μ̄, {name} discretisation, probed"),
            "the μ̄ the model was built with (its K term's weight), measured by the same probes"
                .into(),
            farthest(of(), |c| (c.measured.saddle_splay, c.expected.saddle_splay)),
            over,
        ));
    }
    for law in StretchingLaw::ALL {
        let name = law.name();
        let of = || models.iter().filter(move |c| c.stretching == law);
        let over = "the bending discretisations";
        let claim = |what: &str| {
            format!(
                "the {what} of the law's small-strain limit (MembraneLaw::small_strain_lame, derived in fem/src/stretching/) \
                 of the moduli the model was built with, measured by the lattice's membrane probes (dilatation, shear, uniaxial)"
            )
        };
        out.extend(row(
            format!("moduli.continuum.{name}.lambda"),
            format!("Continuum membrane law {name}: small-strain λ, probed"),
            claim("Lamé constant λ (for the area law λ = μ_s)"),
            farthest(of(), |c| (c.measured.lame_lambda, c.expected.lame_lambda)),
            over,
        ));
        // a zero small-strain shear modulus is the law's form, not a
        // modulus (module docs): table only
        if of().all(|c| c.expected.shear != 0.0) {
            out.extend(row(
                format!("moduli.continuum.{name}.shear"),
                format!("Continuum membrane law {name}: small-strain μ_sh, probed"),
                claim("shear modulus μ_sh"),
                farthest(of(), |c| (c.measured.shear, c.expected.shear)),
                over,
            ));
        }
    }
    out
}

/// Every probed model's moduli, measured against built.
pub(super) fn table(models: &[ContinuumProbes]) -> Table {
    let mut rows = Vec::new();
    for c in models {
        let e = &c.expected;
        let m = &c.measured;
        for (symbol, measured, expected, residual) in [
            ("μ", m.splay, e.splay, c.bending_fit_residual),
            ("μ̄", m.saddle_splay, e.saddle_splay, c.bending_fit_residual),
            ("λ", m.lame_lambda, e.lame_lambda, c.membrane_fit_residual),
            ("μ_sh", m.shear, e.shear, c.membrane_fit_residual),
        ] {
            let deviation = if expected == 0.0 {
                measured.abs()
            } else {
                (measured / expected - 1.0).abs()
            };
            rows.push(vec![
                Datum::Text(c.bending.name().into()),
                Datum::Text(c.stretching.name().into()),
                Datum::Text(symbol.into()),
                measured.into(),
                expected.into(),
                deviation.into(),
                residual.into(),
            ]);
        }
    }
    Table {
        caption: format!(
            "Continuum model through the same probes: μ, μ̄ (bending probes) and the small-strain λ, μ_sh \
             (membrane probes) of every registered discretisation × law, against the moduli it was built with \
             (λ, μ_sh: the law's small-strain limit of them; the area law's is λ = μ_s, μ_sh = 0). Bulk \
             densities from the second difference of three rhombi (latcon-moduli `continuum`); relative \
             deviation (absolute where the built value is 0), tolerance {CONTINUUM_TOLERANCE:e}."
        ),
        columns: vec![
            "discretisation".into(),
            "law".into(),
            "modulus".into(),
            "measured".into(),
            "built".into(),
            "deviation".into(),
            "fit residual".into(),
        ],
        rows,
    }
}

#[cfg(test)]
mod tests {
    //! Each counted row fails under a wrong model that gets what it
    //! measures wrong, and only those rows fail: the wrong models are
    //! built here (weights or kernels other than declared), not mutants.

    use super::*;
    use latcon_fem::Moduli;

    /// Small sizes: the fewest angles the isotropy checks take.
    fn small() -> ModuliParams {
        ModuliParams {
            angles: crate::MIN_ANGLES,
            strains: latcon_moduli::MIN_STRAINS,
            ..ModuliParams::quick()
        }
    }

    /// The ids of the rows that fail on the models `build` makes, and the
    /// number of rows.
    fn failing(build: &ModelBuilder) -> (Vec<String>, usize) {
        let rows = results(&measure_with(&small(), build).unwrap());
        let ids = rows
            .iter()
            .filter(|r| r.verdict != crate::Verdict::Holds)
            .map(|r| r.id.clone())
            .collect();
        (ids, rows.len())
    }

    /// [`failing`] on the model weighted with `w` of its declared moduli.
    fn failing_weighted(w: fn(Moduli) -> Moduli) -> Vec<String> {
        let build: &ModelBuilder = &move |mesh, spec| {
            let declared = spec.moduli.moduli(spec.k_l, spec.k_theta);
            ContinuumModel::build_with_weights(mesh, spec, w(declared))
        };
        failing(build).0
    }

    fn ids(names: &[&str], rows: &[&str]) -> Vec<String> {
        names
            .iter()
            .flat_map(|n| {
                rows.iter()
                    .map(move |r| format!("moduli.continuum.{n}.{r}"))
            })
            .collect()
    }

    #[test]
    fn the_true_model_holds_every_row() {
        let (bad, n) = failing(&|m, s| ContinuumModel::build(m, s));
        assert!(bad.is_empty(), "{bad:?}");
        // per discretisation μ, μ̄; per law λ, and μ_sh where it is not 0
        let laws_with_shear = StretchingLaw::ALL
            .iter()
            .filter(|l| **l != StretchingLaw::Area)
            .count();
        assert_eq!(
            n,
            2 * BendingDiscretisation::ALL.len() + StretchingLaw::ALL.len() + laws_with_shear
        );
    }

    /// Wrong model: `H²` weighted with `2μ̄`, `K` with `μ` (the two bending
    /// moduli swapped). Every discretisation's μ and μ̄ rows fail.
    #[test]
    fn bending_rows_fail_with_the_bending_moduli_swapped() {
        let bad = failing_weighted(|m| Moduli {
            splay: m.saddle_splay,
            saddle_splay: m.splay,
            ..m
        });
        assert_eq!(
            bad,
            ids(&["vertex", "shape-operator"], &["splay", "saddle-splay"])
        );
    }

    /// Wrong model: the Gaussian term weighted `−μ̄`. The μ̄ rows fail, the
    /// μ rows hold (the cylinder has `K = 0`; the fit separates them).
    #[test]
    fn saddle_splay_rows_fail_with_the_gaussian_sign_flipped() {
        let bad = failing_weighted(|m| Moduli {
            saddle_splay: -m.saddle_splay,
            ..m
        });
        assert_eq!(bad, ids(&["vertex", "shape-operator"], &["saddle-splay"]));
    }

    /// Wrong model: `λ` and `μ_sh` swapped (the probed moduli have
    /// `λ ≠ μ_sh`). Every law that reads them fails both rows; the area
    /// law, built from `μ_s` alone, holds.
    #[test]
    fn lame_rows_fail_with_lambda_and_shear_swapped() {
        let bad = failing_weighted(|m| Moduli {
            lame_lambda: m.shear,
            shear: m.lame_lambda,
            ..m
        });
        assert_eq!(
            bad,
            ids(&["stvk", "neo-hookean", "skalak"], &["lambda", "shear"])
        );
    }

    /// Wrong model: the area modulus taken as the bulk modulus `λ + μ_sh`
    /// (`5√3k_l/8` for `√3k_l/2`). Only the area law's row fails.
    #[test]
    fn area_law_row_fails_with_the_bulk_modulus_for_the_area_modulus() {
        let bad = failing_weighted(|m| Moduli {
            area: m.lame_lambda + m.shear,
            ..m
        });
        assert_eq!(bad, ids(&["area"], &["lambda"]));
    }

    /// Wrong model: the area law's registration building the St Venant–
    /// Kirchhoff kernel (its small-strain λ is `√3k_l/4`, not `μ_s`). The
    /// area law's row fails.
    #[test]
    fn area_law_row_fails_with_the_st_venant_kirchhoff_kernel_in_its_place() {
        let build: &ModelBuilder = &|mesh, spec| {
            let mut s = spec.clone();
            if s.stretching == Some(StretchingLaw::Area) {
                s.stretching = Some(StretchingLaw::StVenantKirchhoff);
            }
            ContinuumModel::build(mesh, &s)
        };
        assert_eq!(failing(build).0, ids(&["area"], &["lambda"]));
    }

    /// The check's mutant reaches the probed model as it reaches a scene
    /// run's (`continuum_weights`), at the report's quick sizes: the rows
    /// each continuum-weight mutant fails (what `docs/mutants.md`'s counts
    /// gain from these rows), none under the others (no continuum weights;
    /// `continuum-reference-from-start` changes the rest shapes from a
    /// start state, which a probe has none of).
    #[test]
    fn the_continuum_weight_mutants_reach_the_probed_model() {
        let p = ModuliParams::quick();
        for m in Mutant::ALL {
            let bad: Vec<String> = results(&measure(&p, Some(m)).unwrap())
                .into_iter()
                .filter(|r| r.verdict != crate::Verdict::Holds)
                .map(|r| r.id)
                .collect();
            let discs = ["vertex", "shape-operator"];
            let lame_laws = ["stvk", "neo-hookean", "skalak"];
            let want = match m {
                // every row
                Mutant::ContinuumModuli => {
                    let mut all = ids(&discs, &["splay", "saddle-splay"]);
                    for law in StretchingLaw::ALL {
                        all.push(format!("moduli.continuum.{}.lambda", law.name()));
                        if law != StretchingLaw::Area {
                            all.push(format!("moduli.continuum.{}.shear", law.name()));
                        }
                    }
                    all
                }
                Mutant::GaussianSignFlipped => ids(&discs, &["saddle-splay"]),
                Mutant::ContinuumBendingModuliSwapped => ids(&discs, &["splay", "saddle-splay"]),
                Mutant::ContinuumShearAsAreaModulus => ids(&lame_laws, &["shear"]),
                _ => Vec::new(),
            };
            let (mut bad, mut want) = (bad, want);
            bad.sort();
            want.sort();
            assert_eq!(bad, want, "{m}");
        }
    }
}

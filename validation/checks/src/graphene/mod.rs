//! Graphene mapping (main text, "Graphene"; eqs. `areamodulus`,
//! `splaymoduli`, `klgraphene`, `kthetagraphene`, `eq:nondimParam_01`).
//!
//! The paper maps graphene onto the lattice: area modulus
//! `μ_a = Y/2(1+ν) ≥ 130 N/m`, so `k_l = 2μ_a/√3 ≥ 150 N/m`; bending modulus
//! `22·10⁻²⁰ N m`, so with `μ = 3√3kθ/2` it prints `kθ = 85·10⁻¹⁹ N m`; and
//! from `k = kθ/(w²k_l) ≤ 10⁻²` it concludes `w ≤ 2.4 nm` (about 10 unit
//! cells) and `L ≥ 2.4a nm`.
//!
//! Recomputed here, each number three ways where it applies — as printed,
//! recomputed with the paper's formulas, and with the moduli measured by
//! [`super::moduli`] — with a verdict for each printed value:
//!
//! * `Y/2(1+ν)` is the 2D *shear* modulus; the 2D area (bulk) modulus is
//!   `Y/2(1−ν)`. Checked on the lattice itself: with the measured `λ, μ_sh`
//!   (`Y = 4μ_sh(λ+μ_sh)/(λ+2μ_sh)`, `ν = λ/(λ+2μ_sh)`) the measured area
//!   modulus `μ_s` is `Y/2(1−ν)`, not `Y/2(1+ν)`.
//! * `kθ = 2·22·10⁻²⁰/(3√3) ≈ 8.5·10⁻²⁰ N m` with the paper's `μ`: the printed
//!   `85·10⁻¹⁹` is a factor 100 too large; with the measured
//!   `μ = 3√3kθ/4` it is `≈ 1.7·10⁻¹⁹ N m`.
//! * `k` decreases with `w`, so `k ≤ 10⁻²` needs `w ≥ √(kθ/(10⁻² k_l))`: a
//!   lower bound. The printed 2.4 nm is what the printed (too large) `kθ`
//!   gives; the arithmetically correct `kθ` gives about 0.24 nm, the
//!   measured moduli about 0.34 nm — one to one and a half unit cells.
//!
//! Inputs are explicit constants (overridable in the scene): `Y = 340 N/m`,
//! `ν = 0.17` (typical of the literature the paper cites: Kudin, Scuseria &
//! Yakobson 2001 give `C = 345 N/m`, `ν = 0.149`; Lee et al. 2008 measure
//! `340 N/m`; Lu & Huang 2009 report `ν ≈ 0.17` for small strains), the
//! paper's bending modulus `22·10⁻²⁰ N m` (`≈ 1.4 eV`), its bound
//! `μ_a ≥ 130 N/m`, the graphene lattice constant `0.246 nm` (for the unit
//! cell count) and the target `k = 10⁻²`.

mod section;
pub use section::graphene_section;

use crate::error::CheckError;
use std::time::Instant;

use latcon::SQRT3;
use serde::Serialize;

mod params;
use super::moduli::{self, ModuliParams};
use super::{CheckResult, ToleranceKind};
use crate::registry::{Check, Requirements};
use latcon_lattice::LatticeTerms;
use latcon_report::Section;
use latcon_scene::mutant::Mutant;
use latcon_scene::{MeshKind, Scene};
pub use params::GrapheneKeys;

/// 2D Young's modulus of graphene (N/m), typical literature value.
pub const YOUNG_MODULUS: f64 = 340.0;
/// 2D Poisson ratio of graphene, typical literature value.
pub const POISSON_RATIO: f64 = 0.17;
/// Bending modulus of graphene as the paper uses it (N m).
pub const BENDING_MODULUS: f64 = 22e-20;
/// The paper's lower bound on the area modulus (N/m).
pub const AREA_MODULUS_BOUND: f64 = 130.0;
/// Graphene lattice constant (m): the unit-cell width.
pub const LATTICE_CONSTANT: f64 = 0.246e-9;
/// Elementary charge (J/eV).
pub const ELECTRON_VOLT: f64 = 1.602_176_634e-19;

/// The paper's printed numbers.
pub mod printed {
    /// eq. `klgraphene` (N/m).
    pub const K_L: f64 = 150.0;
    /// eq. `kthetagraphene` (N m).
    pub const K_THETA: f64 = 85e-19;
    /// The width bound (m), printed as an upper bound.
    pub const WIDTH: f64 = 2.4e-9;
    /// "approximately 10 unit cells".
    pub const UNIT_CELLS: f64 = 10.0;
}

/// Parameters of the graphene check.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GrapheneParams {
    pub young_modulus: f64,
    pub poisson_ratio: f64,
    pub bending_modulus: f64,
    pub area_modulus_bound: f64,
    /// Target stretchability `k` (default 1e-2).
    pub target_stretchability: f64,
    /// Aspect ratio for the length bound (default π, the paper's smallest).
    pub aspect_ratio: f64,
    /// Sizes of the moduli measurement this check uses.
    pub moduli: ModuliParams,
}

impl Default for GrapheneParams {
    fn default() -> Self {
        Self {
            young_modulus: YOUNG_MODULUS,
            poisson_ratio: POISSON_RATIO,
            bending_modulus: BENDING_MODULUS,
            area_modulus_bound: AREA_MODULUS_BOUND,
            target_stretchability: 1e-2,
            aspect_ratio: std::f64::consts::PI,
            moduli: ModuliParams::quick(),
        }
    }
}

impl GrapheneParams {
    /// The quick variant is the same (the arithmetic is instant and the
    /// moduli measurement already uses the quick sizes).
    pub fn quick() -> Self {
        Self::default()
    }

    /// From a check scene: `model.stretchability` is the target `k`; the
    /// `[check]` keys override the inputs.
    pub fn from_keys(scene: &Scene, keys: &GrapheneKeys) -> Self {
        let d = Self::default();
        Self {
            young_modulus: keys.young_modulus.unwrap_or(d.young_modulus),
            poisson_ratio: keys.poisson_ratio.unwrap_or(d.poisson_ratio),
            bending_modulus: keys.bending_modulus.unwrap_or(d.bending_modulus),
            area_modulus_bound: keys.area_modulus_bound.unwrap_or(d.area_modulus_bound),
            target_stretchability: scene.model.stretchability,
            aspect_ratio: d.aspect_ratio,
            moduli: ModuliParams {
                side: scene.mesh.side.unwrap_or(d.moduli.side),
                ..d.moduli
            },
        }
    }
}

/// One line of the graphene table.
#[derive(Debug, Clone, Serialize)]
pub struct GrapheneRow {
    pub quantity: String,
    pub unit: String,
    /// As printed in the paper (NaN where it prints none).
    pub printed: f64,
    /// The paper's formulas, recomputed.
    pub recomputed: f64,
    /// With the measured lattice moduli (and, for `k_l`, the 2D bulk
    /// modulus `Y/2(1−ν)` of graphene).
    pub measured_moduli: f64,
    pub verdict: String,
}

/// Everything the graphene check computed.
#[derive(Debug, Clone, Serialize)]
pub struct GrapheneResults {
    pub params: GrapheneParams,
    /// Measured lattice coefficients: `μ/kθ`, `μ_s/k_l`, `λ/k_l`, `μ_sh/k_l`.
    pub splay_per_k_theta: f64,
    pub area_per_k_l: f64,
    pub lambda_per_k_l: f64,
    pub shear_per_k_l: f64,
    pub table: Vec<GrapheneRow>,
    pub results: Vec<CheckResult>,
    pub wall_time: f64,
}

/// Runs the graphene check (`quick` changes nothing: it is arithmetic plus
/// a quick moduli measurement).
pub fn run(quick: bool) -> GrapheneResults {
    run_with(
        &if quick {
            GrapheneParams::quick()
        } else {
            GrapheneParams::default()
        },
        None,
    )
}

/// Smallest width with `kθ/(w²k_l) ≤ k`.
fn width_bound(k_theta: f64, k_l: f64, k: f64) -> f64 {
    (k_theta / (k * k_l)).sqrt()
}

/// Runs the graphene check with explicit parameters, its moduli measured
/// on the lattice `mutant` makes wrong (`None`: the true lattice).
pub fn run_with(p: &GrapheneParams, mutant: Option<Mutant>) -> GrapheneResults {
    use ToleranceKind::Relative;
    let t0 = Instant::now();
    let m = moduli::run_with(
        &ModuliParams {
            k_l: 1.0,
            k_theta: 1.0,
            ..p.moduli.clone()
        },
        mutant,
    );
    let f = m.fitted;
    let (mu_kt, mus_kl, lam_kl, sh_kl) = (f.splay, f.area, f.lame_lambda, f.shear);
    let (y, nu, d, k) = (
        p.young_modulus,
        p.poisson_ratio,
        p.bending_modulus,
        p.target_stretchability,
    );

    // area modulus: the paper's formula (shear) vs the 2D bulk modulus
    let mu_a_paper = y / (2.0 * (1.0 + nu));
    let mu_a_bulk = y / (2.0 * (1.0 - nu));
    // lattice check of the formulas with the measured Lamé constants
    let y_lat = 4.0 * sh_kl * (lam_kl + sh_kl) / (lam_kl + 2.0 * sh_kl);
    let nu_lat = lam_kl / (lam_kl + 2.0 * sh_kl);

    // k_l
    let k_l_paper = 2.0 * p.area_modulus_bound / SQRT3;
    let k_l_measured_bound = p.area_modulus_bound / mus_kl;
    let k_l_bulk = mu_a_bulk / mus_kl;
    let k_l_shear = mu_a_paper / sh_kl;
    let k_l_young = y / y_lat;

    // kθ
    let k_theta_paper = 2.0 * d / (3.0 * SQRT3);
    let k_theta_measured = d / mu_kt;

    // width bounds (k_l at the paper's bound, 150 N/m, as the paper does)
    let w_printed_inputs = width_bound(printed::K_THETA, printed::K_L, k);
    let w_paper = width_bound(k_theta_paper, k_l_paper, k);
    let w_measured = width_bound(k_theta_measured, k_l_measured_bound, k);
    let w_measured_bulk = width_bound(k_theta_measured, k_l_bulk, k);
    // exponent of k in w: d ln k / d ln w
    let k_of_w = |w: f64| k_theta_measured / (w * w * k_l_measured_bound);
    let exponent = (k_of_w(2.0 * w_measured) / k_of_w(w_measured)).ln() / 2f64.ln();

    let nm = 1e9;
    let cells = |w: f64| w / LATTICE_CONSTANT;
    let row = |q: &str, unit: &str, printed: f64, rec: f64, meas: f64, verdict: &str| GrapheneRow {
        quantity: q.into(),
        unit: unit.into(),
        printed,
        recomputed: rec,
        measured_moduli: meas,
        verdict: verdict.into(),
    };
    // the verdict column, computed from the numbers in its row
    let agreement = |printed: f64, recomputed: f64, tol: f64| {
        let ratio = printed / recomputed;
        if (ratio - 1.0).abs() <= tol {
            format!("printed = recomputed within {:.0} %", 100.0 * tol)
        } else {
            format!("printed = {ratio:.3} × recomputed: does not follow from the paper's formula")
        }
    };
    let bound_verdict = if mu_a_paper >= p.area_modulus_bound {
        format!(
            "Y/2(1+ν) = {mu_a_paper:.1} ≥ {}: the bound holds for it, but Y/2(1+ν) is the shear modulus; the area modulus Y/2(1−ν) = {mu_a_bulk:.1}",
            p.area_modulus_bound
        )
    } else {
        format!(
            "Y/2(1+ν) = {mu_a_paper:.1} < {}: the bound fails for these inputs",
            p.area_modulus_bound
        )
    };
    let direction = if exponent < 0.0 {
        "k falls with w: a lower bound (w ≥), not the printed upper bound"
    } else {
        "k grows with w: an upper bound, as printed"
    };
    let table = vec![
        row(
            "area modulus μ_a (paper: Y/2(1+ν); bulk: Y/2(1−ν))",
            "N/m",
            p.area_modulus_bound,
            mu_a_paper,
            mu_a_bulk,
            &bound_verdict,
        ),
        row(
            "k_l (eq. klgraphene)",
            "N/m",
            printed::K_L,
            k_l_paper,
            k_l_bulk,
            &format!(
                "{}; k_l matching graphene's bulk modulus Y/2(1−ν): {k_l_bulk:.1}, its shear modulus: \
                 {k_l_shear:.1}, its Y: {k_l_young:.1} (lattice ν = {nu_lat:.3}, graphene ν = {nu})",
                agreement(printed::K_L, k_l_paper, 0.01)
            ),
        ),
        row(
            "kθ (eq. kthetagraphene)",
            "N m",
            printed::K_THETA,
            k_theta_paper,
            k_theta_measured,
            &format!(
                "{}; the measured μ gives {:.2} × the recomputed value",
                agreement(printed::K_THETA, k_theta_paper, 0.01),
                k_theta_measured / k_theta_paper
            ),
        ),
        row(
            "width bound for k ≤ 1e-2",
            "nm",
            printed::WIDTH * nm,
            w_paper * nm,
            w_measured * nm,
            &format!(
                "{}; {direction}; the printed kθ and k_l give {:.3} nm",
                agreement(printed::WIDTH, w_paper, 0.025),
                w_printed_inputs * nm
            ),
        ),
        row(
            "width bound in unit cells (0.246 nm)",
            "cells",
            printed::UNIT_CELLS,
            cells(w_paper),
            cells(w_measured),
            &format!(
                "{:.1} unit cells recomputed, {:.1} with the measured moduli",
                cells(w_paper),
                cells(w_measured)
            ),
        ),
        row(
            "length bound L ≥ a·w at a = π",
            "nm",
            printed::WIDTH * nm * p.aspect_ratio,
            w_paper * nm * p.aspect_ratio,
            w_measured * nm * p.aspect_ratio,
            &format!(
                "L = a w: L ≥ {:.3} nm with the measured moduli",
                w_measured * nm * p.aspect_ratio
            ),
        ),
    ];

    let results = vec![
        CheckResult::si_value(
            "graphene.k-theta-si",
            "kθ from the bending modulus, printed",
            "main eq. kthetagraphene: kθ = 85·10⁻¹⁹ N m (from eq. splaymoduli, μ = 3√3kθ/2)",
            printed::K_THETA,
            k_theta_paper,
            0.01,
            Relative,
        )
        .with_note(format!(
            "2·{d:e}/(3√3) = {k_theta_paper:.4e} N m: the printed value is {:.0}× too large",
            printed::K_THETA / k_theta_paper
        )),
        CheckResult::compare(
            "graphene.k-theta",
            "kθ from the bending modulus with the measured μ",
            "μ = 3√3kθ/4 (measured, docs/design.md §6.1): kθ = 4D/(3√3)",
            4.0 * d / (3.0 * SQRT3),
            k_theta_measured,
            1e-6,
            Relative,
        )
        .restating(
            "moduli.splay",
            "kθ = D/(μ/kθ): graphene's D over the μ/kθ that moduli.splay measures, a rescaling",
        )
        .with_note(format!(
            "D = {d:e} N m = {:.3} eV; kθ = {k_theta_measured:.4e} N m",
            d / ELECTRON_VOLT
        )),
        CheckResult::si_value(
            "graphene.width-direction-si",
            "Exponent d ln k / d ln w",
            "main text: k ≤ 1e-2 needs w ≤ 2.4 nm (an upper bound needs k to grow with w; +2 stands for any positive exponent)",
            2.0,
            exponent,
            1e-9,
            ToleranceKind::Absolute,
        )
        .with_note("k = kθ/(w²k_l) (eq. nondimParam_01) falls with w: k ≤ 1e-2 ⇔ w ≥ √(kθ/(1e-2 k_l))."),
        CheckResult::si_value(
            "graphene.width-si",
            "Width bound with the paper's own kθ formula",
            "main text: 2.4 nm",
            printed::WIDTH,
            w_paper,
            0.025,
            Relative,
        )
        .with_note(format!(
            "kθ = {k_theta_paper:.3e} N m, k_l = {k_l_paper:.1} N/m: w ≥ {:.3} nm = {:.2} unit cells \
             (a factor √100 = 10 below the printed value)",
            w_paper * nm,
            cells(w_paper)
        )),
        CheckResult::informational(
            "graphene.width-measured",
            "Width bound with the measured moduli (nm), against the paper's formulas",
            "k ≤ 1e-2 ⇔ w ≥ √(kθ/(1e-2 k_l)), kθ = 4D/(3√3), k_l = μ_a/(μ_s/k_l)",
            w_paper * nm,
            w_measured * nm,
        )
        .with_note(format!(
            "w ≥ {:.3} nm ({:.2} unit cells) at μ_a = 130 N/m; with the bulk modulus Y/2(1−ν): \
             w ≥ {:.3} nm. For k ≤ 1e-3: w ≥ {:.3} nm (widening, not narrowing, by √10). \
             Practically every graphene band has k ≤ 1e-2, so the paper's conclusion (nearly \
             developable shapes) holds a fortiori.",
            w_measured * nm,
            cells(w_measured),
            w_measured_bulk * nm,
            w_measured * nm * 10f64.sqrt()
        )),
    ];

    GrapheneResults {
        params: p.clone(),
        splay_per_k_theta: mu_kt,
        area_per_k_l: mus_kl,
        lambda_per_k_l: lam_kl,
        shear_per_k_l: sh_kl,
        table,
        results,
        wall_time: t0.elapsed().as_secs_f64(),
    }
}

/// The graphene mapping.
pub struct GrapheneCheck;
impl Check for GrapheneCheck {
    type Params = GrapheneKeys;
    type Output = GrapheneResults;
    const REQUIRES: Requirements = Requirements {
        mesh: &[MeshKind::Periodic],
        terms: &[LatticeTerms::All],
        method: None,
        what: "mesh.kind = periodic, model.terms = all, minimiser.method = none",
    };
    fn run(
        scene: &Scene,
        keys: &GrapheneKeys,
        _quick: bool,
        mutant: Option<Mutant>,
    ) -> Result<Self::Output, CheckError> {
        Ok(run_with(&GrapheneParams::from_keys(scene, keys), mutant))
    }
    fn results(o: &Self::Output) -> &[CheckResult] {
        &o.results
    }
    fn section(o: &Self::Output) -> Section {
        graphene_section(o)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_verdict_column_follows_the_inputs() {
        // Y = 200 N/m: Y/2(1+ν) = 85.5 < 130, the bound fails, and the
        // table says so (it said "holds" when the verdict was a fixed string)
        let r = run_with(
            &GrapheneParams {
                young_modulus: 200.0,
                ..GrapheneParams::default()
            },
            None,
        );
        assert!(
            r.table[0].verdict.contains("< 130: the bound fails"),
            "{}",
            r.table[0].verdict
        );
        // a misprinted k_l would not follow from the formula
        let r = run_with(
            &GrapheneParams {
                area_modulus_bound: 100.0,
                ..GrapheneParams::default()
            },
            None,
        );
        assert!(
            r.table[1].verdict.contains("does not follow"),
            "{}",
            r.table[1].verdict
        );
    }

    #[test]
    fn graphene_numbers() {
        let r = run(true);
        for c in &r.results {
            assert!(!c.is_failure(), "{c:?}");
        }
        let get = |id: &str| r.results.iter().find(|c| c.id == id).unwrap();
        // the paper's own formula: kθ = 2·22e-20/(3√3) = 8.4675e-20 N m
        assert!((get("graphene.k-theta-si").measured - 8.4675e-20).abs() < 1e-23);
        assert!(get("graphene.k-theta-si").is_erratum);
        // the correct bound is ten times smaller (√100)
        let w = get("graphene.width-si").measured;
        assert!((w - 0.2376e-9).abs() < 0.0005e-9, "{w}");
        assert!(get("graphene.width-si").is_erratum);
        // measured moduli: kθ twice the paper's formula, w √2 larger
        assert!((get("graphene.k-theta").measured / 8.4675e-20 - 2.0).abs() < 1e-4);
        let wm = get("graphene.width-measured").measured;
        assert!((wm / (w * 1e9) - 2f64.sqrt()).abs() < 1e-5, "{wm}");
        // the table's verdicts come from its numbers
        assert!(
            r.table[0].verdict.contains("145.3 ≥ 130"),
            "{}",
            r.table[0].verdict
        );
        assert!(r.table[1].verdict.starts_with("printed = recomputed"));
        assert!(
            r.table[2]
                .verdict
                .contains("printed = 100.380 × recomputed"), // 85e-19 / (2·22e-20/(3√3)) = 100.380
            "{}",
            r.table[2].verdict
        );
        assert!(
            r.table[3].verdict.contains("a lower bound"),
            "{}",
            r.table[3].verdict
        );
    }
}

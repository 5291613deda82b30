//! Numerical checks of the SI's lattice → continuum claims (docs/design.md §6.1, §9).
//!
//! Lives here: the result types every check reports ([`CheckResult`],
//! [`Verdict`], [`ToleranceKind`], [`Series`]), the scene dispatcher
//! [`run_check_scene`], and one check per file:
//!
//! * [`moduli`] — lattice energies on prescribed deformations of a periodic
//!   patch (cylinders, spheres, saddles, dilatation, shear, uniaxial
//!   stretch, the isolated triangle) and the constrained least-squares fit
//!   of `μ, μ̄, λ, μ_sh` (SI eqs. `eq:EBcurv04`, `eq:moduli01`, `k_l_mu_s`,
//!   `k_l_mu_s_1`);
//! * [`helix`] — the helix test (SI eqs. `nrg`–`EL`): isotropy in `φ`,
//!   convergence in `r0/r`, free edges;
//! * [`dilatation`] — `μ̃_s(n, ε)` of triangle patches and rhombi (SI eq.
//!   `eq:lammps_mu_s_nd`, Fig. `fig:numValBulk01`), uniform and relaxed;
//! * [`graphene`] — the main text's graphene numbers (eqs. `klgraphene`,
//!   `kthetagraphene`, the width bound);
//! * [`soft_mode`] — the Möbius band's near-zero non-rigid Hessian mode:
//!   is it material sliding, and does it vanish with resolution;
//! * [`inextensible`] — the lattice Möbius band against the inextensible
//!   ribbon as `k → 0` (issue 14): ratios, fitted exponent, conclusion.
//!
//! Helpers: [`params`] (a check's `[check]` keys as its own type; the keys
//! several checks share),
//! [`fit`] (clarabel QP least squares, small dense least squares),
//! [`probe`] (stencil-local energies of maps of the plane),
//! [`fixed_dofs`] (an [`Objective`](latcon::minimise::Objective) adapter
//! that holds some degrees of freedom fixed).
//!
//! Philosophy: every SI formula is a hypothesis. A check measures, and
//! compares the measurement with the expectation *we* assert (a closed form
//! derived here, with the derivation in the doc comment). Where the SI's
//! printed value disagrees with the measurement, the check reports two
//! entries: the SI value as an **erratum** (`is_erratum = true`, verdict
//! `Fails`; the report lists it under errata and does not count it as a
//! suite failure) and the corrected expectation, which passes.

pub mod dilatation;
pub mod error;
pub use latcon_moduli::{fit, probe};
pub mod fixed_dofs;
pub mod graphene;
pub mod helix;
pub mod inextensible;
pub mod moduli;
pub mod params;
pub mod prose;
pub mod registry;
pub mod scene;
pub mod scene_checks;
pub mod sections;
pub mod soft_mode;

use serde::{Deserialize, Serialize};

use self::scene::CheckScene;

/// How a tolerance is applied.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ToleranceKind {
    /// `|measured − expected| ≤ tolerance · |expected|`.
    Relative,
    /// `|measured − expected| ≤ tolerance`.
    Absolute,
}

/// What a comparison says about the claim: the report kit's one verdict
/// type (holds / fails / inconclusive — the last when no pass/fail
/// statement is possible: a qualitative claim, or a non-finite measurement).
pub use latcon_report::Verdict;

/// Whether a result counts as an independent fact (the report kit's
/// type): counted, informational, or derived from a counted result.
pub use latcon_report::Standing;

/// One compared number: what was claimed, what was measured, the verdict.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CheckResult {
    /// Stable identifier, `check.quantity` (e.g. `moduli.splay`).
    pub id: String,
    pub title: String,
    /// What the SI/paper says, with its equation label, or the derivation
    /// the expectation comes from.
    pub claim: String,
    pub expected: f64,
    pub measured: f64,
    /// Relative unless `tolerance_kind` says otherwise.
    pub tolerance: f64,
    pub tolerance_kind: ToleranceKind,
    /// True iff the verdict is `Holds`.
    pub pass: bool,
    pub verdict: Verdict,
    pub note: String,
    /// The SI-printed value disagreeing with the measurement: listed under
    /// errata, not counted as a suite failure.
    #[serde(default)]
    pub is_erratum: bool,
    /// Counted, informational (set by [`informational`](Self::informational)),
    /// or derived from a counted result ([`restating`](Self::restating)).
    #[serde(default)]
    pub standing: Standing,
}

impl CheckResult {
    /// Compares `measured` with `expected` under the tolerance: `Holds` or
    /// `Fails` (`Inconclusive` when either is not finite).
    pub fn compare(
        id: impl Into<String>,
        title: impl Into<String>,
        claim: impl Into<String>,
        expected: f64,
        measured: f64,
        tolerance: f64,
        tolerance_kind: ToleranceKind,
    ) -> Self {
        let mut r = Self {
            id: id.into(),
            title: title.into(),
            claim: claim.into(),
            expected,
            measured,
            tolerance,
            tolerance_kind,
            pass: false,
            verdict: Verdict::Inconclusive,
            note: String::new(),
            is_erratum: false,
            standing: Standing::Counted,
        };
        if expected.is_finite() && measured.is_finite() {
            let ok = r.deviation() <= tolerance;
            r.pass = ok;
            r.verdict = if ok { Verdict::Holds } else { Verdict::Fails };
        }
        r
    }

    /// A value the SI prints: compared like [`compare`](Self::compare);
    /// if the measurement disagrees, the entry is marked as an erratum.
    pub fn si_value(
        id: impl Into<String>,
        title: impl Into<String>,
        claim: impl Into<String>,
        si_value: f64,
        measured: f64,
        tolerance: f64,
        tolerance_kind: ToleranceKind,
    ) -> Self {
        let mut r = Self::compare(
            id,
            title,
            claim,
            si_value,
            measured,
            tolerance,
            tolerance_kind,
        );
        r.is_erratum = r.verdict == Verdict::Fails;
        r
    }

    /// A number reported for reading, with no pass/fail statement
    /// (qualitative claims); `expected` is the reference it is read
    /// against, `tolerance` is 0. Keep both finite: the JSON has no NaN.
    pub fn informational(
        id: impl Into<String>,
        title: impl Into<String>,
        claim: impl Into<String>,
        expected: f64,
        measured: f64,
    ) -> Self {
        Self {
            id: id.into(),
            title: title.into(),
            claim: claim.into(),
            expected,
            measured,
            tolerance: 0.0,
            tolerance_kind: ToleranceKind::Absolute,
            pass: false,
            verdict: Verdict::Inconclusive,
            note: String::new(),
            is_erratum: false,
            standing: Standing::Informational,
        }
    }

    /// A counted check that cannot decide on this data (its note says
    /// why, e.g. at this resolution): inconclusive, but an independent
    /// fact of the report, unlike [`CheckResult::informational`].
    /// `expected` and `measured` as there (finite).
    pub fn undecided(
        id: impl Into<String>,
        title: impl Into<String>,
        claim: impl Into<String>,
        expected: f64,
        measured: f64,
    ) -> Self {
        Self {
            standing: Standing::Counted,
            ..Self::informational(id, title, claim, expected, measured)
        }
    }

    /// A bound: `Holds` iff `measured ≤ bound` (`at_most`) or `measured ≥
    /// bound` (not `at_most`); `Inconclusive` when either is not finite.
    fn bounded(
        id: impl Into<String>,
        title: impl Into<String>,
        claim: impl Into<String>,
        bound: f64,
        measured: f64,
        at_most: bool,
    ) -> Self {
        let mut r = Self::compare(
            id,
            title,
            claim,
            bound,
            measured,
            0.0,
            ToleranceKind::Absolute,
        );
        if bound.is_finite() && measured.is_finite() {
            let ok = if at_most {
                measured <= bound
            } else {
                measured >= bound
            };
            r.pass = ok;
            r.verdict = if ok { Verdict::Holds } else { Verdict::Fails };
        }
        r.with_note(if at_most {
            "an upper bound: holds when measured ≤ expected"
        } else {
            "a lower bound: holds when measured ≥ expected"
        })
    }

    /// An upper bound: holds iff `measured ≤ bound`.
    pub fn at_most(
        id: impl Into<String>,
        title: impl Into<String>,
        claim: impl Into<String>,
        bound: f64,
        measured: f64,
    ) -> Self {
        Self::bounded(id, title, claim, bound, measured, true)
    }

    /// A lower bound: holds iff `measured ≥ bound`.
    pub fn at_least(
        id: impl Into<String>,
        title: impl Into<String>,
        claim: impl Into<String>,
        bound: f64,
        measured: f64,
    ) -> Self {
        Self::bounded(id, title, claim, bound, measured, false)
    }

    /// Marks the result as an algebraic function of the counted result
    /// `restates` (shown under it with `algebra`, not counted).
    pub fn restating(mut self, restates: impl Into<String>, algebra: impl Into<String>) -> Self {
        self.standing = Standing::Derived {
            restates: restates.into(),
            algebra: algebra.into(),
        };
        self
    }

    /// Sets the note.
    pub fn with_note(mut self, note: impl Into<String>) -> Self {
        self.note = note.into();
        self
    }

    /// `|measured − expected|`, divided by `|expected|` for relative
    /// tolerances (plain difference when `expected = 0`).
    pub fn deviation(&self) -> f64 {
        let d = (self.measured - self.expected).abs();
        match self.tolerance_kind {
            ToleranceKind::Relative if self.expected != 0.0 => d / self.expected.abs(),
            _ => d,
        }
    }

    /// `measured / expected`.
    pub fn ratio(&self) -> f64 {
        self.measured / self.expected
    }

    /// A failure of the suite: `Fails` and not an erratum.
    pub fn is_failure(&self) -> bool {
        self.verdict == Verdict::Fails && !self.is_erratum
    }
}

/// A chart series: `y(x)` with labels.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Series {
    /// Stable identifier (`helix.isotropy-spread`).
    pub id: String,
    /// Legend label.
    pub label: String,
    pub x_label: String,
    pub y_label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
}

impl Series {
    pub fn new(
        id: impl Into<String>,
        label: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        x: Vec<f64>,
        y: Vec<f64>,
    ) -> Self {
        assert_eq!(x.len(), y.len(), "series x and y differ in length");
        Self {
            id: id.into(),
            label: label.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x,
            y,
        }
    }
}

/// Counts over a list of results: the verdicts of the independent facts,
/// and how many are not counted, as the report's summary does. A derived
/// result counts as derived when the result it restates is in the same
/// list (`latcon run graphene` alone: its `k_θ` restates `moduli.splay`,
/// which that run does not have, so there it is a fact of its own).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Summary {
    pub holds: usize,
    /// `Fails` and not an erratum: suite failures.
    pub failures: usize,
    /// SI values the measurement contradicts.
    pub errata: usize,
    pub inconclusive: usize,
    /// Restatements of counted results (not counted).
    #[serde(default)]
    pub derived: usize,
    /// Numbers for reading, with no verdict (not counted).
    #[serde(default)]
    pub informational: usize,
}

impl Summary {
    pub fn of(results: &[CheckResult]) -> Self {
        let mut s = Summary::default();
        let present = |id: &str| results.iter().any(|r| r.id == id);
        for r in results {
            match &r.standing {
                Standing::Counted => {}
                Standing::Derived { restates, .. } if present(restates) => {
                    s.derived += 1;
                    continue;
                }
                Standing::Derived { .. } => {}
                Standing::Informational => {
                    s.informational += 1;
                    continue;
                }
            }
            match r.verdict {
                Verdict::Holds => s.holds += 1,
                Verdict::Inconclusive => s.inconclusive += 1,
                Verdict::Fails if r.is_erratum => s.errata += 1,
                Verdict::Fails => s.failures += 1,
            }
        }
        s
    }
}

/// Runs the check a scene names (`[check] kind = …`) and returns its
/// results as JSON (the check's own results struct, serialised, plus
/// `summary`).
///
/// `quick` selects the reduced sizes (`[check.quick]`) for a report that
/// takes at most about a minute.
///
/// A panic inside a check is returned as an error (`panic: …`), as the
/// sweep runner does for its cases: `latcon run` then exits 1 with the
/// message instead of aborting with 101.
pub fn run_check_scene(scene: &CheckScene, quick: bool) -> Result<serde_json::Value, String> {
    registry::run_check_scene(scene, quick, None)
        .map(|(_, json)| json)
        .map_err(String::from)
}

/// Fewest lattice angles an isotropy check compares (moduli: cylinders,
/// saddles, shear, uniaxial stretch; helix: the energy over `φ`). Each takes
/// the spread `(max − min)/|mean|` of a coefficient over the angles: with
/// one angle nothing is compared (the spread is 0, a pass by construction)
/// and with two it is a single difference, so at least three. Scene
/// validation enforces it; [`isotropy`] reports fewer as inconclusive.
pub const MIN_ANGLES: usize = 3;

/// `(max − min)/|mean|` of `values`; `None` with fewer than
/// [`MIN_ANGLES`] values (no spread to take).
pub(crate) fn spread(values: &[f64]) -> Option<f64> {
    if values.len() < MIN_ANGLES {
        return None;
    }
    let max = values.iter().copied().fold(f64::MIN, f64::max);
    let min = values.iter().copied().fold(f64::MAX, f64::min);
    let mean = values.iter().sum::<f64>() / values.len() as f64;
    Some((max - min) / mean.abs())
}

/// An isotropy result: the [`spread`] of `values` over the lattice angles
/// against 0 within `tolerance` (absolute), or, with fewer than
/// [`MIN_ANGLES`] angles, inconclusive with a note saying nothing was
/// compared.
pub(crate) fn isotropy(
    id: &str,
    title: &str,
    claim: &str,
    values: &[f64],
    tolerance: f64,
) -> CheckResult {
    match spread(values) {
        Some(s) => CheckResult::compare(id, title, claim, 0.0, s, tolerance, ToleranceKind::Absolute),
        None => CheckResult::informational(id, title, claim, 0.0, 0.0).with_note(format!(
            "{} lattice angle(s): no spread to compare (an isotropy check needs at least {MIN_ANGLES})",
            values.len()
        )),
    }
}

pub(crate) use latcon_moduli::geometric;

/// Slope of the least-squares line through `(ln x, ln y)`: the observed
/// order of `y ~ C xᵖ`.
pub(crate) fn log_log_slope(x: &[f64], y: &[f64]) -> f64 {
    let lx: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = y.iter().map(|v| v.abs().ln()).collect();
    let n = lx.len() as f64;
    let mx = lx.iter().sum::<f64>() / n;
    let my = ly.iter().sum::<f64>() / n;
    let sxy: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = lx.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

#[cfg(test)]
mod tests;

//! The sentences and chart points beside the verdicts (issue 14 items 3
//! and 4): the ruling-angle comparison, the continuum, speed against
//! accuracy, and the published energy's conversion and comparison
//! ([`PublishedComparison`], its verdict from its numbers) — pure functions of
//! the measured points, tested on synthetic data (`tests`). The mask
//! threshold they report is declared with the verdicts
//! ([`super::verdicts::RULING_MASK_CURVATURE`]).

use super::rulings::RulingComparison;
use super::verdicts::RULING_MASK_CURVATURE;
use super::{AspectLimit, LatticePoint, LimitParams};

/// The ruling comparison at the smallest `k` of the coarse series: the
/// point of `a` at `k_min` and at the largest `k`.
fn ruling_ends(a: &AspectLimit, k_min: f64) -> Option<(f64, &RulingComparison, &RulingComparison)> {
    let at = |k: f64| {
        a.points
            .iter()
            .find(|q| q.stretchability == k && q.converged)
            .and_then(|q| q.rulings_wunderlich.as_ref())
    };
    let first = a.points.first()?.stretchability;
    Some((first, at(first)?, at(k_min)?))
}

/// The ruling-angle sentence (empty without comparisons): the rms at the
/// smallest `k` per `a`, whether it fell from the largest `k`, where the
/// largest difference sits, and which ribbon is closer.
pub fn ruling_conclusion(params: &LimitParams, aspects: &[AspectLimit]) -> String {
    let Some(&k_min) = params.stretchabilities.last() else {
        return String::new();
    };
    let ends: Vec<(&AspectLimit, f64, &RulingComparison, &RulingComparison)> = aspects
        .iter()
        .filter_map(|a| ruling_ends(a, k_min).map(|(k0, r0, r1)| (a, k0, r0, r1)))
        .collect();
    if ends.is_empty() {
        return String::new();
    }
    let deg = 180.0 / std::f64::consts::PI;
    let per_a = ends
        .iter()
        .map(|(a, _, _, r)| format!("{:.2}° at a = {}", r.rms * deg, a.label))
        .collect::<Vec<_>>()
        .join(", ");
    let falls: Vec<&str> = ends
        .iter()
        .filter(|(_, _, r0, r1)| r1.rms < r0.rms)
        .map(|(a, ..)| a.label.as_str())
        .collect();
    let k0 = ends[0].1;
    let trend = if falls.len() == ends.len() {
        format!("smaller than at k = {k0:.0e} at every a")
    } else if falls.is_empty() {
        format!("not smaller than at k = {k0:.0e} at any a")
    } else {
        format!(
            "smaller than at k = {k0:.0e} only at a = {}",
            falls.join(", ")
        )
    };
    let masked: usize = ends.iter().map(|(.., r)| r.masked).sum();
    let total: usize = ends.iter().map(|(.., r)| r.masked + r.compared).sum();
    let mut s = format!(
        " Ruling angle (lattice against the Wunderlich ribbon, after alignment, {masked} of {total} centreline \
         points masked where |κ| < {RULING_MASK_CURVATURE} max|κ|): rms {per_a} at k = {k_min:.0e}, {trend}."
    );
    // the smallest rms over the k series, per a, where it is not at k_min
    let lowest: Vec<String> = ends
        .iter()
        .filter_map(|(a, ..)| {
            a.points
                .iter()
                .filter(|q| q.converged)
                .filter_map(|q| Some((q.stretchability, q.rulings_wunderlich.as_ref()?.rms)))
                .min_by(|x, y| x.1.total_cmp(&y.1))
                .filter(|(k, _)| *k != k_min)
                .map(|(k, r)| format!("{} ({:.2}° at k = {k:.0e})", a.label, r * deg))
        })
        .collect();
    if !lowest.is_empty() {
        s += &format!(
            " It is not smallest at the smallest k for a = {}.",
            lowest.join(", ")
        );
    }
    let refined: Vec<(&str, f64, f64)> = ends
        .iter()
        .filter_map(|(a, .., r)| {
            let (f, _) = a.fine.as_ref()?;
            Some((a.label.as_str(), r.rms, f.rulings_wunderlich.as_ref()?.rms))
        })
        .collect();
    if !refined.is_empty() {
        let lower = refined.iter().filter(|(_, c, f)| f < c).count();
        s += &format!(
            " Refining m = {} → {} {} it ({}).",
            params.rows,
            params.fine_rows,
            if lower == refined.len() {
                "lowers"
            } else if lower == 0 {
                "does not lower"
            } else {
                "lowers only in part"
            },
            refined
                .iter()
                .map(|(l, c, f)| format!("{l}: {:.2}° → {:.2}°", c * deg, f * deg))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let from: Vec<f64> = ends.iter().map(|(.., r)| r.worst_from_inflection).collect();
    let (lo, hi) = from
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), d| {
            (l.min(*d), h.max(*d))
        });
    s += &format!(
        " Where it fails: the largest differences ({}) sit {lo:.3}–{hi:.3} L from the ribbon's nearest inflection (a \
         local minimum of its |κ|), where the ribbon's |κ| is {} × its maximum.",
        ends.iter()
            .map(|(.., r)| format!("{:.0}°", r.max * deg))
            .collect::<Vec<_>>()
            .join(", "),
        ends.iter()
            .map(|(.., r)| format!("{:.2}", r.worst_curvature))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let pairs: Vec<(&str, f64, f64)> = aspects
        .iter()
        .filter_map(|a| {
            let q = a
                .points
                .iter()
                .find(|q| q.stretchability == k_min && q.converged)?;
            let (w, s) = (q.rulings_wunderlich.as_ref()?, q.rulings_sadowsky.as_ref()?);
            Some((a.label.as_str(), w.rms, s.rms))
        })
        .collect();
    let closer_s: Vec<&str> = pairs
        .iter()
        .filter(|(_, w, s)| s < w)
        .map(|(l, ..)| *l)
        .collect();
    if closer_s.is_empty() && !pairs.is_empty() {
        s += " The Wunderlich ribbon's rulings are the closer at every a compared.";
    } else if !closer_s.is_empty() {
        s += &format!(
            " The Sadowsky ribbon's rulings are the closer at a = {}.",
            closer_s.join(", ")
        );
    }
    s
}

/// One model's point on the speed-vs-accuracy chart at the smallest `k`.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedPoint {
    pub label: String,
    /// `"lattice"`, `"continuum"` or `"ribbon"`.
    pub group: &'static str,
    /// Wall time (s) of the runs it needs.
    pub seconds: f64,
    pub psi_b_over_k: f64,
    /// `|Ψ_b/k / Ψ_ref − 1|`, `Ψ_ref` the converged fine lattice's.
    pub error: f64,
}

/// The speed-vs-accuracy points of one `a` at the smallest `k`: the
/// reference is the fine lattice (`m_fine`, converged); against it, the
/// coarse lattice, the continuum, and the ribbons at the fine mesh's `a`
/// (Sadowsky at `N`, its limit `S∞` (`N` and `2N` runs), the Wunderlich
/// limit `W∞` (those and the `N`-node Wunderlich run at the coarse `a`,
/// whose factor it uses)). Empty without a converged reference.
pub fn speed_points(a: &AspectLimit, k_min: f64) -> Vec<SpeedPoint> {
    let Some((reference, ribbon)) = a.fine.as_ref().filter(|(q, _)| q.converged) else {
        return Vec::new();
    };
    let psi = reference.psi_b_over_k;
    let err = |v: f64| (v / psi - 1.0).abs();
    let mut out = Vec::new();
    let sheet = |q: &LatticePoint, group: &'static str| SpeedPoint {
        label: format!("{group} m = {}", q.rows),
        group,
        seconds: q.seconds,
        psi_b_over_k: q.psi_b_over_k,
        error: err(q.psi_b_over_k),
    };
    if let Some(q) = a
        .points
        .iter()
        .find(|q| q.stretchability == k_min && q.converged)
    {
        out.push(sheet(q, "lattice"));
    }
    if let Some(q) = a.continuum.as_ref().filter(|q| q.converged) {
        out.push(sheet(q, "continuum"));
    }
    let both = ribbon.seconds_sadowsky + ribbon.seconds_sadowsky_fine;
    let w_run = a.ribbon.seconds_wunderlich.unwrap_or(f64::NAN);
    for (label, seconds, v) in [
        (
            format!("Sadowsky N = {}", ribbon.nodes),
            ribbon.seconds_sadowsky,
            ribbon.sadowsky,
        ),
        ("Sadowsky S∞".to_string(), both, ribbon.sadowsky_limit),
        (
            "Wunderlich W∞".to_string(),
            both + w_run,
            ribbon.wunderlich_limit,
        ),
    ] {
        out.push(SpeedPoint {
            label,
            group: "ribbon",
            seconds,
            psi_b_over_k: v,
            error: err(v),
        });
    }
    out
}

/// The continuum sentence (empty where none was run).
pub fn continuum_conclusion(aspects: &[AspectLimit]) -> String {
    let parts: Vec<String> = aspects
        .iter()
        .filter_map(|a| {
            let c = a.continuum.as_ref()?;
            let lattice = a
                .points
                .iter()
                .find(|q| q.stretchability == c.stretchability)?;
            Some(format!(
                "at a = {}, m = {}, k = {:.0e} its Ψ_b/k is {:.4} of the Wunderlich ribbon's ({}converged, {:.0} s; \
                 the lattice there {:.4})",
                a.label,
                c.rows,
                c.stretchability,
                c.ratio_wunderlich,
                if c.converged { "" } else { "not " },
                c.seconds,
                lattice.ratio_wunderlich
            ))
        })
        .collect();
    if parts.is_empty() {
        String::new()
    } else {
        format!(
            " The continuum shell (lattice-exact moduli): {}.",
            parts.join("; ")
        )
    }
}

/// The speed sentence: per `a`, the ribbon `W∞`'s error and cost against
/// the coarse lattice's, both against the fine lattice.
pub fn speed_conclusion(params: &LimitParams, aspects: &[AspectLimit]) -> String {
    let k = params.stretchabilities.last().copied().unwrap_or(f64::NAN);
    let parts: Vec<String> = aspects
        .iter()
        .filter_map(|a| {
            let pts = speed_points(a, k);
            let w = pts.iter().find(|p| p.label == "Wunderlich W∞")?;
            let l = pts.iter().find(|p| p.group == "lattice")?;
            Some(format!(
                "a = {}: ribbon {:.2} % in {:.1} s, lattice m = {} {:.2} % in {:.1} s",
                a.label,
                100.0 * w.error,
                w.seconds,
                l.label.trim_start_matches("lattice m = "),
                100.0 * l.error,
                l.seconds
            ))
        })
        .collect();
    if parts.is_empty() {
        String::new()
    } else {
        format!(
            " Speed against accuracy at the smallest k (error against the finest lattice there): {}.",
            parts.join("; ")
        )
    }
}

/// Starostin & van der Heijden (Nature Materials 2007, supplementary
/// material §3): "normalised energy U = V/(Dw)"; at `w = π/30` their
/// equilibrium has `U = 5.93` (Gravesen & Willatzen's non-equilibrium
/// family 9.22). Their strip has width `2w` and, we infer, length `2π`:
/// the critical `w_c = π/√3` they give is the `√3` minimal aspect ratio
/// (`L/2w`) only then. So `w = π/30` is `a = 30`.
pub const PUBLISHED_U: f64 = 5.93;
pub const PUBLISHED_A: f64 = 30.0;

/// Our `Ψ_b/k` (`D = μ = 3√3kθ/4`, `kθ = k w² k_l`, `Ψ_b = E/(k_l a w²)`)
/// as their `U`, **assuming** `V = (D/2) ∫∫ κ₁² dA` over width `2w`, so
/// `U = ∫₀^{2π} Q̄ F ds` on the strip rescaled to length `2π`: our
/// `E = (D w/2) ∫ Q̄ F ds` (`w` our full width) gives
/// `∫ Q̄ F ds = 8a/(3√3 w) · Ψ_b/k` at length `a w`, and `∫ Q̄ F ds ∝ 1/L`,
/// so `U = 4a²/(3√3π) · Ψ_b/k`. Check: an untwisted ring has `U = 2π`.
pub fn as_published_u(a: f64, psi_b_over_k: f64) -> f64 {
    4.0 * a * a / (3.0 * 3f64.sqrt() * std::f64::consts::PI) * psi_b_over_k
}

/// Relative agreement the published comparison asks for when it is
/// comparable at all: our `W∞` is uncertain by ~0.5 % (docs/, "The
/// inextensible ribbon"), the published value is given to 3 digits.
pub const PUBLISHED_AGREEMENT: f64 = 0.02;

/// The published energy beside ours, under the normalisation the
/// conversion assumes ([`as_published_u`]), and a verdict computed from
/// these numbers alone ([`PublishedComparison::verdict`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PublishedComparison {
    /// Our realised `a` and Wunderlich `W∞` (`Ψ_b/k`) there.
    pub aspect_ratio: f64,
    pub psi_b_over_k: f64,
    /// Ours as `U`, assuming `V = (D/2)∫∫κ₁² dA` on width `2w`, length `2π`.
    pub ours: f64,
    pub published: f64,
    /// The least `U` any closed band of length `2π` has under that
    /// normalisation: `∫ Q̄ F ds ≥ ∫ κ² ds ≥ (∫|κ| ds)²/2π ≥ 2π` (Fenchel,
    /// Cauchy–Schwarz; `Q̄ F ≥ κ²`).
    pub bound: f64,
}

/// What the comparison can say.
#[derive(Debug, Clone, PartialEq)]
pub enum PublishedVerdict {
    /// The published value cannot be an energy under the assumed
    /// normalisation (or ours is not, which would be our bug): the reason.
    NotComparable(String),
    /// Within [`PUBLISHED_AGREEMENT`]; the ratio ours/published.
    Agrees(f64),
    Disagrees(f64),
}

impl PublishedComparison {
    pub fn new(aspect_ratio: f64, psi_b_over_k: f64) -> Self {
        Self {
            aspect_ratio,
            psi_b_over_k,
            ours: as_published_u(aspect_ratio, psi_b_over_k),
            published: PUBLISHED_U,
            bound: 2.0 * std::f64::consts::PI,
        }
    }

    pub fn ratio(&self) -> f64 {
        self.ours / self.published
    }

    /// From the numbers beside it: not comparable when either value is
    /// below the bound the assumed normalisation implies, else agrees or
    /// disagrees by the ratio.
    pub fn verdict(&self) -> PublishedVerdict {
        if !(self.ours.is_finite() && self.published.is_finite()) {
            PublishedVerdict::NotComparable("a value is not finite".into())
        } else if self.ours < self.bound {
            PublishedVerdict::NotComparable(format!(
                "our U = {:.3} is below the bound 2π = {:.3} of the assumed normalisation: our conversion is wrong",
                self.ours, self.bound
            ))
        } else if self.published < self.bound {
            PublishedVerdict::NotComparable(format!(
                "the published U = {} is below the bound 2π = {:.3} that every closed band has under the assumed \
                 normalisation (∫κ² ds ≥ 4π²/L, Q̄F ≥ κ²), so their V or L is normalised otherwise",
                self.published, self.bound
            ))
        } else if (self.ratio() - 1.0).abs() <= PUBLISHED_AGREEMENT {
            PublishedVerdict::Agrees(self.ratio())
        } else {
            PublishedVerdict::Disagrees(self.ratio())
        }
    }

    /// The verdict in words (the published row's last column).
    pub fn verdict_text(&self) -> String {
        match self.verdict() {
            PublishedVerdict::NotComparable(why) => format!("not comparable: {why}"),
            PublishedVerdict::Agrees(r) => {
                format!(
                    "agrees: ratio {r:.4} within {PUBLISHED_AGREEMENT} (normalisation inferred)"
                )
            }
            PublishedVerdict::Disagrees(r) => {
                format!("disagrees: ratio {r:.4}, beyond {PUBLISHED_AGREEMENT} (normalisation inferred)")
            }
        }
    }
}

/// The comparison at the published `a` (none if that `a` was not run).
pub fn published_comparison(aspects: &[AspectLimit]) -> Option<PublishedComparison> {
    let a = aspects
        .iter()
        .find(|a| (a.nominal - PUBLISHED_A).abs() < 1e-9)?;
    Some(PublishedComparison::new(
        a.ribbon.aspect_ratio,
        a.ribbon.wunderlich_limit,
    ))
}

/// The published-energy sentence: the numbers of [`published_comparison`]
/// and its verdict.
pub fn published_conclusion(aspects: &[AspectLimit]) -> String {
    let Some(c) = published_comparison(aspects) else {
        return String::new();
    };
    format!(
        " Published energy: Starostin & van der Heijden (2007) give U = V/(Dw) = {} at w = π/30 \
         (a = 30); assuming V = (D/2)∫∫κ₁² dA on width 2w and length 2π, our Wunderlich W∞ at a = {:.4} is \
         U = {:.2}; {}.",
        c.published,
        c.aspect_ratio,
        c.ours,
        c.verdict_text()
    )
}

//! The ruling angle along the centreline (issue 14 item 3, second half):
//! the lattice sheet's local ruling direction against the ribbon's
//! `η = τ/κ`, after aligning the two centrelines' arclength.
//!
//! # The angle, orientation-free
//!
//! `ψ ∈ [0, π/2]` is the acute angle between the ruling *line* and the
//! centreline's tangent *line*.
//!
//! * **Ribbon.** In the frame `(t, d̂)` of the centreline (`d̂` the width
//!   director) a developable surface has `II(t,t) = κ`, `II(t,d̂) = τ` and
//!   `det II = 0`, so `II(d̂,d̂) = τ²/κ`; the ruling `α t + β d̂` has zero
//!   normal curvature, `κα² + 2ταβ + (τ²/κ)β² = κ(α + ηβ)² = 0`, so
//!   `α/β = −η` and the ruling is `g = d̂ − η t` — the ribbon's own
//!   reconstruction (`latcon_ribbon::surface`). Hence `cos ψ = |η|/√(1+η²)`:
//!   **`tan ψ = 1/|η|`**, [`ribbon_angle`] (with the ribbon's regularised
//!   `η` where `|τ| > |κ|`, `latcon_ribbon::density::ruling_parameter`).
//! * **Sheet.** At a centreline vertex, with the principal directions of
//!   `latcon::measure::principal` (bending `b`, ruling `r`, both lines) and
//!   the polyline's tangent `t` (central difference),
//!   `ψ = atan2(|t·b|, |t·r|)`, [`sheet_angle`].
//!
//! Every ingredient is sign-free: `η → −η` when the director (hence the
//! normal) flips — the Möbius seam's convention — and `|η|` does not see
//! it; the sheet's directions are line fields; reversing the centreline's
//! direction changes neither line. Nothing assumes a globally oriented
//! mesh, and nothing jumps at the seam (the centreline positions are
//! continuous across it; only the director flips).
//!
//! # Alignment
//!
//! The two bands share neither a start point nor a direction of travel.
//! The lattice's centreline points at arclength fractions `σ_i = s_i/L`
//! are matched to the ribbon's closed centreline at `σ₀ ± σ_i` (linear
//! interpolation between nodes), and `(σ₀, ±)` is the pair whose proper
//! rigid (Kabsch) alignment of the two point sets has the smallest rms
//! distance: a grid of [`SHIFT_TRIALS`] shifts per direction, then a
//! golden-section refinement in the best cell. The alignment uses the
//! positions only, never the angles it is used to compare.
//!
//! # Masking
//!
//! Where the ribbon's `|κ|` falls toward 0 (its inflection, a switching
//! point) the sheet's principal directions are ill-conditioned and the
//! ribbon's `η` is regularised; points with `|κ_ribbon| <` the declared
//! `RULING_MASK_CURVATURE` × its maximum (`verdicts`) are left out of the
//! rms and counted.

use latcon::measure::kabsch_align;
use latcon::measure::principal::principal_directions;
use latcon::mesh::TriMesh;
use serde::Serialize;

/// Shifts per direction in the alignment's grid search.
pub const SHIFT_TRIALS: usize = 512;

/// A centreline with the ruling angle at each point.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Profile {
    /// Arclength fraction `s/L ∈ [0, 1)`, increasing.
    pub fraction: Vec<f64>,
    pub points: Vec<[f64; 3]>,
    /// `ψ` (module docs).
    pub angle: Vec<f64>,
    /// `|κ|` at each point (the ribbon's, for the mask; the sheet's bending
    /// curvature).
    pub curvature: Vec<f64>,
}

/// `ψ` of a developable ribbon with ruling parameter `η`: `tan ψ = 1/|η|`.
pub fn ribbon_angle(eta: f64) -> f64 {
    1f64.atan2(eta.abs())
}

/// `ψ` on a sheet: `atan2(|t·b|, |t·r|)` (module docs).
pub fn sheet_angle(t: [f64; 3], bending: [f64; 3], ruling: [f64; 3]) -> f64 {
    dot(t, bending).abs().atan2(dot(t, ruling).abs())
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

fn lerp(a: [f64; 3], b: [f64; 3], u: f64) -> [f64; 3] {
    [
        a[0] + u * (b[0] - a[0]),
        a[1] + u * (b[1] - a[1]),
        a[2] + u * (b[2] - a[2]),
    ]
}

/// Arclength fractions of a polyline (chord sums; the closing chord
/// counts when `closed`).
fn fractions(points: &[[f64; 3]], closed: bool) -> Vec<f64> {
    let n = points.len();
    let mut s = vec![0.0; n];
    for i in 1..n {
        s[i] = s[i - 1] + norm(sub(points[i], points[i - 1]));
    }
    let total = s[n - 1]
        + if closed {
            norm(sub(points[0], points[n - 1]))
        } else {
            0.0
        };
    s.iter().map(|v| v / total).collect()
}

/// The sheet's profile along the centreline vertices `centreline` (in
/// order) of the shape `x` on `mesh`; one-sided tangents at the ends of an
/// open line.
pub fn sheet_profile(
    mesh: &TriMesh,
    x: &[[f64; 3]],
    centreline: &[usize],
    closed: bool,
) -> Profile {
    let p = principal_directions(mesh, x);
    let points: Vec<[f64; 3]> = centreline.iter().map(|&v| x[v]).collect();
    let n = points.len();
    let angle = (0..n)
        .map(|i| {
            let (prev, next) = match (closed, i) {
                (true, _) => ((i + n - 1) % n, (i + 1) % n),
                (false, 0) => (0, 1),
                (false, _) if i + 1 == n => (i - 1, i),
                _ => (i - 1, i + 1),
            };
            let t = sub(points[next], points[prev]);
            let v = centreline[i];
            sheet_angle(t, p.bending[v], p.ruling[v])
        })
        .collect();
    Profile {
        fraction: fractions(&points, closed),
        angle,
        curvature: centreline.iter().map(|&v| p.bending_curvature[v]).collect(),
        points,
    }
}

/// The ribbon's profile: node positions, `η` and `κ` per node, arclength
/// fractions `i/N` (the nodes sit at equal rest arclength).
pub fn ribbon_profile(points: Vec<[f64; 3]>, eta: &[f64], kappa: &[f64]) -> Profile {
    let n = points.len();
    Profile {
        fraction: (0..n).map(|i| i as f64 / n as f64).collect(),
        angle: eta.iter().map(|&e| ribbon_angle(e)).collect(),
        curvature: kappa.iter().map(|k| k.abs()).collect(),
        points,
    }
}

/// Linear interpolation on the closed profile at fraction `sigma`
/// (wrapped into `[0, 1)`): `(position, angle, |κ|)`.
fn at(p: &Profile, sigma: f64) -> ([f64; 3], f64, f64) {
    let n = p.fraction.len();
    let s = sigma.rem_euclid(1.0);
    // first node with fraction > s
    let j = p.fraction.partition_point(|&f| f <= s);
    let (a, b) = ((j + n - 1) % n, j % n);
    let (fa, mut fb) = (p.fraction[a], p.fraction[b]);
    let mut s = s;
    if j == 0 || j == n {
        // between the last node and the first (wrapping)
        fb += 1.0;
        if s < fa {
            s += 1.0;
        }
    }
    let u = if fb > fa { (s - fa) / (fb - fa) } else { 0.0 };
    (
        lerp(p.points[a], p.points[b], u),
        p.angle[a] + u * (p.angle[b] - p.angle[a]),
        p.curvature[a] + u * (p.curvature[b] - p.curvature[a]),
    )
}

/// How the sheet's profile was laid on the ribbon's.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Alignment {
    /// `σ₀`: the ribbon's fraction at the sheet's point 0.
    pub shift: f64,
    /// Whether the sheet runs against the ribbon (`σ₀ − σ_i`).
    pub reversed: bool,
    /// Rms distance of the rigidly aligned centrelines (length units).
    pub centreline_rms: f64,
}

fn mapped(sheet: &Profile, shift: f64, reversed: bool) -> impl Iterator<Item = f64> + '_ {
    let sign = if reversed { -1.0 } else { 1.0 };
    sheet.fraction.iter().map(move |f| shift + sign * f)
}

fn rms_at(ribbon: &Profile, sheet: &Profile, shift: f64, reversed: bool) -> f64 {
    let target: Vec<[f64; 3]> = mapped(sheet, shift, reversed)
        .map(|s| at(ribbon, s).0)
        .collect();
    kabsch_align(&target, &sheet.points).map_or(f64::INFINITY, |a| a.rms)
}

/// The alignment (module docs), over the directions `directions`
/// (`[false, true]` for both; the tests show one alone is not enough).
pub fn align_over(ribbon: &Profile, sheet: &Profile, directions: &[bool]) -> Alignment {
    let mut best = Alignment {
        shift: 0.0,
        reversed: false,
        centreline_rms: f64::INFINITY,
    };
    let h = 1.0 / SHIFT_TRIALS as f64;
    for &reversed in directions {
        for j in 0..SHIFT_TRIALS {
            let shift = j as f64 * h;
            let rms = rms_at(ribbon, sheet, shift, reversed);
            if rms < best.centreline_rms {
                best = Alignment {
                    shift,
                    reversed,
                    centreline_rms: rms,
                };
            }
        }
    }
    // golden section in [σ₀ − h, σ₀ + h]
    let f = |s: f64| rms_at(ribbon, sheet, s, best.reversed);
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut lo, mut hi) = (best.shift - h, best.shift + h);
    let (mut c, mut d) = (hi - g * (hi - lo), lo + g * (hi - lo));
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..40 {
        if fc < fd {
            hi = d;
            d = c;
            fd = fc;
            c = hi - g * (hi - lo);
            fc = f(c);
        } else {
            lo = c;
            c = d;
            fc = fd;
            d = lo + g * (hi - lo);
            fd = f(d);
        }
    }
    let (s, fs) = if fc < fd { (c, fc) } else { (d, fd) };
    if fs < best.centreline_rms {
        best.shift = s.rem_euclid(1.0);
        best.centreline_rms = fs;
    }
    best
}

/// The alignment over both directions.
pub fn align(ribbon: &Profile, sheet: &Profile) -> Alignment {
    align_over(ribbon, sheet, &[false, true])
}

/// The sheet's ruling angles against the ribbon's, after alignment.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RulingComparison {
    pub alignment: Alignment,
    /// Rms and largest `|ψ_sheet − ψ_ribbon|` over the unmasked points
    /// (radians).
    pub rms: f64,
    pub max: f64,
    /// Rms of `ψ_ribbon` over the same points (the scale of the field).
    pub ribbon_rms: f64,
    /// Where the largest difference sits: the ribbon's arclength fraction
    /// and its `|κ|/max|κ|` there.
    pub worst_fraction: f64,
    pub worst_curvature: f64,
    /// Arclength (fraction of `L`, along the loop either way) from the
    /// largest difference to the nearest local minimum of the ribbon's
    /// `|κ|` over its nodes (its inflections; a symmetric band has them in
    /// pairs, so the global minimum alone would be half a loop off).
    pub worst_from_inflection: f64,
    /// Points compared, points masked.
    pub compared: usize,
    pub masked: usize,
    /// The mask's threshold on `|κ_ribbon|/max|κ_ribbon|`.
    pub mask: f64,
}

/// The comparison of `sheet` with `ribbon` (module docs), masking where
/// the ribbon's `|κ| < mask · max|κ|`.
pub fn compare(ribbon: &Profile, sheet: &Profile, mask: f64) -> RulingComparison {
    compare_aligned(ribbon, sheet, align(ribbon, sheet), mask)
}

/// [`compare`] with a given alignment.
pub fn compare_aligned(
    ribbon: &Profile,
    sheet: &Profile,
    alignment: Alignment,
    mask: f64,
) -> RulingComparison {
    let k_max = ribbon.curvature.iter().fold(0.0, |m: f64, k| m.max(*k));
    let nodes = ribbon.curvature.len();
    let c = &ribbon.curvature;
    let minima: Vec<f64> = (0..nodes)
        .filter(|&i| c[i] <= c[(i + nodes - 1) % nodes] && c[i] <= c[(i + 1) % nodes])
        .map(|i| ribbon.fraction[i])
        .collect();
    let (mut sum, mut sum_ref, mut max, mut compared, mut masked) = (0.0, 0.0, 0.0f64, 0, 0);
    let (mut worst_fraction, mut worst_curvature) = (f64::NAN, f64::NAN);
    let pairs = mapped(sheet, alignment.shift, alignment.reversed).zip(&sheet.angle);
    for (s, &psi) in pairs {
        let (_, reference, kappa) = at(ribbon, s);
        if kappa < mask * k_max || !psi.is_finite() {
            masked += 1;
            continue;
        }
        let d = psi - reference;
        sum += d * d;
        sum_ref += reference * reference;
        if d.abs() > max || compared == 0 {
            max = d.abs();
            worst_fraction = s.rem_euclid(1.0);
            worst_curvature = kappa / k_max;
        }
        compared += 1;
    }
    let n = compared.max(1) as f64;
    RulingComparison {
        alignment,
        rms: if compared > 0 {
            (sum / n).sqrt()
        } else {
            f64::NAN
        },
        max,
        ribbon_rms: (sum_ref / n).sqrt(),
        worst_fraction,
        worst_curvature,
        worst_from_inflection: minima
            .iter()
            .map(|m| {
                let d = (worst_fraction - m).rem_euclid(1.0);
                d.min(1.0 - d)
            })
            .fold(f64::NAN, f64::min),
        compared,
        masked,
        mask,
    }
}

#[cfg(test)]
#[path = "rulings_tests.rs"]
mod tests;

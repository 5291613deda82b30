//! Discrete curvature and torsion of a polyline: the band's centreline.
//!
//! Lives here: [`centreline_measures`] (curvature `κ(i)`, torsion `τ(i)`,
//! arclength, switching points, zero and peak counts of one polyline),
//! [`lattice_centreline`] (row `m/2` of a strip-family mesh as a polyline)
//! and the thresholds [`CurveParams`].
//!
//! # Definitions (SI eq. disCurv; Belyaev 1999)
//!
//! Points `x(0) … x(n−1)` with nominal spacing `r0`; on a closed curve indices
//! wrap (`x(n) = x(0)`). Tangents live on edges, `t(i) = x(i+1) − x(i)`.
//!
//! * Curvature at point `i`: `κ(i) = (π − ∠(x(i−1), x(i), x(i+1))) / r0`,
//!   i.e. the turning angle between `t(i−1)` and `t(i)` over `r0`, computed
//!   as `atan2(|u × v|, −u·v)` with `u = x(i−1) − x(i)`, `v = x(i+1) − x(i)`
//!   (never `acos`, which loses all accuracy near straight). `κ ≥ 0`.
//! * Binormal at point `i`: `b(i) = normalize(t(i−1) × t(i))`.
//! * Torsion on edge `i` (between points `i` and `i+1`):
//!   `τ(i) = ∠(b(i), b(i+1)) / r0`, signed by `(b(i) × b(i+1))·t(i)`:
//!   positive for a right-handed screw, so the helix
//!   `(a cos t, a sin t, b t)` with `a, b > 0` has `τ > 0`, as in the Frenet
//!   convention `b′ = −τ n`. The value is the same if the curve is traversed
//!   backwards. It is computed as `atan2((b(i) × b(i+1))·t̂(i), b(i)·b(i+1))`;
//!   both binormals are perpendicular to `t(i)`, so their cross product is
//!   parallel to it and this is exact.
//!
//! # Two robustness rules (differences from a literal reading of the SI)
//!
//! * **Undefined binormals.** Where the curve is (nearly) straight the
//!   binormal has no direction. `b(i)` is *undefined* when the turning angle
//!   `κ(i) r0` is at most `max(straight_fraction · max_j κ(j) r0,
//!   angle_floor)`. A torsion `τ(i)` that needs an undefined binormal is set
//!   to `0` and flagged in [`CurveMeasures::torsion_defined`].
//! * **Binormal flips.** Where the curvature vector passes through zero (an
//!   inflection, e.g. at a switching point of a Möbius band) `t(i−1) × t(i)`
//!   reverses, and the literal angle `∠(b(i), b(i+1))` jumps to about `π`,
//!   a spurious spike `≈ π/r0`. We measure the angle between the binormal
//!   *lines* instead: when `b(i)·b(i+1) < 0`, `b(i+1)` is negated first, so
//!   `τ(i) r0 ∈ [−π/2, π/2]`. On a resolved curve (`|τ| r0 < π/2`) this is
//!   the SI's value; the flips are listed in
//!   [`CurveMeasures::binormal_flips`].
//!
//! # Counts
//!
//! All thresholds are fields of [`CurveParams`], relative to the curve's own
//! maxima.
//!
//! * A value of `τ` is *significant* when it is defined and
//!   `|τ| r0 > max(torsion_zero_fraction · max|τ| r0, angle_floor)`.
//! * **Zeros of `τ`**: sign changes between consecutive significant values
//!   (around the loop on a closed curve, so the count is even there).
//! * **Zeros of `κ`**: local minima of `κ` (plateaus count once) with
//!   `κ ≤ curvature_zero_fraction · max κ` and prominence at least
//!   `peak_prominence_fraction · max κ`.
//! * **Peaks** of `κ` and of `|τ|`: local maxima with height at least
//!   `peak_height_fraction` of the maximum (and, for `|τ|`, significant), and
//!   prominence at least `peak_prominence_fraction` of the maximum.
//!   Prominence is the topographic one (height above the higher of the two
//!   lowest points on the way to higher ground on either side; the global
//!   maximum of a closed curve: height above the global minimum).
//! * Extrema closer than `min_separation` points keep only the most
//!   extreme one (greedy, as `scipy.signal.find_peaks(distance=…)`).
//! * **Switching points**: zeros of `κ` by the rule above but with the
//!   looser bound `κ ≤ switch_curvature_fraction · max κ`, at which `τ`
//!   changes sign nearby: among the significant `τ(j)` on the edges
//!   `j ∈ [i − switch_window, i + switch_window − 1]` (the `2W` edges
//!   nearest point `i`) both signs occur.
//!
//! A curve whose largest turning angle is below `angle_floor` is straight to
//! rounding: it has no zeros, peaks or switching points.

use nalgebra::Vector3;

use crate::mesh::{LatticeKind, LatticeMesh};

/// Thresholds of the curve measurements (see the module docs for the rules).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CurveParams {
    /// `b(i)` is undefined when `κ(i) ≤ straight_fraction · max κ`.
    /// Default `1e-3`.
    pub straight_fraction: f64,
    /// Angles `κ r0`, `|τ| r0` at or below this (radians) are rounding noise.
    /// Default `1e-9`.
    pub angle_floor: f64,
    /// `|τ| ≤ torsion_zero_fraction · max|τ|` has no sign. Default `1e-2`.
    pub torsion_zero_fraction: f64,
    /// Zeros of `κ`: minima with `κ ≤ curvature_zero_fraction · max κ`.
    /// Default `0.05`.
    pub curvature_zero_fraction: f64,
    /// Switching points: minima with `κ ≤ switch_curvature_fraction · max κ`.
    /// Default `0.1`.
    pub switch_curvature_fraction: f64,
    /// Half-width `W` (in edges) of the window searched for a sign change of
    /// `τ` around a switching point. Default `3`.
    pub switch_window: usize,
    /// Peaks must reach this fraction of the maximum. Default `0.1`.
    pub peak_height_fraction: f64,
    /// Peaks and zeros need this prominence, as a fraction of the maximum.
    /// Default `0.05`.
    pub peak_prominence_fraction: f64,
    /// Minimum distance (in points) between two reported extrema of one
    /// kind. Default `3`.
    pub min_separation: usize,
}

impl Default for CurveParams {
    fn default() -> Self {
        Self {
            straight_fraction: 1e-3,
            angle_floor: 1e-9,
            torsion_zero_fraction: 1e-2,
            curvature_zero_fraction: 0.05,
            switch_curvature_fraction: 0.1,
            switch_window: 3,
            peak_height_fraction: 0.1,
            peak_prominence_fraction: 0.05,
            min_separation: 3,
        }
    }
}

/// Errors of the curve measurements.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CentrelineError {
    #[error("a curve needs at least 3 points for curvature (got {0})")]
    TooFewPoints(usize),
    #[error("point spacing r0 = {0} must be finite and > 0")]
    BadSpacing(f64),
    #[error("points {0} and {1} coincide or are not finite: the tangent is undefined")]
    DegenerateSegment(usize, usize),
    #[error("mesh kind {0} has no centreline row (strip kinds only)")]
    NotAStrip(&'static str),
    #[error("the centreline is row m/2: needs an even number of row gaps m (got {0})")]
    OddRows(usize),
    #[error("positions hold {got} points, the mesh has {expected} vertices")]
    PositionCount { got: usize, expected: usize },
}

/// Counts of zeros and peaks (see the module docs for the rules).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct CurveCounts {
    pub curvature_zeros: usize,
    pub curvature_peaks: usize,
    pub torsion_zeros: usize,
    pub torsion_peaks: usize,
    pub switching_points: usize,
}

/// Curvature, torsion and derived features of one polyline.
///
/// Per-point arrays have length `n`; per-edge arrays have one entry per
/// edge `(i, i+1)`: `n` on a closed curve, `n − 1` on an open one. Values
/// that need points beyond the ends of an open curve are `NaN` (`null` in
/// JSON): `curvature[0]`, `curvature[n−1]`, `torsion[0]`, `torsion[n−2]`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CurveMeasures {
    /// Whether the last point joins the first.
    pub closed: bool,
    /// The `r0` the angles were divided by.
    pub spacing: f64,
    /// Arclength `s(i)` of the polyline from point 0 (sum of chord lengths).
    /// (Records that leave it out, e.g. sweep case files, read back empty.)
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub arclength: Vec<f64>,
    /// Total polyline length (including the closing edge if closed).
    pub length: f64,
    /// `κ(i)` per point, `≥ 0`, units 1/length.
    pub curvature: Vec<f64>,
    /// Per point: whether the binormal `b(i)` is defined.
    pub binormal_defined: Vec<bool>,
    /// Points `k` whose binormal points against the previous defined
    /// binormal (a flip of the Frenet frame: an inflection lies between).
    pub binormal_flips: Vec<usize>,
    /// `τ(i)` per edge, signed (right-handed positive), 1/length; `0` where
    /// undefined.
    pub torsion: Vec<f64>,
    /// Per edge: whether both binormals of `τ(i)` are defined.
    pub torsion_defined: Vec<bool>,
    /// Points that are zeros of `κ`.
    pub curvature_zeros: Vec<usize>,
    /// Points that are peaks of `κ`.
    pub curvature_peaks: Vec<usize>,
    /// Edges at which the sign of `τ` has just changed (the first
    /// significant edge of the new sign).
    pub torsion_zeros: Vec<usize>,
    /// Edges that are peaks of `|τ|`.
    pub torsion_peaks: Vec<usize>,
    /// Points that are switching points (`κ` and `τ` both vanish).
    pub switching_points: Vec<usize>,
}

impl CurveMeasures {
    /// The numbers of zeros, peaks and switching points.
    pub fn counts(&self) -> CurveCounts {
        CurveCounts {
            curvature_zeros: self.curvature_zeros.len(),
            curvature_peaks: self.curvature_peaks.len(),
            torsion_zeros: self.torsion_zeros.len(),
            torsion_peaks: self.torsion_peaks.len(),
            switching_points: self.switching_points.len(),
        }
    }
}

/// Row `m/2` of a strip-family lattice as a polyline, in column order.
///
/// # Arguments
/// * `mesh` — a strip, annulus or Möbius lattice with even `m`;
/// * `x` — positions, one `[x, y, z]` per mesh vertex.
///
/// Returns the points and whether they form a closed loop (annulus and
/// Möbius band: row `m/2` is mapped to itself by the identification, so the
/// row closes up; plain strip: open).
pub fn lattice_centreline(
    mesh: &LatticeMesh,
    x: &[[f64; 3]],
) -> Result<(Vec<[f64; 3]>, bool), CentrelineError> {
    let grid = mesh
        .grid
        .ok_or_else(|| CentrelineError::NotAStrip(mesh.kind.name()))?;
    if grid.rows % 2 != 0 {
        return Err(CentrelineError::OddRows(grid.rows));
    }
    if x.len() != mesh.n_vertices() {
        return Err(CentrelineError::PositionCount {
            got: x.len(),
            expected: mesh.n_vertices(),
        });
    }
    let closed = matches!(
        mesh.kind,
        LatticeKind::Annulus { .. } | LatticeKind::Mobius { .. }
    );
    Ok((grid.centreline().iter().map(|&v| x[v]).collect(), closed))
}

/// Curvature, torsion, arclength, switching points and counts of a polyline.
///
/// # Arguments
/// * `points` — `n ≥ 3` points `[x, y, z]`, consecutive ones distinct;
/// * `closed` — whether `points[n−1]` joins `points[0]`;
/// * `spacing` — `r0`, the length the angles are divided by (the lattice
///   spacing for a lattice row; the chord length for a uniformly sampled
///   curve);
/// * `params` — thresholds (module docs).
///
/// Conventions, the treatment of straight stretches and of inflections: see
/// the module docs.
pub fn centreline_measures(
    points: &[[f64; 3]],
    closed: bool,
    spacing: f64,
    params: &CurveParams,
) -> Result<CurveMeasures, CentrelineError> {
    let n = points.len();
    if n < 3 {
        return Err(CentrelineError::TooFewPoints(n));
    }
    if !(spacing.is_finite() && spacing > 0.0) {
        return Err(CentrelineError::BadSpacing(spacing));
    }
    let n_edges = if closed { n } else { n - 1 };
    let x: Vec<Vector3<f64>> = points.iter().map(|p| Vector3::from(*p)).collect();
    let t: Vec<Vector3<f64>> = (0..n_edges).map(|i| x[(i + 1) % n] - x[i]).collect();
    for (i, ti) in t.iter().enumerate() {
        let len = ti.norm();
        if !(len.is_finite() && len > 0.0) {
            return Err(CentrelineError::DegenerateSegment(i, (i + 1) % n));
        }
    }

    let mut arclength = Vec::with_capacity(n);
    let mut s = 0.0;
    arclength.push(s);
    for ti in &t[..n - 1] {
        s += ti.norm();
        arclength.push(s);
    }
    let length = t.iter().map(|ti| ti.norm()).sum();

    // Turning angle and raw binormal at each point with two tangents.
    let mut turning = vec![f64::NAN; n];
    let mut raw_binormal = vec![Vector3::zeros(); n];
    let points_with_angle: Vec<usize> = if closed {
        (0..n).collect()
    } else {
        (1..n - 1).collect()
    };
    for &i in &points_with_angle {
        // tp = −u, tn = v: |tp × tn| = |u × v| and tp·tn = −u·v
        let tp = t[(i + n_edges - 1) % n_edges];
        let tn = t[i];
        let c = tp.cross(&tn);
        turning[i] = c.norm().atan2(tp.dot(&tn));
        raw_binormal[i] = c;
    }
    let max_turning = points_with_angle
        .iter()
        .fold(0.0f64, |m, &i| m.max(turning[i]));
    let straight = (params.straight_fraction * max_turning).max(params.angle_floor);
    let mut binormal_defined = vec![false; n];
    let mut binormal = vec![Vector3::zeros(); n];
    for &i in &points_with_angle {
        let c = raw_binormal[i];
        let cn = c.norm();
        if turning[i] > straight && cn > 0.0 {
            binormal_defined[i] = true;
            binormal[i] = c / cn;
        }
    }
    let curvature: Vec<f64> = turning.iter().map(|a| a / spacing).collect();

    // Flips between consecutive defined binormals (cyclically if closed).
    let defined: Vec<usize> = (0..n).filter(|&i| binormal_defined[i]).collect();
    let mut binormal_flips = Vec::new();
    for k in 0..defined.len() {
        if k == 0 && !closed {
            continue;
        }
        if k == 0 && defined.len() < 2 {
            continue;
        }
        let prev = defined[(k + defined.len() - 1) % defined.len()];
        if binormal[prev].dot(&binormal[defined[k]]) < 0.0 {
            binormal_flips.push(defined[k]);
        }
    }

    // Torsion on edges whose two end binormals are defined.
    let mut torsion = vec![f64::NAN; n_edges];
    let mut torsion_defined = vec![false; n_edges];
    let edges_with_torsion: Vec<usize> = if closed {
        (0..n).collect()
    } else {
        (1..n.saturating_sub(2)).collect()
    };
    for &i in &edges_with_torsion {
        let j = (i + 1) % n;
        if !(binormal_defined[i] && binormal_defined[j]) {
            torsion[i] = 0.0;
            continue;
        }
        let bi = binormal[i];
        let mut bj = binormal[j];
        let mut c = bi.dot(&bj);
        if c < 0.0 {
            bj = -bj;
            c = -c;
        }
        let s = bi.cross(&bj).dot(&t[i].normalize());
        torsion[i] = s.atan2(c) / spacing;
        torsion_defined[i] = true;
    }

    let mut out = CurveMeasures {
        closed,
        spacing,
        arclength,
        length,
        curvature,
        binormal_defined,
        binormal_flips,
        torsion,
        torsion_defined,
        curvature_zeros: Vec::new(),
        curvature_peaks: Vec::new(),
        torsion_zeros: Vec::new(),
        torsion_peaks: Vec::new(),
        switching_points: Vec::new(),
    };
    if max_turning <= params.angle_floor {
        return Ok(out); // straight to rounding: no features
    }
    features(&mut out, params);
    Ok(out)
}

/// Fills zeros, peaks and switching points of `m` from its `κ` and `τ`.
fn features(m: &mut CurveMeasures, p: &CurveParams) {
    let closed = m.closed;
    let r0 = m.spacing;

    // Curvature: the finite range of point indices.
    let (k_lo, k_hi) = if closed {
        (0, m.curvature.len())
    } else {
        (1, m.curvature.len() - 1)
    };
    let kappa = &m.curvature[k_lo..k_hi];
    let kmax = kappa.iter().fold(0.0f64, |a, &b| a.max(b));
    let minima: Vec<usize> = {
        let neg: Vec<f64> = kappa.iter().map(|v| -v).collect();
        let found = extrema(&neg, closed, p.peak_prominence_fraction * kmax, p);
        found.into_iter().map(|i| i + k_lo).collect()
    };
    m.curvature_zeros = minima
        .iter()
        .copied()
        .filter(|&i| m.curvature[i] <= p.curvature_zero_fraction * kmax)
        .collect();
    m.curvature_peaks = extrema(kappa, closed, p.peak_prominence_fraction * kmax, p)
        .into_iter()
        .filter(|&i| kappa[i] >= p.peak_height_fraction * kmax)
        .map(|i| i + k_lo)
        .collect();

    // Torsion: the finite range of edge indices.
    let n_edges = m.torsion.len();
    let (t_lo, t_hi) = if closed {
        (0, n_edges)
    } else {
        (1, n_edges.saturating_sub(1))
    };
    if t_hi <= t_lo {
        return;
    }
    let tau = &m.torsion[t_lo..t_hi];
    let tmax = tau.iter().fold(0.0f64, |a, &b| a.max(b.abs()));
    let significant = (p.torsion_zero_fraction * tmax).max(p.angle_floor / r0);
    let sign_of = |e: usize| -> i8 {
        let v = m.torsion[e];
        if !m.torsion_defined[e] || v.abs() <= significant {
            0
        } else if v > 0.0 {
            1
        } else {
            -1
        }
    };
    let signed: Vec<(usize, i8)> = (t_lo..t_hi)
        .map(|e| (e, sign_of(e)))
        .filter(|&(_, s)| s != 0)
        .collect();
    let mut zeros = Vec::new();
    for k in 1..signed.len() {
        if signed[k].1 != signed[k - 1].1 {
            zeros.push(signed[k].0);
        }
    }
    if closed && signed.len() >= 2 && signed[0].1 != signed[signed.len() - 1].1 {
        zeros.insert(0, signed[0].0);
    }
    m.torsion_zeros = zeros;

    let abs_tau: Vec<f64> = tau.iter().map(|v| v.abs()).collect();
    let height = (p.peak_height_fraction * tmax).max(significant);
    m.torsion_peaks = extrema(&abs_tau, closed, p.peak_prominence_fraction * tmax, p)
        .into_iter()
        .filter(|&i| abs_tau[i] >= height && abs_tau[i] > significant)
        .map(|i| i + t_lo)
        .collect();

    // Switching points: low curvature minima with a sign change of τ nearby.
    let w = p.switch_window as isize;
    m.switching_points = minima
        .iter()
        .copied()
        .filter(|&i| m.curvature[i] <= p.switch_curvature_fraction * kmax)
        .filter(|&i| {
            let (mut pos, mut neg) = (false, false);
            for d in -w..w {
                let j = i as isize + d;
                let e = if closed {
                    j.rem_euclid(n_edges as isize) as usize
                } else if j < t_lo as isize || j >= t_hi as isize {
                    continue;
                } else {
                    j as usize
                };
                match sign_of(e) {
                    1 => pos = true,
                    -1 => neg = true,
                    _ => {}
                }
            }
            pos && neg
        })
        .collect();
}

/// Local maxima of `v` with prominence `≥ min_prominence`, thinned to
/// `p.min_separation`, in index order. Plateaus count once (at their middle).
fn extrema(v: &[f64], cyclic: bool, min_prominence: f64, p: &CurveParams) -> Vec<usize> {
    let n = v.len();
    if n < 3 {
        return Vec::new();
    }
    // A cyclic signal is cut open at a global minimum, which no maximum
    // plateau can contain; appending that minimum again closes it. Walks to
    // higher ground then see the same minima as on the loop.
    let (w, shift): (Vec<f64>, usize) = if cyclic {
        let m = (0..n)
            .min_by(|&a, &b| v[a].total_cmp(&v[b]))
            .expect("n ≥ 3");
        let mut w: Vec<f64> = (0..n).map(|k| v[(k + m) % n]).collect();
        w.push(v[m]);
        (w, m)
    } else {
        (v.to_vec(), 0)
    };
    let len = w.len();
    let mut peaks = Vec::new();
    let mut i = 1;
    while i + 1 < len {
        if w[i] > w[i - 1] {
            let mut j = i;
            while j + 1 < len && w[j + 1] == w[i] {
                j += 1;
            }
            if j + 1 < len && w[j + 1] < w[i] {
                peaks.push(((i + j) / 2, prominence(&w, i, j)));
            }
            i = j + 1;
        } else {
            i += 1;
        }
    }
    let mut kept: Vec<(usize, f64)> = peaks
        .into_iter()
        .filter(|&(_, prom)| prom >= min_prominence)
        .map(|(k, _)| ((k + shift) % n, v[(k + shift) % n]))
        .collect();
    // Greedy thinning: highest first.
    kept.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    let mut accepted: Vec<usize> = Vec::new();
    for (k, _) in kept {
        let far = accepted.iter().all(|&a| {
            let d = a.abs_diff(k);
            let d = if cyclic { d.min(n - d) } else { d };
            d >= p.min_separation
        });
        if far {
            accepted.push(k);
        }
    }
    accepted.sort_unstable();
    accepted
}

/// Topographic prominence of the plateau `w[i..=j]`.
fn prominence(w: &[f64], i: usize, j: usize) -> f64 {
    let h = w[i];
    let mut left_min = h;
    for k in (0..i).rev() {
        if w[k] > h {
            break;
        }
        left_min = left_min.min(w[k]);
    }
    let mut right_min = h;
    for &wk in &w[j + 1..] {
        if wk > h {
            break;
        }
        right_min = right_min.min(wk);
    }
    h - left_min.max(right_min)
}

#[cfg(test)]
mod tests;

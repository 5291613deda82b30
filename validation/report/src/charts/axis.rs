//! A plotters coordinate for one chart axis, linear or base-10 logarithmic,
//! with our own tick placement and labels.
//!
//! Using one custom [`Ranged`] type for both scales keeps every chart a
//! single `Cartesian2d<AxisCoord, AxisCoord>` (no generic dispatch over four
//! linear/log combinations). Major ticks are 1–2–5 multiples of a power of
//! ten (linear) or decades (log, thinned when there are many; 1–2–5 within a
//! decade when the range spans less than one); minor grid lines subdivide
//! them. Log decade labels use Unicode superscripts (`10⁻³`).

use std::ops::Range;

use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, Ranged, ValueFormatter};

use super::{Axis, Scale};
use crate::format::{fmt_num, fmt_num_sig};

/// One axis: `[lo, hi]` with `lo < hi` (and `lo > 0` for log).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisCoord {
    pub lo: f64,
    pub hi: f64,
    pub log: bool,
}

impl AxisCoord {
    /// Position of `v` in `[0, 1]` along the axis (outside for out-of-range,
    /// NaN for non-positive values on a log axis).
    pub fn frac(&self, v: f64) -> f64 {
        if self.log {
            (v.log10() - self.lo.log10()) / (self.hi.log10() - self.lo.log10())
        } else {
            (v - self.lo) / (self.hi - self.lo)
        }
    }

    /// Whether `v` can be drawn on this axis (finite, positive on log, in range).
    pub fn contains(&self, v: f64) -> bool {
        let f = self.frac(v);
        v.is_finite() && (!self.log || v > 0.0) && (-1e-9..=1.0 + 1e-9).contains(&f)
    }

    /// Major tick values, at most about `max` of them.
    pub fn major_ticks(&self, max: usize) -> Vec<f64> {
        let max = max.max(2);
        if self.log {
            let (elo, ehi) = self.decade_span();
            let n = (ehi - elo + 1).max(0) as usize;
            // Fewer than 3 decades: 1–2–5 ticks read better, if they fit.
            if n < 3 {
                let t = self.log_125();
                if t.len() >= 2 && t.len() <= max {
                    return t;
                }
            }
            if n >= 2 {
                let stride = n.div_ceil(max).max(1) as i32;
                let first = elo.div_euclid(stride) * stride;
                let first = if first < elo { first + stride } else { first };
                return (first..=ehi)
                    .step_by(stride as usize)
                    .map(|e| 10f64.powi(e))
                    .collect();
            }
            let t = self.log_125();
            if t.len() >= 2 {
                return t;
            }
        }
        linear_ticks(self.lo, self.hi, max)
    }

    /// Minor grid values (a superset of the major ticks where it fits in `max`).
    pub fn minor_ticks(&self, max: usize) -> Vec<f64> {
        let majors = self.major_ticks(max / 5);
        if self.log {
            let (elo, ehi) = self.decade_span();
            let decades = (ehi - elo + 1).max(1) as usize;
            // Only when every decade is labelled: 2…9 × 10^e.
            if decades * 9 <= max && majors.len() >= 2 {
                let mut v = Vec::new();
                for e in (elo - 1)..=(ehi + 1) {
                    for m in 1..=9 {
                        let x = m as f64 * 10f64.powi(e);
                        if self.contains(x) {
                            v.push(x);
                        }
                    }
                }
                return v;
            }
            return majors;
        }
        if majors.len() >= 2 {
            let step = (majors[1] - majors[0]) / 5.0;
            let n = ((self.hi - self.lo) / step) as usize;
            if n <= max {
                return linear_ticks_step(self.lo, self.hi, step);
            }
        }
        majors
    }

    /// Tick label: `10ⁿ` for decades on a log axis, else 4 significant digits.
    pub fn tick_label(&self, v: f64) -> String {
        let decades = (self.hi / self.lo).log10();
        let e = v.log10().round() as i32;
        // Powers of ten on axes spanning ≥ 3 decades, or far from 1.
        if self.log && is_decade(v) && (decades >= 3.0 - 1e-9 || e.abs() >= 4) {
            return match e {
                0 => "1".into(),
                1 => "10".into(),
                _ => format!("10{}", superscript(e)),
            };
        }
        fmt_num_sig(v, 4)
    }

    fn decade_span(&self) -> (i32, i32) {
        // Finite positive f64 lie within 10^±324.
        let e = |x: f64| x.clamp(-400.0, 400.0) as i32;
        (
            e((self.lo.log10() - 1e-9).ceil()),
            e((self.hi.log10() + 1e-9).floor()),
        )
    }

    fn log_125(&self) -> Vec<f64> {
        let (elo, ehi) = self.decade_span();
        let mut v = Vec::new();
        for e in (elo - 1)..=ehi {
            for m in [1.0, 2.0, 5.0] {
                let x = m * 10f64.powi(e);
                if self.contains(x) {
                    v.push(x);
                }
            }
        }
        v
    }
}

fn is_decade(v: f64) -> bool {
    v > 0.0 && (v.log10() - v.log10().round()).abs() < 1e-9
}

fn superscript(e: i32) -> String {
    e.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            _ => '⁹',
        })
        .collect()
}

/// 1–2–5 ticks in `[lo, hi]`, at most about `max`.
pub fn linear_ticks(lo: f64, hi: f64, max: usize) -> Vec<f64> {
    let span = hi - lo;
    if !span.is_finite() || span <= 0.0 {
        return vec![lo];
    }
    let raw = span / max.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw * (1.0 - 1e-12))
        .unwrap_or(10.0 * mag);
    linear_ticks_step(lo, hi, step)
}

fn linear_ticks_step(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let k0 = (lo / step - 1e-9).ceil() as i64;
    let k1 = (hi / step + 1e-9).floor() as i64;
    // k·step rounded to the step's decimals (3 × 0.2 is 0.6, not 0.6000000000000001).
    let scale = 10f64.powi((2 - step.log10().floor() as i32).max(0));
    (k0..=k1)
        .map(|k| {
            let v = k as f64 * step;
            if v.abs() < step * 1e-9 {
                0.0
            } else {
                (v * scale).round() / scale
            }
        })
        .collect()
}

/// A padded axis range for the data: finite values (positive ones for log).
/// `None` when no value qualifies.
pub fn auto_range(values: impl IntoIterator<Item = f64>, log: bool, pad: f64) -> Option<[f64; 2]> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values {
        if v.is_finite() && (!log || v > 0.0) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if lo > hi {
        return None;
    }
    Some(pad_range([lo, hi], log, pad))
}

/// Widens `[lo, hi]` by `pad` (fraction of the span, in log space for log),
/// and makes a degenerate range non-degenerate.
pub fn pad_range(range: [f64; 2], log: bool, pad: f64) -> [f64; 2] {
    let [lo, hi] = pad_range_unchecked(range, log, pad);
    // Padding extreme data must not leave the finite numbers.
    let floor = if log { f64::MIN_POSITIVE } else { f64::MIN };
    [lo.max(floor), hi.min(f64::MAX)]
}

fn pad_range_unchecked([lo, hi]: [f64; 2], log: bool, pad: f64) -> [f64; 2] {
    if log {
        let (a, b) = (lo.log10(), hi.log10());
        let (a, b) = if b - a < 1e-12 {
            (a - 0.3, b + 0.3)
        } else {
            (a - pad * (b - a), b + pad * (b - a))
        };
        [10f64.powf(a), 10f64.powf(b)]
    } else if hi - lo <= 1e-12 * lo.abs().max(hi.abs()) || hi == lo {
        let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        [lo - d, hi + d]
    } else {
        let d = pad * (hi - lo);
        [lo - d, hi + d]
    }
}

/// The colour scale of a field chart: `range` if usable (finite, `lo <
/// hi`, `lo > 0` on a log scale), else fitted to the valid values of
/// `values` — exactly their ends (the colour bar's labels), widened only
/// where they coincide, `[0, 1]` (`[1, 10]` on log) without any. An
/// unusable `range` is reported in `warnings`.
pub fn colour_scale(
    values: &[f64],
    log: bool,
    range: Option<[f64; 2]>,
    warnings: &mut Vec<String>,
) -> AxisCoord {
    let fitted = || {
        let (lo, hi) = values
            .iter()
            .copied()
            .filter(|v| v.is_finite() && (!log || *v > 0.0))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        let [lo, hi] = if lo > hi {
            if log {
                [1.0, 10.0]
            } else {
                [0.0, 1.0]
            }
        } else if lo < hi {
            [lo, hi]
        } else {
            pad_range([lo, hi], log, 0.0)
        };
        AxisCoord { lo, hi, log }
    };
    match range {
        Some([lo, hi]) if lo.is_finite() && hi.is_finite() && lo < hi && (!log || lo > 0.0) => {
            AxisCoord { lo, hi, log }
        }
        Some([lo, hi]) => {
            warnings.push(format!(
                "colour range [{}, {}] is not usable{}; fitted to the data",
                fmt_num(lo),
                fmt_num(hi),
                if log { " on a log scale" } else { "" }
            ));
            fitted()
        }
        None => fitted(),
    }
}

/// The coordinate for a spec axis: its fixed range if usable, else fitted
/// to `data` (values valid for the scale). An unusable fixed range (not
/// finite, `lo ≥ hi`, `lo ≤ 0` on log) is reported in `warnings`.
pub fn build_axis(
    axis: &Axis,
    data: impl IntoIterator<Item = f64>,
    which: &str,
    warnings: &mut Vec<String>,
) -> AxisCoord {
    let log = axis.scale == Scale::Log;
    if let Some([lo, hi]) = axis.range {
        if lo.is_finite() && hi.is_finite() && lo < hi && (!log || lo > 0.0) {
            return AxisCoord { lo, hi, log };
        }
        warnings.push(format!(
            "{which} axis range [{}, {}] is not usable{}; fitted to the data",
            fmt_num(lo),
            fmt_num(hi),
            if log { " on a log scale" } else { "" }
        ));
    }
    let [lo, hi] =
        auto_range(data, log, 0.04).unwrap_or(if log { [1.0, 10.0] } else { [0.0, 1.0] });
    AxisCoord { lo, hi, log }
}

impl Ranged for AxisCoord {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let f = self.frac(*v);
        let f = if f.is_finite() { f } else { 0.0 };
        let p = limit.0 as f64 + f * (limit.1 - limit.0) as f64;
        p.clamp(-1e6, 1e6).round() as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.minor_ticks(hint.max_num_points())
        } else {
            self.major_ticks(hint.max_num_points())
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

impl ValueFormatter<f64> for AxisCoord {
    fn format_ext(&self, v: &f64) -> String {
        self.tick_label(*v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_ticks_are_nice() {
        assert_eq!(linear_ticks(0.0, 1.0, 5), [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]);
        assert_eq!(linear_ticks(-0.13, 0.13, 4), [-0.1, 0.0, 0.1]);
        assert_eq!(linear_ticks(3.0, 3.0, 4), [3.0]);
    }

    #[test]
    fn log_ticks_are_decades_with_superscript_labels() {
        let a = AxisCoord {
            lo: 1e-14,
            hi: 1.0,
            log: true,
        };
        let t = a.major_ticks(8);
        assert_eq!(t.len(), 8, "{t:?}");
        assert!(t.iter().all(|v| is_decade(*v)));
        assert_eq!(a.tick_label(1e-12), "10⁻¹²");
        assert_eq!(a.tick_label(1.0), "1");
        let short = AxisCoord {
            lo: 0.3,
            hi: 3.0,
            log: true,
        };
        assert_eq!(short.major_ticks(8), [0.5, 1.0, 2.0]);
        let few = AxisCoord {
            lo: 1e-3,
            hi: 1e2,
            log: true,
        };
        assert_eq!(few.major_ticks(10).len(), 6);
        assert_eq!(few.minor_ticks(100).len(), 5 * 9 + 1);
    }

    #[test]
    fn ranges_skip_non_positive_on_log() {
        assert_eq!(auto_range([-1.0, 0.0], true, 0.0), None);
        let r = auto_range([-1.0, 1.0, 100.0, f64::NAN], true, 0.0).unwrap();
        assert!((r[0] - 1.0).abs() < 1e-12 && (r[1] - 100.0).abs() < 1e-9);
        let r = auto_range([2.0, 2.0], false, 0.05).unwrap();
        assert!(r[0] < 2.0 && r[1] > 2.0);
    }

    /// The field and shape charts' colour scale: the data's exact ends
    /// (a padded fit, or one through `log10` and back, moves the colour
    /// bar's end labels off the data), widened only where they coincide,
    /// invalid values ignored, a usable fixed range kept and an unusable
    /// one reported.
    #[test]
    fn colour_scale_is_the_datas_ends_or_a_usable_range() {
        let mut w = Vec::new();
        let c = colour_scale(&[0.3, f64::NAN, 0.7, 0.1], false, None, &mut w);
        assert_eq!((c.lo, c.hi, c.log), (0.1, 0.7, false));
        let c = colour_scale(&[3e-3, -1.0, 0.0, 7.0], true, None, &mut w);
        assert_eq!((c.lo, c.hi, c.log), (3e-3, 7.0, true));
        let c = colour_scale(&[2.0, 2.0], false, None, &mut w);
        assert!(c.lo < 2.0 && c.hi > 2.0);
        let c = colour_scale(&[f64::NAN], true, None, &mut w);
        assert_eq!((c.lo, c.hi), (1.0, 10.0));
        assert!(w.is_empty());
        let c = colour_scale(&[0.1, 0.7], false, Some([-1.0, 1.0]), &mut w);
        assert_eq!((c.lo, c.hi), (-1.0, 1.0));
        assert!(w.is_empty());
        let c = colour_scale(&[0.1, 0.7], true, Some([0.0, 1.0]), &mut w);
        assert_eq!((c.lo, c.hi), (0.1, 0.7));
        assert_eq!(w.len(), 1);
        assert!(
            w[0].contains("[0, 1] is not usable on a log scale"),
            "{w:?}"
        );
    }
}

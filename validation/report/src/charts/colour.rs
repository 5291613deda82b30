//! Colours for the charts: a colour-blind-safe categorical palette
//! (Okabe–Ito, yellow replaced by grey for contrast on white), the viridis
//! colour map for scalar fields, `#rrggbb` parsing and a text colour that
//! stays readable on a given fill.

use plotters::style::RGBColor;

/// Categorical palette, cycled by series/group index.
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(0x00, 0x72, 0xB2),
    RGBColor(0xD5, 0x5E, 0x00),
    RGBColor(0x00, 0x9E, 0x73),
    RGBColor(0xE6, 0x9F, 0x00),
    RGBColor(0xCC, 0x79, 0xA7),
    RGBColor(0x56, 0xB4, 0xE9),
    RGBColor(0x00, 0x00, 0x00),
    RGBColor(0x88, 0x88, 0x88),
];

/// Colour of palette entry `i` (cycled).
pub fn palette(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Fill for "no value" (NaN, non-positive on a log scale, missing cell).
pub const NO_VALUE: RGBColor = RGBColor(0xBD, 0xBD, 0xBD);

/// Viridis at t = 0, 0.1, …, 1.
const VIRIDIS: [(u8, u8, u8); 11] = [
    (0x44, 0x01, 0x54),
    (0x48, 0x24, 0x75),
    (0x41, 0x44, 0x87),
    (0x35, 0x5f, 0x8d),
    (0x2a, 0x78, 0x8e),
    (0x21, 0x91, 0x8c),
    (0x22, 0xa8, 0x84),
    (0x44, 0xbf, 0x70),
    (0x7a, 0xd1, 0x51),
    (0xbd, 0xdf, 0x26),
    (0xfd, 0xe7, 0x25),
];

/// Viridis colour of `t ∈ [0, 1]` (clamped; NaN gives [`NO_VALUE`]).
pub fn viridis(t: f64) -> RGBColor {
    if t.is_nan() {
        return NO_VALUE;
    }
    let s = t.clamp(0.0, 1.0) * (VIRIDIS.len() - 1) as f64;
    let i = (s.floor() as usize).min(VIRIDIS.len() - 2);
    let f = s - i as f64;
    let lerp = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    RGBColor(lerp(a.0, b.0), lerp(a.1, b.1), lerp(a.2, b.2))
}

/// Parses `#rrggbb` (or `rrggbb`).
pub fn parse_hex(s: &str) -> Option<RGBColor> {
    let h = s.trim().trim_start_matches('#');
    if h.len() != 6 || !h.is_ascii() {
        return None;
    }
    let c = |i: usize| u8::from_str_radix(&h[i..i + 2], 16).ok();
    Some(RGBColor(c(0)?, c(2)?, c(4)?))
}

/// `#rrggbb` of a colour.
#[cfg(test)]
pub fn to_hex(c: RGBColor) -> String {
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

/// Black or white, whichever reads better on `fill`.
pub fn text_on(fill: RGBColor) -> RGBColor {
    let l = 0.2126 * fill.0 as f64 + 0.7152 * fill.1 as f64 + 0.0722 * fill.2 as f64;
    if l > 140.0 {
        RGBColor(0, 0, 0)
    } else {
        RGBColor(255, 255, 255)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_ends_and_hex() {
        assert_eq!(to_hex(viridis(0.0)), "#440154");
        assert_eq!(to_hex(viridis(1.0)), "#fde725");
        assert_eq!(to_hex(viridis(7.0)), "#fde725");
        assert_eq!(viridis(f64::NAN), NO_VALUE);
        assert_eq!(parse_hex("#0072B2"), Some(PALETTE[0]));
        assert_eq!(parse_hex("red"), None);
        assert_eq!(text_on(viridis(0.0)), RGBColor(255, 255, 255));
        assert_eq!(text_on(viridis(1.0)), RGBColor(0, 0, 0));
    }
}

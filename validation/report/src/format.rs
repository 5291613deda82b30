//! Text helpers shared by the report renderers: number formatting
//! ([`fmt_num`], [`fmt_num_sig`]), HTML escaping ([`escape_html`]) and
//! file-name / anchor sanitising ([`slug`]).
//!
//! Nothing here knows about the report model; every function is a pure
//! string transformation.

/// Formats a number for a report with 6 significant digits.
///
/// * scientific notation (`1.23457e-4`, `6.02214e23`) for `|x| < 1e-3` or
///   `|x| ≥ 1e5` (zero excepted);
/// * fixed notation otherwise (`0.866025`, `1234.57`, `12`);
/// * trailing zeros are trimmed (`1e-6`, not `1.00000e-6`; `2.5`, not `2.50000`);
/// * `NaN`, `inf` and `-inf` are shown as such; `-0` is shown as `0`.
pub fn fmt_num(x: f64) -> String {
    fmt_num_sig(x, 6)
}

/// [`fmt_num`] with `sig` significant digits (at least 1).
pub fn fmt_num_sig(x: f64, sig: usize) -> String {
    let sig = sig.max(1);
    if x.is_nan() {
        return "NaN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf".into() } else { "-inf".into() };
    }
    if x == 0.0 {
        return "0".into();
    }
    let ax = x.abs();
    if !(1e-3..1e5).contains(&ax) {
        return sci(x, sig);
    }
    // Digits after the decimal point so that `sig` digits are significant.
    let magnitude = ax.log10().floor() as i32;
    let decimals = (sig as i32 - 1 - magnitude).max(0) as usize;
    let s = format!("{x:.decimals$}");
    // Rounding can carry into a new magnitude (99999.95 → 100000.0).
    let s = trim_fraction(&s);
    if s.trim_start_matches('-')
        .split('.')
        .next()
        .map_or(0, str::len)
        > 5
    {
        return sci(x, sig);
    }
    s
}

fn sci(x: f64, sig: usize) -> String {
    let s = format!("{:.*e}", sig - 1, x);
    match s.split_once('e') {
        Some((mantissa, exp)) => format!("{}e{}", trim_fraction(mantissa), exp),
        None => s,
    }
}

/// Removes trailing zeros of a fraction, then a trailing `.`; turns `-0` into `0`.
fn trim_fraction(s: &str) -> String {
    let t = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    };
    if t == "-0" {
        "0".into()
    } else {
        t.into()
    }
}

/// Escapes `& < > " '` for HTML text and attribute values.
pub fn escape_html(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + s.len() / 8);
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// A file-name and HTML-id safe version of `s`: ASCII letters, digits, `-`,
/// `_` and `.` are kept, everything else becomes `_`; an empty result (or
/// one starting with `.`) gets a `fallback` prefix.
pub fn slug(s: &str, fallback: &str) -> String {
    let mut out: String = s
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.') {
                c
            } else {
                '_'
            }
        })
        .collect();
    if out.is_empty() || out.starts_with('.') {
        out.insert_str(0, fallback);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fmt_num_fixed_range() {
        assert_eq!(fmt_num(0.0), "0");
        assert_eq!(fmt_num(-0.0), "0");
        assert_eq!(fmt_num(12.0), "12");
        assert_eq!(fmt_num(2.5), "2.5");
        assert_eq!(fmt_num(3f64.sqrt() / 2.0), "0.866025");
        assert_eq!(fmt_num(1234.5678), "1234.57");
        assert_eq!(fmt_num(-0.001), "-0.001");
        assert_eq!(fmt_num(99999.0), "99999");
    }

    #[test]
    fn fmt_num_scientific_outside_range() {
        assert_eq!(fmt_num(1e-6), "1e-6");
        assert_eq!(fmt_num(1.234567e-4), "1.23457e-4");
        assert_eq!(fmt_num(-2.5e-12), "-2.5e-12");
        assert_eq!(fmt_num(1e5), "1e5");
        assert_eq!(fmt_num(6.02214076e23), "6.02214e23");
        assert_eq!(fmt_num(99999.97), "1e5");
    }

    #[test]
    fn fmt_num_non_finite() {
        assert_eq!(fmt_num(f64::NAN), "NaN");
        assert_eq!(fmt_num(f64::INFINITY), "inf");
        assert_eq!(fmt_num(f64::NEG_INFINITY), "-inf");
    }

    #[test]
    fn fmt_num_sig_digits() {
        assert_eq!(fmt_num_sig(std::f64::consts::PI, 3), "3.14");
        assert_eq!(fmt_num_sig(1.0 / 3.0, 2), "0.33");
        assert_eq!(fmt_num_sig(123456.0, 2), "1.2e5");
    }

    #[test]
    fn escaping_and_slugs() {
        assert_eq!(
            escape_html("a<b & \"c\" 'd'>"),
            "a&lt;b &amp; &quot;c&quot; &#39;d&#39;&gt;"
        );
        assert_eq!(slug("k=1e-4, a=4π", "x"), "k_1e-4__a_4_");
        assert_eq!(slug("", "chart"), "chart");
        assert_eq!(slug(".hidden", "c"), "c.hidden");
    }
}

//! Numbers with units for the page: SI prefixes and four significant digits;
//! engineering notation and the blank/grey/normal classification of matrix-table cells.

/// `x` with `decimals` decimals, trailing zeros dropped; a value that rounds to zero is "0",
/// never "-0".
pub fn fixed(x: f64, decimals: usize) -> String {
    let s = format!("{x:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        &s
    };
    if s == "-0" {
        "0".to_owned()
    } else {
        s.to_owned()
    }
}

/// `x` with 4 significant digits, in plain notation for 1e-3 ≤ |x| < 1e5, else `1.234e-6`.
pub fn sig(x: f64, digits: usize) -> String {
    if !x.is_finite() {
        return "—".to_owned();
    }
    if x == 0.0 {
        return "0".to_owned();
    }
    let a = x.abs();
    if (1e-3..1e5).contains(&a) {
        fixed(
            x,
            (digits as i32 - 1 - a.log10().floor() as i32).max(0) as usize,
        )
    } else {
        let s = format!("{x:.p$e}", p = digits.saturating_sub(1));
        match s.split_once('e') {
            Some((m, e)) if m.contains('.') => {
                format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
            }
            _ => s,
        }
    }
}

/// A value with its SI unit and a prefix, four significant digits, so that students read
/// "3.27 mm", "120 mrad" and "2.5 MN/m" rather than "0.00327 m" or "2.5e6 N/m". Smaller
/// prefixes (m, µ, n, p) go on every unit but the kilogram (which has one) and degrees; larger
/// ones (k, M, G) on forces, stiffnesses and frequencies only (no "km" for a machine).
pub fn with_unit(x: f64, unit: &str) -> String {
    if !x.is_finite() {
        return format!("— {unit}");
    }
    if unit.is_empty() {
        return sig(x, 4);
    }
    let a = x.abs();
    let prefixable = !(unit.starts_with("kg") || unit.starts_with('°') || unit == "%");
    if !prefixable || a == 0.0 {
        return format!("{} {unit}", sig(x, 4));
    }
    let upward = unit.starts_with('N') || unit.starts_with("Hz") || unit.starts_with("Pa");
    const PREFIXES: [(f64, &str); 8] = [
        (1e9, "G"),
        (1e6, "M"),
        (1e3, "k"),
        (1.0, ""),
        (1e-3, "m"),
        (1e-6, "µ"),
        (1e-9, "n"),
        (1e-12, "p"),
    ];
    // The largest prefix the value reaches once rounded to four digits (999.96 µm is 1 mm).
    let chosen = PREFIXES
        .iter()
        .filter(|(f, _)| upward || *f <= 1.0)
        .find(|(f, _)| a >= f * (1.0 - 5e-5));
    match chosen {
        Some((f, prefix)) => format!("{} {prefix}{unit}", sig(x / f, 4)),
        None => format!("{} {unit}", sig(x, 4)),
    }
}

/// `x` in engineering notation with `digits` significant digits: a mantissa in [1, 1000) and
/// an exponent that is a multiple of 3 (`12.35e3`, `-4.7e-6`, `150e-3`), plain for
/// 1 ≤ |x| < 1000 (`7.1`, `369.5`); trailing zeros dropped. `0` for zero, `—` if not finite.
pub fn eng(x: f64, digits: usize) -> String {
    if !x.is_finite() {
        return "—".to_owned();
    }
    if x == 0.0 {
        return "0".to_owned();
    }
    // Round to the significant digits first (Rust's exponent form does it correctly), then
    // move the decimal point to an exponent divisible by 3.
    let s = format!("{:.p$e}", x.abs(), p = digits.max(1) - 1);
    let (mantissa, exponent) = s.split_once('e').expect("exponent form");
    let exponent: i32 = exponent.parse().expect("integer exponent");
    let digits_only: String = mantissa.chars().filter(|c| *c != '.').collect();
    let e3 = exponent.div_euclid(3) * 3;
    let integer_len = (exponent - e3) as usize + 1;
    let mut padded = digits_only;
    while padded.len() < integer_len {
        padded.push('0');
    }
    let (int_part, frac_part) = padded.split_at(integer_len);
    let frac_part = frac_part.trim_end_matches('0');
    let sign = if x < 0.0 { "-" } else { "" };
    let body = if frac_part.is_empty() {
        int_part.to_owned()
    } else {
        format!("{int_part}.{frac_part}")
    };
    if e3 == 0 {
        format!("{sign}{body}")
    } else {
        format!("{sign}{body}e{e3}")
    }
}

/// How a table cell is shown: the page leaves exact zeros blank and greys small values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Emphasis {
    /// Exactly zero: shown blank (a structural zero, such as M's off-diagonal).
    Zero,
    /// Below [`SMALL_RELATIVE`] of the number it is compared with: shown greyed.
    Small,
    Normal,
}

/// A value smaller than this fraction of its reference is small: added to the reference it
/// would not change the four significant digits the tables show.
pub const SMALL_RELATIVE: f64 = 1e-4;

/// The emphasis of `x` beside `reference` (the size of the numbers it is read with, for
/// example `√(K_ii K_jj)` for `K_ij`). A zero or non-finite reference makes any nonzero
/// value normal.
pub fn emphasis(x: f64, reference: f64) -> Emphasis {
    if x == 0.0 {
        Emphasis::Zero
    } else if reference.is_finite() && reference > 0.0 && x.abs() < SMALL_RELATIVE * reference {
        Emphasis::Small
    } else {
        Emphasis::Normal
    }
}

/// A table cell: the text (blank for an exact zero, else [`eng`] with 4 digits) and how to
/// show it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Cell {
    pub text: String,
    pub emphasis: Emphasis,
}

/// A small value below this fraction of its reference is the rounding of a sum that is zero
/// (K = AᵀGA where no spring joins two DOFs, cos 90° in A): shown as "≈0", not as a number a
/// student would read as physics (−43.47e-15).
pub const ROUNDING_RELATIVE: f64 = 1e-12;

/// The cell for `x` read beside `reference`.
pub fn cell(x: f64, reference: f64) -> Cell {
    let emphasis = emphasis(x, reference);
    Cell {
        text: match emphasis {
            Emphasis::Zero => String::new(),
            Emphasis::Small if x.abs() <= ROUNDING_RELATIVE * reference => "≈0".to_owned(),
            _ => eng(x, 4),
        },
        emphasis,
    }
}

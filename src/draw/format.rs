//! Numbers with units for the page: engineering prefixes for lengths, four significant digits.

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
        let decimals = (digits as i32 - 1 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{x:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_owned()
        } else {
            s
        }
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

/// A value with its SI unit, using m/mm/µm (and the same for m/s, m/s²) so that students
/// read "3.27 mm" rather than "0.00327 m".
pub fn with_unit(x: f64, unit: &str) -> String {
    if !x.is_finite() {
        return format!("— {unit}");
    }
    if let Some(rest) = unit.strip_prefix('m')
        && (rest.is_empty() || rest.starts_with('/'))
    {
        let a = x.abs();
        let (factor, prefix) = if a == 0.0 || a >= 1.0 {
            (1.0, "m")
        } else if a >= 1e-3 {
            (1e3, "mm")
        } else if a >= 1e-6 {
            (1e6, "µm")
        } else {
            (1e9, "nm")
        };
        return format!("{} {prefix}{rest}", sig(x * factor, 4));
    }
    if unit.is_empty() {
        sig(x, 4)
    } else {
        format!("{} {unit}", sig(x, 4))
    }
}

//! The frequency response as CSV: one row per frequency, the frequency first, then the
//! amplitude and the phase of each output.
//!
//! ```text
//! frequency (Hz),frame |x| (m),frame phase (deg),damper |x| (m),damper phase (deg)
//! 0.1,0.00098,-0.18,0.00099,-0.19
//! ```
//!
//! `x(t) = Re(X e^{iωt})`: the amplitude is `|X|` in the output's unit and the phase is
//! `arg X` in degrees, in (−180, 180]. At an undamped resonance the response is unbounded: its
//! amplitude is written `inf` (which spreadsheets, NumPy, MATLAB and Rust read as infinity) and
//! its phase is left empty (undefined); NaN is never written.

use super::{csv_field, number};
use crate::model::C64;
use crate::solver::Quantity;

/// One output's column pair.
#[derive(Clone, Copy, Debug)]
pub struct Series<'a> {
    /// The output's name, as the chart's legend shows it.
    pub label: &'a str,
    /// The unit of its amplitude (`m`, `rad/s`, …).
    pub unit: &'a str,
    /// The complex amplitude at each frequency; `None` where a resonance makes it unbounded.
    pub values: &'a [Option<C64>],
}

/// The symbol of the amplitude in the header: `|x|`, `|v|` or `|a|`.
pub fn symbol(quantity: Quantity) -> &'static str {
    match quantity {
        Quantity::Displacement => "|x|",
        Quantity::Velocity => "|v|",
        Quantity::Acceleration => "|a|",
    }
}

/// The CSV text: a header row with units, then one row per frequency. Each series has one
/// value per frequency (a shorter series leaves its last cells empty).
pub fn response_csv(quantity: Quantity, frequencies_hz: &[f64], series: &[Series<'_>]) -> String {
    let mut out = String::from("frequency (Hz)");
    for s in series {
        out.push(',');
        out.push_str(&csv_field(&format!(
            "{} {} ({})",
            s.label,
            symbol(quantity),
            s.unit
        )));
        out.push(',');
        out.push_str(&csv_field(&format!("{} phase (deg)", s.label)));
    }
    out.push('\n');
    for (i, f) in frequencies_hz.iter().enumerate() {
        out.push_str(&number(*f));
        for s in series {
            match s.values.get(i) {
                Some(Some(v)) => {
                    out.push(',');
                    out.push_str(&number(v.norm()));
                    out.push(',');
                    out.push_str(&number(v.arg().to_degrees()));
                }
                Some(None) => out.push_str(",inf,"),
                None => out.push_str(",,"),
            }
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_rows_and_resonances() {
        let values = [Some(C64::new(0.0, -2.0)), None];
        let other = [Some(C64::new(1.5, 0.0)), Some(C64::new(-1.0, 0.0))];
        let csv = response_csv(
            Quantity::Velocity,
            &[1.0, 2.5],
            &[
                Series {
                    label: "block@0,0.1:y",
                    unit: "m/s",
                    values: &values,
                },
                Series {
                    label: "tmd.y",
                    unit: "m/s",
                    values: &other,
                },
            ],
        );
        assert_eq!(
            csv,
            "frequency (Hz),\"block@0,0.1:y |v| (m/s)\",\"block@0,0.1:y phase (deg)\",tmd.y |v| (m/s),tmd.y phase (deg)\n\
             1.0,2.0,-90.0,1.5,0.0\n\
             2.5,inf,,1.0,180.0\n"
        );
        assert!(!csv.to_lowercase().contains("nan"));
    }
}

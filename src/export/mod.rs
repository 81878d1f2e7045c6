//! Exports for other tools, as pure functions from results to text: the frequency response as
//! CSV ([`response`]) and the matrices M, K and C as a NumPy script, a MATLAB/Octave script or
//! CSV ([`matrices`]). The page offers them as downloads and the command line prints them;
//! the formats are described in `docs/exports.md`.
//!
//! Every number is written in the fewest digits that read back to the same `f64` (Rust's
//! shortest round-trip printing), so another tool sees exactly the numbers DamperLab used.

pub mod matrices;
pub mod response;

/// A number that reads back bit-exact in Python, MATLAB, a spreadsheet and Rust: plain for
/// everyday sizes, with an exponent for very small or large ones, always with a decimal point
/// or an exponent so that Python and NumPy read it as a float.
pub fn number(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 || (1e-4..1e15).contains(&a) {
        format!("{x:?}")
    } else {
        format!("{x:e}")
    }
}

/// A CSV field (RFC 4180): quoted when it holds a comma, a quote or a line break.
pub fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_owned()
    }
}

/// Text for a one-line comment in a script: line breaks and other control characters become
/// spaces, so that a model's name can never end the comment and become code.
pub fn comment_text(text: &str) -> String {
    text.chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_floats_that_read_back() {
        for x in [
            0.0, -0.0, 1.0, 10.0, 0.1, 1e-4, 9e-5, 1e-300, 5e-324, 1e15, 2.5e14, -3.75,
        ] {
            let text = number(x);
            assert!(text.contains(['.', 'e']), "{text}");
            assert_eq!(
                text.parse::<f64>().unwrap().to_bits(),
                x.to_bits(),
                "{text}"
            );
        }
        assert_eq!(number(10.0), "10.0");
        assert_eq!(number(1e-7), "1e-7");
        assert_eq!(number(1e15), "1e15");
    }

    #[test]
    fn csv_fields_and_comments() {
        assert_eq!(csv_field("block.y"), "block.y");
        assert_eq!(csv_field("block@0,0.1:y"), "\"block@0,0.1:y\"");
        assert_eq!(csv_field("a \"b\""), "\"a \"\"b\"\"\"");
        assert_eq!(comment_text("name\nimport os"), "name import os");
    }
}

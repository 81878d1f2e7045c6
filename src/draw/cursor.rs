//! Where the chart's cursor can jump, read precisely: the next peak or notch of a response to
//! either side, found on the sampled curve and then refined on the response itself (a peak is
//! narrower than any step of the arrow keys: on a grid of 200 steps a lightly damped peak reads
//! a few per cent low).
//!
//! A peak is a local maximum of the amplitude |x(f)| of one output, a notch a local minimum
//! (an antiresonance: the frame standing still at the damper's frequency). The refinement is a
//! golden-section search on `amplitude(f)` between the samples either side of the extreme one,
//! to a relative width of [`TOLERANCE`].

/// The cursor for a frequency `f` (Hz) given outside the chart's range `sweep`: the range's
/// nearer end, and the words saying so; `None` inside it. The same words for a typed frequency
/// and for a model whose own excitation frequency (`analysis.excitation_hz`) lies outside its
/// range, which the page opens at the end.
pub fn outside_range(f: f64, sweep: &crate::model::Sweep) -> Option<(f64, String)> {
    let inside = f.clamp(sweep.f_min_hz, sweep.f_max_hz);
    (inside != f).then(|| {
        let text = format!(
            "{} Hz is outside the chart's range, {}–{} Hz: the cursor is at its end.",
            super::format::sig(f, 4),
            super::format::sig(sweep.f_min_hz, 4),
            super::format::sig(sweep.f_max_hz, 4)
        );
        (inside, text)
    })
}

/// Which extreme to go to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Extreme {
    Peak,
    Notch,
}

/// Relative width (of the frequency) to which a refined peak or notch is located.
pub const TOLERANCE: f64 = 1e-7;

/// The samples of `values` (amplitudes at ascending `freqs`) that are local extremes of `kind`:
/// larger (smaller) than both neighbours, plateaus counted once. The ends of the range are not
/// extremes (the curve goes on outside it).
pub fn extremes(values: &[f64], kind: Extreme) -> Vec<usize> {
    let above = |a: f64, b: f64| match kind {
        Extreme::Peak => a > b,
        Extreme::Notch => a < b,
    };
    let mut out = Vec::new();
    let mut i = 1;
    while i + 1 < values.len() {
        // A plateau: the run of equal samples from i.
        let mut j = i;
        while j + 1 < values.len() && values[j + 1] == values[i] {
            j += 1;
        }
        if j + 1 < values.len()
            && values[i].is_finite()
            && above(values[i], values[i - 1])
            && above(values[i], values[j + 1])
        {
            out.push((i + j) / 2);
        }
        i = j + 1;
    }
    out
}

/// The extreme of `kind` of `amplitude` between `lo` and `hi` (Hz), by golden-section search
/// (a unimodal bracket: the samples either side of an extreme sample).
pub fn refine(lo: f64, hi: f64, kind: Extreme, amplitude: impl Fn(f64) -> f64) -> f64 {
    let sign = match kind {
        Extreme::Peak => -1.0,
        Extreme::Notch => 1.0,
    };
    let g = |f: f64| {
        let a = amplitude(f);
        if a.is_finite() {
            sign * a
        } else {
            f64::INFINITY
        }
    };
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (lo.min(hi), lo.max(hi));
    let mut c = b - ratio * (b - a);
    let mut d = a + ratio * (b - a);
    let (mut gc, mut gd) = (g(c), g(d));
    for _ in 0..200 {
        if (b - a) <= TOLERANCE * b.abs().max(f64::MIN_POSITIVE) {
            break;
        }
        if gc < gd {
            b = d;
            d = c;
            gd = gc;
            c = b - ratio * (b - a);
            gc = g(c);
        } else {
            a = c;
            c = d;
            gc = gd;
            d = a + ratio * (b - a);
            gd = g(d);
        }
    }
    0.5 * (a + b)
}

/// The next extreme of `kind` beyond `from_hz` (above it when `up`, else below), refined: its
/// frequency, or `None` when the curve has none that way. An extreme within a relative 1e-6 of
/// `from_hz` is the one the cursor is on: the next is beyond it.
pub fn next(
    freqs: &[f64],
    values: &[f64],
    from_hz: f64,
    up: bool,
    kind: Extreme,
    amplitude: impl Fn(f64) -> f64,
) -> Option<f64> {
    let n = freqs.len().min(values.len());
    let found = extremes(&values[..n], kind);
    let refined = |i: usize| refine(freqs[i - 1], freqs[i + 1], kind, &amplitude);
    let near = |f: f64| (f - from_hz).abs() <= 1e-6 * from_hz.abs().max(1e-12);
    if up {
        found
            .iter()
            .filter(|&&i| freqs[i + 1] > from_hz)
            .map(|&i| refined(i))
            .find(|&f| f > from_hz && !near(f))
    } else {
        found
            .iter()
            .rev()
            .filter(|&&i| freqs[i - 1] < from_hz)
            .map(|&i| refined(i))
            .find(|&f| f < from_hz && !near(f))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A frequency outside the range goes to the nearer end, with words naming it and the range;
    /// one inside (its ends included) stays, without words.
    #[test]
    fn a_frequency_outside_the_range_goes_to_its_end() {
        let sweep = crate::model::Sweep {
            f_min_hz: 0.1,
            f_max_hz: 10.0,
            ..crate::model::check::DEFAULT_SWEEP
        };
        let (at, text) = outside_range(250.0, &sweep).unwrap();
        assert_eq!(at, 10.0);
        assert_eq!(
            text,
            "250 Hz is outside the chart's range, 0.1–10 Hz: the cursor is at its end."
        );
        assert_eq!(outside_range(0.05, &sweep).unwrap().0, 0.1);
        for f in [0.1, 3.0, 10.0] {
            assert_eq!(outside_range(f, &sweep), None, "{f}");
        }
    }

    /// |H| of a single-DOF oscillator, k = 1, m = 1, ζ given: the peak is at
    /// f_n √(1 − 2ζ²), with f_n = 1/(2π).
    fn sdof(zeta: f64) -> impl Fn(f64) -> f64 {
        move |f: f64| {
            let r = 2.0 * std::f64::consts::PI * f;
            1.0 / ((1.0 - r * r).powi(2) + (2.0 * zeta * r).powi(2)).sqrt()
        }
    }

    #[test]
    fn a_peak_is_refined_to_its_closed_form() {
        let zeta = 0.005;
        let h = sdof(zeta);
        let freqs: Vec<f64> = (1..200).map(|k| k as f64 * 0.001).collect();
        let values: Vec<f64> = freqs.iter().map(|&f| h(f)).collect();
        let exact = (1.0 - 2.0 * zeta * zeta).sqrt() / (2.0 * std::f64::consts::PI);
        let f = next(&freqs, &values, 0.05, true, Extreme::Peak, &h).unwrap();
        assert!((f - exact).abs() <= 1e-6 * exact, "{f} vs {exact}");
        // The cursor on the peak: no further peak above; below, the same one.
        assert_eq!(next(&freqs, &values, f, true, Extreme::Peak, &h), None);
        let back = next(&freqs, &values, 0.19, false, Extreme::Peak, &h).unwrap();
        assert!((back - exact).abs() <= 1e-6 * exact);
    }

    #[test]
    fn notches_and_plateaus() {
        let v = [3.0, 2.0, 1.0, 1.0, 2.0, 5.0, 5.0, 4.0];
        assert_eq!(extremes(&v, Extreme::Notch), vec![2]);
        assert_eq!(extremes(&v, Extreme::Peak), vec![5]);
        // Rising to the end: no peak (the end is not an extreme).
        assert!(extremes(&[1.0, 2.0, 3.0], Extreme::Peak).is_empty());
    }

    #[test]
    fn scale_free() {
        // The same peak at 1e-3 Hz and at 1e5 Hz is found to the same relative accuracy.
        for scale in [1e-3, 1.0, 1e5] {
            let zeta = 0.02;
            let h0 = sdof(zeta);
            let h = move |f: f64| h0(f / scale);
            let freqs: Vec<f64> = (1..400).map(|k| k as f64 * 0.001 * scale).collect();
            let values: Vec<f64> = freqs.iter().map(|&f| h(f)).collect();
            let exact = scale * (1.0 - 2.0 * zeta * zeta).sqrt() / (2.0 * std::f64::consts::PI);
            let f = next(&freqs, &values, freqs[0], true, Extreme::Peak, &h).unwrap();
            assert!((f - exact).abs() <= 1e-6 * exact, "{scale}: {f} vs {exact}");
        }
    }
}

//! What the frequency-response chart shows, computed without any drawing: amplitude and phase
//! curves per output, the axis ranges, the natural-frequency markers, the markers of a
//! periodic load's harmonic frequencies, and the clip line for undamped resonances.
//!
//! An undamped peak is unbounded; the chart clips it at a visible maximum and marks the clipped
//! points, so it never goes blank or draws NaN. The clip is the largest finite value, but at
//! most a thousand times the median of the visible curves' values: enough headroom for any
//! damped peak a student sets up, while the pole's near points (a million times the static
//! response, or more) are cut.

use crate::model::{Axis, C64, Model, Probe};
use crate::solver::{Modes, Quantity, Response};

/// Okabe–Ito colours for curves, in order (also the periodic charts' orders).
pub const CURVE_COLOURS: [(u8, u8, u8); 6] = [
    (0, 114, 178),
    (213, 94, 0),
    (0, 158, 115),
    (204, 121, 167),
    (86, 180, 233),
    (120, 94, 240),
];

/// One sample of a curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurvePoint {
    pub f_hz: f64,
    /// Amplitude, clipped to the chart's maximum.
    pub amplitude: f64,
    /// Phase of `X` in degrees, (−180, 180]; `None` at a resonance (undefined).
    pub phase_deg: Option<f64>,
    /// The true value was above the clip (or unbounded).
    pub clipped: bool,
}

/// Which model a curve is of.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// The current model.
    Current,
    /// The current model with the designed dynamic damper added (not yet added).
    Preview,
    /// The baseline the chart compares with (before the damper, or a pinned snapshot).
    Baseline,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    pub label: String,
    /// Index into the chart's outputs (for colour and dash, so they stay with the output).
    pub index: usize,
    pub unit: &'static str,
    pub points: Vec<CurvePoint>,
    pub role: Role,
}

/// Another model's response to draw with the current one's.
pub struct Comparison<'a> {
    pub role: Role,
    pub response: &'a Response,
    /// For each of the chart's outputs, its row in `response` (`None`: that model lacks it).
    pub rows: &'a [Option<usize>],
}

#[derive(Clone, Debug, PartialEq)]
pub struct ChartData {
    pub curves: Vec<Curve>,
    pub f_range: (f64, f64),
    /// Amplitude axis range (positive for a log axis).
    pub y_range: (f64, f64),
    pub log: bool,
    /// Natural frequencies in range (Hz) with their mode numbers (1-based).
    pub markers: Vec<(usize, f64)>,
    pub cursor_hz: f64,
    /// The amplitude axis caption, e.g. "displacement amplitude (m)".
    pub y_label: String,
    /// The clip level, when any point is clipped.
    pub clip: Option<f64>,
    /// Some point is unbounded (an undamped mode exactly at its natural frequency), not just
    /// tall.
    pub unbounded: bool,
    /// The harmonic frequencies of the model's periodic loads in range (the curves are the
    /// response to the harmonic loads only; these mark where the periodic load drives).
    /// Empty unless [`ChartData::with_periodic_loads`] adds them.
    pub harmonic_markers: Vec<HarmonicMarker>,
    /// The amplitude above which curves are clipped (whether or not any is).
    pub cap: f64,
    /// A frequency band to shade (Hz): where a dynamic damper halves the response.
    pub band: Option<(f64, f64)>,
}

/// A harmonic frequency of a periodic load, for a marker on the frequency axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HarmonicMarker {
    /// The harmonic's order n (≥ 1): the marker's label, e.g. `2×`.
    pub order: u32,
    /// `n · base_hz` (Hz).
    pub frequency_hz: f64,
}

impl ChartData {
    /// The chart with other models' responses of the same outputs drawn too (under the current
    /// curves for a baseline, over them for a preview), clipped like the current ones, and the
    /// band to shade.
    pub fn with_comparisons(
        mut self,
        comparisons: &[Comparison],
        hidden: &[usize],
        band: Option<(f64, f64)>,
    ) -> ChartData {
        let current: Vec<Curve> = std::mem::take(&mut self.curves);
        let mut extra_before = Vec::new();
        let mut extra_after = Vec::new();
        for c in comparisons {
            for (k, row) in c.rows.iter().enumerate() {
                let (Some(row), false) = (row, hidden.contains(&k)) else {
                    continue;
                };
                let Some(values) = c.response.values.get(*row) else {
                    continue;
                };
                let Some(template) = current.iter().find(|cv| cv.index == k) else {
                    continue;
                };
                let points = values
                    .iter()
                    .zip(&c.response.frequencies_hz)
                    .map(|(v, &f_hz)| self.point(*v, f_hz))
                    .collect();
                let curve = Curve {
                    points,
                    role: c.role,
                    ..template.clone()
                };
                match c.role {
                    Role::Baseline => extra_before.push(curve),
                    _ => extra_after.push(curve),
                }
            }
        }
        self.curves = extra_before;
        self.curves.extend(current);
        self.curves.extend(extra_after);
        self.band = band.filter(|(a, b)| a.is_finite() && b.is_finite() && b > a);
        self
    }

    /// A sample clipped at the chart's cap (an unbounded one drawn at the cap, marked).
    fn point(&mut self, v: Option<C64>, f_hz: f64) -> CurvePoint {
        match v {
            Some(c) if c.norm().is_finite() => {
                let a = c.norm();
                let clipped = a > self.cap;
                if clipped {
                    self.clip = Some(self.cap);
                }
                CurvePoint {
                    f_hz,
                    amplitude: a.min(self.cap),
                    phase_deg: Some(phase_deg(c)),
                    clipped,
                }
            }
            _ => {
                self.clip = Some(self.cap);
                self.unbounded = true;
                CurvePoint {
                    f_hz,
                    amplitude: self.cap,
                    phase_deg: None,
                    clipped: true,
                }
            }
        }
    }

    /// The chart with the harmonic frequencies of `model`'s periodic loads marked (those in
    /// the chart's frequency range, each order once).
    pub fn with_periodic_loads(mut self, model: &Model) -> ChartData {
        self.harmonic_markers = super::periodic::harmonic_markers(model, self.f_range);
        self
    }
}

/// The common unit of the curves, or a mixed one.
fn caption(quantity: Quantity, units: &[&'static str]) -> String {
    let name = match quantity {
        Quantity::Displacement => "displacement",
        Quantity::Velocity => "velocity",
        Quantity::Acceleration => "acceleration",
    };
    let mut unique: Vec<&str> = units.to_vec();
    unique.dedup();
    format!("{name} amplitude ({})", unique.join(", "))
}

/// Builds the chart for `response` (one row per probe), showing the probes not in `hidden`.
pub fn chart_data(
    response: &Response,
    probes: &[Probe],
    hidden: &[usize],
    modes: &Modes,
    log: bool,
    cursor_hz: f64,
) -> ChartData {
    let f_range = (
        response.frequencies_hz.first().copied().unwrap_or(0.0),
        response.frequencies_hz.last().copied().unwrap_or(1.0),
    );
    let visible: Vec<usize> = (0..probes.len().min(response.values.len()))
        .filter(|k| !hidden.contains(k))
        .collect();
    let mut finite: Vec<f64> = visible
        .iter()
        .flat_map(|&k| response.values[k].iter().flatten().map(|c| c.norm()))
        .filter(|v| v.is_finite() && *v > 0.0)
        .collect();
    crate::sort::by_key(&mut finite, |&v| v);
    let largest = finite.last().copied().unwrap_or(1.0);
    let median = if finite.is_empty() {
        1.0
    } else {
        finite[finite.len() / 2]
    };
    let cap = largest.min(1e3 * median);
    let mut any_clipped = false;
    let mut unbounded = false;
    let mut curves = Vec::with_capacity(visible.len());
    let mut units = Vec::new();
    for &k in &visible {
        let unit = response.quantity.unit(probes[k].axis == Axis::Rz);
        units.push(unit);
        let points = response.values[k]
            .iter()
            .zip(&response.frequencies_hz)
            .map(|(v, &f_hz)| match v {
                Some(c) => {
                    let a = c.norm();
                    let clipped = a > cap;
                    any_clipped |= clipped;
                    CurvePoint {
                        f_hz,
                        amplitude: a.min(cap),
                        phase_deg: Some(phase_deg(*c)),
                        clipped,
                    }
                }
                None => {
                    any_clipped = true;
                    unbounded = true;
                    CurvePoint {
                        f_hz,
                        amplitude: cap,
                        phase_deg: None,
                        clipped: true,
                    }
                }
            })
            .collect();
        curves.push(Curve {
            label: probes[k].label.clone(),
            index: k,
            unit,
            points,
            role: Role::Current,
        });
    }
    let y_range = if log {
        // Six decades below the top, or down to the smallest value if that is higher.
        let smallest = finite.first().copied().unwrap_or(cap * 1e-6);
        (smallest.max(cap * 1e-6), cap * 2.0)
    } else {
        (0.0, cap * 1.08)
    };
    let markers = (0..modes.len())
        .filter(|&i| !modes.rigid[i])
        .map(|i| (i + 1, modes.frequency_hz(i)))
        .filter(|(_, f)| *f >= f_range.0 && *f <= f_range.1)
        .collect();
    ChartData {
        curves,
        f_range,
        y_range,
        log,
        markers,
        cursor_hz,
        y_label: caption(response.quantity, &units),
        clip: any_clipped.then_some(cap),
        unbounded,
        harmonic_markers: Vec::new(),
        cap,
        band: None,
    }
}

/// Phase of a complex amplitude in degrees, in (−180, 180].
pub fn phase_deg(c: C64) -> f64 {
    let d = c.arg().to_degrees();
    if d <= -180.0 { d + 360.0 } else { d }
}

/// The plotting area of a drawn chart, for turning a pointer's x into a frequency.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChartGeometry {
    /// Left and right pixel of the plotting area (CSS px from the canvas's left edge).
    pub x_px: (f64, f64),
    pub f_range: (f64, f64),
}

impl ChartGeometry {
    /// The frequency under pointer x (px), kept inside the range.
    pub fn frequency_at(&self, x: f64) -> f64 {
        let (a, b) = self.x_px;
        let t = if b > a {
            ((x - a) / (b - a)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        self.f_range.0 + t * (self.f_range.1 - self.f_range.0)
    }

    /// The pixel x of frequency `f`.
    pub fn x_of(&self, f: f64) -> f64 {
        let (a, b) = self.x_px;
        let span = self.f_range.1 - self.f_range.0;
        if span > 0.0 {
            a + (f - self.f_range.0) / span * (b - a)
        } else {
            a
        }
    }
}

//! What the frequency-response chart shows, computed without any drawing: amplitude and phase
//! curves per output on an amplitude panel per kind of motion (translations in m, rotations
//! in rad: one axis never mixes them), the axis ranges, the natural-frequency markers, the markers of a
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
    /// Phase of `X` in degrees, (−180, 180]; `None` where it is undefined: at a resonance, and
    /// where the motion is exactly zero.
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
    /// Index into [`ChartData::panels`].
    pub panel: usize,
}

/// Another model's response to draw with the current one's.
pub struct Comparison<'a> {
    pub role: Role,
    pub response: &'a Response,
    /// For each of the chart's outputs, its row in `response` (`None`: that model lacks it).
    pub rows: &'a [Option<usize>],
}

/// One amplitude axis of the chart. Translations (m) and rotations (rad) never share one: a
/// model with both gets two panels, translations above.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// The panel of rotations (rad, rad/s, rad/s²), else of translations.
    pub rotation: bool,
    /// Amplitude axis range (positive for a log axis).
    pub y_range: (f64, f64),
    /// The amplitude above which curves are clipped (whether or not any is).
    pub cap: f64,
    /// The clip level, when any point is clipped.
    pub clip: Option<f64>,
    /// Some point is unbounded (an undamped mode exactly at its natural frequency), not just
    /// tall.
    pub unbounded: bool,
    /// Every value of every curve on it is exactly 0: the loads do not move these outputs
    /// (a log axis has no place for them, and the chart says so instead).
    pub silent: bool,
    /// The axis caption, e.g. "displacement (m)".
    pub y_label: String,
    /// The axis's unit, e.g. "m" or "rad/s".
    pub unit: &'static str,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ChartData {
    pub curves: Vec<Curve>,
    /// The amplitude panels (one or two), each curve on [`Curve::panel`].
    pub panels: Vec<Panel>,
    pub f_range: (f64, f64),
    pub log: bool,
    /// Natural frequencies in range (Hz) with their mode numbers (1-based).
    pub markers: Vec<(usize, f64)>,
    pub cursor_hz: f64,
    /// The harmonic frequencies of the model's periodic loads in range (the curves are the
    /// response to the harmonic loads only; these mark where the periodic load drives).
    /// Empty unless [`ChartData::with_periodic_loads`] adds them.
    pub harmonic_markers: Vec<HarmonicMarker>,
    /// A frequency band to shade (Hz): where a dynamic damper halves the response.
    pub band: Option<(f64, f64)>,
}

impl ChartData {
    /// The panel of translations if there is one, else the first.
    pub fn main_panel(&self) -> Option<&Panel> {
        self.panels
            .iter()
            .find(|p| !p.rotation)
            .or(self.panels.first())
    }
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
        self.widen_for(comparisons, hidden, &current);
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
                let panel = template.panel;
                let points = values
                    .iter()
                    .zip(&c.response.frequencies_hz)
                    .map(|(v, &f_hz)| self.point(panel, *v, f_hz))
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

    /// Each panel's range widened to hold the other models' curves too, when its own curves
    /// are all below its cap (none clipped): the model before the damper peaks far above the
    /// one with it, and its peak was cut at the current curves' top and marked as clipped in
    /// their colour. (A panel already clipping an unbounded or outlying value keeps its cap.)
    fn widen_for(&mut self, comparisons: &[Comparison], hidden: &[usize], current: &[Curve]) {
        for (panel, p) in self.panels.iter_mut().enumerate() {
            if p.clip.is_some() {
                continue;
            }
            let members: Vec<&Curve> = current.iter().filter(|c| c.panel == panel).collect();
            let here = |k: usize| !hidden.contains(&k) && members.iter().any(|c| c.index == k);
            let others: Vec<f64> = comparisons
                .iter()
                .flat_map(|c| {
                    c.rows.iter().enumerate().filter_map(move |(k, row)| {
                        here(k).then(|| c.response.values.get((*row)?)).flatten()
                    })
                })
                .flat_map(|values| values.iter().flatten().map(|v| v.norm()))
                .filter(|v| v.is_finite() && *v > 0.0)
                .collect();
            if !others.iter().any(|&v| v > p.cap) {
                continue;
            }
            let mut finite: Vec<f64> = members
                .iter()
                .flat_map(|c| c.points.iter().map(|q| q.amplitude))
                .filter(|v| v.is_finite() && *v > 0.0)
                .collect();
            finite.extend(others);
            let (cap, y_range) = panel_range(finite, self.log);
            if cap > p.cap {
                (p.cap, p.y_range) = (cap, y_range);
            }
        }
    }

    /// A sample clipped at its panel's cap (an unbounded one drawn at the cap, marked).
    fn point(&mut self, panel: usize, v: Option<C64>, f_hz: f64) -> CurvePoint {
        let p = &mut self.panels[panel];
        let (point, clipped, unbounded) = clip_point(v, f_hz, p.cap);
        if clipped {
            p.clip = Some(p.cap);
        }
        p.unbounded |= unbounded;
        p.silent &= v.is_some_and(|c| c.norm() == 0.0);
        point
    }

    /// The chart with the harmonic frequencies of `model`'s periodic loads marked (those in
    /// the chart's frequency range, each order once).
    pub fn with_periodic_loads(mut self, model: &Model) -> ChartData {
        self.harmonic_markers = super::periodic::harmonic_markers(model, self.f_range);
        self
    }
}

/// The amplitude axis's caption, e.g. "displacement (m)" or "angular velocity (rad/s)" (the
/// ticks carry the unit with its prefix too).
fn caption(quantity: Quantity, rotation: bool, unit: &str) -> String {
    let name = match (quantity, rotation) {
        (Quantity::Displacement, false) => "displacement",
        (Quantity::Velocity, false) => "velocity",
        (Quantity::Acceleration, false) => "acceleration",
        (Quantity::Displacement, true) => "rotation",
        (Quantity::Velocity, true) => "angular velocity",
        (Quantity::Acceleration, true) => "angular acceleration",
    };
    format!("{name} ({unit})")
}

/// A sample clipped at `cap`: the point, whether it was clipped, whether it was unbounded.
fn clip_point(v: Option<C64>, f_hz: f64, cap: f64) -> (CurvePoint, bool, bool) {
    match v {
        Some(c) if c.norm().is_finite() => {
            let a = c.norm();
            let clipped = a > cap;
            let point = CurvePoint {
                f_hz,
                amplitude: a.min(cap),
                phase_deg: motion_phase_deg(c),
                clipped,
            };
            (point, clipped, false)
        }
        _ => {
            let point = CurvePoint {
                f_hz,
                amplitude: cap,
                phase_deg: None,
                clipped: true,
            };
            (point, true, true)
        }
    }
}

/// The clip level and the axis range of one panel's values: the largest finite value, but at
/// most a thousand times the median; a log axis spans six decades below the top (or down to
/// the smallest value, if higher).
fn panel_range(mut finite: Vec<f64>, log: bool) -> (f64, (f64, f64)) {
    crate::sort::by_key(&mut finite, |&v| v);
    let largest = finite.last().copied().unwrap_or(1.0);
    let median = if finite.is_empty() {
        1.0
    } else {
        finite[finite.len() / 2]
    };
    let cap = largest.min(1e3 * median);
    let y_range = if log {
        let smallest = finite.first().copied().unwrap_or(cap * 1e-6);
        (smallest.max(cap * 1e-6), cap * 2.0)
    } else {
        (0.0, cap * 1.08)
    };
    (cap, y_range)
}

/// Builds the chart for `response` (one row per probe), showing the probes not in `hidden`:
/// translations on one amplitude panel, rotations on another.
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
    let mut panels = Vec::new();
    let mut curves = Vec::with_capacity(visible.len());
    for rotation in [false, true] {
        let members: Vec<usize> = visible
            .iter()
            .copied()
            .filter(|&k| (probes[k].axis == Axis::Rz) == rotation)
            .collect();
        if members.is_empty() {
            continue;
        }
        let finite: Vec<f64> = members
            .iter()
            .flat_map(|&k| response.values[k].iter().flatten().map(|c| c.norm()))
            .filter(|v| v.is_finite() && *v > 0.0)
            .collect();
        let silent = members.iter().all(|&k| {
            response.values[k]
                .iter()
                .all(|v| v.is_some_and(|c| c.norm() == 0.0))
        });
        let (cap, y_range) = panel_range(finite, log);
        let unit = response.quantity.unit(rotation);
        let mut panel = Panel {
            rotation,
            y_range,
            cap,
            clip: None,
            unbounded: false,
            silent,
            y_label: caption(response.quantity, rotation, unit),
            unit,
        };
        for k in members {
            let points = response.values[k]
                .iter()
                .zip(&response.frequencies_hz)
                .map(|(v, &f_hz)| {
                    let (point, clipped, unbounded) = clip_point(*v, f_hz, cap);
                    if clipped {
                        panel.clip = Some(cap);
                    }
                    panel.unbounded |= unbounded;
                    point
                })
                .collect();
            curves.push(Curve {
                label: probes[k].label.clone(),
                index: k,
                unit,
                points,
                role: Role::Current,
                panel: panels.len(),
            });
        }
        panels.push(panel);
    }
    let markers = (0..modes.len())
        .filter(|&i| !modes.rigid[i])
        .map(|i| (i + 1, modes.frequency_hz(i)))
        .filter(|(_, f)| *f >= f_range.0 && *f <= f_range.1)
        .collect();
    ChartData {
        curves,
        panels,
        f_range,
        log,
        markers,
        cursor_hz,
        harmonic_markers: Vec::new(),
        band: None,
    }
}

/// What a person calls output `probe` of `model`, with the motion it reads: its label if the
/// model gives one, else its body (and the point, away from the centre) — "block — vertical
/// (y)", "block at (0, 0.1) m — horizontal (x)", "pitch — rotation (rz)" — never the file's
/// `block@0,0.1:x`.
pub fn output_name(model: &Model, probe: &Probe) -> String {
    let motion = match probe.axis {
        Axis::X => "horizontal (x)",
        Axis::Y => "vertical (y)",
        Axis::Rz => "rotation (rz)",
    };
    let Some(body) = model.bodies.get(probe.body) else {
        return probe.label.clone();
    };
    let generated = crate::model::check::probe_label(&body.id, probe.at, body.centre, probe.axis);
    // A label that already says its motion ("block top, vertical") gets only the axis:
    // "block top, vertical — vertical (y)" said it twice. (ASCII case only: `to_lowercase`
    // links Unicode's case tables, 14 KB of the page.)
    let word = motion.split(' ').next().unwrap_or(motion);
    if probe.label != generated && probe.label.to_ascii_lowercase().contains(word) {
        format!("{} ({})", probe.label, probe.axis.name())
    } else if probe.label != generated {
        format!("{} — {motion}", probe.label)
    } else if probe.at == body.centre {
        format!("{} — {motion}", body.id)
    } else {
        format!(
            "{} at ({}, {}) m — {motion}",
            body.id,
            super::format::sig(probe.at[0], 4),
            super::format::sig(probe.at[1], 4)
        )
    }
}

/// Whether a shown curve has a peak within ±3 % of `f_hz` (a local maximum of its samples, or a
/// clipped point): a natural frequency without one is a mode the shown outputs hardly see.
pub fn has_peak_near(data: &ChartData, f_hz: f64) -> bool {
    let near = |f: f64| (f - f_hz).abs() <= 0.03 * f_hz;
    data.curves
        .iter()
        .filter(|c| c.role == Role::Current)
        .any(|c| {
            let a: Vec<f64> = c.points.iter().map(|p| p.amplitude).collect();
            c.points.iter().any(|p| p.clipped && near(p.f_hz))
                || super::cursor::extremes(&a, super::cursor::Extreme::Peak)
                    .into_iter()
                    .any(|i| near(c.points[i].f_hz))
        })
}

/// What the chart says about the natural-frequency marker of `mode` (1-based) at `f_hz`.
pub fn marker_note(data: &ChartData, mode: usize, f_hz: f64) -> String {
    let head = format!("Mode {mode} at {} Hz", super::format::sig(f_hz, 4));
    if has_peak_near(data, f_hz) {
        format!("{head}: the peak of its resonance.")
    } else {
        format!(
            "{head}: no peak in the shown outputs — this mode hardly moves them (or the load \
             hardly drives it). Show other outputs, or animate the mode to see what it moves."
        )
    }
}

/// Phase of a complex amplitude in degrees, in (−180, 180].
pub fn phase_deg(c: C64) -> f64 {
    let d = c.arg().to_degrees();
    if d <= -180.0 { d + 360.0 } else { d }
}

/// [`phase_deg`] of a motion, `None` when it is exactly zero (a motion that does not exist has
/// no phase): what the chart draws and its read-out shows.
pub fn motion_phase_deg(c: C64) -> Option<f64> {
    (c.norm() > 0.0).then(|| phase_deg(c))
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

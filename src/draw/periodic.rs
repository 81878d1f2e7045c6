//! What the page shows of a periodic load (physics.md § 7): the load's harmonics for a bar
//! chart, one period of an output's response with its static part and each harmonic part
//! (drawn under the sum), the solver's near-resonance warnings in words, and the harmonic
//! frequencies the frequency-response chart marks.
//!
//! `f(t) = f₀ + Σ_n Re(F_n e^{i n ω₀ t})`, so a harmonic of amplitude |F| and phase φ is
//! `|F| cos(n ω₀ t + φ)`; an output `y = c·x` responds with
//! `y(t) = c·x₀ + Σ_n Re(c·X_n e^{i n ω₀ t})`.

use super::chart_data::HarmonicMarker;
use super::format::sig;
use crate::model::{Axis, C64, LoadSpec, Model, Probe};
use crate::solver::periodic::{NEAR_RESONANCE, NearResonance, PeriodicResponse};
use crate::solver::{Assembly, Quantity};

/// An amplitude and phase: `amplitude · cos(ωt + phase)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Phasor {
    pub amplitude: f64,
    /// Degrees, (−180, 180]; a static term is 0 or 180 (its sign).
    pub phase_deg: f64,
}

impl Phasor {
    pub fn of(c: C64) -> Phasor {
        Phasor {
            amplitude: c.norm(),
            phase_deg: super::chart_data::phase_deg(c),
        }
    }
}

/// One term of a periodic load: a bar of the chart.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadHarmonic {
    /// The load's id.
    pub load: String,
    /// 0 for the static part.
    pub order: u32,
    /// `order · base_hz` (Hz).
    pub frequency_hz: f64,
    /// Fx (N), Fy (N) and Mz (N·m) at the load's point.
    pub force: [Phasor; 3],
}

/// The terms of every periodic load of the model, load by load, orders ascending.
pub fn load_harmonics(model: &Model) -> Vec<LoadHarmonic> {
    let mut bars = Vec::new();
    for load in &model.loads {
        if let LoadSpec::Periodic { base_hz, terms } = &load.kind {
            for (order, force) in terms {
                bars.push(LoadHarmonic {
                    load: load.id.clone(),
                    order: *order,
                    frequency_hz: *order as f64 * base_hz,
                    force: force.map(Phasor::of),
                });
            }
        }
    }
    bars
}

/// The base frequency of the model's periodic loads (the model check makes them share one).
pub fn base_hz(model: &Model) -> Option<f64> {
    model.loads.iter().find_map(|l| match l.kind {
        LoadSpec::Periodic { base_hz, .. } => Some(base_hz),
        _ => None,
    })
}

/// A sample count for one period that draws the highest harmonic smoothly (32 samples per
/// its period, at least 128, at most 4096).
pub fn samples_per_period(model: &Model) -> usize {
    let highest = load_harmonics(model)
        .iter()
        .map(|h| h.order as usize)
        .max()
        .unwrap_or(1);
    (32 * highest).clamp(128, 4096)
}

/// One harmonic part of an output's response.
#[derive(Clone, Debug, PartialEq)]
pub struct HarmonicPart {
    pub order: u32,
    pub frequency_hz: f64,
    /// `c·X_n` as amplitude and phase; `None` when an undamped resonance makes it unbounded.
    pub response: Option<Phasor>,
    /// `Re(c·X_n e^{i n ω₀ t})` at the response's sample times; `None` when unbounded.
    pub values: Option<Vec<f64>>,
}

/// One period of an output's response, whole and in parts.
#[derive(Clone, Debug, PartialEq)]
pub struct OutputPeriod {
    pub label: String,
    /// `m` or `rad`.
    pub unit: &'static str,
    /// Sample times over one period (s).
    pub times: Vec<f64>,
    /// The static part `c·K⁻¹f₀` (constant).
    pub static_part: f64,
    pub parts: Vec<HarmonicPart>,
    /// `y(t)` from the solver's samples (`c·x(t_k)`); `None` when a part is unbounded.
    pub total: Option<Vec<f64>>,
}

impl OutputPeriod {
    /// The smallest and largest value over the period, drawing range for the total and the
    /// parts; `None` when unbounded.
    pub fn range(&self) -> Option<(f64, f64)> {
        let total = self.total.as_ref()?;
        let mut lo = self.static_part.min(0.0);
        let mut hi = self.static_part.max(0.0);
        for v in total
            .iter()
            .chain(self.parts.iter().flat_map(|p| p.values.iter().flatten()))
        {
            lo = lo.min(*v);
            hi = hi.max(*v);
        }
        Some((lo, hi))
    }
}

/// One period of the response of output `probe` to the model's periodic loads, from the
/// solver's periodic response (same sample times). The parts are evaluated as the solver
/// does, so that for an output on one DOF the static part plus the parts, summed in order,
/// give exactly the solver's samples.
pub fn output_period(
    model: &Model,
    asm: &Assembly,
    response: &PeriodicResponse,
    probe: &Probe,
) -> OutputPeriod {
    let row = asm.dofs.probe_row(&model.bodies, probe);
    let static_part: f64 = row.iter().map(|&(k, c)| c * response.static_part[k]).sum();
    let parts = response
        .harmonics
        .iter()
        .map(|h| {
            let y: Option<C64> = row
                .iter()
                .map(|&(k, c)| h.x[k].map(|x| x * c))
                .sum::<Option<C64>>();
            let w = h.frequency_hz * std::f64::consts::TAU;
            HarmonicPart {
                order: h.order,
                frequency_hz: h.frequency_hz,
                response: y.map(Phasor::of),
                values: y.map(|y| {
                    response
                        .times
                        .iter()
                        .map(|t| (y * C64::from_polar(1.0, w * t)).re)
                        .collect()
                }),
            }
        })
        .collect();
    let total = row
        .iter()
        .map(|&(k, c)| response.samples[k].as_ref().map(|s| (c, s)))
        .collect::<Option<Vec<_>>>()
        .map(|rows| {
            (0..response.times.len())
                .map(|t| rows.iter().map(|(c, s)| c * s[t]).sum())
                .collect()
        });
    OutputPeriod {
        label: probe.label.clone(),
        unit: Quantity::Displacement.unit(probe.axis == Axis::Rz),
        times: response.times.clone(),
        static_part,
        parts,
        total,
    }
}

/// The solver's near-resonance list in words, one sentence per harmonic and mode, e.g.
/// "Order 2 (30 Hz) lies within ±5 % of mode 2 (29.42 Hz): it excites that mode strongly."
pub fn near_resonance_warnings(list: &[NearResonance]) -> Vec<String> {
    list.iter()
        .map(|n| {
            // With a dashpot on the mode its resonance is the damped pole's, which is not the
            // natural frequency the table lists: both are named.
            let resonance = if n.damped_pole {
                format!(
                    "mode {}'s resonance as the dashpots damp it ({} Hz, ζ = {}; its natural frequency is {} Hz)",
                    n.mode,
                    sig(n.mode_frequency_hz, 4),
                    sig(n.damping_ratio, 2),
                    sig(n.natural_frequency_hz, 4),
                )
            } else {
                format!(
                    "mode {}'s natural frequency ({} Hz)",
                    n.mode,
                    sig(n.mode_frequency_hz, 4)
                )
            };
            // Undamped, the response near the resonance is bounded only by the distance to it
            // (a harmonic 0.01 % off an undamped mode moves it by kilometres): said so.
            let undamped = if n.damping_ratio == 0.0 {
                " (the mode is undamped: its response grows without bound as the harmonic nears it)"
            } else {
                ""
            };
            format!(
                "Order {} ({} Hz) lies within ±{} % of {resonance}: it excites that mode strongly{undamped}.",
                n.order,
                sig(n.frequency_hz, 4),
                sig(NEAR_RESONANCE * 100.0, 2),
            )
        })
        .collect()
}

/// The harmonic frequencies of the model's periodic loads in `f_range` (Hz), orders ≥ 1,
/// ascending, each once.
pub fn harmonic_markers(model: &Model, f_range: (f64, f64)) -> Vec<HarmonicMarker> {
    let mut list: Vec<HarmonicMarker> = load_harmonics(model)
        .into_iter()
        .filter(|h| h.order > 0 && h.frequency_hz >= f_range.0 && h.frequency_hz <= f_range.1)
        .map(|h| HarmonicMarker {
            order: h.order,
            frequency_hz: h.frequency_hz,
        })
        .collect();
    crate::sort::by_key(&mut list, |m| f64::from(m.order));
    list.dedup_by_key(|m| m.order);
    list
}

//! What a dynamic damper does to one output: the response at a frequency before and after,
//! the reduction, the effective band, and the damper mistuned.
//!
//! For an output `y = c·x` (a [`Probe`]: one global axis of a point of a body) and two models,
//! a baseline ("before": the model before the damper was added, or any snapshot) and the
//! current one ("after"), each evaluation is a single-frequency harmonic solve
//! `(K − ω²M + iωC) X = F(ω)` of each model ([`Harmonic::solve`], `x(t) = Re(X e^{iωt})`,
//! with each model's own harmonic loads), and compares the amplitudes `|c·X|`:
//!
//! - the **reduction** `1 − |after|/|before|` (1: the output stands still; 0: no change;
//!   negative: the damper makes it worse), and in decibels `20 log10(|before|/|after|)`
//!   (positive when it helps). The ratio is the same for displacement, velocity and
//!   acceleration (they differ by the factor `(iω)^k`, common to both), so only displacements
//!   are computed.
//! - the **effective band** around a target frequency f_t: the interval containing f_t on
//!   which `|after| ≤ ½ |before|`. Its edges are the roots of
//!   `s(f) = (2|after| − |before|) / (2|after| + |before|)`, a bounded (−1 to 1), continuous
//!   function with the sign of `|after| − ½|before|`, found by Brent's method to
//!   [`EDGE_TOLERANCE`] of the frequency, once a sign change is bracketed by stepping outward
//!   from f_t (see [`Effect::band_within`] for the grid; its points are evaluated in batches
//!   by [`Harmonic::sweep`], which costs a few solves per batch rather than one per point).
//!
//! **At an undamped pole** of either model (an undamped mode excited exactly at its natural
//! frequency) that model's response is unbounded, and the solver reports it as such (`None`),
//! never as a number. The comparison takes the limits: a baseline on its pole and a damped
//! model that is not gives a reduction of exactly 1 (the damper removed a resonance) and
//! `s = −1`; a damped model on its pole gives `s = +1` and no reduction (`None`: it is not a
//! number). Both on a pole, or both standing still, is no reduction (`None`, `s = +1`). So no NaN
//! or infinity leaves this module, and the band's edges near a pole are still found: `s` tends
//! to ±1 continuously there.

use nalgebra::DMatrix;

use super::Analysis;
use super::assemble::Excitation;
use super::damper::DamperDesign;
use super::error::SolveError;
use super::harmonic::{Harmonic, Method, Quantity};
use super::modes::Modes;
use crate::model::check::MAX_VALUE;
use crate::model::{Model, Probe};

/// The band's edges are found to this fraction of their frequency.
pub const EDGE_TOLERANCE: f64 = 1e-10;
/// Largest relative step of the grid that brackets the band's edges: 0.5 % of the frequency,
/// a quarter of the half-power width `2ζ` of a mode damped at ζ = 1 % (the peaks of lighter
/// modes are visited through their own points, see [`Effect::band_within`]).
pub const MAX_STEP: f64 = 5e-3;
/// Smallest relative step, for lightly damped or undamped models.
pub const MIN_STEP: f64 = 2.5e-4;
/// Most frequencies the search for one edge evaluates before it gives up (a band that spans
/// decades of frequency, or a target far below the range's top): a few hundred milliseconds
/// on a small model.
pub const MAX_EVALUATIONS: usize = 50_000;
/// The mistuning factors on k_d that [`mistune`] accepts (the page's slider spans 0.8 to 1.2).
pub const MISTUNING_RANGE: (f64, f64) = (0.25, 4.0);

/// Grid points evaluated together by one [`Harmonic::sweep`], whose cost is a few solves'
/// (its modal forces) plus a little per frequency.
const BATCH: usize = 32;

/// The output's response in one model, ready for single-frequency solves.
struct OutputSolver<'a> {
    harmonic: Harmonic<'a>,
    excitation: Excitation,
    row: Vec<(usize, f64)>,
    /// The same row as a 1 × n matrix, for sweeps.
    rows: DMatrix<f64>,
    modes: &'a Modes,
}

impl OutputSolver<'_> {
    /// `|c·X|` at each frequency (Hz), `None` at an undamped resonance: one sweep.
    fn amplitudes(&self, frequencies_hz: &[f64]) -> Vec<Option<f64>> {
        let response = self.harmonic.sweep(
            &self.excitation,
            Some(&self.rows),
            frequencies_hz,
            Quantity::Displacement,
        );
        response.values[0]
            .iter()
            .map(|v| v.map(|y| y.norm()).filter(|a| a.is_finite()))
            .collect()
    }

    /// `|c·X|` at `frequency_hz`, or `None` at an undamped resonance.
    fn amplitude(&self, frequency_hz: f64) -> Option<f64> {
        let omega = frequency_hz * std::f64::consts::TAU;
        let solution = self.harmonic.solve(omega, &self.excitation.at(omega));
        let y = solution.output(&self.row, self.modes)?;
        let a = y.norm();
        // A value beyond double precision is no number either; it is unbounded for the page.
        a.is_finite().then_some(a)
    }
}

/// The output's response before and after at one frequency.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Comparison {
    pub frequency_hz: f64,
    /// `|c·X|` of the baseline (m, or rad for a rotation); `None`: unbounded (an undamped
    /// resonance at this frequency).
    pub before: Option<f64>,
    /// `|c·X|` of the damped (current) model; `None`: unbounded.
    pub after: Option<f64>,
}

impl Comparison {
    /// `1 − |after|/|before|`: 1 when the output stands still with the damper (or a resonance
    /// of the baseline is removed), 0 for no change, negative when the damper makes it worse.
    /// `None` when it is no number: the damped model on a resonance, the baseline standing
    /// still (an antiresonance, or an output the loads do not reach), or the ratio beyond
    /// double precision.
    pub fn reduction(&self) -> Option<f64> {
        match (self.before, self.after) {
            (None, Some(_)) => Some(1.0),
            (Some(b), Some(a)) if b > 0.0 => {
                let r = 1.0 - a / b;
                r.is_finite().then_some(r)
            }
            _ => None,
        }
    }

    /// `20 log10(|before|/|after|)` (dB), positive when the damper reduces the response.
    /// `None` when infinite (the output stands still with the damper, or the baseline is on a
    /// resonance) or undefined (as for [`Comparison::reduction`]).
    pub fn reduction_db(&self) -> Option<f64> {
        match (self.before, self.after) {
            (Some(b), Some(a)) if a > 0.0 && b > 0.0 => Some(20.0 * (b.log10() - a.log10())),
            _ => None,
        }
    }

    /// `s = (2|after| − |before|)/(2|after| + |before|)` in [−1, 1]: ≤ 0 inside the band,
    /// with the limits of the module docs at poles.
    fn contrast(&self) -> f64 {
        match (self.before, self.after) {
            (None, Some(_)) => -1.0,
            (Some(b), Some(a)) => {
                let (a, half) = (a, 0.5 * b);
                let scale = a.max(half);
                if scale == 0.0 {
                    return 1.0;
                }
                let (a, half) = (a / scale, half / scale);
                (a - half) / (a + half)
            }
            _ => 1.0,
        }
    }
}

/// One end of the effective band.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Edge {
    /// Where `|after| = ½ |before|` (Hz), found by root finding.
    Crossing(f64),
    /// No crossing between the target and this end of the searched range (Hz): the band
    /// reaches at least this far, beyond what the sweep shows.
    RangeEnd(f64),
}

impl Edge {
    pub fn frequency_hz(self) -> f64 {
        match self {
            Edge::Crossing(f) | Edge::RangeEnd(f) => f,
        }
    }

    pub fn is_crossing(self) -> bool {
        matches!(self, Edge::Crossing(_))
    }
}

/// The effective band: the interval around the target on which `|after| ≤ ½ |before|`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Band {
    pub low: Edge,
    pub high: Edge,
    /// Frequencies evaluated (each a solve of both models) by the search: the grid's points,
    /// evaluated in batches of 32 by one sweep of each model (a point or two may lie beyond
    /// the edge), and Brent's.
    pub evaluations: usize,
}

impl Band {
    pub fn low_hz(&self) -> f64 {
        self.low.frequency_hz()
    }

    pub fn high_hz(&self) -> f64 {
        self.high.frequency_hz()
    }

    pub fn width_hz(&self) -> f64 {
        self.high_hz() - self.low_hz()
    }
}

/// A resonance of the damped model, for the bracketing grid: frequency (Hz) and damping ratio.
#[derive(Clone, Copy, Debug)]
struct Resonance {
    hz: f64,
    zeta: f64,
}

/// One output's response in a baseline and a current model, compared.
pub struct Effect<'a> {
    before: OutputSolver<'a>,
    after: OutputSolver<'a>,
    /// Rayleigh α and β of each model, for the grid's step.
    rayleigh: [(f64, f64); 2],
    /// The damped model's resonances.
    resonances: Vec<Resonance>,
    sweep_hz: (f64, f64),
}

impl<'a> Effect<'a> {
    /// Compares `output` in `before` and `after`. The output names a body of `after`; in
    /// `before` it is the body with the same id (a damper added by [`super::add_damper`] keeps
    /// every body of the host, so it is always there), at the same global point.
    pub fn new(
        before: (&'a Model, &'a Analysis),
        after: (&'a Model, &'a Analysis),
        output: &Probe,
    ) -> Result<Effect<'a>, SolveError> {
        let Some(body) = after.0.bodies.get(output.body) else {
            return Err(SolveError::Request(format!(
                "output body number {} does not exist",
                output.body
            )));
        };
        let Some(index) = before.0.body_index(&body.id) else {
            return Err(SolveError::Request(format!(
                "the baseline has no body \"{}\", so output \"{}\" cannot be compared",
                body.id, output.label
            )));
        };
        let in_before = Probe {
            body: index,
            ..output.clone()
        };
        let solver = |(model, analysis): (&'a Model, &'a Analysis), probe: &Probe| OutputSolver {
            harmonic: Harmonic::new(&analysis.assembly, &analysis.modes, Method::Auto),
            excitation: analysis.assembly.harmonic_forces(model),
            row: analysis.assembly.dofs.probe_row(&model.bodies, probe),
            rows: analysis
                .assembly
                .probe_matrix(model, std::slice::from_ref(probe)),
            modes: &analysis.modes,
        };
        // Only the damped model's peaks can take the response out of the band between two
        // points of the grid; the baseline's peaks take it further in.
        let (analysis, modes) = (after.1, &after.1.modes);
        let mut resonances: Vec<Resonance> = (0..modes.len())
            .filter(|&i| {
                !modes.rigid[i] && !analysis.poles.as_ref().is_some_and(|p| p.is_coupled(i))
            })
            .map(|i| Resonance {
                hz: modes.frequency_hz(i),
                zeta: (modes.modal_damping[i] / (2.0 * modes.omega[i])).max(0.0),
            })
            .collect();
        if let Some(poles) = &analysis.poles {
            resonances.extend(poles.oscillating.iter().map(|p| Resonance {
                hz: p.frequency_hz(),
                zeta: p.zeta,
            }));
        }
        resonances.retain(|r| r.hz.is_finite() && r.hz > 0.0);
        Ok(Effect {
            before: solver(before, &in_before),
            after: solver(after, output),
            rayleigh: [
                (before.1.assembly.alpha, before.1.assembly.beta),
                (after.1.assembly.alpha, after.1.assembly.beta),
            ],
            resonances,
            sweep_hz: (after.0.sweep.f_min_hz, after.0.sweep.f_max_hz),
        })
    }

    /// The output before and after at `frequency_hz` (≥ 0): two single-frequency solves.
    pub fn at(&self, frequency_hz: f64) -> Comparison {
        Comparison {
            frequency_hz,
            before: self.before.amplitude(frequency_hz),
            after: self.after.amplitude(frequency_hz),
        }
    }

    /// The effective band around `target_hz` within the current model's sweep, or `None` when
    /// the damper does not halve the response at the target (in particular when it makes it
    /// worse). Errors as [`Effect::band_within`].
    pub fn band(&self, target_hz: f64) -> Result<Option<Band>, SolveError> {
        self.band_within(target_hz, self.sweep_hz)
    }

    /// The effective band around `target_hz`, searched within `range_hz` (which must hold the
    /// target): `None` when `|after| > ½ |before|` at the target. An edge that is not found
    /// before the range's end is [`Edge::RangeEnd`].
    ///
    /// The bracketing grid steps outward from the target by a relative step of half the
    /// Rayleigh damping ratio a mode there would have (`α/(2ω) + βω/2`, the smaller of the two
    /// models'), between [`MIN_STEP`] and [`MAX_STEP`], so that a peak or dip of that damping
    /// is resolved; it also visits every resonance of the damped model (undamped modes, and
    /// the damped poles when its analysis has them), exactly on the pole and, where the peak is
    /// narrower than the step, at `f (1 ± ζ/2)` and `f (1 ± ζ)`: only the damped model's peaks
    /// can take the response out of the band between two points (the baseline's peaks take it
    /// further in). A feature narrower than the grid (an antiresonance of an undamped
    /// baseline) can still hide a crossing nearer the target.
    pub fn band_within(
        &self,
        target_hz: f64,
        (low_hz, high_hz): (f64, f64),
    ) -> Result<Option<Band>, SolveError> {
        if !(low_hz.is_finite() && high_hz.is_finite() && 0.0 <= low_hz && low_hz <= high_hz) {
            return Err(SolveError::Request(format!(
                "the band is searched within a range 0 ≤ low ≤ high, got {low_hz} to {high_hz} Hz"
            )));
        }
        if !(target_hz.is_finite() && target_hz > 0.0) {
            return Err(SolveError::Request(format!(
                "the target frequency must be > 0 Hz, got {target_hz}"
            )));
        }
        if !(low_hz <= target_hz && target_hz <= high_hz) {
            return Err(SolveError::Request(format!(
                "the target {target_hz} Hz lies outside the range searched for the band, {low_hz} to {high_hz} Hz"
            )));
        }
        let mut evaluations = 1;
        let s = |f: f64| self.at(f).contrast();
        let inside = s(target_hz);
        if inside > 0.0 {
            return Ok(None);
        }
        let marks = self.marks();
        let mut edge = |upward: bool| -> Result<Edge, SolveError> {
            let end = if upward { high_hz } else { low_hz };
            let (mut f, mut value) = (target_hz, inside);
            let mut batch = Vec::with_capacity(BATCH);
            let start = evaluations;
            while f != end {
                if evaluations - start > MAX_EVALUATIONS {
                    return Err(SolveError::Request(format!(
                        "the band around {} Hz still holds at {} Hz after {MAX_EVALUATIONS} frequencies, the most the search evaluates: search within a narrower range",
                        readable(target_hz),
                        readable(f)
                    )));
                }
                // The grid's next points, evaluated together.
                batch.clear();
                let mut g = f;
                while batch.len() < BATCH && g != end {
                    g = self.next_point(g, upward, end, target_hz, &marks);
                    batch.push(g);
                }
                evaluations += batch.len();
                let before = self.before.amplitudes(&batch);
                let after = self.after.amplitudes(&batch);
                for (k, &next) in batch.iter().enumerate() {
                    let next_value = Comparison {
                        frequency_hz: next,
                        before: before[k],
                        after: after[k],
                    }
                    .contrast();
                    if next_value > 0.0 {
                        let (root, used) = brent(&s, (f, value), (next, next_value));
                        evaluations += used;
                        return Ok(Edge::Crossing(root));
                    }
                    (f, value) = (next, next_value);
                }
            }
            Ok(Edge::RangeEnd(end))
        };
        let high = edge(true)?;
        let low = edge(false)?;
        Ok(Some(Band {
            low,
            high,
            evaluations,
        }))
    }

    /// The frequencies the bracketing grid must visit: each resonance of the damped model, and
    /// around each one whose peak is narrower than the largest step, `f (1 ± kζ)`; ascending.
    fn marks(&self) -> Vec<f64> {
        let mut marks = Vec::new();
        for r in &self.resonances {
            marks.push(r.hz);
            for k in [0.5, 1.0] {
                let d = k * r.zeta;
                if d > 0.0 && d < MAX_STEP {
                    marks.push(r.hz * (1.0 - d));
                    marks.push(r.hz * (1.0 + d));
                }
            }
        }
        marks.retain(|f| f.is_finite() && *f > 0.0);
        crate::sort::by_key(&mut marks, |f| *f);
        marks.dedup();
        marks
    }

    /// The grid's next point after `f` towards `end` (see [`Effect::band_within`]). Below 1 %
    /// of the target's frequency the step is absolute (relative steps would never reach 0 Hz).
    fn next_point(&self, f: f64, upward: bool, end: f64, target_hz: f64, marks: &[f64]) -> f64 {
        let omega = f.max(1e-2 * target_hz) * std::f64::consts::TAU;
        let zeta = self
            .rayleigh
            .iter()
            .map(|&(alpha, beta)| alpha / (2.0 * omega) + beta * omega / 2.0)
            .fold(f64::INFINITY, f64::min);
        let step = (0.5 * zeta).clamp(MIN_STEP, MAX_STEP) * f.max(1e-2 * target_hz);
        if upward {
            let mark = marks.get(marks.partition_point(|&m| m <= f));
            (f + step)
                .min(mark.copied().unwrap_or(f64::INFINITY))
                .min(end)
        } else {
            let below = marks.partition_point(|&m| m < f);
            let mark = below.checked_sub(1).map(|k| marks[k]);
            (f - step).max(mark.unwrap_or(f64::NEG_INFINITY)).max(end)
        }
    }
}

/// A frequency as plain decimals where that reads well, else in e-notation.
fn readable(f: f64) -> String {
    if f == 0.0 || (1e-3..1e7).contains(&f.abs()) {
        format!("{f}")
    } else {
        format!("{f:e}")
    }
}

/// Brent's method (as in Brent, "Algorithms for minimization without derivatives", 1973,
/// ch. 4) for a root of `s` between `a` and `b`, given their values with `s(a) ≤ 0 < s(b)`;
/// to [`EDGE_TOLERANCE`] of the frequency. Returns the root and the evaluations used.
fn brent(s: &impl Fn(f64) -> f64, (a, fa): (f64, f64), (b, fb): (f64, f64)) -> (f64, usize) {
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    let mut used = 0;
    if fa == 0.0 {
        return (a, used);
    }
    let (mut c, mut fc) = (a, fa);
    let (mut d, mut e) = (b - a, b - a);
    for _ in 0..200 {
        if (fb > 0.0) == (fc > 0.0) {
            (c, fc) = (a, fa);
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            (a, b, c) = (b, c, b);
            (fa, fb, fc) = (fb, fc, fb);
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * EDGE_TOLERANCE * b.abs().max(c.abs());
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            break;
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            // Inverse quadratic interpolation, or the secant when only two points differ.
            let s_ = fb / fa;
            let (mut p, mut q) = if a == c {
                (2.0 * m * s_, 1.0 - s_)
            } else {
                let q = fa / fc;
                let r = fb / fc;
                (
                    s_ * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0)),
                    (q - 1.0) * (r - 1.0) * (s_ - 1.0),
                )
            };
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        (a, fa) = (b, fb);
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = s(b);
        used += 1;
    }
    (b, used)
}

/// The design with its spring scaled by `stiffness_factor` (the damper mistuned): `k_d` times
/// the factor, its own frequency `f_d` times its square root; mass and dashpot unchanged (a
/// retuned spring does not change them), so the model's Rayleigh β then adds `β k_d` of the
/// new spring. A pure function: add the result with [`super::add_damper`] for the page's
/// preview. The factor must lie within [`MISTUNING_RANGE`].
///
/// The machine's speed mistuned instead is the comparison at the target frequency times a
/// factor ([`Effect::at`]): the two are alike but not the same, since the speed moves away
/// from the host's resonance as well as from the damper's.
pub fn mistune(design: &DamperDesign, stiffness_factor: f64) -> Result<DamperDesign, SolveError> {
    let (low, high) = MISTUNING_RANGE;
    if !(stiffness_factor.is_finite() && (low..=high).contains(&stiffness_factor)) {
        return Err(SolveError::DamperDesign(format!(
            "the mistuning factor on the damper's spring must lie between {low} and {high}, got {stiffness_factor}"
        )));
    }
    let stiffness = design.stiffness * stiffness_factor;
    if stiffness > MAX_VALUE {
        return Err(SolveError::DamperDesign(format!(
            "the mistuned spring would be {stiffness:.4e} N/m, above the {MAX_VALUE:e} N/m a model accepts"
        )));
    }
    // The Rayleigh coefficients, recovered from what they gave the designed damper.
    let r = design.rayleigh;
    let alpha = r.to_ground / design.mass;
    let beta = if design.stiffness > 0.0 {
        r.across_spring / design.stiffness
    } else {
        0.0
    };
    let tuned_frequency_hz = design.tuned_frequency_hz * stiffness_factor.sqrt();
    let omega_d = tuned_frequency_hz * std::f64::consts::TAU;
    Ok(DamperDesign {
        stiffness,
        tuned_frequency_hz,
        rayleigh: super::damper::RayleighOnDamper {
            across_spring: beta * stiffness,
            to_ground: r.to_ground,
            zeta: alpha / (2.0 * omega_d) + beta * omega_d / 2.0,
        },
        ..design.clone()
    })
}

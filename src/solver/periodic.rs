//! Response to periodic excitation (physics.md § 7, paper eqs. 18–20).
//!
//! `f(t) = f₀ + Σ_{n≥1} Re(F_n e^{i n ω₀ t})` gives, term by term,
//! `x(t) = K⁻¹ f₀ + Σ_n Re(X(nω₀; F_n) e^{i n ω₀ t})`. The static part needs a model that
//! springs hold (no rigid-body mode). A harmonic whose frequency `n f₀` lies within ±5 % of a
//! resonance excites it strongly, and is reported: the resonances are the natural frequencies
//! of the modes no dashpot deforms, and for the others the damped poles of the state-space
//! problem (`|λ|/2π`, with `ζ = −Re λ/|λ|`), which a strong dashpot moves far from every
//! undamped frequency.

use nalgebra::DVector;

use super::assemble::Assembly;
use super::error::SolveError;
use super::harmonic::{Harmonic, Method};
use super::modes::Modes;
use super::statespace::DampedPoles;
use crate::model::{C64, LoadSpec, Model};

/// A harmonic within this fraction of a natural frequency is near resonance.
pub const NEAR_RESONANCE: f64 = 0.05;

/// One term of the periodic response.
#[derive(Clone, Debug)]
pub struct HarmonicTerm {
    pub order: u32,
    pub frequency_hz: f64,
    /// Complex amplitude of every DOF (`None` at an undamped resonance).
    pub x: Vec<Option<C64>>,
}

/// A harmonic close to a resonance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NearResonance {
    pub order: u32,
    pub frequency_hz: f64,
    /// Mode number, 1-based.
    pub mode: usize,
    /// The resonance's frequency (Hz): the undamped natural frequency, or for a mode a dashpot
    /// deforms, its damped pole's `|λ|/2π`.
    pub mode_frequency_hz: f64,
    /// The resonance's damping ratio ζ.
    pub damping_ratio: f64,
    /// Whether the resonance is a damped pole of the state-space problem (a dashpot acts on it).
    pub damped_pole: bool,
    /// The mode's undamped natural frequency (Hz), as the frequency table lists it; equal to
    /// `mode_frequency_hz` unless `damped_pole`.
    pub natural_frequency_hz: f64,
}

#[derive(Clone, Debug)]
pub struct PeriodicResponse {
    pub base_hz: f64,
    /// `K⁻¹ f₀` for every DOF.
    pub static_part: DVector<f64>,
    /// Orders 1, 2, … present in the loads, ascending.
    pub harmonics: Vec<HarmonicTerm>,
    pub near_resonance: Vec<NearResonance>,
    /// Sample times over one period (s).
    pub times: Vec<f64>,
    /// `samples[dof][k]`: x(t_k); `None` for a DOF an undamped resonance drives.
    pub samples: Vec<Option<Vec<f64>>>,
}

/// The periodic response of the model's periodic loads, sampled at `samples` points of one
/// period, with `poles` the damped poles of these modes ([`super::statespace::damped_poles`];
/// empty with proportional damping). Errors when the model has no periodic load, or a static
/// part but is not held.
pub fn periodic_response(
    model: &Model,
    asm: &Assembly,
    modes: &Modes,
    poles: &DampedPoles,
    samples: usize,
) -> Result<PeriodicResponse, SolveError> {
    let n = asm.len();
    let mut base_hz = None;
    // Generalized force per order (0 = static).
    let mut terms: Vec<(u32, DVector<C64>)> = Vec::new();
    for load in &model.loads {
        let LoadSpec::Periodic {
            base_hz: f0,
            terms: list,
        } = &load.kind
        else {
            continue;
        };
        base_hz = Some(*f0);
        for (order, force) in list {
            // Kept in ascending order as they come, rather than sorted after: a sort costs
            // the page kilobytes of code.
            let index = match terms.binary_search_by_key(order, |t| t.0) {
                Ok(i) => i,
                Err(i) => {
                    terms.insert(i, (*order, DVector::from_element(n, C64::new(0.0, 0.0))));
                    i
                }
            };
            asm.add_point_force(model, load.body, load.at, force, &mut terms[index].1);
        }
    }
    let Some(base_hz) = base_hz else {
        return Err(SolveError::Request(
            "the model has no periodic load (kind \"periodic\"): nothing to analyse".to_owned(),
        ));
    };

    let solver = Harmonic::new(asm, modes, Method::Auto);
    let mut static_part = DVector::zeros(n);
    if let Some((_, f0)) = terms.iter().find(|(o, _)| *o == 0)
        && f0.iter().any(|v| v.re != 0.0)
    {
        if modes.rigid_count() > 0 {
            return Err(SolveError::NotHeld {
                rigid_modes: modes.rigid_count(),
            });
        }
        // By the modes (`Σ φ_i φ_iᵀ F / ω_i²`), not by factoring the assembled K, in which a
        // 1e12 N/m joint's stiffness swamps a soft mount's few N/m.
        let f0 = f0.map(|c| C64::new(c.re, 0.0));
        static_part = solver.solve(0.0, &f0).x.map(|c| c.re);
    }

    let mut harmonics = Vec::new();
    let mut near_resonance = Vec::new();
    for (order, force) in terms.iter().filter(|(o, _)| *o > 0) {
        let frequency_hz = base_hz * *order as f64;
        let omega = frequency_hz * std::f64::consts::TAU;
        let solution = solver.solve(omega, force);
        let x = (0..n).map(|k| solution.dof(k, modes)).collect();
        harmonics.push(HarmonicTerm {
            order: *order,
            frequency_hz,
            x,
        });
        for (mode, fi, zeta, damped_pole) in resonances(modes, poles) {
            if (frequency_hz - fi).abs() <= NEAR_RESONANCE * fi {
                // By order (the loop's), then by the resonance's frequency.
                let at = near_resonance.partition_point(|x: &NearResonance| {
                    x.order < *order || (x.order == *order && x.mode_frequency_hz <= fi)
                });
                near_resonance.insert(
                    at,
                    NearResonance {
                        order: *order,
                        frequency_hz,
                        mode: mode + 1,
                        mode_frequency_hz: fi,
                        damping_ratio: zeta,
                        damped_pole,
                        natural_frequency_hz: modes.frequency_hz(mode),
                    },
                );
            }
        }
    }
    let samples = samples.max(2);
    let period = 1.0 / base_hz;
    let times: Vec<f64> = (0..samples)
        .map(|k| period * k as f64 / samples as f64)
        .collect();
    let series = (0..n)
        .map(|k| {
            let mut values = vec![static_part[k]; samples];
            for h in &harmonics {
                let x = h.x[k]?;
                let w = h.frequency_hz * std::f64::consts::TAU;
                for (v, t) in values.iter_mut().zip(&times) {
                    *v += (x * C64::from_polar(1.0, w * t)).re;
                }
            }
            Some(values)
        })
        .collect();
    Ok(PeriodicResponse {
        base_hz,
        static_part,
        harmonics,
        near_resonance,
        times,
        samples: series,
    })
}

/// The resonances `(mode, f (Hz), ζ, damped pole)`: each elastic mode no dashpot deforms at its
/// natural frequency, and each oscillating damped pole, with the mode it belongs to (or, for a
/// pair the matching left without one, the nearest coupled mode).
fn resonances(modes: &Modes, poles: &DampedPoles) -> Vec<(usize, f64, f64, bool)> {
    let mut out: Vec<(usize, f64, f64, bool)> = (0..modes.len())
        .filter(|&i| !modes.rigid[i] && !poles.is_coupled(i))
        .map(|i| {
            let zeta = (modes.modal_damping[i] / (2.0 * modes.omega[i])).max(0.0);
            (i, modes.frequency_hz(i), zeta, false)
        })
        .collect();
    for p in &poles.oscillating {
        let mode = p.mode.unwrap_or_else(|| {
            poles
                .coupled
                .iter()
                .copied()
                .min_by(|&a, &b| {
                    (modes.omega[a] - p.omega_n)
                        .abs()
                        .total_cmp(&(modes.omega[b] - p.omega_n).abs())
                })
                .expect("a pole belongs to some coupled mode")
        });
        out.push((mode, p.frequency_hz(), p.zeta, true));
    }
    out
}

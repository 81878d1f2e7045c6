//! The frequencies of a sweep: the even grid the user asked for, plus points around every
//! resonance inside it so that no peak is missed or drawn too low.
//!
//! The resonances are the undamped natural frequencies f_i with their damping ζ_i (exact with
//! Rayleigh damping, `ζ = Ĉ_ii / 2ω_i`), and, with dashpots, the damped poles of the
//! state-space problem in place of the modes they couple (`f = |λ|/2π`, `ζ = −Re λ/|λ|`):
//! a strong dashpot moves a peak far from every f_i (a locked absorber peaks at the frequency
//! of the locked system), so only the poles say where it is. Without the poles (a page that
//! draws before it has solved the state-space problem), the coupled modes are refined with the
//! estimate `ζ ≈ Ĉ_ii / 2ω_i`, which is right for light dashpots only.
//!
//! A damped peak is about `2 ζ f` wide (half-power); when that is narrower than the grid,
//! points are added at `f (1 ± s ζ)` for s = 0.1 … 5, at f and at the displacement peak of
//! an isolated mode, `f sqrt(1 − 2ζ²)`: for a well separated mode the sampled peak is then
//! within 0.2 % of the true one. An undamped mode has an unbounded peak; points are placed
//! near it, never on it, at `f (1 ± δ)` for δ = 1e-4 … 1e-2, so that a chart shows the curve
//! rising to its clip. A lightly damped peak gets both sets, each offset at least
//! [`MIN_OFFSET`] (so a tiny ζ cannot collapse its points onto the pole) and the undamped set
//! only beyond `5 ζ`, where the damped one ends.

use super::modes::Modes;
use super::statespace::DampedPoles;
use crate::model::{Spacing, Sweep};

const DAMPED_STEPS: [f64; 11] = [0.1, 0.2, 0.3, 0.4, 0.5, 0.7, 1.0, 1.5, 2.0, 3.0, 5.0];
const UNDAMPED_STEPS: [f64; 5] = [1e-4, 3e-4, 1e-3, 3e-3, 1e-2];
/// Smallest relative offset of a refinement point from its resonance: far above the 1e-12 at
/// which two frequencies count as one, far below any peak a chart can show.
pub const MIN_OFFSET: f64 = 1e-9;

/// The even grid of a sweep (Hz).
pub fn base_grid(sweep: &Sweep) -> Vec<f64> {
    let n = sweep.points.max(2);
    let (a, b) = (sweep.f_min_hz, sweep.f_max_hz);
    (0..n)
        .map(|k| {
            let t = k as f64 / (n - 1) as f64;
            match sweep.spacing {
                Spacing::Linear => a + (b - a) * t,
                Spacing::Log => a * (b / a).powf(t),
            }
        })
        .collect()
}

/// The sweep's grid with refinement points around each resonance in range (Hz), ascending and
/// without duplicates. `poles` are the damped poles of the modes' state-space problem
/// ([`super::statespace::damped_poles`], or [`super::Analysis::poles`]); give them whenever
/// the model has dashpots and they are known. With `None`, or with proportional damping, the
/// undamped modes are refined with their modal damping.
pub fn sweep_frequencies(sweep: &Sweep, modes: &Modes, poles: Option<&DampedPoles>) -> Vec<f64> {
    let mut freqs = base_grid(sweep);
    let (a, b) = (sweep.f_min_hz, sweep.f_max_hz);
    let n = sweep.points.max(2) as f64;
    let step = |f: f64| match sweep.spacing {
        Spacing::Linear => (b - a) / (n - 1.0),
        Spacing::Log => f * ((b / a).powf(1.0 / (n - 1.0)) - 1.0),
    };
    let mut resonances: Vec<(f64, f64)> = Vec::new();
    for i in 0..modes.len() {
        if modes.rigid[i] || poles.is_some_and(|p| p.is_coupled(i)) {
            continue;
        }
        let zeta = (modes.modal_damping[i] / (2.0 * modes.omega[i])).max(0.0);
        resonances.push((modes.frequency_hz(i), zeta));
    }
    if let Some(p) = poles {
        resonances.extend(p.oscillating.iter().map(|p| (p.frequency_hz(), p.zeta)));
    }
    for (f, zeta) in resonances {
        if f < a || f > b {
            continue;
        }
        let grid = 2.0 * step(f);
        let mut offsets: Vec<f64> = Vec::new();
        if zeta > 0.0 {
            // The isolated mode's peak, where it is told from f itself (else f is the peak to
            // within ζ² < MIN_OFFSET).
            if zeta < std::f64::consts::FRAC_1_SQRT_2 && zeta * zeta >= MIN_OFFSET {
                freqs.push(f * (1.0 - 2.0 * zeta * zeta).sqrt());
            }
            freqs.push(f);
            offsets.extend(
                DAMPED_STEPS
                    .iter()
                    .map(|s| s * zeta)
                    .filter(|&d| d >= MIN_OFFSET),
            );
        }
        let reach = 5.0 * zeta;
        offsets.extend(UNDAMPED_STEPS.iter().copied().filter(|&d| d > reach));
        for d in offsets {
            if d * f < grid {
                freqs.push(f * (1.0 - d));
                freqs.push(f * (1.0 + d));
            }
        }
    }
    freqs.retain(|f| *f >= a && *f <= b && f.is_finite());
    crate::sort::by_key(&mut freqs, |&f| f);
    freqs.dedup_by(|x, y| (*x - *y).abs() <= 1e-12 * y.abs().max(1e-300));
    freqs
}

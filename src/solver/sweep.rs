//! The frequencies of a sweep: the even grid the user asked for, plus points around every
//! natural frequency inside it so that no resonance peak is missed or drawn too low.
//!
//! A damped mode's peak is about `2 ζ f_i` wide (half-power), with `ζ = Ĉ_ii / 2ω_i` from the
//! diagonal of ΦᵀCΦ (exact with Rayleigh damping, an estimate with dashpots: it only sets where
//! to sample); when that is narrower than the grid, points are added at `f_i (1 + s ζ)` for s = ±0.1 … ±5 (where finer than the grid)
//! and at the displacement peak of the isolated mode, `f_i sqrt(1 − 2ζ²)`: for a well
//! separated mode the sampled peak is then within 0.2 % of the true one.
//! An undamped mode has an unbounded peak; points are placed near it, never on it, at
//! `f_i (1 ± δ)` for δ = 1e-4 … 1e-2, so that a chart shows the curve rising to its clip.

use super::modes::Modes;
use crate::model::{Spacing, Sweep};

const DAMPED_STEPS: [f64; 11] = [0.1, 0.2, 0.3, 0.4, 0.5, 0.7, 1.0, 1.5, 2.0, 3.0, 5.0];
const UNDAMPED_STEPS: [f64; 5] = [1e-4, 3e-4, 1e-3, 3e-3, 1e-2];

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

/// The sweep's grid with refinement points around each natural frequency in range (Hz),
/// ascending and without duplicates.
pub fn sweep_frequencies(sweep: &Sweep, modes: &Modes) -> Vec<f64> {
    let mut freqs = base_grid(sweep);
    let (a, b) = (sweep.f_min_hz, sweep.f_max_hz);
    let n = sweep.points.max(2) as f64;
    for i in 0..modes.len() {
        if modes.rigid[i] {
            continue;
        }
        let f = modes.frequency_hz(i);
        if f < a || f > b {
            continue;
        }
        let step = match sweep.spacing {
            Spacing::Linear => (b - a) / (n - 1.0),
            Spacing::Log => f * ((b / a).powf(1.0 / (n - 1.0)) - 1.0),
        };
        // The width of the peak from the diagonal of ΦᵀCΦ: exact with proportional damping,
        // a close estimate with dashpots, and the same whether or not the exact damped modes
        // have been computed (so the page and the command line sample alike).
        let zeta = (modes.modal_damping[i] / (2.0 * modes.omega[i])).max(0.0);
        if zeta > 0.0 {
            if zeta < std::f64::consts::FRAC_1_SQRT_2 {
                freqs.push(f * (1.0 - 2.0 * zeta * zeta).sqrt());
            }
            freqs.push(f);
            for s in DAMPED_STEPS {
                let offset = s * zeta * f;
                if offset < 2.0 * step {
                    freqs.push(f - offset);
                    freqs.push(f + offset);
                }
            }
        } else {
            for d in UNDAMPED_STEPS {
                let offset = d * f;
                if offset < 2.0 * step {
                    freqs.push(f * (1.0 - d));
                    freqs.push(f * (1.0 + d));
                }
            }
        }
    }
    freqs.retain(|f| *f >= a && *f <= b && f.is_finite());
    freqs.sort_by(f64::total_cmp);
    freqs.dedup_by(|x, y| (*x - *y).abs() <= 1e-12 * y.abs().max(1e-300));
    freqs
}

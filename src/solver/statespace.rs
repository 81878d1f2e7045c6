//! Damped modes of a non-proportionally damped system from its state-space eigenvalues.
//!
//! In the mass-normalised modal coordinates `x = Φ q` the equation of motion reads
//! `q̈ + Ĉ q̇ + Ω² q = Φᵀ f` with `Ω² = diag(ω_i²)` and `Ĉ = ΦᵀCΦ` (full when dashpots act),
//! built here as `Ĉ = diag(α + β ω_i²) + Vᵀ G_d V`, `V = A_d Φ`, so that no stiff spring's
//! rounding in the assembled C reaches it. Its state matrix in `(Ω q, q̇)`,
//! `[[0, Ω], [−Ω, −Ĉ]]` (2n × 2n), has eigenvalues `λ = −ζ ω_n ± i ω_n sqrt(1 − ζ²)` for every
//! oscillating mode, so `ω_n = |λ|`, `ζ = −Re λ / |λ|` and the damped frequency is `Im λ`.
//! Overdamped modes give pairs of real eigenvalues. These eigenvalues are the poles of the
//! harmonic response: its peaks sit near them, not near the undamped ω_i, when a dashpot is
//! strong (a locked absorber), which is why the sweep and the periodic warnings use them.
//!
//! Only the modes some dashpot deforms are coupled; the others keep the Rayleigh formula of
//! [`super::modes`] exactly, and are left out of the state-space problem. Each oscillating
//! pair is matched to the coupled undamped mode of nearest frequency (in order, when the
//! counts agree); an elastic mode left without a pair is overdamped.
//!
//! The eigenvalues come from [`super::lowrank`] where the dashpots' components are few for
//! the modes (the roots of the characteristic polynomial through an r × r determinant),
//! else, or where it declines, from [`super::hqr`] (natively faer's for large matrices),
//! with nalgebra's `Schur` as the fallback; the iterations the last two may spend are a
//! [`Budget`] (the default one converges on every model seen;
//! [`with_budget`] narrows it, which is how the tests reach the fallback and the failure).

use std::cell::Cell;

use nalgebra::{Complex, DMatrix, Schur};

use super::assemble::Assembly;
use super::error::SolveError;
use super::modes::{ModeDamping, Modes};

/// An eigenvalue with `Im λ` at most this fraction of `|λ|` is taken as real (no oscillation).
const REAL_TOLERANCE: f64 = 1e-9;
/// A dashpot row deforms a mode when `|a·φ|` exceeds this fraction of `Σ |a_k φ_k|`: a smaller
/// value is what is left of an exact cancellation (two ends moving alike) by rounding.
const NEGLIGIBLE: f64 = 1e-10;

/// Iterations the damped-mode eigenvalue solvers may spend.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Budget {
    /// QR iterations per eigenvalue in [`super::hqr`] (0: deflations that need none only).
    pub hqr_iterations: usize,
    /// Iterations of nalgebra's `Schur`, the fallback, per row of the state matrix (0: no
    /// fallback).
    pub schur_iterations_per_row: usize,
}

impl Budget {
    /// What an analysis uses.
    pub const DEFAULT: Budget = Budget {
        hqr_iterations: super::hqr::MAX_ITERATIONS,
        schur_iterations_per_row: 300,
    };
}

thread_local! {
    static BUDGET: Cell<Budget> = const { Cell::new(Budget::DEFAULT) };
}

/// Runs `f` with the damped-mode eigenvalue solvers held to `budget` on this thread (the
/// default is restored afterwards, also on a panic).
pub fn with_budget<R>(budget: Budget, f: impl FnOnce() -> R) -> R {
    struct Restore(Budget);
    impl Drop for Restore {
        fn drop(&mut self) {
            BUDGET.with(|b| b.set(self.0));
        }
    }
    let _restore = Restore(BUDGET.with(|b| b.replace(budget)));
    f()
}

/// The dashpots seen from the modes: `V = A_d Φ` (one row per dashpot component with a value
/// > 0), the matching values `g`, and which modes some dashpot deforms.
#[derive(Clone, Debug)]
pub struct DashpotModes {
    pub v: DMatrix<f64>,
    pub g: Vec<f64>,
    pub coupled: Vec<bool>,
}

impl DashpotModes {
    pub fn new(asm: &Assembly, modes: &Modes) -> DashpotModes {
        let n = modes.len();
        let rows: Vec<(&[usize], &[f64])> = asm
            .dashpot_rows
            .iter()
            .flat_map(|link| {
                (0..3)
                    .filter(|&r| link.values[r] > 0.0)
                    .map(move |r| (link.dofs.as_slice(), &link.rows[r][..]))
            })
            .collect();
        let g: Vec<f64> = asm
            .dashpot_rows
            .iter()
            .flat_map(|link| link.values.iter().copied().filter(|&c| c > 0.0))
            .collect();
        let mut v = DMatrix::zeros(g.len(), n);
        let mut coupled = vec![false; n];
        // Mode by mode, so that each shape is read down its column.
        for (i, coupled) in coupled.iter_mut().enumerate() {
            let phi = modes.shapes.column(i);
            for (row, (dofs, a)) in rows.iter().enumerate() {
                let (mut sum, mut size) = (0.0, 0.0);
                for (&k, a) in dofs.iter().zip(a.iter()) {
                    let t = a * phi[k];
                    sum += t;
                    size += t.abs();
                }
                if sum.abs() > NEGLIGIBLE * size {
                    *coupled = true;
                }
                v[(row, i)] = sum;
            }
        }
        DashpotModes { v, g, coupled }
    }
}

/// The eigenvalues of the state matrix, in modal coordinates, for the modes in `keep`.
///
/// A rigid-body mode's displacement coordinate is a zero column of the state matrix (nothing
/// depends on where a free body is), so it contributes an exact eigenvalue 0 and is left out;
/// its velocity coordinate stays, since dashpots and α damp it. This also spares the QR
/// iteration the exact zero blocks it converges poorly on.
pub fn state_eigenvalues(
    asm: &Assembly,
    modes: &Modes,
    keep: &[usize],
) -> Result<Vec<Complex<f64>>, SolveError> {
    let dashpots = DashpotModes::new(asm, modes);
    if BUDGET.with(Cell::get) == Budget::DEFAULT
        && let Some(values) = through_low_rank(asm, modes, keep, &dashpots)
    {
        return Ok(values);
    }
    let (v, g) = (&dashpots.v, &dashpots.g);
    let n = keep.len();
    let c_hat = DMatrix::from_fn(n, n, |a, b| {
        let (i, j) = (keep[a], keep[b]);
        let mut c: f64 = (0..g.len()).map(|r| g[r] * v[(r, i)] * v[(r, j)]).sum();
        if a == b {
            c += asm.alpha + asm.beta * modes.omega[i] * modes.omega[i];
        }
        c
    });
    let elastic: Vec<usize> = (0..n).filter(|&a| !modes.rigid[keep[a]]).collect();
    let ne = elastic.len();
    // State (ω q_e, v): d(ω q_e)/dt = ω v_e, v̇ = −ω (ω q_e) − Ĉ v. Scaling the displacements
    // by ω (a similarity, so the same eigenvalues) balances the matrix: its entries are all of
    // the order of ω instead of 1 and ω².
    let mut a = DMatrix::zeros(ne + n, ne + n);
    for (row, &e) in elastic.iter().enumerate() {
        let w = modes.omega[keep[e]];
        a[(row, ne + e)] = w;
        a[(ne + e, row)] = -w;
    }
    for i in 0..n {
        for j in 0..n {
            a[(ne + i, ne + j)] = -c_hat[(i, j)];
        }
    }
    // A backward-stable eigensolver gives the eigenvalues of a matrix within a few N ε |A| of
    // this one: a real part that small is its rounding, not damping (a mode the dashpots
    // hardly deform by rounding of its shape read ζ = 8.8e-35, which is 0), and is taken as 0.
    let resolution = 4.0 * (a.nrows() as f64) * f64::EPSILON * a.amax();
    let mut values = matrix_eigenvalues(a, BUDGET.with(Cell::get))?;
    for l in &mut values {
        if l.re.abs() <= resolution {
            l.re = 0.0;
        }
    }
    Ok(values)
}

/// [`state_eigenvalues`] by [`super::lowrank`], where its iterations cost less than the QR
/// iteration's (about `12 N³` for the N × N state matrix) would: few dashpot components for
/// the modes (on the 30-body chain, 10 for 90 modes, the damped poles take 3.9 ms instead of
/// 10.8). `None` where they would not, or did not settle.
fn through_low_rank(
    asm: &Assembly,
    modes: &Modes,
    keep: &[usize],
    dashpots: &DashpotModes,
) -> Option<Vec<Complex<f64>>> {
    let omega: Vec<f64> = keep
        .iter()
        .map(|&i| if modes.rigid[i] { 0.0 } else { modes.omega[i] })
        .collect();
    let rigid: Vec<bool> = keep.iter().map(|&i| modes.rigid[i]).collect();
    let d: Vec<f64> = keep
        .iter()
        .map(|&i| asm.alpha + asm.beta * modes.omega[i] * modes.omega[i])
        .collect();
    let (v, g) = (&dashpots.v, &dashpots.g);
    let b = DMatrix::from_fn(g.len(), keep.len(), |r, a| g[r].sqrt() * v[(r, keep[a])]);
    let f = super::lowrank::Factored {
        omega: &omega,
        rigid: &rigid,
        d: &d,
        b: &b,
    };
    let order = f.order();
    let qr = 12 * order * order * order;
    // Small problems take it whatever the count says: both routes cost microseconds there,
    // and its roots are each accurate to their own size where the QR iteration's are accurate
    // to the largest entry's (a light mode's ζ = 1e-5 beside a 1e10 N·s/m dashpot).
    if order > ALWAYS_LOW_RANK_UP_TO && f.cost_per_iteration() * LOW_RANK_ITERATIONS > qr {
        return None;
    }
    let mut values = super::lowrank::eigenvalues(&f)?;
    // The iteration starts off the real axis, so a real root comes back with an imaginary
    // part at the rounding (1e-48 on −4e-7 beside a 1e9 N·s/m dashpot): it is real, as the QR
    // iteration returns it, before anything reads it as an oscillation. And each root is
    // accurate to its own size (not the largest entry's, as the QR iteration's): a real part
    // within a few N ε of |λ| is rounding, a larger one damping (ζ = 1e-5 beside a dashpot
    // whose entry is 1e10 is kept).
    let resolution = 4.0 * (order as f64) * f64::EPSILON;
    for l in &mut values {
        let size = l.norm();
        if l.im.abs() <= REAL_TOLERANCE * size {
            l.im = 0.0;
        }
        if l.re.abs() <= resolution * size {
            l.re = 0.0;
        }
    }
    Some(values)
}

/// State matrices up to this order always try [`through_low_rank`] first.
const ALWAYS_LOW_RANK_UP_TO: usize = 40;

/// The iterations [`through_low_rank`] is assumed to take, for its choice.
const LOW_RANK_ITERATIONS: usize = 6;

/// The eigenvalues of a real square matrix: [`super::hqr`], else nalgebra's `Schur`, within
/// `budget`.
pub fn matrix_eigenvalues(
    a: DMatrix<f64>,
    budget: Budget,
) -> Result<Vec<Complex<f64>>, SolveError> {
    #[cfg(not(target_arch = "wasm32"))]
    if budget == Budget::DEFAULT
        && a.nrows() >= FAER_FROM
        && let Some(values) = faer_eigenvalues(&a)
    {
        return Ok(values);
    }
    if let Some(values) = super::hqr::eigenvalues_within(a.clone(), budget.hqr_iterations) {
        return Ok(values);
    }
    // nalgebra's QR iteration can stall at the tightest deflation tolerance on matrices with
    // clustered eigenvalues; a slightly looser one still gives eigenvalues accurate to about
    // that tolerance times the matrix norm.
    let size = a.nrows();
    let iterations = budget.schur_iterations_per_row * size.max(10);
    let schur = (iterations > 0)
        .then(|| {
            [f64::EPSILON, 1e-14, 1e-13, 1e-12, 1e-11]
                .into_iter()
                .find_map(|eps| Schur::try_new(a.clone(), eps, iterations))
        })
        .flatten()
        .ok_or(SolveError::NoConvergence {
            what: "the damped modes",
        })?;
    Ok(schur.complex_eigenvalues().iter().copied().collect())
}

/// From this size of state matrix on, natively, faer's eigenvalues (blocked Hessenberg
/// reduction, multishift QR with aggressive early deflation) come first: 1.8 times the speed
/// of [`super::hqr`] on the 100-body chain's (600 × 600), but no faster on the 30-body
/// chain's (180 × 180).
#[cfg(not(target_arch = "wasm32"))]
const FAER_FROM: usize = 300;

#[cfg(not(target_arch = "wasm32"))]
fn faer_eigenvalues(a: &DMatrix<f64>) -> Option<Vec<Complex<f64>>> {
    if a.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let n = a.nrows();
    let values = faer::MatRef::from_column_major_slice(a.as_slice(), n, n).eigenvalues();
    super::avx::clear_upper_state();
    let values = values.ok()?;
    Some(values.iter().map(|c| Complex::new(c.re, c.im)).collect())
}

/// One oscillating pair of state-space eigenvalues `λ, λ̄`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pole {
    /// `|λ|` (rad/s): the natural frequency of the damped mode.
    pub omega_n: f64,
    /// `−Re λ / |λ|`.
    pub zeta: f64,
    /// `Im λ` (rad/s): the damped natural frequency.
    pub omega_d: f64,
    /// The undamped mode (index from 0) this pair belongs to, whose damping it gives.
    pub mode: Option<usize>,
}

impl Pole {
    /// `|λ| / 2π` (Hz).
    pub fn frequency_hz(&self) -> f64 {
        self.omega_n / std::f64::consts::TAU
    }
}

/// The poles of the dashpot-coupled modes: everything the damped modes, the sweep's refinement
/// and the periodic warnings need from the state-space problem, computed once.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DampedPoles {
    /// The modes some dashpot deforms (indices from 0), ascending: the poles replace their
    /// undamped frequencies and estimated damping. Empty with proportional damping.
    pub coupled: Vec<usize>,
    /// One eigenvalue of each oscillating conjugate pair, ascending `ω_n`.
    pub oscillating: Vec<Pole>,
    /// The real eigenvalues (1/s): motions that decay without oscillating.
    pub real: Vec<f64>,
    /// Coupled elastic modes left without an oscillating pair: overdamped.
    pub overdamped: Vec<usize>,
}

impl DampedPoles {
    /// Whether mode i's damping and resonance come from these poles (a dashpot deforms it).
    pub fn is_coupled(&self, i: usize) -> bool {
        self.coupled.binary_search(&i).is_ok()
    }

    /// Damping ratio and damped frequency of each undamped mode.
    pub fn mode_damping(&self, modes: &Modes) -> Vec<ModeDamping> {
        let mut damping: Vec<ModeDamping> = (0..modes.len())
            .map(|i| {
                super::modes::rayleigh_damping(
                    modes.omega[i],
                    modes.rigid[i],
                    modes.modal_damping[i],
                )
            })
            .collect();
        for &i in &self.coupled {
            if !modes.rigid[i] {
                damping[i] = ModeDamping {
                    ratio: None,
                    damped_omega: None,
                    overdamped: self.overdamped.contains(&i),
                };
            }
        }
        for p in &self.oscillating {
            if let Some(i) = p.mode {
                damping[i] = ModeDamping {
                    ratio: Some(p.zeta),
                    damped_omega: Some(p.omega_d),
                    overdamped: false,
                };
            }
        }
        damping
    }
}

/// The state-space poles of the modes some dashpot deforms, each oscillating pair matched to
/// its undamped mode. Cheap (nothing to solve) with proportional damping.
pub fn damped_poles(asm: &Assembly, modes: &Modes) -> Result<DampedPoles, SolveError> {
    let n = modes.len();
    let coupled: Vec<usize> = if asm.is_proportional() {
        Vec::new()
    } else {
        let d = DashpotModes::new(asm, modes);
        (0..n).filter(|&i| d.coupled[i]).collect()
    };
    if coupled.is_empty() {
        return Ok(DampedPoles::default());
    }
    let eigenvalues = state_eigenvalues(asm, modes, &coupled)?;
    let mut oscillating: Vec<Pole> = eigenvalues
        .iter()
        .filter(|l| l.im > REAL_TOLERANCE * l.norm())
        .map(|l| Pole {
            omega_n: l.norm(),
            // A model's springs, masses and dashpots (all ≥ 0) only take energy out: no pole
            // lies right of the axis, and a real part of +4e-41 on a 5 MHz mode (ζ = −4e-41,
            // where +1e-19 is exact) is the state matrix's rounding, read as 0.
            zeta: (-l.re / l.norm()).max(0.0),
            omega_d: l.im,
            mode: None,
        })
        .collect();
    crate::sort::by_key(&mut oscillating, |p| p.omega_n);
    let real: Vec<f64> = eigenvalues
        .iter()
        .filter(|l| l.im.abs() <= REAL_TOLERANCE * l.norm())
        .map(|l| l.re)
        .collect();

    let elastic: Vec<usize> = coupled
        .iter()
        .copied()
        .filter(|&i| !modes.rigid[i])
        .collect();
    let mut mode_used = vec![false; n];
    if oscillating.len() == elastic.len() {
        for (&i, p) in elastic.iter().zip(oscillating.iter_mut()) {
            p.mode = Some(i);
            mode_used[i] = true;
        }
    } else {
        // Fewer pairs than elastic modes (some are overdamped; more pairs cannot happen, as
        // each rigid-body mode adds one real eigenvalue only): give each pair to the nearest
        // unmatched mode, closest pairs first.
        let mut candidates: Vec<(f64, usize, usize)> = Vec::new();
        for (p, pole) in oscillating.iter().enumerate() {
            for &i in &elastic {
                let wn = pole.omega_n;
                let distance = (wn - modes.omega[i]).abs() / modes.omega[i].max(wn);
                candidates.push((distance, p, i));
            }
        }
        crate::sort::by_key(&mut candidates, |c| c.0);
        let mut pair_used = vec![false; oscillating.len()];
        for (_, p, i) in candidates {
            if pair_used[p] || mode_used[i] {
                continue;
            }
            pair_used[p] = true;
            mode_used[i] = true;
            oscillating[p].mode = Some(i);
        }
    }
    let overdamped = elastic.iter().copied().filter(|&i| !mode_used[i]).collect();
    Ok(DampedPoles {
        coupled,
        oscillating,
        real,
        overdamped,
    })
}

/// Damping ratio and damped frequency of each undamped mode.
pub fn mode_damping(asm: &Assembly, modes: &Modes) -> Result<Vec<ModeDamping>, SolveError> {
    Ok(damped_poles(asm, modes)?.mode_damping(modes))
}

// Natively only: the page does not link faer.
#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use crate::model::Model;

    /// faer's eigenvalues (used natively for large state matrices) are the same set as
    /// [`super::super::hqr`]'s, on a chain's state matrix with dashpots.
    #[test]
    fn faer_and_hqr_give_the_same_damped_poles() {
        let model = Model::check(&crate::catalog::generated_chain(12, true)).unwrap();
        let asm = Assembly::new(&model);
        let modes = Modes::undamped(&asm).unwrap();
        let keep: Vec<usize> = (0..modes.len()).collect();
        // The state matrix of `state_eigenvalues` (every mode kept, none rigid).
        let dashpots = DashpotModes::new(&asm, &modes);
        let n = keep.len();
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        for i in 0..n {
            a[(i, n + i)] = modes.omega[i];
            a[(n + i, i)] = -modes.omega[i];
            for j in 0..n {
                let c: f64 = (0..dashpots.g.len())
                    .map(|r| dashpots.g[r] * dashpots.v[(r, i)] * dashpots.v[(r, j)])
                    .sum();
                a[(n + i, n + j)] = -c
                    - if i == j {
                        asm.alpha + asm.beta * modes.omega[i].powi(2)
                    } else {
                        0.0
                    };
            }
        }
        let mut by_faer = faer_eigenvalues(&a).unwrap();
        let mut by_hqr = crate::solver::hqr::eigenvalues(a).unwrap();
        let key =
            |a: &Complex<f64>, b: &Complex<f64>| a.im.total_cmp(&b.im).then(a.re.total_cmp(&b.re));
        by_faer.sort_by(key);
        by_hqr.sort_by(key);
        let top = by_hqr.iter().fold(0.0f64, |m, l| m.max(l.norm()));
        assert_eq!(by_faer.len(), 72);
        for (f, h) in by_faer.iter().zip(&by_hqr) {
            assert!((f - h).norm() <= 1e-10 * top, "{f} vs {h}");
        }
    }
}

//! Damped modes of a non-proportionally damped system from its state-space eigenvalues.
//!
//! In the mass-normalised modal coordinates `x = Φ q` the equation of motion reads
//! `q̈ + Ĉ q̇ + Ω² q = Φᵀ f` with `Ω² = diag(ω_i²)` and `Ĉ = ΦᵀCΦ` (full when dashpots act).
//! Its state matrix in `(Ω q, q̇)`, `[[0, Ω], [−Ω, −Ĉ]]` (2n × 2n), has eigenvalues `λ = −ζ ω_n ± i ω_n sqrt(1 − ζ²)`
//! for every oscillating mode, so `ω_n = |λ|`, `ζ = −Re λ / |λ|` and the damped frequency is
//! `Im λ`. Overdamped modes give pairs of real eigenvalues.
//!
//! Only the modes some dashpot deforms are coupled; the others keep the Rayleigh formula of
//! [`super::modes`] exactly, and are left out of the state-space problem. Each oscillating
//! pair is matched to the coupled undamped mode of nearest frequency (in order, when the
//! counts agree); an elastic mode left without a pair is overdamped.

use nalgebra::{DMatrix, Schur};

use super::assemble::Assembly;
use super::error::SolveError;
use super::modes::{ModeDamping, Modes};

/// An eigenvalue with `Im λ` at most this fraction of `|λ|` is taken as real (no oscillation).
const REAL_TOLERANCE: f64 = 1e-9;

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
) -> Result<Vec<nalgebra::Complex<f64>>, SolveError> {
    let phi = modes.shapes.select_columns(keep);
    let c_hat = phi.transpose() * &asm.damping * &phi;
    let elastic: Vec<usize> = (0..keep.len()).filter(|&a| !modes.rigid[keep[a]]).collect();
    let (ne, n) = (elastic.len(), keep.len());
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
    if let Some(values) = super::hqr::eigenvalues(a.clone()) {
        return Ok(values);
    }
    // nalgebra's QR iteration can stall at the tightest deflation tolerance on matrices with
    // clustered eigenvalues; a slightly looser one still gives eigenvalues accurate to about
    // that tolerance times the matrix norm.
    let size = ne + n;
    let schur = [f64::EPSILON, 1e-14, 1e-13, 1e-12, 1e-11]
        .into_iter()
        .find_map(|eps| Schur::try_new(a.clone(), eps, 300 * size.max(10)))
        .ok_or(SolveError::NoConvergence {
            what: "the damped modes",
        })?;
    Ok(schur.complex_eigenvalues().iter().copied().collect())
}

/// Damping ratio and damped frequency of each undamped mode.
pub fn mode_damping(asm: &Assembly, modes: &Modes) -> Result<Vec<ModeDamping>, SolveError> {
    // Modes no dashpot deforms keep a diagonal row of Ĉ (the Rayleigh part): they decouple
    // and have the proportional formula; only the coupled ones need the state-space problem.
    let n = modes.len();
    let phi = &modes.shapes;
    let cd_hat = phi.transpose() * &asm.dashpots * phi;
    let scale = cd_hat.amax();
    let coupled: Vec<usize> = (0..n)
        .filter(|&i| scale > 0.0 && cd_hat.row(i).amax() > 1e-12 * scale)
        .collect();
    let mut damping: Vec<ModeDamping> = (0..n)
        .map(|i| {
            super::modes::rayleigh_damping(modes.omega[i], modes.rigid[i], modes.modal_damping[i])
        })
        .collect();
    if coupled.is_empty() {
        return Ok(damping);
    }
    let eigenvalues = state_eigenvalues(asm, modes, &coupled)?;
    // One eigenvalue of each oscillating conjugate pair: ω_n and ζ.
    let mut pairs: Vec<(f64, f64, f64)> = eigenvalues
        .iter()
        .filter(|l| l.im > REAL_TOLERANCE * l.norm())
        .map(|l| (l.norm(), -l.re / l.norm(), l.im))
        .collect();
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));

    let elastic: Vec<usize> = coupled
        .iter()
        .copied()
        .filter(|&i| !modes.rigid[i])
        .collect();
    for &i in &elastic {
        damping[i] = ModeDamping {
            ratio: None,
            damped_omega: None,
            overdamped: false,
        };
    }
    if pairs.len() == elastic.len() {
        for (&i, &(_, zeta, wd)) in elastic.iter().zip(&pairs) {
            damping[i] = ModeDamping {
                ratio: Some(zeta),
                damped_omega: Some(wd),
                overdamped: false,
            };
        }
        return Ok(damping);
    }
    // Fewer pairs than elastic modes (some are overdamped): give each pair to the nearest
    // unmatched mode, closest pairs first.
    let mut candidates: Vec<(f64, usize, usize)> = Vec::new();
    for (p, &(wn, _, _)) in pairs.iter().enumerate() {
        for &i in &elastic {
            let distance = (wn - modes.omega[i]).abs() / modes.omega[i].max(wn);
            candidates.push((distance, p, i));
        }
    }
    candidates.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut pair_used = vec![false; pairs.len()];
    let mut mode_used = vec![false; n];
    for (_, p, i) in candidates {
        if pair_used[p] || mode_used[i] {
            continue;
        }
        pair_used[p] = true;
        mode_used[i] = true;
        let (_, zeta, wd) = pairs[p];
        damping[i] = ModeDamping {
            ratio: Some(zeta),
            damped_omega: Some(wd),
            overdamped: false,
        };
    }
    for &i in &elastic {
        if !mode_used[i] {
            damping[i].overdamped = true;
        }
    }
    Ok(damping)
}

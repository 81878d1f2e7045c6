//! Natural frequencies and mode shapes (physics.md § 5).
//!
//! `K φ = ω² M φ` is solved as the symmetric problem `H ψ = ω² ψ`, `H = M^{-1/2} K M^{-1/2}`,
//! `φ = M^{-1/2} ψ` (M is diagonal and positive). Contract of [`Modes`]:
//! - modes are sorted by ascending ω;
//! - shapes are mass-normalised, `ΦᵀMΦ = I`, so `ΦᵀKΦ = diag(ω²)`;
//! - each shape's component of largest magnitude is positive (the first such component when
//!   several tie within 1e-9);
//! - a repeated frequency gets an orthonormal basis of its eigenspace (any basis is right:
//!   what is reported from it, such as a damper's effective mass, sums over the eigenspace);
//! - **rigidity is kinematic**: the rigid-body modes are the motions no spring resists, the
//!   null space of the active rows of the adjacency matrix A (the rows of link components with
//!   a stiffness > 0). That rank is decided on A alone, at [`KINEMATIC_TOLERANCE`]: it depends
//!   on the geometry, never on how stiff or heavy anything is. So a free planar body has
//!   exactly three rigid-body modes, a guided one one per free motion, and a 1e12 N/m joint
//!   leaves every soft mode elastic. Rigid-body modes have ω reported as exactly 0, shapes
//!   that are exactly such motions (M-orthonormalised), and their count is the number of
//!   unrestrained motions. (A held model whose every eigenvalue exceeds the most energy a
//!   kinematically free motion could hold skips the SVD of A.)
//!
//! Two routes compute the elastic modes, chosen per model:
//! - **fast**: nalgebra's symmetric eigensolver on H. Its absolute error is about
//!   `n ε ω²_max`, so it is used only when every elastic ω² is at least [`RESOLVED`] times the
//!   largest (a relative error below about `n` · 2e-10), and when exactly the kinematic number
//!   of eigenvalues lies below that;
//! - **graded**: otherwise (a stiff joint beside soft mounts, masses 1e-9 beside 1e12 kg), the
//!   ω_i are the singular values of the factor `B = G^{1/2} A M^{-1/2}` (`H = BᵀB`, one row per
//!   active link component), computed by Householder QR with column pivoting on the rows sorted
//!   by size, then one-sided Jacobi on `Rᵀ` (Demmel, Gu, Eisenstat, Slapničar, Veselić and
//!   Drmač, "Computing the singular value decomposition with high relative accuracy", 1999).
//!   B is the geometric A with its rows scaled by the stiffnesses and its columns by the
//!   masses, and that algorithm is insensitive to such scalings: each ω_i keeps a relative
//!   accuracy of about ε κ(A), however wide the spread (the tests hold it to bodies merged
//!   into one and to closed forms, from 1e-9 to 1e12 kg and up to 1e12 N/m).
//!
//! The modal stiffness and damping `φᵀKφ`, `φᵀCφ` are summed link by link (`Σ g (aφ)²`), not
//! through the assembled K, in which a stiff joint's 1e12 would swamp a soft mode's few N/m.
//!
//! Damping per mode: with Rayleigh damping `Ĉ = ΦᵀCΦ = diag(α + β ω_i²)` and
//! `ζ_i = Ĉ_ii / (2 ω_i)`. With dashpots C is not proportional: each mode's damping ratio and
//! damped frequency then come from the eigenvalues of the state-space matrix (see
//! [`super::statespace`]).

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use super::assemble::{Assembly, LinkRows};
use super::error::SolveError;
use super::statespace::{self, DampedPoles};

/// The fast route is trusted for elastic modes with `ω² ≥ RESOLVED · ω²_max`: the symmetric
/// eigensolver's absolute error, about `n ε ω²_max`, is then below `n · 2.2e-10` of each ω².
pub const RESOLVED: f64 = 1e-6;

/// A motion is unrestrained when the active rows of A have a singular value of at most this
/// along it, with each column divided by `max(1, its largest entry)`. Each entry is a
/// component of a unit direction, or for a rotation a lever arm in metres, so the scaled
/// entries are at most 1 and this is an absolute measure of geometry: a restraint through an
/// angle below 1e-9 rad or a lever arm below a nanometre (or 1e-9 of the longest beyond 1 m)
/// counts as none. That is what rounding leaves of a spring across a guide turned by 90°
/// (cos 90° = 6e-17) or of springs on one line, and below what coordinates in double precision
/// up to 1e6 m can express.
pub const KINEMATIC_TOLERANCE: f64 = 1e-9;

/// Sweeps of the one-sided Jacobi iteration before giving up (it converges in a handful).
const JACOBI_SWEEPS: usize = 60;

/// Damping of one mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModeDamping {
    /// Damping ratio ζ; `None` for rigid-body and overdamped modes.
    pub ratio: Option<f64>,
    /// Damped natural angular frequency `ω_n sqrt(1 − ζ²)` (rad/s); `None` when not oscillating.
    pub damped_omega: Option<f64>,
    /// The mode's state-space pair decays without oscillating (ζ ≥ 1).
    pub overdamped: bool,
}

/// The modes of an assembled system.
#[derive(Clone, Debug)]
pub struct Modes {
    /// Undamped natural angular frequencies ω_i (rad/s), ascending; 0 for rigid-body modes.
    pub omega: Vec<f64>,
    /// Mass-normalised mode shapes φ_i as columns (n × n).
    pub shapes: DMatrix<f64>,
    /// Whether each mode is a rigid-body mode.
    pub rigid: Vec<bool>,
    /// Diagonal of `M̂ = ΦᵀMΦ` (1 by the normalisation, computed to show it).
    pub modal_mass: Vec<f64>,
    /// Diagonal of `K̂ = ΦᵀKΦ` (ω², per unit modal mass).
    pub modal_stiffness: Vec<f64>,
    /// Diagonal of `Ĉ = ΦᵀCΦ` (1/s per unit modal mass).
    pub modal_damping: Vec<f64>,
    /// Damping of each mode (Rayleigh formula, or the state-space eigenvalues with dashpots).
    pub damping: Vec<ModeDamping>,
    /// Whether the damping is proportional (no dashpots), so that the modes decouple.
    pub proportional: bool,
    /// See [`Modes::damping_is_exact`] (the solver's own, so that only it decides).
    pub(super) damping_exact: bool,
}

impl Modes {
    pub fn len(&self) -> usize {
        self.omega.len()
    }

    pub fn is_empty(&self) -> bool {
        self.omega.is_empty()
    }

    pub fn rigid_count(&self) -> usize {
        self.rigid.iter().filter(|&&r| r).count()
    }

    /// Natural frequency of mode i (Hz).
    pub fn frequency_hz(&self, i: usize) -> f64 {
        self.omega[i] / std::f64::consts::TAU
    }

    pub fn frequencies_hz(&self) -> Vec<f64> {
        (0..self.len()).map(|i| self.frequency_hz(i)).collect()
    }

    pub fn shape(&self, i: usize) -> nalgebra::DVectorView<'_, f64> {
        self.shapes.column(i)
    }

    /// Computes the modes of an assembled system, with the exact damping of each mode.
    pub fn new(asm: &Assembly) -> Result<Modes, SolveError> {
        let mut modes = Modes::undamped(asm)?;
        modes.complete_damping(asm)?;
        Ok(modes)
    }

    /// Whether [`Modes::damping`] is exact: always with proportional damping; with dashpots
    /// once [`Modes::complete_damping`] or [`Modes::complete_damping_with`] has run.
    pub fn damping_is_exact(&self) -> bool {
        self.damping_exact
    }

    /// With dashpots, replaces the estimated damping by the exact one from the state-space
    /// eigenvalues (the expensive part of an analysis with dashpots; a page can do it after it
    /// has drawn the response, which does not need it).
    pub fn complete_damping(&mut self, asm: &Assembly) -> Result<(), SolveError> {
        if !self.damping_exact {
            let poles = statespace::damped_poles(asm, self)?;
            self.complete_damping_with(&poles);
        }
        Ok(())
    }

    /// Replaces the estimated damping by the exact one from damped poles already computed
    /// (by [`statespace::damped_poles`] for these modes), so that a caller who needs the poles
    /// for a sweep as well solves the state-space problem once.
    pub fn complete_damping_with(&mut self, poles: &DampedPoles) {
        if !self.damping_exact {
            self.damping = poles.mode_damping(self);
            self.damping_exact = true;
        }
    }

    /// The modes with the damping of each mode estimated from the diagonal of ΦᵀCΦ
    /// (`ζ ≈ Ĉ_ii / 2ω_i`, exact for proportional damping). Everything else — frequencies,
    /// shapes, the harmonic response built on them — is exact.
    pub fn undamped(asm: &Assembly) -> Result<Modes, SolveError> {
        let n = asm.len();
        if n == 0 {
            // A model with no body (the editor's new model): nothing moves, no mode.
            return Ok(Modes {
                omega: Vec::new(),
                shapes: DMatrix::zeros(0, 0),
                rigid: Vec::new(),
                modal_mass: Vec::new(),
                modal_stiffness: Vec::new(),
                modal_damping: Vec::new(),
                damping: Vec::new(),
                proportional: true,
                damping_exact: true,
            });
        }
        let (lambda, mut shapes, rigid_count) = natural_modes(asm)?;
        let mut omega = Vec::with_capacity(n);
        let mut rigid = Vec::with_capacity(n);
        for (i, &l) in lambda.iter().enumerate() {
            let is_rigid = i < rigid_count;
            rigid.push(is_rigid);
            omega.push(if is_rigid { 0.0 } else { l.sqrt() });
            fix_sign(&mut shapes.as_mut_slice()[i * n..(i + 1) * n]);
        }

        let proportional = asm.is_proportional();
        let modal_mass: Vec<f64> = (0..n)
            .map(|i| {
                shapes.as_slice()[i * n..(i + 1) * n]
                    .iter()
                    .zip(asm.mass.as_slice())
                    .map(|(p, m)| m * p * p)
                    .sum()
            })
            .collect();
        let modal_stiffness = link_energies(&asm.spring_rows, &shapes);
        let dashpot_part = link_energies(&asm.dashpot_rows, &shapes);
        let modal_damping: Vec<f64> = (0..n)
            .map(|i| asm.alpha * modal_mass[i] + asm.beta * modal_stiffness[i] + dashpot_part[i])
            .collect();
        let mut modes = Modes {
            omega,
            shapes,
            rigid,
            modal_mass,
            modal_stiffness,
            modal_damping,
            damping: Vec::new(),
            proportional,
            damping_exact: proportional,
        };
        modes.damping = (0..n)
            .map(|i| rayleigh_damping(modes.omega[i], modes.rigid[i], modes.modal_damping[i]))
            .collect();
        Ok(modes)
    }
}

/// `Σ_links Σ_r g_r (a_r · φ_i)²` for every mode i: the diagonal of `Φᵀ AᵀGA Φ`, summed link by
/// link so that a stiff link does not swamp the others' share in rounding.
fn link_energies(links: &[LinkRows], shapes: &DMatrix<f64>) -> Vec<f64> {
    // Link by link over all modes at once, each DOF's row of Φ read along memory (a column of
    // Φᵀ); every mode's sum keeps the order of its terms (links, then components, then DOFs).
    let modes = shapes.ncols();
    let mut e = vec![0.0; modes];
    if links.is_empty() {
        return e;
    }
    let phi_t = shapes.transpose();
    let mut d = vec![0.0; modes];
    for link in links {
        for r in 0..3 {
            let g = link.values[r];
            if g == 0.0 {
                continue;
            }
            d.fill(0.0);
            for (&k, &a) in link.dofs.iter().zip(&link.rows[r]) {
                let row = &phi_t.as_slice()[k * modes..(k + 1) * modes];
                for (d, phi) in d.iter_mut().zip(row) {
                    *d += a * phi;
                }
            }
            for (e, d) in e.iter_mut().zip(&d) {
                *e += g * d * d;
            }
        }
    }
    e
}

/// The eigenvalues ω² (ascending, the rigid-body ones first and set to 0), the mass-normalised
/// shapes as columns in the same order, and the number of rigid-body modes.
fn natural_modes(asm: &Assembly) -> Result<(Vec<f64>, DMatrix<f64>, usize), SolveError> {
    let n = asm.len();
    let inv_sqrt_m: DVector<f64> = asm.mass.map(|m| 1.0 / m.sqrt());
    let mut h = asm.stiffness.clone();
    let s = inv_sqrt_m.as_slice();
    let flat = h.as_mut_slice();
    for (j, column) in flat.chunks_exact_mut(n.max(1)).enumerate() {
        for (h, si) in column.iter_mut().zip(s) {
            *h *= si * s[j];
        }
    }
    // Exact symmetry, so the eigensolver's result does not depend on rounding in assembly.
    for j in 0..n {
        for i in 0..j {
            let v = 0.5 * (flat[j * n + i] + flat[i * n + j]);
            flat[j * n + i] = v;
            flat[i * n + j] = v;
        }
    }
    let eigen = symmetric_eigen(h).ok_or(SolveError::NoConvergence {
        what: "the natural frequencies",
    })?;
    let mut order: Vec<usize> = (0..n).collect();
    crate::sort::by_key(&mut order, |&a| eigen.eigenvalues[a]);
    let lambda_max = eigen.eigenvalues.iter().fold(0.0f64, |m, &l| m.max(l));
    let lambda_min = eigen
        .eigenvalues
        .iter()
        .fold(f64::INFINITY, |m, &l| m.min(l));
    let unresolved = eigen
        .eigenvalues
        .iter()
        .filter(|&&l| l <= RESOLVED * lambda_max)
        .count();
    let fast = |rigid: usize| {
        let mut lambda = Vec::with_capacity(n);
        let mut shapes = DMatrix::zeros(n, n);
        for (col, &k) in order.iter().enumerate() {
            lambda.push(if col < rigid {
                0.0
            } else {
                eigen.eigenvalues[k]
            });
            let psi = &eigen.eigenvectors.as_slice()[k * n..(k + 1) * n];
            let phi = &mut shapes.as_mut_slice()[col * n..(col + 1) * n];
            for ((phi, psi), s) in phi.iter_mut().zip(psi).zip(inv_sqrt_m.as_slice()) {
                *phi = psi * s;
            }
        }
        (lambda, shapes, rigid)
    };
    // No motion can be kinematically free when every eigenvalue, less the eigensolver's
    // error, exceeds the most energy such a motion can hold (so the usual held model skips
    // the SVD of A).
    let error = 100.0 * n as f64 * f64::EPSILON * lambda_max;
    if unresolved == 0 && lambda_min - error > null_energy_bound(asm) {
        return Ok(fast(0));
    }
    let null = kinematic_null_space(asm);
    let r = null.ncols();
    if unresolved == r {
        // The eigenvalues below the threshold are the rigid-body ones (rounding about
        // n ε ω²_max), and every elastic one is resolved. The rigid-body shapes are taken from
        // the kinematics (exactly motions no spring resists, rather than the eigensolver's
        // rounding of them), and the elastic ones made M-orthogonal to them.
        let (lambda, mut shapes, _) = fast(r);
        let rigid = rigid_basis(&asm.mass, &null);
        for (c, q) in rigid.iter().enumerate() {
            shapes.set_column(c, &DVector::from_column_slice(q));
        }
        for c in r..n {
            let mut phi: Vec<f64> = shapes.column(c).iter().copied().collect();
            m_orthogonalise(&asm.mass, &rigid, &mut phi);
            shapes.set_column(c, &DVector::from_vec(phi));
        }
        return Ok((lambda, shapes, r));
    }
    graded_modes(asm, null)
}

/// The eigenvalues and orthonormal eigenvectors (columns) of the symmetric `h`, or `None` if
/// the iteration does not converge. A banded `h` (a chain of bodies numbered along it) by
/// [`super::band`], in order n² b² instead of n³, unless its iterations do not settle; else
/// densely.
fn symmetric_eigen(h: DMatrix<f64>) -> Option<SymmetricEigen<f64, nalgebra::Dyn>> {
    let n = h.nrows();
    let b = super::band::half_bandwidth(h.as_slice(), n);
    if super::band::pays(n, b)
        && let Some((values, vectors)) = super::band::symmetric_eigen(h.as_slice(), n, b)
    {
        return Some(SymmetricEigen {
            eigenvalues: DVector::from_vec(values),
            eigenvectors: DMatrix::from_vec(n, n, vectors),
        });
    }
    dense_symmetric_eigen(h)
}

/// The dense symmetric eigensolver. Natively by faer (blocked Householder tridiagonalisation
/// and divide and conquer: two to three times nalgebra's speed for a few hundred DOFs); in
/// the page by [`super::symeig`] on flat columns (faer would add to the page's size, for
/// models whose analysis a worker runs anyway).
#[cfg(not(target_arch = "wasm32"))]
fn dense_symmetric_eigen(h: DMatrix<f64>) -> Option<SymmetricEigen<f64, nalgebra::Dyn>> {
    let n = h.nrows();
    let evd = faer::MatRef::from_column_major_slice(h.as_slice(), n, n)
        .self_adjoint_eigen(faer::Side::Lower);
    super::avx::clear_upper_state();
    let evd = evd.ok()?;
    let (values, vectors) = (evd.S().column_vector(), evd.U());
    Some(SymmetricEigen {
        eigenvalues: DVector::from_fn(n, |i, _| values[i]),
        eigenvectors: DMatrix::from_fn(n, n, |i, j| vectors[(i, j)]),
    })
}

#[cfg(target_arch = "wasm32")]
fn dense_symmetric_eigen(h: DMatrix<f64>) -> Option<SymmetricEigen<f64, nalgebra::Dyn>> {
    let n = h.nrows();
    let (values, vectors) = super::symeig::symmetric_eigen(h.as_slice(), n)?;
    Some(SymmetricEigen {
        eigenvalues: DVector::from_vec(values),
        eigenvectors: DMatrix::from_vec(n, n, vectors),
    })
}

/// An M-orthonormal basis of the rigid-body motions `null` (columns): Gram–Schmidt in the M
/// inner product, twice, on the geometric null vectors (whose entries are all of order one, so
/// light bodies keep their precision).
fn rigid_basis(mass: &DVector<f64>, null: &DMatrix<f64>) -> Vec<Vec<f64>> {
    let mut rigid: Vec<Vec<f64>> = Vec::with_capacity(null.ncols());
    for c in 0..null.ncols() {
        let mut x: Vec<f64> = null.column(c).iter().copied().collect();
        for _ in 0..2 {
            for q in &rigid {
                let d = m_dot(mass, q, &x);
                for (xi, qi) in x.iter_mut().zip(q) {
                    *xi -= d * qi;
                }
            }
        }
        let norm = m_dot(mass, &x, &x).sqrt();
        x.iter_mut().for_each(|v| *v /= norm);
        rigid.push(x);
    }
    rigid
}

fn m_dot(mass: &DVector<f64>, a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .zip(mass.iter())
        .map(|((x, y), m)| m * x * y)
        .sum()
}

/// Removes the components of `phi` along the M-orthonormal `basis` and normalises it in M.
fn m_orthogonalise(mass: &DVector<f64>, basis: &[Vec<f64>], phi: &mut [f64]) {
    for q in basis {
        let d = m_dot(mass, q, phi);
        for (p, qi) in phi.iter_mut().zip(q) {
            *p -= d * qi;
        }
    }
    let norm = m_dot(mass, phi, phi).sqrt();
    phi.iter_mut().for_each(|v| *v /= norm);
}

/// The motions no spring resists: a basis (columns, in DOF coordinates, not normalised) of the
/// null space of the active rows of A, its rank decided at [`KINEMATIC_TOLERANCE`]. A DOF that
/// no active link touches is one such motion. Its number of columns is the number of
/// rigid-body modes.
pub fn kinematic_null_space(asm: &Assembly) -> DMatrix<f64> {
    let n = asm.len();
    let rows = active_rows(&asm.spring_rows, n, |_| 1.0, |_| 1.0);
    let m = rows.len() / n.max(1);
    // Square (padded with zero rows), so that the SVD gives the whole of V.
    let size = m.max(n);
    let mut a = DMatrix::zeros(size, n);
    for r in 0..m {
        for k in 0..n {
            a[(r, k)] = rows[r * n + k];
        }
    }
    // Lever arms beyond 1 m count relative to the longest; nothing small is scaled up.
    let scale = kinematic_scales(asm);
    for (k, s) in scale.iter().enumerate() {
        a.column_mut(k).unscale_mut(*s);
    }
    if n == 0 {
        return DMatrix::zeros(0, 0);
    }
    let svd = nalgebra::SVD::new(a, false, true);
    let v_t = svd.v_t.expect("asked for V");
    let null: Vec<usize> = (0..n)
        .filter(|&i| svd.singular_values[i] <= KINEMATIC_TOLERANCE)
        .collect();
    // y in the null space of A D⁻¹ is the motion x = D⁻¹ y.
    DMatrix::from_fn(n, null.len(), |k, c| v_t[(null[c], k)] / scale[k])
}

/// The column scales of [`kinematic_null_space`], `max(1, largest entry)` of each column of the
/// active rows of A.
fn kinematic_scales(asm: &Assembly) -> Vec<f64> {
    let mut scale = vec![1.0f64; asm.len()];
    for link in &asm.spring_rows {
        for r in (0..3).filter(|&r| link.values[r] > 0.0) {
            for (&k, a) in link.dofs.iter().zip(&link.rows[r]) {
                scale[k] = scale[k].max(a.abs());
            }
        }
    }
    scale
}

/// The largest `ψᵀHψ` (‖ψ‖ = 1) of a motion along which the scaled active rows of A have a
/// singular value of at most [`KINEMATIC_TOLERANCE`]: `g_max τ² max_k (s_k² / m_k)`, since
/// `‖G^{1/2} A x‖² ≤ g_max ‖A x‖² ≤ g_max τ² ‖S x‖²` and `x = M^{-1/2} ψ`.
fn null_energy_bound(asm: &Assembly) -> f64 {
    let g_max = asm
        .spring_rows
        .iter()
        .flat_map(|l| l.values)
        .fold(0.0f64, f64::max);
    let scale = kinematic_scales(asm);
    let worst = scale
        .iter()
        .zip(asm.mass.iter())
        .fold(0.0f64, |w, (s, m)| w.max(s * s / m));
    g_max * KINEMATIC_TOLERANCE * KINEMATIC_TOLERANCE * worst
}

/// The active rows of a set of links (those whose value is > 0) as a dense row-major array of
/// `rows × n`, each row `value_scale(g) · a_k · column_scale(k)`.
fn active_rows(
    links: &[LinkRows],
    n: usize,
    value_scale: impl Fn(f64) -> f64,
    column_scale: impl Fn(usize) -> f64,
) -> Vec<f64> {
    let mut out = Vec::new();
    for link in links {
        for r in 0..3 {
            let g = link.values[r];
            if g <= 0.0 {
                continue;
            }
            let start = out.len();
            out.resize(start + n, 0.0);
            let s = value_scale(g);
            for (&k, a) in link.dofs.iter().zip(&link.rows[r]) {
                out[start + k] += s * a * column_scale(k);
            }
        }
    }
    out
}

/// The graded route (see the module documentation): rigid-body modes from the kinematic null
/// space `null`, elastic ones from the singular values and vectors of `B = G^{1/2} A M^{-1/2}`.
fn graded_modes(
    asm: &Assembly,
    null: DMatrix<f64>,
) -> Result<(Vec<f64>, DMatrix<f64>, usize), SolveError> {
    let n = asm.len();
    let r = null.ncols();
    let k = n - r;
    let mass = &asm.mass;
    let rigid = rigid_basis(mass, &null);

    // Elastic modes: B's rows sorted by size, QR with column pivoting to rank k, Jacobi on Rᵀ.
    let rows = active_rows(&asm.spring_rows, n, f64::sqrt, |c| 1.0 / mass[c].sqrt());
    let m = rows.len() / n.max(1);
    let mut order: Vec<usize> = (0..m).collect();
    let row_size = |i: usize| {
        rows[i * n..(i + 1) * n]
            .iter()
            .fold(0.0f64, |a, v| a.max(v.abs()))
    };
    crate::sort::by_key(&mut order, |&a| -row_size(a));
    // Column-major m × n.
    let mut b = vec![0.0; m * n];
    for (i, &src) in order.iter().enumerate() {
        for c in 0..n {
            b[c * m + i] = rows[src * n + c];
        }
    }
    let (r_t, perm) = pivoted_qr(&mut b, m, n, k);
    // X = R_tᵀ, n × k column-major: column j is row j of R_t.
    let mut x = vec![0.0; n * k];
    for j in 0..k {
        for c in j..n {
            x[j * n + c] = r_t[c * k + j];
        }
    }
    one_sided_jacobi(&mut x, n, k)?;

    let mut modes: Vec<(f64, Vec<f64>)> = Vec::with_capacity(n);
    for q in &rigid {
        modes.push((0.0, q.clone()));
    }
    for j in 0..k {
        let col = &x[j * n..(j + 1) * n];
        let sigma2: f64 = col.iter().map(|v| v * v).sum();
        let sigma = sigma2.sqrt();
        // ψ (in the pivoted order) = column / σ; φ = M^{-1/2} ψ in DOF order.
        let mut phi = vec![0.0; n];
        for (c, &dof) in perm.iter().enumerate() {
            phi[dof] = col[c] / sigma / mass[dof].sqrt();
        }
        // The elastic shapes lie in B's row space, orthogonal to the rigid ones up to
        // rounding; one projection makes ΦᵀMΦ = I hold to rounding too.
        m_orthogonalise(mass, &rigid, &mut phi);
        modes.push((sigma2.max(f64::MIN_POSITIVE), phi));
    }
    crate::sort::by_key(&mut modes[r..], |m| m.0);
    let lambda = modes.iter().map(|(l, _)| *l).collect();
    let shapes = DMatrix::from_fn(n, n, |i, c| modes[c].1[i]);
    Ok((lambda, shapes, r))
}

/// Householder QR with column pivoting (largest remaining column norm first) of the m × n
/// column-major `b`, stopped after `steps` columns. Returns the leading `steps` rows of R
/// (column-major, `steps × n`, in pivoted column order) and the pivot order (column c of R is
/// DOF `perm[c]`).
fn pivoted_qr(b: &mut [f64], m: usize, n: usize, steps: usize) -> (Vec<f64>, Vec<usize>) {
    let mut perm: Vec<usize> = (0..n).collect();
    for s in 0..steps {
        // Pivot: the column with the largest norm in rows s.. (recomputed, not downdated, so
        // that no cancellation creeps in over many steps).
        let norm2 = |c: usize| -> f64 { b[c * m + s..(c + 1) * m].iter().map(|v| v * v).sum() };
        let p = (s..n)
            .max_by(|&a, &c| norm2(a).total_cmp(&norm2(c)))
            .expect("steps < n");
        if p != s {
            for i in 0..m {
                b.swap(s * m + i, p * m + i);
            }
            perm.swap(s, p);
        }
        // Householder reflection I − τ v vᵀ mapping b[s.., s] onto −sign(b_ss) ‖·‖ e_s.
        let col = &b[s * m + s..(s + 1) * m];
        let scale = col.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        if scale == 0.0 {
            continue;
        }
        let norm = scale * col.iter().map(|v| (v / scale).powi(2)).sum::<f64>().sqrt();
        let alpha = if col[0] > 0.0 { -norm } else { norm };
        let mut v: Vec<f64> = col.to_vec();
        v[0] -= alpha;
        let vv: f64 = v.iter().map(|x| x * x).sum();
        b[s * m + s] = alpha;
        for i in s + 1..m {
            b[s * m + i] = 0.0;
        }
        if vv == 0.0 {
            continue;
        }
        let tau = 2.0 / vv;
        for c in s + 1..n {
            let column = &mut b[c * m + s..(c + 1) * m];
            let d: f64 = column.iter().zip(&v).map(|(a, b)| a * b).sum();
            let f = tau * d;
            for (a, vi) in column.iter_mut().zip(&v) {
                *a -= f * vi;
            }
        }
    }
    let mut r = vec![0.0; steps * n];
    for c in 0..n {
        for i in 0..steps.min(c + 1) {
            r[c * steps + i] = b[c * m + i];
        }
    }
    (r, perm)
}

/// One-sided Jacobi (Hestenes) on the columns of the n × k column-major `x`: rotates pairs of
/// columns until every pair is orthogonal to `n ε` of their norms. Afterwards column j is
/// `σ_j u_j`, with `x = U Σ Vᵀ` on entry.
fn one_sided_jacobi(x: &mut [f64], n: usize, k: usize) -> Result<(), SolveError> {
    let tol = (n.max(1) as f64) * f64::EPSILON;
    let dot = |x: &[f64], p: usize, q: usize| -> f64 {
        x[p * n..(p + 1) * n]
            .iter()
            .zip(&x[q * n..(q + 1) * n])
            .map(|(a, b)| a * b)
            .sum()
    };
    for _ in 0..JACOBI_SWEEPS {
        let mut rotated = false;
        for p in 0..k {
            for q in p + 1..k {
                let (a, b, c) = (dot(x, p, p), dot(x, q, q), dot(x, p, q));
                if c == 0.0 || c.abs() <= tol * a.sqrt() * b.sqrt() {
                    continue;
                }
                rotated = true;
                let zeta = (b - a) / (2.0 * c);
                let t = if zeta.abs() > 1e150 {
                    0.5 / zeta
                } else {
                    zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt())
                };
                let cs = 1.0 / (1.0 + t * t).sqrt();
                let sn = cs * t;
                for i in 0..n {
                    let (xp, xq) = (x[p * n + i], x[q * n + i]);
                    x[p * n + i] = cs * xp - sn * xq;
                    x[q * n + i] = sn * xp + cs * xq;
                }
            }
        }
        if !rotated {
            return Ok(());
        }
    }
    Err(SolveError::NoConvergence {
        what: "the natural frequencies",
    })
}

/// ζ and the damped frequency of a decoupled mode with modal damping `c` (unit modal mass).
pub(crate) fn rayleigh_damping(omega: f64, rigid: bool, c: f64) -> ModeDamping {
    if rigid {
        return ModeDamping {
            ratio: None,
            damped_omega: None,
            overdamped: false,
        };
    }
    let zeta = c / (2.0 * omega);
    let overdamped = zeta >= 1.0;
    ModeDamping {
        ratio: Some(zeta),
        damped_omega: (!overdamped).then(|| omega * (1.0 - zeta * zeta).sqrt()),
        overdamped,
    }
}

/// Makes the component of largest magnitude positive (the first, if several tie within 1e-9).
fn fix_sign(phi: &mut [f64]) {
    let max = phi.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if let Some(first) = phi.iter().position(|v| v.abs() >= max * (1.0 - 1e-9))
        && phi[first] < 0.0
    {
        phi.iter_mut().for_each(|v| *v = -*v);
    }
}

/// A few words on the dominant motion of mode i: the DOFs holding at least a fifth of its
/// kinetic energy (`m_k φ_k²`, which sums to 1), largest first, e.g. `"block y"` or
/// `"tmd x + block rz"`; rigid-body modes are prefixed `rigid:`.
pub fn describe(asm: &Assembly, modes: &Modes, i: usize) -> String {
    let phi = modes.shape(i);
    let shares = largest_three((0..asm.len()).map(|k| asm.mass[k] * phi[k] * phi[k]));
    let words: Vec<String> = shares
        .iter()
        .enumerate()
        .take_while(|(rank, (share, _))| *rank == 0 || *share >= 0.2)
        .take(3)
        .map(|(_, (_, k))| {
            let name = &asm.dofs.dofs[*k].name;
            match name.rsplit_once('.') {
                Some((body, axis)) => format!("{body} {axis}"),
                None => name.clone(),
            }
        })
        .collect();
    let text = words.join(" + ");
    if modes.rigid[i] {
        format!("rigid: {text}")
    } else {
        text
    }
}

/// The three largest values with their indices, largest first, equal values in index order
/// (in `f64::total_cmp`'s order): what a stable descending sort of them all begins with, by
/// one scan, as the mode table describes every mode (1500 of them for the 500-body chain).
fn largest_three(values: impl Iterator<Item = f64>) -> Vec<(f64, usize)> {
    let mut top: Vec<(f64, usize)> = Vec::with_capacity(4);
    for (k, v) in values.enumerate() {
        let at = top
            .iter()
            .position(|t| (-v).total_cmp(&-t.0).is_lt())
            .unwrap_or(top.len());
        if at < 3 {
            top.insert(at, (v, k));
            top.truncate(3);
        }
    }
    top
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Model;

    /// The 200-body chain (600 DOFs, half-bandwidth 5) is where the banded eigensolver takes
    /// over natively: its natural frequencies agree with the dense solver's to rounding of the
    /// largest, its shapes are M-orthonormal and each satisfies K φ = ω² M φ.
    #[test]
    fn a_long_chain_takes_the_banded_eigensolver_and_agrees_with_the_dense_one() {
        let model = Model::check(&crate::catalog::generated_chain(200, false)).unwrap();
        let asm = Assembly::new(&model);
        let n = asm.len();
        let s: Vec<f64> = asm.mass.iter().map(|m| 1.0 / m.sqrt()).collect();
        let h = DMatrix::from_fn(n, n, |i, j| asm.stiffness[(i, j)] * s[i] * s[j]);
        assert!(super::super::band::pays(
            n,
            super::super::band::half_bandwidth(h.as_slice(), n)
        ));
        let modes = Modes::undamped(&asm).unwrap();
        let mut dense: Vec<f64> = dense_symmetric_eigen(h)
            .unwrap()
            .eigenvalues
            .iter()
            .copied()
            .collect();
        dense.sort_by(f64::total_cmp);
        let top = dense[n - 1];
        for (i, (w, l)) in modes.omega.iter().zip(&dense).enumerate() {
            assert!(
                (w * w - l).abs() <= 1e-13 * top,
                "mode {}: {} vs {l}",
                i + 1,
                w * w
            );
        }
        let m_dot = |a: usize, b: usize| -> f64 {
            (0..n)
                .map(|k| modes.shapes[(k, a)] * asm.mass[k] * modes.shapes[(k, b)])
                .sum()
        };
        for a in (0..n).step_by(7) {
            for b in (a % 5..n).step_by(11) {
                let want = if a == b { 1.0 } else { 0.0 };
                assert!(
                    (m_dot(a, b) - want).abs() < 1e-12,
                    "φ{a}ᵀ M φ{b} = {}",
                    m_dot(a, b)
                );
            }
        }
        for a in (0..n).step_by(13) {
            let phi = modes.shapes.column(a);
            let k_phi = &asm.stiffness * phi;
            let w2 = modes.omega[a] * modes.omega[a];
            let residual = (0..n)
                .map(|k| (k_phi[k] - w2 * asm.mass[k] * phi[k]).powi(2))
                .sum::<f64>()
                .sqrt();
            let scale = (0..n)
                .map(|k| asm.mass[k] * phi[k] * phi[k])
                .sum::<f64>()
                .sqrt()
                * top;
            assert!(
                residual < 1e-12 * scale,
                "mode {}: residual {residual:e}",
                a + 1
            );
        }
    }

    /// The scan gives what the stable descending sort of all values begins with, ties and
    /// all, for lists shorter and longer than three.
    #[test]
    fn largest_three_is_the_start_of_a_stable_descending_sort() {
        let mut rng = crate::test_rng::Xorshift::new(7);
        let mut next = move || rng.next_u64();
        for len in 0..40 {
            for _ in 0..20 {
                // Few distinct values, so that ties are common.
                let values: Vec<f64> = (0..len).map(|_| (next() % 5) as f64 * 0.25).collect();
                let mut sorted: Vec<(f64, usize)> = values
                    .iter()
                    .copied()
                    .enumerate()
                    .map(|(k, v)| (v, k))
                    .collect();
                crate::sort::by_key(&mut sorted, |s| -s.0);
                sorted.truncate(3);
                assert_eq!(largest_three(values.iter().copied()), sorted, "{values:?}");
            }
        }
    }

    fn free_model() -> Model {
        Model::from_json(
            r#"{"format": "damperlab-model", "version": 1,
                "bodies": [{"id": "a", "mass": 1, "inertia": 0.1, "position": [0, 0]},
                           {"id": "b", "mass": 2, "inertia": 0.2, "position": [1, 0.3]},
                           {"id": "c", "mass": 3, "position": [2, -0.2], "guide": ["x", "y"]}],
                "springs": [{"id": "ab", "kind": "bushing", "from": "a", "to": "b", "at": [0.5, 0.1], "kx": 100, "ky": 200, "kr": 3},
                            {"id": "bc", "kind": "bushing", "from": "b", "to": "c", "at": [1.5, 0.0], "kx": 300, "ky": 50}]}"#,
        )
        .unwrap()
        .1
    }

    /// Where both routes apply, the graded one (QR + Jacobi on the factor) gives the fast one's
    /// frequencies and shapes: on every built-in model and on a free assembly.
    #[test]
    fn graded_route_agrees_with_the_fast_one() {
        let mut models: Vec<(String, Model)> = crate::catalog::MODELS
            .iter()
            .map(|e| (e.slug.to_owned(), Model::from_json(e.json).unwrap().1))
            .collect();
        models.push(("free".to_owned(), free_model()));
        for (name, model) in models {
            let asm = Assembly::new(&model);
            let n = asm.len();
            let null = kinematic_null_space(&asm);
            let (fast_lambda, fast_shapes, fast_rigid) = natural_modes(&asm).unwrap();
            let (lambda, shapes, rigid) = graded_modes(&asm, null).unwrap();
            assert_eq!(rigid, fast_rigid, "{name}");
            let top = lambda.last().copied().unwrap_or(1.0);
            for i in 0..n {
                assert!(
                    (lambda[i] - fast_lambda[i]).abs() <= 1e-12 * top,
                    "{name}: λ{i} {} vs {}",
                    lambda[i],
                    fast_lambda[i]
                );
            }
            // ΦᵀMΦ = I, and each elastic shape spans the fast route's (no repeated ones here).
            let m = DMatrix::from_diagonal(&asm.mass);
            let g = shapes.transpose() * &m * &shapes;
            assert!((g - DMatrix::identity(n, n)).amax() < 1e-12, "{name}");
            let cross = shapes.transpose() * &m * &fast_shapes;
            for i in rigid..n {
                assert!(
                    (cross[(i, i)].abs() - 1.0).abs() < 1e-8,
                    "{name}: mode {i} {}",
                    cross[(i, i)]
                );
            }
            // The rigid ones span the same space.
            for i in 0..rigid {
                let norm: f64 = (0..rigid).map(|j| cross[(i, j)].powi(2)).sum();
                assert!((norm - 1.0).abs() < 1e-10, "{name}: rigid {i}");
            }
        }
    }

    /// The QR with column pivoting is a factorisation: R's leading rows times the pivoting
    /// reproduce BᵀB.
    #[test]
    fn pivoted_qr_reproduces_the_gram_matrix() {
        let (m, n) = (7, 4);
        let b: Vec<f64> = (0..m * n)
            .map(|k| ((k * 37 % 11) as f64 - 5.0) * 10f64.powi((k % 4) as i32 - 2))
            .collect();
        let dense = DMatrix::from_column_slice(m, n, &b);
        let mut work = b.clone();
        let (r, perm) = pivoted_qr(&mut work, m, n, n);
        let r = DMatrix::from_column_slice(n, n, &r);
        let rtr = r.transpose() * &r;
        let btb = dense.transpose() * &dense;
        for i in 0..n {
            for j in 0..n {
                let expected = btb[(perm[i], perm[j])];
                assert!(
                    (rtr[(i, j)] - expected).abs() <= 1e-12 * btb.amax(),
                    "{i} {j}"
                );
            }
        }
        // Pivoting by column norm: |r_ii| does not increase.
        for i in 1..n {
            assert!(r[(i, i)].abs() <= r[(i - 1, i - 1)].abs() * (1.0 + 1e-12));
        }
    }
}

//! Steady-state harmonic response (physics.md § 6).
//!
//! For `f(t) = Re(F e^{iωt})` the response is `x(t) = Re(X e^{iωt})` with
//! `(K − ω² M + i ω C) X = F`. Two routes give X:
//!
//! - **Modal** (the paper's): in mass-normalised modal coordinates `x = Φ q`,
//!   `z_i(ω) q_i = φ_iᵀ F` with `z_i = ω_i² − ω² + i ω (α + β ω_i²)`, so
//!   `X = Σ_i φ_i (φ_iᵀ F) / z_i`. With dashpots the modal damping matrix is
//!   `Ĉ = diag(α + β ω_i²) + Vᵀ G_c V`, `V = A_d Φ` (one row per dashpot component), and the
//!   modal system `(D + i ω Vᵀ G_c V) q = Φᵀ F` is solved exactly by the Sherman–Morrison–
//!   Woodbury identity: a small r × r solve per frequency (r = dashpot components) instead of
//!   an n × n one. At a frequency where a dashpot-coupled mode has `z_i ≈ 0` the identity loses
//!   precision, and there — and at every frequency, for models with so many dashpots that the
//!   low-rank correction costs more than it saves — the modal system is solved whole, by an LU
//!   of `diag(z_i) + iω Vᵀ G_c V` ([`Harmonic::modal_dense`]). Both stay in modal coordinates,
//!   so neither ever forms the assembled K, in which a 1e12 N/m joint's stiffness swamps a soft
//!   mount's 0.01 N/m (the spacing of doubles near 1e12 is 1.2e-4): their accuracy is the
//!   modes', which keep every ω_i to a relative accuracy however wide the spread.
//! - **Direct**: an LU solve of the complex n × n system `K − ω²M + iωC` at every frequency,
//!   its rows and columns scaled by `1/sqrt(|K_ii| + ω² m_i + ω |C_ii|)` so that DOFs of very
//!   different stiffness and mass weigh alike; any C. On teaching models it is the reference
//!   the tests hold the modal route to (and it resolves a response that falls by many decades
//!   from the load, far above the resonances, where the modal sum cancels); but it works on
//!   the assembled matrices, so beside a stiff joint it loses the soft springs and dashpots,
//!   and as a dense solve it is never chosen by itself.
//! - **Banded direct**, chosen by `Auto` for a sweep ([`Harmonic::banded_route`]): the same
//!   scaled system as a band, by a banded LU with partial pivoting at each frequency, for
//!   models with many dashpots whose DOFs couple only near neighbours (a chain numbered along
//!   it: half-bandwidth b = 5 for the generated chains). Its order `n b²` per frequency
//!   replaces the Woodbury correction's `n r²/2` (r = 167 dashpot components at 1500 DOFs: 23
//!   times the speed on the generated 500-body chain's 1000 frequencies). Only where the
//!   assembled matrices hold every spring to about the modes' own precision — every elastic ω² at least
//!   [`RESOLVED`] times the largest, the range in which the symmetric eigensolver is trusted on
//!   the same matrices. Never at ω = 0, beside the pole of a mode without proportional
//!   damping (the modal route decides resonances) or, with rigid-body modes, below
//!   `RESOLVED ω²_max`: those frequencies go to the modal route.
//!
//! Velocity is `iωX`, acceleration `−ω²X`; a point P of body j moves by `T_j(P) X_j`.
//!
//! At an undamped natural frequency the response of an excited mode is unbounded. It is never
//! returned as a number: such values are `None` (a resonance), decided per output, so that a
//! DOF the resonant mode does not move keeps its finite value. Both routes decide it alike and
//! on scale-free tests: ω is on mode i's pole when `|z_i| ≤ 1e-12 max(ω_i², ω²)` (at ω = 0
//! every rigid-body mode is, dashpots or not, since they act through ω); the mode is excited
//! unless `φ_iᵀF` is zero by cancellation (below 1e-10 of `Σ_k |φ_ki F_k|`); an output sees it
//! unless `c·φ_i` is. The direct route takes those modes (combined, when a repeated pair is
//! half damped by a dashpot, into the motions no damping touches) out of the system — their
//! load removed, the solution kept M-orthogonal to them, which is what the modal route's
//! dropping their term does — and solves the rest, so the outputs they do not move keep their
//! finite values there too.

use nalgebra::{DMatrix, DVector};

use super::assemble::{Assembly, Excitation};
use super::band::BandLu;
use super::modes::{Modes, RESOLVED};
use super::statespace::DashpotModes;
use crate::model::C64;

/// `|z_i| ≤ POLE_TOLERANCE · max(ω_i², ω²)`: ω is on the undamped pole of mode i. A few
/// thousand rounding errors of the subtraction `ω_i² − ω²`, so only a true coincidence counts;
/// a frequency a millionth off gives a large, finite, honest value.
const POLE_TOLERANCE: f64 = 1e-12;
/// A dashpot-coupled mode this close to its pole is solved whole (Woodbury would divide by it).
const WOODBURY_TOLERANCE: f64 = 1e-8;
/// Relative size below which a modal force or a mode's share of an output is zero (symmetry).
const NEGLIGIBLE: f64 = 1e-10;

/// Which response quantity.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    Displacement,
    Velocity,
    Acceleration,
}

impl Quantity {
    /// `(iω)^k` for displacement, velocity and acceleration.
    pub fn factor(self, omega: f64) -> C64 {
        match self {
            Quantity::Displacement => C64::new(1.0, 0.0),
            Quantity::Velocity => C64::new(0.0, omega),
            Quantity::Acceleration => C64::new(-omega * omega, 0.0),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Quantity::Displacement => "disp",
            Quantity::Velocity => "vel",
            Quantity::Acceleration => "acc",
        }
    }

    pub fn parse(s: &str) -> Option<Quantity> {
        match s {
            "disp" => Some(Quantity::Displacement),
            "vel" => Some(Quantity::Velocity),
            "acc" => Some(Quantity::Acceleration),
            _ => None,
        }
    }

    /// Unit of a translation (`rotation = false`) or a rotation.
    pub fn unit(self, rotation: bool) -> &'static str {
        match (self, rotation) {
            (Quantity::Displacement, false) => "m",
            (Quantity::Velocity, false) => "m/s",
            (Quantity::Acceleration, false) => "m/s²",
            (Quantity::Displacement, true) => "rad",
            (Quantity::Velocity, true) => "rad/s",
            (Quantity::Acceleration, true) => "rad/s²",
        }
    }
}

/// Which route solves the harmonic equations.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Modal superposition: with the Woodbury correction when the dashpots are few (or none),
    /// else the whole modal system solved at each frequency; a sweep of a banded model with
    /// many dashpots by the banded direct solve where that costs less (see the module docs).
    Auto,
    /// Modal superposition, with the exact low-rank correction for dashpots.
    Modal,
    /// LU solve of the full complex system at every frequency.
    Direct,
}

impl Method {
    pub fn name(self) -> &'static str {
        match self {
            Method::Auto => "auto",
            Method::Modal => "modal",
            Method::Direct => "direct",
        }
    }

    pub fn parse(s: &str) -> Option<Method> {
        match s {
            "auto" => Some(Method::Auto),
            "modal" => Some(Method::Modal),
            "direct" => Some(Method::Direct),
            _ => None,
        }
    }
}

/// The response of every DOF at one frequency.
#[derive(Clone, Debug)]
pub struct Solution {
    /// Complex amplitude of each DOF's displacement; meaningless where a resonance acts.
    pub x: DVector<C64>,
    /// Undamped, excited modes exactly at their natural frequency.
    pub resonant_modes: Vec<usize>,
    /// Other undamped, excited motions at their natural frequency (x-coordinates): the
    /// combinations of a repeated frequency's modes that no dashpot touches, when the modes
    /// themselves are damped one by one.
    pub resonant_shapes: Vec<DVector<f64>>,
    /// The solve broke down (a zero pivot, or a non-finite result): nothing is bounded.
    /// Not seen on valid models; kept as a guard.
    pub singular: bool,
}

impl Solution {
    /// `c · x` for an output row `c`, or `None` when a resonance makes it unbounded.
    pub fn output(&self, row: &[(usize, f64)], modes: &Modes) -> Option<C64> {
        if self.singular {
            return None;
        }
        for &i in &self.resonant_modes {
            if participates(row.iter().copied(), modes.shapes.column(i).as_slice()) {
                return None;
            }
        }
        for shape in &self.resonant_shapes {
            if participates(row.iter().copied(), shape.as_slice()) {
                return None;
            }
        }
        Some(row.iter().map(|&(k, c)| self.x[k] * c).sum())
    }

    /// One DOF's value, or `None` at a resonance that moves it.
    pub fn dof(&self, k: usize, modes: &Modes) -> Option<C64> {
        self.output(&[(k, 1.0)], modes)
    }
}

/// Whether the motion `shape` moves the output `row` (its share is not zero by symmetry).
fn participates(row: impl Iterator<Item = (usize, f64)>, shape: &[f64]) -> bool {
    let (mut share, mut scale) = (0.0, 0.0);
    for (k, c) in row {
        let v = c * shape[k];
        share += v;
        scale += v.abs();
    }
    share.abs() > NEGLIGIBLE * scale
}

/// `1/z` by Smith's method, which does not square |z| (num-complex's `inv` does, and so
/// underflows to an infinite result for a free body at 1e-100 Hz, where ω² ≈ 4e-199).
fn reciprocal(z: C64) -> C64 {
    let (a, b) = (z.re.abs(), z.im.abs());
    let big = a.max(b);
    if (1e-150..=1e150).contains(&big) {
        // |z|² neither overflows nor underflows: one division.
        let inv = 1.0 / (z.re * z.re + z.im * z.im);
        return C64::new(z.re * inv, -z.im * inv);
    }
    if a >= b {
        let r = z.im / z.re;
        let d = z.re + z.im * r;
        C64::new(1.0 / d, -r / d)
    } else {
        let r = z.re / z.im;
        let d = z.re * r + z.im;
        C64::new(r / d, -1.0 / d)
    }
}

/// Whether a generalized force of modal size `p` (for `Σ_k |φ_k F_k| = size`) excites the mode,
/// i.e. is not zero by cancellation.
fn excites(p: C64, size: f64) -> bool {
    p.norm() > NEGLIGIBLE * size
}

/// Responses of several outputs over a list of frequencies.
#[derive(Clone, Debug, PartialEq)]
pub struct Response {
    pub quantity: Quantity,
    /// Every frequency evaluated (Hz), ascending.
    pub frequencies_hz: Vec<f64>,
    /// `values[output][frequency]`: the complex amplitude, or `None` at a resonance.
    pub values: Vec<Vec<Option<C64>>>,
    /// The route used: `Modal`, or `Direct` (the dense solve asked for, or the banded one
    /// that `Auto` chose for some frequencies, the others then coming from the modal route).
    pub method: Method,
    /// How many of the frequencies the banded direct route solved (the others went the modal
    /// way, or the dense direct one): what the tests hold the route's choice to.
    pub banded_frequencies: usize,
}

/// A harmonic solver for one assembled system and its modes.
pub struct Harmonic<'a> {
    asm: &'a Assembly,
    modes: &'a Modes,
    /// `α + β ω_i²`: the proportional part of the modal damping.
    c_prop: Vec<f64>,
    /// `V = A_d Φ`, one row per dashpot component with nonzero value.
    v: DMatrix<f64>,
    /// The matching dashpot values.
    g: Vec<f64>,
    /// Modes that some dashpot deforms (a nonzero column of V).
    coupled: Vec<bool>,
    method: Method,
    /// The modal route solves the whole modal system at every frequency instead of the
    /// Woodbury correction (many dashpots, `3 r² > n²`).
    dense: bool,
    /// `Vᵀ G_c V`, the dashpots' modal damping, for [`Harmonic::modal_dense`] (made once, when
    /// first needed).
    dashpot_damping: std::cell::OnceCell<DMatrix<f64>>,
    /// `Auto` was asked for: the sweep may take the banded direct route.
    auto: bool,
    /// The half-bandwidth of `K − ω²M + iωC` where the banded route may solve it (see
    /// [`Harmonic::banded_route`]; found once, when a sweep first asks).
    band: std::cell::OnceCell<Option<usize>>,
}

impl<'a> Harmonic<'a> {
    pub fn new(asm: &'a Assembly, modes: &'a Modes, method: Method) -> Harmonic<'a> {
        let n = modes.len();
        let c_prop: Vec<f64> = modes
            .omega
            .iter()
            .map(|w| asm.alpha + asm.beta * w * w)
            .collect();
        let DashpotModes { v, g, coupled } = DashpotModes::new(asm, modes);
        // Without the direct solve (the page's build, feature `direct-solve` off: the page never
        // asks for it) the direct route is the modal one.
        #[cfg(not(feature = "direct-solve"))]
        let method = if method == Method::Direct {
            Method::Modal
        } else {
            method
        };
        // Woodbury costs about r² n per frequency, an LU of the modal system n³/3: `Auto` takes
        // the cheaper; `Modal` is the Woodbury route (the tests hold it to the others).
        let dense = method == Method::Auto && 3 * g.len() * g.len() > n * n;
        let auto = method == Method::Auto;
        let method = match method {
            Method::Auto => Method::Modal,
            m => m,
        };
        Harmonic {
            asm,
            modes,
            c_prop,
            v,
            g,
            coupled,
            method,
            dense,
            dashpot_damping: std::cell::OnceCell::new(),
            auto,
            band: std::cell::OnceCell::new(),
        }
    }

    /// The route this solver uses.
    pub fn method(&self) -> Method {
        self.method
    }

    /// The response of every DOF to the generalized force `f` at angular frequency `omega`.
    pub fn solve(&self, omega: f64, f: &DVector<C64>) -> Solution {
        #[cfg(feature = "direct-solve")]
        if self.method == Method::Direct {
            return self.direct(omega, f);
        }
        if self.dense {
            return self.modal_dense(omega, f);
        }
        let p = self.modal_force(f);
        let size = self.modal_force_size(&f.map(|c| c.norm()));
        let mut q = vec![C64::new(0.0, 0.0); self.modes.len()];
        let mut resonant = Vec::new();
        if !self.modal_solve(omega, &p, &size, &mut q, &mut resonant) {
            return self.modal_dense(omega, f);
        }
        let x = self.to_physical(&q);
        Solution {
            x,
            resonant_modes: resonant,
            resonant_shapes: Vec::new(),
            singular: false,
        }
    }

    /// `|Φ|ᵀ |f|`: the size of each modal force's terms, against which a cancellation to zero
    /// is judged.
    fn modal_force_size(&self, f_abs: &DVector<f64>) -> Vec<f64> {
        let phi = &self.modes.shapes;
        // Over the loaded DOFs only (a zero term adds nothing; the order of the others is kept).
        let loaded: Vec<usize> = (0..f_abs.len()).filter(|&k| f_abs[k] != 0.0).collect();
        (0..self.modes.len())
            .map(|i| {
                let column = phi.column(i);
                loaded.iter().map(|&k| column[k].abs() * f_abs[k]).sum()
            })
            .collect()
    }

    /// `Φᵀ f`.
    fn modal_force(&self, f: &DVector<C64>) -> Vec<C64> {
        let phi = &self.modes.shapes;
        let zero = C64::new(0.0, 0.0);
        let loaded: Vec<usize> = (0..f.len()).filter(|&k| f[k] != zero).collect();
        (0..self.modes.len())
            .map(|i| {
                let column = phi.column(i);
                loaded.iter().map(|&k| f[k] * column[k]).sum()
            })
            .collect()
    }

    fn to_physical(&self, q: &[C64]) -> DVector<C64> {
        let phi = &self.modes.shapes;
        let n = self.asm.len();
        let mut x = DVector::from_element(n, C64::new(0.0, 0.0));
        for (i, qi) in q.iter().enumerate() {
            if *qi == C64::new(0.0, 0.0) {
                continue;
            }
            for k in 0..n {
                x[k] += qi * phi[(k, i)];
            }
        }
        x
    }

    /// The decoupled part of the modal equations at ω: `q_i = p_i / z_i` and `inv_z_i = 1/z_i`,
    /// listing undamped excited modes at their pole in `resonant` (their q and 1/z are left 0;
    /// `size` is `|Φ|ᵀ|F|`, see [`excites`]). Returns `false` when a dashpot-coupled mode sits
    /// on its pole at ω > 0, so that the Woodbury correction would divide by it and the
    /// frequency must be solved whole (at ω = 0 the dashpots do nothing).
    fn decoupled(
        &self,
        omega: f64,
        p: &[C64],
        size: &[f64],
        q: &mut [C64],
        inv_z: &mut [C64],
        resonant: &mut Vec<usize>,
    ) -> bool {
        let w2 = omega * omega;
        for i in 0..self.modes.len() {
            let wi2 = self.modes.omega[i] * self.modes.omega[i];
            let z = C64::new(wi2 - w2, omega * self.c_prop[i]);
            if omega != 0.0 && self.coupled[i] && z.norm() <= WOODBURY_TOLERANCE * wi2.max(w2) {
                return false;
            }
            if z.norm() <= POLE_TOLERANCE * wi2.max(w2) {
                q[i] = C64::new(0.0, 0.0);
                inv_z[i] = C64::new(0.0, 0.0);
                if excites(p[i], size[i]) {
                    resonant.push(i);
                }
                continue;
            }
            inv_z[i] = reciprocal(z);
            q[i] = p[i] * inv_z[i];
        }
        true
    }

    /// `(I + iωG V D⁻¹ Vᵀ)⁻¹ iωG t` for the Woodbury correction, given `s_ab = (V D⁻¹ Vᵀ)_ab`
    /// (a ≤ b) through `s(a, b, k)`, k the pair's index (see [`pair`]), and `t = V D⁻¹ p`,
    /// into `small.rhs`. `false` if the small system is singular.
    ///
    /// It is solved as `((iωG)⁻¹ + S) y = t`, each row divided by iωg_a: S is symmetric, so
    /// each pair is read once, and nothing is scaled. The row sizes are those of the rows
    /// `I + iωG S` divided by |ωg_a| (each row's terms `1` and `iωg s`), so the scaled rows
    /// that choose the pivots and judge singularity are the same up to a unit factor.
    fn woodbury_core(
        &self,
        omega: f64,
        s: impl Fn(usize, usize, usize) -> C64,
        t: impl Fn(usize) -> C64,
        small: &mut SmallSystem,
    ) -> bool {
        let r = self.g.len();
        let SmallSystem { system, rhs, size } = small;
        for a in 0..r {
            // 1/(iωg) = −i/(ωg); the row's term "1", divided by ωg.
            let inv = 1.0 / (omega * self.g[a]);
            size[a] = inv.abs();
            rhs[a] = t(a);
            system[a * r + a] = C64::new(0.0, -inv);
        }
        let mut pair = 0;
        for a in 0..r {
            for b in a..r {
                let e = s(a, b, pair);
                pair += 1;
                let big = larger(e.re.abs(), e.im.abs());
                size[a] = larger(size[a], big);
                size[b] = larger(size[b], big);
                if a == b {
                    system[a * r + a] += e;
                } else {
                    system[a * r + b] = e;
                    system[b * r + a] = e;
                }
            }
        }
        solve_small(system, rhs, size, r)
    }

    /// Solves the modal equations at ω for modal forces `p` into `q`: the decoupled part, then
    /// with dashpots the Woodbury correction
    /// `q = u − D⁻¹ Vᵀ (I + iωG V D⁻¹ Vᵀ)⁻¹ iωG V u`, `u = D⁻¹ p`.
    /// Returns `false` when the frequency must be solved whole ([`Harmonic::modal_dense`]).
    fn modal_solve(
        &self,
        omega: f64,
        p: &[C64],
        size: &[f64],
        q: &mut [C64],
        resonant: &mut Vec<usize>,
    ) -> bool {
        let n = self.modes.len();
        let mut inv_z = vec![C64::new(0.0, 0.0); n];
        if !self.decoupled(omega, p, size, q, &mut inv_z, resonant) {
            return false;
        }
        if self.g.is_empty() || omega == 0.0 {
            return true;
        }
        let v = &self.v;
        let s = |a: usize, b: usize, _: usize| -> C64 {
            (0..n).map(|i| inv_z[i] * (v[(a, i)] * v[(b, i)])).sum()
        };
        let t = |a: usize| -> C64 { (0..n).map(|i| q[i] * v[(a, i)]).sum() };
        let mut small = SmallSystem::new(self.g.len());
        if !self.woodbury_core(omega, s, t, &mut small) {
            return false;
        }
        let y = &small.rhs;
        for i in 0..n {
            let vty: C64 = (0..self.g.len()).map(|a| y[a] * v[(a, i)]).sum();
            q[i] -= inv_z[i] * vty;
        }
        true
    }

    /// The undamped motions on their pole at ω, which make `Z(ω) = K − ω²M + iωC` singular:
    /// the modes with `|z_i| ≤ POLE_TOLERANCE · max(ω_i², ω²)` (Rayleigh damping only), and of
    /// those, at ω > 0, the combinations no dashpot deforms. Returns the mode indices when the
    /// modes themselves qualify, else the combinations as coefficients over the modes
    /// (orthonormal, so that their motions `Φ y` are M-orthonormal).
    fn null_motions(&self, omega: f64) -> (Vec<usize>, Vec<DVector<f64>>) {
        let w2 = omega * omega;
        let on_pole: Vec<usize> = (0..self.modes.len())
            .filter(|&i| {
                let wi2 = self.modes.omega[i] * self.modes.omega[i];
                let z = C64::new(wi2 - w2, omega * self.c_prop[i]);
                z.norm() <= POLE_TOLERANCE * wi2.max(w2)
            })
            .collect();
        if omega == 0.0 || on_pole.iter().all(|&i| !self.coupled[i]) {
            return (on_pole, Vec::new());
        }
        let free: Vec<usize> = on_pole
            .iter()
            .copied()
            .filter(|&i| !self.coupled[i])
            .collect();
        let damped: Vec<usize> = on_pole
            .iter()
            .copied()
            .filter(|&i| self.coupled[i])
            .collect();
        // Combinations y of the damped ones with V y = 0 (for dashpot rows scaled to unit
        // size): the right singular vectors of V's columns for them with σ ≈ 0.
        let v = self.v.select_columns(&damped);
        let rows = v.nrows().max(damped.len());
        let mut padded = DMatrix::zeros(rows, damped.len());
        for r in 0..v.nrows() {
            let size = v.row(r).amax();
            if size > 0.0 {
                for c in 0..damped.len() {
                    padded[(r, c)] = v[(r, c)] / size;
                }
            }
        }
        let svd = nalgebra::SVD::new(padded, false, true);
        let v_t = svd.v_t.expect("asked for V");
        let mut shapes = Vec::new();
        for (k, &sigma) in svd.singular_values.iter().enumerate() {
            if sigma <= 1e-10 * (damped.len() as f64).sqrt() {
                let mut y = DVector::zeros(self.modes.len());
                for (c, &i) in damped.iter().enumerate() {
                    y[i] = v_t[(k, c)];
                }
                shapes.push(y);
            }
        }
        (free, shapes)
    }

    /// The size `s` of the direct route's regularisation `+ s (MY)(MY)ᵀ` that makes
    /// `K − ω²M + iωC` (ω² = `w2`) regular along its undamped motions on their pole (when
    /// `any`): the larger of ω² and the largest ω_i², of the assembled system's own size.
    #[cfg(feature = "direct-solve")]
    fn null_shift(&self, w2: f64, any: bool) -> f64 {
        if !any {
            return 0.0;
        }
        let top = self.modes.omega.iter().fold(0.0f64, |a, w| a.max(w * w));
        let s = w2.max(top);
        if s > 0.0 { s } else { 1.0 }
    }

    /// The whole modal system `(diag(z_i) + iω Vᵀ G_c V) q = Φᵀ F`, `X = Φ q`, by an LU with
    /// partial pivoting, each row and column scaled by `1/sqrt(ω_i² + ω² + ω Ĉ_ii)`: where the
    /// Woodbury identity would divide by a dashpot-coupled mode on its pole, and at every
    /// frequency for models with many dashpots. The undamped motions on their pole (see
    /// [`Harmonic::null_motions`]) are taken out as the direct route takes them: their load
    /// removed, q kept orthogonal to them (`+ s y yᵀ`), and each one the load excites reported.
    fn modal_dense(&self, omega: f64, f: &DVector<C64>) -> Solution {
        let n = self.modes.len();
        let w2 = omega * omega;
        let (modes_on_pole, combinations) = self.null_motions(omega);
        let mut p = self.modal_force(f);
        let size = self.modal_force_size(&f.map(|c| c.norm()));
        let mut resonant_modes = Vec::new();
        let mut resonant_shapes = Vec::new();
        for &i in &modes_on_pole {
            if excites(p[i], size[i]) {
                resonant_modes.push(i);
            }
            p[i] = C64::new(0.0, 0.0);
        }
        let f_abs = f.map(|c| c.norm());
        for y in &combinations {
            let motion = &self.modes.shapes * y;
            // y is orthonormal over the modes, so yᵀ Φᵀ F is the motion's own force.
            let py: C64 = y.iter().zip(&p).map(|(a, b)| b * *a).sum();
            let size: f64 = motion
                .iter()
                .zip(f_abs.iter())
                .map(|(a, b)| a.abs() * b)
                .sum();
            if excites(py, size) {
                resonant_shapes.push(motion);
            }
            for (pi, yi) in p.iter_mut().zip(y.iter()) {
                *pi -= py * *yi;
            }
        }
        let null: Vec<DVector<f64>> = modes_on_pole
            .iter()
            .map(|&i| DVector::from_fn(n, |k, _| if k == i { 1.0 } else { 0.0 }))
            .chain(combinations)
            .collect();
        let c_d = self.dashpot_damping.get_or_init(|| {
            let gv = DMatrix::from_fn(self.g.len(), n, |a, i| self.g[a] * self.v[(a, i)]);
            self.v.transpose() * gv
        });
        // Each row's own size, without the regularisation.
        let row_size: Vec<f64> = (0..n)
            .map(|i| {
                let wi2 = self.modes.omega[i] * self.modes.omega[i];
                wi2 + w2 + omega * (self.c_prop[i] + c_d[(i, i)]).abs()
            })
            .collect();
        // The regularisation is of the size of the rows it touches (about ω², the motions being
        // on their pole), not of the whole model's: beside a 1e12 N/m joint's 1e15 rad²/s² it
        // would swamp the damped direction's ωc in the same rows (5e-4 relative at a repeated
        // pair's frequency in tests/scale.rs, up to 0.97 in a review's 2 × 2 copy).
        let touched = |i: usize| null.iter().map(|y| y[i] * y[i]).sum::<f64>();
        let shift = if null.is_empty() {
            0.0
        } else {
            let s = (0..n)
                .filter(|&i| touched(i) > 0.0)
                .map(|i| row_size[i])
                .fold(0.0, f64::max);
            if s > 0.0 { s } else { 1.0 }
        };
        let scale: Vec<f64> = (0..n)
            .map(|i| {
                let d = row_size[i] + shift * touched(i);
                if d > 0.0 { 1.0 / d.sqrt() } else { 1.0 }
            })
            .collect();
        let z = DMatrix::from_fn(n, n, |i, j| {
            let mut e = C64::new(
                null.iter().map(|y| y[i] * y[j]).sum::<f64>() * shift,
                omega * c_d[(i, j)],
            );
            if i == j {
                let wi2 = self.modes.omega[i] * self.modes.omega[i];
                e += C64::new(wi2 - w2, omega * self.c_prop[i]);
            }
            e * (scale[i] * scale[j])
        });
        let rhs = DVector::from_fn(n, |i, _| p[i] * scale[i]);
        match z.lu().solve(&rhs) {
            Some(y) if y.iter().all(|c| c.re.is_finite() && c.im.is_finite()) => {
                let q: Vec<C64> = (0..n).map(|i| y[i] * scale[i]).collect();
                Solution {
                    x: self.to_physical(&q),
                    resonant_modes,
                    resonant_shapes,
                    singular: false,
                }
            }
            _ => Solution {
                x: DVector::from_element(self.asm.len(), C64::new(0.0, 0.0)),
                resonant_modes: Vec::new(),
                resonant_shapes: Vec::new(),
                singular: true,
            },
        }
    }

    /// Solve of `(K − ω²M + iωC) X = F` by a scaled LU, with the undamped motions on their
    /// pole (see [`Harmonic::null_motions`]) taken out: their load removed, X kept
    /// M-orthogonal to them (the regularised `Z + s (MY)(MY)ᵀ` is solved), and each one that
    /// the load excites reported.
    #[cfg(feature = "direct-solve")]
    fn direct(&self, omega: f64, f: &DVector<C64>) -> Solution {
        let n = self.asm.len();
        let w2 = omega * omega;
        let (modes_on_pole, combinations) = self.null_motions(omega);
        let null: Vec<DVector<f64>> = modes_on_pole
            .iter()
            .map(|&i| self.modes.shapes.column(i).clone_owned())
            .chain(combinations.iter().map(|y| &self.modes.shapes * y))
            .collect();
        let mut resonant_modes = Vec::new();
        let mut resonant_shapes = Vec::new();
        let mut load = f.clone();
        let f_abs = f.map(|c| c.norm());
        for (k, y) in null.iter().enumerate() {
            let p: C64 = y.iter().zip(f.iter()).map(|(a, b)| b * *a).sum();
            let size: f64 = y.iter().zip(f_abs.iter()).map(|(a, b)| a.abs() * b).sum();
            if excites(p, size) {
                if k < modes_on_pole.len() {
                    resonant_modes.push(modes_on_pole[k]);
                } else {
                    resonant_shapes.push(y.clone());
                }
            }
            for j in 0..n {
                load[j] -= p * (self.asm.mass[j] * y[j]);
            }
        }
        let shift = self.null_shift(w2, !null.is_empty());
        let scale: Vec<f64> = (0..n)
            .map(|i| {
                let m = self.asm.mass[i];
                let d = self.asm.stiffness[(i, i)].abs()
                    + w2 * m
                    + omega * self.asm.damping[(i, i)].abs()
                    + shift * m;
                if d > 0.0 { 1.0 / d.sqrt() } else { 1.0 }
            })
            .collect();
        let my: Vec<Vec<f64>> = null
            .iter()
            .map(|y| (0..n).map(|j| self.asm.mass[j] * y[j]).collect())
            .collect();
        let z = DMatrix::from_fn(n, n, |i, j| {
            let m = if i == j { self.asm.mass[i] } else { 0.0 };
            let s: f64 = my.iter().map(|v| v[i] * v[j]).sum::<f64>() * shift;
            C64::new(
                self.asm.stiffness[(i, j)] - w2 * m + s,
                omega * self.asm.damping[(i, j)],
            ) * (scale[i] * scale[j])
        });
        let rhs = DVector::from_fn(n, |i, _| load[i] * scale[i]);
        let breakdown = || Solution {
            x: DVector::from_element(n, C64::new(0.0, 0.0)),
            resonant_modes: Vec::new(),
            resonant_shapes: Vec::new(),
            singular: true,
        };
        match z.lu().solve(&rhs) {
            Some(y) if y.iter().all(|c| c.re.is_finite() && c.im.is_finite()) => Solution {
                x: DVector::from_fn(n, |i, _| y[i] * scale[i]),
                resonant_modes,
                resonant_shapes,
                singular: false,
            },
            _ => breakdown(),
        }
    }

    /// The responses of the outputs `rows` (one row per output, over the DOFs; `None` for
    /// every DOF) to the excitation at every frequency of `frequencies_hz`.
    ///
    /// The modal route works through the frequencies in blocks of [`BLOCK`], whose buffers
    /// are allocated once and stay in cache. In a block the modal coordinates are stored
    /// transposed, one column per mode over the block's frequencies (real parts above,
    /// imaginary parts below), so that the loop over modes and frequencies runs along memory
    /// and everything that is the same at every frequency — the Woodbury terms and the
    /// outputs — is one real matrix product each.
    pub fn sweep(
        &self,
        excitation: &Excitation,
        rows: Option<&DMatrix<f64>>,
        frequencies_hz: &[f64],
        quantity: Quantity,
    ) -> Response {
        self.sweep_with(excitation, rows, frequencies_hz, quantity, true)
    }

    /// [`Harmonic::sweep`], the banded route allowed or not (the frequencies it hands back are
    /// swept without it).
    fn sweep_with(
        &self,
        excitation: &Excitation,
        rows: Option<&DMatrix<f64>>,
        frequencies_hz: &[f64],
        quantity: Quantity,
        allow_band: bool,
    ) -> Response {
        let n = self.modes.len();
        let m = rows.map_or(n, |r| r.nrows());
        let nf = frequencies_hz.len();
        let sparse_rows: Vec<Vec<(usize, f64)>> = match rows {
            Some(rows) => (0..m)
                .map(|o| {
                    rows.row(o)
                        .iter()
                        .enumerate()
                        .filter(|(_, v)| **v != 0.0)
                        .map(|(k, v)| (k, *v))
                        .collect()
                })
                .collect(),
            None => (0..n).map(|k| vec![(k, 1.0)]).collect(),
        };
        let omegas: Vec<f64> = frequencies_hz
            .iter()
            .map(|f| f * std::f64::consts::TAU)
            .collect();
        let factor = |col: usize| quantity.factor(omegas[col]);

        if let Some(b) = self.banded_route(m).filter(|_| allow_band) {
            let mut banded = Banded::new(self.asm, self.modes, b);
            let mut values = vec![vec![None; nf]; m];
            let mut handed = Vec::new();
            for (col, &omega) in omegas.iter().enumerate() {
                if self.banded_solve(&mut banded, omega, &excitation.at(omega)) {
                    for (o, row) in sparse_rows.iter().enumerate() {
                        let y: C64 = row.iter().map(|&(k, c)| banded.x[k] * c).sum();
                        values[o][col] = Some(y * factor(col));
                    }
                } else {
                    handed.push(col);
                }
            }
            // The frequencies handed back, swept together the modal way.
            let mut method = Method::Direct;
            if !handed.is_empty() {
                let hz: Vec<f64> = handed.iter().map(|&col| frequencies_hz[col]).collect();
                let rest = self.sweep_with(excitation, rows, &hz, quantity, false);
                for (row, rest) in values.iter_mut().zip(&rest.values) {
                    for (&col, v) in handed.iter().zip(rest) {
                        row[col] = *v;
                    }
                }
                if handed.len() == nf {
                    method = rest.method;
                }
            }
            return Response {
                quantity,
                frequencies_hz: frequencies_hz.to_vec(),
                values,
                method,
                banded_frequencies: nf - handed.len(),
            };
        }
        if self.method == Method::Direct || self.dense {
            let mut values = vec![vec![None; nf]; m];
            for (col, &omega) in omegas.iter().enumerate() {
                let solution = self.solve(omega, &excitation.at(omega));
                for (o, row) in sparse_rows.iter().enumerate() {
                    values[o][col] = solution.output(row, self.modes).map(|y| y * factor(col));
                }
            }
            return Response {
                quantity,
                frequencies_hz: frequencies_hz.to_vec(),
                values,
                method: self.method,
                banded_frequencies: 0,
            };
        }

        let r = self.g.len();
        let p0 = self.modal_force(&excitation.constant);
        let p2 = self.modal_force(&excitation.per_omega2);
        let s0 = self.modal_force_size(&excitation.constant.map(|c| c.norm()));
        let s2 = self.modal_force_size(&excitation.per_omega2.map(|c| c.norm()));
        // (C Φ)ᵀ, n × m.
        let out_t = match rows {
            Some(rows) => (rows * &self.modes.shapes).transpose(),
            None => self.modes.shapes.transpose(),
        };
        let block = BLOCK.min(nf.max(1));
        let mut buffers = Block::new(block, n, m, r);
        let products_t = DMatrix::from_fn(n, r * (r + 1) / 2, |i, k| {
            let (a, b) = pair(r, k);
            self.v[(a, i)] * self.v[(b, i)]
        });
        let v_t = self.v.transpose();
        let mut values: Vec<Vec<Option<C64>>> = (0..m).map(|_| Vec::with_capacity(nf)).collect();
        // Frequencies whose modal system is solved whole, and (frequency, mode) of the excited
        // modes on their pole.
        let mut direct = vec![false; nf];
        let mut on_pole: Vec<(usize, usize)> = Vec::new();
        for start in (0..nf).step_by(block) {
            let cols = start..(start + block).min(nf);
            let b = &mut buffers;
            for i in 0..n {
                let wi2 = self.modes.omega[i] * self.modes.omega[i];
                let c = self.c_prop[i];
                let coupled = r > 0 && self.coupled[i];
                let (q_re, q_im) =
                    b.qt.as_mut_slice()[i * 2 * block..(i + 1) * 2 * block].split_at_mut(block);
                let mut iz = coupled.then(|| {
                    b.izt.as_mut_slice()[i * 2 * block..(i + 1) * 2 * block].split_at_mut(block)
                });
                let w = &omegas[cols.clone()];
                let (p0, p2) = (p0[i], p2[i]);
                // The common case first, in straight loops the compiler vectorises: every
                // frequency far from the mode's pole (|z| ≥ |Re z| > the tolerances) and |z|²
                // in range. Where one is not, the mode's block is redone with the tests.
                let fast = match iz.as_mut() {
                    Some((iz_re, iz_im)) => {
                        let fast = reciprocals(w, wi2, c, iz_re, iz_im);
                        modal(w, p0, p2, (iz_re, iz_im), (q_re, q_im));
                        fast
                    }
                    None => {
                        let fast = reciprocals(w, wi2, c, q_re, q_im);
                        modal_in_place(w, p0, p2, q_re, q_im);
                        fast
                    }
                };
                if fast {
                    continue;
                }
                for (k, col) in cols.clone().enumerate() {
                    let w = omegas[col];
                    let w2 = w * w;
                    let z = C64::new(wi2 - w2, w * c);
                    let scale = wi2.max(w2);
                    let p = p0 + p2 * w2;
                    // The Woodbury correction would divide by this mode's z: solve it whole.
                    if coupled && w != 0.0 && within(z, WOODBURY_TOLERANCE * scale) {
                        direct[col] = true;
                    }
                    let (q, inv) = if within(z, POLE_TOLERANCE * scale) {
                        // The mode's term is dropped, and reported if excited.
                        if excites(p, s0[i] + s2[i] * w2) {
                            on_pole.push((col, i));
                        }
                        (C64::new(0.0, 0.0), C64::new(0.0, 0.0))
                    } else {
                        let inv = reciprocal(z);
                        (p * inv, inv)
                    };
                    (q_re[k], q_im[k]) = (q.re, q.im);
                    if let Some((iz_re, iz_im)) = iz.as_mut() {
                        (iz_re[k], iz_im[k]) = (inv.re, inv.im);
                    }
                }
            }
            if r > 0 {
                self.woodbury_block(b, &omegas, cols.clone(), &mut direct, &products_t, &v_t);
            }
            // Yᵀ = Qᵀ (C Φ)ᵀ: one column per output over the block's frequencies.
            product(&mut b.yt, &b.qt, &out_t);
            let ys = b.yt.as_slice();
            for (o, out) in values.iter_mut().enumerate() {
                let (re, im) = ys[o * 2 * block..(o + 1) * 2 * block].split_at(block);
                if quantity == Quantity::Displacement {
                    out.extend((0..cols.len()).map(|k| Some(C64::new(re[k], im[k]))));
                } else {
                    out.extend(
                        cols.clone()
                            .enumerate()
                            .map(|(k, col)| Some(C64::new(re[k], im[k]) * factor(col))),
                    );
                }
            }
        }
        for (col, i) in on_pole {
            let shape = self.modes.shapes.column(i);
            for (o, row) in sparse_rows.iter().enumerate() {
                if participates(row.iter().copied(), shape.as_slice()) {
                    values[o][col] = None;
                }
            }
        }
        for col in (0..nf).filter(|&c| direct[c]) {
            let omega = omegas[col];
            let solution = self.modal_dense(omega, &excitation.at(omega));
            for (o, row) in sparse_rows.iter().enumerate() {
                values[o][col] = solution.output(row, self.modes).map(|y| y * factor(col));
            }
        }
        Response {
            quantity,
            frequencies_hz: frequencies_hz.to_vec(),
            values,
            method: Method::Modal,
            banded_frequencies: 0,
        }
    }

    /// The half-bandwidth b of `K − ω²M + iωC` when an `Auto` sweep of `outputs` outputs is to
    /// solve it directly at each frequency, as a band: for models with dashpots whose DOFs
    /// couple only near neighbours (a chain numbered along it), where a banded LU's order
    /// `n b²` per frequency costs less than the modal route's (the Woodbury correction's
    /// `n r²/2` for r dashpot components, or the whole modal system's `n³/3`), weighed by
    /// [`BANDED_SPEED`]. Only where every elastic `ω²` is at least [`RESOLVED`] times the
    /// largest: there the assembled K and C hold every spring and dashpot to about the
    /// precision the modes have (the symmetric eigensolver is trusted on the same matrices);
    /// beside a stiff joint (a wider spread) the sweep stays modal.
    fn banded_route(&self, outputs: usize) -> Option<usize> {
        let (n, r) = (self.modes.len(), self.g.len());
        if !self.auto || r == 0 || n == 0 {
            return None;
        }
        let b = (*self.band.get_or_init(|| {
            let omega = &self.modes.omega;
            let top = omega.last().map_or(0.0, |w| w * w);
            let resolved = (omega.iter().zip(&self.modes.rigid))
                .all(|(w, &rigid)| rigid || w * w >= RESOLVED * top);
            resolved.then(|| {
                let k = super::band::half_bandwidth(self.asm.stiffness.as_slice(), n);
                k.max(super::band::half_bandwidth(self.asm.damping.as_slice(), n))
            })
        }))?;
        // Flops per frequency (a complex multiply-add is 8): the banded LU's b + 1 rows of
        // 2b + 1 per column, its two triangular solves (3b per row) and the load (2b + 1).
        let (nf, rf, bf, mf) = (n as f64, r as f64, b as f64, outputs as f64);
        let banded = 8.0 * nf * ((bf + 1.0) * (2.0 * bf + 1.0) + 3.0 * bf + 2.0 * bf + 1.0);
        let modal = if self.dense {
            8.0 * nf * nf * nf / 3.0
        } else {
            4.0 * nf * rf * (rf + 1.0) / 2.0
                + 16.0 * nf * rf
                + 8.0 * rf * rf * rf / 3.0
                + 4.0 * nf * mf
        };
        (BANDED_SPEED * banded < modal).then_some(b)
    }

    /// `(K − ω²M + iωC) x = f` at one frequency as a band, into `banded.x`, its rows and
    /// columns scaled by `1/sqrt(|K_ii| + ω² m_i + ω |C_ii|)` as in the direct route.
    /// `false` at ω = 0, beside the pole of a mode without proportional damping (within the
    /// Woodbury route's tolerance: the modal route decides what is a resonance there), below
    /// `RESOLVED ω²_max` in a model with rigid-body modes (where the assembled matrix would
    /// blur their motion), or where a pivot vanishes or the result is not finite: the sweep
    /// then hands the frequency to the modal route, with the others it hands back.
    fn banded_solve(&self, banded: &mut Banded, omega: f64, f: &DVector<C64>) -> bool {
        let w2 = omega * omega;
        let omegas = &self.modes.omega;
        // The modes within the tolerance of ω, outward from it on both sides; one of them
        // with so little proportional damping that its z is within the tolerance too is
        // beside its pole (a mode the dashpots alone damp, or none: a repeated pair may leave
        // a combination undamped, which the modal route finds).
        let near = |i: usize| {
            let (wi2, c) = (omegas[i] * omegas[i], self.c_prop[i]);
            let bound = WOODBURY_TOLERANCE * wi2.max(w2);
            ((wi2 - w2).abs() <= bound).then(|| within(C64::new(wi2 - w2, omega * c), bound))
        };
        let nearest = omegas.partition_point(|&w| w < omega);
        let below = (0..nearest).rev().map(near);
        let above = (nearest..omegas.len()).map(near);
        let beside_pole = below
            .map_while(|b| b)
            .chain(above.map_while(|b| b))
            .any(|b| b);
        if omega == 0.0 || beside_pole || w2 < banded.lowest {
            return false;
        }
        banded.solve(omega, f)
    }

    /// The Woodbury correction for one block of frequencies `cols`, on the transposed layout
    /// of [`Harmonic::sweep`]: with `U = D⁻¹P` (in `qt`) and `Z = D⁻¹` (in `izt`, coupled
    /// modes only), `S_ab = Σ_i V_ai V_bi Z_i` (`products_t` holds `V_ai V_bi` for a ≤ b) and
    /// `T = V U` are matrix products over the block; only the r × r solves remain per
    /// frequency; then `Q = U − Z ∘ (Vᵀ Y)`. A frequency whose small system is singular is
    /// marked in `direct`, to have its modal system solved whole.
    fn woodbury_block(
        &self,
        b: &mut Block,
        omegas: &[f64],
        cols: std::ops::Range<usize>,
        direct: &mut [bool],
        products_t: &DMatrix<f64>,
        v_t: &DMatrix<f64>,
    ) {
        let (n, block) = (self.modes.len(), b.block);
        product(&mut b.st, &b.izt, products_t);
        product(&mut b.tt, &b.qt, v_t);
        b.ywt.fill(0.0);
        let (ss, ts) = (b.st.as_slice(), b.tt.as_slice());
        for (k, col) in cols.clone().enumerate() {
            let omega = omegas[col];
            if omega == 0.0 || direct[col] {
                continue;
            }
            let s = |_: usize, _: usize, pair: usize| {
                let at = pair * 2 * block + k;
                C64::new(ss[at], ss[at + block])
            };
            let t = |a: usize| C64::new(ts[a * 2 * block + k], ts[a * 2 * block + block + k]);
            if self.woodbury_core(omega, s, t, &mut b.small) {
                let ys = b.ywt.as_mut_slice();
                for (a, y) in b.small.rhs.iter().enumerate() {
                    ys[a * 2 * block + k] = y.re;
                    ys[a * 2 * block + block + k] = y.im;
                }
            } else {
                // A singular capacitance matrix: that frequency is solved whole.
                direct[col] = true;
            }
        }
        product(&mut b.wt, &b.ywt, &self.v);
        let (z, w) = (b.izt.as_slice(), b.wt.as_slice());
        let q = b.qt.as_mut_slice();
        let len = cols.len();
        for i in (0..n).filter(|&i| self.coupled[i]) {
            let column = i * 2 * block..(i + 1) * 2 * block;
            let (q_re, q_im) = q[column.clone()].split_at_mut(block);
            let (z, w) = (z[column.clone()].split_at(block), w[column].split_at(block));
            sub_products(
                (&mut q_re[..len], &mut q_im[..len]),
                (&z.0[..len], &z.1[..len]),
                (&w.0[..len], &w.1[..len]),
            );
        }
    }
}

/// `c = a b`, the sweep's dense products: natively from [`FAER_PRODUCT_FROM`] on by faer's
/// kernel, else by nalgebra's; in the page (which does not link faer) with WebAssembly SIMD
/// ([`super::simd`]).
pub(super) fn product(c: &mut DMatrix<f64>, a: &DMatrix<f64>, b: &DMatrix<f64>) {
    debug_assert!(a.ncols() == b.nrows() && c.nrows() == a.nrows() && c.ncols() == b.ncols());
    if a.ncols() == 0 {
        c.fill(0.0);
        return;
    }
    #[cfg(not(target_arch = "wasm32"))]
    if a.ncols() >= FAER_PRODUCT_FROM {
        let (m, k, n) = (a.nrows(), a.ncols(), b.ncols());
        faer::linalg::matmul::matmul(
            faer::MatMut::from_column_major_slice_mut(c.as_mut_slice(), m, n),
            faer::Accum::Replace,
            faer::MatRef::from_column_major_slice(a.as_slice(), m, k),
            faer::MatRef::from_column_major_slice(b.as_slice(), k, n),
            1.0,
            faer::Par::Seq,
        );
        super::avx::clear_upper_state();
        return;
    }
    #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
    {
        let (m, k, n) = (a.nrows(), a.ncols(), b.ncols());
        super::simd::product(c.as_mut_slice(), a.as_slice(), b.as_slice(), m, k, n);
    }
    #[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
    c.gemm(1.0, a, b, 0.0);
}

/// From this inner dimension (modes) on, natively, faer's product kernel runs the sweep's
/// products: on the 100-body chain's (300 modes) the Rayleigh sweep takes 6.7 ms instead of
/// 8.4, but on the 30-body chain's (90) 1.36 instead of 1.02; the two cross between 150 and
/// 180 modes.
#[cfg(not(target_arch = "wasm32"))]
const FAER_PRODUCT_FROM: usize = 160;

/// Frequencies per block of the modal sweep ([`Harmonic::sweep`]).
const BLOCK: usize = 64;

/// The banded direct route's matrices and buffers ([`Harmonic::banded_route`]): the bands of
/// K and C row by row (row i's columns `i − b ..= i + b`, as [`BandLu::load_rows`] takes
/// them), M's diagonal, the scaling padded by b zeros at both ends, and the lowest ω² it
/// takes (`RESOLVED ω²_max` with rigid-body modes, else 0).
struct Banded {
    b: usize,
    lowest: f64,
    k: Vec<f64>,
    c: Vec<f64>,
    mass: Vec<f64>,
    scale: Vec<f64>,
    lu: BandLu<C64>,
    x: Vec<C64>,
}

impl Banded {
    fn new(asm: &Assembly, modes: &Modes, b: usize) -> Banded {
        let n = asm.len();
        let top = modes.omega.last().map_or(0.0, |w| w * w);
        let rigid = modes.rigid.iter().any(|&r| r);
        let band = |a: &DMatrix<f64>| -> Vec<f64> {
            let mut rows = vec![0.0; n * (2 * b + 1)];
            for (i, row) in rows.chunks_exact_mut(2 * b + 1).enumerate() {
                for (t, v) in row.iter_mut().enumerate() {
                    let j = (i + t).wrapping_sub(b);
                    if j < n {
                        *v = a[(i, j)];
                    }
                }
            }
            rows
        };
        Banded {
            b,
            lowest: if rigid { RESOLVED * top } else { 0.0 },
            k: band(&asm.stiffness),
            c: band(&asm.damping),
            mass: asm.mass.as_slice().to_vec(),
            scale: vec![0.0; n + 2 * b],
            lu: BandLu::new(n, b),
            x: vec![C64::new(0.0, 0.0); n],
        }
    }

    /// The scaled solve of [`Harmonic::banded_solve`], once it is known to apply.
    fn solve(&mut self, omega: f64, f: &DVector<C64>) -> bool {
        let (b, w2) = (self.b, omega * omega);
        let w = 2 * b + 1;
        for (i, s) in self.scale[b..b + self.mass.len()].iter_mut().enumerate() {
            let at = i * w + b;
            let d = self.k[at].abs() + w2 * self.mass[i] + omega * self.c[at].abs();
            *s = if d > 0.0 { 1.0 / d.sqrt() } else { 1.0 };
        }
        let (k, c, mass, scale) = (&self.k, &self.c, &self.mass, &self.scale);
        self.lu.load_rows(|i, row| {
            let (k, c) = (&k[i * w..(i + 1) * w], &c[i * w..(i + 1) * w]);
            let si = scale[b + i];
            for (t, v) in row.iter_mut().enumerate() {
                // Column i + t − b's scale sits at i + t (zero off the matrix's ends).
                *v = C64::new(k[t], omega * c[t]) * (si * scale[i + t]);
            }
            row[b] -= C64::new(w2 * mass[i] * si * si, 0.0);
        });
        if !self.lu.factor(0.0) {
            return false;
        }
        let scale = &self.scale[b..];
        for ((x, f), s) in self.x.iter_mut().zip(f.iter()).zip(scale) {
            *x = f * *s;
        }
        self.lu.solve(&mut self.x);
        for (x, s) in self.x.iter_mut().zip(scale) {
            *x *= *s;
        }
        self.x.iter().all(|c| c.re.is_finite() && c.im.is_finite())
    }
}

/// How many times a flop of the banded direct solve ([`Harmonic::banded_route`]) costs one of
/// the modal route's, which is mostly matrix products: 4.2 to 4.8 measured on the generated
/// chains with dashpots of 60 to 200 bodies (each sweep timed by both routes).
const BANDED_SPEED: f64 = 5.0;

/// The buffers of one block of the modal sweep, `block` frequencies, each matrix with the
/// real parts in its first `block` rows and the imaginary parts in the next.
struct Block {
    block: usize,
    /// `Qᵀ` (2·block × n) and, for the dashpot-coupled modes, `(D⁻¹)ᵀ` (0 for the others).
    qt: DMatrix<f64>,
    izt: DMatrix<f64>,
    /// The outputs, 2·block × m.
    yt: DMatrix<f64>,
    /// The Woodbury terms: `Sᵀ` (pairs a ≤ b), `Tᵀ`, `Yᵀ` (2·block × r) and `Wᵀ`.
    st: DMatrix<f64>,
    tt: DMatrix<f64>,
    ywt: DMatrix<f64>,
    wt: DMatrix<f64>,
    small: SmallSystem,
}

impl Block {
    fn new(block: usize, n: usize, m: usize, r: usize) -> Block {
        let d = if r > 0 { 2 * block } else { 0 };
        Block {
            block,
            qt: DMatrix::zeros(2 * block, n),
            izt: DMatrix::zeros(d, n),
            yt: DMatrix::zeros(2 * block, m),
            st: DMatrix::zeros(d, r * (r + 1) / 2),
            tt: DMatrix::zeros(d, r),
            ywt: DMatrix::zeros(d, r),
            wt: DMatrix::zeros(d, n),
            small: SmallSystem::new(r),
        }
    }
}

/// The r × r capacitance system of the Woodbury correction and its right-hand side (the
/// solution, after a solve), reused from one frequency to the next.
struct SmallSystem {
    system: Vec<C64>,
    rhs: Vec<C64>,
    size: Vec<f64>,
}

impl SmallSystem {
    fn new(r: usize) -> SmallSystem {
        SmallSystem {
            system: vec![C64::new(0.0, 0.0); r * r],
            rhs: vec![C64::new(0.0, 0.0); r],
            size: vec![1.0; r],
        }
    }
}

/// The pair (a, b), a ≤ b, of index k among the r (r + 1) / 2 pairs in row order: (0, 0),
/// (0, 1), …, (0, r − 1), (1, 1), …, the order in which [`Harmonic::woodbury_core`] reads them.
fn pair(r: usize, k: usize) -> (usize, usize) {
    let mut a = 0;
    let mut first = 0;
    while first + (r - a) <= k {
        first += r - a;
        a += 1;
    }
    (a, a + k - first)
}

#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
use super::simd::{modal, modal_in_place};

/// `q −= z w` entry by entry, for complex numbers stored as their real and imaginary parts.
#[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
fn sub_products(q: (&mut [f64], &mut [f64]), z: (&[f64], &[f64]), w: (&[f64], &[f64])) {
    for k in 0..q.0.len() {
        let (zr, zi, wr, wi) = (z.0[k], z.1[k], w.0[k], w.1[k]);
        q.0[k] -= zr * wr - zi * wi;
        q.1[k] -= zr * wi + zi * wr;
    }
}

#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
use super::simd::sub_products;

/// `q = (p0 + p2 ω²) z` at each ω of `w` (the modal coordinates from the receptances).
#[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
fn modal(w: &[f64], p0: C64, p2: C64, z: (&[f64], &[f64]), q: (&mut [f64], &mut [f64])) {
    let (zs, qs) = (z.0.iter().zip(z.1), q.0.iter_mut().zip(q.1.iter_mut()));
    for ((&w, (&zr, &zi)), (qr, qi)) in w.iter().zip(zs).zip(qs) {
        let v = (p0 + p2 * (w * w)) * C64::new(zr, zi);
        (*qr, *qi) = (v.re, v.im);
    }
}

/// [`modal`] in place: `re`, `im` hold `z` on entry and `q` on return.
#[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
fn modal_in_place(w: &[f64], p0: C64, p2: C64, re: &mut [f64], im: &mut [f64]) {
    for ((&w, r), i) in w.iter().zip(re.iter_mut()).zip(im.iter_mut()) {
        let v = (p0 + p2 * (w * w)) * C64::new(*r, *i);
        (*r, *i) = (v.re, v.im);
    }
}

/// `1/z` for `z = ω_i² − ω² + iωc` at each ω of `w`, into `re` and `im`, in a loop without
/// branches. Returns whether every z was far from its pole — `|Re z|` above
/// [`WOODBURY_TOLERANCE`] (> [`POLE_TOLERANCE`]) of `max(ω_i², ω²)` — and of a size whose
/// square neither overflows nor underflows, so that the plain formula is exact to rounding;
/// where not, the caller redoes the values with [`reciprocal`] and the pole tests.
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
fn reciprocals(w: &[f64], wi2: f64, c: f64, re: &mut [f64], im: &mut [f64]) -> bool {
    super::simd::reciprocals(w, wi2, c, WOODBURY_TOLERANCE, re, im)
}

#[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
fn reciprocals(w: &[f64], wi2: f64, c: f64, re: &mut [f64], im: &mut [f64]) -> bool {
    let mut fast = true;
    for ((&w, zr), zi) in w.iter().zip(re.iter_mut()).zip(im.iter_mut()) {
        let w2 = w * w;
        let (a, b) = (wi2 - w2, w * c);
        let size = a.abs();
        fast &= (size > WOODBURY_TOLERANCE * wi2.max(w2))
            & (size > 1e-150)
            & (size < 1e150)
            & (b.abs() < 1e150);
        let inv = 1.0 / (a * a + b * b);
        (*zr, *zi) = (a * inv, -b * inv);
    }
    fast
}

/// The larger of `a` and `b`, where neither is NaN, as a comparison: in the page `f64::max`
/// (which ignores a NaN) is a call into the runtime, and this runs some 10⁵ times per sweep.
fn larger(a: f64, b: f64) -> f64 {
    if b > a { b } else { a }
}

/// `|z| ≤ bound`, as `z.norm() <= bound` decides it, without the square root where the larger
/// component already decides (`max ≤ |z| ≤ |re| + |im|`).
fn within(z: C64, bound: f64) -> bool {
    let (a, b) = (z.re.abs(), z.im.abs());
    let (big, small) = if a >= b { (a, b) } else { (b, a) };
    if big > bound {
        false
    } else if big + small <= bound {
        true
    } else {
        z.norm() <= bound
    }
}

/// The row from `k` on whose entry in column `k` of the row-major r × r `m` is largest in
/// modulus, and that entry's squared modulus: the partial pivot of elimination step k.
pub(super) fn pivot_row(m: &[C64], r: usize, k: usize) -> (usize, f64) {
    let (mut p, mut best) = (k, m[k * r + k].norm_sqr());
    for i in k + 1..r {
        let v = m[i * r + k].norm_sqr();
        if v > best {
            (p, best) = (i, v);
        }
    }
    (p, best)
}

/// `row −= f · pivot`, entry by entry.
#[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
pub(super) fn sub_scaled(row: &mut [C64], pivot: &[C64], f: C64) {
    for (x, &u) in row.iter_mut().zip(pivot) {
        *x -= f * u;
    }
}

#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
pub(super) use super::simd::sub_scaled;

/// Solves the r × r complex system `m x = b` (row-major `m`; `b` becomes `x`) by Gaussian
/// elimination with partial pivoting, each row i first divided by `row_size[i]`, the size of
/// the terms it was summed from (the rows of dashpots of 1e-3 and 1e12 N·s/m differ by as
/// much, and a row that cancels to nothing must not be scaled back up). `false` when it is
/// singular: a pivot at most 1e-14 of its scaled row. The Woodbury systems are small (one row
/// per dashpot component) and solved at every frequency, so this stays off nalgebra's generic
/// LU, which is several times slower in the page's size-optimised build.
fn solve_small(m: &mut [C64], b: &mut [C64], row_size: &[f64], r: usize) -> bool {
    for i in 0..r {
        let size = row_size[i];
        if !(size > 0.0 && size.is_finite()) {
            return false;
        }
        let inv = 1.0 / size;
        m[i * r..(i + 1) * r].iter_mut().for_each(|c| *c *= inv);
        b[i] *= inv;
    }
    // Pivots are compared by squared modulus (the rows are scaled to at most about 1, so the
    // squares neither overflow nor, above the singularity threshold, underflow).
    for k in 0..r {
        let (p, best) = pivot_row(m, r, k);
        if best <= 1e-28 || best == 0.0 {
            return false;
        }
        if p != k {
            for j in 0..r {
                m.swap(k * r + j, p * r + j);
            }
            b.swap(k, p);
        }
        let inv = m[k * r + k].inv();
        let (above, below) = m.split_at_mut((k + 1) * r);
        let pivot = &above[k * r + k + 1..];
        for i in k + 1..r {
            let row = &mut below[(i - k - 1) * r..(i - k) * r];
            let f = row[k] * inv;
            if f == C64::new(0.0, 0.0) {
                continue;
            }
            // Column k is left as it is: nothing reads it again.
            sub_scaled(&mut row[k + 1..], pivot, f);
            let bk = b[k];
            b[i] -= f * bk;
        }
    }
    for k in (0..r).rev() {
        let mut sum = b[k];
        for j in k + 1..r {
            sum -= m[k * r + j] * b[j];
        }
        b[k] = sum / m[k * r + k];
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A singular Woodbury (capacitance) system sends the frequency to the whole modal system,
    /// in the single-frequency route and in the sweep. It cannot happen with dashpots ≥ 0 (the
    /// capacitance matrix is singular only with the whole system, which the pole test catches
    /// first), so the test makes one: an SDOF with Rayleigh α and a *negative* dashpot
    /// `g = −α / V²` that cancels it, which leaves `1 + iω g s = 0` at ω_n — and the whole
    /// system `z + iω g V² = 0` singular too, which the whole solve reports (no value) rather
    /// than dividing by it.
    #[test]
    fn singular_woodbury_system_falls_back_to_the_whole_modal_system() {
        let model = crate::model::Model::from_json(
            r#"{"format": "damperlab-model", "version": 1,
                "bodies": [{"id": "m", "mass": 2, "position": [0, 0], "guide": ["y"]}],
                "springs": [{"id": "k", "kind": "bushing", "from": "ground", "to": "m", "at": [0, 0], "ky": 800}],
                "dampers": [{"id": "c", "kind": "bushing", "from": "ground", "to": "m", "at": [0, 0], "cy": 3}],
                "rayleigh": {"alpha": 0.5},
                "loads": [{"id": "f", "kind": "force", "body": "m", "fy": 1}]}"#,
        )
        .unwrap()
        .1;
        let asm = Assembly::new(&model);
        let modes = Modes::undamped(&asm).unwrap();
        let mut h = Harmonic::new(&asm, &modes, Method::Modal);
        assert_eq!(h.g.len(), 1);
        h.g[0] = -asm.alpha / (h.v[(0, 0)] * h.v[(0, 0)]);
        let omega = modes.omega[0];
        let ex = asm.harmonic_forces(&model);
        let f = ex.at(omega);
        let p = h.modal_force(&f);
        let size = h.modal_force_size(&f.map(|c| c.norm()));
        let mut q = vec![C64::new(0.0, 0.0); 1];
        assert!(!h.modal_solve(omega, &p, &size, &mut q, &mut Vec::new()));
        let whole = h.solve(omega, &f);
        assert!(whole.singular);
        assert_eq!(whole.dof(0, &modes), None);
        let rows = DMatrix::identity(1, 1);
        let hz = omega / std::f64::consts::TAU;
        let swept = h.sweep(&ex, Some(&rows), &[hz, 0.5 * hz], Quantity::Displacement);
        assert_eq!(swept.values[0][0], None);
        // The other frequency stays on the Woodbury route and solves the (altered) system,
        // as the whole modal solve does.
        let w = 0.5 * omega;
        let z = C64::new(
            modes.omega[0].powi(2) - w * w,
            w * (asm.alpha + h.g[0] * h.v[(0, 0)].powi(2)),
        );
        let expected = p[0] / z * modes.shapes[(0, 0)] * (ex.at(w)[0] / f[0]);
        let got = swept.values[0][1].unwrap();
        assert!((got - expected).norm() < 1e-12 * got.norm());
        let whole = h.modal_dense(w, &ex.at(w)).x[0];
        assert!((whole - expected).norm() < 1e-12 * got.norm());
    }

    /// The sweep's products (faer's kernel natively) agree with nalgebra's to rounding, on
    /// blocks of the sweep's shapes with entries from 1e-3 to 1e12 of either sign (a sensor's
    /// mass beside a bolted joint's stiffness), and on an empty inner dimension.
    #[test]
    fn sweep_products_match_nalgebra_across_scales() {
        let mut rng = crate::test_rng::Xorshift::new(0x2545_f491_4f6c_dd1d);
        let mut next = move || rng.unit();
        for (m, k, n) in [
            (128, 300, 300),
            (3, 160, 2),
            (128, 90, 5),
            (2, 3, 1),
            (64, 17, 33),
            (7, 0, 4),
        ] {
            let mut entry = || {
                let scale = 10f64.powf(-3.0 + 15.0 * next());
                if next() < 0.5 { -scale } else { scale }
            };
            let a = DMatrix::from_fn(m, k, |_, _| entry());
            let b = DMatrix::from_fn(k, n, |_, _| entry());
            let mut c = DMatrix::from_element(m, n, f64::NAN);
            product(&mut c, &a, &b);
            let reference = &a * &b;
            let bound = a.abs() * b.abs();
            for ((x, y), s) in c.iter().zip(reference.iter()).zip(bound.iter()) {
                assert!(
                    (x - y).abs() <= 4.0 * (k as f64 + 2.0) * f64::EPSILON * s,
                    "{m}x{k}x{n}: {x} vs {y}"
                );
            }
        }
    }

    #[test]
    fn small_solve_matches_nalgebra() {
        let r = 5;
        let m: Vec<C64> = (0..r * r)
            .map(|k| {
                C64::new(
                    ((k * 7) % 5) as f64 - 2.0 + if k % (r + 1) == 0 { 4.0 } else { 0.0 },
                    ((k * 3) % 4) as f64 - 1.5,
                )
            })
            .collect();
        let b: Vec<C64> = (0..r).map(|k| C64::new(k as f64, 1.0 - k as f64)).collect();
        let reference = DMatrix::from_row_slice(r, r, &m)
            .lu()
            .solve(&DVector::from_column_slice(&b))
            .unwrap();
        let (mut mm, mut x) = (m.clone(), b.clone());
        let size: Vec<f64> = (0..r)
            .map(|i| {
                m[i * r..(i + 1) * r]
                    .iter()
                    .fold(0.0f64, |a, c| a.max(c.norm()))
            })
            .collect();
        assert!(solve_small(&mut mm, &mut x, &size, r));
        for (a, b) in x.iter().zip(reference.iter()) {
            assert!((a - b).norm() < 1e-12, "{a} vs {b}");
        }
        let mut singular = vec![
            C64::new(1.0, 0.0),
            C64::new(2.0, 0.0),
            C64::new(2.0, 0.0),
            C64::new(4.0, 0.0),
        ];
        assert!(!solve_small(
            &mut singular,
            &mut [C64::new(1.0, 0.0), C64::new(1.0, 0.0)],
            &[2.0, 4.0],
            2
        ));
        // Rows of very different sizes are not singular.
        let mut graded = vec![
            C64::new(1e12, 0.0),
            C64::new(2e12, 0.0),
            C64::new(1e-3, 0.0),
            C64::new(-1e-3, 0.0),
        ];
        let mut rhs = [C64::new(3e12, 0.0), C64::new(0.0, 0.0)];
        assert!(solve_small(&mut graded, &mut rhs, &[2e12, 1e-3], 2));
        assert!((rhs[0] - 1.0).norm() < 1e-12 && (rhs[1] - 1.0).norm() < 1e-12);
    }
}

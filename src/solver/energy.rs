//! Energy per mode: which spring holds a mode's strain energy and which motion its kinetic
//! energy, hence which spring moves which frequency (physics.md §§ 3, 5); and the paper's
//! sizing-spreadsheet estimate, the uncoupled frequency of each DOF (its § 4.3).
//!
//! **Strain energy.** K is the sum of the springs' parts, `K = Σ_s B_sᵀ G_s B_s` (`B_s` the
//! spring's three rows of A, `G_s = diag(k_x, k_y, k_r)`), so for a mass-normalised mode φ_i
//! (`φ_iᵀMφ_i = 1`, `φ_iᵀKφ_i = ω_i²`)
//!
//! ```text
//! ½ φ_iᵀ K φ_i = Σ_s Σ_c ½ k_{s,c} (b_{s,c} · φ_i)²,     share_{i,s} = Σ_c k_{s,c} (b_{s,c}·φ_i)² / Σ_s (…)
//! ```
//!
//! with `b_{s,c}` row c (x, y or rotation, in the spring's frame) of `B_s`. Every term is a
//! square times a stiffness, so the shares lie in [0, 1] and sum to 1 at any scale (the
//! divisor is their own sum, ω_i² to rounding). A rigid-body mode deforms no spring: it has no
//! strain energy and no spring shares.
//!
//! **Kinetic energy** (at the instant of largest velocity, `½ ω² φᵀMφ`) splits body by body
//! and along the *global* axes: with `(u, v, θ) = E_j φ_j` the global motion of body j,
//! `m u² + m v² + J θ²`. A guide frame's axes are orthonormal, so a body on a turned guide
//! gets the same total as its own DOFs, `Σ m_k φ_k²`, split into global x and y.
//!
//! **Sensitivity** (first-order perturbation of `K φ = ω² M φ`, φ mass-normalised):
//! `∂ω_i²/∂k_{s,c} = (b_{s,c}·φ_i)²`. When all stiffnesses of spring s scale together by a
//! factor k_s (k_s = 1 as modelled, so for a bushing it scales k_x, k_y and k_r at once; for a
//! coil it is the same as scaling k), `k_s ∂ω_i²/∂k_s = share_{i,s} ω_i²`, hence
//! `∂f_i/∂k_s = f_i · share_{i,s} / (2 k_s)`: a spring made 1 % stiffer raises f_i by
//! `share/2` %, and the spring with the largest share moves the frequency most. (The shares
//! of a mode sum to 1 because ω² is homogeneous of degree one in the stiffnesses.)
//!
//! **Repeated frequencies.** Modes of one frequency have no unique shapes (physics.md § 5),
//! and one shape's shares depend on the basis the eigensolver chose. Modes whose ω² agree to
//! within what the eigensolver resolves ([`REPEATED_TOLERANCE`] of the larger one, or of the
//! largest ω² of all where the modes came from the route whose error is absolute) form a
//! group, and each reports the group's shares
//! averaged — the trace over the eigenspace, which no basis changes. The sensitivity is then
//! that of the group's mean ω². Rigid-body modes form one such group.
//!
//! **Uncoupled estimate** (the paper's spreadsheet): `f_j = √(K_jj / M_jj) / 2π` for each DOF
//! on its own, all others held. The diagonal of `M^{-1/2} K M^{-1/2}` lies between its
//! smallest and largest eigenvalues and has the same sum, so the estimates sit inside the
//! coupled range; they differ from the coupled frequencies by the off-diagonal terms of K
//! (coupling, measured by `|K_jk| / √(K_jj K_kk)`).

use std::ops::Range;

use super::assemble::Assembly;
use super::modes::Modes;
use crate::model::Model;

/// Elastic modes whose ω² differ by at most this fraction of the resolution share a
/// frequency: of the larger ω² of the two, or, when every elastic ω² is within
/// [`RESOLVED`](super::modes::RESOLVED) of the largest (so that the modes may come from the
/// fast route, whose error is about `n ε ω²_max`), of the largest ω². A shape is resolved to
/// about the eigenvalue's error over the gap, so the individual shapes (and shares) of modes
/// this close are uncertain in their third digit or worse and only their sum means something.
/// A model with a wider spread (the soft modes beside a 1e12 N/m joint) has its modes from the
/// graded route, which keeps each ω² to a relative accuracy: its soft modes 100 and 400 rad²/s²
/// apart keep their own shares, where ω²_max = 1e15 would have merged them.
pub const REPEATED_TOLERANCE: f64 = 1e-12;

/// One spring's part in one mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpringEnergy {
    /// Share of the mode's strain energy (0 to 1); the shares of a mode sum to 1.
    pub share: f64,
    /// The share split into the spring's x, y and rotation stiffness (in its own frame);
    /// they sum to `share`.
    pub components: [f64; 3],
    /// `∂ω²/∂k_c = (b_c·φ)²` for the spring's x, y and rotation stiffness
    /// (rad²/s² per N/m, or per N·m/rad); defined also where `k_c` is 0 (adding it).
    pub d_omega2_dk: [f64; 3],
}

/// The energy distribution of one mode.
#[derive(Clone, Debug, PartialEq)]
pub struct ModeEnergy {
    /// Natural frequency (Hz); 0 for a rigid-body mode.
    pub frequency_hz: f64,
    /// Each spring's part, in model order; `None` for a rigid-body mode (no strain energy).
    pub springs: Option<Vec<SpringEnergy>>,
    /// Each body's share of the kinetic energy, in model order, along global x, y and about z;
    /// they sum to 1 over all bodies.
    pub bodies: Vec<[f64; 3]>,
    /// The modes (indices into [`Modes`]) that share this mode's frequency, this one
    /// included; its shares are the group's average. Length 1 for a simple frequency.
    pub group: Range<usize>,
}

impl ModeEnergy {
    /// The spring with the largest strain-energy share (the first of equal ones), if elastic.
    pub fn dominant_spring(&self) -> Option<usize> {
        let springs = self.springs.as_ref()?;
        let mut best: Option<usize> = None;
        for (s, e) in springs.iter().enumerate() {
            if best.is_none_or(|b| e.share > springs[b].share) {
                best = Some(s);
            }
        }
        best
    }

    /// Whether the frequency is repeated (the shares are a group's average).
    pub fn is_repeated(&self) -> bool {
        self.group.len() > 1
    }
}

/// How a spring moves a mode's frequency, to first order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sensitivity {
    /// The spring (index into the model's springs).
    pub spring: usize,
    /// Its strain-energy share in the mode.
    pub share: f64,
    /// `∂f/∂k_s` with k_s the factor scaling all the spring's stiffnesses (1 as modelled):
    /// `f · share / 2` (Hz per unit factor). A 1 % stiffer spring raises f by 0.01 times this.
    pub hz_per_factor: f64,
    /// `∂f/∂k_c` for the spring's x, y and rotation stiffness alone (Hz per N/m, or per
    /// N·m/rad): `(b_c·φ)² / (4π ω)`.
    pub hz_per_stiffness: [f64; 3],
}

/// The energy distribution of every mode of a model.
#[derive(Clone, Debug, PartialEq)]
pub struct Energy {
    /// One entry per mode, in the order of [`Modes`] (ascending frequency).
    pub modes: Vec<ModeEnergy>,
    /// Natural angular frequencies ω_i (rad/s), as in [`Modes::omega`].
    omega: Vec<f64>,
}

impl Energy {
    /// The strain- and kinetic-energy shares of every mode of `model`, from the solver's own
    /// assembly and modes.
    pub fn new(model: &Model, asm: &Assembly, modes: &Modes) -> Energy {
        let mut result = Vec::with_capacity(modes.len());
        for group in frequency_groups(modes) {
            let springs = group_springs(asm, modes, &group);
            let bodies = group_bodies(model, asm, modes, &group);
            // Each mode of a repeated frequency gets the group's shares; the last takes them.
            let last = group.end - 1;
            for i in group.start..last {
                result.push(ModeEnergy {
                    frequency_hz: modes.frequency_hz(i),
                    springs: springs.clone(),
                    bodies: bodies.clone(),
                    group: group.clone(),
                });
            }
            result.push(ModeEnergy {
                frequency_hz: modes.frequency_hz(last),
                springs,
                bodies,
                group,
            });
        }
        Energy {
            modes: result,
            omega: modes.omega.clone(),
        }
    }

    /// Every spring's effect on the frequency of mode i (index into [`Modes`]), largest first
    /// (by share, which orders the effect of a relative stiffening); empty for a rigid-body
    /// mode. Equal shares keep the model's order.
    pub fn sensitivities(&self, i: usize) -> Vec<Sensitivity> {
        let mode = &self.modes[i];
        let Some(springs) = &mode.springs else {
            return Vec::new();
        };
        let omega = self.omega[i];
        let mut list: Vec<Sensitivity> = springs
            .iter()
            .enumerate()
            .map(|(s, e)| Sensitivity {
                spring: s,
                share: e.share,
                hz_per_factor: mode.frequency_hz * e.share / 2.0,
                hz_per_stiffness: e
                    .d_omega2_dk
                    .map(|d| d / (2.0 * std::f64::consts::TAU * omega)),
            })
            .collect();
        crate::sort::by_key(&mut list, |e| -e.share);
        list
    }
}

/// The energy of mode i alone (`None` past the last mode): what [`Energy::new`] gives for it,
/// computed from its frequency's group only. A view of one mode (the animated one) needs no
/// more; the 500-body chain's 1500 modes of 500 springs each take half a second all at once.
pub fn mode_energy(model: &Model, asm: &Assembly, modes: &Modes, i: usize) -> Option<ModeEnergy> {
    let group = group_of(modes, i)?;
    Some(ModeEnergy {
        frequency_hz: modes.frequency_hz(i),
        springs: group_springs(asm, modes, &group),
        bodies: group_bodies(model, asm, modes, &group),
        group,
    })
}

/// Mode i's springs' parts alone (its [`ModeEnergy::springs`]), without the bodies' kinetic
/// energy: what the frequency table's "most strain in" needs of each mode.
pub fn mode_springs(asm: &Assembly, modes: &Modes, i: usize) -> Option<Vec<SpringEnergy>> {
    group_springs(asm, modes, &group_of(modes, i)?)
}

/// The springs' parts of a group's modes: the group's average of each spring's `(b_{s,c}·φ)²`,
/// summed mode by mode in the group's order; `None` for rigid-body modes (or no strain).
fn group_springs(asm: &Assembly, modes: &Modes, group: &Range<usize>) -> Option<Vec<SpringEnergy>> {
    if modes.rigid[group.start] {
        return None;
    }
    let size = group.len() as f64;
    let mut d = vec![[0.0; 3]; asm.spring_rows.len()];
    for i in group.clone() {
        let phi = modes.shape(i);
        let phi = phi.as_slice();
        for (sum, link) in d.iter_mut().zip(&asm.spring_rows) {
            for (c, slot) in sum.iter_mut().enumerate() {
                let b: f64 = link
                    .dofs
                    .iter()
                    .zip(&link.rows[c])
                    .map(|(&k, a)| a * phi[k])
                    .sum();
                *slot += b * b;
            }
        }
    }
    for sum in d.iter_mut() {
        *sum = sum.map(|v| v / size);
    }
    let parts: Vec<[f64; 3]> = d
        .iter()
        .zip(&asm.spring_rows)
        .map(|(d, link)| [0, 1, 2].map(|c| link.values[c] * d[c]))
        .collect();
    let total: f64 = parts.iter().flatten().sum();
    (total > 0.0 && total.is_finite()).then(|| {
        parts
            .iter()
            .zip(&d)
            .map(|(p, d)| {
                let components = p.map(|v| v / total);
                SpringEnergy {
                    share: components.iter().sum(),
                    components,
                    d_omega2_dk: *d,
                }
            })
            .collect()
    })
}

/// Each body's share of the kinetic energy of a group's modes (the group's average), along
/// global x, y and about z.
fn group_bodies(
    model: &Model,
    asm: &Assembly,
    modes: &Modes,
    group: &Range<usize>,
) -> Vec<[f64; 3]> {
    let size = group.len() as f64;
    let mut t = vec![[0.0; 3]; model.bodies.len()];
    for i in group.clone() {
        let phi = modes.shape(i);
        let phi = phi.as_slice();
        for ((j, body), sum) in model.bodies.iter().enumerate().zip(t.iter_mut()) {
            let [u, v, theta] = asm.dofs.body_motion(j, phi);
            sum[0] += body.mass * u * u;
            sum[1] += body.mass * v * v;
            sum[2] += body.inertia * theta * theta;
        }
    }
    for sum in t.iter_mut() {
        *sum = sum.map(|v| v / size);
    }
    let t_total: f64 = t.iter().flatten().sum();
    t.iter()
        .map(|b| b.map(|v| if t_total > 0.0 { v / t_total } else { 0.0 }))
        .collect()
}

/// Whether consecutive modes `prev` and `i` share a frequency (see [`frequency_groups`]);
/// `floor` is [`absolute_resolution`].
fn same_frequency(modes: &Modes, floor: f64, prev: usize, i: usize) -> bool {
    let lambda = |i: usize| modes.omega[i] * modes.omega[i];
    if modes.rigid[i] || modes.rigid[prev] {
        modes.rigid[i] && modes.rigid[prev]
    } else {
        lambda(i) - lambda(prev) <= REPEATED_TOLERANCE * lambda(i).max(floor)
    }
}

/// The ω² to which [`REPEATED_TOLERANCE`] applies at least: the largest ω² when every elastic
/// ω² is within [`RESOLVED`](super::modes::RESOLVED) of it (the modes may be the fast route's,
/// whose error is absolute), else 0 (they are the graded route's, accurate relatively).
fn absolute_resolution(modes: &Modes) -> f64 {
    let elastic = || {
        (0..modes.len())
            .filter(|&i| !modes.rigid[i])
            .map(|i| modes.omega[i].powi(2))
    };
    let top = elastic().fold(0.0, f64::max);
    let bottom = elastic().fold(f64::INFINITY, f64::min);
    if bottom >= super::modes::RESOLVED * top {
        top
    } else {
        0.0
    }
}

/// The group of [`frequency_groups`] that holds mode i, found from i's neighbours.
fn group_of(modes: &Modes, i: usize) -> Option<Range<usize>> {
    if i >= modes.len() {
        return None;
    }
    let floor = absolute_resolution(modes);
    let mut start = i;
    while start > 0 && same_frequency(modes, floor, start - 1, start) {
        start -= 1;
    }
    let mut end = i + 1;
    while end < modes.len() && same_frequency(modes, floor, end - 1, end) {
        end += 1;
    }
    Some(start..end)
}

/// Consecutive modes of one frequency: the rigid-body modes, then elastic modes whose ω²
/// differ by at most [`REPEATED_TOLERANCE`] of the resolution (see [`same_frequency`]).
fn frequency_groups(modes: &Modes) -> Vec<Range<usize>> {
    let floor = absolute_resolution(modes);
    let mut groups: Vec<Range<usize>> = Vec::new();
    for i in 0..modes.len() {
        if let Some(last) = groups.last_mut()
            && same_frequency(modes, floor, last.end - 1, i)
        {
            last.end = i + 1;
            continue;
        }
        groups.push(i..i + 1);
    }
    groups
}

/// The paper's sizing estimate for one DOF: its frequency with every other DOF held.
#[derive(Clone, Debug, PartialEq)]
pub struct Uncoupled {
    /// The DOF (index into the assembly's DOFs).
    pub dof: usize,
    /// Its name, e.g. `block.y`.
    pub name: String,
    /// `√(K_jj / M_jj) / 2π` (Hz); 0 when no spring resists the motion.
    pub frequency_hz: f64,
    /// The DOF it is most strongly coupled to and the coupling `|K_jk| / √(K_jj K_kk)`
    /// (0: independent, 1: the two move as one); `None` when it couples to nothing.
    pub coupling: Option<(usize, f64)>,
}

/// The uncoupled estimate of every DOF, in DOF order (physics.md § 5; the paper's § 4.3).
pub fn uncoupled(asm: &Assembly) -> Vec<Uncoupled> {
    let k = &asm.stiffness;
    let n = asm.len();
    (0..n)
        .map(|j| {
            let kjj = k[(j, j)];
            let coupling = (0..n)
                .filter(|&o| o != j && kjj > 0.0 && k[(o, o)] > 0.0 && k[(j, o)] != 0.0)
                .map(|o| (o, k[(j, o)].abs() / (kjj * k[(o, o)]).sqrt()))
                .fold(None, |best: Option<(usize, f64)>, c| match best {
                    Some(b) if b.1 >= c.1 => Some(b),
                    _ => Some(c),
                });
            Uncoupled {
                dof: j,
                name: asm.dofs.dofs[j].name.clone(),
                frequency_hz: (kjj.max(0.0) / asm.mass[j]).sqrt() / std::f64::consts::TAU,
                coupling,
            }
        })
        .collect()
}

//! Dynamic-damper (tuned-mass-damper) design (physics.md § 8).
//!
//! The main system seen by a damper at point P of body j acting along the unit direction
//! `n = (cos ψ, sin ψ)` is, for the target mode i, a single mass of the effective modal mass
//! `M_eff = 1 / Σ_k (nᵀ T_j(P) φ_k,j)²` (φ mass-normalised) on a spring of frequency ω_i, the
//! sum over the modes k of the target's eigenspace: the elastic modes within
//! [`REPEATED_TOLERANCE`] of ω_i. For a single mode that is `1 / (nᵀ T_j(P) φ_i,j)²`; for a
//! repeated frequency the shapes are any basis of the eigenspace, and only the sum does not
//! depend on which (an isotropic rotor has `M_eff` equal to its mass in every direction).
//! The damper mass is `m_d = μ M_eff`. Two tunings:
//! - the paper's rule: the damper's own frequency equals the unwanted excitation frequency
//!   ω_t, `k_d = m_d ω_t²`, no dashpot — the main mass then stands still at ω_t, with two new
//!   resonances either side;
//! - Den Hartog's optimum for a damped absorber: `ω_d = ω_i / (1 + μ)`,
//!   `c_opt = 2 ζ m_d ω_i` with `ζ = sqrt(3μ / (8 (1 + μ)³))`, which makes the two peaks of the
//!   main mass nearly equal and as low as a damper of that mass can make them.
//!
//! **The model's Rayleigh damping acts on the added damper too** (`C = αM + βK` is the whole
//! model's): its spring gets `β k_d` in parallel, a dashpot across the spring like Den Hartog's
//! own, and its mass `α m_d` on its absolute velocity, a dashpot to ground that Den Hartog's
//! model does not have. The design accounts for the first exactly: Den Hartog's dashpot is
//! `c_d = c_opt − β k_d`, so that the damping across the spring is his optimum (none when `β k_d`
//! alone exceeds it, which [`DamperDesign::rayleigh_exceeds_optimum`] tells). The second no
//! dashpot between host and damper can cancel; it is left as the model says, and reported
//! ([`RayleighOnDamper`]): on the paper's block (α = 0.1 1/s) it is 1 % of `c_opt`. The paper's
//! rule wants no damping at all; the Rayleigh damping still gives its damper a damping ratio
//! `α/(2ω_d) + βω_d/2`, which keeps the main mass from standing quite still at the tuning.
//!
//! [`add_damper`] puts the designed damper into a model file: a body guided along n (so it
//! adds one DOF and no rigid-body mode), a coil spring along n from P to it, and for Den
//! Hartog a coil dashpot beside the spring.

use std::f64::consts::TAU;

use super::assemble::Assembly;
use super::error::SolveError;
use super::modes::Modes;
use crate::model::check::{MAX_COORDINATE, MAX_VALUE, MIN_MASS};
use crate::model::{
    Axis, BodyFile, DashpotFile, LinkKind, Model, ModelFile, OutputFile, Shape, SpringFile,
};

/// What the damper should cancel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Target {
    /// A mode, numbered from 1 in ascending frequency.
    Mode(usize),
    /// An excitation frequency (Hz); the nearest elastic mode supplies the modal mass.
    FrequencyHz(f64),
}

/// How the damper is tuned.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tuning {
    /// `k = m ω_t²`, no damping (the paper's rule).
    Paper,
    /// Den Hartog's optimum with a dashpot.
    DenHartog,
}

impl Tuning {
    pub fn name(self) -> &'static str {
        match self {
            Tuning::Paper => "paper",
            Tuning::DenHartog => "den-hartog",
        }
    }

    pub fn parse(s: &str) -> Option<Tuning> {
        match s {
            "paper" => Some(Tuning::Paper),
            "den-hartog" => Some(Tuning::DenHartog),
            _ => None,
        }
    }
}

/// Where and for what a damper is wanted.
#[derive(Clone, Debug, PartialEq)]
pub struct DamperRequest {
    /// The body it is mounted on.
    pub body: usize,
    /// Mounting point, global (m).
    pub at: [f64; 2],
    /// Direction it acts along, from global x (degrees).
    pub direction_deg: f64,
    pub target: Target,
    /// Damper mass over the effective modal mass (the paper's rule of thumb: 0.04–0.05).
    pub mass_ratio: f64,
}

/// The default mass ratio μ.
pub const DEFAULT_MASS_RATIO: f64 = 0.05;

/// Modes whose frequencies differ from the target's by at most this fraction are one
/// (nearly) repeated eigenspace: far above the rounding of the eigensolver, which leaves any
/// basis of a repeated frequency's eigenspace, and far inside the band a damper acts on (Den
/// Hartog's two peaks lie about ±sqrt(μ/2) apart, ±5 % even at μ = 0.005).
pub const REPEATED_TOLERANCE: f64 = 1e-3;

/// A designed damper and the quantities it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct DamperDesign {
    pub tuning: Tuning,
    /// The target mode, numbered from 1.
    pub mode: usize,
    pub mode_frequency_hz: f64,
    /// The frequency the damper is tuned against (Hz): the excitation frequency for the
    /// paper's rule, the mode's natural frequency for Den Hartog.
    pub target_frequency_hz: f64,
    /// `sqrt(Σ_k (nᵀ T_j(P) φ_k,j)²)` over the target's eigenspace: how far the mounting point
    /// moves along n per unit modal amplitude (kg^-½); `|nᵀ T_j(P) φ_i,j|` for a single mode.
    pub participation: f64,
    /// The modes (numbered from 1, ascending) of the target's eigenspace, whose participations
    /// are summed: the target alone, or with the modes of a (nearly) repeated frequency.
    pub repeated_modes: Vec<usize>,
    /// Effective modal mass at the point and direction (kg).
    pub modal_mass: f64,
    pub mass_ratio: f64,
    /// Damper mass (kg).
    pub mass: f64,
    /// Damper spring stiffness (N/m).
    pub stiffness: f64,
    /// The damper's dashpot as added to the model (N·s/m): 0 for the paper's rule, for Den
    /// Hartog `max(c_opt − β k_d, 0)`, his optimum less what the model's Rayleigh β already puts
    /// across the spring.
    pub damping: f64,
    /// The damping across the damper's spring the tuning asks for (N·s/m): Den Hartog's
    /// `c_opt = 2 ζ m_d ω_i`, 0 for the paper's rule.
    pub optimal_damping: f64,
    /// What the model's Rayleigh damping adds to the damper.
    pub rayleigh: RayleighOnDamper,
    /// The damper's own frequency `sqrt(k/m) / 2π` (Hz).
    pub tuned_frequency_hz: f64,
    /// Den Hartog's ζ, taken against the main mode's ω as Den Hartog does.
    pub zeta: Option<f64>,
}

/// The model's Rayleigh damping `C = αM + βK` on an added damper of mass m_d and spring k_d.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayleighOnDamper {
    /// `β k_d` (N·s/m): a dashpot in parallel with the damper's spring.
    pub across_spring: f64,
    /// `α m_d` (N·s/m): a dashpot from the damper mass to ground, on its absolute velocity.
    pub to_ground: f64,
    /// The damping ratio these give the damper on a still mount,
    /// `(α m_d + β k_d) / (2 sqrt(k_d m_d)) = α/(2ω_d) + βω_d/2`.
    pub zeta: f64,
}

impl DamperDesign {
    /// Whether the model's Rayleigh β alone puts more damping across the damper's spring than
    /// Den Hartog's optimum (then no dashpot is added, and the damper is overdamped for his
    /// design).
    pub fn rayleigh_exceeds_optimum(&self) -> bool {
        self.tuning == Tuning::DenHartog && self.rayleigh.across_spring > self.optimal_damping
    }
}

/// Den Hartog's optimal damping ratio (against the main system's frequency) for mass ratio μ.
pub fn den_hartog_zeta(mu: f64) -> f64 {
    (3.0 * mu / (8.0 * (1.0 + mu).powi(3))).sqrt()
}

/// Designs a damper for `request` with `tuning`.
pub fn design_damper(
    model: &Model,
    asm: &Assembly,
    modes: &Modes,
    request: &DamperRequest,
    tuning: Tuning,
) -> Result<DamperDesign, SolveError> {
    let mu = request.mass_ratio;
    if !(mu.is_finite() && mu > 0.0 && mu <= 1.0) {
        return Err(SolveError::DamperDesign(format!(
            "the mass ratio must be in (0, 1], got {mu}"
        )));
    }
    if !request.direction_deg.is_finite() {
        return Err(SolveError::DamperDesign(
            "the damper's direction must be a finite angle".to_owned(),
        ));
    }
    if !request
        .at
        .iter()
        .all(|c| c.is_finite() && c.abs() <= MAX_COORDINATE)
    {
        return Err(SolveError::DamperDesign(format!(
            "the mounting point ({}, {}) must have coordinates within ±{MAX_COORDINATE:e} m, as every point of a model",
            request.at[0], request.at[1]
        )));
    }
    let Some(body) = model.bodies.get(request.body) else {
        return Err(SolveError::Request(format!(
            "body number {} does not exist",
            request.body
        )));
    };
    let elastic: Vec<usize> = (0..modes.len()).filter(|&i| !modes.rigid[i]).collect();
    let psi = request.direction_deg.to_radians();
    let (sin, cos) = crate::model::sin_cos(psi);
    let n = [cos, sin];
    let map = asm.dofs.point_map(&model.bodies, request.body, request.at);
    let total_mass: f64 = model.bodies.iter().map(|b| b.mass).sum();
    // How far the point moves along n in mode k (mass-normalised), and whether that is a
    // motion a damper there can act on (an effective mass below a million machines).
    let along = |k: usize| -> f64 {
        let phi = modes.shape(k);
        map.iter()
            .map(|&(dof, t)| (n[0] * t[0] + n[1] * t[1]) * phi[dof])
            .sum()
    };
    let acts_on = |modal_mass: f64| modal_mass.is_finite() && modal_mass <= 1e6 * total_mass;
    let moves = |k: usize| acts_on(1.0 / along(k).powi(2));
    let (mode, target_hz) = match request.target {
        Target::Mode(number) => {
            if number == 0 || number > modes.len() {
                return Err(SolveError::DamperDesign(format!(
                    "mode {number} does not exist: the model has modes 1 to {}",
                    modes.len()
                )));
            }
            if modes.rigid[number - 1] {
                return Err(SolveError::DamperDesign(format!(
                    "mode {number} is a rigid-body mode (0 Hz): a damper is tuned to a vibration, not a free motion"
                )));
            }
            (number - 1, modes.frequency_hz(number - 1))
        }
        Target::FrequencyHz(f) => {
            if !(f.is_finite() && f > 0.0) {
                return Err(SolveError::DamperDesign(format!(
                    "the target frequency must be > 0 Hz, got {f}"
                )));
            }
            // The damper's mass comes from the mode nearest the speed among those that move
            // the point along the damper's direction (at 8.5 Hz on the paper's block, mode 3
            // is nearest but rocks about the centre, which a vertical damper there does not
            // feel: the vertical mode 2 is the one it acts on); with none, the nearest, which
            // is then refused with the reason.
            let by_distance = |&a: &usize, &b: &usize| {
                (modes.frequency_hz(a) - f)
                    .abs()
                    .total_cmp(&(modes.frequency_hz(b) - f).abs())
            };
            let nearest = elastic
                .iter()
                .copied()
                .filter(|&k| moves(k))
                .min_by(by_distance)
                .or_else(|| elastic.iter().copied().min_by(by_distance))
                .ok_or_else(|| {
                    SolveError::DamperDesign(
                        "the model has no vibration mode (every mode is rigid)".to_owned(),
                    )
                })?;
            (nearest, f)
        }
    };
    let omega_i = modes.omega[mode];
    let repeated: Vec<usize> = elastic
        .iter()
        .copied()
        .filter(|&k| (modes.omega[k] - omega_i).abs() <= REPEATED_TOLERANCE * omega_i)
        .collect();
    let sum_of_squares: f64 = repeated.iter().map(|&k| along(k).powi(2)).sum();
    let participation = sum_of_squares.sqrt();
    let modal_mass = 1.0 / sum_of_squares;
    if !acts_on(modal_mass) {
        return Err(SolveError::DamperDesign(format!(
            "mode {} ({:.4} Hz) does not move body \"{}\" at ({}, {}) along {}°: a damper there cannot act on it; choose another point or direction",
            mode + 1,
            modes.frequency_hz(mode),
            body.id,
            request.at[0],
            request.at[1],
            request.direction_deg
        )));
    }
    if modal_mass <= 0.0 {
        return Err(SolveError::DamperDesign(format!(
            "the effective modal mass at ({}, {}) along {}° comes out as {modal_mass} kg: no damper can be sized there",
            request.at[0], request.at[1], request.direction_deg
        )));
    }
    let mass = mu * modal_mass;
    let (target_frequency_hz, omega_d, optimal_damping, zeta) = match tuning {
        Tuning::Paper => (target_hz, target_hz * TAU, 0.0, None),
        Tuning::DenHartog => {
            let zeta = den_hartog_zeta(mu);
            (
                modes.frequency_hz(mode),
                omega_i / (1.0 + mu),
                2.0 * zeta * mass * omega_i,
                Some(zeta),
            )
        }
    };
    let stiffness = mass * omega_d * omega_d;
    let rayleigh = RayleighOnDamper {
        across_spring: asm.beta * stiffness,
        to_ground: asm.alpha * mass,
        zeta: asm.alpha / (2.0 * omega_d) + asm.beta * omega_d / 2.0,
    };
    let damping = (optimal_damping - rayleigh.across_spring).max(0.0);
    // The damper must fit the model format, or `add_damper` would write an invalid file.
    let limits = [
        ("mass", mass, "kg", MIN_MASS),
        ("spring stiffness", stiffness, "N/m", 0.0),
        ("dashpot", damping, "N·s/m", 0.0),
    ];
    for (what, value, unit, low) in limits {
        if !(value.is_finite() && value >= low && value <= MAX_VALUE) {
            return Err(SolveError::DamperDesign(format!(
                "the damper would need a {what} of {value:.4e} {unit} (effective modal mass {modal_mass:.4e} kg at that point), outside the {low:e} to {MAX_VALUE:e} {unit} a model accepts; choose another point or mass ratio"
            )));
        }
    }
    Ok(DamperDesign {
        tuning,
        mode: mode + 1,
        mode_frequency_hz: modes.frequency_hz(mode),
        target_frequency_hz,
        participation,
        repeated_modes: repeated.iter().map(|k| k + 1).collect(),
        modal_mass,
        mass_ratio: mu,
        mass,
        stiffness,
        damping,
        optimal_damping,
        rayleigh,
        tuned_frequency_hz: omega_d / TAU,
        zeta,
    })
}

/// A fresh id: `base`, else `base-2`, `base-3`…, not among `taken`.
fn fresh_id<'a>(base: &str, taken: impl Iterator<Item = &'a str> + Clone) -> String {
    let free = |id: &str| !taken.clone().any(|t| t == id);
    if free(base) {
        return base.to_owned();
    }
    (2..)
        .map(|k| format!("{base}-{k}"))
        .find(|id| free(id))
        .expect("unbounded search")
}

/// The model file with the designed damper added: a body guided along the damper's direction,
/// a coil spring from the mounting point to it, a coil dashpot when the design has damping,
/// and an output on the damper mass. Returns the new file and the damper body's id.
pub fn add_damper(
    file: &ModelFile,
    model: &Model,
    request: &DamperRequest,
    design: &DamperDesign,
) -> (ModelFile, String) {
    let host = &model.bodies[request.body];
    let psi = request.direction_deg.to_radians();
    let (sin, cos) = crate::model::sin_cos(psi);
    let n = [cos, sin];
    // Size the damper body's drawing after its host, and hang it one size beyond the mount.
    let host_size = match file.bodies.get(request.body).and_then(|b| b.shape) {
        Some(Shape::Rect([w, h])) => w.max(h),
        Some(Shape::Circle(r)) => 2.0 * r,
        None => 0.25,
    };
    let side = 0.2 * host_size;
    let offset = 1.25 * side;
    let beside = |sign: f64| {
        [
            request.at[0] + sign * offset * n[0],
            request.at[1] + sign * offset * n[1],
        ]
        .map(|c| (c * 1e9).round() / 1e9)
    };
    // Beyond the mount along n, unless that leaves the coordinate range (a mount at its edge).
    let centre = match beside(1.0) {
        c if c.iter().all(|v| v.abs() <= MAX_COORDINATE) => c,
        _ => beside(-1.0),
    };

    // A guide along n: plain x or y when n is a global axis, else x turned by ψ.
    let degrees = request.direction_deg.rem_euclid(180.0);
    let (guide, guide_angle_deg) = if degrees == 0.0 {
        (Axis::X, None)
    } else if degrees == 90.0 {
        (Axis::Y, None)
    } else {
        (Axis::X, Some(request.direction_deg))
    };

    let mut out = file.clone();
    let id = fresh_id("damper", file.bodies.iter().map(|b| b.id.as_str()));
    out.bodies.push(BodyFile {
        id: id.clone(),
        mass: design.mass,
        inertia: None,
        position: centre,
        shape: Some(Shape::Rect([side, 0.8 * side])),
        guide: Some(vec![guide]),
        guide_angle_deg,
    });
    let spring_id = fresh_id(
        &format!("{id}-spring"),
        file.springs.iter().map(|s| s.id.as_str()),
    );
    out.springs.push(SpringFile {
        id: spring_id,
        kind: LinkKind::Coil,
        from: host.id.clone(),
        to: id.clone(),
        at: None,
        angle_deg: None,
        kx: None,
        ky: None,
        kr: None,
        from_at: Some(request.at),
        to_at: Some(centre),
        k: Some(design.stiffness),
    });
    if design.damping > 0.0 {
        let dash_id = fresh_id(
            &format!("{id}-dashpot"),
            file.dashpots.iter().map(|d| d.id.as_str()),
        );
        out.dashpots.push(DashpotFile {
            id: dash_id,
            kind: LinkKind::Coil,
            from: host.id.clone(),
            to: id.clone(),
            at: None,
            angle_deg: None,
            cx: None,
            cy: None,
            cr: None,
            from_at: Some(request.at),
            to_at: Some(centre),
            c: Some(design.damping),
        });
    }
    let axis = if n[0].abs() >= n[1].abs() {
        Axis::X
    } else {
        Axis::Y
    };
    let analysis = out.analysis.get_or_insert_with(Default::default);
    if analysis.outputs.is_empty() {
        // Before and after: the host's motion at the mount beside the damper mass's.
        analysis.outputs.push(OutputFile {
            body: host.id.clone(),
            at: Some(request.at),
            axis,
            label: None,
        });
    }
    analysis.outputs.push(OutputFile {
        body: id.clone(),
        at: None,
        axis,
        label: None,
    });
    (out, id)
}

//! The model: what a DamperLab file says ([`file`]), why it may be wrong ([`error`]), how an
//! older file is brought to the current format ([`migrate`]), and the checked form the solver
//! uses ([`check`]). Nothing here knows about the web or the solver.

pub mod check;
pub mod error;
pub mod file;
pub mod migrate;

pub use check::{Body, C64, End, GROUND, InertiaSource, Link, Load, LoadSpec, Model, Probe, Sweep};
pub use error::{Collection, Issue, Location, ModelError};
pub use file::{
    AnalysisFile, Axis, BodyFile, DashpotFile, HarmonicFile, LinkKind, LoadFile, LoadKind,
    ModelFile, OutputFile, RayleighFile, Shape, Spacing, Spin, SpringFile,
};

/// `(sin θ, cos θ)`, exact at whole quarter turns: `cos(π/2)` in doubles is 6.1e-17, which
/// gave a vertical coil a sideways stiffness of k·3.7e-33 and a coupling k·6.1e-17 to its
/// vertical motion — round-off that the glass-box views showed as entries of A and K and as a
/// "coupling 1" (round-off over round-off). An angle within a few rounding steps of a quarter
/// turn (90° through `to_radians`, `atan2` of an axis-aligned coil) is taken as that quarter
/// turn; any other angle is `f64::sin_cos`.
pub fn sin_cos(theta: f64) -> (f64, f64) {
    let quarters = theta / std::f64::consts::FRAC_PI_2;
    let whole = quarters.round();
    if (quarters - whole).abs() <= 4.0 * f64::EPSILON * whole.abs().max(1.0) {
        match whole.rem_euclid(4.0) as u8 {
            0 => return (0.0, 1.0),
            1 => return (1.0, 0.0),
            2 => return (0.0, -1.0),
            _ => return (-1.0, 0.0),
        }
    }
    theta.sin_cos()
}

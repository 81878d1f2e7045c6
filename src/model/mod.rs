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

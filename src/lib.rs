//! DamperLab: planar multi-body vibration and dynamic-damper design, for teaching.
//!
//! The crate is layered so that dependencies point inward:
//! - [`model`]: the model file format, its validation and the checked model (std, serde);
//! - [`solver`]: assembly of M, K = AᵀGA and C, modes, harmonic and periodic response, damper
//!   design (nalgebra);
//! - [`catalog`]: the built-in models, compiled in;
//! - `cli` (native only): the `damperlab` command line.

pub mod catalog;
pub mod doc;
pub mod draw;
pub mod model;
pub mod solver;

#[cfg(not(target_arch = "wasm32"))]
pub mod cli;

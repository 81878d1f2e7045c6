//! DamperLab: planar multi-body vibration and dynamic-damper design, for teaching.
//!
//! The crate is layered so that dependencies point inward:
//! - [`model`]: the model file format, its validation and the checked model (std, serde);
//! - [`sort`]: the one stable sort by a number that every module shares (one copy in the page);
//! - [`solver`]: assembly of M, K = AᵀGA and C, modes, harmonic and periodic response, damper
//!   design (nalgebra);
//! - [`catalog`]: the built-in models, compiled in;
//! - [`share`]: share links (the model and the view in a URL fragment) and their QR codes;
//! - [`export`]: the response as CSV and the matrices as NumPy, MATLAB and CSV text;
//! - [`doc`]: the page's document (with its undo history), view and editor state, changed only
//!   through actions by a pure reducer; the editor's edits and the fields' tables;
//! - [`draw`]: what the page draws and how the pointer edits it, as pure geometry (view
//!   transform, scene and handles, snapping, the pointer's state machine, chart data), plus
//!   canvas renderers on wasm32;
//! - `ui` (wasm32 only): the Yew components;
//! - `cli` (native only): the `damperlab` command line.
//!
//! Dependencies point inward: `ui → draw → solver → model`, `ui → doc → model`,
//! `ui → share → model`, `ui → export → solver`.

pub mod catalog;
pub mod doc;
pub mod draw;
pub mod export;
pub mod model;
pub mod share;
pub mod solver;
pub mod sort;
#[cfg(test)]
mod test_rng;

#[cfg(target_arch = "wasm32")]
pub mod ui;

#[cfg(not(target_arch = "wasm32"))]
pub mod cli;

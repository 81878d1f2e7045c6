//! What the page draws and how the pointer edits it. The geometry is pure and tested natively
//! and in Node: the view transform ([`view`]), the model scene with hit-testing and handles
//! ([`scene`]), snapping ([`snap`]), the pointer's state machine ([`interaction`]), animation
//! displacements ([`motion`]), chart data ([`chart_data`]), number formatting ([`format`]), the
//! method's steps as tables ([`method`]), what the glass-box views show beside them
//! ([`glass`]) and those views as HTML text ([`markup`]), a periodic load's harmonics and
//! response ([`periodic`]) and the sentences that say what to change ([`advice`]). The canvas
//! renderers ([`canvas`], [`chart`], [`periodic_chart`], [`runup_chart`], and the charts'
//! plotters backend [`plot_canvas`]) only exist on wasm32: they stroke what the geometry says,
//! with web_sys and plotters, and know nothing of Yew.

pub mod advice;
pub mod chart_data;
pub mod cursor;
pub mod design;
pub mod format;
pub mod glass;
pub mod interaction;
pub mod markup;
pub mod method;
pub mod motion;
pub mod periodic;
pub mod scene;
pub mod snap;
pub mod view;

#[cfg(target_arch = "wasm32")]
pub mod canvas;
#[cfg(target_arch = "wasm32")]
pub mod chart;
#[cfg(target_arch = "wasm32")]
pub mod periodic_chart;
#[cfg(target_arch = "wasm32")]
pub mod plot_canvas;
#[cfg(target_arch = "wasm32")]
pub mod runup_chart;

//! What the page draws. The geometry is pure and tested natively and in Node: the view
//! transform ([`view`]), the model scene with hit-testing ([`scene`]), animation displacements
//! ([`motion`]), chart data ([`chart_data`]) and number formatting ([`format`]).

pub mod chart_data;
pub mod format;
pub mod motion;
pub mod scene;
pub mod view;

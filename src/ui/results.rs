//! Results derived from the document: the checked model, its analysis, the chart's response
//! and the forced response at the excitation frequency. Compared by their keys only, so
//! components re-render when the inputs change, never by comparing matrices.

use std::rc::Rc;

use crate::model::{Model, Probe};
use crate::solver::{Analysis, Response, Solution};

#[derive(Clone)]
pub struct Results {
    /// (revision, quantity, excitation frequency bits): what these results were computed for.
    pub key: (u64, crate::solver::Quantity, u64),
    pub model: Rc<Model>,
    /// The analysis, or why it could not be done.
    pub analysis: Rc<Result<Analysis, String>>,
    pub probes: Rc<Vec<Probe>>,
    /// The chart's response, one row per probe.
    pub response: Rc<Option<Response>>,
    /// Every DOF's response at the excitation frequency.
    pub forced: Rc<Option<Solution>>,
}

impl PartialEq for Results {
    fn eq(&self, other: &Self) -> bool {
        self.key == other.key
    }
}

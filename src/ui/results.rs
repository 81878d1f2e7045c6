//! Results derived from the document: the checked model, its analysis, the chart's response
//! and the forced response at the excitation frequency. Compared by their keys only, so
//! components re-render when the inputs change, never by comparing matrices.

use std::rc::Rc;

use crate::model::{Model, Probe};
use crate::solver::{Analysis, Response, Solution};

#[derive(Clone)]
pub struct Results {
    /// (revision, quantity, excitation frequency bits, exact damping ready): what these results
    /// were computed for.
    pub key: (u64, crate::solver::Quantity, u64, bool),
    pub model: Rc<Model>,
    /// The analysis, or why it could not be done.
    pub analysis: Rc<Result<Analysis, String>>,
    pub probes: Rc<Vec<Probe>>,
    /// The chart's response, one row per probe.
    pub response: Rc<Option<Response>>,
    /// Every DOF's response at the excitation frequency.
    pub forced: Rc<Option<Solution>>,
    /// With dashpots: each mode's exact damping, once computed for this revision.
    pub exact_damping: Option<Rc<Vec<crate::solver::ModeDamping>>>,
}

impl Results {
    /// Each mode's damping if it is known exactly (always with Rayleigh damping), else `None`
    /// while the state-space eigenvalues are being computed.
    pub fn damping(&self) -> Option<&[crate::solver::ModeDamping]> {
        let modes = &self.analysis.as_ref().as_ref().ok()?.modes;
        if modes.damping_is_exact() {
            Some(&modes.damping)
        } else {
            self.exact_damping.as_deref().map(|d| d.as_slice())
        }
    }
}

impl PartialEq for Results {
    fn eq(&self, other: &Self) -> bool {
        self.key == other.key
    }
}

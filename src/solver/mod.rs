//! The physics: assembly of M, K and C, modes, energy per mode, harmonic and periodic
//! response, damper design and what a damper does, and the run-up in time. Depends on the checked [`crate::model::Model`] and nalgebra
//! only.
//!
//! Typical use:
//! ```
//! use damperlab::{catalog, solver};
//! let (_, model) = catalog::load("sdof").unwrap();
//! let analysis = solver::Analysis::new(&model).unwrap();
//! assert_eq!(analysis.modes.len(), 1);
//! ```

pub mod assemble;
#[cfg(not(target_arch = "wasm32"))]
mod avx;
pub mod band;
pub mod damper;
pub mod effect;
pub mod energy;
pub mod error;
pub mod harmonic;
pub mod hqr;
pub mod lowrank;
pub mod modes;
pub mod periodic;
pub mod runup;
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
pub mod simd;
pub mod statespace;
pub mod sweep;
pub mod symeig;
pub mod transfer;

pub use assemble::{Assembly, Dof, DofMap, Excitation};
pub use damper::{
    DamperDesign, DamperRequest, RayleighOnDamper, Target, Tuning, add_damper, design_damper,
};
pub use effect::{Band, Comparison, Edge, Effect, mistune};
pub use energy::{
    Energy, ModeEnergy, Sensitivity, SpringEnergy, Uncoupled, mode_energy, mode_springs, uncoupled,
};
pub use error::SolveError;
pub use harmonic::{Harmonic, Method, Quantity, Response, Solution};
pub use modes::{ModeDamping, Modes};
pub use periodic::{PeriodicResponse, periodic_response};
pub use runup::{OutputHistory, RunUp, RunUpPlan, RunUpRequest, RunUpResult, run_up};
pub use statespace::{DampedPoles, Pole};
pub use sweep::{base_grid, sweep_frequencies};

use crate::model::Model;

/// A model's assembled matrices and modes: everything that depends on the model alone.
#[derive(Clone, Debug)]
pub struct Analysis {
    pub assembly: Assembly,
    pub modes: Modes,
    /// The damped poles of the dashpot-coupled modes (state-space eigenvalues), once computed;
    /// empty with proportional damping. [`Analysis::new`] computes them,
    /// [`Analysis::for_response`] leaves them to [`Analysis::complete`].
    pub poles: Option<DampedPoles>,
}

impl Analysis {
    /// The assembly, the modes and the damped poles, with the exact damping of every mode.
    pub fn new(model: &Model) -> Result<Analysis, SolveError> {
        let mut analysis = Analysis::for_response(model)?;
        analysis.complete()?;
        Ok(analysis)
    }

    /// Everything the harmonic response at given frequencies needs, with each mode's damping
    /// estimated (exact with Rayleigh damping). With dashpots, the state-space eigenvalues —
    /// the costly part, which the response itself does not use, but a refined sweep and the
    /// exact damping do — follow with [`Analysis::complete`].
    pub fn for_response(model: &Model) -> Result<Analysis, SolveError> {
        let assembly = Assembly::new(model);
        let modes = Modes::undamped(&assembly)?;
        let poles = assembly.is_proportional().then(DampedPoles::default);
        Ok(Analysis {
            assembly,
            modes,
            poles,
        })
    }

    /// Computes the damped poles if they are missing, and with them each mode's exact damping.
    pub fn complete(&mut self) -> Result<&DampedPoles, SolveError> {
        if self.poles.is_none() {
            self.poles = Some(statespace::damped_poles(&self.assembly, &self.modes)?);
        }
        let poles = self.poles.as_ref().expect("just computed");
        self.modes.complete_damping_with(poles);
        Ok(poles)
    }

    /// The response of every DOF (rows of the identity) or of the given output rows to the
    /// model's harmonic loads over the model's sweep, refined around the resonances (the
    /// damped poles when they are known, see [`sweep_frequencies`]).
    pub fn sweep(
        &self,
        model: &Model,
        rows: Option<&nalgebra::DMatrix<f64>>,
        quantity: Quantity,
        method: Method,
    ) -> Response {
        let frequencies = sweep_frequencies(&model.sweep, &self.modes, self.poles.as_ref());
        self.response_at(model, rows, &frequencies, quantity, method)
    }

    /// The response at the given frequencies (Hz), without refinement.
    pub fn response_at(
        &self,
        model: &Model,
        rows: Option<&nalgebra::DMatrix<f64>>,
        frequencies_hz: &[f64],
        quantity: Quantity,
        method: Method,
    ) -> Response {
        let excitation = self.assembly.harmonic_forces(model);
        let solver = Harmonic::new(&self.assembly, &self.modes, method);
        solver.sweep(&excitation, rows, frequencies_hz, quantity)
    }
}

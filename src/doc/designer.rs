//! The dynamic-damper designer's settings, and the baseline the chart compares with. Settings
//! only: the design itself (the effective modal mass, the damper's mass, spring and dashpot)
//! is derived from them and the analysis by the page, never stored, so it cannot go stale.

use std::rc::Rc;

use crate::model::ModelFile;

/// What the damper is to cure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DesignTarget {
    /// A mode, numbered from 1 as the table numbers it; 0 until one is chosen: then the mode
    /// that moves the mounting point most.
    Mode(usize),
    /// The excitation frequency of the chart's cursor.
    Cursor,
    /// A motor speed (Hz), typed in Hz or rpm.
    Speed(f64),
}

/// The designer's settings.
#[derive(Clone, Debug, PartialEq)]
pub struct Designer {
    pub open: bool,
    /// The body the damper is mounted on, by id (ids survive edits that reorder bodies).
    pub host: Option<String>,
    /// The mounting point (m); the host's centre when `None`.
    pub at: Option<[f64; 2]>,
    /// The direction the damper acts along, from global x (degrees).
    pub direction_deg: f64,
    pub target: DesignTarget,
    /// Damper mass over the effective modal mass, 0.01 to 0.25.
    pub mass_ratio: f64,
    /// Den Hartog's optimum (a damped damper) rather than the paper's rule (undamped).
    pub den_hartog: bool,
    /// The damper's spring as designed times this factor (0.8 to 1.2): a mistuned damper.
    pub mistune: f64,
    /// The chart output whose reduction and band are reported, by index in the chart's list.
    pub output: Option<usize>,
}

/// The paper's rule of thumb for the mass ratio: 4–5 %.
pub const DEFAULT_MASS_RATIO: f64 = 0.05;
pub const MASS_RATIO_RANGE: (f64, f64) = (0.01, 0.25);
pub const MISTUNE_RANGE: (f64, f64) = (0.8, 1.2);

impl Default for Designer {
    fn default() -> Self {
        Designer {
            open: false,
            host: None,
            at: None,
            direction_deg: 90.0,
            target: DesignTarget::Mode(0),
            mass_ratio: DEFAULT_MASS_RATIO,
            den_hartog: false,
            mistune: 1.0,
            output: None,
        }
    }
}

impl Designer {
    /// The settings brought into their ranges (a typed or dragged value may be anything).
    pub fn clamped(mut self) -> Designer {
        let finite = |v: f64, fallback: f64| if v.is_finite() { v } else { fallback };
        self.mass_ratio = finite(self.mass_ratio, DEFAULT_MASS_RATIO)
            .clamp(MASS_RATIO_RANGE.0, MASS_RATIO_RANGE.1);
        self.mistune = finite(self.mistune, 1.0).clamp(MISTUNE_RANGE.0, MISTUNE_RANGE.1);
        self.direction_deg = finite(self.direction_deg, 90.0);
        if let DesignTarget::Speed(f) = self.target
            && !(f.is_finite() && f > 0.0)
        {
            self.target = DesignTarget::Cursor;
        }
        if let Some(p) = self.at
            && !p.iter().all(|c| c.is_finite())
        {
            self.at = None;
        }
        self
    }
}

/// A model the chart draws under the current one: the model before the last damper was added,
/// or a snapshot the student pinned.
#[derive(Clone, Debug, PartialEq)]
pub struct Baseline {
    pub file: Rc<ModelFile>,
    /// "before the damper", "pinned at 10:42" — how the legend names it.
    pub label: String,
}

//! The editor's tools: what a press on the model view does, the key that chooses each, the
//! words the hint line says, and the options a tool takes (a new body's outline and mass, an
//! output's axis, a guide's motions).

use crate::model::Axis;

use super::edit::{MassFrom, PLATE_THICKNESS_M, STEEL_DENSITY};

/// A tool of the model view's toolbar.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Tool {
    /// Select and drag (the default).
    Select,
    Body,
    Bushing,
    Coil,
    Dashpot,
    Force,
    Unbalance,
    Output,
    Guide,
    Delete,
    /// The damper designer's point picker (not on the toolbar: the designer's "pick" button).
    DamperPoint,
}

impl Tool {
    pub const ALL: [Tool; 10] = [
        Tool::Select,
        Tool::Body,
        Tool::Bushing,
        Tool::Coil,
        Tool::Dashpot,
        Tool::Force,
        Tool::Unbalance,
        Tool::Output,
        Tool::Guide,
        Tool::Delete,
    ];

    /// The name in the page's test contract (`data-tool`).
    pub fn name(self) -> &'static str {
        match self {
            Tool::Select => "select",
            Tool::Body => "body",
            Tool::Bushing => "bushing",
            Tool::Coil => "coil",
            Tool::Dashpot => "dashpot",
            Tool::Force => "force",
            Tool::Unbalance => "unbalance",
            Tool::Output => "output",
            Tool::Guide => "guide",
            Tool::Delete => "delete",
            Tool::DamperPoint => "damper-point",
        }
    }

    /// The key that chooses the tool (lower case, without modifiers).
    pub fn key(self) -> char {
        match self {
            Tool::Select => 'v',
            Tool::Body => 'b',
            Tool::Bushing => 'j',
            Tool::Coil => 'k',
            Tool::Dashpot => 'd',
            Tool::Force => 'f',
            Tool::Unbalance => 'u',
            Tool::Output => 'o',
            Tool::Guide => 'g',
            Tool::Delete => 'x',
            Tool::DamperPoint => '\0',
        }
    }

    pub fn from_key(key: &str) -> Option<Tool> {
        let mut chars = key.chars();
        let c = chars.next()?.to_ascii_lowercase();
        if chars.next().is_some() {
            return None;
        }
        Tool::ALL.into_iter().find(|t| t.key() == c)
    }

    /// The toolbar's label.
    pub fn label(self) -> &'static str {
        match self {
            Tool::Select => "Select",
            Tool::Body => "Body",
            Tool::Bushing => "Bushing",
            Tool::Coil => "Coil spring",
            Tool::Dashpot => "Dashpot",
            Tool::Force => "Force",
            Tool::Unbalance => "Unbalance",
            Tool::Output => "Output",
            Tool::Guide => "Guide",
            Tool::Delete => "Delete",
            Tool::DamperPoint => "Damper point",
        }
    }

    /// What a press does with this tool, for the hint line.
    pub fn hint(self) -> &'static str {
        match self {
            Tool::Select => {
                "Drag a part to move it (with a finger: tap it first), a handle to reshape it, empty space to pan; wheel or pinch to zoom; Shift turns snapping off."
            }
            Tool::Body => {
                "Drag out the body's outline; its mass comes from the plate's density and thickness (or the typed mass)."
            }
            Tool::Bushing => {
                "Click a point of a body: a bushing joins it to the body under it, or to ground."
            }
            Tool::Coil => {
                "Press on one point and release on another: a coil spring between them (ground where there is no body)."
            }
            Tool::Dashpot => {
                "Press on one point and release on another: a dashpot between them (ground where there is no body)."
            }
            Tool::Force => "Click a point of a body: a harmonic force of 10 N acts there.",
            Tool::Unbalance => {
                "Click a point of a body: a pair of counter-rotating unbalanced masses, the device's motors."
            }
            Tool::Output => {
                "Click a point of a body: the chart shows its motion along the chosen axis."
            }
            Tool::Guide => {
                "Click a body to let it move only as ticked below (a frictionless guide), turned by the angle."
            }
            Tool::Delete => {
                "Click a part to delete it (a body takes what is attached to it along)."
            }
            Tool::DamperPoint => {
                "Click the point of a body where the dynamic damper goes (Esc keeps the one chosen)."
            }
        }
    }
}

/// A new body's outline.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BodyShape {
    Rect,
    Circle,
}

/// The options of the tools.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ToolOptions {
    pub body_shape: BodyShape,
    pub mass: MassFrom,
    pub output_axis: Axis,
    /// The guide tool's free motions (x, y, rz) and angle (degrees).
    pub guide_free: [bool; 3],
    pub guide_angle_deg: f64,
}

impl Default for ToolOptions {
    fn default() -> Self {
        ToolOptions {
            body_shape: BodyShape::Rect,
            mass: MassFrom::Plate {
                density: STEEL_DENSITY,
                thickness: PLATE_THICKNESS_M,
            },
            output_axis: Axis::Y,
            guide_free: [false, true, false],
            guide_angle_deg: 0.0,
        }
    }
}

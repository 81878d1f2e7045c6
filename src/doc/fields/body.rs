//! The fields of a body: mass and inertia (derived from the outline unless typed), centre,
//! outline, and the guide that limits its motions.

use super::{Access, Ctx, Field, always, never};
use crate::model::{Axis, BodyFile, Shape};

fn can_rotate(b: &BodyFile) -> bool {
    b.guide.as_ref().is_none_or(|g| g.contains(&Axis::Rz))
}

fn free(b: &BodyFile, axis: Axis) -> bool {
    b.guide.as_ref().is_none_or(|g| g.contains(&axis))
}

fn set_free(b: &mut BodyFile, axis: Axis, on: bool) {
    let axes: Vec<Axis> = Axis::ALL
        .into_iter()
        .filter(|a| if *a == axis { on } else { free(b, *a) })
        .collect();
    // All three free and no turned frame: no guide at all.
    if axes.len() == 3 && b.guide_angle_deg.is_none_or(|a| a == 0.0) {
        b.guide = None;
        b.guide_angle_deg = None;
    } else {
        b.guide = Some(axes);
    }
}

fn shape_kind(b: &BodyFile) -> String {
    match b.shape {
        Some(Shape::Rect(_)) => "rect",
        Some(Shape::Circle(_)) => "circle",
        None => "none",
    }
    .to_owned()
}

fn set_shape_kind(b: &mut BodyFile, kind: &str, _: &Ctx) -> Result<(), String> {
    // A point given an outline again: the outline of its typed inertia (a square of side
    // √(6J/m), a disc of radius √(2J/m)), not a fixed size the student then has to find;
    // kept between 5 mm and 5 m (a 1 g sensor typed with 10 kg·m² would be a 245 m square),
    // and without an inertia (a body guided not to turn) the 0.1 m square or 0.05 m disc.
    let of_inertia = |k: f64, plain: f64| {
        let size = b.inertia.map(|j| (k * j / b.mass).sqrt());
        size.filter(|s| s.is_finite() && *s > 0.0)
            .map_or(plain, |s| s.clamp(0.005, 5.0))
    };
    let (side, radius) = match b.shape {
        Some(Shape::Rect([w, h])) => (w.max(h), 0.5 * w.max(h)),
        Some(Shape::Circle(r)) => (2.0 * r, r),
        None => (of_inertia(6.0, 0.1), of_inertia(2.0, 0.05)),
    };
    b.shape = match kind {
        "rect" => Some(match b.shape {
            Some(s @ Shape::Rect(_)) => s,
            _ => Shape::Rect([side, side]),
        }),
        "circle" => Some(match b.shape {
            Some(s @ Shape::Circle(_)) => s,
            _ => Shape::Circle(radius),
        }),
        _ => None,
    };
    Ok(())
}

fn is_rect(b: &BodyFile) -> bool {
    matches!(b.shape, Some(Shape::Rect(_)))
}

/// Whether the body's guide is turned, so that its axes are x', y' (the model's reading of
/// the angle: no guide, no turn).
fn turned(b: &BodyFile) -> bool {
    b.guide.is_some() && b.guide_angle_deg.is_some_and(|a| a != 0.0)
}

fn square(b: &BodyFile) -> bool {
    !turned(b)
}

fn is_circle(b: &BodyFile) -> bool {
    matches!(b.shape, Some(Shape::Circle(_)))
}

fn rect_side(b: &BodyFile, k: usize) -> f64 {
    match b.shape {
        Some(Shape::Rect(s)) => s[k],
        _ => 0.0,
    }
}

fn set_rect_side(b: &mut BodyFile, k: usize, v: f64) {
    if let Some(Shape::Rect(s)) = &mut b.shape {
        s[k] = v;
    }
}

/// The field of one of a body's free motions: whether it moves along (or about) `axis`.
macro_rules! free_flag {
    ($key:literal, $label:literal, $applies:expr, $axis:expr) => {
        Field {
            key: $key,
            label: $label,
            unit: "",
            applies: $applies,
            derived: never,
            access: Access::Flag {
                get: |b| free(b, $axis),
                set: |b, on, _| set_free(b, $axis, on),
            },
        }
    };
}

pub(crate) const FIELDS: &[Field<BodyFile>] = &[
    Field {
        key: "mass",
        label: "mass",
        unit: "kg",
        applies: always,
        derived: never,
        access: Access::Number {
            get: |b, _| b.mass,
            set: |b, v, _| b.mass = v,
        },
    },
    Field {
        key: "inertia",
        label: "inertia J",
        unit: "kg·m²",
        applies: can_rotate,
        derived: |b| b.inertia.is_none(),
        access: Access::Number {
            get: |b, ctx| {
                b.inertia.unwrap_or_else(|| {
                    ctx.model
                        .bodies
                        .get(ctx.index)
                        .map(|m| m.inertia)
                        .unwrap_or(0.0)
                })
            },
            set: |b, v, _| b.inertia = Some(v),
        },
    },
    Field {
        key: "inertia_from_shape",
        label: "inertia from the outline",
        unit: "",
        applies: |b| can_rotate(b) && b.shape.is_some(),
        derived: never,
        access: Access::Flag {
            get: |b| b.inertia.is_none(),
            set: |b, on, ctx| {
                b.inertia = if on {
                    None
                } else {
                    Some(
                        ctx.model
                            .bodies
                            .get(ctx.index)
                            .map(|m| m.inertia)
                            .unwrap_or(0.0),
                    )
                }
            },
        },
    },
    Field {
        key: "position.x",
        label: "centre x",
        unit: "m",
        applies: always,
        derived: never,
        access: Access::Number {
            get: |b, _| b.position[0],
            set: |b, v, _| b.position[0] = v,
        },
    },
    Field {
        key: "position.y",
        label: "centre y",
        unit: "m",
        applies: always,
        derived: never,
        access: Access::Number {
            get: |b, _| b.position[1],
            set: |b, v, _| b.position[1] = v,
        },
    },
    Field {
        key: "shape",
        label: "outline",
        unit: "",
        applies: always,
        derived: never,
        access: Access::Choice {
            options: |_| {
                [
                    ("rect", "rectangle"),
                    ("circle", "circle"),
                    ("none", "none (a point)"),
                ]
                .map(|(v, l)| (v.to_owned(), l.to_owned()))
                .to_vec()
            },
            get: shape_kind,
            set: set_shape_kind,
        },
    },
    Field {
        key: "shape.w",
        label: "width",
        unit: "m",
        applies: is_rect,
        derived: never,
        access: Access::Number {
            get: |b, _| rect_side(b, 0),
            set: |b, v, _| set_rect_side(b, 0, v),
        },
    },
    Field {
        key: "shape.h",
        label: "height",
        unit: "m",
        applies: is_rect,
        derived: never,
        access: Access::Number {
            get: |b, _| rect_side(b, 1),
            set: |b, v, _| set_rect_side(b, 1, v),
        },
    },
    Field {
        key: "shape.r",
        label: "radius",
        unit: "m",
        applies: is_circle,
        derived: never,
        access: Access::Number {
            get: |b, _| match b.shape {
                Some(Shape::Circle(r)) => r,
                _ => 0.0,
            },
            set: |b, v, _| b.shape = Some(Shape::Circle(v)),
        },
    },
    // Along the guide's turned axes x', y' when it has an angle (the frequency table names
    // them so too): one entry each way, the same key, whichever applies.
    free_flag!("free.x", "moves along x", square, Axis::X),
    free_flag!("free.x", "moves along x'", turned, Axis::X),
    free_flag!("free.y", "moves along y", square, Axis::Y),
    free_flag!("free.y", "moves along y'", turned, Axis::Y),
    free_flag!("free.rz", "rotates", always, Axis::Rz),
    Field {
        key: "guide_angle_deg",
        label: "guide angle",
        unit: "°",
        applies: |b| b.guide.is_some(),
        derived: never,
        access: Access::Number {
            get: |b, _| b.guide_angle_deg.unwrap_or(0.0),
            set: |b, v, _| b.guide_angle_deg = Some(v),
        },
    },
];

//! The fields of springs and dashpots: kind (bushing or coil), ends, the bushing's point and
//! frame or the coil's two end points, and the values (stiffnesses or damping coefficients).
//! Springs and dashpots have the same table with their own value names, made by one macro.

use super::{Access, Ctx, Field, always, never, set_coordinate};
use crate::model::{DashpotFile, GROUND, LinkKind, SpringFile};

/// `ground` and every body's id, for a link end's choice.
fn ends(ctx: &Ctx) -> Vec<(String, String)> {
    std::iter::once((GROUND.to_owned(), "ground".to_owned()))
        .chain(
            ctx.file
                .bodies
                .iter()
                .map(|b| (b.id.clone(), format!("body “{}”", b.id))),
        )
        .collect()
}

fn spring_kinds(_: &Ctx) -> Vec<(String, String)> {
    vec![
        ("bushing".to_owned(), "bushing (at a point)".to_owned()),
        ("coil".to_owned(), "coil (between two points)".to_owned()),
    ]
}

/// A dashpot's kinds, in the words of dashpots: the format's `coil` is an axial dashpot (no
/// coil in it).
fn dashpot_kinds(_: &Ctx) -> Vec<(String, String)> {
    vec![
        ("bushing".to_owned(), "bushing (at a point)".to_owned()),
        ("coil".to_owned(), "axial (between two points)".to_owned()),
    ]
}

/// The length a bushing turned into a coil gets: half the largest body's size (10 cm when no
/// body has an outline).
fn coil_length(ctx: &Ctx) -> f64 {
    let largest = ctx
        .file
        .bodies
        .iter()
        .filter_map(|b| match b.shape? {
            crate::model::Shape::Rect([w, h]) => Some(w.max(h)),
            crate::model::Shape::Circle(r) => Some(2.0 * r),
        })
        .fold(0.0f64, f64::max);
    if largest > 0.0 { 0.5 * largest } else { 0.1 }
}

macro_rules! link_table {
    ($name:ident, $ty:ty, $what:literal, $kinds:ident, [$vx:ident, $vy:ident, $vr:ident, $axial:ident],
     [$ux:literal, $ur:literal]) => {
        pub(crate) const $name: &[Field<$ty>] = &[
            Field {
                key: "kind",
                label: "kind",
                unit: "",
                applies: always,
                derived: never,
                access: Access::Choice {
                    options: $kinds,
                    get: |l| l.kind.name().to_owned(),
                    set: |l, v, ctx| {
                        match (l.kind, v) {
                            (LinkKind::Bushing, "coil") => {
                                // Along the bushing's x axis, with its x value as the axial one.
                                let p = l.at.unwrap_or_default();
                                let a = l.angle_deg.unwrap_or(0.0).to_radians();
                                let length = coil_length(ctx);
                                let q = [p[0] + length * a.cos(), p[1] + length * a.sin()];
                                l.kind = LinkKind::Coil;
                                l.from_at = Some(p);
                                l.to_at = Some(q.map(super::super::edit::tidy));
                                l.$axial = Some(l.$vx.unwrap_or(0.0));
                                (l.at, l.angle_deg, l.$vx, l.$vy, l.$vr) =
                                    (None, None, None, None, None);
                            }
                            (LinkKind::Coil, "bushing") => {
                                // At the coil's `from` end, turned along it: the same in linear theory.
                                let p = l.from_at.unwrap_or_default();
                                let q = l.to_at.unwrap_or(p);
                                let angle = (q[1] - p[1]).atan2(q[0] - p[0]).to_degrees();
                                l.kind = LinkKind::Bushing;
                                l.at = Some(p);
                                l.angle_deg = Some((angle * 1e6).round() / 1e6);
                                l.$vx = Some(l.$axial.unwrap_or(0.0));
                                l.$vy = Some(0.0);
                                l.$vr = Some(0.0);
                                (l.from_at, l.to_at, l.$axial) = (None, None, None);
                            }
                            _ => {}
                        }
                        Ok(())
                    },
                },
            },
            Field {
                key: "from",
                label: "from",
                unit: "",
                applies: always,
                derived: never,
                access: Access::Choice {
                    options: ends,
                    get: |l| l.from.clone(),
                    set: |l, v, _| {
                        l.from = v.to_owned();
                        Ok(())
                    },
                },
            },
            Field {
                key: "to",
                label: "to",
                unit: "",
                applies: always,
                derived: never,
                access: Access::Choice {
                    options: ends,
                    get: |l| l.to.clone(),
                    set: |l, v, _| {
                        l.to = v.to_owned();
                        Ok(())
                    },
                },
            },
            Field {
                key: stringify!($vx),
                label: concat!($what, " ", stringify!($vx)),
                unit: $ux,
                applies: |l| l.kind == LinkKind::Bushing,
                derived: never,
                access: Access::Number {
                    get: |l, _| l.$vx.unwrap_or(0.0),
                    set: |l, v, _| l.$vx = Some(v),
                },
            },
            Field {
                key: stringify!($vy),
                label: concat!($what, " ", stringify!($vy)),
                unit: $ux,
                applies: |l| l.kind == LinkKind::Bushing,
                derived: never,
                access: Access::Number {
                    get: |l, _| l.$vy.unwrap_or(0.0),
                    set: |l, v, _| l.$vy = Some(v),
                },
            },
            Field {
                key: stringify!($vr),
                label: concat!("rotational ", stringify!($vr)),
                unit: $ur,
                applies: |l| l.kind == LinkKind::Bushing,
                derived: never,
                access: Access::Number {
                    get: |l, _| l.$vr.unwrap_or(0.0),
                    set: |l, v, _| l.$vr = Some(v),
                },
            },
            Field {
                key: "angle_deg",
                label: "frame angle",
                unit: "°",
                applies: |l| l.kind == LinkKind::Bushing,
                derived: never,
                access: Access::Number {
                    get: |l, _| l.angle_deg.unwrap_or(0.0),
                    set: |l, v, _| l.angle_deg = Some(v),
                },
            },
            Field {
                key: "at.x",
                label: "point x",
                unit: "m",
                applies: |l| l.kind == LinkKind::Bushing,
                derived: never,
                access: Access::Number {
                    get: |l, _| l.at.unwrap_or_default()[0],
                    set: |l, v, _| set_coordinate(&mut l.at, 0, v, [0.0, 0.0]),
                },
            },
            Field {
                key: "at.y",
                label: "point y",
                unit: "m",
                applies: |l| l.kind == LinkKind::Bushing,
                derived: never,
                access: Access::Number {
                    get: |l, _| l.at.unwrap_or_default()[1],
                    set: |l, v, _| set_coordinate(&mut l.at, 1, v, [0.0, 0.0]),
                },
            },
            Field {
                key: stringify!($axial),
                label: concat!($what, " ", stringify!($axial)),
                unit: $ux,
                applies: |l| l.kind == LinkKind::Coil,
                derived: never,
                access: Access::Number {
                    get: |l, _| l.$axial.unwrap_or(0.0),
                    set: |l, v, _| l.$axial = Some(v),
                },
            },
            Field {
                key: "from_at.x",
                label: "from end x",
                unit: "m",
                applies: |l| l.kind == LinkKind::Coil,
                derived: never,
                access: Access::Number {
                    get: |l, _| l.from_at.unwrap_or_default()[0],
                    set: |l, v, _| set_coordinate(&mut l.from_at, 0, v, [0.0, 0.0]),
                },
            },
            Field {
                key: "from_at.y",
                label: "from end y",
                unit: "m",
                applies: |l| l.kind == LinkKind::Coil,
                derived: never,
                access: Access::Number {
                    get: |l, _| l.from_at.unwrap_or_default()[1],
                    set: |l, v, _| set_coordinate(&mut l.from_at, 1, v, [0.0, 0.0]),
                },
            },
            Field {
                key: "to_at.x",
                label: "to end x",
                unit: "m",
                applies: |l| l.kind == LinkKind::Coil,
                derived: never,
                access: Access::Number {
                    get: |l, _| l.to_at.unwrap_or_default()[0],
                    set: |l, v, _| set_coordinate(&mut l.to_at, 0, v, [0.0, 0.0]),
                },
            },
            Field {
                key: "to_at.y",
                label: "to end y",
                unit: "m",
                applies: |l| l.kind == LinkKind::Coil,
                derived: never,
                access: Access::Number {
                    get: |l, _| l.to_at.unwrap_or_default()[1],
                    set: |l, v, _| set_coordinate(&mut l.to_at, 1, v, [0.0, 0.0]),
                },
            },
        ];
    };
}

link_table!(
    SPRING_FIELDS,
    SpringFile,
    "stiffness",
    spring_kinds,
    [kx, ky, kr, k],
    ["N/m", "N·m/rad"]
);
link_table!(
    DASHPOT_FIELDS,
    DashpotFile,
    "damping",
    dashpot_kinds,
    [cx, cy, cr, c],
    ["N·s/m", "N·m·s/rad"]
);

//! The handles of the selected part, in screen space: grips on a rectangle's corners and edges
//! (a circle's rim) to resize it, the points of bushings, coil ends, loads and outputs to move
//! them, and a turn handle on an arm along a bushing's frame or a body's guide.

use crate::doc::{Grip, Handle, PointEnd, Target};
use crate::model::{LinkKind, Model, ModelFile, Shape};

use super::Prim;
use crate::draw::view::ViewTransform;

/// Half the side of a handle's square (CSS px).
pub const HANDLE_PX: f64 = 5.0;
/// The length of a turn handle's arm (CSS px).
pub const TURN_ARM_PX: f64 = 34.0;

fn square(c: [f64; 2]) -> Prim {
    let r = HANDLE_PX;
    Prim::Polygon(vec![
        [c[0] - r, c[1] - r],
        [c[0] + r, c[1] - r],
        [c[0] + r, c[1] + r],
        [c[0] - r, c[1] + r],
    ])
}

/// How far past a body's outline a guide's turn handle sits (CSS px): farther than a finger's
/// reach ([`super::TOUCH_TOLERANCE`]) from the grip on the outline it points across.
const TURN_CLEAR_PX: f64 = 28.0;

fn turn(at: [f64; 2], angle: f64, arm: f64, view: &ViewTransform) -> Vec<Prim> {
    let p = view.to_screen(at);
    let end = [p[0] + arm * angle.cos(), p[1] - arm * angle.sin()];
    vec![
        Prim::Polyline(vec![p, end]),
        Prim::Circle {
            centre: end,
            radius: HANDLE_PX + 1.0,
        },
    ]
}

/// The handles of `target`, each with what draws it (the last primitive of a handle is its
/// grip, the one a pointer takes).
pub fn handles(
    file: &ModelFile,
    model: &Model,
    view: &ViewTransform,
    target: Target,
) -> Vec<(Handle, Prim)> {
    let mut out = Vec::new();
    match target {
        Target::Body(j) => {
            let Some(b) = file.bodies.get(j) else {
                return out;
            };
            let c = b.position;
            match b.shape {
                Some(Shape::Rect([w, h])) => {
                    for sx in [-1i8, 0, 1] {
                        for sy in [-1i8, 0, 1] {
                            if sx == 0 && sy == 0 {
                                continue;
                            }
                            let p = [
                                c[0] + 0.5 * f64::from(sx) * w,
                                c[1] + 0.5 * f64::from(sy) * h,
                            ];
                            out.push((
                                Handle::Resize(j, Grip::Rect(sx, sy)),
                                square(view.to_screen(p)),
                            ));
                        }
                    }
                }
                Some(Shape::Circle(r)) => {
                    let a = std::f64::consts::FRAC_PI_4;
                    let p = [c[0] + r * a.cos(), c[1] + r * a.sin()];
                    out.push((Handle::Resize(j, Grip::Rim), square(view.to_screen(p))));
                }
                None => {}
            }
            if b.guide.is_some() {
                let angle = b.guide_angle_deg.unwrap_or(0.0).to_radians();
                // Out past the outline along the guide, clear of its grips and its name (on a
                // small body the arm's end sat on the edge's grip).
                let reach = match b.shape {
                    Some(Shape::Rect([w, h])) => {
                        0.5 * (w * angle.cos().abs() + h * angle.sin().abs())
                    }
                    Some(Shape::Circle(r)) => r,
                    None => 0.0,
                } * view.scale;
                let arm = TURN_ARM_PX.max(reach + TURN_CLEAR_PX);
                for prim in turn(c, angle, arm, view) {
                    out.push((Handle::Turn(target), prim));
                }
            }
        }
        Target::Spring(_) | Target::Dashpot(_) => {
            let (kind, at, angle, from_at, to_at) = match target {
                Target::Spring(i) => match file.springs.get(i) {
                    Some(s) => (s.kind, s.at, s.angle_deg, s.from_at, s.to_at),
                    None => return out,
                },
                Target::Dashpot(i) => match file.dashpots.get(i) {
                    Some(d) => (d.kind, d.at, d.angle_deg, d.from_at, d.to_at),
                    None => return out,
                },
                _ => return out,
            };
            match kind {
                LinkKind::Bushing => {
                    let at = at.unwrap_or_default();
                    for prim in turn(at, angle.unwrap_or(0.0).to_radians(), TURN_ARM_PX, view) {
                        out.push((Handle::Turn(target), prim));
                    }
                    out.push((
                        Handle::Point(target, PointEnd::At),
                        square(view.to_screen(at)),
                    ));
                }
                LinkKind::Coil => {
                    for (end, p) in [(PointEnd::From, from_at), (PointEnd::To, to_at)] {
                        out.push((
                            Handle::Point(target, end),
                            square(view.to_screen(p.unwrap_or_default())),
                        ));
                    }
                }
            }
        }
        Target::Load(i) => {
            if let Some(l) = model.loads.get(i) {
                out.push((
                    Handle::Point(target, PointEnd::At),
                    square(view.to_screen(l.at)),
                ));
            }
        }
        Target::Output(i) => {
            if let Some(o) = model.outputs.get(i) {
                out.push((
                    Handle::Point(target, PointEnd::At),
                    square(view.to_screen(o.at)),
                ));
            }
        }
        Target::Model | Target::Rayleigh | Target::Analysis => {}
    }
    out
}

//! The symbols of the model view in screen space: zig-zag springs, dashpots, bushings, ground
//! hatching, load arrows and the unbalance exciter, each a few primitives of constant size on
//! screen whatever the zoom.

use std::f64::consts::PI;

use super::{Align, Detail, Prim, SceneInput, Style, Target};
use crate::model::{End, LoadKind};

/// Symbol sizes in pixels: constant on screen whatever the zoom.
pub(super) const BUSHING_PX: f64 = 7.0;
/// Half a bushing's square in a crowded view ([`Detail::Plain`]).
pub(super) const PLAIN_BUSHING_PX: f64 = 3.0;
pub(super) const HATCH_PX: f64 = 11.0;
pub(super) const ZIGZAG_PX: f64 = 6.0;
pub(super) const ARROW_PX: f64 = 42.0;
pub(super) const DASHPOT_PX: f64 = 7.0;

pub(super) fn add(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] + b[0], a[1] + b[1]]
}

pub(super) fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

pub(super) fn mul(a: [f64; 2], s: f64) -> [f64; 2] {
    [a[0] * s, a[1] * s]
}

pub(super) fn norm(a: [f64; 2]) -> f64 {
    a[0].hypot(a[1])
}

pub(super) fn rotate(a: [f64; 2], angle: f64) -> [f64; 2] {
    let (s, c) = angle.sin_cos();
    [c * a[0] - s * a[1], s * a[0] + c * a[1]]
}

/// A unit vector on screen for a model-space direction at `angle` (y flips).
pub(super) fn screen_dir(angle: f64) -> [f64; 2] {
    [angle.cos(), -angle.sin()]
}

/// A zig-zag from `a` to `b`: straight leads of a sixth at each end, eight teeth between.
pub(super) fn zigzag(a: [f64; 2], b: [f64; 2]) -> Vec<[f64; 2]> {
    let d = sub(b, a);
    let length = norm(d);
    if length < 1.0 {
        return vec![a, b];
    }
    let u = mul(d, 1.0 / length);
    let n = [-u[1], u[0]];
    let teeth = 8;
    let (start, end) = (length / 6.0, length * 5.0 / 6.0);
    let mut points = vec![a, add(a, mul(u, start))];
    for k in 0..teeth {
        let t = start + (end - start) * (k as f64 + 0.5) / teeth as f64;
        let side = if k % 2 == 0 { ZIGZAG_PX } else { -ZIGZAG_PX };
        points.push(add(add(a, mul(u, t)), mul(n, side)));
    }
    points.push(add(a, mul(u, end)));
    points.push(b);
    points
}

/// A dashpot from `a` to `b`: a rod into an open cylinder, as three polylines.
pub(super) fn dashpot(a: [f64; 2], b: [f64; 2]) -> Vec<Vec<[f64; 2]>> {
    let d = sub(b, a);
    let length = norm(d);
    if length < 1.0 {
        return vec![vec![a, b]];
    }
    let u = mul(d, 1.0 / length);
    let n = mul([-u[1], u[0]], DASHPOT_PX);
    let at = |t: f64| add(a, mul(u, t * length));
    let cup = vec![
        add(at(0.35), n),
        add(at(0.65), n),
        add(at(0.65), mul(n, -1.0)),
        add(at(0.35), mul(n, -1.0)),
    ];
    let piston = vec![add(at(0.5), mul(n, 0.75)), add(at(0.5), mul(n, -0.75))];
    vec![vec![a, at(0.65)], cup, piston, vec![at(0.5), b]]
}

/// A dashpot between screen points `a` and `b` in a crowded view ([`Detail::Plain`]): the line
/// with its piston's bar across the middle, so that it is told from a spring by its shape as
/// well as its colour (also where the line is shorter than a pixel: the bar shows which way
/// it acts).
pub(super) fn plain_dashpot(a: [f64; 2], b: [f64; 2]) -> Prim {
    let d = sub(b, a);
    let length = norm(d);
    if !(length > 0.0 && length.is_finite()) {
        return Prim::Segments(vec![[a, b]]);
    }
    let n = mul([-d[1], d[0]], PLAIN_BUSHING_PX / length);
    let mid = mul(add(a, b), 0.5);
    Prim::Segments(vec![[a, b], [add(mid, n), sub(mid, n)]])
}

/// Hatching at the ground end(s) of a link between screen points `a` and `b`.
pub(super) fn ground_hatches(
    from: End,
    to: End,
    a: [f64; 2],
    b: [f64; 2],
    push: &mut impl FnMut(Prim, Style, Option<Target>),
) {
    for (end, here, there) in [(from, a, b), (to, b, a)] {
        if end == End::Ground {
            let d = sub(here, there);
            let dir = if norm(d) > 0.5 {
                mul(d, 1.0 / norm(d))
            } else {
                [0.0, 1.0]
            };
            for prim in hatch(here, dir) {
                push(prim, Style::Ground, None);
            }
        }
    }
}

/// A ground symbol at `p`: a bar across `outward` (pointing away from the link) and short
/// diagonal strokes beyond it.
pub(super) fn hatch(p: [f64; 2], outward: [f64; 2]) -> Vec<Prim> {
    let across = [-outward[1], outward[0]];
    let mut prims = vec![Prim::Polyline(vec![
        add(p, mul(across, -HATCH_PX)),
        add(p, mul(across, HATCH_PX)),
    ])];
    for k in 0..5 {
        let s = -HATCH_PX + k as f64 * (2.0 * HATCH_PX / 4.0);
        let start = add(p, mul(across, s));
        let stroke = add(add(start, mul(outward, 6.0)), mul(across, -5.0));
        prims.push(Prim::Polyline(vec![start, stroke]));
    }
    prims
}

/// A bushing (or bushing dashpot): a small square turned to its frame at the point where its
/// two sides meet, a line between its two sides when they have moved apart, and hatching
/// under it when one side is ground.
pub(super) fn bushing(
    input: &SceneInput,
    link: &crate::model::Link,
    (style, detail): (Style, Detail),
    target: Option<Target>,
    push: &mut impl FnMut(Prim, Style, Option<Target>),
) {
    let a = input.screen(link.from, link.at);
    let b = input.screen(link.to, link.at);
    let mid = mul(add(a, b), 0.5);
    let moving = if link.to == End::Ground {
        link.from
    } else {
        link.to
    };
    let angle = link.angle + input.rotation(moving);
    let (ux, uy) = (screen_dir(angle), screen_dir(angle + PI / 2.0));
    let plain = detail == Detail::Plain;
    let r = if plain { PLAIN_BUSHING_PX } else { BUSHING_PX };
    let square = vec![
        add(mid, add(mul(ux, -r), mul(uy, -r))),
        add(mid, add(mul(ux, r), mul(uy, -r))),
        add(mid, add(mul(ux, r), mul(uy, r))),
        add(mid, add(mul(ux, -r), mul(uy, r))),
    ];
    if plain {
        // Outlined, not filled: the crowded chain's squares overlap, and outlines are drawn
        // as one path however they overlap (`runs`), where filled squares are not. A dashpot
        // bushing keeps its bar.
        let mut outline = square;
        outline.push(outline[0]);
        push(Prim::Polyline(outline), style, target);
        if style != Style::Bushing {
            push(
                Prim::Polyline(vec![add(mid, mul(ux, -r)), add(mid, mul(ux, r))]),
                style,
                target,
            );
        }
        return;
    }
    push(Prim::Polygon(square), style, target);
    // The frame's axes inside the square; a dashpot bushing gets a bar instead of a cross.
    if style == Style::Bushing {
        push(
            Prim::Polyline(vec![add(mid, mul(ux, -r)), add(mid, mul(ux, r))]),
            style,
            target,
        );
        push(
            Prim::Polyline(vec![add(mid, mul(uy, -r)), add(mid, mul(uy, r))]),
            style,
            target,
        );
    } else {
        push(
            Prim::Polyline(vec![
                add(mid, add(mul(ux, -r), mul(uy, 0.3 * r))),
                add(mid, add(mul(ux, r), mul(uy, 0.3 * r))),
            ]),
            style,
            target,
        );
    }
    if norm(sub(a, b)) > 1.0 {
        push(Prim::Polyline(vec![a, b]), style, target);
    }
    if link.from == End::Ground || link.to == End::Ground {
        let ground = if link.from == End::Ground { a } else { b };
        for prim in hatch(add(ground, [0.0, r + 2.0]), [0.0, 1.0]) {
            push(prim, Style::Ground, None);
        }
    }
}

/// Symbols of a load at screen point `p` on a body turned by `turn` (rad).
pub(super) fn load_prims(spec: &crate::model::LoadFile, p: [f64; 2], turn: f64) -> Vec<Prim> {
    let mut prims = Vec::new();
    match spec.kind {
        LoadKind::Force => {
            let (fx, fy) = (spec.fx.unwrap_or(0.0), spec.fy.unwrap_or(0.0));
            if fx != 0.0 || fy != 0.0 {
                let dir = screen_dir(fy.atan2(fx));
                prims.push(Prim::Arrow {
                    from: sub(p, mul(dir, ARROW_PX)),
                    to: p,
                });
            }
            if spec.mz.unwrap_or(0.0) != 0.0 {
                prims.extend(moment_arrow(p, 16.0, spec.mz.unwrap_or(0.0) > 0.0));
            }
        }
        LoadKind::UnbalancePair => {
            // Two rotors side by side across the force line, spinning opposite ways, and the
            // double arrow of their straight resultant.
            let psi = spec.direction_deg.unwrap_or(0.0).to_radians();
            let along = screen_dir(psi);
            let across = screen_dir(psi + PI / 2.0);
            for (side, ccw) in [(1.0, true), (-1.0, false)] {
                let c = add(p, mul(across, 11.0 * side));
                prims.push(Prim::Circle {
                    centre: c,
                    radius: 7.0,
                });
                let mass = add(
                    c,
                    mul(screen_dir(turn + if ccw { 0.9 } else { PI - 0.9 }), 7.0),
                );
                prims.push(Prim::Circle {
                    centre: mass,
                    radius: 2.0,
                });
            }
            prims.push(Prim::Arrow {
                from: p,
                to: add(p, mul(along, 0.8 * ARROW_PX)),
            });
            prims.push(Prim::Arrow {
                from: p,
                to: sub(p, mul(along, 0.8 * ARROW_PX)),
            });
        }
        LoadKind::Unbalance => {
            prims.push(Prim::Circle {
                centre: p,
                radius: 8.0,
            });
            prims.push(Prim::Circle {
                centre: add(p, mul(screen_dir(turn + 0.8), 8.0)),
                radius: 2.0,
            });
            prims.extend(moment_arrow(
                p,
                14.0,
                spec.spin != Some(crate::model::Spin::Cw),
            ));
        }
        LoadKind::Periodic => {
            let h = spec.harmonics.as_deref().unwrap_or_default();
            let (fx, fy) = h
                .iter()
                .filter(|t| t.order > 0)
                .fold((0.0, 0.0), |(x, y), t| {
                    (x + t.fx.unwrap_or(0.0).abs(), y + t.fy.unwrap_or(0.0).abs())
                });
            let dir = if fx == 0.0 && fy == 0.0 {
                [0.0, -1.0]
            } else {
                screen_dir(fy.atan2(fx))
            };
            prims.push(Prim::Arrow {
                from: sub(p, mul(dir, ARROW_PX)),
                to: p,
            });
            prims.push(Prim::Text {
                at: add(sub(p, mul(dir, ARROW_PX)), [-12.0, 0.0]),
                text: "∿".to_owned(),
                align: Align::Centre,
            });
        }
    }
    prims
}

/// A three-quarter circle around `p` with a head, counter-clockwise on the model when `ccw`.
pub(super) fn moment_arrow(p: [f64; 2], radius: f64, ccw: bool) -> Vec<Prim> {
    let steps = 18;
    let mut arc = Vec::with_capacity(steps + 1);
    for k in 0..=steps {
        let t = -0.75 * PI + 1.5 * PI * k as f64 / steps as f64;
        let t = if ccw { t } else { -t };
        arc.push(add(p, mul(screen_dir(t), radius)));
    }
    let n = arc.len();
    let head = Prim::Arrow {
        from: arc[n - 2],
        to: arc[n - 1],
    };
    vec![Prim::Polyline(arc), head]
}

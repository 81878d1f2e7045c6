//! Hit-testing of the scene: the element under a screen point, asking the same items that are
//! drawn, so what is clicked is what is seen.

use super::labels::{font_px, text_box};
use super::symbols::{add, mul, norm, sub};
use super::{Item, Prim, Scene, Target};
use crate::doc::Handle;

/// Distance from `p` to the segment `a`–`b`.
fn segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let d = sub(b, a);
    let l2 = d[0] * d[0] + d[1] * d[1];
    let t = if l2 > 0.0 {
        (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    norm(sub(p, add(a, mul(d, t))))
}

fn polyline_distance(p: [f64; 2], points: &[[f64; 2]], closed: bool) -> f64 {
    let mut best = f64::INFINITY;
    for w in points.windows(2) {
        best = best.min(segment_distance(p, w[0], w[1]));
    }
    if closed && points.len() > 2 {
        best = best.min(segment_distance(p, points[points.len() - 1], points[0]));
    }
    if points.len() == 1 {
        best = norm(sub(p, points[0]));
    }
    best
}

/// Whether `p` is inside the polygon (even–odd rule).
fn inside(p: [f64; 2], polygon: &[[f64; 2]]) -> bool {
    let mut inside = false;
    let mut j = polygon.len().wrapping_sub(1);
    for i in 0..polygon.len() {
        let (a, b) = (polygon[i], polygon[j]);
        if (a[1] > p[1]) != (b[1] > p[1])
            && p[0] < (b[0] - a[0]) * (p[1] - a[1]) / (b[1] - a[1]) + a[0]
        {
            inside = !inside;
        }
        j = i;
    }
    inside
}

/// Distance in px from `p` to an item's ink (0 inside a closed shape).
fn distance(p: [f64; 2], item: &Item, scene: &Scene) -> f64 {
    if item.is_blank() {
        return f64::INFINITY;
    }
    match &item.prim {
        Prim::Polygon(points) => {
            if inside(p, points) {
                0.0
            } else {
                polyline_distance(p, points, true)
            }
        }
        Prim::Polyline(points) => polyline_distance(p, points, false),
        Prim::Segments(segments) => segments
            .iter()
            .map(|[a, b]| segment_distance(p, *a, *b))
            .fold(f64::INFINITY, f64::min),
        Prim::Circle { centre, radius } => (norm(sub(p, *centre)) - radius).max(0.0),
        Prim::Arrow { from, to } => segment_distance(p, *from, *to),
        Prim::Text { at, text, align } => {
            let r = text_box(
                *at,
                text,
                *align,
                font_px(item.style, scene.text_px),
                scene.lettering.em(item.style),
            );
            if p[0] >= r[0] - 2.0 && p[0] <= r[2] + 2.0 && p[1] >= r[1] && p[1] <= r[3] {
                0.0
            } else {
                f64::INFINITY
            }
        }
    }
}

/// Hit tolerance for a mouse or a pen (px): a spring line is easy to grab.
pub const HIT_TOLERANCE: f64 = 6.0;
/// Hit tolerance for a finger (px): a 44 px target.
pub const TOUCH_TOLERANCE: f64 = 22.0;

/// The element under screen point `p` within `tolerance` px: the nearest item, with items
/// drawn later (on top) winning ties, and thin links beating the body they sit on.
pub fn hit(scene: &Scene, p: [f64; 2], tolerance: f64) -> Option<Target> {
    let mut best: Option<(f64, usize, Target)> = None;
    for (index, item) in scene.items.iter().enumerate() {
        let Some(target) = item.target else { continue };
        // A spring drawn thick by its strain energy is as thick to the pointer.
        let d = (distance(p, item, scene) - 0.5 * item.extra_width()).max(0.0);
        if d > tolerance {
            continue;
        }
        // A body is hit at distance 0 anywhere inside; give links and loads on it priority,
        // but not an output marker, which often sits on a body's centre: pressing there moves
        // the body (the output is chosen from the list, or by its marker off a body).
        let rank = match target {
            Target::Body(_) if d == 0.0 => 1.0,
            Target::Output(_) => 1.5 + d * 0.1,
            _ => d * 0.1,
        };
        match best {
            Some((r, i, _)) if r < rank || (r == rank && i > index) => {}
            _ => best = Some((rank, index, target)),
        }
    }
    best.map(|(_, _, t)| t)
}

/// Whether part `target` is drawn within `tolerance` px of screen point `p`, whatever lies over
/// it (a finger on the selected block drags the block, also where a load sits on it).
pub fn hits_target(scene: &Scene, p: [f64; 2], tolerance: f64, target: Target) -> bool {
    scene.items.iter().any(|item| {
        item.target == Some(target)
            && distance(p, item, scene) - 0.5 * item.extra_width() <= tolerance
    })
}

/// The handle under screen point `p` within `tolerance` px (the nearest; later drawn wins ties).
pub fn hit_handle(scene: &Scene, p: [f64; 2], tolerance: f64) -> Option<Handle> {
    let mut best: Option<(f64, Handle)> = None;
    for item in &scene.items {
        let Some(handle) = item.handle else { continue };
        // A turn handle's arm is drawn but only its knob is grabbed.
        if matches!(item.prim, Prim::Polyline(_)) {
            continue;
        }
        let d = distance(p, item, scene);
        if d <= tolerance && best.is_none_or(|(b, _)| d <= b) {
            best = Some((d, handle));
        }
    }
    best.map(|(_, h)| h)
}

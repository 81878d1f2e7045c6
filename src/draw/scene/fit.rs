//! Fitting the model view: every part, its animated excursion, and every label inside the
//! viewport. Labels and symbols have a fixed size in pixels, so the fit is found by building
//! the scene, measuring how far its ink overhangs the model's outline, and shrinking the
//! model's share of the viewport by that much (twice or three times, as the overhang moves).

use super::labels::{Rect, font_px, text_box};
use super::{Prim, Scene, SceneInput, Style, build};
use crate::draw::motion::model_bounds;
use crate::draw::view::ViewTransform;

/// The box around everything the scene draws of the model (px): bodies, links, loads, outputs
/// and their labels, not the grid, the scale bar or the handles. `None` for an empty scene.
pub fn extent(scene: &Scene) -> Option<Rect> {
    let (text_px, lettering) = (scene.text_px, scene.lettering);
    let mut r = [f64::INFINITY, f64::INFINITY, -f64::INFINITY, -f64::INFINITY];
    let mut grow = |b: Rect| {
        r[0] = r[0].min(b[0]);
        r[1] = r[1].min(b[1]);
        r[2] = r[2].max(b[2]);
        r[3] = r[3].max(b[3]);
    };
    for item in &scene.items {
        if matches!(
            item.style,
            Style::Grid
                | Style::GridAxis
                | Style::ScaleBar
                | Style::Handle
                | Style::Draft
                | Style::DraftLabel
        ) {
            continue;
        }
        match &item.prim {
            Prim::Polygon(points) | Prim::Polyline(points) => {
                for p in points {
                    grow([p[0], p[1], p[0], p[1]]);
                }
            }
            Prim::Segments(segments) => {
                for p in segments.iter().flatten() {
                    grow([p[0], p[1], p[0], p[1]]);
                }
            }
            Prim::Circle { centre, radius } => grow([
                centre[0] - radius,
                centre[1] - radius,
                centre[0] + radius,
                centre[1] + radius,
            ]),
            Prim::Arrow { from, to } => {
                grow([from[0], from[1], from[0], from[1]]);
                grow([to[0], to[1], to[0], to[1]]);
            }
            Prim::Text { at, text, align } => grow(text_box(
                *at,
                text,
                *align,
                font_px(item.style, text_px),
                lettering.em(item.style),
            )),
        }
    }
    r[0].is_finite().then_some(r)
}

/// The view that shows the whole model of `input` (its `view` is ignored) in `input.size`
/// with `margin` px free on every side: the model's outline grown by `excursion` metres on every
/// side (the animation's largest displacement), and every symbol and label drawn around it.
pub fn fit(input: &SceneInput, margin: f64, excursion: f64) -> ViewTransform {
    let size = input.size;
    let mut bounds = model_bounds(input.file, input.model);
    let grow = excursion.max(0.0);
    bounds.min = [bounds.min[0] - grow, bounds.min[1] - grow];
    bounds.max = [bounds.max[0] + grow, bounds.max[1] + grow];
    let mut view = ViewTransform::fit(bounds, size, margin);
    let (bw, bh) = (bounds.width().max(1e-9), bounds.height().max(1e-9));
    let (room_w, room_h) = (
        (size[0] - 2.0 * margin).max(1.0),
        (size[1] - 2.0 * margin).max(1.0),
    );
    for _ in 0..3 {
        let scene = build(&SceneInput {
            view: &view,
            motion: None,
            selection: None,
            grid: false,
            handles: false,
            ..*input
        });
        let Some(ink) = extent(&scene) else {
            break;
        };
        // How far the ink reaches beyond the model's outline on each side (px).
        let top_left = view.to_screen([bounds.min[0], bounds.max[1]]);
        let bottom_right = view.to_screen([bounds.max[0], bounds.min[1]]);
        let over = [
            (top_left[0] - ink[0]).max(0.0),
            (top_left[1] - ink[1]).max(0.0),
            (ink[2] - bottom_right[0]).max(0.0),
            (ink[3] - bottom_right[1]).max(0.0),
        ];
        // The model keeps at least a third of the viewport, whatever its labels.
        let w = (room_w - over[0] - over[2]).max(room_w / 3.0);
        let h = (room_h - over[1] - over[3]).max(room_h / 3.0);
        let scale = (w / bw).min(h / bh);
        if !(scale.is_finite() && scale > 0.0) {
            break;
        }
        let left = margin + over[0] + 0.5 * (w - scale * bw);
        let top = margin + over[1] + 0.5 * (h - scale * bh);
        let next = ViewTransform {
            scale,
            origin: [left - scale * bounds.min[0], top + scale * bounds.max[1]],
        };
        let settled = (next.scale - view.scale).abs() <= 1e-3 * view.scale
            && (next.origin[0] - view.origin[0]).abs() < 0.5
            && (next.origin[1] - view.origin[1]).abs() < 0.5;
        view = next;
        if settled {
            break;
        }
    }
    view
}

//! Where the model view's labels go, so that none overprints another or a marker: body names
//! at their body's centre (or just above or below it when a marker sits there), load and output
//! names beside their point on the first free side, stacked when several share one spot.
//!
//! The boxes are estimates (the scene is built without a canvas to measure text with): a
//! character is at most [`CHAR_EM`] of the font's size wide, a line [`LINE_EM`] high.

use super::{Align, Item, Prim, Scene, Style};

/// Width of a character in ems (system-ui's widest lower-case and digits; capitals are wider,
/// but names are mostly lower-case).
pub const CHAR_EM: f64 = 0.6;
/// Height of a line of text in ems.
pub const LINE_EM: f64 = 1.25;

/// A box on screen: `[left, top, right, bottom]` (px).
pub type Rect = [f64; 4];

/// The font size (px) of a label of `style` when the model view's text is `text_px`.
pub fn font_px(style: Style, text_px: f64) -> f64 {
    match style {
        Style::BodyLabel => 1.08 * text_px,
        Style::LoadLabel | Style::OutputLabel => 0.92 * text_px,
        Style::ShareLabel => 0.86 * text_px,
        _ => text_px,
    }
}

/// The box of `text` drawn at `at` (vertically centred there) with `align`, in a font of `px`.
pub fn text_box(at: [f64; 2], text: &str, align: Align, px: f64) -> Rect {
    let width = CHAR_EM * px * text.chars().count() as f64;
    let half = 0.5 * LINE_EM * px;
    let left = match align {
        Align::Centre => at[0] - 0.5 * width,
        Align::Left => at[0],
        Align::Right => at[0] - width,
    };
    [left, at[1] - half, left + width, at[1] + half]
}

fn overlaps(a: &Rect, b: &Rect) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

/// The box around a primitive's ink (px), for markers that labels keep clear of.
fn ink_box(prim: &Prim) -> Option<Rect> {
    let mut r = [f64::INFINITY, f64::INFINITY, -f64::INFINITY, -f64::INFINITY];
    let mut grow = |p: [f64; 2], pad: f64| {
        r[0] = r[0].min(p[0] - pad);
        r[1] = r[1].min(p[1] - pad);
        r[2] = r[2].max(p[0] + pad);
        r[3] = r[3].max(p[1] + pad);
    };
    match prim {
        Prim::Polyline(points) | Prim::Polygon(points) => points.iter().for_each(|p| grow(*p, 1.0)),
        Prim::Circle { centre, radius } => grow(*centre, radius + 1.0),
        Prim::Arrow { from, to } => {
            grow(*from, 4.0);
            grow(*to, 4.0);
        }
        Prim::Segments(_) | Prim::Text { .. } => return None,
    }
    r[0].is_finite().then_some(r)
}

/// Where each kind of label may go, relative to its anchor, in order of preference: `(dx, dy)`
/// in ems of its font and the alignment.
fn candidates(style: Style) -> &'static [(f64, f64, Align)] {
    match style {
        Style::BodyLabel => &[
            (0.0, 0.0, Align::Centre),
            (0.0, -1.3, Align::Centre),
            (0.0, 1.3, Align::Centre),
            (1.0, 0.0, Align::Left),
            (-1.0, 0.0, Align::Right),
        ],
        // Beside a point: right, then left, then above and below; a little up or down so that
        // the marker's cross stays clear.
        _ => &[
            (0.8, -0.75, Align::Left),
            (0.8, 0.75, Align::Left),
            (-0.8, -0.75, Align::Right),
            (-0.8, 0.75, Align::Right),
            (0.0, -1.5, Align::Centre),
            (0.0, 1.5, Align::Centre),
        ],
    }
}

/// Moves the scene's body, load and output labels so that none overlaps another label or a
/// load or output marker. [`super::build`] leaves each label at its anchor; bodies are placed
/// first (the largest names), then loads, then outputs, each on the first free candidate, else
/// stacked under its first choice.
pub fn place(scene: &mut Scene, text_px: f64, size: [f64; 2]) {
    // Every load and output symbol is an obstacle, a label's own marker too: it sits beside
    // its marker, not on it.
    let mut taken: Vec<Rect> = scene
        .items
        .iter()
        .filter(|item| matches!(item.style, Style::Load | Style::Output))
        .filter_map(|item| ink_box(&item.prim))
        .collect();
    for style in [Style::BodyLabel, Style::LoadLabel, Style::OutputLabel, Style::ShareLabel] {
        for item in scene.items.iter_mut().filter(|it| it.style == style) {
            place_one(item, text_px, size, &mut taken);
        }
    }
}

fn place_one(item: &mut Item, text_px: f64, size: [f64; 2], taken: &mut Vec<Rect>) {
    let style = item.style;
    let Prim::Text { at, text, align } = &mut item.prim else {
        return;
    };
    let px = font_px(style, text_px);
    // `build` leaves each label at its anchor: the body's centre, the load's or output's point.
    let anchor = *at;
    let options = candidates(style);
    let spot = |(dx, dy, a): (f64, f64, Align)| ([anchor[0] + dx * px, anchor[1] + dy * px], a);
    let free = |p: [f64; 2], a: Align| {
        let r = text_box(p, text, a, px);
        (!taken.iter().any(|t| overlaps(t, &r))).then_some(r)
    };
    let inside = |r: &Rect| r[0] >= 0.0 && r[1] >= 0.0 && r[2] <= size[0] && r[3] <= size[1];
    // The first free side inside the view, else the first free side.
    let mut chosen = None;
    for within in [true, false] {
        for &option in options {
            let (p, a) = spot(option);
            if let Some(r) = free(p, a).filter(|r| !within || inside(r)) {
                chosen = Some((p, a, r));
                break;
            }
        }
        if chosen.is_some() {
            break;
        }
    }
    // Every side taken (several labels at one spot): stack under the first choice. (A body's
    // name stays at its centre: it is inside its outline, and drawn with a halo.)
    if chosen.is_none() && style != Style::BodyLabel {
        let (p0, a0) = spot(options[0]);
        let step = LINE_EM * px;
        for k in 1..=12 {
            let p = [p0[0], p0[1] + k as f64 * step];
            if let Some(r) = free(p, a0) {
                chosen = Some((p, a0, r));
                break;
            }
        }
    }
    let (p, a, r) = chosen.unwrap_or_else(|| {
        let (p, a) = spot(options[0]);
        (p, a, text_box(p, text, a, px))
    });
    *at = p;
    *align = a;
    taken.push(r);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boxes_by_alignment() {
        let r = text_box([100.0, 50.0], "abcde", Align::Left, 10.0);
        assert_eq!(r, [100.0, 50.0 - 6.25, 130.0, 50.0 + 6.25]);
        let r = text_box([100.0, 50.0], "abcde", Align::Right, 10.0);
        assert_eq!(r[2], 100.0);
        let r = text_box([100.0, 50.0], "abcde", Align::Centre, 10.0);
        assert_eq!((r[0], r[2]), (85.0, 115.0));
    }
}

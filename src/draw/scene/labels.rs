//! Where the model view's labels go, so that none overprints another or a marker: body names
//! at their body's centre (or just above or below it when a marker sits there), load and output
//! names beside their point on the first free side (one that no spring, bushing or dashpot
//! crosses, where there is one), stacked when several share one spot.
//!
//! The boxes are estimates (the scene is built without a canvas to measure text with): each
//! character as wide as the view measured its font's characters on average (the scene's
//! [`Lettering`], else [`CHAR_EM`]), a line [`LINE_EM`] high, and room for the halo each side
//! of the names and shares drawn with one. The mark of a damper being designed is an obstacle
//! too, and a label is kept inside the view where it can be.

use super::{Align, Item, Prim, Scene, Style};

/// Width of a character in ems where the view has not measured its fonts. (The page measures
/// them: in Chromium on Linux, DejaVu Sans, the names' "b12" is 0.70 em a character at weight
/// 600 and the sample of words 0.52 at 400; names placed for 0.6 ran into one another.)
pub const CHAR_EM: f64 = 0.6;
/// The width of the labels' characters (ems) as the view draws them: the semibold names and
/// shares (a letter and digits, "b12", "50 %") and the regular labels of points (words,
/// "frame (block top)"). The page measures both on its canvas; [`Lettering::ESTIMATE`] where it
/// has not.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lettering {
    pub names: f64,
    pub words: f64,
}

impl Lettering {
    pub const ESTIMATE: Lettering = Lettering {
        names: CHAR_EM,
        words: CHAR_EM,
    };

    /// The width for a label of `style`.
    pub fn em(self, style: Style) -> f64 {
        if haloed(style) {
            self.names
        } else {
            self.words
        }
    }
}

/// Whether labels of `style` are the bodies' names and the springs' shares, which the view
/// draws semibold with a white halo (the others regular, without one).
pub fn haloed(style: Style) -> bool {
    matches!(style, Style::BodyLabel | Style::ShareLabel)
}

/// Room (px) each side of a body's name or a spring's share for its halo and a gap, so that
/// two names side by side read as two.
pub const HALO_PX: f64 = 3.0;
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

/// The box of `text` drawn at `at` (vertically centred there) with `align`, in a font of `px`
/// whose characters are `char_em` wide.
pub fn text_box(at: [f64; 2], text: &str, align: Align, px: f64, char_em: f64) -> Rect {
    let width = char_em * px * text.chars().count() as f64;
    let half = 0.5 * LINE_EM * px;
    let left = match align {
        Align::Centre => at[0] - 0.5 * width,
        Align::Left => at[0],
        Align::Right => at[0] - width,
    };
    [left, at[1] - half, left + width, at[1] + half]
}

/// Whether two boxes share any area (touching edges do not).
pub(super) fn overlaps(a: &Rect, b: &Rect) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

/// Whether the segment from `a` to `b` passes through `r` (Liang–Barsky clipping).
fn crosses(r: &Rect, a: [f64; 2], b: [f64; 2]) -> bool {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a[0] - r[0]),
        (dx, r[2] - a[0]),
        (-dy, a[1] - r[1]),
        (dy, r[3] - a[1]),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// A spring's, bushing's or dashpot's strokes: a label beside a point would rather not sit on
/// them (a softer rule than for labels and markers, which it never overprints).
struct Stroke {
    bounds: Rect,
    points: Vec<[f64; 2]>,
    closed: bool,
}

impl Stroke {
    fn new(prim: &Prim) -> Option<Stroke> {
        let (points, closed) = match prim {
            Prim::Polyline(p) => (p, false),
            Prim::Polygon(p) => (p, true),
            _ => return None,
        };
        let bounds = ink_box(prim)?;
        Some(Stroke {
            bounds,
            points: points.clone(),
            closed,
        })
    }

    fn crosses(&self, r: &Rect) -> bool {
        if !overlaps(&self.bounds, r) {
            return false;
        }
        let p = &self.points;
        let closing = self.closed.then(|| (p[p.len() - 1], p[0]));
        p.windows(2)
            .map(|w| (w[0], w[1]))
            .chain(closing)
            .any(|(a, b)| crosses(r, a, b))
    }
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
    let lettering = scene.lettering;
    // Every load and output symbol is an obstacle, a label's own marker too: it sits beside
    // its marker, not on it.
    // So is the scale bar in its corner, with its length: a bushing's share beside it was
    // printed over it. And the mark of a damper being designed (the only draft in a scene as
    // built): a point's label centred over it was crossed by its arrow and covered by its card.
    let mut taken: Vec<Rect> = scene
        .items
        .iter()
        .filter(|item| {
            matches!(
                item.style,
                Style::Load | Style::Output | Style::ScaleBar | Style::Draft | Style::DraftLabel
            )
        })
        .filter_map(|item| match &item.prim {
            Prim::Text { at, text, align } => Some(text_box(
                *at,
                text,
                *align,
                text_px,
                lettering.em(item.style),
            )),
            prim => ink_box(prim),
        })
        .collect();
    let strokes: Vec<Stroke> = scene
        .items
        .iter()
        .filter(|item| matches!(item.style, Style::Spring | Style::Bushing | Style::Dashpot))
        .filter_map(|item| Stroke::new(&item.prim))
        .collect();
    // The selected part's label first: it is never left out, and so never printed over the
    // others either.
    for selected in [true, false] {
        for style in [
            Style::BodyLabel,
            Style::LoadLabel,
            Style::OutputLabel,
            Style::ShareLabel,
        ] {
            for item in scene
                .items
                .iter_mut()
                .filter(|it| it.style == style && it.selected == selected)
            {
                place_one(item, (text_px, lettering), size, &mut taken, &strokes);
            }
        }
    }
}

fn place_one(
    item: &mut Item,
    (text_px, lettering): (f64, Lettering),
    size: [f64; 2],
    taken: &mut Vec<Rect>,
    strokes: &[Stroke],
) {
    let style = item.style;
    let Prim::Text { at, text, align } = &mut item.prim else {
        return;
    };
    let px = font_px(style, text_px);
    let char_em = lettering.em(style);
    // `build` leaves each label at its anchor: the body's centre, the load's or output's point.
    let anchor = *at;
    let options = candidates(style);
    let spot = |(dx, dy, a): (f64, f64, Align)| ([anchor[0] + dx * px, anchor[1] + dy * px], a);
    // Names and shares are drawn with a halo: their boxes keep room for it.
    let pad = if haloed(style) { HALO_PX } else { 0.0 };
    let boxed = |p: [f64; 2], a: Align| {
        let r = text_box(p, text, a, px, char_em);
        [r[0] - pad, r[1], r[2] + pad, r[3]]
    };
    let free = |p: [f64; 2], a: Align| {
        let r = boxed(p, a);
        (!taken.iter().any(|t| overlaps(t, &r))).then_some(r)
    };
    let inside = |r: &Rect| r[0] >= 0.0 && r[1] >= 0.0 && r[2] <= size[0] && r[3] <= size[1];
    // A body's name stays inside its outline, whatever crosses it; a point's label prefers a
    // side no spring's stroke crosses.
    let clear = |r: &Rect| style == Style::BodyLabel || !strokes.iter().any(|s| s.crosses(r));
    // A side that leaves the view at its left or right edge, moved along into the view (at
    // a phone's width with large text a spring's share beside the view's edge was cut).
    let into_view = |p: [f64; 2], a: Align| {
        let r = boxed(p, a);
        let dx = if r[0] < 0.0 {
            -r[0]
        } else if r[2] > size[0] {
            size[0] - r[2]
        } else {
            0.0
        };
        [p[0] + dx, p[1]]
    };
    let first_free = |passes: &[(bool, bool, bool)]| {
        for &(within, off_strokes, moved) in passes {
            for &option in options {
                let (mut p, a) = spot(option);
                if moved {
                    p = into_view(p, a);
                }
                if let Some(r) =
                    free(p, a).filter(|r| (!within || inside(r)) && (!off_strokes || clear(r)))
                {
                    return Some((p, a, r));
                }
            }
        }
        None
    };
    // Every side taken (several labels at one spot, or a damper's mark over the point): stack
    // on the nearest free line beside a side, moved into the view. (A body's name stays at its centre: it is
    // inside its outline, and drawn with a halo.)
    let stacked = |within: bool| {
        if style == Style::BodyLabel {
            return None;
        }
        // The nearest free line first: one line under the first choice, then over it, then
        // under and over the other sides, then two lines away, and so on.
        let step = LINE_EM * px;
        (1..=12).find_map(|k| {
            options.iter().find_map(|&option| {
                let (p0, a) = spot(option);
                [1.0, -1.0].into_iter().find_map(|dir| {
                    let p = into_view([p0[0], p0[1] + dir * k as f64 * step], a);
                    free(p, a)
                        .filter(|r| !within || inside(r))
                        .map(|r| (p, a, r))
                })
            })
        })
    };
    // Inside the view first: on a side, off the strokes, then on them, then moved along into
    // the view; then stacked inside it; only then partly outside.
    let chosen = first_free(&[
        (true, true, false),
        (true, false, false),
        (true, false, true),
    ])
    .or_else(|| stacked(true))
    .or_else(|| first_free(&[(false, false, false)]))
    .or_else(|| stacked(false));
    // Nowhere free: a body's name or a spring's share printed over others reads as none of
    // them ("b2b6b11…" along a 500-body chain), so it is left out (the part's name is in its
    // fields). The selected part keeps its name, and a load or an output its label, which
    // names its curve on the chart.
    let keep = item.selected || matches!(style, Style::LoadLabel | Style::OutputLabel);
    let Some((p, a, r)) = chosen.or_else(|| {
        keep.then(|| {
            let (p, a) = spot(options[0]);
            (p, a, boxed(p, a))
        })
    }) else {
        text.clear();
        return;
    };
    *at = p;
    *align = a;
    taken.push(r);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_through_boxes() {
        let r = [10.0, 10.0, 20.0, 20.0];
        assert!(crosses(&r, [0.0, 15.0], [30.0, 15.0]), "straight through");
        assert!(crosses(&r, [15.0, 0.0], [15.0, 30.0]), "vertical, through");
        assert!(crosses(&r, [12.0, 12.0], [14.0, 13.0]), "wholly inside");
        assert!(crosses(&r, [0.0, 0.0], [30.0, 30.0]), "the diagonal");
        assert!(!crosses(&r, [0.0, 25.0], [30.0, 25.0]), "above it");
        assert!(
            !crosses(&r, [25.0, 0.0], [25.0, 30.0]),
            "beside it, vertical"
        );
        assert!(!crosses(&r, [0.0, 12.0], [8.0, 30.0]), "short of it");
        assert!(!crosses(&r, [0.0, 30.0], [30.0, 21.0]), "past the corner");
    }

    #[test]
    fn a_point_label_moves_off_a_spring_that_crosses_its_first_side() {
        // An output at (100, 100) with a coil rising just right of it: its label goes left.
        let label = |x: f64| {
            Item::new(
                Prim::Text {
                    at: [x, 100.0],
                    text: "frame".to_owned(),
                    align: Align::Left,
                },
                Style::OutputLabel,
            )
        };
        let marker = Item::new(
            Prim::Circle {
                centre: [100.0, 100.0],
                radius: 4.0,
            },
            Style::Output,
        );
        let coil = Item::new(
            Prim::Polyline(vec![[115.0, 40.0], [118.0, 100.0], [115.0, 160.0]]),
            Style::Spring,
        );
        let mut scene = Scene {
            items: vec![coil, marker.clone(), label(100.0)],
            text_px: 12.0,
            lettering: Lettering::ESTIMATE,
        };
        place(&mut scene, 12.0, [400.0, 300.0]);
        let Prim::Text { at, align, .. } = &scene.items[2].prim else {
            unreachable!()
        };
        assert_eq!(*align, Align::Right, "left of the point, at {at:?}");
        assert!(at[0] < 100.0);
        // Without the coil it takes its first choice, right of the point.
        let mut scene = Scene {
            items: vec![marker, label(100.0)],
            text_px: 12.0,
            lettering: Lettering::ESTIMATE,
        };
        place(&mut scene, 12.0, [400.0, 300.0]);
        let Prim::Text { at, align, .. } = &scene.items[1].prim else {
            unreachable!()
        };
        assert_eq!((*align, at[0] > 100.0), (Align::Left, true));
    }

    #[test]
    fn a_share_label_keeps_off_the_scale_bar() {
        // A bushing's share anchored just above the scale bar's length in the bottom-left
        // corner (400 × 300 view): its first choice (right and up) would print over "0.05 m".
        let bar = Item::new(
            Prim::Polyline(vec![
                [16.0, 279.0],
                [16.0, 284.0],
                [60.0, 284.0],
                [60.0, 279.0],
            ]),
            Style::ScaleBar,
        );
        let length = Item::new(
            Prim::Text {
                at: [66.0, 283.0],
                text: "0.05 m".to_owned(),
                align: Align::Left,
            },
            Style::ScaleBar,
        );
        let share = Item::new(
            Prim::Text {
                at: [62.0, 285.0],
                text: "13 %".to_owned(),
                align: Align::Left,
            },
            Style::ShareLabel,
        );
        let mut scene = Scene {
            items: vec![bar, length.clone(), share],
            text_px: 12.0,
            lettering: Lettering::ESTIMATE,
        };
        place(&mut scene, 12.0, [400.0, 300.0]);
        let Prim::Text { at, text, align } = &scene.items[2].prim else {
            unreachable!()
        };
        let placed = text_box(*at, text, *align, font_px(Style::ShareLabel, 12.0), CHAR_EM);
        let Prim::Text { at, text, align } = &length.prim else {
            unreachable!()
        };
        let bar_text = text_box(*at, text, *align, 12.0, CHAR_EM);
        assert!(
            !overlaps(&placed, &bar_text),
            "{placed:?} over {bar_text:?}"
        );
        assert!(
            !overlaps(&placed, &[15.0, 278.0, 61.0, 285.0]),
            "{placed:?} on the bar"
        );
    }

    #[test]
    fn boxes_by_alignment() {
        let r = text_box([100.0, 50.0], "abcde", Align::Left, 10.0, CHAR_EM);
        assert_eq!(r, [100.0, 50.0 - 6.25, 130.0, 50.0 + 6.25]);
        let r = text_box([100.0, 50.0], "abcde", Align::Right, 10.0, CHAR_EM);
        assert_eq!(r[2], 100.0);
        let r = text_box([100.0, 50.0], "abcde", Align::Centre, 10.0, CHAR_EM);
        assert_eq!((r[0], r[2]), (85.0, 115.0));
        // A wider font, wider boxes.
        let r = text_box([100.0, 50.0], "abcde", Align::Left, 10.0, 0.7);
        assert_eq!(r[2], 135.0);
    }
}

//! Which consecutive items of a scene the canvas may draw as one path. A large model's
//! thousands of strokes become a few dozen paths: each path is a call from WebAssembly into
//! the canvas and a drawing operation that its compositor rasterises, and painting them one
//! by one took most of an animation frame for the 500-body chain.

use super::labels::{Rect, overlaps};
use super::{Item, Prim, Style};

/// The most filled shapes in one run: testing each against the run's others is quadratic,
/// and a path of 64 already spares nearly all of the calls.
pub const MAX_FILLED: usize = 64;

/// Whether a run may hold `item` and, if so, whether it is filled as well as stroked: the
/// canvas's rule, where `has_fill` says whether the item's style has a fill colour. Polygons
/// and circles of such a style are filled (but not a load's circle, the unbalance's
/// mass, drawn as a ring); lines, and polygons of a style without a fill, only stroked;
/// arrows (their heads filled in the stroke's colour) and text are drawn alone.
pub fn shape(item: &Item, has_fill: bool) -> Option<bool> {
    match item.prim {
        Prim::Polyline(_) | Prim::Segments(_) => Some(false),
        Prim::Polygon(_) => Some(has_fill),
        Prim::Circle { .. } => Some(has_fill && item.style != Style::Load),
        Prim::Arrow { .. } | Prim::Text { .. } => None,
    }
}

/// The end of the run of items from `start` that may be drawn as one path. `shape` says of
/// an item whether a run may hold it and, if so, whether it is filled as well as stroked
/// (`Some(true)`), only stroked (`Some(false)`), or drawn on its own (`None`: text, arrows).
/// A run holds consecutive shapes that look alike (style, selection, width) and are all
/// filled or all only stroked; filled ones only while no two overlap, since one fill and one
/// stroke would draw a later shape's fill under an earlier one's outline (a damper's mass in
/// front of its frame hides the frame's edge), and at most [`MAX_FILLED`] of them, since each
/// is tested against the others. A shape with a point that is not finite is drawn alone: the
/// canvas skips such a point, and in a shared path the next line would start from the
/// previous shape's end. Always past `start` when `start` is an item.
pub fn run_end(items: &[Item], start: usize, shape: impl Fn(&Item) -> Option<bool>) -> usize {
    let Some(first) = items.get(start) else {
        return start;
    };
    let Some(filled) = shape(first).filter(|_| finite(&first.prim)) else {
        return start + 1;
    };
    let mut boxes: Vec<Rect> = Vec::new();
    if filled {
        match ink(&first.prim) {
            Some(b) => boxes.push(b),
            None => return start + 1,
        }
    }
    let mut end = start + 1;
    while let Some(item) = items.get(end) {
        let alike = item.style == first.style
            && item.selected == first.selected
            && item.extra_width() == first.extra_width()
            && shape(item) == Some(filled)
            && finite(&item.prim);
        if !alike {
            break;
        }
        if filled {
            if boxes.len() == MAX_FILLED {
                break;
            }
            let Some(b) = ink(&item.prim) else { break };
            if boxes.iter().any(|a| overlaps(a, &b)) {
                break;
            }
            boxes.push(b);
        }
        end += 1;
    }
    end
}

/// Whether every point of a line or shape is finite.
fn finite(prim: &Prim) -> bool {
    let ok = |p: &[f64; 2]| p[0].is_finite() && p[1].is_finite();
    match prim {
        Prim::Polygon(points) | Prim::Polyline(points) => points.iter().all(ok),
        Prim::Segments(segments) => segments.iter().flatten().all(ok),
        Prim::Circle { centre, radius } => ok(centre) && radius.is_finite(),
        Prim::Arrow { from, to } => ok(from) && ok(to),
        Prim::Text { at, .. } => ok(at),
    }
}

/// The box around a filled shape (px), its outline's width aside: `None` for what is not a
/// filled shape, or has no finite points.
pub fn ink(prim: &Prim) -> Option<Rect> {
    let b = match prim {
        Prim::Polygon(points) => points.iter().fold(
            [
                f64::INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::NEG_INFINITY,
            ],
            |r, p| {
                [
                    r[0].min(p[0]),
                    r[1].min(p[1]),
                    r[2].max(p[0]),
                    r[3].max(p[1]),
                ]
            },
        ),
        Prim::Circle { centre, radius } => {
            let r = radius.max(0.5);
            [centre[0] - r, centre[1] - r, centre[0] + r, centre[1] + r]
        }
        _ => return None,
    };
    b.iter().all(|v| v.is_finite()).then_some(b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::draw::scene::Style;

    fn item(prim: Prim, style: Style) -> Item {
        Item::new(prim, style)
    }

    fn square(x: f64, y: f64, half: f64) -> Prim {
        Prim::Polygon(vec![
            [x - half, y - half],
            [x + half, y - half],
            [x + half, y + half],
            [x - half, y + half],
        ])
    }

    /// The canvas's rule for styles with a fill (every style these tests use but `Spring`
    /// and `Ground`, which are drawn as lines).
    fn filled(item: &Item) -> Option<bool> {
        shape(item, true)
    }

    /// Every run from the start: the ends in order.
    fn ends(items: &[Item]) -> Vec<usize> {
        let mut out = Vec::new();
        let mut start = 0;
        while start < items.len() {
            start = run_end(items, start, filled);
            out.push(start);
        }
        out
    }

    #[test]
    fn the_canvas_rule_strokes_unfilled_polygons_and_load_circles_with_lines() {
        let line = item(Prim::Polyline(vec![[0.0, 0.0], [1.0, 1.0]]), Style::Load);
        let ring = item(
            Prim::Circle {
                centre: [5.0, 5.0],
                radius: 2.0,
            },
            Style::Load,
        );
        let outline = item(square(5.0, 5.0, 2.0), Style::Load);
        assert_eq!(shape(&ring, true), Some(false));
        assert_eq!(shape(&outline, false), Some(false));
        assert_eq!(shape(&outline, true), Some(true));
        let arrow = item(
            Prim::Arrow {
                from: [0.0, 0.0],
                to: [9.0, 0.0],
            },
            Style::Load,
        );
        assert_eq!(shape(&arrow, true), None);
        // Unfilled: one stroked run, overlapping or not.
        let items = [
            line.clone(),
            ring.clone(),
            outline.clone(),
            outline,
            ring,
            line,
        ];
        assert_eq!(run_end(&items, 0, |it| shape(it, false)), 6);
        // A body's circle and polygon, apart: one filled run.
        let body = vec![
            item(
                Prim::Circle {
                    centre: [50.0, 0.0],
                    radius: 3.0,
                },
                Style::Body,
            ),
            item(square(0.0, 0.0, 5.0), Style::Body),
        ];
        assert_eq!(ends(&body), vec![2]);
    }

    #[test]
    fn a_line_with_a_point_not_finite_is_drawn_alone() {
        let line = |y: f64| item(Prim::Polyline(vec![[0.0, y], [10.0, y]]), Style::Spring);
        let broken = item(
            Prim::Polyline(vec![[f64::NAN, 0.0], [10.0, 5.0]]),
            Style::Spring,
        );
        let far = item(
            Prim::Segments(vec![[[0.0, 0.0], [f64::INFINITY, 1.0]]]),
            Style::Spring,
        );
        let items = vec![line(0.0), line(1.0), broken, line(2.0), far, line(3.0)];
        assert_eq!(ends(&items), vec![2, 3, 4, 5, 6]);
    }

    #[test]
    fn apart_filled_shapes_of_one_style_are_one_run() {
        // Bodies' outlines: 60 squares 14 px wide, 20 px apart.
        let items: Vec<Item> = (0..60)
            .map(|i| item(square(20.0 * i as f64, 0.0, 7.0), Style::Bushing))
            .collect();
        assert_eq!(ends(&items), vec![60]);
    }

    #[test]
    fn filled_runs_are_capped_and_stroked_ones_are_not() {
        let squares: Vec<Item> = (0..200)
            .map(|i| item(square(20.0 * i as f64, 0.0, 7.0), Style::Bushing))
            .collect();
        assert_eq!(ends(&squares), vec![64, 128, 192, 200]);
        let lines: Vec<Item> = (0..200)
            .map(|i| {
                let x = 20.0 * i as f64;
                item(
                    Prim::Polyline(vec![[x, 0.0], [x + 5.0, 0.0]]),
                    Style::Spring,
                )
            })
            .collect();
        assert_eq!(ends(&lines), vec![200]);
    }

    #[test]
    fn overlapping_filled_shapes_break_the_run() {
        // A damper's mass over its frame: the second must be filled after the first's edge.
        let items = vec![
            item(square(0.0, 0.0, 10.0), Style::Body),
            item(square(30.0, 0.0, 10.0), Style::Body),
            item(square(5.0, 5.0, 3.0), Style::Body),
            item(square(60.0, 0.0, 10.0), Style::Body),
        ];
        assert_eq!(ends(&items), vec![2, 4]);
        // Touching edges are not an overlap.
        let touching = vec![
            item(square(0.0, 0.0, 10.0), Style::Body),
            item(square(20.0, 0.0, 10.0), Style::Body),
        ];
        assert_eq!(ends(&touching), vec![2]);
    }

    #[test]
    fn stroked_lines_batch_even_where_they_cross() {
        let items = vec![
            item(
                Prim::Polyline(vec![[0.0, 0.0], [10.0, 10.0]]),
                Style::Spring,
            ),
            item(
                Prim::Polyline(vec![[0.0, 10.0], [10.0, 0.0]]),
                Style::Spring,
            ),
            item(
                Prim::Segments(vec![[[0.0, 5.0], [10.0, 5.0]]]),
                Style::Spring,
            ),
        ];
        assert_eq!(ends(&items), vec![3]);
    }

    #[test]
    fn a_change_of_style_selection_width_or_kind_ends_a_run() {
        let line = || Prim::Polyline(vec![[0.0, 0.0], [1.0, 1.0]]);
        let mut selected = item(line(), Style::Spring);
        selected.selected = true;
        let mut weighted = item(line(), Style::Spring);
        weighted.weight = Some(0.5);
        let items = vec![
            item(line(), Style::Spring),
            item(line(), Style::Spring),
            selected,
            weighted.clone(),
            weighted,
            item(line(), Style::Ground),
            item(square(50.0, 50.0, 2.0), Style::Ground),
            item(
                Prim::Text {
                    at: [0.0, 0.0],
                    text: "m1".into(),
                    align: crate::draw::scene::Align::Centre,
                },
                Style::BodyLabel,
            ),
            item(line(), Style::Ground),
        ];
        assert_eq!(ends(&items), vec![2, 3, 5, 6, 7, 8, 9]);
    }

    #[test]
    fn a_shape_without_finite_points_is_drawn_alone() {
        let items = vec![
            item(square(0.0, 0.0, 1.0), Style::Body),
            item(Prim::Polygon(vec![[f64::NAN, 0.0]]), Style::Body),
            item(Prim::Polygon(vec![]), Style::Body),
            item(square(10.0, 0.0, 1.0), Style::Body),
        ];
        assert_eq!(ends(&items), vec![1, 2, 3, 4]);
        assert_eq!(run_end(&items, 4, filled), 4);
    }
}

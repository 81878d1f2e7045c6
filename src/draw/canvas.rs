//! Strokes and fills a [`Scene`] on a 2-D canvas. The colours are chosen to read for
//! colour-blind students (Okabe–Ito hues, and shape or dash carries the meaning as well).

use wasm_bindgen::{JsCast, JsValue};
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

use super::scene::labels::{Lettering, font_px, haloed};
use super::scene::runs::{self, run_end};
use super::scene::{Align, Item, Prim, Scene, Style};

/// How big the view's text and how thick its lines: the page's font size, and more of both
/// with "large text" for the back of a lecture hall.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Legibility {
    /// The size of ordinary text (px).
    pub text_px: f64,
    /// A factor on every line's width.
    pub line: f64,
}

impl Legibility {
    /// From the page's font size (px) and the large-text toggle.
    pub fn new(page_font_px: f64, large: bool) -> Legibility {
        let page = if page_font_px.is_finite() && page_font_px > 0.0 {
            page_font_px
        } else {
            16.0
        };
        if large {
            Legibility {
                text_px: page.max(20.0),
                line: 1.6,
            }
        } else {
            Legibility {
                text_px: 0.8 * page,
                line: 1.0,
            }
        }
    }
}

impl Default for Legibility {
    fn default() -> Self {
        Legibility::new(16.0, false)
    }
}

/// The colour of the selection highlight (Okabe–Ito orange).
pub const SELECTED: &str = "#E69F00";

struct Look {
    stroke: Option<&'static str>,
    fill: Option<&'static str>,
    width: f64,
    dash: &'static [f64],
    /// The font's weight (its size follows the page's text: [`font_px`]).
    weight: &'static str,
}

fn look(style: Style) -> Look {
    let plain = Look {
        stroke: Some("#222"),
        fill: None,
        width: 1.5,
        dash: &[],
        weight: "400",
    };
    match style {
        Style::Ghost => Look {
            stroke: Some("rgba(40, 40, 40, 0.28)"),
            width: 1.0,
            dash: &[4.0, 3.0],
            ..plain
        },
        Style::Body => Look {
            stroke: Some("#1b3a57"),
            fill: Some("#cfe1f2"),
            width: 1.6,
            ..plain
        },
        Style::BodyLabel => Look {
            stroke: None,
            fill: Some("#0d2236"),
            weight: "600",
            ..plain
        },
        Style::Spring => Look {
            stroke: Some("#333"),
            width: 1.6,
            ..plain
        },
        Style::Bushing => Look {
            stroke: Some("#6b4a12"),
            fill: Some("#f3dcae"),
            width: 1.3,
            ..plain
        },
        Style::Dashpot => Look {
            stroke: Some("#00664f"),
            fill: Some("#cdeee3"),
            width: 1.6,
            ..plain
        },
        Style::Ground => Look {
            stroke: Some("#555"),
            width: 1.0,
            ..plain
        },
        Style::Load => Look {
            stroke: Some("#8e2a6b"),
            fill: Some("#8e2a6b"),
            width: 2.0,
            ..plain
        },
        Style::LoadLabel => Look {
            stroke: None,
            fill: Some("#8e2a6b"),
            ..plain
        },
        Style::Output => Look {
            stroke: Some("#007a5a"),
            width: 1.4,
            ..plain
        },
        Style::OutputLabel => Look {
            stroke: None,
            fill: Some("#005e45"),
            ..plain
        },
        Style::ScaleBar => Look {
            stroke: Some("#222"),
            fill: Some("#222"),
            width: 1.5,
            ..plain
        },
        Style::Grid => Look {
            stroke: Some("rgba(27, 58, 87, 0.07)"),
            width: 1.0,
            ..plain
        },
        Style::GridAxis => Look {
            stroke: Some("rgba(27, 58, 87, 0.22)"),
            width: 1.0,
            ..plain
        },
        Style::Handle => Look {
            stroke: Some(SELECTED),
            fill: Some("#ffffff"),
            width: 1.6,
            ..plain
        },
        Style::Draft => Look {
            stroke: Some("#0072B2"),
            fill: Some("rgba(0, 114, 178, 0.10)"),
            width: 1.5,
            dash: &[6.0, 4.0],
            ..plain
        },
        Style::DraftLabel => Look {
            stroke: None,
            fill: Some("#0d2236"),
            ..plain
        },
        Style::Leader => Look {
            stroke: Some("#b3261e"),
            width: 1.4,
            dash: &[3.0, 3.0],
            ..plain
        },
        Style::ShareLabel => Look {
            stroke: None,
            fill: Some("#333"),
            weight: "600",
            ..plain
        },
    }
}

/// The average widths (ems) of the labels' characters in the fonts the view draws them with,
/// as this browser renders them: of the names and shares (semibold: a letter and digits, the
/// widest characters of names such as "b12", and "%") and of the points' labels (regular
/// words). The scene places its labels by them ([`crate::draw::scene::labels`]). `None`
/// without a 2-D context.
pub fn lettering(canvas: &HtmlCanvasElement) -> Option<Lettering> {
    let ctx = context(canvas).ok()?;
    let em = |style: Style, sample: &str| {
        ctx.set_font(&format!(
            "{} 100px system-ui, sans-serif",
            look(style).weight
        ));
        let width = ctx.measure_text(sample).ok()?.width();
        let em = width / (100.0 * sample.chars().count() as f64);
        (em.is_finite() && em > 0.2).then_some(em)
    };
    Some(Lettering {
        names: em(Style::BodyLabel, "b0123456789%")?,
        words: em(
            Style::OutputLabel,
            "frame (block top), damper mass — vertical",
        )?,
    })
}

/// The canvas's 2-D context.
pub fn context(canvas: &HtmlCanvasElement) -> Result<CanvasRenderingContext2d, JsValue> {
    canvas
        .get_context("2d")?
        .ok_or_else(|| JsValue::from_str("no 2-D canvas context"))?
        .dyn_into::<CanvasRenderingContext2d>()
        .map_err(|_| JsValue::from_str("not a 2-D canvas context"))
}

/// Draws `scene` on `canvas`, whose backing store is `dpr` times its CSS size `size`.
pub fn render(
    canvas: &HtmlCanvasElement,
    scene: &Scene,
    size: [f64; 2],
    dpr: f64,
    legibility: Legibility,
) -> Result<(), JsValue> {
    let ctx = context(canvas)?;
    ctx.set_transform(dpr, 0.0, 0.0, dpr, 0.0, 0.0)?;
    ctx.set_fill_style_str("#ffffff");
    ctx.fill_rect(0.0, 0.0, size[0], size[1]);
    ctx.set_line_join("round");
    ctx.set_line_cap("round");
    let mut dash: &[f64] = &[];
    ctx.set_line_dash(&js_sys::Array::new())?;
    let mut pen = Pen::new(&ctx);
    let items = &scene.items;
    let mut start = 0;
    while start < items.len() {
        let item = &items[start];
        if item.is_blank() {
            start += 1;
            continue;
        }
        let wanted = look(item.style).dash;
        if wanted != dash {
            let array = js_sys::Array::new();
            for d in wanted {
                array.push(&JsValue::from_f64(*d));
            }
            ctx.set_line_dash(&array)?;
            dash = wanted;
        }
        let end = run_end(items, start, shape);
        if end > start + 1 {
            draw_run(&mut pen, &items[start..end], legibility)?;
        } else {
            draw_item(&mut pen, item, legibility)?;
        }
        start = end;
    }
    Ok(())
}

/// Whether an item is a shape that a run may hold, and if so whether it is filled as well as
/// stroked ([`runs::shape`] with its style's look).
fn shape(item: &Item) -> Option<bool> {
    runs::shape(item, look(item.style).fill.is_some())
}

/// Draws a run of alike shapes ([`run_end`]; one shape alone too) as one path: filled once
/// if they are filled, then stroked once.
fn draw_run(pen: &mut Pen, run: &[Item], legibility: Legibility) -> Result<(), JsValue> {
    let ctx = pen.ctx;
    let first = &run[0];
    let stroke = outline(pen, first, legibility);
    ctx.begin_path();
    for item in run {
        match &item.prim {
            Prim::Polygon(points) => trace(ctx, points, true),
            Prim::Polyline(points) => trace(ctx, points, false),
            Prim::Segments(segments) => {
                for [a, b] in segments {
                    ctx.move_to(a[0], a[1]);
                    ctx.line_to(b[0], b[1]);
                }
            }
            Prim::Circle { centre, radius } => {
                let r = radius.max(0.5);
                ctx.move_to(centre[0] + r, centre[1]);
                ctx.arc(centre[0], centre[1], r, 0.0, std::f64::consts::TAU)?;
            }
            Prim::Arrow { .. } | Prim::Text { .. } => {}
        }
    }
    if shape(first) == Some(true)
        && let Some(fill) = look(first.style).fill
    {
        pen.fill(fill);
        ctx.fill();
    }
    if let Some(s) = stroke {
        pen.stroke(s);
        ctx.stroke();
    }
    Ok(())
}

/// Sets the pen's width for `item` and gives its stroke colour: its style's, widened by a
/// spring's strain-energy weight (the same width hit-testing uses), and the selection's
/// colour and width when it is selected.
fn outline(pen: &mut Pen, item: &Item, legibility: Legibility) -> Option<&'static str> {
    let l = look(item.style);
    let width = l.width + item.extra_width();
    pen.width(legibility.line * if item.selected { width + 1.5 } else { width });
    if item.selected {
        Some(SELECTED)
    } else {
        l.stroke
    }
}

/// Adds a line through `points` to the current path, closed if `closed`.
fn trace(ctx: &CanvasRenderingContext2d, points: &[[f64; 2]], closed: bool) {
    if let Some(first) = points.first() {
        ctx.move_to(first[0], first[1]);
        for p in &points[1..] {
            ctx.line_to(p[0], p[1]);
        }
        if closed {
            ctx.close_path();
        }
    }
}

/// The context's styles as this drawing last set them, so that each is set only when it
/// changes: the canvas parses every colour and font it is given, even the last one again, and
/// each crosses from WebAssembly as a new string.
struct Pen<'a> {
    ctx: &'a CanvasRenderingContext2d,
    fill: &'static str,
    stroke: &'static str,
    width: f64,
    font: String,
    align: &'static str,
}

impl<'a> Pen<'a> {
    fn new(ctx: &'a CanvasRenderingContext2d) -> Pen<'a> {
        ctx.set_text_baseline("middle");
        Pen {
            ctx,
            fill: "",
            stroke: "",
            width: f64::NAN,
            font: String::new(),
            align: "",
        }
    }

    fn fill(&mut self, colour: &'static str) {
        if self.fill != colour {
            self.ctx.set_fill_style_str(colour);
            self.fill = colour;
        }
    }

    fn stroke(&mut self, colour: &'static str) {
        if self.stroke != colour {
            self.ctx.set_stroke_style_str(colour);
            self.stroke = colour;
        }
    }

    fn width(&mut self, width: f64) {
        if self.width != width {
            self.ctx.set_line_width(width);
            self.width = width;
        }
    }

    fn font(&mut self, font: String) {
        if self.font != font {
            self.ctx.set_font(&font);
            self.font = font;
        }
    }

    fn align(&mut self, align: &'static str) {
        if self.align != align {
            self.ctx.set_text_align(align);
            self.align = align;
        }
    }
}

/// Draws one item: an arrow or a text here, a shape as a run of one ([`draw_run`]).
fn draw_item(pen: &mut Pen, item: &Item, legibility: Legibility) -> Result<(), JsValue> {
    let ctx = pen.ctx;
    let l = look(item.style);
    match &item.prim {
        Prim::Arrow { from, to } => {
            let s = outline(pen, item, legibility).unwrap_or("#222");
            ctx.begin_path();
            trace(ctx, &[*from, *to], false);
            pen.stroke(s);
            ctx.stroke();
            let (dx, dy) = (to[0] - from[0], to[1] - from[1]);
            let length = dx.hypot(dy).max(1e-9);
            let (ux, uy) = (dx / length, dy / length);
            let head = 9.0f64.min(0.6 * length);
            let base = [to[0] - ux * head, to[1] - uy * head];
            let wing = 0.45 * head;
            ctx.begin_path();
            trace(
                ctx,
                &[
                    *to,
                    [base[0] - uy * wing, base[1] + ux * wing],
                    [base[0] + uy * wing, base[1] - ux * wing],
                ],
                true,
            );
            pen.fill(s);
            ctx.fill();
        }
        Prim::Text { at, text, align } => {
            let px = font_px(item.style, legibility.text_px);
            pen.font(format!("{} {px:.1}px system-ui, sans-serif", l.weight));
            pen.align(match align {
                Align::Centre => "center",
                Align::Left => "left",
                Align::Right => "right",
            });
            if item.style == Style::DraftLabel {
                // The drag's read-out on a card of its own: it passes over the parts' names,
                // whose halos would let the two texts run into one.
                let width = ctx.measure_text(text)?.width();
                let left = match align {
                    Align::Centre => at[0] - 0.5 * width,
                    Align::Left => at[0],
                    Align::Right => at[0] - width,
                };
                pen.fill("rgba(255, 255, 255, 0.94)");
                ctx.fill_rect(left - 4.0, at[1] - 0.7 * px, width + 8.0, 1.4 * px);
                pen.width(1.0);
                pen.stroke("rgba(13, 34, 54, 0.35)");
                ctx.stroke_rect(left - 4.0, at[1] - 0.7 * px, width + 8.0, 1.4 * px);
            } else if haloed(item.style) {
                // A halo keeps the name readable over springs and outlines.
                pen.width(3.0);
                pen.stroke("rgba(255, 255, 255, 0.85)");
                ctx.stroke_text(text, at[0], at[1])?;
            }
            pen.fill(if item.selected {
                "#9a5b00"
            } else {
                l.fill.unwrap_or("#222")
            });
            ctx.fill_text(text, at[0], at[1])?;
        }
        Prim::Polygon(_) | Prim::Polyline(_) | Prim::Segments(_) | Prim::Circle { .. } => {
            draw_run(pen, std::slice::from_ref(item), legibility)?;
        }
    }
    Ok(())
}

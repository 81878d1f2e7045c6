//! The charts' plotters backend: a canvas 2-D context that is told a style only when it
//! changes, and that measures text on the canvas.
//!
//! Both matter while a part is dragged and the chart is redrawn every frame. Plotters' own
//! web backend measures each tick label by adding a span to the page and reading its size,
//! which makes the browser lay out the whole page (the 90-row mode table of a 30-body chain
//! included) once per label; and the canvas parses every font and colour string it is given,
//! even one equal to the last. Here a label is measured by `measureText`, and the font, the
//! colours, the line width and the text alignment are set only when they differ from what the
//! context already has. Consecutive lines of one style (the dashes of a marker, the grid) are
//! stroked as one path.

use std::cell::RefCell;

use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
    FontTransform,
};
use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

/// A chart's canvas as a plotters backend.
pub struct PlotCanvas {
    canvas: HtmlCanvasElement,
    ctx: CanvasRenderingContext2d,
    /// What the context was last told (`None`: not yet, by this backend).
    state: RefCell<State>,
}

#[derive(Default)]
struct State {
    font: Option<String>,
    fill: Option<Colour>,
    stroke: Option<Colour>,
    line_width: Option<u32>,
    align: Option<&'static str>,
    baseline: Option<&'static str>,
    /// Lines added to the current path and not yet stroked (in the stroke style above).
    open_lines: bool,
}

/// A colour as the canvas takes it, comparable.
#[derive(Clone, Copy, PartialEq)]
struct Colour((u8, u8, u8), u64);

impl Colour {
    fn of(c: BackendColor) -> Colour {
        Colour(c.rgb, c.alpha.to_bits())
    }

    fn css(self) -> String {
        let ((r, g, b), alpha) = (self.0, f64::from_bits(self.1));
        if alpha >= 1.0 {
            format!("#{r:02x}{g:02x}{b:02x}")
        } else {
            format!("rgba({r},{g},{b},{alpha})")
        }
    }
}

/// The error plotters reports for a failed canvas call.
#[derive(Debug)]
pub struct CanvasError;

impl std::fmt::Display for CanvasError {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("the canvas refused a drawing call")
    }
}

impl std::error::Error for CanvasError {}

type Result = std::result::Result<(), DrawingErrorKind<CanvasError>>;

fn failed<T>(_: T) -> DrawingErrorKind<CanvasError> {
    DrawingErrorKind::DrawingError(CanvasError)
}

impl PlotCanvas {
    /// The backend of `canvas`, or `None` if it has no 2-D context.
    pub fn new(canvas: &HtmlCanvasElement) -> Option<PlotCanvas> {
        let ctx = canvas.get_context("2d").ok()??.dyn_into().ok()?;
        Some(PlotCanvas {
            canvas: canvas.clone(),
            ctx,
            state: RefCell::default(),
        })
    }

    /// Strokes the lines drawn since the last flush: before anything else is drawn, or the
    /// stroke style changes.
    fn flush(&self) {
        let mut s = self.state.borrow_mut();
        if std::mem::take(&mut s.open_lines) {
            self.ctx.stroke();
        }
    }

    fn fill(&self, c: BackendColor) {
        self.flush();
        let c = Colour::of(c);
        let mut s = self.state.borrow_mut();
        if s.fill != Some(c) {
            self.ctx.set_fill_style_str(&c.css());
            s.fill = Some(c);
        }
    }

    fn stroke(&self, style: &impl BackendStyle) {
        let c = Colour::of(style.color());
        let width = style.stroke_width();
        {
            let s = self.state.borrow();
            if s.open_lines && (s.stroke != Some(c) || s.line_width != Some(width)) {
                drop(s);
                self.flush();
            }
        }
        let mut s = self.state.borrow_mut();
        if s.stroke != Some(c) {
            self.ctx.set_stroke_style_str(&c.css());
            s.stroke = Some(c);
        }
        if s.line_width != Some(width) {
            self.ctx.set_line_width(f64::from(width));
            s.line_width = Some(width);
        }
    }

    fn font(&self, style: &impl BackendTextStyle) {
        self.flush();
        let font = format!(
            "{} {}px {}",
            style.style().as_str(),
            style.size(),
            style.family().as_str()
        );
        let mut s = self.state.borrow_mut();
        if s.font.as_deref() != Some(font.as_str()) {
            self.ctx.set_font(&font);
            s.font = Some(font);
        }
    }

    fn text_anchor(&self, style: &impl BackendTextStyle) {
        let anchor = style.anchor();
        let baseline = match anchor.v_pos {
            VPos::Top => "top",
            VPos::Center => "middle",
            VPos::Bottom => "bottom",
        };
        let align = match anchor.h_pos {
            HPos::Left => "start",
            HPos::Right => "end",
            HPos::Center => "center",
        };
        let mut s = self.state.borrow_mut();
        if s.baseline != Some(baseline) {
            self.ctx.set_text_baseline(baseline);
            s.baseline = Some(baseline);
        }
        if s.align != Some(align) {
            self.ctx.set_text_align(align);
            s.align = Some(align);
        }
    }
}

impl Drop for PlotCanvas {
    fn drop(&mut self) {
        self.flush();
    }
}

/// Moves a horizontal or vertical line onto the middle of a pixel row or column, so that a
/// one-pixel line is sharp rather than two blurred half-pixels.
fn on_pixel(from: BackendCoord, to: BackendCoord) -> ((f64, f64), (f64, f64)) {
    let (mut a, mut b) = (
        (f64::from(from.0), f64::from(from.1)),
        (f64::from(to.0), f64::from(to.1)),
    );
    if from.0 == to.0 {
        a.0 -= 0.5;
        b.0 -= 0.5;
    }
    if from.1 == to.1 {
        a.1 -= 0.5;
        b.1 -= 0.5;
    }
    (a, b)
}

impl DrawingBackend for PlotCanvas {
    type ErrorType = CanvasError;

    fn get_size(&self) -> (u32, u32) {
        (self.canvas.width(), self.canvas.height())
    }

    fn ensure_prepared(&mut self) -> Result {
        Ok(())
    }

    fn present(&mut self) -> Result {
        self.flush();
        Ok(())
    }

    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Result {
        if color.alpha == 0.0 {
            return Ok(());
        }
        self.fill(color);
        self.ctx
            .fill_rect(f64::from(point.0), f64::from(point.1), 1.0, 1.0);
        Ok(())
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        let (a, b) = on_pixel(from, to);
        self.stroke(style);
        let mut s = self.state.borrow_mut();
        if !s.open_lines {
            self.ctx.begin_path();
            s.open_lines = true;
        }
        self.ctx.move_to(a.0, a.1);
        self.ctx.line_to(b.0, b.1);
        Ok(())
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        let (x, y) = (f64::from(upper_left.0), f64::from(upper_left.1));
        let (w, h) = (
            f64::from(bottom_right.0 - upper_left.0),
            f64::from(bottom_right.1 - upper_left.1),
        );
        if fill {
            self.fill(style.color());
            self.ctx.fill_rect(x, y, w, h);
        } else {
            self.stroke(style);
            self.flush();
            self.ctx.stroke_rect(x, y, w, h);
        }
        Ok(())
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        let mut path = path.into_iter();
        let Some(start) = path.next() else {
            return Ok(());
        };
        self.stroke(style);
        self.flush();
        self.ctx.begin_path();
        self.ctx.move_to(f64::from(start.0), f64::from(start.1));
        for p in path {
            self.ctx.line_to(f64::from(p.0), f64::from(p.1));
        }
        self.ctx.stroke();
        Ok(())
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        let mut path = path.into_iter();
        let Some(start) = path.next() else {
            return Ok(());
        };
        self.fill(style.color());
        self.ctx.begin_path();
        self.ctx.move_to(f64::from(start.0), f64::from(start.1));
        for p in path {
            self.ctx.line_to(f64::from(p.0), f64::from(p.1));
        }
        self.ctx.close_path();
        self.ctx.fill();
        Ok(())
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        if fill {
            self.fill(style.color());
        } else {
            self.stroke(style);
            self.flush();
        }
        self.ctx.begin_path();
        self.ctx
            .arc(
                f64::from(center.0),
                f64::from(center.1),
                f64::from(radius),
                0.0,
                std::f64::consts::TAU,
            )
            .map_err(failed)?;
        if fill {
            self.ctx.fill();
        } else {
            self.ctx.stroke();
        }
        Ok(())
    }

    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result {
        let colour = style.color();
        if colour.alpha == 0.0 {
            return Ok(());
        }
        let turn = match style.transform() {
            FontTransform::None => 0.0,
            FontTransform::Rotate90 => 0.25,
            FontTransform::Rotate180 => 0.5,
            FontTransform::Rotate270 => 0.75,
        } * std::f64::consts::TAU;
        // The styles first: a turned label's `restore` then returns to them.
        self.fill(colour);
        self.font(style);
        self.text_anchor(style);
        let (x, y) = (f64::from(pos.0), f64::from(pos.1));
        if turn == 0.0 {
            return self.ctx.fill_text(text, x, y).map_err(failed);
        }
        self.ctx.save();
        let drawn = self
            .ctx
            .translate(x, y)
            .and_then(|_| self.ctx.rotate(turn))
            .and_then(|_| self.ctx.fill_text(text, 0.0, 0.0));
        self.ctx.restore();
        drawn.map_err(failed)
    }

    /// The label's width as the canvas measures it, and the height of the font's ascent and
    /// descent (what a line of it takes).
    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> std::result::Result<(u32, u32), DrawingErrorKind<CanvasError>> {
        self.font(style);
        let m = self.ctx.measure_text(text).map_err(failed)?;
        let height = m.font_bounding_box_ascent() + m.font_bounding_box_descent();
        // A browser without the font's bounding box (before 2023) reports 0: a line of the
        // font is then about 1.2 of its size.
        let height = if height > 0.0 {
            height
        } else {
            1.2 * style.size()
        };
        Ok((m.width().ceil() as u32, height.ceil() as u32))
    }
}

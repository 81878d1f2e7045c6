//! Draws a run-up with plotters, as the frequency-response chart is drawn ([`super::chart`]):
//! the envelope of one output's response against the instantaneous speed, over the
//! steady-state amplitude of the same output (the limit of a slow sweep).

use super::plot_canvas::PlotCanvas;
use plotters::prelude::*;
use web_sys::HtmlCanvasElement;

use super::chart::colour;
use super::format::{sig, with_unit};

/// Draws the steady-state curve (grey, broad) and the run-up's envelope (in the output's
/// colour) over speed (Hz); `unit` labels the amplitude axis, `dpr` is the backing store's
/// pixels per CSS pixel.
pub fn draw_runup(
    canvas: &HtmlCanvasElement,
    steady: &[(f64, f64)],
    envelope: &[(f64, f64)],
    unit: &str,
    dpr: f64,
    legibility: super::canvas::Legibility,
) -> Result<(), String> {
    let backend = PlotCanvas::new(canvas).ok_or("the canvas has no 2-D context")?;
    let root = backend.into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let px = |v: f64| (v * dpr).round() as i32;
    let font = |size: f64| super::chart::font_px(super::chart::scaled(size, legibility), dpr);
    let area = |v: f64| px(super::chart::scaled(v, legibility));
    let tick = super::chart::scaled(11.0, legibility);
    let all = || steady.iter().chain(envelope);
    let (f0, f1) = all().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
        (a.min(p.0), b.max(p.0))
    });
    let top = all().map(|p| p.1).fold(0.0, f64::max);
    if !(f0 < f1 && top > 0.0 && top.is_finite()) {
        return Err("nothing to draw".to_owned());
    }
    let mut chart = ChartBuilder::on(&root)
        .margin_top(px(10.0))
        .margin_right(px(16.0))
        .margin_left(px(6.0))
        .x_label_area_size(area(36.0))
        .y_label_area_size(area(74.0))
        .build_cartesian_2d(f0..f1, 0.0..top * 1.08)
        .map_err(|e| e.to_string())?;
    let (plot_w, plot_h) = chart.plotting_area().dim_in_pixel();
    let y_label = |v: &f64| with_unit(*v, unit);
    chart
        .configure_mesh()
        .x_labels(super::chart::tick_count(
            f64::from(plot_w),
            dpr,
            5.0 * tick,
            10,
        ))
        .x_label_formatter(&|v| sig(*v, 3))
        .y_labels(super::chart::tick_count(
            f64::from(plot_h),
            dpr,
            2.2 * tick,
            5,
        ))
        .y_label_formatter(&y_label)
        .x_desc("speed (Hz)")
        .axis_desc_style(font(12.0))
        .label_style(font(11.0))
        .light_line_style(RGBColor(236, 236, 236))
        .bold_line_style(RGBColor(215, 215, 215))
        .draw()
        .map_err(|e| e.to_string())?;
    let line = |color: RGBAColor, width: f64| ShapeStyle {
        color,
        filled: false,
        stroke_width: px(width) as u32,
    };
    chart
        .draw_series(LineSeries::new(
            steady.iter().copied(),
            line(RGBColor(120, 120, 120).mix(0.5), 4.0),
        ))
        .map_err(|e| e.to_string())?;
    chart
        .draw_series(LineSeries::new(
            envelope.iter().copied(),
            line(colour(1).to_rgba(), 2.0),
        ))
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
}

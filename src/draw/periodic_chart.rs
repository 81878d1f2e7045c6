//! Draws a periodic load with plotters, as the frequency-response chart is drawn
//! ([`super::chart`]): a bar chart of the load's harmonics (amplitude per order, its phase
//! written on the bar), and one period of an output's response with its static part and each
//! harmonic part drawn thin under the sum (physics.md § 7). An order has one colour in both.

use plotters::prelude::*;

use super::canvas::Legibility;
use super::plot_canvas::PlotCanvas;
use plotters::series::DashedLineSeries;
use web_sys::HtmlCanvasElement;

use super::chart::colour;
use super::format::{sig, with_unit};
use super::periodic::{LoadHarmonic, OutputPeriod};

fn area(
    canvas: &HtmlCanvasElement,
) -> Result<DrawingArea<PlotCanvas, plotters::coord::Shift>, String> {
    let backend = PlotCanvas::new(canvas).ok_or("the canvas has no 2-D context")?;
    let root = backend.into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    Ok(root)
}

/// The sum of the parts.
const INK: RGBColor = RGBColor(20, 32, 43);

/// An order's colour in both charts: grey for the static part, then the chart's curve colours
/// (so that a bar and the response part it drives match).
pub fn order_colour(order: u32) -> RGBColor {
    match order {
        0 => RGBColor(120, 120, 120),
        n => colour(n as usize - 1),
    }
}

/// The components of a load term, their names and units, as the bars group them.
const COMPONENTS: [(&str, &str); 3] = [("Fx", "N"), ("Fy", "N"), ("Mz", "N·m")];

/// Draws the harmonics of the periodic loads: for each order a bar per nonzero component (Fx
/// and Fy in N above, Mz in N·m below when there is one), its phase written over it (the
/// static part's sign instead). `dpr` is the backing store's pixels per CSS pixel.
pub fn draw_harmonics(
    canvas: &HtmlCanvasElement,
    bars: &[LoadHarmonic],
    dpr: f64,
    legibility: Legibility,
) -> Result<(), String> {
    let root = area(canvas)?;
    let px = |v: f64| (v * dpr).round() as i32;
    let font = |size: f64| super::chart::font_px(super::chart::scaled(size, legibility), dpr);
    // The label areas grow with the text (large text for the back of a lecture hall).
    let area = |v: f64| px(super::chart::scaled(v, legibility));
    let tick = super::chart::scaled(11.0, legibility);
    let present: Vec<usize> = (0..3)
        .filter(|&c| bars.iter().any(|b| b.force[c].amplitude > 0.0))
        .collect();
    let forces: Vec<usize> = present.iter().copied().filter(|&c| c < 2).collect();
    let moments: Vec<usize> = present.iter().copied().filter(|&c| c == 2).collect();
    let top = bars.iter().map(|b| b.order).max().unwrap_or(0) as f64;
    let (_, height) = root.dim_in_pixel();
    let panels = match (forces.is_empty(), moments.is_empty()) {
        (false, false) => {
            let (a, b) = root.split_vertically((height as f64 * 0.56) as i32);
            vec![(a, forces), (b, moments)]
        }
        (true, false) => vec![(root.clone(), moments)],
        _ => vec![(root.clone(), forces)],
    };
    let last = panels.len() - 1;
    for (k, (panel, components)) in panels.into_iter().enumerate() {
        let largest = bars
            .iter()
            .flat_map(|b| components.iter().map(|&c| b.force[c].amplitude))
            .fold(0.0, f64::max)
            .max(f64::MIN_POSITIVE);
        let unit = COMPONENTS[components[0]].1;
        let x_area = if k == last { area(36.0) } else { px(4.0) };
        // Each bar's label stands over it: room above the tallest bar for a line of text.
        let label_px = super::chart::scaled(10.5, legibility) * dpr;
        let plot_px = f64::from(panel.dim_in_pixel().1) - f64::from(px(12.0) + x_area);
        let headroom = label_headroom(label_px, plot_px);
        let mut chart = ChartBuilder::on(&panel)
            .margin_top(px(12.0))
            .margin_right(px(16.0))
            .margin_left(px(6.0))
            .x_label_area_size(x_area)
            .y_label_area_size(area(74.0))
            .build_cartesian_2d(-0.5..top + 0.5, 0.0..largest * (1.0 + headroom))
            .map_err(|e| e.to_string())?;
        let plot_h = chart.plotting_area().dim_in_pixel().1;
        let order_label = |v: &f64| {
            let n = v.round();
            match ((v - n).abs() < 1e-6, n) {
                (false, _) => String::new(),
                (true, 0.0) => "static".to_owned(),
                (true, n) => format!("{n}×"),
            }
        };
        let y_label = |v: &f64| with_unit(*v, unit);
        let caption = if unit == "N" { "force" } else { "moment" };
        chart
            .configure_mesh()
            .x_labels(if k == last { top as usize + 1 } else { 0 })
            .x_label_formatter(&order_label)
            .y_labels(super::chart::tick_count(
                f64::from(plot_h),
                dpr,
                2.2 * tick,
                5,
            ))
            .y_label_formatter(&y_label)
            .y_desc(caption)
            .x_desc(if k == last {
                "order n (frequency n × the base)"
            } else {
                ""
            })
            .axis_desc_style(font(12.0))
            .label_style(font(11.0))
            .light_line_style(RGBColor(236, 236, 236))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()
            .map_err(|e| e.to_string())?;
        let width = 0.7 / components.len() as f64;
        for b in bars {
            for (slot, &c) in components.iter().enumerate() {
                let p = b.force[c];
                if p.amplitude == 0.0 {
                    continue;
                }
                let x0 = b.order as f64 - 0.35 + slot as f64 * width;
                let fill = order_colour(b.order).mix(0.85).filled();
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(x0, 0.0), (x0 + width * 0.92, p.amplitude)],
                        fill,
                    )))
                    .map_err(|e| e.to_string())?;
                // The static part's sign (its phase is 0 or 180°), else the phase.
                let text = if b.order == 0 {
                    let signed = if p.phase_deg == 0.0 {
                        p.amplitude
                    } else {
                        -p.amplitude
                    };
                    format!(
                        "{} = {}",
                        COMPONENTS[c].0,
                        with_unit(signed, COMPONENTS[c].1)
                    )
                } else {
                    format!("{} {}°", COMPONENTS[c].0, sig(p.phase_deg, 3))
                };
                use plotters::style::text_anchor::{HPos, Pos, VPos};
                let style = TextStyle::from(font(10.5))
                    .color(&RGBColor(60, 60, 60))
                    .pos(Pos::new(HPos::Center, VPos::Bottom));
                let gap = 0.25 * label_px / plot_px.max(1.0) * largest * (1.0 + headroom);
                chart
                    .draw_series(std::iter::once(Text::new(
                        text,
                        (x0 + width * 0.46, p.amplitude + gap),
                        style,
                    )))
                    .map_err(|e| e.to_string())?;
            }
        }
    }
    root.present().map_err(|e| e.to_string())
}

/// The room over the tallest bar, as a fraction of its height, that a bar's label of
/// `label_px` needs (with a quarter line above and below it) in a plot `plot_px` tall: at
/// least a fifth; more in a short panel (the moments' under the forces'), where a fifth of the
/// bar would cut the label.
fn label_headroom(label_px: f64, plot_px: f64) -> f64 {
    let line = 1.5 * label_px;
    if plot_px <= 2.0 * line {
        return 1.0;
    }
    (line / (plot_px - line)).max(0.2)
}

/// Draws one period of `period`: the total response thick, over the static part (grey,
/// dashed) and each harmonic part (thin, dashed, in its order's colour). Fails when the
/// response is unbounded (an undamped mode at a harmonic): there is nothing finite to draw.
pub fn draw_period(
    canvas: &HtmlCanvasElement,
    period: &OutputPeriod,
    dpr: f64,
    legibility: Legibility,
) -> Result<(), String> {
    let (lo, hi) = period.range().ok_or("the response is unbounded")?;
    let total = period.total.as_ref().ok_or("the response is unbounded")?;
    let root = area(canvas)?;
    let px = |v: f64| (v * dpr).round() as i32;
    let font = |size: f64| super::chart::font_px(super::chart::scaled(size, legibility), dpr);
    let area = |v: f64| px(super::chart::scaled(v, legibility));
    let tick = super::chart::scaled(11.0, legibility);
    let ms: Vec<f64> = period.times.iter().map(|t| t * 1e3).collect();
    let (t0, t1) = (
        ms.first().copied().unwrap_or(0.0),
        ms.last().copied().unwrap_or(1.0),
    );
    let pad = 0.08 * (hi - lo).max(f64::MIN_POSITIVE);
    let mut chart = ChartBuilder::on(&root)
        .margin_top(px(10.0))
        .margin_right(px(16.0))
        .margin_left(px(6.0))
        .x_label_area_size(area(36.0))
        .y_label_area_size(area(74.0))
        .build_cartesian_2d(t0..t1, lo - pad..hi + pad)
        .map_err(|e| e.to_string())?;
    let (plot_w, plot_h) = chart.plotting_area().dim_in_pixel();
    let unit = period.unit;
    let y_label = |v: &f64| with_unit(*v, unit);
    chart
        .configure_mesh()
        .x_labels(super::chart::tick_count(
            f64::from(plot_w),
            dpr,
            5.0 * tick,
            8,
        ))
        .x_label_formatter(&|v| sig(*v, 3))
        .y_labels(super::chart::tick_count(
            f64::from(plot_h),
            dpr,
            2.2 * tick,
            6,
        ))
        .y_label_formatter(&y_label)
        .y_desc(format!("{} ({unit})", period.label))
        .x_desc("time over one period (ms)")
        .axis_desc_style(font(12.0))
        .label_style(font(11.0))
        .light_line_style(RGBColor(236, 236, 236))
        .bold_line_style(RGBColor(215, 215, 215))
        .draw()
        .map_err(|e| e.to_string())?;
    let thin = |color: RGBAColor, width: f64| ShapeStyle {
        color,
        filled: false,
        stroke_width: px(width) as u32,
    };
    chart
        .draw_series(DashedLineSeries::new(
            vec![(t0, period.static_part), (t1, period.static_part)],
            px(6.0),
            px(4.0),
            thin(order_colour(0).to_rgba(), 1.5),
        ))
        .map_err(|e| e.to_string())?;
    for part in &period.parts {
        if let Some(values) = &part.values {
            let points: Vec<(f64, f64)> = ms.iter().copied().zip(values.iter().copied()).collect();
            chart
                .draw_series(DashedLineSeries::new(
                    points,
                    px(5.0),
                    px(3.0),
                    thin(order_colour(part.order).to_rgba(), 1.3),
                ))
                .map_err(|e| e.to_string())?;
        }
    }
    let points: Vec<(f64, f64)> = ms.iter().copied().zip(total.iter().copied()).collect();
    chart
        .draw_series(LineSeries::new(points, thin(INK.to_rgba(), 2.5)))
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    // The page's charts (wasm32 only): these run in Node, with the wasm tests.
    #[wasm_bindgen_test]
    fn a_bar_label_has_room_over_the_tallest_bar() {
        for label in [10.5, 13.0, 21.0, 26.0] {
            for plot in [30.0, 40.0, 60.0, 150.0, 400.0] {
                let h = label_headroom(label, plot);
                // Pixels between the tallest bar's top and the plot's top: a gap of a quarter
                // line and the line itself fit (or the bar takes at most half a tiny plot).
                let room = plot * h / (1.0 + h);
                assert!(
                    room >= 1.25 * label || h == 1.0,
                    "{label} px label, {plot} px plot: {room} px"
                );
                assert!(h >= 0.2);
            }
        }
        // A tall plot keeps the bars at five sixths of it, as before.
        assert_eq!(label_headroom(10.5, 400.0), 0.2);
    }
}

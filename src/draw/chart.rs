//! Draws [`ChartData`] on a canvas with plotters: amplitude (log or linear) above, on one panel
//! for translations and one for rotations when both are shown, phase below,
//! a shared frequency axis, dashed markers at the natural frequencies, dotted ones at a periodic
//! load's harmonic frequencies, the excitation-frequency cursor, and a mark on every clipped
//! point. Curves differ by dash as well as colour.
//! Returns the plotting area's geometry so that a pointer can drag the cursor.

use super::plot_canvas::PlotCanvas;
use plotters::prelude::*;
use plotters::series::DashedLineSeries;
use web_sys::HtmlCanvasElement;

use super::canvas::Legibility;
use super::chart_data::{ChartData, ChartGeometry, Curve, Role};
use super::format::with_unit;

pub use super::chart_data::CURVE_COLOURS;
/// Dash pattern per curve (dash, gap) in CSS px; (0, 0) is solid.
pub const CURVE_DASHES: [(u32, u32); 6] = [(0, 0), (9, 5), (2, 4), (14, 4), (5, 3), (1, 7)];

pub(crate) fn colour(index: usize) -> RGBColor {
    let (r, g, b) = CURVE_COLOURS[index % CURVE_COLOURS.len()];
    RGBColor(r, g, b)
}

/// Draws the chart; `dpr` is the canvas backing store's pixels per CSS pixel, `legibility`
/// the page's text size and line weight (larger for the back of a lecture hall).
pub fn draw(
    canvas: &HtmlCanvasElement,
    data: &ChartData,
    dpr: f64,
    legibility: Legibility,
) -> Result<ChartGeometry, String> {
    let backend = PlotCanvas::new(canvas).ok_or("the chart canvas has no 2-D context")?;
    let root = backend.into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let px = |v: f64| (v * dpr).round() as i32;
    let line = |v: f64| ((v * legibility.line * dpr).round() as u32).max(1);
    let text_px = legibility.text_px;
    let font = |size: f64| font_px(size, dpr);
    let (tick, caption) = (font(text_px), font(1.05 * text_px));
    // Room for the amplitude ticks ("127.8 µm").
    let y_area = px(4.4 * text_px + 8.0);
    let (_, height) = root.dim_in_pixel();
    // Amplitude panels above (translations, then rotations), the phase below.
    let n = data.panels.len().max(1);
    let phase_share = if n > 1 { 0.3 } else { 0.34 };
    // The phase panel keeps room for its three half-turn ticks and the frequency axis under
    // it (large text on a short chart would otherwise stack "180°", "0°" and "-180°").
    let phase_px = (height as f64 * phase_share)
        .max(f64::from(px(7.5 * text_px)))
        .min(0.5 * height as f64);
    let amp_height = (height as f64 - phase_px) as i32;
    let (upper, lower) = root.split_vertically(amp_height);
    let areas = if n > 1 {
        let (a, b) = upper.split_vertically((amp_height as f64 * 0.55) as i32);
        vec![a, b]
    } else {
        vec![upper]
    };
    let (f0, f1) = data.f_range;
    let log = data.log;
    let cursor = ShapeStyle {
        color: RGBColor(17, 17, 17).to_rgba(),
        filled: false,
        stroke_width: line(1.5),
    };
    let mut x_px = None;
    for (at, area) in areas.iter().enumerate() {
        let Some(panel) = data.panels.get(at) else {
            continue;
        };
        let to_y = |a: f64| {
            if log {
                a.max(panel.y_range.0).log10()
            } else {
                a
            }
        };
        let (y0, y1) = (to_y(panel.y_range.0), to_y(panel.y_range.1));
        let mut amp = ChartBuilder::on(area)
            .margin_top(px(if at == 0 {
                0.9 * text_px
            } else {
                0.4 * text_px
            }))
            .margin_right(px(16.0))
            .margin_left(px(6.0))
            .x_label_area_size(px(4.0))
            .y_label_area_size(y_area)
            .build_cartesian_2d(f0..f1, y0..y1)
            .map_err(|e| e.to_string())?;
        let unit = panel.unit;
        // A tick within half a line of the panel's foot is not labelled: its label would run
        // into the panel below (the phase's 180°, or the rotations' top tick).
        let (xs, ys) = amp.plotting_area().get_pixel_range();
        let foot = 0.6 * text_px * dpr * (y1 - y0) / f64::from((ys.end - ys.start).max(1));
        let y_format = |v: &f64| -> String {
            if *v < y0 + foot {
                String::new()
            } else if log {
                let rounded = v.round();
                if (v - rounded).abs() < 1e-6 {
                    with_unit(10f64.powf(rounded), unit)
                } else {
                    String::new()
                }
            } else {
                with_unit(*v, unit)
            }
        };
        let decades = ((y1 - y0).ceil() as usize).clamp(2, 12);
        // Fewer ticks on a short panel, so that large text never collides: plotters' step for
        // at most `room` ticks puts them at least the plot's height / `room` apart, here 1.5
        // lines (a log axis of a few decades keeps every other decade rather than one).
        let room = (f64::from(ys.end - ys.start) / dpr / (1.5 * text_px)).floor() as usize;
        // A panel of nothing but zeros has no scale to read (its range is a placeholder).
        amp.configure_mesh()
            .x_labels(0)
            .y_labels(if panel.silent {
                0
            } else if log {
                (decades + 1).min(room.max(2))
            } else {
                6.min(room.max(2))
            })
            .y_label_formatter(&y_format)
            .label_style(tick.clone())
            .light_line_style(RGBColor(236, 236, 236))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()
            .map_err(|e| e.to_string())?;
        if let Some((a, b)) = data.band {
            // The band where the dynamic damper at least halves the response.
            let fill = RGBColor(0, 158, 115).mix(0.13).filled();
            amp.draw_series(std::iter::once(Rectangle::new([(a, y0), (b, y1)], fill)))
                .map_err(|e| e.to_string())?;
        }
        // Marker labels that would overlap the one before are left out (a 30-body chain has
        // 90 natural frequencies in a few hundred pixels); the hover note names any marker.
        // About 0.6 of the font size per character, and a gap; the first panel's labels
        // start after its caption, which shares their line.
        let text_width = |chars: usize, size: f64| (0.6 * size * dpr * chars as f64).round() as i32;
        // The panel's caption goes in its top left, on a light ground of its own; where that
        // ground would hide a peak (a short panel's top left is where an output's first
        // resonance reaches) it goes to the top right if the curves leave that corner free,
        // else it is drawn without its ground so that the curve stays in sight. Chosen here,
        // so that the markers' labels, which share its line, keep off it.
        use plotters::style::text_anchor::{HPos, Pos, VPos};
        let caption_style = TextStyle::from(caption.clone())
            .color(&RGBColor(60, 60, 60))
            .pos(Pos::new(HPos::Left, VPos::Top));
        let caption_size = root
            .estimate_text_size(&panel.y_label, &caption_style)
            .ok()
            .map(|(w, h)| (w as i32, h as i32));
        let mut caption_at = (xs.start + px(6.0), ys.start + px(2.0));
        let mut ground = true;
        if let Some((w, h)) = caption_size {
            let drawn: Vec<(i32, i32)> = data
                .curves
                .iter()
                .filter(|c| c.panel == at)
                .flat_map(|c| &c.points)
                .map(|p| amp.backend_coord(&(p.f_hz, to_y(p.amplitude))))
                .collect();
            (caption_at.0, ground) = caption_corner(
                &drawn,
                (caption_at.0, xs.end - px(6.0)),
                caption_at.1,
                (w, h),
                px(2.0),
            );
        }
        let caption_w = caption_size.map_or_else(
            || text_width(panel.y_label.chars().count(), 1.05 * text_px),
            |(w, _)| w,
        );
        let left_caption = caption_at.0 < xs.start + px(10.0);
        let mut label_from = if left_caption {
            caption_at.0 + caption_w + px(4.0)
        } else {
            xs.start
        };
        let label_until = if left_caption {
            i32::MAX
        } else {
            caption_at.0 - px(4.0)
        };
        // A marker within 3 px of the one drawn before adds nothing to see (the 500-body chain
        // has 1500 natural frequencies across a few hundred pixels, and their dashes took
        // a second to draw): it is left out, its frequency is in the table.
        let mut drawn_at: Option<i32> = None;
        for &(mode, f) in &data.markers {
            let x = amp.backend_coord(&(f, y1)).0;
            if drawn_at.is_some_and(|d| (x - d).abs() < px(3.0)) {
                continue;
            }
            drawn_at = Some(x);
            let style = ShapeStyle {
                color: RGBColor(120, 120, 120).to_rgba(),
                filled: false,
                stroke_width: line(1.0),
            };
            amp.draw_series(DashedLineSeries::new(
                vec![(f, y0), (f, y1)],
                px(4.0),
                px(4.0),
                style,
            ))
            .map_err(|e| e.to_string())?;
            let label = format!("f{mode}");
            if at == 0 && x >= label_from && x + text_width(label.len(), text_px) <= label_until {
                // Half a letter's height apart at least: "f2 f64 f125" ran into one word.
                label_from = x + text_width(label.len(), text_px) + px(4.0_f64.max(0.6 * text_px));
                amp.draw_series(std::iter::once(Text::new(
                    label,
                    (f, y1),
                    tick.clone().color(&RGBColor(90, 90, 90)),
                )))
                .map_err(|e| e.to_string())?;
            }
        }
        // The periodic load's harmonic frequencies, dotted in the loads' colour, labelled
        // `n×` at the foot (the curves are the response to the harmonic loads; these mark
        // where the periodic load drives).
        for m in &data.harmonic_markers {
            let purple = RGBColor(142, 42, 107);
            let style = ShapeStyle {
                color: purple.mix(0.8),
                filled: false,
                stroke_width: line(1.5),
            };
            amp.draw_series(DashedLineSeries::new(
                vec![(m.frequency_hz, y0), (m.frequency_hz, y1)],
                px(2.0),
                px(3.0),
                style,
            ))
            .map_err(|e| e.to_string())?;
            if at == 0 {
                amp.draw_series(std::iter::once(Text::new(
                    format!("{}×", m.order),
                    (m.frequency_hz, y0 + 0.1 * (y1 - y0)),
                    tick.clone().color(&purple),
                )))
                .map_err(|e| e.to_string())?;
            }
        }
        for curve in data.curves.iter().filter(|c| c.panel == at) {
            // On a log axis a run of exact zeros (a motion the load does not excite) is left
            // out, not drawn along the axis's foot as if it were a small value.
            let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
            for p in &curve.points {
                if log && p.amplitude <= 0.0 {
                    runs.push(Vec::new());
                } else if let Some(run) = runs.last_mut() {
                    run.push((p.f_hz, to_y(p.amplitude)));
                }
            }
            for run in runs.into_iter().filter(|r| r.len() > 1) {
                draw_line(&mut amp, curve, run, dpr, legibility.line)?;
            }
            let style = colour(curve.index).filled();
            amp.draw_series(
                curve
                    .points
                    .iter()
                    .filter(|p| p.clipped)
                    .map(|p| TriangleMarker::new((p.f_hz, to_y(p.amplitude)), px(4.0), style)),
            )
            .map_err(|e| e.to_string())?;
        }
        if panel.silent {
            use plotters::style::text_anchor::{HPos, Pos, VPos};
            let style = tick
                .clone()
                .color(&RGBColor(90, 90, 90))
                .pos(Pos::new(HPos::Center, VPos::Center));
            amp.draw_series(std::iter::once(Text::new(
                "0 at every frequency: no harmonic load moves these outputs",
                (0.5 * (f0 + f1), 0.5 * (y0 + y1)),
                style,
            )))
            .map_err(|e| e.to_string())?;
        }
        if let Some(clip) = panel.clip {
            let c = to_y(clip);
            let caption = if panel.unbounded {
                "▲ clipped: undamped resonance, unbounded"
            } else {
                "▲ clipped: values above this line"
            };
            // Under the clip line, but never over the panel's caption, which shares its corner.
            let (x, y) = amp.backend_coord(&(f0, c));
            let y = (y + px(2.0)).max(ys.start + px(4.0 + 1.3 * 1.05 * text_px));
            root.draw(&Text::new(
                caption,
                (x + px(6.0), y),
                tick.clone().color(&RGBColor(110, 110, 110)),
            ))
            .map_err(|e| e.to_string())?;
        }
        amp.draw_series(LineSeries::new(
            vec![(data.cursor_hz, y0), (data.cursor_hz, y1)],
            cursor,
        ))
        .map_err(|e| e.to_string())?;
        // The panel's caption (placed above, before the markers' labels).
        if let (Some((w, h)), true) = (caption_size, ground) {
            root.draw(&Rectangle::new(
                [
                    (caption_at.0 - px(2.0), caption_at.1),
                    (caption_at.0 + w + px(2.0), caption_at.1 + h + px(1.0)),
                ],
                WHITE.mix(0.85).filled(),
            ))
            .map_err(|e| e.to_string())?;
        }
        root.draw(&Text::new(panel.y_label.clone(), caption_at, caption_style))
            .map_err(|e| e.to_string())?;
        if x_px.is_none() {
            x_px = Some(amp.plotting_area().get_pixel_range().0);
        }
    }

    let mut phase = ChartBuilder::on(&lower)
        .margin_right(px(16.0))
        .margin_left(px(6.0))
        .margin_bottom(px(4.0))
        .x_label_area_size(px(2.0 * text_px + 14.0))
        .y_label_area_size(y_area)
        .build_cartesian_2d(f0..f1, -190.0..190.0)
        .map_err(|e| e.to_string())?;
    // Phase ticks at the quarter turns, which plotters' automatic choice would miss.
    phase
        .configure_mesh()
        .y_labels(0)
        .x_labels(10)
        .x_label_formatter(&|v| super::format::sig(*v, 3))
        .x_desc("frequency (Hz)")
        .axis_desc_style(caption.clone())
        .label_style(tick.clone())
        .light_line_style(RGBColor(236, 236, 236))
        .bold_line_style(RGBColor(215, 215, 215))
        .draw()
        .map_err(|e| e.to_string())?;
    for tick in [-180.0, -90.0, 0.0, 90.0, 180.0] {
        let grid = ShapeStyle {
            color: RGBColor(215, 215, 215).to_rgba(),
            filled: false,
            stroke_width: 1,
        };
        phase
            .draw_series(LineSeries::new(vec![(f0, tick), (f1, tick)], grid))
            .map_err(|e| e.to_string())?;
    }
    {
        let (x_range, _) = phase.plotting_area().get_pixel_range();
        let area = phase.plotting_area();
        // Every quarter turn labelled where there is room, else the half turns, else 0° alone.
        let quarter =
            (area.map_coordinate(&(f0, 0.0)).1 - area.map_coordinate(&(f0, 90.0)).1) as f64;
        let row = 1.25 * text_px * dpr;
        let ticks: &[f64] = if quarter >= row {
            &[-180.0, -90.0, 0.0, 90.0, 180.0]
        } else if 2.0 * quarter >= row {
            &[-180.0, 0.0, 180.0]
        } else {
            &[0.0]
        };
        use plotters::style::text_anchor::{HPos, Pos, VPos};
        let (_, ys) = area.get_pixel_range();
        let style = TextStyle::from(caption.clone())
            .color(&RGBColor(60, 60, 60))
            .pos(Pos::new(HPos::Left, VPos::Top));
        root.draw(&Text::new(
            "phase",
            (x_range.start + px(6.0), ys.start + px(1.0)),
            style,
        ))
        .map_err(|e| e.to_string())?;
        for &tick in ticks {
            let (_, y) = area.map_coordinate(&(f0, tick));
            let style = TextStyle::from(font(text_px)).pos(Pos::new(HPos::Right, VPos::Center));
            let label = Text::new(format!("{tick:.0}°"), (x_range.start - px(6.0), y), style);
            root.draw(&label).map_err(|e| e.to_string())?;
        }
    }
    for curve in &data.curves {
        // Phase jumps by 360° where it wraps: draw each continuous run on its own.
        let mut run: Vec<(f64, f64)> = Vec::new();
        let mut runs = Vec::new();
        for p in &curve.points {
            match p.phase_deg {
                Some(d) => {
                    if let Some(last) = run.last()
                        && (d - last.1).abs() > 180.0
                    {
                        runs.push(std::mem::take(&mut run));
                    }
                    run.push((p.f_hz, d));
                }
                None => runs.push(std::mem::take(&mut run)),
            }
        }
        runs.push(run);
        for r in runs.into_iter().filter(|r| r.len() > 1) {
            let single = Curve {
                points: Vec::new(),
                ..curve.clone()
            };
            draw_line(&mut phase, &single, r, dpr, legibility.line)?;
        }
    }
    phase
        .draw_series(LineSeries::new(
            vec![(data.cursor_hz, -190.0), (data.cursor_hz, 190.0)],
            cursor,
        ))
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())?;

    let x_range = x_px.unwrap_or_else(|| phase.plotting_area().get_pixel_range().0);
    Ok(ChartGeometry {
        x_px: (x_range.start as f64 / dpr, x_range.end as f64 / dpr),
        f_range: data.f_range,
    })
}

/// The charts' font at `size` CSS px on a canvas of `dpr` device pixels per CSS pixel. The
/// family is named, not parsed from a string: plotters lower-cases a family string, which
/// links Unicode's case tables (17 KB) into the page.
pub(crate) fn font_px(size: f64, dpr: f64) -> FontDesc<'static> {
    FontDesc::new(
        FontFamily::Name("system-ui, sans-serif"),
        size * dpr,
        FontStyle::Normal,
    )
}

/// A size given for the page's ordinary 12.8 px text, scaled with the page's text (and large
/// text), for the smaller charts laid out at fixed sizes.
pub(crate) fn scaled(size: f64, legibility: Legibility) -> f64 {
    size * legibility.text_px / 12.8
}

/// Where a panel's caption `size` (w × h px) goes along its top line `top`, between `span`'s
/// left edge and right end: its left edge, and whether it gets its light ground. At the left
/// unless a curve point (`drawn`, px) lies under it; then at the right if none lies there; else
/// at the left without its ground, so that the curve stays in sight.
pub(crate) fn caption_corner(
    drawn: &[(i32, i32)],
    span: (i32, i32),
    top: i32,
    size: (i32, i32),
    pad: i32,
) -> (i32, bool) {
    let (w, h) = size;
    let covers = |x0: i32| {
        drawn
            .iter()
            .any(|&(x, y)| x >= x0 - pad && x <= x0 + w + pad && y <= top + h + pad)
    };
    let right = span.1 - w;
    match (covers(span.0), right > span.0 + w && !covers(right)) {
        (false, _) => (span.0, true),
        (true, true) => (right, true),
        (true, false) => (span.0, false),
    }
}

/// At most `wanted` ticks along `span` device pixels, kept `spacing` CSS pixels apart (so
/// that large text on a small chart does not print its tick labels over each other), and at
/// least two.
pub(crate) fn tick_count(span: f64, dpr: f64, spacing: f64, wanted: usize) -> usize {
    let room = (span / dpr.max(1e-9) / spacing.max(1e-9)).floor();
    (room.max(0.0) as usize).clamp(2.min(wanted), wanted)
}

type Cartesian<'a> = ChartContext<
    'a,
    PlotCanvas,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

fn draw_line(
    chart: &mut Cartesian,
    curve: &Curve,
    points: Vec<(f64, f64)>,
    dpr: f64,
    weight: f64,
) -> Result<(), String> {
    // A baseline is a broad grey band under the curves; a preview a dotted line in the
    // output's colour over them; the current model as the legend shows it.
    let (color, width, (dash, gap)) = match curve.role {
        Role::Current => (
            colour(curve.index).to_rgba(),
            2.0,
            CURVE_DASHES[curve.index % CURVE_DASHES.len()],
        ),
        Role::Baseline => (RGBColor(120, 120, 120).mix(0.45), 4.0, (0, 0)),
        Role::Preview => (colour(curve.index).to_rgba(), 2.5, (2, 4)),
    };
    let style = ShapeStyle {
        color,
        filled: false,
        stroke_width: (width * weight * dpr).round() as u32,
    };
    if dash == 0 {
        chart
            .draw_series(LineSeries::new(points, style))
            .map_err(|e| e.to_string())?;
    } else {
        let px = |v: u32| ((v as f64) * dpr).round() as i32;
        chart
            .draw_series(DashedLineSeries::new(points, px(dash), px(gap), style))
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    // The chart is the page's (wasm32 only): these run in Node, with the wasm tests.
    #[wasm_bindgen_test]
    fn a_caption_keeps_off_the_curves_and_ticks_keep_apart() {
        let (span, top, size, pad) = ((60, 560), 10, (120, 16), 2);
        // Nothing under it: top left, on its ground.
        assert_eq!(
            caption_corner(&[(100, 200)], span, top, size, pad),
            (60, true)
        );
        // A peak under the top left: top right.
        let peak = [(90, 12), (300, 150)];
        assert_eq!(caption_corner(&peak, span, top, size, pad), (440, true));
        // Curves under both corners: top left without its ground.
        let both = [(90, 12), (500, 20)];
        assert_eq!(caption_corner(&both, span, top, size, pad), (60, false));
        // Too narrow a panel for a second place: the left, without its ground.
        assert_eq!(
            caption_corner(&peak, (60, 250), top, size, pad),
            (60, false)
        );
        // Ticks: a 300 px axis at 1 px per CSS px with labels 30 px apart holds 10; large
        // text (60 px) 5; a tiny panel still two; never more than wanted.
        assert_eq!(tick_count(300.0, 1.0, 30.0, 6), 6);
        assert_eq!(tick_count(300.0, 1.0, 60.0, 6), 5);
        assert_eq!(tick_count(600.0, 2.0, 60.0, 6), 5);
        assert_eq!(tick_count(20.0, 1.0, 60.0, 6), 2);
        assert_eq!(tick_count(f64::NAN, 1.0, 60.0, 6), 2);
    }
}

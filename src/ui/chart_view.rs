//! The frequency-response chart: amplitude and phase of the outputs against frequency, with
//! the excitation-frequency cursor (drag it, use the arrow keys, jump to the next peak or notch,
//! or type a frequency in Hz or rpm), its read-out, a legend that shows and hides outputs, and
//! the controls for quantity, scale and outputs. The canvas is a slider to assistive technology:
//! its value is the cursor's frequency and the first shown output's amplitude there.

use std::rc::Rc;

use web_sys::{HtmlCanvasElement, HtmlElement, HtmlInputElement, HtmlSelectElement};
use yew::prelude::*;

use super::StateHandle;
use super::results::Results;
use super::telemetry;
use crate::doc::{Action, Edit, Target};
use crate::draw::canvas::Legibility;
use crate::draw::chart::{CURVE_COLOURS, CURVE_DASHES};
use crate::draw::chart_data::{
    ChartData, ChartGeometry, Comparison, Role, chart_data, marker_note, motion_phase_deg,
    output_name,
};
use crate::draw::cursor::{Extreme, outside_range};
use crate::draw::design::parse_speed;
use crate::draw::format::{sig, with_unit};
use crate::model::Axis;
use crate::solver::Quantity;

#[derive(Properties, PartialEq)]
pub struct Props {
    pub results: Results,
}

/// A short line in the curve's colour and dash, for the legend.
fn swatch(index: usize) -> Html {
    let (r, g, b) = CURVE_COLOURS[index % CURVE_COLOURS.len()];
    let (dash, gap) = CURVE_DASHES[index % CURVE_DASHES.len()];
    let dasharray = if dash == 0 {
        "none".to_owned()
    } else {
        format!("{dash} {gap}")
    };
    html! {
        <svg class="swatch" width="34" height="10" aria-hidden="true">
            <line x1="1" y1="5" x2="33" y2="5" stroke={format!("rgb({r},{g},{b})")} stroke-width="2.5" stroke-dasharray={dasharray} />
        </svg>
    }
}

#[component]
pub fn ChartView(props: &Props) -> Html {
    let state = use_context::<StateHandle>().expect("state context");
    let canvas_ref = use_node_ref();
    let box_ref = use_node_ref();
    let geometry = use_mut_ref(|| None::<ChartGeometry>);
    let dragging = use_mut_ref(|| Drag::Idle);
    let size = use_state(|| (0.0f64, 0.0f64, 1.0f64));
    // A line under the chart: what a hovered marker means, or why a jump found nothing.
    let note = use_state(|| None::<String>);
    let r = &props.results;
    let view = &state.view;
    // "No peak above 6.71 Hz" is about where the cursor was: it goes when the cursor moves
    // (by Home, End, a drag, a typed frequency), not only with the next jump.
    {
        let note = note.clone();
        use_effect_with(r.excitation_hz.to_bits(), move |_| {
            if note.as_ref().is_some_and(|n| n.starts_with("No ")) {
                note.set(None);
            }
        });
    }

    // Track the box's size (and the device pixel ratio) so that the chart redraws sharp.
    {
        let (box_ref, size) = (box_ref.clone(), size.clone());
        use_effect_with((), move |_| {
            super::observe_size(box_ref.cast::<HtmlElement>(), move |w, h, dpr| {
                if (w, h, dpr) != *size {
                    size.set((w, h, dpr));
                }
            })
        });
    }

    let data = {
        let (results, hidden, log, cursor) = (
            r.clone(),
            view.hidden.clone(),
            view.log_scale,
            r.excitation_hz,
        );
        use_memo((r.key, hidden.clone(), log, cursor.to_bits()), move |_| {
            let analysis = results.analysis.as_ref().as_ref().ok()?;
            let response = results.response.as_ref().as_ref()?;
            let mut comparisons = Vec::new();
            if let Some(b) = results.baseline.as_ref() {
                comparisons.push(Comparison {
                    role: Role::Baseline,
                    response: &b.response,
                    rows: &b.rows,
                });
            }
            if let Some(p) = results.preview.as_ref() {
                comparisons.push(Comparison {
                    role: Role::Preview,
                    response: &p.response,
                    rows: &p.rows,
                });
            }
            Some(
                chart_data(
                    response,
                    &results.probes,
                    &hidden,
                    &analysis.modes,
                    log,
                    cursor,
                )
                .with_periodic_loads(&results.model)
                .with_comparisons(&comparisons, &hidden, band(&results)),
            )
        })
    };

    // Draw after each change of the data or the size.
    {
        let (canvas_ref, geometry, data) = (canvas_ref.clone(), geometry.clone(), data.clone());
        let inputs = r.inputs.clone();
        use_effect_with(
            (data, *size, state.large_text),
            move |(data, size, large)| {
                let (w, h, dpr) = *size;
                let canvas = canvas_ref.cast::<HtmlCanvasElement>();
                if let (Some(canvas), None) = (&canvas, data.as_ref()) {
                    // Nothing to draw (a new model, one nothing drives): no curves, markers
                    // or cursor of the model before are left behind.
                    canvas.set_width(canvas.width());
                    *geometry.borrow_mut() = None;
                }
                if let (Some(canvas), Some(data)) = (canvas, data.as_ref())
                    && w > 0.0
                    && h > 0.0
                {
                    canvas.set_width((w * dpr).round() as u32);
                    canvas.set_height((h * dpr).round() as u32);
                    let start = telemetry::now();
                    let legibility = Legibility::new(super::page_font_px(*large), *large);
                    if let Ok(g) = crate::draw::chart::draw(&canvas, data, dpr, legibility) {
                        *geometry.borrow_mut() = Some(g);
                        let served = std::mem::take(&mut *inputs.borrow_mut());
                        telemetry::chart_drawn(telemetry::now() - start, &served);
                    }
                }
            },
        );
    }

    let set_from_x = {
        let (state, geometry) = (state.clone(), geometry.clone());
        Rc::new(move |x: f64| {
            if let Some(g) = *geometry.borrow() {
                state.dispatch(Action::SetExcitation(g.frequency_at(x)));
            }
        })
    };
    // A mouse or pen moves the cursor at once. A finger may be scrolling the page (the canvas
    // leaves vertical pans to the browser): it moves the cursor when it drags sideways, or taps.
    let on_down = {
        let (set, dragging) = (set_from_x.clone(), dragging.clone());
        Callback::from(move |e: PointerEvent| {
            let at = [e.offset_x() as f64, e.offset_y() as f64];
            if e.pointer_type() == "touch" {
                *dragging.borrow_mut() = Drag::Touch { from: at };
                return;
            }
            *dragging.borrow_mut() = Drag::Moving;
            if let Some(t) = e.target_dyn_into::<web_sys::Element>() {
                let _ = t.set_pointer_capture(e.pointer_id());
            }
            set(at[0]);
        })
    };
    let on_move = {
        let (set, dragging) = (set_from_x.clone(), dragging.clone());
        let (geometry, data, note) = (geometry.clone(), data.clone(), note.clone());
        Callback::from(move |e: PointerEvent| {
            let at = [e.offset_x() as f64, e.offset_y() as f64];
            let drag = *dragging.borrow();
            if let (Drag::Idle, Some(g), Some(d)) =
                (drag, *geometry.borrow(), data.as_ref().as_ref())
            {
                // Hovering a natural frequency's marker says what it is (and why it may have
                // no peak).
                let said = hovered_marker(d, &g, at[0]).map(|(mode, f)| marker_note(d, mode, f));
                if said.is_some() && *note != said {
                    note.set(said);
                } else if said.is_none() && note.as_ref().is_some_and(|n| n.starts_with("Mode ")) {
                    note.set(None);
                }
            }
            match drag {
                Drag::Moving => set(at[0]),
                Drag::Touch { from } => {
                    let (dx, dy) = (at[0] - from[0], at[1] - from[1]);
                    if dx.abs() > 8.0 && dx.abs() > dy.abs() {
                        *dragging.borrow_mut() = Drag::Moving;
                        if let Some(t) = e.target_dyn_into::<web_sys::Element>() {
                            let _ = t.set_pointer_capture(e.pointer_id());
                        }
                        set(at[0]);
                    }
                }
                Drag::Idle => {}
            }
        })
    };
    let on_up = {
        let (set, dragging) = (set_from_x.clone(), dragging.clone());
        Callback::from(move |e: PointerEvent| {
            let drag = std::mem::replace(&mut *dragging.borrow_mut(), Drag::Idle);
            // A tap.
            if let Drag::Touch { .. } = drag {
                set(e.offset_x() as f64);
            }
        })
    };
    let on_cancel = {
        let dragging = dragging.clone();
        Callback::from(move |_: PointerEvent| *dragging.borrow_mut() = Drag::Idle)
    };
    // The cursor to the nearest peak or notch of any shown output beyond it, refined on the
    // response itself so that the read-out is the peak's own value.
    // Where the last jump to a peak put the cursor: from there, the next peak is another
    // resonance's.
    let landed = use_mut_ref(|| None::<f64>);
    let jump = {
        let (state, r, note) = (state.clone(), r.clone(), note.clone());
        let hidden = view.hidden.clone();
        Rc::new(move |up: bool, kind: Extreme| {
            let from = r.excitation_hz;
            let on_peak = *landed.borrow() == Some(from);
            let nearest = |f: f64| {
                (0..r.probes.len())
                    .filter(|k| !hidden.contains(k))
                    .filter_map(|k| r.jump(k, f, up, kind))
                    .min_by(|a, b| (a - f).abs().total_cmp(&(b - f).abs()))
            };
            // Two outputs see one resonance's peak a little apart (6.701 and 6.71 Hz): from a
            // peak, the next is the next resonance's, so one that the same mode makes, within
            // its half-power half-width ζ f of the cursor, is passed over. (From anywhere else,
            // a mode's frequency say, the nearest peak is the one to go to.)
            let resonance = |f: f64| -> Option<(usize, f64)> {
                let a = r.analysis.as_ref().as_ref().ok()?;
                let damping = r.damping();
                (0..a.modes.len())
                    .filter(|&i| !a.modes.rigid[i])
                    .map(|i| {
                        let zeta = damping
                            .and_then(|d| d.get(i).and_then(|m| m.ratio))
                            .unwrap_or(0.0);
                        (i, a.modes.frequency_hz(i), zeta)
                    })
                    .min_by(|x, y| (x.1 - f).abs().total_cmp(&(y.1 - f).abs()))
                    .map(|(i, fi, zeta)| (i, zeta.max(1e-3) * fi))
            };
            let here = (kind == Extreme::Peak && on_peak)
                .then(|| resonance(from))
                .flatten();
            let same = |f: f64| {
                here.is_some_and(|(i, width)| {
                    (f - from).abs() <= width && resonance(f).is_some_and(|(j, _)| j == i)
                })
            };
            let mut found = nearest(from);
            for _ in 0..r.probes.len() {
                match found {
                    Some(f) if same(f) => found = nearest(f),
                    _ => break,
                }
            }
            *landed.borrow_mut() = found.filter(|_| kind == Extreme::Peak);
            match found {
                Some(f) => {
                    note.set(None);
                    state.dispatch(Action::SetExcitation(f));
                }
                None => note.set(Some(format!(
                    "No {} {} {} Hz in the shown outputs.",
                    if kind == Extreme::Peak {
                        "peak"
                    } else {
                        "notch"
                    },
                    if up { "above" } else { "below" },
                    sig(from, 4)
                ))),
            }
        })
    };
    let jump_button = |id: &'static str,
                       text: &'static str,
                       label: &'static str,
                       keys: &'static str,
                       up: bool,
                       kind: Extreme| {
        let jump = jump.clone();
        let onclick = Callback::from(move |_| jump(up, kind));
        html! {
            <button type="button" class="button jump" {id} {onclick} aria-label={label} title={format!("{label} ({keys})")} aria-keyshortcuts={keys}>{ text }</button>
        }
    };
    let on_key = {
        let state = state.clone();
        let jump = jump.clone();
        let sweep = r.model.sweep;
        let f = r.excitation_hz;
        Callback::from(move |e: KeyboardEvent| {
            let step = (sweep.f_max_hz - sweep.f_min_hz) / 200.0;
            let big = if e.shift_key() { 10.0 } else { 1.0 };
            let next = match e.key().as_str() {
                "ArrowRight" | "ArrowUp" => f + step * big,
                "ArrowLeft" | "ArrowDown" => f - step * big,
                "PageUp" => f + step * 10.0,
                "PageDown" => f - step * 10.0,
                "Home" => sweep.f_min_hz,
                "End" => sweep.f_max_hz,
                "p" => return jump(true, Extreme::Peak),
                "P" => return jump(false, Extreme::Peak),
                "n" => return jump(true, Extreme::Notch),
                "N" => return jump(false, Extreme::Notch),
                _ => return,
            };
            e.prevent_default();
            state.dispatch(Action::SetExcitation(next));
        })
    };
    // A typed frequency: "6", "6.2 Hz", "372 rpm"; out of the chart's range it goes to the end.
    // The message and the cursor frequency it is about: it goes when the cursor moves on.
    let cursor_error = use_state(|| None::<(String, u64)>);
    let on_typed = {
        let (state, cursor_error) = (state.clone(), cursor_error.clone());
        let sweep = r.model.sweep;
        let current = r.excitation_hz;
        Callback::from(move |e: Event| {
            let input: HtmlInputElement = e.target_unchecked_into();
            match parse_speed(&input.value()) {
                Ok(f) => {
                    let outside = outside_range(f, &sweep);
                    let inside = outside.as_ref().map_or(f, |(inside, _)| *inside);
                    cursor_error.set(outside.map(|(inside, text)| (text, inside.to_bits())));
                    state.dispatch(Action::SetExcitation(inside));
                }
                Err(why) => cursor_error.set(Some((
                    format!("{why}. Type a frequency such as 6, 6 Hz or 360 rpm."),
                    current.to_bits(),
                ))),
            }
        })
    };

    let on_quantity = {
        let state = state.clone();
        Callback::from(move |e: Event| {
            let s: HtmlSelectElement = e.target_unchecked_into();
            if let Some(q) = Quantity::parse(&s.value()) {
                state.dispatch(Action::SetQuantity(q));
            }
        })
    };
    // The chart for slides: a PNG on white at twice the screen's resolution; the response as
    // CSV with units in the header row.
    let on_png = {
        let (data, size, large) = (data.clone(), *size, state.large_text);
        Callback::from(move |_| {
            let (Some(data), Some(document)) = (
                data.as_ref().as_ref(),
                web_sys::window().and_then(|w| w.document()),
            ) else {
                return;
            };
            let Ok(canvas) = document
                .create_element("canvas")
                .map(wasm_bindgen::JsCast::unchecked_into::<HtmlCanvasElement>)
            else {
                return;
            };
            let (w, h) = (size.0.max(320.0), size.1.max(240.0));
            canvas.set_width((2.0 * w) as u32);
            canvas.set_height((2.0 * h) as u32);
            let legibility = Legibility::new(16.0, large);
            if crate::draw::chart::draw(&canvas, data, 2.0, legibility).is_ok()
                && let Ok(url) = canvas.to_data_url_with_type("image/png")
            {
                let _ = super::header::download_url("frequency-response.png", &url);
            }
        })
    };
    let on_csv = {
        let r = r.clone();
        let hidden = view.hidden.clone();
        Callback::from(move |_| {
            let Some(response) = r.response.as_ref().as_ref() else {
                return;
            };
            let series: Vec<crate::export::response::Series> = r
                .probes
                .iter()
                .enumerate()
                .filter(|(k, _)| !hidden.contains(k))
                .filter_map(|(k, p)| {
                    Some(crate::export::response::Series {
                        label: &p.label,
                        unit: response.quantity.unit(p.axis == Axis::Rz),
                        values: response.values.get(k)?,
                    })
                })
                .collect();
            let text = crate::export::response::response_csv(
                response.quantity,
                &response.frequencies_hz,
                &series,
            );
            let _ = super::header::download("frequency-response.csv", &text);
        })
    };
    let on_log = {
        let state = state.clone();
        Callback::from(move |e: Event| {
            let input: HtmlInputElement = e.target_unchecked_into();
            state.dispatch(Action::SetLogScale(input.checked()));
        })
    };

    // The legend, with each output's read-out at the cursor: exact, from the solve at that
    // frequency, not interpolated between samples.
    let analysis = r.analysis.as_ref().as_ref().ok();
    // An output's amplitude and phase (°) at the cursor, from the solve at that frequency.
    let reading_at_cursor = |probe: &crate::model::Probe| -> Reading {
        let (Some(a), Some(s)) = (analysis, r.forced.as_ref()) else {
            return Reading::Unknown;
        };
        let row = a.assembly.dofs.probe_row(&r.model.bodies, probe);
        let w = r.excitation_hz * std::f64::consts::TAU;
        match s.output(&row, &a.modes) {
            Some(x) => {
                let y = x * view.quantity.factor(w);
                let unit = view.quantity.unit(probe.axis == Axis::Rz);
                let phase = motion_phase_deg(y).map_or(String::new(), |d| sig(d, 3));
                Reading::Value(with_unit(y.norm(), unit), phase)
            }
            None => Reading::Unbounded,
        }
    };
    let value_at_cursor = |probe: &crate::model::Probe| -> String {
        match reading_at_cursor(probe) {
            Reading::Value(amplitude, phase) if phase.is_empty() => {
                format!("{amplitude}: no harmonic load moves it")
            }
            Reading::Value(amplitude, phase) => format!("{amplitude}, phase {phase}°"),
            Reading::Unbounded => "resonance: unbounded, no damping acts".to_owned(),
            Reading::Unknown => "—".to_owned(),
        }
    };
    let legend = r.probes.iter().enumerate().map(|(k, probe)| {
        let shown = !view.hidden.contains(&k);
        let name = output_name(&r.model, probe);
        let toggle = super::send(&state, Action::ToggleOutput(k));
        let removable = k < r.model.outputs.len() && r.model.outputs.len() > 1;
        let remove = super::send(&state, Action::RequestDelete(Target::Output(k)));
        html! {
            <li class={classes!((!shown).then_some("hidden-output"))}>
                <label>
                    <input type="checkbox" checked={shown} onchange={toggle} aria-label={format!("Show {name}")} />
                    { swatch(k) }
                    <span class="readout-label" title={probe.label.clone()}>{ name.clone() }</span>
                </label>
                if removable {
                    <button type="button" class="link-button probe-remove" onclick={remove} aria-label={format!("Remove output {name}")}>{ "remove" }</button>
                }
                if shown {
                    <span class="readout-value">{ value_at_cursor(probe) }</span>
                }
            </li>
        }
    });
    let readout = html! {
        <div class="readout" id="chart-readout">
            <strong>{ format!("f = {} Hz", sig(r.excitation_hz, 4)) }<span class="muted">{ format!(" ({} rpm)", sig(60.0 * r.excitation_hz, 4)) }</span></strong>
            <ul class="legend" aria-label="Outputs">{ for legend }</ul>
        </div>
    };
    // The slider's spoken value: the frequency and the first shown output's amplitude.
    let first_shown = r
        .probes
        .iter()
        .enumerate()
        .find(|(k, _)| !view.hidden.contains(k));
    let valuetext = match first_shown {
        Some((_, p)) => {
            let amplitude = match reading_at_cursor(p) {
                Reading::Value(amplitude, _) => amplitude,
                Reading::Unbounded => "resonance: unbounded".to_owned(),
                Reading::Unknown => "—".to_owned(),
            };
            format!(
                "{} Hz, {} {amplitude}",
                sig(r.excitation_hz, 4),
                output_name(&r.model, p)
            )
        }
        None => format!("{} Hz", sig(r.excitation_hz, 4)),
    };
    let sweep = r.model.sweep;
    let cursor_message = cursor_error
        .as_ref()
        .filter(|(_, at)| *at == r.excitation_hz.to_bits())
        .map(|(text, _)| text.clone());
    // A model that opens with its own excitation frequency outside its range says why the
    // cursor is at the end, while it is there.
    let model_outside = r
        .model
        .excitation_hz
        .and_then(|f| outside_range(f, &sweep))
        .filter(|(inside, _)| *inside == r.excitation_hz)
        .map(|(_, text)| format!("The model's excitation frequency: {text}"));
    let cursor_controls = html! {
        <div class="cursor-controls" role="group" aria-label="Excitation frequency">
            <span class="jumps" aria-hidden="true">{ "peak" }</span>
            { jump_button("peak-prev", "◂", "Previous peak", "Shift+P", false, Extreme::Peak) }
            { jump_button("peak-next", "▸", "Next peak", "P", true, Extreme::Peak) }
            <span class="jumps" aria-hidden="true">{ "notch" }</span>
            { jump_button("notch-prev", "◂", "Previous notch", "Shift+N", false, Extreme::Notch) }
            { jump_button("notch-next", "▸", "Next notch", "N", true, Extreme::Notch) }
            <label class="cursor-typed">{ "f " }
                <input type="text" id="cursor-hz" inputmode="decimal" size="9" onchange={on_typed}
                    aria-label="Excitation frequency (Hz, or rpm with “rpm”)" aria-describedby="cursor-hz-error"
                    aria-invalid={cursor_message.is_some().to_string()}
                    value={format!("{} Hz", sig(r.excitation_hz, 6))} />
            </label>
            <span class="field-error" id="cursor-hz-error" role="status">{ cursor_message.clone().or(model_outside).unwrap_or_default() }</span>
        </div>
    };

    let add_output = html! { <AddOutput /> };
    let quantity_name = view.quantity.name();
    html! {
        <div class="chart">
            <div class="chart-controls">
                <label><span class="visually-hidden">{ "quantity" }</span>
                    <select id="quantity" onchange={on_quantity}>
                        <option value="disp" selected={quantity_name == "disp"}>{ "displacement" }</option>
                        <option value="vel" selected={quantity_name == "vel"}>{ "velocity" }</option>
                        <option value="acc" selected={quantity_name == "acc"}>{ "acceleration" }</option>
                    </select>
                </label>
                <label><input type="checkbox" id="log-scale" checked={view.log_scale} onchange={on_log} />{ " log" }<span class="visually-hidden">{ " amplitude" }</span></label>
                { cursor_controls }
                <span class="chart-exports">
                    <button type="button" class="button" id="export-png" onclick={on_png} title="The chart as a PNG, twice the screen's resolution">{ "PNG" }</button>
                    <button type="button" class="button" id="export-csv" onclick={on_csv} title="The response as CSV">{ "CSV" }</button>
                </span>
            </div>
            <div class="chart-box" ref={box_ref}>
                <canvas ref={canvas_ref} id="chart-canvas" class="chart-canvas" tabindex="0" role="slider"
                    aria-label="Excitation frequency on the frequency-response chart"
                    aria-describedby="chart-keys" aria-orientation="horizontal"
                    aria-valuemin={sig(sweep.f_min_hz, 6)} aria-valuemax={sig(sweep.f_max_hz, 6)}
                    aria-valuenow={sig(r.excitation_hz, 6)} aria-valuetext={valuetext}
                    onpointerdown={on_down} onpointermove={on_move} onpointerup={on_up} onpointercancel={on_cancel} onkeydown={on_key} />
                { for crate::draw::advice::undriven(&r.model).map(|why| html! {
                    <p class="chart-empty" id="chart-no-load" role="status">{ why.chart() }</p>
                }) }
                if !r.probes.is_empty() && (0..r.probes.len()).all(|k| view.hidden.contains(&k)) {
                    <p class="chart-empty" id="chart-all-hidden" role="status">{ "Every output is hidden: tick one beside the chart to draw its response." }</p>
                }
                <p class="chart-note small" id="chart-note" role="status" hidden={note.is_none()}>{ (*note).clone().unwrap_or_default() }</p>
                <p class="visually-hidden" id="chart-keys">{ "Amplitude and phase against frequency. Drag the cursor, or on the chart: arrow keys step, P and Shift+P go to the next and previous peak, N and Shift+N to the next and previous notch, Home and End to the ends." }</p>
            </div>
            <div class="chart-side">
                { readout }
                { add_output }
            </div>
        </div>
    }
}

/// A small form that adds an output: body, axis, and optionally a point.
#[component]
fn AddOutput() -> Html {
    let state = use_context::<StateHandle>().expect("state context");
    // The body by id, so that opening another model cannot leave a stale choice behind.
    let body = use_state(String::new);
    let axis = use_state(|| Axis::Y);
    let point = use_state(String::new);
    let message = use_state(|| None::<String>);
    let file = &state.file;
    // Nothing to put an output on yet (a new model): no form with an empty menu.
    if file.bodies.is_empty() {
        return html! {};
    }
    let chosen = file
        .bodies
        .iter()
        .position(|b| b.id == *body)
        .or((!file.bodies.is_empty()).then_some(0));
    let on_body = {
        let body = body.clone();
        Callback::from(move |e: Event| {
            let s: HtmlSelectElement = e.target_unchecked_into();
            body.set(s.value());
        })
    };
    let on_axis = {
        let axis = axis.clone();
        Callback::from(move |e: Event| {
            let s: HtmlSelectElement = e.target_unchecked_into();
            axis.set(Axis::parse(&s.value()).unwrap_or(Axis::Y));
        })
    };
    let on_point = {
        let point = point.clone();
        Callback::from(move |e: InputEvent| {
            let input: HtmlInputElement = e.target_unchecked_into();
            point.set(input.value());
        })
    };
    let on_add = {
        let (state, axis, point, message) =
            (state.clone(), axis.clone(), point.clone(), message.clone());
        Callback::from(move |e: SubmitEvent| {
            e.prevent_default();
            let Some(body) = chosen else {
                message.set(Some("add a body first".to_owned()));
                return;
            };
            let text = point.trim().to_owned();
            let at = if text.is_empty() {
                None
            } else {
                // "x; y" lets a decimal comma be used: "0,5; 0,1".
                let separator = if text.contains(';') { ';' } else { ',' };
                let parsed = text.split_once(separator).and_then(|(x, y)| {
                    let x = crate::doc::fields::parse_number(x).ok()?;
                    let y = crate::doc::fields::parse_number(y).ok()?;
                    Some([x, y])
                });
                match parsed {
                    Some(p) => Some(p),
                    None => {
                        message.set(Some(format!(
                            "point “{text}” should be x, y in metres, e.g. 0, 0.1"
                        )));
                        return;
                    }
                }
            };
            // A duplicate is refused with its reason, shown here.
            let edit = Edit::AddOutputOn {
                body,
                at,
                axis: *axis,
            };
            match crate::doc::edit::apply(&state.file, &state.model, &edit) {
                Ok(_) => {
                    message.set(None);
                    state.dispatch(Action::Apply(edit));
                }
                Err(reason) => message.set(Some(reason)),
            }
        })
    };
    html! {
        <form class="add-output" onsubmit={on_add} aria-label="Add an output">
            <span class="small">{ "add output:" }</span>
            <select aria-label="Body" onchange={on_body}>
                { for file.bodies.iter().enumerate().map(|(i, b)| html! { <option value={b.id.clone()} selected={chosen == Some(i)}>{ b.id.clone() }</option> }) }
            </select>
            <select aria-label="Axis" onchange={on_axis}>
                { for Axis::ALL.iter().map(|a| html! { <option value={a.name()} selected={*axis == *a}>{ a.name() }</option> }) }
            </select>
            <input type="text" inputmode="decimal" placeholder="at x, y (centre)" aria-label="Point x, y in metres (empty: the centre)" value={(*point).clone()} oninput={on_point} />
            <button type="submit" class="button" disabled={state.present}>{ "add" }</button>
            if let Some(m) = &*message {
                <p class="field-error" role="alert" id="add-output-message">{ m.clone() }</p>
            }
        </form>
    }
}

/// The natural-frequency marker within 6 px of pointer x, as (mode number, Hz).
fn hovered_marker(data: &ChartData, g: &ChartGeometry, x: f64) -> Option<(usize, f64)> {
    data.markers
        .iter()
        .map(|&(mode, f)| (mode, f, (g.x_of(f) - x).abs()))
        .filter(|m| m.2 <= 6.0)
        .min_by(|a, b| a.2.total_cmp(&b.2))
        .map(|(mode, f, _)| (mode, f))
}

/// The dynamic damper's effective band to shade (Hz), from the designer's figures.
fn band(r: &Results) -> Option<(f64, f64)> {
    let b = r
        .effects
        .as_ref()
        .as_ref()?
        .effects
        .as_ref()
        .ok()?
        .band
        .as_ref()
        .ok()?
        .as_ref()?;
    Some((b.low_hz(), b.high_hz()))
}

/// An output's read-out at the cursor.
enum Reading {
    /// Not analysed (yet).
    Unknown,
    /// An undamped resonance.
    Unbounded,
    /// Amplitude with its unit, and phase in degrees (empty for a motion of exactly 0).
    Value(String, String),
}

/// A pointer on the chart.
#[derive(Clone, Copy)]
enum Drag {
    Idle,
    /// Moving the cursor.
    Moving,
    /// A finger down at `from` (px) that has not yet shown whether it scrolls or drags.
    Touch {
        from: [f64; 2],
    },
}

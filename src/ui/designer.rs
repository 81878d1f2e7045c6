//! The dynamic-damper designer: where the damper acts (a body, a point picked in the model view,
//! a direction), what it cures (a mode, the chart's cursor, or a motor speed in Hz or rpm), the
//! mass ratio and the tuning; every number the design used, one line each with its reason; a
//! preview on the chart before it is added; "Add damper" as one undoable step; a baseline to
//! compare with; a mistuning slider.

use web_sys::{HtmlInputElement, HtmlSelectElement};
use yew::prelude::*;

use super::StateHandle;
use super::results::Results;
use crate::doc::designer::{MASS_RATIO_RANGE, MISTUNE_RANGE};
use crate::doc::{Action, DesignTarget, Designer, Tool};
use crate::draw::design::{band_text, hz_rpm, no_band_text, parse_speed, reduction_text};
use crate::draw::format::sig;

#[derive(Properties, PartialEq)]
pub struct Props {
    pub results: Results,
}

#[component]
pub fn DesignerPanel(props: &Props) -> Html {
    let state = use_context::<StateHandle>().expect("state context");
    let d = state.designer.clone();
    let set = {
        let state = state.clone();
        move |next: Designer| state.dispatch(Action::SetDesigner(next))
    };
    // When the panel closes (its ×, Escape) with the focus in it, the focus goes back to the
    // button that opens it, not to the page's start.
    {
        let was_open = use_mut_ref(|| d.open);
        use_effect_with(d.open, move |&open| {
            let closed = *was_open.borrow() && !open;
            *was_open.borrow_mut() = open;
            let document = web_sys::window().and_then(|w| w.document());
            let lost = document.is_some_and(|doc| match (doc.active_element(), doc.body()) {
                (None, _) => true,
                (Some(active), Some(body)) => active == *AsRef::<web_sys::Element>::as_ref(&body),
                (Some(_), None) => false,
            });
            if closed && lost {
                super::focus_soon("#designer-open");
            }
        });
    }
    if !d.open {
        let open = {
            let set = set.clone();
            let d = d.clone();
            Callback::from(move |_| {
                set(Designer {
                    open: true,
                    ..d.clone()
                });
                // The keyboard goes on inside the panel, at its first control.
                super::focus_soon("#designer-body");
            })
        };
        return html! {
            <section class="panel panel-designer closed" id="designer" aria-labelledby="designer-heading">
                <h2 id="designer-heading">{ "Dynamic damper" }</h2>
                <p class="small muted">{ "Size a mass on a spring that stills the machine at an unwanted frequency, see it on the chart before adding it." }</p>
                <button type="button" class="button" id="designer-open" onclick={open}>{ "Design a dynamic damper…" }</button>
                { effects_block(&props.results, &state, false) }
            </section>
        };
    }
    let r = &props.results;
    let file = &state.file;
    let plan = r.plan.as_ref().as_ref();
    // The settings with what is left open filled in (host, point, mode), as the plan uses
    // them, so the controls show them.
    let shown = match (r.analysis.as_ref().as_ref().ok(), plan) {
        (_, Some(Ok(p))) => Designer {
            host: state.model.bodies.get(p.request.body).map(|b| b.id.clone()),
            at: Some(p.request.at),
            target: match d.target {
                DesignTarget::Mode(_) => DesignTarget::Mode(p.design.mode),
                t => t,
            },
            ..d.clone()
        },
        (Some(a), _) => crate::draw::design::resolved(&d, file, &r.model, a),
        (None, _) => d.clone(),
    };
    let change = |f: fn(&mut Designer, &str)| {
        let set = set.clone();
        let shown = shown.clone();
        move |value: String| {
            let mut next = shown.clone();
            f(&mut next, &value);
            set(next);
        }
    };
    let on_select = |f: fn(&mut Designer, &str)| {
        let change = change(f);
        Callback::from(move |e: Event| {
            let s: HtmlSelectElement = e.target_unchecked_into();
            change(s.value());
        })
    };
    let on_input = |f: fn(&mut Designer, &str)| {
        let change = change(f);
        Callback::from(move |e: InputEvent| {
            let s: HtmlInputElement = e.target_unchecked_into();
            change(s.value());
        })
    };
    let on_change = |f: fn(&mut Designer, &str)| {
        let change = change(f);
        Callback::from(move |e: Event| {
            let s: HtmlInputElement = e.target_unchecked_into();
            change(s.value());
        })
    };
    let speed_error = use_state(|| None::<String>);
    let on_speed = {
        let (change, speed_error) = (
            change(|d, v| {
                if let Ok(f) = parse_speed(v) {
                    d.target = DesignTarget::Speed(f);
                }
            }),
            speed_error.clone(),
        );
        Callback::from(move |e: Event| {
            let s: HtmlInputElement = e.target_unchecked_into();
            match parse_speed(&s.value()) {
                Ok(_) => {
                    speed_error.set(None);
                    change(s.value());
                }
                Err(why) => speed_error.set(Some(why)),
            }
        })
    };
    let pick = super::send(&state, Action::SetTool(Tool::DamperPoint));
    let close = {
        let set = set.clone();
        let d = d.clone();
        Callback::from(move |_| {
            set(Designer {
                open: false,
                ..d.clone()
            })
        })
    };
    let add = {
        let state = state.clone();
        let file = plan
            .and_then(|p| p.as_ref().ok())
            .map(|p| (p.file.clone(), p.design.target_frequency_hz));
        Callback::from(move |_| {
            if let Some(f) = &file {
                state.dispatch(Action::AddDynamicDamper(Box::new(f.0.clone()), f.1));
            }
        })
    };
    let pin = {
        let (state, excitation) = (state.clone(), r.excitation_hz);
        Callback::from(move |_| {
            state.dispatch(Action::PinBaseline(
                format!("pinned (revision {})", state.revision),
                excitation,
            ))
        })
    };
    let clear = super::send(&state, Action::ClearBaseline);

    let modes = r.analysis.as_ref().as_ref().ok().map(|a| &a.modes);
    let mode_options = modes
        .map(|m| {
            (0..m.len())
                .filter(|&i| !m.rigid[i])
                .map(|i| {
                    let chosen = shown.target == DesignTarget::Mode(i + 1);
                    html! { <option value={(i + 1).to_string()} selected={chosen}>{ format!("mode {} — {}", i + 1, hz_rpm(m.frequency_hz(i))) }</option> }
                })
                .collect::<Html>()
        })
        .unwrap_or_default();
    let direction = if shown.direction_deg == 0.0 {
        "x"
    } else if shown.direction_deg == 90.0 {
        "y"
    } else {
        "angle"
    };
    let target_kind = match shown.target {
        DesignTarget::Mode(_) => "mode",
        DesignTarget::Cursor => "cursor",
        DesignTarget::Speed(_) => "speed",
    };
    let on_target_kind = {
        let change = change(|d, v| {
            d.target = match v {
                "cursor" => DesignTarget::Cursor,
                "speed" => DesignTarget::Speed(match d.target {
                    DesignTarget::Speed(f) => f,
                    _ => 1.0,
                }),
                _ => DesignTarget::Mode(1),
            }
        });
        move |kind: &'static str| {
            let change = change.clone();
            Callback::from(move |_: Event| change(kind.to_owned()))
        }
    };
    let speed_text = match shown.target {
        DesignTarget::Speed(f) => format!("{} Hz", sig(f, 6)),
        _ => String::new(),
    };
    let numbers = match plan {
        Some(Ok(p)) => html! {
            <table class="designer-numbers" id="designer-numbers">
                <tbody>
                    { for p.lines.iter().map(|l| html! {
                        <tr id={l.what.starts_with("Rayleigh").then_some("designer-rayleigh")}><th scope="row">{ l.what.clone() }</th><td class="num">{ l.value.clone() }</td><td class="why">{ l.why.clone() }</td></tr>
                    }) }
                </tbody>
            </table>
        },
        Some(Err(why)) => {
            html! { <p class="field-error" id="designer-error" role="alert">{ why.clone() }</p> }
        }
        None => html! { <p class="muted small">{ "…" }</p> },
    };
    let warnings = match plan {
        Some(Ok(p)) if !p.warnings.is_empty() => html! {
            <ul class="designer-warnings" id="designer-warnings" role="status">
                { for p.warnings.iter().map(|w| html! { <li>{ w.clone() }</li> }) }
            </ul>
        },
        _ => html! {},
    };
    let baseline = state.baseline.as_ref().map(|b| b.label.clone());
    let at = shown.at.unwrap_or_default();
    html! {
        <section class="panel panel-designer" id="designer" aria-labelledby="designer-heading">
            <div class="designer-head">
                <h2 id="designer-heading">{ "Dynamic damper" }</h2>
                <button type="button" class="icon-button" onclick={close} aria-label="Close the designer">{ "×" }</button>
            </div>
            <div class="designer-grid">
                <fieldset>
                    <legend>{ "Where it acts" }</legend>
                    <label>{ "body " }
                        <select id="designer-body" onchange={on_select(|d, v| { d.host = Some(v.to_owned()); d.at = None; })}>
                            { for file.bodies.iter().map(|b| html! { <option value={b.id.clone()} selected={shown.host.as_deref() == Some(b.id.as_str())}>{ b.id.clone() }</option> }) }
                        </select>
                    </label>
                    <span class="small" id="designer-point">{ format!(" at ({} m, {} m) ", sig(at[0], 4), sig(at[1], 4)) }</span>
                    <button type="button" class="button" id="designer-pick" onclick={pick} disabled={state.present}
                        aria-pressed={(state.tool == Tool::DamperPoint).to_string()}>{ "Pick on the model" }</button>
                    <label>{ "direction " }
                        <select id="designer-direction" onchange={on_select(|d, v| { d.direction_deg = match v { "x" => 0.0, "y" => 90.0, _ => 45.0 }; })}>
                            <option value="x" selected={direction == "x"}>{ "x (horizontal)" }</option>
                            <option value="y" selected={direction == "y"}>{ "y (vertical)" }</option>
                            <option value="angle" selected={direction == "angle"}>{ "an angle" }</option>
                        </select>
                    </label>
                    if direction == "angle" {
                        <label>{ " " }
                            <input type="text" inputmode="decimal" class="short" id="designer-angle" value={sig(shown.direction_deg, 6)}
                                onchange={on_change(|d, v| if let Ok(a) = crate::doc::fields::parse_number(v) { d.direction_deg = a; })}
                                aria-label="direction (° from x)" />{ "°" }
                        </label>
                    }
                </fieldset>
                <fieldset>
                    <legend>{ "What it cures" }</legend>
                    <label class="check"><input type="radio" name="designer-target" id="designer-target-mode" checked={target_kind == "mode"} onchange={on_target_kind("mode")} />{ " a mode " }</label>
                    <select id="designer-mode" disabled={target_kind != "mode"} onchange={on_select(|d, v| d.target = DesignTarget::Mode(v.parse().unwrap_or(1)))}>
                        { mode_options }
                    </select>
                    <label class="check"><input type="radio" name="designer-target" id="designer-target-cursor" checked={target_kind == "cursor"} onchange={on_target_kind("cursor")} />
                        { format!(" the chart's cursor, {}", hz_rpm(r.excitation_hz)) }</label>
                    <label class="check"><input type="radio" name="designer-target" id="designer-target-speed" checked={target_kind == "speed"} onchange={on_target_kind("speed")} />{ " a motor speed " }</label>
                    <input type="text" class="short" id="designer-speed" value={speed_text} placeholder="6 Hz or 360 rpm" onchange={on_speed}
                        disabled={target_kind != "speed"} aria-label="motor speed (Hz or rpm)" />
                    if let Some(e) = &*speed_error {
                        <p class="field-error" role="alert">{ e.clone() }</p>
                    }
                </fieldset>
                <fieldset>
                    <legend>{ "How" }</legend>
                    <label>{ "mass ratio μ " }
                        <input type="range" id="designer-mu" min={format!("{}", MASS_RATIO_RANGE.0 * 100.0)} max={format!("{}", MASS_RATIO_RANGE.1 * 100.0)} step="0.5"
                            value={format!("{}", shown.mass_ratio * 100.0)} oninput={on_input(|d, v| if let Ok(p) = v.parse::<f64>() { d.mass_ratio = p / 100.0 })}
                            aria-valuetext={format!("{} %", sig(shown.mass_ratio * 100.0, 3))} />
                        <output for="designer-mu">{ format!(" {} %", sig(shown.mass_ratio * 100.0, 3)) }</output>
                    </label>
                    <label class="check"><input type="radio" name="designer-tuning" id="designer-tuning-paper" checked={!shown.den_hartog}
                        onchange={on_change(|d, _| d.den_hartog = false)} />{ " the paper's rule (undamped, k = m ω²)" }</label>
                    <label class="check"><input type="radio" name="designer-tuning" id="designer-tuning-den-hartog" checked={shown.den_hartog}
                        onchange={on_change(|d, _| d.den_hartog = true)} />{ " Den Hartog's optimum (with a dashpot)" }</label>
                    <label>{ "mistune " }
                        <select id="designer-mistune-on" onchange={on_select(|d, v| d.mistune_speed = v == "speed")}>
                            <option value="spring" selected={!shown.mistune_speed}>{ "the damper's spring k_d" }</option>
                            <option value="speed" selected={shown.mistune_speed}>{ "the machine's speed" }</option>
                        </select>
                    </label>
                    <label>{ "by " }
                        <input type="range" id="designer-mistune" min={format!("{}", ((MISTUNE_RANGE.0 - 1.0) * 100.0).round())} max={format!("{}", ((MISTUNE_RANGE.1 - 1.0) * 100.0).round())} step="1"
                            value={format!("{}", ((shown.mistune - 1.0) * 1e8).round() / 1e6)} oninput={on_input(|d, v| if let Ok(p) = v.parse::<f64>() { d.mistune = 1.0 + p / 100.0 })}
                            aria-valuetext={format!("{:+} %", ((shown.mistune - 1.0) * 100.0).round())} />
                        <output for="designer-mistune">{ format!(" {:+} %", ((shown.mistune - 1.0) * 100.0).round()) }</output>
                    </label>
                </fieldset>
            </div>
            { warnings }
            { numbers }
            { effects_block(r, &state, shown.den_hartog) }
            <p class="small muted">{ "The chart shows the response with this damper dotted over the current one; a baseline, if any, in grey under it." }</p>
            <div class="button-row">
                <button type="button" class="button primary" id="designer-add" onclick={add}
                    disabled={!matches!(plan, Some(Ok(_))) || state.present}>{ "Add damper" }</button>
                <button type="button" class="button" id="designer-pin" onclick={pin}>{ "Pin this model as the baseline" }</button>
                if let Some(label) = baseline {
                    <span class="small" id="designer-baseline">{ format!("comparing with the model {label} ") }</span>
                    <button type="button" class="button" id="designer-clear-baseline" onclick={clear}>{ "Clear" }</button>
                }
            </div>
        </section>
    }
}

/// The before-and-after figures for the chosen output: the reduction where it is compared and
/// the effective band (shaded on the chart), of the preview or against the baseline; with the
/// output to report on, and while designing, what the mistuning slider shows.
fn effects_block(r: &Results, state: &StateHandle, den_hartog: bool) -> Html {
    let Some(view) = r.effects.as_ref() else {
        return html! {};
    };
    let d = &state.designer;
    let on_output = {
        let state = state.clone();
        Callback::from(move |e: Event| {
            let s: HtmlSelectElement = e.target_unchecked_into();
            let mut next = state.designer.clone();
            next.output = s.value().parse().ok();
            state.dispatch(Action::SetDesigner(next));
        })
    };
    // Without a harmonic load the response is zero with and without the damper: nothing to
    // compare (a normal state of a model being built, not an error).
    let body = match (crate::draw::advice::undriven(&r.model), &view.effects) {
        (Some(why), _) => html! {
            <p class="small muted" id="designer-effect-undriven">{ why.designer() }</p>
        },
        (None, Ok(e)) => {
            let c = &e.at;
            let (band, low, high) = match &e.band {
                Ok(Some(b)) => (band_text(b), sig(b.low_hz(), 6), sig(b.high_hz(), 6)),
                Ok(None) => (
                    no_band_text(!view.preview).to_owned(),
                    String::new(),
                    String::new(),
                ),
                Err(why) => (format!("not known: {why}"), String::new(), String::new()),
            };
            let at = if view.preview && d.mistune_speed && (d.mistune - 1.0).abs() > 1e-9 {
                format!(
                    "{}, the target {} × {}",
                    hz_rpm(c.frequency_hz),
                    hz_rpm(e.target_hz),
                    sig(d.mistune, 3)
                )
            } else {
                hz_rpm(c.frequency_hz)
            };
            html! {
                <dl class="designer-effect-figures">
                    <dt>{ format!("reduction at {at}") }</dt>
                    <dd id="designer-reduction" data-reduction={c.reduction().map(|v| v.to_string()).unwrap_or_default()}>{ reduction_text(c, !view.preview) }</dd>
                    <dt>{ "effective band (|after| ≤ ½ |before|, shaded on the chart)" }</dt>
                    <dd id="designer-band" data-low-hz={low} data-high-hz={high}>{ band }</dd>
                </dl>
            }
        }
        (None, Err(why)) => {
            html! { <p class="field-error" id="designer-effect-error">{ why.clone() }</p> }
        }
    };
    let note = view.preview.then(|| {
        html! {
            <p class="small muted" id="designer-mistune-note">{ if den_hartog {
                "Den Hartog's dashpot trades depth for robustness: less reduction exactly at the target than an undamped damper, but the two peaks beside it come out low (equal for a force of constant amplitude; an unbalance's force grows with the speed squared, which raises the upper one), so a speed or a spring off the target costs far less."
            } else {
                "An undamped damper works only in a narrow region: mistune the machine's speed a few per cent and most of the reduction is gone; near the two new peaks beside the target the damper makes the response worse. Den Hartog's optimum trades some depth for robustness."
            } }</p>
        }
    });
    let title = match (&state.baseline, view.preview) {
        (_, true) => "With this damper (a preview, against the current model)".to_owned(),
        (Some(b), false) => format!("Before and after: against the model {}", b.label),
        (None, false) => String::new(),
    };
    html! {
        <div class="designer-effect" id="designer-effect" data-kind={if view.preview { "preview" } else { "baseline" }}>
            <h3 class="small">{ title }</h3>
            <label class="small">{ "output " }
                <select id="designer-output" onchange={on_output}>
                    { for r.probes.iter().enumerate().map(|(k, p)| html! { <option value={k.to_string()} selected={k == view.output}>{ p.label.clone() }</option> }) }
                </select>
            </label>
            { body }
            { for note }
        </div>
    }
}

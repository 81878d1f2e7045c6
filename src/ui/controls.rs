//! Animation controls: what to animate (a mode or the forced response), play/pause, amplitude.

use web_sys::HtmlInputElement;
use yew::prelude::*;

use super::StateHandle;
use super::results::Results;
use crate::doc::{Action, Animation};
use crate::draw::format::sig;
use crate::draw::motion::{LARGEST_MOTION, display_scale};
use crate::solver::DofMap;

#[derive(Properties, PartialEq)]
pub struct Props {
    pub results: Results,
}

#[component]
pub fn AnimationControls(props: &Props) -> Html {
    let state = use_context::<StateHandle>().expect("state context");
    let view = &state.view;
    let mode_text = match props.results.analysis.as_ref() {
        Ok(a) if view.mode < a.modes.len() => {
            let f = a.modes.frequency_hz(view.mode);
            if a.modes.rigid[view.mode] {
                format!("mode {} (rigid body)", view.mode + 1)
            } else {
                format!("mode {} at {} Hz", view.mode + 1, sig(f, 4))
            }
        }
        _ => "no mode".to_owned(),
    };
    let set = |a: Animation| super::send(&state, Action::SetAnimation(a));
    let toggle = super::send(&state, Action::SetPlaying(!view.playing));
    let amplitude = {
        let state = state.clone();
        Callback::from(move |e: InputEvent| {
            let input: HtmlInputElement = e.target_unchecked_into();
            if let Ok(v) = input.value().parse::<f64>() {
                state.dispatch(Action::SetAmplitude(v / 100.0));
            }
        })
    };
    // What the amplitude slider means: the forced response's true motion is magnified by a
    // factor; a mode shape has no size of its own.
    let scale_text = {
        let dofs = DofMap::new(&state.model.bodies);
        let motion = super::model_view::animated_motion(&state, &props.results, &dofs);
        let scale = display_scale(&state.file, &state.model, &dofs, &motion, view.amplitude);
        let exaggerated = view.amplitude >= 0.75;
        match view.animation {
            _ if scale <= 0.0 => String::new(),
            Animation::Forced => format!(
                "motion × {}{}",
                sig(scale, 2),
                if exaggerated {
                    " — exaggerated: parts may seem to pass through each other"
                } else if scale > 1.0 {
                    " (exaggerated)"
                } else {
                    ""
                }
            ),
            Animation::Mode => format!(
                "largest motion drawn at {} % of the model's size (a mode shape has no size of its own){}",
                sig(100.0 * LARGEST_MOTION * view.amplitude, 2),
                if exaggerated {
                    " — parts may seem to pass through each other"
                } else {
                    ""
                }
            ),
        }
    };
    html! {
        <div class="controls" role="group" aria-label="Animation">
            <fieldset class="animate-what">
                <legend class="visually-hidden">{ "Animate" }</legend>
                <label>
                    <input type="radio" name="animate" checked={view.animation == Animation::Mode} onchange={set(Animation::Mode)} />
                    { format!(" {mode_text}") }
                </label>
                <label>
                    <input type="radio" name="animate" id="animate-forced" checked={view.animation == Animation::Forced} onchange={set(Animation::Forced)} />
                    { format!(" forced response at {} Hz", sig(props.results.excitation_hz, 4)) }
                </label>
            </fieldset>
            // The button says what it does ("Pause" while playing); its state is the label.
            <button type="button" id="play-pause" class="button" onclick={toggle}>
                { if view.playing { "❚❚ Pause" } else { "▶ Play" } }
            </button>
            if view.animation == Animation::Mode {
                <span class="small muted" id="strain-hint">{ "Springs: line weight and % show each one's share of the mode's strain energy." }</span>
            }
            <label class="amplitude">
                { "amplitude " }
                <input type="range" id="amplitude" min="0" max="100" step="1" value={format!("{:.0}", view.amplitude * 100.0)} oninput={amplitude}
                    aria-describedby="motion-scale" />
            </label>
            <span class="motion-scale small muted" id="motion-scale">{ scale_text }</span>
        </div>
    }
}

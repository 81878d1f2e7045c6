//! The editable fields of one target, as inputs: a text field for numbers and names, a menu
//! for choices, a checkbox for flags. Every typed value goes through the model's checks; a
//! refused value keeps its text in the field with the reason beside it. Inputs keep their
//! identity across edits, so focus stays in a field after Enter or Tab.

use web_sys::{HtmlInputElement, HtmlSelectElement};
use yew::prelude::*;

use super::StateHandle;
use crate::doc::fields::{Input, Shown, field_specs};
use crate::doc::{Action, Target};

#[derive(Properties, PartialEq)]
pub struct Props {
    pub target: Target,
    /// Show only these keys (all when `None`).
    #[prop_or_default]
    pub only: Option<Vec<&'static str>>,
}

/// The page id of a field: `field-body0-mass`, `field-spring2-at-x`.
pub fn field_id(target: Target, key: &str) -> String {
    format!("field-{}-{}", target.key(), key.replace('.', "-"))
}

/// A note under a field whose shown value is not given in the file.
fn derived_note(key: &str) -> &'static str {
    match key {
        "inertia" => "derived from the outline",
        "excitation_hz" => "not set: the page opens on the first natural frequency",
        _ => "not set: the body's centre",
    }
}

/// Escape and undo in a text field. Escape takes back what was typed (and a refusal's text),
/// leaving the model and the selection as they were; pressed again, with nothing typed, it
/// goes on to the page (which closes the part). Ctrl/Cmd+Z and the redo keys undo the model's
/// last change when nothing is being typed (after Enter, say); while a value is being typed
/// they are the field's own.
fn field_keys(
    state: &StateHandle,
    target: Target,
    shown: String,
    stored: String,
    refused: bool,
) -> Callback<KeyboardEvent> {
    let dispatcher = state.dispatcher();
    Callback::from(move |e: KeyboardEvent| {
        let input: HtmlInputElement = e.target_unchecked_into();
        let typing = input.value() != shown;
        if e.key() == "Escape" {
            if typing || refused {
                e.prevent_default();
                input.set_value(&stored);
                if refused {
                    // Selecting the part again clears the refusal shown under the field.
                    dispatcher.dispatch(Action::Select(Some(target)));
                }
            }
            return;
        }
        let Some(action) = super::undo_key(&e).filter(|_| !typing) else {
            return;
        };
        e.prevent_default();
        dispatcher.dispatch(action);
    })
}

#[component]
pub fn Fields(props: &Props) -> Html {
    let state = use_context::<StateHandle>().expect("state context");
    let target = props.target;
    let locked = state.present;
    let specs = field_specs(&state.file, &state.model, target);
    let rows = specs
        .into_iter()
        .filter(|s| props.only.as_ref().is_none_or(|k| k.contains(&s.key.as_str())))
        .map(|spec| {
            let id = field_id(target, &spec.key);
            let error = state
                .edit_error
                .as_ref()
                .filter(|e| e.target == target && e.key == spec.key);
            let send = {
                let state = state.clone();
                let key = spec.key.clone();
                move |text: String| {
                    state.dispatch(Action::Edit {
                        target,
                        key: key.clone(),
                        text,
                    })
                }
            };
            let error_id = format!("{id}-error");
            let label = if spec.unit.is_empty() {
                spec.label.clone()
            } else {
                format!("{} ({})", spec.label, spec.unit)
            };
            let control = match &spec.input {
                Input::Number | Input::Text => {
                    // A derived value (an inertia from the outline) to four digits: it is
                    // read, not typed, and 0.10833333333333334 reads as noise.
                    let stored = match spec.value.number() {
                        Some(v) if spec.derived => crate::draw::format::sig(v, 4),
                        _ => spec.value.text(),
                    };
                    let text = error.map_or_else(|| stored.clone(), |e| e.text.clone());
                    let onchange = Callback::from(move |e: Event| {
                        let input: HtmlInputElement = e.target_unchecked_into();
                        send(input.value());
                    });
                    let onkeydown = field_keys(&state, target, text.clone(), stored, error.is_some());
                    let numeric = spec.input == Input::Number;
                    html! {
                        <input id={id.clone()} key={id.clone()} type="text"
                            inputmode={if numeric { "decimal" } else { "text" }}
                            class={classes!(numeric.then_some("number"))}
                            autocomplete="off" spellcheck="false" value={text} onchange={onchange} onkeydown={onkeydown}
                            disabled={locked}
                            aria-invalid={error.is_some().to_string()}
                            aria-describedby={error.map(|_| error_id.clone())} />
                    }
                }
                Input::Choice(options) => {
                    let current = match &spec.value {
                        Shown::Choice(v) => v.clone(),
                        other => other.text(),
                    };
                    let onchange = Callback::from(move |e: Event| {
                        let select: HtmlSelectElement = e.target_unchecked_into();
                        send(select.value());
                    });
                    html! {
                        <select id={id.clone()} key={id.clone()} onchange={onchange} disabled={locked}>
                            { for options.iter().map(|(v, l)| html! {
                                <option value={v.clone()} selected={*v == current}>{ l.clone() }</option>
                            }) }
                        </select>
                    }
                }
                Input::Flag => {
                    let on = matches!(spec.value, Shown::Flag(true));
                    let onchange = Callback::from(move |e: Event| {
                        let input: HtmlInputElement = e.target_unchecked_into();
                        send(input.checked().to_string());
                    });
                    html! {
                        <input id={id.clone()} key={id.clone()} type="checkbox" checked={on}
                            onchange={onchange} disabled={locked} />
                    }
                }
            };
            // A choice or a text without a unit takes the unit's column too ("body “block”"
            // is not cut to "body “b" in the inspector beside the model).
            let wide = spec.unit.is_empty() && matches!(spec.input, Input::Choice(_) | Input::Text);
            let unit = if spec.input == Input::Flag || wide {
                html! {}
            } else {
                html! { <span class="unit" aria-hidden="true">{ spec.unit }</span> }
            };
            html! {
                <div class={classes!("field", error.is_some().then_some("invalid"), (spec.input == Input::Flag).then_some("flag"), wide.then_some("wide"))}
                    key={spec.key.clone()}>
                    <label for={id.clone()}>
                        <span class="visually-hidden">{ label }</span>
                        <span aria-hidden="true">{ spec.label.clone() }</span>
                    </label>
                    { control }
                    { unit }
                    if spec.derived {
                        <span class="derived small">{ derived_note(&spec.key) }</span>
                    }
                    if let Some(e) = error {
                        <p class="field-error" id={error_id} role="alert">{ e.message.clone() }</p>
                    }
                </div>
            }
        });
    html! { <div class="fields">{ for rows }</div> }
}

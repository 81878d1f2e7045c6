//! The properties panel: the list of the model's parts (choosing one shows its numbers in the
//! inspector beside it), the model's name and description, Rayleigh damping and the frequency
//! range. Every typed value goes through the model's checks.

use yew::prelude::*;

use super::StateHandle;
use super::fields::Fields;
use crate::doc::fields::title;
use crate::doc::{Action, Target};

#[component]
pub fn Properties() -> Html {
    let state = use_context::<StateHandle>().expect("state context");
    let file = &state.file;
    let item = |target: Target, label: String| {
        let selected = state.selection == Some(target);
        let onclick = {
            let state = state.clone();
            Callback::from(move |e: MouseEvent| {
                state.dispatch(Action::Select(if selected { None } else { Some(target) }));
                // Chosen with the keyboard (a click of no clicks), the part's numbers are what
                // the student came for: its first field. (A tap keeps a phone's keyboard shut.)
                if !selected && e.detail() == 0 {
                    super::focus_soon("#inspector input, #inspector select");
                }
            })
        };
        html! {
            <li><button type="button" class={classes!("part", selected.then_some("selected"))} aria-pressed={selected.to_string()}
                onclick={onclick} id={format!("part-{}", target.key())}>{ label }</button></li>
        }
    };
    let group = |heading: &str, items: Vec<Html>| {
        if items.is_empty() {
            return html! {};
        }
        html! { <div class="part-group"><h3>{ heading.to_owned() }</h3><ul class="parts">{ for items }</ul></div> }
    };
    let bodies = file
        .bodies
        .iter()
        .enumerate()
        .map(|(i, b)| item(Target::Body(i), b.id.clone()))
        .collect();
    let springs = file
        .springs
        .iter()
        .enumerate()
        .map(|(i, s)| item(Target::Spring(i), format!("{} ({})", s.id, s.kind.name())))
        .collect();
    let dashpots = file
        .dashpots
        .iter()
        .enumerate()
        .map(|(i, d)| item(Target::Dashpot(i), format!("{} ({})", d.id, d.kind.name())))
        .collect();
    let loads = file
        .loads
        .iter()
        .enumerate()
        .map(|(i, l)| {
            item(
                Target::Load(i),
                format!("{} ({})", l.id, l.kind.name().replace('_', " ")),
            )
        })
        .collect();
    let outputs = (0..file.analysis.as_ref().map_or(0, |a| a.outputs.len()))
        .filter_map(|i| {
            Target::Output(i)
                .id(file)
                .map(|id| item(Target::Output(i), id))
        })
        .collect();
    let empty = file.bodies.is_empty().then(|| {
        html! { <p class="muted small">{ "No parts yet: choose Body in the toolbar and drag out an outline." }</p> }
    });
    html! {
        <div class="properties">
            <div class="part-list">
                { for empty }
                { group("Bodies", bodies) }
                { group("Springs", springs) }
                { group("Dashpots", dashpots) }
                { group("Loads", loads) }
                { group("Outputs", outputs) }
            </div>
            <p class="muted small">{ "Choose a part here or click it in the model view: its numbers open beside it." }</p>
            <div class="always">
                <h3>{ title(file, Target::Model).unwrap_or_default() }</h3>
                <Fields target={Target::Model} />
                <h3>{ title(file, Target::Rayleigh).unwrap_or_default() }</h3>
                <Fields target={Target::Rayleigh} />
                <h3>{ title(file, Target::Analysis).unwrap_or_default() }</h3>
                <Fields target={Target::Analysis} />
            </div>
        </div>
    }
}

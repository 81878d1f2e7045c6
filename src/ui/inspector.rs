//! The inspector: the selected part's numbers, shown beside the part in the model view (under
//! it on a narrow screen), with the calculators a student needs while building: a body's mass
//! from a plate of its outline, a coil spring's stiffness from its wire.

use web_sys::HtmlInputElement;
use yew::prelude::*;

use super::StateHandle;
use super::fields::Fields;
use crate::doc::edit::{PLATE_THICKNESS_M, STEEL_DENSITY, coil_from_wire, plate_mass};
use crate::doc::fields::{parse_number, title};
use crate::doc::{Action, Edit, Target};
use crate::draw::format::{sig, with_unit};
use crate::model::LinkKind;

#[derive(Properties, PartialEq)]
pub struct Props {
    pub target: Target,
}

/// A small number input of a calculator, holding its own text.
fn calc_input(id: &str, label: &str, unit: &str, value: &UseStateHandle<String>) -> Html {
    let on_input = {
        let value = value.clone();
        Callback::from(move |e: InputEvent| {
            let input: HtmlInputElement = e.target_unchecked_into();
            value.set(input.value());
        })
    };
    html! {
        <label class="calc-field">
            <span>{ label.to_owned() }</span>
            <input id={id.to_owned()} type="text" inputmode="decimal" value={(**value).clone()} oninput={on_input}
                aria-label={format!("{label} ({unit})")} />
            <span class="unit">{ unit.to_owned() }</span>
        </label>
    }
}

#[derive(Properties, PartialEq)]
struct BodyCalcProps {
    body: usize,
}

/// Mass (and inertia) from a plate: area × density × thickness.
#[component]
fn PlateCalculator(props: &BodyCalcProps) -> Html {
    let state = use_context::<StateHandle>().expect("state context");
    let density = use_state(|| format!("{STEEL_DENSITY}"));
    let thickness = use_state(|| format!("{}", PLATE_THICKNESS_M * 1e3));
    let shape = state.file.bodies.get(props.body).and_then(|b| b.shape);
    let read = (parse_number(&density), parse_number(&thickness));
    let result = match (shape, read) {
        (None, _) => Err("give the body an outline first".to_owned()),
        (Some(_), (Err(e), _) | (_, Err(e))) => Err(e),
        (Some(_), (Ok(d), Ok(t))) if d <= 0.0 || t <= 0.0 => {
            Err("density and thickness must be > 0".to_owned())
        }
        (Some(s), (Ok(d), Ok(t))) => Ok((d, t * 1e-3, plate_mass(s, d, t * 1e-3))),
    };
    let apply = {
        let state = state.clone();
        let body = props.body;
        let result = result.clone();
        Callback::from(move |_| {
            if let Ok((density, thickness, _)) = result {
                state.dispatch(Action::Apply(Edit::PlateMass {
                    body,
                    density,
                    thickness,
                }));
            }
        })
    };
    html! {
        <details class="calculator" id="plate-calculator">
            <summary>{ "Mass from a plate" }</summary>
            { calc_input("plate-density", "density", "kg/m³", &density) }
            { calc_input("plate-thickness", "thickness", "mm", &thickness) }
            <p class="small">
                { match &result {
                    Ok((_, _, m)) => format!("m = area × density × thickness = {} kg; the inertia follows from the outline.", sig(*m, 4)),
                    Err(e) => e.clone(),
                } }
            </p>
            <button type="button" class="button" onclick={apply} disabled={result.is_err() || state.present}>{ "Use this mass" }</button>
        </details>
    }
}

#[derive(Properties, PartialEq)]
struct CoilCalcProps {
    spring: usize,
}

/// A helical spring's stiffness from its wire: k = G d⁴ / (8 D³ n).
#[component]
fn WireCalculator(props: &CoilCalcProps) -> Html {
    let state = use_context::<StateHandle>().expect("state context");
    let g = use_state(|| "79.3".to_owned());
    let d = use_state(|| "2".to_owned());
    let coil = use_state(|| "20".to_owned());
    let n = use_state(|| "8".to_owned());
    let read = [&g, &d, &coil, &n].map(|v| parse_number(v));
    let (result, note) = match read {
        [Ok(g), Ok(d), Ok(c), Ok(n)] => match coil_from_wire(g * 1e9, d * 1e-3, c * 1e-3, n) {
            Ok((k, note)) => (Ok(k), note),
            Err(e) => (Err(e), None),
        },
        [a, b, c, e] => (
            Err([a, b, c, e]
                .into_iter()
                .find_map(Result::err)
                .unwrap_or_default()),
            None,
        ),
    };
    let apply = {
        let state = state.clone();
        let spring = props.spring;
        let result = result.clone();
        Callback::from(move |_| {
            if let Ok(k) = result {
                state.dispatch(Action::Edit {
                    target: Target::Spring(spring),
                    key: "k".to_owned(),
                    text: format!("{}", crate::doc::edit::round_sig(k, 6)),
                });
            }
        })
    };
    html! {
        <details class="calculator" id="wire-calculator">
            <summary>{ "Stiffness from the wire" }</summary>
            { calc_input("wire-g", "shear modulus G", "GPa", &g) }
            { calc_input("wire-d", "wire diameter d", "mm", &d) }
            { calc_input("wire-coil", "coil diameter D", "mm", &coil) }
            { calc_input("wire-n", "active coils n", "", &n) }
            <p class="small">
                { match &result {
                    Ok(k) => format!("k = G d⁴ / (8 D³ n) = {}", with_unit(*k, "N/m")),
                    Err(e) => e.clone(),
                } }
            </p>
            if let Some(note) = note {
                <p class="small calc-note" id="wire-note">{ note }</p>
            }
            <button type="button" class="button" onclick={apply} disabled={result.is_err() || state.present}>{ "Use this stiffness" }</button>
        </details>
    }
}

#[component]
pub fn Inspector(props: &Props) -> Html {
    let state = use_context::<StateHandle>().expect("state context");
    let target = props.target;
    let Some(name) = title(&state.file, target) else {
        return html! {};
    };
    let close = super::send(&state, Action::Select(None));
    let delete = super::send(&state, Action::RequestDelete(target));
    let extra = match target {
        Target::Body(j) => html! { <PlateCalculator body={j} /> },
        Target::Spring(i)
            if state
                .file
                .springs
                .get(i)
                .is_some_and(|s| s.kind == LinkKind::Coil) =>
        {
            html! { <WireCalculator spring={i} /> }
        }
        Target::Load(i)
            if state
                .file
                .loads
                .get(i)
                .is_some_and(|l| l.harmonics.is_some()) =>
        {
            let add = {
                let state = state.clone();
                Callback::from(move |_| {
                    state.dispatch(Action::Apply(Edit::AddHarmonic { load: i }))
                })
            };
            let count = state.file.loads[i].harmonics.as_ref().map_or(0, Vec::len);
            let remove = {
                let state = state.clone();
                Callback::from(move |_| {
                    state.dispatch(Action::Apply(Edit::RemoveHarmonic {
                        load: i,
                        term: count.saturating_sub(1),
                    }))
                })
            };
            html! {
                <div class="button-row">
                    <button type="button" class="button" onclick={add} disabled={state.present}>{ "Add a term" }</button>
                    <button type="button" class="button" onclick={remove} disabled={state.present || count <= 1}>{ "Remove the last term" }</button>
                </div>
            }
        }
        _ => html! {},
    };
    html! {
        <div class="inspector-card">
            <div class="inspector-head">
                <h3 id="selected-title">{ name }</h3>
                <button type="button" class="icon-button" onclick={close} aria-label="Close the part's numbers" title="Close (Esc)">{ "×" }</button>
            </div>
            <Fields target={target} />
            { extra }
            <div class="button-row">
                <button type="button" class="button danger" id="delete-part" onclick={delete} disabled={state.present}>{ "Delete" }</button>
            </div>
        </div>
    }
}

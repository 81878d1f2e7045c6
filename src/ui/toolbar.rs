//! The editor's toolbar over the model view: the tools (each with its key), undo and redo, the
//! present-mode lock, and the options of the chosen tool (a new body's outline and mass, an
//! output's axis, a guide's motions and angle).

use web_sys::{HtmlInputElement, HtmlSelectElement};
use yew::prelude::*;

use super::StateHandle;
use crate::doc::fields::parse_number;
use crate::doc::{Action, BodyShape, MassFrom, Tool, ToolOptions};
use crate::model::Axis;

/// A small inline icon for a tool (SVG, 20 px), so the buttons read at a glance.
fn icon(tool: Tool) -> Html {
    let path = match tool {
        Tool::Select => "M5 3 L5 16 L8.5 12.5 L11 18 L13 17 L10.5 11.5 L15 11.5 Z",
        Tool::Body => "M3 6 H17 V15 H3 Z",
        Tool::Bushing => "M6 6 H14 V14 H6 Z M6 10 H14 M10 6 V14",
        Tool::Coil => "M2 10 H5 L6.5 6 L9 14 L11 6 L13.5 14 L15 10 H18",
        Tool::Dashpot => "M2 10 H9 M7 6 V14 M5 6 H13 V14 H5 M13 10 H18",
        Tool::Force => "M3 10 H14 M11 6 L16 10 L11 14",
        Tool::Unbalance => {
            "M7 10 m-4 0 a4 4 0 1 0 8 0 a4 4 0 1 0 -8 0 M13 10 m-4 0 a4 4 0 1 0 8 0 a4 4 0 1 0 -8 0"
        }
        Tool::Output => "M10 3 V17 M3 10 H17 M10 10 m-3 0 a3 3 0 1 0 6 0 a3 3 0 1 0 -6 0",
        Tool::Guide => "M3 7 H17 M3 13 H17 M8 10 H12",
        Tool::Delete => "M5 5 L15 15 M15 5 L5 15",
        Tool::DamperPoint => "M10 3 V17 M3 10 H17",
    };
    html! {
        <svg class="tool-icon" width="20" height="20" viewBox="0 0 20 20" aria-hidden="true">
            <path d={path} fill="none" stroke="currentColor" stroke-width="1.6" stroke-linejoin="round" stroke-linecap="round" />
        </svg>
    }
}

/// A padlock, shut when `locked`.
fn lock_icon(locked: bool) -> Html {
    let shackle = if locked {
        "M6.5 9 V6.5 a3.5 3.5 0 0 1 7 0 V9"
    } else {
        "M6.5 9 V6.5 a3.5 3.5 0 0 1 7 0 V6"
    };
    html! {
        <svg class="tool-icon" width="20" height="20" viewBox="0 0 20 20" aria-hidden="true">
            <path d={shackle} fill="none" stroke="currentColor" stroke-width="1.6" />
            <rect x="4.5" y="9" width="11" height="8" rx="1.5" fill="currentColor" />
        </svg>
    }
}

#[component]
pub fn Toolbar() -> Html {
    let state = use_context::<StateHandle>().expect("state context");
    let locked = state.present;
    let tools = Tool::ALL.iter().map(|&tool| {
        let pressed = state.tool == tool;
        let onclick = super::send(&state, Action::SetTool(tool));
        let key = tool.key().to_ascii_uppercase();
        html! {
            <button type="button" class={classes!("tool", pressed.then_some("active"))} data-tool={tool.name()}
                aria-pressed={pressed.to_string()} onclick={onclick} disabled={locked && tool != Tool::Select}
                aria-label={tool.label()}
                title={format!("{} ({key})", tool.label())} aria-keyshortcuts={key.to_string()}>
                { icon(tool) }<span class="tool-label">{ tool.label() }</span>
            </button>
        }
    });
    let undo = super::send(&state, Action::Undo);
    let redo = super::send(&state, Action::Redo);
    let present = super::send(&state, Action::SetPresent(!locked));
    html! {
        <div class="toolbar-wrap">
            <div class="toolbar" role="toolbar" aria-label="Editing tools">
                <div class="tools">{ for tools }</div>
                <div class="history">
                    <button type="button" class="tool" id="undo" onclick={undo} disabled={!state.can_undo() || locked}
                        title="Undo (Ctrl+Z)" aria-label="Undo" aria-keyshortcuts="Control+Z Meta+Z">{ "↶" }<span class="tool-label">{ "Undo" }</span></button>
                    <button type="button" class="tool" id="redo" onclick={redo} disabled={!state.can_redo() || locked}
                        title="Redo (Ctrl+Shift+Z, Ctrl+Y)" aria-label="Redo" aria-keyshortcuts="Control+Shift+Z Control+Y Meta+Shift+Z">{ "↷" }<span class="tool-label">{ "Redo" }</span></button>
                    <button type="button" class={classes!("tool", locked.then_some("active"))} id="present" onclick={present}
                        aria-pressed={locked.to_string()} aria-label="Present mode (locks the model)"
                        title="Present mode: the view pans, zooms and selects, but nothing can be moved by accident">
                        { lock_icon(locked) }<span class="present-label">{ if locked { "Locked" } else { "Present" } }</span>
                    </button>
                </div>
            </div>
            <ToolOptionsBar />
        </div>
    }
}

/// The options of the chosen tool, in one line under the toolbar.
#[component]
fn ToolOptionsBar() -> Html {
    let state = use_context::<StateHandle>().expect("state context");
    let options = state.tool_options;
    let set = {
        let state = state.clone();
        move |f: fn(&mut ToolOptions, &str), value: String| {
            let mut o = state.tool_options;
            f(&mut o, &value);
            state.dispatch(Action::SetToolOptions(o));
        }
    };
    let select = |f: fn(&mut ToolOptions, &str)| {
        let set = set.clone();
        Callback::from(move |e: Event| {
            let s: HtmlSelectElement = e.target_unchecked_into();
            set(f, s.value());
        })
    };
    // A typed option: taken, or refused with the reason on the hint line and the field put
    // back to the value in use (`shown`), so that what it shows is what the tool does.
    let number = |f: fn(&mut ToolOptions, &str) -> Result<(), String>, shown: String| {
        let state = state.clone();
        Callback::from(move |e: Event| {
            let s: HtmlInputElement = e.target_unchecked_into();
            let mut o = state.tool_options;
            match f(&mut o, &s.value()) {
                Ok(()) => state.dispatch(Action::SetToolOptions(o)),
                Err(why) => {
                    s.set_value(&shown);
                    state.dispatch(Action::RefuseToolOption(why));
                }
            }
        })
    };
    let flag = |k: usize| {
        let set = set.clone();
        Callback::from(move |e: Event| {
            let s: HtmlInputElement = e.target_unchecked_into();
            let f: fn(&mut ToolOptions, &str) = match k {
                0 => |o, v| o.guide_free[0] = v == "true",
                1 => |o, v| o.guide_free[1] = v == "true",
                _ => |o, v| o.guide_free[2] = v == "true",
            };
            set(f, s.checked().to_string());
        })
    };
    let body = match state.tool {
        Tool::Body => {
            let (plate, density, thickness, mass) = match options.mass {
                MassFrom::Plate { density, thickness } => (true, density, thickness, 1.0),
                MassFrom::Given(m) => (
                    false,
                    crate::doc::edit::STEEL_DENSITY,
                    crate::doc::edit::PLATE_THICKNESS_M,
                    m,
                ),
            };
            html! {
                <>
                <label>{ "outline " }
                    <select id="tool-body-shape" onchange={select(|o, v| o.body_shape = if v == "circle" { BodyShape::Circle } else { BodyShape::Rect })}>
                        <option value="rect" selected={options.body_shape == BodyShape::Rect}>{ "rectangle" }</option>
                        <option value="circle" selected={options.body_shape == BodyShape::Circle}>{ "circle" }</option>
                    </select>
                </label>
                <label>{ "mass " }
                    <select id="tool-body-mass" onchange={select(|o, v| o.mass = if v == "given" {
                        MassFrom::Given(match o.mass { MassFrom::Given(m) => m, MassFrom::Plate { .. } => 1.0 })
                    } else {
                        MassFrom::Plate { density: crate::doc::edit::STEEL_DENSITY, thickness: crate::doc::edit::PLATE_THICKNESS_M }
                    })}>
                        <option value="plate" selected={plate}>{ "from a plate" }</option>
                        <option value="given" selected={!plate}>{ "typed" }</option>
                    </select>
                </label>
                if plate {
                    <label>{ "density " }
                        <input type="text" inputmode="decimal" class="short" id="tool-density" value={format!("{density}")}
                            onchange={number(|o, v| {
                                let d = positive("density", v)?;
                                if let MassFrom::Plate { thickness, .. } = o.mass {
                                    o.mass = MassFrom::Plate { density: d, thickness };
                                }
                                Ok(())
                            }, format!("{density}"))} aria-label="density (kg/m³)" />{ " kg/m³" }
                    </label>
                    <label>{ "thickness " }
                        <input type="text" inputmode="decimal" class="short" id="tool-thickness" value={format!("{}", thickness * 1e3)}
                            onchange={number(|o, v| {
                                let t = positive("thickness", v)?;
                                if let MassFrom::Plate { density, .. } = o.mass {
                                    o.mass = MassFrom::Plate { density, thickness: t * 1e-3 };
                                }
                                Ok(())
                            }, format!("{}", thickness * 1e3))} aria-label="thickness (mm)" />{ " mm" }
                    </label>
                } else {
                    <label>{ "mass " }
                        <input type="text" inputmode="decimal" class="short" id="tool-mass" value={format!("{mass}")}
                            onchange={number(|o, v| {
                                o.mass = MassFrom::Given(positive("mass", v)?);
                                Ok(())
                            }, format!("{mass}"))}
                            aria-label="mass (kg)" />{ " kg" }
                    </label>
                }
                </>
            }
        }
        Tool::Output => html! {
            <label>{ "motion " }
                <select id="tool-output-axis" onchange={select(|o, v| o.output_axis = Axis::parse(v).unwrap_or(Axis::Y))}>
                    { for Axis::ALL.iter().map(|a| html! { <option value={a.name()} selected={options.output_axis == *a}>{ a.name() }</option> }) }
                </select>
            </label>
        },
        Tool::Guide => html! {
            <>
            <span>{ "free to move: " }</span>
            { for Axis::ALL.iter().map(|a| html! {
                <label class="check"><input type="checkbox" id={format!("tool-guide-{}", a.name())} checked={options.guide_free[a.index()]} onchange={flag(a.index())} />{ format!(" {}", a.name()) }</label>
            }) }
            <label>{ "angle " }
                <input type="text" inputmode="decimal" class="short" id="tool-guide-angle" value={format!("{}", options.guide_angle_deg)}
                    onchange={number(|o, v| {
                        o.guide_angle_deg = parse_number(v).map_err(|e| format!("guide angle: {e}"))?;
                        Ok(())
                    }, format!("{}", options.guide_angle_deg))} aria-label="guide angle (°)" />{ "°" }
            </label>
            </>
        },
        _ => html! {},
    };
    html! { <div class="tool-options" aria-label="Tool options">{ body }</div> }
}

/// A tool option that must be a number above 0, or why it is not (`what` names it).
fn positive(what: &str, text: &str) -> Result<f64, String> {
    match parse_number(text) {
        Ok(v) if v > 0.0 => Ok(v),
        Ok(_) => Err(format!("{what} must be more than 0, got {}", text.trim())),
        Err(e) => Err(format!("{what}: {e}")),
    }
}

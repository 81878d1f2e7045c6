//! The glass-box panel under the model view: what the analysis does inside, in three views —
//! the paper's method step by step, the energy of each mode, and (for a model with a periodic
//! load) the periodic response. One view is open at a time.
//!
//! The views are HTML text ([`crate::draw::markup`]) in one raw node, listened to by
//! delegation: a spring's button chooses the spring (as clicking it in the model view does),
//! a window's buttons move a large table's window, pointing at (or focusing) an entry of K
//! names the springs that make it up, in place, without a render. A closed panel computes
//! nothing; an open one derives its tables once per analysis (step 6 once per cursor
//! position), and not while a drag goes on: the views then keep the drag's first model and
//! catch up when it ends.

use std::cell::RefCell;
use std::rc::Rc;

use wasm_bindgen::JsCast;
use web_sys::{Element, HtmlCanvasElement, HtmlElement, HtmlSelectElement};
use yew::prelude::*;

use super::StateHandle;
use super::results::Results;
use crate::doc::Target;
use crate::draw::glass::{amplitude_table, damping_table, entry_breakdown, stiffness_unit};
use crate::draw::markup::{self, MethodInput, Windows};
use crate::draw::method::{MethodSteps, modal_amplitudes};
use crate::draw::periodic::{
    LoadHarmonic, OutputPeriod, base_hz, load_harmonics, near_resonance_warnings, output_period,
    samples_per_period,
};
use crate::draw::periodic_chart::{draw_harmonics, draw_period};
use crate::solver::{DampedPoles, PeriodicResponse, periodic_response, uncoupled};

#[derive(Properties, PartialEq)]
pub struct Props {
    pub results: Results,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum View {
    Method,
    Energy,
    Periodic,
}

/// The largest models (DOFs) whose Method view the page computes: its modal matrices are
/// products of n × n matrices, about 0.1 s at 150 DOFs in the page and 6 s at 1500, so above
/// the size the page analyses live ([`super::worker::LIVE_DOFS`]) the view says so instead.
const METHOD_DOFS: usize = super::worker::LIVE_DOFS;

/// What the views keep between renders.
#[derive(Default)]
struct Ui {
    /// The spring chosen here or in the model view.
    spring: Option<usize>,
    /// The model view's selection as last seen, to follow it when it changes.
    selection: Option<Target>,
    /// The periodic view's output.
    output: usize,
    windows: Windows,
    /// The element to give the keyboard focus back to after the text is replaced.
    refocus: Option<String>,
}

/// One rendering of the open view: its texts (the Method view's one per step) and what its
/// canvases draw.
struct Shown {
    html: Vec<AttrValue>,
    bars: Option<Rc<Vec<LoadHarmonic>>>,
    period: Option<Rc<OutputPeriod>>,
}

/// The element of `e`'s target (or its nearest ancestor) that matches `selector`.
fn closest(e: &Event, selector: &str) -> Option<Element> {
    e.target_dyn_into::<Element>()?.closest(selector).ok()?
}

#[component]
pub fn GlassBox(props: &Props) -> Html {
    let state = use_context::<StateHandle>().expect("state context");
    // One handle for the closures below (cloning the results' many handles each time costs
    // the page code).
    let r = Rc::new(props.results.clone());
    let open = use_state(|| None::<View>);
    let ui = use_mut_ref(Ui::default);
    let version = use_state(|| 0u32);
    let size = use_state(|| (0.0f64, 0.0f64, 1.0f64));
    let body_ref = use_node_ref();

    let periodic = base_hz(&r.model).is_some();
    let view = (*open).filter(|v| *v != View::Periodic || periodic);
    // A drag recomputes the analysis every frame: the views wait for its end.
    let frozen = use_mut_ref(|| r.key.revision);
    if state.gesture.is_none() {
        *frozen.borrow_mut() = r.key.revision;
    }
    let revision = *frozen.borrow();
    {
        let mut u = ui.borrow_mut();
        if u.selection != state.selection {
            u.selection = state.selection;
            if let Some(Target::Spring(i)) = state.selection {
                u.spring = Some(i);
            }
        }
    }

    let steps = {
        let r = r.clone();
        use_memo((view == Some(View::Method), revision), move |(on, _)| {
            let a = r.analysis.as_ref().as_ref().ok().filter(|_| *on)?;
            (!a.assembly.is_empty() && a.assembly.len() <= METHOD_DOFS)
                .then(|| Rc::new(MethodSteps::new(&r.model, &a.assembly, &a.modes)))
        })
    };
    // With dashpots the resonance warnings use the damped poles, which arrive a moment later.
    let poles_known = r.poles().is_some();
    let response = {
        let r = r.clone();
        use_memo(
            (view == Some(View::Periodic), revision, poles_known),
            move |(on, _, _)| -> Option<Result<Rc<PeriodicResponse>, String>> {
                if !*on {
                    return None;
                }
                let a = match r.analysis.as_ref() {
                    Ok(a) => a,
                    Err(e) => return Some(Err(e.clone())),
                };
                let none = DampedPoles::default();
                let poles = r.poles().unwrap_or(&none);
                let samples = samples_per_period(&r.model);
                Some(
                    periodic_response(&r.model, &a.assembly, &a.modes, poles, samples)
                        .map(Rc::new)
                        .map_err(|e| e.to_string()),
                )
            },
        )
    };
    let cursor = (view == Some(View::Method)).then_some(r.key.excitation_bits);
    let mode = (view == Some(View::Energy)).then_some(state.view.mode);
    // What the shown text depends on; the canvases and the focus follow it (a key, not the
    // text's address, which a new text may reuse once the old one is freed).
    let shown_key = (view, revision, *version, cursor, mode, r.key.refined);
    let shown = {
        let (r, ui, steps, response) = (r.clone(), ui.clone(), steps.clone(), response.clone());
        use_memo(shown_key, move |_| {
            let mut out = String::new();
            let mut parts = Vec::new();
            let mut u = ui.borrow_mut();
            let (mut bars, mut period) = (None, None);
            let failed = |out: &mut String, why: &str| {
                out.push_str("<p class=\"muted\">");
                markup::escape(out, why);
                out.push_str("</p>");
            };
            let analysis = r.analysis.as_ref().as_ref();
            match (view, analysis) {
                (None, _) => {}
                (Some(_), Err(e)) => failed(&mut out, &format!("No analysis: {e}")),
                (Some(View::Method), Ok(a)) => match steps.as_ref() {
                    Some(s) => {
                        let exact: Option<Vec<Option<f64>>> =
                            r.damping().map(|d| d.iter().map(|m| m.ratio).collect());
                        let list =
                            modal_amplitudes(&r.model, &a.assembly, &a.modes, r.excitation_hz);
                        let ids: Vec<String> =
                            r.model.springs.iter().map(|l| l.id.clone()).collect();
                        let input = MethodInput {
                            steps: s,
                            ids: &ids,
                            spring: u.spring,
                            damping: &damping_table(s, exact.as_deref()),
                            amplitudes: &amplitude_table(&list, &a.modes),
                            cursor_hz: r.excitation_hz,
                        };
                        parts = markup::method(&input, &mut u.windows);
                    }
                    None if a.assembly.len() > METHOD_DOFS => {
                        out.push_str("<p class=\"muted\" id=\"method-too-large\">");
                        markup::escape(
                            &mut out,
                            &format!(
                                "This model has {} DOFs: the page works through the method step \
                                 by step for models of up to {METHOD_DOFS}, as the products of its \
                                 n × n matrices would hold up the page (they grow as n³). \
                                 `damperlab matrices` on the command line prints M, A, G, \
                                 K = AᵀGA and C of any model.",
                                a.assembly.len()
                            ),
                        );
                        out.push_str("</p>");
                    }
                    None => failed(&mut out, "No matrices: the model has no degree of freedom."),
                },
                (Some(View::Energy), Ok(a)) => match r.energy() {
                    Some(e) if !a.modes.is_empty() => markup::energy(
                        &mut out,
                        &r.model,
                        &e,
                        &uncoupled(&a.assembly),
                        &a.modes,
                        state_mode(mode, a.modes.len()),
                        &mut u.windows,
                    ),
                    _ => failed(&mut out, "No modes: the model has no degree of freedom."),
                },
                (Some(View::Periodic), Ok(a)) => match response.as_ref() {
                    Some(Ok(p)) => {
                        let k = u.output.min(r.probes.len().saturating_sub(1));
                        let per = r
                            .probes
                            .get(k)
                            .map(|probe| Rc::new(output_period(&r.model, &a.assembly, p, probe)));
                        let warnings =
                            poles_known.then(|| near_resonance_warnings(&p.near_resonance));
                        markup::periodic(
                            &mut out,
                            p,
                            warnings.as_deref(),
                            &r.probes,
                            k,
                            per.as_deref(),
                        );
                        bars = Some(Rc::new(load_harmonics(&r.model)));
                        period = per;
                    }
                    Some(Err(why)) => failed(&mut out, &format!("No periodic response: {why}")),
                    None => {}
                },
            }
            parts.push(out);
            Shown {
                html: parts.into_iter().map(AttrValue::from).collect(),
                bars,
                period,
            }
        })
    };

    // The canvases are drawn after the text is in place, and again when the panel resizes;
    // the focus goes back to the button that replaced itself.
    {
        let (body_ref, size) = (body_ref.clone(), size.clone());
        use_effect_with((), move |_| {
            super::observe_size(body_ref.cast::<HtmlElement>(), move |w, h, dpr| {
                if (w, h, dpr) != *size {
                    size.set((w, h, dpr));
                }
            })
        });
    }
    {
        let (shown, ui) = (shown.clone(), ui.clone());
        use_effect_with(
            (shown_key, *size, state.large_text),
            move |&(_, (_, _, dpr), large)| {
                let legibility =
                    crate::draw::canvas::Legibility::new(super::page_font_px(large), large);
                let document = web_sys::window().and_then(|w| w.document());
                let canvas = |id: &str| -> Option<HtmlCanvasElement> {
                    let c: HtmlCanvasElement =
                        document.as_ref()?.get_element_by_id(id)?.dyn_into().ok()?;
                    let rect = Element::get_bounding_client_rect(&c);
                    (rect.width() > 0.0).then(|| {
                        c.set_width((rect.width() * dpr).round() as u32);
                        c.set_height((rect.height() * dpr).round() as u32);
                        c
                    })
                };
                if let (Some(bars), Some(c)) = (&shown.bars, canvas("periodic-harmonics")) {
                    let _ = draw_harmonics(&c, bars, dpr, legibility);
                }
                if let (Some(period), Some(c)) = (&shown.period, canvas("periodic-period")) {
                    let _ = draw_period(&c, period, dpr, legibility);
                }
                if let Some(selector) = ui.borrow_mut().refocus.take()
                    && let Some(el) = document
                        .and_then(|d| d.query_selector(&selector).ok().flatten())
                        .and_then(|e| e.dyn_into::<HtmlElement>().ok())
                {
                    let _ = el.focus();
                }
            },
        );
    }

    // Delegated events of the text: choose a spring, move a window, choose an output.
    let bump = {
        let version = version.clone();
        Rc::new(move || version.set(version.wrapping_add(1)))
    };
    let on_click = {
        let (ui, bump) = (ui.clone(), bump.clone());
        Callback::from(move |e: MouseEvent| {
            let mut u = ui.borrow_mut();
            if let Some(b) = closest(&e, "[data-spring]") {
                let i = b.get_attribute("data-spring").and_then(|v| v.parse().ok());
                u.spring = i;
                u.refocus = i.map(|i| format!("[data-spring=\"{i}\"]"));
            } else if let Some(b) = closest(&e, "[data-move]") {
                let how = b.get_attribute("data-move").unwrap_or_default();
                u.windows.shift(&how);
                u.refocus = Some(format!("[data-move=\"{how}\"]"));
            } else {
                return;
            }
            drop(u);
            bump();
        })
    };
    let on_change = {
        let (ui, bump) = (ui.clone(), bump.clone());
        Callback::from(move |e: Event| {
            if let Some(s) = e.target_dyn_into::<HtmlSelectElement>() {
                ui.borrow_mut().output = s.value().parse().unwrap_or(0);
                bump();
            }
        })
    };
    // Pointing at (or focusing) an entry of K: its springs, written in place.
    let last = Rc::new(RefCell::new(None::<Element>));
    let on_point = {
        let (steps, r) = (steps.clone(), r.clone());
        Rc::new(move |e: &Event| {
            let (Some(s), Some(cell)) = (steps.as_ref(), closest(e, "#method-K td")) else {
                return;
            };
            let index = |name: &str| cell.get_attribute(name)?.parse::<usize>().ok();
            let (Some(i), Some(j), Ok(a)) = (index("data-i"), index("data-j"), r.analysis.as_ref())
            else {
                return;
            };
            let dofs = &a.assembly.dofs.dofs;
            let ids: Vec<String> = r.model.springs.iter().map(|l| l.id.clone()).collect();
            let text = entry_breakdown(s, &ids, stiffness_unit(dofs[i].axis, dofs[j].axis), i, j);
            if let Some(p) = cell
                .owner_document()
                .and_then(|d| d.get_element_by_id("method-sources"))
            {
                p.set_text_content(Some(&text));
            }
            // The pointed entry is outlined (a class set in place: the text is not rebuilt).
            let mark = |el: &Element, on: bool| {
                let class = el.get_attribute("class").unwrap_or_default();
                let class = class.replace(" active", "");
                let _ = el.set_attribute("class", &if on { class + " active" } else { class });
            };
            if let Some(old) = last.replace(Some(cell.clone())) {
                mark(&old, false);
            }
            mark(&cell, true);
        })
    };
    let on_over = {
        let on_point = on_point.clone();
        Callback::from(move |e: MouseEvent| on_point(&e))
    };
    let on_focus = Callback::from(move |e: FocusEvent| on_point(&e));

    let tabs = [
        (View::Method, "Method", "glass-method", true),
        (View::Energy, "Energy", "glass-energy", true),
        (View::Periodic, "Periodic load", "glass-periodic", periodic),
    ]
    .into_iter()
    .filter(|t| t.3)
    .map(|(v, label, id, _)| {
        let on = view == Some(v);
        let onclick = {
            let open = open.clone();
            Callback::from(move |_| open.set((!on).then_some(v)))
        };
        html! {
            <button type="button" role="tab" class={classes!("tab", on.then_some("active"))} id={id}
                aria-selected={on.to_string()} aria-controls="glass-body" {onclick}>{ label }</button>
        }
    });
    // The tabs as a tab list is used from the keyboard: the arrow keys move to the previous
    // or next view (and open it), Escape closes the open one.
    let on_tab_key = {
        let open = open.clone();
        Callback::from(move |e: KeyboardEvent| {
            let step = match e.key().as_str() {
                "ArrowRight" | "ArrowDown" => 1,
                "ArrowLeft" | "ArrowUp" => -1,
                "Escape" => {
                    if open.is_some() {
                        e.prevent_default();
                        e.stop_propagation();
                        open.set(None);
                    }
                    return;
                }
                _ => return,
            };
            let Some(tab) = e.target_dyn_into::<Element>() else {
                return;
            };
            let next = if step > 0 {
                tab.next_element_sibling()
                    .or_else(|| tab.parent_element().and_then(|p| p.first_element_child()))
            } else {
                tab.previous_element_sibling()
                    .or_else(|| tab.parent_element().and_then(|p| p.last_element_child()))
            };
            // Open the view beside (a click would toggle it: shut when it is the open one).
            let view = |id: &str| match id {
                "glass-method" => Some(View::Method),
                "glass-energy" => Some(View::Energy),
                "glass-periodic" => Some(View::Periodic),
                _ => None,
            };
            if let Some(next) = next.and_then(|n| n.dyn_into::<HtmlElement>().ok())
                && let Some(v) = view(&next.id())
            {
                e.prevent_default();
                let _ = next.focus();
                open.set(Some(v));
            }
        })
    };
    let on_panel_key = {
        let open = open.clone();
        Callback::from(move |e: KeyboardEvent| {
            if e.key() == "Escape" && open.is_some() {
                e.stop_propagation();
                open.set(None);
            }
        })
    };
    let line = match view {
        None => {
            "How the numbers come about: the paper's method step by step with this model's matrices, which spring holds each mode's energy (and so moves its frequency), and the response to a periodic load. Choose a view; choose it again to close it."
        }
        Some(View::Method) => {
            "The matrices the solver builds and uses, step by step, as the paper describes them. Exact zeros are blank; values too small to matter beside their row and column are grey, and rounding errors (below a millionth of a millionth of them) read ≈0."
        }
        Some(View::Energy) => {
            "Where each mode keeps its energy, and so which spring to change to move its frequency."
        }
        Some(View::Periodic) => {
            "A periodic load is a sum of harmonics; the response is the sum of the responses to each."
        }
    };
    html! {
        <section class="panel panel-glass" aria-labelledby="glass-heading">
            <div class="glass-head">
                <h2 id="glass-heading">{ "Inside the analysis" }</h2>
                <div class="tabs" role="tablist" aria-label="Views" onkeydown={on_tab_key}>{ for tabs }</div>
            </div>
            <p class="small muted">{ line }</p>
            <div id="glass-body" role="tabpanel" aria-labelledby="glass-heading" ref={body_ref}
                onkeydown={on_panel_key} onclick={on_click} onchange={on_change} onmouseover={on_over} onfocusin={on_focus}>
                { for shown.html.iter().map(|h| Html::from_html_unchecked(h.clone())) }
            </div>
        </section>
    }
}

/// The mode the Energy view shows: the selected one, kept inside the modes.
fn state_mode(mode: Option<usize>, count: usize) -> usize {
    mode.unwrap_or(0).min(count.saturating_sub(1))
}

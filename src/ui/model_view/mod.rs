//! The model view: a canvas showing the document, animating the selected mode or the forced
//! response with requestAnimationFrame, and the editor's pointer input: select and drag parts
//! and handles, the tools' drafts, pan, wheel and pinch zoom, keys. Pointer events go through
//! the pure state machine of [`crate::draw::interaction`]; drawing and hit-testing use one
//! [`ViewTransform`] and one scene. The floating inspector of the selected part sits beside it.

mod painter;

use std::cell::RefCell;
use std::rc::Rc;

use gloo_render::{AnimationFrame, request_animation_frame};
use wasm_bindgen::JsCast;
use wasm_bindgen::closure::Closure;
use web_sys::{HtmlCanvasElement, HtmlElement};
use yew::prelude::*;

use super::StateHandle;
use super::inspector::Inspector;
use super::results::Results;
use super::telemetry;
use crate::doc::{Action, Animation, AppState, Edit, Tool};
use crate::draw::canvas::Legibility;
use crate::draw::interaction::{Context, Interaction, Out, Pointer, PointerKind};
use crate::draw::motion::display_scale;
use crate::model::C64;
use crate::solver::DofMap;

pub use painter::Painter;

/// Seconds per animation cycle, whatever the physical frequency (shown in the controls).
const CYCLE_S: f64 = 1.6;

#[derive(Properties, PartialEq)]
pub struct Props {
    pub results: Results,
}

/// Runs one animation frame and schedules the next; dropping the handle stops the loop.
fn schedule(
    painter: Rc<RefCell<Painter>>,
    handle: Rc<RefCell<Option<AnimationFrame>>>,
    start: f64,
) {
    let next = handle.clone();
    let frame = request_animation_frame(move |t| {
        {
            let mut p = painter.borrow_mut();
            p.phase = std::f64::consts::TAU * ((t - start) / 1000.0 / CYCLE_S).fract();
            // Nothing moves (no results for this model yet, as while a large model is being
            // analysed): the picture the last render painted stands, and the page stays idle.
            if !p.motion.is_empty() {
                p.paint();
            }
        }
        telemetry::frame_drawn();
        schedule(painter, next, start);
    });
    *handle.borrow_mut() = Some(frame);
}

/// A selection this soon (ms) after a finger touched the model view was made by that finger.
const TAP_CHOOSES_MS: f64 = 1000.0;

/// A pointer event as the state machine reads it (CSS px of the canvas).
fn pointer(e: &PointerEvent) -> Pointer {
    let kind = PointerKind::parse(&e.pointer_type());
    Pointer {
        id: e.pointer_id(),
        at: [e.offset_x() as f64, e.offset_y() as f64],
        kind,
        // Only the primary button of the primary pointer selects and edits; any touch or pen
        // contact counts (a second finger pinches).
        primary: (e.is_primary() || kind == PointerKind::Touch) && e.button() <= 0,
        shift: e.shift_key(),
        alt: e.alt_key(),
    }
}

/// Carries out what the state machine asked: actions to the reducer, views to the painter.
fn perform(outs: Vec<Out>, state: &StateHandle, painter: &RefCell<Painter>) {
    for out in outs {
        match out {
            Out::Act(action) => {
                if matches!(action, Action::Preview(_)) {
                    telemetry::pointer_edits();
                }
                state.dispatch(action);
            }
            Out::View(view) => {
                let mut p = painter.borrow_mut();
                p.view = Some(view);
                p.adjusted = true;
            }
        }
    }
}

#[component]
pub fn ModelView(props: &Props) -> Html {
    let state = use_context::<StateHandle>().expect("state context");
    let canvas_ref = use_node_ref();
    let box_ref = use_node_ref();
    let inspector_ref = use_node_ref();
    let coords_ref = use_node_ref();
    let r = &props.results;
    let painter = {
        let (file, model, probes) = (state.file.clone(), state.model.clone(), r.probes.clone());
        use_mut_ref(move || Painter::new(file, model, probes))
    };
    let interaction = use_mut_ref(Interaction::default);
    let frame = use_mut_ref(|| None::<AnimationFrame>);
    // The state as of the last render, for handlers that run between renders.
    let latest = use_mut_ref(|| (*state).clone());
    *latest.borrow_mut() = (*state).clone();

    // Refresh what frames draw after every render.
    {
        let painter = painter.clone();
        let canvas_ref = canvas_ref.clone();
        let (s, results) = ((*state).clone(), r.clone());
        use_effect(move || {
            let mut p = painter.borrow_mut();
            p.canvas = canvas_ref.cast::<HtmlCanvasElement>();
            p.file = s.file.clone();
            p.model = s.model.clone();
            p.selection = s.selection;
            p.editable = !s.present;
            // The chart's outputs of the current document (the results may trail it).
            p.probes = Rc::new(crate::doc::chart_probes(&s.model));
            let dofs = DofMap::new(&s.model.bodies);
            p.motion = animated_motion(&s, &results, &dofs);
            p.amplitude = s.view.amplitude;
            // The animated mode's strain energy per spring, as line weights (derived once per
            // analysis and mode, and only for a model whose springs it is of).
            let analysed = results
                .analysis
                .as_ref()
                .as_ref()
                .is_ok_and(|a| a.assembly.dofs == dofs);
            p.weights = match s.view.animation {
                Animation::Mode if analysed => results
                    .mode_energy(s.view.mode)
                    .and_then(|e| crate::draw::glass::spring_weights(&e))
                    .filter(|w| w.len() == s.model.springs.len()),
                _ => None,
            };
            // While a damper is designed, where it goes and along which direction.
            p.damper_mark = match results.analysis.as_ref().as_ref() {
                Ok(a) if s.designer.open && analysed => {
                    let d = crate::draw::design::resolved(&s.designer, &s.file, &s.model, a);
                    d.at.map(|at| (at, d.direction_deg))
                }
                _ => None,
            };
            p.scale = display_scale(&p.file, &p.model, &dofs, &p.motion, s.view.amplitude);
            p.dofs = Some(dofs);
            let legibility = Legibility::new(super::page_font_px(s.large_text), s.large_text);
            let refit_text = legibility != p.legibility;
            p.legibility = legibility;
            // Another model fits at once; an edit that changes the outline (or a larger
            // amplitude) refits when its gesture ends, unless the student moved the view.
            if p.fitted_document != Some(s.document) {
                p.fitted_document = Some(s.document);
                p.fit();
            } else if !p.adjusted
                && s.gesture.is_none()
                && (refit_text || p.fitted_for != Some(p.fit_key()))
            {
                p.fit();
            }
            p.looping = s.view.playing && !p.motion.is_empty();
            drop(p);
            Painter::request(&painter);
        });
    }

    // A part chosen by a click (or from the list of parts) has its numbers come into view.
    // Not one chosen by starting to drag it: scrolling the page under a finger that is
    // dragging moves the part by the scroll (0.9 m on a phone), and after the drag the student
    // is looking at the model, not at its numbers. Nor one tapped with a finger on the model:
    // on a phone the numbers sit under the model, and a finger drags only the part it has
    // tapped, so that scroll took the part just chosen off the screen before it could be
    // dragged. Nor one a tool has just added: on a phone that scrolled what was just drawn off
    // the screen, while the student goes on building (the next bushing, the next spring).
    let touched_at = use_mut_ref(|| f64::NEG_INFINITY);
    {
        let (inspector_ref, interaction) = (inspector_ref.clone(), interaction.clone());
        let choosing = state.tool == Tool::Select;
        let touched_at = touched_at.clone();
        use_effect_with(state.selection, move |selection| {
            if selection.is_some()
                && choosing
                && !interaction.borrow().busy()
                && telemetry::now() - *touched_at.borrow() > TAP_CHOOSES_MS
                && let Some(el) = inspector_ref.cast::<web_sys::Element>()
                && let Some(h) = web_sys::window()
                    .and_then(|w| w.inner_height().ok())
                    .and_then(|h| h.as_f64())
            {
                let r = el.get_bounding_client_rect();
                if r.top() < 0.0 || r.top() > h - 60.0 {
                    el.scroll_into_view_with_bool(r.top() < 0.0);
                }
            }
        });
    }

    // Keep the canvas's backing store the size it is shown at.
    {
        let painter = painter.clone();
        let canvas_ref = canvas_ref.clone();
        use_effect_with((), move |_| {
            super::observe_size(canvas_ref.cast::<HtmlElement>(), move |w, h, dpr| {
                let mut p = painter.borrow_mut();
                p.resize([w, h], dpr);
                p.paint();
            })
        });
    }

    // Wheel zoom once the view has been clicked (it has the focus) or with Ctrl held; else the
    // wheel scrolls the page as everywhere else, and the hint says how to zoom. A non-passive
    // listener, so that a zoom does not also scroll the page.
    {
        let painter = painter.clone();
        let (canvas_ref, coords_ref) = (canvas_ref.clone(), coords_ref.clone());
        use_effect_with((), move |_| {
            let canvas = canvas_ref.cast::<HtmlCanvasElement>();
            let on_wheel =
                Closure::<dyn FnMut(web_sys::WheelEvent)>::new(move |e: web_sys::WheelEvent| {
                    let focused = web_sys::window()
                        .and_then(|w| w.document())
                        .and_then(|d| d.active_element())
                        .zip(canvas_ref.cast::<web_sys::Element>())
                        .is_some_and(|(a, c)| a == c);
                    if !focused && !e.ctrl_key() {
                        if let Some(el) = coords_ref.cast::<HtmlElement>() {
                            el.set_text_content(Some(
                                "Click the view (or hold Ctrl) to zoom with the wheel",
                            ));
                        }
                        return;
                    }
                    e.prevent_default();
                    let mut p = painter.borrow_mut();
                    if let Some(view) = p.view {
                        let factor = (-e.delta_y() * 0.0015).exp().clamp(0.5, 2.0);
                        p.view = Some(view.zoomed_about(
                            [e.offset_x() as f64, e.offset_y() as f64],
                            factor,
                            p.fitted,
                        ));
                        p.adjusted = true;
                        drop(p);
                        Painter::request(&painter);
                    }
                });
            let options = web_sys::AddEventListenerOptions::new();
            options.set_passive(false);
            if let Some(c) = &canvas {
                let _ = c.add_event_listener_with_callback_and_add_event_listener_options(
                    "wheel",
                    on_wheel.as_ref().unchecked_ref(),
                    &options,
                );
            }
            move || {
                if let Some(c) = canvas {
                    let _ = c.remove_event_listener_with_callback(
                        "wheel",
                        on_wheel.as_ref().unchecked_ref(),
                    );
                }
            }
        });
    }

    // On a touch screen the canvas leaves vertical pans to the browser (`touch-action: pan-y`),
    // so that a swipe over the view scrolls the page; a touch that grabs the selected part or a
    // handle, draws with a tool, or pinches is the view's, and stops the scroll before it
    // starts. (A tap selects a part; a swipe from a part not selected scrolls.)
    {
        let (painter, canvas_ref, latest) = (painter.clone(), canvas_ref.clone(), latest.clone());
        use_effect_with((), move |_| {
            let canvas = canvas_ref.cast::<HtmlCanvasElement>();
            let target = canvas.clone();
            let on_touch =
                Closure::<dyn FnMut(web_sys::TouchEvent)>::new(move |e: web_sys::TouchEvent| {
                    let touches = e.touches();
                    let ours = touches.length() >= 2 || {
                        let s = latest.borrow();
                        let p = painter.borrow();
                        match (touches.get(0), target.as_ref()) {
                            (Some(t), Some(c)) => {
                                let r = c.get_bounding_client_rect();
                                let at = [
                                    t.client_x() as f64 - r.left(),
                                    t.client_y() as f64 - r.top(),
                                ];
                                let tolerance = crate::draw::scene::TOUCH_TOLERANCE;
                                // Only the selected part (or a handle of it) is the finger's
                                // to drag; on any other part a swipe scrolls the page.
                                let on_selected = s.selection.is_some_and(|t| {
                                    t.is_element()
                                        && crate::draw::scene::hits_target(
                                            &p.scene, at, tolerance, t,
                                        )
                                });
                                !s.present
                                    && (s.tool != Tool::Select
                                        || on_selected
                                        || crate::draw::scene::hit_handle(&p.scene, at, tolerance)
                                            .is_some())
                            }
                            _ => false,
                        }
                    };
                    if ours {
                        e.prevent_default();
                    }
                });
            let options = web_sys::AddEventListenerOptions::new();
            options.set_passive(false);
            if let Some(c) = &canvas {
                let _ = c.add_event_listener_with_callback_and_add_event_listener_options(
                    "touchstart",
                    on_touch.as_ref().unchecked_ref(),
                    &options,
                );
            }
            move || {
                if let Some(c) = canvas {
                    let _ = c.remove_event_listener_with_callback(
                        "touchstart",
                        on_touch.as_ref().unchecked_ref(),
                    );
                }
            }
        });
    }

    // The page's test contract: `window.__damperlab.toClient(x, y)`.
    {
        let (painter, canvas_ref) = (painter.clone(), canvas_ref.clone());
        use_effect_with((), move |_| {
            super::contract::install_to_client(move |x, y| {
                let p = painter.borrow();
                let view = p.view?;
                let rect = canvas_ref
                    .cast::<HtmlCanvasElement>()?
                    .get_bounding_client_rect();
                let s = view.to_screen([x, y]);
                Some([rect.left() + s[0], rect.top() + s[1]])
            })
        });
    }

    // The animation loop runs while playing.
    {
        let (painter, frame) = (painter.clone(), frame.clone());
        use_effect_with(state.view.playing, move |playing| {
            if *playing {
                schedule(painter, frame.clone(), telemetry::now());
            }
            move || {
                frame.borrow_mut().take();
            }
        });
    }

    // Pointer input: the state machine decides, the painter shows at once.
    let handler = |method: fn(&mut Interaction, Pointer, &Context) -> Vec<Out>| {
        let (state, painter, interaction, latest, coords_ref, touched_at) = (
            state.clone(),
            painter.clone(),
            interaction.clone(),
            latest.clone(),
            coords_ref.clone(),
            touched_at.clone(),
        );
        Callback::from(move |e: PointerEvent| {
            let ptr = pointer(&e);
            if ptr.kind == PointerKind::Touch {
                *touched_at.borrow_mut() = telemetry::now();
            }
            if e.type_() == "pointerdown" && ptr.primary {
                if let Some(t) = e.target_dyn_into::<web_sys::Element>() {
                    let _ = t.set_pointer_capture(e.pointer_id());
                }
                // Keys go to the view once it is used.
                if let Some(c) = e.target_dyn_into::<HtmlElement>() {
                    let _ = c.focus();
                }
            }
            let outs = {
                let p = painter.borrow();
                let Some(view) = p.view else { return };
                let s = latest.borrow();
                let cx = Context {
                    state: &s,
                    scene: &p.scene,
                    view,
                    fitted: p.fitted,
                };
                if let Some(el) = coords_ref.cast::<HtmlElement>() {
                    let w = view.to_world(ptr.at);
                    el.set_text_content(Some(&crate::draw::interaction::coordinates(
                        w, view.scale,
                    )));
                }
                method(&mut interaction.borrow_mut(), ptr, &cx)
            };
            if interaction.borrow().busy() || !outs.is_empty() {
                e.prevent_default();
            }
            perform(outs, &state, &painter);
            let mut p = painter.borrow_mut();
            if let Some(view) = p.view {
                p.overlay = interaction.borrow().overlay(&view);
            }
            drop(p);
            Painter::request(&painter);
        })
    };
    let on_down = handler(Interaction::down);
    let on_move = handler(Interaction::moved);
    let on_up = handler(Interaction::up);
    let on_cancel = {
        let (state, painter, interaction) = (state.clone(), painter.clone(), interaction.clone());
        Callback::from(move |e: PointerEvent| {
            let outs = interaction.borrow_mut().cancel(e.pointer_id());
            perform(outs, &state, &painter);
            let mut p = painter.borrow_mut();
            p.overlay = Default::default();
            drop(p);
            Painter::request(&painter);
        })
    };
    let on_double = {
        let painter = painter.clone();
        Callback::from(move |_: MouseEvent| {
            let mut p = painter.borrow_mut();
            p.fit();
            drop(p);
            Painter::request(&painter);
        })
    };
    let on_key = {
        let (state, painter, interaction, latest) = (
            state.clone(),
            painter.clone(),
            interaction.clone(),
            latest.clone(),
        );
        Callback::from(move |e: KeyboardEvent| {
            // Shortcuts with Ctrl, Cmd or Alt are the browser's (undo and redo are the page's,
            // handled for the whole page).
            if e.ctrl_key() || e.meta_key() || e.alt_key() {
                return;
            }
            let key = e.key();
            let s = latest.borrow().clone();
            let outs = match key.as_str() {
                "Escape" => {
                    let p = painter.borrow();
                    let Some(view) = p.view else { return };
                    let cx = Context {
                        state: &s,
                        scene: &p.scene,
                        view,
                        fitted: p.fitted,
                    };
                    interaction.borrow_mut().escape(&cx)
                }
                "Delete" | "Backspace" => match s.selection {
                    Some(t) if t.is_element() => vec![Out::Act(Action::RequestDelete(t))],
                    _ => return,
                },
                "ArrowLeft" | "ArrowRight" | "ArrowUp" | "ArrowDown" => {
                    let (dx, dy) = match key.as_str() {
                        "ArrowLeft" => (-1.0, 0.0),
                        "ArrowRight" => (1.0, 0.0),
                        "ArrowUp" => (0.0, 1.0),
                        _ => (0.0, -1.0),
                    };
                    let p = painter.borrow();
                    let Some(view) = p.view else { return };
                    match s.selection {
                        Some(target) if target.is_element() && !s.present => {
                            let step = crate::draw::snap::grid_step(view.scale)
                                * if e.shift_key() { 0.1 } else { 1.0 };
                            vec![Out::Act(Action::Apply(Edit::Nudge {
                                target,
                                by: [dx * step, dy * step],
                            }))]
                        }
                        _ => vec![Out::View(view.panned([-40.0 * dx, 40.0 * dy]))],
                    }
                }
                "+" | "=" | "-" | "_" => {
                    let p = painter.borrow();
                    let Some(view) = p.view else { return };
                    let centre = [0.5 * p.size[0], 0.5 * p.size[1]];
                    let factor = if key == "+" || key == "=" { 1.25 } else { 0.8 };
                    vec![Out::View(view.zoomed_about(centre, factor, p.fitted))]
                }
                "0" => {
                    let mut p = painter.borrow_mut();
                    p.fit();
                    drop(p);
                    Painter::request(&painter);
                    e.prevent_default();
                    return;
                }
                _ => match Tool::from_key(&key) {
                    Some(tool) if !s.present => vec![Out::Act(Action::SetTool(tool))],
                    _ => return,
                },
            };
            e.prevent_default();
            perform(outs, &state, &painter);
            let mut p = painter.borrow_mut();
            if let Some(view) = p.view {
                p.overlay = interaction.borrow().overlay(&view);
            }
            drop(p);
            Painter::request(&painter);
        })
    };

    let name = state
        .file
        .name
        .clone()
        .unwrap_or_else(|| "the model".to_owned());
    let hint = match (&state.status, state.present) {
        (Some(reason), _) => html! { <span class="hint-refused">{ reason.clone() }</span> },
        (None, true) => {
            html! { { "Present mode: drag to pan, wheel or pinch to zoom, click a part to see its numbers. Unlock to edit." } }
        }
        (None, false) => html! { { state.tool.hint() } },
    };
    let cursor = match state.tool {
        Tool::Select => "tool-select",
        Tool::Delete => "tool-delete",
        _ => "tool-draw",
    };
    // The inspector's column is always there on a wide screen, so choosing a part never
    // resizes the view under the pointer.
    let selected = state
        .selection
        .filter(|t| t.is_element() && t.exists(&state.file));
    let inspector = match selected {
        Some(target) => html! {
            <div class="inspector" ref={inspector_ref.clone()} id="inspector" role="region" aria-label="Selected part">
                <Inspector target={target} />
            </div>
        },
        None => html! {
            <div class="inspector inspector-empty" ref={inspector_ref.clone()}>
                <p class="muted small">{ "Click a part to see and edit its numbers here." }</p>
            </div>
        },
    };
    html! {
        <>
        <div class="model-stage">
        <div class="model-box" ref={box_ref}>
            <canvas ref={canvas_ref} id="model-canvas" class={classes!("model-canvas", cursor)} tabindex="0" role="img"
                aria-label={format!("Drawing of {name}: bodies, springs and loads. Drag to move a part or pan, wheel or +/− to zoom, 0 to fit, click a part to edit it; tool keys V, B, J, K, D, F, U, O, G, X.")}
                onpointerdown={on_down} onpointermove={on_move} onpointerup={on_up} onpointercancel={on_cancel}
                ondblclick={on_double} onkeydown={on_key} oncontextmenu={Callback::from(|e: MouseEvent| e.prevent_default())} />
        </div>
            { inspector }
        </div>
        <p class="hint" id="hint" aria-live="polite">
            { hint }
            <span class="coords" ref={coords_ref} id="pointer-coords"></span>
        </p>
        </>
    }
}

/// What the model view animates for `s`: the selected mode's shape, or the forced response at
/// the excitation frequency (at an undamped resonance, the resonant mode, growing). Results of
/// an earlier revision still animate while their DOFs match the model's; otherwise nothing
/// moves.
pub fn animated_motion(s: &AppState, results: &Results, dofs: &DofMap) -> Vec<C64> {
    let analysis = results
        .analysis
        .as_ref()
        .as_ref()
        .ok()
        .filter(|a| a.assembly.dofs == *dofs);
    let shape = |i: usize| -> Vec<C64> {
        analysis
            .filter(|a| i < a.modes.len())
            .map(|a| a.modes.shape(i).iter().map(|v| C64::new(*v, 0.0)).collect())
            .unwrap_or_default()
    };
    match (s.view.animation, analysis) {
        (Animation::Mode, Some(_)) => shape(s.view.mode),
        (Animation::Forced, Some(_)) => match results.forced.as_ref() {
            Some(sol) if !sol.resonant_modes.is_empty() => shape(sol.resonant_modes[0]),
            Some(sol) if !sol.singular && sol.x.len() == dofs.len() => {
                sol.x.iter().copied().collect()
            }
            _ => Vec::new(),
        },
        _ => Vec::new(),
    }
}

//! The model view: a canvas showing the model, animating the selected mode or the forced
//! response with requestAnimationFrame, with pan (drag), zoom (wheel, keys), fit (double
//! click, `0`) and selection (click). Drawing and hit-testing use one [`ViewTransform`] and one
//! [`Scene`]; the loop's handle cancels the frame when dropped, so pausing or leaving stops it.

use std::cell::RefCell;
use std::rc::Rc;

use gloo_render::{AnimationFrame, request_animation_frame};
use wasm_bindgen::JsCast;
use wasm_bindgen::closure::Closure;
use web_sys::{HtmlCanvasElement, HtmlElement};
use yew::prelude::*;

use super::StateHandle;
use super::results::Results;
use super::telemetry;
use crate::doc::{Action, Animation, Target};
use crate::draw::motion::{displacements, display_scale, model_bounds};
use crate::draw::scene::{self, Scene, SceneInput};
use crate::draw::view::ViewTransform;
use crate::model::{C64, Model, ModelFile, Probe};
use crate::solver::DofMap;

/// Seconds per animation cycle, whatever the physical frequency (shown in the controls).
const CYCLE_S: f64 = 1.6;
/// Margin around a fitted model (px).
const FIT_MARGIN: f64 = 36.0;

#[derive(Properties, PartialEq)]
pub struct Props {
    pub results: Results,
}

/// Everything a frame needs; the component refreshes it on every render, the animation loop
/// reads it on every frame.
struct Painter {
    canvas: Option<HtmlCanvasElement>,
    file: Rc<ModelFile>,
    model: Rc<Model>,
    dofs: Option<DofMap>,
    /// Complex DOF amplitudes being animated (empty: at rest).
    motion: Vec<C64>,
    scale: f64,
    selection: Option<Target>,
    probes: Rc<Vec<Probe>>,
    size: [f64; 2],
    dpr: f64,
    view: Option<ViewTransform>,
    /// The fitted scale, for zoom limits.
    fitted: f64,
    /// The user moved the view since the last fit: keep it on resize.
    adjusted: bool,
    fitted_document: Option<u64>,
    phase: f64,
    scene: Scene,
}

impl Painter {
    fn new(file: Rc<ModelFile>, model: Rc<Model>, probes: Rc<Vec<Probe>>) -> Painter {
        Painter {
            canvas: None,
            file,
            model,
            dofs: None,
            motion: Vec::new(),
            scale: 0.0,
            selection: None,
            probes,
            size: [0.0, 0.0],
            dpr: 1.0,
            view: None,
            fitted: 1.0,
            adjusted: false,
            fitted_document: None,
            phase: 0.0,
            scene: Scene::default(),
        }
    }

    fn fit(&mut self) {
        if self.size[0] < 1.0 || self.size[1] < 1.0 {
            return;
        }
        let bounds = model_bounds(&self.file, &self.model);
        let view = ViewTransform::fit(bounds, self.size, FIT_MARGIN);
        self.fitted = view.scale;
        self.view = Some(view);
        self.adjusted = false;
    }

    /// Matches the canvas's backing store to its CSS size; refits if the user has not moved
    /// the view.
    fn resize(&mut self, size: [f64; 2], dpr: f64) {
        if size == self.size && dpr == self.dpr {
            return;
        }
        self.size = size;
        self.dpr = dpr;
        if let Some(canvas) = &self.canvas {
            canvas.set_width((size[0] * dpr).round().max(1.0) as u32);
            canvas.set_height((size[1] * dpr).round().max(1.0) as u32);
        }
        if !self.adjusted || self.view.is_none() {
            self.fit();
        }
    }

    fn paint(&mut self) {
        let (Some(canvas), Some(view)) = (self.canvas.clone(), self.view) else {
            return;
        };
        let moving = !self.motion.is_empty() && self.scale > 0.0 && self.dofs.is_some();
        let bodies = if moving {
            Some(displacements(
                &self.model,
                self.dofs.as_ref().expect("checked"),
                &self.motion,
                self.phase,
                self.scale,
            ))
        } else {
            None
        };
        let input = SceneInput {
            file: &self.file,
            model: &self.model,
            view: &view,
            motion: bodies.as_deref(),
            selection: self.selection,
            probes: &self.probes,
            size: self.size,
        };
        self.scene = scene::build(&input);
        let _ = crate::draw::canvas::render(&canvas, &self.scene, self.size, self.dpr);
    }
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
            p.paint();
        }
        telemetry::frame_drawn();
        schedule(painter, next, start);
    });
    *handle.borrow_mut() = Some(frame);
}

#[component]
pub fn ModelView(props: &Props) -> Html {
    let state = use_context::<StateHandle>().expect("state context");
    let canvas_ref = use_node_ref();
    let box_ref = use_node_ref();
    let r = &props.results;
    let painter = {
        let (file, model, probes) = (state.file.clone(), r.model.clone(), r.probes.clone());
        use_mut_ref(move || Painter::new(file, model, probes))
    };
    let frame = use_mut_ref(|| None::<AnimationFrame>);
    let drag = use_mut_ref(|| None::<([f64; 2], [f64; 2], bool)>);

    // Refresh what frames draw after every render.
    {
        let painter = painter.clone();
        let canvas_ref = canvas_ref.clone();
        let (file, results, view, selection, document) = (
            state.file.clone(),
            r.clone(),
            state.view.clone(),
            state.selection,
            state.document,
        );
        use_effect(move || {
            let mut p = painter.borrow_mut();
            p.canvas = canvas_ref.cast::<HtmlCanvasElement>();
            p.file = file;
            p.model = results.model.clone();
            p.probes = results.probes.clone();
            p.selection = selection;
            let analysis = results.analysis.as_ref().as_ref().ok();
            p.dofs = analysis.map(|a| a.assembly.dofs.clone());
            p.motion = match (view.animation, analysis) {
                (Animation::Mode, Some(a)) if view.mode < a.modes.len() => a
                    .modes
                    .shape(view.mode)
                    .iter()
                    .map(|v| C64::new(*v, 0.0))
                    .collect(),
                (Animation::Forced, Some(a)) => match results.forced.as_ref() {
                    // At an undamped resonance the response is the resonant mode, growing.
                    Some(s) if !s.resonant_modes.is_empty() => a
                        .modes
                        .shape(s.resonant_modes[0])
                        .iter()
                        .map(|v| C64::new(*v, 0.0))
                        .collect(),
                    Some(s) if !s.singular => s.x.iter().copied().collect(),
                    _ => Vec::new(),
                },
                _ => Vec::new(),
            };
            p.scale = match &p.dofs {
                Some(dofs) => display_scale(&p.file, &p.model, dofs, &p.motion, view.amplitude),
                None => 0.0,
            };
            if p.fitted_document != Some(document) {
                p.fitted_document = Some(document);
                p.fit();
            }
            if !view.playing {
                p.paint();
            }
        });
    }

    // Keep the canvas the size of its box.
    {
        let painter = painter.clone();
        let box_ref = box_ref.clone();
        use_effect_with((), move |_| {
            super::observe_size(box_ref.cast::<HtmlElement>(), move |w, h, dpr| {
                let mut p = painter.borrow_mut();
                p.resize([w, h], dpr);
                p.paint();
            })
        });
    }

    // Wheel zoom: a non-passive listener, so the page does not scroll under the cursor.
    {
        let painter = painter.clone();
        let canvas_ref = canvas_ref.clone();
        use_effect_with((), move |_| {
            let canvas = canvas_ref.cast::<HtmlCanvasElement>();
            let on_wheel =
                Closure::<dyn FnMut(web_sys::WheelEvent)>::new(move |e: web_sys::WheelEvent| {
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
                        p.paint();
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

    let on_down = {
        let drag = drag.clone();
        Callback::from(move |e: PointerEvent| {
            let p = [e.offset_x() as f64, e.offset_y() as f64];
            *drag.borrow_mut() = Some((p, p, false));
            if let Some(target) = e.target_dyn_into::<web_sys::Element>() {
                let _ = target.set_pointer_capture(e.pointer_id());
            }
        })
    };
    let on_move = {
        let (drag, painter) = (drag.clone(), painter.clone());
        Callback::from(move |e: PointerEvent| {
            let mut d = drag.borrow_mut();
            let Some((start, last, moved)) = d.as_mut() else {
                return;
            };
            let p = [e.offset_x() as f64, e.offset_y() as f64];
            if !*moved && (p[0] - start[0]).hypot(p[1] - start[1]) > 4.0 {
                *moved = true;
            }
            if *moved {
                let mut painter = painter.borrow_mut();
                if let Some(view) = painter.view {
                    painter.view = Some(view.panned([p[0] - last[0], p[1] - last[1]]));
                    painter.adjusted = true;
                    painter.paint();
                }
            }
            *last = p;
        })
    };
    let on_up = {
        let (drag, painter, state) = (drag.clone(), painter.clone(), state.clone());
        Callback::from(move |e: PointerEvent| {
            let Some((_, _, moved)) = drag.borrow_mut().take() else {
                return;
            };
            if !moved {
                let p = [e.offset_x() as f64, e.offset_y() as f64];
                let target = scene::hit(&painter.borrow().scene, p);
                state.dispatch(Action::Select(target));
            }
        })
    };
    let on_double = {
        let painter = painter.clone();
        Callback::from(move |_: MouseEvent| {
            let mut p = painter.borrow_mut();
            p.fit();
            p.paint();
        })
    };
    let on_key = {
        let painter = painter.clone();
        Callback::from(move |e: KeyboardEvent| {
            let mut p = painter.borrow_mut();
            let Some(view) = p.view else { return };
            let centre = [0.5 * p.size[0], 0.5 * p.size[1]];
            let next = match e.key().as_str() {
                "+" | "=" => Some(view.zoomed_about(centre, 1.25, p.fitted)),
                "-" | "_" => Some(view.zoomed_about(centre, 0.8, p.fitted)),
                "ArrowLeft" => Some(view.panned([40.0, 0.0])),
                "ArrowRight" => Some(view.panned([-40.0, 0.0])),
                "ArrowUp" => Some(view.panned([0.0, 40.0])),
                "ArrowDown" => Some(view.panned([0.0, -40.0])),
                "0" | "f" => {
                    p.fit();
                    p.paint();
                    e.prevent_default();
                    return;
                }
                _ => None,
            };
            if let Some(v) = next {
                e.prevent_default();
                p.view = Some(v);
                p.adjusted = true;
                p.paint();
            }
        })
    };

    let name = state
        .file
        .name
        .clone()
        .unwrap_or_else(|| "the model".to_owned());
    html! {
        <div class="model-box" ref={box_ref}>
            <canvas ref={canvas_ref} id="model-canvas" class="model-canvas" tabindex="0" role="img"
                aria-label={format!("Drawing of {name}: bodies, springs and loads. Drag to pan, wheel or +/− to zoom, 0 to fit, click a part to edit it.")}
                onpointerdown={on_down} onpointermove={on_move} onpointerup={on_up} ondblclick={on_double} onkeydown={on_key} />
        </div>
    }
}

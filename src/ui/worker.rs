//! Analyses too large for a frame run in a web worker, so that the page keeps answering input.
//!
//! The worker (`www/worker.js`) loads the page's own WebAssembly module — the JS glue and the
//! `.wasm` whose hashed URLs the page's `<link rel="modulepreload">` and `<link rel="preload">`
//! name — so it costs no extra download; the bin's `main` does nothing there (no window), and
//! its export `analyse_model` calls [`analyse`]. The results come back as one `Float64Array`
//! ([`crate::solver::transfer`]), from which the main thread rebuilds the analysis; while the
//! damped poles are still to be found (dashpots acting), two: first without them.
//!
//! One analysis runs at a time: a newer edit supersedes the running one (the worker is
//! terminated and a fresh one started), and while a large model is dragged it is analysed
//! when the drag ends, not per frame.

use std::cell::{Cell, RefCell};
use std::rc::Rc;

use wasm_bindgen::JsCast;
use wasm_bindgen::JsValue;
use wasm_bindgen::closure::Closure;
use yew::prelude::*;

use super::results::{Computed, compute};
use crate::doc::{AppState, chart_probes};
use crate::model::Model;
use crate::solver::transfer;
use crate::solver::{Analysis, Assembly, Method, Quantity, Response, sweep_frequencies};

/// The largest models analysed on the main thread, in DOFs, with proportional damping and
/// with dashpots. Above them an analysis is expected to take more than about 50 ms in the
/// page (half the 100 ms within which input must be answered): the page measured the
/// 90-DOF chain at about 7 ms (Rayleigh) and 16 ms plus the damped poles (dashpots), and the
/// cost grows as n³.
pub const LIVE_DOFS: usize = 150;
pub const LIVE_DOFS_DASHPOTS: usize = 105;

/// The model's DOF count, without assembling it.
pub fn dofs(model: &Model) -> usize {
    model.bodies.iter().map(|b| b.free_axes().count()).sum()
}

/// About how long the page's analysis of `model` takes (s), for the note while it runs: it
/// grows as n³, from the page's figures on this project's 2-core machine (with Rayleigh
/// damping 1500 DOFs in about 3 to 8 s densely; the 500-body chain takes 1.2 s through the
/// banded eigensolver, so this bound is high for chains). With dashpots it is the wait for the
/// exact damping, the damped poles, and it is fitted where the note shows (from 20 s): the
/// 200-body chain, 600 DOFs, took 41, 54 and 34 to 65 s on different days (the 100-body one,
/// 300 DOFs, about 4 s, for which this says 6).
pub fn expected_seconds(model: &Model) -> f64 {
    let n = dofs(model) as f64;
    if model.dashpots.is_empty() {
        8.0 * (n / 1500.0).powi(3)
    } else {
        6.0 * (n / 300.0).powi(3)
    }
}

/// "about 40 s", "about 6 minutes".
fn duration_words(seconds: f64) -> String {
    if seconds < 90.0 {
        format!("about {} s", (seconds / 5.0).round().max(1.0) * 5.0)
    } else {
        format!("about {} minutes", (seconds / 60.0).round())
    }
}

/// Whether `model` is analysed in the worker rather than in the frame.
pub fn too_large(model: &Model) -> bool {
    let limit = if model.dashpots.is_empty() {
        LIVE_DOFS
    } else {
        LIVE_DOFS_DASHPOTS
    };
    dofs(model) > limit
}

fn quantity_code(q: Quantity) -> u32 {
    match q {
        Quantity::Displacement => 0,
        Quantity::Velocity => 1,
        Quantity::Acceleration => 2,
    }
}

fn now() -> f64 {
    js_sys::Date::now()
}

/// The worker's side: the analysis of the model in `json`, then the times it took (ms), as one
/// array: `[analysis ms, response ms, transfer…]` (the response's time is the sweep's alone):
/// the modes, the damped poles, and the chart's response over the sweep refined around them.
/// While the damped poles are still to be found (dashpots acting), `first` gets the same array
/// without them (each mode's damping estimated, as the page's first drawing of a small model
/// has it) before they are computed on the same analysis: the poles of a large model take
/// most of the time (the 200-body chain's 1200 of them 30 to 60 s, its modes and response a
/// few).
pub fn analyse(json: &str, quantity: u32, first: &dyn Fn(Vec<f64>)) -> Result<Vec<f64>, String> {
    let (_, model) = Model::from_json(json).map_err(|e| e.to_string())?;
    let quantity = match quantity {
        1 => Quantity::Velocity,
        2 => Quantity::Acceleration,
        _ => Quantity::Displacement,
    };
    let start = now();
    let mut analysis = Analysis::for_response(&model).map_err(|e| e.to_string())?;
    let mut analysis_ms = now() - start;
    let rows = analysis
        .assembly
        .probe_matrix(&model, &chart_probes(&model));
    let respond = |analysis: &Analysis| {
        let start = now();
        let response = (!analysis.assembly.is_empty()).then(|| {
            let frequencies =
                sweep_frequencies(&model.sweep, &analysis.modes, analysis.poles.as_ref());
            analysis.response_at(&model, Some(&rows), &frequencies, quantity, Method::Auto)
        });
        (response, now() - start)
    };
    let encode = |analysis: &Analysis, times: [f64; 2], response: Option<Response>| {
        let mut out = times.to_vec();
        out.extend(transfer::encode(
            &analysis.modes,
            analysis.poles.as_ref(),
            response.as_ref(),
        ));
        out
    };
    if analysis.poles.is_none() {
        let (response, response_ms) = respond(&analysis);
        first(encode(&analysis, [analysis_ms, response_ms], response));
    }
    // Then as `Analysis::new` has it (with proportional damping, no poles to find).
    let start = now();
    analysis.complete().map_err(|e| e.to_string())?;
    analysis_ms += now() - start;
    let (response, response_ms) = respond(&analysis);
    Ok(encode(&analysis, [analysis_ms, response_ms], response))
}

/// The main thread's side: the [`Computed`] of `state` from the worker's array (`partial`: the
/// first of two, the damped poles to follow).
fn rebuild(state: &AppState, data: &[f64], inputs: Vec<f64>, partial: bool) -> Option<Computed> {
    let (times, rest) = data.split_at_checked(2)?;
    let t = transfer::decode(rest)?;
    let model = state.model.clone();
    let assembly = Assembly::new(&model);
    if assembly.len() != t.modes.len() {
        return None;
    }
    Some(Computed {
        revision: state.revision,
        quantity: state.view.quantity,
        file: state.file.clone(),
        probes: Rc::new(chart_probes(&model)),
        model,
        analysis: Rc::new(Ok(Analysis {
            assembly,
            modes: t.modes,
            poles: t.poles,
        })),
        response: Rc::new(t.response),
        analysis_ms: times[0],
        response_ms: times[1],
        inputs: Rc::new(RefCell::new(inputs)),
        derived: Rc::default(),
        poles_follow: partial,
    })
}

/// What stands in for the results of a large model until the worker has them: no analysis
/// (the views show none), and a revision no document has, so that it is replaced.
pub fn placeholder(state: &AppState) -> Computed {
    Computed {
        revision: u64::MAX,
        quantity: state.view.quantity,
        file: state.file.clone(),
        model: state.model.clone(),
        analysis: Rc::new(Err("it is being analysed".to_owned())),
        probes: Rc::new(chart_probes(&state.model)),
        response: Rc::new(None),
        analysis_ms: 0.0,
        response_ms: 0.0,
        inputs: Rc::default(),
        derived: Rc::default(),
        poles_follow: false,
    }
}

type OnMessage = (
    Closure<dyn FnMut(web_sys::MessageEvent)>,
    Closure<dyn FnMut(web_sys::Event)>,
);

/// The analyses in the worker: at most one running, the newest request winning.
#[derive(Default)]
pub struct Analyser {
    worker: RefCell<Option<web_sys::Worker>>,
    /// The request in flight (a count), if any.
    running: Cell<Option<u64>>,
    requests: Cell<u64>,
    on_message: RefCell<Option<OnMessage>>,
}

/// The page's own module, as the worker must load it: the JS glue and the `.wasm` URLs.
fn module_urls() -> Option<(String, String)> {
    let document = web_sys::window()?.document()?;
    let base = document.base_uri().ok().flatten()?;
    let url = |selector: &str| -> Option<String> {
        let href = document
            .query_selector(selector)
            .ok()
            .flatten()?
            .get_attribute("href")?;
        Some(web_sys::Url::new_with_base(&href, &base).ok()?.href())
    };
    Some((
        url("link[rel=modulepreload]")?,
        url("link[rel=preload][type='application/wasm']")?,
    ))
}

impl Analyser {
    /// Ends the running analysis, if any: its results are no longer wanted.
    pub fn cancel(&self) {
        if self.running.take().is_some()
            && let Some(w) = self.worker.borrow_mut().take()
        {
            w.terminate();
        }
    }

    /// Starts the analysis of `state` in the worker, superseding any running one; `done` gets
    /// its results, or why there are none. `Err` if no worker can be started here.
    pub fn start(
        self: &Rc<Self>,
        state: AppState,
        done: impl Fn(Result<Computed, String>) + 'static,
    ) -> Result<(), String> {
        let (glue, wasm) =
            module_urls().ok_or("the page's module URLs are not in its <link> elements")?;
        if self.running.get().is_some() {
            // Superseded: a running analysis cannot be interrupted, only its worker ended.
            if let Some(w) = self.worker.borrow_mut().take() {
                w.terminate();
            }
            super::telemetry::superseded();
        }
        if self.worker.borrow().is_none() {
            let options = web_sys::WorkerOptions::new();
            options.set_type(web_sys::WorkerType::Module);
            let worker = web_sys::Worker::new_with_options("worker.js", &options)
                .map_err(|e| format!("no worker: {e:?}"))?;
            *self.worker.borrow_mut() = Some(worker);
        }
        let id = self.requests.get() + 1;
        self.requests.set(id);
        self.running.set(Some(id));
        let (json, quantity) = (state.file.to_json(), quantity_code(state.view.quantity));
        let this = Rc::downgrade(self);
        let started = now();
        // The results of request `id`, or why there are none (then the worker is ended, so that
        // the next request gets a fresh one). `partial`: the first results of two, the request
        // still running for its damped poles.
        let finish = Rc::new(move |data: Result<Vec<f64>, String>, partial: bool| {
            let Some(this) = this.upgrade() else { return };
            if this.running.get() != Some(id) {
                return;
            }
            let partial = partial && data.is_ok();
            if !partial {
                this.running.set(None);
                if data.is_err()
                    && let Some(w) = this.worker.borrow_mut().take()
                {
                    w.terminate();
                }
                super::telemetry::worker_analysis(now() - started);
            } else {
                super::telemetry::worker_partial(now() - started);
            }
            done(data.and_then(|d| {
                rebuild(&state, &d, super::telemetry::take_inputs(), partial)
                    .ok_or_else(|| "the worker's results do not fit the model".to_owned())
            }));
        });
        let on_message = {
            let finish = finish.clone();
            Closure::<dyn FnMut(web_sys::MessageEvent)>::new(move |e: web_sys::MessageEvent| {
                let data = e.data();
                let get = |k: &str| js_sys::Reflect::get(&data, &JsValue::from_str(k)).ok();
                if get("id").and_then(|v| v.as_f64()) != Some(id as f64) {
                    return;
                }
                let partial = get("partial").is_some_and(|v| v.is_truthy());
                finish(
                    match get("result").and_then(|r| r.dyn_into::<js_sys::Float64Array>().ok()) {
                        Some(array) => Ok(array.to_vec()),
                        None => Err(get("error")
                            .and_then(|v| v.as_string())
                            .unwrap_or_else(|| "the analysis failed in the worker".to_owned())),
                    },
                    partial,
                );
            })
        };
        // The worker's script or module could not load (or it ran out of memory).
        let on_error = Closure::<dyn FnMut(web_sys::Event)>::new(move |_: web_sys::Event| {
            finish(Err("the analysis worker stopped".to_owned()), false)
        });
        let worker = self.worker.borrow();
        let worker = worker.as_ref().expect("started above");
        worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
        worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
        *self.on_message.borrow_mut() = Some((on_message, on_error));
        let message = js_sys::Object::new();
        for (k, v) in [
            ("glue", JsValue::from_str(&glue)),
            ("wasm", JsValue::from_str(&wasm)),
            ("id", JsValue::from_f64(id as f64)),
            ("model", JsValue::from_str(&json)),
            ("quantity", JsValue::from_f64(quantity as f64)),
        ] {
            let _ = js_sys::Reflect::set(&message, &JsValue::from_str(k), &v);
        }
        worker
            .post_message(&message)
            .map_err(|e| format!("the worker did not take the model: {e:?}"))
    }
}

/// Analyses `state` now on this thread (a model that fits in a frame), or in `analyser`'s
/// worker, calling `done` with the results when they come. Returns whether the worker runs.
pub fn schedule(
    analyser: &Rc<Analyser>,
    state: AppState,
    inputs: Vec<f64>,
    done: impl Fn(Computed) + 'static,
) -> bool {
    if !too_large(&state.model) {
        analyser.cancel();
        done(compute(&state, super::telemetry::now, inputs));
        return false;
    }
    let fallback = state.clone();
    let done = Rc::new(done);
    let on_result = {
        let done = done.clone();
        move |r: Result<Computed, String>| match r {
            Ok(c) => done(c),
            Err(why) => done(Computed {
                analysis: Rc::new(Err(why)),
                revision: fallback.revision,
                ..placeholder(&fallback)
            }),
        }
    };
    match analyser.start(state.clone(), on_result) {
        Ok(()) => true,
        Err(_) => {
            // No worker here (an old browser, or the page not built by Trunk): analyse
            // in the frame, as before.
            done(compute(&state, super::telemetry::now, inputs));
            false
        }
    }
}

/// What the page says about a large model: that it is being analysed (`#analysing`), or that
/// it is too large to analyse live while it is dragged (`#analysis-deferred`). Both float over
/// the page's foot (`.status-toast`): one that came and went above the panels moved the model
/// view 55 px under a pointer in the middle of a drag, and the drag's edit with it.
pub fn status_view(analysing: bool, deferred: bool, poles_follow: bool, model: &Model) -> Html {
    let n = dofs(model);
    // A long one says how long, and where it is quicker.
    let seconds = expected_seconds(model);
    let long = if seconds >= 20.0 {
        format!(
            " It may take {} here; the command line (damperlab modes, frf) is far quicker.",
            duration_words(seconds)
        )
    } else {
        String::new()
    };
    if analysing {
        html! {
            <div class="notice info status-toast" role="status" id="analysing" aria-live="polite">
                <span>{ format!("Analysing… ({n} DOFs, in the background: the greyed frequencies and response are from the model before this edit; the page stays usable, and a newer edit restarts it.){long}") }</span>
            </div>
        }
    } else if poles_follow {
        // The worker's first results are shown; the damped poles take most of the time.
        html! {
            <div class="notice info status-toast" role="status" id="damping-follows" aria-live="polite">
                <span>{ format!("Computing the exact damping… ({n} DOFs, {} damped poles, in the background: the ζ column fills in when they are found; the frequencies and the response shown are this model's.){long}", 2 * n) }</span>
            </div>
        }
    } else if deferred {
        html! {
            <div class="notice info status-toast" role="status" id="analysis-deferred" aria-live="polite">
                <span>{ format!("This model is too large to analyse live ({n} DOFs): it is analysed when you let go (the greyed results are from before the drag).") }</span>
            </div>
        }
    } else {
        html! {}
    }
}

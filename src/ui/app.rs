//! The root component: owns the reducer, derives the results (at most one analysis per animation
//! frame, the newest document winning, so handling a pointer never waits for the solver),
//! saves the document after edits, handles undo and redo for the whole page, and lays out the
//! panels.

use std::rc::Rc;

use gloo_render::{AnimationFrame, request_animation_frame};
use wasm_bindgen::JsCast;
use wasm_bindgen::closure::Closure;
use yew::prelude::*;

use super::StateHandle;
use super::chart_view::ChartView;
use super::controls::AnimationControls;
use super::designer::DesignerPanel;
use super::glass_box::GlassBox;
use super::header::{Header, download};
use super::model_view::ModelView;
use super::modes_table::ModesTable;
use super::properties::Properties;
use super::results::{
    Compared, Computed, EffectsView, Refined, Results, ResultsKey, compare, compute, refine,
};
use super::sweep::SweepPanel;
use super::toolbar::Toolbar;
use super::{share, storage, telemetry, worker};
use crate::doc::{Action, DesignTarget, Notice, Offer, Source, autosave};
use crate::draw::design::{Plan, default_output, effects, plan};
use crate::solver::{Harmonic, Method};

/// Whether a key event is aimed at a text field, whose own undo it must not take.
fn in_text_field(e: &web_sys::KeyboardEvent) -> bool {
    e.target()
        .and_then(|t| t.dyn_into::<web_sys::Element>().ok())
        .is_some_and(|el| {
            let tag = el.tag_name().to_ascii_lowercase();
            tag == "input"
                || tag == "textarea"
                || tag == "select"
                || el.has_attribute("contenteditable")
        })
}

#[component]
pub fn App() -> Html {
    // The autosaved document (or the default), then whatever link the address carries.
    let boot = use_memo((), |_| {
        let (mut state, autosave) = storage::startup();
        // This device's preferences: large text; no animation that starts by itself when the
        // system asks for reduced motion.
        state.large_text = storage::large_text();
        if storage::reduced_motion() {
            state.view.playing = false;
        }
        let (state, linked) = share::opened(state, &share::fragment());
        (state, autosave, linked)
    });
    let state: StateHandle = {
        let boot = boot.clone();
        use_reducer(move || boot.0.clone())
    };
    let autosave_on = use_mut_ref(|| boot.1);
    let revision = state.revision;
    let quantity = state.view.quantity;

    // Large text: the page's root font grows (every rem with it), and the canvases follow. The
    // class is set here, before the children render, so that they read the new text size.
    if let Some(root) = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.document_element())
        && root.class_list().contains("large-text") != state.large_text
    {
        let _ = root
            .class_list()
            .toggle_with_force("large-text", state.large_text);
    }
    use_effect_with(state.large_text, |&on| storage::set_large_text(on));

    // The latest state, for work scheduled outside a render.
    let latest = use_mut_ref(|| (*state).clone());
    *latest.borrow_mut() = (*state).clone();

    // Results: computed now for the first render, then once per batch of edits, as soon as the
    // browser is free: in this frame's animation callbacks if they are still to come, else in
    // the next task. Edits that arrive meanwhile join the batch (the newest document wins), so
    // a pointer move never waits for the solver and the results follow within the frame.
    // A model too large for a frame is analysed in a worker (see `worker`), and while it is
    // dragged, only when the drag ends.
    let computed = use_state(|| {
        Rc::new(if worker::too_large(&state.model) {
            worker::placeholder(&state)
        } else {
            compute(&state, telemetry::now, Vec::new())
        })
    });
    let analyser = use_memo((), |_| Rc::new(worker::Analyser::default()));
    let analysing = use_state(|| false);
    let pending = use_mut_ref(|| None::<AnimationFrame>);
    let due = use_mut_ref(|| false);
    {
        let (computed, pending, due, latest) = (
            computed.clone(),
            pending.clone(),
            due.clone(),
            latest.clone(),
        );
        let (analyser, analysing) = ((*analyser).clone(), analysing.clone());
        // A drag's end matters too: a large model is analysed then.
        let key = (revision, quantity, state.gesture.is_some());
        use_effect_with(key, move |&(revision, quantity, _)| {
            let stale = computed.revision != revision || computed.quantity != quantity;
            if stale && !*due.borrow() {
                *due.borrow_mut() = true;
                let run = {
                    let (computed, due, latest) = (computed.clone(), due.clone(), latest.clone());
                    Rc::new(move || {
                        if !std::mem::replace(&mut *due.borrow_mut(), false) {
                            return;
                        }
                        let s = latest.borrow().clone();
                        if s.gesture.is_some() && worker::too_large(&s.model) {
                            return;
                        }
                        let (computed, done) = (computed.clone(), analysing.clone());
                        let inputs = telemetry::take_inputs();
                        let in_worker = worker::schedule(&analyser, s, inputs, move |c| {
                            done.set(false);
                            computed.set(Rc::new(c));
                        });
                        if in_worker {
                            analysing.set(true);
                        }
                    })
                };
                let by_frame = run.clone();
                let slot = pending.clone();
                *pending.borrow_mut() = Some(request_animation_frame(move |_| {
                    slot.borrow_mut().take();
                    by_frame();
                }));
                let by_task = Closure::once_into_js(move || run());
                if let Some(w) = web_sys::window() {
                    let _ = w.set_timeout_with_callback_and_timeout_and_arguments_0(
                        by_task.unchecked_ref(),
                        0,
                    );
                }
            }
        });
    }
    // A drag that changed the model: the chart showing its results closes the measurement.
    {
        let dragging = state.gesture.is_some();
        use_effect_with(revision, move |_| {
            if dragging {
                telemetry::model_changed_by_pointer();
            }
        });
    }
    // Record the solver time of each new result for the measurement script.
    {
        let (computed, name) = (
            computed.clone(),
            state.file.name.clone().unwrap_or_default(),
        );
        use_effect_with(computed.revision, move |_| {
            let dofs = computed
                .analysis
                .as_ref()
                .as_ref()
                .map(|a| a.assembly.len())
                .unwrap_or(0);
            telemetry::recompute(&name, dofs, computed.analysis_ms, computed.response_ms);
        });
    }

    let natural_hz: Vec<f64> = computed
        .analysis
        .as_ref()
        .as_ref()
        .map(|a| a.modes.frequencies_hz())
        .unwrap_or_default();
    let excitation = state.view.excitation(&computed.model.sweep, &natural_hz);
    let forced = {
        let computed = computed.clone();
        use_memo((computed.revision, excitation.to_bits()), move |_| {
            Rc::new(computed.analysis.as_ref().as_ref().ok().map(|a| {
                let omega = excitation * std::f64::consts::TAU;
                let force = a.assembly.harmonic_forces(&computed.model).at(omega);
                Harmonic::new(&a.assembly, &a.modes, Method::Auto).solve(omega, &force)
            }))
        })
    };

    // With dashpots, each mode's exact damping and the resonances the sweep must sample need
    // the damped poles (the state-space eigenvalues), which the first drawing does without:
    // they are computed right after the frame is painted (not while a drag goes on), then the
    // ζ column fills in and the chart is redrawn with its points around the true peaks.
    let refined = use_state(|| None::<Rc<Refined>>);
    let latest_result = use_mut_ref(|| (computed.revision, computed.quantity));
    *latest_result.borrow_mut() = (computed.revision, computed.quantity);
    {
        let (computed, refined, latest_result) =
            (computed.clone(), refined.clone(), latest_result.clone());
        let dragging = state.gesture.is_some();
        use_effect_with(
            (computed.revision, computed.quantity, dragging),
            move |&(revision, quantity, dragging)| {
                // (Not for the worker's first results: it sends the poles next.)
                let needed = !computed.poles_follow
                    && computed
                        .analysis
                        .as_ref()
                        .as_ref()
                        .is_ok_and(|a| a.poles.is_none());
                if needed && !dragging {
                    let later = Closure::once_into_js(move || {
                        // A newer result will schedule its own.
                        if *latest_result.borrow() != (revision, quantity) {
                            return;
                        }
                        let start = telemetry::now();
                        if let Some(r) = refine(&computed) {
                            telemetry::damped_modes(telemetry::now() - start);
                            refined.set(Some(Rc::new(r)));
                        }
                    });
                    if let Some(w) = web_sys::window() {
                        let _ = w.set_timeout_with_callback_and_timeout_and_arguments_0(
                            later.unchecked_ref(),
                            0,
                        );
                    }
                }
            },
        );
    }
    let refined = refined
        .as_ref()
        .filter(|r| r.revision == computed.revision && r.quantity == computed.quantity)
        .cloned();
    // Whether the results shown have the exact damping: refined here, or the worker's second
    // results for the same revision (which must redraw what its first drew).
    let exact = refined.is_some()
        || computed
            .analysis
            .as_ref()
            .as_ref()
            .is_ok_and(|a| a.poles.is_some());

    let response = refined
        .as_ref()
        .map(|r| r.response.clone())
        .unwrap_or_else(|| computed.response.clone());

    // The damper designer's plan, and the other models the chart compares with.
    // While the sweep player runs the cursor, a design for the cursor holds the frequency it
    // had when the sweep started (no redesign per frame); a mistuned speed does not change the
    // design either.
    let held = use_mut_ref(|| excitation);
    if !state.view.sweeping {
        *held.borrow_mut() = excitation;
    }
    let design_cursor = *held.borrow();
    let plan = {
        let (computed, file) = (computed.clone(), state.file.clone());
        let mut designer = state.designer.clone();
        if designer.mistune_speed {
            designer.mistune = 1.0;
        }
        let excitation = design_cursor;
        let cursor = matches!(designer.target, DesignTarget::Cursor).then(|| excitation.to_bits());
        use_counted_memo((computed.revision, designer.clone(), cursor), move |_| {
            if !designer.open {
                return None;
            }
            let a = computed.analysis.as_ref().as_ref().ok()?;
            // The plan needs the model it was computed for (a drag may run ahead of it).
            Rc::ptr_eq(&file, &computed.file)
                .then(|| plan(&designer, &computed.file, &computed.model, a, excitation))
        })
    };
    // What the response is of: the comparisons follow its frequencies and quantity.
    let response_key = (computed.revision, computed.quantity, exact);
    let preview = {
        let (plan, computed, response) = (plan.clone(), computed.clone(), response.clone());
        use_counted_memo((plan.1, response_key), move |_| {
            let Some(Ok(p)) = plan.0.as_ref() else {
                return None;
            };
            let r = response.as_ref().as_ref()?;
            compare(
                &p.file,
                &computed.model,
                &computed.probes,
                &r.frequencies_hz,
                r.quantity,
            )
        })
    };
    let baseline = {
        let (base, computed, response) =
            (state.baseline.clone(), computed.clone(), response.clone());
        // The baseline by its contents' identity: a pinned model is another Baseline value.
        use_counted_memo((base.clone(), response_key), move |_| {
            let b = base.as_ref()?;
            let r = response.as_ref().as_ref()?;
            compare(
                &b.file,
                &computed.model,
                &computed.probes,
                &r.frequencies_hz,
                r.quantity,
            )
        })
    };

    // The before-and-after figures: of the designed damper while the designer shows one, else
    // of the current model against the baseline; computed when those change, never per frame.
    let effects = {
        let (plan, preview, baseline, computed, base) = (
            plan.clone(),
            preview.clone(),
            baseline.clone(),
            computed.clone(),
            state.baseline.clone(),
        );
        let (output, direction, speed) = (
            state.designer.output,
            state.designer.direction_deg,
            state.designer.speed_factor(),
        );
        let poles = refined.as_ref().map(|r| r.poles.clone());
        use_counted_memo(
            (
                plan.1,
                preview.1,
                baseline.1,
                output,
                direction.to_bits(),
                speed.to_bits(),
                poles.is_some(),
            ),
            move |_| {
                effects_view(
                    &computed,
                    (&plan.0, &preview.0, &baseline.0),
                    base.as_ref(),
                    (output, direction, speed),
                    poles,
                )
            },
        )
    };

    let results = Results {
        key: ResultsKey {
            revision: computed.revision,
            quantity: computed.quantity,
            excitation_bits: excitation.to_bits(),
            refined: exact,
            plan: plan.1,
            preview: preview.1,
            baseline: baseline.1,
            effects: effects.1,
        },
        model: computed.model.clone(),
        analysis: computed.analysis.clone(),
        probes: computed.probes.clone(),
        response,
        excitation_hz: excitation,
        forced: (*forced).clone(),
        exact_damping: refined.as_ref().map(|r| r.damping.clone()),
        exact_poles: refined.as_ref().map(|r| r.poles.clone()),
        derived: computed.derived.clone(),
        inputs: computed.inputs.clone(),
        plan: plan.0.clone(),
        preview: preview.0.clone(),
        baseline: baseline.0.clone(),
        effects: effects.0.clone(),
    };

    // Autosave: a while after the last edit, and when a drag ends.
    let save_timer = use_mut_ref(|| None::<(i32, Closure<dyn FnMut()>)>);
    {
        let (latest, save_timer, autosave_on, state) = (
            latest.clone(),
            save_timer.clone(),
            autosave_on.clone(),
            state.clone(),
        );
        use_effect_with(
            (revision, state.gesture.is_some()),
            move |&(_, dragging)| {
                let window = web_sys::window();
                if let (Some(w), Some((id, _))) = (&window, save_timer.borrow_mut().take()) {
                    w.clear_timeout_with_handle(id);
                }
                // A model opened from a link is not the student's own until kept: their own stays.
                let shared = latest.borrow().source == Source::Link;
                if *autosave_on.borrow() && !dragging && !shared {
                    let dispatcher = state.dispatcher();
                    let on = autosave_on.clone();
                    let save = Closure::<dyn FnMut()>::new(move || {
                        if let Err(why) = storage::save(&latest.borrow()) {
                            *on.borrow_mut() = false;
                            dispatcher.dispatch(Action::Notify(autosave::storage_off_notice(&why)));
                        }
                    });
                    if let Some(w) = window
                        && let Ok(id) = w.set_timeout_with_callback_and_timeout_and_arguments_0(
                            save.as_ref().unchecked_ref(),
                            autosave::DEBOUNCE_MS,
                        )
                    {
                        *save_timer.borrow_mut() = Some((id, save));
                    }
                }
            },
        );
    }

    // A save still waiting for its moment is made at once when the page is hidden or left
    // (a reload, a closed tab, a phone switching apps), so that an edit made just before is
    // not lost. `pagehide` and `visibilitychange` are the events a page still gets then.
    {
        let (latest, save_timer, autosave_on) =
            (latest.clone(), save_timer.clone(), autosave_on.clone());
        use_effect_with((), move |_| {
            let flush = Closure::<dyn FnMut()>::new(move || {
                let pending = save_timer.borrow_mut().take();
                if let (Some((id, _)), Some(w)) = (pending, web_sys::window()) {
                    w.clear_timeout_with_handle(id);
                    if *autosave_on.borrow() && storage::save(&latest.borrow()).is_err() {
                        *autosave_on.borrow_mut() = false;
                    }
                }
            });
            let window = web_sys::window();
            let document = window.as_ref().and_then(|w| w.document());
            let targets: Vec<(web_sys::EventTarget, &str)> = window
                .map(|w| (w.into(), "pagehide"))
                .into_iter()
                .chain(document.map(|d| (d.into(), "visibilitychange")))
                .collect();
            for (target, event) in &targets {
                let _ =
                    target.add_event_listener_with_callback(event, flush.as_ref().unchecked_ref());
            }
            move || {
                for (target, event) in &targets {
                    let _ = target
                        .remove_event_listener_with_callback(event, flush.as_ref().unchecked_ref());
                }
            }
        });
    }

    // Leaving an edited model for another: it is kept in this browser (the notice and the model
    // menu offer it back), before autosave stores the new one in its place.
    {
        // The reducer says which model was left ([`AppState::kept`]); this keeps it.
        // Keyed by the document it was left for (a value's address is no key: it is reused).
        let kept = state.kept.clone();
        use_effect_with((state.document, kept.is_some()), move |_| {
            if let Some(k) = kept {
                storage::park(&k.0, &k.1);
            }
        });
    }

    // Undo and redo for the whole page (a text field keeps its own), and Escape.
    {
        let dispatcher = state.dispatcher();
        use_effect_with((), move |_| {
            let on_key = Closure::<dyn FnMut(web_sys::KeyboardEvent)>::new(
                move |e: web_sys::KeyboardEvent| {
                    // Escape closes what is open (the view and the share panel handle their own
                    // first, and mark the event).
                    if e.key() == "Escape" && !e.default_prevented() {
                        dispatcher.dispatch(Action::Escape);
                        return;
                    }
                    if in_text_field(&e) {
                        return;
                    }
                    let Some(action) = super::undo_key(&e) else {
                        return;
                    };
                    e.prevent_default();
                    dispatcher.dispatch(action);
                },
            );
            let window = web_sys::window();
            if let Some(w) = &window {
                let _ =
                    w.add_event_listener_with_callback("keydown", on_key.as_ref().unchecked_ref());
            }
            move || {
                if let Some(w) = window {
                    let _ = w.remove_event_listener_with_callback(
                        "keydown",
                        on_key.as_ref().unchecked_ref(),
                    );
                }
            }
        });
    }

    // The model of the link in the address, while the page shows it: once the student edits
    // it (or opens another), the address no longer says what the page shows, and it follows
    // (`share::follow_edit`), so that the same link pasted again opens its model again.
    let linked = use_mut_ref(|| boot.2.clone());
    {
        let (linked, latest) = (linked.clone(), latest.clone());
        let settled = state.gesture.is_none() && !state.embed;
        use_effect_with((revision, settled), move |_| {
            let s = latest.borrow();
            let edited = linked.borrow().as_ref().is_some_and(|f| *f != *s.file);
            if settled && edited {
                *linked.borrow_mut() = share::follow_edit(&s);
            }
        });
    }

    // A link pasted into the address of the open page opens too.
    {
        let (dispatcher, latest) = (state.dispatcher(), latest.clone());
        use_effect_with((), move |_| {
            let on_hash = Closure::<dyn FnMut()>::new(move || {
                let actions = share::open_fragment(&latest.borrow(), &share::fragment());
                *linked.borrow_mut() = share::linked_file(&actions);
                for action in actions {
                    dispatcher.dispatch(action);
                }
            });
            let window = web_sys::window();
            if let Some(w) = &window {
                let _ = w.add_event_listener_with_callback(
                    "hashchange",
                    on_hash.as_ref().unchecked_ref(),
                );
            }
            move || {
                if let Some(w) = window {
                    let _ = w.remove_event_listener_with_callback(
                        "hashchange",
                        on_hash.as_ref().unchecked_ref(),
                    );
                }
            }
        });
    }

    // The page's test contract: `window.__damperlab.model()`.
    {
        let latest = latest.clone();
        use_effect_with((), move |_| {
            super::contract::install_model(move || latest.borrow().file.to_json())
        });
    }

    // The question before a delete takes the focus, on its safe answer (Cancel), so that a
    // keyboard or a screen reader is where the question is.
    use_effect_with(state.pending_delete.is_some(), |asking| {
        if *asking {
            super::focus_soon("#confirm-delete-no");
        }
    });
    let notice = state.notice.clone().map(|n| notice_view(&n, &state));
    let confirm = state.pending_delete.clone().map(|p| {
        let yes = super::send(&state, Action::ConfirmDelete);
        let no = super::send(&state, Action::CancelDelete);
        html! {
            <div class="confirm" role="alertdialog" id="confirm-delete" aria-labelledby="confirm-delete-text">
                <span id="confirm-delete-text">{ p.question }</span>
                <button type="button" class="button danger" id="confirm-delete-yes" onclick={yes}>{ "Delete" }</button>
                <button type="button" class="button" id="confirm-delete-no" onclick={no}>{ "Cancel" }</button>
            </div>
        }
    });
    let deferred =
        state.gesture.is_some() && computed.revision != revision && worker::too_large(&state.model);
    let poles_follow = computed.poles_follow && computed.revision == revision && !*analysing;
    let status = worker::status_view(*analysing, deferred, poles_follow, &state.model);
    let failure = results.analysis.as_ref().as_ref().err().filter(|_| !*analysing).map(|e| {
        html! { <div class="notice" role="alert"><span>{ format!("This model cannot be analysed: {e}") }</span></div> }
    });

    // A model file dropped anywhere on the page opens, as one chosen with "Open…".
    let on_drag_over = Callback::from(|e: DragEvent| e.prevent_default());
    let on_drop = {
        let state = state.clone();
        Callback::from(move |e: DragEvent| {
            e.prevent_default();
            let Some(file) = e
                .data_transfer()
                .and_then(|d| d.files())
                .and_then(|f| f.get(0))
            else {
                return;
            };
            super::open_file(&state, file);
        })
    };
    let embed = state.embed;

    html! {
        <ContextProvider<StateHandle> context={state.clone()}>
            <div class={classes!("app", embed.then_some("embed"))} ondragover={on_drag_over} ondrop={on_drop}>
                <Header />
                { for notice }
                { for failure }
                { status }
                <main class={classes!("layout", (*analysing || deferred).then_some("stale-results"))}>
                    <section class="panel panel-model" aria-labelledby="model-heading">
                        <div class="model-head">
                            <h2 id="model-heading">{ "Model" }</h2>
                            { about(state.file.name.as_deref(), state.file.description.as_deref(), &results) }
                        </div>
                        <Toolbar />
                        { for confirm }
                        <ModelView results={results.clone()} />
                        <AnimationControls results={results.clone()} />
                    </section>
                    <section class="panel panel-modes" aria-labelledby="modes-heading">
                        <h2 id="modes-heading">{ "Natural frequencies" }</h2>
                        <ModesTable results={results.clone()} />
                    </section>
                    <section class="panel panel-chart" aria-labelledby="chart-heading">
                        <h2 id="chart-heading">{ "Frequency response" }</h2>
                        <ChartView results={results.clone()} />
                        <SweepPanel results={results.clone()} />
                    </section>
                    <div class="panel-tools">
                        <DesignerPanel results={results.clone()} />
                        <GlassBox results={results.clone()} />
                    </div>
                    <section class="panel panel-properties" aria-labelledby="properties-heading">
                        <h2 id="properties-heading">{ "Properties" }</h2>
                        <Properties />
                    </section>
                </main>
                <footer class="footer">
                    { "DamperLab — planar vibration and dynamic dampers. Small rotations; x(t) = Re(X e" }<sup>{ "iωt" }</sup>{ "). " }
                    <span class="footer-hint">{ "Ctrl+Z undoes, Ctrl+Shift+Z redoes; your model is saved in this browser as you edit." }</span>
                </footer>
            </div>
        </ContextProvider<StateHandle>>
    }
}

/// A notice with what it offers: open a built-in model, start a new one, undo, download.
fn notice_view(n: &Notice, state: &StateHandle) -> Html {
    let dismiss = super::send(state, Action::DismissNotice);
    let offers = n.offers.iter().map(|offer| {
        let (label, id, action): (String, &str, Callback<MouseEvent>) = match offer.clone() {
            Offer::OpenBuiltin(slug) => {
                let name = crate::catalog::get(&slug)
                    .and_then(|e| crate::model::ModelFile::from_json(e.json).ok())
                    .and_then(|f| f.name)
                    .unwrap_or_else(|| slug.clone());
                (
                    format!("Open the built-in “{name}”"),
                    "notice-open-builtin",
                    super::send(state, Action::OpenBuiltin(slug)),
                )
            }
            Offer::NewModel => (
                "Start a new model".to_owned(),
                "notice-new-model",
                super::send(state, Action::NewModel),
            ),
            Offer::Undo => (
                "Undo".to_owned(),
                "notice-undo",
                super::send(state, Action::Undo),
            ),
            Offer::BackToOwn => {
                let state = state.clone();
                (
                    "Back to my model".to_owned(),
                    "notice-back-to-own",
                    Callback::from(move |_| match storage::stored() {
                        Some((file, source)) => state.dispatch(Action::OpenStored { file, source }),
                        None => state.dispatch(Action::Notify(Notice::error(
                            "Your own model is no longer in this browser's storage.",
                        ))),
                    }),
                )
            }
            Offer::BackToKept => {
                let state = state.clone();
                (
                    "Back to it".to_owned(),
                    "notice-back-to-kept",
                    Callback::from(move |_| {
                        match storage::kept_models(state.kept.as_deref())
                            .into_iter()
                            .next()
                        {
                            Some((file, source)) => {
                                state.dispatch(Action::OpenStored { file, source })
                            }
                            None => state.dispatch(Action::Notify(Notice::error(
                                "That model is no longer in this browser's storage.",
                            ))),
                        }
                    }),
                )
            }
            Offer::AdoptShared => (
                "Make it my model".to_owned(),
                "notice-adopt",
                super::send(state, Action::AdoptShared),
            ),
            Offer::Download { name, text } => (
                format!("Download it ({name})"),
                "notice-download",
                Callback::from(move |_| {
                    let _ = download(&name, &text);
                }),
            ),
        };
        html! { <button type="button" class="button" id={id} onclick={action}>{ label }</button> }
    });
    html! {
        <div class={classes!("notice", (!n.error).then_some("info"))} role={if n.error { "alert" } else { "status" }} id="notice">
            <span>{ n.text.clone() }</span>
            <span class="notice-offers">{ for offers }</span>
            <button type="button" class="icon-button" onclick={dismiss} aria-label="Dismiss this message">{ "×" }</button>
        </div>
    }
}

/// The model's description for students: its first sentence beside the heading, the rest a
/// click away.
fn about(name: Option<&str>, description: Option<&str>, results: &Results) -> Html {
    let Some(text) = description.map(str::trim).filter(|t| !t.is_empty()) else {
        return html! {};
    };
    let label = format!("About {}", name.unwrap_or("this model"));
    // Where the description's figures differ from the table's, say why.
    let natural: Vec<f64> = match results.analysis.as_ref() {
        Ok(a) => (0..a.modes.len())
            .map(|i| {
                if a.modes.rigid[i] {
                    f64::NAN
                } else {
                    a.modes.frequency_hz(i)
                }
            })
            .collect(),
        Err(_) => Vec::new(),
    };
    let note = crate::draw::advice::description_note(text, &natural)
        .map(|n| html! { <p class="small muted" id="model-about-note">{ n }</p> });
    match text.split_once(". ") {
        Some((first, rest)) if !rest.trim().is_empty() || note.is_some() => html! {
            <details class="about" id="model-about">
                <summary><span class="visually-hidden">{ format!("{label}: ") }</span>{ format!("{first}.") }</summary>
                <p>{ rest.to_owned() }</p>
                { for note }
            </details>
        },
        _ => {
            html! { <p class="about" id="model-about"><span class="visually-hidden">{ format!("{label}: ") }</span>{ text.to_owned() }</p> }
        }
    }
}

/// The designer's before-and-after figures ([`EffectsView`]): the plan's damper against the
/// current model, else the current model against the baseline at its target frequency.
type Compare<'a> = (
    &'a Option<Result<Plan, String>>,
    &'a Option<Compared>,
    &'a Option<Compared>,
);

/// `output`: the chosen output, the damper's direction (degrees) and the speed's mistuning.
fn effects_view(
    computed: &Computed,
    (plan, preview, baseline): Compare,
    base: Option<&crate::doc::Baseline>,
    (output, direction_deg, speed_factor): (Option<usize>, f64, f64),
    poles: Option<Rc<crate::solver::DampedPoles>>,
) -> Option<EffectsView> {
    let a = computed.analysis.as_ref().as_ref().ok()?;
    let (model, probes) = (&*computed.model, &computed.probes);
    let pick = |host: Option<usize>| {
        output
            .filter(|&k| k < probes.len())
            .unwrap_or_else(|| default_output(probes, host, direction_deg))
    };
    if let (Some(Ok(p)), Some(c)) = (plan, preview) {
        let k = output.filter(|&k| k < probes.len()).unwrap_or_else(|| {
            crate::draw::design::output_for_mode(
                probes,
                (model, a),
                p.request.body,
                p.design.mode,
                direction_deg,
            )
        });
        let effects = effects(
            (model, a),
            (&c.model, &c.analysis),
            probes.get(k)?,
            p.design.target_frequency_hz,
            p.design.target_frequency_hz * speed_factor,
        );
        return Some(EffectsView {
            preview: true,
            output: k,
            effects,
        });
    }
    let (target, c) = (base?.target_hz?, baseline.as_ref()?);
    // The model is its baseline again (the damper undone): nothing to compare, rather than
    // "0 %: the damper does not halve the response" of a damper that is not there.
    if *c.model == *model {
        return None;
    }
    let heaviest = (0..model.bodies.len())
        .max_by(|&i, &j| model.bodies[i].mass.total_cmp(&model.bodies[j].mass));
    let k = pick(heaviest);
    // The current analysis with its damped poles, when they are known, for the band's grid.
    let completed;
    let after = match poles {
        Some(p) if a.poles.is_none() => {
            completed = crate::solver::Analysis {
                poles: Some((*p).clone()),
                ..a.clone()
            };
            &completed
        }
        _ => a,
    };
    Some(EffectsView {
        preview: false,
        output: k,
        effects: effects(
            (&c.model, &c.analysis),
            (model, after),
            probes.get(k)?,
            target,
            target,
        ),
    })
}

/// A memo with a generation that goes up each time it is recomputed, the key of what derives
/// from it. (A value's address is no key: the memo frees the old value before it makes the new
/// one, which may land at the same address.)
#[hook]
fn use_counted_memo<T: 'static, D: PartialEq + 'static>(
    deps: D,
    f: impl FnOnce(&D) -> T,
) -> (Rc<T>, u64) {
    let generation = use_mut_ref(|| 0u64);
    let memo = use_memo(deps, move |d| {
        let next = *generation.borrow() + 1;
        *generation.borrow_mut() = next;
        (Rc::new(f(d)), next)
    });
    (memo.0.clone(), memo.1)
}

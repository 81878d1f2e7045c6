//! The demo device's run-up: a sweep player that runs the motors' speed (the chart's cursor)
//! from the lower to the upper end of the range in a chosen time, with the model view animating
//! the steady-state motion at each speed and the host's vertical and rotational responses read
//! out with and without the damper (the paper's Fig. 4); then a true run-up, integrated in time
//! on demand ([`crate::solver::runup`]), its envelope drawn over the steady-state curve.
//!
//! Per frame the player only moves the cursor: the page then solves the forced response at that
//! one frequency (as a cursor drag does), and this panel one more solve for the other model.

use std::cell::RefCell;
use std::rc::Rc;

use gloo_render::{AnimationFrame, request_animation_frame};
use wasm_bindgen::JsCast;
use wasm_bindgen::closure::Closure;
use web_sys::{HtmlCanvasElement, HtmlInputElement};
use yew::prelude::*;

use super::StateHandle;
use super::results::{Compared, Results};
use super::telemetry;
use crate::doc::{Action, Animation};
use crate::draw::design::{default_output, hz_rpm};
use crate::draw::format::{sig, with_unit};
use crate::model::{Axis, C64, Model, Probe};
use crate::solver::{Analysis, Harmonic, Method, RunUp, RunUpRequest};

/// The sweep's duration (s): range and default.
const DURATION_RANGE: (f64, f64) = (10.0, 60.0);
const DEFAULT_DURATION_S: f64 = 20.0;
/// The most operations a run-up may take in the page (a few seconds of wasm, in slices, the
/// page answering meanwhile); beyond, the command line does it.
const PAGE_WORK: f64 = 1.5e9;
/// Operations per slice of the integration (about 10 ms), between which the page answers.
const SLICE_WORK: f64 = 8e6;
/// Samples kept of a run-up for its chart.
const SAMPLES: usize = 1500;

#[derive(Properties, PartialEq)]
pub struct Props {
    pub results: Results,
}

/// A finished run-up, as its chart draws it.
#[derive(Clone, PartialEq)]
struct Shown {
    revision: u64,
    label: String,
    unit: &'static str,
    duration_s: f64,
    steady: Rc<Vec<(f64, f64)>>,
    envelope: Rc<Vec<(f64, f64)>>,
}

/// The largest point of a curve (of an envelope's flat top, the middle, as the CLI reports it).
fn peak(points: &[(f64, f64)]) -> Option<(f64, f64)> {
    let values: Vec<f64> = points.iter().map(|p| p.1).collect();
    crate::solver::runup::envelope_peak(&values).map(|(i, v)| (points[i].0, v))
}

/// The heaviest body: the block the motors shake.
fn host(model: &Model) -> Option<usize> {
    (0..model.bodies.len()).max_by(|&i, &j| model.bodies[i].mass.total_cmp(&model.bodies[j].mass))
}

/// The host's vertical motion and rotation at its centre, at `omega`, in `model` whose analysis
/// is `a`: one single-frequency solve (`solution`, when it is already there).
fn host_motion(
    model: &Model,
    a: &Analysis,
    id: &str,
    omega: f64,
    solution: Option<&crate::solver::Solution>,
) -> Option<[Option<C64>; 2]> {
    let j = model.body_index(id)?;
    let solved;
    let s = match solution {
        Some(s) => s,
        None => {
            let force = a.assembly.harmonic_forces(model).at(omega);
            solved = Harmonic::new(&a.assembly, &a.modes, Method::Auto).solve(omega, &force);
            &solved
        }
    };
    let at = model.bodies[j].centre;
    Some([Axis::Y, Axis::Rz].map(|axis| {
        let probe = Probe {
            body: j,
            at,
            axis,
            label: String::new(),
        };
        s.output(&a.assembly.dofs.probe_row(&model.bodies, &probe), &a.modes)
    }))
}

#[component]
pub fn SweepPanel(props: &Props) -> Html {
    let state = use_context::<StateHandle>().expect("state context");
    let r = &props.results;
    let duration = use_state(|| DEFAULT_DURATION_S);
    let frame = use_mut_ref(|| None::<AnimationFrame>);
    let excitation = use_mut_ref(|| r.excitation_hz);
    *excitation.borrow_mut() = r.excitation_hz;
    let sweep = r.model.sweep;
    let sweeping = state.view.sweeping;

    // The player: each frame moves the cursor along the range at the speed the duration gives,
    // from its lower end as the motors run up (or, resumed, from where it was paused); it stops
    // at the range's top. A new duration or range while it runs goes on from where it is.
    let was_on = use_mut_ref(|| false);
    let paused_at = use_mut_ref(|| None::<f64>);
    {
        let (frame, excitation, dispatcher) =
            (frame.clone(), excitation.clone(), state.dispatcher());
        let (was_on, paused_at) = (was_on.clone(), paused_at.clone());
        use_effect_with(
            (
                sweeping,
                duration.to_bits(),
                sweep.f_min_hz.to_bits(),
                sweep.f_max_hz.to_bits(),
            ),
            move |&(on, d, _, _)| {
                frame.borrow_mut().take();
                let running = std::mem::replace(&mut *was_on.borrow_mut(), on);
                let at = *excitation.borrow();
                if running && !on {
                    *paused_at.borrow_mut() = Some(at);
                }
                if on {
                    let (lo, hi) = (sweep.f_min_hz, sweep.f_max_hz);
                    let rate = (hi - lo) / f64::from_bits(d);
                    let resumed = paused_at.borrow_mut().take().filter(|&p| p == at);
                    let from = if running { at } else { resumed.unwrap_or(lo) };
                    let from = if from >= hi { lo } else { from };
                    let start = telemetry::now();
                    fn tick(
                        frame: Rc<RefCell<Option<AnimationFrame>>>,
                        dispatcher: yew::functional::UseReducerDispatcher<crate::doc::AppState>,
                        f: impl Fn(f64) -> f64 + 'static,
                        hi: f64,
                    ) {
                        let next = frame.clone();
                        let handle = request_animation_frame(move |_| {
                            let now = f(telemetry::now());
                            dispatcher.dispatch(Action::SetExcitation(now.min(hi)));
                            if now >= hi {
                                dispatcher.dispatch(Action::SetSweeping(false));
                            } else {
                                tick(next, dispatcher, f, hi);
                            }
                        });
                        *frame.borrow_mut() = Some(handle);
                    }
                    tick(
                        frame.clone(),
                        dispatcher,
                        move |t| from + rate * (t - start) / 1e3,
                        hi,
                    );
                }
                move || {
                    frame.borrow_mut().take();
                }
            },
        );
    }
    let play = {
        let state = state.clone();
        Callback::from(move |_| {
            if !state.view.sweeping {
                // The model view shows the steady-state motion at each speed.
                state.dispatch(Action::SetAnimation(Animation::Forced));
                state.dispatch(Action::SetPlaying(true));
            }
            state.dispatch(Action::SetSweeping(!state.view.sweeping));
        })
    };
    let on_duration = {
        let duration = duration.clone();
        Callback::from(move |e: InputEvent| {
            let s: HtmlInputElement = e.target_unchecked_into();
            if let Ok(v) = s.value().parse::<f64>() {
                duration.set(v.clamp(DURATION_RANGE.0, DURATION_RANGE.1));
            }
        })
    };

    // The host's motion now, with and without the damper: the designed one against the current
    // model while the designer previews one, else the current model against the baseline.
    let analysis = r.analysis.as_ref().as_ref().ok();
    let omega = r.excitation_hz * std::f64::consts::TAU;
    let quantity = state.view.quantity;
    let host_id = host(&r.model).map(|j| r.model.bodies[j].id.clone());
    let current = |label: &str| -> Option<(String, [Option<C64>; 2])> {
        let m = host_motion(
            &r.model,
            analysis?,
            host_id.as_deref()?,
            omega,
            r.forced.as_ref().as_ref(),
        )?;
        Some((label.to_owned(), m))
    };
    let other = |label: String, c: &Compared| -> Option<(String, [Option<C64>; 2])> {
        let m = host_motion(&c.model, &c.analysis, host_id.as_deref()?, omega, None)?;
        Some((label, m))
    };
    let rows: Vec<(String, [Option<C64>; 2])> =
        match (r.preview.as_ref(), r.baseline.as_ref(), &state.baseline) {
            (Some(p), _, _) => [
                current("without the damper"),
                other("with the designed damper".to_owned(), p),
            ]
            .into_iter()
            .flatten()
            .collect(),
            (None, Some(b), Some(base)) => [
                other(format!("without: the model {}", base.label), b),
                current("with: the current model"),
            ]
            .into_iter()
            .flatten()
            .collect(),
            _ => current("this model").into_iter().collect(),
        };
    // In SI units with a prefix: `with_unit` writes a rotation in mrad or µrad itself.
    let cell = |v: Option<C64>, rotation: bool| match v {
        Some(x) => with_unit((x * quantity.factor(omega)).norm(), quantity.unit(rotation)),
        None => "unbounded".to_owned(),
    };
    let readout = html! {
        <table class="sweep-readout" id="sweep-readout">
            <thead><tr><th scope="col">{ format!("{} at {}", host_id.as_deref().unwrap_or("—"), hz_rpm(r.excitation_hz)) }</th><th scope="col">{ "vertical" }</th><th scope="col">{ "rotation" }</th></tr></thead>
            <tbody>
                { for rows.iter().map(|(label, m)| html! {
                    <tr><th scope="row">{ label.clone() }</th><td class="num">{ cell(m[0], false) }</td><td class="num">{ cell(m[1], true) }</td></tr>
                }) }
            </tbody>
        </table>
    };

    // The run-up in time, on demand, in slices between frames.
    let shown = use_state(|| None::<Shown>);
    let status = use_state(String::new);
    let job = use_mut_ref(|| None::<RunUp>);
    let k = r
        .effects
        .as_ref()
        .as_ref()
        .map(|e| e.output)
        .unwrap_or_else(|| default_output(&r.probes, host(&r.model), state.designer.direction_deg));
    let run = {
        let (r, shown, status, job, duration) = (
            r.clone(),
            shown.clone(),
            status.clone(),
            job.clone(),
            *duration,
        );
        Callback::from(move |_| {
            // One run-up at a time: the one under way finishes first.
            if job.borrow().is_some() {
                return;
            }
            let (Some(a), Some(probe), Some(response)) = (
                r.analysis.as_ref().as_ref().ok(),
                r.probes.get(k),
                r.response.as_ref().as_ref(),
            ) else {
                return;
            };
            let request = RunUpRequest {
                from_hz: r.model.sweep.f_min_hz,
                to_hz: r.model.sweep.f_max_hz,
                duration_s: duration,
                outputs: vec![probe.clone()],
                quantity: response.quantity,
                max_samples: SAMPLES,
            };
            let started = crate::solver::runup::plan(&r.model, a, &request).and_then(|plan| {
                if plan.work > PAGE_WORK {
                    return Err(crate::solver::SolveError::Request(format!(
                        "this run-up needs {} time steps on {} degrees of freedom (about {} operations), too many for the page: run `damperlab runup FILE --from {} --to {} --duration {}` instead",
                        plan.steps, a.assembly.len(), sig(plan.work, 2), request.from_hz, request.to_hz, duration
                    )));
                }
                RunUp::new(&r.model, a, &request)
            });
            let run = match started {
                Ok(run) => run,
                Err(e) => {
                    status.set(e.to_string());
                    return;
                }
            };
            let n = a.assembly.len() as f64;
            let slice = ((SLICE_WORK / (4.0 * n * n)) as usize).max(100);
            *job.borrow_mut() = Some(run);
            status.set("integrating…".to_owned());
            let steady: Vec<(f64, f64)> = response
                .frequencies_hz
                .iter()
                .zip(&response.values[k])
                .filter_map(|(&f, v)| Some((f, v.as_ref()?.norm())))
                .collect();
            let finished = Shown {
                revision: r.key.revision,
                label: probe.label.clone(),
                unit: response.quantity.unit(probe.axis == Axis::Rz),
                duration_s: duration,
                steady: Rc::new(steady),
                envelope: Rc::default(),
            };
            step(job.clone(), slice, status.clone(), shown.clone(), finished);
        })
    };

    // Draw the finished run-up.
    let canvas_ref = use_node_ref();
    // Redrawn when the canvas is resized (a rotated phone, a narrower window) and with the
    // page's text size.
    let size = use_state(|| (0.0f64, 0.0f64, 1.0f64));
    {
        let (canvas_ref, size) = (canvas_ref.clone(), size.clone());
        use_effect_with(shown.is_some(), move |_| {
            super::observe_size(
                canvas_ref.cast::<web_sys::HtmlElement>(),
                move |w, h, dpr| {
                    if (w, h, dpr) != *size {
                        size.set((w, h, dpr));
                    }
                },
            )
        });
    }
    {
        let canvas_ref = canvas_ref.clone();
        use_effect_with(
            ((*shown).clone(), *size, state.large_text),
            move |(shown, (w, _, dpr), large)| {
                if let (Some(s), Some(canvas)) = (shown, canvas_ref.cast::<HtmlCanvasElement>()) {
                    let w = w.max(300.0);
                    canvas.set_width((w * dpr) as u32);
                    canvas.set_height((220.0 * dpr) as u32);
                    let legibility =
                        crate::draw::canvas::Legibility::new(super::page_font_px(*large), *large);
                    let _ = crate::draw::runup_chart::draw_runup(
                        &canvas,
                        &s.steady,
                        &s.envelope,
                        s.unit,
                        *dpr,
                        legibility,
                    );
                }
            },
        );
    }
    let fresh = shown.as_ref().filter(|s| s.revision == r.key.revision);
    let summary = fresh.map(|s| {
        let words = |p: Option<(f64, f64)>| {
            p.map_or("—".to_owned(), |(f, a)| {
                format!("{} at {}", with_unit(a, s.unit), hz_rpm(f))
            })
        };
        html! {
            <p class="small" id="runup-summary">{ format!(
                "{}: steady-state peak {}; run up in {} s, peak {}.",
                s.label, words(peak(&s.steady)), sig(s.duration_s, 3), words(peak(&s.envelope))
            ) }</p>
        }
    });
    let stale = shown.is_some() && fresh.is_none();
    // Nothing to sweep or integrate without a load (the chart says what to add).
    let undriven = crate::draw::advice::undriven(&r.model);
    // An empty model (a new one) has nothing to run up: no read-out of outputs it lacks.
    let empty = r.model.bodies.is_empty();
    let idle = analysis.is_none() || undriven.is_some() || empty;
    // The device's motors (unbalances, whose force grows with the speed squared) run up in
    // speed; a model driven by forces alone is swept in frequency.
    let motors = r.model.loads.iter().any(|l| {
        matches!(
            l.kind,
            crate::model::LoadSpec::Harmonic {
                per_omega2: true,
                ..
            }
        )
    });
    let (heading, sweep_label) = if motors || undriven.is_some() {
        ("Run-up: the motors' speed swept", "▶ Sweep the speed")
    } else {
        (
            "Run-up: the forcing frequency swept",
            "▶ Sweep the frequency",
        )
    };

    html! {
        <section class="sweep" aria-labelledby="sweep-heading">
            <h3 id="sweep-heading">{ heading }</h3>
            <div class="button-row">
                <button type="button" class="button" id="sweep-play" onclick={play} aria-pressed={sweeping.to_string()} disabled={idle}>
                    { if sweeping { "❚❚ Pause the sweep" } else { sweep_label } }
                </button>
                <label class="small">{ format!(" {} to {} Hz in ", sig(sweep.f_min_hz, 3), sig(sweep.f_max_hz, 3)) }
                    <input type="range" id="sweep-duration" min={DURATION_RANGE.0.to_string()} max={DURATION_RANGE.1.to_string()} step="5"
                        value={duration.to_string()} oninput={on_duration} aria-valuetext={format!("{} s", *duration)} />
                    <output for="sweep-duration">{ format!(" {} s", *duration) }</output>
                </label>
            </div>
            if let Some(why) = undriven {
                <p class="small muted" id="sweep-undriven">{ why.runup() }</p>
            }
            if empty {
                <p class="small muted" id="sweep-undriven">{ "Nothing to run up yet: the model is empty." }</p>
            } else {
                { readout }
            }
            <div class="button-row">
                <button type="button" class="button" id="runup-run" onclick={run} disabled={idle}>{ "Integrate this run-up in time" }</button>
                <span class="small" id="runup-status" role="status">{ (*status).clone() }</span>
            </div>
            if fresh.is_some() {
                <canvas ref={canvas_ref} id="runup-canvas" class="runup-canvas" role="img"
                    aria-label="The run-up's envelope against the speed, over the steady-state amplitude (grey)" />
            }
            { for summary }
            if stale {
                <p class="small muted">{ "The model has changed since the last run-up: run it again." }</p>
            }
            <p class="small muted">{ "Grey: the steady state at each speed; orange: the envelope while the speed rises. A fast run-up passes a resonance with a lower, later peak; the steady-state curve is the limit of a slow sweep." }</p>
        </section>
    }
}

/// Integrates a slice of the run-up, then yields to the page until the next task.
fn step(
    job: Rc<RefCell<Option<RunUp>>>,
    slice: usize,
    status: UseStateHandle<String>,
    shown: UseStateHandle<Option<Shown>>,
    finished: Shown,
) {
    let mut slot = job.borrow_mut();
    let Some(run) = slot.as_mut() else { return };
    match run.advance(slice) {
        Ok(false) => {
            status.set(format!(
                "integrating… {} %",
                100 * run.steps_done() / run.plan().steps.max(1)
            ));
            drop(slot);
            let later = Closure::once_into_js(move || step(job, slice, status, shown, finished));
            if let Some(w) = web_sys::window() {
                let _ = w.set_timeout_with_callback_and_timeout_and_arguments_0(
                    later.unchecked_ref(),
                    0,
                );
            }
        }
        Ok(true) => {
            let Some(run) = slot.take() else { return };
            let plan = *run.plan();
            match run.finish() {
                Ok(result) => {
                    let envelope = result
                        .speed_hz
                        .iter()
                        .copied()
                        .zip(result.outputs[0].envelope.iter().copied())
                        .collect();
                    status.set(format!(
                        "{} time steps of {} ms",
                        plan.steps,
                        sig(plan.step_s * 1e3, 3)
                    ));
                    shown.set(Some(Shown {
                        envelope: Rc::new(envelope),
                        ..finished
                    }));
                }
                Err(e) => status.set(e.to_string()),
            }
        }
        Err(e) => {
            slot.take();
            status.set(e.to_string());
        }
    }
}

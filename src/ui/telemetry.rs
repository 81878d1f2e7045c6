//! Figures the measurement scripts read from the page (`window.__damperlab`): the time of each
//! recompute and when the first chart was drawn. Written only from effects.

use wasm_bindgen::JsValue;

pub(crate) fn store() -> Option<js_sys::Object> {
    let window = web_sys::window()?;
    let key = JsValue::from_str("__damperlab");
    let existing = js_sys::Reflect::get(&window, &key)
        .ok()
        .filter(|v| v.is_object());
    match existing {
        Some(v) => Some(v.into()),
        None => {
            let o = js_sys::Object::new();
            js_sys::Reflect::set(&o, &JsValue::from_str("recomputes"), &js_sys::Array::new())
                .ok()?;
            js_sys::Reflect::set(
                &o,
                &JsValue::from_str("dragLatencies"),
                &js_sys::Array::new(),
            )
            .ok()?;
            js_sys::Reflect::set(&window, &key, &o).ok()?;
            Some(o)
        }
    }
}

/// Milliseconds since navigation.
pub fn now() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map(|p| p.now())
        .unwrap_or(0.0)
}

/// Records one recompute: the model's name, its DOF count and the solver time (ms), split
/// into the analysis (assembly and modes) and the chart's response.
pub fn recompute(name: &str, dofs: usize, analysis_ms: f64, response_ms: f64) {
    let ms = analysis_ms + response_ms;
    let Some(o) = store() else { return };
    let Ok(list) = js_sys::Reflect::get(&o, &JsValue::from_str("recomputes")) else {
        return;
    };
    let entry = js_sys::Object::new();
    let _ = js_sys::Reflect::set(&entry, &"model".into(), &JsValue::from_str(name));
    set(&entry, "dofs", dofs as f64);
    set(&entry, "ms", ms);
    set(&entry, "analysisMs", analysis_ms);
    set(&entry, "responseMs", response_ms);
    if let Ok(list) = list.dyn_into::<js_sys::Array>() {
        list.push(&entry);
    }
}

use wasm_bindgen::JsCast;

/// Sets `key` of a JS object to `value`.
fn set(o: &js_sys::Object, key: &str, value: f64) {
    let _ = js_sys::Reflect::set(o, &JsValue::from_str(key), &JsValue::from_f64(value));
}

/// Adds one to the counter `key` of a JS object.
fn count(o: &js_sys::Object, key: &str) {
    let n = js_sys::Reflect::get(o, &JsValue::from_str(key))
        .ok()
        .and_then(|v| v.as_f64())
        .unwrap_or(0.0);
    set(o, key, n + 1.0);
}

thread_local! {
    /// When the last pointer event that edits the model was handled (ms).
    static POINTER_AT: std::cell::Cell<f64> = const { std::cell::Cell::new(0.0) };
    /// When each pointer move that changed the model happened (ms), until an analysis takes
    /// them in.
    static INPUTS: std::cell::RefCell<Vec<f64>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// A pointer event is about to edit the model (a drag's preview).
pub fn pointer_edits() {
    POINTER_AT.with(|t| t.set(now()));
}

/// The model changed during a drag: the chart that first shows the results closes the
/// measurement from that pointer event to the redrawn chart.
pub fn model_changed_by_pointer() {
    let at = POINTER_AT.with(|t| t.get());
    INPUTS.with(|i| i.borrow_mut().push(at));
}

/// The pointer moves an analysis about to start includes (they were all dispatched before it).
pub fn take_inputs() -> Vec<f64> {
    INPUTS.with(|i| std::mem::take(&mut *i.borrow_mut()))
}

/// Records a chart drawing: the first one's time since navigation, each one's duration, and
/// for each pointer move whose results it is the first to show, the time from that move to
/// the redrawn chart (`dragLatencies`).
pub fn chart_drawn(ms: f64, inputs: &[f64]) {
    let Some(o) = store() else { return };
    if js_sys::Reflect::get(&o, &JsValue::from_str("firstChartMs"))
        .map(|v| v.is_undefined())
        .unwrap_or(true)
    {
        set(&o, "firstChartMs", now());
    }
    set(&o, "lastChartDrawMs", ms);
    count(&o, "charts");
    if !inputs.is_empty()
        && let Ok(list) = js_sys::Reflect::get(&o, &JsValue::from_str("dragLatencies"))
        && let Ok(list) = list.dyn_into::<js_sys::Array>()
    {
        let t = now();
        for since in inputs {
            list.push(&JsValue::from_f64(t - since));
        }
    }
}

/// Counts animation frames drawn (the browser test reads it to see the loop run and stop).
pub fn frame_drawn() {
    let Some(o) = store() else { return };
    count(&o, "frames");
}

/// Records how long the exact damped modes of a model with dashpots took (ms).
pub fn damped_modes(ms: f64) {
    let Some(o) = store() else { return };
    set(&o, "lastDampedModesMs", ms);
    count(&o, "dampedModes");
}

/// Counts analyses in the worker superseded by a newer edit (`workerSuperseded`).
pub fn superseded() {
    let Some(o) = store() else { return };
    count(&o, "workerSuperseded");
}

/// Records the first results of an analysis in the worker that sends its damped poles next
/// (a model with dashpots): its time from request to those results (ms), in `workerPartials`.
pub fn worker_partial(ms: f64) {
    let Some(o) = store() else { return };
    set(&o, "lastWorkerPartialMs", ms);
    count(&o, "workerPartials");
}

/// Records an analysis in the worker: its time from request to results (ms), in
/// `workerAnalyses`.
pub fn worker_analysis(ms: f64) {
    let Some(o) = store() else { return };
    set(&o, "lastWorkerMs", ms);
    count(&o, "workerAnalyses");
}

//! The web app's entry point (built by Trunk for wasm32); the app itself is `damperlab::ui`.
//! The same module runs in the page's analysis worker (`www/worker.js`), where there is no
//! window: there `main` does nothing and the worker calls `analyse_model`.
#[cfg(not(target_arch = "wasm32"))]
fn main() {
    eprintln!(
        "the DamperLab page runs in a browser: build it with `scripts/trunk.sh build` (see README)"
    );
    std::process::exit(2);
}

// The page's allocator: Talc is a few KB smaller than the standard library's dlmalloc, and no
// slower for the solver's many small matrices (README, "The page").
#[cfg(target_arch = "wasm32")]
#[global_allocator]
static ALLOCATOR: talc::wasm::WasmDynamicTalc = talc::wasm::new_wasm_dynamic_allocator();

#[cfg(target_arch = "wasm32")]
fn main() {
    if web_sys::window().is_some() {
        damperlab::ui::start();
    }
}

/// The worker's analysis of a model (format-v1 JSON) for the response quantity `quantity`
/// (0 displacement, 1 velocity, 2 acceleration): see `damperlab::ui::worker::analyse`, whose
/// first results (with dashpots, before the damped poles) go to `first` as a `Float64Array`.
#[cfg(target_arch = "wasm32")]
#[wasm_bindgen::prelude::wasm_bindgen]
pub fn analyse_model(
    model: &str,
    quantity: u32,
    first: &js_sys::Function,
) -> Result<Vec<f64>, wasm_bindgen::JsError> {
    let first = |data: Vec<f64>| {
        let array = js_sys::Float64Array::from(data.as_slice());
        // Only www/worker.js's postMessage, which takes a typed array; should it throw, the
        // page still gets the final results, and the worker's own errors reach it.
        let _ = first.call1(&wasm_bindgen::JsValue::NULL, &array);
    };
    damperlab::ui::worker::analyse(model, quantity, &first)
        .map_err(|e| wasm_bindgen::JsError::new(&e))
}

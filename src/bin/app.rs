//! The web app's entry point (built by Trunk for wasm32); the app itself is `damperlab::ui`.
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
    damperlab::ui::start();
}

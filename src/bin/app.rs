//! The web app's entry point (built by Trunk for wasm32); the app itself is `damperlab::ui`.
#[cfg(not(target_arch = "wasm32"))]
fn main() {
    eprintln!("the DamperLab page runs in a browser: build it with `trunk build` (see README)");
    std::process::exit(2);
}

#[cfg(target_arch = "wasm32")]
fn main() {
    damperlab::ui::start();
}

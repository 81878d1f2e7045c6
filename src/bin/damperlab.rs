//! The `damperlab` command line: analyses model files as the paper's MATLAB program did.
#[cfg(not(target_arch = "wasm32"))]
fn main() {
    std::process::exit(damperlab::cli::main());
}

#[cfg(target_arch = "wasm32")]
fn main() {}

//! The `damperlab` command line: analyses model files as the paper's MATLAB program did.

/// The native allocator: one that keeps freed memory for the next analysis (Cargo.toml says why).
#[cfg(not(target_arch = "wasm32"))]
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

#[cfg(not(target_arch = "wasm32"))]
fn main() {
    std::process::exit(damperlab::cli::main());
}

#[cfg(target_arch = "wasm32")]
fn main() {}

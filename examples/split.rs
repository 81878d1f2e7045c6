//! Where the full analysis of `benches/analysis.rs` spends its time, on-CPU (the thread's CPU
//! clock, which a load from elsewhere on the machine does not inflate): assembly, the modes,
//! the damped poles (with dashpots) and the all-DOF sweep at the 1000 base frequencies, for the
//! generated chains. Prints the median per call of each part (ms).
//!
//! Usage: `cargo run --release --example split [bodies ...]` (default 1 3 10 30 100).

/// The native allocator, as in the CLI (Cargo.toml says why).
#[cfg(not(target_arch = "wasm32"))]
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

use damperlab::catalog::generated_chain;
use damperlab::model::Model;
use damperlab::solver::{
    Analysis, Assembly, Harmonic, Method, Modes, Quantity, base_grid, statespace,
};

#[path = "support/clock.rs"]
mod clock;
use clock::median_ms;

fn main() {
    let sizes: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("a number of bodies"))
        .collect();
    let sizes = if sizes.is_empty() {
        vec![1, 3, 10, 30, 100]
    } else {
        sizes
    };
    println!("| bodies | damping | full analysis | assembly | modes | damped poles | sweep |");
    println!("|---:|---|---:|---:|---:|---:|---:|");
    for bodies in sizes {
        for dashpots in [false, true] {
            let model = Model::check(&generated_chain(bodies, dashpots)).unwrap();
            let frequencies = base_grid(&model.sweep);
            let full = median_ms(|| {
                let analysis = Analysis::new(&model).unwrap();
                analysis
                    .response_at(
                        &model,
                        None,
                        &frequencies,
                        Quantity::Displacement,
                        Method::Auto,
                    )
                    .values
                    .len()
            });
            let assembly = median_ms(|| Assembly::new(&model));
            let asm = Assembly::new(&model);
            let modes_ms = median_ms(|| Modes::undamped(&asm).unwrap());
            let modes = Modes::undamped(&asm).unwrap();
            let poles = median_ms(|| statespace::damped_poles(&asm, &modes).unwrap());
            let sweep = median_ms(|| {
                let excitation = asm.harmonic_forces(&model);
                Harmonic::new(&asm, &modes, Method::Auto)
                    .sweep(&excitation, None, &frequencies, Quantity::Displacement)
                    .values
                    .len()
            });
            let label = if dashpots { "dashpots" } else { "Rayleigh" };
            println!(
                "| {bodies} | {label} | {full:.3} | {assembly:.3} | {modes_ms:.3} | {poles:.3} | {sweep:.3} |"
            );
        }
    }
}

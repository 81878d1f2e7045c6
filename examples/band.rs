//! The banded symmetric eigensolver (`damperlab::solver::band`) against the dense ones, on the
//! generated chains' `M^{-1/2} K M^{-1/2}`: the median on-CPU time (ms, `support/clock.rs`) of the banded route,
//! of the page's dense solver (`symeig`, Householder and QL) and natively of faer's, and where
//! the banded one is chosen (`band::pays`). This is where `pays`'s crossover comes from.
//!
//! Usage: `cargo run --release --example band [bodies ...]` (default 10 16 20 30 50 100 200 500).

/// The native allocator, as in the CLI (Cargo.toml says why).
#[cfg(not(target_arch = "wasm32"))]
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

use damperlab::catalog::generated_chain;
use damperlab::model::Model;
use damperlab::solver::{Assembly, band, symeig};

#[path = "support/clock.rs"]
mod clock;
use clock::median_ms;

fn main() {
    let sizes: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("a number of bodies"))
        .collect();
    let sizes = if sizes.is_empty() {
        vec![10, 16, 20, 30, 50, 100, 200, 500]
    } else {
        sizes
    };
    println!("| bodies | DOFs | half-bandwidth | banded | dense (page) | faer | banded chosen |");
    println!("|---:|---:|---:|---:|---:|---:|---|");
    for bodies in sizes {
        let model = Model::check(&generated_chain(bodies, false)).unwrap();
        let asm = Assembly::new(&model);
        let n = asm.len();
        let s: Vec<f64> = asm.mass.iter().map(|m| 1.0 / m.sqrt()).collect();
        let mut h = vec![0.0; n * n];
        for j in 0..n {
            for i in 0..n {
                h[j * n + i] = asm.stiffness[(i, j)] * s[i] * s[j];
            }
        }
        let b = band::half_bandwidth(&h, n);
        let banded = median_ms(|| band::symmetric_eigen(&h, n, b).expect("the banded route"));
        let dense = if n <= 600 {
            format!("{:.3}", median_ms(|| symeig::symmetric_eigen(&h, n)))
        } else {
            "—".to_owned()
        };
        let faer = median_ms(|| {
            faer::MatRef::from_column_major_slice(&h, n, n)
                .self_adjoint_eigen(faer::Side::Lower)
                .map(|e| e.S().column_vector()[0])
        });
        println!(
            "| {bodies} | {n} | {b} | {banded:.3} | {dense} | {faer:.3} | {} |",
            if band::pays(n, b) { "yes" } else { "no" }
        );
    }
}

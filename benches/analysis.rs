//! Full analysis of generated chains: assemble + modes + the response of every DOF to the
//! model's loads at 1000 frequencies, for 1, 3, 10, 30 and 100 bodies, with Rayleigh damping
//! and with dashpots. `scripts/bench.sh` runs it and prints the medians.

/// The native allocator, as in the CLI (Cargo.toml says why).
#[cfg(not(target_arch = "wasm32"))]
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use damperlab::catalog::generated_chain;
use damperlab::model::Model;
use damperlab::solver::{Analysis, Method, Quantity, base_grid};

fn full_analysis(c: &mut Criterion) {
    for (label, dashpots) in [("rayleigh", false), ("dashpots", true)] {
        let mut group = c.benchmark_group(format!("full_analysis_{label}"));
        for bodies in [1usize, 3, 10, 30, 100] {
            let model = Model::check(&generated_chain(bodies, dashpots)).unwrap();
            let frequencies = base_grid(&model.sweep);
            assert_eq!(frequencies.len(), 1000);
            if bodies >= 30 {
                group.sample_size(20);
            }
            group.bench_with_input(BenchmarkId::from_parameter(bodies), &model, |b, model| {
                b.iter(|| {
                    let analysis = Analysis::new(model).unwrap();
                    let response = analysis.response_at(
                        model,
                        None,
                        &frequencies,
                        Quantity::Displacement,
                        Method::Auto,
                    );
                    std::hint::black_box(response.values.len())
                })
            });
        }
        group.finish();
    }
}

/// The parts separately, for 30 bodies: where the time goes.
fn parts(c: &mut Criterion) {
    let mut group = c.benchmark_group("parts_30_bodies");
    group.sample_size(20);
    for (label, dashpots) in [("rayleigh", false), ("dashpots", true)] {
        let model = Model::check(&generated_chain(30, dashpots)).unwrap();
        let frequencies = base_grid(&model.sweep);
        group.bench_function(format!("modes_{label}"), |b| {
            b.iter(|| Analysis::new(&model).unwrap())
        });
        let analysis = Analysis::new(&model).unwrap();
        group.bench_function(format!("response_{label}"), |b| {
            b.iter(|| {
                analysis.response_at(
                    &model,
                    None,
                    &frequencies,
                    Quantity::Displacement,
                    Method::Auto,
                )
            })
        });
    }
    group.finish();
}

criterion_group!(benches, full_analysis, parts);
criterion_main!(benches);

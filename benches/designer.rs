//! What the damper designer and the run-up cost: one comparison of an output before and after
//! a damper (two single-frequency solves), the effective band's search, a whole slider move
//! (mistune, add the damper, check, analyse, compare, band), and run-ups; on
//! `paper-block-damper` (the paper's block and its damper) and the generated 30-body chain.
//! `scripts/bench.sh designer` runs it and prints the medians.

/// The native allocator, as in the CLI (Cargo.toml says why).
#[cfg(not(target_arch = "wasm32"))]
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

use criterion::{Criterion, criterion_group, criterion_main};
use damperlab::catalog::generated_chain;
use damperlab::model::{Axis, Model, ModelFile, Probe};
use damperlab::solver::{
    Analysis, DamperDesign, DamperRequest, Effect, Quantity, RunUpRequest, Target, Tuning,
    add_damper, design_damper, mistune, run_up,
};

/// A host, a damper designed for it, and the output at the mount.
struct Case {
    name: &'static str,
    file: ModelFile,
    model: Model,
    request: DamperRequest,
    design: DamperDesign,
}

fn cases() -> Vec<Case> {
    let (file, model) = damperlab::catalog::load("paper-block").unwrap();
    let request = DamperRequest {
        body: 0,
        at: [0.0, 0.1],
        direction_deg: 90.0,
        target: Target::Mode(2),
        mass_ratio: 0.05,
    };
    let a = Analysis::for_response(&model).unwrap();
    let design = design_damper(&model, &a.assembly, &a.modes, &request, Tuning::Paper).unwrap();
    let block = Case {
        name: "paper_block_damper",
        file,
        model,
        request,
        design,
    };
    // The chain's damper on its first block, vertically, for the mode that moves it most.
    let file = generated_chain(30, false);
    let model = Model::check(&file).unwrap();
    let a = Analysis::for_response(&model).unwrap();
    let (request, design) = (1..=a.modes.len())
        .filter_map(|mode| {
            let request = DamperRequest {
                body: 0,
                at: model.bodies[0].centre,
                direction_deg: 90.0,
                target: Target::Mode(mode),
                mass_ratio: 0.05,
            };
            let d = design_damper(&model, &a.assembly, &a.modes, &request, Tuning::Paper).ok()?;
            Some((request, d))
        })
        .max_by(|x, y| x.1.participation.total_cmp(&y.1.participation))
        .unwrap();
    let chain = Case {
        name: "chain_30",
        file,
        model,
        request,
        design,
    };
    vec![block, chain]
}

fn output(case: &Case) -> Probe {
    Probe {
        body: case.request.body,
        at: case.request.at,
        axis: Axis::Y,
        label: "mount".to_owned(),
    }
}

fn designer(c: &mut Criterion) {
    for case in cases() {
        let mut group = c.benchmark_group(format!("designer_{}", case.name));
        group.sample_size(20);
        let before = Analysis::new(&case.model).unwrap();
        let target = case.design.target_frequency_hz;
        let damped =
            Model::check(&add_damper(&case.file, &case.model, &case.request, &case.design).0)
                .unwrap();
        let after = Analysis::new(&damped).unwrap();
        let probe = output(&case);
        group.bench_function("effect_new", |b| {
            b.iter(|| Effect::new((&case.model, &before), (&damped, &after), &probe).unwrap())
        });
        let effect = Effect::new((&case.model, &before), (&damped, &after), &probe).unwrap();
        group.bench_function("compare_at_target", |b| b.iter(|| effect.at(target)));
        let evaluations = effect.band(target).unwrap().map_or(0, |b| b.evaluations);
        println!(
            "{}: the band's search takes {evaluations} evaluations",
            case.name
        );
        group.bench_function("band", |b| b.iter(|| effect.band(target).unwrap()));
        // One move of the mistuning slider: everything downstream of the design.
        group.bench_function("slider_move", |b| {
            b.iter(|| {
                let design = mistune(&case.design, 1.07).unwrap();
                let (file, _) = add_damper(&case.file, &case.model, &case.request, &design);
                let damped = Model::check(&file).unwrap();
                let after = Analysis::for_response(&damped).unwrap();
                let effect =
                    Effect::new((&case.model, &before), (&damped, &after), &probe).unwrap();
                (effect.at(target), effect.band(target).unwrap())
            })
        });
        group.bench_function("run_up_0_to_10_hz_in_10_s", |b| {
            let request = RunUpRequest {
                from_hz: 0.0,
                to_hz: 10.0,
                duration_s: 10.0,
                outputs: vec![probe.clone()],
                quantity: Quantity::Displacement,
                max_samples: 5000,
            };
            b.iter(|| run_up(&damped, &after, &request).unwrap())
        });
        group.finish();
    }
}

criterion_group!(benches, designer);
criterion_main!(benches);

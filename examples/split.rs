//! Where the full analysis of `benches/analysis.rs` spends its time, on-CPU (the thread's CPU
//! clock, which a load from elsewhere on the machine does not inflate): assembly, the modes,
//! the damped poles (with dashpots) and the all-DOF sweep at the 1000 base frequencies, for the
//! generated chains. Prints the median per call of each part (ms).
//!
//! Usage: `cargo run --release --example split [bodies ...]` (default 1 3 10 30 100).

use std::time::Duration;

use damperlab::catalog::generated_chain;
use damperlab::model::Model;
use damperlab::solver::{
    Analysis, Assembly, Harmonic, Method, Modes, Quantity, base_grid, statespace,
};

/// The calling thread's on-CPU time.
#[cfg(target_os = "linux")]
fn cpu_time() -> Duration {
    #[repr(C)]
    struct Timespec {
        sec: i64,
        nsec: i64,
    }
    unsafe extern "C" {
        fn clock_gettime(clock: i32, ts: *mut Timespec) -> i32;
    }
    const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
    let mut ts = Timespec { sec: 0, nsec: 0 };
    // SAFETY: `ts` is a valid timespec for the call to write.
    let rc = unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime");
    Duration::new(ts.sec as u64, ts.nsec as u32)
}

/// Elsewhere, the wall clock (inflated by any load).
#[cfg(not(target_os = "linux"))]
fn cpu_time() -> Duration {
    use std::sync::OnceLock;
    static START: OnceLock<std::time::Instant> = OnceLock::new();
    START.get_or_init(std::time::Instant::now).elapsed()
}

/// The median over 15 samples of the mean on-CPU time per call (ms), each sample as many calls
/// as fill about 30 ms.
fn median_ms<R>(mut f: impl FnMut() -> R) -> f64 {
    let t = cpu_time();
    std::hint::black_box(f());
    let once = (cpu_time() - t).as_secs_f64().max(1e-7);
    let calls = ((0.03 / once) as usize).max(1);
    let mut samples: Vec<f64> = (0..15)
        .map(|_| {
            let t = cpu_time();
            for _ in 0..calls {
                std::hint::black_box(f());
            }
            (cpu_time() - t).as_secs_f64() * 1e3 / calls as f64
        })
        .collect();
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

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

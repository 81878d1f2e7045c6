//! The examples' clock: the calling thread's on-CPU time, which a load from elsewhere on a
//! shared machine does not inflate, and the median of repeated calls by it. Included by
//! `#[path]` from each example, so it is not an example of its own.

use std::time::Duration;

/// The calling thread's on-CPU time.
#[cfg(target_os = "linux")]
pub fn cpu_time() -> Duration {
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
pub fn cpu_time() -> Duration {
    use std::sync::OnceLock;
    static START: OnceLock<std::time::Instant> = OnceLock::new();
    START.get_or_init(std::time::Instant::now).elapsed()
}

/// The median over 15 samples of the mean on-CPU time per call (ms), each sample as many calls
/// as fill about 30 ms.
pub fn median_ms<R>(mut f: impl FnMut() -> R) -> f64 {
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

//! Natively on x86-64: the vector state faer leaves behind.
//!
//! faer's kernels (hand-written AVX-512) return with the upper halves of the vector registers
//! in use, and then every SSE instruction of the code after them (this crate is built for the
//! baseline x86-64) waits on them: measured, an assembly after the sweep's products ran 1.7
//! times slower. `vzeroupper` clears that state, as compiled AVX code does on leaving a
//! function; each call into faer is followed by [`clear_upper_state`].

/// Clears the upper halves of the vector registers (nothing where AVX is absent).
#[cfg(target_arch = "x86_64")]
pub fn clear_upper_state() {
    #[target_feature(enable = "avx")]
    fn zero_upper() {
        std::arch::x86_64::_mm256_zeroupper()
    }
    if std::arch::is_x86_feature_detected!("avx") {
        // SAFETY: AVX was just detected.
        unsafe { zero_upper() }
    }
}

/// Nothing to clear on other architectures.
#[cfg(not(target_arch = "x86_64"))]
pub fn clear_upper_state() {}

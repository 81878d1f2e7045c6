//! The sweep's dense product `C = A B` in the page, with WebAssembly SIMD: two rows of `f64`
//! per instruction.
//!
//! The page is optimised for size, where the compiler vectorises nothing and nalgebra's
//! product runs matrixmultiply's portable 4 × 4 kernel one number at a time; with dashpots
//! the sweep's Woodbury products are most of a recompute. Here each 4 × 4 block of `C` is
//! eight `f64x2` accumulators over the inner dimension: one load of a column pair of `A` serves
//! four columns of `B`. Only built for wasm32 with `simd128` (the page and its Node tests);
//! natively faer or nalgebra multiply.

use core::arch::wasm32::{f64x2_add, f64x2_mul, f64x2_splat, v128, v128_load, v128_store};

/// `c = a b` for column-major `a` (`m × k`), `b` (`k × n`) and `c` (`m × n`).
pub fn product(c: &mut [f64], a: &[f64], b: &[f64], m: usize, k: usize, n: usize) {
    assert!(
        a.len() == m * k && b.len() == k * n && c.len() == m * n,
        "the shapes agree"
    );
    let rows4 = m - m % 4;
    let cols4 = n - n % 4;
    for j in (0..cols4).step_by(4) {
        for i in (0..rows4).step_by(4) {
            block(c, a, b, m, k, i, j);
        }
    }
    // The rows and columns beyond the last whole block, one number at a time.
    for j in 0..n {
        let rows = if j < cols4 { rows4..m } else { 0..m };
        for i in rows {
            let mut sum = 0.0;
            for p in 0..k {
                sum += a[p * m + i] * b[j * k + p];
            }
            c[j * m + i] = sum;
        }
    }
}

/// The 4 × 4 block of `c` at rows `i..i + 4`, columns `j..j + 4`, written out: the page's
/// size-optimised build unrolls nothing, and an array of accumulators would live in memory.
fn block(c: &mut [f64], a: &[f64], b: &[f64], m: usize, k: usize, i: usize, j: usize) {
    assert!(i + 4 <= m && a.len() == m * k && (j + 4) * k <= b.len());
    let z = f64x2_splat(0.0);
    let (mut c00, mut c01, mut c10, mut c11) = (z, z, z, z);
    let (mut c20, mut c21, mut c30, mut c31) = (z, z, z, z);
    // SAFETY: the assertion keeps every read in bounds: rows i..i + 4 of a's columns
    // 0..k (a is m × k), entries 0..k of b's columns j..j + 4 (b is k × n); v128_load and
    // v128_store read and write unaligned.
    unsafe {
        let (mut pa, pb) = (a.as_ptr().add(i), b.as_ptr().add(j * k));
        for p in 0..k {
            let a0 = v128_load(pa.cast::<v128>());
            let a1 = v128_load(pa.add(2).cast::<v128>());
            let w = f64x2_splat(*pb.add(p));
            c00 = f64x2_add(c00, f64x2_mul(a0, w));
            c01 = f64x2_add(c01, f64x2_mul(a1, w));
            let w = f64x2_splat(*pb.add(k + p));
            c10 = f64x2_add(c10, f64x2_mul(a0, w));
            c11 = f64x2_add(c11, f64x2_mul(a1, w));
            let w = f64x2_splat(*pb.add(2 * k + p));
            c20 = f64x2_add(c20, f64x2_mul(a0, w));
            c21 = f64x2_add(c21, f64x2_mul(a1, w));
            let w = f64x2_splat(*pb.add(3 * k + p));
            c30 = f64x2_add(c30, f64x2_mul(a0, w));
            c31 = f64x2_add(c31, f64x2_mul(a1, w));
            pa = pa.add(m);
        }
    }
    for (q, (lo, hi)) in [(c00, c01), (c10, c11), (c20, c21), (c30, c31)]
        .into_iter()
        .enumerate()
    {
        let at = (j + q) * m + i;
        let out = &mut c[at..at + 4];
        // SAFETY: `out` holds 4 f64, and v128_store writes unaligned.
        unsafe {
            v128_store(out.as_mut_ptr().cast::<v128>(), lo);
            v128_store(out.as_mut_ptr().add(2).cast::<v128>(), hi);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;
    use wasm_bindgen_test::wasm_bindgen_test;

    #[wasm_bindgen_test]
    fn equals_nalgebra_for_every_shape_and_scale() {
        let mut seed = 11u64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for (m, k, n) in [
            (1, 1, 1),
            (4, 1, 4),
            (5, 3, 7),
            (128, 90, 55),
            (128, 10, 90),
            (130, 17, 3),
            (0, 4, 4),
        ] {
            for scale in [1e-12, 1.0, 1e15] {
                let a = DMatrix::from_fn(m, k, |_, _| next() * scale);
                let b = DMatrix::from_fn(k, n, |_, _| next());
                let want = &a * &b;
                let mut c = vec![f64::NAN; m * n];
                product(&mut c, a.as_slice(), b.as_slice(), m, k, n);
                let norm = a.amax() * b.amax() * k as f64;
                for (x, y) in c.iter().zip(want.as_slice()) {
                    assert!(
                        (x - y).abs() <= 1e-14 * norm,
                        "{m}×{k}×{n} at {scale}: {x} vs {y}"
                    );
                }
            }
        }
    }
}

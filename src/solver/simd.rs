//! The page's hottest loops with WebAssembly SIMD, two `f64` per instruction: the sweep's
//! dense product `C = A B`, its modal receptances `1/z` over a block of frequencies and the
//! modal coordinates `q = (p₀ + p₂ω²)/z` from them, the Woodbury correction `q −= z w` and
//! the row updates of its small complex solves; and for the modes ([`super::symeig`]) the
//! column kernels of the Householder reduction and the plane rotation of two columns that the
//! QL iteration applies some n² times.
//!
//! The page is optimised for size, where the compiler vectorises nothing and nalgebra's
//! product runs matrixmultiply's portable 4 × 4 kernel one number at a time; with dashpots
//! the sweep's Woodbury products are most of a recompute. Here each 4 × 4 block of `C` is
//! eight `f64x2` accumulators over the inner dimension: one load of a column pair of `A` serves
//! four columns of `B`. Only built for wasm32 with `simd128` (the page and its Node tests);
//! natively faer or nalgebra multiply.

use crate::model::C64;
use core::arch::wasm32::{
    f64x2_abs, f64x2_add, f64x2_div, f64x2_extract_lane, f64x2_gt, f64x2_lt, f64x2_max, f64x2_mul,
    f64x2_neg, f64x2_splat, f64x2_sub, i64x2_all_true, i64x2_shuffle, v128, v128_and, v128_load,
    v128_store,
};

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
    // The columns beyond the last whole block, four rows at a time; then the rows beyond
    // the last four, one number at a time.
    for j in cols4..n {
        for i in (0..rows4).step_by(4) {
            column(c, a, b, m, k, i, j);
        }
    }
    for j in 0..n {
        for i in rows4..m {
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

/// Rows `i..i + 4` of column `j` of `c` (see [`block`]).
fn column(c: &mut [f64], a: &[f64], b: &[f64], m: usize, k: usize, i: usize, j: usize) {
    assert!(i + 4 <= m && a.len() == m * k && (j + 1) * k <= b.len());
    let z = f64x2_splat(0.0);
    let (mut lo, mut hi) = (z, z);
    // SAFETY: as in `block`, for one column of b.
    unsafe {
        let (mut pa, pb) = (a.as_ptr().add(i), b.as_ptr().add(j * k));
        for p in 0..k {
            let w = f64x2_splat(*pb.add(p));
            lo = f64x2_add(lo, f64x2_mul(v128_load(pa.cast::<v128>()), w));
            hi = f64x2_add(hi, f64x2_mul(v128_load(pa.add(2).cast::<v128>()), w));
            pa = pa.add(m);
        }
    }
    let at = j * m + i;
    let out = &mut c[at..at + 4];
    // SAFETY: `out` holds 4 f64, and v128_store writes unaligned.
    unsafe {
        v128_store(out.as_mut_ptr().cast::<v128>(), lo);
        v128_store(out.as_mut_ptr().add(2).cast::<v128>(), hi);
    }
}

/// `q = (p0 + p2 ω²) z` at each ω of `w`: the modal coordinates from the receptances `z`
/// (`z_re`, `z_im`) into `q_re`, `q_im`, with the arithmetic of `C64`'s product (so bit for bit
/// the scalar loop's).
pub fn modal(
    w: &[f64],
    p0: C64,
    p2: C64,
    (z_re, z_im): (&[f64], &[f64]),
    (q_re, q_im): (&mut [f64], &mut [f64]),
) {
    let n = w.len();
    assert!(z_re.len() >= n && z_im.len() >= n && q_re.len() >= n && q_im.len() >= n);
    // SAFETY: every slice holds at least n values.
    unsafe {
        modal_raw(
            w,
            p0,
            p2,
            [z_re.as_ptr(), z_im.as_ptr()],
            [q_re.as_mut_ptr(), q_im.as_mut_ptr()],
        )
    }
}

/// [`modal`] in place: `re`, `im` hold `z` on entry and `q` on return.
pub fn modal_in_place(w: &[f64], p0: C64, p2: C64, re: &mut [f64], im: &mut [f64]) {
    let n = w.len();
    assert!(re.len() >= n && im.len() >= n);
    let (r, i) = (re.as_mut_ptr(), im.as_mut_ptr());
    // SAFETY: both hold at least n values; each pair is read before it is written.
    unsafe { modal_raw(w, p0, p2, [r.cast_const(), i.cast_const()], [r, i]) }
}

/// # Safety
/// `z` and `q` point at `w.len()` values each (`q` may be `z`).
unsafe fn modal_raw(w: &[f64], p0: C64, p2: C64, z: [*const f64; 2], q: [*mut f64; 2]) {
    let (p0r, p0i) = (f64x2_splat(p0.re), f64x2_splat(p0.im));
    let (p2r, p2i) = (f64x2_splat(p2.re), f64x2_splat(p2.im));
    let pairs = w.len() / 2;
    for p in 0..pairs {
        let k = 2 * p;
        // SAFETY: k + 1 < w.len(), within every buffer (the caller's promise).
        unsafe {
            let wv = v128_load(w.as_ptr().add(k).cast::<v128>());
            let w2 = f64x2_mul(wv, wv);
            let (pr, pi) = (
                f64x2_add(p0r, f64x2_mul(p2r, w2)),
                f64x2_add(p0i, f64x2_mul(p2i, w2)),
            );
            let zr = v128_load(z[0].add(k).cast::<v128>());
            let zi = v128_load(z[1].add(k).cast::<v128>());
            v128_store(
                q[0].add(k).cast::<v128>(),
                f64x2_sub(f64x2_mul(pr, zr), f64x2_mul(pi, zi)),
            );
            v128_store(
                q[1].add(k).cast::<v128>(),
                f64x2_add(f64x2_mul(pr, zi), f64x2_mul(pi, zr)),
            );
        }
    }
    if w.len() % 2 == 1 {
        let k = w.len() - 1;
        // SAFETY: k < w.len().
        unsafe {
            let p = p0 + p2 * (w[k] * w[k]);
            let v = p * C64::new(*z[0].add(k), *z[1].add(k));
            (*q[0].add(k), *q[1].add(k)) = (v.re, v.im);
        }
    }
}

/// `row −= f · pivot` for rows of complex numbers, one number per instruction: with
/// `u = (a, b)`, `f u = (Re f) (a, b) + (−Im f, Im f) (b, a)`, to the bit the scalar product.
pub fn sub_scaled(row: &mut [C64], pivot: &[C64], f: C64) {
    assert_eq!(row.len(), pivot.len(), "two rows of one system");
    let (re, im) = (f64x2_splat(f.re), f64x2_mul(f64x2_splat(f.im), signs()));
    for j in 0..row.len() {
        // SAFETY: j is in bounds of both; a C64 is two f64 (re, im), 16 bytes; unaligned.
        unsafe {
            let (x, u) = (
                row.as_mut_ptr().add(j).cast::<v128>(),
                pivot.as_ptr().add(j),
            );
            let u = v128_load(u.cast::<v128>());
            let swapped = i64x2_shuffle::<1, 0>(u, u);
            let fu = f64x2_add(f64x2_mul(re, u), f64x2_mul(im, swapped));
            v128_store(x, f64x2_sub(v128_load(x), fu));
        }
    }
}

/// `Σ x_k y_k` over two partial sums (even and odd k), added at the end.
pub fn dot(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len().min(y.len());
    let mut acc = f64x2_splat(0.0);
    for p in 0..n / 2 {
        // SAFETY: entries 2p and 2p + 1 exist in both (p < n / 2); unaligned loads.
        unsafe {
            let (a, b) = (x.as_ptr().add(2 * p), y.as_ptr().add(2 * p));
            acc = f64x2_add(acc, f64x2_mul(v128_load(a.cast()), v128_load(b.cast())));
        }
    }
    let mut sum = f64x2_extract_lane::<0>(acc) + f64x2_extract_lane::<1>(acc);
    if n % 2 == 1 {
        sum += x[n - 1] * y[n - 1];
    }
    sum
}

/// [`dot`] of `x` and `y`, and `z_k += x_k a` in the same pass over `x`.
pub fn dot_and_axpy(x: &[f64], y: &[f64], z: &mut [f64], a: f64) -> f64 {
    assert!(
        x.len() == y.len() && x.len() == z.len(),
        "three equally long columns"
    );
    let n = x.len();
    let (mut acc, av) = (f64x2_splat(0.0), f64x2_splat(a));
    for p in 0..n / 2 {
        // SAFETY: entries 2p and 2p + 1 exist in all three (p < n / 2); unaligned.
        unsafe {
            let xv = v128_load(x.as_ptr().add(2 * p).cast());
            let yv = v128_load(y.as_ptr().add(2 * p).cast());
            let zp = z.as_mut_ptr().add(2 * p).cast::<v128>();
            acc = f64x2_add(acc, f64x2_mul(xv, yv));
            v128_store(zp, f64x2_add(v128_load(zp), f64x2_mul(xv, av)));
        }
    }
    let mut sum = f64x2_extract_lane::<0>(acc) + f64x2_extract_lane::<1>(acc);
    if n % 2 == 1 {
        sum += x[n - 1] * y[n - 1];
        z[n - 1] += x[n - 1] * a;
    }
    sum
}

/// `y_k −= a x_k + b z_k`.
pub fn sub_scaled_pair(y: &mut [f64], a: f64, x: &[f64], b: f64, z: &[f64]) {
    assert!(
        x.len() == y.len() && x.len() == z.len(),
        "three equally long columns"
    );
    let n = y.len();
    let (av, bv) = (f64x2_splat(a), f64x2_splat(b));
    for p in 0..n / 2 {
        // SAFETY: entries 2p and 2p + 1 exist in all three (p < n / 2); unaligned.
        unsafe {
            let yp = y.as_mut_ptr().add(2 * p).cast::<v128>();
            let xv = v128_load(x.as_ptr().add(2 * p).cast());
            let zv = v128_load(z.as_ptr().add(2 * p).cast());
            let t = f64x2_add(f64x2_mul(av, xv), f64x2_mul(bv, zv));
            v128_store(yp, f64x2_sub(v128_load(yp), t));
        }
    }
    if n % 2 == 1 {
        y[n - 1] -= a * x[n - 1] + b * z[n - 1];
    }
}

/// `y_k −= a x_k`.
pub fn sub_scaled_real(y: &mut [f64], a: f64, x: &[f64]) {
    assert_eq!(x.len(), y.len(), "two equally long columns");
    let n = y.len();
    let av = f64x2_splat(a);
    for p in 0..n / 2 {
        // SAFETY: entries 2p and 2p + 1 exist in both (p < n / 2); unaligned.
        unsafe {
            let yp = y.as_mut_ptr().add(2 * p).cast::<v128>();
            let xv = v128_load(x.as_ptr().add(2 * p).cast());
            v128_store(yp, f64x2_sub(v128_load(yp), f64x2_mul(av, xv)));
        }
    }
    if n % 2 == 1 {
        y[n - 1] -= a * x[n - 1];
    }
}

/// `q −= z w` for complex numbers stored as real and imaginary parts (two numbers at a time),
/// to the bit the scalar `harmonic::sub_products`.
pub fn sub_products(q: (&mut [f64], &mut [f64]), z: (&[f64], &[f64]), w: (&[f64], &[f64])) {
    let n = q.0.len();
    assert!(
        q.1.len() == n && z.0.len() == n && z.1.len() == n && w.0.len() == n && w.1.len() == n,
        "six equally long columns"
    );
    for p in 0..n / 2 {
        // SAFETY: entries 2p and 2p + 1 exist in all six (p < n / 2); unaligned.
        unsafe {
            let at = |s: &[f64]| v128_load(s.as_ptr().add(2 * p).cast());
            let (zr, zi, wr, wi) = (at(z.0), at(z.1), at(w.0), at(w.1));
            let (qr, qi) = (
                q.0.as_mut_ptr().add(2 * p).cast(),
                q.1.as_mut_ptr().add(2 * p).cast(),
            );
            let re = f64x2_sub(f64x2_mul(zr, wr), f64x2_mul(zi, wi));
            let im = f64x2_add(f64x2_mul(zr, wi), f64x2_mul(zi, wr));
            v128_store(qr, f64x2_sub(v128_load(qr), re));
            v128_store(qi, f64x2_sub(v128_load(qi), im));
        }
    }
    if n % 2 == 1 {
        let k = n - 1;
        let (zr, zi, wr, wi) = (z.0[k], z.1[k], w.0[k], w.1[k]);
        q.0[k] -= zr * wr - zi * wi;
        q.1[k] -= zr * wi + zi * wr;
    }
}

/// `(−1, 1)`.
fn signs() -> v128 {
    core::arch::wasm32::f64x2(-1.0, 1.0)
}

/// The rotation `(x, y) ← (c x − s y, s x + c y)` of each row of two equally long columns.
pub fn rotate(x: &mut [f64], y: &mut [f64], c: f64, s: f64) {
    assert_eq!(x.len(), y.len(), "two columns of one matrix");
    let pairs = x.len() / 2;
    let (cv, sv) = (f64x2_splat(c), f64x2_splat(s));
    for p in 0..pairs {
        // SAFETY: rows 2p and 2p + 1 exist in both (p < len / 2); unaligned loads and stores.
        unsafe {
            let (px, py) = (x.as_mut_ptr().add(2 * p), y.as_mut_ptr().add(2 * p));
            let (a, b) = (v128_load(px.cast::<v128>()), v128_load(py.cast::<v128>()));
            v128_store(
                px.cast::<v128>(),
                f64x2_sub(f64x2_mul(cv, a), f64x2_mul(sv, b)),
            );
            v128_store(
                py.cast::<v128>(),
                f64x2_add(f64x2_mul(sv, a), f64x2_mul(cv, b)),
            );
        }
    }
    if x.len() % 2 == 1 {
        let last = x.len() - 1;
        let (a, b) = (x[last], y[last]);
        x[last] = c * a - s * b;
        y[last] = s * a + c * b;
    }
}

/// `1/z` for `z = ω_i² − ω² + iωc` at each ω of `w`, into `re` and `im`, and whether every
/// `|Re z|` exceeded `tolerance · max(ω_i², ω²)` with `|Re z|` and `|Im z|` in (1e-150, 1e150)
/// (see `harmonic::reciprocals`, which this computes two frequencies at a time, to the bit).
pub fn reciprocals(
    w: &[f64],
    wi2: f64,
    c: f64,
    tolerance: f64,
    re: &mut [f64],
    im: &mut [f64],
) -> bool {
    // As the scalar loop zips them: the buffers may be longer than the block's frequencies.
    let (re, im) = (&mut re[..w.len()], &mut im[..w.len()]);
    let pairs = w.len() / 2;
    let (wi2v, cv, tol) = (f64x2_splat(wi2), f64x2_splat(c), f64x2_splat(tolerance));
    let (tiny, huge, one) = (f64x2_splat(1e-150), f64x2_splat(1e150), f64x2_splat(1.0));
    let mut fast = f64x2_lt(tiny, huge); // all ones
    for p in 0..pairs {
        // SAFETY: frequencies 2p and 2p + 1 exist in all three (p < len / 2); unaligned.
        unsafe {
            let wv = v128_load(w.as_ptr().add(2 * p).cast::<v128>());
            let w2 = f64x2_mul(wv, wv);
            let (a, b) = (f64x2_sub(wi2v, w2), f64x2_mul(wv, cv));
            let size = f64x2_abs(a);
            let far = f64x2_gt(size, f64x2_mul(tol, f64x2_max(wi2v, w2)));
            let ranged = v128_and(
                v128_and(f64x2_gt(size, tiny), f64x2_lt(size, huge)),
                f64x2_lt(f64x2_abs(b), huge),
            );
            fast = v128_and(fast, v128_and(far, ranged));
            let inv = f64x2_div(one, f64x2_add(f64x2_mul(a, a), f64x2_mul(b, b)));
            v128_store(re.as_mut_ptr().add(2 * p).cast::<v128>(), f64x2_mul(a, inv));
            let minus = f64x2_neg(f64x2_mul(b, inv));
            v128_store(im.as_mut_ptr().add(2 * p).cast::<v128>(), minus);
        }
    }
    let mut fast = i64x2_all_true(fast);
    if w.len() % 2 == 1 {
        let k = w.len() - 1;
        let w2 = w[k] * w[k];
        let (a, b) = (wi2 - w2, w[k] * c);
        let size = a.abs();
        fast &=
            (size > tolerance * wi2.max(w2)) & (size > 1e-150) & (size < 1e150) & (b.abs() < 1e150);
        let inv = 1.0 / (a * a + b * b);
        (re[k], im[k]) = (a * inv, -b * inv);
    }
    fast
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;
    use wasm_bindgen_test::wasm_bindgen_test;

    #[wasm_bindgen_test]
    fn reciprocals_equal_the_scalar_formula_to_the_bit() {
        let tolerance = 1e-6;
        for (wi2, c) in [(400.0f64, 0.3), (1e-6, 1e-9), (1e24, 1e3), (0.0, 0.0)] {
            for n in [0, 1, 2, 5, 64] {
                // Frequencies around the pole, one of them on it.
                let w: Vec<f64> = (0..n)
                    .map(|i| wi2.sqrt() * (0.5 + i as f64 / 32.0))
                    .collect();
                let (mut re, mut im) = (vec![0.0; n], vec![0.0; n]);
                let fast = reciprocals(&w, wi2, c, tolerance, &mut re, &mut im);
                let mut want_fast = true;
                for k in 0..n {
                    let w2 = w[k] * w[k];
                    let (a, b) = (wi2 - w2, w[k] * c);
                    let size = a.abs();
                    want_fast &= size > tolerance * wi2.max(w2)
                        && size > 1e-150
                        && size < 1e150
                        && b.abs() < 1e150;
                    let inv = 1.0 / (a * a + b * b);
                    // Bit for bit; on the pole itself (0/0, not "fast": the caller redoes it)
                    // a NaN either way, whose sign the two routes may differ in.
                    let same =
                        |x: f64, y: f64| x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan());
                    assert!(same(re[k], a * inv), "{} vs {}", re[k], a * inv);
                    assert!(same(im[k], -b * inv), "{} vs {}", im[k], -b * inv);
                }
                assert_eq!(fast, want_fast, "{wi2} {c} {n}");
            }
        }
    }

    #[wasm_bindgen_test]
    fn modal_coordinates_equal_the_complex_product_to_the_bit() {
        let (p0, p2) = (C64::new(3.0, -1e-3), C64::new(-2e-4, 5e-2));
        for n in [0, 1, 2, 7, 64] {
            let w: Vec<f64> = (0..n).map(|i| 0.3 + i as f64 * 1.7).collect();
            let zr: Vec<f64> = (0..n).map(|i| (i as f64).sin() * 1e-5).collect();
            let zi: Vec<f64> = (0..n).map(|i| (i as f64).cos() * 1e3).collect();
            let (mut qr, mut qi) = (vec![0.0; n], vec![0.0; n]);
            modal(&w, p0, p2, (&zr, &zi), (&mut qr, &mut qi));
            let (mut ir, mut ii) = (zr.clone(), zi.clone());
            modal_in_place(&w, p0, p2, &mut ir, &mut ii);
            for k in 0..n {
                let want = (p0 + p2 * (w[k] * w[k])) * C64::new(zr[k], zi[k]);
                assert_eq!(
                    (qr[k].to_bits(), qi[k].to_bits()),
                    (want.re.to_bits(), want.im.to_bits())
                );
                assert_eq!(
                    (ir[k].to_bits(), ii[k].to_bits()),
                    (want.re.to_bits(), want.im.to_bits())
                );
            }
        }
    }

    #[wasm_bindgen_test]
    fn rotation_equals_its_formula() {
        for n in [0, 1, 2, 7, 90] {
            let x0: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin() * 1e3).collect();
            let y0: Vec<f64> = (0..n).map(|i| (i as f64 * 1.3).cos() * 1e-3).collect();
            let (c, s) = (0.6, -0.8);
            let (mut x, mut y) = (x0.clone(), y0.clone());
            rotate(&mut x, &mut y, c, s);
            for i in 0..n {
                assert_eq!(x[i], c * x0[i] - s * y0[i]);
                assert_eq!(y[i], s * x0[i] + c * y0[i]);
            }
        }
    }

    #[wasm_bindgen_test]
    fn equals_nalgebra_for_every_shape_and_scale() {
        let mut rng = crate::test_rng::Xorshift::new(11);
        let mut next = move || rng.unit() - 0.5;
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

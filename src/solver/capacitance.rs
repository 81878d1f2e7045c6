//! The Woodbury correction's capacitance systems ([`super::harmonic`]): r × r complex systems,
//! one row per dashpot component, solved by Gaussian elimination with partial pivoting — `L`
//! of them at once, one per frequency of the sweep, each in its own lane.
//!
//! Entry (i, j) of every lane is stored together, real and imaginary parts apart, so the row
//! updates (all but r² of the r³/3 operations) run along memory over whole rows of lanes:
//! natively four lanes, which the compiler vectorises (with AVX where the processor has it);
//! in the page two, one WebAssembly SIMD register ([`super::simd`]). One frequency alone is one
//! lane. The pivot searches, the row swaps and the back substitution stay lane by lane.
//!
//! Every lane is solved bit for bit as it would be alone: the same pivots, and the same
//! operations in the same order, as the complex arithmetic of [`C64`] does them.

use crate::model::C64;

/// Lanes of the sweep's systems: natively four (two SSE2 registers or one AVX register), in
/// the page two (one `f64x2`).
#[cfg(not(target_arch = "wasm32"))]
pub(super) const LANES: usize = 4;
#[cfg(target_arch = "wasm32")]
pub(super) const LANES: usize = 2;

/// `L` systems `m x = b` of order r, and the size of each of their rows' terms.
pub(super) struct Systems<const L: usize> {
    r: usize,
    /// Entry (i, j) of lane l at `(i r + j) L + l`.
    re: Vec<f64>,
    im: Vec<f64>,
    /// The right-hand sides, the solutions after [`Systems::solve`]: entry i of lane l at
    /// `i L + l`.
    b_re: Vec<f64>,
    b_im: Vec<f64>,
    /// The size of the terms each row was summed from, laid out as `b`.
    size: Vec<f64>,
}

impl<const L: usize> Systems<L> {
    pub fn new(r: usize) -> Systems<L> {
        Systems {
            r,
            re: vec![0.0; r * r * L],
            im: vec![0.0; r * r * L],
            b_re: vec![0.0; r * L],
            b_im: vec![0.0; r * L],
            size: vec![1.0; r * L],
        }
    }

    pub fn set(&mut self, lane: usize, i: usize, j: usize, z: C64) {
        let at = (i * self.r + j) * L + lane;
        (self.re[at], self.im[at]) = (z.re, z.im);
    }

    pub fn get(&self, lane: usize, i: usize, j: usize) -> C64 {
        let at = (i * self.r + j) * L + lane;
        C64::new(self.re[at], self.im[at])
    }

    pub fn set_rhs(&mut self, lane: usize, i: usize, z: C64) {
        (self.b_re[i * L + lane], self.b_im[i * L + lane]) = (z.re, z.im);
    }

    /// Entry i of lane `lane`'s solution (after a successful [`Systems::solve`]).
    pub fn solution(&self, lane: usize, i: usize) -> C64 {
        C64::new(self.b_re[i * L + lane], self.b_im[i * L + lane])
    }

    pub fn size_mut(&mut self, lane: usize, i: usize) -> &mut f64 {
        &mut self.size[i * L + lane]
    }

    /// Solves the lanes marked in `active`, each row i first divided by its size (the rows of
    /// dashpots of 1e-3 and 1e12 N·s/m differ by as much, and a row that cancels to nothing
    /// must not be scaled back up). A lane comes back `false` when it was not active or is
    /// singular: a row size not positive and finite, or a pivot at most 1e-14 of its scaled
    /// row. Lanes do not mix: whatever an inactive or singular lane holds, the others' results
    /// are the same.
    pub fn solve(&mut self, active: [bool; L]) -> [bool; L] {
        #[cfg(target_arch = "x86_64")]
        if L == 4 && std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: AVX was just detected.
            return unsafe { self.solve_with_avx(active) };
        }
        self.eliminate(active, sub_scaled)
    }

    /// [`Systems::eliminate`] with AVX: four lanes' row updates per instruction.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    fn solve_with_avx(&mut self, active: [bool; L]) -> [bool; L] {
        self.eliminate(active, |row, pivot, (f_re, f_im)| {
            let four = |f: &[f64; L]| -> [f64; 4] { f[..].try_into().expect("four lanes") };
            sub_scaled_avx(row, pivot, (four(f_re), four(f_im)));
        })
    }

    /// The elimination, with `kernel` for the row updates.
    #[inline(always)]
    fn eliminate(
        &mut self,
        mut ok: [bool; L],
        kernel: impl Fn((&mut [f64], &mut [f64]), (&[f64], &[f64]), (&[f64; L], &[f64; L])),
    ) -> [bool; L] {
        let r = self.r;
        let Systems {
            re,
            im,
            b_re,
            b_im,
            size,
            ..
        } = self;
        for i in 0..r {
            for l in 0..L {
                if !ok[l] {
                    continue;
                }
                let s = size[i * L + l];
                if !(s > 0.0 && s.is_finite()) {
                    ok[l] = false;
                    continue;
                }
                let inv = 1.0 / s;
                for j in 0..r {
                    re[(i * r + j) * L + l] *= inv;
                    im[(i * r + j) * L + l] *= inv;
                }
                b_re[i * L + l] *= inv;
                b_im[i * L + l] *= inv;
            }
        }
        let at = |i: usize, j: usize, l: usize| (i * r + j) * L + l;
        let mut inv_pivot = [C64::new(0.0, 0.0); L];
        for k in 0..r {
            for l in 0..L {
                inv_pivot[l] = C64::new(0.0, 0.0);
                if !ok[l] {
                    continue;
                }
                // Pivots are compared by squared modulus (the rows are scaled to at most
                // about 1, so the squares neither overflow nor, above the singularity
                // threshold, underflow).
                let norm = |i: usize| {
                    re[at(i, k, l)] * re[at(i, k, l)] + im[at(i, k, l)] * im[at(i, k, l)]
                };
                let (mut p, mut best) = (k, norm(k));
                for i in k + 1..r {
                    let v = norm(i);
                    if v > best {
                        (p, best) = (i, v);
                    }
                }
                if best <= 1e-28 || best == 0.0 {
                    ok[l] = false;
                    continue;
                }
                if p != k {
                    // Columns before k are not read again.
                    for j in k..r {
                        re.swap(at(k, j, l), at(p, j, l));
                        im.swap(at(k, j, l), at(p, j, l));
                    }
                    b_re.swap(k * L + l, p * L + l);
                    b_im.swap(k * L + l, p * L + l);
                }
                inv_pivot[l] = C64::new(re[at(k, k, l)], im[at(k, k, l)]).inv();
            }
            if !ok.contains(&true) {
                return ok;
            }
            let (re_above, re_below) = re.split_at_mut((k + 1) * r * L);
            let (im_above, im_below) = im.split_at_mut((k + 1) * r * L);
            let pivot = (k * r + k + 1) * L..(k + 1) * r * L;
            let (pivot_re, pivot_im) = (&re_above[pivot.clone()], &im_above[pivot]);
            for i in k + 1..r {
                let row = (i - k - 1) * r * L;
                let (mut f_re, mut f_im) = ([0.0; L], [0.0; L]);
                for l in 0..L {
                    let e = row + k * L + l;
                    let f = C64::new(re_below[e], im_below[e]) * inv_pivot[l];
                    (f_re[l], f_im[l]) = (f.re, f.im);
                }
                if f_re.iter().chain(&f_im).all(|&x| x == 0.0) {
                    continue;
                }
                // Column k is left as it is: nothing reads it again.
                let rest = row + (k + 1) * L..row + r * L;
                kernel(
                    (&mut re_below[rest.clone()], &mut im_below[rest]),
                    (pivot_re, pivot_im),
                    (&f_re, &f_im),
                );
                for l in 0..L {
                    let f = C64::new(f_re[l], f_im[l]);
                    let bk = C64::new(b_re[k * L + l], b_im[k * L + l]);
                    let bi = C64::new(b_re[i * L + l], b_im[i * L + l]) - f * bk;
                    (b_re[i * L + l], b_im[i * L + l]) = (bi.re, bi.im);
                }
            }
        }
        for l in (0..L).filter(|&l| ok[l]) {
            for k in (0..r).rev() {
                let mut sum = C64::new(b_re[k * L + l], b_im[k * L + l]);
                for j in k + 1..r {
                    let m = C64::new(re[at(k, j, l)], im[at(k, j, l)]);
                    sum -= m * C64::new(b_re[j * L + l], b_im[j * L + l]);
                }
                let x = sum / C64::new(re[at(k, k, l)], im[at(k, k, l)]);
                (b_re[k * L + l], b_im[k * L + l]) = (x.re, x.im);
            }
        }
        ok
    }
}

/// `row −= f · pivot` over whole rows of lanes, `f` one factor per lane: entry by entry the
/// product of complex numbers as [`C64`] forms it, `(f.re u.re − f.im u.im, f.re u.im + f.im u.re)`.
fn sub_scaled<const L: usize>(
    row: (&mut [f64], &mut [f64]),
    pivot: (&[f64], &[f64]),
    f: (&[f64; L], &[f64; L]),
) {
    #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
    if L == 2 {
        super::simd::sub_scaled_lanes(row, pivot, (&f.0[..], &f.1[..]));
        return;
    }
    let (re, im) = row;
    let (f_re, f_im) = f;
    for (((x, y), u), v) in re
        .chunks_exact_mut(L)
        .zip(im.chunks_exact_mut(L))
        .zip(pivot.0.chunks_exact(L))
        .zip(pivot.1.chunks_exact(L))
    {
        for l in 0..L {
            x[l] -= f_re[l] * u[l] - f_im[l] * v[l];
            y[l] -= f_re[l] * v[l] + f_im[l] * u[l];
        }
    }
}

/// [`sub_scaled`] for four lanes in AVX registers (without fused multiply-adds, so to the bit
/// the same).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn sub_scaled_avx(row: (&mut [f64], &mut [f64]), pivot: (&[f64], &[f64]), f: ([f64; 4], [f64; 4])) {
    use std::arch::x86_64::{
        _mm256_add_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_storeu_pd, _mm256_sub_pd,
    };
    let n = row.0.len();
    assert!(
        n.is_multiple_of(4) && row.1.len() == n && pivot.0.len() == n && pivot.1.len() == n,
        "rows of whole groups of four lanes"
    );
    // SAFETY: f.0 and f.1 are four f64 each, and for p < n / 4 entries 4p to 4p + 3 exist in
    // all four rows; unaligned loads and stores.
    unsafe {
        let (fr, fi) = (_mm256_loadu_pd(f.0.as_ptr()), _mm256_loadu_pd(f.1.as_ptr()));
        for p in (0..n).step_by(4) {
            let ur = _mm256_loadu_pd(pivot.0.as_ptr().add(p));
            let ui = _mm256_loadu_pd(pivot.1.as_ptr().add(p));
            let (xr, xi) = (row.0.as_mut_ptr().add(p), row.1.as_mut_ptr().add(p));
            let re = _mm256_sub_pd(_mm256_mul_pd(fr, ur), _mm256_mul_pd(fi, ui));
            let im = _mm256_add_pd(_mm256_mul_pd(fr, ui), _mm256_mul_pd(fi, ur));
            _mm256_storeu_pd(xr, _mm256_sub_pd(_mm256_loadu_pd(xr), re));
            _mm256_storeu_pd(xi, _mm256_sub_pd(_mm256_loadu_pd(xi), im));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    /// One system into lane `lane`, with each row's size the largest modulus in it.
    fn load<const L: usize>(s: &mut Systems<L>, lane: usize, m: &[C64], b: &[C64]) {
        let r = b.len();
        for i in 0..r {
            for j in 0..r {
                s.set(lane, i, j, m[i * r + j]);
            }
            s.set_rhs(lane, i, b[i]);
            *s.size_mut(lane, i) = m[i * r..(i + 1) * r]
                .iter()
                .fold(0.0f64, |a, c| a.max(c.norm()));
        }
    }

    /// A pseudo-random complex system of order r whose entries span `spread` decades, row by
    /// row, so that partial pivoting swaps rows.
    fn system(r: usize, seed: u64, spread: f64) -> (Vec<C64>, Vec<C64>) {
        let mut state = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let mut next = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let m = (0..r * r)
            .map(|k| {
                let scale = 10f64.powf(spread * ((k / r) as f64 / r as f64 - 0.5));
                C64::new(next(), next()) * scale
            })
            .collect();
        let b = (0..r).map(|_| C64::new(next(), next())).collect();
        (m, b)
    }

    #[test]
    fn solves_match_nalgebra() {
        for (r, spread) in [(1, 0.0), (2, 3.0), (5, 0.0), (10, 12.0), (34, 6.0)] {
            for seed in 0..4 {
                let (m, b) = system(r, seed, spread);
                let reference = DMatrix::from_row_slice(r, r, &m)
                    .lu()
                    .solve(&DVector::from_column_slice(&b))
                    .unwrap();
                let mut s = Systems::<1>::new(r);
                load(&mut s, 0, &m, &b);
                assert_eq!(s.solve([true]), [true]);
                // Residual against the scaled rows: |m x − b|_i ≤ c r ε (|m_i| |x| + |b_i|).
                let x: Vec<C64> = (0..r).map(|i| s.solution(0, i)).collect();
                let size = x.iter().fold(0.0f64, |a, c| a.max(c.norm()));
                for i in 0..r {
                    let row = &m[i * r..(i + 1) * r];
                    let mx: C64 = row.iter().zip(&x).map(|(a, b)| a * b).sum();
                    let scale =
                        row.iter().fold(0.0f64, |a, c| a.max(c.norm())) * size + b[i].norm();
                    assert!(
                        (mx - b[i]).norm() <= 200.0 * r as f64 * f64::EPSILON * scale,
                        "r = {r}, seed {seed}, row {i}: residual {}",
                        (mx - b[i]).norm() / scale
                    );
                }
                if spread == 0.0 {
                    for (a, e) in x.iter().zip(reference.iter()) {
                        assert!((a - e).norm() <= 1e-10 * e.norm().max(1.0), "{a} vs {e}");
                    }
                }
            }
        }
    }

    /// Each lane of a batch is solved bit for bit as the same system alone, whatever the
    /// other lanes hold: singular, inactive, not finite.
    #[test]
    fn lanes_are_independent_and_exact() {
        for r in [1, 3, 10, 34] {
            let (m0, b0) = system(r, 11, 4.0);
            let (m2, b2) = system(r, 12, 9.0);
            let mut singular = m0.clone();
            for j in 0..r {
                singular[(r - 1) * r + j] = singular[j] * 2.0;
            }
            let mut nan = m0.clone();
            nan[r * r / 2] = C64::new(f64::NAN, f64::INFINITY);
            let mut batch = Systems::<4>::new(r);
            load(&mut batch, 0, &m0, &b0);
            load(&mut batch, 1, &singular, &b0);
            load(&mut batch, 2, &m2, &b2);
            load(&mut batch, 3, &nan, &b0);
            let ok = batch.solve([true, true, true, true]);
            assert_eq!((ok[0], ok[1], ok[2]), (true, r == 1, true), "r = {r}");
            let mut inactive = Systems::<4>::new(r);
            load(&mut inactive, 2, &m2, &b2);
            assert_eq!(
                inactive.solve([false, false, true, false]),
                [false, false, true, false]
            );
            assert_eq!(
                inactive.solution(2, 0).re.to_bits(),
                batch.solution(2, 0).re.to_bits()
            );
            for (lane, (m, b)) in [(0, (&m0, &b0)), (2, (&m2, &b2))] {
                let mut alone = Systems::<1>::new(r);
                load(&mut alone, 0, m, b);
                assert_eq!(alone.solve([true]), [true]);
                for i in 0..r {
                    let (x, y) = (batch.solution(lane, i), alone.solution(0, i));
                    assert_eq!(
                        (x.re.to_bits(), x.im.to_bits()),
                        (y.re.to_bits(), y.im.to_bits()),
                        "r = {r}, lane {lane}, entry {i}"
                    );
                }
            }
        }
    }

    #[test]
    fn singular_and_graded_systems() {
        let real = |v: &[f64]| v.iter().map(|&x| C64::new(x, 0.0)).collect::<Vec<_>>();
        let mut s = Systems::<1>::new(2);
        load(&mut s, 0, &real(&[1.0, 2.0, 2.0, 4.0]), &real(&[1.0, 1.0]));
        assert_eq!(s.solve([true]), [false]);
        // Rows of very different sizes are not singular.
        let mut s = Systems::<1>::new(2);
        load(
            &mut s,
            0,
            &real(&[1e12, 2e12, 1e-3, -1e-3]),
            &real(&[3e12, 0.0]),
        );
        assert_eq!(s.solve([true]), [true]);
        assert!((s.solution(0, 0) - 1.0).norm() < 1e-12);
        assert!((s.solution(0, 1) - 1.0).norm() < 1e-12);
        // A row of zeros (size 0) and a row size that is not finite are singular.
        let mut s = Systems::<1>::new(2);
        load(&mut s, 0, &real(&[0.0, 0.0, 1.0, 1.0]), &real(&[0.0, 1.0]));
        assert_eq!(s.solve([true]), [false]);
        let mut s = Systems::<1>::new(1);
        load(&mut s, 0, &real(&[1.0]), &real(&[1.0]));
        *s.size_mut(0, 0) = f64::INFINITY;
        assert_eq!(s.solve([true]), [false]);
    }
}

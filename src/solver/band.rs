//! The symmetric eigenproblem `A v = λ v` of a banded matrix, for models whose DOFs couple only
//! near neighbours: a chain of bodies numbered along it (the generated 100-body chain's
//! `M^{-1/2} K M^{-1/2}` is 300 × 300 with half-bandwidth 5, its 500-body one 1500 × 1500).
//!
//! A dense solver's cost is its reduction to tridiagonal form and the transformation of the
//! tridiagonal's eigenvectors back, both of order n³. Here, in order n² b²:
//! 1. the band is reduced to tridiagonal form by Givens rotations, one diagonal at a time, each
//!    rotation's bulge chased down the band (Rutishauser's and Schwarz's method, as LAPACK's
//!    `dsbtrd`), without accumulating the rotations;
//! 2. the tridiagonal's eigenvalues come from the implicit QL iteration
//!    ([`super::symeig::tridiagonal_eigenvalues`]);
//! 3. each eigenvector from inverse iteration on the band itself, `(A − σ I) y = x`, through a
//!    banded LU with partial pivoting (order n b² per vector), one iteration more once the
//!    residual is small, each vector kept orthogonal by Gram–Schmidt to those of the
//!    eigenvalues less than [`CLUSTER`] ‖A‖ below its own (LAPACK's `dstein` keeps a whole run
//!    of such eigenvalues together, which in a dense spectrum grows with n).
//!
//! The eigenvalues have the dense solvers' accuracy (an error of order ε ‖A‖). A vector's error
//! along the eigenvector of an eigenvalue a gap g away is about its residual over g; inside the
//! window Gram–Schmidt takes it out, and outside it the residual check (at most 8 √n ε ‖A‖)
//! bounds it by 8 √n ε / [`CLUSTER`], 7e-11 at 1500 DOFs (typically it is of order ε ‖A‖ / g,
//! 1e-14 in the tests). A vector that does not converge, or a window too wide for Gram–Schmidt
//! to be cheap (many equal bodies that nothing couples, or many small eigenvalues far below
//! ‖A‖, found from the eigenvalues before any vector), gives `None`, and the caller takes a
//! dense solver. The band is scaled by a power of two to ‖A‖ ≈ 1 first, so any scale works.

use nalgebra::ComplexField;

/// Each eigenvector is made orthogonal explicitly to those of the eigenvalues less than this
/// times ‖A‖₁ below its own (LAPACK's `dstein` uses the same 10⁻³).
pub const CLUSTER: f64 = 1e-3;

/// The most vectors one is kept orthogonal to. Gram–Schmidt against w vectors costs order w n
/// per vector, so a wider window (many equal bodies that nothing couples, or many small
/// eigenvalues far below ‖A‖) is left to a dense solver, as found from the eigenvalues before
/// any vector is computed.
const MAX_WINDOW: usize = 64;

/// Inverse iterations per vector at most; from a random start one or two reach the residual
/// bound, and one more follows.
const MAX_ITERATIONS: usize = 8;

/// The half-bandwidth of the symmetric `n × n` column-major `a` (its lower triangle read): the
/// largest `i − j` with `a[i, j] ≠ 0`.
pub fn half_bandwidth(a: &[f64], n: usize) -> usize {
    let mut b = 0;
    for (j, column) in a.chunks_exact(n.max(1)).enumerate().take(n) {
        if let Some(t) = column[j..].iter().rposition(|&x| x != 0.0) {
            b = b.max(t);
        }
    }
    b
}

/// Whether the banded route is the faster for an `n × n` matrix of half-bandwidth `b`. Its work
/// grows as n² b², a dense solver's as n³, so the crossover is at n proportional to b². On the
/// generated chains (b = 5) it is at about 600 DOFs (200 bodies), natively against faer
/// (`cargo run --release --example band`) and in the page against its own dense solver (the
/// worker's analysis of the 200-body chain takes the same time either way, the 500-body
/// chain's 1.2 s instead of 3.2).
pub fn pays(n: usize, b: usize) -> bool {
    n >= 96 && n >= 24 * b * b
}

/// The eigenvalues of the symmetric `n × n` column-major `a` of half-bandwidth `b` (its lower
/// triangle read), ascending, and an orthonormal eigenvector for each (the columns of the
/// second, column-major); `None` if an entry is not finite or the iterations do not settle
/// (then a dense solver is the one to use).
pub fn symmetric_eigen(a: &[f64], n: usize, b: usize) -> Option<(Vec<f64>, Vec<f64>)> {
    assert_eq!(a.len(), n * n, "an n × n matrix");
    if a.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let b = b.min(n.saturating_sub(1));
    let mut band = Band::from_dense(a, n, b);
    let norm = band.norm();
    if b == 0 || norm == 0.0 {
        // A diagonal (or zero): its entries in order, with the unit vectors.
        let diagonal: Vec<f64> = (0..n).map(|i| a[i * n + i]).collect();
        let order = crate::sort::ascending(&diagonal);
        let mut vectors = vec![0.0; n * n];
        for (k, &i) in order.iter().enumerate() {
            vectors[k * n + i] = 1.0;
        }
        return Some((order.iter().map(|&i| diagonal[i]).collect(), vectors));
    }
    // Scaled by a power of two to ‖A‖₁ ≈ 1, exactly (the rounding is the unscaled matrix's), so
    // that the inverse iteration's sizes, about 1 / (ε ‖A‖), stay in range at any scale.
    let scale = 2f64.powi((-norm.log2().round()).clamp(-1000.0, 1000.0) as i32);
    band.a.iter_mut().for_each(|x| *x *= scale);
    let norm = band.norm();
    let (d, e) = band.tridiagonal();
    let mut values = super::symeig::tridiagonal_eigenvalues(d, e)?;
    let vectors = band.inverse_iteration(&values, norm)?;
    values.iter_mut().for_each(|v| *v /= scale);
    Some((values, vectors))
}

/// The lower band of a symmetric matrix: entry `(i, j)`, `j ≤ i ≤ j + b`, at `a[j (b + 1) + i − j]`.
struct Band {
    n: usize,
    b: usize,
    a: Vec<f64>,
}

impl Band {
    fn from_dense(dense: &[f64], n: usize, b: usize) -> Band {
        let w = b + 1;
        let mut a = vec![0.0; n * w];
        for j in 0..n {
            let rows = (n - j).min(w);
            a[j * w..j * w + rows].copy_from_slice(&dense[j * n + j..j * n + j + rows]);
        }
        Band { n, b, a }
    }

    /// Entry `(i, j)`, `|i − j| ≤ b`.
    fn entry(&self, i: usize, j: usize) -> f64 {
        let (lo, hi) = if i < j { (i, j) } else { (j, i) };
        self.a[lo * (self.b + 1) + hi - lo]
    }

    /// ‖A‖₁, the largest column sum of magnitudes, which bounds every |λ|.
    fn norm(&self) -> f64 {
        let mut sums = vec![0.0f64; self.n];
        for (j, column) in self.a.chunks_exact(self.b + 1).enumerate() {
            for (t, v) in column.iter().enumerate().take(self.n - j) {
                sums[j] += v.abs();
                if t > 0 {
                    sums[j + t] += v.abs();
                }
            }
        }
        sums.iter().fold(0.0, |m, &s| m.max(s))
    }

    /// The tridiagonal form `Qᵀ A Q` (diagonal, and subdiagonal in `e[1..]` with `e[0] = 0`,
    /// the layout of [`super::symeig`]) by Givens rotations: for each bandwidth k from b down
    /// to 2, each column's entry on the k-th subdiagonal is rotated into the one above it, and
    /// the entry that rotation creates outside the band, k rows further down, is chased off its
    /// end the same way.
    fn tridiagonal(&self) -> (Vec<f64>, Vec<f64>) {
        let (n, b) = (self.n, self.b);
        // Room for the bulge, one diagonal beyond the band.
        let w = b + 2;
        let mut s = vec![0.0; n * w];
        for j in 0..n {
            let rows = (n - j).min(b + 1);
            s[j * w..j * w + rows].copy_from_slice(&self.a[j * (b + 1)..j * (b + 1) + rows]);
        }
        let at = |i: usize, j: usize| {
            let (lo, hi) = if i < j { (i, j) } else { (j, i) };
            lo * w + hi - lo
        };
        for k in (2..=b).rev() {
            for j in 0..n - k {
                // Zero (q, col) against (q − 1, col) by a rotation of rows and columns q − 1, q.
                let (mut col, mut q) = (j, j + k);
                while q < n {
                    let p = q - 1;
                    let y = s[at(q, col)];
                    if y == 0.0 {
                        break;
                    }
                    let x = s[at(p, col)];
                    let r = super::symeig::hypot(x, y);
                    let (c, sn) = (x / r, y / r);
                    let hi = (q + k).min(n - 1);
                    for m in col..=hi {
                        if m == p || m == q {
                            continue;
                        }
                        let (ip, iq) = (at(p, m), at(q, m));
                        let (u, v) = (s[ip], s[iq]);
                        s[ip] = c * u + sn * v;
                        s[iq] = c * v - sn * u;
                    }
                    let (pp, qq, qp) = (at(p, p), at(q, q), at(q, p));
                    let (app, aqq, apq) = (s[pp], s[qq], s[qp]);
                    s[pp] = c * c * app + 2.0 * c * sn * apq + sn * sn * aqq;
                    s[qq] = sn * sn * app - 2.0 * c * sn * apq + c * c * aqq;
                    s[qp] = c * sn * (aqq - app) + (c * c - sn * sn) * apq;
                    s[at(q, col)] = 0.0;
                    // The rotation's bulge: (q + k, p), k + 1 below the diagonal.
                    col = p;
                    q += k;
                }
            }
        }
        let d = (0..n).map(|i| s[at(i, i)]).collect();
        let e = (0..n)
            .map(|i| if i == 0 { 0.0 } else { s[at(i, i - 1)] })
            .collect();
        (d, e)
    }

    /// `‖A x − λ x‖₂`, column by column of the lower band (and its mirror).
    fn residual(&self, x: &[f64], lambda: f64, r: &mut [f64]) -> f64 {
        let w = self.b + 1;
        for (r, x) in r.iter_mut().zip(x) {
            *r = -lambda * x;
        }
        for (j, column) in self.a.chunks_exact(w).enumerate() {
            let rows = (self.n - j).min(w);
            let (column, xj) = (&column[..rows], x[j]);
            let mut sum = column[0] * xj;
            for ((r, a), x) in r[j + 1..j + rows]
                .iter_mut()
                .zip(&column[1..])
                .zip(&x[j + 1..])
            {
                *r += a * xj;
                sum += a * x;
            }
            r[j] += sum;
        }
        r.iter().map(|v| v * v).sum::<f64>().sqrt()
    }

    /// An eigenvector for each of `values` (ascending), by inverse iteration: the columns of the
    /// result, column-major. `None` if a vector does not reach its residual bound or a window
    /// exceeds [`MAX_WINDOW`].
    fn inverse_iteration(&self, values: &[f64], norm: f64) -> Option<Vec<f64>> {
        let n = self.n;
        let mut vectors = vec![0.0; n * n];
        let mut lu = BandLu::<f64>::new(n, self.b);
        // The iteration stops once its residual estimate is below `tol`; a vector is accepted
        // at a residual below `accept` (a dense solver's is a few ε ‖A‖).
        let tol = 4.0 * (n as f64).sqrt() * f64::EPSILON * norm;
        let accept = 8.0 * (n as f64).sqrt() * f64::EPSILON * norm;
        // Each vector's window: the eigenvalues within CLUSTER ‖A‖ below its own (a window,
        // not the whole run of close eigenvalues that `dstein` takes: in a dense spectrum that
        // run grows with n, and a vector's error along the eigenvector of an eigenvalue a gap
        // g away is only about ε ‖A‖ / g).
        let mut starts = Vec::with_capacity(n);
        let mut start = 0;
        for (j, &lambda) in values.iter().enumerate() {
            while lambda - values[start] > CLUSTER * norm {
                start += 1;
            }
            if j - start >= MAX_WINDOW {
                return None;
            }
            starts.push(start);
        }
        let mut shift = 0.0;
        let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
        let mut x = vec![0.0; n];
        let mut scratch = vec![0.0; n];
        for (j, (&lambda, &start)) in values.iter().zip(&starts).enumerate() {
            shift = if start == j {
                lambda
            } else {
                // Equal shifts would give the same factors: keep them apart (as `dstein`).
                lambda.max(shift + 10.0 * f64::EPSILON * lambda.abs())
            };
            lu.load(|i, j| self.entry(i, j) - if i == j { shift } else { 0.0 });
            lu.factor(f64::EPSILON * norm);
            for v in x.iter_mut() {
                // xorshift64*, entries in [−1, 1).
                seed ^= seed >> 12;
                seed ^= seed << 25;
                seed ^= seed >> 27;
                let r = seed.wrapping_mul(0x2545_f491_4f6c_dd1d);
                *v = (r >> 11) as f64 / (1u64 << 52) as f64 - 1.0;
            }
            let (before, rest) = vectors.split_at_mut(j * n);
            let window = &before[start * n..];
            let mut settled = 0;
            for _ in 0..MAX_ITERATIONS {
                lu.solve(&mut x);
                for _ in 0..2 {
                    for v in window.chunks_exact(n) {
                        let dot: f64 = v.iter().zip(&x).map(|(a, b)| a * b).sum();
                        for (x, v) in x.iter_mut().zip(v) {
                            *x -= dot * v;
                        }
                    }
                }
                let size = x.iter().map(|v| v * v).sum::<f64>().sqrt();
                if !(size.is_finite() && size > 0.0) {
                    return None;
                }
                for v in x.iter_mut() {
                    *v /= size;
                }
                // (A − σ I) x = x_before / size: the residual about σ is about 1 / size, and
                // about λ at most that and |σ − λ| more. One more iteration after it is small
                // takes out what remains of the neighbouring eigenvalues' vectors (about
                // ε ‖A‖ over their gap after the first).
                if 1.0 / size <= tol + (shift - lambda).abs() {
                    settled += 1;
                    if settled == 2 {
                        break;
                    }
                }
            }
            if self.residual(&x, lambda, &mut scratch) > accept {
                return None;
            }
            rest[..n].copy_from_slice(&x);
        }
        Some(vectors)
    }
}

/// The LU factors, with partial pivoting, of an `n × n` matrix of half-bandwidth b: real, for
/// the inverse iteration's `A − σ I`, or complex, for the harmonic sweep's `K − ω²M + iωC`
/// ([`super::harmonic`]). Row i's entries at columns `i − b ..= i + 2b` (the pivoting widens
/// the upper band to 2b) at `u[i (3b + 1) + j + b − i]`, the multipliers in place of the
/// entries they eliminated (LINPACK's order: each step's row exchange applied before its
/// elimination, also when solving). The pivot is the entry of largest `|re| + |im|` (LAPACK's
/// `cabs1`).
pub(crate) struct BandLu<T> {
    n: usize,
    b: usize,
    u: Vec<T>,
    pivot: Vec<usize>,
}

impl<T: ComplexField<RealField = f64> + Copy> BandLu<T> {
    pub(crate) fn new(n: usize, b: usize) -> BandLu<T> {
        BandLu {
            n,
            b,
            u: vec![T::zero(); n * (3 * b + 1)],
            pivot: vec![0; n],
        }
    }

    /// Sets the matrix to `entry(i, j)` on the band, `|i − j| ≤ b`.
    pub(crate) fn load(&mut self, mut entry: impl FnMut(usize, usize) -> T) {
        let (n, b) = (self.n, self.b);
        self.load_rows(|i, row| {
            for (t, v) in row.iter_mut().enumerate() {
                let j = (i + t).wrapping_sub(b);
                if j < n {
                    *v = entry(i, j);
                }
            }
        });
    }

    /// Sets the matrix row by row: `row(i, r)` writes `r[t]`, the entry of column `i + t − b`
    /// for `t ≤ 2b` (the others, outside the matrix, are left zero).
    pub(crate) fn load_rows(&mut self, mut row: impl FnMut(usize, &mut [T])) {
        let (n, b) = (self.n, self.b);
        let w = 3 * b + 1;
        for (i, u) in self.u.chunks_exact_mut(w).enumerate() {
            u.fill(T::zero());
            row(i, &mut u[..2 * b + 1]);
            // Entries past either end of the matrix stay zero whatever was written.
            u[..b.saturating_sub(i)].fill(T::zero());
            let last = (n - 1 - i).min(b);
            u[b + last + 1..].fill(T::zero());
        }
    }

    /// Factors the loaded matrix in place, each pivot raised to at least `tiny` in size (with
    /// its sign or phase kept: an exact eigenvalue as the inverse iteration's shift makes one
    /// of them vanish, and it needs them small, not zero). `false` if a pivot is exactly zero
    /// (only possible with `tiny = 0`: the matrix is singular to working precision).
    pub(crate) fn factor(&mut self, tiny: f64) -> bool {
        let (n, b) = (self.n, self.b);
        let w = 3 * b + 1;
        for k in 0..n {
            let last = (k + b).min(n - 1);
            let span = (k + 2 * b).min(n - 1) - k;
            // Row i's entry in column k sits at offset k + b − i.
            let mut p = k;
            let mut big = self.u[k * w + b].norm1();
            for i in k + 1..=last {
                let v = self.u[i * w + k + b - i].norm1();
                if v > big {
                    (p, big) = (i, v);
                }
            }
            self.pivot[k] = p;
            if p != k {
                // Columns k ..= k + span of rows k and p.
                let (upper, lower) = self.u.split_at_mut(p * w);
                let row_k = &mut upper[k * w + b..k * w + b + span + 1];
                let from = k + b - p;
                row_k.swap_with_slice(&mut lower[from..from + span + 1]);
            }
            let kk = k * w + b;
            if big < tiny {
                self.u[kk] = if big == 0.0 {
                    T::from_real(tiny)
                } else {
                    self.u[kk] * T::from_real(tiny / big)
                };
            } else if big == 0.0 {
                return false;
            }
            let inverse = T::one() / self.u[kk];
            let (upper, lower) = self.u.split_at_mut((k + 1) * w);
            let row_k = &upper[kk + 1..kk + 1 + span];
            // Row k + 1 + t holds column k at offset b − 1 − t.
            for (t, row_i) in lower.chunks_exact_mut(w).take(last - k).enumerate() {
                let at = b - 1 - t;
                let (l, rest) = row_i[at..=at + span].split_first_mut().unwrap();
                if *l == T::zero() {
                    continue;
                }
                *l *= inverse;
                let l = *l;
                for (x, &y) in rest.iter_mut().zip(row_k) {
                    *x -= l * y;
                }
            }
        }
        true
    }

    /// Solves `A y = x` in place with the factors.
    pub(crate) fn solve(&self, x: &mut [T]) {
        let (n, b) = (self.n, self.b);
        let w = 3 * b + 1;
        for k in 0..n {
            x.swap(k, self.pivot[k]);
            if b == 0 {
                continue;
            }
            let xk = x[k];
            // Step k's multipliers: rows k + 1 + t at offset b − 1 − t, w − 1 apart.
            let multipliers = self.u[k * w + b..].iter().step_by(w - 1).skip(1);
            for (x, &l) in x[k + 1..(k + b + 1).min(n)].iter_mut().zip(multipliers) {
                *x -= l * xk;
            }
        }
        for k in (0..n).rev() {
            let span = (k + 2 * b).min(n - 1) - k;
            let row = &self.u[k * w + b..k * w + b + span + 1];
            let mut sum = T::zero();
            for (&u, &x) in row[1..].iter().zip(&x[k + 1..]) {
                sum += u * x;
            }
            x[k] = (x[k] - sum) / row[0];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    /// `max |VᵀV − I|` and `max ‖A v − λ v‖ / ‖A‖₁` over the columns.
    fn quality(a: &[f64], n: usize, values: &[f64], vectors: &[f64]) -> (f64, f64) {
        let norm = (0..n)
            .map(|j| a[j * n..(j + 1) * n].iter().map(|x| x.abs()).sum::<f64>())
            .fold(0.0, f64::max);
        let mut orthogonality = 0.0f64;
        let mut residual = 0.0f64;
        for p in 0..n {
            let vp = &vectors[p * n..(p + 1) * n];
            for q in 0..=p {
                let vq = &vectors[q * n..(q + 1) * n];
                let dot: f64 = vp.iter().zip(vq).map(|(x, y)| x * y).sum();
                orthogonality = orthogonality.max((dot - if p == q { 1.0 } else { 0.0 }).abs());
            }
            let r: f64 = (0..n)
                .map(|i| {
                    let av: f64 = (0..n).map(|j| a[j * n + i] * vp[j]).sum();
                    (av - values[p] * vp[i]).powi(2)
                })
                .sum::<f64>()
                .sqrt();
            residual = residual.max(r / norm);
        }
        (orthogonality, residual)
    }

    /// `T²` for `T = tridiag(−1, 2, −1)`: half-bandwidth 2, eigenvalues `(2 − 2 cos θ_k)²` with
    /// `θ_k = kπ / (n + 1)` and eigenvectors `sin(i θ_k)`; its lowest eigenvalues crowd
    /// together (`θ⁴`), so the clusters of the inverse iteration are exercised.
    #[wasm_bindgen_test(unsupported = test)]
    fn squared_spring_chain_matches_its_closed_form() {
        let n = 200;
        let mut a = vec![0.0; n * n];
        for j in 0..n {
            for i in 0..n {
                let t = |r: usize, c: usize| match r.abs_diff(c) {
                    0 => 2.0,
                    1 => -1.0,
                    _ => 0.0,
                };
                a[j * n + i] = (0..n).map(|m| t(i, m) * t(m, j)).sum();
            }
        }
        assert_eq!(half_bandwidth(&a, n), 2);
        let (values, vectors) = symmetric_eigen(&a, n, 2).expect("the banded route");
        for (k, &value) in values.iter().enumerate() {
            let theta = (k + 1) as f64 * std::f64::consts::PI / (n + 1) as f64;
            let exact = (2.0 - 2.0 * theta.cos()).powi(2);
            assert!(
                (value - exact).abs() <= 1e-13 * 16.0,
                "λ{k}: {value} vs {exact}"
            );
        }
        let (orthogonality, residual) = quality(&a, n, &values, &vectors);
        assert!(orthogonality < 1e-13, "VᵀV − I: {orthogonality:e}");
        assert!(residual < 1e-14, "residual: {residual:e}");
        // The highest mode, well apart from its neighbours, is the sine (to its sign).
        let theta = n as f64 * std::f64::consts::PI / (n + 1) as f64;
        let sine: Vec<f64> = (1..=n).map(|i| (i as f64 * theta).sin()).collect();
        let size = sine.iter().map(|s| s * s).sum::<f64>().sqrt();
        let v = &vectors[(n - 1) * n..];
        let dot: f64 = v.iter().zip(&sine).map(|(v, s)| v * s / size).sum();
        assert!((dot.abs() - 1.0).abs() < 1e-12, "{dot}");
    }

    /// The complex banded LU (the harmonic sweep's) against nalgebra's dense LU: general
    /// complex band matrices (not symmetric), one with a zero diagonal (pivoting needed, b > 0) and
    /// one with entries of 1e-9, from 1 × 1 to 30 × 30 and b = 0 to 8 (b ≥ n too), the
    /// storage reloaded over the previous matrix; and an exactly singular one refused.
    #[wasm_bindgen_test(unsupported = test)]
    fn the_complex_banded_lu_solves_as_the_dense_one() {
        use crate::model::C64;
        let mut rng = crate::test_rng::Xorshift::new(0xb1d);
        for (n, b) in [(1, 0), (2, 1), (7, 3), (30, 5), (12, 8), (4, 8), (30, 0)] {
            let mut lu = BandLu::<C64>::new(n, b.min(n.saturating_sub(1)));
            for case in 0..3 {
                let mut a = nalgebra::DMatrix::from_element(n, n, C64::new(0.0, 0.0));
                for i in 0..n {
                    for j in i.saturating_sub(b)..(i + b + 1).min(n) {
                        let scale = if case == 2 { 1e-9 } else { 1.0 };
                        let diagonal = if case == 1 && i == j && b > 0 {
                            0.0
                        } else {
                            1.0
                        };
                        a[(i, j)] = C64::new(rng.unit() - 0.5, rng.unit() - 0.5) * scale * diagonal;
                    }
                }
                let x: Vec<C64> = (0..n)
                    .map(|_| C64::new(rng.unit(), rng.unit() - 0.5))
                    .collect();
                lu.load(|i, j| a[(i, j)]);
                assert!(lu.factor(0.0), "n {n}, b {b}, case {case}: a zero pivot");
                let mut y = x.clone();
                lu.solve(&mut y);
                let dense = a
                    .clone()
                    .lu()
                    .solve(&nalgebra::DVector::from_vec(x.clone()))
                    .unwrap();
                let size = dense.iter().map(|v| v.norm()).fold(0.0, f64::max);
                for (k, (y, d)) in y.iter().zip(dense.iter()).enumerate() {
                    assert!(
                        (y - d).norm() <= 1e-10 * size,
                        "n {n}, b {b}, case {case}, entry {k}: {y} vs {d}"
                    );
                }
            }
        }
        // A zero first column: singular, and the factorisation says so.
        let mut lu = BandLu::<C64>::new(3, 1);
        lu.load(|i, j| C64::new(if j == 0 { 0.0 } else { (1 + i + 2 * j) as f64 }, 0.0));
        assert!(!lu.factor(0.0));
    }

    /// A random symmetric band of half-bandwidth `b`, its diagonal spread over `decades`
    /// decades and the whole scaled by `scale` (M^{-1/2} K M^{-1/2} from a 1e-9 kg part to
    /// 1e12 N/m joints): the eigenvalues agree with the dense solver, the residuals are of
    /// order ε ‖A‖ and the vectors orthonormal. A spectrum graded over decades puts its many
    /// small eigenvalues in one cluster (less than 10⁻³ ‖A‖ apart) too large for Gram–Schmidt,
    /// and is left to the dense solver.
    #[wasm_bindgen_test(unsupported = test)]
    fn random_bands_across_scales_agree_with_the_dense_solver() {
        let mut rng = crate::test_rng::Xorshift::new(0x5eed);
        for (n, b, decades, scale, banded) in [
            (60, 1, 0.0, 1.0, true),
            (90, 3, 1.0, 1e-9, true),
            (150, 5, 0.5, 1e12, true),
            (120, 8, 1.0, 1e3, true),
            (200, 2, 1.0, 1e15, true),
            (300, 5, 0.3, 1e-3, true),
            (150, 5, 4.0, 1e12, true),
            (300, 5, 8.0, 1.0, false),
            (90, 3, 1.0, 1e-150, true),
            (90, 3, 1.0, 1e150, true),
        ] {
            let mut a = vec![0.0; n * n];
            for j in 0..n {
                let d = 10f64.powf(decades * rng.unit());
                a[j * n + j] = scale * d * (1.0 + rng.unit());
                for i in j + 1..(j + b + 1).min(n) {
                    let v = scale * (rng.unit() - 0.5) * d.min(1.0);
                    a[j * n + i] = v;
                    a[i * n + j] = v;
                }
            }
            let got = symmetric_eigen(&a, n, b);
            assert_eq!(got.is_some(), banded, "n {n}, b {b}, {decades} decades");
            let Some((values, vectors)) = got else {
                continue;
            };
            let (dense, _) = super::super::symeig::symmetric_eigen(&a, n).unwrap();
            let norm = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for (k, (x, y)) in values.iter().zip(&dense).enumerate() {
                assert!(
                    (x - y).abs() <= 1e-13 * norm,
                    "n {n}, b {b}: λ{k} {x} vs {y}"
                );
            }
            let (orthogonality, residual) = quality(&a, n, &values, &vectors);
            assert!(
                orthogonality < 1e-13,
                "n {n}, b {b}: VᵀV − I {orthogonality:e}"
            );
            assert!(residual < 1e-14, "n {n}, b {b}: residual {residual:e}");
        }
    }

    /// Equal bodies that nothing couples give one eigenvalue many times over: within
    /// [`MAX_WINDOW`] its vectors still come out orthonormal; beyond it the dense solver is
    /// asked for.
    #[wasm_bindgen_test(unsupported = test)]
    fn repeated_eigenvalues_give_an_orthonormal_basis_or_the_dense_route() {
        for (copies, banded) in [(20, true), (70, false)] {
            // Identical 3 × 3 blocks (half-bandwidth 2): each eigenvalue `copies` times.
            let n = 3 * copies;
            let block = [[4.0, -1.0, 0.5], [-1.0, 3.0, -1.0], [0.5, -1.0, 2.0]];
            let mut a = vec![0.0; n * n];
            for c in 0..copies {
                for (r, row) in block.iter().enumerate() {
                    for (s, &v) in row.iter().enumerate() {
                        a[(3 * c + s) * n + 3 * c + r] = v;
                    }
                }
            }
            let got = symmetric_eigen(&a, n, 2);
            assert_eq!(got.is_some(), banded, "{copies} copies");
            if let Some((values, vectors)) = got {
                let (orthogonality, residual) = quality(&a, n, &values, &vectors);
                assert!(orthogonality < 1e-13, "VᵀV − I {orthogonality:e}");
                assert!(residual < 1e-14, "residual {residual:e}");
            }
        }
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn bandwidth_and_the_choice_of_route() {
        let n = 5;
        let mut a = vec![0.0; n * n];
        assert_eq!(half_bandwidth(&a, n), 0);
        a[3] = 1.0; // (3, 0)
        assert_eq!(half_bandwidth(&a, n), 3);
        assert_eq!(half_bandwidth(&[], 0), 0);
        // The 500-body chain (1500 DOFs, half-bandwidth 5) takes it; a small or a wide one not.
        assert!(pays(1500, 5));
        assert!(!pays(30, 1));
        assert!(!pays(1500, 40));
    }

    /// Bodies that nothing couples, each on its own spring: a diagonal matrix (half-bandwidth
    /// 0), its eigenvalues the entries in order and its vectors the unit vectors.
    #[wasm_bindgen_test(unsupported = test)]
    fn a_diagonal_matrix() {
        let n = 100;
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            a[i * n + i] = ((i * 37) % n) as f64 + 1.0;
        }
        assert!(pays(n, 0));
        let (values, vectors) = symmetric_eigen(&a, n, 0).expect("the banded route");
        for (k, &v) in values.iter().enumerate() {
            assert_eq!(v, (k + 1) as f64);
            let i = (0..n).find(|&i| a[i * n + i] == v).unwrap();
            let column = &vectors[k * n..(k + 1) * n];
            let unit = |r: usize| if r == i { 1.0 } else { 0.0 };
            let off = column
                .iter()
                .enumerate()
                .fold(0.0f64, |m, (r, &x)| m.max((x.abs() - unit(r)).abs()));
            assert!(off < 1e-14, "{k}: {off:e}");
        }
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn a_zero_matrix_and_an_infinite_entry() {
        let (values, vectors) = symmetric_eigen(&[0.0; 4], 2, 1).unwrap();
        assert_eq!(values, [0.0, 0.0]);
        assert_eq!(vectors, [1.0, 0.0, 0.0, 1.0]);
        assert!(symmetric_eigen(&[1.0, f64::INFINITY, f64::INFINITY, 1.0], 2, 1).is_none());
    }
}

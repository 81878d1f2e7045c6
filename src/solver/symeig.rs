//! The symmetric eigenproblem `A v = λ v` on a flat column-major array, for the page: the
//! Householder reduction to tridiagonal form, then the implicit QL iteration with Wilkinson's
//! shift, accumulating every transformation into the eigenvectors (EISPACK's `tred2` and
//! `tql2`, after Bowdler, Martin, Reinsch and Wilkinson, Handbook for Automatic Computation
//! II, 1971).
//!
//! Natively the modes come from faer; the page does not link faer (its size), and nalgebra's
//! `SymmetricEigen`, written over generic matrix views, runs its rotations element by element
//! through those views in the page's size-optimised build. Here every inner loop runs along one
//! contiguous column, which is what the QL rotations and the reduction need: the 90 modes of
//! the 30-body chain take about half the time.
//!
//! A subdiagonal entry counts as zero when it is below the rounding of its two neighbours on
//! the diagonal, `|e_m| ≤ ε (|d_m| + |d_{m+1}|)` (the test of LAPACK's `dsteqr` and nalgebra),
//! not below ε times the largest entry: a light sensor on a stiff joint keeps its small
//! eigenvalues to their own relative precision.

/// The rotation `(x, y) ← (c x − s y, s x + c y)` of two columns (in the page with SIMD).
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
use super::simd::rotate;

#[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
fn rotate(x: &mut [f64], y: &mut [f64], c: f64, s: f64) {
    for (x, y) in x.iter_mut().zip(y.iter_mut()) {
        let t = *y;
        *y = s * *x + c * t;
        *x = c * *x - s * t;
    }
}

/// The reduction's column kernels (in the page with SIMD): `Σ x_k y_k`, and with it
/// `z_k += x_k a`; `y_k −= a x_k + b z_k`; `y_k −= a x_k`.
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
use super::simd::{dot, dot_and_axpy, sub_scaled_pair, sub_scaled_real};

#[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
fn dot(x: &[f64], y: &[f64]) -> f64 {
    x.iter().zip(y).map(|(a, b)| a * b).sum()
}

#[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
fn dot_and_axpy(x: &[f64], y: &[f64], z: &mut [f64], a: f64) -> f64 {
    let mut sum = 0.0;
    for ((&x, &y), z) in x.iter().zip(y).zip(z.iter_mut()) {
        sum += x * y;
        *z += x * a;
    }
    sum
}

#[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
fn sub_scaled_pair(y: &mut [f64], a: f64, x: &[f64], b: f64, z: &[f64]) {
    for ((y, &x), &z) in y.iter_mut().zip(x).zip(z) {
        *y -= a * x + b * z;
    }
}

#[cfg(not(all(target_arch = "wasm32", target_feature = "simd128")))]
fn sub_scaled_real(y: &mut [f64], a: f64, x: &[f64]) {
    for (y, &x) in y.iter_mut().zip(x) {
        *y -= a * x;
    }
}

/// At most this many QL iterations per eigenvalue (LAPACK allows 30); two or three suffice.
const MAX_ITERATIONS: usize = 30;

/// The eigenvalues of the symmetric `n × n` matrix `a` (column-major; only its lower triangle is
/// read), ascending, and an orthonormal eigenvector for each (the columns of the second,
/// column-major), or `None` if the iteration does not converge (or an entry is not finite).
pub fn symmetric_eigen(a: &[f64], n: usize) -> Option<(Vec<f64>, Vec<f64>)> {
    assert_eq!(a.len(), n * n, "an n × n matrix");
    if n == 0 {
        return Some((Vec::new(), Vec::new()));
    }
    if a.iter().any(|x| !x.is_finite()) {
        return None;
    }
    // v[c * n + r] is row r, column c; start from the lower triangle, mirrored.
    let mut v = vec![0.0; n * n];
    for c in 0..n {
        for r in c..n {
            let x = a[c * n + r];
            v[c * n + r] = x;
            v[r * n + c] = x;
        }
    }
    let mut d = vec![0.0; n];
    let mut e = vec![0.0; n];
    tridiagonalise(&mut v, &mut d, &mut e, n);
    ql(&mut v, &mut d, &mut e, n)?;
    // Ascending, each vector with its value.
    let order = crate::sort::ascending(&d);
    let values = order.iter().map(|&i| d[i]).collect();
    let mut vectors = vec![0.0; n * n];
    for (to, &from) in order.iter().enumerate() {
        vectors[to * n..(to + 1) * n].copy_from_slice(&v[from * n..(from + 1) * n]);
    }
    Some((values, vectors))
}

/// Householder reduction of the symmetric `v` to tridiagonal form: on return `d` holds the
/// diagonal, `e[1..]` the subdiagonal (`e[0] = 0`), and `v` the orthogonal transformation.
fn tridiagonalise(v: &mut [f64], d: &mut [f64], e: &mut [f64], n: usize) {
    let at = |r: usize, c: usize| c * n + r;
    for j in 0..n {
        d[j] = v[at(n - 1, j)];
    }
    for i in (1..n).rev() {
        // Scale the row, against overflow and underflow in the Householder vector's norm.
        let scale: f64 = d[..i].iter().map(|x| x.abs()).sum();
        let mut h = 0.0;
        if scale == 0.0 {
            e[i] = d[i - 1];
            for j in 0..i {
                d[j] = v[at(i - 1, j)];
                v[at(i, j)] = 0.0;
                v[at(j, i)] = 0.0;
            }
        } else {
            for x in &mut d[..i] {
                *x /= scale;
                h += *x * *x;
            }
            let mut f = d[i - 1];
            let mut g = h.sqrt();
            if f > 0.0 {
                g = -g;
            }
            e[i] = scale * g;
            h -= f * g;
            d[i - 1] = f - g;
            e[..i].fill(0.0);
            // The similarity transformation applied to the remaining columns.
            for j in 0..i {
                f = d[j];
                v[at(j, i)] = f;
                g = e[j] + v[at(j, j)] * f;
                let column = &v[at(j + 1, j)..at(i, j)];
                g += dot_and_axpy(column, &d[j + 1..i], &mut e[j + 1..i], f);
                e[j] = g;
            }
            f = 0.0;
            for j in 0..i {
                e[j] /= h;
                f += e[j] * d[j];
            }
            let hh = f / (h + h);
            for j in 0..i {
                e[j] -= hh * d[j];
            }
            for j in 0..i {
                let (f, g) = (d[j], e[j]);
                sub_scaled_pair(&mut v[at(j, j)..at(i, j)], f, &e[j..i], g, &d[j..i]);
                d[j] = v[at(i - 1, j)];
                v[at(i, j)] = 0.0;
            }
        }
        d[i] = h;
    }
    // Accumulate the transformations.
    for i in 0..n - 1 {
        v[at(n - 1, i)] = v[at(i, i)];
        v[at(i, i)] = 1.0;
        let h = d[i + 1];
        if h != 0.0 {
            let (left, right) = v.split_at_mut((i + 1) * n);
            let next = &right[..=i];
            for k in 0..=i {
                d[k] = next[k] / h;
            }
            for j in 0..=i {
                let column = &mut left[j * n..j * n + i + 1];
                let g = dot(next, column);
                sub_scaled_real(column, g, &d[..=i]);
            }
        }
        v[(i + 1) * n..(i + 1) * n + i + 1].fill(0.0);
    }
    for j in 0..n {
        d[j] = v[at(n - 1, j)];
        v[at(n - 1, j)] = 0.0;
    }
    v[at(n - 1, n - 1)] = 1.0;
    e[0] = 0.0;
}

/// The eigenvalues, ascending, of the symmetric tridiagonal with diagonal `d` and subdiagonal
/// `e[1..]` (`e[0]` ignored, the layout of [`tridiagonalise`]); `None` if the QL iteration does
/// not converge. (The banded eigensolver's, [`super::band`].)
pub(crate) fn tridiagonal_eigenvalues(mut d: Vec<f64>, mut e: Vec<f64>) -> Option<Vec<f64>> {
    let n = d.len();
    if n == 0 {
        return Some(d);
    }
    ql(&mut [], &mut d, &mut e, n)?;
    let order = crate::sort::ascending(&d);
    Some(order.iter().map(|&i| d[i]).collect())
}

/// The implicit QL iteration on the tridiagonal (`d`, `e` from [`tridiagonalise`]),
/// accumulating its rotations into `v` (unless `v` is empty): on return `d` holds the
/// eigenvalues and the columns of `v` the eigenvectors. `None` if an eigenvalue needs more than [`MAX_ITERATIONS`].
fn ql(v: &mut [f64], d: &mut [f64], e: &mut [f64], n: usize) -> Option<()> {
    for i in 1..n {
        e[i - 1] = e[i];
    }
    e[n - 1] = 0.0;
    // The shifts taken so far: d[i] + f is the current value of entry i ≥ l.
    let mut f = 0.0;
    let negligible = |e: f64, a: f64, b: f64| e.abs() <= f64::EPSILON * (a.abs() + b.abs());
    for l in 0..n {
        let mut iterations = 0;
        loop {
            // The first negligible subdiagonal entry at or after l closes the block [l, m].
            let mut m = l;
            while m + 1 < n && !negligible(e[m], d[m] + f, d[m + 1] + f) {
                m += 1;
            }
            if m == l {
                break;
            }
            iterations += 1;
            if iterations > MAX_ITERATIONS {
                return None;
            }
            // Wilkinson's shift from the leading 2 × 2 block.
            let g = d[l];
            let mut p = (d[l + 1] - g) / (2.0 * e[l]);
            let mut r = hypot(p, 1.0);
            if p < 0.0 {
                r = -r;
            }
            d[l] = e[l] / (p + r);
            d[l + 1] = e[l] * (p + r);
            let dl1 = d[l + 1];
            let mut h = g - d[l];
            for x in &mut d[l + 2..n] {
                *x -= h;
            }
            f += h;
            // The implicit QL sweep from m up to l.
            p = d[m];
            let (mut c, mut c2, mut c3) = (1.0, 1.0, 1.0);
            let el1 = e[l + 1];
            let (mut s, mut s2) = (0.0, 0.0);
            for i in (l..m).rev() {
                c3 = c2;
                c2 = c;
                s2 = s;
                let g = c * e[i];
                h = c * p;
                r = hypot(p, e[i]);
                e[i + 1] = s * r;
                s = e[i] / r;
                c = p / r;
                p = c * d[i] - s * g;
                d[i + 1] = h + s * (c * g + s * d[i]);
                if !v.is_empty() {
                    let (left, right) = v.split_at_mut((i + 1) * n);
                    rotate(&mut left[i * n..], &mut right[..n], c, s);
                }
            }
            p = -s * s2 * c3 * el1 * e[l] / dl1;
            e[l] = s * p;
            d[l] = c * p;
            if !(d[l].is_finite() && e[l].is_finite()) {
                return None;
            }
        }
        d[l] += f;
        e[l] = 0.0;
    }
    Some(())
}

/// `√(a² + b²)` without overflow or underflow, as `f64::hypot` to within an ulp or two: the
/// plain formula where the squares are safely in range, else LAPACK's `dlapy2` scaling. The
/// QL sweep takes one per rotation, and in the page `f64::hypot` is a slow call into the
/// runtime's software version.
pub(crate) fn hypot(a: f64, b: f64) -> f64 {
    let (x, y) = (a.abs(), b.abs());
    let (big, small) = if x >= y { (x, y) } else { (y, x) };
    if big > 1e-150 && big < 1e150 {
        // small² may underflow only where it is below big² by far more than an ulp.
        (a * a + b * b).sqrt()
    } else if big > 0.0 && big.is_finite() {
        let q = small / big;
        big * (1.0 + q * q).sqrt()
    } else {
        // 0, an infinity or a NaN.
        a.hypot(b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    /// A random symmetric matrix with eigenvalues spread over `decades` decades.
    fn graded(n: usize, decades: f64, seed: u64) -> (DMatrix<f64>, Vec<f64>) {
        let mut rng = crate::test_rng::Xorshift::new(seed);
        let mut next = move || rng.unit() - 0.5;
        let q = DMatrix::from_fn(n, n, |_, _| next()).qr().q();
        let values: Vec<f64> = (0..n)
            .map(|i| 10f64.powf(decades * i as f64 / (n.max(2) - 1) as f64))
            .collect();
        let a = &q
            * DMatrix::from_diagonal(&nalgebra::DVector::from_vec(values.clone()))
            * q.transpose();
        (0.5 * (&a + a.transpose()), values)
    }

    /// The QL sweep's `hypot` against the standard library's, across the whole range of
    /// doubles (subnormal to near overflow, and the special values).
    #[test]
    fn hypot_matches_the_standard_library() {
        let sizes = [
            0.0, 5e-324, 1e-310, 1e-200, 1e-151, 1e-150, 1e-100, 1e-8, 0.3, 1.0, 7.5, 1e8, 1e100,
            1e150, 1e151, 1e200, 1e307, 1.7e308,
        ];
        for &a in &sizes {
            for &b in &sizes {
                for (x, y) in [(a, b), (-a, b), (a, -b)] {
                    let (got, want) = (hypot(x, y), x.hypot(y));
                    assert!(
                        got == want
                            || (got - want).abs() <= (2.0 * f64::EPSILON * want).max(1e-323),
                        "hypot({x:e}, {y:e}) = {got:e}, the standard library's {want:e}"
                    );
                }
            }
        }
        assert_eq!(hypot(f64::INFINITY, f64::NAN), f64::INFINITY);
        assert!(hypot(f64::NAN, 1.0).is_nan());
    }

    fn check(a: &DMatrix<f64>, tolerance: f64) -> Vec<f64> {
        let n = a.nrows();
        let (values, vectors) = symmetric_eigen(a.as_slice(), n).expect("converges");
        let v = DMatrix::from_column_slice(n, n, &vectors);
        // Orthonormal, and A v = λ v to the rounding of the largest eigenvalue.
        let identity = v.transpose() * &v - DMatrix::identity(n, n);
        assert!(
            identity.amax() < 1e3 * n as f64 * f64::EPSILON,
            "orthonormal: {}",
            identity.amax()
        );
        let norm = values.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let residual =
            a * &v - &v * DMatrix::from_diagonal(&nalgebra::DVector::from_vec(values.clone()));
        assert!(
            residual.amax() <= tolerance * norm.max(f64::MIN_POSITIVE),
            "residual {}",
            residual.amax() / norm
        );
        assert!(values.windows(2).all(|w| w[0] <= w[1]), "ascending");
        values
    }

    #[test]
    fn eigenvalues_of_graded_matrices_to_their_precision() {
        for (n, decades) in [(1, 0.0), (2, 3.0), (5, 6.0), (30, 8.0), (90, 12.0)] {
            // The eigenvalues are made ascending.
            let (a, expected) = graded(n, decades, 7 + n as u64);
            let values = check(&a, 1e3 * n as f64 * f64::EPSILON);
            for (got, want) in values.iter().zip(&expected) {
                // Each eigenvalue to the matrix's rounding (ε ‖A‖), the bound any backward-stable
                // method has for a dense matrix without grading.
                let norm = expected.last().unwrap();
                assert!(
                    (got - want).abs() <= 1e3 * n as f64 * f64::EPSILON * norm,
                    "{got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn a_scaled_matrix_gives_scaled_eigenvalues() {
        // The mass-normalised stiffness of a bolted joint on a sensor: entries near 1e15.
        let (a, _) = graded(12, 4.0, 3);
        let base = check(&a, 1e4 * f64::EPSILON);
        for scale in [1e-12, 1e-3, 1e6, 1e15] {
            let scaled = check(&(&a * scale), 1e4 * f64::EPSILON);
            let largest = base.last().unwrap();
            for (s, b) in scaled.iter().zip(&base) {
                assert!(
                    (s / scale - b).abs() <= 1e-12 * largest,
                    "{s} vs {b} × {scale}"
                );
            }
        }
    }

    #[test]
    fn a_spring_chain_has_its_closed_form_eigenvalues() {
        // The fixed–free chain of n unit masses and unit springs: λ_k = 4 sin²((2k−1)π/(4n+2)).
        let n = 40;
        let k = DMatrix::from_fn(n, n, |i, j| match (i, j) {
            _ if i == j && i + 1 < n => 2.0,
            _ if i == j => 1.0,
            _ if i.abs_diff(j) == 1 => -1.0,
            _ => 0.0,
        });
        let values = check(&k, 1e3 * f64::EPSILON);
        for (i, got) in values.iter().enumerate() {
            let theta = (2 * i + 1) as f64 * std::f64::consts::PI / (4 * n + 2) as f64;
            let want = 4.0 * theta.sin().powi(2);
            assert!(
                (got - want).abs() < 1e-13,
                "mode {}: {got} vs {want}",
                i + 1
            );
        }
    }

    #[test]
    fn repeated_and_zero_eigenvalues() {
        // Two uncoupled identical oscillators and a free mass: 1, 1 and 0.
        let a = DMatrix::from_row_slice(3, 3, &[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0]);
        let values = check(&a, 1e-15);
        assert_eq!(values, vec![0.0, 1.0, 1.0]);
        // Already diagonal, and the zero matrix.
        assert_eq!(check(&DMatrix::zeros(4, 4), 0.0), vec![0.0; 4]);
    }

    #[test]
    fn not_finite_is_refused() {
        let mut a = DMatrix::identity(3, 3);
        a[(2, 1)] = f64::NAN;
        assert!(symmetric_eigen(a.as_slice(), 3).is_none());
    }
}

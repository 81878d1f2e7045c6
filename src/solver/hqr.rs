//! Eigenvalues of a real square matrix: Householder reduction to Hessenberg form, then the implicit
//! double-shift QR iteration of Francis on the active window only (the algorithm of EISPACK's
//! `hqr`), with exceptional shifts after 10 and 20 iterations without deflation. The iteration
//! works on a flat column-major slice, so it stays fast in the page's size-optimised build,
//! where indexing through nalgebra's generic views is several times slower.
//!
//! Why not nalgebra's `Schur`: it accumulates Q or at least updates the whole matrix on every
//! sweep (about three times the work when only eigenvalues are wanted), its eigenvalue-only
//! entry point iterates without bound, and without exceptional shifts it stalls on some of our
//! state matrices (a 12 × 12 one with clustered eigenvalues never converged). This is used
//! for the damped modes, where only the eigenvalues are needed; nalgebra's `Schur` remains
//! the fallback, and the tests hold the two to each other.

use nalgebra::{Complex, DMatrix};

/// Iterations allowed per eigenvalue before giving up (exceptional shifts at 10, 20, 30…).
pub const MAX_ITERATIONS: usize = 60;

/// The eigenvalues of `a` (any order), or `None` if the iteration did not converge.
pub fn eigenvalues(a: DMatrix<f64>) -> Option<Vec<Complex<f64>>> {
    eigenvalues_within(a, MAX_ITERATIONS)
}

/// [`eigenvalues`] with at most `max_iterations` QR iterations per eigenvalue (0: only what
/// deflates without iterating).
pub fn eigenvalues_within(a: DMatrix<f64>, max_iterations: usize) -> Option<Vec<Complex<f64>>> {
    let n = a.nrows();
    if n == 0 {
        return Some(Vec::new());
    }
    if a.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let mut h = a;
    reduce_to_hessenberg(h.as_mut_slice(), n);
    hessenberg_eigenvalues(&mut h, max_iterations)
}

/// Reduces the column-major n × n `h` to upper Hessenberg form by Householder similarity
/// transformations (the reflections are not kept: only the eigenvalues are wanted). Every
/// update runs down columns, along memory: the left one as a dot product and an axpy per
/// column, the right one as `w = H v` summed column by column, then a rank-one axpy per column.
/// Entries below the subdiagonal are set to zero.
fn reduce_to_hessenberg(h: &mut [f64], n: usize) {
    let mut v = vec![0.0; n];
    let mut w = vec![0.0; n];
    for k in 0..n.saturating_sub(2) {
        // The reflection I − β u uᵀ mapping h[k+1.., k] onto a multiple of e_{k+1}.
        let col = &h[k * n + k + 1..(k + 1) * n];
        let scale = col.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        if scale == 0.0 {
            continue;
        }
        let u = &mut v[k + 1..];
        for (ui, x) in u.iter_mut().zip(col) {
            *ui = x / scale;
        }
        let norm = u.iter().map(|x| x * x).sum::<f64>().sqrt();
        let alpha = if u[0] > 0.0 { -norm } else { norm };
        u[0] -= alpha;
        let uu: f64 = u.iter().map(|x| x * x).sum();
        if uu == 0.0 {
            continue;
        }
        let beta = 2.0 / uu;
        // Column k becomes alpha · scale · e_{k+1}.
        h[k * n + k + 1] = alpha * scale;
        h[k * n + k + 2..(k + 1) * n].fill(0.0);
        // From the left, on columns k+1..n: h[k+1.., j] −= β (u · h[k+1.., j]) u.
        for j in k + 1..n {
            let c = &mut h[j * n + k + 1..(j + 1) * n];
            let d: f64 = c.iter().zip(u.iter()).map(|(a, b)| a * b).sum();
            let f = beta * d;
            for (a, b) in c.iter_mut().zip(u.iter()) {
                *a -= f * b;
            }
        }
        // From the right, on every row: H[:, k+1..] −= β (H[:, k+1..] u) uᵀ.
        w.fill(0.0);
        for (j, &uj) in (k + 1..n).zip(u.iter()) {
            for (wi, a) in w.iter_mut().zip(&h[j * n..(j + 1) * n]) {
                *wi += uj * a;
            }
        }
        for (j, &uj) in (k + 1..n).zip(u.iter()) {
            let f = beta * uj;
            for (a, wi) in h[j * n..(j + 1) * n].iter_mut().zip(w.iter()) {
                *a -= f * wi;
            }
        }
    }
}

/// Eigenvalues of an upper Hessenberg matrix, destroying it.
fn hessenberg_eigenvalues(
    matrix: &mut DMatrix<f64>,
    max_iterations: usize,
) -> Option<Vec<Complex<f64>>> {
    let n = matrix.nrows();
    // A flat column-major slice: the loops below stay fast even in a size-optimised build.
    let h = matrix.as_mut_slice();
    let at = |i: usize, j: usize| j * n + i;
    let mut out = vec![Complex::new(0.0, 0.0); n];
    let mut norm = 0.0;
    for i in 0..n {
        for j in i.saturating_sub(1)..n {
            norm += h[at(i, j)].abs();
        }
    }
    // Exceptional shifts are applied to the diagonal; `shift` remembers the total.
    let mut shift = 0.0;
    // The active window is rows/columns l..=last; `last` moves up as eigenvalues deflate.
    let mut last = n as isize - 1;
    while last >= 0 {
        let nn = last as usize;
        let mut iterations = 0;
        loop {
            // Find the lowest l with a negligible subdiagonal h[l][l-1].
            let mut l = nn;
            while l > 0 {
                let mut s = h[at(l - 1, l - 1)].abs() + h[at(l, l)].abs();
                if s == 0.0 {
                    s = norm;
                }
                if h[at(l, l - 1)].abs() + s == s {
                    h[at(l, l - 1)] = 0.0;
                    break;
                }
                l -= 1;
            }
            let x = h[at(nn, nn)];
            if l == nn {
                // One real eigenvalue deflates.
                out[nn] = Complex::new(x + shift, 0.0);
                last -= 1;
                break;
            }
            let y = h[at(nn - 1, nn - 1)];
            let w = h[at(nn, nn - 1)] * h[at(nn - 1, nn)];
            if l + 1 == nn {
                // A 2 × 2 block deflates: two real or a complex pair.
                let p = 0.5 * (y - x);
                let q = p * p + w;
                let z = q.abs().sqrt();
                let x = x + shift;
                if q >= 0.0 {
                    let z = p + z.copysign(p);
                    out[nn - 1] = Complex::new(x + z, 0.0);
                    out[nn] = Complex::new(if z != 0.0 { x - w / z } else { x + z }, 0.0);
                } else {
                    out[nn - 1] = Complex::new(x + p, z);
                    out[nn] = Complex::new(x + p, -z);
                }
                last -= 2;
                break;
            }
            if iterations == max_iterations {
                return None;
            }
            let (mut x, mut y, mut w) = (x, y, w);
            if iterations > 0 && iterations % 10 == 0 {
                // Exceptional shift: break a cycle the standard shifts fell into.
                shift += x;
                for i in 0..=nn {
                    h[at(i, i)] -= x;
                }
                let s = h[at(nn, nn - 1)].abs() + h[at(nn - 1, nn - 2)].abs();
                x = 0.75 * s;
                y = x;
                w = -0.4375 * s * s;
            }
            iterations += 1;
            francis_step(h, n, l, nn, x, y, w);
        }
    }
    Some(out)
}

/// One implicit double-shift QR sweep on rows/columns l..=nn with the shifts given by the
/// trailing 2 × 2 block (trace `x + y`, determinant `x y − w`).
fn francis_step(h: &mut [f64], n: usize, l: usize, nn: usize, x: f64, y: f64, w: f64) {
    let at = |i: usize, j: usize| j * n + i;
    // Look for two consecutive small subdiagonals, to start the bulge as low as possible.
    let mut m = nn - 2;
    let (mut p, mut q, mut r);
    loop {
        let z = h[at(m, m)];
        let rr = x - z;
        let ss = y - z;
        p = (rr * ss - w) / h[at(m + 1, m)] + h[at(m, m + 1)];
        q = h[at(m + 1, m + 1)] - z - rr - ss;
        r = h[at(m + 2, m + 1)];
        let s = p.abs() + q.abs() + r.abs();
        p /= s;
        q /= s;
        r /= s;
        if m == l {
            break;
        }
        let u = h[at(m, m - 1)].abs() * (q.abs() + r.abs());
        let v = p.abs() * (h[at(m - 1, m - 1)].abs() + z.abs() + h[at(m + 1, m + 1)].abs());
        if u + v == v {
            break;
        }
        m -= 1;
    }
    for i in m + 2..=nn {
        h[at(i, i - 2)] = 0.0;
        if i != m + 2 {
            h[at(i, i - 3)] = 0.0;
        }
    }
    // Chase the bulge down with 3 × 3 Householder reflections.
    for k in m..nn {
        let mut scale = 1.0;
        if k != m {
            p = h[at(k, k - 1)];
            q = h[at(k + 1, k - 1)];
            r = if k + 1 != nn {
                h[at(k + 2, k - 1)]
            } else {
                0.0
            };
            scale = p.abs() + q.abs() + r.abs();
            if scale != 0.0 {
                p /= scale;
                q /= scale;
                r /= scale;
            }
        }
        let s = (p * p + q * q + r * r).sqrt().copysign(p);
        if s == 0.0 {
            continue;
        }
        if k == m {
            if l != m {
                h[at(k, k - 1)] = -h[at(k, k - 1)];
            }
        } else {
            h[at(k, k - 1)] = -s * scale;
        }
        p += s;
        let (vx, vy, vz) = (p / s, q / s, r / s);
        let (q, r) = (q / p, r / p);
        let three = k + 1 != nn;
        // Rows k, k+1, k+2 of the active window, from column k on.
        for j in k..=nn {
            let mut t = h[at(k, j)] + q * h[at(k + 1, j)];
            if three {
                t += r * h[at(k + 2, j)];
                h[at(k + 2, j)] -= t * vz;
            }
            h[at(k + 1, j)] -= t * vy;
            h[at(k, j)] -= t * vx;
        }
        // Columns k, k+1, k+2, rows l to min(nn, k+3).
        for i in l..=nn.min(k + 3) {
            let mut t = vx * h[at(i, k)] + vy * h[at(i, k + 1)];
            if three {
                t += vz * h[at(i, k + 2)];
                h[at(i, k + 2)] -= t * r;
            }
            h[at(i, k + 1)] -= t * q;
            h[at(i, k)] -= t;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sorted(mut v: Vec<Complex<f64>>) -> Vec<Complex<f64>> {
        v.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        v
    }

    #[test]
    fn known_spectra() {
        // Companion-like matrices with known eigenvalues: a rotation-dilation and a triangle.
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -4.0, -0.2]);
        let e = eigenvalues(a).unwrap();
        let expected = Complex::new(-0.1, (4.0f64 - 0.01).sqrt());
        assert!(e.iter().any(|z| (z - expected).norm() < 1e-14));
        let t = DMatrix::from_row_slice(
            4,
            4,
            &[
                1.0, 2.0, 3.0, 4.0, 0.0, -2.0, 1.0, 0.5, 0.0, 0.0, 3.0, 9.0, 0.0, 0.0, 0.0, 0.5,
            ],
        );
        let e = sorted(eigenvalues(t).unwrap());
        for (z, want) in e.iter().zip([-2.0, 0.5, 1.0, 3.0]) {
            assert!(
                (z - Complex::new(want, 0.0)).norm() < 1e-12,
                "{z} vs {want}"
            );
        }
        // Exact zero blocks and repeated eigenvalues (where nalgebra's Schur can stall).
        let mut z = DMatrix::zeros(6, 6);
        z[(0, 3)] = 1.0;
        z[(3, 3)] = -0.3;
        z[(4, 4)] = -0.3;
        z[(5, 5)] = -0.3;
        let e = sorted(eigenvalues(z).unwrap());
        assert_eq!(e.iter().filter(|c| c.norm() < 1e-14).count(), 3);
        assert_eq!(e.iter().filter(|c| (c.re + 0.3).abs() < 1e-12).count(), 3);
    }

    #[test]
    fn agrees_with_nalgebra_on_random_matrices() {
        let mut rng = crate::test_rng::Xorshift::new(0x2545F4914F6CDD1D);
        let mut next = || rng.unit() - 0.5;
        for n in [3usize, 5, 8, 17, 40] {
            for _ in 0..5 {
                let a = DMatrix::from_fn(n, n, |_, _| next());
                let Some(reference) = nalgebra::Schur::try_new(a.clone(), f64::EPSILON, 10_000)
                else {
                    continue;
                };
                let ours = sorted(eigenvalues(a.clone()).unwrap());
                let theirs = sorted(reference.complex_eigenvalues().iter().copied().collect());
                for (x, y) in ours.iter().zip(&theirs) {
                    assert!((x - y).norm() < 1e-10, "n = {n}: {x} vs {y}");
                }
                // The trace is the sum of the eigenvalues.
                let sum: Complex<f64> = ours.iter().sum();
                assert!((sum.re - a.trace()).abs() < 1e-10 && sum.im.abs() < 1e-10);
            }
        }
    }
}

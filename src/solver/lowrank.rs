//! The state matrix's eigenvalues through the dashpots' low rank: the roots of its
//! characteristic polynomial, found all at once by the Ehrlich–Aberth iteration.
//!
//! In modal coordinates the damping is `Ĉ = D + Bᵀ B`, `D = diag(d_i)` (Rayleigh) and
//! `B = G½ V` (one row per dashpot component, r ≪ n of them). The state matrix's
//! characteristic polynomial is `det(s² I + s Ĉ + Ω²)` without the factor `s` of each rigid
//! mode's displacement (left out of the state matrix), and by Sylvester's determinant identity
//!
//! `p(s) = Π_i den_i(s) · det R(s)`,  `R(s) = I_r + B H(s) Bᵀ`,  `H = diag(h_i)`,
//!
//! with `den_i = s² + d_i s + ω_i²`, `h_i = s / den_i` for an elastic mode and `den_i = s + d_i`,
//! `h_i = 1 / den_i` for a rigid one. So `p'/p = Σ den_i'/den_i + tr(R⁻¹ R')` costs an r × r
//! matrix per point instead of the 2n × 2n state matrix, and for all the points of one
//! iteration `R` and `R'` come from one product of an (r(r+1)/2) × n matrix with an n × 4N
//! one (`h` and `h'`, real and imaginary parts).
//!
//! The Ehrlich–Aberth iteration moves every approximation `z_k` by
//! `w_k = N_k / (1 − N_k Σ_{j≠k} 1/(z_k − z_j))`, `N_k = p(z_k)/p'(z_k)`: Newton's step
//! with the other approximations repelling (so that two never settle on one simple root),
//! cubically convergent near simple roots. It starts from each mode's own damped poles (the
//! poles with only `Ĉ`'s diagonal), a little off the real axis so that real and complex roots
//! are reached alike. It declines (and [`super::hqr`] takes over) when some root has not
//! settled within [`MAX_ITERATIONS`] (or a quarter of them within a dozen), when
//! two roots lie within 1e-5 of their size of each other (a multiple root of p is known only to
//! about √ε, though the matrix's eigenvalue may be well conditioned), when a mode has no
//! dashpot, and when the roots' sum is not the state matrix's trace.

use nalgebra::{Complex, DMatrix};

use super::harmonic::{pivot_row, sub_scaled};
use crate::model::C64;

/// Iterations before the QR iteration takes over.
pub const MAX_ITERATIONS: usize = 40;
/// …or this many, if a quarter of the roots have not settled by then.
const GIVE_UP_AFTER: usize = 12;
/// A root has settled when its step is at most this fraction of its size.
const SETTLED: f64 = 1e-14;
/// …or when it is at most this fraction and no longer halves.
const STAGNANT: f64 = 1e-6;
/// Roots closer than this fraction of their size to another root send the problem to the QR
/// iteration.
const CLUSTER: f64 = 1e-5;

/// The problem in modal coordinates: per kept mode its ω (0 for a rigid mode), whether it is
/// rigid and its Rayleigh damping `d_i`; and `B = G½ V` (r × modes).
pub struct Factored<'a> {
    pub omega: &'a [f64],
    pub rigid: &'a [bool],
    pub d: &'a [f64],
    pub b: &'a DMatrix<f64>,
}

impl Factored<'_> {
    /// The state matrix's order: two per elastic mode, one per rigid one.
    pub fn order(&self) -> usize {
        self.rigid.iter().map(|&r| if r { 1 } else { 2 }).sum()
    }

    /// Roughly the arithmetic of one iteration over all roots, to compare with a QR
    /// iteration's (about 12 N³ for N = [`Self::order`]).
    pub fn cost_per_iteration(&self) -> usize {
        let (r, n, order) = (self.b.nrows(), self.b.ncols(), self.order());
        order * (4 * r * (r + 1) / 2 * n + 8 * r * r * r)
    }

    /// `Ĉ`'s diagonal.
    fn c_diagonal(&self) -> Vec<f64> {
        let r = self.b.nrows();
        self.b
            .as_slice()
            .chunks(r.max(1))
            .zip(self.d)
            .map(|(column, d)| d + column.iter().map(|v| v * v).sum::<f64>())
            .collect()
    }

    /// The pairs (a, b), a ≤ b, of B's rows, and P: row (a, b) holds `B_ai B_bi` over the
    /// modes i, so that `P h` has R's entries. The same for every iteration.
    fn pair_products(&self) -> (Vec<(usize, usize)>, DMatrix<f64>) {
        let r = self.b.nrows();
        let pairs: Vec<(usize, usize)> = (0..r).flat_map(|a| (a..r).map(move |b| (a, b))).collect();
        let p = DMatrix::from_fn(pairs.len(), self.b.ncols(), |row, i| {
            let (a, b) = pairs[row];
            self.b[(a, i)] * self.b[(b, i)]
        });
        (pairs, p)
    }

    /// `p'/p` at every point of `z` (the Newton steps are its inverses), with the pairs and P
    /// of [`Self::pair_products`]; `None` at a point where `R` is singular to working
    /// precision, which is a root (`det R = p / Π den_i`).
    fn log_derivative(
        &self,
        (pairs, p): &(Vec<(usize, usize)>, DMatrix<f64>),
        z: &[C64],
    ) -> Vec<Option<C64>> {
        let (r, n, points) = (self.b.nrows(), self.b.ncols(), z.len());
        // h and h' at every point, as the columns of one n × 4K matrix (Re h, Im h, Re h',
        // Im h' for the K points, block by block), so that one product P H gives R and R'
        // everywhere; and the denominators' Σ den'/den.
        let mut h = DMatrix::zeros(n, 4 * points);
        let hs = h.as_mut_slice();
        let mut out = vec![C64::new(0.0, 0.0); points];
        let mut bad = vec![false; points];
        for (k, &s) in z.iter().enumerate() {
            for i in 0..n {
                let (den, dden, hi, dhi) = if self.rigid[i] {
                    let den = s + self.d[i];
                    let inv = den.inv();
                    (den, C64::new(1.0, 0.0), inv, -inv * inv)
                } else {
                    let w2 = self.omega[i] * self.omega[i];
                    let den = s * (s + self.d[i]) + w2;
                    let inv = den.inv();
                    // h = s/den, h' = (den − s den')/den² = (ω² − s²)/den².
                    (den, 2.0 * s + self.d[i], s * inv, (w2 - s * s) * inv * inv)
                };
                out[k] += dden / den;
                if den == C64::new(0.0, 0.0) {
                    // On a pole of h: no value here (the caller falls back).
                    bad[k] = true;
                }
                for (block, v) in [hi.re, hi.im, dhi.re, dhi.im].into_iter().enumerate() {
                    hs[(block * points + k) * n + i] = v;
                }
            }
        }
        let mut e = DMatrix::zeros(pairs.len(), 4 * points);
        super::harmonic::product(&mut e, p, &h);
        let (es, m_rows) = (e.as_slice(), pairs.len());
        let at = |block: usize, row: usize, k: usize| es[(block * points + k) * m_rows + row];
        // tr(R⁻¹ R') point by point: R X = R' solved for X, its diagonal summed.
        let mut m = vec![C64::new(0.0, 0.0); r * r];
        let mut x = vec![C64::new(0.0, 0.0); r * r];
        for (k, (out, bad)) in out.iter_mut().zip(bad.iter_mut()).enumerate() {
            for (row, &(a, b)) in pairs.iter().enumerate() {
                let rv = C64::new(at(0, row, k), at(1, row, k));
                let dv = C64::new(at(2, row, k), at(3, row, k));
                let diagonal = if a == b { 1.0 } else { 0.0 };
                m[a * r + b] = rv + diagonal;
                m[b * r + a] = rv + diagonal;
                x[a * r + b] = dv;
                x[b * r + a] = dv;
            }
            match trace_of_solve(&mut m, &mut x, r) {
                Some(t) if t.re.is_finite() && t.im.is_finite() => *out += t,
                Some(_) => *bad = true,
                // R singular: on a root.
                None => *out = C64::new(f64::NAN, f64::NAN),
            }
        }
        out.into_iter()
            .zip(bad)
            .map(|(g, bad)| match (bad, g.re.is_nan()) {
                (true, _) => Some(C64::new(f64::NAN, f64::NAN)),
                (false, singular) => (!singular).then_some(g),
            })
            .collect()
    }

    /// Each mode's own poles (with only `Ĉ`'s diagonal `c`), nudged off the real axis by a
    /// different small amount each.
    fn starting_points(&self, c: &[f64]) -> Vec<C64> {
        let mut z = Vec::with_capacity(self.order());
        for (i, &ci) in c.iter().enumerate() {
            if self.rigid[i] {
                z.push(C64::new(-ci, 0.0));
                continue;
            }
            let w = self.omega[i];
            let disc = w * w - 0.25 * ci * ci;
            if disc >= 0.0 {
                let im = disc.sqrt();
                z.push(C64::new(-0.5 * ci, im));
                z.push(C64::new(-0.5 * ci, -im));
            } else {
                let re = (-disc).sqrt();
                z.push(C64::new(-0.5 * ci - re, 0.0));
                z.push(C64::new(-0.5 * ci + re, 0.0));
            }
        }
        // A low-discrepancy turn of each point by about 1e-3 rad: no two start alike, none on
        // the real axis.
        for (k, z) in z.iter_mut().enumerate() {
            let t = (k as f64 * 0.618_033_988_749_894_9).fract();
            let size = z.norm().max(f64::MIN_POSITIVE.sqrt());
            *z += C64::new(t - 0.5, 1.0) * (1e-3 * size);
        }
        z
    }
}

/// `tr(m⁻¹ x)` for the r × r row-major `m` and `x` (both overwritten), by an LU of `m` with
/// partial pivoting: its row operations applied to `x` give `L⁻¹ P x`, and the trace needs
/// only the diagonal of `U⁻¹ (L⁻¹ P x)`, column i's back substitution from row i down.
/// `None` when a pivot is exactly zero (or not a number): `m` singular.
fn trace_of_solve(m: &mut [C64], x: &mut [C64], r: usize) -> Option<C64> {
    for k in 0..r {
        let (p, best) = pivot_row(m, r, k);
        if best == 0.0 || best.is_nan() {
            return None;
        }
        if p != k {
            for j in 0..r {
                m.swap(k * r + j, p * r + j);
                x.swap(k * r + j, p * r + j);
            }
        }
        let inv = m[k * r + k].inv();
        let (above, below) = m.split_at_mut((k + 1) * r);
        let (x_above, x_below) = x.split_at_mut((k + 1) * r);
        let pivot = &above[k * r..(k + 1) * r];
        let x_pivot = &x_above[k * r..(k + 1) * r];
        for i in 0..r - k - 1 {
            let row = &mut below[i * r..(i + 1) * r];
            let f = row[k] * inv;
            sub_scaled(&mut row[k + 1..], &pivot[k + 1..], f);
            sub_scaled(&mut x_below[i * r..(i + 1) * r], x_pivot, f);
        }
    }
    let mut trace = C64::new(0.0, 0.0);
    let mut z = vec![C64::new(0.0, 0.0); r];
    for i in 0..r {
        // U z = column i of x, for z_i: rows r−1 down to i.
        for k in (i..r).rev() {
            let mut sum = x[k * r + i];
            for j in k + 1..r {
                sum -= m[k * r + j] * z[j];
            }
            z[k] = sum / m[k * r + k];
        }
        trace += z[i];
    }
    Some(trace)
}

/// The eigenvalues of the state matrix of `f` (any order), or `None` if the iteration did
/// not settle (the caller then uses the QR iteration).
pub fn eigenvalues(f: &Factored) -> Option<Vec<Complex<f64>>> {
    let order = f.order();
    if order == 0 {
        return Some(Vec::new());
    }
    if f.b.iter().chain(f.omega).chain(f.d).any(|v| !v.is_finite()) {
        return None;
    }
    // A mode no dashpot deforms keeps its own poles exactly, where this evaluation divides
    // by zero: such modes are for the QR iteration (the callers leave them out anyway).
    if f.b.nrows() == 0
        || f.b
            .as_slice()
            .chunks(f.b.nrows())
            .any(|column| column.iter().all(|&v| v == 0.0))
    {
        return None;
    }
    let c = f.c_diagonal();
    let products = f.pair_products();
    let mut z = f.starting_points(&c);
    let mut settled = vec![false; order];
    let mut last_step = vec![f64::INFINITY; order];
    for iteration in 0..MAX_ITERATIONS {
        let active: Vec<usize> = (0..order).filter(|&k| !settled[k]).collect();
        if active.is_empty() {
            break;
        }
        // Simple roots settle in a few iterations; a quarter of them still moving after a dozen
        // is many multiple ones, converging linearly towards a result the cluster test
        // would refuse: hand over now rather than after [`MAX_ITERATIONS`].
        if iteration >= GIVE_UP_AFTER && 4 * active.len() > order {
            return None;
        }
        let points: Vec<C64> = active.iter().map(|&k| z[k]).collect();
        let ratio = f.log_derivative(&products, &points);
        let mut steps = Vec::with_capacity(active.len());
        for (&k, &g) in active.iter().zip(&ratio) {
            let Some(g) = g else {
                // On a root to working precision.
                steps.push(C64::new(0.0, 0.0));
                continue;
            };
            if !(g.re.is_finite() && g.im.is_finite()) {
                return None;
            }
            let newton = g.inv();
            let repulsion: C64 = (0..order)
                .filter(|&j| j != k)
                .map(|j| (z[k] - z[j]).inv())
                .sum();
            let w = newton / (1.0 - newton * repulsion);
            if !(w.re.is_finite() && w.im.is_finite()) {
                return None;
            }
            steps.push(w);
        }
        for (&k, w) in active.iter().zip(steps) {
            // Settled when the step is at the rounding, or small and no longer shrinking: a
            // multiple root (a critically damped mode) is only known to the square root of
            // the rounding, and the steps there wander at that size.
            let (step, size) = (w.norm(), z[k].norm());
            if step <= SETTLED * size || (step <= STAGNANT * size && step >= 0.5 * last_step[k]) {
                settled[k] = true;
            }
            last_step[k] = step;
            z[k] -= w;
        }
    }
    if settled.iter().any(|s| !s) {
        return None;
    }
    // A root of p near another (a repeated or nearly repeated damped mode, as a symmetric
    // machine has) is known only to about the square root of the rounding, though the state
    // matrix's eigenvalue may be well conditioned: the QR iteration has no such weakness. (A
    // root near a mode's own pole, where `h_i` is large, is not one: `R` is then dominated
    // by that mode's term, which is accurate to its relative rounding, and moves the root by
    // as little.)
    let close = |a: C64, b: C64| (a - b).norm() <= CLUSTER * a.norm().max(b.norm());
    for k in 0..order {
        if (k + 1..order).any(|j| close(z[k], z[j])) {
            return None;
        }
    }
    // The fixed points of the iteration are the roots, each as often as its multiplicity;
    // as a check on the whole, their sum is the trace, −tr Ĉ (to the square root of the
    // rounding, which is what a double root is known to).
    let trace: f64 = -c.iter().sum::<f64>();
    let sum: C64 = z.iter().sum();
    let scale: f64 = z.iter().map(|z| z.norm()).sum();
    if (sum.re - trace).abs() > 1e-7 * scale || sum.im.abs() > 1e-7 * scale {
        return None;
    }
    Some(z)
}

#[cfg(test)]
mod tests {
    use super::*;
    use wasm_bindgen_test::wasm_bindgen_test;

    /// Each of `ours` is one of `theirs` (each taken once) within `tol`.
    fn assert_same(ours: &[C64], theirs: &[C64], tol: f64, what: &str) {
        assert_eq!(ours.len(), theirs.len(), "{what}");
        let mut used = vec![false; theirs.len()];
        for x in ours {
            let (j, d) = theirs
                .iter()
                .enumerate()
                .filter(|(j, _)| !used[*j])
                .map(|(j, y)| (j, (x - y).norm()))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap();
            used[j] = true;
            assert!(d <= tol, "{what}: {x} vs {}", theirs[j]);
        }
    }

    /// The state matrix of `f`, as [`super::super::statespace`] builds it.
    fn state_matrix(f: &Factored) -> DMatrix<f64> {
        let n = f.b.ncols();
        let c = DMatrix::from_fn(n, n, |i, j| {
            f.b.column(i).dot(&f.b.column(j)) + if i == j { f.d[i] } else { 0.0 }
        });
        let elastic: Vec<usize> = (0..n).filter(|&i| !f.rigid[i]).collect();
        let ne = elastic.len();
        let mut a = DMatrix::zeros(ne + n, ne + n);
        for (row, &e) in elastic.iter().enumerate() {
            a[(row, ne + e)] = f.omega[e];
            a[(ne + e, row)] = -f.omega[e];
        }
        for i in 0..n {
            for j in 0..n {
                a[(ne + i, ne + j)] = -c[(i, j)];
            }
        }
        a
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn one_mode_one_dashpot_is_the_damped_oscillator() {
        // s² + c s + ω² with c = b²: under- and overdamped, tiny and huge.
        for (w, c) in [
            (10.0, 0.3),
            (1e-3, 1e-6),
            (3e7, 1e4),
            (2.0, 5.0),
            (1.0, 2.0),
        ] {
            let b = DMatrix::from_element(1, 1, f64::sqrt(c));
            let f = Factored {
                omega: &[w],
                rigid: &[false],
                d: &[0.0],
                b: &b,
            };
            if c == 2.0 * w {
                // Critically damped: a double root, which this leaves to the QR iteration.
                assert_eq!(eigenvalues(&f), None);
                continue;
            }
            let z = eigenvalues(&f).unwrap_or_else(|| panic!("settles: ω {w}, c {c}"));
            let disc = C64::new(0.25 * c * c - w * w, 0.0).sqrt();
            let want = [-0.5 * c + disc, -0.5 * c - disc];
            assert_same(&z, &want, 1e-13 * w, &format!("ω {w}, c {c}"));
        }
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn a_repeated_pair_one_dashpot_misses_keeps_its_undamped_poles() {
        // Two modes of 3 rad/s, a dashpot along (1, 1): (1, −1) stays undamped at ±3i and
        // (1, 1) is s² + 2c s + 9 (its Ĉ is 2c). Either this finds them or it declines.
        let c: f64 = 0.4;
        let b = DMatrix::from_row_slice(1, 2, &[c.sqrt(), c.sqrt()]);
        let f = Factored {
            omega: &[3.0, 3.0],
            rigid: &[false, false],
            d: &[0.0, 0.0],
            b: &b,
        };
        let disc = C64::new(c * c - 9.0, 0.0).sqrt();
        let want = [
            C64::new(0.0, 3.0),
            C64::new(0.0, -3.0),
            -c + disc,
            -c - disc,
        ];
        let got = eigenvalues(&f)
            .or_else(|| super::super::hqr::eigenvalues(state_matrix(&f)))
            .unwrap();
        assert_same(&got, &want, 1e-12, "repeated pair");
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn two_identical_machines_are_left_to_the_qr_iteration() {
        // Two uncoupled copies of one damped 6-mode machine: every root of p is double, and
        // the roots converge only linearly; this declines after a dozen iterations instead of
        // spending forty on an answer the cluster test would refuse.
        let mut rng = crate::test_rng::Xorshift::new(0x2545F4914F6CDD1D);
        let omega: Vec<f64> = (0..6).map(|i| 1.0 + i as f64 + rng.unit()).collect();
        let half = DMatrix::from_fn(2, 6, |_, _| 0.3 * (rng.unit() - 0.5));
        let mut b = DMatrix::zeros(4, 12);
        for copy in 0..2 {
            b.view_mut((2 * copy, 6 * copy), (2, 6)).copy_from(&half);
        }
        let omega: Vec<f64> = omega.iter().chain(&omega).copied().collect();
        let f = Factored {
            omega: &omega,
            rigid: &[false; 12],
            d: &[0.0; 12],
            b: &b,
        };
        assert_eq!(eigenvalues(&f), None);
        // One copy alone is found, and equals the QR iteration's.
        let one = half.clone();
        let f1 = Factored {
            omega: &omega[..6],
            rigid: &[false; 6],
            d: &[0.0; 6],
            b: &one,
        };
        let ours = eigenvalues(&f1).expect("one machine settles");
        let theirs = super::super::hqr::eigenvalues(state_matrix(&f1)).unwrap();
        assert_same(&ours, &theirs, 1e-12 * 8.0, "one machine");
    }

    #[wasm_bindgen_test(unsupported = test)]
    fn agrees_with_the_qr_iteration_on_random_dashpots_across_scales() {
        let mut rng = crate::test_rng::Xorshift::new(0x9E3779B97F4A7C15);
        for (n, r, scale) in [
            (3, 1, 1.0),
            (8, 2, 1e-3),
            (20, 3, 1e6),
            (30, 5, 1.0),
            (12, 12, 1e3),
        ] {
            for trial in 0..4 {
                // Trial 3 spreads the frequencies over three decades; trial 2 has a rigid
                // mode; trial 1 Rayleigh damping too.
                let rigid: Vec<bool> = (0..n).map(|i| trial == 2 && i == 0).collect();
                let omega: Vec<f64> = (0..n)
                    .map(|i| {
                        let spread = if trial == 3 {
                            1e3f64.powf(i as f64 / n as f64)
                        } else {
                            1.0
                        };
                        if rigid[i] {
                            0.0
                        } else {
                            scale * (1.0 + i as f64 + rng.unit()) * spread
                        }
                    })
                    .collect();
                let d: Vec<f64> = (0..n)
                    .map(|i| if trial == 1 { 1e-3 * omega[i] } else { 0.0 })
                    .collect();
                // Light to strong: dashpots whose ζ spans 1e-4 to about 1.
                let strength = [1e-4, 1e-2, 0.3, 1.0][trial];
                let b =
                    DMatrix::from_fn(r, n, |_, _| (rng.unit() - 0.5) * (strength * scale).sqrt());
                let f = Factored {
                    omega: &omega,
                    rigid: &rigid,
                    d: &d,
                    b: &b,
                };
                let what = format!("n {n}, r {r}, scale {scale}, trial {trial}");
                let ours = eigenvalues(&f).unwrap_or_else(|| panic!("settles: {what}"));
                let theirs =
                    super::super::hqr::eigenvalues(state_matrix(&f)).expect("QR converges");
                let norm = theirs.iter().map(|z| z.norm()).fold(0.0, f64::max);
                assert_same(&ours, &theirs, 1e-10 * norm, &what);
            }
        }
    }
}

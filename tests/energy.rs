//! Energy per mode, sensitivities and the uncoupled estimates, against invariants, finite
//! differences of the solver's own eigenvalues and closed forms.

mod common;

use std::f64::consts::TAU;

use common::{assert_close, builtin, model, random_model};
use damperlab::model::Model;
use damperlab::solver::{Analysis, Assembly, Energy, Modes, mode_energy, mode_springs, uncoupled};
use wasm_bindgen_test::wasm_bindgen_test;

fn energy_of(m: &Model) -> (Analysis, Energy) {
    let a = Analysis::new(m).unwrap();
    let e = Energy::new(m, &a.assembly, &a.modes);
    (a, e)
}

/// Two machine parts bolted by a 1e12 N/m joint, each on rubber mounts (1e5–3e6 N/m): the
/// joint's modes six decades above the soft ones.
const STIFF_JOINT: &str = r#"{"format": "damperlab-model", "version": 1,
    "bodies": [{"id": "a", "mass": 60.0, "position": [0, 0], "shape": {"rect": [0.4, 0.2]}},
               {"id": "b", "mass": 90.0, "position": [0.5, 0.1], "shape": {"rect": [0.3, 0.3]}}],
    "springs": [{"id": "joint", "kind": "bushing", "from": "a", "to": "b", "at": [0.25, 0.05], "kx": 1e12, "ky": 1e12, "kr": 1e9},
                {"id": "mount-a", "kind": "bushing", "from": "ground", "to": "a", "at": [-0.2, -0.1], "angle_deg": 20, "kx": 1e6, "ky": 3e6, "kr": 1e4},
                {"id": "mount-b", "kind": "bushing", "from": "ground", "to": "b", "at": [0.6, -0.05], "kx": 2e6, "ky": 1.2e6, "kr": 4e4},
                {"id": "coil", "kind": "coil", "from": "ground", "to": "b", "from_at": [1.0, 0.4], "to_at": [0.65, 0.2], "k": 5e5}]}"#;

/// The same parts on soft mounts (1e3–1e4 N/m): nine decades between the joint and the
/// mounts. The soft modes' ω² change by a billionth when the joint stiffens, less than the
/// eigensolver's rounding (`n ε ω²_max`), so finite differences cannot check the joint's
/// share there; the shares still sum to 1 and the joint's is tiny but positive.
const VERY_STIFF_JOINT: &str = r#"{"format": "damperlab-model", "version": 1,
    "bodies": [{"id": "a", "mass": 2.0, "position": [0, 0], "shape": {"rect": [0.4, 0.2]}},
               {"id": "b", "mass": 3.0, "position": [0.5, 0.1], "shape": {"rect": [0.3, 0.3]}}],
    "springs": [{"id": "joint", "kind": "bushing", "from": "a", "to": "b", "at": [0.25, 0.05], "kx": 1e12, "ky": 1e12, "kr": 1e9},
                {"id": "mount-a", "kind": "bushing", "from": "ground", "to": "a", "at": [-0.2, -0.1], "angle_deg": 20, "kx": 2000, "ky": 9000, "kr": 10},
                {"id": "mount-b", "kind": "bushing", "from": "ground", "to": "b", "at": [0.6, -0.05], "kx": 5000, "ky": 3000, "kr": 40},
                {"id": "coil", "kind": "coil", "from": "ground", "to": "b", "from_at": [1.0, 0.4], "to_at": [0.65, 0.2], "k": 1500}]}"#;

/// A 10 mg sensor and a 1 g bracket on a 200 kg machine: masses over seven decades.
const LIGHT_AND_HEAVY: &str = r#"{"format": "damperlab-model", "version": 1,
    "bodies": [{"id": "machine", "mass": 200.0, "position": [0, 0], "shape": {"rect": [1.2, 0.8]}},
               {"id": "bracket", "mass": 1e-3, "position": [0.3, 0.45], "shape": {"rect": [0.02, 0.01]}},
               {"id": "sensor", "mass": 1e-5, "inertia": 1e-9, "position": [0.31, 0.47]}],
    "springs": [{"id": "feet", "kind": "bushing", "from": "ground", "to": "machine", "at": [0, -0.4], "kx": 4e5, "ky": 9e5, "kr": 2e5},
                {"id": "foot-left", "kind": "coil", "from": "ground", "to": "machine", "from_at": [-0.6, -0.6], "to_at": [-0.5, -0.4], "k": 3e5},
                {"id": "bolt", "kind": "bushing", "from": "machine", "to": "bracket", "at": [0.3, 0.4], "kx": 2e5, "ky": 5e5, "kr": 30},
                {"id": "glue", "kind": "bushing", "from": "bracket", "to": "sensor", "at": [0.31, 0.465], "angle_deg": 10, "kx": 400, "ky": 700, "kr": 1e-3}]}"#;

/// Everything at the top of the accepted range: 1e12 N/m springs, milligram bodies.
const HUGE_STIFFNESS: &str = r#"{"format": "damperlab-model", "version": 1,
    "bodies": [{"id": "p", "mass": 1e-3, "position": [0, 0], "shape": {"rect": [0.01, 0.01]}},
               {"id": "q", "mass": 2e-3, "position": [0.02, 0], "shape": {"circle": 0.006}, "guide": ["x", "y"], "guide_angle_deg": 30}],
    "springs": [{"id": "s1", "kind": "bushing", "from": "ground", "to": "p", "at": [-0.005, 0], "kx": 1e12, "ky": 4e11, "kr": 1e6},
                {"id": "s2", "kind": "bushing", "from": "p", "to": "q", "at": [0.01, 0.002], "angle_deg": 45, "kx": 7e11, "ky": 2e11, "kr": 0},
                {"id": "s3", "kind": "coil", "from": "q", "to": "ground", "from_at": [0.02, 0], "to_at": [0.03, 0.01], "k": 5e11}]}"#;

/// The models of the scale tests plus the built-in ones and random ones.
fn models_under_test() -> Vec<(String, Model)> {
    let mut list: Vec<(String, Model)> = damperlab::catalog::MODELS
        .iter()
        .map(|e| (e.slug.to_owned(), Model::from_json(e.json).unwrap().1))
        .collect();
    for (name, text) in [
        ("stiff joint", STIFF_JOINT),
        ("very stiff joint", VERY_STIFF_JOINT),
        ("light and heavy", LIGHT_AND_HEAVY),
        ("huge stiffness", HUGE_STIFFNESS),
    ] {
        list.push((name.to_owned(), model(text)));
    }
    for seed in 0..6 {
        let text = random_model(seed, 1 + seed as usize % 4, seed != 3, seed % 2 == 0);
        list.push((format!("random #{seed}"), model(&text)));
    }
    list
}

/// Spring shares and body shares each sum to 1 for every mode; rigid-body modes have no
/// spring shares; every share is in [0, 1]; the components sum to the share.
#[wasm_bindgen_test(unsupported = test)]
fn shares_sum_to_one_for_every_mode() {
    for (name, m) in models_under_test() {
        let (a, e) = energy_of(&m);
        assert_eq!(e.modes.len(), a.modes.len(), "{name}");
        for (i, mode) in e.modes.iter().enumerate() {
            let bodies: f64 = mode.bodies.iter().flatten().sum();
            assert!(
                (bodies - 1.0).abs() < 1e-12,
                "{name} mode {}: {bodies}",
                i + 1
            );
            assert!(
                mode.bodies
                    .iter()
                    .flatten()
                    .all(|s| (0.0..=1.0).contains(s))
            );
            assert_eq!(mode.bodies.len(), m.bodies.len());
            match &mode.springs {
                None => assert!(a.modes.rigid[i], "{name} mode {}", i + 1),
                Some(springs) => {
                    assert!(!a.modes.rigid[i]);
                    assert_eq!(springs.len(), m.springs.len());
                    let sum: f64 = springs.iter().map(|s| s.share).sum();
                    assert!((sum - 1.0).abs() < 1e-12, "{name} mode {}: {sum}", i + 1);
                    for s in springs {
                        assert!(
                            s.share >= 0.0 && s.share <= 1.0 + 1e-15,
                            "{name}: {}",
                            s.share
                        );
                        let c: f64 = s.components.iter().sum();
                        assert!((c - s.share).abs() <= 1e-15);
                    }
                    // The strain energy is the modal stiffness, φᵀKφ = ω².
                    let w2 = a.modes.omega[i] * a.modes.omega[i];
                    let lambda_max = a.modes.omega.last().unwrap().powi(2);
                    let u: f64 = springs
                        .iter()
                        .zip(&m.springs)
                        .map(|(s, link)| {
                            (0..3)
                                .map(|c| link.values[c] * s.d_omega2_dk[c])
                                .sum::<f64>()
                        })
                        .sum();
                    assert!((u - w2).abs() <= 1e-12 * lambda_max, "{name}: {u} vs {w2}");
                }
            }
        }
    }
}

/// `ω_i²` of the model with every stiffness of spring `s` scaled by `factor`.
fn eigenvalues_scaled(m: &Model, s: usize, factor: f64) -> Vec<f64> {
    let mut scaled = m.clone();
    for v in &mut scaled.springs[s].values {
        *v *= factor;
    }
    let asm = Assembly::new(&scaled);
    let modes = Modes::undamped(&asm).unwrap();
    modes.omega.iter().map(|w| w * w).collect()
}

/// `k_s ∂ω_i²/∂k_s` for every mode by Ridders' method (Numerical Recipes' `dfridr`): central
/// differences in the scale factor t of spring s at steps h₀, h₀/1.4, …, extrapolated to h → 0
/// in a Richardson tableau; for each mode the estimate its own error estimate rates best.
/// A fixed step cannot serve every spring: the soft modes beside a 1e12 N/m joint change by a
/// billionth when the joint does, below the eigensolver's rounding (`n ε ω²_max`) at a small
/// step, while a soft mount's modes curve too much for a large one.
fn log_derivative(m: &Model, s: usize) -> Vec<f64> {
    const SHRINK: f64 = 1.4;
    const STEPS: usize = 14;
    let central = |h: f64| -> Vec<f64> {
        let (up, down) = (
            eigenvalues_scaled(m, s, 1.0 + h),
            eigenvalues_scaled(m, s, 1.0 - h),
        );
        up.iter()
            .zip(&down)
            .map(|(u, d)| (u - d) / (2.0 * h))
            .collect()
    };
    let n = eigenvalues_scaled(m, s, 1.0).len();
    let mut best = vec![0.0; n];
    let mut best_error = vec![f64::INFINITY; n];
    // table[j]: the j-th extrapolation at the current step.
    let mut previous: Vec<Vec<f64>> = Vec::new();
    let mut h = 0.5;
    for _ in 0..STEPS {
        let mut row = vec![central(h)];
        let mut factor = SHRINK * SHRINK;
        for j in 1..=previous.len() {
            let next: Vec<f64> = (0..n)
                .map(|i| (row[j - 1][i] * factor - previous[j - 1][i]) / (factor - 1.0))
                .collect();
            for i in 0..n {
                let error = (next[i] - row[j - 1][i])
                    .abs()
                    .max((next[i] - previous[j - 1][i]).abs());
                if error <= best_error[i] {
                    best_error[i] = error;
                    best[i] = next[i];
                }
            }
            row.push(next);
            factor *= SHRINK * SHRINK;
        }
        previous = row;
        h /= SHRINK;
    }
    best
}

/// The share of spring s in mode i is `k_s ∂ω_i²/∂k_s / ω_i²` (the first-order perturbation of
/// the eigenvalue): checked against finite differences of the solver's own eigenvalues.
fn check_against_finite_differences(name: &str, m: &Model) {
    let (a, e) = energy_of(m);
    for s in 0..m.springs.len() {
        let fd = log_derivative(m, s);
        for (i, mode) in e.modes.iter().enumerate() {
            let Some(springs) = &mode.springs else {
                continue;
            };
            assert!(
                !mode.is_repeated(),
                "{name}: choose a model without repeated frequencies"
            );
            let w2 = a.modes.omega[i].powi(2);
            let expected = fd[i] / w2;
            let got = springs[s].share;
            assert!(
                (got - expected).abs() <= 1e-6,
                "{name}, spring {}, mode {}: share {got} but finite differences give {expected}",
                m.springs[s].id,
                i + 1
            );
        }
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn shares_are_the_eigenvalue_derivatives() {
    for (name, text) in [
        ("stiff joint", STIFF_JOINT),
        ("light and heavy", LIGHT_AND_HEAVY),
        ("huge stiffness", HUGE_STIFFNESS),
    ] {
        check_against_finite_differences(name, &model(text));
    }
    for slug in [
        "paper-block-damper",
        "car-bounce-pitch",
        "engine-mount",
        "five-body-chain",
    ] {
        let (_, m, _) = builtin(slug);
        check_against_finite_differences(slug, &m);
    }
}

/// The two-DOF absorber (main mass m₁ on k₁, absorber m₂ on k₂, both vertical):
/// `K = [[k₁+k₂, −k₂], [−k₂, k₂]]`, `M = diag(m₁, m₂)`. Its eigenvalues solve
/// `m₁m₂λ² − (m₁k₂ + m₂(k₁+k₂))λ + k₁k₂ = 0`; the second row of `(K − λM)φ = 0` gives the
/// shape `φ = (1, r)` with `r = k₂/(k₂ − λm₂)`. The strain energies are `k₁` (main spring) and
/// `k₂(r − 1)²` (absorber spring), the kinetic ones `m₁` and `m₂r²`. With the absorber tuned to
/// the main mass (k₂/m₂ = k₁/m₁ = 400 s⁻², μ = 0.05) λ = 320 and 500, r = 5 and −4, and the
/// shares are the ninths 5/9, 4/9 (mode 1) and 4/9, 5/9 (mode 2).
#[wasm_bindgen_test(unsupported = test)]
fn two_dof_absorber_closed_form() {
    let (_, m, a) = builtin("two-dof-absorber");
    let e = Energy::new(&m, &a.assembly, &a.modes);
    let (m1, m2, k1, k2): (f64, f64, f64, f64) = (10.0, 0.5, 4000.0, 200.0);
    let (qa, qb, qc) = (m1 * m2, -(m1 * k2 + m2 * (k1 + k2)), k1 * k2);
    let root = (qb * qb - 4.0 * qa * qc).sqrt();
    let lambdas = [(-qb - root) / (2.0 * qa), (-qb + root) / (2.0 * qa)];
    assert_close(lambdas[0], 320.0, 1e-12);
    assert_close(lambdas[1], 500.0, 1e-12);
    let spring_ids: Vec<&str> = m.springs.iter().map(|s| s.id.as_str()).collect();
    assert_eq!(spring_ids, ["main-spring", "absorber-spring"]);
    for (i, lambda) in lambdas.into_iter().enumerate() {
        let r = k2 / (k2 - lambda * m2);
        let (u1, u2) = (k1, k2 * (r - 1.0) * (r - 1.0));
        let (t1, t2) = (m1, m2 * r * r);
        let springs = e.modes[i].springs.as_ref().unwrap();
        assert_close(springs[0].share, u1 / (u1 + u2), 1e-12);
        assert_close(springs[1].share, u2 / (u1 + u2), 1e-12);
        // A coil's energy is all in its axial stiffness (its frame's x).
        assert_close(springs[1].components[0], springs[1].share, 1e-12);
        let bodies = &e.modes[i].bodies;
        assert_eq!(bodies[0][0], 0.0, "the main mass has no x motion");
        assert_eq!(bodies[0][2], 0.0, "nor rotation");
        assert_close(bodies[0][1], t1 / (t1 + t2), 1e-12);
        assert_close(bodies[1][1], t2 / (t1 + t2), 1e-12);
    }
    let ninths = |mode: usize| -> Vec<f64> {
        e.modes[mode]
            .springs
            .as_ref()
            .unwrap()
            .iter()
            .map(|s| s.share * 9.0)
            .collect()
    };
    for (got, want) in ninths(0).into_iter().zip([5.0, 4.0]) {
        assert_close(got, want, 1e-12);
    }
    for (got, want) in ninths(1).into_iter().zip([4.0, 5.0]) {
        assert_close(got, want, 1e-12);
    }
    assert_eq!(e.modes[0].dominant_spring(), Some(0));
    assert_eq!(e.modes[1].dominant_spring(), Some(1));
}

/// The sensitivity in Hz: `∂f/∂k_s = f · share / 2` per unit of the scale factor, and
/// `∂f/∂k_c` for one stiffness alone, against finite differences of the frequency; the
/// ranking puts the largest share first.
#[wasm_bindgen_test(unsupported = test)]
fn sensitivities_in_hertz() {
    let (_, m, a) = builtin("paper-block-damper");
    let e = Energy::new(&m, &a.assembly, &a.modes);
    let frequency = |m: &Model| -> Vec<f64> {
        let asm = Assembly::new(m);
        Modes::undamped(&asm).unwrap().frequencies_hz()
    };
    let h = 1e-6;
    for i in 0..a.modes.len() {
        let ranking = e.sensitivities(i);
        assert_eq!(ranking.len(), m.springs.len());
        assert!(ranking.windows(2).all(|w| w[0].share >= w[1].share));
        assert_eq!(Some(ranking[0].spring), e.modes[i].dominant_spring());
        for sens in &ranking {
            let s = sens.spring;
            let (mut up, mut down) = (m.clone(), m.clone());
            for c in 0..3 {
                up.springs[s].values[c] *= 1.0 + h;
                down.springs[s].values[c] *= 1.0 - h;
            }
            let df = (frequency(&up)[i] - frequency(&down)[i]) / (2.0 * h);
            assert!(
                (df - sens.hz_per_factor).abs() <= 1e-6 * a.modes.frequency_hz(i),
                "mode {}, spring {s}: {df} vs {}",
                i + 1,
                sens.hz_per_factor
            );
            for c in 0..3 {
                let k = m.springs[s].values[c];
                // One stiffness alone: a relative step, or from 0 an absolute one (adding it).
                let step = if k > 0.0 { k * h } else { 1e-3 };
                let (mut up, mut down) = (m.clone(), m.clone());
                up.springs[s].values[c] += step;
                down.springs[s].values[c] = (k - step).max(0.0);
                let span = up.springs[s].values[c] - down.springs[s].values[c];
                let df = (frequency(&up)[i] - frequency(&down)[i]) / span;
                let expected = sens.hz_per_stiffness[c];
                // The differences resolve f to rounding: a hundred ε·f over the span.
                let floor = 100.0 * f64::EPSILON * a.modes.frequency_hz(i) / span;
                assert!(
                    (df - expected).abs() <= 1e-5 * expected.abs() + floor,
                    "mode {}, spring {s}, component {c}: {df} vs {expected}",
                    i + 1
                );
            }
        }
    }
    // Mode 1 sways and rocks the block on its bushings; the vertical damper takes no part
    // (by symmetry), and its spring no strain: stiffening it does not move that frequency.
    for s in e.sensitivities(0) {
        let name = &m.springs[s.spring].id;
        if name == "damper-spring" {
            assert!(
                s.hz_per_factor.abs() <= 1e-12,
                "{name}: {}",
                s.hz_per_factor
            );
        } else {
            assert!(s.hz_per_factor > 0.1, "{name}: {}", s.hz_per_factor);
        }
    }
}

/// A repeated frequency: a disc on one isotropic bushing at its centre has equal x and y
/// frequencies, and any basis of that plane is a pair of modes. The shares reported do not
/// depend on the basis: x and y hold half the kinetic energy each, whichever way the solver
/// turned its two shapes, and turning the bushing's frame changes nothing.
#[wasm_bindgen_test(unsupported = test)]
fn repeated_frequency_shares_do_not_depend_on_the_basis() {
    for angle in [0.0, 17.0, 45.0, 123.0] {
        let text = format!(
            r#"{{"format": "damperlab-model", "version": 1,
            "bodies": [{{"id": "disc", "mass": 3.0, "position": [0.1, 0.2], "shape": {{"circle": 0.1}}}}],
            "springs": [{{"id": "hub", "kind": "bushing", "from": "ground", "to": "disc", "at": [0.1, 0.2], "angle_deg": {angle}, "kx": 3000, "ky": 3000, "kr": 2}},
                        {{"id": "tie", "kind": "bushing", "from": "ground", "to": "disc", "at": [0.1, 0.2], "kx": 500, "ky": 500, "kr": 1}}]}}"#
        );
        let m = model(&text);
        let (a, e) = energy_of(&m);
        let f = a.modes.frequencies_hz();
        let translation: Vec<usize> = (0..3)
            .filter(|&i| (f[i] - (3500.0f64 / 3.0).sqrt() / TAU).abs() < 1e-9)
            .collect();
        assert_eq!(translation.len(), 2, "angle {angle}: {f:?}");
        for &i in &translation {
            let mode = &e.modes[i];
            assert!(mode.is_repeated());
            assert_eq!(mode.group, translation[0]..translation[1] + 1);
            assert_close(mode.bodies[0][0], 0.5, 1e-9);
            assert_close(mode.bodies[0][1], 0.5, 1e-9);
            assert!(mode.bodies[0][2] < 1e-12);
            let springs = mode.springs.as_ref().unwrap();
            assert_close(springs[0].share, 3000.0 / 3500.0, 1e-9);
            assert_close(springs[1].share, 500.0 / 3500.0, 1e-9);
        }
    }
}

/// One mode's energy on its own (what a view of the animated mode, or one row of the frequency
/// table, computes) is exactly the whole model's entry for that mode: same shares to the bit,
/// same group, for simple and repeated frequencies and rigid-body modes; nothing past the end.
#[wasm_bindgen_test(unsupported = test)]
fn one_mode_alone_is_its_entry_of_the_whole() {
    let mut list = models_under_test();
    list.push((
        "repeated".to_owned(),
        model(
            r#"{"format": "damperlab-model", "version": 1,
            "bodies": [{"id": "disc", "mass": 3.0, "position": [0.1, 0.2], "shape": {"circle": 0.1}}],
            "springs": [{"id": "hub", "kind": "bushing", "from": "ground", "to": "disc", "at": [0.1, 0.2], "angle_deg": 17, "kx": 3000, "ky": 3000, "kr": 2},
                        {"id": "tie", "kind": "bushing", "from": "ground", "to": "disc", "at": [0.1, 0.2], "kx": 500, "ky": 500, "kr": 1}]}"#,
        ),
    ));
    let (mut repeated, mut rigid) = (0, 0);
    for (name, m) in list {
        let (a, e) = energy_of(&m);
        for (i, whole) in e.modes.iter().enumerate() {
            let alone = mode_energy(&m, &a.assembly, &a.modes, i);
            assert_eq!(alone.as_ref(), Some(whole), "{name}, mode {}", i + 1);
            assert_eq!(
                mode_springs(&a.assembly, &a.modes, i),
                whole.springs,
                "{name}, mode {}",
                i + 1
            );
            repeated += usize::from(whole.is_repeated());
            rigid += usize::from(a.modes.rigid[i]);
        }
        let past = a.modes.len();
        assert_eq!(mode_energy(&m, &a.assembly, &a.modes, past), None, "{name}");
        assert_eq!(mode_springs(&a.assembly, &a.modes, past), None, "{name}");
    }
    assert!(
        repeated >= 2 && rigid >= 1,
        "the models cover repeated frequencies ({repeated}) and rigid-body modes ({rigid})"
    );
}

/// The paper's sizing estimate on Rao's car (guided in y and rz, m = 1000 kg, J = 810 kg·m²,
/// front coil 18 kN/m at x = +1 m, rear 22 kN/m at x = −1.5 m; vertical coils move only in y):
/// K_yy = 18000 + 22000 = 40000 N/m, K_θθ = 18000·1² + 22000·1.5² = 67500 N·m/rad,
/// K_yθ = 18000·1 − 22000·1.5 = −15000 N. Bounce √(40000/1000)/2π = 1.0066 Hz, pitch
/// √(67500/810)/2π = 1.4529 Hz, between the coupled 0.9325 and 1.5015 Hz; the coupling is
/// 15000/√(40000·67500) = 0.2887.
#[wasm_bindgen_test(unsupported = test)]
fn uncoupled_estimates_on_the_car() {
    let (_, _, a) = builtin("car-bounce-pitch");
    let u = uncoupled(&a.assembly);
    assert_eq!(u.len(), 2);
    assert_eq!(u[0].name, "car.y");
    assert_eq!(u[1].name, "car.rz");
    let (m, j) = (1000.0, 810.0);
    let k_yy = 18000.0 + 22000.0;
    let k_tt = 18000.0 * 1.0f64.powi(2) + 22000.0 * 1.5f64.powi(2);
    let k_yt: f64 = 18000.0 * 1.0 - 22000.0 * 1.5;
    assert_close(a.assembly.stiffness[(0, 0)], k_yy, 1e-12);
    assert_close(a.assembly.stiffness[(1, 1)], k_tt, 1e-12);
    assert_close(u[0].frequency_hz, (k_yy / m).sqrt() / TAU, 1e-12);
    assert_close(u[1].frequency_hz, (k_tt / j).sqrt() / TAU, 1e-12);
    assert_close(u[0].frequency_hz, 1.00658, 1e-5);
    assert_close(u[1].frequency_hz, 1.45288, 1e-5);
    let coupling = k_yt.abs() / (k_yy * k_tt).sqrt();
    assert_eq!(u[0].coupling.unwrap().0, 1);
    assert_eq!(u[1].coupling.unwrap().0, 0);
    assert_close(u[0].coupling.unwrap().1, coupling, 1e-12);
    let f = a.modes.frequencies_hz();
    assert!(
        f[0] < u[0].frequency_hz && u[1].frequency_hz < f[1],
        "{f:?}"
    );
}

/// On every model: the estimates' ω² are the diagonal of `M^{-1/2} K M^{-1/2}`, so they lie
/// between the smallest and largest coupled ω² and sum to the same trace.
#[wasm_bindgen_test(unsupported = test)]
fn uncoupled_estimates_bracket_and_sum_like_the_modes() {
    for (name, m) in models_under_test() {
        let a = Analysis::new(&m).unwrap();
        let u = uncoupled(&a.assembly);
        let w2: Vec<f64> = a.modes.omega.iter().map(|w| w * w).collect();
        let lambda_max = w2.last().copied().unwrap();
        let estimates: Vec<f64> = u.iter().map(|d| (d.frequency_hz * TAU).powi(2)).collect();
        let tol = 1e-12 * lambda_max;
        for e in &estimates {
            assert!(
                *e >= w2[0] - tol && *e <= lambda_max + tol,
                "{name}: {e} outside {w2:?}"
            );
        }
        let (trace, sum): (f64, f64) = (estimates.iter().sum(), w2.iter().sum());
        assert!(
            (trace - sum).abs() <= 1e-10 * lambda_max,
            "{name}: {trace} vs {sum}"
        );
        for d in &u {
            if let Some((_, c)) = d.coupling {
                assert!((0.0..=1.0 + 1e-12).contains(&c), "{name}: coupling {c}");
            }
        }
    }
}

/// The joint of the nine-decade model holds a tiny but positive share of each soft mode and
/// nearly all of each stiff one; the soft mounts take the rest.
#[wasm_bindgen_test(unsupported = test)]
fn a_very_stiff_joint_barely_deforms_in_the_soft_modes() {
    let m = model(VERY_STIFF_JOINT);
    let (a, e) = energy_of(&m);
    let lambda_max = a.modes.omega.last().unwrap().powi(2);
    for (i, mode) in e.modes.iter().enumerate() {
        let joint = mode.springs.as_ref().unwrap()[0].share;
        if a.modes.omega[i].powi(2) < 1e-6 * lambda_max {
            assert!(joint > 0.0 && joint < 1e-6, "mode {}: {joint}", i + 1);
        } else {
            assert!(joint > 0.999, "mode {}: {joint}", i + 1);
        }
    }
}

/// A 1 kg frame held by a 100 N/m mount in x and a 400 N/m mount in y, with a 1 g sensor bolted
/// on at 1e12 N/m: its two soft modes (ω² ≈ 99.9 and 399.6) are one spring's each, whatever
/// the joint's 1e15 rad²/s² modes above them. (A tolerance against the largest ω² grouped them
/// as one repeated frequency and gave both the average, 20 % and 80 %, and advised stiffening
/// the y mount to raise the x mode.)
#[wasm_bindgen_test(unsupported = test)]
fn soft_modes_beside_a_stiff_joint_keep_their_own_shares() {
    let m = model(
        r#"{"format": "damperlab-model", "version": 1,
            "bodies": [{"id": "frame", "mass": 1.0, "position": [0, 0], "guide": ["x", "y"]},
                       {"id": "sensor", "mass": 0.001, "position": [0, 0.01], "guide": ["x", "y"]}],
            "springs": [{"id": "mount-x", "kind": "coil", "from": "ground", "to": "frame", "from_at": [-0.1, 0], "to_at": [0, 0], "k": 100},
                        {"id": "mount-y", "kind": "coil", "from": "ground", "to": "frame", "from_at": [0, -0.1], "to_at": [0, 0], "k": 400},
                        {"id": "bolt", "kind": "bushing", "from": "frame", "to": "sensor", "at": [0, 0.01], "kx": 1e12, "ky": 1e12}]}"#,
    );
    let (a, e) = energy_of(&m);
    assert_eq!(a.modes.rigid_count(), 0);
    assert_close(a.modes.omega[0].powi(2), 100.0 / 1.001, 1e-9);
    assert_close(a.modes.omega[1].powi(2), 400.0 / 1.001, 1e-9);
    for (i, own) in [(0, 0), (1, 1)] {
        let springs = e.modes[i].springs.as_ref().unwrap();
        assert!(
            springs[own].share > 1.0 - 1e-6,
            "mode {}: {:?}",
            i + 1,
            springs
        );
        assert!(
            springs[1 - own].share < 1e-6,
            "mode {}: {:?}",
            i + 1,
            springs
        );
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn an_axis_aligned_coil_couples_nothing_sideways() {
    // A free body on one vertical coil: no spring resists or couples its sideways motion or
    // its rotation about the coil's line. cos 90° in doubles is 6.1e-17, which used to give
    // K_xy = 122.5e-15 and a "coupling 1" of round-off over round-off.
    let m = model(
        r#"{"format":"damperlab-model","version":1,
        "bodies":[{"id":"b","mass":2.0,"position":[0,0],"shape":{"rect":[0.2,0.1]}}],
        "springs":[{"id":"c","kind":"coil","from":"ground","to":"b","from_at":[0,-0.2],"to_at":[0,-0.05],"k":2000},
                   {"id":"h","kind":"coil","from":"ground","to":"b","from_at":[-0.3,0],"to_at":[-0.1,0],"k":500},
                   {"id":"d","kind":"coil","from":"b","to":"ground","from_at":[0,0.05],"to_at":[0,0.3],"k":100}]}"#,
    );
    let a = Analysis::new(&m).unwrap();
    let k = &a.assembly.stiffness;
    let (x, y, rz) = (0, 1, 2);
    // Exactly: k_x = 500 (the horizontal coil), k_y = 2100, k_xy = 0; the rotation is held by
    // neither (both lines pass through the centre), so K_rz,rz = 0 and K_x,rz = K_y,rz = 0.
    assert_eq!(k[(x, x)], 500.0);
    assert_eq!(k[(y, y)], 2100.0);
    for (i, j) in [(x, y), (x, rz), (y, rz), (rz, rz)] {
        assert_eq!(k[(i, j)], 0.0, "K[{i}][{j}]");
        assert_eq!(k[(j, i)], 0.0, "K[{j}][{i}]");
    }
    let u = uncoupled(&a.assembly);
    assert_eq!(u[x].coupling, None, "{:?}", u[x]);
    assert_eq!(u[y].coupling, None, "{:?}", u[y]);
}

#[wasm_bindgen_test(unsupported = test)]
fn sin_cos_is_exact_at_quarter_turns_and_plain_elsewhere() {
    use damperlab::model::sin_cos;
    for (deg, want) in [
        (0.0, (0.0, 1.0)),
        (90.0, (1.0, 0.0)),
        (180.0, (0.0, -1.0)),
        (270.0, (-1.0, 0.0)),
        (-90.0, (-1.0, 0.0)),
        (360.0, (0.0, 1.0)),
        (450.0, (1.0, 0.0)),
        (-180.0, (0.0, -1.0)),
    ] {
        let (s, c) = sin_cos(f64::to_radians(deg));
        assert_eq!((s, c), want, "{deg}°");
        assert_eq!(s * s + c * c, 1.0);
    }
    assert_eq!(
        sin_cos(1.0f64.atan2(0.0)),
        (1.0, 0.0),
        "atan2 of a vertical coil"
    );
    assert_eq!(sin_cos(0.0f64.atan2(-1.0)), (0.0, -1.0));
    for theta in [
        0.3,
        1.0e-12,
        45f64.to_radians(),
        89.9f64.to_radians(),
        -2.5,
        1e6,
    ] {
        assert_eq!(sin_cos(theta), theta.sin_cos(), "{theta}");
    }
}

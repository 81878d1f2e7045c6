//! Dashpots: the damped poles (state-space eigenvalues), their pairing with the modes, the
//! eigensolvers' fallback and failure, and the modal route with its Woodbury correction held to
//! the direct solve at every frequency.

mod common;

use common::{builtin, model, random_model};
use damperlab::model::C64;
use damperlab::solver::statespace::{self, Budget};
use damperlab::solver::{Analysis, Harmonic, Method, Quantity, SolveError, sweep_frequencies};
use wasm_bindgen_test::wasm_bindgen_test;

/// Uncoupled guided bodies, each on a spring and a dashpot to ground: (mass, k, c) per body.
fn oscillators(list: &[(f64, f64, f64)]) -> String {
    let mut bodies = Vec::new();
    let mut springs = Vec::new();
    let mut dampers = Vec::new();
    for (j, (m, k, c)) in list.iter().enumerate() {
        let x = j as f64;
        bodies.push(format!(
            r#"{{"id": "b{j}", "mass": {m}, "position": [{x}, 0], "guide": ["y"]}}"#
        ));
        springs.push(format!(
            r#"{{"id": "k{j}", "kind": "bushing", "from": "ground", "to": "b{j}", "at": [{x}, 0], "ky": {k}}}"#
        ));
        dampers.push(format!(
            r#"{{"id": "c{j}", "kind": "bushing", "from": "ground", "to": "b{j}", "at": [{x}, 0], "cy": {c}}}"#
        ));
    }
    format!(
        r#"{{"format": "damperlab-model", "version": 1, "bodies": [{}], "springs": [{}], "dampers": [{}],
            "loads": [{{"id": "f", "kind": "force", "body": "b0", "fy": 1}}]}}"#,
        bodies.join(","),
        springs.join(","),
        dampers.join(",")
    )
}

/// Overdamped modes and the pairing of poles to modes: three SDOFs of ω = 10, 15 and 20 rad/s
/// with ζ = c / (2 sqrt(k m)) = 0.05, 3 and 0.02. The middle one does not oscillate (its
/// eigenvalues are real, −ω (ζ ± sqrt(ζ² − 1))); the two pairs go to the outer modes, each with
/// its own ζ and ω_d = ω sqrt(1 − ζ²), although the counts differ.
#[wasm_bindgen_test(unsupported = test)]
fn overdamped_mode_and_pairing() {
    let specs = [(1.0, 100.0, 1.0), (2.0, 450.0, 180.0), (1.0, 400.0, 0.8)];
    let m = model(&oscillators(&specs));
    let a = Analysis::new(&m).unwrap();
    let poles = a.poles.as_ref().unwrap();
    assert_eq!(poles.coupled, vec![0, 1, 2]);
    assert_eq!(poles.overdamped, vec![1]);
    assert_eq!(poles.oscillating.len(), 2);
    let expected = [(10.0, 0.05), (15.0, 3.0), (20.0, 0.02)];
    for (i, &(w, zeta)) in expected.iter().enumerate() {
        assert!((a.modes.omega[i] - w).abs() < 1e-12 * w);
        let d = a.modes.damping[i];
        if zeta >= 1.0 {
            assert!(
                d.overdamped && d.ratio.is_none() && d.damped_omega.is_none(),
                "{d:?}"
            );
        } else {
            assert!(!d.overdamped);
            assert!((d.ratio.unwrap() - zeta).abs() < 1e-12, "{d:?}");
            let wd = w * (1.0 - zeta * zeta).sqrt();
            assert!((d.damped_omega.unwrap() - wd).abs() < 1e-12 * w, "{d:?}");
        }
    }
    let mut real = poles.real.clone();
    real.sort_by(f64::total_cmp);
    let s = (9.0f64 - 1.0).sqrt();
    for (got, want) in real.iter().zip([-15.0 * (3.0 + s), -15.0 * (3.0 - s)]) {
        assert!((got - want).abs() < 1e-10 * want.abs(), "{got} vs {want}");
    }
}

/// A light mode beside a heavily damped one keeps its damping: SDOFs of 1 kg on 1 N/m with
/// 2e-5 N·s/m (ζ = 1e-5 exactly) and of 1 kg on 1e12 N/m with 1e10 N·s/m (overdamped). The
/// state matrix's largest entry is 1e10, so a real part below a few N ε of it, 1e-5 here, is
/// not rounding for a root known to its own size (it was read as ζ = 0).
#[wasm_bindgen_test(unsupported = test)]
fn a_light_mode_beside_a_heavily_damped_one_keeps_its_damping() {
    let m = model(&oscillators(&[(1.0, 1.0, 2e-5), (1.0, 1e12, 1e10)]));
    let a = Analysis::new(&m).unwrap();
    let d = a.modes.damping[0];
    let zeta = d.ratio.expect("the light mode oscillates");
    assert!((zeta - 1e-5).abs() < 1e-9 * 1e-5, "ζ {zeta}");
    assert!((d.damped_omega.unwrap() - (1.0f64 - 1e-10).sqrt()).abs() < 1e-14);
    assert!(a.modes.damping[1].overdamped);
    // The stiff body's real poles: −c/m (1 ± sqrt(1 − 4km/c²)) / 2.
    let mut real = a.poles.as_ref().unwrap().real.clone();
    real.sort_by(f64::total_cmp);
    let s = (1.0f64 - 4e12 / 1e20).sqrt();
    for (got, want) in real
        .iter()
        .zip([-0.5e10 * (1.0 + s), -2.0 * 1e12 / (1e10 * (1.0 + s))])
    {
        assert!((got - want).abs() < 1e-10 * want.abs(), "{got} vs {want}");
    }
}

/// A locked absorber: a 1e9 N·s/m dashpot across the 400 N/m spring between a 10 kg block
/// (1e4 N/m to ground) and a 0.5 kg mass. The two move as one, at sqrt(1e4 / 10.5) rad/s:
/// one oscillating pair; the other mode is overdamped (real poles near −2.1e9 and −4e-7 1/s),
/// and no real pole is read as an oscillation at 1e-49 Hz (which had taken the pairing).
#[wasm_bindgen_test(unsupported = test)]
fn a_locked_absorber_has_one_oscillating_pair() {
    let m = model(
        r#"{"format": "damperlab-model", "version": 1, "bodies": [
            {"id": "m0", "mass": 10, "position": [0, 0], "guide": ["x"]},
            {"id": "m1", "mass": 0.5, "position": [1, 0], "guide": ["x"]}],
          "springs": [
            {"id": "k0", "kind": "coil", "from": "ground", "to": "m0", "from_at": [-1, 0], "to_at": [0, 0], "k": 1e4},
            {"id": "k1", "kind": "coil", "from": "m0", "to": "m1", "from_at": [0, 0], "to_at": [1, 0], "k": 400}],
          "dampers": [
            {"id": "c0", "kind": "coil", "from": "m0", "to": "m1", "from_at": [0, 0], "to_at": [1, 0], "c": 1e9}]}"#,
    );
    let a = Analysis::new(&m).unwrap();
    let poles = a.poles.as_ref().unwrap();
    assert_eq!(poles.oscillating.len(), 1, "{:?}", poles.oscillating);
    let locked = (1e4f64 / 10.5).sqrt();
    assert!((poles.oscillating[0].omega_n - locked).abs() < 1e-6 * locked);
    assert_eq!(poles.real.len(), 2);
    assert_eq!(poles.overdamped.len(), 1);
    let oscillating = a
        .modes
        .damping
        .iter()
        .filter(|d| d.damped_omega.is_some())
        .count();
    assert_eq!(oscillating, 1);
}

/// A dashpot that no motion of a mode deforms leaves that mode's ζ at exactly 0, not the
/// rounding of its shape (8.8e-35 before): a block on a vertical coil and two bushings, and a
/// free body hung from its top centre by a vertical dashpot, which the block's sway and
/// rocking (no vertical motion at x = 0) do not stretch. Its bounce is damped, at the ζ of the
/// pole of (m1 s² + c s + k)(m2 s + c) − c² s = 0 near i ω.
#[wasm_bindgen_test(unsupported = test)]
fn a_mode_no_dashpot_deforms_is_undamped_exactly() {
    let m = model(
        r#"{"format": "damperlab-model", "version": 1,
        "bodies": [
          {"id": "block", "mass": 6.0, "position": [0, 0], "shape": {"rect": [0.4, 0.2]}},
          {"id": "free", "mass": 0.3, "position": [0, 0.18], "shape": {"rect": [0.1, 0.04]}}],
        "springs": [
          {"id": "coil", "kind": "coil", "from": "block", "to": "ground", "from_at": [0, -0.1], "to_at": [0, -0.2], "k": 1000},
          {"id": "left", "kind": "bushing", "from": "ground", "to": "block", "at": [-0.2, -0.1], "kx": 1e4, "ky": 1e4},
          {"id": "right", "kind": "bushing", "from": "ground", "to": "block", "at": [0.2, -0.1], "kx": 1e4, "ky": 1e4}],
        "dampers": [{"id": "d", "kind": "coil", "from": "block", "to": "free", "from_at": [0, 0.1], "to_at": [0, 0.16], "c": 10}]}"#,
    );
    let a = Analysis::new(&m).unwrap();
    let (m1, m2, k, c): (f64, f64, f64, f64) = (6.0, 0.3, 21000.0, 10.0);
    let mut bounce = 0;
    for i in 0..a.modes.len() {
        if a.modes.rigid[i] {
            continue;
        }
        let d = a.modes.damping[i];
        let w = a.modes.omega[i];
        if (w - (k / m1).sqrt()).abs() < 1e-6 * w {
            // Newton on the cubic from i ω.
            let p = |s: C64| (s * s * m1 + s * c + k) * (s * m2 + c) - s * (c * c);
            let dp =
                |s: C64| (s * 2.0 * m1 + c) * (s * m2 + c) + (s * s * m1 + s * c + k) * m2 - c * c;
            let mut s = C64::new(0.0, w);
            for _ in 0..50 {
                s -= p(s) / dp(s);
            }
            let zeta = -s.re / s.norm();
            assert!(
                (d.ratio.unwrap() - zeta).abs() < 1e-9 * zeta,
                "{d:?} vs ζ = {zeta}"
            );
            bounce += 1;
        } else {
            assert_eq!(d.ratio, Some(0.0), "mode {} at {w} rad/s: {d:?}", i + 1);
        }
    }
    assert_eq!(bounce, 1);
}

/// With no QR iterations allowed, the EISPACK-style solver gives up on the absorber's 4 × 4
/// state matrix and nalgebra's Schur takes over with the same eigenvalues; with neither, the
/// analysis says the damped modes did not converge — while the response, which does not need
/// them, is still computed.
#[wasm_bindgen_test(unsupported = test)]
fn fallback_and_non_convergence() {
    let (_, m, reference) = builtin("den-hartog-absorber");
    let reference = reference.poles.unwrap();
    let schur_only = Budget {
        hqr_iterations: 0,
        schur_iterations_per_row: 300,
    };
    let none = Budget {
        hqr_iterations: 0,
        schur_iterations_per_row: 0,
    };
    let a = Analysis::for_response(&m).unwrap();
    let all: Vec<usize> = (0..a.modes.len()).collect();
    let state = statespace::state_eigenvalues(&a.assembly, &a.modes, &all).unwrap();
    let size = state.len();
    assert_eq!(size, 4);
    let poles = statespace::with_budget(schur_only, || {
        statespace::damped_poles(&a.assembly, &a.modes)
    })
    .unwrap();
    assert_eq!(poles.coupled, reference.coupled);
    for (p, q) in poles.oscillating.iter().zip(&reference.oscillating) {
        assert!(
            (p.omega_n - q.omega_n).abs() < 1e-10 * q.omega_n,
            "{p:?} vs {q:?}"
        );
        assert!((p.zeta - q.zeta).abs() < 1e-10, "{p:?} vs {q:?}");
        assert_eq!(p.mode, q.mode);
    }
    let e = statespace::with_budget(none, || Analysis::new(&m)).unwrap_err();
    assert_eq!(
        e,
        SolveError::NoConvergence {
            what: "the damped modes"
        }
    );
    assert_eq!(
        e.to_string(),
        "the eigenvalue solver did not converge while computing the damped modes"
    );
    // The default budget is back afterwards.
    assert!(Analysis::new(&m).is_ok());
    statespace::with_budget(none, || {
        let mut fast = Analysis::for_response(&m).unwrap();
        let r = fast.response_at(&m, None, &[1.0, 3.0], Quantity::Displacement, Method::Auto);
        assert!(r.values.iter().flatten().all(|v| v.is_some()));
        assert!(fast.complete().is_err());
        // Without poles the sweep is refined around the undamped modes, and still computed.
        let sweep = fast.sweep(&m, None, Quantity::Displacement, Method::Auto);
        assert!(sweep.frequencies_hz.len() >= m.sweep.points);
    });
    // The same matrices through the public entry point.
    let matrix =
        nalgebra::DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, -6.0, -11.0, -6.0]);
    let e = statespace::matrix_eigenvalues(matrix.clone(), none).unwrap_err();
    assert!(matches!(e, SolveError::NoConvergence { .. }));
    let mut roots: Vec<f64> = statespace::matrix_eigenvalues(matrix, schur_only)
        .unwrap()
        .iter()
        .map(|c| c.re)
        .collect();
    roots.sort_by(f64::total_cmp);
    for (got, want) in roots.iter().zip([-3.0, -2.0, -1.0]) {
        assert!((got - want).abs() < 1e-10, "{got}");
    }
}

fn dashpot_models() -> Vec<(String, damperlab::model::Model)> {
    let mut list = Vec::new();
    list.push((
        "den-hartog-absorber".to_owned(),
        builtin("den-hartog-absorber").1,
    ));
    let dh = damperlab::catalog::get("den-hartog-absorber").unwrap().json;
    for c in [30.0, 300.0, 1e5] {
        list.push((
            format!("absorber c = {c}"),
            model(&dh.replace("\"c\": 2.5453451610707085", &format!("\"c\": {c:e}"))),
        ));
    }
    list.push((
        "chain of 10 with dashpots".to_owned(),
        damperlab::model::Model::check(&damperlab::catalog::generated_chain(10, true)).unwrap(),
    ));
    for seed in 0..6 {
        list.push((
            format!("random #{seed}"),
            model(&random_model(300 + seed, 2 + seed as usize % 3, true, true)),
        ));
    }
    list
}

/// The single-frequency modal solve (decoupled modes, then the Woodbury correction) equals the
/// direct solve at every frequency of the refined sweep — through the peaks and the poles, not
/// only as ω → 0 — and the batched sweep equals it too.
#[wasm_bindgen_test(unsupported = test)]
fn woodbury_equals_direct_at_every_frequency() {
    for (name, m) in dashpot_models() {
        let a = Analysis::new(&m).unwrap();
        let freqs = sweep_frequencies(&m.sweep, &a.modes, a.poles.as_ref());
        let modal = Harmonic::new(&a.assembly, &a.modes, Method::Modal);
        let direct = Harmonic::new(&a.assembly, &a.modes, Method::Direct);
        let ex = a.assembly.harmonic_forces(&m);
        let swept = a.response_at(&m, None, &freqs, Quantity::Displacement, Method::Modal);
        let n = a.assembly.len();
        let scale: Vec<f64> = (0..n)
            .map(|k| {
                swept.values[k]
                    .iter()
                    .flatten()
                    .map(|c| c.norm())
                    .fold(0.0, f64::max)
            })
            .collect();
        for (col, &hz) in freqs.iter().enumerate() {
            let w = hz * std::f64::consts::TAU;
            let f = ex.at(w);
            let xm = modal.solve(w, &f);
            let xd = direct.solve(w, &f);
            // The direct solve's own error, ε κ(Z) |X| with κ ≈ ‖Z‖ ‖X‖/‖F‖: it dominates
            // beside a dashpot of 1e5 N·s/m (‖Z‖ ≈ ωc) at a peak.
            let z_norm = (0..n)
                .map(|i| {
                    (0..n)
                        .map(|j| {
                            let m = if i == j { a.assembly.mass[i] } else { 0.0 };
                            C64::new(
                                a.assembly.stiffness[(i, j)] - w * w * m,
                                w * a.assembly.damping[(i, j)],
                            )
                            .norm()
                        })
                        .sum::<f64>()
                })
                .fold(0.0, f64::max);
            let x_norm = xd.x.iter().map(|c| c.norm()).fold(0.0, f64::max);
            let f_norm = f.iter().map(|c| c.norm()).fold(0.0, f64::max);
            let conditioning = 1e3 * f64::EPSILON * z_norm * x_norm / f_norm;
            #[allow(clippy::needless_range_loop)] // k indexes the DOFs of three results
            for k in 0..n {
                let (ym, yd) = (xm.dof(k, &a.modes), xd.dof(k, &a.modes));
                let (ym, yd) = match (ym, yd) {
                    (Some(x), Some(y)) => (x, y),
                    other => panic!("{name} at {hz} Hz, DOF {k}: {other:?}"),
                };
                let tol = 1e-9 * scale[k] + 1e-9 * yd.norm() + conditioning * x_norm;
                assert!(
                    (ym - yd).norm() <= tol,
                    "{name} at {hz} Hz, DOF {k}: modal {ym} vs direct {yd}"
                );
                let ys: C64 = swept.values[k][col].unwrap();
                assert!(
                    (ys - ym).norm() <= 1e-10 * scale[k] + 1e-10 * ym.norm(),
                    "{name} at {hz} Hz: batched {ys} vs single {ym}"
                );
            }
        }
    }
}

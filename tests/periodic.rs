//! Periodic excitation: static part, harmonics, near-resonance report.

mod common;

use std::f64::consts::TAU;

use common::{builtin, model};
use damperlab::model::C64;
use damperlab::solver::{Analysis, SolveError, periodic_response};
use wasm_bindgen_test::wasm_bindgen_test;

const SDOF: &str = r#"{"format": "damperlab-model", "version": 1,
    "bodies": [{"id": "m", "mass": 2.0, "position": [0, 0], "guide": ["y"]}],
    "springs": [{"id": "k", "kind": "bushing", "from": "ground", "to": "m", "at": [0, 0], "ky": 800}],
    "rayleigh": {"alpha": 0.4},
    "loads": [{"id": "p", "kind": "periodic", "body": "m", "base_hz": 1.5,
               "harmonics": [{"order": 0, "fy": -19.6}, {"order": 1, "fy": 5.0},
                             {"order": 3, "fy": 2.0, "phase_deg": 45}]}]}"#;

/// x(t) = f₀/k + Σ Re(F_n e^{i n ω t} / (k − m (nω)² + i nω c)) for an SDOF.
#[wasm_bindgen_test(unsupported = test)]
fn sdof_periodic_closed_form() {
    let m = model(SDOF);
    let a = Analysis::new(&m).unwrap();
    let p = periodic_response(&m, &a.assembly, &a.modes, a.poles.as_ref().unwrap(), 50).unwrap();
    let (mass, k, c) = (2.0, 800.0, 0.4 * 2.0);
    assert!((p.static_part[0] - (-19.6 / k)).abs() < 1e-15);
    let w0 = 1.5 * TAU;
    let h = |n: f64| C64::new(1.0, 0.0) / C64::new(k - mass * (n * w0).powi(2), n * w0 * c);
    let x1 = h(1.0) * 5.0;
    let x3 = h(3.0) * C64::from_polar(2.0, 45f64.to_radians());
    assert_eq!(
        p.harmonics.iter().map(|h| h.order).collect::<Vec<_>>(),
        vec![1, 3]
    );
    assert!((p.harmonics[0].x[0].unwrap() - x1).norm() < 1e-15);
    assert!((p.harmonics[1].x[0].unwrap() - x3).norm() < 1e-15);
    let samples = p.samples[0].as_ref().unwrap();
    for (t, v) in p.times.iter().zip(samples) {
        let expected = -19.6 / k
            + (x1 * C64::from_polar(1.0, w0 * t)).re
            + (x3 * C64::from_polar(1.0, 3.0 * w0 * t)).re;
        assert!((v - expected).abs() < 1e-14);
    }
    assert!((p.times[1] - 1.0 / (1.5 * 50.0)).abs() < 1e-15);
    // f_n = sqrt(400)/2π = 3.183 Hz: order 2 would be at 3.0 Hz (absent); none within ±5 %.
    assert!(p.near_resonance.is_empty());
}

/// The engine's second order (30 Hz) lies within 5 % of its bounce mode and is reported. The
/// mounts are mirror images about the engine's vertical axis, so bounce is decoupled and, from
/// each mount's stiffness along its 45° axes, `k_y = kx sin² 45° + ky cos² 45° = (kx + ky)/2`:
/// ω² = 2 · (1e6 + 3.1e6)/2 / 120 kg, f = 29.418 Hz.
#[wasm_bindgen_test(unsupported = test)]
fn engine_second_order_near_bounce() {
    let (_, m, a) = builtin("engine-mount");
    let p = periodic_response(&m, &a.assembly, &a.modes, a.poles.as_ref().unwrap(), 64).unwrap();
    let bounce_hz = (2.0 * (1e6 + 3.1e6) / 2.0 / 120.0f64).sqrt() / TAU;
    assert_eq!(p.near_resonance.len(), 1, "{:?}", p.near_resonance);
    let n = p.near_resonance[0];
    assert_eq!(n.order, 2);
    assert_eq!(n.frequency_hz, 30.0);
    assert!(
        (n.mode_frequency_hz / bounce_hz - 1.0).abs() < 1e-12,
        "{n:?} vs {bounce_hz}"
    );
    assert!(!n.damped_pole);
    // β = 8e-4: ζ = βω/2.
    assert!((n.damping_ratio - 8e-4 * bounce_hz * TAU / 2.0).abs() < 1e-12);
    // The static part carries the weight: K⁻¹ f₀, checked by K x₀ = f₀.
    let kx = &a.assembly.stiffness * &p.static_part;
    assert!((kx[1] + 1177.2).abs() < 1e-6 && kx[0].abs() < 1e-6);
}

/// The two-DOF absorber with a dashpot c between the masses under a periodic load on the main
/// mass: each harmonic is `X = Z(ω)⁻¹ F` with
/// `Z = [[k1 + k2 − m1ω² + iωc, −k2 − iωc], [−k2 − iωc, k2 − m2ω² + iωc]]`, inverted by hand.
fn absorber_periodic(c: f64, base_hz: f64, orders: &[u32]) -> String {
    let harmonics: Vec<String> = orders
        .iter()
        .map(|o| format!(r#"{{"order": {o}, "fy": {}}}"#, 1.0 + *o as f64))
        .collect();
    format!(
        r#"{{"format": "damperlab-model", "version": 1,
            "bodies": [{{"id": "main", "mass": 10, "position": [0, 0], "guide": ["y"]}},
                       {{"id": "abs", "mass": 0.5, "position": [0, 0.2], "guide": ["y"]}}],
            "springs": [{{"id": "k1", "kind": "coil", "from": "ground", "to": "main", "from_at": [0, -0.2], "to_at": [0, 0], "k": 4000}},
                        {{"id": "k2", "kind": "coil", "from": "main", "to": "abs", "from_at": [0, 0], "to_at": [0, 0.2], "k": 181.4}}],
            "dampers": [{{"id": "c", "kind": "coil", "from": "main", "to": "abs", "from_at": [0.01, 0], "to_at": [0.01, 0.2], "c": {c:e}}}],
            "loads": [{{"id": "p", "kind": "periodic", "body": "main", "base_hz": {base_hz}, "harmonics": [{}]}}]}}"#,
        harmonics.join(", ")
    )
}

#[wasm_bindgen_test(unsupported = test)]
fn periodic_with_a_dashpot_closed_form() {
    let (m1, m2, k1, k2) = (10.0, 0.5, 4000.0, 181.4);
    for c in [0.5, 2.5, 30.0, 300.0] {
        let m = model(&absorber_periodic(c, 1.3, &[1, 2, 3]));
        let a = Analysis::new(&m).unwrap();
        let p =
            periodic_response(&m, &a.assembly, &a.modes, a.poles.as_ref().unwrap(), 16).unwrap();
        for h in &p.harmonics {
            let w = h.frequency_hz * TAU;
            let iwc = C64::new(0.0, w * c);
            let z11 = C64::new(k1 + k2 - m1 * w * w, 0.0) + iwc;
            let z12 = C64::new(-k2, 0.0) - iwc;
            let z22 = C64::new(k2 - m2 * w * w, 0.0) + iwc;
            let det = z11 * z22 - z12 * z12;
            let f = 1.0 + h.order as f64;
            let x1 = z22 * f / det;
            let x2 = -z12 * f / det;
            for (got, want) in [(h.x[0].unwrap(), x1), (h.x[1].unwrap(), x2)] {
                assert!(
                    (got - want).norm() <= 1e-12 * want.norm(),
                    "c = {c}, order {}: {got} vs {want}",
                    h.order
                );
            }
        }
    }
}

/// With dashpots the warnings follow the damped poles. Locked by c = 300 N·s/m, the absorber
/// and main mass resonate together at sqrt((k1)/(m1 + m2))/2π = 3.106 Hz, not at the undamped
/// 2.778 and 3.473 Hz: a harmonic at 3.1 Hz is warned about (it was not), harmonics at the
/// undamped frequencies are not. With a light dashpot the poles sit at the undamped
/// frequencies, and so do the warnings.
#[wasm_bindgen_test(unsupported = test)]
fn near_resonance_with_dashpots() {
    let locked_hz = (4000.0f64 / 10.5).sqrt() / TAU;
    let m = model(&absorber_periodic(300.0, 3.1, &[1]));
    let a = Analysis::new(&m).unwrap();
    let undamped = a.modes.frequencies_hz();
    let p = periodic_response(&m, &a.assembly, &a.modes, a.poles.as_ref().unwrap(), 16).unwrap();
    assert_eq!(p.near_resonance.len(), 1, "{:?}", p.near_resonance);
    let n = p.near_resonance[0];
    assert!(n.damped_pole);
    assert!(
        (n.mode_frequency_hz / locked_hz - 1.0).abs() < 1e-3,
        "{n:?}"
    );
    assert!(n.damping_ratio > 0.0 && n.damping_ratio < 0.01, "{n:?}");
    // The page names the damped resonance and the natural frequency the table lists, which
    // differ here by far more than the ±5 %.
    assert_eq!(n.natural_frequency_hz, a.modes.frequency_hz(n.mode - 1));
    assert!((n.natural_frequency_hz / n.mode_frequency_hz - 1.0).abs() > 0.05);
    let words = &damperlab::draw::periodic::near_resonance_warnings(&p.near_resonance)[0];
    let natural = damperlab::draw::format::sig(n.natural_frequency_hz, 4);
    assert!(
        words.contains("resonance as the dashpots damp it") && words.contains(&natural),
        "{words}"
    );
    for f in undamped {
        let m = model(&absorber_periodic(300.0, f, &[1]));
        let a = Analysis::new(&m).unwrap();
        let p =
            periodic_response(&m, &a.assembly, &a.modes, a.poles.as_ref().unwrap(), 16).unwrap();
        assert!(
            p.near_resonance.is_empty(),
            "{f} Hz: {:?}",
            p.near_resonance
        );
    }
    // Light dashpot: a warning at each undamped frequency, from a pole there.
    let light = model(&absorber_periodic(0.01, 1.0, &[1]));
    let a = Analysis::new(&light).unwrap();
    for (i, f) in a.modes.frequencies_hz().into_iter().enumerate() {
        let m = model(&absorber_periodic(0.01, f, &[1]));
        let b = Analysis::new(&m).unwrap();
        let p =
            periodic_response(&m, &b.assembly, &b.modes, b.poles.as_ref().unwrap(), 16).unwrap();
        assert_eq!(p.near_resonance.len(), 1, "{f} Hz: {:?}", p.near_resonance);
        assert_eq!(p.near_resonance[0].mode, i + 1);
        assert!(p.near_resonance[0].damped_pole);
        assert!((p.near_resonance[0].mode_frequency_hz / f - 1.0).abs() < 1e-3);
    }
}

/// A static load on a model springs do not hold has no static response.
#[wasm_bindgen_test(unsupported = test)]
fn static_part_needs_a_held_model() {
    let free = SDOF.replace(r#""springs": [{"id": "k", "kind": "bushing", "from": "ground", "to": "m", "at": [0, 0], "ky": 800}],"#, "");
    let m = model(&free);
    let a = Analysis::new(&m).unwrap();
    let e =
        periodic_response(&m, &a.assembly, &a.modes, a.poles.as_ref().unwrap(), 10).unwrap_err();
    assert_eq!(e, SolveError::NotHeld { rigid_modes: 1 });
    assert!(e.to_string().contains("not held: 1 rigid-body mode"), "{e}");
    // Without a static part the harmonics of a free body are fine.
    let m = model(&free.replace(r#"{"order": 0, "fy": -19.6}, "#, ""));
    let a = Analysis::new(&m).unwrap();
    let p = periodic_response(&m, &a.assembly, &a.modes, a.poles.as_ref().unwrap(), 10).unwrap();
    let w = 1.5 * TAU;
    let expected = C64::new(5.0, 0.0) / C64::new(-2.0 * w * w, w * 0.8);
    assert!((p.harmonics[0].x[0].unwrap() - expected).norm() < 1e-15);
}

#[wasm_bindgen_test(unsupported = test)]
fn no_periodic_load() {
    let (_, m, a) = builtin("sdof");
    let e =
        periodic_response(&m, &a.assembly, &a.modes, a.poles.as_ref().unwrap(), 10).unwrap_err();
    assert!(e.to_string().contains("no periodic load"));
}

/// The static part beside a stiff joint: a 1 kg frame on a mount of k (100 down to 1e-5 N/m)
/// with a 1 g sensor bolted on at 1e12 N/m, under its weight. Both sag by exactly −9.81/k
/// (plus the joint's own 1e-12 compliance); the assembled K holds 1e12 + k, in which a k below
/// about 1e-4 is lost, so its factorisation gave 0.1 % wrong at 0.01 N/m and, at 1e-5, refused
/// the model as not held although its modes are all elastic.
#[wasm_bindgen_test(unsupported = test)]
fn static_part_beside_a_stiff_joint() {
    for k in [100.0f64, 0.01, 1e-5] {
        let m = model(&format!(
            r#"{{"format": "damperlab-model", "version": 1,
                "bodies": [{{"id": "frame", "mass": 1.0, "position": [0, 0], "guide": ["y"]}},
                           {{"id": "sensor", "mass": 0.001, "position": [0, 0.01], "guide": ["y"]}}],
                "springs": [{{"id": "mount", "kind": "coil", "from": "ground", "to": "frame", "from_at": [0, -0.1], "to_at": [0, 0], "k": {k:e}}},
                            {{"id": "bolt", "kind": "bushing", "from": "frame", "to": "sensor", "at": [0, 0.01], "ky": 1e12}}],
                "loads": [{{"id": "w", "kind": "periodic", "body": "frame", "base_hz": 1.0,
                            "harmonics": [{{"order": 0, "fy": -9.81}}, {{"order": 1, "fy": 1.0}}]}}]}}"#
        ));
        let a = Analysis::new(&m).unwrap();
        assert_eq!(a.modes.rigid_count(), 0);
        let p = periodic_response(&m, &a.assembly, &a.modes, a.poles.as_ref().unwrap(), 8).unwrap();
        for dof in 0..2 {
            let x = p.static_part[dof];
            let exact = -9.81 / k;
            assert!(
                (x - exact).abs() <= 1e-9 * exact.abs(),
                "k {k:e}, DOF {dof}: {x} vs {exact}"
            );
        }
    }
}

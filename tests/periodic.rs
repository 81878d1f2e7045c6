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
    let p = periodic_response(&m, &a.assembly, &a.modes, 50).unwrap();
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

/// The engine's second order (30 Hz) lies within 5 % of its bounce mode and is reported.
#[wasm_bindgen_test(unsupported = test)]
fn engine_second_order_near_bounce() {
    let (_, m, a) = builtin("engine-mount");
    let p = periodic_response(&m, &a.assembly, &a.modes, 64).unwrap();
    assert_eq!(p.near_resonance.len(), 1, "{:?}", p.near_resonance);
    let n = p.near_resonance[0];
    assert_eq!(n.order, 2);
    assert!((n.frequency_hz / n.mode_frequency_hz - 1.0).abs() <= 0.05);
    // The static part carries the weight: K⁻¹ f₀, checked by K x₀ = f₀.
    let kx = &a.assembly.stiffness * &p.static_part;
    assert!((kx[1] + 1177.2).abs() < 1e-6 && kx[0].abs() < 1e-6);
}

/// A static load on a model springs do not hold has no static response.
#[wasm_bindgen_test(unsupported = test)]
fn static_part_needs_a_held_model() {
    let free = SDOF.replace(r#""springs": [{"id": "k", "kind": "bushing", "from": "ground", "to": "m", "at": [0, 0], "ky": 800}],"#, "");
    let m = model(&free);
    let a = Analysis::new(&m).unwrap();
    let e = periodic_response(&m, &a.assembly, &a.modes, 10).unwrap_err();
    assert_eq!(e, SolveError::NotHeld { rigid_modes: 1 });
    assert!(e.to_string().contains("not held: 1 rigid-body mode"), "{e}");
    // Without a static part the harmonics of a free body are fine.
    let m = model(&free.replace(r#"{"order": 0, "fy": -19.6}, "#, ""));
    let a = Analysis::new(&m).unwrap();
    let p = periodic_response(&m, &a.assembly, &a.modes, 10).unwrap();
    let w = 1.5 * TAU;
    let expected = C64::new(5.0, 0.0) / C64::new(-2.0 * w * w, w * 0.8);
    assert!((p.harmonics[0].x[0].unwrap() - expected).norm() < 1e-15);
}

#[wasm_bindgen_test(unsupported = test)]
fn no_periodic_load() {
    let (_, m, a) = builtin("sdof");
    let e = periodic_response(&m, &a.assembly, &a.modes, 10).unwrap_err();
    assert!(e.to_string().contains("no periodic load"));
}

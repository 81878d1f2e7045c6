//! Sweeps: refinement finds true peaks; undamped resonances are flagged, never NaN.

mod common;

use std::f64::consts::TAU;

use common::{builtin, model};
use damperlab::solver::{Analysis, Method, Quantity, sweep_frequencies};
use wasm_bindgen_test::wasm_bindgen_test;

/// SDOF with ζ = 2 %: the sampled peak equals the closed-form maximum
/// |X|max = (F/k) / (2ζ sqrt(1 − ζ²)) at f_n sqrt(1 − 2ζ²), although the even grid is coarse.
#[wasm_bindgen_test(unsupported = test)]
fn damped_peak_at_true_height() {
    let (_, mut m, a) = builtin("sdof");
    m.sweep.points = 40; // 0.2 Hz apart: far coarser than the 0.13 Hz wide peak
    let r = a.sweep(&m, None, Quantity::Displacement, Method::Auto);
    let peak = r.values[0]
        .iter()
        .map(|v| v.unwrap().norm())
        .fold(0.0, f64::max);
    let zeta: f64 = 0.02;
    let exact = (10.0 / 4000.0) / (2.0 * zeta * (1.0 - zeta * zeta).sqrt());
    assert!(
        (peak / exact - 1.0).abs() < 1e-9,
        "sampled peak {peak}, exact {exact}"
    );
    // Without refinement the same grid misses it badly.
    let coarse = a.response_at(
        &m,
        None,
        &damperlab::solver::base_grid(&m.sweep),
        Quantity::Displacement,
        Method::Auto,
    );
    let coarse_peak = coarse.values[0]
        .iter()
        .map(|v| v.unwrap().norm())
        .fold(0.0, f64::max);
    assert!(coarse_peak < 0.9 * exact);
    assert!(
        r.frequencies_hz.windows(2).all(|w| w[0] < w[1]),
        "frequencies ascend without duplicates"
    );
}

/// Every peak of a multi-mode model is drawn within 0.5 % of its true height: compare the
/// refined sweep's local maxima with a golden-section search of |X(f)| around each.
#[wasm_bindgen_test(unsupported = test)]
fn peaks_of_multi_mode_models() {
    for slug in ["paper-block", "five-body-chain", "car-bounce-pitch"] {
        let (_, m, a) = builtin(slug);
        let r = a.sweep(&m, None, Quantity::Displacement, Method::Auto);
        for k in 0..r.values.len() {
            let y: Vec<f64> = r.values[k].iter().map(|v| v.unwrap().norm()).collect();
            let top = y.iter().copied().fold(0.0, f64::max);
            for i in 1..y.len() - 1 {
                if !(y[i] > y[i - 1] && y[i] >= y[i + 1]) || y[i] < 1e-3 * top {
                    continue;
                }
                let (mut lo, mut hi) = (r.frequencies_hz[i - 1], r.frequencies_hz[i + 1]);
                let g = (5f64.sqrt() - 1.0) / 2.0;
                let value = |f: f64| {
                    a.response_at(&m, None, &[f], Quantity::Displacement, Method::Auto)
                        .values[k][0]
                        .unwrap()
                        .norm()
                };
                for _ in 0..60 {
                    let (c, d) = (hi - g * (hi - lo), lo + g * (hi - lo));
                    if value(c) > value(d) { hi = d } else { lo = c }
                }
                let true_peak = value(0.5 * (lo + hi));
                assert!(
                    y[i] >= 0.995 * true_peak,
                    "{slug} DOF {k}: peak {} at {} Hz, true {true_peak}",
                    y[i],
                    r.frequencies_hz[i]
                );
            }
        }
    }
}

/// Undamped two-DOF absorber: exactly at a natural frequency the response is a resonance
/// (None, `null` in JSON); the sweep has no NaN or infinity, and its refinement points lie
/// near the poles but not on them.
#[wasm_bindgen_test(unsupported = test)]
fn undamped_resonance_is_flagged_not_nan() {
    let (_, m, a) = builtin("two-dof-absorber");
    let f1 = a.modes.frequency_hz(0);
    let r = a.response_at(&m, None, &[f1, 1.0], Quantity::Displacement, Method::Auto);
    assert_eq!(r.values[0][0], None);
    assert_eq!(r.values[1][0], None);
    assert!(r.values[0][1].is_some());
    let direct = a.response_at(&m, None, &[f1], Quantity::Displacement, Method::Direct);
    assert_eq!(direct.values[0][0], None);

    let sweep = a.sweep(&m, None, Quantity::Displacement, Method::Auto);
    for i in 0..a.modes.len() {
        let f = a.modes.frequency_hz(i);
        assert!(
            sweep.frequencies_hz.iter().all(|x| *x != f),
            "a point sits on the pole {f}"
        );
        assert!(
            sweep
                .frequencies_hz
                .iter()
                .any(|x| (x / f - 1.0).abs() <= 1e-4 * 1.000001),
            "no point near {f}"
        );
    }
    for v in sweep.values.iter().flatten().flatten() {
        assert!(v.re.is_finite() && v.im.is_finite());
    }
}

/// At a resonance only the outputs the mode moves are unbounded: a mode that does not move
/// a DOF leaves that DOF's value finite.
#[wasm_bindgen_test(unsupported = test)]
fn resonance_only_where_the_mode_moves() {
    // Two uncoupled undamped oscillators, both loaded: at the first's frequency the second is finite.
    let m = model(
        r#"{"format": "damperlab-model", "version": 1,
            "bodies": [{"id": "a", "mass": 1, "position": [0, 0], "guide": ["y"]},
                       {"id": "b", "mass": 1, "position": [1, 0], "guide": ["y"]}],
            "springs": [{"id": "sa", "kind": "bushing", "from": "ground", "to": "a", "at": [0, 0], "ky": 100},
                        {"id": "sb", "kind": "bushing", "from": "ground", "to": "b", "at": [1, 0], "ky": 400}],
            "loads": [{"id": "fa", "kind": "force", "body": "a", "fy": 1},
                      {"id": "fb", "kind": "force", "body": "b", "fy": 1}]}"#,
    );
    let a = Analysis::new(&m).unwrap();
    let r = a.response_at(
        &m,
        None,
        &[10.0 / TAU],
        Quantity::Displacement,
        Method::Auto,
    );
    assert_eq!(r.values[0][0], None);
    let b = r.values[1][0].unwrap();
    assert!((b.re - 1.0 / (400.0 - 100.0)).abs() < 1e-15);
}

/// A static (0 Hz) point of a model that is not held is a resonance too (a free body under a
/// steady force runs away); of a held model it is K⁻¹F.
#[wasm_bindgen_test(unsupported = test)]
fn zero_frequency() {
    let free = model(
        r#"{"format": "damperlab-model", "version": 1,
            "bodies": [{"id": "a", "mass": 1, "inertia": 1, "position": [0, 0]}],
            "loads": [{"id": "f", "kind": "force", "body": "a", "fx": 1}]}"#,
    );
    let a = Analysis::new(&free).unwrap();
    let r = a.response_at(&free, None, &[0.0], Quantity::Displacement, Method::Auto);
    assert_eq!(r.values[0][0], None);
    assert_eq!(
        r.values[1][0],
        Some(damperlab::model::C64::new(0.0, 0.0)),
        "y is not loaded"
    );
    let (_, m, a) = builtin("sdof");
    let r = a.response_at(&m, None, &[0.0], Quantity::Displacement, Method::Auto);
    assert!((r.values[0][0].unwrap().re - 10.0 / 4000.0).abs() < 1e-15);
}

/// The refinement adds points only where the grid is too coarse for the peak.
#[wasm_bindgen_test(unsupported = test)]
fn refinement_is_modest() {
    let (_, m, a) = builtin("paper-block-damper");
    let f = sweep_frequencies(&m.sweep, &a.modes);
    assert!(f.len() >= m.sweep.points && f.len() < m.sweep.points + 30 * a.modes.len());
    assert_eq!(f[0], m.sweep.f_min_hz);
    assert_eq!(*f.last().unwrap(), m.sweep.f_max_hz);
}

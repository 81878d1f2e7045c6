//! What the page shows of a periodic load: its harmonics, one period of an output in parts,
//! the near-resonance warnings, and the chart's harmonic markers.

mod common;

use common::{assert_close, builtin, model};
use damperlab::draw::chart_data::{HarmonicMarker, chart_data};
use damperlab::draw::periodic::{
    base_hz, harmonic_markers, load_harmonics, near_resonance_warnings, output_period,
    samples_per_period,
};
use damperlab::model::{Axis, Probe};
use damperlab::solver::{Method, Quantity, periodic_response};
use wasm_bindgen_test::wasm_bindgen_test;

/// The engine's load as its file gives it: 1177.2 N down (the weight, order 0), 150 N up at
/// 15 Hz, 400 N and 25 N·m at 30 Hz with phase 30°.
#[wasm_bindgen_test(unsupported = test)]
fn the_engines_harmonics() {
    let (_, m, _) = builtin("engine-mount");
    assert_eq!(base_hz(&m), Some(15.0));
    let bars = load_harmonics(&m);
    assert_eq!(bars.iter().map(|b| b.order).collect::<Vec<_>>(), [0, 1, 2]);
    assert!(bars.iter().all(|b| b.load == "mass-forces"));
    assert_eq!(
        bars.iter().map(|b| b.frequency_hz).collect::<Vec<_>>(),
        [0.0, 15.0, 30.0]
    );
    let [fx, fy, mz] = bars[0].force;
    assert_eq!((fx.amplitude, mz.amplitude), (0.0, 0.0));
    assert_close(fy.amplitude, 1177.2, 1e-12);
    assert_close(fy.phase_deg, 180.0, 1e-12);
    assert_close(bars[1].force[1].amplitude, 150.0, 1e-12);
    assert!(bars[1].force[1].phase_deg.abs() < 1e-12);
    assert_close(bars[2].force[1].amplitude, 400.0, 1e-12);
    assert_close(bars[2].force[1].phase_deg, 30.0, 1e-12);
    assert_close(bars[2].force[2].amplitude, 25.0, 1e-12);
    assert_close(bars[2].force[2].phase_deg, 30.0, 1e-12);
    assert_eq!(samples_per_period(&m), 128);
    let (_, plain, _) = builtin("paper-block");
    assert!(load_harmonics(&plain).is_empty() && base_hz(&plain).is_none());
}

/// For an output on one DOF the page's x(t) is the solver's samples exactly, and the static
/// part plus the harmonic parts, summed in order, give it exactly too; for any output point
/// the parts sum to the whole to rounding, and the whole is `c·x(t)`.
#[wasm_bindgen_test(unsupported = test)]
fn one_period_in_parts_sums_to_the_solvers_samples() {
    let (_, m, a) = builtin("engine-mount");
    let p = periodic_response(
        &m,
        &a.assembly,
        &a.modes,
        a.poles.as_ref().unwrap(),
        samples_per_period(&m),
    )
    .unwrap();
    let dofs = a.assembly.dofs.dofs.clone();
    for (k, dof) in dofs.iter().enumerate() {
        let body = &m.bodies[dof.body];
        let probe = Probe {
            body: dof.body,
            at: body.centre,
            axis: dof.axis,
            label: dof.name.clone(),
        };
        let out = output_period(&m, &a.assembly, &p, &probe);
        let total = out.total.as_ref().unwrap();
        assert_eq!(total, p.samples[k].as_ref().unwrap(), "{}", dof.name);
        assert_eq!(out.times, p.times);
        assert_eq!(out.static_part, p.static_part[k]);
        for (t, whole) in total.iter().enumerate() {
            let mut sum = out.static_part;
            for part in &out.parts {
                sum += part.values.as_ref().unwrap()[t];
            }
            assert_eq!(sum, *whole, "{} at sample {t}", dof.name);
        }
    }
    // The engine's outputs and a point off the centre (the top corner, horizontally): the
    // rotation enters through the lever arm, c = (1, 0, −r_y).
    let mut probes = m.outputs.clone();
    probes.push(Probe {
        body: 0,
        at: [0.25, 0.2],
        axis: Axis::X,
        label: "top corner x".to_owned(),
    });
    for probe in &probes {
        let out = output_period(&m, &a.assembly, &p, probe);
        let row = a.assembly.dofs.probe_row(&m.bodies, probe);
        let total = out.total.as_ref().unwrap();
        let scale = total
            .iter()
            .fold(out.static_part.abs(), |s, v| s.max(v.abs()));
        assert!(scale > 0.0);
        for (t, whole) in total.iter().enumerate() {
            let direct: f64 = row
                .iter()
                .map(|&(k, c)| c * p.samples[k].as_ref().unwrap()[t])
                .sum();
            assert!((direct - whole).abs() <= 1e-14 * scale);
            let parts: f64 = out.static_part
                + out
                    .parts
                    .iter()
                    .map(|h| h.values.as_ref().unwrap()[t])
                    .sum::<f64>();
            assert!(
                (parts - whole).abs() <= 1e-12 * scale,
                "{}: {parts} vs {whole}",
                probe.label
            );
        }
        for part in &out.parts {
            let r = part.response.unwrap();
            let values = part.values.as_ref().unwrap();
            let peak = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!(peak <= r.amplitude * (1.0 + 1e-12));
            // The first sample (t = 0) is the amplitude times cos(phase).
            assert!(
                (values[0] - r.amplitude * r.phase_deg.to_radians().cos()).abs()
                    <= 1e-12 * r.amplitude
            );
        }
        let (lo, hi) = out.range().unwrap();
        assert!(lo <= total.iter().copied().fold(f64::INFINITY, f64::min));
        assert!(hi >= total.iter().copied().fold(f64::NEG_INFINITY, f64::max));
    }
    let roll = output_period(&m, &a.assembly, &p, &m.outputs[1]);
    assert_eq!(roll.unit, "rad");
    assert_eq!(output_period(&m, &a.assembly, &p, &m.outputs[0]).unit, "m");
}

/// An undamped SDOF driven at its natural frequency by its second harmonic: that part is
/// unbounded, so the whole is too; the other parts stay.
#[wasm_bindgen_test(unsupported = test)]
fn an_unbounded_part_leaves_no_total() {
    // k = 400π² · 4 N/m on 1 kg: 2 Hz; base 1 Hz, order 2 at 2 Hz.
    let m = model(&format!(
        r#"{{"format": "damperlab-model", "version": 1,
        "bodies": [{{"id": "m", "mass": 1.0, "position": [0, 0], "guide": ["y"]}}],
        "springs": [{{"id": "k", "kind": "bushing", "from": "ground", "to": "m", "at": [0, 0], "ky": {}}}],
        "loads": [{{"id": "p", "kind": "periodic", "body": "m", "base_hz": 1.0,
                   "harmonics": [{{"order": 1, "fy": 1.0}}, {{"order": 2, "fy": 1.0}}]}}]}}"#,
        (2.0 * std::f64::consts::TAU).powi(2)
    ));
    let a = damperlab::solver::Analysis::new(&m).unwrap();
    let p = periodic_response(&m, &a.assembly, &a.modes, a.poles.as_ref().unwrap(), 64).unwrap();
    let out = output_period(
        &m,
        &a.assembly,
        &p,
        &Probe {
            body: 0,
            at: [0.0, 0.0],
            axis: Axis::Y,
            label: "m".into(),
        },
    );
    assert!(out.total.is_none() && out.range().is_none());
    assert!(out.parts[0].values.is_some());
    assert!(out.parts[1].values.is_none() && out.parts[1].response.is_none());
    let warnings = near_resonance_warnings(&p.near_resonance);
    assert_eq!(
        warnings,
        [
            "Order 2 (2 Hz) lies within ±5 % of mode 1's natural frequency (2 Hz): it excites that mode strongly (the mode is undamped: its response grows without bound as the harmonic nears it)."
        ]
    );
}

/// The engine's second order (30 Hz) lies within 5 % of its bounce mode (29.42 Hz): the
/// warning is the solver's, in words.
#[wasm_bindgen_test(unsupported = test)]
fn near_resonance_in_words() {
    let (_, m, a) = builtin("engine-mount");
    let p = periodic_response(&m, &a.assembly, &a.modes, a.poles.as_ref().unwrap(), 64).unwrap();
    let warnings = near_resonance_warnings(&p.near_resonance);
    assert_eq!(warnings.len(), p.near_resonance.len());
    assert_eq!(
        warnings,
        [
            "Order 2 (30 Hz) lies within ±5 % of mode 2's natural frequency (29.42 Hz): it excites that mode strongly."
        ]
    );
}

/// The frequency-response chart marks the periodic load's harmonics in its range, separately
/// from the natural frequencies, which keep their meaning; a model without a periodic load
/// has none.
#[wasm_bindgen_test(unsupported = test)]
fn chart_marks_the_harmonic_frequencies() {
    let (_, m, a) = builtin("engine-mount");
    let rows = a.assembly.probe_matrix(&m, &m.outputs);
    let response = a.sweep(&m, Some(&rows), Quantity::Displacement, Method::Auto);
    let plain = chart_data(&response, &m.outputs, &[], &a.modes, true, 20.0);
    assert!(plain.harmonic_markers.is_empty());
    let marked = plain.clone().with_periodic_loads(&m);
    assert_eq!(
        marked.harmonic_markers,
        [
            HarmonicMarker {
                order: 1,
                frequency_hz: 15.0
            },
            HarmonicMarker {
                order: 2,
                frequency_hz: 30.0
            }
        ]
    );
    assert_eq!(marked.markers, plain.markers);
    assert_eq!(marked.curves, plain.curves);
    assert_eq!(
        harmonic_markers(&m, (20.0, 100.0)),
        [HarmonicMarker {
            order: 2,
            frequency_hz: 30.0
        }]
    );
    let (_, other, b) = builtin("paper-block-damper");
    let rows = b.assembly.probe_matrix(&other, &other.outputs);
    let r = b.sweep(&other, Some(&rows), Quantity::Displacement, Method::Auto);
    let d = chart_data(&r, &other.outputs, &[], &b.modes, true, 3.0).with_periodic_loads(&other);
    assert!(d.harmonic_markers.is_empty());
}

//! Models across the accepted range of masses (1e-9 to 1e12 kg, kg·m²) and stiffnesses (up to
//! 1e12): rigidity is kinematic, so a stiff joint leaves every soft mode elastic and a free
//! model's rigid-body modes are exactly 0 Hz; a stiffly joined pair of bodies vibrates as the
//! same pair merged into one rigid body.

mod common;

use std::f64::consts::TAU;

use common::model;
use damperlab::model::C64;
use damperlab::solver::{Analysis, DamperRequest, Method, Quantity, Target, Tuning, design_damper};
use wasm_bindgen_test::wasm_bindgen_test;

const MASSES: [f64; 5] = [1e-9, 1e-3, 1.0, 1e3, 1e12];

/// A block (mass `m1`, inertia `j1`, centre at the origin) on two bushings at its lower corners
/// (kx = k, ky = 2.84 k), with a sensor (mass `m2`, inertia `j2`, centre `(0.1, 0.12)`)
/// bolted on by a bushing of `kj` in x, y and rotation at `(0.1, 0.1)`.
fn bolted(m1: f64, j1: f64, m2: f64, j2: f64, k: f64, kj: f64) -> String {
    format!(
        r#"{{"format": "damperlab-model", "version": 1,
            "bodies": [{{"id": "block", "mass": {m1:e}, "inertia": {j1:e}, "position": [0, 0]}},
                       {{"id": "sensor", "mass": {m2:e}, "inertia": {j2:e}, "position": [0.1, 0.12]}}],
            "springs": [{{"id": "l", "kind": "bushing", "from": "ground", "to": "block", "at": [-0.15, -0.1], "kx": {k:e}, "ky": {:e}}},
                        {{"id": "r", "kind": "bushing", "from": "ground", "to": "block", "at": [0.15, -0.1], "kx": {k:e}, "ky": {:e}}},
                        {{"id": "bolt", "kind": "bushing", "from": "block", "to": "sensor", "at": [0.1, 0.1], "kx": {kj:e}, "ky": {kj:e}, "kr": {kj:e}}}],
            "loads": [{{"id": "f", "kind": "force", "body": "block", "at": [0.05, 0.1], "fx": 0.3, "fy": 1.0}}]}}"#,
        2.84 * k,
        2.84 * k
    )
}

/// The same two bodies as one rigid body: mass `m1 + m2` at their centre of mass, inertia by
/// the parallel-axis theorem, on the same mounts and with the same load.
fn merged(m1: f64, j1: f64, m2: f64, j2: f64, k: f64) -> String {
    let m = m1 + m2;
    let (cx, cy) = (m2 * 0.1 / m, m2 * 0.12 / m);
    let j = j1 + m1 * (cx * cx + cy * cy) + j2 + m2 * ((0.1 - cx).powi(2) + (0.12 - cy).powi(2));
    format!(
        r#"{{"format": "damperlab-model", "version": 1,
            "bodies": [{{"id": "block", "mass": {m:e}, "inertia": {j:e}, "position": [{cx:e}, {cy:e}]}}],
            "springs": [{{"id": "l", "kind": "bushing", "from": "ground", "to": "block", "at": [-0.15, -0.1], "kx": {k:e}, "ky": {:e}}},
                        {{"id": "r", "kind": "bushing", "from": "ground", "to": "block", "at": [0.15, -0.1], "kx": {k:e}, "ky": {:e}}}],
            "loads": [{{"id": "f", "kind": "force", "body": "block", "at": [0.05, 0.1], "fx": 0.3, "fy": 1.0}}]}}"#,
        2.84 * k,
        2.84 * k
    )
}

/// The issue's reproduction: the paper's block with a 0.1 kg sensor on a 1e12 N/m bushing. The
/// 3.25, 5.97 and 9.31 Hz modes stay elastic (the old relative threshold made them rigid,
/// 0 Hz), `check` finds no rigid-body mode, a damper can be designed for them, and the
/// response is the merged body's.
#[wasm_bindgen_test(unsupported = test)]
fn bolted_sensor_on_the_paper_block() {
    let (m1, j1) = (10.0, 10.0 * (0.09 + 0.04) / 12.0);
    let (m2, j2) = (0.1, 0.1 * (0.0016 + 0.0016) / 12.0);
    let stiff = model(&bolted(m1, j1, m2, j2, 2500.0, 1e12));
    let rigid = model(&merged(m1, j1, m2, j2, 2500.0));
    let a = Analysis::for_response(&stiff).unwrap();
    let b = Analysis::for_response(&rigid).unwrap();
    assert_eq!(a.modes.rigid_count(), 0);
    for i in 0..3 {
        assert!(
            common::close(a.modes.omega[i], b.modes.omega[i], 1e-8, 0.0),
            "mode {}: {} vs merged {}",
            i + 1,
            a.modes.omega[i],
            b.modes.omega[i]
        );
    }
    assert!(a.modes.frequency_hz(0) > 3.2 && a.modes.frequency_hz(0) < 3.3);
    // The block top's response at 1 and 5 Hz, modal and direct, is the merged body's.
    let probe = |m: &damperlab::model::Model, a: &Analysis| {
        let p = damperlab::model::Probe {
            body: 0,
            at: [0.0, 0.1],
            axis: damperlab::model::Axis::Y,
            label: String::new(),
        };
        a.assembly.probe_matrix(m, &[p])
    };
    for method in [Method::Modal, Method::Direct] {
        let ra = a.response_at(
            &stiff,
            Some(&probe(&stiff, &a)),
            &[1.0, 5.0],
            Quantity::Displacement,
            method,
        );
        let rb = b.response_at(
            &rigid,
            Some(&probe(&rigid, &b)),
            &[1.0, 5.0],
            Quantity::Displacement,
            Method::Direct,
        );
        for (x, y) in ra.values[0].iter().zip(&rb.values[0]) {
            let (x, y) = (x.unwrap(), y.unwrap());
            assert!((x - y).norm() <= 1e-6 * y.norm(), "{method:?}: {x} vs {y}");
        }
    }
    // The vertical mode's effective mass at the top is the merged body's.
    let request = |at| DamperRequest {
        body: 0,
        at,
        direction_deg: 90.0,
        target: Target::Mode(2),
        mass_ratio: 0.05,
    };
    let da = design_damper(
        &stiff,
        &a.assembly,
        &a.modes,
        &request([0.0, 0.1]),
        Tuning::Paper,
    )
    .unwrap();
    let db = design_damper(
        &rigid,
        &b.assembly,
        &b.modes,
        &request([0.0, 0.1]),
        Tuning::Paper,
    )
    .unwrap();
    common::assert_close(da.modal_mass, db.modal_mass, 1e-7);
}

/// The class: host and sensor masses across 1e-9 to 5e11 kg (so that the merged body stays
/// within the 1e12 kg a model accepts), soft mounts from 1e-3 to 1e3 N/m, joints of 1e10 and
/// 1e12. Every soft mode of the bolted pair agrees with the merged body's,
/// to the joint's own compliance (a relative shift of about k/k_joint) plus 1e-9.
#[wasm_bindgen_test(unsupported = test)]
fn stiff_joints_vibrate_as_merged_bodies() {
    let mut cases = 0;
    let masses: [f64; 5] = [1e-9, 1e-3, 1.0, 1e3, 5e11];
    for &m1 in &masses {
        for &m2 in &masses {
            for k in [1e-3, 1.0, 1e3] {
                for kj in [1e10, 1e12] {
                    // Radius of gyration 0.1 m, and never below the 1e-9 kg·m² the format accepts.
                    let (j1, j2) = ((m1 * 0.01).max(1e-9), (m2 * 0.01).max(1e-9));
                    let stiff = model(&bolted(m1, j1, m2, j2, k, kj));
                    let rigid = model(&merged(m1, j1, m2, j2, k));
                    let a = Analysis::for_response(&stiff).unwrap();
                    let b = Analysis::for_response(&rigid).unwrap();
                    let name = format!("m1 {m1:e}, m2 {m2:e}, k {k:e}, kj {kj:e}");
                    assert_eq!(a.modes.rigid_count(), 0, "{name}");
                    assert_eq!(a.modes.len(), 6, "{name}");
                    // A soft spring through a joint of lever arms ~0.2 m: k/kj times a geometric factor.
                    let tolerance = 1e-9 + 100.0 * k / kj;
                    for i in 0..3 {
                        let (x, y) = (a.modes.omega[i], b.modes.omega[i]);
                        assert!(
                            (x - y).abs() <= tolerance * y,
                            "{name}: mode {} ω = {x} vs merged {y}",
                            i + 1
                        );
                    }
                    // The joint's own modes are far above.
                    assert!(a.modes.omega[3] > 1e3 * b.modes.omega[2], "{name}");
                    cases += 1;
                }
            }
        }
    }
    assert_eq!(cases, 150);
}

/// Two bodies guided along x, joined by a spring k, nothing to ground: one rigid-body mode at
/// exactly 0 Hz and ω² = k (1/m1 + 1/m2), for masses across the whole range and k up to 1e12.
#[wasm_bindgen_test(unsupported = test)]
fn free_pair_has_one_rigid_mode_and_the_closed_form() {
    for &m1 in &MASSES {
        for &m2 in &MASSES {
            for k in [1e-3, 1.0, 1e6, 1e12] {
                let m = model(&format!(
                    r#"{{"format": "damperlab-model", "version": 1,
                        "bodies": [{{"id": "a", "mass": {m1:e}, "position": [0, 0], "guide": ["x"]}},
                                   {{"id": "b", "mass": {m2:e}, "position": [1, 0], "guide": ["x"]}}],
                        "springs": [{{"id": "s", "kind": "coil", "from": "a", "to": "b", "from_at": [0, 0], "to_at": [1, 0], "k": {k:e}}}]}}"#
                ));
                let a = Analysis::for_response(&m).unwrap();
                let name = format!("m1 {m1:e}, m2 {m2:e}, k {k:e}");
                assert_eq!(a.modes.rigid_count(), 1, "{name}");
                assert_eq!(a.modes.omega[0], 0.0, "{name}");
                let expected = (k * (1.0 / m1 + 1.0 / m2)).sqrt();
                assert!(
                    common::close(a.modes.omega[1], expected, 1e-12, 0.0),
                    "{name}: ω = {} vs {expected}",
                    a.modes.omega[1]
                );
            }
        }
    }
}

/// A free chain a–b–c along x with a soft spring a–b and a stiff joint b–c: one rigid-body mode
/// (the old threshold took the soft one for a second), the soft mode that of a against b and c
/// merged, ω² = k (1/m_a + 1/(m_b + m_c)), and the joint's.
#[wasm_bindgen_test(unsupported = test)]
fn free_chain_with_a_stiff_joint() {
    for &ma in &MASSES {
        for &mb in &[1e-9, 1.0, 1e12] {
            for &mc in &[1e-9, 1.0, 1e12] {
                let (k, kj) = (1.0, 1e12);
                let m = model(&format!(
                    r#"{{"format": "damperlab-model", "version": 1,
                        "bodies": [{{"id": "a", "mass": {ma:e}, "position": [0, 0], "guide": ["x"]}},
                                   {{"id": "b", "mass": {mb:e}, "position": [1, 0], "guide": ["x"]}},
                                   {{"id": "c", "mass": {mc:e}, "position": [2, 0], "guide": ["x"]}}],
                        "springs": [{{"id": "s", "kind": "coil", "from": "a", "to": "b", "from_at": [0, 0], "to_at": [1, 0], "k": {k:e}}},
                                    {{"id": "j", "kind": "coil", "from": "b", "to": "c", "from_at": [1, 0], "to_at": [2, 0], "k": {kj:e}}}]}}"#
                ));
                let a = Analysis::for_response(&m).unwrap();
                let name = format!("ma {ma:e}, mb {mb:e}, mc {mc:e}");
                assert_eq!(a.modes.rigid_count(), 1, "{name}");
                assert_eq!(a.modes.omega[0], 0.0);
                let soft = (k * (1.0 / ma + 1.0 / (mb + mc))).sqrt();
                let joint = (kj * (1.0 / mb + 1.0 / mc)).sqrt();
                // The joint's compliance shifts the soft mode by about ω_soft²/ω_joint².
                let tolerance = 1e-9 + 10.0 * (soft / joint).powi(2);
                assert!(
                    (a.modes.omega[1] - soft).abs() <= tolerance * soft,
                    "{name}: soft ω = {} vs {soft}",
                    a.modes.omega[1]
                );
                assert!(
                    (a.modes.omega[2] - joint).abs() <= 1e-6 * joint + 10.0 * soft,
                    "{name}: joint ω = {} vs {joint}",
                    a.modes.omega[2]
                );
            }
        }
    }
}

/// The rigid-body count is the number of motions no spring resists, whatever the masses and
/// stiffnesses: three for a free planar body or a free assembly, one per free guided motion,
/// two for a body hanging on one coil spring; each exactly 0 Hz, each doing no work (Kφ = 0).
#[wasm_bindgen_test(unsupported = test)]
fn rigid_modes_are_counted_kinematically() {
    for &m in &MASSES {
        for k in [1e-3, 1.0, 1e12] {
            let j = (m * 0.01).max(1e-9);
            let cases: [(&str, String, usize); 5] = [
                (
                    "free body",
                    format!(
                        r#""bodies": [{{"id": "a", "mass": {m:e}, "inertia": {j:e}, "position": [0, 0]}}]"#
                    ),
                    3,
                ),
                (
                    "free assembly, stiff and soft links",
                    format!(
                        r#""bodies": [{{"id": "a", "mass": {m:e}, "inertia": {j:e}, "position": [0, 0]}},
                                     {{"id": "b", "mass": 1, "inertia": 0.01, "position": [1, 0.2]}},
                                     {{"id": "c", "mass": 1e-3, "inertia": 1e-5, "position": [1.5, 0.2]}}],
                           "springs": [{{"id": "ab", "kind": "bushing", "from": "a", "to": "b", "at": [0.5, 0.1], "kx": {k:e}, "ky": {k:e}, "kr": {k:e}}},
                                       {{"id": "bc", "kind": "bushing", "from": "b", "to": "c", "at": [1.2, 0.2], "kx": 1e12, "ky": 1e12, "kr": 1e12}}]"#
                    ),
                    3,
                ),
                (
                    "guided in x and y, free",
                    format!(
                        r#""bodies": [{{"id": "a", "mass": {m:e}, "position": [0, 0], "guide": ["x", "y"]}},
                                         {{"id": "b", "mass": 1, "position": [1, 0], "guide": ["x"]}}]"#
                    ),
                    3,
                ),
                (
                    "one coil spring to ground",
                    format!(
                        r#""bodies": [{{"id": "a", "mass": {m:e}, "inertia": {j:e}, "position": [0, 0]}}],
                           "springs": [{{"id": "s", "kind": "coil", "from": "ground", "to": "a", "from_at": [0, -1], "to_at": [0, 0], "k": {k:e}}}]"#
                    ),
                    2,
                ),
                (
                    "turned guide across its only spring",
                    format!(
                        r#""bodies": [{{"id": "a", "mass": {m:e}, "position": [0, 0], "guide": ["x"], "guide_angle_deg": 90}}],
                           "springs": [{{"id": "s", "kind": "coil", "from": "ground", "to": "a", "from_at": [-1, 0], "to_at": [0, 0], "k": {k:e}}}]"#
                    ),
                    1,
                ),
            ];
            for (what, body, rigid) in cases {
                let m = model(&format!(
                    r#"{{"format": "damperlab-model", "version": 1, {body}}}"#
                ));
                let a = Analysis::for_response(&m).unwrap();
                let name = format!("{what}, m {m:e}, k {k:e}", m = m.bodies[0].mass);
                assert_eq!(a.modes.rigid_count(), rigid, "{name}");
                for i in 0..a.modes.len() {
                    assert_eq!(a.modes.rigid[i], i < rigid, "{name}: mode {}", i + 1);
                    if i < rigid {
                        assert_eq!(a.modes.omega[i], 0.0, "{name}");
                        // No work against any spring: each link's deformation vanishes, to
                        // 1e-12 of the row's largest coefficient times the mode's motion of the
                        // DOFs it touches (the geometry's own rounding, cos 90° = 6e-17, is the
                        // floor).
                        for link in &a.assembly.spring_rows {
                            for r in (0..3).filter(|&r| link.values[r] > 0.0) {
                                let row = &link.rows[r];
                                let largest = row.iter().fold(1.0f64, |m, c| m.max(c.abs()));
                                let (d, size) = link.dofs.iter().zip(row).fold(
                                    (0.0f64, 0.0f64),
                                    |(d, s), (&dof, c)| {
                                        let x = a.modes.shapes[(dof, i)];
                                        (d + c * x, s + largest * x.abs())
                                    },
                                );
                                assert!(
                                    d.abs() <= 1e-12 * size.max(f64::MIN_POSITIVE),
                                    "{name}: {d} of {size}"
                                );
                            }
                        }
                    } else {
                        assert!(a.modes.omega[i] > 0.0, "{name}");
                    }
                }
            }
        }
    }
}

/// The issue's second reproduction: two uncoupled guided bodies, 1 kg on 1e12 N/m and 1e-3 kg
/// on 1e-3 N/m, both loaded. At 1 Hz nothing is resonant: each responds as its own SDOF,
/// X = F/(k − mω²), by either route (the direct solve called the whole frequency singular,
/// the modal one took the soft body for a free one).
#[wasm_bindgen_test(unsupported = test)]
fn uncoupled_bodies_of_very_different_scales() {
    let m = model(
        r#"{"format": "damperlab-model", "version": 1,
            "bodies": [{"id": "a", "mass": 1, "position": [0, 0], "guide": ["y"]},
                       {"id": "b", "mass": 1e-3, "position": [1, 0], "guide": ["y"]}],
            "springs": [{"id": "sa", "kind": "bushing", "from": "ground", "to": "a", "at": [0, 0], "ky": 1e12},
                        {"id": "sb", "kind": "bushing", "from": "ground", "to": "b", "at": [1, 0], "ky": 1e-3}],
            "loads": [{"id": "fa", "kind": "force", "body": "a", "fy": 1}, {"id": "fb", "kind": "force", "body": "b", "fy": 1}]}"#,
    );
    let a = Analysis::new(&m).unwrap();
    assert_eq!(a.modes.rigid_count(), 0);
    for hz in [0.0, 1e-3, 0.1, 1.0, 1e3, 1e5] {
        let w = hz * TAU;
        let expected = [
            C64::new(1.0 / (1e12 - w * w), 0.0),
            C64::new(1.0 / (1e-3 - 1e-3 * w * w), 0.0),
        ];
        for method in [Method::Modal, Method::Direct] {
            let r = a.response_at(&m, None, &[hz], Quantity::Displacement, method);
            for (k, e) in expected.iter().enumerate() {
                let got =
                    r.values[k][0].unwrap_or_else(|| panic!("{method:?} {hz} Hz: DOF {k} None"));
                assert!(
                    (got - e).norm() <= 1e-12 * e.norm(),
                    "{method:?} {hz} Hz DOF {k}: {got} vs {e}"
                );
            }
        }
    }
}

/// A 1 kg frame on a soft mount (k from 0.01 to 100 N/m, damped by a dashpot to about 1 %)
/// with a 1 g sensor bolted on by a joint of 1e10 or 1e12 N/m, itself undamped or damped by a
/// 10 N·s/m dashpot, both moving in y only. The frame's response has a closed form that never
/// adds the joint's stiffness to the mount's:
/// `X₁ = F / (k + iωc − ω²m₁ − ω²m₂ k̃/(k̃ − ω²m₂))`, `k̃ = k_b + iωc_b`.
/// In the assembled K the mount's k is below the joint's rounding (doubles near 1e12 are
/// 1.2e-4 apart), so a solve of `K − ω²M + iωC` loses it; the modal route (and the whole
/// modal system, where the Woodbury correction hands over at the mode's own frequency, and
/// for two dashpots on two DOFs) keeps it, at the peak too.
#[wasm_bindgen_test(unsupported = test)]
fn a_soft_mount_beside_a_stiff_joint_keeps_its_response_at_the_peak() {
    let (m1, m2) = (1.0, 1e-3);
    let mut cases = 0;
    for k in [0.01f64, 1.5, 100.0] {
        for kb in [1e10, 1e12] {
            for cb in [0.0, 10.0] {
                let c = 0.02 * (k * (m1 + m2)).sqrt();
                let bolt_dashpot = if cb > 0.0 {
                    format!(
                        r#", {{"id": "bolt-c", "kind": "bushing", "from": "frame", "to": "sensor", "at": [0, 0.01], "cy": {cb:e}}}"#
                    )
                } else {
                    String::new()
                };
                let text = format!(
                    r#"{{"format": "damperlab-model", "version": 1,
                        "bodies": [{{"id": "frame", "mass": {m1:e}, "position": [0, 0], "guide": ["y"]}},
                                   {{"id": "sensor", "mass": {m2:e}, "position": [0, 0.01], "guide": ["y"]}}],
                        "springs": [{{"id": "mount", "kind": "coil", "from": "ground", "to": "frame", "from_at": [0, -0.1], "to_at": [0, 0], "k": {k:e}}},
                                    {{"id": "bolt", "kind": "bushing", "from": "frame", "to": "sensor", "at": [0, 0.01], "ky": {kb:e}}}],
                        "dampers": [{{"id": "mount-c", "kind": "coil", "from": "ground", "to": "frame", "from_at": [0, -0.1], "to_at": [0, 0], "c": {c:e}}}{bolt_dashpot}],
                        "loads": [{{"id": "f", "kind": "force", "body": "frame", "fy": 1.0}}]}}"#
                );
                let m = model(&text);
                let a = Analysis::for_response(&m).unwrap();
                let w1 = a.modes.omega[0];
                let frame_y = damperlab::model::Probe {
                    body: 0,
                    at: [0.0, 0.0],
                    axis: damperlab::model::Axis::Y,
                    label: String::new(),
                };
                let rows = a.assembly.probe_matrix(&m, &[frame_y]);
                let hz: Vec<f64> = [1.0, 0.5, 0.999, 1.001, 2.0]
                    .iter()
                    .map(|s| s * w1 / TAU)
                    .collect();
                // The closed form at f Hz.
                let exact = |f: f64| {
                    let w = f * TAU;
                    let kt = C64::new(kb, w * cb);
                    let sensor = kt * (-w * w * m2) / (kt - w * w * m2);
                    C64::new(1.0, 0.0) / (C64::new(k - w * w * m1, w * c) + sensor)
                };
                for method in [Method::Auto, Method::Modal] {
                    let r = a.response_at(&m, Some(&rows), &hz, Quantity::Displacement, method);
                    for (f, x) in hz.iter().zip(&r.values[0]) {
                        let exact = exact(*f);
                        let x = x.expect("damped: bounded");
                        assert!(
                            (x - exact).norm() <= 1e-9 * exact.norm(),
                            "k {k}, joint {kb:e}, joint dashpot {cb}, {method:?} at {f} Hz: \
                             {x} vs {exact}"
                        );
                    }
                    // And the peak the sweep refines onto, and every other point it picks.
                    let swept = a.sweep(&m, Some(&rows), Quantity::Displacement, method);
                    for (f, x) in swept.frequencies_hz.iter().zip(&swept.values[0]) {
                        let exact = exact(*f);
                        let x = x.expect("damped: bounded");
                        assert!(
                            (x - exact).norm() <= 1e-9 * exact.norm(),
                            "swept: k {k}, joint {kb:e}, joint dashpot {cb}, {method:?} at \
                             {f} Hz: {x} vs {exact}"
                        );
                    }
                    cases += 1;
                }
            }
        }
    }
    assert_eq!(cases, 24);
}

/// A frame on an isotropic mount (a repeated pair of soft modes, x and y) damped by a dashpot
/// along one direction only (at five angles), with a 1 g sensor on a 1e12 N/m joint, driven
/// along the dashpot, at the pair's own frequency: the motion across the dashpot is undamped
/// on its pole and taken out (the load does not excite it), and the motion along it is a
/// damped oscillator with the sensor on a spring, whose closed form the response must keep.
/// The regularisation that takes the undamped motion out is of that motion's own size; of the
/// joint's 1e15 rad²/s² it swamped the dashpot's ωc in the same rows (5e-4 relative at 7°).
#[wasm_bindgen_test(unsupported = test)]
fn a_repeated_pair_damped_in_one_direction_beside_a_stiff_joint() {
    for angle in [30.0f64, 7.0, 45.0, 77.0, 123.0] {
        let (m1, m2, k, kb, c) = (1.0, 1e-3, 150.0, 1e12, 0.5);
        let (s, co) = (angle.to_radians().sin(), angle.to_radians().cos());
        let text = format!(
            r#"{{"format": "damperlab-model", "version": 1,
            "bodies": [{{"id": "frame", "mass": {m1:e}, "position": [0, 0], "guide": ["x", "y"]}},
                       {{"id": "sensor", "mass": {m2:e}, "position": [0, 0.01], "guide": ["x", "y"]}}],
            "springs": [{{"id": "mount", "kind": "bushing", "from": "ground", "to": "frame", "at": [0, 0], "kx": {k:e}, "ky": {k:e}}},
                        {{"id": "bolt", "kind": "bushing", "from": "frame", "to": "sensor", "at": [0, 0.01], "kx": {kb:e}, "ky": {kb:e}}}],
            "dampers": [{{"id": "along-30", "kind": "bushing", "from": "ground", "to": "frame", "at": [0, 0], "angle_deg": {angle}, "cx": {c:e}}}],
            "loads": [{{"id": "f", "kind": "force", "body": "frame", "fx": {co:e}, "fy": {s:e}}}]}}"#
        );
        let m = model(&text);
        let a = Analysis::for_response(&m).unwrap();
        let w1 = a.modes.omega[0];
        assert!(
            (a.modes.omega[1] - w1).abs() <= 1e-12 * w1,
            "a repeated pair"
        );
        let probe = |axis| damperlab::model::Probe {
            body: 0,
            at: [0.0, 0.0],
            axis,
            label: String::new(),
        };
        let rows = a.assembly.probe_matrix(
            &m,
            &[
                probe(damperlab::model::Axis::X),
                probe(damperlab::model::Axis::Y),
            ],
        );
        for method in [Method::Auto, Method::Modal] {
            let r = a.response_at(&m, Some(&rows), &[w1 / TAU], Quantity::Displacement, method);
            let w = w1;
            let sensor = C64::new(kb, 0.0) * (-w * w * m2) / (C64::new(kb - w * w * m2, 0.0));
            let along = C64::new(1.0, 0.0) / (C64::new(k - w * w * m1, w * c) + sensor);
            for (o, share) in [(0, co), (1, s)] {
                let x = r.values[o][0].expect("the load does not excite the undamped motion");
                let exact = along * share;
                assert!(
                    (x - exact).norm() <= 1e-9 * along.norm(),
                    "{angle}°, {method:?}, output {o}: {x} vs {exact}"
                );
            }
        }
    }
}

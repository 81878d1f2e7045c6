//! Dynamic-damper design: the paper's rule, Den Hartog's optimum, and adding the damper.

mod common;

use std::f64::consts::TAU;

use common::builtin;
use damperlab::model::Model;
#[allow(unused_imports)]
use damperlab::model::ModelFile;
use damperlab::solver::{
    Analysis, DamperRequest, Method, Quantity, Target, Tuning, add_damper, design_damper,
};
use wasm_bindgen_test::wasm_bindgen_test;

fn block_request(target: Target) -> DamperRequest {
    DamperRequest {
        body: 0,
        at: [0.0, 0.10],
        direction_deg: 90.0,
        target,
        mass_ratio: 0.05,
    }
}

/// On the paper's block, the vertical mode is a pure translation (the mounts are symmetric):
/// M_eff is the block's mass (10 kg), m_d = 0.5 kg and k_d = m_d ω² = 0.5 · 2 · 7100 / 10 =
/// 710 N/m, by hand.
#[wasm_bindgen_test(unsupported = test)]
fn paper_rule_on_the_block() {
    let (file, model, a) = builtin("paper-block");
    let d = design_damper(
        &model,
        &a.assembly,
        &a.modes,
        &block_request(Target::Mode(2)),
        Tuning::Paper,
    )
    .unwrap();
    assert_eq!(d.mode, 2);
    assert!((d.modal_mass - 10.0).abs() < 1e-9, "{}", d.modal_mass);
    assert!((d.mass - 0.5).abs() < 1e-10);
    assert!((d.stiffness - 710.0).abs() < 1e-7);
    assert_eq!(d.damping, 0.0);
    let f2 = (2.0 * 7100.0 / 10.0f64).sqrt() / TAU;
    assert!((d.tuned_frequency_hz - f2).abs() < 1e-12 * f2);
    assert_eq!(d.repeated_modes, vec![2]);

    // Added to the model: one more DOF, no rigid-body mode, and the block's top stands still
    // at the tuned frequency while the damper mass swings.
    let (damped, id) = add_damper(&file, &model, &block_request(Target::Mode(2)), &d);
    let damped_model = Model::check(&damped).unwrap();
    let b = Analysis::new(&damped_model).unwrap();
    assert_eq!(b.assembly.len(), 4);
    assert_eq!(b.modes.rigid_count(), 0);
    assert_eq!(damped_model.bodies[1].id, id);
    let mut undamped = damped_model.clone();
    undamped.alpha = 0.0;
    undamped.beta = 0.0;
    let u = Analysis::new(&undamped).unwrap();
    let f = d.tuned_frequency_hz;
    let r = u.response_at(&undamped, None, &[f], Quantity::Displacement, Method::Auto);
    let before = a.response_at(
        &model,
        None,
        &[f * 0.999],
        Quantity::Displacement,
        Method::Auto,
    );
    assert!(
        r.values[1][0].unwrap().norm() < 1e-9 * before.values[1][0].unwrap().norm(),
        "block y moves"
    );
    assert!(
        r.values[3][0].unwrap().norm() > 1e-6,
        "damper mass stands still"
    );
    // Two new resonances either side of the old one.
    let f2 = a.modes.frequency_hz(1);
    let around: Vec<f64> = b
        .modes
        .frequencies_hz()
        .into_iter()
        .filter(|x| (x / f2 - 1.0).abs() < 0.3)
        .collect();
    assert_eq!(around.len(), 2);
    assert!(around[0] < f2 && around[1] > f2);
}

/// Den Hartog on the SDOF (10 kg, 4000 N/m, ω_n = 20 rad/s), by hand: m_d = 0.5 kg,
/// ω_d = ω_n/(1 + μ), k_d = m_d ω_d² = 0.5 · 400 / 1.05² = 181.406 N/m,
/// ζ = sqrt(3μ/(8(1+μ)³)), c = 2ζ m_d ω_n.
#[wasm_bindgen_test(unsupported = test)]
fn den_hartog_on_the_sdof() {
    let (file, model, a) = builtin("sdof");
    let request = DamperRequest {
        body: 0,
        at: [0.0, 0.06],
        direction_deg: 90.0,
        target: Target::Mode(1),
        mass_ratio: 0.05,
    };
    let d = design_damper(&model, &a.assembly, &a.modes, &request, Tuning::DenHartog).unwrap();
    let mu: f64 = 0.05;
    let zeta = (3.0 * mu / (8.0 * (1.0 + mu).powi(3))).sqrt();
    assert!((d.modal_mass - 10.0).abs() < 1e-9);
    assert!((d.tuned_frequency_hz - a.modes.frequency_hz(0) / (1.0 + mu)).abs() < 1e-12);
    assert!((d.zeta.unwrap() - zeta).abs() < 1e-15);
    assert!((d.damping - 2.0 * zeta * 0.5 * 20.0).abs() < 1e-12);
    assert!((d.stiffness - 0.5 * 400.0 / (1.05 * 1.05)).abs() < 1e-9);

    let (damped, _) = add_damper(&file, &model, &request, &d);
    assert_eq!(damped.dashpots.len(), 1);
    let m2 = Model::check(&damped).unwrap();
    let b = Analysis::new(&m2).unwrap();
    assert_eq!(b.modes.rigid_count(), 0);
    assert!(!b.modes.proportional);
}

/// A frequency target takes the modal mass of the nearest mode and tunes to the frequency.
#[wasm_bindgen_test(unsupported = test)]
fn frequency_target() {
    let (_, model, a) = builtin("paper-block");
    let d = design_damper(
        &model,
        &a.assembly,
        &a.modes,
        &block_request(Target::FrequencyHz(5.5)),
        Tuning::Paper,
    )
    .unwrap();
    assert_eq!(d.mode, 2);
    assert!((d.tuned_frequency_hz - 5.5).abs() < 1e-12);
    assert!((d.stiffness - 0.5 * (5.5 * TAU).powi(2)).abs() < 1e-9);
    // At 8.5 Hz the nearest mode is the rocking (mode 3, 9.40 Hz), which does not move the
    // block's top centre vertically: the mass comes from the vertical mode 2 (M_eff = 10 kg),
    // the one a vertical damper there acts on, tuned to 8.5 Hz — not a refusal.
    let d = design_damper(
        &model,
        &a.assembly,
        &a.modes,
        &block_request(Target::FrequencyHz(8.5)),
        Tuning::Paper,
    )
    .unwrap();
    assert_eq!(d.mode, 2);
    assert!((d.mass - 0.5).abs() < 1e-12, "{}", d.mass);
    assert!((d.stiffness - 0.5 * (8.5 * TAU).powi(2)).abs() < 1e-9);
}

/// An oblique damper, against closed forms. The block's vertical mode is a pure translation,
/// φ = (0, 1/√m, 0), so at any point along ψ, M_eff = m / sin²ψ. Its sway–rocking mode solves
/// the 2 × 2 problem of `paper_block_modes` (closed_forms.rs): with λ = ω₁², the shape is
/// (1, t) with t = (λ m − K_xx)/K_xθ, scaled so that m + J t² = 1/s², and a point r = (r_x, r_y)
/// moves along ψ by s (cos ψ (1 − r_y t) + sin ψ r_x t). The added body is guided along n.
#[wasm_bindgen_test(unsupported = test)]
fn oblique_direction() {
    let (file, model, a) = builtin("paper-block");
    let (m, kx, ky, h, w): (f64, f64, f64, f64, f64) = (10.0, 2500.0, 7100.0, 0.10, 0.15);
    let j = m * (0.30 * 0.30 + 0.20 * 0.20) / 12.0;
    let (kxx, kxt, ktt) = (2.0 * kx, 2.0 * kx * h, 2.0 * kx * h * h + 2.0 * ky * w * w);
    let (b, c) = (kxx / m + ktt / j, (kxx * ktt - kxt * kxt) / (m * j));
    let lambda = (b - (b * b - 4.0 * c).sqrt()) / 2.0;
    let t = (lambda * m - kxx) / kxt;
    let s = 1.0 / (m + j * t * t).sqrt();
    for (at, deg) in [
        ([0.15, 0.10], 30.0),
        ([-0.1, -0.05], 60.0),
        ([0.02, 0.1], 120.0),
        ([0.0, 0.0], -45.0),
    ] {
        let (cs, sn) = (f64::to_radians(deg).cos(), f64::to_radians(deg).sin());
        for (mode, expected) in [
            (2, m / (sn * sn)),
            (1, {
                let p = s * (cs * (1.0 - at[1] * t) + sn * at[0] * t);
                1.0 / (p * p)
            }),
        ] {
            let request = DamperRequest {
                body: 0,
                at,
                direction_deg: deg,
                target: Target::Mode(mode),
                mass_ratio: 0.04,
            };
            let d = design_damper(&model, &a.assembly, &a.modes, &request, Tuning::Paper).unwrap();
            assert!(
                (d.modal_mass / expected - 1.0).abs() < 1e-9,
                "mode {mode} at {at:?} along {deg}°: {} vs {expected}",
                d.modal_mass
            );
            assert_eq!(d.repeated_modes, vec![mode]);
        }
    }
    let request = DamperRequest {
        body: 0,
        at: [0.15, 0.10],
        direction_deg: 30.0,
        target: Target::Mode(1),
        mass_ratio: 0.04,
    };
    let d = design_damper(&model, &a.assembly, &a.modes, &request, Tuning::Paper).unwrap();
    let (damped, id) = add_damper(&file, &model, &request, &d);
    let body = damped.bodies.iter().find(|b| b.id == id).unwrap();
    assert_eq!(body.guide_angle_deg, Some(30.0));
    let b = Analysis::new(&Model::check(&damped).unwrap()).unwrap();
    assert_eq!(b.modes.rigid_count(), 0);
    assert_eq!(
        b.assembly.dofs.dofs.last().unwrap().name,
        format!("{id}.x'")
    );
}

/// An isotropic rotor: a 10 kg body guided in x and y on a bushing with kx = ky = 4000 N/m.
fn rotor(ky: f64) -> String {
    format!(
        r#"{{"format": "damperlab-model", "version": 1,
            "bodies": [{{"id": "rotor", "mass": 10, "position": [0, 0], "shape": {{"circle": 0.1}}, "guide": ["x", "y"]}}],
            "springs": [{{"id": "bearing", "kind": "bushing", "from": "ground", "to": "rotor", "at": [0, 0], "kx": 4000, "ky": {ky}}}],
            "loads": [{{"id": "f", "kind": "force", "body": "rotor", "fx": 0.7071067811865476, "fy": 0.7071067811865476}}],
            "analysis": {{"f_min_hz": 2, "f_max_hz": 4.5, "points": 2000}}}}"#
    )
}

/// A repeated frequency has no unique shapes; the effective mass sums over its eigenspace, so
/// the isotropic rotor's M_eff is its 10 kg in every direction (one mode of the basis gave
/// 20 kg at 45°, and "does not move" at 90°), for either mode number, and the design says the
/// target is repeated. Split by 1e-5 it is still one (nearly repeated) eigenspace; split by 2 %
/// the modes are x and y, and along 45° each has M_eff = m / cos² 45° = 20 kg.
#[wasm_bindgen_test(unsupported = test)]
fn repeated_modes_sum_their_participations() {
    for (ky, repeated) in [
        (4000.0, true),
        (4000.0 * (1.0 + 1e-5), true),
        (4080.0, false),
    ] {
        let m = common::model(&rotor(ky));
        let a = Analysis::new(&m).unwrap();
        for mode in [1, 2] {
            for deg in (0..12).map(|k| k as f64 * 15.0) {
                let request = DamperRequest {
                    body: 0,
                    at: [0.03, -0.02],
                    direction_deg: deg,
                    target: Target::Mode(mode),
                    mass_ratio: 0.05,
                };
                let d = design_damper(&m, &a.assembly, &a.modes, &request, Tuning::DenHartog);
                if repeated {
                    let d = d.unwrap();
                    assert!(
                        (d.modal_mass - 10.0).abs() < 1e-9,
                        "ky {ky}, mode {mode}, {deg}°: {}",
                        d.modal_mass
                    );
                    assert_eq!(d.repeated_modes, vec![1, 2]);
                    assert!((d.mass - 0.5).abs() < 1e-10);
                } else if deg == 45.0 {
                    let d = d.unwrap();
                    assert!(
                        (d.modal_mass - 20.0).abs() < 1e-9,
                        "mode {mode}: {}",
                        d.modal_mass
                    );
                    assert_eq!(d.repeated_modes, vec![mode]);
                }
            }
        }
    }
}

/// Den Hartog's two equal peaks for a damper that `add_damper` puts on the isotropic rotor
/// along 45° (a two-DOF host with a repeated frequency, loaded along 45°): the rotor's motion
/// along 45° is an SDOF of its full 10 kg, so its x response has two peaks of equal height
/// ≈ sqrt(1 + 2/μ) times the static deflection (1/4000 m along 45°, 1/(4000√2) in x). With
/// the mass of one mode of the basis (20 kg) the peaks were 50 % unequal.
#[wasm_bindgen_test(unsupported = test)]
fn den_hartog_on_the_isotropic_rotor() {
    let text = rotor(4000.0);
    let file = damperlab::model::ModelFile::from_json(&text).unwrap();
    let m = Model::check(&file).unwrap();
    let a = Analysis::new(&m).unwrap();
    let request = DamperRequest {
        body: 0,
        at: [0.0, 0.0],
        direction_deg: 45.0,
        target: Target::Mode(1),
        mass_ratio: 0.05,
    };
    let d = design_damper(&m, &a.assembly, &a.modes, &request, Tuning::DenHartog).unwrap();
    let peaks = main_peaks(&file, &m, &request, &d, 0);
    let static_x = 1.0 / (4000.0 * 2f64.sqrt());
    let expected = (1.0 + 2.0 / 0.05f64).sqrt() * static_x;
    assert_eq!(peaks.len(), 2, "{peaks:?}");
    assert!((peaks[0] / peaks[1] - 1.0).abs() < 2e-3, "{peaks:?}");
    for p in &peaks {
        assert!((p / expected - 1.0).abs() < 5e-3, "{p} vs {expected}");
    }
    // The basis-dependent mass of the old rule, 20 kg, makes them unequal.
    let mut wrong = d.clone();
    wrong.mass *= 2.0;
    wrong.stiffness *= 2.0;
    wrong.damping *= 2.0;
    let peaks = main_peaks(&file, &m, &request, &wrong, 0);
    assert!((peaks[0] / peaks[1] - 1.0).abs() > 0.1, "{peaks:?}");
}

/// The local maxima of DOF `dof`'s displacement, refined by golden-section search on the direct
/// solve, after `add_damper` has put the design into the model.
fn main_peaks(
    file: &damperlab::model::ModelFile,
    model: &Model,
    request: &DamperRequest,
    design: &damperlab::solver::DamperDesign,
    dof: usize,
) -> Vec<f64> {
    let (damped, _) = add_damper(file, model, request, design);
    let dm = Model::check(&damped).unwrap();
    let b = Analysis::new(&dm).unwrap();
    let r = b.sweep(&dm, None, Quantity::Displacement, Method::Auto);
    let y: Vec<f64> = r.values[dof].iter().map(|v| v.unwrap().norm()).collect();
    let top = y.iter().copied().fold(0.0, f64::max);
    let mut peaks = Vec::new();
    for i in 1..y.len() - 1 {
        if y[i] > y[i - 1] && y[i] >= y[i + 1] && y[i] > 0.2 * top {
            let (lo, hi) = (r.frequencies_hz[i - 1], r.frequencies_hz[i + 1]);
            peaks.push(common::reference_peak(&b, &dm, None, dof, (lo, hi), 5).1);
        }
    }
    peaks
}

/// Den Hartog on a multi-body host: a 10 kg frame on 4000 N/m carrying a 2 kg motor on
/// 1e5 N/m, both guided vertically; the damper goes on the frame for mode 1 (the two move
/// nearly together, 18 rad/s, well below the motor's own mode). M_eff from the mass-normalised
/// shape makes the frame's two peaks equal to 1 %; a damper 20 % too heavy or too light
/// (a wrong effective mass) does not.
#[wasm_bindgen_test(unsupported = test)]
fn den_hartog_on_a_multi_body_host() {
    let text = r#"{"format": "damperlab-model", "version": 1,
        "bodies": [{"id": "frame", "mass": 10, "position": [0, 0], "shape": {"rect": [0.4, 0.1]}, "guide": ["y"]},
                   {"id": "motor", "mass": 2, "position": [0, 0.2], "shape": {"rect": [0.1, 0.1]}, "guide": ["y"]}],
        "springs": [{"id": "mount", "kind": "coil", "from": "ground", "to": "frame", "from_at": [0, -0.2], "to_at": [0, -0.05], "k": 4000},
                    {"id": "motor-mount", "kind": "coil", "from": "frame", "to": "motor", "from_at": [0, 0.05], "to_at": [0, 0.15], "k": 1e5}],
        "loads": [{"id": "f", "kind": "force", "body": "frame", "fy": 1}],
        "analysis": {"f_min_hz": 1.5, "f_max_hz": 4.5, "points": 2000}}"#;
    let file = damperlab::model::ModelFile::from_json(text).unwrap();
    let m = Model::check(&file).unwrap();
    let a = Analysis::new(&m).unwrap();
    let request = DamperRequest {
        body: 0,
        at: [0.2, 0.0],
        direction_deg: 90.0,
        target: Target::Mode(1),
        mass_ratio: 0.05,
    };
    let d = design_damper(&m, &a.assembly, &a.modes, &request, Tuning::DenHartog).unwrap();
    let peaks = main_peaks(&file, &m, &request, &d, 0);
    assert_eq!(peaks.len(), 2, "{peaks:?}");
    assert!((peaks[0] / peaks[1] - 1.0).abs() < 0.01, "{peaks:?}");
    for factor in [0.8, 1.2] {
        let mut wrong = d.clone();
        wrong.mass *= factor;
        wrong.stiffness *= factor;
        wrong.damping *= factor;
        let peaks = main_peaks(&file, &m, &request, &wrong, 0);
        assert!(
            (peaks[0] / peaks[1] - 1.0).abs() > 0.03,
            "×{factor}: {peaks:?}"
        );
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn impossible_requests() {
    let (_, model, a) = builtin("paper-block");
    // The vertical mode does not move the block's centre sideways.
    let sideways = DamperRequest {
        body: 0,
        at: [0.0, 0.0],
        direction_deg: 0.0,
        target: Target::Mode(2),
        mass_ratio: 0.05,
    };
    let e = design_damper(&model, &a.assembly, &a.modes, &sideways, Tuning::Paper)
        .unwrap_err()
        .to_string();
    assert!(e.contains("does not move body \"block\""), "{e}");
    let e = design_damper(
        &model,
        &a.assembly,
        &a.modes,
        &block_request(Target::Mode(9)),
        Tuning::Paper,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("mode 9 does not exist"), "{e}");
    // A mount outside the coordinate range: refused with the limit (it gave a 0 kg damper).
    for at in [[1e300, 0.0], [0.0, -2e6], [f64::NAN, 0.0]] {
        let mut far = block_request(Target::Mode(2));
        far.at = at;
        let e = design_damper(&model, &a.assembly, &a.modes, &far, Tuning::Paper)
            .unwrap_err()
            .to_string();
        assert!(e.contains("within ±1e6 m"), "{e}");
    }
    // A point so far out on the rocking block (1e5 m) that the effective mass, J/r², is below
    // what a damper body may weigh: refused, not written as an invalid model.
    let mut far = block_request(Target::Mode(1));
    far.at = [1e5, 0.0];
    let e = design_damper(&model, &a.assembly, &a.modes, &far, Tuning::Paper)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("the damper would need a mass of") && e.contains("1e-9"),
        "{e}"
    );
    // A frequency target so high that the spring would exceed 1e12 N/m.
    let mut high = block_request(Target::FrequencyHz(1e6));
    high.at = [0.15, 0.1];
    let e = design_damper(&model, &a.assembly, &a.modes, &high, Tuning::Paper)
        .unwrap_err()
        .to_string();
    assert!(e.contains("spring stiffness"), "{e}");
    let mut bad = block_request(Target::Mode(1));
    bad.mass_ratio = -0.1;
    let e = design_damper(&model, &a.assembly, &a.modes, &bad, Tuning::Paper)
        .unwrap_err()
        .to_string();
    assert!(e.contains("mass ratio"), "{e}");
}

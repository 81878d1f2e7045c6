//! The damper designer's plan (the design the panel shows, with its reasons and warnings) and
//! the reducer's "add damper" and baseline, checked against the closed forms of physics.md § 8.
//! Runs natively and in Node.

mod common;

use damperlab::doc::{Action, AppState, DesignTarget, Designer};
use damperlab::draw::design::{
    no_band_text, outline_point, parse_speed, plan, reduction_text, resolved,
};
use damperlab::model::Model;
use damperlab::solver::Analysis;
use damperlab::solver::effect::Comparison;
use wasm_bindgen_test::wasm_bindgen_test;

fn open(slug: &str) -> (damperlab::model::ModelFile, Model, Analysis) {
    common::builtin(slug)
}

fn designer() -> Designer {
    Designer {
        open: true,
        ..Designer::default()
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn the_open_settings_are_filled_in_where_a_damper_does_most() {
    let (file, model, a) = open("paper-block");
    let d = resolved(&designer(), &file, &model, &a);
    assert_eq!(d.host.as_deref(), Some("block"));
    // The top edge's midpoint (the block is 0.3 × 0.2 m about the origin), vertically.
    assert_eq!(d.at, Some([0.0, 0.1]));
    // Of the block's three modes only the vertical one moves that point vertically.
    assert_eq!(d.target, DesignTarget::Mode(2));
    assert_eq!(outline_point(&file, 0, 0.0), Some([0.15, 0.0]));
    assert_eq!(outline_point(&file, 0, 45.0), Some([0.1, 0.1]));
}

#[wasm_bindgen_test(unsupported = test)]
fn the_papers_rule_on_the_block() {
    let (file, model, a) = open("paper-block");
    let p = plan(&designer(), &file, &model, &a, 5.0).unwrap();
    let f2 = a.modes.frequency_hz(1);
    // The block translates in its vertical mode: the effective mass is its mass, 10 kg.
    common::assert_close(p.design.modal_mass, 10.0, 1e-9);
    common::assert_close(p.design.mass, 0.5, 1e-9);
    let w = f2 * std::f64::consts::TAU;
    common::assert_close(p.design.stiffness, 0.5 * w * w, 1e-9);
    assert_eq!(p.design.damping, 0.0);
    let value = |what: &str| {
        p.lines
            .iter()
            .find(|l| l.what == what)
            .unwrap_or_else(|| panic!("no line {what}"))
            .clone()
    };
    assert_eq!(value("effective modal mass").value, "10 kg");
    assert_eq!(value("damper mass m_d").value, "0.5 kg");
    assert!(
        value("damper mass m_d")
            .why
            .contains("5 % of the whole machine's 10 kg")
    );
    assert_eq!(value("dashpot c_d").value, "none");
    assert!(value("Rayleigh damping on it").value.starts_with("ζ ≈"));
    assert!(p.warnings.is_empty(), "{:?}", p.warnings);
    // The model with the damper: valid, one DOF more, no new rigid-body mode.
    let damped = Model::check(&p.file).unwrap();
    let b = Analysis::new(&damped).unwrap();
    assert_eq!(b.assembly.len(), a.assembly.len() + 1);
    assert_eq!(b.modes.rigid_count(), 0);
}

#[wasm_bindgen_test(unsupported = test)]
fn den_hartog_and_mistuning() {
    let (file, model, a) = open("paper-block");
    let d = Designer {
        den_hartog: true,
        mistune: 1.1,
        ..designer()
    };
    let p = plan(&d, &file, &model, &a, 5.0).unwrap();
    let mu: f64 = 0.05;
    let zeta = (3.0 * mu / (8.0 * (1.0 + mu).powi(3))).sqrt();
    common::assert_close(p.design.zeta.unwrap(), zeta, 1e-12);
    let w = a.modes.omega[1];
    common::assert_close(p.design.optimal_damping, 2.0 * zeta * 0.5 * w, 1e-9);
    // The dashpot is that optimum less what the model's Rayleigh β puts across the damper's
    // spring (solver::damper: the damping across the spring is then Den Hartog's).
    common::assert_close(
        p.design.damping,
        p.design.optimal_damping - model.beta * p.design.stiffness,
        1e-12,
    );
    // The spring in the file is the design's, mistuned by 10 %.
    let spring = p
        .file
        .springs
        .iter()
        .find(|s| s.id == "damper-spring")
        .unwrap();
    common::assert_close(spring.k.unwrap(), 1.1 * p.design.stiffness, 1e-12);
    assert!(p.file.dashpots.iter().any(|d| d.id == "damper-dashpot"));
}

#[wasm_bindgen_test(unsupported = test)]
fn a_point_that_barely_moves_and_modes_too_close_are_said() {
    let (file, model, a) = open("paper-block");
    // Nearly horizontal at the top: the vertical mode hardly moves that way.
    let d = Designer {
        direction_deg: 1.0,
        target: DesignTarget::Mode(2),
        at: Some([0.0, 0.1]),
        ..designer()
    };
    let p = plan(&d, &file, &model, &a, 5.0).unwrap();
    assert!(
        p.warnings
            .iter()
            .any(|w| w.contains("barely moves in mode 2")),
        "{:?}",
        p.warnings
    );
    // Exactly horizontal: the mode does not move it at all; the design is refused.
    let d = Designer {
        direction_deg: 0.0,
        ..d
    };
    assert!(
        plan(&d, &file, &model, &a, 5.0)
            .unwrap_err()
            .contains("does not move")
    );
    // A rotor whose two stiffnesses differ by 4 %: its modes are 2 % apart.
    let (rotor_file, rotor) = Model::from_json(
        r#"{"format": "damperlab-model", "version": 1,
            "bodies": [{"id": "rotor", "mass": 10, "position": [0, 0], "shape": {"circle": 0.1}, "guide": ["x", "y"]}],
            "springs": [{"id": "s", "kind": "bushing", "from": "ground", "to": "rotor", "at": [0, 0], "kx": 4000, "ky": 4160}]}"#,
    )
    .unwrap();
    let ra = Analysis::new(&rotor).unwrap();
    let d = Designer {
        direction_deg: 45.0,
        target: DesignTarget::Mode(1),
        at: Some([0.0, 0.0]),
        ..designer()
    };
    let p = plan(&d, &rotor_file, &rotor, &ra, 5.0).unwrap();
    assert!(
        p.warnings
            .iter()
            .any(|w| w.contains("within 10 % of mode 2")),
        "{:?}",
        p.warnings
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn motor_speeds_in_hz_or_rpm() {
    assert_eq!(parse_speed("6"), Ok(6.0));
    assert_eq!(parse_speed(" 6 Hz"), Ok(6.0));
    assert_eq!(parse_speed("360 rpm"), Ok(6.0));
    assert_eq!(parse_speed("360RPM"), Ok(6.0));
    assert_eq!(parse_speed("7,5 hz"), Ok(7.5));
    assert!(parse_speed("fast").unwrap_err().contains("not a number"));
    assert_eq!(
        parse_speed("-3 Hz"),
        Err("a frequency or speed must be more than 0, got -3".to_owned())
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn adding_a_damper_is_one_step_and_keeps_the_model_before_as_baseline() {
    let s = AppState::initial()
        .apply(Action::OpenBuiltin("paper-block".into()))
        .unwrap();
    let (file, model, a) = open("paper-block");
    let p = plan(&designer(), &file, &model, &a, 5.0).unwrap();
    let added = s
        .apply(Action::AddDynamicDamper(Box::new(p.file.clone()), 6.0))
        .unwrap();
    assert_eq!(added.file.bodies.len(), 2);
    assert_eq!(added.history.undo.len(), s.history.undo.len() + 1);
    let baseline = added.baseline.as_ref().unwrap();
    assert_eq!(*baseline.file, *s.file);
    assert_eq!(baseline.label, "before the damper");
    assert_eq!(baseline.target_hz, Some(6.0));
    let undone = added.apply(Action::Undo).unwrap();
    assert_eq!(undone.file, s.file, "undo removes the damper");
    // Present mode refuses it.
    let locked = s.apply(Action::SetPresent(true)).unwrap();
    let refused = locked
        .apply(Action::AddDynamicDamper(Box::new(p.file), 6.0))
        .unwrap();
    assert_eq!(refused.file, locked.file);
    // Settings are brought into range.
    let wild = s
        .apply(Action::SetDesigner(Designer {
            mass_ratio: 9.0,
            mistune: f64::NAN,
            ..designer()
        }))
        .unwrap();
    assert_eq!(wild.designer.mass_ratio, 0.25);
    assert_eq!(wild.designer.mistune, 1.0);
    // A point picked on a body opens the designer there.
    let picked = s
        .apply(Action::SetDamperPoint {
            body: 0,
            at: [0.1, 0.1],
        })
        .unwrap();
    assert_eq!(picked.designer.host.as_deref(), Some("block"));
    assert_eq!(picked.designer.at, Some([0.1, 0.1]));
    // Escape while picking puts the pick down and keeps the designer and its point; a second
    // Escape closes the designer.
    let picking = picked
        .apply(Action::SetTool(damperlab::doc::Tool::DamperPoint))
        .unwrap();
    assert!(picking.designer.open);
    let escaped = picking.apply(Action::Escape).unwrap();
    assert_eq!(escaped.tool, damperlab::doc::Tool::Select);
    assert!(
        escaped.designer.open,
        "Escape while picking closed the designer"
    );
    assert_eq!(escaped.designer.at, Some([0.1, 0.1]));
    assert!(!escaped.apply(Action::Escape).unwrap().designer.open);
    // A mode picked in the frequency table is the one the designer cures (numbered from 1).
    let chosen = escaped.apply(Action::SelectMode(2)).unwrap();
    assert_eq!(chosen.designer.target, DesignTarget::Mode(3));
    // Not while it cures the cursor's frequency.
    let cursor = escaped
        .apply(Action::SetDesigner(Designer {
            target: DesignTarget::Cursor,
            ..escaped.designer.clone()
        }))
        .unwrap();
    assert_eq!(
        cursor.apply(Action::SelectMode(2)).unwrap().designer.target,
        DesignTarget::Cursor
    );
}

/// The output the designer reports on, unless chosen: of the host's, the one the cured mode
/// moves most. At 45° the axis nearest the damper's direction is a coin's toss: for the
/// block's vertical mode (mode 2) it gave the horizontal output, on which the damper read
/// "−1052 %: worse".
#[wasm_bindgen_test(unsupported = test)]
fn the_reported_output_is_the_one_the_mode_moves() {
    use damperlab::draw::design::{default_output, output_for_mode};
    use damperlab::model::Axis;
    let (_, model) = damperlab::catalog::load("paper-block").unwrap();
    let a = Analysis::new(&model).unwrap();
    let probes = damperlab::doc::chart_probes(&model);
    let vertical = probes
        .iter()
        .position(|p| p.body == 0 && p.axis == Axis::Y)
        .unwrap();
    let horizontal = probes
        .iter()
        .position(|p| p.body == 0 && p.axis == Axis::X)
        .unwrap();
    assert_eq!(
        default_output(&probes, Some(0), 45.0),
        horizontal,
        "the old rule's pick"
    );
    for direction in [40.0, 45.0, 90.0] {
        assert_eq!(
            output_for_mode(&probes, (&model, &a), 0, 2, direction),
            vertical
        );
    }
    // The sway (mode 1) moves the block top sideways most.
    assert_eq!(
        output_for_mode(&probes, (&model, &a), 0, 1, 90.0),
        horizontal
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn figures_against_a_baseline_speak_of_the_baseline_not_of_a_damper() {
    // A pinned baseline may differ from the model by a stiffer spring, not a damper: its
    // figures may not say "with the damper". A preview's figures are of the damper.
    let c = |before, after| Comparison {
        frequency_hz: 5.0,
        before,
        after,
    };
    let worse = c(Some(1.0), Some(2.0));
    assert_eq!(
        reduction_text(&worse, false),
        "-100 % (-6.02 dB): worse with the damper"
    );
    assert_eq!(
        reduction_text(&worse, true),
        "-100 % (-6.02 dB): worse than the baseline"
    );
    for (comparison, want) in [
        (c(Some(1.0), None), "this model's response is unbounded"),
        (c(Some(0.0), Some(1.0)), "does not move in the baseline"),
    ] {
        let text = reduction_text(&comparison, true);
        assert!(text.contains(want), "{text}");
        assert!(!text.contains("damper"), "{text}");
    }
    assert!(!no_band_text(true).contains("damper"));
    assert!(no_band_text(false).contains("the damper does not halve"));
}

/// A motor's speed typed as a bare number is read in Hz; where that lies outside the chart's
/// range but the same number in rpm lies inside, the warning says how to type it in rpm.
#[wasm_bindgen_test(unsupported = test)]
fn a_bare_speed_outside_the_range_suggests_rpm() {
    let (file, model, a) = open("paper-block");
    let at = |target| {
        plan(
            &Designer {
                target,
                ..designer()
            },
            &file,
            &model,
            &a,
            5.0,
        )
        .unwrap()
        .warnings
        .join(" ")
    };
    let speed = parse_speed("420").unwrap();
    assert_eq!(speed, 420.0);
    let w = at(DesignTarget::Speed(speed));
    assert!(w.contains("lies outside the chart's range"), "{w}");
    assert!(w.contains("For 420 rpm, type “420 rpm”."), "{w}");
    // 420 rpm is 7 Hz, inside: no warning at all.
    let w = at(DesignTarget::Speed(parse_speed("420 rpm").unwrap()));
    assert!(!w.contains("outside"), "{w}");
    // Far above the range in rpm too: the range, without the suggestion.
    let w = at(DesignTarget::Speed(5000.0));
    assert!(w.contains("lies outside") && !w.contains("rpm”"), "{w}");
}

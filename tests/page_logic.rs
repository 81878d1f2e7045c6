//! The page's non-DOM logic: the reducer, the editable fields, the view transform, the scene
//! and hit-testing, the animation motion, and the chart data. Runs natively and in Node.

mod common;

use damperlab::doc::fields::{apply, field_specs, parse_number, parse_value};
use damperlab::doc::{Action, Animation, AppState, Edit, Source, Target, chart_probes};
use damperlab::draw::chart_data::{ChartGeometry, chart_data};
use damperlab::draw::format::{sig, with_unit};
use damperlab::draw::motion::{displacements, display_scale, largest_motion, model_bounds};
use damperlab::draw::scene::labels::Lettering;
use damperlab::draw::scene::{self, Prim, SceneInput, Style};
use damperlab::draw::view::{Bounds, ViewTransform};
use damperlab::model::{Axis, C64, Model, ModelFile, Probe};
use damperlab::solver::{Analysis, Method, Quantity};
use wasm_bindgen_test::wasm_bindgen_test;

/// A wide font's characters, as Chromium draws the labels on Linux (DejaVu Sans, measured in
/// the page: the names' sample 0.72 em a character at weight 600, the words' 0.52 at 400),
/// where names placed for 0.6 em ran into one another.
const WIDE: Lettering = Lettering {
    names: 0.72,
    words: 0.6,
};

/// The model view's input for `model` at rest in a view of `size`: nothing selected, no grid
/// or handles, no damper's mark, the view itself still to be fitted ([`fitted`]).
fn at_rest<'a>(
    (file, model, probes): (&'a ModelFile, &'a Model, &'a [Probe]),
    size: [f64; 2],
    text_px: f64,
    lettering: Lettering,
) -> SceneInput<'a> {
    SceneInput {
        file,
        model,
        view: &ViewTransform {
            scale: 1.0,
            origin: [0.0, 0.0],
        },
        motion: None,
        selection: None,
        probes,
        size,
        grid: false,
        handles: false,
        text_px,
        lettering,
        damper_mark: None,
        spring_weights: None,
    }
}

/// The view that fits `input`'s model (20 px margin, `reach` m of motion around it), as the
/// page opens it, and the scene drawn in it.
fn fitted(input: SceneInput, reach: f64) -> (ViewTransform, scene::Scene) {
    let view = scene::fit(&input, 20.0, reach);
    let s = scene::build(&SceneInput {
        view: &view,
        ..input
    });
    (view, s)
}

fn edit(state: &AppState, target: Target, key: &str, text: &str) -> AppState {
    state
        .apply(Action::Edit {
            target,
            key: key.to_owned(),
            text: text.to_owned(),
        })
        .expect("an edit always answers")
}

#[wasm_bindgen_test(unsupported = test)]
fn first_visit_opens_the_default_model() {
    let s = AppState::initial();
    assert_eq!(s.source, Source::Builtin("paper-block-damper".to_owned()));
    assert_eq!(s.file.bodies.len(), 2);
    // The file's excitation frequency: the damper's tuning.
    assert!((s.view.excitation_hz.unwrap() - 5.9974).abs() < 1e-12);
    assert!(s.view.playing && s.view.animation == Animation::Mode);
}

#[wasm_bindgen_test(unsupported = test)]
fn a_valid_edit_changes_the_document_and_the_results() {
    let s = AppState::initial();
    let before = Analysis::new(&s.model()).unwrap();
    let t = edit(&s, Target::Spring(0), "ky", "5000");
    assert_eq!(t.revision, s.revision + 1);
    assert_eq!(t.document, s.document, "an edit is not a new document");
    assert_eq!(t.file.springs[0].ky, Some(5000.0));
    assert!(t.edit_error.is_none());
    let after = Analysis::new(&t.model()).unwrap();
    assert!((after.modes.omega[1] - before.modes.omega[1]).abs() > 1e-3);
    // A decimal comma is a decimal point.
    let u = edit(&t, Target::Body(0), "mass", "12,5");
    assert_eq!(u.file.bodies[0].mass, 12.5);
}

#[wasm_bindgen_test(unsupported = test)]
fn an_invalid_edit_is_refused_and_nothing_is_lost() {
    let s = AppState::initial();
    for (text, message) in [
        ("-5", "ky must be ≥ 0, got -5"),
        ("abc", "\"abc\" is not a number"),
        ("", "enter a number"),
        ("1e999", "is too large"),
        ("nan", "\"nan\" is not a number"),
    ] {
        let t = edit(&s, Target::Spring(0), "ky", text);
        assert_eq!(t.file, s.file, "{text}: the document changed");
        assert_eq!(
            t.revision, s.revision,
            "{text}: the results would recompute"
        );
        let e = t.edit_error.as_ref().expect("a message");
        assert_eq!(
            (e.target, e.key.as_str(), e.text.as_str()),
            (Target::Spring(0), "ky", text)
        );
        assert!(e.message.contains(message), "{text}: {}", e.message);
        // The next valid edit clears the message.
        let fixed = edit(&t, Target::Spring(0), "ky", "7000");
        assert!(fixed.edit_error.is_none());
    }
    // A mass of zero is refused by the model's own check, with its words.
    let t = edit(&s, Target::Body(1), "mass", "0");
    assert_eq!(t.edit_error.unwrap().message, "mass must be > 0, got 0");
    // A range with "to" below "from": the analysis section's message.
    let t = edit(&s, Target::Analysis, "f_max_hz", "0.05");
    assert!(
        t.edit_error
            .unwrap()
            .message
            .contains("f_max_hz (0.05 Hz) must be above f_min_hz")
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn opening_files() {
    let s = AppState::initial();
    let bad = s
        .apply(Action::OpenText {
            name: "x.json".into(),
            text: "{ not json".into(),
        })
        .unwrap();
    assert_eq!(bad.file, s.file);
    assert!(
        bad.notice
            .as_ref()
            .unwrap()
            .text
            .contains("“x.json” was not opened")
    );
    assert!(
        bad.notice
            .as_ref()
            .unwrap()
            .text
            .contains("line 1, column 3")
    );
    // A file too large to read is refused unread (the page asks its size first), with why.
    let reason = damperlab::model::file::too_large(5 << 30u64).unwrap();
    assert!(damperlab::model::file::too_large(4 << 20).is_none());
    let huge = s
        .apply(Action::OpenRefused {
            name: "huge.json".into(),
            reason: reason.clone(),
        })
        .unwrap();
    assert_eq!(huge.file, s.file);
    assert_eq!(huge.document, s.document);
    assert_eq!(
        huge.notice.as_ref().unwrap().text,
        format!("“huge.json” was not opened — the current model is kept: {reason}")
    );
    assert!(reason.contains("5368709120 bytes; the largest accepted is 4194304"));
    // A byte-order mark (as Windows editors write) is not part of the JSON.
    let text = damperlab::catalog::get("sdof").unwrap().json;
    let marked = s
        .apply(Action::OpenText {
            name: "bom.json".into(),
            text: format!("\u{feff}{text}"),
        })
        .unwrap();
    assert_eq!(marked.source, Source::File("bom.json".into()));
    let text = damperlab::catalog::get("sdof").unwrap().json.to_owned();
    let good = bad
        .apply(Action::OpenText {
            name: "mine.json".into(),
            text,
        })
        .unwrap();
    assert_eq!(good.source, Source::File("mine.json".into()));
    assert_eq!(good.document, s.document + 1);
    assert!(good.notice.is_none());
    let back = good
        .apply(Action::OpenBuiltin("car-bounce-pitch".into()))
        .unwrap();
    assert_eq!(
        back.file.name.as_deref(),
        Some("Car bounce and pitch (Rao)")
    );
    let none = back
        .apply(Action::OpenBuiltin("nonexistent".into()))
        .unwrap();
    assert!(none.notice.unwrap().text.contains("no built-in model"));
}

#[wasm_bindgen_test(unsupported = test)]
fn no_ops_return_none() {
    let s = AppState::initial();
    assert!(s.apply(Action::Select(None)).is_none());
    assert!(s.apply(Action::SetPlaying(true)).is_none());
    assert!(s.apply(Action::SetExcitation(f64::NAN)).is_none());
    assert!(s.apply(Action::SetAmplitude(f64::INFINITY)).is_none());
    assert!(s.apply(Action::DismissNotice).is_none());
}

#[wasm_bindgen_test(unsupported = test)]
fn view_actions() {
    let s = AppState::initial();
    let t = s.apply(Action::SetExcitation(99.0)).unwrap();
    assert_eq!(t.view.excitation_hz, Some(10.0), "clamped to the sweep");
    let t = t.apply(Action::SetAmplitude(1.7)).unwrap();
    assert_eq!(t.view.amplitude, 1.0);
    let t = t.apply(Action::ToggleOutput(1)).unwrap();
    assert_eq!(t.view.hidden, vec![1]);
    let t = t.apply(Action::ToggleOutput(1)).unwrap();
    assert!(t.view.hidden.is_empty());
    let t = t
        .apply(Action::SetQuantity(Quantity::Acceleration))
        .unwrap();
    assert_eq!(t.view.quantity, Quantity::Acceleration);
    assert_eq!(
        t.revision, s.revision,
        "view changes do not touch the document"
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn outputs_can_be_added_and_removed() {
    let s = AppState::initial();
    let add = |body, at, axis| Action::Apply(Edit::AddOutputOn { body, at, axis });
    let t = s.apply(add(0, Some([0.15, 0.1]), Axis::X)).unwrap();
    let outputs = &t.file.analysis.as_ref().unwrap().outputs;
    assert_eq!(outputs.len(), 3);
    let bad = s.apply(add(9, None, Axis::X)).unwrap();
    assert_eq!(bad.file, s.file);
    assert_eq!(bad.status.as_deref(), Some("no such body"));
    let twice = t.apply(add(0, Some([0.15, 0.1]), Axis::X)).unwrap();
    assert_eq!(twice.file, t.file, "a duplicate is not added");
    assert!(
        twice.status.as_deref().unwrap().contains("already shows"),
        "a duplicate says so: {:?}",
        twice.status
    );
    let hidden = t.apply(Action::ToggleOutput(2)).unwrap();
    let removed = hidden
        .apply(Action::RequestDelete(Target::Output(0)))
        .unwrap();
    assert_eq!(removed.file.analysis.as_ref().unwrap().outputs.len(), 2);
    assert_eq!(
        removed.view.hidden,
        vec![1],
        "hidden indices follow the removal"
    );
    let probes = chart_probes(&removed.model());
    assert_eq!(probes[1].label, "block@0.15,0.1:x");
}

#[wasm_bindgen_test(unsupported = test)]
fn hidden_outputs_stay_with_their_curves_when_a_model_gets_its_first_output() {
    // Without outputs the chart shows the first body's motions; hiding its y and then adding
    // an output must not hide some other curve.
    let (mut file, _) = damperlab::catalog::load("paper-block").unwrap();
    file.analysis.as_mut().unwrap().outputs.clear();
    let s = AppState::initial()
        .apply(Action::OpenText {
            name: "no-outputs.json".into(),
            text: file.to_json(),
        })
        .unwrap();
    assert!(s.model().outputs.is_empty());
    let probes = chart_probes(&s.model());
    let y = probes.iter().position(|p| p.axis == Axis::Y).unwrap();
    let hidden = s.apply(Action::ToggleOutput(y)).unwrap();
    let added = hidden
        .apply(Action::Apply(Edit::AddOutputOn {
            body: 0,
            at: None,
            axis: Axis::X,
        }))
        .unwrap();
    // Now the chart shows just the one new output: the hidden y curve is gone with the list.
    assert_eq!(chart_probes(&added.model()).len(), 1);
    assert!(added.view.hidden.is_empty(), "{:?}", added.view.hidden);
    // Undoing the added output brings the first body's motions back, y still hidden; redo
    // and undo again keep it so.
    let undone = added.apply(Action::Undo).unwrap();
    assert_eq!(undone.view.hidden, vec![y], "undo hides y again");
    let redone = undone.apply(Action::Redo).unwrap();
    assert!(redone.view.hidden.is_empty());
    assert_eq!(redone.apply(Action::Undo).unwrap().view.hidden, vec![y]);
    // An output the student adds is shown, even where the hidden curve was.
    let on_y = hidden
        .apply(Action::Apply(Edit::AddOutputOn {
            body: 0,
            at: None,
            axis: Axis::Y,
        }))
        .unwrap();
    assert_eq!(chart_probes(&on_y.model()).len(), 1);
    assert!(on_y.view.hidden.is_empty(), "{:?}", on_y.view.hidden);
    assert_eq!(
        on_y.apply(Action::Undo).unwrap().view.hidden,
        vec![y],
        "and its undo"
    );
    // Renaming the first body keeps its motions' curves, hidden ones too.
    let renamed = edit(&hidden, Target::Body(0), "id", "frame");
    assert_eq!(renamed.file.bodies[0].id, "frame");
    assert_eq!(renamed.view.hidden, vec![y], "after a rename");
    // Deleting the output by hand brings the motions back as they were drawn: all shown.
    let deleted = added
        .apply(Action::RequestDelete(Target::Output(0)))
        .unwrap();
    assert_eq!(chart_probes(&deleted.model()).len(), probes.len());
    assert!(deleted.view.hidden.is_empty(), "{:?}", deleted.view.hidden);
}

#[wasm_bindgen_test(unsupported = test)]
fn fields_of_every_element_read_and_write_back() {
    for entry in damperlab::catalog::MODELS {
        let (file, model) = Model::from_json(entry.json).unwrap();
        let mut targets = vec![Target::Model, Target::Rayleigh, Target::Analysis];
        targets
            .extend((0..file.analysis.as_ref().map_or(0, |a| a.outputs.len())).map(Target::Output));
        targets.extend((0..file.bodies.len()).map(Target::Body));
        targets.extend((0..file.springs.len()).map(Target::Spring));
        targets.extend((0..file.dashpots.len()).map(Target::Dashpot));
        targets.extend((0..file.loads.len()).map(Target::Load));
        for target in targets {
            let specs = field_specs(&file, &model, target);
            assert!(
                !specs.is_empty(),
                "{}: {target:?} has no fields",
                entry.slug
            );
            let specs: Vec<_> = specs
                .into_iter()
                // Writing a value that is not set (a load at its body's centre, the opening
                // frequency) makes it set; only a derived inertia is checked below.
                .filter(|s| !s.derived || s.key == "inertia")
                .collect();
            for spec in specs {
                // Writing the shown value back leaves the model's meaning unchanged.
                let mut copy = file.clone();
                apply(&mut copy, &model, target, &spec.key, &spec.value.text())
                    .unwrap_or_else(|e| panic!("{} {target:?} {}: {e}", entry.slug, spec.key));
                let mut again = Model::check(&copy).unwrap();
                if spec.derived {
                    // Writing a derived inertia back makes it explicit, with the same value.
                    let Target::Body(j) = target else {
                        panic!("only inertias are derived")
                    };
                    assert_eq!(
                        again.bodies[j].inertia_source,
                        damperlab::model::InertiaSource::Given
                    );
                    again.bodies[j].inertia_source = model.bodies[j].inertia_source;
                }
                assert_eq!(again, model, "{} {target:?} {}", entry.slug, spec.key);
            }
        }
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn derived_inertia_is_shown_and_made_explicit_by_an_edit() {
    let (file, model) = damperlab::catalog::load("paper-block").unwrap();
    let specs = field_specs(&file, &model, Target::Body(0));
    let inertia = specs.iter().find(|s| s.key == "inertia").unwrap();
    assert!(inertia.derived);
    assert!((inertia.value.number().unwrap() - 10.0 * 0.13 / 12.0).abs() < 1e-15);
}

/// A turned guide's motions are named as the frequency table names them, x' and y', and
/// still set through the same keys.
#[wasm_bindgen_test(unsupported = test)]
fn a_turned_guide_names_its_axes_as_the_table_does() {
    let (mut file, _) = damperlab::catalog::load("paper-block").unwrap();
    let labels = |file: &damperlab::model::ModelFile| {
        let model = damperlab::model::Model::check(file).unwrap();
        field_specs(file, &model, Target::Body(0))
            .into_iter()
            .filter(|s| s.key.starts_with("free."))
            .map(|s| s.label)
            .collect::<Vec<_>>()
    };
    assert_eq!(labels(&file), ["moves along x", "moves along y", "rotates"]);
    file.bodies[0].guide = Some(vec![damperlab::model::Axis::X, damperlab::model::Axis::Y]);
    file.bodies[0].guide_angle_deg = Some(30.0);
    assert_eq!(
        labels(&file),
        ["moves along x'", "moves along y'", "rotates"]
    );
    let model = damperlab::model::Model::check(&file).unwrap();
    let table = damperlab::solver::DofMap::new(&model.bodies);
    assert!(
        table.names().iter().any(|n| n.ends_with("x'")),
        "{:?}",
        table.names()
    );
    let mut off = file.clone();
    apply(&mut off, &model, Target::Body(0), "free.x", "false").unwrap();
    assert_eq!(off.bodies[0].guide, Some(vec![damperlab::model::Axis::Y]));
}

/// An output edited in the properties panel into a copy of another is refused, as the
/// output tool and the add-output form refuse one.
#[wasm_bindgen_test(unsupported = test)]
fn an_output_edited_into_another_is_refused() {
    let (file, model) = damperlab::catalog::load("paper-block-damper").unwrap();
    // The damper's output moved onto the block's top, along y: the block-top output.
    let mut edited = file.clone();
    apply(&mut edited, &model, Target::Output(1), "body", "block").unwrap();
    let model = damperlab::model::Model::check(&edited).unwrap();
    apply(&mut edited, &model, Target::Output(1), "at.x", "0").unwrap();
    let model = damperlab::model::Model::check(&edited).unwrap();
    let mut copy = edited.clone();
    assert_eq!(
        apply(&mut copy, &model, Target::Output(1), "at.y", "0.1"),
        Err("the chart already shows block y at that point".to_owned())
    );
    // The same value written to the output it came from is no copy.
    let mut same = file.clone();
    let (_, model) = damperlab::catalog::load("paper-block-damper").unwrap();
    assert_eq!(
        apply(&mut same, &model, Target::Output(0), "at.y", "0.1"),
        Ok(())
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn numbers_as_typed() {
    assert_eq!(parse_number(" 1.5e3 "), Ok(1500.0));
    assert_eq!(parse_number("-0,25"), Ok(-0.25));
    assert!(
        parse_number("1,000.5").is_err(),
        "a thousands comma is not a decimal comma"
    );
    assert!(parse_number("NaN").is_err());
    assert!(parse_number("inf").is_err());
    assert_eq!(
        parse_number("nan"),
        Err("\"nan\" is not a number".to_owned())
    );
    // Relative to the current value.
    assert_eq!(parse_value("×1.5", 100.0), Ok(150.0));
    assert_eq!(parse_value("x2", 3.0), Ok(6.0));
    assert_eq!(parse_value("*0,5", 3.0), Ok(1.5));
    assert_eq!(parse_value("/4", 3.0), Ok(0.75));
    assert_eq!(parse_value("+20 %", 50.0), Ok(60.0));
    assert_eq!(parse_value("-10%", 50.0), Ok(45.0));
    assert_eq!(parse_value("−10 %", 50.0), Ok(45.0));
    assert_eq!(parse_value("7", 50.0), Ok(7.0));
    assert_eq!(parse_value("-7", 50.0), Ok(-7.0));
    assert!(
        parse_value("20 %", 50.0)
            .unwrap_err()
            .contains("with its sign")
    );
    assert!(
        parse_value("/0", 50.0)
            .unwrap_err()
            .contains("divides by zero")
    );
    assert!(
        parse_value("×abc", 50.0)
            .unwrap_err()
            .contains("not a number")
    );
    assert!(
        parse_value("×1e300", 1e300)
            .unwrap_err()
            .contains("too large")
    );
    // A comma that reads as a thousands separator is refused, not taken as a decimal comma.
    for typed in ["1,000", "12,500", "-250,000"] {
        let e = parse_number(typed).unwrap_err();
        assert!(e.contains("without a separator (1000)"), "{typed}: {e}");
    }
    assert_eq!(parse_number("0,125"), Ok(0.125));
    assert_eq!(parse_number("1,25"), Ok(1.25));
    assert_eq!(parse_number("1,0005"), Ok(1.0005));
    // The minus sign − after a relative operator too, and the message quotes what was typed.
    assert_eq!(parse_value("×−2", 3.0), Ok(-6.0));
    assert_eq!(parse_value("/−2", 3.0), Ok(-1.5));
    assert_eq!(
        parse_value("xyz", 3.0),
        Err("\"xyz\" is not a number, nor a change such as ×1.2, /2 or +20 %".to_owned())
    );
    // A relative value is rounded to 12 significant digits: no floating-point noise shown.
    assert_eq!(parse_value("×1.2", 12.0), Ok(14.4));
    assert_eq!(parse_value("+20 %", 17.28), Ok(20.736));
    // A value not set yet (the opening excitation) has nothing to change.
    assert!(
        parse_value("×2", f64::NAN)
            .unwrap_err()
            .contains("there is none yet")
    );
    assert_eq!(parse_value("4.5", f64::NAN), Ok(4.5));
    // A factor of 0 stays 0: said, not silently kept.
    assert!(
        parse_value("+20 %", 0.0)
            .unwrap_err()
            .contains("it is 0: type the number itself")
    );
}

/// Rounding to significant digits holds across the whole range of doubles (a scale factor
/// 10^k overflowed below about 1e-295 and gave NaN).
#[wasm_bindgen_test(unsupported = test)]
fn rounding_to_significant_digits_across_the_range() {
    use damperlab::doc::edit::round_sig;
    assert_eq!(round_sig(0.1 + 1e-17, 6), 0.1);
    assert_eq!(round_sig(123456.789, 3), 123000.0);
    assert_eq!(round_sig(-0.000123456, 2), -0.00012);
    assert_eq!(round_sig(1.2345e-310, 3), 1.23e-310);
    assert_eq!(round_sig(f64::MAX, 3), f64::MAX);
    assert_eq!(round_sig(0.0, 4), 0.0);
    for k in -300..300 {
        let x = 7.654321 * 10f64.powi(k);
        let r = round_sig(x, 3);
        assert!(
            r.is_finite() && (r - x).abs() <= 5e-3 * x.abs(),
            "{x:e} → {r:e}"
        );
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn view_transform_round_trips_fits_and_zooms_about_the_cursor() {
    let bounds = Bounds {
        min: [-0.2, -0.1],
        max: [0.2, 0.3],
    };
    let v = ViewTransform::fit(bounds, [800.0, 400.0], 20.0);
    // Height limits: 360 px for 0.4 m.
    assert!((v.scale - 900.0).abs() < 1e-9);
    let c = v.to_screen(bounds.centre());
    assert!((c[0] - 400.0).abs() < 1e-9 && (c[1] - 200.0).abs() < 1e-9);
    // y up in the model is down on screen.
    assert!(v.to_screen([0.0, 0.3])[1] < v.to_screen([0.0, -0.1])[1]);
    for p in [[0.0, 0.0], [0.13, -0.07], [-5.0, 2.0]] {
        let back = v.to_world(v.to_screen(p));
        assert!((back[0] - p[0]).abs() < 1e-12 && (back[1] - p[1]).abs() < 1e-12);
    }
    let cursor = [123.0, 77.0];
    let under = v.to_world(cursor);
    let z = v.zoomed_about(cursor, 2.0, v.scale);
    assert!((z.scale - 1800.0).abs() < 1e-9);
    let still = z.to_screen(under);
    assert!((still[0] - cursor[0]).abs() < 1e-9 && (still[1] - cursor[1]).abs() < 1e-9);
    let far = z.zoomed_about(cursor, 1e9, v.scale);
    assert!(
        (far.scale - 200.0 * v.scale).abs() < 1e-6,
        "zoom is bounded"
    );
    let p = v.panned([10.0, -5.0]);
    assert_eq!(
        p.to_screen([0.0, 0.0]),
        [v.origin[0] + 10.0, v.origin[1] - 5.0]
    );
    let (metres, px) = v.scale_bar(200.0);
    assert_eq!(metres, 0.2);
    assert!((px - 180.0).abs() < 1e-9);
}

fn scene_of(
    slug: &str,
    motion: Option<&[[f64; 3]]>,
) -> (damperlab::draw::scene::Scene, ViewTransform) {
    let (file, model) = damperlab::catalog::load(slug).unwrap();
    let view = ViewTransform::fit(model_bounds(&file, &model), [800.0, 500.0], 30.0);
    let probes = chart_probes(&model);
    let input = SceneInput {
        file: &file,
        model: &model,
        view: &view,
        motion,
        selection: Some(Target::Spring(2)),
        probes: &probes,
        size: [800.0, 500.0],
        grid: false,
        handles: false,
        text_px: 12.8,
        lettering: Lettering::ESTIMATE,
        damper_mark: None,
        spring_weights: None,
    };
    (scene::build(&input), view)
}

#[wasm_bindgen_test(unsupported = test)]
fn the_scene_draws_every_element_and_clicks_find_them() {
    let (s, view) = scene_of("paper-block-damper", None);
    for target in [
        Target::Body(0),
        Target::Body(1),
        Target::Spring(0),
        Target::Spring(1),
        Target::Spring(2),
        Target::Load(0),
    ] {
        assert!(
            s.items.iter().any(|i| i.target == Some(target)),
            "{target:?} is not drawn"
        );
    }
    assert!(
        s.items
            .iter()
            .filter(|i| i.target == Some(Target::Spring(2)))
            .all(|i| i.selected)
    );
    assert!(
        s.items.iter().any(|i| i.style == Style::Ground),
        "no ground hatching"
    );
    assert!(
        s.items
            .iter()
            .any(|i| matches!(&i.prim, Prim::Text { text, .. } if text == "0.1 m")),
        "scale bar"
    );
    // A click in the block, away from everything else, selects the block.
    assert_eq!(
        scene::hit(&s, view.to_screen([-0.08, -0.05]), scene::HIT_TOLERANCE),
        Some(Target::Body(0))
    );
    // On the left bushing.
    assert_eq!(
        scene::hit(&s, view.to_screen([-0.15, -0.10]), scene::HIT_TOLERANCE),
        Some(Target::Spring(0))
    );
    // On the damper's coil, between block top (0.10) and the damper's bottom (0.135).
    assert_eq!(
        scene::hit(&s, view.to_screen([0.0, 0.118]), scene::HIT_TOLERANCE),
        Some(Target::Spring(2))
    );
    // Empty space.
    assert_eq!(scene::hit(&s, [2.0, 2.0], scene::HIT_TOLERANCE), None);
    // The undeformed outline appears only when the model moves.
    assert!(!s.items.iter().any(|i| i.style == Style::Ghost));
}

#[wasm_bindgen_test(unsupported = test)]
fn moving_bodies_move_their_drawing_and_springs_follow() {
    let still = scene_of("paper-block-damper", None).0;
    let motion = [[0.01, 0.0, 0.0], [0.0, 0.02, 0.0]];
    let (moved, view) = scene_of("paper-block-damper", Some(&motion));
    assert!(moved.items.iter().any(|i| i.style == Style::Ghost));
    let outline = |s: &damperlab::draw::scene::Scene, t| {
        s.items
            .iter()
            .find(|i| i.target == Some(t) && i.style == Style::Body)
            .map(|i| i.prim.clone())
            .unwrap()
    };
    let (Prim::Polygon(a), Prim::Polygon(b)) = (
        outline(&still, Target::Body(0)),
        outline(&moved, Target::Body(0)),
    ) else {
        panic!()
    };
    for (p, q) in a.iter().zip(&b) {
        assert!((q[0] - p[0] - 0.01 * view.scale).abs() < 1e-9 && (q[1] - p[1]).abs() < 1e-9);
    }
    // The coil's ends move with the block (0.01 right) and the damper (0.02 up).
    let coil = |s: &damperlab::draw::scene::Scene| match s
        .items
        .iter()
        .find(|i| i.target == Some(Target::Spring(2)))
        .map(|i| i.prim.clone())
    {
        Some(Prim::Polyline(points)) => (points[0], *points.last().unwrap()),
        _ => panic!("no coil"),
    };
    let ((a0, a1), (b0, b1)) = (coil(&still), coil(&moved));
    assert!((b0[0] - a0[0] - 0.01 * view.scale).abs() < 1e-9);
    assert!((b1[1] - a1[1] + 0.02 * view.scale).abs() < 1e-9);
}

#[wasm_bindgen_test(unsupported = test)]
fn animation_motion_is_scaled_and_cycles() {
    let (file, model) = damperlab::catalog::load("paper-block-damper").unwrap();
    let a = Analysis::new(&model).unwrap();
    let dofs = &a.assembly.dofs;
    let shape: Vec<C64> = a.modes.shape(1).iter().map(|v| C64::new(*v, 0.0)).collect();
    let scale = display_scale(&file, &model, dofs, &shape, 0.5);
    let size = model_bounds(&file, &model).size();
    assert!((largest_motion(&file, &model, dofs, &shape) * scale - 0.06 * size).abs() < 1e-12);
    let at0 = displacements(&model, dofs, &shape, 0.0, scale);
    let at_half = displacements(&model, dofs, &shape, std::f64::consts::PI, scale);
    for (p, q) in at0.iter().zip(&at_half) {
        for k in 0..3 {
            assert!(
                (p[k] + q[k]).abs() < 1e-12,
                "half a cycle later the motion is reversed"
            );
        }
    }
    assert_eq!(
        display_scale(&file, &model, dofs, &[C64::new(0.0, 0.0); 4], 0.5),
        0.0
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn chart_data_has_curves_markers_and_clips_undamped_peaks() {
    let (_, model) = damperlab::catalog::load("two-dof-absorber").unwrap();
    let a = Analysis::new(&model).unwrap();
    let probes = chart_probes(&model);
    let rows = a.assembly.probe_matrix(&model, &probes);
    let mut freqs = damperlab::solver::sweep_frequencies(&model.sweep, &a.modes, a.poles.as_ref());
    freqs.push(a.modes.frequency_hz(0)); // exactly on the pole: a resonance
    freqs.sort_by(f64::total_cmp);
    let r = a.response_at(
        &model,
        Some(&rows),
        &freqs,
        Quantity::Displacement,
        Method::Auto,
    );
    let d = chart_data(&r, &probes, &[], &a.modes, true, 3.0);
    assert_eq!(d.curves.len(), 2);
    assert_eq!(d.markers.len(), 2);
    assert_eq!(d.panels.len(), 1, "translations only: one amplitude panel");
    let clip = d.panels[0].clip.expect("undamped peaks are clipped");
    assert!(d.panels[0].unbounded, "the point on the pole is unbounded");
    for c in &d.curves {
        assert!(
            c.points
                .iter()
                .all(|p| p.amplitude.is_finite() && p.amplitude <= clip && p.amplitude >= 0.0)
        );
        assert!(
            c.points.iter().any(|p| p.clipped && p.phase_deg.is_none()),
            "the pole point is marked"
        );
    }
    assert!(
        d.panels[0].y_range.0 > 0.0 && d.panels[0].y_range.1 > clip,
        "a log axis above zero, with the clip inside"
    );
    let hidden = chart_data(&r, &probes, &[0], &a.modes, false, 3.0);
    assert_eq!(hidden.curves.len(), 1);
    assert_eq!(hidden.curves[0].index, 1);
    assert_eq!(hidden.panels[0].y_range.0, 0.0);
    // A damped model is not clipped.
    let (_, m2) = damperlab::catalog::load("paper-block-damper").unwrap();
    let a2 = Analysis::new(&m2).unwrap();
    let p2 = chart_probes(&m2);
    let r2 = a2.sweep(
        &m2,
        Some(&a2.assembly.probe_matrix(&m2, &p2)),
        Quantity::Displacement,
        Method::Auto,
    );
    assert!(
        chart_data(&r2, &p2, &[], &a2.modes, true, 6.0).panels[0]
            .clip
            .is_none()
    );
    // A baseline that peaks above the current curves (the model before its damper) widens the
    // axis to hold its peak, drawn whole: it was cut at the current curves' top and marked as
    // clipped in their colour.
    use damperlab::draw::chart_data::{Comparison, Role};
    let mut before = r2.clone();
    for row in &mut before.values {
        for v in row.iter_mut().flatten() {
            *v *= 30.0;
        }
    }
    let rows: Vec<Option<usize>> = (0..p2.len()).map(Some).collect();
    let top = before
        .values
        .iter()
        .flatten()
        .flatten()
        .map(|c| c.norm())
        .fold(0.0, f64::max);
    for log in [true, false] {
        let d = chart_data(&r2, &p2, &[], &a2.modes, log, 6.0).with_comparisons(
            &[Comparison {
                role: Role::Baseline,
                response: &before,
                rows: &rows,
            }],
            &[],
            None,
        );
        let panel = &d.panels[0];
        assert!(
            panel.cap >= top && panel.y_range.1 >= top,
            "{panel:?} below {top}"
        );
        assert!(panel.clip.is_none());
        assert!(d.curves.iter().all(|c| c.points.iter().all(|p| !p.clipped)));
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn motions_the_load_does_not_excite_are_exact_zeros_without_phase() {
    // A vertical force at the centre of a block on two like bushings placed symmetrically:
    // the block's sway and rock are decoupled from its bounce, so x and rz stay exactly 0.
    let (_, model) = Model::from_json(
        r#"{"format": "damperlab-model", "version": 1,
            "bodies": [{"id": "b", "mass": 10, "position": [0, 0], "shape": {"rect": [0.4, 0.2]}}],
            "springs": [
              {"id": "l", "kind": "bushing", "from": "ground", "to": "b", "at": [-0.2, -0.1], "kx": 2500, "ky": 7100},
              {"id": "r", "kind": "bushing", "from": "ground", "to": "b", "at": [0.2, -0.1], "kx": 2500, "ky": 7100}],
            "loads": [{"id": "f", "kind": "force", "body": "b", "at": [0, 0], "fy": 10}],
            "rayleigh": {"alpha": 0.1}}"#,
    )
    .unwrap();
    let a = Analysis::new(&model).unwrap();
    let probes = chart_probes(&model);
    let rows = a.assembly.probe_matrix(&model, &probes);
    let r = a.sweep(&model, Some(&rows), Quantity::Displacement, Method::Auto);
    let d = chart_data(&r, &probes, &[], &a.modes, true, 3.0);
    assert_eq!(d.panels.len(), 2);
    let (translations, rotations) = (&d.panels[0], &d.panels[1]);
    assert!(!translations.silent, "y moves");
    assert!(rotations.silent, "rz does not");
    for c in &d.curves {
        let moves = probes[c.index].axis == Axis::Y;
        for p in &c.points {
            assert_eq!(p.amplitude > 0.0, moves, "{} at {} Hz", c.label, p.f_hz);
            assert_eq!(p.phase_deg.is_some(), moves, "no phase for a motion of 0");
        }
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn chart_geometry_maps_pixels_to_frequency() {
    let g = ChartGeometry {
        x_px: (80.0, 480.0),
        f_range: (0.0, 10.0),
    };
    assert_eq!(g.frequency_at(280.0), 5.0);
    assert_eq!(g.frequency_at(0.0), 0.0, "clamped");
    assert_eq!(g.frequency_at(9999.0), 10.0);
    assert_eq!(g.x_of(2.5), 180.0);
}

#[wasm_bindgen_test(unsupported = test)]
fn numbers_with_units() {
    assert_eq!(with_unit(0.00327, "m"), "3.27 mm");
    assert_eq!(with_unit(1.278e-4, "m"), "127.8 µm");
    assert_eq!(with_unit(2.5, "m/s²"), "2.5 m/s²");
    assert_eq!(with_unit(0.0021, "m/s"), "2.1 mm/s");
    assert_eq!(with_unit(0.5, "rad"), "500 mrad");
    assert_eq!(with_unit(3.0e-9, "rad"), "3 nrad");
    assert_eq!(
        with_unit(9.99996e-4, "m"),
        "1 mm",
        "rounded up to the next prefix"
    );
    assert_eq!(with_unit(2.5e6, "N/m"), "2.5 MN/m");
    assert_eq!(with_unit(1e12, "N/m"), "1000 GN/m");
    assert_eq!(
        with_unit(0.1083, "kg·m²"),
        "0.1083 kg·m²",
        "no prefix on the kilogram"
    );
    assert_eq!(with_unit(1e-3, "kg"), "0.001 kg");
    assert_eq!(
        with_unit(1500.0, "m"),
        "1500 m",
        "no kilometres for a machine"
    );
    assert_eq!(with_unit(-2e-5, "m"), "-20 µm");
    assert_eq!(with_unit(0.0, "m"), "0 m");
    assert_eq!(
        with_unit(1e-20, "m"),
        "1e-20 m",
        "below the prefixes: plain"
    );
    assert_eq!(sig(5.99741779, 4), "5.997");
    assert_eq!(sig(9.39957992, 4), "9.4");
    assert_eq!(sig(1234567.0, 4), "1.235e6");
}

#[wasm_bindgen_test(unsupported = test)]
fn motion_of_another_model_moves_nothing_and_does_not_panic() {
    // Results may trail the document by a frame: a new body has DOFs the animated shape lacks.
    let (file, model) = damperlab::catalog::load("paper-block-damper").unwrap();
    let a = Analysis::new(&model).unwrap();
    let dofs = &a.assembly.dofs;
    assert_eq!(display_scale(&file, &model, dofs, &[], 0.5), 0.0);
    assert_eq!(
        largest_motion(&file, &model, dofs, &[C64::new(1.0, 0.0)]),
        0.0
    );
    let still = displacements(&model, dofs, &[], 0.0, 1.0);
    assert!(still.iter().all(|q| *q == [0.0; 3]));
}

/// Every built-in model, fitted into a projector's model view and a phone's, at the page's
/// text size and with large text: no label overprints another label or a load or output
/// marker, and everything drawn (labels included, and the animation's excursion) is inside the
/// view.
#[wasm_bindgen_test(unsupported = test)]
fn labels_never_overprint_and_the_fit_shows_everything() {
    use damperlab::draw::scene::labels::{Rect, font_px, text_box};
    let overlap = |a: &Rect, b: &Rect| a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];
    for entry in damperlab::catalog::MODELS {
        let (file, model) = damperlab::catalog::load(entry.slug).unwrap();
        let probes = chart_probes(&model);
        // The estimate's width, and a wide font's as the page measures it (DejaVu Sans at
        // weight 600, where names placed for 0.6 em ran into one another).
        for (size, text_px, lettering) in [
            ([390.0, 400.0], 12.8, Lettering::ESTIMATE),
            ([350.0, 300.0], 20.0, Lettering::ESTIMATE),
            ([800.0, 500.0], 12.8, Lettering::ESTIMATE),
            ([390.0, 400.0], 12.8, WIDE),
            ([350.0, 300.0], 20.0, WIDE),
            ([800.0, 500.0], 20.0, WIDE),
        ] {
            let reach = damperlab::draw::motion::excursion(&file, &model, 1.0);
            let (view, s) = fitted(
                at_rest((&file, &model, &probes), size, text_px, lettering),
                reach,
            );
            let what = format!("{} at {size:?}, {text_px} px, {lettering:?}", entry.slug);
            // Inside the view, with the excursion: the model's outline grown by it is inside.
            let ink = scene::extent(&s).unwrap();
            assert!(
                ink[0] >= 0.0 && ink[1] >= 0.0 && ink[2] <= size[0] && ink[3] <= size[1],
                "{what}: drawn outside the view: {ink:?}"
            );
            let b = model_bounds(&file, &model);
            let lo = view.to_screen([b.min[0] - reach, b.max[1] + reach]);
            let hi = view.to_screen([b.max[0] + reach, b.min[1] - reach]);
            assert!(
                lo[0] >= -1e-6
                    && lo[1] >= -1e-6
                    && hi[0] <= size[0] + 1e-6
                    && hi[1] <= size[1] + 1e-6,
                "{what}: the motion leaves the view"
            );
            // The model is not shrunk to a dot to make room.
            assert!(
                hi[0] - lo[0] > size[0] / 4.0 || hi[1] - lo[1] > size[1] / 4.0,
                "{what}: tiny"
            );
            let labels: Vec<(Rect, String, Style)> = s
                .items
                .iter()
                .filter_map(|i| match &i.prim {
                    Prim::Text { at, text, align }
                        if matches!(
                            i.style,
                            Style::BodyLabel | Style::LoadLabel | Style::OutputLabel
                        ) =>
                    {
                        Some((
                            text_box(
                                *at,
                                text,
                                *align,
                                font_px(i.style, text_px),
                                lettering.em(i.style),
                            ),
                            text.clone(),
                            i.style,
                        ))
                    }
                    _ => None,
                })
                .collect();
            for (k, (a, ta, _)) in labels.iter().enumerate() {
                // A label with no free place is left out; the built-in models have room.
                assert!(!ta.is_empty(), "{what}: a label was left out");
                for (b, tb, _) in &labels[k + 1..] {
                    assert!(!overlap(a, b), "{what}: \"{ta}\" overprints \"{tb}\"");
                }
            }
            // Load and output labels keep clear of every marker (their own included).
            let markers: Vec<[f64; 2]> = s
                .items
                .iter()
                .filter(|i| i.style == Style::Output)
                .filter_map(|i| match &i.prim {
                    Prim::Circle { centre, .. } => Some(*centre),
                    _ => None,
                })
                .collect();
            for (r, text, _) in &labels {
                for m in &markers {
                    let cross = [m[0] - 7.0, m[1] - 7.0, m[0] + 7.0, m[1] + 7.0];
                    assert!(
                        !overlap(r, &cross),
                        "{what}: \"{text}\" is drawn on an output marker"
                    );
                }
            }
        }
    }
}

/// The model view's strain-energy weights: each spring drawn with its share of the mode's
/// strain energy, the larger shares written beside it, and hit-testing as wide as the line.
#[wasm_bindgen_test(unsupported = test)]
fn springs_are_drawn_by_their_strain_energy_and_hit_as_drawn() {
    let (file, model) = damperlab::catalog::load("paper-block-damper").unwrap();
    let a = Analysis::new(&model).unwrap();
    // Mode 2's energy alone, as the page derives it for the animated mode.
    let mode = damperlab::solver::mode_energy(&model, &a.assembly, &a.modes, 1).unwrap();
    let weights = damperlab::draw::glass::spring_weights(&mode).unwrap();
    let view = ViewTransform::fit(model_bounds(&file, &model), [800.0, 500.0], 30.0);
    let probes = chart_probes(&model);
    let s = scene::build(&SceneInput {
        file: &file,
        model: &model,
        view: &view,
        motion: None,
        selection: None,
        probes: &probes,
        size: [800.0, 500.0],
        grid: false,
        handles: false,
        text_px: 12.8,
        lettering: Lettering::ESTIMATE,
        damper_mark: None,
        spring_weights: Some(&weights),
    });
    for (k, w) in weights.iter().enumerate() {
        let items: Vec<_> = s
            .items
            .iter()
            .filter(|i| i.target == Some(Target::Spring(k)) && i.style != Style::ShareLabel)
            .collect();
        assert!(!items.is_empty());
        assert!(items.iter().all(|i| i.weight == Some(*w)));
        let label = format!("{} %", sig(w * 100.0, 2));
        let labelled = s.items.iter().any(|i| {
            i.style == Style::ShareLabel
                && i.target == Some(Target::Spring(k))
                && matches!(&i.prim, Prim::Text { text, .. } if *text == label)
        });
        assert_eq!(labelled, *w >= scene::SHARE_LABEL, "spring {k}: {label}");
    }
    // Nothing but springs carries a weight.
    assert!(
        s.items
            .iter()
            .filter(|i| i.weight.is_some())
            .all(|i| matches!(i.target, Some(Target::Spring(_))))
    );

    // A line drawn 5 px wider is hit 2.5 px farther from its centre line.
    let line = |weight| scene::Scene {
        items: vec![scene::Item {
            prim: Prim::Polyline(vec![[0.0, 0.0], [100.0, 0.0]]),
            style: Style::Spring,
            target: Some(Target::Spring(0)),
            selected: false,
            handle: None,
            weight,
        }],
        text_px: 12.8,
        lettering: Lettering::ESTIMATE,
    };
    let beside = [50.0, scene::HIT_TOLERANCE + 2.0];
    assert_eq!(scene::hit(&line(None), beside, scene::HIT_TOLERANCE), None);
    assert_eq!(
        scene::hit(&line(Some(1.0)), beside, scene::HIT_TOLERANCE),
        Some(Target::Spring(0))
    );
    assert_eq!(line(Some(1.0)).items[0].extra_width(), scene::WEIGHT_PX);
    assert_eq!(line(Some(0.0)).items[0].extra_width(), 0.0);
}

/// Metres and radians never share an axis: the car's bumper (m) and pitch (rad) are on two
/// panels, each with its own unit and range, and hiding the rotation leaves one panel.
#[wasm_bindgen_test(unsupported = test)]
fn rotations_get_their_own_panel() {
    let (_, model) = damperlab::catalog::load("car-bounce-pitch").unwrap();
    let a = Analysis::new(&model).unwrap();
    let probes = chart_probes(&model);
    assert_eq!(
        probes
            .iter()
            .filter(|p| p.axis == damperlab::model::Axis::Rz)
            .count(),
        1
    );
    let rows = a.assembly.probe_matrix(&model, &probes);
    let r = a.sweep(&model, Some(&rows), Quantity::Displacement, Method::Auto);
    let d = chart_data(&r, &probes, &[], &a.modes, true, 1.0);
    assert_eq!(d.panels.len(), 2);
    assert!(!d.panels[0].rotation && d.panels[1].rotation);
    assert_eq!((d.panels[0].unit, d.panels[1].unit), ("m", "rad"));
    assert!(d.panels[0].y_label.ends_with("(m)") && d.panels[1].y_label.ends_with("(rad)"));
    for c in &d.curves {
        let on = &d.panels[c.panel];
        assert_eq!(
            on.rotation,
            probes[c.index].axis == damperlab::model::Axis::Rz,
            "{}",
            c.label
        );
        // Every point inside its own panel's range.
        assert!(
            c.points.iter().all(|p| p.amplitude <= on.y_range.1),
            "{}",
            c.label
        );
    }
    let pitch = probes
        .iter()
        .position(|p| p.axis == damperlab::model::Axis::Rz)
        .unwrap();
    let only = chart_data(&r, &probes, &[pitch], &a.modes, true, 1.0);
    assert_eq!(only.panels.len(), 1);
    assert!(!only.panels[0].rotation);
    assert!(only.curves.iter().all(|c| c.panel == 0));
}

/// Outputs are named for people, with the motion they read; a model's own label is kept.
#[wasm_bindgen_test(unsupported = test)]
fn outputs_have_readable_names() {
    use damperlab::draw::chart_data::output_name;
    let (_, car) = damperlab::catalog::load("car-bounce-pitch").unwrap();
    let names: Vec<String> = chart_probes(&car)
        .iter()
        .map(|p| output_name(&car, p))
        .collect();
    assert_eq!(
        names,
        ["front bumper — vertical (y)", "pitch — rotation (rz)"]
    );
    let (_, block) = damperlab::catalog::load("paper-block").unwrap();
    let names: Vec<String> = chart_probes(&block)
        .iter()
        .map(|p| output_name(&block, p))
        .collect();
    for name in &names {
        assert!(!name.contains('@') && !name.contains(':'), "{name}");
        assert!(name.starts_with("block"), "{name}");
    }
    // A label that says its motion is not followed by the same word again.
    assert_eq!(
        names,
        ["block top, vertical (y)", "block top, horizontal (x)"]
    );
    let (_, sdof) = damperlab::catalog::load("sdof").unwrap();
    assert_eq!(
        output_name(&sdof, &chart_probes(&sdof)[0]),
        "mass — vertical (y)"
    );
}

/// A marked natural frequency says on hover whether the shown outputs have its peak: on the
/// car, a mode is a mix of bounce and pitch and both outputs peak at both; an output at the
/// node of a mode has no peak there and the note says why.
#[wasm_bindgen_test(unsupported = test)]
fn a_natural_frequency_without_a_peak_is_explained() {
    use damperlab::draw::chart_data::{has_peak_near, marker_note};
    let (_, model) = damperlab::catalog::load("two-dof-absorber").unwrap();
    let a = Analysis::new(&model).unwrap();
    let probes = chart_probes(&model);
    let rows = a.assembly.probe_matrix(&model, &probes);
    let r = a.sweep(&model, Some(&rows), Quantity::Displacement, Method::Auto);
    let d = chart_data(&r, &probes, &[], &a.modes, true, 1.0);
    for &(mode, f) in &d.markers {
        assert!(has_peak_near(&d, f), "mode {mode}");
        assert!(marker_note(&d, mode, f).contains("the peak of its resonance"));
    }
    // A flat response has no peak anywhere: the note says the mode hardly moves the outputs.
    let mut flat = d.clone();
    for c in &mut flat.curves {
        for p in &mut c.points {
            p.amplitude = 1.0;
            p.clipped = false;
        }
    }
    let (mode, f) = flat.markers[0];
    assert!(!has_peak_near(&flat, f));
    let note = marker_note(&flat, mode, f);
    assert!(
        note.starts_with(&format!("Mode {mode} at ")) && note.contains("hardly moves them"),
        "{note}"
    );
}

/// A mount off its body is found (and only then): every built-in model has its mounts on
/// their bodies; moving a bushing 0.5 m off the block is pointed out, with the nearest point
/// of the outline.
#[wasm_bindgen_test(unsupported = test)]
fn a_mount_off_its_body_is_pointed_out() {
    use damperlab::draw::advice::{detached_mounts, detached_note};
    for entry in damperlab::catalog::MODELS {
        let (file, model) = damperlab::catalog::load(entry.slug).unwrap();
        assert_eq!(detached_mounts(&file, &model), Vec::new(), "{}", entry.slug);
        assert_eq!(detached_note(&file, &model), None, "{}", entry.slug);
    }
    let (mut file, model) = damperlab::catalog::load("paper-block").unwrap();
    let i = file
        .springs
        .iter()
        .position(|s| s.kind == damperlab::model::LinkKind::Bushing && s.to == "block")
        .expect("a bushing under the block");
    let b = file
        .bodies
        .iter()
        .find(|b| b.id == "block")
        .unwrap()
        .clone();
    let Some(damperlab::model::Shape::Rect([w, _])) = b.shape else {
        panic!("a rectangle")
    };
    let at = file.springs[i].at.unwrap();
    file.springs[i].at = Some([b.position[0] + 0.5 * w + 0.5, at[1]]);
    let found = detached_mounts(&file, &model);
    assert_eq!(found.len(), 1, "{found:?}");
    assert_eq!(found[0].link, file.springs[i].id);
    assert!((found[0].nearest[0] - (b.position[0] + 0.5 * w)).abs() < 1e-12);
    let note = detached_note(&file, &model).unwrap();
    assert!(
        note.contains(&file.springs[i].id) && note.contains("0.5 m off its outline"),
        "{note}"
    );
}

/// A description's "6.00 Hz" beside a table's 5.997 Hz gets a word on why; figures that agree
/// to four digits, and numbers far from any mode, get none.
#[wasm_bindgen_test(unsupported = test)]
fn a_rounded_frequency_in_the_description_is_explained() {
    use damperlab::draw::advice::description_note;
    let note = description_note(
        "A damper tuned to 6.00 Hz on a 3 kg block.",
        &[3.254, 5.997],
    )
    .unwrap();
    assert!(note.contains("“6.00 Hz” is mode 2's 5.997 Hz"), "{note}");
    assert_eq!(description_note("f = 3.183 Hz exactly.", &[3.18310]), None);
    assert_eq!(
        description_note("Driven at 50 Hz, far above.", &[3.2, 5.9]),
        None
    );
    assert_eq!(description_note("No figures at all.", &[1.0]), None);
    // Every built-in model: the note, if any, names a mode the model has.
    for entry in damperlab::catalog::MODELS {
        let (file, model) = damperlab::catalog::load(entry.slug).unwrap();
        let a = Analysis::new(&model).unwrap();
        let f: Vec<f64> = (0..a.modes.len())
            .map(|i| a.modes.frequency_hz(i))
            .collect();
        if let Some(n) = description_note(file.description.as_deref().unwrap_or(""), &f) {
            assert!(n.contains("mode "), "{}: {n}", entry.slug);
        }
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn a_hidden_output_stays_hidden_while_its_body_is_dragged_and_edited() {
    // The opening model's outputs are points on its block: a drag moves them with it, a
    // field moves one; the curve is the same output and stays hidden.
    let s = AppState::initial();
    assert!(chart_probes(&s.model()).len() >= 2);
    let hidden = s.apply(Action::ToggleOutput(1)).unwrap();
    let mut t = hidden.apply(Action::BeginGesture).unwrap();
    for k in 1..=3 {
        t = t
            .apply(Action::Preview(Edit::MoveBody {
                body: 0,
                by: [0.01 * k as f64, 0.0],
            }))
            .unwrap();
        assert_eq!(t.view.hidden, vec![1], "frame {k} of the drag");
    }
    let done = t.apply(Action::CommitGesture).unwrap();
    assert_eq!(done.view.hidden, vec![1]);
    let undone = done.apply(Action::Undo).unwrap();
    assert_eq!(undone.view.hidden, vec![1], "after undo");
    let moved = edit(&undone, Target::Output(1), "at.x", "0.123");
    assert_ne!(moved.file, undone.file, "the field moved the output");
    assert_eq!(moved.view.hidden, vec![1], "after its point is typed");
}

/// A model too dense for its names (the generated 500-body chain in a phone's view): the
/// names that find no free place are left out rather than printed over each other, in a wide
/// font (as Chromium draws them on Linux, where names placed for a narrower one ran together).
#[wasm_bindgen_test(unsupported = test)]
fn a_crowded_model_leaves_out_the_names_it_has_no_room_for() {
    use damperlab::draw::scene::labels::{font_px, text_box};
    let file = damperlab::catalog::generated_chain(500, false);
    let model = Model::check(&file).unwrap();
    let probes = chart_probes(&model);
    let size = [390.0, 300.0];
    let (_, s) = fitted(
        SceneInput {
            selection: Some(Target::Body(250)),
            ..at_rest((&file, &model, &probes), size, 12.8, WIDE)
        },
        0.0,
    );
    let names: Vec<_> = s
        .items
        .iter()
        .filter(|i| i.style == Style::BodyLabel)
        .filter_map(|i| match &i.prim {
            Prim::Text { at, text, align } => Some((text.clone(), *at, *align)),
            _ => None,
        })
        .collect();
    assert_eq!(names.len(), 500);
    let shown: Vec<_> = names.iter().filter(|n| !n.0.is_empty()).collect();
    assert!(
        !shown.is_empty() && shown.len() < 100,
        "{} names shown",
        shown.len()
    );
    let boxes: Vec<_> = shown
        .iter()
        .map(|(t, at, a)| text_box(*at, t, *a, font_px(Style::BodyLabel, 12.8), WIDE.names))
        .collect();
    for (k, a) in boxes.iter().enumerate() {
        for b in &boxes[k + 1..] {
            assert!(
                !(a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]),
                "{a:?} overprints {b:?}"
            );
        }
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn undo_brings_back_a_deleted_hidden_output_hidden() {
    // Hide output 0, delete it, add it again (shown: the student added it), then undo both:
    // the model is as it began, and so is its hidden curve.
    let s = AppState::initial();
    let hidden = s.apply(Action::ToggleOutput(0)).unwrap();
    assert_eq!(hidden.view.hidden, vec![0]);
    let output = hidden.file.analysis.as_ref().unwrap().outputs[0].clone();
    let deleted = hidden
        .apply(Action::RequestDelete(Target::Output(0)))
        .unwrap();
    assert!(deleted.view.hidden.is_empty());
    let again = deleted
        .apply(Action::Apply(Edit::AddOutputOn {
            body: 0,
            at: output.at,
            axis: output.axis,
        }))
        .unwrap();
    assert!(again.view.hidden.is_empty(), "an added output is drawn");
    let once = again.apply(Action::Undo).unwrap();
    assert!(once.view.hidden.is_empty());
    let twice = once.apply(Action::Undo).unwrap();
    assert_eq!(twice.file, hidden.file);
    assert_eq!(
        twice.view.hidden,
        vec![0],
        "the deleted output comes back hidden"
    );
    // Toggling a curve is no step of its own: an undo of an edit that keeps the curves keeps
    // what was toggled since.
    let edited = edit(&s, Target::Body(0), "mass", "12");
    let toggled = edited.apply(Action::ToggleOutput(1)).unwrap();
    assert_eq!(toggled.apply(Action::Undo).unwrap().view.hidden, vec![1]);
}

/// While a damper is designed its mark (a double arrow along its direction and the word
/// "damper" on a card) is drawn at its point, where the point's own output labels sat: they
/// keep clear of it, with large text and a wide font as on a projector.
#[wasm_bindgen_test(unsupported = test)]
fn labels_keep_clear_of_the_designed_dampers_mark() {
    use damperlab::draw::scene::labels::{Rect, font_px, text_box};
    let (file, model) = damperlab::catalog::load("paper-block").unwrap();
    let probes = chart_probes(&model);
    let overlap = |a: &Rect, b: &Rect| a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];
    for (size, text_px, lettering) in [
        ([320.0, 400.0], 20.0, WIDE),
        ([600.0, 500.0], 12.8, Lettering::ESTIMATE),
    ] {
        let (_, s) = fitted(
            SceneInput {
                // The block's top edge, vertically: where the designer puts it first.
                damper_mark: Some(([0.0, 0.1], 90.0)),
                ..at_rest((&file, &model, &probes), size, text_px, lettering)
            },
            0.0,
        );
        let mark: Vec<Rect> = s
            .items
            .iter()
            .filter_map(|i| match (&i.prim, i.style) {
                (Prim::Text { at, text, align }, Style::DraftLabel) => Some(text_box(
                    *at,
                    text,
                    *align,
                    font_px(i.style, text_px),
                    lettering.em(i.style),
                )),
                (Prim::Arrow { from, to }, Style::Draft) => Some([
                    from[0].min(to[0]) - 2.0,
                    from[1].min(to[1]),
                    from[0].max(to[0]) + 2.0,
                    from[1].max(to[1]),
                ]),
                _ => None,
            })
            .collect();
        assert_eq!(mark.len(), 3, "two arrows and the word");
        let labels: Vec<(Rect, &str)> = s
            .items
            .iter()
            .filter_map(|i| match &i.prim {
                Prim::Text { at, text, align }
                    if matches!(
                        i.style,
                        Style::OutputLabel | Style::LoadLabel | Style::BodyLabel
                    ) && !text.is_empty() =>
                {
                    Some((
                        text_box(
                            *at,
                            text,
                            *align,
                            font_px(i.style, text_px),
                            lettering.em(i.style),
                        ),
                        text.as_str(),
                    ))
                }
                _ => None,
            })
            .collect();
        assert!(
            labels.iter().any(|l| l.1.contains("block top")),
            "{labels:?}"
        );
        for (r, text) in &labels {
            for m in &mark {
                assert!(
                    !overlap(r, m),
                    "{size:?}: \"{text}\" {r:?} under the damper's mark {m:?}"
                );
            }
            // And inside the view: stacked where no side is free, not cut at its edge.
            assert!(
                r[0] >= 0.0 && r[1] >= 0.0 && r[2] <= size[0] && r[3] <= size[1],
                "{size:?}: \"{text}\" {r:?} leaves the view"
            );
        }
    }
}

/// `f` of the model view of `file` fitted into `size` as the page opens it.
fn fitted_with<R>(file: &ModelFile, size: [f64; 2], f: impl FnOnce(&SceneInput) -> R) -> R {
    let model = Model::check(file).unwrap();
    let probes = chart_probes(&model);
    let input = at_rest((file, &model, &probes), size, 12.8, WIDE);
    let view = scene::fit(&input, 20.0, 0.0);
    f(&SceneInput {
        view: &view,
        ..input
    })
}

/// The model view of `file` fitted into `size` as the page opens it, and its scene.
fn fitted_scene(file: &ModelFile, size: [f64; 2]) -> (ViewTransform, scene::Scene, scene::Detail) {
    fitted_with(file, size, |input| {
        let detail = scene::Detail::of(input);
        (*input.view, scene::build(input), detail)
    })
}

/// The 500-body chain fitted into the lecture layout's model view (about 430 × 440 px) is
/// 0.8 px a body: its thousand bushings' 14 px squares and their ground hatching would be a
/// smear that takes most of an animation frame to paint. It is drawn plain; the catalogue's
/// models, a 30-body chain and the large chain zoomed in are drawn in full.
#[wasm_bindgen_test(unsupported = test)]
fn a_crowded_view_draws_links_plainly_and_every_other_in_full() {
    let size = [430.0, 440.0];
    let chain = damperlab::catalog::generated_chain(500, true);
    let (view, plain, detail) = fitted_scene(&chain, size);
    assert_eq!(detail, scene::Detail::Plain);
    // No hatching, no crosses: a bushing is a small square's outline, a coil a straight line.
    assert!(!plain.items.iter().any(|i| i.style == Style::Ground));
    let drawn_for = |target: Target| -> Vec<&scene::Item> {
        plain
            .items
            .iter()
            .filter(|it| it.target == Some(target))
            .collect()
    };
    for (i, _) in chain.springs.iter().enumerate() {
        let drawn = drawn_for(Target::Spring(i));
        assert_eq!(drawn.len(), 1, "spring {i}");
        let Prim::Polyline(square) = &drawn[0].prim else {
            panic!("spring {i} is not a square's outline")
        };
        assert_eq!(square.len(), 5, "spring {i}");
        assert_eq!(square[0], square[4], "spring {i}: not closed");
        let side = (square[1][0] - square[0][0]).hypot(square[1][1] - square[0][1]);
        assert!((side - 6.0).abs() < 1e-9, "spring {i}: side {side}");
    }
    for (i, _) in chain.dashpots.iter().enumerate() {
        let drawn = drawn_for(Target::Dashpot(i));
        // The line and its piston's bar: told from a spring by its shape, not only its colour.
        assert!(
            matches!(&drawn[..], [it] if matches!(&it.prim, Prim::Segments(s) if s.len() == 2)),
            "dashpot {i}: {drawn:?}"
        );
    }
    // Every body's outline is still drawn (and so clickable).
    for j in 0..chain.bodies.len() {
        assert!(
            plain
                .items
                .iter()
                .any(|it| it.style == Style::Body && it.target == Some(Target::Body(j)))
        );
    }

    // Zoomed in 40× about the chain's middle: some 13 bodies in view, drawn in full.
    let middle = view.to_screen([250.0 * 0.4, 0.0]);
    let zoomed = view.zoomed_about(middle, 40.0, view.scale);
    let model = Model::check(&chain).unwrap();
    let probes = chart_probes(&model);
    let input = SceneInput {
        view: &zoomed,
        ..at_rest((&chain, &model, &probes), size, 12.8, WIDE)
    };
    assert_eq!(scene::Detail::of(&input), scene::Detail::Full);
    let full = scene::build(&input);
    assert!(full.items.iter().any(|i| i.style == Style::Ground));

    // Crowding is the links' spacing, not their number against the view's area: the chain
    // fitted into a projector's wide view is still 2.3 px a body (1280 × 720) or 3.6
    // (1920 × 1080), and the 100-body chain in the lecture layout 3.2.
    for (bodies, size) in [(500, [1280.0, 720.0]), (500, [1920.0, 1080.0]), (100, size)] {
        let (_, _, detail) = fitted_scene(&damperlab::catalog::generated_chain(bodies, true), size);
        assert_eq!(detail, scene::Detail::Plain, "{bodies} bodies in {size:?}");
    }
    for bodies in [1, 3, 10, 30] {
        for size in [size, [1280.0, 720.0]] {
            let chain = damperlab::catalog::generated_chain(bodies, true);
            let (_, _, detail) = fitted_scene(&chain, size);
            assert_eq!(detail, scene::Detail::Full, "{bodies} bodies in {size:?}");
        }
    }
    // Panning does not change it (cells fixed to the model), nor does the mode's motion.
    let panned = ViewTransform {
        scale: view.scale,
        origin: [view.origin[0] + 7.0, view.origin[1] - 5.0],
    };
    let moved: Vec<[f64; 3]> = (0..chain.bodies.len())
        .map(|j| [0.01 * j as f64, -0.02, 0.1])
        .collect();
    let input = SceneInput {
        view: &panned,
        motion: Some(&moved[..]),
        ..at_rest((&chain, &model, &probes), size, 12.8, WIDE)
    };
    assert_eq!(scene::Detail::of(&input), scene::Detail::Plain);
    for entry in damperlab::catalog::MODELS {
        let (file, _) = damperlab::catalog::load(entry.slug).unwrap();
        for size in [size, [320.0, 240.0], [800.0, 500.0]] {
            let (_, _, detail) = fitted_scene(&file, size);
            assert_eq!(detail, scene::Detail::Full, "{} in {size:?}", entry.slug);
        }
    }
}

/// The crowding figures that `scene::CROWDED`'s documentation quotes, and a model whose every
/// mount is a spring and a dashpot at one point (a Kelvin–Voigt mount, 2 links a cell), which
/// is not crowded.
#[wasm_bindgen_test(unsupported = test)]
fn crowding_counts_links_per_occupied_cell() {
    let fitted = |file: &ModelFile, size: [f64; 2]| {
        fitted_with(file, size, |input| {
            (scene::crowding(input), scene::Detail::of(input))
        })
    };
    let lecture = [430.0, 440.0];
    for (bodies, size, expected) in [
        (30, lecture, 1.77),
        (40, lecture, 2.38),
        (60, lecture, 3.56),
        (100, lecture, 6.66),
        (500, lecture, 31.5),
        (500, [1280.0, 720.0], 8.9),
    ] {
        let chain = damperlab::catalog::generated_chain(bodies, true);
        let (crowding, detail) = fitted(&chain, size);
        assert!(
            (crowding - expected).abs() < 0.01 * expected,
            "{bodies} bodies in {size:?}: {crowding}"
        );
        let plain = crowding > scene::CROWDED;
        assert_eq!(detail == scene::Detail::Plain, plain, "{bodies} bodies");
    }
    for entry in damperlab::catalog::MODELS {
        let (file, _) = damperlab::catalog::load(entry.slug).unwrap();
        assert_eq!(fitted(&file, lecture).0, 1.0, "{}", entry.slug);
    }
    // The paper's block with a dashpot beside each of its bushings.
    let (file, _) = damperlab::catalog::load("paper-block").unwrap();
    let mut value = serde_json::to_value(&file).unwrap();
    let dashpots: Vec<serde_json::Value> = file
        .springs
        .iter()
        .map(|s| {
            serde_json::json!({
                "id": format!("{}-dashpot", s.id), "kind": "bushing", "from": s.from,
                "to": s.to, "at": s.at, "cx": 20.0, "cy": 20.0
            })
        })
        .collect();
    // The file calls its dashpots "dampers" (format v1).
    value["dampers"] = serde_json::Value::Array(dashpots);
    let paired = ModelFile::from_value(&value).unwrap();
    assert_eq!(paired.dashpots.len(), 2);
    for size in [lecture, [320.0, 240.0]] {
        assert_eq!(
            fitted(&paired, size),
            (2.0, scene::Detail::Full),
            "{size:?}"
        );
    }
}

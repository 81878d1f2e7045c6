//! The planar editor without a browser: the reducer's tools, gestures, history and deletion,
//! the fields' tables, autosave's envelope, snapping, and the pointer state machine driven by
//! synthetic pointer events. Runs natively and in Node.

mod common;

use damperlab::doc::autosave::{self, Stored};
use damperlab::doc::edit::{self, PLATE_THICKNESS_M, STEEL_DENSITY};
use damperlab::doc::{
    Action, AppState, BodyShape, Edit, Grip, HISTORY_LIMIT, Handle, MassFrom, PointEnd, Source,
    Target, Tool,
};
use damperlab::draw::interaction::{Context, Interaction, Out, Pointer, PointerKind};
use damperlab::draw::motion::model_bounds;
use damperlab::draw::scene::{self, Align, Prim, SceneInput, Style};
use damperlab::draw::snap::{self, SnapKind};
use damperlab::draw::view::ViewTransform;
use damperlab::model::{Axis, LinkKind, LoadKind, Model, ModelFile, Shape};
use damperlab::solver::Analysis;
use wasm_bindgen_test::wasm_bindgen_test;

fn apply(s: &AppState, action: Action) -> AppState {
    s.apply(action).unwrap_or_else(|| s.clone())
}

fn edit(s: &AppState, e: Edit) -> AppState {
    apply(s, Action::Apply(e))
}

fn new_model() -> AppState {
    apply(&AppState::initial(), Action::NewModel)
}

/// A new model with one 0.4 × 0.2 m steel plate centred at the origin.
fn one_block() -> AppState {
    edit(
        &new_model(),
        Edit::AddBody {
            shape: Shape::Rect([0.4, 0.2]),
            centre: [0.0, 0.0],
            mass: MassFrom::Given(10.0),
        },
    )
}

fn frequencies(s: &AppState) -> Vec<f64> {
    Analysis::new(&s.model()).unwrap().modes.frequencies_hz()
}

#[wasm_bindgen_test(unsupported = test)]
fn a_new_model_has_nothing_but_ground_and_is_undoable() {
    let s = AppState::initial();
    let n = apply(&s, Action::NewModel);
    assert!(n.file.bodies.is_empty() && n.file.springs.is_empty());
    assert_eq!(n.source, Source::New);
    assert_eq!(n.document, s.document + 1, "the view fits the new model");
    assert!(n.revision > s.revision);
    assert!(Analysis::new(&n.model()).unwrap().modes.is_empty());
    let back = apply(&n, Action::Undo);
    assert_eq!(back.file, s.file, "undo brings the model back");
    assert_eq!(back.source, s.source);
    assert!(back.revision > n.revision, "the revision only goes up");
}

#[wasm_bindgen_test(unsupported = test)]
fn a_drawn_body_gets_its_mass_from_a_plate_and_derives_its_inertia() {
    let s = edit(
        &new_model(),
        Edit::AddBody {
            shape: Shape::Rect([0.3, 0.2]),
            centre: [0.1, 0.05],
            mass: MassFrom::Plate {
                density: STEEL_DENSITY,
                thickness: PLATE_THICKNESS_M,
            },
        },
    );
    let b = &s.file.bodies[0];
    // 0.3 × 0.2 × 0.01 m³ of steel: 4.71 kg.
    assert_eq!(b.mass, 4.71);
    assert_eq!(b.inertia, None);
    assert_eq!(b.id, "body1");
    let j = s.model().bodies[0].inertia;
    assert!((j - 4.71 * (0.09 + 0.04) / 12.0).abs() < 1e-15);
    assert_eq!(
        s.selection,
        Some(Target::Body(0)),
        "the new part is selected"
    );
    // A body that nothing holds is a normal state: three rigid-body modes.
    let a = Analysis::new(&s.model()).unwrap();
    assert_eq!(a.modes.rigid_count(), 3);
    let advice = damperlab::draw::advice::missing(&s.model(), &a).unwrap();
    assert!(advice.contains("“body1” (x, y, rz)"), "{advice}");
    assert!(advice.contains("Add a spring to ground"), "{advice}");
}

#[wasm_bindgen_test(unsupported = test)]
fn the_chart_of_a_model_without_a_load_says_what_would_drive_it() {
    use damperlab::draw::advice::{Undriven, undriven};
    // An empty model: the modes table speaks, the chart does not.
    assert_eq!(undriven(&new_model().model()), None);
    let s = one_block();
    let why = undriven(&s.model()).expect("a body without a load");
    assert_eq!(why, Undriven::NoLoad);
    let note = why.chart();
    assert!(
        note.contains("Force (F)") && note.contains("Unbalance pair (U)"),
        "{note}"
    );
    // Its response is zero everywhere, which is what the note explains.
    let s = edit(
        &s,
        Edit::AddBushing {
            at: [-0.2, -0.1],
            pick: 0.01,
        },
    );
    let s = edit(
        &s,
        Edit::AddBushing {
            at: [0.2, -0.1],
            pick: 0.01,
        },
    );
    let m = s.model();
    let a = Analysis::new(&m).unwrap();
    assert!(a.assembly.harmonic_forces(&m).is_zero());
    let t = edit(
        &s,
        Edit::AddLoad {
            kind: LoadKind::Force,
            at: [0.0, 0.0],
            pick: 0.01,
        },
    );
    assert_eq!(undriven(&t.model()), None, "a force drives it");
    // The engine on its mounts without its unbalance: a periodic load only, which the chart
    // and the run-up do not apply (the glass box's Periodic load view does).
    let (mut file, model) = damperlab::catalog::load("engine-mount").unwrap();
    assert_eq!(undriven(&model), None);
    file.loads.retain(|l| l.kind == LoadKind::Periodic);
    let m = Model::check(&file).unwrap();
    assert_eq!(undriven(&m), Some(Undriven::PeriodicOnly));
    assert!(Undriven::PeriodicOnly.chart().contains("Periodic load"));
    let a = Analysis::new(&m).unwrap();
    assert!(a.assembly.harmonic_forces(&m).is_zero());
}

#[wasm_bindgen_test(unsupported = test)]
fn bushings_join_the_topmost_body_to_the_one_under_it_or_to_ground() {
    let s = one_block();
    let s = edit(
        &s,
        Edit::AddBody {
            shape: Shape::Rect([0.1, 0.1]),
            centre: [0.1, 0.05],
            mass: MassFrom::Given(1.0),
        },
    );
    // On the small body, which lies over the block: small body to block.
    let t = edit(
        &s,
        Edit::AddBushing {
            at: [0.12, 0.06],
            pick: 0.01,
        },
    );
    let b = &t.file.springs[0];
    assert_eq!((b.from.as_str(), b.to.as_str()), ("body1", "body2"));
    assert_eq!(b.kind, LinkKind::Bushing);
    assert_eq!(b.at, Some([0.12, 0.06]));
    // On the block alone: block to ground.
    let t = edit(
        &t,
        Edit::AddBushing {
            at: [-0.15, -0.1],
            pick: 0.01,
        },
    );
    let b = &t.file.springs[1];
    assert_eq!((b.from.as_str(), b.to.as_str()), ("ground", "body1"));
    // Outside every body: refused with the reason, nothing changes.
    let u = edit(
        &t,
        Edit::AddBushing {
            at: [1.0, 1.0],
            pick: 0.01,
        },
    );
    assert_eq!(u.file, t.file);
    assert!(u.status.as_deref().unwrap().contains("click on a body"));
    assert_eq!(u.revision, t.revision);
}

#[wasm_bindgen_test(unsupported = test)]
fn coil_springs_and_dashpots_end_on_bodies_or_ground() {
    let s = one_block();
    let t = edit(
        &s,
        Edit::AddCoil {
            dashpot: false,
            from: [0.0, -0.3],
            to: [0.0, -0.1],
            pick: 0.01,
        },
    );
    let c = &t.file.springs[0];
    assert_eq!((c.from.as_str(), c.to.as_str()), ("ground", "body1"));
    assert_eq!(c.k, Some(edit::NEW_COIL_K));
    assert_eq!(t.selection, Some(Target::Spring(0)));
    let t = edit(
        &t,
        Edit::AddCoil {
            dashpot: true,
            from: [0.1, -0.3],
            to: [0.1, -0.1],
            pick: 0.01,
        },
    );
    assert_eq!(t.file.dashpots[0].c, Some(edit::NEW_DASHPOT_C));
    assert_eq!(t.selection, Some(Target::Dashpot(0)));
    for (from, to, reason) in [
        ([1.0, 1.0], [1.0, 2.0], "between two points of ground"),
        ([0.0, 0.0], [0.1, 0.05], "both ends are on body “body1”"),
    ] {
        let u = edit(
            &t,
            Edit::AddCoil {
                dashpot: false,
                from,
                to,
                pick: 0.01,
            },
        );
        assert_eq!(u.file, t.file);
        assert!(
            u.status.as_deref().unwrap().contains(reason),
            "{:?}",
            u.status
        );
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn loads_outputs_and_guides_from_their_tools() {
    let s = one_block();
    let s = edit(
        &s,
        Edit::AddLoad {
            kind: LoadKind::Force,
            at: [0.1, 0.1],
            pick: 0.01,
        },
    );
    assert_eq!(s.file.loads[0].kind, LoadKind::Force);
    assert_eq!(s.file.loads[0].fy, Some(edit::NEW_FORCE_N));
    let s = edit(
        &s,
        Edit::AddLoad {
            kind: LoadKind::UnbalancePair,
            at: [0.0, 0.0],
            pick: 0.01,
        },
    );
    assert_eq!(s.file.loads[1].id, "motors1");
    assert_eq!(s.file.loads[1].direction_deg, Some(90.0));
    let s = edit(
        &s,
        Edit::AddOutput {
            at: [0.2, 0.1],
            axis: Axis::Y,
            pick: 0.01,
        },
    );
    let o = &s.file.analysis.as_ref().unwrap().outputs[0];
    assert_eq!(
        (o.body.as_str(), o.at, o.axis),
        ("body1", Some([0.2, 0.1]), Axis::Y)
    );
    let s = edit(
        &s,
        Edit::SetGuide {
            body: 0,
            free: [false, true, false],
            angle_deg: 0.0,
        },
    );
    assert_eq!(s.file.bodies[0].guide, Some(vec![Axis::Y]));
    assert_eq!(s.model().bodies[0].free, [false, true, false]);
    let refused = edit(
        &s,
        Edit::SetGuide {
            body: 0,
            free: [false; 3],
            angle_deg: 0.0,
        },
    );
    assert_eq!(refused.file, s.file);
    assert!(refused.status.unwrap().contains("at least one motion"));
    // Back to all three: no guide at all in the file.
    let free = edit(
        &s,
        Edit::SetGuide {
            body: 0,
            free: [true; 3],
            angle_deg: 0.0,
        },
    );
    assert_eq!(free.file.bodies[0].guide, None);
}

#[wasm_bindgen_test(unsupported = test)]
fn deleting_a_body_asks_names_its_dependents_and_undo_restores_everything() {
    let s = AppState::initial();
    let asked = apply(&s, Action::RequestDelete(Target::Body(0)));
    assert_eq!(
        asked.file, s.file,
        "nothing goes before the student confirms"
    );
    let pending = asked.pending_delete.clone().unwrap();
    assert_eq!(
        pending.dependents,
        vec![
            Target::Spring(0),
            Target::Spring(1),
            Target::Spring(2),
            Target::Load(0),
            Target::Output(0)
        ]
    );
    assert_eq!(
        pending.question,
        "Delete body “block” and the springs “left”, “right” and “damper-spring”, the load “motors” and the output “frame (block top)” attached to it?"
    );
    let cancelled = apply(&asked, Action::CancelDelete);
    assert!(cancelled.pending_delete.is_none());
    assert_eq!(cancelled.file, s.file);
    let done = apply(&asked, Action::ConfirmDelete);
    assert_eq!(done.file.bodies.len(), 1);
    assert!(done.file.springs.is_empty() && done.file.loads.is_empty());
    assert_eq!(done.file.analysis.as_ref().unwrap().outputs.len(), 1);
    assert!(Model::check(&done.file).is_ok(), "no dangling reference");
    let undone = apply(&done, Action::Undo);
    assert_eq!(
        undone.file, s.file,
        "undo restores the body and all that went with it"
    );
    // A part without dependents goes at once.
    let gone = apply(&s, Action::RequestDelete(Target::Spring(2)));
    assert_eq!(gone.file.springs.len(), 2);
    assert!(gone.pending_delete.is_none());
}

#[wasm_bindgen_test(unsupported = test)]
fn renaming_a_body_updates_every_reference() {
    let s = AppState::initial();
    let t = apply(
        &s,
        Action::Edit {
            target: Target::Body(0),
            key: "id".into(),
            text: "frame".into(),
        },
    );
    assert!(t.edit_error.is_none(), "{:?}", t.edit_error);
    assert_eq!(t.file.bodies[0].id, "frame");
    assert!(
        t.file
            .springs
            .iter()
            .all(|s| s.from != "block" && s.to != "block")
    );
    assert_eq!(t.file.springs[2].from, "frame");
    assert_eq!(t.file.loads[0].body, "frame");
    assert_eq!(t.file.analysis.as_ref().unwrap().outputs[0].body, "frame");
    assert_eq!(frequencies(&t), frequencies(&s), "a name changes no number");
    // A taken or malformed id is refused with the checker's words.
    for (id, message) in [
        ("damper", "duplicate id \"damper\""),
        ("a.b", "must not contain '.'"),
        ("ground", "reserved"),
    ] {
        let u = apply(
            &t,
            Action::Edit {
                target: Target::Body(0),
                key: "id".into(),
                text: id.into(),
            },
        );
        assert_eq!(u.file, t.file);
        let e = u.edit_error.unwrap();
        assert!(e.message.contains(message), "{id}: {}", e.message);
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn a_drag_is_one_undo_step_and_a_cancelled_one_leaves_nothing() {
    let s = AppState::initial();
    let begun = apply(&s, Action::BeginGesture);
    let mut t = begun.clone();
    for k in 1..=10 {
        t = apply(
            &t,
            Action::Preview(Edit::MoveBody {
                body: 0,
                by: [0.01 * k as f64, 0.0],
            }),
        );
    }
    // Previews are relative to where the drag began: the last one counts.
    assert_eq!(t.file.bodies[0].position, [0.1, 0.0]);
    assert!(
        t.history.undo.len() == s.history.undo.len(),
        "no step while dragging"
    );
    let done = apply(&t, Action::CommitGesture);
    assert_eq!(done.history.undo.len(), s.history.undo.len() + 1);
    let undone = apply(&done, Action::Undo);
    assert_eq!(undone.file, s.file);
    let redone = apply(&undone, Action::Redo);
    assert_eq!(redone.file, done.file);

    // A drag that ends where it began adds no step.
    let t = apply(
        &apply(&s, Action::BeginGesture),
        Action::Preview(Edit::MoveBody {
            body: 0,
            by: [0.05, 0.0],
        }),
    );
    let t = apply(
        &t,
        Action::Preview(Edit::MoveBody {
            body: 0,
            by: [0.0, 0.0],
        }),
    );
    let done = apply(&t, Action::CommitGesture);
    assert_eq!(done.history.undo.len(), s.history.undo.len());
    assert_eq!(done.file, s.file);

    // Escape or pointercancel mid-drag: the document as it was.
    let t = apply(
        &apply(&s, Action::BeginGesture),
        Action::Preview(Edit::MoveBody {
            body: 0,
            by: [0.05, 0.02],
        }),
    );
    assert_ne!(t.file, s.file);
    let cancelled = apply(&t, Action::CancelGesture);
    assert_eq!(cancelled.file, s.file);
    assert!(cancelled.gesture.is_none());
    assert!(
        cancelled.revision > t.revision,
        "the results recompute for the restored model"
    );
    assert_eq!(cancelled.history, s.history);
}

#[wasm_bindgen_test(unsupported = test)]
fn an_edit_that_changes_nothing_is_no_step() {
    let s = AppState::initial();
    let same = apply(
        &s,
        Action::Edit {
            target: Target::Spring(0),
            key: "ky".into(),
            text: "7100".into(),
        },
    );
    assert_eq!(same.history, s.history);
    assert_eq!(same.revision, s.revision);
    let nudge = edit(
        &s,
        Edit::Nudge {
            target: Target::Body(0),
            by: [0.0, 0.0],
        },
    );
    assert_eq!(nudge.history, s.history);
}

#[wasm_bindgen_test(unsupported = test)]
fn two_hundred_steps_undo_and_redo_and_the_revision_only_goes_up() {
    let s = AppState::initial();
    let mut t = s.clone();
    let mut files = vec![t.file.clone()];
    let mut revisions = vec![t.revision];
    for k in 1..=250 {
        t = apply(
            &t,
            Action::Edit {
                target: Target::Spring(0),
                key: "kx".into(),
                text: format!("{}", 2000 + k),
            },
        );
        files.push(t.file.clone());
        revisions.push(t.revision);
    }
    const { assert!(HISTORY_LIMIT >= 200) };
    for k in (0..250).rev() {
        t = apply(&t, Action::Undo);
        assert_eq!(t.file, files[k], "undo step {}", 250 - k);
        revisions.push(t.revision);
    }
    assert!(!t.can_undo());
    for file in &files[1..] {
        t = apply(&t, Action::Redo);
        assert_eq!(t.file, *file);
        revisions.push(t.revision);
    }
    assert!(!t.can_redo());
    assert!(
        revisions.windows(2).all(|w| w[1] > w[0]),
        "the revision never goes down"
    );
    // A new edit after undo clears what could be redone.
    let u = apply(
        &apply(&t, Action::Undo),
        Action::Edit {
            target: Target::Spring(0),
            key: "kx".into(),
            text: "1234".into(),
        },
    );
    assert!(!u.can_redo());
}

#[wasm_bindgen_test(unsupported = test)]
fn moving_a_body_takes_its_springs_loads_and_outputs_along() {
    let s = AppState::initial();
    let t = edit(
        &s,
        Edit::MoveBody {
            body: 0,
            by: [0.1, 0.05],
        },
    );
    assert_eq!(t.file.bodies[0].position, [0.1, 0.05]);
    assert_eq!(
        t.file.springs[0].at,
        Some([-0.05, -0.05]),
        "its bushing to ground"
    );
    assert_eq!(
        t.file.springs[2].from_at,
        Some([0.1, 0.15]),
        "the coil's end on it"
    );
    assert_eq!(
        t.file.springs[2].to_at,
        Some([0.0, 0.135]),
        "the end on the damper stays"
    );
    assert_eq!(t.file.loads[0].at, Some([0.15, 0.05]));
    assert_eq!(
        t.file.analysis.as_ref().unwrap().outputs[0].at,
        Some([0.1, 0.15])
    );
    // Moving the whole machine changes no frequency; a bushing moved under the block does.
    let both = edit(
        &t,
        Edit::MoveBody {
            body: 1,
            by: [0.1, 0.05],
        },
    );
    for (a, b) in frequencies(&both).iter().zip(frequencies(&s)) {
        assert!((a - b).abs() < 1e-9 * b);
    }
    let moved = edit(
        &s,
        Edit::Drag {
            handle: Handle::Point(Target::Spring(0), PointEnd::At),
            to: [-0.05, -0.1],
            symmetric: false,
        },
    );
    assert_eq!(moved.file.springs[0].at, Some([-0.05, -0.1]));
    assert_ne!(frequencies(&moved), frequencies(&s));
}

#[wasm_bindgen_test(unsupported = test)]
fn resizing_keeps_the_opposite_side_and_the_derived_inertia_follows() {
    let s = one_block();
    let t = edit(
        &s,
        Edit::Drag {
            handle: Handle::Resize(0, Grip::Rect(1, 0)),
            to: [0.4, 0.0],
            symmetric: false,
        },
    );
    // The right edge from 0.2 to 0.4; the left edge stays at −0.2.
    assert_eq!(t.file.bodies[0].shape, Some(Shape::Rect([0.6, 0.2])));
    assert_eq!(t.file.bodies[0].position, [0.1, 0.0]);
    let j = t.model().bodies[0].inertia;
    assert!((j - 10.0 * (0.36 + 0.04) / 12.0).abs() < 1e-12);
    // Alt: about the centre.
    let u = edit(
        &s,
        Edit::Drag {
            handle: Handle::Resize(0, Grip::Rect(1, 1)),
            to: [0.3, 0.3],
            symmetric: true,
        },
    );
    assert_eq!(u.file.bodies[0].shape, Some(Shape::Rect([0.6, 0.6])));
    assert_eq!(u.file.bodies[0].position, [0.0, 0.0]);
    // A circle by its rim.
    let c = edit(
        &new_model(),
        Edit::AddBody {
            shape: Shape::Circle(0.1),
            centre: [0.0, 0.0],
            mass: MassFrom::Given(2.0),
        },
    );
    let c = edit(
        &c,
        Edit::Drag {
            handle: Handle::Resize(0, Grip::Rim),
            to: [0.0, 0.25],
            symmetric: false,
        },
    );
    assert_eq!(c.file.bodies[0].shape, Some(Shape::Circle(0.25)));
    assert!((c.model().bodies[0].inertia - 2.0 * 0.0625 / 2.0).abs() < 1e-15);
}

#[wasm_bindgen_test(unsupported = test)]
fn turning_a_bushing_frame_and_a_guide() {
    let s = AppState::initial();
    let t = edit(
        &s,
        Edit::Drag {
            handle: Handle::Turn(Target::Spring(0)),
            to: [-0.15, 0.0],
            symmetric: false,
        },
    );
    assert_eq!(t.file.springs[0].angle_deg, Some(90.0));
    let g = edit(
        &s,
        Edit::Drag {
            handle: Handle::Turn(Target::Body(1)),
            to: [0.1, 0.26],
            symmetric: false,
        },
    );
    assert_eq!(g.file.bodies[1].guide_angle_deg, Some(45.0));
    let free = edit(
        &s,
        Edit::Drag {
            handle: Handle::Turn(Target::Body(0)),
            to: [1.0, 1.0],
            symmetric: false,
        },
    );
    assert!(free.status.unwrap().contains("no guide to turn"));
}

#[wasm_bindgen_test(unsupported = test)]
fn an_edit_that_would_make_the_model_invalid_is_refused_with_the_reason() {
    let s = AppState::initial();
    // The damper's coil end dragged onto its other end: a coil needs a length.
    let t = edit(
        &s,
        Edit::Drag {
            handle: Handle::Point(Target::Spring(2), PointEnd::To),
            to: [0.0, 0.1],
            symmetric: false,
        },
    );
    assert_eq!(t.file, s.file);
    assert!(t.status.unwrap().contains("same point"));
    // During a drag the last valid document stays.
    let g = apply(&s, Action::BeginGesture);
    let g = apply(
        &g,
        Action::Preview(Edit::Drag {
            handle: Handle::Point(Target::Spring(2), PointEnd::To),
            to: [0.0, 0.12],
            symmetric: false,
        }),
    );
    let h = apply(
        &g,
        Action::Preview(Edit::Drag {
            handle: Handle::Point(Target::Spring(2), PointEnd::To),
            to: [0.0, 0.1],
            symmetric: false,
        }),
    );
    assert_eq!(h.file, g.file);
    assert!(h.status.is_some());
}

#[wasm_bindgen_test(unsupported = test)]
fn a_bushing_turned_into_a_coil_and_back_keeps_the_physics() {
    let s = AppState::initial();
    let coil = apply(
        &s,
        Action::Edit {
            target: Target::Spring(2),
            key: "kind".into(),
            text: "bushing".into(),
        },
    );
    assert!(coil.edit_error.is_none(), "{:?}", coil.edit_error);
    let b = &coil.file.springs[2];
    assert_eq!(b.kind, LinkKind::Bushing);
    assert_eq!(b.kx, Some(710.0));
    assert_eq!(b.angle_deg, Some(90.0));
    for (a, f) in frequencies(&coil).iter().zip(frequencies(&s)) {
        assert!((a - f).abs() < 1e-9 * f, "{a} vs {f}");
    }
    let back = apply(
        &coil,
        Action::Edit {
            target: Target::Spring(2),
            key: "kind".into(),
            text: "coil".into(),
        },
    );
    assert_eq!(back.file.springs[2].kind, LinkKind::Coil);
    for (a, f) in frequencies(&back).iter().zip(frequencies(&s)) {
        assert!((a - f).abs() < 1e-9 * f);
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn present_mode_refuses_every_edit() {
    let s = apply(&AppState::initial(), Action::SetPresent(true));
    assert_eq!(s.tool, Tool::Select);
    for action in [
        Action::Apply(Edit::MoveBody {
            body: 0,
            by: [0.1, 0.0],
        }),
        Action::Edit {
            target: Target::Body(0),
            key: "mass".into(),
            text: "3".into(),
        },
        Action::RequestDelete(Target::Body(0)),
        Action::BeginGesture,
        Action::NewModel,
    ] {
        let t = apply(&s, action);
        assert_eq!(t.file, s.file);
        assert_eq!(t.source, s.source);
        assert!(t.gesture.is_none());
    }
    // The new model is refused with the reason, not silently.
    let t = apply(&s, Action::NewModel);
    assert!(
        t.status.as_deref().is_some_and(|m| m.contains("Unlock")),
        "{:?}",
        t.status
    );
    let t = apply(&s, Action::SetTool(Tool::Body));
    assert_eq!(t.tool, Tool::Select, "no tool but select while presenting");
    // Selecting still works.
    assert_eq!(
        apply(&s, Action::Select(Some(Target::Body(0)))).selection,
        Some(Target::Body(0))
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn autosave_round_trips_and_keeps_what_it_cannot_read() {
    let s = edit(
        &AppState::initial(),
        Edit::MoveBody {
            body: 0,
            by: [0.01, 0.0],
        },
    );
    let text = autosave::encode(&s.file, &s.source);
    match autosave::decode(&text) {
        Stored::Document { file, source } => {
            assert_eq!(*file, *s.file);
            assert_eq!(source, s.source);
            let notice = autosave::restored_notice(&file, &source).unwrap();
            assert!(
                notice
                    .text
                    .contains("Restored “Vibration block with dynamic damper”")
            );
        }
        other => panic!("{other:?}"),
    }
    // An unchanged built-in model restores without a word.
    let plain = AppState::initial();
    assert!(autosave::restored_notice(&plain.file, &plain.source).is_none());
    // A built-in model this DamperLab does not have: the document comes back as the
    // student's own, with no offer to open a built-in model that is not there.
    let unknown = text.replacen(
        r#""builtin":"paper-block-damper""#,
        r#""builtin":"paper-block-with-two-dampers""#,
        1,
    );
    assert_ne!(unknown, text, "the record names its built-in model");
    match autosave::decode(&unknown) {
        Stored::Document { file, source } => {
            assert_eq!(*file, *s.file);
            assert_eq!(source, damperlab::doc::Source::New);
        }
        other => panic!("{other:?}"),
    }
    for (text, reason) in [
        ("{ not json".to_owned(), "not valid JSON"),
        (
            r#"{"format": "damperlab-autosave", "version": 9, "model": {}}"#.to_owned(),
            "newer DamperLab",
        ),
        (
            r#"{"format": "other"}"#.to_owned(),
            "not a DamperLab autosave",
        ),
        (
            text.replace("\"mass\":10.0", "\"mass\":-1"),
            "mass must be > 0",
        ),
    ] {
        match autosave::decode(&text) {
            Stored::Unreadable(why) => assert!(why.contains(reason), "{why}"),
            other => panic!("{text}: {other:?}"),
        }
    }
    let taken = ["damperlab.autosave.kept", "damperlab.autosave.kept.2"];
    assert_eq!(
        autosave::kept_key(|k| taken.contains(&k)),
        "damperlab.autosave.kept.3"
    );
    // Restoring is not an undo step.
    let restored = apply(
        &AppState::initial(),
        Action::Restore {
            file: Box::new((*s.file).clone()),
            source: Source::New,
            notice: None,
        },
    );
    assert_eq!(restored.file, s.file);
    assert!(!restored.can_undo());
}

#[wasm_bindgen_test(unsupported = test)]
fn the_grid_steps_one_two_five_and_snapping_prefers_points() {
    assert_eq!(snap::grid_step(1000.0), 0.02);
    assert_eq!(snap::grid_step(100.0), 0.2);
    assert_eq!(snap::grid_step(1600.0), 0.01);
    assert_eq!(snap::grid_step(500.0), 0.05);
    let s = AppState::initial();
    let view = ViewTransform {
        scale: 1000.0,
        origin: [400.0, 300.0],
    };
    let features = snap::features(&s.file);
    // 5 px from the block's corner (0.15, 0.1): the corner.
    let near = snap::snap([0.154, 0.102], &view, &features, |_| false, false);
    assert_eq!((near.point, near.kind), ([0.15, 0.1], SnapKind::Feature));
    // Far from everything: the grid of 2 cm.
    let far = snap::snap([0.533, -0.411], &view, &features, |_| false, false);
    assert_eq!((far.point, far.kind), ([0.54, -0.42], SnapKind::Grid));
    // Shift: as it is.
    let free = snap::snap([0.154, 0.102], &view, &features, |_| false, true);
    assert_eq!(free.point, [0.154, 0.102]);
    // A moving body does not snap to its own points.
    let moving = snap::features_for_moving(&s.file, 0);
    assert!(!moving.iter().any(|f| f.point == [0.15, 0.1]));
    assert!(
        moving.iter().any(|f| f.point == [0.0, 0.16]),
        "the damper's centre"
    );
}

/// The pointer state machine on the default model in an 800 × 500 view.
struct Rig {
    state: AppState,
    view: ViewTransform,
    ui: Interaction,
    scene: scene::Scene,
}

impl Rig {
    fn new(state: AppState) -> Rig {
        let view = ViewTransform::fit(
            model_bounds(&state.file, &state.model),
            [800.0, 500.0],
            36.0,
        );
        let mut rig = Rig {
            state,
            view,
            ui: Interaction::default(),
            scene: scene::Scene::default(),
        };
        rig.redraw();
        rig
    }

    fn redraw(&mut self) {
        let probes = damperlab::doc::chart_probes(&self.state.model);
        self.scene = scene::build(&SceneInput {
            file: &self.state.file,
            model: &self.state.model,
            view: &self.view,
            motion: None,
            selection: self.state.selection,
            probes: &probes,
            size: [800.0, 500.0],
            grid: true,
            handles: !self.state.present,
            text_px: 12.8,
            lettering: damperlab::draw::scene::labels::Lettering::ESTIMATE,
            damper_mark: None,
            spring_weights: None,
        });
    }

    fn pointer(&self, id: i32, world: [f64; 2], kind: PointerKind) -> Pointer {
        Pointer {
            id,
            at: self.view.to_screen(world),
            kind,
            primary: true,
            shift: false,
            alt: false,
        }
    }

    fn run(&mut self, outs: Vec<Out>) -> Vec<Out> {
        for out in &outs {
            match out {
                Out::Act(a) => self.state = apply(&self.state, a.clone()),
                Out::View(v) => self.view = *v,
            }
        }
        self.redraw();
        outs
    }

    fn down(&mut self, p: Pointer) -> Vec<Out> {
        let outs = {
            let cx = Context {
                state: &self.state,
                scene: &self.scene,
                view: self.view,
                fitted: self.view.scale,
            };
            self.ui.down(p, &cx)
        };
        self.run(outs)
    }

    fn moved(&mut self, p: Pointer) -> Vec<Out> {
        let outs = {
            let cx = Context {
                state: &self.state,
                scene: &self.scene,
                view: self.view,
                fitted: self.view.scale,
            };
            self.ui.moved(p, &cx)
        };
        self.run(outs)
    }

    fn up(&mut self, p: Pointer) -> Vec<Out> {
        let outs = {
            let cx = Context {
                state: &self.state,
                scene: &self.scene,
                view: self.view,
                fitted: self.view.scale,
            };
            self.ui.up(p, &cx)
        };
        self.run(outs)
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn pointer_drag_of_a_body_is_one_gesture_and_snaps_to_the_grid() {
    let mut r = Rig::new(AppState::initial());
    let before = r.state.clone();
    let grab = [-0.08, -0.05];
    r.down(r.pointer(1, grab, PointerKind::Mouse));
    // Within the slop: still a click.
    let mut p = r.pointer(1, grab, PointerKind::Mouse);
    p.at[0] += 2.0;
    assert!(r.moved(p).is_empty());
    for k in 1..=5 {
        let p = r.pointer(
            1,
            [grab[0] + 0.0123 * k as f64, grab[1]],
            PointerKind::Mouse,
        );
        r.moved(p);
    }
    assert!(r.state.gesture.is_some(), "dragging");
    assert_eq!(
        r.state.selection,
        Some(Target::Body(0)),
        "the dragged body is selected"
    );
    let outs = r.up(r.pointer(1, [grab[0] + 0.0615, grab[1]], PointerKind::Mouse));
    assert_eq!(outs, vec![Out::Act(Action::CommitGesture)]);
    assert!(r.state.gesture.is_none());
    let x = r.state.file.bodies[0].position[0];
    let step = snap::grid_step(r.view.scale);
    assert!(
        x > 0.0 && ((x / step).round() * step - x).abs() < 1e-9,
        "snapped to the grid: {x}"
    );
    assert_eq!(r.state.history.undo.len(), before.history.undo.len() + 1);
    assert_eq!(apply(&r.state, Action::Undo).file, before.file);
}

#[wasm_bindgen_test(unsupported = test)]
fn a_click_selects_a_right_click_does_not_and_escape_cancels_a_drag() {
    let mut r = Rig::new(AppState::initial());
    let at = [-0.08, -0.05];
    r.down(r.pointer(1, at, PointerKind::Mouse));
    r.up(r.pointer(1, at, PointerKind::Mouse));
    assert_eq!(r.state.selection, Some(Target::Body(0)));
    // A right click on the other body changes nothing.
    let mut right = r.pointer(2, [0.0, 0.16], PointerKind::Mouse);
    right.primary = false;
    assert!(r.down(right).is_empty());
    assert!(r.up(right).is_empty());
    assert_eq!(r.state.selection, Some(Target::Body(0)));
    // Escape in the middle of a drag restores the model.
    let before = r.state.file.clone();
    r.down(r.pointer(3, at, PointerKind::Mouse));
    r.moved(r.pointer(3, [0.1, 0.1], PointerKind::Mouse));
    assert_ne!(r.state.file, before);
    let outs = {
        let cx = Context {
            state: &r.state,
            scene: &r.scene,
            view: r.view,
            fitted: r.view.scale,
        };
        r.ui.escape(&cx)
    };
    r.run(outs);
    assert_eq!(r.state.file, before);
    assert!(!r.ui.busy());
    // pointercancel does the same.
    r.down(r.pointer(4, at, PointerKind::Touch));
    r.moved(r.pointer(4, [0.1, 0.1], PointerKind::Touch));
    assert_ne!(r.state.file, before);
    let outs = r.ui.cancel(4);
    r.run(outs);
    assert_eq!(r.state.file, before);
}

#[wasm_bindgen_test(unsupported = test)]
fn empty_space_pans_and_two_fingers_pinch_zoom_about_their_centre() {
    let mut r = Rig::new(AppState::initial());
    let origin = r.view.origin;
    let mut p = r.pointer(1, [0.6, 0.4], PointerKind::Mouse);
    r.down(p);
    p.at = [p.at[0] + 30.0, p.at[1] + 10.0];
    r.moved(p);
    r.up(p);
    assert!((r.view.origin[0] - origin[0] - 30.0).abs() < 1e-9);
    assert_eq!(
        r.state.file,
        AppState::initial().file,
        "panning edits nothing"
    );
    // A pinch: the first finger lands on the block (it would drag it), the second pinches.
    let scale = r.view.scale;
    let a = r.pointer(1, [-0.08, -0.05], PointerKind::Touch);
    let b = Pointer {
        id: 2,
        at: [a.at[0] + 100.0, a.at[1]],
        ..a
    };
    r.down(a);
    r.down(b);
    let centre = [a.at[0] + 50.0, a.at[1]];
    let under = r.view.to_world(centre);
    r.moved(Pointer {
        at: [a.at[0] - 50.0, a.at[1]],
        ..a
    });
    assert!(
        (r.view.scale / scale - 1.5).abs() < 1e-9,
        "distance 100 → 150 px"
    );
    let centre_now = [a.at[0] + 25.0, a.at[1]];
    let w = r.view.to_world(centre_now);
    assert!((w[0] - under[0]).abs() < 1e-9 && (w[1] - under[1]).abs() < 1e-9);
    assert_eq!(
        r.state.file,
        AppState::initial().file,
        "a pinch moves no part"
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn tools_draw_bodies_and_coils_and_click_bushings_with_the_pointer() {
    let mut r = Rig::new(new_model());
    // The new model's view: fit an empty bounds box around the origin.
    r.state = apply(&r.state, Action::SetTool(Tool::Body));
    r.down(r.pointer(1, [-0.2, -0.1], PointerKind::Mouse));
    r.moved(r.pointer(1, [0.0, 0.0], PointerKind::Mouse));
    r.moved(r.pointer(1, [0.2, 0.1], PointerKind::Mouse));
    let overlay = r.ui.overlay(&r.view);
    assert_eq!(overlay.draft.len(), 1, "the outline being drawn");
    assert!(overlay.label.unwrap().0.contains("0.4 m × 0.2 m"));
    r.up(r.pointer(1, [0.2, 0.1], PointerKind::Mouse));
    assert_eq!(r.state.file.bodies.len(), 1);
    assert_eq!(r.state.file.bodies[0].shape, Some(Shape::Rect([0.4, 0.2])));
    // Bushings under it, by clicking.
    r.state = apply(&r.state, Action::SetTool(Tool::Bushing));
    for x in [-0.2, 0.2] {
        r.down(r.pointer(2, [x, -0.1], PointerKind::Mouse));
        r.up(r.pointer(2, [x, -0.1], PointerKind::Mouse));
    }
    assert_eq!(r.state.file.springs.len(), 2);
    assert!(
        r.state
            .file
            .springs
            .iter()
            .all(|s| s.from == "ground" && s.to == "body1")
    );
    assert_eq!(r.state.file.springs[1].at, Some([0.2, -0.1]));
    // A coil dashpot from ground up to the block.
    r.state = apply(&r.state, Action::SetTool(Tool::Dashpot));
    r.down(r.pointer(3, [0.0, -0.4], PointerKind::Mouse));
    r.moved(r.pointer(3, [0.0, -0.1], PointerKind::Mouse));
    r.up(r.pointer(3, [0.0, -0.1], PointerKind::Mouse));
    assert_eq!(r.state.file.dashpots.len(), 1);
    assert_eq!(r.state.file.dashpots[0].to, "body1");
    // The shape options: a circle.
    let mut o = r.state.tool_options;
    o.body_shape = BodyShape::Circle;
    r.state = apply(
        &apply(&r.state, Action::SetToolOptions(o)),
        Action::SetTool(Tool::Body),
    );
    r.down(r.pointer(4, [1.0, 0.0], PointerKind::Mouse));
    r.moved(r.pointer(4, [1.1, 0.0], PointerKind::Mouse));
    r.up(r.pointer(4, [1.1, 0.0], PointerKind::Mouse));
    assert!(matches!(
        r.state.file.bodies[1].shape,
        Some(Shape::Circle(_))
    ));
    // Only the loose circle can move freely: the two bushings hold the block.
    let a = Analysis::new(&r.state.model()).unwrap();
    assert_eq!(a.modes.rigid_count(), 3);
    let free = damperlab::draw::advice::free_motions(&r.state.model(), &a);
    assert_eq!(free, vec![("body2".to_owned(), vec!["x", "y", "rz"])]);
    // The delete tool, on the circle (nothing attached: it goes at once).
    r.state = apply(&r.state, Action::SetTool(Tool::Delete));
    r.down(r.pointer(5, [1.0, 0.0], PointerKind::Mouse));
    r.up(r.pointer(5, [1.0, 0.0], PointerKind::Mouse));
    assert_eq!(r.state.file.bodies.len(), 1);
    let a = Analysis::new(&r.state.model()).unwrap();
    assert_eq!(a.modes.rigid_count(), 0, "the block is held");
}

/// The embed mode (a course page's frame) is locked as present mode is, and unlocked when it
/// ends; present mode chosen by the instructor stays when a link without the flag opens.
#[wasm_bindgen_test(unsupported = test)]
fn the_embed_mode_is_locked_like_present_mode() {
    let s = apply(&AppState::initial(), Action::SetEmbed(true));
    assert!(s.present && s.embed);
    let t = apply(
        &s,
        Action::Apply(Edit::MoveBody {
            body: 0,
            by: [0.1, 0.0],
        }),
    );
    assert_eq!(t.file, s.file, "a drag in the embed moved the block");
    assert!(
        apply(&s, Action::RequestDelete(Target::Body(0)))
            .pending_delete
            .is_none()
    );
    let out = apply(&s, Action::SetEmbed(false));
    assert!(!out.present && !out.embed);
    let presenting = apply(&AppState::initial(), Action::SetPresent(true));
    assert!(apply(&presenting, Action::SetEmbed(false)).present);
}

#[wasm_bindgen_test(unsupported = test)]
fn present_mode_pans_where_it_would_drag() {
    let mut r = Rig::new(apply(&AppState::initial(), Action::SetPresent(true)));
    let before = r.state.file.clone();
    let origin = r.view.origin;
    r.down(r.pointer(1, [-0.08, -0.05], PointerKind::Mouse));
    r.moved(r.pointer(1, [0.05, 0.0], PointerKind::Mouse));
    r.up(r.pointer(1, [0.05, 0.0], PointerKind::Mouse));
    assert_eq!(r.state.file, before);
    assert_ne!(r.view.origin, origin, "the drag panned");
}

#[wasm_bindgen_test(unsupported = test)]
fn handles_of_the_selection_drag_their_point() {
    let s = apply(
        &AppState::initial(),
        Action::Select(Some(Target::Spring(0))),
    );
    let mut r = Rig::new(s);
    assert!(
        r.scene
            .items
            .iter()
            .any(|i| i.handle == Some(Handle::Point(Target::Spring(0), PointEnd::At)))
    );
    r.down(r.pointer(1, [-0.15, -0.1], PointerKind::Mouse));
    r.moved(r.pointer(1, [-0.1, -0.1], PointerKind::Mouse));
    r.up(r.pointer(1, [-0.1, -0.1], PointerKind::Mouse));
    assert_eq!(r.state.file.springs[0].at, Some([-0.1, -0.1]));
    assert_eq!(
        r.state.file.bodies[0].position,
        [0.0, 0.0],
        "the block stays"
    );
    // A finger reaches a handle 20 px away; a mouse does not.
    let s = apply(&AppState::initial(), Action::Select(Some(Target::Body(0))));
    let r = Rig::new(s);
    let corner = r.view.to_screen([0.15, 0.1]);
    let off = [corner[0] + 14.0, corner[1] - 14.0];
    assert_eq!(
        scene::hit_handle(&r.scene, off, PointerKind::Touch.tolerance()),
        Some(Handle::Resize(0, Grip::Rect(1, 1)))
    );
    assert_eq!(
        scene::hit_handle(&r.scene, off, PointerKind::Mouse.tolerance()),
        None
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn a_resize_past_the_opposite_side_stops_short_of_it() {
    // The block is 0.3 × 0.2 m about (0, 0); its right edge's grip dragged to x = −0.3, past
    // the left edge, leaves it 8 px wide with its left edge where it was, not a 1 µm line.
    let s = apply(&AppState::initial(), Action::Select(Some(Target::Body(0))));
    let mut r = Rig::new(s);
    let least = 8.0 / r.view.scale;
    r.down(r.pointer(1, [0.15, 0.0], PointerKind::Mouse));
    r.moved(r.pointer(1, [0.0, 0.0], PointerKind::Mouse));
    r.moved(r.pointer(1, [-0.3, 0.0], PointerKind::Mouse));
    r.up(r.pointer(1, [-0.3, 0.0], PointerKind::Mouse));
    let b = &r.state.file.bodies[0];
    let Some(Shape::Rect([w, h])) = b.shape else {
        panic!("a rectangle: {:?}", b.shape)
    };
    assert!(
        (w - least).abs() < 1e-6 * least + 1e-9,
        "{w} m wide, {least} m is 8 px"
    );
    assert_eq!(h, 0.2);
    assert!(
        (b.position[0] - 0.5 * w + 0.15).abs() < 1e-9,
        "the left edge stays"
    );
    // A circle's rim dragged onto its centre keeps a radius of 4 px.
    let s = edit(
        &new_model(),
        Edit::AddBody {
            shape: Shape::Circle(0.1),
            centre: [0.0, 0.0],
            mass: MassFrom::Given(10.0),
        },
    );
    let s = apply(&s, Action::Select(Some(Target::Body(0))));
    let mut r = Rig::new(s);
    let least = 4.0 / r.view.scale;
    let c = r.state.file.bodies[0].position;
    let a = std::f64::consts::FRAC_PI_4;
    let rim = [c[0] + 0.1 * a.cos(), c[1] + 0.1 * a.sin()];
    r.down(r.pointer(1, rim, PointerKind::Mouse));
    r.moved(r.pointer(1, c, PointerKind::Mouse));
    r.up(r.pointer(1, c, PointerKind::Mouse));
    let Some(Shape::Circle(radius)) = r.state.file.bodies[0].shape else {
        panic!("a circle")
    };
    assert!(
        (radius - least).abs() < 1e-6 * least + 1e-9,
        "radius {radius}, 4 px is {least}"
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn left_aligned_labels_are_hit_where_they_are_drawn() {
    let r = Rig::new(AppState::initial());
    // The load's label is drawn from its point on rightwards: a click just right of the
    // label's start hits the load, and one a label's width to the left of it does not.
    let (at, align) = r
        .scene
        .items
        .iter()
        .find_map(|i| match (&i.prim, i.style) {
            (Prim::Text { at, align, .. }, Style::LoadLabel) => Some((*at, *align)),
            _ => None,
        })
        .expect("the load's label");
    assert_eq!(align, Align::Left);
    let start = [at[0] + 4.0, at[1]];
    assert_eq!(scene::hit(&r.scene, start, 1.0), Some(Target::Load(0)));
    let left = [at[0] - 42.0, at[1]];
    assert_ne!(scene::hit(&r.scene, left, 1.0), Some(Target::Load(0)));
}

#[wasm_bindgen_test(unsupported = test)]
fn a_plate_mass_from_the_inspector_and_the_coil_formula() {
    let s = one_block();
    let t = edit(
        &s,
        Edit::PlateMass {
            body: 0,
            density: 2700.0,
            thickness: 0.005,
        },
    );
    // Aluminium, 0.4 × 0.2 × 0.005 m: 1.08 kg.
    assert_eq!(t.file.bodies[0].mass, 1.08);
    assert_eq!(t.file.bodies[0].inertia, None);
    // k = G d⁴ / (8 D³ n): 79.3 GPa, d = 2 mm, D = 20 mm, n = 8:
    // 79.3e9 · 1.6e-11 / (8 · 8e-6 · 8) = 1.2688 / 5.12e-4 = 2478.125 N/m.
    let k = edit::coil_stiffness(79.3e9, 2e-3, 20e-3, 8.0);
    assert!((k - 2478.125).abs() < 1e-9, "{k}");
    assert_eq!(
        edit::coil_from_wire(79.3e9, 2e-3, 20e-3, 8.0),
        Ok((k, None))
    );
    // A wire thicker than its coil (30 mm typed for 3 mm) is no spring; a spring index D/d
    // of 2 is wound rarely, and said so beside the stiffness.
    let thick = edit::coil_from_wire(79.3e9, 30e-3, 20e-3, 8.0).unwrap_err();
    assert!(thick.contains("d < D"), "{thick}");
    let (_, note) = edit::coil_from_wire(79.3e9, 10e-3, 20e-3, 8.0).unwrap();
    assert!(note.is_some_and(|n| n.starts_with("D/d = 2:")));
    assert!(edit::coil_from_wire(79.3e9, 2e-3, 20e-3, 0.0).is_err());
}

#[wasm_bindgen_test(unsupported = test)]
fn every_field_of_a_new_part_is_editable() {
    let s = one_block();
    let s = edit(
        &s,
        Edit::AddLoad {
            kind: LoadKind::Force,
            at: [0.0, 0.0],
            pick: 0.01,
        },
    );
    let mut step = s.clone();
    for (target, key, text) in [
        (Target::Body(0), "shape", "circle"),
        (Target::Body(0), "shape.r", "0.15"),
        (Target::Body(0), "free.rz", "false"),
        (Target::Body(0), "guide_angle_deg", "30"),
        (Target::Load(0), "kind", "unbalance"),
        (Target::Load(0), "spin", "cw"),
        (Target::Load(0), "kind", "periodic"),
        (Target::Load(0), "harmonics.0.order", "2"),
        (Target::Model, "name", "My machine"),
        (Target::Analysis, "spacing", "log"),
    ] {
        let t = apply(
            &step,
            Action::Edit {
                target,
                key: key.into(),
                text: text.into(),
            },
        );
        assert!(
            t.edit_error.is_none(),
            "{target:?} {key} = {text}: {:?}",
            t.edit_error
        );
        assert_ne!(
            t.file, step.file,
            "{target:?} {key} = {text} changed nothing"
        );
        step = t;
    }
    let t = apply(
        &s,
        Action::Edit {
            target: Target::Body(0),
            key: "mass".into(),
            text: "+20 %".into(),
        },
    );
    assert_eq!(t.file.bodies[0].mass, 12.0);
    let u = apply(
        &t,
        Action::Edit {
            target: Target::Body(0),
            key: "mass".into(),
            text: "×0.5".into(),
        },
    );
    assert_eq!(u.file.bodies[0].mass, 6.0);
    let bad = apply(
        &s,
        Action::Edit {
            target: Target::Load(0),
            key: "kind".into(),
            text: "laser".into(),
        },
    );
    assert!(bad.edit_error.unwrap().message.contains("must be one of"));
}

#[wasm_bindgen_test(unsupported = test)]
fn an_empty_model_file_round_trips() {
    let s = new_model();
    let text = s.file.to_json();
    let (file, model) = Model::from_json(&text).unwrap();
    assert_eq!(file, *s.file);
    assert!(model.bodies.is_empty());
    let back: ModelFile = ModelFile::from_json(&text).unwrap();
    assert_eq!(back, file);
}

/// Models left for others are kept the most recent first, each once, at most five: switching
/// from one edited model to another to a third keeps both edited ones (the second switch used
/// to overwrite the first, silently).
#[wasm_bindgen_test(unsupported = test)]
fn models_left_for_others_are_kept_most_recent_first() {
    let t = |s: &str| s.to_owned();
    assert_eq!(autosave::with_left(Vec::new(), t("a")), vec![t("a")]);
    assert_eq!(
        autosave::with_left(vec![t("a")], t("b")),
        vec![t("b"), t("a")]
    );
    // Leaving the same model again does not keep it twice.
    assert_eq!(
        autosave::with_left(vec![t("b"), t("a")], t("a")),
        vec![t("a"), t("b")]
    );
    let five: Vec<String> = ["e", "d", "c", "b", "a"].map(t).to_vec();
    let six = autosave::with_left(five, t("f"));
    assert_eq!(six, ["f", "e", "d", "c", "b"].map(t).to_vec());
    let keys = autosave::left_keys();
    assert_eq!(keys.len(), autosave::LEFT_MODELS);
    assert_eq!(keys[0], "damperlab.autosave.left");
    assert_eq!(keys[4], "damperlab.autosave.left.5");
}

/// One bushing under a block leaves one motion free (a turn about it): the advice says the
/// block is held but not in every direction, with one 0 Hz mode, instead of "nothing holds it".
#[wasm_bindgen_test(unsupported = test)]
fn a_block_on_one_bushing_is_said_to_be_partly_held() {
    let m = damperlab::model::Model::from_json(
        r#"{"format": "damperlab-model", "version": 1,
            "bodies": [{"id": "body1", "mass": 4, "position": [0, 0], "shape": {"rect": [0.3, 0.2]}},
                       {"id": "loose", "mass": 1, "position": [1, 0], "shape": {"circle": 0.1}}],
            "springs": [{"id": "bushing1", "kind": "bushing", "from": "ground", "to": "body1", "at": [-0.15, -0.1], "kx": 1000, "ky": 1000}]}"#,
    )
    .unwrap()
    .1;
    let a = Analysis::new(&m).unwrap();
    assert_eq!(a.modes.rigid_count(), 4);
    let advice = damperlab::draw::advice::missing(&m, &a).unwrap();
    assert!(
        advice.starts_with("Nothing holds “loose” (x, y, rz) yet"),
        "{advice}"
    );
    assert!(
        advice.contains(
            "“body1” is held, but not in every direction: one motion still deforms no spring"
        ),
        "{advice}"
    );
    assert!(
        advice.contains("so that mode is at 0 Hz. Add another bushing or spring to hold it."),
        "{advice}"
    );
}

/// The pointer's read-out is in plain decimals to the view's pixel: 500 px/m reads to the
/// millimetre, and a pointer a pixel off the axis reads 0 rather than -4e-4.
#[wasm_bindgen_test(unsupported = test)]
fn coordinates_read_to_the_pixel_in_plain_decimals() {
    use damperlab::draw::interaction::coordinates;
    assert_eq!(coordinates([-4e-4, 0.1], 500.0), "x 0 m, y 0.1 m");
    assert_eq!(
        coordinates([-5.642e-4, 0.125], 500.0),
        "x -0.001 m, y 0.125 m"
    );
    assert_eq!(
        coordinates([1.234567, -2.0], 20_000.0),
        "x 1.23457 m, y -2 m"
    );
    assert_eq!(coordinates([12.6, 3.0], 0.5), "x 13 m, y 3 m");
}

/// A refused field says what is wrong in the words of the panel, not the file's location
/// (`bodies[1] ("damper"): …`), since the field it is shown under names the part.
#[wasm_bindgen_test(unsupported = test)]
fn a_refused_field_speaks_of_the_part_not_of_the_file() {
    let s = AppState::initial();
    for (target, key, text) in [
        (Target::Body(0), "id", "damper"),
        (Target::Body(0), "shape.w", "-0.3"),
        (Target::Body(1), "free.y", "false"),
    ] {
        let mut t = apply(&s, Action::Select(Some(target)));
        if key == "free.y" {
            // The damper moves along y only: unticking y leaves it no motion.
            t = apply(
                &t,
                Action::Edit {
                    target,
                    key: "free.x".into(),
                    text: "false".into(),
                },
            );
            t = apply(
                &t,
                Action::Edit {
                    target,
                    key: "free.rz".into(),
                    text: "false".into(),
                },
            );
        }
        let t = apply(
            &t,
            Action::Edit {
                target,
                key: key.into(),
                text: text.into(),
            },
        );
        let e = t
            .edit_error
            .as_ref()
            .unwrap_or_else(|| panic!("{key} = {text} refused"));
        assert!(!e.message.contains("bodies["), "{key}: {}", e.message);
        if key == "id" {
            assert_eq!(
                e.message,
                "duplicate id \"damper\": another body already has it"
            );
        }
        assert!(!e.message.is_empty());
    }
}

/// A guide's turn handle sits out past its body's outline, beyond a finger's reach of every
/// grip: on the small damper (0.06 m across, about 50 px) its arm of 34 px ended on the
/// right edge's grip.
#[wasm_bindgen_test(unsupported = test)]
fn a_guides_turn_handle_is_clear_of_the_grips() {
    for angle_deg in [0.0, 30.0, 90.0, 135.0] {
        let s = edit(
            &AppState::initial(),
            Edit::SetGuide {
                body: 1,
                free: [true, true, false],
                angle_deg,
            },
        );
        let s = apply(&s, Action::Select(Some(Target::Body(1))));
        let r = Rig::new(s);
        let centre = |p: &damperlab::draw::scene::Prim| match p {
            damperlab::draw::scene::Prim::Circle { centre, .. } => *centre,
            damperlab::draw::scene::Prim::Polygon(v) => [
                v.iter().map(|q| q[0]).sum::<f64>() / v.len() as f64,
                v.iter().map(|q| q[1]).sum::<f64>() / v.len() as f64,
            ],
            other => panic!("a grip: {other:?}"),
        };
        let knob = r
            .scene
            .items
            .iter()
            .rfind(|i| i.handle == Some(Handle::Turn(Target::Body(1))))
            .map(|i| centre(&i.prim))
            .expect("a turn handle");
        let grips: Vec<[f64; 2]> = r
            .scene
            .items
            .iter()
            .filter(|i| matches!(i.handle, Some(Handle::Resize(1, _))))
            .map(|i| centre(&i.prim))
            .collect();
        assert_eq!(grips.len(), 8);
        for g in grips {
            let d = (knob[0] - g[0]).hypot(knob[1] - g[1]);
            assert!(
                d > scene::TOUCH_TOLERANCE + scene::HANDLE_PX,
                "{angle_deg}°: {d} px from a grip"
            );
        }
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn an_outline_given_back_to_a_point_has_the_size_of_its_inertia() {
    // Removing the outline needs a typed inertia (or the model is refused); giving one back
    // draws the outline of that inertia, not a 0.1 m square the student then has to find.
    let field = |s: &AppState, key: &str, text: &str| {
        let t = apply(
            s,
            Action::Edit {
                target: Target::Body(0),
                key: key.into(),
                text: text.into(),
            },
        );
        assert!(t.edit_error.is_none(), "{key} = {text}: {:?}", t.edit_error);
        t
    };
    let s = AppState::initial();
    let m = s.file.bodies[0].mass;
    let j = 0.1;
    let point = field(&field(&s, "inertia", "0.1"), "shape", "none");
    assert_eq!(point.file.bodies[0].shape, None);
    let square = field(&point, "shape", "rect");
    let Some(Shape::Rect([w, h])) = square.file.bodies[0].shape else {
        panic!("{:?}", square.file.bodies[0].shape)
    };
    assert_eq!(w, h);
    // A square's inertia about its centre: m (w² + h²) / 12.
    assert!((m * (w * w + h * h) / 12.0 / j - 1.0).abs() < 1e-12, "{w}");
    let disc = field(&point, "shape", "circle");
    let Some(Shape::Circle(r)) = disc.file.bodies[0].shape else {
        panic!("{:?}", disc.file.bodies[0].shape)
    };
    assert!((m * r * r / 2.0 / j - 1.0).abs() < 1e-12, "{r}");
    assert_eq!(
        square.file.bodies[0].inertia,
        Some(j),
        "the typed inertia stays"
    );
    // A body that cannot turn needs no inertia: a point without one gets the plain size.
    let guided = apply(
        &s,
        Action::OpenText {
            name: "slider.json".into(),
            text: r#"{"format": "damperlab-model", "version": 1,
                "bodies": [{"id": "m", "mass": 2.0, "position": [0, 0], "guide": ["y"]}],
                "springs": [{"id": "k", "kind": "coil", "from": "ground", "to": "m",
                    "from_at": [0, -0.2], "to_at": [0, 0], "k": 100}]}"#
                .into(),
        },
    );
    assert_eq!(guided.file.bodies[0].inertia, None);
    assert_eq!(guided.file.bodies[0].shape, None);
    let square = field(&guided, "shape", "rect");
    assert_eq!(square.file.bodies[0].shape, Some(Shape::Rect([0.1, 0.1])));
    let disc = field(&guided, "shape", "circle");
    assert_eq!(disc.file.bodies[0].shape, Some(Shape::Circle(0.05)));
}

#[wasm_bindgen_test(unsupported = test)]
fn a_finger_drags_only_the_selected_part_and_a_swipe_from_another_pans() {
    // On a phone the block covers much of the view: a swipe that starts on it must not move
    // it (the page scrolls vertically; sideways the view pans). A tap selects it; then the
    // finger drags it.
    let mut r = Rig::new(AppState::initial());
    let before = r.state.file.clone();
    assert_eq!(r.state.selection, None);
    let origin = r.view.origin;
    let mut p = r.pointer(1, [-0.08, -0.05], PointerKind::Touch);
    r.down(p);
    p.at[0] += 60.0;
    r.moved(p);
    r.up(p);
    assert_eq!(
        r.state.file, before,
        "a swipe from a part not selected moves nothing"
    );
    assert!(
        (r.view.origin[0] - origin[0] - 60.0).abs() < 1e-9,
        "it pans"
    );
    let tap = r.pointer(2, [-0.08, -0.05], PointerKind::Touch);
    r.down(tap);
    r.up(tap);
    assert_eq!(r.state.selection, Some(Target::Body(0)), "a tap selects");
    let mut p = r.pointer(3, [-0.08, -0.05], PointerKind::Touch);
    r.down(p);
    p.at[0] += 40.0;
    r.moved(p);
    r.up(p);
    assert_ne!(r.state.file, before, "the selected part drags");
    assert_ne!(r.state.file.bodies[0].position, before.bodies[0].position);
    // Also from where its load sits on it (the load would win a press of its own).
    let moved = r.state.file.bodies[0].position;
    let load_at = r.state.file.loads[0].at.unwrap();
    let mut p = r.pointer(5, load_at, PointerKind::Touch);
    assert_eq!(
        scene::hit(&r.scene, p.at, PointerKind::Touch.tolerance()),
        Some(Target::Load(0))
    );
    r.down(p);
    p.at[1] += 40.0;
    r.moved(p);
    r.up(p);
    assert_eq!(r.state.selection, Some(Target::Body(0)));
    assert_ne!(
        r.state.file.bodies[0].position, moved,
        "the block dragged from its load"
    );
    // A mouse drags any part at once, as before.
    let mut r = Rig::new(AppState::initial());
    let mut p = r.pointer(1, [-0.08, -0.05], PointerKind::Mouse);
    r.down(p);
    p.at[0] += 40.0;
    r.moved(p);
    r.up(p);
    assert_ne!(r.state.file.bodies[0].position, before.bodies[0].position);
}

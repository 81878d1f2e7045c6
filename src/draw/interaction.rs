//! Pointer input of the model view as a small state machine, shared by mouse, pen and touch:
//! idle → pressed → dragging (a part, a handle, the view, a pinch, or a tool's draft) →
//! released or cancelled. It turns pointer events, hit-tested against the drawn [`Scene`],
//! into the document's [`Action`]s and new view transforms; it never touches the DOM, so it is
//! tested natively and in Node.
//!
//! A drag is one gesture: `BeginGesture`, then `Preview` edits relative to where the drag
//! began (so rounding never accumulates), then `CommitGesture` — one undo step — or, on
//! `pointercancel` or Escape, `CancelGesture`, which restores the document. Only the primary
//! button edits; two fingers pinch-zoom about their centre; Shift turns snapping off.

use crate::doc::{Action, AppState, BodyShape, Edit, Handle, PointEnd, Target, Tool};
use crate::model::{LinkKind, LoadKind, Shape};

use super::format::sig;
use super::scene::{self, Prim, Scene};
use super::snap::{self, Feature, SnapKind};
use super::view::ViewTransform;

/// What kind of pointer an event came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PointerKind {
    Mouse,
    Pen,
    Touch,
}

impl PointerKind {
    pub fn parse(s: &str) -> PointerKind {
        match s {
            "touch" => PointerKind::Touch,
            "pen" => PointerKind::Pen,
            _ => PointerKind::Mouse,
        }
    }

    /// How far (px) a press may move and still be a click.
    fn slop(self) -> f64 {
        match self {
            PointerKind::Touch => 8.0,
            _ => 4.0,
        }
    }

    /// How near (px) a part must be to be hit.
    pub fn tolerance(self) -> f64 {
        match self {
            PointerKind::Touch => scene::TOUCH_TOLERANCE,
            _ => scene::HIT_TOLERANCE,
        }
    }
}

/// One pointer event, in CSS px of the model view.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pointer {
    pub id: i32,
    pub at: [f64; 2],
    pub kind: PointerKind,
    /// The primary button (or a touch or pen contact) is down: only it selects and edits.
    pub primary: bool,
    /// Shift: no snapping.
    pub shift: bool,
    /// Alt: resize about the centre.
    pub alt: bool,
}

/// What the state machine asks of the page.
#[derive(Clone, Debug, PartialEq)]
pub enum Out {
    /// Dispatch to the document's reducer.
    Act(Action),
    /// Show the model with this view transform.
    View(ViewTransform),
}

/// What the handlers read: the state, the scene as drawn, the view.
pub struct Context<'a> {
    pub state: &'a AppState,
    pub scene: &'a Scene,
    pub view: ViewTransform,
    /// The fitted scale, for the zoom limits.
    pub fitted: f64,
}

/// What a press landed on.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Press {
    Handle(Handle),
    Part(Target),
    Empty,
}

/// What a drag edits.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Dragged {
    /// A body, with its attachments; `anchor` is its centre where the drag began.
    Body { body: usize, anchor: [f64; 2] },
    /// A handle (a point, a grip, a turn knob); `anchor` is where the handle's point began.
    Handle { handle: Handle, anchor: [f64; 2] },
    /// A whole coil spring or dashpot, by both ends.
    Link { target: Target },
}

#[derive(Clone, Debug, PartialEq)]
enum State {
    Idle,
    Pressed {
        pointer: i32,
        kind: PointerKind,
        start: [f64; 2],
        press: Press,
    },
    Editing {
        pointer: i32,
        dragged: Dragged,
        /// The pointer's model point where the drag began.
        start: [f64; 2],
        features: Vec<Feature>,
        /// The last read-out: where the dragged point is, and how far it went.
        label: Option<(String, [f64; 2])>,
    },
    Panning {
        pointer: i32,
        last: [f64; 2],
    },
    Pinching {
        a: (i32, [f64; 2]),
        b: (i32, [f64; 2]),
    },
    /// A tool's draft: a body's outline or a coil's line from `from` to `to` (model, snapped).
    Drawing {
        pointer: i32,
        tool: Tool,
        from: [f64; 2],
        to: [f64; 2],
        start_px: [f64; 2],
        moved: bool,
        features: Vec<Feature>,
    },
}

/// What the model view draws over the scene while a pointer works: a tool's draft, the snap
/// point and a read-out beside the pointer.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Overlay {
    pub draft: Vec<Prim>,
    pub snap: Option<[f64; 2]>,
    /// The read-out's text and where it goes (px).
    pub label: Option<(String, [f64; 2])>,
}

/// The pointer state machine.
#[derive(Clone, Debug, PartialEq)]
pub struct Interaction {
    state: State,
    /// The pointers that are down, with their last position (px).
    down: Vec<(i32, [f64; 2])>,
    /// The last pointer position (px), for the read-out.
    last: Option<[f64; 2]>,
    snapped: Option<[f64; 2]>,
}

impl Default for Interaction {
    fn default() -> Self {
        Interaction {
            state: State::Idle,
            down: Vec::new(),
            last: None,
            snapped: None,
        }
    }
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

fn mid(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])]
}

/// "x 0.125 m, y -0.04 m": a model point to the view's resolution (`scale` px/m: the
/// decimals of one pixel), in plain decimals; the pointer a pixel off the axis reads 0, not
/// -5.642e-4.
pub fn coordinates(p: [f64; 2], scale: f64) -> String {
    let decimals = if scale.is_finite() && scale > 1.0 {
        (scale.log10().ceil() as usize).min(9)
    } else {
        0
    };
    format!(
        "x {} m, y {} m",
        super::format::fixed(p[0], decimals),
        super::format::fixed(p[1], decimals)
    )
}

/// "0.25 m at 30°".
fn length_angle(a: [f64; 2], b: [f64; 2]) -> String {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    format!(
        "{} m at {}°",
        sig(dx.hypot(dy), 4),
        sig(dy.atan2(dx).to_degrees(), 3)
    )
}

impl Interaction {
    /// Whether a gesture is under way (a drag, a pan, a pinch or a draft).
    pub fn busy(&self) -> bool {
        self.state != State::Idle
    }

    /// The overlay to draw now.
    pub fn overlay(&self, view: &ViewTransform) -> Overlay {
        let beside = |p: [f64; 2]| [p[0] + 14.0, p[1] - 14.0];
        match &self.state {
            State::Drawing { tool, from, to, .. } => {
                let (a, b) = (view.to_screen(*from), view.to_screen(*to));
                let (draft, text) = match tool {
                    Tool::Body => (
                        vec![Prim::Polygon(vec![a, [b[0], a[1]], b, [a[0], b[1]]])],
                        format!(
                            "{} m × {} m",
                            sig((to[0] - from[0]).abs(), 4),
                            sig((to[1] - from[1]).abs(), 4)
                        ),
                    ),
                    _ => (vec![Prim::Polyline(vec![a, b])], length_angle(*from, *to)),
                };
                Overlay {
                    draft,
                    snap: self.snapped.map(|p| view.to_screen(p)),
                    label: Some((text, beside(b))),
                }
            }
            State::Editing { label, .. } => Overlay {
                draft: Vec::new(),
                snap: self.snapped.map(|p| view.to_screen(p)),
                label: label
                    .as_ref()
                    .map(|(t, p)| (t.clone(), beside(view.to_screen(*p)))),
            },
            _ => Overlay::default(),
        }
    }

    fn forget(&mut self, id: i32) {
        self.down.retain(|(p, _)| *p != id);
    }

    fn track(&mut self, p: &Pointer) {
        match self.down.iter_mut().find(|(id, _)| *id == p.id) {
            Some(entry) => entry.1 = p.at,
            None => self.down.push((p.id, p.at)),
        }
    }

    /// A pointer went down.
    pub fn down(&mut self, p: Pointer, cx: &Context) -> Vec<Out> {
        self.last = Some(p.at);
        if !p.primary {
            // A right click or a second button does nothing (no selection, no drag).
            return Vec::new();
        }
        self.track(&p);
        let mut out = Vec::new();
        // A second finger: whatever the first was doing becomes a pinch.
        if self.down.len() == 2 && p.kind == PointerKind::Touch {
            if matches!(self.state, State::Editing { .. }) {
                out.push(Out::Act(Action::CancelGesture));
            }
            self.state = State::Pinching {
                a: self.down[0],
                b: self.down[1],
            };
            self.snapped = None;
            return out;
        }
        if self.state != State::Idle {
            return out;
        }
        let world = cx.view.to_world(p.at);
        let tool = cx.state.tool;
        match tool {
            Tool::Body | Tool::Coil | Tool::Dashpot => {
                let features = snap::features(&cx.state.file);
                let from = snap::snap(world, &cx.view, &features, |_| false, p.shift);
                self.snapped = (from.kind != SnapKind::Free).then_some(from.point);
                self.state = State::Drawing {
                    pointer: p.id,
                    tool,
                    from: from.point,
                    to: from.point,
                    start_px: p.at,
                    moved: false,
                    features,
                };
            }
            _ => {
                let tolerance = p.kind.tolerance();
                let handle = (tool == Tool::Select && !cx.state.present)
                    .then(|| scene::hit_handle(cx.scene, p.at, tolerance.max(8.0)))
                    .flatten();
                // A finger drags only the selected part, so that part wins under it, also
                // where a load or a spring lies over it.
                let selected = cx.state.selection.filter(|&t| {
                    p.kind == PointerKind::Touch
                        && t.is_element()
                        && scene::hits_target(cx.scene, p.at, tolerance, t)
                });
                let press = match (handle, selected) {
                    (Some(h), _) => Press::Handle(h),
                    (None, Some(t)) => Press::Part(t),
                    (None, None) => match scene::hit(cx.scene, p.at, tolerance) {
                        Some(t) => Press::Part(t),
                        None => Press::Empty,
                    },
                };
                self.state = State::Pressed {
                    pointer: p.id,
                    kind: p.kind,
                    start: p.at,
                    press,
                };
            }
        }
        out
    }

    /// A pointer moved.
    pub fn moved(&mut self, p: Pointer, cx: &Context) -> Vec<Out> {
        self.last = Some(p.at);
        if !self.down.iter().any(|(id, _)| *id == p.id) {
            return Vec::new();
        }
        self.track(&p);
        let world = cx.view.to_world(p.at);
        let mut out = Vec::new();
        let state = std::mem::replace(&mut self.state, State::Idle);
        self.state = match state {
            State::Pressed {
                pointer,
                kind,
                start,
                press,
            } if pointer == p.id => {
                if dist(p.at, start) <= kind.slop() {
                    State::Pressed {
                        pointer,
                        kind,
                        start,
                        press,
                    }
                } else {
                    self.start_drag(pointer, press, start, p, cx, &mut out)
                }
            }
            State::Editing {
                pointer,
                dragged,
                start,
                features,
                ..
            } if pointer == p.id => {
                let (edit, point) = self.drag_edit(dragged, start, world, &features, p, cx);
                out.push(Out::Act(Action::Preview(edit)));
                let label = Some((drag_label(dragged, point, cx.view.scale), point));
                State::Editing {
                    pointer,
                    dragged,
                    start,
                    features,
                    label,
                }
            }
            State::Panning { pointer, last } if pointer == p.id => {
                out.push(Out::View(
                    cx.view.panned([p.at[0] - last[0], p.at[1] - last[1]]),
                ));
                State::Panning {
                    pointer,
                    last: p.at,
                }
            }
            State::Pinching { a, b } => {
                let (old_a, old_b) = (a.1, b.1);
                let (new_a, new_b) = if p.id == a.0 {
                    (p.at, old_b)
                } else if p.id == b.0 {
                    (old_a, p.at)
                } else {
                    (old_a, old_b)
                };
                let (d0, d1) = (dist(old_a, old_b), dist(new_a, new_b));
                if d0 > 1.0 && d1 > 1.0 {
                    let (m0, m1) = (mid(old_a, old_b), mid(new_a, new_b));
                    let view = cx
                        .view
                        .zoomed_about(m0, d1 / d0, cx.fitted)
                        .panned([m1[0] - m0[0], m1[1] - m0[1]]);
                    out.push(Out::View(view));
                }
                State::Pinching {
                    a: (a.0, new_a),
                    b: (b.0, new_b),
                }
            }
            State::Drawing {
                pointer,
                tool,
                from,
                start_px,
                moved,
                features,
                ..
            } if pointer == p.id => {
                let to = snap::snap(world, &cx.view, &features, |_| false, p.shift);
                self.snapped = (to.kind != SnapKind::Free).then_some(to.point);
                State::Drawing {
                    pointer,
                    tool,
                    from,
                    to: to.point,
                    start_px,
                    moved: moved || dist(p.at, start_px) > PointerKind::Mouse.slop(),
                    features,
                }
            }
            other => other,
        };
        out
    }

    /// The press has become a drag.
    fn start_drag(
        &mut self,
        pointer: i32,
        press: Press,
        start_px: [f64; 2],
        p: Pointer,
        cx: &Context,
        out: &mut Vec<Out>,
    ) -> State {
        // A finger moves only the selected part: on a phone a part covers much of the view, and
        // a swipe that starts on one scrolls the page (or here, sideways, pans) rather than
        // moving it. A tap selects it; then it drags.
        let unselected_touch = p.kind == PointerKind::Touch
            && matches!(press, Press::Part(t) if Some(t) != cx.state.selection);
        let editable = cx.state.tool == Tool::Select && !cx.state.present && !unselected_touch;
        let dragged = match press {
            Press::Handle(handle) if editable => Some(Dragged::Handle {
                handle,
                anchor: handle_anchor(cx, handle),
            }),
            Press::Part(target) if editable => match target {
                Target::Body(body) => cx.state.file.bodies.get(body).map(|b| Dragged::Body {
                    body,
                    anchor: b.position,
                }),
                Target::Load(_) | Target::Output(_) => {
                    let handle = Handle::Point(target, PointEnd::At);
                    Some(Dragged::Handle {
                        handle,
                        anchor: handle_anchor(cx, handle),
                    })
                }
                Target::Spring(_) | Target::Dashpot(_) => match link_kind(cx, target) {
                    Some(LinkKind::Bushing) => {
                        let handle = Handle::Point(target, PointEnd::At);
                        Some(Dragged::Handle {
                            handle,
                            anchor: handle_anchor(cx, handle),
                        })
                    }
                    Some(LinkKind::Coil) => Some(Dragged::Link { target }),
                    None => None,
                },
                _ => None,
            },
            _ => None,
        };
        let Some(dragged) = dragged else {
            // Empty space, present mode, or a tool that clicks: the drag pans.
            out.push(Out::View(
                cx.view
                    .panned([p.at[0] - start_px[0], p.at[1] - start_px[1]]),
            ));
            return State::Panning {
                pointer,
                last: p.at,
            };
        };
        let target = match dragged {
            Dragged::Body { body, .. } => Some(Target::Body(body)),
            Dragged::Handle { handle, .. } => Some(handle_target(handle)),
            Dragged::Link { target } => Some(target),
        };
        if target != cx.state.selection {
            out.push(Out::Act(Action::Select(target)));
        }
        out.push(Out::Act(Action::BeginGesture));
        let features = match dragged {
            Dragged::Body { body, .. } => snap::features_for_moving(&cx.state.file, body),
            _ => snap::features(&cx.state.file),
        };
        let start = cx.view.to_world(start_px);
        let world = cx.view.to_world(p.at);
        let (edit, point) = self.drag_edit(dragged, start, world, &features, p, cx);
        out.push(Out::Act(Action::Preview(edit)));
        State::Editing {
            pointer,
            dragged,
            start,
            features,
            label: Some((drag_label(dragged, point, cx.view.scale), point)),
        }
    }

    /// The edit a drag has made so far, and the model point the read-out is about.
    fn drag_edit(
        &mut self,
        dragged: Dragged,
        start: [f64; 2],
        world: [f64; 2],
        features: &[Feature],
        p: Pointer,
        cx: &Context,
    ) -> (Edit, [f64; 2]) {
        let moved = [world[0] - start[0], world[1] - start[1]];
        match dragged {
            Dragged::Body { body, anchor } => {
                let raw = [anchor[0] + moved[0], anchor[1] + moved[1]];
                let s = snap::snap(raw, &cx.view, features, |_| false, p.shift);
                self.snapped = (s.kind != SnapKind::Free).then_some(s.point);
                let by = [s.point[0] - anchor[0], s.point[1] - anchor[1]];
                (Edit::MoveBody { body, by }, s.point)
            }
            Dragged::Handle { handle, anchor } => {
                let raw = [anchor[0] + moved[0], anchor[1] + moved[1]];
                let point = match handle {
                    // A turn knob snaps to 15° steps, not to points.
                    Handle::Turn(_) => {
                        let centre = turn_centre(cx, handle);
                        let (dx, dy) = (world[0] - centre[0], world[1] - centre[1]);
                        let mut angle = dy.atan2(dx);
                        if !p.shift {
                            let step = 15f64.to_radians();
                            angle = (angle / step).round() * step;
                        }
                        self.snapped = None;
                        let r = dx.hypot(dy).max(1e-9);
                        [centre[0] + r * angle.cos(), centre[1] + r * angle.sin()]
                    }
                    _ => {
                        let s = snap::snap(raw, &cx.view, features, |f| f.point == anchor, p.shift);
                        self.snapped = (s.kind != SnapKind::Free).then_some(s.point);
                        s.point
                    }
                };
                let point = keep_visible(cx, handle, point, p.alt);
                (
                    Edit::Drag {
                        handle,
                        to: point,
                        symmetric: p.alt,
                    },
                    point,
                )
            }
            Dragged::Link { target } => {
                let step = snap::grid_step(cx.view.scale);
                let by = if p.shift {
                    moved
                } else {
                    moved.map(|v| (v / step).round() * step)
                };
                self.snapped = None;
                (Edit::Nudge { target, by }, world)
            }
        }
    }

    /// A pointer went up.
    pub fn up(&mut self, p: Pointer, cx: &Context) -> Vec<Out> {
        self.last = Some(p.at);
        let was_down = self.down.iter().any(|(id, _)| *id == p.id);
        self.forget(p.id);
        if !was_down {
            return Vec::new();
        }
        let mut out = Vec::new();
        let state = std::mem::replace(&mut self.state, State::Idle);
        self.snapped = None;
        match state {
            State::Pressed { pointer, press, .. } if pointer == p.id => {
                out.extend(self.click(press, cx.view.to_world(p.at), p, cx));
            }
            State::Editing { pointer, .. } if pointer == p.id => {
                out.push(Out::Act(Action::CommitGesture));
            }
            State::Drawing {
                pointer,
                tool,
                from,
                to,
                moved,
                ..
            } if pointer == p.id => {
                if let Some(edit) = draft_edit(tool, from, to, moved, cx) {
                    out.push(Out::Act(Action::Apply(edit)));
                }
            }
            State::Pinching { a, b } => {
                // The other finger pans on.
                let other = if a.0 == p.id { b } else { a };
                self.state = State::Panning {
                    pointer: other.0,
                    last: other.1,
                };
            }
            other => {
                if !matches!(other, State::Panning { pointer, .. } if pointer == p.id) {
                    self.state = other;
                }
            }
        }
        out
    }

    /// A click (a press that did not move): select, or the tool's action.
    fn click(&self, press: Press, world: [f64; 2], p: Pointer, cx: &Context) -> Vec<Out> {
        let pick = p.kind.tolerance() / cx.view.scale;
        let part = match press {
            Press::Part(t) => Some(t),
            _ => None,
        };
        let snapped = |world: [f64; 2]| {
            snap::snap(
                world,
                &cx.view,
                &snap::features(&cx.state.file),
                |_| false,
                p.shift,
            )
            .point
        };
        let act = |a: Action| vec![Out::Act(a)];
        match cx.state.tool {
            Tool::Select | Tool::Body | Tool::Coil | Tool::Dashpot => match press {
                Press::Handle(_) => Vec::new(),
                _ if part == cx.state.selection => Vec::new(),
                _ => act(Action::Select(part)),
            },
            Tool::Bushing => act(Action::Apply(Edit::AddBushing {
                at: snapped(world),
                pick,
            })),
            Tool::Force => act(Action::Apply(Edit::AddLoad {
                kind: LoadKind::Force,
                at: snapped(world),
                pick,
            })),
            Tool::Unbalance => act(Action::Apply(Edit::AddLoad {
                kind: LoadKind::UnbalancePair,
                at: snapped(world),
                pick,
            })),
            Tool::Output => act(Action::Apply(Edit::AddOutput {
                at: snapped(world),
                axis: cx.state.tool_options.output_axis,
                pick,
            })),
            Tool::Guide => {
                let body = crate::doc::edit::bodies_at(&cx.state.file, world, pick)
                    .first()
                    .copied();
                match body {
                    Some(body) => act(Action::Apply(Edit::SetGuide {
                        body,
                        free: cx.state.tool_options.guide_free,
                        angle_deg: cx.state.tool_options.guide_angle_deg,
                    })),
                    None => Vec::new(),
                }
            }
            Tool::Delete => match part {
                Some(t) => act(Action::RequestDelete(t)),
                None => Vec::new(),
            },
            Tool::DamperPoint => {
                let at = snapped(world);
                match crate::doc::edit::bodies_at(&cx.state.file, at, pick).first() {
                    Some(&body) => act(Action::SetDamperPoint { body, at }),
                    None => Vec::new(),
                }
            }
        }
    }

    /// The browser took the pointer away (`pointercancel`): the gesture ends as if it had not
    /// happened.
    pub fn cancel(&mut self, id: i32) -> Vec<Out> {
        let was_down = self.down.iter().any(|(p, _)| *p == id);
        self.forget(id);
        if !was_down {
            return Vec::new();
        }
        self.abandon()
    }

    /// Escape: abandon a gesture in progress; else leave the tool; else clear the selection.
    pub fn escape(&mut self, cx: &Context) -> Vec<Out> {
        if self.busy() {
            self.down.clear();
            return self.abandon();
        }
        if cx.state.tool != Tool::Select {
            return vec![Out::Act(Action::SetTool(Tool::Select))];
        }
        if cx.state.pending_delete.is_some() {
            return vec![Out::Act(Action::CancelDelete)];
        }
        if cx.state.selection.is_some() {
            return vec![Out::Act(Action::Select(None))];
        }
        Vec::new()
    }

    fn abandon(&mut self) -> Vec<Out> {
        let state = std::mem::replace(&mut self.state, State::Idle);
        self.snapped = None;
        match state {
            State::Editing { .. } => vec![Out::Act(Action::CancelGesture)],
            _ => Vec::new(),
        }
    }
}

fn link_kind(cx: &Context, target: Target) -> Option<LinkKind> {
    match target {
        Target::Spring(i) => cx.state.file.springs.get(i).map(|s| s.kind),
        Target::Dashpot(i) => cx.state.file.dashpots.get(i).map(|d| d.kind),
        _ => None,
    }
}

fn handle_target(handle: Handle) -> Target {
    match handle {
        Handle::Point(t, _) | Handle::Turn(t) => t,
        Handle::Resize(j, _) => Target::Body(j),
    }
}

/// Where the point a handle moves is now (model space).
fn handle_anchor(cx: &Context, handle: Handle) -> [f64; 2] {
    let file = &cx.state.file;
    let model = &cx.state.model;
    match handle {
        Handle::Point(target, end) => match (target, end) {
            (Target::Spring(i), e) => file
                .springs
                .get(i)
                .and_then(|s| match e {
                    PointEnd::At => s.at,
                    PointEnd::From => s.from_at,
                    PointEnd::To => s.to_at,
                })
                .unwrap_or_default(),
            (Target::Dashpot(i), e) => file
                .dashpots
                .get(i)
                .and_then(|d| match e {
                    PointEnd::At => d.at,
                    PointEnd::From => d.from_at,
                    PointEnd::To => d.to_at,
                })
                .unwrap_or_default(),
            (Target::Load(i), _) => model.loads.get(i).map(|l| l.at).unwrap_or_default(),
            (Target::Output(i), _) => model.outputs.get(i).map(|o| o.at).unwrap_or_default(),
            _ => [0.0, 0.0],
        },
        Handle::Resize(j, grip) => {
            let Some(b) = file.bodies.get(j) else {
                return [0.0, 0.0];
            };
            let c = b.position;
            match (grip, b.shape) {
                (crate::doc::Grip::Rect(sx, sy), Some(Shape::Rect([w, h]))) => [
                    c[0] + 0.5 * f64::from(sx) * w,
                    c[1] + 0.5 * f64::from(sy) * h,
                ],
                (crate::doc::Grip::Rim, Some(Shape::Circle(r))) => {
                    let a = std::f64::consts::FRAC_PI_4;
                    [c[0] + r * a.cos(), c[1] + r * a.sin()]
                }
                _ => c,
            }
        }
        Handle::Turn(_) => turn_centre(cx, handle),
    }
}

/// The smallest outline a resize drag gives a body, in screen pixels: it stays in sight and
/// can be grabbed again (a smaller size is typed in its fields).
const MIN_OUTLINE_PX: f64 = 8.0;

/// `point` for a resize grip held back so that the outline stays at least
/// [`MIN_OUTLINE_PX`] across (`symmetric`: about the centre): dragged onto or past the
/// opposite side, a rectangle stops short of it instead of becoming a line.
fn keep_visible(cx: &Context, handle: Handle, point: [f64; 2], symmetric: bool) -> [f64; 2] {
    let Handle::Resize(j, grip) = handle else {
        return point;
    };
    let Some(b) = cx.state.file.bodies.get(j) else {
        return point;
    };
    let least = MIN_OUTLINE_PX / cx.view.scale;
    let c = b.position;
    match (grip, b.shape) {
        (crate::doc::Grip::Rect(sx, sy), Some(Shape::Rect([w, h]))) => {
            let mut out = point;
            for (k, s, size) in [(0usize, sx, w), (1, sy, h)] {
                if s == 0 {
                    continue;
                }
                let s = f64::from(s);
                let (from, least) = if symmetric {
                    (c[k], 0.5 * least)
                } else {
                    (c[k] - s * 0.5 * size, least)
                };
                out[k] = from + s * (s * (point[k] - from)).max(least);
            }
            out
        }
        (crate::doc::Grip::Rim, Some(Shape::Circle(_))) => {
            let (dx, dy) = (point[0] - c[0], point[1] - c[1]);
            let r = dx.hypot(dy);
            let least = 0.5 * least;
            if r >= least {
                point
            } else if r > 0.0 {
                [c[0] + dx * least / r, c[1] + dy * least / r]
            } else {
                [c[0] + least, c[1]]
            }
        }
        _ => point,
    }
}

/// The point a turn handle turns about: the bushing's point or the body's centre.
fn turn_centre(cx: &Context, handle: Handle) -> [f64; 2] {
    let file = &cx.state.file;
    match handle {
        Handle::Turn(Target::Spring(i)) => file.springs.get(i).and_then(|s| s.at),
        Handle::Turn(Target::Dashpot(i)) => file.dashpots.get(i).and_then(|d| d.at),
        Handle::Turn(Target::Body(j)) => file.bodies.get(j).map(|b| b.position),
        _ => None,
    }
    .unwrap_or_default()
}

fn drag_label(dragged: Dragged, point: [f64; 2], scale: f64) -> String {
    match dragged {
        Dragged::Body { anchor, .. } => {
            format!(
                "{} (moved {})",
                coordinates(point, scale),
                length_angle(anchor, point)
            )
        }
        Dragged::Handle {
            handle: Handle::Turn(_),
            anchor,
        } => {
            let angle = (point[1] - anchor[1]).atan2(point[0] - anchor[0]);
            format!("angle {}°", sig(angle.to_degrees(), 3))
        }
        Dragged::Handle { anchor, .. } => {
            format!(
                "{} (moved {})",
                coordinates(point, scale),
                length_angle(anchor, point)
            )
        }
        Dragged::Link { .. } => coordinates(point, scale),
    }
}

/// The edit a finished draft makes: a body from its outline (a click without a drag places a
/// body of four grid steps), a coil spring or dashpot along its line.
fn draft_edit(tool: Tool, from: [f64; 2], to: [f64; 2], moved: bool, cx: &Context) -> Option<Edit> {
    let options = cx.state.tool_options;
    let pick = scene::HIT_TOLERANCE / cx.view.scale;
    match tool {
        Tool::Body => {
            let step = snap::grid_step(cx.view.scale);
            let (centre, w, h) = if moved && from != to {
                (
                    mid(from, to),
                    (to[0] - from[0]).abs(),
                    (to[1] - from[1]).abs(),
                )
            } else {
                (from, 4.0 * step, 4.0 * step)
            };
            let shape = match options.body_shape {
                BodyShape::Rect => Shape::Rect([w.max(step), h.max(step)]),
                BodyShape::Circle => {
                    let r = if moved && from != to {
                        dist(from, to)
                    } else {
                        2.0 * step
                    };
                    return Some(Edit::AddBody {
                        shape: Shape::Circle(r),
                        centre: from,
                        mass: options.mass,
                    });
                }
            };
            Some(Edit::AddBody {
                shape,
                centre,
                mass: options.mass,
            })
        }
        Tool::Coil | Tool::Dashpot => Some(Edit::AddCoil {
            dashpot: tool == Tool::Dashpot,
            from,
            to,
            pick,
        }),
        _ => None,
    }
}

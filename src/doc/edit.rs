//! Edits of the model file that the editor's tools and gestures make: moving a body with what is
//! attached to it, moving one point, resizing and turning, adding parts, guides, deleting with
//! dependents, renaming with every reference. Each is a pure function from a file to a new
//! file (or the reason it cannot be done); the reducer then checks the result like any file,
//! so no edit can leave an invalid model behind.
//!
//! Points are global in format v1, so a body's attachments move with it explicitly. Coordinates
//! set by the pointer are tidied to the nanometre, so that a snapped 0.15 is written as 0.15
//! and not 0.15000000000000002.

use crate::model::{
    AnalysisFile, Axis, BodyFile, DashpotFile, GROUND, LinkKind, LoadFile, LoadKind, Model,
    ModelFile, OutputFile, Shape, SpringFile,
};

use super::target::Target;

/// Which point of an element a handle moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PointEnd {
    /// A bushing's point, a load's point, an output's point.
    At,
    /// A coil's end on its `from` side.
    From,
    /// A coil's end on its `to` side.
    To,
}

/// A grip of a body's outline: `(sx, sy)` in {−1, 0, 1}² names a rectangle's corner (both
/// non-zero) or edge (one zero); a circle has one grip on its rim.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Grip {
    Rect(i8, i8),
    Rim,
}

/// A handle of the selected part.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Handle {
    /// Moves one point of an element.
    Point(Target, PointEnd),
    /// Turns a bushing's frame (a spring or dashpot) or a body's guide.
    Turn(Target),
    /// Resizes a body.
    Resize(usize, Grip),
}

/// How a new body gets its mass.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MassFrom {
    /// A plate of this density (kg/m³) and thickness (m).
    Plate { density: f64, thickness: f64 },
    /// A typed mass (kg).
    Given(f64),
}

/// One change of the document.
#[derive(Clone, Debug, PartialEq)]
pub enum Edit {
    /// Set field `key` of `target` to the typed text (see [`super::fields`]).
    Field {
        target: Target,
        key: String,
        text: String,
    },
    /// Move body `body` by `by` (m), with every point attached to it.
    MoveBody { body: usize, by: [f64; 2] },
    /// Drag a handle to the model point `to`; `symmetric` resizes about the centre.
    Drag {
        handle: Handle,
        to: [f64; 2],
        symmetric: bool,
    },
    /// Move the selected element (a body with its attachments, or a point element) by `by`.
    Nudge { target: Target, by: [f64; 2] },
    /// A body with the given outline, centred at `centre`.
    AddBody {
        shape: Shape,
        centre: [f64; 2],
        mass: MassFrom,
    },
    /// A bushing at `at`, joining the topmost body there to the next body under it, or to
    /// ground. `pick` is the pointer's reach in metres (for bodies without an outline).
    AddBushing { at: [f64; 2], pick: f64 },
    /// A coil spring (or a coil dashpot) from `from` to `to`; each end on the topmost body
    /// there, or on ground.
    AddCoil {
        dashpot: bool,
        from: [f64; 2],
        to: [f64; 2],
        pick: f64,
    },
    /// A force or an unbalance pair at `at` on the topmost body there.
    AddLoad {
        kind: LoadKind,
        at: [f64; 2],
        pick: f64,
    },
    /// An output at `at` on the topmost body there.
    AddOutput { at: [f64; 2], axis: Axis, pick: f64 },
    /// An output on body `body` at `at` (its centre when `None`).
    AddOutputOn {
        body: usize,
        at: Option<[f64; 2]>,
        axis: Axis,
    },
    /// The motions body `body` may make (all three: no guide) and its guide's angle.
    SetGuide {
        body: usize,
        free: [bool; 3],
        angle_deg: f64,
    },
    /// Delete an element and everything that depends on it.
    Delete(Target),
    /// Give an element a new id, updating every reference to it.
    Rename { target: Target, id: String },
    /// Add a term to a periodic load's Fourier series (the next free order).
    AddHarmonic { load: usize },
    /// Remove term `term` of a periodic load.
    RemoveHarmonic { load: usize, term: usize },
    /// Body `body`'s mass from a plate of its outline, `density` (kg/m³) and `thickness` (m);
    /// its inertia is then derived from the outline.
    PlateMass {
        body: usize,
        density: f64,
        thickness: f64,
    },
    /// Replace the whole document (a design added by the damper designer, a restored file).
    Replace(Box<ModelFile>),
}

/// Default values of new parts, chosen so a student's first model vibrates at a few hertz.
pub const NEW_BUSHING_K: f64 = 10_000.0;
pub const NEW_COIL_K: f64 = 1_000.0;
pub const NEW_DASHPOT_C: f64 = 10.0;
pub const NEW_FORCE_N: f64 = 10.0;
pub const NEW_UNBALANCE_KG: f64 = 0.05;
pub const NEW_UNBALANCE_E_M: f64 = 0.03;
/// Steel, and a 10 mm plate: the default material of a drawn body.
pub const STEEL_DENSITY: f64 = 7850.0;
pub const PLATE_THICKNESS_M: f64 = 0.01;

/// Rounds a pointer-set coordinate to the nanometre.
pub fn tidy(x: f64) -> f64 {
    let t = (x * 1e9).round() / 1e9;
    if t == 0.0 { 0.0 } else { t }
}

fn tidy_point(p: [f64; 2]) -> [f64; 2] {
    [tidy(p[0]), tidy(p[1])]
}

fn shifted(p: [f64; 2], by: [f64; 2]) -> [f64; 2] {
    tidy_point([p[0] + by[0], p[1] + by[1]])
}

/// The area of a body's outline (m²), for a plate's mass.
pub fn shape_area(shape: Shape) -> f64 {
    match shape {
        Shape::Rect([w, h]) => w * h,
        Shape::Circle(r) => std::f64::consts::PI * r * r,
    }
}

/// The mass of a plate of `shape`, `density` (kg/m³) and `thickness` (m).
pub fn plate_mass(shape: Shape, density: f64, thickness: f64) -> f64 {
    shape_area(shape) * density * thickness
}

/// The stiffness of a helical coil spring, `k = G d⁴ / (8 D³ n)` (physics.md § 9): shear
/// modulus `g` (Pa), wire diameter `d` (m), mean coil diameter `coil` (m), `n` active coils.
pub fn coil_stiffness(g: f64, d: f64, coil: f64, n: f64) -> f64 {
    g * d.powi(4) / (8.0 * coil.powi(3) * n)
}

/// A coil spring's stiffness from its wire, as [`coil_stiffness`], with the spring's own
/// checks: every value > 0, and a wire thinner than the coil it is wound into (d < D); a note
/// beside the result when the spring index D/d is outside the 4 to 12 that springs are wound
/// with (a likely typo, such as 30 mm for 3 mm).
pub fn coil_from_wire(g: f64, d: f64, coil: f64, n: f64) -> Result<(f64, Option<String>), String> {
    if !(g > 0.0 && d > 0.0 && coil > 0.0 && n > 0.0) {
        return Err("every value must be > 0".to_owned());
    }
    if d >= coil {
        return Err(
            "the wire must be thinner than the coil it is wound into: d < D (D is the coil's mean diameter)"
                .to_owned(),
        );
    }
    let index = coil / d;
    let note = (!(4.0..=12.0).contains(&index)).then(|| {
        format!(
            "D/d = {}: springs are wound with D/d from about 4 to 12; check d and D",
            round_sig(index, 3)
        )
    });
    Ok((coil_stiffness(g, d, coil, n), note))
}

/// Whether body `j` of `file` covers model point `p`; a body without an outline covers the
/// disc of radius `pick` around its centre.
pub fn body_covers(file: &ModelFile, j: usize, p: [f64; 2], pick: f64) -> bool {
    let Some(b) = file.bodies.get(j) else {
        return false;
    };
    let (dx, dy) = (p[0] - b.position[0], p[1] - b.position[1]);
    match b.shape {
        Some(Shape::Rect([w, h])) => dx.abs() <= 0.5 * w + 1e-12 && dy.abs() <= 0.5 * h + 1e-12,
        Some(Shape::Circle(r)) => dx.hypot(dy) <= r + 1e-12,
        None => dx.hypot(dy) <= pick,
    }
}

/// The bodies covering `p`, topmost (drawn last) first.
pub fn bodies_at(file: &ModelFile, p: [f64; 2], pick: f64) -> Vec<usize> {
    (0..file.bodies.len())
        .rev()
        .filter(|&j| body_covers(file, j, p, pick))
        .collect()
}

/// The id a link end at `p` attaches to: the topmost body there, or ground.
fn end_at(file: &ModelFile, p: [f64; 2], pick: f64) -> String {
    bodies_at(file, p, pick)
        .first()
        .map(|&j| file.bodies[j].id.clone())
        .unwrap_or_else(|| GROUND.to_owned())
}

/// A fresh id `base1`, `base2`, … not among `taken`.
pub fn fresh_id<'a>(base: &str, taken: impl Iterator<Item = &'a str> + Clone) -> String {
    (1..)
        .map(|k| format!("{base}{k}"))
        .find(|id| !taken.clone().any(|t| t == id))
        .unwrap_or_else(|| base.to_owned())
}

/// The ids of every element of `file` (ids must be unique within their list only, but a new
/// part gets a name no other part has, which reads better).
fn all_ids(file: &ModelFile) -> Vec<&str> {
    let mut ids: Vec<&str> = file.bodies.iter().map(|b| b.id.as_str()).collect();
    ids.extend(file.springs.iter().map(|s| s.id.as_str()));
    ids.extend(file.dashpots.iter().map(|d| d.id.as_str()));
    ids.extend(file.loads.iter().map(|l| l.id.as_str()));
    ids
}

fn new_id(file: &ModelFile, base: &str) -> String {
    let ids = all_ids(file);
    fresh_id(base, ids.iter().copied())
}

/// The elements that cannot stay when `target` is deleted: for a body, every link with an end
/// on it, every load on it and every output on it. In file order.
pub fn dependents(file: &ModelFile, target: Target) -> Vec<Target> {
    let Target::Body(j) = target else {
        return Vec::new();
    };
    let Some(id) = file.bodies.get(j).map(|b| b.id.as_str()) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for (i, s) in file.springs.iter().enumerate() {
        if s.from == id || s.to == id {
            out.push(Target::Spring(i));
        }
    }
    for (i, d) in file.dashpots.iter().enumerate() {
        if d.from == id || d.to == id {
            out.push(Target::Dashpot(i));
        }
    }
    for (i, l) in file.loads.iter().enumerate() {
        if l.body == id {
            out.push(Target::Load(i));
        }
    }
    if let Some(a) = &file.analysis {
        for (i, o) in a.outputs.iter().enumerate() {
            if o.body == id {
                out.push(Target::Output(i));
            }
        }
    }
    out
}

/// Words for a deletion that takes dependents along: "the springs left and right, the load
/// motors and 1 output".
pub fn describe_dependents(file: &ModelFile, list: &[Target]) -> String {
    let names = |pick: fn(Target) -> bool| -> Vec<String> {
        list.iter()
            .filter(|t| pick(**t))
            .filter_map(|t| t.id(file))
            .map(|id| format!("“{id}”"))
            .collect()
    };
    let mut parts = Vec::new();
    for (what, plural, pick) in [
        (
            "spring",
            "springs",
            (|t| matches!(t, Target::Spring(_))) as fn(Target) -> bool,
        ),
        ("dashpot", "dashpots", |t| matches!(t, Target::Dashpot(_))),
        ("load", "loads", |t| matches!(t, Target::Load(_))),
        ("output", "outputs", |t| matches!(t, Target::Output(_))),
    ] {
        let n = names(pick);
        match n.len() {
            0 => {}
            1 => parts.push(format!("the {what} {}", n[0])),
            _ => parts.push(format!("the {plural} {}", join_and(&n))),
        }
    }
    join_and(&parts)
}

fn join_and(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}

/// Applies `edit` to `file` (whose checked form is `model`). The result is not yet checked:
/// the reducer checks it like any file. `Err` says why the edit cannot be made.
pub fn apply(file: &ModelFile, model: &Model, edit: &Edit) -> Result<ModelFile, String> {
    let mut out = file.clone();
    match edit {
        Edit::Field { target, key, text } => {
            super::fields::apply(&mut out, model, *target, key, text)?;
        }
        Edit::MoveBody { body, by } => move_body(&mut out, *body, *by)?,
        Edit::Nudge { target, by } => nudge(&mut out, model, *target, *by)?,
        Edit::Drag {
            handle,
            to,
            symmetric,
        } => drag(&mut out, model, *handle, *to, *symmetric)?,
        Edit::AddBody {
            shape,
            centre,
            mass,
        } => add_body(&mut out, *shape, *centre, *mass)?,
        Edit::AddBushing { at, pick } => add_bushing(&mut out, *at, *pick)?,
        Edit::AddCoil {
            dashpot,
            from,
            to,
            pick,
        } => add_coil(&mut out, *dashpot, *from, *to, *pick)?,
        Edit::AddLoad { kind, at, pick } => add_load(&mut out, *kind, *at, *pick)?,
        Edit::AddOutput { at, axis, pick } => {
            let body = *bodies_at(file, *at, *pick).first().ok_or(
                "click on a body: an output is a point of a body whose motion the chart shows",
            )?;
            add_output(&mut out, body, Some(tidy_point(*at)), *axis)?;
        }
        Edit::AddOutputOn { body, at, axis } => add_output(&mut out, *body, *at, *axis)?,
        Edit::SetGuide {
            body,
            free,
            angle_deg,
        } => set_guide(&mut out, *body, *free, *angle_deg)?,
        Edit::Delete(target) => delete(&mut out, *target)?,
        Edit::Rename { target, id } => rename(&mut out, *target, id)?,
        Edit::AddHarmonic { load } => add_harmonic(&mut out, *load)?,
        Edit::RemoveHarmonic { load, term } => {
            let l = out.loads.get_mut(*load).ok_or("no such load")?;
            let h = l
                .harmonics
                .as_mut()
                .ok_or("this load has no Fourier series")?;
            if *term >= h.len() {
                return Err("no such term".to_owned());
            }
            if h.len() == 1 {
                return Err("a periodic load needs at least one term".to_owned());
            }
            h.remove(*term);
        }
        Edit::PlateMass {
            body,
            density,
            thickness,
        } => {
            let b = out.bodies.get_mut(*body).ok_or("no such body")?;
            let shape = b
                .shape
                .ok_or("the body has no outline: give it a rectangle or a circle first")?;
            if !(density.is_finite() && *density > 0.0 && thickness.is_finite() && *thickness > 0.0)
            {
                return Err("the density and the thickness must be positive numbers".to_owned());
            }
            b.mass = round_sig(plate_mass(shape, *density, *thickness), 4);
            b.inertia = None;
        }
        Edit::Replace(file) => out = (**file).clone(),
    }
    Ok(out)
}

fn body_id(file: &ModelFile, j: usize) -> Result<String, String> {
    file.bodies
        .get(j)
        .map(|b| b.id.clone())
        .ok_or_else(|| "no such body".to_owned())
}

/// Moves body `j` and every point attached to it: bushings with an end on it, coil ends on it,
/// its loads' and outputs' points.
fn move_body(file: &mut ModelFile, j: usize, by: [f64; 2]) -> Result<(), String> {
    let id = body_id(file, j)?;
    let b = &mut file.bodies[j];
    b.position = shifted(b.position, by);
    for s in &mut file.springs {
        move_link_points(
            s.kind,
            (&s.from, &s.to),
            (&mut s.at, &mut s.from_at, &mut s.to_at),
            &id,
            by,
        );
    }
    for d in &mut file.dashpots {
        move_link_points(
            d.kind,
            (&d.from, &d.to),
            (&mut d.at, &mut d.from_at, &mut d.to_at),
            &id,
            by,
        );
    }
    for l in &mut file.loads {
        if l.body == id
            && let Some(p) = &mut l.at
        {
            *p = shifted(*p, by);
        }
    }
    if let Some(a) = &mut file.analysis {
        for o in &mut a.outputs {
            if o.body == id
                && let Some(p) = &mut o.at
            {
                *p = shifted(*p, by);
            }
        }
    }
    Ok(())
}

type LinkPoints<'a> = (
    &'a mut Option<[f64; 2]>,
    &'a mut Option<[f64; 2]>,
    &'a mut Option<[f64; 2]>,
);

fn move_link_points(
    kind: LinkKind,
    (from, to): (&str, &str),
    (at, from_at, to_at): LinkPoints,
    id: &str,
    by: [f64; 2],
) {
    let shift = |p: &mut Option<[f64; 2]>| {
        if let Some(q) = p {
            *q = shifted(*q, by);
        }
    };
    match kind {
        LinkKind::Bushing => {
            if from == id || to == id {
                shift(at);
            }
        }
        LinkKind::Coil => {
            if from == id {
                shift(from_at);
            }
            if to == id {
                shift(to_at);
            }
        }
    }
}

/// The slot of a point of an element, with the value it reads as when omitted.
fn point_slot<'a>(
    file: &'a mut ModelFile,
    model: &Model,
    target: Target,
    end: PointEnd,
) -> Result<(&'a mut Option<[f64; 2]>, [f64; 2]), String> {
    let missing = || "that point does not exist".to_owned();
    match (target, end) {
        (Target::Spring(i), e) => {
            let s = file.springs.get_mut(i).ok_or_else(missing)?;
            link_slot(s.kind, e, &mut s.at, &mut s.from_at, &mut s.to_at)
        }
        (Target::Dashpot(i), e) => {
            let d = file.dashpots.get_mut(i).ok_or_else(missing)?;
            link_slot(d.kind, e, &mut d.at, &mut d.from_at, &mut d.to_at)
        }
        (Target::Load(i), PointEnd::At) => {
            let centre = model.loads.get(i).map(|l| l.at).unwrap_or_default();
            let l = file.loads.get_mut(i).ok_or_else(missing)?;
            Ok((&mut l.at, centre))
        }
        (Target::Output(i), PointEnd::At) => {
            let body = file
                .analysis
                .as_ref()
                .and_then(|a| a.outputs.get(i))
                .map(|o| o.body.clone())
                .ok_or_else(missing)?;
            let centre = model
                .body_index(&body)
                .map(|j| model.bodies[j].centre)
                .unwrap_or_default();
            let o = file
                .analysis
                .as_mut()
                .and_then(|a| a.outputs.get_mut(i))
                .ok_or_else(missing)?;
            Ok((&mut o.at, centre))
        }
        _ => Err(missing()),
    }
}

fn link_slot<'a>(
    kind: LinkKind,
    end: PointEnd,
    at: &'a mut Option<[f64; 2]>,
    from_at: &'a mut Option<[f64; 2]>,
    to_at: &'a mut Option<[f64; 2]>,
) -> Result<(&'a mut Option<[f64; 2]>, [f64; 2]), String> {
    match (kind, end) {
        (LinkKind::Bushing, PointEnd::At) => Ok((at, [0.0, 0.0])),
        (LinkKind::Coil, PointEnd::From) => Ok((from_at, [0.0, 0.0])),
        (LinkKind::Coil, PointEnd::To) => Ok((to_at, [0.0, 0.0])),
        _ => Err("that point does not exist".to_owned()),
    }
}

fn nudge(file: &mut ModelFile, model: &Model, target: Target, by: [f64; 2]) -> Result<(), String> {
    match target {
        Target::Body(j) => move_body(file, j, by),
        Target::Spring(_) | Target::Dashpot(_) => {
            let kind = match target {
                Target::Spring(i) => file.springs.get(i).map(|s| s.kind),
                Target::Dashpot(i) => file.dashpots.get(i).map(|d| d.kind),
                _ => None,
            }
            .ok_or("no such link")?;
            let ends: &[PointEnd] = match kind {
                LinkKind::Bushing => &[PointEnd::At],
                LinkKind::Coil => &[PointEnd::From, PointEnd::To],
            };
            for &end in ends {
                let (slot, fallback) = point_slot(file, model, target, end)?;
                *slot = Some(shifted(slot.unwrap_or(fallback), by));
            }
            Ok(())
        }
        Target::Load(_) | Target::Output(_) => {
            let (slot, fallback) = point_slot(file, model, target, PointEnd::At)?;
            *slot = Some(shifted(slot.unwrap_or(fallback), by));
            Ok(())
        }
        Target::Model | Target::Rayleigh | Target::Analysis => {
            Err("select a part to move it".to_owned())
        }
    }
}

/// The smallest size a drag can give a body (m).
const MIN_SIZE: f64 = 1e-6;

fn drag(
    file: &mut ModelFile,
    model: &Model,
    handle: Handle,
    to: [f64; 2],
    symmetric: bool,
) -> Result<(), String> {
    let to = tidy_point(to);
    match handle {
        Handle::Point(target, end) => {
            let (slot, _) = point_slot(file, model, target, end)?;
            *slot = Some(to);
        }
        Handle::Turn(target) => {
            let (centre, angle) = match target {
                Target::Spring(i) => (
                    file.springs.get(i).and_then(|s| s.at).ok_or("no bushing")?,
                    &mut file.springs[i].angle_deg,
                ),
                Target::Dashpot(i) => (
                    file.dashpots
                        .get(i)
                        .and_then(|d| d.at)
                        .ok_or("no bushing")?,
                    &mut file.dashpots[i].angle_deg,
                ),
                Target::Body(j) => {
                    let b = file.bodies.get_mut(j).ok_or("no such body")?;
                    if b.guide.is_none() {
                        return Err(
                            "this body has no guide to turn: choose its free motions first"
                                .to_owned(),
                        );
                    }
                    (b.position, &mut b.guide_angle_deg)
                }
                _ => return Err("nothing to turn".to_owned()),
            };
            let (dx, dy) = (to[0] - centre[0], to[1] - centre[1]);
            if dx == 0.0 && dy == 0.0 {
                return Ok(());
            }
            let degrees = (dy.atan2(dx).to_degrees() * 1e6).round() / 1e6;
            *angle = Some(if degrees == 0.0 { 0.0 } else { degrees });
        }
        Handle::Resize(j, grip) => {
            let b = file.bodies.get_mut(j).ok_or("no such body")?;
            let c = b.position;
            match (grip, b.shape) {
                (Grip::Rim, Some(Shape::Circle(_))) => {
                    let r = (to[0] - c[0]).hypot(to[1] - c[1]);
                    b.shape = Some(Shape::Circle(tidy(r.max(MIN_SIZE))));
                }
                (Grip::Rect(sx, sy), Some(Shape::Rect([w, h]))) => {
                    let (mut w2, mut h2, mut centre) = (w, h, c);
                    for (k, s, size) in [(0usize, sx, &mut w2), (1, sy, &mut h2)] {
                        if s == 0 {
                            continue;
                        }
                        let s = f64::from(s);
                        if symmetric {
                            *size = (2.0 * s * (to[k] - c[k])).max(MIN_SIZE);
                        } else {
                            // The opposite side stays where it is.
                            let fixed = c[k] - s * 0.5 * *size;
                            let new = (s * (to[k] - fixed)).max(MIN_SIZE);
                            centre[k] = fixed + s * 0.5 * new;
                            *size = new;
                        }
                    }
                    b.shape = Some(Shape::Rect([tidy(w2), tidy(h2)]));
                    b.position = tidy_point(centre);
                }
                _ => return Err("this body has no outline to resize".to_owned()),
            }
        }
    }
    Ok(())
}

fn add_body(
    file: &mut ModelFile,
    shape: Shape,
    centre: [f64; 2],
    mass: MassFrom,
) -> Result<(), String> {
    let shape = match shape {
        Shape::Rect([w, h]) => Shape::Rect([tidy(w.abs()), tidy(h.abs())]),
        Shape::Circle(r) => Shape::Circle(tidy(r.abs())),
    };
    if shape_area(shape) <= 0.0 {
        return Err("drag out the body's outline: press, drag and release".to_owned());
    }
    let mass = match mass {
        MassFrom::Plate { density, thickness } => plate_mass(shape, density, thickness),
        MassFrom::Given(m) => m,
    };
    // Three significant digits: a drawn plate's mass is an estimate, and reads better so.
    let mass = round_sig(mass, 3);
    let id = new_id(file, "body");
    file.bodies.push(BodyFile {
        id,
        mass,
        inertia: None,
        position: tidy_point(centre),
        shape: Some(shape),
        guide: None,
        guide_angle_deg: None,
    });
    Ok(())
}

/// `x` rounded to `digits` significant digits: the value printed in scientific notation to
/// that many digits and read back (exact for every finite x, 1e-310 as 1e300, and 0.1 + noise
/// becomes exactly 0.1; a scale factor `10^k` would overflow below about 1e-295).
pub fn round_sig(x: f64, digits: i32) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    // (f64::MAX to 3 digits, 1.80e308, reads as infinity: such an x is kept.)
    format!("{x:.*e}", (digits - 1).max(0) as usize)
        .parse()
        .ok()
        .filter(|r: &f64| r.is_finite())
        .unwrap_or(x)
}

fn add_bushing(file: &mut ModelFile, at: [f64; 2], pick: f64) -> Result<(), String> {
    let under = bodies_at(file, at, pick);
    let Some(&top) = under.first() else {
        return Err(
            "click on a body: a bushing joins it to the body under it, or to ground".to_owned(),
        );
    };
    let to = file.bodies[top].id.clone();
    let from = under
        .get(1)
        .map(|&j| file.bodies[j].id.clone())
        .unwrap_or_else(|| GROUND.to_owned());
    let id = new_id(file, "bushing");
    file.springs.push(SpringFile {
        id,
        kind: LinkKind::Bushing,
        from,
        to,
        at: Some(tidy_point(at)),
        angle_deg: Some(0.0),
        kx: Some(NEW_BUSHING_K),
        ky: Some(NEW_BUSHING_K),
        kr: Some(0.0),
        from_at: None,
        to_at: None,
        k: None,
    });
    Ok(())
}

fn add_coil(
    file: &mut ModelFile,
    dashpot: bool,
    from: [f64; 2],
    to: [f64; 2],
    pick: f64,
) -> Result<(), String> {
    let what = if dashpot { "dashpot" } else { "spring" };
    let a = end_at(file, from, pick);
    let b = end_at(file, to, pick);
    if a == GROUND && b == GROUND {
        return Err(format!(
            "a {what} between two points of ground does nothing: start or end it on a body"
        ));
    }
    if a == b {
        return Err(format!(
            "both ends are on body “{a}”: a {what} joins two different bodies, or a body and ground"
        ));
    }
    let (from, to) = (tidy_point(from), tidy_point(to));
    if (to[0] - from[0]).hypot(to[1] - from[1]) <= 1e-9 {
        return Err(format!(
            "press on one point and release on another: a coil {what} needs a length"
        ));
    }
    if dashpot {
        let id = new_id(file, "dashpot");
        file.dashpots.push(DashpotFile {
            id,
            kind: LinkKind::Coil,
            from: a,
            to: b,
            at: None,
            angle_deg: None,
            cx: None,
            cy: None,
            cr: None,
            from_at: Some(from),
            to_at: Some(to),
            c: Some(NEW_DASHPOT_C),
        });
    } else {
        let id = new_id(file, "spring");
        file.springs.push(SpringFile {
            id,
            kind: LinkKind::Coil,
            from: a,
            to: b,
            at: None,
            angle_deg: None,
            kx: None,
            ky: None,
            kr: None,
            from_at: Some(from),
            to_at: Some(to),
            k: Some(NEW_COIL_K),
        });
    }
    Ok(())
}

fn add_load(file: &mut ModelFile, kind: LoadKind, at: [f64; 2], pick: f64) -> Result<(), String> {
    let Some(&j) = bodies_at(file, at, pick).first() else {
        return Err("click on a body: a load acts on a body".to_owned());
    };
    let body = file.bodies[j].id.clone();
    let mut load = LoadFile::new("", kind, &body);
    load.at = Some(tidy_point(at));
    match kind {
        LoadKind::Force => {
            load.id = new_id(file, "force");
            load.fy = Some(NEW_FORCE_N);
        }
        LoadKind::UnbalancePair => {
            load.id = new_id(file, "motors");
            load.mass = Some(NEW_UNBALANCE_KG);
            load.eccentricity = Some(NEW_UNBALANCE_E_M);
            load.direction_deg = Some(90.0);
        }
        LoadKind::Unbalance => {
            load.id = new_id(file, "rotor");
            load.mass = Some(NEW_UNBALANCE_KG);
            load.eccentricity = Some(NEW_UNBALANCE_E_M);
        }
        LoadKind::Periodic => {
            load.id = new_id(file, "periodic");
            load.base_hz = Some(1.0);
            load.harmonics = Some(vec![crate::model::HarmonicFile {
                order: 1,
                fx: None,
                fy: Some(NEW_FORCE_N),
                mz: None,
                phase_deg: None,
            }]);
        }
    }
    file.loads.push(load);
    Ok(())
}

fn add_output(
    file: &mut ModelFile,
    body: usize,
    at: Option<[f64; 2]>,
    axis: Axis,
) -> Result<(), String> {
    let id = body_id(file, body)?;
    let output = OutputFile {
        body: id.clone(),
        at,
        axis,
        label: None,
    };
    let analysis = file.analysis.get_or_insert_with(AnalysisFile::default);
    shown_already(&analysis.outputs, &output, None)?;
    analysis.outputs.push(output);
    Ok(())
}

/// Refuses `output` when another of `outputs` (but the one at `except`, which it replaces) is
/// the same body, point and axis: the chart would draw one curve twice.
pub(crate) fn shown_already(
    outputs: &[OutputFile],
    output: &OutputFile,
    except: Option<usize>,
) -> Result<(), String> {
    let same = |(i, o): (usize, &OutputFile)| {
        Some(i) != except && o.body == output.body && o.axis == output.axis && o.at == output.at
    };
    if outputs.iter().enumerate().any(same) {
        return Err(format!(
            "the chart already shows {} {} at that point",
            output.body,
            output.axis.name()
        ));
    }
    Ok(())
}

fn set_guide(file: &mut ModelFile, j: usize, free: [bool; 3], angle: f64) -> Result<(), String> {
    let b = file.bodies.get_mut(j).ok_or("no such body")?;
    if free == [false; 3] {
        return Err(
            "a body must keep at least one motion; one that cannot move belongs to ground"
                .to_owned(),
        );
    }
    if free == [true; 3] && angle == 0.0 {
        b.guide = None;
        b.guide_angle_deg = None;
    } else {
        b.guide = Some(Axis::ALL.into_iter().filter(|a| free[a.index()]).collect());
        b.guide_angle_deg = (angle != 0.0).then_some(angle);
    }
    Ok(())
}

fn delete(file: &mut ModelFile, target: Target) -> Result<(), String> {
    if !target.exists(file) || !target.is_element() {
        return Err("nothing to delete".to_owned());
    }
    let mut doomed = dependents(file, target);
    doomed.push(target);
    // Each list keeps what is not doomed (one pass per list, so the indices stay right).
    fn keep<T>(list: &mut Vec<T>, doomed: &[Target], target: fn(usize) -> Target) {
        let mut i = 0;
        list.retain(|_| {
            i += 1;
            !doomed.contains(&target(i - 1))
        });
    }
    keep(&mut file.bodies, &doomed, Target::Body);
    keep(&mut file.springs, &doomed, Target::Spring);
    keep(&mut file.dashpots, &doomed, Target::Dashpot);
    keep(&mut file.loads, &doomed, Target::Load);
    if let Some(a) = &mut file.analysis {
        keep(&mut a.outputs, &doomed, Target::Output);
    }
    Ok(())
}

/// Renames an element; a body's new id is written into every link, load and output that names it.
pub(crate) fn rename(file: &mut ModelFile, target: Target, id: &str) -> Result<(), String> {
    let id = id.trim();
    match target {
        Target::Body(j) => {
            let old = body_id(file, j)?;
            if old == id {
                return Ok(());
            }
            file.bodies[j].id = id.to_owned();
            let fix = |s: &mut String| {
                if *s == old {
                    *s = id.to_owned();
                }
            };
            for s in &mut file.springs {
                fix(&mut s.from);
                fix(&mut s.to);
            }
            for d in &mut file.dashpots {
                fix(&mut d.from);
                fix(&mut d.to);
            }
            for l in &mut file.loads {
                fix(&mut l.body);
            }
            if let Some(a) = &mut file.analysis {
                for o in &mut a.outputs {
                    fix(&mut o.body);
                }
            }
        }
        Target::Spring(i) => file.springs.get_mut(i).ok_or("no such spring")?.id = id.to_owned(),
        Target::Dashpot(i) => file.dashpots.get_mut(i).ok_or("no such dashpot")?.id = id.to_owned(),
        Target::Load(i) => file.loads.get_mut(i).ok_or("no such load")?.id = id.to_owned(),
        Target::Output(_) | Target::Model | Target::Rayleigh | Target::Analysis => {
            return Err("this has no id".to_owned());
        }
    }
    Ok(())
}

fn add_harmonic(file: &mut ModelFile, load: usize) -> Result<(), String> {
    let l = file.loads.get_mut(load).ok_or("no such load")?;
    let h = l.harmonics.get_or_insert_with(Vec::new);
    let order = (1..)
        .find(|n| !h.iter().any(|t| t.order == *n))
        .unwrap_or(1);
    h.push(crate::model::HarmonicFile {
        order,
        fx: None,
        fy: Some(0.0),
        mz: None,
        phase_deg: None,
    });
    Ok(())
}

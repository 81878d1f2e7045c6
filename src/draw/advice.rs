//! Sentences that tell a student what to change: what an incomplete model still needs (a
//! model with no body yet, or bodies nothing holds, is a normal state of the editor, and the
//! results panel says what to add instead of showing an error), and which spring moves which
//! frequency, worded from the energy per mode and the sizing estimates
//! ([`crate::solver::energy`]), and which mount sits off its body. Modes are numbered from 1.

use super::format::sig;
use crate::model::{Axis, End, LinkKind, LoadSpec, Model, ModelFile, Shape};
use crate::solver::{Analysis, Energy, ModeEnergy, Uncoupled};

/// Springs whose shares agree to this fraction of the largest are named together (the two
/// mounts of a symmetric machine).
const TIE: f64 = 1e-9;

/// Couplings below this are rounding (`cos 90°` of a vertical coil), not coupling.
const UNCOUPLED: f64 = 1e-6;

/// "To raise mode 2 (6.479 Hz) most, stiffen spring “left”: it holds 47 % of the mode's
/// strain energy, so 10 % more stiffness raises the frequency by about 2.3 %."
///
/// Mode `i` is an index into the modes (0 for mode 1). The ranking is by strain-energy
/// share, which orders `∂f/∂k_s` for a relative stiffening of each spring (all its
/// stiffnesses by the same factor); the figure is the first-order `f · share / 2` per unit
/// factor. `None` for a rigid-body mode (no spring holds it) or a model without springs.
pub fn raise_mode(model: &Model, energy: &Energy, i: usize) -> Option<String> {
    raise(model, energy.modes.get(i)?, i)
}

/// [`raise_mode`] from mode i's own energy (see [`crate::solver::mode_energy`]).
pub fn raise(model: &Model, mode: &ModeEnergy, i: usize) -> Option<String> {
    // The largest share and the springs within a tie of it, in model order: the head of
    // `Energy::sensitivities`'s ranking, without its sort (which would cost the page).
    let shares = mode.springs.as_ref()?;
    let top = shares.iter().map(|e| e.share).fold(0.0, f64::max);
    if top <= 0.0 {
        return None;
    }
    let tied: Vec<String> = shares
        .iter()
        .zip(&model.springs)
        .filter(|(e, _)| top - e.share <= TIE * top)
        .map(|(_, link)| format!("“{}”", link.id))
        .collect();
    let percent = |x: f64| sig(x * 100.0, 2);
    let (who, holds) = if tied.len() == 1 {
        (format!("spring {}", tied[0]), "it holds".to_owned())
    } else {
        let (last, rest) = tied.split_last().expect("two or more");
        (
            format!("spring {} or {last}", rest.join(", ")),
            "each holds".to_owned(),
        )
    };
    let mut text = format!(
        "To raise mode {} ({} Hz) most, stiffen {who}: {holds} {} % of the mode's strain energy, so 10 % more stiffness raises the frequency by about {} %.",
        i + 1,
        sig(mode.frequency_hz, 4),
        percent(top),
        percent(top * 0.05),
    );
    if mode.is_repeated() {
        text += &format!(
            " (Modes {} to {} share this frequency; the shares are theirs together.)",
            mode.group.start + 1,
            mode.group.end
        );
    }
    Some(text)
}

/// A line on why the uncoupled estimates differ from the natural frequencies: the strongest
/// coupling between two DOFs, or that there is none.
pub fn uncoupled_note(estimates: &[Uncoupled]) -> String {
    let strongest = estimates
        .iter()
        .filter_map(|u| u.coupling.map(|(other, c)| (u.dof, other, c)))
        .fold(None, |best: Option<(usize, usize, f64)>, c| match best {
            Some(b) if b.2 >= c.2 => Some(b),
            _ => Some(c),
        });
    match strongest {
        Some((a, b, c)) if c >= UNCOUPLED => format!(
            "Each estimate holds every other DOF still. The springs couple the motions (most strongly {} and {}, coupling {}), which spreads the natural frequencies apart: the lowest lies below every estimate, the highest above.",
            estimates[a].name,
            estimates[b].name,
            sig(c, 2)
        ),
        _ => {
            "No spring couples one DOF to another: each estimate is a natural frequency.".to_owned()
        }
    }
}

/// A share of a rigid-body motion's kinetic energy above which a DOF takes part in it.
const PART: f64 = 0.01;

/// The bodies that can still move without deforming a spring, with the motions they make, in
/// the global axes of their DOFs (`(body id, ["x", "rz"])`).
pub fn free_motions(model: &Model, analysis: &Analysis) -> Vec<(String, Vec<&'static str>)> {
    let modes = &analysis.modes;
    let asm = &analysis.assembly;
    let mut share = vec![0.0; asm.len()];
    for i in (0..modes.len()).filter(|&i| modes.rigid[i]) {
        let phi = modes.shape(i);
        for (k, s) in share.iter_mut().enumerate() {
            *s += asm.mass[k] * phi[k] * phi[k];
        }
    }
    let mut out: Vec<(String, Vec<&'static str>)> = Vec::new();
    for (k, dof) in asm.dofs.dofs.iter().enumerate() {
        if share[k] <= PART {
            continue;
        }
        let id = &model.bodies[dof.body].id;
        let axis = match dof.axis {
            Axis::X => "x",
            Axis::Y => "y",
            Axis::Rz => "rz",
        };
        match out.iter_mut().find(|(b, _)| b == id) {
            Some((_, axes)) => axes.push(axis),
            None => out.push((id.clone(), vec![axis])),
        }
    }
    out
}

/// A sentence on what the model needs before it vibrates, or `None` when it is held: which
/// bodies nothing holds at all, and which ones a spring holds but not in every direction (one
/// bushing under a block leaves it free to turn about the bushing: one 0 Hz mode, not three).
pub fn missing(model: &Model, analysis: &Analysis) -> Option<String> {
    if model.bodies.is_empty() {
        return Some(
            "The model is empty: choose Body in the toolbar and drag out an outline, then hold it with bushings or springs to ground.".to_owned(),
        );
    }
    let free = free_motions(model, analysis);
    if free.is_empty() {
        return None;
    }
    let linked = |id: &str| {
        let Some(b) = model.body_index(id) else {
            return false;
        };
        model
            .springs
            .iter()
            .any(|l| l.from == End::Body(b) || l.to == End::Body(b))
    };
    let (loose, partly): (Vec<_>, Vec<_>) = free.iter().partition(|(id, _)| !linked(id));
    let mut text = Vec::new();
    if let Some((first, _)) = loose.first() {
        let list: Vec<String> = loose
            .iter()
            .map(|(id, axes)| format!("“{id}” ({})", axes.join(", ")))
            .collect();
        text.push(format!(
            "Nothing holds {} yet: {} free to move without deforming a spring, so those modes are at 0 Hz. Add a spring to ground (or a bushing under it) to hold “{first}”.",
            list.join(" and "),
            if loose.len() == 1 { "it is" } else { "they are" },
        ));
    }
    if !partly.is_empty() {
        // A body nothing touches is free in each of its DOFs, apart from the rest: the others'
        // free motions are what is left.
        let loose_dofs = analysis
            .assembly
            .dofs
            .dofs
            .iter()
            .filter(|d| loose.iter().any(|(id, _)| model.bodies[d.body].id == *id))
            .count();
        let rigid = analysis
            .modes
            .rigid_count()
            .saturating_sub(loose_dofs)
            .max(1);
        let list: Vec<String> = partly.iter().map(|(id, _)| format!("“{id}”")).collect();
        let ways = if rigid == 1 {
            "one motion".to_owned()
        } else {
            format!("{rigid} motions")
        };
        text.push(format!(
            "{} {} held, but not in every direction: {ways} still deform{} no spring (a turn about a single bushing, a slide along a spring's free direction), so {} at 0 Hz. Add another bushing or spring to hold {}.",
            list.join(" and "),
            if partly.len() == 1 { "is" } else { "are" },
            if rigid == 1 { "s" } else { "" },
            if rigid == 1 { "that mode is" } else { "those modes are" },
            if partly.len() == 1 { "it" } else { "them" },
        ));
    }
    Some(text.join(" "))
}

/// Why a model's frequency response is zero at every frequency: it has bodies but no harmonic
/// load (a force or an unbalance), the only loads the chart, the run-up and the designer's
/// figures apply.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Undriven {
    /// No load at all.
    NoLoad,
    /// Periodic loads only: their response is the glass box's Periodic load view.
    PeriodicOnly,
}

impl Undriven {
    /// What the chart says in place of a response.
    pub fn chart(self) -> &'static str {
        match self {
            Undriven::NoLoad => {
                "Nothing drives this model yet, so it does not respond: add a Force (F) or an Unbalance pair (U) from the toolbar, and its frequency response appears here. The natural frequencies need no load."
            }
            Undriven::PeriodicOnly => {
                "This chart is the response to harmonic loads (forces and unbalances), and this model's loads are periodic: their response is in “Inside the analysis” → Periodic load. The dotted lines mark their harmonics."
            }
        }
    }

    /// Why the run-up's buttons are disabled.
    pub fn runup(self) -> &'static str {
        match self {
            Undriven::NoLoad => "A run-up needs a load: add a force or an unbalance pair first.",
            Undriven::PeriodicOnly => {
                "A run-up applies the harmonic loads (forces and unbalances), and this model's loads are periodic."
            }
        }
    }

    /// What the designer says in place of its figures (the damper is sized all the same).
    pub fn designer(self) -> &'static str {
        match self {
            Undriven::NoLoad => {
                "Nothing drives the model yet, so there is no response to reduce: add a force or an unbalance pair, and what the damper does to it shows here. The damper is sized all the same."
            }
            Undriven::PeriodicOnly => {
                "These figures compare the responses to harmonic loads, and this model's loads are periodic: see what the damper does to them in “Inside the analysis” → Periodic load once it is added. The damper is sized all the same."
            }
        }
    }
}

/// Whether nothing in `model` gives a frequency response (see [`Undriven`]); `None` when a
/// harmonic load acts, or when there is no body yet (the modes table says that).
pub fn undriven(model: &Model) -> Option<Undriven> {
    let harmonic = model
        .loads
        .iter()
        .any(|l| matches!(l.kind, LoadSpec::Harmonic { .. }));
    if model.bodies.is_empty() || harmonic {
        None
    } else if model.loads.is_empty() {
        Some(Undriven::NoLoad)
    } else {
        Some(Undriven::PeriodicOnly)
    }
}

/// A spring's or dashpot's point that lies off the body it acts on: the body then acts through
/// an invisible rigid arm, which a student rarely means.
#[derive(Clone, Debug, PartialEq)]
pub struct Detached {
    /// The spring's or dashpot's id.
    pub link: String,
    /// The body's index in the file and its id.
    pub body: usize,
    pub body_id: String,
    /// The point (m) and the nearest point of the body's outline (m).
    pub point: [f64; 2],
    pub nearest: [f64; 2],
}

/// A point counts as off its body when it is further outside the outline than this share of
/// the body's larger size (points on the edge, as the editor snaps them, are on it).
const DETACHED: f64 = 0.05;

/// The springs' and dashpots' points that lie off their bodies' outlines (bodies without an
/// outline are points and are not checked). `model` is `file` checked: its links name their
/// bodies by index, so this is linear in the model's size (the view draws it every frame).
pub fn detached_mounts(file: &ModelFile, model: &Model) -> Vec<Detached> {
    let mut out = Vec::new();
    let mut check = |link: &str, end: End, point: Option<[f64; 2]>| {
        let (End::Body(j), Some(point)) = (end, point) else {
            return;
        };
        let Some(b) = file.bodies.get(j) else { return };
        let c = b.position;
        let (nearest, size) = match b.shape {
            Some(Shape::Rect([w, h])) => (
                [
                    point[0].clamp(c[0] - 0.5 * w, c[0] + 0.5 * w),
                    point[1].clamp(c[1] - 0.5 * h, c[1] + 0.5 * h),
                ],
                w.max(h),
            ),
            Some(Shape::Circle(r)) => {
                let d = [point[0] - c[0], point[1] - c[1]];
                let n = d[0].hypot(d[1]);
                let nearest = if n <= r {
                    point
                } else {
                    [c[0] + d[0] * r / n, c[1] + d[1] * r / n]
                };
                (nearest, 2.0 * r)
            }
            None => return,
        };
        let gap = (point[0] - nearest[0]).hypot(point[1] - nearest[1]);
        if gap > DETACHED * size {
            out.push(Detached {
                link: link.to_owned(),
                body: j,
                body_id: b.id.clone(),
                point,
                nearest,
            });
        }
    };
    let springs = file
        .springs
        .iter()
        .map(|s| (s.kind, s.at, s.from_at, s.to_at))
        .zip(&model.springs);
    let dashpots = file
        .dashpots
        .iter()
        .map(|d| (d.kind, d.at, d.from_at, d.to_at))
        .zip(&model.dashpots);
    for ((kind, at, from_at, to_at), link) in springs.chain(dashpots) {
        match kind {
            LinkKind::Bushing => {
                check(&link.id, link.from, at);
                check(&link.id, link.to, at);
            }
            LinkKind::Coil => {
                check(&link.id, link.from, from_at);
                check(&link.id, link.to, to_at);
            }
        }
    }
    out
}

/// "The bushing “left” acts on “block” at (0.9, 0) m, 0.4 m off its outline: …", or `None`.
pub fn detached_note(file: &ModelFile, model: &Model) -> Option<String> {
    let found = detached_mounts(file, model);
    let first = found.first()?;
    let gap = (first.point[0] - first.nearest[0]).hypot(first.point[1] - first.nearest[1]);
    let more = match found.len() {
        1 => String::new(),
        n => format!(
            " ({} more such point{})",
            n - 1,
            if n == 2 { "" } else { "s" }
        ),
    };
    Some(format!(
        "“{}” acts on “{}” at ({}, {}) m, {} m off its outline{more}: the body is held through an invisible rigid arm there. Drag the point onto the body if that is not what you mean (dashed on the view).",
        first.link,
        first.body_id,
        sig(first.point[0], 4),
        sig(first.point[1], 4),
        sig(gap, 3),
    ))
}

/// A word on a description's frequencies that the table shows differently: "6.00 Hz" written
/// where the model's mode 2 is at 5.997 Hz (a rounded figure, or one of the model as first
/// written). Only numbers within 3 % of a natural frequency are taken for one; `None` when
/// every such figure agrees with the table to its four digits.
pub fn description_note(description: &str, natural_hz: &[f64]) -> Option<String> {
    let mut notes = Vec::new();
    let text: Vec<char> = description.chars().collect();
    let mut i = 0;
    while i < text.len() {
        if !text[i].is_ascii_digit()
            || (i > 0 && (text[i - 1].is_ascii_digit() || text[i - 1] == '.'))
        {
            i += 1;
            continue;
        }
        let start = i;
        while i < text.len() && (text[i].is_ascii_digit() || text[i] == '.') {
            i += 1;
        }
        let written: String = text[start..i].iter().collect();
        let rest: String = text[i..].iter().take(4).collect();
        if !rest.trim_start().starts_with("Hz") {
            continue;
        }
        let Ok(x) = written.trim_end_matches('.').parse::<f64>() else {
            continue;
        };
        let nearest = natural_hz
            .iter()
            .enumerate()
            .filter(|(_, f)| f.is_finite() && **f > 0.0)
            .min_by(|a, b| (a.1 - x).abs().total_cmp(&(b.1 - x).abs()));
        if let Some((k, &f)) = nearest {
            let close = (x - f).abs() <= 0.03 * f;
            if close && sig(x, 4) != sig(f, 4) {
                notes.push(format!(
                    "“{written} Hz” is mode {}'s {} Hz",
                    k + 1,
                    sig(f, 4)
                ));
            }
        }
    }
    (!notes.is_empty()).then(|| {
        format!(
            "The description's figures are rounded (or of the model as first written): {}, as the table shows.",
            notes.join("; ")
        )
    })
}

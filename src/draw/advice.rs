//! Sentences that tell a student what to change: what an incomplete model still needs (a
//! model with no body yet, or bodies nothing holds, is a normal state of the editor, and the
//! results panel says what to add instead of showing an error), and which spring moves which
//! frequency, worded from the energy per mode and the sizing estimates
//! ([`crate::solver::energy`]). Modes are numbered from 1.

use super::format::sig;
use crate::model::{Axis, Model};
use crate::solver::{Analysis, Energy, Uncoupled};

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
    let mode = energy.modes.get(i)?;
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

/// A sentence on what the model needs before it vibrates, or `None` when it is held.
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
    let list: Vec<String> = free
        .iter()
        .map(|(id, axes)| format!("“{id}” ({})", axes.join(", ")))
        .collect();
    let (first, _) = &free[0];
    Some(format!(
        "Nothing holds {} yet: {} free to move without deforming a spring, so those modes are at 0 Hz. Add a spring to ground (or a bushing under it) to hold “{first}”.",
        list.join(" and "),
        if free.len() == 1 { "it is" } else { "they are" },
    ))
}

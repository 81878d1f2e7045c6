//! What the page's glass-box views show beside the method's tables ([`super::method`]): the
//! window of a table too large to show whole, one spring's part of K over its own DOFs, the
//! sentence that breaks an entry of K into the springs that make it up, what Ĉ's off-diagonal
//! terms mean, the modes' amplitudes and damping as tables, and the paper's sizing estimates
//! beside the coupled frequencies. Pure, so that it is tested natively and in Node.

use std::ops::Range;

use nalgebra::DMatrix;

use super::format::{eng, sig};
use super::method::{EntrySource, LinkStep, MethodSteps, ModalAmplitude, Scale, Table};
use crate::model::{Axis, Model};
use crate::solver::{Energy, ModeEnergy, Modes, SpringEnergy, Uncoupled};
use crate::sort::ascending;

/// The most rows (and columns) a matrix table shows at once: a 30-body chain has 90 DOFs,
/// and a table of 8100 cells is neither readable nor quick to lay out.
pub const TABLE_LIMIT: usize = 12;

/// The `limit` indices of `0..len` a table shows from `start` (moved back so the window is
/// full); all of them when they fit.
pub fn window(len: usize, start: usize, limit: usize) -> Range<usize> {
    if len <= limit {
        return 0..len;
    }
    let s = start.min(len - limit);
    s..s + limit
}

/// The window start that shows `focus` (ascending indices, e.g. a spring's DOFs): the current
/// one if it shows them all already, else from the first of them, a little before it.
pub fn start_for(focus: &[usize], current: usize, len: usize, limit: usize) -> usize {
    let shown = window(len, current, limit);
    match (focus.first(), focus.last()) {
        (Some(&a), Some(&b)) if !(shown.contains(&a) && shown.contains(&b)) => {
            window(len, a.saturating_sub(1), limit).start
        }
        _ => shown.start,
    }
}

/// Spring s's step over its own DOFs only: its rows of A (3 × its DOFs; every other column of
/// A is zero), its block of G, and its part `B_sᵀ G_s B_s` of K (its DOFs × its DOFs).
pub fn spring_block(steps: &MethodSteps, s: usize) -> (Table, Table, Table) {
    let step: &LinkStep = &steps.springs[s];
    let names: Vec<String> = step.dofs.iter().map(|&k| steps.dofs[k].clone()).collect();
    let a = DMatrix::from_fn(3, step.dofs.len(), |r, c| step.a.values[(r, step.dofs[c])]);
    let mut part = DMatrix::zeros(step.dofs.len(), step.dofs.len());
    for &(i, j, v) in &step.part {
        let (Some(r), Some(c)) = (
            step.dofs.iter().position(|&k| k == i),
            step.dofs.iter().position(|&k| k == j),
        ) else {
            continue;
        };
        part[(r, c)] = v;
    }
    (
        Table::new(
            format!("rows of A for “{}”", step.id),
            step.a.row_names.clone(),
            names.clone(),
            a,
            Scale::Rows,
        ),
        Table {
            title: format!("block of G for “{}”", step.id),
            ..step.g.clone()
        },
        Table::new(
            format!("Aₛᵀ Gₛ Aₛ for “{}”", step.id),
            names.clone(),
            names,
            part,
            Scale::Symmetric,
        ),
    )
}

/// The unit of an entry of K between DOFs of these axes.
pub fn stiffness_unit(a: Axis, b: Axis) -> &'static str {
    match (a == Axis::Rz, b == Axis::Rz) {
        (false, false) => "N/m",
        (true, true) => "N·m/rad",
        _ => "N/rad",
    }
}

/// "K(block.y, block.y) = 24.6e3 N/m = “left” 12.3e3 (50 %) + “right” 12.3e3 (50 %)": the
/// springs that make up entry (i, j) of K, their values summing to it. Springs that add only
/// rounding are named apart; where the springs cancel the shares are left out.
pub fn entry_breakdown(
    steps: &MethodSteps,
    ids: &[String],
    unit: &str,
    i: usize,
    j: usize,
) -> String {
    let total = steps.stiffness.values[(i, j)];
    let head = format!(
        "K({}, {}) = {} {unit}",
        steps.dofs[i],
        steps.dofs[j],
        eng(total, 4)
    );
    let sources = steps.entry_sources(i, j);
    let (main, rounding): (Vec<&EntrySource>, Vec<&EntrySource>) =
        sources.iter().partition(|e| e.significant);
    if main.is_empty() {
        return if rounding.is_empty() {
            format!("{head}: no spring joins these DOFs, so the entry is zero.")
        } else {
            format!("{head}: only rounding, from a spring at right angles to these motions.")
        };
    }
    let parts: Vec<String> = main
        .iter()
        .map(|e| {
            let share = e
                .fraction
                .map(|f| format!(" ({} %)", sig(f * 100.0, 3)))
                .unwrap_or_default();
            format!("“{}” {}{share}", ids[e.spring], eng(e.value, 4))
        })
        .collect();
    let mut text = format!("{head} = {}", parts.join(" + "));
    if main.iter().any(|e| e.fraction.is_none()) {
        text += ": the springs cancel here";
    }
    if !rounding.is_empty() {
        let names: Vec<String> = rounding
            .iter()
            .map(|e| format!("“{}”", ids[e.spring]))
            .collect();
        text += &format!(", plus rounding from {}", names.join(", "));
    }
    text + "."
}

/// What Ĉ's off-diagonal terms mean for this model, one sentence each: none with Rayleigh
/// damping; with dashpots, the pairs of modes they couple (numbered from 1), strongest first.
pub fn coupling_notes(steps: &MethodSteps) -> Vec<String> {
    if steps.dashpots.is_empty() {
        return vec![
            "Ĉ is diagonal (Rayleigh damping, C = αM + βK): the modes are independent, each a one-DOF oscillator with ζ_i = Ĉ_ii/(2ω_i).".to_owned(),
        ];
    }
    let mut notes = vec![
        "The dashpots make C non-proportional: Ĉ has off-diagonal terms, so the modes couple — a mode moving makes the dashpots push on the others — and the decoupled formula with ζ_i from Ĉ's diagonal is only an estimate; the solver solves the coupled equations.".to_owned(),
    ];
    for c in steps.couplings.iter().take(4) {
        let how = match c.index {
            Some(x) => format!(
                "at the resonance of one, the other moves by about {} % of it",
                sig(x * 100.0, 2)
            ),
            None => "they share a frequency, so the coupling is unbounded".to_owned(),
        };
        notes.push(format!(
            "Modes {} and {}: Ĉ({}, {}) = {} 1/s; {how}{}",
            c.i + 1,
            c.j + 1,
            c.i + 1,
            c.j + 1,
            eng(c.value, 3),
            if c.significant {
                "."
            } else {
                " — weak, the decoupled formula is close."
            }
        ));
    }
    if steps.couplings.is_empty() {
        notes.push("Here the dashpots happen not to couple any modes.".to_owned());
    }
    notes
}

/// The mode table of step 5: each mode's frequency, `Ĉ_ii`, the paper's `ζ_i = Ĉ_ii/(2ω_i)`
/// and, where the solver has it, the exact ζ (with dashpots, from the damped poles). Values
/// that do not exist (a rigid-body mode's ζ, an exact ζ not yet computed) are NaN, shown "—".
pub fn damping_table(steps: &MethodSteps, exact: Option<&[Option<f64>]>) -> Table {
    let n = steps.modes.len();
    let values = DMatrix::from_fn(n, 4, |i, c| {
        let m = &steps.modes[i];
        match c {
            0 => m.frequency_hz,
            1 => steps.modal_damping.values[(i, i)],
            2 => m.zeta_diagonal.unwrap_or(f64::NAN),
            _ => match (m.rigid, exact) {
                (false, Some(z)) => z.get(i).copied().flatten().unwrap_or(f64::NAN),
                _ => f64::NAN,
            },
        }
    });
    Table::new(
        "damping of each mode",
        mode_rows(n),
        ["f (Hz)", "Ĉ_ii (1/s)", "ζ_i = Ĉ_ii/2ω_i", "ζ (solver)"]
            .map(str::to_owned)
            .to_vec(),
        values,
        Scale::Columns,
    )
}

/// Step 6 as a table: for each mode at the cursor's frequency, `w_i = ω/ω_i`, the
/// magnification, the phase lag θ_i (°), and the sizes of the modal force `p_i`, of the
/// decoupled coordinate `q_i` and of the solver's exact `(ΦᵀMX)_i`. NaN ("—") where a value
/// does not exist (a rigid-body mode's ratio) or is unbounded.
pub fn amplitude_table(list: &[ModalAmplitude], modes: &Modes) -> Table {
    let values = DMatrix::from_fn(list.len(), 7, |i, c| {
        let a = &list[i];
        let none = f64::NAN;
        match c {
            0 => modes.frequency_hz(i),
            1 => a.ratio.unwrap_or(none),
            2 => a.magnification.unwrap_or(none),
            3 => a.phase_lag_deg.unwrap_or(none),
            4 => a.force.norm(),
            5 => a.coordinate.map_or(none, |q| q.norm()),
            _ => a.exact.map_or(none, |q| q.norm()),
        }
    });
    Table::new(
        "each mode at the cursor",
        mode_rows(list.len()),
        [
            "f_i (Hz)",
            "w_i = f/f_i",
            "1/|1−w²+2iζw|",
            "θ_i (°)",
            "|p_i|",
            "|q_i|",
            "|(ΦᵀMX)_i|",
        ]
        .map(str::to_owned)
        .to_vec(),
        values,
        Scale::Columns,
    )
}

fn mode_rows(n: usize) -> Vec<String> {
    (1..=n).map(|i| format!("mode {i}")).collect()
}

/// One line of the sizing spreadsheet beside the coupled frequencies.
#[derive(Clone, Debug, PartialEq)]
pub struct Beside {
    /// Index into the estimates (a DOF).
    pub estimate: usize,
    /// The natural frequency of the same rank (Hz): the k-th lowest estimate beside mode k.
    pub natural_hz: f64,
    /// Mode number (1-based) of that frequency.
    pub mode: usize,
}

/// The uncoupled estimates in ascending order, each beside the natural frequency of the same
/// rank: as many estimates as modes (one per DOF), and coupling spreads the natural
/// frequencies apart around them.
pub fn estimates_beside(estimates: &[Uncoupled], modes: &Modes) -> Vec<Beside> {
    let keys: Vec<f64> = estimates.iter().map(|u| u.frequency_hz).collect();
    ascending(&keys)
        .into_iter()
        .zip(0..modes.len())
        .map(|(estimate, i)| Beside {
            estimate,
            natural_hz: modes.frequency_hz(i),
            mode: i + 1,
        })
        .collect()
}

/// A share in percent; below 1e-12 it is rounding (the `cos 90°` of a vertical coil), not
/// energy, and shown as zero.
fn percent(share: f64) -> f64 {
    if share.abs() < 1e-12 {
        0.0
    } else {
        share * 100.0
    }
}

/// Mode i's strain energy per spring (rows: the springs' ids): its share (%) and, to first
/// order, how much a 10 % stiffer spring raises the frequency (%: half the share of 10 %).
/// `None` for a rigid-body mode, which deforms no spring.
pub fn strain_table(energy: &Energy, ids: &[String], i: usize) -> Option<Table> {
    let springs = energy.modes.get(i)?.springs.as_ref()?;
    let values = DMatrix::from_fn(springs.len(), 2, |s, c| {
        percent(springs[s].share) * if c == 0 { 1.0 } else { 0.05 }
    });
    Some(Table::new(
        "strain energy per spring",
        ids.to_vec(),
        vec![
            "share (%)".to_owned(),
            "f if 10 % stiffer (≈ +%)".to_owned(),
        ],
        values,
        Scale::Columns,
    ))
}

/// Mode i's kinetic energy per body (rows: the bodies' ids) along global x, y and in rotation
/// (%); they sum to 100 over the table.
pub fn kinetic_table(energy: &Energy, ids: &[String], i: usize) -> Option<Table> {
    let bodies = &energy.modes.get(i)?.bodies;
    let values = DMatrix::from_fn(bodies.len(), 3, |j, c| percent(bodies[j][c]));
    Some(Table::new(
        "kinetic energy per body (global axes)",
        ids.to_vec(),
        ["x (%)", "y (%)", "rotation (%)"]
            .map(str::to_owned)
            .to_vec(),
        values,
        Scale::Columns,
    ))
}

/// The sizing spreadsheet as a table: the estimates ascending (rows: the DOF, with the one it
/// is most coupled to), each beside the natural frequency of the same rank, and the coupling.
pub fn sizing_table(estimates: &[Uncoupled], modes: &Modes) -> Table {
    let beside = estimates_beside(estimates, modes);
    let rows = beside
        .iter()
        .map(|b| {
            let u = &estimates[b.estimate];
            match u.coupling {
                Some((o, _)) => format!("{} (↔ {})", u.name, estimates[o].name),
                None => u.name.clone(),
            }
        })
        .collect();
    let values = DMatrix::from_fn(beside.len(), 3, |k, c| {
        let u = &estimates[beside[k].estimate];
        match c {
            0 => u.frequency_hz,
            1 => beside[k].natural_hz,
            _ => u.coupling.map_or(0.0, |(_, c)| c),
        }
    });
    Table::new(
        "uncoupled estimates, ascending, beside the natural frequencies",
        rows,
        ["√(K_jj/M_jj)/2π (Hz)", "natural f (Hz)", "coupling"]
            .map(str::to_owned)
            .to_vec(),
        values,
        Scale::Columns,
    )
}

/// The spring holding the largest share of mode i's strain energy, for the frequency table:
/// `"left 62 %"`, or `"left, right 50 % each"` when springs share it equally (a symmetric
/// machine's mounts, to rounding), with a no-break space before `%`; `None` for a rigid-body
/// mode.
pub fn dominant(model: &Model, energy: &Energy, i: usize) -> Option<String> {
    dominant_of(model, energy.modes.get(i)?.springs.as_ref()?)
}

/// [`dominant`] from one mode's springs' parts (see [`crate::solver::mode_springs`]).
pub fn dominant_of(model: &Model, shares: &[SpringEnergy]) -> Option<String> {
    let top = shares.iter().map(|e| e.share).fold(0.0, f64::max);
    let tied: Vec<&str> = shares
        .iter()
        .zip(&model.springs)
        .filter(|(e, _)| top - e.share <= 1e-9 * top)
        .map(|(_, l)| l.id.as_str())
        .collect();
    let each = if tied.len() > 1 { " each" } else { "" };
    // A no-break space before "%": a narrow column wraps before "each", never before "%".
    Some(format!(
        "{} {}\u{a0}%{each}",
        tied.join(", "),
        sig(top * 100.0, 2)
    ))
}

/// Each spring's share of mode i's strain energy, for the model view's line weights; `None`
/// for a rigid-body mode (no spring deforms) or a mode that does not exist.
pub fn spring_weights(mode: &ModeEnergy) -> Option<Vec<f64>> {
    let springs = mode.springs.as_ref()?;
    Some(springs.iter().map(|e| e.share).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog;
    use crate::draw::format::Emphasis;
    use crate::solver::{Analysis, uncoupled};

    /// One body that nothing holds: three rigid-body modes, no spring.
    fn free_body() -> crate::model::Model {
        crate::model::Model::from_json(
            r#"{"format": "damperlab-model", "version": 1,
            "bodies": [{"id": "a", "mass": 1, "inertia": 0.1, "position": [0, 0]}]}"#,
        )
        .unwrap()
        .1
    }

    fn steps(slug: &str) -> (crate::model::Model, Analysis, MethodSteps) {
        let (_, model) = catalog::load(slug).unwrap();
        let a = Analysis::new(&model).unwrap();
        let s = MethodSteps::new(&model, &a.assembly, &a.modes);
        (model, a, s)
    }

    /// The page's index sort is a stable ascending sort.
    #[test]
    fn ascending_is_a_stable_sort() {
        assert_eq!(ascending(&[]), Vec::<usize>::new());
        assert_eq!(ascending(&[3.0, 1.0, 2.0]), vec![1, 2, 0]);
        assert_eq!(ascending(&[1.0, 0.5, 1.0, 0.5, 1.0]), vec![1, 3, 0, 2, 4]);
        assert_eq!(
            ascending(&[f64::INFINITY, -0.0, 0.0, -1e300]),
            vec![3, 1, 2, 0]
        );
        let keys: Vec<f64> = (0..200).map(|k| ((k * 37) % 23) as f64).collect();
        let order = ascending(&keys);
        let mut expected: Vec<usize> = (0..200).collect();
        expected.sort_by(|&a, &b| keys[a].total_cmp(&keys[b]));
        assert_eq!(order, expected);
    }

    #[test]
    fn windows_stay_inside_and_show_the_focus() {
        assert_eq!(window(5, 3, 12), 0..5);
        assert_eq!(window(90, 0, 12), 0..12);
        assert_eq!(window(90, 85, 12), 78..90);
        // A spring joining DOFs 40..46 moves the window to it; one already shown keeps it.
        assert_eq!(start_for(&[40, 45], 0, 90, 12), 39);
        assert_eq!(start_for(&[3, 5], 0, 90, 12), 0);
        assert_eq!(start_for(&[87, 89], 0, 90, 12), 78);
        assert_eq!(start_for(&[], 7, 90, 12), 7);
    }

    /// A spring's block over its own DOFs holds every nonzero of its rows of A, and its part
    /// of K sums with the other springs' to K.
    #[test]
    fn spring_blocks_add_up_to_k() {
        for slug in ["paper-block-damper", "car-bounce-pitch", "five-body-chain"] {
            let (model, _, s) = steps(slug);
            let n = s.dofs.len();
            let mut sum = DMatrix::zeros(n, n);
            for k in 0..model.springs.len() {
                let (a, _, part) = spring_block(&s, k);
                let dofs = &s.springs[k].dofs;
                let full = &s.springs[k].a.values;
                let inside: f64 = a.values.iter().map(|v| v.abs()).sum();
                assert_eq!(inside, full.iter().map(|v| v.abs()).sum::<f64>(), "{slug}");
                for (r, &i) in dofs.iter().enumerate() {
                    for (c, &j) in dofs.iter().enumerate() {
                        sum[(i, j)] += part.values[(r, c)];
                    }
                }
            }
            let k = &s.stiffness.values;
            assert!((&sum - k).amax() <= 1e-12 * k.amax(), "{slug}");
        }
    }

    /// The sentence for a diagonal entry of the symmetric block names both springs with
    /// shares that sum to 100 %; an entry no spring touches says so.
    #[test]
    fn an_entry_is_broken_into_its_springs() {
        let (model, _, s) = steps("paper-block");
        let ids: Vec<String> = model.springs.iter().map(|l| l.id.clone()).collect();
        let y = s.dofs.iter().position(|d| d == "block.y").unwrap();
        let text = entry_breakdown(&s, &ids, "N/m", y, y);
        let shares: f64 = text
            .split('(')
            .filter(|t| t.contains(" %)"))
            .filter_map(|t| t.split(" %)").next())
            .map(|t| t.parse::<f64>().unwrap())
            .sum();
        assert!((shares - 100.0).abs() < 0.2, "{text}");
        for id in &ids {
            assert!(text.contains(&format!("“{id}”")), "{text}");
        }
        // Two DOFs of a chain's end bodies share no spring.
        let (model, _, s) = steps("five-body-chain");
        let ids: Vec<String> = model.springs.iter().map(|l| l.id.clone()).collect();
        let n = s.dofs.len();
        assert_eq!(s.stiffness.emphasis(0, n - 1), Emphasis::Zero);
        assert!(entry_breakdown(&s, &ids, "N/m", 0, n - 1).contains("no spring joins"));
    }

    #[test]
    fn coupling_notes_follow_the_damping() {
        let (_, _, s) = steps("paper-block-damper");
        assert!(coupling_notes(&s)[0].contains("diagonal"));
        let (_, _, s) = steps("den-hartog-absorber");
        let notes = coupling_notes(&s);
        assert!(notes[0].contains("off-diagonal"), "{notes:?}");
        assert!(
            notes.iter().any(|n| n.starts_with("Modes 1 and 2")),
            "{notes:?}"
        );
    }

    /// The tables of step 5 and 6 give the paper's numbers: ζ_i = Ĉ_ii/(2ω_i) and the
    /// magnification of a Rayleigh-damped mode at the cursor.
    #[test]
    fn mode_tables_hold_the_formulas() {
        let (model, a, s) = steps("paper-block-damper");
        let exact: Vec<Option<f64>> = a.modes.damping.iter().map(|d| d.ratio).collect();
        let t = damping_table(&s, Some(&exact));
        for i in 0..a.modes.len() {
            let w = a.modes.omega[i];
            assert!((t.values[(i, 2)] - t.values[(i, 1)] / (2.0 * w)).abs() <= 1e-15);
            // Rayleigh damping: the paper's ζ is the solver's.
            assert!((t.values[(i, 2)] - t.values[(i, 3)]).abs() <= 1e-12 * t.values[(i, 3)]);
        }
        let f = 0.8 * a.modes.frequency_hz(0);
        let list = super::super::method::modal_amplitudes(&model, &a.assembly, &a.modes, f);
        let t = amplitude_table(&list, &a.modes);
        let w = t.values[(0, 1)];
        let zeta = a.modes.damping[0].ratio.unwrap();
        let expected = 1.0 / ((1.0 - w * w).powi(2) + (2.0 * zeta * w).powi(2)).sqrt();
        assert!((w - 0.8).abs() < 1e-12);
        assert!((t.values[(0, 2)] - expected).abs() <= 1e-12 * expected);
        assert!(t.cell(0, 1).text == "800e-3");
    }

    /// Rao's car: two estimates beside two modes, the lower estimate above the lower mode and
    /// the higher below the higher (coupling spreads them).
    #[test]
    fn estimates_sit_inside_the_coupled_range() {
        let (_, a, _) = steps("car-bounce-pitch");
        let estimates = uncoupled(&a.assembly);
        let beside = estimates_beside(&estimates, &a.modes);
        assert_eq!(beside.len(), a.modes.len());
        let first = &beside[0];
        let last = beside.last().unwrap();
        assert!(estimates[first.estimate].frequency_hz >= first.natural_hz);
        assert!(estimates[last.estimate].frequency_hz <= last.natural_hz);
        assert_eq!((first.mode, last.mode), (1, a.modes.len()));
    }

    /// The energy tables hold the shares in percent (summing to 100) and the first-order rise
    /// of the frequency; a rigid-body mode has no strain table.
    #[test]
    fn energy_tables_are_the_shares_in_percent() {
        let (model, a, _) = steps("paper-block-damper");
        let energy = Energy::new(&model, &a.assembly, &a.modes);
        let springs: Vec<String> = model.springs.iter().map(|l| l.id.clone()).collect();
        let bodies: Vec<String> = model.bodies.iter().map(|b| b.id.clone()).collect();
        for i in 0..a.modes.len() {
            let t = strain_table(&energy, &springs, i).unwrap();
            assert!((t.values.column(0).sum() - 100.0).abs() < 1e-9);
            for s in 0..springs.len() {
                let share = energy.modes[i].springs.as_ref().unwrap()[s].share;
                assert!((t.values[(s, 0)] - 100.0 * share).abs() < 1e-9);
                // 10 % stiffer: f · share / 2 · 0.1, as a percentage of f.
                assert!((t.values[(s, 1)] - 5.0 * share).abs() < 1e-9);
            }
            let k = kinetic_table(&energy, &bodies, i).unwrap();
            assert!((k.values.sum() - 100.0).abs() < 1e-9);
        }
        let (model, a, _) = steps("sdof");
        let free = free_body();
        let fa = Analysis::new(&free).unwrap();
        let fe = Energy::new(&free, &fa.assembly, &fa.modes);
        assert_eq!(strain_table(&fe, &[], 0), None);
        assert!(kinetic_table(&fe, &["a".to_owned()], 0).is_some());
        let t = sizing_table(&uncoupled(&a.assembly), &a.modes);
        assert_eq!(t.values.nrows(), a.modes.len());
        assert!(model.bodies.len() == 1);
    }

    /// The frequency table names the dominant spring, and both of a symmetric pair.
    #[test]
    fn the_dominant_spring_is_named_with_its_ties() {
        let (model, a, _) = steps("paper-block");
        let e = Energy::new(&model, &a.assembly, &a.modes);
        assert_eq!(
            dominant(&model, &e, 0).unwrap(),
            "left, right 50\u{a0}% each"
        );
        let (model, a, _) = steps("two-dof-absorber");
        let e = Energy::new(&model, &a.assembly, &a.modes);
        let text = dominant(&model, &e, 0).unwrap();
        let s = e.modes[0].dominant_spring().unwrap();
        assert!(
            text.starts_with(&format!("{} ", model.springs[s].id)),
            "{text}"
        );
        assert!(!text.contains("each"));
    }

    #[test]
    fn spring_weights_are_the_shares() {
        let (model, a, _) = steps("two-dof-absorber");
        let energy = Energy::new(&model, &a.assembly, &a.modes);
        let w = spring_weights(&energy.modes[0]).unwrap();
        assert_eq!(w.len(), model.springs.len());
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        let free = free_body();
        let a = Analysis::new(&free).unwrap();
        let energy = Energy::new(&free, &a.assembly, &a.modes);
        assert!(a.modes.rigid[0]);
        assert_eq!(spring_weights(&energy.modes[0]), None);
    }
}

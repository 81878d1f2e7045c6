//! The damper designer's plan, derived from its settings and the current analysis: where the
//! damper acts, what it cures, the design the solver sizes (physics.md § 8), the model with the
//! damper added (mistuned as the slider says), and every number the panel shows with the
//! reason for it, one line each, plus the warnings a student needs (a point that barely moves,
//! modes so close that the target is ambiguous); and what the damper does to one output,
//! before and after, as [`crate::solver::effect`] computes it for the page and the CLI alike.

use super::format::{sig, with_unit};
use crate::doc::{DesignTarget, Designer};
use crate::model::{Axis, Model, ModelFile, Probe, Shape};
use crate::solver::{
    Analysis, Band, Comparison, DamperDesign, DamperRequest, Edge, Effect, Target, Tuning,
    add_damper, design_damper, mistune,
};

/// One line of the designer's read-out: what, its value, and why it is so.
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    pub what: String,
    pub value: String,
    pub why: String,
}

/// A designed damper and what the panel says about it.
#[derive(Clone, Debug)]
pub struct Plan {
    pub request: DamperRequest,
    pub design: DamperDesign,
    /// The model with the damper added, its spring mistuned as the slider says ([`mistune`]).
    pub file: ModelFile,
    pub lines: Vec<Line>,
    pub warnings: Vec<String>,
}

/// Frequencies within this fraction of the target make it ambiguous (not merely repeated).
const CLOSE: f64 = 0.1;
/// An effective modal mass this many times the machine's means the point barely moves.
const BARELY: f64 = 5.0;

/// The point of body `j`'s outline in direction `direction_deg` from its centre (its centre
/// when it has no outline): where a damper acting that way is naturally mounted.
pub fn outline_point(file: &ModelFile, j: usize, direction_deg: f64) -> Option<[f64; 2]> {
    let b = file.bodies.get(j)?;
    let c = b.position;
    let (s, co) = direction_deg.to_radians().sin_cos();
    let reach = match b.shape {
        Some(Shape::Rect([w, h])) => {
            let tx = if co.abs() > 1e-12 {
                0.5 * w / co.abs()
            } else {
                f64::INFINITY
            };
            let ty = if s.abs() > 1e-12 {
                0.5 * h / s.abs()
            } else {
                f64::INFINITY
            };
            tx.min(ty)
        }
        Some(Shape::Circle(r)) => r,
        None => 0.0,
    };
    let tidy = crate::doc::edit::tidy;
    Some([tidy(c[0] + reach * co), tidy(c[1] + reach * s)])
}

/// The settings with what is left open filled in: the heaviest body as host, the point of its
/// outline in the damper's direction, and as target the mode that moves that point most.
pub fn resolved(
    designer: &Designer,
    file: &ModelFile,
    model: &Model,
    analysis: &Analysis,
) -> Designer {
    let mut d = designer.clone();
    let host = d
        .host
        .as_deref()
        .and_then(|id| model.body_index(id))
        .or_else(|| {
            (0..model.bodies.len())
                .max_by(|&a, &b| model.bodies[a].mass.total_cmp(&model.bodies[b].mass))
        });
    let Some(j) = host else { return d };
    d.host = Some(model.bodies[j].id.clone());
    if d.at.is_none() {
        d.at = outline_point(file, j, d.direction_deg);
    }
    if let (DesignTarget::Mode(n), Some(at)) = (d.target, d.at)
        && (n == 0 || n > analysis.modes.len() || analysis.modes.rigid[n - 1])
    {
        d.target =
            DesignTarget::Mode(best_mode(model, analysis, j, at, d.direction_deg).unwrap_or(1));
    }
    d
}

/// The elastic mode in the sweep's range that moves point `at` of body `j` most along the
/// direction (numbered from 1).
pub fn best_mode(
    model: &Model,
    analysis: &Analysis,
    j: usize,
    at: [f64; 2],
    direction_deg: f64,
) -> Option<usize> {
    let modes = &analysis.modes;
    let (s, c) = crate::model::sin_cos(direction_deg.to_radians());
    let map = analysis.assembly.dofs.point_map(&model.bodies, j, at);
    let sweep = model.sweep;
    (0..modes.len())
        .filter(|&i| !modes.rigid[i])
        .filter(|&i| {
            let f = modes.frequency_hz(i);
            f >= sweep.f_min_hz && f <= sweep.f_max_hz
        })
        .map(|i| {
            let phi = modes.shape(i);
            let p: f64 = map
                .iter()
                .map(|&(k, t)| (c * t[0] + s * t[1]) * phi[k])
                .sum();
            (i, p.abs())
        })
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i + 1)
}

/// Reads a motor speed typed in Hz or rpm ("6", "6 Hz", "360 rpm", "360rpm") as Hz.
pub fn parse_speed(text: &str) -> Result<f64, String> {
    let t = text.trim().to_ascii_lowercase();
    let (number, per_minute) = if let Some(n) = t.strip_suffix("rpm") {
        (n.trim(), true)
    } else if let Some(n) = t.strip_suffix("hz") {
        (n.trim(), false)
    } else {
        (t.as_str(), false)
    };
    let v = crate::doc::fields::parse_number(number)?;
    if v <= 0.0 {
        return Err(format!(
            "a frequency or speed must be more than 0, got {}",
            number.trim()
        ));
    }
    Ok(if per_minute { v / 60.0 } else { v })
}

/// "6.00 Hz (360 rpm)".
pub fn hz_rpm(f: f64) -> String {
    format!("{} Hz ({} rpm)", sig(f, 4), sig(60.0 * f, 4))
}

/// Sizes the damper the settings describe (with `cursor_hz` the chart's excitation frequency),
/// or says why it cannot be.
pub fn plan(
    designer: &Designer,
    file: &ModelFile,
    model: &Model,
    analysis: &Analysis,
    cursor_hz: f64,
) -> Result<Plan, String> {
    let d = resolved(designer, file, model, analysis);
    let j = d
        .host
        .as_deref()
        .and_then(|id| model.body_index(id))
        .ok_or("the model has no body to mount a damper on")?;
    let at = d.at.ok_or("choose the point where the damper goes")?;
    let target = match d.target {
        DesignTarget::Mode(n) => Target::Mode(n),
        DesignTarget::Cursor => Target::FrequencyHz(cursor_hz),
        DesignTarget::Speed(f) => Target::FrequencyHz(f),
    };
    let request = DamperRequest {
        body: j,
        at,
        direction_deg: d.direction_deg,
        target,
        mass_ratio: d.mass_ratio,
    };
    let tuning = if d.den_hartog {
        Tuning::DenHartog
    } else {
        Tuning::Paper
    };
    let design = design_damper(model, &analysis.assembly, &analysis.modes, &request, tuning)
        .map_err(|e| e.to_string())?;
    let spring_factor = d.spring_factor();
    let mistuned = mistune(&design, spring_factor).map_err(|e| e.to_string())?;
    let (damped, _) = add_damper(file, model, &request, &mistuned);

    let machine: f64 = model.bodies.iter().map(|b| b.mass).sum();
    let wanted_hz = match target {
        Target::FrequencyHz(f) => f,
        Target::Mode(_) => design.mode_frequency_hz,
    };
    let host = &model.bodies[j].id;
    let mode_words =
        crate::solver::modes::describe(&analysis.assembly, &analysis.modes, design.mode - 1);
    let mut lines = vec![Line {
        what: "cures".to_owned(),
        value: match d.target {
            DesignTarget::Mode(_) => format!(
                "mode {} at {}",
                design.mode,
                hz_rpm(design.mode_frequency_hz)
            ),
            _ => format!("the excitation at {}", hz_rpm(wanted_hz)),
        },
        why: match d.target {
            DesignTarget::Mode(_) => format!("its motion: {mode_words}"),
            _ => format!(
                "the mode nearest it, mode {} at {}, gives the modal mass",
                design.mode,
                hz_rpm(design.mode_frequency_hz)
            ),
        },
    }];
    lines.push(Line {
        what: "acts at".to_owned(),
        value: format!(
            "“{host}” at ({} m, {} m), along {}°",
            sig(at[0], 4),
            sig(at[1], 4),
            sig(d.direction_deg, 3)
        ),
        why: "the point and direction the damper's spring pulls along".to_owned(),
    });
    lines.push(Line {
        what: "participation nᵀTφ".to_owned(),
        value: format!("{} kg⁻½", sig(design.participation, 4)),
        why: if design.repeated_modes.len() > 1 {
            format!(
                "how far the point moves along n per unit of the modes {} together (a repeated frequency)",
                join(&design.repeated_modes)
            )
        } else {
            format!("how far the point moves along n in mode {}, mass-normalised", design.mode)
        },
    });
    lines.push(Line {
        what: "effective modal mass".to_owned(),
        value: with_unit(design.modal_mass, "kg"),
        why: "M_eff = 1/(nᵀTφ)²: the single mass the damper sees at that point".to_owned(),
    });
    lines.push(Line {
        what: "mass ratio μ".to_owned(),
        value: format!("{} %", sig(100.0 * design.mass_ratio, 3)),
        why: "the paper's rule of thumb is 4–5 %; more mass, a wider band".to_owned(),
    });
    lines.push(Line {
        what: "damper mass m_d".to_owned(),
        value: with_unit(design.mass, "kg"),
        why: format!(
            "μ M_eff; {} % of the whole machine's {}",
            sig(100.0 * design.mass / machine, 3),
            with_unit(machine, "kg")
        ),
    });
    lines.push(Line {
        what: "damper frequency f_d".to_owned(),
        value: hz_rpm(design.tuned_frequency_hz),
        why: if d.den_hartog {
            format!(
                "Den Hartog: f_d = f_{} / (1 + μ) = {} / {}",
                design.mode,
                sig(design.mode_frequency_hz, 4),
                sig(1.0 + design.mass_ratio, 4)
            )
        } else {
            "the paper's rule: the damper's own frequency is the one to cure".to_owned()
        },
    });
    lines.push(Line {
        what: "spring k_d".to_owned(),
        value: with_unit(mistuned.stiffness, "N/m"),
        why: if spring_factor != 1.0 {
            format!(
                "m_d (2π f_d)² = {} N/m, mistuned × {}: the damper now sits at {}",
                sig(design.stiffness, 4),
                sig(spring_factor, 3),
                hz_rpm(mistuned.tuned_frequency_hz)
            )
        } else {
            "m_d (2π f_d)²".to_owned()
        },
    });
    match design.zeta {
        Some(zeta) => {
            lines.push(Line {
                what: "damping ratio ζ_d".to_owned(),
                value: format!("{} %", sig(100.0 * zeta, 3)),
                why: "Den Hartog's optimum √(3μ / 8(1 + μ)³), against the mode's frequency"
                    .to_owned(),
            });
            let across = design.rayleigh.across_spring;
            lines.push(Line {
                what: "dashpot c_d".to_owned(),
                value: with_unit(design.damping, "N·s/m"),
                why: if across > 0.0 {
                    format!(
                        "Den Hartog's c_opt = 2 ζ_d m_d ω_{} = {} less the β k_d = {} the model's Rayleigh damping already puts across the spring",
                        design.mode,
                        with_unit(design.optimal_damping, "N·s/m"),
                        with_unit(across, "N·s/m")
                    )
                } else {
                    format!("2 ζ_d m_d ω_{}: the two peaks beside the target come out equal under a force of constant amplitude", design.mode)
                },
            });
        }
        None => lines.push(Line {
            what: "dashpot c_d".to_owned(),
            value: "none".to_owned(),
            why: "the paper's rule: an undamped damper stills the machine exactly at f_d"
                .to_owned(),
        }),
    }
    if model.alpha > 0.0 || model.beta > 0.0 {
        let r = mistuned.rayleigh;
        lines.push(Line {
            what: "Rayleigh damping on it".to_owned(),
            value: format!("ζ ≈ {} %", sig(100.0 * r.zeta, 3)),
            why: format!(
                "C = αM + βK acts on the damper too: β k_d = {} across its spring, α m_d = {} to ground (ζ = α/(2ω_d) + βω_d/2). {}",
                with_unit(r.across_spring, "N·s/m"),
                with_unit(r.to_ground, "N·s/m"),
                if d.den_hartog {
                    "The design counts β k_d in its dashpot, so the damping across the spring is Den Hartog's; α m_d it leaves as it is."
                } else {
                    "The paper's rule takes the damper as undamped: this damping keeps the response at f_d from falling to zero."
                }
            ),
        });
    }

    let mut warnings = Vec::new();
    if design.rayleigh_exceeds_optimum() {
        warnings.push(format!(
            "The model's Rayleigh β alone puts {} across the damper's spring, more than Den Hartog's optimum {}: no dashpot is added, and the damper is more damped than his design.",
            with_unit(design.rayleigh.across_spring, "N·s/m"),
            with_unit(design.optimal_damping, "N·s/m")
        ));
    }
    if design.modal_mass > BARELY * machine {
        warnings.push(format!(
            "The point barely moves in mode {}: its effective mass is {} times the machine's, so the damper needs {}. Choose a point or direction that moves more in this mode.",
            design.mode,
            sig(design.modal_mass / machine, 3),
            with_unit(design.mass, "kg")
        ));
    }
    if design.repeated_modes.len() > 1 {
        warnings.push(format!(
            "Modes {} share (nearly) one frequency: any mix of them is a mode, so the effective mass sums their participations.",
            join(&design.repeated_modes)
        ));
    }
    let modes = &analysis.modes;
    let fi = design.mode_frequency_hz;
    let close: Vec<usize> = (0..modes.len())
        .filter(|&k| !modes.rigid[k] && !design.repeated_modes.contains(&(k + 1)))
        .filter(|&k| (modes.frequency_hz(k) - fi).abs() <= CLOSE * fi)
        .map(|k| k + 1)
        .collect();
    if !close.is_empty() {
        warnings.push(format!(
            "Mode {} is within {} % of mode{} {}: a damper tuned here acts on {} too, and the target is ambiguous.",
            design.mode,
            sig(100.0 * CLOSE, 2),
            if close.len() == 1 { "" } else { "s" },
            join(&close),
            if close.len() == 1 { "it" } else { "them" }
        ));
    }
    let sweep = model.sweep;
    let in_range = |f: f64| f >= sweep.f_min_hz && f <= sweep.f_max_hz;
    if !in_range(wanted_hz) {
        // A speed typed as a bare number is read in Hz; a motor's speed is often meant in rpm.
        let per_minute =
            matches!(designer.target, DesignTarget::Speed(_)) && in_range(wanted_hz / 60.0);
        warnings.push(format!(
            "The target {} lies outside the chart's range ({} to {} Hz).{}",
            hz_rpm(wanted_hz),
            sig(sweep.f_min_hz, 4),
            sig(sweep.f_max_hz, 4),
            if per_minute {
                let number = sig(wanted_hz, 4);
                format!(" For {number} rpm, type “{number} rpm”.")
            } else {
                String::new()
            }
        ));
    }
    Ok(Plan {
        request,
        design,
        file: damped,
        lines,
        warnings,
    })
}

fn join(modes: &[usize]) -> String {
    let words: Vec<String> = modes.iter().map(|m| m.to_string()).collect();
    match words.as_slice() {
        [] => String::new(),
        [one] => one.clone(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}

/// The before-and-after figures for one output: the comparison at a frequency and the
/// effective band around the target, both by [`Effect`] (the numbers `design-damper` prints).
#[derive(Clone, Debug, PartialEq)]
pub struct Effects {
    pub output: String,
    /// The target the band is searched around (Hz).
    pub target_hz: f64,
    /// The output before and after where it is compared (the target, or the speed mistuned).
    pub at: Comparison,
    /// The band, `None` when the damper does not halve the response there; or why it is not
    /// known.
    pub band: Result<Option<Band>, String>,
}

/// Compares `probe` (of the `after` model) in `before` and `after`: at `compare_hz`, and the band
/// around `target_hz`, searched within the sweep widened to hold the target (as the CLI does).
pub fn effects(
    before: (&Model, &Analysis),
    after: (&Model, &Analysis),
    probe: &Probe,
    target_hz: f64,
    compare_hz: f64,
) -> Result<Effects, String> {
    let effect = Effect::new(before, after, probe).map_err(|e| e.to_string())?;
    let s = after.0.sweep;
    let range = (s.f_min_hz.min(target_hz), s.f_max_hz.max(target_hz));
    Ok(Effects {
        output: probe.label.clone(),
        target_hz,
        at: effect.at(compare_hz),
        band: effect
            .band_within(target_hz, range)
            .map_err(|e| e.to_string()),
    })
}

/// The chart output whose figures the designer reports when none is chosen: the first on the
/// host body along the global axis nearest the damper's direction, else the first on the host,
/// else the first.
pub fn default_output(probes: &[Probe], host: Option<usize>, direction_deg: f64) -> usize {
    let (s, c) = crate::model::sin_cos(direction_deg.to_radians());
    let axis = if c.abs() >= s.abs() { Axis::X } else { Axis::Y };
    let on_host = |p: &&Probe| Some(p.body) == host;
    probes
        .iter()
        .position(|p| on_host(&p) && p.axis == axis)
        .or_else(|| probes.iter().position(|p| on_host(&p)))
        .unwrap_or(0)
}

/// [`default_output`] for a damper that cures mode `mode` (numbered from 1) of `analysis`: of
/// the host's translations, the one that mode moves most (at 45° the axis nearest the
/// direction is a coin's toss, and the other axis's figure misleads: a vertical mode's damper
/// "worse" on the horizontal output); else as [`default_output`].
pub fn output_for_mode(
    probes: &[Probe],
    (model, analysis): (&Model, &Analysis),
    host: usize,
    mode: usize,
    direction_deg: f64,
) -> usize {
    let moved = |p: &Probe| -> Option<f64> {
        if p.body != host || p.axis == Axis::Rz || mode == 0 || mode > analysis.modes.len() {
            return None;
        }
        let shape = analysis.modes.shape(mode - 1);
        let row = analysis.assembly.dofs.probe_row(&model.bodies, p);
        Some(row.iter().map(|&(i, c)| c * shape[i]).sum::<f64>().abs())
    };
    let best = probes
        .iter()
        .enumerate()
        .filter_map(|(k, p)| moved(p).map(|m| (k, m)))
        .fold(None::<(usize, f64)>, |b, (k, m)| match b {
            Some((_, top)) if top >= m => b,
            _ => Some((k, m)),
        });
    match best {
        Some((k, m)) if m > 0.0 => k,
        _ => default_output(probes, Some(host), direction_deg),
    }
}

/// "98.7 % (37.8 dB)", or why there is no figure; `baseline`: the comparison is of the model
/// against a pinned baseline (which the model may differ from by other changes than a damper),
/// else of a damper's preview against the model.
pub fn reduction_text(c: &Comparison, baseline: bool) -> String {
    let (worse, unbounded, still) = if baseline {
        (
            ": worse than the baseline",
            "none: this model's response is unbounded here (an undamped resonance)",
            "none: the output does not move in the baseline",
        )
    } else {
        (
            ": worse with the damper",
            "none: the response with the damper is unbounded here (an undamped resonance)",
            "none: the output does not move without the damper",
        )
    };
    match (c.reduction(), c.reduction_db()) {
        (Some(r), Some(db)) => format!(
            "{} % ({} dB){}",
            sig(100.0 * r, 3),
            sig(db, 3),
            if r < 0.0 { worse } else { "" }
        ),
        (Some(r), None) => format!("{} %: the output stands still", sig(100.0 * r, 3)),
        (None, _) if c.after.is_none() => unbounded.to_owned(),
        (None, _) => still.to_owned(),
    }
}

/// Why there is no effective band: the response is nowhere halved around the target.
pub fn no_band_text(baseline: bool) -> &'static str {
    if baseline {
        "none: this model does not halve the baseline's response at the target"
    } else {
        "none: the damper does not halve the response at the target"
    }
}

/// "5.71 Hz (342.6 rpm) to 6.32 Hz (379.2 rpm), 0.61 Hz (36.6 rpm) wide".
pub fn band_text(b: &Band) -> String {
    let edge = |e: Edge, beyond: &str| match e {
        Edge::Crossing(f) => hz_rpm(f),
        Edge::RangeEnd(f) => format!("{beyond}{} (the range's end)", hz_rpm(f)),
    };
    format!(
        "{} to {}, {} wide",
        edge(b.low, "≤ "),
        edge(b.high, "≥ "),
        hz_rpm(b.width_hz())
    )
}

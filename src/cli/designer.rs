//! What `design-damper` adds about the designed damper's effect: the reduction of one output
//! at the target frequency and the effective band ([`crate::solver::effect`]), with the model
//! before and after the damper is added.

use serde_json::{Value, json};

use super::output::{Table, fmt_num};
use super::{Failure, parse_output};
use crate::model::{Axis, Model, ModelFile, Probe};
use crate::solver::{
    Analysis, Band, Comparison, DamperDesign, DamperRequest, Edge, Effect, Tuning, add_damper,
};

/// The damper's effect on one output.
pub(super) struct DesignEffect {
    pub output: String,
    pub at_target: Comparison,
    pub band: Option<Band>,
}

/// The output given by `--output`, or by default the host's motion at the mounting point
/// along the global axis nearest the damper's direction (the output `add_damper` adds).
fn output_probe(
    model: &Model,
    request: &DamperRequest,
    spec: Option<&str>,
) -> Result<Probe, Failure> {
    if let Some(spec) = spec {
        return parse_output(model, spec);
    }
    let psi = request.direction_deg.to_radians();
    let axis = if psi.cos().abs() >= psi.sin().abs() {
        Axis::X
    } else {
        Axis::Y
    };
    let body = &model.bodies[request.body];
    Ok(Probe {
        body: request.body,
        at: request.at,
        axis,
        label: format!(
            "{}@{},{}:{}",
            body.id,
            request.at[0],
            request.at[1],
            axis.name()
        ),
    })
}

/// The damped model's file, checked, and the effect of the damper on the output.
pub(super) fn effect(
    file: &ModelFile,
    model: &Model,
    before: &Analysis,
    request: &DamperRequest,
    design: &DamperDesign,
    output: Option<&str>,
) -> Result<(ModelFile, DesignEffect), Failure> {
    let probe = output_probe(model, request, output)?;
    let (damped_file, _) = add_damper(file, model, request, design);
    // The result must itself be a valid model; anything else is a bug worth reporting.
    let damped = Model::check(&damped_file).map_err(|e| Failure {
        code: super::EXIT_ANALYSIS,
        message: format!("the damped model is invalid: {e}"),
    })?;
    let mut after = Analysis::for_response(&damped)?;
    if let Err(e) = after.complete() {
        eprintln!(
            "damperlab: warning: {e}; the band's grid visits the undamped natural frequencies only"
        );
    }
    // The damper's body is appended: the host's bodies keep their numbers.
    let effect = Effect::new((model, before), (&damped, &after), &probe)?;
    let target = design.target_frequency_hz;
    let range = (
        damped.sweep.f_min_hz.min(target),
        damped.sweep.f_max_hz.max(target),
    );
    // The design stands even if the band's search gives up (a band over many decades).
    let band = effect.band_within(target, range).unwrap_or_else(|e| {
        eprintln!("damperlab: warning: the band is not reported: {e}");
        None
    });
    Ok((
        damped_file,
        DesignEffect {
            output: probe.label,
            at_target: effect.at(target),
            band,
        },
    ))
}

fn edge_kind(edge: Edge) -> &'static str {
    match edge {
        Edge::Crossing(_) => "crossing",
        Edge::RangeEnd(_) => "range_end",
    }
}

/// The JSON keys `design-damper` adds, in order.
pub(super) fn json_keys(
    design: &DamperDesign,
    effect: &DesignEffect,
) -> Vec<(&'static str, Value)> {
    let c = &effect.at_target;
    vec![
        ("optimal_damping_n_s_per_m", json!(design.optimal_damping)),
        (
            "rayleigh_on_damper",
            json!({
                "across_spring_n_s_per_m": design.rayleigh.across_spring,
                "to_ground_n_s_per_m": design.rayleigh.to_ground,
                "zeta": design.rayleigh.zeta,
            }),
        ),
        ("output", json!(effect.output)),
        (
            "response_at_target",
            json!({"before": c.before, "after": c.after}),
        ),
        ("reduction_at_target", json!(c.reduction())),
        ("reduction_db", json!(c.reduction_db())),
        (
            "band_hz",
            effect
                .band
                .map_or(Value::Null, |b| json!([b.low_hz(), b.high_hz()])),
        ),
        (
            "band_edges",
            effect.band.map_or(Value::Null, |b| {
                json!([edge_kind(b.low), edge_kind(b.high)])
            }),
        ),
    ]
}

fn rpm(hz: f64) -> String {
    fmt_num(60.0 * hz)
}

/// The rows `design-damper` adds to its table, and the notes after it.
pub(super) fn text(design: &DamperDesign, effect: &DesignEffect, table: &mut Table) -> String {
    let r = design.rayleigh;
    if design.tuning == Tuning::DenHartog {
        table.row(vec![
            "Den Hartog's c_opt = 2ζ m_d ω_n".into(),
            fmt_num(design.optimal_damping),
            "N·s/m".into(),
        ]);
    }
    table.row(vec![
        "Rayleigh on the damper: β k_d across its spring".into(),
        fmt_num(r.across_spring),
        "N·s/m".into(),
    ]);
    table.row(vec![
        "Rayleigh on the damper: α m_d to ground".into(),
        fmt_num(r.to_ground),
        "N·s/m".into(),
    ]);
    table.row(vec![
        "Rayleigh ζ of the damper, α/(2ω_d) + βω_d/2".into(),
        fmt_num(r.zeta),
        "".into(),
    ]);
    let c = &effect.at_target;
    let amplitude = |v: Option<f64>| v.map_or_else(|| "unbounded (resonance)".to_owned(), fmt_num);
    table.row(vec![
        format!("|{}| at the target, without damper", effect.output),
        amplitude(c.before),
        "".into(),
    ]);
    table.row(vec![
        format!("|{}| at the target, with damper", effect.output),
        amplitude(c.after),
        "".into(),
    ]);
    let reduction = match (c.reduction(), c.reduction_db()) {
        (Some(r), Some(db)) => format!("{} % ({} dB)", fmt_num(100.0 * r), fmt_num(db)),
        (Some(r), None) => format!("{} % (the motion is gone)", fmt_num(100.0 * r)),
        (None, _) => "none (not a number: see docs/cli.md)".to_owned(),
    };
    table.row(vec![
        "reduction 1 − |after|/|before| at the target".into(),
        reduction,
        "".into(),
    ]);
    let band = match effect.band {
        Some(b) => {
            let edge = |e: Edge, beyond: &str| match e {
                Edge::Crossing(f) => format!("{} Hz ({} rpm)", fmt_num(f), rpm(f)),
                Edge::RangeEnd(f) => format!("{beyond}{} Hz (the sweep's end)", fmt_num(f)),
            };
            format!(
                "{} to {}, {} Hz wide",
                edge(b.low, "≤ "),
                edge(b.high, "≥ "),
                fmt_num(b.width_hz())
            )
        }
        None => crate::draw::design::no_band_text(false).to_owned(),
    };
    table.row(vec![
        "band where |after| ≤ ½|before|".into(),
        band,
        "".into(),
    ]);
    let mut notes = String::new();
    if design.tuning == Tuning::DenHartog {
        notes += "note: the model's Rayleigh damping acts on the damper too: its dashpot is Den Hartog's c_opt less β k_d, so that the damping across the spring is his optimum; α m_d acts on the damper mass's absolute velocity and is left as it is\n";
    }
    if design.rayleigh_exceeds_optimum() {
        notes += &format!(
            "warning: the model's β alone puts {} N·s/m across the damper's spring, more than Den Hartog's optimum {} N·s/m: no dashpot is added, and the damper is more damped than his design\n",
            fmt_num(r.across_spring),
            fmt_num(design.optimal_damping)
        );
    }
    notes
}

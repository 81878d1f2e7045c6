//! `damperlab runup FILE --from HZ --to HZ --duration S [--output …] [--json]`: the machine's
//! speed ramped linearly, the equations of motion integrated in time
//! ([`crate::solver::runup`]), each output sampled with its envelope; the text form sets the
//! envelope's peak beside the steady-state curve's.

use clap::Args;
use serde_json::json;

use super::output::{JsonMap, Table, fmt_num};
use super::{Failure, FileArgs, load, parse_output, to_json};
use crate::model::check::{MAX_FREQUENCY_HZ, MAX_OUTPUTS};
use crate::model::{Axis, Model, Probe, Spacing, Sweep};
use crate::solver::runup::{DEFAULT_SAMPLES, MAX_DURATION_S, MAX_SAMPLES, plan};
use crate::solver::{Analysis, Method, Quantity, RunUpRequest, run_up, sweep_frequencies};

#[derive(Args, Debug)]
pub(super) struct RunupArgs {
    #[command(flatten)]
    file: FileArgs,
    /// The speed at the start (Hz).
    #[arg(long = "from", value_name = "HZ", allow_negative_numbers = true)]
    from_hz: f64,
    /// The speed at the end (Hz); below --from for a run-down.
    #[arg(long = "to", value_name = "HZ", allow_negative_numbers = true)]
    to_hz: f64,
    /// How long the ramp takes (s).
    #[arg(long = "duration", value_name = "S", allow_negative_numbers = true)]
    duration_s: f64,
    /// An output `BODY@X,Y:AXIS` (or `BODY:AXIS` at the centre); repeat for several. Default:
    /// the model's outputs, else every body's centre along each axis it moves.
    #[arg(long = "output", value_name = "BODY@X,Y:AXIS")]
    outputs: Vec<String>,
    /// disp, vel or acc.
    #[arg(long, default_value = "disp")]
    quantity: String,
    /// Most samples of each output.
    #[arg(long, default_value_t = DEFAULT_SAMPLES)]
    samples: usize,
}

/// The outputs by default: the model's, else every body's centre along each global axis it
/// moves (`block.x`, `block.y`, `block.rz`).
fn default_outputs(model: &Model, analysis: &Analysis) -> Vec<Probe> {
    if !model.outputs.is_empty() {
        return model.outputs.clone();
    }
    let mut out = Vec::new();
    for (j, b) in model.bodies.iter().enumerate() {
        for axis in [Axis::X, Axis::Y, Axis::Rz] {
            let probe = Probe {
                body: j,
                at: b.centre,
                axis,
                label: format!("{}.{}", b.id, axis.name()),
            };
            if !analysis
                .assembly
                .dofs
                .probe_row(&model.bodies, &probe)
                .is_empty()
            {
                out.push(probe);
            }
        }
    }
    out.truncate(MAX_OUTPUTS);
    out
}

pub(super) fn runup(args: &RunupArgs) -> Result<String, Failure> {
    let (_, model) = load(&args.file)?;
    let quantity = Quantity::parse(&args.quantity).ok_or_else(|| {
        Failure::usage(format!(
            "--quantity {:?}: expected disp, vel or acc",
            args.quantity
        ))
    })?;
    for (flag, f) in [("--from", args.from_hz), ("--to", args.to_hz)] {
        if !(f.is_finite() && (0.0..=MAX_FREQUENCY_HZ).contains(&f)) {
            return Err(Failure::usage(format!(
                "{flag}: the speed must be between 0 and {MAX_FREQUENCY_HZ:e} Hz (the model format's limit), got {f}"
            )));
        }
    }
    if args.from_hz.max(args.to_hz) <= 0.0 {
        return Err(Failure::usage(
            "--from, --to: the run-up needs a speed above 0 Hz at its start or its end",
        ));
    }
    let d = args.duration_s;
    if !(d.is_finite() && d > 0.0 && d <= MAX_DURATION_S) {
        return Err(Failure::usage(format!(
            "--duration must be more than 0 and at most {MAX_DURATION_S} s, got {d}"
        )));
    }
    if !(2..=MAX_SAMPLES).contains(&args.samples) {
        return Err(Failure::usage(format!(
            "--samples must be between 2 and {MAX_SAMPLES}"
        )));
    }
    if args.outputs.len() > MAX_OUTPUTS {
        return Err(Failure::usage(format!(
            "--output: at most {MAX_OUTPUTS} outputs"
        )));
    }
    let mut analysis = Analysis::for_response(&model)?;
    if let Err(e) = analysis.complete() {
        eprintln!(
            "damperlab: warning: {e}; the time step resolves the undamped natural frequencies only"
        );
    }
    let outputs = if args.outputs.is_empty() {
        default_outputs(&model, &analysis)
    } else {
        args.outputs
            .iter()
            .map(|o| parse_output(&model, o))
            .collect::<Result<_, _>>()?
    };
    let request = RunUpRequest {
        from_hz: args.from_hz,
        to_hz: args.to_hz,
        duration_s: d,
        outputs,
        quantity,
        max_samples: args.samples,
    };
    // Too long a run is the arguments' fault: a usage error, with the limit.
    plan(&model, &analysis, &request).map_err(|e| Failure::usage(e.to_string()))?;
    let result = run_up(&model, &analysis, &request)?;
    if !result.excluded_loads.is_empty() {
        eprintln!(
            "damperlab: note: periodic load{} {} left out: a run-up applies the harmonic loads at the machine's speed, and a periodic load has its own base frequency",
            if result.excluded_loads.len() == 1 {
                ""
            } else {
                "s"
            },
            result
                .excluded_loads
                .iter()
                .map(|id| format!("\"{id}\""))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let p = result.plan;
    if args.file.json {
        let mut outputs = JsonMap::default();
        for o in &result.outputs {
            outputs.push(
                o.label.clone(),
                json!({"response": o.response, "envelope": o.envelope}),
            );
        }
        return Ok(to_json(&json!({
            "quantity": quantity.name(),
            "convention": "from rest at t = 0; speed linear in time; envelope = largest |response| within half a revolution of each sample (|θ − θ_i| ≤ π)",
            "step_s": p.step_s,
            "steps": p.steps,
            "resolved_hz": p.resolved_hz,
            "cutoff_hz": p.cutoff_hz,
            "excluded_loads": result.excluded_loads,
            "time_s": result.time_s,
            "speed_hz": result.speed_hz,
            "outputs": outputs.into_value(),
        })));
    }

    // The steady-state curve over the same speeds, refined around the resonances.
    let (low, high) = (args.from_hz.min(args.to_hz), args.from_hz.max(args.to_hz));
    let sweep = Sweep {
        f_min_hz: low,
        f_max_hz: high,
        points: 2000,
        spacing: Spacing::Linear,
    };
    let speeds = sweep_frequencies(&sweep, &analysis.modes, analysis.poles.as_ref());
    let rows = analysis.assembly.probe_matrix(&model, &request.outputs);
    let steady = analysis.response_at(&model, Some(&rows), &speeds, quantity, Method::Auto);

    let mut text = format!(
        "run-up from {} to {} Hz in {} s, from rest: {} steps of {} s ({} per period of {} Hz; natural frequencies above {} Hz respond quasi-statically), {} samples\n\n",
        fmt_num(args.from_hz),
        fmt_num(args.to_hz),
        fmt_num(d),
        p.steps,
        fmt_num(p.step_s),
        crate::solver::runup::STEPS_PER_PERIOD,
        fmt_num(p.resolved_hz),
        fmt_num(p.cutoff_hz),
        p.samples,
    );
    let mut table = Table::new(&[
        "output",
        "envelope's peak",
        "at (Hz)",
        "at (s)",
        "steady-state peak",
        "at (Hz)",
    ]);
    for (k, o) in result.outputs.iter().enumerate() {
        let (i, top) =
            crate::solver::runup::envelope_peak(&o.envelope).unwrap_or((0, f64::NEG_INFINITY));
        let mut peak: Option<(f64, f64)> = None;
        let mut unbounded = None;
        for (col, v) in steady.values[k].iter().enumerate() {
            match v {
                Some(v) if peak.is_none_or(|(_, p)| v.norm() > p) => {
                    peak = Some((speeds[col], v.norm()))
                }
                None => unbounded = Some(speeds[col]),
                _ => {}
            }
        }
        let (steady_peak, steady_at) = match (unbounded, peak) {
            (Some(f), _) => ("unbounded (undamped)".to_owned(), fmt_num(f)),
            (None, Some((f, v))) => (fmt_num(v), fmt_num(f)),
            (None, None) => ("—".to_owned(), "—".to_owned()),
        };
        table.row(vec![
            o.label.clone(),
            fmt_num(top),
            fmt_num(result.speed_hz[i]),
            fmt_num(result.time_s[i]),
            steady_peak,
            steady_at,
        ]);
    }
    text += &table.render();
    // The envelope at 21 speeds along the ramp.
    let mut header = vec!["t (s)".to_owned(), "speed (Hz)".to_owned()];
    header.extend(
        result
            .outputs
            .iter()
            .map(|o| format!("envelope {}", o.label)),
    );
    let mut along = Table::with_header(header);
    let n = result.time_s.len();
    for j in 0..=20 {
        let i = (j * (n - 1)) / 20;
        let mut row = vec![fmt_num(result.time_s[i]), fmt_num(result.speed_hz[i])];
        row.extend(result.outputs.iter().map(|o| fmt_num(o.envelope[i])));
        along.row(row);
    }
    text += "\n";
    text += &along.render();
    text += &format!(
        "\nunits: {} for translations, {} for rotations; the envelope is the largest |response| within half a revolution of each time. A fast run-up passes a resonance with a lower, later peak than the steady-state curve, which is the limit of a slow one. --json gives every sample.\n",
        quantity.unit(false),
        quantity.unit(true)
    );
    Ok(text)
}

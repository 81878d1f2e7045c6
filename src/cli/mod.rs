//! The `damperlab` command line: `check`, `modes`, `energy`, `frf`, `periodic`, `matrices`,
//! `design-damper`, `runup` and `link` on model files, with human-readable tables or `--json`
//! (documented in `docs/cli.md`).
//!
//! Exit codes: 0 success, 1 invalid model, 2 usage error (including an unreadable file),
//! 3 an analysis that cannot be done. Messages go to stderr, results to stdout.

mod designer;
mod energy;
mod link;
mod matrices;
mod output;
mod runup;

use std::io::Write;
use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use serde_json::{Value, json};

use crate::model::check::{MAX_COORDINATE, MAX_FREQUENCY_HZ};
use crate::model::{Axis, InertiaSource, Model, ModelFile, Probe};
use crate::solver::{
    self, Analysis, DamperRequest, Method, Quantity, SolveError, Target, Tuning, design_damper,
    periodic_response,
};
use output::{JsonMap, Table, complex_json, fmt_num};

/// Exit code: success.
pub const EXIT_OK: i32 = 0;
/// Exit code: the model file is invalid.
pub const EXIT_INVALID_MODEL: i32 = 1;
/// Exit code: the command line is wrong or a file cannot be read or written.
pub const EXIT_USAGE: i32 = 2;
/// Exit code: the analysis cannot be done for this model.
pub const EXIT_ANALYSIS: i32 = 3;

#[derive(Parser, Debug)]
#[command(
    name = "damperlab",
    version,
    about = "Vibration of planar multi-body spring–mass models and dynamic-damper design",
    after_help = "Models are JSON files (format damperlab-model, version 1); see docs/model-format.md.\nExit codes: 0 ok, 1 invalid model, 2 usage error, 3 analysis not possible."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Validate a model and summarise it.
    Check(FileArgs),
    /// Natural frequencies, damping and mode shapes.
    Modes(FileArgs),
    /// Each mode's strain energy per spring and kinetic energy per body motion.
    Energy(FileArgs),
    /// Frequency response to the model's harmonic loads.
    Frf(FrfArgs),
    /// Response to the model's periodic loads over one period.
    Periodic(PeriodicArgs),
    /// The matrices M, A, G, K = AᵀGA and C with DOF names; M, K and C as a NumPy or
    /// MATLAB/Octave script or CSV with --format.
    Matrices(matrices::MatricesArgs),
    /// The share link of a model (and its QR code as SVG with --qr).
    Link(link::LinkArgs),
    /// Size a dynamic damper for a mode or an excitation frequency.
    #[command(name = "design-damper")]
    DesignDamper(DamperArgs),
    /// Integrate a run-up of the machine's speed in time, with each output's envelope.
    Runup(runup::RunupArgs),
    /// Print the generated benchmark model: a planar chain of N bodies (JSON).
    #[command(name = "example-chain")]
    ExampleChain(ChainArgs),
}

#[derive(Args, Debug)]
struct ChainArgs {
    /// Number of bodies (1 to 500).
    bodies: usize,
    /// Add a coil dashpot on every third body (non-proportional damping).
    #[arg(long)]
    dashpots: bool,
}

#[derive(Args, Debug)]
struct FileArgs {
    /// The model file (JSON).
    file: PathBuf,
    /// Machine-readable output.
    #[arg(long)]
    json: bool,
}

#[derive(Args, Debug)]
struct FrfArgs {
    #[command(flatten)]
    file: FileArgs,
    /// Lowest frequency of the sweep (Hz); default from the model.
    #[arg(long = "from", value_name = "HZ")]
    from_hz: Option<f64>,
    /// Highest frequency of the sweep (Hz).
    #[arg(long = "to", value_name = "HZ")]
    to_hz: Option<f64>,
    /// Number of evenly spaced frequencies (before refinement around resonances).
    #[arg(long)]
    points: Option<u64>,
    /// Exactly these frequencies, comma-separated (Hz), with no refinement.
    #[arg(long, value_name = "HZ,HZ,…", value_delimiter = ',', conflicts_with_all = ["from_hz", "to_hz", "points"])]
    at: Option<Vec<f64>>,
    /// An output `BODY@X,Y:AXIS` (or `BODY:AXIS` at the centre); repeat for several. Default: every DOF.
    #[arg(long = "output", value_name = "BODY@X,Y:AXIS")]
    outputs: Vec<String>,
    /// disp, vel or acc.
    #[arg(long, default_value = "disp")]
    quantity: String,
    /// auto, modal or direct.
    #[arg(long, default_value = "auto")]
    method: String,
}

#[derive(Args, Debug)]
struct PeriodicArgs {
    #[command(flatten)]
    file: FileArgs,
    /// Samples over one period.
    #[arg(long, default_value_t = 64)]
    samples: usize,
}

#[derive(Args, Debug)]
struct DamperArgs {
    #[command(flatten)]
    file: FileArgs,
    /// The body the damper is mounted on.
    #[arg(long)]
    body: String,
    /// Mounting point X,Y (m, global).
    #[arg(long, value_name = "X,Y", allow_hyphen_values = true)]
    at: String,
    /// Direction the damper acts along (degrees from global x).
    #[arg(long = "direction-deg", allow_negative_numbers = true)]
    direction_deg: f64,
    /// Target mode number (1 = lowest).
    #[arg(
        long,
        conflicts_with = "target_hz",
        required_unless_present = "target_hz"
    )]
    mode: Option<usize>,
    /// Target excitation frequency (Hz); the nearest mode that moves the point along the direction supplies the modal mass.
    #[arg(long = "target-hz")]
    target_hz: Option<f64>,
    /// Damper mass over the effective modal mass.
    #[arg(long = "mass-ratio", default_value_t = solver::damper::DEFAULT_MASS_RATIO)]
    mass_ratio: f64,
    /// paper (k = m ω², no damping) or den-hartog (optimal damped absorber).
    #[arg(long, default_value = "paper")]
    tuning: String,
    /// Write the model with the damper added to this file.
    #[arg(long, value_name = "OUT.json")]
    write: Option<PathBuf>,
    /// The output whose reduction and band are reported, `BODY@X,Y:AXIS` (or `BODY:AXIS`).
    /// Default: the host at the mounting point, along the global axis nearest the direction.
    #[arg(long = "output", value_name = "BODY@X,Y:AXIS")]
    output: Option<String>,
}

/// A failure: the message for stderr and the exit code.
struct Failure {
    code: i32,
    message: String,
}

impl Failure {
    fn usage(message: impl Into<String>) -> Failure {
        Failure {
            code: EXIT_USAGE,
            message: message.into(),
        }
    }
}

/// A result too large for double precision: reported, never printed as NaN or infinity (and
/// never as JSON `null`, which means an undamped resonance).
fn overflow(what: &str) -> Failure {
    Failure {
        code: EXIT_ANALYSIS,
        message: format!(
            "the response of {what} exceeds the range of double precision; nothing is printed"
        ),
    }
}

impl From<SolveError> for Failure {
    fn from(e: SolveError) -> Failure {
        Failure {
            code: EXIT_ANALYSIS,
            message: format!("cannot analyse: {e}"),
        }
    }
}

/// Runs the command line with the process's arguments; returns the exit code.
pub fn main() -> i32 {
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    run(std::env::args_os(), &mut out)
}

/// Runs the command line with `args` (the first is the program name), writing results to `out`.
pub fn run<I, T>(args: I, out: &mut dyn Write) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { EXIT_USAGE } else { EXIT_OK };
            if code == EXIT_OK {
                let _ = write!(out, "{e}");
            } else {
                eprint!("{e}");
            }
            return code;
        }
    };
    let result = match &cli.command {
        Command::Check(a) => check(a),
        Command::Modes(a) => modes(a),
        Command::Energy(a) => energy::energy(a),
        Command::Frf(a) => frf(a),
        Command::Periodic(a) => periodic(a),
        Command::Matrices(a) => matrices::run(a),
        Command::Link(a) => link::run(a),
        Command::DesignDamper(a) => damper(a),
        Command::Runup(a) => runup::runup(a),
        Command::ExampleChain(a) => {
            if (1..=crate::model::check::MAX_BODIES).contains(&a.bodies) {
                Ok(crate::catalog::generated_chain(a.bodies, a.dashpots).to_json())
            } else {
                Err(Failure::usage(format!(
                    "the chain needs 1 to {} bodies",
                    crate::model::check::MAX_BODIES
                )))
            }
        }
    };
    match result {
        Ok(text) => {
            if out.write_all(text.as_bytes()).is_err() {
                return EXIT_USAGE;
            }
            EXIT_OK
        }
        Err(f) => {
            eprintln!("damperlab: {}", f.message);
            f.code
        }
    }
}

fn load(args: &FileArgs) -> Result<(ModelFile, Model), Failure> {
    let path = &args.file;
    let text = read_bounded(path)?;
    Model::from_json(&text).map_err(|e| Failure {
        code: EXIT_INVALID_MODEL,
        message: format!("{} is not a valid model:\n{e}", path.display()),
    })
}

/// The text of a model file, read no further than one byte past the largest accepted model
/// (a 200 MB file, or `/dev/zero`, is refused without being read whole).
fn read_bounded(path: &std::path::Path) -> Result<String, Failure> {
    use std::io::Read;
    let cannot = |e: std::io::Error| Failure::usage(format!("cannot read {}: {e}", path.display()));
    let file = std::fs::File::open(path).map_err(cannot)?;
    let limit = crate::model::file::MAX_TEXT_BYTES;
    let mut bytes = Vec::new();
    file.take(limit as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(cannot)?;
    if bytes.len() > limit {
        return Err(Failure {
            code: EXIT_INVALID_MODEL,
            message: format!(
                "{} is not a valid model:\nthe model is larger than {limit} bytes, the largest accepted",
                path.display()
            ),
        });
    }
    String::from_utf8(bytes).map_err(|_| {
        Failure::usage(format!(
            "cannot read {}: stream did not contain valid UTF-8",
            path.display()
        ))
    })
}

fn to_json(value: &impl serde::Serialize) -> String {
    serde_json::to_string_pretty(value).expect("plain data serializes") + "\n"
}

fn inertia_note(source: InertiaSource) -> &'static str {
    match source {
        InertiaSource::Given => "given",
        InertiaSource::Rect => "from rect: m(a²+b²)/12",
        InertiaSource::Circle => "from circle: m r²/2",
        InertiaSource::Unused => "not used (cannot rotate)",
    }
}

fn check(args: &FileArgs) -> Result<String, Failure> {
    let (file, model) = load(args)?;
    // The rigid-body count is kinematic; the damped modes are not needed to summarise.
    let analysis = Analysis::for_response(&model)?;
    let dofs = analysis.assembly.dofs.names();
    let damping = if model.has_dashpots() {
        "dashpots (non-proportional)"
    } else {
        "Rayleigh (proportional)"
    };
    if args.json {
        let bodies: Vec<Value> = model
            .bodies
            .iter()
            .map(|b| {
                json!({
                    "id": b.id,
                    "mass": b.mass,
                    "inertia": b.inertia,
                    "inertia_source": match b.inertia_source {
                        InertiaSource::Given => "given",
                        InertiaSource::Rect => "rect",
                        InertiaSource::Circle => "circle",
                        InertiaSource::Unused => "unused",
                    },
                    "dofs": b.free_axes().map(Axis::name).collect::<Vec<_>>(),
                })
            })
            .collect();
        return Ok(to_json(&json!({
            "valid": true,
            "name": file.name,
            "dofs": dofs,
            "bodies": bodies,
            "springs": model.springs.len(),
            "dashpots": model.dashpots.len(),
            "loads": model.loads.len(),
            "proportional_damping": !model.has_dashpots(),
            "rigid_body_modes": analysis.modes.rigid_count(),
        })));
    }
    let mut text = format!(
        "{}: valid model \"{}\"\n{} bodies, {} springs, {} dashpots, {} loads; {} DOF; damping: {damping}\n",
        args.file.display(),
        file.name.as_deref().unwrap_or(""),
        model.bodies.len(),
        model.springs.len(),
        model.dashpots.len(),
        model.loads.len(),
        dofs.len(),
    );
    let mut table = Table::new(&["body", "mass (kg)", "inertia (kg·m²)", "", "DOFs"]);
    for b in &model.bodies {
        table.row(vec![
            b.id.clone(),
            fmt_num(b.mass),
            fmt_num(b.inertia),
            inertia_note(b.inertia_source).to_owned(),
            b.free_axes().map(Axis::name).collect::<Vec<_>>().join(" "),
        ]);
    }
    text += &table.render();
    let rigid = analysis.modes.rigid_count();
    if rigid > 0 {
        text += &format!(
            "note: {rigid} rigid-body mode(s): the model is not held by springs in every direction\n"
        );
    }
    Ok(text)
}

fn modes(args: &FileArgs) -> Result<String, Failure> {
    let (_, model) = load(args)?;
    let analysis = Analysis::new(&model)?;
    let modes = &analysis.modes;
    let dofs = analysis.assembly.dofs.names();
    if args.json {
        let list: Vec<Value> = (0..modes.len())
            .map(|i| {
                let d = modes.damping[i];
                json!({
                    "index": i + 1,
                    "frequency_hz": modes.frequency_hz(i),
                    "omega_rad_s": modes.omega[i],
                    "rigid_body": modes.rigid[i],
                    "damping_ratio": d.ratio,
                    "damped_frequency_hz": d.damped_omega.map(|w| w / std::f64::consts::TAU),
                    "overdamped": d.overdamped,
                    "modal_mass": modes.modal_mass[i],
                    "modal_stiffness": modes.modal_stiffness[i],
                    "modal_damping": modes.modal_damping[i],
                    "description": describe_mode(&analysis, &model, i),
                    "shape": modes.shape(i).iter().copied().collect::<Vec<f64>>(),
                })
            })
            .collect();
        return Ok(to_json(&json!({
            "dofs": dofs,
            "proportional_damping": modes.proportional,
            "rigid_body_modes": modes.rigid_count(),
            "modes": list,
        })));
    }
    let mut table = Table::new(&["mode", "f (Hz)", "ω (rad/s)", "ζ", "f_d (Hz)", "motion"]);
    for i in 0..modes.len() {
        let d = modes.damping[i];
        table.row(vec![
            format!("{}", i + 1),
            if modes.rigid[i] {
                "0 (rigid)".to_owned()
            } else {
                fmt_num(modes.frequency_hz(i))
            },
            fmt_num(modes.omega[i]),
            match (d.ratio, d.overdamped) {
                (Some(z), _) => fmt_num(z),
                (None, true) => "overdamped".to_owned(),
                (None, false) => "—".to_owned(),
            },
            d.damped_omega
                .map(|w| fmt_num(w / std::f64::consts::TAU))
                .unwrap_or_else(|| "—".to_owned()),
            describe_mode(&analysis, &model, i),
        ]);
    }
    let mut text = table.render();
    text += &format!(
        "\nmode shapes (mass-normalised, largest component positive):\n{}",
        output::matrix_table(
            &dofs,
            &(1..=modes.len())
                .map(|i| format!("φ{i}"))
                .collect::<Vec<_>>(),
            &modes.shapes
        )
    );
    if modes.rigid_count() > 0 {
        text += &format!("{} rigid-body mode(s)\n", modes.rigid_count());
    }
    Ok(text)
}

/// A few words on a mode's dominant motion, such as "block y" or "tmd x + block rz".
pub fn describe_mode(analysis: &Analysis, _model: &Model, i: usize) -> String {
    solver::modes::describe(&analysis.assembly, &analysis.modes, i)
}

/// Parses `X,Y` into a finite point.
fn parse_point(text: &str) -> Option<[f64; 2]> {
    let (x, y) = text.split_once(',')?;
    let (x, y): (f64, f64) = (x.trim().parse().ok()?, y.trim().parse().ok()?);
    (x.is_finite() && y.is_finite()).then_some([x, y])
}

/// Parses `BODY@X,Y:AXIS` or `BODY:AXIS`.
fn parse_output(model: &Model, spec: &str) -> Result<Probe, Failure> {
    let bad = || {
        Failure::usage(format!(
            "--output {spec:?}: expected BODY@X,Y:AXIS (e.g. block@0,0.1:y) or BODY:AXIS, with AXIS x, y or rz"
        ))
    };
    let (left, axis) = spec.rsplit_once(':').ok_or_else(bad)?;
    let axis = Axis::parse(axis).ok_or_else(bad)?;
    let (body, at) = match left.split_once('@') {
        Some((body, point)) => (body, Some(parse_point(point).ok_or_else(bad)?)),
        None => (left, None),
    };
    let index = model.body_index(body).ok_or_else(|| {
        Failure::usage(format!("--output {spec:?}: body \"{body}\" does not exist"))
    })?;
    let at = at.unwrap_or(model.bodies[index].centre);
    Ok(Probe {
        body: index,
        at,
        axis,
        label: spec.to_owned(),
    })
}

fn frf(args: &FrfArgs) -> Result<String, Failure> {
    let (_, mut model) = load(&args.file)?;
    let quantity = Quantity::parse(&args.quantity).ok_or_else(|| {
        Failure::usage(format!(
            "--quantity {:?}: expected disp, vel or acc",
            args.quantity
        ))
    })?;
    let method = Method::parse(&args.method).ok_or_else(|| {
        Failure::usage(format!(
            "--method {:?}: expected auto, modal or direct",
            args.method
        ))
    })?;
    if let Some(f) = args.from_hz {
        model.sweep.f_min_hz = f;
    }
    if let Some(f) = args.to_hz {
        model.sweep.f_max_hz = f;
    }
    if let Some(p) = args.points {
        if !(2..=crate::model::check::MAX_POINTS).contains(&p) {
            return Err(Failure::usage(format!(
                "--points must be between 2 and {}",
                crate::model::check::MAX_POINTS
            )));
        }
        model.sweep.points = p as usize;
    }
    let s = model.sweep;
    if !(s.f_min_hz.is_finite()
        && s.f_max_hz.is_finite()
        && s.f_min_hz >= 0.0
        && s.f_max_hz > s.f_min_hz)
    {
        return Err(Failure::usage(format!(
            "the sweep must satisfy 0 ≤ from < to, got {} to {} Hz",
            s.f_min_hz, s.f_max_hz
        )));
    }
    if s.f_max_hz > MAX_FREQUENCY_HZ {
        return Err(Failure::usage(format!(
            "--to: the sweep must end at most at {MAX_FREQUENCY_HZ:e} Hz (the model format's limit), got {:e}",
            s.f_max_hz
        )));
    }
    if s.spacing == crate::model::Spacing::Log && s.f_min_hz <= 0.0 {
        return Err(Failure::usage("a log-spaced sweep needs --from > 0"));
    }
    if let Some(list) = &args.at {
        if list
            .iter()
            .any(|f| !f.is_finite() || *f < 0.0 || *f > MAX_FREQUENCY_HZ)
        {
            return Err(Failure::usage(format!(
                "--at: frequencies must be finite, ≥ 0 and at most {MAX_FREQUENCY_HZ:e} Hz (the model format's limit)"
            )));
        }
        if list.len() as u64 > crate::model::check::MAX_POINTS {
            return Err(Failure::usage("--at: too many frequencies"));
        }
    }
    match crate::draw::advice::undriven(&model) {
        Some(crate::draw::advice::Undriven::NoLoad) => eprintln!(
            "damperlab: note: the model has no load, so its response is 0 at every frequency"
        ),
        Some(crate::draw::advice::Undriven::PeriodicOnly) => eprintln!(
            "damperlab: note: the model's loads are all periodic, which `frf` does not apply (it applies forces and unbalances), so its response is 0 at every frequency; `damperlab periodic` gives theirs"
        ),
        None => {}
    }
    // The response does not need the damped modes; only a refined sweep does, for its poles.
    let mut analysis = Analysis::for_response(&model)?;
    if args.at.is_none()
        && let Err(e) = analysis.complete()
    {
        eprintln!(
            "damperlab: warning: {e}; the sweep is refined around the undamped natural frequencies only, and may draw a peak that a dashpot moves too low"
        );
    }
    let probes: Vec<Probe> = args
        .outputs
        .iter()
        .map(|o| parse_output(&model, o))
        .collect::<Result<_, _>>()?;
    let (names, rows): (Vec<String>, Option<nalgebra::DMatrix<f64>>) = if probes.is_empty() {
        (analysis.assembly.dofs.names(), None)
    } else {
        (
            probes.iter().map(|p| p.label.clone()).collect(),
            Some(analysis.assembly.probe_matrix(&model, &probes)),
        )
    };
    let rotation: Vec<bool> = if probes.is_empty() {
        analysis
            .assembly
            .dofs
            .dofs
            .iter()
            .map(|d| d.axis == Axis::Rz)
            .collect()
    } else {
        probes.iter().map(|p| p.axis == Axis::Rz).collect()
    };
    let response = match &args.at {
        Some(list) => analysis.response_at(&model, rows.as_ref(), list, quantity, method),
        None => analysis.sweep(&model, rows.as_ref(), quantity, method),
    };
    for (k, values) in response.values.iter().enumerate() {
        for (v, f) in values.iter().zip(&response.frequencies_hz) {
            if let Some(v) = v
                && !(v.re.is_finite() && v.im.is_finite())
            {
                return Err(overflow(&format!("{} at {} Hz", names[k], fmt_num(*f))));
            }
        }
    }
    if args.file.json {
        let mut responses = JsonMap::default();
        let mut units = JsonMap::default();
        for (k, name) in names.iter().enumerate() {
            let values: Vec<Value> = response.values[k]
                .iter()
                .map(|v| v.map(complex_json).unwrap_or(Value::Null))
                .collect();
            responses.push(name.clone(), Value::Array(values));
            units.push(name.clone(), Value::from(quantity.unit(rotation[k])));
        }
        let doc = json!({
            "quantity": quantity.name(),
            "method": response.method.name(),
            "convention": "x(t) = Re(X e^{iωt}); rotations in rad; null = undamped resonance (unbounded)",
            "frequencies_hz": response.frequencies_hz,
            "units": units.into_value(),
            "responses": responses.into_value(),
        });
        return Ok(to_json(&doc));
    }
    let mut header = vec!["f (Hz)".to_owned()];
    for (k, name) in names.iter().enumerate() {
        header.push(format!("|{name}| ({})", quantity.unit(rotation[k])));
        header.push(format!("∠{name} (°)"));
    }
    let mut table = Table::with_header(header);
    for (col, f) in response.frequencies_hz.iter().enumerate() {
        let mut row = vec![fmt_num(*f)];
        for values in &response.values {
            push_amplitude_phase(&mut row, values[col]);
        }
        table.row(row);
    }
    Ok(format!(
        "{} response, method {}, x(t) = Re(X e^(iωt))\n{}",
        match quantity {
            Quantity::Displacement => "displacement",
            Quantity::Velocity => "velocity",
            Quantity::Acceleration => "acceleration",
        },
        response.method.name(),
        table.render()
    ))
}

/// Two table cells: the amplitude and the phase (degrees) of a complex value, or "resonance";
/// a motion of exactly zero has no phase ("—", as the page shows none).
fn push_amplitude_phase(row: &mut Vec<String>, value: Option<crate::model::C64>) {
    match value {
        Some(v) => {
            row.push(fmt_num(v.norm()));
            row.push(if v.norm() > 0.0 {
                format!("{:.1}", v.arg().to_degrees())
            } else {
                "—".to_owned()
            });
        }
        None => {
            row.push("resonance".to_owned());
            row.push("—".to_owned());
        }
    }
}

fn periodic(args: &PeriodicArgs) -> Result<String, Failure> {
    let (_, model) = load(&args.file)?;
    if !(2..=100_000).contains(&args.samples) {
        return Err(Failure::usage("--samples must be between 2 and 100000"));
    }
    // The response does not need the damped modes; the resonance warnings do, for their poles.
    let mut analysis = Analysis::for_response(&model)?;
    let poles = match analysis.complete() {
        Ok(poles) => poles.clone(),
        Err(e) => {
            eprintln!(
                "damperlab: warning: {e}; resonances are looked for at the undamped natural frequencies only"
            );
            solver::DampedPoles::default()
        }
    };
    let p = periodic_response(
        &model,
        &analysis.assembly,
        &analysis.modes,
        &poles,
        args.samples,
    )?;
    let dofs = analysis.assembly.dofs.names();
    let printable = p.static_part.iter().all(|v| v.is_finite())
        && p.harmonics.iter().all(|h| {
            h.x.iter()
                .flatten()
                .all(|c| c.re.is_finite() && c.im.is_finite())
        })
        && p.samples.iter().flatten().flatten().all(|v| v.is_finite());
    if !printable {
        return Err(overflow("the periodic load"));
    }
    if args.file.json {
        let mut static_part = JsonMap::default();
        let mut series = JsonMap::default();
        for (k, name) in dofs.iter().enumerate() {
            static_part.push(name.clone(), Value::from(p.static_part[k]));
            series.push(
                name.clone(),
                p.samples[k]
                    .as_ref()
                    .map(|s| json!(s))
                    .unwrap_or(Value::Null),
            );
        }
        let harmonics: Vec<Value> = p
            .harmonics
            .iter()
            .map(|h| {
                let mut x = JsonMap::default();
                for (k, name) in dofs.iter().enumerate() {
                    x.push(name.clone(), h.x[k].map(complex_json).unwrap_or(Value::Null));
                }
                json!({"order": h.order, "frequency_hz": h.frequency_hz, "response": x.into_value()})
            })
            .collect();
        let near: Vec<Value> = p
            .near_resonance
            .iter()
            .map(|n| json!({"order": n.order, "frequency_hz": n.frequency_hz, "mode": n.mode, "mode_frequency_hz": n.mode_frequency_hz, "damping_ratio": n.damping_ratio, "damped_pole": n.damped_pole, "natural_frequency_hz": n.natural_frequency_hz}))
            .collect();
        return Ok(to_json(&json!({
            "base_hz": p.base_hz,
            "dofs": dofs,
            "static": static_part.into_value(),
            "harmonics": harmonics,
            "near_resonance": near,
            "times_s": p.times,
            "samples": series.into_value(),
        })));
    }
    let mut text = format!(
        "periodic load, base frequency {} Hz (period {} s)\n\n",
        fmt_num(p.base_hz),
        fmt_num(1.0 / p.base_hz)
    );
    let mut header = vec!["DOF".to_owned(), "static".to_owned()];
    for h in &p.harmonics {
        header.push(format!("|X{}| @ {} Hz", h.order, fmt_num(h.frequency_hz)));
        header.push(format!("∠X{} (°)", h.order));
    }
    header.push("min".to_owned());
    header.push("max".to_owned());
    let mut table = Table::with_header(header);
    for (k, name) in dofs.iter().enumerate() {
        let mut row = vec![name.clone(), fmt_num(p.static_part[k])];
        for h in &p.harmonics {
            push_amplitude_phase(&mut row, h.x[k]);
        }
        match &p.samples[k] {
            Some(s) => {
                row.push(fmt_num(s.iter().copied().fold(f64::INFINITY, f64::min)));
                row.push(fmt_num(s.iter().copied().fold(f64::NEG_INFINITY, f64::max)));
            }
            None => {
                row.push("unbounded".to_owned());
                row.push("unbounded".to_owned());
            }
        }
        table.row(row);
    }
    text += &table.render();
    if p.near_resonance.is_empty() {
        text += "\nno harmonic lies within ±5 % of a resonance\n";
    }
    for n in &p.near_resonance {
        let resonance = if n.damped_pole {
            format!(
                "mode {} as damped by the dashpots ({} Hz, ζ = {}; undamped {} Hz)",
                n.mode,
                fmt_num(n.mode_frequency_hz),
                fmt_num(n.damping_ratio),
                fmt_num(n.natural_frequency_hz)
            )
        } else {
            format!("mode {} ({} Hz)", n.mode, fmt_num(n.mode_frequency_hz))
        };
        text += &format!(
            "\nwarning: order {} at {} Hz is within ±5 % of {resonance}: it excites that mode strongly\n",
            n.order,
            fmt_num(n.frequency_hz),
        );
    }
    text += "\nunits: m for translations, rad for rotations; x(t) sampled over one period with --json\n";
    Ok(text)
}

fn damper(args: &DamperArgs) -> Result<String, Failure> {
    let (file, model) = load(&args.file)?;
    let tuning = Tuning::parse(&args.tuning).ok_or_else(|| {
        Failure::usage(format!(
            "--tuning {:?}: expected paper or den-hartog",
            args.tuning
        ))
    })?;
    let body = model
        .body_index(&args.body)
        .ok_or_else(|| Failure::usage(format!("--body: body \"{}\" does not exist", args.body)))?;
    let [x, y] = parse_point(&args.at).ok_or_else(|| {
        Failure::usage(format!(
            "--at {:?}: expected X,Y in metres, e.g. 0,0.1",
            args.at
        ))
    })?;
    if x.abs() > MAX_COORDINATE || y.abs() > MAX_COORDINATE {
        return Err(Failure::usage(format!(
            "--at {:?}: coordinates must be within ±{MAX_COORDINATE:e} m, as every point of a model",
            args.at
        )));
    }
    let target = match (args.mode, args.target_hz) {
        (Some(n), _) => Target::Mode(n),
        (None, Some(f)) => Target::FrequencyHz(f),
        (None, None) => return Err(Failure::usage("give --mode N or --target-hz F")),
    };
    let request = DamperRequest {
        body,
        at: [x, y],
        direction_deg: args.direction_deg,
        target,
        mass_ratio: args.mass_ratio,
    };
    // The design needs the undamped modes only; the band's grid also visits the damped poles.
    let mut analysis = Analysis::for_response(&model)?;
    let design = design_damper(
        &model,
        &analysis.assembly,
        &analysis.modes,
        &request,
        tuning,
    )?;
    if let Err(e) = analysis.complete() {
        eprintln!(
            "damperlab: warning: {e}; the band's grid visits the undamped natural frequencies only"
        );
    }
    let (new_file, effect) = designer::effect(
        &file,
        &model,
        &analysis,
        &request,
        &design,
        args.output.as_deref(),
    )?;
    if let Some(path) = &args.write {
        std::fs::write(path, new_file.to_json())
            .map_err(|e| Failure::usage(format!("cannot write {}: {e}", path.display())))?;
    }
    if args.file.json {
        let mut doc = json!({
            "tuning": design.tuning.name(),
            "mode": design.mode,
            "mode_frequency_hz": design.mode_frequency_hz,
            "target_frequency_hz": design.target_frequency_hz,
            "participation": design.participation,
            "repeated_modes": design.repeated_modes,
            "modal_mass_kg": design.modal_mass,
            "mass_ratio": design.mass_ratio,
            "mass_kg": design.mass,
            "stiffness_n_per_m": design.stiffness,
            "damping_n_s_per_m": design.damping,
            "tuned_frequency_hz": design.tuned_frequency_hz,
            "zeta": design.zeta,
            "written": args.write.as_ref().map(|p| p.display().to_string()),
        });
        let map = doc.as_object_mut().expect("an object");
        for (key, value) in designer::json_keys(&design, &effect) {
            map.insert(key.to_owned(), value);
        }
        return Ok(to_json(&doc));
    }
    let mut text = format!(
        "dynamic damper on \"{}\" at ({}, {}) along {}°, tuning: {}\n",
        args.body,
        fmt_num(x),
        fmt_num(y),
        fmt_num(args.direction_deg),
        match tuning {
            Tuning::Paper => "paper's rule (k = m ω², no dashpot)",
            Tuning::DenHartog => "Den Hartog's optimum",
        }
    );
    let mut t = Table::new(&["quantity", "value", "unit"]);
    t.row(vec![
        "target mode".into(),
        format!("{} ({} Hz)", design.mode, fmt_num(design.mode_frequency_hz)),
        "".into(),
    ]);
    t.row(vec![
        "tuned against".into(),
        fmt_num(design.target_frequency_hz),
        "Hz".into(),
    ]);
    if design.repeated_modes.len() > 1 {
        t.row(vec![
            "repeated frequency: modes".into(),
            design
                .repeated_modes
                .iter()
                .map(|m| m.to_string())
                .collect::<Vec<_>>()
                .join(", "),
            "".into(),
        ]);
    }
    t.row(vec![
        "effective modal mass M_eff".into(),
        fmt_num(design.modal_mass),
        "kg".into(),
    ]);
    t.row(vec![
        "mass ratio μ".into(),
        fmt_num(design.mass_ratio),
        "".into(),
    ]);
    t.row(vec![
        "damper mass m_d = μ M_eff".into(),
        fmt_num(design.mass),
        "kg".into(),
    ]);
    t.row(vec![
        "damper frequency f_d".into(),
        fmt_num(design.tuned_frequency_hz),
        "Hz".into(),
    ]);
    t.row(vec![
        "spring k_d = m_d (2π f_d)²".into(),
        fmt_num(design.stiffness),
        "N/m".into(),
    ]);
    if let Some(z) = design.zeta {
        t.row(vec!["ζ = sqrt(3μ/(8(1+μ)³))".into(), fmt_num(z), "".into()]);
    }
    t.row(vec![
        "dashpot c_d".into(),
        fmt_num(design.damping),
        "N·s/m".into(),
    ]);
    let notes = designer::text(&design, &effect, &mut t);
    text += &t.render();
    text += &notes;
    if design.repeated_modes.len() > 1 {
        text += &format!(
            "note: the target frequency is (nearly) repeated: modes {} lie within {} % of each other, so their shapes are one eigenspace and M_eff = 1/Σ(nᵀTφ)² sums over all of them\n",
            design
                .repeated_modes
                .iter()
                .map(|m| m.to_string())
                .collect::<Vec<_>>()
                .join(", "),
            fmt_num(solver::damper::REPEATED_TOLERANCE * 100.0)
        );
    }
    if let Some(path) = &args.write {
        text += &format!("wrote the model with the damper to {}\n", path.display());
    }
    Ok(text)
}

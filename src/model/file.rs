//! The model file, format version 1: the document exactly as an instructor writes it.
//!
//! JSON, SI units, angles in degrees, every point in global coordinates of the undeformed model.
//! `ModelFile` keeps what the file said and nothing more: an omitted optional field stays
//! `None` and is omitted again when written, numbers and angles are stored as read, so a file
//! round-trips unchanged in meaning. The checked form the solver uses is [`super::Model`].
//!
//! Reading goes text → `serde_json::Value` (syntax errors carry line and column) → `ModelFile`
//! by a small field reader that names the element and field of every problem, so that
//! `"mass": "abc"` reads as `bodies[0] ("block"): mass must be a number, got the string "abc"`.
//! The `Value` keeps each number's text (serde_json's `arbitrary_precision`), and the reader
//! turns it into an `f64` with the standard library's correctly rounded parser: a number
//! reads back bit for bit, and one beyond f64's range is refused by field.
//! The format is documented field by field in `docs/model-format.md`.

use serde::Serialize;
use serde_json::{Map, Value};

use super::check::{MAX_BODIES, MAX_ELEMENTS, MAX_HARMONICS, MAX_OUTPUTS};
use super::error::{Collection, Issues, Location, ModelError};

/// The `format` tag every model file carries.
pub const FORMAT: &str = "damperlab-model";
/// The format version this code reads and writes (older ones are migrated, see [`super::migrate`]).
pub use super::migrate::VERSION;
/// Largest model text accepted, so that a hostile file cannot exhaust memory (bytes).
pub const MAX_TEXT_BYTES: usize = 4 << 20;

/// A model as written in a file (format version 1).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModelFile {
    pub format: String,
    pub version: u64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    pub bodies: Vec<BodyFile>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub springs: Vec<SpringFile>,
    /// The viscous dashpots; format v1 calls the list `dampers`.
    #[serde(rename = "dampers", skip_serializing_if = "Vec::is_empty")]
    pub dashpots: Vec<DashpotFile>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rayleigh: Option<RayleighFile>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub loads: Vec<LoadFile>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub analysis: Option<AnalysisFile>,
}

/// A rigid body.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BodyFile {
    pub id: String,
    /// Mass (kg).
    pub mass: f64,
    /// Rotational inertia about the centre of mass (kg·m²); derived from `shape` when omitted.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inertia: Option<f64>,
    /// Centre of mass, global (m).
    pub position: [f64; 2],
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shape: Option<Shape>,
    /// The only motions the body may make; the others are held by a frictionless guide.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub guide: Option<Vec<Axis>>,
    /// Angle of the guide's x axis from the global x axis (degrees); 0 when omitted.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub guide_angle_deg: Option<f64>,
}

/// A body's outline, centred on its centre of mass (m).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Shape {
    /// Width and height (m).
    Rect([f64; 2]),
    /// Radius (m).
    Circle(f64),
}

/// A direction of motion: translation along x or y, or rotation about z.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    X,
    Y,
    Rz,
}

impl Axis {
    pub const ALL: [Axis; 3] = [Axis::X, Axis::Y, Axis::Rz];

    pub fn name(self) -> &'static str {
        match self {
            Axis::X => "x",
            Axis::Y => "y",
            Axis::Rz => "rz",
        }
    }

    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Rz => 2,
        }
    }

    pub fn parse(s: &str) -> Option<Axis> {
        Axis::ALL.into_iter().find(|a| a.name() == s)
    }
}

/// How a spring or a dashpot is built.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum LinkKind {
    /// Acts at one point, in its own frame, along x, y and about z.
    Bushing,
    /// Acts along the line between its two end points only.
    Coil,
}

impl LinkKind {
    pub fn name(self) -> &'static str {
        match self {
            LinkKind::Bushing => "bushing",
            LinkKind::Coil => "coil",
        }
    }
}

/// A spring: a `bushing` (`at`, `angle_deg`, `kx`, `ky`, `kr`) or a `coil` (`from_at`, `to_at`, `k`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SpringFile {
    pub id: String,
    pub kind: LinkKind,
    /// A body id, or `"ground"`.
    pub from: String,
    pub to: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub at: Option<[f64; 2]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub angle_deg: Option<f64>,
    /// Stiffness along the bushing's x axis (N/m).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kx: Option<f64>,
    /// Stiffness along the bushing's y axis (N/m).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ky: Option<f64>,
    /// Rotational stiffness (N·m/rad).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kr: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub from_at: Option<[f64; 2]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub to_at: Option<[f64; 2]>,
    /// Axial stiffness of a coil (N/m).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub k: Option<f64>,
}

/// A viscous dashpot (the file's `dampers` list), the same two kinds as a spring with `cx`,
/// `cy`, `cr` or `c`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DashpotFile {
    pub id: String,
    pub kind: LinkKind,
    pub from: String,
    pub to: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub at: Option<[f64; 2]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub angle_deg: Option<f64>,
    /// Damping along the bushing's x axis (N·s/m).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cx: Option<f64>,
    /// Damping along the bushing's y axis (N·s/m).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cy: Option<f64>,
    /// Rotational damping (N·m·s/rad).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cr: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub from_at: Option<[f64; 2]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub to_at: Option<[f64; 2]>,
    /// Axial damping of a coil dashpot (N·s/m).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub c: Option<f64>,
}

/// Rayleigh damping `C = αM + βK` (added to any dashpots).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RayleighFile {
    /// Mass-proportional coefficient (1/s).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub alpha: Option<f64>,
    /// Stiffness-proportional coefficient (s).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub beta: Option<f64>,
}

/// What drives a load.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LoadKind {
    /// A harmonic force and moment of fixed amplitude.
    Force,
    /// Two equal masses spinning in opposite directions: a straight force growing with ω².
    UnbalancePair,
    /// One spinning mass: a rotating force growing with ω².
    Unbalance,
    /// A periodic load given by its Fourier series on a base frequency.
    Periodic,
}

impl LoadKind {
    pub fn name(self) -> &'static str {
        match self {
            LoadKind::Force => "force",
            LoadKind::UnbalancePair => "unbalance_pair",
            LoadKind::Unbalance => "unbalance",
            LoadKind::Periodic => "periodic",
        }
    }
}

/// Direction of a single unbalance's spin.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Spin {
    Ccw,
    Cw,
}

/// A load on a body. Which fields apply depends on `kind` (see `docs/model-format.md`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LoadFile {
    pub id: String,
    pub kind: LoadKind,
    pub body: String,
    /// Point of application, global (m); the body's centre when omitted.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub at: Option<[f64; 2]>,
    /// Force amplitude along global x (N).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fx: Option<f64>,
    /// Force amplitude along global y (N).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fy: Option<f64>,
    /// Moment amplitude (N·m).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mz: Option<f64>,
    /// Phase of the load (degrees): `Re(F e^{i(ωt + phase)})`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub phase_deg: Option<f64>,
    /// Unbalance mass, each of a pair (kg).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
    /// Unbalance radius (m).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub eccentricity: Option<f64>,
    /// Line of the pair's resultant force, from global x (degrees).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub direction_deg: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spin: Option<Spin>,
    /// Base frequency of a periodic load (Hz).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub base_hz: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub harmonics: Option<Vec<HarmonicFile>>,
}

impl LoadFile {
    /// A load with only its id, kind and body: every optional field omitted.
    pub fn new(id: &str, kind: LoadKind, body: &str) -> LoadFile {
        LoadFile {
            id: id.to_owned(),
            kind,
            body: body.to_owned(),
            at: None,
            fx: None,
            fy: None,
            mz: None,
            phase_deg: None,
            mass: None,
            eccentricity: None,
            direction_deg: None,
            spin: None,
            base_hz: None,
            harmonics: None,
        }
    }
}

/// One term of a periodic load: `Re((fx, fy, mz) e^{i(n ω t + phase)})`; order 0 is static.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HarmonicFile {
    pub order: u32,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fx: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fy: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mz: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub phase_deg: Option<f64>,
}

/// How the frequencies of a sweep are spread.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Spacing {
    Linear,
    Log,
}

/// The frequency sweep and the outputs of interest.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct AnalysisFile {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub f_min_hz: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub f_max_hz: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub points: Option<u64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spacing: Option<Spacing>,
    /// The excitation frequency a page opens with, for its cursor and forced-response
    /// animation (Hz).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub excitation_hz: Option<f64>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub outputs: Vec<OutputFile>,
}

/// A response of interest: one axis of one point of a body.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OutputFile {
    pub body: String,
    /// The point, global (m); the body's centre when omitted.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub at: Option<[f64; 2]>,
    pub axis: Axis,
    /// A name for charts and tables.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub label: Option<String>,
}

/// Why a model text of `bytes` bytes is refused unread, if it is: more than
/// [`MAX_TEXT_BYTES`]. (The page and the command line ask before they read a file whole.)
pub fn too_large(bytes: u64) -> Option<String> {
    // u64: a file's size on the page (wasm32's usize is 32 bits) can be 5 GB.
    (bytes > MAX_TEXT_BYTES as u64).then(|| {
        format!("the model is {bytes} bytes; the largest accepted is {MAX_TEXT_BYTES} bytes")
    })
}

impl ModelFile {
    /// Reads a model from JSON text, reporting every structural problem.
    /// It does not check the physics (masses, references…): [`super::Model::check`] does.
    pub fn from_json(text: &str) -> Result<ModelFile, ModelError> {
        if let Some(message) = too_large(text.len() as u64) {
            return Err(ModelError::single(Location::default(), message));
        }
        // A byte-order mark (Windows editors write one) is not part of the JSON.
        let text = text.strip_prefix('\u{FEFF}').unwrap_or(text);
        // Bytes, not `from_str`: the same reading for UTF-8 text, and every JSON the crate reads
        // (files, autosave, links' inflated bytes) then shares one parser in the page.
        let value: Value = serde_json::from_slice(text.as_bytes()).map_err(|e| {
            let location = Location {
                line_column: Some((e.line(), e.column())),
                ..Location::default()
            };
            ModelError::single(location, json_error_message(&e))
        })?;
        if let Some(e) = duplicate_key(text.as_bytes()) {
            return Err(e);
        }
        ModelFile::from_value(&value)
    }

    /// Reads a model from a parsed JSON value.
    pub fn from_value(value: &Value) -> Result<ModelFile, ModelError> {
        let Some(map) = value.as_object() else {
            return Err(ModelError::single(
                Location::default(),
                format!("a model must be a JSON object, got {}", describe(value)),
            ));
        };
        check_format(map)?;
        let map = &*super::migrate::migrate(map)?;
        let mut issues = Issues::default();
        let mut top = Obj::new(map, Location::default(), &mut issues);
        let name = top.opt_string("name");
        let description = top.opt_string("description");
        let bodies = top.list("bodies", true, MAX_BODIES);
        let springs = top.list("springs", false, MAX_ELEMENTS);
        let dashpot_items = top.list("dampers", false, MAX_ELEMENTS);
        let rayleigh = top.opt_object("rayleigh");
        let loads = top.list("loads", false, MAX_ELEMENTS);
        let analysis = top.opt_object("analysis");
        top.finish(&TOP_FIELDS, "a model");

        let bodies = read_list(bodies, Collection::Bodies, &mut issues, read_body);
        let springs = read_list(springs, Collection::Springs, &mut issues, read_spring);
        let dashpots = read_list(
            dashpot_items,
            Collection::Dashpots,
            &mut issues,
            read_dashpot,
        );
        let rayleigh = rayleigh.map(|m| read_rayleigh(m, &mut issues));
        let loads = read_list(loads, Collection::Loads, &mut issues, read_load);
        let analysis = analysis.map(|m| read_analysis(m, &mut issues));
        issues.into_result(ModelFile {
            format: FORMAT.to_owned(),
            version: VERSION,
            name,
            description,
            bodies,
            springs,
            dashpots,
            rayleigh,
            loads,
            analysis,
        })
    }

    /// The model as pretty-printed JSON, the form kept in files.
    pub fn to_json(&self) -> String {
        json_text(self, true) + "\n"
    }

    /// The model as a JSON value.
    pub fn to_value(&self) -> Value {
        match serde_json::to_value(self) {
            Ok(value) => value,
            Err(_) => unreachable!("a model always serializes"),
        }
    }
}

/// `value` as JSON text, pretty-printed (serde_json's two-space layout) or compact, exactly as
/// `serde_json::to_string_pretty` or `to_string` write it. Every model text the crate writes
/// goes through here: one serializer type, so the page links one copy of each type's
/// serialization, not one per layout. Plain data with string keys (what the crate writes)
/// always serializes; should a value not, the text is empty.
pub fn json_text<T: Serialize + ?Sized>(value: &T, pretty: bool) -> String {
    let mut out = Vec::with_capacity(256);
    let layout = Layout(pretty.then(serde_json::ser::PrettyFormatter::new));
    let mut serializer = serde_json::Serializer::with_formatter(&mut out, layout);
    if value.serialize(&mut serializer).is_err() {
        return String::new();
    }
    // serde_json writes UTF-8 only.
    String::from_utf8(out).unwrap_or_default()
}

/// serde_json's pretty layout when it holds one, else the compact one (whose methods are the
/// trait's defaults).
struct Layout(Option<serde_json::ser::PrettyFormatter<'static>>);

/// Forwards the methods that [`serde_json::ser::PrettyFormatter`] overrides.
macro_rules! layout_methods {
    ($($name:ident($($arg:ident: $ty:ty),*);)*) => {$(
        fn $name<W: ?Sized + std::io::Write>(&mut self, w: &mut W $(, $arg: $ty)*) -> std::io::Result<()> {
            match &mut self.0 {
                Some(p) => p.$name(w $(, $arg)*),
                None => serde_json::ser::CompactFormatter.$name(w $(, $arg)*),
            }
        }
    )*};
}

impl serde_json::ser::Formatter for Layout {
    layout_methods! {
        begin_array();
        end_array();
        begin_array_value(first: bool);
        end_array_value();
        begin_object();
        end_object();
        begin_object_key(first: bool);
        end_object_key();
        begin_object_value();
        end_object_value();
    }
}

const TOP_FIELDS: [&str; 10] = [
    "format",
    "version",
    "name",
    "description",
    "bodies",
    "springs",
    "dampers",
    "rayleigh",
    "loads",
    "analysis",
];

fn json_error_message(e: &serde_json::Error) -> String {
    // serde_json appends " at line L column C"; the location is shown separately.
    let text = e.to_string();
    let message = match text.rfind(" at line ") {
        Some(cut) => text[..cut].to_owned(),
        None => text,
    };
    format!("the file is not valid JSON: {message}")
}

fn check_format(map: &Map<String, Value>) -> Result<(), ModelError> {
    match map.get("format") {
        Some(Value::String(s)) if s == FORMAT => Ok(()),
        Some(other) => Err(ModelError::single(
            Location::default().with_field("format"),
            format!("format must be \"{FORMAT}\", got {}", describe(other)),
        )),
        None => Err(ModelError::single(
            Location::default().with_field("format"),
            format!("missing field \"format\": a DamperLab model says \"format\": \"{FORMAT}\""),
        )),
    }
}

/// A JSON value in a few words, for messages.
fn describe(value: &Value) -> String {
    match value {
        Value::Null => "null".to_owned(),
        Value::Bool(b) => format!("{b}"),
        Value::Number(n) => format!("the number {}", number_text(n)),
        Value::String(s) => format!("the string {}", compact(&Value::String(s.clone()))),
        Value::Array(_) => "a list".to_owned(),
        Value::Object(_) => "an object".to_owned(),
    }
}

/// Why `value`, given for `field`, is not an `f64`.
fn not_a_number(field: &str, value: &Value) -> String {
    match value {
        // A parsed number is kept as text; only one beyond f64's range fails to read.
        Value::Number(n) => format!(
            "{field} is out of range: {} is beyond the largest number (about 1.8e308)",
            number_text(n)
        ),
        other => format!("{field} must be a number, got {}", describe(other)),
    }
}

/// A key written twice in one object of `json` (text serde_json has read as valid
/// JSON), as a problem at its second place: serde_json keeps the last value without a word,
/// so `"mass": -5, "mass": 10` would open as a valid 10 kg. Each object's keys are told apart
/// by [`crate::model::check::repeats`] (sorted, not compared pairwise: an object of 100 000
/// keys takes n log n).
pub(crate) fn duplicate_key(json: &[u8]) -> Option<ModelError> {
    // The keys of each open object with their positions; `None` for an open list.
    let mut open: Vec<Option<Vec<(String, usize, usize)>>> = Vec::new();
    let mut expect_key = false;
    let (mut line, mut line_start) = (1, 0);
    let mut i = 0;
    while i < json.len() {
        match json[i] {
            b'{' => {
                open.push(Some(Vec::new()));
                expect_key = true;
            }
            b'[' => {
                open.push(None);
                expect_key = false;
            }
            b'}' | b']' => {
                if let Some(Some(keys)) = open.pop() {
                    let names: Vec<&str> = keys.iter().map(|k| k.0.as_str()).collect();
                    let repeated = super::check::repeats(&names);
                    if let Some(k) = repeated.iter().position(|r| *r) {
                        let (key, line, column) = &keys[k];
                        let shown = compact(&Value::String(key.clone()));
                        return Some(ModelError::single(
                            Location {
                                line_column: Some((*line, *column)),
                                ..Location::default()
                            },
                            format!(
                                "{shown} is given twice in one object: only one value can count, so say which"
                            ),
                        ));
                    }
                }
                expect_key = false;
            }
            b',' => expect_key = matches!(open.last(), Some(Some(_))),
            b':' => expect_key = false,
            b'\n' => {
                line += 1;
                line_start = i + 1;
            }
            b'"' => {
                let start = i;
                i += 1;
                while i < json.len() && json[i] != b'"' {
                    // An escape takes the next byte with it (`\"`, `\\`).
                    i += if json[i] == b'\\' { 2 } else { 1 };
                }
                if expect_key && let Some(Some(keys)) = open.last_mut() {
                    let raw = &json[start..(i + 1).min(json.len())];
                    // Escapes (`"m\u0061ss"` is "mass") are read as JSON reads them (as a
                    // Value: the reader's own parser, not another copy of it for a String).
                    let key = match serde_json::from_slice::<Value>(raw) {
                        Ok(Value::String(s)) => s,
                        _ => String::new(),
                    };
                    keys.push((key, line, start - line_start + 1));
                }
            }
            _ => {}
        }
        i += 1;
    }
    None
}

/// A number as written in the file, or in scientific notation (or cut) when it is written
/// with more than 24 characters: a number of 100 000 digits is not echoed whole.
fn number_text(n: &serde_json::Number) -> String {
    let text = n.to_string();
    if text.len() <= 24 {
        return text;
    }
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => format!("{v:e}"),
        // The text is JSON's number syntax: ASCII, so any byte is a boundary.
        _ => format!("{}…", &text[..20]),
    }
}

/// A value as short JSON text (strings longer than 40 characters are cut).
pub(crate) fn compact(value: &Value) -> String {
    let text = value.to_string();
    if text.chars().count() > 40 {
        let cut: String = text.chars().take(37).collect();
        format!("{cut}…")
    } else {
        text
    }
}

/// A field reader over one JSON object: takes fields by name, records problems with the
/// element's location, and finally reports any field it was not asked for.
struct Obj<'m, 'i> {
    map: &'m Map<String, Value>,
    location: Location,
    issues: &'i mut Issues,
}

impl<'m, 'i> Obj<'m, 'i> {
    fn new(map: &'m Map<String, Value>, location: Location, issues: &'i mut Issues) -> Self {
        Obj {
            map,
            location,
            issues,
        }
    }

    fn problem(&mut self, field: &str, message: String) {
        let location = self.location.with_field(field);
        self.issues.push(location, message);
    }

    fn missing(&mut self, field: &str, what: &str) {
        self.problem(field, format!("missing field \"{field}\" ({what})"));
    }

    fn opt_string(&mut self, field: &str) -> Option<String> {
        match self.map.get(field)? {
            Value::String(s) => Some(s.clone()),
            other => {
                let message = format!("{field} must be a string, got {}", describe(other));
                self.problem(field, message);
                None
            }
        }
    }

    fn string(&mut self, field: &str, what: &str) -> Option<String> {
        if !self.map.contains_key(field) {
            self.missing(field, what);
            return None;
        }
        self.opt_string(field)
    }

    fn opt_number(&mut self, field: &str) -> Option<f64> {
        let value = self.map.get(field)?;
        match value.as_f64() {
            Some(x) => Some(x),
            None => {
                let message = not_a_number(field, value);
                self.problem(field, message);
                None
            }
        }
    }

    fn number(&mut self, field: &str, what: &str) -> Option<f64> {
        if !self.map.contains_key(field) {
            self.missing(field, what);
            return None;
        }
        self.opt_number(field)
    }

    /// A whole number ≥ 0, also written as a float (`1000.0`, `1e3`); one beyond any u64
    /// (1e30) is `u64::MAX`, which the check refuses as out of range.
    fn opt_integer(&mut self, field: &str) -> Option<u64> {
        let value = self.map.get(field)?;
        match value.as_u64() {
            Some(x) => Some(x),
            None if value.as_f64().is_some_and(|v| v >= 0.0 && v.fract() == 0.0) => {
                // (`as` saturates: beyond u64 it is u64::MAX.)
                value.as_f64().map(|v| v as u64)
            }
            None => {
                let message = format!(
                    "{field} must be a whole number ≥ 0, got {}",
                    describe(value)
                );
                self.problem(field, message);
                None
            }
        }
    }

    fn opt_point(&mut self, field: &str) -> Option<[f64; 2]> {
        let value = self.map.get(field)?;
        let point = value.as_array().and_then(|a| match a.as_slice() {
            [x, y] => Some([x.as_f64()?, y.as_f64()?]),
            _ => None,
        });
        if point.is_none() {
            let message = format!(
                "{field} must be a point [x, y] in metres, got {}",
                compact(value)
            );
            self.problem(field, message);
        }
        point
    }

    fn point(&mut self, field: &str, what: &str) -> Option<[f64; 2]> {
        if !self.map.contains_key(field) {
            self.missing(field, what);
            return None;
        }
        self.opt_point(field)
    }

    /// A field whose value is one of a few words.
    fn opt_word<T: Copy>(&mut self, field: &str, words: &[(&str, T)]) -> Option<T> {
        let value = self.map.get(field)?;
        let found = value
            .as_str()
            .and_then(|s| words.iter().find(|(w, _)| *w == s));
        match found {
            Some((_, t)) => Some(*t),
            None => {
                let names: Vec<String> = words.iter().map(|(w, _)| format!("\"{w}\"")).collect();
                let message = format!(
                    "{field} must be one of {}, got {}",
                    names.join(", "),
                    compact(value)
                );
                self.problem(field, message);
                None
            }
        }
    }

    /// The list `field`, or none with a problem when it holds more than `limit` entries (which
    /// are then not read one by one).
    fn list(&mut self, field: &str, required: bool, limit: usize) -> Vec<&'m Value> {
        match self.map.get(field) {
            None => {
                if required {
                    self.missing(field, "a list");
                }
                Vec::new()
            }
            Some(Value::Array(items)) if items.len() > limit => {
                let message = super::check::too_many(field, items.len(), limit);
                self.problem(field, message);
                Vec::new()
            }
            Some(Value::Array(items)) => items.iter().collect(),
            Some(other) => {
                let message = format!("{field} must be a list, got {}", describe(other));
                self.problem(field, message);
                Vec::new()
            }
        }
    }

    fn opt_object(&mut self, field: &str) -> Option<&'m Map<String, Value>> {
        match self.map.get(field)? {
            Value::Object(m) => Some(m),
            other => {
                let message = format!("{field} must be an object, got {}", describe(other));
                self.problem(field, message);
                None
            }
        }
    }

    /// Reports every field not in `allowed`. `elsewhere` names fields that belong to a
    /// different kind of the same element, for a more helpful message.
    fn finish_with(self, allowed: &[&str], what: &str, elsewhere: &[(&str, &str)]) {
        let unknown: Vec<&String> = self
            .map
            .keys()
            .filter(|k| !allowed.contains(&k.as_str()))
            .collect();
        for key in unknown {
            let message = match elsewhere.iter().find(|(field, _)| field == key) {
                Some((_, owner)) => format!(
                    "field \"{key}\" belongs to {owner}, not to {what}; {what} has: {}",
                    allowed.join(", ")
                ),
                None => format!(
                    "unknown field \"{key}\"; {what} has: {}",
                    allowed.join(", ")
                ),
            };
            let location = self.location.with_field(key.as_str());
            self.issues.push(location, message);
        }
    }

    fn finish(self, allowed: &[&str], what: &str) {
        self.finish_with(allowed, what, &[]);
    }
}

/// Reads each element of a list with `read`, which returns `None` when the element had issues.
fn read_list<T>(
    items: Vec<&Value>,
    collection: Collection,
    issues: &mut Issues,
    read: fn(&Map<String, Value>, Location, &mut Issues) -> Option<T>,
) -> Vec<T> {
    let mut out = Vec::with_capacity(items.len());
    for (index, item) in items.into_iter().enumerate() {
        let Some(map) = item.as_object() else {
            issues.push(
                Location::element(collection, index, None),
                format!("each entry must be an object, got {}", describe(item)),
            );
            continue;
        };
        let id = map.get("id").and_then(Value::as_str);
        let location = Location::element(collection, index, id);
        let before = issues.count();
        let value = read(map, location, issues);
        if let (Some(v), true) = (value, issues.count() == before) {
            out.push(v);
        }
    }
    out
}

const AXIS_WORDS: [(&str, Axis); 3] = [("x", Axis::X), ("y", Axis::Y), ("rz", Axis::Rz)];
const LINK_KIND_WORDS: [(&str, LinkKind); 2] =
    [("bushing", LinkKind::Bushing), ("coil", LinkKind::Coil)];

fn read_body(
    map: &Map<String, Value>,
    location: Location,
    issues: &mut Issues,
) -> Option<BodyFile> {
    let mut o = Obj::new(map, location, issues);
    let id = o.string("id", "a name for the body");
    let mass = o.number("mass", "kg");
    let inertia = o.opt_number("inertia");
    let position = o.point("position", "the centre of mass [x, y] in metres");
    let shape = read_shape(&mut o);
    let guide = read_guide(&mut o);
    let guide_angle_deg = o.opt_number("guide_angle_deg");
    o.finish(
        &[
            "id",
            "mass",
            "inertia",
            "position",
            "shape",
            "guide",
            "guide_angle_deg",
        ],
        "a body",
    );
    Some(BodyFile {
        id: id?,
        mass: mass?,
        inertia,
        position: position?,
        shape,
        guide,
        guide_angle_deg,
    })
}

fn read_shape(o: &mut Obj<'_, '_>) -> Option<Shape> {
    let value = o.map.get("shape")?;
    let shape = value.as_object().and_then(|m| {
        if m.len() != 1 {
            return None;
        }
        match (m.get("rect"), m.get("circle")) {
            (Some(Value::Array(a)), None) => match a.as_slice() {
                [w, h] => Some(Shape::Rect([w.as_f64()?, h.as_f64()?])),
                _ => None,
            },
            (None, Some(r)) => Some(Shape::Circle(r.as_f64()?)),
            _ => None,
        }
    });
    if shape.is_none() {
        let message = format!(
            "shape must be {{\"rect\": [width, height]}} or {{\"circle\": radius}} in metres, got {}",
            compact(value)
        );
        o.problem("shape", message);
    }
    shape
}

fn read_guide(o: &mut Obj<'_, '_>) -> Option<Vec<Axis>> {
    let value = o.map.get("guide")?;
    let Some(items) = value.as_array() else {
        let message = format!(
            "guide must be a list of the allowed motions, e.g. [\"y\"], got {}",
            describe(value)
        );
        o.problem("guide", message);
        return None;
    };
    let mut axes = Vec::with_capacity(items.len());
    for item in items {
        match item.as_str().and_then(Axis::parse) {
            Some(axis) => axes.push(axis),
            None => {
                let message = format!(
                    "guide: unknown axis {}; the axes are \"x\", \"y\" and \"rz\"",
                    compact(item)
                );
                o.problem("guide", message);
                return None;
            }
        }
    }
    Some(axes)
}

const BUSHING_SPRING: [&str; 9] = [
    "id",
    "kind",
    "from",
    "to",
    "at",
    "angle_deg",
    "kx",
    "ky",
    "kr",
];
const COIL_SPRING: [&str; 7] = ["id", "kind", "from", "to", "from_at", "to_at", "k"];
const BUSHING_DASHPOT: [&str; 9] = [
    "id",
    "kind",
    "from",
    "to",
    "at",
    "angle_deg",
    "cx",
    "cy",
    "cr",
];
const COIL_DASHPOT: [&str; 7] = ["id", "kind", "from", "to", "from_at", "to_at", "c"];

/// The parts a spring and a dashpot share; `names` are its three bushing values and its axial one.
struct LinkParts {
    id: String,
    kind: LinkKind,
    from: String,
    to: String,
    at: Option<[f64; 2]>,
    angle_deg: Option<f64>,
    values: [Option<f64>; 3],
    from_at: Option<[f64; 2]>,
    to_at: Option<[f64; 2]>,
    axial: Option<f64>,
}

fn read_link(
    map: &Map<String, Value>,
    location: Location,
    issues: &mut Issues,
    element: &str,
    fields: (&[&str], &[&str]),
) -> Option<LinkParts> {
    let (bushing_fields, coil_fields) = fields;
    let mut o = Obj::new(map, location, issues);
    let id = o.string("id", "a name");
    let kind = if o.map.contains_key("kind") {
        o.opt_word("kind", &LINK_KIND_WORDS)
    } else {
        o.missing("kind", "\"bushing\" or \"coil\"");
        None
    };
    let from = o.string("from", "a body id or \"ground\"");
    let to = o.string("to", "a body id or \"ground\"");
    let kind = kind?;
    let (allowed, other, other_name) = match kind {
        LinkKind::Bushing => (bushing_fields, coil_fields, format!("a coil {element}")),
        LinkKind::Coil => (coil_fields, bushing_fields, format!("a bushing {element}")),
    };
    let mut parts = LinkParts {
        id: id.unwrap_or_default(),
        kind,
        from: from.unwrap_or_default(),
        to: to.unwrap_or_default(),
        at: None,
        angle_deg: None,
        values: [None; 3],
        from_at: None,
        to_at: None,
        axial: None,
    };
    match kind {
        LinkKind::Bushing => {
            parts.at = o.point("at", "the bushing's point [x, y] in metres");
            parts.angle_deg = o.opt_number("angle_deg");
            for (slot, name) in parts.values.iter_mut().zip(&bushing_fields[6..9]) {
                *slot = o.opt_number(name);
            }
        }
        LinkKind::Coil => {
            parts.from_at = o.point("from_at", "the end on `from`, [x, y] in metres");
            parts.to_at = o.point("to_at", "the end on `to`, [x, y] in metres");
            parts.axial = o.number(coil_fields[6], "the axial value");
        }
    }
    let elsewhere: Vec<(&str, &str)> = other
        .iter()
        .filter(|f| !allowed.contains(f))
        .map(|f| (*f, other_name.as_str()))
        .collect();
    let what = format!("a {} {element}", kind.name());
    o.finish_with(allowed, &what, &elsewhere);
    Some(parts)
}

fn read_spring(
    map: &Map<String, Value>,
    location: Location,
    issues: &mut Issues,
) -> Option<SpringFile> {
    let p = read_link(
        map,
        location,
        issues,
        "spring",
        (&BUSHING_SPRING, &COIL_SPRING),
    )?;
    Some(SpringFile {
        id: p.id,
        kind: p.kind,
        from: p.from,
        to: p.to,
        at: p.at,
        angle_deg: p.angle_deg,
        kx: p.values[0],
        ky: p.values[1],
        kr: p.values[2],
        from_at: p.from_at,
        to_at: p.to_at,
        k: p.axial,
    })
}

fn read_dashpot(
    map: &Map<String, Value>,
    location: Location,
    issues: &mut Issues,
) -> Option<DashpotFile> {
    let p = read_link(
        map,
        location,
        issues,
        "dashpot",
        (&BUSHING_DASHPOT, &COIL_DASHPOT),
    )?;
    Some(DashpotFile {
        id: p.id,
        kind: p.kind,
        from: p.from,
        to: p.to,
        at: p.at,
        angle_deg: p.angle_deg,
        cx: p.values[0],
        cy: p.values[1],
        cr: p.values[2],
        from_at: p.from_at,
        to_at: p.to_at,
        c: p.axial,
    })
}

fn read_rayleigh(map: &Map<String, Value>, issues: &mut Issues) -> RayleighFile {
    let mut o = Obj::new(map, Location::section("rayleigh"), issues);
    let alpha = o.opt_number("alpha");
    let beta = o.opt_number("beta");
    o.finish(&["alpha", "beta"], "rayleigh");
    RayleighFile { alpha, beta }
}

const LOAD_KIND_WORDS: [(&str, LoadKind); 4] = [
    ("force", LoadKind::Force),
    ("unbalance_pair", LoadKind::UnbalancePair),
    ("unbalance", LoadKind::Unbalance),
    ("periodic", LoadKind::Periodic),
];

/// Fields each kind of load has, after `id`, `kind`, `body`, `at`.
fn load_fields(kind: LoadKind) -> &'static [&'static str] {
    match kind {
        LoadKind::Force => &["fx", "fy", "mz", "phase_deg"],
        LoadKind::UnbalancePair => &["mass", "eccentricity", "direction_deg", "phase_deg"],
        LoadKind::Unbalance => &["mass", "eccentricity", "spin", "phase_deg"],
        LoadKind::Periodic => &["base_hz", "harmonics"],
    }
}

fn read_load(
    map: &Map<String, Value>,
    location: Location,
    issues: &mut Issues,
) -> Option<LoadFile> {
    let mut o = Obj::new(map, location, issues);
    let id = o.string("id", "a name");
    let kind = if o.map.contains_key("kind") {
        o.opt_word("kind", &LOAD_KIND_WORDS)
    } else {
        o.missing(
            "kind",
            "\"force\", \"unbalance_pair\", \"unbalance\" or \"periodic\"",
        );
        None
    };
    let body = o.string("body", "the id of the body it acts on");
    let at = o.opt_point("at");
    let kind = kind?;
    let mut load = LoadFile::new(&id.unwrap_or_default(), kind, &body.unwrap_or_default());
    load.at = at;
    match kind {
        LoadKind::Force => {
            load.fx = o.opt_number("fx");
            load.fy = o.opt_number("fy");
            load.mz = o.opt_number("mz");
            load.phase_deg = o.opt_number("phase_deg");
        }
        LoadKind::UnbalancePair | LoadKind::Unbalance => {
            load.mass = o.number("mass", "kg, each");
            load.eccentricity = o.number("eccentricity", "the radius of the mass, m");
            load.phase_deg = o.opt_number("phase_deg");
            if kind == LoadKind::UnbalancePair {
                load.direction_deg = o.opt_number("direction_deg");
            } else {
                load.spin = o.opt_word("spin", &[("ccw", Spin::Ccw), ("cw", Spin::Cw)]);
            }
        }
        LoadKind::Periodic => {
            load.base_hz = o.number("base_hz", "the base frequency, Hz");
            let terms = o.list("harmonics", true, MAX_HARMONICS);
            let mut harmonics = Vec::with_capacity(terms.len());
            for (i, term) in terms.into_iter().enumerate() {
                let field = format!("harmonics[{i}]");
                let Some(m) = term.as_object() else {
                    o.problem(
                        &field,
                        format!("{field} must be an object, got {}", describe(term)),
                    );
                    continue;
                };
                if let Some(h) = read_harmonic(m, &field, &mut o) {
                    harmonics.push(h);
                }
            }
            load.harmonics = Some(harmonics);
        }
    }
    let mut allowed = vec!["id", "kind", "body", "at"];
    allowed.extend_from_slice(load_fields(kind));
    let mut elsewhere = Vec::new();
    for other in LOAD_KIND_WORDS
        .iter()
        .map(|(_, k)| *k)
        .filter(|k| *k != kind)
    {
        for field in load_fields(other) {
            if !allowed.contains(field) && !elsewhere.iter().any(|(f, _)| f == field) {
                elsewhere.push((*field, load_owner(other)));
            }
        }
    }
    let what = format!("a load of kind \"{}\"", kind.name());
    o.finish_with(&allowed, &what, &elsewhere);
    Some(load)
}

fn load_owner(kind: LoadKind) -> &'static str {
    match kind {
        LoadKind::Force => "a force load",
        LoadKind::UnbalancePair => "an unbalance_pair load",
        LoadKind::Unbalance => "an unbalance load",
        LoadKind::Periodic => "a periodic load",
    }
}

fn read_harmonic(m: &Map<String, Value>, field: &str, o: &mut Obj<'_, '_>) -> Option<HarmonicFile> {
    let mut get = |name: &str| -> Result<Option<f64>, ()> {
        match m.get(name) {
            None => Ok(None),
            Some(v) => match v.as_f64() {
                Some(x) => Ok(Some(x)),
                None => {
                    o.problem(field, not_a_number(&format!("{field}.{name}"), v));
                    Err(())
                }
            },
        }
    };
    let fx = get("fx");
    let fy = get("fy");
    let mz = get("mz");
    let phase_deg = get("phase_deg");
    let order = match m.get("order") {
        Some(v) => match v.as_u64().and_then(|n| u32::try_from(n).ok()) {
            Some(n) => Some(n),
            // A whole number written as a float (`2.0`) is that order; one beyond u32 is
            // u32::MAX (`as` saturates), out of the check's range, as a large one is.
            None if v.as_f64().is_some_and(|x| x >= 0.0 && x.fract() == 0.0) => {
                v.as_f64().map(|x| x as u32)
            }
            None => {
                o.problem(
                    field,
                    format!(
                        "{field}.order must be a whole number ≥ 0, got {}",
                        describe(v)
                    ),
                );
                None
            }
        },
        None => {
            o.problem(field, format!("{field}: missing field \"order\" (0 for the static part, 1, 2, … for harmonics)"));
            None
        }
    };
    for key in m.keys() {
        if !["order", "fx", "fy", "mz", "phase_deg"].contains(&key.as_str()) {
            o.problem(
                field,
                format!(
                    "{field}: unknown field \"{key}\"; a harmonic has: order, fx, fy, mz, phase_deg"
                ),
            );
        }
    }
    Some(HarmonicFile {
        order: order?,
        fx: fx.ok()?,
        fy: fy.ok()?,
        mz: mz.ok()?,
        phase_deg: phase_deg.ok()?,
    })
}

fn read_analysis(map: &Map<String, Value>, issues: &mut Issues) -> AnalysisFile {
    let mut o = Obj::new(map, Location::section("analysis"), issues);
    let f_min_hz = o.opt_number("f_min_hz");
    let f_max_hz = o.opt_number("f_max_hz");
    let points = o.opt_integer("points");
    let spacing = o.opt_word(
        "spacing",
        &[("linear", Spacing::Linear), ("log", Spacing::Log)],
    );
    let excitation_hz = o.opt_number("excitation_hz");
    let outputs = o.list("outputs", false, MAX_OUTPUTS);
    o.finish(
        &[
            "f_min_hz",
            "f_max_hz",
            "points",
            "spacing",
            "excitation_hz",
            "outputs",
        ],
        "analysis",
    );
    let outputs = read_list(outputs, Collection::Outputs, issues, read_output);
    AnalysisFile {
        f_min_hz,
        f_max_hz,
        points,
        spacing,
        excitation_hz,
        outputs,
    }
}

fn read_output(
    map: &Map<String, Value>,
    location: Location,
    issues: &mut Issues,
) -> Option<OutputFile> {
    let mut o = Obj::new(map, location, issues);
    let body = o.string("body", "the id of a body");
    let at = o.opt_point("at");
    let axis = if o.map.contains_key("axis") {
        o.opt_word("axis", &AXIS_WORDS)
    } else {
        o.missing("axis", "\"x\", \"y\" or \"rz\"");
        None
    };
    let label = o.opt_string("label");
    o.finish(&["body", "at", "axis", "label"], "an output");
    Some(OutputFile {
        body: body?,
        at,
        axis: axis?,
        label,
    })
}

//! The editable fields of each model element, as the page shows them: one table per element
//! kind (bodies, springs and dashpots, loads, outputs, the model's sections), each entry
//! holding a field's key, label, unit, when it applies, how its value is read and how a typed
//! value is written back. Showing a field and applying an edit to it go through the same entry,
//! so they cannot disagree.
//!
//! Keys are the file's field names; coordinates are `position.x`, `at.y`, `from_at.x`…;
//! `id` renames the element and updates every reference to it. A typed number may also be
//! relative to the current value: `×1.2` (or `x1.2`, `*1.2`), `/2`, `+20 %`, `−10 %`.

mod body;
mod link;
mod load;
mod sections;

use crate::model::{Model, ModelFile};

use super::target::Target;

/// How a field is typed.
#[derive(Clone, Debug, PartialEq)]
pub enum Input {
    Number,
    Text,
    /// One of a few values: `(value, label)`.
    Choice(Vec<(String, String)>),
    /// A checkbox.
    Flag,
}

/// A field's current value.
#[derive(Clone, Debug, PartialEq)]
pub enum Shown {
    Number(f64),
    Text(String),
    Choice(String),
    Flag(bool),
}

impl Shown {
    /// The value as a field shows it; numbers in Rust's shortest round-trip form, with an
    /// exponent when they are large or small ("1e12" for a bolted joint, not thirteen digits).
    pub fn text(&self) -> String {
        match self {
            Shown::Number(v) if *v != 0.0 && !(1e-4..1e6).contains(&v.abs()) => format!("{v:e}"),
            Shown::Number(v) => format!("{v}"),
            Shown::Text(s) | Shown::Choice(s) => s.clone(),
            Shown::Flag(b) => b.to_string(),
        }
    }

    pub fn number(&self) -> Option<f64> {
        match self {
            Shown::Number(v) => Some(*v),
            _ => None,
        }
    }
}

/// One editable field as shown.
#[derive(Clone, Debug, PartialEq)]
pub struct FieldSpec {
    /// The field's name in the file (`mass`, `at.x`, `harmonics.0.fy`…).
    pub key: String,
    pub label: String,
    pub unit: &'static str,
    pub input: Input,
    pub value: Shown,
    /// Shown as derived (an inertia computed from the shape), not given in the file.
    pub derived: bool,
}

/// What a field's reader and writer may look at besides the element: the checked model (for
/// derived values and defaults), the file (for the list of bodies) and the element's index.
pub(crate) struct Ctx<'a> {
    pub model: &'a Model,
    pub file: &'a ModelFile,
    pub index: usize,
}

/// How a field is read and written.
pub(crate) enum Access<T: 'static> {
    Number {
        get: fn(&T, &Ctx) -> f64,
        set: fn(&mut T, f64, &Ctx),
    },
    Text {
        get: fn(&T) -> String,
        set: fn(&mut T, &str),
    },
    Choice {
        options: fn(&Ctx) -> Vec<(String, String)>,
        get: fn(&T) -> String,
        set: fn(&mut T, &str, &Ctx) -> Result<(), String>,
    },
    Flag {
        get: fn(&T) -> bool,
        set: fn(&mut T, bool, &Ctx),
    },
}

/// One entry of an element kind's table.
pub(crate) struct Field<T: 'static> {
    pub key: &'static str,
    pub label: &'static str,
    pub unit: &'static str,
    /// Whether the field belongs to this element (a bushing's `kx`, a coil's `k`…).
    pub applies: fn(&T) -> bool,
    /// Whether the shown value is derived rather than given.
    pub derived: fn(&T) -> bool,
    pub access: Access<T>,
}

pub(crate) fn always<T>(_: &T) -> bool {
    true
}

pub(crate) fn never<T>(_: &T) -> bool {
    false
}

impl<T> Field<T> {
    fn spec(&self, element: &T, ctx: &Ctx) -> FieldSpec {
        let (input, value) = match &self.access {
            Access::Number { get, .. } => (Input::Number, Shown::Number(get(element, ctx))),
            Access::Text { get, .. } => (Input::Text, Shown::Text(get(element))),
            Access::Choice { options, get, .. } => {
                (Input::Choice(options(ctx)), Shown::Choice(get(element)))
            }
            Access::Flag { get, .. } => (Input::Flag, Shown::Flag(get(element))),
        };
        FieldSpec {
            key: self.key.to_owned(),
            label: self.label.to_owned(),
            unit: self.unit,
            input,
            value,
            derived: (self.derived)(element),
        }
    }

    fn write(&self, element: &mut T, text: &str, ctx: &Ctx) -> Result<(), String> {
        match &self.access {
            Access::Number { get, set } => {
                let value = parse_value(text, get(element, ctx))?;
                set(element, value, ctx);
            }
            Access::Text { set, .. } => set(element, text),
            Access::Choice { options, set, .. } => {
                if !options(ctx).iter().any(|(v, _)| v == text) {
                    let names: Vec<String> = options(ctx)
                        .into_iter()
                        .map(|(v, _)| format!("“{v}”"))
                        .collect();
                    return Err(format!(
                        "{} must be one of {}, got “{text}”",
                        self.label,
                        names.join(", ")
                    ));
                }
                set(element, text, ctx)?;
            }
            Access::Flag { set, .. } => {
                let on = match text {
                    "true" | "on" | "1" => true,
                    "false" | "off" | "0" => false,
                    _ => return Err(format!("{} is on or off, got “{text}”", self.label)),
                };
                set(element, on, ctx);
            }
        }
        Ok(())
    }
}

fn specs_of<T>(table: &[Field<T>], element: &T, ctx: &Ctx) -> Vec<FieldSpec> {
    table
        .iter()
        .filter(|f| (f.applies)(element))
        .map(|f| f.spec(element, ctx))
        .collect()
}

fn write_to<T>(
    table: &[Field<T>],
    element: &mut T,
    key: &str,
    text: &str,
    ctx: &Ctx,
) -> Result<(), String> {
    match table.iter().find(|f| f.key == key && (f.applies)(element)) {
        Some(f) => f.write(element, text, ctx),
        None => Err(format!("no field “{key}” here")),
    }
}

fn id_spec(id: &str) -> FieldSpec {
    FieldSpec {
        key: "id".to_owned(),
        label: "name (id)".to_owned(),
        unit: "",
        input: Input::Text,
        value: Shown::Text(id.to_owned()),
        derived: false,
    }
}

/// The element's title: its kind and id.
pub fn title(file: &ModelFile, target: Target) -> Option<String> {
    Some(match target {
        Target::Body(i) => format!("Body “{}”", file.bodies.get(i)?.id),
        Target::Spring(i) => {
            let s = file.springs.get(i)?;
            match s.kind {
                crate::model::LinkKind::Bushing => format!("Bushing “{}”", s.id),
                crate::model::LinkKind::Coil => format!("Coil spring “{}”", s.id),
            }
        }
        Target::Dashpot(i) => {
            let d = file.dashpots.get(i)?;
            match d.kind {
                crate::model::LinkKind::Bushing => format!("Bushing dashpot “{}”", d.id),
                crate::model::LinkKind::Coil => format!("Dashpot “{}”", d.id),
            }
        }
        Target::Load(i) => {
            let l = file.loads.get(i)?;
            format!("Load “{}” ({})", l.id, l.kind.name().replace('_', " "))
        }
        Target::Output(i) => format!("Output “{}”", Target::Output(i).id(file)?),
        Target::Model => "Model".to_owned(),
        Target::Rayleigh => "Rayleigh damping C = αM + βK".to_owned(),
        Target::Analysis => "Frequency range".to_owned(),
    })
}

/// The editable fields of a target, in panel order. `model` is the checked form of `file`.
pub fn field_specs(file: &ModelFile, model: &Model, target: Target) -> Vec<FieldSpec> {
    let ctx = |index| Ctx { model, file, index };
    let with_id = |id: &str, mut rest: Vec<FieldSpec>| {
        rest.insert(0, id_spec(id));
        rest
    };
    match target {
        Target::Body(i) => file.bodies.get(i).map_or_else(Vec::new, |b| {
            with_id(&b.id, specs_of(body::FIELDS, b, &ctx(i)))
        }),
        Target::Spring(i) => file.springs.get(i).map_or_else(Vec::new, |s| {
            with_id(&s.id, specs_of(link::SPRING_FIELDS, s, &ctx(i)))
        }),
        Target::Dashpot(i) => file.dashpots.get(i).map_or_else(Vec::new, |d| {
            with_id(&d.id, specs_of(link::DASHPOT_FIELDS, d, &ctx(i)))
        }),
        Target::Load(i) => file.loads.get(i).map_or_else(Vec::new, |l| {
            let mut out = with_id(&l.id, specs_of(load::FIELDS, l, &ctx(i)));
            out.extend(load::harmonic_specs(l));
            out
        }),
        Target::Output(i) => file
            .analysis
            .as_ref()
            .and_then(|a| a.outputs.get(i))
            .map_or_else(Vec::new, |o| specs_of(sections::OUTPUT_FIELDS, o, &ctx(i))),
        Target::Model => specs_of(sections::MODEL_FIELDS, file, &ctx(0)),
        Target::Rayleigh => {
            let r = file.rayleigh.unwrap_or(crate::model::RayleighFile {
                alpha: None,
                beta: None,
            });
            specs_of(sections::RAYLEIGH_FIELDS, &r, &ctx(0))
        }
        Target::Analysis => {
            let a = file.analysis.clone().unwrap_or_default();
            specs_of(sections::ANALYSIS_FIELDS, &a, &ctx(0))
        }
    }
}

/// Writes the typed `text` into field `key` of `target`. `Err` when the target or key does not
/// exist or the text cannot be read; the caller checks the resulting model.
pub fn apply(
    file: &mut ModelFile,
    model: &Model,
    target: Target,
    key: &str,
    text: &str,
) -> Result<(), String> {
    if key == "id" {
        return super::edit::rename(file, target, text);
    }
    let snapshot = file.clone();
    let ctx = |index| Ctx {
        model,
        file: &snapshot,
        index,
    };
    match target {
        Target::Body(i) => {
            let b = file.bodies.get_mut(i).ok_or("no such body")?;
            write_to(body::FIELDS, b, key, text, &ctx(i))
        }
        Target::Spring(i) => {
            let s = file.springs.get_mut(i).ok_or("no such spring")?;
            write_to(link::SPRING_FIELDS, s, key, text, &ctx(i))
        }
        Target::Dashpot(i) => {
            let d = file.dashpots.get_mut(i).ok_or("no such dashpot")?;
            write_to(link::DASHPOT_FIELDS, d, key, text, &ctx(i))
        }
        Target::Load(i) => {
            let l = file.loads.get_mut(i).ok_or("no such load")?;
            if key.starts_with("harmonics.") {
                return load::write_harmonic(l, key, text);
            }
            write_to(load::FIELDS, l, key, text, &ctx(i))
        }
        Target::Output(i) => {
            let o = file
                .analysis
                .as_mut()
                .and_then(|a| a.outputs.get_mut(i))
                .ok_or("no such output")?;
            write_to(sections::OUTPUT_FIELDS, o, key, text, &ctx(i))?;
            let changed = o.clone();
            let outputs = file.analysis.as_ref().map_or(&[][..], |a| &a.outputs[..]);
            super::edit::shown_already(outputs, &changed, Some(i))
        }
        Target::Model => write_to(sections::MODEL_FIELDS, file, key, text, &ctx(0)),
        Target::Rayleigh => {
            let r = file.rayleigh.get_or_insert(crate::model::RayleighFile {
                alpha: None,
                beta: None,
            });
            write_to(sections::RAYLEIGH_FIELDS, r, key, text, &ctx(0))
        }
        Target::Analysis => {
            let a = file.analysis.get_or_insert_with(Default::default);
            write_to(sections::ANALYSIS_FIELDS, a, key, text, &ctx(0))
        }
    }
}

/// Sets one coordinate of an optional point, keeping the other (`fallback` when it was unset).
pub(crate) fn set_coordinate(
    p: &mut Option<[f64; 2]>,
    axis: usize,
    value: f64,
    fallback: [f64; 2],
) {
    let mut q = p.unwrap_or(fallback);
    q[axis] = value;
    *p = Some(q);
}

/// Reads a number as a student may type it: spaces around it are ignored, a minus sign `−`
/// is a minus, and a decimal comma is accepted when there is no point (`1,5` is 1.5) — but not
/// where it reads as a thousands separator (`1,000`, `12,500`), which is refused rather than
/// taken as 1 or 12.5.
pub fn parse_number(text: &str) -> Result<f64, String> {
    let t = text.trim();
    if t.is_empty() {
        return Err("enter a number".to_owned());
    }
    let t_minus = t.replace('−', "-");
    if let Some((whole, fraction)) = t_minus.split_once(',') {
        let digits = whole.trim_start_matches(['+', '-']);
        if !t.contains('.')
            && fraction.len() == 3
            && fraction.bytes().all(|b| b.is_ascii_digit())
            && (1..=3).contains(&digits.len())
            && digits.bytes().all(|b| b.is_ascii_digit())
            && !digits.starts_with('0')
        {
            return Err(format!(
                "\"{t}\": write a thousand without a separator (1000), and a decimal with a point \
                 (1.5)"
            ));
        }
    }
    let normalised = if t_minus.contains(',') && !t_minus.contains('.') {
        t_minus.replacen(',', ".", 1)
    } else {
        t_minus
    };
    // Rust reads "nan", "inf" and "infinity" as numbers; a student's field does not.
    let lower = normalised
        .trim_start_matches(['+', '-'])
        .to_ascii_lowercase();
    if lower.starts_with("nan") || lower.starts_with("inf") {
        return Err(format!("\"{t}\" is not a number"));
    }
    match normalised.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(format!("\"{t}\" is too large")),
        Err(_) => Err(format!("\"{t}\" is not a number")),
    }
}

/// Reads a typed value that may be relative to `current`: a plain number, or `×1.2`, `x1.2`,
/// `*1.2`, `/2`, `÷2`, `+20 %`, `-10%` (also with a minus sign `−`). A relative value is
/// rounded to 12 significant digits, so that ×1.2 of 12 is 14.4, not 14.399999999999999.
pub fn parse_value(text: &str, current: f64) -> Result<f64, String> {
    let t = text.trim();
    let relative = |v: f64| {
        if !current.is_finite() {
            Err(format!(
                "\"{t}\" changes a value, and there is none yet: type the number itself"
            ))
        } else if !v.is_finite() {
            Err(format!("\"{t}\" gives a value that is too large"))
        } else if current == 0.0 {
            Err(format!(
                "\"{t}\" changes the value by a factor, and it is 0: type the number itself"
            ))
        } else {
            Ok(crate::doc::edit::round_sig(v, 12))
        }
    };
    // The factor of a relative value, with the whole of what was typed in its message.
    let factor = |rest: &str| {
        parse_number(rest)
            .map_err(|_| format!("\"{t}\" is not a number, nor a change such as ×1.2, /2 or +20 %"))
    };
    let mut chars = t.chars();
    let first = chars.next();
    let rest: &str = chars.as_str();
    match first {
        Some('×' | '*' | 'x' | 'X') if !rest.trim().is_empty() => {
            return relative(current * factor(rest)?);
        }
        Some('/' | '÷') if !rest.trim().is_empty() => {
            let d = factor(rest)?;
            if d == 0.0 {
                return Err(format!("\"{t}\" divides by zero"));
            }
            return relative(current / d);
        }
        _ => {}
    }
    if let Some(body) = t.strip_suffix('%') {
        let body = body.trim().replace('−', "-");
        if body.starts_with('+') || body.starts_with('-') {
            let percent = factor(&body)?;
            return relative(current * (1.0 + percent / 100.0));
        }
        return Err(format!(
            "\"{t}\": write a change in percent with its sign, e.g. +20 % or -10 %"
        ));
    }
    parse_number(t)
}

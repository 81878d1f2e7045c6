//! The page's state: one document (the model file, always valid) and the view settings, changed
//! only by [`Action`]s through [`AppState::apply`] — a pure function, so undo, share links and
//! tests come cheap. Results (modes, responses) are never stored here: the UI derives them from
//! the document, keyed on its `revision`.
//!
//! Every edit passes the same gate as a file: the edited file must pass [`Model::check`], or
//! the edit is refused with the checker's message next to the field, and the last valid model
//! keeps running.

pub mod fields;

use std::rc::Rc;

use crate::catalog;
use crate::model::{Axis, Model, ModelError, ModelFile, OutputFile, Probe};
use crate::solver::Quantity;

pub use fields::{FieldSpec, Target};

/// Where the document came from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Source {
    Builtin(String),
    File(String),
}

/// What the model view animates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Animation {
    /// The selected natural mode.
    Mode,
    /// The steady forced response at the excitation frequency (the operating deflection shape).
    Forced,
}

/// A refused edit: shown next to its field, with the text as typed, until the next edit.
#[derive(Clone, Debug, PartialEq)]
pub struct EditError {
    pub target: Target,
    pub key: String,
    pub text: String,
    pub message: String,
}

/// View settings: everything on the page that is not the model.
#[derive(Clone, Debug, PartialEq)]
pub struct View {
    /// Selected mode, 0-based.
    pub mode: usize,
    pub animation: Animation,
    pub playing: bool,
    /// Animation amplitude, 0 to 1 of the largest shown displacement.
    pub amplitude: f64,
    /// Excitation frequency of the chart cursor and the forced-response animation (Hz).
    pub excitation_hz: f64,
    pub quantity: Quantity,
    /// Logarithmic amplitude axis (else linear).
    pub log_scale: bool,
    /// Outputs hidden from the chart, by index in [`chart_probes`].
    pub hidden: Vec<usize>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct AppState {
    /// The document: always a valid model.
    pub file: Rc<ModelFile>,
    /// Bumped by every change of `file`, so derived results know when to recompute.
    pub revision: u64,
    /// Bumped when another model is opened (not by edits): the view fits a new model.
    pub document: u64,
    pub source: Source,
    pub selection: Option<Target>,
    pub edit_error: Option<EditError>,
    /// A message about the last file or link that could not be opened.
    pub notice: Option<String>,
    pub view: View,
}

/// Everything that can happen to the state.
#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    OpenBuiltin(String),
    /// Open a model from text (a file the user chose); `name` is shown as its source.
    OpenText {
        name: String,
        text: String,
    },
    /// Set field `key` of `target` to the typed `text`.
    Edit {
        target: Target,
        key: String,
        text: String,
    },
    AddOutput {
        body: usize,
        at: Option<[f64; 2]>,
        axis: Axis,
    },
    RemoveOutput(usize),
    Select(Option<Target>),
    SelectMode(usize),
    SetAnimation(Animation),
    SetPlaying(bool),
    SetAmplitude(f64),
    SetExcitation(f64),
    SetQuantity(Quantity),
    SetLogScale(bool),
    ToggleOutput(usize),
    DismissNotice,
}

impl AppState {
    /// The state a first visit opens on: the default built-in model.
    pub fn initial() -> AppState {
        // (`unreachable!` rather than `expect`, which would link the error's Debug into the page.)
        let Ok((file, model)) = catalog::load(catalog::DEFAULT) else {
            unreachable!("the built-in models are valid")
        };
        AppState::with_model(
            file,
            &model,
            Source::Builtin(catalog::DEFAULT.to_owned()),
            0,
            0,
        )
    }

    fn with_model(
        file: ModelFile,
        model: &Model,
        source: Source,
        revision: u64,
        document: u64,
    ) -> AppState {
        AppState {
            view: default_view(model),
            file: Rc::new(file),
            revision,
            document,
            source,
            selection: None,
            edit_error: None,
            notice: None,
        }
    }

    /// The checked model of the document (it always checks).
    pub fn model(&self) -> Model {
        match Model::check(&self.file) {
            Ok(model) => model,
            Err(_) => unreachable!("the document is always valid"),
        }
    }

    /// The state after `action`, or `None` when nothing changes (so that the page need not
    /// re-render).
    pub fn apply(&self, action: Action) -> Option<AppState> {
        let mut next = self.clone();
        match action {
            Action::OpenBuiltin(slug) => match catalog::load(&slug) {
                Ok((file, model)) => return Some(self.opened(file, &model, Source::Builtin(slug))),
                Err(e) => {
                    next.notice = Some(format!("Cannot open the built-in model “{slug}”: {e}"))
                }
            },
            Action::OpenText { name, text } => match Model::from_json(&text) {
                Ok((file, model)) => return Some(self.opened(file, &model, Source::File(name))),
                Err(e) => {
                    next.notice = Some(format!(
                        "“{name}” was not opened — the current model is kept. {}",
                        describe_error(&e)
                    ));
                }
            },
            Action::Edit { target, key, text } => return Some(self.edited(target, key, text)),
            Action::AddOutput { body, at, axis } => {
                let b = self.file.bodies.get(body)?;
                let output = OutputFile {
                    body: b.id.clone(),
                    at,
                    axis,
                    label: None,
                };
                let mut file = (*self.file).clone();
                let analysis = file.analysis.get_or_insert_with(Default::default);
                if analysis.outputs.contains(&output) {
                    return None;
                }
                analysis.outputs.push(output);
                let model = Model::check(&file).ok()?;
                return Some(self.replaced(file, &model));
            }
            Action::RemoveOutput(i) => {
                let mut file = (*self.file).clone();
                let outputs = &mut file.analysis.as_mut()?.outputs;
                if i >= outputs.len() {
                    return None;
                }
                outputs.remove(i);
                let model = Model::check(&file).ok()?;
                let mut next = self.replaced(file, &model);
                next.view.hidden = self
                    .view
                    .hidden
                    .iter()
                    .filter(|&&h| h != i)
                    .map(|&h| if h > i { h - 1 } else { h })
                    .collect();
                return Some(next);
            }
            Action::Select(target) => next.selection = target,
            Action::SelectMode(i) => next.view.mode = i,
            Action::SetAnimation(a) => next.view.animation = a,
            Action::SetPlaying(p) => next.view.playing = p,
            Action::SetAmplitude(a) => {
                next.view.amplitude = if a.is_finite() {
                    a.clamp(0.0, 1.0)
                } else {
                    return None;
                }
            }
            Action::SetExcitation(f) => {
                if !f.is_finite() {
                    return None;
                }
                let sweep = Model::check(&self.file).map(|m| m.sweep).ok()?;
                next.view.excitation_hz = f.clamp(sweep.f_min_hz, sweep.f_max_hz);
            }
            Action::SetQuantity(q) => next.view.quantity = q,
            Action::SetLogScale(l) => next.view.log_scale = l,
            Action::ToggleOutput(i) => match next.view.hidden.iter().position(|&h| h == i) {
                Some(k) => {
                    next.view.hidden.remove(k);
                }
                None => next.view.hidden.push(i),
            },
            Action::DismissNotice => next.notice = None,
        }
        (next != *self).then_some(next)
    }

    fn opened(&self, file: ModelFile, model: &Model, source: Source) -> AppState {
        AppState::with_model(file, model, source, self.revision + 1, self.document + 1)
    }

    /// The state with a new document, `model` being its checked form; view settings that
    /// depend on the model are brought back into range.
    fn replaced(&self, file: ModelFile, model: &Model) -> AppState {
        let mut next = self.clone();
        next.file = Rc::new(file);
        next.revision += 1;
        next.edit_error = None;
        let s = model.sweep;
        next.view.excitation_hz = next.view.excitation_hz.clamp(s.f_min_hz, s.f_max_hz);
        let dofs: usize = model
            .bodies
            .iter()
            .map(|b| b.free.iter().filter(|&&f| f).count())
            .sum();
        next.view.mode = next.view.mode.min(dofs.saturating_sub(1));
        next
    }

    fn edited(&self, target: Target, key: String, text: String) -> AppState {
        let refuse = |message: String| {
            let mut next = self.clone();
            next.edit_error = Some(EditError {
                target,
                key: key.clone(),
                text: text.clone(),
                message,
            });
            next
        };
        let value = match fields::parse_number(&text) {
            Ok(v) => v,
            Err(message) => return refuse(message),
        };
        let model = self.model();
        let mut file = (*self.file).clone();
        if let Err(message) = fields::apply(&mut file, &model, target, &key, value) {
            return refuse(message);
        }
        if file == *self.file {
            let mut next = self.clone();
            next.edit_error = None;
            return next;
        }
        match Model::check(&file) {
            Ok(model) => self.replaced(file, &model),
            Err(e) => refuse(message_for(&e, target, &key)),
        }
    }
}

/// The message to show next to field `key` of `target`: the issue about that field if the
/// checker found one, else the first issue with its location.
pub fn message_for(e: &ModelError, target: Target, key: &str) -> String {
    let field = key.split('.').next().unwrap_or(key);
    let here = |issue: &&crate::model::Issue| {
        let l = &issue.location;
        let same_place = match (target.collection(), &l.element, target.section()) {
            (Some((c, i)), Some((c2, i2, _)), _) => c == *c2 && i == *i2,
            (None, None, Some(s)) => l.section == Some(s),
            _ => false,
        };
        same_place && l.field.as_deref().is_some_and(|f| f == field || f == key)
    };
    match e.issues.iter().find(here) {
        Some(issue) => issue.message.clone(),
        None => e.first().to_string(),
    }
}

/// A model error in one line for a notice: the first issue, and how many more.
fn describe_error(e: &ModelError) -> String {
    match e.issues.len() {
        1 => e.first().to_string(),
        n => format!(
            "{} (and {} more problem{})",
            e.first(),
            n - 1,
            if n == 2 { "" } else { "s" }
        ),
    }
}

fn default_view(model: &Model) -> View {
    let s = model.sweep;
    let excitation_hz = model
        .excitation_hz
        .or_else(|| first_mode_hz(model).filter(|f| *f >= s.f_min_hz && *f <= s.f_max_hz))
        .unwrap_or(0.5 * (s.f_min_hz + s.f_max_hz))
        .clamp(s.f_min_hz, s.f_max_hz);
    View {
        mode: 0,
        animation: Animation::Mode,
        playing: true,
        amplitude: 0.5,
        excitation_hz,
        quantity: Quantity::Displacement,
        log_scale: true,
        hidden: Vec::new(),
    }
}

fn first_mode_hz(model: &Model) -> Option<f64> {
    let analysis = crate::solver::Analysis::new(model).ok()?;
    (0..analysis.modes.len())
        .find(|&i| !analysis.modes.rigid[i])
        .map(|i| analysis.modes.frequency_hz(i))
}

/// The outputs the chart shows: the model's own, or when it has none, every motion of its
/// first body at the centre.
pub fn chart_probes(model: &Model) -> Vec<Probe> {
    if !model.outputs.is_empty() {
        return model.outputs.clone();
    }
    let Some(b) = model.bodies.first() else {
        return Vec::new();
    };
    let turned = b.guide_angle != 0.0;
    Axis::ALL
        .into_iter()
        .filter(|a| {
            if turned {
                *a == Axis::Rz || b.free[0] || b.free[1]
            } else {
                b.free[a.index()]
            }
        })
        .map(|axis| Probe {
            body: 0,
            at: b.centre,
            axis,
            label: format!("{}.{}", b.id, axis.name()),
        })
        .collect()
}

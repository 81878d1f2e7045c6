//! The page's state: one document (the model file, always valid) with its undo history, the
//! view settings and the editor's tool, changed only by [`Action`]s through
//! [`AppState::apply`] — a pure function, so undo, autosave, share links and tests come cheap.
//! Results (modes, responses) are never stored here: the UI derives them from the document,
//! keyed on its `revision`, which only goes up.
//!
//! Every change passes the same gate as a file: the edited file must pass [`Model::check`], or
//! the change is refused with the checker's message (next to the field it came from, or on the
//! hint line for a tool), and the last valid model keeps running.
//!
//! History holds documents, not inverse actions: a stack of `Rc<ModelFile>` snapshots. A
//! gesture (a drag) replaces the document live without history and records one step when it
//! ends, and only if it changed something; cancelling it (Escape, `pointercancel`) restores the
//! document it began with.

pub mod autosave;
pub mod designer;
pub mod edit;
pub mod fields;
pub mod target;
pub mod tool;

use std::rc::Rc;

use crate::catalog;
use crate::model::{Axis, Model, ModelError, ModelFile, Probe};
use crate::solver::Quantity;

pub use designer::{Baseline, DesignTarget, Designer};
pub use edit::{Edit, Grip, Handle, MassFrom, PointEnd};
pub use fields::FieldSpec;
pub use target::Target;
pub use tool::{BodyShape, Tool, ToolOptions};

/// Where the document came from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Source {
    Builtin(String),
    File(String),
    /// Made in the editor ("new model").
    New,
    /// Opened from a share link: not the student's own until they keep it (autosave leaves
    /// their own model alone meanwhile).
    Link,
}

/// What the model view animates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Animation {
    /// The selected natural mode.
    Mode,
    /// The steady forced response at the excitation frequency (the operating deflection shape).
    Forced,
}

/// A refused field edit: shown next to its field, with the text as typed, until the next edit.
#[derive(Clone, Debug, PartialEq)]
pub struct EditError {
    pub target: Target,
    pub key: String,
    pub text: String,
    pub message: String,
}

/// Something the page offers next to a notice.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Offer {
    /// Open this built-in model instead.
    OpenBuiltin(String),
    NewModel,
    Undo,
    /// Download the text a notice is about (a stored model kept aside).
    Download {
        name: String,
        text: String,
    },
    /// Go back to the student's own autosaved model (after opening a shared one).
    BackToOwn,
    /// Keep the shared model as the student's own.
    AdoptShared,
    /// Go back to the edited model the student left for another (kept in this browser).
    BackToKept,
}

/// A message above the panels.
#[derive(Clone, Debug, PartialEq)]
pub struct Notice {
    pub text: String,
    /// An error (a file not opened) rather than information (a model restored).
    pub error: bool,
    pub offers: Vec<Offer>,
}

impl Notice {
    pub fn error(text: impl Into<String>) -> Notice {
        Notice {
            text: text.into(),
            error: true,
            offers: Vec::new(),
        }
    }

    pub fn info(text: impl Into<String>) -> Notice {
        Notice {
            text: text.into(),
            error: false,
            offers: Vec::new(),
        }
    }
}

/// View settings: everything on the page that is not the model.
#[derive(Clone, Debug, PartialEq)]
pub struct View {
    /// Selected mode, 0-based (shown as mode `mode + 1`).
    pub mode: usize,
    pub animation: Animation,
    pub playing: bool,
    /// Animation amplitude, 0 to 1 of the largest shown displacement.
    pub amplitude: f64,
    /// Excitation frequency of the chart cursor and the forced-response animation (Hz); `None`
    /// until chosen: then the first natural frequency in range (see [`View::excitation`]).
    pub excitation_hz: Option<f64>,
    pub quantity: Quantity,
    /// Logarithmic amplitude axis (else linear).
    pub log_scale: bool,
    /// Outputs hidden from the chart, by index in [`chart_probes`].
    pub hidden: Vec<usize>,
    /// The sweep player is running the excitation frequency through the range.
    pub sweeping: bool,
}

impl View {
    /// The excitation frequency (Hz): the chosen one, else the first natural frequency inside
    /// the sweep, else the sweep's middle.
    pub fn excitation(&self, sweep: &crate::model::Sweep, natural_hz: &[f64]) -> f64 {
        let (a, b) = (sweep.f_min_hz, sweep.f_max_hz);
        self.excitation_hz
            .or_else(|| {
                natural_hz
                    .iter()
                    .copied()
                    .find(|f| *f > 0.0 && *f >= a && *f <= b)
            })
            .unwrap_or(0.5 * (a + b))
            .clamp(a, b)
    }
}

/// The document at one point of its history, with the chart's hidden outputs then: an undo
/// that brings back curves an edit took away (the first body's motions when the model got its
/// first output, a deleted output) brings back which of them were hidden.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    pub file: Rc<ModelFile>,
    pub source: Source,
    pub hidden: Vec<usize>,
}

/// Undo and redo stacks of documents.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct History {
    pub undo: Vec<Snapshot>,
    pub redo: Vec<Snapshot>,
}

/// Steps of undo kept (at least the 200 a student may need).
pub const HISTORY_LIMIT: usize = 500;

impl History {
    fn record(&mut self, before: Snapshot) {
        self.undo.push(before);
        if self.undo.len() > HISTORY_LIMIT {
            self.undo.remove(0);
        }
        self.redo.clear();
    }
}

/// A deletion that takes other parts along, waiting for the student to confirm it.
#[derive(Clone, Debug, PartialEq)]
pub struct PendingDelete {
    pub target: Target,
    pub dependents: Vec<Target>,
    /// "Delete body “block” and the springs “left” and “right”?"
    pub question: String,
}

#[derive(Clone, Debug, PartialEq)]
pub struct AppState {
    /// The document: always a valid model.
    pub file: Rc<ModelFile>,
    /// The document's checked form.
    pub model: Rc<Model>,
    /// Bumped by every change of `file` (undo included), so derived results know when to
    /// recompute; it never goes down.
    pub revision: u64,
    /// Bumped when another model is opened (not by edits): the view fits a new model.
    pub document: u64,
    pub source: Source,
    pub selection: Option<Target>,
    pub edit_error: Option<EditError>,
    pub notice: Option<Notice>,
    /// Why the last tool or drag did nothing, for the hint line.
    pub status: Option<String>,
    pub view: View,
    pub history: History,
    /// The document as a gesture (a drag) began, while one is under way.
    pub gesture: Option<Snapshot>,
    pub tool: Tool,
    pub tool_options: ToolOptions,
    /// Present mode: the view pans, zooms and selects; nothing is edited.
    pub present: bool,
    pub pending_delete: Option<PendingDelete>,
    /// The dynamic-damper designer's settings.
    pub designer: Designer,
    /// What the chart compares the current model with.
    pub baseline: Option<Baseline>,
    /// The embed mode: only the model view and the chart.
    pub embed: bool,
    /// Large text and thick lines for the back of a lecture hall (a preference of the device,
    /// kept when another model opens).
    pub large_text: bool,
    /// The student's edited model that they last left for another (the page keeps it in the
    /// browser's storage and offers it back).
    pub kept: Option<Rc<(ModelFile, Source)>>,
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
    /// A file that could not be opened unread (too large, unreadable), and why: the current
    /// model is kept.
    OpenRefused {
        name: String,
        reason: String,
    },
    /// A model with nothing but ground.
    NewModel,
    /// Open a model from a share link with the link's view: an undoable step, as opening any
    /// model; the student's own autosaved model is kept.
    OpenShared {
        file: Box<ModelFile>,
        view: View,
        notice: Option<Notice>,
        /// [`Source::Link`] while the student has a model of their own to keep (autosave
        /// waits); else what it is (a built-in model, a shared file), as any model opened.
        source: Source,
    },
    /// Keep the model opened from a link as the student's own (autosave takes it from now on).
    AdoptShared,
    /// Open a stored document (the student's own model, back from a shared one): undoable.
    OpenStored {
        file: Box<ModelFile>,
        source: Source,
    },
    /// Show only the model view and the chart (a course page's frame).
    SetEmbed(bool),
    SetLargeText(bool),
    /// Start from a stored document (autosave): no undo step, with a notice.
    Restore {
        file: Box<ModelFile>,
        source: Source,
        notice: Option<Notice>,
    },
    /// One undoable change of the document.
    Apply(Edit),
    /// Set field `key` of `target` to the typed `text` (a refusal is shown by the field).
    Edit {
        target: Target,
        key: String,
        text: String,
    },
    /// A gesture begins: the document as it is now is its base.
    BeginGesture,
    /// The gesture so far, applied to its base, replaces the document without history.
    Preview(Edit),
    /// The gesture ends: one undo step if it changed the document.
    CommitGesture,
    /// The gesture is abandoned: the document it began with comes back.
    CancelGesture,
    Undo,
    Redo,
    /// Delete an element; one with dependents asks first (see [`PendingDelete`]).
    RequestDelete(Target),
    ConfirmDelete,
    CancelDelete,
    /// Escape: closes the topmost thing open (the question before a delete, the designer, the
    /// chosen part's numbers, a notice).
    Escape,
    Select(Option<Target>),
    SelectMode(usize),
    SetAnimation(Animation),
    SetPlaying(bool),
    /// The sweep player starts or stops running the excitation through the range.
    SetSweeping(bool),
    SetAmplitude(f64),
    SetExcitation(f64),
    SetQuantity(Quantity),
    SetLogScale(bool),
    ToggleOutput(usize),
    SetTool(Tool),
    SetToolOptions(ToolOptions),
    /// A typed tool option that is not taken, and why (shown on the hint line).
    RefuseToolOption(String),
    SetPresent(bool),
    /// The damper designer's settings (brought into range).
    SetDesigner(Designer),
    /// The damper designer's mounting point, picked on a body in the model view.
    SetDamperPoint {
        body: usize,
        at: [f64; 2],
    },
    /// Put a designed dynamic damper into the model (one undo step); the model before it
    /// becomes the chart's baseline, compared at the damper's target frequency (Hz).
    AddDynamicDamper(Box<ModelFile>, f64),
    /// Keep the current model as the chart's baseline, labelled, compared at a frequency (Hz):
    /// the chart's cursor when it was pinned.
    PinBaseline(String, f64),
    ClearBaseline,
    /// A message from the page itself (storage unavailable, a file that could not be read).
    Notify(Notice),
    DismissNotice,
}

impl AppState {
    /// The state a first visit opens on: the default built-in model.
    pub fn initial() -> AppState {
        // (`unreachable!` rather than `expect`, which would link the error's Debug into the page.)
        let Ok((file, model)) = catalog::load(catalog::DEFAULT) else {
            unreachable!("the built-in models are valid")
        };
        AppState::with_model(file, model, Source::Builtin(catalog::DEFAULT.to_owned()))
    }

    fn with_model(file: ModelFile, model: Model, source: Source) -> AppState {
        AppState {
            view: default_view(&model),
            file: Rc::new(file),
            model: Rc::new(model),
            revision: 0,
            document: 0,
            source,
            selection: None,
            edit_error: None,
            notice: None,
            status: None,
            history: History::default(),
            gesture: None,
            tool: Tool::Select,
            tool_options: ToolOptions::default(),
            present: false,
            pending_delete: None,
            designer: Designer::default(),
            baseline: None,
            embed: false,
            large_text: false,
            kept: None,
        }
    }

    /// The checked model of the document.
    pub fn model(&self) -> Model {
        (*self.model).clone()
    }

    fn snapshot(&self) -> Snapshot {
        Snapshot {
            file: self.file.clone(),
            source: self.source.clone(),
            hidden: self.view.hidden.clone(),
        }
    }

    /// Whether the document is the student's own, to be kept when another model opens:
    /// anything but a shared model or an untouched built-in one (an edited built-in model is
    /// theirs).
    pub fn is_own(&self) -> bool {
        match self.source {
            Source::Link => false,
            Source::Builtin(_) => catalog::unchanged(&self.file).is_none(),
            Source::File(_) => true,
            // A new model that is still empty holds nothing to keep.
            Source::New => !self.file.bodies.is_empty(),
        }
    }

    /// `opened`, saying that the student's edited model is kept when they had one.
    fn switched(&self, mut opened: AppState) -> AppState {
        if self.is_own() {
            let name = self
                .file
                .name
                .clone()
                .unwrap_or_else(|| "your model".to_owned());
            opened.notice = Some(Notice {
                text: format!("Your model “{name}” is kept in this browser."),
                error: false,
                offers: vec![Offer::BackToKept],
            });
            opened.kept = Some(Rc::new(((*self.file).clone(), self.source.clone())));
        } else {
            opened.kept = self.kept.clone();
        }
        opened
    }

    pub fn can_undo(&self) -> bool {
        !self.history.undo.is_empty() && self.gesture.is_none()
    }

    pub fn can_redo(&self) -> bool {
        !self.history.redo.is_empty() && self.gesture.is_none()
    }

    /// The state after `action`, or `None` when nothing changes (so that the page need not
    /// re-render).
    pub fn apply(&self, action: Action) -> Option<AppState> {
        let mut next = self.clone();
        match action {
            Action::OpenBuiltin(slug) => match catalog::load(&slug) {
                Ok((file, model)) => {
                    return Some(self.switched(self.opened(file, model, Source::Builtin(slug))));
                }
                Err(e) => {
                    next.notice = Some(Notice::error(format!(
                        "Cannot open the built-in model “{slug}”: {e}"
                    )))
                }
            },
            Action::OpenText { name, text } => match Model::from_json(&text) {
                Ok((file, model)) => {
                    return Some(self.switched(self.opened(file, model, Source::File(name))));
                }
                Err(e) => {
                    next.notice = Some(Notice::error(format!(
                        "“{name}” was not opened — the current model is kept. {}",
                        describe_error(&e)
                    )));
                }
            },
            Action::OpenRefused { name, reason } => {
                next.notice = Some(Notice::error(format!(
                    "“{name}” was not opened — the current model is kept: {reason}"
                )));
            }
            Action::NewModel => {
                // One click on a projector must not empty the model being presented.
                if self.present {
                    next.status = Some(
                        "Present mode: the model is locked. Unlock it to start a new model."
                            .to_owned(),
                    );
                    return Some(next);
                }
                let file = empty_model();
                let Ok(model) = Model::check(&file) else {
                    unreachable!("an empty model is valid")
                };
                return Some(self.switched(self.opened(file, model, Source::New)));
            }
            Action::OpenShared {
                file,
                view,
                notice,
                source,
            } => {
                let model = Model::check(&file).ok()?;
                let mut opened = self.opened(*file, model, source);
                let dofs = opened
                    .model
                    .bodies
                    .iter()
                    .map(|b| b.free.iter().filter(|&&f| f).count())
                    .sum::<usize>();
                let s = opened.model.sweep;
                opened.view = View {
                    mode: view.mode.min(dofs.saturating_sub(1)),
                    excitation_hz: view.excitation_hz.map(|f| f.clamp(s.f_min_hz, s.f_max_hz)),
                    hidden: {
                        let n = chart_probes(&opened.model).len();
                        view.hidden.into_iter().filter(|&h| h < n).collect()
                    },
                    ..view
                };
                opened.notice = notice;
                return Some(opened);
            }
            Action::AdoptShared => {
                if self.source != Source::Link {
                    return None;
                }
                next.source = Source::File("a shared link".to_owned());
                next.notice = None;
            }
            Action::OpenStored { file, source } => {
                let model = Model::check(&file).ok()?;
                return Some(self.opened(*file, model, source));
            }
            Action::SetEmbed(on) => {
                // A course page's frame shows the model, not an editor: it is locked as in
                // present mode (it has no undo button, and no way back to the lecture's model).
                next.embed = on;
                if on {
                    next.lock();
                } else if self.embed {
                    next.present = false;
                }
            }
            Action::SetLargeText(on) => next.large_text = on,
            Action::Restore {
                file,
                source,
                notice,
            } => {
                let model = Model::check(&file).ok()?;
                let mut restored = self.opened(*file, model, source);
                restored.history = History::default();
                restored.notice = notice;
                return Some(restored);
            }
            Action::Apply(edit) => {
                if self.present {
                    next.status = Some(present_refusal());
                } else {
                    return Some(self.changed(&edit, true));
                }
            }
            Action::Edit { target, key, text } => {
                if self.present {
                    next.status = Some(present_refusal());
                } else {
                    return Some(self.changed(&Edit::Field { target, key, text }, true));
                }
            }
            Action::BeginGesture => {
                if self.present || self.gesture.is_some() {
                    return None;
                }
                next.gesture = Some(self.snapshot());
                next.status = None;
            }
            Action::Preview(edit) => {
                let base = self.gesture.as_ref()?;
                let base_model = Model::check(&base.file).ok()?;
                match edit::apply(&base.file, &base_model, &edit).and_then(|file| {
                    Model::check(&file)
                        .map(|m| (file, m))
                        .map_err(|e| e.first().message.clone())
                }) {
                    Ok((file, model)) => {
                        if file == *self.file {
                            return None;
                        }
                        let mut replaced = self.replaced(file, model);
                        replaced.status = None;
                        return Some(replaced);
                    }
                    Err(reason) => next.status = Some(reason),
                }
            }
            Action::CommitGesture => {
                let base = next.gesture.take()?;
                if !Rc::ptr_eq(&base.file, &self.file) && *base.file != *self.file {
                    next.history.record(base);
                }
            }
            Action::CancelGesture => {
                let base = self.gesture.as_ref()?;
                if Rc::ptr_eq(&base.file, &self.file) || *base.file == *self.file {
                    next.gesture = None;
                } else {
                    let model = Model::check(&base.file).ok()?;
                    next = self.replaced((*base.file).clone(), model);
                    next.file = base.file.clone();
                    next.gesture = None;
                }
            }
            Action::Undo => {
                if self.gesture.is_some() {
                    return None;
                }
                let before = next.history.undo.pop()?;
                let now = self.snapshot();
                next = next.restored(before)?;
                next.history.redo.push(now);
            }
            Action::Redo => {
                if self.gesture.is_some() {
                    return None;
                }
                let after = next.history.redo.pop()?;
                let now = self.snapshot();
                next = next.restored(after)?;
                next.history.undo.push(now);
            }
            Action::RequestDelete(target) => {
                if self.present {
                    next.status = Some(present_refusal());
                } else if !target.is_element() || !target.exists(&self.file) {
                    return None;
                } else {
                    let dependents = edit::dependents(&self.file, target);
                    if dependents.is_empty() {
                        return Some(self.changed(&Edit::Delete(target), true));
                    }
                    let what = fields::title(&self.file, target).unwrap_or_default();
                    next.pending_delete = Some(PendingDelete {
                        question: format!(
                            "Delete {} and {} attached to it?",
                            lower_first(&what),
                            edit::describe_dependents(&self.file, &dependents)
                        ),
                        target,
                        dependents,
                    });
                }
            }
            Action::ConfirmDelete => {
                let pending = self.pending_delete.as_ref()?;
                let mut done = self.changed(&Edit::Delete(pending.target), true);
                done.pending_delete = None;
                return Some(done);
            }
            Action::CancelDelete => next.pending_delete = None,
            Action::Select(target) => {
                next.selection = target.filter(|t| t.exists(&self.file));
                next.edit_error = None;
                next.pending_delete = None;
            }
            Action::SelectMode(i) => {
                next.view.mode = i;
                // A mode picked in the frequency table while a damper for a mode is designed
                // is the one it cures (the table numbers modes from 1, as the target does).
                if next.designer.open && matches!(next.designer.target, DesignTarget::Mode(_)) {
                    next.designer.target = DesignTarget::Mode(i + 1);
                }
            }
            Action::SetAnimation(a) => next.view.animation = a,
            Action::SetPlaying(p) => next.view.playing = p,
            Action::SetSweeping(on) => next.view.sweeping = on,
            Action::SetAmplitude(a) => {
                if !a.is_finite() {
                    return None;
                }
                next.view.amplitude = a.clamp(0.0, 1.0);
            }
            Action::SetExcitation(f) => {
                if !f.is_finite() {
                    return None;
                }
                let s = self.model.sweep;
                next.view.excitation_hz = Some(f.clamp(s.f_min_hz, s.f_max_hz));
            }
            Action::SetQuantity(q) => next.view.quantity = q,
            Action::SetLogScale(l) => next.view.log_scale = l,
            Action::ToggleOutput(i) => match next.view.hidden.iter().position(|&h| h == i) {
                Some(k) => {
                    next.view.hidden.remove(k);
                }
                None => next.view.hidden.push(i),
            },
            Action::SetTool(tool) => {
                next.tool = if self.present { Tool::Select } else { tool };
                next.status = None;
            }
            Action::SetToolOptions(options) => {
                next.tool_options = options;
                next.status = None;
            }
            Action::RefuseToolOption(why) => next.status = Some(why),
            Action::SetPresent(on) => {
                next.present = on;
                if on {
                    next.lock();
                }
                next.status = None;
            }
            Action::SetDesigner(d) => next.designer = d.clamped(),
            Action::SetDamperPoint { body, at } => {
                let b = self.file.bodies.get(body)?;
                next.designer.host = Some(b.id.clone());
                next.designer.at = Some(at);
                next.designer.open = true;
                if next.tool == Tool::DamperPoint {
                    next.tool = Tool::Select;
                }
            }
            Action::AddDynamicDamper(file, target_hz) => {
                if self.present {
                    next.status = Some(present_refusal());
                } else {
                    let before = self.file.clone();
                    let mut done = self.changed(&Edit::Replace(file), true);
                    if done.file != self.file {
                        done.baseline = Some(Baseline {
                            file: before,
                            label: "before the damper".to_owned(),
                            target_hz: Some(target_hz),
                        });
                        // The damper is now a part of the model; a next one starts afresh,
                        // but for the output the student reads the figures on (the damper
                        // adds its own output after the model's: theirs keeps its place; a
                        // model without outputs gets new ones, and the choice goes).
                        let outputs = self
                            .file
                            .analysis
                            .as_ref()
                            .is_some_and(|a| !a.outputs.is_empty());
                        done.designer = Designer {
                            open: false,
                            host: None,
                            at: None,
                            target: DesignTarget::Mode(0),
                            mistune: 1.0,
                            output: self.designer.output.filter(|_| outputs),
                            ..self.designer.clone()
                        };
                    }
                    return Some(done);
                }
            }
            Action::PinBaseline(label, at_hz) => {
                next.baseline = Some(Baseline {
                    file: self.file.clone(),
                    label,
                    target_hz: Some(at_hz).filter(|f| f.is_finite() && *f > 0.0),
                })
            }
            Action::ClearBaseline => next.baseline = None,
            Action::Notify(notice) => next.notice = Some(notice),
            Action::DismissNotice => next.notice = None,
            Action::Escape => {
                if next.pending_delete.is_some() {
                    next.pending_delete = None;
                } else if next.tool != Tool::Select {
                    // A tool in use is put down first (picking the damper's point keeps the
                    // point chosen and the designer open, as its hint says).
                    next.tool = Tool::Select;
                } else if next.designer.open {
                    next.designer.open = false;
                } else if next.selection.is_some() {
                    next.selection = None;
                } else {
                    next.notice = None;
                }
            }
        }
        (next != *self).then_some(next)
    }

    /// Present mode on: nothing is edited, so no tool but select and no delete pending.
    fn lock(&mut self) {
        self.present = true;
        self.tool = Tool::Select;
        self.pending_delete = None;
    }

    /// Another model opened: an undoable step (opening a model by mistake loses nothing), a
    /// fresh view, and the view refitted.
    fn opened(&self, file: ModelFile, model: Model, source: Source) -> AppState {
        let mut next = AppState::with_model(file, model, source);
        next.revision = self.revision + 1;
        next.document = self.document + 1;
        next.history = self.history.clone();
        next.history.record(self.snapshot());
        next.tool = self.tool;
        next.tool_options = self.tool_options;
        next.present = self.present;
        next.embed = self.embed;
        next.large_text = self.large_text;
        // What still applies of the view stays: the chart's quantity and scale, the
        // animation's settings, and a cursor the student moved, where it is inside the new
        // model's range (else the new model's own excitation frequency).
        let range = next.model.sweep;
        let moved = self.view.excitation_hz.filter(|f| {
            Some(*f) != self.model.excitation_hz && (range.f_min_hz..=range.f_max_hz).contains(f)
        });
        next.view = View {
            excitation_hz: moved.or(next.view.excitation_hz),
            quantity: self.view.quantity,
            log_scale: self.view.log_scale,
            amplitude: self.view.amplitude,
            playing: self.view.playing,
            animation: self.view.animation,
            ..next.view
        };
        // The designer stays as it was, but for where it acts: another model, other bodies.
        next.designer = Designer {
            host: None,
            at: None,
            output: None,
            ..self.designer.clone()
        };
        next
    }

    /// The state with a new document, `model` being its checked form; view settings that
    /// depend on the model are brought back into range, and hidden outputs follow their
    /// outputs when the list changes.
    fn replaced(&self, file: ModelFile, model: Model) -> AppState {
        let mut next = self.clone();
        next.view.hidden = remap_hidden(&self.model, &model, &self.view.hidden);
        next.file = Rc::new(file);
        next.revision += 1;
        next.edit_error = None;
        next.pending_delete = None;
        if let Some(f) = next.view.excitation_hz {
            next.view.excitation_hz = Some(f.clamp(model.sweep.f_min_hz, model.sweep.f_max_hz));
        }
        let dofs: usize = model
            .bodies
            .iter()
            .map(|b| b.free.iter().filter(|&&f| f).count())
            .sum();
        next.view.mode = next.view.mode.min(dofs.saturating_sub(1));
        next.model = Rc::new(model);
        if next.selection.is_some_and(|t| !t.exists(&next.file)) {
            next.selection = None;
        }
        next
    }

    /// The document of a history step, with its source; the view refits when the step comes
    /// from another model.
    fn restored(self, snapshot: Snapshot) -> Option<AppState> {
        let model = Model::check(&snapshot.file).ok()?;
        let other_model = snapshot.source != self.source;
        // Other curves than now: the step's own hidden ones (the same curves keep today's).
        let curves_back = !same_curves(&self.model, &model);
        let n = chart_probes(&model).len();
        let mut next = self.replaced((*snapshot.file).clone(), model);
        if curves_back {
            next.view.hidden = snapshot.hidden.into_iter().filter(|&h| h < n).collect();
        }
        next.file = snapshot.file;
        if other_model {
            next.view = default_view(&next.model);
            next.document += 1;
            next.selection = None;
        }
        next.source = snapshot.source;
        next.status = None;
        Some(next)
    }

    /// The state after one edit of the document: checked, and recorded as an undo step when
    /// `record` and something changed. A refused field edit is shown by its field; any other
    /// refusal on the hint line.
    fn changed(&self, edit: &Edit, record: bool) -> AppState {
        let refuse = |message: String| {
            let mut next = self.clone();
            match edit {
                Edit::Field { target, key, text } => {
                    next.edit_error = Some(EditError {
                        target: *target,
                        key: key.clone(),
                        text: text.clone(),
                        message,
                    })
                }
                _ => next.status = Some(message),
            }
            next
        };
        let file = match edit::apply(&self.file, &self.model, edit) {
            Ok(file) => file,
            Err(message) => return refuse(message),
        };
        if file == *self.file {
            let mut next = self.clone();
            next.edit_error = None;
            next.status = None;
            return next;
        }
        match Model::check(&file) {
            Ok(model) => {
                let mut next = self.replaced(file, model);
                next.status = None;
                if let Edit::AddOutput { .. } | Edit::AddOutputOn { .. } = edit {
                    // An output the student adds is drawn, even where a hidden curve was.
                    let new = next.model.outputs.len().saturating_sub(1);
                    next.view.hidden.retain(|&h| h != new);
                }
                if record {
                    next.history.record(self.snapshot());
                }
                next.selection = match edit {
                    // A new part is selected, so its numbers are at hand.
                    Edit::AddBody { .. } => Some(Target::Body(next.file.bodies.len() - 1)),
                    Edit::AddBushing { .. } | Edit::AddCoil { dashpot: false, .. } => {
                        Some(Target::Spring(next.file.springs.len() - 1))
                    }
                    Edit::AddCoil { dashpot: true, .. } => {
                        Some(Target::Dashpot(next.file.dashpots.len() - 1))
                    }
                    Edit::AddLoad { .. } => Some(Target::Load(next.file.loads.len() - 1)),
                    Edit::AddOutput { .. } | Edit::AddOutputOn { .. } => next
                        .file
                        .analysis
                        .as_ref()
                        .map(|a| Target::Output(a.outputs.len() - 1)),
                    Edit::Delete(_) => None,
                    _ => next.selection,
                };
                next
            }
            Err(e) => {
                let message = match edit {
                    Edit::Field { target, key, .. } => message_for(&e, *target, key),
                    _ => e.first().to_string(),
                };
                refuse(message)
            }
        }
    }
}

fn present_refusal() -> String {
    "Present mode: the model is locked. Unlock it to edit.".to_owned()
}

/// The first letter in lower case (the titles begin with an ASCII word: "Body", "Coil spring").
fn lower_first(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| std::iter::once(f.to_ascii_lowercase()).chain(c).collect())
        .unwrap_or_default()
}

/// A model with nothing but ground.
pub fn empty_model() -> ModelFile {
    ModelFile {
        format: crate::model::file::FORMAT.to_owned(),
        version: crate::model::file::VERSION,
        name: Some("New model".to_owned()),
        description: None,
        bodies: Vec::new(),
        springs: Vec::new(),
        dashpots: Vec::new(),
        rayleigh: None,
        loads: Vec::new(),
        analysis: None,
    }
}

/// The identity of a chart curve across edits: the body's id, the point and the axis.
type ProbeId = (String, [u64; 2], Axis);

fn probe_identity(model: &Model, p: &Probe) -> ProbeId {
    let id = model
        .bodies
        .get(p.body)
        .map(|b| b.id.clone())
        .unwrap_or_default();
    (id, p.at.map(f64::to_bits), p.axis)
}

/// Whether `old` and `new` chart the same curves in the same order: the same outputs (one of
/// them, or a body, moved, renamed or turned), or, for a model without its own, the motions of
/// a first body that is still the first.
fn same_curves(old: &Model, new: &Model) -> bool {
    let (a, b) = (chart_probes(old), chart_probes(new));
    old.outputs.len() == new.outputs.len()
        && a.len() == b.len()
        && (!old.outputs.is_empty()
            || (old.bodies.len() == new.bodies.len()
                && a.iter().zip(&b).all(|(p, q)| p.axis == q.axis)))
}

/// Hidden chart outputs after the model changes from `old` to `new`: each hidden curve keeps
/// being hidden wherever it is in the new list (by its place when the curves are the same, by
/// its body, point and axis when outputs come or go).
fn remap_hidden(old: &Model, new: &Model, hidden: &[usize]) -> Vec<usize> {
    if hidden.is_empty() || same_curves(old, new) {
        return hidden.to_vec();
    }
    let old_probes = chart_probes(old);
    let new_ids: Vec<ProbeId> = chart_probes(new)
        .iter()
        .map(|p| probe_identity(new, p))
        .collect();
    let hidden_ids: Vec<ProbeId> = hidden
        .iter()
        .filter_map(|&h| old_probes.get(h))
        .map(|p| probe_identity(old, p))
        .collect();
    (0..new_ids.len())
        .filter(|&k| hidden_ids.contains(&new_ids[k]))
        .collect()
}

/// The message to show next to field `key` of `target`: the issue about that field if the
/// checker found one, else the first issue with its location.
pub fn message_for(e: &ModelError, target: Target, key: &str) -> String {
    let field = key.split('.').next().unwrap_or(key);
    let same_place = |issue: &&crate::model::Issue| {
        let l = &issue.location;
        match (target.collection(), &l.element, target.section()) {
            (Some((c, i)), Some((c2, i2, _)), _) => c == *c2 && i == *i2,
            (None, None, Some(s)) => l.section == Some(s),
            _ => false,
        }
    };
    let same_field = |issue: &&crate::model::Issue| {
        same_place(issue)
            && issue
                .location
                .field
                .as_deref()
                .is_some_and(|f| f == field || f == key)
    };
    // The field's own problem, else another of its element's (unticking a body's last motion
    // is its guide's problem), both without the file's location: the field is beside them.
    // A renamed id that another part has is reported at that part, in words that name the id;
    // any other problem elsewhere names its part by its id.
    let id_taken =
        |issue: &&crate::model::Issue| key == "id" && issue.location.field.as_deref() == Some("id");
    if let Some(issue) = e.issues.iter().find(id_taken) {
        return issue.message.clone();
    }
    if let Some(issue) = e
        .issues
        .iter()
        .find(same_field)
        .or_else(|| e.issues.iter().find(same_place))
    {
        return issue.message.clone();
    }
    let first = e.first();
    match &first.location.element {
        Some((_, _, Some(id))) => format!("“{id}”: {}", first.message),
        _ => first.to_string(),
    }
}

/// A model error in one line for a notice: the first issue, and how many more.
pub fn describe_error(e: &ModelError) -> String {
    match e.count() {
        1 => e.first().to_string(),
        n => format!(
            "{} (and {} more problem{})",
            e.first(),
            n - 1,
            if n == 2 { "" } else { "s" }
        ),
    }
}

/// The view a model opens with. The excitation frequency is the file's, or left to the first
/// natural frequency (so opening a model solves its modes once, in the page's analysis).
fn default_view(model: &Model) -> View {
    let s = model.sweep;
    View {
        mode: 0,
        animation: Animation::Mode,
        playing: true,
        amplitude: 0.5,
        excitation_hz: model.excitation_hz.map(|f| f.clamp(s.f_min_hz, s.f_max_hz)),
        quantity: Quantity::Displacement,
        log_scale: true,
        hidden: Vec::new(),
        sweeping: false,
    }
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

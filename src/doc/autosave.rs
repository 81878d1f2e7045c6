//! What the page keeps in the browser's storage between visits: the document and where it came
//! from, in a small versioned envelope, and how a stored text is read back. Pure: the page does
//! the storage calls (`ui`), this decides what they mean.
//!
//! A stored text that cannot be read (corrupt, or written by a newer DamperLab) is never
//! dropped or overwritten: the page moves it to a key of its own ([`kept_key`]) and says so.

use serde::Serialize;
use serde_json::Value;

use super::{Notice, Offer, Source};
use crate::model::{Model, ModelFile};

/// The storage key of the autosaved document.
pub const KEY: &str = "damperlab.autosave";
/// The `format` tag of the envelope.
pub const FORMAT: &str = "damperlab-autosave";
/// The envelope's version.
pub const VERSION: u64 = 1;
/// How long the page waits after an edit before saving (ms): a drag saves once, at its end.
pub const DEBOUNCE_MS: i32 = 400;

/// The stored envelope, as written.
#[derive(Serialize)]
struct Envelope<'a> {
    format: &'static str,
    version: u64,
    source: SourceRecord<'a>,
    model: &'a ModelFile,
}

/// Where the document came from: `{"builtin": slug}`, `{"file": name}` or `"new"`.
#[derive(Serialize)]
#[serde(rename_all = "lowercase")]
enum SourceRecord<'a> {
    Builtin(&'a str),
    File(&'a str),
    New,
}

/// The envelope's text for a document.
pub fn encode(file: &ModelFile, source: &Source) -> String {
    let source = match source {
        Source::Builtin(slug) => SourceRecord::Builtin(slug),
        Source::File(name) => SourceRecord::File(name),
        Source::New | Source::Link => SourceRecord::New,
    };
    let envelope = Envelope {
        format: FORMAT,
        version: VERSION,
        source,
        model: file,
    };
    crate::model::file::json_text(&envelope, false)
}

/// What a stored text holds.
#[derive(Clone, Debug, PartialEq)]
pub enum Stored {
    /// A document to restore.
    Document {
        file: Box<ModelFile>,
        source: Source,
    },
    /// A text that cannot be used, and why (in words for the student).
    Unreadable(String),
}

/// Reads a stored envelope.
pub fn decode(text: &str) -> Stored {
    // (Bytes: the page's one JSON parser, see `ModelFile::from_json`.)
    let value: Value = match serde_json::from_slice(text.as_bytes()) {
        Ok(v) => v,
        Err(e) => return Stored::Unreadable(format!("it is not valid JSON ({e})")),
    };
    if value.get("format").and_then(Value::as_str) != Some(FORMAT) {
        return Stored::Unreadable("it is not a DamperLab autosave".to_owned());
    }
    match value.get("version").and_then(Value::as_u64) {
        Some(VERSION) => {}
        Some(v) if v > VERSION => {
            return Stored::Unreadable(format!(
                "it was saved by a newer DamperLab (autosave version {v}; this page reads version {VERSION})"
            ));
        }
        _ => return Stored::Unreadable("its version is missing or unknown".to_owned()),
    }
    let source = match value.get("source") {
        Some(Value::Object(m)) => match (m.get("builtin"), m.get("file")) {
            // A built-in model this DamperLab does not have (a newer one's, or an edited
            // record): the document is kept, as a model of the student's own.
            (Some(Value::String(s)), _) if crate::catalog::get(s).is_some() => {
                Source::Builtin(s.clone())
            }
            (_, Some(Value::String(s))) => Source::File(s.clone()),
            _ => Source::New,
        },
        _ => Source::New,
    };
    let Some(model) = value.get("model") else {
        return Stored::Unreadable("it holds no model".to_owned());
    };
    let file = match ModelFile::from_value(model) {
        Ok(f) => f,
        Err(e) => return Stored::Unreadable(super::describe_error(&e)),
    };
    if let Err(e) = Model::check(&file) {
        return Stored::Unreadable(super::describe_error(&e));
    }
    Stored::Document {
        file: Box::new(file),
        source,
    }
}

/// The notice a restored document gets: none when it is an unchanged built-in model (a reload
/// of what the page opens anyway), else a line saying so with the way back.
pub fn restored_notice(file: &ModelFile, source: &Source) -> Option<Notice> {
    if let Source::Builtin(slug) = source
        && crate::catalog::load(slug).is_ok_and(|(f, _)| f == *file)
    {
        return None;
    }
    let name = file.name.as_deref().unwrap_or("your model");
    let mut offers = Vec::new();
    if let Source::Builtin(slug) = source {
        offers.push(Offer::OpenBuiltin(slug.clone()));
    } else {
        offers.push(Offer::OpenBuiltin(crate::catalog::DEFAULT.to_owned()));
    }
    offers.push(Offer::NewModel);
    Some(Notice {
        text: format!("Restored “{name}” as you left it (autosaved in this browser)."),
        error: false,
        offers,
    })
}

/// The notice for a stored text that could not be read, kept aside under `kept`.
pub fn unreadable_notice(reason: &str, kept: &str, text: &str) -> Notice {
    Notice {
        text: format!(
            "Your autosaved model could not be opened: {reason}. It is kept aside in this browser's storage (“{kept}”), not deleted; the page opens a built-in model instead."
        ),
        error: true,
        offers: vec![Offer::Download {
            name: "damperlab-autosave-kept.json".to_owned(),
            text: text.to_owned(),
        }],
    }
}

/// How many edited models left for others are kept, the most recent first.
pub const LEFT_MODELS: usize = 5;

/// The keys of the models left for others: `KEY.left` (the most recent), `KEY.left.2`, …
pub fn left_keys() -> Vec<String> {
    (1..=LEFT_MODELS)
        .map(|k| {
            if k == 1 {
                format!("{KEY}.left")
            } else {
                format!("{KEY}.left.{k}")
            }
        })
        .collect()
}

/// The stored texts of the models left for others after leaving `text`: it first, then the
/// others (the same text once), at most [`LEFT_MODELS`]. Switching from one edited model to
/// another keeps both, so no edit is lost to the next switch (a sixth leaves the oldest).
pub fn with_left(stored: Vec<String>, text: String) -> Vec<String> {
    let mut list = vec![text];
    for t in stored {
        if !list.contains(&t) {
            list.push(t);
        }
    }
    list.truncate(LEFT_MODELS);
    list
}

/// The first free key to keep an unreadable text under: `KEY.kept`, `KEY.kept.2`, …
pub fn kept_key(taken: impl Fn(&str) -> bool) -> String {
    let first = format!("{KEY}.kept");
    if !taken(&first) {
        return first;
    }
    (2..)
        .map(|k| format!("{KEY}.kept.{k}"))
        .find(|k| !taken(k))
        .unwrap_or(first)
}

/// The notice when the browser gives no storage (a sandboxed iframe, a private window, a full
/// quota): the page works, without autosave.
pub fn storage_off_notice(why: &str) -> Notice {
    Notice {
        text: format!(
            "Autosave is off: {why}. The page works as usual; download the model to keep it."
        ),
        error: false,
        offers: Vec::new(),
    }
}

//! The browser's storage, for autosave: what the page starts from, and saving after edits.
//! Every call is guarded: a sandboxed iframe throws on `localStorage` itself, a private window
//! or a full quota on `setItem`; the page then works without autosave and says so. The meaning
//! of what is stored is decided by the pure [`crate::doc::autosave`].

use web_sys::Storage;

use crate::doc::autosave::{self, Stored};
use crate::doc::{Action, AppState, Notice};

/// The page's storage, or why there is none.
pub fn storage() -> Result<Storage, String> {
    let window = web_sys::window().ok_or("there is no window")?;
    match window.local_storage() {
        Ok(Some(s)) => Ok(s),
        Ok(None) => Err("this browser gives the page no storage".to_owned()),
        Err(_) => Err("this page may not use the browser's storage here (a sandboxed frame or a private window)".to_owned()),
    }
}

/// The state a visit starts from: the autosaved document if there is one, else the default
/// model; and whether autosave can work. A stored text that cannot be read is kept aside.
pub fn startup() -> (AppState, bool) {
    let initial = AppState::initial();
    let store = match storage() {
        Ok(s) => s,
        Err(why) => {
            let notice = autosave::storage_off_notice(&why);
            let state = initial.apply(Action::Notify(notice)).unwrap_or(initial);
            return (state, false);
        }
    };
    let text = match store.get_item(autosave::KEY) {
        Ok(Some(t)) => t,
        Ok(None) => return (initial, true),
        Err(_) => {
            let notice = autosave::storage_off_notice("the browser's storage cannot be read");
            let state = initial.apply(Action::Notify(notice)).unwrap_or(initial);
            return (state, false);
        }
    };
    match autosave::decode(&text) {
        Stored::Document { file, source } => {
            let notice = autosave::restored_notice(&file, &source);
            let state = initial
                .apply(Action::Restore {
                    file,
                    source,
                    notice,
                })
                .unwrap_or_else(AppState::initial);
            (state, true)
        }
        Stored::Unreadable(reason) => {
            let key = autosave::kept_key(|k| matches!(store.get_item(k), Ok(Some(_))));
            let kept = store.set_item(&key, &text).is_ok();
            let notice = if kept {
                // The original is safe under its own key; the autosave slot may be reused.
                autosave::unreadable_notice(&reason, &key, &text)
            } else {
                Notice {
                    text: format!(
                        "Your autosaved model could not be opened ({reason}), and there is no room to keep it aside, so autosave stays off until you download it."
                    ),
                    ..autosave::unreadable_notice(&reason, autosave::KEY, &text)
                }
            };
            let state = initial.apply(Action::Notify(notice)).unwrap_or(initial);
            (state, kept)
        }
    }
}

/// Saves the document; `Err` says why it could not be (the page then turns autosave off).
pub fn save(state: &AppState) -> Result<(), String> {
    let store = storage()?;
    let text = autosave::encode(&state.file, &state.source);
    store
        .set_item(autosave::KEY, &text)
        .map_err(|_| "the browser's storage is full or refuses to save".to_owned())
}

/// The student's own autosaved document, if the storage holds a readable one.
pub fn stored() -> Option<(Box<crate::model::ModelFile>, crate::doc::Source)> {
    read(autosave::KEY)
}

/// The document stored under `key`, if it is readable.
fn read(key: &str) -> Option<(Box<crate::model::ModelFile>, crate::doc::Source)> {
    let text = storage().ok()?.get_item(key).ok()??;
    match autosave::decode(&text) {
        Stored::Document { file, source } => Some((file, source)),
        Stored::Unreadable(_) => None,
    }
}

/// Keeps the document the student is leaving for another model, with the ones left before
/// ([`autosave::with_left`]; silently when the storage refuses: undo still brings it back in
/// this visit).
pub fn park(file: &crate::model::ModelFile, source: &crate::doc::Source) {
    let Ok(s) = storage() else { return };
    let keys = autosave::left_keys();
    let stored: Vec<String> = keys
        .iter()
        .filter_map(|k| s.get_item(k).ok().flatten())
        .collect();
    let list = autosave::with_left(stored, autosave::encode(file, source));
    for (k, key) in keys.iter().enumerate() {
        let _ = match list.get(k) {
            Some(text) => s.set_item(key, text),
            None => s.remove_item(key),
        };
    }
}

/// The models kept for the student, the most recent first: `latest` (the one just left, which
/// [`park`] may not have stored yet when the page draws) and the readable ones [`park`] kept.
pub fn kept_models(
    latest: Option<&(crate::model::ModelFile, crate::doc::Source)>,
) -> Vec<(Box<crate::model::ModelFile>, crate::doc::Source)> {
    let mut list: Vec<(Box<crate::model::ModelFile>, crate::doc::Source)> = latest
        .map(|(f, s)| (Box::new(f.clone()), s.clone()))
        .into_iter()
        .collect();
    for key in autosave::left_keys() {
        if let Some(kept) = read(&key)
            && !list.iter().any(|(f, s)| **f == *kept.0 && *s == kept.1)
        {
            list.push(kept);
        }
    }
    list
}

/// The key of the large-text preference ("1" when on).
const LARGE_TEXT_KEY: &str = "damperlab.large-text";

/// Whether this device asked for large text last time.
pub fn large_text() -> bool {
    storage()
        .ok()
        .and_then(|s| s.get_item(LARGE_TEXT_KEY).ok().flatten())
        .is_some_and(|v| v == "1")
}

/// Remembers the large-text preference (silently: it is only a preference).
pub fn set_large_text(on: bool) {
    if let Ok(s) = storage() {
        let _ = if on {
            s.set_item(LARGE_TEXT_KEY, "1")
        } else {
            s.remove_item(LARGE_TEXT_KEY)
        };
    }
}

/// Whether the system asks for reduced motion (then the animation does not start by itself).
pub fn reduced_motion() -> bool {
    web_sys::window()
        .and_then(|w| {
            w.match_media("(prefers-reduced-motion: reduce)")
                .ok()
                .flatten()
        })
        .is_some_and(|m| m.matches())
}

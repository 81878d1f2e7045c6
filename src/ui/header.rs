//! The title bar and the model menu: the built-in models, open a JSON file, download the
//! current model as JSON.

use wasm_bindgen::{JsCast, JsValue};
use web_sys::{HtmlInputElement, HtmlSelectElement};
use yew::prelude::*;

use super::StateHandle;
use crate::catalog;
use crate::doc::{Action, Source};
use crate::model::ModelFile;

/// The built-in models' slugs and names, for the menu.
fn menu() -> Vec<(&'static str, String)> {
    catalog::MODELS
        .iter()
        .map(|e| {
            let name = ModelFile::from_json(e.json)
                .ok()
                .and_then(|f| f.name)
                .unwrap_or_else(|| e.slug.to_owned());
            (e.slug, name)
        })
        .collect()
}

/// Offers the resource at `url` (a data or object URL) as a download named `name`.
pub fn download_url(name: &str, url: &str) -> Result<(), JsValue> {
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or("no document")?;
    let a: web_sys::HtmlAnchorElement = document
        .create_element("a")?
        .dyn_into()
        .map_err(|_| "not an anchor")?;
    a.set_href(url);
    a.set_download(name);
    a.click();
    Ok(())
}

/// Offers `text` as a download named `name`.
pub fn download(name: &str, text: &str) -> Result<(), JsValue> {
    let window = web_sys::window().ok_or("no window")?;
    let document = window.document().ok_or("no document")?;
    let parts = js_sys::Array::of1(&JsValue::from_str(text));
    let options = web_sys::BlobPropertyBag::new();
    options.set_type("application/json");
    let blob = web_sys::Blob::new_with_str_sequence_and_options(&parts, &options)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob)?;
    let a: web_sys::HtmlAnchorElement = document
        .create_element("a")?
        .dyn_into()
        .map_err(|_| "not an anchor")?;
    a.set_href(&url);
    a.set_download(name);
    a.click();
    // Revoke the URL only once the download has started (at once would cancel it in some browsers).
    let revoke = wasm_bindgen::closure::Closure::once_into_js(move || {
        let _ = web_sys::Url::revoke_object_url(&url);
    });
    window.set_timeout_with_callback_and_timeout_and_arguments_0(revoke.unchecked_ref(), 10_000)?;
    Ok(())
}

/// A file name from a model's name: `Vibration block` → `vibration-block.json`.
pub fn file_name(name: &str) -> String {
    let slug: String = name
        .chars()
        .map(|c| {
            // ASCII only: a file name for any system (and no Unicode tables in the page).
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '-'
            }
        })
        .collect::<String>()
        .split('-')
        .filter(|s| !s.is_empty())
        .collect::<Vec<_>>()
        .join("-");
    format!("{}.json", if slug.is_empty() { "model" } else { &slug })
}

/// The model menu's value for the kept models, followed by the index (no built-in model's slug
/// has a colon).
const KEPT: &str = ":kept:";

#[component]
pub fn Header() -> Html {
    let state = use_context::<StateHandle>().expect("state context");
    let entries = use_memo((), |_| menu());
    // The edited models the student left for others, kept in this browser (read again when
    // the document changes): the menu lists them and opens the one chosen from this list.
    let kept = {
        let latest = state.kept.clone();
        use_memo(state.document, move |_| {
            super::storage::kept_models(latest.as_deref())
        })
    };
    let selected = match &state.source {
        Source::Builtin(slug) => slug.clone(),
        Source::File(_) | Source::New | Source::Link => String::new(),
    };

    let on_select = {
        let (state, kept) = (state.clone(), kept.clone());
        Callback::from(move |e: Event| {
            let select: HtmlSelectElement = e.target_unchecked_into();
            let slug = select.value();
            if let Some(k) = slug.strip_prefix(KEPT) {
                if let Some((file, source)) = k.parse().ok().and_then(|k: usize| kept.get(k)) {
                    state.dispatch(Action::OpenStored {
                        file: file.clone(),
                        source: source.clone(),
                    });
                }
            } else if !slug.is_empty() {
                state.dispatch(Action::OpenBuiltin(slug));
            }
        })
    };
    let on_open = {
        let state = state.clone();
        Callback::from(move |e: Event| {
            let input: HtmlInputElement = e.target_unchecked_into();
            let Some(file) = input.files().and_then(|list| list.get(0)) else {
                return;
            };
            // Let the same file be chosen again after an edit.
            input.set_value("");
            super::open_file(&state, file);
        })
    };
    let sharing = use_state(|| false);
    let on_share = {
        let sharing = sharing.clone();
        Callback::from(move |_| {
            if !*sharing {
                super::focus_soon("#share-link");
            }
            sharing.set(!*sharing)
        })
    };
    let close_share = {
        let sharing = sharing.clone();
        Callback::from(move |_| {
            sharing.set(false);
            super::focus_soon("#share");
        })
    };
    // M, K and C with the DOF names, for a student to check the numbers in another tool.
    let export = |python: bool| {
        let state = state.clone();
        Callback::from(move |_| {
            let model = state.model.clone();
            let name = state
                .file
                .name
                .clone()
                .unwrap_or_else(|| "model".to_owned());
            let m = crate::export::matrices::Matrices::new(
                &name,
                &crate::solver::Assembly::new(&model),
            );
            let stem = file_name(&name);
            let stem = stem.trim_end_matches(".json");
            let _ = if python {
                download(
                    &format!("{stem}.py"),
                    &crate::export::matrices::numpy_script(&m),
                )
            } else {
                download(
                    &format!("{stem}.m"),
                    &crate::export::matrices::matlab_script(&m),
                )
            };
        })
    };
    let on_download = {
        let state = state.clone();
        Callback::from(move |_| {
            let name = file_name(state.file.name.as_deref().unwrap_or("model"));
            let _ = download(&name, &state.file.to_json());
        })
    };
    let source = match &state.source {
        Source::Builtin(_) => String::new(),
        Source::File(name) => format!("from {name}"),
        Source::New => "made in this page".to_owned(),
        Source::Link => "from a shared link".to_owned(),
    };
    let large_text = super::send(&state, Action::SetLargeText(!state.large_text));
    let new_model = super::send(&state, Action::NewModel);

    html! {
        <>
        <header class="top">
            <h1 class="brand">{ "DamperLab" }</h1>
            <div class="model-menu">
                <label for="model-select">{ "Model" }</label>
                <select id="model-select" onchange={on_select} aria-label="Built-in model" title={source.clone()}>
                    if selected.is_empty() {
                        <option value="" selected=true>{ state.file.name.clone().unwrap_or_else(|| "Opened model".to_owned()) }</option>
                    }
                    { for entries.iter().map(|(slug, name)| html! {
                        <option value={*slug} selected={selected == *slug}>{ name.clone() }</option>
                    }) }
                    { for kept.iter().enumerate().map(|(k, (file, _))| html! {
                        <option value={format!("{KEPT}{k}")}>{ format!("Your kept model: {}", file.name.as_deref().unwrap_or("a model")) }</option>
                    }) }
                </select>
                <button type="button" class="button" id="new-model" onclick={new_model} disabled={state.present}
                    title={if state.present { "Present mode: unlock the model to start a new one" } else { "Start from nothing but ground (undo brings the current model back)" }}>{ "New model" }</button>
                <label class="button" for="open-file">{ "Open…" }</label>
                <input id="open-file" class="visually-hidden" type="file" accept=".json,application/json" onchange={on_open} />
                <button type="button" class="button" onclick={on_download}>{ "Download JSON" }</button>
                <button type="button" class="button" id="export-numpy" onclick={export(true)} title="M, K and C as a NumPy/SciPy script">{ "NumPy" }</button>
                <button type="button" class="button" id="export-matlab" onclick={export(false)} title="M, K and C as a MATLAB/Octave script">{ "MATLAB" }</button>
                <button type="button" class="button" id="share" onclick={on_share} aria-expanded={sharing.to_string()}>{ "Share…" }</button>
                <span class="source">{ source }</span>
                <button type="button" class="button large-text-toggle" id="large-text" aria-pressed={state.large_text.to_string()}
                    onclick={large_text} title="Larger text and thicker lines, for the back of a lecture hall">{ "A+ Large text" }</button>
            </div>
        </header>
        if *sharing {
            <super::share::SharePanel on_close={close_share} />
        }
        </>
    }
}

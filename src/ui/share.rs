//! Share links in the page: the share panel (the link, its length, a QR code for the projector)
//! and opening a link (at start and when the address's fragment changes). The codec is
//! [`crate::share`]; this maps the page's view onto a link's and back, and does the browser's
//! part (the address, the clipboard, the notices). Opening a shared model never overwrites the
//! student's own autosaved one: the page says so and offers the way back.

use wasm_bindgen::JsValue;
use yew::prelude::*;

use super::StateHandle;
use super::header::download;
use crate::doc::{Action, Animation, AppState, Notice, Offer, Source, View};
use crate::model::ModelFile;
use crate::share::{self, LinkView, qr};
use crate::solver::Quantity;

/// The page's view as a link carries it.
pub fn link_view(v: &View) -> LinkView {
    LinkView {
        mode: v.mode + 1,
        animation: match v.animation {
            Animation::Mode => share::Animation::Mode,
            Animation::Forced => share::Animation::Forced,
        },
        excitation_hz: v.excitation_hz,
        quantity: match v.quantity {
            Quantity::Displacement => share::Quantity::Displacement,
            Quantity::Velocity => share::Quantity::Velocity,
            Quantity::Acceleration => share::Quantity::Acceleration,
        },
        log_scale: v.log_scale,
        hidden: v.hidden.clone(),
    }
}

/// A link's view as the page's, on top of `base` (what a link does not carry stays).
pub fn page_view(l: &LinkView, base: &View) -> View {
    View {
        mode: l.mode.saturating_sub(1),
        animation: match l.animation {
            share::Animation::Mode => Animation::Mode,
            share::Animation::Forced => Animation::Forced,
        },
        excitation_hz: l.excitation_hz,
        quantity: match l.quantity {
            share::Quantity::Displacement => Quantity::Displacement,
            share::Quantity::Velocity => Quantity::Velocity,
            share::Quantity::Acceleration => Quantity::Acceleration,
        },
        log_scale: l.log_scale,
        hidden: l.hidden.clone(),
        ..base.clone()
    }
}

/// The page's address without its fragment.
fn page_address() -> String {
    let Some(location) = web_sys::window().map(|w| w.location()) else {
        return String::new();
    };
    let href = location.href().unwrap_or_default();
    match href.split_once('#') {
        Some((base, _)) => base.to_owned(),
        None => href,
    }
}

/// The model that `actions` (a fragment's, from [`open_fragment`]) open, if they open one: read
/// from them rather than by decoding the fragment a second time.
pub fn linked_file(actions: &[Action]) -> Option<ModelFile> {
    actions.iter().find_map(|a| match a {
        Action::OpenShared { file, .. } => Some((**file).clone()),
        _ => None,
    })
}

/// The address once the page shows another model than its link's (without a reload or a
/// `hashchange`, so that the same link pasted again opens its model again). A shared model
/// opened over the student's own is not autosaved: its edited form becomes the address's link
/// (a reload opens it as edited, over their own still kept), when such a link can be opened;
/// any other model is autosaved as the student's, and the address lets the link go. Returns
/// the file the address now carries.
pub fn follow_edit(state: &AppState) -> Option<ModelFile> {
    let history = web_sys::window().and_then(|w| w.history().ok())?;
    let edited = (state.source == Source::Link)
        .then(|| share::link(&state.file, &link_view(&state.view)))
        .filter(|f| f.len() <= share::MAX_FRAGMENT_BYTES);
    let address = format!("{}{}", page_address(), edited.as_deref().unwrap_or(""));
    let _ = history.replace_state_with_url(&JsValue::NULL, "", Some(&address));
    edited.map(|_| (*state.file).clone())
}

/// The address's fragment, without its `#`.
pub fn fragment() -> String {
    web_sys::window()
        .and_then(|w| w.location().hash().ok())
        .map(|h| h.trim_start_matches('#').to_owned())
        .unwrap_or_default()
}

/// The actions that open `fragment` on top of `state` (none when there is nothing to open).
/// A link that cannot be read gives a notice and keeps the model the page has.
pub fn open_fragment(state: &AppState, fragment: &str) -> Vec<Action> {
    if fragment.is_empty() {
        // The fragment taken away (`#embed` removed from the address): the whole page again.
        return vec![Action::SetEmbed(false)];
    }
    match share::decode(fragment) {
        Ok(link) => {
            let embed = Action::SetEmbed(link.embed);
            match link.model {
                Some(m) => {
                    // The student's own: anything but a shared model or an untouched built-in
                    // one (an edited built-in model is autosaved, and is theirs).
                    let own = match state.source {
                        // A shared model open over the student's own (which autosave keeps as
                        // it was): the next link opens the same way, or autosave would take it
                        // for theirs and store it in their model's place.
                        Source::Link => super::storage::stored().is_some(),
                        Source::Builtin(_) => share::builtin_slug(&state.file).is_none(),
                        Source::File(_) | Source::New => true,
                    };
                    // With nothing of the student's to keep, a link's model opens as any
                    // other (a built-in one quietly: the lecture's link is not news).
                    let (source, notice) = match (own, m.example) {
                        (true, _) => (
                            Source::Link,
                            Some(Notice {
                                text: "Opened a shared model — your own is kept in this browser."
                                    .to_owned(),
                                error: false,
                                offers: vec![Offer::BackToOwn, Offer::AdoptShared],
                            }),
                        ),
                        (false, Some(slug)) => (Source::Builtin(slug.to_owned()), None),
                        (false, None) => (
                            Source::File("a shared link".to_owned()),
                            Some(Notice::info("Opened a shared model.")),
                        ),
                    };
                    vec![
                        embed,
                        Action::OpenShared {
                            file: Box::new(m.file),
                            view: page_view(&link.view, &state.view),
                            notice,
                            source,
                        },
                    ]
                }
                // A fragment without a model (`#embed`) changes only the mode of the page.
                None => vec![embed],
            }
        }
        Err(e) => vec![
            Action::SetEmbed(share::asks_embed(fragment) || state.embed),
            Action::Notify(Notice::error(format!(
                "This link could not be opened — {e}. The page keeps the model it had."
            ))),
        ],
    }
}

/// `state` with `fragment` opened (at the page's start), and the model it opened, if any.
pub fn opened(state: AppState, fragment: &str) -> (AppState, Option<ModelFile>) {
    let actions = open_fragment(&state, fragment);
    let linked = linked_file(&actions);
    let state = actions
        .into_iter()
        .fold(state, |s, a| s.apply(a.clone()).unwrap_or(s));
    (state, linked)
}

#[derive(Properties, PartialEq)]
pub struct PanelProps {
    pub on_close: Callback<()>,
}

/// The share panel: the link, its length (and what to do when it is too long for a chat), a
/// big QR code, and the short example link or a link without the description when the full one
/// is too dense to scan from the back of a lecture hall.
#[component]
pub fn SharePanel(props: &PanelProps) -> Html {
    let state = use_context::<StateHandle>().expect("state context");
    let without_description = use_state(|| false);
    // The link last copied, and whether the clipboard took it.
    let copied = use_state(|| None::<(String, bool)>);
    let link_ref = use_node_ref();
    let view = link_view(&state.view);
    let mut file = (*state.file).clone();
    // An unchanged built-in model's link is already short (`#example=…`): without its
    // description it would carry the whole model instead, eight times as long.
    let example = share::builtin_slug(&file).is_some();
    if *without_description && !example {
        file.description = None;
    }
    let fragment = share::link(&file, &view);
    let url = format!("{}{fragment}", page_address());
    let length = url.chars().count();
    let symbol = qr::encode(&url);
    let too_long = length > share::CHAT_LIMIT;
    let copy = {
        let (url, copied, link_ref) = (url.clone(), copied.clone(), link_ref.clone());
        Callback::from(move |_| {
            let Some(w) = web_sys::window() else { return };
            let navigator = w.navigator();
            // No clipboard on a page served over plain http (not a secure context): the link
            // is selected instead, for Ctrl+C.
            let clipboard = js_sys::Reflect::get(&navigator, &"clipboard".into())
                .is_ok_and(|c| !c.is_undefined() && !c.is_null());
            let select = |link: &NodeRef| {
                if let Some(input) = link.cast::<web_sys::HtmlInputElement>() {
                    input.select();
                }
            };
            if !clipboard {
                select(&link_ref);
                copied.set(Some((url.clone(), false)));
                return;
            }
            let promise = navigator.clipboard().write_text(&url);
            let (url, copied, link_ref) = (url.clone(), copied.clone(), link_ref.clone());
            wasm_bindgen_futures::spawn_local(async move {
                let ok = wasm_bindgen_futures::JsFuture::from(promise).await.is_ok();
                if !ok {
                    select(&link_ref);
                }
                copied.set(Some((url, ok)));
            });
        })
    };
    let copy_state = copied
        .as_ref()
        .filter(|(u, _)| *u == url)
        .map(|&(_, ok)| ok);
    let toggle_description = {
        let w = without_description.clone();
        Callback::from(move |_| w.set(!*w))
    };
    let save_file = {
        let file = state.file.clone();
        Callback::from(move |_| {
            let name = super::header::file_name(file.name.as_deref().unwrap_or("model"));
            let _ = download(&name, &file.to_json());
        })
    };
    let close = {
        let on_close = props.on_close.clone();
        Callback::from(move |_| on_close.emit(()))
    };
    let qr_view = match &symbol {
        Ok(s) => {
            let svg = qr::svg(s);
            let note = if s.too_dense() {
                // What would make it smaller, of what is not already chosen.
                let advice = if !*without_description && file.description.is_some() {
                    "Try a link without the description, or share the model file."
                } else {
                    "Share the model file instead."
                };
                html! {
                    <p class="field-error" id="share-qr-dense">
                        { format!("This code (version {}) is too dense to scan from the back of a lecture hall. {advice}", s.version) }
                    </p>
                }
            } else {
                html! { <p class="small muted">{ format!("QR code version {}, error correction {}", s.version, s.ecc.name()) }</p> }
            };
            html! {
                <>
                <div class="share-qr" id="share-qr" role="img" aria-label="QR code of the link">
                    { Html::from_html_unchecked(AttrValue::from(svg)) }
                </div>
                // What the code is (or that it is too dense) right under it, then the link.
                { note }
                <p class={classes!("share-link-text", (length > 160).then_some("long"))} id="share-link-text">{ url.clone() }</p>
                </>
            }
        }
        Err(e) => {
            html! { <p class="field-error" id="share-qr-dense">{ format!("No QR code: {e}") }</p> }
        }
    };
    let on_key = {
        let on_close = props.on_close.clone();
        Callback::from(move |e: KeyboardEvent| {
            if e.key() == "Escape" {
                e.prevent_default();
                on_close.emit(());
            }
        })
    };
    html! {
        <div class="share-panel" role="dialog" aria-labelledby="share-heading" id="share-panel" onkeydown={on_key}>
            <div class="designer-head">
                <h2 id="share-heading">{ "Share this model" }</h2>
                <button type="button" class="icon-button" onclick={close} aria-label="Close">{ "×" }</button>
            </div>
            <p class="small">{ "The link carries the whole model and what the page shows (the mode, the cursor, the chart's settings); no server keeps anything." }</p>
            <div class="share-link-row">
                <input type="text" readonly=true id="share-link" class="share-link" value={url.clone()} aria-label="Share link" ref={link_ref} />
                <button type="button" class="button" id="share-copy" onclick={copy}>{ if copy_state == Some(true) { "Copied" } else { "Copy" } }</button>
            </div>
            if copy_state == Some(false) {
                <p class="small field-error" id="share-copy-note" role="status">{ "This page may not use the clipboard here: the link is selected, so Ctrl+C (⌘C) copies it." }</p>
            }
            <p class={classes!("small", too_long.then_some("field-error"))} id="share-length">
                { format!("{length} characters") }
                if too_long {
                    { format!(" — over the {} a chat message takes: share the model file instead. ", share::CHAT_LIMIT) }
                    <button type="button" class="link-button" onclick={save_file.clone()}>{ "Download the file" }</button>
                }
            </p>
            if !example {
                <label class="check small">
                    <input type="checkbox" id="share-without-description" checked={*without_description} onchange={toggle_description} />
                    { " without the description (a shorter link)" }
                </label>
            }
            { qr_view }
        </div>
    }
}

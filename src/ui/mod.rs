//! The page: Yew components over the pure state of [`crate::doc`] and the drawing of
//! [`crate::draw`]. One reducer holds the document and view; results are derived with
//! `use_memo` keyed on the document's revision, so they are never stale; canvas drawing
//! happens in effects and animation frames.

mod app;
mod chart_view;
mod contract;
mod controls;
mod designer;
mod fields;
mod glass_box;
mod header;
mod inspector;
mod model_view;
mod modes_table;
mod properties;
mod results;
mod share;
mod storage;
mod sweep;
mod telemetry;
mod toolbar;
pub mod worker;

use std::rc::Rc;

use yew::prelude::*;

use crate::doc::{Action, AppState};

/// Mounts the app on the page's `#app` element (the body if there is none).
pub fn start() {
    let root = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.get_element_by_id("app"));
    match root {
        Some(root) => {
            // Replace the "Loading…" placeholder.
            root.set_inner_html("");
            yew::Renderer::<app::App>::with_root(root).render()
        }
        None => yew::Renderer::<app::App>::new().render(),
    };
}

/// The Yew face of the pure reducer: an action that changes nothing returns the same `Rc`,
/// which spares a re-render.
impl Reducible for AppState {
    type Action = Action;

    fn reduce(self: Rc<Self>, action: Action) -> Rc<Self> {
        match self.apply(action) {
            Some(next) => Rc::new(next),
            None => self,
        }
    }
}

/// The state handle shared by context.
pub type StateHandle = UseReducerHandle<AppState>;

/// The page's undo and redo keys: Ctrl/Cmd+Z undoes, Ctrl/Cmd+Shift+Z and Ctrl+Y redo (Alt
/// is left to the browser).
pub fn undo_key(e: &web_sys::KeyboardEvent) -> Option<Action> {
    if !(e.ctrl_key() || e.meta_key()) || e.alt_key() {
        return None;
    }
    match e.key().to_ascii_lowercase().as_str() {
        "z" if e.shift_key() => Some(Action::Redo),
        "z" => Some(Action::Undo),
        "y" if e.ctrl_key() => Some(Action::Redo),
        _ => None,
    }
}

/// A callback that sends `action` to the document, whatever the event (a button's click, a
/// checkbox's change). One closure type serves every such button, so the page carries its
/// code once rather than once per button.
pub fn send<E: 'static>(state: &StateHandle, action: Action) -> Callback<E> {
    let state = state.clone();
    Callback::from(move |_| state.dispatch(action.clone()))
}

/// Opens a model file the student chose or dropped: refused unread when it is larger than a
/// model may be (a multi-gigabyte file would not fit the page's memory), else read and opened
/// (or its problems shown, the current model kept).
pub fn open_file(state: &StateHandle, file: web_sys::File) {
    let name = file.name();
    if let Some(reason) = crate::model::file::too_large(file.size() as u64) {
        state.dispatch(Action::OpenRefused { name, reason });
        return;
    }
    let state = state.clone();
    wasm_bindgen_futures::spawn_local(async move {
        let text = wasm_bindgen_futures::JsFuture::from(file.text()).await;
        match text.ok().and_then(|t| t.as_string()) {
            Some(text) => state.dispatch(Action::OpenText { name, text }),
            None => state.dispatch(Action::OpenRefused {
                name,
                reason: "the browser could not read the file".to_owned(),
            }),
        }
    });
}

/// Calls `on_size(width, height, device pixel ratio)` (CSS px) now and whenever `element`'s box
/// changes size; the returned teardown stops watching. For effects that size a canvas.
fn observe_size(
    element: Option<web_sys::HtmlElement>,
    on_size: impl Fn(f64, f64, f64) + 'static,
) -> impl FnOnce() {
    use wasm_bindgen::JsCast;
    let measure = {
        let element = element.clone();
        move || {
            let Some(el) = &element else { return };
            // A new layout may come with another text size (a media query, the zoom).
            FONT_PX.set(None);
            let rect = el.get_bounding_client_rect();
            let dpr = web_sys::window()
                .map(|w| w.device_pixel_ratio())
                .unwrap_or(1.0)
                .max(1.0);
            on_size(rect.width().floor(), rect.height().floor(), dpr);
        }
    };
    measure();
    let callback = wasm_bindgen::closure::Closure::<dyn FnMut()>::new(measure);
    let observer = web_sys::ResizeObserver::new(callback.as_ref().unchecked_ref()).ok();
    if let (Some(o), Some(el)) = (&observer, &element) {
        o.observe(el);
    }
    move || {
        if let Some(o) = observer {
            o.disconnect();
        }
        drop(callback);
    }
}

/// Runs `f` in a task of its own, after the browser has handled what is waiting (input first).
pub fn soon(f: impl FnOnce() + 'static) {
    let Some(window) = web_sys::window() else {
        return;
    };
    let f = wasm_bindgen::closure::Closure::once_into_js(f);
    let _ = window.set_timeout_with_callback_and_timeout_and_arguments_0(
        wasm_bindgen::JsCast::unchecked_ref(&f),
        0,
    );
}

/// Moves the keyboard focus to the first element matching `selector` once the page has
/// rendered what was just dispatched (a part's first field, a panel's first control).
pub fn focus_soon(selector: &'static str) {
    soon(move || {
        if let Some(el) = web_sys::window()
            .and_then(|w| w.document())
            .and_then(|d| d.query_selector(selector).ok().flatten())
            .and_then(|e| wasm_bindgen::JsCast::dyn_into::<web_sys::HtmlElement>(e).ok())
        {
            let _ = el.focus();
        }
    });
}

thread_local! {
    /// The page's font size (px) as last read, with the large-text setting it was read under;
    /// forgotten on every resize. Reading a computed style forces the browser to resolve
    /// styles, which a redraw per pointer move must not pay.
    static FONT_PX: std::cell::Cell<Option<(bool, f64)>> = const { std::cell::Cell::new(None) };
}

/// The page's text size (px): the root element's computed font size (16 if unknown), read
/// once per layout and large-text setting. The canvases' text follows it.
pub(crate) fn page_font_px(large: bool) -> f64 {
    if let Some((l, px)) = FONT_PX.get()
        && l == large
    {
        return px;
    }
    let px = web_sys::window()
        .and_then(|w| {
            let root = w.document()?.document_element()?;
            w.get_computed_style(&root).ok()?
        })
        .and_then(|style| style.get_property_value("font-size").ok())
        .and_then(|v| v.trim_end_matches("px").parse::<f64>().ok())
        .filter(|v| v.is_finite() && *v > 0.0)
        .unwrap_or(16.0);
    FONT_PX.set(Some((large, px)));
    px
}

//! What the model view's frames draw: the document, the animated motion, the selection and its
//! handles, and the pointer's overlay. The component refreshes it on every render; the animation
//! loop paints it every frame, and renders and pointer handlers ask for one paint at the next
//! frame ([`Painter::request`]), so that however many events and renders a frame has, the
//! model is painted once, with the newest of them.

use std::cell::RefCell;
use std::rc::Rc;

use gloo_render::{AnimationFrame, request_animation_frame};
use web_sys::HtmlCanvasElement;

use crate::doc::Target;
use crate::draw::canvas::Legibility;
use crate::draw::interaction::Overlay;
use crate::draw::motion::{displacements, excursion, model_bounds};
use crate::draw::scene::labels::Lettering;
use crate::draw::scene::{self, Align, Item, Prim, Scene, SceneInput, Style};
use crate::draw::view::{Bounds, ViewTransform};
use crate::model::{C64, Model, ModelFile, Probe};
use crate::solver::DofMap;

/// Margin around a fitted model (px).
pub const FIT_MARGIN: f64 = 20.0;

pub struct Painter {
    pub canvas: Option<HtmlCanvasElement>,
    pub file: Rc<ModelFile>,
    pub model: Rc<Model>,
    pub dofs: Option<DofMap>,
    /// Complex DOF amplitudes being animated (empty: at rest).
    pub motion: Vec<C64>,
    pub scale: f64,
    /// The animation's amplitude (0..1): a fit leaves room for the motion it draws.
    pub amplitude: f64,
    pub selection: Option<Target>,
    pub probes: Rc<Vec<Probe>>,
    /// Editing is allowed (not present mode): draw the grid and the handles.
    pub editable: bool,
    pub size: [f64; 2],
    pub dpr: f64,
    pub view: Option<ViewTransform>,
    /// The fitted scale, for zoom limits.
    pub fitted: f64,
    /// The user moved the view since the last fit: keep it on resize.
    pub adjusted: bool,
    pub fitted_document: Option<u64>,
    /// What the last fit fitted: the model's outline and the animation's excursion. A geometry
    /// edit that changes them refits, unless the student moved the view.
    pub fitted_for: Option<(Bounds, f64)>,
    pub legibility: Legibility,
    pub phase: f64,
    pub overlay: Overlay,
    /// While a damper is designed: its mounting point (m) and direction (° from x).
    pub damper_mark: Option<([f64; 2], f64)>,
    pub scene: Scene,
    /// Each spring's share of the animated mode's strain energy, drawn as its line weight.
    pub weights: Option<Vec<f64>>,
    /// The animation loop runs: it paints every frame.
    pub looping: bool,
    /// A paint asked for by [`Painter::request`], at the next frame.
    pending: Option<AnimationFrame>,
    /// The labels' character widths, once measured on the canvas.
    lettering: Option<Lettering>,
}

impl Painter {
    pub fn new(file: Rc<ModelFile>, model: Rc<Model>, probes: Rc<Vec<Probe>>) -> Painter {
        Painter {
            canvas: None,
            file,
            model,
            dofs: None,
            motion: Vec::new(),
            scale: 0.0,
            amplitude: 0.0,
            selection: None,
            probes,
            editable: true,
            size: [0.0, 0.0],
            dpr: 1.0,
            view: None,
            fitted: 1.0,
            adjusted: false,
            fitted_document: None,
            fitted_for: None,
            legibility: Legibility::default(),
            phase: 0.0,
            overlay: Overlay::default(),
            damper_mark: None,
            scene: Scene::default(),
            weights: None,
            looping: false,
            pending: None,
            lettering: None,
        }
    }

    /// The width of the labels' characters in the fonts the canvas draws them with, measured
    /// once; the estimate until there is a canvas.
    fn lettering(&mut self) -> Lettering {
        if let Some(l) = self.lettering {
            return l;
        }
        let Some(l) = self
            .canvas
            .as_ref()
            .and_then(crate::draw::canvas::lettering)
        else {
            return Lettering::ESTIMATE;
        };
        self.lettering = Some(l);
        l
    }

    /// Paints at the next animation frame, once however often this is asked before then (the
    /// animation loop, while it runs, paints that frame anyway).
    pub fn request(this: &Rc<RefCell<Painter>>) {
        let mut p = this.borrow_mut();
        if p.looping || p.pending.is_some() {
            return;
        }
        let painter = this.clone();
        p.pending = Some(request_animation_frame(move |_| {
            let mut p = painter.borrow_mut();
            p.pending = None;
            p.paint();
        }));
    }

    /// What a fit now would fit: the model's outline and the animation's excursion (m).
    pub fn fit_key(&self) -> (Bounds, f64) {
        let moving = !self.motion.is_empty() && self.scale > 0.0;
        let reach = if moving {
            excursion(&self.file, &self.model, self.amplitude)
        } else {
            0.0
        };
        (model_bounds(&self.file, &self.model), reach)
    }

    /// Fits the whole model, its motion and its labels into the view.
    pub fn fit(&mut self) {
        if self.size[0] < 1.0 || self.size[1] < 1.0 {
            return;
        }
        let key = self.fit_key();
        let placeholder = ViewTransform {
            scale: 1.0,
            origin: [0.0, 0.0],
        };
        let lettering = self.lettering();
        let input = SceneInput {
            file: &self.file,
            model: &self.model,
            view: &placeholder,
            motion: None,
            selection: None,
            probes: &self.probes,
            size: self.size,
            grid: false,
            handles: false,
            text_px: self.legibility.text_px,
            lettering,
            damper_mark: None,
            spring_weights: None,
        };
        let view = scene::fit(&input, FIT_MARGIN, key.1);
        self.fitted = view.scale;
        self.view = Some(view);
        self.adjusted = false;
        self.fitted_for = Some(key);
    }

    /// Matches the canvas's backing store to its CSS size; refits if the user has not moved
    /// the view.
    pub fn resize(&mut self, size: [f64; 2], dpr: f64) {
        if size == self.size && dpr == self.dpr {
            return;
        }
        self.size = size;
        self.dpr = dpr;
        if let Some(canvas) = &self.canvas {
            canvas.set_width((size[0] * dpr).round().max(1.0) as u32);
            canvas.set_height((size[1] * dpr).round().max(1.0) as u32);
        }
        if !self.adjusted || self.view.is_none() {
            self.fit();
        }
    }

    pub fn paint(&mut self) {
        let (Some(canvas), Some(view)) = (self.canvas.clone(), self.view) else {
            return;
        };
        let moving = !self.motion.is_empty() && self.scale > 0.0;
        let bodies = match (&self.dofs, moving) {
            (Some(dofs), true) => Some(displacements(
                &self.model,
                dofs,
                &self.motion,
                self.phase,
                self.scale,
            )),
            _ => None,
        };
        let lettering = self.lettering();
        let input = SceneInput {
            file: &self.file,
            model: &self.model,
            view: &view,
            motion: bodies.as_deref(),
            selection: self.selection,
            probes: &self.probes,
            size: self.size,
            grid: self.editable,
            handles: self.editable,
            text_px: self.legibility.text_px,
            lettering,
            damper_mark: self.damper_mark,
            spring_weights: self.weights.as_deref(),
        };
        self.scene = scene::build(&input);
        // The overlay is drawn over the scene but is not part of it (hit-testing asks the
        // scene): added for the drawing only, rather than drawn on a copy of a large model's
        // thousands of items.
        let built = self.scene.items.len();
        overlay_items(&self.overlay, self.size, &mut self.scene);
        let _ =
            crate::draw::canvas::render(&canvas, &self.scene, self.size, self.dpr, self.legibility);
        self.scene.items.truncate(built);
    }
}

/// The overlay's draft, snap mark and read-out, drawn over the scene; the read-out stays inside
/// the view even when the pointer leaves it.
fn overlay_items(overlay: &Overlay, size: [f64; 2], scene: &mut Scene) {
    let item = Item::new;
    for prim in &overlay.draft {
        scene.items.push(item(prim.clone(), Style::Draft));
    }
    if let Some(p) = overlay.snap {
        scene.items.push(item(
            Prim::Circle {
                centre: p,
                radius: 4.0,
            },
            Style::Handle,
        ));
    }
    if let Some((text, at)) = &overlay.label {
        let width = 7.0 * text.chars().count() as f64;
        let at = [
            at[0].min(size[0] - width - 6.0).max(6.0),
            at[1].clamp(14.0, (size[1] - 10.0).max(14.0)),
        ];
        scene.items.push(item(
            Prim::Text {
                at,
                text: text.clone(),
                align: Align::Left,
            },
            Style::DraftLabel,
        ));
    }
}

//! The model view as plain geometry in screen space: a faint grid, bodies, springs (zig-zags),
//! bushings, dashpots, ground hatching, loads, output points, labels, a scale bar, and the
//! handles of the selected part; each item tagged with the model element (or handle) it draws.
//! The canvas renderer only strokes and fills what is here (runs of alike shapes as one path,
//! [`runs`]), and hit-testing ([`hit`]) asks the same items, so what is clicked is what is
//! seen. Where the links crowd together ([`crowding`]) their symbols are drawn plainly
//! ([`Detail`]).
//!
//! Bodies move rigidly with their displayed displacement `(u, v, θ)`: a point P of body j is
//! drawn at `c + (u, v) + R(θ)(P − c)`; ground points stay.

use crate::doc::{Handle, Target};
use crate::model::{End, LinkKind, Model, ModelFile, Probe, Shape};

use super::view::ViewTransform;

/// A drawing primitive, in screen pixels.
#[derive(Clone, Debug, PartialEq)]
pub enum Prim {
    /// A closed outline.
    Polygon(Vec<[f64; 2]>),
    /// An open line through the points.
    Polyline(Vec<[f64; 2]>),
    /// Separate straight segments, stroked as one path (a grid).
    Segments(Vec<[[f64; 2]; 2]>),
    Circle {
        centre: [f64; 2],
        radius: f64,
    },
    /// A line with an arrow head at `to`.
    Arrow {
        from: [f64; 2],
        to: [f64; 2],
    },
    Text {
        at: [f64; 2],
        text: String,
        align: Align,
    },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Align {
    Centre,
    Left,
    Right,
}

/// How an item looks; the renderer owns the colours.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// The undeformed outline, faint behind a moving model.
    Ghost,
    Body,
    BodyLabel,
    Spring,
    Bushing,
    Dashpot,
    Ground,
    Load,
    LoadLabel,
    Output,
    OutputLabel,
    ScaleBar,
    /// The snapping grid, faint; its axes through the origin a little stronger.
    Grid,
    GridAxis,
    /// A handle of the selected part.
    Handle,
    /// What a tool is drawing (a body's outline, a coil's line) and its read-out.
    Draft,
    DraftLabel,
    /// A spring's share of the selected mode's strain energy, beside it.
    ShareLabel,
    /// From a mount's point off its body to the body's outline (dashed, a warning).
    Leader,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Item {
    pub prim: Prim,
    pub style: Style,
    /// The element this item draws, for selection.
    pub target: Option<Target>,
    pub selected: bool,
    /// The handle this item draws, for dragging.
    pub handle: Option<Handle>,
    /// A spring's share of the selected mode's strain energy (see [`SceneInput::spring_weights`]).
    pub weight: Option<f64>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    pub items: Vec<Item>,
    /// The size of ordinary text (px) that the labels were placed for.
    pub text_px: f64,
    /// The width of the labels' characters they were placed for.
    pub lettering: labels::Lettering,
}

impl Default for Scene {
    fn default() -> Scene {
        Scene {
            items: Vec::new(),
            text_px: 0.0,
            lettering: labels::Lettering::ESTIMATE,
        }
    }
}

/// What to draw.
pub struct SceneInput<'a> {
    pub file: &'a ModelFile,
    pub model: &'a Model,
    pub view: &'a ViewTransform,
    /// Displayed displacement of each body, or `None` for the model at rest.
    pub motion: Option<&'a [[f64; 3]]>,
    pub selection: Option<Target>,
    pub probes: &'a [Probe],
    /// Viewport size (px), for the scale bar and the grid.
    pub size: [f64; 2],
    /// Draw the snapping grid.
    pub grid: bool,
    /// Draw the selected part's handles (the editor is unlocked).
    pub handles: bool,
    /// The size of the view's text (px): the page's, larger with "large text".
    pub text_px: f64,
    /// The width of the labels' characters in the fonts the view draws them with
    /// ([`labels::Lettering::ESTIMATE`] where it has not measured them).
    pub lettering: labels::Lettering,
    /// While a dynamic damper is designed, where it goes (a point of the model) and along which
    /// direction (degrees): marked with a double arrow and its name, which labels keep clear of.
    pub damper_mark: Option<([f64; 2], f64)>,
    /// Each spring's share of the selected mode's strain energy (0 to 1, in model order),
    /// drawn as line weight with a percentage beside the larger ones; `None`: plain springs.
    pub spring_weights: Option<&'a [f64]>,
}

/// Extra line width (px) of a spring holding all of a mode's strain energy.
pub const WEIGHT_PX: f64 = 5.0;

/// Springs with at least this share of the strain energy get their percentage written beside.
pub const SHARE_LABEL: f64 = 0.1;

impl Item {
    /// An item of `style` that draws no element, is not selected and is no handle.
    pub fn new(prim: Prim, style: Style) -> Item {
        Item {
            prim,
            style,
            target: None,
            selected: false,
            handle: None,
            weight: None,
        }
    }

    /// How much wider than its style this item is drawn (px): a spring's strain-energy
    /// weight. Hit-testing widens it by the same, so what looks thick is as easy to click.
    pub fn extra_width(&self) -> f64 {
        self.weight.map_or(0.0, |w| WEIGHT_PX * w.clamp(0.0, 1.0))
    }

    /// A label that placement left out for want of room ([`labels::place`] empties its
    /// text): neither drawn nor hit.
    pub fn is_blank(&self) -> bool {
        matches!(&self.prim, Prim::Text { text, .. } if text.is_empty())
    }
}

mod fit;
mod handles;
mod hit;
pub mod labels;
pub mod runs;
mod symbols;

pub use fit::{extent, fit};

pub use handles::{HANDLE_PX, TURN_ARM_PX, handles};
pub use hit::{HIT_TOLERANCE, TOUCH_TOLERANCE, hit, hit_handle, hits_target};
use symbols::*;

impl SceneInput<'_> {
    /// Where model point `p` of `end` is drawn (model space).
    fn moved(&self, end: End, p: [f64; 2]) -> [f64; 2] {
        match (end, self.motion) {
            (End::Body(j), Some(m)) => {
                let c = self.model.bodies[j].centre;
                let [u, v, theta] = m[j];
                add(add(c, [u, v]), rotate(sub(p, c), theta))
            }
            _ => p,
        }
    }

    fn screen(&self, end: End, p: [f64; 2]) -> [f64; 2] {
        self.view.to_screen(self.moved(end, p))
    }

    fn rotation(&self, end: End) -> f64 {
        match (end, self.motion) {
            (End::Body(j), Some(m)) => m[j][2],
            _ => 0.0,
        }
    }
}

/// Builds the scene.
pub fn build(input: &SceneInput) -> Scene {
    let mut s = Scene {
        items: Vec::new(),
        text_px: input.text_px,
        lettering: input.lettering,
    };
    if input.grid {
        grid(input, &mut s);
    }
    let weight_of = |target: Option<Target>, style: Style| match (target, style) {
        (Some(Target::Spring(i)), Style::Spring | Style::Bushing) => {
            input.spring_weights.and_then(|w| w.get(i).copied())
        }
        _ => None,
    };
    let mut push = |prim: Prim, style: Style, target: Option<Target>| {
        let selected = target.is_some() && target == input.selection;
        s.items.push(Item {
            prim,
            style,
            target,
            selected,
            handle: None,
            weight: weight_of(target, style),
        });
    };

    // The undeformed outlines, faint, behind a moving model.
    if input.motion.is_some() {
        let rest = SceneInput {
            motion: None,
            ..*input
        };
        for j in 0..input.model.bodies.len() {
            push(body_prim(&rest, j), Style::Ghost, None);
        }
    }

    // Springs and dashpots first, so that bodies are drawn over their ends; the springs'
    // shares of strain energy after the bodies, so that they stay readable.
    let detail = Detail::of(input);
    let mut shares = Vec::new();
    let springs = input
        .file
        .springs
        .iter()
        .map(|s| (s.kind, s.from_at, s.to_at));
    let dashpots = input
        .file
        .dashpots
        .iter()
        .map(|d| (d.kind, d.from_at, d.to_at));
    for (i, (link, (kind, from_at, to_at))) in input.model.springs.iter().zip(springs).enumerate() {
        draw_link(
            input,
            link,
            kind,
            (from_at, to_at),
            (false, detail),
            Some(Target::Spring(i)),
            &mut push,
        );
        if let Some(w) = input
            .spring_weights
            .and_then(|w| w.get(i).copied())
            .filter(|w| *w >= SHARE_LABEL)
        {
            shares.push((share_label_at(input, link, kind, (from_at, to_at)), w, i));
        }
    }
    for (i, (link, (kind, from_at, to_at))) in input.model.dashpots.iter().zip(dashpots).enumerate()
    {
        draw_link(
            input,
            link,
            kind,
            (from_at, to_at),
            (true, detail),
            Some(Target::Dashpot(i)),
            &mut push,
        );
    }

    for j in 0..input.model.bodies.len() {
        push(body_prim(input, j), Style::Body, Some(Target::Body(j)));
    }
    // The names after every outline: over the neighbours' outlines too, and the outlines one
    // run of alike shapes for the canvas (`runs`).
    for (j, b) in input.model.bodies.iter().enumerate() {
        let target = Some(Target::Body(j));
        let at = input.screen(End::Body(j), b.centre);
        push(
            Prim::Text {
                at,
                text: b.id.clone(),
                align: Align::Centre,
            },
            Style::BodyLabel,
            target,
        );
    }

    for (at, w, i) in shares {
        push(
            Prim::Text {
                at,
                text: format!("{} %", super::format::sig(w * 100.0, 2)),
                align: Align::Centre,
            },
            Style::ShareLabel,
            Some(Target::Spring(i)),
        );
    }

    for (i, (load, spec)) in input.model.loads.iter().zip(&input.file.loads).enumerate() {
        let target = Some(Target::Load(i));
        let p = input.screen(End::Body(load.body), load.at);
        let turn = input.rotation(End::Body(load.body));
        for prim in load_prims(spec, p, turn) {
            push(prim, Style::Load, target);
        }
        push(
            Prim::Text {
                at: p,
                text: load.id.clone(),
                align: Align::Left,
            },
            Style::LoadLabel,
            target,
        );
    }

    // The model's own outputs can be selected and moved; the chart's default probes (a model
    // without outputs) cannot.
    let own_outputs = !input.model.outputs.is_empty();
    for (k, probe) in input.probes.iter().enumerate() {
        let target = own_outputs.then_some(Target::Output(k));
        let p = input.screen(End::Body(probe.body), probe.at);
        push(
            Prim::Circle {
                centre: p,
                radius: 3.5,
            },
            Style::Output,
            target,
        );
        push(
            Prim::Polyline(vec![add(p, [-7.0, 0.0]), add(p, [7.0, 0.0])]),
            Style::Output,
            target,
        );
        push(
            Prim::Polyline(vec![add(p, [0.0, -7.0]), add(p, [0.0, 7.0])]),
            Style::Output,
            target,
        );
        push(
            Prim::Text {
                at: p,
                text: probe.label.clone(),
                align: Align::Left,
            },
            Style::OutputLabel,
            target,
        );
    }

    let (metres, px) = input.view.scale_bar(0.25 * input.size[0]);
    let y = input.size[1] - 16.0;
    let x0 = 16.0;
    push(
        Prim::Polyline(vec![
            [x0, y - 5.0],
            [x0, y],
            [x0 + px, y],
            [x0 + px, y - 5.0],
        ]),
        Style::ScaleBar,
        None,
    );
    push(
        Prim::Text {
            at: [x0 + px + 6.0, y - 1.0],
            text: format!("{} m", super::format::sig(metres, 3)),
            align: Align::Left,
        },
        Style::ScaleBar,
        None,
    );

    // A mount off its body: a dashed leader from the point to the body's outline.
    for d in super::advice::detached_mounts(input.file, input.model) {
        if d.body < input.model.bodies.len() {
            let end = End::Body(d.body);
            push(
                Prim::Polyline(vec![
                    input.screen(end, d.point),
                    input.screen(end, d.nearest),
                ]),
                Style::Leader,
                None,
            );
        }
    }

    if let Some((at, deg)) = input.damper_mark {
        damper_mark(input.view.to_screen(at), deg, &mut s);
    }

    labels::place(&mut s, input.text_px, input.size);

    if input.handles
        && let Some(target) = input.selection
    {
        for (handle, prim) in handles(input.file, input.model, input.view, target) {
            s.items.push(Item {
                handle: Some(handle),
                ..Item::new(prim, Style::Handle)
            });
        }
    }
    s
}

/// The grid the pointer snaps to, over the viewport: a line every step, the axes through the
/// origin a little stronger. Each is one item of many segments, so it is stroked at once.
fn grid(input: &SceneInput, s: &mut Scene) {
    let step = super::snap::grid_step(input.view.scale);
    let lo = input.view.to_world([0.0, input.size[1]]);
    let hi = input.view.to_world([input.size[0], 0.0]);
    let (mut lines, mut axes) = (Vec::new(), Vec::new());
    for axis in 0..2 {
        let first = (lo[axis] / step).floor() as i64;
        let last = (hi[axis] / step).ceil() as i64;
        if last - first > 400 {
            return;
        }
        for k in first..=last {
            let v = k as f64 * step;
            let (a, b) = if axis == 0 {
                ([v, lo[1]], [v, hi[1]])
            } else {
                ([lo[0], v], [hi[0], v])
            };
            let segment = [input.view.to_screen(a), input.view.to_screen(b)];
            if k == 0 {
                axes.push(segment)
            } else {
                lines.push(segment)
            }
        }
    }
    for (segments, style) in [(lines, Style::Grid), (axes, Style::GridAxis)] {
        s.items.push(Item::new(Prim::Segments(segments), style));
    }
}

/// How much of each link's symbol the view draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Detail {
    /// Zig-zags, cylinders, bushings' frames and ground hatching.
    Full,
    /// Where the view is crowded with links (the 500-body chain fitted into the view: its
    /// thousand bushings' squares, 14 px each, less than a pixel apart, and their hatching),
    /// a coil is a straight line (a dashpot's with its piston's bar) and a bushing a small
    /// square's outline (a dashpot bushing's with its bar), without the frame's cross or
    /// the hatching: what the full symbols would draw is a smear, and painting it took most
    /// of an animation frame. Zoomed in, the links in view are fewer and drawn in full.
    Plain,
}

/// The side of the cells [`Detail::of`] counts links in (px): a bushing's square and its
/// margin.
const CROWD_CELL_PX: f64 = 2.0 * BUSHING_PX + 4.0;
/// The [`crowding`] above which a view is drawn plainly. Fitted into the lecture layout's
/// view (about 430 × 440 px) the generated chains have 1.77 (30 bodies), 2.38 (40), 3.56
/// (60), 6.66 (100) and 31.5 (500), and 8.9 at 500 bodies in a projector's 1280 × 720; every
/// catalogue model 1. Above 3, so that mounts of a spring and a dashpot, or of three links,
/// at one point (2 and 3) stay in full in a view that is not crowded at all.
pub const CROWDED: f64 = 3.0;

impl Detail {
    /// [`Detail::Plain`] where the view's [`crowding`] exceeds [`CROWDED`]: the links' symbols
    /// would run together.
    pub fn of(input: &SceneInput) -> Detail {
        if crowding(input) > CROWDED {
            Detail::Plain
        } else {
            Detail::Full
        }
    }
}

/// The links in view per cell of [`CROWD_CELL_PX`], on average over the cells that hold any
/// (0 with no link in view): how closely their symbols crowd, whatever the view's size (a
/// chain is a line: fitted into a wide view its links are as close as in a small one).
/// Counted at rest, on cells fixed to the model (the view's scale, not its origin), so that
/// neither the animation nor a pan changes it; only a zoom does.
pub fn crowding(input: &SceneInput) -> f64 {
    let [w, h] = input.size;
    let view = input.view;
    let in_view = |p: [f64; 2]| p[0] >= 0.0 && p[0] <= w && p[1] >= 0.0 && p[1] <= h;
    let springs = input.file.springs.iter().map(|s| (s.from_at, s.to_at));
    let dashpots = input.file.dashpots.iter().map(|d| (d.from_at, d.to_at));
    let ends = input.model.springs.iter().zip(springs);
    let ends = ends.chain(input.model.dashpots.iter().zip(dashpots));
    let mut cells: Vec<[f64; 2]> = ends
        .filter_map(|(link, (from_at, to_at))| {
            let (a, b) = (from_at.unwrap_or(link.at), to_at.unwrap_or(link.at));
            let mid = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
            let shown = in_view(view.to_screen(a)) || in_view(view.to_screen(b));
            let cell = |x: f64| (view.scale * x / CROWD_CELL_PX).floor();
            let c = [cell(mid[0]), cell(mid[1])];
            (shown && c.iter().all(|v| v.is_finite())).then_some(c)
        })
        .collect();
    let links = cells.len();
    crate::sort::by_two_keys(&mut cells, |c| c[0], |c| c[1]);
    cells.dedup();
    links as f64 / cells.len().max(1) as f64
}

/// A spring (zig-zag) or dashpot (cylinder) between a coil's ends, or a bushing symbol; with
/// ground hatching at any end on ground ([`Detail::Full`]).
fn draw_link(
    input: &SceneInput,
    link: &crate::model::Link,
    kind: LinkKind,
    (from_at, to_at): (Option<[f64; 2]>, Option<[f64; 2]>),
    (dashpot_link, detail): (bool, Detail),
    target: Option<Target>,
    push: &mut impl FnMut(Prim, Style, Option<Target>),
) {
    let style = if dashpot_link {
        Style::Dashpot
    } else {
        Style::Spring
    };
    match kind {
        LinkKind::Coil => {
            let a = input.screen(link.from, from_at.unwrap_or(link.at));
            let b = input.screen(link.to, to_at.unwrap_or(link.at));
            if detail == Detail::Plain {
                let plain = if dashpot_link {
                    plain_dashpot(a, b)
                } else {
                    Prim::Polyline(vec![a, b])
                };
                push(plain, style, target);
                return;
            }
            if dashpot_link {
                for line in dashpot(a, b) {
                    push(Prim::Polyline(line), style, target);
                }
            } else {
                push(Prim::Polyline(zigzag(a, b)), style, target);
            }
            ground_hatches(link.from, link.to, a, b, push);
        }
        LinkKind::Bushing => {
            let style = if dashpot_link {
                Style::Dashpot
            } else {
                Style::Bushing
            };
            bushing(input, link, (style, detail), target, push);
        }
    }
}

/// Where a spring's share of the strain energy is written: beside a coil's middle, or for a
/// bushing a little outside it, away from the body it holds.
fn share_label_at(
    input: &SceneInput,
    link: &crate::model::Link,
    kind: LinkKind,
    (from_at, to_at): (Option<[f64; 2]>, Option<[f64; 2]>),
) -> [f64; 2] {
    let (a, b) = match kind {
        LinkKind::Coil => (from_at.unwrap_or(link.at), to_at.unwrap_or(link.at)),
        LinkKind::Bushing => (link.at, link.at),
    };
    let (a, b) = (input.screen(link.from, a), input.screen(link.to, b));
    let mid = mul(add(a, b), 0.5);
    let away = match (kind, link.to, link.from) {
        (LinkKind::Coil, _, _) => [b[1] - a[1], a[0] - b[0]],
        (_, End::Body(j), _) | (_, _, End::Body(j)) => sub(
            mid,
            input.screen(End::Body(j), input.model.bodies[j].centre),
        ),
        _ => [1.0, -1.0],
    };
    let length = norm(away);
    let dir = if length > 0.5 {
        mul(away, 1.0 / length)
    } else {
        [0.7, -0.7]
    };
    add(mid, mul(dir, 22.0))
}

fn body_prim(input: &SceneInput, j: usize) -> Prim {
    let end = End::Body(j);
    let c = input.model.bodies[j].centre;
    match input.file.bodies.get(j).and_then(|b| b.shape) {
        Some(Shape::Rect([w, h])) => {
            let corners = [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]];
            Prim::Polygon(
                corners
                    .iter()
                    .map(|k| input.screen(end, [c[0] + k[0] * w, c[1] + k[1] * h]))
                    .collect(),
            )
        }
        Some(Shape::Circle(r)) => Prim::Circle {
            centre: input.screen(end, c),
            radius: r * input.view.scale,
        },
        None => Prim::Circle {
            centre: input.screen(end, c),
            radius: 6.0,
        },
    }
}

/// The designed damper's mounting point (screen px) and the direction its spring acts along,
/// an arrow both ways through the point (the damper pulls and pushes), named.
fn damper_mark(p: [f64; 2], deg: f64, scene: &mut Scene) {
    let (c, s) = (deg.to_radians().cos(), -deg.to_radians().sin());
    let arm = 30.0;
    for sign in [1.0, -1.0] {
        scene.items.push(Item::new(
            Prim::Arrow {
                from: p,
                to: [p[0] + sign * arm * c, p[1] + sign * arm * s],
            },
            Style::Draft,
        ));
    }
    scene.items.push(Item::new(
        Prim::Circle {
            centre: p,
            radius: 5.0,
        },
        Style::Draft,
    ));
    scene.items.push(Item::new(
        Prim::Text {
            at: [p[0] + arm * c + 6.0, p[1] + arm * s - 8.0],
            text: "damper".to_owned(),
            align: Align::Left,
        },
        Style::DraftLabel,
    ));
}

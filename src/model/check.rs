//! The checked model: what the solver needs, in solver units (radians, rad/s), with every
//! reference resolved to an index. It can only be made by [`Model::check`], so a `Model` that
//! exists is physically meaningful: positive masses, existing bodies, finite numbers.

use nalgebra::Complex;

use super::error::{Collection, Issues, Location, ModelError};
use super::file::{Axis, BodyFile, LinkKind, LoadFile, LoadKind, ModelFile, Shape, Spacing, Spin};

/// Complex numbers of the solver: amplitudes and phases of harmonic quantities.
pub type C64 = Complex<f64>;

/// Largest number of bodies accepted, so that a hostile file cannot hang the page.
pub const MAX_BODIES: usize = 500;
/// Largest number of springs, of dashpots, and of loads.
pub const MAX_ELEMENTS: usize = 5000;
/// Largest number of frequencies in a sweep.
pub const MAX_POINTS: u64 = 20_000;
/// Largest number of terms in a periodic load, and highest order.
pub const MAX_HARMONICS: usize = 200;
/// Largest number of outputs.
pub const MAX_OUTPUTS: usize = 100;
/// Largest magnitude of a physical value (mass, stiffness, force…) in SI units.
pub const MAX_VALUE: f64 = 1e12;
/// Smallest mass (kg) and inertia (kg·m²) accepted: below it the matrices lose all precision.
pub const MIN_MASS: f64 = 1e-9;
/// Largest coordinate (m).
pub const MAX_COORDINATE: f64 = 1e6;
/// Highest frequency of a sweep (Hz).
pub const MAX_FREQUENCY_HZ: f64 = 1e6;
/// Name of the fixed frame springs may attach to.
pub const GROUND: &str = "ground";

/// A checked model.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    pub name: String,
    pub bodies: Vec<Body>,
    pub springs: Vec<Link>,
    pub dashpots: Vec<Link>,
    /// Rayleigh mass coefficient α (1/s).
    pub alpha: f64,
    /// Rayleigh stiffness coefficient β (s).
    pub beta: f64,
    pub loads: Vec<Load>,
    pub sweep: Sweep,
    /// The excitation frequency to open a page with (Hz), if the file gives one.
    pub excitation_hz: Option<f64>,
    pub outputs: Vec<Probe>,
}

/// Where a body's rotational inertia came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InertiaSource {
    Given,
    /// `m (a² + b²) / 12` of the rectangle.
    Rect,
    /// `m r² / 2` of the disc.
    Circle,
    /// Not given and not needed: the body cannot rotate.
    Unused,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    pub id: String,
    /// Mass (kg).
    pub mass: f64,
    /// Rotational inertia about the centre of mass (kg·m²); 0 when unused.
    pub inertia: f64,
    pub inertia_source: InertiaSource,
    /// Centre of mass (m).
    pub centre: [f64; 2],
    /// Which motions are free, along the guide frame's x, y and about z.
    pub free: [bool; 3],
    /// Angle of the guide frame (rad).
    pub guide_angle: f64,
}

impl Body {
    /// The free motions in order x, y, rz.
    pub fn free_axes(&self) -> impl Iterator<Item = Axis> + '_ {
        Axis::ALL.into_iter().filter(|a| self.free[a.index()])
    }
}

/// One end of a spring or dashpot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum End {
    Ground,
    Body(usize),
}

/// A spring or dashpot in bushing form: at point `at`, frame angle `angle`, three values along
/// the frame's x, y and about z (a coil is the bushing on its line with only the x value).
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    pub id: String,
    pub from: End,
    pub to: End,
    /// Point of action (m).
    pub at: [f64; 2],
    /// Angle of the link's frame from global x (rad).
    pub angle: f64,
    /// Stiffness (N/m, N/m, N·m/rad) or damping (N·s/m, N·s/m, N·m·s/rad).
    pub values: [f64; 3],
}

/// A load acting on a body point.
#[derive(Clone, Debug, PartialEq)]
pub struct Load {
    pub id: String,
    pub body: usize,
    /// Point of application (m).
    pub at: [f64; 2],
    pub kind: LoadSpec,
}

#[derive(Clone, Debug, PartialEq)]
pub enum LoadSpec {
    /// Complex amplitude `(Fx, Fy, Mz)` at the point, times `ω²` when `per_omega2`
    /// (unbalances): `f(t) = Re(F e^{iωt})`.
    Harmonic {
        amplitude: [C64; 3],
        per_omega2: bool,
    },
    /// `f(t) = Σ_n Re(F_n e^{i n ω₀ t})` with `ω₀ = 2π base_hz`; order 0 is the static part.
    Periodic {
        base_hz: f64,
        terms: Vec<(u32, [C64; 3])>,
    },
}

/// The frequencies of a sweep (before refinement around resonances).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sweep {
    pub f_min_hz: f64,
    pub f_max_hz: f64,
    pub points: usize,
    pub spacing: Spacing,
}

/// A response of interest: one global axis of one point of a body.
#[derive(Clone, Debug, PartialEq)]
pub struct Probe {
    pub body: usize,
    pub at: [f64; 2],
    pub axis: Axis,
    pub label: String,
}

/// Default sweep when the file gives none: the range of the demonstration device.
pub const DEFAULT_SWEEP: Sweep = Sweep {
    f_min_hz: 0.1,
    f_max_hz: 10.0,
    points: 1000,
    spacing: Spacing::Linear,
};

impl Model {
    /// Checks a model file and builds the solver's model, or lists every problem found.
    pub fn check(file: &ModelFile) -> Result<Model, ModelError> {
        let mut issues = Issues::default();
        let mut checker = Checker {
            issues: &mut issues,
            body_ids: Vec::new(),
        };
        let model = checker.model(file);
        issues.into_result(model)
    }

    /// Reads and checks a model from JSON text.
    pub fn from_json(text: &str) -> Result<(ModelFile, Model), ModelError> {
        let file = ModelFile::from_json(text)?;
        let model = Model::check(&file)?;
        Ok((file, model))
    }

    pub fn body_index(&self, id: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.id == id)
    }

    /// Whether any dashpot is present (then damping is not proportional).
    pub fn has_dashpots(&self) -> bool {
        self.dashpots
            .iter()
            .any(|d| d.values.iter().any(|&c| c > 0.0))
    }
}

struct Checker<'a> {
    issues: &'a mut Issues,
    body_ids: Vec<String>,
}

/// Validation of one value: `Some(value)` when it passes, else the issue is recorded.
impl Checker<'_> {
    fn fail(&mut self, location: &Location, field: &str, message: String) {
        self.issues.push(location.with_field(field), message);
    }

    fn finite(&mut self, location: &Location, field: &str, value: f64, unit: &str) -> Option<f64> {
        if !value.is_finite() || value.abs() > MAX_VALUE {
            self.fail(
                location,
                field,
                format!(
                    "{field} must be a finite number of at most {MAX_VALUE:e} {unit}, got {}",
                    shown(value)
                ),
            );
            return None;
        }
        Some(value)
    }

    fn non_negative(
        &mut self,
        location: &Location,
        field: &str,
        value: f64,
        unit: &str,
    ) -> Option<f64> {
        let v = self.finite(location, field, value, unit)?;
        if v < 0.0 {
            self.fail(
                location,
                field,
                format!("{field} must be ≥ 0, got {}", shown(value)),
            );
            return None;
        }
        Some(v)
    }

    fn positive(
        &mut self,
        location: &Location,
        field: &str,
        value: f64,
        unit: &str,
    ) -> Option<f64> {
        let v = self.finite(location, field, value, unit)?;
        if v <= 0.0 {
            self.fail(
                location,
                field,
                format!("{field} must be > 0, got {}", shown(value)),
            );
            return None;
        }
        Some(v)
    }

    fn mass_like(
        &mut self,
        location: &Location,
        field: &str,
        value: f64,
        unit: &str,
    ) -> Option<f64> {
        let v = self.positive(location, field, value, unit)?;
        if v < MIN_MASS {
            self.fail(
                location,
                field,
                format!(
                    "{field} must be at least {MIN_MASS:e} {unit}, got {}",
                    shown(value)
                ),
            );
            return None;
        }
        Some(v)
    }

    /// A field the element's kind requires (the file reader reports these too; this catches
    /// models built in code, such as editor edits).
    fn need<T>(&mut self, location: &Location, field: &str, value: Option<T>) -> Option<T> {
        if value.is_none() {
            self.fail(location, field, format!("missing field \"{field}\""));
        }
        value
    }

    fn angle(&mut self, location: &Location, field: &str, degrees: Option<f64>) -> Option<f64> {
        let deg = degrees.unwrap_or(0.0);
        if !deg.is_finite() || deg.abs() > 1e6 {
            self.fail(
                location,
                field,
                format!(
                    "{field} must be an angle within ±1e6 degrees, got {}",
                    shown(deg)
                ),
            );
            return None;
        }
        Some(deg.to_radians())
    }

    fn point(&mut self, location: &Location, field: &str, p: [f64; 2]) -> Option<[f64; 2]> {
        if p.iter().all(|c| c.is_finite() && c.abs() <= MAX_COORDINATE) {
            Some(p)
        } else {
            self.fail(
                location,
                field,
                format!(
                    "{field} must be a point with coordinates within ±{MAX_COORDINATE:e} m, got [{}, {}]",
                    shown(p[0]),
                    shown(p[1])
                ),
            );
            None
        }
    }

    /// Checks an element's id; `repeated` says whether an earlier element of its list has it.
    fn id(&mut self, location: &Location, id: &str, repeated: bool, what: &str) {
        let bad_char = id.chars().find(|c| invisible(*c) || "@:,.\"".contains(*c));
        if id.trim().is_empty() {
            self.fail(
                location,
                "id",
                format!("id must not be empty: every {what} needs a name"),
            );
        } else if id.trim() != id {
            self.fail(
                location,
                "id",
                format!("id \"{id}\" must not begin or end with spaces"),
            );
        } else if id.chars().count() > 64 {
            self.fail(
                location,
                "id",
                "id must be at most 64 characters long".to_owned(),
            );
        } else if let Some(c) = bad_char {
            self.fail(
                location,
                "id",
                format!(
                    "id \"{}\" must not contain {}",
                    id.chars().map(printable).collect::<String>(),
                    quoted_char(c)
                ),
            );
        } else if repeated {
            self.fail(
                location,
                "id",
                format!("duplicate id \"{id}\": another {what} already has it"),
            );
        }
    }

    fn end(&mut self, location: &Location, field: &str, name: &str) -> Option<End> {
        if name == GROUND {
            return Some(End::Ground);
        }
        match self.body_ids.iter().position(|b| b == name) {
            Some(i) => Some(End::Body(i)),
            None => {
                self.fail(location, field, format!("body \"{name}\" does not exist"));
                None
            }
        }
    }

    fn body_ref(&mut self, location: &Location, field: &str, name: &str) -> Option<usize> {
        match self.end(location, field, name)? {
            End::Body(i) => Some(i),
            End::Ground => {
                self.fail(
                    location,
                    field,
                    format!("{field} must be a body, not ground"),
                );
                None
            }
        }
    }

    fn model(&mut self, file: &ModelFile) -> Model {
        let top = Location::default();
        // A model with no body yet is valid: the editor starts from nothing but ground, and the
        // solver answers it with no degrees of freedom.
        for (list, count) in [
            (Collection::Bodies, file.bodies.len()),
            (Collection::Springs, file.springs.len()),
            (Collection::Dashpots, file.dashpots.len()),
            (Collection::Loads, file.loads.len()),
        ] {
            let limit = if list == Collection::Bodies {
                MAX_BODIES
            } else {
                MAX_ELEMENTS
            };
            if count > limit {
                self.fail(&top, list.key(), too_many(list.key(), count, limit));
                return Model::empty();
            }
        }

        let mut bodies = Vec::with_capacity(file.bodies.len());
        let ids: Vec<&str> = file.bodies.iter().map(|b| b.id.as_str()).collect();
        let repeated = repeats(&ids);
        for (i, b) in file.bodies.iter().enumerate() {
            let location = Location::element(Collection::Bodies, i, Some(&b.id));
            self.id(&location, &b.id, repeated[i], "body");
            if b.id == GROUND {
                self.fail(
                    &location,
                    "id",
                    "id \"ground\" is reserved for the fixed frame".to_owned(),
                );
            }
            if let Some(body) = self.body(&location, b) {
                bodies.push(body);
            }
        }
        self.body_ids = file.bodies.iter().map(|b| b.id.clone()).collect();

        let springs = self.links(
            file.springs.iter().map(LinkView::from_spring),
            Collection::Springs,
            "spring",
        );
        let dashpots = self.links(
            file.dashpots.iter().map(LinkView::from_dashpot),
            Collection::Dashpots,
            "dashpot",
        );

        let rayleigh_loc = Location::section("rayleigh");
        let (alpha, beta) = match &file.rayleigh {
            Some(r) => (
                self.non_negative(&rayleigh_loc, "alpha", r.alpha.unwrap_or(0.0), "1/s")
                    .unwrap_or(0.0),
                self.non_negative(&rayleigh_loc, "beta", r.beta.unwrap_or(0.0), "s")
                    .unwrap_or(0.0),
            ),
            None => (0.0, 0.0),
        };

        let mut loads = Vec::with_capacity(file.loads.len());
        let ids: Vec<&str> = file.loads.iter().map(|l| l.id.as_str()).collect();
        let repeated = repeats(&ids);
        for (i, l) in file.loads.iter().enumerate() {
            let location = Location::element(Collection::Loads, i, Some(&l.id));
            self.id(&location, &l.id, repeated[i], "load");
            if let Some(load) = self.load(&location, l, &bodies) {
                loads.push(load);
            }
        }
        let periodic_bases: Vec<(usize, f64)> = loads
            .iter()
            .enumerate()
            .filter_map(|(i, l)| match l.kind {
                LoadSpec::Periodic { base_hz, .. } => Some((i, base_hz)),
                _ => None,
            })
            .collect();
        if let Some(&(_, first)) = periodic_bases.first() {
            for &(i, base) in &periodic_bases[1..] {
                if base != first {
                    let location = Location::element(Collection::Loads, i, Some(&loads[i].id));
                    self.fail(
                        &location,
                        "base_hz",
                        format!("base_hz is {base} Hz but an earlier periodic load has {first} Hz; all periodic loads of a model share one base frequency"),
                    );
                }
            }
        }

        let (sweep, outputs) = self.analysis(file, &bodies);
        let excitation_hz = file
            .analysis
            .as_ref()
            .and_then(|a| a.excitation_hz)
            .and_then(|f| {
                let loc = Location::section("analysis");
                let f = self.positive(&loc, "excitation_hz", f, "Hz")?;
                if f > MAX_FREQUENCY_HZ {
                    self.fail(
                        &loc,
                        "excitation_hz",
                        format!("excitation_hz must be at most {MAX_FREQUENCY_HZ:e} Hz, got {f}"),
                    );
                    return None;
                }
                Some(f)
            });
        Model {
            name: file.name.clone().unwrap_or_default(),
            bodies,
            springs,
            dashpots,
            alpha,
            beta,
            loads,
            sweep,
            excitation_hz,
            outputs,
        }
    }

    fn body(&mut self, location: &Location, b: &BodyFile) -> Option<Body> {
        let mass = self.mass_like(location, "mass", b.mass, "kg");
        let centre = self.point(location, "position", b.position);
        let shape_inertia = match b.shape {
            Some(Shape::Rect([w, h])) => {
                let ok = self.positive(location, "shape", w, "m").is_some()
                    & self.positive(location, "shape", h, "m").is_some();
                ok.then(|| (InertiaSource::Rect, (w * w + h * h) / 12.0))
            }
            Some(Shape::Circle(r)) => self
                .positive(location, "shape", r, "m")
                .map(|r| (InertiaSource::Circle, r * r / 2.0)),
            None => None,
        };
        let mut free = [true; 3];
        if let Some(guide) = &b.guide {
            free = [false; 3];
            for axis in guide {
                if free[axis.index()] {
                    self.fail(
                        location,
                        "guide",
                        format!("guide lists \"{}\" twice", axis.name()),
                    );
                }
                free[axis.index()] = true;
            }
            if guide.is_empty() {
                self.fail(
                    location,
                    "guide",
                    "guide must allow at least one motion (\"x\", \"y\" or \"rz\"); a body that cannot move belongs to ground".to_owned(),
                );
            }
        }
        let guide_angle = self.angle(location, "guide_angle_deg", b.guide_angle_deg)?;
        if b.guide_angle_deg.is_some() && b.guide.is_none() {
            self.fail(
                location,
                "guide_angle_deg",
                "guide_angle_deg needs a guide: it turns the guide's axes".to_owned(),
            );
        }
        let (inertia, inertia_source) = match b.inertia {
            Some(j) => (
                self.mass_like(location, "inertia", j, "kg·m²")?,
                InertiaSource::Given,
            ),
            None => match (shape_inertia, mass) {
                _ if !free[2] => (0.0, InertiaSource::Unused),
                (Some((source, per_kg)), Some(m)) => (m * per_kg, source),
                _ => {
                    self.fail(
                        location,
                        "inertia",
                        "inertia is missing: give it in kg·m², or a \"rect\" or \"circle\" shape to derive it from, or guide the body so it cannot rotate".to_owned(),
                    );
                    return None;
                }
            },
        };
        Some(Body {
            id: b.id.clone(),
            mass: mass?,
            inertia,
            inertia_source,
            centre: centre?,
            free,
            guide_angle,
        })
    }

    fn links<'f>(
        &mut self,
        views: impl Iterator<Item = LinkView<'f>>,
        collection: Collection,
        what: &str,
    ) -> Vec<Link> {
        let views: Vec<LinkView> = views.collect();
        let mut links = Vec::with_capacity(views.len());
        let ids: Vec<&str> = views.iter().map(|v| v.id).collect();
        let repeated = repeats(&ids);
        for (i, v) in views.iter().enumerate() {
            let location = Location::element(collection, i, Some(v.id));
            self.id(&location, v.id, repeated[i], what);
            if let Some(link) = self.link(&location, v, what) {
                links.push(link);
            }
        }
        links
    }

    fn link(&mut self, location: &Location, v: &LinkView, what: &str) -> Option<Link> {
        let from = self.end(location, "from", v.from);
        let to = self.end(location, "to", v.to);
        if v.from == v.to {
            let message = if v.from == GROUND {
                format!("a {what} from ground to ground does nothing; connect it to a body")
            } else {
                format!(
                    "a {what} from body \"{}\" to itself does nothing; connect it to another body or to ground",
                    v.from
                )
            };
            self.fail(location, "to", message);
            return None;
        }
        let stray = match v.kind {
            LinkKind::Bushing => [
                (v.names[3], v.axial.is_some()),
                ("from_at", v.from_at.is_some()),
                ("to_at", v.to_at.is_some()),
            ]
            .to_vec(),
            LinkKind::Coil => [
                ("at", v.at.is_some()),
                ("angle_deg", v.angle_deg.is_some()),
                (v.names[0], v.values[0].is_some()),
                (v.names[1], v.values[1].is_some()),
                (v.names[2], v.values[2].is_some()),
            ]
            .to_vec(),
        };
        for (field, present) in stray {
            if present {
                let other = match v.kind {
                    LinkKind::Bushing => "coil",
                    LinkKind::Coil => "bushing",
                };
                self.fail(
                    location,
                    field,
                    format!(
                        "field \"{field}\" belongs to a {other} {what}, not to a {} {what}",
                        v.kind.name()
                    ),
                );
            }
        }
        let unit = if v.names[0].starts_with('k') {
            ["N/m", "N/m", "N·m/rad"]
        } else {
            ["N·s/m", "N·s/m", "N·m·s/rad"]
        };
        let (at, angle, values) = match v.kind {
            LinkKind::Bushing => {
                let at = self
                    .need(location, "at", v.at)
                    .and_then(|p| self.point(location, "at", p));
                let angle = self.angle(location, "angle_deg", v.angle_deg);
                let mut values = [0.0; 3];
                let mut ok = true;
                for i in 0..3 {
                    match self.non_negative(
                        location,
                        v.names[i],
                        v.values[i].unwrap_or(0.0),
                        unit[i],
                    ) {
                        Some(x) => values[i] = x,
                        None => ok = false,
                    }
                }
                (at?, angle?, ok.then_some(values)?)
            }
            LinkKind::Coil => {
                let p = self
                    .need(location, "from_at", v.from_at)
                    .and_then(|p| self.point(location, "from_at", p));
                let q = self
                    .need(location, "to_at", v.to_at)
                    .and_then(|q| self.point(location, "to_at", q));
                let axial = self
                    .need(location, v.names[3], v.axial)
                    .and_then(|c| self.non_negative(location, v.names[3], c, unit[0]));
                let (p, q) = (p?, q?);
                let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
                let length = dx.hypot(dy);
                let scale = p[0]
                    .abs()
                    .max(p[1].abs())
                    .max(q[0].abs())
                    .max(q[1].abs())
                    .max(1.0);
                if length <= 1e-9 * scale {
                    self.fail(
                        location,
                        "to_at",
                        format!("from_at and to_at are the same point [{}, {}]: a coil needs two distinct ends to have a direction", p[0], p[1]),
                    );
                    return None;
                }
                (p, dy.atan2(dx), [axial?, 0.0, 0.0])
            }
        };
        Some(Link {
            id: v.id.to_owned(),
            from: from?,
            to: to?,
            at,
            angle,
            values,
        })
    }

    fn load(&mut self, location: &Location, l: &LoadFile, bodies: &[Body]) -> Option<Load> {
        let body = self.body_ref(location, "body", &l.body)?;
        let centre = bodies.get(body).map(|b| b.centre);
        let at = match l.at {
            Some(p) => self.point(location, "at", p)?,
            None => centre?,
        };
        let phase = self.angle(location, "phase_deg", l.phase_deg)?;
        let rotor = C64::from_polar(1.0, phase);
        let kind = match l.kind {
            LoadKind::Force => {
                let fx = self.finite(location, "fx", l.fx.unwrap_or(0.0), "N");
                let fy = self.finite(location, "fy", l.fy.unwrap_or(0.0), "N");
                let mz = self.finite(location, "mz", l.mz.unwrap_or(0.0), "N·m");
                LoadSpec::Harmonic {
                    amplitude: [rotor * fx?, rotor * fy?, rotor * mz?],
                    per_omega2: false,
                }
            }
            LoadKind::UnbalancePair | LoadKind::Unbalance => {
                let m = self
                    .need(location, "mass", l.mass)
                    .and_then(|m| self.positive(location, "mass", m, "kg"));
                let e = self
                    .need(location, "eccentricity", l.eccentricity)
                    .and_then(|e| self.positive(location, "eccentricity", e, "m"));
                let me = m? * e?;
                let amplitude = if l.kind == LoadKind::UnbalancePair {
                    // Two masses counter-rotating, phased about ψ: 2 m e ω² cos(ωt + φ) along ψ.
                    let psi = self.angle(location, "direction_deg", l.direction_deg)?;
                    let f = rotor * (2.0 * me);
                    let (sin, cos) = super::sin_cos(psi);
                    [f * cos, f * sin, C64::new(0.0, 0.0)]
                } else {
                    // One mass: m e ω² (cos, ±sin)(ωt + φ) = Re(m e ω² (1, ∓i) e^{i(ωt+φ)}).
                    let sign = match l.spin.unwrap_or(Spin::Ccw) {
                        Spin::Ccw => -1.0,
                        Spin::Cw => 1.0,
                    };
                    let f = rotor * me;
                    [f, f * C64::new(0.0, sign), C64::new(0.0, 0.0)]
                };
                LoadSpec::Harmonic {
                    amplitude,
                    per_omega2: true,
                }
            }
            LoadKind::Periodic => {
                let base_hz = self.need(location, "base_hz", l.base_hz)?;
                let base_hz = self.positive(location, "base_hz", base_hz, "Hz")?;
                if base_hz > MAX_FREQUENCY_HZ {
                    self.fail(
                        location,
                        "base_hz",
                        format!("base_hz must be at most {MAX_FREQUENCY_HZ:e} Hz, got {base_hz}"),
                    );
                    return None;
                }
                let harmonics = l.harmonics.as_deref().unwrap_or_default();
                if harmonics.is_empty() {
                    self.fail(
                        location,
                        "harmonics",
                        "harmonics must list at least one term".to_owned(),
                    );
                    return None;
                }
                if harmonics.len() > MAX_HARMONICS {
                    self.fail(
                        location,
                        "harmonics",
                        too_many("harmonics", harmonics.len(), MAX_HARMONICS),
                    );
                    return None;
                }
                let mut terms = Vec::with_capacity(harmonics.len());
                let mut ok = true;
                for (i, h) in harmonics.iter().enumerate() {
                    let field = format!("harmonics[{i}]");
                    if h.order as usize > MAX_HARMONICS {
                        self.fail(
                            location,
                            &field,
                            // u32::MAX stands for an order beyond any u32 (1e10).
                            if h.order == u32::MAX {
                                format!("{field}.order must be at most {MAX_HARMONICS}")
                            } else {
                                format!(
                                    "{field}.order must be at most {MAX_HARMONICS}, got {}",
                                    h.order
                                )
                            },
                        );
                        ok = false;
                        continue;
                    }
                    if let Some(first) = harmonics[..i].iter().position(|g| g.order == h.order) {
                        // Both rows named: the student may have just typed either of them.
                        self.fail(
                            location,
                            &field,
                            // Counted from 1, as the page's fields name the terms.
                            format!(
                                "order {} is listed twice: in terms {} and {} of the harmonics",
                                h.order,
                                first + 1,
                                i + 1
                            ),
                        );
                        ok = false;
                        continue;
                    }
                    let phase = h.phase_deg.unwrap_or(0.0);
                    if h.order == 0 && phase != 0.0 {
                        self.fail(location, &field, format!("{field}: the static part (order 0) has no phase, got phase_deg {phase}"));
                        ok = false;
                        continue;
                    }
                    let rotor = C64::from_polar(
                        1.0,
                        self.angle(location, &field, Some(phase)).unwrap_or(0.0),
                    );
                    let mut f = [C64::new(0.0, 0.0); 3];
                    for (k, (name, value)) in [("fx", h.fx), ("fy", h.fy), ("mz", h.mz)]
                        .into_iter()
                        .enumerate()
                    {
                        match self.finite(
                            location,
                            &format!("{field}.{name}"),
                            value.unwrap_or(0.0),
                            "N",
                        ) {
                            Some(v) => f[k] = rotor * v,
                            None => ok = false,
                        }
                    }
                    terms.push((h.order, f));
                }
                crate::sort::by_key(&mut terms, |t| f64::from(t.0));
                if !ok {
                    return None;
                }
                LoadSpec::Periodic { base_hz, terms }
            }
        };
        Some(Load {
            id: l.id.clone(),
            body,
            at,
            kind,
        })
    }

    fn analysis(&mut self, file: &ModelFile, bodies: &[Body]) -> (Sweep, Vec<Probe>) {
        let Some(a) = &file.analysis else {
            return (DEFAULT_SWEEP, Vec::new());
        };
        let loc = Location::section("analysis");
        let mut sweep = DEFAULT_SWEEP;
        // The two ends are compared only when both are valid: a refused one is not replaced by
        // its default in a second message ("f_max_hz (0.05 Hz) must be above f_min_hz (0.1 Hz)"
        // for an f_min_hz of −1 the file never had as 0.1).
        let mut ends_valid = true;
        if let Some(f) = a.f_min_hz {
            match self.non_negative(&loc, "f_min_hz", f, "Hz") {
                Some(f) => sweep.f_min_hz = f,
                None => ends_valid = false,
            }
        }
        if let Some(f) = a.f_max_hz {
            match self.positive(&loc, "f_max_hz", f, "Hz") {
                Some(f) => sweep.f_max_hz = f,
                None => ends_valid = false,
            }
        }
        if let Some(s) = a.spacing {
            sweep.spacing = s;
        }
        if sweep.f_max_hz > MAX_FREQUENCY_HZ {
            self.fail(
                &loc,
                "f_max_hz",
                format!(
                    "f_max_hz must be at most {MAX_FREQUENCY_HZ:e} Hz, got {}",
                    shown(sweep.f_max_hz)
                ),
            );
            ends_valid = false;
        }
        if ends_valid && sweep.f_max_hz <= sweep.f_min_hz {
            self.fail(
                &loc,
                "f_max_hz",
                format!(
                    "f_max_hz ({} Hz) must be above f_min_hz ({} Hz)",
                    sweep.f_max_hz, sweep.f_min_hz
                ),
            );
        }
        if sweep.spacing == Spacing::Log && sweep.f_min_hz <= 0.0 {
            self.fail(
                &loc,
                "f_min_hz",
                "a log-spaced sweep needs f_min_hz > 0".to_owned(),
            );
        }
        if let Some(p) = a.points {
            if !(2..=MAX_POINTS).contains(&p) {
                // u64::MAX stands for a count that is no whole number in range (a fraction
                // typed in the page, a number beyond any count in a file).
                let got = if p == u64::MAX {
                    String::new()
                } else {
                    format!(", got {p}")
                };
                self.fail(
                    &loc,
                    "points",
                    format!("points must be a whole number from 2 to {MAX_POINTS}{got}"),
                );
            } else {
                sweep.points = p as usize;
            }
        }
        if a.outputs.len() > MAX_OUTPUTS {
            self.fail(
                &loc,
                "outputs",
                too_many("outputs", a.outputs.len(), MAX_OUTPUTS),
            );
            return (sweep, Vec::new());
        }
        let mut outputs = Vec::with_capacity(a.outputs.len());
        for (i, o) in a.outputs.iter().enumerate() {
            let location = Location::element(Collection::Outputs, i, None);
            let Some(body) = self.body_ref(&location, "body", &o.body) else {
                continue;
            };
            let Some(centre) = bodies.get(body).map(|b| b.centre) else {
                continue;
            };
            let at = match o.at {
                Some(p) => match self.point(&location, "at", p) {
                    Some(p) => p,
                    None => continue,
                },
                None => centre,
            };
            let label = o
                .label
                .clone()
                .unwrap_or_else(|| probe_label(&o.body, at, centre, o.axis));
            outputs.push(Probe {
                body,
                at,
                axis: o.axis,
                label,
            });
        }
        (sweep, outputs)
    }
}

/// The default name of an output: `block.y` at the centre, `block@0,0.1:y` elsewhere.
pub fn probe_label(body: &str, at: [f64; 2], centre: [f64; 2], axis: Axis) -> String {
    if at == centre {
        format!("{body}.{}", axis.name())
    } else {
        format!("{body}@{},{}:{}", at[0], at[1], axis.name())
    }
}

impl Model {
    fn empty() -> Model {
        Model {
            name: String::new(),
            bodies: Vec::new(),
            springs: Vec::new(),
            dashpots: Vec::new(),
            alpha: 0.0,
            beta: 0.0,
            loads: Vec::new(),
            sweep: DEFAULT_SWEEP,
            excitation_hz: None,
            outputs: Vec::new(),
        }
    }
}

/// A spring or a damper seen through the same fields, with its own value names.
struct LinkView<'f> {
    id: &'f str,
    kind: LinkKind,
    from: &'f str,
    to: &'f str,
    at: Option<[f64; 2]>,
    angle_deg: Option<f64>,
    values: [Option<f64>; 3],
    from_at: Option<[f64; 2]>,
    to_at: Option<[f64; 2]>,
    axial: Option<f64>,
    names: [&'static str; 4],
}

impl<'f> LinkView<'f> {
    fn from_spring(s: &'f super::file::SpringFile) -> Self {
        LinkView {
            id: &s.id,
            kind: s.kind,
            from: &s.from,
            to: &s.to,
            at: s.at,
            angle_deg: s.angle_deg,
            values: [s.kx, s.ky, s.kr],
            from_at: s.from_at,
            to_at: s.to_at,
            axial: s.k,
            names: ["kx", "ky", "kr", "k"],
        }
    }

    fn from_dashpot(d: &'f super::file::DashpotFile) -> Self {
        LinkView {
            id: &d.id,
            kind: d.kind,
            from: &d.from,
            to: &d.to,
            at: d.at,
            angle_deg: d.angle_deg,
            values: [d.cx, d.cy, d.cr],
            from_at: d.from_at,
            to_at: d.to_at,
            axial: d.c,
            names: ["cx", "cy", "cr", "c"],
        }
    }
}

/// A character as a message quotes it: `'.'`, or `U+0007` for a control character (which a
/// message cannot show). Written out rather than `{:?}`, whose escaping links Unicode's
/// printability tables into the page.
pub(crate) fn quoted_char(c: char) -> String {
    if invisible(c) {
        format!("U+{:04X}", c as u32)
    } else {
        format!("'{c}'")
    }
}

/// For each id of a list, whether an earlier one is the same: by sorting on a hash of the id
/// (the crate's one sort, see [`crate::sort`]) and comparing within each run of equal hashes,
/// so that 5000 springs take n log n comparisons, not n².
/// (One copy, not inlined: the checker calls it for each list.)
#[inline(never)]
pub(crate) fn repeats(ids: &[&str]) -> Vec<bool> {
    // Two FNV-1a hashes (of two offset bases): equal ids have equal keys; unequal ones that
    // collide in both are told apart below, pairwise, which ids made to collide in one 53-bit
    // hash cannot force on a long run.
    let key = |id: &str, basis: u64| {
        id.bytes().fold(basis, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
        }) as f64
    };
    let first: Vec<f64> = ids
        .iter()
        .map(|id| key(id, 0xcbf2_9ce4_8422_2325))
        .collect();
    let second: Vec<f64> = ids
        .iter()
        .map(|id| key(id, 0x9e37_79b9_7f4a_7c15))
        .collect();
    let mut order: Vec<usize> = (0..ids.len()).collect();
    crate::sort::by_two_keys(&mut order, |&i| first[i], |&i| second[i]);
    let same = |a: usize, b: usize| first[a] == first[b] && second[a] == second[b];
    let mut repeated = vec![false; ids.len()];
    let mut start = 0;
    while start < order.len() {
        let mut end = start + 1;
        while end < order.len() && same(order[end], order[start]) {
            end += 1;
        }
        // Within a run the indices ascend (the sort is stable): each is compared with those
        // before it.
        for a in start + 1..end {
            repeated[order[a]] = (start..a).any(|b| ids[order[b]] == ids[order[a]]);
        }
        start = end;
    }
    repeated
}

/// A value as a message shows it: as typed when it is short (`-1`, `0.25`), in scientific
/// notation when Rust's own writing would spell out hundreds of digits (`1e308`, `1e-30`).
pub(crate) fn shown(v: f64) -> String {
    let plain = format!("{v}");
    if plain.len() <= 16 {
        plain
    } else {
        format!("{v:e}")
    }
}

/// Why a list `key` of `n` entries is refused, its limit being `limit`: worded once for the
/// file reader (which refuses it before reading the entries) and the check (for a model built
/// otherwise, the editor's).
pub(crate) fn too_many(key: &str, n: usize, limit: usize) -> String {
    match key {
        "harmonics" => format!("harmonics has {n} terms; at most {limit} are accepted"),
        "outputs" => format!("{n} outputs; at most {limit} are accepted"),
        _ => format!("the model has {n} {key}; at most {limit} are accepted"),
    }
}

/// `c`, or `�` for a control or invisible character, in a quoted name.
pub(crate) fn printable(c: char) -> char {
    if invisible(c) { '\u{FFFD}' } else { c }
}

/// A control character, or one that shows nothing or turns the text around it: zero-width
/// spaces and joiners, the soft hyphen, the direction marks, embeddings, overrides and
/// isolates (U+202E would show "bolt" as "tlob"), the byte-order mark. Two ids that differ
/// only by such a character look the same.
pub(crate) fn invisible(c: char) -> bool {
    c.is_control()
        || matches!(c, '\u{00AD}' | '\u{061C}' | '\u{180E}' | '\u{FEFF}')
        || ('\u{200B}'..='\u{200F}').contains(&c)
        || ('\u{202A}'..='\u{202E}').contains(&c)
        || ('\u{2060}'..='\u{2064}').contains(&c)
        || ('\u{2066}'..='\u{2069}').contains(&c)
}

#[cfg(test)]
mod tests {
    use super::repeats;

    /// The sort-based duplicate test agrees with comparing each id with every earlier one.
    #[test]
    fn repeats_match_the_quadratic_comparison() {
        let mut ids: Vec<String> = (0..3000).map(|k| format!("b{}", k % 1777)).collect();
        ids.extend(["", "a", "", "ä", "a\u{0308}", "ä"].map(str::to_owned));
        let refs: Vec<&str> = ids.iter().map(String::as_str).collect();
        let got = repeats(&refs);
        for (i, id) in ids.iter().enumerate() {
            assert_eq!(got[i], ids[..i].contains(id), "{i}: {id:?}");
        }
        assert_eq!(got.iter().filter(|r| **r).count(), 3000 - 1777 + 2);
    }
}

//! The built-in models, compiled in: one list that the app's menu and the tests both use
//! (tests under Node have no file system).

use crate::model::{Model, ModelError, ModelFile};

/// A built-in model: its file name in `models/` (without `.json`) and its text.
#[derive(Clone, Copy, Debug)]
pub struct Entry {
    pub slug: &'static str,
    pub json: &'static str,
}

macro_rules! entries {
    ($($slug:literal),* $(,)?) => {
        &[$(Entry { slug: $slug, json: include_str!(concat!("../models/", $slug, ".json")) }),*]
    };
}

/// Every built-in model, in menu order.
pub const MODELS: &[Entry] = entries![
    "paper-block-damper",
    "paper-block",
    "sdof",
    "two-dof-absorber",
    "den-hartog-absorber",
    "car-bounce-pitch",
    "engine-mount",
    "five-body-chain",
];

/// The model a first visit opens on.
pub const DEFAULT: &str = "paper-block-damper";

pub fn get(slug: &str) -> Option<&'static Entry> {
    MODELS.iter().find(|e| e.slug == slug)
}

/// Reads and checks a built-in model.
pub fn load(slug: &str) -> Result<(ModelFile, Model), ModelError> {
    let entry = get(slug).ok_or_else(|| {
        ModelError::single(
            Default::default(),
            format!("there is no built-in model \"{slug}\""),
        )
    })?;
    Model::from_json(entry.json)
}

/// The built-in model that `file` is, unchanged (every number the same, bit for bit), if any.
/// Reads the catalog each time (a fraction of a millisecond): call it when it matters (a link
/// is made, another model opens), not on every frame.
pub fn unchanged(file: &ModelFile) -> Option<&'static str> {
    let json = serde_json::to_string(file).ok()?;
    MODELS.iter().find_map(|entry| {
        let builtin = ModelFile::from_json(entry.json).ok()?;
        // Equality of the written JSON is equality of every number's bits (shortest
        // round-trip printing), which `==` on f64 is not (0.0 == -0.0).
        (builtin.name == file.name && serde_json::to_string(&builtin).ok()? == json)
            .then_some(entry.slug)
    })
}

/// A generated planar chain of `bodies` blocks (all three DOFs each), for benchmarks and
/// performance measurements: each block sits on a bushing to ground and is joined to the next
/// by a bushing, with Rayleigh damping; with `dashpots`, every third block also has a
/// vertical coil dashpot to ground (so the damping is not proportional). Stiffnesses vary
/// along the chain so that no two natural frequencies coincide. Loaded by a force and an
/// unbalance pair at the first block.
pub fn generated_chain(bodies: usize, dashpots: bool) -> ModelFile {
    use crate::model::*;
    let bodies = bodies.max(1);
    let pitch = 0.4;
    let mut file = ModelFile {
        format: file::FORMAT.to_owned(),
        version: file::VERSION,
        name: Some(format!(
            "Generated chain of {bodies} bodies{}",
            if dashpots { " with dashpots" } else { "" }
        )),
        description: None,
        bodies: Vec::new(),
        springs: Vec::new(),
        dashpots: Vec::new(),
        rayleigh: Some(RayleighFile {
            alpha: Some(0.2),
            beta: Some(2e-4),
        }),
        loads: Vec::new(),
        analysis: Some(AnalysisFile {
            f_min_hz: Some(0.1),
            f_max_hz: Some(10.0),
            points: Some(1000),
            ..AnalysisFile::default()
        }),
    };
    for j in 0..bodies {
        let x = j as f64 * pitch;
        let s = 1.0 + 0.37 * ((j * 7 % 11) as f64 / 11.0);
        file.bodies.push(BodyFile {
            id: format!("b{}", j + 1),
            mass: 2.0 * s,
            inertia: None,
            position: [x, 0.0],
            shape: Some(Shape::Rect([0.3, 0.2])),
            guide: None,
            guide_angle_deg: None,
        });
        file.springs.push(SpringFile {
            id: format!("mount{}", j + 1),
            kind: LinkKind::Bushing,
            from: GROUND.to_owned(),
            to: format!("b{}", j + 1),
            at: Some([x - 0.1, -0.1]),
            angle_deg: Some(10.0 * s),
            kx: Some(900.0 * s),
            ky: Some(2600.0 / s),
            kr: Some(5.0),
            from_at: None,
            to_at: None,
            k: None,
        });
        if j > 0 {
            file.springs.push(SpringFile {
                id: format!("link{j}"),
                kind: LinkKind::Bushing,
                from: format!("b{j}"),
                to: format!("b{}", j + 1),
                at: Some([x - pitch / 2.0, 0.05]),
                angle_deg: Some(0.0),
                kx: Some(1500.0 * s),
                ky: Some(800.0),
                kr: Some(20.0),
                from_at: None,
                to_at: None,
                k: None,
            });
        }
        if dashpots && j % 3 == 0 {
            file.dashpots.push(DashpotFile {
                id: format!("dash{}", j + 1),
                kind: LinkKind::Coil,
                from: GROUND.to_owned(),
                to: format!("b{}", j + 1),
                at: None,
                angle_deg: None,
                cx: None,
                cy: None,
                cr: None,
                from_at: Some([x + 0.1, -0.3]),
                to_at: Some([x + 0.1, -0.1]),
                c: Some(4.0),
            });
        }
    }
    let mut push = LoadFile::new("push", LoadKind::Force, "b1");
    push.at = Some([0.1, 0.1]);
    push.fx = Some(3.0);
    push.fy = Some(10.0);
    let mut motors = LoadFile::new("motors", LoadKind::UnbalancePair, "b1");
    motors.phase_deg = Some(30.0);
    motors.mass = Some(0.05);
    motors.eccentricity = Some(0.03);
    motors.direction_deg = Some(90.0);
    file.loads.extend([push, motors]);
    file
}

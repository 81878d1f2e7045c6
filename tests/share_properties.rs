//! Property tests of share links (native only: proptest): model → link → model is the
//! identity with every number bit-exact, over random valid models that use every part of the
//! format and numbers across the whole accepted range (1e-9 kg to 1e12 N/m, ±1e6 m, −0.0,
//! full 52-bit mantissas), with any text in names and descriptions; and view → link → view is
//! the identity.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use common::Rng;
use damperlab::model::check::{MAX_COORDINATE, MAX_FREQUENCY_HZ, MAX_VALUE, MIN_MASS};
use damperlab::model::*;
use damperlab::share::{self, Animation, LinkView, Quantity};
use proptest::prelude::*;

/// A value in `[lo, hi]` (0 < lo < hi): often an end of the range, else log-uniform, so that
/// every decade and every mantissa bit is exercised.
fn wide(r: &mut Rng, lo: f64, hi: f64) -> f64 {
    match r.below(8) {
        0 => lo,
        1 => hi,
        _ => r.range(lo.ln(), hi.ln()).exp().clamp(lo, hi),
    }
}

/// A value in `[0, hi]`, sometimes 0 or −0 (both accepted where a value may be zero).
fn non_negative(r: &mut Rng, hi: f64) -> f64 {
    match r.below(10) {
        0 => 0.0,
        1 => -0.0,
        _ => wide(r, 1e-12, hi),
    }
}

/// A value in `[−hi, hi]`.
fn signed(r: &mut Rng, hi: f64) -> f64 {
    let x = non_negative(r, hi);
    if r.below(2) == 0 { -x } else { x }
}

fn point(r: &mut Rng) -> [f64; 2] {
    [signed(r, MAX_COORDINATE), signed(r, MAX_COORDINATE)]
}

fn maybe<T>(r: &mut Rng, f: impl FnOnce(&mut Rng) -> T) -> Option<T> {
    (r.below(2) == 0).then(|| f(r))
}

/// Two distinct ends: body indices, or `None` for ground (not both).
fn ends(r: &mut Rng, bodies: usize) -> (Option<usize>, Option<usize>) {
    loop {
        let pick = |r: &mut Rng| (r.below(bodies + 1) < bodies).then(|| r.below(bodies));
        let (a, b) = (pick(r), pick(r));
        if a != b {
            return (a, b);
        }
    }
}

/// A random valid model, every optional part present or not, with the given texts.
fn random_file(seed: u64, texts: &Texts) -> ModelFile {
    let mut r = Rng::new(seed);
    let n = 1 + r.below(5);
    let id = |i: usize, kind: &str| format!("{}{kind}{i}", texts.id_prefix);
    let end_name = |e: Option<usize>| e.map(|i| id(i, "b")).unwrap_or_else(|| GROUND.to_owned());
    let mut bodies = Vec::new();
    for i in 0..n {
        let guide = maybe(&mut r, |r| {
            let axes: Vec<Axis> = Axis::ALL.into_iter().filter(|_| r.below(2) == 0).collect();
            if axes.is_empty() { vec![Axis::Y] } else { axes }
        });
        let shape = maybe(&mut r, |r| {
            if r.below(2) == 0 {
                Shape::Rect([wide(r, 1e-6, 10.0), wide(r, 1e-6, 10.0)])
            } else {
                Shape::Circle(wide(r, 1e-6, 10.0))
            }
        });
        let mut inertia = maybe(&mut r, |r| wide(r, MIN_MASS, MAX_VALUE));
        let rotates = guide.as_ref().is_none_or(|g| g.contains(&Axis::Rz));
        if inertia.is_none() && shape.is_none() && rotates {
            inertia = Some(wide(&mut r, MIN_MASS, MAX_VALUE));
        }
        let guide_angle_deg = if guide.is_some() {
            maybe(&mut r, |r| signed(r, 1e6))
        } else {
            None
        };
        bodies.push(BodyFile {
            id: id(i, "b"),
            mass: wide(&mut r, MIN_MASS, MAX_VALUE),
            inertia,
            position: point(&mut r),
            shape,
            guide,
            guide_angle_deg,
        });
    }
    let link_parts = |r: &mut Rng| {
        let (from, to) = ends(r, n);
        let coil = r.below(2) == 0;
        let (from_at, to_at) = if coil {
            let p = point(r);
            let mut q = point(r);
            if (q[0] - p[0]).hypot(q[1] - p[1]) < 1e-3 {
                q[0] = if p[0] > 0.0 { p[0] - 1.0 } else { p[0] + 1.0 };
            }
            (Some(p), Some(q))
        } else {
            (None, None)
        };
        (from, to, coil, from_at, to_at)
    };
    let mut springs = Vec::new();
    for i in 0..r.below(6) {
        let (from, to, coil, from_at, to_at) = link_parts(&mut r);
        let v = |r: &mut Rng| {
            (!coil)
                .then(|| maybe(r, |r| non_negative(r, MAX_VALUE)))
                .flatten()
        };
        springs.push(SpringFile {
            id: id(i, "s"),
            kind: if coil {
                LinkKind::Coil
            } else {
                LinkKind::Bushing
            },
            from: end_name(from),
            to: end_name(to),
            at: (!coil).then(|| point(&mut r)),
            angle_deg: (!coil).then(|| maybe(&mut r, |r| signed(r, 1e6))).flatten(),
            kx: v(&mut r),
            ky: v(&mut r),
            kr: v(&mut r),
            from_at,
            to_at,
            k: coil.then(|| non_negative(&mut r, MAX_VALUE)),
        });
    }
    let mut dashpots = Vec::new();
    for i in 0..r.below(3) {
        let (from, to, coil, from_at, to_at) = link_parts(&mut r);
        let v = |r: &mut Rng| {
            (!coil)
                .then(|| maybe(r, |r| non_negative(r, MAX_VALUE)))
                .flatten()
        };
        dashpots.push(DashpotFile {
            id: id(i, "d"),
            kind: if coil {
                LinkKind::Coil
            } else {
                LinkKind::Bushing
            },
            from: end_name(from),
            to: end_name(to),
            at: (!coil).then(|| point(&mut r)),
            angle_deg: (!coil).then(|| maybe(&mut r, |r| signed(r, 1e6))).flatten(),
            cx: v(&mut r),
            cy: v(&mut r),
            cr: v(&mut r),
            from_at,
            to_at,
            c: coil.then(|| non_negative(&mut r, MAX_VALUE)),
        });
    }
    let rayleigh = maybe(&mut r, |r| RayleighFile {
        alpha: maybe(r, |r| non_negative(r, 1e3)),
        beta: maybe(r, |r| non_negative(r, 1.0)),
    });
    let mut loads = Vec::new();
    for i in 0..r.below(5) {
        let kind = [
            LoadKind::Force,
            LoadKind::UnbalancePair,
            LoadKind::Unbalance,
            LoadKind::Periodic,
        ][if i == 0 { r.below(4) } else { r.below(3) }];
        let mut l = LoadFile::new(&id(i, "l"), kind, &id(r.below(n), "b"));
        l.at = maybe(&mut r, point);
        match kind {
            LoadKind::Force => {
                l.fx = maybe(&mut r, |r| signed(r, MAX_VALUE));
                l.fy = maybe(&mut r, |r| signed(r, MAX_VALUE));
                l.mz = maybe(&mut r, |r| signed(r, MAX_VALUE));
                l.phase_deg = maybe(&mut r, |r| signed(r, 1e6));
            }
            LoadKind::UnbalancePair | LoadKind::Unbalance => {
                l.mass = Some(wide(&mut r, 1e-12, MAX_VALUE));
                l.eccentricity = Some(wide(&mut r, 1e-12, 1e3));
                l.phase_deg = maybe(&mut r, |r| signed(r, 1e6));
                if kind == LoadKind::UnbalancePair {
                    l.direction_deg = maybe(&mut r, |r| signed(r, 1e6));
                } else {
                    l.spin = maybe(
                        &mut r,
                        |r| if r.below(2) == 0 { Spin::Ccw } else { Spin::Cw },
                    );
                }
            }
            LoadKind::Periodic => {
                l.base_hz = Some(wide(&mut r, 1e-6, MAX_FREQUENCY_HZ));
                let mut orders: Vec<u32> = (0..=8).filter(|_| r.below(3) == 0).collect();
                if orders.is_empty() {
                    orders.push(1);
                }
                l.harmonics = Some(
                    orders
                        .into_iter()
                        .map(|order| HarmonicFile {
                            order,
                            fx: maybe(&mut r, |r| signed(r, MAX_VALUE)),
                            fy: maybe(&mut r, |r| signed(r, MAX_VALUE)),
                            mz: maybe(&mut r, |r| signed(r, MAX_VALUE)),
                            phase_deg: (order > 0)
                                .then(|| maybe(&mut r, |r| signed(r, 1e6)))
                                .flatten(),
                        })
                        .collect(),
                );
            }
        }
        loads.push(l);
    }
    let analysis = maybe(&mut r, |r| {
        let spacing = maybe(r, |r| {
            if r.below(2) == 0 {
                Spacing::Linear
            } else {
                Spacing::Log
            }
        });
        let f_max = wide(r, 1e-3, MAX_FREQUENCY_HZ);
        let f_min = match r.below(3) {
            0 => Some(f_max * r.range(1e-6, 0.999)),
            1 if spacing != Some(Spacing::Log) => Some(0.0),
            // Omitted, the sweep starts at 0.1 Hz: the top must be above it.
            _ => None,
        };
        let f_max = if f_min.is_none() {
            f_max.max(0.2)
        } else {
            f_max
        };
        AnalysisFile {
            f_min_hz: f_min,
            f_max_hz: Some(f_max),
            points: maybe(r, |r| 2 + r.below(19_999) as u64),
            spacing,
            excitation_hz: maybe(r, |r| wide(r, 1e-9, MAX_FREQUENCY_HZ)),
            outputs: (0..r.below(4))
                .map(|k| OutputFile {
                    body: id(r.below(n), "b"),
                    at: maybe(r, point),
                    axis: Axis::ALL[r.below(3)],
                    label: (k % 2 == 0).then(|| texts.label.clone()),
                })
                .collect(),
        }
    });
    ModelFile {
        format: file::FORMAT.to_owned(),
        version: file::VERSION,
        name: texts.name.clone(),
        description: texts.description.clone(),
        bodies,
        springs,
        dashpots,
        rayleigh,
        loads,
        analysis,
    }
}

#[derive(Clone, Debug)]
struct Texts {
    id_prefix: String,
    name: Option<String>,
    description: Option<String>,
    label: String,
}

fn texts() -> impl Strategy<Value = Texts> {
    (
        "[a-zA-Z0-9_αβγ-]{1,8}",
        proptest::option::of("(?s).{0,40}"),
        proptest::option::of("(?s).{0,400}"),
        "(?s).{0,20}",
    )
        .prop_map(|(id_prefix, name, description, label)| Texts {
            id_prefix,
            name,
            description,
            label,
        })
}

fn view() -> impl Strategy<Value = LinkView> {
    let hz = prop_oneof![
        Just(None),
        Just(Some(0.0)),
        Just(Some(MAX_FREQUENCY_HZ)),
        (0.0..=MAX_FREQUENCY_HZ).prop_map(Some),
        // Tiny frequencies, down to the smallest subnormal.
        (1u64..0x3FF0_0000_0000_0000).prop_map(|bits| Some(f64::from_bits(bits))),
    ];
    (
        1..=share::MAX_MODE,
        any::<bool>(),
        hz,
        0..3usize,
        any::<bool>(),
        proptest::sample::subsequence((0..100).collect::<Vec<usize>>(), 0..8).prop_shuffle(),
    )
        .prop_map(
            |(mode, forced, excitation_hz, q, log_scale, hidden)| LinkView {
                mode,
                animation: if forced {
                    Animation::Forced
                } else {
                    Animation::Mode
                },
                excitation_hz,
                quantity: [
                    Quantity::Displacement,
                    Quantity::Velocity,
                    Quantity::Acceleration,
                ][q],
                log_scale,
                hidden,
            },
        )
}

/// The same bits: equal structures and equal written JSON (shortest round-trip numbers).
fn identical(a: &ModelFile, b: &ModelFile) -> bool {
    a == b && serde_json::to_string(a).unwrap() == serde_json::to_string(b).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn model_to_link_to_model_is_the_identity(seed in any::<u64>(), texts in texts(), view in view()) {
        let file = random_file(seed, &texts);
        let checked = Model::check(&file);
        prop_assert!(checked.is_ok(), "the generator made an invalid model: {}", checked.unwrap_err());
        let link = share::full_link(&file, &view);
        let back = share::decode(&link).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let carried = back.model.expect("a model");
        prop_assert!(identical(&carried.file, &file), "{:?}\n{:?}", carried.file, file);
        prop_assert_eq!(carried.model, checked.unwrap());
        prop_assert_eq!(back.view, view);
    }

    /// The generator of the other property tests, through a link.
    #[test]
    fn the_shared_random_models_survive_a_link(seed in any::<u64>(), bodies in 1usize..6, held in any::<bool>(), dashpots in any::<bool>()) {
        let (file, _) = Model::from_json(&common::random_model(seed, bodies, held, dashpots)).unwrap();
        let back = share::decode(&share::link(&file, &LinkView::default())).unwrap();
        prop_assert!(identical(&back.model.unwrap().file, &file));
    }

    #[test]
    fn view_to_link_to_view_is_the_identity(view in view(), example in any::<bool>()) {
        let fragment = if example {
            share::example_link("sdof", &view)
        } else {
            let (file, _) = damperlab::catalog::load("sdof").unwrap();
            share::full_link(&file, &view)
        };
        let back = share::decode(&fragment).unwrap().view;
        prop_assert_eq!(back.excitation_hz.map(f64::to_bits), view.excitation_hz.map(f64::to_bits));
        prop_assert_eq!(back, view);
    }

    /// Any text at all: decoding returns a link or an error, never panics.
    #[test]
    fn any_fragment_decodes_or_fails(text in "(?s).{0,300}", head in prop_oneof![Just(""), Just("#m1."), Just("#example=sdof&"), Just("m1.eNq")]) {
        let _ = share::decode(&format!("{head}{text}"));
    }
}

/// The generator reaches every part of the format, so the identity above covers it.
#[test]
fn the_random_models_use_every_part_of_the_format() {
    let texts = Texts {
        id_prefix: "b".to_owned(),
        name: None,
        description: None,
        label: "out".to_owned(),
    };
    let files: Vec<ModelFile> = (0..300).map(|seed| random_file(seed, &texts)).collect();
    let any = |f: &dyn Fn(&ModelFile) -> bool| files.iter().any(f);
    assert!(any(&|m| m
        .bodies
        .iter()
        .any(|b| b.guide_angle_deg.is_some())));
    assert!(any(&|m| m
        .bodies
        .iter()
        .any(|b| matches!(b.shape, Some(Shape::Circle(_))))));
    assert!(any(&|m| m.bodies.iter().any(|b| b.inertia.is_none())));
    assert!(any(&|m| m.springs.iter().any(|s| s.kind == LinkKind::Coil)));
    assert!(any(&|m| m.springs.iter().any(|s| s
        .kx
        .is_some_and(|k| k.to_bits() == (-0.0f64).to_bits()))));
    assert!(any(&|m| m
        .dashpots
        .iter()
        .any(|d| d.kind == LinkKind::Bushing)));
    for kind in [
        LoadKind::Force,
        LoadKind::UnbalancePair,
        LoadKind::Unbalance,
        LoadKind::Periodic,
    ] {
        assert!(any(&|m| m.loads.iter().any(|l| l.kind == kind)), "{kind:?}");
    }
    assert!(any(&|m| m
        .analysis
        .as_ref()
        .is_some_and(|a| a.spacing == Some(Spacing::Log))));
    assert!(any(&|m| m
        .analysis
        .as_ref()
        .is_some_and(|a| a.outputs.len() > 1)));
    assert!(any(&|m| m.bodies.iter().any(|b| b.mass == MIN_MASS)));
    assert!(any(&|m| m.bodies.iter().any(|b| b.mass == MAX_VALUE)));
    for f in &files {
        Model::check(f).unwrap();
    }
}

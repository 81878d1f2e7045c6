//! The banded direct sweep: a model with many dashpots whose DOFs couple only near neighbours
//! is swept by a banded LU of `K − ω²M + iωC` at each frequency (reported as `Method::Direct`),
//! where the modal route's Woodbury correction would cost order n r² per frequency. Held to
//! closed forms, to the modal route and to the dense direct solve, across the scales the
//! model format accepts; and the cases where it must hand over: beside a stiff joint (the
//! assembled matrices would lose the soft springs), below the rigid-body modes' resolution, and
//! on an undamped mode's pole.

mod common;

use common::model;
use damperlab::model::C64;
use damperlab::model::Model;
use damperlab::solver::{Analysis, Harmonic, Method, Quantity, Response, sweep_frequencies};
use std::f64::consts::TAU;
use wasm_bindgen_test::wasm_bindgen_test;

/// One body of [`chain`]: its mass, its spring and dashpot to ground (0: none), and the
/// spring to the next body (0: none).
#[derive(Clone, Copy)]
struct Cell {
    m: f64,
    k: f64,
    c: f64,
    link: f64,
}

/// Bodies guided along y, one per cell, each loaded by a unit force; the ground springs and
/// dashpots and the links as the cells say; `rayleigh` is α and β.
fn chain(cells: &[Cell], rayleigh: (f64, f64), f_hz: (f64, f64)) -> String {
    let mut bodies = Vec::new();
    let mut springs = Vec::new();
    let mut dashpots = Vec::new();
    let mut loads = Vec::new();
    for (j, cell) in cells.iter().enumerate() {
        let x = j as f64;
        let Cell { m, k, c, link } = *cell;
        bodies.push(format!(
            r#"{{"id": "b{j}", "mass": {m:e}, "position": [{x}, 0], "guide": ["y"]}}"#
        ));
        if k > 0.0 {
            springs.push(format!(
                r#"{{"id": "k{j}", "kind": "bushing", "from": "ground", "to": "b{j}", "at": [{x}, 0], "ky": {k:e}}}"#
            ));
        }
        if link > 0.0 && j + 1 < cells.len() {
            springs.push(format!(
                r#"{{"id": "l{j}", "kind": "bushing", "from": "b{j}", "to": "b{}", "at": [{}, 0], "ky": {link:e}}}"#,
                j + 1,
                x + 0.5
            ));
        }
        if c > 0.0 {
            dashpots.push(format!(
                r#"{{"id": "c{j}", "kind": "bushing", "from": "ground", "to": "b{j}", "at": [{x}, 0], "cy": {c:e}}}"#
            ));
        }
        loads.push(format!(
            r#"{{"id": "f{j}", "kind": "force", "body": "b{j}", "fy": {}}}"#,
            1.0 + 0.1 * j as f64
        ));
    }
    format!(
        r#"{{"format": "damperlab-model", "version": 1, "bodies": [{}], "springs": [{}],
            "dampers": [{}], "loads": [{}], "rayleigh": {{"alpha": {:e}, "beta": {:e}}},
            "analysis": {{"f_min_hz": {:e}, "f_max_hz": {:e}, "points": 200}}}}"#,
        bodies.join(","),
        springs.join(","),
        dashpots.join(","),
        loads.join(","),
        rayleigh.0,
        rayleigh.1,
        f_hz.0,
        f_hz.1
    )
}

/// `Method::Auto`'s response of every DOF at `hz` (its `banded_frequencies` say how many of
/// them the banded route solved; the others it handed to the modal route).
fn auto(a: &Analysis, m: &Model, hz: &[f64], quantity: Quantity) -> Response {
    let harmonic = Harmonic::new(&a.assembly, &a.modes, Method::Auto);
    harmonic.sweep(&a.assembly.harmonic_forces(m), None, hz, quantity)
}

/// The refined sweep's frequencies.
fn refined(a: &Analysis, m: &Model) -> Vec<f64> {
    sweep_frequencies(&m.sweep, &a.modes, a.poles.as_ref())
}

/// The largest `|x − y|` over `|y|`, and over the output's largest `|y|`, of two sweeps at the
/// same frequencies; they must agree on where a value is unbounded (`None`).
fn difference(x: &Response, y: &Response) -> (f64, f64) {
    assert_eq!(x.frequencies_hz, y.frequencies_hz);
    let (mut pointwise, mut of_peak) = (0.0f64, 0.0f64);
    for (o, (xs, ys)) in x.values.iter().zip(&y.values).enumerate() {
        let peak = ys.iter().flatten().map(|v| v.norm()).fold(0.0, f64::max);
        for (k, (a, b)) in xs.iter().zip(ys).enumerate() {
            match (a, b) {
                (Some(a), Some(b)) => {
                    let d = (a - b).norm();
                    pointwise = pointwise.max(d / b.norm());
                    of_peak = of_peak.max(d / peak);
                }
                (None, None) => {}
                _ => panic!(
                    "output {o} at {} Hz: {a:?} against {b:?}",
                    x.frequencies_hz[k]
                ),
            }
        }
    }
    (pointwise, of_peak)
}

/// Uncoupled oscillators, 1 g to 1000 t on springs up to 1e12 N/m (ω from 30 to 1000 rad/s,
/// ζ from 0.01 to 0.3): the band has width 0, and every DOF's response is its closed form
/// `F / (k − ω² m + iωc)` at every frequency of the refined sweep.
#[wasm_bindgen_test(unsupported = test)]
fn uncoupled_oscillators_from_a_gram_to_a_thousand_tonnes_follow_their_closed_form() {
    let n = 40;
    let cells: Vec<Cell> = (0..n)
        .map(|j| {
            let t = j as f64 / (n - 1) as f64;
            let m = 1e-3 * 1e9f64.powf(t);
            let w = 30.0 * (1000.0f64 / 30.0).powf(((j * 7) % n) as f64 / (n - 1) as f64);
            let zeta = 0.01 + 0.29 * ((j * 3) % 10) as f64 / 9.0;
            Cell {
                m,
                k: m * w * w,
                c: 2.0 * zeta * m * w,
                link: 0.0,
            }
        })
        .collect();
    let m = model(&chain(&cells, (0.0, 0.0), (1.0, 200.0)));
    let a = Analysis::new(&m).unwrap();
    let hz = refined(&a, &m);
    let r = auto(&a, &m, &hz, Quantity::Displacement);
    let banded = r.banded_frequencies;
    assert_eq!(r.method, Method::Direct, "the banded route");
    assert!(hz.len() > 200, "the refined sweep");
    // Only the points on an undamped frequency (these modes have no Rayleigh damping) go modal.
    assert!(
        banded + n >= hz.len() && banded > 0,
        "{banded} of {} banded",
        hz.len()
    );
    let mut worst = 0.0f64;
    for (j, cell) in cells.iter().enumerate() {
        for (f, x) in r.frequencies_hz.iter().zip(&r.values[j]) {
            let w = f * TAU;
            let exact =
                C64::new(1.0 + 0.1 * j as f64, 0.0) / C64::new(cell.k - w * w * cell.m, w * cell.c);
            let x = x.expect("damped: bounded");
            worst = worst.max((x - exact).norm() / exact.norm());
        }
    }
    assert!(worst < 1e-13, "relative error {worst:e}");
}

/// A chain of 30 bodies linked by springs, each with a dashpot to ground (30 dashpots for 30
/// DOFs: the modal route would solve the whole modal system at each frequency), at three
/// scales (kg and N/m; 1 g on 1e9 N/m; 100 t on 1e11 N/m), over the refined sweep (which has
/// a point on every mode's undamped frequency, damped here by α and β): the banded sweep, the
/// modal one and the dense direct solve agree.
#[wasm_bindgen_test(unsupported = test)]
fn a_linked_chain_with_a_dashpot_on_every_body_agrees_with_the_modal_and_dense_routes() {
    for (mass, stiffness) in [(1.0, 1.0), (1e-3, 1e6), (1e5, 1e8)] {
        let n = 30;
        let cells: Vec<Cell> = (0..n)
            .map(|j| {
                let s = 1.0 + 0.37 * ((j * 7 % 11) as f64 / 11.0);
                Cell {
                    m: mass * 2.0 * s,
                    k: stiffness * 900.0 * s,
                    c: (mass * stiffness).sqrt() * 4.0 / s,
                    link: stiffness * 1500.0 / s,
                }
            })
            .collect();
        let rate = (stiffness / mass).sqrt();
        let text = chain(&cells, (0.2 * rate, 2e-4 / rate), (0.1 * rate, 15.0 * rate));
        let m = model(&text);
        let a = Analysis::new(&m).unwrap();
        let hz = refined(&a, &m);
        let banded = auto(&a, &m, &hz, Quantity::Displacement);
        let count = banded.banded_frequencies;
        assert_eq!(
            banded.method,
            Method::Direct,
            "the banded route at {mass} kg"
        );
        // Rayleigh damping damps every mode: every frequency is the band's.
        assert_eq!(count, hz.len(), "{mass} kg");
        let modal = a.sweep(&m, None, Quantity::Displacement, Method::Modal);
        let (pointwise, of_peak) = difference(&banded, &modal);
        assert!(
            pointwise < 1e-9 && of_peak < 1e-12,
            "{mass} kg, {stiffness} N/m: banded against modal {pointwise:e} ({of_peak:e} of the peak)"
        );
        #[cfg(feature = "direct-solve")]
        {
            // Every fourth frequency (the dense solve is slow in the tests' debug build).
            let hz: Vec<f64> = banded.frequencies_hz.iter().step_by(4).copied().collect();
            let at = |method| a.response_at(&m, None, &hz, Quantity::Displacement, method);
            let (pointwise, of_peak) = difference(&at(Method::Auto), &at(Method::Direct));
            assert!(
                pointwise < 1e-11 && of_peak < 1e-13,
                "{mass} kg: banded against dense {pointwise:e} ({of_peak:e} of the peak)"
            );
        }
        // Velocity is the same solve times iω.
        let velocity = auto(&a, &m, &hz, Quantity::Velocity);
        let pairs = velocity.values[0].iter().zip(&banded.values[0]);
        for (f, (v, x)) in banded.frequencies_hz.iter().zip(pairs) {
            let (v, x) = (v.unwrap(), x.unwrap());
            assert!((v - x * C64::new(0.0, f * TAU)).norm() <= 1e-15 * v.norm());
        }
    }
}

/// One joint of 1e12 N/m among links of 1e3: the modes spread over more than
/// `RESOLVED` (1e-6) of the largest ω², where the assembled K rounds the soft springs at
/// 1e12's spacing, so the sweep stays modal; the same chain without the joint takes the band.
#[wasm_bindgen_test(unsupported = test)]
fn beside_a_stiff_joint_the_sweep_stays_modal() {
    let n = 40;
    let cell = |j: usize, joint: bool| Cell {
        m: 1.0,
        k: 1e3,
        c: 2.0,
        link: if joint && j == 20 { 1e12 } else { 1e3 },
    };
    for joint in [false, true] {
        let cells: Vec<Cell> = (0..n).map(|j| cell(j, joint)).collect();
        let m = model(&chain(&cells, (0.0, 0.0), (0.5, 20.0)));
        let a = Analysis::for_response(&m).unwrap();
        let r = auto(&a, &m, &[1.0, 5.0], Quantity::Displacement);
        let banded = r.banded_frequencies;
        let expected = if joint { Method::Modal } else { Method::Direct };
        assert_eq!(r.method, expected, "joint {joint}");
        assert_eq!(banded, if joint { 0 } else { 2 }, "joint {joint}");
    }
}

/// A free chain (no spring to ground, a dashpot on every body): one rigid-body mode, damped.
/// From 1e-6 Hz up, the frequencies where ω² is below `RESOLVED ω²_max` go to the modal route
/// (the assembled matrix would blur the rigid motion there), the rest to the band; all agree
/// with the modal sweep.
#[wasm_bindgen_test(unsupported = test)]
fn a_free_chain_is_swept_from_a_microhertz_and_agrees_with_the_modal_route() {
    let n = 60;
    let cells: Vec<Cell> = (0..n)
        .map(|j| Cell {
            m: 1.0 + 0.1 * (j % 5) as f64,
            k: 0.0,
            c: 0.5,
            link: 2e3,
        })
        .collect();
    let m = model(&chain(&cells, (0.0, 0.0), (1e-6, 20.0)));
    let a = Analysis::for_response(&m).unwrap();
    assert_eq!(a.modes.rigid.iter().filter(|&&r| r).count(), 1);
    let hz: Vec<f64> = (0..200)
        .map(|k| 1e-6 * 10f64.powf(k as f64 * 7.3 / 199.0))
        .collect();
    let banded = auto(&a, &m, &hz, Quantity::Displacement);
    let count = banded.banded_frequencies;
    assert_eq!(banded.method, Method::Direct);
    // Above RESOLVED ω²_max the band's, below it the modal route's.
    let top = a.modes.omega.last().unwrap();
    let above = hz
        .iter()
        .filter(|f| (*f * TAU).powi(2) >= 1e-6 * top * top)
        .count();
    assert_eq!(count, above);
    assert!(
        above > 50 && above < hz.len() - 50,
        "{above} of {}",
        hz.len()
    );
    let modal = a.response_at(&m, None, &hz, Quantity::Displacement, Method::Modal);
    let (pointwise, of_peak) = difference(&banded, &modal);
    // The largest difference is at 1 µHz, where both are modal: the whole modal system (which
    // `Auto` solves there, 60 dashpots for 60 modes) and the Woodbury correction differ by
    // 3e-11 beside the rigid mode's 1/ω², the peak.
    assert!(
        pointwise < 1e-9 && of_peak < 1e-10,
        "{pointwise:e} ({of_peak:e} of the peak)"
    );
}

/// Five bodies with neither dashpot nor Rayleigh damping beside a damped chain: at their exact
/// natural frequencies their DOFs are unbounded (`None`) and every other DOF keeps its finite
/// value, as on the modal route, which the band hands those frequencies to.
#[wasm_bindgen_test(unsupported = test)]
fn undamped_modes_on_their_pole_are_resonances_as_on_the_modal_route() {
    let n = 60;
    let cells: Vec<Cell> = (0..n)
        .map(|j| {
            let free = j >= n - 5;
            Cell {
                m: 1.0 + 0.2 * (j % 3) as f64,
                k: 1e3 * (1.0 + 0.3 * (j % 4) as f64),
                c: if free { 0.0 } else { 1.0 },
                link: if free || j == n - 6 { 0.0 } else { 800.0 },
            }
        })
        .collect();
    let m = model(&chain(&cells, (0.0, 0.0), (0.5, 20.0)));
    let a = Analysis::for_response(&m).unwrap();
    // The undamped bodies' own frequencies, exactly as the modes have them, and others between.
    let undamped: Vec<f64> = (n - 5..n)
        .map(|j| (cells[j].k / cells[j].m).sqrt())
        .map(|w| {
            let i = (0..a.modes.len())
                .min_by(|&p, &q| {
                    (a.modes.omega[p] - w)
                        .abs()
                        .total_cmp(&(a.modes.omega[q] - w).abs())
                })
                .unwrap();
            a.modes.omega[i] / TAU
        })
        .collect();
    let mut hz: Vec<f64> = (0..100).map(|k| 0.5 + 0.195 * k as f64).collect();
    hz.extend(&undamped);
    hz.sort_by(f64::total_cmp);
    let banded = auto(&a, &m, &hz, Quantity::Displacement);
    let count = banded.banded_frequencies;
    assert_eq!(banded.method, Method::Direct);
    // The undamped frequencies go modal, the others are the band's.
    assert_eq!(count, hz.len() - undamped.len());
    let modal = a.response_at(&m, None, &hz, Quantity::Displacement, Method::Modal);
    let (pointwise, of_peak) = difference(&banded, &modal);
    assert!(
        pointwise < 1e-9 && of_peak < 1e-12,
        "{pointwise:e} ({of_peak:e} of the peak)"
    );
    // At each undamped frequency its own body is a resonance and the damped chain is not.
    for f in &undamped {
        let k = hz.iter().position(|h| h == f).unwrap();
        let unbounded = (0..n).filter(|&j| banded.values[j][k].is_none()).count();
        assert!(unbounded >= 1, "a resonance at {f} Hz");
        assert!(
            banded.values[0][k].is_some(),
            "the damped chain's first body at {f} Hz"
        );
    }
}

/// 150 bodies with a dashpot on every fifth (30 dashpots for 150 DOFs: the modal route would
/// use its Woodbury correction, not the whole modal system), every DOF an output: the band
/// against the Woodbury sweep.
#[wasm_bindgen_test(unsupported = test)]
fn a_long_chain_with_few_dashpots_agrees_with_the_woodbury_sweep() {
    let n = 150;
    let cells: Vec<Cell> = (0..n)
        .map(|j| {
            let s = 1.0 + 0.37 * ((j * 7 % 11) as f64 / 11.0);
            Cell {
                m: 2.0 * s,
                k: 900.0 * s,
                c: if j % 5 == 0 { 4.0 } else { 0.0 },
                link: 1500.0 / s,
            }
        })
        .collect();
    let m = model(&chain(&cells, (0.2, 2e-4), (0.1, 15.0)));
    let a = Analysis::new(&m).unwrap();
    let hz = refined(&a, &m);
    let banded = auto(&a, &m, &hz, Quantity::Displacement);
    let count = banded.banded_frequencies;
    assert_eq!(banded.method, Method::Direct);
    assert_eq!(count, hz.len());
    let modal = a.response_at(&m, None, &hz, Quantity::Displacement, Method::Modal);
    let (pointwise, of_peak) = difference(&banded, &modal);
    assert!(
        pointwise < 1e-9 && of_peak < 1e-12,
        "{pointwise:e} ({of_peak:e} of the peak)"
    );
}

//! The method's tables (M, A, G, K = AᵀGA, C, Φ, M̂, K̂, Ĉ, modal amplitudes), the table
//! number format, and the sentences of the energy view.

mod common;

use std::f64::consts::TAU;

use common::{assert_close, builtin, model, random_model};
use damperlab::draw::advice;
use damperlab::draw::format::{Emphasis, cell, emphasis, eng};
use damperlab::draw::method::{MethodSteps, SIGNIFICANT_COUPLING, modal_amplitudes};
use damperlab::model::{C64, Model};
use damperlab::solver::{Analysis, Assembly, Energy, Harmonic, Method, uncoupled};
use nalgebra::DMatrix;
use wasm_bindgen_test::wasm_bindgen_test;

fn steps(m: &Model) -> (Analysis, MethodSteps) {
    let a = Analysis::new(m).unwrap();
    let s = MethodSteps::new(m, &a.assembly, &a.modes);
    (a, s)
}

fn models_under_test() -> Vec<(String, Model)> {
    let mut list: Vec<(String, Model)> = damperlab::catalog::MODELS
        .iter()
        .map(|e| (e.slug.to_owned(), Model::from_json(e.json).unwrap().1))
        .collect();
    for seed in 0..8 {
        let text = random_model(seed, 1 + seed as usize % 4, seed != 5, seed % 2 == 1);
        list.push((format!("random #{seed}"), model(&text)));
    }
    list
}

/// `|a − b| ≤ 4ε · scale`: equal to the rounding of sums whose terms have magnitude `scale`.
#[track_caller]
fn assert_rounding(a: f64, b: f64, scale: f64, what: &str) {
    assert!(
        (a - b).abs() <= 4.0 * f64::EPSILON * scale,
        "{what}: {a} vs {b} (scale {scale})"
    );
}

/// K of the tables is the assembled K, and is Σ_s B_sᵀ G_s B_s computed from each spring's
/// own tables of A and G, entry by entry; its entries are the sums of their sources; the
/// springs' rows of A stacked are the solver's adjacency matrix (what `damperlab matrices`
/// prints); C = αM + βK + C_d from its tables.
#[wasm_bindgen_test(unsupported = test)]
fn stiffness_is_the_sum_of_the_springs_parts() {
    for (name, m) in models_under_test() {
        let (a, s) = steps(&m);
        let n = a.assembly.len();
        assert_eq!(s.stiffness.values, a.assembly.stiffness, "{name}");
        assert_eq!(s.stiffness.row_names, a.assembly.dofs.names());
        let (adjacency, g) = Assembly::adjacency(&a.assembly.spring_rows, n);
        assert_eq!(s.adjacency.values, adjacency, "{name}");
        assert_eq!(s.stiffnesses.values.as_slice(), g.as_slice(), "{name}");
        for (k, spring) in s.springs.iter().enumerate() {
            let rows = s.spring_rows_of_a(k);
            assert_eq!(
                s.adjacency.row_names[rows.clone()],
                spring.a.row_names[..],
                "{name}"
            );
            assert_eq!(
                s.adjacency.values.rows(rows.start, 3),
                spring.a.values,
                "{name}"
            );
        }
        let mut sum = DMatrix::zeros(n, n);
        let mut magnitude = DMatrix::zeros(n, n);
        for (k, spring) in s.springs.iter().enumerate() {
            assert_eq!(spring.a.values.nrows(), 3);
            for r in 0..3 {
                assert_eq!(spring.g.values[(r, r)], g[3 * k + r], "{name}");
                for c in 0..n {
                    assert_eq!(spring.a.values[(r, c)], adjacency[(3 * k + r, c)], "{name}");
                }
            }
            let part = spring.a.values.transpose() * &spring.g.values * &spring.a.values;
            let abs_part =
                spring.a.values.abs().transpose() * spring.g.values.abs() * spring.a.values.abs();
            sum += &part;
            magnitude += &abs_part;
            let table = spring.part_table(&s.dofs);
            for i in 0..n {
                for j in 0..n {
                    assert_rounding(table.values[(i, j)], part[(i, j)], abs_part[(i, j)], &name);
                }
            }
        }
        for i in 0..n {
            for j in 0..n {
                let k_ij = s.stiffness.values[(i, j)];
                assert_rounding(k_ij, sum[(i, j)], magnitude[(i, j)], &name);
                let sources = s.entry_sources(i, j);
                let total: f64 = sources.iter().map(|e| e.value).sum();
                assert_rounding(total, k_ij, magnitude[(i, j)], &name);
                if sources.is_empty() {
                    assert_eq!(k_ij, 0.0, "{name}");
                } else if let Some(fractions) =
                    sources.iter().map(|e| e.fraction).sum::<Option<f64>>()
                {
                    assert!(
                        (fractions - 1.0).abs() <= 1e-12 * magnitude[(i, j)] / k_ij.abs(),
                        "{name} ({i}, {j}): {fractions} {k_ij} {:?}",
                        sources
                    );
                } else {
                    assert!(
                        k_ij.abs() < 1e-4 * magnitude[(i, j)],
                        "{name}: no fractions for {k_ij}"
                    );
                }
                for e in &sources {
                    assert_eq!(
                        e.significant,
                        s.spring_entries(e.spring).contains(&(i, j)),
                        "{name}"
                    );
                }
            }
        }
        // C = αM + βK + C_d, each from its own table.
        let c = &s.rayleigh_mass.values + &s.rayleigh_stiffness.values + &s.dashpot_damping.values;
        for i in 0..n {
            for j in 0..n {
                let scale = c[(i, j)].abs() + s.damping.values[(i, j)].abs();
                assert_rounding(c[(i, j)], s.damping.values[(i, j)], scale, &name);
            }
        }
        assert_eq!(s.damping.values, a.assembly.damping);
        let mut cd = DMatrix::zeros(n, n);
        for d in &s.dashpots {
            cd += d.a.values.transpose() * &d.g.values * &d.a.values;
        }
        assert!(
            (cd - &s.dashpot_damping.values).amax()
                <= 1e-12 * s.dashpot_damping.values.amax().max(1e-300)
        );
    }
}

/// The paper's block by hand: bushings at (±0.15, −0.10) m with k_x = 2500, k_y = 7100 N/m,
/// the damper's coil of 710 N/m on top. K_xx = 2·2500, K_yy = 2·7100 + 710,
/// K_x,rz = 2·2500·0.10 = 500 (a quarter… half from each bushing), K_rz,rz =
/// 2·(2500·0.10² + 7100·0.15²) = 369.5, and K_y,rz = −7100·0.15 + 7100·0.15 = 0: the two
/// bushings cancel, so the entry is blank but made of two contributions.
#[wasm_bindgen_test(unsupported = test)]
fn paper_block_by_hand() {
    let (_, m, a) = builtin("paper-block-damper");
    let s = MethodSteps::new(&m, &a.assembly, &a.modes);
    assert_eq!(s.dofs, ["block.x", "block.y", "block.rz", "damper.y"]);
    let k = &s.stiffness.values;
    assert_close(k[(0, 0)], 5000.0, 1e-12);
    assert_close(k[(1, 1)], 14910.0, 1e-12);
    assert_close(k[(0, 2)], 500.0, 1e-12);
    assert_close(k[(2, 2)], 369.5, 1e-12);
    assert_close(k[(1, 3)], -710.0, 1e-12);
    // The two bushings cancel exactly (7100 · ∓0.15), and the vertical coil, whose line runs
    // through the centre, adds nothing: a blank zero, made of two contributions that cancel.
    assert_eq!(k[(1, 2)], 0.0);
    assert_eq!(s.stiffness.emphasis(1, 2), Emphasis::Zero);
    let y_rz = s.entry_sources(1, 2);
    assert_eq!(y_rz.iter().map(|e| e.spring).collect::<Vec<_>>(), [0, 1]);
    assert_close(y_rz[0].value, -1065.0, 1e-12);
    assert_close(y_rz[1].value, 1065.0, 1e-12);
    assert!(y_rz[0].significant && y_rz[1].significant);
    assert!(
        y_rz.iter().all(|e| e.fraction.is_none()),
        "the bushings cancel"
    );
    // Nothing couples the block's x and y, with the damper's vertical coil or without: an
    // exact, blank zero that no spring makes up. (cos 90° in doubles, 6.1e-17, used to leave
    // rounding there and in the coil's row of A; the coil's direction is exact now.)
    let (_, plain, pa) = builtin("paper-block");
    let ps = MethodSteps::new(&plain, &pa.assembly, &pa.modes);
    for (steps, name) in [(&ps, "paper-block"), (&s, "paper-block-damper")] {
        assert_eq!(steps.stiffness.values[(0, 1)], 0.0, "{name}");
        assert_eq!(steps.stiffness.cell(0, 1).text, "", "{name}");
        assert_eq!(steps.stiffness.emphasis(0, 1), Emphasis::Zero, "{name}");
        assert!(steps.entry_sources(0, 1).is_empty(), "{name}");
    }
    let x_rz: Vec<_> = s
        .entry_sources(0, 2)
        .into_iter()
        .filter(|e| e.significant)
        .collect();
    assert_eq!(x_rz.iter().map(|e| e.spring).collect::<Vec<_>>(), [0, 1]);
    for e in &x_rz {
        assert_close(e.value, 250.0, 1e-12);
        assert_close(e.fraction.unwrap(), 0.5, 1e-12);
    }
    // The vertical coil: its axial row is (0, −1, 0 | 1) in block.x, block.y, block.rz and
    // damper.y, with an exact zero for block.x.
    let coil = &s.springs[2];
    assert_eq!(
        coil.a.row_names,
        ["damper-spring.axial", "damper-spring.y", "damper-spring.r"]
    );
    assert_eq!(coil.a.values[(0, 0)], 0.0);
    assert_eq!(coil.a.emphasis(0, 0), Emphasis::Zero);
    assert_eq!(coil.a.cell(0, 1).text, "-1");
    assert_eq!(coil.a.cell(0, 3).text, "1");
    assert_eq!(s.spring_entries(2), [(1, 1), (1, 3), (3, 1), (3, 3)]);
    assert_eq!(
        k[(0, 3)],
        0.0,
        "the vertical coil does not join block.x and damper.y"
    );
    assert_eq!(s.stiffness.emphasis(0, 3), Emphasis::Zero);
    assert_eq!(s.stiffness.emphasis(0, 2), Emphasis::Normal);
    assert_eq!(s.stiffness.cell(2, 2).text, "369.5");
    assert_eq!(s.stiffness.cell(1, 1).text, "14.91e3");
    // The bushings touch the block's three DOFs, not the damper's.
    assert_eq!(s.springs[0].dofs, [0, 1, 2]);
    assert_eq!(
        s.spring_entries(0).len(),
        7,
        "x–x, x–rz, y–y, y–rz, rz–rz and symmetric"
    );
    assert_eq!(s.mass.cell(0, 1).text, "");
    assert_eq!(s.mass.cell(2, 2).text, "108.3e-3");
}

/// ΦᵀMΦ = I, ΦᵀKΦ = diag(ω²), diag ΦᵀCΦ = the solver's modal damping; with Rayleigh damping
/// ζ = α/(2ω) + βω/2 and Ĉ has no couplings; Φ is the solver's.
#[wasm_bindgen_test(unsupported = test)]
fn modal_matrices() {
    for (name, m) in models_under_test() {
        let (a, s) = steps(&m);
        let n = a.modes.len();
        assert_eq!(s.shapes.values, a.modes.shapes);
        assert_eq!(
            s.mode_names.first().map(String::as_str),
            (n > 0).then_some("φ1")
        );
        let lambda_max = a.modes.omega.last().unwrap().powi(2);
        for i in 0..n {
            for j in 0..n {
                let delta = if i == j { 1.0 } else { 0.0 };
                assert!(
                    (s.modal_mass.values[(i, j)] - delta).abs() < 1e-12,
                    "{name}"
                );
                let w2 = if i == j {
                    a.modes.omega[i].powi(2)
                } else {
                    0.0
                };
                // A rigid-body mode's ω is reported as 0; its computed φᵀKφ is rounding, a
                // few n ε ω²_max at most.
                let tol = if i == j && a.modes.rigid[i] {
                    1e-10 * lambda_max
                } else {
                    1e-12 * lambda_max
                };
                assert!(
                    (s.modal_stiffness.values[(i, j)] - w2).abs() <= tol,
                    "{name}"
                );
            }
            // Two routes to Ĉ_ii (the table's ΦᵀCΦ through the assembled C, the solver's sum
            // link by link): each is good to rounding of the table's largest entry.
            let c_max = s.modal_damping.values.amax();
            assert!(
                (s.modal_damping.values[(i, i)] - a.modes.modal_damping[i]).abs()
                    <= 1e-12 * c_max.max(a.modes.modal_damping[i].abs()),
                "{name}: Ĉ_{i}{i} {} vs {}",
                s.modal_damping.values[(i, i)],
                a.modes.modal_damping[i]
            );
            let step = s.modes[i];
            assert_eq!(step.rigid, a.modes.rigid[i]);
            if !step.rigid && a.assembly.is_proportional() {
                let w = a.modes.omega[i];
                let zeta = m.alpha / (2.0 * w) + m.beta * w / 2.0;
                assert!(
                    (step.zeta_diagonal.unwrap() - zeta).abs() <= 1e-12 * zeta.max(1e-300),
                    "{name}"
                );
                assert!((step.zeta_exact.unwrap() - zeta).abs() <= 1e-12 * zeta.max(1e-300));
            }
        }
        if a.assembly.is_proportional() {
            assert!(s.couplings.is_empty(), "{name}");
            assert!(!s.modes_couple());
        }
    }
}

/// Den Hartog's absorber: the dashpot between the masses gives Ĉ an off-diagonal term
/// `c (φ₁ₐ − φ₁ₘ)(φ₂ₐ − φ₂ₘ)`, large beside the gap of the two close modes, so the modes
/// couple: treating them as independent misses much of the response.
#[wasm_bindgen_test(unsupported = test)]
fn a_dashpot_couples_the_modes() {
    let (_, m, a) = builtin("den-hartog-absorber");
    let s = MethodSteps::new(&m, &a.assembly, &a.modes);
    assert_eq!(s.couplings.len(), 1);
    let coupling = s.couplings[0];
    assert_eq!((coupling.i, coupling.j), (0, 1));
    let phi = &a.modes.shapes;
    let c = m.dashpots[0].values[0];
    let expected = c * (phi[(1, 0)] - phi[(0, 0)]) * (phi[(1, 1)] - phi[(0, 1)]);
    assert_close(coupling.value, expected, 1e-12);
    assert_close(s.modal_damping.values[(0, 1)], expected, 1e-12);
    let (w1, w2) = (a.modes.omega[0], a.modes.omega[1]);
    let c_hat = &s.modal_damping.values;
    let leak = |we: f64, wo: f64, c_oo: f64| {
        we * expected.abs() / C64::new(wo * wo - we * we, we * c_oo).norm()
    };
    let index = leak(w1, w2, c_hat[(1, 1)]).max(leak(w2, w1, c_hat[(0, 0)]));
    assert_close(coupling.index.unwrap(), index, 1e-12);
    assert!(index > SIGNIFICANT_COUPLING && coupling.significant && s.modes_couple());
    // Both modes keep an exact ζ (state-space eigenvalues) beside the diagonal estimate.
    for step in &s.modes {
        assert!(step.zeta_exact.is_some() && step.zeta_diagonal.is_some());
    }
}

/// At a frequency: q_i = p_i / (ω_i² − ω² + iωĈ_ii) has |q| = |p| D / ω_i² and lags p by θ,
/// with w = ω/ω_i, D = 1/√((1 − w²)² + (2ζw)²), θ = atan2(2ζw, 1 − w²); with Rayleigh
/// damping it is the exact modal coordinate of the response; with dashpots ΦᵀMX (the exact
/// one) rebuilds the direct solution, and differs from the decoupled one.
#[wasm_bindgen_test(unsupported = test)]
fn modal_amplitudes_and_phases() {
    let (_, m, a) = builtin("paper-block-damper");
    for f_hz in [1.0, 3.2724, 5.9974, 8.0] {
        let list = modal_amplitudes(&m, &a.assembly, &a.modes, f_hz);
        let omega = f_hz * TAU;
        let force = a.assembly.harmonic_forces(&m).at(omega);
        for (i, amp) in list.iter().enumerate() {
            let wi = a.modes.omega[i];
            let w = omega / wi;
            let zeta = a.modes.modal_damping[i] / (2.0 * wi);
            let d = 1.0 / ((1.0 - w * w).powi(2) + (2.0 * zeta * w).powi(2)).sqrt();
            let theta = (2.0 * zeta * w).atan2(1.0 - w * w);
            let p: C64 = (0..a.assembly.len())
                .map(|k| force[k] * a.modes.shapes[(k, i)])
                .sum();
            assert!((amp.force - p).norm() <= 1e-12 * p.norm().max(1e-300));
            assert_close(amp.ratio.unwrap(), w, 1e-12);
            assert_close(amp.magnification.unwrap(), d, 1e-12);
            assert_close(amp.phase_lag_deg.unwrap(), theta.to_degrees(), 1e-12);
            let q = amp.coordinate.unwrap();
            if p.norm() > 1e-9 * force.norm() {
                assert_close(q.norm(), p.norm() * d / (wi * wi), 1e-12);
                let lag = (p / q).arg();
                assert!(
                    (lag - theta).abs() < 1e-9,
                    "mode {}: {lag} vs {theta}",
                    i + 1
                );
            }
            let exact = amp.exact.unwrap();
            assert!(
                (exact - q).norm()
                    <= 1e-9
                        * list
                            .iter()
                            .map(|x| x.exact.unwrap().norm())
                            .fold(0.0, f64::max)
            );
        }
    }

    let (_, m, a) = builtin("den-hartog-absorber");
    let omega = a.modes.omega[0];
    let list = modal_amplitudes(&m, &a.assembly, &a.modes, omega / TAU);
    let f = a.assembly.harmonic_forces(&m).at(omega);
    let direct = Harmonic::new(&a.assembly, &a.modes, Method::Direct).solve(omega, &f);
    for k in 0..a.assembly.len() {
        let rebuilt: C64 = list
            .iter()
            .enumerate()
            .map(|(i, amp)| amp.exact.unwrap() * a.modes.shapes[(k, i)])
            .sum();
        assert!((rebuilt - direct.x[k]).norm() <= 1e-9 * direct.x.norm());
    }
    let (q, exact) = (list[0].coordinate.unwrap(), list[0].exact.unwrap());
    assert!((q - exact).norm() > 0.05 * exact.norm(), "{q} vs {exact}");
}

/// An undamped mode exactly at its frequency has no finite modal coordinate.
#[wasm_bindgen_test(unsupported = test)]
fn an_undamped_resonance_is_unbounded_not_infinite() {
    let (_, m, a) = builtin("two-dof-absorber");
    let f = a.modes.frequency_hz(0);
    let list = modal_amplitudes(&m, &a.assembly, &a.modes, f);
    assert_eq!(list[0].coordinate, None);
    assert_eq!(list[0].exact, None);
    assert_eq!(list[0].magnification, None);
    assert_eq!(
        list[0].phase_lag_deg, None,
        "undefined: it jumps from 0 to 180°"
    );
    assert!(list[1].coordinate.unwrap().norm().is_finite());
}

/// Engineering notation: mantissa in [1, 1000), exponent a multiple of 3, rounding carried.
#[wasm_bindgen_test(unsupported = test)]
fn engineering_format() {
    assert_eq!(eng(12345.6, 4), "12.35e3");
    assert_eq!(eng(-0.0047, 2), "-4.7e-3");
    assert_eq!(eng(0.15, 4), "150e-3");
    assert_eq!(eng(7.1, 4), "7.1");
    assert_eq!(eng(369.5, 4), "369.5");
    assert_eq!(eng(999.96, 4), "1e3");
    assert_eq!(eng(1e12, 4), "1e12");
    assert_eq!(eng(-2.5e-10, 4), "-250e-12");
    assert_eq!(eng(1.0, 4), "1");
    assert_eq!(eng(0.0, 4), "0");
    assert_eq!(eng(f64::NAN, 4), "—");
    assert_eq!(eng(f64::INFINITY, 4), "—");
    assert_eq!(cell(0.0, 5.0).text, "");
    assert_eq!(cell(0.0, 5.0).emphasis, Emphasis::Zero);
    assert_eq!(emphasis(4e-4, 5.0), Emphasis::Small);
    assert_eq!(emphasis(6e-4, 5.0), Emphasis::Normal);
    assert_eq!(emphasis(1e-30, 0.0), Emphasis::Normal);
    // Rounding (K's −6.1e-14 beside 1884) reads ≈0, greyed; a small value above rounding
    // keeps its number, greyed.
    assert_eq!(
        cell(-6.1e-14, 1884.0),
        damperlab::draw::format::Cell {
            text: "≈0".into(),
            emphasis: Emphasis::Small
        }
    );
    assert_eq!(
        cell(-6.1e-8, 1884.0),
        damperlab::draw::format::Cell {
            text: "-61e-9".into(),
            emphasis: Emphasis::Small
        }
    );
}

/// A light body's small numbers are not greyed beside a heavy one's: M and K judge each
/// entry against its own rows and columns, not against the table's largest; Φ judges each
/// entry against its mode's largest motion.
#[wasm_bindgen_test(unsupported = test)]
fn small_numbers_of_a_light_body_are_not_greyed() {
    let m = model(
        r#"{"format": "damperlab-model", "version": 1,
        "bodies": [{"id": "machine", "mass": 500.0, "position": [0, 0], "guide": ["y"]},
                   {"id": "sensor", "mass": 1e-6, "position": [0, 0.5], "guide": ["y"]}],
        "springs": [{"id": "mounts", "kind": "bushing", "from": "ground", "to": "machine", "at": [0, 0], "ky": 2e7},
                    {"id": "glue", "kind": "bushing", "from": "machine", "to": "sensor", "at": [0, 0.5], "ky": 50}]}"#,
    );
    let (_, s) = steps(&m);
    assert_eq!(s.mass.emphasis(1, 1), Emphasis::Normal);
    assert_eq!(s.stiffness.emphasis(1, 1), Emphasis::Normal);
    assert_eq!(s.stiffness.emphasis(0, 1), Emphasis::Normal);
    assert_eq!(s.stiffness.cell(1, 1).text, "50");
    // The sensor rides on the machine in mode 1 (as far as it): not greyed. In the
    // sensor's own mode (50 N/m on 1 mg) the machine moves by 2e-9 of it: greyed.
    assert_eq!(s.shapes.emphasis(0, 0), Emphasis::Normal);
    assert_eq!(s.shapes.emphasis(1, 0), Emphasis::Normal);
    // It follows with the static amplification 1/(1 − ω₁²/ω_s²) = 1/(1 − 4e4/5e7).
    assert_close(
        s.shapes.values[(1, 0)] / s.shapes.values[(0, 0)],
        1.0 / (1.0 - 4e4 / 5e7),
        1e-6,
    );
    assert_eq!(s.shapes.emphasis(1, 1), Emphasis::Normal);
    assert_eq!(s.shapes.emphasis(0, 1), Emphasis::Small);
}

/// The sentences: the dominant spring, ties named in model order, repeated frequencies, no
/// advice for a rigid-body mode, and the coupling note.
#[wasm_bindgen_test(unsupported = test)]
fn advice_sentences() {
    let (_, m, a) = builtin("two-dof-absorber");
    let e = Energy::new(&m, &a.assembly, &a.modes);
    let first = advice::raise_mode(&m, &e, 0).unwrap();
    assert_eq!(
        first,
        format!(
            "To raise mode 1 ({} Hz) most, stiffen spring “main-spring”: it holds 56 % of the mode's strain energy, so 10 % more stiffness raises the frequency by about 2.8 %.",
            damperlab::draw::format::sig(a.modes.frequency_hz(0), 4)
        )
    );
    assert!(advice::raise_mode(&m, &e, 1).unwrap().contains("mode 2 "));
    assert!(
        advice::raise_mode(&m, &e, 1)
            .unwrap()
            .contains("“absorber-spring”")
    );

    let (_, m, a) = builtin("engine-mount");
    let e = Energy::new(&m, &a.assembly, &a.modes);
    let text = advice::raise_mode(&m, &e, 1).unwrap();
    assert!(
        text.contains("stiffen spring “mount-left” or “mount-right”: each holds 50 %"),
        "{text}"
    );

    let free = model(
        r#"{"format": "damperlab-model", "version": 1,
        "bodies": [{"id": "a", "mass": 1, "inertia": 0.1, "position": [0, 0]}, {"id": "b", "mass": 2, "inertia": 0.1, "position": [1, 0]}],
        "springs": [{"id": "link", "kind": "coil", "from": "a", "to": "b", "from_at": [0, 0], "to_at": [1, 0], "k": 100}]}"#,
    );
    let a = Analysis::new(&free).unwrap();
    let e = Energy::new(&free, &a.assembly, &a.modes);
    assert!(a.modes.rigid[0]);
    assert_eq!(advice::raise_mode(&free, &e, 0), None);
    let last = a.modes.len() - 1;
    assert!(
        advice::raise_mode(&free, &e, last)
            .unwrap()
            .contains("“link”: it holds 100 %")
    );

    let disc = model(
        r#"{"format": "damperlab-model", "version": 1,
        "bodies": [{"id": "disc", "mass": 3.0, "position": [0, 0], "shape": {"circle": 0.1}}],
        "springs": [{"id": "hub", "kind": "bushing", "from": "ground", "to": "disc", "at": [0, 0], "kx": 3000, "ky": 3000, "kr": 2}]}"#,
    );
    let a = Analysis::new(&disc).unwrap();
    let e = Energy::new(&disc, &a.assembly, &a.modes);
    let repeated = (0..3).find(|&i| e.modes[i].is_repeated()).unwrap();
    assert!(
        advice::raise_mode(&disc, &e, repeated)
            .unwrap()
            .contains("share this frequency")
    );

    let (_, _, a) = builtin("sdof");
    assert_eq!(
        advice::uncoupled_note(&uncoupled(&a.assembly)),
        "No spring couples one DOF to another: each estimate is a natural frequency."
    );
    let (_, _, a) = builtin("car-bounce-pitch");
    let note = advice::uncoupled_note(&uncoupled(&a.assembly));
    assert!(note.contains("car.y and car.rz, coupling 0.29"), "{note}");
}

//! The run-up (`solver::runup`): Newmark's average-acceleration method against the closed-form
//! steady state of the SDOF model and the harmonic solver at a fixed speed, against the energy
//! balance, the passage through a resonance, and the limits on a request.

mod common;

use std::f64::consts::{PI, TAU};

use damperlab::model::{C64, Model};
use damperlab::solver::runup::{MAX_DURATION_S, MAX_SAMPLES, MAX_STEPS, MAX_WORK, plan};
use damperlab::solver::{
    Analysis, DamperRequest, Harmonic, Method, Quantity, RunUp, RunUpRequest, Target, Tuning,
    add_damper, design_damper, run_up,
};
use nalgebra::DVector;
use wasm_bindgen_test::wasm_bindgen_test;

fn request(model: &Model, from_hz: f64, to_hz: f64, duration_s: f64) -> RunUpRequest {
    RunUpRequest {
        from_hz,
        to_hz,
        duration_s,
        outputs: model.outputs.clone(),
        quantity: Quantity::Displacement,
        max_samples: MAX_SAMPLES,
    }
}

/// The speed at which the method's steady state is the true one: `(2/Δt) tan(ωΔt/2)` (it is
/// the trapezoidal rule, whose response to `e^{iωt}` is the exact one at that frequency).
fn warped(omega: f64, dt: f64) -> f64 {
    2.0 / dt * (omega * dt / 2.0).tan()
}

/// An SDOF model: mass m (kg) guided vertically on a spring k (N/m), mass-proportional
/// damping α for ζ = 2 % (`α = 2ζω_n`), force F vertical.
fn sdof(m: f64, k: f64, f: f64) -> Model {
    let alpha = 0.04 * (k / m).sqrt();
    common::model(&format!(
        r#"{{"format": "damperlab-model", "version": 1,
            "bodies": [{{"id": "mass", "mass": {m:e}, "position": [0, 0], "guide": ["y"]}}],
            "springs": [{{"id": "k", "kind": "coil", "from": "ground", "to": "mass", "from_at": [0, -0.2], "to_at": [0, 0], "k": {k:e}}}],
            "rayleigh": {{"alpha": {alpha:e}}},
            "loads": [{{"id": "f", "kind": "force", "body": "mass", "fy": {f:e}}}],
            "analysis": {{"outputs": [{{"body": "mass", "axis": "y"}}]}}}}"#
    ))
}

/// The SDOF model at a fixed speed, from rest: once the transient has decayed (as
/// `e^{−ζω_n t}`, to 1.7e-5 after `11/(ζω_n)`; 28 s for the built-in model: m = 10 kg,
/// k = 4000 N/m, c = α m = 8 N·s/m, F = 10 N) the response is `Re(X e^{iωt})`,
/// `X = F/(k − mω² + iωc)`, at the speed the method warps ω to — to 1e-4 of |X| — and differs
/// from the true speed's closed form by no more than the warping changes X. The warp is
/// `(ωΔt)²/12`, below 3.3e-4 of ω at 100 steps per period: a shift of the whole curve by
/// 0.033 % in speed (its peak keeps its height), which exactly at the resonance (ζ = 2 %)
/// changes |X| by about `3.3e-4/ζ` = 1.6 %. The envelope then equals the steady-state
/// amplitude |X|. Below, above and at the resonance, and across the accepted range: a 1 mg
/// mass on 4e-4 N/m, a gram on 1e9 N/m (159 kHz), 2.5e9 kg on 1e12 N/m.
#[wasm_bindgen_test(unsupported = test)]
fn sdof_at_a_fixed_speed_reaches_the_closed_form_steady_state() {
    let (_, builtin, _) = common::builtin("sdof");
    for (m, k, f) in [
        (10.0, 4000.0, 10.0),
        (1e-6, 4e-4, 1e-6),
        (1e-3, 1e9, 1e6),
        (2.5e9, 1e12, 1e9),
    ] {
        let model = sdof(m, k, f);
        if m == 10.0 {
            // The built-in model is this one.
            assert_eq!(
                (model.alpha, model.bodies[0].mass),
                (builtin.alpha, builtin.bodies[0].mass)
            );
        }
        let a = Analysis::new(&model).unwrap();
        let omega_n = (k / m).sqrt();
        let zeta = 0.02;
        let c = 2.0 * zeta * omega_n * m;
        let x_of = |w: f64| C64::new(f, 0.0) / C64::new(k - m * w * w, w * c);
        let settled = 11.0 / (zeta * omega_n);
        for ratio in [0.6, 1.0, 1.6] {
            let speed = ratio * omega_n / TAU;
            let r = run_up(&model, &a, &request(&model, speed, speed, 1.08 * settled)).unwrap();
            let dt = r.plan.step_s;
            assert_eq!(r.plan.sample_every, 1);
            let w = speed * TAU;
            let (exact, discrete) = (x_of(w), x_of(warped(w, dt)));
            let shift = warped(w, dt) / w - 1.0;
            assert!(shift > 0.0 && shift < 3.3e-4, "{speed} Hz: {shift}");
            let warp = (discrete - exact).norm() / exact.norm();
            assert!(warp < 1.1 * shift / zeta, "{speed} Hz: {warp}");
            let y = &r.outputs[0].response;
            let mut checked = 0;
            for (i, &t) in r.time_s.iter().enumerate() {
                if t < settled {
                    continue;
                }
                let e = C64::from_polar(1.0, w * t);
                let (d, x) = ((discrete * e).re, (exact * e).re);
                assert!(
                    (y[i] - d).abs() <= 1e-4 * discrete.norm(),
                    "m {m}, k {k}, {speed} Hz, t = {t}: {} vs {d}",
                    y[i]
                );
                assert!((y[i] - x).abs() <= (warp + 1e-4) * exact.norm());
                checked += 1;
            }
            assert!(checked > 100);
            // Within a revolution of the end the envelope is the amplitude, to the sampling of
            // the peak (at least 100 steps per period: 1 − cos(π/100) < 5e-4).
            let last = *r.outputs[0].envelope.last().unwrap();
            assert!(
                (last / discrete.norm() - 1.0).abs() < 1e-3,
                "{last} vs {}",
                discrete.norm()
            );
        }
    }
}

/// A 1 g sensor on a 1e12 N/m joint to the SDOF's mass: its own mode (5 MHz) lies far above
/// the cut-off, so the step does not resolve it; the method keeps it bounded and the sensor
/// follows the mass quasi-statically, as the harmonic solver says: to 1e-4 of the amplitude.
#[wasm_bindgen_test(unsupported = test)]
fn a_stiff_joint_above_the_cut_off_stays_quasi_static() {
    let model = common::model(
        r#"{"format": "damperlab-model", "version": 1,
            "bodies": [{"id": "mass", "mass": 10, "position": [0, 0], "guide": ["y"]},
                       {"id": "sensor", "mass": 1e-3, "position": [0, 0.1], "guide": ["y"]}],
            "springs": [{"id": "k", "kind": "coil", "from": "ground", "to": "mass", "from_at": [0, -0.2], "to_at": [0, 0], "k": 4000},
                        {"id": "joint", "kind": "coil", "from": "mass", "to": "sensor", "from_at": [0, 0], "to_at": [0, 0.1], "k": 1e12}],
            "rayleigh": {"alpha": 0.8},
            "loads": [{"id": "f", "kind": "force", "body": "mass", "fy": 10}],
            "analysis": {"outputs": [{"body": "mass", "axis": "y"}, {"body": "sensor", "axis": "y"}]}}"#,
    );
    let a = Analysis::new(&model).unwrap();
    let speed = 2.5;
    let r = run_up(&model, &a, &request(&model, speed, speed, 30.0)).unwrap();
    assert!(r.plan.resolved_hz < 4.0, "{:?}", r.plan);
    let w = speed * TAU;
    let load = a.assembly.harmonic_forces(&model).at(w);
    let x = Harmonic::new(&a.assembly, &a.modes, Method::Auto)
        .solve(warped(w, r.plan.step_s), &load)
        .x;
    let scale = x[0].norm();
    for (i, &t) in r.time_s.iter().enumerate().filter(|(_, t)| **t > 28.0) {
        for o in 0..2 {
            let expected = (x[o] * C64::from_polar(1.0, w * t)).re;
            let got = r.outputs[o].response[i];
            assert!(
                (got - expected).abs() <= 1e-4 * scale,
                "output {o}, t = {t}: {got} vs {expected}"
            );
        }
    }
}

/// A multi-DOF model under its own unbalanced motors at a fixed speed (5 Hz, the load
/// `2 m e ω²` along y at (0.05, 0), so it also rocks the block), with Rayleigh damping, and
/// again with a Den Hartog damper (a dashpot): after 98 s (fifteen decay times of the most
/// lightly damped mode, ζ = 0.76 % at 3.27 Hz, which the start from rest excites: the block's
/// sideways output is 40 times smaller than its start-up transient) every output follows the harmonic solver's steady state
/// `Re(c·X e^{iθ})`, `X = Z(ω')⁻¹ F(ω)`: the load at the true speed, the dynamics at the warped
/// one.
#[wasm_bindgen_test(unsupported = test)]
fn unbalance_at_a_fixed_speed_follows_the_harmonic_solver() {
    let (file, block, a) = common::builtin("paper-block");
    let damper = DamperRequest {
        body: 0,
        at: [0.0, 0.1],
        direction_deg: 90.0,
        target: Target::Mode(2),
        mass_ratio: 0.05,
    };
    let design = design_damper(&block, &a.assembly, &a.modes, &damper, Tuning::DenHartog).unwrap();
    let damped = Model::check(&add_damper(&file, &block, &damper, &design).0).unwrap();
    for model in [block, damped] {
        let analysis = Analysis::new(&model).unwrap();
        let speed = 5.0;
        let mut req = request(&model, speed, speed, 100.0);
        req.max_samples = 20_000;
        let r = run_up(&model, &analysis, &req).unwrap();
        let w = speed * TAU;
        let asm = &analysis.assembly;
        let load = asm.harmonic_forces(&model).at(w);
        let solver = Harmonic::new(asm, &analysis.modes, Method::Direct);
        let x = solver.solve(warped(w, r.plan.step_s), &load).x;
        for (o, probe) in model.outputs.iter().enumerate() {
            let row = asm.dofs.probe_row(&model.bodies, probe);
            let amplitude: C64 = row.iter().map(|&(k, c)| x[k] * c).sum();
            let scale = amplitude.norm();
            assert!(scale > 1e-6, "{}", probe.label);
            for (i, &t) in r.time_s.iter().enumerate().filter(|(_, t)| **t > 98.0) {
                let expected = (amplitude * C64::from_polar(1.0, w * t)).re;
                let got = r.outputs[o].response[i];
                assert!(
                    (got - expected).abs() <= 1e-4 * scale,
                    "{} at t = {t}: {got} vs {expected}",
                    probe.label
                );
            }
        }
    }
}

/// `f(t) = Re(F e^{iθ}) + Re(F_u (ω² − iω̇) e^{iθ})`, written here with complex numbers from the
/// model's generalized harmonic forces (the unbalance's tangential part `m e ω̇` included).
fn load_at(model: &Model, analysis: &Analysis, req: &RunUpRequest, t: f64) -> DVector<f64> {
    let ex = analysis.assembly.harmonic_forces(model);
    let (w0, w1) = (req.from_hz * TAU, req.to_hz * TAU);
    let rate = (w1 - w0) / req.duration_s;
    let (omega, theta) = (w0 + rate * t, w0 * t + 0.5 * rate * t * t);
    let e = C64::from_polar(1.0, theta);
    let factor = C64::new(omega * omega, -rate);
    DVector::from_fn(ex.constant.len(), |i, _| {
        (ex.constant[i] * e + ex.per_omega2[i] * factor * e).re
    })
}

/// Energy balance over a run-up of the paper's block with a Den Hartog damper (Rayleigh
/// damping and a dashpot; 2 → 9 Hz in 6 s, through all three of the block's modes and the
/// damper's), with M, K and C assembled separately from the solver and the loads computed
/// separately:
/// - per step, the method's own balance: `ΔE = Δx·f̄ − Δt v̄ᵀCv̄` with `E = ½vᵀMv + ½xᵀKx` and
///   the step's means f̄, v̄ — exact for the average-acceleration method (it is the trapezoidal
///   rule, with Δx = Δt v̄), so it holds to rounding: 1e-9 of the energy that flowed;
/// - over the run, the physical balance `W = ΔE + D` with the work `∫ f·ẋ dt` and dissipation
///   `∫ ẋᵀCẋ dt` by the trapezoidal rule in time: it differs from the method's by
///   `Σ Δt/4 (f_{n+1} − f_n)(v_{n+1} − v_n)` per step, of relative size `(ωΔt)²/4` at the
///   highest frequency resolved, 1e-3 at 100 steps per period.
#[wasm_bindgen_test(unsupported = test)]
fn energy_balance_over_a_run_up() {
    let (file, block, a) = common::builtin("paper-block");
    let damper = DamperRequest {
        body: 0,
        at: [0.0, 0.1],
        direction_deg: 90.0,
        target: Target::Mode(2),
        mass_ratio: 0.05,
    };
    let design = design_damper(&block, &a.assembly, &a.modes, &damper, Tuning::DenHartog).unwrap();
    let model = Model::check(&add_damper(&file, &block, &damper, &design).0).unwrap();
    assert!(model.has_dashpots() && model.alpha > 0.0 && model.beta > 0.0);
    let analysis = Analysis::new(&model).unwrap();
    let req = request(&model, 2.0, 9.0, 6.0);
    let mut run = RunUp::new(&model, &analysis, &req).unwrap();
    let dt = run.plan().step_s;
    let (m, k, c) = common::reference_matrices(&model);
    let energy =
        |x: &DVector<f64>, v: &DVector<f64>| 0.5 * v.dot(&(&m * v)) + 0.5 * x.dot(&(&k * x));
    let mut f = load_at(&model, &analysis, &req, 0.0);
    assert!((run.load() - &f).amax() <= 1e-12 * f.amax());
    let (mut x, mut v) = (run.displacement().clone(), run.velocity().clone());
    assert_eq!(energy(&x, &v), 0.0);
    let (mut work, mut dissipated, mut flowed) = (0.0, 0.0, 0.0);
    let (mut work_t, mut dissipated_t, mut size_t) = (0.0, 0.0, 0.0);
    while !run.advance(1).unwrap() {
        let t = run.time_s();
        let f1 = load_at(&model, &analysis, &req, t);
        let (x1, v1) = (run.displacement().clone(), run.velocity().clone());
        let f_mean = (&f + &f1) * 0.5;
        let v_mean = (&v + &v1) * 0.5;
        let w_step = (&x1 - &x).dot(&f_mean);
        let d_step = dt * v_mean.dot(&(&c * &v_mean));
        let change = energy(&x1, &v1) - energy(&x, &v);
        assert!(
            (change - (w_step - d_step)).abs()
                <= 1e-9 * (w_step.abs() + d_step + change.abs()) + 1e-300,
            "t = {t}: ΔE {change} vs {w_step} − {d_step}"
        );
        work += w_step;
        dissipated += d_step;
        flowed += w_step.abs() + d_step;
        let (p0, p1) = (f.dot(&v), f1.dot(&v1));
        let (c0, c1) = (v.dot(&(&c * &v)), v1.dot(&(&c * &v1)));
        work_t += 0.5 * dt * (p0 + p1);
        dissipated_t += 0.5 * dt * (c0 + c1);
        size_t += 0.5 * dt * (p0.abs() + p1.abs() + c0 + c1);
        (f, x, v) = (f1, x1, v1);
    }
    let e_end = energy(&x, &v);
    assert!(e_end > 0.0 && dissipated > 0.0 && work > 0.0);
    assert!(
        (e_end - (work - dissipated)).abs() <= 1e-9 * flowed,
        "{e_end} vs {work} − {dissipated}"
    );
    let resolution = (TAU * run.plan().resolved_hz * dt).powi(2) / 4.0;
    assert!(resolution < 1.1e-3);
    let mismatch = (work_t - e_end - dissipated_t).abs();
    assert!(
        mismatch <= resolution * size_t,
        "W {work_t} vs ΔE {e_end} + D {dissipated_t}: {mismatch:e} > {:e}",
        resolution * size_t
    );
}

/// Passage through the SDOF model's resonance (3.18 Hz, ζ = 2 %): a fast run-up's envelope
/// peaks lower than the steady-state curve's peak and later (at a higher speed), a run-down's
/// at a lower speed; the slower the sweep, the nearer the steady-state peak, which is the limit
/// of a slow sweep (within 3 % in height and 1 % in speed at 6e-3 Hz/s).
#[wasm_bindgen_test(unsupported = test)]
fn a_fast_run_up_passes_the_resonance_with_a_lower_later_peak() {
    let (_, model, a) = common::builtin("sdof");
    let zeta: f64 = 0.8 / (2.0 * 20.0);
    let steady_peak = 10.0 / 4000.0 / (2.0 * zeta * (1.0 - zeta * zeta).sqrt());
    let steady_speed = 20.0 / TAU * (1.0 - 2.0 * zeta * zeta).sqrt();
    let peak = |from: f64, to: f64, duration: f64| {
        let mut req = request(&model, from, to, duration);
        req.max_samples = 5000;
        let r = run_up(&model, &a, &req).unwrap();
        let env = &r.outputs[0].envelope;
        let (i, top) = env
            .iter()
            .enumerate()
            .fold((0, 0.0), |b, (i, &v)| if v > b.1 { (i, v) } else { b });
        (top / steady_peak, r.speed_hz[i] / steady_speed)
    };
    let fast = peak(1.0, 6.0, 2.0);
    assert!(fast.0 < 0.3 && fast.1 > 1.2, "{fast:?}");
    let mut previous = fast;
    for duration in [10.0, 50.0] {
        let p = peak(1.0, 6.0, duration);
        assert!(p.0 > previous.0 && p.0 < 1.0, "{duration} s: {p:?}");
        assert!(p.1 < previous.1 && p.1 > 1.0, "{duration} s: {p:?}");
        previous = p;
    }
    let slow = peak(2.5, 4.0, 240.0);
    assert!(slow.0 > 0.97 && slow.0 < 1.0, "{slow:?}");
    assert!((slow.1 - 1.0).abs() < 0.01, "{slow:?}");
    let down = peak(6.0, 1.0, 10.0);
    assert!(down.0 < 0.6 && down.1 < 0.9, "{down:?}");
}

/// A hostile or meaningless request is refused with the limit in the message, before any work.
#[wasm_bindgen_test(unsupported = test)]
fn limits_on_a_request() {
    let (_, model, a) = common::builtin("paper-block");
    let refused = |req: &RunUpRequest| plan(&model, &a, req).unwrap_err().to_string();
    let base = request(&model, 0.0, 10.0, 10.0);
    let ok = plan(&model, &a, &base).unwrap();
    // 100 steps per period of the top speed (the block's modes, 3.3 to 9.4 Hz, lie below it).
    assert_eq!(ok.resolved_hz, 10.0);
    assert_eq!(ok.steps, 10_000);
    assert!((ok.step_s - 1e-3).abs() < 1e-15);
    for (from, to) in [
        (f64::NAN, 1.0),
        (-1.0, 1.0),
        (0.0, 2e6),
        (1.0, f64::INFINITY),
    ] {
        let e = refused(&RunUpRequest {
            from_hz: from,
            to_hz: to,
            ..base.clone()
        });
        assert!(e.contains("between 0 and 1e6 Hz"), "{e}");
    }
    let e = refused(&RunUpRequest {
        to_hz: 0.0,
        ..base.clone()
    });
    assert!(e.contains("a speed above 0 Hz"), "{e}");
    for duration in [0.0, -1.0, f64::NAN, MAX_DURATION_S * 1.01] {
        let e = refused(&RunUpRequest {
            duration_s: duration,
            ..base.clone()
        });
        assert!(e.contains("at most 3600 s"), "{e}");
    }
    for samples in [0, 1, MAX_SAMPLES + 1] {
        let e = refused(&RunUpRequest {
            max_samples: samples,
            ..base.clone()
        });
        assert!(e.contains("2 to 100000 samples"), "{e}");
    }
    let e = refused(&RunUpRequest {
        to_hz: 1e4,
        duration_s: 3600.0,
        ..base.clone()
    });
    assert!(
        e.contains(&format!("more than the {MAX_STEPS} allowed")) && e.contains("time steps"),
        "{e}"
    );
    // Few steps but many DOFs: the work limit.
    let chain = Model::check(&damperlab::catalog::generated_chain(100, false)).unwrap();
    let ca = Analysis::for_response(&chain).unwrap();
    let e = plan(&chain, &ca, &request(&chain, 0.0, 10.0, 60.0))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains(&format!("more than the {MAX_WORK:e} allowed")) && e.contains("300 degrees"),
        "{e}"
    );
    // The 30-body chain's minute-long run-up is allowed.
    let chain = Model::check(&damperlab::catalog::generated_chain(30, false)).unwrap();
    let ca = Analysis::for_response(&chain).unwrap();
    assert!(plan(&chain, &ca, &request(&chain, 0.0, 10.0, 60.0)).is_ok());
    // Samples are capped, the last step always sampled.
    let few = plan(
        &model,
        &a,
        &RunUpRequest {
            max_samples: 7,
            ..base.clone()
        },
    )
    .unwrap();
    assert!(few.samples <= 7, "{few:?}");
    let r = run_up(
        &model,
        &a,
        &RunUpRequest {
            max_samples: 7,
            ..base
        },
    )
    .unwrap();
    assert_eq!(r.time_s.len(), few.samples);
    assert_eq!(*r.time_s.last().unwrap(), 10.0);
    assert_eq!(*r.speed_hz.last().unwrap(), 10.0);
}

/// Periodic loads are left out of a run-up and named; the harmonic ones drive it. The speed
/// and angle follow the ramp: `θ = ω_0 t + ½ ω̇ t²`.
#[wasm_bindgen_test(unsupported = test)]
fn periodic_loads_are_left_out_and_the_ramp_is_linear() {
    let (_, model, a) = common::builtin("engine-mount");
    let r = run_up(&model, &a, &request(&model, 1.0, 3.0, 2.0)).unwrap();
    let periodic: Vec<String> = model
        .loads
        .iter()
        .filter(|l| matches!(l.kind, damperlab::model::LoadSpec::Periodic { .. }))
        .map(|l| l.id.clone())
        .collect();
    assert!(!periodic.is_empty());
    assert_eq!(r.excluded_loads, periodic);
    for (i, &t) in r.time_s.iter().enumerate() {
        assert!((r.speed_hz[i] - (1.0 + t)).abs() < 1e-12);
        let theta = TAU * (t + 0.5 * t * t);
        assert!((r.phase_rad[i] - theta).abs() < 1e-9 * theta.max(1.0));
    }
    // The envelope bounds the response within half a turn of each sample.
    for o in &r.outputs {
        for (i, y) in o.response.iter().enumerate() {
            assert!(y.abs() <= o.envelope[i]);
            let window = r
                .phase_rad
                .iter()
                .zip(&o.response)
                .filter(|(th, _)| (**th - r.phase_rad[i]).abs() <= PI)
                .map(|(_, y)| y.abs())
                .fold(0.0, f64::max);
            assert!(window <= o.envelope[i]);
        }
    }
}

//! The run-up: the machine's speed ramped through a range, the equations of motion integrated
//! in time.
//!
//! `M ẍ + C ẋ + K x = f(t)`, `C = αM + βK + C_d` (physics.md § 4: Rayleigh damping and the
//! dashpots), from rest (`x = ẋ = 0` at t = 0). The speed rises (or falls) linearly from
//! `f_0` to `f_1` in the duration T: `ω(t) = ω_0 + ω̇ t`, `ω̇ = (ω_1 − ω_0)/T`, and the
//! rotors' angle is `θ(t) = ∫ω dt = ω_0 t + ½ ω̇ t²`. Each harmonic load of the model follows
//! that angle: a force of complex amplitude F (physics.md § 6) gives `Re(F e^{iθ})`, and an
//! unbalance, whose amplitude the model writes `F ω²`, gives `Re(F (ω² − iω̇) e^{iθ})`: the
//! masses' centripetal force `m e ω²` and, while the speed changes, their tangential one
//! `m e ω̇` (exact for masses turning at the prescribed angle, co- or counter-rotating). The
//! reaction torque of the rotors' own acceleration (`m e² ω̇` each) cancels for a
//! counter-rotating pair and is left out for a single unbalance. Periodic loads have their own
//! base frequency and are not part of a run-up ([`RunUpResult::excluded_loads`] names them).
//!
//! **Integrator**: Newmark's average-acceleration method (β = ¼, γ = ½), the trapezoidal rule:
//! unconditionally stable, no numerical damping, and energy-consistent (over a step, the
//! change of `½ẋᵀMẋ + ½xᵀKx` is exactly the work of the step's mean load less the dissipation
//! of its mean velocity). Each step solves `S a_{n+1} = f_{n+1} − C ṽ − K x̃` with
//! `S = M + (Δt/2) C + (Δt²/4) K` (factored once by Cholesky, symmetrically scaled to a unit
//! diagonal), `x̃ = x_n + Δt v_n + (Δt²/4) a_n`, `ṽ = v_n + (Δt/2) a_n`; the damping force is
//! `C ṽ = α M ṽ + β K ṽ + C_d ṽ`, so one product with K serves both.
//!
//! **Time step**: forced at a fixed speed, the method's steady state is exactly the true one
//! at the speed `(2/Δt) tan(ωΔt/2)`, a relative error of `(ωΔt)²/12`; a free vibration's
//! period is lengthened by as much. The step resolves the highest frequency that matters:
//! the top speed, or the highest natural frequency (undamped, or a damped pole when known)
//! below the cut-off of [`CUTOFF_FACTOR`] times the top speed, with [`STEPS_PER_PERIOD`] steps
//! per period (a relative error of 3.3e-4 there). Modes above the cut-off respond
//! quasi-statically to loads at most half their frequency; the method keeps them bounded with
//! any step, their own (small) free vibration at a lengthened period.
//!
//! **Limits**: a run of more than [`MAX_STEPS`] steps, or of more than [`MAX_WORK`] operations
//! (about `3n²` per step on n DOFs, `4n²` with dashpots, and `n³/3` to factor S), is refused with the figures, so a
//! request cannot hang the page; [`RunUp::advance`] lets the page integrate a few thousand
//! steps per animation frame.
//!
//! **Outputs**: each output `y = c·x` (or its velocity or acceleration) is sampled every
//! [`RunUpPlan::sample_every`] steps, and its **envelope** at each sample is the largest |y|
//! at any step within half a revolution either side (`|θ − θ_i| ≤ π`; to within one sampling
//! interval at the window's ends). In the steady state at a fixed speed that is |X|, the
//! steady-state amplitude at that speed, so the envelope plotted against the instantaneous
//! speed lies on the steady-state curve for a slow enough run-up; a fast one passes a
//! resonance with a lower peak, later (at a higher speed on the way up).

use std::f64::consts::{PI, TAU};

use nalgebra::{Cholesky, DMatrix, DVector, Dyn};

use super::Analysis;
use super::error::SolveError;
use super::harmonic::Quantity;
use crate::model::check::{MAX_FREQUENCY_HZ, MAX_OUTPUTS};
use crate::model::{LoadSpec, Model, Probe};

/// Time steps per period of the highest frequency resolved.
pub const STEPS_PER_PERIOD: f64 = 100.0;
/// Natural frequencies up to this multiple of the top speed are resolved by the time step.
pub const CUTOFF_FACTOR: f64 = 2.0;
/// Longest run-up (s).
pub const MAX_DURATION_S: f64 = 3600.0;
/// Most time steps in one run-up.
pub const MAX_STEPS: usize = 2_000_000;
/// Most operations (multiply-adds) in one run-up: about 1 to 3 s natively.
pub const MAX_WORK: f64 = 4e9;
/// Most samples of the outputs.
pub const MAX_SAMPLES: usize = 100_000;
/// Samples when the request does not say.
pub const DEFAULT_SAMPLES: usize = 5000;

/// A run-up to integrate.
#[derive(Clone, Debug, PartialEq)]
pub struct RunUpRequest {
    /// Speed at the start (Hz), ≥ 0.
    pub from_hz: f64,
    /// Speed at the end (Hz), ≥ 0; below `from_hz` for a run-down.
    pub to_hz: f64,
    /// Duration of the ramp (s).
    pub duration_s: f64,
    /// The outputs to record.
    pub outputs: Vec<Probe>,
    /// Displacement, velocity or acceleration of the outputs.
    pub quantity: Quantity,
    /// Most samples of each output (2 to [`MAX_SAMPLES`]).
    pub max_samples: usize,
}

/// How a run-up is integrated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunUpPlan {
    /// The time step (s).
    pub step_s: f64,
    pub steps: usize,
    /// The highest frequency the step resolves with [`STEPS_PER_PERIOD`] steps (Hz).
    pub resolved_hz: f64,
    /// Natural frequencies above this (Hz) are not resolved.
    pub cutoff_hz: f64,
    /// A sample every this many steps (and at the last).
    pub sample_every: usize,
    pub samples: usize,
    /// The operations it needs (multiply-adds, estimated).
    pub work: f64,
}

/// One output of a run-up.
#[derive(Clone, Debug, PartialEq)]
pub struct OutputHistory {
    pub label: String,
    /// The output at each sample (m, rad, or their rates).
    pub response: Vec<f64>,
    /// The largest |output| within half a revolution of each sample.
    pub envelope: Vec<f64>,
}

/// A run-up, integrated.
#[derive(Clone, Debug, PartialEq)]
pub struct RunUpResult {
    pub plan: RunUpPlan,
    pub quantity: Quantity,
    /// Time of each sample (s).
    pub time_s: Vec<f64>,
    /// The instantaneous speed at each sample (Hz).
    pub speed_hz: Vec<f64>,
    /// The rotors' angle θ at each sample (rad).
    pub phase_rad: Vec<f64>,
    pub outputs: Vec<OutputHistory>,
    /// Ids of the loads a run-up does not apply: the periodic ones.
    pub excluded_loads: Vec<String>,
}

/// Checks a request and chooses its time step and sampling.
pub fn plan(
    model: &Model,
    analysis: &Analysis,
    request: &RunUpRequest,
) -> Result<RunUpPlan, SolveError> {
    let bad = |m: String| Err(SolveError::Request(m));
    let (f0, f1, duration) = (request.from_hz, request.to_hz, request.duration_s);
    for (what, f) in [("starting", f0), ("final", f1)] {
        if !(f.is_finite() && (0.0..=MAX_FREQUENCY_HZ).contains(&f)) {
            return bad(format!(
                "the run-up's {what} speed must be between 0 and {MAX_FREQUENCY_HZ:e} Hz, got {f}"
            ));
        }
    }
    let top = f0.max(f1);
    if top <= 0.0 {
        return bad("the run-up needs a speed above 0 Hz at its start or its end".to_owned());
    }
    if !(duration.is_finite() && duration > 0.0 && duration <= MAX_DURATION_S) {
        return bad(format!(
            "the run-up's duration must be more than 0 and at most {MAX_DURATION_S} s, got {duration}"
        ));
    }
    if !(2..=MAX_SAMPLES).contains(&request.max_samples) {
        return bad(format!(
            "the run-up keeps 2 to {MAX_SAMPLES} samples, got {}",
            request.max_samples
        ));
    }
    if request.outputs.len() > MAX_OUTPUTS {
        return bad(format!(
            "a run-up records at most {MAX_OUTPUTS} outputs, got {}",
            request.outputs.len()
        ));
    }
    if let Some(p) = request
        .outputs
        .iter()
        .find(|p| p.body >= model.bodies.len())
    {
        return bad(format!(
            "output \"{}\": body number {} does not exist",
            p.label, p.body
        ));
    }
    let n = analysis.assembly.len();
    if n == 0 {
        return bad("the model has no moving body: nothing to integrate".to_owned());
    }
    let cutoff_hz = CUTOFF_FACTOR * top;
    let modes = &analysis.modes;
    let natural = (0..modes.len())
        .filter(|&i| !modes.rigid[i])
        .map(|i| modes.frequency_hz(i))
        .chain(
            analysis
                .poles
                .iter()
                .flat_map(|p| p.oscillating.iter().map(|p| p.frequency_hz())),
        );
    let resolved_hz = natural.filter(|&f| f <= cutoff_hz).fold(top, f64::max);
    let steps = (duration * STEPS_PER_PERIOD * resolved_hz).ceil().max(1.0);
    if steps > MAX_STEPS as f64 {
        return bad(format!(
            "the run-up would need {steps:.0} time steps ({STEPS_PER_PERIOD} per period of {resolved_hz:.4} Hz over {duration} s), more than the {MAX_STEPS} allowed: shorten the run-up or lower its top speed"
        ));
    }
    let nf = n as f64;
    // Per step: the products with K (and C_d) and the two triangular solves.
    let products = if analysis.assembly.is_proportional() {
        3.0
    } else {
        4.0
    };
    let work = steps * products * nf * nf + nf * nf * nf / 3.0;
    if work > MAX_WORK {
        return bad(format!(
            "the run-up would need about {work:.2e} operations ({steps:.0} time steps on {n} degrees of freedom), more than the {MAX_WORK:e} allowed: shorten the run-up, lower its top speed, or simplify the model"
        ));
    }
    let steps = steps as usize;
    let count = |every: usize| steps / every + 1 + usize::from(!steps.is_multiple_of(every));
    let mut sample_every = steps.div_ceil(request.max_samples - 1).max(1);
    while count(sample_every) > request.max_samples {
        sample_every += 1;
    }
    Ok(RunUpPlan {
        step_s: duration / steps as f64,
        steps,
        resolved_hz,
        cutoff_hz,
        sample_every,
        samples: count(sample_every),
        work,
    })
}

/// A run-up in progress: the integrator's state, advanced a number of steps at a time.
#[derive(Clone, Debug)]
pub struct RunUp {
    plan: RunUpPlan,
    quantity: Quantity,
    mass: DVector<f64>,
    stiffness: DMatrix<f64>,
    /// The dashpots' part of C, when there are dashpots.
    dashpots: Option<DMatrix<f64>>,
    alpha: f64,
    beta: f64,
    /// Cholesky factor of `D S D`, `D = diag(scale)`.
    factor: Cholesky<f64, Dyn>,
    scale: DVector<f64>,
    /// The harmonic loads' generalized forces: constant amplitudes and those times ω².
    force_re: DVector<f64>,
    force_im: DVector<f64>,
    unbalance_re: DVector<f64>,
    unbalance_im: DVector<f64>,
    omega0: f64,
    omega_rate: f64,
    rows: Vec<Vec<(usize, f64)>>,
    labels: Vec<String>,
    excluded_loads: Vec<String>,
    step: usize,
    x: DVector<f64>,
    v: DVector<f64>,
    a: DVector<f64>,
    load: DVector<f64>,
    // Scratch.
    x_pred: DVector<f64>,
    v_pred: DVector<f64>,
    /// `x̃ + β ṽ`.
    spring_arg: DVector<f64>,
    rhs: DVector<f64>,
    /// The largest |y| of each output since the last sample.
    block_max: Vec<f64>,
    time_s: Vec<f64>,
    speed_hz: Vec<f64>,
    phase_rad: Vec<f64>,
    samples: Vec<Vec<f64>>,
    sample_max: Vec<Vec<f64>>,
}

impl RunUp {
    /// Checks the request ([`plan`]), assembles the step and starts from rest at t = 0.
    pub fn new(
        model: &Model,
        analysis: &Analysis,
        request: &RunUpRequest,
    ) -> Result<RunUp, SolveError> {
        let plan = plan(model, analysis, request)?;
        let asm = &analysis.assembly;
        let n = asm.len();
        let dt = plan.step_s;
        let mut s = &asm.damping * (0.5 * dt) + &asm.stiffness * (0.25 * dt * dt);
        for i in 0..n {
            s[(i, i)] += asm.mass[i];
        }
        let scale = DVector::from_fn(n, |i, _| 1.0 / s[(i, i)].sqrt());
        let scaled = DMatrix::from_fn(n, n, |i, j| s[(i, j)] * scale[i] * scale[j]);
        // S is M (positive) plus positive semi-definite parts: Cholesky fails only if rounding
        // breaks that, which no valid model has shown.
        let factor = Cholesky::new(scaled).ok_or(SolveError::NoConvergence {
            what: "the run-up's step matrix M + (Δt/2)C + (Δt²/4)K (not positive definite)",
        })?;
        let excitation = asm.harmonic_forces(model);
        let excluded_loads = model
            .loads
            .iter()
            .filter(|l| matches!(l.kind, LoadSpec::Periodic { .. }))
            .map(|l| l.id.clone())
            .collect();
        let rows: Vec<Vec<(usize, f64)>> = request
            .outputs
            .iter()
            .map(|p| asm.dofs.probe_row(&model.bodies, p))
            .collect();
        let outputs = rows.len();
        let omega0 = TAU * request.from_hz;
        let mut run = RunUp {
            plan,
            quantity: request.quantity,
            mass: asm.mass.clone(),
            stiffness: asm.stiffness.clone(),
            dashpots: (!asm.is_proportional()).then(|| asm.dashpots.clone()),
            alpha: asm.alpha,
            beta: asm.beta,
            factor,
            scale,
            force_re: excitation.constant.map(|c| c.re),
            force_im: excitation.constant.map(|c| c.im),
            unbalance_re: excitation.per_omega2.map(|c| c.re),
            unbalance_im: excitation.per_omega2.map(|c| c.im),
            omega0,
            omega_rate: (TAU * request.to_hz - omega0) / request.duration_s,
            rows,
            labels: request.outputs.iter().map(|p| p.label.clone()).collect(),
            excluded_loads,
            step: 0,
            x: DVector::zeros(n),
            v: DVector::zeros(n),
            a: DVector::zeros(n),
            load: DVector::zeros(n),
            x_pred: DVector::zeros(n),
            v_pred: DVector::zeros(n),
            spring_arg: DVector::zeros(n),
            rhs: DVector::zeros(n),
            block_max: vec![0.0; outputs],
            time_s: Vec::with_capacity(plan.samples),
            speed_hz: Vec::with_capacity(plan.samples),
            phase_rad: Vec::with_capacity(plan.samples),
            samples: vec![Vec::with_capacity(plan.samples); outputs],
            sample_max: vec![Vec::with_capacity(plan.samples); outputs],
        };
        // At rest, the first acceleration is M⁻¹ f(0).
        run.load_at(0.0);
        run.a = run.load.component_div(&run.mass);
        run.observe();
        run.record();
        Ok(run)
    }

    pub fn plan(&self) -> &RunUpPlan {
        &self.plan
    }

    /// Steps taken so far.
    pub fn steps_done(&self) -> usize {
        self.step
    }

    pub fn is_done(&self) -> bool {
        self.step >= self.plan.steps
    }

    /// Time now (s).
    pub fn time_s(&self) -> f64 {
        self.step as f64 * self.plan.step_s
    }

    /// The speed now (Hz).
    pub fn speed_hz(&self) -> f64 {
        (self.omega0 + self.omega_rate * self.time_s()) / TAU
    }

    /// The rotors' angle now, `θ = ω_0 t + ½ ω̇ t²` (rad).
    pub fn phase_rad(&self) -> f64 {
        let t = self.time_s();
        self.omega0 * t + 0.5 * self.omega_rate * t * t
    }

    /// The DOFs' displacements now.
    pub fn displacement(&self) -> &DVector<f64> {
        &self.x
    }

    pub fn velocity(&self) -> &DVector<f64> {
        &self.v
    }

    pub fn acceleration(&self) -> &DVector<f64> {
        &self.a
    }

    /// The loads' generalized force now.
    pub fn load(&self) -> &DVector<f64> {
        &self.load
    }

    /// The loads' generalized force at time t into `self.load`:
    /// `Re(F e^{iθ}) + Re(F_u (ω² − iω̇) e^{iθ})`.
    fn load_at(&mut self, t: f64) {
        let theta = self.omega0 * t + 0.5 * self.omega_rate * t * t;
        let omega = self.omega0 + self.omega_rate * t;
        let (sin, cos) = theta.sin_cos();
        let w2 = omega * omega;
        let rate = self.omega_rate;
        // Re((a + ib)(ω² − iω̇)(cos θ + i sin θ)) = a(ω² cos θ + ω̇ sin θ) + b(ω̇ cos θ − ω² sin θ).
        let (u_re, u_im) = (w2 * cos + rate * sin, rate * cos - w2 * sin);
        for i in 0..self.load.len() {
            self.load[i] = self.force_re[i] * cos - self.force_im[i] * sin
                + self.unbalance_re[i] * u_re
                + self.unbalance_im[i] * u_im;
        }
    }

    /// Takes up to `max_steps` steps. Returns whether the run-up is complete; an error when the
    /// response leaves double precision (nothing after it would mean anything).
    pub fn advance(&mut self, max_steps: usize) -> Result<bool, SolveError> {
        let dt = self.plan.step_s;
        let (h2, h4) = (0.5 * dt, 0.25 * dt * dt);
        let end = self.plan.steps.min(self.step.saturating_add(max_steps));
        while self.step < end {
            self.step += 1;
            let t = self.step as f64 * dt;
            self.load_at(t);
            // Predictors, then S a = f − C ṽ − K x̃, with
            // C ṽ + K x̃ = K (x̃ + β ṽ) + α M ṽ + C_d ṽ: one product with K, one with C_d if any.
            self.v_pred.copy_from(&self.v);
            self.v_pred.axpy(h2, &self.a, 1.0);
            self.x_pred.copy_from(&self.x);
            self.x_pred.axpy(dt, &self.v, 1.0);
            self.x_pred.axpy(h4, &self.a, 1.0);
            self.spring_arg.copy_from(&self.x_pred);
            self.spring_arg.axpy(self.beta, &self.v_pred, 1.0);
            self.rhs.copy_from(&self.load);
            self.rhs.gemv(-1.0, &self.stiffness, &self.spring_arg, 1.0);
            for i in 0..self.rhs.len() {
                self.rhs[i] -= self.alpha * self.mass[i] * self.v_pred[i];
            }
            if let Some(c_d) = &self.dashpots {
                self.rhs.gemv(-1.0, c_d, &self.v_pred, 1.0);
            }
            self.rhs.component_mul_assign(&self.scale);
            self.factor.solve_mut(&mut self.rhs);
            self.rhs.component_mul_assign(&self.scale);
            std::mem::swap(&mut self.a, &mut self.rhs);
            self.x.copy_from(&self.x_pred);
            self.x.axpy(h4, &self.a, 1.0);
            self.v.copy_from(&self.v_pred);
            self.v.axpy(h2, &self.a, 1.0);
            self.observe();
            if self.step.is_multiple_of(self.plan.sample_every) || self.step == self.plan.steps {
                if !self.x.iter().chain(self.v.iter()).all(|v| v.is_finite()) {
                    return Err(SolveError::Request(format!(
                        "the run-up's response exceeds the range of double precision at t = {t:.6} s"
                    )));
                }
                self.record();
            }
        }
        Ok(self.is_done())
    }

    /// The state the outputs read: displacement, velocity or acceleration.
    fn state(&self) -> &DVector<f64> {
        match self.quantity {
            Quantity::Displacement => &self.x,
            Quantity::Velocity => &self.v,
            Quantity::Acceleration => &self.a,
        }
    }

    /// The outputs now.
    fn output_values(&self) -> impl Iterator<Item = f64> + '_ {
        let state = self.state();
        self.rows
            .iter()
            .map(move |row| row.iter().map(|&(k, c)| c * state[k]).sum())
    }

    /// Keeps each output's largest |y| since the last sample (every step, without allocating).
    fn observe(&mut self) {
        let state = match self.quantity {
            Quantity::Displacement => &self.x,
            Quantity::Velocity => &self.v,
            Quantity::Acceleration => &self.a,
        };
        for (m, row) in self.block_max.iter_mut().zip(&self.rows) {
            let y: f64 = row.iter().map(|&(k, c)| c * state[k]).sum();
            *m = m.max(y.abs());
        }
    }

    fn record(&mut self) {
        self.time_s.push(self.time_s());
        self.speed_hz.push(self.speed_hz());
        self.phase_rad.push(self.phase_rad());
        let values: Vec<f64> = self.output_values().collect();
        for (k, y) in values.into_iter().enumerate() {
            self.samples[k].push(y);
            self.sample_max[k].push(self.block_max[k]);
            self.block_max[k] = 0.0;
        }
    }

    /// Completes the run-up if it is not yet, and returns the samples with their envelopes.
    pub fn finish(mut self) -> Result<RunUpResult, SolveError> {
        self.advance(usize::MAX)?;
        let theta = &self.phase_rad;
        let outputs = self
            .labels
            .iter()
            .zip(self.samples.iter().zip(&self.sample_max))
            .map(|(label, (response, maxima))| OutputHistory {
                label: label.clone(),
                response: response.clone(),
                envelope: window_max(theta, maxima),
            })
            .collect();
        Ok(RunUpResult {
            plan: self.plan,
            quantity: self.quantity,
            time_s: self.time_s,
            speed_hz: self.speed_hz,
            phase_rad: self.phase_rad,
            outputs,
            excluded_loads: self.excluded_loads,
        })
    }
}

/// For each i, the largest `values[j]` with `|θ_j − θ_i| ≤ π`; θ non-decreasing. Sample j's
/// value is the largest over the steps since sample j − 1, so the window reaches back one
/// sampling interval further than θ_i − π.
fn window_max(theta: &[f64], values: &[f64]) -> Vec<f64> {
    let n = theta.len();
    let mut out = Vec::with_capacity(n);
    let mut deque: std::collections::VecDeque<usize> = std::collections::VecDeque::new();
    let mut next = 0;
    for i in 0..n {
        while next < n && theta[next] <= theta[i] + PI {
            while deque.back().is_some_and(|&b| values[b] <= values[next]) {
                deque.pop_back();
            }
            deque.push_back(next);
            next += 1;
        }
        while deque.front().is_some_and(|&f| theta[f] < theta[i] - PI) {
            deque.pop_front();
        }
        out.push(deque.front().map_or(0.0, |&f| values[f]));
    }
    out
}

/// Where an envelope peaks: the index and value of its largest finite sample. The envelope is
/// the largest |y| within half a revolution either side, so it is flat for a revolution about
/// the response's own peak: the sample in the middle of that stretch is where the peak is (its
/// first or last sample is half a revolution early or late).
pub fn envelope_peak(envelope: &[f64]) -> Option<(usize, f64)> {
    let top = envelope
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(f64::NEG_INFINITY, f64::max);
    let first = envelope.iter().position(|&v| v == top)?;
    let last = first + envelope[first..].iter().take_while(|&&v| v == top).count() - 1;
    Some(((first + last) / 2, top))
}

/// Integrates a whole run-up ([`RunUp::new`], then [`RunUp::finish`]).
pub fn run_up(
    model: &Model,
    analysis: &Analysis,
    request: &RunUpRequest,
) -> Result<RunUpResult, SolveError> {
    RunUp::new(model, analysis, request)?.finish()
}

#[cfg(test)]
mod tests {
    use super::{envelope_peak, window_max};

    #[test]
    fn an_envelope_peaks_in_the_middle_of_its_flat_top() {
        let e = [1.0, 2.0, 5.0, 5.0, 5.0, 5.0, 5.0, 3.0, 5.0, 1.0];
        assert_eq!(envelope_peak(&e), Some((4, 5.0)));
        assert_eq!(envelope_peak(&[0.5]), Some((0, 0.5)));
        assert_eq!(envelope_peak(&[f64::NAN, 2.0, 2.0]), Some((1, 2.0)));
        assert_eq!(envelope_peak(&[]), None);
    }

    #[test]
    fn window_max_is_the_largest_within_half_a_turn() {
        let theta: Vec<f64> = (0..40).map(|k| k as f64 * 0.5).collect();
        let values: Vec<f64> = (0..40).map(|k| ((k * 7) % 11) as f64).collect();
        let got = window_max(&theta, &values);
        for i in 0..40 {
            let expected = (0..40)
                .filter(|&j| (theta[j] - theta[i]).abs() <= std::f64::consts::PI)
                .map(|j| values[j])
                .fold(0.0, f64::max);
            assert_eq!(got[i], expected, "sample {i}");
        }
        // A constant angle (no speed) is one window.
        assert_eq!(window_max(&[1.0; 3], &[1.0, 5.0, 2.0]), vec![5.0; 3]);
    }
}

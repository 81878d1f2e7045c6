//! Results derived from the document: the analysis of a revision (computed once per batch of
//! edits, the newest revision winning), the chart's response, the forced response at the
//! excitation frequency, the damper designer's plan and the models the chart compares with. While a drag runs, the results may trail the
//! document by a frame; `revision` says which document they are of. Compared by their keys
//! only, so components re-render when the inputs change, never by comparing matrices.

use std::cell::OnceCell;
use std::rc::Rc;

use crate::doc::{AppState, chart_probes};
use crate::draw::cursor::Extreme;
use crate::draw::design::Plan;
use crate::model::{Model, ModelFile, Probe};
use crate::solver::{
    Analysis, DampedPoles, Energy, Method, ModeDamping, ModeEnergy, Quantity, Response, Solution,
    mode_energy, mode_springs, sweep_frequencies,
};

/// The analysis of one revision of the document, for one response quantity.
pub struct Computed {
    pub revision: u64,
    pub quantity: Quantity,
    /// The document the results are of, and its checked form.
    pub file: Rc<ModelFile>,
    pub model: Rc<Model>,
    pub analysis: Rc<Result<Analysis, String>>,
    pub probes: Rc<Vec<Probe>>,
    pub response: Rc<Option<Response>>,
    /// Solver time (ms): assembly and modes, then the chart's response.
    pub analysis_ms: f64,
    pub response_ms: f64,
    /// When the pointer moves this analysis includes happened (ms), for the chart to close
    /// the measurement from pointer to chart once.
    pub inputs: Rc<std::cell::RefCell<Vec<f64>>>,
    /// What views derive from this analysis on demand (see [`Derived`]).
    pub derived: Rc<Derived>,
    /// A large model's first results from the worker, whose damped poles (each mode's exact
    /// damping) the worker sends next: the page does not compute them itself.
    pub poles_follow: bool,
}

/// What is derived from one analysis only when a view asks for it, then kept with the
/// analysis: computed at most once per revision, and never while nothing shows it.
#[derive(Default)]
pub struct Derived {
    energy: OnceCell<Option<Rc<Energy>>>,
    /// The energy of the last mode asked for on its own (the animated one), by index.
    mode: std::cell::RefCell<Option<(usize, Option<Rc<ModeEnergy>>)>>,
}

/// Analyses the state's document: the modes (with each mode's damping estimated: exact damping
/// with dashpots follows in a separate task) and the response of the chart's outputs.
pub fn compute(state: &AppState, now: impl Fn() -> f64, inputs: Vec<f64>) -> Computed {
    let model = state.model.clone();
    let start = now();
    let analysis = Analysis::for_response(&model).map_err(|e| e.to_string());
    let analysis_ms = now() - start;
    let probes = chart_probes(&model);
    let start = now();
    let quantity = state.view.quantity;
    let response = analysis
        .as_ref()
        .ok()
        .filter(|a| !a.assembly.is_empty())
        .map(|a| {
            let rows = a.assembly.probe_matrix(&model, &probes);
            let frequencies = sweep_frequencies(&model.sweep, &a.modes, a.poles.as_ref());
            a.response_at(&model, Some(&rows), &frequencies, quantity, Method::Auto)
        });
    Computed {
        revision: state.revision,
        quantity,
        file: state.file.clone(),
        model,
        analysis: Rc::new(analysis),
        probes: Rc::new(probes),
        response: Rc::new(response),
        analysis_ms,
        response_ms: now() - start,
        inputs: Rc::new(std::cell::RefCell::new(inputs)),
        derived: Rc::default(),
        poles_follow: false,
    }
}

/// What the damped poles add to an analysis with dashpots: each mode's exact damping, and the
/// chart's response sampled around the true peaks as well.
pub struct Refined {
    pub revision: u64,
    pub quantity: Quantity,
    pub damping: Rc<Vec<ModeDamping>>,
    /// The damped poles themselves (for the periodic load's resonance warnings).
    pub poles: Rc<DampedPoles>,
    pub response: Rc<Option<Response>>,
}

/// The damped poles of `computed`'s analysis (the one costly solve with dashpots), the exact
/// damping they give, and the response over a sweep refined around them.
pub fn refine(computed: &Computed) -> Option<Refined> {
    let a = computed.analysis.as_ref().as_ref().ok()?;
    let poles = crate::solver::statespace::damped_poles(&a.assembly, &a.modes).ok()?;
    let damping = poles.mode_damping(&a.modes);
    let model = &computed.model;
    let response = (!a.assembly.is_empty()).then(|| {
        let rows = a.assembly.probe_matrix(model, &computed.probes);
        let frequencies = sweep_frequencies(&model.sweep, &a.modes, Some(&poles));
        a.response_at(
            model,
            Some(&rows),
            &frequencies,
            computed.quantity,
            Method::Auto,
        )
    });
    Some(Refined {
        revision: computed.revision,
        quantity: computed.quantity,
        damping: Rc::new(damping),
        poles: Rc::new(poles),
        response: Rc::new(response),
    })
}

/// Another model's response of the chart's outputs (a baseline, or the model with the
/// designed damper), at the current response's frequencies.
pub struct Compared {
    pub response: Response,
    /// The other model and its analysis, for single-frequency solves (the sweep player, the
    /// before-and-after figures).
    pub model: Rc<Model>,
    pub analysis: Rc<Analysis>,
    /// For each chart output, its row in `response` (`None` where the other model lacks it).
    pub rows: Vec<Option<usize>>,
}

/// The response of `file`'s model at `frequencies` for the chart's outputs `probes` (of the
/// current `model`), matched by body id; `None` if the file is not a valid model or cannot be
/// analysed.
pub fn compare(
    file: &ModelFile,
    model: &Model,
    probes: &[Probe],
    frequencies: &[f64],
    quantity: Quantity,
) -> Option<Compared> {
    let other = Model::check(file).ok()?;
    let mut mapped = Vec::new();
    let mut rows = Vec::with_capacity(probes.len());
    for p in probes {
        let body = model
            .bodies
            .get(p.body)
            .and_then(|b| other.body_index(&b.id));
        rows.push(body.map(|j| {
            mapped.push(Probe {
                body: j,
                ..p.clone()
            });
            mapped.len() - 1
        }));
    }
    let mut a = Analysis::for_response(&other).ok()?;
    if a.assembly.is_empty() {
        return None;
    }
    // The band's search visits the damped peaks when it knows them; on a small model they
    // cost little (a state-space eigenproblem of twice its size), on a large one it makes do
    // with the undamped frequencies, as the command line does when they fail.
    if a.assembly.len() <= SMALL_FOR_POLES {
        let _ = a.complete();
    }
    let m = a.assembly.probe_matrix(&other, &mapped);
    let response = a.response_at(&other, Some(&m), frequencies, quantity, Method::Auto);
    Some(Compared {
        response,
        rows,
        model: Rc::new(other),
        analysis: Rc::new(a),
    })
}

/// Models up to this many DOFs have their damped poles computed when compared.
const SMALL_FOR_POLES: usize = 60;

/// What the designer panel reports: the designed damper (a preview) against the current
/// model, or the current model against the baseline.
pub struct EffectsView {
    /// Of the preview (else of the current model against the baseline).
    pub preview: bool,
    /// The chart output reported, by index.
    pub output: usize,
    pub effects: Result<crate::draw::design::Effects, String>,
}

/// What a [`Results`] was computed for: components re-render when it changes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ResultsKey {
    pub revision: u64,
    pub quantity: Quantity,
    pub excitation_bits: u64,
    pub refined: bool,
    /// The designer's plan and the comparisons, by generation (each recompute counts one).
    pub plan: u64,
    pub preview: u64,
    pub baseline: u64,
    pub effects: u64,
}

#[derive(Clone)]
pub struct Results {
    pub key: ResultsKey,
    /// The checked model the results are of.
    pub model: Rc<Model>,
    /// The analysis, or why it could not be done.
    pub analysis: Rc<Result<Analysis, String>>,
    pub probes: Rc<Vec<Probe>>,
    /// The chart's response, one row per probe.
    pub response: Rc<Option<Response>>,
    /// The excitation frequency (Hz): the chosen one, or the first natural frequency.
    pub excitation_hz: f64,
    /// Every DOF's response at the excitation frequency.
    pub forced: Rc<Option<Solution>>,
    /// With dashpots: each mode's exact damping, once computed for this revision.
    pub exact_damping: Option<Rc<Vec<ModeDamping>>>,
    /// With dashpots: the damped poles, once computed for this revision.
    pub exact_poles: Option<Rc<DampedPoles>>,
    /// Derived on demand from the analysis (see [`Derived`]).
    pub derived: Rc<Derived>,
    /// The pointer moves whose results these are the first to show (see [`Computed::inputs`]).
    pub inputs: Rc<std::cell::RefCell<Vec<f64>>>,
    /// The damper designer's plan, while it is open.
    pub plan: Rc<Option<Result<Plan, String>>>,
    /// The model with the designed damper, for the chart's preview.
    pub preview: Rc<Option<Compared>>,
    /// The baseline the chart compares with.
    pub baseline: Rc<Option<Compared>>,
    /// The before-and-after figures of the preview, or of the baseline.
    pub effects: Rc<Option<EffectsView>>,
}

impl Results {
    /// Each mode's damping if it is known exactly (always with Rayleigh damping), else `None`
    /// while the state-space eigenvalues are being computed.
    pub fn damping(&self) -> Option<&[ModeDamping]> {
        let modes = &self.analysis.as_ref().as_ref().ok()?.modes;
        if modes.damping_is_exact() {
            Some(&modes.damping)
        } else {
            self.exact_damping.as_deref().map(|d| d.as_slice())
        }
    }

    /// The next peak or notch of output `k`'s response beyond `from_hz` (above it when `up`),
    /// refined on the response itself; `None` when there is none that way.
    pub fn jump(&self, k: usize, from_hz: f64, up: bool, kind: Extreme) -> Option<f64> {
        let a = self.analysis.as_ref().as_ref().ok()?;
        let response = self.response.as_ref().as_ref()?;
        let probe = self.probes.get(k)?;
        let values: Vec<f64> = response
            .values
            .get(k)?
            .iter()
            .map(|v| v.map_or(f64::INFINITY, |x| x.norm()))
            .collect();
        let rows = a
            .assembly
            .probe_matrix(&self.model, std::slice::from_ref(probe));
        let amplitude = |f: f64| {
            a.response_at(
                &self.model,
                Some(&rows),
                &[f],
                response.quantity,
                Method::Auto,
            )
            .values
            .first()
            .and_then(|v| v.first().copied().flatten())
            .map_or(f64::INFINITY, |x| x.norm())
        };
        crate::draw::cursor::next(
            &response.frequencies_hz,
            &values,
            from_hz,
            up,
            kind,
            amplitude,
        )
    }

    /// The damped poles if they are known (always with Rayleigh damping: none), else `None`
    /// while the state-space eigenvalues are being computed.
    pub fn poles(&self) -> Option<&DampedPoles> {
        let a = self.analysis.as_ref().as_ref().ok()?;
        a.poles.as_ref().or(self.exact_poles.as_deref())
    }

    /// Mode i's energy (its line weights, the advice on raising it): taken from the whole
    /// model's [`Energy`] if a view has asked for that, else computed for this mode alone and
    /// kept until another mode is asked for. `None` for a mode that does not exist or a model
    /// that could not be analysed.
    pub fn mode_energy(&self, i: usize) -> Option<Rc<ModeEnergy>> {
        if let Some(Some(e)) = self.derived.energy.get() {
            return e.modes.get(i).cloned().map(Rc::new);
        }
        let mut cached = self.derived.mode.borrow_mut();
        if let Some((j, e)) = cached.as_ref()
            && *j == i
        {
            return e.clone();
        }
        let a = self.analysis.as_ref().as_ref().ok()?;
        let e = mode_energy(&self.model, &a.assembly, &a.modes, i).map(Rc::new);
        *cached = Some((i, e.clone()));
        e
    }

    /// The spring holding most of mode i's strain energy, as the frequency table names it
    /// ([`crate::draw::glass::dominant`]); from this mode's springs alone unless the whole
    /// model's energy is known.
    pub fn dominant(&self, i: usize) -> Option<String> {
        use crate::draw::glass::dominant_of;
        if let Some(Some(e)) = self.derived.energy.get() {
            return dominant_of(&self.model, e.modes.get(i)?.springs.as_ref()?);
        }
        let a = self.analysis.as_ref().as_ref().ok()?;
        dominant_of(&self.model, &mode_springs(&a.assembly, &a.modes, i)?)
    }

    /// The energy per mode ([`Energy`]), computed on the first call for this analysis;
    /// `None` when the model could not be analysed.
    pub fn energy(&self) -> Option<Rc<Energy>> {
        self.derived
            .energy
            .get_or_init(|| {
                let a = self.analysis.as_ref().as_ref().ok()?;
                Some(Rc::new(Energy::new(&self.model, &a.assembly, &a.modes)))
            })
            .clone()
    }
}

impl PartialEq for Results {
    fn eq(&self, other: &Self) -> bool {
        self.key == other.key
    }
}

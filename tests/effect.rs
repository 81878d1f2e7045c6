//! What a dynamic damper does (`solver::effect`): the reduction at the target, the effective
//! band against its closed form, the paper's rule and Den Hartog's design on the paper's block
//! against an independent dense solve, the Rayleigh damping on the damper, and mistuning.

mod common;

use std::f64::consts::TAU;

use damperlab::model::{C64, Model, ModelFile, Probe};
use damperlab::solver::effect::MISTUNING_RANGE;
use damperlab::solver::{
    Analysis, DamperDesign, DamperRequest, Edge, Effect, Target, Tuning, add_damper, design_damper,
    mistune,
};
use nalgebra::{DMatrix, DVector};
use wasm_bindgen_test::wasm_bindgen_test;

/// An analysis with the damped poles (the band's grid visits them).
fn analysed(model: &Model) -> Analysis {
    Analysis::new(model).unwrap()
}

/// The model with a body and everything attached to it removed.
fn without(file: &ModelFile, body: &str) -> Model {
    let mut f = file.clone();
    f.bodies.retain(|b| b.id != body);
    f.springs.retain(|s| s.from != body && s.to != body);
    f.dashpots.retain(|d| d.from != body && d.to != body);
    if let Some(a) = f.analysis.as_mut() {
        a.outputs.retain(|o| o.body != body);
    }
    Model::check(&f).unwrap()
}

fn probe(model: &Model, body: &str, at: [f64; 2], axis: damperlab::model::Axis) -> Probe {
    Probe {
        body: model.body_index(body).unwrap(),
        at,
        axis,
        label: format!("{body}:{}", axis.name()),
    }
}

/// The two-DOF absorber (main m1 = 10 kg on k1 = 4000 N/m, absorber m2 = 0.5 kg on
/// k2 = 200 N/m, undamped, force on the main mass) against the main mass alone. From the
/// equations of motion, with w = ω²:
///   (k1 + k2 − m1 w) X1 − k2 X2 = F,   −k2 X1 + (k2 − m2 w) X2 = 0
/// give X1 = F (k2 − m2 w) / D, D = (k1 + k2 − m1 w)(k2 − m2 w) − k2², and alone X1 = F/(k1 − m1 w).
/// So |after|/|before| = |N/D| with N = (k2 − m2 w)(k1 − m1 w), and the band's edges are the
/// roots of 2N = ±D, two quadratics in w:
///   2N − D = m1 m2 w² − (k1 m2 + k2 m1 − k2 m2) w + k1 k2,
///   2N + D = 3 m1 m2 w² − (3 k1 m2 + 3 k2 m1 + k2 m2) w + 3 k1 k2.
/// The edges are the roots nearest the target below and above it.
#[wasm_bindgen_test(unsupported = test)]
fn band_of_the_undamped_absorber_against_its_closed_form() {
    let (file, after, a) = common::builtin("two-dof-absorber");
    let before = without(&file, "absorber");
    let b = analysed(&before);
    let (m1, k1, m2, k2) = (10.0f64, 4000.0f64, 0.5f64, 200.0f64);
    let quadratic = |qa: f64, qb: f64, qc: f64| -> Vec<f64> {
        let disc = qb * qb - 4.0 * qa * qc;
        if disc < 0.0 {
            return Vec::new();
        }
        let q = -0.5 * (qb + qb.signum() * disc.sqrt());
        vec![q / qa, qc / q]
    };
    let mut roots: Vec<f64> = quadratic(m1 * m2, -(k1 * m2 + k2 * m1 - k2 * m2), k1 * k2)
        .into_iter()
        .chain(quadratic(
            3.0 * m1 * m2,
            -(3.0 * k1 * m2 + 3.0 * k2 * m1 + k2 * m2),
            3.0 * k1 * k2,
        ))
        .filter(|w| *w > 0.0)
        .map(|w| w.sqrt() / TAU)
        .collect();
    roots.sort_by(f64::total_cmp);
    let target = (k1 / m1).sqrt() / TAU;
    let low = roots
        .iter()
        .copied()
        .filter(|&f| f < target)
        .fold(0.0, f64::max);
    let high = roots
        .iter()
        .copied()
        .filter(|&f| f > target)
        .fold(f64::INFINITY, f64::min);
    // μ = 0.05 tuned: 3u² + μu − μ = 0 with u = 1 − (f/f_t)², so f/f_t = 0.93753 and 1.06663.
    assert!((low / target - 0.937_53).abs() < 1e-5 && (high / target - 1.066_63).abs() < 1e-5);

    let output = probe(&after, "main", [0.0, 0.0], damperlab::model::Axis::Y);
    let effect = Effect::new((&before, &b), (&after, &a), &output).unwrap();
    let band = effect
        .band(target)
        .unwrap()
        .expect("the absorber halves the response");
    let (Edge::Crossing(l), Edge::Crossing(h)) = (band.low, band.high) else {
        panic!("both edges lie inside the sweep: {band:?}");
    };
    assert!((l / low - 1.0).abs() < 1e-9, "{l} vs {low}");
    assert!((h / high - 1.0).abs() < 1e-9, "{h} vs {high}");
    assert!((band.width_hz() - (high - low)).abs() < 1e-8);
    for f in [l, h] {
        let c = effect.at(f);
        assert!(
            (c.after.unwrap() / c.before.unwrap() - 0.5).abs() < 1e-8,
            "{c:?}"
        );
    }

    // At the target the main mass alone is on its undamped pole (unbounded) and stands still
    // with the absorber: the reduction is exactly 1 (a removed resonance), no dB figure, no NaN.
    let at_target = effect.at(b.modes.frequency_hz(0));
    assert_eq!(at_target.before, None);
    assert_eq!(at_target.reduction(), Some(1.0));
    assert_eq!(at_target.reduction_db(), None);
    // On a pole of the damped model (each new resonance): no reduction (not a number), and no
    // band around it.
    for i in 0..2 {
        let pole = a.modes.frequency_hz(i);
        let c = effect.at(pole);
        assert_eq!(c.after, None, "mode {}", i + 1);
        assert!(c.before.unwrap().is_finite());
        assert_eq!(c.reduction(), None);
        assert_eq!(c.reduction_db(), None);
        assert_eq!(effect.band(pole).unwrap(), None);
    }
    // The poles bound the band: the edges lie between them, so the scan met no pole first.
    assert!(a.modes.frequency_hz(0) < l && h < a.modes.frequency_hz(1));

    // Searched within a narrower range, both edges are that range's ends, said as such.
    let narrow = effect.band_within(target, (3.1, 3.25)).unwrap().unwrap();
    assert_eq!(narrow.low, Edge::RangeEnd(3.1));
    assert_eq!(narrow.high, Edge::RangeEnd(3.25));
    // One edge inside, one beyond.
    let half = effect
        .band_within(target, (l - 0.01, 3.25))
        .unwrap()
        .unwrap();
    assert!(matches!(half.low, Edge::Crossing(x) if (x / low - 1.0).abs() < 1e-9));
    assert_eq!(half.high, Edge::RangeEnd(3.25));
}

/// The two-DOF absorber with its masses scaled by `sm` and its springs by `sk`, and the main
/// mass alone: the same system in `f/f_t`, its frequencies times `sqrt(sk/sm)`.
fn scaled_absorber(sm: f64, sk: f64, with_absorber: bool) -> Model {
    let f_top = 6.0 * (sk / sm).sqrt();
    let absorber = if with_absorber {
        format!(
            r#", {{"id": "absorber", "mass": {:e}, "position": [0, 0.16], "guide": ["y"]}}"#,
            0.5 * sm
        )
    } else {
        String::new()
    };
    let absorber_spring = if with_absorber {
        format!(
            r#", {{"id": "ks", "kind": "coil", "from": "main", "to": "absorber", "from_at": [0, 0.06], "to_at": [0, 0.13], "k": {:e}}}"#,
            200.0 * sk
        )
    } else {
        String::new()
    };
    common::model(&format!(
        r#"{{"format": "damperlab-model", "version": 1,
            "bodies": [{{"id": "main", "mass": {:e}, "position": [0, 0], "guide": ["y"]}}{absorber}],
            "springs": [{{"id": "k", "kind": "coil", "from": "ground", "to": "main", "from_at": [0, -0.2], "to_at": [0, -0.06], "k": {:e}}}{absorber_spring}],
            "loads": [{{"id": "f", "kind": "force", "body": "main", "fy": {:e}}}],
            "analysis": {{"f_min_hz": {:e}, "f_max_hz": {:e}, "points": 200}}}}"#,
        10.0 * sm,
        4000.0 * sk,
        10.0 * sk,
        f_top / 60.0,
        f_top
    ))
}

/// Across the accepted range (masses from 5e-9 to 1e9 kg, springs from 2e-6 to 4e11 N/m,
/// frequencies from 3 Hz to 32 kHz) the absorber's band, relative to its target, is the same:
/// the grid's steps and the root's tolerance are relative to the frequency, and the
/// comparison is a ratio.
#[wasm_bindgen_test(unsupported = test)]
fn band_of_the_absorber_across_the_accepted_range() {
    // The roots of 3u² + μu − μ = 0 with u = 1 − (f/f_t)², μ = 0.05 (as above).
    let mu = 0.05f64;
    let root = |sign: f64| {
        let u = (-mu + sign * (mu * mu + 12.0 * mu).sqrt()) / 6.0;
        (1.0 - u).sqrt()
    };
    let (low, high) = (root(1.0), root(-1.0));
    for (sm, sk) in [
        (1e-8, 1e-8),
        (1e-4, 1e4),
        (1e2, 1e6),
        (1e8, 1e8),
        (1e-8, 1e1),
    ] {
        let (after, before) = (
            scaled_absorber(sm, sk, true),
            scaled_absorber(sm, sk, false),
        );
        let (a, b) = (analysed(&after), analysed(&before));
        let target = (400.0 * sk / sm).sqrt() / TAU;
        let output = probe(&after, "main", [0.0, 0.0], damperlab::model::Axis::Y);
        let effect = Effect::new((&before, &b), (&after, &a), &output).unwrap();
        let band = effect.band(target).unwrap().unwrap();
        let (Edge::Crossing(l), Edge::Crossing(h)) = (band.low, band.high) else {
            panic!("masses ×{sm}, springs ×{sk}: {band:?}")
        };
        assert!((l / target / low - 1.0).abs() < 1e-9, "×{sm}, ×{sk}: {l}");
        assert!((h / target / high - 1.0).abs() < 1e-9, "×{sm}, ×{sk}: {h}");
        assert_eq!(effect.at(target).reduction(), Some(1.0));
    }
}

/// The paper's rule on the paper's block (vertical mode, 5 %, at the top centre along y): the
/// block's vertical response at the target, driven by its unbalanced motors, falls by at least
/// 95 % (the model's Rayleigh damping on the damper keeps it from standing quite still). The
/// figures are held to a dense direct solve of the assembled matrices, written here.
#[wasm_bindgen_test(unsupported = test)]
fn paper_rule_on_the_block_reduces_the_vertical_response_by_95_percent() {
    let (file, model, a) = common::builtin("paper-block");
    let request = DamperRequest {
        body: 0,
        at: [0.0, 0.10],
        direction_deg: 90.0,
        target: Target::Mode(2),
        mass_ratio: 0.05,
    };
    let design = design_damper(&model, &a.assembly, &a.modes, &request, Tuning::Paper).unwrap();
    let (damped_file, _) = add_damper(&file, &model, &request, &design);
    let damped = Model::check(&damped_file).unwrap();
    let d = analysed(&damped);
    let output = probe(&damped, "block", [0.0, 0.10], damperlab::model::Axis::Y);
    let effect = Effect::new((&model, &a), (&damped, &d), &output).unwrap();
    let target = design.target_frequency_hz;
    let c = effect.at(target);
    let reduction = c.reduction().unwrap();
    assert!(reduction >= 0.95, "reduction {reduction}");
    assert!(reduction < 1.0);
    let db = c.reduction_db().unwrap();
    assert!((db - 20.0 * (1.0 / (1.0 - reduction)).log10()).abs() < 1e-9);

    // Independently: (K − ω²M + iωC) X = F by a dense LU of this file's own assembly. The
    // block's top centre moves vertically by its centre's y (r_x = 0).
    let omega = target * TAU;
    let unbalance = |m: &Model| {
        let asm = damperlab::solver::Assembly::new(m);
        asm.harmonic_forces(m).at(omega)
    };
    let before = dense_solve(&model, &unbalance(&model), omega)[1].norm();
    let after = dense_solve(&damped, &unbalance(&damped), omega)[1].norm();
    assert!((c.before.unwrap() / before - 1.0).abs() < 1e-9);
    assert!((c.after.unwrap() / after - 1.0).abs() < 1e-9);

    // The band holds the target, and its edges are where |after| = ½|before| by the dense solve.
    let band = effect.band(target).unwrap().unwrap();
    assert!(band.low_hz() < target && target < band.high_hz());
    for edge in [band.low, band.high] {
        let Edge::Crossing(f) = edge else {
            panic!("{band:?}")
        };
        let w = f * TAU;
        let ratio = dense_solve(&damped, &unbalance_at(&damped, w), w)[1].norm()
            / dense_solve(&model, &unbalance_at(&model, w), w)[1].norm();
        assert!((ratio - 0.5).abs() < 1e-8, "{f} Hz: {ratio}");
    }
}

fn unbalance_at(m: &Model, omega: f64) -> DVector<C64> {
    damperlab::solver::Assembly::new(m)
        .harmonic_forces(m)
        .at(omega)
}

/// `(K − ω²M + iωC) X = F` by nalgebra's dense complex LU on the matrices of
/// [`common::reference_matrices`] (physics.md §§ 1–4, written separately from the solver).
fn dense_solve(model: &Model, f: &DVector<C64>, omega: f64) -> DVector<C64> {
    let (m, k, c) = common::reference_matrices(model);
    dense_solve_matrices(&m, &k, &c, f, omega)
}

fn dense_solve_matrices(
    m: &DMatrix<f64>,
    k: &DMatrix<f64>,
    c: &DMatrix<f64>,
    f: &DVector<C64>,
    omega: f64,
) -> DVector<C64> {
    let n = m.nrows();
    let z = DMatrix::from_fn(n, n, |i, j| {
        C64::new(k[(i, j)] - omega * omega * m[(i, j)], omega * c[(i, j)])
    });
    z.lu().solve(f).expect("a damped system is regular")
}

/// The local maxima of `amplitude` over (lo, hi) Hz: a grid of `points`, then a golden-section
/// search (100 steps) in the bracket of every local maximum. Returns (f, |X|) of each.
fn peaks(amplitude: impl Fn(f64) -> f64, (lo, hi): (f64, f64), points: usize) -> Vec<(f64, f64)> {
    let grid: Vec<f64> = (0..points)
        .map(|i| lo + (hi - lo) * i as f64 / (points - 1) as f64)
        .collect();
    let y: Vec<f64> = grid.iter().map(|&f| amplitude(f)).collect();
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let mut out = Vec::new();
    for i in 1..points - 1 {
        if y[i] > y[i - 1] && y[i] >= y[i + 1] {
            let (mut a, mut b) = (grid[i - 1], grid[i + 1]);
            for _ in 0..100 {
                let (c, d) = (b - g * (b - a), a + g * (b - a));
                if amplitude(c) > amplitude(d) {
                    b = d
                } else {
                    a = c
                }
            }
            let f = 0.5 * (a + b);
            out.push((f, amplitude(f)));
        }
    }
    out
}

/// The block's vertical receptance (a constant unit vertical force at its centre; the output is
/// the block's centre y, which the top centre shares) with a designed damper added by
/// `add_damper`, by the dense solve; `rayleigh_on_damper = false` takes the model's Rayleigh
/// damping off the damper's mass and spring (C less α M_d and β K_d), Den Hartog's model.
fn block_receptance(
    file: &ModelFile,
    model: &Model,
    request: &DamperRequest,
    design: &DamperDesign,
    rayleigh_on_damper: bool,
) -> impl Fn(f64) -> f64 + use<> {
    let (damped_file, _) = add_damper(file, model, request, design);
    let damped = Model::check(&damped_file).unwrap();
    let (m, k, mut c) = common::reference_matrices(&damped);
    if !rayleigh_on_damper {
        let (mh, kh, _) = common::reference_matrices(model);
        let n = m.nrows();
        let mut host_m = DMatrix::zeros(n, n);
        let mut host_k = DMatrix::zeros(n, n);
        host_m.view_mut((0, 0), mh.shape()).copy_from(&mh);
        host_k.view_mut((0, 0), kh.shape()).copy_from(&kh);
        c -= (&m - host_m) * damped.alpha + (&k - host_k) * damped.beta;
    }
    let n = m.nrows();
    let mut f = DVector::from_element(n, C64::new(0.0, 0.0));
    f[1] = C64::new(1.0, 0.0);
    move |hz: f64| dense_solve_matrices(&m, &k, &c, &f, hz * TAU)[1].norm()
}

fn block_with_rayleigh(alpha: f64, beta: f64) -> (ModelFile, Model, Analysis) {
    let (mut file, _) = damperlab::catalog::load("paper-block").unwrap();
    file.rayleigh = Some(damperlab::model::RayleighFile {
        alpha: Some(alpha),
        beta: Some(beta),
    });
    let model = Model::check(&file).unwrap();
    let a = analysed(&model);
    (file, model, a)
}

fn vertical_request(mu: f64) -> DamperRequest {
    DamperRequest {
        body: 0,
        at: [0.0, 0.10],
        direction_deg: 90.0,
        target: Target::Mode(2),
        mass_ratio: mu,
    }
}

/// Den Hartog's design, added by `add_damper` on the paper's block (a three-DOF host whose
/// vertical mode is the target): the block's receptance has two peaks of equal height within
/// 2 %, found independently (golden-section search on the dense solve), at about
/// sqrt(1 + 2/μ) times the static deflection F/(2 k_y) = 1/14200 m. Den Hartog's optimum is
/// for an undamped main mass, so the block is undamped here (the model's own Rayleigh
/// damping, ζ = 1.07 % in that mode, makes the peaks 2.9 % unequal: see the next test).
#[wasm_bindgen_test(unsupported = test)]
fn den_hartog_on_the_block_gives_two_equal_peaks() {
    let (file, model, a) = block_with_rayleigh(0.0, 0.0);
    for mu in [0.02, 0.05, 0.1] {
        let request = vertical_request(mu);
        let design =
            design_damper(&model, &a.assembly, &a.modes, &request, Tuning::DenHartog).unwrap();
        let found = peaks(
            block_receptance(&file, &model, &request, &design, true),
            (4.0, 8.0),
            1500,
        );
        assert_eq!(found.len(), 2, "μ = {mu}: {found:?}");
        let (p1, p2) = (found[0].1, found[1].1);
        assert!((p1 / p2 - 1.0).abs() < 0.02, "μ = {mu}: {found:?}");
        let expected = (1.0 + 2.0 / mu).sqrt() / 14200.0;
        for (f, p) in &found {
            assert!((p / expected - 1.0).abs() < 0.01, "μ = {mu}: {p} at {f} Hz");
        }
    }
}

/// The Rayleigh damping on the damper (physics.md §§ 4 and 8). Its spring's share `β k_d` is a
/// dashpot in parallel with Den Hartog's, so the design subtracts it: with stiffness-
/// proportional damping only, the damped block's receptance is then exactly that of Den
/// Hartog's model, where Rayleigh damping does not touch the damper (to rounding), while the
/// design that ignores it (dashpot = c_opt) overdamps the damper — at β = 0.002 s its spring
/// adds 27 % to the optimum and the two peaks merge into one, 2.4 % higher. With the block's
/// own α and β, accounting lowers the highest peak and keeps it within 0.5 % of Den Hartog's
/// model; the mass share `α m_d` (a dashpot to ground) is left, and is 1 % of c_opt there.
#[wasm_bindgen_test(unsupported = test)]
fn rayleigh_damping_on_the_damper_is_accounted_for() {
    let (file, model, a) = block_with_rayleigh(0.0, 0.002);
    let request = vertical_request(0.05);
    let design = design_damper(&model, &a.assembly, &a.modes, &request, Tuning::DenHartog).unwrap();
    let r = design.rayleigh;
    assert!((r.across_spring - 0.002 * design.stiffness).abs() < 1e-12 * design.stiffness);
    assert_eq!(r.to_ground, 0.0);
    assert!((design.damping - (design.optimal_damping - r.across_spring)).abs() < 1e-12);
    let omega_d = design.tuned_frequency_hz * TAU;
    assert!((r.zeta - 0.001 * omega_d).abs() < 1e-15);
    assert!(!design.rayleigh_exceeds_optimum());
    let accounted = block_receptance(&file, &model, &request, &design, true);
    let ideal = block_receptance(&file, &model, &request, &design_ideal(&design), false);
    for k in 0..200 {
        let f = 4.0 + 4.0 * k as f64 / 199.0;
        let (x, y) = (accounted(f), ideal(f));
        assert!((x / y - 1.0).abs() < 1e-9, "{f} Hz: {x} vs {y}");
    }
    let ignored = peaks(
        block_receptance(&file, &model, &request, &design_ignoring(&design), true),
        (4.0, 8.0),
        1500,
    );
    let right = peaks(accounted, (4.0, 8.0), 1500);
    assert_eq!(right.len(), 2, "{right:?}");
    assert_eq!(ignored.len(), 1, "{ignored:?}");
    assert!(ignored[0].1 > 1.02 * right[0].1.max(right[1].1));

    // The block's own damping: accounting lowers the highest peak, to within 0.5 % of Den
    // Hartog's model.
    let (file, model, a) = block_with_rayleigh(0.1, 0.0005);
    let design = design_damper(&model, &a.assembly, &a.modes, &request, Tuning::DenHartog).unwrap();
    assert!((design.rayleigh.to_ground / design.optimal_damping - 0.0104).abs() < 1e-3);
    let highest = |d: &DamperDesign, on: bool| {
        peaks(
            block_receptance(&file, &model, &request, d, on),
            (4.0, 8.0),
            1500,
        )
        .iter()
        .map(|p| p.1)
        .fold(0.0, f64::max)
    };
    let (right, ignored, ideal) = (
        highest(&design, true),
        highest(&design_ignoring(&design), true),
        highest(&design_ideal(&design), false),
    );
    assert!(right < ignored, "{right} vs {ignored}");
    assert!((right / ideal - 1.0).abs() < 0.005, "{right} vs {ideal}");

    // β so large that its share alone exceeds Den Hartog's optimum: no dashpot, and said so.
    let (_, model, a) = block_with_rayleigh(0.0, 0.02);
    let design = design_damper(&model, &a.assembly, &a.modes, &request, Tuning::DenHartog).unwrap();
    assert!(design.rayleigh_exceeds_optimum());
    assert_eq!(design.damping, 0.0);
    // The paper's rule wants no damping and gets none added; the Rayleigh damping still gives
    // its damper ζ = α/(2ω_d) + βω_d/2.
    let (_, model, a) = block_with_rayleigh(0.1, 0.0005);
    let paper = design_damper(&model, &a.assembly, &a.modes, &request, Tuning::Paper).unwrap();
    assert_eq!((paper.damping, paper.optimal_damping), (0.0, 0.0));
    let w = paper.tuned_frequency_hz * TAU;
    assert!((paper.rayleigh.zeta - (0.1 / (2.0 * w) + 0.0005 * w / 2.0)).abs() < 1e-15);
    assert!(!paper.rayleigh_exceeds_optimum());
}

/// Den Hartog's model: the dashpot is the whole optimum (used with the Rayleigh damping taken
/// off the damper).
fn design_ideal(design: &DamperDesign) -> DamperDesign {
    DamperDesign {
        damping: design.optimal_damping,
        ..design.clone()
    }
}

/// The design that ignores the Rayleigh damping on the damper.
fn design_ignoring(design: &DamperDesign) -> DamperDesign {
    design_ideal(design)
}

/// Mistuning (±20 % on k_d) on the paper's block, driven by its motors: the paper's undamped
/// damper loses half its depth in dB (41 dB at the tuning, below 25 dB at ±20 %), falling on
/// either side; Den Hartog's, 19 dB deep, stays within 5 dB of that over the whole range (15 to
/// 20 dB): it trades depth for robustness.
#[wasm_bindgen_test(unsupported = test)]
fn mistuning_the_paper_rule_and_den_hartog() {
    let (file, model, a) = common::builtin("paper-block");
    let request = vertical_request(0.05);
    let target = a.modes.frequency_hz(1);
    let depth = |design: &DamperDesign, factor: f64| {
        let mistuned = mistune(design, factor).unwrap();
        let (f, _) = add_damper(&file, &model, &request, &mistuned);
        let damped = Model::check(&f).unwrap();
        let d = analysed(&damped);
        let output = probe(&damped, "block", [0.0, 0.10], damperlab::model::Axis::Y);
        Effect::new((&model, &a), (&damped, &d), &output)
            .unwrap()
            .at(target)
            .reduction_db()
            .unwrap()
    };
    let factors = [0.8, 0.9, 0.95, 1.0, 1.05, 1.1, 1.2];
    let paper = design_damper(&model, &a.assembly, &a.modes, &request, Tuning::Paper).unwrap();
    let p: Vec<f64> = factors.iter().map(|&c| depth(&paper, c)).collect();
    assert!(p[3] > 38.0, "{p:?}");
    assert!(p[0] < 25.0 && p[6] < 25.0, "{p:?}");
    assert!(p.windows(2).take(3).all(|w| w[0] < w[1]), "{p:?}");
    assert!(p.windows(2).skip(3).all(|w| w[0] > w[1]), "{p:?}");
    let dh = design_damper(&model, &a.assembly, &a.modes, &request, Tuning::DenHartog).unwrap();
    let d: Vec<f64> = factors.iter().map(|&c| depth(&dh, c)).collect();
    assert!(d.iter().all(|x| (x - d[3]).abs() < 5.0), "{d:?}");
    assert!(p[3] - p[0] > 15.0 && p[3] - p[6] > 15.0, "{p:?}");
    assert!(d[3] < p[3] - 15.0, "{d:?} vs {p:?}");

    // The function itself: k_d scaled, f_d by its square root, the rest kept; the Rayleigh
    // share across the spring follows the spring.
    let m = mistune(&dh, 1.2).unwrap();
    assert!((m.stiffness / dh.stiffness - 1.2).abs() < 1e-15);
    assert!((m.tuned_frequency_hz / dh.tuned_frequency_hz - 1.2f64.sqrt()).abs() < 1e-15);
    assert_eq!((m.mass, m.damping, m.mode), (dh.mass, dh.damping, dh.mode));
    assert!((m.rayleigh.across_spring / dh.rayleigh.across_spring - 1.2).abs() < 1e-12);
    let w = m.tuned_frequency_hz * TAU;
    assert!((m.rayleigh.zeta - (0.1 / (2.0 * w) + 0.0005 * w / 2.0)).abs() < 1e-15);
    assert_eq!(mistune(&dh, 1.0).unwrap(), dh);
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY, 0.2, 4.5] {
        let e = mistune(&dh, bad).unwrap_err().to_string();
        assert!(
            e.contains(&format!(
                "between {} and {}",
                MISTUNING_RANGE.0, MISTUNING_RANGE.1
            )),
            "{e}"
        );
    }
}

/// Requests the comparison cannot answer get a message that says why.
#[wasm_bindgen_test(unsupported = test)]
fn bad_requests() {
    let (file, after, a) = common::builtin("two-dof-absorber");
    let before = without(&file, "absorber");
    let b = analysed(&before);
    let on_absorber = probe(&after, "absorber", [0.0, 0.16], damperlab::model::Axis::Y);
    let e = Effect::new((&before, &b), (&after, &a), &on_absorber)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("the baseline has no body \"absorber\""), "{e}");
    let output = probe(&after, "main", [0.0, 0.0], damperlab::model::Axis::Y);
    let effect = Effect::new((&before, &b), (&after, &a), &output).unwrap();
    let e = effect.band_within(7.0, (0.1, 6.0)).unwrap_err().to_string();
    assert!(e.contains("the target 7 Hz lies outside"), "{e}");
    for bad in [0.0, -1.0, f64::NAN] {
        let e = effect.band(bad).unwrap_err().to_string();
        assert!(e.contains("must be > 0 Hz"), "{e}");
    }
    let e = effect.band_within(3.0, (4.0, 1.0)).unwrap_err().to_string();
    assert!(e.contains("0 ≤ low ≤ high"), "{e}");
    // An output the loads do not reach (the main mass's sideways motion is no DOF; its
    // rotation neither): no reduction, no band, and no NaN.
    let sideways = probe(&after, "main", [0.0, 0.0], damperlab::model::Axis::X);
    let effect = Effect::new((&before, &b), (&after, &a), &sideways).unwrap();
    let c = effect.at(3.0);
    assert_eq!((c.before, c.after), (Some(0.0), Some(0.0)));
    assert_eq!((c.reduction(), c.reduction_db()), (None, None));
    assert_eq!(effect.band(3.0).unwrap(), None);
}

/// The band search down to 0 Hz ends (its step turns absolute below 1 % of the target), and
/// a band reaching the static response is reported as reaching the range's end: here the
/// "damper" is a stiffer mount, which halves every response below the target.
#[wasm_bindgen_test(unsupported = test)]
fn a_band_down_to_zero_hertz_ends() {
    let (_, before, b) = common::builtin("sdof");
    let (mut file, _) = damperlab::catalog::load("sdof").unwrap();
    file.springs[0].k = Some(12000.0);
    let after = Model::check(&file).unwrap();
    let a = analysed(&after);
    let output = probe(&after, "mass", [0.0, 0.0], damperlab::model::Axis::Y);
    let effect = Effect::new((&before, &b), (&after, &a), &output).unwrap();
    let band = effect.band_within(1.0, (0.0, 8.0)).unwrap().unwrap();
    assert_eq!(band.low, Edge::RangeEnd(0.0));
    // Above: the stiffer mount's own resonance, 5.5 Hz, ends it before then.
    assert!(
        matches!(band.high, Edge::Crossing(f) if f > 3.0 && f < 5.52),
        "{band:?}"
    );
    assert!(band.evaluations < 30_000, "{}", band.evaluations);
    // A target 200 decades below the range's top, with the band holding all the way: the
    // search gives up with its limit rather than stepping for ever.
    let e = effect
        .band_within(1e-200, (0.0, 8.0))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("after 50000 frequencies, the most the search evaluates"),
        "{e}"
    );
    // Among the smallest doubles the steps barely progress: the search ends all the same.
    let e = effect
        .band_within(1e-320, (0.0, 1e-300))
        .unwrap_err()
        .to_string();
    assert!(e.contains("the band around 1e-320 Hz still holds"), "{e}");
}

//! The flat encoding a page's worker sends its results in: what it decodes is the analysis it
//! encoded, bit for bit (including what is missing: resonances, rigid-body modes, overdamped
//! modes), and anything else is refused rather than misread.

use damperlab::catalog::generated_chain;
use damperlab::doc::chart_probes;
use damperlab::model::Model;
use damperlab::solver::transfer::{Transfer, decode, encode};
use damperlab::solver::{Analysis, Method, Quantity, sweep_frequencies};
use wasm_bindgen_test::wasm_bindgen_test;

fn analysed(model: &Model, quantity: Quantity) -> Transfer {
    let a = Analysis::new(model).unwrap();
    let rows = a.assembly.probe_matrix(model, &chart_probes(model));
    let frequencies = sweep_frequencies(&model.sweep, &a.modes, a.poles.as_ref());
    let response = a.response_at(model, Some(&rows), &frequencies, quantity, Method::Auto);
    Transfer {
        modes: a.modes,
        poles: a.poles,
        response: Some(response),
    }
}

fn encoded(t: &Transfer) -> Vec<f64> {
    encode(&t.modes, t.poles.as_ref(), t.response.as_ref())
}

/// The bit patterns of `v`, for an exact comparison (a NaN equals itself, 0 and −0 differ).
fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn same(a: &Transfer, b: &Transfer) {
    assert_eq!(bits(&a.modes.omega), bits(&b.modes.omega));
    assert_eq!(
        bits(a.modes.shapes.as_slice()),
        bits(b.modes.shapes.as_slice())
    );
    assert_eq!(a.modes.shapes.shape(), b.modes.shapes.shape());
    assert_eq!(a.modes.rigid, b.modes.rigid);
    assert_eq!(bits(&a.modes.modal_mass), bits(&b.modes.modal_mass));
    assert_eq!(
        bits(&a.modes.modal_stiffness),
        bits(&b.modes.modal_stiffness)
    );
    assert_eq!(bits(&a.modes.modal_damping), bits(&b.modes.modal_damping));
    assert_eq!(a.modes.damping, b.modes.damping);
    assert_eq!(a.modes.proportional, b.modes.proportional);
    assert_eq!(a.modes.damping_is_exact(), b.modes.damping_is_exact());
    assert_eq!(a.poles, b.poles);
    let (ra, rb) = (a.response.as_ref(), b.response.as_ref());
    assert_eq!(ra.is_some(), rb.is_some());
    if let (Some(ra), Some(rb)) = (ra, rb) {
        assert_eq!(ra.quantity, rb.quantity);
        assert_eq!(ra.method, rb.method);
        assert_eq!(ra.banded_frequencies, rb.banded_frequencies);
        assert_eq!(bits(&ra.frequencies_hz), bits(&rb.frequencies_hz));
        assert_eq!(ra.values, rb.values);
    }
}

#[test]
#[wasm_bindgen_test]
fn chains_with_and_without_dashpots_round_trip() {
    for (bodies, dashpots, quantity) in [
        (3, false, Quantity::Displacement),
        (7, true, Quantity::Velocity),
        (12, true, Quantity::Acceleration),
    ] {
        let model = Model::check(&generated_chain(bodies, dashpots)).unwrap();
        let mut t = analysed(&model, quantity);
        assert_eq!(t.poles.as_ref().unwrap().coupled.is_empty(), !dashpots);
        same(&t, &decode(&encoded(&t)).unwrap());
        // A chain this short is swept the modal way; the count of banded frequencies that a
        // long one's sweep reports travels too.
        let r = t.response.as_mut().unwrap();
        assert_eq!(r.banded_frequencies, 0);
        let half = r.frequencies_hz.len() / 2;
        assert!(half > 0);
        r.banded_frequencies = half;
        let back = decode(&encoded(&t)).unwrap();
        assert_eq!(back.response.unwrap().banded_frequencies, half);
    }
}

#[test]
#[wasm_bindgen_test]
fn built_in_models_and_a_floating_model_round_trip() {
    for entry in damperlab::catalog::MODELS {
        let (_, model) = damperlab::catalog::load(entry.slug).unwrap();
        let t = analysed(&model, Quantity::Displacement);
        same(&t, &decode(&encoded(&t)).unwrap());
    }
    // Two guided bodies joined by a spring and nothing else: one rigid-body mode.
    let json = r#"{"format": "damperlab-model", "version": 1, "bodies": [
        {"id": "a", "mass": 2, "position": [0, 0], "guide": ["y"]},
        {"id": "b", "mass": 1e-3, "position": [1, 0], "guide": ["y"]}],
      "springs": [{"id": "k", "kind": "bushing", "from": "a", "to": "b", "at": [0.5, 0], "ky": 1e12}],
      "dampers": [{"id": "c", "kind": "bushing", "from": "a", "to": "b", "at": [0.5, 0], "cy": 3}]}"#;
    let (_, model) = Model::from_json(json).unwrap();
    let t = analysed(&model, Quantity::Displacement);
    assert_eq!(t.modes.rigid_count(), 1);
    same(&t, &decode(&encoded(&t)).unwrap());
}

#[test]
#[wasm_bindgen_test]
fn no_modes_no_poles_no_response() {
    let model = Model::check(&generated_chain(2, false)).unwrap();
    let mut t = analysed(&model, Quantity::Displacement);
    t.poles = None;
    t.response = None;
    same(&t, &decode(&encoded(&t)).unwrap());
}

#[test]
#[wasm_bindgen_test]
fn anything_else_is_refused() {
    let model = Model::check(&generated_chain(4, true)).unwrap();
    let data = encoded(&analysed(&model, Quantity::Displacement));
    assert!(decode(&[]).is_none());
    assert!(decode(&data[1..]).is_none(), "without its mark");
    assert!(decode(&data[..data.len() - 1]).is_none(), "cut short");
    let mut longer = data.clone();
    longer.push(0.0);
    assert!(decode(&longer).is_none(), "with more after it");
    let mut huge = data.clone();
    huge[1] = 1e15;
    assert!(decode(&huge).is_none(), "a count beyond the data");
    let mut fraction = data;
    fraction[1] = 2.5;
    assert!(decode(&fraction).is_none(), "a count that is no count");
}

/// The page's worker (`damperlab::ui::worker::analyse`) sends what `Analysis::new` and the
/// sweep give, bit for bit; first results, without the damped poles, come only while those
/// are still to be found (dashpots), and then once.
#[cfg(target_arch = "wasm32")]
#[wasm_bindgen_test]
fn the_workers_results_are_the_analysis_and_its_first_ones_come_with_dashpots_only() {
    use std::cell::RefCell;
    for dashpots in [false, true] {
        let file = generated_chain(4, dashpots);
        let model = Model::check(&file).unwrap();
        let firsts = RefCell::new(Vec::new());
        let last =
            damperlab::ui::worker::analyse(&file.to_json(), 1, &|d| firsts.borrow_mut().push(d))
                .unwrap();
        let expected = analysed(&model, Quantity::Velocity);
        same(&expected, &decode(&last[2..]).unwrap());
        let firsts = firsts.into_inner();
        assert_eq!(firsts.len(), usize::from(dashpots));
        if let Some(first) = firsts.first() {
            let first = decode(&first[2..]).unwrap();
            assert!(first.poles.is_none());
            assert!(!first.modes.damping_is_exact());
            assert_eq!(bits(&first.modes.omega), bits(&expected.modes.omega));
            let response = first.response.expect("the first results' response");
            assert_eq!(
                response.values.len(),
                expected.response.unwrap().values.len()
            );
        }
    }
}

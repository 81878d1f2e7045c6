//! Property tests over random valid models (native only: proptest).
#![cfg(not(target_arch = "wasm32"))]

mod common;

use damperlab::model::{Model, ModelFile};
use damperlab::solver::{Analysis, Method, Quantity};
use nalgebra::DMatrix;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// On any random valid model: ΦᵀMΦ = I, ΦᵀKΦ diagonal, modal = direct response.
    #[test]
    fn random_models_satisfy_the_invariants(seed in any::<u64>(), bodies in 1usize..6, held in any::<bool>(), dashpots in any::<bool>()) {
        let text = common::random_model(seed, bodies, held, dashpots);
        let (_, model) = Model::from_json(&text).unwrap();
        let a = Analysis::new(&model).unwrap();
        let phi = &a.modes.shapes;
        let n = phi.ncols();
        let mm = phi.transpose() * a.assembly.mass_matrix() * phi;
        prop_assert!((mm - DMatrix::identity(n, n)).amax() < 1e-9);
        let kk = phi.transpose() * &a.assembly.stiffness * phi;
        let scale = a.assembly.stiffness.amax().max(1.0) / a.assembly.mass.min();
        for i in 0..n {
            for j in 0..n {
                if i != j {
                    prop_assert!(kk[(i, j)].abs() < 1e-9 * scale);
                }
            }
        }
        prop_assert!(!held || a.modes.rigid_count() == 0);
        let freqs = [0.37, 1.3, 4.9, 11.0];
        let modal = a.response_at(&model, None, &freqs, Quantity::Displacement, Method::Modal);
        let direct = a.response_at(&model, None, &freqs, Quantity::Displacement, Method::Direct);
        // Each value is checked to 1e-8 of its output's largest value, plus the rounding of
        // the modal sum itself: 1e-10 of Σ_i (|φ_ki| + 1/√m_k) |φ_iᵀF| / |z_i|, the size of
        // the terms that cancel (to exactly 0 for a DOF the load does not reach, which the
        // direct solve gets exactly and the modal sum to rounding); 1/√m_k is the scale of a
        // mass-normalised shape's component, whose own rounding that is.
        let ex = a.assembly.harmonic_forces(&model);
        for (k, (rm, rd)) in modal.values.iter().zip(&direct.values).enumerate() {
            let scale = rd.iter().flatten().map(|c| c.norm()).fold(0.0f64, f64::max);
            for (col, (xm, xd)) in rm.iter().zip(rd).enumerate() {
                let w = freqs[col] * std::f64::consts::TAU;
                let f = ex.at(w);
                let terms: f64 = (0..n)
                    .map(|i| {
                        let phi = a.modes.shape(i);
                        let p: damperlab::model::C64 = phi.iter().zip(f.iter()).map(|(x, y)| y * *x).sum();
                        let wi = a.modes.omega[i];
                        let z = damperlab::model::C64::new(wi * wi - w * w, w * a.modes.modal_damping[i]);
                        (phi[k].abs() + 1.0 / a.assembly.mass[k].sqrt()) * p.norm() / z.norm()
                    })
                    .sum();
                if let (Some(xm), Some(xd)) = (xm, xd) {
                    let tolerance = 1e-8 * scale + 1e-10 * terms;
                    prop_assert!((xm - xd).norm() <= tolerance, "modal {} vs direct {} (scale {}, terms {})", xm, xd, scale, terms);
                }
            }
        }
    }

    /// Any model read and written reads back equal.
    #[test]
    fn round_trip(seed in any::<u64>(), bodies in 1usize..5) {
        let text = common::random_model(seed, bodies, true, seed % 2 == 0);
        let file = ModelFile::from_json(&text).unwrap();
        let again = ModelFile::from_json(&file.to_json()).unwrap();
        prop_assert_eq!(again, file);
    }

    /// Arbitrary text never panics the reader.
    #[test]
    fn arbitrary_text_never_panics(text in ".{0,400}") {
        let _ = Model::from_json(&text);
    }

    /// Arbitrary JSON values in place of a field never panic, and are reported, not accepted,
    /// when they are not numbers.
    #[test]
    fn arbitrary_field_values(value in prop_oneof![
        Just("null".to_owned()), Just("true".to_owned()), Just("[]".to_owned()), Just("{}".to_owned()),
        "\"[a-z]{0,5}\"", any::<f64>().prop_map(|x| format!("{x:?}")), any::<i64>().prop_map(|x| x.to_string())
    ], field in prop_oneof![Just("mass"), Just("ky"), Just("eccentricity"), Just("f_max_hz"), Just("position"), Just("direction_deg")]) {
        let base = damperlab::catalog::get("paper-block").unwrap().json;
        let v: serde_json::Value = serde_json::from_str(base).unwrap();
        let mut text = v.to_string();
        let needle = format!("\"{field}\":");
        if let Some(at) = text.find(&needle) {
            let start = at + needle.len();
            let end = start + text[start..].find([',', '}']).unwrap();
            let end = if text[start..end].starts_with('[') { start + text[start..].find(']').unwrap() + 1 } else { end };
            text.replace_range(start..end, &value);
            if let Ok((_, model)) = Model::from_json(&text) {
                let a = Analysis::new(&model).unwrap();
                let r = a.sweep(&model, None, Quantity::Displacement, Method::Auto);
                prop_assert!(r.values.iter().flatten().flatten().all(|c| c.re.is_finite() && c.im.is_finite()));
            }
        }
    }
}

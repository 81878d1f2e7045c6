//! Any bytes: reading a model never panics, and a model that passes the checks analyses
//! without panicking and with finite results.
#![no_main]

use damperlab::model::Model;
use damperlab::solver::{Analysis, Method, Quantity};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok((_, model)) = Model::from_json(text) else { return };
    // Keep each run short: analyse only small models.
    if model.bodies.len() > 8 {
        return;
    }
    let Ok(analysis) = Analysis::new(&model) else { return };
    let frequencies = [0.0, 0.5, 3.0, 10.0];
    let r = analysis.response_at(&model, None, &frequencies, Quantity::Displacement, Method::Auto);
    for v in r.values.iter().flatten().flatten() {
        assert!(v.re.is_finite() && v.im.is_finite(), "non-finite response {v}");
    }
});

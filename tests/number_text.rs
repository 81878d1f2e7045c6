//! Numbers through the model file's JSON, bit for bit, natively and in Node: every finite f64
//! (1e-300 to 1e300 with full mantissas, subnormals, both zeros, the extremes, random bit
//! patterns) survives `to_json` → `from_json` and `to_value` → `from_value`; number texts are
//! read with correct rounding (the model reader parses each number's text itself); numbers
//! beyond f64's range are refused by name.

mod common;

use common::Rng;
use damperlab::catalog;
use damperlab::model::ModelFile;
use wasm_bindgen_test::wasm_bindgen_test;

/// Finite values across the whole range of f64.
fn values() -> Vec<f64> {
    let mut r = Rng::new(0x5eed);
    let mut v = vec![
        0.0,
        -0.0,
        1.0,
        0.1,
        1e-7,
        f64::MAX,
        f64::MIN_POSITIVE,
        f64::EPSILON,
        5e-324,
        1e16,
        1e15,
        0.30000000000000004,
        9007199254740993.0,
    ];
    for e in -300..=300 {
        // A decade with a random full mantissa in it.
        v.push(10f64.powi(e) * r.range(1.0, 10.0));
    }
    for _ in 0..500 {
        let x = f64::from_bits(r.next());
        if x.is_finite() {
            v.push(x);
        }
        v.push(f64::from_bits(r.next() >> 12)); // subnormal
    }
    let negated: Vec<f64> = v.iter().map(|x| -x).collect();
    v.extend(negated);
    v
}

/// A built-in model carrying `x` in a scalar, an optional and a point field.
fn carrying(x: f64) -> ModelFile {
    let mut file = ModelFile::from_json(catalog::get("paper-block-damper").unwrap().json).unwrap();
    file.bodies[0].mass = x;
    file.bodies[0].inertia = Some(x);
    file.bodies[0].position = [x, -x];
    file
}

fn carried(file: &ModelFile) -> [u64; 4] {
    let b = &file.bodies[0];
    [
        b.mass.to_bits(),
        b.inertia.unwrap_or(f64::NAN).to_bits(),
        b.position[0].to_bits(),
        b.position[1].to_bits(),
    ]
}

#[wasm_bindgen_test(unsupported = test)]
fn every_finite_number_round_trips_bit_for_bit() {
    for x in values() {
        let file = carrying(x);
        let want = carried(&file);
        let text = file.to_json();
        let back = ModelFile::from_json(&text).unwrap_or_else(|e| panic!("{x:e}: {e}"));
        assert_eq!(carried(&back), want, "{x:e} through the text {text:.0}");
        let back = ModelFile::from_value(&file.to_value()).unwrap();
        assert_eq!(carried(&back), want, "{x:e} through a Value");
        // The written text reads back to the same text: nothing drifts on a second save.
        assert_eq!(back.to_json(), text, "{x:e}");
    }
}

/// Number texts the way people write them, against the standard library's parser (correctly
/// rounded) and against hand-checked bits.
#[wasm_bindgen_test(unsupported = test)]
fn number_texts_are_read_with_correct_rounding() {
    let base = catalog::get("paper-block-damper").unwrap().json;
    assert!(base.contains(r#""mass": 10.0"#));
    let read = |literal: &str| -> f64 {
        let text = base.replacen(r#""mass": 10.0"#, &format!(r#""mass": {literal}"#), 1);
        ModelFile::from_json(&text)
            .unwrap_or_else(|e| panic!("{literal}: {e}"))
            .bodies[0]
            .mass
    };
    for literal in [
        "10",
        "-0",
        "0.1",
        "1E5",
        "1e+5",
        "2.5e-7",
        "123456789012345678901234567890",
        "0.30000000000000004",
        // Halfway between two f64 (2^53 + 1) and just above it: round to even, then up.
        "9007199254740993",
        "9007199254740993.000000000001",
        "2.2250738585072011e-308",
        "4.9406564584124654e-324",
        "1e-400",
        "1.7976931348623157e308",
    ] {
        let want: f64 = literal.parse().unwrap();
        assert_eq!(read(literal).to_bits(), want.to_bits(), "{literal}");
    }
    assert_eq!(
        read("9007199254740993").to_bits(),
        9007199254740992f64.to_bits()
    );
    assert_eq!(
        read("9007199254740993.000000000001").to_bits(),
        9007199254740994f64.to_bits()
    );
    assert_eq!(read("-0").to_bits(), (-0.0f64).to_bits());
    assert_eq!(read("1e-400").to_bits(), 0);
    assert_eq!(read("0.1").to_bits(), 0x3FB9_9999_9999_999A);
}

#[wasm_bindgen_test(unsupported = test)]
fn numbers_beyond_f64_are_refused_by_name() {
    let base = catalog::get("paper-block-damper").unwrap().json;
    for literal in ["1e400", "-1.8e308", "1".repeat(400).as_str()] {
        let text = base.replacen(r#""mass": 10.0"#, &format!(r#""mass": {literal}"#), 1);
        let e = ModelFile::from_json(&text).unwrap_err().to_string();
        assert!(
            e.contains("bodies[0] (\"block\"): mass is out of range: ")
                && e.contains("is beyond the largest number"),
            "{literal}: {e}"
        );
    }
}

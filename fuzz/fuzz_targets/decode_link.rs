//! Any bytes as a share link: decoding never panics, and what it returns is bounded — a view
//! in its documented ranges, a model that passed the checks — and a decoded model and view
//! survive a link of their own.
//!
//! The first byte chooses what the rest is, so that every layer is reached: `% 3 == 0` the
//! whole input is the model's JSON (the seeds in `models/` start with `{`, 123 % 3 == 0),
//! packed into a link as the encoder would; `1` the zlib stream inside a link; `2` the
//! fragment's text itself.
#![no_main]

use base64::Engine as _;
use damperlab::model::check::{MAX_FREQUENCY_HZ, MAX_OUTPUTS};
use damperlab::share::{self, MAX_FRAGMENT_BYTES, MAX_INFLATED_BYTES, MAX_MODE};
use libfuzzer_sys::fuzz_target;

fn packed(bytes: &[u8]) -> String {
    format!("#m1.{}", base64::engine::general_purpose::URL_SAFE_NO_PAD.encode(bytes))
}

fuzz_target!(|data: &[u8]| {
    let Some((&first, rest)) = data.split_first() else {
        return;
    };
    let fragment = match first % 3 {
        0 => packed(&miniz_oxide::deflate::compress_to_vec_zlib(data, 1)),
        1 => packed(rest),
        _ => match std::str::from_utf8(rest) {
            Ok(text) => text.to_owned(),
            Err(_) => return,
        },
    };
    let Ok(link) = share::decode(&fragment) else {
        return;
    };
    let v = &link.view;
    assert!((1..=MAX_MODE).contains(&v.mode));
    assert!(v.excitation_hz.is_none_or(|f| (0.0..=MAX_FREQUENCY_HZ).contains(&f)));
    assert!(v.hidden.iter().all(|&i| i < MAX_OUTPUTS));
    if let Some(m) = link.model {
        // Written again, a number may take more characters than it was given in ("1e9" is
        // "1000000000.0"), at most about four times as many.
        let json = serde_json::to_string(&m.file).unwrap();
        assert!(json.len() <= 5 * MAX_INFLATED_BYTES);
        let relink = share::full_link(&m.file, v);
        if json.len() <= MAX_INFLATED_BYTES && relink.len() <= MAX_FRAGMENT_BYTES {
            let again = share::decode(&relink).expect("a decoded model's own link opens");
            assert_eq!(&again.view, v);
            let again = again.model.unwrap();
            assert_eq!(serde_json::to_string(&again.file).unwrap(), json);
            assert_eq!(again.model, m.model);
        }
    }
});

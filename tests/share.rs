//! Share links, natively and under Node: every built-in and random model goes through a link
//! and comes back with every number bit-exact, views come back unchanged, and hostile links —
//! empty, cut short, changed, too new, deflate bombs, 10 MB — are refused with a message that
//! says what is wrong. Decode times are printed (`cargo test --release --test share --
//! --nocapture`), not asserted.

mod common;

use damperlab::catalog;
use damperlab::model::ModelFile;
use damperlab::share::{
    self, Animation, Link, LinkView, MAX_FRAGMENT_BYTES, Quantity, ShareError, decode,
};
use wasm_bindgen_test::wasm_bindgen_test;

/// Prints a line: to stdout natively, to the console under Node (shown with `--nocapture`).
macro_rules! say {
    ($($t:tt)*) => {{
        #[cfg(target_arch = "wasm32")]
        wasm_bindgen_test::console_log!($($t)*);
        #[cfg(not(target_arch = "wasm32"))]
        println!($($t)*);
    }};
}

/// Milliseconds since an arbitrary start: `Instant` natively, `Date.now()` under Node.
fn now_ms() -> f64 {
    #[cfg(target_arch = "wasm32")]
    {
        js_sys::Date::now()
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        use std::sync::OnceLock;
        static START: OnceLock<std::time::Instant> = OnceLock::new();
        START
            .get_or_init(std::time::Instant::now)
            .elapsed()
            .as_secs_f64()
            * 1e3
    }
}

/// Decodes `fragment` repeatedly and prints the median time per decode.
fn timed(what: &str, fragment: &str) -> Result<Link, ShareError> {
    let mut times = Vec::new();
    let mut result = None;
    // Enough repeats for the millisecond clock under Node to resolve a fast decode; the
    // figures mean something in a release build only, so a debug build does few.
    let (rounds, per_round) = if cfg!(debug_assertions) {
        (1, 1)
    } else {
        (5, 20)
    };
    for _ in 0..rounds {
        let start = now_ms();
        for _ in 0..per_round {
            result = Some(decode(fragment));
        }
        times.push((now_ms() - start) / per_round as f64);
    }
    times.sort_by(f64::total_cmp);
    say!(
        "decode {what} ({} bytes): {:.3} ms (median of {rounds} × {per_round})",
        fragment.len(),
        times[rounds / 2]
    );
    result.unwrap()
}

#[track_caller]
fn refused(what: &str, fragment: &str, expected: &str) -> ShareError {
    let e = match timed(what, fragment) {
        Ok(link) => panic!("{what}: expected an error, got {:?}", link.view),
        Err(e) => e,
    };
    let message = e.to_string();
    assert!(
        message.contains(expected),
        "{what}: expected {expected:?} in {message:?}"
    );
    e
}

/// The model a link carries, which must be there.
fn carried(link: &str) -> share::LinkModel {
    decode(link)
        .unwrap_or_else(|e| panic!("{e}"))
        .model
        .expect("the link carries a model")
}

/// Bit-exact equality of two model files: the same structure and the same written JSON
/// (shortest round-trip numbers, so equal text is equal bits, unlike `==` on 0.0 and -0.0).
#[track_caller]
fn assert_identical(a: &ModelFile, b: &ModelFile) {
    assert_eq!(a, b);
    assert_eq!(
        serde_json::to_string(a).unwrap(),
        serde_json::to_string(b).unwrap()
    );
}

/// A link to a model that is no built-in (the paper's block with a changed name).
fn edited_builtin() -> ModelFile {
    let (mut file, _) = catalog::load("paper-block-damper").unwrap();
    file.name = Some("Block with damper, edited".to_owned());
    file
}

#[wasm_bindgen_test(unsupported = test)]
fn every_builtin_model_survives_a_full_link_and_has_a_short_one() {
    for entry in catalog::MODELS {
        let (file, model) = catalog::load(entry.slug).unwrap();
        let full = share::full_link(&file, &LinkView::default());
        assert!(full.starts_with("#m1."), "{full}");
        let back = carried(&full);
        assert_identical(&back.file, &file);
        assert_eq!(back.model, model);
        assert_eq!(back.example, None);

        let short = share::link(&file, &LinkView::default());
        assert_eq!(short, format!("#example={}", entry.slug));
        assert_eq!(share::builtin_slug(&file), Some(entry.slug));
        let back = carried(&short);
        assert_eq!(back.example, Some(entry.slug));
        assert_identical(&back.file, &file);
    }
    // A changed model gets the full link.
    let file = edited_builtin();
    assert_eq!(share::builtin_slug(&file), None);
    assert!(share::link(&file, &LinkView::default()).starts_with("#m1."));
}

#[wasm_bindgen_test(unsupported = test)]
fn a_changed_number_is_not_the_builtin_model() {
    let (mut file, _) = catalog::load("sdof").unwrap();
    let k = file.springs[0].ky.or(file.springs[0].k).unwrap();
    let bumped = f64::from_bits(k.to_bits() + 1);
    if file.springs[0].ky.is_some() {
        file.springs[0].ky = Some(bumped);
    } else {
        file.springs[0].k = Some(bumped);
    }
    assert_eq!(share::builtin_slug(&file), None);
    let back = carried(&share::link(&file, &LinkView::default()));
    assert_identical(&back.file, &file);
}

#[wasm_bindgen_test(unsupported = test)]
fn random_models_survive_a_link_bit_exact() {
    for seed in 0..40u64 {
        let text =
            common::random_model(seed, 1 + (seed % 6) as usize, seed % 3 != 0, seed % 2 == 0);
        let (file, model) = damperlab::model::Model::from_json(&text).unwrap();
        let back = carried(&share::full_link(&file, &LinkView::default()));
        assert_identical(&back.file, &file);
        assert_eq!(back.model, model);
    }
}

/// Views that exercise every key and its edge values.
fn views() -> Vec<LinkView> {
    vec![
        LinkView::default(),
        LinkView {
            mode: 3,
            animation: Animation::Forced,
            excitation_hz: Some(5.1234567890123),
            quantity: Quantity::Velocity,
            log_scale: false,
            hidden: vec![2, 0],
        },
        LinkView {
            mode: share::MAX_MODE,
            excitation_hz: Some(0.0),
            quantity: Quantity::Acceleration,
            hidden: vec![99],
            ..LinkView::default()
        },
        LinkView {
            excitation_hz: Some(1e-300),
            ..LinkView::default()
        },
        LinkView {
            excitation_hz: Some(1e6),
            ..LinkView::default()
        },
        LinkView {
            excitation_hz: Some(f64::from_bits(0.1f64.to_bits() + 1)),
            ..LinkView::default()
        },
    ]
}

#[wasm_bindgen_test(unsupported = test)]
fn views_survive_both_kinds_of_link() {
    let (file, _) = catalog::load("two-dof-absorber").unwrap();
    for view in views() {
        for fragment in [
            share::full_link(&file, &view),
            share::example_link("two-dof-absorber", &view),
        ] {
            let link = decode(&fragment).unwrap();
            assert_eq!(link.view, view, "{fragment}");
            assert_eq!(
                link.view.excitation_hz.map(f64::to_bits),
                view.excitation_hz.map(f64::to_bits)
            );
            assert!(!link.embed);
        }
    }
    let view = &views()[1];
    assert_eq!(
        share::example_link("sdof", view),
        "#example=sdof&mode=3&anim=forced&hz=5.1234567890123&q=vel&scale=linear&hide=2,0"
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn fragments_without_a_model_flags_and_unknown_keys() {
    let link = decode("").unwrap();
    assert_eq!(link.model, None);
    assert_eq!(link.view, LinkView::default());
    let link = decode("#embed").unwrap();
    assert!(link.embed && link.model.is_none());
    let link = decode("#example=sdof&embed&mode=2&future=1&flag").unwrap();
    assert!(link.embed);
    assert_eq!(link.view.mode, 2);
    assert_eq!(link.model.unwrap().example, Some("sdof"));
    // A padded payload (some tools add '=') reads as well.
    let (file, _) = catalog::load("sdof").unwrap();
    let full = share::full_link(&file, &LinkView::default());
    let padding = "=".repeat((4 - (full.len() - 4) % 4) % 4);
    assert_identical(&carried(&format!("{full}{padding}")).file, &file);
    // Percent-encoded by a chat or mail program, a link still opens what it carries.
    let link = decode("#example%3Dsdof&mode%3D2").unwrap();
    assert_eq!(link.model.unwrap().example, Some("sdof"));
    assert_eq!(link.view.mode, 2);
    let encoded = full.replacen("#m1.", "#m1%2E", 1);
    assert_identical(&carried(&encoded).file, &file);
    // Encoded whole, separators too (`encodeURIComponent` of the fragment).
    let link = decode("#example%3Dsdof%26mode%3D2%26embed").unwrap();
    assert_eq!(link.model.unwrap().example, Some("sdof"));
    assert_eq!(link.view.mode, 2);
    assert!(link.embed);
    let whole = format!(
        "#{}",
        full[1..]
            .replace('.', "%2E")
            .replace('&', "%26")
            .replace('=', "%3D")
    );
    assert_identical(&carried(&format!("{whole}%26mode%3D1")).file, &file);
    // A lone or non-ASCII escape is kept as written (and read as what it is).
    assert!(decode("#flag%&embed").unwrap().embed);
    assert!(decode("#%E2%80&embed").unwrap().embed);
    // A damaged link still says it asks for the embed mode (its frame keeps the layout).
    assert!(decode("#m1.eNqrVkrOTFGyUlAqzs9NBQA&embed").is_err());
    assert!(share::asks_embed("#m1.eNqrVkrOTFGyUlAqzs9NBQA&embed"));
    assert!(share::asks_embed("m1.x%26embed"));
    assert!(!share::asks_embed("#m1.eNqrVkrOTFGyUlAqzs9NBQA&embedded"));
}

/// The payload part of a full link (after `#m1.`, before any `&`).
fn payload(link: &str) -> &str {
    let data = link.strip_prefix("#m1.").unwrap();
    data.split('&').next().unwrap()
}

#[wasm_bindgen_test(unsupported = test)]
fn empty_links() {
    refused(
        "\"#m1.\"",
        "#m1.",
        "this link is damaged: it has no model data after \"m1.\"",
    );
    refused("\"#m1\"", "#m1", "it has no model data");
    refused("\"#example=\"", "#example=", "it names no built-in model");
}

#[wasm_bindgen_test(unsupported = test)]
fn links_cut_short() {
    let full = share::full_link(&edited_builtin(), &LinkView::default());
    let data = payload(&full);
    let mut cases = 0;
    for keep in (1..data.len())
        .rev()
        .step_by(7)
        .chain([1, 2, 3, data.len() - 1])
    {
        let cut = format!("#m1.{}", &data[..keep]);
        let e = match decode(&cut) {
            Ok(_) => panic!("cut to {keep} characters, the link still opened"),
            Err(e) => e.to_string(),
        };
        assert!(e.starts_with("this link is damaged: "), "{keep}: {e}");
        assert!(
            e.contains("cut short") || e.contains("checksum") || e.contains("not a compressed"),
            "{keep}: {e}"
        );
        cases += 1;
    }
    assert!(cases > 50);
    refused(
        "cut to half",
        &format!("#m1.{}", &data[..data.len() / 2]),
        "cut short",
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn every_changed_character_is_caught() {
    let original = edited_builtin();
    let full = share::full_link(&original, &LinkView::default());
    let data = payload(&full);
    let mut unchanged = 0;
    const ALPHABET: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";
    for i in 0..data.len() {
        for shift in [1, 17, 40] {
            let old = data.as_bytes()[i];
            let at = ALPHABET.iter().position(|&c| c == old).unwrap();
            let new = ALPHABET[(at + shift) % 64];
            let mut changed = data.as_bytes().to_vec();
            changed[i] = new;
            let fragment = format!("#m1.{}", String::from_utf8(changed).unwrap());
            match decode(&fragment) {
                // Bits that deflate leaves unused (padding before the checksum) may change
                // without changing what the link says: it must then open the very same model.
                Ok(link) => {
                    let back = link.model.expect("a model").file;
                    assert_eq!(
                        serde_json::to_string(&back).unwrap(),
                        serde_json::to_string(&original).unwrap(),
                        "character {i} changed to {:?}: the link opened another model",
                        new as char
                    );
                    unchanged += 1;
                }
                Err(e) => {
                    let e = e.to_string();
                    assert!(
                        e.starts_with("this link is damaged: ")
                            || e.starts_with("this link's model is not valid: "),
                        "{i}: {e}"
                    );
                }
            }
        }
    }
    // Only the unused bits of the last bytes may change unnoticed.
    assert!(unchanged <= 6, "{unchanged} changes went unnoticed");
    let mid = data.len() / 2;
    let mut changed = data.as_bytes().to_vec();
    changed[mid] = if changed[mid] == b'A' { b'B' } else { b'A' };
    refused(
        "one character changed",
        &format!("#m1.{}", String::from_utf8(changed).unwrap()),
        "this link is damaged: ",
    );
    refused(
        "a character outside the alphabet",
        &format!("#m1.{}!{}", &data[..10], &data[11..]),
        "it contains '!' at character 11 of its data",
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn links_from_a_newer_damperlab() {
    let full = share::full_link(&edited_builtin(), &LinkView::default());
    let data = payload(&full);
    refused(
        "link version 2",
        &format!("#m2.{data}"),
        "this link was made with a newer DamperLab (link version 2; this one reads up to 1)",
    );
    refused(
        "a huge link version",
        &format!("#m123456789012345678901234567890.{data}"),
        "this link was made with a newer DamperLab",
    );
    refused(
        "link version 0",
        &format!("#m0.{data}"),
        "its version is m0",
    );
    // A model of format version 2 inside a version-1 link.
    let mut value = edited_builtin().to_value();
    value["version"] = serde_json::json!(2);
    refused(
        "model format version 2",
        &link_of_json(&value.to_string()),
        "this link was made with a newer DamperLab (model format version 2; this one reads up to 1)",
    );
    refused(
        "an unknown example",
        "#example=paper-block-with-two-dampers",
        "the built-in model \"paper-block-with-two-dampers\", which this DamperLab does not have",
    );
}

/// A version-1 link of any text, made as the encoder makes one.
fn link_of_json(text: &str) -> String {
    use base64::Engine as _;
    let data = miniz_oxide::deflate::compress_to_vec_zlib(text.as_bytes(), 10);
    format!(
        "#m1.{}",
        base64::engine::general_purpose::URL_SAFE_NO_PAD.encode(data)
    )
}

#[wasm_bindgen_test(unsupported = test)]
fn links_to_bad_models_pass_the_same_gate_as_files() {
    let mut value = edited_builtin().to_value();
    value["bodies"][0]["mass"] = serde_json::json!(-1.0);
    refused(
        "a negative mass",
        &link_of_json(&value.to_string()),
        "this link's model is not valid: bodies[0] (\"block\"): mass must be > 0, got -1",
    );
    refused(
        "a key given twice",
        &link_of_json(&value.to_string().replacen(
            r#""mass":-1.0"#,
            r#""mass":-1.0,"mass":10.0"#,
            1,
        )),
        "this link's model is not valid: line 1, column",
    );
    refused(
        "a list instead of a model",
        &link_of_json("[1, 2, 3]"),
        "this link's model is not valid: a model must be a JSON object, got a list",
    );
    refused(
        "text that is not JSON",
        &link_of_json("hello"),
        "this link is damaged: it unpacks to something that is not a model (expected value)",
    );
    refused(
        "bytes that are not text",
        &link_of_json("\u{0}\u{1}"),
        "it unpacks to something that is not a model",
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn bad_view_settings_name_the_key() {
    for (fragment, expected) in [
        (
            "#example=sdof&mode=0",
            "mode must be a mode number from 1 to 1500, got \"0\"",
        ),
        (
            "#example=sdof&mode=abc",
            "mode must be a mode number from 1 to 1500, got \"abc\"",
        ),
        (
            "#example=sdof&hz=-1",
            "hz must be a frequency from 0 to 1e6 Hz, got \"-1\"",
        ),
        ("#example=sdof&hz=NaN", "hz must be a frequency"),
        ("#example=sdof&hz=inf", "hz must be a frequency"),
        (
            "#example=sdof&q=jerk",
            "q must be \"disp\", \"vel\" or \"acc\", got \"jerk\"",
        ),
        (
            "#example=sdof&anim=x",
            "anim must be \"mode\" or \"forced\"",
        ),
        (
            "#example=sdof&scale=ln",
            "scale must be \"log\" or \"linear\"",
        ),
        (
            "#example=sdof&hide=1,x",
            "hide must be output indices from 0 to 99, got \"1,x\"",
        ),
        ("#example=sdof&hide=100", "hide must be output indices"),
        ("#example=sdof&example=paper-block", "it carries two models"),
    ] {
        let e = decode(fragment).unwrap_err().to_string();
        assert!(e.starts_with("this link is damaged: "), "{fragment}: {e}");
        assert!(
            e.contains(expected),
            "{fragment}: expected {expected:?} in {e:?}"
        );
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn hostile_links_fail_quickly() {
    // A deflate bomb: 12 MB of spaces in a link under 16 KB; inflating stops at 1 MiB.
    let bomb = link_of_json(&" ".repeat(12 << 20));
    assert!(bomb.len() <= MAX_FRAGMENT_BYTES, "{}", bomb.len());
    refused(
        "a deflate bomb of spaces",
        &bomb,
        "it unpacks to more than 1 MiB",
    );
    // The same as valid JSON, opening brackets 1 MiB deep: the parser's depth limit stops it.
    let nested = link_of_json(&"[".repeat(1 << 20));
    refused("1 MiB of nested lists", &nested, "recursion limit exceeded");
    // A 10 MB string: refused before it is read.
    let huge = format!("#m1.{}", "A".repeat(10_000_000));
    let e = refused(
        "a 10 MB link",
        &huge,
        "this link is too long to open (10000004 characters",
    );
    assert_eq!(e, ShareError::TooLong { bytes: 10_000_004 });
    // The largest decode that succeeds: a valid model padded with spaces to just under the
    // cap, and a model with a long description.
    let text = edited_builtin().to_value().to_string();
    let padded = format!(
        "{text}{}",
        " ".repeat(share::MAX_INFLATED_BYTES - text.len())
    );
    let link = link_of_json(&padded);
    assert!(
        timed("a model padded to 1 MiB", &link)
            .unwrap()
            .model
            .is_some()
    );
    let mut file = edited_builtin();
    file.description = Some("vibration ".repeat(90_000));
    let link = share::full_link(&file, &LinkView::default());
    assert!(link.len() <= MAX_FRAGMENT_BYTES, "{}", link.len());
    assert_identical(
        &timed("a 900 kB description", &link)
            .unwrap()
            .model
            .unwrap()
            .file,
        &file,
    );
    // An ordinary full link, for comparison.
    let full = share::full_link(&edited_builtin(), &views()[1]);
    assert!(timed("an ordinary full link", &full).is_ok());
}

#[wasm_bindgen_test(unsupported = test)]
fn link_lengths_of_the_builtin_models() {
    let view = LinkView {
        mode: 2,
        excitation_hz: Some(4.97),
        ..LinkView::default()
    };
    say!(
        "{:<22} {:>6} {:>6} {:>10}   (fragment only, with mode and hz)",
        "model",
        "full",
        "short",
        "no descr."
    );
    for entry in catalog::MODELS {
        let (mut file, _) = catalog::load(entry.slug).unwrap();
        let full = share::full_link(&file, &view);
        let short = share::link(&file, &view);
        file.description = None;
        let bare = share::full_link(&file, &view);
        say!(
            "{:<22} {:>6} {:>6} {:>10}",
            entry.slug,
            full.len(),
            short.len(),
            bare.len()
        );
        assert!(short.len() < 80, "{short}");
        if entry.slug == catalog::DEFAULT {
            let start = now_ms();
            for _ in 0..20 {
                assert_eq!(share::link(&file, &view).len(), bare.len());
            }
            say!(
                "share::link of an edited model: {:.3} ms (mean of 20)",
                (now_ms() - start) / 20.0
            );
        }
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn a_number_beyond_f64_in_a_link_is_named_as_such() {
    let text = damperlab::catalog::get("paper-block")
        .unwrap()
        .json
        .replacen("\"mass\": 10.0", "\"mass\": 1e400", 1);
    assert!(text.contains("1e400"));
    let e = share::decode(&link_of_json(&text)).unwrap_err().to_string();
    assert!(e.contains("out of range") && e.contains("1e+400"), "{e}");
    assert!(!e.contains("null"), "{e}");
}

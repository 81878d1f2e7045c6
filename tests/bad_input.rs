//! Every kind of bad input is rejected with a message that names the element and the field.

mod common;

use common::error;
use damperlab::model::{Model, ModelFile};
use wasm_bindgen_test::wasm_bindgen_test;

/// The paper-block-damper model with one edit applied to its JSON text.
fn edited(from: &str, to: &str) -> String {
    let text = damperlab::catalog::get("paper-block-damper").unwrap().json;
    assert!(text.contains(from), "test edit {from:?} not found");
    text.replacen(from, to, 1)
}

#[track_caller]
fn rejects(text: &str, expected: &str) {
    let e = error(text);
    assert!(e.contains(expected), "expected {expected:?} in:\n{e}");
}

#[wasm_bindgen_test(unsupported = test)]
fn json_syntax_errors_give_line_and_column() {
    let text = edited(r#""mass": 10.0,"#, r#""mass": 10.0,,"#);
    let e = error(&text);
    assert!(e.starts_with("line 7, column 34: "), "{e}");
    assert!(e.contains("not valid JSON"), "{e}");
    rejects(
        "",
        "line 1, column 0: the file is not valid JSON: EOF while parsing",
    );
    rejects("[1, 2]", "a model must be a JSON object, got a list");
}

#[wasm_bindgen_test(unsupported = test)]
fn format_and_version() {
    rejects(
        r#"{"version": 1, "bodies": []}"#,
        "missing field \"format\"",
    );
    rejects(
        r#"{"format": "other", "version": 1}"#,
        "format must be \"damperlab-model\", got the string \"other\"",
    );
    rejects(
        &edited(r#""version": 1"#, r#""version": 2"#),
        "this model was made with a newer DamperLab (format version 2; this one reads versions up to 1)",
    );
    rejects(
        &edited(r#""version": 1"#, r#""version": "1""#),
        "unknown version \"1\"",
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn unknown_fields() {
    rejects(
        &edited(r#""name""#, r#""nmae""#),
        "unknown field \"nmae\"; a model has:",
    );
    rejects(
        &edited(r#""mass": 10.0,"#, r#""mass": 10.0, "colour": "red","#),
        "bodies[0] (\"block\"): unknown field \"colour\"; a body has:",
    );
    rejects(
        &edited(
            r#""kx": 2500, "ky": 7100, "kr": 0}"#,
            r#""kx": 2500, "ky": 7100, "kr": 0, "k": 5}"#,
        ),
        "springs[0] (\"left\"): field \"k\" belongs to a coil spring, not to a bushing spring",
    );
    rejects(
        &edited(
            r#""eccentricity": 0.03,"#,
            r#""eccentricity": 0.03, "spin": "cw","#,
        ),
        "loads[0] (\"motors\"): field \"spin\" belongs to an unbalance load",
    );
    rejects(
        &edited(r#""alpha": 0.1"#, r#""alfa": 0.1"#),
        "rayleigh: unknown field \"alfa\"",
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn wrong_types() {
    rejects(
        &edited(r#""mass": 10.0"#, r#""mass": "abc""#),
        "bodies[0] (\"block\"): mass must be a number, got the string \"abc\"",
    );
    rejects(
        &edited(r#""position": [0.0, 0.0]"#, r#""position": [0.0]"#),
        "bodies[0] (\"block\"): position must be a point [x, y] in metres, got [0.0]",
    );
    rejects(
        &edited(
            r#""shape": {"rect": [0.30, 0.20]}"#,
            r#""shape": {"triangle": 1}"#,
        ),
        "shape must be {\"rect\": [width, height]} or {\"circle\": radius}",
    );
    rejects(
        &edited(r#""kind": "bushing""#, r#""kind": "rubber""#),
        "springs[0] (\"left\"): kind must be one of \"bushing\", \"coil\", got \"rubber\"",
    );
    rejects(
        &edited(r#""bodies": ["#, r#""bodies": [7, "#),
        "bodies[0]: each entry must be an object, got the number 7",
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn missing_fields() {
    rejects(
        &edited(r#""mass": 10.0, "#, ""),
        "bodies[0] (\"block\"): missing field \"mass\" (kg)",
    );
    rejects(
        &edited(r#", "k": 710"#, ""),
        "springs[2] (\"damper-spring\"): missing field \"k\"",
    );
    rejects(
        &edited(r#""at": [-0.15, -0.10], "#, ""),
        "springs[0] (\"left\"): missing field \"at\"",
    );
    rejects(
        r#"{"format": "damperlab-model", "version": 1}"#,
        "missing field \"bodies\"",
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn duplicate_ids() {
    rejects(
        &edited(r#""id": "damper", "mass""#, r#""id": "block", "mass""#),
        "bodies[1] (\"block\"): duplicate id \"block\": another body already has it",
    );
    rejects(
        &edited(r#""id": "right""#, r#""id": "left""#),
        "springs[1] (\"left\"): duplicate id \"left\"",
    );
    rejects(
        &edited(r#""id": "damper", "mass""#, r#""id": "ground", "mass""#),
        "id \"ground\" is reserved",
    );
    rejects(
        &edited(r#""id": "damper", "mass""#, r#""id": "", "mass""#),
        "id must not be empty",
    );
    rejects(
        &edited(r#""id": "damper", "mass""#, r#""id": "a@b", "mass""#),
        "must not contain '@'",
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn dangling_references() {
    rejects(
        &edited(r#""to": "damper""#, r#""to": "tmd2""#),
        "springs[2] (\"damper-spring\"): body \"tmd2\" does not exist",
    );
    rejects(
        &edited(
            r#""body": "block", "at": [0.05"#,
            r#""body": "nobody", "at": [0.05"#,
        ),
        "loads[0] (\"motors\"): body \"nobody\" does not exist",
    );
    rejects(
        &edited(r#""body": "damper", "axis""#, r#""body": "dumper", "axis""#),
        "analysis.outputs[1]: body \"dumper\" does not exist",
    );
    rejects(
        &edited(
            r#""body": "block", "at": [0.05"#,
            r#""body": "ground", "at": [0.05"#,
        ),
        "loads[0] (\"motors\"): body must be a body, not ground",
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn spring_to_itself() {
    rejects(
        &edited(
            r#""from": "block", "to": "damper""#,
            r#""from": "damper", "to": "damper""#,
        ),
        "springs[2] (\"damper-spring\"): a spring from body \"damper\" to itself does nothing",
    );
    rejects(
        &edited(
            r#""from": "ground", "to": "block""#,
            r#""from": "ground", "to": "ground""#,
        ),
        "a spring from ground to ground does nothing",
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn bad_values() {
    rejects(
        &edited(r#""mass": 10.0"#, r#""mass": -1"#),
        "bodies[0] (\"block\"): mass must be > 0, got -1",
    );
    rejects(
        &edited(r#""mass": 10.0"#, r#""mass": 0"#),
        "bodies[0] (\"block\"): mass must be > 0, got 0",
    );
    rejects(
        &edited(r#""inertia": 0.10833333333333334"#, r#""inertia": 0"#),
        "bodies[0] (\"block\"): inertia must be > 0, got 0",
    );
    rejects(
        &edited(r#""kx": 2500"#, r#""kx": -5"#),
        "springs[0] (\"left\"): kx must be ≥ 0, got -5",
    );
    rejects(
        &edited(r#""mass": 10.0"#, r#""mass": 1e300"#),
        "mass must be a finite number of at most 1e12 kg",
    );
    rejects(
        &edited(r#""mass": 10.0"#, r#""mass": 1e400"#),
        "bodies[0] (\"block\"): mass is out of range: 1e+400 is beyond the largest number",
    );
    rejects(
        &edited(r#""position": [0.0, 0.0]"#, r#""position": [1e9, 0.0]"#),
        "position must be a point with coordinates within",
    );
    rejects(
        &edited(r#""alpha": 0.1"#, r#""alpha": -0.1"#),
        "rayleigh: alpha must be ≥ 0, got -0.1",
    );
    rejects(
        &edited(r#""eccentricity": 0.03"#, r#""eccentricity": 0"#),
        "loads[0] (\"motors\"): eccentricity must be > 0, got 0",
    );
    rejects(
        &edited(r#""f_max_hz": 10.0"#, r#""f_max_hz": 0.05"#),
        "analysis: f_max_hz (0.05 Hz) must be above f_min_hz (0.1 Hz)",
    );
    rejects(
        &edited(r#""points": 1000"#, r#""points": 1"#),
        "analysis: points must be a whole number from 2 to 20000, got 1",
    );
    rejects(
        &edited(r#""points": 1000"#, r#""points": 2.5"#),
        "points must be a whole number",
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn coincident_coil_ends() {
    rejects(
        &edited(r#""to_at": [0.0, 0.135]"#, r#""to_at": [0.0, 0.10]"#),
        "springs[2] (\"damper-spring\"): from_at and to_at are the same point [0, 0.1]",
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn an_empty_model_is_valid_and_has_nothing_to_analyse() {
    // The editor starts from nothing but ground: such a file reads, checks and analyses.
    let model = common::model(r#"{"format": "damperlab-model", "version": 1, "bodies": []}"#);
    assert!(model.bodies.is_empty());
    let analysis = damperlab::solver::Analysis::new(&model).unwrap();
    assert_eq!(analysis.assembly.len(), 0);
    assert!(analysis.modes.is_empty());
    // The list itself is still required.
    rejects(
        r#"{"format": "damperlab-model", "version": 1}"#,
        "missing field \"bodies\"",
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn guides() {
    rejects(
        &edited(r#""guide": ["y"]"#, r#""guide": ["z"]"#),
        "bodies[1] (\"damper\"): guide: unknown axis \"z\"; the axes are \"x\", \"y\" and \"rz\"",
    );
    rejects(
        &edited(r#""guide": ["y"]"#, r#""guide": []"#),
        "guide must allow at least one motion",
    );
    rejects(
        &edited(r#""guide": ["y"]"#, r#""guide": ["y", "y"]"#),
        "guide lists \"y\" twice",
    );
    rejects(
        &edited(
            r#""shape": {"rect": [0.30, 0.20]}}"#,
            r#""shape": {"rect": [0.30, 0.20]}, "guide_angle_deg": 10}"#,
        ),
        "guide_angle_deg needs a guide",
    );
    // A body that can rotate needs an inertia, given or derived.
    rejects(
        &edited(
            r#", "shape": {"rect": [0.06, 0.05]}, "guide": ["y"]"#,
            r#", "guide": ["y", "rz"]"#,
        ),
        "bodies[1] (\"damper\"): inertia is missing",
    );
}

#[wasm_bindgen_test(unsupported = test)]
fn size_limits() {
    let bodies: Vec<String> = (0..501)
        .map(|i| format!(r#"{{"id": "b{i}", "mass": 1, "inertia": 1, "position": [0, 0]}}"#))
        .collect();
    let text = format!(
        r#"{{"format": "damperlab-model", "version": 1, "bodies": [{}]}}"#,
        bodies.join(",")
    );
    rejects(&text, "the model has 501 bodies; at most 500 are accepted");
    let huge = format!(
        r#"{{"format": "damperlab-model", "version": 1, "description": "{}"}}"#,
        "x".repeat(5 << 20)
    );
    rejects(&huge, "the largest accepted is");
    let deep = "[".repeat(100_000);
    rejects(&deep, "recursion limit exceeded");
}

#[wasm_bindgen_test(unsupported = test)]
fn periodic_loads() {
    let base = r#"{"format": "damperlab-model", "version": 1,
        "bodies": [{"id": "m", "mass": 1, "position": [0, 0], "guide": ["y"]}],
        "loads": [{"id": "p", "kind": "periodic", "body": "m", "base_hz": 2, "harmonics": HARMONICS}]}"#;
    let with = |h: &str| base.replace("HARMONICS", h);
    rejects(
        &with("[]"),
        "loads[0] (\"p\"): harmonics must list at least one term",
    );
    rejects(
        &with(r#"[{"order": 1, "fy": 1}, {"order": 1, "fy": 2}]"#),
        "order 1 is listed twice: in terms 1 and 2 of the harmonics",
    );
    rejects(
        &with(r#"[{"order": -1, "fy": 1}]"#),
        "harmonics[0].order must be a whole number",
    );
    rejects(
        &with(r#"[{"order": 0, "fy": 1, "phase_deg": 10}]"#),
        "the static part (order 0) has no phase",
    );
    rejects(
        &with(r#"[{"order": 1, "fz": 1}]"#),
        "harmonics[0]: unknown field \"fz\"",
    );
    rejects(
        &with(r#"[{"order": 1, "fy": "big"}]"#),
        "harmonics[0].fy must be a number",
    );
}

/// Every issue is reported at once, not only the first.
#[wasm_bindgen_test(unsupported = test)]
fn all_issues_at_once() {
    let text =
        edited(r#""mass": 10.0"#, r#""mass": -1"#).replacen(r#""kx": 2500"#, r#""kx": -5"#, 1);
    let e = Model::from_json(&text).unwrap_err();
    assert_eq!(e.issues.len(), 2, "{e}");
    assert_eq!(e.first().location.field.as_deref(), Some("mass"));
}

/// Arbitrary mutilations of a valid file never panic: every byte dropped in turn.
#[wasm_bindgen_test(unsupported = test)]
fn truncations_and_deletions_never_panic() {
    let text = damperlab::catalog::get("den-hartog-absorber").unwrap().json;
    for cut in (0..text.len()).step_by(3) {
        if text.is_char_boundary(cut) {
            let _ = ModelFile::from_json(&text[..cut]);
            let mut s = text.to_owned();
            if s.is_char_boundary(cut + 1) {
                s.remove(cut);
                let _ = Model::from_json(&s);
            }
        }
    }
}

/// A list over its limit is refused whole, before its entries are read; the problems of a
/// list within it are listed up to 100 and counted beyond. (A 1.4 KB share link inflates to a
/// million empty bodies: that used to be a million messages, 263 MB, before any limit.)
#[wasm_bindgen_test(unsupported = test)]
fn a_flood_of_bad_entries_gives_a_screenful_of_problems() {
    let many = |key: &str, n: usize| {
        format!(
            r#"{{"format": "damperlab-model", "version": 1, "bodies": [], "{key}": [{}]}}"#,
            vec!["{}"; n].join(",")
        )
    };
    let e = error(&many("springs", 200_000).replace(r#""bodies": [], "#, ""));
    let lines: Vec<&str> = e.lines().collect();
    assert!(lines.len() <= 3, "{e}");
    assert!(
        e.contains("the model has 200000 springs; at most 5000 are accepted"),
        "{e}"
    );
    assert!(!e.contains("springs[0]"), "entries were read:\n{e}");
    let bodies = format!(
        r#"{{"format": "damperlab-model", "version": 1, "bodies": [{}]}}"#,
        vec!["{}"; 600].join(",")
    );
    rejects(
        &bodies,
        "the model has 600 bodies; at most 500 are accepted",
    );
    // 400 empty bodies, each missing its id, mass and position: 100 listed, the rest counted.
    let e = error(&many("loads", 0).replace(
        r#""bodies": []"#,
        &format!(r#""bodies": [{}]"#, vec!["{}"; 400].join(",")),
    ));
    let lines: Vec<&str> = e.lines().collect();
    assert_eq!(lines.len(), 101, "{e}");
    assert!(lines[0].starts_with("bodies[0]"), "{e}");
    let last = lines[100];
    assert!(
        last.starts_with("and ") && last.ends_with("more problems (the first 100 are listed)"),
        "{last}"
    );
    let more: usize = last["and ".len()..]
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(more >= 300, "{last}");
}

/// An id is shown as a reader can see it: a line break in it cannot forge a line of the
/// message, an escape sequence cannot reach the terminal, a 100 000-character id is cut; and
/// characters that show nothing or turn the text (a zero-width space, a right-to-left
/// override) are refused, so that two ids that look alike are alike.
#[wasm_bindgen_test(unsupported = test)]
fn ids_are_shown_as_seen_and_invisible_characters_refused() {
    let e = error(&edited(
        r#""id": "block""#,
        r#""id": "x\n\u001b[31mbodies[0] (\"mass\")""#,
    ));
    assert!(
        e.starts_with("bodies[0] (\"x\u{fffd}\u{fffd}[31mbodies[0] (\"mass\")\"): id"),
        "{e}"
    );
    assert!(
        !e.lines().any(|l| l.starts_with("bodies[0] (\"mass\")")),
        "a forged line:\n{e}"
    );
    assert!(!e.contains('\u{1b}'), "{e}");
    let long = "b".repeat(100_000);
    let e = error(&edited(r#""id": "block""#, &format!(r#""id": "{long}""#)));
    assert!(e.len() < 1000, "{} characters", e.len());
    assert!(e.contains(&format!("(\"{}…\")", "b".repeat(40))), "{e}");
    for (id, shown) in [
        ("\u{200b}", "U+200B"),
        ("\u{202e}tlob", "U+202E"),
        ("blo\u{ad}ck", "U+00AD"),
    ] {
        rejects(
            &edited(r#""id": "block""#, &format!(r#""id": "{id}""#)),
            &format!("must not contain {shown}"),
        );
    }
}

/// Messages give a number as a reader can take it in: 1e308 in scientific notation rather
/// than 309 digits, a number written with 100 000 digits cut, a count beyond any whole number
/// refused for its range (not "must be a whole number"), an angle out of range said to be so.
#[wasm_bindgen_test(unsupported = test)]
fn numbers_in_messages_are_short_and_say_what_is_wrong() {
    rejects(
        &edited(r#""mass": 10.0,"#, r#""mass": 1e308,"#),
        "mass must be a finite number of at most 1e12 kg, got 1e308",
    );
    rejects(
        &edited(r#""mass": 10.0,"#, r#""mass": -1e-30,"#),
        "mass must be > 0, got -1e-30",
    );
    let digits = format!("1{}", "0".repeat(100_000));
    let e = error(&edited(
        r#""mass": 10.0,"#,
        &format!(r#""mass": {digits},"#),
    ));
    assert!(
        e.len() < 300,
        "{} characters:\n{}",
        e.len(),
        &e[..300.min(e.len())]
    );
    let e = error(&edited(
        r#""mass": 10.0,"#,
        &format!(r#""mass": "{digits}","#),
    ));
    assert!(e.len() < 300, "{} characters", e.len());
    rejects(
        &edited(
            r#""angle_deg": 0, "kx": 2500"#,
            r#""angle_deg": 2e6, "kx": 2500"#,
        ),
        "angle_deg must be an angle within ±1e6 degrees, got 2000000",
    );
    let with_points = |p: &str| edited(r#""points": 1000"#, &format!(r#""points": {p}"#));
    rejects(
        &with_points("1e30"),
        "analysis: points must be a whole number from 2 to 20000",
    );
    assert!(!error(&with_points("1e30")).contains("18446744073709551615"));
    rejects(
        &with_points("2.5"),
        "points must be a whole number ≥ 0, got the number 2.5",
    );
    // A whole number written as a float is that number.
    let (file, model) = Model::from_json(&with_points("1000.0")).unwrap();
    assert_eq!(file.analysis.unwrap().points, Some(1000));
    assert_eq!(model.sweep.points, 1000);
}

/// A refused end of the sweep is not compared with the other as its default.
#[wasm_bindgen_test(unsupported = test)]
fn a_refused_sweep_end_is_not_compared_as_its_default() {
    let e = error(
        &edited(r#""f_min_hz": 0.1"#, r#""f_min_hz": -1"#)
            .replace(r#""f_max_hz": 10.0"#, r#""f_max_hz": 0.05"#),
    );
    assert!(e.contains("f_min_hz must be ≥ 0, got -1"), "{e}");
    assert!(!e.contains("must be above"), "{e}");
    let e = error(&edited(r#""f_max_hz": 10.0"#, r#""f_max_hz": 1e13"#));
    assert!(!e.contains("must be above"), "{e}");
}

/// A key written twice in one object is refused at its second place (serde_json keeps the last
/// value without a word: `"mass": -5, "mass": 10` opened as 10 kg), however it is spelled;
/// the same key in different objects is no repeat; an object of 100 000 keys is judged too
/// (its keys sorted, not compared pairwise).
#[wasm_bindgen_test(unsupported = test)]
fn a_key_given_twice_is_refused() {
    rejects(
        &edited(r#""mass": 10.0,"#, r#""mass": -5, "mass": 10.0,"#),
        "line 7, column 33: \"mass\" is given twice in one object",
    );
    rejects(
        &edited(r#""mass": 10.0,"#, r#""mass": 10.0, "m\u0061ss": 10.0,"#),
        "\"mass\" is given twice in one object",
    );
    let top =
        r#"{"format": "damperlab-model", "version": 1, "bodies": [], "name": "a", "name": "b"}"#;
    rejects(top, "line 1, column 72: \"name\" is given twice");
    // Every body has its own "id": no repeat. Nor is a string value that reads like a key.
    let text = damperlab::catalog::get("paper-block-damper").unwrap().json;
    assert!(Model::from_json(text).is_ok());
    assert!(
        Model::from_json(&edited(
            r#""name": "#,
            r#""name": "mass", "description2x": 0, "x": "#
        ))
        .is_err_and(|e| !e.to_string().contains("twice"))
    );
    let many: Vec<String> = (0..100_000).map(|k| format!(r#""k{k}": 0"#)).collect();
    let wide = format!(
        r#"{{"format": "damperlab-model", "version": 1, "bodies": [], "analysis": {{{}, "k7": 1}}}}"#,
        many.join(",")
    );
    let e = error(&wide);
    assert!(
        e.contains("\"k7\" is given twice"),
        "{}",
        &e[..200.min(e.len())]
    );
}

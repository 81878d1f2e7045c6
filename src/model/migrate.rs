//! Format versions: the one place where a model written by an older DamperLab is brought
//! forward to the version this code reads, and where a model from a newer one is recognised.
//!
//! A model file — and a share link, which carries the same JSON — says its `version`. Before
//! [`super::ModelFile::from_value`] reads a model, [`migrate`] runs the steps
//! `version k → k + 1` of [`STEPS`] on the JSON value, one after the other, from the file's
//! version up to [`VERSION`]. Each step edits the raw JSON (renames a field, fills in what an
//! old version left implicit) so that the reader only ever sees the current format. Version 1
//! is the only version today, so there are no steps yet; `docs/model-format.md` says how to
//! add one.

use std::borrow::Cow;

use serde_json::{Map, Value};

use super::error::{Location, ModelError};
use super::file::compact;

/// The format version this code reads and writes.
pub const VERSION: u64 = 1;

/// One step: edits a model of version `k` (the step's position in [`STEPS`] plus one) into
/// version `k + 1`. It may refuse with a message for the student (for example when the old
/// file used something the new format cannot say); the runner sets `version` afterwards.
pub type Step = fn(&mut Map<String, Value>) -> Result<(), String>;

/// `STEPS[i]` takes version `i + 1` to version `i + 2`.
pub const STEPS: &[Step] = &[];

// Every version below the current one has its step.
const _: () = assert!(STEPS.len() as u64 + 1 == VERSION);

/// The model in the current format version: `value` itself when it already is (no copy),
/// else a migrated copy. A missing, malformed or newer version is an error that says so.
pub fn migrate(value: &Map<String, Value>) -> Result<Cow<'_, Map<String, Value>>, ModelError> {
    run(value, STEPS)
}

/// [`migrate`] with a given list of steps (the current version is `steps.len() + 1`).
pub(crate) fn run<'v>(
    value: &'v Map<String, Value>,
    steps: &[Step],
) -> Result<Cow<'v, Map<String, Value>>, ModelError> {
    let current = steps.len() as u64 + 1;
    let at_version = || Location::default().with_field("version");
    let version = match value.get("version") {
        Some(v) => match v.as_u64() {
            Some(n) if n >= 1 => n,
            _ => {
                return Err(ModelError::single(
                    at_version(),
                    format!(
                        "unknown version {}; a model's version is a whole number, and this DamperLab reads versions 1 to {current}",
                        compact(v)
                    ),
                ));
            }
        },
        None => {
            return Err(ModelError::single(
                at_version(),
                format!("missing field \"version\" (this DamperLab reads versions 1 to {current})"),
            ));
        }
    };
    if version > current {
        return Err(ModelError::single(
            at_version(),
            newer_message(version, current),
        ));
    }
    if version == current {
        return Ok(Cow::Borrowed(value));
    }
    let mut map = value.clone();
    for (i, step) in steps.iter().enumerate().skip(version as usize - 1) {
        let from = i as u64 + 1;
        step(&mut map).map_err(|message| {
            ModelError::single(
                Location::default(),
                format!(
                    "this model of version {from} cannot be brought to version {}: {message}",
                    from + 1
                ),
            )
        })?;
        map.insert("version".to_owned(), Value::from(from + 1));
    }
    Ok(Cow::Owned(map))
}

/// What a student is told about a model from a newer DamperLab.
pub fn newer_message(version: u64, current: u64) -> String {
    format!(
        "this model was made with a newer DamperLab (format version {version}; this one reads versions up to {current}): open it with the newer DamperLab, or reload the page to get it"
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn object(value: Value) -> Map<String, Value> {
        match value {
            Value::Object(m) => m,
            _ => unreachable!(),
        }
    }

    /// A made-up history: version 2 renamed `springs` to `links`, version 3 added a required
    /// `units` field that version 2 implied.
    fn rename(map: &mut Map<String, Value>) -> Result<(), String> {
        if let Some(s) = map.remove("springs") {
            map.insert("links".to_owned(), s);
        }
        Ok(())
    }
    fn units(map: &mut Map<String, Value>) -> Result<(), String> {
        if map.contains_key("units") {
            return Err("it already has a \"units\" field".to_owned());
        }
        map.insert("units".to_owned(), Value::from("SI"));
        Ok(())
    }
    const HISTORY: &[Step] = &[rename, units];

    #[test]
    fn the_current_version_is_not_copied() {
        let map = object(json!({"version": 1, "springs": []}));
        assert!(matches!(migrate(&map), Ok(Cow::Borrowed(_))));
        let map = object(json!({"version": 3}));
        assert!(matches!(run(&map, HISTORY), Ok(Cow::Borrowed(_))));
    }

    #[test]
    fn steps_run_in_order_from_the_files_version() {
        let v1 = object(json!({"version": 1, "springs": [1]}));
        let out = run(&v1, HISTORY).unwrap();
        assert_eq!(
            Value::Object(out.into_owned()),
            json!({"version": 3, "links": [1], "units": "SI"})
        );
        // A version-2 file skips the first step: its `springs` (if any) is left alone.
        let v2 = object(json!({"version": 2, "springs": [1]}));
        let out = run(&v2, HISTORY).unwrap();
        assert_eq!(
            Value::Object(out.into_owned()),
            json!({"version": 3, "springs": [1], "units": "SI"})
        );
    }

    #[test]
    fn a_refusing_step_names_the_versions() {
        let v2 = object(json!({"version": 2, "units": "imperial"}));
        let e = run(&v2, HISTORY).unwrap_err().to_string();
        assert_eq!(
            e,
            "this model of version 2 cannot be brought to version 3: it already has a \"units\" field"
        );
    }

    #[test]
    fn newer_missing_and_malformed_versions() {
        let e = migrate(&object(json!({"version": 2}))).unwrap_err();
        assert_eq!(e.first().location.field.as_deref(), Some("version"));
        assert!(
            e.to_string().starts_with(
                "this model was made with a newer DamperLab (format version 2; this one reads versions up to 1)"
            ),
            "{e}"
        );
        let e = run(&object(json!({"version": 4})), HISTORY).unwrap_err();
        assert!(
            e.to_string()
                .contains("version 4; this one reads versions up to 3"),
            "{e}"
        );
        for (v, text) in [
            (json!(0), "unknown version 0"),
            (json!(-1), "unknown version -1"),
            (json!(1.5), "unknown version 1.5"),
            (json!("1"), "unknown version \"1\""),
        ] {
            let e = migrate(&object(json!({ "version": v })))
                .unwrap_err()
                .to_string();
            assert!(e.starts_with(text), "{e}");
        }
        let e = migrate(&Map::new()).unwrap_err().to_string();
        assert!(e.starts_with("missing field \"version\""), "{e}");
    }
}

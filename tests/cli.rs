//! The `damperlab` command line, run as a process (native only).
#![cfg(not(target_arch = "wasm32"))]

use std::process::Command;

use serde_json::Value;

fn damperlab(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_damperlab"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run damperlab");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

fn json(args: &[&str]) -> Value {
    let (code, out, err) = damperlab(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{args:?}: {e}\n{out}"))
}

#[test]
fn modes_json_has_the_documented_keys() {
    let v = json(&["modes", "models/paper-block-damper.json", "--json"]);
    assert_eq!(
        v["dofs"],
        serde_json::json!(["block.x", "block.y", "block.rz", "damper.y"])
    );
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 4);
    for (i, m) in modes.iter().enumerate() {
        assert_eq!(m["index"], i + 1);
        assert!(m["frequency_hz"].as_f64().unwrap() > 0.0);
        assert_eq!(m["rigid_body"], false);
        assert!(m["damping_ratio"].as_f64().is_some());
        assert_eq!(m["shape"].as_array().unwrap().len(), 4);
        assert!((m["modal_mass"].as_f64().unwrap() - 1.0).abs() < 1e-12);
        let w = m["omega_rad_s"].as_f64().unwrap();
        assert!((m["modal_stiffness"].as_f64().unwrap() - w * w).abs() < 1e-9 * w * w);
    }
    // The block's vertical mode split in two around 6.00 Hz by the damper.
    let f: Vec<f64> = modes
        .iter()
        .map(|m| m["frequency_hz"].as_f64().unwrap())
        .collect();
    assert!(f[1] < 5.9974 && f[2] > 5.9974);
}

#[test]
fn modes_table() {
    let (code, out, _) = damperlab(&["modes", "models/car-bounce-pitch.json"]);
    assert_eq!(code, 0);
    assert!(out.contains("5.85929") && out.contains("9.43409"), "{out}");
}

#[test]
fn frf_json_every_dof_and_outputs() {
    let v = json(&["frf", "models/sdof.json", "--at", "1,3.1831,5", "--json"]);
    assert_eq!(v["quantity"], "disp");
    assert_eq!(v["frequencies_hz"], serde_json::json!([1.0, 3.1831, 5.0]));
    let x = v["responses"]["mass.y"].as_array().unwrap();
    assert_eq!(x.len(), 3);
    // X = F/(k − mω² + iωc) at 1 Hz.
    let w = std::f64::consts::TAU;
    let d = (4000.0 - 10.0 * w * w, w * 8.0);
    let norm = d.0 * d.0 + d.1 * d.1;
    assert!((x[0][0].as_f64().unwrap() - 10.0 * d.0 / norm).abs() < 1e-15);
    assert!((x[0][1].as_f64().unwrap() + 10.0 * d.1 / norm).abs() < 1e-15);

    let v = json(&[
        "frf",
        "models/paper-block-damper.json",
        "--from",
        "1",
        "--to",
        "9",
        "--points",
        "50",
        "--output",
        "block@0,0.1:y",
        "--output",
        "damper:y",
        "--quantity",
        "acc",
        "--json",
    ]);
    assert_eq!(v["quantity"], "acc");
    let responses = v["responses"].as_object().unwrap();
    assert_eq!(responses.len(), 2);
    let n = v["frequencies_hz"].as_array().unwrap().len();
    assert!(n >= 50);
    assert_eq!(responses["block@0,0.1:y"].as_array().unwrap().len(), n);
    assert_eq!(v["units"]["damper:y"], "m/s²");
}

#[test]
fn frf_undamped_resonance_is_null() {
    let modes = json(&["modes", "models/two-dof-absorber.json", "--json"]);
    let f1 = modes["modes"][0]["frequency_hz"].as_f64().unwrap();
    let v = json(&[
        "frf",
        "models/two-dof-absorber.json",
        "--at",
        &format!("{f1:?},1.0"),
        "--json",
    ]);
    assert_eq!(v["responses"]["main.y"][0], Value::Null);
    assert!(v["responses"]["main.y"][1].is_array());
    let (code, out, _) = damperlab(&[
        "frf",
        "models/two-dof-absorber.json",
        "--at",
        &format!("{f1:?}"),
    ]);
    assert_eq!(code, 0);
    assert!(out.contains("resonance"));
}

#[test]
fn check_periodic_matrices() {
    let (code, out, _) = damperlab(&["check", "models/paper-block.json"]);
    assert_eq!(code, 0);
    assert!(
        out.contains("0.108333") && out.contains("from rect"),
        "{out}"
    );
    let v = json(&[
        "periodic",
        "models/engine-mount.json",
        "--json",
        "--samples",
        "16",
    ]);
    assert_eq!(v["near_resonance"][0]["order"], 2);
    assert_eq!(v["samples"]["engine.y"].as_array().unwrap().len(), 16);
    let v = json(&["matrices", "models/car-bounce-pitch.json", "--json"]);
    assert_eq!(v["K"][0][0], 40000.0);
    assert_eq!(v["M"][1][1], 810.0);
    assert_eq!(v["A"]["matrix"].as_array().unwrap().len(), 6);
}

#[test]
fn design_damper_writes_a_valid_model() {
    let dir = std::env::temp_dir().join(format!("damperlab-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out_file = dir.join("damped.json");
    let v = json(&[
        "design-damper",
        "models/paper-block.json",
        "--body",
        "block",
        "--at",
        "0,0.1",
        "--direction-deg",
        "90",
        "--mode",
        "2",
        "--write",
        out_file.to_str().unwrap(),
        "--json",
    ]);
    assert!((v["mass_kg"].as_f64().unwrap() - 0.5).abs() < 1e-12);
    assert!((v["stiffness_n_per_m"].as_f64().unwrap() - 710.0).abs() < 1e-7);
    let damped = json(&["modes", out_file.to_str().unwrap(), "--json"]);
    assert_eq!(damped["modes"].as_array().unwrap().len(), 4);
    assert_eq!(damped["rigid_body_modes"], 0);
    let v = json(&[
        "design-damper",
        "models/sdof.json",
        "--body",
        "mass",
        "--at",
        "0,0",
        "--direction-deg",
        "90",
        "--target-hz",
        "3",
        "--tuning",
        "den-hartog",
        "--json",
    ]);
    assert_eq!(v["tuning"], "den-hartog");
    assert!(v["zeta"].as_f64().unwrap() > 0.12);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn exit_codes_and_messages() {
    let dir = std::env::temp_dir().join(format!("damperlab-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.json");
    std::fs::write(&bad, r#"{"format": "damperlab-model", "version": 1, "bodies": [{"id": "b", "mass": -1, "inertia": 1, "position": [0, 0]}]}"#).unwrap();
    let (code, out, err) = damperlab(&["check", bad.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(out.is_empty());
    assert!(
        err.contains("bodies[0] (\"b\"): mass must be > 0, got -1"),
        "{err}"
    );

    let (code, _, err) = damperlab(&["modes", "no/such/file.json"]);
    assert_eq!(code, 2);
    assert!(err.contains("cannot read"));
    let (code, _, _) = damperlab(&["frobnicate"]);
    assert_eq!(code, 2);
    let (code, _, err) = damperlab(&["frf", "models/sdof.json", "--quantity", "jerk"]);
    assert_eq!(code, 2);
    assert!(err.contains("expected disp, vel or acc"));
    let (code, _, err) = damperlab(&["frf", "models/sdof.json", "--output", "mass@x:y"]);
    assert_eq!(code, 2, "{err}");

    // A static response of a free model cannot be done: exit 3.
    let free = dir.join("free.json");
    std::fs::write(&free, r#"{"format": "damperlab-model", "version": 1, "bodies": [{"id": "b", "mass": 1, "inertia": 1, "position": [0, 0]}],
        "loads": [{"id": "p", "kind": "periodic", "body": "b", "base_hz": 1, "harmonics": [{"order": 0, "fy": 1}]}]}"#).unwrap();
    let (code, _, err) = damperlab(&["periodic", free.to_str().unwrap()]);
    assert_eq!(code, 3);
    assert!(err.contains("not held: 3 rigid-body modes"), "{err}");
    let (code, _, err) = damperlab(&[
        "design-damper",
        "models/paper-block.json",
        "--body",
        "block",
        "--at",
        "0,0",
        "--direction-deg",
        "0",
        "--mode",
        "2",
    ]);
    assert_eq!(code, 3);
    assert!(err.contains("does not move"), "{err}");
    std::fs::remove_dir_all(&dir).ok();

    let (code, out, _) = damperlab(&["--help"]);
    assert_eq!(code, 0);
    assert!(out.contains("design-damper"));
}

#[test]
fn example_chain_is_a_valid_model() {
    let (code, out, _) = damperlab(&["example-chain", "30", "--dashpots"]);
    assert_eq!(code, 0);
    let (_, model) = damperlab::model::Model::from_json(&out).unwrap();
    assert_eq!(model.bodies.len(), 30);
    assert_eq!(model.dashpots.len(), 10);
    assert_eq!(damperlab(&["example-chain", "0"]).0, 2);
}

fn temp_dir(tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("damperlab-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Frequencies beyond the model format's 1e6 Hz are refused with a message naming the limit,
/// and nothing is printed (`--at 1e200 --quantity acc` printed NaN, and `null` in JSON, which
/// means an undamped resonance).
#[test]
fn frf_out_of_range() {
    for args in [
        &["frf", "models/sdof.json", "--to", "2e6"][..],
        &[
            "frf",
            "models/sdof.json",
            "--from",
            "1",
            "--to",
            "1e300",
            "--json",
        ],
        &[
            "frf",
            "models/sdof.json",
            "--at",
            "1e200",
            "--quantity",
            "acc",
        ],
        &[
            "frf",
            "models/sdof.json",
            "--at",
            "1,1e200",
            "--quantity",
            "acc",
            "--json",
        ],
        &["frf", "models/sdof.json", "--at", "1000001"],
    ] {
        let (code, out, err) = damperlab(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(out.is_empty(), "{args:?}: {out}");
        assert!(err.contains("1e6 Hz"), "{args:?}: {err}");
    }
    // At the limit itself everything is finite.
    let v = json(&[
        "frf",
        "models/sdof.json",
        "--at",
        "1e6",
        "--quantity",
        "acc",
        "--json",
    ]);
    let x = &v["responses"]["mass.y"][0];
    assert!(
        x[0].as_f64().unwrap().is_finite() && x[1].as_f64().is_some(),
        "{x}"
    );
}

/// A mounting point beyond the model format's ±1e6 m is refused with the limit (it gave a 0 kg
/// damper), and a design the format cannot hold is refused before anything is written.
#[test]
fn design_damper_out_of_range() {
    for at in ["1e300,0", "0,-1000001", "inf,0"] {
        let (code, out, err) = damperlab(&[
            "design-damper",
            "models/paper-block.json",
            "--body",
            "block",
            "--at",
            at,
            "--direction-deg",
            "90",
            "--mode",
            "2",
        ]);
        assert_eq!(code, 2, "--at {at}: {err}");
        assert!(out.is_empty());
        assert!(
            err.contains("±1e6 m") || err.contains("expected X,Y"),
            "--at {at}: {err}"
        );
    }
    // In range, but so far out on the rocking block that the damper would weigh less than a
    // model accepts: refused before anything is written (it was written and then called a bug).
    let dir = temp_dir("far");
    let out_file = dir.join("far.json");
    let (code, _, err) = damperlab(&[
        "design-damper",
        "models/paper-block.json",
        "--body",
        "block",
        "--at",
        "1e5,0",
        "--direction-deg",
        "90",
        "--mode",
        "1",
        "--write",
        out_file.to_str().unwrap(),
    ]);
    assert_eq!(code, 3, "{err}");
    assert!(err.contains("the damper would need a mass of"), "{err}");
    assert!(!err.contains("bug") && !out_file.exists());
    std::fs::remove_dir_all(&dir).ok();
}

/// A result beyond double precision is refused, never printed as NaN, infinity or `null`: a
/// 1e-9 kg free body under 1e12 N at 1e-150 Hz would move 1e315 m.
#[test]
fn overflow_is_refused_not_printed() {
    let dir = temp_dir("overflow");
    let file = dir.join("free.json");
    std::fs::write(
        &file,
        r#"{"format": "damperlab-model", "version": 1,
        "bodies": [{"id": "b", "mass": 1e-9, "position": [0, 0], "guide": ["x"]}],
        "loads": [{"id": "f", "kind": "force", "body": "b", "fx": 1e12}]}"#,
    )
    .unwrap();
    let path = file.to_str().unwrap();
    for json_flag in [false, true] {
        let mut args = vec!["frf", path, "--at", "1e-150,1"];
        if json_flag {
            args.push("--json");
        }
        let (code, out, err) = damperlab(&args);
        assert_eq!(code, 3, "{err}");
        assert!(out.is_empty(), "{out}");
        assert!(
            err.contains("b.x at 1.00000e-150 Hz exceeds the range of double precision"),
            "{err}"
        );
    }
    // 1e-100 Hz is large but representable (2.5e219 m), and printed as such.
    let v = json(&["frf", path, "--at", "1e-100", "--json"]);
    let x = v["responses"]["b.x"][0][0].as_f64().unwrap();
    assert!((x / -2.533029591058444e219 - 1.0).abs() < 1e-12, "{x}");
    std::fs::remove_dir_all(&dir).ok();
}

/// The response does not need the damped modes: with their eigenvalue solvers allowed no
/// iterations at all, `check` and `frf --at` give exactly their usual output, a refined `frf`
/// sweep still runs (with a warning that it is refined around the undamped frequencies), and
/// `modes`, which reports the damping, says what failed (exit 3).
#[test]
fn frf_and_check_do_not_need_the_damped_modes() {
    use damperlab::solver::statespace::{Budget, with_budget};
    let run = |args: &[&str]| -> (i32, String) {
        let mut out = Vec::new();
        let mut argv = vec!["damperlab"];
        argv.extend_from_slice(args);
        let code = damperlab::cli::run(
            argv.iter().map(|a| a.to_string()).collect::<Vec<_>>(),
            &mut out,
        );
        (code, String::from_utf8(out).unwrap())
    };
    let none = Budget {
        hqr_iterations: 0,
        schur_iterations_per_row: 0,
    };
    let file = format!(
        "{}/models/den-hartog-absorber.json",
        env!("CARGO_MANIFEST_DIR")
    );
    for args in [
        vec!["check", &file],
        vec!["check", &file, "--json"],
        vec!["frf", &file, "--at", "1,3.1,5", "--json"],
        vec!["frf", &file, "--at", "2.9", "--method", "direct"],
    ] {
        let usual = run(&args);
        assert_eq!(usual.0, 0, "{args:?}");
        assert_eq!(with_budget(none, || run(&args)), usual, "{args:?}");
    }
    let (code, out) = with_budget(none, || run(&["frf", &file, "--points", "50", "--json"]));
    assert_eq!(code, 0);
    let v: Value = serde_json::from_str(&out).unwrap();
    assert!(v["frequencies_hz"].as_array().unwrap().len() >= 50);
    let (code, out) = with_budget(none, || run(&["modes", &file]));
    assert_eq!(code, 3);
    assert!(out.is_empty());
}

/// The designer says when the target frequency is repeated, and sums the eigenspace: on an
/// isotropic rotor M_eff is the rotor's 10 kg along any direction.
#[test]
fn design_damper_reports_a_repeated_target() {
    let dir = temp_dir("rotor");
    let file = dir.join("rotor.json");
    std::fs::write(&file, r#"{"format": "damperlab-model", "version": 1,
        "bodies": [{"id": "rotor", "mass": 10, "position": [0, 0], "guide": ["x", "y"]}],
        "springs": [{"id": "bearing", "kind": "bushing", "from": "ground", "to": "rotor", "at": [0, 0], "kx": 4000, "ky": 4000}]}"#).unwrap();
    let path = file.to_str().unwrap();
    let args = [
        "design-damper",
        path,
        "--body",
        "rotor",
        "--at",
        "0,0",
        "--direction-deg",
        "45",
        "--mode",
        "1",
    ];
    let mut with_json = args.to_vec();
    with_json.push("--json");
    let v = json(&with_json);
    assert_eq!(v["repeated_modes"], serde_json::json!([1, 2]));
    assert!((v["modal_mass_kg"].as_f64().unwrap() - 10.0).abs() < 1e-9);
    assert!((v["participation"].as_f64().unwrap() - 10f64.sqrt().recip()).abs() < 1e-12);
    let (code, out, _) = damperlab(&args);
    assert_eq!(code, 0);
    assert!(
        out.lines()
            .any(|l| l.starts_with("repeated frequency: modes") && l.trim_end().ends_with("1, 2")),
        "{out}"
    );
    assert!(
        out.contains("note: the target frequency is (nearly) repeated: modes 1, 2"),
        "{out}"
    );
    // A single mode says nothing of the kind.
    let v = json(&[
        "design-damper",
        "models/paper-block.json",
        "--body",
        "block",
        "--at",
        "0,0.1",
        "--direction-deg",
        "90",
        "--mode",
        "2",
        "--json",
    ]);
    assert_eq!(v["repeated_modes"], serde_json::json!([2]));
    let (_, out, _) = damperlab(&[
        "design-damper",
        "models/paper-block.json",
        "--body",
        "block",
        "--at",
        "0,0.1",
        "--direction-deg",
        "90",
        "--mode",
        "2",
    ]);
    assert!(!out.contains("repeated"), "{out}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Resonance warnings of `periodic` come from the damped poles when dashpots act, and say so.
#[test]
fn periodic_warns_at_damped_poles() {
    let dir = temp_dir("locked");
    let file = dir.join("locked.json");
    std::fs::write(&file, r#"{"format": "damperlab-model", "version": 1,
        "bodies": [{"id": "main", "mass": 10, "position": [0, 0], "guide": ["y"]},
                   {"id": "abs", "mass": 0.5, "position": [0, 0.2], "guide": ["y"]}],
        "springs": [{"id": "k1", "kind": "coil", "from": "ground", "to": "main", "from_at": [0, -0.2], "to_at": [0, 0], "k": 4000},
                    {"id": "k2", "kind": "coil", "from": "main", "to": "abs", "from_at": [0, 0], "to_at": [0, 0.2], "k": 181.4}],
        "dampers": [{"id": "c", "kind": "coil", "from": "main", "to": "abs", "from_at": [0.01, 0], "to_at": [0.01, 0.2], "c": 300}],
        "loads": [{"id": "p", "kind": "periodic", "body": "main", "base_hz": 3.1, "harmonics": [{"order": 1, "fy": 1}]}]}"#).unwrap();
    let path = file.to_str().unwrap();
    let v = json(&["periodic", path, "--json"]);
    let n = &v["near_resonance"][0];
    assert_eq!(n["order"], 1);
    assert_eq!(n["damped_pole"], true);
    let f = n["mode_frequency_hz"].as_f64().unwrap();
    assert!(
        (f / ((4000.0f64 / 10.5).sqrt() / std::f64::consts::TAU) - 1.0).abs() < 1e-3,
        "{f}"
    );
    assert!(n["damping_ratio"].as_f64().unwrap() < 0.01);
    let (_, out, _) = damperlab(&["periodic", path]);
    assert!(out.contains("as damped by the dashpots"), "{out}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn matrices_formats() {
    let file = "models/two-dof-absorber.json";
    // --format json is --json.
    let (_, as_json, _) = damperlab(&["matrices", file, "--json"]);
    let (code, as_format, _) = damperlab(&["matrices", file, "--format", "json"]);
    assert_eq!((code, &as_format), (0, &as_json));
    let (code, out, _) = damperlab(&["matrices", file, "--format", "numpy"]);
    assert_eq!(code, 0);
    assert!(
        out.contains("import numpy as np\n") && out.contains("dofs = [\"main.y\", \"absorber.y\"]"),
        "{out}"
    );
    assert!(
        out.contains(
            "K = np.array([\n    [4200.0, -200.0],\n    [-200.0,  200.0],\n], dtype=float)"
        ),
        "{out}"
    );
    let (code, out, _) = damperlab(&["matrices", file, "--format", "matlab"]);
    assert_eq!(code, 0);
    assert!(
        out.contains("dofs = {'main.y', 'absorber.y'};")
            && out.contains("K = [\n  4200.0 -200.0\n  -200.0  200.0\n];"),
        "{out}"
    );
    let (code, out, _) = damperlab(&["matrices", file, "--format", "csv"]);
    assert_eq!(code, 0);
    assert!(
        out.starts_with("matrix,row,main.y,absorber.y\nM,main.y,10.0,0.0\n"),
        "{out}"
    );
    let (code, _, err) = damperlab(&["matrices", file, "--format", "excel"]);
    assert_eq!(code, 2);
    assert!(err.contains("invalid value 'excel'"), "{err}");
    let (code, _, err) = damperlab(&["matrices", file, "--format", "csv", "--json"]);
    assert_eq!(code, 2);
    assert!(err.contains("cannot be used with"), "{err}");
}

#[test]
fn link_of_a_builtin_and_of_an_edited_model() {
    let v = json(&[
        "link",
        "models/sdof.json",
        "--json",
        "--base",
        "https://example.org/dl/",
    ]);
    assert_eq!(v["link"], "https://example.org/dl/#example=sdof");
    assert_eq!(
        (v["kind"].as_str(), v["length"].as_u64()),
        (Some("example"), Some(36))
    );
    assert_eq!(v["qr"]["too_dense"], false);
    assert_eq!(v["qr"]["ecc"], "H");
    let dir = std::env::temp_dir().join(format!("damperlab-cli-link-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("sdof.svg");
    let v = json(&[
        "link",
        "models/sdof.json",
        "--json",
        "--full",
        "--qr",
        svg.to_str().unwrap(),
    ]);
    let link = v["link"].as_str().unwrap();
    assert!(link.starts_with("#m1."), "{link}");
    let opened = damperlab::share::decode(link).unwrap().model.unwrap();
    assert_eq!(opened.file, damperlab::catalog::load("sdof").unwrap().0);
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg "));
    let (code, out, _) = damperlab(&["link", "models/paper-block-damper.json"]);
    assert_eq!(code, 0);
    assert!(
        out.starts_with(
            "#example=paper-block-damper\nexample link, 27 characters\nQR code: version "
        ),
        "{out}"
    );
}

/// A model that nothing drives answers zeros with a note on stderr saying why: no load at all,
/// or periodic loads only (which `frf` does not apply); a driven model has no note.
#[test]
fn frf_notes_a_model_without_a_harmonic_load() {
    let dir = temp_dir("undriven");
    let unloaded = dir.join("unloaded.json");
    std::fs::write(
        &unloaded,
        r#"{"format": "damperlab-model", "version": 1,
            "bodies": [{"id": "b", "mass": 2, "position": [0, 0], "guide": ["y"]}],
            "springs": [{"id": "s", "kind": "bushing", "from": "ground", "to": "b", "at": [0, 0], "kx": 0, "ky": 800}]}"#,
    )
    .unwrap();
    let (code, out, err) = damperlab(&["frf", unloaded.to_str().unwrap(), "--at", "1,3"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("no load, so its response is 0"), "{err}");
    // Amplitude 0 and no phase on every row.
    assert!(
        out.lines()
            .skip(3)
            .all(|l| l.split_whitespace().skip(1).collect::<Vec<_>>() == ["0", "—"]),
        "{out}"
    );
    // The engine without its unbalance: its periodic mass forces only.
    let (mut file, _) = damperlab::catalog::load("engine-mount").unwrap();
    file.loads
        .retain(|l| l.kind == damperlab::model::LoadKind::Periodic);
    let periodic = dir.join("periodic.json");
    std::fs::write(&periodic, file.to_json()).unwrap();
    let (code, _, err) = damperlab(&["frf", periodic.to_str().unwrap(), "--at", "10"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("all periodic") && err.contains("damperlab periodic"),
        "{err}"
    );
    let (_, _, err) = damperlab(&["frf", "models/engine-mount.json", "--at", "10"]);
    assert!(!err.contains("note"), "{err}");
    std::fs::remove_dir_all(dir).ok();
}

/// A file larger than a model may be is refused after reading one byte past the limit, not
/// read whole: an endless one (`/dev/zero`) ends too.
#[cfg(unix)]
#[test]
fn an_endless_file_is_refused_unread() {
    let (code, out, err) = damperlab(&["check", "/dev/zero"]);
    assert_eq!(code, 1, "{err}");
    assert!(out.is_empty());
    assert!(
        err.contains("/dev/zero is not a valid model:\nthe model is larger than 4194304 bytes"),
        "{err}"
    );
}

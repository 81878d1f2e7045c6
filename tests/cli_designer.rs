//! `design-damper --output` with its reduction and band, and `runup`, run as a process (native
//! only): the documented JSON keys, the text form, and every bad argument refused with a
//! message that names it.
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

const BLOCK: [&str; 9] = [
    "design-damper",
    "models/paper-block.json",
    "--body",
    "block",
    "--at",
    "0,0.1",
    "--direction-deg",
    "90",
    "--json",
];

fn design(extra: &[&str]) -> Value {
    let mut args = BLOCK.to_vec();
    args.extend_from_slice(extra);
    json(&args)
}

/// The paper's rule on the block: the default output is the block at the mount along y; the
/// reduction at the target is at least 95 % and the band holds the target, both edges found.
#[test]
fn design_damper_reports_the_reduction_and_the_band() {
    let v = design(&["--mode", "2"]);
    assert_eq!(v["output"], "block@0,0.1:y");
    let target = v["target_frequency_hz"].as_f64().unwrap();
    let reduction = v["reduction_at_target"].as_f64().unwrap();
    assert!((0.95..1.0).contains(&reduction), "{reduction}");
    let (before, after) = (
        v["response_at_target"]["before"].as_f64().unwrap(),
        v["response_at_target"]["after"].as_f64().unwrap(),
    );
    assert!((1.0 - after / before - reduction).abs() < 1e-12);
    let db = v["reduction_db"].as_f64().unwrap();
    assert!((db - 20.0 * (before / after).log10()).abs() < 1e-9);
    let band: Vec<f64> = v["band_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(band.len(), 2);
    assert!(band[0] < target && target < band[1], "{band:?}");
    assert_eq!(v["band_edges"], serde_json::json!(["crossing", "crossing"]));
    // The paper's rule adds no dashpot; the model's Rayleigh damping still acts on the damper.
    assert_eq!(v["damping_n_s_per_m"], 0.0);
    assert_eq!(v["optimal_damping_n_s_per_m"], 0.0);
    let k = v["stiffness_n_per_m"].as_f64().unwrap();
    let r = &v["rayleigh_on_damper"];
    assert!((r["across_spring_n_s_per_m"].as_f64().unwrap() - 0.0005 * k).abs() < 1e-12);
    assert!((r["to_ground_n_s_per_m"].as_f64().unwrap() - 0.1 * 0.5).abs() < 1e-12);

    // Den Hartog: the dashpot is the optimum less β k_d.
    let v = design(&["--mode", "2", "--tuning", "den-hartog"]);
    let c_opt = v["optimal_damping_n_s_per_m"].as_f64().unwrap();
    let k = v["stiffness_n_per_m"].as_f64().unwrap();
    assert!((v["damping_n_s_per_m"].as_f64().unwrap() - (c_opt - 0.0005 * k)).abs() < 1e-12);
    assert!(v["reduction_at_target"].as_f64().unwrap() > 0.8);

    // The block's sideways motion at the top: a vertical damper on the centre line does not
    // touch the rocking that moves it, so nothing is reduced and there is no band.
    let v = design(&["--mode", "2", "--output", "block@0,0.1:x"]);
    assert_eq!(v["output"], "block@0,0.1:x");
    assert!(v["reduction_at_target"].as_f64().unwrap().abs() < 1e-9);
    assert_eq!(v["band_hz"], Value::Null);
    assert_eq!(v["band_edges"], Value::Null);
}

/// An undamped absorber on the undamped two-DOF model: at the target the baseline is on its
/// resonance (unbounded, `null`) and the reduction is exactly 1, with no dB figure; a band
/// that reaches the sweep's end says so.
#[test]
fn design_damper_at_an_undamped_resonance() {
    let dir = std::env::temp_dir().join(format!("damperlab-designer-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let main = dir.join("main.json");
    std::fs::write(
        &main,
        r#"{"format": "damperlab-model", "version": 1,
            "bodies": [{"id": "main", "mass": 10.0, "position": [0, 0], "guide": ["y"]}],
            "springs": [{"id": "k", "kind": "coil", "from": "ground", "to": "main", "from_at": [0, -0.2], "to_at": [0, 0], "k": 4000.0}],
            "loads": [{"id": "f", "kind": "force", "body": "main", "fy": 10.0}],
            "analysis": {"f_min_hz": 3.1, "f_max_hz": 3.3, "points": 100}}"#,
    )
    .unwrap();
    let v = json(&[
        "design-damper",
        main.to_str().unwrap(),
        "--body",
        "main",
        "--at",
        "0,0",
        "--direction-deg",
        "90",
        "--mode",
        "1",
        "--output",
        "main:y",
        "--json",
    ]);
    assert_eq!(v["response_at_target"]["before"], Value::Null);
    assert_eq!(v["reduction_at_target"], 1.0);
    assert_eq!(v["reduction_db"], Value::Null);
    // The band (±6.5 %) is wider than this sweep (3.1 to 3.3 Hz).
    assert_eq!(v["band_hz"], serde_json::json!([3.1, 3.3]));
    assert_eq!(
        v["band_edges"],
        serde_json::json!(["range_end", "range_end"])
    );
    let (code, out, err) = damperlab(&[
        "design-damper",
        main.to_str().unwrap(),
        "--body",
        "main",
        "--at",
        "0,0",
        "--direction-deg",
        "90",
        "--mode",
        "1",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("unbounded (resonance)"), "{out}");
    assert!(out.contains("100 % (the motion is gone)"), "{out}");
    assert!(
        out.contains("≤ 3.1 Hz (the sweep's end)") && out.contains("≥ 3.3 Hz"),
        "{out}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn design_damper_text_form_prints_the_reduction_and_band() {
    let mut args = BLOCK[..8].to_vec();
    args.extend_from_slice(&["--mode", "2", "--tuning", "den-hartog"]);
    let (code, out, err) = damperlab(&args);
    assert_eq!(code, 0, "{err}");
    for needle in [
        "reduction 1 − |after|/|before| at the target",
        "band where |after| ≤ ½|before|",
        "rpm",
        "Den Hartog's c_opt",
        "β k_d across its spring",
        "less β k_d",
    ] {
        assert!(out.contains(needle), "{needle}:\n{out}");
    }
}

#[test]
fn design_damper_bad_output() {
    for (spec, message) in [
        ("nobody:y", "body \"nobody\" does not exist"),
        ("block@x:y", "expected BODY@X,Y:AXIS"),
        ("block:z", "expected BODY@X,Y:AXIS"),
        ("block", "expected BODY@X,Y:AXIS"),
    ] {
        let mut args = BLOCK.to_vec();
        args.extend_from_slice(&["--mode", "2", "--output", spec]);
        let (code, out, err) = damperlab(&args);
        assert_eq!(code, 2, "{spec}: {err}");
        assert!(out.is_empty());
        assert!(err.contains(message), "{spec}: {err}");
    }
}

/// `runup --json`: the documented keys, one entry per output named as given, every array as
/// long as the samples; the speed ramps from --from to --to.
#[test]
fn runup_json() {
    let v = json(&[
        "runup",
        "models/paper-block-damper.json",
        "--from",
        "0",
        "--to",
        "10",
        "--duration",
        "10",
        "--output",
        "block@0,0.1:y",
        "--output",
        "damper:y",
        "--samples",
        "500",
        "--json",
    ]);
    let t = v["time_s"].as_array().unwrap();
    let speed = v["speed_hz"].as_array().unwrap();
    assert!(t.len() <= 500 && t.len() > 400, "{}", t.len());
    assert_eq!(speed.len(), t.len());
    assert_eq!(t[0], 0.0);
    assert_eq!(*t.last().unwrap(), 10.0);
    assert_eq!(*speed.last().unwrap(), 10.0);
    let outputs = v["outputs"].as_object().unwrap();
    assert_eq!(outputs.len(), 2);
    for name in ["block@0,0.1:y", "damper:y"] {
        let o = &outputs[name];
        let (r, e) = (
            o["response"].as_array().unwrap(),
            o["envelope"].as_array().unwrap(),
        );
        assert_eq!((r.len(), e.len()), (t.len(), t.len()));
        for (y, env) in r.iter().zip(e) {
            assert!(y.as_f64().unwrap().abs() <= env.as_f64().unwrap());
        }
    }
    assert_eq!(v["steps"], 10_000);
    assert_eq!(v["step_s"], 1e-3);
    assert_eq!(v["quantity"], "disp");
    // Default outputs: the model's own, by their labels.
    let v = json(&[
        "runup",
        "models/paper-block-damper.json",
        "--from",
        "10",
        "--to",
        "2",
        "--duration",
        "1",
        "--quantity",
        "acc",
        "--json",
    ]);
    let names: Vec<&String> = v["outputs"].as_object().unwrap().keys().collect();
    assert_eq!(names, ["damper mass", "frame (block top)"]);
    assert_eq!(v["quantity"], "acc");
    assert_eq!(*v["speed_hz"].as_array().unwrap().last().unwrap(), 2.0);
}

#[test]
fn runup_text_and_notes() {
    let (code, out, err) = damperlab(&[
        "runup",
        "models/sdof.json",
        "--from",
        "1",
        "--to",
        "6",
        "--duration",
        "2",
    ]);
    assert_eq!(code, 0, "{err}");
    for needle in [
        "envelope's peak",
        "steady-state peak",
        "lower, later peak",
        "1200 steps",
    ] {
        assert!(out.contains(needle), "{needle}:\n{out}");
    }
    let (code, _, err) = damperlab(&[
        "runup",
        "models/engine-mount.json",
        "--from",
        "1",
        "--to",
        "3",
        "--duration",
        "1",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("periodic load \"mass-forces\" left out"),
        "{err}"
    );
}

/// Every argument of `runup` has bounds; beyond them, exit 2 with the flag and the limit.
#[test]
fn runup_bad_arguments() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["--from", "-1", "--to", "10", "--duration", "10"],
            "--from: the speed must be between 0 and 1e6 Hz",
        ),
        (
            &["--from", "0", "--to", "2e6", "--duration", "10"],
            "--to: the speed must be between 0 and 1e6 Hz",
        ),
        (
            &["--from", "NaN", "--to", "1", "--duration", "10"],
            "--from",
        ),
        (
            &["--from", "0", "--to", "0", "--duration", "10"],
            "a speed above 0 Hz",
        ),
        (
            &["--from", "0", "--to", "10", "--duration", "0"],
            "--duration must be more than 0 and at most 3600 s",
        ),
        (
            &["--from", "0", "--to", "10", "--duration", "-5"],
            "--duration",
        ),
        (
            &["--from", "0", "--to", "10", "--duration", "4000"],
            "at most 3600 s",
        ),
        (
            &["--from", "0", "--to", "10", "--duration", "inf"],
            "--duration",
        ),
        (
            &[
                "--from",
                "0",
                "--to",
                "10",
                "--duration",
                "10",
                "--samples",
                "1",
            ],
            "--samples must be between 2 and 100000",
        ),
        (
            &[
                "--from",
                "0",
                "--to",
                "10",
                "--duration",
                "10",
                "--samples",
                "100001",
            ],
            "--samples",
        ),
        (
            &[
                "--from",
                "0",
                "--to",
                "10",
                "--duration",
                "10",
                "--quantity",
                "jerk",
            ],
            "expected disp, vel or acc",
        ),
        (
            &[
                "--from",
                "0",
                "--to",
                "10",
                "--duration",
                "10",
                "--output",
                "nobody:y",
            ],
            "body \"nobody\" does not exist",
        ),
        (
            &["--from", "0", "--to", "1e5", "--duration", "3600"],
            "more than the 2000000 allowed",
        ),
        (&["--from", "0", "--to", "10"], "--duration"),
        (&["--to", "10", "--duration", "10"], "--from"),
    ];
    for (extra, message) in cases {
        let mut args = vec!["runup", "models/sdof.json"];
        args.extend_from_slice(extra);
        let (code, out, err) = damperlab(&args);
        assert_eq!(code, 2, "{extra:?}: {err}");
        assert!(out.is_empty(), "{extra:?}");
        assert!(err.contains(message), "{extra:?}: {err}");
    }
    // Few steps, but too much work for 300 DOFs: the work limit, named.
    let dir = std::env::temp_dir().join(format!("damperlab-runup-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let chain = dir.join("chain.json");
    let (_, text, _) = damperlab(&["example-chain", "100"]);
    std::fs::write(&chain, text).unwrap();
    let (code, _, err) = damperlab(&[
        "runup",
        chain.to_str().unwrap(),
        "--from",
        "0",
        "--to",
        "10",
        "--duration",
        "60",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("more than the 4e9 allowed"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
    let (code, _, err) = damperlab(&[
        "runup",
        "no/such.json",
        "--from",
        "0",
        "--to",
        "1",
        "--duration",
        "1",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("cannot read"), "{err}");
}

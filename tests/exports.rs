//! Exports read back: the response CSV and the matrices CSV re-read to the same numbers, bit
//! for bit; the MATLAB/Octave script is what we mean it to be, statement by statement; and —
//! natively, where the tools exist — the NumPy script run by Python (`DAMPERLAB_PYTHON`, else
//! `python3`) and the `.m` script run by Octave (`DAMPERLAB_OCTAVE`, else `octave`) give the
//! matrices and the natural frequencies the solver computes. A missing tool skips its test
//! with a message.

mod common;

use damperlab::catalog;
use damperlab::export::matrices::{Matrices, matlab_script, matrices_csv};
// Run by Python, natively only.
#[cfg(not(target_arch = "wasm32"))]
use damperlab::export::matrices::numpy_script;
use damperlab::export::response::{Series, response_csv};
use damperlab::model::{Axis, Model};
use damperlab::solver::{Analysis, Method, Quantity};
use nalgebra::DMatrix;
use wasm_bindgen_test::wasm_bindgen_test;

/// RFC 4180 fields: commas separate, quotes enclose, a doubled quote is a quote.
fn parse_csv(text: &str) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    for line in text.lines() {
        let mut fields = Vec::new();
        let mut field = String::new();
        let mut quoted = false;
        let mut chars = line.chars().peekable();
        while let Some(c) = chars.next() {
            match (c, quoted) {
                ('"', true) if chars.peek() == Some(&'"') => {
                    field.push('"');
                    chars.next();
                }
                ('"', _) => quoted = !quoted,
                (',', false) => fields.push(std::mem::take(&mut field)),
                _ => field.push(c),
            }
        }
        fields.push(field);
        rows.push(fields);
    }
    rows
}

#[track_caller]
fn same_bits(text: &str, x: f64) {
    let y: f64 = text
        .parse()
        .unwrap_or_else(|_| panic!("{text:?} is not a number"));
    assert_eq!(y.to_bits(), x.to_bits(), "{text} reads as {y:e}, not {x:e}");
}

/// Models for the exports: the built-ins, a random model with dashpots, a generated chain,
/// and one with extreme values (a 1 g sensor on a 1e12 N/m joint).
fn models() -> Vec<(String, Model)> {
    let mut out: Vec<(String, Model)> = catalog::MODELS
        .iter()
        .map(|e| (e.slug.to_owned(), catalog::load(e.slug).unwrap().1))
        .collect();
    out.push((
        "random".to_owned(),
        common::model(&common::random_model(7, 4, true, true)),
    ));
    let chain = catalog::generated_chain(4, true);
    out.push(("chain".to_owned(), Model::check(&chain).unwrap()));
    out.push((
        "stiff".to_owned(),
        common::model(
            r#"{"format": "damperlab-model", "version": 1, "name": "Sensor on a joint, \"stiff\"\nprint('no')",
                "bodies": [{"id": "sensor's", "mass": 1e-3, "inertia": 1e-9, "position": [0.1, -0.0]}],
                "springs": [{"id": "joint", "kind": "bushing", "from": "ground", "to": "sensor's",
                             "at": [0.1, 0.0], "kx": 1e12, "ky": 3.3e11, "kr": 7.0e-3}],
                "rayleigh": {"beta": 1e-9}}"#,
        ),
    ));
    out
}

fn matrices_of(name: &str, model: &Model) -> Matrices {
    Matrices::new(name, &Analysis::new(model).unwrap().assembly)
}

#[wasm_bindgen_test(unsupported = test)]
fn the_response_csv_reads_back_to_the_same_numbers() {
    for (name, model) in models() {
        let analysis = Analysis::new(&model).unwrap();
        // The model's outputs, or every DOF when it has none.
        let (labels, rotation, rows) = if model.outputs.is_empty() {
            let dofs = &analysis.assembly.dofs;
            let rotation = dofs.dofs.iter().map(|d| d.axis == Axis::Rz).collect();
            (dofs.names(), rotation, None)
        } else {
            let probes = &model.outputs;
            (
                probes.iter().map(|p| p.label.clone()).collect::<Vec<_>>(),
                probes
                    .iter()
                    .map(|p| p.axis == Axis::Rz)
                    .collect::<Vec<_>>(),
                Some(analysis.assembly.probe_matrix(&model, probes)),
            )
        };
        // The sweep, plus every natural frequency exactly: undamped models resonate there.
        let mut freqs: Vec<f64> = (0..analysis.modes.len())
            .map(|i| analysis.modes.frequency_hz(i))
            .collect();
        freqs.extend([0.0, 0.37, 1.0, 6.0, 12.5]);
        let quantity = Quantity::Velocity;
        let response = analysis.response_at(&model, rows.as_ref(), &freqs, quantity, Method::Auto);
        let units: Vec<&str> = rotation.iter().map(|&r| quantity.unit(r)).collect();
        let series: Vec<Series> = labels
            .iter()
            .zip(&units)
            .zip(&response.values)
            .map(|((label, unit), values)| Series {
                label,
                unit,
                values,
            })
            .collect();
        let csv = response_csv(quantity, &response.frequencies_hz, &series);
        assert!(!csv.to_lowercase().contains("nan"), "{name}");
        let table = parse_csv(&csv);
        assert_eq!(table.len(), freqs.len() + 1, "{name}");
        assert_eq!(table[0][0], "frequency (Hz)");
        for (k, label) in labels.iter().enumerate() {
            assert_eq!(table[0][1 + 2 * k], format!("{label} |v| ({})", units[k]));
            assert_eq!(table[0][2 + 2 * k], format!("{label} phase (deg)"));
        }
        let mut resonances = 0;
        for (i, row) in table[1..].iter().enumerate() {
            assert_eq!(row.len(), 1 + 2 * labels.len(), "{name}: row {i}");
            same_bits(&row[0], response.frequencies_hz[i]);
            for (k, values) in response.values.iter().enumerate() {
                match values[i] {
                    Some(v) => {
                        same_bits(&row[1 + 2 * k], v.norm());
                        same_bits(&row[2 + 2 * k], v.arg().to_degrees());
                    }
                    None => {
                        assert_eq!(
                            (row[1 + 2 * k].as_str(), row[2 + 2 * k].as_str()),
                            ("inf", "")
                        );
                        assert_eq!(row[1 + 2 * k].parse::<f64>(), Ok(f64::INFINITY));
                        resonances += 1;
                    }
                }
            }
        }
        if name == "two-dof-absorber" {
            assert!(
                resonances > 0,
                "an undamped model resonates at its natural frequencies"
            );
        }
    }
}

#[wasm_bindgen_test(unsupported = test)]
fn the_matrices_csv_reads_back_to_the_same_numbers() {
    for (name, model) in models() {
        let m = matrices_of(&name, &model);
        let table = parse_csv(&matrices_csv(&m));
        let n = m.dofs.len();
        assert_eq!(table[0][..2], ["matrix", "row"]);
        assert_eq!(table[0][2..], m.dofs[..]);
        assert_eq!(table.len(), 1 + 3 * n);
        for (block, (label, matrix)) in [("M", &m.m), ("K", &m.k), ("C", &m.c)].iter().enumerate() {
            for i in 0..n {
                let row = &table[1 + block * n + i];
                assert_eq!((row[0].as_str(), &row[1]), (*label, &m.dofs[i]));
                for j in 0..n {
                    same_bits(&row[2 + j], matrix[(i, j)]);
                }
            }
        }
    }
}

/// Reads the MATLAB/Octave script as the statements it is meant to be: comments, `dofs =
/// {'…', …};`, `X = [` rows of numbers `];`, and the frequencies' expression.
fn read_matlab(text: &str) -> (Vec<String>, Vec<(String, DMatrix<f64>)>) {
    let mut dofs = Vec::new();
    let mut matrices = Vec::new();
    let mut lines = text.lines();
    let mut tail = Vec::new();
    while let Some(line) = lines.next() {
        if line.is_empty() || line.starts_with('%') {
            continue;
        }
        if let Some(list) = line
            .strip_prefix("dofs = {")
            .and_then(|l| l.strip_suffix("};"))
        {
            // 'a', 'b''s' → a, b's
            let mut rest = list;
            while !rest.is_empty() {
                let body = rest.strip_prefix('\'').expect("a quoted name");
                let mut name = String::new();
                let mut chars = body.char_indices().peekable();
                let end = loop {
                    let (i, c) = chars.next().expect("a closing quote");
                    if c == '\'' {
                        if chars.peek().map(|p| p.1) == Some('\'') {
                            name.push('\'');
                            chars.next();
                        } else {
                            break i + 1;
                        }
                    } else {
                        name.push(c);
                    }
                };
                dofs.push(name);
                rest = body[end..].strip_prefix(", ").unwrap_or(&body[end..]);
            }
        } else if let Some(name) = line.strip_suffix(" = [") {
            let mut rows: Vec<Vec<f64>> = Vec::new();
            for row in lines.by_ref() {
                if row == "];" {
                    break;
                }
                assert!(row.starts_with("  "), "{row:?}");
                rows.push(row.split_whitespace().map(|x| x.parse().unwrap()).collect());
            }
            let n = rows.len();
            assert!(rows.iter().all(|r| r.len() == n), "{name} is square");
            matrices.push((name.to_owned(), DMatrix::from_fn(n, n, |i, j| rows[i][j])));
        } else {
            tail.push(line);
        }
    }
    assert_eq!(
        tail,
        ["f_hz = sort(sqrt(max(real(eig(K, M)), 0)) / (2*pi))"]
    );
    (dofs, matrices)
}

#[wasm_bindgen_test(unsupported = test)]
fn the_matlab_script_says_what_we_mean() {
    for (name, model) in models() {
        let m = matrices_of(&name, &model);
        let script = matlab_script(&m);
        // A name with a line break stays in its comment.
        assert!(script.lines().all(|l| l.is_empty()
            || l.starts_with('%')
            || l.starts_with("dofs = ")
            || l.starts_with("  ")
            || l.ends_with(" = [")
            || l == "];"
            || l.starts_with("f_hz = ")));
        let (dofs, matrices) = read_matlab(&script);
        assert_eq!(dofs, m.dofs, "{name}");
        let names: Vec<&str> = matrices.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, ["M", "K", "C"]);
        for ((_, read), expected) in matrices.iter().zip([&m.m, &m.k, &m.c]) {
            assert_eq!(read.shape(), expected.shape());
            for (a, b) in read.iter().zip(expected.iter()) {
                assert_eq!(a.to_bits(), b.to_bits(), "{name}: {a:e} vs {b:e}");
            }
        }
    }
    let script = matlab_script(&matrices_of("x", &models().pop().unwrap().1));
    assert!(script.contains("dofs = {'sensor''s.x', 'sensor''s.y', 'sensor''s.rz'};"));
}

/// The natural frequencies the solver finds (Hz).
#[cfg(not(target_arch = "wasm32"))]
fn frequencies(model: &Model) -> Vec<f64> {
    let modes = Analysis::new(model).unwrap().modes;
    (0..modes.len()).map(|i| modes.frequency_hz(i)).collect()
}

/// An interpreter named by `variable` or else `default`, if it answers `probe`.
#[cfg(not(target_arch = "wasm32"))]
fn tool(variable: &str, default: &str, probe: &[&str]) -> Option<String> {
    let program = std::env::var(variable).unwrap_or_else(|_| default.to_owned());
    let ok = std::process::Command::new(&program)
        .args(probe)
        .output()
        .is_ok_and(|o| o.status.success());
    ok.then_some(program)
}

#[cfg(not(target_arch = "wasm32"))]
fn temp_file(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("damperlab-exports-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[cfg(not(target_arch = "wasm32"))]
fn run(program: &str, args: &[&str]) -> String {
    let out = std::process::Command::new(program)
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{program} failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// `mode i: f Hz` lines against the solver's frequencies (printed to 6 digits).
#[cfg(not(target_arch = "wasm32"))]
#[track_caller]
fn check_frequencies(name: &str, printed: &[f64], model: &Model) {
    let expected = frequencies(model);
    assert_eq!(printed.len(), expected.len(), "{name}");
    let top = expected.iter().cloned().fold(0.0, f64::max);
    for (a, b) in printed.iter().zip(&expected) {
        assert!(
            common::close(*a, *b, 1e-5, 1e-6 * top),
            "{name}: {a} Hz vs the solver's {b} Hz"
        );
    }
}

#[cfg(not(target_arch = "wasm32"))]
#[test]
fn the_numpy_script_run_by_python_gives_the_solvers_matrices() {
    let Some(python) = tool("DAMPERLAB_PYTHON", "python3", &["-c", "import numpy"]) else {
        println!(
            "skipped: no Python with NumPy (set DAMPERLAB_PYTHON to an interpreter that has it)"
        );
        return;
    };
    for (name, model) in models() {
        let m = matrices_of(&name, &model);
        let path = temp_file(&format!("{name}.py"), &numpy_script(&m));
        let path = path.to_str().unwrap();
        // Loaded as a module (its __main__ part not run), every matrix printed as JSON, whose
        // floats Python writes in shortest round-trip form.
        let dump = run(
            &python,
            &[
                "-c",
                "import json, runpy, sys; g = runpy.run_path(sys.argv[1]); \
                 print(json.dumps({'dofs': g['dofs'], 'dtype': str(g['M'].dtype), \
                 'M': g['M'].tolist(), 'K': g['K'].tolist(), 'C': g['C'].tolist()}))",
                path,
            ],
        );
        let v: serde_json::Value = serde_json::from_str(&dump).unwrap();
        assert_eq!(v["dtype"], "float64");
        let dofs: Vec<String> = serde_json::from_value(v["dofs"].clone()).unwrap();
        assert_eq!(dofs, m.dofs, "{name}");
        for (key, expected) in [("M", &m.m), ("K", &m.k), ("C", &m.c)] {
            let rows: Vec<Vec<f64>> = serde_json::from_value(v[key].clone()).unwrap();
            for i in 0..expected.nrows() {
                for j in 0..expected.ncols() {
                    assert_eq!(
                        rows[i][j].to_bits(),
                        expected[(i, j)].to_bits(),
                        "{name}: {key}[{i}][{j}] = {:e}, the solver's {:e}",
                        rows[i][j],
                        expected[(i, j)]
                    );
                }
            }
        }
        // Run as a script, it prints the natural frequencies.
        let printed: Vec<f64> = run(&python, &[path])
            .lines()
            .map(|l| {
                let f = l.split(": ").nth(1).and_then(|f| f.strip_suffix(" Hz"));
                f.unwrap_or_else(|| panic!("{l:?}")).parse().unwrap()
            })
            .collect();
        check_frequencies(&name, &printed, &model);
    }
}

#[cfg(not(target_arch = "wasm32"))]
#[test]
fn the_matlab_script_run_by_octave_gives_the_solvers_matrices() {
    let Some(octave) = tool("DAMPERLAB_OCTAVE", "octave", &["--version"]) else {
        println!("skipped: no Octave (set DAMPERLAB_OCTAVE to run the .m scripts for real)");
        return;
    };
    for (name, model) in models() {
        let m = matrices_of(&name, &model);
        let path = temp_file(
            &format!("m_{}.m", name.replace('-', "_")),
            &matlab_script(&m),
        );
        let code = format!(
            "evalc(\"run('{}')\"); printf('%s\\n', dofs{{:}}); printf('%.17g\\n', M, K, C); printf('f %.17g\\n', f_hz);",
            path.display()
        );
        let out = run(
            &octave,
            &["--no-gui", "--quiet", "--no-window-system", "--eval", &code],
        );
        let lines: Vec<&str> = out.lines().collect();
        let n = m.dofs.len();
        assert_eq!(
            lines[..n],
            m.dofs.iter().map(String::as_str).collect::<Vec<_>>()[..],
            "{name}"
        );
        // Column by column (Octave's order), M, then K, then C.
        let numbers: Vec<f64> = lines[n..n + 3 * n * n]
            .iter()
            .map(|x| x.parse().unwrap())
            .collect();
        for (k, expected) in [&m.m, &m.k, &m.c].iter().enumerate() {
            for (i, x) in expected.iter().enumerate() {
                assert_eq!(numbers[k * n * n + i].to_bits(), x.to_bits(), "{name}");
            }
        }
        let printed: Vec<f64> = lines[n + 3 * n * n..]
            .iter()
            .map(|l| l.strip_prefix("f ").unwrap().parse().unwrap())
            .collect();
        check_frequencies(&name, &printed, &model);
    }
}

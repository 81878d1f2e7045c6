//! `damperlab matrices`: the matrices as tables (default), JSON (`--json`, the same as
//! `--format json`), or M, K and C as a NumPy script, a MATLAB/Octave script or CSV
//! (`--format numpy|matlab|csv`, written by [`crate::export::matrices`]).

use clap::{Args, ValueEnum};
use serde_json::{Value, json};

use super::output::{self, fmt_num};
use super::{Failure, FileArgs, load, to_json};
use crate::export::matrices::{self, Matrices};
use crate::model::Model;
use crate::solver;

#[derive(Args, Debug)]
pub(super) struct MatricesArgs {
    #[command(flatten)]
    file: FileArgs,
    /// text, json (the same as --json), numpy (a Python script), matlab (a MATLAB/Octave
    /// script) or csv.
    #[arg(long, value_enum, conflicts_with = "json")]
    format: Option<Format>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Format {
    Text,
    Json,
    Numpy,
    Matlab,
    Csv,
}

/// `damperlab matrices FILE [--json | --format FORMAT]`.
pub(super) fn run(args: &MatricesArgs) -> Result<String, Failure> {
    let (file, model) = load(&args.file)?;
    let asm = solver::Assembly::new(&model);
    let format = match (args.format, args.file.json) {
        (Some(f), _) => f,
        (None, true) => Format::Json,
        (None, false) => Format::Text,
    };
    let exported = || Matrices::new(file.name.as_deref().unwrap_or(""), &asm);
    match format {
        Format::Text | Format::Json => Ok(text_or_json(&model, &asm, format == Format::Json)),
        Format::Numpy => Ok(matrices::numpy_script(&exported())),
        Format::Matlab => Ok(matrices::matlab_script(&exported())),
        Format::Csv => Ok(matrices::matrices_csv(&exported())),
    }
}

/// The generalized harmonic forces `F(ω) = constant + ω² per_omega2` as `[re, im]` pairs.
fn harmonic_loads_json(f: &solver::Excitation) -> Value {
    let pairs = |v: &nalgebra::DVector<crate::model::C64>| -> Vec<[f64; 2]> {
        v.iter().map(|c| [c.re, c.im]).collect()
    };
    json!({"constant": pairs(&f.constant), "per_omega2": pairs(&f.per_omega2)})
}

/// The tables of M, A, G, K, A_d and C, or all of them as JSON.
fn text_or_json(model: &Model, asm: &solver::Assembly, json: bool) -> String {
    let dofs = asm.dofs.names();
    let n = asm.len();
    let (a, g) = solver::Assembly::adjacency(&asm.spring_rows, n);
    let (a_d, g_d) = solver::Assembly::adjacency(&asm.dashpot_rows, n);
    let rows_of = |links: &[crate::model::Link]| -> Vec<String> {
        links
            .iter()
            .flat_map(crate::draw::method::link_row_names)
            .collect()
    };
    let spring_rows = rows_of(&model.springs);
    let dashpot_rows = rows_of(&model.dashpots);
    let m = asm.mass_matrix();
    if json {
        let mat = |x: &nalgebra::DMatrix<f64>| -> Value {
            Value::Array(
                (0..x.nrows())
                    .map(|i| json!(x.row(i).iter().copied().collect::<Vec<f64>>()))
                    .collect(),
            )
        };
        return to_json(&json!({
            "dofs": dofs,
            "M": mat(&m),
            "A": {"rows": spring_rows, "matrix": mat(&a)},
            "G": g.iter().copied().collect::<Vec<f64>>(),
            "K": mat(&asm.stiffness),
            "A_d": {"rows": dashpot_rows, "matrix": mat(&a_d)},
            "G_d": g_d.iter().copied().collect::<Vec<f64>>(),
            "C": mat(&asm.damping),
            "rayleigh": {"alpha": asm.alpha, "beta": asm.beta},
            "F": harmonic_loads_json(&asm.harmonic_forces(model)),
            "frequencies_hz": solver::base_grid(&model.sweep),
            "convention": "K = Aᵀ diag(G) A; C = αM + βK + A_dᵀ diag(G_d) A_d; three rows per link (its x, y and rotation); F(ω) = constant + ω² per_omega2, entries [re, im]",
        }));
    }
    let mut text = String::new();
    text += &format!("DOFs: {}\n\nM (mass matrix, diagonal)\n", dofs.join(", "));
    text += &output::matrix_table(&dofs, &dofs, &m);
    if a.nrows() > 0 {
        text += "\nA (adjacency: link deformations per DOF; three rows per spring)\n";
        text += &output::matrix_table(&spring_rows, &dofs, &a);
        text += "\nG (spring stiffnesses, the diagonal)\n";
        text += &output::matrix_table(
            &spring_rows,
            &["G".to_owned()],
            &nalgebra::DMatrix::from_column_slice(g.len(), 1, g.as_slice()),
        );
    }
    text += "\nK = AᵀGA (stiffness matrix)\n";
    text += &output::matrix_table(&dofs, &dofs, &asm.stiffness);
    if a_d.nrows() > 0 {
        text += "\nA_d (dashpot adjacency)\n";
        text += &output::matrix_table(&dashpot_rows, &dofs, &a_d);
    }
    text += &format!(
        "\nC = αM + βK + A_dᵀG_dA_d (α = {}, β = {})\n",
        fmt_num(asm.alpha),
        fmt_num(asm.beta)
    );
    text += &output::matrix_table(&dofs, &dofs, &asm.damping);
    text
}

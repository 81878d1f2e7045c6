//! The matrices of the equation of motion `M ẍ + C ẋ + K x = f(t)`, with the DOF names, as a
//! NumPy script, a MATLAB/Octave script and CSV, so that a student can check DamperLab's
//! numbers in another tool.
//!
//! The DOFs are the free motions of each body's centre of mass: `id.x`, `id.y` (m) and `id.rz`
//! (rad), along a guide's axes when the body has one. So M is in kg and kg·m², K in N/m,
//! N/rad and N·m/rad, and C in N·s/m, N·s/rad and N·m·s/rad. `K = AᵀGA` link by link and
//! `C = αM + βK + C_d` (Rayleigh damping plus the dashpots).

use nalgebra::DMatrix;

use super::{comment_text, csv_field, number};
use crate::solver::Assembly;

/// M, K and C with their DOF names.
#[derive(Clone, Debug, PartialEq)]
pub struct Matrices {
    /// The model's name, for the scripts' first comment.
    pub name: String,
    pub dofs: Vec<String>,
    /// Mass matrix (kg, kg·m²); diagonal.
    pub m: DMatrix<f64>,
    /// Stiffness matrix `K = AᵀGA`.
    pub k: DMatrix<f64>,
    /// Damping matrix `C = αM + βK + C_d`.
    pub c: DMatrix<f64>,
    /// Rayleigh coefficients α (1/s) and β (s).
    pub alpha: f64,
    pub beta: f64,
}

impl Matrices {
    pub fn new(name: &str, assembly: &Assembly) -> Matrices {
        Matrices {
            name: name.to_owned(),
            dofs: assembly.dofs.names(),
            m: assembly.mass_matrix(),
            k: assembly.stiffness.clone(),
            c: assembly.damping.clone(),
            alpha: assembly.alpha,
            beta: assembly.beta,
        }
    }

    /// The three matrices with their names and what they are, in order.
    fn each(&self) -> [(&'static str, &DMatrix<f64>, String); 3] {
        [
            ("M", &self.m, "M: mass matrix (kg; kg*m^2 for rotations); diagonal".to_owned()),
            (
                "K",
                &self.k,
                "K = A^T G A: stiffness matrix (N/m; N/rad where a rotation meets a translation; N*m/rad between rotations)"
                    .to_owned(),
            ),
            (
                "C",
                &self.c,
                format!(
                    "C = alpha*M + beta*K + C_d: damping matrix (N*s/m, N*s/rad, N*m*s/rad), alpha = {} 1/s, beta = {} s, C_d from the dashpots",
                    number(self.alpha),
                    number(self.beta)
                ),
            ),
        ]
    }

    fn header(&self, comment: &str) -> String {
        let name = if self.name.is_empty() {
            "a DamperLab model".to_owned()
        } else {
            format!("\"{}\"", comment_text(&self.name))
        };
        [
            format!("{comment} The matrices of {name}, written by DamperLab {}.", env!("CARGO_PKG_VERSION")),
            format!("{comment} Equation of motion: M x'' + C x' + K x = f(t), x(t) = Re(X e^(i w t)); SI units."),
            format!("{comment} DOFs: the free motions of each body's centre of mass, id.x and id.y (m) and"),
            format!("{comment} id.rz (rad, counter-clockwise), along a guide's axes when the body has one."),
        ]
        .join("\n")
            + "\n"
    }
}

/// Rows of numbers, each padded to the widest of its column so the matrix reads as one.
fn rows(m: &DMatrix<f64>) -> Vec<Vec<String>> {
    let cells: Vec<Vec<String>> = (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| number(m[(i, j)])).collect())
        .collect();
    let widths: Vec<usize> = (0..m.ncols())
        .map(|j| cells.iter().map(|r| r[j].len()).max().unwrap_or(0))
        .collect();
    cells
        .into_iter()
        .map(|r| {
            r.into_iter()
                .zip(&widths)
                .map(|(c, &w)| format!("{c:>w$}"))
                .collect()
        })
        .collect()
}

/// A Python string literal: JSON's escaping is valid Python.
fn python_string(text: &str) -> String {
    serde_json::to_string(text).unwrap_or_default()
}

/// A MATLAB/Octave character array: single quotes, a quote doubled.
fn matlab_string(text: &str) -> String {
    format!("'{}'", text.replace('\'', "''"))
}

/// A Python script that defines `dofs`, `M`, `K` and `C` (NumPy arrays) and, run on its own,
/// prints the natural frequencies (SciPy's `eigh` if present, else NumPy).
pub fn numpy_script(m: &Matrices) -> String {
    let mut out = m.header("#");
    out += "import numpy as np\n\n";
    out += "# The DOFs, in the order of the matrices' rows and columns.\n";
    let names: Vec<String> = m.dofs.iter().map(|d| python_string(d)).collect();
    out += &format!("dofs = [{}]\n", names.join(", "));
    for (name, matrix, what) in m.each() {
        out += &format!("\n# {what}\n{name} = np.array([\n");
        for row in rows(matrix) {
            out += &format!("    [{}],\n", row.join(", "));
        }
        out += "], dtype=float)\n";
    }
    out += r#"
if __name__ == "__main__":
    # Natural frequencies: K phi = w^2 M phi (rigid-body modes give 0 Hz).
    try:
        from scipy.linalg import eigh
        w2 = eigh(K, M, eigvals_only=True)
    except ImportError:
        w2 = np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real)
    for i, f in enumerate(np.sqrt(np.clip(w2, 0.0, None)) / (2 * np.pi), start=1):
        print(f"mode {i}: {f:.6g} Hz")
"#;
    out
}

/// A MATLAB/Octave script that defines `dofs` (a cell array of names), `M`, `K` and `C`, and
/// shows the natural frequencies `f_hz`.
pub fn matlab_script(m: &Matrices) -> String {
    let mut out = m.header("%");
    out += "\n% The DOFs, in the order of the matrices' rows and columns.\n";
    let names: Vec<String> = m.dofs.iter().map(|d| matlab_string(d)).collect();
    out += &format!("dofs = {{{}}};\n", names.join(", "));
    for (name, matrix, what) in m.each() {
        out += &format!("\n% {what}\n{name} = [\n");
        for row in rows(matrix) {
            out += &format!("  {}\n", row.join(" "));
        }
        out += "];\n";
    }
    out += "\n% Natural frequencies: K phi = w^2 M phi (rigid-body modes give 0 Hz).\n";
    out += "f_hz = sort(sqrt(max(real(eig(K, M)), 0)) / (2*pi))\n";
    out
}

/// The matrices as one CSV table: a header `matrix,row,<DOF names>`, then the rows of M, K
/// and C, each labelled with its matrix and its DOF.
pub fn matrices_csv(m: &Matrices) -> String {
    let mut out = String::from("matrix,row");
    for d in &m.dofs {
        out.push(',');
        out.push_str(&csv_field(d));
    }
    out.push('\n');
    for (name, matrix, _) in m.each() {
        for (i, dof) in m.dofs.iter().enumerate() {
            out.push_str(name);
            out.push(',');
            out.push_str(&csv_field(dof));
            for j in 0..matrix.ncols() {
                out.push(',');
                out.push_str(&number(matrix[(i, j)]));
            }
            out.push('\n');
        }
    }
    out
}

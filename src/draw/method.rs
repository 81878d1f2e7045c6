//! The paper's method step by step, as tables for the page's "Method" view: the solver's own
//! matrices with DOF (or mode) names on rows and columns (physics.md §§ 1–6).
//!
//! 1. `M = diag(m, m, J, …)`.
//! 2. For each spring s its three rows `B_s` of the adjacency matrix A (its x, y and rotation
//!    deformation in its own frame, per unit of each DOF) and its block `G_s = diag(k_x, k_y,
//!    k_r)`; its part `B_sᵀ G_s B_s` of K and the entries of K it touches.
//! 3. `K = AᵀGA = Σ_s B_sᵀ G_s B_s`; for each entry of K the springs that make it up.
//! 4. `C = αM + βK + C_d`, `C_d = Σ_d B_dᵀ G_d B_d` over the dashpots.
//! 5. The modal matrix Φ (mass-normalised shapes as columns), `M̂ = ΦᵀMΦ = I`,
//!    `K̂ = ΦᵀKΦ = diag(ω²)`, `Ĉ = ΦᵀCΦ` with `ζ_i = Ĉ_ii / (2ω_i)`. With dashpots Ĉ is not
//!    diagonal: its off-diagonal terms couple the modes, and [`MethodSteps::couplings`] says
//!    how much.
//! 6. At a frequency ω each mode's ratio `w_i = ω/ω_i`, magnification
//!    `1/|1 − w_i² + 2iζ_i w_i|`, phase lag `θ_i = atan2(2ζ_i w_i, 1 − w_i²)`, modal force
//!    `p_i = φ_iᵀF` and modal coordinate `q_i = p_i / (ω_i² − ω² + iωĈ_ii)`, beside the exact
//!    `ΦᵀM X` of the solver's response ([`modal_amplitudes`]).
//!
//! Cells come from [`Table::cell`]: engineering notation, exact zeros blank, and values
//! small beside the numbers they are read with greyed ([`super::format::Emphasis`]).

use nalgebra::DMatrix;

use super::format::{self, Cell, Emphasis};
use crate::model::{C64, Link, Model};
use crate::solver::assemble::LinkRows;
use crate::solver::{Assembly, Harmonic, Method, Modes};

/// A diagonal entry below this fraction of the table's largest diagonal is taken at that
/// floor when it serves as a reference: a DOF held only through `cos 90° ≈ 6e-17` has a
/// rounding-sized diagonal, beside which its rounding-sized couplings would look large.
const DIAGONAL_FLOOR: f64 = 1e-20;

/// What a cell's size is judged against, to grey the small ones.
#[derive(Clone, Debug, PartialEq)]
pub enum Scale {
    /// The table's largest magnitude.
    Whole,
    /// The largest magnitude of the cell's row (rows of A: each in its own unit).
    Rows,
    /// `√(|a_ii a_jj|)` for a symmetric matrix (M, K, C, the modal matrices): unit-free,
    /// so a light body's small numbers beside a heavy one's are not greyed. Diagonal entries
    /// are judged against themselves (floored at [`DIAGONAL_FLOOR`] of the largest).
    Symmetric,
    /// The largest magnitude of the cell's column (Φ: each mode's largest motion, so a
    /// column reads as a shape and what barely moves in it is greyed).
    Columns,
}

/// A matrix with named rows and columns.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    pub title: String,
    pub row_names: Vec<String>,
    pub column_names: Vec<String>,
    pub values: DMatrix<f64>,
    pub scale: Scale,
}

impl Table {
    pub fn new(
        title: impl Into<String>,
        row_names: Vec<String>,
        column_names: Vec<String>,
        values: DMatrix<f64>,
        scale: Scale,
    ) -> Table {
        debug_assert_eq!(row_names.len(), values.nrows());
        debug_assert_eq!(column_names.len(), values.ncols());
        Table {
            title: title.into(),
            row_names,
            column_names,
            values,
            scale,
        }
    }

    /// What cell (i, j) is judged against.
    pub fn reference(&self, i: usize, j: usize) -> f64 {
        let v = &self.values;
        match &self.scale {
            Scale::Whole => v.amax(),
            Scale::Rows => v.row(i).amax(),
            Scale::Columns => v.column(j).amax(),
            Scale::Symmetric => {
                let largest = (0..v.nrows().min(v.ncols()))
                    .map(|k| v[(k, k)].abs())
                    .fold(0.0, f64::max);
                if largest == 0.0 {
                    return v.amax();
                }
                let d = |k: usize| v[(k, k)].abs().max(DIAGONAL_FLOOR * largest);
                if i == j { d(i) } else { (d(i) * d(j)).sqrt() }
            }
        }
    }

    pub fn emphasis(&self, i: usize, j: usize) -> Emphasis {
        format::emphasis(self.values[(i, j)], self.reference(i, j))
    }

    /// The text of cell (i, j) and how to show it.
    pub fn cell(&self, i: usize, j: usize) -> Cell {
        format::cell(self.values[(i, j)], self.reference(i, j))
    }
}

/// The names of a link's three rows of A and G: `id.x`, `id.y`, `id.r` in its own frame
/// (`id.axial` for the first row of a turned coil), as `damperlab matrices` names them.
pub fn link_row_names(link: &Link) -> [String; 3] {
    let first = if link.values[1] == 0.0 && link.values[2] == 0.0 && link.angle != 0.0 {
        "axial"
    } else {
        "x"
    };
    [
        format!("{}.{first}", link.id),
        format!("{}.y", link.id),
        format!("{}.r", link.id),
    ]
}

/// Step 2 for one spring (or dashpot).
#[derive(Clone, Debug, PartialEq)]
pub struct LinkStep {
    pub id: String,
    /// The DOFs it touches (those of its two bodies), ascending.
    pub dofs: Vec<usize>,
    /// Its three rows of A over all DOFs (3 × n).
    pub a: Table,
    /// Its block of G: `diag(k_x, k_y, k_r)` (or the dashpot's `c_x, c_y, c_r`).
    pub g: Table,
    /// Its part of K (or of C_d): `(i, j, value)` for every entry it adds a nonzero value
    /// to, in row-major order.
    pub part: Vec<(usize, usize, f64)>,
}

impl LinkStep {
    fn new(link: &Link, rows: &LinkRows, dof_names: &[String], what: &str) -> LinkStep {
        let names = link_row_names(link);
        let mut a = DMatrix::zeros(3, dof_names.len());
        for r in 0..3 {
            for (k, &i) in rows.dofs.iter().enumerate() {
                a[(r, i)] += rows.rows[r][k];
            }
        }
        let g = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&rows.values));
        // Ascending and once each, by insertion: the page carries no sort for this (each
        // sort instantiated costs it kilobytes), and a link touches at most six DOFs.
        let mut dofs: Vec<usize> = Vec::with_capacity(rows.dofs.len());
        for &k in &rows.dofs {
            if let Err(at) = dofs.binary_search(&k) {
                dofs.insert(at, k);
            }
        }
        // The same sums, in the same order, as the assembly's `LinkRows::add_to`, entry by
        // entry in row-major order.
        let mut part: Vec<(usize, usize, f64)> = Vec::new();
        for &ia in &dofs {
            for &ib in &dofs {
                let mut total = 0.0;
                for (ka, _) in rows.dofs.iter().enumerate().filter(|e| *e.1 == ia) {
                    for (kb, _) in rows.dofs.iter().enumerate().filter(|e| *e.1 == ib) {
                        let mut sum = 0.0;
                        for r in 0..3 {
                            sum += rows.rows[r][ka] * rows.values[r] * rows.rows[r][kb];
                        }
                        total += sum;
                    }
                }
                if total != 0.0 {
                    part.push((ia, ib, total));
                }
            }
        }
        LinkStep {
            id: link.id.clone(),
            dofs,
            a: Table::new(
                format!("{what} {}: rows of A", link.id),
                names.to_vec(),
                dof_names.to_vec(),
                a,
                Scale::Rows,
            ),
            g: Table::new(
                format!("{what} {}: block of G", link.id),
                names.to_vec(),
                names.to_vec(),
                g,
                Scale::Symmetric,
            ),
            part,
        }
    }

    /// Its part `B_sᵀ G_s B_s` as a full n × n table.
    pub fn part_table(&self, dof_names: &[String]) -> Table {
        let n = dof_names.len();
        let mut m = DMatrix::zeros(n, n);
        for &(i, j, v) in &self.part {
            m[(i, j)] = v;
        }
        Table::new(
            format!("{}: Aₛᵀ Gₛ Aₛ", self.id),
            dof_names.to_vec(),
            dof_names.to_vec(),
            m,
            Scale::Symmetric,
        )
    }
}

/// One spring's contribution to one entry of K.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EntrySource {
    /// The spring (index into the model's springs).
    pub spring: usize,
    /// Its contribution; the contributions of all springs sum to the entry.
    pub value: f64,
    /// `value / K_ij`; `None` when the springs cancel (K_ij is zero, or below
    /// [`format::SMALL_RELATIVE`] of the contributions' sizes, so that a fraction would only
    /// magnify rounding): then the contributions alone say how it comes about.
    pub fraction: Option<f64>,
    /// Whether it is more than rounding beside the entry's reference (`√(K_ii K_jj)`);
    /// a coil at 90° adds `cos 90° ≈ 6e-17` of itself to its x couplings, and is not shown
    /// as making them up.
    pub significant: bool,
}

/// Damping of one mode as the modal matrices give it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModeStep {
    /// Natural frequency (Hz); 0 for a rigid-body mode.
    pub frequency_hz: f64,
    pub rigid: bool,
    /// `ζ_i = Ĉ_ii / (2 ω_i)`, the paper's formula (exact for Rayleigh damping, an estimate
    /// with dashpots); `None` for a rigid-body mode.
    pub zeta_diagonal: Option<f64>,
    /// The exact ζ of the solver (state-space eigenvalues with dashpots), when it has been
    /// computed ([`Modes::damping_is_exact`]) and the mode oscillates.
    pub zeta_exact: Option<f64>,
}

/// An off-diagonal term of Ĉ (dashpots only): it couples modes i and j.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModalCoupling {
    /// Mode indices (into [`Modes`]), `i < j`.
    pub i: usize,
    pub j: usize,
    /// `Ĉ_ij` (1/s per unit modal mass).
    pub value: f64,
    /// How much of a resonant mode's amplitude the term drives into the other:
    /// `max over e ∈ {i, j}` of `ω_e |Ĉ_ij| / |ω_o² − ω_e² + iω_e Ĉ_oo|` (o the other mode).
    /// `None` when that is unbounded (equal frequencies, no damping of their own).
    pub index: Option<f64>,
    /// `index ≥ SIGNIFICANT_COUPLING` (or unbounded): treating the modes as independent
    /// (the diagonal of Ĉ alone) misses this.
    pub significant: bool,
}

/// A coupling index at or above this is significant: at one mode's resonance the other mode
/// moves by more than 5 % of it.
pub const SIGNIFICANT_COUPLING: f64 = 0.05;

/// Every step of the method for one model.
#[derive(Clone, Debug, PartialEq)]
pub struct MethodSteps {
    pub dofs: Vec<String>,
    /// Mode column names, `φ1`, `φ2`, … (numbered from 1).
    pub mode_names: Vec<String>,
    pub mass: Table,
    pub springs: Vec<LinkStep>,
    /// The whole adjacency matrix A: three rows per spring in model order
    /// ([`MethodSteps::spring_rows_of_a`]), as `damperlab matrices` prints it.
    pub adjacency: Table,
    /// The diagonal of G as one column, rows named as A's.
    pub stiffnesses: Table,
    /// K = AᵀGA as assembled.
    pub stiffness: Table,
    pub dashpots: Vec<LinkStep>,
    pub alpha: f64,
    pub beta: f64,
    /// αM.
    pub rayleigh_mass: Table,
    /// βK.
    pub rayleigh_stiffness: Table,
    /// C_d = Σ A_dᵀ G_d A_d.
    pub dashpot_damping: Table,
    /// C = αM + βK + C_d as assembled.
    pub damping: Table,
    /// Φ, mass-normalised shapes as columns (rows: DOFs, columns: modes).
    pub shapes: Table,
    /// ΦᵀMΦ (= I).
    pub modal_mass: Table,
    /// ΦᵀKΦ (= diag ω²).
    pub modal_stiffness: Table,
    /// ΦᵀCΦ.
    pub modal_damping: Table,
    pub modes: Vec<ModeStep>,
    /// The off-diagonal terms of Ĉ that dashpots make (none with Rayleigh damping, where Ĉ
    /// is diagonal and the computed off-diagonal entries are rounding), largest index first.
    pub couplings: Vec<ModalCoupling>,
}

impl MethodSteps {
    /// The tables of every step, from the solver's assembly and modes.
    pub fn new(model: &Model, asm: &Assembly, modes: &Modes) -> MethodSteps {
        let dofs = asm.dofs.names();
        let mode_names: Vec<String> = (1..=modes.len()).map(|i| format!("φ{i}")).collect();
        let square = |title: &str, m: DMatrix<f64>| {
            Table::new(title, dofs.clone(), dofs.clone(), m, Scale::Symmetric)
        };
        let modal = |title: &str, m: DMatrix<f64>| {
            Table::new(
                title,
                mode_names.clone(),
                mode_names.clone(),
                m,
                Scale::Symmetric,
            )
        };
        let m = asm.mass_matrix();
        let springs: Vec<LinkStep> = model
            .springs
            .iter()
            .zip(&asm.spring_rows)
            .map(|(l, r)| LinkStep::new(l, r, &dofs, "spring"))
            .collect();
        let dashpots: Vec<LinkStep> = model
            .dashpots
            .iter()
            .zip(&asm.dashpot_rows)
            .map(|(l, r)| LinkStep::new(l, r, &dofs, "dashpot"))
            .collect();
        let (a, g) = Assembly::adjacency(&asm.spring_rows, dofs.len());
        let a_rows: Vec<String> = model.springs.iter().flat_map(link_row_names).collect();
        let phi = &modes.shapes;
        let m_hat = phi.transpose() * &m * phi;
        let k_hat = phi.transpose() * &asm.stiffness * phi;
        let c_hat = phi.transpose() * &asm.damping * phi;
        let mode_steps: Vec<ModeStep> = (0..modes.len())
            .map(|i| {
                let rigid = modes.rigid[i];
                ModeStep {
                    frequency_hz: modes.frequency_hz(i),
                    rigid,
                    zeta_diagonal: (!rigid).then(|| c_hat[(i, i)] / (2.0 * modes.omega[i])),
                    zeta_exact: if modes.damping_is_exact() {
                        modes.damping[i].ratio
                    } else {
                        None
                    },
                }
            })
            .collect();
        let couplings = if asm.is_proportional() {
            Vec::new()
        } else {
            couplings(asm, modes, &c_hat)
        };
        MethodSteps {
            mode_names: mode_names.clone(),
            mass: square("M", m),
            springs,
            adjacency: Table::new("A", a_rows.clone(), dofs.clone(), a, Scale::Rows),
            stiffnesses: Table::new(
                "G (diagonal)",
                a_rows,
                vec!["G".to_owned()],
                DMatrix::from_column_slice(g.len(), 1, g.as_slice()),
                Scale::Rows,
            ),
            stiffness: square("K = AᵀGA", asm.stiffness.clone()),
            dashpots,
            alpha: asm.alpha,
            beta: asm.beta,
            rayleigh_mass: square("αM", asm.mass_matrix() * asm.alpha),
            rayleigh_stiffness: square("βK", &asm.stiffness * asm.beta),
            dashpot_damping: square("C_d = A_dᵀG_dA_d", asm.dashpots.clone()),
            damping: square("C = αM + βK + C_d", asm.damping.clone()),
            shapes: Table::new(
                "Φ (mass-normalised mode shapes)",
                dofs.clone(),
                mode_names.clone(),
                phi.clone(),
                Scale::Columns,
            ),
            modal_mass: modal("M̂ = ΦᵀMΦ", m_hat),
            modal_stiffness: modal("K̂ = ΦᵀKΦ", k_hat),
            modal_damping: modal("Ĉ = ΦᵀCΦ", c_hat),
            modes: mode_steps,
            couplings,
            dofs,
        }
    }

    /// The entries of K spring s makes up (more than rounding), as `(row, column)`.
    pub fn spring_entries(&self, s: usize) -> Vec<(usize, usize)> {
        self.springs[s]
            .part
            .iter()
            .filter(|&&(i, j, v)| self.significant(i, j, v))
            .map(|&(i, j, _)| (i, j))
            .collect()
    }

    /// Spring s's rows in [`MethodSteps::adjacency`] and [`MethodSteps::stiffnesses`].
    pub fn spring_rows_of_a(&self, s: usize) -> std::ops::Range<usize> {
        3 * s..3 * s + 3
    }

    /// The springs that make up entry (i, j) of K, in model order; their values sum to it.
    pub fn entry_sources(&self, i: usize, j: usize) -> Vec<EntrySource> {
        let total = self.stiffness.values[(i, j)];
        let parts: Vec<(usize, f64)> = self
            .springs
            .iter()
            .enumerate()
            .filter_map(|(s, step)| {
                let e = step.part.iter().find(|e| (e.0, e.1) == (i, j))?;
                Some((s, e.2))
            })
            .collect();
        let size: f64 = parts.iter().map(|p| p.1.abs()).sum();
        let cancels = format::emphasis(total, size) != Emphasis::Normal;
        parts
            .into_iter()
            .map(|(spring, value)| EntrySource {
                spring,
                value,
                fraction: (!cancels).then(|| value / total),
                significant: self.significant(i, j, value),
            })
            .collect()
    }

    fn significant(&self, i: usize, j: usize, value: f64) -> bool {
        format::emphasis(value, self.stiffness.reference(i, j)) == Emphasis::Normal
    }

    /// Whether some dashpot couples the modes noticeably (see [`ModalCoupling`]).
    pub fn modes_couple(&self) -> bool {
        self.couplings.iter().any(|c| c.significant)
    }
}

/// The off-diagonal terms of Ĉ from the dashpots and their coupling index.
fn couplings(asm: &Assembly, modes: &Modes, c_hat: &DMatrix<f64>) -> Vec<ModalCoupling> {
    let phi = &modes.shapes;
    // The dashpots' part alone: the Rayleigh part of Ĉ is diagonal in exact arithmetic.
    let cd_hat = phi.transpose() * &asm.dashpots * phi;
    let largest = cd_hat.amax();
    let n = modes.len();
    let mut list = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            let value = c_hat[(i, j)];
            if largest == 0.0 || cd_hat[(i, j)].abs() <= 1e-12 * largest {
                continue;
            }
            let leak = |e: usize, o: usize| -> Option<f64> {
                let (we, wo) = (modes.omega[e], modes.omega[o]);
                let d = C64::new(wo * wo - we * we, we * c_hat[(o, o)]).norm();
                let driven = we * value.abs();
                if d > 0.0 {
                    Some(driven / d)
                } else if driven == 0.0 {
                    Some(0.0)
                } else {
                    None
                }
            };
            let index = match (leak(i, j), leak(j, i)) {
                (Some(a), Some(b)) => Some(a.max(b)),
                _ => None,
            };
            list.push(ModalCoupling {
                i,
                j,
                value,
                index,
                significant: index.is_none_or(|x| x >= SIGNIFICANT_COUPLING),
            });
        }
    }
    crate::sort::by_key(&mut list, |c| -c.index.unwrap_or(f64::INFINITY));
    list
}

/// Step 6 for one mode at one frequency.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModalAmplitude {
    /// `w = ω/ω_i`; `None` for a rigid-body mode.
    pub ratio: Option<f64>,
    /// `1/|1 − w² + 2iζw|` with `ζ = Ĉ_ii/(2ω_i)`; `None` for a rigid-body mode, or exactly at
    /// an undamped resonance.
    pub magnification: Option<f64>,
    /// `θ = atan2(2ζw, 1 − w²)` in degrees (0 to 180): how far `q_i` lags `p_i`; `None` for
    /// a rigid-body mode or exactly at an undamped resonance.
    pub phase_lag_deg: Option<f64>,
    /// `p_i = φ_iᵀ F(ω)`, the modal force of the model's harmonic loads.
    pub force: C64,
    /// `q_i = p_i / (ω_i² − ω² + iωĈ_ii)`, the paper's decoupled modal coordinate; `None`
    /// where that is unbounded (an excited undamped mode at its frequency).
    pub coordinate: Option<C64>,
    /// `(ΦᵀM X)_i` from the solver's response X: equal to `coordinate` with Rayleigh damping,
    /// different where dashpots couple the modes; `None` where unbounded.
    pub exact: Option<C64>,
}

/// Each mode's amplitude and phase at `frequency_hz` for the model's harmonic loads.
pub fn modal_amplitudes(
    model: &Model,
    asm: &Assembly,
    modes: &Modes,
    frequency_hz: f64,
) -> Vec<ModalAmplitude> {
    let omega = frequency_hz * std::f64::consts::TAU;
    let f = asm.harmonic_forces(model).at(omega);
    let solution = Harmonic::new(asm, modes, Method::Auto).solve(omega, &f);
    let phi = &modes.shapes;
    let p_scale: f64 = (0..modes.len())
        .map(|i| {
            phi.column(i)
                .iter()
                .zip(f.iter())
                .map(|(a, b)| b * *a)
                .sum::<C64>()
                .norm()
        })
        .sum();
    (0..modes.len())
        .map(|i| {
            let force: C64 = phi
                .column(i)
                .iter()
                .zip(f.iter())
                .map(|(a, b)| b * *a)
                .sum();
            let wi = modes.omega[i];
            let c = modes.modal_damping[i];
            let z = C64::new(wi * wi - omega * omega, omega * c);
            let on_pole = z.norm() <= 1e-12 * (wi * wi).max(omega * omega);
            let coordinate = if on_pole {
                (force.norm() <= 1e-10 * p_scale).then_some(C64::new(0.0, 0.0))
            } else {
                Some(force / z)
            };
            let (ratio, magnification, phase_lag_deg) = if modes.rigid[i] {
                (None, None, None)
            } else {
                let w = omega / wi;
                let zeta = c / (2.0 * wi);
                let d = C64::new(1.0 - w * w, 2.0 * zeta * w);
                // Exactly on an undamped resonance the amplitude is unbounded and the phase
                // undefined (it jumps from 0 to 180°).
                let bounded = d.norm() > 0.0;
                (
                    Some(w),
                    bounded.then(|| 1.0 / d.norm()),
                    bounded.then(|| d.im.atan2(d.re).to_degrees()),
                )
            };
            let exact = if solution.singular || solution.resonant_modes.contains(&i) {
                None
            } else {
                Some(
                    (0..asm.len())
                        .map(|k| solution.x[k] * (phi[(k, i)] * asm.mass[k]))
                        .sum(),
                )
            };
            ModalAmplitude {
                ratio,
                magnification,
                phase_lag_deg,
                force,
                coordinate,
                exact,
            }
        })
        .collect()
}

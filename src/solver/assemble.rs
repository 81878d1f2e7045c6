//! Assembly of the equation of motion `M ẍ + C ẋ + K x = f(t)` (physics.md §§ 1–4).
//!
//! Degrees of freedom: each body j has `q_j = [u_j, v_j, θ_j]` (x, y, counter-clockwise
//! rotation of its centre of mass); a guided body keeps only the motions its guide allows,
//! along the guide's axes, so `q_j = E_j x_j` with `E_j` the guide's basis (3 × free).
//! Ground has no DOF.
//!
//! A point P of body j moves by `d_j(P) = T_j(P) q_j`, `T = [[1, 0, −r_y], [0, 1, r_x], [0, 0, 1]]`,
//! `r = P − c_j`. A link (spring or dashpot) from body a to body b at P with frame angle φ
//! deforms by `ε = Q(φ) [d_b(P) − d_a(P)]`; its 3 rows of the adjacency matrix are
//! `Q(φ) [−T_a(P) E_a | T_b(P) E_b]`, and with `G = blockdiag(diag(kx, ky, kr))`,
//! `K = Aᵀ G A`, `C_d = A_dᵀ G_c A_d`, `C = α M + β K + C_d`, `M = diag(m, m, J, …)`.
//! K is assembled link by link (each touches at most six DOFs); the dense A and G are built
//! only when asked for, for the matrices view, and a test holds `K = AᵀGA`.

use nalgebra::{DMatrix, DVector};

use crate::model::{Axis, Body, C64, End, Link, LoadSpec, Model, Probe};

/// One degree of freedom of the reduced system.
#[derive(Clone, Debug, PartialEq)]
pub struct Dof {
    pub body: usize,
    /// The motion, along the body's guide frame (the global frame unless the guide is turned).
    pub axis: Axis,
    /// `block.x`, `block.y`, `block.rz`; `tmd.x'` when the guide frame is turned.
    pub name: String,
}

/// The numbering of the DOFs and each body's guide basis `E_j`.
#[derive(Clone, Debug, PartialEq)]
pub struct DofMap {
    pub dofs: Vec<Dof>,
    /// Index of each body's first DOF.
    first: Vec<usize>,
    /// Columns of `E_j`: the global `(u, v, θ)` of a unit value of each of the body's DOFs.
    basis: Vec<Vec<[f64; 3]>>,
}

impl DofMap {
    pub fn new(bodies: &[Body]) -> DofMap {
        let mut dofs = Vec::new();
        let mut first = Vec::with_capacity(bodies.len());
        let mut basis = Vec::with_capacity(bodies.len());
        for (j, b) in bodies.iter().enumerate() {
            first.push(dofs.len());
            let (s, c) = crate::model::sin_cos(b.guide_angle);
            let turned = b.guide_angle != 0.0;
            let mut columns = Vec::with_capacity(3);
            for axis in b.free_axes() {
                let (column, suffix) = match axis {
                    Axis::X => ([c, s, 0.0], if turned { "x'" } else { "x" }),
                    Axis::Y => ([-s, c, 0.0], if turned { "y'" } else { "y" }),
                    Axis::Rz => ([0.0, 0.0, 1.0], "rz"),
                };
                columns.push(column);
                dofs.push(Dof {
                    body: j,
                    axis,
                    name: format!("{}.{suffix}", b.id),
                });
            }
            basis.push(columns);
        }
        DofMap { dofs, first, basis }
    }

    pub fn len(&self) -> usize {
        self.dofs.len()
    }

    pub fn is_empty(&self) -> bool {
        self.dofs.is_empty()
    }

    pub fn names(&self) -> Vec<String> {
        self.dofs.iter().map(|d| d.name.clone()).collect()
    }

    /// The DOF indices of body j and the matching columns of `E_j`.
    pub fn body_dofs(&self, j: usize) -> impl Iterator<Item = (usize, [f64; 3])> + '_ {
        let first = self.first[j];
        self.basis[j]
            .iter()
            .enumerate()
            .map(move |(k, col)| (first + k, *col))
    }

    /// The global `(u, v, θ)` of body j for the DOF values `x`.
    pub fn body_motion<T>(&self, j: usize, x: &[T]) -> [T; 3]
    where
        T: Copy + std::ops::Add<Output = T> + std::ops::Mul<f64, Output = T> + Default,
    {
        let mut q = [T::default(); 3];
        for (i, col) in self.body_dofs(j) {
            for r in 0..3 {
                q[r] = q[r] + x[i] * col[r];
            }
        }
        q
    }

    /// `T_j(P) E_j`: the sparse 3-row map from DOFs to the motion (u, v, θ) of point `p` of body j.
    pub fn point_map(&self, bodies: &[Body], j: usize, p: [f64; 2]) -> Vec<(usize, [f64; 3])> {
        let c = bodies[j].centre;
        let (rx, ry) = (p[0] - c[0], p[1] - c[1]);
        self.body_dofs(j)
            .map(|(i, e)| (i, [e[0] - ry * e[2], e[1] + rx * e[2], e[2]]))
            .collect()
    }

    /// The row vector mapping DOF values to one global axis of a probe point.
    pub fn probe_row(&self, bodies: &[Body], probe: &Probe) -> Vec<(usize, f64)> {
        self.point_map(bodies, probe.body, probe.at)
            .into_iter()
            .map(|(i, t)| (i, t[probe.axis.index()]))
            .filter(|&(_, v)| v != 0.0)
            .collect()
    }
}

/// The three rows of the adjacency matrix for one link, over the DOFs it touches.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkRows {
    pub dofs: Vec<usize>,
    /// `rows[r][k]`: deformation component r per unit of DOF `dofs[k]`.
    pub rows: [Vec<f64>; 3],
    /// The link's `kx, ky, kr` (or `cx, cy, cr`).
    pub values: [f64; 3],
}

impl LinkRows {
    fn new(map: &DofMap, bodies: &[Body], link: &Link) -> LinkRows {
        let (s, c) = crate::model::sin_cos(link.angle);
        let mut dofs = Vec::new();
        let mut rows: [Vec<f64>; 3] = Default::default();
        for (end, sign) in [(link.from, -1.0), (link.to, 1.0)] {
            let End::Body(j) = end else { continue };
            for (i, t) in map.point_map(bodies, j, link.at) {
                // Q(φ) t: the deformation in the link's frame.
                let q = [c * t[0] + s * t[1], -s * t[0] + c * t[1], t[2]];
                dofs.push(i);
                for r in 0..3 {
                    rows[r].push(sign * q[r]);
                }
            }
        }
        LinkRows {
            dofs,
            rows,
            values: link.values,
        }
    }

    /// Adds `Bᵀ diag(values) B` into `target`.
    fn add_to(&self, target: &mut DMatrix<f64>) {
        for (a, &ia) in self.dofs.iter().enumerate() {
            for (b, &ib) in self.dofs.iter().enumerate() {
                let mut sum = 0.0;
                for r in 0..3 {
                    sum += self.rows[r][a] * self.values[r] * self.rows[r][b];
                }
                target[(ia, ib)] += sum;
            }
        }
    }
}

/// The assembled system of a model.
#[derive(Clone, Debug)]
pub struct Assembly {
    pub dofs: DofMap,
    /// Diagonal of M (kg, kg·m²).
    pub mass: DVector<f64>,
    /// K (N/m, N, N·m/rad).
    pub stiffness: DMatrix<f64>,
    /// `C_d`, the dashpots' part of C.
    pub dashpots: DMatrix<f64>,
    /// `C = α M + β K + C_d`.
    pub damping: DMatrix<f64>,
    pub alpha: f64,
    pub beta: f64,
    pub spring_rows: Vec<LinkRows>,
    pub dashpot_rows: Vec<LinkRows>,
}

impl Assembly {
    pub fn new(model: &Model) -> Assembly {
        let dofs = DofMap::new(&model.bodies);
        let n = dofs.len();
        let mass = DVector::from_iterator(
            n,
            dofs.dofs.iter().map(|d| {
                let b = &model.bodies[d.body];
                if d.axis == Axis::Rz {
                    b.inertia
                } else {
                    b.mass
                }
            }),
        );
        let spring_rows: Vec<LinkRows> = model
            .springs
            .iter()
            .map(|l| LinkRows::new(&dofs, &model.bodies, l))
            .collect();
        let dashpot_rows: Vec<LinkRows> = model
            .dashpots
            .iter()
            .map(|l| LinkRows::new(&dofs, &model.bodies, l))
            .collect();
        let mut stiffness = DMatrix::zeros(n, n);
        for rows in &spring_rows {
            rows.add_to(&mut stiffness);
        }
        let mut dashpots = DMatrix::zeros(n, n);
        for rows in &dashpot_rows {
            rows.add_to(&mut dashpots);
        }
        let mut damping = &stiffness * model.beta + &dashpots;
        for i in 0..n {
            damping[(i, i)] += model.alpha * mass[i];
        }
        Assembly {
            dofs,
            mass,
            stiffness,
            dashpots,
            damping,
            alpha: model.alpha,
            beta: model.beta,
            spring_rows,
            dashpot_rows,
        }
    }

    pub fn len(&self) -> usize {
        self.dofs.len()
    }

    pub fn is_empty(&self) -> bool {
        self.dofs.is_empty()
    }

    /// The full mass matrix M.
    pub fn mass_matrix(&self) -> DMatrix<f64> {
        DMatrix::from_diagonal(&self.mass)
    }

    /// Whether C is Rayleigh (proportional) damping: no dashpot acts.
    pub fn is_proportional(&self) -> bool {
        self.dashpot_rows
            .iter()
            .all(|r| r.values.iter().all(|&c| c == 0.0))
    }

    /// The dense adjacency matrix (3 rows per link) and the diagonal of G.
    pub fn adjacency(rows: &[LinkRows], n: usize) -> (DMatrix<f64>, DVector<f64>) {
        let mut a = DMatrix::zeros(3 * rows.len(), n);
        let mut g = DVector::zeros(3 * rows.len());
        for (s, link) in rows.iter().enumerate() {
            for r in 0..3 {
                g[3 * s + r] = link.values[r];
                for (k, &i) in link.dofs.iter().enumerate() {
                    a[(3 * s + r, i)] += link.rows[r][k];
                }
            }
        }
        (a, g)
    }

    /// The generalized forces of the model's harmonic loads, split as
    /// `F(ω) = constant + ω² per_omega2` (unbalances grow with ω²).
    pub fn harmonic_forces(&self, model: &Model) -> Excitation {
        let n = self.len();
        let mut constant = DVector::from_element(n, C64::new(0.0, 0.0));
        let mut per_omega2 = constant.clone();
        for load in &model.loads {
            if let LoadSpec::Harmonic {
                amplitude,
                per_omega2: grows,
            } = &load.kind
            {
                let target = if *grows {
                    &mut per_omega2
                } else {
                    &mut constant
                };
                self.add_point_force(model, load.body, load.at, amplitude, target);
            }
        }
        Excitation {
            constant,
            per_omega2,
        }
    }

    /// Adds the generalized force `E_jᵀ T_j(P)ᵀ [Fx, Fy, Mz]` of a force at point `p` of body j.
    pub fn add_point_force(
        &self,
        model: &Model,
        j: usize,
        p: [f64; 2],
        force: &[C64; 3],
        target: &mut DVector<C64>,
    ) {
        for (i, t) in self.dofs.point_map(&model.bodies, j, p) {
            target[i] += force[0] * t[0] + force[1] * t[1] + force[2] * t[2];
        }
    }

    /// The output rows for probes, as a dense matrix (one row per probe).
    pub fn probe_matrix(&self, model: &Model, probes: &[Probe]) -> DMatrix<f64> {
        let mut rows = DMatrix::zeros(probes.len(), self.len());
        for (r, probe) in probes.iter().enumerate() {
            for (i, v) in self.dofs.probe_row(&model.bodies, probe) {
                rows[(r, i)] = v;
            }
        }
        rows
    }
}

/// Generalized harmonic force `F(ω) = constant + ω² · per_omega2`.
#[derive(Clone, Debug, PartialEq)]
pub struct Excitation {
    pub constant: DVector<C64>,
    pub per_omega2: DVector<C64>,
}

impl Excitation {
    pub fn at(&self, omega: f64) -> DVector<C64> {
        &self.constant + &self.per_omega2 * C64::new(omega * omega, 0.0)
    }

    pub fn is_zero(&self) -> bool {
        self.constant
            .iter()
            .chain(self.per_omega2.iter())
            .all(|c| c.norm() == 0.0)
    }
}

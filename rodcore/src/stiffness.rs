//! The stiffness of an equilibrium at its ends: how the loads the supports
//! apply change with the prescribed end displacements and small end rotations.
//!
//! The twelve end components are P0's `x, y, z, rx, ry, rz` then PL's, each
//! along its end's axes (the inertial axes, or the end frame's). A component is
//! *prescribed* when its condition is a displacement ([`Condition::Displacement`]);
//! only between prescribed components is the stiffness defined: a direction with
//! a prescribed load keeps that load while the prescribed ones move (its load
//! does not change and it has no displacement to perturb), and a spring
//! direction keeps its spring law. So the matrix is the stiffness condensed
//! onto the prescribed components.
//!
//! How: the Jacobian `J` of the model's own equations at the converged state
//! and full load is factored once; for each prescribed component `j` the
//! sensitivity `dx_j` of the state to its prescribed value solves
//! `J dx_j = -dR/dv_j` (the row is `g(x) - v_j`, so the right-hand side is the
//! unit vector of that row). The loads and the end motions are linearised
//! exactly along each `dx_j` ([`EndMotion::along`]).
//!
//! **The measure of small rotations.** A rotation row prescribes a component
//! of the rotation vector `Log(q ⊗ conj(q_ref))`, whose increments are not
//! small rotations of the end once the end has turned. The rotations reported
//! here are spins: the end attitude moves from `q` to `Exp(θ) ⊗ q`, `θ` the small
//! rotation about the end's axes applied to the equilibrium attitude, about the
//! end point. The end motions of the `dx_j` are measured in that measure
//! (`D`, translations and spins of the prescribed components) and the
//! stiffness is `L D⁻¹`, `L` the increments of the support loads: the same
//! matrix whatever row parametrises the rotation condition.
//!
//! Two matrices in that measure:
//! - [`Stiffness::tangent`], `dF/du` and `dM/dθ`: the increments of the support
//!   force and moment (about the end point) per unit displacement and spin.
//!   With a moment `M` at the end it is not symmetric even for conservative
//!   loads: its antisymmetric part in the end's own rotation block is
//!   `-½ [M]×`.
//! - [`Stiffness::matrix`], the Hessian of the energy (strain energy plus the
//!   potential of the loads, minimised over the interior) in the coordinates
//!   `(r_end, θ)` with the attitude `Exp(θ) ⊗ q`: the gradient in `θ` is
//!   `J_l(θ)ᵀ M = M + ½ M × θ + O(θ²)`, so the Hessian is the tangent plus
//!   `½ [M]×` (entry `(i, j)`: `½ a_i · (M × a_j)`) in each end's rotation
//!   block, and equal to it elsewhere. For conservative loads
//!   ([`Model::non_conservative`] is `None`) the rod's is symmetric; the
//!   discrete equations are collocation, not an energy's stationarity, so
//!   the exact Jacobian's is symmetric to the scheme's order (`h²` midpoint,
//!   `h⁴` hermite4, `h⁶` hermite6; `tests/stiffness.rs`). Its measured
//!   asymmetry is [`Stiffness::asymmetry`].
//!
//! The condensation of a partly restrained end's rotations (a hinge) holds the
//! free components' loads, not the energy's gradient in them: for an end with
//! a free rotation and a nonzero moment about a prescribed axis the matrix is
//! then not the energy's Hessian and need not be symmetric. Where every
//! rotation of an end is prescribed, or its moment vanishes (a pinned end), it
//! is.
//!
//! Units: entry `(i, j)` is a force or moment per displacement or rotation:
//! N/m (force per displacement), N/rad (force per rotation), N (moment per
//! displacement, N m/m), N m/rad (moment per rotation).

use std::fmt;

use crate::assembly::System;
use crate::ends::{Condition, End};
use crate::kernel::KernelSet;
use crate::layout::NODE_UNKNOWNS;
use crate::model::Model;
use crate::model::Quantity;
use crate::newton::banded::BandedSolver;
use crate::newton::linear::{LinearError, LinearSolver};
use crate::quat;

/// End components: P0's six, then PL's.
pub const COMPONENTS: usize = 12;

/// The names of the twelve end components, in the order of the matrices.
pub const COMPONENT_NAMES: [&str; COMPONENTS] = [
    "p0.x", "p0.y", "p0.z", "p0.rx", "p0.ry", "p0.rz", "pl.x", "pl.y", "pl.z", "pl.rx", "pl.ry",
    "pl.rz",
];

/// The SI unit of entry `(row, column)`: the row's load per the column's
/// displacement or rotation.
pub fn unit(row: usize, column: usize) -> &'static str {
    match (row % 6 >= 3, column % 6 >= 3) {
        (false, false) => "N/m",
        (false, true) => "N/rad",
        (true, false) => "N",
        (true, true) => "N m/rad",
    }
}

/// Why the stiffness could not be computed.
#[derive(Clone, Debug, PartialEq)]
pub enum StiffnessError {
    /// The Jacobian at the state is singular (a critical point, or a free
    /// mode): the end loads do not depend smoothly on the end values there.
    Singular(LinearError),
    /// The prescribed rotations of `end` do not determine its small rotations
    /// independently at this state (their spins are linearly dependent).
    DependentRotations {
        /// The end whose prescribed components are dependent.
        end: End,
    },
    /// The state is not one of the model's layout.
    State {
        /// The state's length.
        got: usize,
        /// The model's unknowns.
        expected: usize,
    },
}

impl fmt::Display for StiffnessError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StiffnessError::Singular(e) => write!(
                f,
                "stiffness: the Jacobian at the equilibrium is singular ({e:?}): a critical \
                 point or a free mode, where the end loads are not differentiable in the end \
                 values"
            ),
            StiffnessError::DependentRotations { end } => write!(
                f,
                "stiffness: the prescribed components at {end:?} do not fix independent small \
                 rotations at this state"
            ),
            StiffnessError::State { got, expected } => write!(
                f,
                "stiffness: a state of {got} unknowns for a model of {expected}"
            ),
        }
    }
}

impl std::error::Error for StiffnessError {}

/// The stiffness of an equilibrium at its ends (see the module's description
/// for the measure and the units).
#[derive(Clone, Debug, PartialEq)]
pub struct Stiffness {
    prescribed: [bool; COMPONENTS],
    tangent: [[f64; COMPONENTS]; COMPONENTS],
    matrix: [[f64; COMPONENTS]; COMPONENTS],
    non_conservative: Option<&'static str>,
}

impl Stiffness {
    /// Whether component `i` ([`COMPONENT_NAMES`]) is a prescribed displacement
    /// or rotation: its row and column are defined.
    pub fn prescribed(&self, i: usize) -> bool {
        self.prescribed[i]
    }

    /// The symmetric measure's entry `(i, j)`: the Hessian of the energy in
    /// `(r_end, θ)` ([`Stiffness`]); `None` unless both components are prescribed.
    pub fn matrix(&self, i: usize, j: usize) -> Option<f64> {
        (self.prescribed[i] && self.prescribed[j]).then(|| self.matrix[i][j])
    }

    /// The plain entry `(i, j)`: the increment of load `i` per unit
    /// displacement or spin `j`; `None` unless both are prescribed.
    pub fn tangent(&self, i: usize, j: usize) -> Option<f64> {
        (self.prescribed[i] && self.prescribed[j]).then(|| self.tangent[i][j])
    }

    /// The 12 × 12 of both ends ([`Stiffness::matrix`]), P0 first.
    pub fn both(&self) -> [[Option<f64>; COMPONENTS]; COMPONENTS] {
        std::array::from_fn(|i| std::array::from_fn(|j| self.matrix(i, j)))
    }

    /// The 6 × 6 of PL with P0's prescribed components held: the PL block of
    /// [`Stiffness::both`].
    pub fn pl(&self) -> [[Option<f64>; 6]; 6] {
        std::array::from_fn(|i| std::array::from_fn(|j| self.matrix(6 + i, 6 + j)))
    }

    /// `max |H_ij - H_ji| / max |H_ij|` over the defined entries of
    /// [`Stiffness::matrix`] (0 when none is defined): rounding for
    /// conservative loads.
    pub fn asymmetry(&self) -> f64 {
        let (mut diff, mut size) = (0.0f64, 0.0f64);
        for i in 0..COMPONENTS {
            for j in 0..COMPONENTS {
                if let (Some(a), Some(b)) = (self.matrix(i, j), self.matrix(j, i)) {
                    diff = diff.max((a - b).abs());
                    size = size.max(a.abs());
                }
            }
        }
        if size > 0.0 { diff / size } else { 0.0 }
    }

    /// The load that keeps [`Stiffness::matrix`] from being an energy's
    /// Hessian ([`Model::non_conservative`]), `None` when the loads are
    /// conservative and the matrix is symmetric.
    pub fn non_conservative(&self) -> Option<&'static str> {
        self.non_conservative
    }
}

/// The first-order change of an end's pose and support loads along a state
/// increment, in inertial axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EndMotion {
    /// Displacement of the end point (m).
    pub translation: [f64; 3],
    /// Spin of the end attitude `q / |q|`, `2 vec(dq ⊗ conj(q)) / |q|²` (rad).
    pub spin: [f64; 3],
    /// Increment of the force the support applies (N).
    pub force: [f64; 3],
    /// Increment of the moment the support applies about the end point (N m).
    pub moment: [f64; 3],
}

impl EndMotion {
    /// The increments at `end` of `model`'s state `x` along `dx`: exact first
    /// derivatives of [`crate::values::EndValues::of`] and of the end pose.
    pub fn along(model: &Model, x: &[f64], dx: &[f64], end: End) -> EndMotion {
        let layout = model.layout;
        let (node, side) = match end {
            End::P0 => (0, -1.0),
            End::PL => (layout.elements, 1.0),
        };
        let o = layout.node_offset(node);
        let s = &x[o..o + NODE_UNKNOWNS];
        let d = &dx[o..o + NODE_UNKNOWNS];
        let q = [s[3], s[4], s[5], s[6]];
        let dq = [d[3], d[4], d[5], d[6]];
        let big_q = [s[7], s[8], s[9], s[10]];
        let dbig_q = [d[7], d[8], d[9], d[10]];
        // The moment `m = q ⊗ m_b ⊗ conj(q)`, `m_b = K (2 vec(conj(q) ⊗ Q) - w0)`
        // (`values::moment`), differentiated as written: exact for any `q`.
        let e = if node == 0 { 0 } else { node - 1 };
        let w0 = model.intrinsic_curvature(e.min(model.rod.elements() - 1));
        let k = model
            .rod
            .section(e.min(model.rod.elements() - 1))
            .as_array();
        let p = quat::mul(quat::conj(q), big_q);
        let dp = add4(
            quat::mul(quat::conj(dq), big_q),
            quat::mul(quat::conj(q), dbig_q),
        );
        let mb = [
            0.0,
            k[0] * (2.0 * p[1] - w0[0]),
            k[1] * (2.0 * p[2] - w0[1]),
            k[2] * (2.0 * p[3] - w0[2]),
        ];
        let dmb = [
            0.0,
            2.0 * k[0] * dp[1],
            2.0 * k[1] * dp[2],
            2.0 * k[2] * dp[3],
        ];
        let qc = quat::conj(q);
        let dm = add4(
            add4(
                quat::mul(quat::mul(dq, mb), qc),
                quat::mul(quat::mul(q, mb), quat::conj(dq)),
            ),
            quat::mul(quat::mul(q, dmb), qc),
        );
        // The spin of the attitude `q / |q|`: `|q|` is 1 only to the
        // scheme's order at PL in a Hermite model.
        let spin = quat::mul(dq, qc);
        let q2: f64 = q.iter().map(|v| v * v).sum();
        let f = 2.0 / q2;
        EndMotion {
            translation: [d[0], d[1], d[2]],
            spin: [f * spin[1], f * spin[2], f * spin[3]],
            force: [side * d[11], side * d[12], side * d[13]],
            moment: [side * dm[1], side * dm[2], side * dm[3]],
        }
    }

    /// The displacement (`d < 3`) or spin component along `axis`.
    fn motion(&self, d: usize, axis: [f64; 3]) -> f64 {
        dot(if d < 3 { self.translation } else { self.spin }, axis)
    }

    /// The force (`d < 3`) or moment component along `axis`.
    fn load(&self, d: usize, axis: [f64; 3]) -> f64 {
        dot(if d < 3 { self.force } else { self.moment }, axis)
    }
}

/// The stiffness of `model`'s equilibrium `x` at its ends, from the exact
/// Jacobian of `set`'s kernels at full load, factored once.
pub fn stiffness(
    model: &Model,
    x: &[f64],
    set: &dyn KernelSet,
) -> Result<Stiffness, StiffnessError> {
    let mut system = System::new(model.clone(), set);
    stiffness_on(&mut system, None, x)
}

/// [`stiffness`] of `system`'s model at `x`, assembled by `system` and
/// factored by `banded` when given (a banded solver analysed for `system`'s
/// pattern, as [`crate::newton::Newton`] holds one: its factors are
/// overwritten), else by a banded solver analysed here. The Jacobian is
/// assembled and factored at `x` whatever the solver held before, so the
/// answer is [`stiffness`]'s, bit for bit (`tests/stiffness.rs`); what the
/// caller saves is the system's and the band's derivation.
pub(crate) fn stiffness_on(
    system: &mut System,
    banded: Option<&mut BandedSolver>,
    x: &[f64],
) -> Result<Stiffness, StiffnessError> {
    let n = system.unknowns();
    if x.len() != n {
        return Err(StiffnessError::State {
            got: x.len(),
            expected: n,
        });
    }
    // The scaled Jacobian `R⁻¹ J C` (the scales keep its pivots O(1)).
    let mut lu = Factored::at(system, banded, x)?;
    let system = &*system;
    let model = system.model();

    let specs = [&model.ends.p0, &model.ends.pl];
    let axis = |c: usize| specs[c / 6].axes[c % 3];
    let end_of = |c: usize| if c < 6 { End::P0 } else { End::PL };
    // The prescribed components and the global row of each.
    let mut prescribed = [false; COMPONENTS];
    let mut rows = [usize::MAX; COMPONENTS];
    for (i, row) in model.end_rows().enumerate() {
        let Some(d) = row.direction else {
            continue;
        };
        if !matches!(row.quantity, Quantity::Position | Quantity::Rotation) {
            continue;
        }
        let c = if row.end == End::P0 { d } else { 6 + d };
        debug_assert!(matches!(
            specs[c / 6].conditions[d],
            Condition::Displacement(_)
        ));
        prescribed[c] = true;
        // The row's right-hand side moves the condition off the state; how the
        // row parametrises it (a rotation-vector component, or
        // `vec(q ⊗ conj(q_ref)) · a` for a zero) does not matter, since the
        // motions it causes are measured (`D`) and divided out.
        rows[c] = system.end_row(i);
    }
    let active: Vec<usize> = (0..COMPONENTS).filter(|&c| prescribed[c]).collect();
    let m = active.len();
    // D: the prescribed motions of each sensitivity; L: the load increments.
    let mut motion = vec![vec![0.0; m]; m];
    let mut load = vec![vec![0.0; m]; m];
    let mut rhs = vec![0.0; n];
    for (j, &cj) in active.iter().enumerate() {
        rhs.fill(0.0);
        let r = rows[cj];
        rhs[r] = 1.0 / system.row_scale()[r];
        lu.solve(&mut rhs);
        for (v, s) in rhs.iter_mut().zip(system.col_scale()) {
            *v *= s;
        }
        let ends = [
            EndMotion::along(model, x, &rhs, End::P0),
            EndMotion::along(model, x, &rhs, End::PL),
        ];
        for (i, &ci) in active.iter().enumerate() {
            let e = &ends[ci / 6];
            motion[i][j] = e.motion(ci % 6, axis(ci));
            load[i][j] = e.load(ci % 6, axis(ci));
        }
    }
    // K = L D⁻¹, i.e. Dᵀ Kᵀ = Lᵀ.
    let k = solve_right(&motion, &load).ok_or_else(|| {
        let end = active
            .iter()
            .find(|&&c| c % 6 >= 3)
            .map_or(End::P0, |&c| end_of(c));
        StiffnessError::DependentRotations { end }
    })?;
    let values = crate::values::EndValues::of(model, x);
    let mut tangent = [[0.0; COMPONENTS]; COMPONENTS];
    let mut matrix = [[0.0; COMPONENTS]; COMPONENTS];
    for (i, &ci) in active.iter().enumerate() {
        for (j, &cj) in active.iter().enumerate() {
            tangent[ci][cj] = k[i][j];
            let mut h = k[i][j];
            if ci / 6 == cj / 6 && ci % 6 >= 3 && cj % 6 >= 3 {
                let moment = values.moment[ci / 6];
                h += 0.5 * dot(axis(ci), cross(moment, axis(cj)));
            }
            matrix[ci][cj] = h;
        }
    }
    Ok(Stiffness {
        prescribed,
        tangent,
        matrix,
        non_conservative: model.non_conservative(),
    })
}

/// The scaled Jacobian factored as a Newton iteration factors it: the banded
/// solver, with faer's LU behind it where the pattern is not banded or the
/// band's windowed pivoting meets a pivot it calls zero (a matrix is singular
/// only when faer agrees, as in the solve).
enum Factored<'b> {
    Banded(Box<BandedSolver>),
    Given(&'b mut BandedSolver),
    Faer(Box<LinearSolver>),
}

impl<'b> Factored<'b> {
    /// The scaled Jacobian of `system` at `x` and full load, factored: by
    /// the banded LU, its rows assembled straight into its windows (the
    /// factors of the CSR values, bit for bit: `tests/panel_assembly.rs`),
    /// else (a pattern it refuses, a pivot it calls zero) by faer's LU of
    /// the CSR values. `given`, when there, is the banded solver to
    /// factor with (analysed for `system`'s pattern), instead of one
    /// analysed here.
    fn at(
        system: &mut System,
        given: Option<&'b mut BandedSolver>,
        x: &[f64],
    ) -> Result<Factored<'b>, StiffnessError> {
        let mut res = vec![0.0; system.unknowns()];
        match given {
            Some(b) => {
                if factor_banded(b, system, x, &mut res) {
                    return Ok(Factored::Given(b));
                }
            }
            None => {
                if let Ok(mut b) = system.banded_solver()
                    && factor_banded(&mut b, system, x, &mut res)
                {
                    return Ok(Factored::Banded(Box::new(b)));
                }
            }
        }
        let mut vals = vec![0.0; system.nnz()];
        system.evaluate(x, 1.0, &mut res, Some(&mut vals));
        let mut lu = LinearSolver::new(system.unknowns(), system.row_ptr(), system.col_idx())
            .map_err(StiffnessError::Singular)?;
        lu.factor(&vals).map_err(StiffnessError::Singular)?;
        Ok(Factored::Faer(Box::new(lu)))
    }

    fn solve(&mut self, rhs: &mut [f64]) {
        match self {
            Factored::Banded(b) => b.solve(rhs),
            Factored::Given(b) => b.solve(rhs),
            Factored::Faer(l) => l.solve(rhs),
        }
    }
}

/// Assembles `system`'s scaled Jacobian at `x` and full load straight into
/// `solver`'s windows, eliminating as it goes; `false` when the elimination
/// meets a pivot it calls zero.
fn factor_banded(
    solver: &mut BandedSolver,
    system: &mut System,
    x: &[f64],
    res: &mut [f64],
) -> bool {
    let mut sink = solver.assembly(true);
    system.evaluate_into(x, 1.0, res, &mut sink);
    sink.finish().is_ok()
}

/// `X` with `X D = L` (`D`, `L` square, row-major), by Gaussian elimination
/// with partial pivoting on `Dᵀ Xᵀ = Lᵀ`; `None` when `D` is singular to
/// rounding.
fn solve_right(d: &[Vec<f64>], l: &[Vec<f64>]) -> Option<Vec<Vec<f64>>> {
    let m = d.len();
    // a = Dᵀ, b = Lᵀ.
    let mut a: Vec<Vec<f64>> = (0..m).map(|i| (0..m).map(|j| d[j][i]).collect()).collect();
    let mut b: Vec<Vec<f64>> = (0..m).map(|i| (0..m).map(|j| l[j][i]).collect()).collect();
    let scale = a.iter().flatten().fold(0.0f64, |s, v| s.max(v.abs()));
    for c in 0..m {
        let p = (c..m).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[p][c].abs() <= 1e-12 * scale {
            return None;
        }
        a.swap(c, p);
        b.swap(c, p);
        for r in 0..m {
            if r != c {
                let f = a[r][c] / a[c][c];
                if f != 0.0 {
                    for k in 0..m {
                        a[r][k] -= f * a[c][k];
                        b[r][k] -= f * b[c][k];
                    }
                }
            }
        }
    }
    // Row c of a is now a[c][c] e_c: Xᵀ[c] = b[c] / a[c][c].
    Some(
        (0..m)
            .map(|i| (0..m).map(|j| b[j][i] / a[j][j]).collect())
            .collect(),
    )
}

fn add4(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3]]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

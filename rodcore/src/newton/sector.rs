//! The lateral sector of the Jacobian at an axisymmetric state: what counts
//! the crossings of a repeated eigenvalue.
//!
//! The sign of `det J` sees an odd number of real eigenvalues crossing zero.
//! A straight rod whose sections all have `A = B`, under loads along its
//! axis (an end force or torque, weight along the axis), is unchanged by a
//! turn about that axis: the equations are, once the turn of the cross
//! sections about their own tangent is undone (which the isotropic section
//! allows). The Jacobian then commutes with the turn `G` by a quarter
//! (rotation by 90 degrees about the axis `e` of positions, forces and the
//! attitude's left factor, the inverse turn of its right factor, and each
//! end row's component axes turned alike). Its unknowns and equations split
//! into the part `G` fixes (axial position and force, twist) and the planes
//! it turns (lateral position, force, bending rotation), and over the
//! complex numbers the turned planes carry the eigenvalue `i` of `G` on one
//! half-space and `-i` on its conjugate. `J` maps each of these three parts
//! into itself, so
//!
//! ```text
//! det J = det J_axial · det S · conj(det S),   S = J on the `+i` sector,
//! ```
//!
//! and a bending mode that buckles in every lateral direction is one
//! eigenvalue of the half-size complex matrix `S`, not two of `J`. `det J`
//! keeps its sign across it; `det S` passes through zero. `S` is complex, so
//! its determinant has a phase rather than a sign: measured on the
//! columns of `cli/tests/column.rs` and Greenhill's shaft, the phase stays on
//! one line through the origin along the symmetric path and turns by a half
//! turn where the pair crosses (the discrete equations come from an energy,
//! whose Hessian restricted to the sector is Hermitian). The crossing test is
//! therefore that the phase's product with the conjugate of the last
//! accepted point's has a negative real part.
//!
//! A state is taken as axisymmetric when every node lies on one line along
//! every node's tangent (to [`STRAIGHT_TOLERANCE`]) and the Jacobian
//! commutes with `G` to [`COMMUTE_TOLERANCE`] of each row's largest entry
//! (measured, so no list of admissible loads and end conditions has to be
//! kept in step with the model). Everywhere else eigenvalues cross zero
//! one at a time (the symmetry that would pair them is absent) and
//! `det J` counts them.

use crate::assembly::System;
use crate::ends::End;
use crate::kernel::EndRow;
use crate::layout::{node, rows};
use crate::model::{EndRowInstance, Model, RowAxis};
use crate::scheme::Scheme;
use nalgebra::Complex;

/// How far a node may lie from the line of node 0's tangent, relative to
/// the rod's length, and how far its tangent may turn from node 0's (rad),
/// for the state to count as straight.
pub const STRAIGHT_TOLERANCE: f64 = 1e-9;

/// How far the Jacobian may be from commuting with the quarter turn,
/// relative to the largest entry of each transformed row.
pub const COMMUTE_TOLERANCE: f64 = 1e-7;

/// The inertial axes, as the component axes of a position or force block.
const CARTESIAN: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// How a block of unknowns or of equations turns under the symmetry.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Turn {
    /// Unchanged (a closure, the gauge, a normalisation row).
    Scalar,
    /// Components along the given axes of a vector in inertial axes,
    /// turned about the symmetry axis.
    Inertial,
    /// Components along body axes, turned about body axis 3.
    Body,
    /// A quaternion (or its arc-length derivative): turned on the left
    /// about the symmetry axis and on the right, inversely, about body axis 3.
    Quaternion,
}

/// Indices (unknowns or equations) that turn together.
#[derive(Clone, Debug)]
struct Block {
    indices: Vec<usize>,
    turn: Turn,
    /// The component axes of `Inertial` and `Body` blocks, one per index.
    axes: Vec<[f64; 3]>,
    /// The attitude that relates the block's coordinates to inertial
    /// directions (quaternion and body blocks): a node's, or an element's
    /// mean of its two nodes'.
    attitude: Attitude,
    /// For end rows that measure the end's rotation from a reference
    /// attitude (`vec(q ⊗ conj(q_ref))`, or its logarithm for a rotational
    /// spring): the row's index among the model's end rows, which holds the
    /// reference.
    reference: Option<usize>,
}

/// Where a block's attitude comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Attitude {
    None,
    Node(usize),
    Element(usize),
}

impl Block {
    fn vector(start: usize) -> Block {
        Block {
            indices: (start..start + 3).collect(),
            turn: Turn::Inertial,
            axes: CARTESIAN.to_vec(),
            attitude: Attitude::None,
            reference: None,
        }
    }

    fn quaternion(start: usize, attitude: Attitude) -> Block {
        Block {
            indices: (start..start + 4).collect(),
            turn: Turn::Quaternion,
            axes: Vec::new(),
            attitude,
            reference: None,
        }
    }

    fn scalar(index: usize) -> Block {
        Block {
            indices: vec![index],
            turn: Turn::Scalar,
            axes: Vec::new(),
            attitude: Attitude::None,
            reference: None,
        }
    }

    /// The inertial direction `v` in the block's coordinates (`q` its
    /// attitude, or for a rotation row the end's rotation from its
    /// reference): its components along the axes, along the body axes,
    /// the quaternion of a small turn `v` applied to `q` (`[0, v] ⊗ q`), or
    /// for a rotation row the components of `vec([0, v] ⊗ q)`, how a small
    /// turn `v` of the end moves `vec(q ⊗ conj(q_ref))` (by `v` turned
    /// through half the end's twist).
    fn direction(&self, v: [f64; 3], q: [f64; 4]) -> [f64; 4] {
        let mut out = [0.0; 4];
        let along = |w: [f64; 3], out: &mut [f64; 4]| {
            for (o, a) in out.iter_mut().zip(&self.axes) {
                *o = dot3(*a, w);
            }
        };
        match self.turn {
            Turn::Scalar => {}
            Turn::Inertial if self.reference.is_some() => {
                let t = crate::quat::mul([0.0, v[0], v[1], v[2]], q);
                along([t[1], t[2], t[3]], &mut out);
            }
            Turn::Inertial => along(v, &mut out),
            Turn::Body => along(crate::quat::rotate_inverse(q, v), &mut out),
            Turn::Quaternion => out = crate::quat::mul([0.0, v[0], v[1], v[2]], q),
        }
        out
    }

    /// The block's quarter turn `G` (row-major, `k x k`) about `e`.
    fn quarter_turn(&self, e: [f64; 3]) -> [f64; 16] {
        let k = self.indices.len();
        let mut g = [0.0; 16];
        match self.turn {
            Turn::Scalar => g[0] = 1.0,
            Turn::Inertial | Turn::Body => {
                let about = if self.turn == Turn::Body {
                    [0.0, 0.0, 1.0]
                } else {
                    e
                };
                for (j, aj) in self.axes.iter().enumerate() {
                    let r = turn_vector(about, *aj);
                    for (i, ai) in self.axes.iter().enumerate() {
                        g[i * k + j] = dot3(*ai, r);
                    }
                }
            }
            Turn::Quaternion => {
                let s = std::f64::consts::FRAC_1_SQRT_2;
                let left = [s, s * e[0], s * e[1], s * e[2]];
                let right = [s, 0.0, 0.0, -s];
                for j in 0..4 {
                    let mut unit = [0.0; 4];
                    unit[j] = 1.0;
                    let image = crate::quat::mul(crate::quat::mul(left, unit), right);
                    for i in 0..4 {
                        g[i * 4 + j] = image[i];
                    }
                }
            }
        }
        g
    }
}

/// `v` turned by a quarter about the unit axis `e`.
fn turn_vector(e: [f64; 3], v: [f64; 3]) -> [f64; 3] {
    let c = crate::vec3::cross(e, v);
    let d = dot3(e, v);
    [d * e[0] + c[0], d * e[1] + c[1], d * e[2] + c[2]]
}

fn dot3(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// An orthonormal basis of a block's coordinates adapted to its quarter
/// turn about `e`: the vectors the turn fixes first, then the pair
/// `(p, G p)` with `p` the lateral inertial direction `a` in the block's
/// coordinates (`Block::direction`, attitude `q`). Taking `p` from one
/// inertial direction at every block, rather than from each block's own
/// coordinates, keeps the phase of each complex coordinate independent of
/// the twist of the attitudes: a twisted rod's sector determinant does not
/// turn with the twist of its nodes. `None` when the block's axes do not
/// span a subspace the turn keeps.
fn adapted_basis(block: &Block, e: [f64; 3], a: [f64; 3], q: [f64; 4]) -> Option<Basis> {
    let k = block.indices.len();
    if k > 4 {
        return None;
    }
    let mut vectors = [0.0; 16];
    match block.turn {
        Turn::Scalar => {
            vectors[0] = 1.0;
            return Some(Basis { vectors, fixed: 1 });
        }
        Turn::Quaternion => {
            // Written out: `q` and `[0, e] ⊗ q` are fixed (`q`'s tangent is
            // `e`), `[0, a] ⊗ q` and `[0, e × a] ⊗ q` the pair; the four
            // are orthonormal for a unit `q`. (The state's straightness
            // was tested, and the Jacobian's commuting is measured.)
            let turned = |v: [f64; 3]| crate::quat::mul([0.0, v[0], v[1], v[2]], q);
            let columns = [q, turned(e), turned(a), turned(crate::vec3::cross(e, a))];
            for (i, v) in columns.iter().enumerate() {
                vectors[i * 4..(i + 1) * 4].copy_from_slice(v);
            }
            return Some(Basis { vectors, fixed: 2 });
        }
        Turn::Inertial | Turn::Body => {}
    }
    let g = block.quarter_turn(e);
    let apply = |v: &[f64; 4]| {
        let mut out = [0.0; 4];
        for (i, o) in out.iter_mut().enumerate().take(k) {
            *o = (0..k).map(|j| g[i * k + j] * v[j]).sum();
        }
        out
    };
    let near = |u: &[f64; 4], v: &[f64; 4]| u.iter().zip(v).all(|(x, y)| (x - y).abs() <= 1e-6);
    let norm = |v: &[f64; 4]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let dot = |u: &[f64; 4], v: &[f64; 4]| u.iter().zip(v).map(|(x, y)| x * y).sum::<f64>();
    let p1 = block.direction(a, q);
    let p2 = block.direction(crate::vec3::cross(e, a), q);
    let paired = norm(&p1) > 0.5;
    if paired {
        // The pair must lie in the block's coordinates whole, and be turned
        // into each other.
        if (norm(&p1) - 1.0).abs() > 1e-9
            || (norm(&p2) - 1.0).abs() > 1e-9
            || !near(&apply(&p1), &p2)
        {
            return None;
        }
    } else if norm(&p2) > 1e-9 {
        return None;
    }
    // The fixed vectors: the rest of an orthonormal basis, which the turn
    // must leave in place; then the pair.
    let mut basis = [[0.0; 4]; 4];
    let mut count = 0;
    let mut taken = [[0.0; 4]; 4];
    let mut held = 0;
    if paired {
        taken[0] = p1;
        taken[1] = p2;
        held = 2;
    }
    for j in 0..k {
        let mut v = [0.0; 4];
        v[j] = 1.0;
        for _ in 0..2 {
            for b in taken[..held].iter().chain(&basis[..count]) {
                let d = dot(&v, b);
                v.iter_mut().zip(b).for_each(|(x, y)| *x -= d * y);
            }
        }
        let n = norm(&v);
        if n > 1e-6 {
            if count + held >= k {
                return None;
            }
            v.iter_mut().for_each(|x| *x /= n);
            if !near(&apply(&v), &v) {
                return None;
            }
            basis[count] = v;
            count += 1;
        }
    }
    let fixed = count;
    if paired {
        basis[count] = p1;
        basis[count + 1] = p2;
        count += 2;
    }
    if count != k {
        return None;
    }
    for (i, v) in basis[..k].iter().enumerate() {
        vectors[i * k..(i + 1) * k].copy_from_slice(&v[..k]);
    }
    Some(Basis { vectors, fixed })
}

/// What the solver knows of a model that can have an axisymmetric state,
/// derived once per model: the rod's size, and the blocks of the sector
/// (its private `Pattern`) from the first determinant on. Until two neighbouring points
/// of a path are both straight (a cantilever bent at its first step is one
/// straight point), the plan holds nothing per element.
pub struct SectorPlan {
    nodes: usize,
    length: f64,
    pattern: Derived,
    /// The path's last accepted point and last point looked at, each with
    /// its state ([`SectorPlan::look`]; empty until a straight one).
    committed: Point,
    last: Point,
    committed_state: Vec<f64>,
    last_state: Vec<f64>,
}

/// The plan's [`Pattern`], derived at its first determinant.
enum Derived {
    NotYet,
    /// The model's blocks do not split into the turned parts (their count
    /// or sizes do not add up): no state is taken as axisymmetric.
    Impossible,
    Ready(Box<Pattern>),
}

/// The model's blocks of unknowns and equations and how the Jacobian's
/// pattern couples them.
struct Pattern {
    columns: Vec<Block>,
    equations: Vec<Block>,
    /// The pairs (equation block, unknown block) the Jacobian's pattern
    /// couples, each with its dense `k_r x k_c` stretch of `blocks`.
    slots: Vec<Slot>,
    /// Per entry of the pattern (CSR order): its place in `blocks`.
    entry_slot: Vec<u32>,
    /// Scratch: the raw residual and Jacobian values, the slots' dense
    /// blocks, the blocks' adapted bases, the band of `S`.
    res: Vec<f64>,
    vals: Vec<f64>,
    blocks: Vec<f64>,
    column_bases: Vec<Basis>,
    equation_bases: Vec<Basis>,
    column_pair: Vec<usize>,
    equation_pair: Vec<usize>,
    row_max: Vec<f64>,
    band: Vec<Complex<f64>>,
}

/// What the path knows of the sector at one of its points.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Point {
    /// Not axisymmetric (or not looked at).
    Off,
    /// Axisymmetric, its determinant not taken yet (it is taken only when
    /// a neighbouring point is axisymmetric too).
    Pending {
        lambda: f64,
    },
    Known(SectorDeterminant),
}

/// A pair of blocks the Jacobian couples.
#[derive(Clone, Copy, Debug)]
struct Slot {
    equations: usize,
    unknowns: usize,
    offset: usize,
}

/// A block's adapted basis (`adapted_basis`): `k x k`, row-major, the
/// fixed vectors first.
#[derive(Clone, Copy, Debug, Default)]
struct Basis {
    vectors: [f64; 16],
    fixed: usize,
}

/// The determinant of the `+i` sector at one state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SectorDeterminant {
    /// `det S / |det S|`.
    pub phase: Complex<f64>,
    /// `ln |det S|`.
    pub log_abs: f64,
    /// The order of `S`: the turned pairs of unknowns.
    pub order: usize,
    /// The largest departure of `J` from commuting with the turn, relative
    /// to its row's largest entry.
    pub defect: f64,
}

impl SectorDeterminant {
    /// Whether the determinant passed through zero between `before` and
    /// this state: its phase turned by more than a quarter.
    pub fn crossed_since(&self, before: &SectorDeterminant) -> bool {
        (self.phase * before.phase.conj()).re < 0.0
    }
}

impl SectorPlan {
    /// The plan of `system`'s model, when it can have an axisymmetric
    /// state: midpoint elements, every section with `A = B`, no bending
    /// part in an intrinsic curvature, no seabed (whose rows are taken in
    /// the plane's frame). Nothing per element is derived here
    /// (the blocks' pattern is built at the first determinant).
    pub fn new(system: &System) -> Option<SectorPlan> {
        let model = system.model();
        let rod = model.rod();
        if model.scheme() != Scheme::Midpoint || model.surface().is_some() {
            return None;
        }
        if !(0..rod.elements()).all(|e| rod.section(e).is_isotropic()) {
            return None;
        }
        if (0..rod.elements()).any(|e| {
            let k = model.intrinsic_curvature(e);
            k[0] != 0.0 || k[1] != 0.0
        }) {
            return None;
        }
        Some(SectorPlan {
            nodes: model.layout().nodes(),
            length: rod.length(),
            pattern: Derived::NotYet,
            committed: Point::Off,
            last: Point::Off,
            committed_state: Vec::new(),
            last_state: Vec::new(),
        })
    }

    /// Looks at the state `x` at load factor `lambda`, a point of the path:
    /// whether the sector's determinant changed sign since the last
    /// accepted point ([`SectorPlan::commit`]), both being axisymmetric.
    /// The determinants are taken only when both points are axisymmetric
    /// (a path that leaves the straight state at its first step, a bent
    /// cantilever, pays a pass over the nodes and a copy of the state).
    pub fn look(&mut self, system: &mut System, x: &[f64], lambda: f64) -> bool {
        if self.axis(system, x).is_none() {
            self.last = Point::Off;
            return false;
        }
        self.last_state.clear();
        self.last_state.extend_from_slice(x);
        self.last = Point::Pending { lambda };
        if let Point::Pending { lambda: at } = self.committed {
            let state = std::mem::take(&mut self.committed_state);
            self.committed = match self.determinant(system, &state, at) {
                Some(d) => Point::Known(d),
                None => Point::Off,
            };
            self.committed_state = state;
        }
        let Point::Known(before) = self.committed else {
            return false;
        };
        match self.determinant(system, x, lambda) {
            Some(now) => {
                self.last = Point::Known(now);
                now.crossed_since(&before)
            }
            None => {
                self.last = Point::Off;
                false
            }
        }
    }

    /// Makes the last point looked at the accepted one later points are
    /// compared with.
    pub fn commit(&mut self) {
        self.committed = self.last;
        std::mem::swap(&mut self.committed_state, &mut self.last_state);
    }

    /// The last point looked at is not to be compared (the path left the
    /// symmetric branch: a branch switched onto at a pair).
    pub fn forget_last(&mut self) {
        self.last = Point::Off;
    }

    /// The symmetry axis of state `x`: node 0's tangent, when every node
    /// lies on its line with the same tangent.
    fn axis(&self, system: &System, x: &[f64]) -> Option<[f64; 3]> {
        let layout = system.model().layout();
        let at = |i: usize| {
            let o = layout.node_offset(i);
            let q = [x[o + 3], x[o + 4], x[o + 5], x[o + 6]];
            let q2: f64 = q.iter().map(|v| v * v).sum();
            let t = crate::start::tangent(q);
            (
                [x[o], x[o + 1], x[o + 2]],
                [t[0] / q2, t[1] / q2, t[2] / q2],
            )
        };
        let (r0, e) = at(0);
        if !e.iter().all(|v| v.is_finite()) || (crate::vec3::norm(e) - 1.0).abs() > 1e-6 {
            return None;
        }
        let tol = STRAIGHT_TOLERANCE;
        for i in 0..self.nodes {
            let (r, t) = at(i);
            let d = [r[0] - r0[0], r[1] - r0[1], r[2] - r0[2]];
            let off = crate::vec3::norm(crate::vec3::cross(e, d));
            let turn = crate::vec3::norm(crate::vec3::cross(e, t));
            if !(off <= tol * self.length && turn <= tol && dot3(e, t) > 0.0) {
                return None;
            }
        }
        Some(e)
    }

    /// The determinant of the `+i` sector of the Jacobian at `(x, lambda)`;
    /// `None` when the state is not axisymmetric.
    pub fn determinant(
        &mut self,
        system: &mut System,
        x: &[f64],
        lambda: f64,
    ) -> Option<SectorDeterminant> {
        let e = self.axis(system, x)?;
        if let Derived::NotYet = self.pattern {
            self.pattern = match Pattern::new(system) {
                Some(p) => Derived::Ready(Box::new(p)),
                None => Derived::Impossible,
            };
        }
        match &mut self.pattern {
            Derived::Ready(p) => p.determinant(system, x, lambda, e),
            _ => None,
        }
    }
}

impl Pattern {
    /// The blocks of `system`'s model and the slots its Jacobian's pattern
    /// fills; `None` when the blocks do not cover every unknown and
    /// equation once, in blocks of at most four.
    fn new(system: &System) -> Option<Pattern> {
        let model = system.model();
        let layout = model.layout();
        let mut columns = Vec::new();
        if let Some(t) = layout.tau_index() {
            columns.push(Block::scalar(t));
        }
        for i in 0..layout.nodes() {
            let o = layout.node_offset(i);
            columns.push(Block::vector(o + node::R.start));
            columns.push(Block::quaternion(o + node::Q.start, Attitude::Node(i)));
            columns.push(Block::quaternion(o + node::DQ.start, Attitude::Node(i)));
            columns.push(Block::vector(o + node::N.start));
        }
        let mut equations = Vec::new();
        for e in 0..layout.elements {
            let b = layout.element_row(e);
            equations.push(Block::vector(b + rows::POSITION.start));
            equations.push(Block::quaternion(
                b + rows::ATTITUDE.start,
                Attitude::Element(e),
            ));
            equations.push(Block::scalar(b + rows::NORMALISATION));
            equations.push(Block::vector(b + rows::FORCE.start));
            equations.push(Block::vector(b + rows::MOMENT.start));
        }
        equations.extend(end_blocks(model, system));
        // Blocks in the order of their rows, so that the pairs, numbered in
        // block order, keep `S` in the Jacobian's band (the end rows come
        // first and last).
        equations.sort_by_key(|b| b.indices.iter().copied().min().unwrap_or(0));
        let n = system.unknowns();
        let counted: usize = equations.iter().map(|b| b.indices.len()).sum();
        if counted != n {
            return None;
        }
        if columns
            .iter()
            .chain(&equations)
            .any(|b| b.indices.len() > 4)
        {
            return None;
        }
        // Each index's block and place in it.
        let place = |blocks: &[Block]| -> Option<Vec<(u32, u8)>> {
            let mut place = vec![(u32::MAX, 0u8); n];
            for (b, block) in blocks.iter().enumerate() {
                for (p, &i) in block.indices.iter().enumerate() {
                    *place.get_mut(i)? = (u32::try_from(b).ok()?, p as u8);
                }
            }
            place.iter().all(|p| p.0 != u32::MAX).then_some(place)
        };
        let (row_place, col_place) = (place(&equations)?, place(&columns)?);
        // The slots of one equation block at a time, found through the
        // unknown block (`slot_of[cb]`, valid where `seen[cb]` is the
        // equation block): the slots in the order of their first entry in
        // the block's rows.
        let (row_ptr, col_idx) = (system.row_ptr(), system.col_idx());
        let mut slots: Vec<Slot> = Vec::new();
        let mut entry_slot = vec![0u32; col_idx.len()];
        let mut seen = vec![u32::MAX; columns.len()];
        let mut slot_of = vec![0u32; columns.len()];
        let mut offset = 0usize;
        for (rb, block) in equations.iter().enumerate() {
            let kr = block.indices.len();
            for &r in &block.indices {
                let rp = row_place[r].1 as usize;
                for k in row_ptr[r]..row_ptr[r + 1] {
                    let (cb, cp) = col_place[col_idx[k]];
                    let (cb, cp) = (cb as usize, cp as usize);
                    let kc = columns[cb].indices.len();
                    if seen[cb] != rb as u32 {
                        seen[cb] = rb as u32;
                        slot_of[cb] = u32::try_from(slots.len()).ok()?;
                        slots.push(Slot {
                            equations: rb,
                            unknowns: cb,
                            offset,
                        });
                        offset += kr * kc;
                    }
                    let at = slots[slot_of[cb] as usize].offset + rp * kc + cp;
                    entry_slot[k] = u32::try_from(at).ok()?;
                }
            }
        }
        Some(Pattern {
            column_bases: vec![Basis::default(); columns.len()],
            equation_bases: vec![Basis::default(); equations.len()],
            column_pair: vec![0; columns.len()],
            equation_pair: vec![0; equations.len()],
            columns,
            equations,
            slots,
            entry_slot,
            res: vec![0.0; n],
            vals: vec![0.0; system.nnz()],
            blocks: vec![0.0; offset],
            row_max: vec![0.0; n],
            band: Vec::new(),
        })
    }

    /// The determinant of the `+i` sector at `(x, lambda)`, a straight
    /// state along `e`; `None` when the Jacobian does not commute with the
    /// turn.
    fn determinant(
        &mut self,
        system: &mut System,
        x: &[f64],
        lambda: f64,
        e: [f64; 3],
    ) -> Option<SectorDeterminant> {
        let model = system.model();
        let layout = model.layout();
        let end_rows: Vec<&EndRowInstance> =
            model.p0_rows().iter().chain(model.pl_rows()).collect();
        let attitude = |i: usize| {
            let o = layout.node_offset(i);
            [x[o + 3], x[o + 4], x[o + 5], x[o + 6]]
        };
        // The lateral direction all pairs start from: the inertial axis
        // furthest from `e`, made normal to it.
        let a = {
            let k = (0..3)
                .min_by(|&i, &j| e[i].abs().total_cmp(&e[j].abs()))
                .unwrap_or(0);
            let mut a = [0.0; 3];
            a[k] = 1.0;
            let d = dot3(a, e);
            let v = [a[0] - d * e[0], a[1] - d * e[1], a[2] - d * e[2]];
            let n = crate::vec3::norm(v);
            [v[0] / n, v[1] / n, v[2] / n]
        };
        // Each block's adapted basis, and the number of its first pair
        // (pairs are numbered in block order, so `S` keeps the band).
        let bases = |blocks: &[Block], out: &mut [Basis], first: &mut [usize]| -> Option<usize> {
            let mut pairs = 0;
            // The basis of the blocks of inertial components along x, y, z
            // (positions, forces and their rows) depends on `e` alone.
            let mut cartesian: Option<Basis> = None;
            for ((block, basis), first) in blocks.iter().zip(out.iter_mut()).zip(first.iter_mut()) {
                let plain = block.turn == Turn::Inertial
                    && block.reference.is_none()
                    && block.axes == CARTESIAN;
                if let (true, Some(b)) = (plain, cartesian) {
                    *basis = b;
                    *first = pairs;
                    pairs += (block.indices.len() - b.fixed) / 2;
                    continue;
                }
                let q = match block.attitude {
                    Attitude::None => [1.0, 0.0, 0.0, 0.0],
                    Attitude::Node(i) => crate::quat::normalised(attitude(i)),
                    Attitude::Element(e) => {
                        let (qa, qb) = (attitude(e), attitude(e + 1));
                        crate::quat::normalised([
                            qa[0] + qb[0],
                            qa[1] + qb[1],
                            qa[2] + qb[2],
                            qa[3] + qb[3],
                        ])
                    }
                };
                let q = match block.reference {
                    Some(r) => {
                        let q_ref = reference_at(end_rows[r], lambda)?;
                        crate::quat::normalised(crate::quat::mul(q, crate::quat::conj(q_ref)))
                    }
                    None => q,
                };
                *basis = adapted_basis(block, e, a, q)?;
                if plain {
                    cartesian = Some(*basis);
                }
                *first = pairs;
                pairs += (block.indices.len() - basis.fixed) / 2;
            }
            Some(pairs)
        };
        let order = bases(&self.columns, &mut self.column_bases, &mut self.column_pair)?;
        let rows = bases(
            &self.equations,
            &mut self.equation_bases,
            &mut self.equation_pair,
        )?;
        if order != rows || order == 0 {
            return None;
        }
        system.evaluate_raw(x, lambda, &mut self.res, Some(&mut self.vals));
        // Each slot's dense block, then turned into the adapted bases:
        // `T = B_r J B_cᵀ`.
        self.blocks.fill(0.0);
        for (&at, &v) in self.entry_slot.iter().zip(&self.vals) {
            self.blocks[at as usize] += v;
        }
        self.row_max.fill(0.0);
        for slot in &self.slots {
            let (rb, cb) = (
                &self.equations[slot.equations],
                &self.columns[slot.unknowns],
            );
            let (kr, kc) = (rb.indices.len(), cb.indices.len());
            let (br, bc) = (
                &self.equation_bases[slot.equations].vectors,
                &self.column_bases[slot.unknowns].vectors,
            );
            let block = &mut self.blocks[slot.offset..slot.offset + kr * kc];
            // Two products, `M = J B_cᵀ` then `T = B_r M`, skipping the
            // zeros of the bases (most are coordinate vectors).
            let mut m = [0.0; 16];
            for p in 0..kr {
                for q in 0..kc {
                    let v = block[p * kc + q];
                    if v != 0.0 {
                        for j in 0..kc {
                            m[p * kc + j] += v * bc[j * kc + q];
                        }
                    }
                }
            }
            block.fill(0.0);
            for i in 0..kr {
                for p in 0..kr {
                    let w = br[i * kr + p];
                    if w != 0.0 {
                        for j in 0..kc {
                            block[i * kc + j] += w * m[p * kc + j];
                        }
                    }
                }
                let r = rb.indices[i];
                for j in 0..kc {
                    self.row_max[r] = self.row_max[r].max(block[i * kc + j].abs());
                }
            }
        }
        // The band of `S`, and the defect: the turned blocks' coupling of
        // the fixed part with the pairs, and each 2 x 2 block's part that
        // does not commute with the quarter turn `[[0, -1], [1, 0]]`
        // (which is `[[a, -b], [b, a]]`, the complex number `a + i b` on
        // the `+i` sector).
        let (mut kl, mut ku) = (0usize, 0usize);
        for slot in &self.slots {
            let (rb, cb) = (slot.equations, slot.unknowns);
            let pr = (self.equations[rb].indices.len() - self.equation_bases[rb].fixed) / 2;
            let pc = (self.columns[cb].indices.len() - self.column_bases[cb].fixed) / 2;
            if pr == 0 || pc == 0 {
                continue;
            }
            let (j0, k0) = (self.equation_pair[rb], self.column_pair[cb]);
            kl = kl.max((j0 + pr - 1).saturating_sub(k0));
            ku = ku.max((k0 + pc - 1).saturating_sub(j0));
        }
        let width = 2 * kl + ku + 1;
        let zero = Complex::new(0.0, 0.0);
        self.band.clear();
        self.band.resize(order * width, zero);
        let mut defect = 0.0f64;
        for slot in &self.slots {
            let (rb, cb) = (
                &self.equations[slot.equations],
                &self.columns[slot.unknowns],
            );
            let (kr, kc) = (rb.indices.len(), cb.indices.len());
            let (fr, fc) = (
                self.equation_bases[slot.equations].fixed,
                self.column_bases[slot.unknowns].fixed,
            );
            let t = &self.blocks[slot.offset..slot.offset + kr * kc];
            let scale = |i: usize| self.row_max[rb.indices[i]].max(1e-300);
            for i in 0..kr {
                for j in 0..kc {
                    if (i < fr) != (j < fc) {
                        defect = defect.max(t[i * kc + j].abs() / scale(i));
                    }
                }
            }
            for pi in 0..(kr - fr) / 2 {
                for pj in 0..(kc - fc) / 2 {
                    let (i1, i2) = (fr + 2 * pi, fr + 2 * pi + 1);
                    let (j1, j2) = (fc + 2 * pj, fc + 2 * pj + 1);
                    let (a11, a12) = (t[i1 * kc + j1], t[i1 * kc + j2]);
                    let (a21, a22) = (t[i2 * kc + j1], t[i2 * kc + j2]);
                    let leak = (0.5 * (a11 - a22)).abs().max((0.5 * (a12 + a21)).abs());
                    defect = defect.max(leak / scale(i1).min(scale(i2)));
                    let (r, c) = (
                        self.equation_pair[slot.equations] + pi,
                        self.column_pair[slot.unknowns] + pj,
                    );
                    self.band[r * width + (c + kl - r)] +=
                        Complex::new(0.5 * (a11 + a22), 0.5 * (a21 - a12));
                }
            }
        }
        if defect > COMMUTE_TOLERANCE {
            return None;
        }
        let (phase, log_abs) = banded_determinant(order, kl, ku, &mut self.band)?;
        Some(SectorDeterminant {
            phase,
            log_abs,
            order,
            defect,
        })
    }
}

/// The reference attitude a rotation row measures from at load factor
/// `lambda` (its parameters as the assembly writes them,
/// `Model::end_params`).
fn reference_at(row: &EndRowInstance, lambda: f64) -> Option<[f64; 4]> {
    let (kind, _) = row.terms.first()?;
    let mut params = Vec::new();
    Model::end_params(row, 0, lambda, &mut params);
    let at = match kind {
        EndRow::Rotation | EndRow::RotationZero => 0,
        EndRow::SpringRotation => 1,
        _ => return None,
    };
    let q = params.get(at..at + 4)?;
    Some([q[0], q[1], q[2], q[3]])
}

/// The end rows grouped into blocks: the closures and the gauge row alone;
/// the rows with a direction by end, translation or rotation, frame and
/// quantity (the rows whose components turn into each other).
fn end_blocks(model: &Model, system: &System) -> Vec<Block> {
    let rows: Vec<_> = model.p0_rows().iter().chain(model.pl_rows()).collect();
    let last = model.layout().nodes() - 1;
    type Key = Option<(End, bool, bool, crate::model::Quantity, bool)>;
    let mut blocks: Vec<(Key, Block)> = Vec::new();
    for (i, row) in rows.iter().enumerate() {
        let global = system.end_row(i);
        match (row.direction, row.axis) {
            (Some(d), Some(RowAxis { vector, body })) => {
                let measures = matches!(
                    row.terms.first().map(|t| t.0),
                    Some(EndRow::Rotation | EndRow::RotationZero | EndRow::SpringRotation)
                );
                let key = Some((row.end, d >= 3, body, row.quantity, measures));
                match blocks.iter_mut().find(|(k, _)| *k == key) {
                    Some((_, b)) => {
                        b.indices.push(global);
                        b.axes.push(vector);
                    }
                    None => blocks.push((
                        key,
                        Block {
                            indices: vec![global],
                            turn: if body { Turn::Body } else { Turn::Inertial },
                            axes: vec![vector],
                            attitude: match row.end {
                                End::P0 => Attitude::Node(0),
                                End::PL => Attitude::Node(last),
                            },
                            reference: measures.then_some(i),
                        },
                    )),
                }
            }
            _ => blocks.push((None, Block::scalar(global))),
        }
    }
    blocks.into_iter().map(|(_, b)| b).collect()
}

/// The phase and log-magnitude of the determinant of the complex band
/// matrix `band` (`order x order`, lower and upper bandwidths `kl`, `ku`;
/// row `i` holds columns `i - kl ..= i + kl + ku` at `i * width + (j + kl -
/// i)`, `width = 2 kl + ku + 1`, the upper `kl` for the pivoting's fill),
/// by LU with partial pivoting, in place. `None` when it is singular.
fn banded_determinant(
    order: usize,
    kl: usize,
    ku: usize,
    band: &mut [Complex<f64>],
) -> Option<(Complex<f64>, f64)> {
    let width = 2 * kl + ku + 1;
    let zero = Complex::new(0.0, 0.0);
    let slot = |i: usize, j: usize| i * width + (j + kl - i);
    let mut phase = Complex::new(1.0, 0.0);
    let mut log_abs = 0.0;
    for k in 0..order {
        let last = (k + kl).min(order - 1);
        let mut p = k;
        let mut best = band[slot(k, k)].norm();
        for i in k + 1..=last {
            let m = band[slot(i, k)].norm();
            if m > best {
                best = m;
                p = i;
            }
        }
        if best == 0.0 || !best.is_finite() {
            return None;
        }
        let end = (k + kl + ku).min(order - 1);
        if p != k {
            for j in k..=end {
                band.swap(slot(k, j), slot(p, j));
            }
            phase = -phase;
        }
        let pivot = band[slot(k, k)];
        phase *= pivot / pivot.norm();
        log_abs += pivot.norm().ln();
        for i in k + 1..=last {
            let f = band[slot(i, k)] / pivot;
            if f == zero {
                continue;
            }
            for j in k + 1..=end {
                let u = band[slot(k, j)];
                band[slot(i, j)] -= f * u;
            }
        }
        phase /= phase.norm();
    }
    Some((phase, log_abs))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Straight isotropic rods along `z` with the end presets given.
    fn straight(
        p0: crate::ends::Preset,
        pl: crate::ends::Preset,
        elements: usize,
    ) -> System<'static> {
        use crate::ends::{EndInput, resolve};
        let q = [1.0, 0.0, 0.0, 0.0];
        let (p0, pl) = (
            EndInput::new([0.0; 3], q, Some(p0)),
            EndInput::new([0.0, 0.0, 9.0], q, Some(pl)),
        );
        let ends = resolve(&p0, &pl, true, 10.0).expect("ends resolve");
        let rod =
            crate::rod::Rod::uniform(10.0, elements, crate::rod::Section::isotropic(100.0, 80.0))
                .expect("rod");
        let model = Model::new(rod, ends, Vec::new()).expect("model");
        System::new(model, &crate::reference::Reference)
    }

    /// The slots of the pattern place every entry of the Jacobian where the
    /// per-entry map of (equation block, unknown block) pairs placed it,
    /// the plan's construction before the per-block lookup (kept here as
    /// the reference): the same entry in the same row and column of the
    /// same pair of blocks, so the turned blocks, the band of `S` and its
    /// determinant are the same numbers.
    #[test]
    fn the_slots_place_every_entry_as_the_per_entry_map_did() {
        use crate::ends::Preset;
        let cases = [
            (Preset::Clamped, Preset::Free, 5),
            (Preset::Pinned, Preset::Pinned, 7),
            (Preset::Clamped, Preset::Clamped, 4),
            (Preset::Clamped, Preset::Free, 1),
        ];
        for (p0, pl, elements) in cases {
            let system = straight(p0, pl, elements);
            let pattern = Pattern::new(&system).expect("a pattern");
            let n = system.unknowns();
            let place = |blocks: &[Block]| {
                let mut place = vec![(usize::MAX, 0usize); n];
                for (b, block) in blocks.iter().enumerate() {
                    for (p, &i) in block.indices.iter().enumerate() {
                        place[i] = (b, p);
                    }
                }
                place
            };
            let (row_place, col_place) = (place(&pattern.equations), place(&pattern.columns));
            // The reference: one map entry per pair, in CSR order.
            let (row_ptr, col_idx) = (system.row_ptr(), system.col_idx());
            let mut slot_of = std::collections::HashMap::new();
            let mut reference = Vec::new();
            for r in 0..n {
                let (rb, rp) = row_place[r];
                for &c in &col_idx[row_ptr[r]..row_ptr[r + 1]] {
                    let (cb, cp) = col_place[c];
                    let next = slot_of.len();
                    slot_of.entry((rb, cb)).or_insert(next);
                    reference.push((rb, cb, rp, cp));
                }
            }
            assert_eq!(
                slot_of.len(),
                pattern.slots.len(),
                "{p0:?} {pl:?} {elements}"
            );
            // Where the new plan put each entry, read back from its slots.
            let mut by_offset: Vec<&Slot> = pattern.slots.iter().collect();
            by_offset.sort_by_key(|s| s.offset);
            for (k, &at) in pattern.entry_slot.iter().enumerate() {
                let at = at as usize;
                let i = by_offset.partition_point(|s| s.offset <= at) - 1;
                let slot = by_offset[i];
                let kc = pattern.columns[slot.unknowns].indices.len();
                let within = at - slot.offset;
                let got = (slot.equations, slot.unknowns, within / kc, within % kc);
                assert_eq!(got, reference[k], "{p0:?} {pl:?} {elements}: entry {k}");
            }
            // Distinct entries, distinct places.
            let mut places: Vec<u32> = pattern.entry_slot.clone();
            places.sort_unstable();
            places.dedup();
            assert_eq!(places.len(), pattern.entry_slot.len());
        }
    }

    #[test]
    fn the_banded_determinant_is_the_dense_one() {
        // A complex tridiagonal-plus matrix with a zero diagonal entry, so
        // that the pivoting swaps rows.
        let (n, kl, ku) = (7, 2, 1);
        let width = 2 * kl + ku + 1;
        let mut band = vec![Complex::new(0.0, 0.0); n * width];
        let mut dense = nalgebra::DMatrix::<Complex<f64>>::zeros(n, n);
        for i in 0..n {
            for j in i.saturating_sub(2)..(i + 2).min(n) {
                let v = if i == j && i == 2 {
                    Complex::new(0.0, 0.0)
                } else {
                    Complex::new(
                        ((3 * i + 5 * j) % 7) as f64 - 3.0,
                        ((2 * i + j) % 5) as f64 - 2.0,
                    )
                };
                band[i * width + (j + kl - i)] = v;
                dense[(i, j)] = v;
            }
        }
        let (phase, log_abs) = banded_determinant(n, kl, ku, &mut band).unwrap();
        let det = dense.determinant();
        assert!((det.norm().ln() - log_abs).abs() < 1e-12, "{det} {log_abs}");
        assert!((det / det.norm() - phase).norm() < 1e-12, "{det} {phase}");
    }

    #[test]
    fn a_quarter_turn_splits_into_fixed_vectors_and_a_pair() {
        let e = [0.0, 0.6, 0.8];
        let a = [1.0, 0.0, 0.0];
        // An attitude whose tangent is `e`: d3 = e.
        let q = crate::quat::from_tangent_roll(e, 0.3).unwrap();
        for block in [Block::vector(0), Block::quaternion(0, Attitude::Node(0))] {
            let k = block.indices.len();
            let basis = adapted_basis(&block, e, a, q).unwrap();
            assert_eq!(k - basis.fixed, 2, "{:?}", block.turn);
        }
        // Axes spanning a plane the turn does not keep have no basis.
        let tilted = Block {
            indices: vec![0, 1],
            turn: Turn::Inertial,
            axes: vec![[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            attitude: Attitude::None,
            reference: None,
        };
        assert!(adapted_basis(&tilted, e, a, q).is_none());
    }
}

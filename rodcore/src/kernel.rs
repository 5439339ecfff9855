//! The kernel interface the solver is written against.
//!
//! A kernel is a pure function of one element's (or one end's) unknowns and a
//! parameter slice, returning its residual contribution and its Jacobian entries
//! on a fixed sparsity pattern. Two independent kernel sets implement it: the
//! generated kernels (emitted by `rodgen`, linked into the root `spanrod` crate)
//! and the num-dual reference in [`crate::reference`]. The solver only ever sees
//! [`KernelSet`], so tests and benchmarks swap them freely.
//!
//! The exact equations, unknown layout and parameter order of every kernel are
//! fixed in `docs/discretisation.md`.

pub use crate::isa::{Simd, SimdLevel};
use crate::layout::{ELEMENT_INPUTS, END_INPUTS, NODE_UNKNOWNS};

/// Adds an element kernel's residual contribution to `res` and writes its Jacobian
/// entries (in the order of the kernel's pattern) into `jac`.
pub type ElementEvalFn =
    fn(x: &[f64; ELEMENT_INPUTS], p: &[f64], res: &mut [f64; NODE_UNKNOWNS], jac: &mut [f64]);
/// Adds an element kernel's residual contribution to `res` and each of its
/// Jacobian entries to its position in the dense 14 × 28 row-major element
/// block (row `r`, column `c` at `r * 28 + c`). A kernel set may run a copy
/// compiled for the vector level `simd` proves (the same values); the
/// portable code for [`Simd::PORTABLE`].
pub type ElementBlockFn = fn(
    simd: Simd,
    x: &[f64; ELEMENT_INPUTS],
    p: &[f64],
    res: &mut [f64; NODE_UNKNOWNS],
    block: &mut [f64; NODE_UNKNOWNS * ELEMENT_INPUTS],
);
/// Adds an element kernel's residual contribution to `res`.
pub type ElementResidualFn =
    fn(x: &[f64; ELEMENT_INPUTS], p: &[f64], res: &mut [f64; NODE_UNKNOWNS]);
/// Elements a lane copy of a kernel evaluates at once
/// ([`ElementKernel::set_block_lanes`]).
pub const LANES: usize = 4;
/// [`ElementBlockFn`] (storing, as [`ElementKernel::set_block`]) for
/// [`LANES`] elements at once: element `l` reads `x[l]` and `p[l]` and writes
/// `res[l]` and `block[l]`. For [`ElementKernel::set_block_lanes`] each
/// `block[l]` must be zero off the kernel's pattern: the copy may store
/// `+0.0` there (in pairs of positions). `simd` as for [`ElementBlockFn`]:
/// the vector copy its level has, else the scalar function lane by lane.
pub type ElementBlockLanesFn = fn(
    simd: Simd,
    x: [&[f64; ELEMENT_INPUTS]; LANES],
    p: [&[f64]; LANES],
    res: &mut [[f64; NODE_UNKNOWNS]; LANES],
    block: [&mut [f64; NODE_UNKNOWNS * ELEMENT_INPUTS]; LANES],
);
/// [`ElementResidualFn`] for [`LANES`] elements at once (`simd` as for
/// [`ElementBlockLanesFn`]).
pub type ElementResidualLanesFn = fn(
    simd: Simd,
    x: [&[f64; ELEMENT_INPUTS]; LANES],
    p: [&[f64]; LANES],
    res: &mut [[f64; NODE_UNKNOWNS]; LANES],
);
/// Returns an end row's value and writes its Jacobian entries into `jac`.
pub type EndEvalFn = fn(x: &[f64; END_INPUTS], p: &[f64], jac: &mut [f64]) -> f64;
/// Returns an end row's value.
pub type EndResidualFn = fn(x: &[f64; END_INPUTS], p: &[f64]) -> f64;

/// One element term (the bare rod or one effect), as data.
#[derive(Clone, Copy)]
pub struct ElementKernel {
    /// The term's name, as in `docs/discretisation.md`.
    pub name: &'static str,
    /// Parameter names, in the order `eval` reads them.
    pub params: &'static [&'static str],
    /// Structural nonzeros `(row in 0..14, column in 0..28)`, sorted row-major.
    pub pattern: &'static [(u8, u8)],
    pub eval: ElementEvalFn,
    /// The same as `eval`, the Jacobian added into the dense element block:
    /// what the assembly calls (no scatter map between kernel and block).
    pub add_block: ElementBlockFn,
    /// The same as `add_block`, but storing each Jacobian entry at its
    /// position instead of adding it (the residual is still added), where the
    /// kernel set has such a copy: what the assembly calls for the first term
    /// of an element, whose block is zero, saving a load and an add per entry.
    /// The same values as `add_block` on a zero block (up to the sign of a
    /// zero entry).
    pub set_block: Option<ElementBlockFn>,
    /// `set_block` for [`LANES`] elements at once, where the kernel set has
    /// such a copy (the generated bare rod: its arithmetic in vector lanes,
    /// one element per lane). In each lane, the bits of `set_block` on that
    /// lane's inputs, on a block that is zero off the pattern.
    pub set_block_lanes: Option<ElementBlockLanesFn>,
    /// `add_block` for [`LANES`] elements at once, where the kernel set has
    /// such a copy (the generated effects that follow the bare rod); in each
    /// lane, the bits of `add_block`.
    pub add_block_lanes: Option<ElementBlockLanesFn>,
    pub residual: ElementResidualFn,
    /// `residual` for [`LANES`] elements at once, where the kernel set has
    /// such a copy; in each lane, the bits of `residual`.
    pub residual_lanes: Option<ElementResidualLanesFn>,
}

/// One end-row kind (or an additive contribution to one), as data.
#[derive(Clone, Copy)]
pub struct EndRowKernel {
    pub name: &'static str,
    pub params: &'static [&'static str],
    /// Structural nonzeros: columns in 0..15 (14 node unknowns, then `tau`), sorted.
    pub pattern: &'static [u8],
    pub eval: EndEvalFn,
    pub residual: EndResidualFn,
}

impl std::fmt::Debug for ElementKernel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ElementKernel")
            .field("name", &self.name)
            .field("params", &self.params)
            .field("nnz", &self.pattern.len())
            .finish()
    }
}

impl std::fmt::Debug for EndRowKernel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("EndRowKernel")
            .field("name", &self.name)
            .field("params", &self.params)
            .field("nnz", &self.pattern.len())
            .finish()
    }
}

/// Element terms: the bare rod and each distributed effect of `docs/theory.md` section 6.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ElementTerm {
    /// The bare Kirchhoff rod (always present).
    Base,
    /// Uniform dead load per length (weight, buoyed weight).
    Weight,
    /// Intrinsic (stress-free) curvature.
    IntrinsicCurvature,
    /// Axial extensibility, `r' = (1 + N / EA) d3`.
    Extensible,
    /// Distributed moment per length, inertial axes.
    DistributedMoment,
    /// Distributed moment per length, body axes (follower).
    DistributedMomentBody,
    /// Dead point force at the element's far node.
    PointForce,
    /// Dead point moment at the element's far node.
    PointMoment,
    /// Morison drag on a current.
    HydroCurrent,
    /// Morison drag and inertia in Airy waves.
    HydroWave,
    /// Morison drag on current plus wave velocity, and wave inertia.
    Hydro,
    /// Hermite–Obreschkoff element, order 4: the whole element (the rod, a dead
    /// load per length and intrinsic curvature, each load zero where absent; not
    /// an additive effect, see `Scheme`).
    Hermite4,
    /// Hermite–Obreschkoff element, order 6, likewise.
    Hermite6,
    /// A zero-length joint between two coincident nodes where the section
    /// changes: position, attitude, force and internal moment continuous (every
    /// scheme; see `Rod`).
    Joint,
}

impl ElementTerm {
    pub const ALL: [ElementTerm; 14] = [
        ElementTerm::Base,
        ElementTerm::Weight,
        ElementTerm::IntrinsicCurvature,
        ElementTerm::Extensible,
        ElementTerm::DistributedMoment,
        ElementTerm::DistributedMomentBody,
        ElementTerm::PointForce,
        ElementTerm::PointMoment,
        ElementTerm::HydroCurrent,
        ElementTerm::HydroWave,
        ElementTerm::Hydro,
        ElementTerm::Hermite4,
        ElementTerm::Hermite6,
        ElementTerm::Joint,
    ];

    /// The kernel's name in `docs/discretisation.md` and in the generated code.
    pub fn name(self) -> &'static str {
        match self {
            ElementTerm::Base => "base",
            ElementTerm::Weight => "weight",
            ElementTerm::IntrinsicCurvature => "intrinsic_curvature",
            ElementTerm::Extensible => "extensible",
            ElementTerm::DistributedMoment => "distributed_moment",
            ElementTerm::DistributedMomentBody => "distributed_moment_body",
            ElementTerm::PointForce => "point_force",
            ElementTerm::PointMoment => "point_moment",
            ElementTerm::HydroCurrent => "hydro_current",
            ElementTerm::HydroWave => "hydro_wave",
            ElementTerm::Hydro => "hydro",
            ElementTerm::Hermite4 => "hermite4",
            ElementTerm::Hermite6 => "hermite6",
            ElementTerm::Joint => "joint",
        }
    }

    /// Number of parameters the kernel reads.
    pub fn param_count(self) -> usize {
        match self {
            ElementTerm::Base => 4,
            ElementTerm::Weight => 4,
            ElementTerm::IntrinsicCurvature => 6,
            ElementTerm::Extensible => 2,
            ElementTerm::DistributedMoment | ElementTerm::DistributedMomentBody => 4,
            ElementTerm::PointForce | ElementTerm::PointMoment => 3,
            ElementTerm::HydroCurrent | ElementTerm::HydroWave | ElementTerm::Hydro => 20,
            ElementTerm::Hermite4 | ElementTerm::Hermite6 => 10,
            ElementTerm::Joint => 9,
        }
    }
}

/// The most parameters an element term reads ([`ElementTerm::param_count`]):
/// the assembly fills them into a buffer of this size on its stack.
pub const MAX_ELEMENT_PARAMS: usize = 20;

/// End-row kinds of `docs/theory.md` section 5, and the additive contributions to them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum EndRow {
    Position,
    Rotation,
    RotationZero,
    Force,
    ForceBody,
    Moment,
    MomentBody,
    SpringTranslation,
    SpringRotation,
    UnitNorm,
    QDotDq,
    RollGauge,
    MomentW0,
    MomentBodyW0,
    GaugeTorque,
    GaugeTorqueBody,
}

impl EndRow {
    pub const ALL: [EndRow; 16] = [
        EndRow::Position,
        EndRow::Rotation,
        EndRow::RotationZero,
        EndRow::Force,
        EndRow::ForceBody,
        EndRow::Moment,
        EndRow::MomentBody,
        EndRow::SpringTranslation,
        EndRow::SpringRotation,
        EndRow::UnitNorm,
        EndRow::QDotDq,
        EndRow::RollGauge,
        EndRow::MomentW0,
        EndRow::MomentBodyW0,
        EndRow::GaugeTorque,
        EndRow::GaugeTorqueBody,
    ];

    pub fn name(self) -> &'static str {
        match self {
            EndRow::Position => "position",
            EndRow::Rotation => "rotation",
            EndRow::RotationZero => "rotation_zero",
            EndRow::Force => "force",
            EndRow::ForceBody => "force_body",
            EndRow::Moment => "moment",
            EndRow::MomentBody => "moment_body",
            EndRow::SpringTranslation => "spring_translation",
            EndRow::SpringRotation => "spring_rotation",
            EndRow::UnitNorm => "unit_norm",
            EndRow::QDotDq => "q_dot_dq",
            EndRow::RollGauge => "roll_gauge",
            EndRow::MomentW0 => "moment_w0",
            EndRow::MomentBodyW0 => "moment_body_w0",
            EndRow::GaugeTorque => "gauge_torque",
            EndRow::GaugeTorqueBody => "gauge_torque_body",
        }
    }

    pub fn param_count(self) -> usize {
        match self {
            EndRow::Position => 4,
            EndRow::Rotation => 8,
            EndRow::RotationZero => 7,
            EndRow::Force | EndRow::ForceBody => 5,
            EndRow::Moment | EndRow::MomentBody => 8,
            EndRow::SpringTranslation => 6,
            EndRow::SpringRotation => 13,
            EndRow::UnitNorm | EndRow::QDotDq => 0,
            EndRow::RollGauge => 5,
            EndRow::MomentW0 | EndRow::MomentBodyW0 => 10,
            EndRow::GaugeTorque | EndRow::GaugeTorqueBody => 3,
        }
    }
}

/// A complete set of kernels: every element term and every end row.
///
/// The solver is generic over this trait; `spanrod::kernels::Generated` and
/// [`crate::reference::Reference`] implement it.
pub trait KernelSet: Sync {
    /// A short name for reports ("generated", "reference").
    fn name(&self) -> &'static str;
    fn element(&self, term: ElementTerm) -> &ElementKernel;
    fn end_row(&self, row: EndRow) -> &EndRowKernel;
}

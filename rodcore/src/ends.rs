//! End conditions (`MODEL.md` section 5): six directions per end, presets, the
//! paper's admissibility criteria, and the 7 types of the 729 combinations.
//!
//! Conventions: directions x, y, z are position components and rx, ry, rz
//! rotation-vector components `Log(q ⊗ conj(q_ref)) · a_k`, about the inertial
//! axes or the axes `a_k` of a user-given end frame. Loads are those the support
//! applies to the rod, dead (inertial axes) or follower (body axes).

use crate::error::EndConditionError;

/// One of the two ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum End {
    P0,
    PL,
}

impl End {
    pub fn name(self) -> &'static str {
        match self {
            End::P0 => "p0",
            End::PL => "pl",
        }
    }
    /// `-1` at P0, `+1` at PL: `side * n` is the force the support applies.
    pub fn side(self) -> f64 {
        match self {
            End::P0 => -1.0,
            End::PL => 1.0,
        }
    }
}

/// One of the six directions of an end.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Direction {
    X,
    Y,
    Z,
    Rx,
    Ry,
    Rz,
}

impl Direction {
    pub const ALL: [Direction; 6] =
        [Direction::X, Direction::Y, Direction::Z, Direction::Rx, Direction::Ry, Direction::Rz];

    pub fn name(self) -> &'static str {
        ["x", "y", "z", "rx", "ry", "rz"][self.index()]
    }

    pub fn index(self) -> usize {
        self as usize
    }

    /// Translation (x, y, z) or rotation (rx, ry, rz).
    pub fn is_rotation(self) -> bool {
        self.index() >= 3
    }

    /// Axis index 0..3 within its kind.
    pub fn axis(self) -> usize {
        self.index() % 3
    }
}

/// Axes in which a load is given.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LoadFrame {
    /// Inertial axes (or the end frame's axes): a dead load.
    #[default]
    Dead,
    /// Body axes of the end: a follower load.
    Follower,
}

/// What is prescribed in one direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Condition {
    /// The generalised displacement: position component (m) or rotation-vector
    /// component (rad).
    Displacement(f64),
    /// The generalised force the support applies: force (N) or moment (N m).
    Load { value: f64, frame: LoadFrame },
    /// An elastic support: load = `-stiffness (displacement - rest)`
    /// (N/m or N m/rad; `rest` in m or rad).
    Spring { stiffness: f64, rest: f64 },
}

impl Condition {
    /// Does this condition restrain the direction (a displacement or a spring)?
    pub fn restrains(&self) -> bool {
        !matches!(self, Condition::Load { .. })
    }
}

/// A preset: a familiar support, expanded into six conditions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Preset {
    /// All six displacements at the end's position and reference attitude.
    Clamped,
    /// All six loads zero.
    Free,
    /// Positions fixed, moments zero (a ball joint).
    Pinned,
    /// Positions fixed, rotation free about `axis` (moment zero), fixed about the
    /// two axes perpendicular to it.
    Hinge { axis: [f64; 3] },
    /// Free to translate along `axis` (force zero), everything else fixed.
    SlidingSleeve { axis: [f64; 3] },
    /// Position and tangent fixed, torque `torque` (N m) about `axis` given.
    Swivel { axis: [f64; 3], torque: f64 },
}

/// The user's description of one end: reference pose, optional end frame, an
/// optional preset and per-direction entries that override it.
#[derive(Clone, Debug, PartialEq)]
pub struct EndInput {
    /// Reference position (m), used by presets.
    pub position: [f64; 3],
    /// Reference attitude `q_ref` (scalar first, body to inertial), unit.
    pub attitude: [f64; 4],
    /// Axes of the end frame (rows: three orthonormal inertial vectors); `None`:
    /// the inertial axes. Presets with an axis set their own frame.
    pub frame: Option<[[f64; 3]; 3]>,
    pub preset: Option<Preset>,
    /// Per-direction entries. More than one entry for a direction breaks
    /// exclusion; none, with no preset, is an incomplete end.
    pub entries: [Vec<Condition>; 6],
}

/// A resolved end: reference pose, frame axes and one condition per direction.
#[derive(Clone, Debug, PartialEq)]
pub struct EndSpec {
    pub position: [f64; 3],
    pub attitude: [f64; 4],
    /// Rows are the axes `a_k` of directions x/rx, y/ry, z/rz.
    pub axes: [[f64; 3]; 3],
    pub conditions: [Condition; 6],
    /// The preset it came from, if any.
    pub preset: Option<Preset>,
}

/// Both ends, validated.
#[derive(Clone, Debug, PartialEq)]
pub struct EndConditions {
    pub p0: EndSpec,
    pub pl: EndSpec,
    /// Both ends pinned: the roll about the tangent is closed by the gauge
    /// unknown (`MODEL.md` section 5, "Beyond the 729").
    pub gauge: bool,
}

/// Which directions carry a displacement at each end: one of the 729.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Combination {
    pub p0: [bool; 6],
    pub pl: [bool; 6],
}

/// The 7 types: type `i` has `i` displacement directions at P0.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct BcType(pub u8);

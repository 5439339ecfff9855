//! End conditions (`docs/theory.md` section 5): six directions per end, presets, the
//! paper's admissibility criteria, and the 7 types of the 729 combinations.
//!
//! Conventions: directions x, y, z are position components and rx, ry, rz
//! rotation-vector components `Log(q ⊗ conj(q_ref)) · a_k`, about the inertial
//! axes or the axes `a_k` of a user-given end frame. Loads are those the support
//! applies to the rod, dead (inertial axes) or follower (body axes).

use std::fmt;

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
    /// The opposite end.
    pub fn other(self) -> End {
        match self {
            End::P0 => End::PL,
            End::PL => End::P0,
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
    pub const ALL: [Direction; 6] = [
        Direction::X,
        Direction::Y,
        Direction::Z,
        Direction::Rx,
        Direction::Ry,
        Direction::Rz,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Direction::X => "x",
            Direction::Y => "y",
            Direction::Z => "z",
            Direction::Rx => "rx",
            Direction::Ry => "ry",
            Direction::Rz => "rz",
        }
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
    /// unknown (`docs/theory.md` section 5, "Both ends pinned").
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

// ---------------------------------------------------------------------------
// Display and small constructors.

impl fmt::Display for End {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl fmt::Display for Direction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl Condition {
    /// A zero dead load: what "free" means in one direction.
    pub const FREE: Condition = Condition::Load {
        value: 0.0,
        frame: LoadFrame::Dead,
    };
}

impl EndInput {
    /// An end at `position` with reference attitude `attitude`, inertial axes and
    /// no entries: the preset (if any) supplies every direction.
    pub fn new(position: [f64; 3], attitude: [f64; 4], preset: Option<Preset>) -> EndInput {
        EndInput {
            position,
            attitude,
            frame: None,
            preset,
            entries: Default::default(),
        }
    }

    /// Adds one entry in `direction` (a second entry in the same direction is an
    /// exclusion error at [`resolve`], not a replacement, so that a doubled input
    /// is reported rather than silently dropped).
    pub fn with(mut self, direction: Direction, condition: Condition) -> EndInput {
        for (d, entries) in Direction::ALL.iter().zip(self.entries.iter_mut()) {
            if *d == direction {
                entries.push(condition);
            }
        }
        self
    }
}

// ---------------------------------------------------------------------------
// Presets.

impl Preset {
    /// Lower-case name, as used in messages.
    pub fn name(&self) -> &'static str {
        match self {
            Preset::Clamped => "clamped",
            Preset::Free => "free",
            Preset::Pinned => "pinned",
            Preset::Hinge { .. } => "hinge",
            Preset::SlidingSleeve { .. } => "sliding sleeve",
            Preset::Swivel { .. } => "swivel",
        }
    }

    /// The axis of a hinge, sleeve or swivel: such a preset sets the end frame
    /// itself (third axis along it), so the user may not give a frame as well.
    pub fn axis(&self) -> Option<[f64; 3]> {
        match self {
            Preset::Hinge { axis }
            | Preset::SlidingSleeve { axis }
            | Preset::Swivel { axis, .. } => Some(*axis),
            Preset::Clamped | Preset::Free | Preset::Pinned => None,
        }
    }

    /// The six conditions of the preset for an end at `position`, in the frame
    /// `axes` (rows `a_k`; for an axis preset the frame built by
    /// [`frame_about`]). Positions are prescribed as `a_k · position` so that the
    /// end stays where the user put it whatever the frame; rotations as zero, i.e.
    /// at the reference attitude.
    pub fn conditions(&self, axes: &[[f64; 3]; 3], position: [f64; 3]) -> [Condition; 6] {
        use Condition::Displacement as D;
        let [x, y, z] = axes.map(|a| dot(a, position));
        let free = Condition::FREE;
        match *self {
            Preset::Clamped => [D(x), D(y), D(z), D(0.0), D(0.0), D(0.0)],
            Preset::Free => [free; 6],
            Preset::Pinned => [D(x), D(y), D(z), free, free, free],
            Preset::Hinge { .. } => [D(x), D(y), D(z), D(0.0), D(0.0), free],
            Preset::SlidingSleeve { .. } => [D(x), D(y), free, D(0.0), D(0.0), D(0.0)],
            Preset::Swivel { torque, .. } => [
                D(x),
                D(y),
                D(z),
                D(0.0),
                D(0.0),
                Condition::Load {
                    value: torque,
                    frame: LoadFrame::Dead,
                },
            ],
        }
    }
}

/// The end frame of an axis preset: rows `a1, a2, a3`, right-handed, with
/// `a3 = axis / |axis|` and `a1` the inertial axis least aligned with `a3`
/// (lowest index on ties) made perpendicular to it, `a2 = a3 × a1`. Deterministic,
/// and for `axis` along +Z it is the identity. `None` for a zero or non-finite
/// axis.
pub fn frame_about(axis: [f64; 3]) -> Option<[[f64; 3]; 3]> {
    let a3 = unit(axis)?;
    let mut pick = 0;
    let mut smallest = f64::INFINITY;
    for (i, c) in a3.iter().enumerate() {
        if c.abs() < smallest {
            smallest = c.abs();
            pick = i;
        }
    }
    let mut e = [0.0; 3];
    for (i, c) in e.iter_mut().enumerate() {
        if i == pick {
            *c = 1.0;
        }
    }
    let along = dot(e, a3);
    let a1 = unit([
        e[0] - along * a3[0],
        e[1] - along * a3[1],
        e[2] - along * a3[2],
    ])?;
    let a2 = cross(a3, a1);
    Some([a1, a2, a3])
}

// ---------------------------------------------------------------------------
// Resolution and the criteria.

/// Tolerance on `|q_ref|`: within it the attitude is normalised silently (input
/// typed with a few digits), beyond it the input is taken to be a mistake.
pub const UNIT_TOLERANCE: f64 = 1e-6;

/// Tolerance on `|a_i · a_j - δ_ij|` for a user-given end frame.
pub const ORTHONORMAL_TOLERANCE: f64 = 1e-6;

/// Relative slack of the reachability check, so that ends placed exactly one
/// rod length apart (a taut straight rod) are not rejected for rounding in
/// `Σ v_k a_k`.
pub const REACH_TOLERANCE: f64 = 1e-12;

/// Validates both ends and expands them into one condition per direction.
///
/// Checks, in this order (each stage for P0, then PL; within an end in
/// direction order x..rz), so that the first error reported is deterministic:
/// 1. the rod length, when `inextensible` (needed for reachability);
/// 2. values: position, attitude, frame, swivel torque, entry values are finite
///    ([`EndConditionError::NonFinite`]); spring stiffnesses are positive and
///    finite ([`EndConditionError::NegativeStiffness`]);
/// 3. the reference attitude is unit within [`UNIT_TOLERANCE`] (then normalised);
/// 4. the frame: a preset axis is nonzero and finite and not combined with a
///    user frame; a user frame is orthonormal;
/// 5. per direction, exactly one quantity: an entry replaces the preset's
///    condition, two or more entries break exclusion, none and no preset is
///    incomplete;
/// 6. necessity, per direction index; pinned at both ends with only rotation
///    directions unrestrained is accepted with `gauge: true`;
/// 7. reachability, when `inextensible` and both ends' three translations are
///    displacements.
///
/// Necessity compares direction indices, as the paper's counting rule does,
/// even when the two ends use different frames. Coordination (and so the gauge
/// case's `m · d3` consistency) is left to the solver, which sees the loads.
pub fn resolve(
    p0: &EndInput,
    pl: &EndInput,
    inextensible: bool,
    length: f64,
) -> Result<EndConditions, EndConditionError> {
    if inextensible && !(length.is_finite() && length > 0.0) {
        return Err(EndConditionError::BadLength { length });
    }
    check_values(End::P0, p0)?;
    check_values(End::PL, pl)?;
    let q0 = unit_attitude(End::P0, p0.attitude)?;
    let ql = unit_attitude(End::PL, pl.attitude)?;
    let axes0 = end_axes(End::P0, p0)?;
    let axesl = end_axes(End::PL, pl)?;
    let c0 = end_conditions(End::P0, p0, &axes0)?;
    let cl = end_conditions(End::PL, pl, &axesl)?;

    let unrestrained: Vec<Direction> = Direction::ALL
        .iter()
        .zip(c0.iter().zip(cl.iter()))
        .filter(|(_, (a, b))| !a.restrains() && !b.restrains())
        .map(|(d, _)| *d)
        .collect();
    let both_pinned =
        matches!(p0.preset, Some(Preset::Pinned)) && matches!(pl.preset, Some(Preset::Pinned));
    let gauge =
        both_pinned && !unrestrained.is_empty() && unrestrained.iter().all(|d| d.is_rotation());
    if !gauge && let Some(direction) = unrestrained.first() {
        return Err(EndConditionError::Necessity {
            direction: *direction,
        });
    }

    let spec0 = EndSpec {
        position: p0.position,
        attitude: q0,
        axes: axes0,
        conditions: c0,
        preset: p0.preset,
    };
    let specl = EndSpec {
        position: pl.position,
        attitude: ql,
        axes: axesl,
        conditions: cl,
        preset: pl.preset,
    };

    if inextensible
        && let (Some(r0), Some(rl)) = (spec0.prescribed_position(), specl.prescribed_position())
    {
        let distance = norm([rl[0] - r0[0], rl[1] - r0[1], rl[2] - r0[2]]);
        if distance > length * (1.0 + REACH_TOLERANCE) {
            return Err(EndConditionError::Unreachable { distance, length });
        }
    }

    Ok(EndConditions {
        p0: spec0,
        pl: specl,
        gauge,
    })
}

/// Stage 2: every number the user typed is finite, springs are stiff.
fn check_values(end: End, input: &EndInput) -> Result<(), EndConditionError> {
    let non_finite = |what| EndConditionError::NonFinite {
        end,
        direction: None,
        what,
    };
    if !all_finite(&input.position) {
        return Err(non_finite("position"));
    }
    if !all_finite(&input.attitude) {
        return Err(non_finite("reference attitude"));
    }
    if let Some(frame) = &input.frame
        && !frame.iter().all(|a| all_finite(a))
    {
        return Err(non_finite("end frame"));
    }
    if let Some(Preset::Swivel { torque, .. }) = input.preset
        && !torque.is_finite()
    {
        return Err(non_finite("swivel torque"));
    }
    for (direction, entries) in Direction::ALL.iter().zip(input.entries.iter()) {
        let direction = *direction;
        for entry in entries {
            let bad = |what| EndConditionError::NonFinite {
                end,
                direction: Some(direction),
                what,
            };
            match *entry {
                Condition::Displacement(v) if !v.is_finite() => return Err(bad("displacement")),
                Condition::Load { value, .. } if !value.is_finite() => return Err(bad("load")),
                Condition::Spring { stiffness, .. }
                    if !(stiffness.is_finite() && stiffness > 0.0) =>
                {
                    return Err(EndConditionError::NegativeStiffness {
                        end,
                        direction,
                        value: stiffness,
                    });
                }
                Condition::Spring { rest, .. } if !rest.is_finite() => {
                    return Err(bad("spring rest value"));
                }
                _ => {}
            }
        }
    }
    Ok(())
}

/// Stage 3: `q_ref / |q_ref|`, or `NotUnit` beyond [`UNIT_TOLERANCE`].
fn unit_attitude(end: End, q: [f64; 4]) -> Result<[f64; 4], EndConditionError> {
    let n = norm4(q);
    if (n - 1.0).abs() <= UNIT_TOLERANCE {
        Ok(q.map(|c| c / n))
    } else {
        Err(EndConditionError::NotUnit { end, norm: n })
    }
}

/// Stage 4: the end frame (rows `a_k`): the preset's, the user's, or inertial.
fn end_axes(end: End, input: &EndInput) -> Result<[[f64; 3]; 3], EndConditionError> {
    let bad = |what| EndConditionError::BadAxis { end, what };
    match (input.preset.as_ref().and_then(Preset::axis), input.frame) {
        (Some(_), Some(_)) => Err(bad(match input.preset {
            Some(Preset::Hinge { .. }) => {
                "a frame and a hinge axis were both given; the hinge sets the frame"
            }
            Some(Preset::SlidingSleeve { .. }) => {
                "a frame and a sliding-sleeve axis were both given; the sleeve sets the frame"
            }
            _ => "a frame and a swivel axis were both given; the swivel sets the frame",
        })),
        (Some(axis), None) => frame_about(axis).ok_or_else(|| {
            bad(match input.preset {
                Some(Preset::Hinge { .. }) => "the hinge axis is zero or not finite",
                Some(Preset::SlidingSleeve { .. }) => {
                    "the sliding-sleeve axis is zero or not finite"
                }
                _ => "the swivel axis is zero or not finite",
            })
        }),
        (None, Some(frame)) => {
            if is_orthonormal(&frame) {
                Ok(frame)
            } else {
                Err(bad(
                    "the end frame's rows are not orthonormal (tolerance 1e-6)",
                ))
            }
        }
        (None, None) => Ok(IDENTITY),
    }
}

/// Stage 5: one condition per direction; an entry replaces the preset's.
fn end_conditions(
    end: End,
    input: &EndInput,
    axes: &[[f64; 3]; 3],
) -> Result<[Condition; 6], EndConditionError> {
    let from_preset: [Option<Condition>; 6] = match &input.preset {
        Some(preset) => preset.conditions(axes, input.position).map(Some),
        None => [None; 6],
    };
    let mut out = [Condition::FREE; 6];
    for (((direction, entries), preset), slot) in Direction::ALL
        .iter()
        .zip(input.entries.iter())
        .zip(from_preset)
        .zip(out.iter_mut())
    {
        let direction = *direction;
        *slot = match (entries.as_slice(), preset) {
            ([one], _) => *one,
            ([], Some(c)) => c,
            ([], None) => return Err(EndConditionError::Incomplete { end, direction }),
            (many, _) => {
                return Err(EndConditionError::Exclusion {
                    end,
                    direction,
                    count: many.len(),
                });
            }
        };
    }
    Ok(out)
}

impl EndSpec {
    /// A clamped end in inertial axes: all six displacements, at `position`
    /// (m) and the reference `attitude` (body to inertial).
    pub fn clamped(position: [f64; 3], attitude: [f64; 4]) -> EndSpec {
        let mut conditions = [Condition::Displacement(0.0); 6];
        for k in 0..3 {
            conditions[k] = Condition::Displacement(position[k]);
        }
        EndSpec {
            position,
            attitude,
            axes: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            conditions,
            preset: Some(Preset::Clamped),
        }
    }

    /// A free end loaded by the dead force `force` (N, inertial axes) and the
    /// moment `moment` (N m) in `moment_frame`: all six loads prescribed.
    pub fn loaded(
        position: [f64; 3],
        attitude: [f64; 4],
        force: [f64; 3],
        moment: [f64; 3],
        moment_frame: LoadFrame,
    ) -> EndSpec {
        let mut conditions = [Condition::FREE; 6];
        for k in 0..3 {
            conditions[k] = Condition::Load {
                value: force[k],
                frame: LoadFrame::Dead,
            };
            conditions[3 + k] = Condition::Load {
                value: moment[k],
                frame: moment_frame,
            };
        }
        EndSpec {
            position,
            attitude,
            axes: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            conditions,
            preset: None,
        }
    }

    /// The end position fixed by the conditions, `Σ v_k a_k`, when all three
    /// translations are displacements (a spring leaves it to the solution).
    pub fn prescribed_position(&self) -> Option<[f64; 3]> {
        match self.conditions {
            [
                Condition::Displacement(v1),
                Condition::Displacement(v2),
                Condition::Displacement(v3),
                ..,
            ] => {
                let [a1, a2, a3] = self.axes;
                Some([
                    v1 * a1[0] + v2 * a2[0] + v3 * a3[0],
                    v1 * a1[1] + v2 * a2[1] + v3 * a3[1],
                    v1 * a1[2] + v2 * a2[2] + v3 * a3[2],
                ])
            }
            _ => None,
        }
    }

    /// Which directions this end restrains (displacement or spring).
    pub fn restrained(&self) -> [bool; 6] {
        self.conditions.map(|c| c.restrains())
    }
}

impl EndConditions {
    /// Where each end restrains (displacement or spring). For a gauge case
    /// (pinned-pinned) this is outside the 729: [`Combination::index`] is `None`.
    pub fn combination(&self) -> Combination {
        Combination {
            p0: self.p0.restrained(),
            pl: self.pl.restrained(),
        }
    }

    /// The type: the number of restrained directions at P0.
    pub fn bc_type(&self) -> BcType {
        self.combination().bc_type()
    }
}

// ---------------------------------------------------------------------------
// The 729 combinations and the 7 types.

impl Combination {
    /// 3^6: each direction restrained at P0 only, at PL only, or at both.
    pub const COUNT: usize = 729;

    /// The 729 admissible combinations, in the order of [`Combination::index`]:
    /// first clamped-free (P0 everywhere), last clamped-clamped.
    pub fn all() -> impl Iterator<Item = Combination> {
        (0..Self::COUNT).filter_map(Self::from_index)
    }

    /// Base-3 numbering with x the most significant digit; per direction
    /// 0 = P0 only, 1 = PL only, 2 = both. `None` beyond 728.
    pub fn from_index(index: usize) -> Option<Combination> {
        if index >= Self::COUNT {
            return None;
        }
        let mut p0 = [false; 6];
        let mut pl = [false; 6];
        let mut rest = index;
        for (a, b) in p0.iter_mut().zip(pl.iter_mut()).rev() {
            (*a, *b) = match rest % 3 {
                0 => (true, false),
                1 => (false, true),
                _ => (true, true),
            };
            rest /= 3;
        }
        Some(Combination { p0, pl })
    }

    /// The inverse of [`Combination::from_index`]; `None` when some direction is
    /// restrained at neither end (necessity broken, e.g. pinned-pinned).
    pub fn index(&self) -> Option<usize> {
        self.p0
            .iter()
            .zip(self.pl.iter())
            .try_fold(0, |acc, (a, b)| {
                let digit = match (a, b) {
                    (true, false) => 0,
                    (false, true) => 1,
                    (true, true) => 2,
                    (false, false) => return None,
                };
                Some(acc * 3 + digit)
            })
    }

    /// Every direction restrained at one end at least (the necessity rule).
    pub fn is_admissible(&self) -> bool {
        self.index().is_some()
    }

    /// The type: the number of displacement directions at P0.
    pub fn bc_type(&self) -> BcType {
        // At most 6, so the cast is exact.
        BcType(self.p0.iter().filter(|r| **r).count() as u8)
    }

    /// The restrained directions at each end, e.g. `p0[x y z rx ry rz] pl[-]`.
    pub fn label(&self) -> String {
        fn list(restrained: &[bool; 6]) -> String {
            let names: Vec<&str> = Direction::ALL
                .iter()
                .zip(restrained.iter())
                .filter(|(_, r)| **r)
                .map(|(d, _)| d.name())
                .collect();
            if names.is_empty() {
                "-".to_string()
            } else {
                names.join(" ")
            }
        }
        format!("p0[{}] pl[{}]", list(&self.p0), list(&self.pl))
    }
}

impl fmt::Display for Combination {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.label())
    }
}

impl BcType {
    pub const ALL: [BcType; 7] = [
        BcType(0),
        BcType(1),
        BcType(2),
        BcType(3),
        BcType(4),
        BcType(5),
        BcType(6),
    ];

    /// Combinations of this type: C(6, i) 2^i (choose the i directions held at
    /// P0; each must also be held or not at PL, while the other 6 - i must be
    /// held at PL). 0 for i > 6.
    pub fn count(self) -> usize {
        let i = usize::from(self.0);
        if i > 6 {
            return 0;
        }
        let binomial = (0..i).fold(1, |acc, k| acc * (6 - k) / (k + 1));
        binomial << i
    }

    /// One familiar member of the type (each checked by a test to resolve into
    /// this type).
    pub fn familiar(self) -> &'static str {
        match self.0 {
            0 => "free-clamped (P0 free, PL clamped)",
            1 => "P0 on a frictionless floor (only z held), PL clamped",
            2 => {
                "P0 in a guide ring (x and y held; free to slide along z and to rotate), PL clamped"
            }
            3 => "pinned at P0, clamped at PL",
            4 => "cylindrical joint at P0 (slides along z and spins about it), PL clamped",
            5 => "swivel at P0 (position and tangent held, free to spin about z), PL clamped",
            6 => "clamped-free cantilever (P0 clamped, PL free)",
            _ => "not a type (types are 0 to 6)",
        }
    }
}

impl fmt::Display for BcType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "type {}", self.0)
    }
}

// ---------------------------------------------------------------------------
// Small vector helpers (no indexing that could panic on user input).

const IDENTITY: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|c| c.is_finite())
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

/// Euclidean norm scaled by the largest component, so that neither tiny nor
/// huge finite inputs under- or overflow into a false zero or infinity.
fn scaled_norm(v: &[f64]) -> f64 {
    let m = v.iter().fold(0.0_f64, |m, c| m.max(c.abs()));
    if m == 0.0 || !m.is_finite() {
        return m;
    }
    m * v.iter().map(|c| (c / m) * (c / m)).sum::<f64>().sqrt()
}

fn norm(v: [f64; 3]) -> f64 {
    scaled_norm(&v)
}

fn norm4(q: [f64; 4]) -> f64 {
    scaled_norm(&q)
}

/// `v / |v|`, or `None` for a zero or non-finite vector.
fn unit(v: [f64; 3]) -> Option<[f64; 3]> {
    if !all_finite(&v) {
        return None;
    }
    let m = v.iter().fold(0.0_f64, |m, c| m.max(c.abs()));
    if m == 0.0 {
        return None;
    }
    let s = v.map(|c| c / m);
    let n = norm(s);
    Some(s.map(|c| c / n))
}

fn is_orthonormal(frame: &[[f64; 3]; 3]) -> bool {
    frame.iter().enumerate().all(|(i, a)| {
        frame.iter().enumerate().all(|(j, b)| {
            let delta = if i == j { 1.0 } else { 0.0 };
            (dot(*a, *b) - delta).abs() < ORTHONORMAL_TOLERANCE
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    const Q1: [f64; 4] = [1.0, 0.0, 0.0, 0.0];
    const ORIGIN: [f64; 3] = [0.0, 0.0, 0.0];
    const TIP: [f64; 3] = [0.0, 0.0, 10.0];

    fn at(position: [f64; 3], preset: Preset) -> EndInput {
        EndInput::new(position, Q1, Some(preset))
    }

    fn d(v: f64) -> Condition {
        Condition::Displacement(v)
    }

    fn ok(p0: &EndInput, pl: &EndInput) -> EndConditions {
        match resolve(p0, pl, true, 10.0) {
            Ok(c) => c,
            Err(e) => panic!("unexpected error: {e}"),
        }
    }

    fn err(p0: &EndInput, pl: &EndInput) -> EndConditionError {
        match resolve(p0, pl, true, 10.0) {
            Ok(c) => panic!("unexpected success: {}", c.combination()),
            Err(e) => e,
        }
    }

    #[test]
    fn counts_per_type_match_formula_and_sum_to_729() {
        let mut counts = [0usize; 7];
        for c in Combination::all() {
            counts[usize::from(c.bc_type().0)] += 1;
        }
        assert_eq!(counts, [1, 12, 60, 160, 240, 192, 64]);
        for t in BcType::ALL {
            assert_eq!(t.count(), counts[usize::from(t.0)], "{t}");
        }
        assert_eq!(BcType::ALL.iter().map(|t| t.count()).sum::<usize>(), 729);
        assert_eq!(Combination::all().count(), Combination::COUNT);
        assert_eq!(BcType(7).count(), 0);
    }

    #[test]
    fn combinations_are_distinct_admissible_and_numbered() {
        let all: Vec<Combination> = Combination::all().collect();
        let set: HashSet<Combination> = all.iter().copied().collect();
        assert_eq!(set.len(), 729);
        let labels: HashSet<String> = all.iter().map(Combination::label).collect();
        assert_eq!(labels.len(), 729);
        for (i, c) in all.iter().enumerate() {
            assert!(c.is_admissible());
            assert_eq!(c.index(), Some(i));
            // 12 conditions in all: 6 at each end is the total of displacements
            // and loads; restrained directions are between 6 and 12.
            let held = c.p0.iter().chain(c.pl.iter()).filter(|r| **r).count();
            assert!((6..=12).contains(&held));
        }
        assert_eq!(Combination::from_index(729), None);
        assert_eq!(
            Combination {
                p0: [true, true, true, true, true, false],
                pl: [false, true, true, true, true, false]
            }
            .index(),
            None
        );
    }

    #[test]
    fn labels_and_order_are_fixed() {
        let all: Vec<Combination> = Combination::all().collect();
        assert_eq!(all[0].label(), "p0[x y z rx ry rz] pl[-]");
        assert_eq!(all[1].label(), "p0[x y z rx ry] pl[rz]");
        assert_eq!(all[2].label(), "p0[x y z rx ry rz] pl[rz]");
        assert_eq!(all[728].label(), "p0[x y z rx ry rz] pl[x y z rx ry rz]");
        assert_eq!(format!("{}", all[0]), all[0].label());
        assert_eq!(BcType(3).to_string(), "type 3");
    }

    #[test]
    fn familiar_members_classify_into_their_types() {
        let clamped_tip = at(TIP, Preset::Clamped);
        let free = Preset::Free;
        let members: [(BcType, EndInput, EndInput); 7] = [
            (BcType(0), at(ORIGIN, free), clamped_tip.clone()),
            (
                BcType(1),
                at(ORIGIN, free).with(Direction::Z, d(0.0)),
                clamped_tip.clone(),
            ),
            (
                BcType(2),
                at(ORIGIN, free)
                    .with(Direction::X, d(0.0))
                    .with(Direction::Y, d(0.0)),
                clamped_tip.clone(),
            ),
            (BcType(3), at(ORIGIN, Preset::Pinned), clamped_tip.clone()),
            (
                BcType(4),
                at(
                    ORIGIN,
                    Preset::SlidingSleeve {
                        axis: [0.0, 0.0, 1.0],
                    },
                )
                .with(Direction::Rz, Condition::FREE),
                clamped_tip.clone(),
            ),
            (
                BcType(5),
                at(
                    ORIGIN,
                    Preset::Swivel {
                        axis: [0.0, 0.0, 1.0],
                        torque: 0.0,
                    },
                ),
                clamped_tip.clone(),
            ),
            (BcType(6), at(ORIGIN, Preset::Clamped), at(TIP, free)),
        ];
        for (t, p0, pl) in &members {
            let resolved = ok(p0, pl);
            assert_eq!(resolved.bc_type(), *t, "{}", t.familiar());
            assert!(resolved.combination().is_admissible(), "{}", t.familiar());
            assert!(!resolved.gauge);
        }
        // Type 0 and 6 are the single members the text names.
        assert_eq!(
            ok(&members[6].1, &members[6].2).combination().index(),
            Some(0)
        );
        assert!(BcType::ALL.iter().all(|t| !t.familiar().starts_with("not")));
        assert_eq!(BcType(9).familiar(), "not a type (types are 0 to 6)");
    }

    #[test]
    fn clamped_free_pinned_expand_as_specified() {
        let p = [1.0, 2.0, 3.0];
        let free = Condition::FREE;
        let c = ok(&at(p, Preset::Clamped), &at(TIP, Preset::Free));
        assert_eq!(
            c.p0.conditions,
            [d(1.0), d(2.0), d(3.0), d(0.0), d(0.0), d(0.0)]
        );
        assert_eq!(c.p0.axes, IDENTITY);
        assert_eq!(c.pl.conditions, [free; 6]);
        assert_eq!(c.p0.preset, Some(Preset::Clamped));
        let c = ok(&at(p, Preset::Pinned), &at(TIP, Preset::Clamped));
        assert_eq!(c.p0.conditions, [d(1.0), d(2.0), d(3.0), free, free, free]);

        // A user frame: the clamp's positions are a_k · position, so the
        // prescribed position is the input position.
        let frame = [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]];
        let mut p0 = at(p, Preset::Clamped);
        p0.frame = Some(frame);
        let c = ok(&p0, &at(TIP, Preset::Free));
        assert_eq!(c.p0.axes, frame);
        assert_eq!(c.p0.conditions[..3], [d(2.0), d(3.0), d(1.0)]);
        assert_eq!(c.p0.prescribed_position(), Some(p));
    }

    fn assert_frame_about(axes: &[[f64; 3]; 3], axis: [f64; 3]) {
        assert!(is_orthonormal(axes));
        let n = norm(axis);
        for k in 0..3 {
            assert!((axes[2][k] - axis[k] / n).abs() < 1e-15);
        }
        let c = cross(axes[0], axes[1]);
        for k in 0..3 {
            assert!((c[k] - axes[2][k]).abs() < 1e-15, "right-handed");
        }
    }

    #[test]
    fn axis_presets_expand_and_set_their_frame() {
        let free = Condition::FREE;
        let p = [1.0, 2.0, 3.0];
        let axis = [0.0, 0.0, 2.0];
        let c = ok(&at(p, Preset::Hinge { axis }), &at(TIP, Preset::Clamped));
        assert_eq!(c.p0.axes, IDENTITY);
        assert_eq!(
            c.p0.conditions,
            [d(1.0), d(2.0), d(3.0), d(0.0), d(0.0), free]
        );

        let c = ok(
            &at(p, Preset::SlidingSleeve { axis }),
            &at(TIP, Preset::Clamped),
        );
        assert_eq!(
            c.p0.conditions,
            [d(1.0), d(2.0), free, d(0.0), d(0.0), d(0.0)]
        );
        assert_eq!(c.p0.prescribed_position(), None);

        let torque = 7.5;
        let c = ok(
            &at(p, Preset::Swivel { axis, torque }),
            &at(TIP, Preset::Clamped),
        );
        assert_eq!(
            c.p0.conditions,
            [
                d(1.0),
                d(2.0),
                d(3.0),
                d(0.0),
                d(0.0),
                Condition::Load {
                    value: torque,
                    frame: LoadFrame::Dead
                }
            ]
        );

        // A tilted axis: frame third axis along it, positions still at `p`.
        for axis in [
            [1.0, 0.0, 0.0],
            [0.0, -3.0, 0.0],
            [1.0, 2.0, -2.0],
            [1e-200, 1e-200, 0.0],
        ] {
            let c = ok(&at(p, Preset::Hinge { axis }), &at(TIP, Preset::Clamped));
            assert_frame_about(&c.p0.axes, axis);
            let r = c.p0.prescribed_position().unwrap_or([f64::NAN; 3]);
            for k in 0..3 {
                assert!((r[k] - p[k]).abs() < 1e-14, "{axis:?}");
            }
            assert_eq!(frame_about(axis), Some(c.p0.axes), "deterministic");
        }
        assert_eq!(frame_about([0.0, 0.0, 1.0]), Some(IDENTITY));
        assert_eq!(frame_about([0.0; 3]), None);
        assert_eq!(frame_about([f64::NAN, 0.0, 1.0]), None);
    }

    #[test]
    fn entry_overrides_preset_direction() {
        let spring = Condition::Spring {
            stiffness: 1e3,
            rest: 0.1,
        };
        let load = Condition::Load {
            value: -5.0,
            frame: LoadFrame::Follower,
        };
        let p0 = at(ORIGIN, Preset::Clamped)
            .with(Direction::Z, spring)
            .with(Direction::Rx, load);
        let c = ok(&p0, &at(TIP, Preset::Clamped));
        assert_eq!(
            c.p0.conditions,
            [d(0.0), d(0.0), spring, load, d(0.0), d(0.0)]
        );
        // The spring still restrains; the load does not.
        assert_eq!(c.combination().p0, [true, true, true, false, true, true]);
        assert_eq!(c.p0.prescribed_position(), None);
    }

    #[test]
    fn entries_without_preset_are_complete() {
        let mut p0 = EndInput::new(ORIGIN, Q1, None);
        for dir in Direction::ALL {
            p0 = p0.with(
                dir,
                Condition::Spring {
                    stiffness: 1.0,
                    rest: 0.0,
                },
            );
        }
        let c = ok(&p0, &at(TIP, Preset::Free));
        assert_eq!(c.bc_type(), BcType(6));
        assert_eq!(c.p0.preset, None);
    }

    #[test]
    fn two_entries_are_exclusion_even_over_a_preset() {
        let p0 = at(ORIGIN, Preset::Clamped)
            .with(Direction::Ry, d(0.0))
            .with(Direction::Ry, Condition::FREE);
        assert_eq!(
            err(&p0, &at(TIP, Preset::Free)),
            EndConditionError::Exclusion {
                end: End::P0,
                direction: Direction::Ry,
                count: 2
            }
        );
    }

    #[test]
    fn pinned_pinned_resolves_with_gauge() {
        let c = ok(&at(ORIGIN, Preset::Pinned), &at(TIP, Preset::Pinned));
        assert!(c.gauge);
        assert_eq!(c.combination().index(), None);
        assert_eq!(c.bc_type(), BcType(3));
        // With overrides that leave only some rotations unrestrained: still gauge.
        let p0 = at(ORIGIN, Preset::Pinned).with(Direction::Rz, d(0.0));
        assert!(ok(&p0, &at(TIP, Preset::Pinned)).gauge);
        // Overrides restraining every rotation: an ordinary member, no gauge.
        let p0 = at(ORIGIN, Preset::Pinned)
            .with(Direction::Rx, d(0.0))
            .with(Direction::Ry, d(0.0))
            .with(Direction::Rz, d(0.0));
        let c = ok(&p0, &at(TIP, Preset::Pinned));
        assert!(!c.gauge);
        assert_eq!(c.bc_type(), BcType(6));
        // A translation unrestrained at both ends is never covered by the gauge.
        let p0 = at(ORIGIN, Preset::Pinned).with(Direction::Y, Condition::FREE);
        let pl = at(TIP, Preset::Pinned).with(Direction::Y, Condition::FREE);
        assert_eq!(
            err(&p0, &pl),
            EndConditionError::Necessity {
                direction: Direction::Y
            }
        );
    }

    #[test]
    fn pinned_with_other_end_not_pinned_fails_necessity() {
        let p0 = at(ORIGIN, Preset::Pinned);
        assert_eq!(
            err(&p0, &at(TIP, Preset::Free)),
            EndConditionError::Necessity {
                direction: Direction::Rx
            }
        );
        // A hinge holds rx, ry but not rz: rz is free at both ends.
        assert_eq!(
            err(
                &p0,
                &at(
                    TIP,
                    Preset::Hinge {
                        axis: [0.0, 0.0, 1.0]
                    }
                )
            ),
            EndConditionError::Necessity {
                direction: Direction::Rz
            }
        );
        // The same ends, swapped: the gauge needs both ends pinned.
        assert_eq!(
            err(&at(ORIGIN, Preset::Free), &at(TIP, Preset::Pinned)),
            EndConditionError::Necessity {
                direction: Direction::Rx
            }
        );
    }

    #[test]
    fn attitude_within_tolerance_is_normalised() {
        let mut p0 = at(ORIGIN, Preset::Clamped);
        p0.attitude = [1.0 + 5e-7, 0.0, 0.0, 0.0];
        let c = ok(&p0, &at(TIP, Preset::Free));
        assert_eq!(c.p0.attitude, Q1);
        let h = 0.5 * (1.0 - 4e-7);
        p0.attitude = [h, h, -h, h];
        let c = ok(&p0, &at(TIP, Preset::Free));
        assert!((norm4(c.p0.attitude) - 1.0).abs() < 1e-15);
        assert!((c.p0.attitude[2] + 0.5).abs() < 1e-15);

        p0.attitude = [1.00001, 0.0, 0.0, 0.0];
        assert_eq!(
            err(&p0, &at(TIP, Preset::Free)),
            EndConditionError::NotUnit {
                end: End::P0,
                norm: 1.00001
            }
        );
        p0.attitude = [0.0; 4];
        assert_eq!(
            err(&p0, &at(TIP, Preset::Free)),
            EndConditionError::NotUnit {
                end: End::P0,
                norm: 0.0
            }
        );
    }

    #[test]
    fn reachability_only_when_inextensible_and_both_positions_fixed() {
        let p0 = at(ORIGIN, Preset::Clamped);
        let far = at([0.0, 0.0, 12.0], Preset::Clamped);
        assert_eq!(
            resolve(&p0, &far, true, 10.0),
            Err(EndConditionError::Unreachable {
                distance: 12.0,
                length: 10.0
            })
        );
        assert!(resolve(&p0, &far, false, f64::NAN).is_ok());
        // Exactly one length apart: a taut straight rod, reachable.
        assert!(resolve(&p0, &at(TIP, Preset::Clamped), true, 10.0).is_ok());
        // A sleeve leaves z free: no position to compare.
        let sleeve = at(
            [0.0, 0.0, 12.0],
            Preset::SlidingSleeve {
                axis: [0.0, 0.0, 1.0],
            },
        );
        assert!(resolve(&p0, &sleeve, true, 10.0).is_ok());
        // Positions given in a rotated frame count too: 12 along a2 = Z.
        let mut pl = EndInput::new(ORIGIN, Q1, Some(Preset::Clamped))
            .with(Direction::X, d(0.0))
            .with(Direction::Y, d(12.0))
            .with(Direction::Z, d(0.0));
        pl.frame = Some([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]);
        assert_eq!(
            resolve(&p0, &pl, true, 10.0),
            Err(EndConditionError::Unreachable {
                distance: 12.0,
                length: 10.0
            })
        );
    }

    #[test]
    fn first_error_is_deterministic() {
        let bare = EndInput::new(ORIGIN, Q1, None);
        // Both ends incomplete everywhere: p0, x first.
        assert_eq!(
            err(&bare, &bare),
            EndConditionError::Incomplete {
                end: End::P0,
                direction: Direction::X
            }
        );
        // p0 complete but for rz, pl incomplete: p0's rz still comes first.
        let mut p0 = bare.clone();
        for dir in &Direction::ALL[..5] {
            p0 = p0.with(*dir, d(0.0));
        }
        assert_eq!(
            err(&p0, &bare),
            EndConditionError::Incomplete {
                end: End::P0,
                direction: Direction::Rz
            }
        );
        // A value error at pl is reported before a structural error at p0.
        let mut pl = at(TIP, Preset::Free);
        pl.position[1] = f64::INFINITY;
        assert_eq!(
            err(&bare, &pl),
            EndConditionError::NonFinite {
                end: End::PL,
                direction: None,
                what: "position"
            }
        );
        // Several necessity failures: the first direction.
        assert_eq!(
            err(&at(ORIGIN, Preset::Free), &at(TIP, Preset::Free)),
            EndConditionError::Necessity {
                direction: Direction::X
            }
        );
    }

    #[test]
    fn frames_and_axes_are_checked() {
        let mut p0 = at(
            ORIGIN,
            Preset::Hinge {
                axis: [0.0, 0.0, 1.0],
            },
        );
        p0.frame = Some(IDENTITY);
        assert!(matches!(
            err(&p0, &at(TIP, Preset::Clamped)),
            EndConditionError::BadAxis { end: End::P0, .. }
        ));
        let mut p0 = at(ORIGIN, Preset::Clamped);
        p0.frame = Some([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0 + 2e-6]]);
        assert!(matches!(
            err(&p0, &at(TIP, Preset::Free)),
            EndConditionError::BadAxis { end: End::P0, .. }
        ));
        p0.frame = Some([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0 + 2e-7]]);
        assert!(resolve(&p0, &at(TIP, Preset::Free), true, 10.0).is_ok());
        for preset in [
            Preset::Hinge { axis: [0.0; 3] },
            Preset::SlidingSleeve {
                axis: [f64::NAN, 0.0, 1.0],
            },
            Preset::Swivel {
                axis: [0.0, f64::INFINITY, 0.0],
                torque: 0.0,
            },
        ] {
            assert!(matches!(
                err(&at(ORIGIN, preset), &at(TIP, Preset::Clamped)),
                EndConditionError::BadAxis { end: End::P0, .. }
            ));
        }
    }

    #[test]
    fn display_of_ends_and_directions() {
        assert_eq!(End::PL.to_string(), "pl");
        let names: Vec<String> = Direction::ALL.iter().map(|d| d.to_string()).collect();
        assert_eq!(names, ["x", "y", "z", "rx", "ry", "rz"]);
        for (i, dir) in Direction::ALL.iter().enumerate() {
            assert_eq!(dir.index(), i);
            assert_eq!(dir.axis(), i % 3);
            assert_eq!(dir.is_rotation(), i >= 3);
        }
    }
}

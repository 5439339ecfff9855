//! The errors of resolving end conditions.

use std::fmt;

use super::{Direction, End};

/// An end-condition set that breaks one of the paper's admissibility criteria
/// (`docs/theory.md` section 5), or is not a valid input at all. Each variant names
/// the end and direction concerned so that a message can point at the one
/// entry to change. Coordination is not checked here: it needs the loads and
/// the solution, so the solver reports it.
#[derive(Clone, Debug, PartialEq)]
pub enum EndConditionError {
    /// Correspondence and exclusion: `count` (two or more) quantities were given
    /// in one direction at one end, e.g. a displacement and its force.
    Exclusion {
        /// The end concerned.
        end: End,
        /// The direction concerned.
        direction: Direction,
        /// How many quantities were given there.
        count: usize,
    },
    /// Loads of one kind (forces, or moments) written at one end in both
    /// frames: `dead` in inertial axes, `follower` in body axes.
    MixedFrames {
        /// The end concerned.
        end: End,
        /// A direction written as a dead (inertial) load.
        dead: Direction,
        /// A direction of the same kind written as a follower (body) load.
        follower: Direction,
    },
    /// No quantity in a direction and no preset to supply one.
    Incomplete {
        /// The end concerned.
        end: End,
        /// The direction with no quantity.
        direction: Direction,
    },
    /// Necessity: a direction restrained (displacement or spring) at neither
    /// end, i.e. a force at both ends, and the restraints of the other
    /// directions (with their arms between the ends) leave a rigid motion free
    /// other than the pinned-pinned roll about the chord.
    Necessity {
        /// The direction restrained at neither end.
        direction: Direction,
    },
    /// Both end positions are prescribed `distance` apart, more than the
    /// inextensible rod's `length`.
    Unreachable {
        /// Distance between the two prescribed end positions (m).
        distance: f64,
        /// The rod length (m).
        length: f64,
    },
    /// Both end positions prescribed exactly one rod length apart on an
    /// inextensible rod: the straight, taut rod is the only shape, and its
    /// tension is undetermined (unbounded under any load across it).
    Taut {
        /// Distance between the two prescribed end positions (m).
        distance: f64,
        /// The rod length (m).
        length: f64,
    },
    /// The reference attitude's norm is more than 1e-6 away from 1 (or zero).
    NotUnit {
        /// The end concerned.
        end: End,
        /// Norm of the given reference attitude.
        norm: f64,
    },
    /// A preset axis is zero or not finite, a frame was given together with a
    /// preset that sets its own, or a frame is not orthonormal.
    BadAxis {
        /// The end concerned.
        end: End,
        /// What is wrong with the axis or frame.
        what: &'static str,
    },
    /// A NaN or infinity in `what` (in `direction`'s entry when given).
    NonFinite {
        /// The end concerned.
        end: End,
        /// The direction whose entry holds the value; `None`: the end's position,
        /// attitude, frame or swivel torque.
        direction: Option<Direction>,
        /// The quantity that is not finite.
        what: &'static str,
    },
    /// A spring whose stiffness is not positive and finite: zero is no spring
    /// at all and a negative one is unstable.
    NegativeStiffness {
        /// The end concerned.
        end: End,
        /// The direction of the spring.
        direction: Direction,
        /// The given stiffness (N/m or N m/rad).
        value: f64,
    },
    /// The rod length given for the reachability check is not positive and
    /// finite.
    BadLength {
        /// The given rod length (m).
        length: f64,
    },
}

impl fmt::Display for EndConditionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use EndConditionError as E;
        match self {
            E::Exclusion {
                end,
                direction,
                count,
            } => write!(
                f,
                "{end}, direction {direction}: correspondence and exclusion: {count} quantities \
                 given, exactly one of a displacement, a load or a spring is allowed"
            ),
            E::MixedFrames {
                end,
                dead,
                follower,
            } => write!(
                f,
                "{end}: {dead} is an inertial (dead) load and {follower} a body (follower) load: \
                 write the loads of one kind at one end in one frame, e.g. {dead} = {{ {what} = \
                 ..., frame = \"body\" }}",
                what = if dead.is_rotation() {
                    "moment"
                } else {
                    "force"
                }
            ),
            E::Incomplete { end, direction } => write!(
                f,
                "{end}, direction {direction}: incomplete end: no quantity given and no preset \
                 to supply one"
            ),
            E::Necessity { direction } => write!(
                f,
                "direction {direction}: necessity: no displacement or spring at either end, \
                 and the restraints in the other directions leave a rigid motion free"
            ),
            E::Unreachable { distance, length } => write!(
                f,
                "unreachable: the prescribed end positions are {distance} m apart, farther than \
                 the inextensible rod's length {length} m"
            ),
            E::Taut { distance, length } => write!(
                f,
                "taut: the prescribed end positions are {distance} m apart, the inextensible rod's \
                 whole length {length} m: the rod can only be straight, and its tension is \
                 undetermined (unbounded under any load across it); shorten the chord, leave one \
                 end free along it (a force or a spring), or make the rod extensible"
            ),
            E::NotUnit { end, norm } => write!(
                f,
                "{end}: reference attitude has norm {norm}, not 1 (a unit quaternion within 1e-6 \
                 is required)"
            ),
            E::BadAxis { end, what } => write!(f, "{end}: bad axis: {what}"),
            E::NonFinite {
                end,
                direction: None,
                what,
            } => {
                write!(f, "{end}: non-finite {what} (NaN or infinity)")
            }
            E::NonFinite {
                end,
                direction: Some(direction),
                what,
            } => {
                write!(
                    f,
                    "{end}, direction {direction}: non-finite {what} (NaN or infinity)"
                )
            }
            E::NegativeStiffness {
                end,
                direction,
                value,
            } => write!(
                f,
                "{end}, direction {direction}: spring stiffness {value} must be positive and finite"
            ),
            E::BadLength { length } => write!(
                f,
                "rod length {length} m must be positive and finite (needed for the reachability \
                 check)"
            ),
        }
    }
}

impl std::error::Error for EndConditionError {}

//! Errors of the model layer, with the context a user needs to fix the input.

use std::fmt;

pub use crate::ends::EndConditionError;

/// An effect that cannot act on the rod it was given with (`Model::new`):
/// effect number `index` (0-based, in the order given), its kernel `name`, the
/// offending `field` and `value`, and the `rule` it breaks.
#[derive(Clone, Debug, PartialEq)]
pub enum ModelError {
    /// An effect whose parameter breaks a rule (see the enum's description).
    Effect {
        /// Number of the effect, 0-based, in the order given.
        index: usize,
        /// The effect's kernel name.
        name: &'static str,
        /// The offending parameter.
        field: &'static str,
        /// Its value (in the parameter's SI unit).
        value: f64,
        /// The rule the value breaks.
        rule: String,
    },
    /// The scheme has no element for one of the effects.
    Scheme(crate::scheme::SchemeError),
    /// A load multiplier ([`crate::model::Model::with_load_multiplier`])
    /// that breaks its rule.
    Multiplier {
        /// The multiplier given.
        value: f64,
        /// The rule it breaks.
        rule: &'static str,
    },
    /// Effect `index` is a second effect of a kind a model takes once
    /// (`name`), the first being effect `first`.
    Duplicate {
        /// The second effect's position in the effects given (0-based).
        index: usize,
        /// The first effect of the same kind.
        first: usize,
        /// The kind's name, as in scenes.
        name: &'static str,
    },
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::Effect {
                index,
                name,
                field,
                value,
                rule,
            } => write!(f, "effect {index} ({name}): {field} = {value}: {rule}"),
            ModelError::Scheme(e) => e.fmt(f),
            ModelError::Multiplier { value, rule } => {
                write!(f, "load multiplier = {value}: {rule}")
            }
            ModelError::Duplicate { index, first, name } => write!(
                f,
                "effect {index} ({name}): a second {name} effect (the first is effect \
                 {first}); give it once"
            ),
        }
    }
}

impl std::error::Error for ModelError {}

/// A new model given to a live solver ([`crate::newton::Newton::set_model`])
/// whose structure differs from the one the solver was built for: `part` names
/// the first part that differs. Values may change on a live solver; structure
/// may not, because the assembled pattern, its analysis and the kernel
/// instances follow from it. Build a new solver instead.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StructureChange {
    /// The first part of the model whose structure differs.
    pub part: &'static str,
}

impl fmt::Display for StructureChange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "the new model differs from the solver's in {}; a live solver takes changes of \
             values only (build a new solver for a new structure)",
            self.part
        )
    }
}

impl std::error::Error for StructureChange {}

/// A solver setting refused by its validating setter
/// ([`crate::newton::Options`]): the `field`, the `value` given and the `rule`.
#[derive(Clone, Debug, PartialEq)]
pub struct OptionsError {
    /// The option's name.
    pub field: &'static str,
    /// The value given.
    pub value: f64,
    /// The rule the value breaks.
    pub rule: &'static str,
}

impl fmt::Display for OptionsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "solver option {} = {}: {}",
            self.field, self.value, self.rule
        )
    }
}

impl std::error::Error for OptionsError {}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ends::{Condition, Direction, End, EndInput, Preset, resolve};

    const Q1: [f64; 4] = [1.0, 0.0, 0.0, 0.0];

    fn at(position: [f64; 3], preset: Preset) -> EndInput {
        EndInput::new(position, Q1, Some(preset))
    }

    /// The first error of the pair (inextensible, L = 10) and its message.
    fn message(p0: &EndInput, pl: &EndInput) -> (EndConditionError, String) {
        match resolve(p0, pl, true, 10.0) {
            Ok(c) => panic!("unexpected success: {}", c.combination()),
            Err(e) => {
                let m = e.to_string();
                (e, m)
            }
        }
    }

    fn clamped0() -> EndInput {
        at([0.0; 3], Preset::Clamped)
    }

    fn free_l() -> EndInput {
        at([0.0, 0.0, 10.0], Preset::Free)
    }

    #[test]
    fn exclusion() {
        let p0 = clamped0()
            .with(Direction::X, Condition::Displacement(0.0))
            .with(
                Direction::X,
                Condition::Load {
                    value: 1.0,
                    frame: crate::ends::LoadFrame::Dead,
                },
            );
        let (e, m) = message(&p0, &free_l());
        assert_eq!(
            e,
            EndConditionError::Exclusion {
                end: End::P0,
                direction: Direction::X,
                count: 2
            }
        );
        assert_eq!(
            m,
            "p0, direction x: correspondence and exclusion: 2 quantities given, exactly one of a \
             displacement, a load or a spring is allowed"
        );
    }

    #[test]
    fn incomplete() {
        let mut pl = EndInput::new([0.0, 0.0, 10.0], Q1, None);
        for d in &Direction::ALL[..5] {
            pl = pl.with(*d, Condition::FREE);
        }
        let (e, m) = message(&clamped0(), &pl);
        assert_eq!(
            e,
            EndConditionError::Incomplete {
                end: End::PL,
                direction: Direction::Rz
            }
        );
        assert_eq!(
            m,
            "pl, direction rz: incomplete end: no quantity given and no preset to supply one"
        );
    }

    #[test]
    fn necessity() {
        let p0 = clamped0().with(Direction::Ry, Condition::FREE);
        let (e, m) = message(&p0, &free_l());
        assert_eq!(
            e,
            EndConditionError::Necessity {
                direction: Direction::Ry
            }
        );
        assert_eq!(
            m,
            "direction ry: necessity: no displacement or spring at either end, and the \
             restraints in the other directions leave a rigid motion free"
        );
    }

    #[test]
    fn unreachable() {
        let (e, m) = message(&clamped0(), &at([0.0, 0.0, 12.5], Preset::Pinned));
        assert_eq!(
            e,
            EndConditionError::Unreachable {
                distance: 12.5,
                length: 10.0
            }
        );
        assert_eq!(
            m,
            "unreachable: the prescribed end positions are 12.5 m apart, farther than the \
             inextensible rod's length 10 m"
        );
    }

    #[test]
    fn bad_length() {
        let e = resolve(&clamped0(), &free_l(), true, 0.0);
        assert_eq!(e, Err(EndConditionError::BadLength { length: 0.0 }));
        assert_eq!(
            EndConditionError::BadLength { length: -1.5 }.to_string(),
            "rod length -1.5 m must be positive and finite (needed for the reachability check)"
        );
    }

    #[test]
    fn not_unit() {
        let mut pl = free_l();
        pl.attitude = [0.0, 0.0, 0.0, 2.0];
        let (e, m) = message(&clamped0(), &pl);
        assert_eq!(
            e,
            EndConditionError::NotUnit {
                end: End::PL,
                norm: 2.0
            }
        );
        assert_eq!(
            m,
            "pl: reference attitude has norm 2, not 1 (a unit quaternion within 1e-6 is required)"
        );
        pl.attitude = [1.0 + 2e-6, 0.0, 0.0, 0.0];
        let (_, m) = message(&clamped0(), &pl);
        assert_eq!(
            m,
            "pl: reference attitude has norm 1.000002, not 1 (a unit quaternion within 1e-6 is \
             required)"
        );
    }

    #[test]
    fn bad_axis() {
        let (_, m) = message(&at([0.0; 3], Preset::Hinge { axis: [0.0; 3] }), &free_l());
        assert_eq!(m, "p0: bad axis: the hinge axis is zero or not finite");
        let sleeve = at(
            [0.0; 3],
            Preset::SlidingSleeve {
                axis: [f64::NAN, 0.0, 0.0],
            },
        );
        let (_, m) = message(&sleeve, &free_l());
        assert_eq!(
            m,
            "p0: bad axis: the sliding-sleeve axis is zero or not finite"
        );
        let swivel = at(
            [0.0; 3],
            Preset::Swivel {
                axis: [0.0; 3],
                torque: 1.0,
            },
        );
        let (_, m) = message(&swivel, &free_l());
        assert_eq!(m, "p0: bad axis: the swivel axis is zero or not finite");

        let mut hinge = at(
            [0.0; 3],
            Preset::Hinge {
                axis: [0.0, 0.0, 1.0],
            },
        );
        hinge.frame = Some([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
        let (e, m) = message(&hinge, &free_l());
        assert!(matches!(e, EndConditionError::BadAxis { end: End::P0, .. }));
        assert_eq!(
            m,
            "p0: bad axis: a frame and a hinge axis were both given; the hinge sets the frame"
        );
        let mut sleeve = at(
            [0.0; 3],
            Preset::SlidingSleeve {
                axis: [0.0, 0.0, 1.0],
            },
        );
        sleeve.frame = hinge.frame;
        let (_, m) = message(&sleeve, &free_l());
        assert_eq!(
            m,
            "p0: bad axis: a frame and a sliding-sleeve axis were both given; the sleeve sets \
             the frame"
        );
        let mut swivel = at(
            [0.0; 3],
            Preset::Swivel {
                axis: [0.0, 0.0, 1.0],
                torque: 0.0,
            },
        );
        swivel.frame = hinge.frame;
        let (_, m) = message(&swivel, &free_l());
        assert_eq!(
            m,
            "p0: bad axis: a frame and a swivel axis were both given; the swivel sets the frame"
        );

        let mut p0 = clamped0();
        p0.frame = Some([[1.0, 0.0, 0.0], [0.6, 0.8, 0.0], [0.0, 0.0, 1.0]]);
        let (_, m) = message(&p0, &free_l());
        assert_eq!(
            m,
            "p0: bad axis: the end frame's rows are not orthonormal (tolerance 1e-6)"
        );
    }

    #[test]
    fn non_finite() {
        let mut p0 = clamped0();
        p0.attitude[3] = f64::NAN;
        let (e, m) = message(&p0, &free_l());
        assert_eq!(
            e,
            EndConditionError::NonFinite {
                end: End::P0,
                direction: None,
                what: "reference attitude"
            }
        );
        assert_eq!(m, "p0: non-finite reference attitude (NaN or infinity)");

        let mut p0 = clamped0();
        p0.position[0] = f64::NEG_INFINITY;
        assert_eq!(
            message(&p0, &free_l()).1,
            "p0: non-finite position (NaN or infinity)"
        );

        let mut p0 = clamped0();
        p0.frame = Some([[1.0, 0.0, 0.0], [0.0, f64::NAN, 0.0], [0.0, 0.0, 1.0]]);
        assert_eq!(
            message(&p0, &free_l()).1,
            "p0: non-finite end frame (NaN or infinity)"
        );

        let swivel = at(
            [0.0; 3],
            Preset::Swivel {
                axis: [0.0, 0.0, 1.0],
                torque: f64::NAN,
            },
        );
        assert_eq!(
            message(&swivel, &free_l()).1,
            "p0: non-finite swivel torque (NaN or infinity)"
        );

        let pl = free_l().with(
            Direction::Rx,
            Condition::Load {
                value: f64::INFINITY,
                frame: crate::ends::LoadFrame::Follower,
            },
        );
        let (e, m) = message(&clamped0(), &pl);
        assert_eq!(
            e,
            EndConditionError::NonFinite {
                end: End::PL,
                direction: Some(Direction::Rx),
                what: "load"
            }
        );
        assert_eq!(m, "pl, direction rx: non-finite load (NaN or infinity)");

        let p0 = clamped0().with(Direction::Y, Condition::Displacement(f64::NAN));
        assert_eq!(
            message(&p0, &free_l()).1,
            "p0, direction y: non-finite displacement (NaN or infinity)"
        );
        let p0 = clamped0().with(
            Direction::Z,
            Condition::Spring {
                stiffness: 1.0,
                rest: f64::NAN,
            },
        );
        assert_eq!(
            message(&p0, &free_l()).1,
            "p0, direction z: non-finite spring rest value (NaN or infinity)"
        );
    }

    #[test]
    fn negative_stiffness() {
        let p0 = clamped0().with(
            Direction::Rz,
            Condition::Spring {
                stiffness: -2.5,
                rest: 0.0,
            },
        );
        let (e, m) = message(&p0, &free_l());
        assert_eq!(
            e,
            EndConditionError::NegativeStiffness {
                end: End::P0,
                direction: Direction::Rz,
                value: -2.5
            }
        );
        assert_eq!(
            m,
            "p0, direction rz: spring stiffness -2.5 must be positive and finite"
        );
        for bad in [0.0, f64::NAN, f64::INFINITY] {
            let p0 = clamped0().with(
                Direction::X,
                Condition::Spring {
                    stiffness: bad,
                    rest: 0.0,
                },
            );
            assert!(matches!(
                message(&p0, &free_l()).0,
                EndConditionError::NegativeStiffness {
                    end: End::P0,
                    direction: Direction::X,
                    ..
                }
            ));
        }
        let p0 = clamped0().with(
            Direction::X,
            Condition::Spring {
                stiffness: 0.0,
                rest: 0.0,
            },
        );
        assert_eq!(
            message(&p0, &free_l()).1,
            "p0, direction x: spring stiffness 0 must be positive and finite"
        );
    }

    #[test]
    fn is_a_std_error() {
        fn takes(_: &dyn std::error::Error) {}
        takes(&EndConditionError::Necessity {
            direction: Direction::X,
        });
    }
}

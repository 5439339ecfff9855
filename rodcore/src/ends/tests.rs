use super::*;
use std::collections::HashSet;

const Q1: [f64; 4] = [1.0, 0.0, 0.0, 0.0];
const ORIGIN: [f64; 3] = [0.0, 0.0, 0.0];
const TIP: [f64; 3] = [0.0, 0.0, 9.0];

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
    // A rotation restrained about the chord holds the roll: no gauge, even
    // with both presets named pinned (the gauge row would fight the lock).
    let p0 = at(ORIGIN, Preset::Pinned).with(Direction::Rz, d(0.0));
    assert!(!ok(&p0, &at(TIP, Preset::Pinned)).gauge);
    // A translation overridden at one end and held at the other leaves the
    // roll about the chord the only rigid motion: still gauge.
    let p0 = at(ORIGIN, Preset::Pinned).with(Direction::Z, Condition::FREE);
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
    // The same ends, swapped: every rotation about the pin is free.
    assert_eq!(
        err(&at(ORIGIN, Preset::Free), &at(TIP, Preset::Pinned)),
        EndConditionError::Necessity {
            direction: Direction::Rx
        }
    );
}

fn spelled(position: [f64; 3], conditions: [Condition; 6]) -> EndInput {
    Direction::ALL
        .iter()
        .zip(conditions)
        .fold(EndInput::new(position, Q1, None), |end, (dir, c)| {
            end.with(*dir, c)
        })
}

fn force(value: f64) -> Condition {
    Condition::Load {
        value,
        frame: LoadFrame::Dead,
    }
}

#[test]
fn tensioner_with_a_rotation_lock_is_accepted_without_gauge() {
    // Pinned bottom; the top held laterally, pulled along the axis and locked
    // about it. rx, ry are free at both ends by index, but the top's lateral
    // restraints, one rod length from the bottom pin, hold both tilts.
    let top = at(TIP, Preset::Pinned)
        .with(Direction::Z, force(50.0))
        .with(Direction::Rz, d(0.0));
    let c = ok(&at(ORIGIN, Preset::Pinned), &top);
    assert!(!c.gauge, "the lock holds the roll");
    assert_eq!(c.combination().index(), None, "outside the 729");
    // The same conditions per direction resolve to the same conditions.
    let free = Condition::FREE;
    let p0 = spelled(ORIGIN, [d(0.0), d(0.0), d(0.0), free, free, free]);
    let pl = spelled(TIP, [d(0.0), d(0.0), force(50.0), free, free, d(0.0)]);
    let s = ok(&p0, &pl);
    assert!(!s.gauge);
    assert_eq!(s.p0.conditions, c.p0.conditions);
    assert_eq!(s.pl.conditions, c.pl.conditions);
}

#[test]
fn pinned_pinned_written_per_direction_takes_the_gauge() {
    let free = Condition::FREE;
    let p0 = spelled(ORIGIN, [d(0.0), d(0.0), d(0.0), free, free, free]);
    let pl = spelled(TIP, [d(0.0), d(0.0), d(9.0), free, free, free]);
    assert!(ok(&p0, &pl).gauge);
}

#[test]
fn hinge_about_y_with_a_roller_is_accepted_without_gauge() {
    // A span along X: the hinge turns about Y only, the roller (a pin free
    // along X) holds Y and Z. rz is free at both ends by index (about Y at the
    // hinge, Z at the roller), but a turn about Z moves the roller along Y.
    let span = [9.0, 0.0, 0.0];
    let hinge = at(
        ORIGIN,
        Preset::Hinge {
            axis: [0.0, 1.0, 0.0],
        },
    );
    let roller = at(span, Preset::Pinned).with(Direction::X, Condition::FREE);
    let c = ok(&hinge, &roller);
    assert!(!c.gauge);
    // Without the hinge's arm to the roller (both at one point) the same ends
    // leave the turn about Y free: refused.
    assert_eq!(
        err(
            &hinge,
            &at(ORIGIN, Preset::Pinned).with(Direction::X, Condition::FREE)
        ),
        EndConditionError::Necessity {
            direction: Direction::Rz
        }
    );
}

#[test]
fn pins_that_let_the_rod_swing_are_refused_whatever_the_presets() {
    // The top pin slides across the chord: besides the roll about the chord,
    // the rod swings about the bottom pin. Named pinned or written per
    // direction, the same conditions get the same answer.
    let top = at(TIP, Preset::Pinned).with(Direction::X, Condition::FREE);
    let expected = EndConditionError::Necessity {
        direction: Direction::Rx,
    };
    assert_eq!(err(&at(ORIGIN, Preset::Pinned), &top), expected);
    let free = Condition::FREE;
    let p0 = spelled(ORIGIN, [d(0.0), d(0.0), d(0.0), free, free, free]);
    let pl = spelled(TIP, [free, d(0.0), d(9.0), free, free, free]);
    assert_eq!(err(&p0, &pl), expected);
    // Sliding along the chord leaves only the roll: the gauge.
    let top = at(TIP, Preset::Pinned).with(Direction::Z, Condition::FREE);
    assert!(ok(&at(ORIGIN, Preset::Pinned), &top).gauge);
    // A lock about an axis across the chord does not hold the roll about it.
    let p0 = at(ORIGIN, Preset::Pinned).with(Direction::Rx, d(0.0));
    assert_eq!(
        err(&p0, &at(TIP, Preset::Pinned)),
        EndConditionError::Necessity {
            direction: Direction::Ry
        }
    );
}

#[test]
fn free_rigid_motions_count_the_motions_the_arms_leave() {
    let pinned = at(ORIGIN, Preset::Pinned);
    let rows = |p0: &EndInput, pl: &EndInput| {
        let c = ok_or_conditions(p0, pl);
        resolve::free_rigid_motions(
            [
                (c.0.position, &c.0.axes, &c.0.conditions),
                (c.1.position, &c.1.axes, &c.1.conditions),
            ],
            c.0.position,
        )
    };
    // Two pins: the roll about the chord. A pin and a free end: every turn
    // about the pin. Two free ends: all six.
    assert_eq!(rows(&pinned, &at(TIP, Preset::Pinned)), 1);
    assert_eq!(rows(&pinned, &at(TIP, Preset::Free)), 3);
    assert_eq!(rows(&at(ORIGIN, Preset::Free), &at(TIP, Preset::Free)), 6);
    assert_eq!(rows(&pinned, &at(TIP, Preset::Clamped)), 0);
}

/// The resolved conditions of each end, bypassing the admissibility check.
fn ok_or_conditions(p0: &EndInput, pl: &EndInput) -> (EndSpec, EndSpec) {
    let spec = |e: &EndInput| {
        let axes = IDENTITY;
        let conditions = e
            .preset
            .map(|p| p.conditions(&axes, e.position))
            .unwrap_or([Condition::FREE; 6]);
        EndSpec {
            position: e.position,
            attitude: e.attitude,
            axes,
            conditions,
            preset: e.preset,
        }
    };
    (spec(p0), spec(pl))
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
    // Exactly one length apart: a taut straight rod, refused with its reason.
    assert_eq!(
        resolve(&p0, &at([0.0, 0.0, 10.0], Preset::Clamped), true, 10.0),
        Err(EndConditionError::Taut {
            distance: 10.0,
            length: 10.0
        })
    );
    // Just inside the length: a shape exists.
    assert!(resolve(&p0, &at([0.0, 0.0, 9.999], Preset::Clamped), true, 10.0).is_ok());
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

//! The stability count of the library (`docs/solver.md`, "Stability"):
//! `SolveReport::stability` from `solve`, `solve_from` and a direct solve, and
//! `Model::non_conservative` for each kind of load.
//!
//! The column is the clamped-free one of `cli/tests/stability.rs`: along +Z,
//! L = 10 m, A = 100, B = 200 N m² (the weaker plane buckles at
//! `P_cr = pi² A / (4 L²)`), 40 midpoint elements, a dead compressive tip load.

use rodcore::ends::{Condition, Direction, EndInput, LoadFrame, Preset, resolve};
use rodcore::newton::{Branch, CriticalKind, Crossing, Stability, Undetermined};
use rodcore::quat;
use spanrod::kernels::Generated;
use spanrod::{Effect, Model, Options, Rod, Section, Strategy};

const L: f64 = 10.0;

fn critical() -> f64 {
    std::f64::consts::PI.powi(2) * 100.0 / (4.0 * L * L)
}

/// The column under the compressive tip load `p`, with `extra` conditions at
/// PL and `effects`.
fn column(p: f64, extra: &[(Direction, Condition)], effects: Vec<Effect>) -> Model {
    let section = Section {
        a: 100.0,
        b: 200.0,
        c: 80.0,
    };
    let rod = Rod::uniform(L, 40, section).unwrap();
    let q0 = quat::from_tangent_roll([0.0, 0.0, 1.0], 0.0).unwrap();
    let p0 = EndInput::new([0.0; 3], q0, Some(Preset::Clamped));
    let mut pl = EndInput::new([0.0; 3], q0, Some(Preset::Free)).with(
        Direction::Z,
        Condition::Load {
            value: -p,
            frame: LoadFrame::Dead,
        },
    );
    for &(d, c) in extra {
        pl = pl.with(d, c);
    }
    let ends = resolve(&p0, &pl, true, rod.length()).unwrap();
    Model::new(rod, ends, effects).unwrap()
}

/// Past the critical load the straight column, kept to the branch followed
/// from the start (`Branch::Followed`), has one unstable direction: the
/// count along the load path reads one simple bifurcation, located to 1e-8
/// at the discrete critical load (within 1e-3 of the continuous one on 40
/// elements). The same answer from a caller's state, or by Newton at full
/// load, cannot be vouched for.
#[test]
fn the_count_and_the_solves_that_cannot_count() {
    let model = column(1.5 * critical(), &[], vec![]);
    let followed = Options::default().with_branch(Branch::Followed);
    let sol = rodcore::solution::solve(model.clone(), &Generated, followed).unwrap();
    let r = &sol.report;
    assert!(r.branch_switches.is_empty(), "{:?}", r.branch_switches);
    assert_eq!(r.stability, Stability::Unstable { directions: 1 }, "{r:?}");
    assert_eq!(r.sign_changes.len(), 1, "{:?}", r.sign_changes);
    let c = r.sign_changes[0];
    assert_eq!(c.crossing, Crossing::Determinant);
    assert_eq!(c.kind, CriticalKind::SimpleBifurcation);
    assert!(c.located && c.to_lambda - c.from_lambda <= 1e-8, "{c:?}");
    let at = 1.0 / 1.5;
    assert!((c.from_lambda - at).abs() < 1e-3 * at, "{c:?}");
    assert!(r.det_sign == 1.0 || r.det_sign == -1.0, "{}", r.det_sign);

    let direct = Options::default().with_strategy(Strategy::Direct);
    let again = rodcore::solution::solve_from(model.clone(), &Generated, direct, &sol.x).unwrap();
    assert_eq!(
        again.report.stability,
        Stability::Undetermined(Undetermined::NoLoadPath)
    );
    // Same state, same Jacobian: the same sign.
    assert_eq!(again.report.det_sign, r.det_sign);
    let path = followed.with_strategy(Strategy::LoadPath);
    let given = rodcore::solution::solve_from(model, &Generated, path, &sol.x).unwrap();
    assert_eq!(
        given.report.stability,
        Stability::Undetermined(Undetermined::StartNotUnloaded)
    );
}

/// By default (`Branch::Stable`) the path switches at the same located
/// bifurcation onto the buckled branch: one switch, whose change of the
/// count cancels the bifurcation's, and a stable, buckled answer (the tip
/// moved toward the weaker plane's side, far off the axis).
#[test]
fn past_the_critical_load_the_default_path_takes_the_buckled_branch() {
    let sol = spanrod::solve(column(1.5 * critical(), &[], vec![])).unwrap();
    let r = &sol.report;
    assert_eq!(r.stability, Stability::Stable, "{r:?}");
    assert_eq!(r.sign_changes.len(), 1, "{:?}", r.sign_changes);
    assert_eq!(r.branch_switches.len(), 1, "{:?}", r.branch_switches);
    let s = r.branch_switches[0];
    assert_eq!(s.kind, CriticalKind::SimpleBifurcation);
    assert_eq!(s.change, -1);
    assert_eq!(s.critical_lambda, r.sign_changes[0].to_lambda);
    assert!(s.to_lambda > s.critical_lambda, "supercritical: {s:?}");
    let tip = sol.nodes().last().unwrap().r;
    assert!(tip[1].abs() > 0.5 * L, "buckled: tip {tip:?}");
}

/// Below the critical load: stable, no crossing.
#[test]
fn below_the_critical_load_the_column_is_stable() {
    let sol = spanrod::solve(column(0.5 * critical(), &[], vec![])).unwrap();
    assert_eq!(sol.report.stability, Stability::Stable);
    assert!(sol.report.sign_changes.is_empty());
}

/// Each load that is not conservative is named; dead forces, weight and
/// prescribed displacements are conservative.
#[test]
fn loads_that_are_not_conservative_are_named() {
    let p = 0.5 * critical();
    let load = |value, frame| Condition::Load { value, frame };
    let weight = Effect::Weight {
        per_length: [0.1, 0.0, -0.2],
    };
    let conservative = column(
        p,
        &[(Direction::X, load(0.3, LoadFrame::Dead))],
        vec![weight],
    );
    assert_eq!(conservative.non_conservative(), None);
    let cases: Vec<(Model, &str)> = vec![
        (
            // A follower moment: a follower force beside the column's dead
            // axial force would mix frames at one end, which is refused.
            column(
                p,
                &[(Direction::Rx, load(0.3, LoadFrame::Follower))],
                vec![],
            ),
            "a follower end load",
        ),
        (
            column(p, &[(Direction::Rz, load(0.3, LoadFrame::Dead))], vec![]),
            "an end moment of fixed axes",
        ),
        (
            column(
                p,
                &[(
                    Direction::Rx,
                    Condition::Spring {
                        stiffness: 10.0,
                        rest: 0.0,
                    },
                )],
                vec![],
            ),
            "a rotational spring on a rotation-vector component",
        ),
        (
            column(
                p,
                &[],
                vec![Effect::DistributedMoment {
                    per_length: [0.0, 0.0, 0.01],
                    frame: LoadFrame::Dead,
                }],
            ),
            "a distributed moment of fixed axes",
        ),
    ];
    for (model, name) in cases {
        assert_eq!(model.non_conservative(), Some(name));
        let sol = spanrod::solve(model).unwrap();
        assert_eq!(
            sol.report.stability,
            Stability::Undetermined(Undetermined::NonConservative(name)),
            "{name}"
        );
    }
    // A zero follower load is no load.
    let zero = column(
        p,
        &[(Direction::Rx, load(0.0, LoadFrame::Follower))],
        vec![],
    );
    assert_eq!(zero.non_conservative(), None);
}

/// The count's arithmetic: a fold where the load fell before it removes an
/// unstable direction; below zero the count has lost track.
#[test]
fn the_count_of_each_kind() {
    assert_eq!(CriticalKind::SimpleBifurcation.change(), 1);
    assert_eq!(CriticalKind::RepeatedEigenvalue.change(), 2);
    assert_eq!(CriticalKind::Fold { maximum: true }.change(), 1);
    assert_eq!(CriticalKind::Fold { maximum: false }.change(), -1);
    assert_eq!(Stability::from_count(0), Stability::Stable);
    assert_eq!(
        Stability::from_count(3),
        Stability::Unstable { directions: 3 }
    );
    assert_eq!(
        Stability::from_count(-1),
        Stability::Undetermined(Undetermined::Inconsistent)
    );
    assert_eq!(
        Stability::Unstable { directions: 2 }.unstable_directions(),
        Some(2)
    );
    assert_eq!(
        Stability::Undetermined(Undetermined::NoLoadPath).unstable_directions(),
        None
    );
}

/// Without the stability bookkeeping (`Options::with_stability_tracking(false)`,
/// the benchmarks' switch) the answer says so as data: the column past its
/// critical load, kept to the followed branch, is `Unstable` with the count
/// and `Undetermined(NotTracked)` without it, never a silent `Stable`; with
/// the switch on (the default) the answer is the default's, bit for bit.
#[test]
fn without_the_bookkeeping_the_stability_is_not_tracked() {
    let model = column(1.5 * critical(), &[], vec![]);
    let followed = Options::default().with_branch(Branch::Followed);
    assert!(followed.stability_tracking());
    let on = rodcore::solution::solve(model.clone(), &Generated, followed).unwrap();
    let explicit = followed.with_stability_tracking(true);
    let again = rodcore::solution::solve(model.clone(), &Generated, explicit).unwrap();
    assert_eq!(again.x, on.x);
    assert_eq!(
        again.report.stability,
        Stability::Unstable { directions: 1 }
    );
    let off = followed.with_stability_tracking(false);
    let sol = rodcore::solution::solve(model.clone(), &Generated, off).unwrap();
    let r = &sol.report;
    assert_eq!(
        r.stability,
        Stability::Undetermined(Undetermined::NotTracked),
        "{r:?}"
    );
    assert_eq!(r.stability.unstable_directions(), None);
    assert!(r.sign_changes.is_empty(), "{:?}", r.sign_changes);
    // The same answer without a load path says the same.
    let direct = off.with_strategy(Strategy::Direct);
    let d = rodcore::solution::solve_from(model, &Generated, direct, &sol.x).unwrap();
    assert_eq!(
        d.report.stability,
        Stability::Undetermined(Undetermined::NotTracked)
    );
}

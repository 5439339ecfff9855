//! Ends whose rotation directions are free at both ends by index but whose
//! rigid motions are all held by the arms between the ends (issue 26, item 8):
//! a tensioner with an anti-rotation lock, written with the `pinned` preset and
//! per direction, and a hinge about Y with a roller. Each is checked against an
//! answer known independently of the new path.

#![allow(clippy::needless_range_loop)]

use rodcore::effects::Effect;
use rodcore::ends::{Condition, Direction, EndInput, LoadFrame, Preset, resolve};
use rodcore::model::Model;
use rodcore::rod::{Rod, Section};
use rodcore::solution::Solution;

const L: f64 = 10.0;
const N: usize = 40;
/// Weight and a small current: a riser under its own weight.
const LOAD: [f64; 3] = [0.3, 0.0, -2.0];
/// The tensioner's pull on the top (N), well above the weight (20 N).
const TENSION: f64 = 60.0;

fn load(value: f64) -> Condition {
    Condition::Load {
        value,
        frame: LoadFrame::Dead,
    }
}

fn at(value: f64) -> Condition {
    Condition::Displacement(value)
}

fn solve(p0: &EndInput, pl: &EndInput, load_per_length: [f64; 3]) -> Solution {
    let ends = resolve(p0, pl, true, L).unwrap_or_else(|e| panic!("resolve: {e}"));
    let rod = Rod::uniform(L, N, Section::isotropic(100.0, 80.0)).unwrap();
    let model = Model::new(
        rod,
        ends,
        vec![Effect::Weight {
            per_length: load_per_length,
        }],
    )
    .unwrap();
    spanrod::solve(model).unwrap_or_else(|e| panic!("solve: {e}"))
}

/// s runs down the riser, as from a tensioner ring: body z -> -Z.
fn down() -> [f64; 4] {
    rodcore::quat::from_tangent_roll([0.0, 0.0, -1.0], 0.0).unwrap()
}

/// The riser's top (P0): pinned, pulled up by the tensioner, with or without
/// the lock about the axis.
fn tensioner_top(locked: bool) -> EndInput {
    let top = EndInput::new([0.0, 0.0, L], down(), Some(Preset::Pinned))
        .with(Direction::Z, load(TENSION));
    if locked {
        top.with(Direction::Rz, at(0.0))
    } else {
        top
    }
}

fn bottom() -> EndInput {
    EndInput::new([0.0; 3], down(), Some(Preset::Pinned))
}
/// Every node's position and the end loads agree to `tol` (m, N, N m).
fn same_answer(a: &Solution, b: &Solution, tol: f64) {
    for (na, nb) in a.nodes().iter().zip(b.nodes().iter()) {
        for k in 0..3 {
            assert!(
                (na.r[k] - nb.r[k]).abs() <= tol,
                "s = {}: r {:?} against {:?}",
                na.s,
                na.r,
                nb.r
            );
        }
    }
    let (ea, eb) = (a.end_values(), b.end_values());
    for j in 0..2 {
        for k in 0..3 {
            assert!(
                (ea.force[j][k] - eb.force[j][k]).abs() <= tol * TENSION,
                "end {j} force {:?} against {:?}",
                ea.force,
                eb.force
            );
            assert!(
                (ea.moment[j][k] - eb.moment[j][k]).abs() <= tol * TENSION * L,
                "end {j} moment {:?} against {:?}",
                ea.moment,
                eb.moment
            );
        }
    }
}

#[test]
fn locked_tensioner_solves_as_the_unlocked_one_with_no_torque_about_the_axis() {
    let locked = solve(&tensioner_top(true), &bottom(), LOAD);
    assert!(!locked.gauge(), "the lock holds the roll: no gauge unknown");
    // The reference: the unlocked tensioner (the both-pinned gauge path). With
    // an isotropic section and dead loads no torque about the axis arises, so
    // the lock carries none and changes nothing.
    let unlocked = solve(&tensioner_top(false), &bottom(), LOAD);
    assert!(unlocked.gauge());
    same_answer(&locked, &unlocked, 1e-9);
    let ev = locked.end_values();
    assert!(
        (ev.force[0][2] - TENSION).abs() <= 1e-12 * TENSION,
        "top axial reaction {} against the applied {TENSION}",
        ev.force[0][2]
    );
    assert!(
        ev.moment[0][2].abs() <= 1e-9 * TENSION * L,
        "torque of the lock about the axis: {}",
        ev.moment[0][2]
    );
    for k in 0..3 {
        let total = ev.force[0][k] + ev.force[1][k] + LOAD[k] * L;
        assert!(total.abs() <= 1e-9 * TENSION, "force balance {k}: {total}");
    }
    // The current bows it: the midspan is off the axis, downstream.
    let mid = locked.nodes()[N / 2].r;
    assert!(mid[0] > 1e-3, "midspan {mid:?}");
}

#[test]
fn tensioner_written_per_direction_gives_the_same_answer() {
    let free = load(0.0);
    let p0 = EndInput::new([0.0, 0.0, L], down(), None)
        .with(Direction::X, at(0.0))
        .with(Direction::Y, at(0.0))
        .with(Direction::Z, load(TENSION))
        .with(Direction::Rx, free)
        .with(Direction::Ry, free)
        .with(Direction::Rz, at(0.0));
    let pl = EndInput::new([0.0; 3], down(), None)
        .with(Direction::X, at(0.0))
        .with(Direction::Y, at(0.0))
        .with(Direction::Z, at(0.0))
        .with(Direction::Rx, free)
        .with(Direction::Ry, free)
        .with(Direction::Rz, free);
    let spelled = solve(&p0, &pl, LOAD);
    let preset = solve(&tensioner_top(true), &bottom(), LOAD);
    assert_eq!(spelled.gauge(), preset.gauge());
    same_answer(&spelled, &preset, 1e-12);
}

#[test]
fn hinge_about_y_with_a_roller_is_a_simply_supported_beam() {
    // Along +X: body z -> X. The hinge turns about Y only; the roller (a pin
    // free along the span) lets the span shorten as it sags.
    let along_x = rodcore::quat::from_tangent_roll([1.0, 0.0, 0.0], 0.0).unwrap();
    let p0 = EndInput::new(
        [0.0; 3],
        along_x,
        Some(Preset::Hinge {
            axis: [0.0, 1.0, 0.0],
        }),
    );
    let pl =
        EndInput::new([L, 0.0, 0.0], along_x, Some(Preset::Pinned)).with(Direction::X, load(0.0));
    let (w, a) = (1e-4, 100.0);
    let sol = solve(&p0, &pl, [0.0, 0.0, -w]);
    assert!(!sol.gauge());
    let ev = sol.end_values();
    // Statics: no horizontal load, so the roller carries none, and the span is
    // symmetric: each support carries half the weight.
    for j in 0..2 {
        assert!(
            (ev.force[j][2] - w * L / 2.0).abs() <= 1e-9 * w * L,
            "vertical reactions {:?}",
            ev.force
        );
        assert!(ev.force[j][0].abs() <= 1e-9 * w * L, "{:?}", ev.force);
    }
    // Beam theory: the midspan deflection 5 w L^4 / (384 A) (the load keeps it
    // linear to 1e-6; the mesh error is O(h^2), 1.0e-3 at h = L / 40).
    let expected = 5.0 * w * L.powi(4) / (384.0 * a);
    let sag = -sol.nodes()[N / 2].r[2];
    assert!(
        (sag - expected).abs() <= 2e-3 * expected,
        "midspan sag {sag} against {expected}"
    );
}

#[test]
fn tensioner_scene_as_a_user_writes_it_gives_the_same_answer() {
    // The scene spelling: `preset = "pinned"`, `z = { force }`,
    // `rz = { rotation = 0 }` on the top, a pinned bottom.
    let text = format!(
        r#"
[rod]
length = {L}
elements = {N}
[section]
bending_stiffness = 100.0
torsional_stiffness = 80.0
[ends.p0]
preset = "pinned"
position = [0.0, 0.0, {L}]
tangent = [0.0, 0.0, -1.0]
z = {{ force = {TENSION} }}
rz = {{ rotation = 0.0 }}
[ends.pl]
preset = "pinned"
position = [0.0, 0.0, 0.0]
tangent = [0.0, 0.0, -1.0]
[[effects]]
kind = "weight"
per_length = [{}, {}, {}]
"#,
        LOAD[0], LOAD[1], LOAD[2]
    );
    let scene = spanrod::scene::Scene::from_toml_str(&text).unwrap_or_else(|e| panic!("{e}"));
    let from_scene = spanrod::solve(scene.model().unwrap()).unwrap_or_else(|e| panic!("{e}"));
    let direct = solve(&tensioner_top(true), &bottom(), LOAD);
    assert!(!from_scene.gauge());
    same_answer(&from_scene, &direct, 1e-12);
}

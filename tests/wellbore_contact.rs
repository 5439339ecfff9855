//! A stiff string inside a rigid, frictionless wellbore (`docs/contact.md`,
//! "Wellbore"): a drill string hanging from the surface through a vertical
//! section, a build of 3°/30 m to 60° and a hold, solved from the
//! `[wellbore]` scene table. It stays in the hole, the wall only pushes, its
//! hook load tends to the soft string's (Johancsik, frictionless: the
//! buoyed weight times the bit's true vertical depth) as EI falls, and the
//! answer does not depend on the contact rows' numerical constants.

use rodcore::contact::Summary;
use spanrod::kernels::Generated;
use spanrod::scene::Scene;
use spanrod::wellbore::{BitLoads, Operation, SoftString, Survey};

const W: f64 = 250.0; // N/m, buoyed weight
const STATIONS: [[f64; 3]; 4] = [
    [0.0, 0.0, 90.0],
    [300.0, 0.0, 90.0],
    [900.0, 60.0, 90.0],
    [1400.0, 60.0, 90.0],
];

fn scene(ei: f64, elements: usize) -> Scene {
    scene_with(ei, elements, "")
}

/// [`scene`] with `friction` (keys of `[wellbore]`) added.
fn scene_with(ei: f64, elements: usize, friction: &str) -> Scene {
    let stations: Vec<String> = STATIONS
        .iter()
        .map(|s| format!("[{}, {}, {}]", s[0], s[1], s[2]))
        .collect();
    let text = format!(
        r#"
        [rod]
        length = 1400.0
        elements = {elements}
        [section]
        bending_stiffness = {ei}
        torsional_stiffness = 0.95e6
        [ends.p0]
        preset = "clamped"
        position = [0.0, 0.0, 0.0]
        tangent = [0.0, 0.0, -1.0]
        [ends.pl]
        preset = "free"
        [[effects]]
        kind = "weight"
        per_length = [0.0, 0.0, -{W}]
        [wellbore]
        stations = [{}]
        hole_diameter = 0.216
        pipe_diameter = 0.127
        {friction}
        "#,
        stations.join(", ")
    );
    Scene::from_toml_str(&text).unwrap()
}

/// The soft string's hook load picking up without friction (N).
fn soft_hook_load() -> f64 {
    soft(0.0, Operation::PickUp).0
}

/// The soft string's hook load (N) and surface torque (N m) with friction
/// `mu` in `operation`, on a survey resampled every metre.
fn soft(mu: f64, operation: Operation) -> (f64, f64) {
    let survey = Survey::from_degrees(&STATIONS).unwrap();
    let string = SoftString::new(W, mu, 0.0635).unwrap();
    let out = string
        .torque_and_drag(
            &survey.resampled(1.0).unwrap(),
            operation,
            BitLoads::OFF_BOTTOM,
        )
        .unwrap();
    (out.hook_load(), out.surface_torque())
}

/// With friction fully mobilised, the stiff string's hook load tripping in
/// and out and its surface torque rotating tend to the soft string's as EI
/// falls (`Operation::SlackOff`, `PickUp`, `Rotating`), within 1 % at the
/// smallest EI.
#[test]
fn friction_tends_to_the_soft_string_torque_and_drag() {
    let mu = 0.25;
    for (motion, operation) in [
        ("tripping_in", Operation::SlackOff),
        ("tripping_out", Operation::PickUp),
        ("rotating", Operation::Rotating),
    ] {
        let (hook, torque) = soft(mu, operation);
        for ei in [1.23e6, 1e5, 1e4] {
            let keys =
                format!("axial_friction = {mu}\nlateral_friction = {mu}\nmotion = \"{motion}\"");
            let solved = scene_with(ei, 140, &keys)
                .solve(Default::default())
                .unwrap();
            let loads = solved.wellbore.unwrap();
            let hook_error = (loads.hook_load - hook).abs() / hook;
            let torque_error = if torque > 0.0 {
                (loads.surface_torque - torque).abs() / torque
            } else {
                loads.surface_torque.abs()
            };
            eprintln!(
                "{motion}, EI {ei:e}: hook load {:.1} N (soft {hook:.1}, {hook_error:.2e}), \
                 torque {:.1} N m (soft {torque:.1}, {torque_error:.2e})",
                loads.hook_load, loads.surface_torque
            );
            assert_eq!(loads.motion.map(|m| m.name()), Some(motion));
            assert!(
                hook_error < 1e-2,
                "{motion}, EI {ei}: hook load {hook_error:e}"
            );
            assert!(
                torque_error < 1e-2,
                "{motion}, EI {ei}: torque {torque_error:e}"
            );
        }
    }
}

/// On 140 and 280 elements, for EI from 1e6 N m² (5" drill pipe) down, no
/// node is outside the hole, the wall pushes every node it touches toward
/// the path, and the hook load (the vertical force at the top) approaches
/// the soft string's as EI falls.
#[test]
fn a_drill_string_hangs_inside_the_hole_and_tends_to_the_soft_string() {
    let soft = soft_hook_load();
    for elements in [140, 280] {
        let mut previous = f64::INFINITY;
        for ei in [1.23e6, 1e5, 1e4] {
            let solved = scene(ei, elements).solve(Default::default()).unwrap();
            let model = &solved.solution().model;
            let hole = model.wellbore().unwrap();
            let x = &solved.solution().x;
            let layout = model.layout();
            let c = hole.clearance();
            for i in 0..layout.nodes() {
                let o = layout.node_offset(i);
                let g = hole.gap([x[o], x[o + 1], x[o + 2]]);
                assert!(
                    g >= -1e-9 * c,
                    "{elements} elements, EI {ei}: node {i} gap {g}"
                );
            }
            let contact = Summary::of(model, x, &Generated);
            assert!(contact.node_force.iter().all(|p| *p >= 0.0));
            assert!(
                contact.total() > 0.0,
                "{elements} elements, EI {ei}: no contact"
            );
            let hook = solved.solution().end_values().force[0][2].abs();
            let error = (hook - soft).abs() / soft;
            eprintln!(
                "{elements} elements, EI {ei:e}: hook load {hook:.1} N, soft string {soft:.1} N \
                 ({error:.2e}), contact {:.4e} N",
                contact.total()
            );
            assert!(error < 1e-3, "{elements} elements, EI {ei}: {error:e}");
            assert!(
                error <= previous * 1.0001 + 1e-9,
                "{elements}, EI {ei}: {error} {previous}"
            );
            previous = error;
        }
    }
}

/// The rigid answer does not depend on the complementarity or smoothing
/// factors (the converged state satisfies the contact conditions whatever
/// they are). A smoothing factor of 0 is not among them: the start along
/// the well path is solved at load factor 0 by following the smoothing down
/// (`Newton::along_smoothing`), and without it Newton does not converge
/// there (`docs/contact.md`, "Wellbore").
#[test]
fn the_hole_answer_does_not_depend_on_the_contact_constants() {
    let model = scene(1.23e6, 140).model().unwrap();
    let reference = spanrod::solve(model.clone()).unwrap();
    let scale = reference.x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (c, s) in [(1e5, 1e-2), (1e6, 1e-2), (1e3, 1e-1), (1e3, 3e-3)] {
        let hole = model
            .wellbore()
            .unwrap()
            .clone()
            .with_complementarity_factor(c)
            .unwrap()
            .with_smoothing_factor(s)
            .unwrap();
        let other = spanrod::solve(model.clone().with_wellbore(hole).unwrap()).unwrap();
        let worst = reference
            .x
            .iter()
            .zip(&other.x)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
            / scale;
        eprintln!("complementarity {c:e}, smoothing {s:e}: states apart by {worst:.1e}");
        assert!(worst <= 1e-10, "c {c}, s {s}: {worst:e}");
    }
}

/// Bad `[wellbore]` tables are refused naming the key, the value and the
/// rule.
#[test]
fn bad_wellbore_tables_name_the_key() {
    let base = |table: &str| {
        format!(
            r#"
            [rod]
            length = 100.0
            elements = 10
            [section]
            bending_stiffness = 1e5
            torsional_stiffness = 1e5
            [ends.p0]
            preset = "clamped"
            tangent = [0.0, 0.0, -1.0]
            [ends.pl]
            preset = "free"
            [wellbore]
            {table}
            "#
        )
    };
    let cases = [
        (
            "hole_diameter = 0.2\npipe_diameter = 0.1",
            "wellbore.stations",
            "required",
        ),
        (
            "stations = [[0.0, 0.0, 0.0], [50.0, 0.0]]\nhole_diameter = 0.2\npipe_diameter = 0.1",
            "wellbore.stations.1",
            "a station is",
        ),
        (
            "stations = [[0.0, 0.0, 0.0], [50.0, 190.0, 0.0]]\nhole_diameter = 0.2\npipe_diameter = 0.1",
            "wellbore.stations.1.1",
            "[0, 180]",
        ),
        (
            "stations = [[0.0, 0.0, 0.0], [0.0, 1.0, 0.0]]\nhole_diameter = 0.2\npipe_diameter = 0.1",
            "wellbore.stations.1.0",
            "greater than the previous",
        ),
        (
            "stations = [[0.0, 0.0, 0.0], [50.0, 1.0, 0.0]]\nhole_diameter = 0.1\npipe_diameter = 0.2",
            "wellbore.hole_diameter",
            "larger than the pipe diameter",
        ),
        (
            "stations = [[0.0, 0.0, 0.0], [50.0, 1.0, 0.0]]\nhole_diameter = 0.2",
            "wellbore.pipe_diameter",
            "required",
        ),
        (
            "stations = [[0.0, 0.0, 0.0], [50.0, 1.0, 0.0]]\nhole_diameter = 0.2\npipe_diameter = 0.1\ndepth = 3.0",
            "wellbore.depth",
            "",
        ),
    ];
    for (table, key, rule) in cases {
        let e = Scene::from_toml_str(&base(table)).unwrap_err().to_string();
        assert!(e.contains(key) && e.contains(rule), "{table}: {e}");
    }
    let both = base(
        "stations = [[0.0, 0.0, 0.0], [50.0, 1.0, 0.0]]\nhole_diameter = 0.2\npipe_diameter = 0.1",
    ) + "\n[seabed]\nz = -200.0\n";
    let e = Scene::from_toml_str(&both).unwrap_err().to_string();
    assert!(e.contains("not both"), "{e}");
}

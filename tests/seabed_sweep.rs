//! A sweep over the fairlead offset of a mooring line on a rigid seabed
//! (`examples/mooring_seabed.toml`) keeps its warm start while the touchdown
//! moves: every point after a chain's first is warm-started from its
//! neighbour, nodes lift off (fairlead moving away) or touch down (moving
//! back) between every two points, and each warm point equals a cold solve
//! of the same scene to 1e-9 relative in every node's position and contact
//! force (`docs/scene.md`, "Sweeps"). Run with `--nocapture` for the
//! iterations of each point, warm against cold.

use rodcore::contact::Summary;
use spanrod::kernels::Generated;
use spanrod::scene::sweep::{self, Vary};
use std::sync::Mutex;

const RELATIVE: f64 = 1e-9;
const KEY: &str = "ends.pl.position.0";

/// The state of a solved point: its positions (m) and its nodal contact
/// forces (N), and the Newton iterations over every start it tried.
struct State {
    positions: Vec<[f64; 3]>,
    contact: Vec<f64>,
    iterations_all_starts: usize,
}

fn base() -> toml::Value {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/mooring_seabed.toml"
    ))
    .unwrap();
    toml::from_str(&text).unwrap()
}

/// Solves `values` of the fairlead offset as one sweep chain (one thread):
/// the points and, by index, their states.
fn sweep_states(values: &[f64]) -> (Vec<sweep::Point>, Vec<Option<State>>) {
    let vary = [Vary {
        key: KEY.to_string(),
        values: values.to_vec(),
    }];
    let scenes = sweep::scenes(&base(), &vary).unwrap();
    let states: Mutex<Vec<Option<State>>> = Mutex::new((0..values.len()).map(|_| None).collect());
    let points = sweep::run_observed(&scenes, &vary, 1, &|| {}, &|p, solution| {
        let contact = Summary::of(&solution.model, &solution.x, &Generated);
        let state = State {
            positions: solution.nodes().iter().map(|n| n.r).collect(),
            contact: contact.node_force.clone(),
            iterations_all_starts: solution.report.iterations_all_starts(),
        };
        states.lock().unwrap()[p] = Some(state);
    });
    (points, states.into_inner().unwrap())
}

/// The largest difference of `a` and `b`, relative to the largest magnitude of `b`.
fn relative_difference(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(f64::MIN_POSITIVE, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

fn grounded(s: &State) -> Vec<bool> {
    s.contact.iter().map(|&f| f > 0.0).collect()
}

fn check(values: &[f64], lifting: bool) {
    let (points, states) = sweep_states(values);
    let mut warm_iterations = 0;
    let mut cold_iterations = 0;
    for (k, &value) in values.iter().enumerate() {
        let point = &points[k];
        assert!(point.converged, "{value}: {:?}", point.error);
        let warm = states[k].as_ref().unwrap();
        // The same scene solved alone: the first point of its chain, cold.
        let (cold_points, cold_states) = sweep_states(&[value]);
        assert!(!cold_points[0].warm);
        let cold = cold_states[0].as_ref().unwrap();
        let flat = |s: &State| s.positions.iter().flatten().copied().collect::<Vec<f64>>();
        let dr = relative_difference(&flat(warm), &flat(cold));
        let dp = relative_difference(&warm.contact, &cold.contact);
        let laid = grounded(warm).iter().filter(|&&g| g).count();
        eprintln!(
            "XF {value} m: {} ({} iterations; cold {} over all starts, {} in its successful one), {laid} nodes pressed, positions {dr:.1e}, contact forces {dp:.1e}",
            if point.warm { "warm" } else { "cold" },
            point.iterations,
            cold.iterations_all_starts,
            cold_points[0].iterations
        );
        assert!(dr <= RELATIVE, "{value}: positions differ by {dr:e}");
        assert!(dp <= RELATIVE, "{value}: contact forces differ by {dp:e}");
        if k > 0 {
            assert!(
                point.warm,
                "{value}: the warm start fell back to a cold solve"
            );
            warm_iterations += point.iterations;
            cold_iterations += cold.iterations_all_starts;
            // The active set changed between the two points: nodes lifted
            // off as the fairlead moved away, or touched down as it came back.
            let before = grounded(states[k - 1].as_ref().unwrap());
            let after = grounded(warm);
            let lifted = (0..before.len())
                .filter(|&i| before[i] && !after[i])
                .count();
            let touched = (0..before.len())
                .filter(|&i| !before[i] && after[i])
                .count();
            if lifting {
                assert!(
                    lifted > 0 && touched == 0,
                    "{value}: {lifted} lifted, {touched} touched"
                );
            } else {
                assert!(
                    touched > 0 && lifted == 0,
                    "{value}: {lifted} lifted, {touched} touched"
                );
            }
        }
    }
    eprintln!(
        "warm points: {warm_iterations} iterations in all; the same points cold: {cold_iterations}"
    );
    // A warm start is worth having only when it is cheaper than solving
    // again: plain Newton from the neighbour takes full steps through the
    // active set's change (`rodcore::newton::WATCHDOG_STEPS`), where a
    // backtracking line search cut them to a few per cent and the point was
    // followed along its end values instead, at several times a cold solve.
    assert!(
        warm_iterations < cold_iterations,
        "warm points took {warm_iterations} iterations, the same points cold {cold_iterations}"
    );
}

/// Plain Newton from the equilibrium at a fairlead offset of 600 m to the
/// model at 610 m (the touchdown moves by about one element: four nodes
/// lift off) converges with full steps, to the cold solve's state.
#[test]
fn plain_newton_from_a_neighbouring_equilibrium_follows_the_touchdown() {
    use rodcore::assembly::System;
    use rodcore::newton::{Newton, Options};
    let model = |x: f64| {
        let mut v = base();
        spanrod::scene::path::set(&mut v, KEY, x).unwrap();
        spanrod::scene::Scene::from_value(v)
            .unwrap()
            .model()
            .unwrap()
    };
    let cold = |x: f64| rodcore::solution::solve(model(x), &Generated, Options::default()).unwrap();
    let (from, to) = (cold(600.0), cold(610.0));
    let mut system = System::new(model(600.0), &Generated);
    let mut newton = Newton::new(&mut system, rodcore::solution::direct()).unwrap();
    newton.set_model(model(610.0)).unwrap();
    let (x, report) = newton
        .solve(&from.x)
        .unwrap_or_else(|e| panic!("plain Newton from 600 m: {e}"));
    let iterations = report.iterations.len();
    let dx = relative_difference(&x, &to.x);
    eprintln!("600 m -> 610 m: {iterations} iterations, state within {dx:.1e} of the cold solve's");
    assert!(iterations <= 12, "{iterations} iterations");
    assert!(dx <= RELATIVE, "{dx:e}");
}

#[test]
fn a_fairlead_moving_away_lifts_nodes_off_and_each_warm_point_equals_a_cold_solve() {
    check(&[540.0, 560.0, 580.0, 600.0, 620.0, 640.0], true);
}

#[test]
fn a_fairlead_moving_back_lays_nodes_down_and_each_warm_point_equals_a_cold_solve() {
    check(&[640.0, 620.0, 600.0, 580.0, 560.0, 540.0], false);
}

/// The example's `[seabed]` plane `z = -200 m` replaced by a bathymetry grid
/// that samples it (its lines between the nodes, its extent beyond the
/// line's), or, with `x0 > 0`, a grid that starts at `x0` (m) past the
/// anchor.
fn grid_base(x0: f64) -> toml::Value {
    let mut value = base();
    let xs = [x0, 123.4, 377.7, 900.0];
    let ys = [-20.0, 3.3, 20.0];
    let z: Vec<toml::Value> = ys
        .iter()
        .map(|_| toml::Value::Array(xs.iter().map(|_| toml::Value::Float(-200.0)).collect()))
        .collect();
    let axis = |v: &[f64]| toml::Value::Array(v.iter().map(|&c| toml::Value::Float(c)).collect());
    let mut grid = toml::map::Map::new();
    grid.insert("x".to_string(), axis(&xs));
    grid.insert("y".to_string(), axis(&ys));
    grid.insert("z".to_string(), toml::Value::Array(z));
    let mut seabed = toml::map::Map::new();
    seabed.insert("bathymetry".to_string(), toml::Value::Table(grid));
    value
        .as_table_mut()
        .unwrap()
        .insert("seabed".to_string(), toml::Value::Table(seabed));
    value
}

/// A sweep of the fairlead offset over a grid that samples the plane has the
/// plane's columns, the seabed's three among them (`laid_length`,
/// `touchdown_s`, `total_contact_force`), with the plane's values to 1e-9
/// relative in every column (against a floor of 1e-6 of the line's own
/// scales, w L, w L² and L, for what is zero to rounding, the pins'
/// moments), and keeps its warm start while the touchdown
/// moves (`rodcore::solution::follow_end_values`), as on the plane.
#[test]
fn a_sweep_over_a_grid_that_samples_the_plane_reports_the_planes_seabed_columns() {
    // The example's weight per length (N/m) and length (m).
    const W: f64 = 1100.0;
    const L: f64 = 700.0;
    let values = [540.0, 580.0, 620.0, 660.0];
    let vary = [Vary {
        key: KEY.to_string(),
        values: values.to_vec(),
    }];
    let run = |base: &toml::Value| {
        let scenes = sweep::scenes(base, &vary).unwrap();
        let names = sweep::output_names(&scenes[0].0);
        (names, sweep::run(&scenes, &vary, 1, &|| {}))
    };
    let (plane_names, plane) = run(&base());
    let (grid_names, grid) = run(&grid_base(-50.0));
    assert_eq!(grid_names, plane_names);
    for column in sweep::SEABED_COLUMNS {
        assert!(
            grid_names.contains(&column),
            "{column} missing: {grid_names:?}"
        );
    }
    for (k, (a, b)) in plane.iter().zip(&grid).enumerate() {
        assert!(
            a.converged && b.converged,
            "{}: {:?} {:?}",
            values[k],
            a.error,
            b.error
        );
        assert_eq!(a.outputs.len(), b.outputs.len());
        for (c, name) in plane_names.iter().enumerate() {
            let (p, g) = (a.outputs[c], b.outputs[c]);
            // Relative, with a floor of rounding at the line's own scales
            // for what is zero to rounding (the pins' moments).
            let floor = match sweep::output_unit(name) {
                "N" => W * L,
                "N m" => W * L * L,
                "m" => L,
                _ => 1.0,
            };
            let scale = p.abs().max(1e-6 * floor);
            eprintln!("XF {} m: {name} plane {p:e}, grid {g:e}", values[k]);
            assert!(
                (p - g).abs() <= RELATIVE * scale || (p.is_nan() && g.is_nan()),
                "XF {} m: {name}: plane {p:e}, grid {g:e}",
                values[k]
            );
        }
        if k > 0 {
            assert!(a.warm, "{}: the plane's warm start fell back", values[k]);
            assert!(b.warm, "{}: the grid's warm start fell back", values[k]);
        }
    }
}

/// A sweep point that rests on the seabed beyond the grid (here the anchor,
/// the grid starting 50 m past it) is refused as `Scene::solve` refuses it
/// (`docs/contact.md`, "Bathymetry"): a failed point whose error names
/// `seabed.bathymetry`, its outputs NaN.
#[test]
fn a_sweep_point_resting_beyond_the_grid_is_refused() {
    let vary = [Vary {
        key: KEY.to_string(),
        values: vec![560.0, 600.0],
    }];
    let scenes = sweep::scenes(&grid_base(50.0), &vary).unwrap();
    for point in sweep::run(&scenes, &vary, 1, &|| {}) {
        assert!(!point.converged, "{:?}", point.values);
        let error = point.error.unwrap();
        assert!(
            error.contains("seabed.bathymetry") && error.contains("outside the grid"),
            "{error}"
        );
        assert!(point.outputs.iter().all(|v| v.is_nan()));
    }
}

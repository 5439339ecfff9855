//! A sweep's warm-started points equal cold solves of the same scenes.
//!
//! For every number of the cantilever, the helix and the landing string (the
//! keys come from the scene itself, [`path::numbers`]), the value is moved a
//! little, and a sweep's warm-started point (a live solver given the point's
//! model through `Newton::set_model`) is compared with a cold solve of the
//! same scene, output by output: both sweep directions, and two threads. A
//! solver that kept values derived from the first point's model (the load
//! rates, the scales, the spectrum choice) would return the first point's
//! answer here; the comparison is relative to each group of outputs
//! (forces, moments, positions, stresses), at 1e-9.

use spanrod::scene::sweep::{self, Point, Vary};
use spanrod::scene::{Scene, path};
use std::fmt::Write;

const RELATIVE: f64 = 1e-9;
/// The solver tolerance of every solve here (scaled residual).
const TOLERANCE: f64 = 1e-13;

/// The first sweep point, solved cold (a chain's first point takes the full
/// strategy, as `spanrod solve` does).
fn cold(base: &toml::Value, key: &str, value: f64) -> Option<Point> {
    let vary = [Vary {
        key: key.to_string(),
        values: vec![value],
    }];
    let scenes = sweep::scenes(base, &vary).ok()?;
    Some(sweep::run(&scenes, &vary, 1, &|| {}).remove(0))
}

/// The four values of a key: its own and three neighbours.
fn values(v: &toml::Value) -> Option<[f64; 4]> {
    match v {
        toml::Value::Integer(i) => {
            let i = *i as f64;
            Some([i, i + 1.0, i + 2.0, i + 3.0])
        }
        toml::Value::Float(x) => {
            let step = if *x == 0.0 { 1e-3 } else { 0.01 * x.abs() };
            Some([*x, x + step, x + 2.0 * step, x + 3.0 * step])
        }
        _ => None,
    }
}

fn lookup<'a>(v: &'a toml::Value, key: &str) -> &'a toml::Value {
    key.split('.').fold(v, |v, k| match v {
        toml::Value::Array(a) => &a[k.parse::<usize>().expect("an index")],
        other => &other[k],
    })
}

/// The group of each output column, for the scale its difference is relative to.
fn group(name: &str) -> &'static str {
    if name.starts_with("force") || name.starts_with("tension") {
        "force"
    } else if name.starts_with("moment") {
        "moment"
    } else if name.starts_with("mises") {
        "stress"
    } else {
        "position"
    }
}

/// Compares a warm point with a cold one; an error message if they differ.
fn compare(names: &[&str], warm: &Point, cold: &Point) -> Result<(), String> {
    if warm.converged != cold.converged {
        return Err(format!(
            "warm converged {} ({:?}), cold converged {} ({:?})",
            warm.converged, warm.error, cold.converged, cold.error
        ));
    }
    if !cold.converged {
        return Ok(());
    }
    for (i, name) in names.iter().enumerate() {
        let scale = names
            .iter()
            .zip(&cold.outputs)
            .filter(|(n, _)| group(n) == group(name))
            .map(|(_, v)| v.abs())
            .fold(f64::MIN_POSITIVE, f64::max);
        let (a, b) = (warm.outputs[i], cold.outputs[i]);
        // Written so that a NaN on either side is a difference.
        let close = (a - b).abs() <= RELATIVE * scale;
        if !close {
            return Err(format!(
                "{name}: warm {a:e}, cold {b:e} (relative {:.1e})",
                (a - b).abs() / scale
            ));
        }
    }
    Ok(())
}

struct Tally {
    keys: usize,
    warm_points: usize,
    refused: Vec<String>,
    failures: String,
}

fn check_scene(file: &str) -> Tally {
    let text = std::fs::read_to_string(format!("{}/examples/{file}", env!("CARGO_MANIFEST_DIR")))
        .expect("the example scene");
    let mut base: toml::Value = toml::from_str(&text).expect("valid TOML");
    // Both paths converge far below the comparison: at the default tolerance
    // (1e-10, scaled residual) two converged answers of the landing string
    // may differ by 1.5e-8 in a reaction moment, whichever path reached them.
    let solver = toml::Table::from_iter([("tolerance".to_string(), TOLERANCE.into())]);
    base.as_table_mut()
        .expect("a scene is a table")
        .insert("solver".into(), solver.into());
    let scene = Scene::from_value(base.clone()).expect("a valid scene");
    let names = sweep::output_names(&scene);
    let mut tally = Tally {
        keys: 0,
        warm_points: 0,
        refused: vec![],
        failures: String::new(),
    };
    for key in path::numbers(&base) {
        let Some(v) = values(lookup(&base, &key)) else {
            continue;
        };
        let vary = |values: Vec<f64>| {
            [Vary {
                key: key.clone(),
                values,
            }]
        };
        // A moved value the scene reader refuses (an attitude off unit
        // length, a count out of range) is a refused scene for every path.
        let grid = vary(v.to_vec());
        let Ok(scenes) = sweep::scenes(&base, &grid) else {
            tally.refused.push(key.clone());
            continue;
        };
        tally.keys += 1;
        let colds: Vec<Point> = v
            .iter()
            .map(|&x| cold(&base, &key, x).expect("read once already"))
            .collect();
        let mut check = |label: &str, warm: &Point, cold: &Point| {
            tally.warm_points += usize::from(warm.warm);
            if let Err(e) = compare(&names, warm, cold) {
                let _ = writeln!(tally.failures, "{file} {key} ({label}): {e}");
            }
        };
        // Forward: v then v + step; backward: v + step then v.
        for (label, order) in [("forward", [0, 1]), ("backward", [1, 0])] {
            let g = vary(order.iter().map(|&i| v[i]).collect());
            let s = sweep::scenes(&base, &g).expect("read once already");
            let points = sweep::run(&s, &g, 1, &|| {});
            check(label, &points[1], &colds[order[1]]);
        }
        // Two threads: chains [v, v1] and [v2, v3], each with a warm point.
        let points = sweep::run(&scenes, &grid, 2, &|| {});
        check("two threads", &points[1], &colds[1]);
        check("two threads", &points[3], &colds[3]);
    }
    tally
}

fn run(file: &str) {
    let t = check_scene(file);
    eprintln!(
        "{file}: {} keys compared, {} warm points, refused by the reader when moved: {:?}",
        t.keys, t.warm_points, t.refused
    );
    assert!(
        t.failures.is_empty(),
        "warm and cold differ:\n{}",
        t.failures
    );
    // The comparison is not vacuous: most points took the warm path.
    assert!(
        t.warm_points >= 3 * t.keys,
        "{file}: only {} of {} points were warm",
        t.warm_points,
        4 * t.keys
    );
}

#[test]
fn cantilever_warm_equals_cold() {
    run("cantilever.toml");
}

#[test]
fn helix_warm_equals_cold() {
    run("helix.toml");
}

#[test]
fn landing_string_warm_equals_cold() {
    run("landing_string.toml");
}

/// A live solver that followed one model's load path (its eigenvalue
/// follower holding that path's basis), given another model of the same
/// structure, follows the new path exactly as a new solver does: the same
/// state, bit for bit, and the same iterations.
#[test]
fn a_live_solver_given_a_new_model_solves_as_a_new_one() {
    use spanrod::kernels::Generated;
    use spanrod::{Condition, Direction, EndInput, LoadFrame, Newton, Options, Preset, Problem};
    use spanrod::{Rod, Section, System};
    // Isotropic sections, so the solver follows the eigenvalues nearest zero
    // along the path; a tip load across the rod and one along it.
    let model = |across: f64, along: f64| {
        let rod = Rod::uniform(10.0, 24, Section::isotropic(100.0, 80.0)).unwrap();
        let q = [1.0, 0.0, 0.0, 0.0];
        let load = |value| Condition::Load {
            value,
            frame: LoadFrame::Dead,
        };
        Problem::new(rod)
            .p0(EndInput::new([0.0; 3], q, Some(Preset::Clamped)))
            .pl(EndInput::new([0.0; 3], q, Some(Preset::Free))
                .with(Direction::X, load(across))
                .with(Direction::Z, load(along)))
            .model()
            .unwrap()
    };
    let (first, second) = (model(3.0, -1.0), model(5.0, -2.0));
    let start = |m: &spanrod::Model| rodcore::start::strategy(m).0;
    let mut system = System::new(first.clone(), &Generated);
    let mut live = Newton::new(&mut system, Options::default()).unwrap();
    live.solve(&start(&first)).expect("the first path");
    live.set_model(second.clone()).expect("the same structure");
    let (x_live, report_live) = live.solve(&start(&second)).expect("the second path");
    let mut fresh_system = System::new(second.clone(), &Generated);
    let mut fresh = Newton::new(&mut fresh_system, Options::default()).unwrap();
    let (x_fresh, report_fresh) = fresh.solve(&start(&second)).expect("the second path");
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&x_live), bits(&x_fresh));
    assert_eq!(report_live.iterations.len(), report_fresh.iterations.len());
}

/// The pinned-pinned riser in a sheared current of the 3D suite
/// (`benches/baseline/scenes/riser.toml`) on 8 midpoint elements, with its
/// submerged weight (N/m, along -Z), surface current (m/s) and top tension
/// (N) set.
fn riser(weight: f64, current: f64, tension: f64) -> spanrod::Model {
    let text = include_str!("../benches/baseline/scenes/riser.toml");
    let mut t: toml::Table = toml::from_str(text).unwrap();
    let rod = t["rod"].as_table_mut().unwrap();
    rod.insert("elements".into(), toml::Value::Integer(8));
    rod.insert("scheme".into(), "midpoint".into());
    t["ends"]["pl"]["z"]
        .as_table_mut()
        .unwrap()
        .insert("force".into(), tension.into());
    for effect in t["effects"].as_array_mut().unwrap() {
        let effect = effect.as_table_mut().unwrap();
        match effect["kind"].as_str() {
            Some("weight") => {
                effect.insert("per_length".into(), vec![0.0, 0.0, -weight].into());
            }
            Some("hydro") => {
                effect.insert("current_surface".into(), current.into());
            }
            _ => {}
        }
    }
    Scene::from_value(toml::Value::Table(t))
        .unwrap()
        .model()
        .unwrap()
}

/// The riser's warm path (one system and solver given the next model by
/// `set_model`, as `bench --only overhead` and a sweep run it) against cold
/// ones, bit for bit: the residual and Jacobian at a state off equilibrium
/// at several load factors, and the solve along its load path. The second
/// model has another weight (the Morison block's neighbour's uniform load
/// rate), current and top tension, so a system that kept any load rate,
/// scale or end value of the first model assembles other numbers.
#[test]
fn a_riser_given_a_new_model_assembles_and_solves_as_a_new_one() {
    use spanrod::kernels::Generated;
    use spanrod::{Newton, Options, System};
    let (first, second) = (riser(500.0, 1.0, 1.0e5), riser(650.0, 1.3, 1.2e5));
    let start = |m: &spanrod::Model| rodcore::start::strategy(m).0;
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    // The assembly at a state off the answer, at several load factors.
    let mut warm = System::new(first.clone(), &Generated);
    warm.set_model(second.clone()).expect("the same structure");
    let mut cold = System::new(second.clone(), &Generated);
    let mut x = start(&second);
    for (i, v) in x.iter_mut().enumerate() {
        *v += 1e-3 * ((i * 7919) % 13) as f64;
    }
    let (n, nnz) = (cold.unknowns(), cold.nnz());
    for lambda in [0.0, 0.4, 1.0] {
        let (mut rw, mut vw) = (vec![0.0; n], vec![0.0; nnz]);
        let (mut rc, mut vc) = (vec![0.0; n], vec![0.0; nnz]);
        warm.evaluate(&x, lambda, &mut rw, Some(&mut vw));
        cold.evaluate(&x, lambda, &mut rc, Some(&mut vc));
        assert_eq!(bits(&rw), bits(&rc), "residual at lambda = {lambda}");
        assert_eq!(bits(&vw), bits(&vc), "Jacobian at lambda = {lambda}");
    }
    // The solve: a live solver that solved the first riser, given the
    // second, against a new solver.
    let mut system = System::new(first.clone(), &Generated);
    let mut live = Newton::new(&mut system, Options::default()).unwrap();
    live.solve(&start(&first)).expect("the first riser");
    live.set_model(second.clone()).expect("the same structure");
    let (x_live, report_live) = live.solve(&start(&second)).expect("the second riser");
    let mut fresh_system = System::new(second.clone(), &Generated);
    let mut fresh = Newton::new(&mut fresh_system, Options::default()).unwrap();
    let (x_fresh, report_fresh) = fresh.solve(&start(&second)).expect("the second riser");
    assert_eq!(bits(&x_live), bits(&x_fresh));
    assert_eq!(report_live.iterations.len(), report_fresh.iterations.len());
}

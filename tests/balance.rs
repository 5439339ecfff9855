//! The global equilibrium check (`rodcore::equilibrium::check`) holds a state
//! to what its convergence left in the rows it sums, not to a fixed fraction
//! of the loads alone: a state that meets `solver.tolerance` is an answer,
//! whatever tolerance the scene asks for (`docs/scene.md` allows 1e-15 to
//! 1e-2), and a state that lost its loads is still refused.
//!
//! Before, the check allowed 1e-9 of the loads whatever the tolerance: the
//! circle of `examples/circle.toml` at `tolerance = 1e-6` converged (scaled
//! residual below 1e-6) and was refused as unbalanced by 2.2e-7 N m against
//! loads of 10 N m, with a hint to check the units.

use rodcore::equilibrium::{Balance, check};
use spanrod::Options;
use spanrod::kernels::Generated;
use spanrod::scene::Scene;

fn scene(name: &str, tolerance: f64) -> Scene {
    let path = format!("{}/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(
        !text.contains("[solver]"),
        "{name} sets its own solver table"
    );
    let text = format!("{text}\n[solver]\ntolerance = {tolerance:e}\n");
    Scene::from_toml_str(&text).unwrap()
}

/// Scenes whose answers at a loose tolerance were refused as unbalanced.
const SCENES: [&str; 5] = [
    "examples/circle.toml",
    "examples/helix.toml",
    "benches/baseline/scenes/bend45.toml",
    "benches/baseline/scenes/curved.toml",
    "benches/baseline/scenes/riser.toml",
];

#[test]
fn a_state_that_meets_a_loose_tolerance_is_an_answer() {
    for name in SCENES {
        let tight = scene(name, 1e-10).solve(Options::default()).unwrap();
        for tolerance in [1e-6, 1e-4] {
            let solved = scene(name, tolerance)
                .solve(Options::default())
                .unwrap_or_else(|e| panic!("{name} at tolerance {tolerance:e}: {e}"));
            let s = solved.solution();
            assert!(
                s.report.residual <= tolerance,
                "{name}: {}",
                s.report.residual
            );
            // The same equilibrium as the tight solve's, to what the looser
            // tolerance allows of the span.
            let length = s.model.rod().length();
            let off = s
                .nodes()
                .iter()
                .zip(tight.solution().nodes())
                .map(|(a, b)| rodcore::vec3::norm(rodcore::vec3::sub(a.r, b.r)))
                .fold(0.0, f64::max);
            assert!(off <= 1e-2 * length, "{name} at {tolerance:e}: {off} m");
        }
    }
}

#[test]
fn a_state_without_its_loads_is_refused_at_a_loose_residual_too() {
    for name in SCENES {
        let scene = scene(name, 1e-4);
        let model = scene.model().unwrap();
        let (x0, _) = rodcore::start::strategy(&model);
        for residual in [0.0, 1e-6, 1e-4] {
            let e = check(&model, &x0, &Generated, residual, residual.max(1e-10))
                .expect_err("the unloaded start does not carry the loads");
            assert!(e.imbalance > e.allowed, "{name}: {e}");
            if let Balance::EndLoad { .. } = e.balance {
                assert!(e.imbalance > 0.1 * e.loads, "{name}: {e}");
            }
        }
    }
}

/// On a rod far stiffer than its loads the scaled residual of a state that
/// lost them is tiny (the force scale is `A / L²`, far above the loads), and
/// what it leaves in the rows, `r Fs`, is the loads' own size: the check
/// holds the rows to the convergence test's reference of the loads as well
/// (`tolerance` times it), so the lost loads are refused.
#[test]
fn a_stiff_rod_without_its_loads_is_refused_at_its_tiny_scaled_residual() {
    let text = include_str!("../examples/cantilever.toml")
        .replace("bending_stiffness = 100.0", "bending_stiffness = 1e14")
        .replace("torsional_stiffness = 80.0", "torsional_stiffness = 8e13");
    let model = Scene::from_toml_str(&text).unwrap().model().unwrap();
    let (x0, _) = rodcore::start::strategy(&model);
    // The loads (5 N of weight, 2 N at the tip) over the force scale: about
    // the unloaded state's scaled residual, below the default tolerance.
    let residual = 2.0 * 7.0 / model.scales().force;
    assert!(residual < 1e-10, "{residual}");
    let e = check(&model, &x0, &Generated, residual, 1e-10)
        .expect_err("the unloaded start does not carry the loads");
    assert!(e.imbalance > 1e3 * e.allowed, "{e}");
}

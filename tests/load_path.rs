//! How the load path (`rodcore::newton`, `docs/solver.md` "The load path")
//! spends its Newton iterations on the example scenes: the first step after
//! a failed direct attempt predicted along the unloaded state's tangent,
//! and an arclength step whose predictor reaches full load landed there
//! directly.

use rodcore::newton::SolveReport;
use spanrod::Options;
use spanrod::scene::Scene;

fn report(name: &str) -> SolveReport {
    let path = format!("{}/examples/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("example");
    let scene = Scene::from_toml_str(&text).expect("scene");
    let solved = scene.solve(Options::default()).expect("solve");
    solved.solution().report.clone()
}

/// The landing string's direct attempt is abandoned (every probe iteration
/// damped) and its path starts with a step to a quarter of the load: from
/// the tangent's prediction that step takes full Newton steps, where from
/// the unloaded state its first three were damped.
#[test]
fn the_first_step_after_the_direct_attempt_starts_on_the_tangent() {
    let r = report("landing_string.toml");
    let first = r.path[1];
    assert_eq!(first, 0.25, "path {:?}", r.path);
    let step: Vec<_> = r.iterations.iter().filter(|i| i.lambda == first).collect();
    assert!(!step.is_empty());
    for i in &step {
        assert!(
            i.damping == 1.0 || i.damping == 0.0,
            "an iteration of the first step was damped: {:?}",
            step
        );
    }
}

/// The helix's path passes two folds in arclength continuation; its last
/// arclength step's predictor reaches full load, and the step lands there
/// by a natural solve: no iteration of the path runs beyond full load (the
/// corrector went to a load factor of 1.12 before).
#[test]
fn an_arclength_step_reaching_full_load_lands_without_passing_it() {
    let r = report("helix.toml");
    assert!(r.arclength_from.is_some(), "the helix's path has folds");
    assert_eq!(r.sign_changes.len(), 2);
    let beyond: Vec<f64> = r
        .iterations
        .iter()
        .map(|i| i.lambda)
        .filter(|&l| l > 1.0)
        .collect();
    assert!(
        beyond.is_empty(),
        "iterations beyond full load at {beyond:?}"
    );
}

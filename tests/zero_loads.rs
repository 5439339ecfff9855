//! A load of zero is no load (issue #26, item 7): the shipped catenary with
//! a `distributed_moment` of `[0, 0, 0]` solves exactly as without it. (A
//! distributed moment switched the pinned ends' roll gauge off whatever its
//! value, and the zero one left the roll free: a singular Jacobian at load
//! fraction 0.)

use spanrod::scene::Scene;

fn shape(text: &str) -> Vec<[f64; 3]> {
    let scene = Scene::from_toml_str(text).unwrap();
    let solution = spanrod::solve(scene.model().unwrap()).unwrap();
    solution.nodes().iter().map(|n| n.r).collect()
}

#[test]
fn a_zero_distributed_moment_changes_nothing() {
    let catenary = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/catenary.toml"
    ))
    .unwrap();
    let with_zero = format!(
        "{catenary}\n[[effects]]\nkind = \"distributed_moment\"\nper_length = [0.0, 0.0, 0.0]\n"
    );
    assert_eq!(shape(&with_zero), shape(&catenary));
}

//! Two clamped ends with no load at all (issue #26, item 7): random poses
//! whose load path from the arc folds back (the arc is bent along P0's body
//! axis whatever the ends ask) now solve from the next start, the cubic
//! Hermite curve between the two prescribed poses. The answer is an
//! unloaded rod: the two reactions are equal and opposite.

use rodcore::solution::Solution;
use spanrod::scene::Scene;

fn clamped(
    length: f64,
    elements: usize,
    bending: f64,
    q0: [f64; 4],
    pl: [f64; 3],
    ql: [f64; 4],
) -> String {
    format!(
        "[rod]\nlength = {length}\nelements = {elements}\n[section]\nbending_stiffness = {bending}\n\
         torsional_stiffness = {}\n[ends.p0]\npreset = \"clamped\"\nposition = [0.0, 0.0, 0.0]\n\
         attitude = {q0:?}\n[ends.pl]\npreset = \"clamped\"\nposition = {pl:?}\nattitude = {ql:?}\n",
        0.8 * bending
    )
}

fn solve(text: &str) -> Solution {
    let scene = Scene::from_toml_str(text).unwrap();
    match spanrod::solve(scene.model().unwrap()) {
        Ok(s) => s,
        Err(e) => panic!("{e}\n{text}"),
    }
}

/// Each of these turned back below zero load from the arc, the only start
/// that prescribes both positions it had; the Hermite curve's load path
/// reaches the answer.
#[test]
fn unloaded_clamped_ends_solve_from_the_hermite_curve() {
    let scenes = [
        clamped(
            100.0,
            50,
            100.0,
            [
                -0.04977065832934105,
                -0.9730297042122033,
                -0.19550060215346704,
                0.11187310153834279,
            ],
            [19.238990027278785, -5.496393725450783, -14.240010064588535],
            [
                -0.17211288774183742,
                0.02207457334492071,
                -0.8865233218218327,
                -0.42891288969998154,
            ],
        ),
        clamped(
            10.0,
            20,
            1.0,
            [
                -0.021420045000038312,
                -0.5921860172406066,
                0.2894849984177065,
                0.7517016285388805,
            ],
            [-0.5439608613105581, 0.8938098986361546, -2.0435515320928848],
            [
                0.5661252577972294,
                0.6660029247525724,
                -0.4450562540457193,
                0.19459503446859058,
            ],
        ),
    ];
    for text in &scenes {
        let s = solve(text);
        let starts: Vec<&str> = s.report.starts().iter().map(|a| a.start()).collect();
        assert_eq!(starts.last(), Some(&"hermite"), "{starts:?}");
        let ends = s.end_values();
        let scale = (0..3)
            .map(|k| ends.force[0][k].abs())
            .fold(0.0f64, f64::max);
        for k in 0..3 {
            assert!(
                (ends.force[0][k] + ends.force[1][k]).abs() <= 1e-9 * scale.max(1e-12),
                "force {k}: {:?} and {:?}",
                ends.force[0],
                ends.force[1]
            );
        }
    }
}

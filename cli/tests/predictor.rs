//! `rodcore::solution::solve` on a Hermite model follows the load path with the
//! midpoint elements on the same nodes and corrects at full load with the
//! model's own elements. These tests check that it reaches the equilibrium the
//! model's own load path reaches (`solve_on_own_path`), that it says so in the
//! solution, and that a midpoint model is solved as before.

mod support;

use rodcore::effects::Effect;
use rodcore::ends::{EndConditions, EndSpec, LoadFrame};
use rodcore::model::Model;
use rodcore::newton::Options;
use rodcore::rod::{Rod, Section};
use rodcore::scheme::Scheme;
use rodcore::solution::{self, CORRECTION_ITERATIONS, Solution};
use rodcore::start::quat_from_axes;
use spanrod::kernels::Generated;

/// A 10 m cantilever clamped along x, a dead tip force and moment (3D: the
/// moment about the axis twists it), optionally weight and intrinsic curvature.
fn cantilever(scheme: Scheme, n: usize, effects: Vec<Effect>) -> Model {
    let (a, b, c, l) = (100.0, 150.0, 80.0, 10.0);
    let q0 = quat_from_axes([0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]);
    let ends = EndConditions {
        p0: EndSpec::clamped([0.0; 3], q0),
        pl: EndSpec::loaded(
            [l, 0.0, 0.0],
            q0,
            [0.0, 2.0, -5.0 * a / (l * l)],
            [3.0, 0.0, 0.0],
            LoadFrame::Dead,
        ),
        gauge: false,
    };
    let rod = Rod::uniform(l, n, Section { a, b, c }).unwrap();
    Model::with_scheme(rod, ends, effects, scheme).unwrap()
}

/// Largest difference between two solutions' nodal positions (m).
fn position_gap(a: &Solution, b: &Solution) -> f64 {
    a.nodes()
        .iter()
        .zip(b.nodes())
        .flat_map(|(p, q)| (0..3).map(move |k| (p.r[k] - q.r[k]).abs()))
        .fold(0.0, f64::max)
}

#[test]
fn a_predicted_hermite_solve_reaches_the_equilibrium_of_its_own_load_path() {
    let weight = Effect::Weight {
        per_length: [0.0, 1.0, -10.0],
    };
    let curvature = Effect::IntrinsicCurvature {
        curvature: [0.02, 0.0, 0.01],
    };
    for scheme in [Scheme::Hermite4, Scheme::Hermite6] {
        for effects in [vec![], vec![weight.clone(), curvature.clone()]] {
            let model = cantilever(scheme, 6, effects.clone());
            let own =
                solution::solve_on_own_path(model.clone(), &Generated, Options::default()).unwrap();
            let predicted = solution::solve(model, &Generated, Options::default()).unwrap();
            let label = format!("{scheme}, {} effects", effects.len());
            assert!(own.predictor.is_none(), "{label}");
            let p = predicted.predictor.as_ref().expect("a predicted solve");
            assert_eq!(p.scheme, Scheme::Midpoint, "{label}");
            // The correction is Newton at full load with full steps, keeping
            // the Jacobian's factors while they contract (`Newton::correct`):
            // at most CORRECTION_ITERATIONS Jacobians and as many steps with
            // kept factors.
            let steps = &p.correction.iterations;
            assert!(
                p.correction.factorizations <= CORRECTION_ITERATIONS
                    && steps.len() <= 2 * CORRECTION_ITERATIONS + 1,
                "{label}: {} factorisations, {steps:?}",
                p.correction.factorizations
            );
            let (last, taken) = steps.split_last().expect("a converged record");
            assert!(taken.iter().all(|it| it.damping == 1.0), "{label}");
            assert!(last.residual <= Options::default().tolerance(), "{label}");
            assert!(steps.iter().all(|it| it.lambda == 1.0), "{label}");
            assert_eq!(p.correction.path, vec![1.0], "{label}");
            // The merged record: the path's iterations, then the correction's.
            assert_eq!(
                predicted.report.iterations.len(),
                p.path.iterations.len() + steps.len(),
                "{label}"
            );
            assert_eq!(predicted.report.path, p.path.path, "{label}");
            assert_eq!(
                predicted.report.sign_changes, p.path.sign_changes,
                "{label}"
            );
            assert!(
                predicted.report.residual <= Options::default().tolerance(),
                "{label}"
            );
            // The same equilibrium: the two differ by Newton's tolerance, far
            // below the scheme's error on this mesh (1e-4 m and more here).
            let gap = position_gap(&predicted, &own);
            assert!(gap < 1e-8, "{label}: positions differ by {gap:e} m");
            // And not the midpoint one: the correction moved the state.
            let mid = solution::solve(
                Model::new(
                    predicted.model.rod().clone(),
                    predicted.model.ends().clone(),
                    effects.clone(),
                )
                .unwrap(),
                &Generated,
                Options::default(),
            )
            .unwrap();
            let moved = position_gap(&predicted, &mid);
            assert!(
                moved > 1e-4,
                "{label}: only {moved:e} m from the midpoint solution"
            );
        }
    }
}

#[test]
fn midpoint_and_direct_solves_are_not_predicted() {
    let model = cantilever(Scheme::Midpoint, 6, vec![]);
    let s = solution::solve(model, &Generated, Options::default()).unwrap();
    assert!(s.predictor.is_none());
    let model = cantilever(Scheme::Hermite6, 6, vec![]);
    let s = solution::solve(model, &Generated, solution::direct()).unwrap();
    assert!(s.predictor.is_none());
    assert_eq!(s.report.path, vec![1.0]);
}

/// `spanrod solve` says which scheme followed the path: the text line and the
/// JSON keys `load_path_scheme` and `correction_iterations` (`docs/scene.md`).
#[test]
fn the_cli_reports_the_predictor_path() {
    let dir = std::env::temp_dir().join(format!("spanrod_predictor_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (scheme, path_scheme, corrected) in [
        ("hermite6", "midpoint", true),
        ("hermite4", "midpoint", true),
        ("midpoint", "midpoint", false),
    ] {
        let scene = dir.join(format!("{scheme}.toml"));
        std::fs::write(
            &scene,
            format!(
                "[rod]\nlength = 1.0\nelements = 8\nscheme = \"{scheme}\"\n\
                 [section]\nbending_stiffness = 1.0\ntorsional_stiffness = 0.8\n\
                 [ends.p0]\npreset = \"clamped\"\nposition = [0.0, 0.0, 0.0]\ntangent = [1.0, 0.0, 0.0]\n\
                 [ends.pl]\npreset = \"free\"\ny = {{ force = -5 }}\n"
            ),
        )
        .unwrap();
        let json = dir.join(format!("{scheme}.json"));
        let stdout = support::spanrod_ok(&[&"solve", &scene, &"--json", &json]);
        assert_eq!(
            stdout.contains("load path  followed with midpoint elements"),
            corrected,
            "{scheme}: {stdout}"
        );
        let doc: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        assert_eq!(doc["load_path_scheme"], path_scheme, "{scheme}");
        let correction = &doc["correction_iterations"];
        if corrected {
            let k = correction.as_u64().unwrap();
            assert!((1..=6).contains(&k), "{scheme}: {k}");
        } else {
            assert!(correction.is_null(), "{scheme}: {correction}");
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

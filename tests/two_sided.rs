//! The two-sided block-banded elimination (`Elimination::TwoSided`: from P0
//! and from PL at once, meeting at the middle node, the halves on two
//! threads): the same numbers on one thread and on two, bit for bit, for
//! one Newton iteration and for whole solves; and the top-down elimination's
//! step and solution up to rounding (it pivots in other windows, so not bit
//! for bit). With and without the roll-gauge unknown, with effects.

use rodcore::assembly::System;
use rodcore::model::Model;
use rodcore::newton::{Elimination, LinearChoice, Newton, Options, TWO_SIDED_MIN_ELEMENTS};
use spanrod::kernels::Generated;
use spanrod_cli::bench::scenes;

mod support;
use support::models::{nudge, pinned_pinned};

const ELEMENTS: usize = 300;

fn models() -> Vec<(&'static str, Model)> {
    vec![
        ("pinned_pinned", pinned_pinned(ELEMENTS)),
        ("helix", scenes::helix(ELEMENTS).model),
        (
            "landing_string_scene",
            scenes::landing_string_scene(ELEMENTS)
                .expect("examples/landing_string.toml")
                .model,
        ),
    ]
}

fn options(elimination: Elimination, threads: usize) -> Options {
    Options::default()
        .with_threads(threads)
        .expect("at least one thread")
        .with_linear(LinearChoice::Banded)
        .with_elimination(elimination)
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn max_abs(a: &[f64]) -> f64 {
    a.iter().fold(0.0, |m: f64, x| m.max(x.abs()))
}

/// A regular state off the solution: solved top-down, nudged.
fn state(name: &str, model: &Model) -> Vec<f64> {
    let solution =
        rodcore::solution::solve(model.clone(), &Generated, options(Elimination::TopDown, 1))
            .unwrap_or_else(|e| panic!("{name}: {e}"));
    let mut x = solution.x;
    nudge(&mut x, 1e-3);
    x
}

#[test]
fn one_iteration_on_two_threads_is_the_one_thread_iteration_bit_for_bit() {
    for (name, model) in models() {
        let x = state(name, &model);
        let step = |elimination, threads| {
            let mut system = System::new(model.clone(), &Generated);
            let mut newton = Newton::new(&mut system, options(elimination, threads)).unwrap();
            let expected = match (elimination, threads) {
                (Elimination::TopDown, _) => None,
                (_, t) => Some(t),
            };
            assert_eq!(newton.elimination_threads(), expected, "{name}");
            // Twice: the second iteration reuses every buffer of the first.
            let first = newton.iteration(&x, 1.0).expect("regular");
            let trial = newton.iteration(&x, 1.0).expect("regular");
            assert_eq!(first, trial, "{name}: the same iteration twice");
            (newton.last_step().to_vec(), trial)
        };
        let (one, trial_one) = step(Elimination::TwoSided, 1);
        let (two, trial_two) = step(Elimination::TwoSided, 2);
        let (top_down, trial_top_down) = step(Elimination::TopDown, 1);
        assert_eq!(one, two, "{name}: step, one thread against two");
        assert_eq!(trial_one, trial_two, "{name}: trial residual");
        let d = max_abs_diff(&two, &top_down);
        assert!(
            d <= 1e-9 * max_abs(&top_down) && max_abs(&top_down) > 0.0,
            "{name}: two-sided step off the top-down one by {d:e} (step {:e})",
            max_abs(&top_down)
        );
        let dt = (trial_two - trial_top_down).abs();
        assert!(
            dt <= 1e-6 * trial_top_down.max(1e-12),
            "{name}: trial residual {trial_two:e} against {trial_top_down:e}"
        );
    }
}

#[test]
fn solves_on_two_threads_agree_with_one_thread_and_with_top_down() {
    for (name, model) in models() {
        let mut system = System::new(model.clone(), &Generated);
        let auto = Options::default().with_threads(2).expect("two threads");
        let picked = Newton::new(&mut system, auto)
            .unwrap()
            .elimination_threads();
        assert_eq!(
            picked,
            Some(2),
            "{name}: `Auto` with two threads at {ELEMENTS} elements (from {TWO_SIDED_MIN_ELEMENTS})"
        );
        let mut system = System::new(model.clone(), &Generated);
        let default = Newton::new(&mut system, Options::default()).unwrap();
        assert_eq!(
            default.elimination_threads(),
            None,
            "{name}: the default is top-down"
        );
        let solve = |options: Options| {
            rodcore::solution::solve(model.clone(), &Generated, options)
                .unwrap_or_else(|e| panic!("{name}: {e}"))
        };
        // `Auto` with two threads: two-sided at this size.
        let two = solve(Options::default().with_threads(2).expect("two threads"));
        let one = solve(options(Elimination::TwoSided, 1));
        // The default: top-down on one thread.
        let top_down = solve(Options::default());
        assert_eq!(two.x, one.x, "{name}: solution, two threads against one");
        assert_eq!(
            two.report.iterations.len(),
            one.report.iterations.len(),
            "{name}"
        );
        let d = max_abs_diff(&two.x, &top_down.x);
        assert!(
            d <= 1e-8 * max_abs(&top_down.x),
            "{name}: two-sided solution off the top-down one by {d:e}"
        );
    }
}

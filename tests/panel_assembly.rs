//! Assembling straight into the block-banded solver's panels (and eliminating
//! each window as its element arrives, as `Newton` does) gives the same
//! factorisation as factoring the CSR values, bit for bit, on the generated
//! kernels: with and without the roll-gauge unknown (a 29- or 28-column first
//! window), with effects; the Newton step from the forward substitution done
//! during the elimination (`assembly_forward`, `solve_forwarded`) is the
//! step solved afterwards, bit for bit; and `Newton` with the banded LU
//! reaches faer's solution.

use rodcore::assembly::System;
use rodcore::model::Model;
use rodcore::newton::banded::BandedSolver;
use rodcore::newton::{LinearChoice, Options};
use spanrod::kernels::Generated;
use spanrod_cli::bench::scenes;

mod support;
use support::models::{nudge, pinned_pinned};

fn models() -> Vec<(&'static str, Model)> {
    vec![
        ("pinned_pinned", pinned_pinned(16)),
        ("helix", scenes::helix(12).model),
        (
            "landing_string_scene",
            scenes::landing_string_scene(24)
                .expect("examples/landing_string.toml")
                .model,
        ),
        (
            "landing_string",
            scenes::landing_string(24, scenes::LANDING_OFFSET).model,
        ),
    ]
}

/// A regular state near the solution: the model solved with faer, nudged.
fn state(name: &str, model: &Model) -> Vec<f64> {
    let options = Options::default().with_linear(LinearChoice::Faer);
    let solution = rodcore::solution::solve(model.clone(), &Generated, options)
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    let mut x = solution.x;
    nudge(&mut x, 1e-6);
    x
}

#[test]
fn panels_assembled_in_place_factor_as_the_csr_values() {
    for (name, model) in models() {
        let x = state(name, &model);
        let mut sys = System::new(model, &Generated);
        let (n, nnz) = (sys.unknowns(), sys.nnz());
        let (mut res, mut vals) = (vec![0.0; n], vec![0.0; nnz]);
        sys.evaluate(&x, 1.0, &mut res, Some(&mut vals));
        let mut csr = BandedSolver::new(sys.model().layout(), sys.row_ptr(), sys.col_idx())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let sign = csr
            .factor(&vals)
            .unwrap_or_else(|e| panic!("{name}: {e:?}"));
        let mut expected = res.clone();
        csr.solve(&mut expected);
        for eliminate in [true, false] {
            let mut direct = BandedSolver::new(sys.model().layout(), sys.row_ptr(), sys.col_idx())
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            // Values of an earlier, different factorisation must all be overwritten.
            let other: Vec<f64> = vals.iter().map(|v| 3.0 * v + 1.0).collect();
            let _ = direct.factor(&other);
            let mut res2 = vec![f64::NAN; n];
            let mut sink = direct.assembly(eliminate);
            sys.evaluate_into(&x, 1.0, &mut res2, &mut sink);
            let sign2 = sink.finish().unwrap_or_else(|e| panic!("{name}: {e:?}"));
            assert_eq!(res2, res, "{name}: residual");
            assert_eq!(sign2, sign, "{name}: sign of det J");
            direct.solve(&mut res2);
            assert_eq!(res2, expected, "{name}, eliminate {eliminate}: step");
        }
        // As `Newton` runs it: the step's forward substitution done during
        // the elimination, then only the back substitution.
        let mut forward = BandedSolver::new(sys.model().layout(), sys.row_ptr(), sys.col_idx())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let mut dx = vec![f64::NAN; n];
        assert!(
            !forward.solve_forwarded(&mut dx),
            "{name}: no residual was forward-substituted yet"
        );
        let mut res3 = vec![f64::NAN; n];
        let mut sink = forward.assembly_forward();
        sys.evaluate_into(&x, 1.0, &mut res3, &mut sink);
        let sign3 = sink.finish().unwrap_or_else(|e| panic!("{name}: {e:?}"));
        assert_eq!(sign3, sign, "{name}: sign of det J, forward");
        assert!(forward.solve_forwarded(&mut dx), "{name}: forwarded");
        let minus: Vec<f64> = expected.iter().map(|v| -v).collect();
        assert_eq!(dx, minus, "{name}: step by back substitution alone");
        // A later plain solve overwrites what was forward-substituted.
        let mut other = res.clone();
        forward.solve(&mut other);
        assert!(!forward.solve_forwarded(&mut dx), "{name}: stale forward");
    }
}

#[test]
fn newton_with_the_banded_lu_reaches_the_faer_solution() {
    for (name, model) in models() {
        let solve = |linear| {
            let options = Options::default().with_linear(linear);
            rodcore::solution::solve(model.clone(), &Generated, options)
                .unwrap_or_else(|e| panic!("{name}, {linear:?}: {e}"))
        };
        let (faer, banded) = (solve(LinearChoice::Faer), solve(LinearChoice::Banded));
        let scale = faer.x.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        let worst = faer
            .x
            .iter()
            .zip(&banded.x)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            worst < 1e-8 * scale,
            "{name}: banded differs from faer by {worst}"
        );
    }
}

//! The block-banded LU against faer's sparse LU on the same patterns: random
//! values, and the assembled Jacobians of real models (the circle and the
//! cantilever of `tests/solver.rs`, the landing string of
//! `examples/landing_string.toml` and its proxy, the helix, a both-pinned rod
//! with the roll gauge), solutions to 1e-10 relative and the sign of `det J`.
//! (That the factorisations allocate nothing is checked in `tests/no_alloc.rs`,
//! which owns the counting allocator.)

use rodcore::assembly::System;
use rodcore::effects::Effect;
use rodcore::ends::{Condition, EndConditions, EndSpec, LoadFrame};
use rodcore::model::Model;
use rodcore::newton::Options;
use rodcore::newton::banded::BandedSolver;
use rodcore::newton::linear::{LinearError, LinearSolver};
use rodcore::rod::{Rod, Section};
use rodcore::start::{self, quat_from_axes};
use spanrod::kernels::Generated;
use spanrod_cli::bench::scenes;
use spanrod_cli::check::Rng;

mod support;
use support::models::pinned_pinned;

const I3: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

fn loaded(position: [f64; 3], attitude: [f64; 4], load: [f64; 6], frame: LoadFrame) -> EndSpec {
    let mut conditions = [Condition::Load {
        value: 0.0,
        frame: LoadFrame::Dead,
    }; 6];
    for k in 0..6 {
        conditions[k] = Condition::Load {
            value: load[k],
            frame: if k < 3 { LoadFrame::Dead } else { frame },
        };
    }
    EndSpec {
        position,
        attitude,
        axes: I3,
        conditions,
        preset: None,
    }
}

/// The circle of `tests/solver.rs`: clamped, a follower end moment.
fn circle(n: usize) -> Model {
    let q0 = quat_from_axes([1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]);
    let ends = EndConditions {
        p0: EndSpec::clamped([0.0; 3], q0),
        pl: loaded(
            [0.0, 40.0, 0.0],
            q0,
            [0.0, 0.0, 0.0, 5.0, 0.0, 0.0],
            LoadFrame::Follower,
        ),
        gauge: false,
    };
    let rod = Rod::uniform(40.0, n, Section::isotropic(100.0, 80.0)).unwrap();
    Model::new(rod, ends, vec![]).unwrap()
}

/// The heavy cantilever of `tests/solver.rs`.
fn cantilever(n: usize) -> Model {
    let q0 = quat_from_axes([0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]);
    let ends = EndConditions {
        p0: EndSpec::clamped([0.0; 3], q0),
        pl: loaded([10.0, 0.0, 0.0], q0, [0.0; 6], LoadFrame::Dead),
        gauge: false,
    };
    let rod = Rod::uniform(10.0, n, Section::isotropic(100.0, 80.0)).unwrap();
    Model::new(
        rod,
        ends,
        vec![Effect::Weight {
            per_length: [0.0, 0.0, -5.0],
        }],
    )
    .unwrap()
}

fn models() -> Vec<(&'static str, Model)> {
    vec![
        ("circle", circle(20)),
        ("cantilever", cantilever(30)),
        ("pinned_pinned", pinned_pinned(16)),
        (
            "landing_string",
            scenes::landing_string(24, scenes::LANDING_OFFSET).model,
        ),
        ("helix", scenes::helix(12).model),
        (
            "landing_string_scene",
            scenes::landing_string_scene(24)
                .expect("examples/landing_string.toml")
                .model,
        ),
    ]
}

fn inf(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// Factors and solves with both solvers; asserts equal signs and solutions.
fn compare(name: &str, sys: &System, vals: &[f64], rhs: &[f64]) {
    let n = sys.unknowns();
    let mut faer = LinearSolver::new(n, sys.row_ptr(), sys.col_idx()).expect("faer analysis");
    let mut banded = BandedSolver::new(sys.model().layout(), sys.row_ptr(), sys.col_idx())
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    let sf = faer
        .factor(vals)
        .unwrap_or_else(|e| panic!("{name}: faer {e:?}"));
    let sb = banded
        .factor(vals)
        .unwrap_or_else(|e| panic!("{name}: banded {e:?}"));
    if n <= 400 {
        let mut dense = nalgebra::DMatrix::<f64>::zeros(n, n);
        for row in 0..n {
            for k in sys.row_ptr()[row]..sys.row_ptr()[row + 1] {
                dense[(row, sys.col_idx()[k])] += vals[k];
            }
        }
        let sv = dense.clone().svd(false, false).singular_values;
        assert!(
            sv.min() > 1e-12 * sv.max(),
            "{name}: numerically singular, the sign means nothing"
        );
        let det = dense.lu().determinant();
        assert_eq!(
            det.signum(),
            sb,
            "{name}: banded sign against dense LU ({det:e})"
        );
        assert_eq!(
            det.signum(),
            sf,
            "{name}: faer sign against dense LU ({det:e})"
        );
    }
    assert_eq!(sf, sb, "{name}: sign of det J");
    let (mut xf, mut xb) = (rhs.to_vec(), rhs.to_vec());
    faer.solve(&mut xf);
    banded.solve(&mut xb);
    let diff: Vec<f64> = xf.iter().zip(&xb).map(|(a, b)| a - b).collect();
    let rel = inf(&diff) / inf(&xf);
    assert!(rel <= 1e-10, "{name}: relative difference {rel:e}");
    // And the banded solution solves the system (scaled residual).
    let mut r = rhs.to_vec();
    for (row, ri) in r.iter_mut().enumerate() {
        for k in sys.row_ptr()[row]..sys.row_ptr()[row + 1] {
            *ri -= vals[k] * xb[sys.col_idx()[k]];
        }
    }
    let scale = inf(vals) * inf(&xb) + inf(rhs);
    assert!(inf(&r) <= 1e-12 * scale, "{name}: residual {:e}", inf(&r));
}

/// The converged state of a model (the helix from its exact field).
fn solved(name: &str, model: &Model) -> Vec<f64> {
    let solution = if name == "helix" {
        let scene = scenes::helix(model.layout().elements);
        rodcore::solution::solve_from(model.clone(), &Generated, scene.options, &scene.start)
    } else {
        rodcore::solution::solve(model.clone(), &Generated, Options::default())
    };
    solution.unwrap_or_else(|e| panic!("{name}: {e}")).x
}

#[test]
fn assembled_jacobians_match_faer() {
    let mut rng = Rng::new(11);
    for (name, model) in models() {
        let (x0, _) = start::strategy(&model);
        let x_star = solved(name, &model);
        let mut sys = System::new(model, &Generated);
        let n = sys.unknowns();
        let near: Vec<f64> = x_star
            .iter()
            .zip(sys.col_scale())
            .map(|(v, s)| v + 0.05 * s * rng.normal())
            .collect();
        let mut states = vec![
            ("near the solution", near, 0.7),
            ("solution", x_star.clone(), 1.0),
        ];
        // The both-pinned start is regular since the arc keeps the reference
        // roll (rodcore::start::arc): before, its frame sat half a turn of roll
        // away, where the roll-gauge row has no derivative along the roll, and
        // both solvers called it singular.
        states.push(("start", x0, 0.5));
        for (label, x, lambda) in states {
            let (mut res, mut vals) = (vec![0.0; n], vec![0.0; sys.nnz()]);
            sys.evaluate(&x, lambda, &mut res, Some(&mut vals));
            compare(&format!("{name} ({label})"), &sys, &vals, &res);
        }
    }
}

#[test]
fn random_values_on_the_patterns_match_faer() {
    let mut rng = Rng::new(5);
    for (name, model) in models() {
        let (x0, _) = start::strategy(&model);
        let mut sys = System::new(model, &Generated);
        let mut res = vec![0.0; sys.unknowns()];
        let mut base = vec![0.0; sys.nnz()];
        sys.evaluate(&x0, 1.0, &mut res, Some(&mut base));
        for trial in 0..4 {
            // Random values near the assembled Jacobian (every stored entry
            // scaled by 1 ± 0.2, plus noise of 1% of the largest entry on
            // stored entries that are zero there): the same pattern, well
            // conditioned like the real Jacobian.
            let mut vals = base.clone();
            let big = inf(&base);
            for v in vals.iter_mut() {
                *v = *v * (1.0 + rng.range(-0.2, 0.2)) + 0.01 * big * rng.range(-1.0, 1.0);
            }
            let rhs: Vec<f64> = (0..sys.unknowns()).map(|_| rng.normal()).collect();
            compare(&format!("{name} (random {trial})"), &sys, &vals, &rhs);
        }
    }
}

#[test]
fn a_singular_jacobian_is_reported() {
    let sys = System::new(cantilever(8), &Generated);
    let (x0, _) = start::strategy(sys.model());
    let mut sys = sys;
    let n = sys.unknowns();
    let (mut res, mut vals) = (vec![0.0; n], vec![0.0; sys.nnz()]);
    sys.evaluate(&x0, 1.0, &mut res, Some(&mut vals));
    // Zero one unknown's column: the matrix is exactly singular.
    let col = sys.model().layout().node_offset(4) + 12;
    for (k, &c) in sys.col_idx().iter().enumerate() {
        if c == col {
            vals[k] = 0.0;
        }
    }
    let mut banded = BandedSolver::new(sys.model().layout(), sys.row_ptr(), sys.col_idx()).unwrap();
    assert!(matches!(
        banded.factor(&vals),
        Err(LinearError::Singular { .. })
    ));
}

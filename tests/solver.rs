//! The solver on closed-form cases of docs/theory.md section 8, through the public API,
//! with the generated and with the reference kernels.

use rodcore::assembly::System;
use rodcore::effects::Effect;
use rodcore::ends::{EndConditions, EndSpec, LoadFrame};
use rodcore::kernel::KernelSet;
use rodcore::model::Model;
use rodcore::newton::{Newton, Options, SolveReport};
use rodcore::reference::Reference;
use rodcore::rod::{Rod, Section};
use rodcore::scheme::Scheme;
use rodcore::start::{self, quat_from_axes};
use spanrod::kernels::Generated;
use spanrod_cli::verify::cases::Case;

fn solve(model: Model, set: &dyn KernelSet) -> (Vec<f64>, SolveReport, Model) {
    let (x0, _) = start::strategy(&model);
    let mut sys = System::new(model, set);
    let mut newton = Newton::new(&mut sys, Options::default()).expect("analysis");
    match newton.solve(&x0) {
        Ok((x, report)) => {
            let m = newton.system().model().clone();
            (x, report, m)
        }
        Err(e) => panic!(
            "{e}\n{}",
            e.report().map(|r| r.history()).unwrap_or_default()
        ),
    }
}

fn positions(model: &Model, x: &[f64]) -> Vec<[f64; 3]> {
    (0..model.layout().nodes())
        .map(|i| {
            let o = model.layout().node_offset(i);
            [x[o], x[o + 1], x[o + 2]]
        })
        .collect()
}

/// The circle of `spanrod verify` with end moment `m` (N m) on `n` elements:
/// the largest nodal distance to the exact circle (m).
fn circle(m: f64, n: usize, set: &dyn KernelSet) -> f64 {
    let case = Case::Circle { moment: m };
    let model = case.model(Scheme::Midpoint, n).unwrap();
    let s = model.rod().node_s();
    let (x, report, model) = solve(model, set);
    let exact = case.exact();
    let err = positions(&model, &x)
        .iter()
        .zip(&s)
        .map(|(p, &si)| {
            let e = exact.position(si);
            ((p[0] - e[0]).powi(2) + (p[1] - e[1]).powi(2) + (p[2] - e[2]).powi(2)).sqrt()
        })
        .fold(0.0, f64::max);
    assert!(report.residual <= 1e-10, "{}", report.history());
    err
}

#[test]
fn circle_beats_the_paper_at_n_40() {
    // Goal (verification issue): M = 2.5 N m below 1 cm at n = 40. Measured:
    // 1.07e-3 m. (M = 7.5 and 10 give 1.02e-2 and 1.67e-2 m at n = 40 with
    // these parameters: the error grows like the curvature squared.)
    let e = circle(2.5, 40, &Generated);
    assert!(e < 0.01, "M = 2.5: max error {e} m at n = 40");
}

#[test]
fn circle_converges_at_second_order() {
    for m in [2.5, 5.0, 7.5, 10.0] {
        let e1 = circle(m, 20, &Generated);
        let e2 = circle(m, 40, &Generated);
        let order = (e1 / e2).log2();
        assert!(
            (order - 2.0).abs() < 0.1,
            "M = {m}: observed order {order} ({e1} -> {e2})"
        );
    }
}

#[test]
fn generated_and_reference_kernels_give_the_same_answer() {
    let eg = circle(5.0, 20, &Generated);
    let er = circle(5.0, 20, &Reference);
    assert!(
        (eg - er).abs() <= 1e-10 * eg.abs().max(1e-3),
        "{eg} vs {er}"
    );
}

#[test]
fn cantilever_under_weight_balances_globally() {
    let (a, c, l) = (100.0, 80.0, 10.0);
    let q0 = quat_from_axes([0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]);
    let ends = EndConditions {
        p0: EndSpec::clamped([0.0; 3], q0),
        pl: EndSpec::loaded([l, 0.0, 0.0], q0, [0.0; 3], [0.0; 3], LoadFrame::Dead),
        gauge: false,
    };
    let rod = Rod::uniform(l, 30, Section::isotropic(a, c)).unwrap();
    let w = [0.0, 0.0, -5.0];
    let (x, report, model) = solve(
        Model::new(rod, ends, vec![Effect::Weight { per_length: w }]).unwrap(),
        &Generated,
    );
    // Global force balance: the clamp carries the whole weight (inertial force unknown).
    let n0 = [x[11], x[12], x[13]];
    assert!(
        (n0[2] - w[2] * l).abs() < 1e-9 * w[2].abs() * l,
        "n(0) = {n0:?}, {}",
        report.history()
    );
    let tip = positions(&model, &x)[model.layout().elements];
    assert!(tip[2] < -1.0, "a heavy cantilever hangs: tip {tip:?}");
}

/// The paper's helix (docs/theory.md section 8): force-controlled PL, started warm
/// from the exact continuum field, plain Newton at full load; returns the largest
/// nodal distance to the exact helix.
fn helix(radius: f64, th_deg: f64, n: usize, set: &dyn KernelSet) -> (f64, SolveReport) {
    helix_from(radius, th_deg, n, set, true)
}

/// The helix of `spanrod verify`, warm (from its exact field, moved 1 µm off
/// it, plain Newton) or from the solver's own strategy along the load path.
fn helix_from(
    radius: f64,
    th_deg: f64,
    n: usize,
    set: &dyn KernelSet,
    warm: bool,
) -> (f64, SolveReport) {
    let case = Case::Helix {
        radius,
        nutation_deg: th_deg,
    };
    let model = case.model(Scheme::Midpoint, n).unwrap();
    let s = model.rod().node_s();
    let x0 = if warm {
        case.warm_start(&model)
    } else {
        start::strategy(&model).0
    };
    let mut sys = System::new(model, set);
    let options = Options::default().with_strategy(if warm {
        rodcore::newton::Strategy::Direct
    } else {
        rodcore::newton::Strategy::LoadPath
    });
    let mut newton = Newton::new(&mut sys, options).expect("analysis");
    let (x, report) = match newton.solve(&x0) {
        Ok(v) => v,
        Err(e) => panic!(
            "{e}\n{}",
            e.report().map(|r| r.history()).unwrap_or_default()
        ),
    };
    let model = &newton.system().model();
    let exact = case.exact();
    let err = positions(model, &x)
        .iter()
        .zip(&s)
        .map(|(p, &si)| {
            let ex = exact.position(si);
            ((p[0] - ex[0]).powi(2) + (p[1] - ex[1]).powi(2) + (p[2] - ex[2]).powi(2)).sqrt()
        })
        .fold(0.0, f64::max);
    (err, report)
}

#[test]
fn helix_beats_the_paper_at_n_40() {
    // Goal: R = 5 m, th = 60 deg below 5 cm at n = 40 (paper: 5-7 cm).
    let (e, report) = helix(5.0, 60.0, 40, &Generated);
    assert!(e < 0.05, "helix error {e} m at n = 40");
    // Quadratic convergence near the solution: the last residuals fall at least
    // like the square of the previous ones (scaled, so O(1) constants).
    let r: Vec<f64> = report
        .iterations
        .iter()
        .map(|i| i.residual)
        .filter(|r| *r > 1e-14)
        .collect();
    for w in r.windows(2).skip(1) {
        if w[0] < 1e-3 {
            assert!(
                w[1] <= 10.0 * w[0] * w[0] + 1e-14,
                "not quadratic:\n{}",
                report.history()
            );
        }
    }
}

#[test]
fn helix_converges_at_second_order() {
    for (r, th) in [(2.0, 15.0), (3.0, 30.0), (4.0, 45.0), (5.0, 60.0)] {
        let (e1, _) = helix(r, th, 40, &Generated);
        let (e2, _) = helix(r, th, 80, &Generated);
        let order = (e1 / e2).log2();
        assert!(
            (order - 2.0).abs() < 0.1,
            "helix ({r}, {th}): order {order} ({e1} -> {e2})"
        );
    }
}

#[test]
#[ignore]
fn print_helix_from_strategy() {
    for (r, th) in [(2.0, 15.0), (3.0, 30.0), (4.0, 45.0), (5.0, 60.0)] {
        let (e, rep) = helix_from(r, th, 40, &Generated, false);
        println!(
            "helix R {r} th {th}: distance {e:.4e} m, {} iterations, {} steps, arclength from {:?}, sign changes {:?}",
            rep.iterations.len(),
            rep.continuation_steps,
            rep.arclength_from,
            rep.sign_changes
        );
    }
}

#[test]
#[ignore]
fn print_circle_errors() {
    for (r, th) in [(2.0, 15.0), (3.0, 30.0), (4.0, 45.0), (5.0, 60.0)] {
        for n in [20, 40, 80, 160] {
            println!(
                "helix R {r} th {th} n {n} err {:.6e}",
                helix(r, th, n, &Generated).0
            );
        }
    }
    for m in [2.5, 5.0, 7.5, 10.0] {
        for n in [20, 40, 80, 160] {
            println!("M {m} n {n} err {:.6e}", circle(m, n, &Generated));
        }
    }
}

/// The load path's points short of full load are held to `path_tolerance`,
/// the full-load point to `tolerance`: with a tolerance at verify's 1e-13 the
/// answer still meets it, while some path point stopped above it (so the
/// looser test was used there); and the answer is the one found with every
/// point held to 1e-13.
#[test]
fn path_points_meet_path_tolerance_and_the_answer_meets_tolerance() {
    let case = Case::Circle { moment: 2.5 };
    let run = |path_tolerance: f64| {
        let model = case.model(Scheme::Midpoint, 40).unwrap();
        let (x0, _) = start::strategy(&model);
        let mut sys = System::new(model, &Generated);
        let options = Options::default()
            .with_tolerance(1e-13)
            .and_then(|o| o.with_path_tolerance(path_tolerance))
            .expect("valid tolerances")
            // The path's own points: without the direct step, which takes
            // the whole load at once here.
            .with_direct_step(false);
        let mut newton = Newton::new(&mut sys, options).expect("analysis");
        newton.solve(&x0).expect("the circle solves")
    };
    let (loose, report) = run(1e-8);
    let (tight, tight_report) = run(1e-13);
    let last = report.iterations.last().expect("records");
    assert_eq!(last.lambda, 1.0);
    assert!(report.residual <= 1e-13, "{}", report.history());
    // A converged record is the one whose step is 0 (`Iteration::converged`).
    let path_points: Vec<f64> = report
        .iterations
        .iter()
        .filter(|it| it.step == 0.0 && it.lambda < 1.0)
        .map(|it| it.residual)
        .collect();
    assert!(!path_points.is_empty(), "{}", report.history());
    assert!(path_points.iter().all(|&r| r <= 1e-8), "{path_points:?}");
    assert!(path_points.iter().any(|&r| r > 1e-13), "{path_points:?}");
    assert!(tight_report.residual <= 1e-13);
    let gap = loose
        .iter()
        .zip(&tight)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(gap <= 1e-9, "the two answers differ by {gap}");
}

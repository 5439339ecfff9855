//! Loads on very stiff rods: a cantilever with `EI / (P L²)` from 1e-6 to
//! 1e14 keeps its tip load (the convergence test measures the force and
//! moment rows against the applied loads as well as the stiffness), and every
//! solution balances its loads (`rodcore::equilibrium`).

use rodcore::ends::{EndConditions, EndSpec, LoadFrame};
use rodcore::model::Model;
use rodcore::rod::{Rod, Section};
use rodcore::scheme::Scheme;
use rodcore::solution::Solution;

const LENGTH: f64 = 1.0;

/// A cantilever along z, clamped at the origin, tip force `p` (N) along x.
fn cantilever(bending: f64, p: f64, n: usize, scheme: Scheme) -> Model {
    let q = [1.0, 0.0, 0.0, 0.0];
    let rod = Rod::uniform(LENGTH, n, Section::isotropic(bending, bending / 1.3)).unwrap();
    let ends = EndConditions {
        p0: EndSpec::clamped([0.0; 3], q),
        pl: EndSpec::loaded(
            [0.0, 0.0, LENGTH],
            q,
            [p, 0.0, 0.0],
            [0.0; 3],
            LoadFrame::Dead,
        ),
        gauge: false,
    };
    Model::with_scheme(rod, ends, vec![], scheme).unwrap()
}

fn solve(model: Model) -> Solution {
    match spanrod::solve(model) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    }
}

/// The tip deflection along x (m), and the clamp's reactions checked against
/// the tip load: force `-P`, moment `-(r_L - r_0) × P` (relative 1e-9).
fn tip(solution: &Solution, p: f64) -> f64 {
    let v = solution.end_values();
    let (f0, fl, m0) = (v.force[0], v.force[1], v.moment[0]);
    let close = |a: f64, b: f64, size: f64, what: &str| {
        assert!(
            (a - b).abs() <= 1e-9 * size,
            "{what}: {a:e} against {b:e} (P = {p:e} N)"
        )
    };
    close(fl[0], p, p, "tip force");
    close(f0[0], -p, p, "clamp force");
    let arm = [
        v.position[1][0] - v.position[0][0],
        v.position[1][1] - v.position[0][1],
        v.position[1][2] - v.position[0][2],
    ];
    // -(arm × (P, 0, 0)) = -(0, arm_z P, -arm_y P)
    close(m0[1], -arm[2] * p, p * LENGTH, "clamp moment about y");
    close(m0[0], 0.0, p * LENGTH, "clamp moment about x");
    v.position[1][0]
}

#[test]
fn a_2e_12_newton_tip_load_on_a_steel_tube_bends_it() {
    // A steel tube of 10 mm outer and 8 mm inner diameter, 1 m long:
    // EI = 60.9 N m², so EI / (P L²) = 3e13 under 2e-12 N.
    let (e, d, di) = (210e9, 0.010f64, 0.008f64);
    let bending = e * std::f64::consts::PI / 64.0 * (d.powi(4) - di.powi(4));
    let p = 2e-12;
    let exact = p * LENGTH.powi(3) / (3.0 * bending);
    let s = solve(cantilever(bending, p, 20, Scheme::Hermite6));
    let delta = tip(&s, p);
    assert!(
        (delta / exact - 1.0).abs() < 1e-6,
        "tip deflection {delta:e} m against P L³/(3 EI) = {exact:e} m"
    );
}

#[test]
fn the_tip_load_is_kept_from_ei_over_pl2_1e_minus_6_to_1e14() {
    let bending = 1.0;
    // The midpoint mesh's own deflection coefficient in the linear range,
    // where the old scaling already worked.
    let linear = |p: f64, scheme| {
        let s = solve(cantilever(bending, p, 40, scheme));
        tip(&s, p) * 3.0 * bending / (p * LENGTH.powi(3))
    };
    let reference = linear(1e-4, Scheme::Midpoint);
    assert!(
        (reference - 1.0).abs() < 1e-3,
        "midpoint coefficient {reference}"
    );
    for k in (4..=14).step_by(2) {
        let ratio = 10f64.powi(k);
        let p = bending / (ratio * LENGTH * LENGTH);
        let c = linear(p, Scheme::Midpoint);
        assert!(
            (c - reference).abs() < 1e-6,
            "EI/(P L²) = {ratio:e}: coefficient {c} against {reference}"
        );
        let c = linear(p, Scheme::Hermite6);
        assert!(
            (c - 1.0).abs() < 1e-6,
            "hermite6, EI/(P L²) = {ratio:e}: coefficient {c}"
        );
    }
    // Large deflections: the reactions balance the tip load, and the tip
    // swings toward the load.
    for k in [-6, -4, -2, 0, 2] {
        let ratio = 10f64.powi(k);
        let p = bending / (ratio * LENGTH * LENGTH);
        let s = solve(cantilever(bending, p, 200, Scheme::Midpoint));
        let delta = tip(&s, p);
        assert!(
            delta > 0.0 && delta < LENGTH,
            "EI/(P L²) = {ratio:e}: tip {delta}"
        );
    }
}

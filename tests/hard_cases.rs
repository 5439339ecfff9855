//! Hard cases stay numerically stable (the hard-cases issue): each converges, is
//! checked against a known answer or an invariant (global force and moment
//! balance), and has no NaN. Cases that need the exact elastica, the taut-cable
//! and the catenary solutions live beside those solutions.

#![allow(clippy::needless_range_loop)]

use rodcore::effects::Effect;
use rodcore::ends::{Condition, Direction, EndInput, LoadFrame, Preset, resolve};
use rodcore::model::Model;
use rodcore::quat;
use rodcore::rod::{Rod, Section};
use rodcore::solution::Solution;

fn dead(value: f64) -> Condition {
    Condition::Load {
        value,
        frame: LoadFrame::Dead,
    }
}

fn follower(value: f64) -> Condition {
    Condition::Load {
        value,
        frame: LoadFrame::Follower,
    }
}

/// A cantilever clamped at the origin with the given tangent; the free end
/// carries `tip` (dead force and moment, or as given per direction).
fn cantilever(
    length: f64,
    elements: usize,
    section: Section,
    tangent: [f64; 3],
    tip: &[(Direction, Condition)],
    effects: Vec<Effect>,
) -> Model {
    let rod = Rod::uniform(length, elements, section).unwrap();
    let q0 = quat::from_tangent_roll(tangent, 0.0).unwrap();
    let p0 = EndInput::new([0.0; 3], q0, Some(Preset::Clamped));
    let mut pl = EndInput::new([0.0; 3], q0, Some(Preset::Free));
    for (d, c) in tip {
        pl = pl.with(*d, *c);
    }
    let ends = resolve(&p0, &pl, true, rod.length()).unwrap();
    Model::new(rod, ends, effects).unwrap()
}

fn solve(model: Model) -> Solution {
    match spanrod::solve(model) {
        Ok(s) => s,
        Err(spanrod::Error::Solve(e)) => panic!(
            "{e}\n{}",
            e.report().map(|r| r.history()).unwrap_or_default()
        ),
        Err(e) => panic!("{e}"),
    }
}

fn finite(sol: &Solution) {
    assert!(
        sol.x.iter().all(|v| v.is_finite()),
        "a NaN or infinity in the state"
    );
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Global force and moment balance about the origin, with a uniform dead load
/// `f` per length (acting at element midpoints, which the scheme balances
/// exactly) and dead point forces at nodes. Returns the largest imbalance
/// relative to the largest load term.
fn imbalance(sol: &Solution, f: [f64; 3], points: &[(usize, [f64; 3])]) -> f64 {
    let ev = sol.end_values();
    let nodes = sol.nodes();
    let mut force = [0.0; 3];
    let mut moment = [0.0; 3];
    let mut size = 0.0f64;
    let mut add = |r: [f64; 3], fv: [f64; 3], mv: [f64; 3]| {
        let rf = cross(r, fv);
        for k in 0..3 {
            force[k] += fv[k];
            moment[k] += mv[k] + rf[k];
            size = size.max(fv[k].abs()).max((mv[k] + rf[k]).abs());
        }
    };
    for j in 0..2 {
        add(ev.position[j], ev.force[j], ev.moment[j]);
    }
    for e in 0..sol.model.rod().elements() {
        let h = sol.model.rod().element_length(e);
        let mid: [f64; 3] = std::array::from_fn(|k| 0.5 * (nodes[e].r[k] + nodes[e + 1].r[k]));
        add(mid, f.map(|v| v * h), [0.0; 3]);
    }
    for (node, p) in points {
        add(nodes[*node].r, *p, [0.0; 3]);
    }
    let worst = force
        .iter()
        .chain(moment.iter())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    worst / size.max(1e-300)
}

#[test]
fn hanging_vertical_rod_is_straight_with_linear_tension() {
    // Tangent -e_z: Euler angles are singular here, quaternions are not.
    let (l, w) = (10.0, 10.0);
    let sol = solve(cantilever(
        l,
        20,
        Section::isotropic(100.0, 80.0),
        [0.0, 0.0, -1.0],
        &[],
        vec![Effect::Weight {
            per_length: [0.0, 0.0, -w],
        }],
    ));
    finite(&sol);
    for node in sol.nodes() {
        assert!((node.r[2] + node.s).abs() < 1e-12 && node.r[0].abs() < 1e-12);
        // Tension: the force along the tangent is the weight below.
        let tension = -node.force[2];
        assert!(
            (tension - w * (l - node.s)).abs() < 1e-9 * w * l,
            "{node:?}"
        );
    }
}

#[test]
fn hanging_vertical_rod_with_a_lateral_tip_load_balances() {
    let f = [0.0, 0.0, -10.0];
    let sol = solve(cantilever(
        10.0,
        20,
        Section::isotropic(100.0, 80.0),
        [0.0, 0.0, -1.0],
        &[(Direction::X, dead(20.0)), (Direction::Y, dead(-5.0))],
        vec![Effect::Weight { per_length: f }],
    ));
    finite(&sol);
    assert!(imbalance(&sol, f, &[]) < 1e-10);
    let tip = sol.nodes().last().unwrap().r;
    assert!(
        tip[0] > 0.5 && tip[1] < 0.0,
        "the tip swings with the load: {tip:?}"
    );
}

#[test]
fn standing_vertical_rod_below_self_buckling_balances() {
    // w L^3 / EI = 5, below the self-weight buckling value 7.837.
    let f = [0.0, 0.0, -0.5];
    let sol = solve(cantilever(
        10.0,
        40,
        Section::isotropic(100.0, 80.0),
        [0.0, 0.0, 1.0],
        &[(Direction::X, dead(0.01))],
        vec![Effect::Weight { per_length: f }],
    ));
    finite(&sol);
    assert!(imbalance(&sol, f, &[]) < 1e-10);
    assert!(
        sol.report.sign_changes.is_empty(),
        "no bifurcation below buckling"
    );
    let tip = sol.nodes().last().unwrap().r;
    assert!(tip[2] > 9.9 && tip[0] > 0.0, "standing: {tip:?}");
}

/// Largest nodal distance to the exact three-turn circle, and the tip.
fn three_turns(n: usize) -> (f64, [f64; 3]) {
    // L = 6 pi R: the end moment M = A / R rolls the rod into three circles,
    // reached by the load path from the straight rod.
    let (a, l) = (100.0, 40.0);
    let radius = l / (6.0 * std::f64::consts::PI);
    let m = a / radius;
    let q0 = quat::from_axes([1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]);
    let rod = Rod::uniform(l, n, Section::isotropic(a, 80.0)).unwrap();
    let p0 = EndInput::new([0.0; 3], q0, Some(Preset::Clamped));
    let pl = EndInput::new([0.0; 3], q0, Some(Preset::Free)).with(Direction::Rx, follower(m));
    let ends = resolve(&p0, &pl, true, l).unwrap();
    let sol = solve(Model::new(rod, ends, vec![]).unwrap());
    finite(&sol);
    let err = sol
        .nodes()
        .iter()
        .map(|nd| {
            let t = nd.s / radius;
            let ex = [0.0, radius * t.sin(), radius - radius * t.cos()];
            (0..3)
                .map(|k| (nd.r[k] - ex[k]).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .fold(0.0, f64::max);
    (err, sol.nodes().last().unwrap().r)
}

#[test]
fn three_full_turns_by_an_end_moment() {
    // Measured: 5.61e-3 m at n = 240 (h / R = 0.079); second order holds.
    let (e1, _) = three_turns(240);
    let (e2, tip) = three_turns(480);
    let order = (e1 / e2).log2();
    assert!((order - 2.0).abs() < 0.1, "order {order} ({e1} -> {e2} m)");
    assert!(e2 < 2e-3, "three turns: max error {e2} m at n = 480");
    assert!(
        tip.iter().all(|v| v.abs() < 2e-3),
        "back at the clamp: {tip:?}"
    );
}

#[test]
fn torsion_to_bending_ratios_from_1e_minus_3_to_1e3() {
    for ratio in [1e-3, 1e-2, 1e-1, 1.0, 1e1, 1e2, 1e3] {
        let section = Section::isotropic(100.0, 100.0 * ratio);
        let sol = solve(cantilever(
            10.0,
            40,
            section,
            [1.0, 0.0, 0.0],
            &[
                (Direction::Y, dead(3.0)),
                (Direction::Z, dead(-2.0)),
                (Direction::Rx, dead(4.0)),
            ],
            vec![],
        ));
        finite(&sol);
        let b = imbalance(&sol, [0.0; 3], &[]);
        assert!(b < 1e-10, "C/A = {ratio}: imbalance {b}");
    }
}

#[test]
fn twisted_rod_near_the_greenhill_limit_keeps_its_twist() {
    // Clamped at P0, laterally pinned at PL (axial motion free), a dead torque
    // at 0.95 of the pinned-pinned Greenhill value 2 pi A / L (the clamped end
    // only raises the critical value), and a small midspan imperfection.
    let (a, c, l, n) = (100.0, 80.0, 10.0, 40);
    let torque = 0.95 * 2.0 * std::f64::consts::PI * a / l;
    let rod = Rod::uniform(l, n, Section::isotropic(a, c)).unwrap();
    let q0 = [1.0, 0.0, 0.0, 0.0];
    let p0 = EndInput::new([0.0; 3], q0, Some(Preset::Clamped));
    let pl = EndInput::new([0.0, 0.0, l], q0, Some(Preset::Pinned))
        .with(Direction::Z, dead(0.0))
        .with(Direction::Rz, dead(torque));
    let ends = resolve(&p0, &pl, true, l).unwrap();
    let bump = [1e-4, 0.0, 0.0];
    let sol = solve(
        Model::new(
            rod,
            ends,
            vec![Effect::PointForce {
                node: n / 2,
                force: bump,
            }],
        )
        .unwrap(),
    );
    finite(&sol);
    // m . d3 is a first integral (A = B): the twist stays M / C everywhere.
    for nd in sol.nodes() {
        assert!(
            (nd.moment_body[2] - torque).abs() < 1e-8 * torque,
            "torque along the tangent at s = {}: {}",
            nd.s,
            nd.moment_body[2]
        );
    }
    assert!(imbalance(&sol, [0.0; 3], &[(n / 2, bump)]) < 1e-9);
    let lateral = sol
        .nodes()
        .iter()
        .map(|nd| nd.r[0].hypot(nd.r[1]))
        .fold(0.0, f64::max);
    assert!(
        lateral < 1e-2,
        "below the limit the rod stays nearly straight: {lateral} m"
    );
}

#[test]
fn metres_newtons_and_millimetres_kilonewtons_agree() {
    // The same cantilever in two unit systems: 1 m = 1e3 mm, 1 N = 1e-3 kN, so
    // A [N m^2] = 1e3 A [kN mm^2], forces x 1e-3, moments [N m] = [kN mm],
    // loads per length [N/m] x 1e-6.
    let run = |len: f64, stiff: f64, force: f64, moment: f64, per: f64| {
        let sol = solve(cantilever(
            10.0 * len,
            30,
            Section::isotropic(100.0 * stiff, 80.0 * stiff),
            [1.0, 0.0, 0.0],
            &[
                (Direction::Y, dead(2.0 * force)),
                (Direction::Rz, dead(3.0 * moment)),
            ],
            vec![Effect::Weight {
                per_length: [0.0, 0.0, -4.0 * per],
            }],
        ));
        finite(&sol);
        sol.nodes().iter().map(|nd| nd.r).collect::<Vec<_>>()
    };
    let si = run(1.0, 1.0, 1.0, 1.0, 1.0);
    let mm = run(1e3, 1e3, 1e-3, 1.0, 1e-6);
    for (a, b) in si.iter().zip(&mm) {
        for k in 0..3 {
            assert!(
                (a[k] - b[k] * 1e-3).abs() < 1e-9 * 10.0,
                "{a:?} vs {b:?} mm"
            );
        }
    }
}

#[test]
fn ten_thousand_elements_and_two_elements() {
    let tip = |n: usize| {
        let sol = solve(cantilever(
            10.0,
            n,
            Section::isotropic(100.0, 80.0),
            [1.0, 0.0, 0.0],
            &[(Direction::Z, dead(-2.0))],
            vec![],
        ));
        finite(&sol);
        assert!(imbalance(&sol, [0.0; 3], &[]) < 1e-9, "n = {n}");
        sol.nodes().last().unwrap().r
    };
    let fine = tip(10_000);
    let half = tip(5_000);
    // Second order: the two differ by 3/4 of the coarser error, tiny here.
    let d = (0..3)
        .map(|k| (fine[k] - half[k]).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(d < 1e-6, "n = 5000 vs 10000: {d} m");
    let coarse = tip(2);
    let d2 = (0..3)
        .map(|k| (fine[k] - coarse[k]).powi(2))
        .sum::<f64>()
        .sqrt();
    // Two elements are crude but finite and within the deflection's scale.
    assert!(d2 < 0.5, "n = 2 vs 10000: {d2} m");
}

#[test]
fn a_straight_taut_span_is_refused_before_solving() {
    // x, y and z prescribed at both ends exactly L apart: the straight rod is
    // the only shape and its tension is undetermined (unbounded under the
    // weight), so the ends are refused with the reason, not left to a
    // singular Jacobian.
    let l = 10.0;
    let q0 = quat::from_tangent_roll([1.0, 0.0, 0.0], 0.0).unwrap();
    let p0 = EndInput::new([0.0; 3], q0, Some(Preset::Clamped));
    let pl = EndInput::new([l, 0.0, 0.0], q0, Some(Preset::Clamped));
    let err = resolve(&p0, &pl, true, l).unwrap_err();
    assert!(
        err.to_string()
            .starts_with("taut: the prescribed end positions are 10 m apart"),
        "{err}"
    );
}

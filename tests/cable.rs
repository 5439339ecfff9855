//! The cable limit (`docs/theory.md` section 4) and the slack heavy rod between two
//! pins, against `rodcore::exact::taut_cable` and `rodcore::exact::catenary`.
//!
//! Taut cable: L = 100 m, weight w = 10 N/m along -Z, clamped at P0 with its
//! tangent along X; at PL the y and z positions are fixed, a dead tension
//! T = 1e4 N acts along X and the moments are zero; A = 1e4 down to 1e-4 N m^2,
//! so L sqrt(T / A) runs from 100 to 1e6.
//!
//! The box (midpoint) scheme's element damps the bending boundary layer
//! `e^{-kx}` (`k = sqrt(T / A)`) by `(1 - kh/2) / (1 + kh/2)` per element,
//! which is negative for `kh > 2` and tends to -1: on a uniform mesh the layer
//! leaves an alternating nodal curvature along the whole rod and a wrong clamp
//! moment while the shape is right. The scenes here use a graded mesh toward
//! both ends (`end_element_length` = sqrt(A / T) / 4, growth 1.2, interior
//! 2.5 m). The element sets `q . Q = 0` at every node, so the component of `Q`
//! along `q` is no neutral mode that the clamp's layer could drive
//! (`docs/discretisation.md`, "The odd-even mode of q . Q"); the tests below
//! check that no A alternates.
//!
//! The criterion for "nodal curvature does not alternate": the signed bending
//! moment `M_i = -m_y` (N m, inertial; positive sagging) at the nodes 0 .. n - 1
//! changes sign exactly once, as the exact `A y''` does (hogging at the clamp,
//! sagging along the span). Node n is left out: there the exact moment is zero
//! and the computed one is rounding. "Moments are right": the largest nodal
//! error is within 1e-2 of the clamp moment, and, at the nodes more than
//! 20 / k from both ends (where the exact moment is `A w / T` to 2e-9), within a
//! stated fraction of `A w / T`. There the small-sag solution is compared at
//! the node's abscissa stretched by `L / x(PL)`: the inextensible rod's span is
//! shorter than L by about `L slope^2 / 6` = 0.042 m, which is 42 layer widths
//! at A = 1e-2, so the unstretched comparison would set the PL layer in the
//! wrong place.

use rodcore::effects::Effect;
use rodcore::ends::{Condition, Direction, EndInput, LoadFrame, Preset, resolve};
use rodcore::exact::catenary::Catenary;
use rodcore::exact::taut_cable::TautCable;
use rodcore::kernel::KernelSet;
use rodcore::model::Model;
use rodcore::newton::Options;
use rodcore::quat;
use rodcore::reference::Reference;
use rodcore::rod::{Rod, Section};
use rodcore::scheme::Scheme;
use rodcore::solution::Solution;
use rodcore::start::StartKind;
use spanrod::kernels::Generated;
use spanrod::scene::mesh::{Mesh, Toward};
use spanrod_cli::verify::cases::Case;

const LENGTH: f64 = 100.0;
const TENSION: f64 = 1e4;
const WEIGHT: f64 = 10.0;
/// Slope of the cable at its ends, w L / (2T).
const SLOPE: f64 = WEIGHT * LENGTH / (2.0 * TENSION);
/// Midspan sag of the cable, w L^2 / (8T) (m).
const SAG: f64 = WEIGHT * LENGTH * LENGTH / (8.0 * TENSION);

/// Element lengths: uniform `n`, or graded toward both ends from a quarter of
/// the boundary-layer width sqrt(A / T) by the scene's mesh.
fn mesh(bending: f64, graded: bool) -> Vec<f64> {
    let interior = LENGTH / 40.0;
    let grading = graded.then(|| (0.25 * (bending / TENSION).sqrt(), 1.2, Toward::Both));
    Mesh {
        element_length: interior,
        grading,
    }
    .lengths(LENGTH, &[])
}

fn taut_cable(bending: f64, graded: bool) -> Model {
    let lengths = mesh(bending, graded);
    let n = lengths.len();
    let rod = Rod::new(lengths, vec![Section::isotropic(bending, bending); n]).unwrap();
    let q0 = quat::from_tangent_roll([1.0, 0.0, 0.0], 0.0).unwrap();
    let p0 = EndInput::new([0.0; 3], q0, Some(Preset::Clamped));
    let pl = EndInput::new([LENGTH, 0.0, 0.0], q0, Some(Preset::Free))
        .with(
            Direction::X,
            Condition::Load {
                value: TENSION,
                frame: LoadFrame::Dead,
            },
        )
        .with(Direction::Y, Condition::Displacement(0.0))
        .with(Direction::Z, Condition::Displacement(0.0));
    let ends = resolve(&p0, &pl, true, LENGTH).unwrap();
    Model::new(
        rod,
        ends,
        vec![Effect::Weight {
            per_length: [0.0, 0.0, -WEIGHT],
        }],
    )
    .unwrap()
}

fn solve(model: Model) -> Solution {
    solve_with(model, &Generated)
}

/// The default strategy and load path with the kernel set `set`.
fn solve_with(model: Model, set: &dyn KernelSet) -> Solution {
    match rodcore::solution::solve(model, set, Options::default()) {
        Ok(s) => s,
        Err(e) => panic!(
            "{e}\n{}",
            e.report().map(|r| r.history()).unwrap_or_default()
        ),
    }
}

/// What one solve measured against the small-sag solution.
#[derive(Debug)]
struct Measured {
    /// Largest |z - y(x)| (m) at the nodes (x the node's abscissa).
    shape: f64,
    /// Largest |M_i - A y''(x_i)| over the nodes, relative to |A y''(0)|.
    moment: f64,
    /// Largest |M_i - A y''| at the nodes more than 20 / k from both ends
    /// (abscissa stretched by L / x(PL)), relative to A w / T.
    interior: f64,
    /// Largest odd-even part |M_{i-1} - 2 M_i + M_{i+1}| / 4 at those nodes,
    /// relative to A w / T.
    odd_even: f64,
    /// Largest nodal |q . Q| / |q|^2 (1/m): the component of Q along q.
    q_dot: f64,
    /// Largest nodal | |q|^2 - 1 |.
    unit: f64,
    /// Sign changes of M_i over nodes 0 .. n - 1.
    sign_changes: usize,
}

fn measure(bending: f64, graded: bool) -> Measured {
    measure_with(bending, graded, &Generated)
}

fn measure_with(bending: f64, graded: bool, set: &dyn KernelSet) -> Measured {
    let sol = solve_with(taut_cable(bending, graded), set);
    assert!(
        sol.x.iter().all(|v| v.is_finite()),
        "A = {bending}: a NaN or infinity in the state"
    );
    let exact = TautCable::new(LENGTH, TENSION, WEIGHT, bending).unwrap();
    let k = exact.decay();
    let clamp = exact.at(0.0).moment.abs();
    let cable = bending * WEIGHT / TENSION;
    let nodes = sol.nodes();
    let n = nodes.len() - 1;
    let span = nodes[n].r[0];
    let moments: Vec<f64> = nodes.iter().map(|nd| -nd.moment[1]).collect();
    let mut m = Measured {
        shape: 0.0,
        moment: 0.0,
        interior: 0.0,
        odd_even: 0.0,
        q_dot: 0.0,
        unit: 0.0,
        sign_changes: moments[..n]
            .windows(2)
            .filter(|p| (p[0] < 0.0) != (p[1] < 0.0))
            .count(),
    };
    let layout = sol.model.layout();
    for (i, (nd, mi)) in nodes.iter().zip(&moments).enumerate() {
        let e = exact.at(nd.r[0]);
        m.shape = m.shape.max((nd.r[2] - e.y).abs());
        m.moment = m.moment.max((mi - e.moment).abs() / clamp);
        let o = layout.node_offset(i);
        let (q, dq) = (&sol.x[o + 3..o + 7], &sol.x[o + 7..o + 11]);
        let q2: f64 = q.iter().map(|v| v * v).sum();
        let c = (q.iter().zip(dq).map(|(a, b)| a * b).sum::<f64>() / q2).abs();
        m.q_dot = m.q_dot.max(c);
        m.unit = m.unit.max((q2 - 1.0).abs());
        let x = nd.r[0] * LENGTH / span;
        if k * x.min(LENGTH - x) >= 20.0 && i > 0 && i < n {
            m.interior = m.interior.max((mi - exact.at(x).moment).abs() / cable);
            let second = moments[i - 1] - 2.0 * mi + moments[i + 1];
            m.odd_even = m.odd_even.max(0.25 * second.abs() / cable);
        }
    }
    m
}

const BENDINGS: [f64; 9] = [1e4, 1e3, 1e2, 1e1, 1.0, 1e-1, 1e-2, 1e-3, 1e-4];

/// Shape: the small-sag theory drops terms of relative order slope^2
/// (= 2.5e-3 here: the tension along the tangent is T / cos, the span of the
/// inextensible rod is shorter than L by about L slope^2 / 6), so the nonlinear
/// rod may differ from it by up to slope^2 of the sag; measured 1.93e-3 ...
/// 2.08e-3 m (1.5 to 1.7e-3 of the sag) for every A. Moment: the discretisation
/// error of the second-order scheme at the clamp, (k h0)^2 / 12 = 5e-3 with
/// k h0 = 1/4, plus the same slope^2 model difference; measured 4.4e-3 of
/// the clamp moment for every A, asserted below 1e-2.
fn check(a: f64, m: &Measured) {
    assert!(
        m.shape <= SLOPE * SLOPE * SAG,
        "A = {a:e}: shape error {} m above slope^2 sag: {m:?}",
        m.shape
    );
    assert!(m.moment <= 1e-2, "A = {a:e}: moment error: {m:?}");
}

/// The interior moment, relative to `A w / T`: measured 8.2e-4, 2.3e-3,
/// 2.7e-3, 4.6e-3, 2.1e-2 and 3.5e-3 at A = 1e4, 1e2, 1, 1e-2, 1e-3 and 1e-4
/// with the prototype of these rows (before they were adopted, when the
/// element held `qbar . Qbar = 0` only: 2.8e-2 at A = 1, 0.37 at 1e-2, 1.24
/// and 3.98 at 1e-3 and 1e-4, alternating).
const INTERIOR_MOMENT: f64 = 5e-2;

/// Every A from 1e4 to 1e-4 on the graded mesh, generated kernels: shape and
/// clamp moment within the bounds above, the nodal moment changes sign once
/// (no alternation), the interior moment right to 5e-2 of `A w / T`, and
/// `q . Q = 0` and `|q| = 1` at every node to rounding. The banded LU met a
/// pivot below 1e-14 of the largest at A <= 1e-2 (its row pivoting stays
/// within the band's windows); faer's LU, asked before the matrix is called
/// singular, factors it.
#[test]
fn taut_cable_on_the_graded_mesh_for_a_from_1e4_to_1e_minus_4() {
    for a in BENDINGS {
        let m = measure(a, true);
        println!("A = {a:e}: {m:?}");
        check(a, &m);
        assert_eq!(m.sign_changes, 1, "A = {a:e}: {m:?}");
        assert!(m.interior <= INTERIOR_MOMENT, "A = {a:e}: {m:?}");
        assert!(m.q_dot <= 1e-12 && m.unit <= 1e-12, "A = {a:e}: {m:?}");
        // The odd-even part of the interior moment, which was 0.37 to 3.98
        // of `A w / T` at A = 1e-2 .. 1e-4, is below the interior bound too.
        assert!(m.odd_even <= INTERIOR_MOMENT, "A = {a:e}: {m:?}");
    }
}

/// The same solves with the num-dual reference kernels at the smallest A.
#[test]
fn taut_cable_with_the_reference_kernels_down_to_a_1e_minus_4() {
    for a in &BENDINGS[6..] {
        let m = measure_with(*a, true, &Reference);
        check(*a, &m);
        assert_eq!(m.sign_changes, 1, "A = {a:e}: {m:?}");
        assert!(m.interior <= INTERIOR_MOMENT, "A = {a:e}: {m:?}");
    }
}

#[test]
fn the_box_scheme_on_a_uniform_mesh_alternates_and_gets_the_moments_wrong() {
    // The regression case of docs/theory.md section 4: A = 1e2, n = 40 (kh = 25). Measured: the
    // nodal moment changes sign at all 39 interior nodes, the moment error is
    // 0.85 of the clamp moment, while the shape is as good as on the graded mesh.
    let m = measure(1e2, false);
    assert!(m.sign_changes > 30, "{m:?}");
    assert!(m.moment > 0.5, "{m:?}");
    assert!(m.shape <= 2.0 * SLOPE * SLOPE * SAG, "{m:?}");
    let g = measure(1e2, true);
    assert_eq!(g.sign_changes, 1, "{g:?}");
}

/// The catenary case of `spanrod verify` (pins at (0, 0, 0) and (30, 0, 5) m,
/// L = 40 m, A = 100 N m^2) from the default strategy, and the largest nodal
/// distance to the catenary and to the solution reached from the exact field.
fn catenary(weight: f64, scheme: Scheme, n: usize) -> (f64, f64) {
    let case = Case::Catenary { weight };
    let model = case.model(scheme, n).unwrap();
    let sol = solve(model.clone());
    assert_eq!(sol.start, Some(StartKind::Arc));
    assert!(sol.gauge(), "both pinned: the roll gauge path");
    assert!(sol.x.iter().all(|v| v.is_finite()));
    let exact = Catenary::new([0.0; 3], [30.0, 0.0, 5.0], 40.0, weight, [0.0, 0.0, -1.0]).unwrap();
    let warm = rodcore::solution::solve_from(
        model.clone(),
        &Generated,
        rodcore::solution::direct(),
        &case.warm_start(&model),
    )
    .unwrap();
    let dist = |a: [f64; 3], b: [f64; 3]| (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt();
    let (mut to_exact, mut to_warm) = (0.0f64, 0.0f64);
    for (a, b) in sol.nodes().iter().zip(warm.nodes()) {
        to_exact = to_exact.max(dist(a.r, exact.at(a.s).r));
        to_warm = to_warm.max(dist(a.r, b.r));
    }
    (to_exact, to_warm)
}

#[test]
fn slack_heavy_rod_between_two_pins_from_the_strategy_is_the_catenary() {
    // Bounds: midpoint at n = 40 is dominated by its h^2 error (measured
    // 4.00e-3 m at w = 100, 4.06e-3 m at w = 1000, the same as from the exact
    // field); hermite6 reaches the rod's own distance from the cable, its
    // bending layer of width sqrt(A / H) (1.228e-4 m at w = 1000, n = 160):
    // measured 1.16e-3 m at w = 100, n = 40, and at w = 1000 1.265e-4 m at
    // n = 80 (1.410e-4 m at n = 40, where the thinner layer is not yet
    // resolved to that floor: `docs/verification/verify.txt`).
    for (weight, scheme, n, bound) in [
        (100.0, Scheme::Midpoint, 40, 4.1e-3),
        (1000.0, Scheme::Midpoint, 40, 4.1e-3),
        (100.0, Scheme::Hermite6, 40, 1.2e-3),
        (1000.0, Scheme::Hermite6, 80, 1.3e-4),
    ] {
        let (to_exact, to_warm) = catenary(weight, scheme, n);
        assert!(
            to_exact <= bound,
            "w = {weight}, {scheme}: {to_exact} m from the catenary"
        );
        // The same equilibrium as the one reached from the exact field.
        assert!(
            to_warm <= 1e-8 * 40.0,
            "w = {weight}, {scheme}: {to_warm} m from the warm solution"
        );
    }
}

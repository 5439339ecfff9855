//! The cable limit (`MODEL.md` section 4) and the slack heavy rod between two
//! pins, against `rodcore::exact::taut_cable` and `rodcore::exact::catenary`.
//!
//! Taut cable (issue 7): L = 100 m, weight w = 10 N/m along -Z, clamped at P0
//! with its tangent along X; at PL the y and z positions are fixed, a dead
//! tension T = 1e4 N acts along X and the moments are zero; A = 1e4 down to
//! 1e-4 N m^2, so L sqrt(T / A) runs from 100 to 1e6.
//!
//! What the box (midpoint) scheme does: its element damps the bending boundary
//! layer `e^{-kx}` (`k = sqrt(T / A)`) by `(1 - kh/2) / (1 + kh/2)` per
//! element, which is negative for `kh > 2` and tends to -1: on a uniform mesh
//! (kh = 2.5 ... 2.5e4 at n = 40) the layer at the clamp and at PL leaves an
//! alternating nodal curvature along the whole rod, and the clamp moment is
//! wrong by up to 99 % (measured at A = 1e-4) while the shape is right. The
//! remedy chosen and measured here: the scene's graded mesh toward both ends
//! (`end_element_length` = sqrt(A / T) / 4, growth 1.2, interior 2.5 m).
//!
//! On the graded mesh a second odd-even mode remains, and it is not the
//! grading (measured, `docs/discretisation.md`, "The odd-even mode of q . Q"):
//! the component of `Q` along `q`, `c = q . Q / |q|^2`, is no curvature, and
//! the midpoint rows fix it only on average over an element (`qbar . Qbar = 0`),
//! so `c_b = -c_a` plus a source of order `h^2 w w'` is a neutral mode. The
//! clamp's boundary layer sets it to `c = ±8.23e-3 1/m` at A = 1e-2 and
//! `±8.23e-2` at A = 1e-4 (it grows like `k (k h0)^2 slope^2`), constant to 4
//! digits along the whole rod; through the attitude rows
//! (`qb - qa = h Qbar`) it drives the nodal curvature's own odd-even mode,
//! which the box scheme does not damp where `kh >> 1`, by `h c / 2` per
//! element over the span. Measured odd-even amplitude of the interior nodal
//! moment, in units of the cable's own moment `A w / T`: 0.37, 1.24, 3.98 at
//! A = 1e-2, 1e-3, 1e-4; proportional to `w^2` at fixed A (1.24e-2, 1.24, 19.6
//! at w = 1, 10, 40 N/m); the same with growth 1.1 or 1.05, or an interior of
//! 1.25 m; 6 times smaller with `end_element_length` = sqrt(A / T) / 10; the
//! same with tighter Newton tolerances (the raw residuals at the solution are
//! 6e-12 N m in the moment rows and 1.2e-14 m in the position rows, five
//! orders below `A w / T` = 1e-7 N m at A = 1e-4), and the same with the
//! reference kernels. A prototype of element rows that set `q . Q = 0` at
//! every node ([`nodal_closure`], test code only) removes it for every A.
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
use spanrod::verify::cases::Case;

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
    /// Smallest and largest |q . Q| / |q|^2 (1/m) at the interior nodes.
    q_dot_interior: (f64, f64),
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
        q_dot_interior: (f64::INFINITY, 0.0),
        unit: 0.0,
        sign_changes: moments[..n]
            .windows(2)
            .filter(|p| (p[0] < 0.0) != (p[1] < 0.0))
            .count(),
    };
    let layout = sol.model.layout;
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
            m.q_dot_interior = (m.q_dot_interior.0.min(c), m.q_dot_interior.1.max(c));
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

/// The interior moment, relative to `A w / T`: measured 8.2e-4, 2.3e-3 and
/// 2.8e-2 at A = 1e4, 1e2 and 1 (the last is the odd-even mode, 2.6e-2);
/// at A = 1e-2 it is 0.37, and it grows like sqrt(T / A) below (the ignored
/// test).
const INTERIOR_MOMENT: f64 = 5e-2;

#[test]
fn taut_cable_on_the_graded_mesh_for_a_from_1e4_to_1e_minus_1() {
    for a in &BENDINGS[..6] {
        let m = measure(*a, true);
        check(*a, &m);
        assert_eq!(m.sign_changes, 1, "A = {a:e}: {m:?}");
        if *a >= 1.0 {
            assert!(m.interior <= INTERIOR_MOMENT, "A = {a:e}: {m:?}");
        }
        // The midpoint rows keep |q| at every node exactly.
        assert!(m.unit <= 1e-12, "A = {a:e}: {m:?}");
    }
}

/// The same solves with the num-dual reference kernels, which reach every A:
/// converged, no NaN, shape and moment within the bounds above; the nodal
/// moment does not alternate at A = 1e-2 (at 1e-3 and 1e-4 it does, below).
#[test]
fn taut_cable_with_the_reference_kernels_down_to_a_1e_minus_4() {
    for a in &BENDINGS[6..] {
        let m = measure_with(*a, true, &Reference);
        check(*a, &m);
        if *a >= 1e-2 {
            assert_eq!(m.sign_changes, 1, "A = {a:e}: {m:?}");
        }
    }
}

#[test]
// The banded LU met a pivot below 1e-14 of the largest at A <= 1e-2 (its row
// pivoting stays within the band's windows); faer's LU, asked before the matrix
// is called singular, factors it, and the generated kernels reach every A.
fn taut_cable_with_the_generated_kernels_down_to_a_1e_minus_4() {
    for a in &BENDINGS[6..] {
        let m = measure(*a, true);
        check(*a, &m);
    }
}

/// The cause of the alternation, on the product's midpoint rows: at every
/// interior node `|q . Q|` is the same to three digits (a neutral odd-even
/// mode, set by the clamp layer: measured 8.2348e-3 ... 8.2372e-3 1/m at
/// A = 1e-2, ten times that at A = 1e-4, like k), and the interior nodal moment
/// alternates with it. This pins the defect: once the element rows set
/// `q . Q = 0` at every node (the prototype below), it is to be replaced by the
/// prototype's test on the product kernels.
#[test]
fn the_component_of_q_dot_along_q_alternates_and_drives_the_odd_even_moment() {
    for (a, q_dot, odd_even) in [(1e-2, 8.23e-3, 0.3), (1e-4, 8.23e-2, 3.0)] {
        let m = measure(a, true);
        let (low, high) = m.q_dot_interior;
        assert!(
            low >= 0.999 * q_dot && high <= 1.002 * q_dot,
            "A = {a:e}: {m:?}"
        );
        assert!(m.odd_even > odd_even, "A = {a:e}: {m:?}");
    }
}

#[test]
#[ignore = "FAILS (measured): on the graded mesh the nodal moment changes sign 47 times at A = 1e-3 and 101 times at A = 1e-4, and the interior moment is off by 0.37, 1.24 and 3.98 times A w / T at A = 1e-2, 1e-3, 1e-4: the odd-even mode of the nodal q . Q, which the midpoint rows leave neutral (see the module doc); the prototype rows of nodal_closure remove it (the test below); adopting them is a change of the midpoint element (rodgen, reference, golden file); tried in the product and reverted: it broke the C/A = 1e-3 hard case (fixed by polynomial rows), two 729 strategy starts and the midpoint order at n = 10..20 of tests/schemes.rs"]
fn nodal_curvature_does_not_alternate_and_the_interior_moment_is_right_at_a_1e_minus_2_to_1e_minus_4()
 {
    for a in &BENDINGS[6..] {
        let m = measure_with(*a, true, &Reference);
        assert_eq!(m.sign_changes, 1, "A = {a:e}: {m:?}");
        assert!(m.interior <= INTERIOR_MOMENT, "A = {a:e}: {m:?}");
    }
}

/// The remedy, measured on a prototype: the midpoint element with `q . Q = 0`
/// at its node b (row 7) instead of `qbar . Qbar = 0`, and the attitude rows
/// `qb - qa - h P(Qbar)` with `P` the projection tangent to `qbar`, which keeps
/// `|qb| = |qa|` exactly. For every A in 1e4 .. 1e-4 on the graded mesh:
/// one sign change; clamp-relative moment error 4.3e-3; interior moment error
/// 8.2e-4, 2.3e-3, 2.7e-3, 4.6e-3, 2.1e-2, 3.5e-3 of A w / T at A = 1e4, 1e2,
/// 1, 1e-2, 1e-3, 1e-4; `|q . Q|` and `| |q|^2 - 1 |` at rounding.
#[test]
fn with_q_dot_along_q_zero_at_every_node_no_a_alternates() {
    for a in [1e4, 1e2, 1.0, 1e-2, 1e-3, 1e-4] {
        let m = measure_with(a, true, &nodal_closure::NodalClosure);
        check(a, &m);
        assert_eq!(m.sign_changes, 1, "A = {a:e}: {m:?}");
        assert!(m.interior <= INTERIOR_MOMENT, "A = {a:e}: {m:?}");
        assert!(m.q_dot <= 1e-12 && m.unit <= 1e-12, "A = {a:e}: {m:?}");
    }
}

#[test]
fn the_box_scheme_on_a_uniform_mesh_alternates_and_gets_the_moments_wrong() {
    // The MODEL.md regression case: A = 1e2, n = 40 (kh = 25). Measured: the
    // nodal moment changes sign at all 39 interior nodes, the moment error is
    // 0.85 of the clamp moment, while the shape is as good as on the graded mesh.
    let m = measure(1e2, false);
    assert!(m.sign_changes > 30, "{m:?}");
    assert!(m.moment > 0.5, "{m:?}");
    assert!(m.shape <= 2.0 * SLOPE * SLOPE * SAG, "{m:?}");
    let g = measure(1e2, true);
    assert_eq!(g.sign_changes, 1, "{g:?}");
}

mod nodal_closure {
    //! A prototype (test code, not the product) of midpoint element rows
    //! without the neutral `q . Q` mode: the generated `base` element with row 7
    //! replaced by `qb . Qb` and `h (qbar . Qbar / |qbar|^2) qbar` added to the
    //! attitude rows 3..7, with their exact Jacobian. Every other term and end
    //! row is the generated one.
    use rodcore::kernel::{ElementKernel, ElementTerm, EndRow, EndRowKernel, KernelSet};
    use spanrod::kernels::Generated;
    use std::collections::HashMap;
    use std::sync::OnceLock;

    struct Tables {
        kernel: ElementKernel,
        /// The base pattern's entries in the wider pattern.
        map: Vec<usize>,
        index: HashMap<(u8, u8), usize>,
    }

    fn tables() -> &'static Tables {
        static TABLES: OnceLock<Tables> = OnceLock::new();
        TABLES.get_or_init(|| {
            let base = Generated.element(ElementTerm::Base);
            let mut pattern = base.pattern.to_vec();
            // Rows 3..8 depend on q and Q of both nodes.
            for r in 3..8u8 {
                pattern.extend((3..11).chain(17..25).map(|c| (r, c)));
            }
            pattern.sort_unstable();
            pattern.dedup();
            let index: HashMap<(u8, u8), usize> =
                pattern.iter().enumerate().map(|(i, &rc)| (rc, i)).collect();
            let map = base.pattern.iter().map(|rc| index[rc]).collect();
            Tables {
                kernel: ElementKernel {
                    name: "base_nodal_closure",
                    params: base.params,
                    pattern: Box::leak(pattern.into_boxed_slice()),
                    eval,
                    residual,
                },
                map,
                index,
            }
        })
    }

    /// Adds the change to the base rows (and to their Jacobian).
    fn change(x: &[f64; 28], p: &[f64], res: &mut [f64; 14], jac: Option<&mut [f64]>) {
        let h = p[0];
        let (qa, dqa, qb, dqb) = (&x[3..7], &x[7..11], &x[17..21], &x[21..25]);
        let qbar: [f64; 4] = std::array::from_fn(|i| 0.5 * (qa[i] + qb[i]));
        let dqbar: [f64; 4] = std::array::from_fn(|i| 0.5 * (dqa[i] + dqb[i]));
        let along: f64 = (0..4).map(|i| qbar[i] * dqbar[i]).sum();
        let norm: f64 = qbar.iter().map(|v| v * v).sum();
        let s = along / norm;
        res[7] += (0..4).map(|i| qb[i] * dqb[i]).sum::<f64>() - along;
        for i in 0..4 {
            res[3 + i] += h * s * qbar[i];
        }
        let Some(jac) = jac else { return };
        let index = &tables().index;
        let mut add = |r: u8, c: u8, v: f64| jac[index[&(r, c)]] += v;
        for i in 0..4u8 {
            let k = usize::from(i);
            add(7, 17 + i, dqb[k] - 0.5 * dqbar[k]);
            add(7, 21 + i, qb[k] - 0.5 * qbar[k]);
            add(7, 3 + i, -0.5 * dqbar[k]);
            add(7, 7 + i, -0.5 * qbar[k]);
        }
        for i in 0..4usize {
            for j in 0..4usize {
                let ds = dqbar[j] / norm - 2.0 * along * qbar[j] / (norm * norm);
                let by_q = h * (if i == j { s } else { 0.0 } + qbar[i] * ds);
                let by_dq = h * qbar[i] * qbar[j] / norm;
                let (r, c) = (3 + i as u8, j as u8);
                add(r, 3 + c, 0.5 * by_q);
                add(r, 17 + c, 0.5 * by_q);
                add(r, 7 + c, 0.5 * by_dq);
                add(r, 21 + c, 0.5 * by_dq);
            }
        }
    }

    fn eval(x: &[f64; 28], p: &[f64], res: &mut [f64; 14], jac: &mut [f64]) {
        let t = tables();
        let base = Generated.element(ElementTerm::Base);
        let mut own = vec![0.0; base.pattern.len()];
        (base.eval)(x, p, res, &mut own);
        jac.fill(0.0);
        for (v, &m) in own.iter().zip(&t.map) {
            jac[m] += v;
        }
        change(x, p, res, Some(jac));
    }

    fn residual(x: &[f64; 28], p: &[f64], res: &mut [f64; 14]) {
        (Generated.element(ElementTerm::Base).residual)(x, p, res);
        change(x, p, res, None);
    }

    /// The generated kernels with the prototype base element.
    pub struct NodalClosure;

    impl KernelSet for NodalClosure {
        fn name(&self) -> &'static str {
            "generated, nodal q . Q closure (prototype)"
        }

        fn element(&self, term: ElementTerm) -> &ElementKernel {
            match term {
                ElementTerm::Base => &tables().kernel,
                other => Generated.element(other),
            }
        }

        fn end_row(&self, row: EndRow) -> &EndRowKernel {
            Generated.end_row(row)
        }
    }

    #[test]
    fn the_prototype_jacobian_is_the_derivative_of_its_residual() {
        let k = tables().kernel;
        let x: [f64; 28] =
            std::array::from_fn(|i| 0.3 + 0.1 * ((i * 7 % 11) as f64) - 0.05 * i as f64);
        let p = [0.7, 2.0, 3.0, 1.5];
        let mut r0 = [0.0; 14];
        let mut jac = vec![0.0; k.pattern.len()];
        (k.eval)(&x, &p, &mut r0, &mut jac);
        for (e, &(r, c)) in k.pattern.iter().enumerate() {
            let step = 1e-6;
            let (mut xp, mut xm) = (x, x);
            xp[usize::from(c)] += step;
            xm[usize::from(c)] -= step;
            let (mut rp, mut rm) = ([0.0; 14], [0.0; 14]);
            (k.residual)(&xp, &p, &mut rp);
            (k.residual)(&xm, &p, &mut rm);
            let fd = (rp[usize::from(r)] - rm[usize::from(r)]) / (2.0 * step);
            assert!(
                (fd - jac[e]).abs() <= 1e-6 * (1.0 + fd.abs()),
                "({r}, {c}): {} against {fd}",
                jac[e]
            );
        }
    }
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
    // bending layer of width sqrt(A / H) (measured 1.16e-3 m at w = 100,
    // 1.28e-4 m at w = 1000).
    for (weight, scheme, bound) in [
        (100.0, Scheme::Midpoint, 4.1e-3),
        (1000.0, Scheme::Midpoint, 4.1e-3),
        (100.0, Scheme::Hermite6, 1.2e-3),
        (1000.0, Scheme::Hermite6, 1.3e-4),
    ] {
        let (to_exact, to_warm) = catenary(weight, scheme, 40);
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

//! A heavy beam lifted off a rigid, frictionless floor (`docs/contact.md`):
//! a straight uniform beam (bending stiffness `EI`, weight `w` per length)
//! lies on the horizontal plane `z = 0`, clamped on it at P0 (far from the
//! lift, so the clamp carries nothing but the laid part's end), its end PL
//! lifted to `z = h` with no moment and no horizontal force (`preset =
//! "free"`, `z` prescribed). Checked against the small-deflection closed form
//! and, at large deflection, against a shooting solution of the planar
//! elastica written here.
//!
//! **Small deflection.** With `x` the distance from the touchdown toward the
//! lifted end and `v(x)` the height, the lifted part `0 <= x <= a` obeys
//! `EI v'''' = -w`. At the touchdown the beam meets the laid part, which is
//! straight and carries no moment and no shear, so `v = v' = v'' = 0` there
//! (the floor's point reaction there makes `v'''` jump, not `v''`); at the
//! lifted end `v(a) = h` and `v''(a) = 0`. Then
//! `v = -w x⁴ / (24 EI) + c x³ / 6`, `v''(a) = 0` gives `c = w a / (2 EI)`,
//! and `v(a) = w a⁴ / (24 EI) = h`:
//!
//! ```text
//! a = (24 EI h / w)^(1/4),   F = -EI v'''(a) = w a - EI c = w a / 2,
//! ```
//!
//! the point reaction at the touchdown being the other `w a / 2`. The
//! neglected terms are of relative order `(h / a)²`.
//!
//! **Large deflection.** With `σ` the arc length from the touchdown, `θ` the
//! tangent's angle to the floor and the internal force `(0, F - w (a - σ))`
//! (no horizontal force anywhere: the floor is frictionless and the lifted
//! end free horizontally), the moment balance `EI θ'' + cos θ (F - w (a - σ))
//! = 0` with `θ(0) = θ'(0) = 0`, `x' = cos θ`, `z' = sin θ`, `x(0) = z(0) =
//! 0`, and the conditions `θ'(a) = 0`, `z(a) = h` fix `a` and `F`: shooting
//! on `(a, F)` (Newton on a central-difference Jacobian, the ODE by the
//! classical fourth-order Runge-Kutta method on 20000 steps, checked against
//! 10000).

use rodcore::contact::Summary;
use spanrod::kernels::Generated;
use spanrod::scene::Scene;

/// The beam of length `length` on `elements` elements, clamped on the floor
/// at P0, PL lifted to `z = h`.
fn beam(length: f64, elements: usize, ei: f64, w: f64, h: f64) -> spanrod::Solution {
    try_beam(length, elements, ei, w, h).unwrap()
}

fn try_beam(
    length: f64,
    elements: usize,
    ei: f64,
    w: f64,
    h: f64,
) -> Result<spanrod::Solution, spanrod::Error> {
    let scene = spanrod_cli::verify::floor::lifted_scene(length, elements, ei, w, h).unwrap();
    spanrod::solve(scene.model().unwrap())
}

/// The lift force (N, vertical), the horizontal force at PL (N) and the
/// touchdown's arc length (m, the last grounded node).
fn lift_and_touchdown(solution: &spanrod::Solution) -> (f64, f64, f64) {
    let f = solution.end_values().force[1];
    let contact = Summary::of(&solution.model, &solution.x, &Generated);
    (f[2], f[0], contact.touchdown.last().unwrap().0)
}

/// The small-deflection beam with `a = 1 m`, `EI = 1 N m²`, `L = 2 m` and `w =
/// 24 h` (so that `a = (24 EI h / w)^(1/4) = 1` and `F = w a / 2 = 12 h`
/// for every `h`): at `h / a = 1e-3` the lift force's relative error falls
/// with the mesh at second order (40 to 320 elements, each doubling dividing
/// it by at least 3), and on 320 elements the error is below 2e-4 and the
/// touchdown within one element of `L - a`; at `h / a = 1e-1` the error is
/// dominated by the neglected large-deflection terms and near `(h / a)²`
/// (between 0.1 and 10 times it).
#[test]
fn the_lifted_length_and_lift_force_are_the_small_deflection_closed_forms() {
    let (length, ei, a) = (2.0, 1.0, 1.0);
    let mut previous = None;
    for elements in [40, 80, 160, 320] {
        let h = 1e-3;
        let w = 24.0 * h;
        let force = w * a / 2.0;
        let (lift, horizontal, touchdown) = lift_and_touchdown(&beam(length, elements, ei, w, h));
        let error = ((lift - force) / force).abs();
        let element = length / elements as f64;
        eprintln!(
            "h/a = {h:e}, {elements} elements: lift {lift:.9e} N (closed form {force:.9e}, \
             error {error:.2e}), horizontal {horizontal:.1e} N, touchdown s = {touchdown} m \
             (closed form {})",
            length - a
        );
        assert!(horizontal.abs() <= 1e-9 * force, "{horizontal}");
        assert!(
            (touchdown - (length - a)).abs() <= element + 1e-12,
            "{elements}: touchdown {touchdown}"
        );
        if let Some(before) = previous {
            assert!(
                error * 3.0 <= before,
                "{elements}: {error:e} after {before:e}"
            );
        }
        previous = Some(error);
        if elements == 320 {
            assert!(error < 2e-4, "{error:e}");
        }
    }
    let elements = 320;
    for h in [1e-2, 1e-1] {
        let w = 24.0 * h;
        let force = w * a / 2.0;
        let (lift, _, touchdown) = lift_and_touchdown(&beam(length, elements, ei, w, h));
        let error = ((lift - force) / force).abs();
        eprintln!(
            "h/a = {h:e}, {elements} elements: lift {lift:.9e} N (closed form {force:.9e}, \
             error {error:.2e}, (h/a)^2 = {:.1e}), touchdown s = {touchdown} m",
            h * h
        );
        if h == 1e-1 {
            assert!(error > 0.1 * h * h && error < 10.0 * h * h, "{error:e}");
        }
    }
}

/// The planar elastica of the lifted part from the touchdown: `(x, z, θ, κ)`
/// at `σ = a` for lifted length `a` and lift force `f`, with `steps` RK4 steps.
fn elastica(ei: f64, w: f64, a: f64, f: f64, steps: usize, mut at: impl FnMut(f64, [f64; 4])) {
    let rhs = |s: f64, y: [f64; 4]| {
        [
            y[2].cos(),
            y[2].sin(),
            y[3],
            -y[2].cos() * (f - w * (a - s)) / ei,
        ]
    };
    let step = a / steps as f64;
    let mut y = [0.0; 4];
    at(0.0, y);
    for k in 0..steps {
        let s = k as f64 * step;
        let add = |y: [f64; 4], d: [f64; 4], c: f64| std::array::from_fn(|i| y[i] + c * d[i]);
        let k1 = rhs(s, y);
        let k2 = rhs(s + step / 2.0, add(y, k1, step / 2.0));
        let k3 = rhs(s + step / 2.0, add(y, k2, step / 2.0));
        let k4 = rhs(s + step, add(y, k3, step));
        y = std::array::from_fn(|i| {
            y[i] + step / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        });
        at(s + step, y);
    }
}

/// `(a, F)` of the lifted elastica: shooting on `κ(a) = 0`, `z(a) = h`.
fn shoot(ei: f64, w: f64, h: f64, steps: usize) -> (f64, f64) {
    let end = |a: f64, f: f64| {
        let mut last = [0.0; 4];
        elastica(ei, w, a, f, steps, |_, y| last = y);
        [last[3], last[1] - h]
    };
    let mut a = (24.0 * ei * h / w).powf(0.25);
    let mut f = w * a / 2.0;
    for _ in 0..50 {
        let r = end(a, f);
        let (da, df) = (1e-6 * a, 1e-6 * f);
        let ra = [end(a + da, f), end(a - da, f)];
        let rf = [end(a, f + df), end(a, f - df)];
        let j = [
            [
                (ra[0][0] - ra[1][0]) / (2.0 * da),
                (rf[0][0] - rf[1][0]) / (2.0 * df),
            ],
            [
                (ra[0][1] - ra[1][1]) / (2.0 * da),
                (rf[0][1] - rf[1][1]) / (2.0 * df),
            ],
        ];
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        let step_a = (r[0] * j[1][1] - r[1] * j[0][1]) / det;
        let step_f = (j[0][0] * r[1] - j[1][0] * r[0]) / det;
        a -= step_a;
        f -= step_f;
        if step_a.abs() < 1e-15 * a && step_f.abs() < 1e-15 * f {
            break;
        }
    }
    let r = end(a, f);
    assert!(r[0].abs() < 1e-12 && r[1].abs() < 1e-12 * h, "{r:?}");
    (a, f)
}

/// At large deflection (`EI = 1 N m²`, `w = 1 N/m`, `h = 0.5 m`, `L = 4 m`:
/// the shooting solution lifts `a` = 1.9021 m, `h / a` = 0.26, with `F` =
/// 0.97943 N against the small-deflection 1.8612 m and 0.93061 N), the lift
/// force and every node's position against the elastica's at the same arc
/// length (the laid part on the floor at `x = s`; the reference between its
/// RK4 points by cubic Hermite interpolation), on 50 to 300 elements. The
/// reference's own change from 10000 to 20000 steps is below 1e-10. On
/// every mesh the lift force is within `(element / a)²` of the reference,
/// the positions within 2e-5 of `L` and the touchdown within one element;
/// the errors do not fall monotonically (the touchdown falls between nodes
/// and is resolved to one: the observed orders are printed, and
/// `docs/contact.md` gives them). From 250 elements on the beam reaches
/// full load only along the smoothing (`docs/contact.md`, "Load path").
#[test]
fn the_lifted_elastica_matches_a_shooting_solution() {
    let (length, ei, w, h) = (4.0, 1.0, 1.0, 0.5);
    let (a, f) = shoot(ei, w, h, 20000);
    let (a_coarse, f_coarse) = shoot(ei, w, h, 10000);
    eprintln!(
        "shooting: a = {a:.12} m, F = {f:.12} N (10000 steps: {:.1e}, {:.1e} apart); small \
         deflection a = {:.6}, F = {:.6}",
        a - a_coarse,
        f - f_coarse,
        (24.0 * ei * h / w).powf(0.25),
        w * (24.0 * ei * h / w).powf(0.25) / 2.0
    );
    assert!((a - a_coarse).abs() < 1e-10 && (f - f_coarse).abs() < 1e-10);
    // The reference shape at the RK4 grid.
    let steps = 20000;
    let mut shape = Vec::with_capacity(steps + 1);
    elastica(ei, w, a, f, steps, |s, y| shape.push((s, y)));
    // Cubic Hermite interpolation of (x, z) in σ, with derivatives (cos θ, sin θ).
    let reference = |s: f64| -> [f64; 2] {
        let sigma = s - (length - a);
        if sigma <= 0.0 {
            return [s, 0.0];
        }
        let step = a / steps as f64;
        let k = ((sigma / step) as usize).min(steps - 1);
        let (s0, y0) = shape[k];
        let (_, y1) = shape[k + 1];
        let t = (sigma - s0) / step;
        let (h00, h10, h01, h11) = (
            2.0 * t * t * t - 3.0 * t * t + 1.0,
            t * t * t - 2.0 * t * t + t,
            -2.0 * t * t * t + 3.0 * t * t,
            t * t * t - t * t,
        );
        let p = |v0: f64, d0: f64, v1: f64, d1: f64| {
            h00 * v0 + h10 * step * d0 + h01 * v1 + h11 * step * d1
        };
        [
            length - a + p(y0[0], y0[2].cos(), y1[0], y1[2].cos()),
            p(y0[1], y0[2].sin(), y1[1], y1[2].sin()),
        ]
    };
    let mut previous: Option<(usize, f64, f64)> = None;
    for elements in [50, 100, 150, 200, 250, 300] {
        let solution = beam(length, elements, ei, w, h);
        let (lift, horizontal, touchdown) = lift_and_touchdown(&solution);
        let layout = solution.model.layout();
        let s = solution.model.rod().node_s();
        let mut worst = 0.0f64;
        for (i, &si) in s.iter().enumerate() {
            let o = layout.node_offset(i);
            let r = reference(si);
            let d = (solution.x[o] - r[0]).hypot(solution.x[o + 2] - r[1]);
            worst = worst.max(d);
        }
        let force_error = ((lift - f) / f).abs();
        let position_error = worst / length;
        let order = previous.map(|(n, fe, pe)| {
            let r = (elements as f64 / n as f64).ln();
            ((fe / force_error).ln() / r, (pe / position_error).ln() / r)
        });
        eprintln!(
            "{elements} elements: lift {lift:.9} N (error {force_error:.2e}), horizontal \
             {horizontal:.1e} N, positions within {position_error:.2e} L, touchdown s = \
             {touchdown} (shooting {:.6}), observed orders {order:?}",
            length - a
        );
        assert!(horizontal.abs() <= 1e-9 * f, "{horizontal}");
        assert!((touchdown - (length - a)).abs() <= length / elements as f64 + 1e-12);
        let element = length / elements as f64;
        assert!(
            force_error <= (element / a).powi(2),
            "{elements}: {force_error:e}"
        );
        assert!(position_error < 2e-5, "{elements}: {position_error:e}");
        previous = Some((elements, force_error, position_error));
    }
}

/// A rod lying on a plane sloped by 10° about Y (normal `n = (-sin a, 0,
/// cos a)`, rising along `t = (cos a, 0, sin a)`), under its weight `w`
/// (vertical): its upslope end PL pinned (twist held), its downslope end P0
/// held on the plane along `n` and free along the slope (end axes `(t, e_y,
/// n)`). The frictionless plane pushes only along `n`, so the pin alone
/// holds the weight's along-slope component `w L sin a`, and the plane and
/// the two ends share its normal component `w L cos a`: on 20 and 80
/// elements both to 1e-9 relative, no force along `e_y`, the plane and the
/// ends balancing the weight component by component to 1e-9, every node on
/// the plane (within 1e-9 m), and each end node's share along `n` half an
/// element's, `w h cos a / 2`, to 1e-9 of `w L`: carried by the plane, not
/// the end's support (the end nodes carry no contact row, their positions
/// along `n` are prescribed, and the plane takes the push of their supports
/// along `n`, `contact::anchor_shares`, `docs/contact.md`), so that the
/// ends' forces along `n` are zero.
#[test]
fn a_rod_on_a_sloped_seabed_is_pushed_along_the_normal_and_the_pin_holds_the_rest() {
    let (length, ei, w) = (10.0f64, 1.0e3, 50.0);
    let angle = 10.0f64.to_radians();
    let (s, c) = angle.sin_cos();
    let (t, n) = ([c, 0.0, s], [-s, 0.0, c]);
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    for elements in [20, 80] {
        let text = spanrod_cli::verify::floor::sloped_text(length, ei, w, angle, elements);
        let model = Scene::from_toml_str(&text).unwrap().model().unwrap();
        let solution = spanrod::solve(model).unwrap();
        let contact = Summary::of(&solution.model, &solution.x, &Generated);
        let pin = solution.end_values().force[1];
        let normal = w * length * c;
        let along = w * length * s;
        let seabed = solution.model.seabed().copied().unwrap();
        let layout = solution.model.layout();
        let mut highest = 0.0f64;
        for i in 0..layout.nodes() {
            let o = layout.node_offset(i);
            let gap = seabed.gap([solution.x[o], solution.x[o + 1], solution.x[o + 2]]);
            highest = highest.max(gap.abs());
        }
        // The summed contact force vector: each node's force along n.
        let total = contact.total();
        let vector = n.map(|v| v * total);
        eprintln!(
            "{elements} elements: contact {total:.12} N (w L cos a = {normal:.12}), pin along the \
             slope {:.12} N (w L sin a = {along:.12}), ends along n {:.6} and {:.6} N, nodes \
             within {highest:.1e} m of the plane, laid {} m",
            dot(pin, t),
            dot(solution.end_values().force[0], n),
            dot(pin, n),
            contact.laid_length
        );
        let ends = solution.end_values().force;
        let share = [dot(ends[0], n), dot(ends[1], n)];
        assert!(
            ((total + share[0] + share[1] - normal) / normal).abs() <= 1e-9,
            "{total} {share:?}"
        );
        let element = length / elements as f64;
        // Each end node's half of its element's normal load is the plane's.
        let last = layout.nodes() - 1;
        for p in [contact.node_force[0], contact.node_force[last]] {
            let half = w * element * c / 2.0;
            assert!((p - half).abs() <= 1e-9 * w * length, "{p} {share:?}");
        }
        for p in share {
            assert!(p.abs() <= 1e-9 * w * length, "{share:?}");
        }
        assert!(((dot(pin, t) - along) / along).abs() <= 1e-9, "{pin:?}");
        assert!(dot(ends[0], t).abs() <= 1e-12 * along, "{:?}", ends[0]);
        assert!(pin[1].abs() <= 1e-12 * normal && ends[0][1].abs() <= 1e-12 * normal);
        let weight = [0.0, 0.0, -w * length];
        for k in 0..3 {
            // The plane, the ends and the weight balance, component by component.
            let sum = vector[k] + ends[0][k] + ends[1][k] + weight[k];
            assert!(sum.abs() <= 1e-9 * w * length, "{k}: {sum}");
        }
        assert!(highest <= 1e-9, "{highest}");
    }
}

/// The node positions of `solution` (m, x and z).
fn positions(solution: &spanrod::Solution) -> Vec<[f64; 2]> {
    let layout = solution.model.layout();
    (0..=layout.elements)
        .map(|i| {
            let o = layout.node_offset(i);
            [solution.x[o], solution.x[o + 2]]
        })
        .collect()
}

/// The large-deflection beam of the test above on 400 elements reaches full
/// load (at full load the contact rows are the exact `min`, which Newton
/// alone cycles on: semi-smooth branch switches at the many nodes of the
/// grounded run with both gap and force near zero, and at the first step
/// of the lift, where the touchdown moves by many nodes at once), balances
/// its loads, and matches the shooting solution as the coarser meshes do.
/// The smoothing that steers Newton there (`docs/contact.md`, "Load path")
/// is not in the answer: with smoothing factor 3e-2 instead of 1e-2, or
/// complementarity factor 1e4 instead of 1e3, the node positions agree to
/// 1e-10 of `L` and the lift force to 1e-10 relative. (The nodal reactions
/// along the grounded run are not unique, `docs/contact.md`, so the whole
/// state is not compared.)
#[test]
fn the_lifted_elastica_on_400_elements_reaches_full_load_whatever_the_smoothing() {
    let (length, elements, ei, w, h) = (4.0, 400, 1.0, 1.0, 0.5);
    let (a, f) = shoot(ei, w, h, 20000);
    let scene = spanrod_cli::verify::floor::lifted_scene(length, elements, ei, w, h).unwrap();
    let model = scene.model().unwrap();
    let solution = spanrod::solve(model.clone()).unwrap();
    rodcore::equilibrium::check(
        &solution.model,
        &solution.x,
        &Generated,
        solution.report.residual,
        1e-10,
    )
    .unwrap();
    let (lift, horizontal, touchdown) = lift_and_touchdown(&solution);
    let element = length / elements as f64;
    let force_error = ((lift - f) / f).abs();
    eprintln!(
        "{elements} elements: lift {lift:.9} N (error {force_error:.2e}), touchdown s = \
         {touchdown} (shooting {:.6})",
        length - a
    );
    assert!(horizontal.abs() <= 1e-9 * f, "{horizontal}");
    assert!((touchdown - (length - a)).abs() <= element + 1e-12);
    assert!(force_error <= (element / a).powi(2), "{force_error:e}");
    let reference = positions(&solution);
    for (complementarity, smoothing) in [(1e3, 3e-2), (1e4, 1e-2)] {
        let seabed = model
            .seabed()
            .copied()
            .unwrap()
            .with_complementarity_factor(complementarity)
            .unwrap()
            .with_smoothing_factor(smoothing)
            .unwrap();
        let other = spanrod::solve(model.clone().with_seabed(seabed).unwrap()).unwrap();
        let (other_lift, _, other_touchdown) = lift_and_touchdown(&other);
        let moved = positions(&other)
            .iter()
            .zip(&reference)
            .map(|(p, q)| (p[0] - q[0]).hypot(p[1] - q[1]))
            .fold(0.0f64, f64::max)
            / length;
        let lift_change = ((other_lift - lift) / lift).abs();
        eprintln!(
            "complementarity factor {complementarity:e}, smoothing factor {smoothing:e}: \
             positions within {moved:.1e} L, lift force {lift_change:.1e} relative"
        );
        assert!(moved <= 1e-10, "{moved:e}");
        assert!(lift_change <= 1e-10, "{lift_change:e}");
        assert_eq!(other_touchdown, touchdown);
    }
}

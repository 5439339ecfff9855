//! The exact solutions of `rodcore::exact`, each checked on its own: continuum
//! equilibrium by finite differences, identities and limits, and an independent
//! fine RK4 quadrature (shooting) of the governing ODE.

use rodcore::exact::catenary::Catenary;
use rodcore::exact::circle::Circle;
use rodcore::exact::column::{BuckledColumn, amplified_tip_deflection, critical_load};
use rodcore::exact::elastica::Elastica;
use rodcore::exact::helix::Helix;
use rodcore::exact::taut_cable::TautCable;
use rodcore::exact::{Pose, RodSolution};
use rodcore::quat;

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// One classical RK4 step of `y' = f(s, y)`.
fn rk4<const N: usize>(
    f: &dyn Fn(f64, &[f64; N]) -> [f64; N],
    s: f64,
    y: &[f64; N],
    h: f64,
) -> [f64; N] {
    let k1 = f(s, y);
    let y2: [f64; N] = std::array::from_fn(|i| y[i] + 0.5 * h * k1[i]);
    let k2 = f(s + 0.5 * h, &y2);
    let y3: [f64; N] = std::array::from_fn(|i| y[i] + 0.5 * h * k2[i]);
    let k3 = f(s + 0.5 * h, &y3);
    let y4: [f64; N] = std::array::from_fn(|i| y[i] + h * k3[i]);
    let k4 = f(s + h, &y4);
    std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// Integrates from 0 to `length` in `steps` steps, returning the states at every step.
fn integrate<const N: usize>(
    f: &dyn Fn(f64, &[f64; N]) -> [f64; N],
    y0: [f64; N],
    length: f64,
    steps: usize,
) -> Vec<[f64; N]> {
    let h = length / steps as f64;
    let mut out = vec![y0];
    for i in 0..steps {
        let next = rk4(f, i as f64 * h, &out[i], h);
        out.push(next);
    }
    out
}

fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let flo = f(lo);
    assert!(flo * f(hi) < 0.0, "no sign change in [{lo}, {hi}]");
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) * flo > 0.0 {
            lo = mid
        } else {
            hi = mid
        }
        if hi - lo < 1e-16 * hi.abs() {
            break;
        }
    }
    0.5 * (lo + hi)
}

/// The continuum equations of `docs/theory.md` section 3 by central differences:
/// `r' = d3`, `w = 2 vec(conj(q) q')`, `m = A(q) K w`, `n' + f = 0`,
/// `m' + d3 × n = 0` (no distributed load).
fn check_continuum(sol: &dyn RodSolution, stiffness: [f64; 3], tol: f64) {
    let h = 1e-5 * sol.length();
    for i in 1..20 {
        let s = sol.length() * i as f64 / 20.0;
        let (a, p, b): (Pose, Pose, Pose) = (sol.pose(s - h), sol.pose(s), sol.pose(s + h));
        let d3 = quat::director(p.q, 2);
        let dr: [f64; 3] = std::array::from_fn(|k| (b.r[k] - a.r[k]) / (2.0 * h));
        assert!(
            norm(sub(dr, d3)) < tol,
            "r' != d3 at s = {s}: {dr:?} vs {d3:?}"
        );
        // Continuous quaternion branch for the difference.
        let sign = |q: [f64; 4]| {
            if (0..4).map(|k| q[k] * p.q[k]).sum::<f64>() < 0.0 {
                q.map(|v| -v)
            } else {
                q
            }
        };
        let (qa, qb) = (sign(a.q), sign(b.q));
        let dq: [f64; 4] = std::array::from_fn(|k| (qb[k] - qa[k]) / (2.0 * h));
        let w = quat::mul(quat::conj(p.q), dq);
        let w = [2.0 * w[1], 2.0 * w[2], 2.0 * w[3]];
        assert!(
            norm(sub(w, p.curvature)) < tol,
            "curvature at s = {s}: {w:?} vs {:?}",
            p.curvature
        );
        let m = quat::rotate(p.q, std::array::from_fn(|k| stiffness[k] * p.curvature[k]));
        assert!(
            norm(sub(m, p.moment)) < tol * norm(m).max(1.0),
            "moment at s = {s}"
        );
        let dn: [f64; 3] = std::array::from_fn(|k| (b.force[k] - a.force[k]) / (2.0 * h));
        assert!(
            norm(dn) < tol * norm(p.force).max(1.0),
            "n' != 0 at s = {s}"
        );
        let dm: [f64; 3] = std::array::from_fn(|k| (b.moment[k] - a.moment[k]) / (2.0 * h));
        let balance: [f64; 3] = std::array::from_fn(|k| dm[k] + cross(d3, p.force)[k]);
        assert!(
            norm(balance) < tol * norm(p.force).max(1.0),
            "m' + d3 x n at s = {s}: {balance:?}"
        );
    }
}

#[test]
fn circle_and_helix_satisfy_the_continuum_equations() {
    for m in [2.5, -5.0, 10.0] {
        let c = Circle {
            length: 40.0,
            bending: 100.0,
            moment: m,
        };
        check_continuum(&c, [100.0, 100.0, 80.0], 1e-6);
        // docs/theory.md section 8: R = A / |M|, Z = sign(M) (R - R cos(s / R)).
        let r = c.radius();
        let p = c.pose(17.0);
        assert!((p.r[1] - r * (17.0 / r).sin()).abs() < 1e-12);
        assert!((p.r[2] - m.signum() * (r - r * (17.0 / r).cos())).abs() < 1e-12);
    }
    for (radius, th) in [(2.0, 15.0), (3.0, 30.0), (4.0, 45.0), (5.0, 60.0)] {
        let h = Helix {
            length: 40.0,
            bending: 100.0,
            torsion: 80.0,
            radius,
            nutation: f64::to_radians(th),
            twist: 0.05,
        };
        check_continuum(&h, [100.0, 100.0, 80.0], 1e-6);
        // The clamp pose of docs/theory.md section 8.
        let p = h.pose(0.0);
        let t = th.to_radians();
        let want = [
            [-1.0, 0.0, 0.0],
            [0.0, -t.cos(), t.sin()],
            [0.0, t.sin(), t.cos()],
        ];
        for (j, row) in want.iter().enumerate() {
            for (k, value) in row.iter().enumerate() {
                let d = quat::director(p.q, k);
                assert!((d[j] - value).abs() < 1e-12, "A[{j}][{k}]");
            }
        }
        assert_eq!(p.r, [radius, 0.0, 0.0]);
    }
}

/// RK4 shooting of `θ'' = -λ cos θ`, `θ(0) = 0`, `θ'(L) = 0`, with positions;
/// returns `(θ'(0), states)` on `steps` steps; state `[θ, θ', x, y]`.
fn shoot_cantilever(lambda: f64, length: f64, steps: usize) -> (f64, Vec<[f64; 4]>) {
    let f = move |_s: f64, y: &[f64; 4]| [y[1], -lambda * y[0].cos(), y[0].cos(), y[0].sin()];
    // A start that turns the tangent back past the clamp direction undershoots
    // (under large loads such a start swings like a pendulum and may end with
    // θ'(L) > 0 on a non-physical branch).
    let end = |k0: f64| {
        let states = integrate(&f, [0.0, k0, 0.0, 0.0], length, steps);
        if states.iter().any(|y| y[0] < 0.0) {
            -1.0
        } else {
            states.last().unwrap()[1]
        }
    };
    let k0 = bisect(end, 0.0, 2.0 * lambda * length);
    (k0, integrate(&f, [0.0, k0, 0.0, 0.0], length, steps))
}

#[test]
fn elastica_matches_rk4_shooting_to_1e_10() {
    let clamp = [1.0, 0.0, 0.0, 0.0]; // tangent +Z
    for load in [0.01, 1.0, 2.0, 5.0, 10.0, 30.0] {
        let length = 1.0;
        let e = Elastica::new(length, 1.0, load, clamp, [1.0, 0.0, 0.0]).unwrap();
        let steps = 4000;
        let (k0, states) = shoot_cantilever(load, length, steps);
        assert!(
            (e.clamp_moment() - k0).abs() < 1e-10,
            "load {load}: clamp moment {} vs {k0}",
            e.clamp_moment()
        );
        for (i, y) in states.iter().enumerate().step_by(400) {
            let s = i as f64 * length / steps as f64;
            let (theta, [x, yy], dtheta) = e.plane(s);
            assert!(
                (theta - y[0]).abs() < 1e-10,
                "load {load} s {s}: theta {theta} vs {}",
                y[0]
            );
            assert!(
                (dtheta - y[1]).abs() < 1e-10,
                "load {load} s {s}: curvature"
            );
            assert!(
                (x - y[2]).abs() < 1e-10,
                "load {load} s {s}: x {x} vs {}",
                y[2]
            );
            assert!(
                (yy - y[3]).abs() < 1e-10,
                "load {load} s {s}: y {yy} vs {}",
                y[3]
            );
        }
        let tip = states.last().unwrap();
        assert!(
            (e.tip_angle() - tip[0]).abs() < 1e-10,
            "load {load}: tip angle"
        );
        // Statics: the clamp moment is P times the tip's lever arm along e_t.
        assert!((e.clamp_moment() - load * e.tip()[0]).abs() < 1e-12 * load.max(1.0));
        assert!((e.load_parameter() - load).abs() < 1e-12 * load);
    }
}

#[test]
fn elastica_limits_and_symmetries() {
    let clamp = quat::from_axes([1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]);
    let (length, bending) = (40.0, 100.0);
    // Small load: tip deflection P L³ / (3 EI), relative correction O((P L² / EI)²).
    let p = 1e-4 * bending / (length * length);
    let e = Elastica::new(length, bending, p, clamp, [0.0, 0.0, 1.0]).unwrap();
    let linear = p * length.powi(3) / (3.0 * bending);
    assert!(
        (e.tip()[1] / linear - 1.0).abs() < 1e-6,
        "{} vs {linear}",
        e.tip()[1]
    );
    assert!((e.pose(length).r[2] - e.tip()[1]).abs() < 1e-14 * length);
    // Reversing the force mirrors the shape.
    let f = Elastica::new(
        length,
        bending,
        5.0 * bending / 1600.0,
        clamp,
        [0.0, 0.0, 1.0],
    )
    .unwrap();
    let g = Elastica::new(
        length,
        bending,
        5.0 * bending / 1600.0,
        clamp,
        [0.0, 0.0, -1.0],
    )
    .unwrap();
    for s in [0.0, 7.0, 40.0] {
        let (a, b) = (f.pose(s).r, g.pose(s).r);
        assert!((a[1] - b[1]).abs() < 1e-12 && (a[2] + b[2]).abs() < 1e-12);
    }
    // Zero load: straight; the continuum equations hold along the way.
    let z = Elastica::new(length, bending, 0.0, clamp, [0.0, 0.0, 1.0]).unwrap();
    assert!(norm(sub(z.pose(40.0).r, [0.0, 40.0, 0.0])) < 1e-13);
    check_continuum(&f, [bending, bending, 80.0], 1e-6);
    // Very large loads: the tip angle tends to 90 deg, the solve stays finite.
    let big = Elastica::new(1.0, 1.0, 1e4, clamp, [0.0, 0.0, 1.0]).unwrap();
    assert!(big.tip_angle() <= std::f64::consts::FRAC_PI_2 && big.tip_angle() > 1.5);
    assert!(big.modulus().kc > 0.0);
    assert!(big.pose(0.5).r.iter().all(|c| c.is_finite()));
    // Bad input names the field.
    let err = Elastica::new(length, bending, 1.0, clamp, [0.0, 1.0, 0.0]).unwrap_err();
    assert!(err.to_string().contains("perpendicular"), "{err}");
}

#[test]
fn column_amplification_and_buckled_elastica() {
    let (length, bending) = (1.0, 1.0);
    let pcr = critical_load(length, bending);
    assert!((pcr - std::f64::consts::PI.powi(2) / 4.0).abs() < 1e-15);
    // P → 0: the cantilever.
    let d0 = amplified_tip_deflection(length, bending, 0.0, 1.0).unwrap();
    assert!((d0 - 1.0 / 3.0).abs() < 1e-15);
    let d_small = amplified_tip_deflection(length, bending, 1e-7, 1.0).unwrap();
    assert!((d_small - 1.0 / 3.0).abs() < 1e-7);
    // Against RK4 of EI y'' = H (L - x) + P (δ - y): linear in δ, two shots.
    for p in [0.5, 1.5, 2.4] {
        let shot = |delta: f64| {
            let f = move |x: f64, y: &[f64; 2]| [y[1], (1.0 - x) + p * (delta - y[0])];
            integrate(&f, [0.0, 0.0], 1.0, 2000).last().unwrap()[0] - delta
        };
        let (g0, g1) = (shot(0.0), shot(1.0));
        let delta = -g0 / (g1 - g0);
        let exact = amplified_tip_deflection(length, bending, p, 1.0).unwrap();
        assert!(
            (exact - delta).abs() < 1e-10 * exact,
            "P {p}: {exact} vs {delta}"
        );
    }
    assert!(amplified_tip_deflection(length, bending, 0.99 * pcr, 1.0).unwrap() > 10.0 * d0);
    assert!(amplified_tip_deflection(length, bending, pcr, 1.0).is_err());
    // Buckled: RK4 shooting of θ'' = -λ sin θ for the first mode.
    let clamp = [1.0, 0.0, 0.0, 0.0];
    for ratio in [1.01, 1.5, 3.0] {
        let p = ratio * pcr;
        let c = BuckledColumn::new(length, bending, p, clamp, [0.0, 1.0, 0.0]).unwrap();
        let f = move |_s: f64, y: &[f64; 4]| [y[1], -p * y[0].sin(), y[0].cos(), y[0].sin()];
        let steps = 4000;
        let end = |k0: f64| {
            integrate(&f, [0.0, k0, 0.0, 0.0], length, steps)
                .last()
                .unwrap()[1]
        };
        let k0 = bisect(end, 1e-6, 2.0 * p.sqrt() * (1.0 - 1e-9));
        let states = integrate(&f, [0.0, k0, 0.0, 0.0], length, steps);
        let tip = states.last().unwrap();
        assert!(
            (c.tip_angle() - tip[0]).abs() < 1e-9,
            "P/Pcr {ratio}: tip angle"
        );
        assert!(
            (c.tip_deflection() - tip[3]).abs() < 1e-10,
            "P/Pcr {ratio}: deflection"
        );
        assert!(
            (c.tip_drop() - (length - tip[2])).abs() < 1e-10,
            "P/Pcr {ratio}: drop"
        );
        let (_, [x, y], _) = c.plane(0.3);
        let mid = states[1200];
        assert!((x - mid[2]).abs() < 1e-10 && (y - mid[3]).abs() < 1e-10);
        check_continuum(&c, [bending, bending, 0.8], 1e-6);
    }
    assert!(BuckledColumn::new(length, bending, 0.9 * pcr, clamp, [0.0, 1.0, 0.0]).is_err());
}

#[test]
fn catenary_identities_and_rk4() {
    let a = [1.0, -2.0, 3.0];
    let b = [25.0, 15.0, -4.0]; // supports at different heights
    let length = 45.0;
    let w = 7.5;
    let c = Catenary::new(a, b, length, w, [0.0, 0.0, -1.0]).unwrap();
    let start = c.at(0.0);
    let end = c.at(length);
    assert!(norm(sub(start.r, a)) < 1e-12);
    assert!(norm(sub(end.r, b)) < 1e-11, "{:?} vs {b:?}", end.r);
    let h = 1e-5;
    let horizontal = c.horizontal_tension();
    for i in 1..20 {
        let s = length * i as f64 / 20.0;
        let (p, q, m) = (c.at(s - h), c.at(s + h), c.at(s));
        let dr: [f64; 3] = std::array::from_fn(|k| (q.r[k] - p.r[k]) / (2.0 * h));
        assert!((norm(dr) - 1.0).abs() < 1e-8, "arc length parameter at {s}");
        assert!(norm(sub(dr, m.tangent)) < 1e-8);
        // n' + f = 0 with f = w (0, 0, -1).
        let dn: [f64; 3] = std::array::from_fn(|k| (q.force[k] - p.force[k]) / (2.0 * h));
        assert!(norm(sub(dn, [0.0, 0.0, w])) < 1e-6, "n' at {s}: {dn:?}");
        let hz = (m.force[0] * m.force[0] + m.force[1] * m.force[1]).sqrt();
        assert!(
            (hz - horizontal).abs() < 1e-10 * horizontal,
            "horizontal tension at {s}"
        );
    }
    assert!((end.force[2] - start.force[2] - w * length).abs() < 1e-10 * w * length);
    // RK4 of r' = n / |n|, n' = w e_Z from the exact force at a.
    let f = |_s: f64, y: &[f64; 6]| {
        let t = norm([y[3], y[4], y[5]]);
        [y[3] / t, y[4] / t, y[5] / t, 0.0, 0.0, w]
    };
    let y0 = [
        a[0],
        a[1],
        a[2],
        start.force[0],
        start.force[1],
        start.force[2],
    ];
    let tip = *integrate(&f, y0, length, 4000).last().unwrap();
    assert!(
        norm(sub([tip[0], tip[1], tip[2]], b)) < 1e-10,
        "RK4 end {tip:?}"
    );
    // A nearly taut and a very slack cable stay finite and exact at the ends.
    for len in [norm(sub(b, a)) * (1.0 + 1e-8), 5000.0] {
        let c = Catenary::new(a, b, len, w, [0.0, 0.0, -1.0]).unwrap();
        assert!(norm(sub(c.at(len).r, b)) < 1e-7 * len, "length {len}");
    }
    let err = Catenary::new(a, b, 10.0, w, [0.0, 0.0, -1.0]).unwrap_err();
    assert!(err.to_string().starts_with("cable length = 10"), "{err}");
}

#[test]
fn taut_cable_boundary_conditions_ode_and_rk4() {
    let (length, tension, weight): (f64, f64, f64) = (100.0, 1e4, 50.0);
    // Moderate kL = 5: RK4 shooting of y'''' = (T y'' - w) / A, linear in y''(0), y'''(0).
    let bending = tension * (length / 5.0).powi(2);
    let t = TautCable::new(length, tension, weight, bending).unwrap();
    let f = move |_x: f64, y: &[f64; 4]| [y[1], y[2], y[3], (tension * y[2] - weight) / bending];
    let end = |a: f64, b: f64| {
        *integrate(&f, [0.0, 0.0, a, b], length, 4000)
            .last()
            .unwrap()
    };
    let (e0, ea, eb) = (end(0.0, 0.0), end(1.0, 0.0), end(0.0, 1.0));
    // Solve [ea - e0, eb - e0] [a, b] = -e0 for rows y(L) and y''(L).
    let (m11, m12, m21, m22) = (ea[0] - e0[0], eb[0] - e0[0], ea[2] - e0[2], eb[2] - e0[2]);
    let det = m11 * m22 - m12 * m21;
    let a = (-e0[0] * m22 + e0[2] * m12) / det;
    let b = (-m11 * e0[2] + m21 * e0[0]) / det;
    let states = integrate(&f, [0.0, 0.0, a, b], length, 4000);
    for i in (0..=4000).step_by(500) {
        let d = t.at(i as f64 * length / 4000.0);
        let scale = weight * length * length / tension;
        assert!(
            (d.y - states[i][0]).abs() < 1e-10 * scale,
            "x {}: {} vs {}",
            d.x,
            d.y,
            states[i][0]
        );
        assert!((d.moment - bending * states[i][2]).abs() < 1e-8 * weight * length * length);
    }
    // The cable limit of docs/theory.md section 4: A = 1e-4, T = 1e4, L = 100 (kL = 1e6).
    for bending in [1e2, 1.0, 1e-4] {
        let t = TautCable::new(length, tension, weight, bending).unwrap();
        let k = t.decay();
        let ends = (t.at(0.0), t.at(length));
        assert!(ends.0.y.abs() < 1e-12 && ends.0.slope.abs() < 1e-12);
        assert!(ends.1.y.abs() < 1e-10 && ends.1.moment.abs() < 1e-9);
        for i in 0..=1000 {
            let x = i as f64 * length / 1000.0;
            let d = t.at(x);
            assert!(d.y.is_finite() && d.slope.is_finite() && d.moment.is_finite());
            // Away from the clamp's boundary layer, the taut string w x (x - L) / (2T).
            if x > 40.0 / k && x < length - 40.0 / k {
                let string = weight * x * (x - length) / (2.0 * tension);
                assert!(
                    (d.y - string).abs() < 2.0 * weight * length / (tension * k),
                    "A {bending} x {x}"
                );
            }
        }
        // Clamp moment -sqrt(A T) w L / (2T) (1 + O(1/kL)).
        let m0 = -(bending * tension).sqrt() * weight * length / (2.0 * tension);
        assert!(
            (ends.0.moment / m0 - 1.0).abs() < 2.0 / (k * length),
            "A {bending}: {} vs {m0}",
            ends.0.moment
        );
    }
    assert!(TautCable::new(length, tension, weight, 1e12).is_err());
}

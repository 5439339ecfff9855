//! Hermite–Obreschkoff element residuals (`docs/discretisation.md`, "Higher-order
//! schemes"), written independently of rodgen's symbolic Lie derivatives.
//!
//! The node derivatives `y'', y'''` come from Taylor mode: evaluating the ODE
//! right-hand side `f` on a third-order dual number `Dual3(y, y', y'', 0)` (a
//! curve through `y` with those derivatives in the arc length) gives
//! `f(y(s))` and its arc-length derivatives, i.e. `(y', y'', y''', ·)`; the
//! derivative `k` of `f(y(s))` depends only on `y', ..., y^(k)`, so two passes
//! give `y''` and `y'''` exactly. The outer number type (`f64`, or
//! `DualSVec64<28>` for the Jacobian) rides inside the `Dual3`.

use num_dual::{Dual3, DualNum};

use super::math::*;
use crate::layout::{ELEMENT_INPUTS, NODE_UNKNOWNS};

/// The loads of a Hermite element: dead load per length, intrinsic
/// curvature (each zero where the scene has none).
#[derive(Clone, Copy)]
struct Loads {
    weight: [f64; 3],
    w0: [f64; 3],
}

/// `y' = f(y)` at one node: `r' = A(q) e3 / |q|²`, `q' = Q`,
/// `Q' = ½ Q ⊗ (0, w) + ½ q ⊗ (0, w')`, `n' = -w_load`, with
/// `w = 2 vec(conj(q) ⊗ Q) / |q|²` and `w'` from `M' + w × M + e3 × F = 0`,
/// `M = K (w - w0)`, `F = A(q)ᵀ n / |q|²`.
fn flow<D: DualNum<Primitive = f64> + Copy>(
    y: &[D; NODE_UNKNOWNS],
    k: [f64; 3],
    loads: Loads,
) -> [D; NODE_UNKNOWNS] {
    let q = q4(y, 3);
    let dq = q4(y, 7);
    let n = v3(y, 11);
    let inv = dot4(q, q).recip();
    let rel = qmul(conj(q), dq);
    let w = [rel[1] * inv * 2.0, rel[2] * inv * 2.0, rel[3] * inv * 2.0];
    let rt = rot(q);
    let tangent = scale3(d3(q), inv);
    let f = scale3(mat_t_vec(rt, n), inv);
    let w0 = loads.w0;
    let m = diag_mul(k, sub3(w, [c(w0[0]), c(w0[1]), c(w0[2])]));
    let wm = cross3(w, m);
    let e3f = cross3([zero(), zero(), c(1.0)], f);
    let dw = [
        -(wm[0] + e3f[0]) / k[0],
        -(wm[1] + e3f[1]) / k[1],
        -(wm[2] + e3f[2]) / k[2],
    ];
    let wq = [zero(), w[0], w[1], w[2]];
    let dwq = [zero(), dw[0], dw[1], dw[2]];
    let ddq = scale4f(add4(qmul(dq, wq), qmul(q, dwq)), 0.5);
    let mut out = [zero(); NODE_UNKNOWNS];
    out[0..3].copy_from_slice(&tangent);
    out[3..7].copy_from_slice(&dq);
    out[7..11].copy_from_slice(&ddq);
    let l = loads.weight;
    out[11..14].copy_from_slice(&[c(-l[0]), c(-l[1]), c(-l[2])]);
    out
}

/// `[y', y'', y''']` at one node (the third only when `j = 3`; else zero).
fn node_derivatives<D: DualNum<Primitive = f64> + Copy>(
    y: &[D; NODE_UNKNOWNS],
    k: [f64; 3],
    loads: Loads,
    j: usize,
) -> [[D; NODE_UNKNOWNS]; 3] {
    let y1 = flow(y, k, loads);
    let curve = |y2: &[D; NODE_UNKNOWNS]| -> [Dual3<D>; NODE_UNKNOWNS] {
        std::array::from_fn(|i| Dual3::new(y[i], y1[i], y2[i], D::zero()))
    };
    let zeros = [D::zero(); NODE_UNKNOWNS];
    let f1 = flow(&curve(&zeros), k, loads);
    let y2: [D; NODE_UNKNOWNS] = std::array::from_fn(|i| f1[i].v1);
    let y3 = if j >= 3 {
        let f2 = flow(&curve(&y2), k, loads);
        std::array::from_fn(|i| f2[i].v2)
    } else {
        zeros
    };
    [y1, y2, y3]
}

/// `c_i = j! (2j-i)! / ((2j)! i! (j-i)!)` for `j = 2, 3`, written out.
fn coefficients(j: usize) -> [f64; 3] {
    match j {
        2 => [0.5, 1.0 / 12.0, 0.0],
        _ => [0.5, 0.1, 1.0 / 120.0],
    }
}

/// The element residual with `j` derivatives per node (2: `hermite4`, 3:
/// `hermite6`), parameters `[h, A, B, C, wx, wy, wz, w01, w02, w03]`.
pub fn residual<D: DualNum<Primitive = f64> + Copy>(
    j: usize,
    x: &[D; ELEMENT_INPUTS],
    p: &[f64],
) -> [D; NODE_UNKNOWNS] {
    let h = p[0];
    let k = [p[1], p[2], p[3]];
    let loads = Loads {
        weight: [p[4], p[5], p[6]],
        w0: [p[7], p[8], p[9]],
    };
    let ya: [D; NODE_UNKNOWNS] = std::array::from_fn(|i| x[i]);
    let yb: [D; NODE_UNKNOWNS] = std::array::from_fn(|i| x[NODE_UNKNOWNS + i]);
    let da = node_derivatives(&ya, k, loads, j);
    let db = node_derivatives(&yb, k, loads, j);
    let cs = coefficients(j);
    let delta: [D; NODE_UNKNOWNS] = std::array::from_fn(|comp| {
        let mut r = yb[comp] - ya[comp];
        for i in 0..j {
            let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
            r -= (da[i][comp] + db[i][comp] * sign) * (cs[i] * h.powi(i as i32 + 1));
        }
        r
    });
    // Rows: Δr; Δq with its q_a component replaced by (|q_b|² - |q_a|²)/2;
    // q_b·Q_b (normalisation slot); Δn; the formula on μ = m + r × n, whose
    // derivatives along the flow are μ^(i) = -r^(i-1) × w (moment slots).
    let qa = q4(&ya, 3);
    let qb = q4(&yb, 3);
    let dqa = q4(&delta, 3);
    let qa2 = dot4(qa, qa);
    let along = ((dot4(qb, qb) - qa2) * 0.5 - dot4(qa, dqa)) / qa2;
    let mu = |y: &[D; NODE_UNKNOWNS]| {
        let q = q4(y, 3);
        let m = inertial_moment(k, q, q4(y, 7));
        let m0 = mat_vec(
            rot(q),
            diag_mul(k, [c(loads.w0[0]), c(loads.w0[1]), c(loads.w0[2])]),
        );
        add3(sub3(m, m0), cross3(v3(y, 0), v3(y, 11)))
    };
    let w = [c(loads.weight[0]), c(loads.weight[1]), c(loads.weight[2])];
    let load = |r: [D; 3]| scale3f(cross3(r, w), -1.0);
    let mut dmu = sub3(mu(&yb), mu(&ya));
    for i in 0..j {
        let (la, lb) = if i == 0 {
            (load(v3(&ya, 0)), load(v3(&yb, 0)))
        } else {
            (load(v3(&da[i - 1], 0)), load(v3(&db[i - 1], 0)))
        };
        let sum = if i % 2 == 0 {
            add3(la, lb)
        } else {
            sub3(la, lb)
        };
        dmu = sub3(dmu, scale3f(sum, cs[i] * h.powi(i as i32 + 1)));
    }
    let mut res = [zero(); NODE_UNKNOWNS];
    res[0..3].copy_from_slice(&delta[0..3]);
    for i in 0..4 {
        res[3 + i] = dqa[i] + qa[i] * along;
    }
    res[7] = dot4(qb, q4(&yb, 7));
    res[8..11].copy_from_slice(&delta[11..14]);
    res[11..14].copy_from_slice(&dmu);
    res
}

/// Where the weight of a Hermite element acts, by the element's own
/// quadrature of `r × w` (the sum its moment rows telescope to): with `j`
/// derivatives per node and parameters as [`residual`]'s,
/// `h r̄ = Σ_i c_i h^i (r_a^(i-1) + (-1)^(i+1) r_b^(i-1))`, so that the
/// weight's moment about the origin is `r̄ × (h w)` exactly as the elements
/// balance it (`docs/discretisation.md`, "Element residual").
pub fn load_centre(j: usize, x: &[f64; ELEMENT_INPUTS], p: &[f64]) -> [f64; 3] {
    let h = p[0];
    let k = [p[1], p[2], p[3]];
    let loads = Loads {
        weight: [p[4], p[5], p[6]],
        w0: [p[7], p[8], p[9]],
    };
    let ya: [f64; NODE_UNKNOWNS] = std::array::from_fn(|i| x[i]);
    let yb: [f64; NODE_UNKNOWNS] = std::array::from_fn(|i| x[NODE_UNKNOWNS + i]);
    let da = node_derivatives(&ya, k, loads, j);
    let db = node_derivatives(&yb, k, loads, j);
    let cs = coefficients(j);
    std::array::from_fn(|comp| {
        let mut r = cs[0] * (ya[comp] + yb[comp]);
        for i in 1..j {
            let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
            r += cs[i] * h.powi(i as i32) * (da[i - 1][comp] + sign * db[i - 1][comp]);
        }
        r
    })
}

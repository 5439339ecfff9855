//! End-condition rows (`docs/discretisation.md`, "End rows"): one scalar equation
//! each over the end node's unknowns (and `tau`, the roll-gauge torque).

use super::algebra::*;
use super::element::moment;
use super::{NodeVars, stiff};
use crate::expr::{Ex, atan_ratio};
use crate::kernel::{Family, Kernel};

fn node(x: &[Ex]) -> NodeVars {
    NodeVars::at(x, 0)
}

/// The rotation vector of `q` relative to `qr`, in inertial axes:
/// `Log(q ⊗ conj(qr))`, with `q` and `-q` the same attitude and the `0/0` at the
/// identity handled by the guarded `atan_ratio`.
pub fn rotation_vector(q: Quat, qr: Quat) -> V3 {
    let p = qmul(q, conj(qr));
    let u = [p[1], p[2], p[3]];
    let w = p[0];
    let sigma = dot(u, u);
    let k = 2.0 * w.sign() * atan_ratio(sigma, w.abs());
    scale(k, u)
}

fn position(x: &[Ex], p: &[Ex]) -> Vec<Ex> {
    vec![dot(v3(&p[0..3]), node(x).r) - p[3]]
}

fn rotation(x: &[Ex], p: &[Ex]) -> Vec<Ex> {
    let phi = rotation_vector(node(x).q, quat(&p[0..4]));
    vec![dot(phi, v3(&p[4..7])) - p[7]]
}

fn rotation_zero(x: &[Ex], p: &[Ex]) -> Vec<Ex> {
    let rel = qmul(node(x).q, conj(quat(&p[0..4])));
    vec![dot([rel[1], rel[2], rel[3]], v3(&p[4..7]))]
}

fn force(x: &[Ex], p: &[Ex]) -> Vec<Ex> {
    vec![p[0] * dot(node(x).n, v3(&p[1..4])) - p[4]]
}

fn force_body(x: &[Ex], p: &[Ex]) -> Vec<Ex> {
    let nd = node(x);
    let body = mat_t_vec(rot(nd.q), nd.n);
    vec![p[0] * dot(body, v3(&p[1..4])) - p[4]]
}

fn moment_row(x: &[Ex], p: &[Ex]) -> Vec<Ex> {
    let m = moment(&node(x), v3(&p[5..8]));
    vec![p[0] * dot(m, v3(&p[1..4])) - p[4]]
}

fn moment_body(x: &[Ex], p: &[Ex]) -> Vec<Ex> {
    let nd = node(x);
    let mb = stiff(v3(&p[5..8]), curvature(nd.q, nd.dq));
    vec![p[0] * dot(mb, v3(&p[1..4])) - p[4]]
}

fn spring_translation(x: &[Ex], p: &[Ex]) -> Vec<Ex> {
    let nd = node(x);
    let a = v3(&p[1..4]);
    let (k, d0) = (p[4], p[5]);
    vec![p[0] * dot(nd.n, a) + k * (dot(a, nd.r) - d0)]
}

fn spring_rotation(x: &[Ex], p: &[Ex]) -> Vec<Ex> {
    let nd = node(x);
    let a = v3(&p[5..8]);
    let (k, d0) = (p[8], p[9]);
    let m = moment(&nd, v3(&p[10..13]));
    let phi = rotation_vector(nd.q, quat(&p[1..5]));
    vec![p[0] * dot(m, a) + k * (dot(phi, a) - d0)]
}

fn unit_norm(x: &[Ex], _p: &[Ex]) -> Vec<Ex> {
    let q = node(x).q;
    vec![dot(q, q) - 1.0]
}

fn q_dot_dq(x: &[Ex], _p: &[Ex]) -> Vec<Ex> {
    let nd = node(x);
    vec![dot(nd.q, nd.dq)]
}

fn roll_gauge(x: &[Ex], p: &[Ex]) -> Vec<Ex> {
    let rel = qmul(conj(quat(&p[0..4])), node(x).q);
    vec![rel[3] - p[4]]
}

fn moment_w0(x: &[Ex], p: &[Ex]) -> Vec<Ex> {
    let kw0 = stiff(v3(&p[4..7]), v3(&p[7..10]));
    let m0 = mat_vec(rot(node(x).q), kw0);
    vec![-(p[0] * dot(m0, v3(&p[1..4])))]
}

fn moment_body_w0(_x: &[Ex], p: &[Ex]) -> Vec<Ex> {
    let kw0 = stiff(v3(&p[4..7]), v3(&p[7..10]));
    vec![-(p[0] * dot(kw0, v3(&p[1..4])))]
}

fn gauge_torque(x: &[Ex], p: &[Ex]) -> Vec<Ex> {
    let tau = x[14];
    let d3 = col(rot(node(x).q), 2);
    vec![tau * dot(d3, v3(&p[0..3]))]
}

fn gauge_torque_body(x: &[Ex], p: &[Ex]) -> Vec<Ex> {
    vec![x[14] * p[2]]
}

/// The side `s`: -1 at P0, +1 at PL.
const S: (&str, &str) = ("s", "1");
/// A unit axis.
const AXIS: [(&str, &str); 3] = [("a1", "1"), ("a2", "1"), ("a3", "1")];
/// A reference attitude (a unit quaternion).
const QR: [(&str, &str); 4] = [("qr1", "1"), ("qr2", "1"), ("qr3", "1"), ("qr4", "1")];
/// The stiffness `K = diag(A, B, C)`.
const K: [(&str, &str); 3] = [("A", "N m^2"), ("B", "N m^2"), ("C", "N m^2")];
/// The intrinsic curvature.
const W0: [(&str, &str); 3] = [("w01", "1/m"), ("w02", "1/m"), ("w03", "1/m")];

/// Parameter lists joined from the pieces above.
fn list<const N: usize>(
    parts: &[&[(&'static str, &'static str)]],
) -> [(&'static str, &'static str); N] {
    let all: Vec<_> = parts.iter().flat_map(|p| p.iter().copied()).collect();
    all.try_into()
        .unwrap_or_else(|v: Vec<_>| panic!("{} parameters, not {N}", v.len()))
}

pub fn kernels() -> Vec<Kernel> {
    use Family::End as F;
    let sav: [_; 5] = list(&[&[S], &AXIS, &[("v", "N")]]);
    let mom: [_; 8] = list(&[&[S], &AXIS, &[("v", "N m")], &K]);
    let w0: [_; 10] = list(&[&[S], &AXIS, &K, &W0]);
    vec![
        Kernel::new(
            "position",
            F,
            "Position component: a · r - v.",
            &list::<4>(&[&AXIS, &[("v", "m")]]),
            position,
        ),
        Kernel::new(
            "rotation",
            F,
            "Rotation-vector component relative to a reference attitude: phi · a - v.",
            &list::<8>(&[&QR, &AXIS, &[("v", "rad")]]),
            rotation,
        ),
        Kernel::new(
            "rotation_zero",
            F,
            "A zero rotation-vector component without the Log: vec(q ⊗ conj(qr)) · a.",
            &list::<7>(&[&QR, &AXIS]),
            rotation_zero,
        ),
        Kernel::new(
            "force",
            F,
            "Applied force component, inertial axes: s n · a - v.",
            &sav,
            force,
        ),
        Kernel::new(
            "force_body",
            F,
            "Applied force component, body axes (follower): s (A(q)ᵀ n) · a - v.",
            &sav,
            force_body,
        ),
        Kernel::new(
            "moment",
            F,
            "Applied moment component, inertial axes: s m · a - v.",
            &mom,
            moment_row,
        ),
        Kernel::new(
            "moment_body",
            F,
            "Applied moment component, body axes (follower): s M · a - v.",
            &mom,
            moment_body,
        ),
        Kernel::new(
            "spring_translation",
            F,
            "Elastic support in translation: s n · a + k (a · r - d0).",
            &list::<6>(&[&[S], &AXIS, &[("k", "N/m"), ("d0", "m")]]),
            spring_translation,
        ),
        Kernel::new(
            "spring_rotation",
            F,
            "Elastic support in rotation: s m · a + k (phi · a - d0).",
            &list::<13>(&[&[S], &QR, &AXIS, &[("k", "N m/rad"), ("d0", "rad")], &K]),
            spring_rotation,
        ),
        Kernel::new(
            "unit_norm",
            F,
            "Quaternion closure: q · q - 1.",
            &[],
            unit_norm,
        ),
        Kernel::new("q_dot_dq", F, "Quaternion closure: q · Q.", &[], q_dot_dq),
        Kernel::new(
            "roll_gauge",
            F,
            "Roll gauge: body-z component of conj(qr) ⊗ q, minus v.",
            // `v`: the sine of a half angle.
            &list::<5>(&[&QR, &[("v", "1")]]),
            roll_gauge,
        ),
        Kernel::new(
            "moment_w0",
            F,
            "Intrinsic-curvature part of an inertial moment row: -s (A(q) K w0) · a.",
            &w0,
            moment_w0,
        ),
        Kernel::new(
            "moment_body_w0",
            F,
            "Intrinsic-curvature part of a body moment row: -s (K w0) · a.",
            &w0,
            moment_body_w0,
        ),
        Kernel::new(
            "gauge_torque",
            F,
            "Roll-gauge torque in an inertial P0 moment row: tau d3(q) · a.",
            &AXIS,
            gauge_torque,
        ),
        Kernel::new(
            "gauge_torque_body",
            F,
            "Roll-gauge torque in a body P0 moment row: tau a3.",
            &AXIS,
            gauge_torque_body,
        ),
    ]
}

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

const AXIS_V: [&str; 4] = ["a1", "a2", "a3", "v"];

pub fn kernels() -> Vec<Kernel> {
    use Family::End as F;
    let sav = ["s", "a1", "a2", "a3", "v"];
    let mom = ["s", "a1", "a2", "a3", "v", "A", "B", "C"];
    let w0 = ["s", "a1", "a2", "a3", "A", "B", "C", "w01", "w02", "w03"];
    vec![
        Kernel::new(
            "position",
            F,
            "Position component: a · r - v.",
            &AXIS_V,
            position,
        ),
        Kernel::new(
            "rotation",
            F,
            "Rotation-vector component relative to a reference attitude: phi · a - v.",
            &["qr1", "qr2", "qr3", "qr4", "a1", "a2", "a3", "v"],
            rotation,
        ),
        Kernel::new(
            "rotation_zero",
            F,
            "A zero rotation-vector component without the Log: vec(q ⊗ conj(qr)) · a.",
            &["qr1", "qr2", "qr3", "qr4", "a1", "a2", "a3"],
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
            &["s", "a1", "a2", "a3", "k", "d0"],
            spring_translation,
        ),
        Kernel::new(
            "spring_rotation",
            F,
            "Elastic support in rotation: s m · a + k (phi · a - d0).",
            &[
                "s", "qr1", "qr2", "qr3", "qr4", "a1", "a2", "a3", "k", "d0", "A", "B", "C",
            ],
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
            &["qr1", "qr2", "qr3", "qr4", "v"],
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
            &["a1", "a2", "a3"],
            gauge_torque,
        ),
        Kernel::new(
            "gauge_torque_body",
            F,
            "Roll-gauge torque in a body P0 moment row: tau a3.",
            &["a1", "a2", "a3"],
            gauge_torque_body,
        ),
    ]
}
